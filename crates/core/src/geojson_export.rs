//! The GeoJSON export of FORMATS.md by its older path: the writer is the `geojson` export
//! format ([`crate::export::geojson`]), one file of `export/` like every format; these
//! re-exports keep the callers that know it by this name.

pub use crate::export::geojson::{export, export_layer, export_layer_string, export_string};
pub use crate::export::options::Layer;
/// Twice the signed area of a ring, kept here for the callers that know it by this path;
/// the one implementation lives in [`crate::shape`].
pub use crate::shape::signed_area2;
