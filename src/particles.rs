//! Ports SPHM's particle fields and Liu & Liu's particle arrays: the particle state, SPHM's
//! `geom.x`, `geom.v`,
//! `geom.part_type`, `sph.mass`, `sph.hsml`, `sph.e`, `flp.rho`, `flp.p`, `flp.c` (Liu &
//! Liu: `x`, `vx`, `itype`, `mass`, `hsml`, `u`, `rho`, `p`, `c`) as one struct of arrays,
//! in `D` dimensions.
//!
//! Rows `0..nrp` are the real particles, rows `nrp..nrp + nvp` the virtual (boundary)
//! particles, as in both originals. A vector quantity is a `Vec<[f64; D]>`: SPHM's
//! `geom.x(i, d)` is `x[i][d]` here (0-based).

/// Particle type of an ideal-gas particle (`geom.part_type`, `itype`).
pub const GAS: i32 = 1;
/// Particle type of a water particle; virtual particles carry the negative type.
pub const WATER: i32 = 2;

#[derive(Clone, Debug, PartialEq)]
pub struct Particles<const D: usize> {
    /// `geom.nrp`: number of real particles.
    pub nrp: usize,
    /// `geom.nvp`: number of virtual particles.
    pub nvp: usize,
    /// `geom.x`: positions.
    pub x: Vec<[f64; D]>,
    /// `geom.v`: velocities.
    pub v: Vec<[f64; D]>,
    /// `sph.mass`.
    pub mass: Vec<f64>,
    /// `flp.rho`: density.
    pub rho: Vec<f64>,
    /// `flp.p`: pressure.
    pub p: Vec<f64>,
    /// `flp.c`: sound speed.
    pub c: Vec<f64>,
    /// `sph.e`: specific internal energy.
    pub e: Vec<f64>,
    /// `sph.hsml`: smoothing length.
    pub hsml: Vec<f64>,
    /// `geom.part_type`: 1 gas, 2 water; negative for virtual particles.
    pub part_type: Vec<i32>,
    /// `geom.unit_normal`: the unit wall normal of each virtual particle (`nvp` rows),
    /// pointing into the fluid; read by boundary-force options 2 and 3.
    pub unit_normal: Vec<[f64; D]>,
    /// `geom.virt_part_spac`: spacing of the virtual particles, 0 without them.
    pub virt_part_spac: f64,
}

impl<const D: usize> Particles<D> {
    /// `nrp` real and `nvp` virtual particles, all fields zero.
    pub fn zeros(nrp: usize, nvp: usize) -> Self {
        let tnp = nrp + nvp;
        Particles {
            nrp,
            nvp,
            x: vec![[0.0; D]; tnp],
            v: vec![[0.0; D]; tnp],
            mass: vec![0.0; tnp],
            rho: vec![0.0; tnp],
            p: vec![0.0; tnp],
            c: vec![0.0; tnp],
            e: vec![0.0; tnp],
            hsml: vec![0.0; tnp],
            part_type: vec![0; tnp],
            unit_normal: vec![[0.0; D]; nvp],
            virt_part_spac: 0.0,
        }
    }

    /// `geom.tnp`: total number of particles.
    pub fn tnp(&self) -> usize {
        self.nrp + self.nvp
    }

    /// `geom.dim`.
    pub const fn dim(&self) -> usize {
        D
    }

    /// The same particles as `Particles<E>`, when E = D (for code that picks the
    /// dimension at run time); `None` otherwise.
    pub fn into_dim<const E: usize>(self) -> Option<Particles<E>> {
        if E != D {
            return None;
        }
        let rows = |a: Vec<[f64; D]>| {
            a.into_iter()
                .map(|r| std::array::from_fn(|d| r[d]))
                .collect()
        };
        Some(Particles {
            nrp: self.nrp,
            nvp: self.nvp,
            x: rows(self.x),
            v: rows(self.v),
            mass: self.mass,
            rho: self.rho,
            p: self.p,
            c: self.c,
            e: self.e,
            hsml: self.hsml,
            part_type: self.part_type,
            unit_normal: rows(self.unit_normal),
            virt_part_spac: self.virt_part_spac,
        })
    }
}

/// `a - b` componentwise.
#[inline(always)]
pub fn sub<const D: usize>(a: [f64; D], b: [f64; D]) -> [f64; D] {
    std::array::from_fn(|d| a[d] - b[d])
}

/// `a . b`, summed in index order as MATLAB's `dot` and the Fortran loops do.
#[inline(always)]
pub fn dot<const D: usize>(a: [f64; D], b: [f64; D]) -> f64 {
    let mut s = a[0] * b[0];
    for d in 1..D {
        s += a[d] * b[d];
    }
    s
}

/// `norm(a)` = sqrt(a . a).
#[inline(always)]
pub fn norm<const D: usize>(a: [f64; D]) -> f64 {
    dot(a, a).sqrt()
}
