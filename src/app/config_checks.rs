//! Ports no original routine: the check of a whole configuration against what the code
//! can run ([`Config::validate`]), each refusal naming the key, the value and what is
//! allowed. (The wall and body keys: [`crate::app::scene_keys`].)

use crate::app::config::{Config, MAX_STEPS};
use crate::parameters::{
    value_text, BoundaryForceApproach, Example, FluidType, Geom, Nsym, Sle, TsType,
};
use crate::particles::Particles;
use anyhow::{anyhow, bail, Result};

impl Config {
    /// Check every value against what the code can run; the error names key, value and
    /// the allowed values. (Unknown codes of a switch are refused when the configuration
    /// is read; see [`crate::parameters`].)
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, value: String, allowed: &str| -> Result<()> {
            bail!("{key} = {value} is not allowed: {allowed}")
        };
        let dim = self.example.dim();
        if self.geom.dim != dim {
            bad(
                "geom.dim",
                self.geom.dim.to_string(),
                &format!("the example {} is {dim}-dimensional", self.example),
            )?;
        }
        if self.geom.nsym != Nsym::None && self.geom.dim != 1 {
            bad(
                "geom.nsym",
                self.geom.nsym.code().to_string(),
                "0 (none) beyond 1D; 1 (axial) and 2 (central) only in 1D",
            )?;
        }
        let g = &self.geom;
        let default_nrp = crate::examples::default_nrp(self.example);
        let tank_nrp =
            crate::scene::walls::tank_nrp(crate::scene::walls::tank_rows(&self.ext.geom, dim), dim);
        let nrp_ok = match self.example {
            Example::ShockTube => g.nrp >= 5 && g.nrp.is_multiple_of(5),
            // (the cavity with dummy walls takes any n x n: crate::scene::walls::check)
            Example::ShearCavity if crate::scene::walls::uses_dummy(&self.setup()) => true,
            // (the bodies take the fluid's place: the scene counts its particles)
            _ if !self.ext.bodies.is_empty() => true,
            // (the water column's n x m, and a column_width that is not one: walls::check)
            Example::DamCollapse if self.ext.geom.column_width != 0.0 => true,
            Example::HydrostaticTank | Example::HydrostaticTank3d => g.nrp == tank_nrp,
            _ => g.nrp == default_nrp,
        };
        if !nrp_ok {
            let allowed = match self.example {
                Example::ShockTube => "a positive multiple of 5".to_string(),
                Example::HydrostaticTank | Example::HydrostaticTank3d => format!(
                    "{tank_nrp}, the tank of geom.tank_rows = {} rows",
                    crate::scene::walls::tank_rows(&self.ext.geom, dim)
                ),
                other => format!("{default_nrp} (fixed for {other})"),
            };
            bad("geom.nrp", g.nrp.to_string(), &allowed)?;
        }
        if g.nrp > g.max_nrp {
            bad(
                "geom.nrp",
                g.nrp.to_string(),
                &format!("at most geom.max_nrp = {}", g.max_nrp),
            )?;
        }
        crate::app::memory::check(self)?;
        for (lo, hi, name) in [
            (g.x_mingeom, g.x_maxgeom, "x"),
            (g.y_mingeom, g.y_maxgeom, "y"),
            (g.z_mingeom, g.z_maxgeom, "z"),
        ] {
            let (min_key, max_key) = (
                format!("geom.{name}_mingeom"),
                format!("geom.{name}_maxgeom"),
            );
            finite(&min_key, lo)?;
            finite(&max_key, hi)?;
            if lo >= hi {
                bail!(
                    "{min_key} = {} is not allowed with {max_key} = {}: the allowed region's \
                     lower bound must be below its upper one",
                    value_text(lo),
                    value_text(hi)
                );
            }
        }
        let s = &self.sph;
        positive("sph.sle_sigma", s.sle_sigma)?;
        if !(0.0..=1.0).contains(&s.epsilon) {
            bad("sph.epsilon", value_text(s.epsilon), "0 <= epsilon <= 1")?;
        }
        finite("sph.g", s.g)?;
        nonneg("sph.alpha", s.alpha)?;
        nonneg("sph.beta", s.beta)?;
        nonneg("sph.heat_alpha", s.heat_alpha)?;
        nonneg("sph.heat_beta", s.heat_beta)?;
        positive("sph.rr0", s.rr0)?;
        positive("sph.n_1", s.n_1)?;
        positive("sph.n_2", s.n_2)?;
        if s.n_1 <= s.n_2 {
            bad(
                "sph.n_1",
                value_text(s.n_1),
                &format!("n_1 must be larger than sph.n_2 = {}", value_text(s.n_2)),
            )?;
        }
        nonneg("sph.dd", s.dd)?;
        let shifting = self.ext.sph.shifting;
        if !(0.0..=MAX_SHIFTING).contains(&shifting) {
            bad(
                "sph.shifting",
                value_text(shifting),
                &format!(
                    "0 (off) to {MAX_SHIFTING}: A = CFL Ma of Sun et al. (2017), with a Courant \
                     number at most 1 and a Mach number at most 0.1 (the accurate cavity's is \
                     0.002)"
                ),
            )?;
        }
        let tv = self.ext.sph.transport_velocity;
        if !(0.0..=MAX_TRANSPORT_VELOCITY).contains(&tv) {
            bad(
                "sph.transport_velocity",
                value_text(tv),
                &format!(
                    "0 (off) to {MAX_TRANSPORT_VELOCITY}: p_b / (rho0 c0^2) of Adami et al. \
                     (2013), whose choice is 1 (the accurate cavity's at Re = 100)"
                ),
            )?;
        }
        if self.ext.sph.transport_velocity > 0.0 && self.ext.sph.shifting > 0.0 {
            bad(
                "sph.transport_velocity",
                value_text(self.ext.sph.transport_velocity),
                &format!(
                    "0 with sph.shifting = {} (one law moves the particles; --set \
                     sph.shifting=0 for the transport velocity)",
                    value_text(self.ext.sph.shifting)
                ),
            )?;
        }
        nonneg("sph.density_diffusion", self.ext.sph.density_diffusion)?;
        if self.ext.sph.density_diffusion > 0.0 && s.sum_density {
            bad(
                "sph.density_diffusion",
                value_text(self.ext.sph.density_diffusion),
                "0 with sph.sum_density = true: the diffusion is a term of the continuity \
                 equation (sph.sum_density = false)",
            )?;
        }
        nonneg("sph.conductivity", self.ext.sph.conductivity)?;
        if self.ext.sph.mirror_ends && self.example != Example::ShockTube {
            bad(
                "sph.mirror_ends",
                "true".into(),
                "false here: only the shock tube has ends to close (the other scenes have walls \
                 or none)",
            )?;
        }
        if s.max_nia == 0 {
            bad("sph.max_nia", "0".into(), "a positive number of pairs")?;
        }
        let setup = self.setup();
        crate::app::scene_keys::check(&setup).map_err(|e| anyhow!(e))?;
        crate::app::scene_keys::check_bodies(&setup).map_err(|e| anyhow!(e))?;
        let walled = crate::scene::walls::builds_scene(&setup);
        if s.virtual_part
            && !matches!(self.example, Example::ShearCavity | Example::DamCollapse)
            && !walled
        {
            bad(
                "sph.virtual_part",
                "true".into(),
                &format!(
                    "only the shear-cavity and dam-collapse examples have virtual particles, \
                     not {}",
                    self.example
                ),
            )?;
        }
        let t = &self.tip;
        if t.nstart != 0 {
            bad(
                "tip.nstart",
                t.nstart.to_string(),
                "0: a run starts at step 1 (SPHM's tip.nstart continued a run; here \
                 `sphm run --restart DIR` continues one, from its last saved step)",
            )?;
        }
        if t.max_nts > MAX_STEPS {
            bad(
                "tip.max_nts",
                t.max_nts.to_string(),
                &format!("at most {MAX_STEPS} steps"),
            )?;
        }
        positive("tip.dt", t.dt)?;
        let f = &self.flp;
        // (The dam collapse's water column is water; SPHM's own column a gas.)
        let fluid = if crate::scene::walls::water_column(&self.setup()) {
            FluidType::Water
        } else {
            self.example.fluid_type()
        };
        if f.fluid_type != fluid {
            bad(
                "flp.fluid_type",
                f.fluid_type.code().to_string(),
                &format!(
                    "the example {} uses fluid type {} ({})",
                    self.example,
                    fluid.code(),
                    fluid.describe()
                ),
            )?;
        }
        if f.gamma <= 1.0 || !f.gamma.is_finite() {
            bad(
                "flp.gamma",
                value_text(f.gamma),
                "a ratio of specific heats > 1",
            )?;
        }
        positive("flp.c_art_water", f.c_art_water)?;
        positive("flp.eta", self.ext.flp.eta)?;
        tait_problem(&self.ext.flp, f.c_art_water)?;
        let q = &self.quirks;
        if q.sphm_errors {
            if t.ts_type == TsType::Monaghan1992 && !(s.visc_artificial && s.ext_force) {
                bail!(
                    "tip.ts_type = 2 needs sph.visc_artificial = true and sph.ext_force = true \
                     under quirks.sphm_errors (SPHM's single_step reads max_phi_ij and \
                     magnitude_ext_dvdt, which only those passes define); set \
                     quirks.sphm_errors = false to run it with the corrected code"
                );
            }
            if t.ts_type == TsType::MonaghanKos1999 && !s.visc_artificial {
                bail!(
                    "tip.ts_type = 3 needs sph.visc_artificial = true under quirks.sphm_errors \
                     (SPHM reads an undefined max_phi_ij otherwise)"
                );
            }
            if s.ext_force && s.boundary_force_approach != BoundaryForceApproach::LennardJones {
                bail!(
                    "sph.boundary_force_approach = {} cannot run under quirks.sphm_errors: \
                     SPHM's options 2 and 3 read geom.unit_normal and geom.virt_part_spac, \
                     which no SPHM example defines (and option 2 indexes with index_bp - tnp); \
                     allowed: 1, or quirks.sphm_errors = false for the repaired options",
                    s.boundary_force_approach.code()
                );
            }
            if s.sle == Sle::Evolved && s.virtual_part {
                bail!(
                    "sph.sle = 2 with sph.virtual_part = true cannot run under \
                     quirks.sphm_errors: SPHM's hsml_update allocates div_v for the real \
                     particles only and fails at the first pair with a virtual particle \
                     (Octave: div_v(1681): out of bound 1600)"
                );
            }
            if s.heat_artificial && s.virtual_part {
                bail!(
                    "sph.heat_artificial = true with sph.virtual_part = true cannot run under \
                     quirks.sphm_errors: SPHM's single_step adds art_heat (all particles) to \
                     int_dedt(irp) (real particles only), a size mismatch"
                );
            }
        }
        Ok(())
    }
}

/// The largest `sph.shifting`: A = CFL Ma with CFL <= 1 and Ma <= 0.1.
pub const MAX_SHIFTING: f64 = 0.1;
/// The largest `sph.transport_velocity`: ten times Adami et al.'s background pressure
/// (the cavity at Re = 100 leaves its floor at step 96 there).
pub const MAX_TRANSPORT_VELOCITY: f64 = 10.0;

/// The range of `flp.tait_gamma`: 1 (linear, p = c0^2 (rho - rho0)) to this; Sec. 3.5.2's
/// water is 7. (Beyond it (rho/rho0)^gamma of a few per cent of compression is far from
/// the weakly compressible water Eq. (20)'s B is chosen for: 1.1^10 = 2.6.)
pub const MAX_TAIT_GAMMA: f64 = 10.0;

/// The Tait equation's keys (`flp.tait_gamma`, `flp.p_background`) with the sound speed
/// `c0` (`flp.c_art_water`), checked whatever `flp.eos` is.
fn tait_problem(f: &crate::scheme::keys::FlpExt, c0: f64) -> Result<()> {
    let gamma = f.tait_gamma;
    if !(1.0..=MAX_TAIT_GAMMA).contains(&gamma) {
        bail!(
            "flp.tait_gamma = {} is not allowed: a number from 1 (p = c0^2 (rho - rho0)) to \
             {MAX_TAIT_GAMMA} (Sec. 3.5.2's water: 7), the exponent of Tait's equation",
            value_text(gamma)
        );
    }
    let scale = crate::beyond::tait::TAIT_RHO0 * c0 * c0;
    let pb = f.p_background;
    if !(0.0..=scale).contains(&pb) {
        bail!(
            "flp.p_background = {} is not allowed: a pressure from 0 to rho0 c0^2 = {} Pa \
             (rho0 = {} kg/m^3, c0 = flp.c_art_water = {} m/s), the Tait equation's own scale",
            value_text(pb),
            value_text(scale),
            crate::beyond::tait::TAIT_RHO0,
            value_text(c0)
        );
    }
    Ok(())
}

fn positive(key: &str, v: f64) -> Result<()> {
    if !(v > 0.0 && v.is_finite()) {
        bail!(
            "{key} = {} is not allowed: a finite number > 0",
            value_text(v)
        );
    }
    Ok(())
}

fn nonneg(key: &str, v: f64) -> Result<()> {
    if !(v >= 0.0 && v.is_finite()) {
        bail!(
            "{key} = {} is not allowed: a finite number >= 0",
            value_text(v)
        );
    }
    Ok(())
}

fn finite(key: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        bail!("{key} = {} is not allowed: a finite number", value_text(v));
    }
    Ok(())
}

/// Whether the allowed region (`geom.x_mingeom` .. `geom.z_maxgeom`) holds every real
/// particle of a run's initial state `parts`: the bound that leaves one out is refused,
/// with the scene's extent along its axis (the check of a step would stop the run at
/// step 0).
pub fn region_problem<const D: usize>(geom: &Geom, parts: &Particles<D>) -> Result<()> {
    let bounds = [
        ("x", geom.x_mingeom, geom.x_maxgeom),
        ("y", geom.y_mingeom, geom.y_maxgeom),
        ("z", geom.z_mingeom, geom.z_maxgeom),
    ];
    for (d, (axis, lo, hi)) in bounds.into_iter().enumerate().take(D) {
        let (min, max) = parts.x[..parts.nrp]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x[d]), b.max(x[d]))
            });
        let extent = format!(
            "the scene's particles lie in {axis} = {} .. {} m, and one outside \
             geom.{axis}_mingeom .. geom.{axis}_maxgeom stops the run",
            value_text(min),
            value_text(max)
        );
        if min < lo {
            bail!(
                "geom.{axis}_mingeom = {} is not allowed: at most {}: {extent}",
                value_text(lo),
                value_text(min)
            );
        }
        if max > hi {
            bail!(
                "geom.{axis}_maxgeom = {} is not allowed: at least {}: {extent}",
                value_text(hi),
                value_text(max)
            );
        }
    }
    Ok(())
}
