//! What the `mixcone` command prints.

use mixcone::{Model, ModelSolution, ModelStats};
use serde_json::{json, Map, Value};

/// Prints a solution as text, or as one JSON object with the keys `status`,
/// `objective`, `bound`, `nodes`, `seconds`, `backend` and `values`.
pub fn print_solution(model: &Model, sol: &ModelSolution, as_json: bool) {
    if as_json {
        let values: Map<String, Value> = match &sol.values {
            Some(x) => model
                .vars()
                .zip(x)
                .map(|(v, &val)| (model.var_name(v).to_string(), json!(val)))
                .collect(),
            None => Map::new(),
        };
        let out = json!({
            "status": sol.status.as_str(),
            "objective": sol.objective,
            "bound": sol.bound,
            "nodes": sol.nodes,
            "seconds": sol.seconds,
            "backend": sol.backend,
            "values": values,
        });
        println!("{out}");
        return;
    }
    let show = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.10}"));
    println!("status     {}", sol.status);
    println!("objective  {}", show(sol.objective));
    println!("bound      {}", show(sol.bound));
    println!("nodes      {}", sol.nodes);
    println!("seconds    {:.3}", sol.seconds);
    println!("backend    {}", sol.backend);
    if !sol.check.is_feasible() {
        println!(
            "check      {} violation(s), largest {:.3e}",
            sol.check.violations.len(),
            sol.check.max_violation()
        );
    }
}

fn counts(s: &ModelStats) -> Value {
    json!({
        "variables": s.variables,
        "binaries": s.binaries,
        "integers": s.integers,
        "rows": s.rows,
        "cones": s.all_cones(),
        "sos": s.all_sos(),
    })
}

/// Prints counts before and after encoding, as text or as JSON with keys
/// `original` and `encoded`.
pub fn print_stats(original: &ModelStats, encoded: &ModelStats, as_json: bool) {
    if as_json {
        println!(
            "{}",
            json!({ "original": counts(original), "encoded": counts(encoded) })
        );
        return;
    }
    println!("{:<10} {:>10} {:>10}", "", "original", "encoded");
    let rows = [
        ("variables", original.variables, encoded.variables),
        ("binaries", original.binaries, encoded.binaries),
        ("integers", original.integers, encoded.integers),
        ("rows", original.rows, encoded.rows),
        ("cones", original.cones, encoded.cones),
        ("rotated", original.rotated_cones, encoded.rotated_cones),
        ("sos1", original.sos1, encoded.sos1),
        ("sos2", original.sos2, encoded.sos2),
        ("indicators", original.indicators, encoded.indicators),
        ("grids", original.grids, encoded.grids),
        ("pwl", original.piecewise_linear, encoded.piecewise_linear),
    ];
    for (name, a, b) in rows {
        println!("{name:<10} {a:>10} {b:>10}");
    }
}
