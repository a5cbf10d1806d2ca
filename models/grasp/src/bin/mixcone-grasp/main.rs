//! `mixcone-grasp`: the grasp planner's pieces from the shell.
//!
//! ```text
//! mixcone-grasp sample --object PATH [--scale S] [--points P] [--seed K] [--json]
//! mixcone-grasp tree   --object PATH [--scale S] [--points P] [--seed K] [--eps E] [--json]
//! mixcone-grasp metric --object PATH [--scale S] --contacts FILE [--mu M] [--json]
//! mixcone-grasp fk     --gripper NAME|PATH [--fingertips FILE] --joints a,b,c,...|mid|random:SEED [--json]
//! mixcone-grasp ik     --gripper NAME|PATH [--fingertips FILE] --targets FILE [--cells N]
//!                      [--formulation ours|dai] [--backend bnb|oa] [--json] [--export FILE.cbf]
//!                      [--object PATH [--scale S]] [--time-limit T] [--total-time-limit T] [--quiet]
//! mixcone-grasp plan   [--object PATH] [--scale S] [--gripper NAME|PATH [--fingertips FILE]]
//!                      [--points P] [--cells N] [--directions S] [--eps E] [--time-limit 600]
//!                      [--node-limit K] [--q-threshold Q] [--best K] [--seed K] [--out DIR] [--quiet] [--json]
//! mixcone-grasp anneal [--object PATH] [--scale S] [--gripper NAME|PATH [--fingertips FILE]]
//!                      [--points P] [--cells N] [--iterations K] [--walk-seed K] [--time-limit T]
//!                      [--check-time-limit 600] [--out DIR] [--quiet] [--json]
//! mixcone-grasp batch  MANIFEST --shard i/n [--out FILE.jsonl] [--threads T] [--job-time-limit 600] [--quiet]
//! ```
//! A URDF hand (`--gripper hand.urdf`) needs `--fingertips`, and finds its
//! `package://` meshes through `--package-path DIR` (repeatable) and
//! `ROS_PACKAGE_PATH` (`docs/hands.md`).
//! ```
//! Bad files or arguments: a one-line error and exit code 2. An `ik` that
//! ends at its limits without a proof either way: `status` `limit`, exit code 1.

mod anneal_command;
mod batch_command;
mod commands;
mod ik_command;
mod output;
mod plan_command;
mod render;

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "mixcone-grasp",
    version,
    about = "Globally optimal grasp planning on mixcone: samples, KD-tree, metrics, kinematics"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The object and how to sample it.
#[derive(Args, Clone)]
struct ObjectArgs {
    /// OBJ or STL mesh file.
    #[arg(long)]
    object: String,
    /// Multiplies the mesh coordinates.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    scale: f64,
}

#[derive(Args, Clone)]
struct SampleArgs {
    /// Number of surface samples.
    #[arg(long, default_value_t = 100)]
    points: usize,
    /// Seed of the sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

/// The object and gripper of a plan.
#[derive(Args, Clone)]
struct SceneArgs {
    /// OBJ or STL mesh file (default: the embedded prism).
    #[arg(long)]
    object: Option<String>,
    /// Multiplies the object's coordinates.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    scale: f64,
    /// A built-in gripper (three-finger, three-finger-small, barrett), a
    /// gripper file, or a URDF hand (`.urdf`, with `--fingertips`).
    #[arg(long, default_value = "three-finger")]
    gripper: String,
    #[command(flatten)]
    hand: HandFiles,
}

/// What a URDF hand needs besides its file.
#[derive(Args, Clone, Default)]
struct HandFiles {
    /// A URDF hand's fingertip file: {"fingertips": [{"link", "point", "normal"}, ...]},
    /// one per finger, in the fingertip link's frame.
    #[arg(long)]
    fingertips: Option<std::path::PathBuf>,
    /// A folder holding ROS packages, for `package://` meshes (repeatable;
    /// searched before ROS_PACKAGE_PATH).
    #[arg(long = "package-path")]
    package_path: Vec<std::path::PathBuf>,
}

impl HandFiles {
    fn source(self, gripper: String) -> output::HandSource {
        output::HandSource {
            gripper,
            fingertips: self.fingertips,
            package_path: self.package_path,
        }
    }
}

/// The planner's restricted space and its kinematics check.
#[derive(Args, Clone)]
struct SpaceArgs {
    /// Surface samples, P.
    #[arg(long, default_value_t = 100)]
    points: usize,
    /// Grid cells per axis of the IK MICP, N.
    #[arg(long, default_value_t = 8)]
    cells: usize,
    /// Separating directions per colliding pair, S.
    #[arg(long, default_value_t = 8)]
    directions: usize,
    /// Normal threshold eps (squared chord).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    eps: f64,
    /// Friction coefficient.
    #[arg(long, default_value_t = mixcone_grasp::DEFAULT_MU, allow_hyphen_values = true)]
    mu: f64,
    /// Seed of the sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The mixed-integer conic algorithm of the IK.
    #[arg(long, value_enum, default_value = "auto")]
    backend: MicpBackend,
    /// Skips the local exact solve before each MICP.
    #[arg(long)]
    no_local: bool,
    /// Skips the pairwise reach test of leaf tuples (an exact necessary
    /// condition that refuses a tuple without an MICP).
    #[arg(long)]
    no_pair_reach: bool,
    /// Joint grid cells per pair of fingers of the pairwise reach (finer: slower to build, refuses more).
    #[arg(long, default_value_t = mixcone_grasp::reach::pair::DEFAULT_REACH_CELLS)]
    reach_cells: usize,
    /// Skips the joint reach test of every check (all fingertips' pairs at
    /// the same joint values, by bisection: an exact necessary condition
    /// that refuses a BBNode without an MICP).
    #[arg(long)]
    no_joint_reach: bool,
}

impl SpaceArgs {
    /// The planner's options with these settings.
    fn plan_options(&self) -> mixcone_grasp::PlanOptions {
        mixcone_grasp::PlanOptions {
            problem: mixcone_grasp::PlanProblem {
                points: self.points,
                seed: self.seed,
                cells: self.cells,
                directions: self.directions,
                eps: self.eps,
                mu: self.mu,
                ..Default::default()
            },
            policy: mixcone_grasp::SearchPolicy {
                local: !self.no_local,
                algorithm: algorithm(self.backend),
                pair_reach: !self.no_pair_reach,
                reach_cells: self.reach_cells,
                joint_reach: !self.no_joint_reach,
                ..Default::default()
            },
            ..Default::default()
        }
    }
}

/// How the planner's search runs (the plan command only).
#[derive(Args, Clone)]
struct SearchArgs {
    /// Runs the collision loop at internal BBNodes too (the paper's Algorithm 4 everywhere).
    #[arg(long)]
    internal_collisions: bool,
    /// Branch-and-bound nodes an internal BBNode's refutation may take (0: no limit).
    #[arg(long, default_value_t = mixcone_grasp::planner::DEFAULT_REFUTE_NODES)]
    refute_node_limit: u64,
    /// Searches every tuple even with a cyclically symmetric gripper.
    #[arg(long)]
    no_symmetry: bool,
    /// Kinematics checks run at once (0: one per core); the plan is the same for every value.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Most sets of K samples listed for exact BBNode bounds (0: the monotone bound only).
    #[arg(long, default_value_t = mixcone_grasp::planner::DEFAULT_TUPLE_LIMIT)]
    tuple_limit: u64,
    /// Leaf tuples the local solve tries, best first, before the search (0: none).
    #[arg(long, default_value_t = mixcone_grasp::planner::DEFAULT_SEED_TUPLES)]
    seed_tuples: usize,
    /// Refutes an internal BBNode only when it holds this many tuples above the incumbent (0: always).
    #[arg(long, default_value_t = mixcone_grasp::planner::DEFAULT_REFUTE_MIN_TUPLES)]
    refute_min_tuples: usize,
    /// Relative gap to which each leaf tuple's certified Q1 is refined.
    #[arg(long, default_value_t = mixcone_grasp::metric::DEFAULT_Q1_TOLERANCE)]
    q1_tolerance: f64,
}

impl SearchArgs {
    /// `options` with these settings.
    fn apply(&self, options: mixcone_grasp::PlanOptions) -> mixcone_grasp::PlanOptions {
        mixcone_grasp::PlanOptions {
            problem: mixcone_grasp::PlanProblem {
                q1_tolerance: self.q1_tolerance,
                ..options.problem.clone()
            },
            policy: mixcone_grasp::SearchPolicy {
                threads: self.threads,
                symmetry: !self.no_symmetry,
                internal_collisions: self.internal_collisions,
                refute_node_limit: (self.refute_node_limit > 0).then_some(self.refute_node_limit),
                tuple_limit: self.tuple_limit,
                seed_tuples: self.seed_tuples,
                refute_min_tuples: self.refute_min_tuples,
                ..options.policy.clone()
            },
            ..options
        }
    }
}

/// Where the annealing baseline's contacts are.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum ContactsArg {
    /// Snapped to the nearest surface sample.
    Samples,
    /// Where the fingertips close on the surface.
    Surface,
}

#[derive(Subcommand)]
enum Command {
    /// Poisson-disk samples on the object's surface with outward normals.
    Sample {
        #[command(flatten)]
        object: ObjectArgs,
        #[command(flatten)]
        sample: SampleArgs,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The KD-tree over the samples with every node's sphere, normal cone and eps'.
    Tree {
        #[command(flatten)]
        object: ObjectArgs,
        #[command(flatten)]
        sample: SampleArgs,
        /// The user's normal threshold eps.
        #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
        eps: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Q1 (refined) and Q_VEW of a set of contacts on the object.
    Metric {
        #[command(flatten)]
        object: ObjectArgs,
        /// JSON file with "points" and "inward_normals".
        #[arg(long)]
        contacts: String,
        /// Friction coefficient.
        #[arg(long, default_value_t = mixcone_grasp::DEFAULT_MU, allow_hyphen_values = true)]
        mu: f64,
        /// Size of the fixed direction set of the search value `q1_search`.
        #[arg(long, default_value_t = mixcone_grasp::DEFAULT_DIRECTIONS)]
        directions: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics of a gripper in the palm frame.
    Fk {
        /// A built-in gripper (three-finger, three-finger-small, barrett), a
        /// gripper file, or a URDF hand (`.urdf`, with `--fingertips`).
        #[arg(long)]
        gripper: String,
        #[command(flatten)]
        hand: HandFiles,
        /// The independent joint values in file order, or `mid`, or `random:SEED`.
        #[arg(long, allow_hyphen_values = true)]
        joints: String,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The globally optimal grasp (two-level branch-and-bound); with no
    /// arguments it plans the embedded prism with the 3-finger gripper.
    Plan {
        #[command(flatten)]
        scene: SceneArgs,
        #[command(flatten)]
        space: SpaceArgs,
        #[command(flatten)]
        search: SearchArgs,
        /// Wall-clock limit in seconds (a plan stopped by it reports `limit`).
        #[arg(long, default_value_t = 600.0)]
        time_limit: f64,
        /// Most BBNodes.
        #[arg(long)]
        node_limit: Option<u64>,
        /// Stop at the first grasp whose certified Q1 reaches this.
        #[arg(long)]
        q_threshold: Option<f64>,
        /// How many best distinct grasps to keep.
        #[arg(long, default_value_t = 1)]
        best: usize,
        /// Writes result.json, grasp.svg, convergence.svg and scene.obj here.
        #[arg(long)]
        out: Option<String>,
        /// No progress bar or lines.
        #[arg(long)]
        quiet: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The sampling baseline: GraspIt's simulated annealing with auto-grasp,
    /// its candidates checked by the planner's kinematics check in the same
    /// restricted space (samples, grid, eps).
    Anneal {
        #[command(flatten)]
        scene: SceneArgs,
        #[command(flatten)]
        space: SpaceArgs,
        /// Annealing steps (Liu et al. ran 45,000).
        #[arg(long, default_value_t = 45_000)]
        iterations: usize,
        /// Seed of the annealing's random walk.
        #[arg(long, default_value_t = 0)]
        walk_seed: u64,
        /// Wall-clock limit in seconds for the annealing steps.
        #[arg(long, allow_hyphen_values = true)]
        time_limit: Option<f64>,
        /// Most sample tuples run through the kinematics check.
        #[arg(long, default_value_t = 20)]
        candidates: usize,
        /// Wall-clock budget in seconds for checking the candidates.
        #[arg(long, allow_hyphen_values = true, default_value_t = 600.0)]
        check_time_limit: f64,
        /// Where the contacts are: snapped to the samples (the planner's
        /// restricted space) or where the fingers close (GraspIt's setting).
        #[arg(long, value_enum, default_value_t = ContactsArg::Samples)]
        contacts: ContactsArg,
        /// Writes result.json, grasp.svg and scene.obj here.
        #[arg(long)]
        out: Option<String>,
        /// No progress bar or lines.
        #[arg(long)]
        quiet: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Plans every job of a manifest in shard i of n (job k when k mod n = i),
    /// one JSON line per job, skipping jobs already in the output.
    Batch {
        /// JSON file with "jobs": [{"id", "object", "scale", "gripper", "options"}, ...].
        manifest: String,
        /// This process's shard, i/n with 0 <= i < n.
        #[arg(long, default_value = "0/1")]
        shard: String,
        /// JSON-lines output (default batch-i-of-n.jsonl), appended to.
        #[arg(long)]
        out: Option<String>,
        /// Jobs run in parallel (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// Seconds per job whose options give no `time_limit`.
        #[arg(long, default_value_t = 600.0)]
        job_time_limit: f64,
        /// No progress bar or lines.
        #[arg(long)]
        quiet: bool,
    },
    /// Inverse kinematics: the gripper's fingertips on given object points
    /// (a local exact solve first, then the MICP with lazy collision rows).
    Ik {
        /// A built-in gripper (three-finger, three-finger-small, barrett), a
        /// gripper file, or a URDF hand (`.urdf`, with `--fingertips`).
        #[arg(long)]
        gripper: String,
        #[command(flatten)]
        hand: HandFiles,
        /// JSON file with "points" and "inward_normals", one per finger in finger order, object coordinates.
        #[arg(long)]
        targets: String,
        /// Grid cells per axis, N.
        #[arg(long, default_value_t = 4)]
        cells: usize,
        /// The model: the paper's (ours) or Dai et al.'s.
        #[arg(long, value_enum, default_value = "ours")]
        formulation: Formulation,
        /// The mixed-integer conic algorithm.
        #[arg(long, value_enum, default_value = "auto")]
        backend: MicpBackend,
        /// Normal threshold eps (squared chord).
        #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
        eps: f64,
        /// Writes the MICP (before any collision rows) to this file: .cbf, .json or .mps (only .json keeps
        /// the grids unencoded, and so the branching priorities of their encoding).
        #[arg(long)]
        export: Option<String>,
        /// An object mesh to keep the links out of (with --scale).
        #[arg(long)]
        object: Option<String>,
        /// Multiplies the object's coordinates.
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        scale: f64,
        /// Skips the local exact solve and goes straight to the MICP.
        #[arg(long)]
        no_local: bool,
        /// Separating directions per colliding pair, S.
        #[arg(long, default_value_t = 8)]
        directions: usize,
        /// Seconds per MICP solve.
        #[arg(long)]
        time_limit: Option<f64>,
        /// Seconds for the whole command: no MICP solve starts or runs past
        /// it, and the answer is then `limit` (exit code 1).
        #[arg(long, default_value_t = 300.0, allow_hyphen_values = true)]
        total_time_limit: f64,
        /// No progress lines on stderr.
        #[arg(long)]
        quiet: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Which IK model `ik` builds.
#[derive(Clone, Copy, ValueEnum)]
enum Formulation {
    /// Liu et al.'s: grids of joint values and rotation vectors.
    Ours,
    /// Dai, Izatt and Tedrake's: mixed-integer SO(3) relaxations of every link frame.
    Dai,
}

/// Which mixed-integer conic algorithm solves it.
#[derive(Clone, Copy, ValueEnum)]
enum MicpBackend {
    /// Branch-and-bound (with the encoding's branching priorities).
    Auto,
    /// Branch-and-bound over Clarabel relaxations.
    Bnb,
    /// Outer approximation over a HiGHS master.
    Oa,
    /// Single-tree outer approximation over warm HiGHS LPs.
    #[value(name = "oa_tree")]
    OaTree,
    /// Branch-and-bound and the single tree raced on two threads (deterministic).
    Race,
}

fn algorithm(b: MicpBackend) -> mixcone_grasp::MicpAlgorithm {
    match b {
        MicpBackend::Auto => mixcone_grasp::MicpAlgorithm::Auto,
        MicpBackend::Bnb => mixcone_grasp::MicpAlgorithm::Bnb,
        MicpBackend::Oa => mixcone_grasp::MicpAlgorithm::Oa,
        MicpBackend::OaTree => mixcone_grasp::MicpAlgorithm::OaTree,
        MicpBackend::Race => mixcone_grasp::MicpAlgorithm::Race,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // whether the answer is settled (`ik` may end at its limits: exit code 1)
    let mut definitive = true;
    let result = match cli.command {
        Command::Sample {
            object,
            sample,
            json,
        } => commands::sample(&object, &sample, json),
        Command::Tree {
            object,
            sample,
            eps,
            json,
        } => commands::tree(&object, &sample, eps, json),
        Command::Metric {
            object,
            contacts,
            mu,
            directions,
            json,
        } => commands::metric(&object, &contacts, mu, directions, json),
        Command::Fk {
            gripper,
            hand,
            joints,
            json,
        } => commands::fk(&hand.source(gripper), &joints, json),
        Command::Plan {
            scene,
            space,
            search,
            time_limit,
            node_limit,
            q_threshold,
            best,
            out,
            quiet,
            json,
        } => plan_command::plan_command(&plan_command::PlanArgs {
            object: scene.object,
            scale: scene.scale,
            gripper: scene.hand.source(scene.gripper),
            options: {
                let mut options = search.apply(space.plan_options());
                options.problem.best = best;
                options.limits = mixcone_grasp::PlanLimits {
                    time_limit: Some(time_limit),
                    node_limit,
                    q_threshold,
                    ..options.limits
                };
                options
            },
            out,
            json,
            quiet,
        }),
        Command::Anneal {
            scene,
            space,
            iterations,
            walk_seed,
            time_limit,
            candidates,
            check_time_limit,
            contacts,
            out,
            quiet,
            json,
        } => anneal_command::anneal_command(&anneal_command::AnnealArgs {
            object: scene.object,
            scale: scene.scale,
            gripper: scene.hand.source(scene.gripper),
            options: mixcone_grasp::AnnealOptions {
                iterations,
                walk_seed,
                time_limit,
                candidates,
                check_time_limit: Some(check_time_limit),
                contacts: match contacts {
                    ContactsArg::Samples => mixcone_grasp::AnnealContacts::Samples,
                    ContactsArg::Surface => mixcone_grasp::AnnealContacts::Surface,
                },
                ..mixcone_grasp::AnnealOptions::matching(&space.plan_options())
            },
            out,
            quiet,
            json,
        }),
        Command::Batch {
            manifest,
            shard,
            out,
            threads,
            job_time_limit,
            quiet,
        } => batch_command::batch(
            &manifest,
            &shard,
            out.as_deref(),
            threads,
            &batch_command::BatchLimits {
                job_time_limit,
                quiet,
            },
        ),
        Command::Ik {
            gripper,
            hand,
            targets,
            cells,
            formulation,
            backend,
            eps,
            export,
            object,
            scale,
            no_local,
            directions,
            time_limit,
            total_time_limit,
            quiet,
            json,
        } => ik_command::ik(&ik_command::IkArgs {
            gripper: hand.source(gripper),
            targets,
            object: object.map(|o| (o, scale)),
            cells,
            eps,
            dai: matches!(formulation, Formulation::Dai),
            algorithm: algorithm(backend),
            export,
            local: !no_local,
            directions,
            time_limit,
            total_time_limit,
            quiet,
            json,
        })
        .map(|(text, status)| {
            definitive = status.is_definitive();
            text
        }),
    };
    match result {
        Ok(text) => {
            println!("{text}");
            if definitive {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("mixcone-grasp: {e}");
            ExitCode::from(2)
        }
    }
}
