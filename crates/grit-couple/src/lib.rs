//! grit-couple: the orchestrator of grit. It turns a [`scene::Scene`] (RON-friendly data) into
//! checked numbers and particles, and holds the fluid-grain coupling physics:
//! - [`scene`]: the scene description; [`validate`] lists every problem with its field path;
//!   [`derived`] gives particle counts, sound speed, time-step limits and a memory estimate;
//! - [`emit`]: jet nozzles, block fills, domain sinks and exact mass bookkeeping, with
//!   counter-based random numbers ([`rng`]) so a restart continues the same sequence;
//! - [`coupling`]: drag laws, pressure gradient / buoyancy, added mass, wet restitution, kernel
//!   interpolation / reaction spreading, the resolved/unresolved rule and the resolved
//!   penalty contact (Potapov et al. 2001) for grains spanning several fluid spacings;
//! - [`world`]: [`world::World::from_scene`] builds the fluid (grit-sph), grains (grit-dem),
//!   bodies (grit-mesh) and wear ledgers (grit-wear) a scene declares, and
//!   [`world::World::step`] advances them together (coupling -> fluid -> grains -> impacts,
//!   sliding (Archard) and wet rebounds -> bodies from fluid + grain loads -> emit/remove ->
//!   statistics);
//! - [`cone_cup`]: the conical test cup that turns a jet by a known angle, and the turning angle
//!   measured from any mesh's rim.
//!
//! ```
//! use grit_couple::coupling::drag::DragLaw;
//! use grit_couple::coupling::settling::terminal_velocity;
//!
//! // A 0.3 mm quartz grain settling in water at 20 degC (Schiller-Naumann drag).
//! let v = terminal_velocity(&DragLaw::SchillerNaumannNewton, 2650.0, 998.2, 1.0e-3, 3.0e-4, 9.81)
//!     .expect("a heavy grain sinks");
//! assert!(v > 0.03 && v < 0.05, "{v} m/s");
//! ```
// `!(x > 0.0)` is meant: it also rejects NaN, which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod body_shape;
pub mod cone_cup;
pub mod coupling;
pub mod derived;
pub mod emit;
pub mod rng;
pub mod scene;
pub mod validate;
pub mod world;
