//! How the fluid and the grains act on each other (used only when the scene has both).

use serde::{Deserialize, Serialize};

use crate::coupling::drag::DragLaw;

/// Fluid-grain coupling settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingSpec {
    /// One-way (fluid moves grains) or two-way (grains push back on the fluid).
    #[serde(default)]
    pub mode: CouplingMode,
    /// Resolved/unresolved choice; `Auto` applies the grain-to-spacing rule of
    /// [`crate::coupling::regime`].
    #[serde(default)]
    pub regime: RegimeChoice,
    /// Drag law for unresolved grains.
    #[serde(default)]
    pub drag: DragLaw,
    /// Added-mass coefficient C_a [-] (0.5 for a sphere; 0 switches added mass off).
    #[serde(default = "default_added_mass")]
    pub added_mass_coefficient: f64,
    /// Whether unresolved grains feel the fluid pressure gradient (buoyancy in still fluid).
    #[serde(default = "default_true")]
    pub pressure_gradient: bool,
    /// Near-wall cushioning of grain-wall impacts by the liquid.
    #[serde(default)]
    pub wet_restitution: WetRestitutionChoice,
}

fn default_added_mass() -> f64 {
    0.5
}

fn default_true() -> bool {
    true
}

impl Default for CouplingSpec {
    fn default() -> Self {
        CouplingSpec {
            mode: CouplingMode::default(),
            regime: RegimeChoice::default(),
            drag: DragLaw::default(),
            added_mass_coefficient: default_added_mass(),
            pressure_gradient: true,
            wet_restitution: WetRestitutionChoice::default(),
        }
    }
}

/// Direction of the momentum exchange.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum CouplingMode {
    /// The fluid moves the grains; the grains do not act on the fluid (dilute loading). Applies
    /// to unresolved grains only: a resolved grain is a wall to the fluid and always pushes it.
    OneWay,
    /// Equal and opposite forces: the fluid receives the grains' reaction spread by a kernel.
    #[default]
    TwoWay,
}

/// Resolved or unresolved fluid-grain interaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum RegimeChoice {
    /// Chosen from the grain-diameter-to-spacing ratio (see `coupling::regime`).
    #[default]
    Auto,
    /// Every grain resolved: penalty contact between the fluid particles and the grain surface
    /// (Potapov et al. 2001, `coupling::resolved`), equal and opposite; fluid filled inside a
    /// grain at t = 0 is removed (booked as removed). Needs grains of at least one spacing
    /// (`Auto` resolves from 3 spacings per diameter). A parcel weight does not scale the
    /// contact: one simulated grain is one grain to the fluid.
    Resolved,
    /// Grains much smaller than h: drag, pressure gradient, added mass.
    Unresolved,
}

/// Wet restitution model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WetRestitutionChoice {
    /// The dry restitution is used as is.
    #[default]
    Dry,
    /// e_wet = e_dry exp(-35/St), St = rho_p d V/(9 mu) (Legendre et al. 2006).
    Legendre2006,
}
