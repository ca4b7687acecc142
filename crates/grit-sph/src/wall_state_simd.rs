//! The two fluid gathers of the Adami wall-state extrapolation (`adami_boundary.rs`): the
//! wet-side sums [`WetSums`] around a wall particle and the fluid Shepard sum `S_f` of its
//! wet fraction, four cell slots at a time with AVX2 intrinsics on x86-64 CPUs that report
//! AVX2 at run time ([`WallSimd::plan`], decided once per call of the extrapolation); other
//! CPUs, and kernels other than `WendlandC2::new(h)`, keep the scalar gathers.
//!
//! Bit-identical to the scalar gathers (`wet_sums_scalar`, `fluid_sum_scalar`), which visit
//! `CellGrid::for_each_within`'s particles, in two stages per query:
//! 1. `scan`: the query's slot ranges from `CellGrid::for_each_range_from` (its cells in the
//!    visit order, whole rows where their cells follow each other with one periodic shift),
//!    four slots at a time: `d = q_s - x_k`, `r2 = (dx dx + dy dy) + dz dz < (2h)^2` (the slot
//!    with `r2 == 0` included, as in `for_each_within`) and the geometric wet-side test
//!    `-(w . n) - depth > 0` (`w = d`, or `d - (x_m - x_w)` for `S_f`) as masks; the slots
//!    that pass are packed, in order and without branches, into a `Candidates` buffer.
//! 2. Groups of four of those through the vector arithmetic: the occlusion test per lane
//!    (skipped where no fluid particle has occluders, when it is false for all; an occluded
//!    lane adds +0.0, which leaves a sum that starts at +0.0 as it is),
//!    `WendlandC2::value(r2.sqrt())` with the same IEEE operations in the same order (the
//!    `q >= 2` arm a blend to +0.0; no fused multiply-add is formed), the products `p_f W`,
//!    `d (rho_f W)`, `v_f W` (or `m_f / rho_f W`), added lane by lane in candidate order, the
//!    vectors as two (4 x f64) accumulators `[sw, sp, srr.x, srr.y]`, `[srr.z, sv.x, sv.y,
//!    sv.z]` (component by component the scalar additions), the nearest phase with strict `<`
//!    in order. The fewer than four left over go through the scalar `WetSums::add`.
//!
//! The cell-ordered positions are copied per axis once per plan ([`WallSimd::plan`]) and read
//! four slots at a time, like the candidate buffer (its storage grown before each range),
//! through `fluid_pair_simd.rs`'s bounds-checked `load4` / `store4` subslices; the fluid data
//! by checked indexing. The only `unsafe` left is the pack table's read (a fixed array) and
//! entering the `#[target_feature]` code, which a `WallSimd` (holding an `Avx2` token)
//! permits; each `unsafe` block says why it is sound. The boundary sum `S_b` of the wet fraction is not
//! gathered here: `adami_boundary::WallSumCache` keeps it while the wall set's geometry is
//! unchanged.

#![allow(unsafe_code)]

use crate::adami_boundary::{FluidView, WetSums};
use crate::cell_grid::CellGrid;
use crate::fluid_pair_simd::{Avx2, Candidates};
use crate::wall_occlusion::Occlusion;
use crate::wendland::WendlandC2;
use glam::DVec3;

/// The AVX2 gathers for one kernel; exists only where the CPU has AVX2 (an [`Avx2`] token).
#[derive(Debug, Clone)]
pub(crate) struct WallSimd {
    /// Proof of AVX and AVX2 (from `Avx2::detect`), so that a `WallSimd` exists only where
    /// the AVX2 code may run; its `wide()` picks the AVX-512 scan.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    avx2: Avx2,
    /// Kernel normalisation `21 / (16 pi h^3)`, 1/m^3, as `WendlandC2::new` computes it.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    alpha: f64,
    /// `1 / h`, 1/m.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    inv_h: f64,
    /// Support radius `2h`, m.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    support: f64,
    /// Whether any fluid particle has occluders (a thin wall): otherwise the occlusion test,
    /// false for every particle, is skipped.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    occluders: bool,
    /// The fluid grid's cell-ordered positions per axis (m), for four-slot vector loads.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    xyz: [Vec<f64>; 3],
}

/// The slot ranges of one query in visit order, kept between queries (one per task) so the
/// vector keeps its capacity: `(qs, start, end)` with `qs` the query point with the range's
/// periodic shift (m) and slots `start..end`; empty ranges left out.
#[derive(Debug, Clone, Default)]
struct RangeList {
    /// `(qs, start, end)` per range, in visit order.
    items: Vec<(DVec3, usize, usize)>,
}

/// Buffers of the gathers, one per task (kept between wall particles).
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    /// The query's slot ranges.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    ranges: RangeList,
    /// The slots that pass the distance and wet-side tests (their `index` is not used).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    cand: Candidates,
}

impl RangeList {
    /// Refills the list with the ranges of `grid.for_each_range_from(q, radius, 0, ..)`, in
    /// its order.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    fn fill(&mut self, grid: &CellGrid, q: DVec3, radius: f64) {
        self.items.clear();
        grid.for_each_range_from(q, radius, 0, |qs, s, e| {
            if s < e {
                self.items.push((qs, s, e));
            }
        });
    }
}

/// `alpha` and `1/h` of `WendlandC2::new(h)`, operation for operation, or `None` when
/// `kernel` is not what `WendlandC2::new` gives or the replica of `value` differs from it at
/// a few radii.
fn kernel_constants(kernel: &WendlandC2) -> Option<(f64, f64)> {
    let h = kernel.h;
    if !(h.is_finite() && h > 0.0) || *kernel != WendlandC2::new(h) {
        return None;
    }
    let alpha = 21.0 / (16.0 * std::f64::consts::PI * h * h * h);
    let inv_h = 1.0 / h;
    let replica = |r: f64| {
        let q = r * inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        alpha * t2 * t2 * (2.0 * q + 1.0)
    };
    let same = [0.0, 0.1, 0.5, 0.77, 1.0, 1.3, 1.9, 1.999, 2.0]
        .iter()
        .all(|&f| replica(f * h).to_bits() == kernel.value(f * h).to_bits());
    same.then_some((alpha, inv_h))
}

impl WallSimd {
    /// The AVX2 gathers for `kernel` where the CPU has AVX2 (checked here: call once per
    /// pass), `None` otherwise or for a kernel other than `WendlandC2::new(h)`.
    /// `occlusion` holds the lists of the `n_fluid` fluid particles, `grid` is the fluid grid
    /// the gathers will query (a gather given another grid runs the scalar one).
    pub(crate) fn plan(
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        n_fluid: usize,
        grid: &CellGrid,
    ) -> Option<Self> {
        Self::with(Avx2::detect()?, kernel, occlusion, n_fluid, grid)
    }

    /// [`WallSimd::plan`] with the CPU check done by the caller.
    pub(crate) fn with(
        avx2: Avx2,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        n_fluid: usize,
        grid: &CellGrid,
    ) -> Option<Self> {
        let (alpha, inv_h) = kernel_constants(kernel)?;
        let pos = grid.sorted_positions();
        Some(Self {
            avx2,
            alpha,
            inv_h,
            support: kernel.support(),
            occluders: (0..n_fluid).any(|i| occlusion.flagged(i)),
            xyz: [
                pos.iter().map(|p| p.x).collect(),
                pos.iter().map(|p| p.y).collect(),
                pos.iter().map(|p| p.z).collect(),
            ],
        })
    }

    /// Whether `grid` is (by its length) the grid this plan was made for.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    fn serves(&self, grid: &CellGrid) -> bool {
        grid.sorted_positions().len() == self.xyz[0].len()
    }

    /// The [`WetSums`] of the wall particle at `xw` (m; normal `n`, `depth` in m): bit for bit
    /// those of `wet_sums_scalar`.
    #[allow(clippy::too_many_arguments)]
    #[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables))]
    pub(crate) fn wet_sums(
        &self,
        fluid: &FluidView<'_>,
        grid: &CellGrid,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        xw: &DVec3,
        n: &DVec3,
        depth: f64,
        scratch: &mut Scratch,
    ) -> WetSums {
        #[cfg(target_arch = "x86_64")]
        if self.serves(grid) {
            // SAFETY: an `Avx2` token exists only where `Avx2::detect` found AVX and AVX2.
            return unsafe {
                avx2::wet_sums(self, fluid, grid, kernel, occlusion, xw, n, depth, scratch)
            };
        }
        crate::adami_boundary::wet_sums_scalar(fluid, grid, kernel, occlusion, *xw, *n, depth)
    }

    /// The fluid Shepard sum `S_f = sum_f m_f / rho_f W(x_m - x_f)` at `xm` (m) over the
    /// fluid on the wet side of the wall particle at `xw` (normal `n`, `depth` in m): bit for
    /// bit `fluid_sum_scalar`.
    #[allow(clippy::too_many_arguments)]
    #[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables))]
    pub(crate) fn fluid_sum(
        &self,
        fluid: &FluidView<'_>,
        grid: &CellGrid,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        xw: &DVec3,
        xm: DVec3,
        n: &DVec3,
        depth: f64,
        scratch: &mut Scratch,
    ) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if self.serves(grid) {
            // SAFETY: an `Avx2` token exists only where `Avx2::detect` found AVX and AVX2.
            return unsafe {
                avx2::fluid_sum(
                    self, fluid, grid, kernel, occlusion, xw, xm, n, depth, scratch,
                )
            };
        }
        crate::adami_boundary::fluid_sum_scalar(fluid, grid, kernel, occlusion, *xw, xm, *n, depth)
    }
}

/// The AVX2 code: callable only with an `Avx2` token's proof (through `WallSimd`).
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{RangeList, Scratch, WallSimd};
    use crate::adami_boundary::{FluidView, WetSums};
    use crate::cell_grid::CellGrid;
    use crate::fluid_pair_simd::Candidates;
    use crate::fluid_pair_simd::LANES;
    use crate::fluid_pair_simd::PACK;
    use crate::fluid_pair_simd::avx2::{dot, lanes, sel, transpose};
    use crate::fluid_pair_simd::avx2::{load4, store4};
    use crate::wall_occlusion::Occlusion;
    use crate::wendland::WendlandC2;
    use core::arch::x86_64::*;
    use glam::DVec3;

    /// Per-query constants of a gather: the kernel, the wall particle's normal and depth,
    /// as vectors.
    struct Consts {
        /// Kernel normalisation, 1/m^3.
        alpha: __m256d,
        /// `1 / h`, 1/m.
        inv_h: __m256d,
        /// `(2h)^2`, m^2.
        r2max: __m256d,
        /// The wall particle's unit normal per axis.
        n: [__m256d; 3],
        /// The wall particle's depth, m.
        depth: __m256d,
    }

    impl Consts {
        /// The constants of plan `s` for a wall particle with normal `n` and `depth` (m).
        #[inline]
        #[target_feature(enable = "avx,avx2")]
        fn new(s: &WallSimd, n: &DVec3, depth: f64) -> Self {
            Self {
                alpha: _mm256_set1_pd(s.alpha),
                inv_h: _mm256_set1_pd(s.inv_h),
                r2max: _mm256_set1_pd(s.support * s.support),
                n: [
                    _mm256_set1_pd(n.x),
                    _mm256_set1_pd(n.y),
                    _mm256_set1_pd(n.z),
                ],
                depth: _mm256_set1_pd(depth),
            }
        }

        /// Lanes (bit k: lane k) with `r2 < r2max` and `-(w . n) - depth > 0`.
        #[inline]
        #[target_feature(enable = "avx,avx2")]
        fn pass(&self, r2: __m256d, w: [__m256d; 3]) -> i32 {
            let side = _mm256_sub_pd(
                _mm256_xor_pd(dot(w, self.n), _mm256_set1_pd(-0.0)),
                self.depth,
            );
            _mm256_movemask_pd(_mm256_and_pd(
                _mm256_cmp_pd::<_CMP_LT_OQ>(r2, self.r2max),
                _mm256_cmp_pd::<_CMP_GT_OQ>(side, _mm256_setzero_pd()),
            ))
        }

        /// `WendlandC2::value(r2.sqrt())` per lane: `q = r (1/h)`, `t = 1 - 0.5 q`,
        /// `((alpha t^2) t^2) (2 q + 1)`, +0.0 where `q >= 2`.
        #[inline]
        #[target_feature(enable = "avx,avx2")]
        fn value(&self, r2: __m256d) -> __m256d {
            let (one, two) = (_mm256_set1_pd(1.0), _mm256_set1_pd(2.0));
            let q = _mm256_mul_pd(_mm256_sqrt_pd(r2), self.inv_h);
            let t = _mm256_sub_pd(one, _mm256_mul_pd(_mm256_set1_pd(0.5), q));
            let t2 = _mm256_mul_pd(t, t);
            let w = _mm256_mul_pd(
                _mm256_mul_pd(_mm256_mul_pd(self.alpha, t2), t2),
                _mm256_add_pd(_mm256_mul_pd(two, q), one),
            );
            sel(_mm256_cmp_pd::<_CMP_GE_OQ>(q, two), _mm256_setzero_pd(), w)
        }
    }

    /// Clears the bits of `m` whose lanes a thin wall occludes: `occlusion.blocks_wall(j, -w,
    /// n, depth)` for the lanes that passed, `j = slots[k]` (the scalar `wet`'s second test).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn occlude(
        occlusion: &Occlusion,
        slots: &[u32],
        w: [__m256d; 3],
        n: DVec3,
        depth: f64,
        mut m: i32,
    ) -> i32 {
        let mut any = false;
        for k in 0..LANES {
            any |= m & (1 << k) != 0 && occlusion.flagged(slots[k] as usize);
        }
        if !any {
            return m;
        }
        let (wx, wy, wz) = (lanes(w[0]), lanes(w[1]), lanes(w[2]));
        for k in 0..LANES {
            let d = DVec3::new(wx[k], wy[k], wz[k]);
            if m & (1 << k) != 0 && occlusion.blocks_wall(slots[k] as usize, -d, n, depth) {
                m &= !(1 << k);
            }
        }
        m
    }

    /// Collects into `cand` (emptied first), in the query's visit order, the slots of the
    /// ranges `list` that pass the distance test and the geometric wet-side test (see the
    /// module docs): their slot, `r2 = |q_s - x_k|^2` (m^2) and the wet-side vector
    /// `w = (q_s - x_k) - off` (m) as `dx, dy, dz`. Four slots at a time, the kept lanes packed
    /// to the front without branches; the fewer than four slots at the grid's end one by one
    /// with the same operations.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn scan(
        c: &Consts,
        xyz: &[Vec<f64>; 3],
        list: &RangeList,
        off: DVec3,
        n: DVec3,
        depth: f64,
        cand: &mut Candidates,
    ) {
        cand.n = 0;
        let offv = [
            _mm256_set1_pd(off.x),
            _mm256_set1_pd(off.y),
            _mm256_set1_pd(off.z),
        ];
        let r2max = lanes(c.r2max)[0];
        for &(qs, start, end) in &list.items {
            let q = [
                _mm256_set1_pd(qs.x),
                _mm256_set1_pd(qs.y),
                _mm256_set1_pd(qs.z),
            ];
            cand.reserve(end - start + LANES);
            let mut k = start;
            while k < end {
                if k + LANES > xyz[0].len() {
                    super::scan_tail(xyz, qs, off, n, depth, r2max, k..end, cand);
                    break;
                }
                let d = [
                    _mm256_sub_pd(q[0], load4(&xyz[0], k)),
                    _mm256_sub_pd(q[1], load4(&xyz[1], k)),
                    _mm256_sub_pd(q[2], load4(&xyz[2], k)),
                ];
                let r2 = dot(d, d);
                let w = [
                    _mm256_sub_pd(d[0], offv[0]),
                    _mm256_sub_pd(d[1], offv[1]),
                    _mm256_sub_pd(d[2], offv[2]),
                ];
                let mut m = c.pass(r2, w) as usize;
                if end - k < LANES {
                    m &= (1 << (end - k)) - 1;
                }
                let i = cand.n;
                // SAFETY: `PACK.1[m]` is eight i32 (m < 16), read unaligned.
                let perm = unsafe { _mm256_loadu_si256(PACK.1[m].as_ptr() as *const __m256i) };
                let packed = |v: __m256d| {
                    _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), perm))
                };
                store4(&mut cand.dx, i, packed(w[0]));
                store4(&mut cand.dy, i, packed(w[1]));
                store4(&mut cand.dz, i, packed(w[2]));
                store4(&mut cand.r2, i, packed(r2));
                let lane = &PACK.0[m];
                let slot = &mut cand.slot[i..i + LANES];
                for t in 0..LANES {
                    slot[t] = k as u32 + lane[t];
                }
                cand.n += m.count_ones() as usize;
                k += LANES;
            }
        }
    }

    /// Lanes for the set bits of `m`, all ones.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn mask(m: i32) -> __m256d {
        let bits = _mm256_setr_epi64x(1, 2, 4, 8);
        _mm256_castsi256_pd(_mm256_cmpeq_epi64(
            _mm256_and_si256(_mm256_set1_epi64x(i64::from(m)), bits),
            bits,
        ))
    }

    /// The particle indices of four candidates' slots.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn particles(order: &[u32], slots: &[u32]) -> [u32; LANES] {
        [
            order[slots[0] as usize],
            order[slots[1] as usize],
            order[slots[2] as usize],
            order[slots[3] as usize],
        ]
    }

    /// See [`WallSimd::wet_sums`].
    ///
    /// # Safety
    /// The CPU must have AVX and AVX2.
    #[allow(clippy::too_many_arguments)]
    #[target_feature(enable = "avx,avx2")]
    pub(super) unsafe fn wet_sums(
        s: &WallSimd,
        fluid: &FluidView<'_>,
        grid: &CellGrid,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        xw: &DVec3,
        n: &DVec3,
        depth: f64,
        scratch: &mut Scratch,
    ) -> WetSums {
        let c = Consts::new(s, n, depth);
        let order = grid.cell_order();
        let (list, cand) = (&mut scratch.ranges, &mut scratch.cand);
        list.fill(grid, *xw, s.support);
        if s.avx2.wide() {
            // SAFETY: `wide()` is true only where `Avx2::detect` found AVX-512F and AVX-512VL.
            unsafe {
                super::avx512::scan(
                    &s.xyz,
                    list,
                    DVec3::ZERO,
                    *n,
                    depth,
                    cand,
                    s.support * s.support,
                )
            };
        } else {
            scan(&c, &s.xyz, list, DVec3::ZERO, *n, depth, cand);
        }
        let mut out = WetSums::default();
        let mut acc1 = _mm256_setzero_pd();
        let mut acc2 = _mm256_setzero_pd();
        let groups = cand.n / LANES;
        for g in 0..groups {
            let o = g * LANES;
            let js = particles(order, &cand.slot[o..o + LANES]);
            let d = [load4(&cand.dx, o), load4(&cand.dy, o), load4(&cand.dz, o)];
            let mut m = 0b1111;
            if s.occluders {
                m = occlude(occlusion, &js, d, *n, depth, m);
            }
            let r2 = load4(&cand.r2, o);
            let w = c.value(r2);
            let (mut p, mut rho) = ([0.0; LANES], [0.0; LANES]);
            let (mut vx, mut vy, mut vz) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                let f = js[l] as usize;
                p[l] = fluid.pressure[f];
                rho[l] = fluid.density[f];
                let v = fluid.velocity[f];
                (vx[l], vy[l], vz[l]) = (v.x, v.y, v.z);
            }
            let vec = |a: [f64; LANES]| _mm256_setr_pd(a[0], a[1], a[2], a[3]);
            let rw = _mm256_mul_pd(vec(rho), w);
            let mut rows1 = [
                w,
                _mm256_mul_pd(vec(p), w),
                _mm256_mul_pd(d[0], rw),
                _mm256_mul_pd(d[1], rw),
            ];
            let mut rows2 = [
                _mm256_mul_pd(d[2], rw),
                _mm256_mul_pd(vec(vx), w),
                _mm256_mul_pd(vec(vy), w),
                _mm256_mul_pd(vec(vz), w),
            ];
            if m != 0b1111 {
                // Occluded lanes add +0.0, which leaves the sums (never -0.0) as they are.
                let keep = mask(m);
                let zero = _mm256_setzero_pd();
                for r in rows1.iter_mut().chain(rows2.iter_mut()) {
                    *r = sel(keep, *r, zero);
                }
            }
            // Lane l of column l: candidate l's terms `[W, p W, d (rho W)]`, `[.., v W]`,
            // added in candidate order.
            let (t1, t2) = (transpose(rows1), transpose(rows2));
            for l in 0..LANES {
                acc1 = _mm256_add_pd(acc1, t1[l]);
                acc2 = _mm256_add_pd(acc2, t2[l]);
            }
            let r2 = lanes(r2);
            for l in 0..LANES {
                if m & (1 << l) != 0 && r2[l] < out.best_r2 {
                    out.best_r2 = r2[l];
                    out.best_phase = fluid.phase[js[l] as usize];
                }
            }
        }
        store(&mut out, acc1, acc2);
        for i in groups * LANES..cand.n {
            let f = order[cand.slot[i] as usize] as usize;
            let d = DVec3::new(cand.dx[i], cand.dy[i], cand.dz[i]);
            if !occlusion.blocks_wall(f, -d, *n, depth) {
                out.add(kernel, fluid, f, d, cand.r2[i]);
            }
        }
        out
    }

    /// The accumulators' sums into `out`: `[sw, sp, srr.x, srr.y]`, `[srr.z, sv.x, sv.y, sv.z]`.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn store(out: &mut WetSums, acc1: __m256d, acc2: __m256d) {
        let (a1, a2) = (lanes(acc1), lanes(acc2));
        out.sw = a1[0];
        out.sp = a1[1];
        out.srr = DVec3::new(a1[2], a1[3], a2[0]);
        out.sv = DVec3::new(a2[1], a2[2], a2[3]);
    }

    /// See [`WallSimd::fluid_sum`].
    ///
    /// # Safety
    /// The CPU must have AVX and AVX2.
    #[allow(clippy::too_many_arguments)]
    #[target_feature(enable = "avx,avx2")]
    pub(super) unsafe fn fluid_sum(
        s: &WallSimd,
        fluid: &FluidView<'_>,
        grid: &CellGrid,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        xw: &DVec3,
        xm: DVec3,
        n: &DVec3,
        depth: f64,
        scratch: &mut Scratch,
    ) -> f64 {
        let c = Consts::new(s, n, depth);
        let order = grid.cell_order();
        let (list, cand) = (&mut scratch.ranges, &mut scratch.cand);
        list.fill(grid, xm, s.support);
        // The wet-side test of the wall particle: w = d_m - (x_m - x_w).
        if s.avx2.wide() {
            // SAFETY: `wide()` is true only where `Avx2::detect` found AVX-512F and AVX-512VL.
            unsafe {
                super::avx512::scan(
                    &s.xyz,
                    list,
                    xm - *xw,
                    *n,
                    depth,
                    cand,
                    s.support * s.support,
                )
            };
        } else {
            scan(&c, &s.xyz, list, xm - *xw, *n, depth, cand);
        }
        let mut sum = 0.0;
        let groups = cand.n / LANES;
        for g in 0..groups {
            let o = g * LANES;
            let js = particles(order, &cand.slot[o..o + LANES]);
            let mut m = 0b1111;
            if s.occluders {
                let d = [load4(&cand.dx, o), load4(&cand.dy, o), load4(&cand.dz, o)];
                m = occlude(occlusion, &js, d, *n, depth, m);
            }
            let (mut mass, mut rho) = ([0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                let f = js[l] as usize;
                mass[l] = fluid.mass[f];
                rho[l] = fluid.density[f];
            }
            let vec = |a: [f64; LANES]| _mm256_setr_pd(a[0], a[1], a[2], a[3]);
            let w = c.value(load4(&cand.r2, o));
            let term = lanes(_mm256_mul_pd(_mm256_div_pd(vec(mass), vec(rho)), w));
            for (l, t) in term.iter().enumerate() {
                if m & (1 << l) != 0 {
                    sum += t;
                }
            }
        }
        for i in groups * LANES..cand.n {
            let f = order[cand.slot[i] as usize] as usize;
            let d = DVec3::new(cand.dx[i], cand.dy[i], cand.dz[i]);
            if !occlusion.blocks_wall(f, -d, *n, depth) {
                sum += fluid.mass[f] / fluid.density[f] * kernel.value(cand.r2[i].sqrt());
            }
        }
        sum
    }
}

/// The vector scans' last slots (fewer than a group before the end of the coordinates) one
/// by one with the same operations: slot l is kept where `r2 = |q_s - x_l|^2 < r2max` (m^2)
/// and `-(w . n) - depth > 0`, `w = (q_s - x_l) - off` (m), stored as `dx, dy, dz`.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::too_many_arguments)]
fn scan_tail(
    xyz: &[Vec<f64>; 3],
    qs: DVec3,
    off: DVec3,
    n: DVec3,
    depth: f64,
    r2max: f64,
    slots: std::ops::Range<usize>,
    cand: &mut Candidates,
) {
    for l in slots {
        let d = qs - DVec3::new(xyz[0][l], xyz[1][l], xyz[2][l]);
        let r2 = d.length_squared();
        let w = d - off;
        if r2 < r2max && -w.dot(n) - depth > 0.0 {
            let i = cand.n;
            cand.slot[i] = l as u32;
            (cand.dx[i], cand.dy[i], cand.dz[i]) = (w.x, w.y, w.z);
            cand.r2[i] = r2;
            cand.n += 1;
        }
    }
}

/// The wet-side candidate scan of the gathers eight slots at a time with AVX-512 (masked
/// compares, the kept lanes compressed in registers): the same IEEE operations per lane as the
/// AVX2 scan (`avx2::scan`), so the same candidates with the same bits in the same order.
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::RangeList;
    use crate::fluid_pair_simd::Candidates;
    use crate::fluid_pair_simd::avx512::{WIDE, append};
    use core::arch::x86_64::*;
    use glam::DVec3;

    /// The slots of `list` (ranges of the fluid grid's cell-ordered coordinates `xyz`, m)
    /// within the support (`r2 < r2max`, m^2) that lie on the wet side of the wall particle
    /// with normal `n` and `depth` (m): `-(w . n) - depth > 0` with `w = (q_s - x_k) - off`
    /// (m), stored as `dx, dy, dz`.
    ///
    /// # Safety
    /// The CPU must have AVX, AVX2, AVX-512F and AVX-512VL.
    #[target_feature(enable = "avx,avx2,avx512f,avx512vl")]
    pub(super) unsafe fn scan(
        xyz: &[Vec<f64>; 3],
        list: &RangeList,
        off: DVec3,
        n: DVec3,
        depth: f64,
        cand: &mut Candidates,
        r2max: f64,
    ) {
        cand.n = 0;
        let offv = [
            _mm512_set1_pd(off.x),
            _mm512_set1_pd(off.y),
            _mm512_set1_pd(off.z),
        ];
        let nv = [
            _mm512_set1_pd(n.x),
            _mm512_set1_pd(n.y),
            _mm512_set1_pd(n.z),
        ];
        let (r2m, dep, zero) = (
            _mm512_set1_pd(r2max),
            _mm512_set1_pd(depth),
            _mm512_setzero_pd(),
        );
        let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let len = xyz[0].len().min(xyz[1].len()).min(xyz[2].len());
        let load = |v: &[f64], k: usize| {
            let s = &v[k..k + WIDE];
            // SAFETY: `s` is a bounds-checked subslice of eight f64 (unaligned load).
            unsafe { _mm512_loadu_pd(s.as_ptr()) }
        };
        let dot = |a: [__m512d; 3], b: [__m512d; 3]| {
            _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(a[0], b[0]), _mm512_mul_pd(a[1], b[1])),
                _mm512_mul_pd(a[2], b[2]),
            )
        };
        for &(qs, start, end) in &list.items {
            let q = [
                _mm512_set1_pd(qs.x),
                _mm512_set1_pd(qs.y),
                _mm512_set1_pd(qs.z),
            ];
            cand.reserve(end - start + WIDE);
            let mut k = start;
            while k < end {
                if k + WIDE > len {
                    super::scan_tail(xyz, qs, off, n, depth, r2max, k..end, cand);
                    break;
                }
                let d = [
                    _mm512_sub_pd(q[0], load(&xyz[0], k)),
                    _mm512_sub_pd(q[1], load(&xyz[1], k)),
                    _mm512_sub_pd(q[2], load(&xyz[2], k)),
                ];
                let r2 = dot(d, d);
                let w = [
                    _mm512_sub_pd(d[0], offv[0]),
                    _mm512_sub_pd(d[1], offv[1]),
                    _mm512_sub_pd(d[2], offv[2]),
                ];
                // -(w . n) - depth > 0, the negation as a sign flip (as the AVX2 scan).
                let side = _mm512_sub_pd(
                    _mm512_castsi512_pd(_mm512_xor_si512(
                        _mm512_castpd_si512(dot(w, nv)),
                        _mm512_set1_epi64(i64::MIN),
                    )),
                    dep,
                );
                let mut m = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(r2, r2m)
                    & _mm512_cmp_pd_mask::<_CMP_GT_OQ>(side, zero);
                if end - k < WIDE {
                    m &= ((1u32 << (end - k)) - 1) as u8;
                }
                let i = cand.n;
                let slots = _mm256_add_epi32(_mm256_set1_epi32(k as i32), lane);
                // The storage is `WIDE` longer than the list after `reserve`.
                cand.n = append(cand, i, m, w, r2, slots);
                k += WIDE;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Scratch, WallSimd};
    use crate::adami_boundary::{
        FluidView, WallSumCache, WetSums, extrapolate_with, fluid_sum_scalar, wet_sums_scalar,
    };
    use crate::cell_grid::CellGrid;
    use crate::eos::ResolvedEos;
    use crate::fluid_pair_simd::Avx2;
    use crate::fluid_pair_simd::tests::lcg;
    use crate::wall_occlusion::Occlusion;
    use crate::*;
    use glam::DVec3;

    /// The bits of a vector's components.
    fn bits3(v: DVec3) -> [u64; 3] {
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    }

    /// The bits of every field of a [`WetSums`].
    fn sum_bits(s: &WetSums) -> Vec<u64> {
        let mut b = vec![s.sw.to_bits(), s.sp.to_bits(), s.best_r2.to_bits()];
        b.extend(bits3(s.srr));
        b.extend(bits3(s.sv));
        b.push(u64::from(s.best_phase));
        b
    }

    #[test]
    fn gathers_match_the_scalar_gathers_bit_for_bit() {
        // Random fluid in a box (periodic and bounded axes), random states, and queries at
        // random points, at fluid particles (the r2 == 0 slot, which passes the wet-side test
        // where the depth is negative) and around the support edge, with random normals and
        // depths of both signs. Only where the CPU has AVX2 (the scalar gathers are the path
        // otherwise).
        let Some(avx2) = Avx2::detect() else {
            return;
        };
        let mut rnd = lcg(3);
        let (min, max) = (DVec3::ZERO, DVec3::new(1.0, 0.7, 0.5));
        let mut pos: Vec<DVec3> = (0..900)
            .map(|_| (DVec3::new(rnd(), rnd(), rnd()) + 0.5) * max)
            .collect();
        // Doubled particles of another phase: ties for the nearest phase (strict `<`).
        pos.extend_from_within(..60);
        let n = pos.len();
        let vel: Vec<DVec3> = (0..n).map(|_| DVec3::new(rnd(), rnd(), rnd())).collect();
        let rho: Vec<f64> = (0..n).map(|_| 1000.0 * (1.0 + 0.1 * rnd())).collect();
        let p: Vec<f64> = (0..n).map(|_| 1e4 * rnd()).collect();
        let mass: Vec<f64> = (0..n).map(|_| 0.008 * (1.0 + 0.1 * rnd())).collect();
        let phase: Vec<u8> = (0..n).map(|k| ((k + k / 900) % 3) as u8).collect();
        let fluid = FluidView {
            position: &pos,
            velocity: &vel,
            density: &rho,
            pressure: &p,
            mass: &mass,
            phase: &phase,
        };
        let kernel = crate::wendland::WendlandC2::new(0.06);
        let support = kernel.support();
        let occlusion = Occlusion::default();
        let mut list = Scratch::default();
        let (mut passed, mut total) = (0usize, 0usize);
        // The four-slot scan and (where the CPU has AVX-512) the eight-slot one.
        let periodics = [[false; 3], [true, false, false], [true; 3]];
        let runs = periodics.map(|p| [(p, avx2.narrow()), (p, avx2)]);
        for (periodic, token) in runs.into_iter().flatten() {
            let mut grid = CellGrid::default();
            grid.rebuild(min, max, support, periodic, &pos);
            let simd = WallSimd::with(token, &kernel, &occlusion, n, &grid).unwrap();
            for k in 0..600 {
                let nrm = DVec3::new(rnd(), rnd(), rnd()).normalize();
                let depth = match k % 3 {
                    0 => 0.0,
                    1 => -0.5 * support * (rnd() + 0.5),
                    _ => support * (rnd() + 0.5) * 0.7,
                };
                let xw = match k % 4 {
                    0 => pos[k % 60],
                    1 => pos[k % n] + nrm * support * (1.0 - 1e-15),
                    _ => (DVec3::new(rnd(), rnd(), rnd()) + 0.5) * max,
                };
                let xm = if k % 5 == 0 {
                    pos[(k * 7) % n]
                } else {
                    xw + (depth + 0.01) * nrm
                };
                let want = wet_sums_scalar(&fluid, &grid, &kernel, &occlusion, xw, nrm, depth);
                let got = simd.wet_sums(
                    &fluid, &grid, &kernel, &occlusion, &xw, &nrm, depth, &mut list,
                );
                assert_eq!(sum_bits(&want), sum_bits(&got), "{periodic:?} query {k}");
                let want = fluid_sum_scalar(&fluid, &grid, &kernel, &occlusion, xw, xm, nrm, depth);
                let got = simd.fluid_sum(
                    &fluid, &grid, &kernel, &occlusion, &xw, xm, &nrm, depth, &mut list,
                );
                assert_eq!(want.to_bits(), got.to_bits(), "{periodic:?} query {k}");
                total += 1;
                passed += usize::from(want > 0.0);
            }
        }
        assert!(passed > total / 4, "{passed} of {total}");
    }

    /// A tank partly filled (free surface below the lid, so wall particles stand above their
    /// fluid), jittered fluid with random velocities, optionally a thin plate standing in it
    /// (occluders), evaluated once so the grids, pressures and occlusion lists are built.
    fn scene(plate: bool) -> (SphSolver, Fluid, Vec<WallSet>) {
        let dx = 0.02;
        let tank = DVec3::new(0.24, 0.16, 0.2);
        let domain = Domain {
            min: DVec3::splat(-0.1),
            max: tank + 0.1,
            periodic: [false; 3],
        };
        let phase = FluidPhase {
            rest_density: 1000.0,
            eos: Eos::Tait {
                gamma: 7.0,
                sound_speed: SoundSpeed::Given(20.0),
            },
            viscosity: Viscosity {
                dynamic: 1e-3,
                artificial_alpha: 0.05,
            },
            pressure_floor: None,
        };
        let mut s = SphSettings::new(dx, phase, domain);
        s.phases.push(phase);
        s.thin_wall_occlusion = true;
        let mut solver = SphSolver::new(s).unwrap();
        let mut walls = vec![
            WallSet::box_tank(
                DVec3::ZERO,
                tank,
                dx,
                3,
                false,
                [false; 3],
                WallModel::Adami { slip: Slip::NoSlip },
            )
            .unwrap(),
        ];
        if plate {
            // A plate 0.01 thick across the tank at x = 0.12, up to z = 0.1.
            let (a, b) = (0.115, 0.125);
            let v = [
                DVec3::new(a, 0.0, 0.0),
                DVec3::new(a, 0.16, 0.0),
                DVec3::new(a, 0.16, 0.1),
                DVec3::new(a, 0.0, 0.1),
                DVec3::new(b, 0.0, 0.0),
                DVec3::new(b, 0.16, 0.0),
                DVec3::new(b, 0.16, 0.1),
                DVec3::new(b, 0.0, 0.1),
            ];
            let tri = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]];
            let model = WallModel::Adami {
                slip: Slip::FreeSlip,
            };
            walls.push(WallSet::from_triangles(&v, &tri, dx, 3, model).unwrap());
        }
        let mut fluid = Fluid::new();
        let mut rnd = lcg(17);
        for k in 0..6 {
            for j in 0..8 {
                for i in 0..12 {
                    let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx
                        + DVec3::new(rnd(), rnd(), rnd()) * 0.1 * dx;
                    if plate && (x.x - 0.12).abs() < 0.012 && x.z < 0.11 {
                        continue;
                    }
                    let rho = 1000.0 * (1.0 + 0.01 * rnd());
                    let vel = DVec3::new(rnd(), rnd(), rnd()) * 0.5;
                    fluid.push(x, vel, rho, rho * dx * dx * dx, u8::from(i >= 6));
                }
            }
        }
        solver.evaluate(&mut fluid, &mut walls).unwrap();
        (solver, fluid, walls)
    }

    /// Wall states (pressure, density, ghost velocity, ghost phase) as bits.
    fn state_bits(w: &WallSet) -> Vec<u64> {
        let mut b = Vec::new();
        for k in 0..w.len() {
            b.extend([w.pressure[k].to_bits(), w.density[k].to_bits()]);
            b.extend(bits3(w.ghost_velocity[k]));
            b.push(u64::from(w.ghost_phase[k]));
        }
        b
    }

    #[test]
    fn extrapolation_is_bit_identical_to_the_scalar_one() {
        // Every wall particle's state from the AVX2 gathers against the scalar gathers, for
        // both slips, resting and accelerating walls (a negative hydrostatic term above the
        // fluid, also below it), with and without a thin plate (occluders); and with the
        // boundary-sum cache cold and warm. Without AVX2 the scalar path is checked against
        // itself with a warm cache.
        for plate in [false, true] {
            let (solver, fluid, walls) = scene(plate);
            let ctx = solver.context(&fluid, &walls);
            let view = FluidView {
                position: &fluid.position,
                velocity: &fluid.velocity,
                density: &fluid.density,
                pressure: &fluid.pressure,
                mass: &fluid.mass,
                phase: &fluid.phase,
            };
            let eos: Vec<ResolvedEos> = (0..2).map(|p| *solver.eos(p).unwrap()).collect();
            let phases = &solver.settings().phases;
            let periodic = solver.settings().domain.periodic;
            let occluded = (0..fluid.len()).any(|i| ctx.occlusion.flagged(i));
            assert_eq!(occluded, plate, "occluders");
            let simd = WallSimd::plan(&ctx.kernel, ctx.occlusion, fluid.len(), ctx.grid);
            assert_eq!(simd.is_some(), Avx2::detect().is_some());
            let mut above = 0;
            let dry = walls[0].density.iter().filter(|&&r| r == 1000.0).count();
            assert!(dry > 100, "plate {plate}: {dry} dry wall particles");
            for (s, (wall, wall_grid)) in walls.iter().zip(ctx.wall_grids).enumerate() {
                for (slip, accel) in [
                    (Slip::NoSlip, DVec3::ZERO),
                    (Slip::FreeSlip, DVec3::ZERO),
                    (Slip::NoSlip, DVec3::new(3.0, -2.0, 25.0)),
                    (Slip::FreeSlip, DVec3::new(-4.0, 1.0, -30.0)),
                ] {
                    let what = format!("plate {plate} set {s} {slip:?} a {accel}");
                    let mut w = wall.clone();
                    w.acceleration.iter_mut().for_each(|a| *a = accel);
                    let run_with = |w: &mut WallSet, cache: &mut WallSumCache, simd, periodic| {
                        extrapolate_with(
                            w,
                            wall_grid,
                            slip,
                            &view,
                            ctx.grid,
                            &ctx.kernel,
                            ctx.gravity,
                            &eos,
                            phases,
                            ctx.occlusion,
                            periodic,
                            cache,
                            simd,
                        );
                        state_bits(w)
                    };
                    let run = |w: &mut WallSet, cache: &mut WallSumCache, simd| {
                        run_with(w, cache, simd, periodic)
                    };
                    // The reference: every wall particle through the scalar gather (all axes
                    // taken as periodic: no particle skipped as far from the fluid).
                    let mut cache = WallSumCache::default();
                    let full = run_with(&mut w, &mut cache, None, [true; 3]);
                    let mut cache = WallSumCache::default();
                    let scalar = run(&mut w, &mut cache, None);
                    assert_eq!(full, scalar, "{what}: dry particles skipped");
                    let warm = run(&mut w, &mut cache, None);
                    assert_eq!(scalar, warm, "{what}: scalar, warm cache");
                    above += w.density.iter().filter(|&&r| r < 900.0).count();
                    if let Some(simd) = simd.as_ref() {
                        let vector = run(&mut w, &mut WallSumCache::default(), Some(simd));
                        assert_eq!(scalar, vector, "{what}: AVX2");
                        let warm = run(&mut w, &mut cache, Some(simd));
                        assert_eq!(scalar, warm, "{what}: AVX2, warm cache");
                    }
                }
            }
            // Wet fractions below 1: particles above the free surface were weighted.
            assert!(above > 20, "plate {plate}: {above}");
        }
    }
}
