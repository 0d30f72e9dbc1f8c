//! The map panel: the toolbar beside the map (tools, zoom, undo and redo, help), the
//! canvas and its input with the status line over its top edge, the background control
//! (optional map tiles, [`crate::state::tiles`]) and the keyboard-shortcut dialog.
//!
//! The canvas's pointer events, converted to metres through the current view, go to the
//! editing tools ([`crate::state::tools`]); what a tool reports becomes one action
//! ([`crate::state::map_input::map_action`]: a document edit through [`Workbench::edit`],
//! a depot move or a pan), or a redraw of its preview. Keys are read on the window (not
//! while typing in a field) and turned into shortcuts by
//! [`crate::state::map_input::shortcut`]. The one effect draws the layers that
//! [`crate::state::scene::map_layers`] assembles from the document, the plan, the
//! selection and the animation's time, with the view and the preview, over the
//! background tiles once their images load.
//!
//! The background is a view preference, not part of the document: it bypasses the undo
//! history and is kept in `localStorage` under [`TILES_KEY`]. Off by default, it asks
//! the network for nothing until it is turned on with a valid URL template for a
//! georeferenced document.

use std::collections::HashSet;

use leptos::ev;
use leptos::html;
use leptos::prelude::*;
use sward_core::Point;
use wasm_bindgen::JsCast;
use web_sys::{KeyboardEvent, MouseEvent, PointerEvent, WheelEvent};

use crate::state::autosave::{load, store};
use crate::state::map_input::{
    added_region_message, arrow_pan, map_action, parse_zone_margin, reopened_polygon_message,
    shortcut, wheel_pixels, DrawTarget, KeyPress, MapAction, Shortcut, WheelMode,
};
use crate::state::scene::map_layers;
use crate::state::tiles::{
    cover, tile_layer, tile_note, TileLayer, TileSettings, EXAMPLE_URL, MAX_TILES, MAX_ZOOM,
    TILES_KEY,
};
use crate::state::tools::{
    Key, MapShapes, PickScale, Tool, ToolEvent, ToolOutcome, PICK_TOLERANCE_PX,
};
use crate::state::view::{wheel_zoom_factor, ZOOM_STEP};
use crate::ui::canvas::{
    draw_map_with, MapBackground, MapDrawn, MapOverlay, MapScene, MapSelection, MAP_AREA,
    MAP_SIZE_CSS_PX,
};
use crate::ui::tile_images::TileImages;
use crate::ui::workbench::{StatusLine, Workbench};

/// The browser's device pixel ratio (1 where there is no window).
fn device_pixel_ratio() -> f64 {
    web_sys::window().map_or(1.0, |window| window.device_pixel_ratio())
}

/// The tools of the toolbar: the tool, its button's id, its label, its key, what it does
/// and its icon (an SVG path on a 24-unit grid).
const TOOLS: [(Tool, &str, &str, &str, &str, &str); 4] = [
    (
        Tool::Select,
        "tool-select",
        "Select",
        "V",
        "select, move and reshape regions; drag the depot or the landing site; drag empty ground to pan",
        "M6 3.5l12 7.2-5.3 1.4 3.1 5.6-2.3 1.3-3.1-5.6L6.4 17z",
    ),
    (
        Tool::Polygon,
        "tool-polygon",
        "Polygon",
        "P",
        "click to add vertices; double-click, Enter or a click on the first vertex finishes",
        "M12 3.5l8 6-3 10H7l-3-10z",
    ),
    (
        Tool::Rectangle,
        "tool-rectangle",
        "Rectangle",
        "R",
        "drag from one corner to the other",
        "M4 6.5h16v11H4z",
    ),
    (
        Tool::Circle,
        "tool-circle",
        "Circle",
        "C",
        "drag from the centre out",
        "M12 4a8 8 0 1 0 0 16a8 8 0 1 0 0-16z",
    ),
];

/// A toolbar icon: one stroked path.
fn icon(path: &'static str) -> impl IntoView {
    view! {
        <svg class="icon" viewBox="0 0 24 24" aria-hidden="true" focusable="false">
            <path d=path></path>
        </svg>
    }
}

/// What the shortcut dialog lists: keys and what they do.
const SHORTCUTS: [(&str, &str); 16] = [
    ("V", "Select tool"),
    ("P", "Polygon tool"),
    ("R", "Rectangle tool"),
    ("C", "Circle tool"),
    ("Enter", "Finish the polygon"),
    ("Double-click", "Finish the polygon"),
    ("Backspace", "Remove the polygon's last vertex"),
    (
        "Delete or Backspace",
        "Delete the selected vertex, else the selected region",
    ),
    ("Esc", "Cancel the drawing, then clear the selection"),
    ("Shift + drag", "Pan, whatever is under the pointer"),
    (
        "Wheel, + and −",
        "Zoom in and out around the pointer or the centre",
    ),
    ("F", "Fit everything in the map"),
    ("Arrow keys", "Pan (with the map focused)"),
    ("Ctrl+Z", "Undo"),
    ("Ctrl+Shift+Z or Ctrl+Y", "Redo"),
    ("?", "Show or hide this help"),
];

/// The canvas position of a pointer event, in the CSS pixels the view works in (the
/// canvas may be drawn smaller than its layout size on a narrow screen).
fn canvas_position(event: &MouseEvent, canvas: Option<&web_sys::HtmlCanvasElement>) -> (f64, f64) {
    let scale = canvas
        .map(|canvas| f64::from(canvas.client_width()))
        .filter(|width| *width > 0.0)
        .map_or(1.0, |width| MAP_SIZE_CSS_PX / width);
    (
        f64::from(event.offset_x()) * scale,
        f64::from(event.offset_y()) * scale,
    )
}

/// Whether keys typed into the event's target belong to it (a field, a list, editable
/// text) rather than to the map.
fn typing_into(target: Option<&web_sys::Element>) -> bool {
    target.is_some_and(|element| {
        matches!(
            element.tag_name().to_ascii_lowercase().as_str(),
            "input" | "select" | "textarea"
        ) || element
            .dyn_ref::<web_sys::HtmlElement>()
            .is_some_and(|html| html.is_content_editable())
    })
}

/// Carries out what a tool reported ([`map_action`]): an edit, a depot move, a pan.
fn apply_outcome(wb: Workbench, outcome: ToolOutcome) {
    let draw = wb.draw.get_untracked();
    match wb.doc.with_untracked(|doc| map_action(outcome, doc, draw)) {
        MapAction::Nothing => {}
        MapAction::AddRegion { id, edit } => {
            if wb.edit(edit) {
                let index = wb
                    .doc
                    .with_untracked(|doc| doc.region(&id).map(|(index, _)| index));
                wb.tools.update_value(|tools| tools.select(index));
                let circles = index
                    .and_then(|index| {
                        wb.info
                            .with_untracked(|info| info.get(index).map(|i| i.circles))
                    })
                    .unwrap_or_default();
                wb.say(StatusLine::info(added_region_message(&id, circles)));
            } else if wb.tools.with_value(|tools| tools.tool()) == Tool::Polygon {
                // Give the refused ring back so the user can mend it.
                wb.tools.update_value(|tools| tools.reopen_last_polygon());
                let said = wb.status.with_untracked(|line| line.text.clone());
                wb.say(StatusLine::error(reopened_polygon_message(&said)));
            }
        }
        MapAction::DeleteRegion { id, edit } => {
            if wb.edit(edit) {
                wb.say(StatusLine::info(format!(
                    "Deleted region {id}. Ctrl+Z brings it back."
                )));
            }
        }
        MapAction::Airspace { edit, said } => {
            if wb.edit(edit) {
                wb.say(StatusLine::info(said));
            } else if wb.tools.with_value(|tools| tools.tool()) == Tool::Polygon {
                wb.tools.update_value(|tools| tools.reopen_last_polygon());
                let refused = wb.status.with_untracked(|line| line.text.clone());
                wb.say(StatusLine::error(reopened_polygon_message(&refused)));
            }
        }
        MapAction::Edit(edit) => {
            wb.edit(edit);
        }
        MapAction::MoveDepot(to) => wb.move_depot(to),
        MapAction::Pan(by) => wb.view.update(|view| *view = view.panned(by[0], by[1])),
    }
    wb.sync_tools();
}

/// Feeds one event to the tools and carries out what they report; returns whether it
/// did anything (so a key can be kept from the browser).
fn dispatch(wb: Workbench, event: ToolEvent) -> bool {
    let scale = PickScale::from_view(wb.view.get_untracked(), PICK_TOLERANCE_PX);
    let landing = wb.doc.with_untracked(|doc| doc.landing);
    let outcome = wb.shapes.with_untracked(|rings| {
        let map = MapShapes {
            regions: rings,
            depot: Point::ORIGIN,
            landing,
        };
        wb.tools
            .try_update_value(|tools| tools.handle(event, &map, scale))
            .unwrap_or(ToolOutcome::None)
    });
    let acted = outcome != ToolOutcome::None;
    apply_outcome(wb, outcome);
    acted
}

/// The cursor the tools ask for over `at`.
fn cursor_at(wb: Workbench, at: Point) -> &'static str {
    let scale = PickScale::from_view(wb.view.get_untracked(), PICK_TOLERANCE_PX);
    let landing = wb.doc.with_untracked(|doc| doc.landing);
    wb.shapes.with_untracked(|rings| {
        let map = MapShapes {
            regions: rings,
            depot: Point::ORIGIN,
            landing,
        };
        wb.tools.with_value(|tools| tools.cursor(at, &map, scale))
    })
}

/// Zooms by `factor` around the map's centre (the buttons and keys).
fn zoom_centre(wb: Workbench, factor: f64) {
    let (left, top) = (
        MAP_AREA.left + MAP_AREA.width / 2.0,
        MAP_AREA.top + MAP_AREA.height / 2.0,
    );
    wb.view
        .update(|view| *view = view.zoomed_around(factor, left, top));
}

/// Keeps the background settings for the next visit. A browser without storage keeps
/// them until the page closes (autosave already says that storage is off).
fn store_tile_settings(settings: RwSignal<TileSettings>) {
    let _ = store(TILES_KEY, &settings.with_untracked(TileSettings::to_json));
}

/// The background images `layer` draws through `view`, those loaded so far with their
/// rectangles; requests the others, bumping `events` as each loads or fails. Without a
/// background, drops every image (so turning it back on retries those that failed).
fn background_tiles(
    layer: &TileLayer,
    view: crate::state::view::View,
    images: StoredValue<TileImages, LocalStorage>,
    events: RwSignal<u64>,
) -> Vec<(web_sys::HtmlImageElement, crate::state::view::ScreenRect)> {
    let TileLayer::Ready { template, origin } = layer else {
        images.try_update_value(TileImages::clear);
        return Vec::new();
    };
    let settled = move || {
        events.try_update(|count| *count = count.wrapping_add(1));
    };
    let cover = cover(*origin, view, MAP_AREA, MAX_ZOOM, MAX_TILES);
    images
        .try_update_value(|images| {
            images.keep_template(template.as_str());
            let mut urls = HashSet::new();
            let mut loaded = Vec::new();
            for placed in &cover.tiles {
                let url = template.url(placed.tile);
                // An image the browser cannot even make is left out, like one loading.
                if let Ok(Some(image)) = images.loaded(&url, template.as_str(), settled) {
                    loaded.push((image, placed.rect));
                }
                urls.insert(url);
            }
            images.trim(&urls);
            loaded
        })
        .unwrap_or_default()
}

/// The map's background: its settings (a view preference, kept in the browser), what
/// they allow for the document's georeference, the images, and a count bumped by each
/// image that loads or fails, which redraws the map and recounts the failures.
#[derive(Clone, Copy)]
struct Background {
    settings: RwSignal<TileSettings>,
    layer: Memo<TileLayer>,
    images: StoredValue<TileImages, LocalStorage>,
    events: RwSignal<u64>,
    /// The line under the background's fields (`#tiles-note`).
    note: Memo<String>,
}

impl Background {
    /// The background of `wb`'s document, with the settings the browser kept.
    fn new(wb: Workbench) -> Self {
        let settings = RwSignal::new(TileSettings::from_stored(load(TILES_KEY)));
        let layer = Memo::new(move |_| {
            settings.with(|settings| wb.doc.with(|doc| tile_layer(settings, doc.origin)))
        });
        let images = StoredValue::new_local(TileImages::default());
        let events = RwSignal::new(0_u64);
        let failed = Memo::new(move |_| {
            events.track();
            layer.with(|layer| match layer {
                TileLayer::Ready { template, .. } => {
                    images.with_value(|images| images.failed(template.as_str()))
                }
                _ => 0,
            })
        });
        let note = Memo::new(move |_| layer.with(|layer| tile_note(layer, failed.get())));
        Background {
            settings,
            layer,
            images,
            events,
            note,
        }
    }

    /// Whether the note warns: the background is on and has something to say.
    fn note_warns(self) -> bool {
        self.layer.with(|layer| !matches!(layer, TileLayer::Off))
            && self.note.with(|note| !note.is_empty())
    }

    /// Changes the settings and keeps them for the next visit.
    fn change(self, change: impl FnOnce(&mut TileSettings)) {
        self.settings.update(change);
        store_tile_settings(self.settings);
    }
}

/// Draws the map on `canvas` as the page's signals stand (read tracked, so the effect
/// that calls it draws again when one changes), and marks on the canvas what it drew.
fn draw_map(wb: Workbench, canvas: &web_sys::HtmlCanvasElement, ratio: f64, bg: Background) {
    let view = wb.view.get();
    let selection = wb.selection.get();
    bg.events.track();
    let tiles = bg
        .layer
        .with(|layer| background_tiles(layer, view, bg.images, bg.events));
    let attribution = bg.settings.with(|settings| settings.attribution.clone());
    let background = bg
        .layer
        .with(|layer| matches!(layer, TileLayer::Ready { .. }))
        .then_some(MapBackground {
            tiles: &tiles,
            attribution: &attribution,
        });
    let t_s = wb.playback.with(|playback| playback.t_s);
    let drawn = wb.preview.with(|preview| {
        wb.built.with(|built| {
            wb.last_run.with(|run| {
                wb.doc.with(|doc| {
                    let layers = map_layers(doc, built, run.as_ref(), selection, t_s);
                    let selection = layers.selection.as_ref().map(|selected| MapSelection {
                        region: selected.region,
                        vertex: selected.vertex,
                        ring: selected.ring,
                        cells: &selected.cells,
                    });
                    draw_map_with(
                        canvas,
                        MapScene {
                            instance: layers.instance,
                            solution: layers.solution,
                            routes: layers.routes,
                        },
                        MapOverlay {
                            view: Some(view),
                            grid: true,
                            split_outlines: &layers.split_outlines,
                            selection,
                            preview: preview.as_ref(),
                            markers: &layers.markers,
                            background,
                        },
                        ratio,
                    )
                })
            })
        })
    });
    let drawn = match drawn {
        Ok(drawn) => drawn,
        Err(error) => {
            // Report the failure; the canvas stays as it is.
            wb.say(StatusLine::error(format!("Cannot draw the map: {error}")));
            MapDrawn::default()
        }
    };
    // Setting an attribute on a live element does not fail.
    let _ = canvas.set_attribute("data-routes-drawn", &drawn.routes.to_string());
    let _ = canvas.set_attribute("data-tiles-drawn", &drawn.tiles.to_string());
}

/// The world point under a pointer event on the map.
fn world_at(wb: Workbench, canvas_ref: NodeRef<html::Canvas>, event: &MouseEvent) -> Point {
    let (left, top) = canvas_position(event, canvas_ref.get_untracked().as_ref());
    wb.view.get_untracked().to_world(left, top)
}

fn on_pointer_down(wb: Workbench, canvas_ref: NodeRef<html::Canvas>, event: &PointerEvent) {
    if event.button() != 0 {
        return;
    }
    // A field being edited is done once the map is used.
    wb.end_gesture();
    // The press focuses the canvas by itself (it has a tab index), without scrolling;
    // an explicit `focus()` could scroll the page between press and release.
    if let Some(canvas) = canvas_ref.get_untracked() {
        let _ = canvas.set_pointer_capture(event.pointer_id());
    }
    let at = world_at(wb, canvas_ref, event);
    dispatch(
        wb,
        ToolEvent::PointerDown {
            at,
            shift: event.shift_key(),
        },
    );
}

fn on_pointer_move(wb: Workbench, canvas_ref: NodeRef<html::Canvas>, event: &PointerEvent) {
    let at = world_at(wb, canvas_ref, event);
    dispatch(wb, ToolEvent::PointerMove { at });
    if let Some(canvas) = canvas_ref.get_untracked() {
        let style = web_sys::HtmlElement::style(&canvas);
        let _ = style.set_property("cursor", cursor_at(wb, at));
    }
}

fn on_pointer_up(wb: Workbench, canvas_ref: NodeRef<html::Canvas>, event: &PointerEvent) {
    if event.button() != 0 {
        return;
    }
    let at = world_at(wb, canvas_ref, event);
    dispatch(wb, ToolEvent::PointerUp { at });
}

/// The wheel zooms around the pointer.
fn on_wheel(wb: Workbench, canvas_ref: NodeRef<html::Canvas>, event: &WheelEvent) {
    event.prevent_default();
    let delta = wheel_pixels(
        event.delta_y(),
        WheelMode::from_dom(event.delta_mode()),
        MAP_AREA.height,
    );
    let (left, top) = canvas_position(event, canvas_ref.get_untracked().as_ref());
    let factor = wheel_zoom_factor(delta);
    wb.view
        .update(|view| *view = view.zoomed_around(factor, left, top));
}

/// Arrow keys pan while the map has the focus.
fn on_canvas_key(wb: Workbench, event: &KeyboardEvent) {
    if event.ctrl_key() || event.meta_key() || event.alt_key() {
        return;
    }
    let Some(by) = arrow_pan(&event.key()) else {
        return;
    };
    event.prevent_default();
    wb.view.update(|view| *view = view.panned(by[0], by[1]));
}

/// Opens the shortcut dialog, or closes it when open.
fn toggle_help(dialog_ref: NodeRef<html::Dialog>, help_open: RwSignal<bool>) {
    let Some(dialog) = dialog_ref.get_untracked() else {
        return;
    };
    if dialog.open() {
        dialog.close();
    } else if dialog.show_modal().is_err() {
        dialog.set_open(true);
    }
    help_open.set(dialog.open());
}

/// Carries out the shortcut a key pressed on the page asks for (none while typing in a
/// field), keeping the key from the browser when it did something.
fn on_window_key(
    wb: Workbench,
    dialog_ref: NodeRef<html::Dialog>,
    help_open: RwSignal<bool>,
    event: &KeyboardEvent,
) {
    if event.default_prevented() || event.is_composing() {
        return;
    }
    let target = event
        .target()
        .and_then(|target| target.dyn_into::<web_sys::Element>().ok());
    if typing_into(target.as_ref()) {
        return;
    }
    let key = event.key();
    // Enter on a button presses the button, not the polygon.
    let on_control = target.as_ref().is_some_and(|element| {
        matches!(
            element.tag_name().to_ascii_lowercase().as_str(),
            "button" | "a" | "summary"
        )
    });
    let press = KeyPress {
        key: &key,
        ctrl: event.ctrl_key(),
        meta: event.meta_key(),
        alt: event.alt_key(),
        shift: event.shift_key(),
        on_control,
        help_open: dialog_ref
            .get_untracked()
            .is_some_and(|dialog| dialog.open()),
    };
    let Some(shortcut) = shortcut(press) else {
        return;
    };
    match shortcut {
        Shortcut::Undo => wb.undo(),
        Shortcut::Redo => wb.redo(),
        Shortcut::ToggleHelp => toggle_help(dialog_ref, help_open),
        // A tool key the tools ignore stays the browser's (Backspace in no shape).
        Shortcut::Tool(tool_key) => {
            if !dispatch(wb, ToolEvent::Key(tool_key)) {
                return;
            }
        }
        Shortcut::Choose(tool) => wb.choose_tool(tool),
        Shortcut::ZoomIn => zoom_centre(wb, ZOOM_STEP),
        Shortcut::ZoomOut => zoom_centre(wb, 1.0 / ZOOM_STEP),
        Shortcut::Fit => wb.fit_view(),
    }
    event.prevent_default();
}

/// The toolbar, the canvas with the status line (`children`) over its top edge, the
/// background control and the shortcut dialog.
#[component]
pub fn MapPanel(wb: Workbench, children: Children) -> impl IntoView {
    let dialog_ref = NodeRef::<html::Dialog>::new();
    let help_open = RwSignal::new(false);
    let background = Background::new(wb);
    let keys = window_event_listener(ev::keydown, move |event: KeyboardEvent| {
        on_window_key(wb, dialog_ref, help_open, &event);
    });
    on_cleanup(move || keys.remove());
    view! {
        <Toolbar wb=wb dialog_ref=dialog_ref help_open=help_open />
        <div class="map-frame">
        {children()}
        <MapCanvas wb=wb background=background />
        </div>
        <TilesControl background=background />
        <DrawChoice wb=wb />
        <ShortcutsDialog dialog_ref=dialog_ref help_open=help_open />
    }
}

/// The toolbar: the tools, zoom, undo and redo, and the help button.
#[component]
fn Toolbar(
    wb: Workbench,
    dialog_ref: NodeRef<html::Dialog>,
    help_open: RwSignal<bool>,
) -> impl IntoView {
    view! {
        <div class="toolbar" role="toolbar" aria-label="Map tools" aria-orientation="vertical">
            <ToolButtons wb=wb />
            <ZoomButtons wb=wb />
            <HistoryButtons wb=wb />
            <button
                id="help-button"
                type="button"
                class="help"
                title="Keyboard shortcuts (?)"
                aria-haspopup="dialog"
                aria-expanded=move || help_open.get().to_string()
                aria-keyshortcuts="?"
                on:click=move |_| toggle_help(dialog_ref, help_open)
            >
                <span aria-hidden="true">"?"</span>
                <span class="label">"Keyboard shortcuts"</span>
            </button>
        </div>
    }
}

/// One button per tool of [`TOOLS`], pressed while its tool is chosen.
#[component]
fn ToolButtons(wb: Workbench) -> impl IntoView {
    let tool_buttons = TOOLS
        .iter()
        .map(|&(tool, id, label, key, about, path)| {
            let pressed = move || (wb.tool.get() == tool).to_string();
            view! {
                <button
                    id=id
                    type="button"
                    class="tool"
                    aria-pressed=pressed
                    aria-keyshortcuts=key
                    title=format!("{label} ({key}): {about}")
                    on:click=move |_| wb.choose_tool(tool)
                >
                    {icon(path)}
                    <span class="label">{label}</span>
                </button>
            }
        })
        .collect_view();
    view! {
        <div class="tool-group" role="group" aria-label="Tools">
            {tool_buttons}
        </div>
    }
}

/// What a drawn shape becomes (a region, a no-fly zone grown by its margin, the field's
/// boundary), and the margin.
#[component]
fn DrawChoice(wb: Workbench) -> impl IntoView {
    let options = DrawTarget::ALL
        .iter()
        .map(|&target| {
            view! {
                <option value=target.value() selected=move || wb.draw.get().target == target>
                    {target.label()}
                </option>
            }
        })
        .collect_view();
    let on_target = move |event: ev::Event| {
        if let Some(target) = DrawTarget::from_value(&event_target_value(&event)) {
            wb.draw.update(|draw| draw.target = target);
        }
    };
    let on_margin = move |event: ev::Event| {
        let text = event_target_value(&event);
        match parse_zone_margin(&text) {
            Ok(margin_m) => wb.draw.update(|draw| draw.margin_m = margin_m),
            Err(why) => {
                wb.say(StatusLine::error(why));
                // The field shows the margin in use again.
                wb.draw.update(|_| {});
            }
        }
    };
    view! {
        <fieldset id="draw-control" class="draw-control">
            <legend>"Drawing tools make"</legend>
            <label for="draw-target" class="label">"Draw"</label>
            <select
                id="draw-target"
                title="What the drawing tools make: a region to seed, a no-fly zone the routes go round, or the field's boundary"
                on:change=on_target
            >
                {options}
            </select>
            <label for="zone-margin">"Zone margin (m)"</label>
            <input
                id="zone-margin"
                type="number"
                min="0"
                step="1"
                title="The safety margin a drawn no-fly zone grows by"
                prop:value=move || wb.draw.get().margin_m.to_string()
                disabled=move || wb.draw.get().target != DrawTarget::NoFly
                on:change=on_margin
            />
        </fieldset>
    }
}

/// Zoom in, zoom out and fit.
#[component]
fn ZoomButtons(wb: Workbench) -> impl IntoView {
    view! {
        <div class="tool-group" role="group" aria-label="Zoom">
            <button
                id="zoom-in"
                type="button"
                title="Zoom in (+)"
                on:click=move |_| zoom_centre(wb, ZOOM_STEP)
            >
                {icon("M12 5v14M5 12h14")}
                <span class="label">"Zoom in"</span>
            </button>
            <button
                id="zoom-out"
                type="button"
                title="Zoom out (−)"
                on:click=move |_| zoom_centre(wb, 1.0 / ZOOM_STEP)
            >
                {icon("M5 12h14")}
                <span class="label">"Zoom out"</span>
            </button>
            <button
                id="zoom-fit"
                type="button"
                title="Fit everything in the map (F)"
                on:click=move |_| wb.fit_view()
            >
                {icon("M4 9V4h5M15 4h5v5M20 15v5h-5M9 20H4v-5")}
                <span class="label">"Fit"</span>
            </button>
        </div>
    }
}

/// Undo and redo, titled with what they would undo or redo.
#[component]
fn HistoryButtons(wb: Workbench) -> impl IntoView {
    let can_undo = Memo::new(move |_| wb.history.with(|history| history.can_undo()));
    let can_redo = Memo::new(move |_| wb.history.with(|history| history.can_redo()));
    let undo_title = move || {
        wb.history.with(|history| match history.undo_label() {
            Some(label) => format!("Undo {label} (Ctrl+Z)"),
            None => "Nothing to undo".to_string(),
        })
    };
    let redo_title = move || {
        wb.history.with(|history| match history.redo_label() {
            Some(label) => format!("Redo {label} (Ctrl+Shift+Z)"),
            None => "Nothing to redo".to_string(),
        })
    };
    view! {
        <div class="tool-group" role="group" aria-label="History">
            <button
                id="undo-button"
                type="button"
                title=undo_title
                aria-keyshortcuts="Control+Z"
                disabled=move || !can_undo.get()
                on:click=move |_| wb.undo()
            >
                {icon("M9 14L4 9l5-5M4 9h10.5a5.5 5.5 0 0 1 0 11H11")}
                <span class="label">"Undo"</span>
            </button>
            <button
                id="redo-button"
                type="button"
                title=redo_title
                aria-keyshortcuts="Control+Shift+Z"
                disabled=move || !can_redo.get()
                on:click=move |_| wb.redo()
            >
                {icon("M15 14l5-5-5-5M20 9H9.5a5.5 5.5 0 0 0 0 11H13")}
                <span class="label">"Redo"</span>
            </button>
        </div>
    }
}

/// The map's canvas (`#map`): its one effect draws the map, its pointer, wheel and key
/// events go to the tools and the view, and its data attributes tell tests what it shows.
#[component]
fn MapCanvas(wb: Workbench, background: Background) -> impl IntoView {
    let canvas_ref = NodeRef::<html::Canvas>::new();
    let pixel_ratio = RwSignal::new(device_pixel_ratio());
    // Zooming the page and moving between screens change the pixel ratio and fire `resize`.
    let resize_listener =
        window_event_listener(ev::resize, move |_| pixel_ratio.set(device_pixel_ratio()));
    on_cleanup(move || resize_listener.remove());
    Effect::new(move |_| {
        if let Some(canvas) = canvas_ref.get() {
            draw_map(wb, &canvas, pixel_ratio.get(), background);
        }
    });
    let css_width = format!("width: {MAP_SIZE_CSS_PX}px;");
    view! {
        <canvas
            id="map"
            node_ref=canvas_ref
            width=MAP_SIZE_CSS_PX
            height=MAP_SIZE_CSS_PX
            style=css_width
            tabindex="0"
            data-routes-drawn="0"
            data-tiles-drawn="0"
            data-mission-time=move || format!("{:.1}", wb.playback.with(|playback| playback.t_s))
            data-regions=move || wb.doc.with(|doc| doc.regions.len()).to_string()
            data-zones=move || wb.doc.with(|doc| doc.airspace.no_fly.len()).to_string()
            data-selected=move || {
                wb.selection.get().map(|selection| selection.region.to_string()).unwrap_or_default()
            }
            data-tool=move || format!("{:?}", wb.tool.get()).to_lowercase()
            // Where the map looks, for tests that aim at world points: pixels per metre and
            // the canvas position of the depot (the local origin).
            data-view=move || {
                let view = wb.view.get();
                format!("{} {} {}", view.pixels_per_metre, view.origin_left, view.origin_top)
            }
            role="application"
            aria-roledescription="map"
            aria-label="Map of the regions, the depot, the landing site and the planned routes; draw with the toolbar's tools, press ? for the keyboard shortcuts"
            on:pointerdown=move |event| on_pointer_down(wb, canvas_ref, &event)
            on:pointermove=move |event| on_pointer_move(wb, canvas_ref, &event)
            on:pointerup=move |event| on_pointer_up(wb, canvas_ref, &event)
            on:pointercancel=move |_| {
                dispatch(wb, ToolEvent::Key(Key::Escape));
            }
            on:dblclick=move |event: MouseEvent| {
                event.prevent_default();
                let at = world_at(wb, canvas_ref, &event);
                dispatch(wb, ToolEvent::DoubleClick { at });
            }
            on:wheel=move |event| on_wheel(wb, canvas_ref, &event)
            on:keydown=move |event| on_canvas_key(wb, &event)
        ></canvas>
    }
}

/// The background control (`#tiles-control`): on or off, the tile URL template, the
/// attribution, and the note on what shows.
#[component]
fn TilesControl(background: Background) -> impl IntoView {
    let settings = background.settings;
    view! {
        <fieldset id="tiles-control" class="tiles-control">
            <legend>"Background"</legend>
            <label class="tiles-toggle" title="Map tiles under the regions, from the server you name; off, the map needs no network">
                <input
                    id="tiles-on"
                    type="checkbox"
                    prop:checked=move || settings.with(|settings| settings.on)
                    on:change=move |event| {
                        let on = event_target_checked(&event);
                        background.change(|settings| settings.on = on);
                    }
                />
                "Map tiles"
            </label>
            // The template is taken when the field is left or Enter is pressed, so a URL
            // half typed is never requested.
            <input
                id="tiles-url"
                type="text"
                inputmode="url"
                spellcheck="false"
                autocomplete="off"
                placeholder=EXAMPLE_URL
                aria-label="Tile URL template, with {z}, {x} and {y}"
                title="An XYZ tile URL with {z}, {x} and {y}, and optionally {s} for the subdomains a, b and c; respect the server's usage policy"
                prop:value=move || settings.with(|settings| settings.url.clone())
                on:change=move |event| {
                    let url = event_target_value(&event);
                    background.change(|settings| settings.url = url);
                }
            />
            <input
                id="tiles-attribution"
                type="text"
                spellcheck="false"
                autocomplete="off"
                placeholder="Attribution, such as © OpenStreetMap contributors"
                aria-label="Attribution drawn in the map's corner"
                prop:value=move || settings.with(|settings| settings.attribution.clone())
                on:input=move |event| {
                    let attribution = event_target_value(&event);
                    background.change(|settings| settings.attribution = attribution);
                }
            />
            <p
                id="tiles-note"
                class="tiles-note"
                class:warn=move || background.note_warns()
                role="status"
                aria-live="polite"
            >
                {move || background.note.get()}
            </p>
        </fieldset>
    }
}

/// The keyboard-shortcut dialog (`#shortcuts`), listing [`SHORTCUTS`].
#[component]
fn ShortcutsDialog(dialog_ref: NodeRef<html::Dialog>, help_open: RwSignal<bool>) -> impl IntoView {
    view! {
        <dialog
            id="shortcuts"
            node_ref=dialog_ref
            aria-labelledby="shortcuts-title"
            on:close=move |_| help_open.set(false)
        >
            <h2 id="shortcuts-title">"Keyboard shortcuts"</h2>
            <table class="shortcut-table">
                <tbody>
                    {SHORTCUTS
                        .iter()
                        .map(|&(keys, what)| {
                            view! {
                                <tr>
                                    <th scope="row">
                                        <kbd>{keys}</kbd>
                                    </th>
                                    <td>{what}</td>
                                </tr>
                            }
                        })
                        .collect_view()}
                </tbody>
            </table>
            <p class="hint">
                "Every change can be undone; your work is saved in this browser as you go."
            </p>
            <form method="dialog">
                <button id="shortcuts-close" type="submit" class="primary">
                    "Close"
                </button>
            </form>
        </dialog>
    }
}
