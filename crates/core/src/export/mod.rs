//! Plans as files for the tools that fly and map them: the formats of docs/FORMATS.md and
//! docs/FIELD.md (GeoJSON, QGroundControl plans, MAVLink waypoint files, KML), each one file
//! of this folder and one entry of [`FORMATS`]. A format turns a checked [`Flight`] (the
//! instance, its plan indexed against it, the local frame on the Earth and the flight
//! options) into named text files; the caller writes them.
//!
//! Layers, bottom up: `options` and `flight` (the trait, the checked plan and what every
//! format shares), `mission` (the MAVLink items), the formats, and this module on top,
//! the list of them.

pub mod flight;
pub mod geojson;
pub mod kml;
pub mod mission;
pub mod options;
pub mod qgc;
pub mod wpl;

pub use flight::{
    check_origin, file_name_safe, served_by, ExportFile, ExportFormat, Flight, FormatInfo,
    MOST_FILE_STEM,
};
pub use options::{ExportOptions, Firmware, Layer, MOST_ALTITUDE_M, PWM_RANGE_US, SERVO_CHANNELS};

use crate::error::InputError;

/// Every export format: adding one is a file of this folder and a line here.
pub const FORMATS: &[&dyn ExportFormat] = &[&geojson::GeoJson, &qgc::Qgc, &wpl::Wpl, &kml::Kml];

/// The format called `name`, or a one-line error naming those there are.
pub fn format(name: &str) -> Result<&'static dyn ExportFormat, InputError> {
    FORMATS
        .iter()
        .copied()
        .find(|f| f.info().name == name)
        .ok_or_else(|| {
            let known: Vec<&str> = FORMATS.iter().map(|f| f.info().name).collect();
            InputError::Other(format!(
                "unknown export format {name:?}: one of {}",
                known.join(", ")
            ))
        })
}

#[cfg(test)]
mod tests;
