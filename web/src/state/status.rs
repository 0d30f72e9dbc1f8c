//! The one-line status message over the map, and the rule that keeps every message on
//! one line.

/// The one-line message over the map.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusLine {
    pub text: String,
    pub is_error: bool,
}

impl StatusLine {
    pub fn info(text: impl Into<String>) -> Self {
        StatusLine {
            text: one_line(&text.into()),
            is_error: false,
        }
    }

    pub fn error(text: impl Into<String>) -> Self {
        StatusLine {
            text: one_line(&text.into()),
            is_error: true,
        }
    }
}

/// Collapses line breaks and runs of spaces, so every message fits the status line.
pub fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A message with line breaks (a serde error, a policy's failure) shows on one line.
    #[test]
    fn messages_are_collapsed_onto_one_line() {
        let line = StatusLine::error("Cannot load:\n  line 3\tcolumn 7 ");
        assert_eq!(line.text, "Cannot load: line 3 column 7");
        assert!(line.is_error);
        assert!(!StatusLine::info("fine").is_error);
    }
}
