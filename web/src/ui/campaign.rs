//! The campaign panel: what a campaign came to (sorties, circles, makespan, and how near
//! the bounds it is), one tab per sortie that shows it on the map, in the animation, the
//! plots, the metrics and the exports, the campaign's `sward-campaign/1` download, and
//! every sortie's missions in one zip.

use leptos::ev;
use leptos::prelude::*;

use crate::state::files::INSTANCE_MEDIA_TYPE as JSON_MEDIA_TYPE;
use crate::state::missions::campaign_missions_zip;
use crate::state::planning::CampaignRun;
use crate::ui::download::{download_text, save_missions};
use crate::ui::results::follow_new_plan;
use crate::ui::workbench::{StatusLine, Workbench};

/// The campaign shown: its summary, its bounds, a tab per sortie and its exports; the
/// missions come in `missions_format`, the format chosen under Files.
#[component]
pub fn CampaignPanel(wb: Workbench, missions_format: RwSignal<String>) -> impl IntoView {
    let summary = Memo::new(move |_| {
        wb.campaign
            .with(|c| c.as_ref().map(|c| (c.summary(), c.bounds_line())))
    });
    let tabs = Memo::new(move |_| {
        wb.campaign
            .with(|c| c.as_ref().map(CampaignRun::tabs).unwrap_or_default())
    });
    let figures = Memo::new(move |_| {
        wb.campaign.with(|c| {
            c.as_ref().map(|c| {
                (
                    c.metrics.sorties,
                    c.metrics.circles,
                    c.metrics.eligible_circles,
                    c.metrics.makespan_s,
                    c.feasible,
                )
            })
        })
    });
    let exported_bytes = RwSignal::new(None::<usize>);
    let on_export = move |_: ev::MouseEvent| {
        let file = wb
            .campaign
            .with_untracked(|c| c.as_ref().map(|c| (c.file_name(), c.campaign.to_json())));
        let Some((name, text)) = file else {
            return;
        };
        match download_text(&name, &text, JSON_MEDIA_TYPE) {
            Ok(()) => {
                exported_bytes.set(Some(text.len()));
                wb.say(StatusLine::info(format!(
                    "Saved {name} ({} bytes): the campaign, sortie by sortie (sward-campaign/1; `sward eval` checks it)",
                    text.len()
                )));
            }
            Err(error) => wb.say(StatusLine::error(error)),
        }
    };
    let missions_bytes = RwSignal::new(None::<usize>);
    let on_missions = move |_: ev::MouseEvent| {
        let origin = wb.doc.with_untracked(|doc| doc.origin);
        let format = missions_format.get_untracked();
        let zipped = wb.campaign.with_untracked(|c| {
            c.as_ref()
                .ok_or_else(|| "Plan a campaign first".to_string())
                .and_then(|c| campaign_missions_zip(c, origin, &format))
        });
        save_missions(wb, zipped, missions_bytes);
    };
    view! {
        <section
            id="campaign"
            class="campaign"
            aria-label="Campaign"
            data-sorties=move || figures.get().map(|f| f.0.to_string())
            data-circles=move || figures.get().map(|f| f.1.to_string())
            data-eligible=move || figures.get().map(|f| f.2.to_string())
            data-makespan-s=move || figures.get().map(|f| format!("{:.3}", f.3))
            data-feasible=move || figures.get().map(|f| f.4.to_string())
        >
            <h2>"Campaign"</h2>
            <p id="campaign-summary">{move || summary.get().map(|s| s.0)}</p>
            <p class="hint">{move || summary.get().map(|s| s.1)}</p>
            <div class="sortie-tabs" role="tablist" aria-label="Sorties">
                {move || {
                    tabs.get()
                        .into_iter()
                        .map(|tab| {
                            let index = tab.index;
                            view! {
                                <button
                                    id=format!("sortie-{}", index + 1)
                                    type="button"
                                    role="tab"
                                    aria-selected=tab.selected.to_string()
                                    class:selected=tab.selected
                                    title=tab.detail.clone()
                                    data-objective=format!("{:.6}", tab.objective)
                                    data-circles=tab.circles.to_string()
                                    on:click=move |_| {
                                        wb.select_sortie(index);
                                        follow_new_plan(wb);
                                        let line = wb
                                            .last_run
                                            .with_untracked(|run| run.as_ref().map(|run| run.summary()));
                                        if let Some(line) = line {
                                            wb.say(StatusLine::info(line));
                                        }
                                    }
                                >
                                    {tab.label.clone()}
                                    <small>{tab.detail.clone()}</small>
                                </button>
                            }
                        })
                        .collect_view()
                }}
            </div>
            <button
                id="campaign-export"
                type="button"
                title="The whole campaign as a sward-campaign/1 file (docs/FIELD.md)"
                data-campaign-bytes=move || exported_bytes.get().map(|b| b.to_string())
                on:click=on_export
            >
                "Export campaign"
            </button>
            " "
            <button
                id="campaign-missions"
                type="button"
                title="Every sortie's missions in the format chosen under Files, a folder a sortie, in one zip"
                data-missions-bytes=move || missions_bytes.get().map(|b| b.to_string())
                on:click=on_missions
            >
                "Download every sortie's missions"
            </button>
        </section>
    }
}
