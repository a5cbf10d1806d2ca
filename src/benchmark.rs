//! What the benchmark binaries share besides [`crate::machine`]: SCIP's
//! times from `benches/scip/cblib_scip.py`, and the shifted geometric mean.

use std::collections::BTreeMap;

/// The shift of [`shifted_geomean`], in seconds (as in Mittelmann's
/// benchmarks and the SCIP papers: small times count for less).
pub const SHIFT: f64 = 1.0;

/// `exp(mean(ln(t + SHIFT))) - SHIFT`.
///
/// ```
/// let g = mixcone::benchmark::shifted_geomean(&[0.0, 3.0]);
/// assert!((g - 1.0).abs() < 1e-12);
/// ```
pub fn shifted_geomean(times: &[f64]) -> f64 {
    let logs: f64 = times.iter().map(|t| (t + SHIFT).ln()).sum();
    (logs / times.len().max(1) as f64).exp() - SHIFT
}

/// SCIP's result per CBF file from the Markdown table that
/// `benches/scip/cblib_scip.py` prints (instance, status, objective,
/// bound, nodes, seconds): whether it ended with a proof (optimal or
/// infeasible), and its seconds.
/// Rows that do not parse are skipped.
///
/// ```
/// let table = "| instance | status | objective | bound | nodes | seconds |\n\
///              | a.cbf | optimal | 1.0 | 1.0 | 3 | 0.25 |\n";
/// let scip = mixcone::benchmark::read_scip_table(table);
/// assert_eq!(scip["a.cbf"], (true, 0.25));
/// ```
pub fn read_scip_table(text: &str) -> BTreeMap<String, (bool, f64)> {
    text.lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            if cells.len() < 8 || !cells[1].ends_with(".cbf") {
                return None;
            }
            let seconds: f64 = cells[6].parse().ok()?;
            let proven = matches!(cells[2], "optimal" | "infeasible");
            Some((cells[1].to_string(), (proven, seconds)))
        })
        .collect()
}
