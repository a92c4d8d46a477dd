//! Ports Liu & Liu `input.f` (subroutine `input`, which calls `shock_tube` or
//! `shear_cavity`) and the example switch of SPHM `Driver_SPHM.m` (`sph.example = 1`
//! shock tube, `2` shear cavity, `3` dam collapse). The examples themselves are in
//! [`crate::examples`].
//!
//! Initial particle configuration of a built-in example.
//!
//! SPHM places the dam's virtual particles in the first `single_step` only; they are
//! placed here already, so that the state before step 1 shows them (as the cavity's),
//! and `single_step` places them again, as SPHM's does at every step.
//!
//! Input: the parameters. Output: the particles before the first step.

use crate::dam_collapse_virtual_part as dam_virt;
use crate::examples::dam_collapse::dam_collapse;
use crate::examples::{box_3d::box_3d, shear_cavity::shear_cavity, shock_tube::shock_tube};
use crate::parameters::{Example, Parameters};
use crate::particles::Particles;
use crate::virt_part;

/// The initial particles of `p.example`, virtual particles placed (Liu & Liu `input`).
pub fn input<const D: usize>(p: &Parameters) -> Particles<D> {
    assert_eq!(D, p.example.dim(), "the example's dimension");
    let state = match p.example {
        Example::ShockTube => shock_tube(p.geom.nrp, p.quirks.layout).into_dim::<D>(),
        Example::ShearCavity => {
            let nvp = if p.sph.virtual_part {
                virt_part::nvp(p.quirks.layout)
            } else {
                0
            };
            let mut cavity = shear_cavity(nvp);
            if nvp > 0 {
                virt_part::virt_part(&mut cavity, p.quirks.layout);
            }
            cavity.into_dim::<D>()
        }
        Example::DamCollapse => {
            let nvp = if p.sph.virtual_part {
                dam_virt::nvp()
            } else {
                0
            };
            let mut dam = dam_collapse(nvp);
            if nvp > 0 {
                dam_virt::dam_collapse_virtual_part(&mut dam, p.quirks.layout);
            }
            dam.into_dim::<D>()
        }
        Example::Box3d => box_3d().into_dim::<D>(),
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => {
            unreachable!("no original has the tanks: crate::scene::walls builds them")
        }
    };
    state.expect("checked above")
}
