//! The BFPRL policy's training run: the knowledge-guided warm start (behaviour cloning of
//! the heuristic teacher's routes on the joint action), then actor-critic training (the
//! paper's Algorithm 1: Adam, learning rate 3e-4, gradient clipping 0.5, a critic or Kool
//! et al.'s greedy-rollout baseline), in the loop every model shares (`crate::trainer`):
//! a fixed validation set decoded greedily after every few steps (and the paper's U4-R60
//! curve of restored circles, [`crate::field`]), the best model kept and exported, a CSV
//! log, plotted curves, the config beside the weights and resumable checkpoints.

use std::fs;
use std::path::Path;
use std::sync::mpsc;

use burn::module::Module;
use burn::optim::GradientsParams;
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
use crate::log::LogRow;
use crate::model::{Critic, PolicyNet};
use crate::rollout::{self, Decode};
use crate::trainer::{
    io, mean, scalar, Learner, Phase, PhasePlan, Progress, RunState, Scores, StepResult, Stepped,
    Trainee,
};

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

/// The BFPRL policy's part of a run: behaviour cloning, then actor-critic training, the
/// batches made ahead on another thread.
struct Bfprl<'a> {
    config: &'a TrainConfig,
    /// The device validation and the greedy-rollout baseline run on (no autodiff).
    device: &'a Device,
    /// The training device (autodiff).
    autodiff: &'a Device,
    env_config: EnvConfig,
    validation: Validation,
    field: FieldCheck,
    /// The greedy-rollout baseline: the best policy so far.
    baseline_net: Option<PolicyNet>,
    batches: Option<mpsc::Receiver<Prepared>>,
    rng: SeededRng,
}

impl Bfprl<'_> {
    /// One behaviour-cloning step on `prepared`'s demonstrations.
    fn imitate(
        &self,
        mut learner: Learner<PolicyNet, Critic>,
        prepared: &Prepared,
        problems: &[Problem],
    ) -> (Learner<PolicyNet, Critic>, f64, f64) {
        let mut envs = envs_for(problems, self.env_config);
        let ep = rollout::run(
            &learner.net,
            &mut envs,
            Decode::Teacher(&prepared.demos),
            self.autodiff,
        );
        let decisions: usize = ep.decisions.iter().sum();
        let loss = ep.log_prob.sum().neg().div_scalar(decisions.max(1) as f32);
        let value = scalar(&loss);
        let grads = GradientsParams::from_grads(loss.backward(), &learner.net);
        learner.net = learner
            .opt_net
            .step(self.config.learning_rate, learner.net, grads);
        (learner, value, mean(&shares(&envs, problems)))
    }

    /// One actor-critic step on sampled episodes of `problems`.
    fn reinforce(
        &mut self,
        mut learner: Learner<PolicyNet, Critic>,
        problems: &[Problem],
        state: &RunState,
    ) -> (Learner<PolicyNet, Critic>, f64, f64) {
        let (config, autodiff) = (self.config, self.autodiff);
        let mut envs = envs_for(problems, self.env_config);
        let mut sample_rng = SeededRng::new(self.rng.next_u64());
        let ep = rollout::run(
            &learner.net,
            &mut envs,
            Decode::Sample(&mut sample_rng),
            autodiff,
        );
        let returns = shares(&envs, problems);
        let b = returns.len();
        let r = Tensor::<1>::from_data(TensorData::new(returns.clone(), [b]), autodiff);
        let value = learner
            .critic
            .forward(ep.graph.clone().detach(), ep.first_context.clone());
        let base = match (config.baseline, &self.baseline_net) {
            (Baseline::GreedyRollout, Some(bn)) => {
                let mut benvs = envs_for(problems, self.env_config);
                rollout::run(bn, &mut benvs, Decode::Greedy, self.device);
                let br = shares(&benvs, problems);
                Tensor::<1>::from_data(TensorData::new(br, [b]), autodiff)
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
        let warming =
            config.baseline == Baseline::Critic && state.reinforce_steps < config.critic_warmup;
        let actor = (advantage * ep.log_prob).mean().neg();
        let critic_loss = (value - r).powi_scalar(2).mean();
        let loss = actor + critic_loss;
        let v = scalar(&loss);
        let mut grads = loss.backward();
        let g_net = GradientsParams::from_module(&mut grads, &learner.net);
        let g_critic = GradientsParams::from_module(&mut grads, &learner.critic);
        if !warming {
            learner.net = learner
                .opt_net
                .step(config.reinforce_learning_rate, learner.net, g_net);
        }
        learner.critic = learner
            .opt_critic
            .step(config.learning_rate, learner.critic, g_critic);
        (learner, v, mean(&returns))
    }
}

impl Trainee for Bfprl<'_> {
    type Net = PolicyNet;
    type Critic = Critic;

    fn phases(&self) -> Vec<PhasePlan> {
        vec![
            PhasePlan {
                phase: Phase::Imitation,
                seconds: 60.0 * self.config.imitation_minutes,
                label: Phase::Imitation.name(),
            },
            PhasePlan {
                phase: Phase::Reinforce,
                seconds: 60.0 * self.config.reinforce_minutes,
                label: Phase::Reinforce.name(),
            },
        ]
    }

    fn validate_every(&self) -> u64 {
        self.config.validate_every
    }

    fn scores_untrained(&self) -> bool {
        false
    }

    fn start(&mut self, phase: Phase, step: u64) {
        self.batches = Some(producer(self.config, step, phase == Phase::Imitation));
        self.rng = SeededRng::new(self.config.seed ^ step ^ 0xac7);
    }

    fn step(
        &mut self,
        phase: Phase,
        learner: Learner<PolicyNet, Critic>,
        state: &RunState,
    ) -> StepResult<PolicyNet, Critic> {
        let Some(Ok(prepared)) = self.batches.as_ref().map(mpsc::Receiver::recv) else {
            return Err("the batch producer stopped".into());
        };
        let problems: Vec<Problem> = prepared.batch.instances.iter().map(Problem::new).collect();
        let (learner, loss, train_return) = match phase {
            Phase::Imitation => self.imitate(learner, &prepared, &problems),
            Phase::Reinforce => self.reinforce(learner, &problems, state),
        };
        let stepped = Stepped {
            loss,
            train_return,
            instances: self.config.batch as u64,
        };
        Ok((learner, stepped))
    }

    fn validate(&self, net: &PolicyNet) -> Result<Scores, String> {
        let (share, vs_greedy) = self.validation.score(net, self.env_config, self.device);
        Ok(Scores {
            share,
            vs_greedy,
            circles: self.field.restored(&net.to_weights())?,
        })
    }

    fn keep_best(&mut self, net: &PolicyNet, out: &Path) -> Result<(), String> {
        export(net, out)?;
        self.baseline_net = Some(net.valid());
        Ok(())
    }

    fn label(&self) -> &str {
        "this run"
    }

    fn references(&self) -> Vec<(&'static str, f64)> {
        self.field.references.clone()
    }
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
    let autodiff = device.clone().autodiff();
    autodiff.seed(config.seed);
    let shape = config.shape();
    let net = PolicyNet::new(&shape, &autodiff);
    let critic = Critic::new(shape.width, config.critic_hidden, &autodiff);
    let learner = Learner::new(net, critic, config.gradient_clip);
    let mut bfprl = Bfprl {
        config,
        device,
        autodiff: &autodiff,
        env_config: config.env(),
        validation: Validation::new(config.validation_per_size),
        field: FieldCheck::new(FIELD_INSTANCES),
        baseline_net: None,
        batches: None,
        rng: SeededRng::new(config.seed),
    };
    crate::trainer::train(&mut bfprl, learner, config, out, resume, progress)
}
