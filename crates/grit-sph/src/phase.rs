//! A fluid phase: material and equation of state of one kind of fluid particle.

use crate::eos::Eos;
use crate::tait::SoundSpeed;
use serde::{Deserialize, Serialize};

/// Viscosity models of a phase; both may be on at once.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Viscosity {
    /// Dynamic viscosity mu (Pa s) of the laminar term of Morris et al. (1997); 0 turns it off.
    pub dynamic: f64,
    /// Monaghan (1992) artificial-viscosity coefficient alpha (dimensionless); 0 turns it off.
    pub artificial_alpha: f64,
}

impl Default for Viscosity {
    /// Water at 20 degC (1.0e-3 Pa s) with alpha = 0.01.
    fn default() -> Self {
        Self {
            dynamic: 1.0e-3,
            artificial_alpha: 0.01,
        }
    }
}

/// One fluid phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FluidPhase {
    /// Rest density rho_0, kg/m^3.
    pub rest_density: f64,
    /// Equation of state.
    pub eos: Eos,
    /// Viscosity.
    pub viscosity: Viscosity,
    /// Pressure floor (Pa): computed pressures below it are raised to it (tension limiter),
    /// and densities are held at or above the density of that pressure (below it they would
    /// change nothing); `None` leaves tension unlimited.
    pub pressure_floor: Option<f64>,
}

impl FluidPhase {
    /// Water (rho_0 = 1000 kg/m^3) with the Tait equation (gamma = 7) at the given sound speed
    /// `c0` (m/s), dynamic viscosity `dynamic` (Pa s), Monaghan `artificial_alpha`, and no
    /// pressure floor.
    pub fn tait_water(c0: f64, dynamic: f64, artificial_alpha: f64) -> Self {
        Self {
            rest_density: 1000.0,
            eos: Eos::Tait {
                gamma: 7.0,
                sound_speed: SoundSpeed::Given(c0),
            },
            viscosity: Viscosity {
                dynamic,
                artificial_alpha,
            },
            pressure_floor: None,
        }
    }
}
