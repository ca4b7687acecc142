//! Regression case `couple_resolved`: resolved fluid-grain coupling (penalty contact after
//! Potapov, Hunt & Campbell 2001, grit-couple `coupling/resolved.rs`). A neutrally buoyant grain
//! of d = 8 dx in still water under gravity must feel Archimedes' buoyancy rho_f g V (issue 8:
//! within 10 %), time-averaged once the water has settled around it, and stay where it is.

use grit_couple::scene::Scene;
use grit_couple::world::World;
use serde::Deserialize;

use crate::regress::{CaseContext, Observable, RegressionCase};

/// Parameters of `data/cases/couple_resolved.ron`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// Tank with one resolved grain of the water's density (grains: Constant diameter).
    scene: Scene,
    /// Start of the averaging window [s].
    average_from: f64,
    /// End time of the quick run [s] (the window then runs from `average_from` to it).
    quick_end_time: f64,
}

/// The case (see the module documentation).
pub struct CoupleResolved;

impl RegressionCase for CoupleResolved {
    fn name(&self) -> &'static str {
        "couple_resolved"
    }

    fn description(&self) -> &'static str {
        "resolved (penalty) coupling: a neutral d = 8 dx grain in still water feels rho_f g V"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        let mut p: Params = ctx.load_params(self.name())?;
        if ctx.quick {
            p.scene.end_time = p.quick_end_time;
        }
        let (rho_f, _) = p.scene.fluid_material().ok_or("the scene needs a fluid")?;
        let grains = p.scene.grains.as_ref().ok_or("the scene needs grains")?;
        let d = grains.diameter.bounds().1;
        let g = p.scene.gravity.length();
        let buoyancy = rho_f * g * std::f64::consts::PI / 6.0 * d.powi(3);
        let up = -p.scene.gravity.normalize();
        let mut world = World::from_scene(&p.scene, &ctx.data_dir).map_err(|e| e.to_string())?;
        if world.resolved_grains() != vec![true] {
            return Err("the scene must hold exactly one resolved grain".into());
        }
        let start = world.grains().map(|g| g.position[0]).unwrap_or_default();
        let (mut impulse, mut window) = (0.0, 0.0);
        world
            .run_until(p.scene.end_time, |w, s| {
                if s.time > p.average_from
                    && let Some(f) = w.last_grain_fluid_forces().first()
                {
                    impulse += f.dot(up) * s.dt;
                    window += s.dt;
                }
            })
            .map_err(|e| e.to_string())?;
        if window <= 0.0 {
            return Err("the averaging window is empty".into());
        }
        let drift = world
            .grains()
            .map(|g| (g.position[0] - start).length())
            .unwrap_or(f64::NAN);
        let dx = p.scene.fluid.as_ref().map_or(f64::NAN, |f| f.spacing);
        Ok(vec![
            Observable {
                name: "force_over_buoyancy".into(),
                value: impulse / window / buoyancy,
                unit: "1",
            },
            Observable {
                name: "drift_over_spacing".into(),
                value: drift / dx,
                unit: "1",
            },
        ])
    }
}
