//! `mixcone`: solve, convert and count model files (.json, .cbf, .mps).
//!
//! Exit codes: 0 when a solve ends with a proof (optimal, infeasible,
//! unbounded) or another command succeeds; 1 on a limit or numerical trouble
//! without proof; 2 on bad input or usage, with a one-line message naming the
//! file and, for a parse error, the line.

mod report;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use mixcone::io::{read_model, write_model};
use mixcone::{Backend, EncodingOptions, Model, SolveOptions, SosEncoding};

/// `mixcone solve`'s wall-clock limit when none is given, in seconds (the
/// planner's too).
const DEFAULT_TIME_LIMIT: f64 = 600.0;

#[derive(Parser)]
#[command(
    name = "mixcone",
    version,
    about = "Mixed-integer conic models: solve, convert, count"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve a model file and print status, objective, bound, nodes and seconds.
    Solve {
        /// The model (.json, .cbf or .mps).
        file: PathBuf,
        /// Which backend solves it.
        #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
        backend: BackendChoice,
        /// How SOS sets, grids and piecewise-linear functions become binaries
        /// (or stay sets, branched on natively).
        #[arg(long, value_enum, default_value_t = EncodingChoice::Auto)]
        sos_encoding: EncodingChoice,
        /// Wall-clock limit in seconds (`inf`: none); a solve it stops ends
        /// with status `time_limit` and the best point and bound so far.
        #[arg(long, default_value_t = DEFAULT_TIME_LIMIT, allow_hyphen_values = true)]
        time_limit: f64,
        /// Relative optimality gap.
        #[arg(long)]
        gap: Option<f64>,
        /// Only points better than this objective value count (lower when
        /// minimising, higher when maximising); none: status `cutoff`.
        #[arg(long, allow_hyphen_values = true)]
        cutoff: Option<f64>,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// No progress on stderr (branch-and-bound reports nodes, incumbent, bound and gap).
        #[arg(long)]
        quiet: bool,
        /// Also print the underlying solvers' own logs (HiGHS, Clarabel) on stdout.
        #[arg(long)]
        verbose: bool,
    },
    /// Convert a model file to another format (by the output's extension).
    Convert {
        /// The input model.
        input: PathBuf,
        /// The output file.
        output: PathBuf,
        /// Encoding for formats that cannot hold SOS sets (CBF).
        #[arg(long, value_enum, default_value_t = EncodingChoice::Log)]
        sos_encoding: EncodingChoice,
    },
    /// Count variables, binaries, integers, rows, cones and SOS sets before and after encoding.
    Stats {
        /// The model.
        file: PathBuf,
        /// The encoding whose result is counted.
        #[arg(long, value_enum, default_value_t = EncodingChoice::Auto)]
        sos_encoding: EncodingChoice,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}

/// The backends the `--backend` flag names.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
#[value(rename_all = "snake_case")]
enum BackendChoice {
    /// Chosen by the model's attributes (a MISOCP with an objective: race on two cores or more).
    Auto,
    /// Branch-and-bound over conic relaxations.
    Bnb,
    /// Outer approximation over a MILP master.
    Oa,
    /// Single-tree outer approximation: one tree over warm LPs with tangent cuts.
    OaTree,
    /// bnb and oa_tree raced on two threads; the proof of less work wins (deterministic).
    Race,
    /// Clarabel (LP, SOCP).
    Clarabel,
    /// HiGHS (LP, MILP).
    Highs,
    /// good_lp's default MILP solver.
    GoodLp,
}

/// The values of `--sos-encoding` (see `mixcone::SosEncoding`).
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Debug)]
enum EncodingChoice {
    /// Logarithmic independent branching (binary and Gray codes).
    Log,
    /// One binary per member or segment.
    Linear,
    /// Binary zig-zag codes (convex weights only).
    Zigzag,
    /// Integer zig-zag codes (convex weights only).
    ZigzagInteger,
    /// Logarithmic independent branching, under Huchette and Vielma's name: as `log`.
    LogIb,
    /// Multiple choice: a binary and a copy of the members per segment.
    Mc,
    /// Convex combination: one binary per segment, as `linear`.
    Cc,
    /// Incremental fill variables (convex weights only).
    Incremental,
    /// Disaggregated logarithmic (convex weights only).
    Dlog,
    /// No binaries: branch on the sets (bnb, oa); no bounds needed.
    Native,
    /// `log`, or `native` for sets whose members have no finite bounds.
    Auto,
}

impl EncodingChoice {
    fn options(self) -> EncodingOptions {
        let name = self
            .to_possible_value()
            .expect("every choice has a name")
            .get_name()
            .to_string();
        EncodingOptions {
            sos: SosEncoding::from_name(&name).expect("the choices are the encodings' names"),
            ..Default::default()
        }
    }
}

/// A failure that ends the command with exit code 2 and a one-line message.
struct Fatal(String);

impl<E: std::fmt::Display> From<E> for Fatal {
    fn from(e: E) -> Self {
        Fatal(e.to_string())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(Fatal(message)) => {
            eprintln!("mixcone: {}", message.replace('\n', " "));
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> Result<ExitCode, Fatal> {
    match cli.command {
        Command::Solve {
            file,
            backend,
            sos_encoding,
            time_limit,
            gap,
            cutoff,
            json,
            quiet,
            verbose,
        } => {
            if time_limit.is_nan() || time_limit < 0.0 {
                return Err(Fatal(format!(
                    "--time-limit must be nonnegative, got {time_limit}"
                )));
            }
            let model = read_model(&file)?;
            let mut options = SolveOptions {
                time_limit: time_limit.is_finite().then_some(time_limit),
                progress: !quiet,
                verbose,
                ..Default::default()
            };
            if let Some(g) = gap {
                if !(g >= 0.0 && g.is_finite()) {
                    return Err(Fatal(format!(
                        "--gap must be a nonnegative number, got {g}"
                    )));
                }
                options.rel_gap = g;
            }
            if let Some(c) = cutoff {
                if !c.is_finite() {
                    return Err(Fatal(format!("--cutoff must be a finite number, got {c}")));
                }
                options.cutoff = Some(c);
            }
            let sol = solve(&model, backend, &options, &sos_encoding.options())
                .map_err(|e| Fatal(format!("{}: {e}", file.display())))?;
            report::print_solution(&model, &sol, json);
            Ok(ExitCode::from(if sol.status.is_definitive() {
                0
            } else {
                1
            }))
        }
        Command::Convert {
            input,
            output,
            sos_encoding,
        } => {
            let model = read_model(&input)?;
            write_model(&model, &output, &sos_encoding.options())?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Stats {
            file,
            sos_encoding,
            json,
        } => {
            let model = read_model(&file)?;
            let encoded = model
                .encode(&sos_encoding.options())
                .map_err(|e| Fatal(format!("{}: {e}", file.display())))?;
            report::print_stats(&model.stats(), &encoded.model.stats(), json);
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn solve(
    model: &Model,
    choice: BackendChoice,
    options: &SolveOptions,
    encoding: &EncodingOptions,
) -> Result<mixcone::ModelSolution, String> {
    let backend: Box<dyn Backend> = match choice {
        BackendChoice::Auto => {
            return model
                .solve_in_with_encoding(&mixcone::Registry::default(), options, encoding)
                .map_err(|e| e.to_string())
        }
        BackendChoice::Clarabel => mixcone::backends::clarabel(),
        BackendChoice::Highs => mixcone::backends::highs(),
        BackendChoice::Bnb => mixcone::backends::branch_and_bound(),
        BackendChoice::GoodLp => mixcone::backends::by_name("good_lp").expect("a shipped backend"),
        BackendChoice::Oa => mixcone::backends::outer_approximation(),
        BackendChoice::OaTree => mixcone::backends::single_tree_outer_approximation(),
        BackendChoice::Race => mixcone::backends::race(),
    };
    model
        .solve_with_encoding(backend.as_ref(), options, encoding)
        .map_err(|e| e.to_string())
}
