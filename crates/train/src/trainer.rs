//! The training loop that every learned model's run shares ([`train`]): the phases, each
//! for its time budget; a step at a time, the model's own ([`Trainee::step`]); the
//! fixed validation set scored every few steps and at each phase's end, the best model
//! exported with its weights kept (`checkpoint/best-actor.bpk`); the CSV log after every
//! step; resumable checkpoints at each validation; the curves at the end. A model brings
//! only what differs ([`Trainee`]): its networks, its steps, its validation, its export.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use burn::module::Module;
use burn::optim::grad_clipping::GradientClippingConfig;
use burn::optim::{AdamConfig, ModuleOptimizer};
use burn::tensor::Tensor;
use serde::{Deserialize, Serialize};

use crate::log::{write_log, LogRow};

/// Progress reports, so that the command line can draw a bar.
pub trait Progress {
    fn phase(&mut self, name: &str, seconds: f64);
    fn update(&mut self, seconds: f64, row: &LogRow);
}

/// The phases of a run, in the order they run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Behaviour cloning of a teacher.
    #[default]
    Imitation,
    /// Reinforcement learning.
    Reinforce,
}

impl Phase {
    /// Its name in the log.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Imitation => "imitation",
            Phase::Reinforce => "reinforce",
        }
    }
}

/// Where a run stands, saved with each checkpoint.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RunState {
    pub phase: Phase,
    pub step: u64,
    /// Reinforcement steps taken (a critic's warm-up counts them).
    pub reinforce_steps: u64,
    pub instances: u64,
    pub seconds_imitation: f64,
    /// (`seconds` in the checkpoints of fleet runs, which had only this phase.)
    #[serde(alias = "seconds")]
    pub seconds_reinforce: f64,
    pub best_validation: f64,
    pub log: Vec<LogRow>,
}

impl RunState {
    /// Seconds spent in `phase`.
    fn spent(&self, phase: Phase) -> f64 {
        match phase {
            Phase::Imitation => self.seconds_imitation,
            Phase::Reinforce => self.seconds_reinforce,
        }
    }

    fn spent_mut(&mut self, phase: Phase) -> &mut f64 {
        match phase {
            Phase::Imitation => &mut self.seconds_imitation,
            Phase::Reinforce => &mut self.seconds_reinforce,
        }
    }

    /// Seconds spent in every phase.
    fn seconds(&self) -> f64 {
        self.seconds_imitation + self.seconds_reinforce
    }
}

/// The networks a run trains and their optimizers: what a checkpoint holds.
pub struct Learner<N, C> {
    /// The actor, the network that is exported.
    pub net: N,
    pub critic: C,
    pub opt_net: ModuleOptimizer,
    pub opt_critic: ModuleOptimizer,
}

impl<N: std::fmt::Debug, C: std::fmt::Debug> std::fmt::Debug for Learner<N, C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // burn's optimizers have no `Debug`.
        f.debug_struct("Learner")
            .field("net", &self.net)
            .field("critic", &self.critic)
            .finish_non_exhaustive()
    }
}

impl<N, C> Learner<N, C> {
    /// `net` and `critic`, each with Adam clipping gradients at `gradient_clip`.
    pub fn new(net: N, critic: C, gradient_clip: f32) -> Self {
        Learner {
            net,
            critic,
            opt_net: adam(gradient_clip),
            opt_critic: adam(gradient_clip),
        }
    }
}

/// A phase as a model runs it.
#[derive(Debug, Clone, Copy)]
pub struct PhasePlan {
    pub phase: Phase,
    /// Its budget in seconds.
    pub seconds: f64,
    /// The progress bar's label.
    pub label: &'static str,
}

/// One training step's outcome.
#[derive(Debug, Clone, Copy)]
pub struct Stepped {
    pub loss: f64,
    /// The step's mean return (share of the prize).
    pub train_return: f64,
    /// Episodes the step trained on.
    pub instances: u64,
}

/// One validation's scores.
#[derive(Debug, Clone, Copy)]
pub struct Scores {
    /// Mean greedy return (share of the prize) on the validation set.
    pub share: f64,
    /// The objective over the greedy heuristic's.
    pub vs_greedy: f64,
    /// Mean circles restored on the paper's U4-R60 instances.
    pub circles: f64,
}

/// A training step's outcome: the learner moved on, and what the step measured.
pub type StepResult<N, C> = Result<(Learner<N, C>, Stepped), String>;

/// What a model brings to [`train`]: everything the loop does not share.
pub trait Trainee {
    type Net: Module;
    type Critic: Module;

    /// The phases it trains in, in order.
    fn phases(&self) -> Vec<PhasePlan>;
    /// Steps between validations.
    fn validate_every(&self) -> u64;
    /// Whether the untrained network is scored first (the curve's first point).
    fn scores_untrained(&self) -> bool;
    /// Readies `phase`, which starts (or resumes) at `step`.
    fn start(&mut self, phase: Phase, step: u64);
    /// One training step of `phase`, `state` the run so far.
    fn step(
        &mut self,
        phase: Phase,
        learner: Learner<Self::Net, Self::Critic>,
        state: &RunState,
    ) -> StepResult<Self::Net, Self::Critic>;
    /// Scores `net` on the validation set.
    fn validate(&self, net: &Self::Net) -> Result<Scores, String>;
    /// Exports `net`, the best so far, into `out` (its ONNX graphs).
    fn keep_best(&mut self, net: &Self::Net, out: &Path) -> Result<(), String>;
    /// The run's label on its curves.
    fn label(&self) -> &str;
    /// The heuristics' U4-R60 figures, the curve's reference lines.
    fn references(&self) -> Vec<(&'static str, f64)>;
}

/// Trains `learner` as `trainee` says into `out` (created if needed, `config` written
/// there as `config.json`); with `resume`, from the checkpoint there. Returns the log.
pub fn train<T: Trainee>(
    trainee: &mut T,
    mut learner: Learner<T::Net, T::Critic>,
    config: &impl Serialize,
    out: &Path,
    resume: bool,
    progress: &mut dyn Progress,
) -> Result<Vec<LogRow>, String> {
    let dir = RunDir(out.to_path_buf());
    fs::create_dir_all(dir.0.join("checkpoint")).map_err(|e| io(e, out))?;
    let config_path = dir.file("config.json");
    let config_json = serde_json::to_string_pretty(config).map_err(|e| e.to_string())?;
    fs::write(&config_path, config_json).map_err(|e| io(e, &config_path))?;
    let mut state = RunState {
        best_validation: f64::NEG_INFINITY,
        ..RunState::default()
    };
    if resume {
        resume_into(&dir, &mut learner, &mut state)?;
    }
    let phases = trainee.phases();
    if let (true, 0, Some(first)) = (trainee.scores_untrained(), state.step, phases.first()) {
        // The untrained network's score: the curve's first point.
        let mut row = row(first.phase, &state, 0.0, 0.0);
        validated(&mut row, trainee.validate(&learner.net)?);
        state.log.push(row);
    }
    for plan in phases {
        let phase = plan.phase;
        if state.phase > phase {
            continue;
        }
        state.phase = phase;
        if state.spent(phase) >= plan.seconds {
            continue;
        }
        progress.phase(plan.label, plan.seconds);
        trainee.start(phase, state.step);
        while state.spent(phase) < plan.seconds {
            learner = step(trainee, learner, &plan, &mut state, &dir, progress)?;
        }
    }
    let runs = [(trainee.label(), state.log.as_slice())];
    crate::curve::plot(&runs, &dir.file("curve.svg"))?;
    crate::curve::plot_field(&runs, &trainee.references(), &dir.file("u4r60.svg"))?;
    Ok(state.log)
}

/// One step of `plan`'s phase, its row logged, validated (and the best kept) when due.
fn step<T: Trainee>(
    trainee: &mut T,
    learner: Learner<T::Net, T::Critic>,
    plan: &PhasePlan,
    state: &mut RunState,
    dir: &RunDir,
    progress: &mut dyn Progress,
) -> Result<Learner<T::Net, T::Critic>, String> {
    let phase = plan.phase;
    let start = Instant::now();
    let (learner, stepped) = trainee.step(phase, learner, state)?;
    if phase == Phase::Reinforce {
        state.reinforce_steps += 1;
    }
    state.step += 1;
    state.instances += stepped.instances;
    *state.spent_mut(phase) += start.elapsed().as_secs_f64();
    let mut row = row(phase, state, stepped.loss, stepped.train_return);
    let last = state.spent(phase) >= plan.seconds;
    if state.step % trainee.validate_every() == 0 || last {
        let scores = trainee.validate(&learner.net)?;
        validated(&mut row, scores);
        if scores.share > state.best_validation {
            state.best_validation = scores.share;
            trainee.keep_best(&learner.net, &dir.0)?;
            let p = dir.checkpoint("best-actor.bpk");
            learner
                .net
                .clone()
                .save_file(&p)
                .map_err(|e| io(format!("{e:?}"), &p))?;
        }
    }
    progress.update(state.spent(phase), &row);
    let validated = row.validation_return.is_some();
    state.log.push(row);
    // After the push: a resumed run's log then holds this step's row too.
    if validated {
        checkpoint(dir, &learner, state)?;
    }
    write_log(&state.log, &dir.file("train.csv"))?;
    Ok(learner)
}

/// The log row of the step `state` has reached, not validated.
fn row(phase: Phase, state: &RunState, loss: f64, train_return: f64) -> LogRow {
    LogRow {
        phase: phase.name().to_string(),
        step: state.step,
        seconds: state.seconds(),
        instances: state.instances,
        loss,
        train_return,
        validation_return: None,
        validation_vs_greedy: None,
        u4r60_circles: None,
    }
}

fn validated(row: &mut LogRow, scores: Scores) {
    row.validation_return = Some(scores.share);
    row.validation_vs_greedy = Some(scores.vs_greedy);
    row.u4r60_circles = Some(scores.circles);
}

/// Paths of a run directory.
#[derive(Debug)]
pub struct RunDir(pub PathBuf);

impl RunDir {
    pub fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    pub fn checkpoint(&self, name: &str) -> PathBuf {
        self.0.join("checkpoint").join(name)
    }
}

/// Adam with the given per-tensor gradient clipping (burn's `Norm` clips each tensor).
pub fn adam(gradient_clip: f32) -> ModuleOptimizer {
    AdamConfig::new()
        .with_grad_clipping(Some(GradientClippingConfig::Norm(gradient_clip)))
        .init()
}

/// An error about the file `what`, on one line.
pub fn io(e: impl std::fmt::Display, what: &Path) -> String {
    format!("{}: {e}", what.display())
}

fn record_error(p: PathBuf) -> impl FnOnce(burn::store::RecordError) -> String {
    move |e| io(format!("{e:?}"), &p)
}

/// Writes `dir/checkpoint/`: `actor.bpk`, `critic.bpk`, `adam-actor.bpk`,
/// `adam-critic.bpk` and `state.json`.
fn checkpoint<N: Module, C: Module>(
    dir: &RunDir,
    learner: &Learner<N, C>,
    state: &RunState,
) -> Result<(), String> {
    let p = dir.checkpoint("actor.bpk");
    learner
        .net
        .clone()
        .save_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("critic.bpk");
    learner
        .critic
        .clone()
        .save_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-actor.bpk");
    learner.opt_net.save(&p).map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-critic.bpk");
    learner
        .opt_critic
        .save(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("state.json");
    let text = serde_json::to_string(state).map_err(|e| e.to_string())?;
    fs::write(&p, text).map_err(|e| io(e, &p))
}

/// Loads what [`checkpoint`] wrote over the run's networks, optimizers and state.
fn resume_into<N: Module, C: Module>(
    dir: &RunDir,
    learner: &mut Learner<N, C>,
    state: &mut RunState,
) -> Result<(), String> {
    let p = dir.checkpoint("state.json");
    let text = fs::read_to_string(&p).map_err(|e| io(e, &p))?;
    *state = serde_json::from_str(&text).map_err(|e| io(e, &p))?;
    let p = dir.checkpoint("actor.bpk");
    learner.net = learner
        .net
        .clone()
        .try_load_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("critic.bpk");
    learner.critic = learner
        .critic
        .clone()
        .try_load_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-actor.bpk");
    learner.opt_net = learner
        .opt_net
        .clone()
        .load(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-critic.bpk");
    learner.opt_critic = learner
        .opt_critic
        .clone()
        .load(&p)
        .map_err(record_error(p.clone()))?;
    Ok(())
}

/// The value of a one-element tensor.
pub fn scalar(t: &Tensor<1>) -> f64 {
    t.clone()
        .into_data()
        .try_to_vec::<f32>()
        .ok()
        .and_then(|v| v.first().copied())
        .unwrap_or(f32::NAN) as f64
}

/// The mean of `v` (0 for none).
pub fn mean(v: &[f32]) -> f64 {
    v.iter().map(|&x| x as f64).sum::<f64>() / v.len().max(1) as f64
}
