//! The energy model of docs/MODEL.md: seed mass and task energy per circle, and the
//! load-dependent flight energy per metre of Dorling et al. (the paper's Eq. 4-5).

use crate::model::Physics;

impl Physics {
    /// `sqrt(g^3 / (2 rho varsigma h))`, the load-independent factor of `f(L)`.
    pub fn flight_factor(&self) -> f64 {
        (self.gravity.powi(3) / (2.0 * self.air_density * self.rotor_area_m2 * self.rotors as f64))
            .sqrt()
    }

    /// Flight energy per metre with `load_kg` of seed on board:
    /// `f(L) = (M + L)^{3/2} sqrt(g^3 / (2 rho varsigma h))` J/m.
    pub fn flight_j_per_m(&self, load_kg: f64) -> f64 {
        flight_j_per_m(self.tare_kg, self.flight_factor(), load_kg)
    }

    /// Seed mass per circle of a region: `q = kappa (1 + l)^gamma` kg.
    pub fn seed_kg_per_circle_at(&self, degradation: f64) -> f64 {
        // libm's pow: bit-identical on every target, unlike the platform's powf.
        self.seed_kg_per_circle * libm::pow(1.0 + degradation, self.gamma)
    }

    /// Task energy per circle: seeding `eta q` plus photography `e_ap`, in J.
    pub fn task_j_per_circle_at(&self, degradation: f64) -> f64 {
        self.task_j_for_seed(self.seed_kg_per_circle_at(degradation))
    }

    /// Task energy of a circle that takes `seed_kg` of seed: `eta q + e_ap`, in J.
    pub fn task_j_for_seed(&self, seed_kg: f64) -> f64 {
        self.seeding_j_per_kg * seed_kg + self.photo_j_per_circle
    }

    /// `f'(0) = 1.5 sqrt(M) sqrt(g^3 / (2 rho varsigma h))`: by convexity of `f`, no kilogram
    /// of seed costs less than this per metre it is carried.
    pub fn flight_slope_empty(&self) -> f64 {
        1.5 * self.tare_kg.sqrt() * self.flight_factor()
    }
}

/// `f(L)` from a precomputed factor; `x^{3/2}` as `x sqrt(x)`, which is correctly
/// rounded on every target (unlike `powf`), so planners agree across native and wasm32.
#[inline]
pub fn flight_j_per_m(tare_kg: f64, factor: f64, load_kg: f64) -> f64 {
    let mass = tare_kg + load_kg;
    mass * mass.sqrt() * factor
}

#[cfg(test)]
mod tests {
    use super::*;

    // The platform's pow computes the expected value: a second opinion beside libm's.
    #[allow(clippy::disallowed_methods)]
    #[test]
    fn empty_flight_matches_hand_computation() {
        let p = Physics::default();
        // 1.5^1.5 * sqrt(9.8^3 / (2 * 1.024 * 0.2 * 6))
        let expected = 1.5f64.powf(1.5) * (941.192f64 / 2.4576).sqrt();
        assert!((p.flight_j_per_m(0.0) - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn flight_energy_grows_with_load() {
        let p = Physics::default();
        assert!(p.flight_j_per_m(5.0) > p.flight_j_per_m(1.0));
    }
}
