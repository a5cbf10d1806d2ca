//! Answers are checked against the original model before they are reported:
//! each row by its own size, and the backend's claims of infeasibility,
//! cutoff and bound where a cheap check can refute them.

use mixcone::{
    Backend, BackendError, Capabilities, Model, Solution, SolveOptions, StandardForm, Status,
};

/// Reports `status` with the point `x` (if any), its objective and `bound`.
struct Says {
    status: Status,
    x: Option<Vec<f64>>,
    bound: Option<f64>,
}

impl Backend for Says {
    fn name(&self) -> &str {
        "says"
    }
    fn capabilities(&self) -> Capabilities {
        Capabilities::default()
    }
    fn solve(&self, form: &StandardForm, _: &SolveOptions) -> Result<Solution, BackendError> {
        let mut s = Solution::with_status(self.status);
        s.objective = self.x.as_ref().map(|x| form.objective_value(x));
        s.x = self.x.clone();
        s.bound = self.bound;
        Ok(s)
    }
}

/// min x + y with x >= 1, x in [0, 10], y in [0, 1e9].
fn model() -> Model {
    let mut m = Model::new();
    let x = m.continuous(0.0, 10.0).unwrap();
    let y = m.continuous(0.0, 1e9).unwrap();
    m.add_named("x at least 1", (x + 0.0).geq(1.0)).unwrap();
    m.minimize(x + y).unwrap();
    m
}

#[test]
fn a_large_variable_elsewhere_does_not_excuse_a_violated_row() {
    let m = model();
    let says = Says {
        status: Status::Optimal,
        x: Some(vec![0.5, 1e9]),
        bound: None,
    };
    let s = m.solve_with(&says, &SolveOptions::default()).unwrap();
    assert_eq!(s.status, Status::NumericalError, "{s:?}");
    assert!(!s.check.is_feasible());
}

#[test]
fn infeasible_is_refuted_by_a_feasible_start() {
    let m = model();
    let says = Says {
        status: Status::Infeasible,
        x: None,
        bound: None,
    };
    let s = m
        .solve_from(Some(&says), &SolveOptions::default(), &[1.0, 0.0])
        .unwrap();
    assert_eq!(s.status, Status::NumericalError, "{s:?}");
    // an infeasible start refutes nothing
    let s = m
        .solve_from(Some(&says), &SolveOptions::default(), &[0.0, 0.0])
        .unwrap();
    assert_eq!(s.status, Status::Infeasible);
}

#[test]
fn cutoff_is_refuted_by_a_start_better_than_the_cutoff() {
    let m = model();
    let says = Says {
        status: Status::Cutoff,
        x: None,
        bound: None,
    };
    let options = SolveOptions {
        cutoff: Some(3.0),
        ..Default::default()
    };
    // the start's objective 2 beats the cutoff 3
    let s = m.solve_from(Some(&says), &options, &[2.0, 0.0]).unwrap();
    assert_eq!(s.status, Status::NumericalError);
    // a start at 5 does not
    let s = m.solve_from(Some(&says), &options, &[5.0, 0.0]).unwrap();
    assert_eq!(s.status, Status::Cutoff);
}

#[test]
fn an_optimum_whose_bound_passes_its_objective_is_no_proof() {
    let m = model();
    let says = Says {
        status: Status::Optimal,
        x: Some(vec![1.0, 0.0]),
        bound: Some(1.5),
    };
    let s = m.solve_with(&says, &SolveOptions::default()).unwrap();
    assert_eq!(s.status, Status::NumericalError);
    let honest = Says {
        bound: Some(1.0 - 1e-9),
        ..says
    };
    let s = m.solve_with(&honest, &SolveOptions::default()).unwrap();
    assert_eq!(s.status, Status::Optimal);
}
