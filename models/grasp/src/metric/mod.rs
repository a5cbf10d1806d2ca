//! Grasp metrics with quadratic friction cones: Q1 (the radius of the largest
//! wrench-space ball inside the convex hull of the contacts' unit wrenches)
//! and Q_VEW (the volume of the wrench-space ellipsoid).
//!
//! With contact points `p_i`, inward unit normals `n_i`, friction `mu`,
//! object centroid `c` and torque scale `lambda = 1 / r_max`, contact `i`
//! maps a force `f` to the wrench `G_i f = [f ; lambda (p_i - c) x f]`. The
//! support function of its unit-normal-force wrenches in a 6-D direction `d`
//! is `h_i(d) = max(0, a.n_i + mu |(I - n_i n_i') a|)` with `a = G_i' d`, and
//! `Q1 = min_{|d| = 1} max_i h_i(d)` (Ferrari and Canny 1992 for the L1
//! metric; Liu et al. use it with quadratic friction cones). Over any fixed
//! direction set the minimum is an upper bound of Q1 that is exactly
//! monotone in the contact set — the bound the high-level branch-and-bound
//! needs. The certified value, a bracket `lower <= Q1 <= upper`, is
//! [`WrenchSpace::q1_certified`] (`certified.rs`).

use nalgebra::{Matrix6, Point3, Vector3};
use serde::{Deserialize, Serialize};

mod certified;
mod hull;
mod polytope;

pub use certified::{Q1Bracket, Q1Options, DEFAULT_Q1_TOLERANCE, FORCE_CLOSURE_FLOOR};

use crate::error::GraspError;
use crate::math::directions::{wrench_directions, Wrench};
use crate::math::rng::SplitMix64;
use crate::object::contact::Contact;

/// The metric's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WrenchSpace {
    /// The point torques are taken about (the object's volume centroid).
    pub centroid: Point3<f64>,
    /// Torque scale `1 / r_max`.
    pub lambda: f64,
    /// Friction coefficient (default 0.7).
    pub mu: f64,
}

/// Friction coefficient used when none is given.
pub const DEFAULT_MU: f64 = 0.7;

/// Size of the fixed direction set of the search metric (default).
pub const DEFAULT_DIRECTIONS: usize = 1024;

impl WrenchSpace {
    /// The wrench space of an object with this centroid and largest radius.
    pub fn new(centroid: Point3<f64>, r_max: f64, mu: f64) -> Result<WrenchSpace, GraspError> {
        if !(r_max.is_finite() && r_max > 0.0) {
            return Err(GraspError::input(
                "r_max",
                format!("must be positive, got {r_max}"),
            ));
        }
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(GraspError::input(
                "mu",
                format!("must be at least 0, got {mu}"),
            ));
        }
        Ok(WrenchSpace {
            centroid,
            lambda: 1.0 / r_max,
            mu,
        })
    }

    /// `h_i(d)` of one contact.
    pub fn support(&self, contact: &Contact, d: &Wrench) -> f64 {
        let force = Vector3::new(d[0], d[1], d[2]);
        let torque = Vector3::new(d[3], d[4], d[5]);
        let r = contact.point - self.centroid;
        // a = G' d = d_f + lambda (d_tau x r)
        let a = force + self.lambda * torque.cross(&r);
        let n = contact.inward_normal;
        let along = a.dot(&n);
        (along + self.mu * (a - along * n).norm()).max(0.0)
    }

    /// `max_i h_i(d)`: the support function of the grasp's wrench set.
    pub fn grasp_support(&self, contacts: &[Contact], d: &Wrench) -> f64 {
        contacts
            .iter()
            .map(|c| self.support(c, d))
            .fold(0.0, f64::max)
    }

    /// Q1 over a fixed direction set: `min_{d in dirs} max_i h_i(d)`. Exactly
    /// monotone in the contact set and never below the exact Q1.
    pub fn q1_on(&self, contacts: &[Contact], dirs: &[Wrench]) -> f64 {
        dirs.iter()
            .map(|d| self.grasp_support(contacts, d))
            .fold(f64::INFINITY, f64::min)
    }

    /// An upper bound of Q1 from a direction search: the best directions of
    /// a dense set, each improved by a pattern search on the unit sphere.
    /// Every value it evaluates is at least the exact Q1, but nothing bounds
    /// how far above it stops; [`WrenchSpace::q1_certified`] gives a
    /// certified bracket.
    ///
    /// ```
    /// use mixcone_grasp::{Contact, WrenchSpace};
    /// use nalgebra::{Point3, Vector3};
    /// // two opposite frictionless contacts: no torque resistance, Q1 = 0
    /// let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.0).unwrap();
    /// let c = |x: f64| Contact { point: Point3::new(x, 0.0, 0.0), inward_normal: Vector3::new(-x, 0.0, 0.0) };
    /// assert_eq!(ws.q1_refined(&[c(1.0), c(-1.0)]), 0.0);
    /// ```
    pub fn q1_refined(&self, contacts: &[Contact]) -> f64 {
        let dirs = wrench_directions(4096);
        let mut scored: Vec<(f64, usize)> = dirs
            .iter()
            .enumerate()
            .map(|(i, d)| (self.grasp_support(contacts, d), i))
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let f = |d: &Wrench| self.grasp_support(contacts, d);
        scored
            .iter()
            .take(12)
            .map(|&(v, i)| {
                if v == 0.0 {
                    0.0
                } else {
                    pattern_search(dirs[i], v, &f)
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Q_VEW: `sqrt(det(sum_i G_i G_i'))` (Li and Sastry 1988, with every
    /// force direction of a point contact with friction). Monotone: each
    /// contact adds a positive semidefinite term.
    pub fn qvew(&self, contacts: &[Contact]) -> f64 {
        let mut m = Matrix6::<f64>::zeros();
        for c in contacts {
            let r = self.lambda * (c.point - self.centroid);
            let cross = r.cross_matrix();
            let mut g = nalgebra::Matrix6x3::<f64>::zeros();
            g.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&nalgebra::Matrix3::identity());
            g.fixed_view_mut::<3, 3>(3, 0).copy_from(&cross);
            m += g * g.transpose();
        }
        m.determinant().max(0.0).sqrt()
    }
}

/// Minimises `f` on the unit sphere from `start` by a pattern search along
/// random orthonormal tangent bases, the step halved when no direction improves.
fn pattern_search(start: Wrench, value: f64, f: &dyn Fn(&Wrench) -> f64) -> f64 {
    let mut rng = SplitMix64::new(0x0051_5245_4649_4e45);
    let (mut x, mut fx) = (start, value);
    let mut step = 0.1;
    let mut evaluations = 0;
    while step > 1e-9 && evaluations < 40_000 {
        let basis = tangent_basis(&x, &mut rng);
        let mut improved = false;
        for b in &basis {
            for s in [step, -step] {
                let y = (x + s * b).normalize();
                let fy = f(&y);
                evaluations += 1;
                if fy < fx {
                    x = y;
                    fx = fy;
                    improved = true;
                    break;
                }
            }
            if improved {
                break;
            }
        }
        if improved {
            step *= 1.5;
        } else {
            step *= 0.5;
        }
        if fx == 0.0 {
            break;
        }
    }
    fx
}

/// Five random orthonormal vectors orthogonal to unit `x`.
fn tangent_basis(x: &Wrench, rng: &mut SplitMix64) -> Vec<Wrench> {
    let mut basis: Vec<Wrench> = Vec::with_capacity(5);
    while basis.len() < 5 {
        let mut v = Wrench::from_fn(|_, _| rng.normal());
        v -= v.dot(x) * x;
        for b in &basis {
            v -= v.dot(b) * b;
        }
        let n = v.norm();
        if n > 1e-6 {
            basis.push(v / n);
        }
    }
    basis
}

/// The fixed direction set of the search metric.
pub fn search_directions(n: usize) -> Vec<Wrench> {
    wrench_directions(n)
}
