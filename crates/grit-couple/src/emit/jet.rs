//! A circular jet nozzle: fluid particles layer by layer at the spacing (concentric-ring packing,
//! see [`super::disc_packing`]), grains seeded at a volume fraction with parcel weights.
//!
//! Layer l leaves the nozzle plane at t_l = start + l dx / V and is placed at
//! origin + (V (t - t_l)) n when emitted at time t >= t_l, so the emitted column is the plug flow
//! of speed V regardless of the step size. Each particle has the mass rho a dx of its share a of
//! the nozzle area, and the shares tile the nozzle, so the mass flux is rho (pi d^2 / 4) V at
//! every spacing ([`JetEmitter::effective_area`]).
//!
//! Grains: the k-th grain of the jet has DIAMETER quantile(u(seed, k)) and a position in the layer
//! drawn from the same counter-based generator keyed by k; it is emitted as soon as the grain
//! volume emitted so far plus its own real volume (w pi d^3/6) fits into phi x (fluid volume
//! emitted so far). The state ([`JetState`]) is three numbers, so a restart continues the same
//! sequence.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::diameter::quantile;
use super::disc_packing::{DiscParticle, disc_particles, flow_fraction, plane_basis};
use super::mass_ledger::MassLedger;
use super::particles::{FluidParticles, GrainParticles};
use crate::rng::{Stream, uniform};
use crate::scene::{DiameterDistribution, JetSpec};

/// Why a jet cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub enum EmitError {
    /// `direction` is zero or not finite: give the jet's direction vector.
    Direction {
        /// The value given.
        value: DVec3,
    },
    /// The nozzle `diameter` holds no particle at this spacing: refine the spacing or widen the
    /// nozzle (at least one spacing).
    TooNarrow {
        /// Nozzle diameter [m].
        diameter: f64,
        /// Fluid spacing [m].
        spacing: f64,
    },
    /// A value that must be positive and finite is not: name and value given.
    NotPositive {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

impl std::fmt::Display for EmitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EmitError::Direction { value } => {
                write!(f, "jet direction {value} is zero or not finite")
            }
            EmitError::TooNarrow { diameter, spacing } => {
                write!(
                    f,
                    "nozzle diameter {diameter} m holds no particle at spacing {spacing} m"
                )
            }
            EmitError::NotPositive { field, value } => {
                write!(f, "{field} must be > 0, got {value}")
            }
        }
    }
}

/// The grain part of a jet.
#[derive(Debug, Clone, PartialEq)]
pub struct JetGrains {
    /// Grain DIAMETER distribution [m].
    pub diameter: DiameterDistribution,
    /// Grain density [kg/m^3].
    pub density: f64,
    /// Grain volume fraction phi [-].
    pub volume_fraction: f64,
    /// Parcel weight w [-].
    pub parcel_weight: f64,
}

/// Everything a restart needs to continue a jet exactly.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct JetState {
    /// Fluid layers emitted.
    pub layers: u64,
    /// Grain parcels emitted (the counter of the grain random numbers).
    pub grains: u64,
    /// Real grain volume emitted [m^3].
    pub grain_volume: f64,
    /// Grains of the last two layers in the plug frame (u, v, z) [m] with their radius [m], to
    /// keep new grains from overlapping them.
    pub recent: Vec<(DVec3, f64)>,
}

/// Position attempts per grain before it waits for the next layer.
pub const PLACEMENT_ATTEMPTS: u64 = 32;

/// A running jet.
#[derive(Debug, Clone, PartialEq)]
pub struct JetEmitter {
    origin: DVec3,
    direction: DVec3,
    e1: DVec3,
    e2: DVec3,
    radius: f64,
    speed: f64,
    start: f64,
    stop: f64,
    spacing: f64,
    offsets: Vec<DiscParticle>,
    fluid_density: f64,
    grains: Option<JetGrains>,
    seed: u64,
    state: JetState,
}

impl JetEmitter {
    /// Builds a jet from its spec at fluid `spacing` [m] and `fluid_density` [kg/m^3]; `grains`
    /// when it carries grains; `seed` keys its random numbers (mix in the emitter index when a
    /// scene has several jets).
    pub fn new(
        spec: &JetSpec,
        spacing: f64,
        fluid_density: f64,
        grains: Option<JetGrains>,
        seed: u64,
    ) -> Result<JetEmitter, EmitError> {
        let direction = spec.direction.normalize_or_zero();
        if !(direction.is_finite() && direction.length() > 0.5) {
            return Err(EmitError::Direction {
                value: spec.direction,
            });
        }
        for (field, value) in [
            ("speed", spec.speed),
            ("spacing", spacing),
            ("fluid density", fluid_density),
            ("diameter", spec.diameter),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(EmitError::NotPositive { field, value });
            }
        }
        let offsets = disc_particles(spec.diameter, spacing);
        if offsets.is_empty() {
            return Err(EmitError::TooNarrow {
                diameter: spec.diameter,
                spacing,
            });
        }
        let (e1, e2) = plane_basis(direction);
        Ok(JetEmitter {
            origin: spec.origin,
            direction,
            e1,
            e2,
            radius: 0.5 * spec.diameter,
            speed: spec.speed,
            start: spec.start,
            stop: spec.stop,
            spacing,
            offsets,
            fluid_density,
            grains: grains.filter(|g| g.volume_fraction > 0.0),
            seed,
            state: JetState::default(),
        })
    }

    /// Particles per layer.
    pub fn particles_per_layer(&self) -> usize {
        self.offsets.len()
    }

    /// Effective jet area [m^2], the sum of the particles' area shares: pi d^2 / 4 to round-off
    /// (the mass flux is rho A V).
    pub fn effective_area(&self) -> f64 {
        self.offsets.iter().map(|p| p.area).sum()
    }

    /// Share of the nominal flow rho (pi d^2 / 4) V that the jet carries [-]: 1 to round-off
    /// (`disc_packing::flow_fraction`).
    pub fn flow_fraction(&self) -> f64 {
        flow_fraction(2.0 * self.radius, self.spacing)
    }

    /// Fluid mass flow rate rho A V [kg/s] while open.
    pub fn mass_flow_rate(&self) -> f64 {
        self.fluid_density * self.effective_area() * self.speed
    }

    /// Fluid mass of one layer rho A dx [kg] (its particles' masses rho a dx summed).
    pub fn layer_mass(&self) -> f64 {
        self.offsets.iter().map(|p| self.particle_mass(p)).sum()
    }

    /// Mass rho a dx [kg] of the particle standing for the area share a of `p`.
    fn particle_mass(&self, p: &DiscParticle) -> f64 {
        self.fluid_density * p.area * self.spacing
    }

    /// The restart state.
    pub fn state(&self) -> JetState {
        self.state.clone()
    }

    /// Continues from a saved state.
    pub fn restore(&mut self, state: JetState) {
        self.state = state;
    }

    /// Emission time of layer `l` [s].
    fn layer_time(&self, l: u64) -> f64 {
        self.start + l as f64 * self.spacing / self.speed
    }

    /// Emits every layer due by time `t` [s] into `fluid` (and its grains into `grains`),
    /// booking them in the ledgers. Returns (fluid particles, grain parcels) emitted.
    pub fn emit_until(
        &mut self,
        t: f64,
        fluid: &mut FluidParticles,
        grains: &mut GrainParticles,
        fluid_ledger: &mut MassLedger,
        grain_ledger: &mut MassLedger,
    ) -> (usize, usize) {
        let (mut nf, mut ng) = (0, 0);
        let velocity = self.direction * self.speed;
        loop {
            let l = self.state.layers;
            let tl = self.layer_time(l);
            if tl > t || tl >= self.stop {
                break;
            }
            let axial = self.speed * (t - tl);
            let centre = self.origin + self.direction * axial;
            for p in &self.offsets {
                let m = self.particle_mass(p);
                fluid.push(
                    centre + p.u * self.e1 + p.v * self.e2,
                    velocity,
                    m,
                    self.fluid_density,
                    0.0,
                );
                fluid_ledger.emit(m);
                nf += 1;
            }
            self.state.layers += 1;
            // Forget grains more than two layers behind the new one.
            let keep_from = -(l as f64) * self.spacing - 2.0 * self.spacing;
            self.state.recent.retain(|(p, _)| p.z >= keep_from);
            if let Some(g) = &self.grains {
                let target = g.volume_fraction
                    * self.effective_area()
                    * self.spacing
                    * self.state.layers as f64;
                loop {
                    let k = self.state.grains;
                    let d = quantile(&g.diameter, uniform(self.seed, Stream::GrainDiameter, k, 0));
                    let v_real = std::f64::consts::PI / 6.0 * d * d * d;
                    if self.state.grain_volume + g.parcel_weight * v_real > target {
                        break;
                    }
                    let r_max = (self.radius - 0.5 * d).max(0.0);
                    // Plug-frame coordinates: z = (offset within the layer) - l dx.
                    let layer_z = -(l as f64) * self.spacing;
                    let mut placed = None;
                    for attempt in 0..PLACEMENT_ATTEMPTS {
                        let r = r_max * uniform(self.seed, Stream::GrainRadius, k, attempt).sqrt();
                        let phi = 2.0
                            * std::f64::consts::PI
                            * uniform(self.seed, Stream::GrainAzimuth, k, attempt);
                        let z = self.spacing * uniform(self.seed, Stream::GrainAxial, k, attempt);
                        let p = DVec3::new(r * phi.cos(), r * phi.sin(), layer_z + z);
                        if self
                            .state
                            .recent
                            .iter()
                            .all(|(q, rq)| (p - *q).length() > rq + 0.5 * d)
                        {
                            placed = Some(p);
                            break;
                        }
                    }
                    let Some(p) = placed else { break };
                    self.state.recent.push((p, 0.5 * d));
                    let pos = self.origin
                        + self.direction * (axial + p.z - layer_z)
                        + p.x * self.e1
                        + p.y * self.e2;
                    let mass = g.density * v_real;
                    grains.push(pos, velocity, 0.5 * d, mass, g.parcel_weight);
                    grain_ledger.emit(mass * g.parcel_weight);
                    self.state.grains += 1;
                    self.state.grain_volume += g.parcel_weight * v_real;
                    ng += 1;
                }
            }
        }
        (nf, ng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> JetSpec {
        JetSpec {
            origin: DVec3::new(0.0, 0.0, 0.1),
            direction: DVec3::new(0.0, 0.0, -2.0),
            diameter: 0.01,
            speed: 20.0,
            start: 0.0,
            stop: 0.01,
            grain_volume_fraction: 0.0015,
            parcel_weight: 1.0,
        }
    }

    /// The jet carries its nominal flow at every spacing: a 10 mm nozzle at 1 mm holds five
    /// rings of 3 + 9 + 16 + 22 + 28 = 78 particles, at 0.75 mm seven rings; the layer mass is
    /// rho (pi d^2 / 4) dx (the old packing gave 64 and 133 particles, 0.815 and 0.953 of it).
    #[test]
    fn jet_carries_the_nominal_flow() {
        for (dx, n) in [(1e-3, 78usize), (0.75e-3, 140), (1.5e-3, 35)] {
            let jet = JetEmitter::new(&spec(), dx, 1000.0, None, 1).unwrap();
            assert_eq!(jet.particles_per_layer(), n, "{dx}");
            let nominal = std::f64::consts::PI * 0.25e-4;
            assert!((jet.flow_fraction() - 1.0).abs() < 1e-12, "{dx}");
            assert!((jet.layer_mass() - 1000.0 * nominal * dx).abs() < 1e-12 * jet.layer_mass());
            assert!((jet.mass_flow_rate() - 1000.0 * nominal * 20.0).abs() < 1e-9);
        }
    }

    fn grains() -> JetGrains {
        JetGrains {
            diameter: DiameterDistribution::Uniform {
                min: 1e-4,
                max: 5e-4,
            },
            density: 2650.0,
            volume_fraction: 0.0015,
            parcel_weight: 1.0,
        }
    }

    #[test]
    fn mass_flux_and_volume_fraction() {
        let dx = 5e-4;
        let mut jet = JetEmitter::new(&spec(), dx, 1000.0, Some(grains()), 9).unwrap();
        let (mut f, mut g) = (FluidParticles::default(), GrainParticles::default());
        let (mut lf, mut lg) = (MassLedger::default(), MassLedger::default());
        let mut t = 0.0;
        // Irregular steps: the emitted mass must not depend on them.
        while t < 0.005 {
            t += 7.3e-6;
            jet.emit_until(t, &mut f, &mut g, &mut lf, &mut lg);
        }
        // Layers due by t: floor(t V / dx) + 1; mass = rho A V t within one layer.
        let layers = (t * 20.0 / dx).floor() as u64 + 1;
        assert_eq!(jet.state().layers, layers);
        assert_eq!(f.len() as u64, layers * jet.particles_per_layer() as u64);
        let expect = jet.mass_flow_rate() * t;
        let layer_mass = jet.layer_mass();
        assert!((lf.emitted_mass() - expect).abs() <= layer_mass * 1.000001);
        // Grain volume fraction phi within one largest grain of the target.
        let fluid_volume: f64 = f.mass.iter().sum::<f64>() / 1000.0;
        let grain_volume: f64 = (0..g.len()).map(|i| g.parcel_mass(i) / 2650.0).sum();
        let v_max = std::f64::consts::PI / 6.0 * 5e-4f64.powi(3);
        assert!(
            (grain_volume - 0.0015 * fluid_volume).abs() <= v_max,
            "{grain_volume}"
        );
        assert!(g.len() > 100);
        // Grains inside the nozzle cylinder, moving with the jet; layers spaced by dx.
        for i in 0..g.len() {
            let p = g.position[i];
            assert!((p.x * p.x + p.y * p.y).sqrt() + g.radius[i] <= 0.005 + 1e-12);
            assert_eq!(g.velocity[i], DVec3::new(0.0, 0.0, -20.0));
        }
        // Emitted in one call, the layers form the plug-flow column: spaced dx along the axis,
        // the newest one at the nozzle exit.
        let mut jet = JetEmitter::new(&spec(), dx, 1000.0, Some(grains()), 9).unwrap();
        let (mut f, mut g) = (FluidParticles::default(), GrainParticles::default());
        jet.emit_until(100.0 * dx / 20.0, &mut f, &mut g, &mut lf, &mut lg);
        // ... and no two grains overlap.
        assert!(g.len() > 20);
        for i in 0..g.len() {
            for j in i + 1..g.len() {
                let gap = (g.position[i] - g.position[j]).length() - g.radius[i] - g.radius[j];
                assert!(gap > 0.0, "grains {i} and {j} overlap by {}", -gap);
            }
        }
        let n = jet.particles_per_layer();
        assert_eq!(f.len(), 101 * n);
        for l in 0..100 {
            assert!(((f.position[l * n] - f.position[(l + 1) * n]).length() - dx).abs() < 1e-12);
        }
        // The newest layer is centred on the nozzle exit (its rings are symmetric).
        let centre = f.position[100 * n..].iter().sum::<DVec3>() / n as f64;
        assert!((centre - DVec3::new(0.0, 0.0, 0.1)).length() < 1e-12);
    }

    #[test]
    fn jet_stops_and_restart_continues_the_same_sequence() {
        let dx = 5e-4;
        let run = |split: Option<f64>| {
            let mut jet = JetEmitter::new(&spec(), dx, 1000.0, Some(grains()), 9).unwrap();
            let (mut f, mut g) = (FluidParticles::default(), GrainParticles::default());
            let (mut lf, mut lg) = (MassLedger::default(), MassLedger::default());
            let mut t = 0.0;
            while t < 0.02 {
                t += 1e-4;
                if split.is_some_and(|s| (t - s).abs() < 0.5e-4) {
                    // Restart: a new emitter from the same spec, restored state.
                    let st = jet.state();
                    jet = JetEmitter::new(&spec(), dx, 1000.0, Some(grains()), 9).unwrap();
                    let st = st.clone();
                    jet.restore(st);
                }
                jet.emit_until(t, &mut f, &mut g, &mut lf, &mut lg);
            }
            (jet.state(), f, g)
        };
        let (s1, f1, g1) = run(None);
        let (s2, f2, g2) = run(Some(0.0043));
        assert_eq!(s1, s2);
        assert_eq!(g1, g2);
        assert_eq!(f1, f2);
        // Closed at 0.01 s: layers with t_l < stop only.
        assert_eq!(s1.layers, (0.01f64 * 20.0 / dx).ceil() as u64);
    }

    #[test]
    fn bad_jets_are_rejected_with_the_value() {
        let mut s = spec();
        s.direction = DVec3::ZERO;
        assert!(matches!(
            JetEmitter::new(&s, 1e-3, 1000.0, None, 0),
            Err(EmitError::Direction { .. })
        ));
        let s = spec();
        assert!(matches!(
            JetEmitter::new(&s, 0.02, 1000.0, None, 0),
            Err(EmitError::TooNarrow { .. })
        ));
        assert!(matches!(
            JetEmitter::new(&s, 1e-3, -1.0, None, 0),
            Err(EmitError::NotPositive {
                field: "fluid density",
                ..
            })
        ));
    }
}
