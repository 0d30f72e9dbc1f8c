//! Choosing among a model's log-probabilities: the most probable allowed entry, or a draw
//! in proportion to them. Below both decoders (`decode`, `fleet_decode`) and the
//! trainer's rollouts, so that inference and training choose alike.

use sward_core::rng::SeededRng;

/// The most probable allowed entry.
pub fn argmax(log_probs: &[f32], allowed: &[bool]) -> usize {
    log_probs
        .iter()
        .zip(allowed)
        .enumerate()
        .filter(|(_, (_, &a))| a)
        .max_by(|a, b| a.1 .0.total_cmp(b.1 .0))
        .map_or(0, |(i, _)| i)
}

/// A draw among the allowed entries, in proportion to their probabilities.
pub fn sample(log_probs: &[f32], allowed: &[bool], rng: &mut SeededRng) -> usize {
    let weights: Vec<f64> = log_probs
        .iter()
        .zip(allowed)
        .map(|(&lp, &a)| if a { (lp as f64).exp() } else { 0.0 })
        .collect();
    let total: f64 = weights.iter().sum();
    if total <= 0.0 || !total.is_finite() {
        return argmax(log_probs, allowed);
    }
    let mut u = rng.unit() * total;
    for (i, w) in weights.iter().enumerate() {
        u -= w;
        if u <= 0.0 && *w > 0.0 {
            return i;
        }
    }
    argmax(log_probs, allowed)
}
