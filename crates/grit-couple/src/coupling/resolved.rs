//! Resolved fluid-grain coupling: a grain spanned by several fluid particles acts on the fluid
//! as a moving wall through a penalty contact, after Potapov, Hunt & Campbell (2001, Powder
//! Technol. 116:204, "Liquid-solid flows using smoothed particle hydrodynamics and the discrete
//! element method"): a fluid particle closer than a range `s0` to the grain's surface is pushed
//! out along the surface normal by a spring on the penetration and a dashpot on the normal
//! relative velocity, and the grain receives the opposite force, so the pair exchanges momentum
//! exactly.
//!
//! With the gap s = |x_j - x_g| - R, the penetration delta = s0 - s > 0, the outward normal n and
//! the normal relative velocity v_n = (v_j - v_g) . n, the acceleration of fluid particle j is
//!
//! a_j = max(0, omega^2 delta - 2 zeta omega v_n) n,
//!
//! (never attractive). Defaults ([`PenaltyContact::for_fluid`]): s0 = dx/2, so the fluid's
//! particle volumes end at the grain surface (a fluid particle of spacing dx fills dx/2 on each
//! side of its centre; the displaced volume, hence the buoyancy, is the grain's); omega = c/dx
//! with c the numerical sound speed, so omega dt ~ 0.3 at the fluid's CFL step and the static
//! penetration under the SPH pressure push p/(rho h) is below 1 % of s0; zeta = 1 (critical
//! damping of the contact, which also keeps the explicit, start-of-step force stable).

use glam::DVec3;

/// Penalty contact parameters between fluid particles and a grain surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PenaltyContact {
    /// Range s0 of the contact beyond the grain surface [m].
    pub range: f64,
    /// Natural frequency omega of the spring per unit fluid mass [1/s].
    pub omega: f64,
    /// Damping ratio zeta of the dashpot [-].
    pub damping_ratio: f64,
}

impl PenaltyContact {
    /// The defaults for a fluid of spacing `dx` [m] and numerical sound speed `c` [m/s]:
    /// s0 = dx/2, omega = c/dx, zeta = 1 (see the module docs).
    pub fn for_fluid(dx: f64, c: f64) -> Self {
        PenaltyContact {
            range: 0.5 * dx,
            omega: c / dx,
            damping_ratio: 1.0,
        }
    }

    /// Distance from the grain centre within which a fluid particle of a grain of radius
    /// `radius` [m] feels the contact [m].
    pub fn reach(&self, radius: f64) -> f64 {
        radius + self.range
    }

    /// Acceleration of a fluid particle at `x` [m] moving at `v` [m/s] from a grain of centre
    /// `centre` [m], radius `radius` [m] and velocity `grain_velocity` [m/s] (the surface of a
    /// sphere has no normal velocity from its spin); zero out of range. The grain receives
    /// minus the particle's mass times this.
    pub fn acceleration(
        &self,
        x: DVec3,
        v: DVec3,
        centre: DVec3,
        radius: f64,
        grain_velocity: DVec3,
    ) -> DVec3 {
        let d = x - centre;
        let r = d.length();
        let gap = r - radius;
        if !(gap < self.range) || !r.is_finite() {
            return DVec3::ZERO;
        }
        // A particle at the very centre is pushed along +z (any fixed direction will do).
        let n = if r > 1e-12 * radius.max(f64::MIN_POSITIVE) {
            d / r
        } else {
            DVec3::Z
        };
        let penetration = self.range - gap;
        let vn = (v - grain_velocity).dot(n);
        let a = self.omega * self.omega * penetration - 2.0 * self.damping_ratio * self.omega * vn;
        n * a.max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact() -> PenaltyContact {
        PenaltyContact::for_fluid(1e-3, 10.0)
    }

    #[test]
    fn spring_law_and_range() {
        let c = contact();
        let (centre, r) = (DVec3::ZERO, 4e-3);
        // Out of range: nothing.
        assert_eq!(
            c.acceleration(
                DVec3::new(4.6e-3, 0.0, 0.0),
                DVec3::ZERO,
                centre,
                r,
                DVec3::ZERO
            ),
            DVec3::ZERO
        );
        // At the surface, at rest: omega^2 s0 outward = 1e8 * 5e-4 = 5e4 m/s^2.
        let a = c.acceleration(
            DVec3::new(0.0, 4e-3, 0.0),
            DVec3::ZERO,
            centre,
            r,
            DVec3::ZERO,
        );
        assert!((a - DVec3::new(0.0, 5e4, 0.0)).length() < 1e-9 * 5e4, "{a}");
        // Half-way through the range: half the push.
        let a = c.acceleration(
            DVec3::new(0.0, 0.0, -4.25e-3),
            DVec3::ZERO,
            centre,
            r,
            DVec3::ZERO,
        );
        assert!((a.z + 2.5e4).abs() < 1e-6 * 2.5e4, "{a}");
    }

    #[test]
    fn dashpot_uses_relative_normal_velocity_and_never_attracts() {
        let c = contact();
        let (x, centre, r) = (DVec3::new(4.25e-3, 0.0, 0.0), DVec3::ZERO, 4e-3);
        let rest = c.acceleration(x, DVec3::ZERO, centre, r, DVec3::ZERO).x;
        // Approaching at 0.1 m/s: + 2 omega 0.1 = 2e3 m/s^2 more push.
        let appr = c
            .acceleration(x, DVec3::new(-0.1, 0.0, 0.0), centre, r, DVec3::ZERO)
            .x;
        assert!((appr - rest - 2e3).abs() < 1e-9 * appr);
        // The same relative velocity from the grain's motion gives the same force.
        let moving = c
            .acceleration(x, DVec3::ZERO, centre, r, DVec3::new(0.1, 0.0, 0.0))
            .x;
        assert!((moving - appr).abs() < 1e-9 * appr);
        // Tangential relative velocity changes nothing.
        let tang = c
            .acceleration(x, DVec3::new(0.0, 3.0, 0.0), centre, r, DVec3::ZERO)
            .x;
        assert!((tang - rest).abs() < 1e-9 * rest);
        // Fast separation would pull: clamped to zero.
        let sep = c.acceleration(x, DVec3::new(100.0, 0.0, 0.0), centre, r, DVec3::ZERO);
        assert_eq!(sep, DVec3::ZERO);
    }
}
