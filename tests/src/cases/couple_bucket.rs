//! Regression case `couple_bucket`: a free water jet along the axis of a FIXED procedural Pelton
//! bucket (grit-mesh `bucket::pelton_bucket`, `MeshSpec::Bucket`) into its splitter; the two cups
//! turn the flow by beta and send it back towards the jet.
//!
//! Steady momentum balance on a control volume around the bucket: the jet brings rho Q V along
//! +x and leaves the rims with the speed it came in (no losses), turned by beta, so the bucket
//! carries F = rho Q V (1 - cos beta) along the jet (White, Fluid Mechanics, 7th ed., sec. 3.4,
//! the fixed vane; a Pelton bucket turns the jet by about 165 deg; issue 8 asks 10 %).
//! Q = A V is the emitter's volume flux (A = pi d^2 / 4: its rings tile the nozzle). Gravity is off so the jet
//! keeps its speed; emitted = present + removed is checked at every step.
//!
//! beta is measured two ways:
//! - from the MESH: the exit direction of the cup surface at the outer rim (|z| = B/2) in the
//!   jet's footprint (|y| < d0/2): the in-surface direction pointing away from the splitter, of
//!   the cup-side triangles of the outermost grid column, area-weighted (the procedural cup
//!   x = D (1 - r^2) has the rim slope dx/d|z| = -8 D/B = -2.4 on y = 0, i.e. beta =
//!   180 deg - atan(B / 8D) = 157.4 deg; the faceted column gives its chord slope);
//! - from the FLOW: the mean direction of the fluid that has left the bucket sideways
//!   (|z| > B/2), cos beta_flow = sum v_x / sum |v| over those particles and the window's steps;
//!   with their mean speed |v_out| this gives the momentum balance's own prediction
//!   F_flow = rho Q (V - |v_out| cos beta_flow) (losses and the real exit angle included).
//!
//! The bucket force is compared with rho Q V (1 - cos beta_mesh) (the analytic target) and with
//! F_flow (a consistency check of the force booking).

use std::path::Path;

use glam::DVec3;
use grit_couple::scene::{EmitterSpec, MeshSpec};
use grit_couple::world::World;
use grit_mesh::bucket::{BucketParams, pelton_bucket};

use super::jet_force::{JetForceParams, emitted_area};
use crate::regress::{CaseContext, Observable, RegressionCase};

/// The case (see the module documentation).
pub struct CoupleBucket;

/// Turning angle [deg] of the bucket's cup surface at the outer rim, from the mesh (see the
/// module documentation): cup-side triangles (outward normal towards -x) below the rim plane
/// (centroid x > 0) whose centroids lie in the outermost grid column (|z| > B/2 - B/cells_across)
/// within the jet's footprint |y| < d0/2.
pub fn mesh_exit_angle(params: &BucketParams) -> Result<f64, String> {
    let mesh = pelton_bucket(params).map_err(|e| e.to_string())?;
    let (b, r_jet) = (params.width(), 0.5 * params.jet_diameter);
    let column = b / params.cells_across as f64;
    let (mut sum_cos, mut sum_area) = (0.0, 0.0);
    for t in 0..mesh.triangle_count() as u32 {
        let c = mesh.triangle_corners(t);
        let centroid = (c[0] + c[1] + c[2]) / 3.0;
        let n2 = (c[1] - c[0]).cross(c[2] - c[0]);
        let area = 0.5 * n2.length();
        let Some(n) = n2.try_normalize() else {
            continue;
        };
        // Cup side (faces the jet), inside the cup (below the flat rim plane x = 0), outermost
        // grid column, jet footprint; not the side walls or the back.
        let in_cup = centroid.x > 1e-9 * params.depth();
        if !(n.x < -0.1
            && in_cup
            && centroid.z.abs() > 0.5 * b - column
            && centroid.y.abs() < r_jet)
        {
            continue;
        }
        let out = DVec3::new(0.0, 0.0, centroid.z.signum());
        let Some(exit) = (out - n * out.dot(n)).try_normalize() else {
            continue;
        };
        sum_cos += exit.x * area;
        sum_area += area;
    }
    if sum_area.is_nan() || sum_area <= 0.0 {
        return Err("no cup-side rim triangles in the jet's footprint".into());
    }
    Ok((sum_cos / sum_area).clamp(-1.0, 1.0).acos().to_degrees())
}

/// What one run measures.
struct BucketRun {
    /// Mean bucket fluid force along the jet over the window [N].
    force: f64,
    /// Mean direction cosine (with +x) of the fluid outside the bucket sideways [-].
    out_cos: f64,
    /// Mean speed of that fluid [m/s].
    out_speed: f64,
    /// Whether emitted = present + removed held at every step.
    balanced: bool,
}

fn run_bucket(
    run: &super::jet_force::JetForceRun,
    data_dir: &Path,
    half_width: f64,
) -> Result<BucketRun, String> {
    let scene = &run.scene;
    let mut world = World::from_scene(scene, data_dir).map_err(|e| e.to_string())?;
    let (mut impulse, mut window, mut balanced) = (0.0, 0.0, true);
    let (mut sum_vx, mut sum_speed, mut samples) = (0.0, 0.0, 0usize);
    world
        .run_until(scene.end_time, |w, s| {
            balanced &= w.mass_balances();
            if s.time > run.average_from {
                impulse += s.body_fluid_force[0].x * s.dt;
                window += s.dt;
                if let Some(f) = w.fluid() {
                    for (p, v) in f.position.iter().zip(&f.velocity) {
                        if p.z.abs() > half_width {
                            sum_vx += v.x;
                            sum_speed += v.length();
                            samples += 1;
                        }
                    }
                }
            }
        })
        .map_err(|e| e.to_string())?;
    if window <= 0.0 {
        return Err(format!(
            "average_from {} s is after the end {} s",
            run.average_from, scene.end_time
        ));
    }
    if samples == 0 || sum_speed.is_nan() || sum_speed <= 0.0 {
        return Err("no fluid left the bucket sideways in the window".into());
    }
    Ok(BucketRun {
        force: impulse / window,
        out_cos: sum_vx / sum_speed,
        out_speed: sum_speed / samples as f64,
        balanced,
    })
}

impl RegressionCase for CoupleBucket {
    fn name(&self) -> &'static str {
        "couple_bucket"
    }

    fn description(&self) -> &'static str {
        "jet into a fixed procedural Pelton bucket's splitter: steady force = rho Q V (1 - cos beta), beta from the rim and from the outflow"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        let p: JetForceParams = ctx.load_params(self.name())?;
        let run = if ctx.quick { p.quick } else { p.full };
        let scene = &run.scene;
        let Some(EmitterSpec::Jet(jet)) = scene.emitters.first().cloned() else {
            return Err("emitters[0] must be the jet".into());
        };
        let params = match scene.bodies.first().map(|b| &b.mesh) {
            Some(MeshSpec::Bucket { params, offset }) if *offset == DVec3::ZERO => *params,
            _ => return Err("bodies[0] must be a Bucket mesh at offset 0".into()),
        };
        let axis = jet.direction.normalize();
        if (axis - DVec3::X).length() > 1e-12 {
            return Err(format!(
                "the jet must run along the bucket axis +x, not {axis}"
            ));
        }
        let beta = mesh_exit_angle(&params)?;
        let (rho, _) = scene.fluid_material().ok_or("the scene needs a fluid")?;
        let v = jet.speed;
        let q = emitted_area(scene, &jet)? * v;
        let expected = rho * q * v * (1.0 - beta.to_radians().cos());
        let r = run_bucket(&run, Path::new(&ctx.data_dir), 0.5 * params.width())?;
        let beta_flow = r.out_cos.clamp(-1.0, 1.0).acos().to_degrees();
        let from_flow = rho * q * (v - r.out_speed * r.out_cos);
        Ok(vec![
            Observable::new("turning_angle_mesh", beta, "deg"),
            Observable::new("turning_angle_flow", beta_flow, "deg"),
            Observable::new("outflow_speed_over_jet_speed", r.out_speed / v, "1"),
            Observable::new(
                "force_over_rho_q_v_1_minus_cos_beta",
                r.force / expected,
                "1",
            ),
            Observable::new(
                "force_over_outflow_momentum_balance",
                r.force / from_flow,
                "1",
            ),
            Observable::new("force_over_rho_q_v", r.force / (rho * q * v), "1"),
            Observable::new(
                "mass_balance_exact",
                if r.balanced { 1.0 } else { 0.0 },
                "1",
            ),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesh_exit_angle_matches_the_cup_profile() {
        // The cup x = D (1 - r^2) has the rim slope 8 D / B = 2.4 on y = 0 (beta = 157.4 deg);
        // the outermost facet column of 48 gives its chord there, 23/144 D over B/48: 2.30,
        // 156.5 deg. Off y = 0 the cup ends short of the edge (r^2 = (11/12)^2 + (2y/L)^2 at the
        // column's inner vertices) and the chord is shallower: at |y| = d0/2 = 3 mm, r^2 = 0.96,
        // slope 0.04 D / (B/48) = 0.58, 120 deg. The footprint average lies between the two.
        let p = BucketParams {
            jet_diameter: 0.006,
            thickness_ratio: 0.15,
            cells_across: 48,
            cells_along: 32,
            ..BucketParams::default()
        };
        let exact = 180.0 - (p.width() / (8.0 * p.depth())).atan().to_degrees();
        assert!((exact - 157.38).abs() < 0.01, "{exact}");
        let beta = mesh_exit_angle(&p).unwrap();
        let chord_axis = 180.0 - (1.0f64 / (23.0 / 144.0 * 48.0 * 0.3)).atan().to_degrees();
        let chord_edge = 180.0 - (1.0f64 / (0.04 * 48.0 * 0.3)).atan().to_degrees();
        assert!(
            beta > chord_edge && beta < chord_axis,
            "{chord_edge} < {beta} < {chord_axis}"
        );
    }
}
