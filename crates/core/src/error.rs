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

fn more_suffix(more: usize) -> String {
    match more {
        0 => String::new(),
        1 => " (and 1 more problem)".to_string(),
        n => format!(" (and {n} more problems)"),
    }
}
