//! Regression case `couple_cup`: a free water jet into a FIXED conical cup that turns the flow by
//! beta (a Pelton-like deflector; grit-couple's `MeshSpec::Cup`).
//!
//! Steady momentum balance on a control volume around the cup: the jet brings rho Q V along its
//! axis and leaves along the cup's rim with the speed it came in (no losses), turned by beta, so
//! the cup carries F = rho Q V (1 - cos beta) along the jet (White, Fluid Mechanics, 7th ed.,
//! section 3.4, the fixed vane; for a Pelton bucket beta is near 165 deg; issue 8 asks 10 %).
//! beta is MEASURED from the mesh: the angle between the jet direction and the surface's exit
//! direction at the rim (`grit_couple::cone_cup::measured_turning_angle`). Q = A V is the
//! emitter's volume flux (A = pi d^2 / 4: its rings tile the nozzle). Gravity is off so the jet keeps its speed; the
//! exact mass bookkeeping emitted = present + removed is checked at every step.

use std::path::Path;

use grit_couple::cone_cup::measured_turning_angle;
use grit_couple::scene::{EmitterSpec, MeshSpec};

use super::jet_force::{JetForceParams, emitted_area, mean_body_force};
use crate::regress::{CaseContext, Observable, RegressionCase};

/// The case (see the module documentation).
pub struct CoupleCup;

impl RegressionCase for CoupleCup {
    fn name(&self) -> &'static str {
        "couple_cup"
    }

    fn description(&self) -> &'static str {
        "jet into a fixed cup turning the flow by beta: steady force = rho Q V (1 - cos beta)"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        let p: JetForceParams = ctx.load_params(self.name())?;
        let run = if ctx.quick { p.quick } else { p.full };
        let scene = &run.scene;
        let Some(EmitterSpec::Jet(jet)) = scene.emitters.first().cloned() else {
            return Err("emitters[0] must be the jet".into());
        };
        let Some(MeshSpec::Cup(cup)) = scene.bodies.first().map(|b| b.mesh.clone()) else {
            return Err("bodies[0] must be a Cup mesh".into());
        };
        let axis = jet.direction.normalize();
        let beta = measured_turning_angle(&cup.triangles(), cup.centre, axis)
            .ok_or("the cup has no rim triangles")?;
        let (rho, _) = scene.fluid_material().ok_or("the scene needs a fluid")?;
        let q = emitted_area(scene, &jet)? * jet.speed;
        let expected = rho * q * jet.speed * (1.0 - beta.to_radians().cos());
        let (force, balanced) = mean_body_force(&run, Path::new(&ctx.data_dir), axis)?;
        Ok(vec![
            Observable::new("turning_angle", beta, "deg"),
            Observable::new(
                "force_over_rho_q_v_1_minus_cos_beta",
                force / expected,
                "1",
            ),
            Observable::new("mass_balance_exact", if balanced { 1.0 } else { 0.0 }, "1"),
        ])
    }
}
