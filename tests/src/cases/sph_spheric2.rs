//! Regression case `sph_spheric2`: SPHERIC benchmark test 2, the MARIN dam break with a box
//! (Kleefsman et al. 2005, J. Comput. Phys. 206:363; experimental data of the SPHERIC test 2
//! sheet, data/references/spheric_test2/*.dat).
//!
//! Geometry (tank frame, m): closed tank [0, 3.22] x [0, 1] x [0, 1]; water column
//! x in [1.992, 3.22], 0.55 m deep, at rest; box x in [0.6635, 0.8245], y in [0.2985, 0.7015],
//! z in [0, 0.161] (front face at x = 0.8245 facing the column). Pressure sensor P1 on the box
//! front at (0.8245, 0.471, 0.021); water-level gauges H2 at x = 0.992 and H4 at x = 2.638
//! (y = 0.5; H4 stands in the column, H2 in front of the box and wets after the gauge at
//! x = 1.488 that the official sheet calls H1).
//!
//! Probes. P1: kernel-weighted mean `sum_w p_w W(|x_w - x_s|) / sum_w W` of the Adami pressure
//! of the box's front-face wall particles (all layers; their pressure is the fluid pressure
//! extrapolated onto them) within the kernel support of the sensor point; 0 Pa while no fluid
//! reaches the face. Levels: column integral `h = int sum_j V_j W(x_g - x_j) dz` of the
//! kernel-interpolated fluid fraction along the vertical line of the gauge, from z = -2h (below
//! the floor, so the kernel tails of the bottom layer count; for a flat layer of depth H the
//! integral is H exactly) to the lid, with dz = dx/4.
//!
//! Observables against the experiment over 0-1 s (quick run: 0-0.6 s; every output sample, 2 ms): RMS errors of H2,
//! H4 (m) and P1 (Pa); the first-wave arrival time at H2 (level above 0.02 m) and at P1
//! (pressure above 1 kPa); the P1 peak (Pa) and its time.
//!
//! Smoothing ratio: the optional parameter `h_over_dx` (absent: 1.5, grit-sph's default and the
//! references' setting; at most 1.5, since the walls are 3 spacings thick). Errors and cost at
//! 1.5, 1.3 and 1.2 are in docs/PERFORMANCE.md (grit-sph, Speed). CFL coefficient: the optional
//! parameter `cfl` (absent: grit-sph's 0.25); the committed file gives 0.4 (errors against the
//! experiment within 1 % of 0.25's, a 1.5x margin to the 0.6 that goes unstable; same section).
//! The probes read the first step end at or after every 2 ms sample time, at that step's time
//! (the RMS errors interpolate the simulated series at the experiment's times; arrivals are
//! linear crossings, the peak the largest sample), so the solver's own steps are not cut short
//! (cutting them at every sample, as before session 9, added 6-9 % steps at CFL 0.25 and 21 % at
//! 0.4).

use glam::DVec3;
use grit_sph::*;
use serde::Deserialize;

use crate::regress::{CaseContext, Observable, RegressionCase};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Params {
    /// Particle spacing of the full run, m.
    spacing: f64,
    /// Particle spacing of the quick run, m.
    quick_spacing: f64,
    /// End time of the full run, s.
    end_time: f64,
    /// End time of the quick run, s (covers the first wave at H2 and the impact on P1).
    quick_end_time: f64,
    /// Artificial viscosity alpha.
    alpha: f64,
    /// Dynamic viscosity, Pa s.
    viscosity: f64,
    /// Sound speed factor over sqrt(2 g H) (the largest surge speed).
    sound_factor: f64,
    /// Output interval of the probes, s.
    sample_interval: f64,
    /// Level threshold of the H2 first-wave arrival, m.
    level_threshold: f64,
    /// Pressure threshold of the P1 first-wave arrival, Pa.
    pressure_threshold: f64,
    /// Smoothing length over spacing h/dx (Wendland C2 support 2h); absent: grit-sph's default
    /// (`SphSettings::new`, 1.5), so a parameter file without the field keeps its meaning. For
    /// the speed-accuracy study of issue #5 (docs/PERFORMANCE.md, grit-sph Speed).
    #[serde(default)]
    h_over_dx: Option<f64>,
    /// CFL coefficient `C_cfl` of the step limit `C_cfl h / (c + |v|)`; absent: grit-sph's
    /// default (`SphSettings::new`, 0.25). For the speed-accuracy study of issue #5
    /// (docs/PERFORMANCE.md, grit-sph Speed); grit-sph refuses values <= 0.
    #[serde(default)]
    cfl: Option<f64>,
}

/// Wall layers of the tank and the box (spacing dx each): they hold the kernel support 2h only
/// while h/dx <= WALL_LAYERS / 2.
const WALL_LAYERS: usize = 3;

/// The case (see the module documentation), at the spacing of `data/cases/sph_spheric2.ron`.
pub struct SphSpheric2;

/// Tank length, width, height (m).
const TANK: [f64; 3] = [3.22, 1.0, 1.0];
/// Water column start x (m) and depth (m).
const COLUMN_X: f64 = 1.992;
const COLUMN_DEPTH: f64 = 0.55;
/// Box: low corner and size (m).
const BOX_LO: [f64; 3] = [0.6635, 0.2985, 0.0];
const BOX_SIZE: [f64; 3] = [0.161, 0.403, 0.161];
/// Sensor P1 and gauges H2, H4 (m).
const P1: [f64; 3] = [0.8245, 0.471, 0.021];
const H2_X: f64 = 0.992;
const H4_X: f64 = 2.638;
const GAUGE_Y: f64 = 0.5;

/// Reads a tab/space-separated table with `#` comment lines: rows of numbers.
fn read_table(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .filter_map(|v| v.parse().ok())
                .collect()
        })
        .collect()
}

/// The box as triangles (no bottom face), counter-clockwise seen from outside so that the
/// right-hand normals point into the fluid.
fn box_mesh() -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let lo = DVec3::from(BOX_LO);
    let s = DVec3::from(BOX_SIZE);
    let v: Vec<DVec3> = (0..8)
        .map(|k| lo + s * DVec3::new((k & 1) as f64, ((k >> 1) & 1) as f64, (k >> 2) as f64))
        .collect();
    let quads: [[u32; 4]; 5] = [
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [4, 5, 7, 6], // +z
    ];
    let centre = lo + 0.5 * s;
    let mut tris = Vec::new();
    for q in quads {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            let n = (b - a).cross(c - a);
            // Orient outwards whatever the listing above says.
            if n.dot((a + b + c) / 3.0 - centre) < 0.0 {
                tris.push([t[0], t[2], t[1]]);
            } else {
                tris.push(t);
            }
        }
    }
    (v, tris)
}

/// Linear interpolation of a sampled series `(t, value)` (sorted by t) at `t`.
fn interp(series: &[(f64, f64)], t: f64) -> f64 {
    let k = series
        .partition_point(|s| s.0 < t)
        .clamp(1, series.len() - 1);
    let (a, b) = (series[k - 1], series[k]);
    a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0).max(1e-300)
}

/// RMS difference of the simulated series against the experiment `(t, value)` for t <= t_end.
fn rms(sim: &[(f64, f64)], exp: &[(f64, f64)], t_end: f64) -> f64 {
    let d: Vec<f64> = exp
        .iter()
        .filter(|e| e.0 <= t_end && e.0 >= sim[0].0)
        .map(|e| interp(sim, e.0) - e.1)
        .collect();
    (d.iter().map(|x| x * x).sum::<f64>() / d.len().max(1) as f64).sqrt()
}

/// First time a series exceeds `threshold` (linear crossing), or the end time if never.
fn arrival(series: &[(f64, f64)], threshold: f64, t_end: f64) -> f64 {
    for w in series.windows(2) {
        if w[0].0 > t_end {
            break;
        }
        if w[1].1 > threshold && w[0].1 <= threshold {
            return w[0].0 + (threshold - w[0].1) * (w[1].0 - w[0].0) / (w[1].1 - w[0].1);
        }
    }
    t_end
}

/// Largest value and its time over t <= t_end.
fn peak(series: &[(f64, f64)], t_end: f64) -> (f64, f64) {
    series
        .iter()
        .filter(|s| s.0 <= t_end)
        .fold((f64::NEG_INFINITY, 0.0), |m, s| {
            if s.1 > m.0 { (s.1, s.0) } else { m }
        })
}

impl RegressionCase for SphSpheric2 {
    fn name(&self) -> &'static str {
        "sph_spheric2"
    }

    fn description(&self) -> &'static str {
        "SPHERIC test 2 (Kleefsman 2005 dam break with a box): H2, H4, P1 vs experiment over 0-1 s"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        run_spheric2(ctx, ctx.load_params(self.name())?)
    }
}

/// Runs the case with the parameters `p` and returns its observables.
pub(crate) fn run_spheric2(ctx: &CaseContext, p: Params) -> Result<Vec<Observable>, String> {
    let read = |f: &str| {
        std::fs::read_to_string(ctx.data_file(&format!("references/spheric_test2/{f}")))
            .map_err(|e| format!("spheric_test2/{f}: {e}"))
    };
    let levels = read_table(&read("water_level.dat")?);
    let pressures = read_table(&read("pressure.dat")?);
    let col = |rows: &[Vec<f64>], k: usize| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.len() > k)
            .map(|r| (r[0], r[k]))
            .collect()
    };
    let (exp_h2, exp_h4, exp_p1) = (col(&levels, 2), col(&levels, 4), col(&pressures, 1));
    if exp_h2.is_empty() || exp_p1.is_empty() {
        return Err("spheric_test2: empty experimental tables".into());
    }
    let (dx, t_end) = if ctx.quick {
        (p.quick_spacing, p.quick_end_time)
    } else {
        (p.spacing, p.end_time)
    };
    let g = 9.81;
    let c0 = p.sound_factor * (2.0 * g * COLUMN_DEPTH).sqrt();
    let phase = FluidPhase::tait_water(c0, p.viscosity, p.alpha);
    let tank = DVec3::from(TANK);
    let domain = Domain {
        min: DVec3::splat(-0.2),
        max: tank + 0.2,
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, phase, domain);
    settings.gravity = DVec3::new(0.0, 0.0, -g);
    if let Some(h) = p.h_over_dx {
        let most = WALL_LAYERS as f64 / 2.0;
        if !(h > 0.0 && h <= most) {
            return Err(format!(
                "sph_spheric2: h_over_dx = {h} is outside (0, {most}]: the tank and box walls are \
                 {WALL_LAYERS} spacings thick and must hold the kernel support 2h; give a value \
                 in (0, {most}] or leave the field out"
            ));
        }
        settings.h_over_dx = h;
    }
    if let Some(c) = p.cfl {
        settings.cfl = c;
    }
    let mut solver = SphSolver::new(settings).map_err(|e| e.to_string())?;
    let model = WallModel::Adami {
        slip: Slip::FreeSlip,
    };
    let (bv, bt) = box_mesh();
    let mut walls = vec![
        WallSet::box_tank(DVec3::ZERO, tank, dx, WALL_LAYERS, false, [false; 3], model)
            .map_err(|e| e.to_string())?,
        WallSet::from_triangles(&bv, &bt, dx, WALL_LAYERS, model).map_err(|e| e.to_string())?,
    ];
    // Front-face (+x) particles of the box within the support of P1.
    let p1 = DVec3::from(P1);
    let kernel = WendlandC2::new(solver.smoothing_length());
    let probe: Vec<(usize, f64)> = (0..walls[1].len())
        .filter(|&k| walls[1].normal[k].x > 0.9)
        .map(|k| (k, kernel.value((walls[1].position[k] - p1).length())))
        .filter(|(_, w)| *w > 0.0)
        .collect();
    let probe_weight: f64 = probe.iter().map(|(_, w)| w).sum();
    if probe.is_empty() {
        return Err("spheric_test2: no box wall particle near P1".into());
    }
    // Water column on a lattice fitted to its extent (masses from the cell volume).
    let ext = DVec3::new(TANK[0] - COLUMN_X, TANK[1], COLUMN_DEPTH);
    let n: Vec<usize> = (0..3)
        .map(|a| ((ext[a] / dx).round() as usize).max(1))
        .collect();
    let cell = DVec3::new(
        ext.x / n[0] as f64,
        ext.y / n[1] as f64,
        ext.z / n[2] as f64,
    );
    let vol = cell.x * cell.y * cell.z;
    let mut fluid = Fluid::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let x = DVec3::new(COLUMN_X, 0.0, 0.0)
                    + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * cell;
                let rho = solver.hydrostatic_density(0, COLUMN_DEPTH - x.z);
                fluid.push(x, DVec3::ZERO, rho, rho * vol, 0);
            }
        }
    }
    let n0 = fluid.len();
    // Gauge lines.
    let h = solver.smoothing_length();
    let dz = 0.25 * dx;
    let nz = ((TANK[2] + 2.0 * h) / dz).ceil() as usize;
    let line = |x: f64| -> Vec<DVec3> {
        (0..nz)
            .map(|k| DVec3::new(x, GAUGE_Y, -2.0 * h + (k as f64 + 0.5) * dz))
            .collect()
    };
    let mut points = line(H2_X);
    points.extend(line(H4_X));
    let (mut s_h2, mut s_h4, mut s_p1) = (Vec::new(), Vec::new(), Vec::new());
    let mut sample = |solver: &mut SphSolver, fluid: &Fluid, walls: &[WallSet]| {
        let f = solver.interpolate(fluid, &points);
        let h2: f64 = f[..nz].iter().map(|s| s.fraction).sum::<f64>() * dz;
        let h4: f64 = f[nz..].iter().map(|s| s.fraction).sum::<f64>() * dz;
        let pw: f64 = probe
            .iter()
            .map(|(k, w)| walls[1].pressure[*k] * w)
            .sum::<f64>()
            / probe_weight;
        s_h2.push((fluid.time, h2));
        s_h4.push((fluid.time, h4));
        s_p1.push((fluid.time, pw));
    };
    sample(&mut solver, &fluid, &walls);
    let mut steps = 0usize;
    let mut next = p.sample_interval;
    while fluid.time < t_end - 1e-12 {
        if steps.is_multiple_of(64) {
            let order = solver.locality_order(&fluid);
            fluid.permute(&order);
        }
        // Only the end time cuts a step: the probes read the first step end at or after each
        // sample time, at its own time (the errors interpolate the series at the experiment's
        // times), so the solver takes its own steps.
        let max_dt = (t_end - fluid.time).max(1e-9);
        solver
            .step_adaptive(&mut fluid, &mut walls, None, max_dt)
            .map_err(|e| e.to_string())?;
        steps += 1;
        if fluid.time >= next - 1e-12 {
            sample(&mut solver, &fluid, &walls);
            while next <= fluid.time + 1e-12 {
                next += p.sample_interval;
            }
        }
    }
    let (pk, pk_t) = peak(&s_p1, t_end);
    Ok(vec![
        Observable::new("h2_rms_error", rms(&s_h2, &exp_h2, t_end), "m"),
        Observable::new("h4_rms_error", rms(&s_h4, &exp_h4, t_end), "m"),
        Observable::new("p1_rms_error", rms(&s_p1, &exp_p1, t_end), "Pa"),
        Observable::new(
            "h2_arrival_time",
            arrival(&s_h2, p.level_threshold, t_end),
            "s",
        ),
        Observable::new(
            "p1_arrival_time",
            arrival(&s_p1, p.pressure_threshold, t_end),
            "s",
        ),
        Observable::new("p1_peak", pk, "Pa"),
        Observable::new("p1_peak_time", pk_t, "s"),
        Observable::new("h4_at_end", interp(&s_h4, t_end), "m"),
        Observable::new("particles_lost", (n0 - fluid.len()) as f64, "1"),
        Observable::new("fluid_particles", n0 as f64, "1"),
        Observable::new("steps", steps as f64, "1"),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed parameter file gives no `h_over_dx`: it must mean grit-sph's default 1.5,
    /// the h/dx the references of `data/cases/sph_spheric2.reference.ron` were blessed at; its
    /// CFL coefficient is the one they were measured at.
    #[test]
    fn committed_params_keep_h_over_dx_1_5() {
        let ctx = CaseContext::workspace(true);
        let p: Params = ctx.load_params("sph_spheric2").expect("params");
        let domain = Domain {
            min: DVec3::ZERO,
            max: DVec3::ONE,
            periodic: [false; 3],
        };
        let phase = FluidPhase::tait_water(30.0, 1e-3, 0.02);
        let default = SphSettings::new(p.spacing, phase, domain).h_over_dx;
        assert_eq!(p.h_over_dx, None);
        assert_eq!(default, 1.5);
        // The CFL coefficient the references were measured at (session 9 study: 0.6 and 0.8
        // go unstable before 1 s, so 0.4 keeps a 1.5x margin).
        assert_eq!(p.cfl, Some(0.4));
    }

    /// An h/dx whose support 2h reaches past the 3 wall layers is refused with the value named,
    /// before any stepping.
    #[test]
    fn refuses_h_over_dx_beyond_the_wall_layers() {
        let ctx = CaseContext::workspace(true);
        for bad in [1.6, 0.0, -1.0, f64::NAN] {
            let mut p: Params = ctx.load_params("sph_spheric2").expect("params");
            p.h_over_dx = Some(bad);
            let e = run_spheric2(&ctx, p).expect_err("must refuse");
            assert!(e.contains("h_over_dx"), "{e}");
        }
    }
}
