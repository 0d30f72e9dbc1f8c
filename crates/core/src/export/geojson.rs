//! The GeoJSON export of docs/FORMATS.md ([`crate::geojson_export`]) as an export format: one
//! `FeatureCollection` of the plan, for GIS tools and web maps.

use super::{ExportFile, ExportFormat, Flight, FormatInfo};
use crate::error::InputError;
use crate::geojson_export::export_layer_string;

/// The `geojson` format.
#[derive(Debug, Clone, Copy, Default)]
pub struct GeoJson;

/// What the format is, for the registry.
pub const INFO: FormatInfo = FormatInfo {
    name: "geojson",
    description: "GeoJSON (RFC 7946): regions, routes and stops in one FeatureCollection",
    per_uav: false,
    flown: false,
};

impl ExportFormat for GeoJson {
    fn info(&self) -> &'static FormatInfo {
        &INFO
    }

    fn files(&self, flight: &Flight<'_>) -> Result<Vec<ExportFile>, InputError> {
        let layer = flight.options.layer;
        let suffix = layer.map_or(String::new(), |l| format!("-{}", l.name()));
        Ok(vec![ExportFile {
            name: format!(
                "{}-{}{suffix}.geojson",
                flight.file_stem(),
                super::file_name_safe(&flight.plan.planner)
            ),
            text: export_layer_string(flight.instance, flight.plan, Some(flight.origin), layer)?,
        }])
    }
}
