//! What the map's input asks of the workbench, as pure functions of the event and the
//! document: a tool's outcome becomes one [`MapAction`] (an edit, a depot move, a pan),
//! a key press becomes one [`Shortcut`], an arrow key a pan, a wheel turn a distance in
//! pixels. The map panel only reads the browser's events and carries the answers out.

use sward_core::Point;

use crate::state::document::{Document, Outline, ShapeIndex};
use crate::state::history::Edit;
use crate::state::tools::{Key, Tool, ToolOutcome};

/// How far one arrow key pans the map, in CSS pixels.
pub const ARROW_PAN_PX: f64 = 60.0;

/// The pixels of one wheel "line" (`DOM_DELTA_LINE`).
const WHEEL_LINE_PX: f64 = 16.0;

/// What a finished shape becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DrawTarget {
    #[default]
    Region,
    /// A no-fly zone, grown by the margin (docs/AIRSPACE.md).
    NoFly,
    /// The field's boundary (it replaces the one there was).
    Boundary,
}

impl DrawTarget {
    pub const ALL: [DrawTarget; 3] = [DrawTarget::Region, DrawTarget::NoFly, DrawTarget::Boundary];

    /// The value of the page's "Draw" choice.
    pub fn value(self) -> &'static str {
        match self {
            DrawTarget::Region => "region",
            DrawTarget::NoFly => "no-fly",
            DrawTarget::Boundary => "boundary",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            DrawTarget::Region => "Region to seed",
            DrawTarget::NoFly => "No-fly zone",
            DrawTarget::Boundary => "Field boundary",
        }
    }

    pub fn from_value(value: &str) -> Option<DrawTarget> {
        DrawTarget::ALL.into_iter().find(|t| t.value() == value)
    }
}

/// How the drawing tools' shapes land in the document: as what, and a no-fly zone's
/// safety margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawAs {
    pub target: DrawTarget,
    /// Metres the polygon of a drawn no-fly zone grows by.
    pub margin_m: f64,
}

impl Default for DrawAs {
    fn default() -> Self {
        DrawAs {
            target: DrawTarget::Region,
            margin_m: DEFAULT_ZONE_MARGIN_M,
        }
    }
}

/// The safety margin a drawn no-fly zone starts with, m: a rotor's span plus a GNSS
/// error, about what agricultural drones keep from an obstacle.
pub const DEFAULT_ZONE_MARGIN_M: f64 = 5.0;

/// The largest safety margin a drawn zone takes, m: wider is a slip of the unit.
pub const MAX_ZONE_MARGIN_M: f64 = 1_000.0;

/// The margin field's text as metres, or why not, in one line.
pub fn parse_zone_margin(text: &str) -> Result<f64, String> {
    let text = text.trim();
    match text.parse::<f64>() {
        Ok(m) if (0.0..=MAX_ZONE_MARGIN_M).contains(&m) => Ok(m),
        _ => Err(format!(
            "The margin {text:?} is not a number of metres from 0 to {MAX_ZONE_MARGIN_M}; it stays as it was."
        )),
    }
}

/// What one tool outcome asks of the workbench.
#[derive(Debug, Clone, PartialEq)]
pub enum MapAction {
    /// Nothing to carry out (the tools' preview or selection may have changed).
    Nothing,
    /// A new region from a finished shape: the edit is [`Edit::AddRegion`].
    AddRegion { id: String, edit: Edit },
    /// Delete a region (said in the status line when it is done).
    DeleteRegion { id: String, edit: Edit },
    /// A no-fly zone or the boundary drawn, changed or deleted: the edit, and what the
    /// status line says once it is done.
    Airspace { edit: Edit, said: String },
    /// Any other edit of the document.
    Edit(Edit),
    /// Move the depot (the workbench keeps the map still on the ground).
    MoveDepot(Point),
    /// Pan the view by `[right, down]` CSS pixels.
    Pan([f64; 2]),
}

/// What `outcome` asks of the workbench editing `doc`, drawing as `draw`: outcomes that
/// name a shape the document no longer has ask for nothing. The tools know every shape by
/// its place in [`Document::shape_rings`]; a zone's or the boundary's change is one edit
/// of its whole ring.
pub fn map_action(outcome: ToolOutcome, doc: &Document, draw: DrawAs) -> MapAction {
    let shape_index = match &outcome {
        ToolOutcome::MoveVertex { region, .. }
        | ToolOutcome::InsertVertex { region, .. }
        | ToolOutcome::DeleteVertex { region, .. }
        | ToolOutcome::MoveRegion { region, .. }
        | ToolOutcome::DeleteRegion { region } => doc.shape_at(*region),
        _ => None,
    };
    if let Some(shape @ (ShapeIndex::Zone(_) | ShapeIndex::Boundary)) = shape_index {
        return airspace_action(outcome, doc, shape);
    }
    let id_of = |index: usize| doc.regions.get(index).map(|region| region.id.clone());
    let edit_of = |index: usize, edit: &dyn Fn(String) -> Edit| {
        id_of(index).map_or(MapAction::Nothing, |id| MapAction::Edit(edit(id)))
    };
    match outcome {
        ToolOutcome::None | ToolOutcome::Preview | ToolOutcome::Select(_) => MapAction::Nothing,
        ToolOutcome::Finished(ring) => match draw.target {
            DrawTarget::Region => {
                let region = doc.new_region(Outline::Polygon(ring));
                MapAction::AddRegion {
                    id: region.id.clone(),
                    edit: Edit::AddRegion(region),
                }
            }
            DrawTarget::NoFly => {
                let zone = doc.new_zone(&ring, draw.margin_m);
                let said = format!(
                    "Added no-fly zone {}{}: routes go round it. Ctrl+Z undoes.",
                    zone.id,
                    zone.margin_m
                        .map_or_else(String::new, |m| format!(" with a {m} m margin"))
                );
                MapAction::Airspace {
                    edit: Edit::AddZone(zone),
                    said,
                }
            }
            DrawTarget::Boundary => MapAction::Airspace {
                edit: Edit::SetBoundary(Some(ring)),
                said: "Set the field's boundary: routes stay inside it. Ctrl+Z undoes.".to_string(),
            },
        },
        ToolOutcome::MoveVertex { region, vertex, to } => {
            edit_of(region, &|id| Edit::MoveVertex { id, vertex, to })
        }
        ToolOutcome::InsertVertex { region, after, at } => {
            edit_of(region, &|id| Edit::InsertVertex {
                id,
                vertex: after + 1,
                at,
            })
        }
        ToolOutcome::DeleteVertex { region, vertex } => {
            edit_of(region, &|id| Edit::DeleteVertex { id, vertex })
        }
        ToolOutcome::MoveRegion { region, by } => edit_of(region, &|id| Edit::MoveRegion {
            id,
            dx: by[0],
            dy: by[1],
        }),
        ToolOutcome::DeleteRegion { region } => match id_of(region) {
            Some(id) => MapAction::DeleteRegion {
                edit: Edit::RemoveRegion { id: id.clone() },
                id,
            },
            None => MapAction::Nothing,
        },
        ToolOutcome::MoveDepot { to } => MapAction::MoveDepot(to),
        ToolOutcome::MoveLanding { to } => MapAction::Edit(Edit::MoveLanding { to: Some(to) }),
        ToolOutcome::Pan { by_screen } => MapAction::Pan(by_screen),
    }
}

/// A tool's change of a no-fly zone or of the boundary (`shape`) as one edit of its ring.
fn airspace_action(outcome: ToolOutcome, doc: &Document, shape: ShapeIndex) -> MapAction {
    let Some(ring) = doc.airspace_ring(shape) else {
        return MapAction::Nothing;
    };
    let mut ring = ring.to_vec();
    match outcome {
        ToolOutcome::MoveVertex { vertex, to, .. } if vertex < ring.len() => ring[vertex] = to,
        ToolOutcome::InsertVertex { after, at, .. } if after < ring.len() => {
            ring.insert(after + 1, at);
        }
        ToolOutcome::DeleteVertex { vertex, .. } if vertex < ring.len() && ring.len() > 3 => {
            ring.remove(vertex);
        }
        ToolOutcome::MoveRegion { by, .. } => {
            for p in &mut ring {
                *p = [p[0] + by[0], p[1] + by[1]];
            }
        }
        ToolOutcome::DeleteRegion { .. } => {
            return match shape {
                ShapeIndex::Zone(k) => {
                    let id = doc.airspace.no_fly[k].id.clone();
                    MapAction::Airspace {
                        said: format!("Deleted no-fly zone {id}. Ctrl+Z brings it back."),
                        edit: Edit::RemoveZone { id },
                    }
                }
                _ => MapAction::Airspace {
                    edit: Edit::SetBoundary(None),
                    said: "Removed the field's boundary. Ctrl+Z brings it back.".to_string(),
                },
            };
        }
        _ => return MapAction::Nothing,
    }
    let edit = match shape {
        ShapeIndex::Zone(k) => Edit::ReshapeZone {
            id: doc.airspace.no_fly[k].id.clone(),
            polygon: ring,
        },
        _ => Edit::SetBoundary(Some(ring)),
    };
    MapAction::Edit(edit)
}

/// The status line after a region was added with `circles` circles.
pub fn added_region_message(id: &str, circles: u32) -> String {
    format!(
        "Added region {id}: {circles} circle{}. Set its degradation in the region panel; Ctrl+Z undoes.",
        if circles == 1 { "" } else { "s" }
    )
}

/// The status line after a polygon was refused with `refusal` and handed back open.
pub fn reopened_polygon_message(refusal: &str) -> String {
    format!(
        "{refusal} The polygon is open again: Backspace removes its last vertex, Esc discards it."
    )
}

/// A key press as the window saw it, outside any text field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct KeyPress<'a> {
    /// The key's `key` value (`"z"`, `"Enter"`, `"?"`).
    pub key: &'a str,
    pub ctrl: bool,
    pub meta: bool,
    pub alt: bool,
    pub shift: bool,
    /// Whether the focus is on a button, link or summary (Enter presses it instead).
    pub on_control: bool,
    /// Whether the shortcut dialog is open (it takes only `?` and the history keys).
    pub help_open: bool,
}

/// What a key asks of the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shortcut {
    Undo,
    Redo,
    ToggleHelp,
    /// A key for the editing tools (finish, cancel, delete a vertex or region).
    Tool(Key),
    Choose(Tool),
    ZoomIn,
    ZoomOut,
    Fit,
}

/// The shortcut `press` asks for, if any: Ctrl (or Cmd) with Z, Shift+Z or Y for the
/// history; `?` for the dialog; Enter, Esc, Backspace and Delete for the tools; V, P, R,
/// C for a tool; `+`, `-` and F for the zoom. Other modifiers leave the key to the
/// browser.
pub fn shortcut(press: KeyPress) -> Option<Shortcut> {
    let command = press.ctrl || press.meta;
    if command && !press.alt {
        return match press.key.to_ascii_lowercase().as_str() {
            "z" if press.shift => Some(Shortcut::Redo),
            "z" => Some(Shortcut::Undo),
            "y" => Some(Shortcut::Redo),
            _ => None,
        };
    }
    if command || press.alt {
        return None;
    }
    if press.key == "?" {
        return Some(Shortcut::ToggleHelp);
    }
    if press.help_open {
        return None;
    }
    let shortcut = match press.key {
        "Enter" if !press.on_control => Shortcut::Tool(Key::Enter),
        "Escape" => Shortcut::Tool(Key::Escape),
        "Backspace" => Shortcut::Tool(Key::Backspace),
        "Delete" => Shortcut::Tool(Key::Delete),
        "v" | "V" => Shortcut::Choose(Tool::Select),
        "p" | "P" => Shortcut::Choose(Tool::Polygon),
        "r" | "R" => Shortcut::Choose(Tool::Rectangle),
        "c" | "C" => Shortcut::Choose(Tool::Circle),
        "+" | "=" => Shortcut::ZoomIn,
        "-" | "_" => Shortcut::ZoomOut,
        "f" | "F" => Shortcut::Fit,
        _ => return None,
    };
    Some(shortcut)
}

/// The pan `[right, down]` in CSS pixels that an arrow key asks for while the map has
/// the focus (the map moves with the arrow: Left shows what lies west).
pub fn arrow_pan(key: &str) -> Option<[f64; 2]> {
    match key {
        "ArrowLeft" => Some([ARROW_PAN_PX, 0.0]),
        "ArrowRight" => Some([-ARROW_PAN_PX, 0.0]),
        "ArrowUp" => Some([0.0, ARROW_PAN_PX]),
        "ArrowDown" => Some([0.0, -ARROW_PAN_PX]),
        _ => None,
    }
}

/// How a wheel event counts its delta (`WheelEvent.deltaMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelMode {
    Pixels,
    Lines,
    Pages,
}

impl WheelMode {
    /// From `deltaMode` (0 pixels, 1 lines, 2 pages; anything else counts as pixels).
    pub fn from_dom(mode: u32) -> Self {
        match mode {
            1 => WheelMode::Lines,
            2 => WheelMode::Pages,
            _ => WheelMode::Pixels,
        }
    }
}

/// A wheel turn's vertical distance in CSS pixels, a page being `page_px` tall.
pub fn wheel_pixels(delta: f64, mode: WheelMode, page_px: f64) -> f64 {
    delta
        * match mode {
            WheelMode::Pixels => 1.0,
            WheelMode::Lines => WHEEL_LINE_PX,
            WheelMode::Pages => page_px,
        }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::DEMO;
    use crate::state::document::Document;
    use sward_core::Instance;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Drawn as a no-fly zone, a finished ring becomes one AddZone edit of the ring grown
    /// by the margin; as the boundary, one SetBoundary edit of the ring itself.
    #[test]
    fn a_finished_ring_becomes_a_zone_or_the_boundary_as_chosen() {
        let doc = demo();
        let ring = vec![
            [400.0, 400.0],
            [450.0, 400.0],
            [450.0, 450.0],
            [400.0, 450.0],
        ];
        let zone = DrawAs {
            target: DrawTarget::NoFly,
            margin_m: 5.0,
        };
        let MapAction::Airspace {
            edit: Edit::AddZone(added),
            said,
        } = map_action(ToolOutcome::Finished(ring.clone()), &doc, zone)
        else {
            panic!("a zone should be added");
        };
        assert_eq!(added.margin_m, Some(5.0));
        assert!(sward_core::shape::area_m2(&added.polygon) > 50.0 * 50.0 + 4.0 * 50.0 * 5.0);
        assert!(
            said.contains(&added.id) && said.contains("5 m margin"),
            "{said}"
        );
        let boundary = DrawAs {
            target: DrawTarget::Boundary,
            ..zone
        };
        assert!(matches!(
            map_action(ToolOutcome::Finished(ring.clone()), &doc, boundary),
            MapAction::Airspace { edit: Edit::SetBoundary(Some(ref b)), .. } if *b == ring
        ));
    }

    /// The tools' outcomes on a zone (after the regions in their list) become one edit of
    /// its whole ring, and Delete removes it; on the boundary likewise.
    #[test]
    fn zone_and_boundary_outcomes_edit_their_rings() {
        let mut doc = demo();
        let square = vec![
            [400.0, 400.0],
            [450.0, 400.0],
            [450.0, 450.0],
            [400.0, 450.0],
        ];
        let zone = doc.new_zone(&square, 0.0);
        let id = zone.id.clone();
        doc.airspace.no_fly.push(zone);
        doc.airspace.boundary = Some(vec![
            [-2000.0, -2000.0],
            [3000.0, -2000.0],
            [3000.0, 3000.0],
            [-2000.0, 3000.0],
        ]);
        let at = doc.regions.len();
        let draw = DrawAs::default();
        let moved = map_action(
            ToolOutcome::MoveVertex {
                region: at,
                vertex: 1,
                to: [460.0, 400.0],
            },
            &doc,
            draw,
        );
        let mut want = square.clone();
        want[1] = [460.0, 400.0];
        assert_eq!(
            moved,
            MapAction::Edit(Edit::ReshapeZone {
                id: id.clone(),
                polygon: want
            })
        );
        let shifted = map_action(
            ToolOutcome::MoveRegion {
                region: at,
                by: [1.0, 2.0],
            },
            &doc,
            draw,
        );
        assert!(
            matches!(shifted, MapAction::Edit(Edit::ReshapeZone { ref polygon, .. }) if polygon[0] == [401.0, 402.0])
        );
        assert!(matches!(
            map_action(ToolOutcome::DeleteRegion { region: at }, &doc, draw),
            MapAction::Airspace { edit: Edit::RemoveZone { id: ref gone }, .. } if *gone == id
        ));
        assert!(matches!(
            map_action(ToolOutcome::DeleteRegion { region: at + 1 }, &doc, draw),
            MapAction::Airspace {
                edit: Edit::SetBoundary(None),
                ..
            }
        ));
        // A triangle keeps its three vertices.
        let mut triangle = doc.clone();
        triangle.airspace.no_fly[0].polygon.pop();
        assert_eq!(
            map_action(
                ToolOutcome::DeleteVertex {
                    region: at,
                    vertex: 0
                },
                &triangle,
                draw
            ),
            MapAction::Nothing
        );
    }

    /// The margin field takes metres from 0 to 1,000 and says why it refuses anything else.
    #[test]
    fn the_margin_is_metres_in_range() {
        assert_eq!(parse_zone_margin(" 7.5 "), Ok(7.5));
        assert_eq!(parse_zone_margin("0"), Ok(0.0));
        for bad in ["-1", "abc", "1e9", "NaN", ""] {
            let why = parse_zone_margin(bad).expect_err("refused");
            assert!(why.contains("metres"), "{why}");
        }
    }

    fn demo() -> Document {
        Document::from_instance(&Instance::from_json(DEMO).expect("demo").instance)
    }

    /// A finished shape becomes one AddRegion edit with the document's next free id.
    #[test]
    fn a_finished_ring_adds_a_region_with_a_fresh_id() {
        let doc = demo();
        let ring = vec![[0.0, 0.0], [50.0, 0.0], [50.0, 50.0]];
        let MapAction::AddRegion { id, edit } =
            map_action(ToolOutcome::Finished(ring), &doc, DrawAs::default())
        else {
            panic!("a finished ring should add a region");
        };
        assert!(doc.region(&id).is_none(), "the new id {id} is taken");
        assert!(matches!(edit, Edit::AddRegion(ref r) if r.id == id));
    }

    /// Outcomes name regions by index; the edits name them by id, and an index the
    /// document lacks (a stale outcome) asks for nothing.
    #[test]
    fn region_outcomes_become_edits_by_id_and_stale_ones_nothing() {
        let doc = demo();
        let first = doc.regions[0].id.clone();
        assert_eq!(
            map_action(
                ToolOutcome::MoveRegion {
                    region: 0,
                    by: [1.0, 2.0]
                },
                &doc,
                DrawAs::default()
            ),
            MapAction::Edit(Edit::MoveRegion {
                id: first.clone(),
                dx: 1.0,
                dy: 2.0
            })
        );
        assert_eq!(
            map_action(
                ToolOutcome::InsertVertex {
                    region: 0,
                    after: 2,
                    at: [3.0, 4.0]
                },
                &doc,
                DrawAs::default()
            ),
            MapAction::Edit(Edit::InsertVertex {
                id: first.clone(),
                vertex: 3,
                at: [3.0, 4.0]
            })
        );
        assert_eq!(
            map_action(
                ToolOutcome::DeleteRegion { region: 0 },
                &doc,
                DrawAs::default()
            ),
            MapAction::DeleteRegion {
                id: first.clone(),
                edit: Edit::RemoveRegion { id: first }
            }
        );
        let past = doc.regions.len();
        assert_eq!(
            map_action(
                ToolOutcome::DeleteRegion { region: past },
                &doc,
                DrawAs::default()
            ),
            MapAction::Nothing
        );
        assert_eq!(
            map_action(
                ToolOutcome::DeleteVertex {
                    region: past,
                    vertex: 0
                },
                &doc,
                DrawAs::default()
            ),
            MapAction::Nothing
        );
    }

    /// Depot moves, landing moves and pans pass through; previews ask for nothing.
    #[test]
    fn view_and_site_outcomes_pass_through() {
        let doc = demo();
        let to = Point::new(5.0, 6.0);
        assert_eq!(
            map_action(ToolOutcome::MoveDepot { to }, &doc, DrawAs::default()),
            MapAction::MoveDepot(to)
        );
        assert_eq!(
            map_action(ToolOutcome::MoveLanding { to }, &doc, DrawAs::default()),
            MapAction::Edit(Edit::MoveLanding { to: Some(to) })
        );
        assert_eq!(
            map_action(
                ToolOutcome::Pan {
                    by_screen: [3.0, -4.0]
                },
                &doc,
                DrawAs::default()
            ),
            MapAction::Pan([3.0, -4.0])
        );
        assert_eq!(
            map_action(ToolOutcome::Preview, &doc, DrawAs::default()),
            MapAction::Nothing
        );
        assert_eq!(
            map_action(ToolOutcome::Select(Some(0)), &doc, DrawAs::default()),
            MapAction::Nothing
        );
    }

    fn press(key: &str) -> KeyPress<'_> {
        KeyPress {
            key,
            ..KeyPress::default()
        }
    }

    /// The history keys on Ctrl and on Cmd, Shift+Z and Y redo; Alt with them is the
    /// browser's.
    #[test]
    fn the_history_keys_undo_and_redo() {
        let ctrl = |key| KeyPress {
            ctrl: true,
            ..press(key)
        };
        assert_eq!(shortcut(ctrl("z")), Some(Shortcut::Undo));
        assert_eq!(shortcut(ctrl("Z")), Some(Shortcut::Undo));
        assert_eq!(
            shortcut(KeyPress {
                shift: true,
                ..ctrl("Z")
            }),
            Some(Shortcut::Redo)
        );
        assert_eq!(shortcut(ctrl("y")), Some(Shortcut::Redo));
        assert_eq!(
            shortcut(KeyPress {
                meta: true,
                ..press("z")
            }),
            Some(Shortcut::Undo)
        );
        assert_eq!(
            shortcut(KeyPress {
                alt: true,
                ..ctrl("z")
            }),
            None
        );
        assert_eq!(
            shortcut(ctrl("v")),
            None,
            "Ctrl+V stays the browser's paste"
        );
        assert_eq!(
            shortcut(KeyPress {
                alt: true,
                ..press("p")
            }),
            None
        );
    }

    /// Letters choose tools, `+`/`-`/F zoom, and the tools' keys go to the tools; Enter
    /// on a button presses the button.
    #[test]
    fn plain_keys_choose_tools_zoom_and_drive_the_tools() {
        assert_eq!(shortcut(press("p")), Some(Shortcut::Choose(Tool::Polygon)));
        assert_eq!(
            shortcut(press("R")),
            Some(Shortcut::Choose(Tool::Rectangle))
        );
        assert_eq!(shortcut(press("c")), Some(Shortcut::Choose(Tool::Circle)));
        assert_eq!(shortcut(press("v")), Some(Shortcut::Choose(Tool::Select)));
        assert_eq!(shortcut(press("=")), Some(Shortcut::ZoomIn));
        assert_eq!(shortcut(press("-")), Some(Shortcut::ZoomOut));
        assert_eq!(shortcut(press("f")), Some(Shortcut::Fit));
        assert_eq!(shortcut(press("Enter")), Some(Shortcut::Tool(Key::Enter)));
        assert_eq!(
            shortcut(KeyPress {
                on_control: true,
                ..press("Enter")
            }),
            None
        );
        assert_eq!(
            shortcut(press("Backspace")),
            Some(Shortcut::Tool(Key::Backspace))
        );
        assert_eq!(shortcut(press("x")), None);
    }

    /// While the shortcut dialog is open only `?` (closing it) and the history act.
    #[test]
    fn the_open_dialog_takes_only_help_and_history() {
        let open = |key| KeyPress {
            help_open: true,
            ..press(key)
        };
        assert_eq!(shortcut(open("?")), Some(Shortcut::ToggleHelp));
        assert_eq!(shortcut(open("p")), None);
        assert_eq!(shortcut(open("Escape")), None);
        assert_eq!(
            shortcut(KeyPress {
                ctrl: true,
                ..open("z")
            }),
            Some(Shortcut::Undo)
        );
    }

    /// Arrows pan by a fixed step, the map following the arrow; wheel lines and pages
    /// become pixels.
    #[test]
    fn arrows_pan_and_the_wheel_counts_pixels() {
        assert_eq!(arrow_pan("ArrowLeft"), Some([ARROW_PAN_PX, 0.0]));
        assert_eq!(arrow_pan("ArrowDown"), Some([0.0, -ARROW_PAN_PX]));
        assert_eq!(arrow_pan("a"), None);
        assert_eq!(wheel_pixels(3.0, WheelMode::from_dom(1), 600.0), 48.0);
        assert_eq!(wheel_pixels(-1.0, WheelMode::from_dom(2), 600.0), -600.0);
        assert_eq!(wheel_pixels(7.5, WheelMode::from_dom(0), 600.0), 7.5);
        assert_eq!(WheelMode::from_dom(9), WheelMode::Pixels);
    }

    /// The status lines name the region and its circles, singular where one.
    #[test]
    fn the_messages_name_what_happened() {
        assert!(added_region_message("r7", 1).contains("r7: 1 circle."));
        assert!(added_region_message("r7", 3).contains("3 circles."));
        assert!(reopened_polygon_message("Too small.").starts_with("Too small. The polygon"));
    }
}
