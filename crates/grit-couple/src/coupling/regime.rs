//! Resolved or unresolved fluid-grain coupling, chosen by the grain-DIAMETER-to-spacing ratio.
//!
//! The rule (issue 8; Robinson, Ramaioli & Luding 2014, Int. J. Multiphase Flow 59:121, who
//! validate the unresolved SPH-DEM model for a coupling length of at least ~2 grain diameters):
//! - `Resolved` when d >= 3 dx: several fluid particles span the grain, which then acts on the
//!   fluid as a moving wall (penalty contact, Potapov et al. 2001);
//! - `Unresolved` when h >= 2 d: the fluid averaged over the kernel is a smooth field at the
//!   grain's scale; the grain feels drag, pressure gradient and added mass interpolated with the
//!   fluid's own kernel;
//! - `UnresolvedWide` in between: the same unresolved forces, with the interpolation and the
//!   reaction spread over a coupling kernel of smoothing length h_c = 2 d > h, so the average
//!   still extends over the grain's disturbance.
//!
//! With the usual h = 1.3 dx, grains up to 0.65 dx are unresolved and those of 3 dx and more are
//! resolved; the Pelton set-up (0.1-0.5 mm sand, dx ~ 1 mm) is unresolved.

/// Smallest grain DIAMETER over spacing for the resolved regime [-].
pub const RESOLVED_MIN_D_OVER_DX: f64 = 3.0;
/// Smallest smoothing length over grain DIAMETER for the plain unresolved regime [-].
pub const UNRESOLVED_MIN_H_OVER_D: f64 = 2.0;

/// Coupling regime of one grain size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Regime {
    /// Penalty contact between the grain and the fluid particles.
    Resolved,
    /// Drag + pressure gradient + added mass with the fluid kernel.
    Unresolved,
    /// Unresolved, with a coupling kernel of smoothing length `coupling_h` [m].
    UnresolvedWide {
        /// Coupling smoothing length [m].
        coupling_h: f64,
    },
}

/// The regime of a grain of DIAMETER `d` [m] in a fluid of spacing `dx` [m] and smoothing
/// length `h` [m].
pub fn choose(d: f64, dx: f64, h: f64) -> Regime {
    if d >= RESOLVED_MIN_D_OVER_DX * dx {
        Regime::Resolved
    } else if h >= UNRESOLVED_MIN_H_OVER_D * d {
        Regime::Unresolved
    } else {
        Regime::UnresolvedWide {
            coupling_h: UNRESOLVED_MIN_H_OVER_D * d,
        }
    }
}

/// Whether a grain of DIAMETER `d` [m] is coupled resolved under the scene's `choice`, in a fluid
/// of spacing `dx` [m] and smoothing length `h` [m] (`Auto` applies [`choose`]).
pub fn is_resolved(choice: crate::scene::RegimeChoice, d: f64, dx: f64, h: f64) -> bool {
    match choice {
        crate::scene::RegimeChoice::Resolved => true,
        crate::scene::RegimeChoice::Unresolved => false,
        crate::scene::RegimeChoice::Auto => choose(d, dx, h) == Regime::Resolved,
    }
}

/// Coupling smoothing length [m] for a regime (the fluid's `h` unless widened).
pub fn coupling_length(regime: Regime, h: f64) -> f64 {
    match regime {
        Regime::UnresolvedWide { coupling_h } => coupling_h,
        Regime::Resolved | Regime::Unresolved => h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds() {
        let (dx, h) = (1e-3, 1.3e-3);
        assert_eq!(choose(5e-4, dx, h), Regime::Unresolved);
        assert_eq!(choose(6.5e-4, dx, h), Regime::Unresolved);
        assert_eq!(choose(3e-3, dx, h), Regime::Resolved);
        match choose(1e-3, dx, h) {
            Regime::UnresolvedWide { coupling_h } => {
                assert!((coupling_h - 2e-3).abs() < 1e-15);
                assert!(coupling_h > h);
            }
            r => panic!("{r:?}"),
        }
        assert_eq!(coupling_length(choose(5e-4, dx, h), h), h);
        use crate::scene::RegimeChoice as C;
        assert!(is_resolved(C::Auto, 8e-3, dx, h));
        assert!(!is_resolved(C::Auto, 2.9e-3, dx, h));
        assert!(is_resolved(C::Resolved, 2.9e-3, dx, h));
        assert!(!is_resolved(C::Unresolved, 8e-3, dx, h));
    }
}
