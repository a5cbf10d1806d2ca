//! Triangle meshes from OBJ and STL files, with the volume integrals the
//! planner needs (volume, volume centroid) and the largest radius about it.

use std::path::Path;

use nalgebra::{Point3, Vector3};

use crate::error::GraspError;

/// A triangle mesh: vertices, triangles (indices into `vertices`, wound
/// counter-clockwise seen from outside once [`Mesh::orient_outward`] ran) and
/// groups (ranges of triangles, one per OBJ object or group).
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[usize; 3]>,
    /// Triangle ranges of the file's groups (one group for STL).
    pub groups: Vec<std::ops::Range<usize>>,
}

impl Mesh {
    /// Reads an OBJ or STL file (chosen by extension), multiplying every
    /// coordinate by `scale`.
    pub fn load(path: impl AsRef<Path>, scale: f64) -> Result<Mesh, GraspError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        if !(scale.is_finite() && scale > 0.0) {
            return Err(GraspError::input(
                "scale",
                format!("must be a positive number, got {scale}"),
            ));
        }
        // a missing file is named as missing, whatever its extension
        std::fs::metadata(path).map_err(|source| GraspError::Io {
            path: name.clone(),
            source,
        })?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        let mut mesh = match ext.as_deref() {
            Some("obj") => {
                let text = std::fs::read_to_string(path).map_err(|source| GraspError::Io {
                    path: name.clone(),
                    source,
                })?;
                Mesh::from_obj(&text, &name)?
            }
            Some("stl") => {
                let mut file = std::fs::File::open(path).map_err(|source| GraspError::Io {
                    path: name.clone(),
                    source,
                })?;
                let stl = stl_io::read_stl(&mut file).map_err(|e| GraspError::Mesh {
                    path: name.clone(),
                    message: format!("not a readable STL file: {e}"),
                })?;
                let vertices = stl
                    .vertices
                    .iter()
                    .map(|v| Point3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                    .collect();
                let triangles: Vec<[usize; 3]> = stl.faces.iter().map(|f| f.vertices).collect();
                let n = triangles.len();
                Mesh {
                    vertices,
                    triangles,
                    groups: std::iter::once(0..n).collect(),
                }
            }
            _ => {
                return Err(GraspError::Mesh {
                    path: name,
                    message: "unknown mesh format (expected .obj or .stl)".to_string(),
                })
            }
        };
        mesh.check(&name)?;
        for v in &mut mesh.vertices {
            *v *= scale;
        }
        mesh.orient_outward();
        Ok(mesh)
    }

    /// Parses OBJ text (`v` and `f` lines; `o` and `g` start groups; faces with
    /// more than three corners are fanned into triangles). `name` is used in errors.
    pub fn from_obj(text: &str, name: &str) -> Result<Mesh, GraspError> {
        let mut reader = std::io::BufReader::new(text.as_bytes());
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: false,
            ..Default::default()
        };
        let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| {
            Ok((Vec::new(), Default::default()))
        })
        .map_err(|e| GraspError::Mesh {
            path: name.to_string(),
            message: format!("not a readable OBJ file: {e}"),
        })?;
        let mut mesh = Mesh::default();
        for model in &models {
            let m = &model.mesh;
            let base = mesh.vertices.len();
            mesh.vertices.extend(
                m.positions
                    .chunks_exact(3)
                    .map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)),
            );
            let start = mesh.triangles.len();
            mesh.triangles.extend(m.indices.chunks_exact(3).map(|t| {
                [
                    base + t[0] as usize,
                    base + t[1] as usize,
                    base + t[2] as usize,
                ]
            }));
            if mesh.triangles.len() > start {
                mesh.groups.push(start..mesh.triangles.len());
            }
        }
        mesh.check(name)?;
        Ok(mesh)
    }

    fn check(&self, name: &str) -> Result<(), GraspError> {
        let bad = |message: String| GraspError::Mesh {
            path: name.to_string(),
            message,
        };
        if self.triangles.is_empty() {
            return Err(bad("the mesh has no faces".to_string()));
        }
        if let Some(i) = self
            .vertices
            .iter()
            .position(|v| !v.coords.iter().all(|c| c.is_finite()))
        {
            return Err(bad(format!("vertex {} is not finite", i + 1)));
        }
        if let Some(t) = self
            .triangles
            .iter()
            .position(|t| t.iter().any(|&i| i >= self.vertices.len()))
        {
            return Err(bad(format!("face {} names a missing vertex", t + 1)));
        }
        if self.volume().abs() <= f64::EPSILON * self.radius_bound().powi(3) {
            return Err(bad(
                "the mesh encloses no volume (it must be a closed surface)".to_string(),
            ));
        }
        Ok(())
    }

    fn radius_bound(&self) -> f64 {
        self.vertices
            .iter()
            .map(|v| v.coords.norm())
            .fold(1e-300, f64::max)
    }

    /// The corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Point3<f64>; 3] {
        let [a, b, c] = self.triangles[t];
        [self.vertices[a], self.vertices[b], self.vertices[c]]
    }

    /// Twice the area times the unit normal of triangle `t` (right-hand rule).
    pub fn area_normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.corners(t);
        (b - a).cross(&(c - a))
    }

    /// The area of triangle `t`.
    pub fn area(&self, t: usize) -> f64 {
        0.5 * self.area_normal(t).norm()
    }

    /// The signed volume enclosed (positive when the triangles face outward),
    /// by the divergence theorem over tetrahedra from the origin.
    pub fn volume(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
            })
            .sum()
    }

    /// The centroid of the enclosed volume (for overlapping convex parts, each
    /// part's volume counts in full).
    pub fn volume_centroid(&self) -> Point3<f64> {
        let mut moment = Vector3::zeros();
        let mut volume = 0.0;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t);
            let v = a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
            moment += v * (a.coords + b.coords + c.coords) / 4.0;
            volume += v;
        }
        Point3::from(moment / volume)
    }

    /// Flips every triangle when the mesh encloses negative volume, so that
    /// right-hand normals point outward.
    /// Each group is oriented on its own when every group encloses volume
    /// (separate closed parts), the whole mesh at once otherwise.
    pub fn orient_outward(&mut self) {
        let signed = |m: &Mesh, range: std::ops::Range<usize>| -> f64 {
            range
                .map(|t| {
                    let [a, b, c] = m.corners(t);
                    a.coords.dot(&b.coords.cross(&c.coords))
                })
                .sum()
        };
        let volumes: Vec<f64> = self
            .groups
            .iter()
            .map(|g| signed(self, g.clone()))
            .collect();
        let total: f64 = volumes.iter().map(|v| v.abs()).sum();
        let separate = volumes.iter().all(|v| v.abs() > 1e-6 * total);
        let flips: Vec<(std::ops::Range<usize>, bool)> = if separate {
            self.groups
                .iter()
                .cloned()
                .zip(volumes.iter().map(|&v| v < 0.0))
                .collect()
        } else {
            vec![(0..self.triangles.len(), volumes.iter().sum::<f64>() < 0.0)]
        };
        for (range, flip) in flips {
            if flip {
                for t in range {
                    self.triangles[t].swap(1, 2);
                }
            }
        }
    }

    /// The vertices used by the triangles of group `g`.
    pub fn group_vertices(&self, g: usize) -> Vec<Point3<f64>> {
        let mut used: Vec<usize> = self.triangles[self.groups[g].clone()]
            .iter()
            .flatten()
            .copied()
            .collect();
        used.sort_unstable();
        used.dedup();
        used.into_iter().map(|i| self.vertices[i]).collect()
    }
}
