//! The DEM step: pair-once grain-grain contacts with a fixed-order gather, grain-wall contacts
//! and predicted grain-grain impacts with time-of-impact sub-stepping of only the grains that
//! need it (`impact_substep`), symplectic-Euler (leapfrog) integration, contact events and the
//! grains' loads on the walls.

use crate::config::DemConfig;
use crate::contact::{ContactInput, ContactState, PreparedContact};
use crate::error::DemError;
use crate::events::{WallContactEvent, WallEventKind};
use crate::grains::Grains;
use crate::hertz::CONTACT_TIME_COEFF;
use crate::material::{
    DemMaterial, effective_modulus, effective_shear_modulus, pair_yield_pressure,
};
use crate::pair_history::PairHistory;
use crate::pair_list::PairList;
use crate::wall::{WallHit, WallRef};
use crate::wall_load::WallLoad;
use glam::DVec3;
use impact_substep::ImpactSet;
use rayon::prelude::*;
use std::collections::HashMap;

#[path = "impact_substep.rs"]
mod impact_substep;

#[path = "solver_state.rs"]
mod state;

#[path = "hertz_mindlin_pass.rs"]
mod hertz_mindlin_pass;
#[cfg(target_arch = "x86_64")]
#[path = "hertz_mindlin_simd.rs"]
mod hertz_mindlin_simd;
use hertz_mindlin_pass::FastLaw;
pub use state::{ColumnData, StateColumn, StateColumns, StateError};

/// Effective elastic properties of a material pair.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairProps {
    e_star: f64,
    g_star: f64,
    yield_pressure: Option<f64>,
    /// `contact::shear_root(e_star, g_star)`.
    shear_root: f64,
}

/// Force and torque parts of one grain pair: the force on grain i (grain j gets its negative)
/// and n x F_t (each grain's friction torque is minus its own radius times it). The rolling
/// torque on grain i (grain j gets its negative) is kept apart, written only when used.
#[derive(Debug, Clone, Copy, Default)]
struct PairForce {
    f: DVec3,
    nxf: DVec3,
}

/// The history of one grain-wall contact.
#[derive(Debug, Clone, Copy)]
struct WallContact {
    wall: u32,
    triangle: Option<u32>,
    point: DVec3,
    normal: DVec3,
    state: ContactState,
    slid: f64,
    impulse: f64,
    in_contact: f64,
}

/// What one step did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DemStepReport {
    /// Grain-wall contact events, ordered by grain index, then time.
    pub events: Vec<WallContactEvent>,
    /// Grain-grain contacts (touching pairs) at the start of the step.
    pub grain_contacts: usize,
    /// Candidate pairs in the Verlet list.
    pub candidate_pairs: usize,
    /// Grain-wall contacts touched during the step.
    pub wall_contacts: usize,
    /// The grain-grain step limit at the start of the step [s] (`f64::INFINITY` when none).
    pub dt_limit: f64,
    /// Grains that took more than one wall sub-step.
    pub substepped_grains: usize,
    /// Largest number of wall sub-steps of a grain.
    pub max_substeps: usize,
    /// True when the Verlet list was rebuilt this step.
    pub rebuilt: bool,
    /// Grains integrated by the time-of-impact sub-stepping of grain-grain impacts this step
    /// (the grains of predicted or ongoing fast impacts; all others took one step).
    pub impact_grains: usize,
    /// Sub-steps the impact grains took (0 when there were none).
    pub impact_substeps: usize,
    /// The grains' load on each wall (index as in the `walls` slice): mean force and torque
    /// about the world origin over the step; see `WallLoad`.
    pub wall_loads: Vec<WallLoad>,
}

/// The grain solver. Holds the contact histories; the grains themselves stay with the caller.
#[derive(Debug, Clone)]
pub struct DemSolver {
    config: DemConfig,
    contact: PreparedContact,
    materials: Vec<DemMaterial>,
    pair_props: Vec<PairProps>,
    /// The pair pass's fast path for the scene's law, when it is Hertz-Mindlin with
    /// viscoelastic or no damping (`hertz_mindlin_pass`).
    fast_law: Option<FastLaw>,
    rayleigh_per_radius: Vec<f64>,
    pairs: PairList,
    next_state: PairHistory,
    next_active: Vec<bool>,
    pair_force: Vec<PairForce>,
    pair_roll: Vec<DVec3>,
    wall_states: Vec<Vec<WallContact>>,
    wall_ids: Vec<u64>,
    wall_layout: Option<u64>,
    omega_scratch: Vec<DVec3>,
    /// Wall contact events of the last step per grain chunk (capacity hints for the next: a
    /// chunk of grains on a wall has far more than the average, and a list grown by doubling
    /// copies itself each time).
    events_hint: Vec<u32>,
    steps: u64,
}

/// The step-limit measure q = m*^2 / (R* E*^2 v_eq) of a pair, kept squared as the fraction
/// num/den so the per-pair work needs no division or square root; ordered by cross-multiplication.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Q2 {
    num: f64,
    den: f64,
}

impl Q2 {
    /// No limit.
    const NONE: Q2 = Q2 { num: 1.0, den: 0.0 };

    /// q^2 for effective mass [kg], radius [m], modulus [Pa] and m* v_eq^2 [J] (`mv2`).
    fn new(m_star: f64, r_star: f64, e_star: f64, mv2: f64) -> Q2 {
        if mv2.is_nan() || mv2 <= 0.0 {
            return Q2::NONE;
        }
        let a = m_star * m_star;
        let b = r_star * e_star * e_star;
        Q2 {
            num: a * a * m_star,
            den: b * b * mv2,
        }
    }

    /// The smaller of the two (the first on ties, so a fixed reduction order is deterministic).
    fn min(self, o: Q2) -> Q2 {
        if o.num * self.den < self.num * o.den {
            o
        } else {
            self
        }
    }

    /// True when this pair's own contact-time limit is below the step whose threshold
    /// `x10` = (dt / (contact_time_fraction c))^10 is given (q^2 < x10).
    fn exceeds(self, x10: f64) -> bool {
        self.den > 0.0 && self.num < x10 * self.den
    }

    /// q itself [s^5] (t_c = 2.868 q^(1/5)), infinite for `NONE`.
    fn q(self) -> f64 {
        if self.den > 0.0 {
            (self.num / self.den).sqrt()
        } else {
            f64::INFINITY
        }
    }
}

/// The walls of a step as the grain integrator reads them: each plane's speed, and when every
/// wall is a plane, the planes as (unit normal, offset n.point, speed, thickness or -1).
struct WallCtx {
    plane_speed: Vec<f64>,
    planes: Vec<FastPlane>,
    all_planes: bool,
    /// Largest plane speed [m/s] (0 without planes).
    max_plane_speed: f64,
    /// When every plane's normal is exactly +-x, +-y or +-z: per axis, the largest offset of
    /// the planes facing + and the largest facing - (-infinity where none), so "farther than
    /// `far` inside every face" is six subtractions and compares (see `inside_axis_planes`).
    axis_offsets: Option<[[f64; 3]; 2]>,
}

/// A plane wall reduced to what the free-flight test needs.
struct FastPlane {
    normal: DVec3,
    offset: f64,
    speed: f64,
    thickness: f64,
}

impl WallCtx {
    /// From walls whose plane normals are unit length.
    fn new(unit_walls: &[WallRef]) -> Self {
        let plane_speed = unit_walls
            .iter()
            .map(|w| match w {
                WallRef::Plane(p) => p.velocity.length(),
                WallRef::Mesh { .. } => 0.0,
            })
            .collect();
        let planes = unit_walls
            .iter()
            .filter_map(|w| match w {
                WallRef::Plane(p) => Some(FastPlane {
                    normal: p.normal,
                    offset: p.point.dot(p.normal),
                    speed: p.velocity.length(),
                    thickness: p.thickness.unwrap_or(-1.0),
                }),
                WallRef::Mesh { .. } => None,
            })
            .collect::<Vec<_>>();
        let all_planes = planes.len() == unit_walls.len();
        let max_plane_speed = planes.iter().map(|p| p.speed).fold(0.0, f64::max);
        let mut axis = [[f64::NEG_INFINITY; 3]; 2];
        let mut aligned = all_planes;
        for p in &planes {
            let n = p.normal;
            let k = match (n.x.abs() == 1.0, n.y.abs() == 1.0, n.z.abs() == 1.0) {
                (true, false, false) if n.y == 0.0 && n.z == 0.0 => 0,
                (false, true, false) if n.x == 0.0 && n.z == 0.0 => 1,
                (false, false, true) if n.x == 0.0 && n.y == 0.0 => 2,
                _ => {
                    aligned = false;
                    break;
                }
            };
            let side = usize::from(n[k] < 0.0);
            axis[side][k] = axis[side][k].max(p.offset);
        }
        Self {
            plane_speed,
            planes,
            all_planes,
            max_plane_speed,
            axis_offsets: aligned.then_some(axis),
        }
    }

    /// True when `x` [m] is at least `far` [m] inside every plane, each plane's signed distance
    /// x.n - offset computed exactly as the general test does (for n = +-e_k, x.n is +-x_k
    /// exactly, and x_k - offset falls as the offset grows, so the largest offset per side
    /// decides). False also when the planes are not all axis-aligned (the caller then tests
    /// each face).
    #[inline(always)]
    fn inside_axis_planes(&self, x: DVec3, far: f64) -> bool {
        let Some([pos, neg]) = self.axis_offsets else {
            return false;
        };
        (x.x - pos[0] >= far)
            & (x.y - pos[1] >= far)
            & (x.z - pos[2] >= far)
            & (-x.x - neg[0] >= far)
            & (-x.y - neg[1] >= far)
            & (-x.z - neg[2] >= far)
    }
}

/// The grain arrays the pair law reads, all cut to one common length `n` (the shortest; equal
/// for validated grains), so that inside an inlined pair loop one bounds check per grain index
/// covers every array.
#[derive(Clone, Copy)]
struct PairGrains<'a> {
    position: &'a [DVec3],
    velocity: &'a [DVec3],
    radius: &'a [f64],
    mass: &'a [f64],
    material: &'a [u16],
    /// Angular velocities [rad/s] when rotation is on.
    omega: Option<&'a [DVec3]>,
}

impl<'a> PairGrains<'a> {
    /// Views of `g`'s arrays; `omega` only when `rotation` is on and the grains have them.
    #[inline(always)]
    fn new(g: &'a Grains, rotation: bool) -> Self {
        let w = if rotation {
            g.angular_velocity.as_deref()
        } else {
            None
        };
        let n = g
            .position
            .len()
            .min(g.velocity.len())
            .min(g.radius.len())
            .min(g.mass.len())
            .min(g.material.len())
            .min(w.map_or(usize::MAX, <[DVec3]>::len));
        Self {
            position: &g.position[..n],
            velocity: &g.velocity[..n],
            radius: &g.radius[..n],
            mass: &g.mass[..n],
            material: &g.material[..n],
            omega: w.map(|w| &w[..n]),
        }
    }
}

/// What the pair pass learned of one pair.
#[derive(Debug, Clone, Copy)]
struct PairOutcome {
    /// Its step-limit measure (`Q2::NONE` when it does not limit the step).
    q: Q2,
    /// Rayleigh time if touching [s] (infinite otherwise).
    tr: f64,
    /// 1 when touching.
    touching: usize,
    /// True when the pair is left to the impact sub-stepper.
    impact: bool,
}

impl PairOutcome {
    const FREE: PairOutcome = PairOutcome {
        q: Q2::NONE,
        tr: f64::INFINITY,
        touching: 0,
        impact: false,
    };
    const IMPACT: PairOutcome = PairOutcome {
        impact: true,
        ..PairOutcome::FREE
    };
}

/// A pair's history at the last accepted step, as the pair pass reads it.
struct OldPair<'a> {
    /// It touched (`PairList::active`).
    was: bool,
    /// It was a sub-stepped impact (`PairList::local`).
    local: bool,
    /// Its tangential spring [m] (meaningful only when `was`).
    xi: &'a DVec3,
    /// Its onset speed and Thornton-Ning maxima, where kept.
    extra: Option<&'a [f64; 3]>,
}

/// Grains per work item of the grain pass (fixed, so the merge order never depends on threads).
const GRAIN_CHUNK: usize = 1024;

/// Pairs per work item of the pair pass.
const PAIR_CHUNK: usize = 4096;

/// What the grain pass needs to know of one grain besides its state.
struct GrainView {
    index: usize,
    id: u64,
    mass: f64,
    radius: f64,
    material: u16,
}

/// One grain's step summary (its events go straight into the chunk's list).
struct GrainOut {
    substeps: usize,
    wall_contacts: usize,
}

/// Ordered accumulation of the grain pass.
#[derive(Default)]
struct GrainAcc {
    events: Vec<WallContactEvent>,
    /// Per wall: impulse and angular impulse [N s, N m s] (divided by dt at the end).
    loads: Vec<WallLoad>,
    substepped: usize,
    max_substeps: usize,
    wall_contacts: usize,
}

impl GrainAcc {
    fn add(&mut self, o: GrainOut) {
        if o.substeps > 1 {
            self.substepped += 1;
        }
        self.max_substeps = self.max_substeps.max(o.substeps);
        self.wall_contacts += o.wall_contacts;
    }

    fn merge(&mut self, mut b: GrainAcc) {
        self.substepped += b.substepped;
        self.max_substeps = self.max_substeps.max(b.max_substeps);
        self.wall_contacts += b.wall_contacts;
        if self.loads.is_empty() {
            self.loads = b.loads;
        } else {
            for (a, o) in self.loads.iter_mut().zip(&b.loads) {
                a.add(o);
            }
        }
        if self.events.capacity() == 0 {
            self.events = b.events;
        } else {
            self.events.append(&mut b.events);
        }
    }
}

impl DemSolver {
    /// A solver for `materials` (grains and walls index into it) with `config`. Validates every
    /// material and setting and precomputes the damping coefficient.
    pub fn new(config: DemConfig, materials: Vec<DemMaterial>) -> Result<Self, DemError> {
        config.validate()?;
        for (k, m) in materials.iter().enumerate() {
            m.validate(k)?;
        }
        let contact = config.contact.prepare()?;
        let nm = materials.len();
        let mut pair_props = Vec::with_capacity(nm * nm);
        for a in &materials {
            for b in &materials {
                let (e_star, g_star) = (effective_modulus(a, b), effective_shear_modulus(a, b));
                pair_props.push(PairProps {
                    e_star,
                    g_star,
                    yield_pressure: pair_yield_pressure(a, b),
                    shear_root: crate::contact::shear_root(e_star, g_star),
                });
            }
        }
        let rayleigh_per_radius = materials
            .iter()
            .map(|m| crate::hertz::rayleigh_time(1.0, m))
            .collect();
        let fast_law = FastLaw::for_model(
            &config.contact,
            &contact,
            nm,
            pair_props
                .iter()
                .map(|p| (p.e_star, p.g_star, p.shear_root)),
        );
        Ok(Self {
            config,
            contact,
            materials,
            pair_props,
            fast_law,
            rayleigh_per_radius,
            pairs: PairList {
                state: PairHistory::for_model(&config.contact),
                ..PairList::default()
            },
            next_state: PairHistory::for_model(&config.contact),
            next_active: Vec::new(),
            pair_force: Vec::new(),
            pair_roll: Vec::new(),
            wall_states: Vec::new(),
            wall_ids: Vec::new(),
            wall_layout: None,
            omega_scratch: Vec::new(),
            events_hint: Vec::new(),
            steps: 0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &DemConfig {
        &self.config
    }

    /// The materials.
    pub fn materials(&self) -> &[DemMaterial] {
        &self.materials
    }

    #[inline(always)]
    fn props(&self, a: u16, b: u16) -> PairProps {
        // One material (the common case): no index arithmetic or bounds check per contact.
        if let [only] = self.pair_props.as_slice() {
            return *only;
        }
        self.pair_props[a as usize * self.materials.len() + b as usize]
    }

    /// Validates the grains and brings the Verlet list up to date for a step of `dt` [s] (0
    /// when unknown).
    fn prepare(&mut self, grains: &mut Grains, dt: f64) -> Result<bool, DemError> {
        if self.config.rotation && grains.angular_velocity.is_none() {
            grains.angular_velocity = Some(vec![DVec3::ZERO; grains.len()]);
        }
        // Every step: the arrays are public, so a caller may have changed any value in place.
        // One fused pass checks the values, finds the largest radius and whether a grain
        // outran its Verlet reach; the detailed check runs only to name a bad value.
        grains.validate_lengths()?;
        let nm = self.materials.len();
        let (ok, r_max, outran) = self.pairs.scan(grains, nm, self.pairs.skin, dt);
        if !ok {
            grains.validate(nm)?;
        }
        let skin = (self.config.skin * r_max).max(f64::MIN_POSITIVE);
        let p = &self.pairs;
        let stale = !p.valid
            || p.layout != grains.layout_version()
            || p.built_at.len() != grains.len()
            || p.skin != skin;
        if stale || outran {
            self.pairs.rebuild(grains, skin, dt)?;
            return Ok(true);
        }
        Ok(false)
    }

    /// The largest step [s] the current grain-grain contacts allow: `contact_time_fraction`
    /// times the Hertz contact time at each touching pair's equivalent normal speed (the speed
    /// whose impact reaches the current overlap: v_eq^2 = v_n^2 + 4/5 K delta^2.5/m*), and
    /// `rayleigh_fraction` times the Rayleigh time of grains in contact. Approaching pairs that
    /// are not yet touching do not limit the step: `step` predicts their impacts (swept spheres)
    /// and sub-steps only the grains involved, as it does for impacts still in progress and for
    /// wall contacts. `f64::INFINITY` when nothing limits it. A step at or below this value is
    /// always accepted.
    pub fn stable_dt(&mut self, grains: &mut Grains) -> Result<f64, DemError> {
        self.prepare(grains, 0.0)?;
        let pg = PairGrains::new(grains, false);
        let parts: Vec<(Q2, f64)> = (0..self.pairs.len())
            .collect::<Vec<usize>>()
            .par_chunks(PAIR_CHUNK)
            .map(|ks| {
                ks.iter().fold((Q2::NONE, f64::INFINITY), |acc, &k| {
                    let (i, j) = (self.pairs.i[k] as usize, self.pairs.j[k] as usize);
                    let local =
                        self.pairs.active[k] && self.pairs.local.get(k).copied().unwrap_or(false);
                    let r = grains.radius[i] + grains.radius[j];
                    let d2 = (grains.position[i] - grains.position[j]).length_squared();
                    if local || d2 >= r * r {
                        return acc;
                    }
                    let (q, tr) = self.pair_limit(&pg, i, j);
                    (acc.0.min(q), acc.1.min(tr))
                })
            })
            .collect();
        let (q, tr) = parts.into_iter().fold((Q2::NONE, f64::INFINITY), |a, b| {
            (a.0.min(b.0), a.1.min(b.1))
        });
        Ok(self.limit_from(q, tr))
    }

    fn limit_from(&self, q2_min: Q2, tr_min: f64) -> f64 {
        let q_min = q2_min.q();
        let mut limit = if q_min.is_finite() {
            self.config.contact_time_fraction * CONTACT_TIME_COEFF * q_min.powf(0.2)
        } else {
            f64::INFINITY
        };
        if let Some(fr) = self.config.rayleigh_fraction {
            limit = limit.min(fr * tr_min);
        }
        limit
    }

    /// (q^2 of `Q2`, Rayleigh time if touching) of a pair.
    fn pair_limit(&self, grains: &PairGrains, i: usize, j: usize) -> (Q2, f64) {
        let d = grains.position[i] - grains.position[j];
        let dist = d.length();
        let (ri, rj) = (grains.radius[i], grains.radius[j]);
        let overlap = ri + rj - dist;
        let n = if dist > 0.0 { d / dist } else { DVec3::Z };
        let vn = (grains.velocity[i] - grains.velocity[j]).dot(n);
        let p = self.props(grains.material[i], grains.material[j]);
        let r_star = ri * rj / (ri + rj);
        let m_star = grains.mass[i] * grains.mass[j] / (grains.mass[i] + grains.mass[j]);
        let mut mv2 = m_star * vn * vn;
        let mut tr = f64::INFINITY;
        if overlap > 0.0 {
            let k = 4.0 / 3.0 * p.e_star * r_star.sqrt();
            mv2 += 0.8 * k * overlap * overlap * overlap.sqrt();
            tr = self.rayleigh_pair(grains, i, j);
        } else if vn >= 0.0 {
            return (Q2::NONE, tr);
        }
        (Q2::new(m_star, r_star, p.e_star, mv2), tr)
    }

    /// The Rayleigh time per radius [s/m] when the step limit uses it and one material gives
    /// it (the pair loops then take c min(r_i, r_j) instead of `rayleigh_pair`).
    fn rayleigh_one(&self) -> Option<f64> {
        match (
            self.config.rayleigh_fraction,
            self.rayleigh_per_radius.as_slice(),
        ) {
            (Some(_), [c]) => Some(*c),
            _ => None,
        }
    }

    /// Smaller Rayleigh time of the two grains of a touching pair [s] (infinite when unused).
    #[inline(always)]
    fn rayleigh_pair(&self, g: &PairGrains, i: usize, j: usize) -> f64 {
        if self.config.rayleigh_fraction.is_none() {
            return f64::INFINITY;
        }
        // One material: min(c r_i, c r_j) = c min(r_i, r_j) bit for bit (c > 0, and rounding
        // is monotone), without the two table look-ups.
        if let [c] = self.rayleigh_per_radius.as_slice() {
            return *c * g.radius[i].min(g.radius[j]);
        }
        (self.rayleigh_per_radius[g.material[i] as usize] * g.radius[i])
            .min(self.rayleigh_per_radius[g.material[j] as usize] * g.radius[j])
    }

    fn check_initial_overlaps(&self, grains: &Grains) -> Result<(), DemError> {
        for k in 0..self.pairs.len() {
            let (i, j) = (self.pairs.i[k] as usize, self.pairs.j[k] as usize);
            let (ri, rj) = (grains.radius[i], grains.radius[j]);
            let overlap = ri + rj - (grains.position[i] - grains.position[j]).length();
            let fraction = overlap / ri.min(rj);
            if fraction > self.config.max_initial_overlap {
                return Err(DemError::InitialOverlap {
                    id_a: grains.id[i],
                    id_b: grains.id[j],
                    fraction,
                    allowed: self.config.max_initial_overlap,
                });
            }
        }
        Ok(())
    }

    fn remap_wall_states(&mut self, grains: &Grains) {
        if self.wall_layout == Some(grains.layout_version())
            && self.wall_states.len() == grains.len()
        {
            return;
        }
        let mut old: HashMap<u64, Vec<WallContact>> = HashMap::new();
        for (id, st) in self.wall_ids.iter().zip(self.wall_states.drain(..)) {
            if !st.is_empty() {
                old.insert(*id, st);
            }
        }
        self.wall_states = grains
            .id
            .iter()
            .map(|id| old.remove(id).unwrap_or_default())
            .collect();
        self.wall_ids = grains.id.clone();
        self.wall_layout = Some(grains.layout_version());
    }

    /// Advances the grains by `dt` [s] from `time` [s]: grain-grain contacts, walls, gravity and
    /// `external_force` (N per grain, or an empty slice for none). Rejects a `dt` above the
    /// grain-grain limit (`stable_dt`) with that limit, leaving grains and histories untouched.
    pub fn step(
        &mut self,
        grains: &mut Grains,
        walls: &[WallRef],
        external_force: &[DVec3],
        time: f64,
        dt: f64,
    ) -> Result<DemStepReport, DemError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DemError::BadStep { dt });
        }
        let n = grains.len();
        if !external_force.is_empty() && external_force.len() != n {
            return Err(DemError::ExternalForceLength {
                len: external_force.len(),
                grains: n,
            });
        }
        for (k, w) in walls.iter().enumerate() {
            w.validate(k)?;
            if w.material() as usize >= self.materials.len() {
                return Err(DemError::UnknownMaterial {
                    index: k,
                    what: "wall",
                    material: w.material(),
                    available: self.materials.len(),
                });
            }
        }
        let rebuilt = self.prepare(grains, dt)?;
        if self.steps == 0 {
            self.check_initial_overlaps(grains)?;
        }
        self.remap_wall_states(grains);

        // Pair pass: forces and new histories into scratch buffers (committed only if the step
        // is accepted), limits reduced; fixed chunks, each a plain loop.
        let np = self.pairs.len();
        // `local` may be shorter than the list (missing entries read as false).
        self.pairs.local.resize(np, false);
        self.next_state.resize(np);
        self.next_active.resize(np, false);
        self.pair_force.resize(np, PairForce::default());
        self.pair_roll.resize(np, DVec3::ZERO);
        let mut next_state = std::mem::take(&mut self.next_state);
        let mut next_active = std::mem::take(&mut self.next_active);
        let mut pair_force = std::mem::take(&mut self.pair_force);
        let mut pair_roll = std::mem::take(&mut self.pair_roll);
        let x10 = (dt / (self.config.contact_time_fraction * CONTACT_TIME_COEFF)).powi(10);
        let (q_min, tr_min, touching, impacts, any_local) = {
            let this = &*self;
            let g = &*grains;
            // The extra histories (onset speed, Thornton-Ning maxima) only where kept.
            let mut extra: Vec<Option<&mut [[f64; 3]]>> = if next_state.keep_extra {
                next_state.extra.chunks_mut(PAIR_CHUNK).map(Some).collect()
            } else {
                (0..np.div_ceil(PAIR_CHUNK)).map(|_| None).collect()
            };
            let parts: Vec<(Q2, f64, usize, Vec<u32>, bool)> = next_state
                .xi
                .par_chunks_mut(PAIR_CHUNK)
                .zip(extra.par_iter_mut())
                .zip(pair_force.par_chunks_mut(PAIR_CHUNK))
                .zip(next_active.par_chunks_mut(PAIR_CHUNK))
                .zip(pair_roll.par_chunks_mut(PAIR_CHUNK))
                .enumerate()
                .map(|(c, ((((xc, ec), fc), ac), rc))| {
                    let g = PairGrains::new(g, this.config.rotation);
                    let lo = c * PAIR_CHUNK;
                    if let Some(law) = &this.fast_law {
                        // The common law on f64 components (bit-identical to the loop below).
                        #[cfg(target_arch = "x86_64")]
                        let hi = lo + xc.len();
                        let (pi, pj) = (&this.pairs.i[lo..hi], &this.pairs.j[lo..hi]);
                        if let Some(c) = law
                            .simd
                            .then(|| law.uniform_pair(g.material, pi, pj))
                            .flatten()
                        {
                            // SAFETY: `law.simd` is set only where the CPU reported AVX2
                            // (`FastLaw::for_model`), the one requirement of the entry point.
                            #[allow(unsafe_code)]
                            return unsafe {
                                match (g.omega.is_some(), law.visco()) {
                                    (true, true) => this.hertz_mindlin_simd::<true, true>(
                                        &g, law, c, lo, xc, fc, ac, dt, x10,
                                    ),
                                    (true, false) => this.hertz_mindlin_simd::<true, false>(
                                        &g, law, c, lo, xc, fc, ac, dt, x10,
                                    ),
                                    (false, true) => this.hertz_mindlin_simd::<false, true>(
                                        &g, law, c, lo, xc, fc, ac, dt, x10,
                                    ),
                                    (false, false) => this.hertz_mindlin_simd::<false, false>(
                                        &g, law, c, lo, xc, fc, ac, dt, x10,
                                    ),
                                }
                            };
                        }
                        return match (g.omega.is_some(), law.visco()) {
                            (true, true) => this.hertz_mindlin_chunk::<true, true>(
                                &g, law, lo, xc, fc, ac, dt, x10,
                            ),
                            (true, false) => this.hertz_mindlin_chunk::<true, false>(
                                &g, law, lo, xc, fc, ac, dt, x10,
                            ),
                            (false, true) => this.hertz_mindlin_chunk::<false, true>(
                                &g, law, lo, xc, fc, ac, dt, x10,
                            ),
                            (false, false) => this.hertz_mindlin_chunk::<false, false>(
                                &g, law, lo, xc, fc, ac, dt, x10,
                            ),
                        };
                    }
                    // This chunk's pairs and old histories as slices zipped with the outputs:
                    // no bounds check per pair.
                    let hi = lo + xc.len();
                    let p = &this.pairs;
                    let old_extra = p.state.extra.get(lo..hi);
                    let slots = p.i[lo..hi]
                        .iter()
                        .zip(&p.j[lo..hi])
                        .zip(&p.active[lo..hi])
                        .zip(&p.local[lo..hi])
                        .zip(&p.state.xi[lo..hi]);
                    let mut acc = (Q2::NONE, f64::INFINITY, 0usize, Vec::new(), false);
                    let outs = xc.iter_mut().zip(fc).zip(ac).zip(rc);
                    for (o, ((((xi, pf), act), roll), ((((&i, &j), &was), &local), old_xi))) in
                        outs.zip(slots).enumerate()
                    {
                        let old = OldPair {
                            was,
                            local,
                            xi: old_xi,
                            extra: old_extra.and_then(|e| e.get(o)),
                        };
                        let ex = ec.as_deref_mut().map(|e| &mut e[o]);
                        let (i, j) = (i as usize, j as usize);
                        let r = this.eval_pair(&g, i, j, &old, xi, ex, pf, act, roll, dt, x10);
                        acc.0 = acc.0.min(r.q);
                        acc.1 = acc.1.min(r.tr);
                        acc.2 += r.touching;
                        if r.impact {
                            acc.3.push((lo + o) as u32);
                        }
                        // Any pair flagged local (was `local.iter().any()`, a pass of its own).
                        acc.4 |= local;
                    }
                    acc
                })
                .collect();
            let mut total = (Q2::NONE, f64::INFINITY, 0usize, Vec::new(), false);
            for (q, tr, t, mut imp, loc) in parts {
                total.0 = total.0.min(q);
                total.1 = total.1.min(tr);
                total.2 += t;
                total.3.append(&mut imp);
                total.4 |= loc;
            }
            total
        };
        let limit = self.limit_from(q_min, tr_min);
        if dt > limit {
            self.next_state = next_state;
            self.next_active = next_active;
            self.pair_force = pair_force;
            self.pair_roll = pair_roll;
            return Err(DemError::StepTooLarge { dt, limit });
        }
        // Commit the new histories; the old ones stay in the scratch buffers until the impact
        // pass (which restarts its pairs from them) is done.
        std::mem::swap(&mut self.pairs.state, &mut next_state);
        std::mem::swap(&mut self.pairs.active, &mut next_active);
        let (old_state, old_active) = (next_state, next_active);
        // Grains of predicted impacts: integrated by `substep_impacts`, skipped below.
        let impact_set = ImpactSet::new(&self.pairs, &impacts, n);

        // Grain pass: gather pair forces in fixed order, then walls with sub-steps, written in
        // place; events are concatenated in grain order (ordered reduction).
        let mut wall_states = std::mem::take(&mut self.wall_states);
        let unit_walls: Vec<WallRef> = walls.iter().map(|w| w.with_unit_normal()).collect();
        let wall_ctx = WallCtx::new(&unit_walls);
        let mut omega_scratch = std::mem::take(&mut self.omega_scratch);
        let rotation = self.config.rotation;
        // Each chunk's event list starts with room for its last step's events plus an eighth
        // (a capacity only; no result depends on it).
        let (chunk_events, acc) = {
            let this = &*self;
            let pf = &pair_force;
            let pr = &pair_roll;
            let rolling = rotation && self.config.contact.rolling.is_some();
            let Grains {
                id,
                position,
                velocity,
                radius,
                mass,
                material,
                angular_velocity,
                ..
            } = grains;
            let omega: &mut [DVec3] = match angular_velocity {
                Some(w) if rotation => w.as_mut_slice(),
                _ => {
                    omega_scratch.resize(n, DVec3::ZERO);
                    omega_scratch.as_mut_slice()
                }
            };
            let (id, radius, mass, material) = (&*id, &*radius, &*mass, &*material);
            // Fixed chunks of grains, each a plain loop; chunk results merged in order.
            let parts: Vec<Result<GrainAcc, DemError>> = wall_states
                .par_chunks_mut(GRAIN_CHUNK)
                .zip(position.par_chunks_mut(GRAIN_CHUNK))
                .zip(velocity.par_chunks_mut(GRAIN_CHUNK))
                .zip(omega.par_chunks_mut(GRAIN_CHUNK))
                .enumerate()
                .map(|(c, (((wsc, xc), vc), wc))| {
                    let mut acc = GrainAcc {
                        // Room for as many events per grain as the last step's average.
                        events: Vec::with_capacity({
                            let h = this.events_hint.get(c).map_or(0, |&h| h as usize);
                            h + h / 8
                        }),
                        loads: vec![WallLoad::default(); walls.len()],
                        ..Default::default()
                    };
                    let mut hits = Vec::new();
                    // Touch the first wall contact of every grain of the chunk that has one:
                    // their heap blocks are scattered, and loads issued back to back overlap
                    // their cache misses, so the grain loop below finds them cached. Nothing
                    // depends on the value.
                    for s in wsc.iter() {
                        if let Some(c) = s.first() {
                            // The whole record (it spans three cache lines).
                            std::hint::black_box(*c);
                        }
                    }
                    // This chunk's grain values and CSR offsets as slices zipped with the
                    // outputs (no bounds check per grain).
                    let lo = c * GRAIN_CHUNK;
                    let hi = lo + xc.len();
                    let per = id[lo..hi]
                        .iter()
                        .zip(&mass[lo..hi])
                        .zip(&radius[lo..hi])
                        .zip(&material[lo..hi])
                        .zip(this.pairs.start[lo..=hi].windows(2));
                    let outs = wsc.iter_mut().zip(xc).zip(vc).zip(wc);
                    for (o, ((((ws, x), v), w), ((((&gid, &m), &r), &mat), se))) in
                        outs.zip(per).enumerate()
                    {
                        let i = lo + o;
                        if impact_set.contains(i) {
                            continue;
                        }
                        let entries = &this.pairs.entries[se[0] as usize..se[1] as usize];
                        let act = &this.pairs.active;
                        let (mut f, t) = match (rolling, rotation) {
                            (true, _) => gather_pair_forces::<true, true>(entries, pf, pr, act, r),
                            (false, true) => {
                                gather_pair_forces::<true, false>(entries, pf, pr, act, r)
                            }
                            (false, false) => {
                                gather_pair_forces::<false, false>(entries, pf, pr, act, r)
                            }
                        };
                        if let Some(ext) = external_force.get(i) {
                            f += *ext;
                        }
                        f += m * this.config.gravity;
                        let gv = GrainView {
                            index: i,
                            id: gid,
                            mass: m,
                            radius: r,
                            material: mat,
                        };
                        let out = this.advance_grain(
                            &gv,
                            x,
                            v,
                            w,
                            ws,
                            &unit_walls,
                            &wall_ctx,
                            f,
                            t,
                            time,
                            dt,
                            &mut acc.events,
                            &mut acc.loads,
                            &mut hits,
                        )?;
                        acc.add(out);
                    }
                    Ok(acc)
                })
                .collect();
            // All chunks' events in one vector reserved once (each chunk's copied once).
            let n_events = parts
                .iter()
                .map(|p| p.as_ref().map_or(0, |a| a.events.len()))
                .sum();
            let mut total = GrainAcc {
                events: Vec::with_capacity(n_events),
                ..GrainAcc::default()
            };
            let chunk_events: Vec<u32> = parts
                .iter()
                .map(|p| p.as_ref().map_or(0, |a| a.events.len() as u32))
                .collect();
            let mut first_err = None;
            for p in parts {
                match p {
                    Ok(a) => total.merge(a),
                    Err(e) => {
                        first_err.get_or_insert(e);
                    }
                }
            }
            let acc = match first_err {
                Some(e) => Err(e),
                None => Ok(total),
            };
            (chunk_events, acc)
        };
        self.events_hint = chunk_events;
        let mut acc = match acc {
            Ok(a) => a,
            Err(e) => {
                self.wall_states = wall_states;
                self.omega_scratch = omega_scratch;
                self.pair_force = pair_force;
                self.pair_roll = pair_roll;
                self.next_state = old_state;
                self.next_active = old_active;
                return Err(e);
            }
        };
        if acc.loads.is_empty() {
            acc.loads = vec![WallLoad::default(); walls.len()];
        }
        // Impact pass: the predicted impacts' grains, sub-stepped on their own (sequential).
        let mut impact_substeps = 0;
        let outcome = if impact_set.is_empty() {
            Ok(None)
        } else {
            let first_event = acc.events.len();
            let r = self.substep_impacts(
                &impact_set,
                grains,
                &mut wall_states,
                &unit_walls,
                &wall_ctx,
                external_force,
                &pair_force,
                &pair_roll,
                &old_state,
                &old_active,
                time,
                dt,
                &mut acc,
            );
            if acc.events.len() > first_event {
                // Keep events ordered by grain index, then time (stable sort).
                acc.events.sort_by_key(|e| e.grain_index);
            }
            r.map(Some)
        };
        self.wall_states = wall_states;
        self.omega_scratch = omega_scratch;
        self.pair_force = pair_force;
        self.pair_roll = pair_roll;
        self.next_state = old_state;
        self.next_active = old_active;
        let outcome = outcome?;
        if any_local || outcome.is_some() {
            self.pairs.local.clear();
            self.pairs.local.resize(np, false);
        }
        if let Some(o) = outcome {
            impact_substeps = o.substeps;
            for (&k, (st, act)) in impact_set.pairs.iter().zip(o.states) {
                self.pairs.state.set(k, &st);
                self.pairs.active[k] = act;
                self.pairs.local[k] = act;
            }
        }
        let inv_dt = 1.0 / dt;
        let report = DemStepReport {
            events: acc.events,
            grain_contacts: touching,
            candidate_pairs: np,
            wall_contacts: acc.wall_contacts,
            dt_limit: limit,
            substepped_grains: acc.substepped,
            max_substeps: acc.max_substeps,
            rebuilt,
            impact_grains: impact_set.grains.len(),
            impact_substeps,
            wall_loads: acc
                .loads
                .iter()
                .map(|l| WallLoad {
                    force: l.force * inv_dt,
                    torque: l.torque * inv_dt,
                })
                .collect(),
        };
        self.steps += 1;
        Ok(report)
    }

    /// Evaluates the pair of grains `i` and `j` (its history at the last step `old`) at the
    /// start of a step of `dt` [s]; returns its `PairOutcome`.
    /// A pair is an impact (left to `substep_impacts`) when it is not touching but can touch
    /// within the step at a speed whose contact-time limit is below `dt`, or when it is a
    /// touching impact that was sub-stepped at the last step (`PairList::local`) and still needs
    /// a step below `dt`; `x10` is (dt / (contact_time_fraction c))^10, the threshold on q^2.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn eval_pair(
        &self,
        g: &PairGrains,
        i: usize,
        j: usize,
        old: &OldPair,
        xi_out: &mut DVec3,
        extra_out: Option<&mut [f64; 3]>,
        pf: &mut PairForce,
        act: &mut bool,
        roll_out: &mut DVec3,
        dt: f64,
        x10: f64,
    ) -> PairOutcome {
        let d = g.position[i] - g.position[j];
        let (ri, rj) = (g.radius[i], g.radius[j]);
        let sum = ri + rj;
        let dist2 = d.length_squared();
        if dist2 >= sum * sum {
            // Not touching: the flag and a zero force are written (the state is ignored when
            // unset; the zero force lets the gather add every pair without a branch).
            *act = false;
            *pf = PairForce::default();
            return self.eval_apart(g, i, j, d, dist2, dt, x10);
        }
        let was = old.was;
        let mut st = if was {
            // As `PairHistory::get`: fields not kept read as zero.
            let [impact_speed, delta_max, f_max] = old.extra.copied().unwrap_or([0.0; 3]);
            ContactState {
                xi: *old.xi,
                impact_speed,
                delta_max,
                f_max,
                active: true,
            }
        } else {
            ContactState::default()
        };
        *act = true;
        let local = was && old.local;
        let (q, f) = self.eval_touching(g, i, j, &mut st, roll_out, dt);
        *xi_out = st.xi;
        if let Some(e) = extra_out {
            *e = [st.impact_speed, st.delta_max, st.f_max];
        }
        *pf = f;
        let tr = self.rayleigh_pair(g, i, j);
        if local && (q.exceeds(x10) || self.config.rayleigh_fraction.is_some_and(|fr| dt > fr * tr))
        {
            return PairOutcome {
                touching: 1,
                ..PairOutcome::IMPACT
            };
        }
        PairOutcome {
            q,
            tr,
            touching: 1,
            impact: false,
        }
    }

    /// `eval_pair` for grains `i` and `j` that are apart (`d` = x_i - x_j, `dist2` = |d|^2 at
    /// or above the squared radius sum): free unless they can touch within the step, an impact
    /// when they can at a speed whose contact-time limit is below `dt`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn eval_apart(
        &self,
        g: &PairGrains,
        i: usize,
        j: usize,
        d: DVec3,
        dist2: f64,
        dt: f64,
        x10: f64,
    ) -> PairOutcome {
        let sum = g.radius[i] + g.radius[j];
        // Not touching: it matters only if it can touch within this step.
        let dvd = (g.velocity[i] - g.velocity[j]).dot(d);
        if dvd >= 0.0 {
            return PairOutcome::FREE;
        }
        let dist = dist2.sqrt();
        let v_app = -dvd / dist;
        if dist - sum > v_app * dt {
            return PairOutcome::FREE;
        }
        let (q, tr) = self.pair_limit(g, i, j);
        if q.exceeds(x10) {
            return PairOutcome::IMPACT;
        }
        PairOutcome {
            q,
            tr,
            touching: 0,
            impact: false,
        }
    }

    /// The contact of touching grains i and j over `dt` [s]: advances `st`, returns the step
    /// limit measure and the pair force (and writes the rolling torque on grain i to `roll_out`
    /// when rolling resistance is on).
    #[inline(always)]
    fn eval_touching(
        &self,
        g: &PairGrains,
        i: usize,
        j: usize,
        st: &mut ContactState,
        roll_out: &mut DVec3,
        dt: f64,
    ) -> (Q2, PairForce) {
        let d = g.position[i] - g.position[j];
        let (ri, rj) = (g.radius[i], g.radius[j]);
        let sum = ri + rj;
        let dist = d.length();
        let n = if dist > 0.0 {
            d * (1.0 / dist)
        } else {
            DVec3::Z
        };
        let dv = g.velocity[i] - g.velocity[j];
        let mut rel = dv;
        let omega = g.omega;
        if let Some(w) = omega {
            rel -= (ri * w[i] + rj * w[j]).cross(n);
        }
        let p = self.props(g.material[i], g.material[j]);
        let (mi, mj) = (g.mass[i], g.mass[j]);
        // R* and m* with one division.
        let msum = mi + mj;
        let inv = 1.0 / (sum * msum);
        let input = ContactInput {
            normal: n,
            overlap: sum - dist,
            rel_velocity: rel,
            r_star: ri * rj * msum * inv,
            m_star: mi * mj * sum * inv,
            e_star: p.e_star,
            g_star: p.g_star,
            yield_pressure: p.yield_pressure,
        };
        let out = self.contact.evaluate_with(&input, st, dt, p.shear_root);
        // Step limit (as in `pair_limit`, from the values at hand).
        let vn = dv.dot(n);
        let q = Q2::new(
            input.m_star,
            input.r_star,
            p.e_star,
            input.m_star * vn * vn + 2.0 * out.hertz_energy,
        );
        let mut pf = PairForce {
            f: out.force,
            nxf: DVec3::ZERO,
        };
        if let Some(w) = omega {
            pf.nxf = n.cross(out.tangential);
            if let Some(roll) = self.config.contact.rolling {
                let wr = w[i] - w[j];
                let l = wr.length();
                *roll_out = if l > 0.0 {
                    -roll.coefficient * out.normal_force * input.r_star * (wr / l)
                } else {
                    DVec3::ZERO
                };
            }
        }
        (q, pf)
    }

    /// Integrates grain `i` over `dt` with the non-wall force `f` [N] and torque `t` [N m] held
    /// constant, sub-stepping only while a wall is near: each sub-step is limited by the Hertz
    /// contact time at the current wall contact speed, and a free grain near a wall advances at
    /// most to the point where it could first touch it (conservative advancement), so no grain
    /// passes through a wall however fast it moves. The free-flight case (no wall contact to
    /// continue, no wall within reach of the step) is inlined; the rest is `advance_near_walls`.
    #[inline(always)]
    fn advance_grain(
        &self,
        gv: &GrainView,
        x_out: &mut DVec3,
        v_out: &mut DVec3,
        w_out: &mut DVec3,
        states: &mut Vec<WallContact>,
        walls: &[WallRef],
        ctx: &WallCtx,
        f: DVec3,
        t: DVec3,
        time: f64,
        dt: f64,
        events: &mut Vec<WallContactEvent>,
        loads: &mut [WallLoad],
        hits: &mut Vec<(usize, WallHit)>,
    ) -> Result<GrainOut, DemError> {
        let m = gv.mass;
        let r = gv.radius;
        let inertia = 0.4 * m * r * r;
        let x = *x_out;
        let mut v = *v_out;
        let rotation = self.config.rotation;
        let w = if rotation { *w_out } else { DVec3::ZERO };
        let a_other = f / m;
        let alpha_other = t / inertia;
        // Fast path: no wall contact to continue and no plane within reach of this step.
        if states.is_empty() {
            let clear = if ctx.all_planes {
                // First a bound for every face at once: |v.n| <= |v|_1 (unit normals), so a
                // grain this far inside every face is clear with one dot product per face;
                // otherwise the face's own test below decides (the same answer whenever the
                // bound holds, since the bound is never below the face's own motion).
                let l1 = |a: DVec3| a.x.abs() + a.y.abs() + a.z.abs();
                let bound = (l1(v) + l1(a_other) * dt + ctx.max_plane_speed) * dt * 1.000_001;
                let far = r + 1e-12 * r + bound;
                ctx.inside_axis_planes(x, far)
                    || ctx.planes.iter().all(|p| {
                        let s = x.dot(p.normal) - p.offset;
                        if s >= far {
                            return true;
                        }
                        // The step moves the centre along the normal by (v.n + a.n dt) dt: bound
                        // the motion towards each face by its approaching parts.
                        let (vn, an) = (v.dot(p.normal), a_other.dot(p.normal));
                        let margin = r + 1e-12 * r;
                        let toward =
                            ((-vn).max(0.0) + (-an).max(0.0) * dt + p.speed) * dt * 1.000_001;
                        s >= margin + toward
                            || (p.thickness >= 0.0 && {
                                let away =
                                    (vn.max(0.0) + an.max(0.0) * dt + p.speed) * dt * 1.000_001;
                                -p.thickness - s >= margin + away
                            })
                    })
            } else {
                walls
                    .iter()
                    .zip(&ctx.plane_speed)
                    .all(|(wall, ws)| match wall {
                        WallRef::Plane(p) => {
                            // The step moves the centre along the normal by (v.n + a.n dt) dt: bound
                            // the motion towards each face by its approaching parts.
                            let (vn, an) = (v.dot(p.normal), a_other.dot(p.normal));
                            let margin = r + 1e-12 * r;
                            let toward =
                                ((-vn).max(0.0) + (-an).max(0.0) * dt + ws) * dt * 1.000_001;
                            let s = (x - p.point).dot(p.normal);
                            match p.thickness {
                                None => s >= margin + toward,
                                Some(th) => {
                                    let away =
                                        (vn.max(0.0) + an.max(0.0) * dt + ws) * dt * 1.000_001;
                                    s >= margin + toward || -th - s >= margin + away
                                }
                            }
                        }
                        WallRef::Mesh { body, .. } => {
                            // Clear when the body's bounding box (body frame) is out of reach.
                            let (lo, hi) = body.mesh.bounding_box();
                            let speed = v.length() + a_other.length() * dt;
                            let reach = r
                                + (speed + body.point_velocity(x).length()) * dt * 1.000_001
                                + 1e-12 * r;
                            let pb = body.to_body(x);
                            let out = (lo - pb).max(DVec3::ZERO).max(pb - hi);
                            out.length_squared() >= reach * reach
                        }
                    })
            };
            if clear {
                v += a_other * dt;
                *v_out = v;
                *x_out = x + v * dt;
                if rotation {
                    *w_out = w + alpha_other * dt;
                }
                return Ok(GrainOut {
                    substeps: 1,
                    wall_contacts: 0,
                });
            }
        }
        self.advance_near_walls(
            gv, x_out, v_out, w_out, states, walls, ctx, f, t, time, dt, events, loads, hits,
        )
    }

    /// `advance_grain` for a grain with a wall contact or a wall within reach of the step.
    #[inline(never)]
    fn advance_near_walls(
        &self,
        gv: &GrainView,
        x_out: &mut DVec3,
        v_out: &mut DVec3,
        w_out: &mut DVec3,
        states: &mut Vec<WallContact>,
        walls: &[WallRef],
        ctx: &WallCtx,
        f: DVec3,
        t: DVec3,
        time: f64,
        dt: f64,
        events: &mut Vec<WallContactEvent>,
        loads: &mut [WallLoad],
        hits: &mut Vec<(usize, WallHit)>,
    ) -> Result<GrainOut, DemError> {
        let m = gv.mass;
        let r = gv.radius;
        let i = gv.index;
        let inertia = 0.4 * m * r * r;
        let mut x = *x_out;
        let mut v = *v_out;
        let rotation = self.config.rotation;
        let mut w = if rotation { *w_out } else { DVec3::ZERO };
        let a_other = f / m;
        let alpha_other = t / inertia;
        for s in states.iter_mut() {
            s.slid = 0.0;
            s.impulse = 0.0;
            s.in_contact = 0.0;
        }
        let mut touched = 0usize;
        let mut elapsed = 0.0;
        let mut substeps = 0usize;
        let frac = self.config.contact_time_fraction;
        let gm = gv.material;
        while elapsed < dt {
            let remaining = dt - elapsed;
            hits.clear();
            let speed = v.length() + a_other.length() * remaining;
            let mut dt_s = remaining;
            for (k, wall) in walls.iter().enumerate() {
                let wall_speed = match wall {
                    WallRef::Plane(_) => ctx.plane_speed[k],
                    WallRef::Mesh { body, .. } => body.point_velocity(x).length(),
                };
                let reach = r + (speed + wall_speed) * remaining * 1.000_001 + 1e-12 * r;
                // A plain plane out of reach is passed over on its distance alone (the test of
                // `nearest_unit`, operation for operation), before any hit is built.
                if let WallRef::Plane(pw) = wall
                    && pw.thickness.is_none()
                    && (x - pw.point).dot(pw.normal).partial_cmp(&reach)
                        != Some(std::cmp::Ordering::Less)
                {
                    continue;
                }
                let Some(hit) = wall.nearest_unit(x, reach) else {
                    continue;
                };
                let p = self.props(gm, wall.material());
                let overlap = r - hit.distance;
                // frac t_c < dt_s  <=>  (dt_s / (frac c))^5 r E*^2 v < m^2, tested without
                // a power; the fifth root is taken only where the contact time limits.
                let lim = frac * CONTACT_TIME_COEFF;
                let x = dt_s / lim;
                let x2 = x * x;
                let x5 = x2 * x2 * x * r * p.e_star * p.e_star;
                if overlap > 0.0 {
                    let vn = (v - hit.velocity).dot(hit.normal);
                    let kk = 4.0 / 3.0 * p.e_star * r.sqrt();
                    let v2 = vn * vn + 0.8 * kk * overlap * overlap * overlap.sqrt() / m;
                    if v2 > 0.0 {
                        let ve = v2.sqrt();
                        if x5 * ve > m * m {
                            let tc = (m * m / (r * p.e_star * p.e_star * ve)).powf(0.2);
                            dt_s = dt_s.min(lim * tc);
                        }
                    }
                } else {
                    let closing = speed + wall_speed;
                    if closing > 0.0 {
                        let gap = -overlap;
                        if gap < closing * dt_s {
                            let step = if x5 * closing > m * m {
                                lim * (m * m / (r * p.e_star * p.e_star * closing)).powf(0.2)
                            } else {
                                dt_s
                            };
                            dt_s = dt_s.min((gap / closing).max(step));
                        }
                    }
                }
                hits.push((k, hit));
            }
            if remaining - dt_s <= 1e-12 * dt {
                dt_s = remaining;
            }
            let now = time + elapsed;
            // Close contacts whose wall is gone or no longer overlapping.
            let mut idx = 0;
            while idx < states.len() {
                let wk = states[idx].wall as usize;
                let still = hits.iter().any(|(k, h)| *k == wk && h.distance < r);
                if still {
                    idx += 1;
                    continue;
                }
                let s = states.remove(idx);
                let hv = walls[wk].velocity_at(s.point);
                push_end_events(events, &s, gv, now, v - hv);
            }
            let (mut fw, mut tw) = (DVec3::ZERO, DVec3::ZERO);
            for (k, hit) in hits.iter() {
                let overlap = r - hit.distance;
                if overlap <= 0.0 {
                    continue;
                }
                let wall = &walls[*k];
                let pos = match states.iter().position(|s| s.wall as usize == *k) {
                    Some(p) => p,
                    None => {
                        touched += 1;
                        events.push(WallContactEvent {
                            kind: WallEventKind::Onset,
                            grain_id: gv.id,
                            grain_index: i,
                            body: *k,
                            triangle: hit.triangle,
                            time: now,
                            point: hit.point,
                            relative_velocity: v - hit.velocity,
                            normal: hit.normal,
                            mass: m,
                            radius: r,
                        });
                        states.push(WallContact {
                            wall: *k as u32,
                            triangle: hit.triangle,
                            point: hit.point,
                            normal: hit.normal,
                            state: ContactState::default(),
                            slid: 0.0,
                            impulse: 0.0,
                            in_contact: 0.0,
                        });
                        states.len() - 1
                    }
                };
                let p = self.props(gm, wall.material());
                let n = hit.normal;
                let mut rel = v - hit.velocity;
                if rotation {
                    rel -= (r * w).cross(n);
                }
                let input = ContactInput {
                    normal: n,
                    overlap,
                    rel_velocity: rel,
                    r_star: r,
                    m_star: m,
                    e_star: p.e_star,
                    g_star: p.g_star,
                    yield_pressure: p.yield_pressure,
                };
                let s = &mut states[pos];
                let out = self
                    .contact
                    .evaluate_with(&input, &mut s.state, dt_s, p.shear_root);
                s.triangle = hit.triangle;
                s.point = hit.point;
                s.normal = n;
                s.slid += out.slip;
                s.impulse += out.normal_force * dt_s;
                s.in_contact += dt_s;
                fw += out.force;
                // Torque of this contact on the grain about its centre.
                let mut tc = -r * n.cross(out.tangential);
                if rotation && let Some(roll) = self.config.contact.rolling {
                    let w_wall = match wall {
                        WallRef::Plane(_) => DVec3::ZERO,
                        WallRef::Mesh { body, .. } => body.angular_velocity,
                    };
                    let wr = w - w_wall;
                    let l = wr.length();
                    if l > 0.0 {
                        tc -= roll.coefficient * out.normal_force * r * (wr / l);
                    }
                }
                if rotation {
                    tw += tc;
                }
                if let Some(load) = loads.get_mut(*k) {
                    load.add_reaction(x, out.force, tc, dt_s);
                }
            }
            v += (a_other + fw / m) * dt_s;
            x += v * dt_s;
            if rotation {
                w += (alpha_other + tw / inertia) * dt_s;
            }
            elapsed += dt_s;
            substeps += 1;
            if substeps > self.config.max_substeps {
                return Err(DemError::TooManySubsteps {
                    id: gv.id,
                    cap: self.config.max_substeps,
                });
            }
        }
        for s in states.iter() {
            if s.in_contact > 0.0 {
                let hv = walls[s.wall as usize].velocity_at(s.point);
                events.push(sliding_event(s, gv, time + dt, v - hv));
            }
        }
        touched = touched.max(states.len());
        *x_out = x;
        *v_out = v;
        if rotation {
            *w_out = w;
        }
        Ok(GrainOut {
            substeps,
            wall_contacts: touched,
        })
    }
}

/// The sum of the pair forces [N] on a grain of radius `r` [m] and, with `ROT`, their torque
/// [N m] (`ROLL`: with the rolling torques `pr`, skipping pairs apart), over its CSR `entries`
/// in their fixed order. Pairs apart carry a zero force (written by the pair pass), so only
/// the rolling torque, not zeroed, needs the flag; adding a zero leaves every sum as it was (the
/// sums never hold -0.0 here). The flags are compile-time, so the loop carries no test of them.
#[inline(always)]
fn gather_pair_forces<const ROT: bool, const ROLL: bool>(
    entries: &[u32],
    pf: &[PairForce],
    pr: &[DVec3],
    active: &[bool],
    r: f64,
) -> (DVec3, DVec3) {
    let (mut f, mut t) = (DVec3::ZERO, DVec3::ZERO);
    let neg_r = -r;
    for &entry in entries {
        let k = (entry >> 1) as usize;
        if ROLL && !active[k] {
            continue;
        }
        let p = &pf[k];
        // +1 when the grain is the pair's i, -1 when it is j, without a branch on the side
        // (x + (-1) y == x - y exactly, so the sums are those of separate add and subtract
        // branches).
        let sign = f64::from_bits(1.0f64.to_bits() | (u64::from(entry & 1) << 63));
        f += sign * p.f;
        if ROLL {
            t += neg_r * p.nxf + sign * pr[k];
        } else if ROT {
            t += neg_r * p.nxf;
        }
    }
    (f, t)
}

fn sliding_event(s: &WallContact, g: &GrainView, time: f64, rel: DVec3) -> WallContactEvent {
    WallContactEvent {
        kind: WallEventKind::Sliding {
            normal_force: if s.in_contact > 0.0 {
                s.impulse / s.in_contact
            } else {
                0.0
            },
            distance: s.slid,
        },
        grain_id: g.id,
        grain_index: g.index,
        body: s.wall as usize,
        triangle: s.triangle,
        time,
        point: s.point,
        relative_velocity: rel,
        normal: s.normal,
        mass: g.mass,
        radius: g.radius,
    }
}

fn push_end_events(
    events: &mut Vec<WallContactEvent>,
    s: &WallContact,
    g: &GrainView,
    now: f64,
    rel: DVec3,
) {
    if s.in_contact > 0.0 {
        events.push(sliding_event(s, g, now, rel));
    }
    let mut end = sliding_event(s, g, now, rel);
    end.kind = WallEventKind::End;
    events.push(end);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use crate::wall::PlaneWall;

    /// The six-compare test of axis-aligned planes is the per-face test "x.n - offset >= far
    /// for every plane", decision for decision (random points and margins around a box with a
    /// doubled face), and is never used for a tilted plane.
    #[test]
    fn axis_plane_test_equals_the_per_face_test() {
        let (lo, hi) = (DVec3::new(-0.1, 0.0, 0.2), DVec3::new(0.3, 0.05, 0.9));
        // The box and a second lid just under the first.
        let lid2 = PlaneWall::half_space(hi - DVec3::splat(0.01), -DVec3::Z, 0);
        let mut walls: Vec<WallRef> = PlaneWall::box_inside(lo, hi, 0)
            .into_iter()
            .chain([lid2])
            .map(|w| WallRef::Plane(w).with_unit_normal())
            .collect();
        let ctx = WallCtx::new(&walls);
        assert!(ctx.axis_offsets.is_some());
        let mut rng = SplitMix64::new(11);
        let (mut inside, mut outside) = (0, 0);
        for _ in 0..20_000 {
            let u = DVec3::new(rng.uniform(), rng.uniform(), rng.uniform());
            let x = lo - DVec3::splat(0.02) + u * (hi - lo + DVec3::splat(0.04));
            let far = 0.03 * rng.uniform();
            let want = ctx.planes.iter().all(|p| x.dot(p.normal) - p.offset >= far);
            assert_eq!(ctx.inside_axis_planes(x, far), want, "x {x} far {far}");
            if want {
                inside += 1;
            } else {
                outside += 1;
            }
        }
        assert!(inside > 1000 && outside > 1000, "{inside} / {outside}");
        walls.push(
            WallRef::Plane(PlaneWall::half_space(lo, DVec3::new(1.0, 1.0, 0.0), 0))
                .with_unit_normal(),
        );
        assert!(WallCtx::new(&walls).axis_offsets.is_none());
    }
}
