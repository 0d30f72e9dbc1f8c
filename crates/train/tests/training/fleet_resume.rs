//! A fleet training run resumes from its checkpoint: the second run continues at the step
//! after the first run's last, its log keeps every row of the first (the validated step
//! the checkpoint was written at included), and the steps run on without a gap. Its best
//! checkpoint writes the same graphs again without training (`--export-best`).

use sward_train::fleet::training::{export_best, train, FleetTrainConfig};
use sward_train::log::LogRow;
use sward_train::trainer::Progress;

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
    // The second run's budget lies a second past what the first spent, however slow the
    // machine (a starved first step outlasted a fixed budget): it has steps to train.
    let spent_s = first.last().map_or(0.0, |row| row.seconds);
    config.minutes = (spent_s + 1.0) / 60.0;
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

    // The graphs were written at the best validation; the best checkpoint gives them back.
    let graphs = sward_policy::fleet_contract::FILES;
    let read = |name: &str| std::fs::read(out.join(name)).expect("a graph was written");
    let written: Vec<Vec<u8>> = graphs.iter().map(|g| read(g)).collect();
    for g in graphs {
        std::fs::remove_file(out.join(g)).expect("removes");
    }
    let model = export_best(&out, &device).expect("exports from the best checkpoint");
    assert_eq!(model.name, config.model);
    let again: Vec<Vec<u8>> = graphs.iter().map(|g| read(g)).collect();
    assert!(
        again == written,
        "the best checkpoint's graphs differ from those written"
    );
    let _ = std::fs::remove_dir_all(&out);
}
