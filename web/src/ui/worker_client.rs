//! The page's side of the planning worker ([`sward_worker`]): starts it, sends it plan
//! requests, follows their progress, shows what comes back while it still fits the
//! document, cancels by ending the worker (and starting a fresh one), and re-plans on its
//! own after an edit when the last plan was quick. Where the worker cannot start, the
//! core's planners run on the page's thread instead, and the page says so.
//!
//! [`Requests`] is the bookkeeping (at most one request in flight, the newest automatic
//! one queued behind it), pure so it is unit-tested natively; [`PlanWorker`] wires it to
//! the browser's `Worker` and the [`Workbench`].

use std::time::Duration;

use leptos::prelude::*;
use sward_core::planner::Solution;
use sward_core::Instance;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::JsCast;
use web_sys::{ErrorEvent, Event, MessageEvent, Worker};

use crate::state::planning::{
    fleet_instance, plan_campaign_here, plan_here, time_limit_for, CampaignRun, PlannedRun,
    AUTO_REPLAN_LIMIT_S, DEFAULT_PROVE_FOR_S, DEFAULT_THINK_FOR_S,
};
use crate::state::policy::{failure_message, PolicyPhase, PolicyState};
use crate::ui::results::follow_new_plan;
use crate::ui::workbench::{plans_alike, StatusLine, Workbench};
use sward_worker::browser::now_ms;
use sward_worker::protocol::{decode, encode, FromWorker, ToWorker};
use sward_worker::solve::Proved;

/// The worker's script: Trunk's loader for the `sward-worker` binary, beside the page.
pub const WORKER_URL: &str = "sward-worker_loader.js";

/// An edit re-plans on its own when the last plan took at most this long: the new plan
/// then follows the edit about as fast as the map redraws it. A searching planner's
/// re-plan thinks for no longer than this, so it always counts as quick.
pub const AUTO_REPLAN_LIMIT_MS: f64 = AUTO_REPLAN_LIMIT_S * 1e3;

/// What a request asks of the worker.
#[derive(Debug, Clone, PartialEq)]
pub enum Task {
    /// A plan with the planner requested.
    Plan,
    /// A campaign of sorties with the planner requested, `turnaround_s` apart ("Plan
    /// campaign").
    Campaign { turnaround_s: f64 },
    /// The column-generation bound of the plan shown, seeded with its routes ("Prove
    /// bound").
    ProveBound(Solution),
}

/// One request to the worker: the planner chosen (for a bound, the planner of the plan
/// shown), the instance as planned (fleet included) and the task.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub requested: String,
    pub instance: Instance,
    /// Sent by an edit rather than by the Plan button.
    pub automatic: bool,
    /// How long a searching planner may search ("think for"), or the bound may be
    /// proved; `None`: the planner's own budget.
    pub time_limit_s: Option<f64>,
    pub task: Task,
}

impl Job {
    /// What the worker does for this job, for the status line: "Planning with best".
    pub fn doing(&self) -> String {
        match self.task {
            Task::Plan => format!("Planning with {}", self.requested),
            Task::Campaign { .. } => format!("Planning a campaign with {}", self.requested),
            Task::ProveBound(_) => format!("Proving the bound of the {} plan", self.requested),
        }
    }

    /// The button that asks for this job again.
    pub fn button(&self) -> &'static str {
        match self.task {
            Task::Plan => "Plan",
            Task::Campaign { .. } => "Plan campaign",
            Task::ProveBound(_) => "Prove bound",
        }
    }
}

/// The request the worker is working on.
#[derive(Debug, Clone, PartialEq)]
pub struct InFlight {
    pub id: u64,
    pub job: Job,
    /// How far the worker says it is, 0 to 1.
    pub done: f64,
}

/// The plan requests of the page: at most one in flight, and the newest automatic one
/// queued behind it (an older queued one is outdated by it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Requests {
    next_id: u64,
    in_flight: Option<InFlight>,
    queued: Option<Job>,
}

impl Requests {
    /// Takes `job`: returns the id to send it under now, or `None` where it waits behind
    /// the request in flight, or is that request or the queued one already.
    pub fn submit(&mut self, job: Job) -> Option<u64> {
        let same = |other: &Job| {
            other.requested == job.requested
                && other.instance == job.instance
                && other.time_limit_s == job.time_limit_s
                && other.task == job.task
        };
        if self.in_flight.as_ref().is_some_and(|f| same(&f.job))
            || self.queued.as_ref().is_some_and(same)
        {
            return None;
        }
        if self.in_flight.is_some() {
            self.queued = Some(job);
            return None;
        }
        Some(self.send(job))
    }

    fn send(&mut self, job: Job) -> u64 {
        self.next_id += 1;
        self.in_flight = Some(InFlight {
            id: self.next_id,
            job,
            done: 0.0,
        });
        self.next_id
    }

    /// Notes the worker's progress on `id`; whether it is the request in flight.
    pub fn progress(&mut self, id: u64, done: f64) -> bool {
        match &mut self.in_flight {
            Some(flight) if flight.id == id => {
                flight.done = done.clamp(flight.done, 1.0);
                true
            }
            _ => false,
        }
    }

    /// The worker answered `id`: the request it answered (unless that is not the one in
    /// flight, e.g. one cancelled), and the queued one now sent, with its id.
    pub fn finish(&mut self, id: u64) -> (Option<Job>, Option<(u64, Job)>) {
        if self.in_flight.as_ref().is_none_or(|flight| flight.id != id) {
            return (None, None);
        }
        let answered = self.in_flight.take().map(|flight| flight.job);
        let next = self.queued.take().map(|job| (self.send(job.clone()), job));
        (answered, next)
    }

    /// Drops everything: the request in flight is returned.
    pub fn cancel(&mut self) -> Option<InFlight> {
        self.queued = None;
        self.in_flight.take()
    }

    pub fn in_flight(&self) -> Option<&InFlight> {
        self.in_flight.as_ref()
    }
}

/// Whether an edit that left the document at `current` should re-plan on its own: it is
/// on, a plan was made before and was quick, and neither that plan nor a request fits
/// `current` already.
pub fn wants_replan(
    on: bool,
    last_ms: Option<f64>,
    current: &Instance,
    planned: Option<&Instance>,
) -> bool {
    on && last_ms.is_some_and(|ms| ms <= AUTO_REPLAN_LIMIT_MS)
        && planned.is_none_or(|planned| !plans_alike(current, planned))
}

/// Where the worker stands.
#[derive(Debug, Clone, PartialEq)]
pub enum WorkerHealth {
    /// Its script is loading.
    Starting,
    Running,
    /// It could not start: the page plans on its own thread, with the core's planners.
    Failed(String),
}

/// A started worker with its handlers (dropped with it).
struct Live {
    worker: Worker,
    _on_message: Closure<dyn Fn(MessageEvent)>,
    _on_error: Closure<dyn Fn(Event)>,
}

/// The page's planning, `Copy` so handlers can capture it whole.
#[derive(Clone, Copy)]
pub struct PlanWorker {
    wb: Workbench,
    live: StoredValue<Option<Live>, LocalStorage>,
    pub health: RwSignal<WorkerHealth>,
    pub policy: RwSignal<PolicyState>,
    pub requests: RwSignal<Requests>,
    /// Whether edits re-plan on their own (the "Re-plan on edit" box).
    pub auto_replan: RwSignal<bool>,
    /// How long the last plan took, for [`wants_replan`]; cleared with the planner choice.
    pub last_ms: StoredValue<Option<f64>>,
    /// How long the searching planners think when Plan is pressed, in seconds (0: their
    /// own budget): the "Think for" field.
    pub think_for_s: RwSignal<f64>,
    /// How long "Prove bound" runs the column generation, at most, in seconds: the
    /// "Prove for" field.
    pub prove_for_s: RwSignal<f64>,
    /// A plan on the page's thread is under way (where the worker could not start).
    pub planning_here: RwSignal<bool>,
    /// The time between two sorties of a campaign, in seconds: the "Turnaround" field.
    pub turnaround_s: RwSignal<f64>,
}

impl PlanWorker {
    /// Starts the worker for `wb`'s page.
    pub fn start(wb: Workbench) -> Self {
        let planning = PlanWorker {
            wb,
            live: StoredValue::new_local(None),
            health: RwSignal::new(WorkerHealth::Starting),
            policy: RwSignal::new(PolicyState::Loading),
            requests: RwSignal::new(Requests::default()),
            auto_replan: RwSignal::new(true),
            last_ms: StoredValue::new(None),
            think_for_s: RwSignal::new(DEFAULT_THINK_FOR_S),
            prove_for_s: RwSignal::new(DEFAULT_PROVE_FOR_S),
            planning_here: RwSignal::new(false),
            turnaround_s: RwSignal::new(sward_core::campaign::DEFAULT_TURNAROUND_S),
        };
        planning.spawn();
        planning
    }

    /// Whether a plan is being made.
    pub fn busy(&self) -> bool {
        self.requests.with(|r| r.in_flight().is_some()) || self.planning_here.get()
    }

    fn spawn(self) {
        self.health.set(WorkerHealth::Starting);
        self.policy.set(PolicyState::Loading);
        let worker = match Worker::new(WORKER_URL) {
            Ok(worker) => worker,
            Err(error) => {
                self.failed_to_start(sward_worker::browser::describe(&error));
                return;
            }
        };
        let on_message = Closure::<dyn Fn(MessageEvent)>::new(move |event: MessageEvent| {
            let text = event.data().as_string().unwrap_or_default();
            match decode::<FromWorker>(&text) {
                Ok(message) => self.receive(message),
                Err(error) => leptos::logging::warn!("sward: {error}"),
            }
        });
        let on_error = Closure::<dyn Fn(Event)>::new(move |event: Event| {
            let reason = event
                .dyn_ref::<ErrorEvent>()
                .map(|e| e.message())
                .filter(|message| !message.is_empty())
                .unwrap_or_else(|| format!("{WORKER_URL} did not load"));
            self.stopped(reason);
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        self.live.set_value(Some(Live {
            worker,
            _on_message: on_message,
            _on_error: on_error,
        }));
    }

    /// Ends the worker (its plan with it) and starts a fresh one, which loads the policy
    /// again.
    fn restart(self) {
        if let Some(live) = self.live.try_update_value(Option::take).flatten() {
            live.worker.terminate();
        }
        self.spawn();
    }

    fn failed_to_start(self, reason: String) {
        leptos::logging::warn!("sward: the planning worker did not start: {reason}");
        self.live.set_value(None);
        self.health.set(WorkerHealth::Failed(reason.clone()));
        self.policy.set(PolicyState::Failed(format!(
            "the planning worker did not start: {reason}"
        )));
        self.wb.say(StatusLine::error(format!(
            "The planning worker did not start ({reason}): plans are made on this page with the core's planners, and the page may pause while they run"
        )));
        // A plan or campaign it had is made here instead (a bound needs the worker).
        let flight = self.requests.try_update(Requests::cancel).flatten();
        let here = |flight: &InFlight| !matches!(flight.job.task, Task::ProveBound(_));
        if let Some(flight) = flight.filter(here) {
            self.plan_here(flight.job);
        }
    }

    /// The worker stopped with an error: before it ever ran, it cannot start; after, its
    /// plan is lost and a fresh worker takes over.
    fn stopped(self, reason: String) {
        if self.health.get_untracked() == WorkerHealth::Starting {
            self.failed_to_start(reason);
            return;
        }
        let flight = self.requests.try_update(Requests::cancel).flatten();
        leptos::logging::warn!("sward: the planning worker stopped: {reason}");
        if let Some(flight) = flight {
            self.wb.say(StatusLine::error(format!(
                "{} failed: the planning worker stopped ({reason}); press {} to try again",
                flight.job.doing(),
                flight.job.button()
            )));
        }
        self.restart();
    }

    fn receive(self, message: FromWorker) {
        match message {
            FromWorker::Started => self.health.set(WorkerHealth::Running),
            FromWorker::PolicyLoaded { took_ms } => {
                leptos::logging::log!("sward: learned policy loaded in {took_ms:.0} ms");
                self.policy.set(PolicyState::Loaded);
            }
            FromWorker::PolicyFailed { reason } => {
                leptos::logging::warn!("sward: learned policy not loaded: {reason}");
                self.wb.say(StatusLine::error(failure_message(&reason)));
                self.policy.set(PolicyState::Failed(reason));
            }
            FromWorker::Progress { id, done } => {
                let shown = self
                    .requests
                    .try_update(|r| r.progress(id, done))
                    .unwrap_or(false);
                if shown {
                    self.say_progress();
                }
            }
            FromWorker::Planned { id, solved } => self.settle(id, |job, queued| {
                self.planned(PlannedRun::new(job.instance.clone(), solved), &job, queued)
            }),
            FromWorker::Campaigned { id, solved } => self.settle(id, |job, queued| {
                self.campaigned(CampaignRun::new(job.instance.clone(), solved), &job, queued)
            }),
            FromWorker::Bounded { id, proved } => {
                self.settle(id, |job, _| self.bounded(&proved, &job))
            }
            FromWorker::Failed { id, error } => self.settle(id, |job, _| {
                if job.task == Task::Plan {
                    self.last_ms.set_value(None);
                }
                self.wb.say(StatusLine::error(error));
            }),
        }
    }

    /// The status line while planning: the planner and how far it is.
    fn say_progress(self) {
        let line = self.requests.with_untracked(|r| {
            r.in_flight().map(|flight| {
                if let Task::ProveBound(_) = flight.job.task {
                    return format!(
                        "{} by column generation… {:.0} % of {} s",
                        flight.job.doing(),
                        flight.done * 100.0,
                        flight.job.time_limit_s.unwrap_or(DEFAULT_PROVE_FOR_S)
                    );
                }
                let what = match (&flight.job.task, flight.job.automatic) {
                    (Task::Campaign { .. }, _) => "Planning a campaign",
                    (_, true) => "Re-planning",
                    (_, false) => "Planning",
                };
                let waiting = self.policy.with_untracked(PolicyState::phase)
                    == PolicyPhase::Loading
                    && sward_policy::planners::is_learned(&flight.job.requested);
                match waiting {
                    true => format!(
                        "{what} with {} once the learned policy has loaded…",
                        flight.job.requested
                    ),
                    false => format!(
                        "{what} with {}… {:.0} %",
                        flight.job.requested,
                        flight.done * 100.0
                    ),
                }
            })
        });
        if let Some(line) = line {
            self.wb.say(StatusLine::info(line));
        }
    }

    /// The worker answered `id`: `handle` takes the request it answered (unless that was
    /// cancelled), told whether another one is queued behind it, then the queued request
    /// goes out.
    fn settle(self, id: u64, handle: impl FnOnce(Job, bool)) {
        let Some((answered, next)) = self.requests.try_update(|r| r.finish(id)) else {
            return;
        };
        if let Some(job) = answered {
            handle(job, next.is_some());
        }
        if let Some((id, job)) = next {
            self.post(id, &job);
        }
    }

    /// `run`, planned for `job`, is shown if it still fits the document.
    fn planned(self, run: PlannedRun, job: &Job, queued: bool) {
        if self.fits_document(job) {
            self.show(run, job.time_limit_s.is_some());
        } else if !queued {
            self.wb.say(StatusLine::info(
                "The work changed while planning: press Plan for a plan that fits it.",
            ));
        }
    }

    /// `campaign`, planned for `job`, is shown if it still fits the document. Edits do not
    /// re-plan a campaign on their own: it takes many plans.
    fn campaigned(self, campaign: CampaignRun, job: &Job, queued: bool) {
        let fits = self.fits_document(job);
        if fits && campaign.sorties.is_empty() {
            self.wb.say(StatusLine::error(format!(
                "Cannot plan a campaign: {}",
                campaign.bounds_line()
            )));
        } else if fits {
            self.wb.say(StatusLine::info(campaign.summary()));
            self.wb.show_campaign(campaign);
            follow_new_plan(self.wb);
        } else if !queued {
            self.wb.say(StatusLine::info(
                "The work changed while planning: press Plan campaign for a campaign that fits it.",
            ));
        }
    }

    /// The bound `proved` for `job` goes into the plan shown, if that is still the plan it
    /// was proved for.
    fn bounded(self, proved: &Proved, job: &Job) {
        let shown = self.wb.last_run.with_untracked(|run| {
            run.as_ref()
                .filter(|run| {
                    run.instance == job.instance
                        && job.task == Task::ProveBound(run.solution.clone())
                })
                .cloned()
        });
        match shown {
            Some(run) => {
                let run = run.with_proved(proved);
                self.wb.say(StatusLine::info(run.proved_summary(proved)));
                self.wb.update_shown(run);
            }
            None => self.wb.say(StatusLine::info(
                "The plan changed while its bound was proved: press Prove bound for the plan shown.",
            )),
        }
    }

    /// Shows `run`; a `timed` one (a searching planner under "think for") counts as
    /// quick for [`wants_replan`], as its re-plans are capped at [`AUTO_REPLAN_LIMIT_MS`].
    fn show(self, run: PlannedRun, timed: bool) {
        let ms = if timed {
            run.planning_ms.min(AUTO_REPLAN_LIMIT_MS)
        } else {
            run.planning_ms
        };
        self.last_ms.set_value(Some(ms));
        self.wb.say(StatusLine::info(run.summary()));
        self.wb.show_run(run);
        follow_new_plan(self.wb);
    }

    /// Whether `job` was planned for the document as it is now.
    fn fits_document(self, job: &Job) -> bool {
        self.current_instance()
            .is_ok_and(|current| plans_alike(&current, &job.instance))
    }

    /// The document's instance as it is planned now.
    fn current_instance(self) -> Result<Instance, String> {
        let size = self.wb.doc.with_untracked(|doc| doc.fleet.uavs);
        self.wb
            .built
            .with_untracked(|built| fleet_instance(&built.instance, size))
    }

    /// Plans the document with `requested` (the Plan button, or an edit where
    /// `automatic`).
    pub fn plan(self, requested: String, automatic: bool) {
        let instance = match self.current_instance() {
            Ok(instance) => instance,
            Err(error) => {
                if !automatic {
                    self.wb.say(StatusLine::error(error));
                }
                return;
            }
        };
        let time_limit_s = time_limit_for(&requested, self.think_for_s.get_untracked(), automatic);
        let job = Job {
            requested,
            instance,
            automatic,
            time_limit_s,
            task: Task::Plan,
        };
        self.dispatch(job);
    }

    /// Sends a plan or campaign `job` to the worker, or plans it on this page where the
    /// worker could not start.
    fn dispatch(self, job: Job) {
        if matches!(self.health.get_untracked(), WorkerHealth::Failed(_)) {
            self.plan_here(job);
        } else {
            self.submit(job);
        }
    }

    /// Plans a campaign of the document with `requested` (the "Plan campaign" button):
    /// each sortie thinks for as long as a plan does.
    pub fn plan_campaign(self, requested: String) {
        let instance = match self.current_instance() {
            Ok(instance) => instance,
            Err(error) => {
                self.wb.say(StatusLine::error(error));
                return;
            }
        };
        // Edits while it runs (and after) wait for Plan: an automatic re-plan would replace
        // the campaign.
        self.last_ms.set_value(None);
        let job = Job {
            time_limit_s: time_limit_for(&requested, self.think_for_s.get_untracked(), false),
            requested,
            instance,
            automatic: false,
            task: Task::Campaign {
                turnaround_s: self.turnaround_s.get_untracked(),
            },
        };
        self.dispatch(job);
    }

    /// Proves the bound of the plan shown by column generation in the worker, for up to
    /// the "Prove for" field's seconds (the "Prove bound" button).
    pub fn prove_bound(self) {
        if let WorkerHealth::Failed(reason) = self.health.get_untracked() {
            self.wb.say(StatusLine::error(format!(
                "Cannot prove a bound: it needs the planning worker, which did not start ({reason})"
            )));
            return;
        }
        let job = self.wb.last_run.with_untracked(|run| {
            run.as_ref().map(|run| Job {
                requested: run.planner.clone(),
                instance: run.instance.clone(),
                automatic: false,
                time_limit_s: Some(self.prove_for_s.get_untracked()),
                task: Task::ProveBound(run.solution.clone()),
            })
        });
        match job {
            Some(job) => self.submit(job),
            None => self
                .wb
                .say(StatusLine::error("Cannot prove a bound: plan first")),
        }
    }

    fn submit(self, job: Job) {
        if let Some(id) = self
            .requests
            .try_update(|r| r.submit(job.clone()))
            .flatten()
        {
            self.post(id, &job);
        }
    }

    fn post(self, id: u64, job: &Job) {
        let instance = job.instance.to_json();
        let message = encode(&match &job.task {
            Task::Plan => ToWorker::Plan {
                id,
                instance,
                planner: job.requested.clone(),
                time_limit_s: job.time_limit_s,
            },
            Task::Campaign { turnaround_s } => ToWorker::Campaign {
                id,
                instance,
                planner: job.requested.clone(),
                time_limit_s: job.time_limit_s,
                turnaround_s: *turnaround_s,
            },
            Task::ProveBound(solution) => ToWorker::Bound {
                id,
                instance,
                solution: solution.clone(),
                time_limit_s: job.time_limit_s.unwrap_or(DEFAULT_PROVE_FOR_S),
            },
        });
        let sent = self.live.with_value(|live| {
            live.as_ref()
                .map(|live| live.worker.post_message(&message.into()).is_ok())
        });
        if sent == Some(true) {
            self.say_progress();
        } else {
            self.stopped("it takes no messages".to_string());
        }
    }

    /// Cancels the plan under way: the worker is ended and a fresh one started.
    pub fn cancel(self) {
        let flight = self.requests.try_update(Requests::cancel).flatten();
        let Some(flight) = flight else {
            return;
        };
        self.restart();
        self.wb.say(StatusLine::info(format!(
            "Cancelled {}; the work is unchanged.",
            flight.job.doing().to_lowercase()
        )));
    }

    /// Plans `job` on the page's thread, after the status line has been painted, with
    /// the planner's own budget ("think for" needs the worker's clock and progress).
    fn plan_here(self, job: Job) {
        if self.planning_here.get_untracked() {
            return;
        }
        self.planning_here.set(true);
        self.wb
            .say(StatusLine::info(format!("{} on this page…", job.doing())));
        // The frame callback runs before the paint, the timeout after it.
        request_animation_frame(move || {
            set_timeout(
                move || {
                    let size = job.instance.fleet.uavs;
                    let outcome = match job.task {
                        Task::Campaign { turnaround_s } => plan_campaign_here(
                            &job.instance,
                            size,
                            &job.requested,
                            turnaround_s,
                            &now_ms,
                        )
                        .map(|campaign| self.campaigned(campaign, &job, false)),
                        _ => plan_here(&job.instance, size, &job.requested, &now_ms)
                            .map(|run| self.show(run, false)),
                    };
                    self.planning_here.set(false);
                    if let Err(error) = outcome {
                        self.wb.say(StatusLine::error(error));
                    }
                },
                Duration::ZERO,
            );
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sward_core::problem::IndexedStop;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::state::commands::demo_instance as demo;

    fn job(planner: &str, uavs: usize, automatic: bool) -> Job {
        let mut instance = demo();
        instance.fleet.uavs = uavs;
        Job {
            requested: planner.to_string(),
            instance,
            automatic,
            time_limit_s: None,
            task: Task::Plan,
        }
    }

    #[test]
    fn one_request_flies_and_the_newest_waits_behind_it() {
        let mut requests = Requests::default();
        assert_eq!(requests.submit(job("kc", 2, false)), Some(1));
        // The same job again is the one in flight: nothing new.
        assert_eq!(requests.submit(job("kc", 2, false)), None);
        assert_eq!(requests.submit(job("kc", 3, true)), None);
        assert_eq!(requests.submit(job("kc", 4, true)), None);
        let (answered, next) = requests.finish(1);
        assert_eq!(answered.map(|j| j.instance.fleet.uavs), Some(2));
        // Only the newest of the queued edits is planned.
        let (id, sent) = next.expect("the queued job goes out");
        assert_eq!((id, sent.instance.fleet.uavs), (2, 4));
        assert_eq!(requests.in_flight().map(|f| f.id), Some(2));
        assert_eq!(requests.finish(2), (Some(job("kc", 4, true)), None));
        assert_eq!(requests.in_flight(), None);
    }

    #[test]
    fn answers_to_cancelled_requests_are_ignored() {
        let mut requests = Requests::default();
        let id = requests.submit(job("greedy", 2, false)).expect("sent");
        assert!(requests.progress(id, 0.5));
        assert_eq!(requests.cancel().map(|f| f.done), Some(0.5));
        assert!(!requests.progress(id, 0.7));
        assert_eq!(requests.finish(id), (None, None));
        // A fresh request gets a fresh id, so an old answer cannot be taken for it.
        assert_eq!(requests.submit(job("greedy", 2, false)), Some(id + 1));
        assert_eq!(requests.finish(id), (None, None));
        assert!(requests.in_flight().is_some());
    }

    /// A bound asked for the plan of a request is a request of its own, not the same one.
    #[test]
    fn a_bound_is_a_request_apart_from_the_plan() {
        let mut requests = Requests::default();
        let plan = job("best", 2, false);
        let bound = Job {
            task: Task::ProveBound(vec![vec![IndexedStop::new(0, 1)], vec![]]),
            ..plan.clone()
        };
        assert_eq!(requests.submit(plan), Some(1));
        assert_eq!(requests.submit(bound.clone()), None, "queued");
        let (_, next) = requests.finish(1);
        assert_eq!(next, Some((2, bound.clone())));
        assert_eq!(bound.doing(), "Proving the bound of the best plan");
        assert_eq!(bound.button(), "Prove bound");
        let campaign = Job {
            task: Task::Campaign {
                turnaround_s: 600.0,
            },
            ..job("best", 2, false)
        };
        assert_eq!(
            requests.submit(campaign.clone()),
            None,
            "queued behind the bound"
        );
        assert_eq!(campaign.doing(), "Planning a campaign with best");
        assert_eq!(campaign.button(), "Plan campaign");
    }

    #[test]
    fn progress_only_rises_and_stays_within_the_run() {
        let mut requests = Requests::default();
        let id = requests.submit(job("kc", 2, false)).expect("sent");
        requests.progress(id, 0.4);
        requests.progress(id, 0.2);
        assert_eq!(requests.in_flight().map(|f| f.done), Some(0.4));
        requests.progress(id, 7.0);
        assert_eq!(requests.in_flight().map(|f| f.done), Some(1.0));
    }

    #[test]
    fn an_edit_replans_only_after_a_quick_plan_that_no_longer_fits() {
        let planned = demo();
        let mut edited = demo();
        edited.fleet.uavs += 1;
        assert!(wants_replan(true, Some(20.0), &edited, Some(&planned)));
        assert!(wants_replan(true, Some(20.0), &edited, None));
        assert!(
            !wants_replan(false, Some(20.0), &edited, Some(&planned)),
            "switched off"
        );
        assert!(
            !wants_replan(true, None, &edited, Some(&planned)),
            "never planned"
        );
        assert!(
            !wants_replan(true, Some(AUTO_REPLAN_LIMIT_MS + 1.0), &edited, None),
            "slow"
        );
        assert!(
            !wants_replan(true, Some(20.0), &planned, Some(&planned)),
            "still fits"
        );
    }
}
