//! Ports no original routine: the layer of the methods that neither SPHM nor Liu & Liu
//! has, composed with the literal port into the step of a run.
//!
//! - [`keys`]: the keys of those methods and the configuration of a run ([`keys::Setup`]);
//! - [`passes`]: the extended step as an ordered list of named passes, chosen from the
//!   configuration;
//! - [`step`]: the passes run on a state, and the time step around them.

pub mod keys;
pub mod passes;
pub mod step;
