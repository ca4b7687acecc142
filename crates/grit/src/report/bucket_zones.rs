//! Where on a Pelton bucket the wear sits: the share of each model's removed volume in the zones
//! an engineer names (the splitter tip, the cut-out, the splitter ridge), measured in the
//! bucket's body frame (grit-mesh's procedural bucket: rim plane x = 0, splitter ridge in z = 0,
//! cut-out at +y; [`grit_mesh::bucket`]).
//!
//! Zones (triangle centroids c, jet diameter d0, zone distance d):
//! - splitter tip: |c - S| <= d with S = (0, tip_y(0), 0), the end of the splitter ridge at the
//!   bottom of the cut-out;
//! - cut-out: the lips of the notch, |z| <= c_w/2 + d and y >= tip_y(0) - d (c_w the cut-out
//!   width); it contains the splitter tip;
//! - splitter ridge: |z| <= d over the whole length (it contains the splitter tip too).
//!
//! On a rotating runner the bucket enters the jet tip first, which is why field wear of Pelton
//! buckets is reported at the splitter tip and the cut-out lips (review of silt erosion in
//! hydro turbines: Padhy & Saini, 2008, Renew. Sust. Energy Rev. 12:1974); on a stationary
//! bucket with the jet on the splitter's middle it sits on the ridge and in the cups.

use std::fmt::Write as _;

use glam::DVec3;
use grit_mesh::bucket::BucketParams;

/// The wear share of one model in each zone.
#[derive(Clone, Debug, PartialEq)]
pub struct ZoneShares {
    /// Model label.
    pub label: String,
    /// Total removed volume [m^3].
    pub total: f64,
    /// Share within d of the splitter tip [-].
    pub splitter_tip: f64,
    /// Share on the cut-out lips [-].
    pub cutout: f64,
    /// Share on the splitter ridge [-].
    pub splitter_ridge: f64,
}

/// Zone membership of a body-frame point `c` [m]: (splitter tip, cut-out, splitter ridge).
pub fn zones_of(c: DVec3, b: &BucketParams, d: f64) -> (bool, bool, bool) {
    let tip = DVec3::new(0.0, b.tip_y(0.0), 0.0);
    (
        (c - tip).length() <= d,
        c.z.abs() <= 0.5 * b.cutout_width() + d && c.y >= b.tip_y(0.0) - d,
        c.z.abs() <= d,
    )
}

/// Shares of every model's volume in the zones, from body-frame triangle centroids [m] and the
/// per-triangle volumes [m^3] of each (label, volume) model; `d` the zone distance [m]. A model
/// with no wear gets NaN shares.
pub fn zone_shares(
    centroids: &[DVec3],
    models: &[(String, Vec<f64>)],
    b: &BucketParams,
    d: f64,
) -> Vec<ZoneShares> {
    let zones: Vec<(bool, bool, bool)> = centroids.iter().map(|c| zones_of(*c, b, d)).collect();
    models
        .iter()
        .map(|(label, v)| {
            let total: f64 = v.iter().sum();
            let share = |pick: fn(&(bool, bool, bool)) -> bool| {
                let s: f64 = v
                    .iter()
                    .zip(&zones)
                    .filter(|(_, z)| pick(z))
                    .map(|(x, _)| x)
                    .sum();
                if total > 0.0 { s / total } else { f64::NAN }
            };
            ZoneShares {
                label: label.clone(),
                total,
                splitter_tip: share(|z| z.0),
                cutout: share(|z| z.1),
                splitter_ridge: share(|z| z.2),
            }
        })
        .collect()
}

/// Markdown table of the zone shares of several cases, as (case, shares).
pub fn zones_markdown(d: f64, cases: &[(String, Vec<ZoneShares>)]) -> String {
    let mut s = format!(
        "Share of each model's removed volume by zone (body frame; zone distance d = {:.1} mm; the \
         cut-out and the ridge contain the tip):\n\n| case | model | total [m^3] | splitter tip | cut-out | splitter ridge |\n|---|---|---:|---:|---:|---:|\n",
        d * 1e3
    );
    for (case, rows) in cases {
        for r in rows {
            let _ = writeln!(
                s,
                "| {case} | {} | {:.3e} | {:.1} % | {:.1} % | {:.1} % |",
                r.label,
                r.total,
                100.0 * r.splitter_tip,
                100.0 * r.cutout,
                100.0 * r.splitter_ridge
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zones_follow_the_bucket_geometry() {
        let b = BucketParams::default();
        let d = 2e-3;
        let tip_y = b.tip_y(0.0);
        // The splitter tip itself is in all three zones.
        assert_eq!(
            zones_of(DVec3::new(0.0, tip_y, 0.0), &b, d),
            (true, true, true)
        );
        // The ridge's middle: ridge only.
        assert_eq!(
            zones_of(DVec3::new(0.0, 0.0, 0.0), &b, d),
            (false, false, true)
        );
        // A cut-out lip at the notch's side: cut-out only.
        let z = 0.5 * b.cutout_width();
        assert_eq!(
            zones_of(DVec3::new(0.0, b.tip_y(z), z), &b, d),
            (false, true, false)
        );
        // A cup bottom: none.
        assert_eq!(
            zones_of(DVec3::new(b.depth(), 0.0, 0.25 * b.width()), &b, d),
            (false, false, false)
        );
    }

    #[test]
    fn shares_sum_the_volumes_of_each_zone() {
        let b = BucketParams::default();
        let tip_y = b.tip_y(0.0);
        let c = vec![
            DVec3::new(0.0, tip_y, 0.0),
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(b.depth(), 0.0, 0.25 * b.width()),
        ];
        let m = vec![
            ("a".to_string(), vec![1.0, 1.0, 2.0]),
            ("none".to_string(), vec![0.0; 3]),
        ];
        let s = zone_shares(&c, &m, &b, 2e-3);
        assert!((s[0].splitter_tip - 0.25).abs() < 1e-12);
        assert!((s[0].cutout - 0.25).abs() < 1e-12);
        assert!((s[0].splitter_ridge - 0.5).abs() < 1e-12);
        assert!(s[1].cutout.is_nan());
        let md = zones_markdown(2e-3, &[("x".into(), s)]);
        assert!(
            md.contains("| x | a | 4.000e0 | 25.0 % | 25.0 % | 50.0 % |"),
            "{md}"
        );
    }
}
