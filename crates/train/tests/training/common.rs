//! What the trainer's tests share: a small network shape and deterministic inputs.

use sward_policy::contract::Shape;

/// A small network, quick to check at many sizes.
pub const SMALL: Shape = Shape {
    width: 16,
    heads: 4,
    layers: 2,
    feed_forward: 32,
    amount_hidden: 16,
    levels: 8,
};

/// Deterministic test inputs (an LCG; values in `[0, 1)`).
pub struct Inputs(pub u64);

impl Inputs {
    pub fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    pub fn values(&mut self, len: usize) -> Vec<f32> {
        (0..len).map(|_| self.next()).collect()
    }

    /// A mask `[batch x nodes]` with about a third of the nodes masked, node 0 never.
    pub fn mask(&mut self, batch: usize, nodes: usize) -> Vec<bool> {
        (0..batch * nodes)
            .map(|i| i % nodes == 0 || self.next() > 0.33)
            .collect()
    }

    /// A one-hot `[batch x nodes]` per row.
    pub fn one_hot(&mut self, batch: usize, nodes: usize) -> Vec<f32> {
        let mut out = vec![0.0; batch * nodes];
        for b in 0..batch {
            let j = ((self.next() * nodes as f32) as usize).min(nodes - 1);
            out[b * nodes + j] = 1.0;
        }
        out
    }
}
