//! Speed against error over a resolution ladder (`cargo xtask bench pelton`): one
//! [`ResolutionRow`] per resolution of the same physical scene; the change of each observable
//! from one resolution to the next finer one is the discretisation-error estimate of the coarser
//! one (a grid-convergence study in the sense of Roache, 1994, J. Fluids Eng. 116:405, without
//! the Richardson extrapolation, which needs the observed order).
//!
//! [`resolution_markdown`] gives the speed table and the observable table, [`resolution_svg`]
//! the plot: particle-steps per CPU second against particle count, and each observable divided
//! by its value at the finest resolution against the fluid spacing.

use std::fmt::Write as _;
use std::path::Path;

use plotters::prelude::*;

use super::ReportError;
use super::svg::draw_error;

/// One resolution of a benchmark run.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolutionRow {
    /// Label (`coarse`, `default`, `fine`).
    pub label: String,
    /// Scene file stem it ran.
    pub scene: String,
    /// Fluid particle spacing [m].
    pub spacing: f64,
    /// Triangles of the worn body.
    pub triangles: usize,
    /// Largest number of particles (fluid + grains) present at once.
    pub particles: u64,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time [s].
    pub end_time: f64,
    /// Wall-clock time of the time loop [s].
    pub wall_s: f64,
    /// Process CPU time (user + system, all threads) of the time loop [s].
    pub cpu_s: f64,
    /// Sum over the steps of the particles present [particle-steps].
    pub particle_steps: f64,
    /// One-minute load average of the machine when the run ended [-].
    pub load: f64,
    /// Mean fluid force on the body along the jet over the second half of the run [N].
    pub force_x: f64,
    /// The jet's emitted flow over its nominal flow rho (pi d^2 / 4) V [-] (grit-couple
    /// `JetEmitter::flow_fraction`): 1 to round-off since the ring packing tiles the nozzle
    /// (before session 6 it was a resolution-dependent 0.57-1.0), kept in the table so a row
    /// shows the flow it ran with; the force is also given per unit of it; 1 without a jet.
    pub jet_flow: f64,
    /// Removed volume per model [m^3], as (label, volume).
    pub wear: Vec<(String, f64)>,
    /// Simulated impacts on the body.
    pub impacts: u64,
    /// Share of the jet's grains that hit the body [-].
    pub hit_share: f64,
    /// Particle sightings inside the body or behind its back wall (must be 0).
    pub through_body: u64,
}

impl ResolutionRow {
    /// Particle-steps per wall-clock second.
    pub fn rate_wall(&self) -> f64 {
        self.particle_steps / self.wall_s
    }

    /// Particle-steps per CPU second (all threads together).
    pub fn rate_cpu(&self) -> f64 {
        self.particle_steps / self.cpu_s
    }

    /// The observables compared between resolutions, as (name, unit, value).
    /// After the raw force, wear and impacts: `jet_flow`, which shows that the rows ran the
    /// same jet (1 at every spacing since session 6; the session-5 column `force_x_per_flow`
    /// is gone with the flow difference it corrected, docs/VALIDATION.md).
    pub fn observables(&self) -> Vec<(String, &'static str, f64)> {
        let mut v = vec![("force_x".to_string(), "N", self.force_x)];
        v.extend(
            self.wear
                .iter()
                .map(|(l, w)| (format!("wear_{l}"), "m^3", *w)),
        );
        v.push(("impacts".into(), "1", self.impacts as f64));
        v.push(("hit_share".into(), "1", self.hit_share));
        v.push(("jet_flow".into(), "1", self.jet_flow));
        v
    }
}

/// Relative change (b - a) / |b| of every observable of `a` against the next finer row `b`
/// (NaN where `b`'s value is 0 or the observable is missing in `b`).
pub fn relative_changes(a: &ResolutionRow, b: &ResolutionRow) -> Vec<(String, f64)> {
    let fine = b.observables();
    a.observables()
        .into_iter()
        .map(|(name, _, va)| {
            let vb = fine
                .iter()
                .find(|(n, _, _)| *n == name)
                .map_or(f64::NAN, |o| o.2);
            let d = if vb != 0.0 {
                (vb - va) / vb.abs()
            } else {
                f64::NAN
            };
            (name, d)
        })
        .collect()
}

/// The speed table and the observable table (rows ordered coarse to fine); each observable
/// cell of a row that has a finer neighbour shows, in brackets, the change to it.
pub fn resolution_markdown(rows: &[ResolutionRow]) -> String {
    let mut s = String::new();
    s.push_str("| resolution | scene | spacing [mm] | triangles | particles (peak) | steps | simulated [ms] | wall [s] | CPU [s] | particle-steps / wall s | particle-steps / CPU s | load (1 min) | through body |\n");
    s.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {} | {} | {} | {:.2} | {:.1} | {:.1} | {:.3e} | {:.3e} | {:.2} | {} |",
            r.label,
            r.scene,
            r.spacing * 1e3,
            r.triangles,
            r.particles,
            r.steps,
            r.end_time * 1e3,
            r.wall_s,
            r.cpu_s,
            r.rate_wall(),
            r.rate_cpu(),
            r.load,
            r.through_body
        );
    }
    let Some(first) = rows.first() else {
        return s;
    };
    let names = first.observables();
    s.push_str("\n| resolution |");
    for (n, u, _) in &names {
        let _ = write!(s, " {n} [{u}] |");
    }
    s.push_str("\n|---|");
    for _ in &names {
        s.push_str("---:|");
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        let changes = rows.get(i + 1).map(|b| relative_changes(r, b));
        let _ = write!(s, "| {} |", r.label);
        for (k, (_, _, v)) in r.observables().iter().enumerate() {
            match changes.as_ref().and_then(|c| c.get(k)) {
                Some((_, d)) => {
                    let _ = write!(s, " {v:.4e} ({:+.1} %) |", 100.0 * d);
                }
                None => {
                    let _ = write!(s, " {v:.4e} |");
                }
            }
        }
        s.push('\n');
    }
    s.push_str(
        "\n(x %): change from this resolution to the next finer one, (finer - this) / |finer|: \
         the error estimate of this resolution.\n",
    );
    s
}

/// Renders the plot (SVG text): left, particle-steps per CPU second against peak particle
/// count; right, every observable over its value at the finest resolution against the spacing.
pub fn resolution_svg(title: &str, rows: &[ResolutionRow]) -> Result<String, ReportError> {
    let mut text = String::new();
    let file = Path::new("resolution");
    let err = draw_error(file);
    if rows.is_empty() {
        return Err(ReportError::BadValue {
            field: "rows".into(),
            value: 0.0,
            allowed: "at least one resolution",
        });
    }
    {
        let root = SVGBackend::with_string(&mut text, (1100, 450)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let (left, right) = root.split_horizontally(500);
        let p_min = rows
            .iter()
            .map(|r| r.particles as f64)
            .fold(f64::INFINITY, f64::min);
        let p_max = rows.iter().map(|r| r.particles as f64).fold(0.0, f64::max);
        let r_max = rows
            .iter()
            .flat_map(|r| [r.rate_cpu(), r.rate_wall()])
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let mut chart = ChartBuilder::on(&left)
            .caption(format!("{title}: speed"), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(75)
            .build_cartesian_2d(
                ((p_min / 1.5).max(1.0)..p_max * 1.5).log_scale(),
                0.0..(r_max * 1.2).max(1.0),
            )
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc("particles (peak)")
            .y_desc("particle-steps per second")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.1e}"))
            .draw()
            .map_err(&err)?;
        type Rate = fn(&ResolutionRow) -> f64;
        let rates: [(&str, Rate, RGBColor); 2] = [
            ("per CPU second", ResolutionRow::rate_cpu, BLUE),
            ("per wall second", ResolutionRow::rate_wall, RED),
        ];
        for (name, rate, colour) in rates {
            let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.particles as f64, rate(r))).collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(&err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(&err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(&err)?;

        let finest = rows
            .last()
            .map(ResolutionRow::observables)
            .unwrap_or_default();
        let series: Vec<(String, Vec<(f64, f64)>)> = finest
            .iter()
            .enumerate()
            .map(|(k, (name, _, vf))| {
                let pts = rows
                    .iter()
                    .filter_map(|r| {
                        let v = r.observables().get(k)?.2;
                        let q = v / vf;
                        q.is_finite().then_some((r.spacing * 1e3, q))
                    })
                    .collect();
                (name.clone(), pts)
            })
            .collect();
        let (q_lo, q_hi) = series
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.1))
            .fold((1.0f64, 1.0f64), |(lo, hi), q| (lo.min(q), hi.max(q)));
        let s_min = rows
            .iter()
            .map(|r| r.spacing * 1e3)
            .fold(f64::INFINITY, f64::min);
        let s_max = rows.iter().map(|r| r.spacing * 1e3).fold(0.0, f64::max);
        let pad = 0.1 * (q_hi - q_lo).max(0.1);
        let mut chart = ChartBuilder::on(&right)
            .caption(format!("{title}: observables / finest"), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((s_min * 0.8)..(s_max * 1.1), (q_lo - pad)..(q_hi + pad))
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc("fluid spacing [mm]")
            .y_desc("value / value at finest")
            .x_label_formatter(&|x| format!("{x:.2}"))
            .y_label_formatter(&|y| format!("{y:.2}"))
            .draw()
            .map_err(&err)?;
        for (k, (name, pts)) in series.into_iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(&err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(&err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(&err)?;
        root.present().map_err(&err)?;
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(label: &str, spacing: f64, force: f64, wear: f64) -> ResolutionRow {
        ResolutionRow {
            label: label.into(),
            scene: label.into(),
            spacing,
            triangles: 100,
            particles: (1e-6 / spacing.powi(3)) as u64,
            steps: 10,
            end_time: 1e-3,
            wall_s: 2.0,
            cpu_s: 4.0,
            particle_steps: 8.0e4,
            load: 1.0,
            force_x: force,
            jet_flow: 1.0,
            wear: vec![("finnie".into(), wear)],
            impacts: 100,
            hit_share: 0.5,
            through_body: 0,
        }
    }

    #[test]
    fn changes_are_relative_to_the_finer_row() {
        let a = row("coarse", 1.5e-3, 40.0, 1.0e-12);
        let b = row("fine", 1.0e-3, 50.0, 2.0e-12);
        let c = relative_changes(&a, &b);
        assert_eq!(c[0].0, "force_x");
        assert!((c[0].1 - 0.2).abs() < 1e-12);
        assert!((c[1].1 - 0.5).abs() < 1e-12);
        assert_eq!(c[2].1, 0.0);
        assert!((a.rate_cpu() - 2.0e4).abs() < 1e-9);
        assert!((a.rate_wall() - 4.0e4).abs() < 1e-9);
    }

    /// Two resolutions whose jets carry 0.8 and 1.0 of the nominal flow: the table shows the
    /// flow difference beside the force's, and divides nothing by it.
    #[test]
    fn jet_flow_difference_is_shown_not_divided_out() {
        let mut a = row("coarse", 1.5e-3, 40.0, 1.0e-12);
        a.jet_flow = 0.8;
        let b = row("fine", 1.0e-3, 50.0, 1.25e-12);
        let c = relative_changes(&a, &b);
        let get = |n: &str| c.iter().find(|(k, _)| k == n).unwrap().1;
        assert!((get("force_x") - 0.2).abs() < 1e-12);
        assert!((get("wear_finnie") - 0.2).abs() < 1e-12);
        assert!((get("jet_flow") - 0.2).abs() < 1e-12);
        assert!(c.iter().all(|(k, _)| !k.ends_with("_per_flow")));
    }

    #[test]
    fn markdown_and_svg_carry_every_row() {
        let rows = [
            row("coarse", 1.5e-3, 40.0, 1.0e-12),
            row("fine", 1.0e-3, 50.0, 2.0e-12),
        ];
        let md = resolution_markdown(&rows);
        assert!(md.contains("| coarse |") && md.contains("| fine |"));
        assert!(md.contains("(+20.0 %)"), "{md}");
        let svg = resolution_svg("t", &rows).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("observables / finest"));
        assert!(resolution_svg("t", &[]).is_err());
    }
}
