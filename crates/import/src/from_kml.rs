//! A KML document (Google Earth, the field apps of agricultural drones, Sward's own KML) as
//! GeoJSON features: every placemark in every document and folder, its name kept, its
//! `ExtendedData` (`Data` values and a schema's `SimpleData`) as properties, its polygons,
//! points and lines as they are (KML is WGS84 `lon,lat[,alt]`).

use geojson::{Feature, Geometry as GeoJsonGeometry, GeometryValue, JsonObject, Position};
use kml::types::{Element, Geometry, LinearRing, Placemark};
use kml::Kml;
use serde_json::Value;

use crate::error::{one_line, refuse, ImportError};

/// The placemarks of `text` as features, in document order.
pub fn features(text: &str) -> Result<Vec<Feature>, ImportError> {
    let text = text.trim_start_matches('\u{feff}');
    well_formed(text)?;
    let kml: Kml = text
        .parse()
        .or_else(|e: kml::Error| refuse(format!("not KML: {}", one_line(&e.to_string()))))?;
    let mut out = Vec::new();
    walk(&kml, &mut out);
    Ok(out)
}

/// Whether `text` is well-formed XML whose elements all close, or where it is not: the
/// kml reader loops for ever on a document cut short.
fn well_formed(text: &str) -> Result<(), ImportError> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut open = 0usize;
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(_)) => open += 1,
            Ok(quick_xml::events::Event::End(_)) => open = open.saturating_sub(1),
            Ok(quick_xml::events::Event::Eof) if open == 0 => return Ok(()),
            Ok(quick_xml::events::Event::Eof) => {
                return refuse(
                    "not KML: the document ends before its elements close (a file cut short?)",
                )
            }
            Ok(_) => {}
            Err(e) => {
                return refuse(format!(
                    "not KML: {} at byte {}",
                    one_line(&e.to_string()),
                    reader.error_position()
                ))
            }
        }
    }
}

/// Every placemark under `kml`.
fn walk(kml: &Kml, out: &mut Vec<Feature>) {
    match kml {
        Kml::KmlDocument(document) => document.elements.iter().for_each(|k| walk(k, out)),
        Kml::Document { elements, .. } | Kml::Folder { elements, .. } => {
            elements.iter().for_each(|k| walk(k, out));
        }
        Kml::Placemark(placemark) => out.push(feature(placemark)),
        _ => {}
    }
}

fn feature(placemark: &Placemark) -> Feature {
    let mut properties = JsonObject::new();
    for element in &placemark.children {
        if element.name == "ExtendedData" {
            extended_data(element, &mut properties);
        }
    }
    if let Some(name) = placemark
        .name
        .as_deref()
        .map(str::trim)
        .filter(|n| !n.is_empty())
    {
        // An `id` or `name` of the data names the region; the placemark's name labels it.
        properties
            .entry("name".to_string())
            .or_insert_with(|| Value::from(name));
    }
    Feature {
        bbox: None,
        geometry: placemark
            .geometry
            .as_ref()
            .and_then(geometry)
            .map(GeoJsonGeometry::new),
        id: None,
        properties: Some(properties),
        foreign_members: None,
    }
}

/// `<Data name="..."><value>...</value></Data>` and `<SchemaData><SimpleData name="...">`.
fn extended_data(element: &Element, properties: &mut JsonObject) {
    for child in &element.children {
        match child.name.as_str() {
            "Data" => {
                let value = child
                    .children
                    .iter()
                    .find(|c| c.name == "value")
                    .and_then(|c| c.content.clone());
                if let (Some(name), Some(value)) = (child.attrs.get("name"), value) {
                    properties.insert(name.clone(), Value::from(value.trim()));
                }
            }
            "SchemaData" => {
                for data in child.children.iter().filter(|c| c.name == "SimpleData") {
                    if let (Some(name), Some(value)) = (data.attrs.get("name"), &data.content) {
                        properties.insert(name.clone(), Value::from(value.trim()));
                    }
                }
            }
            _ => {}
        }
    }
}

fn ring(ring: &LinearRing) -> Vec<Position> {
    ring.coords
        .iter()
        .map(|c| Position::from(vec![c.x, c.y]))
        .collect()
}

/// A KML geometry as GeoJSON's: a `MultiGeometry` of polygons a `MultiPolygon`, of one
/// kind else its first member (the import reads polygons and points).
fn geometry(g: &Geometry) -> Option<GeometryValue> {
    match g {
        Geometry::Point(p) => Some(GeometryValue::Point {
            coordinates: Position::from(vec![p.coord.x, p.coord.y]),
        }),
        Geometry::LineString(l) => Some(GeometryValue::LineString {
            coordinates: l
                .coords
                .iter()
                .map(|c| Position::from(vec![c.x, c.y]))
                .collect(),
        }),
        Geometry::LinearRing(r) => Some(GeometryValue::Polygon {
            coordinates: vec![ring(r)],
        }),
        Geometry::Polygon(p) => {
            let mut rings = vec![ring(&p.outer)];
            rings.extend(p.inner.iter().map(ring));
            Some(GeometryValue::Polygon { coordinates: rings })
        }
        Geometry::MultiGeometry(m) => {
            let parts: Vec<GeometryValue> = m.geometries.iter().filter_map(geometry).collect();
            let polygons: Vec<_> = parts
                .iter()
                .filter_map(|g| match g {
                    GeometryValue::Polygon { coordinates: rings } => Some(rings.clone()),
                    _ => None,
                })
                .collect();
            if !polygons.is_empty() && polygons.len() == parts.len() {
                Some(GeometryValue::MultiPolygon {
                    coordinates: polygons,
                })
            } else {
                parts.into_iter().next()
            }
        }
        Geometry::Element(_) => None,
        _ => None,
    }
}
