//! Compensated summation (Neumaier's variant of Kahan's): the evaluator's totals carry
//! the rounding error of each addition along, so that a plan's objective is its exact
//! sum to within an ulp or two, whatever the order and the spread of the terms. A plain
//! running sum of one 1e21 term and 30,000 terms of 6.6e4 is off by up to 2e9, more
//! than the gap to a proven bound.

/// A running compensated sum.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ExactSum {
    sum: f64,
    /// The low-order parts that `sum` lost so far.
    lost: f64,
}

impl ExactSum {
    /// Adds `x`, keeping what the rounding of `sum + x` loses.
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.lost += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
    }

    /// The sum, its lost parts added back.
    pub fn value(&self) -> f64 {
        self.sum + self.lost
    }
}

/// The compensated sum of `terms`.
pub fn exact_sum(terms: impl IntoIterator<Item = f64>) -> f64 {
    let mut sum = ExactSum::default();
    for x in terms {
        sum.add(x);
    }
    sum.value()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One large term and many small ones: a plain sum loses every small term (each is
    /// half an ulp of 1e21, and rounding ties to the even 1e21), 2e9 in all; the
    /// compensated one is exact (the true sum is representable here).
    #[test]
    fn many_small_terms_after_a_large_one_sum_exactly() {
        let terms = std::iter::once(1e21).chain(std::iter::repeat_n(65_536.0, 30_000));
        let exact = 1e21 + 65_536.0 * 30_000.0;
        let plain: f64 = terms.clone().sum();
        assert_eq!(plain, 1e21, "the plain sum loses the small terms");
        assert_eq!(exact_sum(terms), exact);
    }

    /// Cancellation that a plain sum loses entirely.
    #[test]
    fn cancelling_terms_keep_the_small_one() {
        assert_eq!(exact_sum([1e16, 1.0, -1e16]), 1.0);
        assert_eq!(exact_sum([]), 0.0);
    }
}
