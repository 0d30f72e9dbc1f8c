//! The workbench's editable document: what the user draws and sets (regions, depot,
//! landing site, fleet, physics, georeference, the cell rule), the instance it stands for,
//! and what the region panel shows about each region. Pure logic, unit-tested natively.
//!
//! **The depot is always the local origin.** docs/MODEL.md, the instance file, the import, the
//! export and the canvas all put the depot at `(0, 0)`, so the document does too and needs
//! no second frame: [`Document::to_instance`] copies coordinates as they are, and
//! [`Document::origin`] is the depot's longitude and latitude (the georeference field of
//! the panel). Moving the depot ([`Document::move_depot`]) therefore moves the origin on the
//! Earth and shifts every region and the landing site the other way, so that they stay where
//! they were on the ground; the page shifts its view by the same amount so the map does not
//! jump.
//!
//! Edits go through [`crate::state::history`], which validates them and makes them undoable; the
//! fields are public so that the page can read them.
//!
//! The page uses every item here.

use std::collections::BTreeSet;

use sward_core::airspace::{Airspace, NoFlyZone};
use sward_core::geo::LocalFrame;
use sward_core::model::{ELIGIBLE_MAX, ELIGIBLE_MIN, INSTANCE_FORMAT};
use sward_core::shape::{self, CellRule};
use sward_core::{Fleet, GeoOrigin, Instance, Physics, Point, Region};

/// Joules in one watt-hour.
pub const JOULES_PER_WH: f64 = 3600.0;

/// A battery energy in joules as watt-hours (the unit printed on drone batteries).
pub fn joules_to_wh(joules: f64) -> f64 {
    joules / JOULES_PER_WH
}

/// Watt-hours as joules (the unit of the model and the files).
pub fn wh_to_joules(wh: f64) -> f64 {
    wh * JOULES_PER_WH
}

/// The degradation a newly drawn region starts with: the middle of the eligible range, so
/// it is planned until the user says otherwise.
pub const NEW_REGION_DEGRADATION: f64 = 0.5;

/// The most cells one region is split into. A square kilometre at the default radius and
/// cell rule is a few hundred cells; a region needing more is almost certainly a mistake
/// (a wrong unit or origin), and splitting it would stall the page and every planner. Such
/// a region stays whole and its panel says why.
pub const MAX_CELLS_PER_REGION: u32 = 2000;

/// What a region covers on the map.
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// A drawn or imported polygon, `[x, y]` vertices in metres, not closed.
    Polygon(Vec<[f64; 2]>),
    /// A region known only by its position (a generated scenario, a GeoJSON `Point`): it
    /// has no area, so its circles must be given.
    Point([f64; 2]),
}

impl Outline {
    /// The polygon, when there is one.
    pub fn polygon(&self) -> Option<&[[f64; 2]]> {
        match self {
            Outline::Polygon(vertices) => Some(vertices),
            Outline::Point(_) => None,
        }
    }

    /// Where a stop serves the region: the polygon's centroid, or the point.
    pub fn position(&self) -> [f64; 2] {
        match self {
            Outline::Polygon(vertices) => shape::centroid(vertices),
            Outline::Point(p) => *p,
        }
    }

    /// The outline moved by `(dx, dy)` metres.
    pub fn translated(&self, dx: f64, dy: f64) -> Outline {
        match self {
            Outline::Polygon(vertices) => {
                Outline::Polygon(vertices.iter().map(|[x, y]| [x + dx, y + dy]).collect())
            }
            Outline::Point([x, y]) => Outline::Point([x + dx, y + dy]),
        }
    }
}

/// One region as the user edits it. The instance may see it as several cells.
#[derive(Debug, Clone, PartialEq)]
pub struct DocumentRegion {
    /// Unique in the document and written to every file; cells get `id-1`, `id-2`, ...
    pub id: String,
    /// A label for the panel (defaults to the id). Instance and GeoJSON files carry only
    /// the id; the name lives in the autosave.
    pub name: String,
    pub outline: Outline,
    /// `l_i` in `[0, 1]`; outside `[0.3, 0.8]` the region is shown, never planned.
    pub degradation: f64,
    /// The circles on offer when the user overrode the count from the area. A point
    /// region always has one (a point has no area to count from).
    pub circles: Option<u32>,
    /// The weight override of docs/MODEL.md (else `1 + (l - 0.3)`).
    pub priority: Option<f64>,
}

impl DocumentRegion {
    /// The region's area in m², when it has a polygon.
    pub fn area_m2(&self) -> Option<f64> {
        self.outline.polygon().map(shape::area_m2)
    }

    /// The circles its area offers at `circle_radius_m`, when it has a polygon.
    pub fn circles_from_area(&self, circle_radius_m: f64) -> Option<u32> {
        self.area_m2()
            .map(|area| shape::circles_for_area(area, circle_radius_m))
    }

    /// The circles on offer: the override, else the count from the area, else 1 (a point
    /// region without a count, which an edit never produces).
    pub fn circles_on_offer(&self, circle_radius_m: f64) -> u32 {
        self.circles
            .or_else(|| self.circles_from_area(circle_radius_m))
            .unwrap_or(1)
    }

    /// Whether UAV seeding may serve it (`0.3 <= l <= 0.8`).
    pub fn is_eligible(&self) -> bool {
        (ELIGIBLE_MIN..=ELIGIBLE_MAX).contains(&self.degradation)
    }

    /// Why it is not planned, in one line; `None` when it is eligible.
    pub fn ineligible_reason(&self) -> Option<String> {
        let l = self.degradation;
        if l < ELIGIBLE_MIN {
            Some(format!(
                "degradation {l:.2} is below {ELIGIBLE_MIN}: the grass recovers on its own"
            ))
        } else if l > ELIGIBLE_MAX {
            Some(format!(
                "degradation {l:.2} is above {ELIGIBLE_MAX}: UAV seeding is not effective there"
            ))
        } else if l.is_nan() {
            Some("degradation is not a number".to_string())
        } else {
            None
        }
    }

    /// The weight `w_i` of docs/MODEL.md: the priority, else `1 + (l - 0.3)`.
    pub fn weight(&self) -> f64 {
        self.priority
            .unwrap_or(1.0 + (self.degradation - ELIGIBLE_MIN))
    }
}

/// What the region panel shows about one region, derived from the document.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionInfo {
    pub id: String,
    /// `None` for a point region.
    pub area_m2: Option<f64>,
    /// The count from the area (shown even when overridden); `None` for a point region.
    pub circles_from_area: Option<u32>,
    /// The circles on offer, override included.
    pub circles: u32,
    pub circles_overridden: bool,
    /// The cells the instance holds for it (1 when it is not split).
    pub cells: u32,
    pub eligible: bool,
    pub ineligible_reason: Option<String>,
    pub weight: f64,
    /// Set when the region needs more than [`MAX_CELLS_PER_REGION`] cells and stays whole.
    pub split_note: Option<String>,
}

/// An instance built from a document, with where each of its regions came from.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltInstance {
    pub instance: Instance,
    /// For each instance region, the index of its document region (cells share one).
    pub source: Vec<usize>,
}

impl BuiltInstance {
    /// The cells (instance regions) built from document region `region`, in order: what
    /// the map highlights when that region is selected.
    pub fn cells_of(&self, region: usize) -> Vec<usize> {
        self.source
            .iter()
            .enumerate()
            .filter(|(_, source)| **source == region)
            .map(|(cell, _)| cell)
            .collect()
    }

    /// The outlines of the regions of `document` (the one this was built from) that were
    /// split into more than one cell: the map draws them over their cells.
    pub fn split_outlines<'d>(&self, document: &'d Document) -> Vec<&'d [[f64; 2]]> {
        let mut cells = vec![0usize; document.regions.len()];
        for &region in &self.source {
            if let Some(count) = cells.get_mut(region) {
                *count += 1;
            }
        }
        document
            .regions
            .iter()
            .zip(&cells)
            .filter(|(_, cells)| **cells > 1)
            .filter_map(|(region, _)| region.outline.polygon())
            .collect()
    }
}

/// Everything the user edits.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// The scenario's name, written to the instance file.
    pub name: String,
    /// The depot's longitude and latitude; `None` until the user georeferences the work
    /// (GeoJSON export then asks for it).
    pub origin: Option<GeoOrigin>,
    /// Where routes end; `None` is the depot.
    pub landing: Option<Point>,
    pub fleet: Fleet,
    pub physics: Physics,
    pub cell_rule: CellRule,
    pub regions: Vec<DocumentRegion>,
    /// The no-fly zones and the boundary (docs/AIRSPACE.md), as the instance holds them.
    pub airspace: Airspace,
}

/// What a ring of the map's shapes is: the map's tools know every shape by its place in
/// one list, the regions first, then the no-fly zones, then the boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShapeIndex {
    Region(usize),
    Zone(usize),
    Boundary,
}

/// The preset a drawn field starts from: the best-sourced one (the maker's own figures).
pub const DEFAULT_AIRFRAME: &str = "dji-agras-t40";

/// `document`'s fleet and physics under [`DEFAULT_AIRFRAME`] (the drawn field's start).
pub fn with_default_airframe(mut document: Document) -> Document {
    if let Ok(preset) = sward_core::airframe::airframe(DEFAULT_AIRFRAME) {
        preset.apply_to(&mut document.fleet, &mut document.physics);
    }
    document
}

/// The fleet of an empty document (the core's, which `sward import-geojson` uses too).
pub const DEFAULT_FLEET: Fleet = sward_core::model::DEFAULT_FLEET;

impl Default for Document {
    /// An empty, ungeoreferenced document with the default fleet flying the default
    /// airframe (`state::airframe`), under the physical energy model.
    fn default() -> Self {
        with_default_airframe(Document {
            name: "untitled".to_string(),
            origin: None,
            landing: None,
            fleet: DEFAULT_FLEET,
            physics: Physics::default(),
            cell_rule: CellRule::default(),
            regions: Vec::new(),
            airspace: Airspace::default(),
        })
    }
}

/// `<prefix><k>` with `k` one more than the largest such number among `ids`, and free.
fn fresh_id<'a>(prefix: char, ids: impl Iterator<Item = &'a str> + Clone) -> String {
    let largest = ids
        .clone()
        .filter_map(|id| id.strip_prefix(prefix)?.parse::<u64>().ok())
        .max()
        .unwrap_or(0);
    let mut k = largest.saturating_add(1);
    loop {
        let id = format!("{prefix}{k}");
        if !ids.clone().any(|taken| taken == id) {
            return id;
        }
        k = k.saturating_add(1);
    }
}

/// The number of cells a region offering `circles` needs under `rule`.
fn cells_needed(circles: u32, rule: CellRule) -> u32 {
    circles.div_ceil(rule.max_circles_per_cell.max(1)).max(1)
}

/// Splits `polygon` into `cells` cells of equal area with the core's splitter.
///
/// `shape::split_into_cells` derives its cell count from the area,
/// `ceil(floor(A / πr²) / max)`. With `max = 1` and the radius whose circle covers
/// `A / (cells + 0.5)`, that count is exactly `cells` (the half keeps the floor clear of
/// rounding), whether the region's circles come from its area or from an override.
fn split_equal_area(polygon: &[[f64; 2]], cells: u32) -> Vec<Vec<[f64; 2]>> {
    let area = shape::area_m2(polygon);
    if cells <= 1 || !(area.is_finite() && area > 0.0) {
        return vec![polygon.to_vec()];
    }
    let radius = (area / (std::f64::consts::PI * (f64::from(cells) + 0.5))).sqrt();
    shape::split_into_cells(polygon, 1, radius)
}

/// Shares `total` among parts in proportion to `weights` (largest remainder, so the shares
/// sum to `total` exactly), giving every part at least 1 while `total` allows.
// Cells apportioned from areas, not a metric of a plan (web/clippy.toml).
#[allow(clippy::disallowed_methods)]
fn apportion(total: u32, weights: &[f64]) -> Vec<u32> {
    let n = weights.len();
    if n == 0 {
        return Vec::new();
    }
    let sum: f64 = weights.iter().sum();
    let usable = sum.is_finite() && sum > 0.0 && weights.iter().all(|w| *w >= 0.0);
    let exact: Vec<f64> = if usable {
        weights.iter().map(|w| f64::from(total) * w / sum).collect()
    } else {
        vec![f64::from(total) / n as f64; n]
    };
    let mut shares: Vec<u32> = exact.iter().map(|e| e.floor() as u32).collect();
    let given: u32 = shares.iter().sum();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (exact[a] - exact[a].floor(), exact[b] - exact[b].floor());
        rb.total_cmp(&ra).then(a.cmp(&b))
    });
    for &k in order.iter().take(total.saturating_sub(given) as usize) {
        shares[k] += 1;
    }
    // Every cell must offer a circle (docs/MODEL.md's `c_i >= 1`): take them from the largest.
    for k in 0..n {
        if shares[k] == 0 {
            if let Some(largest) = (0..n).filter(|&j| shares[j] > 1).max_by_key(|&j| shares[j]) {
                shares[largest] -= 1;
                shares[k] = 1;
            }
        }
    }
    shares
}

/// One instance region of a document region: its polygon (none for a point region) and
/// its circles.
type Piece = (Option<Vec<[f64; 2]>>, u32);

/// Gives each instance region an id of its own: a wanted id that is taken gets `-2`, `-3`.
fn claim(taken: &mut BTreeSet<String>, wanted: String) -> String {
    if taken.insert(wanted.clone()) {
        return wanted;
    }
    (2..)
        .map(|k| format!("{wanted}-{k}"))
        .find(|candidate| taken.insert(candidate.clone()))
        .unwrap_or(wanted)
}

impl Document {
    /// A new, empty field where this one lies: no regions and no landing site apart from
    /// the depot, keeping the georeference, the fleet, the physics and the cell rule; the
    /// paper's physics gives way to the default airframe.
    pub fn emptied(&self) -> Document {
        let empty = Document {
            name: "New field".to_string(),
            landing: None,
            regions: Vec::new(),
            airspace: Airspace::default(),
            ..self.clone()
        };
        // A field to draw flies a real airframe: the paper's drone keeps to its scenarios.
        if empty.physics.physical.is_none() {
            with_default_airframe(empty)
        } else {
            empty
        }
    }

    /// A document standing for `instance`: each region is one document region, named by
    /// its id. A polygon region keeps its circles as an override only where they differ
    /// from its area's count; its position becomes the polygon's centroid (docs/MODEL.md's
    /// position of a drawn polygon). The cell rule is the default.
    pub fn from_instance(instance: &Instance) -> Document {
        let radius = instance.physics.circle_radius_m;
        let regions = instance
            .regions
            .iter()
            .map(|region| {
                let (outline, circles) = match &region.polygon {
                    Some(polygon) if polygon.len() >= 3 => {
                        let from_area = shape::circles_for_area(shape::area_m2(polygon), radius);
                        (
                            Outline::Polygon(polygon.clone()),
                            (region.circles != from_area).then_some(region.circles),
                        )
                    }
                    _ => (
                        Outline::Point([region.x, region.y]),
                        Some(region.circles.max(1)),
                    ),
                };
                DocumentRegion {
                    id: region.id.clone(),
                    name: region.id.clone(),
                    outline,
                    degradation: region.degradation,
                    circles,
                    priority: region.priority,
                }
            })
            .collect();
        Document {
            name: instance.name.clone(),
            origin: instance.origin,
            landing: instance.landing,
            fleet: instance.fleet,
            physics: instance.physics,
            cell_rule: CellRule::default(),
            regions,
            airspace: instance.airspace.clone(),
        }
    }

    /// The instance the planners see: see [`Document::build`].
    pub fn to_instance(&self) -> Instance {
        self.build().instance
    }

    /// The instance the planners see, with the document region behind each of its
    /// regions. A polygon region offering more circles than the cell rule allows per stop
    /// becomes equal-area cells `id-1`, `id-2`, ..., each with its polygon, its centroid as
    /// position, and a share of the region's circles in proportion to its area (so the
    /// cells' circles sum to the region's, override or not); the degradation and priority
    /// are the region's. Ineligible regions are kept (docs/MODEL.md: shown, never planned).
    pub fn build(&self) -> BuiltInstance {
        let radius = self.physics.circle_radius_m;
        let pieces: Vec<Vec<Piece>> = self
            .regions
            .iter()
            .map(|region| self.pieces_of(region, radius))
            .collect();

        // Whole regions keep their own id; cells claim theirs after, so a cell never takes
        // the id of a region that exists.
        let mut taken = BTreeSet::new();
        for (region, parts) in self.regions.iter().zip(&pieces) {
            if parts.len() == 1 {
                taken.insert(region.id.clone());
            }
        }
        let mut regions = Vec::new();
        let mut source = Vec::new();
        for (index, (region, parts)) in self.regions.iter().zip(pieces).enumerate() {
            let split = parts.len() > 1;
            for (k, (polygon, circles)) in parts.into_iter().enumerate() {
                let id = if split {
                    claim(&mut taken, format!("{}-{}", region.id, k + 1))
                } else {
                    region.id.clone()
                };
                let [x, y] = match &polygon {
                    Some(vertices) => shape::centroid(vertices),
                    None => region.outline.position(),
                };
                regions.push(Region {
                    id,
                    x,
                    y,
                    degradation: region.degradation,
                    circles,
                    priority: region.priority,
                    polygon,
                });
                source.push(index);
            }
        }
        BuiltInstance {
            instance: Instance {
                airspace: self.airspace.clone(),
                format: INSTANCE_FORMAT.to_string(),
                name: self.name.clone(),
                origin: self.origin,
                landing: self.landing,
                fleet: self.fleet,
                physics: self.physics,
                regions,
            },
            source,
        }
    }

    /// A region's instance regions as (polygon, circles).
    fn pieces_of(&self, region: &DocumentRegion, radius: f64) -> Vec<(Option<Vec<[f64; 2]>>, u32)> {
        let total = region.circles_on_offer(radius);
        let Some(polygon) = region.outline.polygon() else {
            return vec![(None, total)];
        };
        let cells = cells_needed(total, self.cell_rule);
        if cells <= 1 || cells > MAX_CELLS_PER_REGION {
            return vec![(Some(polygon.to_vec()), total)];
        }
        let parts = split_equal_area(polygon, cells);
        let areas: Vec<f64> = parts.iter().map(|p| shape::area_m2(p)).collect();
        parts
            .into_iter()
            .zip(apportion(total, &areas))
            .map(|(p, c)| (Some(p), c))
            .collect()
    }

    /// What the panel shows about each region, in document order. The cell count is the
    /// rule's; a concave region whose cut cannot be made may come out in fewer cells (the
    /// built instance is the truth).
    pub fn region_info(&self) -> Vec<RegionInfo> {
        let radius = self.physics.circle_radius_m;
        self.regions
            .iter()
            .map(|region| {
                let circles = region.circles_on_offer(radius);
                let needed = cells_needed(circles, self.cell_rule);
                let has_polygon = region.outline.polygon().is_some();
                let too_many = has_polygon && needed > MAX_CELLS_PER_REGION;
                RegionInfo {
                    id: region.id.clone(),
                    area_m2: region.area_m2(),
                    circles_from_area: region.circles_from_area(radius),
                    circles,
                    circles_overridden: has_polygon && region.circles.is_some(),
                    cells: if has_polygon && !too_many { needed } else { 1 },
                    eligible: region.is_eligible(),
                    ineligible_reason: region.ineligible_reason(),
                    weight: region.weight(),
                    split_note: too_many.then(|| {
                        format!(
                            "needs {needed} cells, more than the {MAX_CELLS_PER_REGION} Sward splits a region into: kept whole (check its size, or raise the circles per cell)"
                        )
                    }),
                }
            })
            .collect()
    }

    /// The region with `id`, and its index.
    pub fn region(&self, id: &str) -> Option<(usize, &DocumentRegion)> {
        self.regions.iter().enumerate().find(|(_, r)| r.id == id)
    }

    /// Every shape's ring in the map tools' order ([`ShapeIndex`]): the regions' polygons
    /// (an empty ring for a point region, which has no vertices to pick), the zones', the
    /// boundary's.
    pub fn shape_rings(&self) -> Vec<Vec<[f64; 2]>> {
        let mut rings: Vec<Vec<[f64; 2]>> = self
            .regions
            .iter()
            .map(|r| {
                r.outline
                    .polygon()
                    .map(<[[f64; 2]]>::to_vec)
                    .unwrap_or_default()
            })
            .collect();
        rings.extend(self.airspace.no_fly.iter().map(|z| z.polygon.clone()));
        rings.extend(self.airspace.boundary.clone());
        rings
    }

    /// What the map tools' shape `index` is, if the document has it.
    pub fn shape_at(&self, index: usize) -> Option<ShapeIndex> {
        let regions = self.regions.len();
        let zones = self.airspace.no_fly.len();
        if index < regions {
            Some(ShapeIndex::Region(index))
        } else if index < regions + zones {
            Some(ShapeIndex::Zone(index - regions))
        } else if index == regions + zones && self.airspace.boundary.is_some() {
            Some(ShapeIndex::Boundary)
        } else {
            None
        }
    }

    /// The ring of the zone or the boundary at `shape`, `None` for a region.
    pub fn airspace_ring(&self, shape: ShapeIndex) -> Option<&[[f64; 2]]> {
        match shape {
            ShapeIndex::Region(_) => None,
            ShapeIndex::Zone(k) => self.airspace.no_fly.get(k).map(|z| z.polygon.as_slice()),
            ShapeIndex::Boundary => self.airspace.boundary.as_deref(),
        }
    }

    /// A fresh no-fly zone id: `z<k>` with `k` one more than the largest already used.
    pub fn fresh_zone_id(&self) -> String {
        fresh_id('z', self.airspace.no_fly.iter().map(|z| z.id.as_str()))
    }

    /// A new no-fly zone of the drawn `ring` grown by `margin_m` (the polygon it stores
    /// holds the margin, docs/AIRSPACE.md), with a fresh id.
    pub fn new_zone(&self, ring: &[[f64; 2]], margin_m: f64) -> NoFlyZone {
        NoFlyZone {
            id: self.fresh_zone_id(),
            name: None,
            margin_m: (margin_m > 0.0).then_some(margin_m),
            polygon: shape::grown(ring, margin_m),
        }
    }

    /// A fresh region id: `r<k>` with `k` one more than the largest already used.
    pub fn fresh_region_id(&self) -> String {
        fresh_id('r', self.regions.iter().map(|r| r.id.as_str()))
    }

    /// A new region with a fresh id, the default degradation and circles from its area,
    /// ready for the `AddRegion` edit.
    pub fn new_region(&self, outline: Outline) -> DocumentRegion {
        let id = self.fresh_region_id();
        DocumentRegion {
            name: id.clone(),
            id,
            outline,
            degradation: NEW_REGION_DEGRADATION,
            circles: None,
            priority: None,
        }
    }

    /// Moves the depot to `to` (a point of the current frame): the origin moves there on
    /// the Earth, and every region and the landing site shift by `-to`, so they stay on the
    /// ground where they were, up to the tangent plane's error (about `d · D / 6371 km` for
    /// a move of `d` and a point `D` away: 16 cm for a kilometre each). The shapes are
    /// translated exactly, so areas and circles do not change. Without an origin only the
    /// shift happens.
    pub fn move_depot(&mut self, to: Point) {
        if let Some(origin) = self.origin {
            let [lon, lat] = LocalFrame::new(origin).to_lon_lat(to);
            self.origin = Some(GeoOrigin { lon, lat });
        }
        for region in &mut self.regions {
            region.outline = region.outline.translated(-to.x, -to.y);
        }
        let shift = |ring: &mut Vec<[f64; 2]>| {
            for p in ring.iter_mut() {
                *p = [p[0] - to.x, p[1] - to.y];
            }
        };
        for zone in &mut self.airspace.no_fly {
            shift(&mut zone.polygon);
        }
        if let Some(boundary) = &mut self.airspace.boundary {
            shift(boundary);
        }
        if let Some(landing) = &mut self.landing {
            *landing = Point::new(landing.x - to.x, landing.y - to.y);
        }
    }

    /// Every problem that makes the document unfit to plan or save, in one line each:
    /// duplicate or empty ids, a point region without circles, and whatever the core's
    /// instance check finds.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut ids = BTreeSet::new();
        for region in &self.regions {
            if region.id.trim().is_empty() {
                out.push("a region has an empty id".to_string());
            } else if !ids.insert(region.id.as_str()) {
                out.push(format!("region id {:?} is used twice", region.id));
            }
            match &region.outline {
                Outline::Point(_) if region.circles.is_none() => out.push(format!(
                    "region {} has no polygon and no circles",
                    region.id
                )),
                Outline::Polygon(p) if p.len() < 3 => out.push(format!(
                    "region {}: a polygon needs at least 3 vertices, got {}",
                    region.id,
                    p.len()
                )),
                _ => {}
            }
            if region.circles == Some(0) {
                out.push(format!("region {}: circles must be at least 1", region.id));
            }
        }
        if out.is_empty() {
            out.extend(self.to_instance().problems());
        }
        out
    }

    /// The first problem of [`Document::problems`], counting the others.
    pub fn check(&self) -> Result<(), String> {
        let problems = self.problems();
        match problems.split_first() {
            None => Ok(()),
            Some((first, [])) => Err(first.clone()),
            Some((first, rest)) => Err(format!(
                "{first} (and {} more problem{})",
                rest.len(),
                if rest.len() == 1 { "" } else { "s" }
            )),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::state::tools::{circle_ring, rectangle_ring};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    pub(crate) const DEMO: &str = include_str!("../../assets/demo.sward.json");

    /// A document with one small square region `r1` (20 m side: 5 circles at 5 m).
    pub(crate) fn small_document() -> Document {
        let mut document = Document {
            origin: Some(GeoOrigin {
                lon: 103.85,
                lat: 36.05,
            }),
            ..Document::default()
        };
        let region = document.new_region(Outline::Polygon(rectangle_ring(
            Point::new(100.0, 100.0),
            Point::new(120.0, 120.0),
        )));
        document.regions.push(region);
        document
    }

    /// A 200 m square (509 circles at 5 m) is split into 15 cells under the default rule,
    /// each at most 35 circles, whose circles sum to the region's and whose areas cover it.
    #[test]
    fn a_big_polygon_becomes_cells_whose_circles_sum_to_the_regions() {
        let mut document = small_document();
        document.regions[0].outline = Outline::Polygon(rectangle_ring(
            Point::new(0.0, 0.0),
            Point::new(200.0, 200.0),
        ));
        let info = &document.region_info()[0];
        assert_eq!(info.circles, 509);
        assert_eq!(info.cells, 15);
        let built = document.build();
        let cells = &built.instance.regions;
        assert_eq!(cells.len(), 15);
        assert_eq!(built.source, vec![0; 15]);
        assert_eq!(cells.iter().map(|c| c.circles).sum::<u32>(), 509);
        assert!(cells.iter().all(|c| (1..=35).contains(&c.circles)));
        let area: f64 = cells
            .iter()
            .map(|c| shape::area_m2(c.polygon.as_deref().unwrap_or(&[])))
            .sum();
        assert!((area - 40_000.0).abs() < 1e-6, "{area}");
        let ids: Vec<&str> = cells.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids[0], "r1-1");
        assert_eq!(ids[14], "r1-15");
        for cell in cells {
            let polygon = cell.polygon.as_deref().unwrap_or(&[]);
            let [x, y] = shape::centroid(polygon);
            assert_eq!((cell.x, cell.y), (x, y));
        }
        assert!(built.instance.check().is_ok());
    }

    /// The map's scene: a region split into 15 cells is drawn as one outline over them,
    /// and selecting it highlights its 15 cells; a region within one stop is neither.
    #[test]
    fn the_map_outlines_split_regions_and_highlights_a_selected_regions_cells() {
        let small = small_document();
        let built = small.build();
        assert!(built.split_outlines(&small).is_empty());
        assert_eq!(built.cells_of(0), vec![0]);
        assert!(built.cells_of(1).is_empty());
        let mut document = small_document();
        document.regions[0].outline = Outline::Polygon(rectangle_ring(
            Point::new(0.0, 0.0),
            Point::new(200.0, 200.0),
        ));
        let built = document.build();
        let outlines = built.split_outlines(&document);
        assert_eq!(outlines.len(), 1);
        assert_eq!(Some(outlines[0]), document.regions[0].outline.polygon());
        assert_eq!(built.cells_of(0), (0..15).collect::<Vec<_>>());
    }

    /// An emptied field keeps where it lies and what flies, and nothing to seed.
    #[test]
    fn an_emptied_field_keeps_the_place_and_the_fleet() {
        let mut document = small_document();
        document.landing = Some(Point::new(50.0, 0.0));
        document.fleet.uavs = 6;
        let empty = document.emptied();
        assert!(empty.regions.is_empty() && empty.landing.is_none());
        assert_eq!(
            (empty.origin, empty.fleet, empty.physics, empty.cell_rule),
            (
                document.origin,
                document.fleet,
                document.physics,
                document.cell_rule
            )
        );
        assert!(empty.build().instance.regions.is_empty());
    }

    /// The equal-area split through an override gives the same cells as the core's own
    /// rule when the count is the area's.
    #[test]
    fn splitting_agrees_with_the_cores_rule() {
        let polygon = rectangle_ring(Point::new(0.0, 0.0), Point::new(300.0, 120.0));
        let rule = CellRule::default();
        let cells = rule.cells_for_area(shape::area_m2(&polygon), 5.0);
        assert_eq!(split_equal_area(&polygon, cells), rule.split(&polygon, 5.0));
    }

    /// A circles override splits by the override: 100 circles make 3 cells summing to 100.
    #[test]
    fn an_override_is_split_and_shared_among_the_cells() {
        let mut document = small_document();
        document.regions[0].circles = Some(100);
        let cells = document.to_instance().regions;
        assert_eq!(cells.len(), 3);
        assert_eq!(cells.iter().map(|c| c.circles).sum::<u32>(), 100);
        assert_eq!(document.region_info()[0].cells, 3);
    }

    /// A region within one stop is not split and keeps its id, polygon and circles.
    #[test]
    fn a_small_polygon_is_not_split() {
        let document = small_document();
        let instance = document.to_instance();
        assert_eq!(instance.regions.len(), 1);
        let region = &instance.regions[0];
        assert_eq!(region.id, "r1");
        assert_eq!(region.circles, 5);
        assert_eq!((region.x, region.y), (110.0, 110.0));
        assert_eq!(
            region.polygon.as_ref(),
            document.regions[0]
                .outline
                .polygon()
                .map(<[_]>::to_vec)
                .as_ref()
        );
        let info = &document.region_info()[0];
        assert_eq!(
            (info.cells, info.circles_from_area, info.circles_overridden),
            (1, Some(5), false)
        );
        assert_eq!(info.area_m2, Some(400.0));
    }

    /// Ineligible regions stay in the instance, and the panel says why they are not planned.
    #[test]
    fn ineligible_regions_are_kept_with_a_reason() {
        let mut document = small_document();
        document.regions[0].degradation = 0.9;
        assert_eq!(document.to_instance().regions.len(), 1);
        let info = &document.region_info()[0];
        assert!(!info.eligible);
        let reason = info.ineligible_reason.as_deref().unwrap_or("");
        assert!(reason.contains("above 0.8"), "{reason}");
        document.regions[0].degradation = 0.1;
        let reason = document.region_info()[0].ineligible_reason.clone();
        assert!(reason.unwrap_or_default().contains("recovers"));
        document.regions[0].degradation = 0.3;
        assert_eq!(document.region_info()[0].ineligible_reason, None);
    }

    /// The demo scenario survives instance → document → instance unchanged.
    #[test]
    fn the_demo_round_trips_through_a_document() {
        let instance = Instance::from_json(DEMO).expect("demo loads").instance;
        let document = Document::from_instance(&instance);
        assert_eq!(document.regions.len(), instance.regions.len());
        let rebuilt = document.to_instance();
        assert_eq!(rebuilt.regions.len(), instance.regions.len());
        for (a, b) in rebuilt.regions.iter().zip(&instance.regions) {
            assert_eq!(
                (&a.id, a.circles, a.degradation, &a.polygon),
                (&b.id, b.circles, b.degradation, &b.polygon)
            );
            assert!(
                (a.x - b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6,
                "{} moved",
                a.id
            );
        }
        assert_eq!(Document::from_instance(&rebuilt), document);
    }

    /// A cell id that another region already has is renamed rather than duplicated.
    #[test]
    fn cell_ids_never_collide_with_region_ids() {
        let mut document = small_document();
        document.regions[0].circles = Some(70);
        let mut other = document.new_region(Outline::Point([5.0, 5.0]));
        other.id = "r1-1".to_string();
        other.circles = Some(3);
        document.regions.push(other);
        let instance = document.to_instance();
        let ids: Vec<&str> = instance.regions.iter().map(|r| r.id.as_str()).collect();
        assert_eq!(ids, ["r1-1-2", "r1-2", "r1-1"]);
        assert!(instance.check().is_ok());
    }

    /// Moving the depot keeps shapes exact and the regions' places on the ground.
    #[test]
    fn moving_the_depot_reorigins_and_keeps_regions_on_the_ground() {
        let mut document = small_document();
        document.landing = Some(Point::new(50.0, 0.0));
        let before = document.clone();
        let frame = LocalFrame::new(before.origin.unwrap_or(GeoOrigin { lon: 0.0, lat: 0.0 }));
        document.move_depot(Point::new(30.0, -40.0));
        assert_eq!(document.landing, Some(Point::new(20.0, 40.0)));
        let moved = document.regions[0].outline.polygon().unwrap_or(&[]);
        assert_eq!(moved[0], [70.0, 140.0]);
        assert_eq!(shape::area_m2(moved), 400.0);
        let new_frame =
            LocalFrame::new(document.origin.unwrap_or(GeoOrigin { lon: 0.0, lat: 0.0 }));
        let was = frame.to_lon_lat(Point::new(100.0, 100.0));
        let now = new_frame.to_lon_lat(Point::new(70.0, 140.0));
        let metres = new_frame.to_local(was).distance(new_frame.to_local(now));
        assert!(metres < 0.01, "{metres} m");
    }

    /// Battery units convert both ways.
    #[test]
    fn joules_and_watt_hours_convert() {
        assert_eq!(joules_to_wh(3.6e6), 1000.0);
        assert_eq!(wh_to_joules(1000.0), 3.6e6);
    }

    /// Fresh ids do not reuse the largest one, and the drawing helpers give valid shapes.
    #[test]
    fn new_regions_get_fresh_ids_and_valid_shapes() {
        let mut document = small_document();
        document.regions[0].id = "r7".to_string();
        assert_eq!(document.fresh_region_id(), "r8");
        assert!(shape::validate(&circle_ring(Point::new(0.0, 0.0), 30.0), 5.0).is_ok());
        assert!(shape::is_counter_clockwise(&rectangle_ring(
            Point::new(5.0, 5.0),
            Point::new(0.0, 0.0)
        )));
    }

    /// Shares sum to the total and never leave a part empty while the total allows.
    #[test]
    fn apportion_is_exact_and_gives_every_part_a_circle() {
        assert_eq!(apportion(10, &[1.0, 1.0, 1.0]), vec![4, 3, 3]);
        assert_eq!(apportion(5, &[100.0, 0.0]), vec![4, 1]);
        assert_eq!(apportion(3, &[f64::NAN, 1.0, 1.0]), vec![1, 1, 1]);
        assert!(apportion(4, &[]).is_empty());
    }

    /// These checks again in headless Chromium, where the page runs (run-in-browser is
    /// configured once for the binary, in `autosave::browser_tests`).
    #[cfg(target_arch = "wasm32")]
    mod in_browser {
        use wasm_bindgen_test::wasm_bindgen_test;

        /// `a_big_polygon_becomes_cells_whose_circles_sum_to_the_regions`, in the browser.
        #[wasm_bindgen_test]
        fn a_big_polygon_becomes_cells_whose_circles_sum_to_the_regions() {
            super::a_big_polygon_becomes_cells_whose_circles_sum_to_the_regions();
        }

        /// `a_small_polygon_is_not_split`, in the browser.
        #[wasm_bindgen_test]
        fn a_small_polygon_is_not_split() {
            super::a_small_polygon_is_not_split();
        }

        /// `an_override_is_split_and_shared_among_the_cells`, in the browser.
        #[wasm_bindgen_test]
        fn an_override_is_split_and_shared_among_the_cells() {
            super::an_override_is_split_and_shared_among_the_cells();
        }

        /// `the_demo_round_trips_through_a_document`, in the browser.
        #[wasm_bindgen_test]
        fn the_demo_round_trips_through_a_document() {
            super::the_demo_round_trips_through_a_document();
        }
    }
}
