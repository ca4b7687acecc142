//! The close pairs of a point set, each found once, for the Verlet rebuild: points binned into
//! cubic cells at least one largest pair range wide by a counting sort (cells stored x fastest,
//! then y, then z; within a cell by ascending index), then every point tested against the
//! points of its own cell stored after it and of the 13 neighbour cells "ahead" of its cell
//! (+x; the three of the +y row; the nine of the +z layer). Since three cells along x are one
//! contiguous run of the sorted arrays, that is five runs per point. A pair (a, b) is close
//! when |x_a - x_b|^2 < (e_a + e_b)^2 for the points' extents e (radius + Verlet reach [m]);
//! squared distances only, hits compacted without a branch. A point with a NaN extent takes no
//! part (its pairs are the caller's to find, through [`CellBins::for_each_near`]).

use crate::error::DemError;
use glam::DVec3;
use rayon::prelude::*;

/// Most cells a build allocates; a wider box gets coarser cells (still exact, only slower).
const MAX_CELLS: f64 = (1u64 << 24) as f64;

/// Sorted points per work item of the pair walk (fixed: the output never depends on threads).
const WALK_CHUNK: usize = 4096;

/// Hits buffered before they are appended to the output.
const HIT_BUF: usize = 64;

/// Points binned into cells, in cell order, with a one-cell margin on the -x, +x, -y and +y
/// sides and on the +z side so the half stencil never leaves the grid.
#[derive(Debug, Clone)]
pub(crate) struct CellBins {
    /// Lower corner of the binned box [m].
    lo: DVec3,
    /// Cells per metre (a hair below 1 / width, so rounding never puts points closer than a
    /// width two cells apart).
    inv: f64,
    /// Cells along x, y, z without the margins.
    n: [usize; 3],
    /// Cells along x and y with the margins (x fastest).
    stride: [usize; 2],
    /// Offsets of each cell's points in the sorted arrays; one per cell + 1.
    start: Vec<u32>,
    /// Index of each sorted point in the caller's arrays.
    order: Vec<u32>,
    /// (x, y, z, extent) of each sorted point [m].
    packed: Vec<[f64; 4]>,
    /// Cell of each sorted point.
    cell: Vec<u32>,
}

impl CellBins {
    /// Bins `positions` [m] with extents `extent` [m] (equal lengths, below 2^32 points) into
    /// cells at least `width` [m] wide; `width` must be at least the largest e_a + e_b of
    /// any two points with finite extents. Fails, naming the point, for a non-finite position.
    pub(crate) fn build(positions: &[DVec3], extent: &[f64], width: f64) -> Result<Self, DemError> {
        let n = positions.len().min(extent.len());
        if n >= u32::MAX as usize {
            return Err(DemError::NeighbourGrid {
                reason: format!("{n} grains exceed the limit of {} per list", u32::MAX - 1),
            });
        }
        if !(width.is_finite() && width > 0.0) {
            return Err(DemError::NeighbourGrid {
                reason: format!("cell width {width} m must be finite and > 0"),
            });
        }
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for (a, p) in positions[..n].iter().enumerate() {
            if !p.is_finite() {
                return Err(DemError::NeighbourGrid {
                    reason: format!("grain {a} has the non-finite position {p:?}"),
                });
            }
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if n == 0 {
            (lo, hi) = (DVec3::ZERO, DVec3::ZERO);
        }
        // Coarser cells when a far-away point would need too many.
        let mut width = width;
        let (inv, cells) = loop {
            let inv = (1.0 - 1e-9) / width;
            let c = ((hi - lo) * inv).floor() + 1.0;
            let total = (c.x + 2.0) * (c.y + 2.0) * (c.z + 1.0);
            if total <= MAX_CELLS {
                break (inv, [c.x as usize, c.y as usize, c.z as usize]);
            }
            width *= 2.0;
        };
        let stride = [cells[0] + 2, cells[1] + 2];
        let n_cells = stride[0] * stride[1] * (cells[2] + 1);
        let cell_of = |p: DVec3| -> u32 {
            let c = (p - lo) * inv;
            // Non-negative by construction; `as` floors and saturates.
            let cx = (c.x as usize).min(cells[0] - 1) + 1;
            let cy = (c.y as usize).min(cells[1] - 1) + 1;
            let cz = (c.z as usize).min(cells[2] - 1);
            ((cz * stride[1] + cy) * stride[0] + cx) as u32
        };
        let of_point: Vec<u32> = positions[..n].par_iter().map(|p| cell_of(*p)).collect();
        // Stable counting sort on the cell.
        let mut start = vec![0u32; n_cells + 1];
        for &c in &of_point {
            start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; n];
        for (a, &c) in of_point.iter().enumerate() {
            let slot = &mut fill[c as usize];
            order[*slot as usize] = a as u32;
            *slot += 1;
        }
        let (packed, cell): (Vec<[f64; 4]>, Vec<u32>) = order
            .par_iter()
            .map(|&a| {
                let (p, a) = (positions[a as usize], a as usize);
                ([p.x, p.y, p.z, extent[a]], of_point[a])
            })
            .unzip();
        Ok(Self {
            lo,
            inv,
            n: cells,
            stride,
            start,
            order,
            packed,
            cell,
        })
    }

    /// Every close pair (see the module doc) once, as (index, index) in the caller's numbering,
    /// in a fixed order (independent of the thread count).
    pub(crate) fn close_pairs(&self) -> Vec<(u32, u32)> {
        let np = self.order.len();
        let parts: Vec<Vec<(u32, u32)>> = (0..np.div_ceil(WALK_CHUNK))
            .into_par_iter()
            .map(|c| {
                let lo = c * WALK_CHUNK;
                let hi = (lo + WALK_CHUNK).min(np);
                let mut out = Vec::with_capacity(4 * (hi - lo));
                let mut buf = [0u32; HIT_BUF];
                for p in lo..hi {
                    self.walk(p, &mut buf, &mut out);
                }
                out
            })
            .collect();
        let mut all = Vec::with_capacity(parts.iter().map(Vec::len).sum());
        for v in parts {
            all.extend_from_slice(&v);
        }
        all
    }

    /// The half-stencil pairs of sorted point `p`, appended to `out`.
    #[inline(always)]
    fn walk(&self, p: usize, buf: &mut [u32; HIT_BUF], out: &mut Vec<(u32, u32)>) {
        let [xa, ya, za, ea] = self.packed[p];
        if ea.is_nan() {
            return;
        }
        let c = self.cell[p] as usize;
        let (sx, sxy) = (self.stride[0], self.stride[0] * self.stride[1]);
        let st = &self.start;
        // Own cell after p and the +x cell; the +y row; the +z layer's three rows.
        let runs = [
            (p + 1, st[c + 2] as usize),
            (st[c + sx - 1] as usize, st[c + sx + 2] as usize),
            (st[c + sxy - sx - 1] as usize, st[c + sxy - sx + 2] as usize),
            (st[c + sxy - 1] as usize, st[c + sxy + 2] as usize),
            (st[c + sxy + sx - 1] as usize, st[c + sxy + sx + 2] as usize),
        ];
        let a = self.order[p];
        let mut nh = 0usize;
        for (s, e) in runs {
            let pk = &self.packed[s..e];
            for (o, &[x, y, z, eb]) in pk.iter().enumerate() {
                let (dx, dy, dz) = (xa - x, ya - y, za - z);
                let sum = ea + eb;
                buf[nh & (HIT_BUF - 1)] = (s + o) as u32;
                // NaN extents compare false: such points are skipped.
                nh += usize::from(dx * dx + dy * dy + dz * dz < sum * sum);
                if nh == HIT_BUF {
                    out.extend(buf.iter().map(|&q| (a, self.order[q as usize])));
                    nh = 0;
                }
            }
        }
        out.extend(buf[..nh].iter().map(|&q| (a, self.order[q as usize])));
    }

    /// Calls `f(b)` (caller's index) for every point in the cells that the cube of half-side
    /// `reach` [m] around `x` touches (the point at `x` itself included, if binned); the caller
    /// tests the distance. Ascending cell, then storage order.
    pub(crate) fn for_each_near(&self, x: DVec3, reach: f64, mut f: impl FnMut(usize)) {
        if self.order.is_empty() || !(x.is_finite() && reach.is_finite()) {
            return;
        }
        let range = |lo: f64, hi: f64, n: usize| -> (usize, usize) {
            let c0 = (((lo * self.inv).floor()).max(0.0) as usize).min(n - 1);
            let c1 = (((hi * self.inv).floor()).max(0.0) as usize).min(n - 1);
            (c0, c1)
        };
        let (a, b) = (x - self.lo - reach, x - self.lo + reach);
        let (x0, x1) = range(a.x, b.x, self.n[0]);
        let (y0, y1) = range(a.y, b.y, self.n[1]);
        let (z0, z1) = range(a.z, b.z, self.n[2]);
        for cz in z0..=z1 {
            for cy in y0..=y1 {
                let row = (cz * self.stride[1] + cy + 1) * self.stride[0];
                let s = self.start[row + x0 + 1] as usize;
                let e = self.start[row + x1 + 2] as usize;
                for &b in &self.order[s..e] {
                    f(b as usize);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Every close pair found once, none else: against the all-pairs test on a random cloud
    /// with extents from 0.1 to 1 of the half cell width, some NaN, in a box that spans several
    /// hundred cells (exact set equality is the check).
    #[test]
    fn half_stencil_pairs_equal_brute_force() {
        let mut rng = SplitMix64::new(7);
        let n = 3000;
        let pos: Vec<DVec3> = (0..n)
            .map(|_| DVec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 0.05)
            .collect();
        let width = 4e-3;
        let ext: Vec<f64> = (0..n)
            .map(|k| {
                if k % 97 == 5 {
                    f64::NAN
                } else {
                    (0.1 + 0.9 * rng.uniform()) * 0.5 * width
                }
            })
            .collect();
        let bins = CellBins::build(&pos, &ext, width).unwrap();
        let mut got: Vec<(u32, u32)> = bins
            .close_pairs()
            .into_iter()
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        got.sort_unstable();
        let mut want = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                let s = ext[a] + ext[b];
                if (pos[a] - pos[b]).length_squared() < s * s {
                    want.push((a as u32, b as u32));
                }
            }
        }
        assert!(
            want.len() > 1000,
            "{} pairs: the test needs many",
            want.len()
        );
        assert_eq!(got, want);
        // The near query covers every point within the reach.
        let x = pos[11];
        let mut near = Vec::new();
        bins.for_each_near(x, 2.5 * width, |b| near.push(b));
        for (b, p) in pos.iter().enumerate() {
            if (*p - x).length() < 2.5 * width {
                assert!(near.contains(&b), "point {b} missed");
            }
        }
    }

    /// A non-finite position is refused with its index.
    #[test]
    fn non_finite_position_is_named() {
        let pos = [DVec3::ZERO, DVec3::new(f64::NAN, 0.0, 0.0)];
        let err = CellBins::build(&pos, &[1.0, 1.0], 1.0).unwrap_err();
        assert!(err.to_string().contains("grain 1"), "{err}");
    }
}
