//! The scene: everything a run needs, as data (serde, RON-friendly, `deny_unknown_fields`).
//!
//! Units are SI throughout; grain sizes are DIAMETERS (`grains.diameter`), nozzle sizes are
//! DIAMETERS (`emitters[i].diameter`).

mod body;
mod coupling;
mod emitter;
mod fluid;
mod grains;
mod material;
mod plain_option;
mod stepping;

use std::collections::BTreeMap;

use glam::DVec3;
use serde::{Deserialize, Serialize};

pub use body::{BodySpec, MeshSpec, motion_max_speed, wear_needs};
pub use coupling::{CouplingMode, CouplingSpec, RegimeChoice, WetRestitutionChoice};
pub use emitter::{BlockContent, BlockSpec, EmitterSpec, JetSpec};
pub use fluid::{
    DiffusionChoice, EosChoice, FluidSpec, KernelChoice, ShiftingChoice, SoundSpeed,
    ViscosityChoice, WallSlip,
};
pub use grains::{ContactChoice, DiameterDistribution, GrainSpec};
pub use material::Material;
pub use stepping::{Limits, OutputSpec, TimeStepSpec};

/// A complete simulation set-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Case name.
    pub name: String,
    /// Simulated time at which the run stops [s].
    pub end_time: f64,
    /// Gravitational acceleration [m/s^2].
    pub gravity: DVec3,
    /// The box particles live in; those leaving it are removed and counted.
    pub domain: Domain,
    /// Named materials.
    pub materials: BTreeMap<String, Material>,
    /// The fluid phase, if any.
    #[serde(default)]
    pub fluid: Option<FluidSpec>,
    /// The grain phase, if any.
    #[serde(default)]
    pub grains: Option<GrainSpec>,
    /// Fluid-grain coupling (used when both phases exist).
    #[serde(default)]
    pub coupling: CouplingSpec,
    /// Walls and rigid bodies.
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    /// Particle sources.
    #[serde(default)]
    pub emitters: Vec<EmitterSpec>,
    /// Time-step control.
    #[serde(default)]
    pub time_step: TimeStepSpec,
    /// Output settings.
    pub output: OutputSpec,
    /// Resource limits.
    #[serde(default)]
    pub limits: Limits,
    /// Seed of the counter-based random numbers (grain sizes and positions).
    #[serde(default)]
    pub seed: u64,
}

/// Axis-aligned simulation box [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower corner [m].
    pub min: DVec3,
    /// Upper corner [m].
    pub max: DVec3,
}

impl Domain {
    /// Whether `p` [m] lies inside (boundary included).
    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

impl Scene {
    /// The fluid material's `(density [kg/m^3], viscosity [Pa s])`, if the fluid and its material
    /// exist and the material is a fluid.
    pub fn fluid_material(&self) -> Option<(f64, f64)> {
        let f = self.fluid.as_ref()?;
        match self.materials.get(&f.material)? {
            Material::Fluid { density, viscosity } => Some((*density, *viscosity)),
            Material::Solid { .. } => None,
        }
    }

    /// The grain material, if the grains and a solid material of that name exist.
    pub fn grain_material(&self) -> Option<&Material> {
        let g = self.grains.as_ref()?;
        self.materials
            .get(&g.material)
            .filter(|m| matches!(m, Material::Solid { .. }))
    }

    /// The jets of the scene, with their index in `emitters`.
    pub fn jets(&self) -> impl Iterator<Item = (usize, &JetSpec)> {
        self.emitters
            .iter()
            .enumerate()
            .filter_map(|(i, e)| match e {
                EmitterSpec::Jet(j) => Some((i, j)),
                EmitterSpec::Block(_) => None,
            })
    }

    /// The blocks of the scene, with their index in `emitters`.
    pub fn blocks(&self) -> impl Iterator<Item = (usize, &BlockSpec)> {
        self.emitters
            .iter()
            .enumerate()
            .filter_map(|(i, e)| match e {
                EmitterSpec::Block(b) => Some((i, b)),
                EmitterSpec::Jet(_) => None,
            })
    }
}
