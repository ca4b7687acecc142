//! Particle shifting: after each step particles are moved a little down the gradient of the
//! particle concentration, which keeps the distribution uniform in fast jets and thin sheets
//! where plain WCSPH clumps (tensile instability) and opens holes.
//!
//! Fickian shifting of Lind et al. (2012, J. Comput. Phys. 231:1499) with the coefficient and
//! the tensile term of the delta+-SPH of Sun et al. (2017, Comput. Phys. Commun. 211:30,
//! eq. 9): `dr_i = -A h U_max dt sum_j [1 + R (W_ij / W(dx))^n] grad_i W_ij V_j` with R = 0.2,
//! n = 4 and A = 4 (Sun's `CFL Ma (2h)^2` is `U_max dt / h (2h)^2 = 4 h U_max dt`), `V_j = m_j /
//! rho_j` for fluid and the volume of wet-side, unoccluded Adami wall particles (so particles
//! keep their spacing from walls too). Free surface (Lind et al. 2012, section 3.3): where the
//! divergence of position `div r_i = -sum_j V_j (x_i - x_j) . grad_i W_ij` (3 inside the fluid
//! in 3-D) is below `surface_threshold` (2.75, DualSPHysics' 3-D value), only the tangential part
//! `(I - n n) dr` is applied, n the outward normal (renormalised, see `concentration`), so the surface does not
//! move normal to itself. Every shift is capped at `max_shift` dx, and a shift that would cross a
//! wall surface patch is dropped. Masses are untouched (total mass exact); density, velocity and
//! pressure stay with the particle (no Taylor correction: the shift is O(0.01 dx) per step).

use crate::cell_grid::CellGrid;
use crate::fluid::Fluid;
use crate::settings::{Domain, ParticleShifting};
use crate::wall::{WallModel, WallSet};
use crate::wall_guard::{Samples, SurfaceGrid, first_crossing};
use crate::wall_occlusion::Occlusion;
use crate::wendland::WendlandC2;
use glam::DVec3;
use rayon::prelude::*;

/// Sun et al. (2017) tensile-term constants R and n.
const TENSILE_R: f64 = 0.2;
/// Exponent n of the tensile term.
const TENSILE_N: i32 = 4;

/// Concentration gradient `sum_j [1 + R (W/W(dx))^n] grad_i W_ij V_j` (1/m), divergence of
/// position (dimensionless) and outward unit normal of fluid particle i. The normal is the
/// renormalised kernel gradient `-L_i sum_j grad_i W_ij V_j`, `L_i^-1 = sum_j V_j (x_j - x_i)
/// (x) grad_i W_ij` (Marrone et al. 2010, Comput. Methods Appl. Mech. Eng. 199:2023), which
/// removes the part of the gradient due to disorder; plain `-grad C` where L is singular.
#[allow(clippy::too_many_arguments)]
fn concentration(
    i: usize,
    fluid: &Fluid,
    grid: &CellGrid,
    walls: &[WallSet],
    wall_grids: &[CellGrid],
    occlusion: &Occlusion,
    kernel: &WendlandC2,
    w_dx: f64,
) -> (DVec3, f64, DVec3) {
    let xi = fluid.position[i];
    let support = kernel.support();
    let (mut grad_c, mut div, mut plain) = (DVec3::ZERO, 0.0, DVec3::ZERO);
    let mut b = glam::DMat3::ZERO;
    let mut add = |d: DVec3, r2: f64, v: f64| {
        let r = r2.sqrt();
        let g = kernel.gradient(d, r);
        let ratio = kernel.value(r) / w_dx;
        grad_c += g * (v * (1.0 + TENSILE_R * ratio.powi(TENSILE_N)));
        div -= v * d.dot(g);
        plain += g * v;
        // Column k: grad W (x_j - x_i)_k V_j, with x_j - x_i = -d.
        b += glam::DMat3::from_cols(g * (-d.x * v), g * (-d.y * v), g * (-d.z * v));
    };
    grid.for_each_within(&fluid.position, xi, support, |j, d, r2| {
        if j != i && r2 > 0.0 && !occlusion.blocks_fluid(i, j, d) {
            add(d, r2, fluid.mass[j] / fluid.density[j]);
        }
    });
    for (wall, wg) in walls.iter().zip(wall_grids) {
        if !matches!(wall.model, WallModel::Adami { .. }) {
            continue;
        }
        wg.for_each_within(&wall.position, xi, support, |w, d, r2| {
            let (n, depth) = (wall.normal[w], wall.depth[w]);
            if r2 > 0.0 && d.dot(n) - depth > 0.0 && !occlusion.blocks_wall(i, d, n, depth) {
                add(d, r2, wall.volume[w]);
            }
        });
    }
    let det = b.determinant();
    let n = if det.abs() > 1e-6 {
        -(b.inverse() * plain)
    } else {
        -plain
    };
    (grad_c, div, n.normalize_or_zero())
}

/// Applies one shifting step to `fluid` after a step of `dt` (s) whose largest speed was
/// `u_max` (m/s). `grid`, `wall_grids` and `occlusion` must be those of the current positions.
/// Returns the number of particles shifted. Does nothing for [`ParticleShifting::Off`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn apply(
    shifting: ParticleShifting,
    spacing: f64,
    domain: &Domain,
    grid: &CellGrid,
    walls: &[WallSet],
    wall_grids: &[CellGrid],
    surface_grids: &[SurfaceGrid],
    occlusion: &Occlusion,
    kernel: &WendlandC2,
    fluid: &mut Fluid,
    dt: f64,
    u_max: f64,
) -> usize {
    let ParticleShifting::Fickian {
        strength,
        surface_threshold,
        max_shift,
    } = shifting
    else {
        return 0;
    };
    if fluid.is_empty() || !(u_max > 0.0 && dt > 0.0) {
        return 0;
    }
    let w_dx = kernel.value(spacing);
    let coef = strength * kernel.h * u_max * dt;
    let cap = max_shift * spacing;
    let radius = kernel.support();
    let fl: &Fluid = fluid;
    let shifts: Vec<DVec3> = (0..fl.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let (grad_c, div, n) =
                concentration(i, fl, grid, walls, wall_grids, occlusion, kernel, w_dx);
            let mut dr = grad_c * -coef;
            if div < surface_threshold {
                dr -= n * dr.dot(n);
            }
            let len = dr.length();
            if len > cap {
                dr *= cap / len;
            }
            let from = fl.position[i];
            let to = from + dr;
            let blocked = walls
                .iter()
                .zip(surface_grids)
                .any(|(w, g)| first_crossing(w, Samples::grid(g), from, to, radius).is_some());
            if blocked || !dr.is_finite() {
                DVec3::ZERO
            } else {
                dr
            }
        })
        .collect();
    let mut moved = 0;
    for (x, dr) in fluid.position.iter_mut().zip(&shifts) {
        if *dr == DVec3::ZERO {
            continue;
        }
        moved += 1;
        let mut to = *x + *dr;
        for a in 0..3 {
            if domain.periodic[a] {
                let l = domain.max[a] - domain.min[a];
                to[a] = domain.min[a] + (to[a] - domain.min[a]).rem_euclid(l);
            }
        }
        *x = to;
    }
    moved
}
