//! Full compressible viscous stress (the air-water paper's eqs. 5-7), an alternative to the
//! Morris et al. (1997) laminar term for air-like phases:
//! `tau_i^ab = mu (G_i^ab + G_i^ba - 2/3 delta_ab tr G_i)` with the velocity gradient
//! `G_i^ab = sum_j V_j (v_j - v_i)_b dW_ij/dx_i^a` (`V_j = m_j/rho_j`; exact for a linear
//! velocity field on a complete support), and the momentum equation's stress divergence in the
//! symmetric form of the pressure term (Monaghan 1992, Flebbe et al. 1994):
//! `dv_i^a/dt += sum_j m_j (tau_i^ab/rho_i^2 + tau_j^ab/rho_j^2) dW_ij/dx_i^b`.
//! Each pair term is antisymmetric in (i, j), so momentum is conserved to round-off.
//!
//! Two passes over the neighbours: the stresses, then their divergence. Fluid particles of
//! phases without the full stress have tau = 0 (their viscosity stays the Morris term).
//! Free-slip walls enter neither pass. No-slip Adami walls enter:
//! - the velocity gradient with the velocity of Morris, Fox & Zhu (1997, J. Comput. Phys.
//!   136:214, §3; after Takeda et al. 1994), continued pair by pair linearly through the wall
//!   surface, `v_w - (depth_w / d_i) (v_i - v_w)` (`d_i` the distance of i from the surface,
//!   floored at half a wall spacing), so a linear shear profile is continued exactly. Adami's
//!   ghost velocity `2 v_w - <v>` continues it only for the first wall layer (the deeper
//!   layers see about the same `<v>`): with it, and the continued stress below, the steady
//!   Poiseuille profile of `full_stress_walls.rs` (run five decay times from a 10 %
//!   perturbation) was 2.12 % off in L2, with this continuation 1.00 %;
//! - the divergence with the wall particle's specific stress continued linearly from the
//!   fluid particle, `s_w = s_i + (x_w - x_i) . grad s_i` (s = tau / rho^2), with the
//!   renormalised gradient `grad s_i = L_i sum_j V_j (s_j - s_i) grad W_ij`, `L_i = (sum_j V_j
//!   grad W_ij (x) (x_j - x_i))^-1` over the fluid neighbours. A mirror `s_w = s_i` alone
//!   (zero normal derivative of the stress at the wall) gives the first row beside a wall only
//!   the fluid half of the stress divergence (exactly 0.50 on a lattice, 0.86 on the second
//!   row: unit test below): the same Poiseuille run was then 20.9 % off in L2 with a wall
//!   shear stress 17 % high (with Adami's ghost velocity). The mirror part still cancels `2 s_i sum_fluid V_j grad W`, the
//!   truncated kernel's spurious term, so a uniform shear next to a wall has no force; where
//!   `L_i` is near singular ([`MIN_MOMENT_DETERMINANT`]) only the mirror is kept.
//!
//! The wall particle's mass `rho_w V_w` carries the Adami wet fraction, so dry wall particles
//! above a free surface fade out of the divergence. Fluid pairs stay antisymmetric (momentum
//! conserved to round-off without walls); the wall pairs' reaction is not booked: viscous
//! heating is not added to the energy equation, and the viscous force on walls is not in the
//! per-triangle force.

use crate::cell_grid::CellGrid;
use crate::fluid::Fluid;
use crate::wall::{Slip, WallModel, WallSet};
use crate::wall_occlusion::Occlusion;
use crate::wendland::WendlandC2;
use glam::{DMat3, DVec3};
use rayon::prelude::*;

/// Symmetric viscous stress (Pa) `mu (G + G^T - 2/3 tr G I)` from the velocity gradient `g`
/// (1/s, the Jacobian: `g.col(a)[b] = dv_b/dx_a`) and the dynamic viscosity `mu` (Pa s).
#[inline]
pub fn stress_from_gradient(g: DMat3, mu: f64) -> DMat3 {
    let tr = g.x_axis.x + g.y_axis.y + g.z_axis.z;
    (g + g.transpose() - DMat3::from_diagonal(DVec3::splat(2.0 / 3.0 * tr))) * mu
}

/// Viscous stress of every fluid particle (Pa); zero for particles whose phase is not listed
/// in `mu_full` (dynamic viscosity per phase, Pa s; `None`: Morris phase).
#[allow(clippy::too_many_arguments)]
fn stresses(
    fluid: &Fluid,
    grid: &CellGrid,
    walls: &[WallSet],
    wall_grids: &[CellGrid],
    occlusion: &Occlusion,
    kernel: &WendlandC2,
    mu_full: &[Option<f64>],
) -> Vec<DMat3> {
    let support = kernel.support();
    (0..fluid.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let Some(mu) = mu_full.get(fluid.phase[i] as usize).copied().flatten() else {
                return DMat3::ZERO;
            };
            let (xi, vi) = (fluid.position[i], fluid.velocity[i]);
            let mut g = DMat3::ZERO;
            let mut add = |grad: DVec3, dv: DVec3, vol: f64| {
                // col(a)[b] += V dv_b dW/dx_a
                g += DMat3::from_cols(
                    dv * (grad.x * vol),
                    dv * (grad.y * vol),
                    dv * (grad.z * vol),
                );
            };
            grid.for_each_within(&fluid.position, xi, support, |j, d, r2| {
                if j != i && r2 > 0.0 && !occlusion.blocks_fluid(i, j, d) {
                    let vol = fluid.mass[j] / fluid.density[j];
                    add(kernel.gradient(d, r2.sqrt()), fluid.velocity[j] - vi, vol);
                }
            });
            for (wall, wg) in walls.iter().zip(wall_grids) {
                if wall.model != (WallModel::Adami { slip: Slip::NoSlip }) {
                    continue;
                }
                wg.for_each_within(&wall.position, xi, support, |w, d, r2| {
                    let (n, depth) = (wall.normal[w], wall.depth[w]);
                    if r2 > 0.0 && d.dot(n) - depth > 0.0 && !occlusion.blocks_wall(i, d, n, depth)
                    {
                        // Morris et al. (1997) / Takeda et al. (1994): the wall particle's
                        // velocity continues the relative velocity of i linearly through
                        // the wall surface, v_w - (depth_w / d_i) (v_i - v_w), with d_i the
                        // distance of i from the surface (floored at half a wall spacing).
                        let d_i = (d.dot(n) - depth).max(0.5 * wall.spacing);
                        let dv = (wall.velocity[w] - vi) * (1.0 + depth / d_i);
                        add(kernel.gradient(d, r2.sqrt()), dv, wall.volume[w]);
                    }
                });
            }
            stress_from_gradient(g, mu)
        })
        .collect()
}

/// Adds the divergence of the full viscous stress to `fluid.acceleration` (m/s^2) for the
/// phases with `Some(mu)` in `mu_full` (Pa s). Needs the grids of the current positions and
/// the current Adami wall states (ghost velocities and densities).
#[allow(clippy::too_many_arguments)]
pub(crate) fn add_acceleration(
    fluid: &mut Fluid,
    grid: &CellGrid,
    walls: &[WallSet],
    wall_grids: &[CellGrid],
    occlusion: &Occlusion,
    kernel: &WendlandC2,
    mu_full: &[Option<f64>],
) {
    if mu_full.iter().all(|m| m.is_none()) || fluid.is_empty() {
        return;
    }
    let tau = stresses(fluid, grid, walls, wall_grids, occlusion, kernel, mu_full);
    let support = kernel.support();
    let fl: &Fluid = fluid;
    let no_slip = |w: &WallSet| w.model == (WallModel::Adami { slip: Slip::NoSlip });
    let acc: Vec<DVec3> = (0..fl.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let xi = fl.position[i];
            let rho_i = fl.density[i];
            let si = tau[i] * (1.0 / (rho_i * rho_i));
            let mut a = DVec3::ZERO;
            // Wall pairs first: the mirror term and the wall moment `q` of the extrapolation.
            let mut q = DMat3::ZERO;
            if tau[i] != DMat3::ZERO {
                for (wall, wg) in walls.iter().zip(wall_grids) {
                    if !no_slip(wall) {
                        continue;
                    }
                    wg.for_each_within(&wall.position, xi, support, |w, d, r2| {
                        let (n, depth) = (wall.normal[w], wall.depth[w]);
                        if r2 > 0.0
                            && d.dot(n) - depth > 0.0
                            && !occlusion.blocks_wall(i, d, n, depth)
                        {
                            // Its mass rho_w V_w carries the Adami wet fraction (rho_w = phi
                            // rho), so dry wall particles above the surface fade out.
                            let m_w = wall.density[w] * wall.volume[w];
                            let gw = kernel.gradient(d, r2.sqrt()) * m_w;
                            a += (si + si) * gw;
                            // q.col(c) = sum_w m_w (x_w - x_i)_c grad W.
                            q += outer(gw, -d);
                        }
                    });
                }
            }
            let near_wall = q != DMat3::ZERO;
            // Fluid pairs: the symmetric divergence and, next to a wall, the sums of the
            // renormalised gradient of s = tau / rho^2: `e[d] = sum_j V_j (s_j - s_i) dW/dx_d`
            // and the moment `m = sum_j V_j grad W (x) (x_j - x_i)`.
            let mut e = [DMat3::ZERO; 3];
            let mut m = DMat3::ZERO;
            grid.for_each_within(&fl.position, xi, support, |j, d, r2| {
                if j == i || r2 <= 0.0 || occlusion.blocks_fluid(i, j, d) {
                    return;
                }
                let rho_j = fl.density[j];
                let sj = tau[j] * (1.0 / (rho_j * rho_j));
                if sj == DMat3::ZERO && si == DMat3::ZERO {
                    return;
                }
                let s = si + sj;
                let grad = kernel.gradient(d, r2.sqrt());
                // (sigma grad W)^a = sum_b sigma^ab dW/dx_b (sigma symmetric).
                a += s * grad * fl.mass[j];
                if near_wall {
                    let vg = grad * (fl.mass[j] / rho_j);
                    let ds = sj - si;
                    e[0] += ds * vg.x;
                    e[1] += ds * vg.y;
                    e[2] += ds * vg.z;
                    m += outer(vg, -d);
                }
            });
            if near_wall {
                a += wall_extrapolation(&e, m, q);
            }
            a
        })
        .collect();
    for (x, a) in fluid.acceleration.iter_mut().zip(acc) {
        *x += a;
    }
}

/// Outer product `a (x) b` (`col(c) = a b_c`).
#[inline]
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Smallest determinant of the fluid-side kernel moment `m` (dimensionless; 1.002 with a
/// complete lattice support, 0.281 on the first row beside a flat wall and 0.832 on the second
/// (Wendland C2, h = 1.5 dx; see the unit test), so roughly 0.08 at an edge and 0.02 in a
/// corner) for which the wall stress is extrapolated; below it (a film a particle thick, spray
/// at a wall) the renormalised gradient is not trusted and the wall mirrors `tau_i` alone.
pub const MIN_MOMENT_DETERMINANT: f64 = 0.01;

/// Wall part of the linear stress extrapolation (m/s^2): `sum_w m_w ((x_w - x_i) . grad s_i)
/// grad W_iw = sum_c (d s / d x_c) q.col(c)`, with the renormalised gradient `d s / d x_c =
/// sum_d L_cd e[d]`, `L = m^-1` (`e`, `m` and `q` as summed in `add_acceleration`). Zero where
/// `m` is nearly singular (see [`MIN_MOMENT_DETERMINANT`]).
fn wall_extrapolation(e: &[DMat3; 3], m: DMat3, q: DMat3) -> DVec3 {
    let det = m.determinant();
    if !det.is_finite() || det < MIN_MOMENT_DETERMINANT {
        return DVec3::ZERO;
    }
    // sum_c sum_d L_cd e[d] q_c = sum_d e[d] (q L).col(d).
    let p = q * m.inverse();
    e[0] * p.x_axis + e[1] * p.y_axis + e[2] * p.z_axis
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stress_of_a_pure_shear_and_of_a_uniform_expansion() {
        // Simple shear u = gamma y: tau_xy = mu gamma, no normal stresses.
        let gamma = 3.0;
        let g = DMat3::from_cols(DVec3::ZERO, DVec3::new(gamma, 0.0, 0.0), DVec3::ZERO);
        let t = stress_from_gradient(g, 2.0);
        assert!((t.y_axis.x - 6.0).abs() < 1e-12 && (t.x_axis.y - 6.0).abs() < 1e-12);
        assert!(t.x_axis.x.abs() < 1e-12 && t.y_axis.y.abs() < 1e-12);
        // Uniform expansion v = e x: traceless part zero (no shear stress; Stokes' hypothesis
        // of zero bulk viscosity).
        let t = stress_from_gradient(DMat3::from_diagonal(DVec3::splat(5.0)), 2.0);
        assert!(t.abs_diff_eq(DMat3::ZERO, 1e-12), "{t}");
    }

    #[test]
    fn wall_term_is_exact_for_a_linear_stress_next_to_a_flat_wall() {
        // Half-space lattice (spacing 1, unit masses and densities): fluid rows y = 1/2,
        // 3/2, ..., three wall layers below y = 0, Wendland C2 with h = 1.5. The specific
        // stress s(y) = S0 + y S1 (a Poiseuille-like shear stress falling across the channel)
        // has divergence S1 e_y. At the first rows the symmetric fluid sum plus the mirror
        // (s_w = s_i) sees only the fluid share of that gradient; with the linear
        // extrapolation the sum is exact to the lattice's gradient moment (1.0006): 0.2 %.
        let k = WendlandC2::new(1.5);
        let sym = |xy: f64, yy: f64| {
            DMat3::from_cols(
                DVec3::new(0.0, xy, 0.0),
                DVec3::new(xy, yy, 0.0),
                DVec3::ZERO,
            )
        };
        let (s0, s1) = (sym(3.0, 0.5), sym(-2.0, 0.3));
        let s = |y: f64| s0 + s1 * y;
        let exact = s1 * DVec3::Y;
        for row in 0..3 {
            let xi = DVec3::new(0.0, row as f64 + 0.5, 0.0);
            let si = s(xi.y);
            let (mut a, mut q, mut m) = (DVec3::ZERO, DMat3::ZERO, DMat3::ZERO);
            let mut e = [DMat3::ZERO; 3];
            for ix in -4..=4 {
                for iz in -4..=4 {
                    for iy in -3..8 {
                        let xj = DVec3::new(ix as f64, iy as f64 + 0.5, iz as f64);
                        let d = xi - xj;
                        let r = d.length();
                        if r == 0.0 || r >= k.support() {
                            continue;
                        }
                        let g = k.gradient(d, r);
                        if xj.y < 0.0 {
                            a += (si + si) * g;
                            q += outer(g, -d);
                        } else {
                            let sj = s(xj.y);
                            a += (si + sj) * g;
                            e[0] += (sj - si) * g.x;
                            e[1] += (sj - si) * g.y;
                            e[2] += (sj - si) * g.z;
                            m += outer(g, -d);
                        }
                    }
                }
            }
            let mirror = a;
            let full = a + wall_extrapolation(&e, m, q);
            println!(
                "row {row}: det m = {:.3}, mirror {mirror}, extrapolated {full}, exact {exact}",
                m.determinant()
            );
            assert!((full - exact).length() < 2e-3 * exact.length(), "{full}");
            if row == 0 {
                assert!((mirror - exact).length() > 0.2 * exact.length(), "{mirror}");
            }
        }
        // A nearly singular fluid moment (film at a wall): no extrapolation.
        let thin = DMat3::from_diagonal(DVec3::new(1.0, 0.001, 1.0));
        assert_eq!(
            wall_extrapolation(&[DMat3::IDENTITY; 3], thin, DMat3::IDENTITY),
            DVec3::ZERO
        );
    }
}
