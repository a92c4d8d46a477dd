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
use crate::parameters::value_text;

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

/// Memory the kernel says is available to a new allocation (bytes), if it says: the
/// machine's (`MemAvailable` + `SwapFree`), or less where the process's address space is
/// limited (`ulimit -v`: the soft `RLIMIT_AS` of `/proc/self/limits`, less the address
/// space in use, `VmSize` of `/proc/self/status`).
pub fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib = |text: &str, key: &str| -> Option<f64> {
        let line = text.lines().find(|l| l.starts_with(key))?;
        line.split_whitespace().nth(1)?.parse::<f64>().ok()
    };
    let machine = (kib(&info, "MemAvailable:")? + kib(&info, "SwapFree:").unwrap_or(0.0)) * KIB;
    let limit = std::fs::read_to_string("/proc/self/limits")
        .ok()
        .and_then(|l| {
            let line = l.lines().find(|l| l.starts_with("Max address space"))?;
            line.split_whitespace().nth(3)?.parse::<f64>().ok()
        });
    let used = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| kib(&s, "VmSize:"))
        .unwrap_or(0.0)
        * KIB;
    Some(match limit {
        Some(l) => machine.min((l - used).max(0.0)),
        None => machine,
    })
}

/// Bytes in a KiB (the unit of `/proc/meminfo`).
const KIB: f64 = 1024.0;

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
/// they may. (The fluid's particles alone; [`estimate`] adds walls, pairs and steps.)
pub fn problem(
    cfg: &Config,
    available: f64,
    known: bool,
) -> Option<(&'static str, String, String)> {
    let (key, value, particles) = resolution(cfg);
    let per = MIN_BYTES_PER_PARTICLE[cfg.example.dim() - 1];
    let need = particles * per;
    if need > available {
        return Some((
            key,
            value.to_string(),
            format!(
                "its {particles:.3e} fluid particles need at least {} ({per} bytes a \
                 particle), and {} {}",
                gigabytes(need),
                gigabytes(available),
                memory_words(known)
            ),
        ));
    }
    let e = estimate(cfg);
    if !e.bytes.is_finite() {
        let (key, value) = e.cause;
        return Some((
            key,
            value,
            format!(
                "the run's particles and pairs are more than {:.1e}, past any count, and {} {}",
                f64::MAX,
                gigabytes(available),
                memory_words(known)
            ),
        ));
    }
    if e.bytes > available {
        let (key, value) = e.cause;
        return Some((
            key,
            value,
            format!(
                "the run needs at least {} ({:.3e} particles with {:.3e} wall particles, \
                 {:.3e} pairs), and {} {}",
                gigabytes(e.bytes),
                e.particles,
                e.wall_particles,
                e.pairs,
                gigabytes(available),
                memory_words(known)
            ),
        ));
    }
    // (A tip.max_nts past MAX_STEPS is refused by its own check, which says so.)
    if e.pairs * e.steps > MAX_PAIR_STEPS && cfg.tip.max_nts <= crate::app::config::MAX_STEPS {
        return Some((
            "tip.max_nts",
            value_text(e.steps),
            format!(
                "{:.3e} pairs for {} steps is {:.1e} pair-steps, more than the {MAX_PAIR_STEPS:e} \
                 a run may take (at the fast engine's {NS_PER_PAIR_STEP} ns a pair and step on \
                 one core, a year); at most {} steps",
                e.pairs,
                value_text(e.steps),
                e.pairs * e.steps,
                value_text((MAX_PAIR_STEPS / e.pairs.max(1.0)).floor())
            ),
        ));
    }
    None
}

/// What the available memory is, for the messages.
fn memory_words(known: bool) -> &'static str {
    if known {
        "is what this process may still allocate (the machine's available memory, or its \
         address-space limit)"
    } else {
        "is more than one machine has"
    }
}

/// The most pair-steps (pairs times steps) a run may take: at the fast engine's
/// [`NS_PER_PAIR_STEP`] on one core, about a year.
pub const MAX_PAIR_STEPS: f64 = 1e15;

/// The fast engine's time a pair and step on one core (ns), as README measures it for
/// the corrected cavity.
pub const NS_PER_PAIR_STEP: f64 = 35.0;

/// Bytes a pair takes at the least: its two indices, W and dW/dx (2D), in the pair
/// list of the literal search or the engine's.
pub const MIN_BYTES_PER_PAIR: f64 = 40.0;

/// What a configuration asks of the machine, estimated before anything is built, in
/// floating point (no count can overflow): the key that makes it this large.
#[derive(Clone, Debug)]
pub struct Estimate {
    /// Fluid and wall particles.
    pub particles: f64,
    /// Of those, the walls' (dummy or virtual particles of a walled scene).
    pub wall_particles: f64,
    /// Interacting pairs of a step.
    pub pairs: f64,
    /// Bytes at the least.
    pub bytes: f64,
    pub steps: f64,
    /// The key (and its value) that sets the size most.
    pub cause: (&'static str, String),
}

/// The points the wall builder visits: the fluid's box continued by the walls' layers,
/// on the wall spacing; and the wall particles it keeps.
fn wall_points(cfg: &Config, dx: f64, h_over_dx: f64) -> (f64, f64) {
    let p = cfg.setup();
    if !crate::scene::walls::builds_scene(&p) {
        return (0.0, 0.0);
    }
    let extents: Vec<f64> = match cfg.example.dim() {
        3 => box_extent(&crate::scene::walls::scene_walls::<3>(&p)),
        _ => box_extent(&crate::scene::walls::scene_walls::<2>(&p)),
    };
    let spacing = crate::scene::walls::spacing(&p);
    let ds = spacing * dx;
    match p.ext.walls.model {
        crate::scheme::keys::WallModel::Dummy => {
            let layers = if p.ext.walls.layers > 0 {
                p.ext.walls.layers as f64
            } else {
                (crate::kernel::scale_k(p.sph.skf) * h_over_dx / spacing).ceil()
            };
            let visited: f64 = extents.iter().map(|e| e / ds + 2.0 * layers).product();
            let inside: f64 = extents.iter().map(|e| e / ds).product();
            // (A box past any double is all wall.)
            let walls = if visited.is_finite() {
                (visited - inside).max(0.0)
            } else {
                visited
            };
            (visited, walls)
        }
        crate::scheme::keys::WallModel::VirtualForce => {
            let per_axis: Vec<f64> = extents.iter().map(|e| e / ds + 1.0).collect();
            let all: f64 = per_axis.iter().product();
            let walls: f64 = per_axis.iter().map(|n| 2.0 * all / n).sum();
            (walls, walls)
        }
    }
}

/// The extent along each axis of a walled scene's box.
fn box_extent<const D: usize>(walls: &[crate::scene::walls::Wall<D>]) -> Vec<f64> {
    (0..D)
        .map(|d| {
            walls
                .iter()
                .filter(|w| w.axis == d)
                .map(|w| w.position)
                .fold(0.0, f64::max)
        })
        .collect()
}

/// The pairs of one particle whose kernel reaches kappa h = kappa f dx: the lattice
/// points within that radius, counted once a pair.
fn pairs_per_particle(dim: usize, reach: f64) -> f64 {
    let ball = match dim {
        1 => 2.0 * reach,
        2 => std::f64::consts::PI * reach * reach,
        _ => 4.0 / 3.0 * std::f64::consts::PI * reach.powi(3),
    };
    (ball / 2.0).max(PAIRS_AT_LEAST)
}

/// Pairs a particle has at the least in the estimate (the originals' examples).
const PAIRS_AT_LEAST: f64 = 4.0;

/// [`Estimate`] of `cfg`.
pub fn estimate(cfg: &Config) -> Estimate {
    let p = cfg.setup();
    let dim = cfg.example.dim();
    let (key, value, fluid) = resolution(cfg);
    let walled = crate::scene::walls::builds_scene(&p);
    let f = if walled {
        crate::scene::walls::h_over_dx(&p)
    } else {
        1.0
    };
    let dx = if walled {
        crate::scene::walls::body_fill(&p).0
    } else {
        1.0
    };
    let (visited, walls) = wall_points(cfg, dx, f);
    let particles = fluid + walls;
    let reach = crate::kernel::scale_k(p.sph.skf) * f;
    // The wall particles' neighbours on their own spacing: a box of them (dummy), or a
    // plane (virtual); every particle pairs with at most all the others.
    let wall_spacing = if walled {
        crate::scene::walls::spacing(&p)
    } else {
        1.0
    };
    let wall_dim = match p.ext.walls.model {
        crate::scheme::keys::WallModel::Dummy => dim,
        crate::scheme::keys::WallModel::VirtualForce => (dim - 1).max(1),
    };
    let all = (particles - 1.0).max(0.0) / 2.0;
    let pairs = fluid * pairs_per_particle(dim, reach).min(all.max(PAIRS_AT_LEAST))
        + walls * pairs_per_particle(wall_dim, reach / wall_spacing).min(all.max(PAIRS_AT_LEAST));
    let bytes = (fluid + visited) * MIN_BYTES_PER_PARTICLE[dim - 1] + pairs * MIN_BYTES_PER_PAIR;
    let cause = if walls > fluid && p.ext.walls.layers > 0 {
        ("walls.layers", p.ext.walls.layers.to_string())
    } else if walls > fluid && p.ext.walls.spacing > 0.0 {
        ("walls.spacing", value_text(p.ext.walls.spacing))
    } else if (walls > fluid || pairs > PAIRS_AT_LEAST * particles) && p.ext.sph.hsml_factor > 0.0 {
        ("sph.hsml_factor", value_text(p.ext.sph.hsml_factor))
    } else {
        (key, value.to_string())
    };
    Estimate {
        particles,
        wall_particles: walls,
        pairs,
        bytes,
        steps: cfg.tip.max_nts as f64,
        cause,
    }
}

/// [`problem`] against this machine's available memory.
pub fn problem_here(cfg: &Config) -> Option<(&'static str, String, String)> {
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
        // (A spacing makes more particles the smaller it is.)
        let word = if key == "walls.spacing" {
            "too small"
        } else {
            "too large"
        };
        anyhow::bail!("{key} = {value} is {word}: {allowed}");
    }
    let p = cfg.setup();
    let tube = p.example == crate::parameters::Example::ShockTube;
    if (crate::scene::walls::builds_scene(&p) || tube) && p.ext.sph.hsml_factor > 0.0 {
        let kappa = crate::kernel::scale_k(p.sph.skf);
        if kappa * p.ext.sph.hsml_factor < 1.0 {
            anyhow::bail!(
                "sph.hsml_factor = {} is not allowed: at least 1/kappa = {} (sph.skf = {}): \
                 the kernel's support kappa h must reach the next particle, dx away",
                value_text(p.ext.sph.hsml_factor),
                1.0 / kappa,
                p.sph.skf.code()
            );
        }
    }
    Ok(())
}

/// Refuse a run of `cfg` to the time `t_end` that cannot fit or would run too long,
/// naming `option` (`--t-end`): its steps are t_end / tip.dt.
pub fn check_until(cfg: &Config, t_end: f64, option: &str) -> anyhow::Result<()> {
    let steps = t_end / cfg.tip.dt;
    let mut c = cfg.clone();
    c.tip.max_nts = crate::scene::walls::count_of(steps.ceil());
    if let Some((_, _, why)) = problem_here(&c) {
        anyhow::bail!(
            "{option} {} is not allowed: the run to it takes {} steps of tip.dt = {}: {why}",
            value_text(t_end),
            value_text(steps.ceil()),
            value_text(cfg.tip.dt)
        );
    }
    Ok(())
}

/// Bytes of a cell of the cavity's finite-difference reference (stream function and
/// vorticity).
const BYTES_PER_GRID_CELL: f64 = 16.0;

/// The most cell sweeps of the cavity's reference: its SOR iterations grow with the
/// grid's side n, so its work as n^3; 10^12 is a few hours.
pub const MAX_GRID_WORK: f64 = 1e12;

/// Refuse a finite-difference grid of `n` cells a side (`option`) that cannot fit or
/// would take too long.
pub fn check_grid(n: usize, option: &str) -> anyhow::Result<()> {
    let side = n as f64 + 1.0;
    let bytes = side * side * BYTES_PER_GRID_CELL;
    let known = available_bytes();
    let available = known.unwrap_or(UNKNOWN_MEMORY_CEILING);
    if bytes > available {
        anyhow::bail!(
            "{option} {n} is not allowed: its {:.3e} cells need {}, and {} {}",
            side * side,
            gigabytes(bytes),
            gigabytes(available),
            memory_words(known.is_some())
        );
    }
    let work = side.powi(3);
    if work > MAX_GRID_WORK {
        anyhow::bail!(
            "{option} {n} is not allowed: its work grows as n^3 = {work:.1e} cell updates, \
             more than {MAX_GRID_WORK:e} (hours); at most {}",
            MAX_GRID_WORK.cbrt().floor() - 1.0
        );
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
        // (One step: the memory alone, not the run time of the rows' many steps.)
        cfg.tip.max_nts = 1;
        cfg
    }

    #[test]
    fn a_resolution_beyond_the_memory_is_named_and_one_within_it_passes() {
        // 2 x 10^10 fluid particles, at least 1.2e13 bytes.
        let cfg = tank_of("hydrostatic-tank", 100_000);
        let (key, value, allowed) = problem(&cfg, 1e12, true).unwrap();
        assert_eq!((key, value.as_str()), ("geom.tank_rows", "100000"));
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
        assert_eq!(problem(&cfg, 1e11, true).unwrap().1, "1000000000");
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
