//! Ports no original routine: what the SPHM paper describes and neither original
//! implements.
//!
//! - [`body`]: the floating bodies of Sec. 8, as their keys give them.

pub mod body;
pub mod boundary_body_3d;
pub mod boundary_force;
pub mod rigid_body;
pub mod rigid_body_3d;
