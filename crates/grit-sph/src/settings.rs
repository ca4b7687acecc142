//! Solver settings: resolution, phases, methods, domain and step-size coefficients.

use crate::phase::FluidPhase;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// How density evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DensityMethod {
    /// Continuity equation `d rho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij` (plus diffusion).
    Continuity,
    /// Summation `rho_i = sum_j m_j W_ij` over fluid and (Adami) wall particles each step
    /// (no diffusion; free surfaces show the usual kernel deficiency).
    Summation,
}

/// Density diffusion added to the continuity equation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum DensityDiffusion {
    /// None.
    None,
    /// Molteni & Colagrossi (2009, Comput. Phys. Commun. 180:861), coefficient delta (0.1).
    MolteniColagrossi {
        /// Coefficient delta (dimensionless).
        delta: f64,
    },
    /// Antuono et al. (2010, Comput. Phys. Commun. 181:532; delta-SPH): the Molteni-Colagrossi
    /// term minus the renormalised density gradients, `psi_ij = 2 (rho_j - rho_i) x_ji / r^2 -
    /// (<grad rho>_i^L + <grad rho>_j^L)`, which vanishes for any linear density field, also
    /// where the kernel is truncated at a free surface. Costs one more neighbour pass.
    Antuono {
        /// Coefficient delta (dimensionless).
        delta: f64,
    },
    /// Fourtakas et al. (2019, Comput. Fluids 190:346): the Molteni-Colagrossi term applied to
    /// the dynamic density `rho - rho_hydrostatic`, so a resting column keeps its hydrostatic
    /// density. Default, delta = 0.1.
    Fourtakas {
        /// Coefficient delta (dimensionless).
        delta: f64,
    },
}

/// Particle shifting (`particle_shifting.rs`), applied after each step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum ParticleShifting {
    /// No shifting (default; right for slow flows).
    #[default]
    Off,
    /// Fickian shifting, Lind et al. (2012, J. Comput. Phys. 231:1499), with the coefficient
    /// and tensile term of Sun et al. (2017, Comput. Phys. Commun. 211:30) and Lind's
    /// free-surface treatment (tangential shift only at the surface).
    Fickian {
        /// Coefficient A of `D = A h U_max dt` (dimensionless; Sun et al.'s form is 4).
        strength: f64,
        /// Divergence of position below which a particle is at the free surface
        /// (dimensionless; 3 inside a 3-D fluid; 2.75 is DualSPHysics' 3-D value).
        surface_threshold: f64,
        /// Largest shift per step, in particle spacings (0.1).
        max_shift: f64,
    },
}

impl ParticleShifting {
    /// Fickian shifting with the published constants: A = 4, threshold 2.75, cap 0.1 dx.
    pub fn fickian() -> Self {
        Self::Fickian {
            strength: 4.0,
            surface_threshold: 2.75,
            max_shift: 0.1,
        }
    }
}

/// The box particles live in; particles leaving it on a non-periodic axis are removed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Lower corner, m.
    pub min: DVec3,
    /// Upper corner, m.
    pub max: DVec3,
    /// Periodic axes (x, y, z): period `max - min`.
    pub periodic: [bool; 3],
}

/// All settings of an SPH solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphSettings {
    /// Initial particle spacing dx, m.
    pub spacing: f64,
    /// Smoothing length over spacing, h/dx (support 2h). Default 1.5: on a cubic lattice the
    /// Wendland C2 gradient moment `sum_j V_j (x_j - x_i) grad W` is 0.979 at 1.3 (a 2 % error in
    /// hydrostatic pressure) and 1.0006 at 1.5; the Morris Laplacian moment 0.970 and 0.991.
    pub h_over_dx: f64,
    /// Gravity, m/s^2.
    pub gravity: DVec3,
    /// Fluid phases; particle `phase` indexes this list.
    pub phases: Vec<FluidPhase>,
    /// Density evolution.
    pub density: DensityMethod,
    /// Density diffusion (continuity only).
    pub diffusion: DensityDiffusion,
    /// Domain.
    pub domain: Domain,
    /// CFL coefficient (0.25).
    pub cfl: f64,
    /// Force-limit coefficient (0.25).
    pub force_factor: f64,
    /// Viscous-limit coefficient (0.125).
    pub viscous_factor: f64,
    /// Speed (m/s) above which the run is declared unstable; `None`: the largest reference
    /// sound speed of the phases (beyond it weak compressibility has failed).
    pub speed_bound: Option<f64>,
    /// Density range as factors of the particle's rest density, `(low, high)`: a density
    /// outside `[low rho_0, high rho_0]` stops the run as unstable; `None`: `(0.5, 2.0)`.
    pub density_range: Option<(f64, f64)>,
    /// Thin-wall occlusion (`wall_occlusion.rs`): kernel pairs whose segment crosses a wall
    /// thinner than the support are dropped, so reservoirs on the two sides of a thin plate do
    /// not feel each other (default true; costs nothing without thin walls).
    #[serde(default = "default_true")]
    pub thin_wall_occlusion: bool,
    /// Particle shifting (default off).
    #[serde(default)]
    pub shifting: ParticleShifting,
    /// Phases (indices into `phases`) whose laminar viscosity is the full compressible viscous
    /// stress `mu (grad v + grad v^T - 2/3 div v I)` (`viscous_stress.rs`; for air-like
    /// phases) instead of the Morris et al. (1997) term; default none.
    #[serde(default)]
    pub full_stress_phases: Vec<u8>,
}

fn default_true() -> bool {
    true
}

impl SphSettings {
    /// Settings for one phase with spacing `spacing` (m), `h/dx = 1.5`, gravity
    /// `(0, 0, -9.81)`, continuity with Fourtakas diffusion (delta 0.1), standard coefficients.
    pub fn new(spacing: f64, phase: FluidPhase, domain: Domain) -> Self {
        Self {
            spacing,
            h_over_dx: 1.5,
            gravity: DVec3::new(0.0, 0.0, -9.81),
            phases: vec![phase],
            density: DensityMethod::Continuity,
            diffusion: DensityDiffusion::Fourtakas { delta: 0.1 },
            domain,
            cfl: 0.25,
            force_factor: 0.25,
            viscous_factor: 0.125,
            speed_bound: None,
            density_range: None,
            thin_wall_occlusion: true,
            shifting: ParticleShifting::Off,
            full_stress_phases: Vec::new(),
        }
    }

    /// Dynamic viscosity (Pa s) of each phase that uses the full viscous stress, `None` for
    /// the Morris phases.
    pub fn full_stress_viscosity(&self) -> Vec<Option<f64>> {
        (0..self.phases.len())
            .map(|k| {
                self.full_stress_phases
                    .contains(&(k as u8))
                    .then_some(self.phases[k].viscosity.dynamic)
            })
            .collect()
    }

    /// Smoothing length h = h_over_dx * spacing, m.
    pub fn smoothing_length(&self) -> f64 {
        self.h_over_dx * self.spacing
    }
}
