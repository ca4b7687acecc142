//! The wall pairs of the pair-once force pass (`pair_once.rs`): the Adami arm of
//! `PairContext::wall_pair` four pairs at a time with AVX2 intrinsics, for wall particles seen
//! directly (no thin-wall occluder flagged for the fluid particle) with the kernel
//! `WendlandC2::new(h)`, on x86-64 CPUs that report AVX2 at run time ([`WallPairSimd::plan`],
//! decided once per pass). Monaghan-Kajtar wall sets and fluid particles with occluders take
//! the scalar loop (decided per wall set and fluid particle, never per pair).
//!
//! Bit-identical to the scalar loop, in two stages per fluid particle and wall set:
//! 1. The candidates: those of `WallLists::collect` (`wall_lists.rs`: the wall grid's query
//!    with `r2 > 0`, in its order, with its `d` and `r2` bits, from the particle's Verlet list
//!    or by the grid walk), the scalar loop's candidates ([`WallPairSimd::collect`]).
//! 2. [`WallPairSimd::wall_pairs`]: each lane performs the IEEE operations of `wall_pair`'s
//!    Adami arm in the same order (no fused multiply-add; the kernel's `q >= 2` and the
//!    artificial viscosity's `vr >= 0` are blends of values both arms compute; a pair that
//!    fails the wet-side test, `d . n_w - depth_w <= 0`, on which `wall_pair` returns a zero
//!    `Rates`, gets +0 rates by a blend, added as the scalar loop adds that zero `Rates`), and
//!    the pairs are added to the particle's rates and pushed as `WallShare`s lane by lane in
//!    pair order, with the scalar code's `acceleration != 0` condition. The last group may be partial (its spare
//!    lanes are computed and dropped).
//!
//! The wall particle's values are read from the `WallSet` by index, four particles at a time
//! (a `DVec3` as a 16-byte load of x, y and a scalar z, transposed in registers); its mass
//! `rho_w V_w` and `p_w / (rho_w rho_w)` are computed in the lanes with `wall_pair`'s
//! operations (so the same bits). Packing them per wall-grid slot once per pass (36b8fdb's
//! records) cost about what the kernel saved: bench_sph's SPHERIC-2 walls have three times
//! the fluid's particles (33,738 and 10,850), every slot packed each step.
//!
//! Loads take raw pointers, which is why this file allows `unsafe`: every pointer comes from a
//! bounds-checked reference (`&v[w]` for a `DVec3`, three f64 whose layout is asserted
//! below) or from the helpers of `fluid_pair_simd.rs` (bounds-checked subslices of
//! the candidate storage, which [`grow`] keeps four entries longer than the list), and each
//! block says so.

#![allow(unsafe_code)]

use crate::cell_grid::CellGrid;
use crate::fluid_pair_simd::{Avx2, Candidates, kernel_constants};
use crate::fluid_rates::{PairContext, Rates};
use crate::pair_once::{WallShare, add_wall};
use crate::wall::{Slip, WallModel, WallSet};
use glam::DVec3;

// The layout the kernel's 16-byte `DVec3` loads rely on: x, y, z, three f64 in a row.
const _: () = assert!(core::mem::size_of::<DVec3>() == 24);
const _: () = assert!(core::mem::offset_of!(DVec3, x) == 0);
const _: () = assert!(core::mem::offset_of!(DVec3, y) == 8);
const _: () = assert!(core::mem::offset_of!(DVec3, z) == 16);

/// Per-pass constants of the wall-pair kernel; exists only for the Wendland kernel of
/// `WendlandC2::new(h)`; with `avx2` (only from [`WallPairSimd::plan`]) groups of four go through
/// the AVX2 kernel, without it every candidate through the scalar `wall_pair`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WallPairSimd {
    /// The proof that the CPU has AVX and AVX2, where it does.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    avx2: Option<Avx2>,
    /// `-5 * 21/(16 pi h^3)`, 1/m^3, as `WendlandC2::gradient` uses it.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    m5a: f64,
    /// `1 / h`, 1/m.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    inv_h: f64,
}

impl WallPairSimd {
    /// The kernel for this pass: AVX2 where the CPU has it, `None` (the scalar loop) when the
    /// CPU lacks it or the kernel is not served.
    pub(crate) fn plan(ctx: &PairContext) -> Option<Self> {
        let avx2 = Avx2::detect()?;
        Self::for_settings(ctx).map(|s| Self {
            avx2: Some(avx2),
            ..s
        })
    }

    /// The constants for a served kernel, without AVX2 (candidates, then scalar `wall_pair`
    /// per candidate: the fallback the tests also run on CPUs without AVX2).
    pub(crate) fn for_settings(ctx: &PairContext) -> Option<Self> {
        let (m5a, inv_h) = kernel_constants(&ctx.kernel)?;
        Some(Self {
            avx2: None,
            m5a,
            inv_h,
        })
    }

    /// The slip of `wall` when fluid particle i's pairs with it take this path (an Adami set
    /// and no occluder flagged for i), `None` for the scalar loop.
    pub(crate) fn serves(ctx: &PairContext, wall: &WallSet, i: usize) -> Option<Slip> {
        match wall.model {
            WallModel::Adami { slip } if !ctx.occlusion.flagged(i) => Some(slip),
            _ => None,
        }
    }

    /// The wall candidates of fluid particle i at `q` (m) in wall set `s` (its wall grid
    /// `grid`) within `radius` (m): `WallLists::collect` (the grid query's candidates with
    /// `r2 > 0`, in its order, with its bits), dry pairs included (the kernel and `wall_pair`
    /// test the wet side themselves), with the storage grown for the kernel's last group
    /// ([`grow`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn collect(
        &self,
        ctx: &PairContext,
        s: usize,
        i: usize,
        grid: &CellGrid,
        q: DVec3,
        radius: f64,
        cand: &mut Candidates,
    ) {
        let lists = ctx.wall_lists;
        lists.collect(s, i, self.avx2, grid, q, radius, cand, |_, _| false);
        grow(cand, cand.len());
    }

    /// Evaluates the wall candidates `cand` of fluid particle i with wall set `set` (`wall`,
    /// served with `slip`): adds each pair's rates to `out` and
    /// pushes its `WallShare` to `shares`, in pair order, exactly what the scalar loop of
    /// `ChunkOut::fill` does, bit for bit.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn wall_pairs(
        &self,
        ctx: &PairContext,
        i: usize,
        set: usize,
        wall: &WallSet,
        slip: Slip,
        cand: &Candidates,
        out: &mut Rates,
        shares: &mut Vec<WallShare>,
    ) {
        if cand.len() == 0 {
            return;
        }
        #[allow(unused_mut)]
        let mut done = 0;
        #[cfg(target_arch = "x86_64")]
        if self.avx2.is_some() {
            let ph = &ctx.phases[ctx.phase[i] as usize];
            let rho_i = ctx.density[i];
            let me = Particle {
                velocity: ctx.velocity[i],
                rho_i,
                // The per-pair expressions of `wall_pair` that involve i alone.
                p_over_rho2: ctx.pressure[i] / (rho_i * rho_i),
                neg_alpha_c: -ph.alpha * ctx.sound[i],
                artificial: ph.alpha != 0.0,
                mu_sum: ph.mu + ph.mu,
                mass: ctx.mass[i],
                h: ctx.kernel.h,
                eta2: ctx.eta2,
            };
            let laminar = slip == Slip::NoSlip && ph.mu > 0.0;
            // SAFETY: `avx2` is `Some` only when `Avx2::detect` found AVX and AVX2 on this CPU.
            done = unsafe {
                if laminar {
                    avx2::pairs::<true>(self, &me, wall, cand, set as u32, out, shares)
                } else {
                    avx2::pairs::<false>(self, &me, wall, cand, set as u32, out, shares)
                }
            };
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = slip;
        scalar_pairs(ctx, i, set, wall, cand, done, out, shares);
    }
}

/// Grows the storage of `cand` to at least `need` + 4 entries (the AVX2 kernel reads its
/// last, partial group of four from the storage behind the list).
fn grow(cand: &mut Candidates, need: usize) {
    let need = need + 4;
    if cand.slot.len() < need {
        let len = need.max(2 * cand.slot.len()).max(64);
        cand.slot.resize(len, 0);
        cand.index.resize(len, 0);
        cand.dx.resize(len, 0.0);
        cand.dy.resize(len, 0.0);
        cand.dz.resize(len, 0.0);
        cand.r2.resize(len, 0.0);
    }
}

/// The fluid particle's side of a wall pair, per-particle factors precomputed with the
/// operations `wall_pair` performs per pair.
#[cfg(target_arch = "x86_64")]
struct Particle {
    /// Velocity, m/s.
    velocity: DVec3,
    /// Density, kg/m^3.
    rho_i: f64,
    /// `p_i / (rho_i rho_i)`, m^5/(kg s^2).
    p_over_rho2: f64,
    /// `-alpha c_i`, m/s.
    neg_alpha_c: f64,
    /// `alpha != 0`.
    artificial: bool,
    /// `mu + mu`, Pa s.
    mu_sum: f64,
    /// Mass, kg.
    mass: f64,
    /// Smoothing length, m.
    h: f64,
    /// `0.01 h^2`, m^2.
    eta2: f64,
}

/// The scalar loop over candidates `from..`: `wall_pair` per pair, added as `ChunkOut::fill`
/// adds it.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn scalar_pairs(
    ctx: &PairContext,
    i: usize,
    set: usize,
    wall: &WallSet,
    cand: &Candidates,
    from: usize,
    out: &mut Rates,
    shares: &mut Vec<WallShare>,
) {
    for c in from..cand.len() {
        let w = cand.index[c] as usize;
        let d = DVec3::new(cand.dx[c], cand.dy[c], cand.dz[c]);
        let r = ctx.wall_pair(i, wall, w, d, cand.r2[c]);
        add_wall(out, shares, &r, ctx.mass[i], set, w);
    }
}

/// The AVX2 kernel (x86-64 only; entered only with an `Avx2` token).
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Particle, WallPairSimd};
    use crate::fluid_pair_simd::Candidates;
    use crate::fluid_pair_simd::avx2::{dot, gradient, lanes, load4, sel, transpose};
    use crate::fluid_rates::Rates;
    use crate::pair_once::WallShare;
    use crate::wall::WallSet;
    use core::arch::x86_64::*;
    use glam::DVec3;

    /// Pairs per group.
    const LANES: usize = 4;

    /// The components of `v[w[0]]`, ..., `v[w[3]]` as `[x, y, z]` lanes.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn vec3(v: &[DVec3], w: [usize; LANES]) -> [__m256d; 3] {
        let r = [&v[w[0]], &v[w[1]], &v[w[2]], &v[w[3]]];
        let xy = |p: &DVec3| {
            // SAFETY: `p` is a reference to a DVec3, three f64 in a row (layout asserted at
            // the top of the file), so the 16-byte load of x and y lies inside it.
            unsafe { _mm_loadu_pd(p as *const DVec3 as *const f64) }
        };
        // a = [x0 y0 x2 y2], b = [x1 y1 x3 y3].
        let a = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(xy(r[0])), xy(r[2]));
        let b = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(xy(r[1])), xy(r[3]));
        [
            _mm256_unpacklo_pd(a, b),
            _mm256_unpackhi_pd(a, b),
            _mm256_setr_pd(r[0].z, r[1].z, r[2].z, r[3].z),
        ]
    }

    /// `v[w[0]]`, ..., `v[w[3]]` as lanes.
    #[inline]
    #[target_feature(enable = "avx,avx2")]
    fn gather(v: &[f64], w: [usize; LANES]) -> __m256d {
        _mm256_setr_pd(v[w[0]], v[w[1]], v[w[2]], v[w[3]])
    }

    /// Groups of four candidates through the vector kernel (`MU`: the laminar term), the last
    /// group partial (its lanes past the list computed from the storage behind it, with lane
    /// 0's record, and dropped) where the storage holds the whole group; returns how many
    /// candidates were done (the rest is left to the scalar loop).
    /// Each line names the scalar expression of `wall_pair`'s Adami arm it evaluates.
    ///
    /// # Safety
    /// The CPU must have AVX and AVX2.
    #[target_feature(enable = "avx,avx2")]
    pub(super) unsafe fn pairs<const MU: bool>(
        k: &WallPairSimd,
        me: &Particle,
        wall: &WallSet,
        cand: &Candidates,
        set: u32,
        out: &mut Rates,
        shares: &mut Vec<WallShare>,
    ) -> usize {
        let n = cand.len();
        let whole = n.div_ceil(LANES) * LANES;
        let fits = whole <= cand.slot.len()
            && whole <= cand.index.len()
            && whole <= cand.dx.len()
            && whole <= cand.dy.len()
            && whole <= cand.dz.len()
            && whole <= cand.r2.len();
        let groups = if fits { whole / LANES } else { n / LANES };
        let splat = |x: f64| _mm256_set1_pd(x);
        let zero = _mm256_setzero_pd();
        let half = splat(0.5);
        let (m5a, inv_h) = (splat(k.m5a), splat(k.inv_h));
        let (h, eta2) = (splat(me.h), splat(me.eta2));
        let vi = [
            splat(me.velocity.x),
            splat(me.velocity.y),
            splat(me.velocity.z),
        ];
        let (rho_i, p_i, nac) = (
            splat(me.rho_i),
            splat(me.p_over_rho2),
            splat(me.neg_alpha_c),
        );
        let (mu_sum, m_i) = (splat(me.mu_sum), splat(me.mass));
        // The particle's acceleration and density rate as (x, y, z, density).
        let mut own = _mm256_setr_pd(
            out.acceleration.x,
            out.acceleration.y,
            out.acceleration.z,
            out.density_rate,
        );
        for q in 0..groups {
            let o = q * LANES;
            let active = (n - o).min(LANES);
            // Lanes past the list read lane 0's wall particle (any valid one would do).
            let index = |l: usize| cand.index[if l < active { o + l } else { o }] as usize;
            let w = [index(0), index(1), index(2), index(3)];
            let [vwx, vwy, vwz] = vec3(&wall.velocity, w);
            let [gx, gy, gz] = vec3(&wall.ghost_velocity, w);
            let rho_w = gather(&wall.density, w);
            // m_w = rho_w * vol_w; p_w / (rho_w * rho_w).
            let m_w = _mm256_mul_pd(rho_w, gather(&wall.volume, w));
            let p_w = _mm256_div_pd(gather(&wall.pressure, w), _mm256_mul_pd(rho_w, rho_w));
            let d = [load4(&cand.dx, o), load4(&cand.dy, o), load4(&cand.dz, o)];
            let r2 = load4(&cand.r2, o);
            // The wet-side test: wet = !(d . n_w - depth_w <= 0) (NaN is wet, as there); a dry
            // pair's rates are zero (blended below).
            let normal = vec3(&wall.normal, w);
            let depth = gather(&wall.depth, w);
            let wet = _mm256_cmp_pd::<_CMP_NLE_UQ>(_mm256_sub_pd(dot(d, normal), depth), zero);
            // grad = WendlandC2::gradient(d, sqrt(r2)): zero where q >= 2.
            let grad = gradient(d, r2, m5a, inv_h);
            // v_wall = v_i - v_w; out.density_rate += m_w (v_wall . grad) (into a zero Rates).
            let v_wall = [
                _mm256_sub_pd(vi[0], vwx),
                _mm256_sub_pd(vi[1], vwy),
                _mm256_sub_pd(vi[2], vwz),
            ];
            let vdg = dot(v_wall, grad);
            let dr = _mm256_add_pd(zero, _mm256_mul_pd(m_w, vdg));
            // v_ghost = v_i - ghost.
            let v_ghost = [
                _mm256_sub_pd(vi[0], gx),
                _mm256_sub_pd(vi[1], gy),
                _mm256_sub_pd(vi[2], gz),
            ];
            let r2e = _mm256_add_pd(r2, eta2);
            // artificial_viscosity: vr = v_ghost . d; 0 where vr >= 0 (or alpha == 0), else
            // mu = h vr / (r2 + eta2), -alpha c mu / (0.5 (rho_i + rho_w)).
            let visc = if me.artificial {
                let vr = dot(v_ghost, d);
                let mu = _mm256_div_pd(_mm256_mul_pd(h, vr), r2e);
                let rho = _mm256_mul_pd(half, _mm256_add_pd(rho_i, rho_w));
                let v = _mm256_div_pd(_mm256_mul_pd(nac, mu), rho);
                sel(_mm256_cmp_pd::<_CMP_NGE_UQ>(vr, zero), v, zero)
            } else {
                zero
            };
            // pterm = p_i / (rho_i rho_i) + p_w / (rho_w rho_w) + visc.
            let pterm = _mm256_add_pd(_mm256_add_pd(p_i, p_w), visc);
            // out.acceleration -= grad (m_w pterm) (into a zero Rates).
            let s = _mm256_mul_pd(m_w, pterm);
            let mut acc = [
                _mm256_sub_pd(zero, _mm256_mul_pd(grad[0], s)),
                _mm256_sub_pd(zero, _mm256_mul_pd(grad[1], s)),
                _mm256_sub_pd(zero, _mm256_mul_pd(grad[2], s)),
            ];
            // out.energy_rate += 0.5 m_w pterm (v_wall . grad) (into a zero Rates).
            let e = _mm256_add_pd(
                zero,
                _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(half, m_w), pterm), vdg),
            );
            if MU {
                // laminar_acceleration(m_w, mu, mu, rho_i, rho_w, d . grad, r2, eta2, v_ghost):
                // v_ghost (m_w (mu + mu) / (rho_i rho_w) rdg / (r2 + eta2)).
                let rdg = dot(d, grad);
                let c = _mm256_div_pd(
                    _mm256_mul_pd(
                        _mm256_div_pd(_mm256_mul_pd(m_w, mu_sum), _mm256_mul_pd(rho_i, rho_w)),
                        rdg,
                    ),
                    r2e,
                );
                for a in 0..3 {
                    acc[a] = _mm256_add_pd(acc[a], _mm256_mul_pd(v_ghost[a], c));
                }
            }
            // Lane by lane in pair order: out += the pair's rates; a share where the pair's
            // acceleration is not zero (`!=`: true also for NaN, as NEQ_UQ).
            // Dry pairs: `wall_pair` returns a zero `Rates` (+0 rates, added as below, and no
            // share: its acceleration is zero).
            for a in acc.iter_mut() {
                *a = sel(wet, *a, zero);
            }
            let (dr, e) = (sel(wet, dr, zero), sel(wet, e, zero));
            let rows = transpose([acc[0], acc[1], acc[2], dr]);
            let e = lanes(e);
            let nz = _mm256_or_pd(
                _mm256_or_pd(
                    _mm256_cmp_pd::<_CMP_NEQ_UQ>(acc[0], zero),
                    _mm256_cmp_pd::<_CMP_NEQ_UQ>(acc[1], zero),
                ),
                _mm256_cmp_pd::<_CMP_NEQ_UQ>(acc[2], zero),
            );
            let nz = _mm256_movemask_pd(nz);
            let fx = lanes(_mm256_mul_pd(acc[0], m_i));
            let fy = lanes(_mm256_mul_pd(acc[1], m_i));
            let fz = lanes(_mm256_mul_pd(acc[2], m_i));
            for l in 0..active {
                own = _mm256_add_pd(own, rows[l]);
                out.energy_rate += e[l];
                if nz & (1 << l) != 0 {
                    shares.push(WallShare {
                        force: DVec3::new(fx[l], fy[l], fz[l]),
                        set,
                        particle: cand.index[o + l],
                    });
                }
            }
        }
        let own = lanes(own);
        out.acceleration = DVec3::new(own[0], own[1], own[2]);
        out.density_rate = own[3];
        (groups * LANES).min(n)
    }
}

#[cfg(test)]
mod tests {
    use super::{WallPairSimd, grow, scalar_pairs};
    use crate::fluid_pair_simd::tests::{lcg, phase};
    use crate::fluid_pair_simd::{Avx2, Candidates};
    use crate::fluid_rates::Rates;
    use crate::pair_once::{PairOnceScratch, PassOutput, WallShare, evaluate_paths};
    use crate::*;
    use glam::DVec3;

    /// A jittered block with random velocities and densities in a closed tank of `model`
    /// walls (several 256-slot chunks), with a thin two-faced plate through the block when
    /// `plate` (occluders), evaluated once; then the walls get random velocities and ghost
    /// velocities, so that both relative velocities of the wall pair are exercised.
    fn scene(
        model: WallModel,
        mu: f64,
        alpha: f64,
        plate: bool,
    ) -> (SphSolver, Fluid, Vec<WallSet>) {
        let dx = 0.02;
        let tank = DVec3::new(0.24, 0.2, 0.2);
        let domain = Domain {
            min: DVec3::splat(-0.1),
            max: tank + 0.1,
            periodic: [false; 3],
        };
        let mut s = SphSettings::new(dx, phase(mu, alpha), domain);
        s.diffusion = DensityDiffusion::Fourtakas { delta: 0.1 };
        let mut solver = SphSolver::new(s).unwrap();
        let mut walls =
            vec![WallSet::box_tank(DVec3::ZERO, tank, dx, 3, false, [false; 3], model).unwrap()];
        if plate {
            // Two faces 0.01 m apart (thinner than the support), normals +z and -z, over the
            // block's far end (the particles at small x see no occluder).
            let (x0, x1, z0, z1) = (0.17, 0.23, 0.045, 0.055);
            let v = [
                DVec3::new(x0, 0.0, z1),
                DVec3::new(x1, 0.0, z1),
                DVec3::new(x1, 0.2, z1),
                DVec3::new(x0, 0.2, z1),
                DVec3::new(x0, 0.0, z0),
                DVec3::new(x1, 0.0, z0),
                DVec3::new(x1, 0.2, z0),
                DVec3::new(x0, 0.2, z0),
            ];
            let t = [[0, 1, 2], [0, 2, 3], [4, 6, 5], [4, 7, 6]];
            walls.push(WallSet::from_triangles(&v, &t, dx, 1, model).unwrap());
        }
        let mut fluid = Fluid::new();
        let mut rnd = lcg(23);
        for k in 0..5 {
            for j in 0..10 {
                for i in 0..12 {
                    let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx
                        + DVec3::new(rnd(), rnd(), rnd()) * 0.1 * dx;
                    let rho = 1000.0 * (1.0 + 0.01 * rnd());
                    let vel = DVec3::new(rnd(), rnd(), rnd()) * 0.5;
                    fluid.push(x, vel, rho, rho * dx * dx * dx, 0);
                }
            }
        }
        solver.evaluate(&mut fluid, &mut walls).unwrap();
        for w in walls.iter_mut() {
            for v in w.velocity.iter_mut().chain(w.ghost_velocity.iter_mut()) {
                *v = DVec3::new(rnd(), rnd(), rnd()) * 0.3;
            }
        }
        (solver, fluid, walls)
    }

    /// The bits of every rate of `r` (and its pair count).
    fn rate_bits(r: &Rates) -> [u64; 6] {
        [
            r.acceleration.x.to_bits(),
            r.acceleration.y.to_bits(),
            r.acceleration.z.to_bits(),
            r.density_rate.to_bits(),
            r.energy_rate.to_bits(),
            u64::from(r.neighbours),
        ]
    }

    /// The bits of `v`'s components.
    fn vec_bits(v: DVec3) -> [u64; 3] {
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    }

    /// Asserts that two passes gave the same bits in every rate and wall force.
    fn same_output(a: &PassOutput, b: &PassOutput, what: &str) {
        assert_eq!(a.rates.len(), b.rates.len());
        for (k, (x, y)) in a.rates.iter().zip(&b.rates).enumerate() {
            assert_eq!(rate_bits(x), rate_bits(y), "{what}: particle {k}");
        }
        assert_eq!(a.wall_forces.len(), b.wall_forces.len());
        for (s, (x, y)) in a.wall_forces.iter().zip(&b.wall_forces).enumerate() {
            let x: Vec<_> = x.iter().map(|v| vec_bits(*v)).collect();
            let y: Vec<_> = y.iter().map(|v| vec_bits(*v)).collect();
            assert_eq!(x, y, "{what}: wall forces of set {s}");
        }
    }

    /// The wall path of this machine: AVX2 where detected, else the candidate list with the
    /// scalar `wall_pair` (still a different loop from the grid walk).
    fn wall_path(ctx: &crate::fluid_rates::PairContext) -> WallPairSimd {
        let plan = WallPairSimd::plan(ctx);
        assert_eq!(plan.is_some(), Avx2::detect().is_some(), "served");
        plan.or_else(|| WallPairSimd::for_settings(ctx)).unwrap()
    }

    #[test]
    fn wall_pairs_are_bit_identical_to_the_scalar_loop() {
        // Reference: the scalar grid loop of `ChunkOut::fill` (`wall_pair` per pair). Every
        // rate and every wall force must keep its bits, both slips, with and without laminar
        // and artificial viscosity.
        for slip in [Slip::NoSlip, Slip::FreeSlip] {
            for (mu, alpha) in [(0.0, 0.05), (1e-3, 0.05), (1e-3, 0.0), (0.0, 0.0)] {
                let what = format!("{slip:?} mu {mu} alpha {alpha}");
                let (solver, fluid, walls) = scene(WallModel::Adami { slip }, mu, alpha, false);
                let ctx = solver.context(&fluid, &walls);
                let simd = wall_path(&ctx);
                let mut scratch = PairOnceScratch::default();
                let scalar = evaluate_paths(&ctx, &mut scratch, None, None);
                // The same scratch again: buffers reused between passes.
                let _ = evaluate_paths(&ctx, &mut scratch, None, Some(&simd));
                let vector = evaluate_paths(&ctx, &mut scratch, None, Some(&simd));
                let wet = scalar.wall_forces[0]
                    .iter()
                    .filter(|f| **f != DVec3::ZERO)
                    .count();
                assert!(wet > 100, "{what}: wet wall particles {wet}");
                same_output(&scalar, &vector, &what);
            }
        }
    }

    #[test]
    fn kernel_matches_the_scalar_loop_at_the_support_edge() {
        // Hand-made wet candidates of one fluid particle: distances from 1e-6 h to just above
        // 2h (the kernel's `q >= 2` cut on both sides, where rounding decides), random
        // directions (approaching and receding ghost velocities), and counts that leave every
        // tail length 0-3 to the scalar loop.
        for (slip, mu) in [
            (Slip::NoSlip, 1e-3),
            (Slip::FreeSlip, 1e-3),
            (Slip::NoSlip, 0.0),
        ] {
            let (solver, fluid, walls) = scene(WallModel::Adami { slip }, mu, 0.05, false);
            let ctx = solver.context(&fluid, &walls);
            let simd = wall_path(&ctx);
            let (wall, grid) = (&walls[0], &ctx.wall_grids[0]);
            let h = ctx.kernel.h;
            let i = 5;
            let mut rnd = lcg(9);
            let (mut approaching, mut receding, mut cut, mut dry) = (0, 0, 0, 0);
            for count in [0usize, 1, 2, 3, 4, 5, 7, 8, 29, 64] {
                let mut cand = Candidates::default();
                let mut c = 0;
                while cand.len() < count {
                    c += 1;
                    let slot = (c * 131) % wall.len();
                    let w = grid.cell_order()[slot] as usize;
                    let dir = DVec3::new(rnd(), rnd(), rnd()).normalize();
                    let r = match c % 4 {
                        0 => 2.0 * h * (1.0 - (c % 9) as f64 * f64::EPSILON),
                        1 => 2.0 * h * (1.0 + f64::EPSILON),
                        2 => 1e-6 * h,
                        _ => 2.0 * h * (rnd() + 0.5),
                    };
                    let d = dir * r;
                    if d.dot(wall.normal[w]) - wall.depth[w] <= 0.0 {
                        // Dry: zero rates in both paths (one in three kept).
                        if c % 3 != 0 {
                            continue;
                        }
                        dry += 1;
                    }
                    if r / h >= 2.0 {
                        cut += 1;
                    }
                    if (fluid.velocity[i] - wall.ghost_velocity[w]).dot(d) < 0.0 {
                        approaching += 1;
                    } else {
                        receding += 1;
                    }
                    cand.push(slot, w, d, d.length_squared());
                }
                // Odd counts: the storage behind the list for the masked last group.
                if count % 2 == 1 {
                    let n = cand.len();
                    grow(&mut cand, n);
                }
                let run = |vector: bool| {
                    let mut out = Rates::default();
                    let mut shares: Vec<WallShare> = Vec::new();
                    if vector {
                        simd.wall_pairs(&ctx, i, 0, wall, slip, &cand, &mut out, &mut shares);
                    } else {
                        scalar_pairs(&ctx, i, 0, wall, &cand, 0, &mut out, &mut shares);
                    }
                    let s: Vec<_> = shares
                        .iter()
                        .map(|s| (vec_bits(s.force), s.set, s.particle))
                        .collect();
                    (rate_bits(&out), s)
                };
                let (o1, s1) = run(false);
                let (o2, s2) = run(true);
                assert_eq!(o1, o2, "{slip:?} mu {mu}: own side, {count} pairs");
                assert_eq!(s1, s2, "{slip:?} mu {mu}: shares, {count} pairs");
            }
            assert!(
                approaching > 10 && receding > 10 && cut > 5 && dry > 5,
                "{approaching} {receding} {cut} {dry}"
            );
        }
    }

    #[test]
    fn monaghan_kajtar_walls_and_occluded_particles_keep_the_scalar_path() {
        // Monaghan-Kajtar sets are never served; fluid particles with occluders (a thin
        // plate) take the scalar loop for every set; the rest is served and the pass keeps
        // its bits.
        let mk = WallModel::MonaghanKajtar { strength: 10.0 };
        let adami = WallModel::Adami { slip: Slip::NoSlip };
        for (model, plate) in [(mk, false), (mk, true), (adami, true)] {
            let what = format!("{model:?} plate {plate}");
            let (solver, fluid, walls) = scene(model, 1e-3, 0.05, plate);
            let ctx = solver.context(&fluid, &walls);
            let flagged = (0..fluid.len())
                .filter(|&i| ctx.occlusion.flagged(i))
                .count();
            assert_eq!(flagged > 0, plate, "{what}: flagged {flagged}");
            assert!(flagged < fluid.len(), "{what}: flagged {flagged}");
            let mut served_pairs = 0;
            for i in 0..fluid.len() {
                for wall in &walls {
                    let served = WallPairSimd::serves(&ctx, wall, i).is_some();
                    let want = model == adami && !ctx.occlusion.flagged(i);
                    assert_eq!(served, want, "{what}: particle {i}");
                    served_pairs += usize::from(served);
                }
            }
            assert_eq!(served_pairs > 0, model == adami, "{what}");
            let simd = wall_path(&ctx);
            let scalar = evaluate_paths(&ctx, &mut PairOnceScratch::default(), None, None);
            let vector = evaluate_paths(&ctx, &mut PairOnceScratch::default(), None, Some(&simd));
            same_output(&scalar, &vector, &what);
        }
    }

    #[test]
    fn stepped_run_keeps_the_bits_with_the_verlet_lists() {
        // After a few steps the wall set's Verlet lists are in use (`wall_lists.rs`); the
        // served pairs take their candidates from them, and the pass must equal the scalar
        // loop (which reads the same lists) bit for bit, with fresh and with reused scratch.
        let model = WallModel::Adami { slip: Slip::NoSlip };
        let (mut solver, mut fluid, mut walls) = scene(model, 1e-3, 0.05, false);
        for _ in 0..4 {
            solver
                .step_adaptive(&mut fluid, &mut walls, None, 1e-3)
                .unwrap();
        }
        let ctx = solver.context(&fluid, &walls);
        let support = ctx.kernel.support();
        let listed = (0..fluid.len())
            .filter(|&i| {
                let (grid, x) = (&ctx.wall_grids[0], fluid.position[i]);
                ctx.wall_lists
                    .covering(0, i, fluid.id[i], grid, x, support)
                    .is_some()
            })
            .count();
        assert!(listed > fluid.len() / 2, "listed {listed}");
        let simd = wall_path(&ctx);
        let mut scratch = PairOnceScratch::default();
        let scalar = evaluate_paths(&ctx, &mut scratch, None, None);
        for what in ["fresh", "reused"] {
            let vector = evaluate_paths(&ctx, &mut scratch, None, Some(&simd));
            same_output(&scalar, &vector, what);
        }
    }

    #[test]
    fn periodic_channel_keeps_the_bits() {
        // A channel periodic along x (walls on the other four faces): the wall grid wraps, so
        // the candidates come from the grid walk with its shifted query points; two passes,
        // then the fluid moves (particles across the periodic boundary) and the pass must
        // still equal the scalar loop bit for bit.
        let dx = 0.02;
        let tank = DVec3::new(0.24, 0.2, 0.2);
        let domain = Domain {
            min: DVec3::new(0.0, -0.1, -0.1),
            max: DVec3::new(tank.x, tank.y + 0.1, tank.z + 0.1),
            periodic: [true, false, false],
        };
        let mut settings = SphSettings::new(dx, phase(1e-3, 0.05), domain);
        settings.diffusion = DensityDiffusion::Fourtakas { delta: 0.1 };
        let mut solver = SphSolver::new(settings).unwrap();
        let model = WallModel::Adami { slip: Slip::NoSlip };
        let periodic = [true, false, false];
        let mut walls =
            vec![WallSet::box_tank(DVec3::ZERO, tank, dx, 3, false, periodic, model).unwrap()];
        let mut fluid = Fluid::new();
        let mut rnd = lcg(53);
        for k in 0..5 {
            for j in 0..10 {
                for i in 0..12 {
                    let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx
                        + DVec3::new(rnd(), rnd(), rnd()) * 0.1 * dx;
                    let rho = 1000.0 * (1.0 + 0.01 * rnd());
                    let vel = DVec3::new(rnd(), rnd(), rnd()) * 0.5;
                    fluid.push(x, vel, rho, rho * dx * dx * dx, 0);
                }
            }
        }
        solver.evaluate(&mut fluid, &mut walls).unwrap();
        let mut scratch = PairOnceScratch::default();
        {
            let ctx = solver.context(&fluid, &walls);
            let simd = wall_path(&ctx);
            for _ in 0..2 {
                let _ = evaluate_paths(&ctx, &mut scratch, None, Some(&simd));
            }
            assert!(ctx.wall_grids[0].is_periodic(), "the wall grid wraps");
        }
        let skin = 0.1 * solver.smoothing_length() * 2.0;
        for x in fluid.position.iter_mut() {
            *x += DVec3::new(rnd(), rnd(), rnd()).normalize_or_zero() * (rnd() + 0.5) * 1.5 * skin;
            // Back into the periodic box along x.
            x.x = x.x.rem_euclid(tank.x);
        }
        solver.evaluate(&mut fluid, &mut walls).unwrap();
        let ctx = solver.context(&fluid, &walls);
        let simd = wall_path(&ctx);
        let scalar = evaluate_paths(&ctx, &mut PairOnceScratch::default(), None, None);
        let vector = evaluate_paths(&ctx, &mut scratch, None, Some(&simd));
        let wet = scalar.wall_forces[0]
            .iter()
            .filter(|f| **f != DVec3::ZERO)
            .count();
        assert!(wet > 100, "wet wall particles {wet}");
        same_output(&scalar, &vector, "periodic channel");
    }
}
