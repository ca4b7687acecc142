//! The fluid-fluid pairs of the pair-once force pass (`pair_once.rs`) four at a time with AVX2
//! intrinsics, for the common settings (one phase, continuity density, density diffusion
//! none / Molteni-Colagrossi / Fourtakas, any artificial and laminar viscosity) on x86-64 CPUs
//! that report AVX2 at run time ([`FluidSimd::plan`], decided once per pass); every other
//! setting, and every other CPU, keeps the scalar `PairContext::fluid_pair` loop.
//!
//! Bit-identical to the scalar loop, in two stages per particle:
//! 1. [`FluidSimd::collect`]: the accepted candidates (the same filter in the same order:
//!    `r2 < (2h)^2`, `r2 > 0`, not occluded; the same bits of `d` and `r2`) into [`Candidates`],
//!    the distance tests four slots at a time over runs of consecutive cells, the kept lanes
//!    packed without branches.
//! 2. [`FluidSimd::fluid_pairs`]: each lane performs the IEEE operations of
//!    `fluid_pair::<true>` on one pair in the same order (no fused multiply-add is formed; the
//!    kernel's `q >= 2` and the viscosity's `vr < 0` become blends of values both arms
//!    compute), and the pairs' terms are added to the particle's own rates and to the other
//!    particle's accumulator lane by lane in pair order, exactly the scalar additions (as
//!    (x, y, z, density) vectors: `a - b` is `a + (-b)`, an absent term is `-0.0`). The fewer
//!    than four pairs left over go through the scalar `fluid_pair`.
//!
//! Tested bit for bit against the grid query, the scalar loop and the scalar pass (module
//! tests); `bench_sph`'s final-state hash is unchanged.
//!
//! The neighbours' 64-byte [`PairData`] records are read as two unaligned 256-bit loads each
//! and transposed in registers (no gathers: every record is one contiguous `repr(C)` struct).
//! Loads and stores take raw pointers, which is why this file allows `unsafe`: every pointer
//! comes from a bounds-checked reference or subslice (`&ctx.packed[l]`, `&mut acc[l]`,
//! `&pos[k..k + 4]`, `&v[o..o + 4]`), the layouts they rely on are asserted below, and each
//! block says so.

#![allow(unsafe_code)]

use crate::cell_grid::CellGrid;
use crate::fluid_rates::{PairContext, PairData, PhaseConst, Rates};
use crate::pair_once::{FluidShare, add_share};
use crate::settings::{DensityDiffusion, DensityMethod};
use crate::wendland::WendlandC2;
use glam::DVec3;

// The kernel reads a record as [vx, vy, vz, p/rho^2] and [1/rho, rho, m, c].
const _: () = assert!(core::mem::size_of::<PairData>() == 64);
const _: () = assert!(core::mem::offset_of!(PairData, velocity) == 0);
const _: () = assert!(core::mem::offset_of!(DVec3, y) == 8);
const _: () = assert!(core::mem::offset_of!(DVec3, z) == 16);
const _: () = assert!(core::mem::offset_of!(PairData, p_over_rho2) == 24);
const _: () = assert!(core::mem::offset_of!(PairData, inv_density) == 32);
const _: () = assert!(core::mem::offset_of!(PairData, density) == 40);
const _: () = assert!(core::mem::offset_of!(PairData, mass) == 48);
const _: () = assert!(core::mem::offset_of!(PairData, sound) == 56);
// ... and adds a lane's [ax, ay, az, density rate] to a `FluidShare`'s first 32 bytes.
const _: () = assert!(core::mem::offset_of!(FluidShare, acceleration) == 0);
const _: () = assert!(core::mem::offset_of!(FluidShare, density_rate) == 24);

/// Pairs per group.
#[cfg(target_arch = "x86_64")]
pub(crate) const LANES: usize = 4;

/// The accepted fluid candidates of one particle k (slots l > k, in the grid's visit order),
/// structure of arrays; kept between particles so its vectors keep their capacity. The
/// vectors are storage (their length only grows, so the AVX2 scan can write four lanes past
/// the end of the list); the list is their first `n` entries.
#[derive(Debug, Clone, Default)]
pub(crate) struct Candidates {
    /// Number of candidates.
    pub(crate) n: usize,
    /// Slot l of the neighbour in the fluid grid's cell order.
    pub(crate) slot: Vec<u32>,
    /// Particle index j of the neighbour (filled by [`collect_candidates`], not by
    /// [`FluidSimd::collect_unblocked`]).
    pub(crate) index: Vec<u32>,
    /// `x_i - x_j` (minimum image), m, per axis.
    pub(crate) dx: Vec<f64>,
    pub(crate) dy: Vec<f64>,
    pub(crate) dz: Vec<f64>,
    /// `|x_i - x_j|^2`, m^2.
    pub(crate) r2: Vec<f64>,
}

impl Candidates {
    /// Empties the list (storage kept).
    pub(crate) fn clear(&mut self) {
        self.n = 0;
    }

    /// Makes room for `extra` more entries after the list.
    #[inline]
    pub(crate) fn reserve(&mut self, extra: usize) {
        let need = self.n + extra;
        if self.slot.len() < need {
            let len = need.max(2 * self.slot.len()).max(64);
            self.slot.resize(len, 0);
            self.index.resize(len, 0);
            self.dx.resize(len, 0.0);
            self.dy.resize(len, 0.0);
            self.dz.resize(len, 0.0);
            self.r2.resize(len, 0.0);
        }
    }

    /// Appends the pair with neighbour slot `l`, index `j`, `d = x_i - x_j` (m), `r2 = |d|^2` (m^2).
    #[inline]
    pub(crate) fn push(&mut self, l: usize, j: usize, d: DVec3, r2: f64) {
        self.reserve(1);
        let n = self.n;
        self.slot[n] = l as u32;
        self.index[n] = j as u32;
        self.dx[n] = d.x;
        self.dy[n] = d.y;
        self.dz[n] = d.z;
        self.r2[n] = r2;
        self.n += 1;
    }

    /// Number of candidates.
    pub(crate) fn len(&self) -> usize {
        self.n
    }

    /// Fills `index` from `order` (slot to particle) and drops, keeping the order, the
    /// candidates that `blocked(j, d)` rejects.
    pub(crate) fn finish(&mut self, order: &[u32], blocked: &mut impl FnMut(usize, DVec3) -> bool) {
        let mut w = 0;
        for c in 0..self.n {
            let j = order[self.slot[c] as usize];
            let d = DVec3::new(self.dx[c], self.dy[c], self.dz[c]);
            if blocked(j as usize, d) {
                continue;
            }
            if w != c {
                self.slot[w] = self.slot[c];
                self.dx[w] = d.x;
                self.dy[w] = d.y;
                self.dz[w] = d.z;
                self.r2[w] = self.r2[c];
            }
            self.index[w] = j;
            w += 1;
        }
        self.n = w;
    }
}

/// The density diffusion variants the kernel serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Diffusion {
    None,
    MolteniColagrossi,
    Fourtakas,
}

/// Per-pass constants of the AVX2 fluid-pair kernel; exists only for supported settings (and,
/// through [`FluidSimd::plan`], only where the CPU has AVX2).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FluidSimd {
    /// Set only by [`FluidSimd::plan`] after the run-time check: the CPU has AVX and AVX2.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    avx2: Option<Avx2>,
    diffusion: Diffusion,
    /// Laminar (Morris) term present: mu_i + mu_j > 0.
    viscous: bool,
    /// Artificial viscosity present: alpha != 0.
    artificial: bool,
    /// Kernel: `-5 * 21/(16 pi h^3)` (1/m^3) and 1/h (1/m), as `WendlandC2::gradient` uses them.
    m5a: f64,
    inv_h: f64,
    /// `0.01 h^2`, m^2.
    eta2: f64,
    /// `alpha h` (alpha = mean of the pair's coefficients), m.
    alpha_h: f64,
    /// `mu_i + mu_j`, Pa s.
    mu_sum: f64,
    /// `delta h c0 2`, m^2/s.
    diff_k: f64,
    /// `-rho0`, kg/m^3, and `c0^2`, m^2/s^2 (Fourtakas' hydrostatic part).
    neg_rho0: f64,
    c02: f64,
    /// Gravity, m/s^2.
    gravity: DVec3,
}

/// `-5 alpha` and `1/h` of `WendlandC2::new(h)`, operation for operation, or `None` when
/// `kernel` is not what `WendlandC2::new` gives or its gradient does not reproduce
/// `r * (m5a t^3 / h^2)` bit for bit at a few radii (then the scalar path is used).
pub(crate) fn kernel_constants(kernel: &WendlandC2) -> Option<(f64, f64)> {
    let h = kernel.h;
    if !(h.is_finite() && h > 0.0) || *kernel != WendlandC2::new(h) {
        return None;
    }
    let alpha = 21.0 / (16.0 * std::f64::consts::PI * h * h * h);
    let (m5a, inv_h) = (-5.0 * alpha, 1.0 / h);
    let replica = |r: f64| {
        let q = r * inv_h;
        let t = 1.0 - 0.5 * q;
        r * (m5a * t * t * t * inv_h * inv_h)
    };
    let same = [0.1, 0.5, 0.77, 1.0, 1.3, 1.9, 1.999].iter().all(|&f| {
        let r = f * h;
        replica(r).to_bits() == kernel.gradient(DVec3::new(r, 0.0, 0.0), r).x.to_bits()
    });
    same.then_some((m5a, inv_h))
}

/// Proof that this CPU has AVX and AVX2: only [`Avx2::detect`] makes one, so a function that
/// takes it may call `#[target_feature(enable = "avx,avx2")]` code; `wide` is set only where
/// the CPU also has AVX-512F and AVX-512VL (the candidate scan then tests eight slots at a
/// time, `#[target_feature(enable = "avx,avx2,avx512f,avx512vl")]`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Avx2 {
    wide: bool,
}

impl Avx2 {
    /// `Some` where the CPU reports AVX and AVX2 at run time (check once per pass, not per pair).
    pub(crate) fn detect() -> Option<Self> {
        avx2_detected().then(|| Self {
            wide: avx512_detected(),
        })
    }

    /// Whether the CPU also has AVX-512F and AVX-512VL (set only by [`Avx2::detect`]).
    pub(crate) fn wide(self) -> bool {
        self.wide
    }

    /// The same proof with the eight-slot scans turned off (tests compare the scans).
    #[cfg(test)]
    pub(crate) fn narrow(self) -> Self {
        Self { wide: false }
    }
}

/// Whether this CPU has AVX-512F and AVX-512VL.
fn avx512_detected() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether this CPU runs the kernel (checked once per pass by [`FluidSimd::plan`]).
fn avx2_detected() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx") && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl FluidSimd {
    /// The kernel's constants for this pass, or `None` (scalar path) when the CPU lacks AVX2
    /// or the settings are not served (see [`FluidSimd::for_settings`]).
    pub(crate) fn plan(ctx: &PairContext) -> Option<Self> {
        let avx2 = Avx2::detect()?;
        Self::for_settings(ctx).map(|s| Self {
            avx2: Some(avx2),
            ..s
        })
    }

    /// The constants for supported settings: a single phase, continuity density, diffusion
    /// none / Molteni-Colagrossi / Fourtakas, the kernel `WendlandC2::new(h)`. `None` otherwise.
    /// Without [`FluidSimd::plan`]'s check the constants run the scalar loop only.
    pub(crate) fn for_settings(ctx: &PairContext) -> Option<Self> {
        if !ctx.single_phase || ctx.density_method != DensityMethod::Continuity {
            return None;
        }
        let ci: &PhaseConst = ctx.phases.first()?;
        let (diffusion, delta) = match ctx.diffusion {
            DensityDiffusion::None => (Diffusion::None, 0.0),
            DensityDiffusion::MolteniColagrossi { delta } => (Diffusion::MolteniColagrossi, delta),
            DensityDiffusion::Fourtakas { delta } => (Diffusion::Fourtakas, delta),
            DensityDiffusion::Antuono { .. } => return None,
        };
        let (m5a, inv_h) = kernel_constants(&ctx.kernel)?;
        let h = ctx.kernel.h;
        // Every constant below is the prefix the scalar code evaluates left to right.
        let alpha = 0.5 * (ci.alpha + ci.alpha);
        Some(Self {
            avx2: None,
            diffusion,
            viscous: ci.mu > 0.0,
            artificial: alpha != 0.0,
            m5a,
            inv_h,
            eta2: ctx.eta2,
            alpha_h: alpha * h,
            mu_sum: ci.mu + ci.mu,
            diff_k: delta * h * ci.c0 * 2.0,
            neg_rho0: -ci.rho0,
            c02: ci.c0 * ci.c0,
            gravity: ctx.gravity,
        })
    }

    /// [`collect_candidates`] with this pass's AVX2 decision.
    pub(crate) fn collect(
        &self,
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
        first: usize,
        cand: &mut Candidates,
        blocked: impl FnMut(usize, DVec3) -> bool,
    ) {
        collect_candidates(self.avx2, grid, q, radius, first, cand, blocked);
    }

    /// [`collect_candidates`] for a gather with nothing to reject (no occluders): the same
    /// candidates, but `cand.index` is not filled (the kernel reads the records by slot and the
    /// scalar tail looks the index up), which saves the pass over the list.
    pub(crate) fn collect_unblocked(
        &self,
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
        first: usize,
        cand: &mut Candidates,
    ) {
        scan(self.avx2, grid, q, radius, first, cand);
    }

    /// Evaluates the candidates `cand` of fluid particle i (its data `me`, phase constants
    /// `ci`), adding its own side to `out` and the other sides to `acc[l]` (pushing `l` to
    /// `touched` on first touch), in pair order: exactly what the scalar loop of
    /// `ChunkOut::fill` does with the same candidates, bit for bit.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn fluid_pairs(
        &self,
        ctx: &PairContext,
        i: usize,
        me: &PairData,
        ci: &PhaseConst,
        cand: &Candidates,
        out: &mut Rates,
        acc: &mut [FluidShare],
        touched: &mut Vec<u32>,
    ) {
        #[allow(unused_mut)]
        let mut done = 0;
        #[cfg(target_arch = "x86_64")]
        if self.avx2.is_some() {
            // SAFETY: `avx2` holds an `Avx2` token, which only `Avx2::detect` makes.
            done = unsafe { avx2::fluid_pairs(self, ctx, me, cand, out, acc, touched) };
        }
        scalar_pairs(ctx, i, me, ci, cand, done, out, acc, touched);
    }
}

/// Collects into `cand` (emptied first) the slots `first..` of `grid` within `radius` (m) of
/// `q` (m) with `r2 > 0` that `blocked(j, d)` does not reject, in the order of
/// [`CellGrid::for_each_slot_from`] with the same `d = q - x_j` and `r2` bits: the scalar
/// loop's candidate filter (also the gathers' filter of `for_each_within` with `first = 0`,
/// less the `r2 == 0` slot). With `Some(avx2)` (a token only [`Avx2::detect`] gives), cells
/// whose slot ranges follow each other with the same periodic shift are tested as one run,
/// four slots at a time, the accepted lanes packed without branches; `blocked` is then asked
/// in order.
pub(crate) fn collect_candidates(
    avx2: Option<Avx2>,
    grid: &CellGrid,
    q: DVec3,
    radius: f64,
    first: usize,
    cand: &mut Candidates,
    mut blocked: impl FnMut(usize, DVec3) -> bool,
) {
    scan(avx2, grid, q, radius, first, cand);
    cand.finish(grid.cell_order(), &mut blocked);
}

/// The distance tests of [`collect_candidates`] (`cand` emptied first; `index` not filled).
fn scan(
    avx2: Option<Avx2>,
    grid: &CellGrid,
    q: DVec3,
    radius: f64,
    first: usize,
    cand: &mut Candidates,
) {
    cand.clear();
    #[cfg(target_arch = "x86_64")]
    if let Some(t) = avx2 {
        if t.wide {
            // SAFETY: `wide` is set only where `Avx2::detect` found AVX-512F and AVX-512VL
            // besides AVX and AVX2.
            unsafe { avx512::collect(grid, q, radius, first, cand) };
        } else {
            // SAFETY: an `Avx2` token exists only where `Avx2::detect` found AVX and AVX2.
            unsafe { avx2::collect(grid, q, radius, first, cand) };
        }
        return;
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = avx2;
    let (pos, r2max) = (grid.sorted_positions(), radius * radius);
    grid.for_each_range_from(q, radius, first, |qs, s, e| {
        scalar_scan(pos, qs, s, e, r2max, cand);
    });
}

/// Appends to `cand` (emptied first; `index` not filled) the slots of `list` (slots of the
/// cell-ordered positions `pos`, m) with `d = qs - x_k` (m), `r2 = |d|^2` (m^2) and
/// `0 < r2 < r2max`, in the list's order: the filter of a Verlet list (`wall_lists.rs`). With a
/// wide `Avx2` token, eight entries at a time (AVX-512 gathers, lanes compressed in registers);
/// the same IEEE operations per entry either way.
pub(crate) fn filter_listed(
    avx2: Option<Avx2>,
    pos: &[DVec3],
    qs: DVec3,
    list: &[u32],
    r2max: f64,
    cand: &mut Candidates,
) {
    cand.clear();
    cand.reserve(list.len() + 8);
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if avx2.is_some_and(|t| t.wide) {
        // SAFETY: `wide` is set only where `Avx2::detect` found AVX-512F and AVX-512VL.
        done = unsafe { avx512::filter_listed(pos, qs, list, r2max, cand) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = avx2;
    let mut n = cand.n;
    for &k in &list[done..] {
        let d = qs - pos[k as usize];
        let r2 = d.length_squared();
        if r2 < r2max && r2 > 0.0 {
            cand.slot[n] = k;
            cand.dx[n] = d.x;
            cand.dy[n] = d.y;
            cand.dz[n] = d.z;
            cand.r2[n] = r2;
            n += 1;
        }
    }
    cand.n = n;
}

/// The candidate walk of the vector scans: the query's cells ([`CellGrid::for_each_range_from`]),
/// runs of consecutive slot ranges with the same shift merged, `run(qs, s, e)` per run.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn walk(
    grid: &CellGrid,
    q: DVec3,
    radius: f64,
    first: usize,
    mut run: impl FnMut(DVec3, usize, usize),
) {
    let same = |a: DVec3, b: DVec3| {
        a.x.to_bits() == b.x.to_bits()
            && a.y.to_bits() == b.y.to_bits()
            && a.z.to_bits() == b.z.to_bits()
    };
    let mut pending: Option<(DVec3, usize, usize)> = None;
    grid.for_each_range_from(q, radius, first, |qs, s, e| {
        if s >= e {
            return;
        }
        match &mut pending {
            Some((pq, _, pe)) if *pe == s && same(*pq, qs) => *pe = e,
            _ => {
                if let Some((pq, ps, pe)) = pending.replace((qs, s, e)) {
                    run(pq, ps, pe);
                }
            }
        }
    });
    if let Some((pq, ps, pe)) = pending {
        run(pq, ps, pe);
    }
}

/// The candidate scan eight slots at a time with AVX-512 (masked compares and compressed
/// lanes: no packing table, no per-slot branch), the same IEEE operations per lane as
/// [`scalar_scan`] and the AVX2 scan, so the same candidates with the same bits in the same
/// order.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512 {
    use super::{Candidates, scalar_scan, walk};
    use crate::cell_grid::CellGrid;
    use core::arch::x86_64::*;
    use glam::DVec3;

    /// Slots per group.
    pub(crate) const WIDE: usize = 8;

    /// Appends the lanes `m` of `d` (m), `r2` (m^2) and `slots` at entry `n` of `cand`,
    /// compressed to the front in registers (a compressing store to memory is several times
    /// slower on Intel cores) and all eight stored; returns the new length `n + popcount(m)`.
    /// `cand`'s storage must reach eight entries past `n` (bounds-checked).
    #[inline]
    #[target_feature(enable = "avx,avx2,avx512f,avx512vl")]
    pub(crate) fn append(
        cand: &mut Candidates,
        n: usize,
        m: __mmask8,
        d: [__m512d; 3],
        r2: __m512d,
        slots: __m256i,
    ) -> usize {
        let dx = &mut cand.dx[n..n + WIDE];
        let dy = &mut cand.dy[n..n + WIDE];
        let dz = &mut cand.dz[n..n + WIDE];
        let rr = &mut cand.r2[n..n + WIDE];
        let sl = &mut cand.slot[n..n + WIDE];
        // SAFETY: each destination is a bounds-checked subslice of eight entries: the
        // unaligned 64- and 32-byte stores stay inside it.
        unsafe {
            _mm512_storeu_pd(dx.as_mut_ptr(), _mm512_maskz_compress_pd(m, d[0]));
            _mm512_storeu_pd(dy.as_mut_ptr(), _mm512_maskz_compress_pd(m, d[1]));
            _mm512_storeu_pd(dz.as_mut_ptr(), _mm512_maskz_compress_pd(m, d[2]));
            _mm512_storeu_pd(rr.as_mut_ptr(), _mm512_maskz_compress_pd(m, r2));
            let sl = sl.as_mut_ptr() as *mut __m256i;
            _mm256_storeu_si256(sl, _mm256_maskz_compress_epi32(m, slots));
        }
        n + m.count_ones() as usize
    }

    /// [`super::avx2::collect`] with the eight-slot [`run`].
    ///
    /// # Safety
    /// The CPU must have AVX, AVX2, AVX-512F and AVX-512VL.
    #[target_feature(enable = "avx,avx2,avx512f,avx512vl")]
    pub(super) unsafe fn collect(
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
        first: usize,
        cand: &mut Candidates,
    ) {
        let (r2max, pos) = (radius * radius, grid.sorted_positions());
        walk(grid, q, radius, first, |qs, s, e| {
            run(pos, qs, s, e, r2max, cand)
        });
    }

    /// [`super::filter_listed`] on whole groups of eight entries of `list`; returns how many
    /// entries it did (the rest, fewer than eight or a group with a slot out of range, is the
    /// caller's). `cand` must have storage for `list.len() + 8` entries.
    #[target_feature(enable = "avx,avx2,avx512f,avx512vl")]
    pub(super) unsafe fn filter_listed(
        pos: &[DVec3],
        qs: DVec3,
        list: &[u32],
        r2max: f64,
        cand: &mut Candidates,
    ) -> usize {
        let (qx, qy, qz) = (
            _mm512_set1_pd(qs.x),
            _mm512_set1_pd(qs.y),
            _mm512_set1_pd(qs.z),
        );
        let (r2m, zero) = (_mm512_set1_pd(r2max), _mm512_setzero_pd());
        // The gathers' i32 indices 3 k + 2 must not overflow.
        if pos.len() > i32::MAX as usize / 3 {
            return 0;
        }
        let base = pos.as_ptr() as *const f64;
        let (three, one) = (_mm256_set1_epi32(3), _mm256_set1_epi32(1));
        let mut n = cand.n;
        let mut done = 0;
        for group in list.chunks_exact(WIDE) {
            // Every slot of the group indexes `pos` (checked here, before the gathers).
            if group.iter().any(|&k| k as usize >= pos.len()) {
                break;
            }
            // SAFETY: `group` is eight u32 (unaligned 32-byte load).
            let slots = unsafe { _mm256_loadu_si256(group.as_ptr() as *const __m256i) };
            let ix = _mm256_mullo_epi32(slots, three);
            let iy = _mm256_add_epi32(ix, one);
            let iz = _mm256_add_epi32(iy, one);
            // SAFETY: each lane reads f64 number 3 k + a (a < 3) from the start of `pos`,
            // inside its slot k < pos.len() (checked above; DVec3 is three f64, asserted at
            // the top of the file); 3 k + 2 < 3 len <= i32::MAX (checked at the start).
            let (x, y, z) = unsafe {
                (
                    _mm512_i32gather_pd::<8>(ix, base),
                    _mm512_i32gather_pd::<8>(iy, base),
                    _mm512_i32gather_pd::<8>(iz, base),
                )
            };
            let d = [
                _mm512_sub_pd(qx, x),
                _mm512_sub_pd(qy, y),
                _mm512_sub_pd(qz, z),
            ];
            let r2 = _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(d[0], d[0]), _mm512_mul_pd(d[1], d[1])),
                _mm512_mul_pd(d[2], d[2]),
            );
            let m = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(r2, r2m)
                & _mm512_cmp_pd_mask::<_CMP_GT_OQ>(r2, zero);
            n = append(cand, n, m, d, r2, slots);
            done += WIDE;
        }
        cand.n = n;
        done
    }

    /// Slots `s..e`: `d = qs - x_k`, `r2 = (dx dx + dy dy) + dz dz`, kept where
    /// `r2 < r2max && r2 > 0`, appended in slot order: the kept lanes compressed to the front,
    /// all eight stored, the list grown by their number.
    #[inline]
    #[target_feature(enable = "avx,avx2,avx512f,avx512vl")]
    fn run(pos: &[DVec3], qs: DVec3, s: usize, e: usize, r2max: f64, cand: &mut Candidates) {
        let (qx, qy, qz) = (
            _mm512_set1_pd(qs.x),
            _mm512_set1_pd(qs.y),
            _mm512_set1_pd(qs.z),
        );
        let (r2m, zero) = (_mm512_set1_pd(r2max), _mm512_setzero_pd());
        // x, y and z of eight DVec3 (24 f64 in three vectors a, b, c): the first six or five
        // from a and b, the rest from c.
        let ix = (
            _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0),
            _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13),
        );
        let iy = (
            _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0),
            _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14),
        );
        let iz = (
            _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0),
            _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15),
        );
        let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        cand.reserve(e - s + WIDE);
        let mut n = cand.n;
        let mut k = s;
        while k < e {
            if k + WIDE > pos.len() {
                cand.n = n;
                scalar_scan(pos, qs, k, e, r2max, cand);
                return;
            }
            let block = &pos[k..k + WIDE];
            let p = block.as_ptr() as *const f64;
            // SAFETY: `block` is a bounds-checked subslice of eight DVec3, 24 f64 in a row
            // (DVec3 is three f64, asserted at the top of the file); the three unaligned
            // 64-byte loads read f64 offsets 0..24 from its start.
            let (a, b, c) = unsafe {
                (
                    _mm512_loadu_pd(p),
                    _mm512_loadu_pd(p.add(8)),
                    _mm512_loadu_pd(p.add(16)),
                )
            };
            let pick = |i: (__m512i, __m512i)| {
                _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, i.0, b), i.1, c)
            };
            let d = [
                _mm512_sub_pd(qx, pick(ix)),
                _mm512_sub_pd(qy, pick(iy)),
                _mm512_sub_pd(qz, pick(iz)),
            ];
            let r2 = _mm512_add_pd(
                _mm512_add_pd(_mm512_mul_pd(d[0], d[0]), _mm512_mul_pd(d[1], d[1])),
                _mm512_mul_pd(d[2], d[2]),
            );
            let mut m = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(r2, r2m)
                & _mm512_cmp_pd_mask::<_CMP_GT_OQ>(r2, zero);
            if e - k < WIDE {
                m &= ((1u32 << (e - k)) - 1) as u8;
            }
            let slots = _mm256_add_epi32(_mm256_set1_epi32(k as i32), lane);
            // The storage is `WIDE` longer than the list after `reserve`.
            n = append(cand, n, m, d, r2, slots);
            k += WIDE;
        }
        cand.n = n;
    }
}

/// The scalar candidate test of `CellGrid::visit` and `ChunkOut::fill` on slots `s..e` of the
/// cell-ordered positions `pos` (the particle index is filled in by `Candidates::finish`).
#[inline]
fn scalar_scan(pos: &[DVec3], qs: DVec3, s: usize, e: usize, r2max: f64, cand: &mut Candidates) {
    for k in s..e {
        let d = qs - pos[k];
        let r2 = d.length_squared();
        if r2 < r2max && r2 > 0.0 {
            cand.push(k, 0, d, r2);
        }
    }
}

/// For each 4-bit lane mask: the ascending list of its set lanes (padded with lane 0), as lane
/// numbers and as `permutevar8x32` indices (two 32-bit halves per f64 lane).
#[cfg(target_arch = "x86_64")]
const fn pack_tables() -> ([[u32; 4]; 16], [[i32; 8]; 16]) {
    let mut lane = [[0u32; 4]; 16];
    let mut perm = [[0i32; 8]; 16];
    let mut m = 0;
    while m < 16 {
        let (mut n, mut b) = (0usize, 0usize);
        while b < 4 {
            if m & (1 << b) != 0 {
                lane[m][n] = b as u32;
                perm[m][2 * n] = (2 * b) as i32;
                perm[m][2 * n + 1] = (2 * b + 1) as i32;
                n += 1;
            }
            b += 1;
        }
        m += 1;
    }
    (lane, perm)
}

/// [`pack_tables`], evaluated at compile time (also `wall_state_simd.rs`'s packing).
#[cfg(target_arch = "x86_64")]
pub(crate) const PACK: ([[u32; 4]; 16], [[i32; 8]; 16]) = pack_tables();

/// The scalar loop of `ChunkOut::fill` over candidates `from..`: `fluid_pair::<true>` per pair,
/// the other side added to `acc[l]`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn scalar_pairs(
    ctx: &PairContext,
    i: usize,
    me: &PairData,
    ci: &PhaseConst,
    cand: &Candidates,
    from: usize,
    out: &mut Rates,
    acc: &mut [FluidShare],
    touched: &mut Vec<u32>,
) {
    let order = ctx.grid.cell_order();
    for c in from..cand.len() {
        // The index by slot (`cand.index` is not filled by `collect_unblocked`).
        let l = cand.slot[c] as usize;
        let j = order[l] as usize;
        let d = DVec3::new(cand.dx[c], cand.dy[c], cand.dz[c]);
        let mut other = Rates::default();
        let pl = &ctx.packed[l];
        ctx.fluid_pair::<true>(i, j, me, pl, ci, d, cand.r2[c], out, &mut other);
        out.neighbours += 1;
        add_share(acc, touched, l, &other);
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2 {
    use super::{Candidates, Diffusion, FluidSimd, LANES, PACK, scalar_scan, walk};
    use crate::cell_grid::CellGrid;
    use crate::fluid_rates::{PairContext, PairData, Rates};
    use crate::pair_once::FluidShare;
    use core::arch::x86_64::*;
    use glam::DVec3;

    /// `mask ? t : f` per lane (mask lanes all ones or all zeros).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn sel(mask: __m256d, t: __m256d, f: __m256d) -> __m256d {
        _mm256_blendv_pd(f, t, mask)
    }

    /// `a . b` per lane as glam's `DVec3::dot` computes it: `(a0 b0 + a1 b1) + a2 b2`.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn dot(a: [__m256d; 3], b: [__m256d; 3]) -> __m256d {
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(a[0], b[0]), _mm256_mul_pd(a[1], b[1])),
            _mm256_mul_pd(a[2], b[2]),
        )
    }

    /// Four lanes stored to an array.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn lanes(v: __m256d) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        // SAFETY: `out` holds four f64 (unaligned store).
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
        out
    }

    /// Four consecutive values `v[o..o + 4]` (panics if out of range, which the caller's
    /// `o + 4 <= len` excludes).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn load4(v: &[f64], o: usize) -> __m256d {
        let s = &v[o..o + LANES];
        // SAFETY: `s` is a bounds-checked subslice of four f64 (unaligned load).
        unsafe { _mm256_loadu_pd(s.as_ptr()) }
    }

    /// The two 256-bit halves of a record: `[vx, vy, vz, p/rho^2]`, `[1/rho, rho, m, c]`.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn halves(r: &PairData) -> (__m256d, __m256d) {
        let p = r as *const PairData as *const f64;
        // SAFETY: `r` is a reference to a 64-byte `repr(C)` record of eight f64 (asserted at
        // the top of the file), so both unaligned 32-byte loads lie inside it.
        unsafe { (_mm256_loadu_pd(p), _mm256_loadu_pd(p.add(4))) }
    }

    /// Columns of the 4 x 4 matrix with rows `r` (lane k of column c = `r[k][c]`).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn transpose(r: [__m256d; 4]) -> [__m256d; 4] {
        let t0 = _mm256_unpacklo_pd(r[0], r[1]);
        let t1 = _mm256_unpackhi_pd(r[0], r[1]);
        let t2 = _mm256_unpacklo_pd(r[2], r[3]);
        let t3 = _mm256_unpackhi_pd(r[2], r[3]);
        [
            _mm256_permute2f128_pd::<0x20>(t0, t2),
            _mm256_permute2f128_pd::<0x20>(t1, t3),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }

    /// `WendlandC2::gradient(d, sqrt(r2))` per lane, operation for operation: `q = r (1/h)`,
    /// `t = 1 - 0.5 q`, `d (((m5a t) t) t (1/h)) (1/h)`, zero where `q >= 2` (`m5a = -5 alpha`,
    /// 1/m^3; `inv_h`, 1/m; `d` in m, `r2` in m^2).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn gradient(
        d: [__m256d; 3],
        r2: __m256d,
        m5a: __m256d,
        inv_h: __m256d,
    ) -> [__m256d; 3] {
        let (zero, one, half, two) = (
            _mm256_setzero_pd(),
            _mm256_set1_pd(1.0),
            _mm256_set1_pd(0.5),
            _mm256_set1_pd(2.0),
        );
        let q = _mm256_mul_pd(_mm256_sqrt_pd(r2), inv_h);
        let outside = _mm256_cmp_pd::<_CMP_GE_OQ>(q, two);
        let t = _mm256_sub_pd(one, _mm256_mul_pd(half, q));
        let f = _mm256_mul_pd(
            _mm256_mul_pd(
                _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(m5a, t), t), t),
                inv_h,
            ),
            inv_h,
        );
        [
            sel(outside, zero, _mm256_mul_pd(d[0], f)),
            sel(outside, zero, _mm256_mul_pd(d[1], f)),
            sel(outside, zero, _mm256_mul_pd(d[2], f)),
        ]
    }

    /// The candidate walk of [`FluidSimd::collect`] (without `blocked`): the query's cells,
    /// runs of consecutive slot ranges with the same shift merged, each run through [`run`].
    ///
    /// # Safety
    /// The CPU must have AVX and AVX2.
    #[target_feature(enable = "avx,avx2")]
    pub(super) unsafe fn collect(
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
        first: usize,
        cand: &mut Candidates,
    ) {
        let (r2max, pos) = (radius * radius, grid.sorted_positions());
        walk(grid, q, radius, first, |qs, s, e| {
            run(pos, qs, s, e, r2max, cand)
        });
    }

    /// [`scalar_scan`] four slots at a time: `d = qs - x_k`, `r2 = (dx dx + dy dy) + dz dz`,
    /// kept where `r2 < r2max && r2 > 0`, in slot order; the kept lanes of a group are packed
    /// to the front (table [`PACK`]) and all four stored at the end of the list, which then
    /// grows by their number.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn run(pos: &[DVec3], qs: DVec3, s: usize, e: usize, r2max: f64, cand: &mut Candidates) {
        let (qx, qy, qz) = (
            _mm256_set1_pd(qs.x),
            _mm256_set1_pd(qs.y),
            _mm256_set1_pd(qs.z),
        );
        let (r2m, zero) = (_mm256_set1_pd(r2max), _mm256_setzero_pd());
        cand.reserve(e - s + LANES);
        let mut n = cand.n;
        let mut k = s;
        while k < e {
            if k + LANES > pos.len() {
                cand.n = n;
                scalar_scan(pos, qs, k, e, r2max, cand);
                return;
            }
            let block = &pos[k..k + LANES];
            let p = block.as_ptr() as *const f64;
            // Twelve f64 x0 y0 z0 x1 y1 z1 x2 y2 z2 x3 y3 z3 (DVec3 is three f64, asserted at
            // the top) as pairs: a = [x0 y0 x2 y2], b = [z0 x1 z2 x3], c = [y1 z1 y3 z3].
            // SAFETY: `block` is a bounds-checked subslice of four DVec3, twelve f64 in a row;
            // the six 16-byte loads read f64 offsets 0..=11 from its start.
            let (a, b, c) = unsafe {
                let pair = |o: usize| _mm_loadu_pd(p.add(o));
                (
                    _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(pair(0)), pair(6)),
                    _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(pair(2)), pair(8)),
                    _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(pair(4)), pair(10)),
                )
            };
            let x = _mm256_shuffle_pd::<0b1010>(a, b);
            let y = _mm256_shuffle_pd::<0b0101>(a, c);
            let z = _mm256_shuffle_pd::<0b1010>(b, c);
            let d = [
                _mm256_sub_pd(qx, x),
                _mm256_sub_pd(qy, y),
                _mm256_sub_pd(qz, z),
            ];
            let r2 = dot(d, d);
            let keep = _mm256_and_pd(
                _mm256_cmp_pd::<_CMP_LT_OQ>(r2, r2m),
                _mm256_cmp_pd::<_CMP_GT_OQ>(r2, zero),
            );
            let mut m = _mm256_movemask_pd(keep) as usize;
            if e - k < LANES {
                m &= (1 << (e - k)) - 1;
            }
            // SAFETY: `PACK.1[m]` is eight i32 (m < 16), read unaligned.
            let perm = unsafe { _mm256_loadu_si256(PACK.1[m].as_ptr() as *const __m256i) };
            let packed =
                |v: __m256d| _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), perm));
            store4(&mut cand.dx, n, packed(d[0]));
            store4(&mut cand.dy, n, packed(d[1]));
            store4(&mut cand.dz, n, packed(d[2]));
            store4(&mut cand.r2, n, packed(r2));
            let lane = &PACK.0[m];
            let slot = &mut cand.slot[n..n + LANES];
            for t in 0..LANES {
                slot[t] = k as u32 + lane[t];
            }
            n += m.count_ones() as usize;
            k += LANES;
        }
        cand.n = n;
    }

    /// Stores four lanes at `v[o..o + 4]` (a bounds-checked subslice).
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    pub(crate) fn store4(v: &mut [f64], o: usize, x: __m256d) {
        let s = &mut v[o..o + LANES];
        // SAFETY: `s` is a bounds-checked subslice of four f64 (unaligned store).
        unsafe { _mm256_storeu_pd(s.as_mut_ptr(), x) }
    }

    /// Groups of four candidates through the vector kernel; returns how many candidates were
    /// done (a multiple of four; the rest is left to the scalar loop).
    ///
    /// # Safety
    /// The CPU must have AVX and AVX2.
    #[target_feature(enable = "avx,avx2")]
    pub(super) unsafe fn fluid_pairs(
        s: &FluidSimd,
        ctx: &PairContext,
        me: &PairData,
        cand: &Candidates,
        out: &mut Rates,
        acc: &mut [FluidShare],
        touched: &mut Vec<u32>,
    ) -> usize {
        match (s.viscous, s.diffusion) {
            (false, Diffusion::None) => group::<false, 0>(s, ctx, me, cand, out, acc, touched),
            (false, Diffusion::MolteniColagrossi) => {
                group::<false, 1>(s, ctx, me, cand, out, acc, touched)
            }
            (false, Diffusion::Fourtakas) => group::<false, 2>(s, ctx, me, cand, out, acc, touched),
            (true, Diffusion::None) => group::<true, 0>(s, ctx, me, cand, out, acc, touched),
            (true, Diffusion::MolteniColagrossi) => {
                group::<true, 1>(s, ctx, me, cand, out, acc, touched)
            }
            (true, Diffusion::Fourtakas) => group::<true, 2>(s, ctx, me, cand, out, acc, touched),
        }
    }

    /// The kernel with the laminar term (`MU`) and diffusion `DIFF` (0 none, 1
    /// Molteni-Colagrossi, 2 Fourtakas) fixed. Each line names the scalar expression of
    /// `PairContext::fluid_pair` it evaluates (same operands, same order).
    #[target_feature(enable = "avx,avx2")]
    fn group<const MU: bool, const DIFF: u8>(
        s: &FluidSimd,
        ctx: &PairContext,
        me: &PairData,
        cand: &Candidates,
        out: &mut Rates,
        acc: &mut [FluidShare],
        touched: &mut Vec<u32>,
    ) -> usize {
        let n = cand.len();
        let groups = n / LANES;
        let splat = |x: f64| _mm256_set1_pd(x);
        let zero = _mm256_setzero_pd();
        let sign = splat(-0.0);
        let neg = |v: __m256d| _mm256_xor_pd(v, sign);
        let (one, half) = (splat(1.0), splat(0.5));
        let (m5a, inv_h, eta2) = (splat(s.m5a), splat(s.inv_h), splat(s.eta2));
        let (alpha_h, mu_sum, diff_k) = (splat(s.alpha_h), splat(s.mu_sum), splat(s.diff_k));
        let (neg_rho0, c02) = (splat(s.neg_rho0), splat(s.c02));
        let g = [splat(s.gravity.x), splat(s.gravity.y), splat(s.gravity.z)];
        // Particle i's side (`me`), and its per-pair factors that involve i only.
        let vi = [
            splat(me.velocity.x),
            splat(me.velocity.y),
            splat(me.velocity.z),
        ];
        let (p_i, inv_i, rho_i, c_i) = (
            splat(me.p_over_rho2),
            splat(me.inv_density),
            splat(me.density),
            splat(me.sound),
        );
        let m_i = splat(me.mass);
        let half_m_i = splat(0.5 * me.mass);
        let mi_mu = splat(me.mass * s.mu_sum);
        let v_i = splat(me.mass * me.inv_density);
        // The own side's acceleration and density rate as (x, y, z, density).
        let mut own = _mm256_setr_pd(
            out.acceleration.x,
            out.acceleration.y,
            out.acceleration.z,
            out.density_rate,
        );
        for q in 0..groups {
            let o = q * LANES;
            let ls = [
                cand.slot[o] as usize,
                cand.slot[o + 1] as usize,
                cand.slot[o + 2] as usize,
                cand.slot[o + 3] as usize,
            ];
            let recs = [
                &ctx.packed[ls[0]],
                &ctx.packed[ls[1]],
                &ctx.packed[ls[2]],
                &ctx.packed[ls[3]],
            ];
            let (a0, b0) = halves(recs[0]);
            let (a1, b1) = halves(recs[1]);
            let (a2, b2) = halves(recs[2]);
            let (a3, b3) = halves(recs[3]);
            let [vjx, vjy, vjz, p_j] = transpose([a0, a1, a2, a3]);
            let [inv_j, rho_j, m_j, c_j] = transpose([b0, b1, b2, b3]);
            let d = [load4(&cand.dx, o), load4(&cand.dy, o), load4(&cand.dz, o)];
            let r2 = load4(&cand.r2, o);
            let grad = gradient(d, r2, m5a, inv_h);
            // v_ij = me.velocity - pj.velocity; vdg = v_ij . grad.
            let vij = [
                _mm256_sub_pd(vi[0], vjx),
                _mm256_sub_pd(vi[1], vjy),
                _mm256_sub_pd(vi[2], vjz),
            ];
            let vdg = dot(vij, grad);
            // out.density_rate += m_j vdg; out_j.density_rate += m_i vdg.
            let own_dr = _mm256_mul_pd(m_j, vdg);
            let oth_dr = _mm256_mul_pd(m_i, vdg);
            // inv_r2e = 1 / (r2 + eta2).
            let inv_r2e = _mm256_div_pd(one, _mm256_add_pd(r2, eta2));
            // visc = alpha h (c_i + c_j) (-vr) inv_r2e / (rho_i + rho_j) where vr < 0, else 0.
            let visc = if s.artificial {
                let vr = dot(vij, d);
                let v = _mm256_div_pd(
                    _mm256_mul_pd(
                        _mm256_mul_pd(_mm256_mul_pd(alpha_h, _mm256_add_pd(c_i, c_j)), neg(vr)),
                        inv_r2e,
                    ),
                    _mm256_add_pd(rho_i, rho_j),
                );
                sel(_mm256_cmp_pd::<_CMP_LT_OQ>(vr, zero), v, zero)
            } else {
                zero
            };
            // pterm = p_i + p_j + visc.
            let pterm = _mm256_add_pd(_mm256_add_pd(p_i, p_j), visc);
            // out.acceleration -= grad (m_j pterm); out_j.acceleration += grad (m_i pterm).
            let own_s = _mm256_mul_pd(m_j, pterm);
            let oth_s = _mm256_mul_pd(m_i, pterm);
            let own_p = [
                _mm256_mul_pd(grad[0], own_s),
                _mm256_mul_pd(grad[1], own_s),
                _mm256_mul_pd(grad[2], own_s),
            ];
            let mut oth_a = [
                _mm256_add_pd(zero, _mm256_mul_pd(grad[0], oth_s)),
                _mm256_add_pd(zero, _mm256_mul_pd(grad[1], oth_s)),
                _mm256_add_pd(zero, _mm256_mul_pd(grad[2], oth_s)),
            ];
            // energy += 0.5 m pterm vdg (each side).
            let own_e = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(half, m_j), pterm), vdg);
            let oth_e = _mm256_add_pd(zero, _mm256_mul_pd(_mm256_mul_pd(half_m_i, pterm), vdg));
            let r_dot_grad = dot(d, grad);
            // Morris: out += v_ij (m_j mu_sum inv_i inv_j rdg inv_r2e); out_j -= v_ij (m_i
            // mu_sum inv_j inv_i rdg inv_r2e).
            let mut own_lam = [zero; 3];
            if MU {
                let own_c = _mm256_mul_pd(
                    _mm256_mul_pd(
                        _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(m_j, mu_sum), inv_i), inv_j),
                        r_dot_grad,
                    ),
                    inv_r2e,
                );
                let oth_c = _mm256_mul_pd(
                    _mm256_mul_pd(
                        _mm256_mul_pd(_mm256_mul_pd(mi_mu, inv_j), inv_i),
                        r_dot_grad,
                    ),
                    inv_r2e,
                );
                for a in 0..3 {
                    own_lam[a] = _mm256_mul_pd(vij[a], own_c);
                    oth_a[a] = _mm256_sub_pd(oth_a[a], _mm256_mul_pd(vij[a], oth_c));
                }
            }
            // Diffusion: K (rho_j - rho_i [- hydro]) (-rdg) inv_r2e v_j and the mirror for j.
            let mut own_diff = zero;
            let mut oth_dr = _mm256_add_pd(zero, oth_dr);
            if DIFF != 0 {
                let v_j = _mm256_mul_pd(m_j, inv_j);
                let (mut dji, mut dij) = (_mm256_sub_pd(rho_j, rho_i), _mm256_sub_pd(rho_i, rho_j));
                if DIFF == 2 {
                    // hydro = -rho0 (g . d) / c0^2; j's hydro_j = -rho0 (-(g . d)) / c0^2 is
                    // exactly -hydro (IEEE products and quotients are sign-symmetric).
                    let hydro = _mm256_div_pd(_mm256_mul_pd(neg_rho0, dot(g, d)), c02);
                    dji = _mm256_sub_pd(dji, hydro);
                    dij = _mm256_sub_pd(dij, neg(hydro));
                }
                let mrdg = neg(r_dot_grad);
                own_diff = _mm256_mul_pd(
                    _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(diff_k, dji), mrdg), inv_r2e),
                    v_j,
                );
                let oth_diff = _mm256_mul_pd(
                    _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(diff_k, dij), mrdg), inv_r2e),
                    v_i,
                );
                oth_dr = _mm256_add_pd(oth_dr, oth_diff);
            }
            // Lane by lane in pair order: the scalar loop's additions, each lane's terms
            // transposed into one vector per lane over (x, y, z, density): `a - b` is `a + (-b)`
            // in IEEE arithmetic, and adding -0.0 leaves every value (also -0.0) as it is, so
            // a term the scalar code does not add is -0.0 here.
            let own1 = transpose([neg(own_p[0]), neg(own_p[1]), neg(own_p[2]), own_dr]);
            let own2 = transpose([
                if MU { own_lam[0] } else { sign },
                if MU { own_lam[1] } else { sign },
                if MU { own_lam[2] } else { sign },
                if DIFF != 0 { own_diff } else { sign },
            ]);
            let oth = transpose([oth_a[0], oth_a[1], oth_a[2], oth_dr]);
            let (own_e, oth_e) = (lanes(own_e), lanes(oth_e));
            for k in 0..LANES {
                own = _mm256_add_pd(own, own1[k]);
                if MU || DIFF != 0 {
                    own = _mm256_add_pd(own, own2[k]);
                }
                out.energy_rate += own_e[k];
                let a = &mut acc[ls[k]];
                if a.pairs == 0 {
                    touched.push(ls[k] as u32);
                }
                let p = &mut a.acceleration as *mut glam::DVec3 as *mut f64;
                // SAFETY: `FluidShare` is `repr(C)` with its acceleration (three f64) and
                // density rate in its first 32 bytes (asserted at the top of the file), and `p`
                // comes from a live `&mut` to it: the unaligned load and store stay inside.
                unsafe { _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), oth[k])) };
                a.energy_rate += oth_e[k];
                a.pairs += 1;
            }
        }
        let own = lanes(own);
        out.acceleration = glam::DVec3::new(own[0], own[1], own[2]);
        out.density_rate = own[3];
        out.neighbours += (groups * LANES) as u32;
        groups * LANES
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::{Avx2, collect_candidates};
    use super::{Candidates, FluidSimd, avx2_detected, scalar_pairs};
    use crate::fluid_rates::Rates;
    use crate::pair_once::{FluidShare, PairOnceScratch, evaluate_with};
    use crate::*;
    use glam::DVec3;

    /// Pseudo-random numbers in [-0.5, 0.5) (64-bit LCG, Knuth's MMIX constants; also the
    /// other SIMD files' tests).
    pub(crate) fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// Tait water (c0 20 m/s) with dynamic viscosity `mu` (Pa s) and artificial `alpha`.
    pub(crate) fn phase(mu: f64, alpha: f64) -> FluidPhase {
        FluidPhase {
            rest_density: 1000.0,
            eos: Eos::Tait {
                gamma: 7.0,
                sound_speed: SoundSpeed::Given(20.0),
            },
            viscosity: Viscosity {
                dynamic: mu,
                artificial_alpha: alpha,
            },
            pressure_floor: None,
        }
    }

    /// A jittered block with random velocities and densities in a closed Adami tank (several
    /// 256-slot chunks), plus a particle doubled (r = 0, skipped by both paths) and one at
    /// almost exactly the support radius of another.
    fn scene(
        diffusion: DensityDiffusion,
        mu: f64,
        alpha: f64,
        phases: usize,
        density: DensityMethod,
    ) -> (SphSolver, Fluid, Vec<WallSet>) {
        let dx = 0.02;
        let tank = DVec3::new(0.24, 0.2, 0.2);
        let domain = Domain {
            min: DVec3::splat(-0.1),
            max: tank + 0.1,
            periodic: [false; 3],
        };
        let mut s = SphSettings::new(dx, phase(mu, alpha), domain);
        for _ in 1..phases {
            s.phases.push(phase(2.0 * mu, alpha));
        }
        s.diffusion = diffusion;
        s.density = density;
        let solver = SphSolver::new(s).unwrap();
        let h = solver.smoothing_length();
        let walls = vec![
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
        let mut fluid = Fluid::new();
        let mut rnd = lcg(11);
        for k in 0..5 {
            for j in 0..10 {
                for i in 0..12 {
                    let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx
                        + DVec3::new(rnd(), rnd(), rnd()) * 0.1 * dx;
                    let rho = 1000.0 * (1.0 + 0.01 * rnd());
                    let vel = DVec3::new(rnd(), rnd(), rnd()) * 0.5;
                    let ph = u8::from(phases > 1 && i >= 6);
                    fluid.push(x, vel, rho, rho * dx * dx * dx, ph);
                }
            }
        }
        let x0 = fluid.position[17];
        fluid.push(x0, DVec3::X, 1001.0, 1000.0 * dx * dx * dx, 0);
        // Just inside the support radius 2h of particle 40 (along z, above the block).
        let x1 = fluid.position[40] + DVec3::new(0.0, 0.0, 2.0 * h * (1.0 - 1e-15));
        fluid.push(x1, -DVec3::Z, 999.0, 1000.0 * dx * dx * dx, 0);
        (solver, fluid, walls)
    }

    fn same_rates(a: &[Rates], b: &[Rates], what: &str) {
        assert_eq!(a.len(), b.len());
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            let bits = |r: &Rates| {
                [
                    r.acceleration.x.to_bits(),
                    r.acceleration.y.to_bits(),
                    r.acceleration.z.to_bits(),
                    r.density_rate.to_bits(),
                    r.energy_rate.to_bits(),
                    u64::from(r.neighbours),
                ]
            };
            assert_eq!(bits(x), bits(y), "{what}: particle {k}");
        }
    }

    #[test]
    fn simd_pass_is_bit_identical_to_the_scalar_pass() {
        // Reference: the scalar pair-once pass (itself tested against the full gather in
        // pair_once.rs). Every rate and wall force must have the same bits, for each served
        // diffusion model, with and without laminar and artificial viscosity.
        for diffusion in [
            DensityDiffusion::None,
            DensityDiffusion::MolteniColagrossi { delta: 0.1 },
            DensityDiffusion::Fourtakas { delta: 0.1 },
        ] {
            for (mu, alpha) in [(0.0, 0.05), (1e-3, 0.05), (1e-3, 0.0), (0.0, 0.0)] {
                let what = format!("{diffusion:?} mu {mu} alpha {alpha}");
                let (mut solver, mut fluid, mut walls) =
                    scene(diffusion, mu, alpha, 1, DensityMethod::Continuity);
                solver.evaluate(&mut fluid, &mut walls).unwrap();
                let ctx = solver.context(&fluid, &walls);
                let simd = FluidSimd::plan(&ctx);
                assert_eq!(simd.is_some(), avx2_detected(), "{what}: served");
                // Without AVX2 this still checks the candidate buffer + scalar loop.
                let simd = simd.or_else(|| FluidSimd::for_settings(&ctx)).unwrap();
                let scalar = evaluate_with(&ctx, &mut PairOnceScratch::default(), None);
                let vector = evaluate_with(&ctx, &mut PairOnceScratch::default(), Some(&simd));
                let amax = scalar
                    .rates
                    .iter()
                    .map(|r| r.acceleration.length())
                    .fold(0.0, f64::max);
                assert!(amax > 1.0, "{what}: non-trivial rates {amax}");
                same_rates(&scalar.rates, &vector.rates, &what);
                assert_eq!(scalar.wall_forces, vector.wall_forces, "{what}");
            }
        }
    }

    #[test]
    fn kernel_matches_the_scalar_loop_at_the_support_edge_and_both_ways() {
        // Hand-made candidates of one particle: distances from 1e-6 h to just above 2h (the
        // kernel's `q >= 2` cut on both sides of the edge, where rounding decides), random
        // directions so that pairs approach (vr < 0, viscosity on) and recede, and group
        // sizes that leave every tail length 0-3 to the scalar loop.
        let (mut solver, mut fluid, mut walls) = scene(
            DensityDiffusion::Fourtakas { delta: 0.1 },
            1e-3,
            0.05,
            1,
            DensityMethod::Continuity,
        );
        solver.evaluate(&mut fluid, &mut walls).unwrap();
        let ctx = solver.context(&fluid, &walls);
        let Some(simd) = FluidSimd::plan(&ctx).or_else(|| FluidSimd::for_settings(&ctx)) else {
            panic!("Fourtakas, one phase, continuity must be served");
        };
        let h = ctx.kernel.h;
        let n = ctx.packed.len();
        let mut rnd = lcg(5);
        let (mut approaching, mut receding, mut cut) = (0, 0, 0);
        for count in [0usize, 1, 2, 3, 4, 5, 7, 8, 29, 64] {
            let (k, i) = (3usize, ctx.grid.cell_order()[3] as usize);
            let me = ctx.packed[k];
            let mut cand = Candidates::default();
            for c in 0..count {
                let l = 4 + (c * 37) % (n - 4);
                let j = ctx.grid.cell_order()[l] as usize;
                let dir = DVec3::new(rnd(), rnd(), rnd()).normalize();
                let r = match c % 4 {
                    0 => 2.0 * h * (1.0 - (c % 9) as f64 * f64::EPSILON),
                    1 => 2.0 * h * (1.0 + f64::EPSILON),
                    2 => 1e-6 * h,
                    _ => 2.0 * h * (rnd() + 0.5),
                };
                let d = dir * r;
                let r2 = d.length_squared();
                if (r2.sqrt() / h) >= 2.0 {
                    cut += 1;
                }
                let vr = (me.velocity - ctx.packed[l].velocity).dot(d);
                if vr < 0.0 {
                    approaching += 1;
                } else {
                    receding += 1;
                }
                cand.push(l, j, d, r2);
            }
            let ci = &ctx.phases[0];
            let run = |vector: bool| {
                let mut out = Rates::default();
                let mut acc = vec![FluidShare::default(); n];
                let mut touched = Vec::new();
                if vector {
                    simd.fluid_pairs(&ctx, i, &me, ci, &cand, &mut out, &mut acc, &mut touched);
                } else {
                    scalar_pairs(&ctx, i, &me, ci, &cand, 0, &mut out, &mut acc, &mut touched);
                }
                let shares: Vec<Rates> = touched
                    .iter()
                    .map(|&l| {
                        let a = acc[l as usize];
                        Rates {
                            acceleration: a.acceleration,
                            density_rate: a.density_rate,
                            energy_rate: a.energy_rate,
                            neighbours: a.pairs,
                        }
                    })
                    .collect();
                (out, touched, shares)
            };
            let (o1, t1, s1) = run(false);
            let (o2, t2, s2) = run(true);
            same_rates(&[o1], &[o2], &format!("own side, {count} pairs"));
            assert_eq!(t1, t2, "touched, {count} pairs");
            same_rates(&s1, &s2, &format!("other sides, {count} pairs"));
            assert_eq!(o1.neighbours as usize, count);
        }
        assert!(
            approaching > 10 && receding > 10 && cut > 5,
            "{approaching} {receding} {cut}"
        );
    }

    #[test]
    fn candidate_scan_matches_the_grid_query_with_periodic_images() {
        // The collector against `CellGrid::for_each_slot_from` plus the scalar filter (r2 > 0,
        // not blocked), for every slot's half-stencil query: same slots, indices and bits of d
        // and r2, same order; periodic and bounded axes, doubled points (r2 = 0) and a
        // `blocked` that rejects every seventh particle.
        let (mut solver, mut fluid, mut walls) = scene(
            DensityDiffusion::None,
            0.0,
            0.05,
            1,
            DensityMethod::Continuity,
        );
        solver.evaluate(&mut fluid, &mut walls).unwrap();
        let ctx = solver.context(&fluid, &walls);
        let simd = FluidSimd::plan(&ctx)
            .or_else(|| FluidSimd::for_settings(&ctx))
            .unwrap();
        let mut rnd = lcg(77);
        let (min, max) = (DVec3::ZERO, DVec3::new(1.0, 0.7, 0.5));
        let mut pts: Vec<DVec3> = (0..700)
            .map(|_| (DVec3::new(rnd(), rnd(), rnd()) + 0.5) * max)
            .collect();
        pts.extend_from_within(..20);
        let radius = 0.12;
        let blocked = |j: usize, _d: DVec3| j.is_multiple_of(7);
        let mut total = 0;
        for periodic in [
            [true, false, false],
            [false; 3],
            [true; 3],
            [false, true, true],
        ] {
            let mut grid = crate::cell_grid::CellGrid::default();
            grid.rebuild(min, max, radius, periodic, &pts);
            let mut cand = Candidates::default();
            for k in 0..pts.len() {
                let q = pts[grid.cell_order()[k] as usize];
                let mut want = Candidates::default();
                grid.for_each_slot_from(q, radius, k + 1, |l, j, d, r2| {
                    if r2 > 0.0 && !blocked(j, d) {
                        want.push(l, j, d, r2);
                    }
                });
                simd.collect(&grid, q, radius, k + 1, &mut cand, blocked);
                let (nw, nc) = (want.len(), cand.len());
                assert_eq!(nw, nc, "{periodic:?} slot {k}");
                let bits = |v: &[f64]| v[..nw].iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(want.slot[..nw], cand.slot[..nw], "{periodic:?} slot {k}");
                assert_eq!(want.index[..nw], cand.index[..nw], "{periodic:?} slot {k}");
                for (a, b) in [
                    (&want.dx, &cand.dx),
                    (&want.dy, &cand.dy),
                    (&want.dz, &cand.dz),
                    (&want.r2, &cand.r2),
                ] {
                    assert_eq!(bits(a), bits(b), "{periodic:?} slot {k}");
                }
                total += cand.len();
            }
        }
        assert!(total > 10_000, "candidates {total}");
    }

    #[test]
    fn eight_slot_scan_matches_the_four_slot_and_scalar_scans() {
        // The AVX-512 scan (where the CPU has it), the AVX2 scan and the scalar scan give the
        // same candidates with the same bits in the same order, from every slot's half-stencil
        // query and full query, on bounded and periodic grids with doubled points (r2 = 0)
        // and runs of every length (short rows, the tail of the slot array).
        let mut rnd = lcg(91);
        let (min, max) = (DVec3::ZERO, DVec3::new(1.0, 0.7, 0.5));
        let mut pts: Vec<DVec3> = (0..900)
            .map(|_| (DVec3::new(rnd(), rnd(), rnd()) + 0.5) * max)
            .collect();
        pts.extend_from_within(..30);
        let radius = 0.12;
        let scans = [None, Avx2::detect().map(Avx2::narrow), Avx2::detect()];
        let mut compared = 0;
        for periodic in [[false; 3], [true, false, false], [true; 3]] {
            let mut grid = crate::cell_grid::CellGrid::default();
            grid.rebuild(min, max, radius, periodic, &pts);
            let listed = |t: Option<Avx2>, q: DVec3, first: usize| {
                let mut c = Candidates::default();
                collect_candidates(t, &grid, q, radius, first, &mut c, |_, _| false);
                (0..c.len())
                    .map(|k| {
                        let b = [c.dx[k], c.dy[k], c.dz[k], c.r2[k]].map(f64::to_bits);
                        (c.slot[k], c.index[k], b)
                    })
                    .collect::<Vec<_>>()
            };
            for k in 0..pts.len() {
                let q = pts[grid.cell_order()[k] as usize];
                for first in [0, k + 1] {
                    let want = listed(None, q, first);
                    for t in &scans[1..] {
                        assert_eq!(listed(*t, q, first), want, "{periodic:?} slot {k}");
                        compared += usize::from(t.is_some());
                    }
                }
            }
        }
        // Without AVX2 only the scalar scan runs (nothing to compare).
        if Avx2::detect().is_some() {
            assert!(compared > 5000, "{compared}");
        }
    }

    #[test]
    fn unsupported_settings_keep_the_scalar_path() {
        let plan = |d, phases, m| {
            let (mut solver, mut fluid, mut walls) = scene(d, 1e-3, 0.05, phases, m);
            solver.evaluate(&mut fluid, &mut walls).unwrap();
            FluidSimd::for_settings(&solver.context(&fluid, &walls)).is_some()
        };
        let fourtakas = DensityDiffusion::Fourtakas { delta: 0.1 };
        assert!(plan(fourtakas, 1, DensityMethod::Continuity));
        assert!(!plan(
            DensityDiffusion::Antuono { delta: 0.1 },
            1,
            DensityMethod::Continuity
        ));
        assert!(!plan(fourtakas, 2, DensityMethod::Continuity));
        assert!(!plan(fourtakas, 1, DensityMethod::Summation));
    }
}
