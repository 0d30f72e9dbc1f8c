//! The side panels that edit the document: the selected region, the fleet with its
//! physics, georeference and cell rule, and the files (import, instance export).
//!
//! Every field is a [`BoundInput`]: it shows the document's value (except while the user
//! is typing in it), turns what is typed into one [`Edit`] on each `input` event inside a
//! gesture (so a slider drag or a typed number is one undo step), and closes the gesture
//! on `change`, when the work is saved.

use leptos::html;
use leptos::prelude::*;
use leptos::task::spawn_local;
use sward_core::problem::IndexedStop;
use sward_core::shape::CellRule;
use sward_core::{GeoOrigin, Region};
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

use crate::state::airframe;
use crate::state::commands::fleet_of_size;
use crate::state::document::{DocumentRegion, RegionInfo};
use crate::state::fields::{
    capitalized, exact_text, number_text, parse_count, parse_number, parse_optional_count,
    parse_optional_number, FieldEdit, FleetField, PhysicsField, FLEET_FIELDS, PHYSICS_FIELDS,
    ROTORCRAFT_FIELDS,
};
use crate::state::files::{export_instance, import_files, FileImport};
use crate::state::format::grouped;
use crate::state::history::Edit;
use crate::ui::download::download_text;
use crate::ui::workbench::{StatusLine, Workbench};
use sward_import::Mapping;

/// Whether `element` has the keyboard focus.
fn has_focus(element: &web_sys::Element) -> bool {
    web_sys::window()
        .and_then(|window| window.document())
        .and_then(|document| document.active_element())
        .is_some_and(|active| active == *element)
}

/// The current text of the input with `id`, or empty text.
pub fn input_text(id: &str) -> String {
    web_sys::window()
        .and_then(|window| window.document())
        .and_then(|document| document.get_element_by_id(id))
        .and_then(|element| element.dyn_into::<web_sys::HtmlInputElement>().ok())
        .map(|input| input.value())
        .unwrap_or_default()
}

/// An input bound to the document; see the module doc.
#[component]
pub fn BoundInput(
    wb: Workbench,
    #[prop(into)] id: String,
    /// The input's `type`.
    #[prop(default = "number")]
    kind: &'static str,
    /// The document's value, as the field shows it.
    #[prop(into)]
    value: Signal<String>,
    /// The edit that typed text asks for.
    to_edit: Callback<String, FieldEdit>,
    #[prop(optional)] min: Option<&'static str>,
    #[prop(optional)] max: Option<&'static str>,
    #[prop(optional)] step: Option<&'static str>,
    #[prop(optional, into)] placeholder: Signal<String>,
    #[prop(optional)] label: Option<&'static str>,
    #[prop(optional)] class: Option<&'static str>,
) -> impl IntoView {
    let node = NodeRef::<html::Input>::new();
    let id = StoredValue::new(id);
    // Whether the document refused the field's text, for Plan to hold back on.
    let note_refusal = move |refusal: Option<&str>| {
        id.with_value(|id| {
            wb.refused_fields
                .maybe_update(|fields| fields.note(id, refusal))
        })
    };
    // Keeps the field on the document's value, but never under the user's fingers; a
    // field that shows the document's value again holds nothing back.
    Effect::new(move |_| {
        let text = value.get();
        if let Some(input) = node.get() {
            if !has_focus(&input) && input.value() != text {
                input.set_value(&text);
                note_refusal(None);
            }
        }
    });
    let read = move |event: &leptos::ev::Event| -> Option<web_sys::HtmlInputElement> {
        event
            .target()
            .and_then(|target| target.dyn_into::<web_sys::HtmlInputElement>().ok())
    };
    let on_input = move |event: leptos::ev::Event| {
        let Some(input) = read(&event) else {
            return;
        };
        // A number half typed ("0.", "-") is no value yet.
        if input.validity().bad_input() {
            return;
        }
        wb.begin_gesture();
        match to_edit.run(input.value()) {
            Ok(edit) => {
                note_refusal(None);
                if let Some(edit) = edit {
                    wb.edit(edit);
                }
            }
            Err(error) => note_refusal(Some(&error)),
        }
    };
    let on_change = move |event: leptos::ev::Event| {
        let Some(input) = read(&event) else {
            return;
        };
        let text = input.value();
        let outcome = if input.validity().bad_input() {
            Err(format!(
                "{} must be a number",
                label.map_or_else(|| "The value".to_string(), capitalized)
            ))
        } else {
            to_edit.run(text.clone())
        };
        let accepted = match outcome {
            Ok(Some(edit)) => {
                note_refusal(None);
                wb.edit(edit);
                true
            }
            // Nothing to apply yet (half a georeference): keep what was typed.
            Ok(None) => {
                note_refusal(None);
                false
            }
            Err(error) => {
                note_refusal(Some(&error));
                wb.say(StatusLine::error(error));
                false
            }
        };
        wb.end_gesture();
        // Show what the document holds now (a trimmed name, a rounded number, the value
        // kept when the edit was refused); an empty field or one that is not a number
        // stays as typed, so that typing can go on from it.
        if accepted && !text.trim().is_empty() {
            let shown = value.get_untracked();
            if input.value() != shown {
                input.set_value(&shown);
            }
        }
    };
    view! {
        <input
            id=id.get_value()
            type=kind
            class=class
            node_ref=node
            value=value.get_untracked()
            min=min
            max=max
            step=step
            placeholder=move || placeholder.get()
            aria-label=label
            autocomplete="off"
            on:input=on_input
            on:change=on_change
        />
    }
}

/// The sentence `#region-info` shows about a region.
pub fn region_summary(info: &RegionInfo, rule: CellRule, circle_radius_m: f64) -> String {
    let mut parts = Vec::new();
    match &info.ineligible_reason {
        Some(reason) => parts.push(format!("Not planned: {reason}.")),
        None => parts.push(format!("Restorable, weight {:.2}.", info.weight)),
    }
    match (info.area_m2, info.circles_from_area) {
        (Some(area), Some(from_area)) => {
            let offered = if info.circles_overridden {
                format!(
                    "{} m² would offer {from_area} circle{} of {} m radius; {} given.",
                    grouped(area, 0),
                    plural(from_area),
                    number_text(circle_radius_m, 2),
                    info.circles
                )
            } else {
                format!(
                    "{} m² offers {from_area} circle{} of {} m radius.",
                    grouped(area, 0),
                    plural(from_area),
                    number_text(circle_radius_m, 2)
                )
            };
            parts.push(offered);
        }
        _ => parts.push(format!(
            "Known by its position: {} circle{} given.",
            info.circles,
            plural(info.circles)
        )),
    }
    let max = rule.max_circles_per_cell.max(1);
    if info.cells > 1 {
        parts.push(format!(
            "Split into {} cells of at most {max} circle{}.",
            info.cells,
            plural(max)
        ));
    } else if info.area_m2.is_some() && info.split_note.is_none() {
        parts.push("One stop serves it whole.".to_string());
    }
    if let Some(note) = &info.split_note {
        parts.push(format!("{}.", capitalized(note)));
    }
    parts.join(" ")
}

/// `text` ending with a full stop (a report line, which has none).
fn sentence_of(text: &str) -> String {
    let text = text.trim();
    if text.ends_with(['.', '!', '?']) {
        text.to_string()
    } else {
        format!("{text}.")
    }
}

fn plural(count: u32) -> &'static str {
    if count == 1 {
        ""
    } else {
        "s"
    }
}

/// Which UAVs a plan sends to the document region `region`, in one sentence.
pub fn served_summary(solution: &[Vec<IndexedStop>], source: &[usize], region: usize) -> String {
    let mut uavs: Vec<usize> = Vec::new();
    let mut circles: u64 = 0;
    for (uav, route) in solution.iter().enumerate() {
        for stop in route {
            if source.get(stop.region) == Some(&region) {
                circles += u64::from(stop.circles);
                if !uavs.contains(&uav) {
                    uavs.push(uav);
                }
            }
        }
    }
    if uavs.is_empty() {
        return "The plan does not serve it.".to_string();
    }
    let names: Vec<String> = uavs.iter().map(|uav| format!("UAV {uav}")).collect();
    format!(
        "The plan seeds {circles} circle{} here with {}.",
        if circles == 1 { "" } else { "s" },
        names.join(", ")
    )
}

/// A list of every region (`#region-choice`), for the regions the map cannot pick
/// (those known by their position) and for keyboard users.
#[component]
pub fn RegionChooser(wb: Workbench) -> impl IntoView {
    // Only names and ids: a slider drag does not rebuild the list.
    let options = Memo::new(move |_| {
        wb.doc.with(|doc| {
            doc.regions
                .iter()
                .map(|region| {
                    if region.name == region.id {
                        region.id.clone()
                    } else {
                        format!("{} ({})", region.name, region.id)
                    }
                })
                .collect::<Vec<_>>()
        })
    });
    let selected = Memo::new(move |_| wb.selection.get().map(|selection| selection.region));
    let on_change = move |event: leptos::ev::Event| {
        let chosen = event_target_value(&event).parse::<usize>().ok();
        wb.select_region(chosen);
    };
    view! {
        <select id="region-choice" on:change=on_change>
            <option value="" prop:selected=move || selected.get().is_none()>
                {move || format!("Choose one of {} regions…", options.with(Vec::len))}
            </option>
            {move || {
                options
                    .get()
                    .into_iter()
                    .enumerate()
                    .map(|(index, label)| {
                        view! {
                            <option
                                value=index.to_string()
                                prop:selected=move || selected.get() == Some(index)
                            >
                                {label}
                            </option>
                        }
                    })
                    .collect_view()
            }}
        </select>
    }
}

/// The selected region's panel (`#region-panel`).
#[component]
pub fn RegionPanel(wb: Workbench, index: usize) -> impl IntoView {
    let info = Memo::new(move |_| wb.info.with(|info| info.get(index).cloned()));
    let id = move || wb.region_id(index).unwrap_or_default();
    let on_delete = move |_| {
        if let Some(id) = wb.region_id(index) {
            if wb.edit(Edit::RemoveRegion { id: id.clone() }) {
                wb.select_region(None);
                wb.say(StatusLine::info(format!(
                    "Deleted region {id}. Ctrl+Z brings it back."
                )));
            }
        }
    };
    let eligible = move || info.get().is_some_and(|info| info.eligible);
    view! {
        <section id="region-panel" class="region-panel" aria-label="Selected region">
            <h2>
                "Region "
                <span class="region-id">{id}</span>
                <span class="badge" class:off=move || !eligible()>
                    {move || if eligible() { "restorable" } else { "not planned" }}
                </span>
            </h2>
            <RegionFields wb=wb index=index info=info />
            <p id="region-info" class="region-info" aria-live="polite">
                {move || region_text(wb, index, info)}
            </p>
            <div class="buttons">
                <button id="region-delete" type="button" class="danger" on:click=on_delete>
                    "Delete region"
                </button>
            </div>
        </section>
    }
}

/// What `#region-info` says about the region at `index`: its summary, and which UAVs the
/// plan shown sends there.
fn region_text(wb: Workbench, index: usize, info: Memo<Option<RegionInfo>>) -> String {
    let rule = wb.doc.with(|doc| doc.cell_rule);
    let radius = wb.doc.with(|doc| doc.physics.circle_radius_m);
    let mut text = info
        .get()
        .map(|info| region_summary(&info, rule, radius))
        .unwrap_or_default();
    wb.last_run.with(|run| {
        if let Some(run) = run {
            let served = wb.built.with(|built| {
                served_summary(&run.solution_in(&built.instance), &built.source, index)
            });
            text.push(' ');
            text.push_str(&served);
        }
    });
    text
}

/// The edit of the region at `index` that `make` builds from its id and the typed text.
/// Each names the region by the id it has when the edit is made.
fn region_edit(
    wb: Workbench,
    index: usize,
    make: fn(String, &str) -> FieldEdit,
) -> Callback<String, FieldEdit> {
    Callback::new(move |text: String| match wb.region_id(index) {
        Some(id) => make(id, &text),
        None => Ok(None),
    })
}

/// The text a field shows of the region at `index`, read from it by `read`.
fn region_field(
    wb: Workbench,
    index: usize,
) -> impl Fn(fn(&DocumentRegion) -> String) -> Signal<String> + Copy {
    move |read| {
        Signal::derive(move || {
            wb.doc
                .with(|doc| doc.regions.get(index).map(read).unwrap_or_default())
        })
    }
}

/// The selected region's fields: the chooser, its name, degradation, circles and
/// priority.
#[component]
fn RegionFields(wb: Workbench, index: usize, info: Memo<Option<RegionInfo>>) -> impl IntoView {
    let field = region_field(wb, index);
    let id = move || wb.region_id(index).unwrap_or_default();
    let name_edit = region_edit(wb, index, |id, text| {
        Ok(Some(Edit::SetName {
            id,
            name: text.to_string(),
        }))
    });
    let circles_edit = region_edit(wb, index, |id, text| {
        let circles = parse_optional_count(text, "circles")?;
        Ok(Some(Edit::SetCircles { id, circles }))
    });
    let priority_edit = region_edit(wb, index, |id, text| {
        let priority = parse_optional_number(text, "priority")?;
        Ok(Some(Edit::SetPriority { id, priority }))
    });
    let circles_placeholder = move || match info.get() {
        Some(RegionInfo {
            circles_from_area: Some(count),
            ..
        }) => format!("{count} from the area"),
        _ => "required".to_string(),
    };
    // The weight the core gives the region's degradation when no priority overrides it.
    let priority_placeholder = move || {
        wb.doc.with(|doc| {
            doc.regions
                .get(index)
                .map(|region| {
                    format!(
                        "{:.2} from degradation",
                        Region::weight_of_degradation(region.degradation)
                    )
                })
                .unwrap_or_default()
        })
    };
    view! {
        <div class="form">
            <label for="region-choice">"Show"</label>
            <RegionChooser wb=wb />
            <label for="region-name">"Name"</label>
            <BoundInput
                wb=wb
                id="region-name"
                kind="text"
                value=field(|region| region.name.clone())
                placeholder=Signal::derive(id)
                to_edit=name_edit
            />
            <DegradationFields wb=wb index=index />
            <label for="region-circles">"Circles"</label>
            <BoundInput
                wb=wb
                id="region-circles"
                min="1"
                step="1"
                label="circles"
                value=field(|region| region.circles.map(|c| c.to_string()).unwrap_or_default())
                placeholder=Signal::derive(circles_placeholder)
                to_edit=circles_edit
            />
            <label for="region-priority">"Priority"</label>
            <BoundInput
                wb=wb
                id="region-priority"
                min="0"
                step="any"
                label="priority"
                value=field(|region| region.priority.map(exact_text).unwrap_or_default())
                placeholder=Signal::derive(priority_placeholder)
                to_edit=priority_edit
            />
        </div>
    }
}

/// The region's degradation as a slider and as a number, both the same edit.
#[component]
fn DegradationFields(wb: Workbench, index: usize) -> impl IntoView {
    let field = region_field(wb, index);
    let degradation_edit = region_edit(wb, index, |id, text| {
        let degradation = parse_number(text, "degradation")?;
        Ok(Some(Edit::SetDegradation { id, degradation }))
    });
    view! {
        <label for="region-degradation">"Degradation"</label>
        <div class="slider-row">
            <BoundInput
                wb=wb
                id="region-degradation"
                kind="range"
                min="0"
                max="1"
                step="0.01"
                label="degradation"
                value=field(|region| exact_text(region.degradation))
                to_edit=degradation_edit
            />
            <BoundInput
                wb=wb
                id="region-degradation-value"
                min="0"
                max="1"
                step="0.01"
                label="degradation"
                class="narrow"
                value=field(|region| number_text(region.degradation, 2))
                to_edit=degradation_edit
            />
        </div>
        <p class="hint span">"Planned from 0.3 to 0.8; outside, shown and hatched."</p>
    }
}

/// The georeference typed into the two fields: both empty clears it, both numbers set it.
pub fn origin_from_texts(lon: &str, lat: &str) -> Result<Option<GeoOrigin>, String> {
    match (lon.trim().is_empty(), lat.trim().is_empty()) {
        (true, true) => Ok(None),
        (false, false) => Ok(Some(GeoOrigin {
            lon: parse_number(lon, "the longitude")?,
            lat: parse_number(lat, "the latitude")?,
        })),
        _ => Err("Give both the depot's longitude and latitude, or clear both".to_string()),
    }
}

/// The fleet, its physics, the georeference and the cell rule.
#[component]
pub fn FleetPanel(wb: Workbench) -> impl IntoView {
    view! {
        <section class="fleet" aria-label="Fleet and physics">
            <h2>"Fleet"</h2>
            <div class="form">
                <AirframeFields wb=wb />
                <FleetFields wb=wb />
                <GeoreferenceFields wb=wb />
                <CellFields wb=wb />
            </div>
            <PhysicsDetails wb=wb />
        </section>
    }
}

/// The airframe (`#airframe`): a preset, or "custom" for the figures as entered; and what
/// the fleet can do, for people (`#endurance`).
#[component]
fn AirframeFields(wb: Workbench) -> impl IntoView {
    let chosen = Memo::new(move |_| wb.doc.with(airframe::choice));
    let on_change = move |event: leptos::ev::Event| {
        let name = event_target_value(&event);
        let edit = wb.doc.with_untracked(|doc| airframe::apply(doc, &name));
        match edit {
            Ok(Some(edit)) => {
                if wb.edit(edit) {
                    wb.say(StatusLine::info(format!(
                        "The fleet flies the {name} preset (its source: sward airframes, docs/PHYSICS.md). Ctrl+Z undoes."
                    )));
                    wb.save();
                }
            }
            Ok(None) => {}
            Err(error) => wb.say(StatusLine::error(error)),
        }
    };
    view! {
        <label for="airframe">"Airframe"</label>
        <select id="airframe" on:change=on_change>
            {airframe::choices()
                .map(|(name, title)| {
                    view! {
                        <option value=name selected=move || chosen.get() == name>
                            {title}
                        </option>
                    }
                })
                .collect_view()}
        </select>
        <p id="endurance" class="hint span">{move || wb.doc.with(airframe::endurance_text)}</p>
    }
}

/// The fleet's size, then its battery, hopper and reserve from [`FLEET_FIELDS`].
#[component]
fn FleetFields(wb: Workbench) -> impl IntoView {
    let uavs_edit = Callback::new(move |text: String| {
        let current = wb.doc.with_untracked(|doc| doc.fleet);
        Ok(Some(Edit::SetFleet(fleet_of_size(current, &text)?)))
    });
    let quantities = FLEET_FIELDS
        .iter()
        .map(|field| fleet_row(wb, field))
        .collect_view();
    view! {
        <label for="uav-count">"UAVs"</label>
        <BoundInput
            wb=wb
            id="uav-count"
            min=MIN_FLEET_SIZE_TEXT
            max=MAX_FLEET_SIZE_TEXT
            step="1"
            label="fleet size"
            value=Signal::derive(move || wb.doc.with(|doc| doc.fleet.uavs).to_string())
            to_edit=uavs_edit
        />
        {quantities}
    }
}

/// One fleet quantity with its unit; a second unit of the same quantity has an empty
/// cell where the label goes.
fn fleet_row(wb: Workbench, field: &'static FleetField) -> impl IntoView {
    let to_edit = Callback::new(move |text: String| {
        let current = wb.doc.with_untracked(|doc| doc.fleet);
        Ok(Some(Edit::SetFleet((field.typed)(current, &text)?)))
    });
    let label = match field.row {
        Some(row) => view! { <label for=field.id>{row}</label> }.into_any(),
        None => view! { <span></span> }.into_any(),
    };
    view! {
        {label}
        <span class="unit-field">
            <BoundInput
                wb=wb
                id=field.id
                min="0"
                step="any"
                label=field.label
                value=Signal::derive(move || wb.doc.with(|doc| (field.shown)(doc.fleet)))
                to_edit=to_edit
            />
            <span class="unit">{field.unit}</span>
        </span>
    }
}

/// The edit a georeference field asks for, given the other field's id: both typed set
/// it, both cleared clear it, one of the two waits for the other. Says what it does.
fn origin_edit(
    wb: Workbench,
    other: &'static str,
    this_is_lon: bool,
) -> Callback<String, FieldEdit> {
    Callback::new(move |text: String| {
        let other_text = input_text(other);
        let (lon, lat) = if this_is_lon {
            (text, other_text)
        } else {
            (other_text, text)
        };
        // One of the two typed is half a georeference: wait for the other.
        if lon.trim().is_empty() != lat.trim().is_empty() {
            wb.say(StatusLine::info(format!(
                "Now the depot's {} too (or clear both).",
                if lon.trim().is_empty() {
                    "longitude"
                } else {
                    "latitude"
                }
            )));
            return Ok(None);
        }
        let origin = origin_from_texts(&lon, &lat)?;
        // Said first: a refused edit says why instead.
        wb.say(StatusLine::info(match origin {
            Some(GeoOrigin { lon, lat }) => {
                format!("The depot is at {lon}° E, {lat}° N: GeoJSON export places the work there.")
            }
            None => "The work is no longer placed on the Earth.".to_string(),
        }));
        Ok(Some(Edit::SetOrigin { origin }))
    })
}

/// The depot's longitude and latitude (`#origin-lon`, `#origin-lat`).
#[component]
fn GeoreferenceFields(wb: Workbench) -> impl IntoView {
    let origin_text = move |pick: fn(GeoOrigin) -> f64| {
        Signal::derive(move || {
            wb.doc.with(|doc| {
                doc.origin
                    .map(|o| number_text(pick(o), 7))
                    .unwrap_or_default()
            })
        })
    };
    view! {
        <h3 class="span">"Georeference"</h3>
        <label for="origin-lon">"Depot lon"</label>
        <span class="unit-field">
            <BoundInput
                wb=wb
                id="origin-lon"
                min="-180"
                max="180"
                step="any"
                label="depot longitude"
                placeholder="not set"
                value=origin_text(|o| o.lon)
                to_edit=origin_edit(wb, "origin-lat", true)
            />
            <span class="unit">"°E"</span>
        </span>
        <label for="origin-lat">"Depot lat"</label>
        <span class="unit-field">
            <BoundInput
                wb=wb
                id="origin-lat"
                min="-90"
                max="90"
                step="any"
                label="depot latitude"
                placeholder="not set"
                value=origin_text(|o| o.lat)
                to_edit=origin_edit(wb, "origin-lon", false)
            />
            <span class="unit">"°N"</span>
        </span>
        <p class="hint span">
            "The depot's place on the Earth, for GeoJSON. Drag the depot on the map to move it there."
        </p>
    }
}

/// The cell rule: how many circles one cell holds at most, and the rule in words.
#[component]
fn CellFields(wb: Workbench) -> impl IntoView {
    let cell_edit = Callback::new(move |text: String| {
        let max_circles_per_cell = parse_count(&text, "the circles per cell")?;
        Ok(Some(Edit::SetCellRule(CellRule {
            max_circles_per_cell,
        })))
    });
    let rule_text = move || {
        wb.doc
            .with(|doc| format!("{}.", capitalized(&doc.cell_rule.describe())))
    };
    view! {
        <h3 class="span">"Cells"</h3>
        <label for="cell-max-circles">"Cell size"</label>
        <span class="unit-field">
            <BoundInput
                wb=wb
                id="cell-max-circles"
                min="1"
                step="1"
                label="circles per cell"
                value=Signal::derive(move || {
                    wb.doc.with(|doc| doc.cell_rule.max_circles_per_cell.to_string())
                })
                to_edit=cell_edit
            />
            <span class="unit">"circles"</span>
        </span>
        <p id="cell-rule" class="hint span">{rule_text}</p>
    }
}

/// The physics of docs/MODEL.md (`#physics`), one row per [`PHYSICS_FIELDS`] entry, and the
/// reset to its defaults.
#[component]
fn PhysicsDetails(wb: Workbench) -> impl IntoView {
    let physics_rows = PHYSICS_FIELDS
        .iter()
        .map(|&field| physics_row(wb, field))
        .collect_view();
    let physical = Memo::new(move |_| wb.doc.with(|doc| doc.physics.physical.is_some()));
    let on_model = move |event: leptos::ev::Event| {
        let to_physical = event_target_value(&event) == sward_core::ENERGY_MODEL_PHYSICAL;
        let physics = wb
            .doc
            .with_untracked(|doc| airframe::with_energy_model(doc.physics, to_physical));
        if wb.edit(Edit::SetPhysics(physics)) {
            wb.save();
        }
    };
    let rotorcraft_rows = move || {
        physical.get().then(|| {
            ROTORCRAFT_FIELDS
                .iter()
                .map(|&field| physics_row(wb, field))
                .collect_view()
        })
    };
    let on_reset = move |_| {
        if wb.edit(Edit::ResetPhysics) {
            wb.say(StatusLine::info(
                "Physics back to docs/MODEL.md's defaults. Ctrl+Z undoes.",
            ));
        }
    };
    view! {
        <details id="physics" class="physics">
            <summary>"Physics (docs/MODEL.md, docs/PHYSICS.md)"</summary>
            <div class="form">
                <label for="energy-model">"Energy model"</label>
                <select id="energy-model" on:change=on_model>
                    <option value=sward_core::ENERGY_MODEL_PHYSICAL selected=move || physical.get()>
                        "Physical: power times time (docs/PHYSICS.md)"
                    </option>
                    <option value=sward_core::ENERGY_MODEL_PAPER selected=move || !physical.get()>
                        "The paper's: energy per metre (docs/MODEL.md)"
                    </option>
                </select>
                {physics_rows}
                {rotorcraft_rows}
            </div>
            <div class="buttons">
                <button id="physics-reset" type="button" on:click=on_reset>
                    "Reset to defaults"
                </button>
            </div>
        </details>
    }
}

/// The fleet-size input's bounds as its attributes take them (a test holds them to
/// `MIN_FLEET_SIZE` and `MAX_FLEET_SIZE`).
const MIN_FLEET_SIZE_TEXT: &str = "1";
const MAX_FLEET_SIZE_TEXT: &str = "32";

/// One physics field: its label with symbol and unit, and its input.
fn physics_row(wb: Workbench, field: PhysicsField) -> impl IntoView {
    let id = format!("physics-{}", field.name);
    let to_edit = Callback::new(move |text: String| {
        let current = wb.doc.with_untracked(|doc| doc.physics);
        Ok(Some(Edit::SetPhysics(field.parse_into(current, &text)?)))
    });
    let value = Signal::derive(move || wb.doc.with(|doc| exact_text((field.get)(&doc.physics))));
    let unit = if field.unit.is_empty() {
        String::new()
    } else {
        format!(" ({})", field.unit)
    };
    view! {
        <label for=id.clone() title=format!("{} in the files; default {}", field.name, field.default_text())>
            <span class="symbol">{field.symbol}</span>
            " "
            {field.label}
            {unit}
        </label>
        <BoundInput
            wb=wb
            id=id
            step=if field.whole { "1" } else { "any" }
            min="0"
            label=field.label
            value=value
            placeholder=field.default_text()
            to_edit=to_edit
        />
    }
}

/// Reads every file of `files` (chosen together or dropped) and imports them as one field
/// ([`import_files`]); a refused field changes nothing, and says why.
fn import_file_list(
    wb: Workbench,
    files: web_sys::FileList,
    report: RwSignal<Vec<String>>,
    mapping: Mapping,
) {
    let files: Vec<web_sys::File> = (0..files.length()).filter_map(|k| files.get(k)).collect();
    let Some(first) = files.first() else {
        return;
    };
    let name = first.name();
    wb.say(StatusLine::info(format!("Reading {name}…")));
    spawn_local(async move {
        let mut read = Vec::with_capacity(files.len());
        for file in &files {
            let buffer = JsFuture::from(file.array_buffer()).await;
            match buffer {
                Ok(buffer) => read.push((file.name(), js_sys::Uint8Array::new(&buffer).to_vec())),
                Err(_) => {
                    wb.say(StatusLine::error(format!(
                        "Could not read {}: nothing was imported.",
                        file.name()
                    )));
                    return;
                }
            }
        }
        let current = wb.doc.get_untracked();
        let outcome =
            import_files(&read, &current, &mapping).and_then(|FileImport { document, lines }| {
                let regions = document.regions.len();
                wb.replace_document(document)
                    .map(|_| (regions, lines))
                    .map_err(|e| e.to_string())
            });
        match outcome {
            Ok((regions, lines)) => {
                let mut lines = lines.into_iter();
                let first = lines
                    .next()
                    .unwrap_or_else(|| format!("Imported {name}: {regions} regions."));
                wb.say(StatusLine::info(format!(
                    "{} Ctrl+Z brings back what was there.",
                    sentence_of(&first)
                )));
                report.set(lines.collect());
            }
            Err(error) => {
                wb.say(StatusLine::error(format!(
                    "Not imported ({name}): {error}; your work is unchanged."
                )));
                report.set(Vec::new());
            }
        }
    });
}

/// Import a field or instance file, export the instance; the plan's GeoJSON export
/// button comes in as `children`.
#[component]
pub fn FilesPanel(wb: Workbench, children: Children) -> impl IntoView {
    let report = RwSignal::new(Vec::<String>::new());
    let instance_bytes = RwSignal::new(None::<usize>);
    // The attribute that holds the degradation, where the file calls it otherwise.
    let degradation_field = RwSignal::new(String::new());
    let mapping = move || Mapping {
        degradation_field: Some(degradation_field.get_untracked().trim().to_string())
            .filter(|name| !name.is_empty()),
        kind_field: None,
    };
    let on_import = move |event: leptos::ev::Event| {
        let Some(input) = event
            .target()
            .and_then(|target| target.dyn_into::<web_sys::HtmlInputElement>().ok())
        else {
            return;
        };
        if let Some(files) = input.files() {
            import_file_list(wb, files, report, mapping());
        }
        // The same file can be chosen again after a fix.
        input.set_value("");
    };
    let on_drop = move |event: web_sys::DragEvent| {
        event.prevent_default();
        if let Some(files) = event.data_transfer().and_then(|data| data.files()) {
            import_file_list(wb, files, report, mapping());
        }
    };
    let on_export_instance = move |_| {
        let file = wb.doc.with_untracked(export_instance);
        match download_text(&file.file_name, &file.text, file.media_type) {
            Ok(()) => {
                instance_bytes.set(Some(file.text.len()));
                wb.say(StatusLine::info(format!(
                    "Saved {} ({} bytes).",
                    file.file_name,
                    grouped(file.text.len() as f64, 0)
                )));
            }
            Err(error) => wb.say(StatusLine::error(error)),
        }
    };
    view! {
        <section
            class="files"
            aria-label="Files"
            on:dragover=move |event: web_sys::DragEvent| event.prevent_default()
            on:drop=on_drop
        >
            <h2>"Files"</h2>
            <label for="import-file" class="file-label">
                "Import a field (GeoJSON, KML, KMZ, a Shapefile with its .shx, .dbf and .prj, or a zip) or a Sward instance; or drop the files here"
            </label>
            <input
                id="import-file"
                type="file"
                multiple=true
                accept=".geojson,.json,.kml,.kmz,.shp,.shx,.dbf,.prj,.cpg,.zip,application/geo+json,application/json,application/vnd.google-earth.kml+xml,application/vnd.google-earth.kmz,application/zip"
                on:change=on_import
            />
            <label for="degradation-field">"Degradation attribute"</label>
            <input
                id="degradation-field"
                type="text"
                placeholder="degradation"
                title="The attribute of the file's features that holds each region's degradation, where it is not called degradation"
                prop:value=move || degradation_field.get()
                on:change=move |event| degradation_field.set(event_target_value(&event))
            />
            <ul id="import-report" class="report" aria-live="polite">
                {move || {
                    report
                        .get()
                        .into_iter()
                        .map(|line| view! { <li>{line}</li> })
                        .collect_view()
                }}
            </ul>
            <div class="buttons">
                <button
                    id="export-instance"
                    type="button"
                    title="The instance the planners see, as sward-instance/1 JSON"
                    data-exported-bytes=move || instance_bytes.get().map(|bytes| bytes.to_string())
                    on:click=on_export_instance
                >
                    "Export instance"
                </button>
                {children()}
            </div>
        </section>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::small_document;
    use crate::state::planning::{MAX_FLEET_SIZE, MIN_FLEET_SIZE};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The fleet-size input's `min` and `max` say the planning rule's bounds.
    #[test]
    fn the_fleet_input_bounds_are_the_planning_rules() {
        assert_eq!(MIN_FLEET_SIZE_TEXT, MIN_FLEET_SIZE.to_string());
        assert_eq!(MAX_FLEET_SIZE_TEXT, MAX_FLEET_SIZE.to_string());
    }

    #[test]
    fn the_region_sentence_says_eligibility_area_and_cells() {
        let mut document = small_document();
        let rule = document.cell_rule;
        let info = &document.region_info()[0];
        let text = region_summary(info, rule, 5.0);
        assert!(text.starts_with("Restorable, weight 1.20."), "{text}");
        assert!(
            text.contains("400 m² offers 5 circles of 5 m radius."),
            "{text}"
        );
        assert!(text.ends_with("One stop serves it whole."), "{text}");

        document.regions[0].circles = Some(100);
        document.regions[0].degradation = 0.9;
        let info = &document.region_info()[0];
        let text = region_summary(info, rule, 5.0);
        assert!(
            text.starts_with("Not planned: degradation 0.90 is above 0.8"),
            "{text}"
        );
        assert!(text.contains("; 100 given."), "{text}");
        assert!(
            text.ends_with("Split into 3 cells of at most 35 circles."),
            "{text}"
        );
    }

    #[test]
    fn the_plan_sentence_maps_cells_back_to_their_region() {
        let solution = vec![
            vec![IndexedStop::new(0, 3), IndexedStop::new(2, 4)],
            vec![],
            vec![IndexedStop::new(1, 5)],
        ];
        let source = [0, 0, 1];
        assert_eq!(
            served_summary(&solution, &source, 0),
            "The plan seeds 8 circles here with UAV 0, UAV 2."
        );
        assert_eq!(
            served_summary(&solution, &source, 1),
            "The plan seeds 4 circles here with UAV 0."
        );
        assert_eq!(
            served_summary(&solution, &source, 2),
            "The plan does not serve it."
        );
    }

    #[test]
    fn the_georeference_needs_both_numbers_or_neither() {
        assert_eq!(origin_from_texts("", " "), Ok(None));
        assert_eq!(
            origin_from_texts("103.85", "36.05"),
            Ok(Some(GeoOrigin {
                lon: 103.85,
                lat: 36.05
            }))
        );
        assert!(origin_from_texts("103.85", "").is_err());
        assert!(origin_from_texts("east", "36").is_err());
    }
}
