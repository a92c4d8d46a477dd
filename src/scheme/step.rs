//! Ports no original routine: the extended step, the passes of [`crate::scheme::passes`]
//! run in their order on one state, and the time step around it: SPHM's leap-frog
//! ([`crate::time_integration::predictor`], [`crate::time_integration::corrector`]),
//! then the floating bodies moved by the same scheme (Sec. 8, Eqs. (31)-(33)).
//!
//! The bodies are planar (2D, [`crate::paper::rigid_body`], [`crate::beyond::dummy_body`])
//! or spatial (3D, [`crate::paper::rigid_body_3d`], [`crate::beyond::dummy_body_3d`]), by
//! the dimension `D` of the state; each routine is generic over it.
//!
//! Input: the state, the passes, the last step's rates and body loads. Output: the
//! rates, the body loads, and the state one step later.

use crate::art_heat::art_heat;
use crate::art_visc::art_visc;
use crate::av_vel::av_vel;
use crate::beyond::dummy_body::{self, BodyMotion};
use crate::beyond::dummy_body_3d::{self, BodyMotion3};
use crate::continuity_density::continuity_density;
use crate::direct_find::Pairs;
use crate::hsml_update::hsml_update;
use crate::internal_force::{internal_force, pressure_and_viscous_forces, rate_of_deformation};
use crate::paper::body::{body_of, BodyLoad, BodyModel, BodySpec};
use crate::paper::rigid_body::{body_force, move_bodies, split_pairs};
use crate::paper::rigid_body_3d::move_bodies_3d;
use crate::parameters::TsType;
use crate::particles::Particles;
use crate::scheme::keys::Setup;
use crate::scheme::passes::{bodies_of, originals_only, passes, Pass};
use crate::single_step::{
    adaptive_dt_monaghan_1992, adaptive_dt_monaghan_kos_1999, search, virtual_particles, Rates,
};
use crate::summation_density::summation_density;
use crate::time_integration::{corrector, predictor, TimeState};
use crate::viscosity::viscosity;
use anyhow::{Context, Result};

/// The extended step of a run: its passes and its floating bodies.
#[derive(Clone, Debug)]
pub struct Scheme<const D: usize> {
    pub passes: Vec<Pass<D>>,
    bodies: Vec<BodySpec>,
    /// The 3D bodies' body-frame particle positions (empty in 2D).
    points: Vec<Vec<[f64; 3]>>,
    /// g along the last axis (0 without gravity).
    gravity: f64,
}

/// The dummy bodies' motions at this step (planar or spatial).
enum Motions {
    Planar(Vec<BodyMotion>),
    Spatial(Vec<BodyMotion3>),
}

/// What the passes of one step hand on to the next ones (SPHM `single_step`'s locals).
struct Locals<const D: usize> {
    ia: Pairs<D>,
    body_pairs: Pairs<D>,
    motions: Motions,
    saved_v: Vec<(usize, [f64; D])>,
    drhodt: Vec<f64>,
    eta: Vec<f64>,
    int_dvdt: Vec<[f64; D]>,
    int_dedt: Vec<f64>,
    art_dvdt: Vec<[f64; D]>,
    art_visc_dedt: Vec<f64>,
    max_phi_ij: f64,
    ext_dvdt: Vec<[f64; D]>,
    magnitude_ext_dvdt: Vec<f64>,
    loads: Vec<BodyLoad>,
    hsml_at_start: Vec<f64>,
    art_heat: Vec<f64>,
    avg_v: Vec<[f64; D]>,
    shift_dv: Vec<[f64; D]>,
    mirror_sources: Vec<usize>,
    conduction: Vec<f64>,
}

impl<const D: usize> Locals<D> {
    /// The per-particle rates that start at zero, sized for `tnp` particles again (after
    /// a pass that changed the number of virtual particles).
    fn fit(&mut self, tnp: usize) {
        self.art_dvdt.resize(tnp, [0.0; D]);
        self.art_visc_dedt.resize(tnp, 0.0);
        self.ext_dvdt.resize(tnp, [0.0; D]);
        self.magnitude_ext_dvdt.resize(tnp, 0.0);
        self.art_heat.resize(tnp, 0.0);
        self.avg_v.resize(tnp, [0.0; D]);
    }
}

impl<const D: usize> Scheme<D> {
    /// The scheme of a run's configuration.
    pub fn new(p: &Setup) -> Self {
        let (bodies, dx, layers) = bodies_of(p);
        let points = if D == 3 && !bodies.is_empty() {
            dummy_body_3d::all_points(&bodies, dx, layers)
        } else {
            Vec::new()
        };
        Scheme {
            passes: passes(p),
            bodies,
            points,
            gravity: p.gravity(),
        }
    }

    /// Whether every pass is one of SPHM's own (the run is the literal port's
    /// `single_step`, call for call).
    pub fn originals_only(&self) -> bool {
        originals_only(&self.passes)
    }

    /// One time step: SPHM's leap-frog around [`Scheme::rates`], then the bodies.
    /// `loads` are the bodies' loads of the last step, replaced by this step's.
    pub fn time_step(
        &self,
        geom: &mut Particles<D>,
        p: &Setup,
        ts: &mut TimeState<D>,
        loads: &mut Vec<BodyLoad>,
    ) -> Result<()> {
        let its = ts.its + 1;
        let start = predictor(geom, p, ts)?;
        let previous = std::mem::take(loads);
        let (rates, new_loads) = self
            .rates(geom, &mut ts.dt, &previous)
            .with_context(|| format!("at step {its}"))?;
        ts.rates = rates;
        corrector(geom, p, ts, &start);
        if !self.bodies.is_empty() {
            // Sec. 8, Eqs. (31)-(33), the same leap-frog.
            let (g, dt, first) = (self.gravity, ts.dt, start.first);
            if D == 3 {
                move_bodies_3d(geom, &self.bodies, &self.points, &new_loads, g, dt, first);
            } else {
                move_bodies(geom, &self.bodies, &new_loads, g, dt, first);
            }
        }
        *loads = new_loads;
        ts.time += ts.dt;
        ts.its = its;
        Ok(())
    }

    /// All rates of one step on `geom` (the passes in their order), and the bodies'
    /// loads; `dt` replaced when the time step is adaptive.
    pub fn rates(
        &self,
        geom: &mut Particles<D>,
        dt: &mut f64,
        previous: &[BodyLoad],
    ) -> Result<(Rates<D>, Vec<BodyLoad>)> {
        let tnp = geom.tnp();
        let zero = || vec![[0.0; D]; tnp];
        let mut l = Locals {
            ia: Pairs::default(),
            body_pairs: Pairs::default(),
            motions: Motions::Planar(Vec::new()),
            saved_v: Vec::new(),
            drhodt: Vec::new(),
            eta: Vec::new(),
            int_dvdt: Vec::new(),
            int_dedt: Vec::new(),
            art_dvdt: zero(),
            art_visc_dedt: vec![0.0; tnp],
            max_phi_ij: 0.0,
            ext_dvdt: zero(),
            magnitude_ext_dvdt: vec![0.0; tnp],
            loads: Vec::new(),
            hsml_at_start: Vec::new(),
            art_heat: vec![0.0; tnp],
            avg_v: zero(),
            shift_dv: Vec::new(),
            mirror_sources: Vec::new(),
            conduction: Vec::new(),
        };
        for pass in &self.passes {
            self.run(pass, geom, &mut l, dt, previous)?;
        }
        // The totals, real particles only.
        let nrp = geom.nrp;
        let mut dvdt: Vec<[f64; D]> = (0..nrp)
            .map(|i| {
                std::array::from_fn(|d| l.int_dvdt[i][d] + l.ext_dvdt[i][d] + l.art_dvdt[i][d])
            })
            .collect();
        // The shift's velocity change, as a rate over the step (crate::beyond::shifting).
        for (i, dv) in l.shift_dv.iter().enumerate() {
            for d in 0..D {
                dvdt[i][d] += dv[d] / *dt;
            }
        }
        let dedt = (0..nrp)
            .map(|i| {
                l.int_dedt[i]
                    + l.art_visc_dedt[i]
                    + l.art_heat[i]
                    + l.conduction.get(i).copied().unwrap_or(0.0)
            })
            .collect();
        // The dummy bodies' particles move with the body's half-step velocity (Eq. (33)).
        dummy_body::restore_velocity(geom, &l.saved_v);
        let rates = Rates {
            dvdt,
            dedt,
            drhodt: l.drhodt,
            avg_v: l.avg_v,
        };
        Ok((rates, l.loads))
    }

    /// One pass on the state and the step's locals.
    fn run(
        &self,
        pass: &Pass<D>,
        geom: &mut Particles<D>,
        l: &mut Locals<D>,
        dt: &mut f64,
        previous: &[BodyLoad],
    ) -> Result<()> {
        let bodies = &self.bodies[..];
        match pass {
            Pass::VirtualParticles { example, layout } => {
                virtual_particles(geom, *example, *layout)
            }
            Pass::MirrorEnds { walls, reach } => {
                l.mirror_sources = crate::beyond::mirror_ends::mirror_ends(geom, walls, *reach);
                l.fit(geom.tnp());
            }
            Pass::MirrorDensity => {
                crate::beyond::mirror_ends::mirror_state(geom, &l.mirror_sources)
            }
            Pass::Search {
                kernel,
                nnps,
                max_nia,
            } => l.ia = search(geom, kernel, *nnps, *max_nia)?,
            Pass::SplitBodyPairs => {
                let ia = std::mem::take(&mut l.ia);
                (l.ia, l.body_pairs) = split_pairs(geom, ia, bodies);
            }
            Pass::BodyMotions => {
                let g = self.gravity;
                if D == 3 {
                    let m = dummy_body_3d::body_motions_3d(
                        geom,
                        bodies,
                        &self.points,
                        previous,
                        g,
                        *dt,
                    );
                    l.saved_v = dummy_body_3d::set_body_velocity_3d(geom, bodies, &m);
                    l.motions = Motions::Spatial(m);
                } else {
                    let m = dummy_body::body_motions(geom, bodies, previous, g, *dt);
                    l.saved_v = dummy_body::set_body_velocity(geom, bodies, &m);
                    l.motions = Motions::Planar(m);
                }
            }
            Pass::SummationDensity { kernel, normalized } => {
                summation_density(geom, &l.ia, kernel, *normalized)
            }
            Pass::ContinuityDensity { sign_flipped } => {
                l.drhodt = continuity_density(geom, &l.ia, *sign_flipped)
            }
            Pass::DensityDiffusion {
                delta,
                water,
                gravity,
            } => crate::beyond::density_diffusion::density_diffusion(
                geom,
                &l.ia,
                *delta,
                water,
                *gravity,
                &mut l.drhodt,
            ),
            Pass::DummyWalls { walls, constants } => {
                crate::beyond::ghost_part::ghost_part(geom, &l.ia, walls, constants)
            }
            Pass::DummyBodies { constants } => match &l.motions {
                Motions::Spatial(m) => {
                    dummy_body_3d::dummy_body_part_3d(geom, &l.ia, bodies, constants, m)
                }
                Motions::Planar(m) => {
                    dummy_body::dummy_body_part(geom, &l.ia, bodies, constants, m)
                }
            },
            Pass::KernelCorrection => {
                crate::beyond::kernel_correction::kernel_correction(geom, &mut l.ia)
            }
            Pass::Viscosity => l.eta = viscosity(geom),
            Pass::WaterViscosity { eta } => {
                l.eta = crate::beyond::water_viscosity::water_viscosity(geom, *eta)
            }
            Pass::InternalForce {
                sph,
                flp,
                part_approx,
                visc,
                water,
                isothermal_sound_speed,
            } => {
                let int = match water {
                    None => internal_force(geom, &l.eta, &l.ia, sph, flp, *isothermal_sound_speed),
                    Some(water) => {
                        let deformation = rate_of_deformation(geom, &l.eta, &l.ia, *visc);
                        crate::beyond::tait::eos(geom, flp.gamma, water, *isothermal_sound_speed);
                        pressure_and_viscous_forces(
                            geom,
                            &l.eta,
                            &l.ia,
                            *part_approx,
                            *visc,
                            &deformation,
                        )
                    }
                };
                (l.int_dvdt, l.int_dedt) = (int.dvdt, int.dedt);
            }
            Pass::MorrisViscosity => {
                let (dv, de) =
                    crate::beyond::laminar_viscosity::laminar_viscosity(geom, &l.eta, &l.ia);
                for i in 0..geom.tnp() {
                    for d in 0..D {
                        l.int_dvdt[i][d] += dv[i][d];
                    }
                    l.int_dedt[i] += de[i];
                }
            }
            Pass::ArtificialViscosity { alpha, beta } => {
                let av = art_visc(geom, &l.ia, *alpha, *beta);
                (l.art_dvdt, l.art_visc_dedt, l.max_phi_ij) = (av.dvdt, av.dedt, av.max_phi);
            }
            Pass::ExternalForce { sph } => {
                let ext = crate::external_force::external_force(
                    geom,
                    self.pairs_ext(geom, l).as_ref().unwrap_or(&l.ia),
                    sph,
                );
                (l.ext_dvdt, l.magnitude_ext_dvdt) = (ext.dvdt, ext.magnitude);
            }
            Pass::PaperBoundaryForce { sph, k_radial } => {
                let ext = crate::paper::boundary_force::external_force(
                    geom,
                    self.pairs_ext(geom, l).as_ref().unwrap_or(&l.ia),
                    sph,
                    *k_radial,
                );
                (l.ext_dvdt, l.magnitude_ext_dvdt) = (ext.dvdt, ext.magnitude);
            }
            Pass::BodyLoads => self.body_loads(geom, l),
            Pass::AdaptiveTimeStep {
                ts_type,
                alpha,
                beta,
            } => match ts_type {
                TsType::Fixed => {}
                TsType::Monaghan1992 => {
                    *dt = adaptive_dt_monaghan_1992(
                        geom,
                        *alpha,
                        *beta,
                        l.max_phi_ij,
                        &l.magnitude_ext_dvdt,
                    )
                }
                TsType::MonaghanKos1999 => *dt = adaptive_dt_monaghan_kos_1999(geom, l.max_phi_ij),
            },
            Pass::SmoothingLength { sle, sigma } => {
                l.hsml_at_start = geom.hsml.clone();
                hsml_update(geom, &l.ia, *sle, *sigma, *dt);
            }
            Pass::ArtificialHeat { alpha, beta, form } => {
                l.art_heat = art_heat(geom, &l.ia, *alpha, *beta, *form)
            }
            Pass::Conductivity { alpha_u } => {
                l.conduction = crate::beyond::artificial_conductivity::artificial_conductivity(
                    geom, &l.ia, *alpha_u,
                )
            }
            Pass::AverageVelocity { epsilon } => l.avg_v = av_vel(geom, &l.ia, *epsilon),
            Pass::DiscardSmoothingLength => {
                // SPHM's single_step does not return `sph`: the new h served this step only.
                geom.hsml = std::mem::take(&mut l.hsml_at_start);
            }
            Pass::Shifting { kernel, a } => {
                let dx = (geom.mass[0] / crate::beyond::tait::TAIT_RHO0).powf(1.0 / D as f64);
                l.shift_dv = crate::beyond::shifting::shifting(geom, &l.ia, kernel, *a, dx);
            }
            Pass::TransportVelocity { pb } => {
                l.shift_dv =
                    crate::beyond::transport_velocity::transport_velocity(geom, &l.ia, *pb, *dt);
            }
        }
        Ok(())
    }

    /// The pairs of the boundary force: without a dummy body's particles (their load is
    /// the pair forces' reaction), `None` for all of them.
    fn pairs_ext(&self, geom: &Particles<D>, l: &Locals<D>) -> Option<Pairs<D>> {
        let dummy = self.bodies.iter().any(|b| b.model == BodyModel::Dummy);
        dummy.then(|| without_bodies(geom, &l.ia))
    }

    /// Sec. 8: the normal force between the fluid and the normal-force bodies, and each
    /// dummy body's load from the pair forces' reactions on its particles.
    fn body_loads(&self, geom: &Particles<D>, l: &mut Locals<D>) {
        let tnp = geom.tnp();
        let (f, mut loads) = body_force(geom, &l.body_pairs, &self.bodies, &self.points);
        for i in 0..tnp {
            for d in 0..D {
                l.ext_dvdt[i][d] += f[i][d];
            }
        }
        if self.bodies.iter().any(|b| b.model == BodyModel::Dummy) {
            // The reactions of the pair forces on the body's particles.
            let pair_dvdt: Vec<[f64; D]> = (0..tnp)
                .map(|i| std::array::from_fn(|d| l.int_dvdt[i][d] + l.art_dvdt[i][d]))
                .collect();
            let dummy = match &l.motions {
                Motions::Spatial(m) => {
                    dummy_body_3d::dummy_loads_3d(geom, &self.bodies, m, &pair_dvdt)
                }
                Motions::Planar(m) => dummy_body::dummy_loads(geom, &self.bodies, m, &pair_dvdt),
            };
            for (l, q) in loads.iter_mut().zip(&dummy) {
                for d in 0..3 {
                    l.force[d] += q.force[d];
                    l.torque[d] += q.torque[d];
                }
            }
        }
        l.loads = loads;
    }
}

/// The pairs of `ia` without a particle of a floating body.
fn without_bodies<const D: usize>(geom: &Particles<D>, ia: &Pairs<D>) -> Pairs<D> {
    let body = |i: usize| body_of(geom.part_type[i]).is_some();
    let mut out = Pairs::default();
    for n in 0..ia.niap() {
        let (i, j) = (ia.i[n], ia.j[n]);
        if !body(i) && !body(j) {
            out.push(i, j, ia.w[n], ia.dwdx[n]);
        }
    }
    out
}

/// The initial state of a run: the scene built from its walls (`crate::scene::walls`)
/// where the originals have none, else the example of [`crate::input`] (the shock
/// tube's h = `sph.hsml_factor` (m/rho)^(1/d) when that is set).
pub fn initial_state<const D: usize>(p: &Setup) -> Particles<D> {
    if crate::scene::walls::builds_scene(p) {
        crate::scene::walls::initial_state(p)
    } else {
        let mut g: Particles<D> = crate::input::input(p);
        let factor = p.ext.sph.hsml_factor;
        if factor > 0.0 && p.example == crate::parameters::Example::ShockTube {
            // The tube's h from its local spacing (m/rho)^(1/d), as sph.sle = 1 sets it
            // at every step after the first: SPHM's one h = 2 dx of the sparse side is
            // eight spacings of the dense one.
            for i in 0..g.nrp {
                g.hsml[i] = factor * (g.mass[i] / g.rho[i]).powf(1.0 / D as f64);
            }
        }
        g
    }
}
