//! Ports no original routine. The fast engine's state between steps: its plan, its pairs, the rates a restart keeps
//! and the scratch of its passes.
//!
//! Ports no routine of the originals: what SPHM's `tip` holds between two steps
//! ([`FastRates`]) and the buffers the passes fill (kept, so that a step allocates
//! nothing once the run is under way).

use super::bodies::{BodyStep, Kind};
use super::neighbours::Neighbours;
use super::parts::Buffers;
use super::plan::Plan;
use crate::paper::body::BodyLoad;
use crate::scheme::keys::Setup;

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
    /// The force and torque of the fluid on each floating body (Sec. 8; empty without),
    /// which a dummy-particle body's next step reads.
    pub bodies: Vec<BodyLoad>,
}

/// The per-particle and per-pair buffers of the passes.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    /// The density pass's sums.
    pub out_a: Vec<f64>,
    /// The deviator pass's D' and div v.
    pub out_b: Vec<f64>,
    /// The momentum pass's dv/dt and de/dt (`D + 1` a particle).
    pub out_c: Vec<f64>,
    /// XSPH's sums.
    pub out_x: Vec<f64>,
    /// m / rho of every particle.
    pub mor: Vec<f64>,
    /// p / rho^2 (the second pressure form).
    pub pf: Vec<f64>,
    /// 1 / rho (the first pressure form).
    pub inv_rho: Vec<f64>,
    /// 2 eta D' (/ rho^2), `nt(D)` a particle.
    pub stress: Vec<f64>,
    /// The viscous entropy 2 (eta / rho) D' : D'.
    pub entropy: Vec<f64>,
    pub div_v: Vec<f64>,
    /// The external force and its magnitude.
    pub ext: Vec<f64>,
    pub ext_mag: Vec<f64>,
    /// Artificial heat's de/dt.
    pub heat: Vec<f64>,
    /// Per-particle temporaries (the new density, artificial heat's q).
    pub q: Vec<f64>,
    /// The density diffusion's p(rho) and rho(p) near it of each fluid particle.
    pub near: Vec<super::tait_near::Near>,
    /// A rate of the leap-frog's update (de/dt or drho/dt with the symmetry terms).
    pub rate: Vec<f64>,
    /// e, rho and v at the step's start (the leap-frog's).
    pub e0: Vec<f64>,
    pub rho0: Vec<f64>,
    pub v0: Vec<f64>,
    /// h before the update, when SPHM discards it.
    pub hsml_saved: Vec<f64>,
    /// The velocity and the normal of each dummy particle's wall, `nvp * D`.
    pub wall_v: Vec<f64>,
    pub wall_n: Vec<f64>,
    /// The dummy particles' sums over their fluid partners
    /// ([`super::dummy_walls::GHOST_F`] numbers each).
    pub ghost: Vec<f64>,
    /// The shifting pass's sums: the shift's D, then grad v's D x D.
    pub shift: Vec<f64>,
    /// Per-particle records of a pass's inputs (as f64, `R` a particle).
    pub rec: Vec<f64>,
    /// The kernel correction: M_i's sums (`D * D` a particle), L_i (the same), and each
    /// pair's corrected gradient (`D` a pair, indexed as the pairs).
    pub moment: Vec<f64>,
    pub lmat: Vec<f64>,
    pub gc: Vec<f64>,
}

/// The fast engine of a run in `D` dimensions, with its scratch (kept between steps).
#[derive(Clone, Debug)]
pub struct FastEngine<const D: usize> {
    /// (Shared: a step holds it while its passes borrow the engine.)
    pub(super) plan: std::sync::Arc<Plan>,
    pub(super) nb: Neighbours,
    pub(super) bufs: Buffers,
    /// The rates of the last step.
    pub rates: FastRates,
    /// eta of every particle, and whether any is non-zero (set at the first step).
    pub(super) eta: Vec<f64>,
    pub(super) viscous: bool,
    pub(super) s: Scratch,
    /// Each particle's kind to the bodies' pair rule (with bodies; set at the first
    /// step), and a step's bodies.
    pub(super) kind: Vec<Kind>,
    pub(super) body_step: BodyStep<D>,
    pub(super) pair_steps: u64,
    /// Each pass's wall time, when asked for.
    pub(super) clock: super::clock::PassClock,
}

impl<const D: usize> FastEngine<D> {
    /// The engine of these parameters, before any step.
    pub fn new(p: &Setup) -> Self {
        FastEngine {
            plan: std::sync::Arc::new(Plan::new::<D>(p)),
            nb: Neighbours::default(),
            bufs: Buffers::default(),
            rates: FastRates::default(),
            eta: Vec::new(),
            viscous: false,
            s: Scratch::default(),
            kind: Vec::new(),
            body_step: BodyStep::default(),
            pair_steps: 0,
            clock: super::clock::PassClock::default(),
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

    /// Time each pass of the following steps (`on`), or stop timing them.
    pub fn time_passes(&mut self, on: bool) {
        self.clock = super::clock::PassClock::new(on);
    }

    /// Each pass's wall time so far, in the step's order (empty unless timed).
    pub fn pass_times(&self) -> &[(&'static str, f64)] {
        &self.clock.totals
    }

    /// Pairs of all the steps so far, added up.
    pub fn pair_steps(&self) -> u64 {
        self.pair_steps
    }
}
