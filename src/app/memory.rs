//! Ports no original routine: whether a run's particles fit in this machine's memory:
//! checked with the configuration, before anything is built, so that a resolution too large
//! for the machine is an error naming its key instead of an allocation that aborts the
//! process.
//!
//! The estimate is a floor: the fluid particles a scene starts with (walls, virtual
//! particles and bodies add to them) times the fewest bytes a particle was measured to
//! take ([`MIN_BYTES_PER_PARTICLE`]), against the memory the kernel says is available
//! (`MemAvailable` + `SwapFree` of `/proc/meminfo`; where it does not say, against
//! [`UNKNOWN_MEMORY_CEILING`]). A run that passes may still be too large; one that fails
//! surely is.

use crate::app::config::Config;

/// Peak resident bytes per particle at the least, by dimension (1D, 2D, 3D): the
/// particle's fields and its share of the pair list. Measured (peak resident memory of
/// `sphm run ... --steps 1` over its particles): the 1D shock tube of 10^6 particles
/// 455 B; the 2D tank of 400 rows 630 B (literal port) and 1240 B (engine), the water
/// column of 400 across 1300 B; the 3D tank of 50 rows 2900 B.
pub const MIN_BYTES_PER_PARTICLE: [f64; 3] = [400.0, 600.0, 2000.0];

/// The memory assumed where the kernel does not say (bytes): more than one machine has.
pub const UNKNOWN_MEMORY_CEILING: f64 = 1e15;

/// Bytes in a gigabyte, for the messages.
const GB: f64 = 1e9;

/// `bytes` in GB, to one decimal (in powers of ten from 10^4 GB).
fn gigabytes(bytes: f64) -> String {
    let gb = bytes / GB;
    if gb < 1e4 {
        format!("{gb:.1} GB")
    } else {
        format!("{gb:.1e} GB")
    }
}

/// Memory the kernel says is available to a new allocation (bytes), if it says.
pub fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib = |key: &str| -> Option<f64> {
        let line = info.lines().find(|l| l.starts_with(key))?;
        line.split_whitespace().nth(1)?.parse::<f64>().ok()
    };
    Some((kib("MemAvailable:")? + kib("SwapFree:").unwrap_or(0.0)) * 1024.0)
}

/// The key that sets `cfg`'s resolution, its value, and the fluid particles it makes.
pub fn resolution(cfg: &Config) -> (&'static str, usize, f64) {
    let p = cfg.setup();
    if crate::scene::walls::tank_scene(cfg.example) {
        let rows = crate::scene::walls::tank_rows(&cfg.ext.geom, cfg.example.dim());
        ("geom.tank_rows", rows, crate::scene::walls::fluid_count(&p))
    } else if crate::scene::walls::water_column(&p) && cfg.ext.geom.column_cells > 0 {
        (
            "geom.column_cells",
            cfg.ext.geom.column_cells,
            crate::scene::walls::fluid_count(&p),
        )
    } else {
        ("geom.nrp", cfg.geom.nrp, cfg.geom.nrp as f64)
    }
}

/// Why `cfg`'s particles cannot fit in `available` bytes (as the kernel says: `known`,
/// or [`UNKNOWN_MEMORY_CEILING`]): the key, its value and what is allowed; None when
/// they may.
pub fn problem(cfg: &Config, available: f64, known: bool) -> Option<(&'static str, usize, String)> {
    let (key, value, particles) = resolution(cfg);
    let per = MIN_BYTES_PER_PARTICLE[cfg.example.dim() - 1];
    let need = particles * per;
    (need > available).then(|| {
        (
            key,
            value,
            format!(
                "its {particles:.3e} fluid particles need at least {} ({per} bytes a \
                 particle), and {} {}",
                gigabytes(need),
                gigabytes(available),
                if known {
                    "is this machine's available memory"
                } else {
                    "is more than one machine has"
                }
            ),
        )
    })
}

/// [`problem`] against this machine's available memory.
pub fn problem_here(cfg: &Config) -> Option<(&'static str, usize, String)> {
    let known = available_bytes();
    problem(
        cfg,
        known.unwrap_or(UNKNOWN_MEMORY_CEILING),
        known.is_some(),
    )
}

/// An error naming the key of [`problem_here`], if there is one.
pub fn check(cfg: &Config) -> anyhow::Result<()> {
    if let Some((key, value, allowed)) = problem_here(cfg) {
        anyhow::bail!("{key} = {value} is too large: {allowed}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::run::resolve;
    use crate::app::walled_profiles::{dam_resolution, tank_resolution};

    /// `example`'s configuration with the tanks' rows set to `rows` and what follows
    /// from them, unvalidated (validation would check this machine's memory).
    fn tank_of(example: &str, rows: usize) -> Config {
        let mut cfg = resolve(example, None, &[], Some(1)).unwrap();
        cfg.ext.geom.tank_rows = rows;
        tank_resolution(&mut cfg);
        cfg
    }

    #[test]
    fn a_resolution_beyond_the_memory_is_named_and_one_within_it_passes() {
        // 2 x 10^10 fluid particles, at least 1.2e13 bytes.
        let cfg = tank_of("hydrostatic-tank", 100_000);
        let (key, value, allowed) = problem(&cfg, 1e12, true).unwrap();
        assert_eq!((key, value), ("geom.tank_rows", 100_000));
        assert!(allowed.contains("2.000e10 fluid particles"), "{allowed}");
        assert!(problem(&cfg, 1e14, true).is_none());
        // The default 3D tank (1000 fluid particles, 2 MB) within a gigabyte.
        let cfg = resolve("hydrostatic-tank-3d", None, &[], Some(1)).unwrap();
        assert!(problem(&cfg, 1e9, true).is_none());
        assert!(problem(&cfg, 1e6, true).is_some());
        let mut cfg = resolve("dam-collapse", None, &[], Some(1)).unwrap();
        dam_resolution(&mut cfg, 1_000_000);
        assert_eq!(problem(&cfg, 1e12, true).unwrap().0, "geom.column_cells");
        let mut cfg = resolve("shock-tube", None, &[], Some(1)).unwrap();
        cfg.geom.nrp = 1_000_000_000;
        assert_eq!(problem(&cfg, 1e11, true).unwrap().1, 1_000_000_000);
        assert!(problem(&cfg, 1e12, true).is_none());
    }

    #[test]
    fn rows_past_any_memory_are_held_at_the_count_limit_instead_of_wrapping() {
        // 10^7 rows in 3D: 10^21 particles, more than a usize or TOML counts.
        let cfg = tank_of("hydrostatic-tank-3d", 10_000_000);
        assert_eq!(cfg.geom.nrp, crate::scene::walls::COUNT_LIMIT);
        assert_eq!(cfg.sph.max_nia, crate::scene::walls::COUNT_LIMIT);
        let (_, _, particles) = resolution(&cfg);
        assert!((particles / 1e21 - 1.0).abs() < 1e-12);
        assert!(problem(&cfg, 1e15, true).is_some());
    }
}
