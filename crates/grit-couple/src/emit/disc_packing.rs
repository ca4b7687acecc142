//! Positions and areas of the fluid particles in one layer of a circular jet: concentric rings
//! that tile the nozzle exactly, so a layer carries the nominal flow at every spacing.
//!
//! A nozzle of radius R at spacing dx holds M = round(R / dx) rings of width dr = R / M.
//! Ring m (1..=M) covers the annulus (m - 1) dr <= r <= m dr, of area pi (2m - 1) dr^2; its
//! n_m = round(pi (2m - 1) dr^2 / dx^2) particles sit at radius (m - 1/2) dr, and each stands
//! for the area a_m = pi (2m - 1) dr^2 / n_m (within a few per cent of dx^2). The areas sum to
//! pi R^2, so a jet whose particle masses are rho a_m dx carries rho (pi d^2 / 4) V exactly.
//!
//! Before session 6 the emitter kept rings at radii k dx with cells inside the nozzle and gave
//! every particle the area dx^2: it carried 0.573 / 0.815 / 0.953 of the nominal flow at
//! d / dx = 6.7 / 10 / 13.3, so a coarser case ran a narrower jet (docs/VALIDATION.md, Pelton).

use glam::DVec3;

/// One particle of a jet layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscParticle {
    /// In-plane offset along the first basis vector [m].
    pub u: f64,
    /// In-plane offset along the second basis vector [m].
    pub v: f64,
    /// Share of the nozzle area this particle stands for [m^2]; its mass is rho area dx.
    pub area: f64,
}

/// Rings of a disc of radius `radius` [m] at spacing `dx` [m]: (M, dr [m]); M = 0 when the
/// disc is narrower than one spacing (R < dx / 2).
fn rings(radius: f64, dx: f64) -> (usize, f64) {
    if !(dx > 0.0) || !(radius > 0.0) || !(radius / dx).is_finite() {
        return (0, 0.0);
    }
    // A bias of 1e-9 makes a half-integer R / dx choose the finer ring width either way round-off goes.
    let m = (radius / dx + 1e-9).round() as usize;
    if m == 0 {
        return (0, 0.0);
    }
    (m, radius / m as f64)
}

/// The particles of one layer of a disc of DIAMETER `diameter` [m] at spacing `dx` [m], in a
/// fixed order: ring by ring from the centre, counter-clockwise, alternate rings turned by half
/// a slot. A ring of one particle (only the innermost can be) sits at the centre. Empty when
/// the disc is narrower than half a spacing in radius.
pub fn disc_particles(diameter: f64, dx: f64) -> Vec<DiscParticle> {
    let radius = 0.5 * diameter;
    let (m_rings, dr) = rings(radius, dx);
    let mut out = Vec::new();
    for m in 1..=m_rings {
        let annulus = std::f64::consts::PI * (2 * m - 1) as f64 * dr * dr;
        let n = ((annulus / (dx * dx)).round() as usize).max(1);
        let area = annulus / n as f64;
        if n == 1 {
            out.push(DiscParticle {
                u: 0.0,
                v: 0.0,
                area,
            });
            continue;
        }
        let r = (m as f64 - 0.5) * dr;
        let phase = if m.is_multiple_of(2) { 0.5 } else { 0.0 };
        for s in 0..n {
            let theta = 2.0 * std::f64::consts::PI * (s as f64 + phase) / n as f64;
            out.push(DiscParticle {
                u: r * theta.cos(),
                v: r * theta.sin(),
                area,
            });
        }
    }
    out
}

/// The area the layer's particles stand for [m^2]: pi d^2 / 4 to round-off, 0 when the disc
/// holds no particle.
pub fn packed_area(diameter: f64, dx: f64) -> f64 {
    disc_particles(diameter, dx).iter().map(|p| p.area).sum()
}

/// Packed area over the nozzle area pi d^2 / 4 [-], the share of the nominal flow the jet
/// carries: 1 to round-off whenever the nozzle holds a particle (checked by `grit check`);
/// 0 for a non-positive diameter or a nozzle narrower than one spacing.
pub fn flow_fraction(diameter: f64, dx: f64) -> f64 {
    let nominal = 0.25 * std::f64::consts::PI * diameter * diameter;
    if !(nominal > 0.0) {
        return 0.0;
    }
    packed_area(diameter, dx) / nominal
}

/// Two unit vectors spanning the plane normal to the unit vector `n`, forming a right-handed
/// frame (e1, e2, n).
pub fn plane_basis(n: DVec3) -> (DVec3, DVec3) {
    let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let e1 = n.cross(helper).normalize();
    let e2 = n.cross(e1);
    (e1, e2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nozzle diameters over spacings of the Pelton presets (6.7, 10, 13.3, 15) and others.
    const CASES: [(f64, f64); 7] = [
        (0.01, 1.5e-3),
        (0.01, 1e-3),
        (0.01, 0.75e-3),
        (0.01, 0.000_666_666_666_666_666_7),
        (0.02, 1e-3),
        (0.008, 4e-4),
        (0.003, 1e-3),
    ];

    #[test]
    fn areas_tile_the_nozzle_exactly() {
        for &(d, dx) in &CASES {
            let f = flow_fraction(d, dx);
            assert!((f - 1.0).abs() < 1e-12, "d={d} dx={dx}: {f}");
            // Every particle stands for an area within 20 % of dx^2 (ring counts are rounded).
            for p in disc_particles(d, dx) {
                assert!(
                    (p.area / (dx * dx) - 1.0).abs() < 0.2,
                    "{d} {dx} {}",
                    p.area
                );
            }
        }
    }

    /// The default case's 10 mm nozzle at 1 mm: five 1 mm rings of round(pi (2m - 1)) =
    /// 3, 9, 16, 22, 28 particles; the old packing held 64 (0.815 of the flow).
    #[test]
    fn default_nozzle_counts() {
        let p = disc_particles(0.01, 1e-3);
        assert_eq!(p.len(), 3 + 9 + 16 + 22 + 28);
        let outer = p.last().unwrap();
        assert!(((outer.u.hypot(outer.v)) - 4.5e-3).abs() < 1e-15);
    }

    #[test]
    fn all_inside_and_spaced() {
        for &(d, dx) in &CASES {
            let pts = disc_particles(d, dx);
            let (m, dr) = rings(0.5 * d, dx);
            for (i, a) in pts.iter().enumerate() {
                // Each particle's ring lies inside the nozzle: centre at most R - dr / 2.
                assert!(a.u.hypot(a.v) <= 0.5 * d - 0.5 * dr + 1e-15, "{d} {dx}");
                for b in &pts[i + 1..] {
                    let dist = (a.u - b.u).hypot(a.v - b.v);
                    // Ring neighbours are 2 sin(pi / n) (m - 1/2) dr apart (0.87 dx for the
                    // three of ring 1); rings are dr apart (dr >= 0.75 dx: R = 1.5 dx gives two
                    // rings of 0.75 dx).
                    assert!(dist > 0.74 * dx, "d={d} dx={dx} M={m}: {dist}");
                }
            }
        }
        assert_eq!(disc_particles(1.0e-3, 1e-3).len(), 1);
        assert_eq!(disc_particles(1.0e-3, 1e-3)[0].u, 0.0);
        assert!(disc_particles(0.9e-3, 1e-3).is_empty());
        assert!(disc_particles(-1.0, 1e-3).is_empty());
        assert_eq!(flow_fraction(0.9e-3, 1e-3), 0.0);
    }

    #[test]
    fn basis_is_orthonormal() {
        for n in [DVec3::X, DVec3::Z, DVec3::new(1.0, 2.0, -3.0).normalize()] {
            let (a, b) = plane_basis(n);
            assert!(a.dot(n).abs() < 1e-14 && b.dot(n).abs() < 1e-14 && a.dot(b).abs() < 1e-14);
            assert!((a.length() - 1.0).abs() < 1e-14 && (b.length() - 1.0).abs() < 1e-14);
            assert!((a.cross(b) - n).length() < 1e-14);
        }
    }
}
