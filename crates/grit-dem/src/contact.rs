//! Contact laws chosen by a scene, and the force of one contact (grain-grain or grain-wall).
//!
//! Sign conventions: `normal` is the unit vector from the other body towards grain i, the
//! overlap delta > 0 in contact, `rel_velocity` is the velocity of grain i's surface point minus
//! that of the other body at the contact point, so the overlap rate is
//! delta_dot = -rel_velocity . normal. The force returned acts on grain i; the other body gets
//! its negative (exactly, for grain pairs).

use crate::error::DemError;
use crate::restitution::{
    flores_coefficient, lankarani_nikravesh_coefficient, viscoelastic_alpha_for,
};
use crate::thornton_ning;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The elastic (or elastic-plastic) part of the normal force.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum NormalLaw {
    /// Hertz: F = K delta^1.5, K = 4/3 E* sqrt(R*).
    #[default]
    Hertz,
    /// Thornton & Ning (1998) elastic-perfectly-plastic law for fast impacts; uses the pair's
    /// `DemMaterial::yield_pressure` (Hertz where neither material has one). Dissipates by
    /// plasticity, so it takes `Damping::None`.
    ThorntonNing,
}

/// Normal damping added to the Hertz force.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum Damping {
    /// No damping: elastic impacts.
    #[default]
    None,
    /// Lankarani & Nikravesh (1990): F = K delta^1.5 (1 + 3 (1 - e^2)/4 delta_dot / v0), v0 the
    /// normal speed at onset. Does NOT deliver `restitution` except near 1 (see docs/VALIDATION.md).
    LankaraniNikravesh {
        /// The e put into the formula, in [0, 1].
        restitution: f64,
    },
    /// Flores et al. (2011): F = K delta^1.5 (1 + 8 (1 - e)/(5 e) delta_dot / v0). Does NOT deliver
    /// `restitution` exactly either.
    Flores {
        /// The e put into the formula, in (0, 1].
        restitution: f64,
    },
    /// Viscoelastic Hertz damping (Tsuji et al. 1992 form) F_d = alpha sqrt(m* K) delta^(1/4)
    /// delta_dot, with alpha found numerically so the rebound restitution IS `restitution`.
    /// With a tangential spring, the spring is damped with the same alpha:
    /// F_t = -k_t xi - alpha sqrt(m* k_t) v_t (then capped at the Coulomb limit), i.e. a
    /// tangential damping ratio alpha/2.
    Viscoelastic {
        /// Restitution coefficient delivered, in [0, 1] (values below 1e-3 act as 1e-3).
        restitution: f64,
    },
}

/// Mindlin-type tangential spring with history and a Coulomb limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tangential {
    /// Coulomb friction coefficient [-], >= 0.
    pub friction: f64,
}

/// Constant-directional-torque rolling resistance: torque -mu_r F_n R* omega_rel/|omega_rel|.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollingResistance {
    /// Rolling friction coefficient [-], >= 0.
    pub coefficient: f64,
}

/// The whole contact model of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactModel {
    /// Normal elastic (or elastic-plastic) law.
    #[serde(default)]
    pub normal: NormalLaw,
    /// Normal damping.
    #[serde(default)]
    pub damping: Damping,
    /// Tangential spring + Coulomb friction; `None` is frictionless.
    #[serde(default)]
    pub tangential: Option<Tangential>,
    /// Rolling resistance (needs rotation on); `None` is none.
    #[serde(default)]
    pub rolling: Option<RollingResistance>,
}

/// A contact model with its coefficients worked out (the viscoelastic inversion done once).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedContact {
    /// The model it came from.
    pub model: ContactModel,
    damping: PreparedDamping,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum PreparedDamping {
    None,
    Hysteresis(f64),
    Viscoelastic(f64),
}

impl ContactModel {
    /// Checks the parameters and precomputes the damping coefficient.
    pub fn prepare(&self) -> Result<PreparedContact, DemError> {
        let check_e = |e: f64, allow_zero: bool| {
            if !(e.is_finite() && (0.0..=1.0).contains(&e)) || (!allow_zero && e == 0.0) {
                Err(DemError::ContactLaw {
                    field: "restitution",
                    value: e,
                })
            } else {
                Ok(())
            }
        };
        let damping = match self.damping {
            Damping::None => PreparedDamping::None,
            Damping::LankaraniNikravesh { restitution } => {
                check_e(restitution, true)?;
                PreparedDamping::Hysteresis(lankarani_nikravesh_coefficient(restitution))
            }
            Damping::Flores { restitution } => {
                check_e(restitution, false)?;
                PreparedDamping::Hysteresis(flores_coefficient(restitution))
            }
            Damping::Viscoelastic { restitution } => {
                check_e(restitution, true)?;
                PreparedDamping::Viscoelastic(viscoelastic_alpha_for(restitution))
            }
        };
        if self.normal == NormalLaw::ThorntonNing && damping != PreparedDamping::None {
            return Err(DemError::ContactLaw {
                field: "damping with ThorntonNing (use None)",
                value: 1.0,
            });
        }
        if let Some(t) = self.tangential
            && !(t.friction.is_finite() && t.friction >= 0.0)
        {
            return Err(DemError::ContactLaw {
                field: "friction",
                value: t.friction,
            });
        }
        if let Some(r) = self.rolling
            && !(r.coefficient.is_finite() && r.coefficient >= 0.0)
        {
            return Err(DemError::ContactLaw {
                field: "rolling.coefficient",
                value: r.coefficient,
            });
        }
        Ok(PreparedContact {
            model: *self,
            damping,
        })
    }
}

/// History of one contact, kept from onset to separation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactState {
    /// Tangential spring displacement [m] (in the tangent plane, seen from grain i).
    pub xi: DVec3,
    /// Normal approach speed at onset [m/s] (the v0 of the hysteresis laws).
    pub impact_speed: f64,
    /// Largest overlap so far [m] (Thornton-Ning).
    pub delta_max: f64,
    /// Force at `delta_max` [N] (Thornton-Ning).
    pub f_max: f64,
    /// True once the contact has been evaluated at least once.
    pub active: bool,
}

/// Geometry and properties of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInput {
    /// Unit normal towards grain i.
    pub normal: DVec3,
    /// Overlap [m], > 0.
    pub overlap: f64,
    /// Velocity of grain i's contact point minus the other body's [m/s].
    pub rel_velocity: DVec3,
    /// Effective radius R* [m].
    pub r_star: f64,
    /// Effective mass m* [kg].
    pub m_star: f64,
    /// Effective modulus E* [Pa].
    pub e_star: f64,
    /// Effective shear modulus G* [Pa].
    pub g_star: f64,
    /// Limiting contact pressure [Pa] of the pair, if plastic.
    pub yield_pressure: Option<f64>,
}

/// The result of one contact evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactOutput {
    /// Total force on grain i [N].
    pub force: DVec3,
    /// Tangential part of `force` [N].
    pub tangential: DVec3,
    /// Normal force magnitude [N], >= 0.
    pub normal_force: f64,
    /// Distance slid during this step [m] (relative tangential motion while at the Coulomb limit,
    /// or all of it when frictionless).
    pub slip: f64,
    /// Elastic energy of the Hertz law at this overlap, 2/5 K delta^2.5 [J] (used by the step limit).
    pub hertz_energy: f64,
}

/// sqrt(6 G*/E*): the ratio of the tangential to the normal viscoelastic damping coefficient
/// (sqrt(k_t / (K delta^(1/2))), k_t = 8 G* sqrt(R* delta), K = 4/3 E* sqrt(R*)) for effective
/// moduli `e_star`, `g_star` [Pa]; 0 where `e_star` is not positive.
pub fn shear_root(e_star: f64, g_star: f64) -> f64 {
    if e_star > 0.0 {
        (6.0 * g_star / e_star).max(0.0).sqrt()
    } else {
        0.0
    }
}

impl PreparedContact {
    /// The viscoelastic damping's alpha (F_d = alpha sqrt(m* K) delta^(1/4) delta_dot), found
    /// for the model's restitution; `None` for the other dampings.
    pub fn viscoelastic_alpha(&self) -> Option<f64> {
        match self.damping {
            PreparedDamping::Viscoelastic(alpha) => Some(alpha),
            _ => None,
        }
    }

    /// Evaluates the contact and advances its history over `dt` [s].
    #[inline(always)]
    pub fn evaluate(&self, c: &ContactInput, state: &mut ContactState, dt: f64) -> ContactOutput {
        self.evaluate_with(c, state, dt, shear_root(c.e_star, c.g_star))
    }

    /// `evaluate` with `shear_root` = `shear_root(c.e_star, c.g_star)` worked out by the
    /// caller (once per material pair instead of once per contact).
    #[inline(always)]
    pub fn evaluate_with(
        &self,
        c: &ContactInput,
        state: &mut ContactState,
        dt: f64,
        shear_root: f64,
    ) -> ContactOutput {
        let n = c.normal;
        let d = c.overlap;
        let vn = c.rel_velocity.dot(n);
        let delta_dot = -vn;
        if !state.active {
            state.active = true;
            state.impact_speed = delta_dot.max(0.0);
        }
        // s = sqrt(R* delta): Hertz F = 4/3 E* s delta, k_t = 8 G* s, and the viscoelastic
        // sqrt(m* K) delta^(1/4) = sqrt(m* 4/3 E* s): two square roots per contact.
        let kc = 4.0 / 3.0 * c.e_star;
        let s = (c.r_star * d).sqrt();
        let elastic = match (self.model.normal, c.yield_pressure) {
            (NormalLaw::ThorntonNing, Some(py)) => thornton_ning::force(
                d,
                c.e_star,
                c.r_star,
                py,
                &mut state.delta_max,
                &mut state.f_max,
            ),
            _ => kc * s * d,
        };
        // The viscoelastic normal coefficient alpha sqrt(m* K delta^(1/2)) [kg/s], or 0.
        let eta_n = match self.damping {
            PreparedDamping::Viscoelastic(alpha) => alpha * (c.m_star * kc * s).sqrt(),
            _ => 0.0,
        };
        let fn_total = match self.damping {
            PreparedDamping::None => elastic,
            PreparedDamping::Hysteresis(coef) => {
                if state.impact_speed > 0.0 {
                    elastic * (1.0 + coef * delta_dot / state.impact_speed)
                } else {
                    elastic
                }
            }
            PreparedDamping::Viscoelastic(_) => elastic + eta_n * delta_dot,
        }
        .max(0.0);
        let vt = c.rel_velocity - vn * n;
        let (ft, slip) = match self.model.tangential {
            None => {
                state.xi = DVec3::ZERO;
                (DVec3::ZERO, vt.length() * dt)
            }
            Some(t) => {
                // Rotate the old spring into the current tangent plane, keeping its length.
                let mut xi = state.xi;
                let xn = xi.dot(n);
                if xn != 0.0 {
                    let old2 = xi.length_squared();
                    xi -= xn * n;
                    let new2 = xi.length_squared();
                    if new2 > 0.0 {
                        xi *= (old2 / new2).sqrt();
                    }
                }
                xi += vt * dt;
                let kt = 8.0 * c.g_star * s;
                // Tangential damping with the normal law's coefficient (Tsuji et al. 1992):
                // eta_t = alpha sqrt(m* k_t), as eta_n = alpha sqrt(m* K delta^(1/2)); since
                // k_t / (K delta^(1/2)) = 8 G* / (4/3 E*) = 6 G*/E* is fixed per material pair,
                // eta_t = eta_n sqrt(6 G*/E*) with no square root per contact.
                let eta = eta_n * shear_root;
                let mut ft = -kt * xi - eta * vt;
                let limit = t.friction * fn_total;
                let mag2 = ft.length_squared();
                let mut slip = 0.0;
                if mag2 > limit * limit {
                    let mag = mag2.sqrt();
                    ft = if mag > 0.0 {
                        ft * (limit / mag)
                    } else {
                        DVec3::ZERO
                    };
                    // The spring keeps the part of the capped force the damper does not carry.
                    xi = if kt > 0.0 {
                        -(ft + eta * vt) / kt
                    } else {
                        DVec3::ZERO
                    };
                    slip = vt.length() * dt;
                }
                state.xi = xi;
                (ft, slip)
            }
        };
        ContactOutput {
            force: fn_total * n + ft,
            tangential: ft,
            normal_force: fn_total,
            slip,
            hertz_energy: 0.4 * kc * s * d * d,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// eta_t = eta_n sqrt(6 G*/E*) is alpha sqrt(m* k_t) (k_t = 8 G* sqrt(R* delta)): the
    /// sliding-free tangential force of a contact with no spring history is -eta_t v_t, checked
    /// against the direct formula to 1e-12 relative.
    #[test]
    fn tangential_damping_from_the_shear_root_is_alpha_sqrt_m_kt() {
        let model = ContactModel {
            damping: Damping::Viscoelastic { restitution: 0.5 },
            tangential: Some(Tangential { friction: 1e6 }),
            ..Default::default()
        };
        let p = model.prepare().unwrap();
        let PreparedDamping::Viscoelastic(alpha) = p.damping else {
            panic!("viscoelastic damping expected");
        };
        let (e_star, g_star) = (3.3e7, 1.3e7);
        let input = ContactInput {
            normal: DVec3::Z,
            overlap: 2e-6,
            rel_velocity: DVec3::new(0.01, 0.0, -0.1),
            r_star: 5e-4,
            m_star: 5.5e-6,
            e_star,
            g_star,
            yield_pressure: None,
        };
        let mut st = ContactState::default();
        // dt = 0: the spring stays empty, the force is the damper's alone.
        let out = p.evaluate(&input, &mut st, 0.0);
        let kt = 8.0 * g_star * (input.r_star * input.overlap).sqrt();
        let direct = -alpha * (input.m_star * kt).sqrt() * 0.01;
        assert!(
            (out.tangential.x - direct).abs() <= 1e-12 * direct.abs(),
            "{} vs {direct}",
            out.tangential.x
        );
        assert_eq!(shear_root(0.0, g_star), 0.0);
    }
}
