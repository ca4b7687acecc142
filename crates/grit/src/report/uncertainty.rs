//! The statistical-uncertainty statement of a wear report: for the triangles that carry most of
//! each model's wear, how many impacts they rest on and how uncertain their values are.
//!
//! Per model the triangles are sorted by removed volume (largest first, ties by index) and the
//! smallest leading set holding [`WEAR_SHARE`] of the model's total is taken: the triangles "that
//! carry most of the wear". Over that set the statement gives the raw impact counts n_i (total,
//! smallest, median), the raw relative uncertainty 1/sqrt(n_i) of a single triangle (median;
//! impacts are Poisson events, so n impacts give a relative standard error of 1/sqrt(n)), the
//! relative uncertainty of the smoothed map there (median and largest; [`super::fields`]), and
//! how many of them the map hatches (smoothed uncertainty above the case's limit). Like the map's
//! estimate it ignores the spread of the per-impact volumes, so it is a lower bound.

use std::fmt::Write as _;

use super::{CaseData, MapFields};

/// Share of a model's removed volume the "most worn" triangle set holds [-].
pub const WEAR_SHARE: f64 = 0.5;

/// The uncertainty statement of one model.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelUncertainty {
    /// Model label.
    pub label: String,
    /// Triangles in the set carrying [`WEAR_SHARE`] of the model's wear.
    pub triangles: usize,
    /// Their share of the body's triangles that carry any wear of this model [-].
    pub share_of_worn: f64,
    /// Impacts on those triangles, summed.
    pub impacts_total: u64,
    /// The fewest impacts on one of them.
    pub impacts_min: u64,
    /// The median impacts per triangle of the set.
    pub impacts_median: f64,
    /// Median over the set of the single-triangle relative uncertainty 1/sqrt(n_i) [-].
    pub raw_uncertainty_median: f64,
    /// Median over the set of the smoothed map's relative uncertainty [-].
    pub smoothed_uncertainty_median: f64,
    /// Largest smoothed relative uncertainty over the set [-].
    pub smoothed_uncertainty_max: f64,
    /// Triangles of the set the map hatches (smoothed uncertainty above the limit).
    pub hatched: usize,
}

/// Median of a sorted, non-empty slice (NaN when empty).
fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => sorted[n / 2],
        _ => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// The statement for every model of `case` (`fields` from [`super::map_fields`] of the same
/// case). A model that removed nothing gives an empty set (zero triangles, NaN medians).
pub fn model_uncertainty(case: &CaseData, fields: &MapFields) -> Vec<ModelUncertainty> {
    case.models
        .iter()
        .map(|m| {
            let total: f64 = m.volume.iter().sum();
            let mut order: Vec<usize> =
                (0..m.volume.len()).filter(|&i| m.volume[i] > 0.0).collect();
            let worn = order.len();
            order.sort_by(|&a, &b| m.volume[b].total_cmp(&m.volume[a]).then(a.cmp(&b)));
            let mut set = Vec::new();
            let mut acc = 0.0;
            for i in order {
                if total <= 0.0 || acc >= WEAR_SHARE * total {
                    break;
                }
                acc += m.volume[i];
                set.push(i);
            }
            let n: Vec<u64> = set
                .iter()
                .map(|&i| case.impacts.get(i).copied().unwrap_or(0))
                .collect();
            let mut nf: Vec<f64> = n.iter().map(|&k| k as f64).collect();
            nf.sort_by(f64::total_cmp);
            let mut raw: Vec<f64> = nf
                .iter()
                .map(|&k| {
                    if k > 0.0 {
                        1.0 / k.sqrt()
                    } else {
                        f64::INFINITY
                    }
                })
                .collect();
            raw.sort_by(f64::total_cmp);
            let mut sm: Vec<f64> = set
                .iter()
                .map(|&i| {
                    fields
                        .relative_uncertainty
                        .get(i)
                        .copied()
                        .unwrap_or(f64::INFINITY)
                })
                .collect();
            sm.sort_by(f64::total_cmp);
            ModelUncertainty {
                label: m.label.clone(),
                triangles: set.len(),
                share_of_worn: if worn > 0 {
                    set.len() as f64 / worn as f64
                } else {
                    f64::NAN
                },
                impacts_total: n.iter().sum(),
                impacts_min: n.iter().copied().min().unwrap_or(0),
                impacts_median: median(&nf),
                raw_uncertainty_median: median(&raw),
                smoothed_uncertainty_median: median(&sm),
                smoothed_uncertainty_max: sm.last().copied().unwrap_or(f64::NAN),
                hatched: sm
                    .iter()
                    .filter(|&&u| u > case.max_relative_uncertainty)
                    .count(),
            }
        })
        .collect()
}

/// The statement as markdown: the smoothing length, the limit, and one table row per model.
pub fn uncertainty_markdown(case: &CaseData, rows: &[ModelUncertainty]) -> String {
    let mut s = format!(
        "Maps smoothed over L = {:.3e} m (Gaussian exp(-r^2/2L^2)); relative uncertainty of a value \
         resting on N impacts 1/sqrt(N) (Poisson), triangles above {:.0} % hatched. The triangles \
         carrying {:.0} % of each model's wear:\n\n",
        case.smoothing_length,
        100.0 * case.max_relative_uncertainty,
        100.0 * WEAR_SHARE
    );
    s.push_str("| model | triangles (of worn) | impacts on them | fewest / median per triangle | raw 1/sqrt(n), median | smoothed rel. unc., median / max | hatched |\n");
    s.push_str("|---|---:|---:|---|---:|---|---:|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} ({:.0} %) | {} | {} / {:.1} | {:.2} | {:.2} / {:.2} | {} |",
            r.label,
            r.triangles,
            100.0 * r.share_of_worn,
            r.impacts_total,
            r.impacts_min,
            r.impacts_median,
            r.raw_uncertainty_median,
            r.smoothed_uncertainty_median,
            r.smoothed_uncertainty_max,
            r.hatched
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{MeshData, ModelWear, map_fields};
    use glam::DVec3;

    /// A strip of `n` unit-ish triangles along x.
    fn strip(n: usize) -> MeshData {
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for i in 0..n {
            let x = i as f64 * 1e-3;
            let k = vertices.len() as u32;
            vertices.extend([
                DVec3::new(x, 0.0, 0.0),
                DVec3::new(x + 1e-3, 0.0, 0.0),
                DVec3::new(x, 1e-3, 0.0),
            ]);
            triangles.push([k, k + 1, k + 2]);
        }
        MeshData {
            vertices,
            triangles,
        }
    }

    #[test]
    fn the_set_holds_half_the_wear_and_counts_its_impacts() {
        let mesh = strip(4);
        // Volumes 4, 3, 2, 1 (total 10): the leading set for 50 % is {0, 1} (4 + 3 = 7 >= 5).
        let case = CaseData {
            case: "t".into(),
            angle_deg: 0.0,
            view_direction: DVec3::Z,
            view_up: DVec3::Y,
            mesh,
            wall_density: 7900.0,
            models: vec![
                ModelWear {
                    label: "a".into(),
                    volume: vec![4e-15, 3e-15, 2e-15, 1e-15],
                },
                ModelWear {
                    label: "none".into(),
                    volume: vec![0.0; 4],
                },
            ],
            impacts: vec![100, 4, 9, 1],
            smoothing_length: 0.0,
            max_relative_uncertainty: 0.3,
            series: vec![],
            histogram: None,
            body_force: DVec3::ZERO,
            grains_emitted: 0.0,
            grains_hit: 0.0,
        };
        let fields = map_fields(&case).unwrap();
        let u = model_uncertainty(&case, &fields);
        assert_eq!(u[0].triangles, 2);
        assert!((u[0].share_of_worn - 0.5).abs() < 1e-12);
        assert_eq!(u[0].impacts_total, 104);
        assert_eq!(u[0].impacts_min, 4);
        assert!((u[0].impacts_median - 52.0).abs() < 1e-12);
        // 1/sqrt(100) = 0.1 and 1/sqrt(4) = 0.5: median 0.3.
        assert!((u[0].raw_uncertainty_median - 0.3).abs() < 1e-12);
        // Unsmoothed (L = 0) the map's uncertainty is the raw one; 0.5 > 0.3 is hatched.
        assert!((u[0].smoothed_uncertainty_max - 0.5).abs() < 1e-12);
        assert_eq!(u[0].hatched, 1);
        assert_eq!(u[1].triangles, 0);
        assert!(u[1].impacts_median.is_nan());
        let md = uncertainty_markdown(&case, &u);
        assert!(
            md.contains("| a | 2 (50 %) | 104 | 4 / 52.0 | 0.30 | 0.30 / 0.50 | 1 |"),
            "{md}"
        );
    }
}
