//! Ports no original routine: closed ends of a 1D tube by mirror particles.
//!
//! Not in either original: SPHM's shock tube has no walls, so its free ends send
//! rarefactions into the tube (paper Sec. 7.1). SPHM paper Sec. 6.1 describes ghost
//! particles (Libersky et al. 1993, "High strain Lagrangian hydrodynamics", J. Comput.
//! Phys. 109:67-75): each real particle i within the kernel's reach of a wall has an
//! image on the other side,
//!
//! ```text
//! x_g = 2 x_w - x_i,   v_g = 2 v_w - v_i   (v_w = 0: a fixed wall),
//! m_g = m_i, rho_g = rho_i, p_g = p_i, c_g = c_i, e_g = e_i, h_g = h_i
//! ```
//!
//! so that a particle near the wall sees a complete kernel of a reflected flow: a closed,
//! fixed, slip end. The walls sit half a spacing beyond the end particles of the tube
//! ([`tube_walls`]). The images are made before the search ([`mirror_ends`]) and take
//! their sources' new density after the density pass ([`mirror_state`]); along the tube's
//! axis only (the first coordinate), so in 1D.
//!
//! Input: the real particles and the walls. Output: the images as the virtual particles
//! (rows `nrp..`), and which real particle each images.

use crate::particles::{Particles, GAS};

/// The two fixed walls of a tube: their positions on the first axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeWalls {
    pub left: f64,
    pub right: f64,
}

/// The walls of the shock tube of `nrp` particles (`crate::examples::shock_tube`): half
/// the left spacing dx/4 left of x = -L, half the right spacing dx right of x = L.
pub fn tube_walls(nrp: usize) -> TubeWalls {
    use crate::examples::shock_tube::TUBE_LENGTH;
    let n_right = (nrp / 5).max(1);
    let dx = TUBE_LENGTH / n_right as f64;
    TubeWalls {
        left: -TUBE_LENGTH - 0.5 * dx / 4.0,
        right: TUBE_LENGTH + 0.5 * dx,
    }
}

/// Replace the virtual particles of `geom` by the images of every real particle nearer
/// to a wall than `reach` times its smoothing length (the kernel's support factor
/// kappa: its image is then within kappa h of it); returns the source of each image.
pub fn mirror_ends<const D: usize>(
    geom: &mut Particles<D>,
    walls: &TubeWalls,
    reach: f64,
) -> Vec<usize> {
    let nrp = geom.nrp;
    let mut sources = Vec::new();
    let mut at = Vec::new();
    for i in 0..nrp {
        let x = geom.x[i][0];
        for w in [walls.left, walls.right] {
            if (x - w).abs() < reach * geom.hsml[i] {
                sources.push(i);
                at.push(2.0 * w - x);
            }
        }
    }
    let tnp = nrp + sources.len();
    geom.nvp = sources.len();
    geom.x.resize(tnp, [0.0; D]);
    geom.v.resize(tnp, [0.0; D]);
    for f in [
        &mut geom.mass,
        &mut geom.rho,
        &mut geom.p,
        &mut geom.c,
        &mut geom.e,
        &mut geom.hsml,
    ] {
        f.resize(tnp, 0.0);
    }
    geom.part_type.resize(tnp, -GAS);
    geom.unit_normal = vec![[0.0; D]; sources.len()];
    for (n, (&i, &x)) in sources.iter().zip(&at).enumerate() {
        let g = nrp + n;
        geom.x[g] = geom.x[i];
        geom.x[g][0] = x;
        geom.mass[g] = geom.mass[i];
        geom.hsml[g] = geom.hsml[i];
        geom.part_type[g] = -geom.part_type[i].abs();
    }
    mirror_state(geom, &sources);
    sources
}

/// Copy rho, p, c, e, h and the reflected velocity of each image's source onto it.
pub fn mirror_state<const D: usize>(geom: &mut Particles<D>, sources: &[usize]) {
    let nrp = geom.nrp;
    for (n, &i) in sources.iter().enumerate() {
        let g = nrp + n;
        for f in [
            &mut geom.rho,
            &mut geom.p,
            &mut geom.c,
            &mut geom.e,
            &mut geom.hsml,
        ] {
            f[g] = f[i];
        }
        geom.v[g] = geom.v[i];
        geom.v[g][0] = -geom.v[i][0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples::shock_tube::shock_tube;
    use crate::parameters::Layout;

    /// The images of the tube's end particles sit beyond the walls at the same distance,
    /// with the source's state and the velocity reflected; only particles within reach
    /// are imaged.
    #[test]
    fn images_reflect_the_end_particles() {
        let mut p = shock_tube(400, Layout::Liu);
        for i in 0..p.nrp {
            p.v[i][0] = 0.1 + 0.001 * i as f64;
        }
        let walls = tube_walls(400);
        let sources = mirror_ends(&mut p, &walls, 2.0);
        assert_eq!(p.nvp, sources.len());
        assert!(!sources.is_empty());
        let mut left = 0;
        for (n, &i) in sources.iter().enumerate() {
            let g = p.nrp + n;
            let w = if p.x[i][0] < 0.0 {
                walls.left
            } else {
                walls.right
            };
            assert!((p.x[g][0] - w + (p.x[i][0] - w)).abs() < 1e-15);
            assert!((p.x[i][0] - w).abs() < 2.0 * p.hsml[i]);
            assert_eq!(p.v[g][0], -p.v[i][0]);
            assert_eq!((p.rho[g], p.e[g], p.mass[g]), (p.rho[i], p.e[i], p.mass[i]));
            assert!(p.part_type[g] < 0);
            left += usize::from(w < 0.0);
        }
        // h = 0.015, reach 0.03: 16 particles of spacing 0.001875 on the left, 4 of
        // 0.0075 on the right.
        assert_eq!((left, sources.len() - left), (16, 4));
        // The first image lies half a spacing beyond the wall.
        assert!((p.x[p.nrp][0] - (-0.6 - 0.001875)).abs() < 1e-12);
    }
}
