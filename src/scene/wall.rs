//! Ports no original routine: one straight wall of a scene as geometry: the plane
//! `x[axis] = position` with the fluid on one side, its unit normal into the fluid, its
//! prescribed velocity (the cavity's lid moves), and which wall owns a wall particle.

use crate::examples::shear_cavity::SIDE;

/// One straight wall: the plane `x[axis] = position`, the fluid on the side of `normal`.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall<const D: usize> {
    /// How errors name it, e.g. "the lid y = L".
    pub name: String,
    pub axis: usize,
    pub position: f64,
    /// True when the fluid lies at `x[axis] >= position` (the normal is +e_axis).
    pub fluid_above: bool,
    /// The prescribed velocity of the wall.
    pub velocity: [f64; D],
}

impl<const D: usize> Wall<D> {
    /// The unit normal pointing into the fluid.
    pub fn normal(&self) -> [f64; D] {
        let mut n = [0.0; D];
        n[self.axis] = if self.fluid_above { 1.0 } else { -1.0 };
        n
    }

    /// How far `x` lies behind the wall (> 0 inside the wall, < 0 on the fluid side).
    pub fn depth(&self, x: &[f64; D]) -> f64 {
        let s = x[self.axis] - self.position;
        if self.fluid_above {
            -s
        } else {
            s
        }
    }
}

/// The wall a wall particle at `x` belongs to: the one it lies deepest behind, except
/// that in a corner (behind two walls or more) a wall at rest owns it, so that a moving
/// lid ends where the resting walls begin (the corners of the cavity's lid stay still;
/// a lid that moved past the corner would drag the fluid into the side walls).
pub fn owner<const D: usize>(walls: &[Wall<D>], x: &[f64; D]) -> usize {
    let behind = walls.iter().filter(|w| w.depth(x) > 0.0).count();
    let resting = |w: &Wall<D>| w.velocity.iter().all(|&v| v == 0.0);
    let mut best: Option<usize> = None;
    for (k, w) in walls.iter().enumerate() {
        if behind > 1 && !resting(w) {
            continue;
        }
        if best.is_none_or(|b| w.depth(x) > walls[b].depth(x) + 1e-12 * SIDE.min(TANK_DEPTH)) {
            best = Some(k);
        }
    }
    best.unwrap_or(0)
}

/// Water depth H of the hydrostatic tank (m).
pub const TANK_DEPTH: f64 = 1.0;
