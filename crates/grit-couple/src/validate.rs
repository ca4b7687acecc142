//! `Scene::validate`: every problem of a scene at once, each with the path of the offending field
//! and a hint how to fix it, so a scene that cannot run is rejected before the first step.

use std::path::Path;

use glam::DVec3;

use crate::body_shape::BodyShape;
use crate::coupling::drag::DragLaw;
use crate::scene::{
    BlockContent, ContactChoice, DiameterDistribution, DiffusionChoice, EosChoice, Material,
    MeshSpec, Scene, SoundSpeed, TimeStepSpec, ViscosityChoice,
};

/// Smallest body size in fluid spacings the SPH wall treatment can resolve [-].
pub const MIN_BODY_SPACINGS: f64 = 4.0;

/// One thing wrong with a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneProblem {
    /// Path of the field, e.g. `bodies[0].mesh.file` or `grains.diameter.min`.
    pub path: String,
    /// What is wrong, with the value.
    pub message: String,
    /// How to fix it.
    pub hint: String,
}

impl std::fmt::Display for SceneProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} (hint: {})", self.path, self.message, self.hint)
    }
}

#[derive(Default)]
struct Problems(Vec<SceneProblem>);

impl Problems {
    fn push(
        &mut self,
        path: impl Into<String>,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) {
        self.0.push(SceneProblem {
            path: path.into(),
            message: message.into(),
            hint: hint.into(),
        });
    }

    /// Requires `value` finite and > 0.
    fn positive(&mut self, path: impl Into<String>, value: f64, what: &str) {
        if !(value.is_finite() && value > 0.0) {
            self.push(
                path,
                format!("{what} must be finite and > 0, got {value}"),
                format!("give a positive {what}"),
            );
        }
    }

    /// Requires `value` finite and >= 0.
    fn non_negative(&mut self, path: impl Into<String>, value: f64, what: &str) {
        if !(value.is_finite() && value >= 0.0) {
            self.push(
                path,
                format!("{what} must be finite and >= 0, got {value}"),
                format!("give a {what} >= 0"),
            );
        }
    }

    fn finite_vec(&mut self, path: impl Into<String>, v: DVec3) {
        if !v.is_finite() {
            self.push(
                path,
                format!("vector {v} is not finite"),
                "give three finite numbers",
            );
        }
    }

    fn nonzero_dir(&mut self, path: impl Into<String>, v: DVec3) {
        if !(v.is_finite() && v.length() > 0.0) {
            self.push(
                path,
                format!("direction {v} is zero or not finite"),
                "give a non-zero direction vector",
            );
        }
    }

    fn ordered_box(&mut self, path: &str, min: DVec3, max: DVec3) {
        self.finite_vec(format!("{path}.min"), min);
        self.finite_vec(format!("{path}.max"), max);
        if min.is_finite() && max.is_finite() && !min.cmplt(max).all() {
            self.push(
                format!("{path}.max"),
                format!("max {max} must exceed min {min} on every axis"),
                "swap the corners or give the box a non-zero size",
            );
        }
    }
}

impl Scene {
    /// Checks the scene; `base_dir` is the folder relative paths (STL files) start from.
    /// Returns every problem found, not just the first.
    pub fn validate(&self, base_dir: &Path) -> Result<(), Vec<SceneProblem>> {
        let mut p = Problems::default();
        if self.name.trim().is_empty() {
            p.push(
                "name",
                "the scene name is empty",
                "name the case, e.g. \"pelton\"",
            );
        }
        p.positive("end_time", self.end_time, "end time [s]");
        p.finite_vec("gravity", self.gravity);
        p.ordered_box("domain", self.domain.min, self.domain.max);
        self.check_materials(&mut p);
        self.check_fluid(&mut p);
        self.check_grains(&mut p);
        let shapes = self.check_bodies(&mut p, base_dir);
        self.check_emitters(&mut p, &shapes);
        self.check_output(&mut p);
        if p.0.is_empty() {
            // Stability and size checks need sane inputs.
            self.check_time_step(&mut p);
            self.check_limits(&mut p);
        }
        if p.0.is_empty() { Ok(()) } else { Err(p.0) }
    }

    fn check_materials(&self, p: &mut Problems) {
        if self.materials.is_empty() {
            p.push(
                "materials",
                "no materials",
                "declare the fluid, grain and wall materials",
            );
        }
        for (name, m) in &self.materials {
            let path = format!("materials[\"{name}\"]");
            p.positive(format!("{path}.density"), m.density(), "density [kg/m^3]");
            match m {
                Material::Fluid { viscosity, .. } => p.non_negative(
                    format!("{path}.viscosity"),
                    *viscosity,
                    "dynamic viscosity [Pa s]",
                ),
                Material::Solid {
                    youngs_modulus,
                    poisson,
                    flow_stress,
                    yield_stress,
                    hardness,
                    ..
                } => {
                    p.positive(
                        format!("{path}.youngs_modulus"),
                        *youngs_modulus,
                        "Young's modulus [Pa]",
                    );
                    if !(*poisson > -1.0 && *poisson < 0.5) {
                        p.push(
                            format!("{path}.poisson"),
                            format!("Poisson ratio must lie in (-1, 0.5), got {poisson}"),
                            "metals ~0.3, quartz ~0.17",
                        );
                    }
                    if let Some(s) = flow_stress {
                        p.positive(format!("{path}.flow_stress"), *s, "flow stress [Pa]");
                    }
                    if let Some(y) = yield_stress {
                        p.positive(format!("{path}.yield_stress"), *y, "yield stress [Pa]");
                    }
                    if let Some(h) = hardness {
                        p.positive(format!("{path}.hardness"), *h, "hardness [Pa]");
                    }
                }
            }
        }
    }

    /// Pushes a problem unless `name` is a material of the wanted kind.
    fn check_material_ref(&self, p: &mut Problems, path: &str, name: &str, want_fluid: bool) {
        let want = if want_fluid { "fluid" } else { "solid" };
        match self.materials.get(name) {
            None => {
                let known: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                p.push(
                    path,
                    format!("unknown material \"{name}\""),
                    format!("use one of {known:?} or add it to `materials`"),
                );
            }
            Some(m) if matches!(m, Material::Fluid { .. }) != want_fluid => p.push(
                path,
                format!(
                    "material \"{name}\" is a {}, a {want} is needed here",
                    m.kind_name()
                ),
                format!(
                    "declare \"{name}\" as {} or pick a {want} material",
                    if want_fluid { "Fluid(..)" } else { "Solid(..)" }
                ),
            ),
            Some(_) => {}
        }
    }

    fn check_fluid(&self, p: &mut Problems) {
        let Some(f) = &self.fluid else { return };
        self.check_material_ref(p, "fluid.material", &f.material, true);
        if f.kernel != crate::scene::KernelChoice::WendlandC2 {
            p.push(
                "fluid.kernel",
                format!("{:?} is not available in the SPH solver", f.kernel),
                "use WendlandC2 (grit-sph's kernel)",
            );
        }
        p.positive("fluid.spacing", f.spacing, "particle spacing [m]");
        if !(f.h_over_dx >= 1.0 && f.h_over_dx <= 3.0) {
            p.push(
                "fluid.h_over_dx",
                format!("h/dx = {} is outside [1, 3]", f.h_over_dx),
                "use 1.2-2.0 (1.3 is usual for Wendland C2)",
            );
        }
        if let EosChoice::Tait { gamma, .. } = f.eos
            && !(gamma >= 1.0 && gamma.is_finite())
        {
            p.push(
                "fluid.eos.gamma",
                format!("Tait exponent {gamma} must be >= 1"),
                "use 7 for water",
            );
        }
        match f.eos.sound_speed() {
            SoundSpeed::Auto { mach } => {
                if !(*mach > 0.0 && *mach <= 0.3) {
                    p.push(
                        "fluid.eos.sound_speed.mach",
                        format!("Mach {mach} outside (0, 0.3]"),
                        "weak compressibility needs Mach <= 0.1-0.3 (0.1 gives ~1 % density error)",
                    );
                } else if crate::derived::reference_speed(self) == 0.0 {
                    p.push("fluid.eos.sound_speed", "Auto sound speed needs a velocity scale, and the scene has none (no jet, no gravity, no moving body)", "give Value(c) in m/s");
                }
            }
            SoundSpeed::Value(c) => p.positive("fluid.eos.sound_speed", *c, "sound speed [m/s]"),
        }
        match f.viscosity {
            ViscosityChoice::Artificial { alpha } => {
                p.non_negative("fluid.viscosity.alpha", alpha, "artificial viscosity alpha")
            }
            ViscosityChoice::Laminar => {
                if let Some((_, mu)) = self.fluid_material()
                    && mu <= 0.0
                {
                    p.push(
                        "fluid.viscosity",
                        "Laminar viscosity with a material viscosity of 0",
                        "give the material's viscosity or choose None",
                    );
                }
            }
            ViscosityChoice::None => {}
        }
        if let DiffusionChoice::DeltaSph(d) = f.diffusion
            && !(0.0..=1.0).contains(&d)
        {
            p.push(
                "fluid.diffusion",
                format!("delta-SPH coefficient {d} outside [0, 1]"),
                "use 0.1",
            );
        }
        if let crate::scene::ShiftingChoice::Fickian {
            strength,
            surface_threshold,
            max_shift,
        } = f.shifting
        {
            if !(strength > 0.0 && strength <= 10.0) {
                p.push(
                    "fluid.shifting.strength",
                    format!("shifting coefficient A = {strength} outside (0, 10]"),
                    "use 4 (Sun et al. 2017)",
                );
            }
            if !(surface_threshold > 0.0 && surface_threshold <= 3.0) {
                p.push(
                    "fluid.shifting.surface_threshold",
                    format!("free-surface threshold on div r = {surface_threshold} outside (0, 3]"),
                    "use 2.75 (3 is the value inside a 3-D fluid)",
                );
            }
            if !(max_shift > 0.0 && max_shift <= 0.5) {
                p.push(
                    "fluid.shifting.max_shift",
                    format!("largest shift {max_shift} spacings per step outside (0, 0.5]"),
                    "use 0.1",
                );
            }
        }
        if let Some(floor) = f.pressure_floor
            && !(floor.is_finite() && floor <= 0.0)
        {
            p.push(
                "fluid.pressure_floor",
                format!("pressure floor {floor} Pa is not a finite value <= 0"),
                "use Some(0.0) for free jets and films, a negative value to allow some tension, or None",
            );
        }
        for (i, phase) in f.full_stress_phases.iter().enumerate() {
            if *phase != 0 {
                p.push(
                    format!("fluid.full_stress_phases[{i}]"),
                    format!("phase {phase} does not exist: the scene's fluid is phase 0"),
                    "list only phase 0, or leave the list empty",
                );
            }
        }
        if !f.full_stress_phases.is_empty() && f.viscosity != ViscosityChoice::Laminar {
            p.push(
                "fluid.full_stress_phases",
                format!(
                    "the full viscous stress uses the material's mu, but viscosity is {:?}",
                    f.viscosity
                ),
                "choose Laminar viscosity or leave full_stress_phases empty",
            );
        }
    }

    fn check_grains(&self, p: &mut Problems) {
        let Some(g) = &self.grains else { return };
        self.check_material_ref(p, "grains.material", &g.material, false);
        let path = "grains.diameter";
        match &g.diameter {
            DiameterDistribution::Constant(d) => p.positive(path, *d, "grain diameter [m]"),
            DiameterDistribution::Uniform { min, max } => {
                p.positive(format!("{path}.min"), *min, "smallest grain diameter [m]");
                if !(max >= min && max.is_finite()) {
                    p.push(
                        format!("{path}.max"),
                        format!("max {max} below min {min}"),
                        "give max >= min (both diameters in m)",
                    );
                }
            }
            DiameterDistribution::LogNormal {
                median,
                sigma,
                min,
                max,
            } => {
                p.positive(format!("{path}.median"), *median, "median diameter [m]");
                p.positive(format!("{path}.sigma"), *sigma, "log standard deviation");
                p.positive(format!("{path}.min"), *min, "smallest diameter [m]");
                if !(min <= median && median <= max) {
                    p.push(
                        format!("{path}.max"),
                        format!("need min {min} <= median {median} <= max {max}"),
                        "widen the truncation around the median",
                    );
                }
            }
            DiameterDistribution::Sieve { table } => {
                if table.len() < 2 {
                    p.push(
                        format!("{path}.table"),
                        format!("{} rows, at least 2 needed", table.len()),
                        "give (diameter, fraction passing) rows from 0 to 1",
                    );
                }
                for (i, w) in table.windows(2).enumerate() {
                    if !(w[1].0 > w[0].0) || !(w[1].1 >= w[0].1) {
                        p.push(
                            format!("{path}.table[{}]", i + 1),
                            format!("row {:?} does not increase from {:?}", w[1], w[0]),
                            "sort by diameter; fractions must not decrease",
                        );
                    }
                }
                if let (Some(first), Some(last)) = (table.first(), table.last()) {
                    if !(first.0 > 0.0) {
                        p.push(
                            format!("{path}.table[0]"),
                            format!("diameter {} must be > 0", first.0),
                            "diameters in metres",
                        );
                    }
                    if first.1 != 0.0 || last.1 != 1.0 {
                        p.push(format!("{path}.table"), format!("fractions run from {} to {}, must run from 0 to 1", first.1, last.1), "cumulative fraction passing, 0 at the smallest size and 1 at the largest");
                    }
                }
            }
        }
        let ContactChoice::Hertz {
            restitution,
            friction,
        } = g.contact;
        if !(0.0..=1.0).contains(&restitution) {
            p.push(
                "grains.contact.restitution",
                format!("restitution {restitution} outside [0, 1]"),
                "quartz on steel ~0.5-0.9",
            );
        }
        p.non_negative("grains.contact.friction", friction, "friction coefficient");
        if self.fluid.is_some() {
            if let Some(f) = &self.fluid
                && self.coupling.regime == crate::scene::RegimeChoice::Resolved
                && g.diameter.bounds().0 < f.spacing
            {
                p.push(
                    "coupling.regime",
                    format!(
                        "resolved coupling of grains of diameter {} m smaller than the fluid spacing {} m: no fluid particle spans them",
                        g.diameter.bounds().0,
                        f.spacing
                    ),
                    "use Auto (resolved from 3 spacings per diameter) or Unresolved, or refine fluid.spacing",
                );
            }
            p.non_negative(
                "coupling.added_mass_coefficient",
                self.coupling.added_mass_coefficient,
                "added-mass coefficient",
            );
            if let DragLaw::HaiderLevenspiel { sphericity } = self.coupling.drag
                && !(sphericity > 0.026 && sphericity <= 1.0)
            {
                p.push(
                    "coupling.drag.sphericity",
                    format!("sphericity {sphericity} outside (0.026, 1]"),
                    "1 for spheres, ~0.8 for angular sand",
                );
            }
        }
    }

    fn check_bodies(&self, p: &mut Problems, base_dir: &Path) -> Vec<Option<BodyShape>> {
        let mut shapes = Vec::with_capacity(self.bodies.len());
        for (i, b) in self.bodies.iter().enumerate() {
            let path = format!("bodies[{i}]");
            if self.bodies[..i].iter().any(|o| o.name == b.name) {
                p.push(
                    format!("{path}.name"),
                    format!("duplicate body name \"{}\"", b.name),
                    "names must be unique (they name output groups)",
                );
            }
            self.check_material_ref(p, &format!("{path}.material"), &b.material, false);
            let mut ok = true;
            match &b.mesh {
                MeshSpec::Stl { scale, .. } => {
                    if !(scale.is_finite() && *scale > 0.0) {
                        ok = false;
                        p.positive(
                            format!("{path}.mesh.scale"),
                            *scale,
                            "scale [m per file unit]",
                        );
                    }
                }
                MeshSpec::Box { min, max } | MeshSpec::Tank { min, max } => {
                    let before = p.0.len();
                    p.ordered_box(&format!("{path}.mesh"), *min, *max);
                    ok = p.0.len() == before;
                }
                MeshSpec::Cup(cup) => {
                    let problems = cup.problems();
                    ok = problems.is_empty();
                    for (field, value, allowed) in problems {
                        p.push(
                            format!("{path}.mesh.{field}"),
                            format!("{value} is out of range"),
                            allowed,
                        );
                    }
                }
                MeshSpec::Bucket { params, offset } => {
                    let before = p.0.len();
                    if let Err(e) = params.validate() {
                        p.push(
                            format!("{path}.mesh.params"),
                            e.to_string(),
                            "see grit-mesh's BucketParams ranges",
                        );
                    }
                    p.finite_vec(format!("{path}.mesh.offset"), *offset);
                    ok = p.0.len() == before;
                }
            }
            let shape = if ok {
                match BodyShape::from_spec(&b.mesh, base_dir) {
                    Ok(s) => Some(s),
                    Err(e) => {
                        p.push(
                            format!("{path}.mesh.file"),
                            e.to_string(),
                            "the path is relative to the scene file's folder",
                        );
                        None
                    }
                }
            } else {
                None
            };
            if let (Some(s), Some(f)) = (&shape, &self.fluid) {
                let (lo, hi) = s.bounds();
                let size = (hi - lo).max_element();
                if f.spacing > 0.0 && size < MIN_BODY_SPACINGS * f.spacing {
                    p.push(
                        format!("{path}.mesh"),
                        format!("body is {size:.3e} m across but the fluid spacing is {:.3e} m: fewer than {MIN_BODY_SPACINGS} particles span it", f.spacing),
                        "refine fluid.spacing or check the mesh scale (mm vs m)",
                    );
                }
            }
            if let Err(e) = grit_mesh::Body::new(&b.name, unit_cube(), b.motion.clone()) {
                p.push(
                    format!("{path}.motion"),
                    e.to_string(),
                    "fix the motion's parameters",
                );
            }
            let wall = self.materials.get(&b.material);
            for (k, w) in b.wear.iter().enumerate() {
                if let Err(e) = w.validate() {
                    p.push(
                        format!("{path}.wear[{k}]"),
                        e.to_string(),
                        "see grit-wear's parameter docs for the valid ranges",
                    );
                }
                if let Some(Material::Solid {
                    flow_stress,
                    yield_stress,
                    hardness,
                    ..
                }) = wall
                {
                    let (needs_flow, needs_yield, needs_hardness) = crate::scene::wear_needs(w);
                    for (needed, value, field) in [
                        (needs_flow, flow_stress, "flow_stress"),
                        (needs_yield, yield_stress, "yield_stress"),
                        (needs_hardness, hardness, "hardness"),
                    ] {
                        if needed && value.is_none() {
                            p.push(
                                format!("materials[\"{}\"].{field}", b.material),
                                format!(
                                    "{} wear on bodies[{i}] needs the wall's {field}",
                                    w.name()
                                ),
                                format!("add {field} [Pa] to the material"),
                            );
                        }
                    }
                }
            }
            if !b.wear.is_empty() && self.grains.is_none() {
                p.push(
                    format!("{path}.wear"),
                    "wear models without grains: nothing can wear the body",
                    "declare `grains` or drop the wear models",
                );
            }
            shapes.push(shape);
        }
        shapes
    }

    fn check_emitters(&self, p: &mut Problems, shapes: &[Option<BodyShape>]) {
        let dx = self.fluid.as_ref().map(|f| f.spacing);
        for (i, e) in self.emitters.iter().enumerate() {
            let path = format!("emitters[{i}]");
            match e {
                crate::scene::EmitterSpec::Jet(j) => {
                    if self.fluid.is_none() {
                        p.push(
                            &path,
                            "a jet emits fluid but the scene has no `fluid`",
                            "declare `fluid: Some(..)`",
                        );
                    }
                    p.finite_vec(format!("{path}.origin"), j.origin);
                    p.nonzero_dir(format!("{path}.direction"), j.direction);
                    p.positive(
                        format!("{path}.diameter"),
                        j.diameter,
                        "nozzle diameter [m]",
                    );
                    p.positive(format!("{path}.speed"), j.speed, "jet speed [m/s]");
                    p.non_negative(format!("{path}.start"), j.start, "start time [s]");
                    if !(j.stop > j.start) {
                        p.push(
                            format!("{path}.stop"),
                            format!("stop {} is not after start {}", j.stop, j.start),
                            "the jet must be open for a while",
                        );
                    }
                    if !(0.0..0.3).contains(&j.grain_volume_fraction) {
                        p.push(
                            format!("{path}.grain_volume_fraction"),
                            format!("{} outside [0, 0.3)", j.grain_volume_fraction),
                            "dilute slurries are 1e-3..1e-2 (the Pelton seed uses 0.0015)",
                        );
                    } else if j.grain_volume_fraction > 0.0 && self.grains.is_none() {
                        p.push(
                            format!("{path}.grain_volume_fraction"),
                            "grains requested but the scene has no `grains`",
                            "declare `grains: Some(..)` or set the fraction to 0",
                        );
                    }
                    if !(j.parcel_weight >= 1.0 && j.parcel_weight.is_finite()) {
                        p.push(
                            format!("{path}.parcel_weight"),
                            format!("parcel weight {} < 1", j.parcel_weight),
                            "one simulated grain stands for w >= 1 real grains",
                        );
                    }
                    if let Some(dx) = dx
                        && dx > 0.0
                        && j.diameter > 0.0
                        && j.diameter < 2.0 * dx
                    {
                        p.push(
                            format!("{path}.diameter"),
                            format!(
                                "nozzle diameter {:.3e} m is under two fluid spacings ({dx:.3e} m)",
                                j.diameter
                            ),
                            "refine fluid.spacing to at least 4-10 particles across the jet",
                        );
                    }
                    if j.origin.is_finite() && !self.domain.contains(j.origin) {
                        p.push(
                            format!("{path}.origin"),
                            format!("nozzle {} is outside the domain", j.origin),
                            "move the nozzle or enlarge `domain`",
                        );
                    }
                    for (b, shape) in shapes.iter().enumerate() {
                        if let Some(shape) = shape
                            && shape.contains(j.origin) == Some(true)
                        {
                            p.push(
                                format!("{path}.origin"),
                                format!(
                                    "nozzle {} is inside body \"{}\"",
                                    j.origin, self.bodies[b].name
                                ),
                                "start the jet in free space in front of the wall",
                            );
                        }
                    }
                }
                crate::scene::EmitterSpec::Block(bl) => {
                    p.ordered_box(&path, bl.min, bl.max);
                    p.finite_vec(format!("{path}.velocity"), bl.velocity);
                    if bl.min.is_finite()
                        && bl.max.is_finite()
                        && !(self.domain.contains(bl.min) && self.domain.contains(bl.max))
                    {
                        p.push(&path, "block reaches outside the domain", "its particles would be removed at once: shrink the block or enlarge `domain`");
                    }
                    let (pitch, phase) = match bl.content {
                        BlockContent::Fluid => (dx, "fluid"),
                        BlockContent::Grains => (
                            self.grains
                                .as_ref()
                                .map(|g| crate::derived::GRAIN_BLOCK_PITCH * g.diameter.bounds().1),
                            "grains",
                        ),
                    };
                    match pitch {
                        None => p.push(format!("{path}.content"), format!("a {phase} block but the scene declares no {phase}"), format!("declare `{phase}: Some(..)`")),
                        Some(pitch) if (bl.max - bl.min).min_element() < pitch => p.push(&path, format!("block thinner than one lattice pitch ({pitch:.3e} m): it holds no particles"), "enlarge the block or refine the spacing"),
                        Some(_) => {}
                    }
                }
            }
        }
    }

    fn check_output(&self, p: &mut Problems) {
        p.positive("output.every", self.output.every, "snapshot interval [s]");
        if self.output.file.trim().is_empty() {
            p.push(
                "output.file",
                "empty output file name",
                "e.g. \"pelton.h5\"",
            );
        }
    }

    fn check_time_step(&self, p: &mut Problems) {
        match self.time_step {
            TimeStepSpec::Adaptive { cfl } => {
                if !(cfl > 0.0 && cfl <= 0.4) {
                    p.push(
                        "time_step.cfl",
                        format!("CFL number {cfl} outside (0, 0.4]"),
                        "use 0.2-0.3",
                    );
                }
            }
            TimeStepSpec::Fixed(dt) => {
                if !(dt > 0.0 && dt.is_finite()) {
                    p.push(
                        "time_step",
                        format!("fixed step {dt} must be > 0"),
                        "give dt in s or use Adaptive",
                    );
                } else if let Some(limit) = self.derived().smallest_limit()
                    && dt > limit.dt
                {
                    p.push(
                        "time_step",
                        format!(
                            "fixed step {dt:.3e} s exceeds the {:?} limit {:.3e} s",
                            limit.kind, limit.dt
                        ),
                        format!("use at most {:.3e} s or Adaptive", limit.dt),
                    );
                }
            }
        }
    }

    fn check_limits(&self, p: &mut Problems) {
        let d = self.derived();
        if d.peak_particles > self.limits.max_particles {
            p.push(
                "limits.max_particles",
                format!(
                    "up to {} particles (fluid {} + {}, grains {} + {}) exceed the limit {}",
                    d.peak_particles,
                    d.fluid_initial,
                    d.fluid_emitted,
                    d.grains_initial,
                    d.grains_emitted,
                    self.limits.max_particles
                ),
                "coarsen the spacing, raise parcel weights, shorten the run or raise the limit",
            );
        }
        if d.memory_bytes > self.limits.max_memory_bytes {
            p.push(
                "limits.max_memory_bytes",
                format!(
                    "memory estimate {:.2} GiB exceeds the limit {:.2} GiB",
                    d.memory_bytes as f64 / (1u64 << 30) as f64,
                    self.limits.max_memory_bytes as f64 / (1u64 << 30) as f64
                ),
                "coarsen the spacing or raise the limit",
            );
        }
    }
}

/// A closed unit cube, to let grit-mesh check a motion's parameters on their own.
fn unit_cube() -> grit_mesh::SurfaceMesh {
    let tris = crate::body_shape::box_triangles(DVec3::ZERO, DVec3::ONE);
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut triangles = Vec::new();
    for t in &tris {
        let mut idx = [0u32; 3];
        for (k, p) in t.iter().enumerate() {
            idx[k] = match vertices.iter().position(|v| v == p) {
                Some(i) => i as u32,
                None => {
                    vertices.push(*p);
                    (vertices.len() - 1) as u32
                }
            };
        }
        triangles.push(idx);
    }
    grit_mesh::SurfaceMesh::from_triangles(vertices, triangles)
        .expect("a unit cube is a valid mesh")
}
