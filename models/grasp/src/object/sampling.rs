//! Poisson-disk samples on an object's surface by sample elimination
//! (Yuksel, "Sample Elimination for Generating Poisson Disk Sample Sets",
//! Eurographics 2015): many uniform candidates on the surface, then the most
//! crowded candidate is removed until exactly the requested number remain.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::math::rng::SplitMix64;
use crate::object::contact::Contact;
use crate::object::{Object, PartSource};

/// Options of the surface sampling.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SampleOptions {
    /// Number of samples (default 100).
    pub points: usize,
    /// Seed of the generator (default 0).
    pub seed: u64,
    /// Uniform candidates per sample before elimination (default 20; 1 gives
    /// uniform random samples, without elimination).
    pub candidates_per_point: usize,
}

impl Default for SampleOptions {
    fn default() -> Self {
        SampleOptions {
            points: 100,
            seed: 0,
            candidates_per_point: 20,
        }
    }
}

/// Samples on the surface with unit outward normals.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SurfaceSamples {
    /// The sample points.
    pub points: Vec<Point3<f64>>,
    /// The unit outward normal at each point.
    pub outward_normals: Vec<Vector3<f64>>,
    /// The smallest distance between two samples.
    pub min_distance: f64,
}

impl SurfaceSamples {
    /// The inward normals (the negated outward ones), as the planner uses them.
    pub fn inward_normals(&self) -> Vec<Vector3<f64>> {
        self.outward_normals.iter().map(|n| -n).collect()
    }

    /// Sample `i` as a contact: its point and inward normal.
    ///
    /// ```
    /// use mixcone_grasp::{sample_surface, SampleOptions};
    /// let object = mixcone_grasp::object::catalogue::embedded(1.0).unwrap();
    /// let s = sample_surface(&object, &SampleOptions { points: 8, ..Default::default() }).unwrap();
    /// assert_eq!(s.contact(3).inward_normal, -s.outward_normals[3]);
    /// ```
    pub fn contact(&self, i: usize) -> Contact {
        Contact {
            point: self.points[i],
            inward_normal: -self.outward_normals[i],
        }
    }

    /// Every sample as a contact, in order.
    pub fn contacts(&self) -> Vec<Contact> {
        (0..self.points.len()).map(|i| self.contact(i)).collect()
    }
}

/// One uniform candidate: point, outward normal.
type Candidate = (Point3<f64>, Vector3<f64>);

/// Exactly `options.points` Poisson-disk samples on the surface of `object`.
///
/// ```
/// use mixcone_grasp::{sample_surface, Mesh, Object, SampleOptions};
/// let cube = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
///             f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
/// let object = Object::from_mesh(Mesh::from_obj(cube, "cube").unwrap(), "cube").unwrap();
/// let s = sample_surface(&object, &SampleOptions { points: 24, ..Default::default() }).unwrap();
/// assert_eq!(s.points.len(), 24);
/// assert!(s.min_distance > 0.1);
/// ```
pub fn sample_surface(
    object: &Object,
    options: &SampleOptions,
) -> Result<SurfaceSamples, GraspError> {
    let p = options.points;
    if p < 2 {
        return Err(GraspError::input(
            "points",
            format!("need at least 2, got {p}"),
        ));
    }
    let candidates = uniform_candidates(
        object,
        p * options.candidates_per_point.max(1),
        options.seed,
    )?;
    if candidates.len() < p {
        return Err(GraspError::input(
            "points",
            format!(
                "the surface gave only {} candidates for {p} samples",
                candidates.len()
            ),
        ));
    }
    let area = surface_area(object);
    let kept = eliminate(&candidates, p, area);
    let points: Vec<Point3<f64>> = kept.iter().map(|&i| candidates[i].0).collect();
    let outward_normals = kept.iter().map(|&i| candidates[i].1).collect();
    let min_distance = min_pairwise_distance(&points);
    Ok(SurfaceSamples {
        points,
        outward_normals,
        min_distance,
    })
}

/// The area of the sampled surface (every triangle).
fn surface_area(object: &Object) -> f64 {
    (0..object.mesh.triangles.len())
        .map(|t| object.mesh.area(t))
        .sum()
}

/// `count` candidates uniform by area; on objects made of overlapping convex
/// parts, candidates inside another part are not on the surface and are dropped.
fn uniform_candidates(
    object: &Object,
    count: usize,
    seed: u64,
) -> Result<Vec<Candidate>, GraspError> {
    let mesh = &object.mesh;
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0;
    for t in 0..mesh.triangles.len() {
        total += mesh.area(t);
        cumulative.push(total);
    }
    if total.is_nan() || total <= 0.0 {
        return Err(GraspError::input("object", "the surface has no area"));
    }
    let group_of: Vec<usize> = {
        let mut g = vec![0; mesh.triangles.len()];
        for (k, range) in mesh.groups.iter().enumerate() {
            for t in range.clone() {
                g[t] = k;
            }
        }
        g
    };
    let check_parts = object.part_source == PartSource::Groups && object.parts.len() > 1;
    // points just outside another part count as inside it: a step along the
    // normal must not enter another part
    let margin = -1e-4 * object.r_max;
    let mut rng = SplitMix64::new(seed);
    let mut out = Vec::with_capacity(count);
    let mut attempts = 0usize;
    while out.len() < count && attempts < 50 * count {
        attempts += 1;
        let r = rng.uniform() * total;
        let t = cumulative
            .partition_point(|&c| c <= r)
            .min(mesh.triangles.len() - 1);
        let [a, b, c] = mesh.corners(t);
        let (mut u, mut v) = (rng.uniform(), rng.uniform());
        if u + v > 1.0 {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        let point = a + (b - a) * u + (c - a) * v;
        let n = mesh.area_normal(t);
        let norm = n.norm();
        if norm == 0.0 {
            continue;
        }
        if check_parts && object.inside_other_part(&point, group_of[t], margin) {
            continue;
        }
        out.push((point, n / norm));
    }
    Ok(out)
}

#[derive(PartialEq)]
struct Crowded(f64, usize);

impl Eq for Crowded {}

impl PartialOrd for Crowded {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Crowded {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

/// Yuksel's elimination: weights `(1 - d / 2r)^8` between candidates closer
/// than `2r`, `r = sqrt(A / (2 sqrt(3) P))` the largest radius of `P`
/// disks on area `A`; the heaviest candidate goes first. Returns the kept
/// candidates' indices in their original order.
fn eliminate(candidates: &[Candidate], keep: usize, area: f64) -> Vec<usize> {
    let r_max = (area / (2.0 * 3f64.sqrt() * keep as f64)).sqrt();
    let reach = 2.0 * r_max;
    let cell = |p: &Point3<f64>| -> (i64, i64, i64) {
        (
            (p.x / reach).floor() as i64,
            (p.y / reach).floor() as i64,
            (p.z / reach).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (i, (p, _)) in candidates.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i);
    }
    let weight = |d: f64| (1.0 - d / reach).powi(8);
    let neighbours: Vec<Vec<(usize, f64)>> = candidates
        .iter()
        .enumerate()
        .map(|(i, (p, _))| {
            let (cx, cy, cz) = cell(p);
            let mut out = Vec::new();
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) {
                            for &j in list {
                                let d = (candidates[j].0 - p).norm();
                                if j != i && d < reach {
                                    out.push((j, weight(d)));
                                }
                            }
                        }
                    }
                }
            }
            out
        })
        .collect();
    let mut w: Vec<f64> = neighbours
        .iter()
        .map(|n| n.iter().map(|x| x.1).sum())
        .collect();
    let mut alive = vec![true; candidates.len()];
    let mut heap: BinaryHeap<Crowded> = w.iter().enumerate().map(|(i, &x)| Crowded(x, i)).collect();
    let mut remaining = candidates.len();
    while remaining > keep {
        let Some(Crowded(x, i)) = heap.pop() else {
            break;
        };
        if !alive[i] || x != w[i] {
            continue; // a stale entry
        }
        alive[i] = false;
        remaining -= 1;
        for &(j, wij) in &neighbours[i] {
            if alive[j] {
                w[j] -= wij;
                heap.push(Crowded(w[j], j));
            }
        }
    }
    (0..candidates.len()).filter(|&i| alive[i]).collect()
}

/// The smallest distance between two of `points` (infinite for fewer than two).
pub fn min_pairwise_distance(points: &[Point3<f64>]) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            best = best.min((points[i] - points[j]).norm());
        }
    }
    best
}
