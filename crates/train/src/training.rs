//! The training run: the knowledge-guided warm start (behaviour cloning of the heuristic
//! teacher's routes on the joint action), then actor-critic training (the paper's
//! Algorithm 1: Adam, learning rate 3e-4, gradient clipping 0.5, a critic or Kool et
//! al.'s greedy-rollout baseline), a fixed validation set decoded greedily after every
//! few steps (and the paper's U4-R60 curve of restored circles, [`crate::field`]), the best
//! model kept and exported, a CSV log, plotted curves, the config beside the weights and
//! resumable checkpoints.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Instant;

use burn::module::Module;
use burn::optim::grad_clipping::GradientClippingConfig;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor, TensorData};
use serde::{Deserialize, Serialize};
use sward_core::env::batch::BatchEnv;
use sward_core::env::{demonstrate, Action, EnvConfig, SingleUavEnv};
use sward_core::planner::route::{GreedyRoute, RoutePlanner};
use sward_core::planner::Progress as PlanProgress;
use sward_core::rng::SeededRng;
use sward_core::Problem;
use sward_policy::contract::Shape;

use crate::data::{self, Batch};
use crate::export::policy::{decoder_bytes, encoder_bytes};
use crate::field::{FieldCheck, FIELD_INSTANCES};
use crate::model::{Critic, PolicyNet};
use crate::rollout::{self, Decode};

/// The baseline of the policy gradient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Baseline {
    /// A learned critic of the episode's return (the paper's actor-critic).
    Critic,
    /// The greedy decoding of the best policy so far (Kool et al.).
    GreedyRollout,
}

/// Everything a run depends on, saved as `config.json` beside the weights (fields an
/// older file lacks take their defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrainConfig {
    pub width: usize,
    pub heads: usize,
    pub layers: usize,
    pub feed_forward: usize,
    pub amount_hidden: usize,
    pub levels: usize,
    pub critic_hidden: usize,
    pub batch: usize,
    /// Adam's learning rate (the paper's 3e-4), for imitation and the critic.
    pub learning_rate: f64,
    /// The actor's learning rate in actor-critic training: fine-tuning a cloned policy
    /// with the imitation rate undid it in our runs.
    pub reinforce_learning_rate: f64,
    pub gradient_clip: f32,
    /// Minutes of behaviour cloning (0: train from scratch).
    pub imitation_minutes: f64,
    /// Minutes of actor-critic training.
    pub reinforce_minutes: f64,
    pub baseline: Baseline,
    /// Validation instances per region count (8 counts; 32 gives the paper's 256).
    pub validation_per_size: usize,
    /// Training steps between validations.
    pub validate_every: u64,
    /// Actor-critic steps at the start that train only the critic, so that the first
    /// advantages the actor sees are not those of an untrained critic.
    pub critic_warmup: u64,
    pub seed: u64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        let shape = Shape::default();
        TrainConfig {
            width: shape.width,
            heads: shape.heads,
            layers: shape.layers,
            feed_forward: shape.feed_forward,
            amount_hidden: shape.amount_hidden,
            levels: shape.levels,
            critic_hidden: 64,
            batch: 128,
            learning_rate: 3e-4,
            reinforce_learning_rate: 5e-5,
            gradient_clip: 0.5,
            imitation_minutes: 25.0,
            reinforce_minutes: 30.0,
            baseline: Baseline::Critic,
            validation_per_size: 32,
            validate_every: 40,
            critic_warmup: 40,
            seed: 1,
        }
    }
}

impl TrainConfig {
    pub fn shape(&self) -> Shape {
        Shape {
            width: self.width,
            heads: self.heads,
            layers: self.layers,
            feed_forward: self.feed_forward,
            amount_hidden: self.amount_hidden,
            levels: self.levels,
        }
    }

    fn env(&self) -> EnvConfig {
        EnvConfig {
            amount_levels: self.levels,
            ..EnvConfig::default()
        }
    }
}

/// One line of `train.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LogRow {
    pub phase: String,
    pub step: u64,
    pub seconds: f64,
    pub instances: u64,
    pub loss: f64,
    /// Mean return of the step's episodes (share of the weight on offer).
    pub train_return: f64,
    /// Mean greedy return on the validation set, when validated at this step.
    pub validation_return: Option<f64>,
    /// The policy's validation objective over the greedy route planner's.
    pub validation_vs_greedy: Option<f64>,
    /// Mean circles restored on the paper's U4-R60 curve instances with the policy inside
    /// KC ([`crate::field`]), when validated at this step.
    pub u4r60_circles: Option<f64>,
}

/// Where a run stands, saved with each checkpoint.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct RunState {
    phase: String,
    step: u64,
    /// Actor-critic steps taken (the critic's warm-up counts them).
    reinforce_steps: u64,
    instances: u64,
    seconds_imitation: f64,
    seconds_reinforce: f64,
    best_validation: f64,
    log: Vec<LogRow>,
}

/// A batch with the teacher's demonstrations (empty for actor-critic).
struct Prepared {
    batch: Batch,
    demos: Vec<Vec<Action>>,
}

/// The teacher's actions for each instance of a batch, replayed through the environment.
fn demonstrations(batch: &Batch, env_config: EnvConfig, seed: u64) -> Vec<Vec<Action>> {
    batch
        .instances
        .iter()
        .enumerate()
        .map(|(i, inst)| {
            let problem = Problem::new(inst);
            let route = data::teacher_route(&problem, seed.wrapping_add(i as u64));
            let sites: Vec<usize> = (0..problem.sites.len()).collect();
            let mut env = SingleUavEnv::new(&problem, &sites, env_config);
            demonstrate(&mut env, &route)
                .into_iter()
                .map(|(_, a)| a)
                .collect()
        })
        .collect()
}

/// A producer on the second core: batches (and, while imitating, their demonstrations)
/// ahead of the training step.
fn producer(config: &TrainConfig, first: u64, imitation: bool) -> mpsc::Receiver<Prepared> {
    let (tx, rx) = mpsc::sync_channel(2);
    let (seed, size, env) = (config.seed, config.batch, config.env());
    std::thread::spawn(move || {
        for index in first.. {
            let batch = data::training_batch(seed, index, size);
            let demos = if imitation {
                demonstrations(&batch, env, seed ^ index)
            } else {
                Vec::new()
            };
            if tx.send(Prepared { batch, demos }).is_err() {
                break;
            }
        }
    });
    rx
}

/// One environment per problem, each over all of its regions.
pub fn envs_for<'p>(problems: &'p [Problem<'p>], config: EnvConfig) -> BatchEnv<'p> {
    BatchEnv::new(
        problems
            .iter()
            .map(|p| {
                let sites: Vec<usize> = (0..p.sites.len()).collect();
                SingleUavEnv::new(p, &sites, config)
            })
            .collect(),
    )
}

/// Returns of finished episodes as shares of the weight on offer.
fn shares(envs: &BatchEnv, problems: &[Problem]) -> Vec<f32> {
    envs.returns()
        .iter()
        .zip(problems)
        .map(|(r, p)| (r / data::weight_on_offer(p)) as f32)
        .collect()
}

/// The validation set with the greedy route planner's objective per batch.
struct Validation {
    batches: Vec<Batch>,
    greedy_objective: f64,
}

impl Validation {
    fn new(per_size: usize) -> Self {
        let batches = data::validation_set(per_size);
        let greedy_objective = batches
            .iter()
            .flat_map(|b| &b.instances)
            .map(|inst| {
                let p = Problem::new(inst);
                let sites: Vec<usize> = (0..p.sites.len()).collect();
                p.route_objective(
                    &GreedyRoute
                        .plan_route(&p, &sites, 0, PlanProgress::NONE)
                        .expect("the greedy route planner cannot fail"),
                )
            })
            .sum();
        Validation {
            batches,
            greedy_objective,
        }
    }

    /// (mean greedy-decoded return share, policy objective / greedy route planner's).
    fn score(&self, net: &PolicyNet, env_config: EnvConfig, device: &Device) -> (f64, f64) {
        let net = net.valid();
        let (mut share, mut count, mut objective) = (0.0, 0usize, 0.0);
        for batch in &self.batches {
            let problems: Vec<Problem> = batch.instances.iter().map(Problem::new).collect();
            let mut envs = envs_for(&problems, env_config);
            rollout::run(&net, &mut envs, Decode::Greedy, device);
            share += shares(&envs, &problems)
                .iter()
                .map(|&s| s as f64)
                .sum::<f64>();
            count += problems.len();
            objective += envs
                .envs()
                .iter()
                .zip(&problems)
                .map(|(e, p)| p.route_objective(e.route()))
                .sum::<f64>();
        }
        (
            share / count.max(1) as f64,
            objective / self.greedy_objective.max(1e-9),
        )
    }
}

/// Paths of a run directory.
pub(crate) struct RunDir(pub(crate) PathBuf);

impl RunDir {
    pub(crate) fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    pub(crate) fn checkpoint(&self, name: &str) -> PathBuf {
        self.0.join("checkpoint").join(name)
    }
}

/// Adam with the given per-tensor gradient clipping (burn's `Norm` clips each tensor).
pub(crate) fn adam(gradient_clip: f32) -> ModuleOptimizer {
    AdamConfig::new()
        .with_grad_clipping(Some(GradientClippingConfig::Norm(gradient_clip)))
        .init()
}

pub(crate) fn io(e: impl std::fmt::Display, what: &Path) -> String {
    format!("{}: {e}", what.display())
}

/// Writes the policy's ONNX files into `dir`.
pub fn export(net: &PolicyNet, dir: &Path) -> Result<(), String> {
    let weights = net.to_weights();
    weights.check()?;
    let enc = dir.join("encoder.onnx");
    fs::write(&enc, encoder_bytes(&weights)?).map_err(|e| io(e, &enc))?;
    let dec = dir.join("decoder.onnx");
    fs::write(&dec, decoder_bytes(&weights)?).map_err(|e| io(e, &dec))?;
    Ok(())
}

pub(crate) fn write_log(rows: &[LogRow], path: &Path) -> Result<(), String> {
    let mut out = String::from(
        "phase,step,seconds,instances,loss,train_return,validation_return,validation_vs_greedy,u4r60_circles\n",
    );
    for r in rows {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
        out.push_str(&format!(
            "{},{},{:.1},{},{:.6},{:.6},{},{},{}\n",
            r.phase,
            r.step,
            r.seconds,
            r.instances,
            r.loss,
            r.train_return,
            opt(r.validation_return),
            opt(r.validation_vs_greedy),
            opt(r.u4r60_circles)
        ));
    }
    fs::write(path, out).map_err(|e| io(e, path))
}

/// Progress reports, so that the command line can draw a bar.
pub trait Progress {
    fn phase(&mut self, name: &str, seconds: f64);
    fn update(&mut self, seconds: f64, row: &LogRow);
}

/// Trains into `out` (created if needed); with `resume`, continues from the checkpoint
/// there. Returns the log.
pub fn train(
    config: &TrainConfig,
    out: &Path,
    resume: bool,
    device: &Device,
    progress: &mut dyn Progress,
) -> Result<Vec<LogRow>, String> {
    let dir = RunDir(out.to_path_buf());
    fs::create_dir_all(dir.0.join("checkpoint")).map_err(|e| io(e, out))?;
    let config_path = dir.file("config.json");
    let config_json = serde_json::to_string_pretty(config).map_err(|e| e.to_string())?;
    fs::write(&config_path, config_json).map_err(|e| io(e, &config_path))?;
    let autodiff = device.clone().autodiff();
    autodiff.seed(config.seed);
    let shape = config.shape();
    let mut net = PolicyNet::new(&shape, &autodiff);
    let mut critic = Critic::new(shape.width, config.critic_hidden, &autodiff);
    let mut opt_net = adam(config.gradient_clip);
    let mut opt_critic = adam(config.gradient_clip);
    let mut state = RunState {
        phase: "imitation".into(),
        best_validation: f64::NEG_INFINITY,
        ..RunState::default()
    };
    if resume {
        resume_into(
            &dir,
            &mut net,
            &mut critic,
            &mut opt_net,
            &mut opt_critic,
            &mut state,
        )?;
    }
    let env_config = config.env();
    let validation = Validation::new(config.validation_per_size);
    let field = FieldCheck::new(FIELD_INSTANCES);
    let mut baseline_net: Option<PolicyNet> = None;
    for phase in ["imitation", "reinforce"] {
        let budget = 60.0
            * if phase == "imitation" {
                config.imitation_minutes
            } else {
                config.reinforce_minutes
            };
        if state.phase == "reinforce" && phase == "imitation" {
            continue;
        }
        if state.phase != phase {
            state.phase = phase.to_string();
        }
        let spent = |s: &RunState| {
            if phase == "imitation" {
                s.seconds_imitation
            } else {
                s.seconds_reinforce
            }
        };
        if spent(&state) >= budget {
            continue;
        }
        progress.phase(phase, budget);
        let batches = producer(config, state.step, phase == "imitation");
        let mut rng = SeededRng::new(config.seed ^ state.step ^ 0xac7);
        while spent(&state) < budget {
            let start = Instant::now();
            let Ok(prepared) = batches.recv() else {
                return Err("the batch producer stopped".into());
            };
            let problems: Vec<Problem> =
                prepared.batch.instances.iter().map(Problem::new).collect();
            let mut envs = envs_for(&problems, env_config);
            let (loss_value, train_return) = if phase == "imitation" {
                let ep = rollout::run(&net, &mut envs, Decode::Teacher(&prepared.demos), &autodiff);
                let decisions: usize = ep.decisions.iter().sum();
                let loss = ep.log_prob.sum().neg().div_scalar(decisions.max(1) as f32);
                let value = scalar(&loss);
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                net = opt_net.step(config.learning_rate, net, grads);
                (value, mean(&shares(&envs, &problems)))
            } else {
                let mut sample_rng = SeededRng::new(rng.next_u64());
                let ep = rollout::run(&net, &mut envs, Decode::Sample(&mut sample_rng), &autodiff);
                let returns = shares(&envs, &problems);
                let b = returns.len();
                let r = Tensor::<1>::from_data(TensorData::new(returns.clone(), [b]), &autodiff);
                let value = critic.forward(ep.graph.clone().detach(), ep.first_context.clone());
                let base = match (config.baseline, &baseline_net) {
                    (Baseline::GreedyRollout, Some(bn)) => {
                        let mut benvs = envs_for(&problems, env_config);
                        rollout::run(bn, &mut benvs, Decode::Greedy, device);
                        let br = shares(&benvs, &problems);
                        Tensor::<1>::from_data(TensorData::new(br, [b]), &autodiff)
                    }
                    _ => value.clone().detach(),
                };
                // Advantages normalized per batch (zero mean, unit spread): the returns'
                // scale varies with the instances, and so would the step size.
                let advantage = (r.clone() - base).detach();
                let centred = advantage.clone() - advantage.clone().mean().expand([b]);
                let spread = centred
                    .clone()
                    .powi_scalar(2)
                    .mean()
                    .sqrt()
                    .add_scalar(1e-6);
                let advantage = centred / spread.expand([b]);
                let warming = config.baseline == Baseline::Critic
                    && state.reinforce_steps < config.critic_warmup;
                let actor = (advantage * ep.log_prob).mean().neg();
                let critic_loss = (value - r).powi_scalar(2).mean();
                let loss = actor + critic_loss;
                let v = scalar(&loss);
                let mut grads = loss.backward();
                let g_net = GradientsParams::from_module(&mut grads, &net);
                let g_critic = GradientsParams::from_module(&mut grads, &critic);
                if !warming {
                    net = opt_net.step(config.reinforce_learning_rate, net, g_net);
                }
                critic = opt_critic.step(config.learning_rate, critic, g_critic);
                state.reinforce_steps += 1;
                (v, mean(&returns))
            };
            state.step += 1;
            state.instances += config.batch as u64;
            let elapsed = start.elapsed().as_secs_f64();
            if phase == "imitation" {
                state.seconds_imitation += elapsed;
            } else {
                state.seconds_reinforce += elapsed;
            }
            let mut row = LogRow {
                phase: phase.to_string(),
                step: state.step,
                seconds: state.seconds_imitation + state.seconds_reinforce,
                instances: state.instances,
                loss: loss_value,
                train_return,
                validation_return: None,
                validation_vs_greedy: None,
                u4r60_circles: None,
            };
            let last = spent(&state) >= budget;
            if state.step % config.validate_every == 0 || last {
                let (share, vs_greedy) = validation.score(&net, env_config, device);
                row.validation_return = Some(share);
                row.validation_vs_greedy = Some(vs_greedy);
                row.u4r60_circles = Some(field.restored(&net.to_weights())?);
                if share > state.best_validation {
                    state.best_validation = share;
                    export(&net, out)?;
                    baseline_net = Some(net.valid());
                    let p = dir.checkpoint("best-actor.bpk");
                    net.clone()
                        .save_file(&p)
                        .map_err(|e| io(format!("{e:?}"), &p))?;
                }
            }
            progress.update(spent(&state), &row);
            let validated = row.validation_return.is_some();
            state.log.push(row);
            // After the push: a resumed run's log then holds this step's row too.
            if validated {
                checkpoint(&dir, &net, &critic, &opt_net, &opt_critic, &state)?;
            }
            write_log(&state.log, &dir.file("train.csv"))?;
        }
    }
    let runs = [("this run", state.log.as_slice())];
    crate::curve::plot(&runs, &dir.file("curve.svg"))?;
    crate::curve::plot_field(&runs, &field.references, &dir.file("u4r60.svg"))?;
    Ok(state.log)
}

fn record_error(p: PathBuf) -> impl FnOnce(burn::store::RecordError) -> String {
    move |e| io(format!("{e:?}"), &p)
}

/// Writes `dir/checkpoint/`: `actor.bpk`, `critic.bpk`, `adam-actor.bpk`,
/// `adam-critic.bpk` and `state.json`.
pub(crate) fn checkpoint<A: Module, C: Module, S: Serialize>(
    dir: &RunDir,
    net: &A,
    critic: &C,
    opt_net: &ModuleOptimizer,
    opt_critic: &ModuleOptimizer,
    state: &S,
) -> Result<(), String> {
    let p = dir.checkpoint("actor.bpk");
    net.clone().save_file(&p).map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("critic.bpk");
    critic
        .clone()
        .save_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-actor.bpk");
    opt_net.save(&p).map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-critic.bpk");
    opt_critic.save(&p).map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("state.json");
    let text = serde_json::to_string(state).map_err(|e| e.to_string())?;
    fs::write(&p, text).map_err(|e| io(e, &p))
}

/// Loads what [`checkpoint`] wrote over the run's modules, optimizers and state.
pub(crate) fn resume_into<A: Module, C: Module, S: serde::de::DeserializeOwned>(
    dir: &RunDir,
    net: &mut A,
    critic: &mut C,
    opt_net: &mut ModuleOptimizer,
    opt_critic: &mut ModuleOptimizer,
    state: &mut S,
) -> Result<(), String> {
    let p = dir.checkpoint("state.json");
    let text = fs::read_to_string(&p).map_err(|e| io(e, &p))?;
    *state = serde_json::from_str(&text).map_err(|e| io(e, &p))?;
    let p = dir.checkpoint("actor.bpk");
    *net = net
        .clone()
        .try_load_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("critic.bpk");
    *critic = critic
        .clone()
        .try_load_file(&p)
        .map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-actor.bpk");
    *opt_net = opt_net.clone().load(&p).map_err(record_error(p.clone()))?;
    let p = dir.checkpoint("adam-critic.bpk");
    *opt_critic = opt_critic
        .clone()
        .load(&p)
        .map_err(record_error(p.clone()))?;
    Ok(())
}

pub(crate) fn scalar(t: &Tensor<1>) -> f64 {
    t.clone()
        .into_data()
        .try_to_vec::<f32>()
        .ok()
        .and_then(|v| v.first().copied())
        .unwrap_or(f32::NAN) as f64
}

pub(crate) fn mean(v: &[f32]) -> f64 {
    v.iter().map(|&x| x as f64).sum::<f64>() / v.len().max(1) as f64
}
