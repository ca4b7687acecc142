//! The fast pair pass (`hertz_mindlin_pass`) four pairs at a time with AVX2 intrinsics, for
//! chunks whose grains share one material (`FastLaw::uniform_pair`) on x86-64 CPUs that report
//! AVX2 at run time (`FastLaw::simd`); every other case keeps the one-pair loop.
//!
//! Bit-identical to `hertz_mindlin_chunk`: each lane performs the same IEEE additions,
//! multiplications, divisions and square roots in the same order (no fused multiply-add is
//! formed), every branch of the one-pair loop becomes a blend of the values both arms compute,
//! pairs apart go through the same scalar `eval_apart`, and the chunk's reductions (smallest
//! limit measure with the first on ties, smallest Rayleigh time, impact list) run lane by lane
//! in pair order. Only the speed differs (tested bit for bit against the one-pair loop and the
//! generic pass).
//!
//! The grains' values are fetched with hardware gathers straight from the `DVec3` arrays
//! (index 3 i, `DVec3` being three `f64` in a `repr(C)` struct). The gathers take raw pointers,
//! which is why this file allows `unsafe`: every index is checked against the arrays' common
//! length before the first gather of a chunk (`indices_in_bounds`), and each block says so.

#![allow(unsafe_code)]

use super::hertz_mindlin_pass::{ChunkAcc, FastLaw, LawPair};
use super::{DemSolver, PairForce, PairGrains, Q2};
use core::arch::x86_64::*;
use glam::DVec3;

// The gathers read x, y, z of grain i at f64 offsets 3 i, 3 i + 1, 3 i + 2.
const _: () = assert!(core::mem::size_of::<DVec3>() == 24);
const _: () = assert!(core::mem::offset_of!(DVec3, y) == 8);
const _: () = assert!(core::mem::offset_of!(DVec3, z) == 16);

/// Pairs per group.
const LANES: usize = 4;

/// True when every grain index `i`, `j` of the chunk's pairs is below the arrays' length `n`
/// and 3 n fits an `i32` gather index (so no gather can read outside the arrays).
fn indices_in_bounds(i: &[u32], j: &[u32], n: usize) -> bool {
    if n.saturating_mul(3) >= i32::MAX as usize {
        return false;
    }
    let max = i.iter().chain(j).fold(0u32, |m, &k| m.max(k));
    i.is_empty() || (max as usize) < n
}

/// Four lanes' x, y and z of a `DVec3` array at grain indices `idx3` (3 i per lane).
///
/// # Safety
/// `base` must point to an array of `DVec3` in which every lane's grain index is in bounds.
#[target_feature(enable = "avx,avx2")]
unsafe fn gather3(base: *const DVec3, idx3: __m128i) -> [__m256d; 3] {
    let p = base as *const f64;
    // SAFETY: the caller guarantees the indices are in bounds; y and z sit 1 and 2 f64 after x.
    unsafe {
        [
            _mm256_i32gather_pd::<8>(p, idx3),
            _mm256_i32gather_pd::<8>(p.add(1), idx3),
            _mm256_i32gather_pd::<8>(p.add(2), idx3),
        ]
    }
}

/// `mask ? t : f` per lane (the mask lanes all ones or all zeros).
#[inline]
#[target_feature(enable = "avx,avx2")]
fn sel(mask: __m256d, t: __m256d, f: __m256d) -> __m256d {
    _mm256_blendv_pd(f, t, mask)
}

/// `a . b` per lane as the one-pair loop writes it: `(a0 b0 + a1 b1) + a2 b2`.
#[inline]
#[target_feature(enable = "avx,avx2")]
fn dot(a: [__m256d; 3], b: [__m256d; 3]) -> __m256d {
    _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(a[0], b[0]), _mm256_mul_pd(a[1], b[1])),
        _mm256_mul_pd(a[2], b[2]),
    )
}

/// Four lanes stored to an array.
#[inline]
#[target_feature(enable = "avx,avx2")]
fn lanes(v: __m256d) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    // SAFETY: `out` holds four f64 (unaligned store).
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
    out
}

impl DemSolver {
    /// `hertz_mindlin_chunk` for grains of one material (its constants `c`), four pairs at a time with AVX2 (the tail of
    /// fewer than four pairs through the one-pair loop). Call only when the CPU has AVX2
    /// (`LaneMode::detect`).
    #[target_feature(enable = "avx,avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn hertz_mindlin_simd<const ROT: bool, const VISCO: bool>(
        &self,
        g: &PairGrains,
        law: &FastLaw,
        c: LawPair,
        lo: usize,
        xc: &mut [DVec3],
        fc: &mut [PairForce],
        ac: &mut [bool],
        dt: f64,
        x10: f64,
    ) -> ChunkAcc {
        let len = xc.len();
        let hi = lo + len;
        let p = &self.pairs;
        let n = g.position.len();
        let (pi_, pj_) = (&p.i[lo..hi], &p.j[lo..hi]);
        if !indices_in_bounds(pi_, pj_, n) || (ROT && g.omega.is_none_or(|w| w.len() < n)) {
            // The one-pair loop reports a bad index as it always has.
            return self.hertz_mindlin_chunk::<ROT, VISCO>(g, law, lo, xc, fc, ac, dt, x10);
        }
        let (was_, local_, old_) = (&p.active[lo..hi], &p.local[lo..hi], &p.state.xi[lo..hi]);
        let (fc, ac) = (&mut fc[..len], &mut ac[..len]);
        let omega = if ROT { g.omega.unwrap_or(&[]) } else { &[] };
        let ray_one = self.rayleigh_one();
        let splat = |x: f64| _mm256_set1_pd(x);
        let (zero, one) = (splat(0.0), splat(1.0));
        let sign = splat(-0.0);
        let neg = |v: __m256d| _mm256_xor_pd(v, sign);
        let (vdt, valpha, vfric) = (splat(dt), splat(law.alpha), splat(law.friction));
        let (kc, kc_04, g8, shear_root, e_star) = (
            splat(c.kc),
            splat(c.kc_04),
            splat(c.g8),
            splat(c.shear_root),
            splat(c.e_star),
        );
        let (q_none_num, q_none_den) = (splat(Q2::NONE.num), splat(Q2::NONE.den));
        let mut acc: ChunkAcc = (Q2::NONE, f64::INFINITY, 0, Vec::new(), false);
        let groups = len / LANES;
        let (pos, vel) = (g.position.as_ptr(), g.velocity.as_ptr());
        for q in 0..groups {
            let o = q * LANES;
            // SAFETY: o + 3 < len, so four u32 of each index array are readable.
            let (ii, jj) = unsafe {
                (
                    _mm_loadu_si128(pi_.as_ptr().add(o) as *const __m128i),
                    _mm_loadu_si128(pj_.as_ptr().add(o) as *const __m128i),
                )
            };
            let (i3, j3) = (
                _mm_add_epi32(_mm_slli_epi32::<1>(ii), ii),
                _mm_add_epi32(_mm_slli_epi32::<1>(jj), jj),
            );
            // SAFETY: every index of the chunk is below n (checked above), the arrays of `g`
            // have length n (`PairGrains::new`), and 3 n fits an i32.
            let (xi, xj, vi, vj, ri, rj, mi, mj) = unsafe {
                (
                    gather3(pos, i3),
                    gather3(pos, j3),
                    gather3(vel, i3),
                    gather3(vel, j3),
                    _mm256_i32gather_pd::<8>(g.radius.as_ptr(), ii),
                    _mm256_i32gather_pd::<8>(g.radius.as_ptr(), jj),
                    _mm256_i32gather_pd::<8>(g.mass.as_ptr(), ii),
                    _mm256_i32gather_pd::<8>(g.mass.as_ptr(), jj),
                )
            };
            let dx = _mm256_sub_pd(xi[0], xj[0]);
            let dy = _mm256_sub_pd(xi[1], xj[1]);
            let dz = _mm256_sub_pd(xi[2], xj[2]);
            let sum = _mm256_add_pd(ri, rj);
            let dist2 = dot([dx, dy, dz], [dx, dy, dz]);
            // Apart where dist2 >= sum^2 (NaN counts as touching, as in the one-pair loop).
            let apart_mask = _mm256_cmp_pd::<_CMP_GE_OQ>(dist2, _mm256_mul_pd(sum, sum));
            let apart = lanes(apart_mask);
            let touching = apart.iter().any(|a| a.to_bits() == 0);
            let dist = _mm256_sqrt_pd(dist2);
            let dvx = _mm256_sub_pd(vi[0], vj[0]);
            let dvy = _mm256_sub_pd(vi[1], vj[1]);
            let dvz = _mm256_sub_pd(vi[2], vj[2]);
            let dvd = dot([dvx, dvy, dvz], [dx, dy, dz]);
            // One division by the distance serves both kinds of lane: 1 / dist for a touching
            // pair's normal, -(dv . d) / dist (the approach speed) for a pair apart.
            let quot = _mm256_div_pd(sel(apart_mask, neg(dvd), one), dist);
            // Pairs apart that cannot touch within the step: `eval_apart`'s two early exits
            // (receding, or the gap wider than the approach over dt), operation for operation
            // (a NaN takes neither exit, as there); those lanes need no scalar evaluation.
            let free = {
                let receding = _mm256_cmp_pd::<_CMP_GE_OQ>(dvd, zero);
                let wide =
                    _mm256_cmp_pd::<_CMP_GT_OQ>(_mm256_sub_pd(dist, sum), _mm256_mul_pd(quot, vdt));
                lanes(_mm256_or_pd(receding, wide))
            };
            let mut out = None;
            if touching {
                let inv = quot;
                let posd = _mm256_cmp_pd::<_CMP_GT_OQ>(dist, zero);
                let nx = sel(posd, _mm256_mul_pd(dx, inv), zero);
                let ny = sel(posd, _mm256_mul_pd(dy, inv), zero);
                let nz = sel(posd, _mm256_mul_pd(dz, inv), one);
                let (mut rx, mut ry, mut rz) = (dvx, dvy, dvz);
                if ROT {
                    // SAFETY: as above; `omega` has length >= n (checked above).
                    let (wi, wj) =
                        unsafe { (gather3(omega.as_ptr(), i3), gather3(omega.as_ptr(), j3)) };
                    let ax = _mm256_add_pd(_mm256_mul_pd(ri, wi[0]), _mm256_mul_pd(rj, wj[0]));
                    let ay = _mm256_add_pd(_mm256_mul_pd(ri, wi[1]), _mm256_mul_pd(rj, wj[1]));
                    let az = _mm256_add_pd(_mm256_mul_pd(ri, wi[2]), _mm256_mul_pd(rj, wj[2]));
                    rx = _mm256_sub_pd(
                        rx,
                        _mm256_sub_pd(_mm256_mul_pd(ay, nz), _mm256_mul_pd(ny, az)),
                    );
                    ry = _mm256_sub_pd(
                        ry,
                        _mm256_sub_pd(_mm256_mul_pd(az, nx), _mm256_mul_pd(nz, ax)),
                    );
                    rz = _mm256_sub_pd(
                        rz,
                        _mm256_sub_pd(_mm256_mul_pd(ax, ny), _mm256_mul_pd(nx, ay)),
                    );
                }
                let msum = _mm256_add_pd(mi, mj);
                let inv2 = _mm256_div_pd(one, _mm256_mul_pd(sum, msum));
                let r_star = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(ri, rj), msum), inv2);
                let m_star = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(mi, mj), sum), inv2);
                let d = _mm256_sub_pd(sum, dist);
                let vn = dot([rx, ry, rz], [nx, ny, nz]);
                let s = _mm256_sqrt_pd(_mm256_mul_pd(r_star, d));
                let elastic = _mm256_mul_pd(_mm256_mul_pd(kc, s), d);
                let eta_n = if VISCO {
                    _mm256_mul_pd(
                        valpha,
                        _mm256_sqrt_pd(_mm256_mul_pd(_mm256_mul_pd(m_star, kc), s)),
                    )
                } else {
                    zero
                };
                let fn_raw = if VISCO {
                    _mm256_add_pd(elastic, _mm256_mul_pd(eta_n, neg(vn)))
                } else {
                    elastic
                };
                // f64::max(x, 0.0): 0 for NaN; maxpd returns its second operand when unordered
                // or equal (the sum is never -0.0 here, see `hertz_mindlin_chunk`).
                let fn_total = _mm256_max_pd(fn_raw, zero);
                let vtx = _mm256_sub_pd(rx, _mm256_mul_pd(vn, nx));
                let vty = _mm256_sub_pd(ry, _mm256_mul_pd(vn, ny));
                let vtz = _mm256_sub_pd(rz, _mm256_mul_pd(vn, nz));
                // The old spring (zero for new pairs), rotated into the tangent plane at its
                // length, then stretched by the tangential motion.
                let w = |k: usize| -> f64 { if was_[o + k] { 1.0 } else { 0.0 } };
                let was = _mm256_cmp_pd::<_CMP_NEQ_OQ>(_mm256_set_pd(w(3), w(2), w(1), w(0)), zero);
                let old = [&old_[o], &old_[o + 1], &old_[o + 2], &old_[o + 3]];
                let ox = sel(
                    was,
                    _mm256_set_pd(old[3].x, old[2].x, old[1].x, old[0].x),
                    zero,
                );
                let oy = sel(
                    was,
                    _mm256_set_pd(old[3].y, old[2].y, old[1].y, old[0].y),
                    zero,
                );
                let oz = sel(
                    was,
                    _mm256_set_pd(old[3].z, old[2].z, old[1].z, old[0].z),
                    zero,
                );
                let xn = dot([ox, oy, oz], [nx, ny, nz]);
                let old2 = dot([ox, oy, oz], [ox, oy, oz]);
                let px = _mm256_sub_pd(ox, _mm256_mul_pd(xn, nx));
                let py = _mm256_sub_pd(oy, _mm256_mul_pd(xn, ny));
                let pz = _mm256_sub_pd(oz, _mm256_mul_pd(xn, nz));
                let new2 = dot([px, py, pz], [px, py, pz]);
                let f = _mm256_sqrt_pd(_mm256_div_pd(old2, new2));
                let turn = _mm256_cmp_pd::<_CMP_NEQ_UQ>(xn, zero);
                let scale = _mm256_and_pd(turn, _mm256_cmp_pd::<_CMP_GT_OQ>(new2, zero));
                let xx = sel(scale, _mm256_mul_pd(px, f), sel(turn, px, ox));
                let xy = sel(scale, _mm256_mul_pd(py, f), sel(turn, py, oy));
                let xz = sel(scale, _mm256_mul_pd(pz, f), sel(turn, pz, oz));
                let xx = _mm256_add_pd(xx, _mm256_mul_pd(vtx, vdt));
                let xy = _mm256_add_pd(xy, _mm256_mul_pd(vty, vdt));
                let xz = _mm256_add_pd(xz, _mm256_mul_pd(vtz, vdt));
                let kt = _mm256_mul_pd(g8, s);
                let eta = _mm256_mul_pd(eta_n, shear_root);
                let mkt = neg(kt);
                let fx = _mm256_sub_pd(_mm256_mul_pd(mkt, xx), _mm256_mul_pd(eta, vtx));
                let fy = _mm256_sub_pd(_mm256_mul_pd(mkt, xy), _mm256_mul_pd(eta, vty));
                let fz = _mm256_sub_pd(_mm256_mul_pd(mkt, xz), _mm256_mul_pd(eta, vtz));
                let limit = _mm256_mul_pd(vfric, fn_total);
                let mag2 = dot([fx, fy, fz], [fx, fy, fz]);
                let cap = _mm256_cmp_pd::<_CMP_GT_OQ>(mag2, _mm256_mul_pd(limit, limit));
                let (mut fx, mut fy, mut fz) = (fx, fy, fz);
                let (mut xx, mut xy, mut xz) = (xx, xy, xz);
                if _mm256_movemask_pd(cap) != 0 {
                    let mag = _mm256_sqrt_pd(mag2);
                    let sc = _mm256_div_pd(limit, mag);
                    let live = _mm256_cmp_pd::<_CMP_GT_OQ>(mag, zero);
                    let cx = sel(live, _mm256_mul_pd(fx, sc), zero);
                    let cy = sel(live, _mm256_mul_pd(fy, sc), zero);
                    let cz = sel(live, _mm256_mul_pd(fz, sc), zero);
                    // The spring keeps the part of the capped force the damper does not carry.
                    let stiff = _mm256_cmp_pd::<_CMP_GT_OQ>(kt, zero);
                    let back = |cf: __m256d, vt: __m256d| {
                        sel(
                            stiff,
                            _mm256_div_pd(neg(_mm256_add_pd(cf, _mm256_mul_pd(eta, vt))), kt),
                            zero,
                        )
                    };
                    let (sx, sy, sz) = (back(cx, vtx), back(cy, vty), back(cz, vtz));
                    fx = sel(cap, cx, fx);
                    fy = sel(cap, cy, fy);
                    fz = sel(cap, cz, fz);
                    xx = sel(cap, sx, xx);
                    xy = sel(cap, sy, xy);
                    xz = sel(cap, sz, xz);
                }
                let f_x = _mm256_add_pd(_mm256_mul_pd(fn_total, nx), fx);
                let f_y = _mm256_add_pd(_mm256_mul_pd(fn_total, ny), fy);
                let f_z = _mm256_add_pd(_mm256_mul_pd(fn_total, nz), fz);
                let nxf = if ROT {
                    [
                        _mm256_sub_pd(_mm256_mul_pd(ny, fz), _mm256_mul_pd(fy, nz)),
                        _mm256_sub_pd(_mm256_mul_pd(nz, fx), _mm256_mul_pd(fz, nx)),
                        _mm256_sub_pd(_mm256_mul_pd(nx, fy), _mm256_mul_pd(fx, ny)),
                    ]
                } else {
                    [zero; 3]
                };
                // Step limit from the normal speed and the Hertz energy (`Q2::new`).
                let hertz_energy = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(kc_04, s), d), d);
                let vn2 = dot([dvx, dvy, dvz], [nx, ny, nz]);
                let mv2 = _mm256_add_pd(
                    _mm256_mul_pd(_mm256_mul_pd(m_star, vn2), vn2),
                    _mm256_mul_pd(splat(2.0), hertz_energy),
                );
                let some = _mm256_cmp_pd::<_CMP_GT_OQ>(mv2, zero);
                let qa = _mm256_mul_pd(m_star, m_star);
                let qb = _mm256_mul_pd(_mm256_mul_pd(r_star, e_star), e_star);
                let q_num = sel(
                    some,
                    _mm256_mul_pd(_mm256_mul_pd(qa, qa), m_star),
                    q_none_num,
                );
                let q_den = sel(some, _mm256_mul_pd(_mm256_mul_pd(qb, qb), mv2), q_none_den);
                out = Some((
                    [lanes(xx), lanes(xy), lanes(xz)],
                    [lanes(f_x), lanes(f_y), lanes(f_z)],
                    [lanes(nxf[0]), lanes(nxf[1]), lanes(nxf[2])],
                    lanes(q_num),
                    lanes(q_den),
                ));
            }
            // Lane by lane in pair order: outputs, the scalar pairs apart, the reductions.
            let (ri_, rj_) = (lanes(ri), lanes(rj));
            for l in 0..LANES {
                let k = o + l;
                acc.4 |= local_[k];
                let (i, j) = (pi_[k] as usize, pj_[k] as usize);
                match &out {
                    Some((x, f, t, qn, qd)) if apart[l].to_bits() == 0 => {
                        ac[k] = true;
                        xc[k] = DVec3::new(x[0][l], x[1][l], x[2][l]);
                        fc[k] = PairForce {
                            f: DVec3::new(f[0][l], f[1][l], f[2][l]),
                            nxf: if ROT {
                                DVec3::new(t[0][l], t[1][l], t[2][l])
                            } else {
                                DVec3::ZERO
                            },
                        };
                        let q = Q2 {
                            num: qn[l],
                            den: qd[l],
                        };
                        let (ri, rj) = (ri_[l], rj_[l]);
                        let tr = match ray_one {
                            Some(c) => c * if ri < rj { ri } else { rj },
                            None => self.rayleigh_pair(g, i, j),
                        };
                        let local_was = was_[k] && local_[k];
                        self.reduce_touching(&mut acc, q, tr, local_was, (lo + k) as u32, dt, x10);
                    }
                    // `eval_apart` would return `PairOutcome::FREE`, which leaves every
                    // reduction as it is (no limit, an infinite Rayleigh time, no impact).
                    _ if free[l].to_bits() != 0 => {
                        ac[k] = false;
                        fc[k] = PairForce::default();
                    }
                    _ => {
                        ac[k] = false;
                        fc[k] = PairForce::default();
                        let (pi, pj) = (g.position[i], g.position[j]);
                        let dv = DVec3::new(pi.x - pj.x, pi.y - pj.y, pi.z - pj.z);
                        let dist2 = dv.x * dv.x + dv.y * dv.y + dv.z * dv.z;
                        let r = self.eval_apart(g, i, j, dv, dist2, dt, x10);
                        acc.0 = acc.0.min(r.q);
                        acc.1 = acc.1.min(r.tr);
                        if r.impact {
                            acc.3.push((lo + k) as u32);
                        }
                    }
                }
            }
        }
        // The tail through the one-pair loop, merged in pair order.
        let t0 = groups * LANES;
        if t0 < len {
            let tail = self.hertz_mindlin_chunk::<ROT, VISCO>(
                g,
                law,
                lo + t0,
                &mut xc[t0..],
                &mut fc[t0..],
                &mut ac[t0..],
                dt,
                x10,
            );
            acc.0 = acc.0.min(tail.0);
            acc.1 = acc.1.min(tail.1);
            acc.2 += tail.2;
            acc.3.extend(tail.3);
            acc.4 |= tail.4;
        }
        acc
    }
}
