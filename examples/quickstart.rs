//! The README's main job until the grasp planner lands: state two small models
//! in the DSL, solve them with the default backends, and print the answers.
//!
//! Run with `cargo run --release --example quickstart`.

use mixcone::{Constraint, LinExpr, Model, SolveError, Status};

/// Minimum-risk portfolio of three assets with a target return: an SOCP.
/// Risk is `||L' w||` for the Cholesky factor `L` of the return covariance.
fn portfolio() -> Result<(), SolveError> {
    let names = ["bonds", "stocks", "gold"];
    let expected_return = [0.03, 0.08, 0.05];
    // rows of L' (upper triangular)
    let factor = [[0.02, 0.01, 0.0], [0.0, 0.15, 0.02], [0.0, 0.0, 0.10]];
    let mut m = Model::new();
    let w: Vec<_> = names
        .iter()
        .map(|n| m.add_var(mixcone::VarDef::continuous().bounds(0.0, 1.0).named(*n)))
        .collect::<Result<_, _>>()?;
    let risk = m.add_var(mixcone::VarDef::continuous().lower(0.0).named("risk"))?;
    m.add_named("budget", w.iter().sum::<LinExpr>().equals(1.0))?;
    let ret: LinExpr = w
        .iter()
        .zip(expected_return)
        .map(|(&v, r)| (v, r))
        .collect();
    m.add_named("target return", ret.geq(0.06))?;
    let rows = factor.iter().map(|row| {
        w.iter()
            .zip(row)
            .map(|(&v, &c)| (v, c))
            .collect::<LinExpr>()
    });
    m.add_named("risk cone", Constraint::soc(risk, rows))?;
    m.minimize(risk)?;

    let sol = m.solve()?;
    println!("portfolio (SOCP) -> {} by {}", sol.status, sol.backend);
    if sol.status == Status::Optimal {
        for &v in &w {
            println!(
                "  {:<7} {:6.3}",
                m.var_name(v),
                sol.value(v).unwrap_or(f64::NAN)
            );
        }
        println!(
            "  risk    {:6.4}  (checked against the model: {})",
            sol.objective.unwrap_or(f64::NAN),
            feasible_text(&sol)
        );
    }
    Ok(())
}

/// Closest point to (3, 4) in the unit disc that also lies in a half-plane,
/// with the rotated cone `||p||^2 <= 2 * 0.5 * 1`.
fn projection() -> Result<(), SolveError> {
    let mut m = Model::new();
    let x = m.add_var(mixcone::VarDef::continuous().named("x"))?;
    let y = m.add_var(mixcone::VarDef::continuous().named("y"))?;
    let d = m.add_var(mixcone::VarDef::continuous().lower(0.0).named("distance"))?;
    m.add(Constraint::rotated_soc(0.5, 1.0, [x.into(), y.into()]))?;
    m.add((x - y).leq(0.0))?;
    m.add(Constraint::soc(d, [x - 3.0, y - 4.0]))?;
    m.minimize(d)?;
    let sol = m.solve()?;
    println!(
        "projection (SOCP with a rotated cone) -> {} by {}",
        sol.status, sol.backend
    );
    if let (Some(px), Some(py)) = (sol.value(x), sol.value(y)) {
        println!(
            "  point ({px:.4}, {py:.4}), distance {:.4}  (checked: {})",
            sol.objective.unwrap_or(f64::NAN),
            feasible_text(&sol)
        );
    }
    Ok(())
}

fn feasible_text(sol: &mixcone::ModelSolution) -> &'static str {
    if sol.check.is_feasible() {
        "feasible"
    } else {
        "VIOLATED"
    }
}

fn main() {
    if let Err(e) = portfolio().and_then(|_| projection()) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
