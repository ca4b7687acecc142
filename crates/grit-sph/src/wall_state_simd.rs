//! The two fluid gathers of the Adami wall-state extrapolation (`adami_boundary.rs`): the
//! wet-side sums [`WetSums`] around a wall particle and the fluid Shepard sum `S_f` of its
//! wet fraction, four cell slots at a time with AVX2 intrinsics on x86-64 CPUs that report
//! AVX2 at run time ([`WallSimd::plan`], decided once per call of the extrapolation); other
//! CPUs, and kernels other than `WendlandC2::new(h)`, keep the scalar gathers.
//!
//! Bit-identical to the scalar gathers (`wet_sums_scalar`, `fluid_sum_scalar`), which visit
//! `CellGrid::for_each_within`'s particles: the same slots in the same order, through
//! `CellGrid::for_each_range_from` (a query's cells as slot ranges, whole rows where their
//! cells follow each other with one periodic shift, in the visit order), and per lane the
//! same IEEE operations in the same order (no fused multiply-add is formed):
//! - the distance test `d = q_s - x_k`, `r2 = (dx dx + dy dy) + dz dz < (2h)^2` (the slot
//!   with `r2 == 0` included, as in `for_each_within`) and the wet-side test
//!   `-(d . n) - depth > 0` as masks, then the occlusion test of the lanes that pass (skipped
//!   where no fluid particle has occluders, when it is false for all);
//! - `WendlandC2::value(r2.sqrt())` with its `q >= 2` arm a blend to +0.0;
//! - the products `p_f W`, `d (rho_f W)`, `v_f W` (or `m_f / rho_f W`), added lane by lane
//!   for the lanes that pass, in slot order, the vectors as two (4 x f64) accumulators
//!   `[sw, sp, srr.x, srr.y]`, `[srr.z, sv.x, sv.y, sv.z]` (component by component the
//!   scalar additions), the nearest phase with strict `<` in order.
//!
//! Positions are read four slots at a time as six unaligned 128-bit loads from a
//! bounds-checked `&[DVec3; 4]` (twelve f64 in a row), which is why this file allows `unsafe`;
//! the fluid data of the lanes that pass is read with checked indexing into arrays that become
//! vectors, and lanes leave vectors through `fluid_pair_simd.rs`'s checked `lanes`. Each
//! `unsafe` block says why it is sound. The boundary sum `S_b` of the wet fraction is not
//! gathered here: `adami_boundary::WallSumCache` keeps it while the wall set's geometry is
//! unchanged.

#![allow(unsafe_code)]

use crate::adami_boundary::{FluidView, WetSums};
use crate::cell_grid::CellGrid;
use crate::fluid_pair_simd::Avx2;
use crate::wall_occlusion::Occlusion;
use crate::wendland::WendlandC2;
use glam::DVec3;

// The position loads read a `DVec3` as three consecutive f64.
const _: () = assert!(core::mem::size_of::<DVec3>() == 24);
const _: () = assert!(core::mem::offset_of!(DVec3, y) == 8);
const _: () = assert!(core::mem::offset_of!(DVec3, z) == 16);

/// The AVX2 gathers for one kernel; exists only where the CPU has AVX2 (an [`Avx2`] token).
#[derive(Debug, Clone, Copy)]
pub(crate) struct WallSimd {
    /// Proof of AVX and AVX2 (from `Avx2::detect`): held, never read, so that a `WallSimd`
    /// exists only where the AVX2 code may run.
    #[allow(dead_code)]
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
}

/// The slot ranges of one query in visit order, kept between queries (one per task) so the
/// vector keeps its capacity: `(qs, start, end)` with `qs` the query point with the range's
/// periodic shift (m) and slots `start..end`; empty ranges left out.
#[derive(Debug, Clone, Default)]
pub(crate) struct RangeList {
    items: Vec<(DVec3, usize, usize)>,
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
    /// `occlusion` holds the lists of the `n_fluid` fluid particles.
    pub(crate) fn plan(kernel: &WendlandC2, occlusion: &Occlusion, n_fluid: usize) -> Option<Self> {
        Self::with(Avx2::detect()?, kernel, occlusion, n_fluid)
    }

    /// [`WallSimd::plan`] with the CPU check done by the caller.
    pub(crate) fn with(
        avx2: Avx2,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        n_fluid: usize,
    ) -> Option<Self> {
        let (alpha, inv_h) = kernel_constants(kernel)?;
        Some(Self {
            avx2,
            alpha,
            inv_h,
            support: kernel.support(),
            occluders: (0..n_fluid).any(|i| occlusion.flagged(i)),
        })
    }

    /// The [`WetSums`] of the wall particle at `xw` (m; normal `n`, `depth` in m): bit for bit
    /// those of `wet_sums_scalar`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn wet_sums(
        &self,
        fluid: &FluidView<'_>,
        grid: &CellGrid,
        kernel: &WendlandC2,
        occlusion: &Occlusion,
        xw: &DVec3,
        n: &DVec3,
        depth: f64,
        list: &mut RangeList,
    ) -> WetSums {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: an `Avx2` token exists only where `Avx2::detect` found AVX and AVX2.
            unsafe { avx2::wet_sums(self, fluid, grid, kernel, occlusion, xw, n, depth, list) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        crate::adami_boundary::wet_sums_scalar(fluid, grid, kernel, occlusion, *xw, *n, depth)
    }

    /// The fluid Shepard sum `S_f = sum_f m_f / rho_f W(x_m - x_f)` at `xm` (m) over the
    /// fluid on the wet side of the wall particle at `xw` (normal `n`, `depth` in m): bit for
    /// bit `fluid_sum_scalar`.
    #[allow(clippy::too_many_arguments)]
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
        list: &mut RangeList,
    ) -> f64 {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: an `Avx2` token exists only where `Avx2::detect` found AVX and AVX2.
            unsafe { avx2::fluid_sum(self, fluid, grid, kernel, occlusion, xw, xm, n, depth, list) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        crate::adami_boundary::fluid_sum_scalar(fluid, grid, kernel, occlusion, *xw, xm, *n, depth)
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{RangeList, WallSimd};
    use crate::adami_boundary::{FluidView, WetSums, wet};
    use crate::cell_grid::CellGrid;
    use crate::fluid_pair_simd::LANES;
    use crate::fluid_pair_simd::avx2::{dot, lanes, sel, transpose};
    use crate::wall_occlusion::Occlusion;
    use crate::wendland::WendlandC2;
    use core::arch::x86_64::*;
    use glam::DVec3;

    /// `[x, y, z]` of the four positions `block` (lane k: `block[k]`).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn load_xyz(block: &[DVec3; LANES]) -> [__m256d; 3] {
        let p = block.as_ptr() as *const f64;
        // Twelve f64 x0 y0 z0 x1 y1 z1 x2 y2 z2 x3 y3 z3 (DVec3 is three f64, asserted at
        // the top) as pairs: a = [x0 y0 x2 y2], b = [z0 x1 z2 x3], c = [y1 z1 y3 z3].
        // SAFETY: `block` is a reference to four DVec3, twelve f64 in a row; the six 16-byte
        // loads read f64 offsets 0..=11 from its start.
        let (a, b, c) = unsafe {
            let pair = |o: usize| _mm_loadu_pd(p.add(o));
            (
                _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(pair(0)), pair(6)),
                _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(pair(2)), pair(8)),
                _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(pair(4)), pair(10)),
            )
        };
        [
            _mm256_shuffle_pd::<0b1010>(a, b),
            _mm256_shuffle_pd::<0b0101>(a, c),
            _mm256_shuffle_pd::<0b1010>(b, c),
        ]
    }

    /// Per-query constants of a gather: the kernel, the wall particle's normal and depth,
    /// as vectors.
    struct Consts {
        alpha: __m256d,
        inv_h: __m256d,
        r2max: __m256d,
        n: [__m256d; 3],
        depth: __m256d,
    }

    impl Consts {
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
        list: &mut RangeList,
    ) -> WetSums {
        let c = Consts::new(s, n, depth);
        let (pos, order) = (grid.sorted_positions(), grid.cell_order());
        let r2max = s.support * s.support;
        let mut out = WetSums::default();
        let mut acc1 = _mm256_setzero_pd();
        let mut acc2 = _mm256_setzero_pd();
        list.fill(grid, *xw, s.support);
        for &(qs, start, end) in &list.items {
            let q = [
                _mm256_set1_pd(qs.x),
                _mm256_set1_pd(qs.y),
                _mm256_set1_pd(qs.z),
            ];
            let mut k = start;
            while k < end {
                let (Some(block), Some(slots)) = (
                    pos.get(k..).and_then(|p| p.first_chunk::<LANES>()),
                    order.get(k..).and_then(|o| o.first_chunk::<LANES>()),
                ) else {
                    // Fewer than four slots left in the grid: the scalar loop.
                    tail(&mut out, &mut acc1, &mut acc2, |o| {
                        for l in k..end {
                            let d = qs - pos[l];
                            let r2 = d.length_squared();
                            let f = order[l] as usize;
                            if r2 < r2max && wet(occlusion, f, d, *n, depth) {
                                o.add(kernel, fluid, f, d, r2);
                            }
                        }
                    });
                    break;
                };
                let x = load_xyz(block);
                let d = [
                    _mm256_sub_pd(q[0], x[0]),
                    _mm256_sub_pd(q[1], x[1]),
                    _mm256_sub_pd(q[2], x[2]),
                ];
                let r2 = dot(d, d);
                let mut m = c.pass(r2, d);
                if end - k < LANES {
                    m &= (1 << (end - k)) - 1;
                }
                k += LANES;
                if m == 0 {
                    continue;
                }
                if s.occluders {
                    m = occlude(occlusion, slots, d, *n, depth, m);
                    if m == 0 {
                        continue;
                    }
                }
                let w = c.value(r2);
                let (mut p, mut rho) = ([0.0; LANES], [0.0; LANES]);
                let (mut vx, mut vy, mut vz) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
                for l in 0..LANES {
                    if m & (1 << l) != 0 {
                        let f = slots[l] as usize;
                        p[l] = fluid.pressure[f];
                        rho[l] = fluid.density[f];
                        let v = fluid.velocity[f];
                        (vx[l], vy[l], vz[l]) = (v.x, v.y, v.z);
                    }
                }
                let vec = |a: [f64; LANES]| _mm256_setr_pd(a[0], a[1], a[2], a[3]);
                let rw = _mm256_mul_pd(vec(rho), w);
                // Lane l of column l: slot l's terms `[W, p W, d (rho W)]`, `[.., v W]`.
                let t1 = transpose([
                    w,
                    _mm256_mul_pd(vec(p), w),
                    _mm256_mul_pd(d[0], rw),
                    _mm256_mul_pd(d[1], rw),
                ]);
                let t2 = transpose([
                    _mm256_mul_pd(d[2], rw),
                    _mm256_mul_pd(vec(vx), w),
                    _mm256_mul_pd(vec(vy), w),
                    _mm256_mul_pd(vec(vz), w),
                ]);
                let r2 = lanes(r2);
                for l in 0..LANES {
                    if m & (1 << l) != 0 {
                        acc1 = _mm256_add_pd(acc1, t1[l]);
                        acc2 = _mm256_add_pd(acc2, t2[l]);
                        if r2[l] < out.best_r2 {
                            out.best_r2 = r2[l];
                            out.best_phase = fluid.phase[slots[l] as usize];
                        }
                    }
                }
            }
        }
        store(&mut out, acc1, acc2);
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

    /// Runs the scalar `body` on `out` holding the accumulators' sums, then loads them back.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn tail(
        out: &mut WetSums,
        acc1: &mut __m256d,
        acc2: &mut __m256d,
        body: impl FnOnce(&mut WetSums),
    ) {
        store(out, *acc1, *acc2);
        body(out);
        *acc1 = _mm256_setr_pd(out.sw, out.sp, out.srr.x, out.srr.y);
        *acc2 = _mm256_setr_pd(out.srr.z, out.sv.x, out.sv.y, out.sv.z);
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
        list: &mut RangeList,
    ) -> f64 {
        let c = Consts::new(s, n, depth);
        let (pos, order) = (grid.sorted_positions(), grid.cell_order());
        let r2max = s.support * s.support;
        // The wet-side test of the wall particle: d = d_m - (x_m - x_w).
        let off = xm - *xw;
        let offv = [
            _mm256_set1_pd(off.x),
            _mm256_set1_pd(off.y),
            _mm256_set1_pd(off.z),
        ];
        let mut sum = 0.0;
        list.fill(grid, xm, s.support);
        for &(qs, start, end) in &list.items {
            let q = [
                _mm256_set1_pd(qs.x),
                _mm256_set1_pd(qs.y),
                _mm256_set1_pd(qs.z),
            ];
            let mut k = start;
            while k < end {
                let (Some(block), Some(slots)) = (
                    pos.get(k..).and_then(|p| p.first_chunk::<LANES>()),
                    order.get(k..).and_then(|o| o.first_chunk::<LANES>()),
                ) else {
                    // Fewer than four slots left in the grid: the scalar loop.
                    for l in k..end {
                        let dm = qs - pos[l];
                        let r2 = dm.length_squared();
                        let f = order[l] as usize;
                        if r2 < r2max && wet(occlusion, f, dm - off, *n, depth) {
                            sum += fluid.mass[f] / fluid.density[f] * kernel.value(r2.sqrt());
                        }
                    }
                    break;
                };
                let x = load_xyz(block);
                let dm = [
                    _mm256_sub_pd(q[0], x[0]),
                    _mm256_sub_pd(q[1], x[1]),
                    _mm256_sub_pd(q[2], x[2]),
                ];
                let r2 = dot(dm, dm);
                let d = [
                    _mm256_sub_pd(dm[0], offv[0]),
                    _mm256_sub_pd(dm[1], offv[1]),
                    _mm256_sub_pd(dm[2], offv[2]),
                ];
                let mut m = c.pass(r2, d);
                if end - k < LANES {
                    m &= (1 << (end - k)) - 1;
                }
                k += LANES;
                if m == 0 {
                    continue;
                }
                if s.occluders {
                    m = occlude(occlusion, slots, d, *n, depth, m);
                    if m == 0 {
                        continue;
                    }
                }
                let (mut mass, mut rho) = ([0.0; LANES], [1.0; LANES]);
                for l in 0..LANES {
                    if m & (1 << l) != 0 {
                        let f = slots[l] as usize;
                        mass[l] = fluid.mass[f];
                        rho[l] = fluid.density[f];
                    }
                }
                let vec = |a: [f64; LANES]| _mm256_setr_pd(a[0], a[1], a[2], a[3]);
                let term = _mm256_mul_pd(_mm256_div_pd(vec(mass), vec(rho)), c.value(r2));
                for (l, t) in lanes(term).iter().enumerate() {
                    if m & (1 << l) != 0 {
                        sum += t;
                    }
                }
            }
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::{RangeList, WallSimd};
    use crate::adami_boundary::{
        FluidView, WallSumCache, WetSums, extrapolate_with, fluid_sum_scalar, wet_sums_scalar,
    };
    use crate::cell_grid::CellGrid;
    use crate::eos::ResolvedEos;
    use crate::fluid_pair_simd::Avx2;
    use crate::wall_occlusion::Occlusion;
    use crate::*;
    use glam::DVec3;

    /// Pseudo-random numbers in [-0.5, 0.5) (64-bit LCG, Knuth's MMIX constants).
    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    fn bits3(v: DVec3) -> [u64; 3] {
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    }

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
        let simd = WallSimd::with(avx2, &kernel, &occlusion, n).unwrap();
        let mut list = RangeList::default();
        let (mut passed, mut total) = (0usize, 0usize);
        for periodic in [[false; 3], [true, false, false], [true; 3]] {
            let mut grid = CellGrid::default();
            grid.rebuild(min, max, support, periodic, &pos);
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
            let occluded = (0..fluid.len()).any(|i| ctx.occlusion.flagged(i));
            assert_eq!(occluded, plate, "occluders");
            let simd = WallSimd::plan(&ctx.kernel, ctx.occlusion, fluid.len());
            assert_eq!(simd.is_some(), Avx2::detect().is_some());
            let mut above = 0;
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
                    let run = |w: &mut WallSet, cache: &mut WallSumCache, simd| {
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
                            cache,
                            simd,
                        );
                        state_bits(w)
                    };
                    let mut cache = WallSumCache::default();
                    let scalar = run(&mut w, &mut cache, None);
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
