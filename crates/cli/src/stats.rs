//! `sward --stats`: after any command, one line on standard error with its wall time and
//! its peak resident memory (Linux's `VmHWM`), which `sward scale` reads of each run it
//! measures.

/// The start of the line, which a reader finds it by.
pub const PREFIX: &str = "sward: stats: ";

/// What one command used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub wall_s: f64,
    /// `None` where the system does not tell it (not Linux).
    pub peak_rss_bytes: Option<u64>,
}

impl Stats {
    /// This process's peak so far, after `wall_s` seconds.
    pub fn now(wall_s: f64) -> Self {
        let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
        Stats {
            wall_s,
            peak_rss_bytes: peak_resident_bytes(&status),
        }
    }

    /// The line `--stats` prints.
    pub fn line(&self) -> String {
        let peak = self
            .peak_rss_bytes
            .map_or_else(|| "unknown".to_string(), |b| b.to_string());
        format!("{PREFIX}wall_s={:.3} peak_rss_bytes={peak}", self.wall_s)
    }

    /// The stats of the last `--stats` line of `stderr`, if it holds one.
    pub fn parse(stderr: &str) -> Option<Self> {
        let line = stderr.lines().rev().find_map(|l| l.strip_prefix(PREFIX))?;
        let field = |name: &str| {
            line.split_whitespace()
                .find_map(|kv| kv.strip_prefix(name)?.strip_prefix('='))
        };
        Some(Stats {
            wall_s: field("wall_s")?.parse().ok()?,
            peak_rss_bytes: field("peak_rss_bytes")?.parse().ok(),
        })
    }
}

/// The `VmHWM` of a `/proc/PID/status` text, in bytes.
fn peak_resident_bytes(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let kib: u64 = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then_some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_is_read_from_the_status_in_bytes() {
        let status = "Name:\tsward\nVmPeak:\t  900 kB\nVmHWM:\t  1234 kB\nVmRSS:\t 1000 kB\n";
        assert_eq!(peak_resident_bytes(status), Some(1234 * 1024));
        assert_eq!(peak_resident_bytes("Name:\tsward\n"), None);
        assert_eq!(peak_resident_bytes("VmHWM:\t12 MB\n"), None);
    }

    #[test]
    fn the_line_reads_back_after_other_output() {
        let stats = Stats {
            wall_s: 1.5,
            peak_rss_bytes: Some(42),
        };
        let stderr = format!("sward: note: something\n{}\n", stats.line());
        assert_eq!(Stats::parse(&stderr), Some(stats));
        let unknown = Stats {
            wall_s: 2.0,
            peak_rss_bytes: None,
        };
        assert_eq!(Stats::parse(&unknown.line()), Some(unknown));
        assert_eq!(Stats::parse("sward: error: no such file\n"), None);
    }

    #[test]
    fn this_process_has_a_peak_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(Stats::now(0.0).peak_rss_bytes.is_some_and(|b| b > 0));
        }
    }
}
