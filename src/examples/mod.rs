//! Ports no original routine: the built-in examples: the initial particles of each, as
//! SPHM's `examples/` folder has them (`shock_tube.m`, `shear_cavity.m`, `dam_collapse.m`;
//! `box_3d` is this port's own 3D case).

pub mod box_3d;
pub mod dam_collapse;
pub mod shear_cavity;
pub mod shock_tube;
pub mod shock_tube_parameters;

use crate::parameters::Example;

/// The default `geom.nrp` of an example.
pub fn default_nrp(example: Example) -> usize {
    match example {
        Example::ShockTube => shock_tube::N_LEFT + shock_tube::N_RIGHT,
        Example::ShearCavity => shear_cavity::MP * shear_cavity::MP,
        Example::DamCollapse => dam_collapse::NP * dam_collapse::NP,
        Example::Box3d => box_3d::N_SIDE * box_3d::N_SIDE * box_3d::N_SIDE,
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => crate::scene::walls::tank_nrp(
            crate::scene::walls::default_tank_rows(example.dim()),
            example.dim(),
        ),
    }
}
