//! Thin-wall occlusion: kernel pairs whose segment crosses a thin wall are dropped.
//!
//! A wall thinner than the kernel support (2h) leaves fluid particles on its two sides within
//! each other's support, so without this the pressure of one reservoir acts through the plate on
//! the other. A surface sample of a wall set is an *occluder* when an opposite-facing surface
//! sample of the same set lies behind it within the support (the other face of a thin plate);
//! thick walls and tanks have none, and then nothing here costs anything. Each step the fluid
//! particles within `support + patch` of an occluder get a list of those occluders (with the
//! minimum-image offset to each), and a pair (fluid-fluid or fluid-wall particle) is dropped when
//! its segment crosses the plane of a listed occluder inside that occluder's patch (a disc of
//! radius 0.75 wall spacing around its surface point, the patch the drift guard also uses).
//! For fluid-fluid pairs the test always runs from the lower index with that particle's list,
//! so both sides of a pair make the same decision and momentum stays conserved to round-off.
//! For fluid-wall pairs the segment ends at the wall particle's surface point, moved 1e-3
//! spacing to its wet side (a particle's own face never occludes it).
//!
//! A thin wall must be one wall set (both faces in the same mesh): the faces are paired within
//! a set only. The test is a plain segment-plane crossing; it is the sampled-patch version of
//! the visibility criterion used for thin walls by e.g. Fourtakas et al. (2019, Comput. Fluids
//! 190:346 discuss it for mDBC) and in DualSPHysics' and SPlisHSPlasH's thin-wall handling.

use crate::cell_grid::CellGrid;
use crate::wall::WallSet;
use glam::DVec3;
use rayon::prelude::*;

/// Patch radius of an occluder over its wall spacing (covers a square sample cell, the
/// half-diagonal 0.707, with a margin; the same as the drift guard's).
const PATCH: f64 = 0.75;

/// Occluding surface samples of one wall set, cached while the set keeps its particle count
/// (rigid motion does not change which samples face each other).
#[derive(Debug, Clone, Default)]
struct ThinSamples {
    len: usize,
    support: f64,
    samples: Vec<u32>,
}

/// Per-step occlusion lists of the fluid particles (CSR), plus the per-set cache.
#[derive(Debug, Clone, Default)]
pub(crate) struct Occlusion {
    cache: Vec<ThinSamples>,
    /// `start[i]..start[i+1]` indexes the plane groups of fluid particle i; empty: no
    /// occluders.
    start: Vec<u32>,
    /// Per group: the range `first..end` of its entries.
    group_range: Vec<(u32, u32)>,
    /// Per group: signed distance of the particle from the group's plane, `rel . n`, m.
    group_s0: Vec<f64>,
    /// Per group: the plane's unit normal.
    group_normal: Vec<DVec3>,
    /// Minimum-image offset x_i - a_o of each entry, m.
    rel: Vec<DVec3>,
    /// Unit normal of each entry's occluder.
    normal: Vec<DVec3>,
    /// Squared patch radius of each entry's occluder, m^2.
    patch2: Vec<f64>,
    /// Wet-side offset of the wall-pair end point, m (1e-3 of the smallest wall spacing).
    eps: f64,
}

/// Surface samples of a set: first layer of Adami walls (depth <= spacing/2), all particles of
/// single-layer walls.
fn is_surface(wall: &WallSet, w: usize) -> bool {
    wall.depth[w] <= 0.5 * wall.spacing * (1.0 + 1e-9)
}

/// Occluding samples of `wall` for kernel support `support` (m).
fn thin_samples(
    wall: &WallSet,
    support: f64,
    periodic: [bool; 3],
    dmin: DVec3,
    dmax: DVec3,
) -> Vec<u32> {
    let surf: Vec<u32> = (0..wall.len())
        .filter(|&w| is_surface(wall, w))
        .map(|w| w as u32)
        .collect();
    if surf.is_empty() {
        return Vec::new();
    }
    let anchors: Vec<DVec3> = surf.iter().map(|&w| wall.anchor(w as usize)).collect();
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for a in &anchors {
        lo = lo.min(*a);
        hi = hi.max(*a);
    }
    for a in 0..3 {
        if periodic[a] {
            lo[a] = dmin[a];
            hi[a] = dmax[a];
        } else {
            lo[a] -= support;
            hi[a] += support;
        }
    }
    let mut grid = CellGrid::default();
    grid.rebuild(lo, hi, support, periodic, &anchors);
    (0..surf.len())
        .into_par_iter()
        .with_min_len(256)
        .filter(|&k| {
            let n = wall.normal[surf[k] as usize];
            let mut thin = false;
            grid.for_each_within(&anchors, anchors[k], support, |m, d, _| {
                // d = a_k - a_m: the other sample lies behind (a_m - a_k) . n < 0, facing away.
                if !thin && m != k && -d.dot(n) < 0.0 && wall.normal[surf[m] as usize].dot(n) < -0.5
                {
                    thin = true;
                }
            });
            thin
        })
        .map(|k| surf[k])
        .collect()
}

impl Occlusion {
    /// Rebuilds the per-particle lists for the fluid `position` (m) against the thin samples
    /// of `walls`; `grid` (the fluid grid) gives the minimum image. With `enabled` false, or
    /// without thin walls, the lists are empty and every test returns false at once.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rebuild(
        &mut self,
        enabled: bool,
        walls: &[WallSet],
        position: &[DVec3],
        grid: &CellGrid,
        support: f64,
        periodic: [bool; 3],
        dmin: DVec3,
        dmax: DVec3,
    ) {
        self.start.clear();
        self.group_range.clear();
        self.group_s0.clear();
        self.group_normal.clear();
        self.rel.clear();
        self.normal.clear();
        self.patch2.clear();
        if !enabled {
            return;
        }
        self.cache.resize_with(walls.len(), ThinSamples::default);
        let (mut anchor, mut normal, mut patch) = (Vec::new(), Vec::new(), Vec::new());
        let mut eps = f64::INFINITY;
        for (wall, c) in walls.iter().zip(self.cache.iter_mut()) {
            if c.len != wall.len() || c.support != support {
                *c = ThinSamples {
                    len: wall.len(),
                    support,
                    samples: thin_samples(wall, support, periodic, dmin, dmax),
                };
            }
            for &w in &c.samples {
                anchor.push(wall.anchor(w as usize));
                normal.push(wall.normal[w as usize]);
                patch.push(PATCH * wall.spacing);
                eps = eps.min(1e-3 * wall.spacing);
            }
        }
        if anchor.is_empty() {
            return;
        }
        self.eps = eps;
        // Coplanar occluders (one flat face) share a plane id, so a pair tests the plane once.
        let quantum = 1e-9 * support;
        let mut planes = std::collections::BTreeMap::new();
        let plane: Vec<u32> = (0..anchor.len())
            .map(|o| {
                let n: DVec3 = normal[o];
                let key = (
                    (n.x * 1e9).round() as i64,
                    (n.y * 1e9).round() as i64,
                    (n.z * 1e9).round() as i64,
                    (n.dot(anchor[o]) / quantum).round() as i64,
                );
                let next = planes.len() as u32;
                *planes.entry(key).or_insert(next)
            })
            .collect();
        let max_patch = patch.iter().copied().fold(0.0, f64::max);
        let radius = support + max_patch;
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for a in &anchor {
            lo = lo.min(*a);
            hi = hi.max(*a);
        }
        let (blo, bhi) = (lo - radius, hi + radius);
        for a in 0..3 {
            if periodic[a] {
                lo[a] = dmin[a];
                hi[a] = dmax[a];
            } else {
                lo[a] -= radius;
                hi[a] += radius;
            }
        }
        let mut og = CellGrid::default();
        og.rebuild(lo, hi, radius, periodic, &anchor);
        let lists: Vec<Vec<(u32, DVec3)>> = position
            .par_iter()
            .with_min_len(512)
            .map(|x| {
                let mut out = Vec::new();
                let inside = (0..3).all(|a| periodic[a] || (x[a] >= blo[a] && x[a] <= bhi[a]));
                if inside {
                    og.for_each_within(&anchor, *x, radius, |o, _, _| {
                        let rel = grid.image(*x - anchor[o]);
                        if rel.length_squared() < radius * radius
                            && !out.iter().any(|(p, _): &(u32, DVec3)| *p == o as u32)
                        {
                            out.push((o as u32, rel));
                        }
                    });
                }
                out
            })
            .collect();
        self.start.reserve(position.len() + 1);
        self.start.push(0);
        for l in lists {
            // Group by plane and by the image of the plane (its signed distance).
            let mut l: Vec<(u32, i64, u32, DVec3)> = l
                .into_iter()
                .map(|(o, rel)| {
                    let s0 = (rel.dot(normal[o as usize]) / quantum).round() as i64;
                    (plane[o as usize], s0, o, rel)
                })
                .collect();
            l.sort_by_key(|e| (e.0, e.1, e.2));
            let mut k = 0;
            while k < l.len() {
                let first = self.rel.len() as u32;
                let (pl, sq) = (l[k].0, l[k].1);
                let n = normal[l[k].2 as usize];
                self.group_s0.push(l[k].3.dot(n));
                self.group_normal.push(n);
                while k < l.len() && l[k].0 == pl && l[k].1 == sq {
                    let o = l[k].2 as usize;
                    self.rel.push(l[k].3);
                    self.normal.push(normal[o]);
                    self.patch2.push(patch[o] * patch[o]);
                    k += 1;
                }
                self.group_range.push((first, self.rel.len() as u32));
            }
            self.start.push(self.group_range.len() as u32);
        }
    }

    /// Whether fluid particle i has occluders near it (false without thin walls).
    #[inline]
    pub(crate) fn flagged(&self, i: usize) -> bool {
        !self.start.is_empty() && self.start[i] != self.start[i + 1]
    }

    /// Whether the segment from `rel` (offset of the start from each occluder's point) along
    /// `step` crosses a listed occluder of particle k within its patch.
    #[inline]
    fn crosses(&self, k: usize, step: DVec3) -> bool {
        for g in self.start[k] as usize..self.start[k + 1] as usize {
            // One plane test per group; the patches only where the segment crosses it.
            let (s0, n) = (self.group_s0[g], self.group_normal[g]);
            if (s0 >= 0.0) == (s0 + step.dot(n) >= 0.0) {
                continue;
            }
            let (first, end) = self.group_range[g];
            for e in first as usize..end as usize {
                let (s, n) = (self.rel[e], self.normal[e]);
                let s0 = s.dot(n);
                let e0 = s0 + step.dot(n);
                if (s0 >= 0.0) != (e0 >= 0.0) {
                    let t = s0 / (s0 - e0);
                    let c = s + step * t;
                    let cn = c.dot(n);
                    if c.length_squared() - cn * cn <= self.patch2[e] {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Whether no fluid particle is flagged (no occluder near any fluid): then no pair is
    /// blocked, and gathers may skip the test.
    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.start.is_empty()
    }

    /// Whether the fluid pair (i, j) with `d = x_i - x_j` (minimum image, m) is occluded.
    #[inline]
    pub(crate) fn blocks_fluid(&self, i: usize, j: usize, d: DVec3) -> bool {
        if self.start.is_empty() {
            return false;
        }
        if i < j {
            self.flagged(i) && self.crosses(i, -d)
        } else {
            self.flagged(j) && self.crosses(j, d)
        }
    }

    /// Whether fluid particle i and wall particle w (`d = x_i - x_w`, m; the wall particle's
    /// unit normal `n` and depth `depth`, m) are occluded: the segment from x_i to w's surface
    /// point (moved to its wet side) crosses an occluder.
    #[inline]
    pub(crate) fn blocks_wall(&self, i: usize, d: DVec3, n: DVec3, depth: f64) -> bool {
        if !self.flagged(i) {
            return false;
        }
        // x_i - anchor = d - n depth; the end point is anchor + eps n.
        let step = n * (depth + self.eps) - d;
        self.crosses(i, step)
    }
}

/// State of an occluded Adami wall particle as fluid particle i sees it (a local mirror of i,
/// with Adami's hydrostatic correction): `p_w = p_i + rho_i (g - a_w) . (x_w - x_i)` (Pa),
/// `rho_w = rho_i` (kg/m^3) and the ghost velocity `2 v_w - v_i` (no-slip) or `v_w` (m/s).
/// `velocity` is `(v_i, v_w)`, `r_wi = x_w - x_i` (m), `g_minus_a` in m/s^2. It fills the
/// kernel support where the solid behind a thin wall's face meets another wall (the corner of
/// a plate standing on a floor), whose particles carry the other side's pressure.
#[inline]
pub(crate) fn mirror(
    p_i: f64,
    rho_i: f64,
    g_minus_a: DVec3,
    r_wi: DVec3,
    velocity: (DVec3, DVec3),
    slip: crate::wall::Slip,
) -> (f64, f64, DVec3) {
    let p = p_i + rho_i * g_minus_a.dot(r_wi);
    let ghost = match slip {
        crate::wall::Slip::NoSlip => 2.0 * velocity.1 - velocity.0,
        crate::wall::Slip::FreeSlip => velocity.1,
    };
    (p, rho_i, ghost)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wall::{Slip, WallModel};

    fn plate(t: f64) -> WallSet {
        // Two faces of a 1 x 1 plate at x = 0 (normal -x) and x = t (normal +x).
        let v = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(t, 0.0, 0.0),
            DVec3::new(t, 1.0, 0.0),
            DVec3::new(t, 1.0, 1.0),
            DVec3::new(t, 0.0, 1.0),
        ];
        let tri = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]];
        WallSet::from_triangles(&v, &tri, 0.1, 3, WallModel::Adami { slip: Slip::NoSlip }).unwrap()
    }

    #[test]
    fn thin_plate_faces_occlude_and_thick_ones_do_not() {
        let (lo, hi) = (DVec3::splat(-2.0), DVec3::splat(2.0));
        let thin = plate(0.02);
        let s = thin_samples(&thin, 0.3, [false; 3], lo, hi);
        let surface = (0..thin.len()).filter(|&w| is_surface(&thin, w)).count();
        assert_eq!(s.len(), surface);
        let thick = plate(0.5);
        assert!(thin_samples(&thick, 0.3, [false; 3], lo, hi).is_empty());
    }

    #[test]
    fn pairs_across_the_plate_are_blocked_both_ways_and_others_are_not() {
        let wall = plate(0.02);
        let x = vec![
            DVec3::new(-0.1, 0.5, 0.5),
            DVec3::new(0.12, 0.5, 0.5),
            DVec3::new(-0.1, 0.6, 0.55),
            DVec3::new(-0.1, 0.5, 1.2),
            DVec3::new(0.12, 0.5, 1.2),
        ];
        let mut grid = CellGrid::default();
        let (lo, hi) = (DVec3::splat(-2.0), DVec3::splat(2.0));
        grid.rebuild(lo, hi, 0.3, [false; 3], &x);
        let mut o = Occlusion::default();
        o.rebuild(
            true,
            std::slice::from_ref(&wall),
            &x,
            &grid,
            0.3,
            [false; 3],
            lo,
            hi,
        );
        let pair = |i: usize, j: usize| o.blocks_fluid(i, j, x[i] - x[j]);
        assert!(pair(0, 1) && pair(1, 0));
        assert!(pair(2, 1) && pair(1, 2));
        assert!(!pair(0, 2) && !pair(2, 0));
        // Above the plate's top edge (z = 1.2 > 1 + patch): not blocked.
        assert!(!pair(3, 4) && !pair(4, 3));
        // A wall particle of the near face is visible; one of the far face is not.
        for w in 0..wall.len() {
            let d = x[0] - wall.position[w];
            if d.length() > 0.3 || !is_surface(&wall, w) {
                continue;
            }
            let blocked = o.blocks_wall(0, d, wall.normal[w], wall.depth[w]);
            assert_eq!(blocked, wall.normal[w].x > 0.0, "wall particle {w}");
        }
    }
}
