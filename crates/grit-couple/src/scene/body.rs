//! Boundary bodies of a scene: mesh source, material, motion and the wear models their ledgers
//! carry.

use glam::DVec3;
use grit_mesh::Motion;
use grit_mesh::bucket::BucketParams;
use serde::{Deserialize, Serialize};

/// One wall or rigid body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Unique name (used for output groups).
    pub name: String,
    /// Where the triangles come from.
    pub mesh: MeshSpec,
    /// Name of a `Solid` entry of `materials`.
    pub material: String,
    /// How the body moves (grit-mesh's serde enum; `Free(density: ..)` is integrated from the
    /// fluid and grain forces).
    #[serde(default = "fixed")]
    pub motion: Motion,
    /// Erosion models (grit-wear's serde enum, e.g. `Finnie((k: 2.0, psi: 2.0))`), all fed by the
    /// same impacts; empty = no wear. The wall material supplies flow stress, yield stress and
    /// hardness.
    #[serde(default)]
    pub wear: Vec<grit_wear::WearModel>,
}

/// The surface mesh of a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MeshSpec {
    /// A closed STL file, path relative to the scene file's folder, vertex coordinates multiplied
    /// by `scale` [m per file unit] (1e-3 for a file in mm).
    Stl {
        /// Path relative to the scene's folder.
        file: String,
        /// Metres per file unit.
        scale: f64,
    },
    /// The procedural Pelton bucket of grit-mesh (body frame: jet along +x, cups open towards
    /// -x, splitter in z = 0, cut-out at +y), translated by `offset`.
    Bucket {
        /// Bucket proportions (sized by the jet diameter).
        params: BucketParams,
        /// Translation of the bucket's body frame [m].
        #[serde(default)]
        offset: DVec3,
    },
    /// An open-top tank [m]: floor and four side walls of the box, normals pointing inwards (the
    /// fluid lives inside). "Top" is +z.
    Tank {
        /// Lower corner [m].
        min: DVec3,
        /// Upper corner [m].
        max: DVec3,
    },
    /// A conical cup opening towards +z (floor disc + conical wall, see
    /// [`crate::cone_cup`]): turns a jet travelling along -z by 90 deg + `wall_angle`.
    Cup(crate::cone_cup::ConeCup),
    /// An axis-aligned box [m] (a plate is a thin box).
    Box {
        /// Lower corner [m].
        min: DVec3,
        /// Upper corner [m].
        max: DVec3,
    },
}

/// Largest wall speed [m/s] of a motion over a body whose points lie within `reach` [m] of a
/// rotation axis (for the sound-speed and time-step estimates).
pub fn motion_max_speed(motion: &Motion, reach: f64) -> f64 {
    match motion {
        Motion::Fixed | Motion::Free { .. } => 0.0,
        Motion::ConstantVelocity { velocity } => velocity.length(),
        Motion::Rotating {
            angular_velocity, ..
        } => angular_velocity.abs() * reach,
        Motion::Tabulated {
            times, positions, ..
        } => times
            .windows(2)
            .zip(positions.windows(2))
            .map(|(t, p)| (p[1] - p[0]).length() / (t[1] - t[0]))
            .fold(0.0, f64::max),
    }
}

fn fixed() -> Motion {
    Motion::Fixed
}

/// Which optional wall strengths a wear model reads: (flow stress, yield stress, hardness).
pub fn wear_needs(model: &grit_wear::WearModel) -> (bool, bool, bool) {
    use grit_wear::WearModel as W;
    match model {
        W::Finnie(_) => (true, false, false),
        W::Bitter(_) => (true, true, false),
        W::Oka(_) | W::Archard(_) => (false, false, true),
        W::Tabakoff(_) | W::Dnv(_) => (false, false, false),
    }
}
