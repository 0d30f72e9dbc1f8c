//! A fleet training run resumes from its checkpoint: the second run continues at the step
//! after the first run's last, its log keeps every row of the first (the validated step
//! the checkpoint was written at included), and the steps run on without a gap.

use sward_train::fleet::training::{train, FleetTrainConfig};
use sward_train::training::{LogRow, Progress};

struct Quiet;

impl Progress for Quiet {
    fn phase(&mut self, _: &str, _: f64) {}
    fn update(&mut self, _: f64, _: &LogRow) {}
}

#[test]
fn a_fleet_run_resumes_where_it_stopped() {
    let out = std::env::temp_dir().join(format!("sward-fleet-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let device = sward_train::device::by_name("cpu").expect("the CPU device");
    let mut config = FleetTrainConfig {
        width: 16,
        heads: 2,
        feed_forward: 32,
        amount_hidden: 16,
        batch: 4,
        validation_per_scenario: 1,
        validate_every: 1,
        minutes: 0.002,
        ..FleetTrainConfig::default()
    };
    let first = train(&config, &out, false, &device, &mut Quiet).expect("trains");
    config.minutes = 0.02;
    let second = train(&config, &out, true, &device, &mut Quiet).expect("resumes");
    let steps = |log: &[LogRow]| log.iter().map(|r| r.step).collect::<Vec<_>>();
    assert!(
        second.len() > first.len(),
        "the resumed run trained no step"
    );
    assert_eq!(
        steps(&second)[..first.len()],
        steps(&first)[..],
        "rows were lost"
    );
    let all = steps(&second);
    assert!(
        all.windows(2).all(|w| w[1] == w[0] + 1),
        "the steps have a gap: {all:?}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
