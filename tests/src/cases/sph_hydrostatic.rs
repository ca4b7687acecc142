//! Regression case `sph_hydrostatic`: water at rest in a closed 3-D box tank with Adami walls
//! on all sides (hydrostatics: p = rho g (H - z)). Observables after settling: the bottom
//! fluid layer's pressure over rho g (H - z) averaged over the last quarter of the run
//! (target within 2 %), the largest speed over sqrt(g H) (target below 1e-3), particles lost
//! (target 0), and the drift of the mean height between the middle and the end of the run
//! in spacings. The full run adds a long run at `drift_spacing` to `drift_end_time` (issue #5:
//! no drift over 10 s): the mean-height change from 1 s to the end, its largest speed over the
//! last quarter, and its particles lost.

use glam::DVec3;
use grit_sph::*;
use serde::Deserialize;

use crate::regress::{CaseContext, Observable, RegressionCase};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// Spacing (full run), m.
    spacing: f64,
    /// Spacing (quick run), m.
    quick_spacing: f64,
    /// Tank width along x and y, m.
    width: f64,
    /// Water depth H, m.
    depth: f64,
    /// Simulated time (full run), s.
    end_time: f64,
    /// Simulated time (quick run), s.
    quick_end_time: f64,
    /// Artificial viscosity alpha.
    alpha: f64,
    /// Spacing of the long drift run (full run only), m.
    drift_spacing: f64,
    /// Simulated time of the long drift run (full run only), s.
    drift_end_time: f64,
}

/// What one tank run measures.
struct TankRun {
    /// Bottom-layer pressure over rho g (H - z), mean over the last quarter.
    bottom_ratio: f64,
    /// Largest speed over sqrt(g H) over the last quarter.
    max_speed: f64,
    /// Particles lost.
    lost: usize,
    /// Mean-height change from half the run to the end, in spacings.
    drift_mid: f64,
    /// Mean-height change from 1 s (or the start of a shorter run) to the end, in spacings.
    drift_from_1s: f64,
    /// Adaptive steps.
    steps: usize,
}

/// The case (see the module documentation).
pub struct SphHydrostatic;

impl RegressionCase for SphHydrostatic {
    fn name(&self) -> &'static str {
        "sph_hydrostatic"
    }

    fn description(&self) -> &'static str {
        "3-D tank at rest: bottom pressure vs rho g H, residual speed, particle loss, drift"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        let p: Params = ctx.load_params(self.name())?;
        let (dx, t_end) = if ctx.quick {
            (p.quick_spacing, p.quick_end_time)
        } else {
            (p.spacing, p.end_time)
        };
        let r = run_tank(&p, dx, t_end)?;
        let mut out = vec![
            Observable::new("bottom_pressure_ratio", r.bottom_ratio, "1"),
            Observable::new("max_speed_over_sqrt_gh", r.max_speed, "1"),
            Observable::new("particles_lost", r.lost as f64, "1"),
            Observable::new("mean_height_drift_spacings", r.drift_mid, "1"),
            Observable::new("steps", r.steps as f64, "1"),
        ];
        if !ctx.quick {
            let long = run_tank(&p, p.drift_spacing, p.drift_end_time)?;
            out.extend([
                Observable::new("long_mean_height_drift_spacings", long.drift_from_1s, "1"),
                Observable::new("long_max_speed_over_sqrt_gh", long.max_speed, "1"),
                Observable::new("long_particles_lost", long.lost as f64, "1"),
            ]);
        }
        Ok(out)
    }
}

/// One run of the tank at spacing `dx` (m) to `t_end` (s).
fn run_tank(p: &Params, dx: f64, t_end: f64) -> Result<TankRun, String> {
    let nxy = (p.width / dx).round() as usize;
    let nz = (p.depth / dx).round() as usize;
    let (w, h) = (nxy as f64 * dx, nz as f64 * dx);
    let g = 9.81;
    let c0 = 10.0 * (g * h).sqrt();
    let phase = FluidPhase::tait_water(c0, 1.0e-3, p.alpha);
    let top = DVec3::new(w, w, 1.5 * h);
    let domain = Domain {
        min: DVec3::splat(-0.2 * w),
        max: top + 0.2 * w,
        periodic: [false; 3],
    };
    let mut solver =
        SphSolver::new(SphSettings::new(dx, phase, domain)).map_err(|e| e.to_string())?;
    let mut walls = vec![
        WallSet::box_tank(
            DVec3::ZERO,
            top,
            dx,
            3,
            false,
            [false; 3],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .map_err(|e| e.to_string())?,
    ];
    let mut fluid = Fluid::new();
    fluid.push_block(DVec3::ZERO, [nxy, nxy, nz], dx, 0, DVec3::ZERO, |x| {
        solver.hydrostatic_density(0, h - x.z)
    });
    let n0 = fluid.len();
    let mean_z = |f: &Fluid| f.position.iter().map(|x| x.z).sum::<f64>() / f.len().max(1) as f64;
    let (mut ratio_sum, mut samples, mut vmax) = (0.0, 0usize, 0.0f64);
    let mut z_mid = None;
    let t_settled = 1.0f64.min(0.5 * t_end);
    let mut z_settled = None;
    let mut steps = 0usize;
    while fluid.time < t_end {
        solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .map_err(|e| e.to_string())?;
        steps += 1;
        if z_mid.is_none() && fluid.time >= 0.5 * t_end {
            z_mid = Some(mean_z(&fluid));
        }
        if z_settled.is_none() && fluid.time >= t_settled {
            z_settled = Some(mean_z(&fluid));
        }
        if fluid.time >= 0.75 * t_end {
            // Bottom layer, away from the side walls (3 dx).
            let (mut s, mut c, mut zs) = (0.0, 0usize, 0.0);
            for i in 0..fluid.len() {
                let x = fluid.position[i];
                if x.z < dx
                    && x.x > 3.0 * dx
                    && x.x < w - 3.0 * dx
                    && x.y > 3.0 * dx
                    && x.y < w - 3.0 * dx
                {
                    s += fluid.pressure[i];
                    zs += x.z;
                    c += 1;
                }
            }
            if c > 0 {
                // Expected: weight above the layer centre per unit area, rho g (H - z)
                // computed from the particle masses (exact for any density profile).
                let z = zs / c as f64;
                let above: f64 = (0..fluid.len())
                    .map(|i| {
                        let zi = fluid.position[i].z;
                        if zi > z + 0.5 * dx {
                            fluid.mass[i]
                        } else if zi > z - 0.5 * dx {
                            0.5 * fluid.mass[i]
                        } else {
                            0.0
                        }
                    })
                    .sum();
                ratio_sum += s / c as f64 / (above * g / (w * w));
                samples += 1;
            }
            vmax = vmax.max(
                fluid
                    .velocity
                    .iter()
                    .map(|v| v.length())
                    .fold(0.0, f64::max),
            );
        }
    }
    let z_end = mean_z(&fluid);
    Ok(TankRun {
        bottom_ratio: ratio_sum / samples.max(1) as f64,
        max_speed: vmax / (g * h).sqrt(),
        lost: n0 - fluid.len(),
        drift_mid: (z_end - z_mid.unwrap_or(0.0)) / dx,
        drift_from_1s: (z_end - z_settled.unwrap_or(0.0)) / dx,
        steps,
    })
}
