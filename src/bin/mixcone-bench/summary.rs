//! The benchmark's summary: shifted geometric means per algorithm, and the
//! comparison with SCIP's times when a table of them is given.

use std::collections::BTreeMap;
use std::fmt::Write;

use mixcone::benchmark::{shifted_geomean, SHIFT};

/// The algorithms that race others on several threads (the rest run on
/// one).
const RACES: &[&str] = &["race"];

/// One solve: its instance, algorithm, whether it was proven, and its
/// seconds (the time limit for a solve without proof).
pub struct Timing {
    pub instance: String,
    pub algorithm: String,
    pub proven: bool,
    pub seconds: f64,
}

/// The summary section: per algorithm (and SCIP), instances proven and the
/// shifted geometric mean of the seconds; with SCIP, the per-instance
/// ratios of the fastest of ours to SCIP's.
pub fn write(
    out: &mut String,
    timings: &[Timing],
    algorithms: &[String],
    scip: Option<&BTreeMap<String, (bool, f64)>>,
) {
    let _ = writeln!(
        out,
        "\n## Summary\n\nShifted geometric mean of the seconds (shift {SHIFT} s; a solve without proof counts at the time limit).\n"
    );
    let _ = writeln!(out, "| algorithm | proven | shifted geomean (s) |");
    let _ = writeln!(out, "|---|---|---|");
    for alg in algorithms {
        let mine: Vec<&Timing> = timings.iter().filter(|t| &t.algorithm == alg).collect();
        let times: Vec<f64> = mine.iter().map(|t| t.seconds).collect();
        let proven = mine.iter().filter(|t| t.proven).count();
        let _ = writeln!(
            out,
            "| {alg} | {proven}/{} | {:.3} |",
            mine.len(),
            shifted_geomean(&times)
        );
    }
    let instances: Vec<&String> = {
        let mut v: Vec<&String> = timings.iter().map(|t| &t.instance).collect();
        v.dedup();
        v
    };
    if let Some(scip) = scip {
        let known: Vec<&(bool, f64)> = instances.iter().filter_map(|i| scip.get(*i)).collect();
        let times: Vec<f64> = known.iter().map(|s| s.1).collect();
        let proven = known.iter().filter(|s| s.0).count();
        let _ = writeln!(
            out,
            "| SCIP | {proven}/{} | {:.3} |",
            known.len(),
            shifted_geomean(&times)
        );
    }
    let best = algorithms
        .iter()
        .map(|alg| {
            let times: Vec<f64> = timings
                .iter()
                .filter(|t| &t.algorithm == alg)
                .map(|t| t.seconds)
                .collect();
            (alg, shifted_geomean(&times))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let registry = mixcone::Registry::default();
    let entries: Vec<_> = registry
        .entries()
        .into_iter()
        .filter(|(n, _)| algorithms.iter().any(|a| a == n))
        .collect();
    let auto = entries
        .iter()
        .find(|(_, only)| only.is_none())
        .map(|(n, _)| n.to_string());
    let kept: Vec<String> = entries
        .iter()
        .filter_map(|(n, only)| only.map(|o| format!(" (`{n}` for {o})")))
        .collect();
    if let (Some((best, _)), Some(auto)) = (best, auto) {
        let verdict = if *best == auto {
            "the algorithm with the least shifted geometric mean here".to_string()
        } else {
            format!("but the least shifted geometric mean here is `{best}`'s")
        };
        let raced: Vec<String> = algorithms
            .iter()
            .filter(|alg| RACES.contains(&alg.as_str()))
            .map(|alg| format!(" `{alg}` runs two algorithms on two threads."))
            .collect();
        let _ = writeln!(
            out,
            "\n`--backend auto` (the default registry) takes `{auto}` for MISOCP{}, {verdict}.{}",
            kept.concat(),
            raced.concat()
        );
    }
    let Some(scip) = scip else { return };
    let _ = writeln!(
        out,
        "\n| instance | {} | SCIP | {} / SCIP |",
        algorithms.join(" | "),
        algorithms.join(" / SCIP | ")
    );
    let _ = writeln!(
        out,
        "|---|{}---|{}",
        "---|".repeat(algorithms.len()),
        "---|".repeat(algorithms.len())
    );
    for instance in instances {
        let Some(&(_, reference)) = scip.get(instance) else {
            continue;
        };
        let ours: Vec<f64> = algorithms
            .iter()
            .map(|alg| {
                timings
                    .iter()
                    .find(|t| &t.instance == instance && &t.algorithm == alg)
                    .map_or(f64::NAN, |t| t.seconds)
            })
            .collect();
        let seconds: Vec<String> = ours.iter().map(|t| format!("{t:.2}")).collect();
        let ratios: Vec<String> = ours
            .iter()
            .map(|t| format!("{:.2}", t / reference.max(0.01)))
            .collect();
        let _ = writeln!(
            out,
            "| {instance} | {} | {reference:.2} | {} |",
            seconds.join(" | "),
            ratios.join(" | ")
        );
    }
}
