//! Ports no original routine: the dynamic viscosity of each particle with water's eta a
//! key (`flp.eta`).
//!
//! SPHM's `viscosity.m` and Liu & Liu's `viscosity.f` ([`crate::viscosity`]) hard-code
//! water's eta = 1e-3 kg/(m s) (SPHM paper Sec. 7.2: nu = 1e-6 m^2/s, rho = 1000), which
//! fixes the cavity at Re = rho U L / eta = 1. Here water's eta is `flp.eta` (default that
//! 1e-3, when the step keeps the originals' `viscosity`); 1e-5 is the cavity at Re = 100.
//!
//! Input: the particle types and water's eta. Output: eta of every particle (0 for gas).

use crate::particles::{Particles, WATER};

/// eta of every particle: `water_eta` for water (|type| = 2), 0 for gas.
pub fn water_viscosity<const D: usize>(geom: &Particles<D>, water_eta: f64) -> Vec<f64> {
    geom.part_type
        .iter()
        .map(|&t| if t.abs() == WATER { water_eta } else { 0.0 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_originals_viscosity() {
        let mut p = Particles::<1>::zeros(3, 0);
        p.part_type = vec![WATER, 1, -WATER];
        let water = crate::viscosity::WATER_DYNAMIC_VISCOSITY;
        assert_eq!(water_viscosity(&p, water), crate::viscosity::viscosity(&p));
        assert_eq!(water_viscosity(&p, 1e-5), [1e-5, 0.0, 1e-5]);
    }
}
