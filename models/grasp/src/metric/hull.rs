//! The inner polytope of a certified Q1: the convex hull of finitely many
//! wrenches, as the facets that bound it, each with a verified distance from
//! the origin.
//!
//! Qhull (Barber, Dobkin and Huhdanpaa 1996, through the `qhull` crate)
//! triangulates the hull (`Qt`; on a precision error, `QJ` joggles the
//! input instead, and the facets still name input points). The distance of the origin from each
//! simplicial facet is then bounded from below here, independently of
//! Qhull's own offsets: for any unit vector `a` and any point `x` of the
//! simplex, `|x| >= a.x >= min_v a.v` over the simplex's vertices `v`. The
//! facets must close up (every ridge, a facet's vertices but one, is shared
//! by exactly two facets); then the ball of the smallest such distance
//! around the origin lies inside the surface, and so inside the hull.

use std::collections::HashMap;

use nalgebra::SymmetricEigen;

use crate::math::directions::Wrench;

/// The hull of a point set, seen from the origin.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Hull {
    /// A full-dimensional hull: its simplicial facets, each with its outward
    /// unit normal and a lower bound on its distance from the origin
    /// (negative where the origin is on its outer side).
    Facets(Vec<Simplex>),
    /// The points span less than the six dimensions: a unit direction
    /// normal to their affine hull, turned so that every point has
    /// `d.p <= 0` up to rounding. No such set holds a ball.
    Flat(Wrench),
    /// Qhull failed, or its facets did not verify: no certificate.
    Failed,
}

/// A simplicial facet of a hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Simplex {
    /// The indices of its six vertices in the point set (ascending).
    pub vertices: [usize; 6],
    /// Its outward unit normal.
    pub normal: Wrench,
    /// `min_v normal.v` over its vertices: at most the distance of any of
    /// its points from the origin.
    pub distance: f64,
}

/// Below this ratio of the smallest to the largest spread (eigenvalues of
/// the scatter matrix) of the points, they count as flat. Flat is always a
/// safe answer: it gives the lower bound 0 and the upper bound of a real
/// direction; a set this thin has a Q1 of at most about a millionth of its
/// size anyway.
const FLAT_RATIO: f64 = 1e-12;

/// The hull of `points` (at least one).
pub(crate) fn hull(points: &[Wrench]) -> Hull {
    if let Some(normal) = flat_normal(points) {
        return Hull::Flat(normal);
    }
    // Qhull's default merging first; on a precision error (symmetric or
    // nearly degenerate sets), joggled input, whose facets name the same
    // points and are verified the same way
    facets(points, "Qt")
        .or_else(|| facets(points, "QJ"))
        .map_or(Hull::Failed, Hull::Facets)
}

/// A normal of the points' affine hull when it is not all of R^6.
fn flat_normal(points: &[Wrench]) -> Option<Wrench> {
    let n = points.len() as f64;
    let mean = points.iter().fold(Wrench::zeros(), |s, p| s + p) / n;
    let spread = points
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .fold(nalgebra::Matrix6::zeros(), |s, m| s + m);
    let eigen = SymmetricEigen::new(spread);
    let (smallest, &low) = eigen
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    let high = eigen.eigenvalues.max();
    if points.len() > 6 && low > FLAT_RATIO * high.max(f64::MIN_POSITIVE) {
        return None;
    }
    let normal: Wrench = eigen.eigenvectors.column(smallest).into_owned();
    Some(if normal.dot(&mean) > 0.0 {
        -normal
    } else {
        normal
    })
}

/// The verified facets of a full-dimensional hull, computed by Qhull with
/// `option` (`Qt`: triangulated output; `QJ`: joggled input).
fn facets(points: &[Wrench], option: &str) -> Option<Vec<Simplex>> {
    let mut coordinates: Vec<f64> = points.iter().flat_map(|p| p.iter().copied()).collect();
    let qh = qhull::QhBuilder::default()
        .capture_stderr(false)
        .qhull_args([option, "Pp"])
        .ok()?
        .build(6, &mut coordinates)
        .ok()?;
    let mut out = Vec::with_capacity(qh.num_facets());
    let mut ridges: HashMap<[usize; 5], u8> = HashMap::new();
    for facet in qh.facets() {
        let normal = Wrench::from_iterator(facet.normal()?.iter().copied());
        let norm = normal.norm();
        if !(norm.is_finite() && (norm - 1.0).abs() < 1e-6) {
            return None;
        }
        let normal = normal / norm;
        let mut vertices = [0usize; 6];
        let mut count = 0;
        for v in facet.vertices()?.iter() {
            if count == 6 {
                return None;
            }
            vertices[count] = v.index(&qh)?;
            count += 1;
        }
        if count != 6 {
            return None;
        }
        vertices.sort_unstable();
        let distance = vertices
            .iter()
            .map(|&v| normal.dot(&points[v]))
            .fold(f64::INFINITY, f64::min);
        for skip in 0..6 {
            let mut ridge = [0usize; 5];
            let mut k = 0;
            for (j, &v) in vertices.iter().enumerate() {
                if j != skip {
                    ridge[k] = v;
                    k += 1;
                }
            }
            *ridges.entry(ridge).or_insert(0) += 1;
        }
        out.push(Simplex {
            vertices,
            normal,
            distance,
        });
    }
    let closed = !out.is_empty() && ridges.values().all(|&c| c == 2);
    closed.then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(k: usize, s: f64) -> Wrench {
        let mut e = Wrench::zeros();
        e[k] = s;
        e
    }

    #[test]
    fn the_cross_polytope_has_sixty_four_facets_at_one_over_root_six() {
        let points: Vec<Wrench> = (0..6).flat_map(|k| [unit(k, 1.0), unit(k, -1.0)]).collect();
        let Hull::Facets(facets) = hull(&points) else {
            panic!("a full-dimensional hull");
        };
        assert_eq!(facets.len(), 64);
        for f in facets {
            assert!((f.distance - 1.0 / 6f64.sqrt()).abs() < 1e-12);
        }
    }

    #[test]
    fn points_in_a_hyperplane_are_flat_with_its_normal() {
        // the six unit vectors and their centre: all in x1 + ... + x6 = 1 or below
        let mut points: Vec<Wrench> = (0..6).map(|k| unit(k, 1.0)).collect();
        points.push(Wrench::repeat(1.0 / 6.0));
        let Hull::Flat(d) = hull(&points) else {
            panic!("flat");
        };
        for p in &points {
            assert!(d.dot(p) <= 1e-12);
        }
        assert!((d.abs() - Wrench::repeat(1.0 / 6f64.sqrt())).norm() < 1e-9);
    }

    #[test]
    fn a_hull_away_from_the_origin_has_a_facet_behind_it() {
        let points: Vec<Wrench> = (0..6)
            .flat_map(|k| [unit(k, 1.0), unit(k, -1.0)])
            .map(|p| p + Wrench::repeat(2.0))
            .collect();
        let Hull::Facets(facets) = hull(&points) else {
            panic!("full-dimensional");
        };
        assert!(facets.iter().any(|f| f.distance < 0.0));
    }
}

#[cfg(test)]
mod random_tests {
    use super::*;

    #[test]
    fn every_facet_of_a_random_hull_supports_every_point() {
        let mut rng = crate::math::rng::SplitMix64::new(7);
        for _ in 0..10 {
            let points: Vec<Wrench> = (0..30)
                .map(|_| Wrench::from_fn(|_, _| rng.normal()))
                .collect();
            let Hull::Facets(facets) = hull(&points) else {
                panic!("30 random points span R^6");
            };
            for f in &facets {
                for p in &points {
                    assert!(f.normal.dot(p) <= f.distance + 1e-12);
                }
            }
        }
    }
}
