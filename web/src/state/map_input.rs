//! What the map's input asks of the workbench, as pure functions of the event and the
//! document: a tool's outcome becomes one [`MapAction`] (an edit, a depot move, a pan),
//! a key press becomes one [`Shortcut`], an arrow key a pan, a wheel turn a distance in
//! pixels. The map panel only reads the browser's events and carries the answers out.

use sward_core::Point;

use crate::state::document::{Document, Outline};
use crate::state::history::Edit;
use crate::state::tools::{Key, Tool, ToolOutcome};

/// How far one arrow key pans the map, in CSS pixels.
pub const ARROW_PAN_PX: f64 = 60.0;

/// The pixels of one wheel "line" (`DOM_DELTA_LINE`).
const WHEEL_LINE_PX: f64 = 16.0;

/// What one tool outcome asks of the workbench.
#[derive(Debug, Clone, PartialEq)]
pub enum MapAction {
    /// Nothing to carry out (the tools' preview or selection may have changed).
    Nothing,
    /// A new region from a finished shape: the edit is [`Edit::AddRegion`].
    AddRegion { id: String, edit: Edit },
    /// Delete a region (said in the status line when it is done).
    DeleteRegion { id: String, edit: Edit },
    /// Any other edit of the document.
    Edit(Edit),
    /// Move the depot (the workbench keeps the map still on the ground).
    MoveDepot(Point),
    /// Pan the view by `[right, down]` CSS pixels.
    Pan([f64; 2]),
}

/// What `outcome` asks of the workbench editing `doc`: outcomes that name a region the
/// document no longer has ask for nothing.
pub fn map_action(outcome: ToolOutcome, doc: &Document) -> MapAction {
    let id_of = |index: usize| doc.regions.get(index).map(|region| region.id.clone());
    let edit_of = |index: usize, edit: &dyn Fn(String) -> Edit| {
        id_of(index).map_or(MapAction::Nothing, |id| MapAction::Edit(edit(id)))
    };
    match outcome {
        ToolOutcome::None | ToolOutcome::Preview | ToolOutcome::Select(_) => MapAction::Nothing,
        ToolOutcome::Finished(ring) => {
            let region = doc.new_region(Outline::Polygon(ring));
            MapAction::AddRegion {
                id: region.id.clone(),
                edit: Edit::AddRegion(region),
            }
        }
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

    fn demo() -> Document {
        Document::from_instance(&Instance::from_json(DEMO).expect("demo").instance)
    }

    /// A finished shape becomes one AddRegion edit with the document's next free id.
    #[test]
    fn a_finished_ring_adds_a_region_with_a_fresh_id() {
        let doc = demo();
        let ring = vec![[0.0, 0.0], [50.0, 0.0], [50.0, 50.0]];
        let MapAction::AddRegion { id, edit } = map_action(ToolOutcome::Finished(ring), &doc)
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
                &doc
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
                &doc
            ),
            MapAction::Edit(Edit::InsertVertex {
                id: first.clone(),
                vertex: 3,
                at: [3.0, 4.0]
            })
        );
        assert_eq!(
            map_action(ToolOutcome::DeleteRegion { region: 0 }, &doc),
            MapAction::DeleteRegion {
                id: first.clone(),
                edit: Edit::RemoveRegion { id: first }
            }
        );
        let past = doc.regions.len();
        assert_eq!(
            map_action(ToolOutcome::DeleteRegion { region: past }, &doc),
            MapAction::Nothing
        );
        assert_eq!(
            map_action(
                ToolOutcome::DeleteVertex {
                    region: past,
                    vertex: 0
                },
                &doc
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
            map_action(ToolOutcome::MoveDepot { to }, &doc),
            MapAction::MoveDepot(to)
        );
        assert_eq!(
            map_action(ToolOutcome::MoveLanding { to }, &doc),
            MapAction::Edit(Edit::MoveLanding { to: Some(to) })
        );
        assert_eq!(
            map_action(
                ToolOutcome::Pan {
                    by_screen: [3.0, -4.0]
                },
                &doc
            ),
            MapAction::Pan([3.0, -4.0])
        );
        assert_eq!(map_action(ToolOutcome::Preview, &doc), MapAction::Nothing);
        assert_eq!(
            map_action(ToolOutcome::Select(Some(0)), &doc),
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
