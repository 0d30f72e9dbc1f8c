//! Why a field file was refused, in one line, and the helpers that say it.

use sward_core::geojson_import;
use thiserror::Error;

/// Why a field file was refused, in one line.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImportError {
    #[error("{0}")]
    Core(#[from] geojson_import::ImportError),
    #[error("{0}")]
    File(String),
}

/// A refusal for `reason`.
pub(crate) fn refuse<T>(reason: impl Into<String>) -> Result<T, ImportError> {
    Err(ImportError::File(reason.into()))
}

/// Text on one line (a dependency's error may hold several).
pub(crate) fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}
