//! Shared by the jet-force cases (`couple_jet_plate`, `couple_cup`): one run's parameters, the
//! jet's emitted area, and the body force along the jet averaged over a window with the mass
//! bookkeeping checked at every step.

use std::path::Path;

use glam::DVec3;
use grit_couple::emit::disc_packing::packed_area;
use grit_couple::scene::{JetSpec, Scene};
use grit_couple::world::World;
use serde::Deserialize;

/// One run of a jet-force case.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JetForceRun {
    /// The scene (emitters[0] the jet, bodies[0] the body whose force is measured).
    pub scene: Scene,
    /// Start of the averaging window [s] (the force is averaged from here to the end).
    pub average_from: f64,
}

/// The full and quick runs of a jet-force case's parameter file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JetForceParams {
    /// The full run (the physics check).
    pub full: JetForceRun,
    /// The quick run (coarse and short: a drift check).
    pub quick: JetForceRun,
}

/// The jet's effective area [m^2]: the area whose flux the emitter actually emits (the
/// particles' area shares, pi d^2 / 4 to round-off).
pub fn emitted_area(scene: &Scene, jet: &JetSpec) -> Result<f64, String> {
    let dx = scene
        .fluid
        .as_ref()
        .map(|f| f.spacing)
        .ok_or("the scene needs a fluid")?;
    Ok(packed_area(jet.diameter, dx))
}

/// Runs `run.scene` to its end and returns the fluid force on bodies[0] along `axis` (unit)
/// averaged over `t > run.average_from` [N], and whether the mass ledger balanced every step.
pub fn mean_body_force(
    run: &JetForceRun,
    data_dir: &Path,
    axis: DVec3,
) -> Result<(f64, bool), String> {
    let scene = &run.scene;
    let mut world = World::from_scene(scene, data_dir).map_err(|e| e.to_string())?;
    let (mut impulse, mut window, mut balanced) = (0.0, 0.0, true);
    world
        .run_until(scene.end_time, |w, s| {
            balanced &= w.mass_balances();
            if s.time > run.average_from {
                impulse += s.body_fluid_force[0].dot(axis) * s.dt;
                window += s.dt;
            }
        })
        .map_err(|e| e.to_string())?;
    if window <= 0.0 {
        return Err(format!(
            "average_from {} s is after the end {} s",
            run.average_from, scene.end_time
        ));
    }
    Ok((impulse / window, balanced))
}
