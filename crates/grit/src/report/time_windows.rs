//! A run cut into fixed time windows: per window the time-weighted mean fluid force on a body,
//! the impacts on it (count, distinct grains, mean speed and mean normal speed) and the volume
//! each wear model removed. It answers whether a run is long enough: is the force still rising,
//! and is the wear rate steady or does it grow as grains gather on the body?

use std::collections::BTreeSet;

use glam::DVec3;
use grit_wear::Impact;

/// One window's sums.
#[derive(Debug, Clone, Default, PartialEq)]
struct Window {
    /// Sum of F dt [N s].
    force_dt: DVec3,
    /// Sum of dt [s].
    dt: f64,
    /// Impacts (simulated, not weighted).
    impacts: u64,
    /// Sum of |v| over the impacts [m/s].
    speed: f64,
    /// Sum of |v . n| over the impacts [m/s].
    normal_speed: f64,
    /// Grains that hit in this window (ids).
    grains: BTreeSet<u64>,
    /// Removed volume per model when the window opened [m^3].
    volume_at_start: Vec<f64>,
}

/// A run's windows, filled step by step.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeWindows {
    width: f64,
    windows: Vec<Window>,
}

/// One window's results.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowRow {
    /// Window start [s].
    pub start: f64,
    /// Window end [s].
    pub end: f64,
    /// Time-weighted mean fluid force on the body [N].
    pub force: DVec3,
    /// Impacts on the body.
    pub impacts: u64,
    /// Distinct grains among them.
    pub grains: u64,
    /// Mean impact speed [m/s] (0 without impacts).
    pub mean_speed: f64,
    /// Mean impact normal speed [m/s] (0 without impacts).
    pub mean_normal_speed: f64,
    /// Volume removed in the window per model [m^3].
    pub volume: Vec<f64>,
}

impl TimeWindows {
    /// Windows of `width` [s]; `None` unless the width is positive and finite.
    pub fn new(width: f64) -> Option<TimeWindows> {
        (width.is_finite() && width > 0.0).then_some(TimeWindows {
            width,
            windows: Vec::new(),
        })
    }

    /// Books one step ending at `time` [s] of length `dt` [s] with the fluid `force` [N] on the
    /// body and the step's `impacts` on it; `volumes` gives the removed volume per model so far
    /// [m^3] and is called only when the step opens a window (before this step's wear).
    pub fn observe<'a>(
        &mut self,
        time: f64,
        dt: f64,
        force: DVec3,
        impacts: impl IntoIterator<Item = &'a Impact>,
        volumes: impl FnOnce() -> Vec<f64>,
    ) {
        let k = ((time - 0.5 * dt) / self.width).max(0.0) as usize;
        if self.windows.len() <= k {
            let v = volumes();
            self.windows.resize_with(k + 1, || Window {
                volume_at_start: v.clone(),
                ..Window::default()
            });
        }
        let w = &mut self.windows[k];
        w.force_dt += force * dt;
        w.dt += dt;
        for imp in impacts {
            w.impacts += 1;
            w.speed += imp.velocity.length();
            w.normal_speed += imp.velocity.dot(imp.normal).abs();
            w.grains.insert(imp.grain);
        }
    }

    /// The rows, with `final_volumes` [m^3] (removed volume per model at the end of the run)
    /// closing the last window.
    pub fn rows(&self, final_volumes: &[f64]) -> Vec<WindowRow> {
        let n = self.windows.len();
        (0..n)
            .map(|k| {
                let w = &self.windows[k];
                let next = if k + 1 < n {
                    &self.windows[k + 1].volume_at_start[..]
                } else {
                    final_volumes
                };
                let per = |s: f64| {
                    if w.impacts > 0 {
                        s / w.impacts as f64
                    } else {
                        0.0
                    }
                };
                WindowRow {
                    start: k as f64 * self.width,
                    end: (k + 1) as f64 * self.width,
                    force: if w.dt > 0.0 {
                        w.force_dt / w.dt
                    } else {
                        DVec3::ZERO
                    },
                    impacts: w.impacts,
                    grains: w.grains.len() as u64,
                    mean_speed: per(w.speed),
                    mean_normal_speed: per(w.normal_speed),
                    volume: next
                        .iter()
                        .zip(&w.volume_at_start)
                        .map(|(b, a)| b - a)
                        .collect(),
                }
            })
            .collect()
    }
}

/// The rows as CSV, one volume column per model `label`.
pub fn windows_csv(rows: &[WindowRow], labels: &[String]) -> String {
    let mut csv = String::from(
        "t_start_ms,t_end_ms,force_x_N,force_y_N,force_z_N,impacts,grains_hitting,mean_speed_m_s,mean_normal_speed_m_s",
    );
    for l in labels {
        csv += &format!(",volume_{l}_m3");
    }
    csv.push('\n');
    for r in rows {
        csv += &format!(
            "{},{},{},{},{},{},{},{},{}",
            r.start * 1e3,
            r.end * 1e3,
            r.force.x,
            r.force.y,
            r.force.z,
            r.impacts,
            r.grains,
            r.mean_speed,
            r.mean_normal_speed
        );
        for v in &r.volume {
            csv += &format!(",{v}");
        }
        csv.push('\n');
    }
    csv
}

#[cfg(test)]
mod tests {
    use super::*;

    fn impact(grain: u64, velocity: DVec3) -> Impact {
        Impact {
            triangle: 0,
            grain,
            substep: 0,
            time: 0.0,
            velocity,
            normal: DVec3::Z,
            mass: 1e-9,
            radius: 1e-4,
            density: 2650.0,
            roundness: 1.0,
            weight: 1.0,
        }
    }

    /// Two windows of 1 ms with steps of 0.25 ms: the force is the time-weighted mean, the
    /// volumes are the differences of the totals at the window starts and the end, the speeds
    /// are means over the window's impacts, a grain hitting twice counts once.
    #[test]
    fn windows_sum_what_they_should() {
        let mut tw = TimeWindows::new(1e-3).unwrap();
        let mut total = 0.0;
        for s in 1..=8 {
            let t = s as f64 * 0.25e-3;
            let f = DVec3::new(s as f64, 0.0, 0.0);
            let hits = if s <= 4 {
                vec![impact(7, DVec3::new(3.0, 0.0, -4.0))]
            } else {
                vec![]
            };
            tw.observe(t, 0.25e-3, f, &hits, || vec![total, 2.0 * total]);
            total += 1e-12;
        }
        let rows = tw.rows(&[total, 2.0 * total]);
        assert_eq!(rows.len(), 2);
        assert!((rows[0].force.x - 2.5).abs() < 1e-12);
        assert!((rows[1].force.x - 6.5).abs() < 1e-12);
        assert_eq!((rows[0].impacts, rows[0].grains), (4, 1));
        assert_eq!((rows[1].impacts, rows[1].grains), (0, 0));
        assert!((rows[0].mean_speed - 5.0).abs() < 1e-12);
        assert!((rows[0].mean_normal_speed - 4.0).abs() < 1e-12);
        assert_eq!(rows[1].mean_speed, 0.0);
        for r in &rows {
            assert!((r.volume[0] - 4e-12).abs() < 1e-24, "{:?}", r.volume);
            assert!((r.volume[1] - 8e-12).abs() < 1e-24);
        }
        let csv = windows_csv(&rows, &["finnie".into(), "bitter".into()]);
        assert!(csv.starts_with("t_start_ms,"));
        assert!(csv.lines().next().unwrap().ends_with("volume_bitter_m3"));
        assert_eq!(csv.lines().count(), 3);
        assert!(TimeWindows::new(0.0).is_none());
    }
}
