//! What the map shows of the workbench's state, assembled as data: the instance drawn
//! (the planned copy while a plan is shown, else the document's), its routes, the
//! outlines of regions split into cells, the selected region with its cells, and the UAV
//! markers at the animation's time. Pure, so it is tested natively; the map's effect
//! only draws it.

use sward_core::planner::Solution;
use sward_core::Instance;

use crate::state::document::{BuiltInstance, Document, ShapeIndex};
use crate::state::mission::{markers_at, Marker};
use crate::state::planning::PlannedRun;
use crate::state::tools::Selection;
use crate::state::view::RoutePolyline;

/// The selected document region as the map draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct SelectedRegion<'a> {
    /// Its document index.
    pub region: usize,
    pub vertex: Option<usize>,
    /// Its polygon; `None` for a region known by its position.
    pub ring: Option<&'a [[f64; 2]]>,
    /// The drawn instance's regions that stand for it (its cells).
    pub cells: Vec<usize>,
}

/// Everything the map draws of the state, but the view, the preview and the background.
#[derive(Debug, Clone, PartialEq)]
pub struct MapLayers<'a> {
    pub instance: &'a Instance,
    /// The plan's routes, while a plan is shown.
    pub solution: Option<&'a Solution>,
    /// Their lines round the no-fly zones (empty without a plan).
    pub routes: &'a [RoutePolyline],
    /// The polygons of document regions drawn as several cells.
    pub split_outlines: Vec<&'a [[f64; 2]]>,
    pub selection: Option<SelectedRegion<'a>>,
    /// The UAVs at playback time `t_s`, while a plan is shown.
    pub markers: Vec<Marker>,
}

/// The map's layers for `doc` (built as `built`), the plan shown (`run`), the tools'
/// `selection` and the animation's time `t_s`. A plan is only ever shown while it fits
/// the document, so its instance is the one drawn; a selection of a region the document
/// no longer has draws nothing.
pub fn map_layers<'a>(
    doc: &'a Document,
    built: &'a BuiltInstance,
    run: Option<&'a PlannedRun>,
    selection: Option<Selection>,
    t_s: f64,
) -> MapLayers<'a> {
    let instance = run.map_or(&built.instance, |run| &run.instance);
    let selection = selection.and_then(|selection| {
        let (ring, cells) = match doc.shape_at(selection.region)? {
            ShapeIndex::Region(k) => (
                doc.regions.get(k)?.outline.polygon(),
                drawn_cells(built, instance, built.cells_of(k)),
            ),
            // A zone or the boundary: its ring, no cells.
            shape => (doc.airspace_ring(shape), Vec::new()),
        };
        Some(SelectedRegion {
            region: selection.region,
            vertex: selection.vertex,
            ring,
            cells,
        })
    });
    MapLayers {
        instance,
        solution: run.map(|run| &run.solution),
        routes: run.map_or(&[], |run| run.routes.as_slice()),
        split_outlines: built.split_outlines(doc),
        selection,
        markers: run.map_or_else(Vec::new, |run| markers_at(&run.timelines, t_s)),
    }
}

/// The built instance's `cells` as regions of the `drawn` one: the same where it is the
/// built instance, found by id where it is a later sortie of a campaign (what the earlier
/// sorties left, without the regions they finished).
fn drawn_cells(built: &BuiltInstance, drawn: &Instance, cells: Vec<usize>) -> Vec<usize> {
    if std::ptr::eq(drawn, &built.instance) || drawn.regions == built.instance.regions {
        return cells;
    }
    cells
        .into_iter()
        .filter_map(|cell| {
            let id = &built.instance.regions.get(cell)?.id;
            drawn.regions.iter().position(|region| &region.id == id)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::small_document;
    use crate::state::document::Outline;
    use crate::state::planning::plan_here;
    use crate::state::tools::rectangle_ring;
    use sward_core::Point;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A document of one region split into cells (a 200 m square) and one small region.
    fn split_document() -> Document {
        let mut document = small_document();
        let big = document.new_region(Outline::Polygon(rectangle_ring(
            Point::new(-300.0, -300.0),
            Point::new(-100.0, -100.0),
        )));
        document.regions.push(big);
        document
    }

    /// Without a plan the document's instance is drawn, with no routes and no markers;
    /// the split region's outline is drawn over its cells.
    #[test]
    fn without_a_plan_the_document_is_drawn_bare() {
        let doc = split_document();
        let built = doc.build();
        let layers = map_layers(&doc, &built, None, None, 0.0);
        assert_eq!(layers.instance, &built.instance);
        assert!(layers.solution.is_none() && layers.markers.is_empty());
        assert_eq!(layers.split_outlines.len(), 1);
        assert_eq!(
            Some(layers.split_outlines[0]),
            doc.regions[1].outline.polygon()
        );
        assert!(layers.selection.is_none());
    }

    /// With a plan, its instance and routes are drawn and every UAV has a marker at the
    /// animation's time.
    #[test]
    fn a_plan_draws_its_routes_and_a_marker_per_uav() {
        let doc = split_document();
        let built = doc.build();
        let run = plan_here(&built.instance, 2, "greedy", &|| 0.0).expect("plans");
        let layers = map_layers(&doc, &built, Some(&run), None, 30.0);
        assert_eq!(layers.instance, &run.instance);
        assert_eq!(layers.solution, Some(&run.solution));
        assert_eq!(layers.markers.len(), run.timelines.len());
        assert_eq!(layers.markers, markers_at(&run.timelines, 30.0));
    }

    /// A selected split region brings its ring, vertex and all its cells; a selection
    /// past the document's regions (stale after an undo) draws nothing.
    #[test]
    fn the_selection_brings_its_ring_and_cells() {
        let doc = split_document();
        let built = doc.build();
        let selected = Selection {
            region: 1,
            vertex: Some(2),
        };
        let layers = map_layers(&doc, &built, None, Some(selected), 0.0);
        let selection = layers.selection.expect("selected");
        assert_eq!(selection.ring, doc.regions[1].outline.polygon());
        assert_eq!(selection.vertex, Some(2));
        assert_eq!(selection.cells, built.cells_of(1));
        assert!(selection.cells.len() > 1, "the big square is split");
        let stale = Selection {
            region: doc.regions.len(),
            vertex: None,
        };
        assert!(map_layers(&doc, &built, None, Some(stale), 0.0)
            .selection
            .is_none());
    }

    /// A later sortie of a campaign draws what the earlier ones left: the selected
    /// region's cells are found there by id, not by their place in the document's.
    #[test]
    fn a_later_sortie_draws_the_selected_cells_by_id() {
        let doc = split_document();
        let built = doc.build();
        let mut restored = vec![0; built.instance.regions.len()];
        restored[0] = built.instance.regions[0].circles;
        let left = sward_core::campaign::remaining(&built.instance, &restored);
        let run = plan_here(&left, 2, "greedy", &|| 0.0).expect("plans");
        let selected = Selection {
            region: 1,
            vertex: None,
        };
        let layers = map_layers(&doc, &built, Some(&run), Some(selected), 0.0);
        let cells = layers.selection.expect("selected").cells;
        let ids = |instance: &Instance, cells: &[usize]| -> Vec<String> {
            cells
                .iter()
                .map(|&c| instance.regions[c].id.clone())
                .collect()
        };
        assert_eq!(cells.len(), built.cells_of(1).len());
        assert_eq!(
            ids(&run.instance, &cells),
            ids(&built.instance, &built.cells_of(1))
        );
        assert_ne!(cells, built.cells_of(1), "the places moved");
    }
}
