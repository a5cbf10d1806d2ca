//! Bounding volumes of KD-tree nodes (Appendix A): the minimal bounding
//! sphere of the points (Lemma 7.1) and the minimal cone of the normals
//! (Lemma 7.2), with the threshold eps'(X) that adds the user's eps.

use mixcone::{Constraint, LinExpr, Model, Status, VarDef};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::math::directions::sphere_directions;

/// A sphere `||x - center||^2 <= radius2`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sphere {
    /// The centre.
    pub center: Point3<f64>,
    /// The squared radius.
    pub radius2: f64,
}

/// A cone of unit vectors `||n - axis||^2 <= eps`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NormalCone {
    /// The unit axis.
    pub axis: Vector3<f64>,
    /// The squared chord radius (0 for one normal, 4 for the whole sphere).
    pub eps: f64,
}

/// The minimal bounding sphere of `points` (Lemma 7.1), an SOCP in the DSL
/// solved by the default registry (Clarabel): minimise `rho` subject to
/// `||c - p_j|| <= rho` — the lemma's problem with `r = rho^2`, the same
/// minimiser. The squared radius returned is `max_j ||c - p_j||^2` at the
/// solved centre, so the sphere contains every point exactly.
///
/// ```
/// use mixcone_grasp::bounding_sphere;
/// use nalgebra::Point3;
/// let s = bounding_sphere(&[Point3::new(-1.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 0.5, 0.0)]).unwrap();
/// assert!((s.radius2 - 1.0).abs() < 1e-6 && s.center.coords.norm() < 1e-4);
/// ```
pub fn bounding_sphere(points: &[Point3<f64>]) -> Result<Sphere, GraspError> {
    match points {
        [] => return Err(GraspError::input("bounding sphere", "no points")),
        [p] => {
            return Ok(Sphere {
                center: *p,
                radius2: 0.0,
            })
        }
        _ => {}
    }
    let what = "bounding sphere";
    let mut m = Model::new();
    let c: Vec<_> = (0..3)
        .map(|k| {
            m.add_var(
                VarDef::continuous()
                    .bounds(f64::NEG_INFINITY, f64::INFINITY)
                    .named(format!("c{k}")),
            )
        })
        .collect::<Result<_, _>>()
        .map_err(GraspError::model(what))?;
    let rho = m
        .add_var(VarDef::continuous().bounds(0.0, f64::INFINITY).named("rho"))
        .map_err(GraspError::model(what))?;
    for p in points {
        let diff: Vec<LinExpr> = (0..3).map(|k| c[k] - p[k]).collect();
        m.add(Constraint::soc(rho, diff))
            .map_err(GraspError::model(what))?;
    }
    m.minimize(rho).map_err(GraspError::model(what))?;
    let s = m.solve().map_err(GraspError::solve(what))?;
    if s.status != Status::Optimal {
        return Err(GraspError::Unproven {
            what: what.into(),
            status: s.status,
        });
    }
    let center = Point3::new(
        s.value(c[0]).unwrap_or(0.0),
        s.value(c[1]).unwrap_or(0.0),
        s.value(c[2]).unwrap_or(0.0),
    );
    let radius2 = points
        .iter()
        .map(|p| (p - center).norm_squared())
        .fold(0.0, f64::max);
    Ok(Sphere { center, radius2 })
}

/// The minimal cone around unit `normals` (Lemma 7.2).
///
/// Exact method instead of the paper's mixed-integer relaxation of
/// `||m|| = 1`: `||m - n_j||^2 = 2 - 2 m.n_j` for unit `m`, so the lemma
/// maximises `t = min_j m.n_j` over unit `m`. Its convex relaxation
/// `max t s.t. m.n_j >= t, ||m|| <= 1` (an SOCP in the DSL) has `t* >= 0`
/// (take `m = 0`); when `t* > 0` the optimal `m` has unit length (else
/// `m / ||m||` would raise `t`), so the relaxation is exact. When `t* = 0`
/// the normals lie in no open hemisphere and the cone is at least a
/// half-space: then `m` is the best of a dense direction set refined by a
/// local search (close to minimal, not proven minimal). Either way `eps = max_j ||m - n_j||^2` at the unit axis
/// found, so the cone contains every member normal.
///
/// ```
/// use mixcone_grasp::normal_cone;
/// use nalgebra::Vector3;
/// let a = Vector3::new(1.0, 0.0, 1.0).normalize();
/// let b = Vector3::new(-1.0, 0.0, 1.0).normalize();
/// let cone = normal_cone(&[a, b]).unwrap();
/// assert!((cone.axis - Vector3::z()).norm() < 1e-6);
/// assert!((cone.eps - (2.0 - 2f64.sqrt())).abs() < 1e-6);
/// ```
pub fn normal_cone(normals: &[Vector3<f64>]) -> Result<NormalCone, GraspError> {
    match normals {
        [] => return Err(GraspError::input("normal cone", "no normals")),
        [n] => {
            return Ok(NormalCone {
                axis: n.normalize(),
                eps: 0.0,
            })
        }
        _ => {}
    }
    let what = "normal cone";
    let mut model = Model::new();
    let m: Vec<_> = (0..3)
        .map(|k| {
            model.add_var(
                VarDef::continuous()
                    .bounds(-1.0, 1.0)
                    .named(format!("m{k}")),
            )
        })
        .collect::<Result<_, _>>()
        .map_err(GraspError::model(what))?;
    let t = model
        .add_var(VarDef::continuous().bounds(-1.0, 1.0).named("t"))
        .map_err(GraspError::model(what))?;
    for n in normals {
        let dot: LinExpr = (0..3).map(|k| n[k] * m[k]).sum();
        model
            .add((dot - t).geq(0.0))
            .map_err(GraspError::model(what))?;
    }
    model
        .add(Constraint::soc(1.0, m.iter().map(|&v| LinExpr::from(v))))
        .map_err(GraspError::model(what))?;
    model.maximize(t).map_err(GraspError::model(what))?;
    let s = model.solve().map_err(GraspError::solve(what))?;
    let relaxed = (s.status == Status::Optimal)
        .then(|| {
            let v = Vector3::new(
                s.value(m[0]).unwrap_or(0.0),
                s.value(m[1]).unwrap_or(0.0),
                s.value(m[2]).unwrap_or(0.0),
            );
            (s.objective.unwrap_or(0.0), v)
        })
        .filter(|(t, v)| *t > 1e-7 && v.norm() > 0.5);
    let axis = match relaxed {
        Some((_, v)) => v.normalize(),
        None => widest_open_axis(normals),
    };
    Ok(cone_at(axis, normals))
}

fn cone_at(axis: Vector3<f64>, normals: &[Vector3<f64>]) -> NormalCone {
    let eps = normals
        .iter()
        .map(|n| (n - axis).norm_squared())
        .fold(0.0, f64::max)
        .min(4.0);
    NormalCone { axis, eps }
}

/// The unit `m` maximising `min_j m.n_j` when that is at most 0: the best
/// five of 20000 spread directions (and the negated normals), each refined by
/// a pattern search over 16 tangent directions with a shrinking step.
fn widest_open_axis(normals: &[Vector3<f64>]) -> Vector3<f64> {
    let score = |m: &Vector3<f64>| {
        normals
            .iter()
            .map(|n| m.dot(n))
            .fold(f64::INFINITY, f64::min)
    };
    let mut starts: Vec<(f64, Vector3<f64>)> = sphere_directions(20_000)
        .into_iter()
        .chain(normals.iter().map(|n| -n))
        .map(|d| (score(&d), d))
        .collect();
    starts.sort_by(|a, b| b.0.total_cmp(&a.0));
    starts
        .iter()
        .take(5)
        .map(|&(s, d)| refine_axis(d, s, &score))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, d)| d)
        .unwrap_or_else(Vector3::z)
}

fn refine_axis(
    start: Vector3<f64>,
    value: f64,
    score: &dyn Fn(&Vector3<f64>) -> f64,
) -> (f64, Vector3<f64>) {
    let (mut best, mut best_score) = (start, value);
    let mut step = 0.02;
    let mut moves = 0;
    while step > 1e-10 && moves < 5_000 {
        moves += 1;
        let (u, v) = crate::math::rotation::perpendiculars(&best);
        let mut moved = false;
        for k in 0..16 {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            let cand = (best + step * (a.cos() * u + a.sin() * v)).normalize();
            let s = score(&cand);
            if s > best_score + 1e-15 {
                best = cand;
                best_score = s;
                moved = true;
                break;
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    (best_score, best)
}

/// eps'(X): the threshold of an internal KD-tree node's normal row
/// `||n_tip - R m||^2 <= eps'`, with `m` its cone's axis, that every leaf's
/// row `||n_tip - R n||^2 <= eps` below it implies:
/// `eps' = min(4, (sqrt(eps_X) + sqrt(eps))^2)`, with `eps_X` the cone's
/// squared chord (`||n - m||^2 <= eps_X` for every member's normal `n`).
///
/// Appendix A of Liu et al. adds the two half-angles, which is exact for
/// unit normals and a true rotation. In the MICP both are interpolated
/// (convex combinations over grids): `||R|| <= 1` and `||n_tip|| <= 1`, but
/// not equal. The triangle inequality `||n_tip - R m|| <= ||n_tip - R n|| +
/// ||R|| ||n - m||` still holds, so this eps' keeps the node's row a
/// relaxation of its leaves'. The cap 4 is `(||n_tip|| + ||R m||)^2`.
///
/// ```
/// use mixcone_grasp::eps_prime;
/// assert!((eps_prime(0.0, 0.05) - 0.05).abs() < 1e-12);
/// assert!((eps_prime(0.05, 0.05) - 0.2).abs() < 1e-12);
/// assert_eq!(eps_prime(4.0, 0.05), 4.0);
/// ```
pub fn eps_prime(cone_eps: f64, eps: f64) -> f64 {
    let chord = |e: f64| e.clamp(0.0, 4.0).sqrt();
    (chord(cone_eps) + chord(eps)).powi(2).min(4.0)
}
