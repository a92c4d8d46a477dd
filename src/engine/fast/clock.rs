//! Ports no original routine: where a step's time goes, pass by pass (`sphm run
//! --pass-times`).
//!
//! Input: laps named by the step's passes, in their order. Output: each pass's wall time
//! over the run, in its first lap's order. Off (one branch a lap, no clock read) unless
//! asked for; the laps change no number of the run.

use std::time::Instant;

/// The wall time of each pass of the engine's step, summed over the steps.
#[derive(Clone, Debug, Default)]
pub struct PassClock {
    /// The last lap's end, when on.
    last: Option<Instant>,
    on: bool,
    /// Each pass's name and seconds, in the order of their first laps.
    pub totals: Vec<(&'static str, f64)>,
}

impl PassClock {
    /// A clock that times the passes when `on`.
    pub fn new(on: bool) -> Self {
        PassClock {
            on,
            ..Default::default()
        }
    }

    /// Start a step's laps.
    #[inline]
    pub fn start(&mut self) {
        if self.on {
            self.last = Some(Instant::now());
        }
    }

    /// The time since the last lap (or the step's start) to `pass`.
    #[inline]
    pub fn lap(&mut self, pass: &'static str) {
        if let Some(t0) = self.last {
            let now = Instant::now();
            let s = (now - t0).as_secs_f64();
            match self.totals.iter_mut().find(|(n, _)| *n == pass) {
                Some((_, t)) => *t += s,
                None => self.totals.push((pass, s)),
            }
            self.last = Some(now);
        }
    }
}

/// The passes' table: pass, seconds, microseconds a step, share of the step.
pub fn pass_table(totals: &[(&'static str, f64)], steps: usize) -> String {
    use std::fmt::Write as _;
    let all: f64 = totals.iter().map(|(_, t)| t).sum();
    let mut s = String::from("| pass | s | us a step | share |\n|---|---:|---:|---:|\n");
    for (name, t) in totals.iter().chain([&("step", all)]) {
        let _ = writeln!(
            s,
            "| {name} | {t:.3} | {:.1} | {:.1} % |",
            1e6 * t / steps.max(1) as f64,
            100.0 * t / all.max(f64::MIN_POSITIVE)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_idle_clock_records_nothing_and_a_running_one_each_pass_once() {
        let mut off = PassClock::new(false);
        off.start();
        off.lap("a");
        assert!(off.totals.is_empty());
        let mut on = PassClock::new(true);
        for _ in 0..3 {
            on.start();
            on.lap("a");
            on.lap("b");
            on.lap("a");
        }
        let names: Vec<_> = on.totals.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["a", "b"]);
        assert!(on.totals.iter().all(|(_, t)| *t >= 0.0));
        let table = pass_table(&on.totals, 3);
        assert_eq!(table.lines().count(), 2 + 3, "{table}");
        assert!(table.contains("| step |"), "{table}");
    }
}
