//! The SPH solver: settings and scratch memory only; the fluid and the walls are passed to each
//! step (rapier's style), so a coupling layer owns all state.
//!
//! Time integration: kick-drift-kick (velocity Verlet, symplectic for conservative forces):
//! `v^{1/2} = v^n + dt/2 a^n`, `rho^{1/2} = rho^n + dt/2 rho'^n`, `x^{n+1} = x^n + dt v^{1/2}`;
//! rates at `x^{n+1}` with the predicted `v^{1/2} + dt/2 a^n`, `rho^{1/2} + dt/2 rho'^n`;
//! `v^{n+1} = v^{1/2} + dt/2 a^{n+1}`, `rho^{n+1} = rho^{1/2} + dt/2 rho'^{n+1}`.
//! One neighbour pass per step; the rates of the end state are kept in the fluid for the next.

use crate::adami_boundary::{FluidView, extrapolate_wall_state};
use crate::cell_grid::CellGrid;
use crate::eos::ResolvedEos;
use crate::error::{ConfigError, InstabilityCause, Limit, SphError, positive};
use crate::fluid::Fluid;
use crate::fluid_rates::{PairContext, PairData, PhaseConst};
use crate::moving_wall_guard::first_moving_crossing;
use crate::settings::{DensityMethod, Domain, SphSettings};
use crate::time_step::{TimeStepLimits, max_acceleration};
use crate::wall::{WallModel, WallSet};
use crate::wall_guard::{Samples, SurfaceGrid, first_crossing, nearest_surface_sample};
use crate::wendland::WendlandC2;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

/// Wall-clock time spent in each phase of a step, s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimings {
    /// Neighbour grids (fluid and walls).
    pub neighbours: f64,
    /// Equation of state and wall-state extrapolation.
    pub eos_and_walls: f64,
    /// The fused density-rate and force pass.
    pub forces: f64,
    /// Wall forces per particle and per triangle.
    pub wall_forces: f64,
    /// Kicks, drift, wall guard, checks and removal.
    pub integrate: f64,
}

impl PhaseTimings {
    /// Adds another step's timings.
    pub fn add(&mut self, o: &PhaseTimings) {
        self.neighbours += o.neighbours;
        self.eos_and_walls += o.eos_and_walls;
        self.forces += o.forces;
        self.wall_forces += o.wall_forces;
        self.integrate += o.integrate;
    }

    /// Sum of all phases, s.
    pub fn total(&self) -> f64 {
        self.neighbours + self.eos_and_walls + self.forces + self.wall_forces + self.integrate
    }
}

/// What a step did.
#[derive(Debug, Clone, PartialEq)]
pub struct SphStepReport {
    /// Step taken, s.
    pub dt: f64,
    /// Time at the end of the step, s.
    pub time: f64,
    /// Particles removed for leaving the domain.
    pub removed: usize,
    /// Ids of the removed particles.
    pub removed_ids: Vec<u64>,
    /// Drifts stopped by the no-penetration guard (particles the wall forces did not hold).
    pub guarded: usize,
    /// Force of the fluid on each triangle of each wall set, N (`[set][triangle]`): the wall
    /// particles' forces plus the no-penetration guard's impulses over `dt` (`wall_guard.rs`).
    pub triangle_force: Vec<Vec<DVec3>>,
    /// Largest speed at the end of the step, m/s.
    pub max_speed: f64,
    /// Smallest and largest density over rest density at the end of the step.
    pub density_ratio: (f64, f64),
    /// Fluid-fluid neighbour pairs visited in the force pass (each counted from both sides).
    pub interactions: usize,
    /// Phase timings.
    pub timings: PhaseTimings,
}

/// Kernel interpolation of the fluid at a point (Shepard-normalised).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidSample {
    /// Velocity, m/s.
    pub velocity: DVec3,
    /// Density, kg/m^3.
    pub density: f64,
    /// Pressure, Pa.
    pub pressure: f64,
    /// Pressure gradient, Pa/m (`sum_j V_j (p_j - p) grad W`).
    pub pressure_gradient: DVec3,
    /// Kernel sum `sum_j V_j W` (about 1 inside the fluid, 0 away from it): the fluid fraction.
    pub fraction: f64,
}

/// A weakly compressible SPH solver.
#[derive(Debug, Clone)]
pub struct SphSolver {
    settings: SphSettings,
    eos: Vec<ResolvedEos>,
    consts: Vec<PhaseConst>,
    /// Density at each phase's pressure floor (0 without a floor), kg/m^3.
    density_floor: Vec<f64>,
    kernel: WendlandC2,
    speed_bound: f64,
    density_range: (f64, f64),
    grid: CellGrid,
    wall_grids: Vec<CellGrid>,
    sound: Vec<f64>,
    density_gradient: Vec<DVec3>,
    backup: Option<Fluid>,
    half_velocity: Vec<DVec3>,
    half_density: Vec<f64>,
    half_energy: Vec<f64>,
    last_interactions: usize,
    /// Wall positions each wall grid was built from (a grid is rebuilt only when they change).
    wall_grid_source: Vec<Vec<DVec3>>,
    /// Per wall set: its surface samples in a grid with the cells of `wall_grids` (the
    /// no-penetration guard's queries, `wall_guard.rs`).
    surface_grids: Vec<SurfaceGrid>,
    /// Verlet lists of the wall particles near each fluid particle (`wall_lists.rs`).
    wall_lists: crate::wall_lists::WallLists,
    /// Pair-loop data in the fluid grid's cell order.
    packed: Vec<PairData>,
    occlusion: crate::wall_occlusion::Occlusion,
    /// Per wall set: the boundary Shepard sums of the wet fraction, kept while the set's
    /// geometry is unchanged.
    wall_sums: Vec<crate::adami_boundary::WallSumCache>,
    /// Per-chunk buffers of the pair-once pass.
    pair_scratch: crate::pair_once::PairOnceScratch,
}

impl SphSolver {
    /// Validates `settings` and builds a solver.
    pub fn new(settings: SphSettings) -> Result<Self, ConfigError> {
        positive("spacing", settings.spacing)?;
        positive("h_over_dx", settings.h_over_dx)?;
        positive("cfl", settings.cfl)?;
        positive("force_factor", settings.force_factor)?;
        positive("viscous_factor", settings.viscous_factor)?;
        for a in 0..3 {
            crate::error::finite("gravity", settings.gravity[a])?;
        }
        if settings.phases.is_empty() {
            return Err(ConfigError::NoPhases);
        }
        let d = settings.domain;
        let h = settings.smoothing_length();
        for a in 0..3 {
            if d.min[a].partial_cmp(&d.max[a]) != Some(std::cmp::Ordering::Less) {
                return Err(ConfigError::EmptyDomain {
                    axis: a,
                    min: d.min[a],
                    max: d.max[a],
                });
            }
            let len = d.max[a] - d.min[a];
            if d.periodic[a] && len < 3.0 * 2.0 * h {
                return Err(ConfigError::PeriodicTooShort {
                    axis: a,
                    length: len,
                    needed: 6.0 * h,
                });
            }
        }
        let mut eos = Vec::new();
        let mut consts = Vec::new();
        for (k, p) in settings.phases.iter().enumerate() {
            positive("rest_density", p.rest_density)?;
            let e = p.eos.resolve(p.rest_density, k)?;
            if p.viscosity.dynamic < 0.0 || !p.viscosity.dynamic.is_finite() {
                return Err(ConfigError::NotPositive {
                    field: "viscosity.dynamic",
                    value: p.viscosity.dynamic,
                });
            }
            if p.viscosity.artificial_alpha < 0.0 || !p.viscosity.artificial_alpha.is_finite() {
                return Err(ConfigError::NotPositive {
                    field: "viscosity.artificial_alpha",
                    value: p.viscosity.artificial_alpha,
                });
            }
            consts.push(PhaseConst {
                rho0: p.rest_density,
                c0: e.reference_sound_speed(),
                // Full-stress phases get their viscosity from `viscous_stress.rs`, not Morris.
                mu: if settings.full_stress_phases.contains(&(k as u8)) {
                    0.0
                } else {
                    p.viscosity.dynamic
                },
                alpha: p.viscosity.artificial_alpha,
            });
            eos.push(e);
        }
        if let Some((index, &phase)) = (settings.full_stress_phases.iter())
            .enumerate()
            .find(|(_, p)| **p as usize >= settings.phases.len())
        {
            // `index` is the position in `full_stress_phases`.
            return Err(ConfigError::UnknownPhase {
                index,
                phase,
                phases: settings.phases.len(),
            });
        }
        let density_floor = settings
            .phases
            .iter()
            .zip(&eos)
            .map(|(p, e)| p.pressure_floor.map(|f| e.density(f)).unwrap_or(0.0))
            .collect();
        let speed_bound = settings
            .speed_bound
            .unwrap_or_else(|| consts.iter().map(|c| c.c0).fold(0.0, f64::max));
        positive("speed_bound", speed_bound)?;
        let density_range = settings.density_range.unwrap_or((0.5, 2.0));
        Ok(Self {
            kernel: WendlandC2::new(h),
            density_floor,
            settings,
            eos,
            consts,
            speed_bound,
            density_range,
            grid: CellGrid::default(),
            wall_grids: Vec::new(),
            sound: Vec::new(),
            density_gradient: Vec::new(),
            backup: None,
            half_velocity: Vec::new(),
            half_density: Vec::new(),
            half_energy: Vec::new(),
            last_interactions: 0,
            wall_grid_source: Vec::new(),
            surface_grids: Vec::new(),
            wall_lists: Default::default(),
            packed: Vec::new(),
            occlusion: Default::default(),
            wall_sums: Vec::new(),
            pair_scratch: Default::default(),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &SphSettings {
        &self.settings
    }

    /// Smoothing length h, m.
    pub fn smoothing_length(&self) -> f64 {
        self.kernel.h
    }

    /// Kernel support radius 2h, m.
    pub fn support_radius(&self) -> f64 {
        self.kernel.support()
    }

    /// Reference sound speed of phase `phase`, m/s.
    pub fn sound_speed(&self, phase: usize) -> f64 {
        self.consts.get(phase).map(|c| c.c0).unwrap_or(0.0)
    }

    /// The resolved equation of state of phase `phase`.
    pub fn eos(&self, phase: usize) -> Option<&ResolvedEos> {
        self.eos.get(phase)
    }

    /// Mass (kg) of a particle of phase `phase` on the initial lattice (rho_0 dx^3).
    pub fn particle_mass(&self, phase: usize) -> f64 {
        let dx = self.settings.spacing;
        self.consts.get(phase).map(|c| c.rho0).unwrap_or(0.0) * dx * dx * dx
    }

    /// Density (kg/m^3) of phase `phase` at hydrostatic depth `depth` (m) below the free
    /// surface, from p = rho_0 |g| depth and the inverse EOS (for initial conditions).
    pub fn hydrostatic_density(&self, phase: usize, depth: f64) -> f64 {
        let g = self.settings.gravity.length();
        let c = &self.consts[phase.min(self.consts.len() - 1)];
        self.eos[phase.min(self.eos.len() - 1)].density(c.rho0 * g * depth.max(0.0))
    }

    /// Recomputes pressures from densities (and energies) with the phase floors.
    pub fn update_pressure(&self, fluid: &mut Fluid) {
        let (eos, phases) = (&self.eos, &self.settings.phases);
        fluid
            .pressure
            .par_iter_mut()
            .with_min_len(1024)
            .zip(
                fluid
                    .density
                    .par_iter()
                    .zip(fluid.energy.par_iter().zip(fluid.phase.par_iter())),
            )
            .for_each(|(p, (rho, (e, ph)))| {
                let ph = *ph as usize;
                let mut v = eos[ph].pressure(*rho, *e);
                if let Some(f) = phases[ph].pressure_floor {
                    v = v.max(f);
                }
                *p = v;
            });
    }

    fn validate(&self, fluid: &Fluid) -> Result<(), ConfigError> {
        fluid.validate()?;
        let np = self.consts.len();
        if let Some((index, &phase)) = fluid
            .phase
            .iter()
            .enumerate()
            .find(|(_, p)| **p as usize >= np)
        {
            return Err(ConfigError::UnknownPhase {
                index,
                phase,
                phases: np,
            });
        }
        Ok(())
    }

    /// The largest stable step at the current state (s) and the limit that sets it. Uses the
    /// stored rates when they are valid, otherwise gravity alone for the force limit.
    pub fn stable_dt(&self, fluid: &Fluid) -> (f64, Limit) {
        self.limits(fluid, None).min()
    }

    /// All three limits at the current state.
    pub fn limits(&self, fluid: &Fluid, extra: Option<&[DVec3]>) -> TimeStepLimits {
        let mut signal: f64 = 0.0;
        for i in 0..fluid.len() {
            let ph = fluid.phase[i] as usize;
            let c = self
                .eos
                .get(ph)
                .map(|e| e.sound_speed(fluid.density[i]))
                .unwrap_or(0.0);
            signal = signal.max(c + fluid.velocity[i].length());
        }
        let g = self.settings.gravity;
        let amax = if fluid.rates_valid && fluid.acceleration.len() == fluid.len() {
            max_acceleration(
                &fluid.acceleration,
                g,
                extra.filter(|e| e.len() == fluid.len()),
            )
        } else if fluid.is_empty() {
            0.0
        } else {
            g.length()
        };
        let nu = if fluid.is_empty() {
            0.0
        } else {
            (self.settings.phases.iter())
                .map(|p| p.viscosity.dynamic / p.rest_density)
                .fold(0.0, f64::max)
        };
        let s = &self.settings;
        TimeStepLimits::new(
            self.kernel.h,
            signal,
            amax,
            nu,
            s.cfl,
            s.force_factor,
            s.viscous_factor,
        )
    }

    /// Rejects a fixed step `dt` (s) that exceeds a limit at the current state, naming it.
    pub fn check_fixed_dt(
        &self,
        fluid: &Fluid,
        dt: f64,
        extra: Option<&[DVec3]>,
    ) -> Result<(), SphError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SphError::BadTimeStep { dt });
        }
        let l = self.limits(fluid, extra);
        for (max_dt, limit) in [
            (l.cfl, Limit::Cfl),
            (l.force, Limit::Force),
            (l.viscous, Limit::Viscous),
        ] {
            if dt > max_dt * (1.0 + 1e-12) {
                return Err(SphError::TimeStepTooLarge { dt, max_dt, limit });
            }
        }
        Ok(())
    }

    /// A permutation that sorts the fluid by neighbour cell (better cache use); apply it with
    /// `Fluid::permute` between steps.
    pub fn locality_order(&mut self, fluid: &Fluid) -> Vec<u32> {
        self.build_fluid_grid(&fluid.position);
        self.grid.cell_order().to_vec()
    }

    fn build_fluid_grid(&mut self, positions: &[DVec3]) {
        let d = self.settings.domain;
        let (min, max) = fluid_grid_bounds(&d, self.kernel.support(), positions);
        self.grid
            .rebuild(min, max, self.kernel.support(), d.periodic, positions);
    }

    fn build_wall_grids(&mut self, walls: &[WallSet]) {
        let d = self.settings.domain;
        let s = self.kernel.support();
        self.wall_grids.resize_with(walls.len(), CellGrid::default);
        self.wall_grid_source.resize_with(walls.len(), Vec::new);
        self.surface_grids
            .resize_with(walls.len(), SurfaceGrid::default);
        for (((wall, grid), source), surface) in walls
            .iter()
            .zip(self.wall_grids.iter_mut())
            .zip(self.wall_grid_source.iter_mut())
            .zip(self.surface_grids.iter_mut())
        {
            // Fixed walls: the grid of the same positions is reused (bit-identical).
            if !wall.is_empty() && *source == wall.position {
                continue;
            }
            source.clone_from(&wall.position);
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for p in &wall.position {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            if wall.is_empty() {
                lo = d.min;
                hi = d.max;
            }
            for a in 0..3 {
                if d.periodic[a] {
                    lo[a] = d.min[a];
                    hi[a] = d.max[a];
                } else {
                    lo[a] -= s;
                    hi[a] += s;
                }
            }
            grid.rebuild(lo, hi, s, d.periodic, &wall.position);
            surface.rebuild(wall, lo, hi, s, d.periodic);
        }
    }

    /// Computes the rates (acceleration, density rate, energy rate) at the fluid's current
    /// state, the wall states and the wall forces. With summation density the densities are
    /// recomputed first.
    pub fn evaluate(
        &mut self,
        fluid: &mut Fluid,
        walls: &mut [WallSet],
    ) -> Result<PhaseTimings, SphError> {
        self.evaluate_walls_checked(fluid, walls, false)
    }

    /// [`SphSolver::evaluate`]; with `grids_current` the wall grids were just brought up to
    /// date for these walls (`step` does so before the drift, and nothing moves the walls
    /// until its evaluation), so their positions are not compared again.
    fn evaluate_walls_checked(
        &mut self,
        fluid: &mut Fluid,
        walls: &mut [WallSet],
        grids_current: bool,
    ) -> Result<PhaseTimings, SphError> {
        self.validate(fluid)?;
        let mut t = PhaseTimings::default();
        let t0 = Instant::now();
        self.build_fluid_grid(&fluid.position);
        if !grids_current {
            self.build_wall_grids(walls);
        }
        let d = self.settings.domain;
        self.occlusion.rebuild(
            self.settings.thin_wall_occlusion,
            walls,
            &fluid.position,
            &self.grid,
            self.kernel.support(),
            d.periodic,
            d.min,
            d.max,
        );
        let positions: Vec<&[DVec3]> = walls.iter().map(|w| &w.position[..]).collect();
        self.wall_lists.refresh(
            &positions,
            &self.wall_grids,
            &fluid.position,
            &fluid.id,
            self.kernel.support(),
        );
        let t1 = Instant::now();
        t.neighbours = (t1 - t0).as_secs_f64();
        let g = self.settings.gravity;
        if self.settings.density == DensityMethod::Summation {
            let ctx = self.context(fluid, walls);
            let rho: Vec<f64> = (0..fluid.len())
                .into_par_iter()
                .with_min_len(256)
                .map(|i| ctx.summation_density(i))
                .collect();
            fluid.density = rho;
        }
        self.update_pressure(fluid);
        let eos = &self.eos;
        self.sound.clear();
        self.sound.extend(
            fluid
                .density
                .iter()
                .zip(&fluid.phase)
                .map(|(r, p)| eos[*p as usize].sound_speed(*r)),
        );
        self.pack_pair_data(fluid);
        {
            let view = FluidView {
                position: &fluid.position,
                velocity: &fluid.velocity,
                density: &fluid.density,
                pressure: &fluid.pressure,
                mass: &fluid.mass,
                phase: &fluid.phase,
            };
            self.wall_sums.resize_with(walls.len(), Default::default);
            for ((wall, wall_grid), cache) in walls
                .iter_mut()
                .zip(&self.wall_grids)
                .zip(self.wall_sums.iter_mut())
            {
                if let WallModel::Adami { slip } = wall.model {
                    extrapolate_wall_state(
                        wall,
                        wall_grid,
                        slip,
                        &view,
                        &self.grid,
                        &self.kernel,
                        g,
                        &self.eos,
                        &self.settings.phases,
                        &self.occlusion,
                        self.settings.domain.periodic,
                        cache,
                    );
                }
            }
        }
        self.density_gradient.clear();
        if matches!(
            self.settings.diffusion,
            crate::settings::DensityDiffusion::Antuono { .. }
        ) && self.settings.density == DensityMethod::Continuity
        {
            let ctx = self.context(fluid, walls);
            let g: Vec<DVec3> = (0..fluid.len())
                .into_par_iter()
                .with_min_len(256)
                .map(|i| ctx.renormalised_density_gradient(i))
                .collect();
            self.density_gradient = g;
        }
        let t2 = Instant::now();
        t.eos_and_walls = (t2 - t1).as_secs_f64();
        // One pass evaluates each fluid pair and each wall pair once (pair_once.rs); its
        // wall-particle forces come out with it, so the wall-force phase below only books them.
        let mut scratch = std::mem::take(&mut self.pair_scratch);
        let ctx = self.context(fluid, walls);
        let crate::pair_once::PassOutput {
            rates,
            wall_forces: forces,
        } = crate::pair_once::evaluate(&ctx, &mut scratch);
        self.pair_scratch = scratch;
        let t3 = Instant::now();
        t.forces = (t3 - t2).as_secs_f64();
        for (k, r) in rates.iter().enumerate() {
            fluid.acceleration[k] = r.acceleration;
            fluid.density_rate[k] = if self.settings.density == DensityMethod::Summation {
                0.0
            } else {
                r.density_rate
            };
            fluid.energy_rate[k] = r.energy_rate;
        }
        crate::viscous_stress::add_acceleration(
            fluid,
            &self.grid,
            walls,
            &self.wall_grids,
            &self.occlusion,
            &self.kernel,
            &self.settings.full_stress_viscosity(),
        );
        fluid.rates_valid = true;
        for (wall, f) in walls.iter_mut().zip(forces) {
            wall.particle_force = f;
            wall.triangle_force
                .iter_mut()
                .for_each(|x| *x = DVec3::ZERO);
            for k in 0..wall.len() {
                let tri = wall.triangle[k] as usize;
                if tri < wall.triangle_force.len() {
                    wall.triangle_force[tri] += wall.particle_force[k];
                }
            }
        }
        t.wall_forces = t3.elapsed().as_secs_f64();
        self.last_interactions = rates.iter().map(|r| r.neighbours as usize).sum();
        Ok(t)
    }

    /// Copies the pair-loop data of every particle into the fluid grid's cell order
    /// (`packed`).
    fn pack_pair_data(&mut self, fluid: &Fluid) {
        let sound = &self.sound;
        let one = |j: usize| {
            PairData::of(
                fluid.velocity[j],
                fluid.density[j],
                fluid.pressure[j],
                fluid.mass[j],
                sound[j],
            )
        };
        self.packed.clear();
        self.packed
            .extend(self.grid.cell_order().iter().map(|&j| one(j as usize)));
    }

    /// Everything the pair loops read, borrowed from the solver, the fluid and the walls.
    pub(crate) fn context<'a>(&'a self, fluid: &'a Fluid, walls: &'a [WallSet]) -> PairContext<'a> {
        PairContext {
            kernel: self.kernel,
            eta2: 0.01 * self.kernel.h * self.kernel.h,
            spacing: self.settings.spacing,
            gravity: self.settings.gravity,
            diffusion: self.settings.diffusion,
            density_method: self.settings.density,
            phases: &self.consts,
            position: &fluid.position,
            velocity: &fluid.velocity,
            density: &fluid.density,
            pressure: &fluid.pressure,
            mass: &fluid.mass,
            phase: &fluid.phase,
            sound: &self.sound,
            density_gradient: &self.density_gradient,
            grid: &self.grid,
            packed: &self.packed,
            single_phase: self.consts.len() == 1,
            walls,
            wall_grids: &self.wall_grids,
            wall_lists: &self.wall_lists,
            occlusion: &self.occlusion,
        }
    }

    /// Advances the fluid by `dt` (s). `extra_acceleration` (m/s^2, one per particle, e.g.
    /// forces from grains per unit mass) is held constant over the step. Rejects a `dt` above
    /// the stable limits; on instability the fluid is restored to its state before the step.
    /// Particles that leave the domain on a non-periodic axis are removed at the end.
    pub fn step(
        &mut self,
        fluid: &mut Fluid,
        walls: &mut [WallSet],
        extra_acceleration: Option<&[DVec3]>,
        dt: f64,
    ) -> Result<SphStepReport, SphError> {
        self.validate(fluid)?;
        if let Some(e) = extra_acceleration
            && e.len() != fluid.len()
        {
            return Err(SphError::ExtraLength {
                len: e.len(),
                expected: fluid.len(),
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SphError::BadTimeStep { dt });
        }
        let mut timings = PhaseTimings::default();
        if !fluid.rates_valid {
            let t = self.evaluate(fluid, walls)?;
            timings.add(&t);
        }
        self.check_fixed_dt(fluid, dt, extra_acceleration)?;
        let t0 = Instant::now();
        // Keep the last good state.
        match &mut self.backup {
            Some(b) => b.clone_from(fluid),
            None => self.backup = Some(fluid.clone()),
        }
        let g = self.settings.gravity;
        let n = fluid.len();
        let half = 0.5 * dt;
        let summation = self.settings.density == DensityMethod::Summation;
        let extra = |i: usize| extra_acceleration.map(|x| x[i]).unwrap_or(DVec3::ZERO);
        {
            let f = &*fluid;
            self.half_velocity.clear();
            self.half_velocity
                .par_extend((0..n).into_par_iter().map(|i| {
                    let a = f.acceleration[i] + g + extra(i);
                    f.velocity[i] + a * half
                }));
            self.half_density.clear();
            self.half_density.par_extend(
                (0..n)
                    .into_par_iter()
                    .map(|i| f.density[i] + f.density_rate[i] * half),
            );
            self.half_energy.clear();
            self.half_energy.par_extend(
                (0..n)
                    .into_par_iter()
                    .map(|i| f.energy[i] + f.energy_rate[i] * half),
            );
        }
        // Drift with the no-penetration guard, in fixed chunks of particles (each particle's
        // drift depends on itself and the walls only; the guard's hits are booked in particle
        // order below, so nothing depends on the thread count).
        let d = self.settings.domain;
        self.build_wall_grids(walls);
        let radius = self.kernel.support();
        let moving: Vec<bool> = walls
            .iter()
            .map(|w| w.velocity.iter().any(|v| *v != DVec3::ZERO))
            .collect();
        const DRIFT_CHUNK: usize = 256;
        let (grids, surfaces, lists) = (&self.wall_grids, &self.surface_grids, &self.wall_lists);
        let (ids, masses) = (&fluid.id, &fluid.mass);
        let walls_ro: &[WallSet] = walls;
        let chunks: Vec<GuardHits> = self
            .half_velocity
            .par_chunks_mut(DRIFT_CHUNK)
            .zip(fluid.position.par_chunks_mut(DRIFT_CHUNK))
            .enumerate()
            .map(|(c, (hv, pos))| {
                // (wall set, triangle, impulse N s) of the chunk's guard hits, and their count.
                let mut hits = Vec::new();
                let mut guarded = 0;
                for (o, (vh, x)) in hv.iter_mut().zip(pos.iter_mut()).enumerate() {
                    let i = c * DRIFT_CHUNK + o;
                    let from = *x;
                    let mut to = from + *vh * dt;
                    let walls_here = walls_ro.iter().zip(grids).zip(surfaces).zip(&moving);
                    for (s, (((wall, grid), surface), &moving)) in walls_here.enumerate() {
                        // Moving walls: drift relative to the wall (moving_wall_guard.rs).
                        let hit = if moving {
                            first_moving_crossing(wall, grid, from, to, dt, radius).map(|c| {
                                let k = nearest_surface_sample(wall, surface, c.position, radius);
                                (c.position, c.normal, c.wall_velocity, k)
                            })
                        } else {
                            let list = Some((grid, lists, s, i, ids[i]));
                            let samples = Samples { surface, list };
                            first_crossing(wall, samples, from, to, radius)
                                .map(|c| (c.point, c.normal, DVec3::ZERO, Some(c.sample)))
                        };
                        if let Some((p, nrm, vw, sample)) = hit {
                            to = p;
                            let vn = (*vh - vw).dot(nrm);
                            if vn < 0.0 {
                                *vh -= nrm * vn;
                                if let Some(k) = sample {
                                    let j = nrm * (masses[i] * vn);
                                    hits.push((s as u32, wall.triangle[k], j));
                                }
                            }
                            guarded += 1;
                        }
                    }
                    for a in 0..3 {
                        if d.periodic[a] {
                            let l = d.max[a] - d.min[a];
                            to[a] = d.min[a] + (to[a] - d.min[a]).rem_euclid(l);
                        }
                    }
                    *x = to;
                }
                (hits, guarded)
            })
            .collect();
        // The guard's impulses (triangle, N s) per wall, in particle order (wall_guard.rs).
        let mut guard_impulse: Vec<Vec<(u32, DVec3)>> = vec![Vec::new(); walls.len()];
        let mut guarded = 0;
        for (hits, count) in &chunks {
            for &(s, tri, j) in hits {
                guard_impulse[s as usize].push((tri, j));
            }
            guarded += count;
        }
        // Predicted end-of-step values for the rate evaluation.
        {
            let (hv, hd, he) = (&self.half_velocity, &self.half_density, &self.half_energy);
            let (acc, drho, de) = (&fluid.acceleration, &fluid.density_rate, &fluid.energy_rate);
            fluid
                .velocity
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, v)| *v = hv[i] + (acc[i] + g) * half);
            if !summation {
                fluid
                    .density
                    .par_iter_mut()
                    .enumerate()
                    .for_each(|(i, r)| *r = hd[i] + drho[i] * half);
            }
            fluid
                .energy
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, e)| *e = he[i] + de[i] * half);
        }
        timings.integrate += t0.elapsed().as_secs_f64();
        let t = match self.evaluate_walls_checked(fluid, walls, true) {
            Ok(t) => t,
            Err(e) => {
                self.restore(fluid);
                return Err(e);
            }
        };
        timings.add(&t);
        // The momentum the guard removed went into the wall (Newton's third law): booked on the
        // crossed triangle after the wall forces of the end-of-step evaluation.
        for (wall, hits) in walls.iter_mut().zip(&guard_impulse) {
            for &(tri, j) in hits {
                wall.triangle_force[tri as usize] += j / dt;
            }
        }
        let t1 = Instant::now();
        {
            let (hv, hd, he) = (&self.half_velocity, &self.half_density, &self.half_energy);
            let (acc, drho, de) = (&fluid.acceleration, &fluid.density_rate, &fluid.energy_rate);
            let (phase, floors) = (&fluid.phase, &self.density_floor);
            fluid
                .velocity
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, v)| *v = hv[i] + (acc[i] + g + extra(i)) * half);
            if !summation {
                // Below the density of the pressure floor the pressure no longer changes, so
                // the density is held there (spray and splash particles do not drain).
                fluid.density.par_iter_mut().enumerate().for_each(|(i, r)| {
                    *r = (hd[i] + drho[i] * half).max(floors[phase[i] as usize]);
                });
            }
            fluid
                .energy
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, e)| *e = he[i] + de[i] * half);
        }
        self.update_pressure(fluid);
        let time = fluid.time + dt;
        // Instability check before committing.
        let (lo, hi) = self.density_range;
        let mut max_speed: f64 = 0.0;
        let mut ratio = (f64::INFINITY, 0.0f64);
        // Non-finite values first (they are the root cause when present), then bounds.
        let bad = (0..n).find(|&i| {
            !(fluid.position[i].is_finite()
                && fluid.velocity[i].is_finite()
                && fluid.density[i].is_finite()
                && fluid.energy[i].is_finite())
        });
        if let Some(i) = bad {
            let err = SphError::Unstable {
                id: fluid.id[i],
                index: i,
                time,
                position: fluid.position[i],
                cause: InstabilityCause::NotFinite,
            };
            self.restore(fluid);
            return Err(err);
        }
        for i in 0..n {
            let v = fluid.velocity[i];
            let x = fluid.position[i];
            let rho = fluid.density[i];
            let rho0 = self.consts[fluid.phase[i] as usize].rho0;
            let cause = if !(x.is_finite()
                && v.is_finite()
                && rho.is_finite()
                && fluid.energy[i].is_finite())
            {
                Some(InstabilityCause::NotFinite)
            } else if v.length() > self.speed_bound {
                Some(InstabilityCause::SpeedBound {
                    speed: v.length(),
                    bound: self.speed_bound,
                })
            } else if rho < lo * rho0 || rho > hi * rho0 {
                Some(InstabilityCause::DensityRange { density: rho })
            } else {
                None
            };
            if let Some(cause) = cause {
                let err = SphError::Unstable {
                    id: fluid.id[i],
                    index: i,
                    time,
                    position: x,
                    cause,
                };
                self.restore(fluid);
                return Err(err);
            }
            max_speed = max_speed.max(v.length());
            ratio = (ratio.0.min(rho / rho0), ratio.1.max(rho / rho0));
        }
        fluid.time = time;
        crate::particle_shifting::apply(
            self.settings.shifting,
            self.settings.spacing,
            &d,
            &self.grid,
            walls,
            &self.wall_grids,
            &self.surface_grids,
            &self.occlusion,
            &self.kernel,
            fluid,
            dt,
            max_speed,
        );
        // Removal of particles outside the domain (non-periodic axes).
        let keep: Vec<bool> = fluid
            .position
            .iter()
            .map(|p| (0..3).all(|a| d.periodic[a] || (p[a] >= d.min[a] && p[a] <= d.max[a])))
            .collect();
        let removed_ids: Vec<u64> = fluid
            .id
            .iter()
            .zip(&keep)
            .filter(|(_, k)| !**k)
            .map(|(id, _)| *id)
            .collect();
        let removed = fluid.retain_by_mask(&keep);
        timings.integrate += t1.elapsed().as_secs_f64();
        Ok(SphStepReport {
            dt,
            time,
            removed,
            removed_ids,
            guarded,
            triangle_force: walls.iter().map(|w| w.triangle_force.clone()).collect(),
            max_speed,
            density_ratio: if n > 0 { ratio } else { (1.0, 1.0) },
            interactions: self.last_interactions,
            timings,
        })
    }

    /// One adaptive step: `dt = min(stable_dt, max_dt)` (s).
    pub fn step_adaptive(
        &mut self,
        fluid: &mut Fluid,
        walls: &mut [WallSet],
        extra_acceleration: Option<&[DVec3]>,
        max_dt: f64,
    ) -> Result<SphStepReport, SphError> {
        if !fluid.rates_valid {
            self.evaluate(fluid, walls)?;
        }
        let (dt, _) = self.limits(fluid, extra_acceleration).min();
        self.step(fluid, walls, extra_acceleration, dt.min(max_dt))
    }

    fn restore(&mut self, fluid: &mut Fluid) {
        if let Some(b) = &self.backup {
            fluid.clone_from(b);
        }
    }

    /// Kernel interpolation of the fluid at `points` (m): Shepard-normalised velocity, density
    /// and pressure, the pressure gradient and the kernel sum (fluid fraction).
    pub fn interpolate(&mut self, fluid: &Fluid, points: &[DVec3]) -> Vec<FluidSample> {
        self.build_fluid_grid(&fluid.position);
        let (grid, kernel) = (&self.grid, &self.kernel);
        let support = kernel.support();
        points
            .par_iter()
            .with_min_len(64)
            .map(|q| {
                let (mut s, mut v, mut rho, mut p) = (0.0, DVec3::ZERO, 0.0, 0.0);
                grid.for_each_within(&fluid.position, *q, support, |j, _, r2| {
                    let w = kernel.value(r2.sqrt()) * fluid.mass[j] / fluid.density[j];
                    s += w;
                    v += fluid.velocity[j] * w;
                    rho += fluid.density[j] * w;
                    p += fluid.pressure[j] * w;
                });
                if s <= 0.0 {
                    return FluidSample {
                        velocity: DVec3::ZERO,
                        density: 0.0,
                        pressure: 0.0,
                        pressure_gradient: DVec3::ZERO,
                        fraction: 0.0,
                    };
                }
                let pm = p / s;
                let mut gp = DVec3::ZERO;
                grid.for_each_within(&fluid.position, *q, support, |j, d, r2| {
                    if r2 > 0.0 {
                        gp += kernel.gradient(d, r2.sqrt())
                            * (fluid.mass[j] / fluid.density[j] * (fluid.pressure[j] - pm));
                    }
                });
                FluidSample {
                    velocity: v / s,
                    density: rho / s,
                    pressure: pm,
                    pressure_gradient: gp,
                    fraction: s,
                }
            })
            .collect()
    }
}

/// The no-penetration guard's hits in one chunk of particles: (wall set, triangle, impulse in
/// N s) in particle order, and the number of drifts it stopped.
type GuardHits = (Vec<(u32, u32, DVec3)>, usize);

/// Bounds of the fluid's cell grid (m): the domain on periodic axes; on the others the particles'
/// bounding box plus one support radius and one cell, snapped outwards to the domain's own cell
/// lattice (cells of half the support from `domain.min`) and clamped to the domain's grid. The
/// snapping keeps the cells (and so the cell order every gather follows) those of the whole-domain
/// grid, while a small fluid in a large domain no longer pays for the empty cells every step
/// (27 particles in a 4 m box at dx = 0.01 had 19 M cells rebuilt per step). Falls back to the
/// domain when there is no finite position.
fn fluid_grid_bounds(domain: &Domain, support: f64, positions: &[DVec3]) -> (DVec3, DVec3) {
    let (lo, hi) = positions.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let (mut min, mut max) = (domain.min, domain.max);
    let cell = 0.5 * support;
    for a in 0..3 {
        if domain.periodic[a] || !(lo[a].is_finite() && hi[a].is_finite()) || cell <= 0.0 {
            continue;
        }
        let full = ((domain.max[a] - domain.min[a]) / cell).ceil().max(1.0);
        let margin = support + cell;
        let k0 = ((lo[a] - margin - domain.min[a]) / cell)
            .floor()
            .clamp(0.0, full - 1.0);
        let k1 = ((hi[a] + margin - domain.min[a]) / cell)
            .ceil()
            .clamp(k0 + 1.0, full);
        min[a] = domain.min[a] + k0 * cell;
        max[a] = if k1 >= full {
            domain.max[a]
        } else {
            domain.min[a] + k1 * cell
        };
    }
    (min, max)
}
