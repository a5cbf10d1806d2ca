//! The rows both IK formulations share (Liu et al.'s and Dai et al.'s):
//! the translation within reach, the fingertip on its target point (Eq. 4)
//! or inside a bounding sphere (Eq. 6), and the fingertip normal inside a
//! normal cone (Eq. 7 at a leaf, Eq. 8 above). Each takes the rotated
//! target (`R p`, `R m`) as expressions, so it serves any model of `R`.

use mixcone::{Constraint, LinExpr, Model, Var, VarDef};

use crate::error::GraspError;

/// The object's translation `t`, each coordinate within `[-span, span]`
/// (`span`: the targets' distance from the object's origin plus the
/// fingertips' reach from the palm, so no solution is cut off).
pub(crate) fn translation(m: &mut Model, span: f64) -> Result<[Var; 3], GraspError> {
    let mut add = |c: usize| {
        m.add_var(
            VarDef::continuous()
                .bounds(-span, span)
                .named(format!("t{c}")),
        )
        .map_err(GraspError::model("IK model"))
    };
    Ok([add(0)?, add(1)?, add(2)?])
}

/// `tip - R p - t`, three expressions.
fn offset(tip: &[LinExpr], rotated: &[LinExpr], t: &[Var; 3]) -> Vec<LinExpr> {
    (0..3)
        .map(|c| tip[c].clone() - rotated[c].clone() - t[c])
        .collect()
}

/// Eq. 4: finger `f`'s tip on its target point, `tip = R p + t`.
pub(crate) fn tip_on_point(
    m: &mut Model,
    f: usize,
    tip: &[LinExpr],
    rotated_point: &[LinExpr],
    t: &[Var; 3],
) -> Result<(), GraspError> {
    let err = GraspError::model("IK model");
    for (c, d) in offset(tip, rotated_point, t).into_iter().enumerate() {
        m.add_named(format!("finger{f}_position{c}"), d.equals(0.0))
            .map_err(err)?;
    }
    Ok(())
}

/// Eq. 6: finger `f`'s tip inside bounding sphere `k` of its node,
/// `||tip - R c - t||^2 <= r` (`radius2` is `r`).
pub(crate) fn tip_in_sphere(
    m: &mut Model,
    (f, k): (usize, usize),
    tip: &[LinExpr],
    rotated_centre: &[LinExpr],
    t: &[Var; 3],
    radius2: f64,
) -> Result<(), GraspError> {
    m.add_named(
        format!("finger{f}_sphere{k}"),
        Constraint::soc(radius2.sqrt(), offset(tip, rotated_centre, t)),
    )
    .map_err(GraspError::model("IK model"))?;
    Ok(())
}

/// Eqs. 7 and 8: the tip normal inside a cone about the rotated axis,
/// `||n_tip - R m||^2 <= eps`, as the constraint `name`.
pub(crate) fn normal_in_cone(
    m: &mut Model,
    name: String,
    normal: &[LinExpr],
    rotated_axis: &[LinExpr],
    eps: f64,
) -> Result<(), GraspError> {
    let diff: Vec<LinExpr> = (0..3)
        .map(|c| normal[c].clone() - rotated_axis[c].clone())
        .collect();
    m.add_named(name, Constraint::soc(eps.sqrt(), diff))
        .map_err(GraspError::model("IK model"))?;
    Ok(())
}
