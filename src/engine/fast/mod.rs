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
//!   F (x_i - x_j), as the literal port's passes after its correction. The density
//!   diffusion (`sph.density_diffusion`) is summed in the continuity pass. The equation
//!   of state (Morris' or Tait), the totals and the leap-frog updates are the literal
//!   port's per-particle routines.
//! - **Floating bodies** ([`bodies`], SPHM paper Sec. 8, 2D and 3D, both models): the
//!   pairs they take out of the sums removed from the rows, the dummy bodies' state, the
//!   loads and the rigid motion by the extension layer's per-body routines.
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
//!
//! The files: [`plan`] (what the engine supports, each pass's constants), [`state`] (the
//! rates and scratch kept between steps), `integrate` (the leap-frog, with the literal
//! port's per-particle updates), `rates` (one step's passes in order), and a file a
//! pass: `density` (A), `bodies`, `dummy_walls`, `correction`, `deviator` (B), `momentum` (C),
//! `forces`, `time_step`, `heat`, `xsph`, `shifting`; `access` the pairs' and rows'
//! accessors.

mod access;
#[cfg(target_arch = "x86_64")]
mod avx2;
pub mod bodies;
pub mod clock;
mod correction;
mod density;
mod deviator;
mod dummy_walls;
mod eos;
mod forces;
mod heat;
mod integrate;
pub mod kernel;
mod momentum;
pub mod neighbours;
pub mod parts;
pub mod plan;
mod rates;
mod shifting;
pub mod state;
mod tait_near;
mod time_step;
mod xsph;

pub use plan::unsupported;
pub use state::{FastEngine, FastRates};
