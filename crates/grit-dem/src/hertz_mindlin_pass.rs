//! The pair pass for the common contact law, Hertz + Mindlin tangential spring with Coulomb
//! cap and viscoelastic (or no) damping, without rolling resistance or extra histories, written
//! on plain f64 components with the law's constants folded per material pair.
//!
//! It computes what `DemSolver::eval_pair` (with `PreparedContact::evaluate_with`) computes,
//! operation for operation in the same order, so its results are bit-identical to the generic
//! path (which still serves every other law): only the work around the arithmetic changes (no
//! per-pair test of the law's settings, no `ContactInput`/`ContactState` records, the rolling
//! and extra-history streams left out of the loop). The physics is documented in
//! `contact.rs`; the formulas here carry the same comments in short.

use super::{DemSolver, PairForce, PairGrains, Q2};
use crate::contact::{ContactModel, Damping, NormalLaw, PreparedContact};
use glam::DVec3;

/// The law's constants for one material pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LawPair {
    /// Effective modulus E* [Pa].
    pub(super) e_star: f64,
    /// 4/3 E* [Pa] (the Hertz stiffness over sqrt(R*)), as `evaluate_with` forms it.
    pub(super) kc: f64,
    /// 0.4 (4/3 E*) [Pa]: the Hertz energy 2/5 K delta^2.5 is `kc_04 s delta^2`.
    pub(super) kc_04: f64,
    /// 8 G* [Pa]: k_t = `g8` sqrt(R* delta).
    pub(super) g8: f64,
    /// sqrt(6 G*/E*) (`contact::shear_root`): eta_t = eta_n times it.
    pub(super) shear_root: f64,
}

/// The fast law: its constants, present only when the scene's contact model is the one this
/// pass implements (`FastLaw::for_model`).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FastLaw {
    /// The viscoelastic alpha (0 and unused without damping).
    pub(super) alpha: f64,
    /// True for viscoelastic damping, false for none.
    visco: bool,
    /// Coulomb friction coefficient [-].
    pub(super) friction: f64,
    /// Four pairs at a time with AVX2 (`hertz_mindlin_simd`) for chunks whose grains share one
    /// material (`uniform_pair`), where the CPU reports AVX2 (x86-64 only); the one-pair loop
    /// otherwise. Both give the same bits.
    pub(super) simd: bool,
    /// Materials.
    nm: usize,
    /// Per material pair (a, b) at `a * nm + b`.
    pairs: Vec<LawPair>,
}

impl FastLaw {
    /// The fast law of `model` for the per-pair (E*, G*, shear root) table of `nm` materials,
    /// or `None` when the model is not Hertz with viscoelastic or no damping, a tangential
    /// spring and no rolling resistance (those go through the generic path).
    pub(super) fn for_model(
        model: &ContactModel,
        prepared: &PreparedContact,
        nm: usize,
        props: impl Iterator<Item = (f64, f64, f64)>,
    ) -> Option<FastLaw> {
        if model.normal != NormalLaw::Hertz || model.rolling.is_some() {
            return None;
        }
        let t = model.tangential?;
        let (alpha, visco) = match model.damping {
            Damping::None => (0.0, false),
            Damping::Viscoelastic { .. } => (prepared.viscoelastic_alpha()?, true),
            _ => return None,
        };
        let pairs = props
            .map(|(e_star, g_star, shear_root)| {
                let kc = 4.0 / 3.0 * e_star;
                LawPair {
                    e_star,
                    kc,
                    kc_04: 0.4 * kc,
                    g8: 8.0 * g_star,
                    shear_root,
                }
            })
            .collect();
        #[cfg(target_arch = "x86_64")]
        let simd = std::arch::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let simd = false;
        Some(FastLaw {
            alpha,
            visco,
            friction: t.friction,
            simd,
            nm,
            pairs,
        })
    }

    /// True for viscoelastic damping.
    pub(super) fn visco(&self) -> bool {
        self.visco
    }

    /// The constants when every grain of the pairs `i`, `j` (indices into `material`) has the
    /// same material: always with one material, else after a check of the pairs' grains (a
    /// scene whose grains are all of one material beside a wall material, say).
    pub(super) fn uniform_pair(&self, material: &[u16], i: &[u32], j: &[u32]) -> Option<LawPair> {
        if let [only] = self.pairs.as_slice() {
            return Some(*only);
        }
        let m = *material.get(*i.first()? as usize)?;
        let same = i
            .iter()
            .chain(j)
            .all(|&k| material.get(k as usize) == Some(&m));
        same.then(|| self.pair(m, m))
    }

    /// The constants of materials `a`, `b` (no index arithmetic with one material).
    #[inline(always)]
    fn pair(&self, a: u16, b: u16) -> LawPair {
        if let [only] = self.pairs.as_slice() {
            return *only;
        }
        self.pairs[a as usize * self.nm + b as usize]
    }
}

/// What one chunk of the pair pass reduces: the smallest step-limit measure, the smallest
/// Rayleigh time of touching pairs [s], the touching pairs, the impacts' pair indices and
/// whether any pair was flagged local.
pub(super) type ChunkAcc = (Q2, f64, usize, Vec<u32>, bool);

impl DemSolver {
    /// The pair pass over the chunk of pairs starting at pair `lo` (outputs `xc`, `fc`, `ac`
    /// of the chunk's length) with the fast law `law`; `ROT` when rotation is on (`g.omega`
    /// present), `VISCO` for viscoelastic damping. Same results, bit for bit, as `eval_pair`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn hertz_mindlin_chunk<const ROT: bool, const VISCO: bool>(
        &self,
        g: &PairGrains,
        law: &FastLaw,
        lo: usize,
        xc: &mut [DVec3],
        fc: &mut [PairForce],
        ac: &mut [bool],
        dt: f64,
        x10: f64,
    ) -> ChunkAcc {
        let hi = lo + xc.len();
        let p = &self.pairs;
        let slots = p.i[lo..hi]
            .iter()
            .zip(&p.j[lo..hi])
            .zip(&p.active[lo..hi])
            .zip(&p.local[lo..hi])
            .zip(&p.state.xi[lo..hi]);
        let (alpha, friction) = (law.alpha, law.friction);
        let omega = if ROT { g.omega.unwrap_or(&[]) } else { &[] };
        // The Rayleigh-time factor when one material gives it (else `rayleigh_pair` per pair).
        let ray_one = self.rayleigh_one();
        let mut acc: ChunkAcc = (Q2::NONE, f64::INFINITY, 0, Vec::new(), false);
        let outs = xc.iter_mut().zip(fc.iter_mut()).zip(ac.iter_mut());
        for (o, (((xi_out, pf), act), ((((&i, &j), &was), &local), old_xi))) in
            outs.zip(slots).enumerate()
        {
            // Any pair flagged local (as in the generic pass).
            acc.4 |= local;
            let (i, j) = (i as usize, j as usize);
            let (pi, pj) = (g.position[i], g.position[j]);
            let (dx, dy, dz) = (pi.x - pj.x, pi.y - pj.y, pi.z - pj.z);
            let (ri, rj) = (g.radius[i], g.radius[j]);
            let sum = ri + rj;
            let dist2 = dx * dx + dy * dy + dz * dz;
            if dist2 >= sum * sum {
                *act = false;
                *pf = PairForce::default();
                let r = self.eval_apart(g, i, j, DVec3::new(dx, dy, dz), dist2, dt, x10);
                acc.0 = acc.0.min(r.q);
                acc.1 = acc.1.min(r.tr);
                if r.impact {
                    acc.3.push((lo + o) as u32);
                }
                continue;
            }
            *act = true;
            // Unit normal towards grain i.
            let dist = dist2.sqrt();
            let (nx, ny, nz) = if dist > 0.0 {
                let inv = 1.0 / dist;
                (dx * inv, dy * inv, dz * inv)
            } else {
                coincident_normal()
            };
            let (vi, vj) = (g.velocity[i], g.velocity[j]);
            let (dvx, dvy, dvz) = (vi.x - vj.x, vi.y - vj.y, vi.z - vj.z);
            // Contact-point relative velocity: dv - (r_i w_i + r_j w_j) x n.
            let (mut rx, mut ry, mut rz) = (dvx, dvy, dvz);
            if ROT {
                let (wi, wj) = (omega[i], omega[j]);
                let ax = ri * wi.x + rj * wj.x;
                let ay = ri * wi.y + rj * wj.y;
                let az = ri * wi.z + rj * wj.z;
                rx -= ay * nz - ny * az;
                ry -= az * nx - nz * ax;
                rz -= ax * ny - nx * ay;
            }
            let c = law.pair(g.material[i], g.material[j]);
            let (mi, mj) = (g.mass[i], g.mass[j]);
            // R* and m* with one division.
            let msum = mi + mj;
            let inv = 1.0 / (sum * msum);
            let r_star = ri * rj * msum * inv;
            let m_star = mi * mj * sum * inv;
            let d = sum - dist;
            let vn = rx * nx + ry * ny + rz * nz;
            let delta_dot = -vn;
            // s = sqrt(R* delta): Hertz 4/3 E* s delta, k_t = 8 G* s, eta_n = alpha
            // sqrt(m* 4/3 E* s).
            let s = (r_star * d).sqrt();
            let elastic = c.kc * s * d;
            let eta_n = if VISCO {
                alpha * (m_star * c.kc * s).sqrt()
            } else {
                0.0
            };
            let fn_total = if VISCO {
                elastic + eta_n * delta_dot
            } else {
                elastic
            }
            .max(0.0);
            let (vtx, vty, vtz) = (rx - vn * nx, ry - vn * ny, rz - vn * nz);
            // The old spring rotated into the current tangent plane, keeping its length, then
            // stretched by the tangential motion.
            let (mut xx, mut xy, mut xz) = if was {
                (old_xi.x, old_xi.y, old_xi.z)
            } else {
                (0.0, 0.0, 0.0)
            };
            let xn = xx * nx + xy * ny + xz * nz;
            if xn != 0.0 {
                let old2 = xx * xx + xy * xy + xz * xz;
                xx -= xn * nx;
                xy -= xn * ny;
                xz -= xn * nz;
                let new2 = xx * xx + xy * xy + xz * xz;
                if new2 > 0.0 {
                    let f = (old2 / new2).sqrt();
                    xx *= f;
                    xy *= f;
                    xz *= f;
                }
            }
            xx += vtx * dt;
            xy += vty * dt;
            xz += vtz * dt;
            let kt = c.g8 * s;
            let eta = eta_n * c.shear_root;
            let mkt = -kt;
            let (mut fx, mut fy, mut fz) = (
                mkt * xx - eta * vtx,
                mkt * xy - eta * vty,
                mkt * xz - eta * vtz,
            );
            let limit = friction * fn_total;
            let mag2 = fx * fx + fy * fy + fz * fz;
            if mag2 > limit * limit {
                let mag = mag2.sqrt();
                if mag > 0.0 {
                    let sc = limit / mag;
                    (fx, fy, fz) = (fx * sc, fy * sc, fz * sc);
                } else {
                    (fx, fy, fz) = (0.0, 0.0, 0.0);
                }
                // The spring keeps the part of the capped force the damper does not carry.
                (xx, xy, xz) = if kt > 0.0 {
                    (
                        -(fx + eta * vtx) / kt,
                        -(fy + eta * vty) / kt,
                        -(fz + eta * vtz) / kt,
                    )
                } else {
                    (0.0, 0.0, 0.0)
                };
            }
            *xi_out = DVec3::new(xx, xy, xz);
            pf.f = DVec3::new(fn_total * nx + fx, fn_total * ny + fy, fn_total * nz + fz);
            pf.nxf = if ROT {
                DVec3::new(ny * fz - fy * nz, nz * fx - fz * nx, nx * fy - fx * ny)
            } else {
                DVec3::ZERO
            };
            // Step limit from the normal speed and the Hertz energy 2/5 K delta^2.5.
            let hertz_energy = c.kc_04 * s * d * d;
            let vn2 = dvx * nx + dvy * ny + dvz * nz;
            let q = Q2::new(
                m_star,
                r_star,
                c.e_star,
                m_star * vn2 * vn2 + 2.0 * hertz_energy,
            );
            // As `rayleigh_pair`: c min(r_i, r_j); radii are validated positive and finite at
            // every step (`PairList::scan`), so the plain compare is `f64::min` bit for bit.
            let tr = match ray_one {
                Some(c) => c * if ri < rj { ri } else { rj },
                None => self.rayleigh_pair(g, i, j),
            };
            self.reduce_touching(&mut acc, q, tr, was && local, (lo + o) as u32, dt, x10);
        }
        acc
    }

    /// Adds touching pair `k` (its limit measure `q`, Rayleigh time `tr` [s], and whether it
    /// was a sub-stepped impact at the last step, `local_was`) to the chunk's reduction: an
    /// impact again when its own limits are below `dt`, else the minima.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn reduce_touching(
        &self,
        acc: &mut ChunkAcc,
        q: Q2,
        tr: f64,
        local_was: bool,
        k: u32,
        dt: f64,
        x10: f64,
    ) {
        acc.2 += 1;
        if local_was
            && (q.exceeds(x10) || self.config.rayleigh_fraction.is_some_and(|fr| dt > fr * tr))
        {
            acc.3.push(k);
            return;
        }
        // `Q2::min` and `f64::min` (tr is finite or infinite, never NaN) as branches, the new
        // value taken only when strictly smaller, as there.
        if q.num * acc.0.den < acc.0.num * q.den {
            acc.0 = q;
        }
        if tr < acc.1 {
            acc.1 = tr;
        }
    }
}

/// The normal of two grains at the same centre (+z, as in `eval_touching`); out of line so the
/// pair loop keeps a branch instead of blending both normals.
#[cold]
#[inline(never)]
fn coincident_normal() -> (f64, f64, f64) {
    (0.0, 0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::DemConfig;
    use crate::contact::{RollingResistance, Tangential};
    use crate::distribution::RadiusDistribution;
    use crate::grains::Grains;
    use crate::hertz::rayleigh_time;
    use crate::lattice::fill_box_lattice;
    use crate::material::DemMaterial;
    use crate::rng::SplitMix64;
    use crate::wall::{PlaneWall, WallRef};

    /// A compressed, stirred bed (lattice spacing 1.99 r, random velocities and spins, two
    /// materials where asked) stepped `steps` times; returns the grains, the solver and how
    /// many touching pairs were at their Coulomb limit after the last step.
    fn stirred_bed(
        model: ContactModel,
        rotation: bool,
        (listed, mixed): (usize, bool),
        fast: bool,
        simd: bool,
        steps: usize,
    ) -> (Grains, DemSolver, usize, Vec<(u64, usize)>) {
        let mats = vec![
            DemMaterial::elastic(2650.0, 5e7, 0.25),
            DemMaterial::elastic(7850.0, 2e8, 0.3),
        ];
        let r = 1e-3;
        let dt = 0.2 * rayleigh_time(r, &mats[1]);
        let config = DemConfig {
            contact: model,
            gravity: DVec3::new(0.0, 0.0, -9.81),
            rotation,
            ..Default::default()
        };
        let (lo, hi) = (DVec3::ZERO, DVec3::new(0.012, 0.012, 0.03));
        let walls: Vec<WallRef> = PlaneWall::box_inside(lo, hi, 0)
            .map(WallRef::Plane)
            .to_vec();
        let mut grains = if rotation {
            Grains::with_rotation()
        } else {
            Grains::new()
        };
        let radii = RadiusDistribution::Constant { radius: r };
        fill_box_lattice(&mut grains, lo, hi, 1.99 * r, 0.0, 400, &radii, 0, &mats, 7).unwrap();
        let mut rng = SplitMix64::new(3);
        let mut u = || 2.0 * rng.uniform() - 1.0;
        for k in 0..grains.len() {
            grains.velocity[k] = 0.05 * DVec3::new(u(), u(), u());
            if let Some(w) = grains.angular_velocity.as_mut() {
                w[k] = 50.0 * DVec3::new(u(), u(), u());
            }
            if mixed && k % 3 == 1 {
                grains.material[k] = 1;
            }
        }
        let nm = listed;
        let mut solver = DemSolver::new(config, mats[..nm].to_vec()).unwrap();
        assert!(solver.fast_law.is_some(), "the model takes the fast path");
        if !fast {
            solver.fast_law = None;
        }
        if let Some(law) = solver.fast_law.as_mut() {
            law.simd &= simd;
        }
        // The pair forces of the last step act along the normals at its start.
        let mut start = grains.position.clone();
        // Each step's limit (bits) and touching pairs.
        let mut reports = Vec::new();
        for s in 0..steps {
            start.clone_from(&grains.position);
            let rep = solver
                .step(&mut grains, &walls, &[], s as f64 * dt, dt)
                .unwrap();
            reports.push((rep.dt_limit.to_bits(), rep.grain_contacts));
        }
        let mu = model.tangential.map_or(0.0, |t| t.friction);
        let mut at_limit = 0;
        for (k, pf) in solver.pair_force.iter().enumerate() {
            if !solver.pairs.active[k] {
                continue;
            }
            let (i, j) = (solver.pairs.i[k] as usize, solver.pairs.j[k] as usize);
            let n = (start[i] - start[j]).normalize();
            let fn_ = pf.f.dot(n);
            let ft = (pf.f - fn_ * n).length();
            if fn_ > 0.0 && (ft - mu * fn_).abs() <= 1e-6 * mu * fn_ {
                at_limit += 1;
            }
        }
        (grains, solver, at_limit, reports)
    }

    /// The bits of a vector array.
    fn bits(v: &[DVec3]) -> Vec<[u64; 3]> {
        v.iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
            .collect()
    }

    /// Two runs' grains (positions, velocities, spins), springs and pair forces agree bit for
    /// bit.
    fn assert_same_state(
        what: &str,
        (ga, sa): (&Grains, &DemSolver),
        (gb, sb): (&Grains, &DemSolver),
    ) {
        assert_eq!(bits(&ga.position), bits(&gb.position), "{what}: positions");
        assert_eq!(bits(&ga.velocity), bits(&gb.velocity), "{what}: velocities");
        let spins = |g: &Grains| g.angular_velocity.as_deref().map(bits);
        assert_eq!(spins(ga), spins(gb), "{what}: spins");
        assert_eq!(
            bits(&sa.pairs.state.xi),
            bits(&sb.pairs.state.xi),
            "{what}: springs"
        );
        let forces = |s: &DemSolver| -> Vec<DVec3> {
            s.pair_force.iter().flat_map(|p| [p.f, p.nxf]).collect()
        };
        assert_eq!(bits(&forces(sa)), bits(&forces(sb)), "{what}: pair forces");
    }

    /// The fast pass gives the generic pass's results bit for bit (positions, velocities,
    /// spins, spring histories, pair forces, every step's limit and contact count) for viscoelastic and no damping, with and without
    /// rotation, for one and two materials, in a stirred bed where springs rotate every step
    /// and many contacts slide (checked: pairs at the Coulomb limit are counted).
    #[test]
    fn fast_pass_is_bit_identical_to_the_generic_pass() {
        for damping in [Damping::Viscoelastic { restitution: 0.5 }, Damping::None] {
            for rotation in [true, false] {
                for two in [false, true] {
                    let model = ContactModel {
                        damping,
                        tangential: Some(Tangential { friction: 0.1 }),
                        ..Default::default()
                    };
                    let (ga, sa, slid_a, ra) =
                        stirred_bed(model, rotation, (1 + usize::from(two), two), true, true, 40);
                    let (gb, sb, slid_b, rb) = stirred_bed(
                        model,
                        rotation,
                        (1 + usize::from(two), two),
                        false,
                        true,
                        40,
                    );
                    let what = format!("{damping:?}, rotation {rotation}, two materials {two}");
                    assert!(sa.pairs.len() > 500, "{what}: {} pairs", sa.pairs.len());
                    assert!(
                        slid_a > 100,
                        "{what}: only {slid_a} pairs at the Coulomb limit"
                    );
                    assert_eq!(slid_a, slid_b, "{what}");
                    assert_eq!(ra, rb, "{what}: step limits and contacts");
                    assert_same_state(&what, (&ga, &sa), (&gb, &sb));
                }
            }
        }
    }

    /// The four-pair AVX2 pass (`hertz_mindlin_simd`, grains of one material, also with a
    /// second material listed) gives the one-pair loop's results bit for bit, with and without
    /// rotation and damping, over a bed whose 1,027 pairs fill 256 groups of four and a tail of
    /// three, with pairs apart, new and sliding.
    #[test]
    fn simd_pass_is_bit_identical_to_the_one_pair_loop() {
        #[cfg(target_arch = "x86_64")]
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: the four-pair pass is not used here");
            return;
        }
        for (damping, listed_two) in [
            (Damping::Viscoelastic { restitution: 0.5 }, false),
            (Damping::None, false),
            (Damping::Viscoelastic { restitution: 0.5 }, true),
        ] {
            for rotation in [true, false] {
                let model = ContactModel {
                    damping,
                    tangential: Some(Tangential { friction: 0.1 }),
                    ..Default::default()
                };
                // One material, or two listed (a wall's, say) with every grain of the first.
                let mats = if listed_two { (2, false) } else { (1, false) };
                let (ga, sa, slid_a, ra) = stirred_bed(model, rotation, mats, true, true, 40);
                let (gb, sb, slid_b, rb) = stirred_bed(model, rotation, mats, true, false, 40);
                let what = format!("{damping:?}, rotation {rotation}, two listed {listed_two}");
                assert!(sa.fast_law.as_ref().is_some_and(|l| l.simd), "{what}");
                // The kernel takes the chunk: its grains share one material.
                let law = sa.fast_law.as_ref().unwrap();
                let c = law.uniform_pair(&ga.material, &sa.pairs.i, &sa.pairs.j);
                assert!(c.is_some(), "{what}");
                assert!(sb.fast_law.as_ref().is_some_and(|l| !l.simd), "{what}");
                let apart = sa.pairs.active.iter().filter(|a| !**a).count();
                assert!(
                    apart > 0 && slid_a > 100,
                    "{what}: {apart} apart, {slid_a} sliding"
                );
                assert_eq!(sa.pairs.len() % 4, 3, "{what}: a tail of three pairs");
                assert_eq!(slid_a, slid_b, "{what}");
                assert_eq!(ra, rb, "{what}: step limits and contacts");
                assert_same_state(&what, (&ga, &sa), (&gb, &sb));
            }
        }
    }

    /// Laws the fast pass does not implement keep the generic pass.
    #[test]
    fn other_laws_take_the_generic_pass() {
        let prepared = |m: &ContactModel| m.prepare().unwrap();
        let props = || std::iter::once((3.0e7, 1.2e7, 1.5));
        let base = ContactModel {
            damping: Damping::Viscoelastic { restitution: 0.5 },
            tangential: Some(Tangential { friction: 0.5 }),
            ..Default::default()
        };
        assert!(FastLaw::for_model(&base, &prepared(&base), 1, props()).is_some());
        let others = [
            ContactModel {
                rolling: Some(RollingResistance { coefficient: 0.1 }),
                ..base
            },
            ContactModel {
                tangential: None,
                ..base
            },
            ContactModel {
                damping: Damping::Flores { restitution: 0.5 },
                ..base
            },
            ContactModel {
                normal: NormalLaw::ThorntonNing,
                damping: Damping::None,
                ..base
            },
        ];
        for m in others {
            assert!(
                FastLaw::for_model(&m, &prepared(&m), 1, props()).is_none(),
                "{m:?}"
            );
        }
    }
}
