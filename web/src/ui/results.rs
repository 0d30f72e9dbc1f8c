//! The results of the last plan beyond the metrics table: the mission animation's bar
//! (Play/Pause, speed, the timeline slider and clock) that moves the UAV markers on the
//! map, the energy and payload plots at the animation's time, and the regions no route
//! serves with why.
//!
//! The playback clock is state ([`Workbench::playback`]), written by the bar's handlers
//! and by the animation frames, which run only while playing; the timelines and the
//! unserved list are read from the last run; the plots' effect only paints.

use leptos::ev;
use leptos::html;
use leptos::prelude::*;
use wasm_bindgen::JsCast;

use crate::state::mission::{clock_label, markers_at, phase_label, speed_label, Playback, SPEEDS};
use crate::state::planning::timelines_of;
use crate::ui::plot_canvas::{draw_energy, draw_payload};
use crate::ui::workbench::{StatusLine, Workbench};
use sward_worker::browser::now_ms;

/// The plots' size, in canvas pixels.
const PLOT_WIDTH: u32 = 560;
const PLOT_HEIGHT: u32 = 220;

/// Moves the clock on from animation frame to animation frame while it plays and a plan
/// exists; `looping` says a frame is pending, so that one loop runs at a time.
fn run_frames(wb: Workbench, looping: StoredValue<bool>, last_ms: f64) {
    request_animation_frame(move || {
        let now = now_ms();
        let has_plan = wb.last_run.with_untracked(Option::is_some);
        if !has_plan {
            wb.playback.update(|playback| playback.pause());
        } else {
            wb.playback
                .maybe_update(|playback| playback.advance(now - last_ms));
        }
        if has_plan && wb.playback.with_untracked(|playback| playback.playing) {
            run_frames(wb, looping, now);
        } else {
            looping.set_value(false);
        }
    });
}

/// Starts the animation frames unless they already run.
fn start_frames(wb: Workbench, looping: StoredValue<bool>) {
    if !looping.get_value() {
        looping.set_value(true);
        run_frames(wb, looping, now_ms());
    }
}

/// The new plan's mission end for the clock: called by the handler that stores a plan,
/// so the time shown stays where the new mission still reaches.
pub fn follow_new_plan(wb: Workbench) {
    let end_s = wb
        .last_run
        .with_untracked(|run| Playback::for_timelines(timelines_of(run)).end_s);
    wb.playback.update(|playback| playback.set_end(end_s));
}

/// Play/Pause, speed, the timeline slider and the mission clock.
#[component]
pub fn PlaybackBar(wb: Workbench) -> impl IntoView {
    let looping = StoredValue::new(false);
    let has_plan = Memo::new(move |_| wb.last_run.with(Option::is_some));
    let playing = Memo::new(move |_| has_plan.get() && wb.playback.with(|p| p.playing));
    let t_s = Memo::new(move |_| wb.playback.with(|p| p.t_s));
    let end_s = Memo::new(move |_| wb.playback.with(|p| p.end_s));

    let on_play = move |_: ev::MouseEvent| {
        wb.playback.update(|playback| playback.toggle());
        if wb.playback.with_untracked(|playback| playback.playing) {
            start_frames(wb, looping);
        }
    };
    let on_speed = move |event: ev::Event| {
        if let Ok(speed) = event_target_value(&event).parse::<f64>() {
            wb.playback.update(|playback| playback.set_speed(speed));
        }
    };
    // Scrubbing keeps playing from the new time, as a video player does.
    let on_scrub = move |event: ev::Event| {
        if let Ok(t) = event_target_value(&event).parse::<f64>() {
            wb.playback.update(|playback| playback.scrub(t));
        }
    };
    // With the focus on the bar's button: space plays or pauses, + and - change speed.
    let on_key = move |event: ev::KeyboardEvent| {
        let on_button = event
            .target()
            .and_then(|target| target.dyn_into::<web_sys::HtmlButtonElement>().ok())
            .is_some();
        if !on_button || !has_plan.get_untracked() {
            return;
        }
        match event.key().as_str() {
            "+" => wb.playback.update(|playback| playback.faster()),
            "-" => wb.playback.update(|playback| playback.slower()),
            _ => {}
        }
    };

    view! {
        <div class="playback" role="group" aria-label="Mission playback" on:keydown=on_key>
            <button
                id="play-button"
                type="button"
                disabled=move || !has_plan.get()
                aria-pressed=move || playing.get().to_string()
                data-playing=move || playing.get().to_string()
                on:click=on_play
            >
                {move || if playing.get() { "Pause" } else { "Play" }}
            </button>
            <label for="speed">"Speed"</label>
            <select id="speed" disabled=move || !has_plan.get() on:change=on_speed>
                {SPEEDS
                    .iter()
                    .map(|&speed| {
                        view! {
                            <option
                                value=speed.to_string()
                                selected=move || wb.playback.with(|p| p.speed == speed)
                            >
                                {speed_label(speed)}
                            </option>
                        }
                    })
                    .collect_view()}
            </select>
            <input
                id="timeline"
                type="range"
                aria-label="Mission time"
                min="0"
                step="any"
                max=move || end_s.get().to_string()
                data-progress=move || format!("{:.3}", wb.playback.with(|p| p.progress()))
                disabled=move || !has_plan.get()
                prop:value=move || t_s.get().to_string()
                on:input=on_scrub
            />
            <output id="clock" for="timeline">
                {move || wb.playback.with(clock_label)}
            </output>
        </div>
    }
}

/// The energy and payload plots at the animation's time, and the unserved regions.
#[component]
pub fn MissionResults(wb: Workbench) -> impl IntoView {
    let energy_ref = NodeRef::<html::Canvas>::new();
    let payload_ref = NodeRef::<html::Canvas>::new();
    let unserved = Memo::new(move |_| {
        wb.last_run.with(|run| {
            run.as_ref().map_or_else(Vec::new, |run| {
                run.unserved
                    .iter()
                    .map(|&(site, reason)| {
                        let id = run
                            .instance
                            .regions
                            .get(site)
                            .map_or_else(|| format!("#{site}"), |region| region.id.clone());
                        (id, reason.describe(&run.instance))
                    })
                    .collect::<Vec<_>>()
            })
        })
    });

    // The plots are drawn in the next animation frame, once per frame however often the
    // clock or the plan changed: a new plan's results then come in two short tasks (the
    // page's update, then the plots), not one long one.
    let frame_pending = StoredValue::new(false);
    Effect::new(move |_| {
        wb.playback.with(|p| p.t_s);
        wb.last_run.track();
        if energy_ref.get().is_none() || payload_ref.get().is_none() || frame_pending.get_value() {
            return;
        }
        frame_pending.set_value(true);
        request_animation_frame(move || {
            frame_pending.try_set_value(false);
            let canvases = (
                energy_ref.try_get_untracked().flatten(),
                payload_ref.try_get_untracked().flatten(),
            );
            let (Some(energy), Some(payload)) = canvases else {
                return;
            };
            let t_s = wb.playback.try_with_untracked(|p| p.t_s).unwrap_or(0.0);
            let drawn = wb.last_run.try_with_untracked(|run| {
                let timelines = timelines_of(run);
                draw_energy(&energy, timelines, t_s)?;
                draw_payload(&payload, timelines, t_s)
            });
            if let Some(Err(error)) = drawn {
                wb.say(StatusLine::error(format!("Cannot draw the plots: {error}")));
            }
        });
    });

    view! {
        <div class="mission-results">
            <div class="plots">
                <canvas
                    id="energy-plot"
                    node_ref=energy_ref
                    width=PLOT_WIDTH
                    height=PLOT_HEIGHT
                    role="img"
                    aria-label="Energy left per UAV over the mission"
                ></canvas>
                <canvas
                    id="payload-plot"
                    node_ref=payload_ref
                    width=PLOT_WIDTH
                    height=PLOT_HEIGHT
                    role="img"
                    aria-label="Seed on board per UAV over the mission"
                ></canvas>
            </div>
            <ul id="uav-status" class="uav-status">
                {move || {
                    let t_s = wb.playback.with(|p| p.t_s);
                    wb.last_run.with(|run| {
                        let markers = markers_at(timelines_of(run), t_s);
                        run.as_ref().map(|run| {
                            markers
                                .into_iter()
                                .map(|marker| {
                                    let text = format!(
                                        "UAV {}: {}, battery {:.0} %, hopper {:.0} %",
                                        marker.uav,
                                        phase_label(marker.phase, &run.instance),
                                        marker.battery * 100.0,
                                        marker.payload * 100.0
                                    );
                                    let swatch = format!("background: {};", marker.colour);
                                    view! {
                                        <li data-uav=marker.uav class:overdrawn=marker.overdrawn>
                                            <span class="swatch" style=swatch></span>
                                            {text}
                                        </li>
                                    }
                                })
                                .collect_view()
                        })
                    })
                }}
            </ul>
            <h3>"Unserved regions"</h3>
            <ul id="unserved" data-count=move || unserved.with(Vec::len).to_string()>
                {move || {
                    unserved
                        .get()
                        .into_iter()
                        .map(|(id, why)| view! { <li data-region=id.clone()>{format!("{id} — {why}")}</li> })
                        .collect_view()
                }}
            </ul>
        </div>
    }
}
