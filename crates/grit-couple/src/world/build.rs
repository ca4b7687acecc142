//! `World::from_scene`: builds only what the scene declares.

use std::path::Path;

use glam::DVec3;
use grit_dem::{ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains, Tangential};
use grit_mesh::{Body, SurfaceMesh};
use grit_sph::{
    DensityDiffusion, Eos, Fluid, FluidPhase, SphSettings, SphSolver, Viscosity, WallModel, WallSet,
};
use grit_wear::{TargetMaterial, WearLedger};

use super::{BodyState, DemPart, SphPart, World, WorldError};
use crate::body_shape::box_triangles;
use crate::coupling::fluid_forces::ForceModel;
use crate::emit::block::{PressureDensity, fill_fluid, fill_grains};
use crate::emit::jet::{JetEmitter, JetGrains};
use crate::emit::mass_ledger::MassLedger;
use crate::emit::particles::{FluidParticles, GrainParticles};
use crate::rng::splitmix64;
use crate::scene::{
    BlockContent, DiffusionChoice, EosChoice, Material, MeshSpec, Scene, ViscosityChoice,
};

/// Welds a triangle soup into indexed vertices (exact coordinate matches).
pub(crate) fn weld(tris: &[[DVec3; 3]]) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut triangles = Vec::with_capacity(tris.len());
    for t in tris {
        let mut ids = [0u32; 3];
        for (k, p) in t.iter().enumerate() {
            let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            ids[k] = *index.entry(key).or_insert_with(|| {
                vertices.push(*p);
                (vertices.len() - 1) as u32
            });
        }
        triangles.push(ids);
    }
    (vertices, triangles)
}

fn mesh_of(spec: &MeshSpec, base_dir: &Path, name: &str) -> Result<SurfaceMesh, WorldError> {
    let err = |e: grit_mesh::MeshError| WorldError::Mesh {
        body: name.to_string(),
        message: e.to_string(),
    };
    match spec {
        MeshSpec::Box { min, max } => {
            let (v, t) = weld(&box_triangles(*min, *max));
            SurfaceMesh::from_triangles(v, t).map_err(err)
        }
        MeshSpec::Cup(cup) => {
            let (v, t) = weld(&cup.triangles());
            SurfaceMesh::from_triangles(v, t).map_err(err)
        }
        MeshSpec::Tank { min, max } => {
            let (v, t) = weld(&crate::body_shape::tank_triangles(*min, *max));
            SurfaceMesh::from_triangles(v, t).map_err(err)
        }
        MeshSpec::Stl { file, scale } => SurfaceMesh::from_stl_file(&base_dir.join(file), *scale)
            .map(|(m, _)| m)
            .map_err(err),
        MeshSpec::Bucket { params, offset } => {
            let m = grit_mesh::bucket::pelton_bucket(params).map_err(err)?;
            let v = m.vertices().iter().map(|p| *p + *offset).collect();
            SurfaceMesh::from_triangles(v, m.triangles().to_vec()).map_err(err)
        }
    }
}

/// Wall strengths for grit-wear: a missing flow or yield stress is taken from the other, and a
/// missing hardness from Tabor's H = 3 Y (and the reverse); validation has made sure every model
/// finds the strengths it reads, so a fallback is only used by models that ignore it.
fn target_of(m: &Material) -> Option<TargetMaterial> {
    match m {
        Material::Solid {
            density,
            youngs_modulus,
            poisson,
            flow_stress,
            yield_stress,
            hardness,
        } => {
            let flow = flow_stress.or(*yield_stress).or(hardness.map(|h| h / 3.0));
            let yield_ = yield_stress.or(flow);
            let hard = hardness.or(flow.map(|f| 3.0 * f));
            // With no strength at all only strength-free models (Tabakoff, DNV) are present.
            let fallback = youngs_modulus * 1e-3;
            Some(TargetMaterial {
                density: *density,
                youngs_modulus: *youngs_modulus,
                poisson: *poisson,
                yield_stress: yield_.unwrap_or(fallback),
                flow_stress: flow.unwrap_or(fallback),
                hardness: hard.unwrap_or(3.0 * fallback),
            })
        }
        Material::Fluid { .. } => None,
    }
}

/// Removes the fluid particles a block fill put inside resolved grains (centre closer than the
/// grain radius to the grain centre), so the fluid occupies the grain's volume exactly once;
/// they are booked as removed in the fluid ledger, which therefore still balances.
fn carve_resolved_grains(
    scene: &Scene,
    fluid: &mut FluidParticles,
    grains: &GrainParticles,
    ledger: &mut MassLedger,
) {
    let Some(f) = &scene.fluid else { return };
    let (dx, h) = (f.spacing, f.smoothing_length());
    let resolved: Vec<usize> = (0..grains.len())
        .filter(|&i| {
            crate::coupling::regime::is_resolved(
                scene.coupling.regime,
                2.0 * grains.radius[i],
                dx,
                h,
            )
        })
        .collect();
    if resolved.is_empty() || fluid.is_empty() {
        return;
    }
    let keep: Vec<bool> = fluid
        .position
        .iter()
        .map(|p| {
            resolved
                .iter()
                .all(|&i| p.distance(grains.position[i]) >= grains.radius[i])
        })
        .collect();
    let (count, quanta) = keep
        .iter()
        .zip(&fluid.mass)
        .filter(|(k, _)| !**k)
        .fold((0u64, 0i128), |(n, q), (_, m)| {
            (n + 1, q + crate::emit::mass_ledger::quanta(*m))
        });
    if count > 0 {
        fluid.retain(&keep);
        ledger.remove_many(count, quanta);
    }
}

impl World {
    /// Validates `scene` (paths relative to `base_dir`) and builds the fluid, grains, bodies,
    /// ledgers and emitters it declares, with the blocks filled at t = 0.
    pub fn from_scene(scene: &Scene, base_dir: &Path) -> Result<World, WorldError> {
        scene.validate(base_dir).map_err(WorldError::Invalid)?;
        let derived = scene.derived();
        let mut bodies = Vec::with_capacity(scene.bodies.len());
        for b in &scene.bodies {
            let mesh = mesh_of(&b.mesh, base_dir, &b.name)?;
            let n_tri = mesh.triangle_count();
            let areas = mesh.areas().to_vec();
            let body =
                Body::new(&b.name, mesh, b.motion.clone()).map_err(|e| WorldError::Mesh {
                    body: b.name.clone(),
                    message: e.to_string(),
                })?;
            let ledger = if b.wear.is_empty() {
                None
            } else {
                let target = scene.materials.get(&b.material).and_then(target_of);
                let target = target.ok_or_else(|| WorldError::Wear {
                    body: b.name.clone(),
                    message: "wall material is not a solid".into(),
                })?;
                Some(WearLedger::new(areas, target, b.wear.clone()).map_err(|e| {
                    WorldError::Wear {
                        body: b.name.clone(),
                        message: e.to_string(),
                    }
                })?)
            };
            bodies.push(BodyState {
                name: b.name.clone(),
                body,
                ledger,
                fluid_force: DVec3::ZERO,
                triangle_fluid_force: vec![DVec3::ZERO; n_tri],
                grain_force: DVec3::ZERO,
                grain_torque: DVec3::ZERO,
                impacts: 0,
                sliding_records: 0,
            });
        }

        let mut fluid_ledger = MassLedger::default();
        let mut grain_ledger = MassLedger::default();
        let mut new_fluid = FluidParticles::default();
        let mut new_grains = GrainParticles::default();

        let sph = match (&scene.fluid, scene.fluid_material()) {
            (Some(f), Some((rho0, mu))) => {
                let c = derived.sound_speed.unwrap_or(f64::NAN);
                let gamma = match f.eos {
                    EosChoice::Tait { gamma, .. } => gamma,
                    // Tait with gamma = 1 is the linear law p = c^2 (rho - rho_0).
                    EosChoice::Linear { .. } => 1.0,
                };
                let viscosity = match f.viscosity {
                    ViscosityChoice::None => Viscosity {
                        dynamic: 0.0,
                        artificial_alpha: 0.0,
                    },
                    ViscosityChoice::Artificial { alpha } => Viscosity {
                        dynamic: 0.0,
                        artificial_alpha: alpha,
                    },
                    ViscosityChoice::Laminar => Viscosity {
                        dynamic: mu,
                        artificial_alpha: 0.0,
                    },
                };
                let phase = FluidPhase {
                    rest_density: rho0,
                    eos: Eos::Tait {
                        gamma,
                        sound_speed: grit_sph::SoundSpeed::Given(c),
                    },
                    viscosity,
                    pressure_floor: f.pressure_floor,
                };
                let domain = grit_sph::Domain {
                    min: scene.domain.min,
                    max: scene.domain.max,
                    periodic: [false; 3],
                };
                let mut settings = SphSettings::new(f.spacing, phase, domain);
                settings.h_over_dx = f.h_over_dx;
                settings.gravity = scene.gravity;
                settings.diffusion = match f.diffusion {
                    DiffusionChoice::None => DensityDiffusion::None,
                    DiffusionChoice::DeltaSph(delta) => DensityDiffusion::Fourtakas { delta },
                };
                settings.thin_wall_occlusion = f.thin_wall_occlusion;
                settings.shifting = f.shifting.to_sph();
                settings.full_stress_phases = f.full_stress_phases.clone();
                if let crate::scene::TimeStepSpec::Adaptive { cfl } = scene.time_step {
                    settings.cfl = cfl;
                }
                let solver =
                    SphSolver::new(settings).map_err(|e| WorldError::Sph(e.to_string()))?;
                let model = WallModel::Adami {
                    slip: match f.wall_slip {
                        crate::scene::WallSlip::NoSlip => grit_sph::Slip::NoSlip,
                        crate::scene::WallSlip::FreeSlip => grit_sph::Slip::FreeSlip,
                    },
                };
                let layers = WallSet::layers_for(model, f.spacing, solver.support_radius());
                let mut walls = Vec::with_capacity(bodies.len());
                for b in &bodies {
                    let m = &b.body.mesh;
                    let w = WallSet::from_triangles(
                        m.vertices(),
                        m.triangles(),
                        f.spacing,
                        layers,
                        model,
                    )
                    .map_err(|e| WorldError::Sph(format!("walls of \"{}\": {e}", b.name)))?;
                    walls.push(w);
                }
                let eos = PressureDensity::Tait { rho0, gamma, c };
                for (_, block) in scene.blocks() {
                    if block.content == BlockContent::Fluid {
                        fill_fluid(
                            block,
                            f.spacing,
                            &eos,
                            scene.gravity,
                            &mut new_fluid,
                            &mut fluid_ledger,
                        );
                    }
                }
                Some(SphPart {
                    solver,
                    fluid: Fluid::new(),
                    walls,
                    viscosity: mu,
                    rest_density: rho0,
                })
            }
            _ => None,
        };

        let dem = match (&scene.grains, scene.grain_material()) {
            (
                Some(g),
                Some(Material::Solid {
                    density,
                    youngs_modulus,
                    poisson,
                    ..
                }),
            ) => {
                let mut materials = vec![DemMaterial::elastic(*density, *youngs_modulus, *poisson)];
                let mut wall_material = Vec::with_capacity(bodies.len());
                for b in &scene.bodies {
                    if let Some(Material::Solid {
                        density,
                        youngs_modulus,
                        poisson,
                        ..
                    }) = scene.materials.get(&b.material)
                    {
                        wall_material.push(materials.len() as u16);
                        materials.push(DemMaterial::elastic(*density, *youngs_modulus, *poisson));
                    }
                }
                let crate::scene::ContactChoice::Hertz {
                    restitution,
                    friction,
                } = g.contact;
                let config = DemConfig {
                    contact: ContactModel {
                        damping: Damping::Viscoelastic { restitution },
                        tangential: (friction > 0.0).then_some(Tangential { friction }),
                        ..Default::default()
                    },
                    gravity: scene.gravity,
                    rotation: g.rotation,
                    ..Default::default()
                };
                let solver = DemSolver::new(config, materials)
                    .map_err(|e| WorldError::Dem(e.to_string()))?;
                for (i, block) in scene.blocks() {
                    if block.content == BlockContent::Grains {
                        fill_grains(
                            block,
                            &g.diameter,
                            *density,
                            splitmix64(scene.seed ^ i as u64),
                            &mut new_grains,
                            &mut grain_ledger,
                        );
                    }
                }
                Some(DemPart {
                    solver,
                    grains: if g.rotation {
                        Grains::with_rotation()
                    } else {
                        Grains::new()
                    },
                    weight: Vec::new(),
                    density: *density,
                    wall_material,
                })
            }
            _ => None,
        };

        let mut jets = Vec::new();
        if let Some(s) = &sph {
            let dx = scene.fluid.as_ref().map_or(f64::NAN, |f| f.spacing);
            for (i, j) in scene.jets() {
                let grains = match (&scene.grains, &dem) {
                    (Some(g), Some(d)) => Some(JetGrains {
                        diameter: g.diameter.clone(),
                        density: d.density,
                        volume_fraction: j.grain_volume_fraction,
                        parcel_weight: j.parcel_weight,
                    }),
                    _ => None,
                };
                let seed = splitmix64(scene.seed ^ (i as u64).wrapping_mul(0x9E37_79B9));
                let jet = JetEmitter::new(j, dx, s.rest_density, grains, seed).map_err(|e| {
                    WorldError::Emitter {
                        index: i,
                        message: e.to_string(),
                    }
                })?;
                jets.push(jet);
            }
        }

        let force_model = ForceModel {
            drag: scene.coupling.drag,
            added_mass_coefficient: scene.coupling.added_mass_coefficient,
            pressure_gradient: scene.coupling.pressure_gradient,
        };
        let mut world = World {
            scene: scene.clone(),
            time: 0.0,
            steps: 0,
            derived,
            sph,
            dem,
            bodies,
            jets,
            fluid_ledger,
            grain_ledger,
            force_model,
            impacts: Vec::new(),
            wet_onsets: Default::default(),
            wet_rebounds: Vec::new(),
            grain_fluid_force: Vec::new(),
        };
        carve_resolved_grains(scene, &mut new_fluid, &new_grains, &mut world.fluid_ledger);
        world.absorb(new_fluid, new_grains)?;
        Ok(world)
    }
}
