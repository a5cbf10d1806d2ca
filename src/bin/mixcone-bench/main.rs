//! Solves every CBF file in a folder with each of mixcone's MISOCP algorithms
//! and writes a Markdown table (instance, algorithm, status, objective, bound,
//! nodes, seconds).
//!
//! `cargo run --release --bin mixcone-bench -- FOLDER [--time-limit S] [--out FILE]
//! [--algorithms NAME,NAME] [--scip TABLE]` (default out:
//! docs/results/cblib.md; default algorithms: bnb, oa, oa_tree and race). A summary follows
//! the table: shifted geometric means, and with `--scip` (the table that
//! `benches/scip/cblib_scip.py` prints) SCIP's times beside ours.

mod summary;

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use mixcone::io::read_model;
use mixcone::{Backend, SolveOptions};
/// Where the table goes without `--out`.
const DEFAULT_OUT: &str = "docs/results/cblib.md";

/// The command line.
const USAGE: &str = "usage: mixcone-bench FOLDER [--time-limit S] [--out FILE] [--algorithms NAME,NAME] [--scip TABLE]";

/// The MISOCP algorithms, in the configuration `mixcone solve --backend` uses.
const ALGORITHMS: &[&str] = &["bnb", "oa", "oa_tree", "race"];

/// The backends of `names`, or the name that is none.
fn algorithms(names: &[String]) -> Result<Vec<Box<dyn Backend>>, String> {
    names
        .iter()
        .map(|n| mixcone::backends::by_name(n).ok_or_else(|| n.clone()))
        .collect()
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut folder = None;
    let mut out = PathBuf::from(DEFAULT_OUT);
    let mut time_limit = 60.0;
    let mut names: Vec<String> = ALGORITHMS.iter().map(|n| n.to_string()).collect();
    let mut scip_table = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scip" => scip_table = args.next().map(PathBuf::from),
            "--algorithms" => {
                names = args
                    .next()
                    .map(|list| list.split(',').map(str::to_string).collect())
                    .unwrap_or_default();
            }
            "--out" => out = args.next().map(PathBuf::from).unwrap_or(out),
            "--time-limit" => match args.next().and_then(|t| t.parse().ok()) {
                Some(t) => time_limit = t,
                None => {
                    eprintln!("mixcone-bench: --time-limit needs a number of seconds");
                    return ExitCode::from(2);
                }
            },
            "--help" | "-h" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            flag if flag.starts_with('-') => {
                eprintln!("mixcone-bench: unknown option `{flag}`\n{USAGE}");
                return ExitCode::from(2);
            }
            _ => folder = Some(PathBuf::from(a)),
        }
    }
    let Some(folder) = folder else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let scip = match &scip_table {
        Some(path) => match std::fs::read_to_string(path) {
            Ok(text) => Some((path.clone(), text)),
            Err(e) => {
                eprintln!("mixcone-bench: {}: {e}", path.display());
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    if let Err(unknown) = algorithms(&names) {
        eprintln!(
            "mixcone-bench: no algorithm is named `{unknown}` (known: {})",
            ALGORITHMS.join(", ")
        );
        return ExitCode::from(2);
    }
    let mut files: Vec<PathBuf> = match std::fs::read_dir(&folder) {
        Ok(d) => d
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "cbf"))
            .collect(),
        Err(e) => {
            eprintln!("mixcone-bench: {}: {e}", folder.display());
            return ExitCode::from(2);
        }
    };
    files.sort();
    let options = SolveOptions {
        time_limit: Some(time_limit),
        ..Default::default()
    };
    let mut table = String::new();
    let shown = relative_to_current(&folder);
    let _ = writeln!(table, "# MISOCP benchmark: {}\n", shown.display());
    let mut flags = String::new();
    if names
        .iter()
        .map(String::as_str)
        .ne(ALGORITHMS.iter().copied())
    {
        flags += &format!(" --algorithms {}", names.join(","));
    }
    if let Some(p) = &scip_table {
        flags += &format!(" --scip {}", relative_to_current(p).display());
    }
    if out != Path::new(DEFAULT_OUT) {
        flags += &format!(" --out {}", relative_to_current(&out).display());
    }
    let _ = writeln!(
        table,
        "Time limit {time_limit} s per solve. Regenerate with `cargo run --release --bin mixcone-bench -- {} --time-limit {time_limit}{flags}`.\n\nMachine: {}, release build.\n",
        shown.display(),
        mixcone::machine::describe()
    );
    let _ = writeln!(
        table,
        "| instance | algorithm | status | objective | bound | nodes | seconds |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|---|");
    let mut timings = Vec::new();
    for file in &files {
        let name = file
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let model = match read_model(file) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("mixcone-bench: {e}");
                continue;
            }
        };
        for alg in algorithms(&names).unwrap_or_default() {
            let row = match model.solve_with(alg.as_ref(), &options) {
                Ok(s) => {
                    timings.push(summary::Timing {
                        instance: name.clone(),
                        algorithm: alg.name().to_string(),
                        proven: s.status.is_definitive(),
                        seconds: if s.status.is_definitive() {
                            s.seconds
                        } else {
                            time_limit
                        },
                    });
                    format!(
                        "| {name} | {} | {} | {} | {} | {} | {:.2} |",
                        alg.name(),
                        s.status,
                        s.objective.map_or("-".into(), |v| format!("{v:.9}")),
                        s.bound.map_or("-".into(), |v| format!("{v:.9}")),
                        s.nodes,
                        s.seconds
                    )
                }
                Err(e) => format!("| {name} | {} | error: {e} | - | - | - | - |", alg.name()),
            };
            eprintln!("{row}");
            let _ = writeln!(table, "{row}");
        }
    }
    let scip_times = scip
        .as_ref()
        .map(|(_, text)| mixcone::benchmark::read_scip_table(text));
    if let Some((path, text)) = &scip {
        let version = text
            .lines()
            .find(|l| l.starts_with("SCIP "))
            .map_or("SCIP", |l| l.split(", time limit").next().unwrap_or(l));
        let _ = writeln!(
            table,
            "\nSCIP's times ({version}) are read from `{}`, which says how it was made.",
            relative_to_current(path).display(),
        );
    }
    summary::write(&mut table, &timings, &names, scip_times.as_ref());
    if let Some(dir) = out.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    if let Err(e) = std::fs::write(&out, table) {
        eprintln!("mixcone-bench: {}: {e}", out.display());
        return ExitCode::from(2);
    }
    ExitCode::SUCCESS
}

/// `path` relative to the current directory when it lies under it (a results
/// file names the repository's own folders, never one machine's absolute
/// paths), else as given.
fn relative_to_current(path: &std::path::Path) -> PathBuf {
    let absolute = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    std::env::current_dir()
        .ok()
        .and_then(|dir| std::fs::canonicalize(dir).ok())
        .and_then(|dir| absolute.strip_prefix(dir).ok().map(PathBuf::from))
        .unwrap_or_else(|| path.to_path_buf())
}
