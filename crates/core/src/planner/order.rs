//! A float in IEEE 754's total order (`f64::total_cmp`), so that the planners' queues and
//! rankings of scores and costs derive their order instead of spelling it out.

/// `f64` ordered by [`f64::total_cmp`]: NaN after every number, -0 before +0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Total(pub f64);

impl Ord for Total {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl PartialOrd for Total {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Total {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}

impl Eq for Total {}
