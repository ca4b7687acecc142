//! The Verlet list of grain pairs: every pair closer than r_i + r_j + e_i + e_j, once, found
//! by a half-stencil walk of a cell list (`half_stencil`), where each grain's reach e = skin/2 + 2 |v| dt covers
//! its motion over the step about to be taken (so predicted impacts of fast grains are in the
//! list); rebuilt when a grain's displacement since the build plus its motion over the next step
//! exceeds its reach, or grains were added or removed. A pair missing from the list is then
//! apart at every instant of the step (each grain stays within its reach of where it was at
//! the build). Pairs are stored sorted by their id key (lower id, higher id) so the
//! contact histories carry over by a merge, and a per-grain index (CSR) lists each grain's pairs
//! in ascending pair order for the fixed-order gather of pair forces.

use crate::error::DemError;
use crate::grains::Grains;
use crate::half_stencil::CellBins;
use crate::pair_history::PairHistory;
use glam::DVec3;
use rayon::prelude::*;

/// Grains per work item of the per-step scan (fixed, so the reduction order never depends on
/// threads).
const SCAN_CHUNK: usize = 2048;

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
        let parts: Vec<(bool, f64, bool)> = (0..n.div_ceil(SCAN_CHUNK))
            .into_par_iter()
            .map(|c| {
                let lo = c * SCAN_CHUNK;
                let hi = (lo + SCAN_CHUNK).min(n);
                let g = ScanChunk {
                    radius: &grains.radius[lo..hi],
                    mass: &grains.mass[lo..hi],
                    position: &grains.position[lo..hi],
                    velocity: &grains.velocity[lo..hi],
                    material: &grains.material[lo..hi],
                };
                let built_at = built.then(|| &self.built_at[lo..hi]);
                if per_grain {
                    g.scan(materials, built_at, self.reach[lo..hi].iter().copied(), dt)
                } else {
                    g.scan(materials, built_at, std::iter::repeat(half), dt)
                }
            })
            .collect();
        parts.into_iter().fold((true, 0.0, false), |a, b| {
            (a.0 & b.0, a.1.max(b.1), a.2 | b.2)
        })
    }

    /// Rebuilds the list, carrying the histories of surviving pairs over by id.
    /// `dt` [s] is the step about to be taken (0 when unknown): each grain's reach covers its
    /// motion over it. Slow-slow pairs come from one half-stencil walk of a cell list
    /// (`half_stencil`: each pair found once, squared distances); the few "fast" grains, whose
    /// reach exceeds the skin, search their own wider neighbourhood. The pairs are then put in
    /// key order by a counting sort on the lower index (ids ascend with the index unless the
    /// caller reordered grains; otherwise a sort by key), and one pass over them writes the
    /// arrays, carries the histories over and counts the CSR.
    pub fn rebuild(&mut self, grains: &Grains, skin: f64, dt: f64) -> Result<(), DemError> {
        let n = grains
            .len()
            .min(grains.radius.len())
            .min(grains.velocity.len());
        let (pos, rad, ids) = (&grains.position[..n], &grains.radius[..n], &grains.id[..n]);
        let half = 0.5 * skin;
        let reach: Vec<f64> = grains.velocity[..n]
            .iter()
            .map(|v| half + 2.0 * v.length() * dt)
            .collect();
        // "Fast" grains reach further than a skin: they search with their own reach (few);
        // the others are paired by the half-stencil walk, in cells one slow range wide.
        let fast = |e: f64| e > skin;
        let (mut r_max, mut e_slow, mut e_all, mut n_fast) = (0.0f64, half, half, 0usize);
        for (&r, &e) in rad.iter().zip(&reach) {
            r_max = r_max.max(r);
            e_all = e_all.max(e);
            if fast(e) {
                n_fast += 1;
            } else {
                e_slow = e_slow.max(e);
            }
        }
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        if n > 1 && r_max > 0.0 {
            // Extent r + e of each grain; NaN keeps a fast grain out of the walk.
            let ext: Vec<f64> = rad
                .iter()
                .zip(&reach)
                .map(|(&r, &e)| if fast(e) { f64::NAN } else { r + e })
                .collect();
            let bins = CellBins::build(pos, &ext, 2.0 * (r_max + e_slow))?;
            pairs = bins.close_pairs();
            if n_fast > 0 {
                // Each fast pair once: fast-slow from the fast grain, fast-fast from the lower
                // index.
                for a in (0..n).filter(|&a| fast(reach[a])) {
                    let (ra, ea) = (rad[a], reach[a]);
                    let q = ra + r_max + ea + e_all;
                    bins.for_each_near(pos[a], q, |b| {
                        let mine = if fast(reach[b]) { b > a } else { b != a };
                        let s = ra + rad[b] + ea + reach[b];
                        if mine && (pos[a] - pos[b]).length_squared() < s * s {
                            pairs.push((a as u32, b as u32));
                        }
                    });
                }
            }
        }
        // Pair order: ascending (lower id, higher id).
        let (pi, pj) = order_by_key(&mut pairs, ids, n);
        let np = pi.len();
        // One pass: the key, the history carried over by merging the two sorted key lists,
        // and the CSR counts.
        let mut state = PairHistory {
            keep_extra: self.state.keep_extra,
            ..PairHistory::default()
        };
        state.resize(np);
        let mut active = vec![false; np];
        let mut local = vec![false; np];
        let mut key = Vec::with_capacity(np);
        let mut count = vec![0u32; n + 1];
        let (old_key, old_active) = (&self.key, &self.active);
        let m = old_key.len().min(old_active.len()).min(self.state.len());
        let mut o = 0;
        for k in 0..np {
            let (i, j) = (pi[k] as usize, pj[k] as usize);
            let kk = (ids[i], ids[j]);
            key.push(kk);
            count[i + 1] += 1;
            count[j + 1] += 1;
            while o < m && old_key[o] < kk {
                o += 1;
            }
            if o < m && old_key[o] == kk && old_active[o] {
                state.set(k, &self.state.get(o, true));
                active[k] = true;
                local[k] = self.local.get(o).copied().unwrap_or(false);
            }
        }
        // Per-grain CSR, ascending pair index per grain.
        for g in 0..n {
            count[g + 1] += count[g];
        }
        let mut fill = count.clone();
        let mut entries = vec![0u32; 2 * np];
        for k in 0..np {
            let (a, b) = (pi[k] as usize, pj[k] as usize);
            entries[fill[a] as usize] = (k as u32) << 1;
            fill[a] += 1;
            entries[fill[b] as usize] = ((k as u32) << 1) | 1;
            fill[b] += 1;
        }
        self.key = key;
        self.i = pi;
        self.j = pj;
        self.active = active;
        self.state = state;
        self.local = local;
        self.start = count;
        self.entries = entries;
        self.built_at.clear();
        self.built_at.extend_from_slice(pos);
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

/// One chunk of the grain arrays that `PairList::scan` reads.
struct ScanChunk<'a> {
    radius: &'a [f64],
    mass: &'a [f64],
    position: &'a [DVec3],
    velocity: &'a [DVec3],
    material: &'a [u16],
}

impl ScanChunk<'_> {
    /// (all values valid, largest radius [m], some grain outran its reach `reach` [m] for a
    /// step of `dt` [s] when built at `built_at`), as `PairList::scan`: one straight loop
    /// over zipped slices, no bounds checks (the square root only for grains near their reach).
    #[inline(always)]
    fn scan(
        &self,
        materials: usize,
        built_at: Option<&[DVec3]>,
        reach: impl Iterator<Item = f64>,
        dt: f64,
    ) -> (bool, f64, bool) {
        let (mut ok, mut r_max, mut out) = (true, 0.0f64, false);
        // r > 0 and m > 0 here, and a NaN or infinite component, radius or mass makes the sum
        // non-finite (finite values that overflow it only send the caller to the detailed
        // check, which passes).
        let check =
            |ok: &mut bool, r_max: &mut f64, r: f64, m: f64, x: DVec3, v: DVec3, mat: u16| {
                let sum = x.x + x.y + x.z + (v.x + v.y + v.z) + (r + m);
                *ok &= (r > 0.0) & (m > 0.0) & sum.is_finite() & ((mat as usize) < materials);
                *r_max = r_max.max(r);
            };
        let vals = self
            .radius
            .iter()
            .zip(self.mass)
            .zip(self.position)
            .zip(self.velocity)
            .zip(self.material);
        match built_at {
            // One loop reading each grain's position and velocity once.
            Some(b) => {
                for (((((&r, &m), &x), &v), &mat), (&b, e)) in vals.zip(b.iter().zip(reach)) {
                    check(&mut ok, &mut r_max, r, m, x, v, mat);
                    let d2 = (x - b).length_squared();
                    let s2 = v.length_squared() * dt * dt;
                    // |x - x_build| + |v| dt > e; (a + b)^2 <= 2 (a^2 + b^2) settles most
                    // grains without a square root.
                    if 2.0 * (d2 + s2) > e * e {
                        let s = s2.sqrt();
                        out |= e <= s || d2 > (e - s) * (e - s);
                    }
                }
            }
            None => {
                for ((((&r, &m), &x), &v), &mat) in vals {
                    check(&mut ok, &mut r_max, r, m, x, v, mat);
                }
            }
        }
        (ok, r_max, out)
    }
}

/// Puts unordered close pairs (a, b) of `n` grains with ids `ids` into the list's order and
/// returns (i, j): i the grain with the lower id, pairs ascending by (id_i, id_j). When ids
/// ascend with the index that is ascending (i, j): a counting sort on i, then each grain's few
/// partners sorted; otherwise a sort by key.
fn order_by_key(pairs: &mut [(u32, u32)], ids: &[u64], n: usize) -> (Vec<u32>, Vec<u32>) {
    let np = pairs.len();
    if !ids.windows(2).all(|w| w[0] < w[1]) {
        for p in pairs.iter_mut() {
            if ids[p.1 as usize] < ids[p.0 as usize] {
                *p = (p.1, p.0);
            }
        }
        pairs.par_sort_unstable_by_key(|p| (ids[p.0 as usize], ids[p.1 as usize]));
        return pairs.iter().map(|p| (p.0, p.1)).unzip();
    }
    let mut off = vec![0u32; n + 1];
    for p in pairs.iter_mut() {
        if p.1 < p.0 {
            *p = (p.1, p.0);
        }
        off[p.0 as usize + 1] += 1;
    }
    for g in 0..n {
        off[g + 1] += off[g];
    }
    let mut fill = off.clone();
    let mut pj = vec![0u32; np];
    for &(a, b) in pairs.iter() {
        let slot = &mut fill[a as usize];
        pj[*slot as usize] = b;
        *slot += 1;
    }
    let mut pi = Vec::with_capacity(np);
    for g in 0..n {
        let (s, e) = (off[g] as usize, off[g + 1] as usize);
        let seg = &mut pj[s..e];
        // Insertion sort: a grain has a handful of partners.
        for x in 1..seg.len() {
            let v = seg[x];
            let mut y = x;
            while y > 0 && seg[y - 1] > v {
                seg[y] = seg[y - 1];
                y -= 1;
            }
            seg[y] = v;
        }
        pi.resize(e, g as u32);
    }
    (pi, pj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Random grains of radii 0.5-1.5 mm in a 20 mm cube, one in 25 fast (its reach is
    /// several skins); `swap` exchanges two grains' slots so ids no longer ascend.
    fn cloud(swap: bool) -> (Grains, f64, f64) {
        let mut rng = SplitMix64::new(3);
        let mut g = Grains::new();
        for k in 0..1500 {
            let x = DVec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 0.02;
            let v = if k % 25 == 3 {
                DVec3::new(rng.normal(), rng.normal(), rng.normal()) * 40.0
            } else {
                DVec3::new(rng.normal(), rng.normal(), rng.normal()) * 0.1
            };
            let r = 5e-4 + 1e-3 * rng.uniform();
            g.push(x, v, r, 1e-6, 0).unwrap();
        }
        if swap {
            for v in [0usize, 7, 500] {
                let w = 1499 - v;
                g.id.swap(v, w);
                g.position.swap(v, w);
                g.velocity.swap(v, w);
                g.radius.swap(v, w);
            }
        }
        (g, 1.5e-4, 1e-5)
    }

    /// The rebuilt list holds exactly the pairs closer than r_i + r_j + e_i + e_j (all-pairs
    /// check), in ascending (lower id, higher id) order, with a CSR listing each grain's pairs
    /// in ascending pair order; for ascending ids and for ids out of order.
    #[test]
    fn rebuild_equals_all_pairs_in_key_order() {
        for swap in [false, true] {
            let (g, skin, dt) = cloud(swap);
            let mut list = PairList::default();
            list.rebuild(&g, skin, dt).unwrap();
            let n = g.len();
            let reach: Vec<f64> = g
                .velocity
                .iter()
                .map(|v| 0.5 * skin + 2.0 * v.length() * dt)
                .collect();
            assert!(reach.iter().filter(|&&e| e > skin).count() > 20);
            let mut want = Vec::new();
            for a in 0..n {
                for b in a + 1..n {
                    let s = g.radius[a] + g.radius[b] + reach[a] + reach[b];
                    if (g.position[a] - g.position[b]).length_squared() < s * s {
                        let (i, j) = if g.id[a] < g.id[b] { (a, b) } else { (b, a) };
                        want.push(((g.id[i], g.id[j]), i as u32, j as u32));
                    }
                }
            }
            want.sort_unstable();
            assert!(want.len() > 2000, "{} pairs", want.len());
            let got: Vec<_> = (0..list.len())
                .map(|k| (list.key[k], list.i[k], list.j[k]))
                .collect();
            assert_eq!(got, want, "swap {swap}");
            for gi in 0..n {
                let e = &list.entries[list.start[gi] as usize..list.start[gi + 1] as usize];
                assert!(e.windows(2).all(|w| w[0] < w[1]));
                for &x in e {
                    let k = (x >> 1) as usize;
                    let side = if x & 1 == 0 { list.i[k] } else { list.j[k] };
                    assert_eq!(side as usize, gi);
                }
            }
            assert_eq!(list.entries.len(), 2 * list.len());
        }
    }
}
