//! The world: every particle set, body and ledger a scene declares, and the time loop that
//! steps them together (the design's "Stepping"):
//! fluid-grain coupling forces -> fluid step (density rate, forces, wall forces per triangle)
//! -> grain step (grit-dem sub-steps the grains that touch walls; contact onsets become
//! grit-wear impacts in each body's ledger) -> bodies advanced from their fluid forces ->
//! emit / remove particles -> statistics.
//!
//! The World holds the sets; the solvers hold settings and scratch. Every scatter is summed in
//! a fixed order (triangle forces in triangle order, grain reactions sorted by (fluid, grain)),
//! so results do not depend on the thread count.

mod build;
mod checkpoint;
mod error;
mod stats;

use std::time::Instant;

use glam::DVec3;
use grit_dem::{DemSolver, Grains, WallEventKind, WallRef};
use grit_kernels::{CellGrid, GridSpec, Kernel, WendlandC2};
use grit_mesh::{Body, Motion};
use grit_sph::{Fluid, SphSolver, WallSet};
use grit_wear::{Impact, WearLedger};
use rayon::prelude::*;

pub use checkpoint::{
    CHECKPOINT_FORMAT, GRIT_VERSION, RestoreError, WorldCheckpoint, scene_fingerprint,
};
pub use error::WorldError;
pub use stats::StepStats;

use crate::coupling::fluid_forces::{FluidSample, ForceModel, grain_response};
use crate::coupling::interpolation::{
    FluidView, KernelNeighbour, gather_reactions, sample_fluid, spread_reaction,
};
use crate::coupling::regime::UNRESOLVED_MIN_H_OVER_D;
use crate::derived::DerivedNumbers;
use crate::emit::jet::JetEmitter;
use crate::emit::mass_ledger::{MassLedger, quanta};
use crate::emit::particles::{FluidParticles, GrainParticles};
use crate::scene::{CouplingMode, Scene, TimeStepSpec};

/// Kernel sum below which a grain counts as out of the fluid (in air) and feels no fluid force.
pub const MIN_FLUID_FRACTION: f64 = 0.1;

/// Most grain sub-steps per fluid step for grain-grain contacts.
pub const MAX_GRAIN_SUBSTEPS: usize = 100_000;

struct SphPart {
    solver: SphSolver,
    fluid: Fluid,
    walls: Vec<WallSet>,
    viscosity: f64,
    rest_density: f64,
}

struct DemPart {
    solver: DemSolver,
    grains: Grains,
    /// Parcel weight of each grain, aligned with `grains`.
    weight: Vec<f64>,
    density: f64,
    /// DEM material index of each body's surface.
    wall_material: Vec<u16>,
}

/// One body with its ledger and the forces on it.
pub struct BodyState {
    /// Body name (the scene's).
    pub name: String,
    /// The rigid body and its mesh (grit-mesh).
    pub body: Body,
    /// Wear per model and triangle, if the body has wear models.
    pub ledger: Option<WearLedger>,
    /// Fluid force on the body in the last step [N].
    pub fluid_force: DVec3,
    /// Fluid force per triangle in the last step [N], indexed by triangle id.
    pub triangle_fluid_force: Vec<DVec3>,
    /// Impacts recorded on this body so far.
    pub impacts: u64,
}

/// A running simulation.
pub struct World {
    scene: Scene,
    time: f64,
    steps: u64,
    derived: DerivedNumbers,
    sph: Option<SphPart>,
    dem: Option<DemPart>,
    bodies: Vec<BodyState>,
    jets: Vec<JetEmitter>,
    fluid_ledger: MassLedger,
    grain_ledger: MassLedger,
    force_model: ForceModel,
    impacts: Vec<(usize, Impact)>,
}

impl World {
    /// The scene the world was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The scene's derived numbers.
    pub fn derived(&self) -> &DerivedNumbers {
        &self.derived
    }

    /// The fluid particles, if the scene has a fluid.
    pub fn fluid(&self) -> Option<&Fluid> {
        self.sph.as_ref().map(|s| &s.fluid)
    }

    /// The grains, if the scene has grains.
    pub fn grains(&self) -> Option<&Grains> {
        self.dem.as_ref().map(|d| &d.grains)
    }

    /// Parcel weight of each grain (aligned with [`World::grains`]).
    pub fn parcel_weights(&self) -> &[f64] {
        self.dem.as_ref().map_or(&[], |d| d.weight.as_slice())
    }

    /// The bodies, in the scene's order.
    pub fn bodies(&self) -> &[BodyState] {
        &self.bodies
    }

    /// Impacts of the last step, as (body index, impact).
    pub fn last_impacts(&self) -> &[(usize, Impact)] {
        &self.impacts
    }

    /// Fluid mass bookkeeping (emitted, removed).
    pub fn fluid_ledger(&self) -> &MassLedger {
        &self.fluid_ledger
    }

    /// Grain mass bookkeeping (emitted, removed; parcel mass = real mass x weight).
    pub fn grain_ledger(&self) -> &MassLedger {
        &self.grain_ledger
    }

    /// Whether emitted = present + removed holds exactly for fluid and grains.
    pub fn mass_balances(&self) -> bool {
        let fluid_ok = match &self.sph {
            Some(s) => self.fluid_ledger.balances(s.fluid.mass.iter().copied()),
            None => self.fluid_ledger.emitted_count == 0,
        };
        let grains_ok = match &self.dem {
            Some(d) => self
                .grain_ledger
                .balances((0..d.grains.len()).map(|i| d.grains.mass[i] * d.weight[i])),
            None => self.grain_ledger.emitted_count == 0,
        };
        fluid_ok && grains_ok
    }

    /// Moves newly emitted particles into the solver sets.
    fn absorb(&mut self, fluid: FluidParticles, grains: GrainParticles) -> Result<(), WorldError> {
        if let Some(s) = &mut self.sph
            && !fluid.is_empty()
        {
            for i in 0..fluid.len() {
                s.fluid.push(
                    fluid.position[i],
                    fluid.velocity[i],
                    fluid.density[i],
                    fluid.mass[i],
                    0,
                );
                let last = s.fluid.len() - 1;
                s.fluid.pressure[last] = fluid.pressure[i];
            }
            s.fluid.rates_valid = false;
        }
        if let Some(d) = &mut self.dem {
            for i in 0..grains.len() {
                d.grains
                    .push(
                        grains.position[i],
                        grains.velocity[i],
                        grains.radius[i],
                        grains.mass[i],
                        0,
                    )
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                d.weight.push(grains.parcel_weight[i]);
            }
        }
        Ok(())
    }

    /// Advances by one step.
    pub fn step(&mut self) -> Result<StepStats, WorldError> {
        let _span = tracing::info_span!("step", n = self.steps + 1).entered();
        let mut stats = StepStats {
            step: self.steps + 1,
            ..Default::default()
        };
        let t_start = Instant::now();

        // Step size.
        let remaining = self.scene.end_time - self.time;
        let (mut dt, mut limit) = match self.scene.time_step {
            TimeStepSpec::Fixed(dt) => (dt, "fixed"),
            TimeStepSpec::Adaptive { .. } => self.adaptive_dt()?,
        };
        if remaining > 0.0 && remaining < dt {
            dt = remaining;
            limit = "end";
        }
        stats.dt = dt;
        stats.limit = limit;

        // Coupling forces (grains from fluid; reactions back to fluid when two-way).
        let span = tracing::info_span!("coupling").entered();
        let (grain_force, fluid_extra, pairs) = self.coupling_forces();
        stats.fluid_grain_interactions = pairs;
        drop(span);
        let t_coupled = Instant::now();

        // Fluid.
        if let Some(s) = &mut self.sph {
            let _span = tracing::info_span!("fluid").entered();
            let n_before = s.fluid.len();
            let quanta_before: i128 = s.fluid.mass.iter().map(|m| quanta(*m)).sum();
            let report = s
                .solver
                .step(&mut s.fluid, &mut s.walls, fluid_extra.as_deref(), dt)
                .map_err(|e| WorldError::Sph(e.to_string()))?;
            stats.fluid_interactions = report.interactions;
            stats.fluid_removed = report.removed;
            stats.fluid_guarded = report.guarded;
            debug_assert_eq!(n_before - report.removed, s.fluid.len());
            if report.removed > 0 {
                // Book exactly what left: the quanta present before minus those present after.
                let quanta_after: i128 = s.fluid.mass.iter().map(|m| quanta(*m)).sum();
                self.fluid_ledger
                    .remove_many(report.removed as u64, quanta_before - quanta_after);
            }
            for (b, tri) in self.bodies.iter_mut().zip(&report.triangle_force) {
                b.triangle_fluid_force.clone_from(tri);
                // Fixed order: triangle index.
                b.fluid_force = tri.iter().fold(DVec3::ZERO, |acc, f| acc + *f);
            }
        }
        let t_fluid = Instant::now();

        // Grains.
        self.impacts.clear();
        if let Some(d) = &mut self.dem
            && !d.grains.is_empty()
        {
            let _span = tracing::info_span!("grains").entered();
            let walls: Vec<WallRef> = self
                .bodies
                .iter()
                .zip(&d.wall_material)
                .map(|(b, m)| WallRef::Mesh {
                    body: &b.body,
                    material: *m,
                })
                .collect();
            let external = grain_force.unwrap_or_else(|| vec![DVec3::ZERO; d.grains.len()]);
            // Sub-steps when grain-grain contacts need a shorter step than the fluid's (wall
            // contacts are sub-stepped per grain inside grit-dem); the limit is re-read before
            // every sub-step since it follows each contact's normal speed.
            let mut events = Vec::new();
            let (mut done, mut n_sub) = (0.0, 0usize);
            while done < dt * (1.0 - 1e-12) {
                let limit = d
                    .solver
                    .stable_dt(&mut d.grains)
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                let left = dt - done;
                let min_h = dt / MAX_GRAIN_SUBSTEPS as f64;
                let h = if limit < left {
                    (0.999 * limit).max(min_h)
                } else {
                    left
                };
                let report = d
                    .solver
                    .step(&mut d.grains, &walls, &external, self.time + done, h)
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                done += h;
                n_sub += 1;
                stats.grain_contacts = stats.grain_contacts.max(report.grain_contacts);
                stats.grain_wall_contacts += report.wall_contacts;
                stats.max_grain_substeps = stats.max_grain_substeps.max(report.max_substeps);
                events.extend(report.events);
            }
            stats.grain_substeps = n_sub;
            for e in &events {
                if let (WallEventKind::Onset, Some(tri)) = (&e.kind, e.triangle) {
                    self.impacts.push((
                        e.body,
                        Impact {
                            triangle: tri,
                            grain: e.grain_id,
                            substep: self.steps,
                            time: e.time,
                            velocity: e.relative_velocity,
                            normal: e.normal,
                            mass: e.mass,
                            radius: e.radius,
                            density: d.density,
                            roundness: 1.0,
                            weight: d.weight.get(e.grain_index).copied().unwrap_or(1.0),
                        },
                    ));
                }
            }
        }
        for (k, b) in self.bodies.iter_mut().enumerate() {
            let mine: Vec<Impact> = self
                .impacts
                .iter()
                .filter(|(i, _)| *i == k)
                .map(|(_, imp)| *imp)
                .collect();
            b.impacts += mine.len() as u64;
            stats.impacts += mine.len();
            if let Some(l) = &mut b.ledger
                && !mine.is_empty()
            {
                l.record_impacts(&mine).map_err(|e| WorldError::Wear {
                    body: b.name.clone(),
                    message: e.to_string(),
                })?;
            }
        }
        let t_grains = Instant::now();

        // Bodies that move.
        for (k, b) in self.bodies.iter_mut().enumerate() {
            if matches!(b.body.motion, Motion::Fixed) {
                continue;
            }
            let com = b.body.centre_world();
            let mut torque = DVec3::ZERO;
            for (t, f) in b.triangle_fluid_force.iter().enumerate() {
                let c = b.body.mesh.triangle_corners(t as u32);
                let centroid = b.body.to_world((c[0] + c[1] + c[2]) / 3.0);
                torque += (centroid - com).cross(*f);
            }
            b.body.advance(self.time, dt, b.fluid_force, torque);
            if let Some(s) = &mut self.sph
                && let Some(w) = s.walls.get_mut(k)
            {
                w.set_rigid_motion(
                    b.body.pose.rotation,
                    b.body.pose.position,
                    b.body.velocity,
                    b.body.angular_velocity,
                );
            }
        }

        self.time += dt;
        self.steps += 1;

        // Emit and remove.
        let (mut nf, mut ng) = (FluidParticles::default(), GrainParticles::default());
        for jet in &mut self.jets {
            let (f, g) = jet.emit_until(
                self.time,
                &mut nf,
                &mut ng,
                &mut self.fluid_ledger,
                &mut self.grain_ledger,
            );
            stats.fluid_emitted += f;
            stats.grains_emitted += g;
        }
        self.absorb(nf, ng)?;
        if let Some(d) = &mut self.dem {
            let keep: Vec<bool> = d
                .grains
                .position
                .iter()
                .map(|p| self.scene.domain.contains(*p))
                .collect();
            for (i, k) in keep.iter().enumerate() {
                if !k {
                    self.grain_ledger.remove(d.grains.mass[i] * d.weight[i]);
                    stats.grains_removed += 1;
                }
            }
            if stats.grains_removed > 0 {
                d.grains.retain_mask(&keep);
                let mut i = 0;
                d.weight.retain(|_| {
                    i += 1;
                    keep[i - 1]
                });
            }
        }
        let t_end = Instant::now();

        stats.time = self.time;
        stats.fluid_count = self.sph.as_ref().map_or(0, |s| s.fluid.len());
        stats.grain_count = self.dem.as_ref().map_or(0, |d| d.grains.len());
        stats.body_fluid_force = self.bodies.iter().map(|b| b.fluid_force).collect();
        stats.phase_seconds = [
            (t_coupled - t_start).as_secs_f64(),
            (t_fluid - t_coupled).as_secs_f64(),
            (t_grains - t_fluid).as_secs_f64(),
            (t_end - t_grains).as_secs_f64(),
        ];
        Ok(stats)
    }

    /// The adaptive step: the fluid's CFL/force/viscous limits (the a-priori estimate while the
    /// fluid is empty); for a grain-only scene the grain-grain limit, capped by the output
    /// interval.
    fn adaptive_dt(&mut self) -> Result<(f64, &'static str), WorldError> {
        if let Some(s) = &mut self.sph {
            if !s.fluid.is_empty() {
                if !s.fluid.rates_valid {
                    s.solver
                        .evaluate(&mut s.fluid, &mut s.walls)
                        .map_err(|e| WorldError::Sph(e.to_string()))?;
                }
                let (dt, l) = s.solver.limits(&s.fluid, None).min();
                let name = match l {
                    grit_sph::Limit::Cfl => "cfl",
                    grit_sph::Limit::Force => "force",
                    grit_sph::Limit::Viscous => "viscous",
                    grit_sph::Limit::None => "none",
                };
                if dt.is_finite() && dt > 0.0 {
                    return Ok((dt.min(self.derived.fluid_dt.unwrap_or(f64::INFINITY)), name));
                }
            }
            return Ok((
                self.derived.fluid_dt.unwrap_or(self.scene.output.every),
                "cfl",
            ));
        }
        if let Some(d) = &mut self.dem {
            let dt = d
                .solver
                .stable_dt(&mut d.grains)
                .map_err(|e| WorldError::Dem(e.to_string()))?;
            let contact =
                self.derived.grain_dt.unwrap_or(f64::INFINITY) * crate::derived::STEPS_PER_CONTACT;
            return Ok((dt.min(contact).min(self.scene.output.every), "contact"));
        }
        Ok((self.scene.output.every, "none"))
    }

    /// The fluid interpolated at `points` [m] with the coupling kernel (Wendland C2 of smoothing
    /// length `max(h, 2 d_max)`), Shepard-normalised; `None` where the kernel sum is below
    /// [`MIN_FLUID_FRACTION`] (no fluid there) or the scene has no fluid.
    pub fn fluid_at(&self, points: &[DVec3]) -> Vec<Option<FluidSample>> {
        match self.coupling_kernel() {
            Some(c) => points
                .par_iter()
                .with_min_len(64)
                .map(|q| c.sample(*q).1)
                .collect(),
            None => vec![None; points.len()],
        }
    }

    fn coupling_kernel(&self) -> Option<CouplingKernel<'_>> {
        let s = self.sph.as_ref()?;
        if s.fluid.is_empty() {
            return None;
        }
        let h = s.solver.smoothing_length();
        let d_max = self.dem.as_ref().map_or(0.0, |d| {
            d.grains.radius.iter().fold(0.0f64, |a, r| a.max(2.0 * r))
        });
        // One coupling length for all grains: h, widened to 2 d_max when grains are large.
        let hc = h.max(UNRESOLVED_MIN_H_OVER_D * d_max);
        let support = WendlandC2.support_radius(hc);
        let grid = CellGrid::build(
            GridSpec::bounding(&s.fluid.position, support),
            &s.fluid.position,
        )
        .ok()?;
        let g = self.scene.gravity;
        Some(CouplingKernel {
            fluid: &s.fluid,
            grid,
            hc,
            support,
            // grit-sph stores the acceleration without gravity: Du/Dt = a + g.
            material_acceleration: s.fluid.acceleration.iter().map(|a| *a + g).collect(),
            viscosity: s.viscosity,
        })
    }

    /// Fluid forces on every grain [N] (as external forces for grit-dem, added mass folded in),
    /// the reaction per fluid particle as an acceleration [m/s^2] when two-way, and the number of
    /// grain-fluid kernel pairs.
    #[allow(clippy::type_complexity)]
    fn coupling_forces(&self) -> (Option<Vec<DVec3>>, Option<Vec<DVec3>>, usize) {
        let (Some(s), Some(d)) = (&self.sph, &self.dem) else {
            return (None, None, 0);
        };
        if d.grains.is_empty() {
            return (None, None, 0);
        }
        let Some(ck) = self.coupling_kernel() else {
            return (None, None, 0);
        };
        let g = self.scene.gravity;
        let two_way = self.scene.coupling.mode == CouplingMode::TwoWay;
        let per_grain: Vec<(DVec3, Vec<(usize, usize, DVec3)>, usize)> = (0..d.grains.len())
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                let (nb, sample) = ck.sample(d.grains.position[i]);
                let Some(sample) = sample else {
                    return (DVec3::ZERO, Vec::new(), nb.len());
                };
                let m = d.grains.mass[i];
                let diameter = 2.0 * d.grains.radius[i];
                let rho_p = m / (std::f64::consts::PI / 6.0 * diameter.powi(3));
                let r = grain_response(
                    &self.force_model,
                    &sample,
                    diameter,
                    rho_p,
                    d.grains.velocity[i],
                    m * g,
                );
                let mut records = Vec::new();
                if two_way {
                    spread_reaction(
                        &s.fluid.mass,
                        &s.fluid.density,
                        &nb,
                        i,
                        r.reaction_on_fluid() * d.weight[i],
                        &mut records,
                    );
                }
                (m * r.acceleration - m * g, records, nb.len())
            })
            .collect();
        let pairs = per_grain.iter().map(|p| p.2).sum();
        let forces = per_grain.iter().map(|p| p.0).collect();
        let extra = if two_way {
            let mut records: Vec<_> = per_grain.into_iter().flat_map(|p| p.1).collect();
            let f = gather_reactions(&mut records, s.fluid.len());
            Some(f.iter().zip(&s.fluid.mass).map(|(f, m)| *f / *m).collect())
        } else {
            None
        };
        (Some(forces), extra, pairs)
    }

    /// Steps until `time` [s] (or the scene's end time, whichever is first), calling `observer`
    /// after every step; returns the number of steps taken.
    pub fn run_until(
        &mut self,
        time: f64,
        mut observer: impl FnMut(&World, &StepStats),
    ) -> Result<u64, WorldError> {
        if time < self.time {
            return Err(WorldError::TimeInPast {
                now: self.time,
                asked: time,
            });
        }
        let stop = time.min(self.scene.end_time);
        let mut n = 0;
        // Stop within a relative 1e-12 of the target to avoid a last step of round-off size.
        while self.time < stop * (1.0 - 1e-12) {
            let remaining = stop - self.time;
            let stats = self.step_capped(remaining)?;
            n += 1;
            observer(self, &stats);
        }
        Ok(n)
    }

    /// A step no longer than `cap` [s].
    fn step_capped(&mut self, cap: f64) -> Result<StepStats, WorldError> {
        let end = self.scene.end_time;
        self.scene.end_time = (self.time + cap).min(end);
        let r = self.step();
        self.scene.end_time = end;
        r
    }
}

/// The fluid's neighbour grid and arrays for kernel interpolation at grains.
struct CouplingKernel<'a> {
    fluid: &'a Fluid,
    grid: CellGrid,
    hc: f64,
    support: f64,
    material_acceleration: Vec<DVec3>,
    viscosity: f64,
}

impl CouplingKernel<'_> {
    /// Neighbours of `q` (grid order) and the fluid sample there, `None` out of the fluid.
    fn sample(&self, q: DVec3) -> (Vec<KernelNeighbour>, Option<FluidSample>) {
        let f = self.fluid;
        let kernel = WendlandC2;
        let mut nb = Vec::new();
        self.grid
            .for_each_within(&f.position, q, self.support, |j, r, dist| {
                nb.push(KernelNeighbour {
                    index: j,
                    w: kernel.value(dist, self.hc),
                    grad_w: kernel.gradient(r, self.hc),
                });
            });
        let fraction: f64 = nb
            .iter()
            .map(|n| f.mass[n.index] / f.density[n.index] * n.w)
            .sum();
        if fraction < MIN_FLUID_FRACTION {
            return (nb, None);
        }
        let view = FluidView {
            mass: &f.mass,
            density: &f.density,
            velocity: &f.velocity,
            pressure: &f.pressure,
            acceleration: &self.material_acceleration,
            viscosity: self.viscosity,
        };
        let sample = sample_fluid(&view, &nb);
        (nb, sample)
    }
}
