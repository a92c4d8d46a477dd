//! Shared helpers of the integration tests: reading the reference CSV files and
//! comparing fields with the relative max-norm the tests state.
#![allow(dead_code)]

use sphm::app::config::Config;
use sphm::particles::Particles;
use std::path::{Path, PathBuf};

/// `reference/` of this repository.
pub fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("reference")
}

/// Whether the tests run under CI (the environment variable `CI` is set): there, data or
/// a tool that a test needs must be present, and a test that finds it absent fails
/// instead of skipping.
pub fn in_ci() -> bool {
    std::env::var_os("CI").is_some()
}

/// The preset of `example` under `profile`, by their names (`"shock-tube"`, `"sphm"`).
pub fn preset(example: &str, profile: &str) -> anyhow::Result<Config> {
    sphm::app::profiles::preset(
        sphm::app::profiles::example(example)?,
        sphm::app::profiles::profile(profile)?,
    )
}

/// A CSV file with a header row of column names and rows of numbers.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(path: &Path) -> Table {
        let mut rdr = csv::Reader::from_path(path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let header = rdr
            .headers()
            .expect("header row")
            .iter()
            .map(str::to_string)
            .collect();
        let rows = rdr
            .records()
            .map(|r| {
                r.expect("row")
                    .iter()
                    .map(|v| v.trim().parse::<f64>().expect("number"))
                    .collect()
            })
            .collect();
        Table { header, rows }
    }

    pub fn col(&self, name: &str) -> Vec<f64> {
        let k = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[k]).collect()
    }
}

/// max_i |a_i - b_i| / max_i |b_i| (absolute where b is all zero): the relative part of
/// `sphm::app::compare::max_diff`, the one metric of `sphm compare` and of the tests. A
/// NaN or an infinity in either (but for the very same infinity on both sides) gives an
/// infinite difference, so that no comparison passes with one in it.
pub fn rel_max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths differ");
    sphm::app::compare::max_diff(a, b).1
}

/// The column `name` (as in the step files) of the real particles of `p`.
pub fn field<const D: usize>(p: &Particles<D>, name: &str) -> Vec<f64> {
    let n = p.nrp;
    let component = |a: &[[f64; D]], d: usize| -> Vec<f64> {
        assert!(d < D, "field {name} of a {D}D state");
        a[..n].iter().map(|r| r[d]).collect()
    };
    match name {
        "x" => component(&p.x, 0),
        "y" => component(&p.x, 1),
        "z" => component(&p.x, 2),
        "v" | "vx" => component(&p.v, 0),
        "vy" => component(&p.v, 1),
        "vz" => component(&p.v, 2),
        "rho" => p.rho[..n].to_vec(),
        "p" => p.p[..n].to_vec(),
        "e" => p.e[..n].to_vec(),
        "hsml" => p.hsml[..n].to_vec(),
        other => panic!("unknown field {other}"),
    }
}

/// Compare every column of a reference step file with the port's state; returns the
/// worst relative difference and panics (naming step and field) beyond `tol`.
pub fn assert_step_matches<const D: usize>(
    p: &Particles<D>,
    reference: &Path,
    step: usize,
    tol: f64,
) -> f64 {
    let t = Table::read(reference);
    assert_eq!(t.rows.len(), p.nrp, "step {step}: particle count");
    let mut worst = 0.0f64;
    for name in &t.header {
        let d = rel_max_diff(&field(p, name), &t.col(name));
        assert!(
            d <= tol,
            "step {step}, field {name}: max|port - ref|/max|ref| = {d:e} > {tol:e} ({})",
            reference.display()
        );
        worst = worst.max(d);
    }
    worst
}

/// The `sphm` binary run with `args`, its output.
pub fn cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args(args)
        .output()
        .expect("runs")
}

/// Send `sig` (`-INT`, `-TERM`, ...) to `child`.
pub fn signal(child: &std::process::Child, sig: &str) {
    let ok = std::process::Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}
