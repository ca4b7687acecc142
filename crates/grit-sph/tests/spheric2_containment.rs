//! Containment in the closed SPHERIC test 2 tank (Kleefsman et al. 2005, J. Comput. Phys.
//! 206:363; geometry as `tests/src/cases/sph_spheric2.rs`): a closed tank holds its water,
//! so the count of particles outside the tank box must stay zero (mass conservation of the
//! closed system). Issue 5: the full dx = 0.04 run lost 140 of 10,850 particles between 0.6
//! and 1 s. This shorter reproduction (dx = 0.06, to 0.8 s, about a minute in the dev profile)
//! prints where and when each particle first leaves the tank.

use glam::DVec3;
use grit_sph::*;

const TANK: [f64; 3] = [3.22, 1.0, 1.0];
const COLUMN_X: f64 = 1.992;
const COLUMN_DEPTH: f64 = 0.55;
const BOX_LO: [f64; 3] = [0.6635, 0.2985, 0.0];
const BOX_SIZE: [f64; 3] = [0.161, 0.403, 0.161];

/// The obstacle as triangles (no bottom face), outward normals.
fn box_mesh() -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let lo = DVec3::from(BOX_LO);
    let s = DVec3::from(BOX_SIZE);
    let v: Vec<DVec3> = (0..8)
        .map(|k| lo + s * DVec3::new((k & 1) as f64, ((k >> 1) & 1) as f64, (k >> 2) as f64))
        .collect();
    let quads: [[u32; 4]; 5] = [
        [0, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [4, 5, 7, 6],
    ];
    let centre = lo + 0.5 * s;
    let mut tris = Vec::new();
    for q in quads {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            if (b - a).cross(c - a).dot((a + b + c) / 3.0 - centre) < 0.0 {
                tris.push([t[0], t[2], t[1]]);
            } else {
                tris.push(t);
            }
        }
    }
    (v, tris)
}

/// Runs the dam break at spacing `dx` (m) to `t_end` (s); returns the number of distinct
/// particles ever found outside the tank box and the number removed from the domain.
fn run(dx: f64, t_end: f64) -> (usize, usize) {
    let g = 9.81;
    let c0 = 10.0 * (2.0 * g * COLUMN_DEPTH).sqrt();
    let phase = FluidPhase::tait_water(c0, 1e-3, 0.02);
    let tank = DVec3::from(TANK);
    let domain = Domain {
        min: DVec3::splat(-0.2),
        max: tank + 0.2,
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, phase, domain);
    settings.gravity = DVec3::new(0.0, 0.0, -g);
    let mut solver = SphSolver::new(settings).unwrap();
    let model = WallModel::Adami {
        slip: Slip::FreeSlip,
    };
    let (bv, bt) = box_mesh();
    let mut walls = vec![
        WallSet::box_tank(DVec3::ZERO, tank, dx, 3, false, [false; 3], model).unwrap(),
        WallSet::from_triangles(&bv, &bt, dx, 3, model).unwrap(),
    ];
    let ext = DVec3::new(TANK[0] - COLUMN_X, TANK[1], COLUMN_DEPTH);
    let n: Vec<usize> = (0..3)
        .map(|a| ((ext[a] / dx).round() as usize).max(1))
        .collect();
    let cell = DVec3::new(
        ext.x / n[0] as f64,
        ext.y / n[1] as f64,
        ext.z / n[2] as f64,
    );
    let vol = cell.x * cell.y * cell.z;
    let mut fluid = Fluid::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let x = DVec3::new(COLUMN_X, 0.0, 0.0)
                    + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * cell;
                let rho = solver.hydrostatic_density(0, COLUMN_DEPTH - x.z);
                fluid.push(x, DVec3::ZERO, rho, rho * vol, 0);
            }
        }
    }
    let mut out = std::collections::HashSet::new();
    let mut prev: std::collections::HashMap<u64, (DVec3, DVec3)> = Default::default();
    let (mut removed, mut steps, mut guarded) = (0usize, 0usize, 0usize);
    while fluid.time < t_end {
        if steps.is_multiple_of(64) {
            let order = solver.locality_order(&fluid);
            fluid.permute(&order);
        }
        let r = solver
            .step_adaptive(&mut fluid, &mut walls, None, 1.0)
            .unwrap();
        steps += 1;
        removed += r.removed;
        guarded += r.guarded;
        for id in &r.removed_ids {
            if let Some((p, v)) = prev.get(id) {
                println!(
                    "REMOVED step {steps} t {:.4} id {id} last pos ({:.3},{:.3},{:.3}) vel ({:.2},{:.2},{:.2})",
                    fluid.time, p.x, p.y, p.z, v.x, v.y, v.z
                );
            }
        }
        for i in 0..fluid.len() {
            let p = fluid.position[i];
            let outside = p.cmplt(DVec3::ZERO).any() || p.cmpgt(tank).any();
            if outside && out.insert(fluid.id[i]) {
                let (pp, pv) = prev.get(&fluid.id[i]).copied().unwrap_or_default();
                println!(
                    "OUT step {steps} t {:.4} id {} pos ({:.4},{:.4},{:.4}) prev ({:.4},{:.4},{:.4}) prev vel ({:.2},{:.2},{:.2}) vel ({:.2},{:.2},{:.2})",
                    fluid.time,
                    fluid.id[i],
                    p.x,
                    p.y,
                    p.z,
                    pp.x,
                    pp.y,
                    pp.z,
                    pv.x,
                    pv.y,
                    pv.z,
                    fluid.velocity[i].x,
                    fluid.velocity[i].y,
                    fluid.velocity[i].z
                );
            }
        }
        prev.clear();
        for i in 0..fluid.len() {
            prev.insert(fluid.id[i], (fluid.position[i], fluid.velocity[i]));
        }
    }
    println!(
        "dx {dx}: {steps} steps to {t_end} s, {} particles ever outside the tank, {removed} removed, {guarded} guard stops",
        out.len()
    );
    (out.len(), removed)
}

#[test]
#[ignore = "about a minute: cargo test -p grit-sph --test spheric2_containment -- --ignored"]
fn closed_spheric2_tank_keeps_its_water_dx_0_06() {
    let (outside, removed) = run(0.06, 0.8);
    assert_eq!(outside, 0);
    assert_eq!(removed, 0);
}
