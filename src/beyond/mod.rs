//! Ports no original routine: methods from the wider SPH literature that neither the SPHM
//! paper nor the originals have.
//!
//! - [`tait`]: the Tait equation of state (Sec. 3.5.2 prints it; the originals do not
//!   implement it).

pub mod artificial_conductivity;
pub mod density_diffusion;
pub mod dummy_body;
pub mod dummy_body_3d;
pub mod ghost_part;
pub mod kernel_correction;
pub mod laminar_viscosity;
pub mod mirror_ends;
pub mod shifting;
pub mod tait;
pub mod transport_velocity;
pub mod water_viscosity;
