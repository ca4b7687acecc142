//! Regression case `couple_jet_plate`: a free water jet hitting a flat plate at normal incidence.
//!
//! Steady momentum balance on a control volume around the plate: the jet brings the momentum
//! flux rho A V^2 along its axis and leaves radially along the plate, so the plate carries
//! F = rho A V^2 (e.g. White, Fluid Mechanics, 7th ed., example 3.9). A is the emitter's effective
//! area, pi d^2 / 4 (its rings tile the nozzle). Gravity is off so the jet keeps its speed. Also checks the
//! exact mass bookkeeping emitted = present + removed at every step.

use std::path::Path;

use grit_couple::scene::EmitterSpec;

use super::jet_force::{JetForceParams, emitted_area, mean_body_force};
use crate::regress::{CaseContext, Observable, RegressionCase};

/// The case (see the module documentation).
pub struct CoupleJetPlate;

impl RegressionCase for CoupleJetPlate {
    fn name(&self) -> &'static str {
        "couple_jet_plate"
    }

    fn description(&self) -> &'static str {
        "jet on a flat plate: steady force = rho A V^2 (momentum balance), exact mass bookkeeping"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        let p: JetForceParams = ctx.load_params(self.name())?;
        let run = if ctx.quick { p.quick } else { p.full };
        let scene = &run.scene;
        let Some(EmitterSpec::Jet(jet)) = scene.emitters.first().cloned() else {
            return Err("emitters[0] must be the jet".into());
        };
        let (rho, _) = scene.fluid_material().ok_or("the scene needs a fluid")?;
        let flux = rho * emitted_area(scene, &jet)? * jet.speed * jet.speed;
        let (force, balanced) =
            mean_body_force(&run, Path::new(&ctx.data_dir), jet.direction.normalize())?;
        Ok(vec![
            Observable::new("force_over_momentum_flux", force / flux, "1"),
            Observable::new("mass_balance_exact", if balanced { 1.0 } else { 0.0 }, "1"),
        ])
    }
}
