//! The page's components: the application shell with its state, the scenario summary,
//! the controls (fleet size, planner, Plan, Export), the map canvas and the metrics table.
//!
//! State lives in a few signals written only by event handlers and by the task that
//! loads the learned policy (the loaded scenario, the fleet-size text, the planner, the
//! policy, whether a plan is being computed, the last planning run, the status line, the
//! size of the last export); everything shown about a run is derived from it by memos,
//! and the one effect draws the canvas.

use std::rc::Rc;
use std::time::Duration;

use leptos::ev;
use leptos::html;
use leptos::prelude::*;
use leptos::task::spawn_local;
use sward_core::geojson_export::export_string;
use sward_core::style::uav_colour;
use sward_core::{evaluate, Evaluation, Instance};

use crate::canvas::{draw_map, MapScene, MAP_SIZE_CSS_PX};
use crate::download::{download_text, GEOJSON_MEDIA_TYPE};
use crate::format::{duration, grouped, percent};
use crate::planning::{
    parse_fleet_size, plan_fleet, planner_entries, PlannedRun, FALLBACK_PLANNER, MAX_FLEET_SIZE,
    MIN_FLEET_SIZE,
};
use crate::policy::{self, failure_message, PolicyPhase, PolicyState};

/// The scenario the page opens with.
const DEMO_SCENARIO: &str = include_str!("../assets/demo.sward.json");

/// The one-line message under the buttons.
#[derive(Debug, Clone, PartialEq)]
struct StatusLine {
    text: String,
    is_error: bool,
}

impl StatusLine {
    fn info(text: impl Into<String>) -> Self {
        StatusLine {
            text: one_line(text.into()),
            is_error: false,
        }
    }

    fn error(text: impl Into<String>) -> Self {
        StatusLine {
            text: one_line(text.into()),
            is_error: true,
        }
    }
}

/// Collapses line breaks so every message fits the status line.
fn one_line(text: String) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Milliseconds from the page's high-resolution clock (0 where there is none).
fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|window| window.performance())
        .map_or(0.0, |performance| performance.now())
}

/// The browser's device pixel ratio (1 where there is no window).
fn device_pixel_ratio() -> f64 {
    web_sys::window().map_or(1.0, |window| window.device_pixel_ratio())
}

/// The whole page.
#[component]
pub fn App() -> impl IntoView {
    let loaded = Instance::from_json(DEMO_SCENARIO)
        .map(|loaded| loaded.instance)
        .map_err(|error| format!("The demo scenario does not load: {error}"));
    let initial_status = match &loaded {
        Ok(instance) => StatusLine::info(format!("Loaded {}. Press Plan.", instance.name)),
        Err(error) => StatusLine::error(error.clone()),
    };
    let initial_fleet_size = loaded.as_ref().map_or(MIN_FLEET_SIZE, |instance| {
        instance.fleet.uavs.clamp(MIN_FLEET_SIZE, MAX_FLEET_SIZE)
    });

    let scenario = RwSignal::new(loaded.ok());
    let fleet_text = RwSignal::new(initial_fleet_size.to_string());
    let planner = RwSignal::new(
        planner_entries()
            .next()
            .map_or("greedy", |entry| entry.name)
            .to_string(),
    );
    // Local: the policy is shared by `Rc` and never leaves the page's thread.
    let policy = RwSignal::new_local(PolicyState::Loading);
    let planning = RwSignal::new(false);
    let last_run = RwSignal::new(None::<PlannedRun>);
    let status = RwSignal::new(initial_status);
    let exported_bytes = RwSignal::new(None::<usize>);

    // The policy downloads while the page is already usable with the core's planners.
    spawn_local(async move {
        let started_ms = now_ms();
        let outcome = policy::load().await;
        let took_ms = now_ms() - started_ms;
        match outcome {
            Ok(loaded) => {
                leptos::logging::log!("sward: learned policy loaded in {took_ms:.0} ms");
                policy.set(PolicyState::Loaded(Rc::new(loaded)));
            }
            Err(reason) => {
                leptos::logging::warn!("sward: learned policy not loaded: {reason}");
                status.set(StatusLine::error(failure_message(&reason)));
                policy.set(PolicyState::Failed(reason));
            }
        }
    });

    let policy_phase = Memo::new(move |_| policy.with(PolicyState::phase));
    let policy_failure =
        Memo::new(move |_| policy.with(|state| state.failure().map(str::to_string)));
    let fleet_size = Memo::new(move |_| fleet_text.with(|text| parse_fleet_size(text)));
    let plan_report: Memo<Option<PlanReport>> =
        Memo::new(move |_| last_run.with(|run| run.as_ref().map(PlanReport::of)));
    let has_plan = Memo::new(move |_| last_run.with(Option::is_some));

    let forget_plan = move || {
        last_run.set(None);
        exported_bytes.set(None);
    };

    // Adopts the fleet-size text when it differs from the last one seen: the old plan is
    // then stale and goes. `input`, `change` and the Plan button all call it, so a value
    // set without an `input` event (autofill, WebDriver's clear) is not missed.
    let fleet_input = NodeRef::<html::Input>::new();
    let adopt_fleet_text = move |text: String| {
        if fleet_text.with_untracked(|current| *current == text) {
            return;
        }
        fleet_text.set(text);
        forget_plan();
        status.set(match fleet_size.get_untracked() {
            Ok(1) => StatusLine::info("Fleet of 1 UAV. Press Plan."),
            Ok(size) => StatusLine::info(format!("Fleet of {size} UAVs. Press Plan.")),
            Err(error) => StatusLine::error(error),
        });
    };
    let on_fleet_edit = move |event: ev::Event| adopt_fleet_text(event_target_value(&event));

    let on_planner_change = move |event: ev::Event| {
        let chosen = event_target_value(&event);
        status.set(StatusLine::info(format!("Planner {chosen}. Press Plan.")));
        planner.set(chosen);
        forget_plan();
    };

    // Plans with what was chosen when Plan was pressed.
    let run_plan = move |requested: String, size: Result<usize, String>| {
        let outcome = scenario.with_untracked(|scenario| {
            let scenario = scenario.as_ref().ok_or("No scenario is loaded")?;
            policy.with_untracked(|policy| {
                plan_fleet(scenario, size?, &requested, policy.access(), &now_ms)
            })
        });
        exported_bytes.set(None);
        planning.set(false);
        match outcome {
            Ok(run) => {
                status.set(StatusLine::info(run.summary()));
                last_run.set(Some(run));
            }
            Err(error) => {
                last_run.set(None);
                status.set(StatusLine::error(error));
            }
        }
    };

    let on_plan = move |_: ev::MouseEvent| {
        if planning.get_untracked() {
            return;
        }
        if let Some(input) = fleet_input.get_untracked() {
            adopt_fleet_text(input.value());
        }
        let (requested, size) = (planner.get_untracked(), fleet_size.get_untracked());
        planning.set(true);
        status.set(StatusLine::info(format!("Planning with {requested}…")));
        // Planning holds the page's thread (a learned planner for seconds): let the
        // browser paint the line above first. The frame callback runs before that paint,
        // the timeout after it.
        request_animation_frame(move || {
            set_timeout(move || run_plan(requested, size), Duration::ZERO);
        });
    };

    let on_export = move |_: ev::MouseEvent| {
        let outcome = last_run.with_untracked(|run| {
            let run = run
                .as_ref()
                .ok_or("Plan first: there is nothing to export yet")?;
            let text = export_string(&run.instance, &run.plan, None)
                .map_err(|error| format!("Export failed: {error}"))?;
            let file_name = run.export_file_name();
            download_text(&file_name, &text, GEOJSON_MEDIA_TYPE)?;
            Ok::<_, String>((run.summary(), file_name, text.len()))
        });
        match outcome {
            Ok((summary, file_name, bytes)) => {
                exported_bytes.set(Some(bytes));
                status.set(StatusLine::info(format!(
                    "{summary} · saved {file_name} ({} bytes)",
                    grouped(bytes as f64, 0)
                )));
            }
            Err(error) => status.set(StatusLine::error(error)),
        }
    };

    view! {
        <header class="app-header">
            <h1>"Sward — aerial seeding planner"</h1>
            <p class="tagline">"Plan UAV seeding routes over degraded grassland, in your browser."</p>
        </header>
        <main class="workspace">
            <aside class="panel">
                <ScenarioSummary scenario=scenario />
                <section class="controls" aria-label="Planning">
                    <h2>"Plan"</h2>
                    <label for="uav-count">"Fleet size (UAVs)"</label>
                    <input
                        id="uav-count"
                        type="number"
                        min=MIN_FLEET_SIZE
                        max=MAX_FLEET_SIZE
                        step="1"
                        inputmode="numeric"
                        value=initial_fleet_size
                        node_ref=fleet_input
                        on:input=on_fleet_edit
                        on:change=on_fleet_edit
                    />
                    <label for="planner">"Planner"</label>
                    <select id="planner" on:change=on_planner_change>
                        {planner_entries()
                            .map(|entry| {
                                let name = entry.name;
                                let selected = planner.with_untracked(|chosen| chosen == name);
                                // A learned planner cannot be chosen until its policy is in.
                                let waiting = move || {
                                    entry.learned && policy_phase.get() == PolicyPhase::Loading
                                };
                                let label = move || {
                                    policy_phase.get().planner_label(name, entry.learned)
                                };
                                view! {
                                    <option
                                        id=format!("planner-{name}")
                                        value=name
                                        title=entry.about
                                        selected=selected
                                        disabled=waiting
                                        data-learned=entry.learned.to_string()
                                    >
                                        {label}
                                    </option>
                                }
                            })
                            .collect_view()}
                    </select>
                    <p class="planner-about">
                        {move || planner.with(|chosen| {
                            let entry = planner_entries().find(|entry| entry.name == chosen)?;
                            let failure = policy_failure.get().filter(|_| entry.learned);
                            Some(match failure {
                                Some(reason) => format!(
                                    "{} — unavailable here ({reason}): {FALLBACK_PLANNER} plans instead",
                                    entry.about
                                ),
                                None => entry.about.to_string(),
                            })
                        })}
                    </p>
                    <div class="buttons">
                        <button
                            id="plan-button"
                            class="primary"
                            type="button"
                            disabled=move || planning.get()
                            on:click=on_plan
                        >
                            "Plan"
                        </button>
                        <button
                            id="export-button"
                            type="button"
                            disabled=move || !has_plan.get()
                            data-exported-bytes=move || exported_bytes.get().map(|bytes| bytes.to_string())
                            on:click=on_export
                        >
                            "Export GeoJSON"
                        </button>
                    </div>
                    <p
                        id="status"
                        class="status"
                        class:error=move || status.with(|line| line.is_error)
                        role="status"
                        aria-live="polite"
                        data-policy=move || policy_phase.get().data_value()
                        title=move || status.with(|line| line.text.clone())
                    >
                        {move || status.with(|line| line.text.clone())}
                    </p>
                </section>
            </aside>
            <section class="map-panel" aria-label="Map">
                <MapCanvas scenario=scenario last_run=last_run status=status />
            </section>
        </main>
        <section class="results" aria-label="Plan metrics">
            {move || match plan_report.get() {
                Some(report) => view! { <MetricsTable report=report /> }.into_any(),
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

/// Name, size and fleet of the loaded scenario.
#[component]
fn ScenarioSummary(scenario: RwSignal<Option<Instance>>) -> impl IntoView {
    let facts = move || {
        scenario.with(|scenario| {
            scenario.as_ref().map(|instance| {
                let eligible = instance.regions.iter().filter(|r| r.is_eligible()).count();
                let circles: u64 = instance
                    .regions
                    .iter()
                    .filter(|r| r.is_eligible())
                    .map(|r| u64::from(r.circles))
                    .sum();
                view! {
                    <dl class="facts">
                        <dt>"Name"</dt>
                        <dd>{instance.name.clone()}</dd>
                        <dt>"Regions"</dt>
                        <dd>
                            {format!("{} ({eligible} restorable)", instance.regions.len())}
                        </dd>
                        <dt>"Circles on offer"</dt>
                        <dd>{grouped(circles as f64, 0)}</dd>
                        <dt>"Battery per UAV"</dt>
                        <dd>{format!("{} J", grouped(instance.fleet.energy_j, 0))}</dd>
                        <dt>"Hopper per UAV"</dt>
                        <dd>{format!("{} kg", grouped(instance.fleet.payload_kg, 1))}</dd>
                    </dl>
                }
            })
        })
    };
    view! {
        <section class="scenario" aria-label="Scenario">
            <h2>"Scenario"</h2>
            {facts}
        </section>
    }
}

/// The map. Its one effect redraws the canvas whenever the scenario, the plan or the
/// pixel ratio changes, and records the number of routes drawn in `data-routes-drawn`.
#[component]
fn MapCanvas(
    scenario: RwSignal<Option<Instance>>,
    last_run: RwSignal<Option<PlannedRun>>,
    status: RwSignal<StatusLine>,
) -> impl IntoView {
    let canvas_ref = NodeRef::<html::Canvas>::new();
    let pixel_ratio = RwSignal::new(device_pixel_ratio());
    // Zooming and moving between screens change the pixel ratio and fire `resize`.
    let resize_listener =
        window_event_listener(ev::resize, move |_| pixel_ratio.set(device_pixel_ratio()));
    on_cleanup(move || resize_listener.remove());

    Effect::new(move |_| {
        let Some(canvas) = canvas_ref.get() else {
            return;
        };
        let ratio = pixel_ratio.get();
        let drawn = scenario.with(|scenario| {
            last_run.with(|run| {
                // The planned copy has the same regions and the fleet that flew.
                let instance = run
                    .as_ref()
                    .map(|run| &run.instance)
                    .or(scenario.as_ref())?;
                let scene = MapScene {
                    instance,
                    solution: run.as_ref().map(|run| &run.solution),
                };
                Some(draw_map(&canvas, scene, ratio))
            })
        });
        let routes_drawn = match drawn {
            Some(Ok(routes)) => routes,
            Some(Err(error)) => {
                // Report the failure; the canvas stays as it is.
                status.set(StatusLine::error(format!("Cannot draw the map: {error}")));
                0
            }
            None => 0,
        };
        // Setting an attribute on a live element does not fail.
        let _ = canvas.set_attribute("data-routes-drawn", &routes_drawn.to_string());
    });

    let css_width = format!("width: {MAP_SIZE_CSS_PX}px;");
    view! {
        <canvas
            id="map"
            node_ref=canvas_ref
            width=MAP_SIZE_CSS_PX
            height=MAP_SIZE_CSS_PX
            style=css_width
            data-routes-drawn="0"
            role="img"
            aria-label="Map of the regions, the depot, the landing site and the planned routes"
        ></canvas>
    }
}

/// What the metrics table shows about a planning run.
#[derive(Debug, Clone, PartialEq)]
struct PlanReport {
    caption: String,
    evaluation: Evaluation,
    restorable_regions: usize,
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
            evaluation: evaluate(&run.instance, &run.plan),
            restorable_regions: run
                .instance
                .regions
                .iter()
                .filter(|r| r.is_eligible())
                .count(),
        }
    }
}

/// Totals of a plan and one row per UAV.
#[component]
fn MetricsTable(report: PlanReport) -> impl IntoView {
    let PlanReport {
        caption,
        evaluation,
        restorable_regions,
    } = report;
    let metrics = evaluation.metrics;
    let share = |part: f64, whole: f64| {
        if whole > 0.0 {
            percent(part / whole)
        } else {
            percent(0.0)
        }
    };
    let constraints = match evaluation.violations.split_first() {
        None => "all met".to_string(),
        Some((first, [])) => format!("1 violated: {first}"),
        Some((first, rest)) => format!("{} violated, first: {first}", rest.len() + 1),
    };
    let totals = vec![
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
            format!(
                "{} m² ({:.2} ha)",
                grouped(metrics.area_m2, 0),
                metrics.area_m2 / 10_000.0
            ),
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
        ("Constraints", evaluation.feasible.to_string(), constraints),
    ];
    let uav_rows = metrics
        .uavs
        .iter()
        .enumerate()
        .map(|(uav, used)| {
            let colour = uav_colour(uav);
            view! {
                <tr class="uav-row" data-uav=uav class:idle=used.stops == 0>
                    <th scope="row">
                        <span class="swatch" style=format!("background: {colour};")></span>
                        {format!("UAV {uav}")}
                    </th>
                    <td>{used.stops}</td>
                    <td>{grouped(used.circles as f64, 0)}</td>
                    <td>{grouped(used.energy_j, 0)}</td>
                    <td>{grouped(used.energy_left_j, 0)}</td>
                    <td>{format!("{:.2}", used.payload_kg)}</td>
                    <td>{grouped(used.length_m, 0)}</td>
                    <td>{duration(used.mission_s)}</td>
                </tr>
            }
        })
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
                    <th scope="col">"Energy used (J)"</th>
                    <th scope="col">"Energy left (J)"</th>
                    <th scope="col">"Payload (kg)"</th>
                    <th scope="col">"Length (m)"</th>
                    <th scope="col">"Mission time"</th>
                </tr>
                {uav_rows}
            </tbody>
        </table>
    }
}
