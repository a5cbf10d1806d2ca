//! A graspable object: its mesh, volume centroid, largest radius and convex
//! parts (as parry shapes for collision queries).

pub mod catalogue;
pub mod contact;
pub mod mesh;
pub mod sampling;
pub mod surface;

use std::path::Path;

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Vector as PVector;
use parry3d_f64::shape::{ConvexPolyhedron, SharedShape};

use crate::error::GraspError;
use crate::object::mesh::Mesh;

/// A convex part of an object: its vertices, its face planes and the parry
/// shape built from them.
#[derive(Clone)]
pub struct ConvexPart {
    /// The hull's vertices.
    pub vertices: Vec<Point3<f64>>,
    /// Face planes `(n, b)` with outward unit `n`: inside is `n.x <= b`.
    pub planes: Vec<(Vector3<f64>, f64)>,
    /// The part for parry's queries.
    pub shape: ConvexPolyhedron,
    /// Centre of a sphere holding the part (the vertices' mean).
    pub center: Point3<f64>,
    /// Radius of that sphere about `center`.
    pub radius: f64,
}

impl std::fmt::Debug for ConvexPart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ConvexPart")
            .field("vertices", &self.vertices.len())
            .field("planes", &self.planes.len())
            .finish()
    }
}

pub(crate) fn to_parry(p: &Point3<f64>) -> PVector {
    PVector::new(p.x, p.y, p.z)
}

pub(crate) fn from_parry(v: PVector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

impl ConvexPart {
    /// The convex hull of `points`; `None` when they span no volume.
    pub fn hull(points: &[Point3<f64>]) -> Option<ConvexPart> {
        let pts: Vec<PVector> = points.iter().map(to_parry).collect();
        let shape = ConvexPolyhedron::from_convex_hull(&pts)?;
        let vertices: Vec<Point3<f64>> = shape.points().iter().map(|&v| from_parry(v)).collect();
        let adj = shape.vertices_adj_to_face();
        let planes = shape
            .faces()
            .iter()
            .map(|f| {
                let n = Vector3::new(f.normal.x, f.normal.y, f.normal.z);
                let v = vertices[adj[f.first_vertex_or_edge as usize] as usize];
                (n, n.dot(&v.coords))
            })
            .collect();
        let center = Point3::from(
            vertices.iter().map(|v| v.coords).sum::<Vector3<f64>>() / vertices.len().max(1) as f64,
        );
        let radius = vertices
            .iter()
            .map(|v| (v - center).norm())
            .fold(0.0, f64::max);
        Some(ConvexPart {
            vertices,
            planes,
            shape,
            center,
            radius,
        })
    }

    /// How far `p` lies inside the part (negative outside): the smallest
    /// distance to a face plane.
    pub fn depth(&self, p: &Point3<f64>) -> f64 {
        self.planes
            .iter()
            .map(|(n, b)| b - n.dot(&p.coords))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Where an object's convex parts come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartSource {
    /// The file's groups, each already convex.
    Groups,
    /// parry's convex decomposition (V-HACD) of the whole mesh.
    Decomposition,
}

/// A graspable object.
#[derive(Clone, Debug)]
pub struct Object {
    /// The (scaled) mesh, triangles facing outward.
    pub mesh: Mesh,
    /// The centroid of the enclosed volume.
    pub centroid: Point3<f64>,
    /// The largest distance from the centroid to a mesh vertex.
    pub r_max: f64,
    /// Convex parts covering the object.
    pub parts: Vec<ConvexPart>,
    /// Where the parts came from.
    pub part_source: PartSource,
}

/// Relative tolerance for a group to count as convex.
const CONVEX_TOLERANCE: f64 = 1e-3;

impl Object {
    /// Loads an OBJ or STL file, coordinates multiplied by `scale`.
    pub fn load(path: impl AsRef<Path>, scale: f64) -> Result<Object, GraspError> {
        let path = path.as_ref();
        let mesh = Mesh::load(path, scale)?;
        Object::from_mesh(mesh, &path.display().to_string())
    }

    /// The object of a mesh; `name` is used in errors.
    pub fn from_mesh(mesh: Mesh, name: &str) -> Result<Object, GraspError> {
        let centroid = mesh.volume_centroid();
        let r_max = mesh
            .vertices
            .iter()
            .map(|v| (v - centroid).norm())
            .fold(0.0, f64::max);
        let size = r_max.max(f64::MIN_POSITIVE);
        let convex_groups: Option<Vec<ConvexPart>> = (0..mesh.groups.len())
            .map(|g| {
                let part = ConvexPart::hull(&mesh.group_vertices(g))?;
                // the group is convex when its own triangles lie on its hull
                let on_hull = mesh.groups[g].clone().all(|t| {
                    let c = mesh.corners(t);
                    let centre = Point3::from((c[0].coords + c[1].coords + c[2].coords) / 3.0);
                    part.depth(&centre) <= CONVEX_TOLERANCE * size
                });
                on_hull.then_some(part)
            })
            .collect();
        let (parts, part_source) = match convex_groups {
            Some(parts) => (parts, PartSource::Groups),
            None => (decompose(&mesh, name)?, PartSource::Decomposition),
        };
        Ok(Object {
            mesh,
            centroid,
            r_max,
            parts,
            part_source,
        })
    }

    /// Is `p` strictly inside some part other than `except`, deeper than `margin`?
    pub(crate) fn inside_other_part(&self, p: &Point3<f64>, except: usize, margin: f64) -> bool {
        self.parts
            .iter()
            .enumerate()
            .any(|(i, part)| i != except && part.depth(p) > margin)
    }
}

fn decompose(mesh: &Mesh, name: &str) -> Result<Vec<ConvexPart>, GraspError> {
    let vertices: Vec<PVector> = mesh.vertices.iter().map(to_parry).collect();
    let indices: Vec<[u32; 3]> = mesh
        .triangles
        .iter()
        .map(|t| [t[0] as u32, t[1] as u32, t[2] as u32])
        .collect();
    let shape = SharedShape::convex_decomposition(&vertices, &indices);
    let compound = shape.as_compound().ok_or_else(|| GraspError::Mesh {
        path: name.to_string(),
        message: "the convex decomposition returned no parts".to_string(),
    })?;
    let parts: Vec<ConvexPart> = compound
        .shapes()
        .iter()
        .filter_map(|(pose, s)| {
            let poly = s.as_convex_polyhedron()?;
            let pts: Vec<Point3<f64>> = poly
                .points()
                .iter()
                .map(|&v| from_parry(pose.transform_point(v)))
                .collect();
            ConvexPart::hull(&pts)
        })
        .collect();
    if parts.is_empty() {
        return Err(GraspError::Mesh {
            path: name.to_string(),
            message: "the convex decomposition returned no parts".to_string(),
        });
    }
    Ok(parts)
}
