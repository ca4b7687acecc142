//! Bodies: a mesh with a pose and a motion (fixed, prescribed or free rigid body). Queries run
//! in the body frame: transform particles with [`Body::to_body`], results back with
//! [`Body::to_world`] and [`Body::vector_to_world`].

use crate::mass_properties::MassProperties;
use crate::{MeshError, SphereContact, SurfaceHit, SurfaceMesh};
use glam::{DMat3, DQuat, DVec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Body frame to world: `x_world = position + rotation * x_body`. Lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// World position of the body-frame origin [m].
    pub position: DVec3,
    /// Rotation from body axes to world axes (unit quaternion).
    pub rotation: DQuat,
}

impl Default for Pose {
    fn default() -> Self {
        Pose {
            position: DVec3::ZERO,
            rotation: DQuat::IDENTITY,
        }
    }
}

/// How a body moves. Prescribed motions are evaluated exactly at each time (no drift); `Free`
/// is integrated from the applied force and torque.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Motion {
    /// Never moves.
    Fixed,
    /// Translates with a constant world velocity [m/s] from its initial pose.
    ConstantVelocity {
        /// Velocity [m/s].
        velocity: DVec3,
    },
    /// Rotates about a fixed world axis (e.g. a Pelton runner): rotation angle
    /// `initial_angle + angular_velocity * t` about `axis` (right-hand rule) through
    /// `axis_point`, applied to the body's initial pose. Several bodies with the same axis and
    /// angular velocity and different `initial_angle`s are buckets of one wheel.
    Rotating {
        /// A point on the axis [m], world frame.
        axis_point: DVec3,
        /// Axis direction (any non-zero length; normalised).
        axis: DVec3,
        /// Angular velocity [rad/s].
        angular_velocity: f64,
        /// Angle [rad] about `axis` (right-hand rule) by which the body is turned from its
        /// initial pose at t = 0; in [-2 pi, 2 pi]. Optional in scene files (default 0).
        #[serde(default)]
        initial_angle: f64,
    },
    /// Pose given at times (strictly increasing) [s]; position interpolated linearly, rotation
    /// by slerp; held constant outside the table. `positions[k]` is the body origin [m],
    /// `rotations[k]` the body-to-world rotation at `times[k]`.
    Tabulated {
        /// Times [s], strictly increasing, at least one.
        times: Vec<f64>,
        /// Origin positions [m], one per time.
        positions: Vec<DVec3>,
        /// Rotations, one per time, as unit quaternions; in RON a tuple `(x, y, z, w)`
        /// (identity: `(0.0, 0.0, 0.0, 1.0)`).
        rotations: Vec<DQuat>,
    },
    /// Free rigid body of uniform density [kg/m^3] (the mesh must be closed and outward),
    /// integrated from the force [N] and torque [N m] passed to [`Body::advance`].
    Free {
        /// Density [kg/m^3].
        density: f64,
    },
}

/// A mesh with a motion. `velocity` is the world velocity of the reference point
/// [`Body::centre`] (the centre of mass for closed meshes, else the bounding-box centre) and
/// `angular_velocity` the world angular velocity [rad/s], so that a surface point moves with
/// `velocity + angular_velocity x (x - centre_world)`.
#[derive(Debug, Clone)]
pub struct Body {
    /// Name (for reports and output).
    pub name: String,
    /// The surface in the body frame.
    pub mesh: SurfaceMesh,
    /// How it moves.
    pub motion: Motion,
    /// Current pose.
    pub pose: Pose,
    /// World velocity of the reference point [m/s].
    pub velocity: DVec3,
    /// World angular velocity [rad/s].
    pub angular_velocity: DVec3,
    initial_pose: Pose,
    centre: DVec3,
    mass: Option<MassProperties>,
    angular_momentum: DVec3,
}

impl Body {
    /// A body at the identity pose (turned by `initial_angle` for `Rotating`). Checks the
    /// motion's parameters (finite values, a non-zero axis, an initial angle within one turn,
    /// increasing times, equal table lengths, positive density) and, for `Free`, that
    /// the mesh is closed and outward-oriented.
    pub fn new(name: &str, mesh: SurfaceMesh, motion: Motion) -> Result<Body, MeshError> {
        let bad = |name: &'static str, value: f64, allowed: &'static str| MeshError::BadParameter {
            name,
            value,
            allowed,
        };
        let mut mass = None;
        match &motion {
            Motion::Fixed => {}
            Motion::ConstantVelocity { velocity } => {
                if !velocity.is_finite() {
                    return Err(bad("velocity", velocity.length(), "finite m/s"));
                }
            }
            Motion::Rotating {
                axis_point,
                axis,
                angular_velocity,
                initial_angle,
            } => {
                if !(initial_angle.is_finite() && initial_angle.abs() <= 2.0 * std::f64::consts::PI)
                {
                    return Err(bad(
                        "initial_angle",
                        *initial_angle,
                        "finite rad in [-2 pi, 2 pi] (radians, not degrees)",
                    ));
                }
                if !axis_point.is_finite() {
                    return Err(bad("axis_point", axis_point.length(), "finite m"));
                }
                if !(axis.is_finite() && axis.length() > 0.0) {
                    return Err(bad("axis", axis.length(), "a finite non-zero vector"));
                }
                if !angular_velocity.is_finite() {
                    return Err(bad("angular_velocity", *angular_velocity, "finite rad/s"));
                }
            }
            Motion::Tabulated {
                times,
                positions,
                rotations,
            } => {
                if times.is_empty() {
                    return Err(bad("times", 0.0, "at least one entry"));
                }
                if positions.len() != times.len() {
                    return Err(bad("positions", positions.len() as f64, "one per time"));
                }
                if rotations.len() != times.len() {
                    return Err(bad("rotations", rotations.len() as f64, "one per time"));
                }
                for w in times.windows(2) {
                    if !(w[1] > w[0]) {
                        return Err(bad("times", w[1], "strictly increasing"));
                    }
                }
                if let Some(t) = times.iter().find(|t| !t.is_finite()) {
                    return Err(bad("times", *t, "finite s"));
                }
                if let Some(p) = positions.iter().find(|p| !p.is_finite()) {
                    return Err(bad("positions", p.length(), "finite m"));
                }
                if let Some(q) = rotations
                    .iter()
                    .find(|q| !(q.is_finite() && q.length() > 0.0))
                {
                    return Err(bad("rotations", q.length(), "finite non-zero quaternions"));
                }
            }
            Motion::Free { density } => {
                mass = Some(mesh.mass_properties(*density)?);
            }
        }
        let centre = match mesh.mass_properties(1.0) {
            Ok(m) => m.centre_of_mass,
            Err(_) => {
                let (lo, hi) = mesh.bounding_box();
                0.5 * (lo + hi)
            }
        };
        let mut body = Body {
            name: name.to_string(),
            mesh,
            motion,
            pose: Pose::default(),
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            initial_pose: Pose::default(),
            centre,
            mass,
            angular_momentum: DVec3::ZERO,
        };
        body.set_state(0.0);
        Ok(body)
    }

    /// Places the body: `pose` becomes both the current and the initial pose (prescribed
    /// motions start from it at t = 0; a `Tabulated` motion's table is absolute and overrides
    /// it). Rotations are normalised.
    pub fn with_pose(mut self, pose: Pose) -> Body {
        let pose = Pose {
            position: pose.position,
            rotation: pose.rotation.normalize(),
        };
        self.initial_pose = pose;
        self.pose = pose;
        self.set_state(0.0);
        self
    }

    /// Gives a free body an initial velocity of its centre of mass [m/s] and angular velocity [rad/s] (world).
    pub fn with_free_velocity(mut self, velocity: DVec3, angular_velocity: DVec3) -> Body {
        if matches!(self.motion, Motion::Free { .. }) {
            self.velocity = velocity;
            self.angular_velocity = angular_velocity;
            self.angular_momentum = self.world_inertia() * angular_velocity;
        }
        self
    }

    /// Reference point in the body frame [m]: centre of mass (closed mesh) or box centre.
    pub fn centre(&self) -> DVec3 {
        self.centre
    }

    /// Reference point in the world frame [m].
    pub fn centre_world(&self) -> DVec3 {
        self.to_world(self.centre)
    }

    /// Mass properties (free bodies only).
    pub fn mass_properties(&self) -> Option<&MassProperties> {
        self.mass.as_ref()
    }

    /// Angular momentum about the centre of mass [kg m^2/s], world frame (free bodies only; zero otherwise).
    pub fn angular_momentum(&self) -> DVec3 {
        self.angular_momentum
    }

    /// World point to body frame [m].
    pub fn to_body(&self, p_world: DVec3) -> DVec3 {
        self.pose.rotation.inverse() * (p_world - self.pose.position)
    }

    /// Body point to world frame [m].
    pub fn to_world(&self, p_body: DVec3) -> DVec3 {
        self.pose.position + self.pose.rotation * p_body
    }

    /// Body-frame vector (normal, force) to world axes.
    pub fn vector_to_world(&self, v: DVec3) -> DVec3 {
        self.pose.rotation * v
    }

    /// World vector to body axes.
    pub fn vector_to_body(&self, v: DVec3) -> DVec3 {
        self.pose.rotation.inverse() * v
    }

    /// World velocity [m/s] of the body's material point at world position `p_world` [m].
    pub fn point_velocity(&self, p_world: DVec3) -> DVec3 {
        self.velocity + self.angular_velocity.cross(p_world - self.centre_world())
    }

    /// [`SurfaceMesh::closest_within`] for a world point: the query runs in the body frame and
    /// the hit's point and normal come back in world coordinates [m].
    pub fn closest_within_world(&self, p_world: DVec3, cutoff: f64) -> Option<SurfaceHit> {
        let h = self.mesh.closest_within(self.to_body(p_world), cutoff)?;
        Some(SurfaceHit {
            point: self.to_world(h.point),
            normal: self.vector_to_world(h.normal),
            ..h
        })
    }

    /// [`Body::closest_within_world`] for many world points in parallel (input order,
    /// identical for any thread count).
    pub fn closest_within_world_batch(
        &self,
        points_world: &[DVec3],
        cutoff: f64,
    ) -> Vec<Option<SurfaceHit>> {
        points_world
            .par_iter()
            .with_min_len(256)
            .map(|&p| self.closest_within_world(p, cutoff))
            .collect()
    }

    /// [`SurfaceMesh::sphere_contact`] for a sphere centred at a world point; point and normal
    /// in world coordinates [m].
    pub fn sphere_contact_world(&self, centre_world: DVec3, radius: f64) -> Option<SphereContact> {
        let k = self
            .mesh
            .sphere_contact(self.to_body(centre_world), radius)?;
        Some(SphereContact {
            point: self.to_world(k.point),
            normal: self.vector_to_world(k.normal),
            ..k
        })
    }

    /// Inertia tensor about the centre of mass in world axes [kg m^2] (zero if not free).
    pub fn world_inertia(&self) -> DMat3 {
        match &self.mass {
            Some(m) => {
                let r = DMat3::from_quat(self.pose.rotation);
                r * m.inertia * r.transpose()
            }
            None => DMat3::ZERO,
        }
    }

    /// Advances from `time` to `time + dt` [s]. Prescribed motions are set exactly at the new
    /// time; a free body is integrated by semi-implicit Euler from `force` [N, world, gravity
    /// included by the caller] and `torque` [N m, world, about the centre of mass], with the
    /// angular momentum stepped and the rotation updated by the exponential map. Other
    /// motions ignore force and torque. Non-finite or negative `dt` does nothing.
    pub fn advance(&mut self, time: f64, dt: f64, force: DVec3, torque: DVec3) {
        if !(dt.is_finite() && dt >= 0.0 && time.is_finite()) {
            return;
        }
        if let (Motion::Free { .. }, Some(m)) = (&self.motion, self.mass) {
            if !(force.is_finite() && torque.is_finite()) {
                return;
            }
            let com = self.centre_world();
            self.velocity += force * (dt / m.mass);
            let com = com + self.velocity * dt;
            self.angular_momentum += torque * dt;
            let omega = self.solve_omega(self.pose.rotation);
            let q = (DQuat::from_scaled_axis(omega * dt) * self.pose.rotation).normalize();
            self.pose.rotation = q;
            self.angular_velocity = self.solve_omega(q);
            self.pose.position = com - q * self.centre;
        } else {
            self.set_state(time + dt);
        }
    }

    /// World angular velocity from the angular momentum at rotation `q`.
    fn solve_omega(&self, q: DQuat) -> DVec3 {
        match &self.mass {
            Some(m) => {
                let r = DMat3::from_quat(q);
                let inv = m.inertia.inverse();
                r * (inv * (r.transpose() * self.angular_momentum))
            }
            None => DVec3::ZERO,
        }
    }

    /// Sets pose and velocities of a prescribed motion at time `t` [s].
    fn set_state(&mut self, t: f64) {
        let p0 = self.initial_pose;
        match &self.motion {
            Motion::Fixed | Motion::Free { .. } => {}
            Motion::ConstantVelocity { velocity } => {
                self.pose.position = p0.position + *velocity * t;
                self.velocity = *velocity;
            }
            Motion::Rotating {
                axis_point,
                axis,
                angular_velocity,
                initial_angle,
            } => {
                let n = axis.normalize();
                let q = DQuat::from_axis_angle(n, initial_angle + angular_velocity * t);
                self.pose.rotation = (q * p0.rotation).normalize();
                self.pose.position = *axis_point + q * (p0.position - *axis_point);
                self.angular_velocity = n * *angular_velocity;
                self.velocity = self
                    .angular_velocity
                    .cross(self.centre_world() - *axis_point);
            }
            Motion::Tabulated {
                times,
                positions,
                rotations,
            } => {
                let (pose, v_origin, omega) = tabulated_state(times, positions, rotations, t);
                self.pose = pose;
                self.angular_velocity = omega;
                self.velocity = v_origin + omega.cross(self.centre_world() - self.pose.position);
            }
        }
    }
}

/// Interpolated table pose at `t` with the origin velocity and angular velocity of the segment.
fn tabulated_state(
    times: &[f64],
    positions: &[DVec3],
    rotations: &[DQuat],
    t: f64,
) -> (Pose, DVec3, DVec3) {
    let n = times.len();
    if n == 1 || t <= times[0] {
        return (
            Pose {
                position: positions[0],
                rotation: rotations[0].normalize(),
            },
            DVec3::ZERO,
            DVec3::ZERO,
        );
    }
    if t >= times[n - 1] {
        return (
            Pose {
                position: positions[n - 1],
                rotation: rotations[n - 1].normalize(),
            },
            DVec3::ZERO,
            DVec3::ZERO,
        );
    }
    let k = times.partition_point(|&x| x <= t) - 1;
    let dt = times[k + 1] - times[k];
    let s = (t - times[k]) / dt;
    let (q0, q1) = (rotations[k].normalize(), rotations[k + 1].normalize());
    let q1 = if q0.dot(q1) < 0.0 { -q1 } else { q1 };
    let rotation = q0.slerp(q1, s).normalize();
    let position = positions[k].lerp(positions[k + 1], s);
    let v = (positions[k + 1] - positions[k]) / dt;
    let omega = (q1 * q0.inverse()).to_scaled_axis() / dt;
    (Pose { position, rotation }, v, omega)
}
