//! Time-of-impact sub-stepping of grain-grain impacts: pairs that are not touching at the start
//! of a step but can touch within it at a speed whose Hertz contact time is shorter than the step
//! allows (swept spheres along the relative motion), and impacts still in progress from the last
//! step, are integrated on their own. Only the grains of such pairs (the impact set) are
//! sub-stepped; every other grain takes the one step. Within the set, the pairs between its
//! grains are re-evaluated at every sub-step; forces from grains outside the set are held at
//! their start-of-step values, as are external forces and gravity. Sub-steps follow
//! conservative advancement: a free pair advances at most to where it could first touch (gap over
//! a bound on the closing speed), a touching pair by `contact_time_fraction` times the Hertz
//! contact time at its current equivalent speed. Walls are handled per grain and sub-step by the
//! grain integrator (which sub-steps further near walls).

use super::{DemSolver, GrainAcc, GrainView, PairForce};
use crate::contact::ContactState;
use crate::error::DemError;
use crate::grains::Grains;
use crate::hertz::CONTACT_TIME_COEFF;
use crate::pair_history::PairHistory;
use crate::pair_list::PairList;
use crate::wall::WallRef;
use glam::DVec3;

/// The grains and pairs of the predicted impacts of one step.
pub(super) struct ImpactSet {
    /// Grain indices of the set, ascending.
    pub(super) grains: Vec<usize>,
    /// Position of each grain in `grains`, `u32::MAX` outside (empty when the set is empty).
    slot: Vec<u32>,
    /// Pairs with both grains in the set, ascending.
    pub(super) pairs: Vec<usize>,
}

impl ImpactSet {
    /// The set spanned by the impact pairs `impacts` (ascending pair indices) of `list`, for `n`
    /// grains.
    pub(super) fn new(list: &PairList, impacts: &[u32], n: usize) -> Self {
        if impacts.is_empty() {
            return Self {
                grains: Vec::new(),
                slot: Vec::new(),
                pairs: Vec::new(),
            };
        }
        let mut grains: Vec<usize> = impacts
            .iter()
            .flat_map(|&k| [list.i[k as usize] as usize, list.j[k as usize] as usize])
            .collect();
        grains.sort_unstable();
        grains.dedup();
        let mut slot = vec![u32::MAX; n];
        for (s, &g) in grains.iter().enumerate() {
            slot[g] = s as u32;
        }
        let mut pairs: Vec<usize> = Vec::new();
        for &g in &grains {
            for &e in &list.entries[list.start[g] as usize..list.start[g + 1] as usize] {
                let k = (e >> 1) as usize;
                // Each internal pair once: from its grain i.
                if e & 1 == 0 && slot[list.j[k] as usize] != u32::MAX {
                    pairs.push(k);
                }
            }
        }
        pairs.sort_unstable();
        Self {
            grains,
            slot,
            pairs,
        }
    }

    /// True when grain `i` is in the set.
    #[inline]
    pub(super) fn contains(&self, i: usize) -> bool {
        !self.slot.is_empty() && self.slot[i] != u32::MAX
    }

    /// True when no impact was predicted.
    pub(super) fn is_empty(&self) -> bool {
        self.grains.is_empty()
    }
}

/// What the impact pass did.
pub(super) struct ImpactOutcome {
    /// Final histories and touch flags of the set's pairs (in `ImpactSet::pairs` order).
    pub(super) states: Vec<(ContactState, bool)>,
    /// Number of sub-steps taken.
    pub(super) substeps: usize,
}

impl DemSolver {
    /// Integrates the grains of `set` over `dt` [s] from `time` [s] (see the module docs). Pair
    /// histories restart from `old_state`/`old_active` (the histories before this step);
    /// `pair_force`/`pair_roll` are the start-of-step pair forces (held for pairs leaving the
    /// set); events, wall loads and counts go to `acc`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn substep_impacts(
        &self,
        set: &ImpactSet,
        grains: &mut Grains,
        wall_states: &mut [Vec<super::WallContact>],
        walls: &[WallRef],
        ctx: &super::WallCtx,
        external_force: &[DVec3],
        pair_force: &[PairForce],
        pair_roll: &[DVec3],
        old_state: &PairHistory,
        old_active: &[bool],
        time: f64,
        dt: f64,
        acc: &mut GrainAcc,
    ) -> Result<ImpactOutcome, DemError> {
        let rotation = self.config.rotation;
        let rolling = rotation && self.config.contact.rolling.is_some();
        let ns = set.grains.len();
        // Held forces: pairs to grains outside the set (touching at the start), external, gravity.
        let mut f_held = vec![DVec3::ZERO; ns];
        let mut t_held = vec![DVec3::ZERO; ns];
        for (s, &i) in set.grains.iter().enumerate() {
            let (mut f, mut t) = (DVec3::ZERO, DVec3::ZERO);
            let p = &self.pairs;
            for &e in &p.entries[p.start[i] as usize..p.start[i + 1] as usize] {
                let k = (e >> 1) as usize;
                let other = if e & 1 == 0 { p.j[k] } else { p.i[k] } as usize;
                if !p.active[k] || set.contains(other) {
                    continue;
                }
                let pf = &pair_force[k];
                let sign = if e & 1 == 0 { 1.0 } else { -1.0 };
                f += sign * pf.f;
                if rotation {
                    t += -grains.radius[i] * pf.nxf;
                    if rolling {
                        t += sign * pair_roll[k];
                    }
                }
            }
            if let Some(ext) = external_force.get(i) {
                f += *ext;
            }
            f_held[s] = f + grains.mass[i] * self.config.gravity;
            t_held[s] = t;
        }
        // Pair histories from before the step.
        let mut states: Vec<(ContactState, bool)> = set
            .pairs
            .iter()
            .map(|&k| {
                if old_active.get(k).copied().unwrap_or(false) {
                    (old_state.get(k, true), true)
                } else {
                    (ContactState::default(), false)
                }
            })
            .collect();
        let frac = self.config.contact_time_fraction;
        let mut f_int = vec![DVec3::ZERO; ns];
        let mut t_int = vec![DVec3::ZERO; ns];
        let mut hits = Vec::new();
        let mut w_none = DVec3::ZERO;
        let mut substeps_of = vec![0usize; ns];
        let mut walls_of = vec![0usize; ns];
        let mut elapsed = 0.0;
        let mut substeps = 0usize;
        while elapsed < dt {
            let remaining = dt - elapsed;
            // Sub-step: conservative advancement over the set's pairs.
            let mut h = remaining;
            for &k in &set.pairs {
                let (i, j) = (self.pairs.i[k] as usize, self.pairs.j[k] as usize);
                let d = grains.position[i] - grains.position[j];
                let dist = d.length();
                let (ri, rj) = (grains.radius[i], grains.radius[j]);
                let gap = dist - (ri + rj);
                let dv = grains.velocity[i] - grains.velocity[j];
                let (mi, mj) = (grains.mass[i], grains.mass[j]);
                let m_star = mi * mj / (mi + mj);
                let r_star = ri * rj / (ri + rj);
                let e_star = self.props(grains.material[i], grains.material[j]).e_star;
                let tc = |v: f64| {
                    CONTACT_TIME_COEFF
                        * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2)
                };
                if gap < 0.0 {
                    let n = if dist > 0.0 { d / dist } else { DVec3::Z };
                    let vn = dv.dot(n);
                    let kk = 4.0 / 3.0 * e_star * r_star.sqrt();
                    let delta = -gap;
                    let v2 = vn * vn + 0.8 * kk * delta * delta * delta.sqrt() / m_star;
                    if v2 > 0.0 {
                        h = h.min(frac * tc(v2.sqrt()));
                    }
                } else {
                    let (si, sj) = (set.slot[i] as usize, set.slot[j] as usize);
                    let a_rel = (f_held[si] + f_int[si]) / mi - (f_held[sj] + f_int[sj]) / mj;
                    let closing = dv.length() + a_rel.length() * remaining;
                    if closing > 0.0 && gap < closing * h {
                        h = h.min((gap / closing).max(frac * tc(closing)));
                    }
                }
            }
            if remaining - h <= 1e-12 * dt {
                h = remaining;
            }
            // Forces of the set's touching pairs at the start of the sub-step, scattered in pair
            // order.
            f_int.iter_mut().for_each(|v| *v = DVec3::ZERO);
            t_int.iter_mut().for_each(|v| *v = DVec3::ZERO);
            for (idx, &k) in set.pairs.iter().enumerate() {
                let (i, j) = (self.pairs.i[k] as usize, self.pairs.j[k] as usize);
                let sum = grains.radius[i] + grains.radius[j];
                let d2 = (grains.position[i] - grains.position[j]).length_squared();
                let (st, act) = &mut states[idx];
                if d2 >= sum * sum {
                    *act = false;
                    *st = ContactState::default();
                    continue;
                }
                if !*act {
                    *st = ContactState::default();
                }
                *act = true;
                let mut roll = DVec3::ZERO;
                let pg = super::PairGrains::new(grains, rotation);
                let (_, pf) = self.eval_touching(&pg, i, j, st, &mut roll, h);
                let (si, sj) = (set.slot[i] as usize, set.slot[j] as usize);
                f_int[si] += pf.f;
                f_int[sj] -= pf.f;
                if rotation {
                    t_int[si] += -grains.radius[i] * pf.nxf + roll;
                    t_int[sj] += -grains.radius[j] * pf.nxf - roll;
                }
            }
            // Each grain over the sub-step (walls sub-stepped further inside).
            for (s, &i) in set.grains.iter().enumerate() {
                let gv = GrainView {
                    index: i,
                    id: grains.id[i],
                    mass: grains.mass[i],
                    radius: grains.radius[i],
                    material: grains.material[i],
                };
                let mut x = grains.position[i];
                let mut v = grains.velocity[i];
                let w = match (&mut grains.angular_velocity, rotation) {
                    (Some(w), true) => &mut w[i],
                    _ => &mut w_none,
                };
                let out = self.advance_grain(
                    &gv,
                    &mut x,
                    &mut v,
                    w,
                    &mut wall_states[i],
                    walls,
                    ctx,
                    f_held[s] + f_int[s],
                    t_held[s] + t_int[s],
                    time + elapsed,
                    h,
                    &mut acc.events,
                    &mut acc.loads,
                    &mut hits,
                )?;
                grains.position[i] = x;
                grains.velocity[i] = v;
                substeps_of[s] += out.substeps;
                walls_of[s] = walls_of[s].max(out.wall_contacts);
            }
            elapsed += h;
            substeps += 1;
            if substeps > self.config.max_substeps {
                return Err(DemError::TooManySubsteps {
                    id: grains.id[set.grains[0]],
                    cap: self.config.max_substeps,
                });
            }
        }
        for &c in &substeps_of {
            if c > 1 {
                acc.substepped += 1;
            }
            acc.max_substeps = acc.max_substeps.max(c);
        }
        acc.wall_contacts += walls_of.iter().sum::<usize>();
        Ok(ImpactOutcome { states, substeps })
    }
}
