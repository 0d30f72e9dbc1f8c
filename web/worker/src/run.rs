//! The planning worker: runs in a Web Worker beside the page, loads the learned models
//! (those of `sward_policy::learned::MODELS`, their ONNX graphs fetched from where Trunk
//! copies `web/assets/policy/`: `dist/assets/policy/`), and answers the
//! page's plan requests ([`crate::protocol`]) with progress on the way. Planning holds
//! this thread, not the page's; the page cancels a plan by ending the worker.
//!
//! A request for a learned planner that comes while the policy still loads waits for it;
//! everything else is planned at once, in the order it came.

use std::cell::RefCell;
use std::future::Future;
use std::rc::Rc;

use js_sys::{ArrayBuffer, Uint8Array};
use sward_core::planner::{Budget, Deadline, PlanContext, PlanError, Progress, Solution};
use sward_core::{Instance, Problem};
use sward_policy::decode::registry;
use sward_policy::learned::{Kind, LearnedModel, MODELS};
use sward_policy::planners::is_learned;
use sward_policy::{Loaded, Models};
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::{spawn_local, JsFuture};
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent, Response, WorkerGlobalScope};

use crate::browser::{describe, now_ms};
use crate::protocol::{decode, encode, FromWorker, ToWorker};
use crate::solve::{
    clock_from_first_reading, prove_bound, solve_campaign, solve_instance, CampaignSolved,
    PolicyPhase, Solved, CAMPAIGN_PROOF_S,
};

/// The URL of a shipped graph, relative to the worker's script (the site's root, where
/// Trunk copies `web/assets/` into `assets/`), so the site works under any path.
fn asset_url(path: &str) -> String {
    format!("assets/{path}")
}

/// Progress is posted at most this often: enough for a smooth bar, few messages.
const PROGRESS_EVERY_MS: f64 = 50.0;

/// The learned models, as far as the worker has them. They load in the order of
/// `learned::MODELS`, the BFPRL policy first, so that the default planner is ready
/// without waiting for the others; a model that failed to load is absent, and its
/// planner falls back.
#[derive(Debug, Default)]
struct WorkerPolicy {
    models: Models,
    /// The models whose load has ended (loaded or failed), by name.
    done: Vec<&'static str>,
}

impl WorkerPolicy {
    /// Every load ended, with `models` what loaded.
    #[cfg(test)]
    fn done(models: Models) -> Self {
        WorkerPolicy {
            models,
            done: MODELS.iter().map(|m| m.name).collect(),
        }
    }

    /// Where the model of `planner` stands.
    fn phase_for(&self, planner: &str) -> PolicyPhase {
        let ended = LearnedModel::serving(planner).is_none_or(|m| self.done.contains(&m.name));
        if !ended && is_learned(planner) {
            PolicyPhase::Loading
        } else if self.models.serves(planner) {
            PolicyPhase::Loaded
        } else {
            PolicyPhase::Failed
        }
    }

    fn loaded(&self) -> Option<&Models> {
        Some(&self.models)
    }
}

/// A plan or campaign request as the worker keeps it.
#[derive(Debug)]
struct Request {
    id: u64,
    instance: String,
    planner: String,
    /// Each plan's, a campaign's sorties each.
    time_limit_s: Option<f64>,
    /// A campaign's turnaround between sorties; `None` for one plan.
    campaign_turnaround_s: Option<f64>,
}

/// The worker's state: its policy and the requests that wait for it.
#[derive(Debug, Default)]
struct Worker {
    policy: WorkerPolicy,
    waiting: Vec<Request>,
}

/// Starts the worker in the current Web Worker scope: installs the message handler,
/// says so, and starts loading the policy.
pub fn run() {
    console_error_panic_hook::set_once();
    let scope: DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let worker = Rc::new(RefCell::new(Worker::default()));
    let on_message = {
        let worker = Rc::clone(&worker);
        Closure::<dyn Fn(MessageEvent)>::new(move |event: MessageEvent| {
            let text = event.data().as_string().unwrap_or_default();
            match decode::<ToWorker>(&text) {
                Ok(ToWorker::Plan {
                    id,
                    instance,
                    planner,
                    time_limit_s,
                }) => take(
                    &worker,
                    Request {
                        id,
                        instance,
                        planner,
                        time_limit_s,
                        campaign_turnaround_s: None,
                    },
                ),
                Ok(ToWorker::Campaign {
                    id,
                    instance,
                    planner,
                    time_limit_s,
                    turnaround_s,
                }) => take(
                    &worker,
                    Request {
                        id,
                        instance,
                        planner,
                        time_limit_s,
                        campaign_turnaround_s: Some(turnaround_s),
                    },
                ),
                Ok(ToWorker::Bound {
                    id,
                    instance,
                    solution,
                    time_limit_s,
                }) => post(&bound(id, &instance, &solution, time_limit_s)),
                Err(error) => web_sys::console::warn_1(&format!("sward worker: {error}").into()),
            }
        })
    };
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    // The handler lives as long as the worker.
    on_message.forget();
    post(&FromWorker::Started);

    spawn_local(async move {
        let started_ms = now_ms();
        // Every request goes out before any is awaited, so they download side by side.
        let fetches: Vec<_> = MODELS
            .iter()
            .copied()
            .map(|model| {
                let graphs: Vec<_> = model
                    .asset_paths()
                    .iter()
                    .map(|path| fetch_bytes(asset_url(path)))
                    .collect();
                (model, graphs)
            })
            .collect();
        for (model, graphs) in fetches {
            let loaded = async {
                let mut bytes = Vec::with_capacity(graphs.len());
                for graph in graphs {
                    bytes.push(graph.await?);
                }
                let bytes: Vec<&[u8]> = bytes.iter().map(Vec::as_slice).collect();
                Loaded::from_onnx(model, &bytes).map_err(|error| error.to_string())
            }
            .await;
            settle(&worker, model, loaded, now_ms() - started_ms);
            take_waiting(&worker);
        }
    });
}

/// Keeps `model` if it loaded, and says how its load ended: the page hears of the route
/// policy's (its status line); a fleet model that failed leaves its planner to fall
/// back, as a learned planner without its policy does, the reason in the console.
fn settle(
    worker: &Rc<RefCell<Worker>>,
    model: &'static LearnedModel,
    loaded: Result<Loaded, String>,
    took_ms: f64,
) {
    let mut state = worker.borrow_mut();
    match (loaded, model.kind) {
        (Ok(loaded), kind) => {
            state.policy.models.insert(model, loaded);
            if kind == Kind::Route {
                post(&FromWorker::PolicyLoaded { took_ms });
            }
        }
        (Err(reason), Kind::Route) => post(&FromWorker::PolicyFailed { reason }),
        (Err(reason), Kind::Fleet(_)) => web_sys::console::warn_1(
            &format!("sward worker: the {} model: {reason}", model.name).into(),
        ),
    }
    state.policy.done.push(model.name);
}

/// Takes again every request that waited for a model (those still waiting stay queued).
fn take_waiting(worker: &Rc<RefCell<Worker>>) {
    let waiting = std::mem::take(&mut worker.borrow_mut().waiting);
    for request in waiting {
        take(worker, request);
    }
}

/// Plans `request` now, or keeps it until the policy has loaded where it needs it.
fn take(worker: &Rc<RefCell<Worker>>, request: Request) {
    let mut state = worker.borrow_mut();
    if is_learned(&request.planner)
        && state.policy.phase_for(&request.planner) == PolicyPhase::Loading
    {
        state.waiting.push(request);
        return;
    }
    let reply = match answer(&request, &state.policy) {
        Ok(Answer::Plan(solved)) => FromWorker::Planned {
            id: request.id,
            solved,
        },
        Ok(Answer::Campaign(solved)) => FromWorker::Campaigned {
            id: request.id,
            solved,
        },
        Err(error) => FromWorker::Failed {
            id: request.id,
            error,
        },
    };
    post(&reply);
}

/// Posts request `id`'s progress (0 to 1), at most every [`PROGRESS_EVERY_MS`].
fn progress_poster(id: u64) -> impl Fn(f64) {
    let last_posted_ms = std::cell::Cell::new(f64::NEG_INFINITY);
    move |done: f64| {
        let now = now_ms();
        if now - last_posted_ms.get() >= PROGRESS_EVERY_MS {
            last_posted_ms.set(now);
            post(&FromWorker::Progress { id, done });
        }
    }
}

/// Proves the bound of request `id` for up to `time_limit_s`, posting the share of the
/// time spent as its progress.
fn bound(id: u64, instance: &str, solution: &Solution, time_limit_s: f64) -> FromWorker {
    let instance = match Instance::from_json(instance) {
        Ok(loaded) => loaded.instance,
        Err(error) => {
            return FromWorker::Failed {
                id,
                error: format!("Cannot prove a bound: {error}"),
            }
        }
    };
    let report = progress_poster(id);
    let started_ms = now_ms();
    let spent = || {
        let share = (now_ms() - started_ms) / (time_limit_s.max(0.0) * 1e3);
        report(share.min(1.0));
        share
    };
    let proved = prove_bound(&instance, solution, &Deadline::new(&spent), &now_ms);
    FromWorker::Bounded { id, proved }
}

/// What a request is answered with.
enum Answer {
    Plan(Solved),
    Campaign(CampaignSolved),
}

/// Plans one request (a plan, or a campaign of them), posting its progress.
fn answer(request: &Request, policy: &WorkerPolicy) -> Result<Answer, String> {
    let instance = Instance::from_json(&request.instance)
        .map_err(|error| format!("Cannot plan: {error}"))?
        .instance;
    let report = progress_poster(request.id);
    // The time limit runs on this worker's clock from the moment each plan starts.
    let started_ms = std::cell::Cell::new(now_ms());
    let spent = |limit_s: f64| {
        let started_ms = &started_ms;
        move || (now_ms() - started_ms.get()) / (limit_s * 1e3)
    };
    let clock = request
        .time_limit_s
        .filter(|s| s.is_finite() && *s > 0.0)
        .map(spent);
    let deadline = clock.as_ref().map_or(Deadline::NONE, |c| Deadline::new(c));
    let phase = policy.phase_for(&request.planner);
    let Some(turnaround_s) = request.campaign_turnaround_s else {
        let solve = |name: &str, problem: &Problem| {
            solve_with(
                name,
                problem,
                policy.loaded(),
                Progress::new(&report),
                deadline,
            )
            .map_err(|e| e.to_string())
        };
        return solve_instance(&instance, &request.planner, phase, &solve, &now_ms)
            .map(Answer::Plan);
    };
    // A campaign: each sortie has the whole time limit, and the progress is the
    // campaign's (the sorties' own would run from 0 to 1 again and again).
    let solve = |name: &str, problem: &Problem| {
        started_ms.set(now_ms());
        solve_with(name, problem, policy.loaded(), Progress::NONE, deadline)
            .map_err(|e| e.to_string())
    };
    // The proof of the fewest sorties then has what one sortie had.
    let proof_limit_s = request.time_limit_s.filter(|s| s.is_finite() && *s > 0.0);
    let proof_spent = clock_from_first_reading(&now_ms, proof_limit_s.unwrap_or(CAMPAIGN_PROOF_S));
    solve_campaign(
        &instance,
        &request.planner,
        phase,
        turnaround_s,
        &solve,
        &now_ms,
        &report,
        &Deadline::new(&proof_spent),
    )
    .map(Answer::Campaign)
}

/// Runs the planner `name` of the registry, with the policy where it has loaded, until
/// `deadline` where it has one (then with no round limit).
fn solve_with(
    name: &str,
    problem: &Problem,
    models: Option<&Models>,
    progress: Progress<'_>,
    deadline: Deadline<'_>,
) -> Result<Solution, PlanError> {
    let mut ctx = PlanContext::default().with_progress(progress);
    if deadline.is_set() {
        ctx.deadline = deadline;
        ctx.budget.iterations = Budget::UNTIL_DEADLINE;
        // Searching until the deadline, a plan that meets the bound ends the search.
        ctx = ctx.with_ceiling(sward_core::bound::upper_bound(problem).bound);
    }
    if let Some(models) = models {
        ctx = ctx.with_models(models);
    }
    registry().solve(name, problem, &ctx)
}

/// Posts a message to the page.
fn post(message: &FromWorker) {
    let scope: DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    if let Err(error) = scope.post_message(&JsValue::from_str(&encode(message))) {
        web_sys::console::warn_1(
            &format!("sward worker: cannot post: {}", describe(&error)).into(),
        );
    }
}

/// The body of `url`, refused unless the server answers 2xx. The request goes out when
/// this is called, not when the future is first polled.
fn fetch_bytes(url: String) -> impl Future<Output = Result<Vec<u8>, String>> {
    let request = js_sys::global()
        .dyn_into::<WorkerGlobalScope>()
        .map(|scope| JsFuture::from(scope.fetch_with_str(&url)))
        .map_err(|_| format!("{url}: not in a worker, nothing to fetch with"));
    async move {
        let failed = |what: &str, error: JsValue| format!("{url}: {what}: {}", describe(&error));
        let response: Response = request?
            .await
            .map_err(|e| failed("the request failed", e))?
            .dyn_into()
            .map_err(|e| failed("fetch gave no response", e))?;
        if !response.ok() {
            return Err(format!(
                "{url}: HTTP {} {}",
                response.status(),
                response.status_text()
            ));
        }
        let body = response
            .array_buffer()
            .map_err(|e| failed("the body cannot be read", e))?;
        let buffer: ArrayBuffer = JsFuture::from(body)
            .await
            .map_err(|e| failed("the body cannot be read", e))?
            .dyn_into()
            .map_err(|e| failed("the body is not binary", e))?;
        Ok(Uint8Array::new(&buffer).to_vec())
    }
}

/// The shipped models, for the tests (`tests/shipped.rs`).
#[cfg(test)]
#[path = "../../../tests/shipped.rs"]
mod shipped;

#[cfg(test)]
mod tests {
    use super::*;

    const DEMO: &str = include_str!("../../assets/demo.sward.json");

    use super::shipped::shipped;

    /// `scenario` with `uavs` UAVs, as the page sends it.
    fn with_fleet(scenario: &Instance, uavs: usize) -> Instance {
        let mut instance = scenario.clone();
        instance.fleet.uavs = uavs;
        instance.check().expect("checks");
        instance
    }

    /// The worker's planning path with the shipped models, natively: each learned
    /// planner plans the demo feasibly, and the progress it reports rises to the end.
    #[test]
    fn the_shipped_models_plan_feasibly_with_progress() {
        let models = shipped();
        let scenario = Instance::from_json(DEMO).expect("demo loads").instance;
        let instance = with_fleet(&scenario, 2);
        for planner in ["bfprl", "mapdp", "camp"] {
            let reports = RefCell::new(Vec::new());
            let report = |done: f64| reports.borrow_mut().push(done);
            let solve = |name: &str, problem: &Problem| {
                solve_with(
                    name,
                    problem,
                    Some(&models),
                    Progress::new(&report),
                    Deadline::NONE,
                )
                .map_err(|e| e.to_string())
            };
            let phase = WorkerPolicy::done(shipped()).phase_for(planner);
            let solved = solve_instance(&instance, planner, phase, &solve, &|| 0.0).expect("plans");
            assert_eq!(
                (solved.planner.as_str(), solved.fell_back_from.as_deref()),
                (planner, None)
            );
            let reports = reports.into_inner();
            assert!(!reports.is_empty(), "{planner}: no progress reported");
            assert!(reports.windows(2).all(|w| w[0] <= w[1]), "{reports:?}");
            assert_eq!(reports.last(), Some(&1.0));
            let problem = Problem::new(&instance);
            let plan = sward_core::planner::to_plan(&problem, planner, &solved.solution, 0.0);
            let evaluation = sward_core::evaluate(&instance, &plan);
            assert!(
                evaluation.feasible,
                "{planner}: {:?}",
                evaluation.violations
            );
            assert!(evaluation.metrics.objective > 0.0, "{planner}");
        }
    }

    /// A fleet model that failed to load leaves its planner to fall back, while the
    /// others still run with theirs.
    #[test]
    fn a_missing_fleet_model_falls_back_alone() {
        let mut models = shipped();
        models.remove("camp");
        let state = WorkerPolicy::done(models);
        assert_eq!(state.phase_for("camp"), PolicyPhase::Failed);
        assert_eq!(state.phase_for("mapdp"), PolicyPhase::Loaded);
        assert_eq!(state.phase_for("bfprl"), PolicyPhase::Loaded);
        assert_eq!(state.phase_for("greedy"), PolicyPhase::Loaded);
        assert_eq!(
            WorkerPolicy::default().phase_for("camp"),
            PolicyPhase::Loading
        );
    }

    /// A time limit reaches the search on the caller's clock: `kc+ls` asks it, plans as
    /// the core's registry plans with the same spent deadline (searching until it, with
    /// the bound as its ceiling), and stops short of the plan it makes without one; both
    /// plans are feasible.
    #[test]
    fn a_time_limit_ends_the_search_on_the_callers_clock() {
        let scenario = Instance::from_json(DEMO).expect("demo loads").instance;
        let instance = with_fleet(&scenario, 2);
        let problem = Problem::new(&instance);
        let readings = std::cell::Cell::new(0u32);
        let over = || {
            readings.set(readings.get() + 1);
            2.0
        };
        let cut = solve_with(
            "kc+ls",
            &problem,
            None,
            Progress::NONE,
            Deadline::new(&over),
        )
        .expect("plans");
        assert!(readings.get() > 0, "the search never read the clock");
        let spent = || 2.0;
        let in_the_core = PlanContext {
            deadline: Deadline::new(&spent),
            budget: Budget {
                iterations: Budget::UNTIL_DEADLINE,
                restarts: 1,
            },
            ..PlanContext::default()
        }
        .with_ceiling(sward_core::bound::upper_bound(&problem).bound);
        let direct = registry()
            .solve("kc+ls", &problem, &in_the_core)
            .expect("plans");
        assert_eq!(cut, direct, "the worker's deadline is not the core's");
        let full =
            solve_with("kc+ls", &problem, None, Progress::NONE, Deadline::NONE).expect("plans");
        assert_ne!(cut, full, "a spent deadline did not cut the search short");
        for solution in [cut, full] {
            let plan = sward_core::planner::to_plan(&problem, "kc+ls", &solution, 0.0);
            assert!(sward_core::evaluate(&instance, &plan).feasible);
        }
    }
}
