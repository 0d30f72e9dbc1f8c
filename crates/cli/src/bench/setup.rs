//! What the bench's report says about the run itself, below the run and its reports.

/// What the report says about the run itself.
#[derive(Debug, Clone)]
pub(crate) struct Setup {
    pub(crate) command: String,
    pub(crate) threads: usize,
    pub(crate) available: usize,
    pub(crate) cpu: Option<String>,
    pub(crate) planners: Vec<String>,
    pub(crate) skipped: Vec<String>,
    pub(crate) uavs: Vec<usize>,
    pub(crate) regions: Vec<usize>,
    pub(crate) workloads: Option<Vec<u32>>,
    pub(crate) instances: u64,
    pub(crate) iterations: u32,
    pub(crate) restarts: u32,
    /// The time limits of the searching planners, none without `--time-limit`.
    pub(crate) time_limits: Vec<f64>,
    /// The column generation's time limit an instance, `None` for the Lagrangian bound.
    pub(crate) bound_time_limit: Option<f64>,
    pub(crate) grid: bool,
    /// The airframe preset the grid flies (`--airframe`), if any.
    pub(crate) airframe: Option<&'static str>,
    /// The no-fly zones of every generated field (`--no-fly`).
    pub(crate) no_fly: usize,
}
