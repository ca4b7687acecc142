//! Pair-once evaluation of the fused neighbour pass, deterministic for any rayon thread count.
//!
//! The fluid is visited in the fluid grid's cell order (slots). The particle in slot k
//! evaluates each fluid pair (k, l) with l > k once ([`CellGrid::for_each_slot_from`]), adds
//! its own side at once and l's side (the terms l's own gather would add, bit for bit, see
//! `PairContext::fluid_pair`) to the chunk's running [`FluidShare`] of l; it also
//! evaluates its wall pairs once, adding the fluid side at once and storing the force on the
//! wall particle as a [`WallShare`]. Slots are processed in fixed chunks of [`CHUNK`]; the chunks' shares are
//! then added in chunk order, so every sum has an order fixed by the cell order alone (the
//! thread count never enters). The terms are antisymmetric per pair as before, so momentum is
//! conserved to round-off; only the order of the additions differs from a full gather.
//!
//! The wall force on a wall particle is the sum over its fluid neighbours in increasing slot
//! order, the order of a gather from the wall particle on non-periodic axes, so wall forces
//! keep their bits; the wall-force phase no longer queries the fluid grid at all.

use crate::cell_grid::CellGrid;
use crate::fluid_pair_simd::{Avx2, Candidates, FluidSimd};
use crate::fluid_rates::{PairContext, Rates};
use crate::wall_pair_simd::WallPairSimd;
use glam::DVec3;
use rayon::prelude::*;

/// Slots per fixed chunk of the pair-once pass.
pub(crate) const CHUNK: usize = 256;

/// The sum of the l sides of a chunk's fluid pairs (k, l) for one particle l: the pairs'
/// terms added in the chunk's pair order. `repr(C)`: the AVX2 kernel (`fluid_pair_simd.rs`)
/// adds acceleration and density rate as one 32-byte vector.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub(crate) struct FluidShare {
    /// Acceleration, m/s^2.
    pub acceleration: DVec3,
    /// Density rate, kg/(m^3 s).
    pub density_rate: f64,
    /// Energy rate, J/(kg s).
    pub energy_rate: f64,
    /// Slot of l in the fluid grid's cell order.
    pub slot: u32,
    /// Pairs summed (0: none yet).
    pub pairs: u32,
}

/// Adds the l side `other` of one pair to the running share `acc[l]`, listing `l` in
/// `touched` on its first pair (the scalar loop's accumulation; the AVX2 kernel's tail uses it
/// too).
#[inline(always)]
pub(crate) fn add_share(acc: &mut [FluidShare], touched: &mut Vec<u32>, l: usize, other: &Rates) {
    let a = &mut acc[l];
    if a.pairs == 0 {
        touched.push(l as u32);
    }
    a.acceleration += other.acceleration;
    a.density_rate += other.density_rate;
    a.energy_rate += other.energy_rate;
    a.pairs += 1;
}

/// Force of one fluid particle on one wall particle.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct WallShare {
    /// Fluid force times the fluid particle's mass (`a m_i`; the wall gets minus this), N.
    pub force: DVec3,
    /// Wall set.
    pub set: u32,
    /// Wall particle within the set.
    pub particle: u32,
}

/// Adds the rates `r` of fluid particle i's pair with particle `w` of wall set `set` to
/// `out` and, where its acceleration is not zero, pushes the force on the wall particle
/// (`r.acceleration * mass`, `mass` = m_i, N) to `shares` (the scalar loop's accumulation;
/// the AVX2 wall kernel's tail uses it too).
#[inline(always)]
pub(crate) fn add_wall(
    out: &mut Rates,
    shares: &mut Vec<WallShare>,
    r: &Rates,
    mass: f64,
    set: usize,
    w: usize,
) {
    out.acceleration += r.acceleration;
    out.density_rate += r.density_rate;
    out.energy_rate += r.energy_rate;
    if r.acceleration != DVec3::ZERO {
        shares.push(WallShare {
            force: r.acceleration * mass,
            set: set as u32,
            particle: w as u32,
        });
    }
}

/// Output of one fixed chunk of slots (kept between steps so its vectors keep their capacity).
#[derive(Debug, Clone, Default)]
pub(crate) struct ChunkOut {
    /// Own-side rates of the chunk's slots, in slot order.
    own: Vec<Rates>,
    /// Shares for higher slots, one per slot the chunk's pairs reach (first-touch order).
    fluid: Vec<FluidShare>,
    /// Wall-particle forces, in pair order.
    wall: Vec<WallShare>,
    /// One particle's fluid candidates (the AVX2 path's buffer).
    candidates: Candidates,
    /// One particle's wall candidates in one wall set.
    wall_candidates: Candidates,
}

/// Scratch memory of the pass: one [`ChunkOut`] per chunk, and one accumulator (one entry
/// per slot, empty between uses) with its touched-slot list per group of chunks.
#[derive(Debug, Clone, Default)]
pub(crate) struct PairOnceScratch {
    chunks: Vec<ChunkOut>,
    accumulators: Vec<(Vec<FluidShare>, Vec<u32>)>,
}

/// Rates of every fluid particle (index order) and the force of the fluid on every wall
/// particle (`[set][particle]`, N).
pub(crate) struct PassOutput {
    /// Rates in index order.
    pub rates: Vec<Rates>,
    /// Wall-particle forces, N.
    pub wall_forces: Vec<Vec<DVec3>>,
}

impl ChunkOut {
    /// Evaluates slots `first..end`; `acc` (one entry per slot, all with `pairs == 0` on entry
    /// and on return) accumulates the other sides, `touched` lists the slots reached. With
    /// `simd` the fluid pairs go through the AVX2 kernel (`fluid_pair_simd.rs`, bit-identical),
    /// with `wall_simd` the served wall pairs through the wall kernel (`wall_pair_simd.rs`,
    /// also bit-identical).
    #[allow(clippy::too_many_arguments)]
    fn fill(
        &mut self,
        ctx: &PairContext,
        simd: Option<&FluidSimd>,
        wall_simd: Option<&WallPairSimd>,
        first: usize,
        end: usize,
        acc: &mut [FluidShare],
        touched: &mut Vec<u32>,
    ) {
        self.own.clear();
        self.fluid.clear();
        self.wall.clear();
        touched.clear();
        let grid: &CellGrid = ctx.grid;
        let order = grid.cell_order();
        let support = ctx.kernel.support();
        let avx2 = Avx2::detect();
        for k in first..end {
            let i = order[k] as usize;
            let mut out = Rates::default();
            let xi = ctx.position[i];
            let me = ctx.packed[k];
            let ci = &ctx.phases[ctx.phase[i] as usize];
            if let Some(simd) = simd {
                let cand = &mut self.candidates;
                if ctx.occlusion.is_empty() {
                    simd.collect_unblocked(grid, xi, support, k + 1, cand);
                } else {
                    simd.collect(grid, xi, support, k + 1, cand, |j, d| {
                        ctx.occlusion.blocks_fluid(i, j, d)
                    });
                }
                simd.fluid_pairs(ctx, i, &me, ci, cand, &mut out, acc, touched);
            } else {
                grid.for_each_slot_from(xi, support, k + 1, |l, j, d, r2| {
                    if r2 > 0.0 && !ctx.occlusion.blocks_fluid(i, j, d) {
                        let mut other = Rates::default();
                        let pl = &ctx.packed[l];
                        ctx.fluid_pair::<true>(i, j, &me, pl, ci, d, r2, &mut out, &mut other);
                        out.neighbours += 1;
                        add_share(acc, touched, l, &other);
                    }
                });
            }
            for (s, (wall, wgrid)) in ctx.walls.iter().zip(ctx.wall_grids).enumerate() {
                let cand = &mut self.wall_candidates;
                if let Some(k) = wall_simd
                    && let Some(slip) = WallPairSimd::serves(ctx, wall, i)
                {
                    // The grid query's candidates, then the kernel.
                    k.collect(ctx, s, i, wgrid, xi, support, cand);
                    k.wall_pairs(ctx, i, s, wall, slip, cand, &mut out, &mut self.wall);
                    continue;
                }
                // The grid query's candidates (r2 > 0), from the particle's Verlet list.
                ctx.wall_lists
                    .collect(s, i, avx2, wgrid, xi, support, cand, |_, _| false);
                for c in 0..cand.len() {
                    let w = cand.index[c] as usize;
                    let d = DVec3::new(cand.dx[c], cand.dy[c], cand.dz[c]);
                    let r = ctx.wall_pair(i, wall, w, d, cand.r2[c]);
                    add_wall(&mut out, &mut self.wall, &r, ctx.mass[i], s, w);
                }
            }
            self.own.push(out);
        }
        for &l in touched.iter() {
            let a = &mut acc[l as usize];
            self.fluid.push(FluidShare { slot: l, ..*a });
            *a = FluidShare::default();
        }
    }
}

/// Runs the pass over all fluid particles of `ctx` (see the module documentation), the fluid
/// and wall pairs through the AVX2 kernels where the CPU and the settings allow
/// ([`FluidSimd::plan`], [`WallPairSimd::plan`], decided once per pass).
pub(crate) fn evaluate(ctx: &PairContext, scratch: &mut PairOnceScratch) -> PassOutput {
    evaluate_with(ctx, scratch, FluidSimd::plan(ctx).as_ref())
}

/// [`evaluate`] with the fluid-pair path given: the AVX2 kernel with `Some`, the scalar loop
/// with `None` (the wall pairs as in [`evaluate`]).
pub(crate) fn evaluate_with(
    ctx: &PairContext,
    scratch: &mut PairOnceScratch,
    simd: Option<&FluidSimd>,
) -> PassOutput {
    evaluate_paths(ctx, scratch, simd, WallPairSimd::plan(ctx).as_ref())
}

/// [`evaluate`] with both paths given: the fluid pairs as in [`evaluate_with`], the served wall
/// pairs through `wall` (its AVX2 kernel, or without AVX2 its wet candidates with the scalar
/// `wall_pair`) with `Some`, every wall pair through the scalar loop with `None`.
pub(crate) fn evaluate_paths(
    ctx: &PairContext,
    scratch: &mut PairOnceScratch,
    simd: Option<&FluidSimd>,
    wall: Option<&WallPairSimd>,
) -> PassOutput {
    let n = ctx.position.len();
    let nchunks = n.div_ceil(CHUNK);
    scratch.chunks.resize_with(nchunks, ChunkOut::default);
    // Each chunk's output depends on the chunk alone (the accumulator comes back empty), so
    // how the chunks are grouped onto accumulators and threads does not matter; a few groups
    // per thread keep the accumulators' memory at a few times n per thread.
    let groups = (4 * rayon::current_num_threads()).clamp(1, nchunks.max(1));
    let per = nchunks.div_ceil(groups).max(1);
    let PairOnceScratch {
        chunks,
        accumulators,
    } = scratch;
    accumulators.resize_with(nchunks.div_ceil(per), Default::default);
    for (acc, _) in accumulators.iter_mut() {
        acc.resize(n, FluidShare::default());
    }
    chunks
        .par_chunks_mut(per)
        .zip(accumulators.par_iter_mut())
        .enumerate()
        .for_each(|(g, (group, (acc, touched)))| {
            for (c, out) in group.iter_mut().enumerate() {
                let first = (g * per + c) * CHUNK;
                let end = (first + CHUNK).min(n);
                out.fill(ctx, simd, wall, first, end, acc, touched);
            }
        });
    // Own sides by slot, then the chunks' shares in chunk order (at most one share per slot
    // and chunk, so each slot's sum runs in chunk order).
    let mut by_slot: Vec<Rates> = Vec::with_capacity(n);
    for c in chunks.iter() {
        by_slot.extend_from_slice(&c.own);
    }
    let mut wall_forces: Vec<Vec<DVec3>> = ctx
        .walls
        .iter()
        .map(|w| vec![DVec3::ZERO; w.len()])
        .collect();
    for c in chunks.iter() {
        for s in &c.fluid {
            let r = &mut by_slot[s.slot as usize];
            r.acceleration += s.acceleration;
            r.density_rate += s.density_rate;
            r.energy_rate += s.energy_rate;
            r.neighbours += s.pairs;
        }
        for s in &c.wall {
            wall_forces[s.set as usize][s.particle as usize] -= s.force;
        }
    }
    let mut rates = vec![Rates::default(); n];
    for (k, &i) in ctx.grid.cell_order().iter().enumerate() {
        rates[i as usize] = by_slot[k];
    }
    PassOutput { rates, wall_forces }
}

#[cfg(test)]
mod tests {
    use crate::*;
    use glam::DVec3;

    fn phase(c0: f64, rho0: f64, mu: f64) -> FluidPhase {
        FluidPhase {
            rest_density: rho0,
            eos: Eos::Tait {
                gamma: 7.0,
                sound_speed: SoundSpeed::Given(c0),
            },
            viscosity: Viscosity {
                dynamic: mu,
                artificial_alpha: 0.05,
            },
            pressure_floor: None,
        }
    }

    /// A sloshing block (random velocities and densities) in a closed Adami tank with a
    /// triangle obstacle; two phases when `two_phases`.
    fn scene(diffusion: DensityDiffusion, two_phases: bool) -> (SphSolver, Fluid, Vec<WallSet>) {
        let dx = 0.02;
        let tank = DVec3::new(0.24, 0.2, 0.2);
        let domain = Domain {
            min: DVec3::splat(-0.1),
            max: tank + 0.1,
            periodic: [false; 3],
        };
        let mut s = SphSettings::new(dx, phase(20.0, 1000.0, 1e-3), domain);
        if two_phases {
            s.phases.push(phase(25.0, 800.0, 5e-3));
        }
        s.diffusion = diffusion;
        let solver = SphSolver::new(s).unwrap();
        let model = WallModel::Adami { slip: Slip::NoSlip };
        // A tilted plate (two triangles) across the upper part of the tank.
        let v = [
            DVec3::new(0.0, 0.0, 0.15),
            DVec3::new(0.24, 0.0, 0.12),
            DVec3::new(0.24, 0.2, 0.12),
            DVec3::new(0.0, 0.2, 0.15),
        ];
        let walls = vec![
            WallSet::box_tank(DVec3::ZERO, tank, dx, 3, false, [false; 3], model).unwrap(),
            WallSet::from_triangles(&v, &[[0, 1, 2], [0, 2, 3]], dx, 2, model).unwrap(),
        ];
        let mut fluid = Fluid::new();
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for k in 0..5 {
            for j in 0..10 {
                for i in 0..12 {
                    let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx
                        + DVec3::new(rnd(), rnd(), rnd()) * 0.1 * dx;
                    let ph = u8::from(two_phases && i >= 6);
                    let rho = if ph == 1 { 800.0 } else { 1000.0 } * (1.0 + 0.01 * rnd());
                    let vel = DVec3::new(rnd(), rnd(), rnd()) * 0.5;
                    fluid.push(x, vel, rho, rho * dx * dx * dx, ph);
                }
            }
        }
        (solver, fluid, walls)
    }

    #[test]
    fn pair_once_pass_matches_the_full_gather_and_keeps_wall_force_bits() {
        // The full gather (each pair evaluated from both sides, the pre-pair-once pass) is the
        // reference: the same terms in another order, so rates agree to round-off (relative
        // 1e-12 of the largest value) and the wall forces, summed in the same slot order on
        // non-periodic axes, agree bit for bit.
        for (diffusion, two) in [
            (DensityDiffusion::Fourtakas { delta: 0.1 }, false),
            (DensityDiffusion::MolteniColagrossi { delta: 0.1 }, true),
            (DensityDiffusion::Antuono { delta: 0.1 }, false),
        ] {
            let (mut solver, mut fluid, mut walls) = scene(diffusion, two);
            assert!(fluid.len() > 2 * super::CHUNK, "several chunks");
            solver.evaluate(&mut fluid, &mut walls).unwrap();
            let ctx = solver.context(&fluid, &walls);
            let full: Vec<_> = (0..fluid.len()).map(|i| ctx.rates(i)).collect();
            let amax = full
                .iter()
                .map(|r| r.acceleration.length())
                .fold(0.0, f64::max);
            let dmax = full
                .iter()
                .map(|r| r.density_rate.abs())
                .fold(0.0, f64::max);
            let emax = full.iter().map(|r| r.energy_rate.abs()).fold(0.0, f64::max);
            assert!(amax > 1.0 && dmax > 1.0, "non-trivial rates {amax} {dmax}");
            for (i, r) in full.iter().enumerate() {
                let ea = (fluid.acceleration[i] - r.acceleration).length();
                let ed = (fluid.density_rate[i] - r.density_rate).abs();
                let ee = (fluid.energy_rate[i] - r.energy_rate).abs();
                assert!(ea <= 1e-12 * amax, "{diffusion:?} a[{i}]: {ea}");
                assert!(ed <= 1e-12 * dmax, "{diffusion:?} drho[{i}]: {ed}");
                assert!(ee <= 1e-12 * emax.max(1e-300), "{diffusion:?} e[{i}]: {ee}");
            }
            let wet = walls
                .iter()
                .map(|w| {
                    w.particle_force
                        .iter()
                        .filter(|f| **f != DVec3::ZERO)
                        .count()
                })
                .sum::<usize>();
            assert!(wet > 100, "wet wall particles {wet}");
            for (s, w) in walls.iter().enumerate() {
                assert_eq!(
                    w.particle_force,
                    ctx.wall_forces(s),
                    "{diffusion:?} set {s}"
                );
            }
        }
    }

    #[test]
    fn pair_once_results_are_bit_identical_for_one_and_two_threads() {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let (mut solver, mut fluid, mut walls) =
                    scene(DensityDiffusion::Fourtakas { delta: 0.1 }, true);
                for _ in 0..15 {
                    solver
                        .step_adaptive(&mut fluid, &mut walls, None, 1e-3)
                        .unwrap();
                }
                (fluid, walls)
            })
        };
        let (f1, w1) = run(1);
        let (f2, w2) = run(2);
        assert_eq!(f1.position, f2.position);
        assert_eq!(f1.velocity, f2.velocity);
        assert_eq!(f1.density, f2.density);
        assert_eq!(f1.energy, f2.energy);
        for (a, b) in w1.iter().zip(&w2) {
            assert_eq!(a.triangle_force, b.triangle_force);
        }
    }
}
