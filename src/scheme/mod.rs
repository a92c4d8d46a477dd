//! Ports no original routine: the layer of the methods that neither SPHM nor Liu & Liu
//! has, composed with the literal port into the step of a run.
//!
//! - [`keys`]: the keys of those methods and the configuration of a run ([`keys::Setup`]).

pub mod keys;
