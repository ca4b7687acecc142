//! Regression case `sph_spheric2_fine`: SPHERIC benchmark test 2 (see [`super::sph_spheric2`]
//! for the geometry, the probes and the observables) at the finer spacing of
//! `data/cases/sph_spheric2_fine.ron`. The issue asks for the errors at dx = 0.04 m and one finer
//! spacing; this is the finer one. Full run only (no quick list: the quick run is the coarse
//! case's).

use crate::cases::sph_spheric2::run_spheric2;
use crate::regress::{CaseContext, Observable, RegressionCase};

/// The case (see the module documentation).
pub struct SphSpheric2Fine;

impl RegressionCase for SphSpheric2Fine {
    fn name(&self) -> &'static str {
        "sph_spheric2_fine"
    }

    fn description(&self) -> &'static str {
        "SPHERIC test 2 at the finer spacing: H2, H4, P1 vs experiment over 0-1 s"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        run_spheric2(ctx, ctx.load_params(self.name())?)
    }
}
