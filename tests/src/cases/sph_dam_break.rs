//! Regression case `sph_dam_break`: collapse of a water column (Koshizuka & Oka 1996, Nucl.
//! Sci. Eng. 123:421; Martin & Moyce 1952, Phil. Trans. R. Soc. A 244:312): column L wide and
//! 2L high at the left wall of a tank 4L long, quasi-2-D (a periodic slab of a few kernel
//! supports along y), Adami walls. The surge front Z = x_front/L is compared with the
//! experiment (data/references/koshizuka_oka_1996_exp_front.csv) at its times
//! T = t sqrt(2g/L) <= 2.5: observable `front_mean_relative_error` (PySPH 1.0b2 reaches 0.095
//! on the 2-D case at dx = 0.03 against the same data).

use glam::DVec3;
use grit_sph::*;
use serde::Deserialize;

use crate::regress::{CaseContext, Observable, RegressionCase};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    /// Column width L, m.
    width: f64,
    /// Particles across L (full run).
    particles_across: usize,
    /// Particles across L (quick run).
    quick_particles_across: usize,
    /// Artificial viscosity alpha.
    alpha: f64,
    /// Sound speed factor over sqrt(2 g 2L) (the largest surge speed).
    sound_factor: f64,
    /// Last T* compared.
    t_star_end: f64,
    /// Front: particles with z below this many spacings count.
    front_height_spacings: f64,
}

/// The case (see the module documentation).
pub struct SphDamBreak;

fn read_curve(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .filter_map(|l| {
            let mut it = l.split(',');
            let a = it.next()?.trim().parse().ok()?;
            let b = it.next()?.trim().parse().ok()?;
            Some((a, b))
        })
        .collect()
}

impl RegressionCase for SphDamBreak {
    fn name(&self) -> &'static str {
        "sph_dam_break"
    }

    fn description(&self) -> &'static str {
        "dam-break surge front vs Koshizuka & Oka 1996 experiment, mean relative error over T* in [0, 2.5]"
    }

    fn run(&self, ctx: &CaseContext) -> Result<Vec<Observable>, String> {
        let p: Params = ctx.load_params(self.name())?;
        let exp_text =
            std::fs::read_to_string(ctx.data_file("references/koshizuka_oka_1996_exp_front.csv"))
                .map_err(|e| format!("koshizuka_oka_1996_exp_front.csv: {e}"))?;
        let exp: Vec<(f64, f64)> = read_curve(&exp_text)
            .into_iter()
            .filter(|(t, _)| *t <= p.t_star_end + 1e-9)
            .collect();
        let n = if ctx.quick {
            p.quick_particles_across
        } else {
            p.particles_across
        };
        let l = p.width;
        let dx = l / n as f64;
        let g = 9.81;
        let h_over_dx: f64 = 1.5;
        let ny = (6.0 * h_over_dx).ceil() as usize + 1;
        let ly = ny as f64 * dx;
        let tank = DVec3::new(4.0 * l, ly, 3.0 * l);
        let c0 = p.sound_factor * (2.0 * g * 2.0 * l).sqrt();
        let phase = FluidPhase::tait_water(c0, 1.0e-3, p.alpha);
        let domain = Domain {
            min: DVec3::new(-0.5 * l, 0.0, -0.5 * l),
            max: DVec3::new(4.5 * l, ly, 4.0 * l),
            periodic: [false, true, false],
        };
        let mut settings = SphSettings::new(dx, phase, domain);
        settings.h_over_dx = h_over_dx;
        settings.gravity = DVec3::new(0.0, 0.0, -g);
        let mut solver = SphSolver::new(settings).map_err(|e| e.to_string())?;
        let mut walls = vec![
            WallSet::box_tank(
                DVec3::ZERO,
                tank,
                dx,
                3,
                true,
                [false, true, false],
                WallModel::Adami {
                    slip: Slip::FreeSlip,
                },
            )
            .map_err(|e| e.to_string())?,
        ];
        let mut fluid = Fluid::new();
        let height = 2.0 * l;
        fluid.push_block(DVec3::ZERO, [n, ny, 2 * n], dx, 0, DVec3::ZERO, |x| {
            solver.hydrostatic_density(0, height - x.z)
        });
        let n0 = fluid.len();
        let t_scale = (l / (2.0 * g)).sqrt();
        let t_end = p.t_star_end * t_scale;
        let mut series = vec![(0.0, 1.0)];
        let mut steps = 0usize;
        while fluid.time < t_end {
            if steps.is_multiple_of(64) {
                let order = solver.locality_order(&fluid);
                fluid.permute(&order);
            }
            solver
                .step_adaptive(&mut fluid, &mut walls, None, 1.0)
                .map_err(|e| e.to_string())?;
            steps += 1;
            let front = fluid
                .position
                .iter()
                .filter(|x| x.z < p.front_height_spacings * dx)
                .map(|x| x.x + 0.5 * dx)
                .fold(0.0, f64::max);
            series.push((fluid.time / t_scale, front / l));
        }
        let interp = |t: f64| {
            let k = series
                .partition_point(|s| s.0 < t)
                .clamp(1, series.len() - 1);
            let (a, b) = (series[k - 1], series[k]);
            a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0).max(1e-300)
        };
        let errs: Vec<f64> = exp
            .iter()
            .map(|(t, z)| (interp(*t) - z).abs() / z)
            .collect();
        let mean = errs.iter().sum::<f64>() / errs.len().max(1) as f64;
        let last = interp(p.t_star_end.min(exp.last().map(|e| e.0).unwrap_or(0.0)));
        Ok(vec![
            Observable::new("front_mean_relative_error", mean, "1"),
            Observable::new("front_at_last_exp_point", last, "1"),
            Observable::new("particles_lost", (n0 - fluid.len()) as f64, "1"),
            Observable::new("steps", steps as f64, "1"),
        ])
    }
}
