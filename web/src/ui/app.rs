//! The page's shell: the state it opens with (the autosaved work, else the bundled demo),
//! the scenario section (chooser, name, facts), the plan section (planner, Plan), the
//! region, fleet and file panels ([`crate::ui::panels`]), the map ([`crate::ui::map`]) with the
//! status line, and the metrics table.
//!
//! State lives in the [`Workbench`]'s signals, written only by event handlers and by the
//! planning worker's messages ([`PlanWorker`]); everything shown is derived from it by
//! memos, and effects only synchronize with the outside world (the canvas, the fields'
//! text, localStorage, the planning worker). What a handler decides (the document a
//! scenario choice loads, the export of a run, the status lines) is
//! [`crate::state::commands`]'s, tested natively; the handlers read the event and carry
//! the answer out.

use leptos::ev;
use leptos::prelude::*;
use sward_core::eval::UavMetrics;
use sward_core::style::uav_colour;
use sward_core::{Evaluation, Violation};

use crate::state::autosave::{self, SaveGate, Startup, AUTOSAVE_KEY};
use crate::state::commands::{
    chosen_document, geojson_export, loaded_message, opening, paper_scenarios,
    planner_chosen_message, rename_edit, DEMO_CHOICE, EMPTY_CHOICE, GENERATED_SEED,
};
use crate::state::document::ShapeIndex;
use crate::state::format::{duration, grouped, percent};
use crate::state::history::Edit;
use crate::state::missions::{mission_formats, missions_zip, DEFAULT_MISSION_FORMAT};
use crate::state::planning::{
    bound_method_label, parse_prove_for, parse_think_for, parse_turnaround_min, planner_entries,
    searches, think_for_message, PlannedRun, DEFAULT_PLANNER, MOST_THINK_FOR_S,
    MOST_TURNAROUND_MIN, PROVE_FOR_RANGE_S,
};
use crate::state::policy::{PolicyPhase, PolicyState};
use crate::ui::campaign::CampaignPanel;
use crate::ui::download::{download_text, save_missions};
use crate::ui::map::MapPanel;
use crate::ui::panels::{BoundInput, FilesPanel, FleetPanel, RegionChooser, RegionPanel};
use crate::ui::results::{MissionResults, PlaybackBar};
use crate::ui::workbench::{StatusLine, Workbench};
use crate::ui::worker_client::{wants_replan, PlanWorker};
use sward_core::campaign::eligible_circles;
use sward_core::units::{area, seed, J_PER_WH};
use sward_worker::solve::FALLBACK_PLANNER;

/// The whole page.
#[component]
pub fn App() -> impl IntoView {
    let startup = Startup::from_stored(autosave::load(AUTOSAVE_KEY));
    let (document, planner, status) = opening(&startup, DEFAULT_PLANNER);
    // The chooser names the demo only when the page opened it.
    let restored = matches!(startup, Startup::Restored(_));
    let wb = Workbench::new(document, planner, SaveGate::after(&startup), status);

    // The worker loads the policy while the page is already usable with the core's
    // planners.
    let planning = PlanWorker::start(wb);
    let policy = planning.policy;

    // A field still being typed in is saved when the page is left.
    let leaving = window_event_listener_untyped("pagehide", move |_| wb.save_if_unsaved());
    on_cleanup(move || leaving.remove());

    let policy_phase = Memo::new(move |_| policy.with(PolicyState::phase));
    replan_after_edits(wb, planning);
    // "Download missions"' format, which the campaign's panel downloads in too.
    let missions_format = RwSignal::new(DEFAULT_MISSION_FORMAT.to_string());

    view! {
        <header class="app-header">
            <h1>"Sward — aerial seeding planner"</h1>
            <p class="tagline">
                "Draw degraded regions, set the fleet, plan UAV seeding routes: in your browser, offline."
            </p>
        </header>
        <main class="workspace">
            <aside class="panel">
                <section class="controls" aria-label="Scenario and planning">
                    <ScenarioControls wb=wb planning=planning restored=restored />
                    <PlanControls wb=wb planning=planning policy_phase=policy_phase />
                </section>
                <RegionSection wb=wb />
                <FleetPanel wb=wb />
                <FilesPanel wb=wb>
                    <PlanExports wb=wb missions_format=missions_format />
                </FilesPanel>
            </aside>
            <section class="map-panel" aria-label="Map">
                <MapPanel wb=wb>
                    <PageStatus wb=wb planning=planning policy_phase=policy_phase />
                </MapPanel>
                <PlaybackBar wb=wb />
            </section>
        </main>
        <Results wb=wb missions_format=missions_format />
    }
}

/// Instant re-planning: an edit that leaves the last (quick) plan behind sends the
/// document to the worker again. The worker is the outside world this synchronizes.
/// The built instance carries the document's fleet, so it is compared as it is: no
/// copy is made until a request is sent.
fn replan_after_edits(wb: Workbench, planning: PlanWorker) {
    Effect::new(move |_| {
        let on = planning.auto_replan.get();
        let wanted = wb.built.with(|built| {
            wb.planned_instance(|planned| {
                wants_replan(on, planning.last_ms.get_value(), &built.instance, planned)
            })
        });
        if wanted {
            planning.plan(wb.planner.get_untracked(), true);
        }
    });
}

/// Drops the plan shown. Another planner, another scenario: edits wait for Plan before
/// re-planning.
fn forget_plan(wb: Workbench, planning: PlanWorker) {
    wb.forget_run();
    planning.last_ms.set_value(None);
}

/// Another scenario (the bundled demo, or one of the paper's generated grid) replaces
/// the document as one undoable edit.
fn load_scenario(wb: Workbench, planning: PlanWorker, chosen: &str) {
    let outcome = wb
        .doc
        .with_untracked(|current| chosen_document(chosen, current))
        .and_then(|document| {
            let message = loaded_message(&document);
            wb.replace_document(document)
                .map(|_| message)
                .map_err(|error| format!("Cannot load {chosen}: {error}"))
        });
    match outcome {
        Ok(message) => {
            forget_plan(wb, planning);
            wb.say(StatusLine::info(message));
        }
        Err(error) => wb.say(StatusLine::error(error)),
    }
}

/// Whether a Plan or Plan campaign press may go ahead: not while planning; a field
/// being typed in is done once it is pressed; one whose text was refused holds the plan
/// back, saying why.
fn ready_to_plan(wb: Workbench, planning: PlanWorker) -> bool {
    if planning.busy() {
        return false;
    }
    wb.end_gesture();
    match wb.refused_fields.with_untracked(|fields| fields.first()) {
        Some(refusal) => {
            wb.say(StatusLine::error(refusal));
            false
        }
        None => true,
    }
}

/// Saves the plan as GeoJSON, saying what was saved or why not.
fn export_plan(wb: Workbench) {
    let origin = wb.doc.with_untracked(|doc| doc.origin);
    let outcome = wb
        .last_run
        .with_untracked(|run| geojson_export(run.as_ref(), origin))
        .and_then(|export| {
            let file = &export.file;
            download_text(&file.file_name, &file.text, file.media_type)?;
            Ok(export)
        });
    match outcome {
        Ok(export) => {
            wb.exported_bytes.set(Some(export.file.text.len()));
            wb.say(StatusLine::info(export.saved_message()));
        }
        Err(error) => wb.say(StatusLine::error(error)),
    }
}

/// The scenario: the chooser, the name, and the facts of what is loaded.
#[component]
fn ScenarioControls(wb: Workbench, planning: PlanWorker, restored: bool) -> impl IntoView {
    let rename_scenario = Callback::new(rename_edit);
    view! {
        <h2>"Scenario"</h2>
        <div class="form">
            <label for="scenario">"Load"</label>
            <select
                id="scenario"
                on:change=move |event| load_scenario(wb, planning, &event_target_value(&event))
            >
                {restored
                    .then(|| {
                        view! {
                            <option value="" disabled=true selected=true>
                                "Your saved work (choose one to replace it)"
                            </option>
                        }
                    })}
                <option value=DEMO_CHOICE selected=!restored>
                    "Demo field (bundled)"
                </option>
                <option value=EMPTY_CHOICE>
                    "Empty field at this depot (draw your own)"
                </option>
                {paper_scenarios()
                    .map(|name| {
                        view! {
                            <option value=name.clone()>
                                {format!("{name}, paper generator, seed {GENERATED_SEED}")}
                            </option>
                        }
                    })
                    .collect_view()}
            </select>
            <label for="scenario-name">"Name"</label>
            <BoundInput
                wb=wb
                id="scenario-name"
                kind="text"
                label="scenario name"
                value=Signal::derive(move || wb.doc.with(|doc| doc.name.clone()))
                to_edit=rename_scenario
            />
        </div>
        <ScenarioFacts wb=wb />
    }
}

/// The plan's settings (planner, search time, turnaround, proof time), what the planner does, the
/// plan's buttons and its progress.
#[component]
fn PlanControls(
    wb: Workbench,
    planning: PlanWorker,
    policy_phase: Memo<PolicyPhase>,
) -> impl IntoView {
    view! {
        <h2 class="subhead">"Plan"</h2>
        <PlannerChoice wb=wb planning=planning policy_phase=policy_phase />
        <ThinkForField wb=wb planning=planning />
        <TurnaroundField wb=wb planning=planning />
        <ProveForField wb=wb planning=planning />
        <PlannerAbout wb=wb planning=planning />
        <PlanButtons wb=wb planning=planning />
    }
}

/// The planner chooser (`#planner`): a learned planner waits for its policy.
#[component]
fn PlannerChoice(
    wb: Workbench,
    planning: PlanWorker,
    policy_phase: Memo<PolicyPhase>,
) -> impl IntoView {
    let on_planner_change = move |event: ev::Event| {
        let chosen = event_target_value(&event);
        wb.say(StatusLine::info(planner_chosen_message(&chosen)));
        wb.planner.set(chosen);
        forget_plan(wb, planning);
        wb.save();
    };
    view! {
        <div class="form">
            <label for="planner">"Planner"</label>
            <select id="planner" on:change=on_planner_change>
                {planner_entries()
                    .map(|entry| {
                        let name = entry.name;
                        let selected = wb.planner.with_untracked(|chosen| chosen == name);
                        // A learned planner cannot be chosen until its policy is in.
                        let waiting = move || {
                            entry.needs_model && policy_phase.get() == PolicyPhase::Loading
                        };
                        let label = move || {
                            policy_phase.get().planner_label(name, entry.needs_model)
                        };
                        view! {
                            <option
                                id=format!("planner-{name}")
                                value=name
                                title=entry.description
                                selected=selected
                                disabled=waiting
                                data-learned=entry.needs_model.to_string()
                            >
                                {label}
                            </option>
                        }
                    })
                    .collect_view()}
            </select>
        </div>
    }
}

/// How long the searching planners search when Plan is pressed (`#think-for`).
#[component]
fn ThinkForField(wb: Workbench, planning: PlanWorker) -> impl IntoView {
    view! {
        <div class="form">
            <label
                for="think-for"
                title="How long the searching planners search when Plan is pressed (a re-plan after an edit: at most a second); 0: their own budget"
            >
                "Think for (s)"
            </label>
            <input
                id="think-for"
                type="number"
                min="0"
                max=MOST_THINK_FOR_S
                step="0.5"
                prop:value=move || planning.think_for_s.get().to_string()
                disabled=move || wb.planner.with(|chosen| !searches(chosen))
                on:change=move |event| match parse_think_for(&event_target_value(&event)) {
                    Ok(seconds) => {
                        planning.think_for_s.set(seconds);
                        wb.say(StatusLine::info(think_for_message(seconds)));
                    }
                    Err(error) => {
                        // The field shows the value still in force again.
                        planning.think_for_s.notify();
                        wb.say(StatusLine::error(error));
                    }
                }
            />
        </div>
    }
}

/// A campaign's time between two sorties (`#turnaround`).
#[component]
fn TurnaroundField(wb: Workbench, planning: PlanWorker) -> impl IntoView {
    view! {
        <div class="form">
            <label
                for="turnaround"
                title="A campaign's time between two sorties: batteries swapped, hoppers refilled"
            >
                "Turnaround (min)"
            </label>
            <input
                id="turnaround"
                type="number"
                min="0"
                max=MOST_TURNAROUND_MIN
                step="1"
                prop:value=move || (planning.turnaround_s.get() / 60.0).to_string()
                on:change=move |event| match parse_turnaround_min(&event_target_value(&event)) {
                    Ok(seconds) => {
                        planning.turnaround_s.set(seconds);
                        wb.say(StatusLine::info(format!(
                            "Campaigns now take {} between sorties.",
                            sward_core::units::duration(seconds)
                        )));
                    }
                    Err(error) => {
                        planning.turnaround_s.notify();
                        wb.say(StatusLine::error(error));
                    }
                }
            />
        </div>
    }
}

/// How long "Prove bound" runs the column generation, at most (`#prove-for`).
#[component]
fn ProveForField(wb: Workbench, planning: PlanWorker) -> impl IntoView {
    let (least, most) = PROVE_FOR_RANGE_S;
    view! {
        <div class="form">
            <label
                for="prove-for"
                title="How long Prove bound runs the column generation in the planning worker, at most (it ends sooner where it converges)"
            >
                "Prove for (s)"
            </label>
            <input
                id="prove-for"
                type="number"
                min=least
                max=most
                step="1"
                prop:value=move || planning.prove_for_s.get().to_string()
                on:change=move |event| match parse_prove_for(&event_target_value(&event)) {
                    Ok(seconds) => {
                        planning.prove_for_s.set(seconds);
                        wb.say(StatusLine::info(format!(
                            "Prove bound now runs the column generation for up to {seconds} s."
                        )));
                    }
                    Err(error) => {
                        planning.prove_for_s.notify();
                        wb.say(StatusLine::error(error));
                    }
                }
            />
        </div>
    }
}

/// What the chosen planner does, and why a learned one cannot plan here when its policy
/// failed to load.
#[component]
fn PlannerAbout(wb: Workbench, planning: PlanWorker) -> impl IntoView {
    let policy = planning.policy;
    let policy_failure =
        Memo::new(move |_| policy.with(|state| state.failure().map(str::to_string)));
    view! {
        <p class="planner-about">
            {move || wb.planner.with(|chosen| {
                let entry = planner_entries().find(|entry| entry.name == chosen)?;
                let failure = policy_failure.get().filter(|_| entry.needs_model);
                Some(match failure {
                    Some(reason) => format!(
                        "{} — unavailable here ({reason}): {FALLBACK_PLANNER} plans instead",
                        entry.description
                    ),
                    None => entry.description.to_string(),
                })
            })}
        </p>
    }
}

/// Plan, Plan campaign, Cancel, Prove bound, the re-plan box, and the progress bar.
#[component]
fn PlanButtons(wb: Workbench, planning: PlanWorker) -> impl IntoView {
    // A plan that meets its bound is proven optimal: there is nothing left to prove.
    let bound_to_prove = Memo::new(move |_| {
        wb.last_run
            .with(|run| run.as_ref().is_some_and(|run| !run.proven_optimal()))
    });
    let progress = Memo::new(move |_| {
        planning
            .requests
            .with(|requests| requests.in_flight().map(|flight| flight.done))
    });
    let on_plan = move |_: ev::MouseEvent| {
        if ready_to_plan(wb, planning) {
            planning.plan(wb.planner.get_untracked(), false);
        }
    };
    let on_campaign = move |_: ev::MouseEvent| {
        if ready_to_plan(wb, planning) {
            planning.plan_campaign(wb.planner.get_untracked());
        }
    };
    view! {
        <div class="buttons">
            <button
                id="plan-button"
                class="primary"
                type="button"
                disabled=move || planning.busy()
                on:click=on_plan
            >
                "Plan"
            </button>
            <button
                id="campaign-button"
                type="button"
                title="Plan sorties until every eligible circle is restored (fewest sorties, then the shortest makespan): each sortie thinks as long as a plan"
                disabled=move || planning.busy()
                on:click=on_campaign
            >
                "Plan campaign"
            </button>
            <button
                id="cancel-button"
                type="button"
                title="Stop the plan under way; the work stays as it is"
                disabled=move || progress.get().is_none()
                on:click=move |_| planning.cancel()
            >
                "Cancel"
            </button>
            <button
                id="prove-bound-button"
                type="button"
                title=move || format!("Prove a tighter bound on the plan shown by column generation, in the planning worker, for up to {} s (Cancel stops it)", planning.prove_for_s.get())
                disabled=move || planning.busy() || !bound_to_prove.get()
                on:click=move |_| planning.prove_bound()
            >
                "Prove bound"
            </button>
            <label class="check" title="After an edit, plan again on its own when the last plan took at most a second">
                <input
                    id="auto-replan"
                    type="checkbox"
                    prop:checked=move || planning.auto_replan.get()
                    on:change=move |event| planning.auto_replan.set(event_target_checked(&event))
                />
                "Re-plan on edit"
            </label>
        </div>
        <progress
            id="plan-progress"
            max="1"
            hidden=move || progress.get().is_none()
            prop:value=move || progress.get().unwrap_or(0.0)
            data-done=move || progress.get().map(|done| format!("{done:.3}"))
        ></progress>
    }
}

/// The selected no-fly zone or boundary (`#airspace-panel`): what it is, its area and
/// margin, how many regions it bars, and a Delete button.
#[component]
fn AirspacePanel(wb: Workbench, shape: ShapeIndex) -> impl IntoView {
    let about = move || {
        wb.doc.with(|doc| {
            let ring = doc.airspace_ring(shape).unwrap_or_default();
            let area = area(sward_core::shape::area_m2(ring));
            match shape {
                ShapeIndex::Zone(k) => {
                    let zone = doc.airspace.no_fly.get(k);
                    let title = zone.map_or_else(String::new, |z| format!("No-fly zone {}", z.label()));
                    let margin = zone
                        .and_then(|z| z.margin_m)
                        .map_or_else(|| "no margin".to_string(), |m| format!("a {m} m margin included"));
                    (title, format!("{area}, {margin}. Routes go round it; regions under it are not planned."))
                }
                _ => (
                    "Field boundary".to_string(),
                    format!("{area}. Routes stay inside it; regions outside are not planned."),
                ),
            }
        })
    };
    let on_delete = move |_| {
        let edit = wb.doc.with_untracked(|doc| match shape {
            ShapeIndex::Zone(k) => doc.airspace.no_fly.get(k).map(|z| {
                (
                    Edit::RemoveZone { id: z.id.clone() },
                    format!("Deleted no-fly zone {}. Ctrl+Z brings it back.", z.id),
                )
            }),
            _ => Some((
                Edit::SetBoundary(None),
                "Removed the field's boundary. Ctrl+Z brings it back.".to_string(),
            )),
        });
        if let Some((edit, said)) = edit {
            if wb.edit(edit) {
                wb.select_region(None);
                wb.say(StatusLine::info(said));
            }
        }
    };
    view! {
        <section id="airspace-panel" aria-label="No-fly zone or boundary">
            <h2>{move || about().0}</h2>
            <p class="hint">{move || about().1}</p>
            <button id="delete-airspace" type="button" on:click=on_delete>"Delete"</button>
        </section>
    }
}

/// The selected region's panel, else a hint on how to select or draw one.
#[component]
fn RegionSection(wb: Workbench) -> impl IntoView {
    let selected_region = Memo::new(move |_| wb.selection.get().map(|s| s.region));
    let selected_shape = Memo::new(move |_| {
        selected_region
            .get()
            .and_then(|index| wb.doc.with(|doc| doc.shape_at(index)))
    });
    move || {
        match selected_region.get() {
        Some(_) if matches!(selected_shape.get(), Some(ShapeIndex::Zone(_) | ShapeIndex::Boundary)) => {
            let shape = selected_shape.get().unwrap_or(ShapeIndex::Boundary);
            view! { <AirspacePanel wb=wb shape=shape /> }.into_any()
        }
        Some(index) => view! { <RegionPanel wb=wb index=index /> }.into_any(),
        None => {
            view! {
                <section class="region-hint" aria-label="Region">
                    <h2>"Region"</h2>
                    <p class="hint">
                        "Select a region on the map to edit it, or draw one with the Polygon, Rectangle or Circle tool."
                    </p>
                    <div class="form chooser">
                        <label for="region-choice">"Show"</label>
                        <RegionChooser wb=wb />
                    </div>
                </section>
            }
                .into_any()
        }
    }
    }
}

/// The plan's downloads in the files panel: its GeoJSON, and its missions in the chosen
/// flown format.
#[component]
fn PlanExports(wb: Workbench, missions_format: RwSignal<String>) -> impl IntoView {
    let has_plan = Memo::new(move |_| wb.last_run.with(Option::is_some));
    // The size of the last zip of missions saved.
    let missions_bytes = RwSignal::new(None::<usize>);
    let on_missions = move |_: ev::MouseEvent| {
        let origin = wb.doc.with_untracked(|doc| doc.origin);
        let format = missions_format.get_untracked();
        let zipped = wb
            .last_run
            .with_untracked(|run| missions_zip(run.as_ref(), origin, &format));
        save_missions(wb, zipped, missions_bytes);
    };
    view! {
        <button
            id="export-button"
            type="button"
            title="The plan as GeoJSON (docs/FORMATS.md)"
            disabled=move || !has_plan.get()
            data-exported-bytes=move || wb.exported_bytes.get().map(|bytes| bytes.to_string())
            on:click=move |_| export_plan(wb)
        >
            "Export plan GeoJSON"
        </button>
        <div class="missions">
            <label for="missions-format">"Missions"</label>
            <select
                id="missions-format"
                title="The ground stations' files: one per flying UAV (docs/MISSIONS.md)"
                on:change=move |event| missions_format.set(event_target_value(&event))
            >
                {mission_formats()
                    .map(|info| {
                        view! {
                            <option
                                value=info.name
                                title=info.description
                                selected=info.name == DEFAULT_MISSION_FORMAT
                            >
                                {info.description}
                            </option>
                        }
                    })
                    .collect_view()}
            </select>
        </div>
        <button
            id="missions-button"
            type="button"
            title="Every flying UAV's mission in the chosen format, in one zip"
            disabled=move || !has_plan.get()
            data-missions-bytes=move || missions_bytes.get().map(|bytes| bytes.to_string())
            on:click=on_missions
        >
            "Download missions"
        </button>
    }
}

/// The status line (`#status`) over the map's top edge.
#[component]
fn PageStatus(
    wb: Workbench,
    planning: PlanWorker,
    policy_phase: Memo<PolicyPhase>,
) -> impl IntoView {
    view! {
        <p
            id="status"
            class="status"
            class:error=move || wb.status.with(|line| line.is_error)
            role="status"
            aria-live="polite"
            data-policy=move || policy_phase.get().data_value()
            data-planning=move || planning.busy().to_string()
            title=move || wb.status.with(|line| line.text.clone())
        >
            {move || wb.status.with(|line| line.text.clone())}
        </p>
    }
}

/// The results under the page: the campaign's panel, then the plan's metrics and
/// mission, or a placeholder before the first plan.
#[component]
fn Results(wb: Workbench, missions_format: RwSignal<String>) -> impl IntoView {
    let has_campaign = Memo::new(move |_| wb.campaign.with(Option::is_some));
    let plan_report: Memo<Option<PlanReport>> =
        Memo::new(move |_| wb.last_run.with(|run| run.as_ref().map(PlanReport::of)));
    view! {
        <section class="results" aria-label="Plan metrics">
            // Outside the plan's view: a tab's click changes the plan, not the panel.
            <Show when=move || has_campaign.get()>
                <CampaignPanel wb=wb missions_format=missions_format />
            </Show>
            {move || match plan_report.get() {
                Some(report) => {
                    view! {
                        <MetricsTable report=report />
                        <MissionResults wb=wb />
                    }
                        .into_any()
                }
                None => {
                    view! {
                        <p class="placeholder">"Metrics appear here once a plan exists."</p>
                    }
                        .into_any()
                }
            }}
        </section>
    }
}

/// Size and fleet of the document, as the planners will see it.
#[component]
fn ScenarioFacts(wb: Workbench) -> impl IntoView {
    let facts = move || {
        let (regions, restorable) = wb.doc.with(|doc| {
            (
                doc.regions.len(),
                doc.regions.iter().filter(|r| r.is_eligible()).count(),
            )
        });
        wb.built.with(|built| {
            let instance = &built.instance;
            let cells = instance.regions.len();
            let circles = eligible_circles(instance);
            let regions_text = if cells == regions {
                format!("{regions} ({restorable} restorable)")
            } else {
                format!("{regions} ({restorable} restorable), {cells} cells")
            };
            view! {
                <dl class="facts">
                    <dt>"Regions"</dt>
                    <dd>{regions_text}</dd>
                    <dt>"Circles on offer"</dt>
                    <dd>{grouped(circles as f64, 0)}</dd>
                    <dt>"Battery per UAV"</dt>
                    <dd>{format!("{} J ({} Wh)", grouped(instance.fleet.energy_j, 0), grouped(instance.fleet.energy_j / J_PER_WH, 0))}</dd>
                    <dt>"Hopper per UAV"</dt>
                    <dd>{format!("{} kg", grouped(instance.fleet.payload_kg, 1))}</dd>
                </dl>
            }
        })
    };
    view! { <div class="scenario">{facts}</div> }
}

/// What the metrics table shows about a planning run.
#[derive(Debug, Clone, PartialEq)]
struct PlanReport {
    caption: String,
    evaluation: Evaluation,
    restorable_regions: usize,
    /// The proven upper bound on the objective of the planned instance.
    bound: f64,
    /// How it was proved (`sward_core::bound::Bound::method`).
    bound_method: String,
    /// The share of the bound the plan falls short of, as `sward bench` reports it.
    gap: f64,
    /// Whether the plan meets the bound (proven optimal).
    proven_optimal: bool,
    /// One UAV's battery, J.
    battery_j: f64,
}

impl PlanReport {
    fn of(run: &PlannedRun) -> Self {
        PlanReport {
            caption: format!(
                "{} with {} · {} UAVs, {} flying",
                run.instance.name,
                run.planner,
                run.instance.fleet.uavs,
                run.flying_uavs()
            ),
            evaluation: run.evaluation.clone(),
            restorable_regions: run
                .instance
                .regions
                .iter()
                .filter(|r| r.is_eligible())
                .count(),
            bound: run.bound,
            bound_method: run.bound_method.clone(),
            gap: run.gap_to_bound(),
            proven_optimal: run.proven_optimal(),
            battery_j: run.instance.fleet.energy_j,
        }
    }
}

/// `part` as a share of `whole`, none of nothing.
fn share(part: f64, whole: f64) -> String {
    if whole > 0.0 {
        percent(part / whole)
    } else {
        percent(0.0)
    }
}

/// The constraints row: all met, else how many the evaluator found violated.
fn constraints_text(violations: &[Violation]) -> String {
    match violations.split_first() {
        None => "all met".to_string(),
        Some((first, [])) => format!("1 violated: {first}"),
        Some((first, rest)) => format!("{} violated, first: {first}", rest.len() + 1),
    }
}

/// The totals rows after the objective and the bound: label, raw value (`data-value`)
/// and what is shown.
fn total_rows(
    evaluation: &Evaluation,
    restorable_regions: usize,
) -> Vec<(&'static str, String, String)> {
    let metrics = &evaluation.metrics;
    vec![
        (
            "Circles restored",
            metrics.circles.to_string(),
            format!(
                "{} of {} on offer ({})",
                grouped(metrics.circles as f64, 0),
                grouped(metrics.circles_on_offer as f64, 0),
                share(metrics.circles as f64, metrics.circles_on_offer as f64)
            ),
        ),
        (
            "Restored area",
            metrics.area_m2.to_string(),
            area(metrics.area_m2),
        ),
        (
            "Seed sown",
            metrics.seed_kg().to_string(),
            seed(metrics.seed_kg(), metrics.area_m2),
        ),
        (
            "Regions served",
            metrics.regions_served.to_string(),
            format!(
                "{} of {restorable_regions} restorable",
                metrics.regions_served
            ),
        ),
        (
            "Total route length",
            metrics.length_m.to_string(),
            format!("{} m", grouped(metrics.length_m, 0)),
        ),
        (
            "Energy efficiency",
            metrics.energy_efficiency.to_string(),
            format!(
                "{} of the energy goes to seeding and photos",
                percent(metrics.energy_efficiency)
            ),
        ),
        (
            "Planning time",
            metrics.planning_ms.to_string(),
            format!("{} ms", grouped(metrics.planning_ms, 1)),
        ),
        (
            "Constraints",
            evaluation.feasible.to_string(),
            constraints_text(&evaluation.violations),
        ),
    ]
}

/// One UAV's row (`.uav-row`) of a plan whose UAVs carry `battery_j` each.
fn uav_row(uav: usize, used: &UavMetrics, battery_j: f64) -> impl IntoView {
    let colour = uav_colour(uav);
    view! {
        <tr class="uav-row" data-uav=uav class:idle=used.stops == 0>
            <th scope="row">
                <span class="swatch" style=format!("background: {colour};")></span>
                {format!("UAV {uav}")}
            </th>
            <td>{used.stops}</td>
            <td>{grouped(used.circles as f64, 0)}</td>
            <td data-value=used.energy_j.to_string()>
                {format!("{} Wh ({})", grouped(used.energy_j / J_PER_WH, 0), share(used.energy_j, battery_j))}
            </td>
            <td data-value=used.energy_left_j.to_string()>
                {grouped(used.energy_left_j / J_PER_WH, 0)}
            </td>
            <td>{format!("{:.2}", used.payload_kg)}</td>
            <td>{grouped(used.length_m, 0)}</td>
            <td>{duration(used.mission_s)}</td>
        </tr>
    }
}

/// Totals of a plan and one row per UAV.
#[component]
fn MetricsTable(report: PlanReport) -> impl IntoView {
    let PlanReport {
        caption,
        evaluation,
        restorable_regions,
        bound,
        bound_method,
        gap,
        proven_optimal,
        battery_j,
    } = report;
    let totals = total_rows(&evaluation, restorable_regions);
    let metrics = evaluation.metrics;
    let uav_rows = metrics
        .uavs
        .iter()
        .enumerate()
        .map(|(uav, used)| uav_row(uav, used, battery_j))
        .collect_view();

    view! {
        <table id="metrics" data-feasible=evaluation.feasible.to_string()>
            <caption>{caption}</caption>
            <tbody class="totals">
                <tr>
                    <th scope="row" colspan="3">"Objective (weighted circles)"</th>
                    <td
                        colspan="5"
                        id="metric-objective"
                        data-value=metrics.objective.to_string()
                    >
                        {format!("{:.2}", metrics.objective)}
                    </td>
                </tr>
                <tr>
                    <th scope="row" colspan="3">"Upper bound"</th>
                    <td
                        colspan="5"
                        id="metric-bound"
                        data-value=bound.to_string()
                        data-method=bound_method.clone()
                    >
                        {format!("{bound:.2} ({})", bound_method_label(&bound_method))}
                    </td>
                </tr>
                <tr>
                    <th scope="row" colspan="3">"Gap to bound"</th>
                    <td colspan="5" id="metric-gap-bound" data-value=gap.to_string()>
                        {if proven_optimal {
                            format!("{}: proven optimal", percent(gap))
                        } else {
                            percent(gap)
                        }}
                    </td>
                </tr>
                {totals
                    .into_iter()
                    .map(|(label, raw, shown)| {
                        view! {
                            <tr>
                                <th scope="row" colspan="3">{label}</th>
                                <td colspan="5" data-value=raw>{shown}</td>
                            </tr>
                        }
                    })
                    .collect_view()}
            </tbody>
            <tbody class="per-uav">
                <tr class="column-heads">
                    <th scope="col">"UAV"</th>
                    <th scope="col">"Stops"</th>
                    <th scope="col">"Circles"</th>
                    <th scope="col">"Energy used (Wh, share of the battery)"</th>
                    <th scope="col">"Energy left (Wh)"</th>
                    <th scope="col">"Payload (kg)"</th>
                    <th scope="col">"Length (m)"</th>
                    <th scope="col">"Mission time"</th>
                </tr>
                {uav_rows}
            </tbody>
        </table>
    }
}
