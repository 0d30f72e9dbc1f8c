//! The GeoJSON export of docs/FORMATS.md by its older path: the writer is the `geojson` export
//! format ([`crate::export::geojson`]), one file of `export/` like every format; these
//! re-exports keep the callers that know it by this name.

pub use crate::export::geojson::{export, export_layer, export_layer_string, export_string};
pub use crate::export::options::Layer;
