//! `ik-end-to-end`: the IK as `mixcone-grasp ik --no-local` runs it (the
//! MICP, then the lazy collision loop), beside the same MICP alone, in
//! process and from its exported CBF file, and SCIP's time on that file.

use std::fmt::Write as _;
use std::time::Instant;

use mixcone::{EncodingOptions, SolveOptions};
use mixcone_grasp::{
    solve_grasp_ik, Gripper, IkModel, IkOptions, IkRequest, IkVerdict, LocalOptions, MicpAlgorithm,
    Unresolved,
};

use crate::{median, targets, write_table};

/// The settings of one run of the table.
pub(crate) struct EndToEndBench<'a> {
    pub trials: usize,
    pub cells: &'a [usize],
    pub time_limit: f64,
    pub gripper: &'a str,
    pub algorithm: MicpAlgorithm,
    pub algorithm_name: &'a str,
    pub export: &'a str,
    pub scip: Option<&'a str>,
    pub out: &'a str,
}

/// One trial's seconds; a solve stopped by the limit counts at the limit
/// and is marked.
struct Trial {
    file: String,
    micp: Timed,
    file_auto: Timed,
    file_tree: Timed,
    file_same: Timed,
    json_same: Timed,
    end_to_end: Timed,
    /// `mixcone-grasp ik` as it runs by default: the local solve first.
    local_first: Timed,
    first_micp: f64,
    micp_solves: usize,
    collisions: usize,
    verdict: &'static str,
}

#[derive(Clone, Copy)]
struct Timed {
    seconds: f64,
    proven: bool,
}

impl Timed {
    fn cell(self) -> String {
        let mark = if self.proven { "" } else { ">= " };
        format!("{mark}{:.3}", self.seconds)
    }
}

/// Reads `file` (the exported model) back and times `solve` on it, as
/// `mixcone solve` does.
fn solve_file(
    file: &str,
    time_limit: f64,
    solve: impl Fn(&mixcone::Model, &SolveOptions) -> Result<mixcone::ModelSolution, String>,
) -> Result<Timed, String> {
    let model = mixcone::io::read_model(file).map_err(|e| e.to_string())?;
    let options = SolveOptions {
        time_limit: Some(time_limit),
        ..SolveOptions::default()
    };
    let clock = Instant::now();
    let s = solve(&model, &options)?;
    Ok(Timed {
        seconds: clock.elapsed().as_secs_f64().min(time_limit),
        proven: s.status.is_definitive(),
    })
}

fn run_trial(
    bench: &EndToEndBench<'_>,
    g: &Gripper,
    n: usize,
    trial: usize,
) -> Result<Trial, String> {
    let ts = targets(g, 1000 * n as u64 + trial as u64)
        .ok_or("no collision-free configuration found")?;
    let options = IkOptions {
        cells: n,
        algorithm: bench.algorithm,
        time_limit: Some(bench.time_limit),
        ..Default::default()
    };
    // the MICP alone, in process (its build included, as in ik-table2)
    let clock = Instant::now();
    let model = IkModel::build(g, &ts, &options).map_err(|e| e.to_string())?;
    let alone = model.solve_from(&options, None);
    let micp = Timed {
        seconds: clock.elapsed().as_secs_f64().min(bench.time_limit),
        proven: alone.is_ok(),
    };
    // the exported CBF file, by `mixcone solve`'s default, the single tree
    // and the same algorithm, and the model's own JSON file by the same algorithm
    std::fs::create_dir_all(bench.export).map_err(|e| format!("{}: {e}", bench.export))?;
    let file = format!("{}/ik-n{n}-t{trial}.cbf", bench.export);
    mixcone::io::write_model(&model.model, &file, &EncodingOptions::default())
        .map_err(|e| e.to_string())?;
    let auto = mixcone::Registry::default();
    let file_auto = solve_file(&file, bench.time_limit, |m, o| {
        m.solve_in(&auto, o).map_err(|e| e.to_string())
    })?;
    let tree = mixcone::backends::single_tree_outer_approximation();
    let file_tree = solve_file(&file, bench.time_limit, |m, o| {
        m.solve_with(tree.as_ref(), o).map_err(|e| e.to_string())
    })?;
    let same = bench.algorithm.backend();
    let file_same = solve_file(&file, bench.time_limit, |m, o| {
        m.solve_with(same.as_ref(), o).map_err(|e| e.to_string())
    })?;
    let json = format!("{}/ik-n{n}-t{trial}.json", bench.export);
    std::fs::write(&json, model.model.to_json()).map_err(|e| format!("{json}: {e}"))?;
    let json_same = solve_file(&json, bench.time_limit, |m, o| {
        m.solve_with(same.as_ref(), o).map_err(|e| e.to_string())
    })?;
    // end to end: the MICP and the collision loop between the fingers
    let request = IkRequest {
        ik: options.clone(),
        local: None,
        time_budget: Some(bench.time_limit),
        ..Default::default()
    };
    let clock = Instant::now();
    let outcome = solve_grasp_ik(g, None, &ts, &request).map_err(|e| e.to_string())?;
    let end_to_end = Timed {
        seconds: clock.elapsed().as_secs_f64().min(bench.time_limit),
        proven: outcome.feasible().is_some(),
    };
    let verdict = match &outcome.verdict {
        IkVerdict::Feasible { .. } => "feasible",
        IkVerdict::Infeasible { .. } => "infeasible",
        IkVerdict::Unresolved { why } => match why {
            Unresolved::Solve(_) => "unresolved: solve without proof",
            Unresolved::Budget { .. } | Unresolved::PlanTimeLimit => "unresolved: time",
            Unresolved::Stalled => "unresolved: stalled",
            Unresolved::CollisionCap { .. } => "unresolved: collision cap",
        },
    };
    // as `mixcone-grasp ik` runs by default: the local solve first
    let request = IkRequest {
        local: Some(LocalOptions::default()),
        ..request
    };
    let clock = Instant::now();
    let with_local = solve_grasp_ik(g, None, &ts, &request).map_err(|e| e.to_string())?;
    let local_first = Timed {
        seconds: clock.elapsed().as_secs_f64().min(bench.time_limit),
        proven: with_local.feasible().is_some(),
    };
    Ok(Trial {
        file: format!("ik-n{n}-t{trial}.cbf"),
        micp,
        file_auto,
        file_tree,
        file_same,
        json_same,
        end_to_end,
        local_first,
        first_micp: outcome.first_micp_seconds,
        micp_solves: outcome.micp_solves,
        collisions: outcome.collisions_added,
        verdict,
    })
}

pub(crate) fn ik_end_to_end(bench: &EndToEndBench<'_>) -> Result<(), String> {
    let g = Gripper::named_or_file(bench.gripper).map_err(|e| e.to_string())?;
    let scip = match bench.scip {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
            Some(mixcone::benchmark::read_scip_table(&text))
        }
        None => None,
    };
    let mut table = String::new();
    writeln!(
        table,
        "# The IK end to end: the MICP and its collision loop\n"
    )
    .unwrap();
    writeln!(
        table,
        "Written by `mixcone-grasp-bench ik-end-to-end --trials {} --cells {} --time-limit {} --gripper {} --algorithm {} --export {}{}` \
         (release build) on {}. Each trial: the fingertips of a random collision-free configuration of the {} gripper \
         under a random object pose as targets (the targets of `ik-table2`), eps = 0.05, Liu et al.'s formulation.\n\n\
         - *MICP*: the model built and solved once in process (no collision rows), as in `ik-table2`.\n\
         - *file, mixcone solve* and *file, the IK's {}*: the model exported as CBF (logarithmic encoding), read \
         back and solved as `mixcone solve FILE` does (its `auto`: branch-and-bound for a MISOCP feasibility \
         problem, as this is) and by the IK's algorithm (its `auto`: branch-and-bound). CBF has no place for \
         branching priorities; the IK's model is a feasibility problem, so branch-and-bound's probing at the \
         root ranks the file's binaries by how many columns each one fixes, which finds the encoding's ranking \
         again.\n\
         - *file, oa_tree*: the same file by single-tree outer approximation, `auto`'s choice for a MISOCP with \
         an objective.\n\
         - *JSON, the IK's {}*: the model written as mixcone's JSON (grids and SOS2 sets unencoded, as built) \
         and solved from it by the IK's algorithm: the logarithmic encoding at solve time ranks its bits for \
         branching, as in process.\n\
         - *end to end*: `solve_grasp_ik` without the local solve, as `mixcone-grasp ik --no-local`: the MICP, \
         the exact collision queries between the fingers' links at its answer, the lazy rows of Eqs. 9-10 and the \
         MICP again, each answer polished by the local solve; an answer the rows leave in place (its links \
         interpolated over the grid apart where the exact ones collide) gets rows asking for the depth plus the \
         model's error at it. *loop* is its time after the first MICP solve, \
         *solves* its MICP solves.\n\
         - *local first*: `solve_grasp_ik` as `mixcone-grasp ik` runs by default: the local exact solve \
         (Levenberg-Marquardt from mid-range and seeded starts) first, and the MICP with its collision loop \
         only where it finds nothing. The targets are reachable by construction, so the local solve settles \
         most of them; the MICP settles the rest.\n\
         - *SCIP*: SCIP 10 on the exported file, one thread (`python3 benches/scip/cblib_scip.py {} --time-limit {}`).\n\n\
         `>=` marks a run without proof: a solve stopped by the time limit, or an end-to-end run left \
         unresolved, with the reason in *verdict* (*stalled*: even the rows beyond the model's error left the \
         MICP's answer where it was). Medians with such runs are \
         lower bounds.\n",
        bench.trials,
        crate::join(bench.cells),
        bench.time_limit,
        bench.gripper,
        bench.algorithm_name,
        bench.export,
        bench.scip.map(|s| format!(" --scip {s}")).unwrap_or_default(),
        mixcone::machine::describe(),
        g.name,
        bench.algorithm_name,
        bench.algorithm_name,
        bench.export,
        bench.time_limit,
    )
    .unwrap();
    let mut summary = String::new();
    writeln!(
        summary,
        "| N | MICP | file, mixcone solve | file, oa_tree | file, the IK's {0} | JSON, the IK's {0} | end to end | loop | local first | SCIP | end to end unresolved |",
        bench.algorithm_name
    )
    .unwrap();
    writeln!(summary, "|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
    let mut rows = String::new();
    writeln!(rows, "| file | MICP | file, mixcone solve | file, oa_tree | file, the IK's {0} | JSON, the IK's {0} | end to end | loop | solves | collision rows | verdict | local first | SCIP |", bench.algorithm_name).unwrap();
    writeln!(
        rows,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    .unwrap();
    for &n in bench.cells {
        let mut trials = Vec::new();
        for trial in 0..bench.trials {
            let t = run_trial(bench, &g, n, trial)?;
            eprintln!(
                "N = {n}, trial {trial}: MICP {:.3} s, file {:.3} / {:.3} / {:.3} s, JSON {:.3} s, end to end {:.3} s ({} solves)",
                t.micp.seconds, t.file_auto.seconds, t.file_tree.seconds, t.file_same.seconds, t.json_same.seconds, t.end_to_end.seconds, t.micp_solves
            );
            trials.push(t);
        }
        let scip_of = |t: &Trial| scip.as_ref().and_then(|s| s.get(&t.file).copied());
        for t in &trials {
            let scip_cell = scip_of(t).map_or("-".to_string(), |(proven, s)| {
                Timed { seconds: s, proven }.cell()
            });
            writeln!(
                rows,
                "| {} | {} | {} | {} | {} | {} | {} | {:.3} | {} | {} | {} | {} | {scip_cell} |",
                t.file,
                t.micp.cell(),
                t.file_auto.cell(),
                t.file_tree.cell(),
                t.file_same.cell(),
                t.json_same.cell(),
                t.end_to_end.cell(),
                (t.end_to_end.seconds - t.first_micp).max(0.0),
                t.micp_solves,
                t.collisions,
                t.verdict,
                t.local_first.cell()
            )
            .unwrap();
        }
        let med = |f: &dyn Fn(&Trial) -> f64| median(&trials.iter().map(f).collect::<Vec<_>>());
        let scip_times: Vec<f64> = trials
            .iter()
            .filter_map(|t| scip_of(t).map(|s| s.1))
            .collect();
        let scip_median = if scip_times.len() == trials.len() && !trials.is_empty() {
            format!("{:.3}", median(&scip_times))
        } else {
            "-".into()
        };
        writeln!(
            summary,
            "| {n} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {scip_median} | {} of {} |",
            med(&|t| t.micp.seconds),
            med(&|t| t.file_auto.seconds),
            med(&|t| t.file_tree.seconds),
            med(&|t| t.file_same.seconds),
            med(&|t| t.json_same.seconds),
            med(&|t| t.end_to_end.seconds),
            med(&|t| (t.end_to_end.seconds - t.first_micp).max(0.0)),
            med(&|t| t.local_first.seconds),
            trials.iter().filter(|t| !t.end_to_end.proven).count(),
            trials.len()
        )
        .unwrap();
    }
    writeln!(
        table,
        "Medians (seconds):\n\n{summary}\nPer trial (seconds):\n\n{rows}"
    )
    .unwrap();
    write_table(bench.out, &table)
}
