//! The feasibility subproblem of outer approximation.
//!
//! When the conic subproblem with a master's integers fixed is infeasible,
//! tangent cuts at the master point alone may take many iterations to drive
//! the master off that assignment. Fletcher and Leyffer (*Solving mixed
//! integer nonlinear programs by outer approximation*, Math. Programming 66,
//! 1994) instead solve the subproblem with the conic constraints relaxed by
//! a common slack `sigma >= 0` and the slack minimised; tangent cuts at that
//! point exclude the assignment from every later master. Here each
//! second-order block `t >= ||y||` becomes `t + sigma >= ||y||`, and each
//! rotated block `2 u v >= ||w||^2` becomes `2 (u + sigma)(v + sigma) >= ||w||^2`;
//! the linear rows stay as they are (the master point meets them).

use mixcone_api::{ConeKind, CscMatrix, Sense, StandardForm};

/// The continuous relaxation of `form` with the slack column `sigma` (the
/// last column, `sigma >= 0`) added to every cone block and minimised.
pub(crate) fn feasibility_form(form: &StandardForm) -> StandardForm {
    let n = form.num_cols();
    let sigma = n;
    let mut f = form.clone();
    f.sense = Sense::Minimize;
    f.objective = vec![0.0; n + 1];
    f.objective[sigma] = 1.0;
    f.objective_constant = 0.0;
    f.col_lower.push(0.0);
    f.col_upper.push(f64::INFINITY);
    f.integer = vec![false; n + 1];
    f.sos.clear();
    f.branch_priority.clear();
    let rows: Vec<(usize, usize, f64)> = form.rows.triplets().collect();
    f.rows = CscMatrix::from_triplets(form.num_rows(), n + 1, &rows)
        .expect("the form's own entries, one column more");
    let mut cone: Vec<(usize, usize, f64)> = form.cones.matrix.triplets().collect();
    for (block, start) in form.cones.blocks.iter().zip(form.cones.block_starts()) {
        match block.kind {
            ConeKind::SecondOrder => cone.push((start, sigma, 1.0)),
            ConeKind::RotatedSecondOrder => {
                cone.push((start, sigma, 1.0));
                cone.push((start + 1, sigma, 1.0));
            }
        }
    }
    f.cones.matrix = CscMatrix::from_triplets(form.cones.offset.len(), n + 1, &cone)
        .expect("the form's own cone entries and one per block");
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use mixcone_api::{Backend, ConeBlock, ConeRows, SolveOptions, Status};
    use mixcone_clarabel::ClarabelBackend;

    #[test]
    fn the_slack_measures_how_far_the_cone_is_missed() {
        // ||(x - 3)|| <= 1 with x in [0, 1]: missed by 1 at x = 1
        let form = StandardForm {
            sense: Sense::Maximize,
            objective: vec![1.0],
            col_lower: vec![0.0],
            col_upper: vec![1.0],
            integer: vec![true],
            cones: ConeRows {
                matrix: CscMatrix::from_triplets(2, 1, &[(1, 0, 1.0)]).unwrap(),
                offset: vec![1.0, -3.0],
                blocks: vec![ConeBlock {
                    kind: ConeKind::SecondOrder,
                    dim: 2,
                }],
            },
            ..Default::default()
        };
        let clarabel = ClarabelBackend::default();
        let options = SolveOptions::default();
        assert_eq!(
            clarabel
                .solve(
                    &{
                        let mut r = form.clone();
                        r.integer = vec![false];
                        r
                    },
                    &options
                )
                .unwrap()
                .status,
            Status::Infeasible
        );
        let f = feasibility_form(&form);
        assert!(f.validate().is_ok());
        let s = clarabel.solve(&f, &options).unwrap();
        assert_eq!(s.status, Status::Optimal);
        assert!((s.objective.unwrap() - 1.0).abs() < 1e-6);
        let x = s.x.unwrap();
        assert!((x[0] - 1.0).abs() < 1e-5 && (x[1] - 1.0).abs() < 1e-5);
    }
}
