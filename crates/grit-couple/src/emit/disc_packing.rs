//! Positions of the fluid particles in one layer of a circular jet: concentric rings at the
//! particle spacing (a centre particle, then ring k of radius k dx with round(2 pi k) particles),
//! kept while the ring radius is at most R - dx/2 so each particle's cell lies in the nozzle.
//! Each particle then stands for an area close to dx^2 and the layer's area is n dx^2.

use glam::DVec3;

/// In-plane offsets (u, v) [m] of the particles of one layer of a disc of DIAMETER `diameter`
/// [m] at spacing `dx` [m], in a fixed order: centre first, then ring by ring, counter-clockwise.
/// Empty when the disc is smaller than one spacing.
pub fn disc_offsets(diameter: f64, dx: f64) -> Vec<(f64, f64)> {
    let radius = 0.5 * diameter;
    if !(dx > 0.0) || !(radius >= 0.5 * dx) {
        return Vec::new();
    }
    let mut out = vec![(0.0, 0.0)];
    let mut k = 1usize;
    while (k as f64) * dx <= radius - 0.5 * dx + 1e-12 * dx {
        let r = k as f64 * dx;
        let n = (2.0 * std::f64::consts::PI * k as f64).round() as usize;
        // Alternate rings are rotated by half a slot to avoid radial alignment.
        let phase = if k.is_multiple_of(2) { 0.0 } else { 0.5 };
        for s in 0..n {
            let theta = 2.0 * std::f64::consts::PI * (s as f64 + phase) / n as f64;
            out.push((r * theta.cos(), r * theta.sin()));
        }
        k += 1;
    }
    out
}

/// Packed area n dx^2 of a disc of DIAMETER `diameter` [m] at spacing `dx` [m] over its area
/// pi d^2 / 4 [-], the share of a jet's nominal flow that its layers carry: only rings whose
/// cells lie inside the disc are kept (measured: 0.573 at d / dx = 6.7, 0.815 at 10, 0.953 at
/// 13.3, 1.0016 at 15). A force on a body scales with it; the wear does not (it depends on the
/// jet's diameter; docs/VALIDATION.md, Pelton "Speed against error"). 0 for a non-positive
/// diameter.
pub fn flow_fraction(diameter: f64, dx: f64) -> f64 {
    let nominal = 0.25 * std::f64::consts::PI * diameter * diameter;
    if !(nominal > 0.0) {
        return 0.0;
    }
    disc_offsets(diameter, dx).len() as f64 * dx * dx / nominal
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

    #[test]
    fn ring_area_matches_disc_area() {
        // n dx^2 approximates pi (R)^2 within about one ring of particles (perimeter / dx).
        for &(d, dx) in &[(0.01, 1e-3), (0.02, 1e-3), (0.008, 4e-4)] {
            let n = disc_offsets(d, dx).len() as f64;
            let area = std::f64::consts::PI * 0.25 * d * d;
            let perimeter_cells = std::f64::consts::PI * d / dx;
            assert!(
                (n * dx * dx - area).abs() <= perimeter_cells * dx * dx,
                "d={d} n={n}"
            );
        }
    }

    #[test]
    fn all_inside_and_spaced() {
        let (d, dx) = (0.01, 1e-3);
        let pts = disc_offsets(d, dx);
        for (i, a) in pts.iter().enumerate() {
            assert!((a.0 * a.0 + a.1 * a.1).sqrt() <= 0.5 * d - 0.5 * dx + 1e-12);
            for b in &pts[i + 1..] {
                let dist = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
                // Neighbours on a ring are 2 pi k dx / round(2 pi k) apart, at least 0.8 dx.
                assert!(dist > 0.8 * dx, "{dist}");
            }
        }
        assert!(disc_offsets(1.0e-3, 1e-3).len() == 1);
        assert!(disc_offsets(0.9e-3, 1e-3).is_empty());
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
