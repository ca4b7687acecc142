//! Fluid-grain coupling physics: drag, pressure gradient/buoyancy, added mass, wet restitution,
//! kernel interpolation and reaction spreading, and the rule choosing resolved or unresolved
//! coupling.

pub mod drag;
pub mod fluid_forces;
pub mod interpolation;
pub mod regime;
pub mod resolved;
pub mod settling;
pub mod wet_restitution;
