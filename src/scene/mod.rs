//! Ports no original routine: the geometry of the scenes that neither original has: the
//! walls as planes, the tanks and the water column with their lattices, the floating
//! bodies' placement (the draft of Archimedes) and the particles built from them.

pub mod bodies;
pub mod bodies_3d;
pub mod body_particle;
pub mod wall;
pub mod walls;
