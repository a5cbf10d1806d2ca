//! The inner polytope of a certified Q1, grown one point at a time.
//!
//! The expanding polytope algorithm adds one support point per step. Its
//! hull is kept here and updated by the beneath-beyond method (Seidel 1981;
//! Preparata and Shamos 1985, section 3.4.3) instead of being computed anew:
//! the facets that see the new point are removed, and each ridge on the
//! horizon of that region joins the point in a new facet. Every facet knows
//! its six neighbours (the facet across the ridge opposite each of its
//! vertices), so a step touches only the region it changes.
//!
//! The first hull comes from Qhull (`hull.rs`). Each facet's distance is a
//! lower bound taken from its own vertices, `min_v a.v`, as there.
//! [`Polytope::certified_radius`] checks the finished surface before its
//! distances are used:
//! - it is closed: every facet's neighbours name it back across the same
//!   ridge;
//! - it is locally convex: no neighbour's far vertex lies beyond a facet's
//!   plane (by more than rounding, which is charged to the radius);
//! - every facet has the origin strictly on its inner side.
//!
//! Then the radial projection from the origin maps the surface onto the
//! sphere as a covering, so every ray from the origin meets a facet, no
//! nearer than that facet's distance. The facets are simplices of points of
//! the wrench set, so the ball of the least distance lies in their convex
//! hull.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

use super::hull::Simplex;
use crate::math::directions::Wrench;

/// A new facet whose vertices are this close to spanning less than a
/// hyperplane (relative to their spread) is refused as degenerate.
const DEGENERATE: f64 = 1e-9;

/// A point counts as beyond a facet, and a far vertex as breaking local
/// convexity, by more than this share of the point set's scale.
const ROUNDING: f64 = 1e-12;

/// A multiplicative hash of small index arrays (the keys of ridges), much
/// cheaper than the default SipHash; the keys come from our own counters,
/// never from outside.
#[derive(Default)]
struct IndexHasher(u64);

impl Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }
    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_usize(&mut self, word: usize) {
        self.write_u64(word as u64);
    }
}

/// A map keyed by vertex-index arrays.
type IndexMap<K, V> = HashMap<K, V, BuildHasherDefault<IndexHasher>>;

/// The update could not keep a well-conditioned hull (the caller computes
/// the hull anew).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Degenerate;

#[derive(Clone, Copy, Debug)]
struct Facet {
    /// Indices into the point set.
    vertices: [usize; 6],
    /// `neighbours[k]`: the facet across the ridge without `vertices[k]`.
    neighbours: [usize; 6],
    normal: Wrench,
    /// `min_v normal.v`: a lower bound on the distance of its points.
    distance: f64,
    /// `max_v normal.v`: the plane's offset for visibility and convexity.
    plane: f64,
    alive: bool,
    /// The step that last looked at it, and the step that found it visible.
    queued_at: u32,
    visible_at: u32,
}

/// A heap entry: a facet by its distance, nearest first.
#[derive(Clone, Copy, Debug)]
struct Nearest {
    distance: f64,
    facet: usize,
}

impl PartialEq for Nearest {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Nearest {}
impl PartialOrd for Nearest {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Nearest {
    fn cmp(&self, other: &Self) -> Ordering {
        // a max-heap of the reversed distance: the nearest on top
        other
            .distance
            .total_cmp(&self.distance)
            .then(other.facet.cmp(&self.facet))
    }
}

/// The hull of a growing point set, with each facet's neighbours.
#[derive(Clone, Debug)]
pub(crate) struct Polytope {
    points: Vec<Wrench>,
    facets: Vec<Facet>,
    /// Indices of dead facets whose slots can be reused.
    free: Vec<usize>,
    nearest: BinaryHeap<Nearest>,
    /// A point strictly inside (the first hull's vertex centroid).
    interior: Wrench,
    /// The largest norm of a point: the scale of rounding.
    scale: f64,
    /// Scratch: the facets that see the point being added.
    visible: Vec<usize>,
    /// The number of the current step (for the facets' marks).
    step: u32,
}

/// A facet as the caller sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FacetView {
    /// Its identifier, for [`Polytope::add`].
    pub id: usize,
    /// Its outward unit normal.
    pub normal: Wrench,
    /// A lower bound on the distance of its points from the origin.
    pub distance: f64,
}

impl Polytope {
    /// The hull of `points` built here: a simplex of seven of them that
    /// spans R^6 with room to spare, then each other point that lies beyond
    /// it added in turn. `None` when no seven span R^6 robustly or an update
    /// degenerates (the caller then asks Qhull).
    pub(crate) fn of_points(points: Vec<Wrench>) -> Option<Polytope> {
        let simplex = spanning_simplex(&points)?;
        let interior = simplex.iter().fold(Wrench::zeros(), |s, &i| s + points[i]) / 7.0;
        let scale = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let count = points.len();
        let mut polytope = Polytope {
            points,
            facets: Vec::with_capacity(64),
            free: Vec::new(),
            nearest: BinaryHeap::with_capacity(64),
            interior,
            scale,
            visible: Vec::new(),
            step: 0,
        };
        // facet i leaves out simplex vertex i; across the ridge without
        // vertex j lies the facet that leaves out j
        for omitted in 0..7 {
            let mut vertices = [0; 6];
            let mut neighbours = [0; 6];
            for (k, j) in (0..7).filter(|&j| j != omitted).enumerate() {
                vertices[k] = simplex[j];
                neighbours[k] = j;
            }
            let normal = polytope.outward_normal(&vertices, vertices[0]).ok()?;
            let mut facet = polytope.facet(vertices, normal);
            facet.neighbours = neighbours;
            polytope.facets.push(facet);
            polytope.push_nearest(omitted);
        }
        for index in (0..count).filter(|i| !simplex.contains(i)) {
            let point = polytope.points[index];
            let seen_from = (0..polytope.facets.len())
                .find(|&id| polytope.facets[id].alive && polytope.sees(id, &point));
            if let Some(id) = seen_from {
                polytope.insert(id, index).ok()?;
            }
        }
        Some(polytope)
    }

    /// The polytope of `points` with the closed simplicial hull `simplices`
    /// (Qhull's facets), or `None` when they do not close up.
    pub(crate) fn new(points: Vec<Wrench>, simplices: &[Simplex]) -> Option<Polytope> {
        let mut used: Vec<usize> = simplices.iter().flat_map(|s| s.vertices).collect();
        used.sort_unstable();
        used.dedup();
        let interior = used.iter().fold(Wrench::zeros(), |s, &i| s + points[i]) / used.len() as f64;
        let scale = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let mut polytope = Polytope {
            points,
            facets: Vec::with_capacity(4 * simplices.len()),
            free: Vec::new(),
            nearest: BinaryHeap::with_capacity(4 * simplices.len()),
            interior,
            scale,
            visible: Vec::new(),
            step: 0,
        };
        let mut ridges: IndexMap<[usize; 5], (usize, usize)> = IndexMap::default();
        for (id, s) in simplices.iter().enumerate() {
            let facet = polytope.facet(s.vertices, s.normal);
            polytope.facets.push(facet);
            for k in 0..6 {
                let key = ridge_key(&s.vertices, k);
                match ridges.remove(&key) {
                    None => {
                        ridges.insert(key, (id, k));
                    }
                    Some((other, j)) => {
                        polytope.facets[id].neighbours[k] = other;
                        polytope.facets[other].neighbours[j] = id;
                    }
                }
            }
        }
        if !ridges.is_empty() {
            return None;
        }
        for id in 0..polytope.facets.len() {
            polytope.push_nearest(id);
        }
        Some(polytope)
    }

    /// The points (vertices, and any points the first hull left inside).
    pub(crate) fn points(&self) -> &[Wrench] {
        &self.points
    }

    /// The facet nearest the origin (by its distance bound).
    pub(crate) fn nearest(&mut self) -> Option<FacetView> {
        while let Some(top) = self.nearest.peek() {
            let facet = &self.facets[top.facet];
            if facet.alive && facet.distance == top.distance {
                return Some(FacetView {
                    id: top.facet,
                    normal: facet.normal,
                    distance: facet.distance,
                });
            }
            self.nearest.pop();
        }
        None
    }

    /// Adds `point`, which facet `seen_from` must see. Returns whether it
    /// was beyond that facet (and so joined the hull).
    pub(crate) fn add(&mut self, seen_from: usize, point: Wrench) -> Result<bool, Degenerate> {
        if !self.sees(seen_from, &point) {
            return Ok(false);
        }
        self.scale = self.scale.max(point.norm());
        self.points.push(point);
        self.insert(seen_from, self.points.len() - 1)?;
        Ok(true)
    }

    /// Makes point `apex`, which facet `seen_from` sees, a vertex.
    fn insert(&mut self, seen_from: usize, apex: usize) -> Result<(), Degenerate> {
        let point = self.points[apex];
        self.collect_visible(seen_from, &point);
        let created = self.cone_over_horizon(apex)?;
        for &id in &self.visible {
            self.facets[id].alive = false;
            self.free.push(id);
        }
        for id in created {
            self.push_nearest(id);
        }
        Ok(())
    }

    /// The radius of a ball around the origin inside the polytope, after
    /// the checks of the module's doc; `None` when a check fails (and 0
    /// when the origin is not strictly inside).
    pub(crate) fn certified_radius(&self) -> Option<f64> {
        let tolerance = ROUNDING * self.scale;
        let mut radius = f64::INFINITY;
        let mut fold: f64 = 0.0;
        for (id, facet) in self.facets.iter().enumerate().filter(|(_, f)| f.alive) {
            for k in 0..6 {
                let other = &self.facets[facet.neighbours[k]];
                let j = other.neighbours.iter().position(|&n| n == id)?;
                let shared = |v: &usize| other.vertices.contains(v);
                let ridge_shared = facet
                    .vertices
                    .iter()
                    .enumerate()
                    .all(|(i, v)| i == k || shared(v));
                if !other.alive || !ridge_shared || facet.vertices.contains(&other.vertices[j]) {
                    return None;
                }
                let beyond = facet.normal.dot(&self.points[other.vertices[j]]) - facet.plane;
                if beyond > tolerance {
                    return None;
                }
                fold = fold.max(beyond);
            }
            radius = radius.min(facet.distance);
        }
        Some((radius - fold).max(0.0))
    }

    /// Whether `point` lies beyond facet `id`'s plane by more than rounding.
    fn sees(&self, id: usize, point: &Wrench) -> bool {
        let facet = &self.facets[id];
        facet.normal.dot(point) > facet.plane + ROUNDING * self.scale.max(point.norm())
    }

    /// The connected region of facets that see `point`, from `start`, into
    /// `self.visible` (convexity makes it connected).
    fn collect_visible(&mut self, start: usize, point: &Wrench) {
        self.step += 1;
        let step = self.step;
        self.visible.clear();
        self.visible.push(start);
        self.facets[start].queued_at = step;
        self.facets[start].visible_at = step;
        let mut next = 0;
        while next < self.visible.len() {
            let id = self.visible[next];
            next += 1;
            for k in 0..6 {
                let n = self.facets[id].neighbours[k];
                if self.facets[n].queued_at != step {
                    self.facets[n].queued_at = step;
                    if self.sees(n, point) {
                        self.facets[n].visible_at = step;
                        self.visible.push(n);
                    }
                }
            }
        }
    }

    /// A facet from each horizon ridge of the visible region to `apex`,
    /// linked to its neighbour beyond the horizon and to its siblings.
    fn cone_over_horizon(&mut self, apex: usize) -> Result<Vec<usize>, Degenerate> {
        let mut created = Vec::new();
        let mut siblings: IndexMap<[usize; 4], (usize, usize)> = IndexMap::default();
        for v in 0..self.visible.len() {
            let id = self.visible[v];
            for k in 0..6 {
                let outside = self.facets[id].neighbours[k];
                if self.facets[outside].visible_at == self.step {
                    continue;
                }
                let mut vertices = self.facets[id].vertices;
                vertices[k] = apex;
                let normal = match self.normal_between(id, outside, &vertices, apex) {
                    Some(normal) => normal,
                    None => self.outward_normal(&vertices, apex)?,
                };
                let mut facet = self.facet(vertices, normal);
                facet.neighbours[k] = outside;
                let slot = self.facets[outside]
                    .neighbours
                    .iter()
                    .position(|&n| n == id)
                    .ok_or(Degenerate)?;
                let far = self.points[self.facets[outside].vertices[slot]];
                if facet.normal.dot(&far) - facet.plane > ROUNDING * self.scale {
                    return Err(Degenerate);
                }
                let new = self.store(facet);
                self.facets[outside].neighbours[slot] = new;
                for j in (0..6).filter(|&j| j != k) {
                    let key = sibling_key(&vertices, k, j);
                    match siblings.remove(&key) {
                        None => {
                            siblings.insert(key, (new, j));
                        }
                        Some((other, i)) => {
                            self.facets[new].neighbours[j] = other;
                            self.facets[other].neighbours[i] = new;
                        }
                    }
                }
                created.push(new);
            }
        }
        if siblings.is_empty() {
            Ok(created)
        } else {
            Err(Degenerate)
        }
    }

    /// The normal of the new facet on `vertices` (a ridge shared by facets
    /// `inside` and `outside`, and `apex`) from those two facets' normals:
    /// both are orthogonal to the ridge, so the combination of them that is
    /// orthogonal to `apex - r` (any ridge vertex `r`) is the new normal.
    /// Kept only when it is orthogonal to every edge of the new facet to
    /// within a tenth of rounding's allowance (else `None`, and the caller
    /// computes it from the vertices), so errors never build up.
    fn normal_between(
        &self,
        inside: usize,
        outside: usize,
        vertices: &[usize; 6],
        apex: usize,
    ) -> Option<Wrench> {
        let (a, b) = (&self.facets[inside].normal, &self.facets[outside].normal);
        let p = self.points[apex];
        let r = self.points[*vertices.iter().find(|&&v| v != apex)?];
        let u = p - r;
        let n = a.dot(&u) * b - b.dot(&u) * a;
        let norm = n.norm();
        if not_above(norm, 1e-3 * u.norm()) {
            return None; // the two facets are nearly coplanar
        }
        let mut n = n / norm;
        if n.dot(&(r - self.interior)) < 0.0 {
            n = -n;
        }
        let allowance = 0.1 * ROUNDING * self.scale;
        let flat = vertices
            .iter()
            .all(|&v| (n.dot(&(self.points[v] - p))).abs() <= allowance);
        flat.then_some(n)
    }

    /// The unit normal of the hyperplane through `vertices`, turned away
    /// from the interior point; `Degenerate` when they span less.
    fn outward_normal(&self, vertices: &[usize; 6], apex: usize) -> Result<Wrench, Degenerate> {
        let origin = self.points[apex];
        let mut basis: Vec<Wrench> = Vec::with_capacity(5);
        for &v in vertices.iter().filter(|&&v| v != apex) {
            let edge = self.points[v] - origin;
            let length = edge.norm();
            let residual = orthogonalise(edge, &basis);
            let norm = residual.norm();
            if not_above(norm, DEGENERATE * length) {
                return Err(Degenerate);
            }
            basis.push(residual / norm);
        }
        let outward = origin - self.interior;
        let residual = orthogonalise(outward, &basis);
        let norm = residual.norm();
        if not_above(norm, DEGENERATE * outward.norm()) {
            return Err(Degenerate);
        }
        Ok(residual / norm)
    }

    /// A facet on `vertices` with `normal`, not yet linked.
    fn facet(&self, vertices: [usize; 6], normal: Wrench) -> Facet {
        let (distance, plane) =
            vertices
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    let x = normal.dot(&self.points[v]);
                    (lo.min(x), hi.max(x))
                });
        Facet {
            vertices,
            neighbours: [usize::MAX; 6],
            normal,
            distance,
            plane,
            alive: true,
            queued_at: 0,
            visible_at: 0,
        }
    }

    /// Puts `facet` in a free slot (or a new one) and returns its index.
    fn store(&mut self, facet: Facet) -> usize {
        match self.free.pop() {
            Some(id) => {
                self.facets[id] = facet;
                id
            }
            None => {
                self.facets.push(facet);
                self.facets.len() - 1
            }
        }
    }

    fn push_nearest(&mut self, id: usize) {
        self.nearest.push(Nearest {
            distance: self.facets[id].distance,
            facet: id,
        });
    }
}

/// Whether `value` is at most `floor`, or NaN (a length that is not clearly
/// above its floor).
fn not_above(value: f64, floor: f64) -> bool {
    value.partial_cmp(&floor) != Some(Ordering::Greater)
}

/// `v` less its components along the orthonormal `basis`; a second pass
/// when the first cancelled most of `v` (Kahan's "twice is enough":
/// rounding left a share of the removed components).
fn orthogonalise(mut v: Wrench, basis: &[Wrench]) -> Wrench {
    let before = v.norm_squared();
    for b in basis {
        v -= v.dot(b) * b;
    }
    if v.norm_squared() < 0.5 * before {
        for b in basis {
            v -= v.dot(b) * b;
        }
    }
    v
}

/// Seven of `points` whose simplex spans R^6: each next one the farthest
/// from the affine hull of those before; `None` when one is nearer than a
/// millionth of the points' scale (nearly flat: the caller decides).
fn spanning_simplex(points: &[Wrench]) -> Option<[usize; 7]> {
    let scale = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let first = *points.first()?;
    let start = (0..points.len()).max_by(|&a, &b| {
        (points[a] - first)
            .norm_squared()
            .total_cmp(&(points[b] - first).norm_squared())
    })?;
    let mut chosen = [start; 7];
    let mut basis: Vec<Wrench> = Vec::with_capacity(6);
    for slot in chosen.iter_mut().skip(1) {
        let (index, residual) = points
            .iter()
            .enumerate()
            .map(|(i, p)| (i, orthogonalise(p - points[start], &basis)))
            .max_by(|a, b| a.1.norm_squared().total_cmp(&b.1.norm_squared()))?;
        let norm = residual.norm();
        if not_above(norm, 1e-6 * scale) {
            return None;
        }
        basis.push(residual / norm);
        *slot = index;
    }
    Some(chosen)
}

/// The ridge of `vertices` without the one at `skip`, sorted.
fn ridge_key(vertices: &[usize; 6], skip: usize) -> [usize; 5] {
    let mut key = [0; 5];
    let mut k = 0;
    for (j, &v) in vertices.iter().enumerate() {
        if j != skip {
            key[k] = v;
            k += 1;
        }
    }
    key.sort_unstable();
    key
}

/// The vertices of a new facet without its apex (at `apex`) and the one at
/// `skip`, sorted: the part of a ridge between two new facets that is not
/// the apex.
fn sibling_key(vertices: &[usize; 6], apex: usize, skip: usize) -> [usize; 4] {
    let mut key = [0; 4];
    let mut k = 0;
    for (j, &v) in vertices.iter().enumerate() {
        if j != skip && j != apex {
            key[k] = v;
            k += 1;
        }
    }
    key.sort_unstable();
    key
}

#[cfg(test)]
mod tests {
    use super::super::hull::{hull, Hull};
    use super::*;

    fn polytope(points: Vec<Wrench>) -> Polytope {
        let Hull::Facets(simplices) = hull(&points) else {
            panic!("a full-dimensional hull");
        };
        Polytope::new(points, &simplices).expect("a closed hull")
    }

    fn unit(k: usize, s: f64) -> Wrench {
        let mut e = Wrench::zeros();
        e[k] = s;
        e
    }

    #[test]
    fn the_cross_polytope_has_the_radius_one_over_root_six() {
        let p = polytope((0..6).flat_map(|k| [unit(k, 1.0), unit(k, -1.0)]).collect());
        let r = p.certified_radius().expect("verified");
        assert!((r - 1.0 / 6f64.sqrt()).abs() < 1e-12);
    }

    /// Growing a hull one random point at a time gives the same polytope as
    /// Qhull on all the points: every point inside every facet, the same
    /// nearest distance.
    #[test]
    fn growing_agrees_with_a_hull_of_all_the_points() {
        let mut rng = crate::math::rng::SplitMix64::new(5);
        for _ in 0..10 {
            let all: Vec<Wrench> = (0..40)
                .map(|_| Wrench::from_fn(|_, _| rng.normal()))
                .collect();
            let mut p = polytope(all[..14].to_vec());
            for q in &all[14..] {
                // add from a facet that sees it, if any
                let seen_from = (0..p.facets.len()).find(|&id| p.facets[id].alive && p.sees(id, q));
                if let Some(id) = seen_from {
                    p.add(id, *q)
                        .expect("random points are in general position");
                }
            }
            let Hull::Facets(reference) = hull(&all) else {
                panic!("full-dimensional");
            };
            let nearest = reference
                .iter()
                .map(|s| s.distance)
                .fold(f64::INFINITY, f64::min);
            let radius = p.certified_radius().expect("verified");
            assert!(
                (radius - nearest.max(0.0)).abs() < 1e-9,
                "{radius} vs {nearest}"
            );
            for facet in p.facets.iter().filter(|f| f.alive) {
                for q in &all {
                    assert!(facet.normal.dot(q) <= facet.plane + 1e-9);
                }
            }
        }
    }

    #[test]
    fn a_broken_neighbour_fails_the_check() {
        let mut p = polytope((0..6).flat_map(|k| [unit(k, 1.0), unit(k, -1.0)]).collect());
        let a = p.facets[0].neighbours[0];
        p.facets[0].neighbours[0] = p.facets[0].neighbours[1];
        assert_ne!(a, p.facets[0].neighbours[0]);
        assert_eq!(p.certified_radius(), None);
    }
}
