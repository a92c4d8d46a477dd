//! Ports SPHM `examples/shear_cavity_virtual_part.m` and Liu & Liu `virt_part.f`
//! (subroutine `virt_part`). SPHM paper Sec. 6.1 (type I virtual particles, Fig. 6)
//! and Sec. 7.2 (Fig. 12): particles at half the lattice spacing on the four walls; the
//! lid moves with v_inf = 1e-3 m/s. The two layouts (`quirks.layout`):
//!
//! Virtual (boundary) particles of the shear cavity, regenerated at every step.
//!
//! - `sphm`: 80 per side: top and bottom at x = 0 .. 79 dx/2, left and right at
//!   y = dx/2 .. 80 dx/2, so (0, L) appears twice (once moving with the lid, once at
//!   rest) and the corner (L, 0) is missing;
//! - `liu`: 81 on the top and bottom (x = 0 .. L), 79 on the left and right
//!   (y = dx/2 .. L - dx/2): every corner once.
//!
//! All get rho = 1000, m = rho dx^2, p = 0, e = 357.1, h = dx, type -2, and a unit wall
//! normal pointing into the fluid (for boundary-force options 2 and 3).
//!
//! Input: the layout. Output: rows `nrp..` of the particles, and `virt_part_spac`.

use crate::examples::shear_cavity::{E0, MP, RHO0, SIDE, V_INF};
use crate::parameters::Layout;
use crate::particles::{Particles, WATER};

/// Number of virtual particles of a layout.
pub fn nvp(layout: Layout) -> usize {
    match layout {
        Layout::Liu => 2 * (2 * MP + 1) + 2 * (2 * MP - 1),
        Layout::Sphm => 4 * (2 * MP),
    }
}

/// One virtual particle: position, lid speed (x velocity) and wall normal.
struct WallParticle {
    x: [f64; 2],
    vx: f64,
    normal: [f64; 2],
}

/// Overwrite rows `nrp..` of `geom` with the virtual particles (SPHM
/// `[geom, sph, flp] = shear_cavity_virtual_part(geom, sph, flp)`).
pub fn virt_part<const D: usize>(geom: &mut Particles<D>, layout: Layout) {
    let dx = SIDE / MP as f64;
    let vps = dx / 2.0;
    let nrp = geom.nrp;
    // The walls in the originals' order: top (with the lid's velocity), bottom, left,
    // right (an iterator: this runs every step and allocates nothing).
    let (n_top_bottom, left_right) = match layout {
        Layout::Liu => (2 * MP + 1, 1..2 * MP),
        Layout::Sphm => (2 * MP, 1..2 * MP + 1),
    };
    let at = |x: [f64; 2], vx: f64, normal: [f64; 2]| WallParticle { x, vx, normal };
    let top = (0..n_top_bottom).map(|k| at([vps * k as f64, SIDE], V_INF, [0.0, -1.0]));
    let bottom = (0..n_top_bottom).map(|k| at([vps * k as f64, 0.0], 0.0, [0.0, 1.0]));
    let left = left_right
        .clone()
        .map(|k| at([0.0, vps * k as f64], 0.0, [1.0, 0.0]));
    let right = left_right.map(|k| at([SIDE, vps * k as f64], 0.0, [-1.0, 0.0]));
    for (n, wall) in top.chain(bottom).chain(left).chain(right).enumerate() {
        let i = nrp + n;
        geom.x[i] = std::array::from_fn(|d| wall.x[d]);
        geom.v[i] = std::array::from_fn(|d| [wall.vx, 0.0][d]);
        geom.rho[i] = RHO0;
        // SPHM: `flp.rho * geom.rps^2`; Liu & Liu: `rho(i)*dx*dx` (rounded differently).
        geom.mass[i] = match layout {
            Layout::Sphm => RHO0 * (dx * dx),
            Layout::Liu => RHO0 * dx * dx,
        };
        geom.p[i] = 0.0;
        geom.e[i] = E0;
        geom.part_type[i] = -WATER;
        geom.hsml[i] = dx;
        geom.unit_normal[n] = std::array::from_fn(|d| wall.normal[d]);
    }
    geom.virt_part_spac = vps;
}
