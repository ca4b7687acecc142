//! The Verlet list of grain pairs: every pair closer than r_i + r_j + e_i + e_j, once, found
//! through the `grit_kernels::CellGrid`, where each grain's reach e = skin/2 + 2 |v| dt covers
//! its motion over the step about to be taken (so predicted impacts of fast grains are in the
//! list); rebuilt when a grain's displacement since the build plus its motion over the next step
//! exceeds its reach, or grains were added or removed. A pair missing from the list is then
//! apart at every instant of the step (each grain stays within its reach of where it was at
//! the build). Pairs are stored sorted by their id key (lower id, higher id) so the
//! contact histories carry over by a merge, and a per-grain index (CSR) lists each grain's pairs
//! in ascending pair order for the fixed-order gather of pair forces.

use crate::error::DemError;
use crate::grains::Grains;
use crate::pair_history::PairHistory;
use glam::DVec3;
use grit_kernels::{CellGrid, GridSpec};
use rayon::prelude::*;

/// Grains per work item of the rebuild (fixed, so the output order never depends on threads).
const REBUILD_CHUNK: usize = 2048;

/// Candidate pairs with their contact histories.
#[derive(Debug, Clone, Default)]
pub struct PairList {
    /// Index of the pair's grain with the lower id ("grain i" of the contact conventions).
    pub i: Vec<u32>,
    /// Index of the other grain.
    pub j: Vec<u32>,
    /// (lower id, higher id), ascending.
    pub key: Vec<(u64, u64)>,
    /// Contact history of each pair; meaningful only where `active` is set.
    pub state: PairHistory,
    /// True where the pair touched at the last accepted step (its `state` is live).
    pub active: Vec<bool>,
    /// True where a touching pair is an impact being sub-stepped on its own (it began inside a
    /// step as a predicted impact); such pairs do not limit the global step while they touch.
    /// May be shorter than the list (missing entries read as false).
    pub local: Vec<bool>,
    /// CSR offsets into `entries`, one per grain + 1.
    pub start: Vec<u32>,
    /// Pair index << 1 | side (0: the grain is `i`, 1: it is `j`), ascending per grain.
    pub entries: Vec<u32>,
    /// Positions at the last build [m].
    pub built_at: Vec<DVec3>,
    /// Absolute skin of the last build [m].
    pub skin: f64,
    /// Reach of each grain at the last build [m] (skin/2 + 2 |v| dt); when its length is not
    /// the number of grains, every reach reads as skin/2.
    pub reach: Vec<f64>,
    /// `Grains::layout_version` at the last build.
    pub layout: u64,
    /// True once built.
    pub valid: bool,
}

impl PairList {
    /// True when the list must be rebuilt for these grains, this skin [m] and a step of `dt`
    /// [s] about to be taken (0 when unknown).
    pub fn needs_rebuild(&self, grains: &Grains, skin: f64, dt: f64) -> bool {
        if !self.valid
            || self.layout != grains.layout_version()
            || self.built_at.len() != grains.len()
            || self.skin != skin
        {
            return true;
        }
        let per_grain = self.reach.len() == grains.len();
        let half = 0.5 * skin;
        (0..grains.len())
            .into_par_iter()
            .with_min_len(4096)
            .any(|a| {
                let e = if per_grain { self.reach[a] } else { half };
                let d2 = (grains.position[a] - self.built_at[a]).length_squared();
                let s2 = grains.velocity[a].length_squared() * dt * dt;
                // |x - x_build| + |v| dt > e; (a + b)^2 <= 2 (a^2 + b^2) settles most grains
                // without a square root.
                if 2.0 * (d2 + s2) <= e * e {
                    return false;
                }
                let s = s2.sqrt();
                e <= s || d2 > (e - s) * (e - s)
            })
    }

    /// One pass over grains whose arrays have equal lengths (`Grains::validate_lengths`):
    /// (every radius, mass, position, velocity and material index valid, largest radius [m],
    /// some grain outran its reach for a step of `dt` [s] as in `needs_rebuild`). Fixed chunks,
    /// so the same for any thread count.
    pub fn scan(&self, grains: &Grains, materials: usize, skin: f64, dt: f64) -> (bool, f64, bool) {
        let n = grains.len();
        let built = self.built_at.len() == n;
        let per_grain = self.reach.len() == n;
        let half = 0.5 * skin;
        let parts: Vec<(bool, f64, bool)> = (0..n.div_ceil(REBUILD_CHUNK))
            .into_par_iter()
            .map(|c| {
                let lo = c * REBUILD_CHUNK;
                let hi = (lo + REBUILD_CHUNK).min(n);
                let (mut ok, mut r_max, mut out) = (true, 0.0f64, false);
                for a in lo..hi {
                    let (r, m) = (grains.radius[a], grains.mass[a]);
                    let (x, v) = (grains.position[a], grains.velocity[a]);
                    ok &= (r > 0.0) & (r < f64::INFINITY) & (m > 0.0) & (m < f64::INFINITY);
                    // A NaN or infinite component makes the sum non-finite (finite values that
                    // overflow it only send the caller to the detailed check, which passes).
                    ok &= (x.x + x.y + x.z + (v.x + v.y + v.z)).is_finite();
                    ok &= (grains.material[a] as usize) < materials;
                    r_max = r_max.max(r);
                    if built && !out {
                        let e = if per_grain { self.reach[a] } else { half };
                        let d2 = (x - self.built_at[a]).length_squared();
                        let s2 = v.length_squared() * dt * dt;
                        if 2.0 * (d2 + s2) > e * e {
                            let s = s2.sqrt();
                            out = e <= s || d2 > (e - s) * (e - s);
                        }
                    }
                }
                (ok, r_max, out)
            })
            .collect();
        parts.into_iter().fold((true, 0.0, false), |a, b| {
            (a.0 & b.0, a.1.max(b.1), a.2 | b.2)
        })
    }

    /// Rebuilds the list, carrying the histories of surviving pairs over by id.
    /// `dt` [s] is the step about to be taken (0 when unknown): each grain's reach covers its
    /// motion over it.
    pub fn rebuild(&mut self, grains: &Grains, skin: f64, dt: f64) -> Result<(), DemError> {
        let n = grains.len();
        let r_max = grains.radius.iter().copied().fold(0.0, f64::max);
        let half = 0.5 * skin;
        let reach: Vec<f64> = grains
            .velocity
            .iter()
            .map(|v| half + 2.0 * v.length() * dt)
            .collect();
        // "Fast" grains reach further than a skin: they search with their own reach (few);
        // the others search with the largest slow reach.
        let fast = |e: f64| e > skin;
        let e_slow = reach
            .iter()
            .copied()
            .filter(|&e| !fast(e))
            .fold(half, f64::max);
        let e_all = reach.iter().copied().fold(half, f64::max);
        let mut found: Vec<(u64, u64, u32, u32)> = Vec::new();
        if n > 1 && r_max > 0.0 {
            // Cells at least one interaction range wide; coarser when a far-away grain would
            // make the bounding box need too many cells (queries stay exact, just slower).
            let mut cell = 2.0 * (r_max + e_slow);
            let mut spec = GridSpec::bounding(&grains.position, cell);
            loop {
                let l = spec.lengths();
                let cells = ((l.x / cell).ceil() + 1.0)
                    * ((l.y / cell).ceil() + 1.0)
                    * ((l.z / cell).ceil() + 1.0);
                if cells <= (1u64 << 24) as f64 || !cells.is_finite() {
                    break;
                }
                cell *= 2.0;
                spec = GridSpec::bounding(&grains.position, cell);
            }
            let grid =
                CellGrid::build(spec, &grains.position).map_err(|e| DemError::NeighbourGrid {
                    reason: e.to_string(),
                })?;
            {
                let pos = &grains.position;
                let rad = &grains.radius;
                let ids = &grains.id;
                let reach = &reach;
                // Fixed chunks of grains, one output vector each (no allocation per grain);
                // each grain's pairs sorted by key so the whole list comes out sorted whenever
                // ids ascend with the index (always, unless the caller reordered grains).
                let per: Vec<Vec<(u64, u64, u32, u32)>> = (0..n.div_ceil(REBUILD_CHUNK))
                    .into_par_iter()
                    .map(|c| {
                        let lo = c * REBUILD_CHUNK;
                        let hi = (lo + REBUILD_CHUNK).min(n);
                        let mut out = Vec::with_capacity(8 * (hi - lo));
                        for a in lo..hi {
                            let first = out.len();
                            let (ra, ea) = (rad[a], reach[a]);
                            // Each pair once: slow-slow from the lower index, fast-slow from the
                            // fast grain, fast-fast from the lower index.
                            let fa = fast(ea);
                            let q = ra + r_max + ea + if fa { e_all } else { e_slow };
                            grid.for_each_within(pos, pos[a], q, |b, _d, r| {
                                let fb = fast(reach[b]);
                                let mine = if fa == fb { b > a } else { fa };
                                if mine && r < ra + rad[b] + ea + reach[b] {
                                    let (i, j) = if ids[a] < ids[b] { (a, b) } else { (b, a) };
                                    out.push((ids[i], ids[j], i as u32, j as u32));
                                }
                            });
                            out[first..].sort_unstable_by_key(|p| (p.0, p.1));
                        }
                        out
                    })
                    .collect();
                let total = per.iter().map(Vec::len).sum();
                found = Vec::with_capacity(total);
                for v in per {
                    found.extend_from_slice(&v);
                }
            }
        }
        if !found.is_sorted_by_key(|p| (p.0, p.1)) {
            found.par_sort_unstable_by_key(|p| (p.0, p.1));
        }
        // Carry histories over by merging the two sorted key lists.
        let mut state = PairHistory {
            keep_extra: self.state.keep_extra,
            ..PairHistory::default()
        };
        state.resize(found.len());
        let mut active = vec![false; found.len()];
        let mut local = vec![false; found.len()];
        let mut o = 0;
        for (k, p) in found.iter().enumerate() {
            let key = (p.0, p.1);
            while o < self.key.len() && self.key[o] < key {
                o += 1;
            }
            if o < self.key.len() && self.key[o] == key && self.active[o] {
                state.set(k, &self.state.get(o, true));
                active[k] = true;
                local[k] = self.local.get(o).copied().unwrap_or(false);
            }
        }
        self.key = found.iter().map(|p| (p.0, p.1)).collect();
        self.i = found.iter().map(|p| p.2).collect();
        self.j = found.iter().map(|p| p.3).collect();
        self.active = active;
        self.state = state;
        self.local = local;
        // Per-grain CSR, ascending pair index per grain.
        let mut count = vec![0u32; n + 1];
        for k in 0..self.i.len() {
            count[self.i[k] as usize + 1] += 1;
            count[self.j[k] as usize + 1] += 1;
        }
        for g in 0..n {
            count[g + 1] += count[g];
        }
        let mut fill = count.clone();
        let mut entries = vec![0u32; 2 * self.i.len()];
        for k in 0..self.i.len() {
            let (a, b) = (self.i[k] as usize, self.j[k] as usize);
            entries[fill[a] as usize] = (k as u32) << 1;
            fill[a] += 1;
            entries[fill[b] as usize] = ((k as u32) << 1) | 1;
            fill[b] += 1;
        }
        self.start = count;
        self.entries = entries;
        self.built_at = grains.position.clone();
        self.reach = reach;
        self.skin = skin;
        self.layout = grains.layout_version();
        self.valid = true;
        Ok(())
    }

    /// Number of candidate pairs.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// True when there is no candidate pair.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }
}
