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
use crate::wall_state_simd::{Scratch, WallSimd};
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

/// Kernel-weighted sums of the wet-side fluid around one wall particle (Adami's eqs. 22-28
/// before the division): `sw = sum W` (1/m^3), `sp = sum p_f W` (Pa/m^3), `srr = sum (x_w -
/// x_f) rho_f W` (kg/m^5, as a vector), `sv = sum v_f W` (m/s/m^3), and the phase of the
/// nearest wet-side fluid particle (`best_r2`, m^2, with strict `<` in visit order).
#[derive(Debug, Clone, Copy)]
pub(crate) struct WetSums {
    /// `sum W`, 1/m^3.
    pub sw: f64,
    /// `sum p_f W`, Pa/m^3.
    pub sp: f64,
    /// `sum d rho_f W` with `d = x_w - x_f`, kg/m^5.
    pub srr: DVec3,
    /// `sum v_f W`, m/(s m^3).
    pub sv: DVec3,
    /// Squared distance of the nearest contributing particle so far, m^2.
    pub best_r2: f64,
    /// Phase of that particle.
    pub best_phase: u8,
}

impl Default for WetSums {
    fn default() -> Self {
        Self {
            sw: 0.0,
            sp: 0.0,
            srr: DVec3::ZERO,
            sv: DVec3::ZERO,
            best_r2: f64::INFINITY,
            best_phase: 0,
        }
    }
}

impl WetSums {
    /// Adds fluid particle `f` at `d = x_w - x_f` (m), `r2 = |d|^2` (m^2): the scalar terms
    /// every path adds, in this order.
    #[inline(always)]
    pub(crate) fn add(
        &mut self,
        kernel: &WendlandC2,
        fluid: &FluidView<'_>,
        f: usize,
        d: DVec3,
        r2: f64,
    ) {
        let wgt = kernel.value(r2.sqrt());
        self.sw += wgt;
        self.sp += fluid.pressure[f] * wgt;
        self.srr += d * (fluid.density[f] * wgt);
        self.sv += fluid.velocity[f] * wgt;
        if r2 < self.best_r2 {
            self.best_r2 = r2;
            self.best_phase = fluid.phase[f];
        }
    }
}

/// Wet side of wall particle `w` (unit normal `n`, depth `depth` in m): fluid particle `f` at
/// `d = x_w - x_f` (m) lies in front of the particle's surface point (`x_f - anchor = -d - n
/// depth`) and is not seen through another face of a thin wall.
#[inline(always)]
pub(crate) fn wet(occlusion: &Occlusion, f: usize, d: DVec3, n: DVec3, depth: f64) -> bool {
    -d.dot(n) - depth > 0.0 && !occlusion.blocks_wall(f, -d, n, depth)
}

/// The reference gather of [`WetSums`] for the wall particle at `xw` (normal `n`, depth in
/// m): `for_each_within` over the fluid grid, the wet-side test per particle.
#[allow(clippy::too_many_arguments)]
pub(crate) fn wet_sums_scalar(
    fluid: &FluidView<'_>,
    grid: &CellGrid,
    kernel: &WendlandC2,
    occlusion: &Occlusion,
    xw: DVec3,
    n: DVec3,
    depth: f64,
) -> WetSums {
    let mut s = WetSums::default();
    grid.for_each_within(fluid.position, xw, kernel.support(), |f, d, r2| {
        if wet(occlusion, f, d, n, depth) {
            s.add(kernel, fluid, f, d, r2);
        }
    });
    s
}

/// The boundary Shepard sums `S_b` of the wet fraction (dimensionless, one per wall particle,
/// computed when first needed) of one wall set, kept while the set's geometry (positions,
/// normals, depths, volumes, spacing) and the kernel support keep their bits: for fixed walls
/// `S_b` is the same every step, so only moving walls recompute it. A value is exactly the
/// one the gather would give again (the same inputs, the same wall grid: the solver rebuilds
/// a wall grid only when the positions change).
#[derive(Debug, Clone, Default)]
pub(crate) struct WallSumCache {
    /// Positions the values belong to, m.
    position: Vec<DVec3>,
    /// Unit normals the values belong to.
    normal: Vec<DVec3>,
    /// Depths the values belong to, m.
    depth: Vec<f64>,
    /// Volumes the values belong to, m^3.
    volume: Vec<f64>,
    /// Bits of the wall spacing the values belong to (m).
    spacing: u64,
    /// Bits of the kernel support the values belong to (m).
    support: u64,
    /// `S_b` per wall particle, `None` until computed.
    value: Vec<Option<f64>>,
}

/// Whether two slices of f64 have the same length and bits (a fold without early exit, so
/// it runs as vector code over the whole wall set).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .fold(0u64, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
            == 0
}

/// Whether two slices of vectors have the same length and bits.
fn same_bits3(a: &[DVec3], b: &[DVec3]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).fold(0u64, |acc, (x, y)| {
            acc | (x.x.to_bits() ^ y.x.to_bits())
                | (x.y.to_bits() ^ y.y.to_bits())
                | (x.z.to_bits() ^ y.z.to_bits())
        }) == 0
}

impl WallSumCache {
    /// Keeps the values if `wall`'s geometry and `support` (m) are those they belong to;
    /// otherwise forgets them and records the new geometry.
    fn validate(&mut self, wall: &WallSet, support: f64) {
        let same = self.spacing == wall.spacing.to_bits()
            && self.support == support.to_bits()
            && self.value.len() == wall.len()
            && same_bits3(&self.position, &wall.position)
            && same_bits3(&self.normal, &wall.normal)
            && same_bits(&self.depth, &wall.depth)
            && same_bits(&self.volume, &wall.volume);
        if same {
            return;
        }
        self.position.clone_from(&wall.position);
        self.normal.clone_from(&wall.normal);
        self.depth.clone_from(&wall.depth);
        self.volume.clone_from(&wall.volume);
        self.spacing = wall.spacing.to_bits();
        self.support = support.to_bits();
        self.value.clear();
        self.value.resize(wall.len(), None);
    }
}

/// The reference gather of the fluid Shepard sum `S_f = sum_f m_f / rho_f W(x_m - x_f)` of
/// the wet fraction at `xm` (m), over the fluid on the wet side of the wall particle at `xw`
/// (normal `n`, depth in m; relative to x_w: `x_f - x_w = (x_m - x_w) - d_m`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn fluid_sum_scalar(
    fluid: &FluidView<'_>,
    grid: &CellGrid,
    kernel: &WendlandC2,
    occlusion: &Occlusion,
    xw: DVec3,
    xm: DVec3,
    n: DVec3,
    depth: f64,
) -> f64 {
    let mut s_fluid = 0.0;
    grid.for_each_within(fluid.position, xm, kernel.support(), |f, dm, r2| {
        let d = dm - (xm - xw);
        if wet(occlusion, f, d, n, depth) {
            s_fluid += fluid.mass[f] / fluid.density[f] * kernel.value(r2.sqrt());
        }
    });
    s_fluid
}

/// Where a point has no fluid particle within the kernel support `R`, so that a wall particle
/// there gathers nothing, exactly as the grid query would find (the tests are conservative):
/// 1. outside, on an axis that is not periodic, the fluid's bounding box grown by `R` and a
///    margin (1e-9 of the coordinates' and support's magnitude, far above the rounding of the
///    query's `r2`; `d` on such an axis is `x_w - x_f` without an image shift);
/// 2. without periodic axes, in a cell of a coarse occupancy grid over the fluid's box (cells
///    of `c = R (1 + 1e-6)`, cell coordinates `t = (x - lo) / c`) none of whose 27 neighbours
///    holds fluid: a pair closer than `R` has computed `|t_w - t_f| < 1 - 1e-6 + 3e-10` on
///    every axis (at most 1e6 cells per axis), so its cells are neighbours.
struct FluidReach {
    /// Lower corner of the grown box, m.
    lo: DVec3,
    /// Upper corner of the grown box, m.
    hi: DVec3,
    /// Periodic axes (never tested).
    periodic: [bool; 3],
    /// The occupancy grid, where there is one.
    near: Option<Occupancy>,
}

/// Cells of the fluid's box holding fluid or next to a cell that does (see [`FluidReach`]).
struct Occupancy {
    /// Lower corner of the fluid's box, m.
    lo: DVec3,
    /// Cell size, m.
    cell: f64,
    /// Cells per axis.
    dims: [usize; 3],
    /// Per cell (x fastest): fluid in it or in a neighbour.
    near: Vec<bool>,
}

impl Occupancy {
    /// The cell of `x` (m), `None` outside the grid (or NaN).
    #[inline]
    fn cell(&self, x: DVec3) -> Option<usize> {
        let mut c = [0usize; 3];
        for a in 0..3 {
            let t = (x[a] - self.lo[a]) / self.cell;
            if !(t >= 0.0 && t < self.dims[a] as f64) {
                return None;
            }
            c[a] = t as usize;
        }
        Some((c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0])
    }

    /// The grid over the box `lo..hi` (m, finite) of `position` with cells of `cell` (m), or
    /// `None` when it would have more than 1e6 cells along an axis or 2^20 in all.
    fn new(position: &[DVec3], lo: DVec3, hi: DVec3, cell: f64) -> Option<Self> {
        let mut dims = [0usize; 3];
        for a in 0..3 {
            let n = ((hi[a] - lo[a]) / cell).floor();
            if !(n.is_finite() && (0.0..=1e6).contains(&n)) {
                return None;
            }
            dims[a] = n as usize + 2;
        }
        if dims.iter().product::<usize>() > 1 << 20 {
            return None;
        }
        let mut g = Self {
            lo,
            cell,
            dims,
            near: vec![false; dims.iter().product()],
        };
        let mut occupied = vec![false; g.near.len()];
        for p in position {
            if let Some(c) = g.cell(*p) {
                occupied[c] = true;
            }
        }
        // Dilate by one cell along each axis in turn (the 27-cell neighbourhood).
        let strides = [1, dims[0], dims[0] * dims[1]];
        for a in 0..3 {
            for (c, out) in g.near.iter_mut().enumerate() {
                let i = (c / strides[a]) % dims[a];
                *out = occupied[c]
                    || (i > 0 && occupied[c - strides[a]])
                    || (i + 1 < dims[a] && occupied[c + strides[a]]);
            }
            occupied.copy_from_slice(&g.near);
        }
        Some(g)
    }
}

impl FluidReach {
    /// The reach of the fluid at `position` (m) for support `support` (m); NaN coordinates are
    /// left out (such a particle is never within the support of anything), infinite ones make
    /// the box infinite (and leave out the occupancy grid).
    fn new(position: &[DVec3], support: f64, periodic: [bool; 3]) -> Self {
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for p in position {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let scale = lo.abs().max_element().max(hi.abs().max_element());
        let grow = support + 1e-9 * (scale + support);
        let near = if periodic.iter().any(|&p| p) || !(lo.is_finite() && hi.is_finite()) {
            None
        } else {
            Occupancy::new(position, lo, hi, support * (1.0 + 1e-6))
        };
        Self {
            lo: lo - grow,
            hi: hi + grow,
            periodic,
            near,
        }
    }

    /// Whether no fluid lies within the support of `x` (m) by the tests above (false for NaN).
    #[inline]
    fn dry(&self, x: DVec3) -> bool {
        if (0..3).any(|a| !self.periodic[a] && (x[a] < self.lo[a] || x[a] > self.hi[a])) {
            return true;
        }
        match &self.near {
            Some(g) => g.cell(x).is_some_and(|c| !g.near[c]),
            None => false,
        }
    }
}

/// Updates `pressure`, `density`, `ghost_velocity` and `ghost_phase` of an Adami wall set;
/// `wall_grid` is the cell grid over the set's own positions. The wet-side sums run through
/// the AVX2 path of `wall_state_simd.rs` where the CPU has AVX2 (bit-identical results).
#[allow(clippy::too_many_arguments)]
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
    periodic: [bool; 3],
    cache: &mut WallSumCache,
) {
    let simd = WallSimd::plan(kernel, occlusion, fluid.position.len(), grid);
    extrapolate_with(
        wall,
        wall_grid,
        slip,
        fluid,
        grid,
        kernel,
        gravity,
        eos,
        phases,
        occlusion,
        periodic,
        cache,
        simd.as_ref(),
    );
}

/// [`extrapolate_wall_state`] with the wet-side sums from `simd`'s candidate path (`None`:
/// the reference gather [`wet_sums_scalar`] for every particle).
#[allow(clippy::too_many_arguments)]
pub(crate) fn extrapolate_with(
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
    periodic: [bool; 3],
    cache: &mut WallSumCache,
    simd: Option<&WallSimd>,
) {
    let support = kernel.support();
    // Wall particles far from all fluid (most of a tank's walls) skip the gathers.
    let reach = FluidReach::new(fluid.position, support, periodic);
    cache.validate(wall, support);
    let spacing = wall.spacing;
    let (pos, nrm, depth, vel, acc, vol) = (
        &wall.position,
        &wall.normal,
        &wall.depth,
        &wall.velocity,
        &wall.acceleration,
        &wall.volume,
    );
    wall.pressure
        .par_iter_mut()
        .zip(wall.density.par_iter_mut())
        .zip(wall.ghost_velocity.par_iter_mut())
        .zip(wall.ghost_phase.par_iter_mut())
        .zip(cache.value.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each_init(
            Scratch::default,
            |list, (w, ((((p_out, rho_out), g_out), ph_out), slot))| {
                let (xw, nw, dw) = (pos[w], nrm[w], depth[w]);
                let sums = match simd {
                    _ if reach.dry(xw) => WetSums::default(),
                    Some(s) => {
                        s.wet_sums(fluid, grid, kernel, occlusion, &pos[w], &nrm[w], dw, list)
                    }
                    None => wet_sums_scalar(fluid, grid, kernel, occlusion, xw, nw, dw),
                };
                let WetSums {
                    sw,
                    sp,
                    srr,
                    sv,
                    best_phase,
                    ..
                } = sums;
                if sw <= 0.0 {
                    *p_out = 0.0;
                    *rho_out = phases[0].rest_density;
                    *g_out = vel[w];
                    *ph_out = 0;
                    return;
                }
                let ph = best_phase as usize;
                let hydro = (gravity - acc[w]).dot(srr);
                // Only a particle above its fluid (negative hydrostatic term) can stand beside air
                // over a free surface; below or level with it Adami's state is kept (and the two
                // Shepard sums of the wet fraction are not needed).
                let phi = if hydro < 0.0 {
                    // Wet fraction beside the surface point. The wet-side test is the one of this
                    // particle (relative to x_w: x_f - x_w = (x_m - x_w) - d_m).
                    let xm = xw + (dw + 0.5 * spacing) * nw;
                    let s_fluid = match simd {
                        Some(s) => s.fluid_sum(
                            fluid, grid, kernel, occlusion, &pos[w], xm, &nrm[w], dw, list,
                        ),
                        None => fluid_sum_scalar(fluid, grid, kernel, occlusion, xw, xm, nw, dw),
                    };
                    // The boundary sum: geometry only, cached (see `WallSumCache`).
                    let s_wall = *slot.get_or_insert_with(|| {
                        let mut s_wall = 0.0;
                        wall_grid.for_each_within(pos, xm, support, |b, _, r2| {
                            s_wall += vol[b] * kernel.value(r2.sqrt());
                        });
                        s_wall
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
                *g_out = match slip {
                    Slip::NoSlip => 2.0 * vel[w] - sv / sw,
                    Slip::FreeSlip => vel[w],
                };
                *p_out = phi * phi * p;
                *rho_out = phi * rho;
                *ph_out = best_phase;
            },
        );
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

    #[test]
    fn dry_points_have_no_fluid_within_the_support() {
        // An L-shaped cloud (a column and a floor layer) and query points around it, on and
        // near cell edges: every point called dry has no fluid particle closer than the
        // support, and points far from the cloud inside its bounding box are called dry.
        let mut s = 12345u64;
        let mut rnd = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut fluid = Vec::new();
        for _ in 0..2000 {
            fluid.push(DVec3::new(rnd() * 0.3, rnd(), rnd() * 0.6));
            fluid.push(DVec3::new(rnd() * 1.2, rnd(), rnd() * 0.1));
        }
        let support = 0.12;
        let reach = FluidReach::new(&fluid, support, [false; 3]);
        assert!(reach.near.is_some());
        let (mut dry, mut inside_dry) = (0, 0);
        for k in 0..20000 {
            let mut x = DVec3::new(rnd() * 1.6 - 0.2, rnd() * 1.4 - 0.2, rnd() * 1.0 - 0.2);
            if k % 3 == 0 {
                // Exactly one support away from a fluid particle along an axis.
                let f = fluid[k % fluid.len()];
                x = f + [DVec3::X, DVec3::Y, DVec3::Z][k % 9 / 3] * support;
            }
            if reach.dry(x) {
                dry += 1;
                let inside = x.cmpge(DVec3::ZERO).all() && x.cmple(DVec3::new(1.2, 1.0, 0.6)).all();
                inside_dry += usize::from(inside);
                let nearest = fluid
                    .iter()
                    .map(|f| (x - *f).length())
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest >= support, "{x}: fluid at {nearest}");
            }
        }
        assert!(dry > 3000 && inside_dry > 1000, "{dry} {inside_dry}");
        // Periodic axes: the box test skips them, the occupancy grid is off.
        let periodic = FluidReach::new(&fluid, support, [true, false, false]);
        assert!(periodic.near.is_none());
        assert!(!periodic.dry(DVec3::new(5.0, 0.5, 0.05)));
        assert!(!reach.dry(DVec3::NAN));
    }
}
