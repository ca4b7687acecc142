//! Wall sets: boundary particles sampled on triangles or filled into analytic tank shells,
//! with the per-particle state the wall models need and the per-triangle force output.
//!
//! Default model: boundary particles with the pressure and velocity extrapolation of Adami,
//! Hu & Adams (2012, J. Comput. Phys. 231:7057), see `adami_boundary.rs`. Option: the
//! repulsive force of Monaghan & Kajtar (2009, Comput. Phys. Commun. 180:1811), see
//! `monaghan_kajtar.rs`.

use crate::error::{ConfigError, positive};
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// Tangential condition at a wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Slip {
    /// No-slip: the fluid velocity goes to the wall velocity at the wall surface.
    NoSlip,
    /// Free-slip: no tangential stress from the wall.
    FreeSlip,
}

/// Wall model of a wall set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WallModel {
    /// Adami et al. (2012) boundary particles (several layers into the solid), pressure
    /// extrapolated from the fluid with the hydrostatic correction; the default.
    Adami {
        /// Tangential condition.
        slip: Slip,
    },
    /// Monaghan-Kajtar (2009) repulsive force from one layer of surface particles;
    /// free-slip. `strength` K in m^2/s^2 (about 10 max(|v|^2, g H)).
    MonaghanKajtar {
        /// Force scale K, m^2/s^2.
        strength: f64,
    },
}

/// One set of boundary particles (one body, one tank).
#[derive(Debug, Clone, PartialEq)]
pub struct WallSet {
    /// Wall model.
    pub model: WallModel,
    /// Spacing of the wall particles, m.
    pub spacing: f64,
    /// Positions, m.
    pub position: Vec<DVec3>,
    /// Unit normals into the fluid (wet side).
    pub normal: Vec<DVec3>,
    /// Distance of the particle below the wall surface along -normal, m (its surface point,
    /// the anchor, is `position + depth * normal`).
    pub depth: Vec<f64>,
    /// Volume represented, m^3.
    pub volume: Vec<f64>,
    /// Triangle (or analytic face) each particle belongs to.
    pub triangle: Vec<u32>,
    /// Wall material velocity, m/s.
    pub velocity: Vec<DVec3>,
    /// Wall material acceleration, m/s^2 (enters the Adami pressure extrapolation).
    pub acceleration: Vec<DVec3>,
    /// Positions in the body frame, m (for `set_rigid_motion`).
    pub local_position: Vec<DVec3>,
    /// Normals in the body frame.
    pub local_normal: Vec<DVec3>,
    /// Number of triangles (faces); per-triangle arrays have this length.
    pub triangle_count: usize,
    /// Area of each triangle, m^2.
    pub triangle_area: Vec<f64>,
    /// Extrapolated wall pressure (Adami), Pa; output.
    pub pressure: Vec<f64>,
    /// Wall density from the pressure by the inverse EOS, kg/m^3; output.
    pub density: Vec<f64>,
    /// Ghost velocity used in the viscous terms, m/s; output.
    pub ghost_velocity: Vec<DVec3>,
    /// Phase whose EOS set the wall density; output.
    pub ghost_phase: Vec<u8>,
    /// Force of the fluid on each wall particle, N; output.
    pub particle_force: Vec<DVec3>,
    /// Force of the fluid on each triangle, N (sum of its particles' forces in index order);
    /// output.
    pub triangle_force: Vec<DVec3>,
    /// Surface patch of each particle for the no-penetration guard (`wall_guard.rs`), world
    /// frame: the offsets (m) from the particle's anchor of two corners of the sub-triangle
    /// whose centroid it samples, counter-clockwise seen from the wet side (the third corner is
    /// `-(p[0] + p[1])`, the anchor being the centroid). Both zero for analytic box faces,
    /// whose guard patch is a disc of 0.75 spacing.
    pub patch: Vec<[DVec3; 2]>,
    /// [`WallSet::patch`] in the body frame (for `set_rigid_motion`).
    pub local_patch: Vec<[DVec3; 2]>,
    /// Largest distance from an anchor to a point of its guard patch, m (0.75 spacing for
    /// disc patches): bounds the guard's neighbour query.
    pub patch_reach: f64,
}

/// Analytic box faces: index of each face in `triangle` for walls from [`WallSet::box_tank`].
pub const BOX_FACES: [&str; 6] = ["-x", "+x", "-y", "+y", "-z", "+z"];

impl WallSet {
    fn empty(model: WallModel, spacing: f64, triangle_count: usize) -> Self {
        Self {
            model,
            spacing,
            position: Vec::new(),
            normal: Vec::new(),
            depth: Vec::new(),
            volume: Vec::new(),
            triangle: Vec::new(),
            velocity: Vec::new(),
            acceleration: Vec::new(),
            local_position: Vec::new(),
            local_normal: Vec::new(),
            triangle_count,
            triangle_area: vec![0.0; triangle_count],
            pressure: Vec::new(),
            density: Vec::new(),
            ghost_velocity: Vec::new(),
            ghost_phase: Vec::new(),
            particle_force: Vec::new(),
            triangle_force: vec![DVec3::ZERO; triangle_count],
            patch: Vec::new(),
            local_patch: Vec::new(),
            patch_reach: 0.0,
        }
    }

    /// Adds a particle whose guard patch is a disc of 0.75 spacing (analytic faces).
    fn add(&mut self, p: DVec3, n: DVec3, depth: f64, volume: f64, tri: u32) {
        self.add_with_patch(p, n, depth, volume, tri, [DVec3::ZERO; 2]);
        self.patch_reach = self.patch_reach.max(0.75 * self.spacing);
    }

    /// Adds a particle with the sub-triangle guard patch `patch` (see [`WallSet::patch`]).
    fn add_with_patch(
        &mut self,
        p: DVec3,
        n: DVec3,
        depth: f64,
        volume: f64,
        tri: u32,
        patch: [DVec3; 2],
    ) {
        self.patch.push(patch);
        self.local_patch.push(patch);
        self.position.push(p);
        self.normal.push(n);
        self.depth.push(depth);
        self.volume.push(volume);
        self.triangle.push(tri);
        self.velocity.push(DVec3::ZERO);
        self.acceleration.push(DVec3::ZERO);
        self.local_position.push(p);
        self.local_normal.push(n);
        self.pressure.push(0.0);
        self.density.push(0.0);
        self.ghost_velocity.push(DVec3::ZERO);
        self.ghost_phase.push(0);
        self.particle_force.push(DVec3::ZERO);
    }

    /// Number of wall particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether the set has no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Number of layers a model needs for spacing `dx` and support radius `support` (m):
    /// Adami fills the support; Monaghan-Kajtar uses one surface layer.
    pub fn layers_for(model: WallModel, spacing: f64, support: f64) -> usize {
        match model {
            WallModel::Adami { .. } => (support / spacing).ceil() as usize,
            WallModel::MonaghanKajtar { .. } => 1,
        }
    }

    /// Boundary particles on a triangle mesh: `vertices` (m) and `triangles` (vertex indices,
    /// counter-clockwise seen from the wet side, so the right-hand normal points into the
    /// fluid). Each triangle is split into n^2 similar sub-triangles (n from its area and
    /// longest edge, so each represents about `spacing`^2) whose centroids are the surface
    /// samples; Adami walls extrude `layers` layers at depths (k + 1/2) spacing, each particle
    /// carrying the sub-triangle area times `spacing` as its volume. Monaghan-Kajtar walls get
    /// the surface samples themselves.
    pub fn from_triangles(
        vertices: &[DVec3],
        triangles: &[[u32; 3]],
        spacing: f64,
        layers: usize,
        model: WallModel,
    ) -> Result<Self, ConfigError> {
        positive("spacing", spacing)?;
        let mut w = Self::empty(model, spacing, triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                if v as usize >= vertices.len() {
                    return Err(ConfigError::BadTriangle {
                        triangle: t,
                        vertex: v,
                        vertices: vertices.len(),
                    });
                }
            }
            let (a, b, c) = (
                vertices[tri[0] as usize],
                vertices[tri[1] as usize],
                vertices[tri[2] as usize],
            );
            let cr = (b - a).cross(c - a);
            let area = 0.5 * cr.length();
            w.triangle_area[t] = area;
            if area <= 0.0 {
                continue;
            }
            let n = cr / cr.length();
            let longest = (b - a).length().max((c - b).length()).max((a - c).length());
            let k = ((area.sqrt() / spacing).ceil() as usize)
                .max((longest / (2.0 * spacing)).ceil() as usize)
                .max(1);
            let sub_area = area / (k * k) as f64;
            let (e1, e2) = ((b - a) / k as f64, (c - a) / k as f64);
            for i in 0..k {
                for j in 0..k - i {
                    // Upward sub-triangle (i, j), (i+1, j), (i, j+1).
                    // Corners relative to the centroid: (-1/3, -1/3), (2/3, -1/3), (-1/3, 2/3)
                    // in (e1, e2), counter-clockwise as the triangle.
                    let up = a + e1 * (i as f64 + 1.0 / 3.0) + e2 * (j as f64 + 1.0 / 3.0);
                    let up_patch = [-(e1 + e2) / 3.0, (2.0 * e1 - e2) / 3.0];
                    w.extrude(up, n, sub_area, layers, t as u32, up_patch);
                    if i + j + 1 < k {
                        // Downward sub-triangle (i+1, j), (i+1, j+1), (i, j+1): corners
                        // (1/3, -2/3), (1/3, 1/3), (-2/3, 1/3) from its centroid.
                        let down = a + e1 * (i as f64 + 2.0 / 3.0) + e2 * (j as f64 + 2.0 / 3.0);
                        let down_patch = [(e1 - 2.0 * e2) / 3.0, (e1 + e2) / 3.0];
                        w.extrude(down, n, sub_area, layers, t as u32, down_patch);
                    }
                }
            }
        }
        Ok(w)
    }

    fn extrude(
        &mut self,
        s: DVec3,
        n: DVec3,
        area: f64,
        layers: usize,
        tri: u32,
        patch: [DVec3; 2],
    ) {
        let corner = patch[0]
            .length()
            .max(patch[1].length())
            .max((patch[0] + patch[1]).length());
        self.patch_reach = self.patch_reach.max(corner);
        let volume = area * self.spacing;
        match self.model {
            WallModel::Adami { .. } => {
                for l in 0..layers.max(1) {
                    let depth = (l as f64 + 0.5) * self.spacing;
                    self.add_with_patch(s - n * depth, n, depth, volume, tri, patch);
                }
            }
            WallModel::MonaghanKajtar { .. } => self.add_with_patch(s, n, 0.0, volume, tri, patch),
        }
    }

    /// Walls of a rectangular tank whose fluid region is the box `[min, max]` (m): particles on
    /// a lattice filling a shell `layers` spacings thick outside the box (so corners are
    /// filled), counted from each face (depths (k + 1/2) spacing; along a face the cells are
    /// the box size over its rounded number of spacings), without a lid when `open_top` (the +z face), and without
    /// walls across a `periodic` axis (there the shell spans `[min, max)` exactly). Each
    /// particle belongs to the face (see [`BOX_FACES`]) nearest to it; its normal points from
    /// it to its nearest point of the box. Monaghan-Kajtar walls put one layer on the faces.
    pub fn box_tank(
        min: DVec3,
        max: DVec3,
        spacing: f64,
        layers: usize,
        open_top: bool,
        periodic: [bool; 3],
        model: WallModel,
    ) -> Result<Self, ConfigError> {
        positive("spacing", spacing)?;
        for a in 0..3 {
            if max[a] <= min[a] {
                return Err(ConfigError::EmptyDomain {
                    axis: a,
                    min: min[a],
                    max: max[a],
                });
            }
        }
        let mut w = Self::empty(model, spacing, 6);
        let size = max - min;
        let area = [
            size.y * size.z,
            size.y * size.z,
            size.x * size.z,
            size.x * size.z,
            size.x * size.y,
            size.x * size.y,
        ];
        w.triangle_area = area.to_vec();
        if matches!(model, WallModel::MonaghanKajtar { .. }) {
            // One layer on each face, on the face's own (i + 1/2) spacing lattice.
            for face in 0..6usize {
                let a = face / 2;
                if periodic[a] || (open_top && face == 5) {
                    continue;
                }
                let (b, c) = ((a + 1) % 3, (a + 2) % 3);
                let nb = (size[b] / spacing).round().max(1.0) as usize;
                let nc = (size[c] / spacing).round().max(1.0) as usize;
                let (db, dc) = (size[b] / nb as f64, size[c] / nc as f64);
                let mut n = DVec3::ZERO;
                n[a] = if face % 2 == 0 { 1.0 } else { -1.0 };
                for j in 0..nc {
                    for i in 0..nb {
                        let mut p = DVec3::ZERO;
                        p[a] = if face % 2 == 0 { min[a] } else { max[a] };
                        p[b] = min[b] + (i as f64 + 0.5) * db;
                        p[c] = min[c] + (j as f64 + 0.5) * dc;
                        w.add(p, n, 0.0, db * dc * spacing, face as u32);
                    }
                }
            }
            return Ok(w);
        }
        // Per axis, the lattice coordinates and cell widths: inside the box `n` cells of width
        // size / n (n = size / spacing rounded), outside it `layers` cells of width `spacing`
        // counted from each face, so the first layer always sits at depth spacing / 2 from
        // its face (a lattice counted from `min` alone ends up to half a spacing off the far
        // face when the size is not a multiple of the spacing: that face then had no surface
        // samples for the no-penetration guard, and fluid walked out through it).
        let layers = layers.max(1);
        let mut coords: [Vec<(f64, f64)>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        for a in 0..3 {
            let n = ((size[a] / spacing).round() as usize).max(1);
            let cell = size[a] / n as f64;
            let below = !periodic[a];
            let above = !(periodic[a] || (a == 2 && open_top));
            if below {
                for l in (0..layers).rev() {
                    coords[a].push((min[a] - (l as f64 + 0.5) * spacing, spacing));
                }
            }
            for i in 0..n {
                coords[a].push((min[a] + (i as f64 + 0.5) * cell, cell));
            }
            if above {
                for l in 0..layers {
                    coords[a].push((max[a] + (l as f64 + 0.5) * spacing, spacing));
                }
            }
        }
        for &(z, wz) in &coords[2] {
            for &(y, wy) in &coords[1] {
                for &(x, wx) in &coords[0] {
                    let p = DVec3::new(x, y, z);
                    let q = p.clamp(min, max);
                    let mut d = q - p;
                    let mut outside = false;
                    for a in 0..3 {
                        if periodic[a] {
                            d[a] = 0.0;
                        } else if p[a] < min[a] || p[a] > max[a] {
                            outside = true;
                        }
                    }
                    if !outside {
                        continue;
                    }
                    // Face: the axis with the largest distance outside (ties: lowest axis).
                    let mut face = 0u32;
                    let mut best = -1.0;
                    for a in 0..3 {
                        if periodic[a] {
                            continue;
                        }
                        let (dist, f) = if p[a] < min[a] {
                            (min[a] - p[a], 2 * a as u32)
                        } else if p[a] > max[a] {
                            (p[a] - max[a], 2 * a as u32 + 1)
                        } else {
                            continue;
                        };
                        if dist > best + 1e-12 * spacing {
                            best = dist;
                            face = f;
                        }
                    }
                    let len = d.length();
                    w.add(p, d / len, len, wx * wy * wz, face);
                }
            }
        }
        Ok(w)
    }

    /// Moves the set rigidly: world = `rotation * local + translation`, with the body's
    /// `linear_velocity` (m/s, of the origin of the body frame) and `angular_velocity`
    /// (rad/s) setting each particle's velocity; accelerations are set to zero.
    pub fn set_rigid_motion(
        &mut self,
        rotation: DQuat,
        translation: DVec3,
        linear_velocity: DVec3,
        angular_velocity: DVec3,
    ) {
        for k in 0..self.len() {
            let r = rotation * self.local_position[k];
            self.position[k] = r + translation;
            self.normal[k] = rotation * self.local_normal[k];
            self.patch[k] = self.local_patch[k].map(|o| rotation * o);
            self.velocity[k] = linear_velocity + angular_velocity.cross(r);
            self.acceleration[k] = DVec3::ZERO;
        }
    }

    /// Surface point (anchor) of particle `k`, m.
    #[inline]
    pub fn anchor(&self, k: usize) -> DVec3 {
        self.position[k] + self.normal[k] * self.depth[k]
    }

    /// Total force of the fluid on the set, N (sum over triangles in order).
    pub fn total_force(&self) -> DVec3 {
        self.triangle_force.iter().copied().sum()
    }

    /// Mean normal pressure on each triangle, Pa: `-(F . n) / area`, with n the mean normal
    /// of the triangle's particles (into the fluid); zero for empty triangles.
    pub fn triangle_pressure(&self) -> Vec<f64> {
        let mut n = vec![DVec3::ZERO; self.triangle_count];
        for k in 0..self.len() {
            n[self.triangle[k] as usize] += self.normal[k];
        }
        (0..self.triangle_count)
            .map(|t| {
                let nn = n[t].normalize_or_zero();
                if self.triangle_area[t] > 0.0 {
                    -self.triangle_force[t].dot(nn) / self.triangle_area[t]
                } else {
                    0.0
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_sampling_conserves_area_and_volume() {
        // A unit square as two triangles, spacing 0.1, 3 layers: total volume = 1 * 0.3 m^3.
        let v = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        let w = WallSet::from_triangles(
            &v,
            &[[0, 1, 2], [0, 2, 3]],
            0.1,
            3,
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap();
        let vol: f64 = w.volume.iter().sum();
        assert!((vol - 0.3).abs() < 1e-12, "{vol}");
        assert!(w.normal.iter().all(|n| (*n - DVec3::Z).length() < 1e-12));
        assert!(w.position.iter().all(|p| p.z < 0.0 && p.z > -0.3));
        assert!(
            WallSet::from_triangles(
                &v,
                &[[0, 1, 7]],
                0.1,
                3,
                WallModel::Adami { slip: Slip::NoSlip }
            )
            .is_err()
        );
    }

    #[test]
    fn box_shell_fits_sizes_that_are_not_multiples_of_the_spacing() {
        // 3.22 x 1.0 x 1.0 (SPHERIC test 2) at 0.06 and 0.04: every closed face has surface
        // samples at depth spacing/2 (the guard's samples), and the shell's volume is the
        // outer box minus the inner box exactly.
        for dx in [0.06, 0.04] {
            let size = DVec3::new(3.22, 1.0, 1.0);
            let w = WallSet::box_tank(
                DVec3::ZERO,
                size,
                dx,
                3,
                false,
                [false; 3],
                WallModel::Adami { slip: Slip::NoSlip },
            )
            .unwrap();
            for face in 0..6u32 {
                let surface = (0..w.len())
                    .filter(|&k| w.triangle[k] == face && (w.depth[k] - 0.5 * dx).abs() < 1e-9)
                    .count();
                assert!(
                    surface > 0,
                    "dx {dx}: face {} has no surface samples",
                    BOX_FACES[face as usize]
                );
            }
            let vol: f64 = w.volume.iter().sum();
            let outer = (size + DVec3::splat(6.0 * dx)).element_product();
            let expected = outer - size.element_product();
            assert!(
                (vol - expected).abs() < 1e-9 * expected,
                "dx {dx}: {vol} vs {expected}"
            );
            assert!(w.depth.iter().all(|d| *d >= 0.5 * dx - 1e-12));
        }
    }

    #[test]
    fn box_shell_counts() {
        // 1 x 1 x 1 box, dx = 0.25, 2 layers, closed: (4+4)^3 - 4^3 = 448 particles.
        let w = WallSet::box_tank(
            DVec3::ZERO,
            DVec3::ONE,
            0.25,
            2,
            false,
            [false; 3],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap();
        assert_eq!(w.len(), 512 - 64);
        let vol: f64 = w.volume.iter().sum();
        assert!((vol - (8.0 - 1.0)).abs() < 1e-9);
        // Periodic in x and y, closed bottom only (open top): 4 * 4 * 2 particles.
        let w = WallSet::box_tank(
            DVec3::ZERO,
            DVec3::ONE,
            0.25,
            2,
            true,
            [true, true, false],
            WallModel::Adami { slip: Slip::NoSlip },
        )
        .unwrap();
        assert_eq!(w.len(), 32);
        assert!(w.triangle.iter().all(|&t| t == 4));
    }
}
