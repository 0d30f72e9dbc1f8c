//! The GeoJSON import: regions drawn in a GIS or on a web map (RFC 7946, WGS84
//! `[lon, lat]`) read into an instance, with a report of every feature skipped or adjusted.
//!
//! What a file may hold, feature by feature:
//!
//! - A `Polygon` is a region; a `MultiPolygon` is one region per part, ids suffixed `-1`,
//!   `-2`, ... when it has several. Properties: `degradation` (required, a number in
//!   `[0, 1]`), `circles` (a positive integer; without it, [`shape::circles_for_area`] of
//!   the polygon's area), `priority` (a positive number), `id` or `name` (the region id;
//!   else the feature's own `id`; else `r<feature number>`). Interior rings (holes) are
//!   ignored and reported. The polygon is checked with [`shape::validate`]; a region gets
//!   its polygon counter-clockwise in local metres, and its centroid as `x, y`.
//! - A `Point` whose `role`, `kind` or `name` is `depot` or `landing` (also `landing site`)
//!   is the depot or the landing site. A `Point` with a `degradation` is a region without a
//!   polygon; it needs `circles`.
//! - A `Polygon` or `MultiPolygon` whose `kind` is `no-fly` is a no-fly zone (its `id`,
//!   `name` and `margin_m` kept), one whose `kind` is `boundary` the field's boundary
//!   (docs/AIRSPACE.md); the file's zones and boundary replace the base's.
//! - What Sward's own export writes is read back: regions (`kind: region`, with `weight`
//!   standing for a priority when it differs from the ecological weight), the depot and
//!   landing points, and the origin it records; its routes and stops are skipped.
//! - Anything else (other geometries, features without geometry) is skipped.
//!
//! The frame: the base instance's origin when it has one; else the origin recorded by
//! Sward's export (exact, where the depot point is rounded to 7 decimals); else the depot
//! point; else the first region's centroid, which then becomes the depot. A depot point
//! away from an origin that was given is reported and not used: the depot is the frame's
//! origin by definition. Fleet, physics, name and (unless the file gives one) landing site
//! come from the base instance; its regions are replaced.

use std::collections::BTreeSet;
use std::fmt;

use geojson::{Feature, Geometry, GeometryValue, JsonObject, JsonValue, Position};
use thiserror::Error;

use crate::airspace::NoFlyZone;
use crate::geo::LocalFrame;
use crate::model::{GeoOrigin, Instance, Point, Region, ELIGIBLE_MIN};
use crate::shape;

/// The farthest a vertex may lie from the depot: the tangent plane is accurate to a
/// decimetre over 10 km, and no seeding flight reaches 100 km, so a farther point is a
/// mistake (a wrong origin, or a file in another coordinate system).
pub const MAX_DISTANCE_M: f64 = 100_000.0;

/// A depot point within this distance of the origin in use is the same depot.
const SAME_PLACE_M: f64 = 1.0;

/// The most vertices a polygon may have: the self-intersection check is quadratic, and a
/// drawn field has tens of vertices, a surveyed one hundreds.
pub const MAX_VERTICES: usize = 10_000;

/// How many skipped features [`ImportReport::summary`] names before it only counts.
const SUMMARY_NAMES: usize = 3;

/// An imported instance and what the import did.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    pub instance: Instance,
    pub report: ImportReport,
}

/// Where the local frame's origin (the depot) came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Georeference {
    /// The base instance's origin.
    Base,
    /// The origin that Sward's export records in the file.
    SwardExport,
    /// The file's depot point.
    DepotPoint,
    /// Neither origin nor depot point: the first region's centroid became the depot.
    FirstRegion,
}

impl fmt::Display for Georeference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Georeference::Base => "the base instance's origin",
            Georeference::SwardExport => "the origin recorded by Sward's export",
            Georeference::DepotPoint => "the depot point",
            Georeference::FirstRegion => {
                "the first region's centroid (no origin and no depot point given)"
            }
        })
    }
}

/// What happened to a feature that was not imported as it stood.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoteKind {
    /// It gave no region (nor depot or landing site).
    Skipped,
    /// It gave a region, changed as the reason says.
    Adjusted,
}

/// One skipped or adjusted feature (or `MultiPolygon` part).
#[derive(Debug, Clone, PartialEq)]
pub struct ImportNote {
    /// The feature's index in the file, from 0 (messages count from 1).
    pub feature: usize,
    /// Its id or name, when it has one.
    pub name: Option<String>,
    pub kind: NoteKind,
    /// One line, e.g. "degradation 1.7 out of [0, 1]".
    pub reason: String,
}

impl fmt::Display for ImportNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "feature {}", self.feature + 1)?;
        if let Some(name) = &self.name {
            write!(f, " ({name})")?;
        }
        write!(f, ": {}", self.reason)
    }
}

/// What an import did: counts, the frame, and a note per skipped or adjusted feature.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportReport {
    /// Features in the file.
    pub features: usize,
    /// Regions imported.
    pub regions: usize,
    /// Features (or `MultiPolygon` parts) that gave nothing.
    pub skipped: usize,
    /// Regions imported with a change (a hole ignored, an id renamed, ...).
    pub adjusted: usize,
    /// Where the origin came from; `None` only when nothing in the file could place it.
    pub georeference: Option<Georeference>,
    /// Whether the file set the landing site.
    pub landing_from_file: bool,
    pub notes: Vec<ImportNote>,
}

impl ImportReport {
    /// The notes of one kind.
    pub fn notes_of(&self, kind: NoteKind) -> impl Iterator<Item = &ImportNote> {
        self.notes.iter().filter(move |n| n.kind == kind)
    }

    /// The report in one line: "imported 5 regions, skipped 2: feature 3 (r4): missing
    /// degradation; feature 6: unsupported geometry LineString; origin: the depot point".
    pub fn summary(&self) -> String {
        let mut line = format!("imported {}", plural(self.regions, "region"));
        if self.adjusted > 0 {
            line.push_str(&format!(", adjusted {}", self.adjusted));
        }
        line.push_str(&format!(", skipped {}", self.skipped));
        if self.skipped > 0 {
            line.push_str(": ");
            line.push_str(&self.skip_list());
        }
        if let Some(g) = self.georeference {
            line.push_str(&format!("; origin: {g}"));
        }
        line
    }

    /// The skipped features, the first few named.
    fn skip_list(&self) -> String {
        let named: Vec<String> = self
            .notes_of(NoteKind::Skipped)
            .take(SUMMARY_NAMES)
            .map(ToString::to_string)
            .collect();
        let mut list = named.join("; ");
        if self.skipped > named.len() {
            list.push_str(&format!("; and {} more", self.skipped - named.len()));
        }
        list
    }
}

fn plural(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// Why a file was refused as a whole; one line each.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImportError {
    #[error("not a JSON file: {0}")]
    NotJson(String),
    #[error("not GeoJSON: {0}")]
    NotGeoJson(String),
    #[error("the base instance's origin ({lon}, {lat}) is not a longitude and latitude")]
    BadOrigin { lon: f64, lat: f64 },
    #[error("no region to import: {}", no_region_reason(.0))]
    NoRegions(Box<ImportReport>),
    #[error("the imported field is not a valid instance: {0}")]
    Invalid(String),
}

fn no_region_reason(report: &ImportReport) -> String {
    if report.features == 0 {
        "the file holds no features".to_string()
    } else {
        format!(
            "skipped {} of {}: {}",
            report.skipped,
            plural(report.features, "feature"),
            report.skip_list()
        )
    }
}

/// The error text of a dependency, on one line.
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Whether `o` may be an origin: the one rule of files, flags and exports.
fn valid_origin(o: GeoOrigin) -> bool {
    o.problem().is_none()
}

/// How near two longitudes or latitudes are the same, degrees: the export writes 7
/// decimals, and both halves of a cut write its crossing points alike.
const SAME_DEGREES: f64 = 1e-9;

/// The parts of a polygon that an export cut at the antimeridian (RFC 7946 3.1.9, as
/// Sward's export and GDAL's write them) joined back: the part written at -180 is moved
/// by 360°, then two parts that share an edge along longitude 180, each the other's way
/// round, become one ring (their outer rings: the import reads no holes). `None` when the
/// polygon touches no antimeridian or no part joins another.
fn joined_at_antimeridian(parts: &[Vec<Vec<Position>>]) -> Option<Vec<Vec<Vec<Position>>>> {
    if parts.len() < 2 {
        return None;
    }
    let on_cut = |lon: f64| (lon.abs() - 180.0).abs() <= SAME_DEGREES;
    let mut rings: Vec<Vec<[f64; 2]>> = Vec::with_capacity(parts.len());
    for part in parts {
        let mut ring: Vec<[f64; 2]> = part
            .first()?
            .iter()
            .filter_map(|p| match p.as_slice() {
                [lon, lat, ..] => Some([*lon, *lat]),
                _ => None,
            })
            .collect();
        if ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        // The eastern half, written from -180: carried past 180.
        if ring.iter().any(|p| on_cut(p[0]) && p[0] < 0.0) && ring.iter().all(|p| p[0] <= 0.0) {
            for p in &mut ring {
                p[0] += 360.0;
            }
        }
        rings.push(ring);
    }
    if !rings.iter().flatten().any(|p| on_cut(p[0])) {
        return None;
    }
    let before = rings.len();
    while let Some(merged) = merge_one_pair(&mut rings) {
        rings.push(merged);
    }
    if rings.len() == before {
        return None;
    }
    Some(
        rings
            .into_iter()
            .map(|mut ring| {
                if let Some(&first) = ring.first() {
                    ring.push(first);
                }
                // Back within [-180, 180]: the local frame joins the two sides itself.
                let wrap = |lon: f64| if lon > 180.0 { lon - 360.0 } else { lon };
                vec![ring
                    .into_iter()
                    .map(|p| Position::from(vec![wrap(p[0]), p[1]]))
                    .collect()]
            })
            .collect(),
    )
}

/// Finds two rings of `rings` that share an edge on longitude 180 (one's `p → q`, the
/// other's `q → p`), removes them and returns their union; `None` when no two do.
fn merge_one_pair(rings: &mut Vec<Vec<[f64; 2]>>) -> Option<Vec<[f64; 2]>> {
    let same = |a: [f64; 2], b: [f64; 2]| {
        (a[0] - b[0]).abs() <= SAME_DEGREES && (a[1] - b[1]).abs() <= SAME_DEGREES
    };
    let on_cut = |p: [f64; 2]| (p[0] - 180.0).abs() <= SAME_DEGREES;
    for i in 0..rings.len() {
        for j in 0..rings.len() {
            if i == j {
                continue;
            }
            let (a, b) = (&rings[i], &rings[j]);
            let (n, m) = (a.len(), b.len());
            for k in 0..n {
                let (p, q) = (a[k], a[(k + 1) % n]);
                if !(on_cut(p) && on_cut(q)) {
                    continue;
                }
                let Some(l) = (0..m).find(|&l| same(b[l], q) && same(b[(l + 1) % m], p)) else {
                    continue;
                };
                // From q round `a` to p, then from p round `b` to q, the shared edge out.
                let mut merged: Vec<[f64; 2]> = (1..=n).map(|t| a[(k + t) % n]).collect();
                merged.extend((2..m).map(|t| b[(l + t) % m]));
                let (hi, lo) = if i > j { (i, j) } else { (j, i) };
                rings.remove(hi);
                rings.remove(lo);
                return Some(merged);
            }
        }
    }
    None
}

/// A feature's role in the file, from its geometry and properties.
enum Role {
    Depot(Position),
    Landing(Position),
    /// Polygons (outer ring first), and whether they came as a `MultiPolygon`.
    Polygons(Vec<Vec<Vec<Position>>>, bool),
    /// A no-fly zone's polygons (`"kind": "no-fly"`, docs/AIRSPACE.md).
    Zone(Vec<Vec<Vec<Position>>>),
    /// The boundary's polygon (`"kind": "boundary"`).
    Boundary(Vec<Vec<Vec<Position>>>),
    PointRegion(Position),
    Skip(String),
}

/// A feature, read.
struct Entry {
    index: usize,
    label: Option<String>,
    id: Option<String>,
    properties: JsonObject,
    role: Role,
}

impl Entry {
    /// The region id the file asks for, or `r<feature number>`.
    fn wanted_id(&self) -> String {
        self.id
            .clone()
            .unwrap_or_else(|| format!("r{}", self.index + 1))
    }
}

/// A property as text: strings as they are, numbers written out.
fn text_of(value: Option<&JsonValue>) -> Option<String> {
    match value? {
        JsonValue::String(s) if !s.trim().is_empty() => Some(s.trim().to_string()),
        JsonValue::Number(n) => Some(n.to_string()),
        _ => None,
    }
}

fn feature_id(feature: &Feature) -> Option<String> {
    match feature.id.as_ref()? {
        geojson::feature::Id::String(s) if !s.trim().is_empty() => Some(s.trim().to_string()),
        geojson::feature::Id::Number(n) => Some(n.to_string()),
        geojson::feature::Id::String(_) => None,
    }
}

/// What the `role`, `kind` or `name` property says a point is.
fn point_role(properties: &JsonObject) -> Option<bool> {
    ["role", "kind", "name"].iter().find_map(|key| {
        let value = properties.get(*key)?.as_str()?.trim().to_ascii_lowercase();
        match value.as_str() {
            "depot" => Some(true),
            "landing" | "landing site" => Some(false),
            _ => None,
        }
    })
}

fn read_entry(index: usize, feature: Result<Feature, String>) -> Entry {
    let feature = match feature {
        Ok(f) => f,
        Err(reason) => {
            return Entry {
                index,
                label: None,
                id: None,
                properties: JsonObject::new(),
                role: Role::Skip(reason),
            }
        }
    };
    let id_of_feature = feature_id(&feature);
    let properties = feature.properties.unwrap_or_default();
    let id = text_of(properties.get("id"))
        .or(id_of_feature)
        .or_else(|| text_of(properties.get("name")));
    let label = text_of(properties.get("name")).or_else(|| id.clone());
    let kind = properties.get("kind").and_then(JsonValue::as_str);
    let role = match feature.geometry.map(|g| g.value) {
        None => Role::Skip("the feature has no geometry".to_string()),
        Some(GeometryValue::Point { coordinates }) => match point_role(&properties) {
            Some(true) => Role::Depot(coordinates),
            Some(false) => Role::Landing(coordinates),
            None if properties.contains_key("degradation") => Role::PointRegion(coordinates),
            None if kind == Some("stop") => Role::Skip("a plan's stop, not a region".to_string()),
            None => Role::Skip(
                "a Point that is not the depot, the landing site or a region (no degradation)"
                    .to_string(),
            ),
        },
        Some(GeometryValue::Polygon { coordinates }) => {
            polygon_role(kind, vec![coordinates], false)
        }
        Some(GeometryValue::MultiPolygon { coordinates }) => polygon_role(kind, coordinates, true),
        Some(GeometryValue::LineString { .. }) if kind == Some("route") => {
            Role::Skip("a plan's route, not a region".to_string())
        }
        Some(other) => Role::Skip(format!("unsupported geometry {}", other.type_name())),
    };
    Entry {
        index,
        label,
        id,
        properties,
        role,
    }
}

/// What a feature's polygons are, by its `kind`: no-fly zones, the boundary, else regions.
fn polygon_role(kind: Option<&str>, parts: Vec<Vec<Vec<Position>>>, multi: bool) -> Role {
    match kind.map(|k| k.trim().to_ascii_lowercase()).as_deref() {
        Some("no-fly" | "no_fly" | "nofly") => Role::Zone(parts),
        Some("boundary") => Role::Boundary(parts),
        _ => Role::Polygons(parts, multi),
    }
}

/// A GeoJSON document, read.
struct Document {
    /// Each feature read on its own, so that one malformed feature is skipped rather than
    /// failing the file.
    features: Vec<Result<Feature, String>>,
    /// The origin Sward's export recorded, if any.
    recorded_origin: Option<GeoOrigin>,
}

/// The features of a GeoJSON document, whichever of its three forms it takes.
fn read_document(value: JsonValue) -> Result<Document, ImportError> {
    let JsonValue::Object(mut object) = value else {
        return Err(ImportError::NotGeoJson(format!(
            "expected a GeoJSON object, found {}",
            json_kind(&value)
        )));
    };
    let recorded = object
        .get("sward")
        .and_then(|s| s.get("origin"))
        .and_then(|o| {
            Some(GeoOrigin {
                lon: o.get("lon")?.as_f64()?,
                lat: o.get("lat")?.as_f64()?,
            })
        })
        .filter(|&o| valid_origin(o));
    let kind = match object.get("type") {
        Some(JsonValue::String(s)) => s.clone(),
        _ => {
            return Err(ImportError::NotGeoJson(
                "the JSON object has no \"type\" member".to_string(),
            ))
        }
    };
    let features = match kind.as_str() {
        "FeatureCollection" => match object.remove("features") {
            Some(JsonValue::Array(items)) => items
                .into_iter()
                .map(|item| {
                    serde_json::from_value::<Feature>(item).map_err(|e| {
                        format!("not a valid GeoJSON feature: {}", one_line(&e.to_string()))
                    })
                })
                .collect(),
            _ => {
                return Err(ImportError::NotGeoJson(
                    "a FeatureCollection needs a \"features\" array".to_string(),
                ))
            }
        },
        "Feature" => vec![Ok(serde_json::from_value::<Feature>(JsonValue::Object(
            object,
        ))
        .map_err(|e| ImportError::NotGeoJson(one_line(&e.to_string())))?)],
        "Point" | "MultiPoint" | "LineString" | "MultiLineString" | "Polygon" | "MultiPolygon"
        | "GeometryCollection" => {
            let geometry = serde_json::from_value::<Geometry>(JsonValue::Object(object))
                .map_err(|e| ImportError::NotGeoJson(one_line(&e.to_string())))?;
            vec![Ok(Feature {
                geometry: Some(geometry),
                ..Feature::default()
            })]
        }
        other => {
            return Err(ImportError::NotGeoJson(format!(
                "unknown GeoJSON type {other:?}"
            )))
        }
    };
    Ok(Document {
        features,
        recorded_origin: recorded,
    })
}

fn json_kind(value: &JsonValue) -> &'static str {
    match value {
        JsonValue::Null => "null",
        JsonValue::Bool(_) => "a boolean",
        JsonValue::Number(_) => "a number",
        JsonValue::String(_) => "a string",
        JsonValue::Array(_) => "an array",
        JsonValue::Object(_) => "an object",
    }
}

/// A position as `[lon, lat]` in degrees, or why it is not one.
fn lon_lat(position: &Position) -> Result<[f64; 2], String> {
    match position.as_slice() {
        [lon, lat, ..]
            if lon.is_finite() && lat.is_finite() && lon.abs() <= 180.0 && lat.abs() <= 90.0 =>
        {
            Ok([*lon, *lat])
        }
        [lon, lat, ..] => Err(format!(
            "position [{lon}, {lat}] is not a longitude and latitude in degrees (GeoJSON is WGS84)"
        )),
        _ => Err("a position needs a longitude and a latitude".to_string()),
    }
}

/// A position in the local frame, checked to lie within [`MAX_DISTANCE_M`] of the depot
/// over the ground (the tangent plane alone would fold a point beyond it, up to the
/// antipode, back near the depot).
fn local(frame: &LocalFrame, position: &Position) -> Result<Point, String> {
    let lon_lat = lon_lat(position)?;
    let d = frame.ground_distance_m(lon_lat);
    let p = frame.to_local(lon_lat);
    if d.is_finite() && d <= MAX_DISTANCE_M && p.distance(Point::ORIGIN) <= MAX_DISTANCE_M {
        Ok(p)
    } else {
        Err(format!(
            "it lies {:.0} km from the depot, beyond the {:.0} km a local frame covers",
            d / 1000.0,
            MAX_DISTANCE_M / 1000.0
        ))
    }
}

/// An outer ring in the local frame, the closing vertex dropped (compared in degrees, so
/// that a closed ring loses it exactly).
fn local_ring(frame: &LocalFrame, ring: &[Position]) -> Result<Vec<[f64; 2]>, String> {
    let mut ring = ring;
    if ring.len() > 1 && ring.first().map(Position::as_slice) == ring.last().map(Position::as_slice)
    {
        ring = &ring[..ring.len() - 1];
    }
    if ring.len() > MAX_VERTICES {
        return Err(format!(
            "the polygon has {} vertices, more than the {MAX_VERTICES} an import takes",
            ring.len()
        ));
    }
    ring.iter()
        .map(|p| local(frame, p).map(|q| [q.x, q.y]))
        .collect()
}

/// A region's centroid in degrees, from a provisional frame at its first vertex: the
/// origin of last resort.
fn centroid_origin(entry: &Entry) -> Option<GeoOrigin> {
    let ring = match &entry.role {
        Role::PointRegion(p) => return lon_lat(p).ok().map(|[lon, lat]| GeoOrigin { lon, lat }),
        Role::Polygons(parts, _) => parts.first()?.first()?,
        _ => return None,
    };
    let [lon, lat] = lon_lat(ring.first()?).ok()?;
    let frame = LocalFrame::new(GeoOrigin { lon, lat });
    let local = local_ring(&frame, ring).ok()?;
    let [x, y] = shape::centroid(&local);
    let [lon, lat] = frame.to_lon_lat(Point::new(x, y));
    Some(GeoOrigin { lon, lat }).filter(|&o| valid_origin(o))
}

/// The region properties shared by all parts of a feature, or why there is no region.
struct Attributes {
    degradation: f64,
    circles: Option<u32>,
    priority: Option<f64>,
}

fn positive_integer(value: &JsonValue) -> Option<u32> {
    let v = value.as_f64()?;
    (v.fract() == 0.0 && v >= 1.0 && v <= f64::from(crate::model::limits::MAX_CIRCLES_PER_REGION))
        .then_some(v as u32)
}

fn attributes(entry: &Entry, notes: &mut Vec<String>) -> Result<Attributes, String> {
    let p = &entry.properties;
    // A layer export writes `degrad`, which a Shapefile's ten characters hold.
    let degradation = match p.get("degradation").or_else(|| p.get("degrad")) {
        None | Some(JsonValue::Null) => return Err("missing degradation".to_string()),
        Some(v) => match v.as_f64() {
            None => return Err(format!("degradation {v} is not a number")),
            Some(l) if !(0.0..=1.0).contains(&l) => {
                return Err(format!("degradation {l} out of [0, 1]"))
            }
            Some(l) => l,
        },
    };
    let circles = match p.get("circles") {
        None | Some(JsonValue::Null) => None,
        Some(v) => match positive_integer(v) {
            Some(c) => Some(c),
            None => {
                notes.push(format!(
                    "circles {v} is not a positive integer (at most 1000000); counted from the area"
                ));
                None
            }
        },
    };
    let mut priority = match p.get("priority") {
        None | Some(JsonValue::Null) => None,
        Some(v) => match v.as_f64() {
            Some(w) if w.is_finite() && w > 0.0 && w <= crate::model::limits::MAX_QUANTITY => {
                Some(w)
            }
            _ => {
                notes.push(format!(
                    "priority {v} is not a positive number (at most 1e15); ignored"
                ));
                None
            }
        },
    };
    // Sward's export writes the weight, which is the priority when one was given.
    if priority.is_none() && p.get("kind").and_then(JsonValue::as_str) == Some("region") {
        let ecological = 1.0 + (degradation - ELIGIBLE_MIN);
        if let Some(w) = p.get("weight").and_then(JsonValue::as_f64) {
            if w.is_finite()
                && w > 0.0
                && w <= crate::model::limits::MAX_QUANTITY
                && (w - ecological).abs() > 1e-9 * ecological.abs().max(1.0)
            {
                priority = Some(w);
            }
        }
    }
    Ok(Attributes {
        degradation,
        circles,
        priority,
    })
}

/// Gives each region an id of its own, renaming a repeat with a suffix.
struct Ids(BTreeSet<String>);

impl Ids {
    fn claim(&mut self, wanted: String) -> (String, bool) {
        if self.0.insert(wanted.clone()) {
            return (wanted, false);
        }
        let mut k = 2;
        loop {
            let candidate = format!("{wanted}-{k}");
            if self.0.insert(candidate.clone()) {
                return (candidate, true);
            }
            k += 1;
        }
    }
}

/// Imports a GeoJSON document (a `FeatureCollection`, a single `Feature` or a bare
/// geometry) into a copy of `base`, whose regions it replaces; see the module doc for what
/// the file may hold. Never panics: a file that is not GeoJSON, or that yields no region,
/// is an [`ImportError`] of one line.
pub fn import(text: &str, base: &Instance) -> Result<Imported, ImportError> {
    // A leading UTF-8 byte order mark is skipped, as the instance reader skips it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value: JsonValue =
        serde_json::from_str(text).map_err(|e| ImportError::NotJson(one_line(&e.to_string())))?;
    let Document {
        features,
        recorded_origin,
    } = read_document(value)?;
    let entries: Vec<Entry> = features
        .into_iter()
        .enumerate()
        .map(|(i, f)| read_entry(i, f))
        .collect();

    let first_depot = entries
        .iter()
        .position(|e| matches!(e.role, Role::Depot(_)));
    let chosen = choose_origin(base, recorded_origin, &entries, first_depot)?;
    let mut report = ImportReport {
        features: entries.len(),
        regions: 0,
        skipped: 0,
        adjusted: 0,
        georeference: chosen.map(|(_, g)| g),
        landing_from_file: false,
        notes: Vec::new(),
    };
    let Some((origin, georeference)) = chosen else {
        for entry in &entries {
            let reason = match &entry.role {
                Role::Skip(reason) => reason.clone(),
                _ => "no valid longitude and latitude to place the depot".to_string(),
            };
            report.skip(entry, None, reason);
        }
        return Err(ImportError::NoRegions(Box::new(report)));
    };
    let mut placing = Placing {
        frame: LocalFrame::new(origin),
        radius: base.physics.circle_radius_m,
        first_depot,
        georeference,
        ids: Ids(BTreeSet::new()),
        regions: Vec::new(),
        zones: Vec::new(),
        zone_ids: Ids(BTreeSet::new()),
        boundary: None,
        landing: None,
        report,
    };
    for entry in &entries {
        placing.place(entry);
    }
    let Placing {
        regions,
        landing,
        zones,
        boundary,
        mut report,
        ..
    } = placing;

    report.regions = regions.len();
    if regions.is_empty() {
        return Err(ImportError::NoRegions(Box::new(report)));
    }
    let mut instance = base.clone();
    instance.origin = Some(origin);
    instance.regions = regions;
    instance.airspace = crate::airspace::Airspace {
        no_fly: zones,
        boundary,
    };
    if let Some(l) = landing {
        instance.landing = Some(l);
        report.landing_from_file = true;
    }
    // What the features left to check as a whole (counts, limits, the landing site).
    instance
        .check()
        .map_err(|e| ImportError::Invalid(e.to_string()))?;
    Ok(Imported { instance, report })
}

/// Where the depot lies, and what said so: the base's origin, then the one a Sward export
/// recorded, then the first depot point, then the first region's centroid.
fn choose_origin(
    base: &Instance,
    recorded_origin: Option<GeoOrigin>,
    entries: &[Entry],
    first_depot: Option<usize>,
) -> Result<Option<(GeoOrigin, Georeference)>, ImportError> {
    let depot_origin = first_depot.and_then(|k| match &entries[k].role {
        Role::Depot(p) => lon_lat(p).ok().map(|[lon, lat]| GeoOrigin { lon, lat }),
        _ => None,
    });
    Ok(if let Some(o) = base.origin {
        if !valid_origin(o) {
            return Err(ImportError::BadOrigin {
                lon: o.lon,
                lat: o.lat,
            });
        }
        Some((o, Georeference::Base))
    } else if let Some(o) = recorded_origin {
        Some((o, Georeference::SwardExport))
    } else if let Some(o) = depot_origin.filter(|&o| valid_origin(o)) {
        Some((o, Georeference::DepotPoint))
    } else {
        entries
            .iter()
            .find_map(centroid_origin)
            .map(|o| (o, Georeference::FirstRegion))
    })
}

/// The features placed in the local frame one by one: the regions and the landing site
/// found so far, the ids taken, and the report of what was skipped or adjusted.
struct Placing {
    frame: LocalFrame,
    radius: f64,
    first_depot: Option<usize>,
    georeference: Georeference,
    ids: Ids,
    regions: Vec<Region>,
    zones: Vec<NoFlyZone>,
    zone_ids: Ids,
    boundary: Option<Vec<[f64; 2]>>,
    landing: Option<Point>,
    report: ImportReport,
}

impl Placing {
    fn place(&mut self, entry: &Entry) {
        match &entry.role {
            Role::Skip(reason) => self.report.skip(entry, None, reason.clone()),
            Role::Depot(position) => self.depot(entry, position),
            Role::Landing(position) => self.landing(entry, position),
            Role::PointRegion(position) => self.point_region(entry, position),
            Role::Polygons(parts, multi) => self.polygons(entry, parts, *multi),
            Role::Zone(parts) => self.zones(entry, parts),
            Role::Boundary(parts) => self.boundary(entry, parts),
        }
    }

    /// A no-fly zone per polygon (ids suffixed `-1`, `-2`, ... for several parts): its
    /// `id`, `name` and `margin_m` kept; holes ignored and reported.
    fn zones(&mut self, entry: &Entry, parts: &[Vec<Vec<Position>>]) {
        let joined = joined_at_antimeridian(parts);
        let parts = joined.as_deref().unwrap_or(parts);
        let base_id = entry
            .id
            .clone()
            .unwrap_or_else(|| format!("z{}", entry.index + 1));
        let margin_m = entry
            .properties
            .get("margin_m")
            .and_then(JsonValue::as_f64)
            .filter(|m| m.is_finite() && *m >= 0.0);
        for (k, rings) in parts.iter().enumerate() {
            let wanted = if parts.len() > 1 {
                format!("{base_id}-{}", k + 1)
            } else {
                base_id.clone()
            };
            let polygon = match self.airspace_ring(rings) {
                Ok(polygon) => polygon,
                Err(reason) => {
                    self.report.skip(entry, Some(&wanted), reason);
                    continue;
                }
            };
            let (id, renamed) = self.zone_ids.claim(wanted.clone());
            let mut adjustments = Vec::new();
            if renamed {
                adjustments.push(format!("zone id {wanted} is used twice; renamed {id}"));
            }
            if rings.len() > 1 {
                adjustments.push("holes ignored: the zone is its outer ring".to_string());
            }
            self.report.adjust(entry, Some(&id), &adjustments);
            self.zones.push(NoFlyZone {
                id,
                name: text_of(entry.properties.get("name")).filter(|n| *n != base_id),
                margin_m,
                polygon,
            });
        }
    }

    /// The boundary: the first boundary polygon; a second one is skipped, saying why.
    fn boundary(&mut self, entry: &Entry, parts: &[Vec<Vec<Position>>]) {
        if self.boundary.is_some() || parts.len() != 1 {
            let reason = if parts.len() == 1 {
                "a second boundary; the first is the field's"
            } else {
                "a boundary of several polygons; a field has one"
            };
            return self.report.skip(entry, None, reason.to_string());
        }
        match self.airspace_ring(&parts[0]) {
            Ok(polygon) => self.boundary = Some(polygon),
            Err(reason) => self.report.skip(entry, None, reason),
        }
    }

    /// A zone's or the boundary's outer ring in the local frame: a simple ring of at least
    /// the least area a zone has, counter-clockwise.
    fn airspace_ring(&self, rings: &[Vec<Position>]) -> Result<Vec<[f64; 2]>, String> {
        let outer = rings
            .first()
            .ok_or_else(|| "a polygon without coordinates".to_string())?;
        let ring = local_ring(&self.frame, outer)?;
        let least_radius_m =
            (crate::model::limits::MIN_POLYGON_AREA_M2 / std::f64::consts::PI).sqrt();
        shape::validate(&ring, least_radius_m).map_err(|e| e.to_string())?;
        Ok(shape::counter_clockwise(&shape::dedup_ring(&ring)))
    }

    /// A depot point: the first one is the depot (where it placed the frame, or where the
    /// frame's origin already lies); any other is skipped, saying why.
    fn depot(&mut self, entry: &Entry, position: &Position) {
        let georeference = self.georeference;
        if Some(entry.index) != self.first_depot {
            self.report.skip(
                entry,
                None,
                "a second depot point; the first is the depot".to_string(),
            );
            return;
        }
        if georeference == Georeference::DepotPoint {
            return;
        }
        match local(&self.frame, position) {
            Ok(p) if p.distance(Point::ORIGIN) <= SAME_PLACE_M => {}
            Ok(p) => self.report.skip(
                entry,
                None,
                format!(
                    "the depot point lies {:.0} m from {georeference}, which stays the depot",
                    p.distance(Point::ORIGIN)
                ),
            ),
            Err(reason) => self
                .report
                .skip(entry, None, format!("depot point: {reason}")),
        }
    }

    fn landing(&mut self, entry: &Entry, position: &Position) {
        if self.landing.is_some() {
            self.report.skip(
                entry,
                None,
                "a second landing point; the first is the landing site".to_string(),
            );
            return;
        }
        match local(&self.frame, position) {
            Ok(p) => self.landing = Some(p),
            Err(reason) => self
                .report
                .skip(entry, None, format!("landing point: {reason}")),
        }
    }

    fn point_region(&mut self, entry: &Entry, position: &Position) {
        let mut adjustments = Vec::new();
        let attrs = match attributes(entry, &mut adjustments) {
            Ok(a) => a,
            Err(reason) => return self.report.skip(entry, None, reason),
        };
        let Some(circles) = attrs.circles else {
            return self.report.skip(
                entry,
                None,
                "a Point region needs circles (a point has no area to count them from)".to_string(),
            );
        };
        let p = match local(&self.frame, position) {
            Ok(p) => p,
            Err(reason) => return self.report.skip(entry, None, reason),
        };
        let id = self.claim(entry.wanted_id(), &mut adjustments);
        self.report.adjust(entry, Some(&id), &adjustments);
        self.regions.push(Region {
            id,
            x: p.x,
            y: p.y,
            degradation: attrs.degradation,
            circles,
            priority: attrs.priority,
            polygon: None,
        });
    }

    /// A Polygon, or each part of a MultiPolygon (ids suffixed `-1`, `-2`, ...), as a
    /// region of its outer ring.
    fn polygons(&mut self, entry: &Entry, parts: &[Vec<Vec<Position>>], multi: bool) {
        let mut shared = Vec::new();
        let attrs = match attributes(entry, &mut shared) {
            Ok(a) => a,
            Err(reason) => return self.report.skip(entry, None, reason),
        };
        // The halves of a region that an export cut at the antimeridian are one region.
        let joined = joined_at_antimeridian(parts);
        if let Some(whole) = &joined {
            shared.push(format!(
                "its {} parts cut at the antimeridian joined into {}",
                parts.len(),
                whole.len()
            ));
        }
        let parts = joined.as_deref().unwrap_or(parts);
        let base_id = entry.wanted_id();
        let suffixed = multi && parts.len() > 1;
        if parts.is_empty() {
            self.report
                .skip(entry, None, "a MultiPolygon without polygons".to_string());
        }
        for (k, rings) in parts.iter().enumerate() {
            let wanted = if suffixed {
                format!("{base_id}-{}", k + 1)
            } else {
                base_id.clone()
            };
            let part = suffixed.then_some(wanted.as_str());
            let polygon = match self.outer_ring(rings) {
                Ok(polygon) => polygon,
                Err(reason) => {
                    self.report.skip(entry, part, reason);
                    continue;
                }
            };
            let [x, y] = shape::centroid(&polygon);
            let circles = attrs
                .circles
                .unwrap_or_else(|| shape::circles_for_area(shape::area_m2(&polygon), self.radius));
            let mut adjustments = shared.clone();
            if rings.len() > 1 {
                adjustments.push(format!(
                    "{} ignored: the region is its outer ring",
                    if rings.len() == 2 {
                        "1 hole".to_string()
                    } else {
                        format!("{} holes", rings.len() - 1)
                    }
                ));
            }
            let id = self.claim(wanted, &mut adjustments);
            self.report.adjust(entry, Some(&id), &adjustments);
            self.regions.push(Region {
                id,
                x,
                y,
                degradation: attrs.degradation,
                circles,
                priority: attrs.priority,
                polygon: Some(polygon),
            });
        }
    }

    /// A polygon's outer ring in the local frame, validated, counter-clockwise and without
    /// repeated vertices; or why it is skipped.
    fn outer_ring(&self, rings: &[Vec<Position>]) -> Result<Vec<[f64; 2]>, String> {
        let outer = rings
            .first()
            .ok_or_else(|| "a polygon without coordinates".to_string())?;
        let ring = local_ring(&self.frame, outer)?;
        shape::validate(&ring, self.radius).map_err(|e| e.to_string())?;
        Ok(shape::counter_clockwise(&shape::dedup_ring(&ring)))
    }

    /// `wanted` as the region's id, or a free one beside it (noted in `adjustments`).
    fn claim(&mut self, wanted: String, adjustments: &mut Vec<String>) -> String {
        let (id, renamed) = self.ids.claim(wanted.clone());
        if renamed {
            adjustments.push(format!("id {wanted} is used twice; renamed {id}"));
        }
        id
    }
}

impl ImportReport {
    /// Notes a skipped feature (or part, named by `part`).
    fn skip(&mut self, entry: &Entry, part: Option<&str>, reason: String) {
        self.skipped += 1;
        self.notes.push(ImportNote {
            feature: entry.index,
            name: part.map(str::to_string).or_else(|| entry.label.clone()),
            kind: NoteKind::Skipped,
            reason,
        });
    }

    /// Notes a region imported with changes, when there were any.
    fn adjust(&mut self, entry: &Entry, id: Option<&str>, adjustments: &[String]) {
        if adjustments.is_empty() {
            return;
        }
        self.adjusted += 1;
        self.notes.push(ImportNote {
            feature: entry.index,
            name: id.map(str::to_string).or_else(|| entry.label.clone()),
            kind: NoteKind::Adjusted,
            reason: adjustments.join("; "),
        });
    }
}
