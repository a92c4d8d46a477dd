//! Ports no original routine: the fast engine: the step of [`crate::time_integration`] in
//! its own arithmetic.
//!
//! Free of the originals' order of operations, it computes the same quantities as the
//! literal port (tested against it, field by field, to a stated tolerance), as fast as
//! it can:
//!
//! - **Pairs** ([`neighbours`]): a cell list kept as a Verlet list, filtered at each step
//!   with the literal test (so the pairs are exactly the literal search's); each pair
//!   stores j, W and F with dW/dx_i = F (x_i - x_j): 20 bytes.
//! - **Kernels** ([`kernel`]): from r^2, with products by 1/h, every piece computed and
//!   the pair's own selected, a part's pairs in one loop compiled for AVX-512, AVX2 + FMA
//!   and the baseline, chosen at run time. The pair passes run four pairs of a row at a
//!   time over per-particle records (`parts::run_lanes`, compiled for the same targets);
//!   the cavity's momentum pass in explicit AVX2 lanes where the CPU has them.
//! - **Fused passes**, each pair term computed once for both partners (symmetric sums):
//!   (A) density (summation, CSPM or continuity) from the kernel values; (B) the deviator
//!   of the rate of deformation with div v in the same sum (its trace), when viscous or
//!   when `sle = 2` or artificial heat need div v; (C) one momentum-and-energy pass: the
//!   pressure term, the viscous stress (eta D'/rho^2 of both partners as one symmetric
//!   tensor a particle), the artificial viscosity and both energy terms as one factor a
//!   pair (Morris' viscosity, `sph.visc_form = 2`, in the same pass in place of the
//!   stress); then the boundary force from the fluid particles' rows, artificial heat,
//!   XSPH and shifting (one pass: the weighted kernel gradient and grad v) when on. With
//!   dummy walls (`walls.model = 2`, Adami et al. 2012) the fluid's equation of state and
//!   the dummies' sums over the tails of the fluid's rows come between (A) and (B). With
//!   the kernel-gradient correction (`sph.kernel_correction`, Bonet & Lok 1999) a pass
//!   over the pairs sums M_i after those, and each pair's corrected gradient is stored
//!   (D numbers a pair) for (B), (C), artificial heat and shifting to read in place of
//!   F (x_i - x_j), as the literal port's passes after its correction. The
//!   equation of state (Morris' or Tait), the totals and the leap-frog updates are
//!   per-particle loops.
//! - **What a scene does not need is skipped, decided once per run**: no viscous terms when
//!   every eta is zero (a gas) or `sph.visc` is off, no boundary pass without virtual
//!   particles, no div v without artificial heat or `sle = 2`, no CSPM pass when off, and
//!   no pair of two virtual particles in the passes whose contributions to them no rate
//!   reads (momentum, energy, artificial viscosity, heat, XSPH, continuity).
//! - **Threads** ([`parts`]): the rows cut into parts by the pairs alone, each part into
//!   a buffer of its own, added in part order: the same bits for any number of threads.
//!
//! `parts` stays in the originals' order (the engine does not reorder particles), and a
//! step depends on the state and the saved rates only (the pairs do not depend on when
//! the Verlet list was built, nor the parts on the candidates), so a restarted run equals
//! the uninterrupted one bit for bit. [`unsupported`] says what the engine does not
//! compute; such a run steps with the literal port.

#[cfg(target_arch = "x86_64")]
mod avx2;
pub mod kernel;
pub mod neighbours;
pub mod parts;

use crate::eos::p_gas;
use crate::external_force::normal_force;
use crate::parameters::{
    ArtHeatForm, BoundaryForceApproach, Example, Flp, FluidType, Geom, Layout, Nnps, Nsym,
    Parameters, PartApprox, QuinticNorm, Quirks, Skf, Sle, Sph, Tip, TsType,
};
use crate::particles::{Particles, GAS};
use crate::scheme::keys::{Setup, ViscForm};
use crate::time_integration::clamp_energy;
use anyhow::{bail, Context, Result};
use kernel::KernelSpec;
use neighbours::Neighbours;
use parts::{fill, per_block, run, run_lanes, run_rows, Buffers, PairView, L};

/// Where a momentum record (`D` dimensions) holds its fields after x and v (D numbers
/// each): the pressure factor, 1/rho, rho, c, h, m, then the stress (or eta).
const fn momentum_offsets(d: usize) -> [usize; 7] {
    let o = 2 * d;
    [o, o + 1, o + 2, o + 3, o + 4, o + 5, o + 6]
}

/// Why the fast engine cannot step a run of these parameters (`None`: it can). The one
/// list of what it supports: each switch is named below with the values it computes, so
/// that a new switch or value does not compile until it is listed here.
pub fn unsupported(p: &Setup) -> Option<String> {
    // Floating bodies (SPHM paper Sec. 8) have their pair pass and integrator in the
    // literal port only.
    if !p.ext.bodies.is_empty() {
        return Some(format!(
            "floating rigid bodies ([[body]], {} of them)",
            p.ext.bodies.len()
        ));
    }
    // The wall models, equations of state, viscosity forms, shifting and boundary-force
    // forms that only the literal port has (they name themselves).
    if let Some(why) = crate::scene::walls::literal_only(p) {
        return Some(why.into());
    }
    let Parameters {
        example,
        geom,
        sph,
        tip,
        flp,
        quirks,
    } = &p.port;
    let Geom {
        dim,
        nsym,
        nrp: _,
        max_nrp: _,
        x_mingeom: _,
        x_maxgeom: _,
        y_mingeom: _,
        y_maxgeom: _,
        z_mingeom: _,
        z_maxgeom: _,
    } = geom;
    if !(1..=3).contains(dim) {
        return Some(format!("geom.dim = {dim}"));
    }
    match example {
        Example::ShockTube
        | Example::ShearCavity
        | Example::DamCollapse
        | Example::Box3d
        | Example::HydrostaticTank
        | Example::HydrostaticTank3d => {}
        Example::FloatingBox | Example::FloatingBox3d => return Some("the floating box".into()),
    }
    match nsym {
        Nsym::None | Nsym::Axial | Nsym::Central => {}
    }
    #[allow(non_snake_case)]
    let Sph {
        skf,
        part_approx,
        NNPS,
        sle,
        sle_sigma: _,
        sum_density: _,
        normalized_density: _,
        avg_velocity: _,
        epsilon: _,
        virtual_part,
        visc: _,
        ext_force: _,
        gravity_force: _,
        g: _,
        visc_artificial: _,
        alpha: _,
        beta: _,
        heat_artificial: _,
        heat_alpha: _,
        heat_beta: _,
        boundary_force_approach,
        rr0: _,
        n_1: _,
        n_2: _,
        dd: _,
        max_nia: _,
    } = sph;
    match skf {
        Skf::CubicSpline | Skf::Gauss | Skf::Quintic | Skf::Quartic => {}
    }
    match part_approx {
        PartApprox::SumOverProduct | PartApprox::SumOfRatios => {}
    }
    // The engine has its own search: NNPS picks the literal engine's.
    match NNPS {
        Nnps::Direct | Nnps::LinkList => {}
    }
    match sle {
        Sle::Fixed | Sle::FromDensity | Sle::Evolved => {}
    }
    match boundary_force_approach {
        BoundaryForceApproach::LennardJones
        | BoundaryForceApproach::MonaghanKos1999
        | BoundaryForceApproach::Monaghan2003 => {}
        BoundaryForceApproach::Radial => return Some("the radial boundary force".into()),
    }
    let walled = matches!(
        example,
        Example::ShearCavity
            | Example::DamCollapse
            | Example::HydrostaticTank
            | Example::HydrostaticTank3d
    );
    if *virtual_part && !walled {
        return Some(format!("virtual particles in {example}"));
    }
    let Tip {
        nstart: _,
        ts_type,
        dt: _,
        max_nts: _,
    } = tip;
    match ts_type {
        TsType::Fixed | TsType::Monaghan1992 | TsType::MonaghanKos1999 => {}
    }
    let Flp {
        fluid_type,
        gamma: _,
        c_art_water: _,
    } = flp;
    match fluid_type {
        FluidType::Gas | FluidType::Water => {}
    }
    let Quirks {
        frozen_energy: _,
        discard_hsml_update: _,
        continuity_sign_flipped: _,
        layout,
        art_heat_form,
        quintic_gradient_bug: _,
        isothermal_sound_speed: _,
        xsph_into_velocity: _,
        quintic_3d_norm,
        sphm_errors: _,
        boundary_force_form: _,
    } = quirks;
    match (layout, art_heat_form, quintic_3d_norm) {
        (Layout::Sphm | Layout::Liu, ArtHeatForm::Sphm | ArtHeatForm::Liu, QuinticNorm::Sphm)
        | (Layout::Sphm | Layout::Liu, ArtHeatForm::Sphm | ArtHeatForm::Liu, QuinticNorm::Liu) => {}
    }
    None
}

/// What the next step's predictor reads (SPHM `tip.dvdt`, `tip.dedt`, `tip.drhodt`) and
/// the XSPH correction, flat: the rates a restart keeps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FastRates {
    /// Real particles, `nrp * D`.
    pub dvdt: Vec<f64>,
    /// Real particles.
    pub dedt: Vec<f64>,
    /// Every particle (continuity density only; empty otherwise).
    pub drhodt: Vec<f64>,
    /// Every particle, `tnp * D` (zero when XSPH is off).
    pub avg_v: Vec<f64>,
}

/// The switches of a run, resolved once.
#[derive(Clone, Debug)]
struct Plan {
    p: Setup,
    kernel: KernelSpec,
    /// `geom.nsym` as a number.
    nsym: f64,
    /// div v needed (`sle = 2` or artificial heat).
    need_div_v: bool,
    /// Morris' viscosity (`sph.visc_form = 2`) in place of the deviator's.
    morris: bool,
    /// Dummy wall particles (`walls.model = 2`).
    dummy: bool,
    /// The kernel-gradient correction (`sph.kernel_correction`).
    kc: bool,
}

/// The fast engine of a run in `D` dimensions, with its scratch (kept between steps).
#[derive(Clone, Debug)]
pub struct FastEngine<const D: usize> {
    plan: Plan,
    nb: Neighbours,
    bufs: Buffers,
    /// The rates of the last step.
    pub rates: FastRates,
    /// eta of every particle, and whether any is non-zero (set at the first step).
    eta: Vec<f64>,
    viscous: bool,
    out_a: Vec<f64>,
    out_b: Vec<f64>,
    out_c: Vec<f64>,
    out_x: Vec<f64>,
    mor: Vec<f64>,
    pf: Vec<f64>,
    inv_rho: Vec<f64>,
    stress: Vec<f64>,
    entropy: Vec<f64>,
    div_v: Vec<f64>,
    ext: Vec<f64>,
    ext_mag: Vec<f64>,
    heat: Vec<f64>,
    q: Vec<f64>,
    e0: Vec<f64>,
    rho0: Vec<f64>,
    v0: Vec<f64>,
    hsml_saved: Vec<f64>,
    /// The velocity and the normal of each dummy particle's wall, `nvp * D`.
    wall_v: Vec<f64>,
    wall_n: Vec<f64>,
    /// The dummy particles' sums over their fluid partners, [`GHOST_F`] numbers each.
    ghost: Vec<f64>,
    /// The shifting pass's sums: the shift's D, then grad v's D x D.
    shift: Vec<f64>,
    /// Per-particle records of a pass's inputs (as f64, `R` a particle).
    rec: Vec<f64>,
    /// The kernel correction: M_i's sums (`D * D` a particle), L_i (the same), and each
    /// pair's corrected gradient (`D` a pair, indexed as the pairs).
    moment: Vec<f64>,
    lmat: Vec<f64>,
    gc: Vec<f64>,
    pair_steps: u64,
}

/// Components of a symmetric D x D tensor: (a, b) with a <= b, row by row.
const fn nt(d: usize) -> usize {
    d * (d + 1) / 2
}

/// The index of (a, b), a <= b, among the `nt(D)` components.
#[inline(always)]
fn tix<const D: usize>(a: usize, b: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    // Rows 0..a hold D, D-1, ... components.
    a * D - a * (a + 1) / 2 + b
}

impl<const D: usize> FastEngine<D> {
    /// The engine of these parameters, before any step.
    pub fn new(p: &Setup) -> Self {
        let sph = &p.sph;
        FastEngine {
            plan: Plan {
                p: p.clone(),
                kernel: KernelSpec::new::<D>(p),
                nsym: p.geom.nsym.code() as f64,
                need_div_v: sph.sle == Sle::Evolved || sph.heat_artificial,
                morris: p.ext.sph.visc_form == ViscForm::Morris,
                dummy: crate::scene::walls::uses_dummy(p),
                kc: p.ext.sph.kernel_correction,
            },
            nb: Neighbours::default(),
            bufs: Buffers::default(),
            rates: FastRates::default(),
            eta: Vec::new(),
            viscous: false,
            out_a: Vec::new(),
            out_b: Vec::new(),
            out_c: Vec::new(),
            out_x: Vec::new(),
            mor: Vec::new(),
            pf: Vec::new(),
            inv_rho: Vec::new(),
            stress: Vec::new(),
            entropy: Vec::new(),
            div_v: Vec::new(),
            ext: Vec::new(),
            ext_mag: Vec::new(),
            heat: Vec::new(),
            q: Vec::new(),
            e0: Vec::new(),
            rho0: Vec::new(),
            v0: Vec::new(),
            hsml_saved: Vec::new(),
            wall_v: Vec::new(),
            wall_n: Vec::new(),
            ghost: Vec::new(),
            shift: Vec::new(),
            rec: Vec::new(),
            moment: Vec::new(),
            lmat: Vec::new(),
            gc: Vec::new(),
            pair_steps: 0,
        }
    }

    /// Forget the Verlet list: the next step builds it again (the pairs are the same).
    pub fn forget_candidates(&mut self) {
        self.nb.forget();
    }

    /// How many times the Verlet list has been built.
    pub fn candidate_builds(&self) -> usize {
        self.nb.builds
    }

    /// Pairs of the last step.
    pub fn pairs(&self) -> usize {
        self.nb.niap
    }

    /// Pairs of all the steps so far, added up.
    pub fn pair_steps(&self) -> u64 {
        self.pair_steps
    }

    /// One pass of the time loop: step `its + 1`, advancing `its`, `time` and (adaptive)
    /// `dt`.
    pub fn step(
        &mut self,
        parts: &mut Particles<D>,
        its: &mut usize,
        time: &mut f64,
        dt: &mut f64,
    ) -> Result<()> {
        let next = *its + 1;
        crate::engine::in_pool(|| self.step_in_pool(parts, next, dt))
            .with_context(|| format!("at step {next}"))?;
        *time += *dt;
        *its = next;
        Ok(())
    }

    fn step_in_pool(&mut self, g: &mut Particles<D>, its: usize, dt_step: &mut f64) -> Result<()> {
        let nrp = g.nrp;
        let first = its == 1;
        let sum_density = self.plan.p.sph.sum_density;
        if !first && self.rates.dvdt.len() != nrp * D {
            bail!(
                "step {its} needs the rates of step {} (SPHM's tip.dvdt), which this state \
                 does not have: a run starts at step 1 (tip.nstart = 0) or continues with \
                 --restart",
                its - 1
            );
        }
        let (nsym, frozen) = (self.plan.nsym, self.plan.p.quirks.frozen_energy);
        if !first {
            // Keep e0, rho0, v0 and predict e, rho, v to the half step (as the literal
            // port: per particle, the same operations).
            let dt = *dt_step;
            let r = &self.rates;
            self.e0.clear();
            self.e0.extend_from_slice(&g.e[..nrp]);
            for i in 0..nrp {
                let de = energy_rate(g, r, i, nsym, frozen);
                g.e[i] = clamp_energy(g.e[i] + (dt / 2.0) * de);
            }
            if !sum_density {
                self.rho0.clear();
                self.rho0.extend_from_slice(&g.rho[..nrp]);
                for i in 0..nrp {
                    let drho = density_rate(g, r, i, nsym);
                    g.rho[i] += (dt / 2.0) * drho;
                }
            }
            self.v0.clear();
            self.v0.extend_from_slice(&g.v.as_flattened()[..nrp * D]);
            let dvdt = &r.dvdt;
            per_block(&mut g.v.as_flattened_mut()[..nrp * D], 1, |a, v| {
                for (n, v) in v.iter_mut().enumerate() {
                    *v += (dt / 2.0) * dvdt[a + n];
                }
            });
        }

        self.single_step(g, dt_step)?;

        let dt = *dt_step;
        let r = &self.rates;
        for i in 0..nrp {
            let de = energy_rate(g, r, i, nsym, frozen);
            let e = if first {
                g.e[i] + (dt / 2.0) * de
            } else {
                self.e0[i] + dt * de
            };
            g.e[i] = clamp_energy(e);
        }
        if !sum_density {
            for i in 0..nrp {
                let drho = density_rate(g, r, i, nsym);
                g.rho[i] = if first {
                    g.rho[i] + (dt / 2.0) * drho
                } else {
                    self.rho0[i] + dt * drho
                };
            }
        }
        let sph = &self.plan.p.sph;
        let xsph_into_v = sph.avg_velocity && self.plan.p.quirks.xsph_into_velocity;
        let xsph_into_x = sph.avg_velocity && !self.plan.p.quirks.xsph_into_velocity;
        let (v0, dvdt, avg) = (&self.v0, &r.dvdt, &r.avg_v);
        let x = g.x.as_flattened_mut();
        let v = g.v.as_flattened_mut();
        let update = |n: usize, x: &mut f64, v: &mut f64| {
            let nv = if first {
                *v + (dt / 2.0) * dvdt[n]
            } else {
                v0[n] + dt * dvdt[n]
            };
            *v = if xsph_into_v { nv + avg[n] } else { nv };
            *x += dt * *v;
            if xsph_into_x {
                *x += dt * avg[n];
            }
        };
        for (n, (x, v)) in x[..nrp * D].iter_mut().zip(&mut v[..nrp * D]).enumerate() {
            update(n, x, v);
        }
        Ok(())
    }

    /// All the rates of one step on the state `g` (SPHM `single_step`).
    fn single_step(&mut self, g: &mut Particles<D>, dt: &mut f64) -> Result<()> {
        // (Setup holds no heap data but the bodies', none here: the copy allocates nothing.)
        let plan = self.plan.clone();
        let (sph, q) = (&plan.p.sph, &plan.p.quirks);
        let (tnp, nrp) = (g.tnp(), g.nrp);
        if !crate::scene::walls::builds_scene(&plan.p) && sph.virtual_part {
            crate::single_step::virtual_particles(g, plan.p.example, q.layout);
        }
        if self.eta.len() != tnp {
            // The particle types do not change during a run.
            if let Some(n) = (0..tnp).find(|&n| (g.part_type[n] > 0) != (n < nrp)) {
                bail!(
                    "particle {}: type {} among the {} {} particles (the fast engine \
                     needs the real particles first, then the virtual ones)",
                    n + 1,
                    g.part_type[n],
                    if n < nrp { nrp } else { tnp - nrp },
                    if n < nrp { "real" } else { "virtual" }
                );
            }
            self.eta = crate::viscosity::viscosity(g);
            // The dummy particles do not move: each keeps its wall.
            self.wall_v.clear();
            self.wall_n.clear();
            if plan.dummy {
                let walls = crate::scene::walls::scene_walls::<D>(&plan.p);
                for x in &g.x[nrp..] {
                    let w = &walls[crate::scene::walls::owner(&walls, x)];
                    self.wall_v.extend_from_slice(&w.velocity);
                    self.wall_n.extend_from_slice(&w.normal());
                }
            }
            self.viscous = sph.visc && self.eta.iter().any(|&e| e != 0.0);
        }
        let kernel = plan.kernel;
        self.nb
            .update::<D>(g.x.as_flattened(), &g.hsml, &kernel, sph.max_nia)?;
        self.pair_steps += self.nb.niap as u64;
        let nb = &self.nb;
        let view = nb.view();
        let part = &nb.part;
        // The passes whose contributions to virtual particles no rate reads skip the
        // rows of virtual particles (only pairs of two virtual particles).
        let real_rows = if g.nvp > 0 { nrp } else { tnp };
        let x = g.x.as_flattened();
        let mass = &g.mass[..];

        // (A) Density.
        if sph.sum_density {
            let h = &g.hsml[..];
            let sd = |n: usize| kernel.self_value::<D>(h[n]) * mass[n];
            if sph.normalized_density {
                let rho = &g.rho[..];
                fill(&mut self.mor, tnp, |n| mass[n] / rho[n]);
                let mor = &self.mor;
                run::<2, (f64, f64)>(
                    view,
                    part,
                    &mut self.bufs,
                    &mut self.out_a,
                    tnp,
                    tnp,
                    #[inline(always)]
                    move |i| (mass[i], mor[i]),
                    #[inline(always)]
                    move |&(mi, ri), j, k| {
                        let w = view.w[k];
                        ([mass[j] * w, mor[j] * w], [mi * w, ri * w])
                    },
                );
                let a = &self.out_a;
                fill(&mut self.q, tnp, |n| {
                    let s = sd(n);
                    (s + a[2 * n]) / (s / rho[n] + a[2 * n + 1])
                });
                g.rho.copy_from_slice(&self.q);
            } else {
                run::<1, f64>(
                    view,
                    part,
                    &mut self.bufs,
                    &mut self.out_a,
                    tnp,
                    tnp,
                    #[inline(always)]
                    move |i| mass[i],
                    #[inline(always)]
                    move |&mi, j, k| {
                        let w = view.w[k];
                        ([mass[j] * w], [mi * w])
                    },
                );
                let a = &self.out_a;
                fill(&mut self.q, tnp, |n| sd(n) + a[n]);
                g.rho.copy_from_slice(&self.q);
            }
            self.rates.drhodt.clear();
        } else {
            let v = g.v.as_flattened();
            let sign = if q.continuity_sign_flipped { -1.0 } else { 1.0 };
            run::<1, ([f64; D], [f64; D], f64)>(
                view,
                part,
                &mut self.bufs,
                &mut self.rates.drhodt,
                tnp,
                real_rows,
                #[inline(always)]
                move |i| (row::<D>(x, i), row::<D>(v, i), mass[i]),
                #[inline(always)]
                move |(xi, vi, mi), j, k| {
                    let f = view.f[k];
                    let (xj, vj) = (row::<D>(x, j), row::<D>(v, j));
                    let mut vcc = 0.0;
                    for d in 0..D {
                        vcc += (vi[d] - vj[d]) * (f * (xi[d] - xj[d]));
                    }
                    let vcc = sign * vcc;
                    ([mass[j] * vcc], [mi * vcc])
                },
            );
        }

        // The dummy wall particles' p, rho and v from the fluid (Adami et al. 2012), with
        // the fluid's p from the new density.
        if plan.dummy {
            let (flp, water) = (&plan.p.flp, plan.p.water_eos());
            for n in 0..nrp {
                (g.p[n], g.c[n]) = if g.part_type[n].abs() == GAS {
                    p_gas(g.rho[n], g.e[n], flp.gamma, q.isothermal_sound_speed)
                } else {
                    water.water(g.rho[n])
                };
            }
            dummy_walls(
                &self.nb,
                &plan.p,
                g,
                &self.wall_v,
                &self.wall_n,
                &mut self.ghost,
            );
        }
        // The kernel-gradient correction (Bonet & Lok 1999, crate::beyond::kernel_correction) on
        // the new density and the dummy particles' state: every pass from here on reads
        // the corrected gradients (as the literal port's), the density above the plain.
        if plan.kc {
            match D {
                1 => self.kernel_correction::<1>(g, real_rows),
                2 => self.kernel_correction::<4>(g, real_rows),
                _ => self.kernel_correction::<9>(g, real_rows),
            }
        }
        let nb = &self.nb;
        let (view, part) = (pair_view(nb, &self.gc, plan.kc, D), &nb.part);
        let x = g.x.as_flattened();
        let mass = &g.mass[..];

        // (B) The deviator of the rate of deformation and div v, with the new density.
        let rho = &g.rho[..];
        let v = g.v.as_flattened();
        let deviator = self.viscous && !plan.morris;
        if deviator || plan.need_div_v {
            fill(&mut self.mor, tnp, |n| mass[n] / rho[n]);
        }
        if deviator {
            match (D, plan.kc) {
                (1, false) => self.deviator::<2, false>(g, tnp),
                (2, false) => self.deviator::<4, false>(g, tnp),
                (_, false) => self.deviator::<7, false>(g, tnp),
                (1, true) => self.deviator::<2, true>(g, tnp),
                (2, true) => self.deviator::<4, true>(g, tnp),
                (_, true) => self.deviator::<7, true>(g, tnp),
            }
        } else if plan.need_div_v {
            let mor = &self.mor;
            run::<1, ([f64; D], [f64; D], f64)>(
                view,
                part,
                &mut self.bufs,
                &mut self.div_v,
                tnp,
                tnp,
                #[inline(always)]
                move |i| (row::<D>(x, i), row::<D>(v, i), mor[i]),
                #[inline(always)]
                move |(xi, vi, ri), j, k| {
                    let (xj, vj) = (row::<D>(x, j), row::<D>(v, j));
                    let dw = gradient::<D>(&view, k, xi, &xj);
                    let mut vdw = (vj[0] - vi[0]) * dw[0];
                    for d in 1..D {
                        vdw += (vj[d] - vi[d]) * dw[d];
                    }
                    ([mor[j] * vdw], [ri * vdw])
                },
            );
        }

        // The equation of state (as the literal port, per particle).
        let (flp, water) = (&plan.p.flp, plan.p.water_eos());
        let iso = q.isothermal_sound_speed;
        for n in 0..tnp {
            (g.p[n], g.c[n]) = if g.part_type[n].abs() == GAS {
                p_gas(g.rho[n], g.e[n], flp.gamma, iso)
            } else {
                water.water(g.rho[n])
            };
        }

        // (C) Momentum and energy: pressure, viscous stress, artificial viscosity.
        let pa2 = sph.part_approx == PartApprox::SumOfRatios;
        {
            let (rho, p) = (&g.rho[..], &g.p[..]);
            if pa2 {
                fill(&mut self.pf, tnp, |n| p[n] / (rho[n] * rho[n]));
            } else {
                fill(&mut self.inv_rho, tnp, |n| 1.0 / rho[n]);
            }
        }
        if deviator {
            let nt = nt(D);
            let (rho, eta) = (&g.rho[..], &self.eta);
            let dev = &self.out_b;
            let fb = nt + 1;
            self.stress.resize(tnp * nt, 0.0);
            for n in 0..tnp {
                let s = if pa2 {
                    eta[n] / (rho[n] * rho[n])
                } else {
                    eta[n]
                };
                for c in 0..nt {
                    self.stress[n * nt + c] = 2.0 * s * dev[n * fb + c];
                }
            }
        }
        // The viscous term of the momentum pass: none, the deviator's stress or Morris'.
        let vk = match (self.viscous, plan.morris) {
            (false, _) => 0,
            (true, false) => 1,
            (true, true) => 2,
        };
        match (pa2, vk, sph.visc_artificial) {
            (true, 0, true) => self.momentum::<true, 0, true>(g, real_rows, plan.kc),
            (true, 0, false) => self.momentum::<true, 0, false>(g, real_rows, plan.kc),
            (true, 1, true) => self.momentum::<true, 1, true>(g, real_rows, plan.kc),
            (true, 1, false) => self.momentum::<true, 1, false>(g, real_rows, plan.kc),
            (true, _, true) => self.momentum::<true, 2, true>(g, real_rows, plan.kc),
            (true, _, false) => self.momentum::<true, 2, false>(g, real_rows, plan.kc),
            (false, 0, true) => self.momentum::<false, 0, true>(g, real_rows, plan.kc),
            (false, 0, false) => self.momentum::<false, 0, false>(g, real_rows, plan.kc),
            (false, 1, true) => self.momentum::<false, 1, true>(g, real_rows, plan.kc),
            (false, 1, false) => self.momentum::<false, 1, false>(g, real_rows, plan.kc),
            (false, _, true) => self.momentum::<false, 2, true>(g, real_rows, plan.kc),
            (false, _, false) => self.momentum::<false, 2, false>(g, real_rows, plan.kc),
        }
        let max_phi = if sph.visc_artificial && plan.p.tip.ts_type != TsType::Fixed {
            self.max_phi(g)
        } else {
            0.0
        };

        // External forces: gravity, and the boundary force from the fluid particles' rows.
        self.ext.clear();
        self.ext.resize(tnp * D, 0.0);
        if sph.ext_force {
            if sph.gravity_force {
                for n in 0..tnp {
                    self.ext[n * D + D - 1] = sph.g;
                }
            }
            if g.nvp > 0 {
                self.boundary_force(g);
            }
        }
        let ts = plan.p.tip.ts_type;
        match ts {
            TsType::Fixed => {}
            TsType::Monaghan1992 => {
                self.ext_mag.clear();
                self.ext_mag
                    .extend((0..tnp).map(|n| crate::particles::norm::<D>(row::<D>(&self.ext, n))));
                let (alpha, beta) = (sph.alpha, sph.beta);
                let mut dt_cv = f64::INFINITY;
                let mut dt_f = f64::INFINITY;
                for n in 0..tnp {
                    let (h, c) = (g.hsml[n], g.c[n]);
                    dt_cv = dt_cv.min(h / (c + 0.6 * (alpha * c + beta * max_phi)));
                    dt_f = dt_f.min((h / self.ext_mag[n]).sqrt());
                }
                *dt = (0.4 * dt_cv).min(0.25 * dt_f);
            }
            TsType::MonaghanKos1999 => {
                *dt = (0..tnp)
                    .map(|n| 0.3 * g.hsml[n] / (g.c[n] + max_phi))
                    .fold(f64::INFINITY, f64::min);
            }
        }

        // The smoothing length (real particles), as the literal port.
        if sph.sle != Sle::Fixed {
            if q.discard_hsml_update {
                self.hsml_saved.clear();
                self.hsml_saved.extend_from_slice(&g.hsml[..nrp]);
            }
            match sph.sle {
                Sle::FromDensity => {
                    for n in 0..nrp {
                        g.hsml[n] = sph.sle_sigma * (g.mass[n] / g.rho[n]).powf(1.0 / D as f64);
                    }
                }
                _ => {
                    for n in 0..nrp {
                        let dh = (g.hsml[n] / D as f64) * self.div_v[n];
                        g.hsml[n] += *dt * dh;
                        if g.hsml[n] <= 0.0 {
                            g.hsml[n] -= *dt * dh;
                        }
                    }
                }
            }
        }
        if sph.heat_artificial {
            self.art_heat(g, real_rows);
        }
        self.rates.avg_v.clear();
        self.rates.avg_v.resize(tnp * D, 0.0);
        if sph.avg_velocity {
            self.xsph(g, real_rows);
        }

        // Totals, real particles.
        let (c, ext) = (&self.out_c, &self.ext);
        fill(&mut self.rates.dvdt, nrp * D, |n| {
            let (i, d) = (n / D, n % D);
            c[i * (D + 1) + d] + ext[n]
        });
        let (ent, heat) = (&self.entropy, &self.heat);
        let (viscous, heated) = (deviator, sph.heat_artificial);
        fill(&mut self.rates.dedt, nrp, |i| {
            let mut de = c[i * (D + 1) + D];
            if viscous {
                de += ent[i];
            }
            if heated {
                de += heat[i];
            }
            de
        });
        if sph.sle != Sle::Fixed && q.discard_hsml_update {
            g.hsml[..nrp].copy_from_slice(&self.hsml_saved);
        }
        if self.plan.p.ext.sph.shifting > 0.0 {
            match D {
                1 => self.shifting::<2>(g, real_rows, *dt),
                2 => self.shifting::<6>(g, real_rows, *dt),
                _ => self.shifting::<12>(g, real_rows, *dt),
            }
        }
        Ok(())
    }

    /// Particle shifting (Sun et al. 2017, [`crate::beyond::shifting`]): the real particles moved,
    /// the velocity carried by (grad v) . dr as a rate over the step added to dv/dt.
    /// `F = D + D^2` outputs a particle.
    fn shifting<const F: usize>(&mut self, g: &mut Particles<D>, rows: usize, dt: f64) {
        use crate::beyond::shifting::{MAX_SHIFT_H, N, R};
        debug_assert_eq!(F, D + D * D);
        let tnp = g.tnp();
        let a = self.plan.p.ext.sph.shifting;
        let dx = (g.mass[0] / crate::beyond::tait::TAIT_RHO0).powf(1.0 / D as f64);
        let (mass, rho, h) = (&g.mass[..], &g.rho[..], &g.hsml[..]);
        fill(&mut self.mor, tnp, |n| mass[n] / rho[n]);
        let (x, v, mor) = (g.x.as_flattened(), g.v.as_flattened(), &self.mor);
        let kernel = self.plan.kernel;
        let nb = &self.nb;
        let view = pair_view(nb, &self.gc, self.plan.kc, D);
        run::<F, ([f64; D], [f64; D], f64, f64)>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut self.shift,
            tnp,
            rows,
            #[inline(always)]
            move |i| (row::<D>(x, i), row::<D>(v, i), mor[i], h[i]),
            #[inline(always)]
            move |(xi, vi, ri, hi), j, k| {
                let w = view.w[k];
                let (xj, vj) = (row::<D>(x, j), row::<D>(v, j));
                let hij = 0.5 * (hi + h[j]);
                let w_dx = kernel.one::<D>(dx * dx, 1.0 / hij).0;
                let fac = 1.0 + R * (w / w_dx).powi(N);
                let dw = gradient::<D>(&view, k, xi, &xj);
                let mut ci = [0.0; F];
                let mut cj = [0.0; F];
                for d in 0..D {
                    let t = fac * dw[d];
                    ci[d] = t * mor[j];
                    cj[d] = -t * ri;
                }
                for p in 0..D {
                    let vji = vj[p] - vi[p];
                    for b in 0..D {
                        let t = vji * dw[b];
                        ci[D + p * D + b] = mor[j] * t;
                        cj[D + p * D + b] = ri * t;
                    }
                }
                (ci, cj)
            },
        );
        let s = &self.shift;
        for i in 0..g.nrp {
            let h = g.hsml[i];
            let mut dr: [f64; D] = std::array::from_fn(|d| -a * 4.0 * h * h * s[i * F + d]);
            let len = dr.iter().map(|v| v * v).sum::<f64>().sqrt();
            if len > MAX_SHIFT_H * h {
                for v in dr.iter_mut() {
                    *v *= MAX_SHIFT_H * h / len;
                }
            }
            for d in 0..D {
                g.x[i][d] += dr[d];
            }
            for p in 0..D {
                let mut dv = 0.0;
                for b in 0..D {
                    dv += s[i * F + D + p * D + b] * dr[b];
                }
                self.rates.dvdt[i * D + p] += dv / dt;
            }
        }
    }

    /// The kernel-gradient correction (Bonet & Lok 1999, [`crate::beyond::kernel_correction`]):
    /// M_i = sum_j V_j dW_ij (x) (x_j - x_i) over the rows `0..rows` (`DD = D * D` sums a
    /// particle, V = m / rho), L_i = M_i^-1 blended to I
    /// ([`inverse_or_identity`](crate::beyond::kernel_correction::inverse_or_identity)), and each
    /// pair's gradient into `gc`: (L_i + L_j)/2 dW_ij for two real particles, L_i dW_ij for
    /// a real i and a virtual j, dW_ij for two virtual ones (j > i: the virtual come last).
    fn kernel_correction<const DD: usize>(&mut self, g: &Particles<D>, rows: usize) {
        debug_assert_eq!(DD, D * D);
        let (tnp, nrp) = (g.tnp(), g.nrp);
        let (mass, rho) = (&g.mass[..], &g.rho[..]);
        fill(&mut self.mor, tnp, |n| mass[n] / rho[n]);
        let (x, mor) = (g.x.as_flattened(), &self.mor);
        let nb = &self.nb;
        let view = nb.view();
        run::<DD, ([f64; D], f64)>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut self.moment,
            tnp,
            rows,
            #[inline(always)]
            move |i| (row::<D>(x, i), mor[i]),
            #[inline(always)]
            move |(xi, vi), j, k| {
                let f = view.f[k];
                let xj = row::<D>(x, j);
                let mut ci = [0.0; DD];
                let mut cj = [0.0; DD];
                for a in 0..D {
                    let dw = f * (xi[a] - xj[a]);
                    for b in 0..D {
                        let t = dw * (xj[b] - xi[b]);
                        ci[a * D + b] = mor[j] * t;
                        cj[a * D + b] = vi * t;
                    }
                }
                (ci, cj)
            },
        );
        let m = &self.moment;
        self.lmat.resize(tnp * DD, 0.0);
        per_block(&mut self.lmat, DD, |first, block| {
            for (r, l) in block.chunks_exact_mut(DD).enumerate() {
                let n = first + r;
                let inv = if n < nrp {
                    let mn: [[f64; D]; D] =
                        std::array::from_fn(|a| std::array::from_fn(|b| m[n * DD + a * D + b]));
                    crate::beyond::kernel_correction::inverse_or_identity(&mn)
                } else {
                    std::array::from_fn(|a| std::array::from_fn(|b| f64::from(u8::from(a == b))))
                };
                for a in 0..D {
                    l[a * D..a * D + D].copy_from_slice(&inv[a]);
                }
            }
        });
        let lm = &self.lmat;
        self.gc.resize(nb.start[tnp] * D, 0.0);
        parts::per_pair_rows(&nb.part, &nb.start, &mut self.gc, D, &|r0, r1, k0, out| {
            for i in r0..r1 {
                let ks = nb.start[i];
                let xi = row::<D>(x, i);
                let li = &lm[i * DD..i * DD + DD];
                for k in ks..ks + nb.len[i] as usize {
                    let j = nb.j[k] as usize;
                    let xj = row::<D>(x, j);
                    let f = nb.f[k];
                    let dw: [f64; D] = std::array::from_fn(|d| f * (xi[d] - xj[d]));
                    let o = &mut out[(k - k0) * D..(k - k0 + 1) * D];
                    if i >= nrp {
                        o.copy_from_slice(&dw);
                        continue;
                    }
                    let lj = &lm[j * DD..j * DD + DD];
                    for a in 0..D {
                        let mut t = 0.0;
                        for b in 0..D {
                            let c = if j < nrp {
                                0.5 * (li[a * D + b] + lj[a * D + b])
                            } else {
                                li[a * D + b]
                            };
                            t += c * dw[b];
                        }
                        o[a] = t;
                    }
                }
            }
        });
    }

    /// (B) with eta != 0: D' (its `nt(D)` components) and div v, `FB = nt(D) + 1` outputs.
    fn deviator<const FB: usize, const KC: bool>(&mut self, g: &Particles<D>, tnp: usize) {
        let nt = nt(D);
        debug_assert_eq!(FB, nt + 1);
        let (x, v) = (g.x.as_flattened(), g.v.as_flattened());
        // Each particle's x, v and m/rho in one record.
        let recs = records::<8>(&mut self.rec, tnp);
        for (n, r) in recs.iter_mut().enumerate() {
            r[..D].copy_from_slice(&x[n * D..n * D + D]);
            r[D..2 * D].copy_from_slice(&v[n * D..n * D + D]);
            r[2 * D] = self.mor[n];
        }
        let recs: &[[f64; 8]] = recs;
        let nb = &self.nb;
        let view = pair_view(nb, &self.gc, KC, D);
        run_lanes::<FB, 8, KC, _>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut self.out_b,
            tnp,
            tnp,
            recs,
            #[inline(always)]
            move |ri: &[f64; 8], rj: &[[f64; L]; 8], fl: [f64; L], gl: &[[f64; L]; 3]| {
                let mut ci = [[0.0; L]; FB];
                let mut cj = [[0.0; L]; FB];
                for l in 0..L {
                    let f = fl[l];
                    let dw: [f64; D] =
                        std::array::from_fn(|d| if KC { gl[d][l] } else { f * (ri[d] - rj[d][l]) });
                    let vji: [f64; D] = std::array::from_fn(|d| rj[D + d][l] - ri[D + d]);
                    let mut vdw = vji[0] * dw[0];
                    for d in 1..D {
                        vdw += vji[d] * dw[d];
                    }
                    let mut h = [0.0; FB];
                    for a in 0..D {
                        for b in a..D {
                            h[tix::<D>(a, b)] = if a == b {
                                vji[a] * dw[a] - (1.0 / 3.0) * vdw
                            } else {
                                0.5 * (vji[a] * dw[b] + vji[b] * dw[a])
                            };
                        }
                    }
                    h[FB - 1] = vdw;
                    let (mi, mj) = (ri[2 * D], rj[2 * D][l]);
                    for t in 0..FB {
                        ci[t][l] = mj * h[t];
                        cj[t][l] = mi * h[t];
                    }
                }
                (ci, cj)
            },
        );
        // The viscous entropy 2 (eta / rho) D' : D', and div v.
        let (rho, eta, b) = (&g.rho, &self.eta, &self.out_b);
        fill(&mut self.entropy, tnp, |n| {
            let t = &b[n * FB..n * FB + nt];
            let mut dd = 0.0;
            for a in 0..D {
                for c in a..D {
                    let s = t[tix::<D>(a, c)];
                    dd += if a == c { s * s } else { 2.0 * (s * s) };
                }
            }
            2.0 * (eta[n] / rho[n]) * dd
        });
        fill(&mut self.div_v, tnp, |n| b[n * FB + nt]);
    }

    /// (C): dv/dt and de/dt of the pressure, viscous and artificial-viscosity terms, into
    /// `out_c` (`D + 1` numbers a particle).
    fn momentum<const PA2: bool, const VK: u8, const AV: bool>(
        &mut self,
        g: &Particles<D>,
        rows: usize,
        kc: bool,
    ) {
        match (D, kc) {
            (1, false) => self.momentum_f::<2, PA2, VK, AV, false>(g, rows),
            (2, false) => self.momentum_f::<3, PA2, VK, AV, false>(g, rows),
            (_, false) => self.momentum_f::<4, PA2, VK, AV, false>(g, rows),
            (1, true) => self.momentum_f::<2, PA2, VK, AV, true>(g, rows),
            (2, true) => self.momentum_f::<3, PA2, VK, AV, true>(g, rows),
            (_, true) => self.momentum_f::<4, PA2, VK, AV, true>(g, rows),
        }
    }

    fn momentum_f<const F: usize, const PA2: bool, const VK: u8, const AV: bool, const KC: bool>(
        &mut self,
        g: &Particles<D>,
        rows: usize,
    ) {
        match D {
            1 => self.momentum_r::<F, 16, PA2, VK, AV, KC>(g, rows),
            2 => self.momentum_r::<F, 16, PA2, VK, AV, KC>(g, rows),
            _ => self.momentum_r::<F, 24, PA2, VK, AV, KC>(g, rows),
        }
    }

    /// (C) with each particle's inputs in one record of `R` numbers (one bounds check
    /// and two or three cache lines a partner): x, v, p/rho^2 (PA2) or p (PA1), 1/rho,
    /// rho, c, h, m, then 2 eta D'/rho^2 (or 2 eta D').
    fn momentum_r<
        const F: usize,
        const R: usize,
        const PA2: bool,
        const VK: u8,
        const AV: bool,
        const KC: bool,
    >(
        &mut self,
        g: &Particles<D>,
        rows: usize,
    ) {
        let tnp = g.tnp();
        let (x, v) = (g.x.as_flattened(), g.v.as_flattened());
        let (mass, rho, c, h) = (&g.mass[..], &g.rho[..], &g.c[..], &g.hsml[..]);
        let pf: &[f64] = if PA2 { &self.pf } else { &g.p };
        let nt = nt(D);
        let [o_pf, o_ir, o_rho, o_c, o_h, o_m, o_s] = momentum_offsets(D);
        debug_assert!(o_s + nt <= R);
        let recs = records::<R>(&mut self.rec, tnp);
        for (n, r) in recs.iter_mut().enumerate() {
            r[..D].copy_from_slice(&x[n * D..n * D + D]);
            r[D..2 * D].copy_from_slice(&v[n * D..n * D + D]);
            r[o_pf] = pf[n];
            r[o_ir] = if PA2 { 1.0 } else { self.inv_rho[n] };
            r[o_rho] = rho[n];
            r[o_c] = c[n];
            r[o_h] = h[n];
            r[o_m] = mass[n];
            if VK == 1 {
                r[o_s..o_s + nt].copy_from_slice(&self.stress[n * nt..n * nt + nt]);
            } else if VK == 2 {
                r[o_s] = self.eta[n];
            }
        }
        let recs: &[[f64; R]] = recs;
        let nb = &self.nb;
        let view = pair_view(nb, &self.gc, KC, D);
        let sph = &self.plan.p.sph;
        let (alpha, beta) = (sph.alpha, sph.beta);
        #[cfg(target_arch = "x86_64")]
        if D == 2 && PA2 && VK == 1 && AV && !KC && R == 16 && is_x86_feature_detected!("avx2") {
            // The cavity's case in explicit 256-bit lanes (the same operations, the same
            // bits as the generic lanes below).
            let (recs16, _) = recs.as_flattened().as_chunks::<16>();
            run_rows::<F>(
                &nb.part,
                &mut self.bufs,
                &mut self.out_c,
                tnp,
                rows,
                |r0, r1, base, buf| {
                    // SAFETY: the CPU has AVX2 (checked above).
                    unsafe { avx2::momentum_rows_2d(view, r0, r1, base, buf, recs16, alpha, beta) }
                },
            );
            return;
        }
        run_lanes::<F, R, KC, _>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut self.out_c,
            tnp,
            rows,
            recs,
            #[inline(always)]
            move |ri: &[f64; R], rj: &[[f64; L]; R], fl: [f64; L], gl: &[[f64; L]; 3]| {
                let [o_pf, o_ir, o_rho, o_c, o_h, o_m, o_s] = momentum_offsets(D);
                let mut ci = [[0.0; L]; F];
                let mut cj = [[0.0; L]; F];
                for l in 0..L {
                    let f = fl[l];
                    let dx: [f64; D] = std::array::from_fn(|d| ri[d] - rj[d][l]);
                    let dw: [f64; D] =
                        std::array::from_fn(|d| if KC { gl[d][l] } else { f * dx[d] });
                    let vij: [f64; D] = std::array::from_fn(|d| ri[D + d] - rj[D + d][l]);
                    let mut vdw = vij[0] * dw[0];
                    for d in 1..D {
                        vdw += vij[d] * dw[d];
                    }
                    let rr = if PA2 { 1.0 } else { ri[o_ir] * rj[o_ir][l] };
                    let mut gp = (ri[o_pf] + rj[o_pf][l]) * rr;
                    if AV {
                        let mut vx = vij[0] * dx[0];
                        let mut r2 = dx[0] * dx[0];
                        for d in 1..D {
                            vx += vij[d] * dx[d];
                            r2 += dx[d] * dx[d];
                        }
                        let hij = 0.5 * (ri[o_h] + rj[o_h][l]);
                        let phi = hij * vx / (r2 + 0.01 * (hij * hij));
                        let cij = 0.5 * (ri[o_c] + rj[o_c][l]);
                        let rhoij = 0.5 * (ri[o_rho] + rj[o_rho][l]);
                        let pi = (beta * phi - alpha * cij) * phi / rhoij;
                        // Only approaching pairs, without a branch (pi is finite).
                        gp += if vx < 0.0 { pi } else { 0.0 };
                    }
                    let mut force: [f64; D] = std::array::from_fn(|d| -gp * dw[d]);
                    let mut de = 0.5 * gp * vdw;
                    if VK == 2 {
                        // Morris et al. (1997): (eta_i + eta_j) x_ij . dW_ij /
                        // (rho_i rho_j (r^2 + 0.01 h_ij^2)) v_ij, and its heat.
                        let mut r2 = dx[0] * dx[0];
                        let mut v2 = vij[0] * vij[0];
                        for d in 1..D {
                            r2 += dx[d] * dx[d];
                            v2 += vij[d] * vij[d];
                        }
                        let hij = 0.5 * (ri[o_h] + rj[o_h][l]);
                        // x_ij . dW_ij (F r^2 for the plain gradient).
                        let xdw = if KC {
                            let mut t = dx[0] * dw[0];
                            for d in 1..D {
                                t += dx[d] * dw[d];
                            }
                            t
                        } else {
                            f * r2
                        };
                        let fm = (ri[o_s] + rj[o_s][l]) * xdw
                            / ((ri[o_rho] * rj[o_rho][l]) * (r2 + 0.01 * (hij * hij)));
                        for d in 0..D {
                            force[d] += fm * vij[d];
                        }
                        de -= 0.5 * fm * v2;
                    }
                    if VK == 1 {
                        for a in 0..D {
                            let mut t = 0.0;
                            for b in 0..D {
                                let ix = o_s + tix::<D>(a, b);
                                t += (ri[ix] + rj[ix][l]) * dw[b];
                            }
                            force[a] += rr * t;
                        }
                    }
                    let (mi, mj) = (ri[o_m], rj[o_m][l]);
                    for d in 0..D {
                        ci[d][l] = mj * force[d];
                        cj[d][l] = -mi * force[d];
                    }
                    ci[D][l] = mj * de;
                    cj[D][l] = mi * de;
                }
                (ci, cj)
            },
        );
    }

    /// max phi_ij over every pair (the adaptive time step), as the literal port.
    fn max_phi(&self, g: &Particles<D>) -> f64 {
        let nb = &self.nb;
        let (x, v, h) = (g.x.as_flattened(), g.v.as_flattened(), &g.hsml);
        let mut m = f64::NEG_INFINITY;
        for i in 0..g.tnp() {
            let k0 = nb.start[i];
            for k in k0..k0 + nb.len[i] as usize {
                let j = nb.j[k] as usize;
                let (xi, xj) = (row::<D>(x, i), row::<D>(x, j));
                let (vi, vj) = (row::<D>(v, i), row::<D>(v, j));
                let x_ij = crate::particles::sub(xi, xj);
                let v_ij = crate::particles::sub(vi, vj);
                let vx = crate::particles::dot(v_ij, x_ij);
                let hij = (h[i] + h[j]) / 2.0;
                let r2 = crate::particles::dot(x_ij, x_ij);
                m = m.max((hij * vx) / (r2 + crate::art_visc::SINGULARITY_FACTOR * (hij * hij)));
            }
        }
        if nb.niap == 0 {
            0.0
        } else {
            m
        }
    }

    /// The boundary force on each fluid particle from its virtual partners (the tail of
    /// its row: virtual particles come last), as the literal port computes each pair.
    fn boundary_force(&mut self, g: &Particles<D>) {
        let nb = &self.nb;
        let sph = &self.plan.p.sph;
        let nrp = g.nrp;
        let x = g.x.as_flattened();
        for i in 0..nrp {
            let k0 = nb.start[i];
            let row_j = &nb.j[k0..k0 + nb.len[i] as usize];
            let from = row_j.partition_point(|&j| (j as usize) < nrp);
            for &jj in &row_j[from..] {
                let b = jj as usize;
                let x_fb = crate::particles::sub(row::<D>(x, i), row::<D>(x, b));
                let r = crate::particles::norm(x_fb);
                let scale = match sph.boundary_force_approach {
                    BoundaryForceApproach::LennardJones => {
                        if r < sph.rr0 {
                            let f = ((sph.rr0 / r).powf(sph.n_1) - (sph.rr0 / r).powf(sph.n_2))
                                / (r * r);
                            sph.dd * f
                        } else {
                            continue;
                        }
                    }
                    normal => normal_force(g, normal, i, b, x_fb, r),
                };
                if scale == 0.0 {
                    continue;
                }
                for d in 0..D {
                    self.ext[i * D + d] += scale * x_fb[d];
                }
            }
        }
    }

    /// Artificial heat with the new smoothing lengths, into `heat`.
    fn art_heat(&mut self, g: &Particles<D>, rows: usize) {
        let sph = &self.plan.p.sph;
        let liu = self.plan.p.quirks.art_heat_form == ArtHeatForm::Liu;
        let (alpha, beta) = (sph.heat_alpha, sph.heat_beta);
        let tnp = g.tnp();
        let (h, rho, c, e, mass) = (&g.hsml[..], &g.rho[..], &g.c[..], &g.e[..], &g.mass[..]);
        let dv = &self.div_v;
        fill(&mut self.q, tnp, |n| {
            let hn = h[n];
            if liu {
                alpha * hn * c[n] + beta * (hn * hn) * (dv[n].abs() - dv[n])
            } else {
                alpha * hn * rho[n] * c[n] * dv[n].abs()
                    + beta * (hn * hn) * rho[n] * (dv[n] * dv[n])
            }
        });
        let qv = &self.q;
        let nb = &self.nb;
        let view = pair_view(nb, &self.gc, self.plan.kc, D);
        let x = g.x.as_flattened();
        run::<1, ([f64; D], usize)>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut self.heat,
            tnp,
            rows,
            #[inline(always)]
            move |i| (row::<D>(x, i), i),
            #[inline(always)]
            move |(xi, i), j, k| {
                let i = *i;
                let xj = row::<D>(x, j);
                let dw = gradient::<D>(&view, k, xi, &xj);
                let mut r2 = 0.0;
                let mut xdw = 0.0;
                for d in 0..D {
                    let t = xi[d] - xj[d];
                    r2 += t * t;
                    xdw += t * dw[d];
                }
                let hij = 0.5 * (h[i] + h[j]);
                let rij = 0.5 * (rho[i] + rho[j]);
                let den = r2 + 0.01 * (hij * hij);
                let qij = 0.5 * (qv[i] + qv[j]);
                let de = e[i] - e[j];
                if liu {
                    let t = 2.0 * qij / (rij * den) * xdw * de;
                    ([mass[j] * t], [-mass[i] * t])
                } else {
                    let t = 2.0 * qij / (rij * den) * xdw * de;
                    ([t], [-t])
                }
            },
        );
    }

    /// XSPH: avg_v = -epsilon sum_j m_j / rho_ij v_ij W_ij.
    fn xsph(&mut self, g: &Particles<D>, rows: usize) {
        let eps = self.plan.p.sph.epsilon;
        let tnp = g.tnp();
        let (v, mass, rho) = (g.v.as_flattened(), &g.mass[..], &g.rho[..]);
        let nb = &self.nb;
        let view = nb.view();
        // The output's width is the dimension itself.
        xsph_f::<D, D>(
            view,
            nb,
            &mut self.bufs,
            &mut self.out_x,
            tnp,
            rows,
            v,
            mass,
            rho,
        );
        for (a, o) in self.rates.avg_v.iter_mut().zip(&self.out_x) {
            *a = eps * o;
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn xsph_f<const D: usize, const F: usize>(
    view: PairView,
    nb: &Neighbours,
    bufs: &mut Buffers,
    out: &mut Vec<f64>,
    tnp: usize,
    rows: usize,
    v: &[f64],
    mass: &[f64],
    rho: &[f64],
) {
    run::<F, ([f64; D], f64, f64)>(
        view,
        &nb.part,
        bufs,
        out,
        tnp,
        rows,
        #[inline(always)]
        move |i| (row::<D>(v, i), mass[i], rho[i]),
        #[inline(always)]
        move |(vi, mi, ri), j, k| {
            let w = view.w[k];
            let vj = row::<D>(v, j);
            let rij = 0.5 * (ri + rho[j]);
            let (a, b) = (mass[j] / rij * w, mi / rij * w);
            let mut ci = [0.0; F];
            let mut cj = [0.0; F];
            for d in 0..D.min(F) {
                let t = vi[d] - vj[d];
                ci[d] = -a * t;
                cj[d] = b * t;
            }
            (ci, cj)
        },
    );
}

/// Sums of a dummy particle over its fluid partners: W, p W, then rho (x_w - x_f) W and
/// v W (D each; at most 3 dimensions).
const GHOST_F: usize = 8;

/// The dummy wall particles' p, rho, c and v (Adami et al. 2012, [`crate::beyond::ghost_part`])
/// from the fluid's p, rho and v: the fluid-dummy pairs are the tails of the fluid's rows
/// (the dummy particles come last), summed in row order.
fn dummy_walls<const D: usize>(
    nb: &Neighbours,
    p: &Setup,
    g: &mut Particles<D>,
    wall_v: &[f64],
    wall_n: &[f64],
    sums: &mut Vec<f64>,
) {
    use crate::scheme::keys::Slip;
    let nrp = g.nrp;
    let nvp = g.tnp() - nrp;
    sums.clear();
    sums.resize(nvp * GHOST_F, 0.0);
    for i in 0..nrp {
        let k0 = nb.start[i];
        let row_j = &nb.j[k0..k0 + nb.len[i] as usize];
        let from = row_j.partition_point(|&j| (j as usize) < nrp);
        let (pi, ri, xi, vi) = (g.p[i], g.rho[i], g.x[i], g.v[i]);
        for (k, &jj) in (k0 + from..).zip(&row_j[from..]) {
            let w = jj as usize;
            let wk = nb.w[k];
            let s = &mut sums[(w - nrp) * GHOST_F..(w - nrp + 1) * GHOST_F];
            s[0] += wk;
            s[1] += pi * wk;
            for d in 0..D {
                s[2 + d] += ri * (g.x[w][d] - xi[d]) * wk;
                s[2 + D + d] += vi[d] * wk;
            }
        }
    }
    let gz = if p.sph.ext_force && p.sph.gravity_force {
        p.sph.g
    } else {
        0.0
    };
    let water = p.water_eos();
    let rest = water.water(crate::beyond::tait::TAIT_RHO0).0;
    for n in 0..nvp {
        let s = &sums[n * GHOST_F..(n + 1) * GHOST_F];
        let (wv, wn) = (&wall_v[n * D..n * D + D], &wall_n[n * D..n * D + D]);
        let (pressure, v): (f64, [f64; D]) = if s[0] > 0.0 {
            let pw = (s[1] + gz * s[2 + D - 1]) / s[0];
            let vt: [f64; D] = std::array::from_fn(|d| s[2 + D + d] / s[0]);
            let v = match p.ext.walls.slip {
                Slip::NoSlip => std::array::from_fn(|d| 2.0 * wv[d] - vt[d]),
                Slip::FreeSlip => {
                    let mut vn = 0.0;
                    for d in 0..D {
                        vn += (vt[d] - wv[d]) * wn[d];
                    }
                    std::array::from_fn(|d| vt[d] - 2.0 * vn * wn[d])
                }
            };
            (pw, v)
        } else {
            (rest, std::array::from_fn(|d| wv[d]))
        };
        let w = nrp + n;
        g.rho[w] = water.density_of_pressure(pressure);
        (g.p[w], g.c[w]) = water.water(g.rho[w]);
        g.v[w] = v;
    }
}

/// The pairs as the passes after the kernel correction read them: with each pair's
/// corrected gradient when `kc`.
fn pair_view<'a>(nb: &'a Neighbours, gc: &'a [f64], kc: bool, d: usize) -> PairView<'a> {
    let mut view = nb.view();
    if kc {
        view.g = gc;
        view.gd = d;
    }
    view
}

/// dW_ij/dx_i of pair k (row i, partner j): the corrected gradient when the view has
/// them, else F_ij (x_i - x_j).
#[inline(always)]
fn gradient<const D: usize>(view: &PairView, k: usize, xi: &[f64; D], xj: &[f64; D]) -> [f64; D] {
    if view.gd > 0 {
        std::array::from_fn(|d| view.g[k * D + d])
    } else {
        let f = view.f[k];
        std::array::from_fn(|d| f * (xi[d] - xj[d]))
    }
}

/// `n` records of `R` numbers in `store` (kept between steps).
fn records<const R: usize>(store: &mut Vec<f64>, n: usize) -> &mut [[f64; R]] {
    store.resize(n * R, 0.0);
    let (rows, _) = store.as_chunks_mut::<R>();
    rows
}

/// Row `i` of a flat `(n, D)` array.
#[inline(always)]
fn row<const D: usize>(a: &[f64], i: usize) -> [f64; D] {
    let r = &a[i * D..i * D + D];
    std::array::from_fn(|d| r[d])
}

/// de_i/dt as the integrator uses it (as the literal port).
fn energy_rate<const D: usize>(
    g: &Particles<D>,
    r: &FastRates,
    i: usize,
    nsym: f64,
    frozen: bool,
) -> f64 {
    let de = if frozen { 0.0 } else { r.dedt[i] };
    if nsym != 0.0 {
        de + -nsym * g.p[i] * g.v[i][0] / (g.x[i][0] * g.rho[i])
    } else {
        de
    }
}

/// drho_i/dt plus the 1D symmetry term (as the literal port).
fn density_rate<const D: usize>(g: &Particles<D>, r: &FastRates, i: usize, nsym: f64) -> f64 {
    if nsym != 0.0 {
        r.drhodt[i] + -nsym * g.rho[i] * g.v[i][0] / g.x[i][0]
    } else {
        r.drhodt[i]
    }
}
