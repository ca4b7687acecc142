//! Checkpoint and restore of a [`DemSolver`] with its [`Grains`]: everything the next step
//! depends on, as [`StateColumns`] — the grains in their in-memory order with their id counter
//! and layout version, the Verlet pair list (pairs, contact histories, CSR index, build
//! positions and skin), the grain-wall contact histories, the rotation scratch and the step
//! count. Restoring both into a solver built from the same settings makes the next steps
//! bit-identical to those of the solver that was saved.
//!
//! Scratch buffers that every step overwrites before reading (the pair-pass outputs) are not
//! saved; the histories of pairs that are not touching are never read, so they are saved as
//! zeros (this keeps two checkpoints of the same state bit-identical).

#[path = "state_columns.rs"]
mod columns;

pub use columns::{ColumnData, StateColumn, StateColumns, StateError};

use super::{DemSolver, WallContact};
use crate::contact::ContactState;
use crate::grains::Grains;
use crate::pair_history::PairHistory;
use crate::pair_list::PairList;
use glam::DVec3;

/// `Option<u32>` as u64 (`None` = `u64::MAX`).
fn opt_u32(v: Option<u32>) -> u64 {
    v.map_or(u64::MAX, u64::from)
}

impl DemSolver {
    /// The solver's and the grains' state after the last accepted step (see the module docs).
    pub fn save_state(&self, grains: &Grains) -> StateColumns {
        let mut c = StateColumns::new();
        // Grains.
        c.put_u64("grains/id", grains.id.clone());
        c.put_vec3("grains/position", &grains.position);
        c.put_vec3("grains/velocity", &grains.velocity);
        c.put_f64("grains/radius", grains.radius.clone());
        c.put_f64("grains/mass", grains.mass.clone());
        c.put_u64(
            "grains/material",
            grains.material.iter().map(|m| u64::from(*m)).collect(),
        );
        if let Some(w) = &grains.angular_velocity {
            c.put_vec3("grains/angular_velocity", w);
        }
        c.put_u64("grains/next_id", vec![grains.next_id]);
        c.put_u64("grains/layout_version", vec![grains.layout_version]);
        // Pair list.
        let p = &self.pairs;
        c.put_u64("pairs/i", p.i.iter().map(|v| u64::from(*v)).collect());
        c.put_u64("pairs/j", p.j.iter().map(|v| u64::from(*v)).collect());
        c.put_u64("pairs/key_low", p.key.iter().map(|k| k.0).collect());
        c.put_u64("pairs/key_high", p.key.iter().map(|k| k.1).collect());
        let live: Vec<ContactState> = p
            .active
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if *a {
                    p.state.get(k, true)
                } else {
                    ContactState::default()
                }
            })
            .collect();
        put_contact_states(&mut c, "pairs/state", &live);
        c.put_bool("pairs/active", &p.active);
        c.put_bool("pairs/local", &p.local);
        c.put_u64(
            "pairs/start",
            p.start.iter().map(|v| u64::from(*v)).collect(),
        );
        c.put_u64(
            "pairs/entries",
            p.entries.iter().map(|v| u64::from(*v)).collect(),
        );
        c.put_vec3("pairs/built_at", &p.built_at);
        c.put_f64("pairs/skin", vec![p.skin]);
        c.put_f64("pairs/reach", p.reach.clone());
        c.put_u64("pairs/layout", vec![p.layout]);
        c.put_bool("pairs/valid", &[p.valid]);
        // Wall contact histories, CSR by grain slot.
        let mut start = vec![0u64];
        let flat: Vec<WallContact> = self.wall_states.iter().flatten().copied().collect();
        for s in &self.wall_states {
            start.push(start.last().copied().unwrap_or(0) + s.len() as u64);
        }
        c.put_u64("walls/start", start);
        c.put_u64(
            "walls/wall",
            flat.iter().map(|w| u64::from(w.wall)).collect(),
        );
        c.put_u64(
            "walls/triangle",
            flat.iter().map(|w| opt_u32(w.triangle)).collect(),
        );
        c.put_vec3(
            "walls/point",
            &flat.iter().map(|w| w.point).collect::<Vec<_>>(),
        );
        c.put_vec3(
            "walls/normal",
            &flat.iter().map(|w| w.normal).collect::<Vec<_>>(),
        );
        let states: Vec<ContactState> = flat.iter().map(|w| w.state).collect();
        put_contact_states(&mut c, "walls/state", &states);
        c.put_f64("walls/slid", flat.iter().map(|w| w.slid).collect());
        c.put_f64("walls/impulse", flat.iter().map(|w| w.impulse).collect());
        c.put_f64(
            "walls/in_contact",
            flat.iter().map(|w| w.in_contact).collect(),
        );
        c.put_u64("walls/ids", self.wall_ids.clone());
        c.put_u64("walls/layout", vec![self.wall_layout.unwrap_or(u64::MAX)]);
        c.put_bool("walls/layout_set", &[self.wall_layout.is_some()]);
        c.put_vec3("omega_scratch", &self.omega_scratch);
        c.put_u64("steps", vec![self.steps]);
        c
    }

    /// Restores what [`DemSolver::save_state`] saved into this solver (built from the same
    /// configuration and materials) and `grains`. Nothing is changed when a column is missing,
    /// has the wrong length or holds an out-of-range value.
    pub fn restore_state(
        &mut self,
        grains: &mut Grains,
        c: &StateColumns,
    ) -> Result<(), StateError> {
        // Grains.
        let id = c.u64("grains/id", None)?;
        let n = id.len();
        let position = c.vec3("grains/position", Some(n))?;
        let velocity = c.vec3("grains/velocity", Some(n))?;
        let radius = c.f64("grains/radius", Some(n))?;
        let mass = c.f64("grains/mass", Some(n))?;
        let material = c.narrow::<u16>("grains/material", Some(n))?;
        let angular_velocity = if c.has("grains/angular_velocity") {
            Some(c.vec3("grains/angular_velocity", Some(n))?)
        } else {
            None
        };
        let next_id = c.scalar_u64("grains/next_id")?;
        let layout_version = c.scalar_u64("grains/layout_version")?;
        // Pairs.
        let pi = c.narrow::<u32>("pairs/i", None)?;
        let np = pi.len();
        let pj = c.narrow::<u32>("pairs/j", Some(np))?;
        let lo = c.u64("pairs/key_low", Some(np))?;
        let hi = c.u64("pairs/key_high", Some(np))?;
        let pstate = contact_states(c, "pairs/state", np)?;
        let pactive = c.bools("pairs/active", Some(np))?;
        let local = c.bools("pairs/local", None)?;
        let pstart = c.narrow::<u32>("pairs/start", None)?;
        let entries = c.narrow::<u32>("pairs/entries", None)?;
        let built_at = c.vec3("pairs/built_at", None)?;
        let skin = c.scalar_f64("pairs/skin")?;
        let reach = c.f64("pairs/reach", None)?;
        let playout = c.scalar_u64("pairs/layout")?;
        let valid = c.bools("pairs/valid", Some(1))?[0];
        for (name, v) in [("pairs/i", &pi), ("pairs/j", &pj)] {
            if let Some((index, bad)) = v.iter().enumerate().find(|(_, g)| **g as usize >= n) {
                return Err(StateError::Value {
                    name: name.to_string(),
                    index,
                    value: u64::from(*bad),
                });
            }
        }
        // Walls.
        let wstart = c.u64("walls/start", None)?;
        let nw = wstart.last().copied().unwrap_or(0) as usize;
        let wall = c.narrow::<u32>("walls/wall", Some(nw))?;
        let tri = c.u64("walls/triangle", Some(nw))?;
        let point = c.vec3("walls/point", Some(nw))?;
        let normal = c.vec3("walls/normal", Some(nw))?;
        let wstate = contact_states(c, "walls/state", nw)?;
        let slid = c.f64("walls/slid", Some(nw))?;
        let impulse = c.f64("walls/impulse", Some(nw))?;
        let in_contact = c.f64("walls/in_contact", Some(nw))?;
        let wall_ids = c.u64("walls/ids", None)?;
        let wlayout = c.scalar_u64("walls/layout")?;
        let wlayout_set = c.bools("walls/layout_set", Some(1))?[0];
        let omega_scratch = c.vec3("omega_scratch", None)?;
        let steps = c.scalar_u64("steps")?;
        let mut wall_states = Vec::with_capacity(wstart.len().saturating_sub(1));
        for (slot, w) in wstart.windows(2).enumerate() {
            let (a, b) = (w[0] as usize, w[1] as usize);
            if a > b || b > nw {
                return Err(StateError::Value {
                    name: "walls/start".to_string(),
                    index: slot + 1,
                    value: w[1],
                });
            }
            let mut list = Vec::with_capacity(b - a);
            for k in a..b {
                let triangle = if tri[k] == u64::MAX {
                    None
                } else {
                    Some(u32::try_from(tri[k]).map_err(|_| StateError::Value {
                        name: "walls/triangle".to_string(),
                        index: k,
                        value: tri[k],
                    })?)
                };
                list.push(WallContact {
                    wall: wall[k],
                    triangle,
                    point: point[k],
                    normal: normal[k],
                    state: wstate[k],
                    slid: slid[k],
                    impulse: impulse[k],
                    in_contact: in_contact[k],
                });
            }
            wall_states.push(list);
        }
        // Commit.
        grains.id = id;
        grains.position = position;
        grains.velocity = velocity;
        grains.radius = radius;
        grains.mass = mass;
        grains.material = material;
        grains.angular_velocity = angular_velocity;
        grains.next_id = next_id;
        grains.layout_version = layout_version;
        // A literal without `..`: a field added to the list fails to compile here until it is
        // saved too.
        let mut history = PairHistory {
            keep_extra: self.pairs.state.keep_extra,
            ..PairHistory::default()
        };
        history.resize(np);
        for (k, s) in pstate.iter().enumerate() {
            history.set(k, s);
        }
        self.pairs = PairList {
            i: pi,
            j: pj,
            key: lo.into_iter().zip(hi).collect(),
            state: history,
            active: pactive,
            local,
            start: pstart,
            entries,
            built_at,
            skin,
            reach,
            layout: playout,
            valid,
        };
        self.wall_states = wall_states;
        self.wall_ids = wall_ids;
        self.wall_layout = wlayout_set.then_some(wlayout);
        self.omega_scratch = omega_scratch;
        self.steps = steps;
        Ok(())
    }
}

fn put_contact_states(c: &mut StateColumns, prefix: &str, s: &[ContactState]) {
    c.put_vec3(
        format!("{prefix}/xi"),
        &s.iter().map(|x| x.xi).collect::<Vec<DVec3>>(),
    );
    c.put_f64(
        format!("{prefix}/impact_speed"),
        s.iter().map(|x| x.impact_speed).collect(),
    );
    c.put_f64(
        format!("{prefix}/delta_max"),
        s.iter().map(|x| x.delta_max).collect(),
    );
    c.put_f64(
        format!("{prefix}/f_max"),
        s.iter().map(|x| x.f_max).collect(),
    );
    c.put_bool(
        format!("{prefix}/active"),
        &s.iter().map(|x| x.active).collect::<Vec<bool>>(),
    );
}

fn contact_states(
    c: &StateColumns,
    prefix: &str,
    n: usize,
) -> Result<Vec<ContactState>, StateError> {
    let xi = c.vec3(&format!("{prefix}/xi"), Some(n))?;
    let v0 = c.f64(&format!("{prefix}/impact_speed"), Some(n))?;
    let dm = c.f64(&format!("{prefix}/delta_max"), Some(n))?;
    let fm = c.f64(&format!("{prefix}/f_max"), Some(n))?;
    let act = c.bools(&format!("{prefix}/active"), Some(n))?;
    Ok((0..n)
        .map(|k| ContactState {
            xi: xi[k],
            impact_speed: v0[k],
            delta_max: dm[k],
            f_max: fm[k],
            active: act[k],
        })
        .collect())
}
