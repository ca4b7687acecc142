//! The grain set: a struct of arrays of spheres with stable ids.

use crate::error::DemError;
use crate::material::DemMaterial;
use glam::DVec3;

/// Spherical grains as a struct of arrays. Index `i` of every array describes grain `i`;
/// `id[i]` is stable across `push` and `retain` (contact histories follow ids, not indices).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Grains {
    /// Stable ids, unique within the set.
    pub id: Vec<u64>,
    /// Centre positions [m].
    pub position: Vec<DVec3>,
    /// Centre velocities [m/s].
    pub velocity: Vec<DVec3>,
    /// Radii [m] (radii, not diameters).
    pub radius: Vec<f64>,
    /// Masses [kg].
    pub mass: Vec<f64>,
    /// Material index into the solver's material list.
    pub material: Vec<u16>,
    /// Angular velocities [rad/s]; `None` when rotation is off (the default).
    pub angular_velocity: Option<Vec<DVec3>>,
    /// Next id handed out by `push`.
    pub(crate) next_id: u64,
    /// Bumped on every structural change (push, retain) so solvers can remap their histories.
    pub(crate) layout_version: u64,
}

impl Grains {
    /// An empty set without rotation.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set that tracks angular velocity (needed when the solver's `rotation` is on).
    pub fn with_rotation() -> Self {
        Self {
            angular_velocity: Some(Vec::new()),
            ..Self::default()
        }
    }

    /// Number of grains.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when the set holds no grain.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// A counter that changes whenever grains are added or removed.
    pub fn layout_version(&self) -> u64 {
        self.layout_version
    }

    /// Adds one grain (position [m], velocity [m/s], radius [m], mass [kg], material index) and
    /// returns its new stable id. Rejects a non-positive or non-finite radius or mass and
    /// non-finite vectors, naming the would-be index.
    pub fn push(
        &mut self,
        position: DVec3,
        velocity: DVec3,
        radius: f64,
        mass: f64,
        material: u16,
    ) -> Result<u64, DemError> {
        let index = self.len();
        let id = self.next_id;
        let bad = |field, value| {
            Err(DemError::Grain {
                index,
                id,
                field,
                value,
            })
        };
        if !(radius.is_finite() && radius > 0.0) {
            return bad("radius", radius);
        }
        if !(mass.is_finite() && mass > 0.0) {
            return bad("mass", mass);
        }
        if !position.is_finite() {
            return bad("position", first_bad(position));
        }
        if !velocity.is_finite() {
            return bad("velocity", first_bad(velocity));
        }
        self.id.push(id);
        self.position.push(position);
        self.velocity.push(velocity);
        self.radius.push(radius);
        self.mass.push(mass);
        self.material.push(material);
        if let Some(w) = &mut self.angular_velocity {
            w.push(DVec3::ZERO);
        }
        self.next_id += 1;
        self.layout_version += 1;
        Ok(id)
    }

    /// Adds a solid sphere whose mass follows from the material density:
    /// m = 4/3 pi r^3 rho. `materials[material]` must exist.
    pub fn push_sphere(
        &mut self,
        position: DVec3,
        velocity: DVec3,
        radius: f64,
        material: u16,
        materials: &[DemMaterial],
    ) -> Result<u64, DemError> {
        let mat = materials
            .get(material as usize)
            .ok_or(DemError::UnknownMaterial {
                index: self.len(),
                what: "grain",
                material,
                available: materials.len(),
            })?;
        let mass = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * mat.density;
        self.push(position, velocity, radius, mass, material)
    }

    /// Keeps the grains whose `keep[i]` is true, in their order, and returns how many were
    /// removed. `keep` must have one entry per grain; a shorter mask keeps the grains it does not
    /// cover.
    pub fn retain_mask(&mut self, keep: &[bool]) -> usize {
        let n = self.len();
        let kept = |i: usize| keep.get(i).copied().unwrap_or(true);
        let mut w = 0;
        for i in 0..n {
            if kept(i) {
                self.id.swap(w, i);
                self.position.swap(w, i);
                self.velocity.swap(w, i);
                self.radius.swap(w, i);
                self.mass.swap(w, i);
                self.material.swap(w, i);
                if let Some(a) = &mut self.angular_velocity {
                    a.swap(w, i);
                }
                w += 1;
            }
        }
        self.id.truncate(w);
        self.position.truncate(w);
        self.velocity.truncate(w);
        self.radius.truncate(w);
        self.mass.truncate(w);
        self.material.truncate(w);
        if let Some(a) = &mut self.angular_velocity {
            a.truncate(w);
        }
        if w != n {
            self.layout_version += 1;
        }
        n - w
    }

    /// Moment of inertia [kg m^2] of grain `i` as a solid sphere, 2/5 m r^2.
    pub fn inertia(&self, i: usize) -> f64 {
        0.4 * self.mass[i] * self.radius[i] * self.radius[i]
    }

    /// Total linear momentum [kg m/s].
    pub fn momentum(&self) -> DVec3 {
        self.mass
            .iter()
            .zip(&self.velocity)
            .fold(DVec3::ZERO, |s, (m, v)| s + *m * *v)
    }

    /// Total translational plus rotational kinetic energy [J].
    pub fn kinetic_energy(&self) -> f64 {
        let mut e: f64 = self
            .mass
            .iter()
            .zip(&self.velocity)
            .map(|(m, v)| 0.5 * m * v.length_squared())
            .sum();
        if let Some(w) = &self.angular_velocity {
            e += (0..self.len())
                .map(|i| 0.5 * self.inertia(i) * w[i].length_squared())
                .sum::<f64>();
        }
        e
    }

    /// Checks array lengths and every value; errors name the grain and the value.
    pub fn validate(&self, materials: usize) -> Result<(), DemError> {
        self.validate_lengths()?;
        self.validate_values(materials)
    }

    /// Checks that every array has one entry per grain; the error names the array.
    pub fn validate_lengths(&self) -> Result<(), DemError> {
        let n = self.len();
        let check = |field, len| {
            if len != n {
                Err(DemError::LengthMismatch {
                    field,
                    len,
                    expected: n,
                })
            } else {
                Ok(())
            }
        };
        check("id", self.id.len())?;
        check("velocity", self.velocity.len())?;
        check("radius", self.radius.len())?;
        check("mass", self.mass.len())?;
        check("material", self.material.len())?;
        if let Some(w) = &self.angular_velocity {
            check("angular_velocity", w.len())?;
        }
        Ok(())
    }

    /// Checks every value (arrays of equal length assumed); errors name the grain and value.
    fn validate_values(&self, materials: usize) -> Result<(), DemError> {
        let n = self.len();
        // Fast pass without early exit (vectorises); the detailed loop below runs only to name
        // the first bad value.
        let mut ok = true;
        for ((((r, m), x), v), mat) in self
            .radius
            .iter()
            .zip(&self.mass)
            .zip(&self.position)
            .zip(&self.velocity)
            .zip(&self.material)
        {
            ok &= (*r > 0.0) & (*r < f64::INFINITY) & (*m > 0.0) & (*m < f64::INFINITY);
            ok &= x.is_finite() & v.is_finite();
            ok &= (*mat as usize) < materials;
        }
        if ok {
            return Ok(());
        }
        for i in 0..n {
            let id = self.id[i];
            let bad = |field, value| {
                Err(DemError::Grain {
                    index: i,
                    id,
                    field,
                    value,
                })
            };
            let r = self.radius[i];
            if !(r.is_finite() && r > 0.0) {
                return bad("radius", r);
            }
            let m = self.mass[i];
            if !(m.is_finite() && m > 0.0) {
                return bad("mass", m);
            }
            if !self.position[i].is_finite() {
                return bad("position", first_bad(self.position[i]));
            }
            if !self.velocity[i].is_finite() {
                return bad("velocity", first_bad(self.velocity[i]));
            }
            if self.material[i] as usize >= materials {
                return Err(DemError::UnknownMaterial {
                    index: i,
                    what: "grain",
                    material: self.material[i],
                    available: materials,
                });
            }
        }
        Ok(())
    }
}

fn first_bad(v: DVec3) -> f64 {
    v.to_array()
        .into_iter()
        .find(|x| !x.is_finite())
        .unwrap_or(f64::NAN)
}
