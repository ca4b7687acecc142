//! A conical cup: the simplest "Pelton-like" deflector. A jet travelling along -z hits a flat
//! floor (a disc of radius `floor_radius` at the cup's centre), spreads radially and climbs a
//! conical wall that rises at `wall_angle` above the floor up to `rim_radius`, where it leaves.
//! The flow is turned by beta = 90 deg + wall_angle from the jet direction, so the steady force
//! on the fixed cup along the jet is F = rho Q V (1 - cos beta) (momentum balance on a control
//! volume around the cup, e.g. White, Fluid Mechanics, 7th ed., section 3.4, the vane/bucket
//! problems; a Pelton bucket has beta near 165-170 deg, a flat plate beta = 90 deg).
//!
//! The surface is open (no back); it is wound so the normals point into the cup (towards the
//! fluid), the convention of grit-sph's boundary particles (as for the open-top tank).

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Geometry of a conical cup opening towards +z [m, deg].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConeCup {
    /// Centre of the floor [m].
    pub centre: DVec3,
    /// Radius of the flat floor [m], > 0.
    pub floor_radius: f64,
    /// Radius of the rim [m], > floor_radius.
    pub rim_radius: f64,
    /// Angle of the conical wall above the floor [deg], in (0, 85]; the flow is turned by
    /// beta = 90 + wall_angle degrees.
    pub wall_angle: f64,
    /// Facets around the axis, in [8, 4096].
    #[serde(default = "default_segments")]
    pub segments: usize,
}

fn default_segments() -> usize {
    96
}

impl ConeCup {
    /// Every out-of-range field as `(field, value, allowed range)`.
    pub fn problems(&self) -> Vec<(&'static str, f64, &'static str)> {
        let mut p = Vec::new();
        if !self.centre.is_finite() {
            p.push(("centre", f64::NAN, "finite coordinates [m]"));
        }
        if !(self.floor_radius.is_finite() && self.floor_radius > 0.0) {
            p.push(("floor_radius", self.floor_radius, "> 0 [m]"));
        }
        if !(self.rim_radius.is_finite() && self.rim_radius > self.floor_radius) {
            p.push(("rim_radius", self.rim_radius, "> floor_radius [m]"));
        }
        if !(self.wall_angle > 0.0 && self.wall_angle <= 85.0) {
            p.push(("wall_angle", self.wall_angle, "in (0, 85] degrees"));
        }
        if !(8..=4096).contains(&self.segments) {
            p.push(("segments", self.segments as f64, "in [8, 4096]"));
        }
        p
    }

    /// Height of the rim above the floor [m].
    pub fn rim_height(&self) -> f64 {
        (self.rim_radius - self.floor_radius) * self.wall_angle.to_radians().tan()
    }

    /// The nominal turning angle beta = 90 + wall_angle [deg].
    pub fn nominal_turning_angle(&self) -> f64 {
        90.0 + self.wall_angle
    }

    /// Axis-aligned bounds [m].
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let r = self.rim_radius;
        (
            self.centre - DVec3::new(r, r, 0.0),
            self.centre + DVec3::new(r, r, self.rim_height()),
        )
    }

    /// The triangles: a fan of `segments` floor triangles and 2 x `segments` wall triangles,
    /// wound so the normals point into the cup.
    pub fn triangles(&self) -> Vec<[DVec3; 3]> {
        let n = self.segments;
        let c = self.centre;
        let ring = |r: f64, z: f64, k: usize| {
            let a = std::f64::consts::TAU * (k % n) as f64 / n as f64;
            c + DVec3::new(r * a.cos(), r * a.sin(), z)
        };
        let h = self.rim_height();
        let mut t = Vec::with_capacity(3 * n);
        for k in 0..n {
            // Counter-clockwise seen from +z: normal +z.
            t.push([
                c,
                ring(self.floor_radius, 0.0, k),
                ring(self.floor_radius, 0.0, k + 1),
            ]);
        }
        for k in 0..n {
            let (a0, a1) = (
                ring(self.floor_radius, 0.0, k),
                ring(self.floor_radius, 0.0, k + 1),
            );
            let (b0, b1) = (ring(self.rim_radius, h, k), ring(self.rim_radius, h, k + 1));
            // Normal points inwards-up: (b0 - a0) x (b1 - a0) has a -r and a +z component.
            t.push([a0, b1, a1]);
            t.push([a0, b0, b1]);
        }
        t
    }
}

/// Turning angle beta [deg] measured from a mesh: the angle between the jet direction
/// `jet_direction` and the surface's exit direction at the triangles farthest from the axis
/// through `centre` along `jet_direction` (the exit direction is the in-surface direction
/// pointing away from the axis; its axial component is averaged over those triangles by area). `None` for an empty mesh.
pub fn measured_turning_angle(
    triangles: &[[DVec3; 3]],
    centre: DVec3,
    jet_direction: DVec3,
) -> Option<f64> {
    let axis = jet_direction.try_normalize()?;
    let radial = |p: DVec3| {
        let d = p - centre;
        (d - axis * d.dot(axis)).length()
    };
    let centroid = |t: &[DVec3; 3]| (t[0] + t[1] + t[2]) / 3.0;
    let r_max = triangles
        .iter()
        .map(|t| radial(centroid(t)))
        .fold(f64::NEG_INFINITY, f64::max);
    if !r_max.is_finite() {
        return None;
    }
    // Triangles whose centroid lies in the outer 2 % of the radius: the rim band.
    let (mut sum_cos, mut sum_area) = (0.0, 0.0);
    for t in triangles
        .iter()
        .filter(|t| radial(centroid(t)) >= 0.98 * r_max)
    {
        let n2 = (t[1] - t[0]).cross(t[2] - t[0]);
        let area = 0.5 * n2.length();
        let Some(n) = n2.try_normalize() else {
            continue;
        };
        let d = centroid(t) - centre;
        let Some(r_hat) = (d - axis * d.dot(axis)).try_normalize() else {
            continue;
        };
        // The exit direction: the outward radial direction projected into the surface plane.
        let Some(exit) = (r_hat - n * r_hat.dot(n)).try_normalize() else {
            continue;
        };
        // Averaged as the axial component (the radial parts cancel around the rim).
        sum_cos += exit.dot(axis) * area;
        sum_area += area;
    }
    if !(sum_area > 0.0) {
        return None;
    }
    Some((sum_cos / sum_area).clamp(-1.0, 1.0).acos().to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cup(angle: f64) -> ConeCup {
        ConeCup {
            centre: DVec3::new(0.0, 0.0, -0.002),
            floor_radius: 0.008,
            rim_radius: 0.02,
            wall_angle: angle,
            segments: 64,
        }
    }

    #[test]
    fn normals_point_into_the_cup_and_beta_is_measured() {
        for angle in [20.0, 45.0, 60.0] {
            let c = cup(angle);
            let tris = c.triangles();
            assert_eq!(tris.len(), 3 * 64);
            let axis_point = c.centre + DVec3::new(0.0, 0.0, 0.5 * c.rim_height());
            for t in &tris {
                let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
                let centroid = (t[0] + t[1] + t[2]) / 3.0;
                // Normals face upwards and towards the axis (the fluid side).
                assert!(n.z > 0.0, "{n}");
                let to_axis = axis_point - centroid;
                assert!(n.dot(to_axis) > 0.0 || centroid.truncate().length() < 0.0081);
            }
            // Exact for the facets' planes: the cone's generator lies in each facet up to the
            // facet's half-angle, so the measured beta is within 0.1 deg of 90 + angle for 64
            // facets.
            let beta = measured_turning_angle(&tris, c.centre, DVec3::new(0.0, 0.0, -1.0)).unwrap();
            assert!(
                (beta - (90.0 + angle)).abs() < 0.1,
                "{beta} vs {}",
                90.0 + angle
            );
        }
    }

    #[test]
    fn problems_name_the_fields() {
        let mut c = cup(45.0);
        assert!(c.problems().is_empty());
        c.rim_radius = 0.001;
        c.wall_angle = 90.0;
        c.segments = 3;
        let fields: Vec<_> = c.problems().iter().map(|p| p.0).collect();
        assert_eq!(fields, ["rim_radius", "wall_angle", "segments"]);
        assert!(measured_turning_angle(&[], DVec3::ZERO, DVec3::Z).is_none());
    }
}
