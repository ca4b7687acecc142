//! Cell-list neighbour search: particles binned into cubic-ish cells of at least half the
//! kernel support by a counting sort; queries visit the 5^3 surrounding cells in a fixed order
//! (cell offsets z-major, then particles in increasing index), so every gather is deterministic.
//! Periodic axes use the minimum image.

use glam::DVec3;

/// A rebuilt-every-step cell list over one particle set.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    min: DVec3,
    inv_cell: DVec3,
    dims: [usize; 3],
    periodic: [bool; 3],
    length: DVec3,
    /// `start[c]..start[c+1]` indexes `sorted` for cell c.
    start: Vec<u32>,
    sorted: Vec<u32>,
    cell_of: Vec<u32>,
    /// Positions in cell order (a streaming copy for the query loop), m.
    sorted_pos: Vec<DVec3>,
    /// Per cell: whether any particle lies in the 5^3 block of cells a query from this cell
    /// visits (occupancy dilated by two cells per axis), so queries from empty regions (dry
    /// wall particles, fluid far from a wall) return at once.
    near: Vec<bool>,
    /// Number of rebuilds of this grid (`wall_lists.rs` keeps lists of its slots while it
    /// is unchanged).
    generation: u64,
}

/// `x.floor() as i64` without the libm call (`floor` is a function call on baseline x86-64,
/// about 1 % of a SPHERIC-2 run): truncation, minus one for negative non-integers. The same
/// value as `x.floor() as i64` for every finite x with |x| < 2^63 (cell coordinates), NaN
/// gives 0 as before; beyond 2^63 the cast saturates as before.
#[inline(always)]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

impl CellGrid {
    /// Rebuilds the grid for `positions` (m). `min`/`max` bound the grid (m), `cell` is the
    /// largest search radius (m; cells are at least half of it); `periodic[a]` wraps axis a with
    /// period `max[a] - min[a]` (the caller guarantees a period of at least 3 radii). Points outside the
    /// bounds on a non-periodic axis are put in the edge cell.
    pub fn rebuild(
        &mut self,
        min: DVec3,
        max: DVec3,
        cell: f64,
        periodic: [bool; 3],
        positions: &[DVec3],
    ) {
        // Cells of half the search radius: a query visits 5^3 cells, (2.5 r)^3 of volume
        // instead of (3 r)^3 with cells of size r (fewer candidates per neighbour).
        let cell = 0.5 * cell;
        let len = max - min;
        let mut dims = [1usize; 3];
        let mut csize = DVec3::splat(cell);
        for a in 0..3 {
            if periodic[a] {
                dims[a] = ((len[a] / cell).floor() as usize).max(1);
                csize[a] = len[a] / dims[a] as f64;
            } else {
                dims[a] = ((len[a] / cell).ceil() as usize).clamp(1, 1 << 20);
            }
        }
        // Guard against absurd cell counts (huge bounds): coarsen.
        while dims[0] * dims[1] * dims[2] > 64 << 20 {
            for a in 0..3 {
                if !periodic[a] && dims[a] > 1 {
                    dims[a] = dims[a].div_ceil(2);
                    csize[a] *= 2.0;
                }
            }
        }
        self.min = min;
        self.inv_cell = DVec3::ONE / csize;
        self.dims = dims;
        self.periodic = periodic;
        self.length = len;
        let ncell = dims[0] * dims[1] * dims[2];
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        self.cell_of.clear();
        self.cell_of.reserve(positions.len());
        for p in positions {
            let c = self.cell_index(*p);
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.sorted.clear();
        self.sorted.resize(positions.len(), 0);
        let mut fill: Vec<u32> = self.start[..ncell].to_vec();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[c as usize];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.sorted_pos.clear();
        self.sorted_pos
            .extend(self.sorted.iter().map(|&i| positions[i as usize]));
        self.dilate_occupancy();
        self.generation += 1;
    }

    /// Number of rebuilds so far (a grid rebuilt from the same positions counts again).
    pub(crate) fn generation(&self) -> u64 {
        self.generation
    }

    /// Whether any axis is periodic.
    pub(crate) fn is_periodic(&self) -> bool {
        self.periodic.iter().any(|p| *p)
    }

    /// The bounds the grid was built with, `(min, min + (max - min))`, m.
    pub(crate) fn bounds(&self) -> (DVec3, DVec3) {
        (self.min, self.min + self.length)
    }

    /// Fills `near`: occupancy dilated by +-2 cells along each axis (wrapping on periodic axes).
    fn dilate_occupancy(&mut self) {
        let [nx, ny, nz] = self.dims;
        let mut a: Vec<bool> = (0..nx * ny * nz)
            .map(|c| self.start[c + 1] > self.start[c])
            .collect();
        let mut b = vec![false; a.len()];
        let strides = [1, nx, nx * ny];
        for axis in 0..3 {
            let (d, stride) = (self.dims[axis] as i64, strides[axis]);
            let periodic = self.periodic[axis];
            for (c, out) in b.iter_mut().enumerate() {
                let i = ((c / stride) % d as usize) as i64;
                let base = c - i as usize * stride;
                let mut any = false;
                for k in -2..=2i64 {
                    let mut j = i + k;
                    if periodic {
                        j = j.rem_euclid(d);
                    } else if j < 0 || j >= d {
                        continue;
                    }
                    any |= a[base + j as usize * stride];
                }
                *out = any;
            }
            std::mem::swap(&mut a, &mut b);
        }
        self.near = a;
    }

    /// Unclamped cell range `(lo, hi)` along axis `a` of the ball of `radius` around `q`
    /// (padded by 1e-6 cell).
    #[inline]
    fn ball_cells(&self, q: DVec3, radius: f64, a: usize) -> (i64, i64) {
        let r = radius * self.inv_cell[a] + 1e-6;
        let c = (q[a] - self.min[a]) * self.inv_cell[a];
        (floor_i64(c - r), floor_i64(c + r))
    }

    #[inline]
    fn axis_cell(&self, p: DVec3, a: usize) -> i64 {
        floor_i64((p[a] - self.min[a]) * self.inv_cell[a])
    }

    #[inline]
    fn cell_index(&self, p: DVec3) -> usize {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let v = self.axis_cell(p, a);
            let d = self.dims[a] as i64;
            c[a] = if self.periodic[a] {
                v.rem_euclid(d)
            } else {
                v.clamp(0, d - 1)
            } as usize;
        }
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Order of the particles by cell (a locality-improving permutation: `order[k]` is the
    /// index of the k-th particle in cell order).
    pub fn cell_order(&self) -> &[u32] {
        &self.sorted
    }

    /// Minimum-image difference `a - b` (m).
    #[inline]
    pub fn image(&self, mut d: DVec3) -> DVec3 {
        for a in 0..3 {
            if self.periodic[a] {
                let l = self.length[a];
                d[a] -= l * (d[a] / l).round();
            }
        }
        d
    }

    /// Calls `f(j, d, r2)` for every particle j with `|q - x_j| < radius`, where
    /// `d = q - x_j` (minimum image, m) and `r2 = |d|^2`, in a fixed order (self included).
    /// `positions` must be the slice the grid was built from (the grid streams its own
    /// cell-ordered copy of it). `radius` must not exceed the `cell` given to `rebuild`.
    #[inline]
    pub fn for_each_within<F: FnMut(usize, DVec3, f64)>(
        &self,
        positions: &[DVec3],
        q: DVec3,
        radius: f64,
        mut f: F,
    ) {
        debug_assert_eq!(positions.len(), self.sorted.len());
        self.for_each_slot_within(q, radius, |_, j, d, r2| f(j, d, r2));
    }

    /// Like [`CellGrid::for_each_within`], with the particle's slot in cell order first:
    /// `f(slot, j, d, r2)`, `j = cell_order()[slot]`, so per-particle data copied into cell
    /// order (see [`CellGrid::cell_order`]) is read as a stream.
    #[inline]
    pub fn for_each_slot_within<F: FnMut(usize, usize, DVec3, f64)>(
        &self,
        q: DVec3,
        radius: f64,
        f: F,
    ) {
        self.for_each_slot_from(q, radius, 0, f);
    }

    /// Like [`CellGrid::for_each_slot_within`], visiting only the slots `first..` (cells whose
    /// slots all lie below `first` are skipped without a distance test): with `first = k + 1`
    /// a query from the particle in slot k sees each pair once, in the same order as the
    /// full query (a half stencil in cell order).
    #[inline]
    pub fn for_each_slot_from<F: FnMut(usize, usize, DVec3, f64)>(
        &self,
        q: DVec3,
        radius: f64,
        first: usize,
        f: F,
    ) {
        self.visit::<false, F>(q, radius, first, f);
    }

    /// Like [`CellGrid::for_each_within`] (same particles, same order), visiting only the
    /// cells of the 5^3 block that the ball of `radius` (m) around `q` overlaps: for a radius
    /// well below the grid's `cell` (e.g. the no-penetration guard's reach of about one
    /// spacing) that is 2-3 cells per axis instead of 5. At the full radius it visits the same
    /// cells as `for_each_within` and only adds two `floor`s per axis.
    #[inline]
    pub fn for_each_within_trimmed<F: FnMut(usize, DVec3, f64)>(
        &self,
        positions: &[DVec3],
        q: DVec3,
        radius: f64,
        mut f: F,
    ) {
        debug_assert_eq!(positions.len(), self.sorted.len());
        self.visit::<true, _>(q, radius, 0, |_, j, d, r2| f(j, d, r2));
    }

    /// The query behind the public visitors; with `TRIM`, the cell offsets per axis are cut
    /// to the cells that can hold a particle within `radius` of `q` (a subset of the 5^3
    /// block that keeps its order, so the visits are those of the full block that pass the
    /// distance test, in the same order). Edge cells on non-periodic axes also hold the
    /// particles beyond the bounds, so the cut is clamped into the grid like the cell index.
    #[inline(always)]
    fn visit<const TRIM: bool, F: FnMut(usize, usize, DVec3, f64)>(
        &self,
        q: DVec3,
        radius: f64,
        first: usize,
        mut f: F,
    ) {
        let r2max = radius * radius;
        self.ranges::<TRIM, _>(q, radius, first, |qs, s, e| {
            for k in s..e {
                let d = qs - self.sorted_pos[k];
                let r2 = d.length_squared();
                if r2 < r2max {
                    f(k, self.sorted[k] as usize, d, r2);
                }
            }
        });
    }

    /// The slots a query ([`CellGrid::for_each_slot_from`]'s, without trimming) tests, in its
    /// order, as `f(qs, s, e)`: slots `s..e` (`s >= first`; empty ranges included), to be
    /// tested as `d = qs - sorted_positions()[k]`, `|d|^2 < radius^2` (`qs` is the query point
    /// shifted by the cells' periodic image, m, with the bits the query's own shift gives). A
    /// range is one cell, or a whole row of the block when its cells follow each other in slot
    /// order with one shift (always on a non-periodic x axis). For callers that test the slots
    /// in their own way (the AVX2 candidate scan of `fluid_pair_simd.rs`).
    #[inline(always)]
    pub(crate) fn for_each_range_from<F: FnMut(DVec3, usize, usize)>(
        &self,
        q: DVec3,
        radius: f64,
        first: usize,
        f: F,
    ) {
        self.ranges::<false, F>(q, radius, first, f);
    }

    /// Positions in cell order (slot k holds particle `cell_order()[k]`), m.
    pub(crate) fn sorted_positions(&self) -> &[DVec3] {
        &self.sorted_pos
    }

    /// The cell walk behind [`CellGrid::visit`]: `f(qs, s, e)` per visited cell, in order,
    /// or per row where the row's cells are consecutive with one x shift (their slots are then
    /// one range: the same slots in the same order, with fewer calls; 5 % of a SPHERIC-2 run
    /// against one call per cell in the scalar gathers).
    #[inline(always)]
    fn ranges<const TRIM: bool, F: FnMut(DVec3, usize, usize)>(
        &self,
        q: DVec3,
        radius: f64,
        first: usize,
        mut f: F,
    ) {
        if self.sorted.is_empty() {
            return;
        }
        let mut q = q;
        // The query's cell per axis (periodic axes: of the wrapped point, clamped; others
        // unclamped) and the cell the visited 5^3 block is centred on (clamped into the grid):
        // a query from a cell with no particle within two cells returns before the walk.
        let mut cell = [0i64; 3];
        let mut centre = [0usize; 3];
        for a in 0..3 {
            let d = self.dims[a] as i64;
            if self.periodic[a] {
                let l = self.length[a];
                q[a] = self.min[a] + (q[a] - self.min[a]).rem_euclid(l);
                cell[a] = self.axis_cell(q, a).clamp(0, d - 1);
            } else {
                cell[a] = self.axis_cell(q, a);
            }
            centre[a] = cell[a].clamp(0, d - 1) as usize;
        }
        if !self.near[(centre[2] * self.dims[1] + centre[1]) * self.dims[0] + centre[0]] {
            return;
        }
        let mut ranges = [[0usize; 5]; 3];
        let mut shifts = [[0.0f64; 5]; 3];
        let mut counts = [0usize; 3];
        for a in 0..3 {
            let d = self.dims[a] as i64;
            let v = cell[a];
            let mut n = 0;
            // Offsets k (relative to the query's cell) of the cells the ball can reach; the
            // ball's ends are padded by 1e-6 cell against rounding in the cell arithmetic.
            let (mut klo, mut khi) = (-2i64, 2i64);
            if self.periodic[a] {
                let l = self.length[a];
                if TRIM {
                    let (lo, hi) = self.ball_cells(q, radius, a);
                    klo = klo.max(lo - v);
                    khi = khi.min(hi - v);
                }
                for k in klo..=khi {
                    let c = v + k;
                    let (cc, sh) = if c < 0 {
                        (c + d, l)
                    } else if c >= d {
                        (c - d, -l)
                    } else {
                        (c, 0.0)
                    };
                    ranges[a][n] = cc as usize;
                    shifts[a][n] = sh;
                    n += 1;
                }
            } else {
                let (mut clo, mut chi) = (0, d - 1);
                if TRIM {
                    let (lo, hi) = self.ball_cells(q, radius, a);
                    (clo, chi) = (lo.clamp(0, d - 1), hi.clamp(0, d - 1));
                }
                for k in klo..=khi {
                    let c = v + k;
                    if c >= clo && c <= chi {
                        ranges[a][n] = c as usize;
                        n += 1;
                    }
                }
                // A query point far outside still sees the edge cell it would be clamped to
                // (when the untrimmed block misses the grid, as without trimming).
                if n == 0 && (v + 2 < 0 || v - 2 >= d) {
                    ranges[a][0] = v.clamp(0, d - 1) as usize;
                    n = 1;
                }
            }
            counts[a] = n;
        }
        // Whether each row's cells are consecutive (so their slots too) under one x shift.
        let xrun = counts[0] > 0
            && (1..counts[0]).all(|ix| {
                ranges[0][ix] == ranges[0][ix - 1] + 1
                    && shifts[0][ix].to_bits() == shifts[0][0].to_bits()
            });
        for iz in 0..counts[2] {
            for iy in 0..counts[1] {
                let row = (ranges[2][iz] * self.dims[1] + ranges[1][iy]) * self.dims[0];
                if xrun {
                    let (c0, c1) = (row + ranges[0][0], row + ranges[0][counts[0] - 1]);
                    let qs = q + DVec3::new(shifts[0][0], shifts[1][iy], shifts[2][iz]);
                    f(
                        qs,
                        (self.start[c0] as usize).max(first),
                        self.start[c1 + 1] as usize,
                    );
                    continue;
                }
                for ix in 0..counts[0] {
                    let c = row + ranges[0][ix];
                    let qs = q + DVec3::new(shifts[0][ix], shifts[1][iy], shifts[2][iz]);
                    let (s, e) = (
                        (self.start[c] as usize).max(first),
                        self.start[c + 1] as usize,
                    );
                    f(qs, s, e);
                }
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Pseudo-random numbers in [0, 1) from a 64-bit linear congruential generator (Knuth's
    /// MMIX constants) seeded with `seed`: the same sequence on every machine (also for the
    /// other grid tests of the crate).
    pub(crate) fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn finds_exactly_the_brute_force_neighbours_with_periodic_images() {
        // Pseudo-random points in a periodic-in-x box; compare with an O(n^2) search.
        let mut rnd = uniform(12345);
        let min = DVec3::ZERO;
        let max = DVec3::new(1.0, 0.7, 0.5);
        let pts: Vec<DVec3> = (0..500)
            .map(|_| DVec3::new(rnd(), rnd() * 0.7, rnd() * 0.5))
            .collect();
        let mut g = CellGrid::default();
        let radius = 0.12;
        g.rebuild(min, max, radius, [true, false, false], &pts);
        for q in &pts {
            let mut found = Vec::new();
            g.for_each_within(&pts, *q, radius, |j, _, _| found.push(j));
            found.sort();
            let brute: Vec<usize> = (0..pts.len())
                .filter(|&j| {
                    let mut d = *q - pts[j];
                    d.x -= (d.x).round();
                    d.length() < radius
                })
                .collect();
            assert_eq!(found, brute);
        }
    }

    #[test]
    fn finds_every_neighbour_beyond_the_bounds_and_on_cell_faces() {
        // Edge cells hold the particles outside the bounds on non-periodic axes, and points on
        // cell faces sit exactly between two cells: every particle within the radius must
        // still be found (O(n^2) search).
        let mut rnd = uniform(4242);
        let (min, max) = (DVec3::ZERO, DVec3::new(1.0, 0.7, 0.5));
        let cell = 0.12;
        let mut pts: Vec<DVec3> = (0..400)
            .map(|_| DVec3::new(rnd() * 1.4 - 0.2, rnd() * 1.1 - 0.2, rnd() * 0.9 - 0.2))
            .collect();
        // On cell faces (multiples of cell / 2) and exactly one radius apart.
        for k in 0..6 {
            let c = 0.06 * k as f64;
            pts.push(DVec3::new(c, 0.12, 0.18));
            pts.push(DVec3::new(c + cell, 0.12, 0.18));
            pts.push(DVec3::new(c, 0.12 + 0.06, 0.18 + 0.06));
        }
        for periodic in [[false; 3], [true, false, false], [false, true, true]] {
            let wrap = |mut d: DVec3| {
                for a in 0..3 {
                    if periodic[a] {
                        let l = max[a] - min[a];
                        d[a] -= l * (d[a] / l).round();
                    }
                }
                d
            };
            let inside: Vec<DVec3> = pts
                .iter()
                .map(|p| {
                    let mut p = *p;
                    for a in 0..3 {
                        if periodic[a] {
                            p[a] = min[a] + (p[a] - min[a]).rem_euclid(max[a] - min[a]);
                        }
                    }
                    p
                })
                .collect();
            let mut g = CellGrid::default();
            g.rebuild(min, max, cell, periodic, &inside);
            for (k, q) in inside.iter().enumerate() {
                let radius = cell * [1.0, 0.5, 0.77][k % 3];
                let mut found = Vec::new();
                g.for_each_within(&inside, *q, radius, |j, _, _| found.push(j));
                found.sort();
                let brute: Vec<usize> = (0..inside.len())
                    .filter(|&j| wrap(*q - inside[j]).length_squared() < radius * radius)
                    .collect();
                assert_eq!(found, brute, "{periodic:?} q {q} r {radius}");
            }
        }
    }

    #[test]
    fn trimmed_query_visits_the_same_particles_in_the_same_order() {
        // The trimmed visitor must give exactly the full block's visits (same j, same bits of
        // d and r2, same order) for any radius up to the cell, periodic or not, including
        // query points on cell boundaries and outside the bounds.
        let mut rnd = uniform(99);
        let (min, max) = (DVec3::ZERO, DVec3::new(1.0, 0.7, 0.5));
        let pts: Vec<DVec3> = (0..600)
            .map(|_| DVec3::new(rnd(), rnd() * 0.7, rnd() * 0.5))
            .collect();
        let cell = 0.12;
        for periodic in [[true, false, false], [false; 3], [true; 3]] {
            let mut g = CellGrid::default();
            g.rebuild(min, max, cell, periodic, &pts);
            let mut queries: Vec<DVec3> = pts.clone();
            queries.push(DVec3::new(0.06, 0.12, 0.18)); // on cell boundaries
            queries.push(DVec3::new(-0.05, 0.35, 0.55)); // just outside
            queries.push(DVec3::new(0.5, -3.0, 0.2)); // far outside
            for (k, q) in queries.iter().enumerate() {
                let radius = cell * [0.05, 0.3, 0.5, 0.51, 0.99, 1.0][k % 6];
                let (mut full, mut trimmed) = (Vec::new(), Vec::new());
                g.for_each_within(&pts, *q, radius, |j, d, r2| full.push((j, d, r2)));
                g.for_each_within_trimmed(&pts, *q, radius, |j, d, r2| trimmed.push((j, d, r2)));
                assert_eq!(full, trimmed, "{periodic:?} q {q} r {radius}");
            }
        }
    }

    #[test]
    fn floor_i64_matches_floor() {
        for x in [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999999999,
            -2.000000001,
            1e15 + 0.5,
            -1e15 - 0.5,
            4.5e18,
            -4.5e18,
            1e300,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ] {
            assert_eq!(super::floor_i64(x), x.floor() as i64, "{x}");
        }
    }
}
