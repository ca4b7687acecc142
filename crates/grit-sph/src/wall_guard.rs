//! Geometric no-penetration guard: a drift that carries a fluid particle across the surface of
//! a wall (the plane of a surface sample, within that sample's patch) is stopped on the wet
//! side and its velocity's normal component into the wall removed. It acts only on particles
//! the wall forces failed to stop, so it guarantees zero leakage through walls of any
//! thickness, including walls thinner than the particle spacing.
//!
//! A sample's patch on a triangle mesh is its own sub-triangle (`WallSet::patch`), grown by
//! 1e-3 spacing against round-off where two patches meet: the patches of a mesh tile its
//! surface exactly, so a drift from the wet side into the steel always crosses one. The disc of
//! 0.75 spacing around the centroid used before (still used for analytic box faces) left the
//! far corners of sliver sub-triangles uncovered (0.73-0.81 mm from their sample at 1 mm
//! spacing against the 0.75 mm disc: fluid entered the Pelton bucket there,
//! `tests/sliver_corner_guard.rs`). A disc also reaches past its triangle's edges, so
//! next to a sharp convex edge a drift that stays outside the wall can cross the extended plane
//! of a triangle of the other face. The put-back step along that triangle's normal then may
//! cross the neighbouring face INTO the wall (measured: the stationary quick Pelton preset's
//! one leak, at the knife edge where the cup meets the side wall, `tests/knife_edge_guard.rs`).
//! The put-back is therefore checked like a drift: when it crosses another surface patch, the
//! particle is kept where its drift began (it was on the wet side there).
//!
//! The guard is a wall force: the normal momentum `m v_n` it removes is handed to the wall.
//! The solver books `-m v_n n / dt` (N) on the triangle of the surface sample that was crossed,
//! in particle-index order, so the per-triangle and body forces keep the fluid-wall momentum
//! balance (Newton's third law) when the guard engages (issues 5 and 8: in grit-couple's
//! `couple_cup` case, ~0.19 N of the expected 0.94 N went through the guard, unbooked).

use crate::cell_grid::CellGrid;
use crate::wall::WallSet;
use crate::wall_lists::WallLists;
use glam::DVec3;

/// The surface samples of one wall set (depth within half a spacing of the surface: the only
/// particles the guard tests) in a cell grid with the cells of the set's full grid, so a
/// query visits them in the full grid's order without walking the deeper layers.
#[derive(Debug, Clone, Default)]
pub(crate) struct SurfaceGrid {
    grid: CellGrid,
    /// Index in the wall set of each surface sample, increasing.
    index: Vec<u32>,
    /// Positions of the surface samples, m.
    position: Vec<DVec3>,
}

impl SurfaceGrid {
    /// Rebuilds the grid over the surface samples of `wall` with the bounds (m), search radius
    /// (m) and periodic axes its full grid was built with.
    pub(crate) fn rebuild(
        &mut self,
        wall: &WallSet,
        min: DVec3,
        max: DVec3,
        cell: f64,
        periodic: [bool; 3],
    ) {
        self.index.clear();
        self.position.clear();
        for w in 0..wall.len() {
            if is_surface(wall, w) {
                self.index.push(w as u32);
                self.position.push(wall.position[w]);
            }
        }
        self.grid.rebuild(min, max, cell, periodic, &self.position);
    }

    /// Calls `f(w)` for every surface sample w within `radius` (m) of `q` (m), in the order of
    /// the full grid's trimmed query.
    #[inline]
    fn for_each_within_trimmed(&self, q: DVec3, radius: f64, mut f: impl FnMut(usize)) {
        self.grid
            .for_each_within_trimmed(&self.position, q, radius, |k, _, _| {
                f(self.index[k] as usize)
            });
    }

    /// Minimum-image difference `d` (m) of the grid's periodic axes.
    #[inline]
    fn image(&self, d: DVec3) -> DVec3 {
        self.grid.image(d)
    }
}

/// Where the guard finds one fluid particle's surface samples of one wall set: the set's
/// surface grid, or the particle's Verlet list of the set's full grid (`wall_lists.rs`) where
/// that list covers the query. Both visit the samples within the radius in the full grid's
/// order with the same distance test, so the guard's result is the same either way.
#[derive(Clone, Copy)]
pub(crate) struct Samples<'a> {
    /// The set's surface samples.
    pub surface: &'a SurfaceGrid,
    /// The set's full wall grid, the lists, the set and the fluid particle's index and id.
    pub list: Option<(&'a CellGrid, &'a WallLists, usize, usize, u64)>,
}

impl<'a> Samples<'a> {
    /// The surface grid alone.
    pub(crate) fn grid(surface: &'a SurfaceGrid) -> Self {
        Self {
            surface,
            list: None,
        }
    }

    /// Calls `f(w)` for every surface sample w of `wall` within `radius` (m) of `q` (m), in
    /// the full grid's order.
    #[inline]
    fn for_each_within(&self, wall: &WallSet, q: DVec3, radius: f64, mut f: impl FnMut(usize)) {
        if let Some((full, lists, s, i, id)) = self.list
            && let Some(slots) = lists.covering(s, i, id, full, q, radius)
        {
            // The grid query's test: `d = (q + 0) - x_w` (no periodic axis), `|d|^2 < r^2`.
            let (pos, order) = (full.sorted_positions(), full.cell_order());
            let (qs, r2max) = (q + DVec3::ZERO, radius * radius);
            for &k in slots {
                let w = order[k as usize] as usize;
                if is_surface(wall, w) && (qs - pos[k as usize]).length_squared() < r2max {
                    f(w);
                }
            }
            return;
        }
        self.surface.for_each_within_trimmed(q, radius, f);
    }
}

/// Whether wall particle `w` is a surface sample (within half a spacing of the surface).
#[inline]
fn is_surface(wall: &WallSet, w: usize) -> bool {
    wall.depth[w] <= 0.5 * wall.spacing + 1e-12 * wall.spacing
}

/// Where a drift crossed a wall's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Crossing {
    /// Point on the wet side where the particle is put back, m.
    pub point: DVec3,
    /// Unit normal of the crossed patch, into the fluid.
    pub normal: DVec3,
    /// Index of the crossed surface sample in the wall set (its `triangle` takes the impulse).
    pub sample: usize,
}

/// If the segment `from -> to` crosses a surface patch of `wall`, returns the first crossing
/// along the segment (the point on the wet side where the particle is put back, the patch
/// normal and the sample crossed). The put-back point is 0.05 spacing in front of the crossed
/// patch; if the step from `from` to it would cross another surface patch (a sharp convex
/// edge, see the module doc), the particle is put back at `from` instead.
pub(crate) fn first_crossing(
    wall: &WallSet,
    grid: Samples<'_>,
    from: DVec3,
    to: DVec3,
    radius: f64,
) -> Option<Crossing> {
    let (c, n, w) = first_patch_crossing(wall, grid, from, to, radius)?;
    let put_back = c + n * (0.05 * wall.spacing);
    let point = match first_patch_crossing(wall, grid, from, put_back, radius) {
        Some(_) => from,
        None => put_back,
    };
    Some(Crossing {
        point,
        normal: n,
        sample: w,
    })
}

/// Margin by which a sub-triangle patch is grown against round-off, in spacings.
const PATCH_MARGIN: f64 = 1e-3;

/// Whether `lateral` (m, the crossing point relative to the sample's anchor, in the sample's
/// plane) lies on the patch of sample `w`: its sub-triangle grown by [`PATCH_MARGIN`], or for
/// analytic faces (zero patch) the disc of 0.75 spacing.
#[inline]
fn on_patch(wall: &WallSet, w: usize, lateral: DVec3, n: DVec3) -> bool {
    let [p0, p1] = wall.patch[w];
    if p0 == DVec3::ZERO && p1 == DVec3::ZERO {
        return lateral.length() <= 0.75 * wall.spacing;
    }
    let margin = PATCH_MARGIN * wall.spacing;
    let p2 = -(p0 + p1);
    // Counter-clockwise corners seen from the wet side: the point is inside (or within the
    // margin) when it is on the inner side of each edge line.
    [(p0, p1), (p1, p2), (p2, p0)].iter().all(|&(a, b)| {
        let e = b - a;
        e.cross(lateral - a).dot(n) >= -margin * e.length()
    })
}

/// The first crossing of the segment `from -> to` through a surface patch of `wall` (the
/// sample's sub-triangle, or for analytic faces the disc of radius 0.75 spacing around its
/// anchor, in the sample's plane, crossed from its wet side): the crossing point (m), the
/// patch normal and the sample index.
fn first_patch_crossing(
    wall: &WallSet,
    grid: Samples<'_>,
    from: DVec3,
    to: DVec3,
    radius: f64,
) -> Option<(DVec3, DVec3, usize)> {
    let mut best: Option<(f64, DVec3, DVec3, usize)> = None;
    let half = 0.5 * wall.spacing;
    // Largest anchor-to-patch distance (sub-triangle corner or disc radius), plus the margin.
    let patch = wall.patch_reach + PATCH_MARGIN * wall.spacing;
    // Reach: a crossed patch's sample lies within patch + depth + |step| of `to` (the
    // crossing point c is within `patch` of the anchor, `to` within |step| of c, the sample
    // `depth <= half` behind its anchor along the unit normal), so the query is cut to that
    // radius plus a margin of 0.1 spacing; it visits a subset of the full query's samples
    // that holds every one that can cross, in the same order, so the result is the same.
    let reach = (patch + half + (to - from).length() + 0.1 * wall.spacing).min(radius);
    // Surface samples only (the grid holds nothing else): the first layer (depth <=
    // spacing/2) or surface particles.
    grid.for_each_within(wall, to, reach, |w| {
        let a = wall.anchor(w);
        let n = wall.normal[w];
        let d0 = grid.surface.image(from - a).dot(n);
        let step = to - from;
        let d1 = d0 + step.dot(n);
        if d0 >= 0.0 && d1 < 0.0 {
            let t = d0 / (d0 - d1);
            let c = grid.surface.image(from - a) + step * t;
            let lateral = c - n * c.dot(n);
            if best.is_none_or(|b| t < b.0) && on_patch(wall, w, lateral, n) {
                best = Some((t, from + step * t, n, w));
            }
        }
    });
    best.map(|(_, c, n, w)| (c, n, w))
}

/// The surface sample of `wall` whose surface point (anchor) is nearest to `point` among the
/// samples within `radius` (m) of it, ties to the lower index; `None` when there is none.
/// Used to book a moving-wall crossing (`moving_wall_guard.rs`) on a triangle.
pub(crate) fn nearest_surface_sample(
    wall: &WallSet,
    grid: &SurfaceGrid,
    point: DVec3,
    radius: f64,
) -> Option<usize> {
    let mut best: Option<(f64, usize)> = None;
    grid.for_each_within_trimmed(point, radius, |w| {
        let r2 = grid.image(point - wall.anchor(w)).length_squared();
        if best.is_none_or(|b| r2 < b.0 || (r2 == b.0 && w < b.1)) {
            best = Some((r2, w));
        }
    });
    best.map(|(_, w)| w)
}

#[cfg(test)]
mod tests {
    use super::{Samples, first_crossing};
    use crate::{Domain, Fluid, FluidPhase, SphSettings, SphSolver};
    use crate::{WallModel, WallSet};
    use glam::DVec3;

    /// A lone particle shot at a plane wall so fast that it crosses the surface within one
    /// step: the guard stops it, and the momentum it removes must reappear as force on the
    /// crossed triangle (Newton's third law, momentum conserved to round-off). The wall is a
    /// Monaghan-Kajtar set with a negligible strength (1e-30 m^2/s^2), so the guard is the only
    /// wall force; the lone particle has no neighbours, no gravity acts, so its own rates vanish.
    #[test]
    fn guard_momentum_is_booked_on_the_crossed_triangle() {
        let dx = 1e-3;
        let phase = FluidPhase::tait_water(100.0, 0.0, 0.0);
        let domain = Domain {
            min: DVec3::splat(-0.01),
            max: DVec3::splat(0.01),
            periodic: [false; 3],
        };
        let mut settings = SphSettings::new(dx, phase, domain);
        settings.gravity = DVec3::ZERO;
        let mut solver = SphSolver::new(settings).unwrap();
        // The plane z = 0, [-5, 5] dx square as two triangles (0: x >= y half, 1: x < y half).
        let l = 5.0 * dx;
        let v = [
            DVec3::new(-l, -l, 0.0),
            DVec3::new(l, -l, 0.0),
            DVec3::new(l, l, 0.0),
            DVec3::new(-l, l, 0.0),
        ];
        let mut walls = vec![
            WallSet::from_triangles(
                &v,
                &[[0, 1, 2], [0, 2, 3]],
                dx,
                1,
                WallModel::MonaghanKajtar { strength: 1e-30 },
            )
            .unwrap(),
        ];
        let mut fluid = Fluid::new();
        let v0 = DVec3::new(3.0, 0.0, -50.0);
        let m = solver.particle_mass(0);
        fluid.push(DVec3::new(0.3 * dx, 0.1 * dx, 0.05 * dx), v0, 1000.0, m, 0);
        let (dt, _) = solver.stable_dt(&fluid);
        assert!(v0.z.abs() * dt > 0.05 * dx, "the drift must cross the wall");
        let report = solver.step(&mut fluid, &mut walls, None, dt).unwrap();
        assert_eq!(report.guarded, 1);
        let x = fluid.position[0];
        assert!(x.z > 0.0 && x.z < 0.1 * dx, "put back on the wet side: {x}");
        let v1 = fluid.velocity[0];
        assert!(v1.z.abs() < 1e-9 && (v1.x - v0.x).abs() < 1e-9, "{v1}");
        // Momentum: what the particle lost, the wall took, on the triangle under it.
        let f = &report.triangle_force[0];
        let lost = (v0 - v1) * m;
        assert!(
            (f[0] * dt - lost).length() < 1e-9 * lost.length(),
            "{f:?} vs {lost}"
        );
        assert!(f[1].length() < 1e-9 * f[0].length(), "{f:?}");
        assert!(
            f[0].z < 0.0,
            "the wall is pushed away from the fluid: {f:?}"
        );
    }

    /// The nearest surface sample of a two-triangle plane lies on the triangle under the point.
    #[test]
    fn the_verlet_list_path_gives_the_surface_grids_crossings() {
        // Drifts from inside a box tank (three layers) towards and through its walls and
        // corners: the guard reading the particles' Verlet lists (`wall_lists.rs`) must give
        // the crossings of the surface-grid query exactly (point, normal and sample).
        use crate::cell_grid::CellGrid;
        use crate::wall_lists::WallLists;
        let dx = 0.02;
        let support = 3.0 * dx;
        let model = WallModel::Adami {
            slip: crate::Slip::FreeSlip,
        };
        let (lo, hi) = (DVec3::ZERO, DVec3::new(0.3, 0.2, 0.2));
        let wall = WallSet::box_tank(lo, hi, dx, 3, false, [false; 3], model).unwrap();
        let (glo, ghi) = (lo - 4.0 * dx, hi + 4.0 * dx);
        let mut full = CellGrid::default();
        full.rebuild(glo, ghi, support, [false; 3], &wall.position);
        let mut surface = super::SurfaceGrid::default();
        surface.rebuild(&wall, glo, ghi, support, [false; 3]);
        let mut rnd = crate::cell_grid::tests::uniform(11);
        // Points near the walls (within two spacings of a face), inside the tank.
        let from: Vec<DVec3> = (0..400)
            .map(|_| {
                let mut p = DVec3::new(rnd() * 0.3, rnd() * 0.2, rnd() * 0.2);
                let a = (rnd() * 3.0) as usize % 3;
                p[a] = if rnd() < 0.5 {
                    rnd() * 2.0 * dx
                } else {
                    hi[a] - rnd() * 2.0 * dx
                };
                p
            })
            .collect();
        let id: Vec<u64> = (0..from.len() as u64).collect();
        let mut lists = WallLists::default();
        // The grid is new to the lists on the first refresh; the second builds them.
        for _ in 0..2 {
            lists.refresh(
                &[&wall.position],
                std::slice::from_ref(&full),
                &from,
                &id,
                support,
            );
        }
        let (mut crossed, mut listed) = (0, 0);
        for (i, x) in from.iter().enumerate() {
            for _ in 0..4 {
                let step = DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * (1.6 * dx);
                let to = *x + step;
                let a = first_crossing(&wall, Samples::grid(&surface), *x, to, support);
                let with_list = Samples {
                    surface: &surface,
                    list: Some((&full, &lists, 0, i, id[i])),
                };
                let b = first_crossing(&wall, with_list, *x, to, support);
                assert_eq!(a, b, "particle {i} from {x} to {to}");
                crossed += usize::from(a.is_some());
                listed += usize::from(lists.covering(0, i, id[i], &full, to, dx).is_some());
            }
        }
        assert!(crossed > 100, "drifts that cross: {crossed}");
        assert!(listed > 1000, "queries the lists served: {listed}");
    }

    #[test]
    fn nearest_sample_is_on_the_triangle_below() {
        let dx = 1e-3;
        let l = 5.0 * dx;
        let v = [
            DVec3::new(-l, -l, 0.0),
            DVec3::new(l, -l, 0.0),
            DVec3::new(l, l, 0.0),
            DVec3::new(-l, l, 0.0),
        ];
        let model = WallModel::Adami {
            slip: crate::Slip::NoSlip,
        };
        let wall = WallSet::from_triangles(&v, &[[0, 1, 2], [0, 2, 3]], dx, 3, model).unwrap();
        let mut grid = super::SurfaceGrid::default();
        grid.rebuild(
            &wall,
            DVec3::splat(-2.0 * l),
            DVec3::splat(2.0 * l),
            2.6 * dx,
            [false; 3],
        );
        for (p, tri) in [
            (DVec3::new(2.0, -1.0, 0.1), 0),
            (DVec3::new(-2.0, 1.0, 0.1), 1),
        ] {
            let w = super::nearest_surface_sample(&wall, &grid, p * dx, 2.6 * dx).unwrap();
            assert_eq!(wall.triangle[w], tri);
            assert!(
                wall.depth[w] < dx,
                "a surface sample: depth {}",
                wall.depth[w]
            );
        }
        let far = DVec3::new(0.0, 0.0, 10.0 * dx);
        assert_eq!(
            super::nearest_surface_sample(&wall, &grid, far, 2.6 * dx),
            None
        );
    }
}
