//! Numbers derived from a scene before it runs (for `grit check` and for validation): particle
//! counts, sound speed and Mach number, time-step limits and which one binds, a memory estimate.

use crate::emit::diameter::mean_volume;
use crate::emit::disc_packing::{disc_particles, flow_fraction, packed_area};
use crate::scene::{BlockContent, Material, Scene, SoundSpeed, TimeStepSpec};
use grit_dem::hertz::contact_time;

/// Steps per Hertz contact a grain step must resolve [-] (the contact duration itself is
/// `grit_dem::hertz::contact_time`, Johnson 1985 eq. 11.24).
pub const STEPS_PER_CONTACT: f64 = 20.0;

/// Bytes per fluid particle: state (position, velocity, density, mass, pressure: 64 B), rates and
/// predictor copies (56 B), neighbour cell index and sort keys (16 B), and a stored pair list of
/// about 60 neighbours x 4 B. An estimate, stated so the limit means something.
pub const FLUID_BYTES_PER_PARTICLE: u64 = 400;
/// Bytes per grain: state with rotation (~120 B), contact history and coupling scratch (~180 B).
pub const GRAIN_BYTES_PER_PARTICLE: u64 = 300;

/// Grain lattice pitch in a grain block over the largest diameter [-].
pub const GRAIN_BLOCK_PITCH: f64 = 1.1;

/// Which stability limit a time step comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DtLimitKind {
    /// Courant: cfl h / (c + v_max).
    Cfl,
    /// Viscous diffusion: 0.125 h^2 / nu.
    Viscous,
    /// Body force: 0.25 sqrt(h / |g|).
    Force,
    /// Hertz contact of the smallest grain at the reference speed, over 20 steps.
    Contact,
}

/// One time-step limit [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtLimit {
    /// Which limit.
    pub kind: DtLimitKind,
    /// Largest stable step [s].
    pub dt: f64,
}

/// Numbers derived from a scene.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DerivedNumbers {
    /// Largest speed the scene sets [m/s]: jets, moving walls, free fall over a block's height.
    pub reference_speed: f64,
    /// Smoothing length h [m], if there is a fluid.
    pub smoothing_length: Option<f64>,
    /// Fluid particle mass rho_0 dx^3 [kg] of a lattice (block) particle; a jet's particles
    /// carry rho_0 a dx, a their share of the nozzle area (within 20 % of dx^2).
    pub fluid_particle_mass: Option<f64>,
    /// Numerical sound speed [m/s].
    pub sound_speed: Option<f64>,
    /// reference_speed / sound_speed [-].
    pub mach: Option<f64>,
    /// Fluid particles placed at t = 0.
    pub fluid_initial: u64,
    /// Fluid particles the jets emit until `end_time`.
    pub fluid_emitted: u64,
    /// Grains (parcels) placed at t = 0.
    pub grains_initial: u64,
    /// Grain parcels the jets emit until `end_time` (expected value).
    pub grains_emitted: u64,
    /// Upper bound of the particles present at once (initial + emitted).
    pub peak_particles: u64,
    /// Per jet, in the scene's order: the emitted flow over the nominal rho (pi d^2 / 4) V [-]
    /// (`JetEmitter::flow_fraction`: 1 to round-off, the ring packing tiles the nozzle; a value
    /// away from 1 would mean the emitter lost flow).
    pub jet_flow: Vec<f64>,
    /// Every applicable time-step limit.
    pub dt_limits: Vec<DtLimit>,
    /// The fluid step (smallest fluid limit) [s].
    pub fluid_dt: Option<f64>,
    /// The grain step (contact limit) [s].
    pub grain_dt: Option<f64>,
    /// The limit that binds the step the run will take (smallest of all for `Fixed`, smallest
    /// fluid limit for `Adaptive`; `Contact` for a grain-only scene).
    pub binding: Option<DtLimitKind>,
    /// Grain sub-steps per fluid step (1 when the grains need none).
    pub grain_substeps: u64,
    /// Memory estimate at the peak particle count [bytes].
    pub memory_bytes: u64,
}

impl DerivedNumbers {
    /// The smallest limit of all kinds [s].
    pub fn smallest_limit(&self) -> Option<DtLimit> {
        self.dt_limits
            .iter()
            .copied()
            .min_by(|a, b| a.dt.total_cmp(&b.dt))
    }
}

/// Reference speed [m/s] of a scene: see [`DerivedNumbers::reference_speed`].
pub fn reference_speed(scene: &Scene) -> f64 {
    let g = scene.gravity.length();
    let mut v: f64 = 0.0;
    for (_, jet) in scene.jets() {
        v = v.max(jet.speed.abs());
    }
    for (_, block) in scene.blocks() {
        let height = (block.max - block.min)
            .abs()
            .dot(scene.gravity.normalize_or_zero())
            .abs();
        v = v.max((2.0 * g * height).sqrt() + block.velocity.length());
    }
    let reach = (scene.domain.max - scene.domain.min).length();
    for body in &scene.bodies {
        v = v.max(crate::scene::motion_max_speed(&body.motion, reach));
    }
    if v == 0.0 {
        // Still fluid: free fall over the domain height along gravity.
        let height = (scene.domain.max - scene.domain.min)
            .dot(scene.gravity.normalize_or_zero())
            .abs();
        v = (2.0 * g * height).sqrt();
    }
    v
}

fn lattice_count(extent: glam::DVec3, pitch: f64) -> u64 {
    if !(pitch > 0.0) {
        return 0;
    }
    let n = (extent / pitch).floor().max(glam::DVec3::ZERO);
    (n.x * n.y * n.z).min(u64::MAX as f64) as u64
}

impl Scene {
    /// Derived numbers; values that need invalid inputs come out as NaN or `None` (run
    /// [`Scene::validate`] for the reasons).
    pub fn derived(&self) -> DerivedNumbers {
        let mut out = DerivedNumbers {
            reference_speed: reference_speed(self),
            grain_substeps: 1,
            ..Default::default()
        };
        let v = out.reference_speed;
        let g = self.gravity.length();
        let mut fluid_limits = Vec::new();
        if let (Some(fluid), Some((rho, mu))) = (&self.fluid, self.fluid_material()) {
            let h = fluid.smoothing_length();
            out.smoothing_length = Some(h);
            out.fluid_particle_mass = Some(rho * fluid.spacing.powi(3));
            let c = match fluid.eos.sound_speed() {
                SoundSpeed::Auto { mach } => v / mach,
                SoundSpeed::Value(c) => *c,
            };
            out.sound_speed = Some(c);
            out.mach = Some(v / c);
            let cfl = match self.time_step {
                TimeStepSpec::Adaptive { cfl } => cfl,
                TimeStepSpec::Fixed(_) => 0.25,
            };
            fluid_limits.push(DtLimit {
                kind: DtLimitKind::Cfl,
                dt: cfl * h / (c + v),
            });
            if mu > 0.0 {
                fluid_limits.push(DtLimit {
                    kind: DtLimitKind::Viscous,
                    dt: 0.125 * h * h * rho / mu,
                });
            }
            if g > 0.0 {
                fluid_limits.push(DtLimit {
                    kind: DtLimitKind::Force,
                    dt: 0.25 * (h / g).sqrt(),
                });
            }
            for (_, block) in self.blocks() {
                if block.content == BlockContent::Fluid {
                    out.fluid_initial += lattice_count(block.max - block.min, fluid.spacing);
                }
            }
            for (_, jet) in self.jets() {
                let n_disc = disc_particles(jet.diameter, fluid.spacing).len() as u64;
                out.jet_flow
                    .push(flow_fraction(jet.diameter, fluid.spacing));
                let open = (jet.stop.min(self.end_time) - jet.start).max(0.0);
                let layers = (open * jet.speed / fluid.spacing).floor().max(0.0) as u64;
                out.fluid_emitted += n_disc * layers;
            }
        }
        if let (Some(grains), Some(Material::Solid { .. })) = (&self.grains, self.grain_material())
        {
            let (d_min, d_max) = grains.diameter.bounds();
            for (_, block) in self.blocks() {
                if block.content == BlockContent::Grains {
                    out.grains_initial +=
                        lattice_count(block.max - block.min, GRAIN_BLOCK_PITCH * d_max);
                }
            }
            let v_grain = mean_volume(&grains.diameter);
            if let Some(dx) = self.fluid.as_ref().map(|f| f.spacing) {
                for (_, jet) in self.jets() {
                    let area = packed_area(jet.diameter, dx);
                    let open = (jet.stop.min(self.end_time) - jet.start).max(0.0);
                    let volume = jet.grain_volume_fraction * area * jet.speed * open;
                    out.grains_emitted += (volume / (jet.parcel_weight * v_grain)).max(0.0) as u64;
                }
            }
            out.grain_dt = self.contact_dt(d_min, v);
        }
        let fluid_dt = fluid_limits
            .iter()
            .copied()
            .min_by(|a, b| a.dt.total_cmp(&b.dt));
        out.fluid_dt = fluid_dt.map(|l| l.dt);
        out.dt_limits = fluid_limits;
        if let Some(dt) = out.grain_dt {
            out.dt_limits.push(DtLimit {
                kind: DtLimitKind::Contact,
                dt,
            });
        }
        out.binding = match (self.time_step, fluid_dt) {
            (TimeStepSpec::Adaptive { .. }, Some(l)) => Some(l.kind),
            _ => out.smallest_limit().map(|l| l.kind),
        };
        if let (Some(fdt), Some(gdt)) = (out.fluid_dt, out.grain_dt)
            && matches!(self.time_step, TimeStepSpec::Adaptive { .. })
            && gdt > 0.0
            && fdt.is_finite()
        {
            out.grain_substeps = (fdt / gdt).ceil().max(1.0) as u64;
        }
        let fluid_peak = out.fluid_initial + out.fluid_emitted;
        let grain_peak = out.grains_initial + out.grains_emitted;
        out.peak_particles = fluid_peak + grain_peak;
        out.memory_bytes = fluid_peak
            .saturating_mul(FLUID_BYTES_PER_PARTICLE)
            .saturating_add(grain_peak.saturating_mul(GRAIN_BYTES_PER_PARTICLE));
        out
    }

    /// Grain step [s]: the Hertz contact time of the smallest grain (DIAMETER `d_min`) hitting
    /// the stiffest partner (another grain or any body's material) at speed `v`, over
    /// [`STEPS_PER_CONTACT`].
    fn contact_dt(&self, d_min: f64, v: f64) -> Option<f64> {
        let grain = self.grain_material()?;
        let compliance = grain.compliance()?;
        let r = 0.5 * d_min;
        let m = grain.density() * std::f64::consts::PI / 6.0 * d_min.powi(3);
        // Grain-grain: m* = m/2, R* = R/2, 1/E* = 2 (1 - nu^2)/E.
        let mut dt = contact_time(0.5 * m, 0.5 * r, 1.0 / (2.0 * compliance), v);
        for body in &self.bodies {
            if let Some(wall) = self
                .materials
                .get(&body.material)
                .and_then(Material::compliance)
            {
                dt = dt.min(contact_time(m, r, 1.0 / (compliance + wall), v));
            }
        }
        Some(dt / STEPS_PER_CONTACT)
    }
}
