//! Verlet lists of the wall particles near each fluid particle (Verlet 1967; the neighbour
//! lists with a skin of molecular dynamics), for fixed walls: the wall pairs of the force pass
//! test a short list instead of walking the wall grid's 5^3 cells every step.
//!
//! A list holds the slots (in the wall grid's cell order) of every wall particle within
//! `support + skin` of the point it was built at, ascending. While the particle stays within
//! `skin` of that point, every wall particle within `support` of it is in the list (triangle
//! inequality), and a query of the wall grid from a point on no periodic axis visits its
//! slots in ascending order (cells z-major, then x; slots in cell order). So testing the list's
//! slots with the query's own arithmetic (`d = (q + 0) - x_w`, `r2 = |d|^2`, kept where
//! `0 < r2 < support^2`) gives the query's candidates with the same bits in the same order:
//! results are bit for bit those of the grid walk.
//!
//! A list is rebuilt when its particle has moved `skin` or more since, when the slot holds
//! another particle (the fluid was permuted or particles removed: lists are keyed by the
//! particle's id), or when the wall grid was rebuilt (walls that move: then the set's lists
//! are not used in that step nor the next, and the grid walk serves). Sets on a periodic
//! domain axis keep the grid walk.

use crate::cell_grid::CellGrid;
use crate::fluid_pair_simd::{Avx2, Candidates, collect_candidates, filter_listed};
use glam::DVec3;
use rayon::prelude::*;

/// Skin of the lists as a fraction of the kernel support (dimensionless): lists hold
/// (1 + 0.15)^3 = 1.5 times the wall neighbours, and a particle at the CFL limit of a
/// SPHERIC-2 run (|v| dt about 0.03 support) keeps its list about five steps.
pub(crate) const SKIN: f64 = 0.15;

/// The lists of one wall set.
#[derive(Debug, Clone, Default)]
struct SetLists {
    /// Rebuild count of the wall grid the lists index (`CellGrid::generation`), and whether
    /// it was the same at the previous refresh (only then are the lists built and used).
    generation: u64,
    usable: bool,
    /// Coarse grid (cells of half `support + skin`) over the set's positions, for building.
    coarse: CellGrid,
    /// Slot of each wall particle in the wall grid's cell order.
    slot_of: Vec<u32>,
    /// Per fluid particle (index): the id it was built for (`u64::MAX`: none), the point
    /// (m), and the ascending wall slots within `support + skin` of it.
    owner: Vec<u64>,
    origin: Vec<DVec3>,
    slots: Vec<Vec<u32>>,
}

/// Verlet lists of every wall set (kept by the solver between steps).
#[derive(Debug, Clone, Default)]
pub(crate) struct WallLists {
    sets: Vec<SetLists>,
    /// Kernel support the lists were built for, m.
    support: f64,
}

impl WallLists {
    /// Brings the lists up to date for the fluid at `position` (m) with ids `id`: sets whose
    /// grid is unchanged since the previous call (fixed walls on no periodic axis) get every
    /// stale list rebuilt; the others are marked unusable for this pass. `wall_position[s]`
    /// are the positions `wall_grids[s]` was built from (m); `support` is the kernel support (m).
    pub(crate) fn refresh(
        &mut self,
        wall_position: &[&[DVec3]],
        wall_grids: &[CellGrid],
        position: &[DVec3],
        id: &[u64],
        support: f64,
    ) {
        if self.sets.len() != wall_grids.len() || self.support.to_bits() != support.to_bits() {
            self.sets = vec![SetLists::default(); wall_grids.len()];
            self.support = support;
        }
        let reach = support * (1.0 + SKIN);
        // Rebuilt while the particle moved less than the skin (with a margin against the
        // rounding of the two distances).
        let keep2 = (support * SKIN * (1.0 - 1e-9)).powi(2);
        let n = position.len();
        for ((set, grid), pos) in self.sets.iter_mut().zip(wall_grids).zip(wall_position) {
            let fresh = grid.generation() != set.generation;
            set.usable = !fresh && !grid.is_periodic();
            if fresh {
                set.generation = grid.generation();
                set.owner.clear();
                set.origin.clear();
                set.slots.clear();
                continue;
            }
            if !set.usable {
                continue;
            }
            if set.slot_of.len() != pos.len() || set.owner.is_empty() {
                // First use of this grid: the coarse grid and the slot map.
                let (lo, hi) = grid.bounds();
                set.coarse.rebuild(lo, hi, reach, [false; 3], pos);
                set.slot_of = vec![0; pos.len()];
                for (k, &j) in grid.cell_order().iter().enumerate() {
                    set.slot_of[j as usize] = k as u32;
                }
            }
            set.owner.resize(n, u64::MAX);
            set.origin.resize(n, DVec3::ZERO);
            set.slots.resize_with(n, Vec::new);
            let (coarse, slot_of) = (&set.coarse, &set.slot_of);
            set.owner
                .par_iter_mut()
                .zip(set.origin.par_iter_mut())
                .zip(set.slots.par_iter_mut())
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, ((owner, origin), slots))| {
                    let x = position[i];
                    if *owner == id[i] && (x - *origin).length_squared() < keep2 {
                        return;
                    }
                    slots.clear();
                    coarse.for_each_within(pos, x, reach, |w, _, _| slots.push(slot_of[w]));
                    slots.sort_unstable();
                    *owner = id[i];
                    *origin = x;
                });
        }
    }

    /// The list of fluid particle `i` (id `id`) in set `s` when it holds every wall particle
    /// within `radius` (m) of `q` (m): the set's lists are in use, `grid` (the set's wall grid)
    /// is the one they index, the list is `id`'s, and the ball lies inside the list's ball
    /// (with a margin of 1e-9 of its radius against rounding). Ascending slots of `grid`.
    pub(crate) fn covering(
        &self,
        s: usize,
        i: usize,
        id: u64,
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
    ) -> Option<&[u32]> {
        let set = self.sets.get(s)?;
        if !set.usable || grid.generation() != set.generation || *set.owner.get(i)? != id {
            return None;
        }
        let reach = self.support * (1.0 + SKIN);
        ((q - set.origin[i]).length() + radius < reach * (1.0 - 1e-9)).then(|| &set.slots[i][..])
    }

    /// Fills `cand` with the wall candidates of fluid particle `i` at `q` (m) in set `s` that
    /// `blocked(w, d)` does not reject: exactly [`collect_candidates`] on `grid` (the set's wall
    /// grid) within `radius` (the support the lists were built for), from the list when the
    /// set's lists are usable, else by that grid walk (`avx2` as there).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn collect(
        &self,
        s: usize,
        i: usize,
        avx2: Option<Avx2>,
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
        cand: &mut Candidates,
        mut blocked: impl FnMut(usize, DVec3) -> bool,
    ) {
        let list = self
            .sets
            .get(s)
            .filter(|set| set.usable && radius.to_bits() == self.support.to_bits())
            .and_then(|set| set.slots.get(i));
        let Some(list) = list else {
            collect_candidates(avx2, grid, q, radius, 0, cand, blocked);
            return;
        };
        let (pos, r2max) = (grid.sorted_positions(), radius * radius);
        // The grid walk's query point on axes without a periodic shift.
        filter_listed(avx2, pos, q + DVec3::ZERO, list, r2max, cand);
        cand.finish(grid.cell_order(), &mut blocked);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell_grid::tests::uniform;

    /// The candidates as `collect_candidates` gives them: (slot, index, d bits, r2 bits).
    fn listed(c: &Candidates) -> Vec<(u32, u32, [u64; 3], u64)> {
        (0..c.len())
            .map(|k| {
                let d = [c.dx[k].to_bits(), c.dy[k].to_bits(), c.dz[k].to_bits()];
                (c.slot[k], c.index[k], d, c.r2[k].to_bits())
            })
            .collect()
    }

    #[test]
    fn lists_give_the_grid_walks_candidates_bit_for_bit_while_particles_move() {
        // A wall slab (three layers on a jittered lattice, as in a tank floor) and fluid
        // particles that drift, jump past the skin, get permuted and removed; every step the
        // listed candidates (with a wet-side filter) must equal the grid walk's, bit for bit.
        let mut rnd = uniform(2024);
        let dx = 0.02;
        let support = 3.0 * dx;
        let mut wall = Vec::new();
        for l in 0..3 {
            for j in 0..15 {
                for i in 0..20 {
                    let j0 = (rnd() - 0.5) * 1e-3 * dx;
                    wall.push(DVec3::new(
                        i as f64 * dx + j0,
                        j as f64 * dx,
                        -(l as f64 + 0.5) * dx,
                    ));
                }
            }
        }
        let (lo, hi) = (
            DVec3::splat(-support) - DVec3::new(0.0, 0.0, 3.0 * dx),
            DVec3::new(0.4, 0.3, 0.0) + support,
        );
        let mut grid = CellGrid::default();
        grid.rebuild(lo, hi, support, [false; 3], &wall);
        let mut fluid: Vec<DVec3> = (0..300)
            .map(|_| DVec3::new(rnd() * 0.4, rnd() * 0.3, rnd() * 0.1))
            .collect();
        let mut id: Vec<u64> = (0..300).collect();
        let normal = DVec3::Z;
        let avx2 = Avx2::detect();
        let mut lists = WallLists::default();
        let (mut a, mut b) = (Candidates::default(), Candidates::default());
        let mut from_lists = 0;
        for step in 0..40 {
            lists.refresh(&[&wall], std::slice::from_ref(&grid), &fluid, &id, support);
            for (i, x) in fluid.iter().enumerate() {
                let wet = |_: usize, d: DVec3| d.dot(normal) - 0.5 * dx <= 0.0;
                let none = |_: usize, _: DVec3| false;
                // The scalar list filter (no token, or an AVX2 token without AVX-512) and,
                // where the CPU has it, the eight-lane one; with a wet-side filter and none.
                for t in [None, avx2.map(Avx2::narrow), avx2] {
                    collect_candidates(None, &grid, *x, support, 0, &mut b, wet);
                    lists.collect(0, i, t, &grid, *x, support, &mut a, wet);
                    assert_eq!(listed(&a), listed(&b), "step {step} particle {i}");
                    collect_candidates(None, &grid, *x, support, 0, &mut b, none);
                    lists.collect(0, i, t, &grid, *x, support, &mut a, none);
                    assert_eq!(listed(&a), listed(&b), "step {step} particle {i}");
                }
                from_lists += usize::from(lists.sets[0].usable);
            }
            for x in fluid.iter_mut() {
                // Mostly small drifts; now and then a jump of a few skins.
                let big = if rnd() < 0.05 {
                    0.3 * support
                } else {
                    0.02 * support
                };
                *x += DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * big;
            }
            // One particle sits exactly on a wall particle (r2 = 0, which the filter drops).
            let k = fluid.len() / 2;
            fluid[k] = wall[37];
            if step % 13 == 5 {
                fluid.reverse();
                id.reverse();
            }
            if step % 17 == 8 {
                fluid.truncate(fluid.len() - 7);
                id.truncate(id.len() - 7);
            }
        }
        assert!(
            from_lists > 5000,
            "the lists served most queries: {from_lists}"
        );
    }

    #[test]
    fn a_rebuilt_wall_grid_falls_back_to_the_grid_walk_for_two_refreshes() {
        let wall: Vec<DVec3> = (0..50)
            .map(|i| DVec3::new(i as f64 * 0.01, 0.0, 0.0))
            .collect();
        let mut grid = CellGrid::default();
        let (lo, hi) = (DVec3::splat(-0.1), DVec3::splat(0.6));
        grid.rebuild(lo, hi, 0.03, [false; 3], &wall);
        let fluid = vec![DVec3::new(0.2, 0.01, 0.0)];
        let mut lists = WallLists::default();
        let usable = |l: &mut WallLists, g: &CellGrid| {
            l.refresh(&[&wall], std::slice::from_ref(g), &fluid, &[0], 0.03);
            l.sets[0].usable
        };
        assert!(!usable(&mut lists, &grid), "first sight of the grid");
        assert!(usable(&mut lists, &grid));
        grid.rebuild(lo, hi, 0.03, [false; 3], &wall);
        assert!(!usable(&mut lists, &grid), "grid rebuilt");
        assert!(usable(&mut lists, &grid));
        let mut periodic = CellGrid::default();
        periodic.rebuild(lo, hi, 0.03, [true, false, false], &wall);
        for _ in 0..2 {
            let grids = std::slice::from_ref(&periodic);
            lists.refresh(&[&wall], grids, &fluid, &[0], 0.03);
        }
        assert!(!lists.sets[0].usable, "periodic axes keep the grid walk");
    }
}
