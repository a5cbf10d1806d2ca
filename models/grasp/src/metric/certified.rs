//! Q1 with a certificate: `lower <= Q1 <= upper`, refined until the relative
//! gap is below a tolerance.
//!
//! The grasp's wrench set `W` is the convex hull of the contacts' discs of
//! unit-normal-force wrenches (quadratic friction cones), and
//! `Q1 = max(0, min_{|d| = 1} h_W(d))` with the support function
//! `h_W(d) = max_i h_i(d)` ([`WrenchSpace::support`]).
//!
//! - **Upper bound.** Every direction gives `h_W(d) >= Q1`; `upper` is the
//!   least value over the directions evaluated.
//! - **Lower bound.** Every polytope whose vertices are points of `W` lies
//!   inside `W`, so the radius of the ball around the origin inside it is at
//!   most Q1. The polytope starts from a regular polygon inscribed in each
//!   contact's disc and grows as in the expanding polytope algorithm (van
//!   den Bergen 2001): the support point of `W` in the normal of its
//!   nearest facet is added, and the support value there lowers `upper`.
//!   The first hull comes from Qhull (`hull.rs`); each step updates it in
//!   place (`polytope.rs`), and the finished surface is verified before its
//!   distances are used.
//!
//! `lower` is positive only for a set in force closure (a ball around the
//! origin inside `W`), and only above [`FORCE_CLOSURE_FLOOR`]: below it,
//! rounding decides whether the origin is inside, so a smaller certified
//! radius is reported as 0 (lowering a lower bound keeps it a bound). A
//! set is proved to be in no force closure, with `upper = 0`, by a
//! direction whose support is at most 0; a flat wrench set has one (its
//! normal).

use serde::{Deserialize, Serialize};

use super::hull::{hull, Hull};
use super::polytope::{Degenerate, Polytope};
use super::WrenchSpace;
use crate::math::directions::Wrench;
use crate::object::contact::Contact;

/// A certified bracket of Q1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Q1Bracket {
    /// At most Q1: the inradius of a polytope of points of the wrench set
    /// (0 without a certificate of force closure).
    pub lower: f64,
    /// At least Q1: the least support value over the directions evaluated.
    pub upper: f64,
}

impl Q1Bracket {
    /// The relative gap `(upper - lower) / upper` (0 when both are 0; 1 when
    /// only the lower bound is 0).
    pub fn gap(&self) -> f64 {
        if self.upper <= 0.0 {
            0.0
        } else {
            ((self.upper - self.lower) / self.upper).max(0.0)
        }
    }

    /// Whether the set is proved to be in force closure (`lower > 0`, which
    /// [`WrenchSpace::q1_certified`] reports only above
    /// [`FORCE_CLOSURE_FLOOR`]).
    pub fn in_force_closure(&self) -> bool {
        self.lower > 0.0
    }
}

/// How far to refine a [`Q1Bracket`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Q1Options {
    /// Stop once the relative gap is at most this.
    pub tolerance: f64,
    /// Or once `upper - lower` is at most this (Q1 is in units of the
    /// unit-normal-force wrench; a set whose upper bound is at most this
    /// has no force closure worth the name, and its lower bound stays 0
    /// unless it is proven positive).
    pub absolute_tolerance: f64,
    /// Edges of the polygon first inscribed in each friction disc.
    pub initial_edges: usize,
    /// Most points of the inner polytope (the cap on the work).
    pub max_points: usize,
}

impl Default for Q1Options {
    fn default() -> Self {
        Q1Options {
            tolerance: DEFAULT_Q1_TOLERANCE,
            absolute_tolerance: 1e-6,
            initial_edges: 3,
            max_points: 160,
        }
    }
}

/// The default relative gap of a certified Q1.
pub const DEFAULT_Q1_TOLERANCE: f64 = 1e-3;

/// The least certified Q1 that counts as force closure, in units of the
/// unit-normal-force wrench (forces of norm 1, torques scaled by the
/// metric's `lambda`, so a good grasp's Q1 is of order 0.1). A wrench
/// set's rounding errors are of order 1e-16 of its size, so a ball of
/// radius 1e-9 around the origin is far above them; a smaller one is
/// not trusted, and such a set is reported as in no force closure.
pub const FORCE_CLOSURE_FLOOR: f64 = 1e-9;

/// New hulls from scratch when the incremental one loses its conditioning.
const MAX_REBUILDS: usize = 4;

/// Iterations of the search for a separating direction.
const SEPARATION_STEPS: usize = 256;

/// Below this share of `|a|`, the tangential part of `a = G' d` is rounding
/// noise and the disc's centre stands for its support point (its value is
/// then below the support by at most `mu` times this share).
const TANGENT_FLOOR: f64 = 1e-9;

/// A facet whose support point lies within this of its plane (relative to
/// the support value) adds nothing.
const NEW_POINT_MARGIN: f64 = 1e-12;

impl WrenchSpace {
    /// The wrench of contact `c` under force `f`: `[f ; lambda (p - c) x f]`.
    fn wrench(&self, contact: &Contact, force: &nalgebra::Vector3<f64>) -> Wrench {
        let torque = self.lambda * (contact.point - self.centroid).cross(force);
        Wrench::new(force.x, force.y, force.z, torque.x, torque.y, torque.z)
    }

    /// The point of contact `c`'s disc of unit-normal-force wrenches that
    /// maximises `d.w`, with the support value `a.n + mu |a_t|` (possibly
    /// negative), `a = G' d`. The tangent direction is projected onto the
    /// disc's plane twice: when `a` is nearly along the normal, one
    /// projection leaves rounding noise that is not tangent.
    fn support_point(&self, contact: &Contact, d: &Wrench) -> (f64, Wrench) {
        let force = nalgebra::Vector3::new(d[0], d[1], d[2]);
        let torque = nalgebra::Vector3::new(d[3], d[4], d[5]);
        let a = force + self.lambda * torque.cross(&(contact.point - self.centroid));
        let n = contact.inward_normal;
        let along = a.dot(&n);
        let mut tangential = a - along * n;
        let value = along + self.mu * tangential.norm();
        tangential -= tangential.dot(&n) * n;
        let length = tangential.norm();
        let f = if self.mu > 0.0 && length > TANGENT_FLOOR * a.norm() {
            n + self.mu / length * tangential
        } else {
            n
        };
        (value, self.wrench(contact, &f))
    }

    /// The support of the grasp's discs in `d` without the clamp at 0, with
    /// the point that attains it.
    fn grasp_support_point(&self, contacts: &[Contact], d: &Wrench) -> (f64, Wrench) {
        contacts.iter().map(|c| self.support_point(c, d)).fold(
            (f64::NEG_INFINITY, Wrench::zeros()),
            |best, s| {
                if s.0 > best.0 {
                    s
                } else {
                    best
                }
            },
        )
    }

    /// `m` points evenly around contact `c`'s friction disc (its centre
    /// alone without friction).
    fn disc_polygon(&self, contact: &Contact, m: usize) -> Vec<Wrench> {
        let n = contact.inward_normal;
        if self.mu == 0.0 {
            return vec![self.wrench(contact, &n)];
        }
        let (u, v) = crate::math::rotation::perpendiculars(&n);
        (0..m.max(3))
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / m.max(3) as f64;
                let f = n + self.mu * (angle.cos() * u + angle.sin() * v);
                self.wrench(contact, &f)
            })
            .collect()
    }

    /// Q1 of `contacts` between certified bounds.
    ///
    /// ```
    /// use mixcone_grasp::metric::Q1Options;
    /// use mixcone_grasp::{Contact, WrenchSpace};
    /// use nalgebra::{Point3, Vector3};
    /// // two opposite contacts never resist the torque about their axis
    /// let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.5).unwrap();
    /// let c = |x: f64| Contact { point: Point3::new(x, 0.0, 0.0), inward_normal: Vector3::new(-x, 0.0, 0.0) };
    /// let q = ws.q1_certified(&[c(1.0), c(-1.0)], &Q1Options::default());
    /// assert!(q.lower == 0.0 && q.upper < 1e-12);
    /// ```
    pub fn q1_certified(&self, contacts: &[Contact], options: &Q1Options) -> Q1Bracket {
        let points: Vec<Wrench> = contacts
            .iter()
            .flat_map(|c| self.disc_polygon(c, options.initial_edges))
            .collect();
        let mut bracket = Q1Bracket {
            lower: 0.0,
            upper: f64::INFINITY,
        };
        if points.is_empty() {
            bracket.upper = 0.0;
            return bracket;
        }
        let built = Polytope::of_points(points.clone());
        let mut polytope = match built {
            Some(polytope) => polytope,
            None => match hull(&points) {
                Hull::Flat(normal) => {
                    // W's affine hull is the points': every disc is spanned by its polygon
                    let (value, _) = self.grasp_support_point(contacts, &normal);
                    bracket.upper = value.max(0.0);
                    return bracket;
                }
                Hull::Failed => return self.without_hull(contacts, bracket, &points),
                Hull::Facets(simplices) => match Polytope::new(points.clone(), &simplices) {
                    Some(polytope) => polytope,
                    None => return self.without_hull(contacts, bracket, &points),
                },
            },
        };
        let mut separation_tried = false;
        let mut rebuilds = 0;
        while let Some(nearest) = polytope.nearest() {
            if nearest.distance <= 0.0 && !separation_tried {
                // the origin is not inside the inner polytope: look for a
                // direction that separates it from the whole wrench set
                separation_tried = true;
                if let Some(upper) = self.separation(contacts, polytope.points()) {
                    bracket.upper = bracket.upper.min(upper);
                }
            }
            let (value, point) = self.grasp_support_point(contacts, &nearest.normal);
            bracket.upper = bracket.upper.min(value.max(0.0));
            if bracket.upper <= 0.0 {
                return Q1Bracket {
                    lower: 0.0,
                    upper: 0.0,
                };
            }
            let provisional = Q1Bracket {
                lower: nearest.distance.max(0.0),
                upper: bracket.upper,
            };
            let beyond = value > nearest.distance + NEW_POINT_MARGIN * value.abs().max(1.0);
            if provisional.gap() <= options.tolerance
                || provisional.upper - provisional.lower <= options.absolute_tolerance
                || polytope.points().len() >= options.max_points
                || !beyond
            {
                break;
            }
            match polytope.add(nearest.id, point) {
                Ok(true) => {}
                Ok(false) => break,
                Err(Degenerate) => {
                    // the update lost its conditioning: the hull anew, from
                    // all the points (the new one among them)
                    rebuilds += 1;
                    match rebuilt(polytope.points()) {
                        Some(fresh) if rebuilds <= MAX_REBUILDS => polytope = fresh,
                        _ => break,
                    }
                }
            }
        }
        let lower = certified_lower(&polytope).min(bracket.upper);
        bracket.lower = if lower > FORCE_CLOSURE_FLOOR {
            lower
        } else {
            0.0
        };
        bracket
    }

    /// Without a hull: no lower bound, and the upper bound from a search for
    /// a separating direction and from the points' own directions.
    fn without_hull(
        &self,
        contacts: &[Contact],
        mut bracket: Q1Bracket,
        points: &[Wrench],
    ) -> Q1Bracket {
        if let Some(upper) = self.separation(contacts, points) {
            bracket.upper = bracket.upper.min(upper);
        }
        self.finish_upper(contacts, bracket, points)
    }

    /// A direction whose support over the wrench set is at most 0, when
    /// Gilbert's minimum-norm iteration (Frank-Wolfe with exact line search
    /// over the support points of the discs) finds one within its budget:
    /// it proves that the set is in no force closure. Returns the least
    /// support value it saw, clamped at 0 (an upper bound on Q1).
    fn separation(&self, contacts: &[Contact], points: &[Wrench]) -> Option<f64> {
        let mut x = *points.iter().min_by(|a, b| a.norm().total_cmp(&b.norm()))?;
        let mut least = f64::INFINITY;
        for _ in 0..SEPARATION_STEPS {
            let norm = x.norm();
            if norm <= 0.0 {
                break;
            }
            let d = -x / norm;
            let (value, s) = self.grasp_support_point(contacts, &d);
            least = least.min(value.max(0.0));
            if value <= 0.0 {
                return Some(0.0);
            }
            // the step towards the support point that most shortens x
            let step = s - x;
            let length2 = step.norm_squared();
            if length2 <= 0.0 {
                break;
            }
            let gamma = (-x.dot(&step) / length2).clamp(0.0, 1.0);
            if gamma == 0.0 {
                break;
            }
            x += gamma * step;
        }
        least.is_finite().then_some(least)
    }

    /// Without a hull: the upper bound from the coordinate directions and
    /// the points' own directions (the lower bound stays as it is).
    fn finish_upper(
        &self,
        contacts: &[Contact],
        mut bracket: Q1Bracket,
        points: &[Wrench],
    ) -> Q1Bracket {
        for p in points {
            let norm = p.norm();
            if norm > 0.0 {
                let (value, _) = self.grasp_support_point(contacts, &(-p / norm));
                bracket.upper = bracket.upper.min(value.max(0.0));
            }
        }
        if !bracket.upper.is_finite() {
            bracket.upper = self.q1_on(contacts, &crate::math::directions::wrench_directions(64));
        }
        bracket
    }
}

/// The polytope of `points` through a new hull, if it has one.
fn rebuilt(points: &[Wrench]) -> Option<Polytope> {
    match hull(points) {
        Hull::Facets(simplices) => Polytope::new(points.to_vec(), &simplices),
        _ => None,
    }
}

/// The radius of a ball around the origin inside `polytope`: from its own
/// surface when that verifies, else from a new hull of its points (0
/// without a certificate).
fn certified_lower(polytope: &Polytope) -> f64 {
    if let Some(radius) = polytope.certified_radius() {
        return radius;
    }
    match hull(polytope.points()) {
        Hull::Facets(simplices) => simplices
            .iter()
            .map(|s| s.distance)
            .fold(f64::INFINITY, f64::min)
            .max(0.0),
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Vector3};

    fn random_contact(rng: &mut crate::math::rng::SplitMix64) -> Contact {
        let p = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
        let n = (-p + 0.3 * Vector3::new(rng.normal(), rng.normal(), rng.normal())).normalize();
        Contact {
            point: Point3::from(p),
            inward_normal: n,
        }
    }

    /// A support point is a point of its contact's disc: its force is the
    /// normal plus a tangent of length at most mu, its torque the force's
    /// moment; and no direction sees it above that direction's support.
    fn in_disc(ws: &WrenchSpace, c: &Contact, w: &Wrench) -> bool {
        let f = Vector3::new(w[0], w[1], w[2]);
        let t = f - c.inward_normal;
        let torque = Vector3::new(w[3], w[4], w[5]);
        t.dot(&c.inward_normal).abs() < 1e-12
            && t.norm() <= ws.mu * (1.0 + 1e-12)
            && (torque - ws.lambda * (c.point - ws.centroid).cross(&f)).norm() < 1e-12
    }

    #[test]
    fn support_points_are_in_their_disc() {
        let mut rng = crate::math::rng::SplitMix64::new(11);
        let ws = WrenchSpace::new(Point3::new(0.05, -0.02, 0.0), 1.0, 0.97).unwrap();
        for _ in 0..2000 {
            let c = random_contact(&mut rng);
            let d = Wrench::from_fn(|_, _| rng.normal()).normalize();
            let (_, w) = ws.support_point(&c, &d);
            assert!(in_disc(&ws, &c, &w));
            let d2 = Wrench::from_fn(|_, _| rng.normal()).normalize();
            let (h2, _) = ws.support_point(&c, &d2);
            assert!(d2.dot(&w) <= h2 + 1e-12);
        }
    }

    /// When `G' d` is nearly along the normal, the tangent is rounding
    /// noise; the support point must still be in the disc.
    #[test]
    fn a_direction_along_the_normal_keeps_the_support_point_in_the_disc() {
        let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.97).unwrap();
        let c = Contact {
            point: Point3::new(0.437, -0.453, -0.734),
            inward_normal: Vector3::new(-0.899, 0.365, 0.241).normalize(),
        };
        // a pure force along the normal, nudged by a part in a millionth of rounding
        for nudge in [0.0, 1e-17, 1e-15, 1e-13] {
            let n = c.inward_normal;
            let d = Wrench::new(n.x + nudge, n.y, n.z - nudge, 0.0, 0.0, 0.0);
            let (value, w) = ws.support_point(&c, &d);
            assert!(in_disc(&ws, &c, &w), "nudge {nudge}: {w:?}");
            assert!((value - d.dot(&ws.wrench(&c, &n))).abs() < 1e-9);
        }
    }

    #[test]
    fn the_bracket_is_ordered_on_random_sets() {
        let mut rng = crate::math::rng::SplitMix64::new(3);
        for trial in 0..60 {
            let ws = WrenchSpace::new(
                Point3::new(0.05, -0.02, 0.0),
                1.0,
                0.1 + 0.9 * rng.uniform(),
            )
            .unwrap();
            let contacts: Vec<Contact> = (0..3 + trial % 3)
                .map(|_| random_contact(&mut rng))
                .collect();
            let q = ws.q1_certified(&contacts, &Q1Options::default());
            assert!(q.lower <= q.upper, "trial {trial}: {q:?}");
        }
    }
}
