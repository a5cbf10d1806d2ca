//! Lazy collision constraints (Section IV-F, Eqs. 9-10 of Liu et al.).
//!
//! After a solve, exact queries with parry between the moved object's convex
//! parts and every link that is not a fingertip link, and between links of
//! different fingers, give the deepest penetration of each colliding pair:
//! witness points `a` (object or first link) and `b` (second link) and the
//! depth `D`. For a pair seen the first time, `S` separating directions
//! `s_k` (a fixed, well-spread set) are chosen through an SOS1 over weights
//! `gamma_k` (`ceil(log2 S)` binaries once encoded); every collision of the
//! pair then adds `s_k'(A) + D <= s_k'(B) + (1 - gamma_k) M` for all `k`,
//! where `A` and `B` are the witness points as the model moves them (`R a + t`
//! for the object, the grid interpolation of the link pose for a link). `M`
//! comes from the workspace bounds.
//!
//! The interpolated witness points are not the exact ones: an answer whose
//! exact links collide can have its model's points apart, and then meets
//! these rows as it stands. [`CollisionRows::add_beyond_model_error`] asks
//! for `D + e` instead, `e` the distance of the model's two points from the
//! exact ones at that answer, which the answer then violates (the
//! separation the rows can see is at most `D + e` in every direction).

use std::collections::HashMap;

use mixcone::{Constraint, LinExpr, Var, VarDef};
use nalgebra::{Point3, Vector3};

use crate::error::GraspError;
use crate::hand::collision::{Hit, Pair};
use crate::hand::configuration::Configuration;
use crate::hand::gripper::{Gripper, Kinematics};
use crate::ik::model::IkModel;
use crate::math::directions::sphere_directions;

/// The lazy rows' state: one SOS1 of direction weights per pair seen.
pub struct CollisionRows {
    directions: Vec<Vector3<f64>>,
    weights: HashMap<Pair, Vec<Var>>,
    /// Rows added so far (one per direction per collision).
    pub rows: usize,
}

impl CollisionRows {
    /// `s` separating directions (default 8), well spread on the sphere; at
    /// least one (callers refuse `s = 0` as an input error).
    pub fn new(s: usize) -> CollisionRows {
        CollisionRows {
            directions: sphere_directions(s.max(1)),
            weights: HashMap::new(),
            rows: 0,
        }
    }

    /// Pairs with their direction weights (each pair's binaries are added once).
    pub fn pairs(&self) -> usize {
        self.weights.len()
    }

    /// A start for the model after new rows: `values` (the last solution)
    /// with every new pair's weight on its first direction. The solve drops
    /// it when it violates the new rows, which it does where the pair
    /// collided; it keeps the binaries of the pairs that did not.
    pub fn extend_start(&self, mut values: Vec<f64>, num_vars: usize) -> Vec<f64> {
        values.resize(num_vars, 0.0);
        for g in self.weights.values() {
            if g.iter().all(|v| values[v.index()] == 0.0) {
                values[g[0].index()] = 1.0;
            }
        }
        values
    }

    /// A link point `b` (in link `l`'s frame) as the model moves it: the
    /// interpolation over the finger's grid of its pose, or the fixed pose of
    /// a link on no finger. Returns the expressions and a bound on their size.
    fn link_point(
        ik: &IkModel,
        gripper: &Gripper,
        l: usize,
        b: &Point3<f64>,
    ) -> Result<(Vec<LinExpr>, f64), GraspError> {
        let finger =
            (0..gripper.fingertips.len()).find(|&f| gripper.finger_chain(f).contains(&l) && l != 0);
        let grid = finger.and_then(|f| ik.finger_grids[f].1.as_ref().map(|g| (f, g)));
        match grid {
            None => {
                let p = gripper.forward(&ik.mid)?.links[l] * b;
                Ok((
                    (0..3).map(|c| LinExpr::from(p[c])).collect(),
                    p.coords.norm(),
                ))
            }
            Some((f, g)) => {
                let dofs = &ik.finger_grids[f].0;
                let mut bound: f64 = 0.0;
                let mut exprs = vec![LinExpr::new(); 3];
                for (idx, w) in g.points() {
                    let coords = g.coordinates(&idx).expect("a grid point");
                    let mut q = ik.mid.clone();
                    for (&d, &c) in dofs.iter().zip(&coords) {
                        q[d] = c;
                    }
                    let p = gripper.forward(&q)?.links[l] * b;
                    bound = bound.max(p.coords.norm());
                    for c in 0..3 {
                        exprs[c] += p[c] * w;
                    }
                }
                Ok((exprs, bound))
            }
        }
    }

    /// Adds the rows of Eqs. 9-10 for one hit to the model, with the hit's
    /// depth `D` as the separation they ask for.
    pub fn add(
        &mut self,
        ik: &mut IkModel,
        gripper: &Gripper,
        hit: &Hit,
    ) -> Result<(), GraspError> {
        self.add_with_margin(ik, gripper, hit, None).map(|_| ())
    }

    /// [`CollisionRows::add`] for a hit the model does not see: the MICP's
    /// answer `values`, whose exact configuration (link poses `kin`, object
    /// pose `rotation`, `translation`) collides, already meets the hit's rows
    /// because the model's interpolated witness points are apart where the
    /// exact ones penetrate. The rows then ask for the separation `D + e`,
    /// where `e` is how far the model's two witness points lie from the exact
    /// ones at that answer, so that they cut it off. Returns `e`.
    pub fn add_beyond_model_error(
        &mut self,
        ik: &mut IkModel,
        gripper: &Gripper,
        hit: &Hit,
        at: &ExactPose<'_>,
    ) -> Result<f64, GraspError> {
        self.add_with_margin(ik, gripper, hit, Some(at))
    }

    /// The rows of one hit, asking for its depth plus the model's error at
    /// `at` when given; returns that error (0 without `at`).
    fn add_with_margin(
        &mut self,
        ik: &mut IkModel,
        gripper: &Gripper,
        hit: &Hit,
        at: Option<&ExactPose<'_>>,
    ) -> Result<f64, GraspError> {
        let err = GraspError::model("collision rows");
        // the first body: the object's point R a + t, or the first link's point
        let (first, first_bound) = match hit.pair {
            Pair::LinkObject { .. } => {
                let e: Vec<LinExpr> = (0..3)
                    .map(|c| {
                        (0..3)
                            .map(|j| hit.a[j] * ik.r[c][j].clone())
                            .sum::<LinExpr>()
                            + ik.t[c]
                    })
                    .collect();
                (e, hit.a.coords.norm() + 3f64.sqrt() * ik.span)
            }
            Pair::LinkLink { a: (la, _), .. } => Self::link_point(ik, gripper, la, &hit.a)?,
        };
        let second_link = match hit.pair {
            Pair::LinkObject { link, .. } => link,
            Pair::LinkLink { b: (lb, _), .. } => lb,
        };
        let (second, second_bound) = Self::link_point(ik, gripper, second_link, &hit.b)?;
        let error = at.map_or(0.0, |pose| {
            let (exact_first, exact_second) = pose.witnesses(hit);
            let model =
                |e: &[LinExpr]| Point3::from(Vector3::from_fn(|c, _| e[c].value(pose.values)));
            (model(&first) - exact_first).norm() + (model(&second) - exact_second).norm()
        });
        let depth = hit.depth + error;
        let big_m = first_bound + second_bound + depth;
        let s = self.directions.len();
        let gammas = match self.weights.get(&hit.pair) {
            Some(g) => g.clone(),
            None => {
                let g = ik
                    .model
                    .add_vars(s, VarDef::continuous().bounds(0.0, 1.0))
                    .map_err(err)?;
                let total: LinExpr = g.iter().map(|&v| LinExpr::from(v)).sum();
                ik.model.add(total.equals(1.0)).map_err(err)?;
                ik.model
                    .add(Constraint::sos1(
                        g.clone(),
                        (1..=s).map(|k| k as f64).collect::<Vec<f64>>(),
                    ))
                    .map_err(err)?;
                self.weights.insert(hit.pair, g.clone());
                g
            }
        };
        for (k, dir) in self.directions.iter().enumerate() {
            // s'(A) + D <= s'(B) + (1 - gamma) M
            let lhs: LinExpr = (0..3)
                .map(|c| dir[c] * (first[c].clone() - second[c].clone()))
                .sum();
            ik.model
                .add((lhs + big_m * gammas[k]).leq(big_m - depth))
                .map_err(err)?;
            self.rows += 1;
        }
        Ok(error)
    }
}

/// An MICP answer and its exact configuration, where the model's witness
/// points are compared with the exact ones.
pub struct ExactPose<'a> {
    /// The MICP's values.
    pub values: &'a [f64],
    /// The configuration they stand for ([`IkModel::configuration`]).
    pub configuration: &'a Configuration,
    /// Forward kinematics at its joints.
    pub kin: &'a Kinematics,
}

impl ExactPose<'_> {
    /// A hit's two witness points where the exact configuration puts them.
    fn witnesses(&self, hit: &Hit) -> (Point3<f64>, Point3<f64>) {
        let c = self.configuration;
        match hit.pair {
            Pair::LinkObject { link, .. } => (
                c.rotation * hit.a + c.translation,
                self.kin.links[link] * hit.b,
            ),
            Pair::LinkLink {
                a: (la, _),
                b: (lb, _),
            } => (self.kin.links[la] * hit.a, self.kin.links[lb] * hit.b),
        }
    }
}
