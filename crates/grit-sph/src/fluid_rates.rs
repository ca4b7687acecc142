//! The fused neighbour pass: for every fluid particle, one gather over its fluid and wall
//! neighbours gives the density rate (continuity + diffusion), the acceleration (symmetric
//! pressure term, artificial and laminar viscosity, wall terms) and the energy rate.
//!
//! Momentum (Monaghan 1992): `dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij`;
//! energy: `de_i/dt = 1/2 sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) v_ij . grad_i W_ij`.
//! Each pair term is antisymmetric in (i, j), so total momentum is conserved to round-off.

use crate::cell_grid::CellGrid;
use crate::density_diffusion::diffusion_rate;
use crate::monaghan_kajtar::repulsion;
use crate::monaghan_viscosity::artificial_viscosity;
use crate::morris_viscosity::laminar_acceleration;
use crate::settings::{DensityDiffusion, DensityMethod};
use crate::wall::{Slip, WallModel, WallSet};
use crate::wendland::WendlandC2;
use glam::DVec3;

/// Constants of a phase used in the pair loop.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PhaseConst {
    pub rho0: f64,
    pub c0: f64,
    pub mu: f64,
    pub alpha: f64,
}

/// Per-particle data of the pair loop, copied into the fluid grid's cell order once per
/// evaluation so that a gather streams one array (`PairContext::packed`, indexed by slot).
/// `repr(C)`: 64 bytes in field order, which the AVX2 kernel (`fluid_pair_simd.rs`) reads as
/// two 256-bit halves.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub(crate) struct PairData {
    /// Velocity, m/s.
    pub velocity: DVec3,
    /// p / rho^2, m^5/(kg s^2).
    pub p_over_rho2: f64,
    /// 1 / rho, m^3/kg.
    pub inv_density: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Sound speed, m/s.
    pub sound: f64,
}

impl PairData {
    /// The pair data of fluid particle `j`.
    pub(crate) fn of(v: DVec3, rho: f64, p: f64, m: f64, c: f64) -> Self {
        let inv = 1.0 / rho;
        Self {
            velocity: v,
            p_over_rho2: p * inv * inv,
            inv_density: inv,
            density: rho,
            mass: m,
            sound: c,
        }
    }
}

/// Everything the pair loop reads.
pub(crate) struct PairContext<'a> {
    pub kernel: WendlandC2,
    pub eta2: f64,
    pub spacing: f64,
    pub gravity: DVec3,
    pub diffusion: DensityDiffusion,
    pub density_method: DensityMethod,
    pub phases: &'a [PhaseConst],
    pub position: &'a [DVec3],
    pub velocity: &'a [DVec3],
    pub density: &'a [f64],
    pub pressure: &'a [f64],
    pub mass: &'a [f64],
    pub phase: &'a [u8],
    pub sound: &'a [f64],
    /// Renormalised density gradients (Antuono diffusion only; empty otherwise), kg/m^4.
    pub density_gradient: &'a [DVec3],
    pub grid: &'a CellGrid,
    /// [`PairData`] of the fluid in the grid's cell order (slot k is particle
    /// `grid.cell_order()[k]`).
    pub packed: &'a [PairData],
    /// Whether every particle has phase 0 of a single-phase setting (skips per-pair phase
    /// lookups).
    pub single_phase: bool,
    pub walls: &'a [WallSet],
    pub wall_grids: &'a [CellGrid],
    /// Verlet lists of each fluid particle's wall candidates (`wall_lists.rs`).
    pub wall_lists: &'a crate::wall_lists::WallLists,
    /// Thin-wall occlusion lists (`wall_occlusion.rs`).
    pub occlusion: &'a crate::wall_occlusion::Occlusion,
}

/// Rates of one particle.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Rates {
    pub acceleration: DVec3,
    pub density_rate: f64,
    pub energy_rate: f64,
    pub neighbours: u32,
}

impl PairContext<'_> {
    /// Contribution of fluid neighbour j (its [`PairData`] `pj`) to particle i (its data `me`,
    /// phase constants `ci`): the same terms as the formulas in the module documentation,
    /// with the per-pair divisions replaced by the reciprocals in [`PairData`] and one
    /// `1/(r^2 + 0.01 h^2)` shared by the artificial viscosity (Monaghan 1992), the laminar
    /// term (Morris 1997) and the density diffusion (Molteni-Colagrossi / Fourtakas).
    ///
    /// With `BOTH`, the same pair's contribution to j (the terms j's own gather would add,
    /// operation for operation: `grad_j W = -grad_i W`, `v_ji = -v_ij`, and every symmetric
    /// factor in the same order, so each term has the same bits) is added to `out_j`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn fluid_pair<const BOTH: bool>(
        &self,
        i: usize,
        j: usize,
        me: &PairData,
        pj: &PairData,
        ci: &PhaseConst,
        d: DVec3,
        r2: f64,
        out: &mut Rates,
        out_j: &mut Rates,
    ) {
        let r = r2.sqrt();
        let grad = self.kernel.gradient(d, r);
        let v_ij = me.velocity - pj.velocity;
        let m_j = pj.mass;
        let m_i = me.mass;
        let vdg = v_ij.dot(grad);
        out.density_rate += m_j * vdg;
        if BOTH {
            // (-v_ij) . (-grad) has the bits of v_ij . grad.
            out_j.density_rate += m_i * vdg;
        }
        let (cj, same_phase) = if self.single_phase {
            (ci, true)
        } else {
            let pj_phase = self.phase[j];
            (&self.phases[pj_phase as usize], pj_phase == self.phase[i])
        };
        let h = self.kernel.h;
        let inv_r2e = 1.0 / (r2 + self.eta2);
        // Monaghan (1992) artificial viscosity, approaching pairs only.
        let vr = v_ij.dot(d);
        let alpha = 0.5 * (ci.alpha + cj.alpha);
        let visc = if vr < 0.0 && alpha != 0.0 {
            // -alpha c_ij h mu_ij / rho_ij with c_ij, rho_ij pair means.
            alpha * h * (me.sound + pj.sound) * (-vr) * inv_r2e / (me.density + pj.density)
        } else {
            0.0
        };
        // The sum of j's pressures and viscosity term is the same for i and j (commutative
        // first addition), so one `pterm` serves both sides.
        let pterm = me.p_over_rho2 + pj.p_over_rho2 + visc;
        out.acceleration -= grad * (m_j * pterm);
        out.energy_rate += 0.5 * m_j * pterm * vdg;
        if BOTH {
            // a_j -= grad_j (m_i pterm) with grad_j = -grad.
            out_j.acceleration += grad * (m_i * pterm);
            out_j.energy_rate += 0.5 * m_i * pterm * vdg;
        }
        let r_dot_grad = d.dot(grad);
        if ci.mu > 0.0 || cj.mu > 0.0 {
            // Morris et al. (1997) eq. (8).
            out.acceleration += v_ij
                * (m_j * (ci.mu + cj.mu) * me.inv_density * pj.inv_density * r_dot_grad * inv_r2e);
            if BOTH {
                // v_ji = -v_ij.
                out_j.acceleration -= v_ij
                    * (m_i
                        * (cj.mu + ci.mu)
                        * pj.inv_density
                        * me.inv_density
                        * r_dot_grad
                        * inv_r2e);
            }
        }
        if self.density_method == DensityMethod::Continuity && same_phase {
            let v_j = m_j * pj.inv_density;
            let v_i = m_i * me.inv_density;
            let (rho_i, rho_j) = (me.density, pj.density);
            match self.diffusion {
                DensityDiffusion::None => {}
                DensityDiffusion::MolteniColagrossi { delta } => {
                    out.density_rate +=
                        delta * h * ci.c0 * 2.0 * (rho_j - rho_i) * (-r_dot_grad) * inv_r2e * v_j;
                    if BOTH {
                        out_j.density_rate += delta
                            * h
                            * cj.c0
                            * 2.0
                            * (rho_i - rho_j)
                            * (-r_dot_grad)
                            * inv_r2e
                            * v_i;
                    }
                }
                DensityDiffusion::Fourtakas { delta } => {
                    // Hydrostatic part rho^H_j - rho^H_i = -rho_0 g . r_ij / c_0^2.
                    let g_dot_d = self.gravity.dot(d);
                    let hydro = -ci.rho0 * g_dot_d / (ci.c0 * ci.c0);
                    out.density_rate += delta
                        * h
                        * ci.c0
                        * 2.0
                        * (rho_j - rho_i - hydro)
                        * (-r_dot_grad)
                        * inv_r2e
                        * v_j;
                    if BOTH {
                        // g . r_ji = -(g . r_ij) exactly.
                        let hydro_j = -cj.rho0 * (-g_dot_d) / (cj.c0 * cj.c0);
                        out_j.density_rate += delta
                            * h
                            * cj.c0
                            * 2.0
                            * (rho_i - rho_j - hydro_j)
                            * (-r_dot_grad)
                            * inv_r2e
                            * v_i;
                    }
                }
                DensityDiffusion::Antuono { .. } => {
                    let grad_sum = if self.density_gradient.is_empty() {
                        DVec3::ZERO
                    } else {
                        self.density_gradient[i] + self.density_gradient[j]
                    };
                    if BOTH {
                        out_j.density_rate += diffusion_rate(
                            self.diffusion,
                            rho_j,
                            rho_i,
                            v_i,
                            -d,
                            r2,
                            r_dot_grad,
                            h,
                            self.eta2,
                            cj.c0,
                            cj.rho0,
                            self.gravity,
                            grad_sum,
                            -grad,
                        );
                    }
                    out.density_rate += diffusion_rate(
                        self.diffusion,
                        rho_i,
                        rho_j,
                        v_j,
                        d,
                        r2,
                        r_dot_grad,
                        h,
                        self.eta2,
                        ci.c0,
                        ci.rho0,
                        self.gravity,
                        grad_sum,
                        grad,
                    );
                }
            }
        }
    }

    /// Contribution of boundary particle w of wall set `s` to fluid particle i (also used,
    /// negated and weighted by m_i, for the force on the wall).
    #[inline]
    pub(crate) fn wall_pair(&self, i: usize, wall: &WallSet, w: usize, d: DVec3, r2: f64) -> Rates {
        let mut out = Rates::default();
        // Wet-side test: i must lie in front of w's surface point
        // (x_i - anchor = d - n depth).
        if d.dot(wall.normal[w]) - wall.depth[w] <= 0.0 {
            return out;
        }
        // Thin walls: a wall particle seen through another face mirrors i instead.
        let occluded = self
            .occlusion
            .blocks_wall(i, d, wall.normal[w], wall.depth[w]);
        match wall.model {
            WallModel::Adami { slip } => {
                let r = r2.sqrt();
                let grad = self.kernel.gradient(d, r);
                let rho_i = self.density[i];
                let (p_w, rho_w, ghost) = if occluded {
                    let g = self.gravity - wall.acceleration[w];
                    let v = (self.velocity[i], wall.velocity[w]);
                    crate::wall_occlusion::mirror(self.pressure[i], rho_i, g, -d, v, slip)
                } else {
                    (wall.pressure[w], wall.density[w], wall.ghost_velocity[w])
                };
                let m_w = rho_w * wall.volume[w];
                let ph = &self.phases[self.phase[i] as usize];
                let v_wall = self.velocity[i] - wall.velocity[w];
                out.density_rate += m_w * v_wall.dot(grad);
                let v_ghost = self.velocity[i] - ghost;
                let visc = artificial_viscosity(
                    ph.alpha,
                    v_ghost,
                    d,
                    r2,
                    self.sound[i],
                    0.5 * (rho_i + rho_w),
                    self.kernel.h,
                    self.eta2,
                );
                let pterm = self.pressure[i] / (rho_i * rho_i) + p_w / (rho_w * rho_w) + visc;
                out.acceleration -= grad * (m_w * pterm);
                out.energy_rate += 0.5 * m_w * pterm * v_wall.dot(grad);
                if slip == Slip::NoSlip && ph.mu > 0.0 {
                    out.acceleration += laminar_acceleration(
                        m_w,
                        ph.mu,
                        ph.mu,
                        rho_i,
                        rho_w,
                        d.dot(grad),
                        r2,
                        self.eta2,
                        v_ghost,
                    );
                }
            }
            WallModel::MonaghanKajtar { .. } if occluded => {}
            WallModel::MonaghanKajtar { strength } => {
                let beta = self.spacing / wall.spacing;
                out.acceleration += repulsion(&self.kernel, strength, beta, d, r2);
            }
        }
        out
    }

    /// All rates of particle i by a full gather over its neighbours (the reference the
    /// pair-once pass of `pair_once.rs` is tested against).
    #[cfg(test)]
    pub(crate) fn rates(&self, i: usize) -> Rates {
        let mut out = Rates::default();
        let xi = self.position[i];
        let support = self.kernel.support();
        let me = PairData::of(
            self.velocity[i],
            self.density[i],
            self.pressure[i],
            self.mass[i],
            self.sound[i],
        );
        let ci = &self.phases[self.phase[i] as usize];
        self.grid.for_each_slot_within(xi, support, |k, j, d, r2| {
            if j != i && r2 > 0.0 && !self.occlusion.blocks_fluid(i, j, d) {
                let mut unused = Rates::default();
                self.fluid_pair::<false>(
                    i,
                    j,
                    &me,
                    &self.packed[k],
                    ci,
                    d,
                    r2,
                    &mut out,
                    &mut unused,
                );
                out.neighbours += 1;
            }
        });
        for (wall, grid) in self.walls.iter().zip(self.wall_grids) {
            grid.for_each_within(&wall.position, xi, support, |w, d, r2| {
                if r2 > 0.0 {
                    let r = self.wall_pair(i, wall, w, d, r2);
                    out.acceleration += r.acceleration;
                    out.density_rate += r.density_rate;
                    out.energy_rate += r.energy_rate;
                }
            });
        }
        out
    }

    /// Renormalised density gradient of particle i (Antuono et al. 2010):
    /// `L_i = [sum_j V_j (x_j - x_i) (x) grad_i W_ij]^-1`, `<grad rho>_i = sum_j V_j (rho_j - rho_i)
    /// L_i grad_i W_ij`, over neighbours of the same phase; zero where L is singular
    /// (isolated particles).
    pub(crate) fn renormalised_density_gradient(&self, i: usize) -> DVec3 {
        let xi = self.position[i];
        let rho_i = self.density[i];
        let mut m = glam::DMat3::ZERO;
        let mut g = DVec3::ZERO;
        self.grid
            .for_each_within(self.position, xi, self.kernel.support(), |j, d, r2| {
                if j == i || r2 <= 0.0 || self.phase[j] != self.phase[i] {
                    return;
                }
                let grad = self.kernel.gradient(d, r2.sqrt());
                let v = self.mass[j] / self.density[j];
                // L^-1 = sum V grad W (x) (x_j - x_i) (so that L is exact for linear fields):
                // column k is grad W * (x_j - x_i)_k.
                m +=
                    glam::DMat3::from_cols(grad * (-d.x * v), grad * (-d.y * v), grad * (-d.z * v));
                g += grad * ((self.density[j] - rho_i) * v);
            });
        let det = m.determinant();
        if det.abs() < 1e-3 {
            return DVec3::ZERO;
        }
        m.inverse() * g
    }

    /// Summation density of particle i: fluid and Adami wall particles.
    pub(crate) fn summation_density(&self, i: usize) -> f64 {
        let xi = self.position[i];
        let support = self.kernel.support();
        let mut rho = 0.0;
        self.grid
            .for_each_within(self.position, xi, support, |j, d, r2| {
                if self.occlusion.blocks_fluid(i, j, d) {
                    return;
                }
                rho += self.mass[j] * self.kernel.value(r2.sqrt());
            });
        let rho0 = self.phases[self.phase[i] as usize].rho0;
        for (wall, grid) in self.walls.iter().zip(self.wall_grids) {
            if !matches!(wall.model, WallModel::Adami { .. }) {
                continue;
            }
            grid.for_each_within(&wall.position, xi, support, |w, d, r2| {
                if d.dot(wall.normal[w]) - wall.depth[w] > 0.0
                    && !self
                        .occlusion
                        .blocks_wall(i, d, wall.normal[w], wall.depth[w])
                {
                    rho += rho0 * wall.volume[w] * self.kernel.value(r2.sqrt());
                }
            });
        }
        rho
    }

    /// Force of the fluid on each particle of wall set `s` (N), gathered over fluid neighbours
    /// in the grid's fixed order (the reference the pair-once pass is tested against).
    #[cfg(test)]
    pub(crate) fn wall_forces(&self, s: usize) -> Vec<DVec3> {
        use rayon::prelude::*;
        let wall = &self.walls[s];
        let support = self.kernel.support();
        (0..wall.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|w| {
                let mut f = DVec3::ZERO;
                self.grid
                    .for_each_within(self.position, wall.position[w], support, |i, d, r2| {
                        if r2 > 0.0 {
                            // d = x_w - x_i; the pair function wants x_i - x_w.
                            let r = self.wall_pair(i, wall, w, -d, r2);
                            f -= r.acceleration * self.mass[i];
                        }
                    });
                f
            })
            .collect()
    }
}
