//! The closest point of an object's surface, with the outward normal of
//! the triangle it lies on: where a contact is when a fingertip touches the
//! object anywhere, not only at a surface sample.

use nalgebra::{Point3, Vector3};
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::TriMesh;

use crate::error::GraspError;
use crate::object::contact::Contact;
use crate::object::mesh::Mesh;
use crate::object::{from_parry, to_parry};

/// An object's surface for closest-point queries (parry's triangle mesh,
/// with its bounding-volume tree).
pub struct Surface {
    mesh: TriMesh,
    normals: Vec<Vector3<f64>>,
}

impl std::fmt::Debug for Surface {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Surface")
            .field("triangles", &self.normals.len())
            .finish()
    }
}

/// A point of the surface nearest a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The surface point.
    pub point: Point3<f64>,
    /// The outward unit normal of its triangle.
    pub outward_normal: Vector3<f64>,
    /// Its distance from the query point.
    pub distance: f64,
}

impl SurfacePoint {
    /// The contact there (inward normal).
    pub fn contact(&self) -> Contact {
        Contact {
            point: self.point,
            inward_normal: -self.outward_normal,
        }
    }
}

impl Surface {
    /// The surface of `mesh` (triangles facing outward, as [`crate::object::Object`]'s).
    pub fn new(mesh: &Mesh) -> Result<Surface, GraspError> {
        let bad = |message: String| GraspError::Mesh {
            path: "surface".into(),
            message,
        };
        let vertices = mesh.vertices.iter().map(to_parry).collect();
        let mut indices = Vec::with_capacity(mesh.triangles.len());
        let mut normals = Vec::with_capacity(mesh.triangles.len());
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let index =
                |i: usize| u32::try_from(i).map_err(|_| bad(format!("vertex index {i} too large")));
            indices.push([index(tri[0])?, index(tri[1])?, index(tri[2])?]);
            let n = mesh.area_normal(t);
            let length = n.norm();
            normals.push(if length > 0.0 {
                n / length
            } else {
                Vector3::zeros()
            });
        }
        let mesh = TriMesh::new(vertices, indices).map_err(|e| bad(e.to_string()))?;
        Ok(Surface { mesh, normals })
    }

    /// The surface point nearest `p`.
    ///
    /// ```
    /// use mixcone_grasp::object::{catalogue as objects, surface::Surface};
    /// use nalgebra::Point3;
    /// let object = objects::embedded(1.0).unwrap();
    /// let surface = Surface::new(&object.mesh).unwrap();
    /// let far = object.centroid + nalgebra::Vector3::new(10.0, 0.0, 0.0);
    /// let near = surface.closest(&far);
    /// assert!(near.distance > 9.0 && near.outward_normal.norm() > 0.99);
    /// ```
    pub fn closest(&self, p: &Point3<f64>) -> SurfacePoint {
        let (projection, (triangle, _)) = self
            .mesh
            .project_local_point_and_get_location(to_parry(p), false);
        let point = from_parry(projection.point);
        SurfacePoint {
            point,
            outward_normal: self
                .normals
                .get(triangle as usize)
                .copied()
                .unwrap_or_else(Vector3::zeros),
            distance: (point - p).norm(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_its_own_closest_point_with_its_normal() {
        for name in ["prism.obj", "cylinder.obj", "bunny.obj"] {
            let object =
                crate::object::Object::load(crate::object::catalogue::path(name), 1.0).unwrap();
            let samples = crate::object::sampling::sample_surface(
                &object,
                &crate::object::sampling::SampleOptions {
                    points: 40,
                    ..Default::default()
                },
            )
            .unwrap();
            let surface = Surface::new(&object.mesh).unwrap();
            for (p, n) in samples.points.iter().zip(&samples.outward_normals) {
                let near = surface.closest(p);
                assert!(
                    near.distance < 1e-9 * object.r_max,
                    "{name}: {}",
                    near.distance
                );
                assert!(
                    near.outward_normal.dot(n) > 0.99,
                    "{name}: {:?} vs {n:?}",
                    near.outward_normal
                );
            }
        }
    }
}
