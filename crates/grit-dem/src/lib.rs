//! grit-dem: the abrasive grains of a grit simulation, as a discrete-element model of spheres.
//!
//! Hertz normal contact (K = 4/3 E* sqrt(R*)), a choice of normal damping (Lankarani-Nikravesh,
//! Flores, and a viscoelastic law whose restitution is the one asked for), a Thornton-Ning
//! elastic-plastic law for fast impacts, an optional Mindlin tangential spring with history and
//! Coulomb limit, optional rotation and rolling resistance; walls as analytic planes or
//! `grit_mesh::Body` triangle meshes, with contact events and per-wall loads (force and torque on
//! each body) for the wear models and the coupling, and time-of-impact sub-stepping of only the
//! grains involved (grain-wall and grain-grain) so fast grains never tunnel or skip a contact.
//! State is f64, SI units.
//!
//! ```
//! use glam::DVec3;
//! use grit_dem::{ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains, PlaneWall, WallRef};
//!
//! // A glass bead dropped at 1 m/s onto a glass floor, restitution 0.5 asked for.
//! let glass = DemMaterial::elastic(2800.0, 48e9, 0.2);
//! let config = DemConfig {
//!     contact: ContactModel { damping: Damping::Viscoelastic { restitution: 0.5 }, ..Default::default() },
//!     contact_time_fraction: 0.02,
//!     ..Default::default()
//! };
//! let mut solver = DemSolver::new(config, vec![glass]).unwrap();
//! let mut grains = Grains::new();
//! grains
//!     .push_sphere(DVec3::new(0.0, 0.0, 1.001e-3), DVec3::new(0.0, 0.0, -1.0), 1e-3, 0, solver.materials())
//!     .unwrap();
//! let floor = [WallRef::Plane(PlaneWall::half_space(DVec3::ZERO, DVec3::Z, 0))];
//! let mut t = 0.0;
//! for _ in 0..200 {
//!     solver.step(&mut grains, &floor, &[], t, 1e-5).unwrap();
//!     t += 1e-5;
//! }
//! // Rebounded with the requested restitution (within 1 %).
//! assert!((grains.velocity[0].z - 0.5).abs() < 0.005);
//! ```

pub mod config;
pub mod contact;
pub mod distribution;
pub mod error;
pub mod events;
pub mod grains;
mod half_stencil;
pub mod hertz;
pub mod lattice;
pub mod material;
pub mod pair_history;
pub mod pair_list;
pub mod restitution;
pub mod rng;
pub mod solver;
pub mod thornton_ning;
pub mod wall;
pub mod wall_load;

pub use config::DemConfig;
pub use contact::{ContactModel, Damping, NormalLaw, RollingResistance, Tangential};
pub use distribution::RadiusDistribution;
pub use error::DemError;
pub use events::{WallContactEvent, WallEventKind};
pub use grains::Grains;
pub use material::DemMaterial;
pub use solver::{DemSolver, DemStepReport};
pub use wall::{PlaneWall, WallHit, WallRef};
pub use wall_load::WallLoad;
