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
//! No-slip Adami walls enter the velocity gradient with their ghost velocity and volume, and
//! the divergence with the fluid particle's own stress (a mirror), so a uniform shear next to a
//! wall has no spurious force; free-slip walls enter neither. Viscous heating is not added to
//! the energy equation, and the viscous force on walls is not in the per-triangle force.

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
                        let dv = wall.ghost_velocity[w] - vi;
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
    let acc: Vec<DVec3> = (0..fl.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let xi = fl.position[i];
            let rho_i = fl.density[i];
            let ti = tau[i] * (1.0 / (rho_i * rho_i));
            let mut a = DVec3::ZERO;
            grid.for_each_within(&fl.position, xi, support, |j, d, r2| {
                if j == i || r2 <= 0.0 || occlusion.blocks_fluid(i, j, d) {
                    return;
                }
                let rho_j = fl.density[j];
                let s = ti + tau[j] * (1.0 / (rho_j * rho_j));
                if s == DMat3::ZERO {
                    return;
                }
                // (sigma grad W)^a = sum_b sigma^ab dW/dx_b (sigma symmetric).
                a += s * kernel.gradient(d, r2.sqrt()) * fl.mass[j];
            });
            if tau[i] != DMat3::ZERO {
                for (wall, wg) in walls.iter().zip(wall_grids) {
                    if wall.model != (WallModel::Adami { slip: Slip::NoSlip }) {
                        continue;
                    }
                    wg.for_each_within(&wall.position, xi, support, |w, d, r2| {
                        let (n, depth) = (wall.normal[w], wall.depth[w]);
                        if r2 > 0.0
                            && d.dot(n) - depth > 0.0
                            && !occlusion.blocks_wall(i, d, n, depth)
                        {
                            // The wall mirrors the fluid's specific stress tau_i / rho_i^2
                            // (as its pressure term mirrors p / rho^2); its mass rho_w V_w
                            // carries the Adami wet fraction (rho_w = phi rho), so dry wall
                            // particles above the surface fade out instead of growing as
                            // 1 / phi through tau / rho_w^2.
                            let m_w = wall.density[w] * wall.volume[w];
                            a += (ti + ti) * kernel.gradient(d, r2.sqrt()) * m_w;
                        }
                    });
                }
            }
            a
        })
        .collect();
    for (x, a) in fluid.acceleration.iter_mut().zip(acc) {
        *x += a;
    }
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
}
