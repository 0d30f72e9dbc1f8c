//! An ESRI Shapefile as GeoJSON features in WGS84: each record's shape (polygons with
//! their holes, points, lines) and its `.dbf` attributes, every vertex reprojected from
//! the CRS the `.prj` names (`crate::crs`).

use std::io::Cursor;

use geojson::{Feature, Geometry, GeometryValue, JsonObject, Position};
use serde_json::Value;
use shapefile::dbase::FieldValue;
use shapefile::{PolygonRing, Shape};

use crate::crs::ToWgs84;
use crate::error::{one_line, refuse, ImportError};

/// A Shapefile's files, as bytes: the `.shp`, and the `.dbf` and `.prj` where they came.
#[derive(Debug, Clone)]
pub struct Files {
    pub shp: Vec<u8>,
    pub dbf: Option<Vec<u8>>,
    pub prj: Option<Vec<u8>>,
}

/// How vertices reach WGS84: through the `.prj`'s CRS, or as they are.
enum Frame {
    Crs(ToWgs84),
    Geographic,
}

impl Frame {
    fn lon_lat(&self, x: f64, y: f64) -> Result<Position, String> {
        match self {
            Frame::Crs(crs) => crs
                .convert([x, y])
                .map(|[lon, lat]| Position::from(vec![lon, lat])),
            Frame::Geographic => Ok(Position::from(vec![x, y])),
        }
    }
}

/// The features of `files`, saying in `notes` how their coordinates were read.
pub fn features(files: &Files, notes: &mut Vec<String>) -> Result<Vec<Feature>, ImportError> {
    let shapes = shapefile::ShapeReader::new(Cursor::new(files.shp.as_slice()))
        .and_then(|reader| reader.read())
        .or_else(|e| {
            refuse(format!(
                "the .shp cannot be read ({})",
                one_line(&e.to_string())
            ))
        })?;
    let records: Vec<Option<shapefile::dbase::Record>> = match &files.dbf {
        None => {
            notes.push("no .dbf beside the .shp: its shapes come without attributes".to_string());
            vec![None; shapes.len()]
        }
        Some(dbf) => shapefile::dbase::Reader::new(Cursor::new(dbf.as_slice()))
            .and_then(|mut reader| reader.read())
            .or_else(|e| {
                refuse(format!(
                    "the .dbf cannot be read ({})",
                    one_line(&e.to_string())
                ))
            })?
            .into_iter()
            .map(Some)
            .collect(),
    };
    let frame = match &files.prj {
        Some(prj) => {
            let text = String::from_utf8_lossy(prj);
            let crs = ToWgs84::from_prj(&text).map_err(ImportError::File)?;
            notes.push(format!(
                "reprojected from {} ({}) to WGS84",
                crs.name, crs.proj
            ));
            Frame::Crs(crs)
        }
        None => geographic_or_refuse(&shapes, notes)?,
    };
    shapes
        .into_iter()
        .zip(records.into_iter().chain(std::iter::repeat(None)))
        .map(|(shape, record)| {
            let geometry = geometry(shape, &frame).map_err(ImportError::File)?;
            Ok(Feature {
                bbox: None,
                geometry,
                id: None,
                properties: Some(record.map(attributes).unwrap_or_default()),
                foreign_members: None,
            })
        })
        .collect()
}

/// Without a `.prj`: geographic coordinates are taken as WGS84 (and said so); projected
/// ones are refused, since nothing says where on the Earth they lie.
fn geographic_or_refuse(shapes: &[Shape], notes: &mut Vec<String>) -> Result<Frame, ImportError> {
    let mut far = None;
    for shape in shapes {
        for [x, y] in vertices(shape) {
            if !(x.abs() <= 180.0 && y.abs() <= 90.0) {
                far = Some([x, y]);
                break;
            }
        }
    }
    match far {
        None => {
            notes.push(
                "no .prj beside the .shp: its coordinates are longitudes and latitudes, taken as WGS84"
                    .to_string(),
            );
            Ok(Frame::Geographic)
        }
        Some([x, y]) => refuse(format!(
            "the Shapefile has no .prj and its coordinates are not longitudes and latitudes ({x}, {y}): give its .prj beside it, or in the zip"
        )),
    }
}

/// Every vertex of a shape.
fn vertices(shape: &Shape) -> Vec<[f64; 2]> {
    match shape {
        Shape::Point(p) => vec![[p.x, p.y]],
        Shape::PointM(p) => vec![[p.x, p.y]],
        Shape::PointZ(p) => vec![[p.x, p.y]],
        Shape::Polygon(p) => p
            .rings()
            .iter()
            .flat_map(|r| r.points().iter().map(|q| [q.x, q.y]))
            .collect(),
        Shape::PolygonM(p) => p
            .rings()
            .iter()
            .flat_map(|r| r.points().iter().map(|q| [q.x, q.y]))
            .collect(),
        Shape::PolygonZ(p) => p
            .rings()
            .iter()
            .flat_map(|r| r.points().iter().map(|q| [q.x, q.y]))
            .collect(),
        Shape::Polyline(p) => p.parts().iter().flatten().map(|q| [q.x, q.y]).collect(),
        Shape::PolylineM(p) => p.parts().iter().flatten().map(|q| [q.x, q.y]).collect(),
        Shape::PolylineZ(p) => p.parts().iter().flatten().map(|q| [q.x, q.y]).collect(),
        _ => Vec::new(),
    }
}

/// Polygon rings as GeoJSON polygons: each outer ring starts one, its holes follow it.
fn polygons(rings: Vec<(bool, Vec<[f64; 2]>)>, frame: &Frame) -> Result<GeometryValue, String> {
    let mut polygons: Vec<Vec<Vec<Position>>> = Vec::new();
    for (outer, ring) in rings {
        let ring = ring
            .into_iter()
            .map(|[x, y]| frame.lon_lat(x, y))
            .collect::<Result<Vec<_>, _>>()?;
        match polygons.last_mut() {
            Some(polygon) if !outer => polygon.push(ring),
            _ => polygons.push(vec![ring]),
        }
    }
    Ok(if polygons.len() == 1 {
        GeometryValue::Polygon {
            coordinates: polygons.remove(0),
        }
    } else {
        GeometryValue::MultiPolygon {
            coordinates: polygons,
        }
    })
}

fn rings_of<P: Copy>(
    rings: &[PolygonRing<P>],
    xy: impl Fn(P) -> [f64; 2],
) -> Vec<(bool, Vec<[f64; 2]>)> {
    rings
        .iter()
        .map(|ring| {
            let outer = matches!(ring, PolygonRing::Outer(_));
            (outer, ring.points().iter().map(|&p| xy(p)).collect())
        })
        .collect()
}

/// A shape as a GeoJSON geometry (`None` for a null shape).
fn geometry(shape: Shape, frame: &Frame) -> Result<Option<Geometry>, String> {
    let point = |x: f64, y: f64| {
        frame
            .lon_lat(x, y)
            .map(|coordinates| GeometryValue::Point { coordinates })
    };
    let value = match shape {
        Shape::NullShape => return Ok(None),
        Shape::Point(p) => point(p.x, p.y)?,
        Shape::PointM(p) => point(p.x, p.y)?,
        Shape::PointZ(p) => point(p.x, p.y)?,
        Shape::Polygon(p) => polygons(rings_of(p.rings(), |q| [q.x, q.y]), frame)?,
        Shape::PolygonM(p) => polygons(rings_of(p.rings(), |q| [q.x, q.y]), frame)?,
        Shape::PolygonZ(p) => polygons(rings_of(p.rings(), |q| [q.x, q.y]), frame)?,
        other => {
            let line = vertices(&other)
                .into_iter()
                .map(|[x, y]| frame.lon_lat(x, y))
                .collect::<Result<Vec<_>, _>>()?;
            GeometryValue::LineString { coordinates: line }
        }
    };
    Ok(Some(Geometry::new(value)))
}

/// A `.dbf` record's fields as GeoJSON properties (names trimmed, empty fields null).
fn attributes(record: shapefile::dbase::Record) -> JsonObject {
    record
        .into_iter()
        .map(|(name, value)| {
            let json = match value {
                FieldValue::Character(Some(s)) | FieldValue::Memo(s) => {
                    Value::from(s.trim().to_string())
                }
                FieldValue::Numeric(Some(n)) | FieldValue::Double(n) | FieldValue::Currency(n) => {
                    serde_json::Number::from_f64(n).map_or(Value::Null, Value::Number)
                }
                FieldValue::Float(Some(f)) => {
                    serde_json::Number::from_f64(f64::from(f)).map_or(Value::Null, Value::Number)
                }
                FieldValue::Integer(i) => Value::from(i),
                FieldValue::Logical(Some(b)) => Value::from(b),
                FieldValue::Date(Some(d)) => Value::from(d.to_string()),
                _ => Value::Null,
            };
            (name.trim().to_string(), json)
        })
        .collect()
}
