//! Per-step statistics (the runner's `/series` rows).

use glam::DVec3;

/// What one step did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepStats {
    /// Step index (1 for the first step).
    pub step: u64,
    /// Time at the end of the step [s].
    pub time: f64,
    /// Step size [s].
    pub dt: f64,
    /// What limited the step: "cfl", "force", "viscous", "contact", "fixed", "end" or "none".
    pub limit: &'static str,
    /// Fluid particles present after the step.
    pub fluid_count: usize,
    /// Grain parcels present after the step.
    pub grain_count: usize,
    /// Fluid-fluid (and fluid-wall) pair interactions evaluated.
    pub fluid_interactions: usize,
    /// Fluid-grain kernel interactions (grain-fluid neighbour pairs).
    pub fluid_grain_interactions: usize,
    /// Grain-grain contacts.
    pub grain_contacts: usize,
    /// Grain-wall contacts during the step.
    pub grain_wall_contacts: usize,
    /// Impacts recorded in the wear ledgers this step.
    pub impacts: usize,
    /// Sliding (enduring contact) records fed to the wear ledgers this step (read by Archard).
    pub sliding_records: usize,
    /// Fluid particles emitted this step.
    pub fluid_emitted: usize,
    /// Grain parcels emitted this step.
    pub grains_emitted: usize,
    /// Fluid particles grit-sph's no-penetration guard had to push back out of a wall this step.
    pub fluid_guarded: usize,
    /// Fluid particles removed this step (left the domain).
    pub fluid_removed: usize,
    /// Grain parcels removed this step.
    pub grains_removed: usize,
    /// Largest number of wall sub-steps grit-dem gave one grain in one grain step.
    pub max_grain_substeps: usize,
    /// Grain steps inside this fluid step (more than 1 when grain-grain contacts need it).
    pub grain_substeps: usize,
    /// Fluid force on each body this step [N] (body order of the scene).
    pub body_fluid_force: Vec<DVec3>,
    /// Grain contact force on each body, averaged over this step [N] (body order of the scene).
    pub body_grain_force: Vec<DVec3>,
    /// Wall-clock seconds per phase: (neighbours+coupling, fluid, grains, emit/remove).
    pub phase_seconds: [f64; 4],
}
