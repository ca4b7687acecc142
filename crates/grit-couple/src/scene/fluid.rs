//! The SPH fluid of a scene: material, particle spacing and the model choices.

use serde::{Deserialize, Serialize};

/// The fluid phase (weakly compressible SPH). Present only when the scene declares it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// Name of a `Fluid` entry of `materials`.
    pub material: String,
    /// Initial particle spacing dx [m]; the particle mass is rho_0 dx^3.
    pub spacing: f64,
    /// Smoothing kernel.
    pub kernel: KernelChoice,
    /// Smoothing length over spacing, h/dx [-] (typically 1.2-2.0).
    pub h_over_dx: f64,
    /// Equation of state.
    pub eos: EosChoice,
    /// Viscosity model.
    pub viscosity: ViscosityChoice,
    /// Density diffusion.
    #[serde(default)]
    pub diffusion: DiffusionChoice,
    /// Tangential condition of the fluid at walls (Adami boundary particles).
    #[serde(default)]
    pub wall_slip: WallSlip,
    /// Thin-wall occlusion (grit-sph `wall_occlusion.rs`): kernel pairs whose segment crosses a
    /// wall thinner than the kernel support are dropped, so the fluid on the two sides of a thin
    /// plate or bucket lip does not interact through it. Default true (free without thin walls).
    #[serde(default = "default_true")]
    pub thin_wall_occlusion: bool,
    /// Particle shifting applied after each fluid step (default `Off`).
    #[serde(default)]
    pub shifting: ShiftingChoice,
    /// Fluid phases (indices; the scene's fluid is phase 0) whose laminar viscosity is the full
    /// compressible viscous stress mu (grad v + grad v^T - 2/3 div v I) (grit-sph
    /// `viscous_stress.rs`) instead of the Morris et al. (1997) term. Needs `Laminar`
    /// viscosity; default none.
    #[serde(default)]
    pub full_stress_phases: Vec<u8>,
    /// Pressure floor [Pa] (grit-sph `FluidPhase::pressure_floor`): the equation of state never
    /// returns less, so a film or spray thinner than the kernel support (whose summed density
    /// falls below rho_0) is not held back by tension it cannot physically carry. `Some(0.0)` is
    /// the usual choice for free jets and thin films (measured: jet into a cup, force 0.72 ->
    /// 0.99 of rho Q V (1 - cos beta), docs/VALIDATION.md); default `None` (no floor).
    #[serde(default)]
    pub pressure_floor: Option<f64>,
}

fn default_true() -> bool {
    true
}

/// Particle shifting choice (maps onto grit-sph's `ParticleShifting`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum ShiftingChoice {
    /// No shifting (default; right for slow flows).
    #[default]
    Off,
    /// Fickian shifting (Lind et al. 2012, J. Comput. Phys. 231:1499; coefficient of Sun et al.
    /// 2017, Comput. Phys. Commun. 211:30): particles drift down the concentration gradient,
    /// only tangentially at the free surface.
    Fickian {
        /// Coefficient A of D = A h U_max dt [-], in (0, 10]; Sun et al. use 4.
        strength: f64,
        /// Divergence of position below which a particle is at the free surface [-], in
        /// (0, 3]; 2.75 is DualSPHysics' 3-D value.
        surface_threshold: f64,
        /// Largest shift per step in particle spacings [-], in (0, 0.5]; 0.1 is usual.
        max_shift: f64,
    },
}

impl ShiftingChoice {
    /// Fickian shifting with the published constants: A = 4, threshold 2.75, cap 0.1 dx.
    pub fn fickian() -> Self {
        ShiftingChoice::Fickian {
            strength: 4.0,
            surface_threshold: 2.75,
            max_shift: 0.1,
        }
    }

    /// The grit-sph setting.
    pub fn to_sph(self) -> grit_sph::ParticleShifting {
        match self {
            ShiftingChoice::Off => grit_sph::ParticleShifting::Off,
            ShiftingChoice::Fickian {
                strength,
                surface_threshold,
                max_shift,
            } => grit_sph::ParticleShifting::Fickian {
                strength,
                surface_threshold,
                max_shift,
            },
        }
    }
}

/// Tangential condition of the fluid at walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WallSlip {
    /// The fluid takes the wall's velocity at the wall (measured on the jet on a plate: force
    /// within 3 % of rho A V^2 while grit-sph's no-penetration guard is idle).
    #[default]
    NoSlip,
    /// No tangential stress from the wall.
    FreeSlip,
}

impl FluidSpec {
    /// Smoothing length h = h_over_dx * spacing [m].
    pub fn smoothing_length(&self) -> f64 {
        self.h_over_dx * self.spacing
    }
}

/// Smoothing kernel choice (maps onto grit-kernels' kernel enum).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum KernelChoice {
    /// Wendland C2, support 2h.
    WendlandC2,
    /// Cubic B-spline (Monaghan 1992), support 2h.
    CubicSpline,
    /// Gaussian W = exp(-r^2/h^2)/(pi h^2)^(3/2), truncated at 3h.
    Gaussian,
}

impl KernelChoice {
    /// Support radius over h [-].
    pub fn support_over_h(self) -> f64 {
        match self {
            KernelChoice::WendlandC2 | KernelChoice::CubicSpline => 2.0,
            KernelChoice::Gaussian => 3.0,
        }
    }
}

/// Equation of state choice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum EosChoice {
    /// Tait: p = B ((rho/rho_0)^gamma - 1), B = rho_0 c^2 / gamma.
    Tait {
        /// Exponent gamma [-] (7 for water).
        gamma: f64,
        /// Numerical sound speed c [m/s].
        sound_speed: SoundSpeed,
    },
    /// Linear: p = c^2 (rho - rho_0).
    Linear {
        /// Numerical sound speed c [m/s].
        sound_speed: SoundSpeed,
    },
}

impl EosChoice {
    /// The sound speed setting of either law.
    pub fn sound_speed(&self) -> &SoundSpeed {
        match self {
            EosChoice::Tait { sound_speed, .. } | EosChoice::Linear { sound_speed } => sound_speed,
        }
    }
}

/// How the numerical sound speed is set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SoundSpeed {
    /// c = v_ref / mach with v_ref the largest speed the scene sets (jets, moving bodies, free fall
    /// over the fluid's height); mach [-] typically 0.1 (density error ~ mach^2 = 1 %).
    Auto {
        /// Target Mach number [-], in (0, 0.3].
        mach: f64,
    },
    /// A given sound speed [m/s].
    Value(f64),
}

/// Viscosity model choice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ViscosityChoice {
    /// Inviscid.
    None,
    /// Monaghan artificial viscosity with coefficient alpha [-] (0.01-0.1).
    Artificial {
        /// alpha [-].
        alpha: f64,
    },
    /// Physical (laminar) viscosity from the material's mu (Morris et al. 1997 form).
    Laminar,
}

/// Density diffusion choice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum DiffusionChoice {
    /// No density diffusion.
    #[default]
    None,
    /// delta-SPH (Molteni & Colagrossi 2009) with coefficient delta [-] (0.1).
    DeltaSph(f64),
}
