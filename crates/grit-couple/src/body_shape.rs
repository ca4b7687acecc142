//! Just enough geometry of a body to validate a scene before grit-mesh builds it: its bounds and
//! whether a point lies inside it (closed meshes, by ray-crossing parity).

use std::path::Path;

use glam::DVec3;

use crate::scene::MeshSpec;

/// Geometry of one body for the scene checks.
#[derive(Debug, Clone, PartialEq)]
pub enum BodyShape {
    /// An axis-aligned box [m].
    Box {
        /// Lower corner [m].
        min: DVec3,
        /// Upper corner [m].
        max: DVec3,
    },
    /// A closed triangle soup [m].
    Triangles(Vec<[DVec3; 3]>),
    /// Only conservative bounds are known (procedural bucket before grit-mesh builds it).
    Bounds {
        /// Lower corner [m].
        min: DVec3,
        /// Upper corner [m].
        max: DVec3,
    },
}

/// Why a body's shape could not be read.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeError {
    /// The STL file could not be opened: check the path (relative to the scene's folder).
    Open {
        /// The path tried.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The STL file could not be parsed: re-export it as binary or ASCII STL.
    Parse {
        /// The path tried.
        path: String,
        /// The parser's message.
        message: String,
    },
    /// The bucket parameters are out of range: the message names the parameter.
    Bucket {
        /// grit-mesh's message.
        message: String,
    },
    /// The STL file has no triangles: export the body, not an empty selection.
    Empty {
        /// The path tried.
        path: String,
    },
}

impl std::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShapeError::Open { path, message } => write!(f, "cannot open {path}: {message}"),
            ShapeError::Parse { path, message } => write!(f, "cannot read STL {path}: {message}"),
            ShapeError::Bucket { message } => write!(f, "bucket: {message}"),
            ShapeError::Empty { path } => write!(f, "STL {path} has no triangles"),
        }
    }
}

impl BodyShape {
    /// Builds the shape of a mesh spec; STL paths are relative to `base_dir`.
    pub fn from_spec(spec: &MeshSpec, base_dir: &Path) -> Result<BodyShape, ShapeError> {
        match spec {
            MeshSpec::Box { min, max } => Ok(BodyShape::Box {
                min: *min,
                max: *max,
            }),
            MeshSpec::Cup(cup) => Ok(BodyShape::Bounds {
                min: cup.bounds().0,
                max: cup.bounds().1,
            }),
            MeshSpec::Tank { min, max } => Ok(BodyShape::Bounds {
                min: *min,
                max: *max,
            }),
            MeshSpec::Bucket { params, offset } => {
                let mesh =
                    grit_mesh::bucket::pelton_bucket(params).map_err(|e| ShapeError::Bucket {
                        message: e.to_string(),
                    })?;
                Ok(BodyShape::Triangles(
                    (0..mesh.triangle_count() as u32)
                        .map(|t| mesh.triangle_corners(t).map(|p| p + *offset))
                        .collect(),
                ))
            }
            MeshSpec::Stl { file, scale } => {
                let path = base_dir.join(file);
                let shown = path.display().to_string();
                let mut f = std::fs::File::open(&path).map_err(|e| ShapeError::Open {
                    path: shown.clone(),
                    message: e.to_string(),
                })?;
                let mesh = stl_io::read_stl(&mut f).map_err(|e| ShapeError::Parse {
                    path: shown.clone(),
                    message: e.to_string(),
                })?;
                if mesh.faces.is_empty() {
                    return Err(ShapeError::Empty { path: shown });
                }
                let vertex = |i: usize| {
                    let v = mesh.vertices[i].0;
                    DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64) * *scale
                };
                Ok(BodyShape::Triangles(
                    mesh.faces
                        .iter()
                        .map(|t| {
                            [
                                vertex(t.vertices[0]),
                                vertex(t.vertices[1]),
                                vertex(t.vertices[2]),
                            ]
                        })
                        .collect(),
                ))
            }
        }
    }

    /// Axis-aligned bounds [m].
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match self {
            BodyShape::Box { min, max } | BodyShape::Bounds { min, max } => (*min, *max),
            BodyShape::Triangles(tris) => tris.iter().flatten().fold(
                (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
                |(lo, hi), p| (lo.min(*p), hi.max(*p)),
            ),
        }
    }

    /// Whether `p` [m] is inside the body; `None` when only bounds are known.
    pub fn contains(&self, p: DVec3) -> Option<bool> {
        match self {
            BodyShape::Box { min, max } => Some(p.cmpgt(*min).all() && p.cmplt(*max).all()),
            BodyShape::Bounds { .. } => None,
            BodyShape::Triangles(tris) => {
                // Parity of crossings along a direction unlikely to graze edges.
                let dir = DVec3::new(0.577_215_7, 0.331_2, 0.751_988_7).normalize();
                let crossings = tris.iter().filter(|t| ray_hits(p, dir, t)).count();
                Some(crossings % 2 == 1)
            }
        }
    }
}

/// Moller-Trumbore ray-triangle test for t > 0.
fn ray_hits(origin: DVec3, dir: DVec3, t: &[DVec3; 3]) -> bool {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return false;
    }
    let s = origin - t[0];
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    e2.dot(q) / det > 0.0
}

/// The 12 triangles of an axis-aligned box (outward normals), for tests and simple bodies.
pub fn box_triangles(min: DVec3, max: DVec3) -> Vec<[DVec3; 3]> {
    let c = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { min.x } else { max.x },
            if i & 2 == 0 { min.y } else { max.y },
            if i & 4 == 0 { min.z } else { max.z },
        )
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    quads
        .iter()
        .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
        .collect()
}

/// The 10 triangles of an open-top tank (floor and side walls of the box, no face at z = max),
/// wound so the normals point into the box.
pub fn tank_triangles(min: DVec3, max: DVec3) -> Vec<[DVec3; 3]> {
    box_triangles(min, max)
        .into_iter()
        .filter(|t| !(t[0].z == max.z && t[1].z == max.z && t[2].z == max.z))
        .map(|t| [t[0], t[2], t[1]])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tank_normals_point_inwards() {
        let (lo, hi) = (DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0));
        let tris = tank_triangles(lo, hi);
        assert_eq!(tris.len(), 10);
        let centre = 0.5 * (lo + hi);
        for t in &tris {
            let n = (t[1] - t[0]).cross(t[2] - t[0]);
            let c = (t[0] + t[1] + t[2]) / 3.0;
            assert!(n.dot(centre - c) > 0.0);
        }
    }

    #[test]
    fn triangle_box_inside_outside() {
        let (lo, hi) = (DVec3::new(-1.0, -2.0, -0.5), DVec3::new(1.0, 2.0, 0.5));
        let tri = BodyShape::Triangles(box_triangles(lo, hi));
        let bx = BodyShape::Box { min: lo, max: hi };
        assert_eq!(tri.bounds(), (lo, hi));
        for p in [
            DVec3::ZERO,
            DVec3::new(0.9, 1.9, 0.4),
            DVec3::new(1.1, 0.0, 0.0),
            DVec3::new(0.0, 0.0, -0.6),
            DVec3::new(-5.0, 3.0, 2.0),
        ] {
            assert_eq!(tri.contains(p), bx.contains(p), "{p}");
        }
        assert_eq!(tri.contains(DVec3::ZERO), Some(true));
        assert_eq!(tri.contains(DVec3::new(1.1, 0.0, 0.0)), Some(false));
    }
}
