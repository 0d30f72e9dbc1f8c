//! The workbench's state and the one path every change takes: the edited [`Document`]
//! and its undo [`History`], autosave behind its [`SaveGate`], the status line, the last
//! planning run, the map's view and the editing tools.
//!
//! Every edit goes through [`Workbench::edit`] (or undo and redo): it is validated and
//! recorded by the history, a refusal goes to the status line in one line, and a change
//! notes the edit for the save gate, drops a plan that no longer matches the document and
//! saves, unless a gesture (a drag, a slider held, a number being typed) is open, in which
//! case the save waits for [`Workbench::end_gesture`]. What the page shows about the
//! document is derived from it by memos ([`Workbench::built`], [`Workbench::info`],
//! [`Workbench::shapes`]).

use leptos::prelude::*;
use sward_core::{Instance, Point};

use crate::state::autosave::{save_string, store, SaveGate, AUTOSAVE_KEY};
use crate::state::document::{BuiltInstance, Document, RegionInfo};
use crate::state::fields::{capitalized, RefusedFields};
use crate::state::history::{Edit, History};
use crate::state::map_input::DrawAs;
use crate::state::mission::Playback;
use crate::state::planning::{CampaignRun, PlannedRun};
pub use crate::state::status::StatusLine;
use crate::state::tools::{Selection, Tool, ToolPreview, ToolState};
use crate::state::view::View;
use crate::ui::canvas::fitted_view;

/// How far the local frame moved between two versions of a document, in metres: what a
/// depot move (or its undo) shifted every region and the landing site by. Read off a
/// region both have (by id), else the landing site; `None` when nothing tells or nothing
/// moved.
pub fn frame_shift(before: &Document, after: &Document) -> Option<[f64; 2]> {
    let from_region = before.regions.iter().find_map(|region| {
        let (_, moved) = after.region(&region.id)?;
        let [x0, y0] = region.outline.position();
        let [x1, y1] = moved.outline.position();
        Some([x1 - x0, y1 - y0])
    });
    let from_landing = || match (before.landing, after.landing) {
        (Some(a), Some(b)) => Some([b.x - a.x, b.y - a.y]),
        _ => None,
    };
    from_region
        .or_else(from_landing)
        .filter(|[dx, dy]| dx.is_finite() && dy.is_finite() && (*dx != 0.0 || *dy != 0.0))
}

/// Whether a plan made for `planned` still fits `current`: everything the planners read
/// is the same (the name and the georeference are not read; the export takes the
/// document's georeference).
pub fn plans_alike(current: &Instance, planned: &Instance) -> bool {
    current.landing == planned.landing
        && current.fleet == planned.fleet
        && current.physics == planned.physics
        && current.regions == planned.regions
}

/// The view that keeps the map still when the frame shifted by `shift` metres (every
/// point's coordinates changed by it while staying on the same ground).
pub fn view_after_shift(view: View, shift: [f64; 2]) -> View {
    view.panned(
        -shift[0] * view.pixels_per_metre,
        shift[1] * view.pixels_per_metre,
    )
}

/// Every signal of the page's state, `Copy` so handlers can capture it whole.
#[derive(Clone, Copy)]
pub struct Workbench {
    /// What the user edits, read-only: every change goes through [`Workbench::edit`] (and
    /// so `history::apply`), undo and redo, or a whole-document load here.
    pub doc: ReadSignal<Document>,
    set_doc: WriteSignal<Document>,
    pub history: RwSignal<History>,
    gate: StoredValue<SaveGate>,
    /// Whether the document changed since it was last saved.
    unsaved: StoredValue<bool>,
    pub status: RwSignal<StatusLine>,
    /// The planner chosen in the planner list.
    pub planner: RwSignal<String>,
    /// The plan shown, read-only: [`Workbench::show_run`] and [`Workbench::forget_run`]
    /// are its one writer.
    pub last_run: ReadSignal<Option<PlannedRun>>,
    set_last_run: WriteSignal<Option<PlannedRun>>,
    /// The campaign shown, whose selected sortie is `last_run`: read-only, written with
    /// it by [`Workbench::show_campaign`], [`Workbench::select_sortie`] and the rest.
    pub campaign: ReadSignal<Option<CampaignRun>>,
    set_campaign: WriteSignal<Option<CampaignRun>>,
    pub exported_bytes: RwSignal<Option<usize>>,
    /// The fields whose text the document refused (Plan waits until none is left).
    pub refused_fields: RwSignal<RefusedFields>,
    /// The mission animation's clock over the last plan (written by the results bar's
    /// handlers and its animation frames).
    pub playback: RwSignal<Playback>,
    /// The instance the planners see (big regions as cells), from the document.
    pub built: Memo<BuiltInstance>,
    /// What the region panel shows about each document region.
    pub info: Memo<Vec<RegionInfo>>,
    /// The document's shapes for the tools' hit-testing ([`Document::shape_rings`]: the
    /// regions, the no-fly zones, the boundary).
    pub shapes: Memo<Vec<Vec<[f64; 2]>>>,
    /// Where the map looks.
    pub view: RwSignal<View>,
    pub tools: StoredValue<ToolState>,
    /// What the page shows of [`Workbench::tools`], copied after each tool event.
    pub tool: RwSignal<Tool>,
    pub selection: RwSignal<Option<Selection>>,
    pub preview: RwSignal<Option<ToolPreview>>,
    /// What a drawn shape becomes (a region, a no-fly zone, the boundary) and a zone's
    /// margin.
    pub draw: RwSignal<DrawAs>,
}

impl Workbench {
    /// The state of a page that opens `document` with `planner` chosen, saving as `gate`
    /// allows, and saying `status`.
    pub fn new(document: Document, planner: String, gate: SaveGate, status: StatusLine) -> Self {
        let (doc, set_doc) = RwSignal::new(document).split();
        let built = Memo::new(move |_| doc.with(Document::build));
        let view = RwSignal::new(built.with_untracked(|b| fitted_view(&b.instance)));
        let (last_run, set_last_run) = RwSignal::new(None).split();
        let (campaign, set_campaign) = RwSignal::new(None).split();
        Workbench {
            doc,
            set_doc,
            history: RwSignal::new(History::default()),
            gate: StoredValue::new(gate),
            unsaved: StoredValue::new(false),
            status: RwSignal::new(status),
            planner: RwSignal::new(planner),
            last_run,
            set_last_run,
            campaign,
            set_campaign,
            exported_bytes: RwSignal::new(None),
            refused_fields: RwSignal::new(RefusedFields::default()),
            playback: RwSignal::new(Playback::default()),
            built,
            info: Memo::new(move |_| doc.with(Document::region_info)),
            shapes: Memo::new(move |_| doc.with(Document::shape_rings)),
            draw: RwSignal::new(DrawAs::default()),
            view,
            tools: StoredValue::new(ToolState::new()),
            tool: RwSignal::new(Tool::Select),
            selection: RwSignal::new(None),
            preview: RwSignal::new(None),
        }
    }

    /// Shows `run` as the plan (its export not yet made), in place of any campaign.
    pub fn show_run(&self, run: PlannedRun) {
        self.set_campaign.set(None);
        self.exported_bytes.set(None);
        self.set_last_run.set(Some(run));
    }

    /// Shows `campaign`, its selected sortie as the plan.
    pub fn show_campaign(&self, campaign: CampaignRun) {
        self.exported_bytes.set(None);
        self.set_last_run.set(campaign.shown().cloned());
        self.set_campaign.set(Some(campaign));
    }

    /// Shows sortie `index` (from 0) of the campaign shown, if it has one.
    pub fn select_sortie(&self, index: usize) {
        let Some(run) = self.campaign.with_untracked(|campaign| {
            campaign
                .as_ref()
                .and_then(|campaign| campaign.sorties.get(index).cloned())
        }) else {
            return;
        };
        self.set_campaign.update(|campaign| {
            if let Some(campaign) = campaign {
                campaign.selected = index;
            }
        });
        self.exported_bytes.set(None);
        self.set_last_run.set(Some(run));
    }

    /// Puts `run`, a new version of the plan shown (its bound proved), in its place: in
    /// the campaign too, where it is the sortie shown.
    pub fn update_shown(&self, run: PlannedRun) {
        self.set_campaign.update(|campaign| {
            if let Some(campaign) = campaign {
                let selected = campaign.selected;
                if let Some(sortie) = campaign.sorties.get_mut(selected) {
                    *sortie = run.clone();
                }
            }
        });
        self.exported_bytes.set(None);
        self.set_last_run.set(Some(run));
    }

    /// The instance the plan shown was planned for: the campaign's where a campaign is
    /// shown (a later sortie's own is what the earlier ones left), else the plan's.
    pub fn planned_instance<T>(&self, read: impl FnOnce(Option<&Instance>) -> T) -> T {
        self.campaign.with_untracked(|campaign| match campaign {
            Some(campaign) => read(Some(&campaign.instance)),
            None => self
                .last_run
                .with_untracked(|run| read(run.as_ref().map(|run| &run.instance))),
        })
    }

    /// Drops the plan shown, and its export (and the campaign it was a sortie of).
    pub fn forget_run(&self) {
        self.set_campaign.set(None);
        self.set_last_run.set(None);
        self.exported_bytes.set(None);
    }

    pub fn say(&self, line: StatusLine) {
        self.status.set(line);
    }

    /// Applies `edit` through the history. A refusal is said in the status line and
    /// changes nothing; a change is followed up ([`Workbench::after_change`]). Returns
    /// whether the document changed.
    pub fn edit(&self, edit: Edit) -> bool {
        let label = edit.label();
        match self.try_edit(edit) {
            Ok(changed) => changed,
            Err(error) => {
                self.say(StatusLine::error(format!("Cannot {label}: {error}")));
                false
            }
        }
    }

    /// [`Workbench::edit`] that leaves saying a refusal (as a sentence) to the caller.
    pub fn try_edit(&self, edit: Edit) -> Result<bool, String> {
        let label = edit.label();
        let before = self.doc.get_untracked();
        let mut next = before.clone();
        let mut outcome = Ok(());
        self.history
            .update(|history| outcome = history.apply(&mut next, edit));
        match outcome {
            Err(error) => Err(sentence(&error.to_string())),
            Ok(()) if next == before => Ok(false),
            Ok(()) => {
                self.set_doc.set(next);
                self.after_change(label);
                Ok(true)
            }
        }
    }

    /// Opens a gesture: until [`Workbench::end_gesture`], edits are one undo step and
    /// autosave waits.
    pub fn begin_gesture(&self) {
        self.history.update_untracked(History::begin_gesture);
    }

    /// Closes the gesture, if one is open, and saves what it changed.
    pub fn end_gesture(&self) {
        let open = self.history.with_untracked(History::in_gesture);
        if open {
            self.history.update_untracked(History::end_gesture);
        }
        if self.unsaved.get_value() {
            self.save();
        }
    }

    /// Takes back the last step; `redo` goes forward again.
    pub fn undo(&self) {
        self.step(true);
    }

    pub fn redo(&self) {
        self.step(false);
    }

    fn step(&self, back: bool) {
        let label = self.history.with_untracked(|history| {
            if back {
                history.undo_label()
            } else {
                history.redo_label()
            }
        });
        let Some(label) = label else {
            self.say(StatusLine::info(if back {
                "Nothing to undo."
            } else {
                "Nothing to redo."
            }));
            return;
        };
        let before = self.doc.get_untracked();
        let mut next = before.clone();
        self.history.update(|history| {
            if back {
                history.undo(&mut next);
            } else {
                history.redo(&mut next);
            }
        });
        self.set_doc.set(next);
        match label {
            // The frame moved back: keep the map where it was on the ground.
            "move depot" => {
                if let Some(shift) = self.doc.with_untracked(|doc| frame_shift(&before, doc)) {
                    self.view
                        .update(|view| *view = view_after_shift(*view, shift));
                }
            }
            "replace all" => self.fit_view(),
            _ => {}
        }
        self.after_change(label);
        self.say(StatusLine::info(format!(
            "{} {label}.",
            if back { "Undid" } else { "Redid" }
        )));
    }

    /// What follows every change of the document: the save gate opens, a plan made for
    /// another instance goes, a selection past the regions goes, and the work is saved
    /// unless a gesture is open.
    fn after_change(&self, label: &'static str) {
        self.gate.update_value(SaveGate::note_edit);
        self.unsaved.set_value(true);
        let stale = self.planned_instance(|planned| {
            planned.is_some_and(|planned| {
                self.built
                    .with_untracked(|built| !plans_alike(&built.instance, planned))
            })
        });
        if stale {
            self.forget_run();
            self.say(StatusLine::info(format!(
                "{}: the plan no longer matches, press Plan again.",
                capitalized(label)
            )));
        } else if self.status.with_untracked(|line| line.is_error) {
            self.say(StatusLine::info(format!(
                "{}. Ctrl+Z undoes it.",
                capitalized(label)
            )));
        }
        let regions = self.doc.with_untracked(|doc| doc.regions.len());
        if self
            .selection
            .get_untracked()
            .is_some_and(|selection| selection.region >= regions)
        {
            self.tools.update_value(|tools| tools.select(None));
            self.sync_tools();
        }
        if !self.history.with_untracked(History::in_gesture) {
            self.save();
        }
    }

    /// Writes the document and the chosen planner to this browser's storage, unless the
    /// gate keeps an unreadable saved copy; a failure is said in the status line.
    pub fn save(&self) {
        if !self.gate.get_value().may_save() {
            return;
        }
        let planner = self.planner.get_untracked();
        let text = self
            .doc
            .with_untracked(|doc| save_string(doc, Some(&planner)));
        match store(AUTOSAVE_KEY, &text) {
            Ok(()) => self.unsaved.set_value(false),
            Err(error) => self.say(StatusLine::error(format!(
                "Your work is not saved in this browser: {error}"
            ))),
        }
    }

    /// Saves if the document changed since the last save (the page is being left).
    pub fn save_if_unsaved(&self) {
        if self.unsaved.get_value() {
            self.save();
        }
    }

    /// Replaces the whole document (a scenario chosen, a file imported) as one undoable
    /// edit; the selection goes and the map fits the new content. Returns whether the
    /// document changed, or why the replacement was refused (the caller says it).
    pub fn replace_document(&self, document: Document) -> Result<bool, String> {
        let replaced = self.try_edit(Edit::ReplaceAll(Box::new(document)))?;
        self.tools.update_value(|tools| tools.select(None));
        self.sync_tools();
        self.fit_view();
        Ok(replaced)
    }

    /// Shows everything in the map.
    pub fn fit_view(&self) {
        let fitted = self
            .built
            .with_untracked(|built| fitted_view(&built.instance));
        self.view.set(fitted);
    }

    /// Copies what the page shows of the tools' state into its signals (each only when
    /// it changed, so nothing redraws for nothing).
    pub fn sync_tools(&self) {
        let (tool, selection, preview) = self
            .tools
            .with_value(|tools| (tools.tool(), tools.selection(), tools.preview()));
        if self.tool.get_untracked() != tool {
            self.tool.set(tool);
        }
        if self.selection.get_untracked() != selection {
            self.selection.set(selection);
        }
        if self.preview.with_untracked(|shown| *shown != preview) {
            self.preview.set(preview);
        }
    }

    /// Switches the map's tool.
    pub fn choose_tool(&self, tool: Tool) {
        self.tools.update_value(|tools| tools.set_tool(tool));
        self.sync_tools();
    }

    /// Selects a document region (or nothing), as a click on the map would.
    pub fn select_region(&self, region: Option<usize>) {
        self.tools.update_value(|tools| tools.select(region));
        self.sync_tools();
    }

    /// The id of the document region at `index`.
    pub fn region_id(&self, index: usize) -> Option<String> {
        self.doc
            .with_untracked(|doc| doc.regions.get(index).map(|region| region.id.clone()))
    }

    /// Moves the depot to `to` and keeps the map still on the ground.
    pub fn move_depot(&self, to: Point) {
        let before = self.doc.get_untracked();
        if self.edit(Edit::MoveDepot { to }) {
            let shift = self
                .doc
                .with_untracked(|doc| frame_shift(&before, doc))
                .unwrap_or([-to.x, -to.y]);
            self.view
                .update(|view| *view = view_after_shift(*view, shift));
        }
    }
}

/// An edit error as the end of a sentence: no trailing full stop doubled.
fn sentence(text: &str) -> String {
    let text = text.trim().trim_end_matches('.');
    format!("{text}.")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::small_document;
    use crate::state::document::Outline;
    use sward_core::Point;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A depot move shifts the frame by minus the move, its undo by the move, and the
    /// view that follows keeps every point where it was on the screen.
    #[test]
    fn a_depot_move_keeps_the_map_still() {
        let before = small_document();
        let mut after = before.clone();
        after.move_depot(Point::new(30.0, -40.0));
        let shift = frame_shift(&before, &after).expect("the frame moved");
        assert_eq!(shift, [-30.0, 40.0]);
        assert_eq!(frame_shift(&after, &before), Some([30.0, -40.0]));
        assert_eq!(frame_shift(&before, &before), None);

        let view = View {
            pixels_per_metre: 2.0,
            origin_left: 100.0,
            origin_top: 300.0,
        };
        let moved = view_after_shift(view, shift);
        let ground = Point::new(110.0, 110.0);
        let shifted = Point::new(ground.x + shift[0], ground.y + shift[1]);
        assert_eq!(view.to_screen(ground), moved.to_screen(shifted));
    }

    /// Without a common region the landing site tells the shift.
    #[test]
    fn the_landing_site_tells_the_shift_of_an_empty_document() {
        let mut before = Document {
            landing: Some(Point::new(10.0, 10.0)),
            ..Document::default()
        };
        before.regions.clear();
        let mut after = before.clone();
        after.move_depot(Point::new(4.0, 2.0));
        assert_eq!(frame_shift(&before, &after), Some([-4.0, -2.0]));
    }

    /// Point regions have no ring to pick; polygons keep theirs; the zones and the
    /// boundary follow the regions.
    #[test]
    fn tools_see_polygons_and_empty_rings_for_points() {
        let mut document = small_document();
        let mut point = document.new_region(Outline::Point([5.0, 5.0]));
        point.circles = Some(3);
        document.regions.push(point);
        let zone = document.new_zone(&[[300.0, 0.0], [320.0, 0.0], [320.0, 20.0]], 0.0);
        document.airspace.no_fly.push(zone);
        document.airspace.boundary = Some(vec![[-900.0, -900.0], [900.0, -900.0], [900.0, 900.0]]);
        let rings = document.shape_rings();
        assert_eq!(rings.len(), 4);
        assert_eq!(rings[0].len(), 4);
        assert!(rings[1].is_empty());
        assert_eq!(rings[2].len(), 3);
        assert_eq!(
            document.shape_at(2),
            Some(crate::state::document::ShapeIndex::Zone(0))
        );
        assert_eq!(
            document.shape_at(3),
            Some(crate::state::document::ShapeIndex::Boundary)
        );
        assert_eq!(document.shape_at(4), None);
    }

    #[test]
    fn sentences_end_once() {
        assert_eq!(sentence("no region r1."), "no region r1.");
        assert_eq!(sentence(" bad "), "bad.");
    }
}
