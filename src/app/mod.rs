//! Ports no original routine: the application: what a user runs around the SPH routines.
//!
//! Configuration and profiles ([`config`], [`profiles`]), the run in memory
//! ([`simulation`]) and its driver ([`run`]), output as CSV, SPHM's MAT-file and
//! ParaView files ([`output`], [`save_output`], [`vtk_output`]), restart ([`restart`]),
//! comparison with SPHM's results or another run ([`compare`]), the checks of a state
//! ([`stability`]), validation against exact and reference solutions ([`validate`],
//! [`shock_error`], [`cavity_reference`], [`validate_tank`], [`validate_dam`]), stress tests ([`stress`]), benchmarks
//! ([`mod@bench`], beside the established codes: [`peers`], [`peer_front`]) and plots ([`plot`], with the `plot` feature).

pub mod bench;
pub mod cavity_reference;
pub mod cavity_step;
pub mod compare;
pub mod config;
pub mod config_checks;
pub mod key_docs;
pub mod mat_reader;
pub mod matlab;
pub mod memory;
pub mod messages;
pub mod output;
pub mod output_format;
pub mod peer_front;
pub mod peers;
pub mod plot;
pub mod profiles;
pub mod restart;
pub mod restart_check;
pub mod run;
pub mod run_lock;
pub mod save_output;
pub mod scene;
pub mod scene_keys;
pub mod shock_error;
pub mod simulation;
pub mod stability;
pub mod step_writer;
pub mod stress;
pub mod validate;
pub mod validate_bodies;
pub mod validate_bodies_3d;
pub mod validate_cavity;
pub mod validate_convergence;
pub mod validate_dam;
pub mod validate_ghia;
pub mod validate_tank;
pub mod vtk_output;
pub mod walled_profiles;
