//! The frame invariant of three contacts, for [`crate::reach::joint`]: each
//! inward normal written in the orthonormal frame of the three points.
//!
//! The pairwise invariants of [`crate::reach::pair`] fix a normal only
//! through its angles to the lines towards the other contacts. Two such
//! angles leave two directions, mirror images through the plane of the
//! points, and their tolerances add up to a region of directions wider than
//! the normal threshold's cone. The frame of three points (`e1` from the
//! first towards the second, `e3` normal to their plane, `e2 = e3 x e1`)
//! turns with a rigid motion, so a normal's coordinates in it are invariant:
//! they settle both the side of the plane and the full cone.
//!
//! Soundness: when each point moves by at most `m_i`, the edges `u` and `w`
//! from the first point move by at most `du = m_0 + m_1` and
//! `dw = m_0 + m_2`, so `e1` turns at most `asin(du / |u|)` and `e3` at most
//! `asin((du |w| + (|u| + du) dw) / |u x w|)`. With `c1` and `c3` their
//! chords, `e2` moves by at most `c1 + c3`, and the coordinates of any unit
//! vector by at most `sqrt(c1^2 + c3^2 + (c1 + c3)^2)`: a chord, hence an
//! angle [`frame_turn`]. A frame that may degenerate (a point moving across
//! the line of the other two) turns by up to pi, and the test passes.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Point3, Vector3};

use crate::reach::region::{
    rough_angle, rough_asin_above, turn_of_line, ContactRegion, ROUGH_ANGLE_ERROR,
};

/// Three regions of a joint reach test, with their
/// normals' axes in the frame of their centres.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RegionTriple {
    /// The fingers: the frame's origin, the end of its first axis, the
    /// point that fixes its plane (the first two span the longest edge).
    fingers: [usize; 3],
    /// The regions' axes in the frame of their centres.
    axes: [Vector3<f64>; 3],
    /// The regions' radii and cone angles.
    radius: [f64; 3],
    angle: [f64; 3],
    /// `|u|`, `|w|` and `|u x w|` of the centres (module doc).
    u: f64,
    w: f64,
    cross: f64,
}

/// The tips of one box of the joint bisection: at its centre, with how far
/// each may move and turn within it, and the position slack of an exact
/// answer.
pub(crate) struct TipBounds<'a> {
    pub(crate) points: &'a [Point3<f64>],
    pub(crate) normals: &'a [Vector3<f64>],
    pub(crate) moves: &'a [f64],
    pub(crate) turns: &'a [f64],
    pub(crate) slack: f64,
}

/// The frame of points `a`, `b`, `c` as the rows of a matrix (module doc),
/// with `|b - a|`, `|c - a|` and `|(b - a) x (c - a)|`; `None` when the
/// points are on a line.
fn frame(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> Option<(Matrix3<f64>, [f64; 3])> {
    let (u, w) = (b - a, c - a);
    let x = u.cross(&w);
    let lengths = [u.norm(), w.norm(), x.norm()];
    if lengths.iter().any(|&l| l <= 0.0 || !l.is_finite()) {
        return None;
    }
    let e1 = u / lengths[0];
    let e3 = x / lengths[2];
    let e2 = e3.cross(&e1);
    Some((
        Matrix3::from_rows(&[e1.transpose(), e2.transpose(), e3.transpose()]),
        lengths,
    ))
}

/// The chord of the angle `a` on the unit circle.
fn chord(a: f64) -> f64 {
    2.0 * (0.5 * a.min(PI)).sin()
}

/// How far (an angle) the coordinates of a unit vector in the frame of
/// three points can move when the points move: `u = |b - a|`,
/// `w = |c - a|`, `cross = |(b - a) x (c - a)|`, and the edges move by at
/// most `du` and `dw` (module doc); pi when the frame may degenerate.
///
/// ```
/// use mixcone_grasp::reach::triple::frame_turn;
/// // a right triangle of 5 cm legs whose corners move by 0.1 mm each
/// let turn = frame_turn(0.05, 0.05, 0.0025, 2e-4, 2e-4);
/// assert!(turn > 0.0 && turn < 0.02);
/// // a corner that may cross the opposite edge: no bound
/// assert_eq!(frame_turn(0.05, 0.05, 0.0025, 0.1, 0.1), std::f64::consts::PI);
/// ```
pub fn frame_turn(u: f64, w: f64, cross: f64, du: f64, dw: f64) -> f64 {
    let first = turn_of_line(du, u);
    let third = turn_of_line(du * w + (u + du) * dw, cross);
    if first >= PI || third >= PI {
        return PI;
    }
    let (c1, c3) = (chord(first), chord(third));
    let c = (c1 * c1 + c3 * c3 + (c1 + c3) * (c1 + c3)).sqrt();
    if c >= 2.0 {
        PI
    } else {
        (2.0 * rough_asin_above(0.5 * c)).min(PI)
    }
}

/// Every triple of `regions` whose centres span a plane.
pub(crate) fn region_triples(regions: &[ContactRegion]) -> Vec<RegionTriple> {
    let k = regions.len();
    let mut triples = Vec::new();
    for i in 0..k {
        for j in i + 1..k {
            for l in j + 1..k {
                if let Some(t) = RegionTriple::new(regions, [i, j, l]) {
                    triples.push(t);
                }
            }
        }
    }
    triples
}

impl RegionTriple {
    /// The triple of regions `members`, its frame along their centres'
    /// longest edge; `None` when the centres are on a line.
    fn new(regions: &[ContactRegion], members: [usize; 3]) -> Option<RegionTriple> {
        let d = |a: usize, b: usize| (regions[a].centre - regions[b].centre).norm();
        let [i, j, l] = members;
        let fingers = [[i, j, l], [j, l, i], [l, i, j]]
            .into_iter()
            .max_by(|x, y| d(x[0], x[1]).total_cmp(&d(y[0], y[1])))
            .expect("three edges");
        let r = fingers.map(|f| &regions[f]);
        let (f, [u, w, cross]) = frame(&r[0].centre, &r[1].centre, &r[2].centre)?;
        Some(RegionTriple {
            fingers,
            axes: r.map(|x| f * x.axis),
            radius: r.map(|x| x.radius),
            angle: r.map(|x| x.angle),
            u,
            w,
            cross,
        })
    }

    /// Whether the tips at a box's centre, moving and turning within it,
    /// may match this triple: each tip's normal in the frame of the three
    /// tips within its turn, the frame's turn and the region's cone of the
    /// region's axis in the frame of the centres.
    pub(crate) fn holds(&self, tips: &TipBounds) -> bool {
        let [a, b, c] = self.fingers;
        let moved = |s: usize, f: usize| tips.moves[f] + tips.slack + self.radius[s];
        let (du, dw) = (moved(0, a) + moved(1, b), moved(0, a) + moved(2, c));
        let slack = frame_turn(self.u, self.w, self.cross, du, dw);
        if slack >= PI {
            return true;
        }
        let Some((f, _)) = frame(&tips.points[a], &tips.points[b], &tips.points[c]) else {
            return true;
        };
        let tol = 1e-9 + ROUGH_ANGLE_ERROR;
        self.fingers.iter().enumerate().all(|(s, &finger)| {
            let n = f * tips.normals[finger];
            rough_angle(&n, &self.axes[s]) <= tips.turns[finger] + slack + self.angle[s] + tol
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rng::SplitMix64 as Rng;
    use crate::reach::pair::angle;
    use nalgebra::{Rotation3, Unit};

    fn random_point(rng: &mut Rng, scale: f64) -> Point3<f64> {
        Point3::new(rng.normal(), rng.normal(), rng.normal()) * scale
    }

    /// The bound of [`frame_turn`] holds for random points moved by random
    /// amounts within it, and a rigid motion leaves the coordinates alone.
    #[test]
    fn the_frame_turns_within_its_bound() {
        let mut rng = Rng::new(3);
        for trial in 0..2000 {
            let p = [0; 3].map(|_| random_point(&mut rng, 0.05));
            let Some((f, [u, w, cross])) = frame(&p[0], &p[1], &p[2]) else {
                continue;
            };
            let m = [0; 3].map(|_| 0.01 * rng.uniform());
            let q: Vec<Point3<f64>> = p
                .iter()
                .zip(m)
                .map(|(x, mi)| {
                    let d = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
                    x + d * mi * rng.uniform().sqrt()
                })
                .collect();
            let bound = frame_turn(u, w, cross, m[0] + m[1], m[0] + m[2]);
            let Some((g, _)) = frame(&q[0], &q[1], &q[2]) else {
                assert!(
                    bound >= PI,
                    "trial {trial}: a degenerate frame within the bound"
                );
                continue;
            };
            let n = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
            assert!(
                angle(&(f * n), &(g * n)) <= bound + 1e-12,
                "trial {trial}: {} > {bound}",
                angle(&(f * n), &(g * n))
            );
        }
        let p = [0; 3].map(|_| random_point(&mut rng, 0.05));
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.2, 0.9));
        let r = Rotation3::from_axis_angle(&axis, 1.1);
        let t = Vector3::new(0.2, 0.1, -0.4);
        let moved = p.map(|x| r * x + t);
        let (f, _) = frame(&p[0], &p[1], &p[2]).unwrap();
        let (g, _) = frame(&moved[0], &moved[1], &moved[2]).unwrap();
        let n = Vector3::new(0.6, 0.0, 0.8);
        assert!((f * n - g * (r * n)).norm() < 1e-12);
    }

    /// Points on a line have no frame, and make no triple.
    #[test]
    fn collinear_centres_make_no_triple() {
        let region = |x: f64| ContactRegion {
            centre: Point3::new(x, 0.0, 0.0),
            radius: 0.0,
            axis: Vector3::z(),
            angle: 0.1,
        };
        assert!(region_triples(&[region(0.0), region(1.0), region(2.0)]).is_empty());
        let mut off = [region(0.0), region(1.0), region(2.0)];
        off[2].centre.y = 0.5;
        assert_eq!(region_triples(&off).len(), 1);
    }
}
