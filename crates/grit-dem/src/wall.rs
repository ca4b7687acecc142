//! Walls a grain can hit: analytic planes (half-spaces or plates of finite thickness) and the
//! triangle meshes of `grit_mesh::Body`. A wall query returns the single closest surface point,
//! so a sphere over a shared mesh edge or vertex gets exactly one contact per body.

use crate::error::DemError;
use glam::DVec3;
use grit_mesh::Body;
use serde::{Deserialize, Serialize};

/// An analytic plane wall. With `thickness: None` it is a half-space: everything behind the
/// plane (opposite to `normal`) is solid. With `thickness: Some(t)` it is a plate occupying
/// `-t <= (x - point) . normal <= 0`, touchable from both sides.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneWall {
    /// A point on the (front) surface [m].
    pub point: DVec3,
    /// Outward normal of the front surface (towards the grains); normalised on use.
    pub normal: DVec3,
    /// Wall velocity [m/s] (rigid translation; the plane itself is not moved by the solver).
    #[serde(default)]
    pub velocity: DVec3,
    /// Material index into the solver's material list.
    pub material: u16,
    /// Plate thickness [m]; `None` for a half-space.
    #[serde(default)]
    pub thickness: Option<f64>,
}

impl PlaneWall {
    /// A fixed half-space wall through `point` with outward `normal`.
    pub fn half_space(point: DVec3, normal: DVec3, material: u16) -> Self {
        Self {
            point,
            normal,
            velocity: DVec3::ZERO,
            material,
            thickness: None,
        }
    }

    /// The six fixed half-space walls that hold grains inside the box `lo`..`hi` [m] (the
    /// corners of an axis-aligned box, `lo < hi` on every axis): floor, the `lo` sides, the
    /// `hi` sides, lid, in that order (their indices are the events' `body`).
    pub fn box_inside(lo: DVec3, hi: DVec3, material: u16) -> [PlaneWall; 6] {
        [
            (lo, DVec3::Z),
            (lo, DVec3::X),
            (lo, DVec3::Y),
            (hi, -DVec3::X),
            (hi, -DVec3::Y),
            (hi, -DVec3::Z),
        ]
        .map(|(p, n)| Self::half_space(p, n, material))
    }

    /// A fixed plate of `thickness` [m] whose front face passes through `point`.
    pub fn plate(point: DVec3, normal: DVec3, thickness: f64, material: u16) -> Self {
        Self {
            point,
            normal,
            velocity: DVec3::ZERO,
            material,
            thickness: Some(thickness),
        }
    }
}

/// A wall given to `DemSolver::step`; its index in the slice is the `body` of contact events.
#[derive(Debug, Clone, Copy)]
pub enum WallRef<'a> {
    /// An analytic plane.
    Plane(PlaneWall),
    /// A triangle-mesh body (its pose and velocity are read, never changed), with the material
    /// index of its surface.
    Mesh {
        /// The body.
        body: &'a Body,
        /// Material index into the solver's material list.
        material: u16,
    },
}

/// The closest surface point of a wall to a grain centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallHit {
    /// Closest surface point [m], world frame.
    pub point: DVec3,
    /// Unit normal from the wall towards the grain centre, world frame.
    pub normal: DVec3,
    /// Signed distance of the centre from the surface along `normal` [m]: negative when the
    /// centre has passed behind the surface of a solid (the overlap is then radius - distance).
    pub distance: f64,
    /// Triangle id for meshes, `None` for planes.
    pub triangle: Option<u32>,
    /// Wall velocity at `point` [m/s].
    pub velocity: DVec3,
}

impl WallRef<'_> {
    /// Material index of the wall surface.
    pub fn material(&self) -> u16 {
        match self {
            WallRef::Plane(p) => p.material,
            WallRef::Mesh { material, .. } => *material,
        }
    }

    /// Checks the wall's fields; `index` is named in the error.
    pub fn validate(&self, index: usize) -> Result<(), DemError> {
        if let WallRef::Plane(p) = self {
            let bad = |field, value| {
                Err(DemError::Wall {
                    index,
                    field,
                    value,
                })
            };
            if !p.point.is_finite() {
                return bad("point", p.point.length());
            }
            let l = p.normal.length();
            if !(l.is_finite() && l > 0.0) {
                return bad("normal", l);
            }
            if !p.velocity.is_finite() {
                return bad("velocity", p.velocity.length());
            }
            if let Some(t) = p.thickness
                && !(t.is_finite() && t >= 0.0)
            {
                return bad("thickness", t);
            }
        }
        Ok(())
    }

    /// Velocity of the wall material at world point `p` [m/s].
    pub fn velocity_at(&self, p: DVec3) -> DVec3 {
        match self {
            WallRef::Plane(w) => w.velocity,
            WallRef::Mesh { body, .. } => body.point_velocity(p),
        }
    }

    /// The same wall with a plane normal scaled to unit length (the solver does this once per
    /// step so the per-grain query needs no square root).
    pub fn with_unit_normal(&self) -> Self {
        match self {
            WallRef::Plane(w) => WallRef::Plane(PlaneWall {
                normal: w.normal.normalize(),
                ..*w
            }),
            other => *other,
        }
    }

    /// The closest surface point to `centre` if its distance is below `cutoff` [m] (a centre
    /// behind a solid surface always reports).
    pub fn nearest(&self, centre: DVec3, cutoff: f64) -> Option<WallHit> {
        self.with_unit_normal().nearest_unit(centre, cutoff)
    }

    /// `nearest` for a wall whose plane normal is already unit length.
    #[inline(always)]
    pub(crate) fn nearest_unit(&self, centre: DVec3, cutoff: f64) -> Option<WallHit> {
        match self {
            // The plane arm is a few operations, inlined into the grain pass; the mesh arm is a
            // call (its query dwarfs one).
            WallRef::Plane(w) => {
                let n = w.normal;
                let s = (centre - w.point).dot(n);
                let (normal, distance, point) = match w.thickness {
                    None => (n, s, centre - s * n),
                    Some(t) => {
                        if s >= -0.5 * t {
                            (n, s, centre - s * n)
                        } else {
                            let d = -t - s;
                            (-n, d, centre + d * n)
                        }
                    }
                };
                (distance < cutoff).then_some(WallHit {
                    point,
                    normal,
                    distance,
                    triangle: None,
                    velocity: w.velocity,
                })
            }
            WallRef::Mesh { body, .. } => Self::nearest_on_mesh(body, centre, cutoff),
        }
    }

    /// The mesh arm of `nearest_unit`.
    #[inline(never)]
    fn nearest_on_mesh(body: &Body, centre: DVec3, cutoff: f64) -> Option<WallHit> {
        let pb = body.to_body(centre);
        let hit = body.mesh.closest_within(pb, cutoff)?;
        let behind = !hit.front_side && body.mesh.is_closed_outward();
        let (normal, distance) = if behind {
            (-hit.normal, -hit.distance)
        } else {
            (hit.normal, hit.distance)
        };
        let point = body.to_world(hit.point);
        Some(WallHit {
            point,
            normal: body.vector_to_world(normal),
            distance,
            triangle: Some(hit.triangle),
            velocity: body.point_velocity(point),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every wall of `box_inside` faces into the box: a point inside lies in front of all six
    /// at its distance to each face, a point outside behind exactly the face it crossed.
    #[test]
    fn box_inside_walls_face_into_the_box() {
        let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 0.5, 4.0));
        let walls = PlaneWall::box_inside(lo, hi, 2).map(WallRef::Plane);
        let x = DVec3::new(0.0, 0.1, 3.5);
        // Floor, -x, -y, +x, +y, lid distances.
        let expect = [1.5, 1.0, 0.1, 3.0, 0.4, 0.5];
        for (w, d) in walls.iter().zip(expect) {
            let hit = w.nearest(x, 10.0).unwrap();
            assert!((hit.distance - d).abs() < 1e-12, "{w:?}: {}", hit.distance);
            assert!(((x - hit.point).length() - d).abs() < 1e-12);
            assert_eq!(w.material(), 2);
        }
        let out = DVec3::new(0.0, 0.1, 4.25);
        let behind: Vec<bool> = walls
            .iter()
            .map(|w| w.nearest(out, 10.0).unwrap().distance < 0.0)
            .collect();
        assert_eq!(behind, [false, false, false, false, false, true]);
    }
}
