//! grit-sph: a weakly compressible SPH (WCSPH) solver for the fluid of grit's scenes.
//!
//! Fluid particles (a struct of arrays, [`Fluid`]) evolve by the continuity equation with
//! density diffusion (Fourtakas et al. 2019 by default), the symmetric pressure term, Monaghan
//! artificial and Morris laminar viscosity, Tait or Mie-Gruneisen equations of state, and a
//! kick-drift-kick symplectic integrator with CFL, force and viscous step limits. Walls are
//! boundary particles on triangles or analytic tanks with Adami et al. (2012) pressure
//! extrapolation (default, no-slip or free-slip) or the Monaghan-Kajtar (2009) repulsive force.
//! Kernel pairs across walls thinner than the support are occluded. Options: particle shifting
//! (Lind et al. 2012 / Sun et al. 2017, for fast jets and sheets) and the full compressible
//! viscous stress for air-like phases.
//! The [`SphSolver`] holds only settings and scratch memory; every step takes the fluid and the
//! walls it touches, so a coupling layer owns the state. Results do not depend on the number of
//! rayon threads (gathers in a fixed neighbour order; the force pass evaluates each pair once
//! and adds both sides in a fixed cell order, `pair_once.rs`).
//!
//! Why Adami boundary particles: they give the wall the fluid's own pressure (with the
//! hydrostatic correction), so kernel sums near the wall are complete and hydrostatic, shear
//! (no-slip through the ghost velocity) and wall-pressure targets are met on flat and triangle
//! walls; the wet-side test plus the no-penetration guard keep thin walls tight. See
//! `docs/VALIDATION.md` for the validation numbers.
//!
//! ```
//! use glam::DVec3;
//! use grit_sph::*;
//! // A 4 x 4 x 4 block of water at rest in a closed tank, one step under gravity.
//! let dx = 0.01;
//! let phase = FluidPhase {
//!     rest_density: 1000.0,
//!     eos: Eos::Tait { gamma: 7.0, sound_speed: SoundSpeed::Given(20.0) },
//!     viscosity: Viscosity::default(),
//!     pressure_floor: None,
//! };
//! let (lo, hi) = (DVec3::ZERO, DVec3::splat(4.0 * dx));
//! let domain = Domain { min: lo - 0.05, max: hi + 0.05, periodic: [false; 3] };
//! let mut solver = SphSolver::new(SphSettings::new(dx, phase, domain)).unwrap();
//! let mut walls = vec![WallSet::box_tank(lo, hi, dx, 3, false, [false; 3],
//!     WallModel::Adami { slip: Slip::NoSlip }).unwrap()];
//! let mut fluid = Fluid::new();
//! for k in 0..4 { for j in 0..4 { for i in 0..4 {
//!     let p = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx;
//!     fluid.push(p, DVec3::ZERO, 1000.0, solver.particle_mass(0), 0);
//! }}}
//! let (dt, _limit) = solver.stable_dt(&fluid);
//! let report = solver.step(&mut fluid, &mut walls, None, dt).unwrap();
//! assert_eq!(report.removed, 0);
//! assert!(walls[0].total_force().z < 0.0); // the water pushes on the floor
//! ```

pub mod adami_boundary;
pub mod cell_grid;
pub mod density_diffusion;
pub mod eos;
pub mod error;
pub mod fluid;
mod fluid_pair_simd;
mod fluid_rates;
pub mod mie_gruneisen;
pub mod monaghan_kajtar;
pub mod monaghan_viscosity;
pub mod morris_viscosity;
mod moving_wall_guard;
mod pair_once;
mod particle_shifting;
pub mod phase;
pub mod settings;
pub mod solver;
pub mod tait;
pub mod time_step;
pub mod viscous_stress;
pub mod wall;
mod wall_guard;
mod wall_lists;
mod wall_occlusion;
mod wall_pair_simd;
mod wall_state_simd;
pub mod wendland;

pub use eos::{Eos, ResolvedEos};
pub use error::{ConfigError, InstabilityCause, Limit, SphError};
pub use fluid::Fluid;
pub use mie_gruneisen::MieGruneisen;
pub use phase::{FluidPhase, Viscosity};
pub use settings::{DensityDiffusion, DensityMethod, Domain, ParticleShifting, SphSettings};
pub use solver::{FluidSample, PhaseTimings, SphSolver, SphStepReport};
pub use tait::{SoundSpeed, Tait};
pub use time_step::TimeStepLimits;
pub use wall::{BOX_FACES, Slip, WallModel, WallSet};
pub use wendland::WendlandC2;
