//! Errors for input that Sward refuses: each renders as one line that names the problem.

use thiserror::Error;

/// Why an instance, plan or benchmark file was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    #[error("malformed JSON: {0}")]
    Json(String),
    #[error("expected format {expected:?}, found {found}")]
    Format {
        expected: &'static str,
        found: String,
    },
    #[error("{first}{}", more_suffix(*more))]
    Invalid { first: String, more: usize },
    #[error("{0}")]
    Other(String),
}

/// The longest excerpt of the input an error message quotes.
pub const MAX_QUOTE_CHARS: usize = 80;

/// `text` as an error message quotes it: at most [`MAX_QUOTE_CHARS`] characters, on one
/// line, cut with an ellipsis, in Rust's debug quotes.
pub fn quote(text: &str) -> String {
    let one_line = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if one_line.chars().count() <= MAX_QUOTE_CHARS {
        format!("{one_line:?}")
    } else {
        let cut: String = one_line.chars().take(MAX_QUOTE_CHARS).collect();
        format!("{cut:?}…")
    }
}

/// Parses a JSON document into `T`: a leading UTF-8 byte order mark is skipped (some
/// editors write one), and a syntax or shape error says where, on one line, with serde's
/// wording made plain (a vertex is an `[x, y]` pair).
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, InputError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    serde_json::from_str(text).map_err(|e| {
        let message = e
            .to_string()
            .replace("expected an array of length 2", "expected an [x, y] pair")
            .replace("expected a tuple of size 2", "expected an [x, y] pair")
            .replace(
                "trailing characters",
                "more than a value takes (an [x, y] vertex with a third number, or text after the document)",
            );
        // serde_json ends its message with the place; keep it, and show the text there.
        let line = text.lines().nth(e.line().saturating_sub(1)).unwrap_or("");
        let near: String = line
            .chars()
            .skip(e.column().saturating_sub(MAX_QUOTE_CHARS / 2))
            .collect();
        if near.trim().is_empty() {
            InputError::Json(message)
        } else {
            InputError::Json(format!("{message}, near {}", quote(&near)))
        }
    })
}

/// A number as a message shows it: plainly when of everyday size, else in exponent
/// notation (never 300 digits).
pub fn short_number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e9).contains(&v.abs()) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn more_suffix(more: usize) -> String {
    match more {
        0 => String::new(),
        1 => " (and 1 more problem)".to_string(),
        n => format!(" (and {n} more problems)"),
    }
}
