//! Adami, Hu & Adams (2012, J. Comput. Phys. 231:7057), eqs. (22)-(28): state of boundary
//! particles extrapolated from the fluid each step,
//! `p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf`,
//! `v_ghost = 2 v_w - sum_f v_f W_wf / sum_f W_wf` (no-slip; free-slip uses v_w), and
//! `rho_w` from p_w by the inverse equation of state, so the fluid-wall pair uses the same
//! symmetric pressure term as a fluid pair. Only fluid on the wet side of the wall particle's
//! surface point contributes, and none whose segment to it crosses a thin wall
//! (`wall_occlusion.rs`), so a wall thinner than the kernel support transmits nothing.
//!
//! Wet fraction (the free surface along a wall): a boundary particle continues the fluid that
//! lies beside its surface point (the ghost-particle picture of Colagrossi & Landrini 2003,
//! J. Comput. Phys. 191:448, with the whole column of layers behind a wetted surface point
//! filled, as Adami's method does). Above a free surface that runs into a wall the fluid
//! beside it is air, so the particle must not act as fluid there; Adami's extrapolation instead gives it the
//! hydrostatic pressure continued upwards, negative (down to `-rho g 1.5 dx` in a tank at
//! rest), and the full mass, which pulled the fluid along the wall at the contact line (issue
//! #5: the fastest particle of a resting tank sat at a vertical edge under the surface and sped
//! up; clamping the pressure at zero left the particle's mass pushing the fluid away and made it
//! worse). The extrapolation therefore weights each particle by the wet fraction
//! `phi = clamp(4 r - 1, 0, 1)` of the point `x_s = x_w + (depth + dx/2) n` (the first fluid
//! row beside its surface point, dx the wall spacing), with `r = S_f / (1 - S_b)` the fluid
//! share of the fluid-side kernel there: `S_f = sum_f V_f W(x_s - x_f)` over the wet-side fluid
//! and `S_b = sum_b V_b W(x_s - x_b)` over the particles of the same wall set (geometry only).
//! On a lattice under a flat surface (Wendland C2, h = 1.5 dx) r is 0.753 at the top fluid row,
//! 0.500 on the surface and 0.250 one row above it, and 0.50 inside a sheet one particle thick,
//! so a wall particle beside the top row or beside a thin sheet counts fully and one beside the
//! first row above the surface not at all; `r >= 0.5` (submerged, also at edges and corners
//! where the wall sum fills the rest of the kernel) leaves Adami's state untouched, and where
//! `1 - S_b` is small (no fluid-side room there) the particle counts fully. The weight applies
//! only to particles above their fluid (negative hydrostatic term `(g - a_w) . sum_f rho_f r_wf
//! W_wf`, the sign that gives them negative pressure): a floor ahead of a surge front or under
//! a sheet keeps Adami's state (weighting those too delayed the SPHERIC-2 dam-break front by
//! 23 ms and raised the jet-on-plate guard stops from 6 to 236). (Taking the mirror
//! point `x_w + 2 depth n` instead, with `clamp(2 r - 1/2)`, also cured the tank but weakened
//! the floor under thin sheets: the deeper layers' mirror points lie above a sheet.)
//! The weight enters through the stored state: `rho_w = phi rho_eos(p)` and
//! `p_w = phi^2 p`, so the wall particle's mass `rho_w V_w` and each pair's pressure term
//! `m_w (p_i / rho_i^2 + p_w / rho_w^2)` and density rate `m_w v . grad W` are the submerged
//! ones times phi (the specific pressure `p_w / rho_w^2` is unchanged), and its read-out pressure
//! is zero above the surface (air). `phi` is floored at [`MIN_WET_FRACTION`] so
//! `p_w / rho_w^2` stays finite.

use crate::cell_grid::CellGrid;
use crate::eos::ResolvedEos;
use crate::phase::FluidPhase;
use crate::wall::{Slip, WallSet};
use crate::wall_occlusion::Occlusion;
use crate::wendland::WendlandC2;
use glam::DVec3;
use rayon::prelude::*;

/// Smallest wet fraction a boundary particle with fluid in its support gets (dimensionless):
/// its pair terms are then 1e-3 of a submerged particle's, and `p_w / rho_w^2` stays finite.
pub const MIN_WET_FRACTION: f64 = 1.0e-3;

/// Read-only view of the fluid needed by the extrapolation.
pub(crate) struct FluidView<'a> {
    pub position: &'a [DVec3],
    pub velocity: &'a [DVec3],
    pub density: &'a [f64],
    pub pressure: &'a [f64],
    pub mass: &'a [f64],
    pub phase: &'a [u8],
}

/// Wet fraction `phi = clamp(4 r - 1, 0, 1)` (floored at [`MIN_WET_FRACTION`]), `r = s_fluid /
/// (1 - s_wall)`, from the fluid kernel sum `s_fluid` and the boundary kernel sum `s_wall` at
/// the point beside a boundary particle's surface point (both dimensionless Shepard sums); see
/// the module documentation.
pub fn wet_fraction(s_fluid: f64, s_wall: f64) -> f64 {
    let room = 1.0 - s_wall;
    // No fluid-side room at the mirror point (a concave corner, thin or odd geometry): keep
    // the particle fully, as Adami's method does.
    if room.is_nan() || room <= 0.25 {
        return 1.0;
    }
    let r = s_fluid / room;
    (4.0 * r - 1.0).clamp(MIN_WET_FRACTION, 1.0)
}

/// Updates `pressure`, `density`, `ghost_velocity` and `ghost_phase` of an Adami wall set;
/// `wall_grid` is the cell grid over the set's own positions.
pub(crate) fn extrapolate_wall_state(
    wall: &mut WallSet,
    wall_grid: &CellGrid,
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
    let spacing = wall.spacing;
    let n = wall.len();
    let (pos, nrm, depth, vel, acc, vol) = (
        &wall.position,
        &wall.normal,
        &wall.depth,
        &wall.velocity,
        &wall.acceleration,
        &wall.volume,
    );
    let results: Vec<(f64, f64, DVec3, u8)> = (0..n)
        .into_par_iter()
        .with_min_len(256)
        .map(|w| {
            let xw = pos[w];
            let (mut sw, mut sp, mut sv) = (0.0, 0.0, DVec3::ZERO);
            let mut srr = DVec3::ZERO;
            let (mut best_r2, mut best_phase) = (f64::INFINITY, 0u8);
            // Wet side: the fluid particle lies in front of this particle's surface point
            // (x_f - anchor = -d - n depth); thin walls: fluid seen through another face does
            // not count.
            let wet = |f: usize, d: DVec3| {
                -d.dot(nrm[w]) - depth[w] > 0.0 && !occlusion.blocks_wall(f, -d, nrm[w], depth[w])
            };
            grid.for_each_within(fluid.position, xw, support, |f, d, r2| {
                if !wet(f, d) {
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
            let hydro = (gravity - acc[w]).dot(srr);
            // Only a particle above its fluid (negative hydrostatic term) can stand beside air
            // over a free surface; below or level with it Adami's state is kept (and the two
            // Shepard sums of the wet fraction are not needed).
            let phi = if hydro < 0.0 {
                // Wet fraction beside the surface point. The wet-side test is the one of this
                // particle (relative to x_w: x_f - x_w = (x_m - x_w) - d_m).
                let xm = xw + (depth[w] + 0.5 * spacing) * nrm[w];
                let mut s_fluid = 0.0;
                grid.for_each_within(fluid.position, xm, support, |f, dm, r2| {
                    let d = dm - (xm - xw);
                    if wet(f, d) {
                        s_fluid += fluid.mass[f] / fluid.density[f] * kernel.value(r2.sqrt());
                    }
                });
                let mut s_wall = 0.0;
                wall_grid.for_each_within(pos, xm, support, |b, _, r2| {
                    s_wall += vol[b] * kernel.value(r2.sqrt());
                });
                wet_fraction(s_fluid, s_wall)
            } else {
                1.0
            };
            let mut p = (sp + hydro) / sw;
            if let Some(floor) = phases[ph].pressure_floor {
                p = p.max(floor);
            }
            let rho = eos[ph].density(p);
            let ghost = match slip {
                Slip::NoSlip => 2.0 * vel[w] - sv / sw,
                Slip::FreeSlip => vel[w],
            };
            (phi * phi * p, phi * rho, ghost, best_phase)
        })
        .collect();
    for (w, (p, rho, g, ph)) in results.into_iter().enumerate() {
        wall.pressure[w] = p;
        wall.density[w] = rho;
        wall.ghost_velocity[w] = g;
        wall.ghost_phase[w] = ph;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shepard sum of a half-space lattice (spacing 1, rows at z = -1/2, -3/2, ...) at height
    /// `z` above its surface, Wendland C2 with h = 1.5.
    fn half_space_sum(z: f64) -> f64 {
        let k = WendlandC2::new(1.5);
        let mut s = 0.0;
        for l in 0..8 {
            for i in -4..=4 {
                for j in -4..=4 {
                    let zz = -(l as f64 + 0.5) - z;
                    s += k.value(((i * i + j * j) as f64 + zz * zz).sqrt());
                }
            }
        }
        s
    }

    #[test]
    fn wet_fraction_is_one_below_the_surface_and_zero_one_row_above() {
        // Point beside a flat vertical wall: the fluid-side room of the kernel is 1 - S_b; cut
        // by a horizontal free surface its fluid share is the half-space sum. The top fluid
        // row (dx/2 under the surface) and the surface count fully, the row dx/2 above it not,
        // the point a quarter spacing above the surface partly (lattice sums, tolerance 0.02).
        let phi = |z: f64| wet_fraction(0.5 * half_space_sum(z), 0.5);
        assert_eq!(phi(-0.5), 1.0);
        assert!((phi(0.0) - 1.0).abs() < 0.02, "{}", phi(0.0));
        assert!(phi(0.5) < 0.02, "{}", phi(0.5));
        assert!(phi(0.25) > 0.1 && phi(0.25) < 0.9, "{}", phi(0.25));
        // Inside a sheet one particle thick (the single lattice plane): counts fully.
        let sheet = half_space_sum(-0.5) - half_space_sum(0.5);
        assert!(wet_fraction(0.5 * sheet, 0.5) > 0.98, "{sheet}");
        assert_eq!(phi(-2.0), 1.0);
        assert_eq!(phi(2.0), MIN_WET_FRACTION);
        // No fluid-side room: the particle counts fully.
        assert_eq!(wet_fraction(0.0, 0.9), 1.0);
        assert_eq!(wet_fraction(0.0, f64::NAN), 1.0);
    }
}
