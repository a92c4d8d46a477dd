//! Ports no original routine. Floating rigid bodies on the engine (SPHM paper Sec. 8, Eqs. (31)-(33)): the pairs
//! they change, the dummy bodies' state, the loads and the rigid motion, by the
//! extension layer's own per-body routines ([`crate::paper::rigid_body`],
//! [`crate::paper::rigid_body_3d`], [`crate::beyond::dummy_body`],
//! [`crate::beyond::dummy_body_3d`]).
//!
//! Ports no routine of the originals. As the extended step ([`crate::scheme::step`]):
//!
//! - the pairs with a particle of a normal-force body (`model = 1`) leave the SPH sums
//!   ([`crate::paper::rigid_body::split_pairs`]'s rule): those with a fluid particle give the
//!   normal force of Eq. (26) on the fluid and the load on the body
//!   ([`crate::paper::rigid_body::body_force`]); a dummy body (`model = 2`) stays in the sums
//!   with the fluid, its pairs with a wall or a body particle dropped;
//! - a dummy body's motion at the step from the last step's load, its particles carrying
//!   the body's velocity through the density pass, then Adami's pressure and velocity
//!   from the fluid ([`crate::beyond::dummy_body::body_particle`]) from the sums over the
//!   fluid-body pairs of the engine's rows that the dummy walls' pass sums, its load the reactions of the momentum pass's pair forces on its
//!   particles ([`crate::beyond::dummy_body::add_dummy_loads`]);
//! - the bodies moved after the fluid by the same leap-frog
//!   ([`crate::paper::rigid_body::move_bodies`], [`crate::paper::rigid_body_3d::move_bodies_3d`]).
//!
//! Input: the state, the engine's pairs, the last step's loads. Output: the pairs
//! without the bodies' excluded ones, the body force on the fluid (added to `ext`), the
//! loads (`rates.bodies`), the bodies one step on.

use super::access::row;
use super::dummy_walls::ghost_sum;
use super::state::FastEngine;
use crate::beyond::dummy_body::{
    add_dummy_loads, body_motions_into, body_particle, restore_velocity, set_body_velocity_into,
    set_dummy, BodyMotion,
};
use crate::beyond::dummy_body_3d::{
    add_dummy_loads_3d, body_motions_3d_into, body_particle_3d, set_body_velocity_3d_into,
    BodyMotion3,
};
use crate::beyond::tait::TAIT_RHO0;
use crate::direct_find::Pairs;
use crate::paper::body::{body_of, BodyLoad, BodyModel, BodySpec};
use crate::paper::rigid_body::{body_force, move_bodies};
use crate::paper::rigid_body_3d::{move_bodies_3d, of_three, three};
use crate::particles::Particles;

/// What a particle is to the bodies' pair rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Fluid,
    Wall,
    DummyBody,
    NormalBody,
}

/// Each particle's [`Kind`].
pub fn kinds<const D: usize>(g: &Particles<D>, specs: &[BodySpec]) -> Vec<Kind> {
    (0..g.tnp())
        .map(|n| match body_of(g.part_type[n]) {
            None if n < g.nrp => Kind::Fluid,
            None => Kind::Wall,
            Some(k) => match specs.get(k).map_or(BodyModel::NormalForce, |b| b.model) {
                BodyModel::Dummy => Kind::DummyBody,
                BodyModel::NormalForce => Kind::NormalBody,
            },
        })
        .collect()
}

/// A step's bodies: their motion at the step (dummy bodies), the velocities their
/// particles had, the fluid's pairs with a normal-force body, scratch.
#[derive(Clone, Debug, Default)]
pub struct BodyStep<const D: usize> {
    motions: Vec<BodyMotion>,
    motions3: Vec<BodyMotion3>,
    saved: Vec<(usize, [f64; D])>,
    normal_pairs: Pairs<D>,
    pair_dvdt: Vec<[f64; D]>,
}

/// Empty `pairs`, keeping its allocations.
fn clear<const D: usize>(pairs: &mut Pairs<D>) {
    pairs.i.clear();
    pairs.j.clear();
    pairs.w.clear();
    pairs.dwdx.clear();
}

impl<const D: usize> FastEngine<D> {
    /// Drop the pairs the bodies take out of the SPH sums (see the module doc), keeping
    /// the fluid's with a normal-force body for Eq. (26); then the dummy bodies' motion
    /// at the step (`dt` the last step's), their particles given the body's velocity.
    pub(super) fn bodies_before_density(&mut self, g: &mut Particles<D>, dt: f64) {
        let plan = self.plan.clone();
        let Some(bp) = &plan.bodies else {
            return;
        };
        let kind = &self.kind;
        let x = g.x.as_flattened();
        let st = &mut self.body_step;
        clear(&mut st.normal_pairs);
        let normal = &mut st.normal_pairs;
        // The pairs of two fluid or wall particles stay: when the bodies' particles come
        // last, only the rows' tails from the first of them are read.
        let first = kind
            .iter()
            .position(|k| matches!(k, Kind::DummyBody | Kind::NormalBody))
            .unwrap_or(kind.len());
        let last = kind[first..]
            .iter()
            .all(|k| matches!(k, Kind::DummyBody | Kind::NormalBody));
        self.nb.retain(
            if last { first } else { 0 },
            |i, j| {
                matches!(
                    (kind[i], kind[j]),
                    (Kind::Fluid | Kind::Wall, Kind::Fluid | Kind::Wall)
                        | (Kind::Fluid, Kind::DummyBody)
                        | (Kind::DummyBody, Kind::Fluid)
                )
            },
            |i, j, w, f| {
                if kind[i] == Kind::Fluid && kind[j] == Kind::NormalBody {
                    let (xi, xj) = (row::<D>(x, i), row::<D>(x, j));
                    normal.push(i, j, w, std::array::from_fn(|d| f * (xi[d] - xj[d])));
                }
            },
        );
        if !bp.dummy {
            return;
        }
        let previous = &self.rates.bodies;
        if D == 3 {
            body_motions_3d_into(
                g,
                &bp.specs,
                &bp.points,
                previous,
                bp.g,
                dt,
                &mut st.motions3,
            );
            set_body_velocity_3d_into(g, &bp.specs, &st.motions3, &mut st.saved);
        } else {
            body_motions_into(g, &bp.specs, previous, bp.g, dt, &mut st.motions);
            set_body_velocity_into(g, &bp.specs, &st.motions, &mut st.saved);
        }
    }

    /// The dummy bodies' p, rho, c and v from the fluid (Adami's, by
    /// [`crate::beyond::dummy_body::body_particle`]) from the virtual particles' sums over
    /// their fluid partners (`s.ghost`, [`super::dummy_walls::ghost_sums`]).
    pub(super) fn dummy_bodies(&mut self, g: &mut Particles<D>) {
        let plan = self.plan.clone();
        let Some(specs) = plan
            .bodies
            .as_ref()
            .filter(|b| b.dummy)
            .map(|b| &b.specs[..])
        else {
            return;
        };
        let nrp = g.nrp;
        let c = crate::scheme::passes::dummy_constants::<D>(&plan.p);
        let rest = c.water.water(TAIT_RHO0).0;
        let st = &self.body_step;
        for i in nrp..g.tnp() {
            let Some(b) = body_of(g.part_type[i]).filter(|_| self.kind[i] == Kind::DummyBody)
            else {
                continue;
            };
            let s = ghost_sum::<D>(&self.s.ghost, i - nrp);
            let x = g.x[i];
            let (pressure, v) = if D == 3 {
                let m = &st.motions3[b];
                let (pk, v) = body_particle_3d(&specs[b], m, three(x), &s, &c, rest);
                (pk, of_three(v))
            } else {
                let m = &st.motions[b];
                let (pk, v) = body_particle(&specs[b], m, [x[0], x[1]], &s, &c, rest);
                (pk, std::array::from_fn(|d| v[d]))
            };
            set_dummy(g, i, pressure, v, &c.water);
        }
    }

    /// The loads on the bodies (into `rates.bodies`) and the normal force on the fluid
    /// (into `ext`), after the momentum pass (`out_c`: its pair forces' rates).
    pub(super) fn body_loads(&mut self, g: &Particles<D>) {
        let plan = self.plan.clone();
        let Some(bp) = &plan.bodies else {
            return;
        };
        let st = &mut self.body_step;
        let mut loads = std::mem::take(&mut self.rates.bodies);
        loads.clear();
        loads.resize(bp.specs.len(), BodyLoad::default());
        // (Without a fluid pair of a normal-force body, no force and no load.)
        if st.normal_pairs.niap() > 0 {
            let f;
            (f, loads) = body_force(g, &st.normal_pairs, &bp.specs, &bp.points);
            for (n, fn_) in f.iter().enumerate() {
                for d in 0..D {
                    self.s.ext[n * D + d] += fn_[d];
                }
            }
        }
        if bp.dummy {
            // The reactions of the pair forces on the bodies' particles.
            let c = &self.s.out_c;
            st.pair_dvdt.clear();
            st.pair_dvdt
                .extend((0..g.tnp()).map(|i| std::array::from_fn(|d| c[i * (D + 1) + d])));
            // (A dummy body's load from Eq. (26) is zero: its own sum starts from it.)
            if D == 3 {
                add_dummy_loads_3d(g, &bp.specs, &st.motions3, &st.pair_dvdt, &mut loads);
            } else {
                add_dummy_loads(g, &bp.specs, &st.motions, &st.pair_dvdt, &mut loads);
            }
        }
        self.rates.bodies = loads;
    }

    /// The dummy bodies' particles take back their velocities (the body's at the half
    /// step, Eq. (33)).
    pub(super) fn bodies_after_rates(&mut self, g: &mut Particles<D>) {
        restore_velocity(g, &self.body_step.saved);
        self.body_step.saved.clear();
    }

    /// Every body one leap-frog step on with this step's loads (after the fluid).
    pub(super) fn move_bodies(&mut self, g: &mut Particles<D>, dt: f64, first: bool) {
        let Some(bp) = &self.plan.bodies else {
            return;
        };
        let loads = &self.rates.bodies;
        if D == 3 {
            move_bodies_3d(g, &bp.specs, &bp.points, loads, bp.g, dt, first);
        } else {
            move_bodies(g, &bp.specs, loads, bp.g, dt, first);
        }
    }
}
