//! `ik-encodings`: the IK MICP under each SOS2 encoding (and native SOS
//! branching), solved by each of our algorithms, with every binary
//! encoding's model written as CBF for SCIP.

use std::fmt::Write as _;
use std::time::Instant;

use mixcone::{EncodingOptions, SosEncoding};
use mixcone_grasp::{Gripper, IkModel, IkOptions, MicpAlgorithm};

use crate::{join, median, targets, write_table};

/// The settings of one run of the table.
pub(crate) struct EncodingBench<'a> {
    pub trials: usize,
    pub cells: &'a [usize],
    pub time_limit: f64,
    pub gripper: &'a str,
    pub encodings: &'a [String],
    pub algorithms: &'a [String],
    pub export: Option<&'a str>,
    pub out: &'a str,
}

/// One row's tally: solve seconds and how the solves ended.
#[derive(Default)]
struct Tally {
    seconds: Vec<f64>,
    feasible: usize,
    infeasible: usize,
    limit: usize,
}

impl Tally {
    fn mean(&self) -> f64 {
        self.seconds.iter().sum::<f64>() / self.seconds.len().max(1) as f64
    }

    fn row(&self) -> String {
        let mean = self.mean();
        let bound = if self.limit > 0 { ">= " } else { "" };
        format!(
            "{bound}{:.3} | {bound}{mean:.3} | {} | {} | {}",
            median(&self.seconds),
            self.feasible,
            self.infeasible,
            self.limit
        )
    }
}

/// The algorithms by their `--backend` names, each with its name in the table.
fn parse_algorithms(names: &[String]) -> Result<Vec<(&'static str, MicpAlgorithm)>, String> {
    names
        .iter()
        .map(|n| match n.as_str() {
            "oa" => Ok(("outer approximation", MicpAlgorithm::Oa)),
            "bnb" => Ok(("branch-and-bound", MicpAlgorithm::Bnb)),
            "oa_tree" => Ok(("single-tree outer approximation", MicpAlgorithm::OaTree)),
            "race" => Ok(("race of bnb and oa_tree", MicpAlgorithm::Race)),
            other => Err(format!(
                "unknown algorithm {other} (known: oa, bnb, oa_tree, race)"
            )),
        })
        .collect()
}

fn parse_encodings(names: &[String]) -> Result<Vec<SosEncoding>, String> {
    names
        .iter()
        .map(|n| {
            SosEncoding::from_name(n)
                .ok_or_else(|| format!("unknown encoding {n} (known: log, linear, zigzag, ...)"))
        })
        .collect()
}

/// Writes `model` under `encoding` as CBF into `dir`, for SCIP, and the
/// model itself (its grids and SOS sets unencoded) as JSON, for `mixcone solve`.
fn export(model: &IkModel, encoding: SosEncoding, n: usize, dir: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{dir}: {e}"))?;
    if encoding == SosEncoding::Native {
        // CBF holds no SOS sets; the JSON keeps them
        let path = format!("{dir}/ik-n{n}.json");
        return mixcone::io::write_model(&model.model, &path, &EncodingOptions::default())
            .map_err(|e| e.to_string());
    }
    let path = format!("{dir}/ik-n{n}-{}.cbf", encoding.name());
    let options = EncodingOptions {
        sos: encoding,
        ..Default::default()
    };
    mixcone::io::write_model(&model.model, &path, &options).map_err(|e| e.to_string())
}

pub(crate) fn ik_encodings(bench: &EncodingBench<'_>) -> Result<(), String> {
    let g = Gripper::named_or_file(bench.gripper).map_err(|e| e.to_string())?;
    let encodings = parse_encodings(bench.encodings)?;
    let algorithms = parse_algorithms(bench.algorithms)?;
    let mut table = String::new();
    writeln!(table, "# The IK MICP under each SOS2 encoding\n").unwrap();
    writeln!(
        table,
        "Written by `mixcone-grasp-bench ik-encodings --trials {} --cells {} --time-limit {} --gripper {} --encodings {} --algorithms {}{} --out {}` \
         (release build) on {}. Each trial: the fingertips of a random collision-free configuration of the {} gripper \
         under a random object pose as targets (the targets of `ik-table2`), eps = 0.05, one MICP solve of Liu et al.'s \
         formulation (no local solve, no collision rows), the same model under every encoding. `integers` counts the \
         binaries and general integers the encoding adds to the model. A solve stopped by the time limit counts at the \
         limit, so a median or mean with stopped solves is a lower bound. The models of the first trial are written as \
         CBF{} for SCIP (`python3 benches/scip/cblib_scip.py FOLDER`).\n",
        bench.trials,
        join(bench.cells),
        bench.time_limit,
        bench.gripper,
        bench.encodings.join(","),
        bench.algorithms.join(","),
        bench.export.map(|d| format!(" --export {d}")).unwrap_or_default(),
        bench.out,
        mixcone::machine::describe(),
        g.name,
        bench.export.map(|d| format!(" to `{d}`")).unwrap_or_default(),
    )
    .unwrap();
    writeln!(table, "| N | encoding | integers | algorithm | median s | mean s | feasible | infeasible | time limit |").unwrap();
    writeln!(table, "|---|---|---|---|---|---|---|---|---|").unwrap();
    let mut fastest = Vec::new();
    // per N where some solve finished: the fastest encoding of each algorithm
    let mut winners: Vec<Vec<SosEncoding>> = Vec::new();
    for &n in bench.cells {
        let mut tallies: Vec<Vec<Tally>> = encodings
            .iter()
            .map(|_| algorithms.iter().map(|_| Tally::default()).collect())
            .collect();
        let mut counts = vec![0; encodings.len()];
        for trial in 0..bench.trials {
            let ts = targets(&g, 1000 * n as u64 + trial as u64)
                .ok_or("no collision-free configuration found")?;
            for (e, &encoding) in encodings.iter().enumerate() {
                for (a, &(name, algorithm)) in algorithms.iter().enumerate() {
                    let options = IkOptions {
                        cells: n,
                        algorithm,
                        time_limit: Some(bench.time_limit),
                        encoding,
                        ..Default::default()
                    };
                    let clock = Instant::now();
                    let model = IkModel::build(&g, &ts, &options).map_err(|e| e.to_string())?;
                    let result = model.solve_from(&options, None);
                    let seconds = clock.elapsed().as_secs_f64().min(bench.time_limit);
                    let tally = &mut tallies[e][a];
                    tally.seconds.push(seconds);
                    match result {
                        Ok(Some(_)) => tally.feasible += 1,
                        Ok(None) => tally.infeasible += 1,
                        Err(_) => tally.limit += 1,
                    }
                    eprintln!(
                        "N = {n}, trial {trial}, {}, {name}: {seconds:.3} s",
                        encoding.name()
                    );
                    if trial == 0 && a == 0 {
                        let (binaries, integers) =
                            model.integers_under(encoding).map_err(|e| e.to_string())?;
                        counts[e] = binaries + integers;
                        if let Some(dir) = bench.export {
                            export(&model, encoding, n, dir)?;
                        }
                    }
                }
            }
        }
        for (e, encoding) in encodings.iter().enumerate() {
            for (a, (name, _)) in algorithms.iter().enumerate() {
                writeln!(
                    table,
                    "| {n} | {} | {} | {name} | {} |",
                    encoding.name(),
                    counts[e],
                    tallies[e][a].row()
                )
                .unwrap();
            }
        }
        let mut best_of_n = Vec::new();
        for (a, (name, _)) in algorithms.iter().enumerate() {
            // fewest solves stopped by the limit first (their times are only
            // lower bounds), then the lowest mean
            let rank = |e: usize| (tallies[e][a].limit, tallies[e][a].mean());
            let best = (0..encodings.len()).min_by(|&x, &y| {
                let (lx, mx) = rank(x);
                let (ly, my) = rank(y);
                lx.cmp(&ly).then(mx.total_cmp(&my))
            });
            if let Some(e) = best {
                fastest.push(format!(
                    "- N = {n}, {name}: `{}`, {:.3} s mean, {} stopped by the limit",
                    encodings[e].name(),
                    tallies[e][a].mean(),
                    tallies[e][a].limit
                ));
                best_of_n.push(encodings[e]);
            }
        }
        let finished = tallies
            .iter()
            .flatten()
            .any(|t| t.feasible + t.infeasible > 0);
        if finished {
            winners.push(best_of_n);
        }
    }
    writeln!(
        table,
        "\nFastest encoding (fewest solves stopped by the limit, then the lowest mean):\n\n{}\n\n{}",
        fastest.join("\n"),
        verdict(&winners)
    )
    .unwrap();
    write_table(bench.out, &table)
}

/// Whether one encoding wins clearly (fastest for every algorithm at every
/// N where a solve finished), and what the IK's default is.
fn verdict(winners: &[Vec<SosEncoding>]) -> String {
    let default = IkOptions::default().encoding;
    let first = winners.first().and_then(|w| w.first()).copied();
    let clear = first.filter(|&e| winners.iter().flatten().all(|&w| w == e));
    match clear {
        Some(e) if e == default || (default == SosEncoding::Auto && e == SosEncoding::Logarithmic) => format!(
            "`{}` is fastest for every algorithm at every N where a solve finished, and is the IK's default (`IkOptions::encoding` = `{}`).",
            e.name(),
            default.name()
        ),
        Some(e) => format!(
            "`{}` is fastest for every algorithm at every N where a solve finished, but the IK's default is `{}`.",
            e.name(),
            default.name()
        ),
        None => format!(
            "No encoding is fastest for every algorithm at every N where a solve finished, so none wins clearly and the IK's default stays `{}` (the logarithmic encoding).",
            default.name()
        ),
    }
}
