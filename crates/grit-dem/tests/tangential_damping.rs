//! Tangential damping consistent with the normal law (Tsuji et al. 1992, Powder Technol.
//! 71:239: eta_t = alpha sqrt(m* k_t) with the alpha of the viscoelastic normal damping). A glass
//! sphere resting on a plane under gravity (normal overlap at its Hertz equilibrium
//! (m g / K)^(2/3)) and given a small sideways speed sticks (friction 10) and vibrates on the
//! Mindlin spring k_t = 8 G* sqrt(R delta) as a damped linear oscillator of damping ratio
//! zeta = alpha/2: successive velocity peaks shrink by exp(-2 pi zeta / sqrt(1 - zeta^2)) and
//! are one damped period 2 pi / (omega_0 sqrt(1 - zeta^2)) apart (rotation off, so the mass is
//! the grain's).

use glam::DVec3;
use grit_dem::restitution::viscoelastic_alpha_for;
use grit_dem::{
    ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains, PlaneWall, Tangential,
    WallRef,
};

#[test]
fn sticking_sphere_vibrates_as_a_damped_oscillator_with_the_normal_alpha() {
    let glass = DemMaterial::elastic(2500.0, 6.3e10, 0.23);
    let (r, g) = (1e-3, 9.81);
    for e in [0.3, 0.5, 0.8] {
        let config = DemConfig {
            contact: ContactModel {
                damping: Damping::Viscoelastic { restitution: e },
                tangential: Some(Tangential { friction: 10.0 }),
                ..Default::default()
            },
            gravity: DVec3::new(0.0, 0.0, -g),
            ..Default::default()
        };
        let mut solver = DemSolver::new(config, vec![glass]).unwrap();
        let m = 4.0 / 3.0 * std::f64::consts::PI * r * r * r * glass.density;
        let es = grit_dem::material::effective_modulus(&glass, &glass);
        let gs = grit_dem::material::effective_shear_modulus(&glass, &glass);
        let k = grit_dem::hertz::hertz_stiffness(es, r);
        let delta = (m * g / k).powf(2.0 / 3.0);
        let kt = 8.0 * gs * (r * delta).sqrt();
        let zeta = 0.5 * viscoelastic_alpha_for(e);
        let w0 = (kt / m).sqrt();
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        let mut grains = Grains::new();
        let u0 = 1e-4;
        grains
            .push_sphere(
                DVec3::new(0.0, 0.0, r - delta),
                DVec3::X * u0,
                r,
                0,
                &[glass],
            )
            .unwrap();
        let floor = [WallRef::Plane(PlaneWall::half_space(
            DVec3::ZERO,
            DVec3::Z,
            0,
        ))];
        let period = 2.0 * std::f64::consts::PI / wd;
        let dt = period / 4000.0;
        let mut t = 0.0;
        let mut vx = Vec::new();
        for _ in 0..(2.2 * 4000.0) as usize {
            solver.step(&mut grains, &floor, &[], t, dt).unwrap();
            t += dt;
            vx.push((t, grains.velocity[0].x));
        }
        // Positive velocity maxima (interior local maxima).
        let peaks: Vec<(f64, f64)> = vx
            .windows(3)
            .filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1 && w[1].1 > 0.0)
            .map(|w| w[1])
            .collect();
        assert!(peaks.len() >= 2, "e {e}: peaks {peaks:?}");
        let ratio = peaks[1].1 / peaks[0].1;
        let want = (-2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        let t_d = peaks[1].0 - peaks[0].0;
        println!(
            "e = {e}: zeta {zeta:.4}, peak ratio {ratio:.5} vs {want:.5}, period {t_d:.4e} vs {period:.4e} s"
        );
        assert!(
            (ratio - want).abs() < 0.01 * want,
            "e {e}: {ratio} vs {want}"
        );
        assert!(
            (t_d - period).abs() < 0.005 * period,
            "e {e}: {t_d} vs {period}"
        );
    }
}
