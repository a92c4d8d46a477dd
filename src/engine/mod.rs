//! Ports no original routine: the engine: what makes a run fast, free of the originals'
//! arithmetic.
//!
//! The literal port at the top of the crate is the reference: one module per routine of
//! SPHM and Liu & Liu, plain loops in the originals' order, the originals' arithmetic (it meets
//! SPHM's and Liu & Liu's own output to 1e-10 in every field, tests/golden_steps.rs;
//! `engine = "literal"`, what the `sphm` and `liu` profiles run). The fast engine
//! ([`fast`], `engine = "fast"`, the `corrected` profile's) computes the same step in its
//! own arithmetic: a Verlet list filtered with the literal test (the same pairs), kernels
//! in SIMD lanes, fused passes with each symmetric pair term once, parallel parts whose
//! sums do not depend on the number of threads. The tests hold it to the literal port
//! field by field (`tests/engine.rs`).

pub mod fast;

pub use fast::FastEngine;

/// Run `f` on a rayon worker (at once when already on one): loops of many steps hand
/// themselves to the pool once, instead of each parallel pass handing itself over while
/// the calling thread sleeps.
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        f()
    } else {
        rayon::scope(|_| f())
    }
}
