//! Ports no original routine: methods from the wider SPH literature that neither the SPHM
//! paper nor the originals have.
//!
//! - [`tait`]: the Tait equation of state (Sec. 3.5.2 prints it; the originals do not
//!   implement it).

pub mod tait;
