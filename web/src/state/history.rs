//! Every change to the document as an [`Edit`], applied by one validating [`apply`], and
//! the undo/redo [`History`] of those edits, with gestures that make a drag one step.
//!
//! The history stores **snapshots** of the document, not inverse edits. A document is
//! small (tens of regions of tens of vertices: kilobytes), so a bounded stack of copies is
//! cheap, and a snapshot undoes every edit exactly with no inverse to get wrong: moving the
//! depot re-origins through the tangent plane, which does not invert bit for bit, and an
//! import or a physics reset replaces what no small inverse could restore.
//!
//! `Edit::SetPolygon` and `History::undo_depth` serve the tests alone
//! (the page's tools edit vertex by vertex), so they exist only in test builds.

use std::collections::VecDeque;
use std::fmt;

use sward_core::airspace::NoFlyZone;
use sward_core::shape::{self, CellRule};
use sward_core::{Fleet, GeoOrigin, Instance, Physics, Point};

use crate::state::document::{Document, DocumentRegion, Outline, MAX_CELLS_PER_REGION};
use crate::state::planning::{MAX_FLEET_SIZE, MIN_FLEET_SIZE};

/// One change the user makes. Regions are named by id, which stays stable while others
/// are added or removed; vertices by their index in the polygon, from 0.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// A region drawn or pasted (its id must be new; see [`Document::new_region`]).
    AddRegion(DocumentRegion),
    RemoveRegion {
        id: String,
    },
    /// Drags the whole region by `(dx, dy)` metres.
    MoveRegion {
        id: String,
        dx: f64,
        dy: f64,
    },
    MoveVertex {
        id: String,
        vertex: usize,
        to: [f64; 2],
    },
    /// Inserts a vertex at index `vertex` (0 to the vertex count): an edge midpoint
    /// dragged out sits between `vertex - 1` and `vertex`.
    InsertVertex {
        id: String,
        vertex: usize,
        at: [f64; 2],
    },
    DeleteVertex {
        id: String,
        vertex: usize,
    },
    /// Replaces the polygon (a rectangle or circle tool's re-edit; only the tests
    /// reshape a region whole so far).
    #[cfg(test)]
    SetPolygon {
        id: String,
        polygon: Vec<[f64; 2]>,
    },
    SetDegradation {
        id: String,
        degradation: f64,
    },
    SetName {
        id: String,
        name: String,
    },
    /// `None` goes back to the count from the area (refused for a point region).
    SetCircles {
        id: String,
        circles: Option<u32>,
    },
    /// `None` goes back to the ecological weight.
    SetPriority {
        id: String,
        priority: Option<f64>,
    },
    /// Moves the depot to a point of the current frame; see [`Document::move_depot`].
    MoveDepot {
        to: Point,
    },
    /// `None` lands at the depot.
    MoveLanding {
        to: Option<Point>,
    },
    /// Places the drawing on the Earth (the depot's longitude and latitude); the local
    /// coordinates do not change.
    SetOrigin {
        origin: Option<GeoOrigin>,
    },
    SetFleet(Fleet),
    SetPhysics(Physics),
    /// An airframe preset (or the energy model) chosen: the fleet and physics at once.
    SetAirframe {
        fleet: Fleet,
        physics: Physics,
    },
    /// Every physics field back to docs/MODEL.md's default.
    ResetPhysics,
    SetCellRule(CellRule),
    RenameScenario(String),
    /// The whole document at once: an import, or a restored save.
    ReplaceAll(Box<Document>),
    /// A no-fly zone drawn (its id must be new; see [`Document::new_zone`]).
    AddZone(NoFlyZone),
    RemoveZone {
        id: String,
    },
    /// A zone's polygon changed (a vertex moved, inserted or deleted, the zone moved).
    ReshapeZone {
        id: String,
        polygon: Vec<[f64; 2]>,
    },
    /// The field's boundary drawn, changed or (`None`) removed.
    SetBoundary(Option<Vec<[f64; 2]>>),
}

impl Edit {
    /// What the edit does, for "Undo …" and "Redo …" labels.
    pub fn label(&self) -> &'static str {
        match self {
            Edit::AddRegion(_) => "add region",
            Edit::RemoveRegion { .. } => "delete region",
            Edit::MoveRegion { .. } => "move region",
            Edit::MoveVertex { .. } => "move vertex",
            Edit::InsertVertex { .. } => "insert vertex",
            Edit::DeleteVertex { .. } => "delete vertex",
            #[cfg(test)]
            Edit::SetPolygon { .. } => "reshape region",
            Edit::SetDegradation { .. } => "set degradation",
            Edit::SetName { .. } => "rename region",
            Edit::SetCircles { .. } => "set circles",
            Edit::SetPriority { .. } => "set priority",
            Edit::MoveDepot { .. } => "move depot",
            Edit::MoveLanding { .. } => "move landing site",
            Edit::SetOrigin { .. } => "set georeference",
            Edit::SetFleet(_) => "set fleet",
            Edit::SetPhysics(_) => "set physics",
            Edit::SetAirframe { .. } => "set airframe",
            Edit::ResetPhysics => "reset physics",
            Edit::SetCellRule(_) => "set cell rule",
            Edit::RenameScenario(_) => "rename scenario",
            Edit::ReplaceAll(_) => "replace all",
            Edit::AddZone(_) => "add no-fly zone",
            Edit::RemoveZone { .. } => "delete no-fly zone",
            Edit::ReshapeZone { .. } => "reshape no-fly zone",
            Edit::SetBoundary(Some(_)) => "set boundary",
            Edit::SetBoundary(None) => "remove boundary",
        }
    }
}

/// Why an edit was refused, in one line for the status bar. The document is unchanged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EditError(pub String);

impl fmt::Display for EditError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for EditError {}

fn refuse<T>(message: impl Into<String>) -> Result<T, EditError> {
    Err(EditError(message.into()))
}

fn finite_point(p: [f64; 2], what: &str) -> Result<(), EditError> {
    if p[0].is_finite() && p[1].is_finite() {
        Ok(())
    } else {
        refuse(format!("{what} is not a finite position"))
    }
}

/// Checks a region's polygon as drawn, and that the cell rule can split it.
fn check_outline(region: &DocumentRegion, document: &Document) -> Result<(), EditError> {
    let radius = document.physics.circle_radius_m;
    match &region.outline {
        Outline::Polygon(polygon) => {
            shape::validate(polygon, radius)
                .map_err(|e| EditError(format!("region {}: {e}", region.id)))?;
            let circles = region.circles_on_offer(radius);
            let cells = circles.div_ceil(document.cell_rule.max_circles_per_cell.max(1));
            if cells > MAX_CELLS_PER_REGION {
                return refuse(format!(
                    "region {} offers {circles} circles, {cells} cells: more than the {MAX_CELLS_PER_REGION} Sward splits a region into",
                    region.id
                ));
            }
            Ok(())
        }
        Outline::Point(p) => {
            finite_point(*p, &format!("region {}", region.id))?;
            if region.circles.is_none() {
                return refuse(format!(
                    "region {} has no polygon, so its circles must be given",
                    region.id
                ));
            }
            Ok(())
        }
    }
}

/// Applies `edit` to `document` after checking it; a refused edit leaves the document as
/// it was (the edit runs on a copy that replaces the document only when it succeeds).
pub fn apply(document: &mut Document, edit: Edit) -> Result<(), EditError> {
    let mut next = document.clone();
    apply_to(&mut next, edit)?;
    *document = next;
    Ok(())
}

/// The region `id` of `document`, for changing.
fn region_mut<'d>(
    document: &'d mut Document,
    id: &str,
) -> Result<&'d mut DocumentRegion, EditError> {
    document
        .regions
        .iter_mut()
        .find(|r| r.id == id)
        .ok_or_else(|| EditError(format!("there is no region {id}")))
}

/// Changes region `id` with `change`, then checks its outline.
fn edit_region(
    document: &mut Document,
    id: &str,
    change: impl FnOnce(&mut DocumentRegion) -> Result<(), EditError>,
) -> Result<(), EditError> {
    change(region_mut(document, id)?)?;
    let (_, region) = document
        .region(id)
        .ok_or_else(|| EditError(format!("there is no region {id}")))?;
    check_outline(region, document)
}

/// The polygon of a region, for a vertex edit.
fn polygon_mut(region: &mut DocumentRegion) -> Result<&mut Vec<[f64; 2]>, EditError> {
    match &mut region.outline {
        Outline::Polygon(polygon) => Ok(polygon),
        Outline::Point(_) => refuse(format!(
            "region {} is a point: it has no vertices to edit",
            region.id
        )),
    }
}

fn vertex_in(polygon: &[[f64; 2]], vertex: usize, id: &str) -> Result<(), EditError> {
    if vertex < polygon.len() {
        Ok(())
    } else {
        refuse(format!(
            "region {id} has {} vertices; there is no vertex {}",
            polygon.len(),
            vertex + 1
        ))
    }
}

/// Checks fleet or physics through the core's own instance check, so the page refuses
/// exactly what the planners would.
fn check_parameters(fleet: Fleet, physics: Physics) -> Result<(), EditError> {
    let probe = Instance {
        airspace: Default::default(),
        format: sward_core::model::INSTANCE_FORMAT.to_string(),
        name: String::new(),
        origin: None,
        landing: None,
        fleet,
        physics,
        regions: Vec::new(),
    };
    probe.check().map_err(|e| EditError(e.to_string()))
}

fn apply_to(document: &mut Document, edit: Edit) -> Result<(), EditError> {
    match edit {
        Edit::AddRegion(region) => add_region(document, region)?,
        Edit::RemoveRegion { id } => {
            let (index, _) = document
                .region(&id)
                .ok_or_else(|| EditError(format!("there is no region {id}")))?;
            document.regions.remove(index);
        }
        Edit::MoveRegion { id, dx, dy } => {
            finite_point([dx, dy], "the move")?;
            edit_region(document, &id, |r| {
                r.outline = r.outline.translated(dx, dy);
                Ok(())
            })?;
        }
        Edit::MoveVertex { id, vertex, to } => {
            finite_point(to, "the vertex")?;
            edit_region(document, &id, |r| {
                let polygon = polygon_mut(r)?;
                vertex_in(polygon, vertex, &id)?;
                polygon[vertex] = to;
                Ok(())
            })?;
        }
        Edit::InsertVertex { id, vertex, at } => insert_vertex(document, &id, vertex, at)?,
        Edit::DeleteVertex { id, vertex } => delete_vertex(document, &id, vertex)?,
        #[cfg(test)]
        Edit::SetPolygon { id, polygon } => {
            edit_region(document, &id, |r| {
                r.outline = Outline::Polygon(polygon);
                Ok(())
            })?;
        }
        Edit::SetDegradation { id, degradation } => {
            check_degradation(degradation)?;
            region_mut(document, &id)?.degradation = degradation;
        }
        Edit::SetName { id, name } => {
            let name = name.trim();
            let region = region_mut(document, &id)?;
            // An emptied name field falls back to the id rather than leaving a blank label.
            region.name = if name.is_empty() {
                region.id.clone()
            } else {
                name.to_string()
            };
        }
        Edit::SetCircles { id, circles } => {
            check_circles(circles)?;
            edit_region(document, &id, |r| {
                r.circles = circles;
                Ok(())
            })?;
        }
        Edit::SetPriority { id, priority } => {
            check_priority(priority)?;
            region_mut(document, &id)?.priority = priority;
        }
        Edit::MoveDepot { to } => {
            finite_point([to.x, to.y], "the depot")?;
            document.move_depot(to);
            if let Some(origin) = document.origin {
                check_origin(origin)?;
            }
            check_airspace(document)?;
        }
        Edit::MoveLanding { to } => {
            if let Some(p) = to {
                finite_point([p.x, p.y], "the landing site")?;
            }
            document.landing = to;
            check_airspace(document)?;
        }
        Edit::SetOrigin { origin } => {
            if let Some(o) = origin {
                check_origin(o)?;
            }
            document.origin = origin;
        }
        Edit::SetFleet(fleet) => set_fleet(document, fleet)?,
        Edit::SetPhysics(physics) => {
            check_parameters(document.fleet, physics)?;
            document.physics = physics;
        }
        Edit::SetAirframe { fleet, physics } => {
            check_parameters(fleet, physics)?;
            document.physics = physics;
            set_fleet(document, fleet)?;
        }
        Edit::ResetPhysics => document.physics = Physics::default(),
        Edit::SetCellRule(rule) => {
            if rule.max_circles_per_cell == 0 {
                return refuse("a cell must offer at least 1 circle");
            }
            document.cell_rule = rule;
        }
        Edit::RenameScenario(name) => {
            let name = name.trim();
            if name.is_empty() {
                return refuse("the scenario needs a name");
            }
            document.name = name.to_string();
        }
        Edit::ReplaceAll(replacement) => {
            replacement.check().map_err(EditError)?;
            *document = *replacement;
        }
        Edit::AddZone(zone) => {
            if zone.id.trim().is_empty() {
                return refuse("a no-fly zone needs an id");
            }
            if document.airspace.no_fly.iter().any(|z| z.id == zone.id) {
                return refuse(format!("there is already a no-fly zone {}", zone.id));
            }
            document.airspace.no_fly.push(zone);
            check_airspace(document)?;
        }
        Edit::RemoveZone { id } => {
            let index = zone_index(document, &id)?;
            document.airspace.no_fly.remove(index);
        }
        Edit::ReshapeZone { id, polygon } => {
            let index = zone_index(document, &id)?;
            document.airspace.no_fly[index].polygon = polygon;
            check_airspace(document)?;
        }
        Edit::SetBoundary(boundary) => {
            document.airspace.boundary = boundary;
            check_airspace(document)?;
        }
    }
    Ok(())
}

fn zone_index(document: &Document, id: &str) -> Result<usize, EditError> {
    document
        .airspace
        .no_fly
        .iter()
        .position(|z| z.id == id)
        .ok_or_else(|| EditError(format!("there is no no-fly zone {id}")))
}

/// Checks the zones and the boundary as the core's instance check does (simple rings,
/// the depot and the landing site free of them), on their own: a region's problem is not
/// the zone's.
fn check_airspace(document: &Document) -> Result<(), EditError> {
    // An open field has nothing to check (the depot and landing edits ask on every drag).
    if document.airspace.is_open() {
        return Ok(());
    }
    let probe = Instance {
        airspace: document.airspace.clone(),
        format: sward_core::model::INSTANCE_FORMAT.to_string(),
        name: String::new(),
        origin: None,
        landing: document.landing,
        fleet: document.fleet,
        physics: document.physics,
        regions: Vec::new(),
    };
    probe.check().map_err(|e| EditError(e.to_string()))
}

/// Adds `region`: a new id, and every field in range.
fn add_region(document: &mut Document, region: DocumentRegion) -> Result<(), EditError> {
    if region.id.trim().is_empty() {
        return refuse("a region needs an id");
    }
    if document.region(&region.id).is_some() {
        return refuse(format!("there is already a region {}", region.id));
    }
    check_degradation(region.degradation)?;
    check_circles(region.circles)?;
    check_priority(region.priority)?;
    check_outline(&region, document)?;
    document.regions.push(region);
    Ok(())
}

/// Inserts the vertex `at` before vertex `vertex` of region `id` (at its end when
/// `vertex` is its vertex count).
fn insert_vertex(
    document: &mut Document,
    id: &str,
    vertex: usize,
    at: [f64; 2],
) -> Result<(), EditError> {
    finite_point(at, "the vertex")?;
    edit_region(document, id, |r| {
        let polygon = polygon_mut(r)?;
        if vertex > polygon.len() {
            return refuse(format!(
                "region {id} has {} vertices; cannot insert at {}",
                polygon.len(),
                vertex + 1
            ));
        }
        polygon.insert(vertex, at);
        Ok(())
    })
}

/// Deletes vertex `vertex` of region `id`, which keeps at least 3.
fn delete_vertex(document: &mut Document, id: &str, vertex: usize) -> Result<(), EditError> {
    edit_region(document, id, |r| {
        let polygon = polygon_mut(r)?;
        vertex_in(polygon, vertex, id)?;
        if polygon.len() <= 3 {
            return refuse(format!(
                "region {id} has 3 vertices, the fewest a region can have: delete the region instead"
            ));
        }
        polygon.remove(vertex);
        Ok(())
    })
}

/// Sets the fleet: a size the page allows, and parameters the core accepts.
fn set_fleet(document: &mut Document, fleet: Fleet) -> Result<(), EditError> {
    if !(MIN_FLEET_SIZE..=MAX_FLEET_SIZE).contains(&fleet.uavs) {
        return refuse(format!(
            "the fleet must have {MIN_FLEET_SIZE} to {MAX_FLEET_SIZE} UAVs, got {}",
            fleet.uavs
        ));
    }
    check_parameters(fleet, document.physics)?;
    document.fleet = fleet;
    Ok(())
}

fn check_degradation(degradation: f64) -> Result<(), EditError> {
    if (0.0..=1.0).contains(&degradation) {
        Ok(())
    } else {
        refuse(format!("degradation must lie in [0, 1], got {degradation}"))
    }
}

fn check_circles(circles: Option<u32>) -> Result<(), EditError> {
    match circles {
        Some(0) => refuse("a region offers at least 1 circle"),
        _ => Ok(()),
    }
}

fn check_priority(priority: Option<f64>) -> Result<(), EditError> {
    match priority {
        Some(w) if !(w.is_finite() && w >= 0.0) => {
            refuse(format!("priority must be a non-negative number, got {w}"))
        }
        _ => Ok(()),
    }
}

/// The core's one origin rule ([`GeoOrigin::problem`]), which instance files, flags and
/// exports follow too: the page cannot hold an origin that its exports would refuse.
fn check_origin(origin: GeoOrigin) -> Result<(), EditError> {
    origin.check().map_or_else(refuse, |_| Ok(()))
}

/// How many undo steps a history keeps by default: far more than anyone undoes, and at
/// most a few megabytes of snapshots for a large drawing.
pub const DEFAULT_DEPTH: usize = 200;

/// One undo or redo step: the document as it was, and what the step did.
#[derive(Debug, Clone, PartialEq)]
struct Step {
    document: Document,
    label: &'static str,
}

/// The undo and redo stacks of a document's edits.
///
/// Each successful edit that changes the document pushes the document as it was before
/// and clears the redo stack; a refused edit, or one that changes nothing, records
/// nothing. Between [`History::begin_gesture`] and [`History::end_gesture`] (a drag, a
/// slider held down, a number typed) only the first change records: the whole gesture is
/// one step. The oldest steps are dropped beyond the depth.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    undo: VecDeque<Step>,
    redo: Vec<Step>,
    depth: usize,
    /// `Some(recorded)` while a gesture is open: whether it has pushed its step yet.
    gesture: Option<bool>,
}

impl Default for History {
    fn default() -> Self {
        History::with_depth(DEFAULT_DEPTH)
    }
}

impl History {
    /// An empty history keeping at most `depth` undo steps (at least 1).
    pub fn with_depth(depth: usize) -> Self {
        History {
            undo: VecDeque::new(),
            redo: Vec::new(),
            depth: depth.max(1),
            gesture: None,
        }
    }

    /// Applies `edit` to `document` and records it for undo; see [`apply`] and the type's
    /// doc. On refusal the document and the history are unchanged.
    pub fn apply(&mut self, document: &mut Document, edit: Edit) -> Result<(), EditError> {
        let label = edit.label();
        let before = document.clone();
        apply(document, edit)?;
        if *document == before {
            return Ok(());
        }
        match self.gesture {
            Some(true) => {}
            Some(false) => {
                self.gesture = Some(true);
                self.record(before, label);
            }
            None => self.record(before, label),
        }
        Ok(())
    }

    fn record(&mut self, before: Document, label: &'static str) {
        self.undo.push_back(Step {
            document: before,
            label,
        });
        while self.undo.len() > self.depth {
            self.undo.pop_front();
        }
        self.redo.clear();
    }

    /// Opens a gesture: the edits until [`History::end_gesture`] are one undo step. A
    /// gesture already open stays the same one.
    pub fn begin_gesture(&mut self) {
        if self.gesture.is_none() {
            self.gesture = Some(false);
        }
    }

    /// Closes the gesture, if one is open.
    pub fn end_gesture(&mut self) {
        self.gesture = None;
    }

    pub fn in_gesture(&self) -> bool {
        self.gesture.is_some()
    }

    /// Goes back one step (closing any open gesture). Returns whether there was one.
    pub fn undo(&mut self, document: &mut Document) -> bool {
        self.end_gesture();
        let Some(step) = self.undo.pop_back() else {
            return false;
        };
        let current = std::mem::replace(document, step.document);
        self.redo.push(Step {
            document: current,
            label: step.label,
        });
        true
    }

    /// Goes forward one undone step (closing any open gesture). Returns whether there was one.
    pub fn redo(&mut self, document: &mut Document) -> bool {
        self.end_gesture();
        let Some(step) = self.redo.pop() else {
            return false;
        };
        let current = std::mem::replace(document, step.document);
        self.undo.push_back(Step {
            document: current,
            label: step.label,
        });
        true
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// What undo would take back, e.g. "move vertex".
    pub fn undo_label(&self) -> Option<&'static str> {
        self.undo.back().map(|s| s.label)
    }

    /// What redo would do again.
    pub fn redo_label(&self) -> Option<&'static str> {
        self.redo.last().map(|s| s.label)
    }

    /// The number of undo steps held.
    #[cfg(test)]
    pub fn undo_depth(&self) -> usize {
        self.undo.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::small_document;
    use crate::state::tools::{circle_ring, rectangle_ring};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A zone over the depot is refused with the core's reason and leaves the document as
    /// it was; a sound one is added, reshaped, undone and removed like a region.
    #[test]
    fn zones_are_checked_edited_and_undone() {
        let mut document = small_document();
        let before = document.clone();
        let mut history = History::default();
        let over_depot =
            document.new_zone(&[[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]], 0.0);
        let refused = history.apply(&mut document, Edit::AddZone(over_depot));
        assert!(refused.is_err_and(|e| e.0.contains("the depot (0, 0) lies inside no-fly zone")));
        assert_eq!(document, before);
        let zone = document.new_zone(&[[300.0, 300.0], [340.0, 300.0], [340.0, 340.0]], 0.0);
        let id = zone.id.clone();
        history
            .apply(&mut document, Edit::AddZone(zone))
            .expect("added");
        let polygon = vec![[300.0, 300.0], [360.0, 300.0], [360.0, 360.0]];
        history
            .apply(
                &mut document,
                Edit::ReshapeZone {
                    id: id.clone(),
                    polygon: polygon.clone(),
                },
            )
            .expect("reshaped");
        assert_eq!(document.airspace.no_fly[0].polygon, polygon);
        assert_eq!(history.undo_label(), Some("reshape no-fly zone"));
        assert!(history.undo(&mut document));
        assert_ne!(document.airspace.no_fly[0].polygon, polygon);
        history
            .apply(&mut document, Edit::RemoveZone { id })
            .expect("removed");
        assert!(document.airspace.no_fly.is_empty());
        let crossing = Edit::SetBoundary(Some(vec![
            [-500.0, -500.0],
            [500.0, 500.0],
            [500.0, -500.0],
            [-500.0, 500.0],
        ]));
        assert!(history
            .apply(&mut document, crossing)
            .is_err_and(|e| e.0.contains("the boundary")));
    }

    fn id() -> String {
        "r1".to_string()
    }

    /// Every kind of edit, each valid on [`small_document`] when applied in order.
    fn every_edit(document: &Document) -> Vec<Edit> {
        let added =
            document.new_region(Outline::Polygon(circle_ring(Point::new(300.0, 0.0), 30.0)));
        let physics = Physics {
            gamma: 2.0,
            ..Physics::default()
        };
        let mut replacement = document.clone();
        replacement.name = "imported".to_string();
        vec![
            Edit::AddRegion(added.clone()),
            Edit::RemoveRegion { id: added.id },
            Edit::MoveRegion {
                id: id(),
                dx: 10.0,
                dy: -5.0,
            },
            Edit::MoveVertex {
                id: id(),
                vertex: 2,
                to: [135.0, 120.0],
            },
            Edit::InsertVertex {
                id: id(),
                vertex: 1,
                at: [120.0, 90.0],
            },
            Edit::DeleteVertex {
                id: id(),
                vertex: 1,
            },
            Edit::SetPolygon {
                id: id(),
                polygon: rectangle_ring(Point::new(0.0, 0.0), Point::new(30.0, 30.0)),
            },
            Edit::SetDegradation {
                id: id(),
                degradation: 0.7,
            },
            Edit::SetName {
                id: id(),
                name: "north slope".to_string(),
            },
            Edit::SetCircles {
                id: id(),
                circles: Some(9),
            },
            Edit::SetPriority {
                id: id(),
                priority: Some(2.5),
            },
            Edit::MoveDepot {
                to: Point::new(12.0, 8.0),
            },
            Edit::MoveLanding {
                to: Some(Point::new(-40.0, 3.0)),
            },
            Edit::SetOrigin {
                origin: Some(GeoOrigin {
                    lon: 10.0,
                    lat: 50.0,
                }),
            },
            Edit::SetFleet(Fleet {
                uavs: 6,
                energy_j: 2.0e7,
                payload_kg: 40.0,
                ..sward_core::model::DEFAULT_FLEET
            }),
            Edit::SetPhysics(physics),
            Edit::ResetPhysics,
            Edit::SetCellRule(CellRule {
                max_circles_per_cell: 5,
            }),
            Edit::RenameScenario("campaign".to_string()),
            Edit::ReplaceAll(Box::new(replacement)),
        ]
    }

    /// Every edit kind changes the document, and undo then redo walks the whole chain of
    /// states back and forth exactly.
    #[test]
    fn undo_and_redo_round_trip_every_edit_kind() {
        let mut document = small_document();
        let mut history = History::default();
        let mut states = vec![document.clone()];
        for edit in every_edit(&document) {
            let label = edit.label();
            history
                .apply(&mut document, edit)
                .unwrap_or_else(|e| panic!("{label}: {e}"));
            assert_ne!(Some(&document), states.last(), "{label} changed nothing");
            assert_eq!(history.undo_label(), Some(label));
            states.push(document.clone());
        }
        assert_eq!(history.undo_depth(), states.len() - 1);
        for state in states.iter().rev().skip(1) {
            assert!(history.undo(&mut document));
            assert_eq!(&document, state);
        }
        assert!(!history.undo(&mut document));
        for state in states.iter().skip(1) {
            assert!(history.redo(&mut document));
            assert_eq!(&document, state);
        }
        assert!(!history.redo(&mut document));
    }

    /// A drag inside a gesture is one undo step back to where it started.
    #[test]
    fn a_gesture_is_one_undo_step() {
        let mut document = small_document();
        let start = document.clone();
        let mut history = History::default();
        history.begin_gesture();
        for k in 1..=20 {
            let to = [120.0 + f64::from(k), 120.0 + f64::from(k)];
            history
                .apply(
                    &mut document,
                    Edit::MoveVertex {
                        id: id(),
                        vertex: 2,
                        to,
                    },
                )
                .expect("valid drag");
        }
        history.end_gesture();
        assert_eq!(history.undo_depth(), 1);
        let dragged = document.clone();
        assert!(history.undo(&mut document));
        assert_eq!(document, start);
        assert!(history.redo(&mut document));
        assert_eq!(document, dragged);
        // After the gesture, edits are separate steps again.
        for degradation in [0.4, 0.6] {
            history
                .apply(
                    &mut document,
                    Edit::SetDegradation {
                        id: id(),
                        degradation,
                    },
                )
                .expect("valid");
        }
        assert_eq!(history.undo_depth(), 3);
    }

    /// A vertex move that makes the polygon cross itself is refused with one line and
    /// changes neither the document nor the history.
    #[test]
    fn a_refused_edit_leaves_everything_untouched() {
        let mut document = small_document();
        let mut history = History::default();
        history
            .apply(
                &mut document,
                Edit::SetDegradation {
                    id: id(),
                    degradation: 0.6,
                },
            )
            .expect("valid");
        let (before, history_before) = (document.clone(), history.clone());
        // The first corner (100, 100) dragged past the right edge: the closing edge then
        // crosses the right edge.
        let crossing = Edit::MoveVertex {
            id: id(),
            vertex: 0,
            to: [130.0, 110.0],
        };
        let error = history.apply(&mut document, crossing).expect_err("refused");
        assert!(error.0.contains("crosses itself"), "{error}");
        assert!(!error.0.contains('\n'));
        assert_eq!(document, before);
        assert_eq!(history, history_before);
        let refusals = [
            Edit::SetDegradation {
                id: id(),
                degradation: 1.5,
            },
            Edit::InsertVertex {
                id: id(),
                vertex: 9,
                at: [0.0, 0.0],
            },
            Edit::MoveVertex {
                id: id(),
                vertex: 9,
                to: [0.0, 0.0],
            },
            Edit::SetCircles {
                id: id(),
                circles: Some(0),
            },
            Edit::SetPriority {
                id: id(),
                priority: Some(f64::NAN),
            },
            Edit::SetPolygon {
                id: id(),
                polygon: rectangle_ring(Point::new(0.0, 0.0), Point::new(2.0, 2.0)),
            },
            Edit::RemoveRegion {
                id: "nonesuch".to_string(),
            },
            Edit::AddRegion(document.regions[0].clone()),
            Edit::SetOrigin {
                origin: Some(GeoOrigin {
                    lon: 200.0,
                    lat: 0.0,
                }),
            },
            Edit::SetFleet(Fleet {
                uavs: 0,
                energy_j: 1.0,
                payload_kg: 1.0,
                ..sward_core::model::DEFAULT_FLEET
            }),
            Edit::SetFleet(Fleet {
                uavs: 2,
                energy_j: -1.0,
                payload_kg: 1.0,
                ..sward_core::model::DEFAULT_FLEET
            }),
            Edit::SetPhysics(Physics {
                circle_radius_m: 0.0,
                ..Physics::default()
            }),
            Edit::SetCellRule(CellRule {
                max_circles_per_cell: 0,
            }),
            Edit::RenameScenario("  ".to_string()),
            Edit::MoveDepot {
                to: Point::new(f64::INFINITY, 0.0),
            },
        ];
        for edit in refusals {
            let label = edit.label();
            assert!(
                history.apply(&mut document, edit).is_err(),
                "{label} accepted"
            );
            assert_eq!(document, before, "{label} changed the document");
        }
        assert_eq!(history, history_before);
    }

    /// A new edit after an undo clears what could have been redone.
    #[test]
    fn a_new_edit_clears_redo() {
        let mut document = small_document();
        let mut history = History::default();
        history
            .apply(
                &mut document,
                Edit::SetDegradation {
                    id: id(),
                    degradation: 0.6,
                },
            )
            .expect("valid");
        assert!(history.undo(&mut document));
        assert!(history.can_redo());
        history
            .apply(
                &mut document,
                Edit::SetDegradation {
                    id: id(),
                    degradation: 0.7,
                },
            )
            .expect("valid");
        assert!(!history.can_redo());
        assert!(!history.redo(&mut document));
        assert_eq!(document.regions[0].degradation, 0.7);
    }

    /// The history keeps only its depth's newest steps, and an edit that changes nothing
    /// records nothing.
    #[test]
    fn the_depth_is_capped_and_no_ops_are_not_recorded() {
        let mut document = small_document();
        let mut history = History::with_depth(3);
        for k in 1..=6 {
            let degradation = 0.3 + 0.05 * f64::from(k);
            history
                .apply(
                    &mut document,
                    Edit::SetDegradation {
                        id: id(),
                        degradation,
                    },
                )
                .expect("valid");
        }
        assert_eq!(history.undo_depth(), 3);
        let unchanged = document.regions[0].degradation;
        history
            .apply(
                &mut document,
                Edit::SetDegradation {
                    id: id(),
                    degradation: unchanged,
                },
            )
            .expect("valid");
        assert_eq!(history.undo_depth(), 3);
        while history.undo(&mut document) {}
        assert!((document.regions[0].degradation - 0.45).abs() < 1e-12);
    }

    /// Undo during an open gesture closes it, so the next edit is a step of its own.
    #[test]
    fn undo_closes_an_open_gesture() {
        let mut document = small_document();
        let mut history = History::default();
        history.begin_gesture();
        history
            .apply(
                &mut document,
                Edit::MoveRegion {
                    id: id(),
                    dx: 1.0,
                    dy: 0.0,
                },
            )
            .expect("valid");
        assert!(history.undo(&mut document));
        assert!(!history.in_gesture());
        history
            .apply(
                &mut document,
                Edit::MoveRegion {
                    id: id(),
                    dx: 1.0,
                    dy: 0.0,
                },
            )
            .expect("valid");
        assert_eq!(history.undo_depth(), 1);
    }

    /// Point regions refuse vertex edits and clearing their circles.
    #[test]
    fn point_regions_keep_their_circles() {
        let mut document = small_document();
        let mut point = document.new_region(Outline::Point([5.0, 5.0]));
        point.circles = Some(4);
        let pid = point.id.clone();
        apply(&mut document, Edit::AddRegion(point)).expect("valid");
        let error = apply(
            &mut document,
            Edit::SetCircles {
                id: pid.clone(),
                circles: None,
            },
        )
        .expect_err("refused");
        assert!(error.0.contains("circles must be given"), "{error}");
        assert!(apply(
            &mut document,
            Edit::MoveVertex {
                id: pid,
                vertex: 0,
                to: [0.0, 0.0]
            }
        )
        .is_err());
    }

    /// A triangle keeps its three vertices: deleting one is refused with a hint.
    #[test]
    fn a_triangle_cannot_lose_a_vertex() {
        let mut document = small_document();
        apply(
            &mut document,
            Edit::DeleteVertex {
                id: id(),
                vertex: 0,
            },
        )
        .expect("square to triangle");
        let error = apply(
            &mut document,
            Edit::DeleteVertex {
                id: id(),
                vertex: 0,
            },
        )
        .expect_err("refused");
        assert!(error.0.contains("delete the region instead"), "{error}");
    }

    /// These checks again in headless Chromium, where the page runs (run-in-browser is
    /// configured once for the binary, in `autosave::browser_tests`).
    #[cfg(target_arch = "wasm32")]
    mod in_browser {
        use wasm_bindgen_test::wasm_bindgen_test;

        /// `undo_and_redo_round_trip_every_edit_kind`, in the browser.
        #[wasm_bindgen_test]
        fn undo_and_redo_round_trip_every_edit_kind() {
            super::undo_and_redo_round_trip_every_edit_kind();
        }

        /// `a_gesture_is_one_undo_step`, in the browser.
        #[wasm_bindgen_test]
        fn a_gesture_is_one_undo_step() {
            super::a_gesture_is_one_undo_step();
        }

        /// `a_refused_edit_leaves_everything_untouched`, in the browser.
        #[wasm_bindgen_test]
        fn a_refused_edit_leaves_everything_untouched() {
            super::a_refused_edit_leaves_everything_untouched();
        }

        /// `a_new_edit_clears_redo`, in the browser.
        #[wasm_bindgen_test]
        fn a_new_edit_clears_redo() {
            super::a_new_edit_clears_redo();
        }

        /// `the_depth_is_capped_and_no_ops_are_not_recorded`, in the browser.
        #[wasm_bindgen_test]
        fn the_depth_is_capped_and_no_ops_are_not_recorded() {
            super::the_depth_is_capped_and_no_ops_are_not_recorded();
        }
    }
}
