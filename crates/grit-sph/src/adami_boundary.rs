//! Adami, Hu & Adams (2012, J. Comput. Phys. 231:7057), eqs. (22)-(28): state of boundary
//! particles extrapolated from the fluid each step,
//! `p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf`,
//! `v_ghost = 2 v_w - sum_f v_f W_wf / sum_f W_wf` (no-slip; free-slip uses v_w), and
//! `rho_w` from p_w by the inverse equation of state, so the fluid-wall pair uses the same
//! symmetric pressure term as a fluid pair. Only fluid on the wet side of the wall particle's
//! surface point contributes, and none whose segment to it crosses a thin wall
//! (`wall_occlusion.rs`), so a wall thinner than the kernel support transmits nothing.

use crate::cell_grid::CellGrid;
use crate::eos::ResolvedEos;
use crate::phase::FluidPhase;
use crate::wall::{Slip, WallSet};
use crate::wall_occlusion::Occlusion;
use crate::wendland::WendlandC2;
use glam::DVec3;
use rayon::prelude::*;

/// Read-only view of the fluid needed by the extrapolation.
pub(crate) struct FluidView<'a> {
    pub position: &'a [DVec3],
    pub velocity: &'a [DVec3],
    pub density: &'a [f64],
    pub pressure: &'a [f64],
    pub phase: &'a [u8],
}

/// Updates `pressure`, `density`, `ghost_velocity` and `ghost_phase` of an Adami wall set.
pub(crate) fn extrapolate_wall_state(
    wall: &mut WallSet,
    slip: Slip,
    fluid: &FluidView<'_>,
    grid: &CellGrid,
    kernel: &WendlandC2,
    gravity: DVec3,
    eos: &[ResolvedEos],
    phases: &[FluidPhase],
    occlusion: &Occlusion,
) {
    let support = kernel.support();
    let n = wall.len();
    let (pos, nrm, depth, vel, acc) = (
        &wall.position,
        &wall.normal,
        &wall.depth,
        &wall.velocity,
        &wall.acceleration,
    );
    let results: Vec<(f64, f64, DVec3, u8)> = (0..n)
        .into_par_iter()
        .with_min_len(256)
        .map(|w| {
            let xw = pos[w];
            let (mut sw, mut sp, mut sv) = (0.0, 0.0, DVec3::ZERO);
            let mut srr = DVec3::ZERO;
            let (mut best_r2, mut best_phase) = (f64::INFINITY, 0u8);
            grid.for_each_within(fluid.position, xw, support, |f, d, r2| {
                // Wet-side test: the fluid particle lies in front of this particle's surface.
                // x_f - anchor = -d - n depth.
                if -d.dot(nrm[w]) - depth[w] <= 0.0 {
                    return;
                }
                // Thin walls: fluid seen through another face does not count.
                if occlusion.blocks_wall(f, -d, nrm[w], depth[w]) {
                    return;
                }
                let wgt = kernel.value(r2.sqrt());
                sw += wgt;
                sp += fluid.pressure[f] * wgt;
                srr += d * (fluid.density[f] * wgt);
                sv += fluid.velocity[f] * wgt;
                if r2 < best_r2 {
                    best_r2 = r2;
                    best_phase = fluid.phase[f];
                }
            });
            if sw <= 0.0 {
                let rho0 = phases[0].rest_density;
                return (0.0, rho0, vel[w], 0u8);
            }
            let ph = best_phase as usize;
            let mut p = (sp + (gravity - acc[w]).dot(srr)) / sw;
            if let Some(floor) = phases[ph].pressure_floor {
                p = p.max(floor);
            }
            let rho = eos[ph].density(p);
            let ghost = match slip {
                Slip::NoSlip => 2.0 * vel[w] - sv / sw,
                Slip::FreeSlip => vel[w],
            };
            (p, rho, ghost, best_phase)
        })
        .collect();
    for (w, (p, rho, g, ph)) in results.into_iter().enumerate() {
        wall.pressure[w] = p;
        wall.density[w] = rho;
        wall.ghost_velocity[w] = g;
        wall.ghost_phase[w] = ph;
    }
}
