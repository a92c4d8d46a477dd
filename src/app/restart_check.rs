//! What a restart continues, checked against its restart data before anything is
//! changed: the saved-steps index `time.csv`, the bodies' record `bodies.csv` and the
//! last saved step's files. Ports no routine of either original.
//!
//! Input: a run directory's `time.csv` and `bodies.csv` texts, the restart data's step,
//! time, step size and save interval, the number of bodies. Output: the records kept up
//! to the restart's step (the last step's lines rebuilt from the restart data where they
//! are missing), or an error naming the file, the steps it lacks and what to do.
//!
//! - `time.csv` must list, in order, every step up to the restart's that the run saved
//!   whatever happened to it: each multiple of the save interval (the last step of a
//!   part of the run and a stopped run's step are saved too, so more lines may be there),
//!   and the restart's own step at the restart's time;
//! - `bodies.csv` must hold one line per body of each step `time.csv` lists;
//! - the last saved step's file must be whole: it is rebuilt from the restart data
//!   (which holds that state exactly) where it is not ([`crate::app::output`]).

use anyhow::{bail, Result};
use std::collections::BTreeMap;

/// The restart's step: its number, time and step size, and the run's save interval.
#[derive(Clone, Copy, Debug)]
pub struct RestartPoint {
    pub its: usize,
    pub t: f64,
    pub save_every: usize,
    /// The step before the run's first (`tip.nstart`).
    pub nstart: usize,
}

/// The kept lines of `time.csv` (header first) and the steps they list.
#[derive(Clone, Debug, Default)]
pub struct KeptIndex {
    pub text: String,
    pub steps: Vec<(usize, f64)>,
}

/// Steps named in a message, at most this many.
const NAMED_STEPS: usize = 8;

/// The first [`NAMED_STEPS`] of `steps` as text, and how many more of `total` there are.
fn step_list(steps: &[usize], total: usize) -> String {
    let mut s: Vec<String> = steps
        .iter()
        .take(NAMED_STEPS)
        .map(|k| k.to_string())
        .collect();
    if total > s.len() {
        s.push(format!("and {} more", total - s.len()));
    }
    s.join(", ")
}

/// The multiples of `every` in `first..its` (`first` >= 1) that `steps` (sorted) lacks:
/// the first [`NAMED_STEPS`] of them, and how many in all.
fn missing_multiples(
    steps: &[usize],
    first: usize,
    its: usize,
    every: usize,
) -> (Vec<usize>, usize) {
    let below = |n: usize| n.saturating_sub(1) / every;
    let expected = below(its).saturating_sub(below(first));
    let present = steps
        .iter()
        .filter(|&&k| k >= first && k < its && k % every == 0)
        .count();
    let missing = expected.saturating_sub(present);
    let mut named = Vec::new();
    let mut m = first.div_ceil(every) * every;
    // (Each turn passes a listed step or names a missing one: the loop is as short as
    // the file.)
    while m < its && named.len() < missing.min(NAMED_STEPS) {
        if steps.binary_search(&m).is_err() {
            named.push(m);
        }
        m += every;
    }
    (named, missing)
}

/// The lines of `time.csv` up to the restart's step, checked (see the module doc);
/// `last_line` is the restart's own step's line, as the restart data says.
pub fn check_time_csv(
    text: &str,
    header: &str,
    at: RestartPoint,
    last_line: &str,
) -> Result<KeptIndex> {
    let mut kept = KeptIndex {
        text: format!("{header}\n"),
        steps: Vec::new(),
    };
    for line in text.split_inclusive('\n') {
        if line.trim_end() == header {
            continue;
        }
        let cols: Vec<&str> = line.trim_end().split(',').collect();
        let (Some(step), Some(t)) = (
            cols.first().and_then(|s| s.parse::<usize>().ok()),
            cols.get(1).and_then(|s| s.parse::<f64>().ok()),
        ) else {
            continue;
        };
        // (A line cut short by a kill, and the steps after the restart's, are dropped.)
        if !line.ends_with('\n') || cols.len() != 3 || step > at.its {
            continue;
        }
        if kept.steps.last().is_some_and(|&(k, _)| k >= step) {
            bail!(
                "time.csv lists step {step} after step {}: it is not the index of one run",
                kept.steps.last().map_or(0, |s| s.0)
            );
        }
        kept.text.push_str(line);
        kept.steps.push((step, t));
    }
    match kept.steps.last() {
        Some(&(k, t)) if k == at.its => {
            // (time.csv's numbers read back to the doubles written.)
            if t.to_bits() != at.t.to_bits() {
                bail!(
                    "time.csv has step {k} at t = {t}, restart.bin at t = {}: they are not \
                     of one run",
                    at.t
                );
            }
        }
        _ => {
            // The restart's own line: the restart data says what it was.
            kept.text.push_str(last_line);
            kept.steps.push((at.its, at.t));
        }
    }
    let steps: Vec<usize> = kept.steps.iter().map(|s| s.0).collect();
    let every = at.save_every.max(1);
    let (named, missing) = missing_multiples(&steps, at.nstart + 1, at.its, every);
    if missing > 0 {
        let interval = match every {
            1 => "every step".to_string(),
            n => format!("every {n}-th step"),
        };
        bail!(
            "time.csv lacks {missing} of the saved steps up to step {} (the run saves \
             {interval}): {}; restart.bin holds step {} alone, so they cannot be rebuilt: \
             restore time.csv, or run the case again",
            at.its,
            step_list(&named, missing),
            at.its
        );
    }
    Ok(kept)
}

/// The lines of `bodies.csv` for the steps of `index`, one per body of `bodies` each;
/// the restart's own step's lines are `last_lines` where they are missing.
pub fn check_bodies_csv(
    text: &str,
    header: &str,
    index: &KeptIndex,
    bodies: usize,
    last_lines: &str,
) -> Result<String> {
    let its = index.steps.last().map_or(0, |s| s.0);
    let mut by_step: BTreeMap<usize, String> = BTreeMap::new();
    let mut counts: BTreeMap<usize, usize> = BTreeMap::new();
    for line in text.split_inclusive('\n') {
        if line.trim_end() == header || !line.ends_with('\n') {
            continue;
        }
        let Some(step) = line.split(',').next().and_then(|s| s.parse::<usize>().ok()) else {
            continue;
        };
        if step <= its {
            by_step.entry(step).or_default().push_str(line);
            *counts.entry(step).or_default() += 1;
        }
    }
    if counts.get(&its).copied().unwrap_or(0) == 0 {
        by_step.insert(its, last_lines.to_string());
        counts.insert(its, bodies);
    }
    let wrong: Vec<usize> = index
        .steps
        .iter()
        .map(|s| s.0)
        .filter(|k| counts.get(k).copied().unwrap_or(0) != bodies)
        .collect();
    if !wrong.is_empty() {
        bail!(
            "bodies.csv lacks lines of {} of the {} saved steps that time.csv lists ({bodies} \
             a step, one per body): steps {}; restart.bin holds step {its} alone, so \
             they cannot be rebuilt: restore bodies.csv, or run the case again",
            wrong.len(),
            index.steps.len(),
            step_list(&wrong, wrong.len())
        );
    }
    let mut kept = format!("{header}\n");
    for (k, _) in &index.steps {
        kept.push_str(&by_step[k]);
    }
    Ok(kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(its: usize, every: usize) -> RestartPoint {
        RestartPoint {
            its,
            t: its as f64 * 0.5,
            save_every: every,
            nstart: 0,
        }
    }

    fn index(steps: &[usize]) -> String {
        let mut s = "step,t,dt\n".to_string();
        for k in steps {
            s.push_str(&format!("{k},{:?},0.5\n", *k as f64 * 0.5));
        }
        s
    }

    #[test]
    fn every_saved_step_up_to_the_restart_s_must_be_listed() {
        let kept = check_time_csv(&index(&[2, 4, 5, 6, 8]), "step,t,dt", point(6, 2), "").unwrap();
        assert_eq!(
            kept.steps.iter().map(|s| s.0).collect::<Vec<_>>(),
            [2, 4, 5, 6]
        );
        // The restart's own line is rebuilt.
        let kept =
            check_time_csv(&index(&[2, 4]), "step,t,dt", point(6, 2), "6,3.0,0.5\n").unwrap();
        assert!(kept.text.ends_with("6,3.0,0.5\n"), "{}", kept.text);
        // Lines cut out are named.
        let e = check_time_csv(&index(&[2, 8]), "step,t,dt", point(10, 2), "").unwrap_err();
        assert!(e.to_string().contains("lacks 2 of the saved steps"), "{e}");
        assert!(e.to_string().contains(": 4, 6;"), "{e}");
        let e = check_time_csv("", "step,t,dt", point(10, 1), "").unwrap_err();
        assert!(e.to_string().contains("lacks 9"), "{e}");
    }

    #[test]
    fn the_bodies_lines_of_every_listed_step_must_be_there() {
        let kept = check_time_csv(&index(&[1, 2, 3]), "step,t,dt", point(3, 1), "").unwrap();
        let body = |k: usize| format!("{k},0,1,0,0,0,0,0,0\n");
        let all: String = (1..=3).map(body).collect();
        assert_eq!(
            check_bodies_csv(&all, "h", &kept, 1, "x").unwrap(),
            format!("h\n{all}")
        );
        // The last step's lines rebuilt, an earlier step's missing lines named.
        let two: String = (1..=2).map(body).collect();
        assert!(check_bodies_csv(&two, "h", &kept, 1, &body(3)).is_ok());
        let e = check_bodies_csv(&body(1), "h", &kept, 1, &body(3)).unwrap_err();
        assert!(e.to_string().contains("steps 2;"), "{e}");
    }
}
