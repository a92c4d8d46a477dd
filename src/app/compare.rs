//! Ports no original routine: `sphm compare`: step-by-step, field-by-field differences
//! between two runs, or between a run and SPHM's MAT-file of results.
//!
//! Not a port of an original routine: it is the cross-check a SPHM user does by hand
//! (load the `.mat` of `save_output.m`, plot against the port). Inputs: two sources, each
//! a run directory of this port (`time.csv` and `step_NNNNN.csv`) or an SPHM result file
//! ([`SphmResults`]). Output: for every step both hold and every field both hold, the
//! max absolute difference max_i |a_i - b_i| and the relative one
//! max_i |a_i - b_i| / max_i |b_i| (b the second source, the reference; absolute where
//! b is all zero), plus the same for the time; the check fails when a relative
//! difference exceeds the tolerance.

use crate::app::save_output::SphmResults;
use anyhow::{anyhow, bail, Context, Result};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The default `--tol` of `sphm compare`: the golden tests' step-by-step tolerance.
pub const DEFAULT_TOL: f64 = 1e-10;

/// One side of a comparison.
pub enum Source {
    /// A run directory of this port.
    Run {
        dir: PathBuf,
        /// step -> t, from `time.csv`.
        times: BTreeMap<usize, f64>,
    },
    /// An SPHM result file; step k is column k.
    Mat { path: PathBuf, results: SphmResults },
}

impl Source {
    /// A run directory.
    pub fn run_dir(dir: &Path) -> Result<Source> {
        let path = dir.join(crate::app::output::TIME_FILE);
        let mut rdr = csv::Reader::from_path(&path).with_context(|| {
            format!(
                "cannot read {}: is {} a run directory?",
                path.display(),
                dir.display()
            )
        })?;
        let mut times = BTreeMap::new();
        for (k, row) in rdr.records().enumerate() {
            let row = row.with_context(|| format!("{}: row {}", path.display(), k + 2))?;
            let step = row.get(0).and_then(|s| s.parse::<usize>().ok());
            let t = row.get(1).and_then(|s| s.parse::<f64>().ok());
            match (step, t) {
                (Some(step), Some(t)) => {
                    times.insert(step, t);
                }
                _ => bail!("{}: row {} is not `step,t,dt`", path.display(), k + 2),
            }
        }
        Ok(Source::Run {
            dir: dir.to_path_buf(),
            times,
        })
    }

    /// An SPHM MAT-file.
    pub fn mat(path: &Path) -> Result<Source> {
        Ok(Source::Mat {
            path: path.to_path_buf(),
            results: SphmResults::read(path)?,
        })
    }

    /// A run directory or (if it ends in `.mat`) a MAT-file.
    pub fn open(path: &Path) -> Result<Source> {
        if path.extension().is_some_and(|e| e == "mat") {
            Source::mat(path)
        } else {
            Source::run_dir(path)
        }
    }

    /// What to call this source in the report.
    pub fn label(&self) -> String {
        match self {
            Source::Run { dir, times } => {
                format!("run {} ({} saved steps)", dir.display(), times.len())
            }
            Source::Mat { path, results } => format!(
                "SPHM MAT-file {} ({} steps, {}D, {} particles)",
                path.display(),
                results.steps(),
                results.dim,
                results.nrp
            ),
        }
    }

    /// step -> t of every step this source holds.
    pub fn times(&self) -> BTreeMap<usize, f64> {
        match self {
            Source::Run { times, .. } => times.clone(),
            Source::Mat { results, .. } => results
                .t_hist
                .iter()
                .enumerate()
                .map(|(k, &t)| (k + 1, t))
                .collect(),
        }
    }

    /// The named fields of the real particles after `step`.
    pub fn fields(&self, step: usize) -> Result<Vec<(String, Vec<f64>)>> {
        match self {
            Source::Mat { results, .. } => Ok(results.step_fields(step)),
            Source::Run { dir, .. } => {
                let path = crate::app::output::step_path(dir, step);
                let mut rdr = csv::Reader::from_path(&path).with_context(|| {
                    format!(
                        "cannot read {} (compare reads the CSV step files: run with \
                         --format csv)",
                        path.display()
                    )
                })?;
                let header: Vec<String> = rdr.headers()?.iter().map(str::to_string).collect();
                let mut cols = vec![Vec::new(); header.len()];
                for (k, row) in rdr.records().enumerate() {
                    let row = row.with_context(|| format!("{}: row {}", path.display(), k + 2))?;
                    for (c, v) in row.iter().enumerate() {
                        let x = v.trim().parse::<f64>().map_err(|_| {
                            anyhow!("{}: row {}: {v:?} is not a number", path.display(), k + 2)
                        })?;
                        cols.get_mut(c)
                            .ok_or_else(|| {
                                anyhow!("{}: row {} is too long", path.display(), k + 2)
                            })?
                            .push(x);
                    }
                }
                Ok(header.into_iter().zip(cols).collect())
            }
        }
    }
}

/// The differences of one field at one step.
#[derive(Clone, Debug)]
pub struct FieldDiff {
    pub name: String,
    pub abs: f64,
    pub rel: f64,
}

/// The differences at one step (the first entry is the time, `t`).
#[derive(Clone, Debug)]
pub struct StepDiff {
    pub step: usize,
    pub t: f64,
    pub fields: Vec<FieldDiff>,
}

/// The result of a comparison.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub a: String,
    pub b: String,
    pub steps: Vec<StepDiff>,
    pub only_a: Vec<usize>,
    pub only_b: Vec<usize>,
    /// Fields of one source that the other does not have (not compared).
    pub not_compared: Vec<String>,
}

/// (max_i |a_i - b_i|, max_i |a_i - b_i| / max_i |b_i|): the one difference metric of
/// `sphm compare` and of the tests. `b` is the reference; the scale max |b_i| is taken
/// over its finite values (absolute where they are all zero). A value that is not finite
/// counts as infinitely far from anything but the very same infinity: a NaN on either
/// side, an infinity against a number or against the other infinity give an infinite
/// difference, so that no comparison passes with a NaN or an overflow in it. Slices of
/// different lengths are infinitely far apart too.
pub fn max_diff(a: &[f64], b: &[f64]) -> (f64, f64) {
    if a.len() != b.len() {
        return (f64::INFINITY, f64::INFINITY);
    }
    let mut diff = 0.0f64;
    let mut scale = 0.0f64;
    for (&x, &y) in a.iter().zip(b) {
        let d = if x == y {
            0.0
        } else if x.is_finite() && y.is_finite() {
            (x - y).abs()
        } else {
            f64::INFINITY
        };
        diff = diff.max(d);
        if y.is_finite() {
            scale = scale.max(y.abs());
        }
    }
    let rel = if scale > 0.0 { diff / scale } else { diff };
    (diff, rel)
}

/// The largest of `values`, a NaN counting as infinitely large (f64::max would drop it).
pub fn worst(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(
        0.0,
        |w, v| {
            if v.is_nan() {
                f64::INFINITY
            } else {
                w.max(v)
            }
        },
    )
}

/// Compare `a` with the reference `b` at every step both hold.
pub fn compare(a: &Source, b: &Source) -> Result<Comparison> {
    let ta = a.times();
    let tb = b.times();
    let common: Vec<usize> = ta.keys().filter(|k| tb.contains_key(k)).copied().collect();
    if common.is_empty() {
        bail!(
            "{} and {} have no step in common (steps {:?} and {:?})",
            a.label(),
            b.label(),
            ta.keys().collect::<Vec<_>>(),
            tb.keys().collect::<Vec<_>>()
        );
    }
    let mut steps = Vec::new();
    let mut not_compared = Vec::new();
    // The columns of each source's first common step, which every step must have.
    let mut columns: [Option<Vec<String>>; 2] = [None, None];
    for &k in &common {
        let fa = a.fields(k)?;
        let fb = b.fields(k)?;
        for (side, (src, f)) in [(a, &fa), (b, &fb)].into_iter().enumerate() {
            let names: Vec<String> = f.iter().map(|(n, _)| n.clone()).collect();
            match &columns[side] {
                None => columns[side] = Some(names),
                Some(first) if *first != names => bail!(
                    "{}: step {k} has the fields {names:?}, its step {} has {first:?}: \
                     a damaged or foreign step file",
                    src.label(),
                    common[0]
                ),
                Some(_) => {}
            }
        }
        let (t_a, t_b) = (ta[&k], tb[&k]);
        let (abs, rel) = max_diff(&[t_a], &[t_b]);
        let mut fields = vec![FieldDiff {
            name: "t".into(),
            abs,
            rel,
        }];
        for (name, va) in &fa {
            let Some((_, vb)) = fb.iter().find(|(n, _)| n == name) else {
                if !not_compared.contains(name) {
                    not_compared.push(name.clone());
                }
                continue;
            };
            if va.len() != vb.len() {
                bail!(
                    "step {k}, field {name}: {} has {} particles, {} has {}",
                    a.label(),
                    va.len(),
                    b.label(),
                    vb.len()
                );
            }
            let (abs, rel) = max_diff(va, vb);
            fields.push(FieldDiff {
                name: name.clone(),
                abs,
                rel,
            });
        }
        for (name, _) in &fb {
            if !fa.iter().any(|(n, _)| n == name) && !not_compared.contains(name) {
                not_compared.push(name.clone());
            }
        }
        steps.push(StepDiff {
            step: k,
            t: t_b,
            fields,
        });
    }
    Ok(Comparison {
        a: a.label(),
        b: b.label(),
        steps,
        only_a: ta.keys().filter(|k| !tb.contains_key(k)).copied().collect(),
        only_b: tb.keys().filter(|k| !ta.contains_key(k)).copied().collect(),
        not_compared,
    })
}

impl Comparison {
    /// The largest relative difference of any field at any step.
    pub fn worst_rel(&self) -> f64 {
        worst(
            self.steps
                .iter()
                .flat_map(|s| s.fields.iter().map(|f| f.rel)),
        )
    }

    /// The report: one line per step with `abs rel` per field, then the worst per field
    /// and the verdict against `tol`.
    pub fn report(&self, tol: f64) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "a: {}\nb: {} (reference)", self.a, self.b);
        let _ = writeln!(
            s,
            "{} common steps; per field: max|a-b|  max|a-b|/max|b|",
            self.steps.len()
        );
        // Every field of any step, in the order they first appear; a step that lacks one
        // shows "-" there.
        let mut names: Vec<String> = Vec::new();
        for st in &self.steps {
            for f in &st.fields {
                if !names.contains(&f.name) {
                    names.push(f.name.clone());
                }
            }
        }
        let field = |st: &StepDiff, n: &str| st.fields.iter().find(|f| f.name == n).cloned();
        let mut head = format!("{:>6} {:>12}", "step", "t");
        for n in &names {
            let _ = write!(head, " | {:>8} {:>8}", format!("{n} abs"), "rel");
        }
        let _ = writeln!(s, "{head}");
        for st in &self.steps {
            let _ = write!(s, "{:>6} {:>12.6e}", st.step, st.t);
            for n in &names {
                match field(st, n) {
                    Some(f) => {
                        let _ = write!(s, " | {:>8.1e} {:>8.1e}", f.abs, f.rel);
                    }
                    None => {
                        let _ = write!(s, " | {:>8} {:>8}", "-", "-");
                    }
                }
            }
            let _ = writeln!(s);
        }
        let _ = write!(s, "{:>19}", "worst");
        for n in &names {
            let abs = worst(
                self.steps
                    .iter()
                    .filter_map(|st| field(st, n))
                    .map(|f| f.abs),
            );
            let rel = worst(
                self.steps
                    .iter()
                    .filter_map(|st| field(st, n))
                    .map(|f| f.rel),
            );
            let _ = write!(s, " | {abs:>8.1e} {rel:>8.1e}");
        }
        let _ = writeln!(s);
        if !self.not_compared.is_empty() {
            let _ = writeln!(
                s,
                "not in both, not compared: {}",
                self.not_compared.join(", ")
            );
        }
        if !self.only_a.is_empty() || !self.only_b.is_empty() {
            let _ = writeln!(
                s,
                "steps only in a: {}; only in b: {} (not compared)",
                ranges(&self.only_a),
                ranges(&self.only_b)
            );
        }
        let worst = self.worst_rel();
        let verdict = if worst <= tol { "OK" } else { "FAIL" };
        let _ = writeln!(
            s,
            "{verdict}: worst relative difference {worst:.3e} {} tol {tol:e}",
            if worst <= tol { "<=" } else { ">" }
        );
        s
    }
}

/// Sorted step numbers as `1..=5, 8, 10..=12` (`none` when empty).
pub fn ranges(steps: &[usize]) -> String {
    if steps.is_empty() {
        return "none".into();
    }
    let mut parts = Vec::new();
    let mut start = steps[0];
    let mut prev = steps[0];
    for &k in &steps[1..] {
        if k != prev + 1 {
            parts.push((start, prev));
            start = k;
        }
        prev = k;
    }
    parts.push((start, prev));
    parts
        .iter()
        .map(|&(a, b)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}..={b}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_compress_runs_of_steps() {
        assert_eq!(ranges(&[]), "none");
        assert_eq!(ranges(&[3]), "3");
        assert_eq!(ranges(&[1, 2, 3, 5, 7, 8]), "1..=3, 5, 7..=8");
    }

    #[test]
    fn max_diff_is_relative_to_the_reference_and_nan_safe() {
        assert_eq!(max_diff(&[1.0, 3.0], &[1.0, 4.0]), (1.0, 0.25));
        assert_eq!(max_diff(&[1e-3], &[0.0]), (1e-3, 1e-3));
        assert_eq!(max_diff(&[f64::NAN], &[1.0]).1, f64::INFINITY);
        assert_eq!(max_diff(&[1.0], &[f64::NAN]).1, f64::INFINITY);
        assert_eq!(max_diff(&[f64::NAN], &[f64::NAN]).1, f64::INFINITY);
        // An overflow in one run is no agreement, even against an overflow in the other.
        assert_eq!(
            max_diff(&[f64::INFINITY, 1.0], &[2.0, 1.0]).1,
            f64::INFINITY
        );
        assert_eq!(
            max_diff(&[f64::INFINITY], &[f64::NEG_INFINITY]).1,
            f64::INFINITY
        );
        assert_eq!(
            max_diff(&[f64::INFINITY, 2.0], &[f64::INFINITY, 2.0]),
            (0.0, 0.0)
        );
        assert_eq!(max_diff(&[1.0], &[1.0, 2.0]).1, f64::INFINITY);
        assert_eq!(worst([1.0, f64::NAN, 2.0]), f64::INFINITY);
        assert_eq!(worst([1.0, 3.0, 2.0]), 3.0);
    }
}
