//! `mixcone-grasp-bench`: the grasp planner's experiments as tables under
//! `docs/results/`.
//!
//! ```text
//! mixcone-grasp-bench ik-table2 [--trials 30] [--cells 2,4,8] [--time-limit 60] [--out docs/results/ik-table2.md]
//! mixcone-grasp-bench table3 [--points 100 --cells 8 --time-limit 600] [--objects a.obj,...] [--grippers three-finger,barrett] [--size 0.06]
//! mixcone-grasp-bench scale  [--points 100 --cells 8 --time-limit 600] [--object duck_vhacd.obj] [--factors 1,2,4,8]
//! mixcone-grasp-bench anneal [--points 100 --cells 8 --time-limit 600] [--objects a.obj,...] [--grippers ...] [--factor 10] [--iterations 45000]
//! mixcone-grasp-bench ik-encodings [--trials 3] [--cells 4,8,16] [--time-limit 30] [--encodings log,linear,...] [--export DIR]
//! mixcone-grasp-bench ik-end-to-end [--trials 10] [--cells 2,4,8] [--time-limit 60] [--algorithm auto] [--scip FILE]
//! ```
//! `ik-table2` is Table II of Liu et al.: random IK trials with the
//! 3-finger gripper (targets by forward kinematics of a random collision-free
//! configuration under a random object pose), one MICP solve each (no local
//! solve, no collision rows), for our formulation with each mixed-integer
//! conic algorithm and for Dai et al.'s with the default one.

mod anneal_table;
mod ik_encodings;
mod ik_end_to_end;

use std::fmt::Write as _;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use mixcone_grasp::hand::collision::random_free_configuration;
use mixcone_grasp::math::rng::SplitMix64;
use mixcone_grasp::math::rotation;
use mixcone_grasp::report::progress::Progress;
use mixcone_grasp::{
    plan, Contact, DaiModel, Gripper, IkModel, IkOptions, MicpAlgorithm, Object, PlanOptions,
};
use mixcone_grasp::{PlanLimits, PlanProblem};
use nalgebra::Vector3;

#[derive(Parser)]
#[command(
    name = "mixcone-grasp-bench",
    about = "The grasp planner's experiments as tables"
)]
struct Cli {
    /// No progress bar or lines.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

/// Set once from `--quiet` before any table runs.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// The progress of a table's `rows` rows: a bar on a terminal, each
/// finished row as a line.
fn rows_progress(rows: usize) -> Progress {
    let quiet = QUIET.load(std::sync::atomic::Ordering::Relaxed);
    Progress::new(quiet, Some(rows as u64), "rows")
}

#[derive(Subcommand)]
enum Command {
    /// Table II: IK solve times of both formulations.
    IkTable2 {
        /// Trials per N.
        #[arg(long, default_value_t = 30)]
        trials: usize,
        /// The grid sizes N, comma-separated.
        #[arg(long, default_value = "2,4,8", value_delimiter = ',')]
        cells: Vec<usize>,
        /// Seconds per solve; a solve stopped by it counts at the limit.
        #[arg(long, default_value_t = 60.0)]
        time_limit: f64,
        /// The gripper.
        #[arg(long, default_value = "three-finger")]
        gripper: String,
        /// Which formulation-and-algorithm pairs run, comma-separated:
        /// ours-oa, ours-oa_tree, ours-bnb, ours-race, dai.
        #[arg(long, default_value = "ours-oa,ours-bnb,dai", value_delimiter = ',')]
        variants: Vec<String>,
        /// Where the table goes.
        #[arg(long, default_value = "docs/results/ik-table2.md")]
        out: String,
    },
    /// The IK MICP under each SOS2 encoding and native branching, by each algorithm; models exported as CBF.
    IkEncodings {
        /// Trials per N.
        #[arg(long, default_value_t = 3)]
        trials: usize,
        /// The grid sizes N, comma-separated.
        #[arg(long, default_value = "4,8,16", value_delimiter = ',')]
        cells: Vec<usize>,
        /// Seconds per solve; a solve stopped by it counts at the limit.
        #[arg(long, default_value_t = 30.0)]
        time_limit: f64,
        /// The gripper.
        #[arg(long, default_value = "three-finger")]
        gripper: String,
        /// The encodings, comma-separated (`--sos-encoding` names).
        #[arg(
            long,
            default_value = "log,linear,zigzag,zigzag-integer,mc,incremental,dlog,native",
            value_delimiter = ','
        )]
        encodings: Vec<String>,
        /// The algorithms, comma-separated (`--backend` names: oa, bnb, oa_tree).
        #[arg(long, default_value = "oa,bnb", value_delimiter = ',')]
        algorithms: Vec<String>,
        /// Where the first trial's models go as CBF, for SCIP.
        #[arg(long, default_value = "target/ik-encodings")]
        export: String,
        /// Where the table goes.
        #[arg(long, default_value = "docs/results/ik-encodings.md")]
        out: String,
    },
    /// The IK end to end (MICP and collision loop) beside the MICP alone, in process, from its CBF file and by SCIP.
    IkEndToEnd {
        /// Trials per N.
        #[arg(long, default_value_t = 10)]
        trials: usize,
        /// The grid sizes N, comma-separated.
        #[arg(long, default_value = "2,4,8", value_delimiter = ',')]
        cells: Vec<usize>,
        /// Seconds per solve and for each end-to-end run; a run stopped by it counts at the limit.
        #[arg(long, default_value_t = 60.0)]
        time_limit: f64,
        /// The gripper.
        #[arg(long, default_value = "three-finger")]
        gripper: String,
        /// The IK's algorithm (`--backend` of `mixcone-grasp ik`: auto, bnb, oa, oa_tree, race).
        #[arg(long, default_value = "auto")]
        algorithm: String,
        /// Where the models go, as CBF (for SCIP) and as JSON.
        #[arg(long, default_value = "target/ik-end-to-end")]
        export: String,
        /// SCIP's table on the exported files (`benches/scip/cblib_scip.py EXPORT`).
        #[arg(long)]
        scip: Option<String>,
        /// Where the table goes.
        #[arg(long, default_value = "docs/results/ik-end-to-end.md")]
        out: String,
    },
    /// Table III: the planner on every object (scaled to the gripper) with each gripper.
    Table3 {
        #[command(flatten)]
        plan: PlanArgs,
        #[command(flatten)]
        set: ObjectSet,
        /// Where the table goes.
        #[arg(long, default_value = "docs/results/planner-table3.md")]
        out: String,
    },
    /// Fig. 6: one object scaled by each factor (Q1 falls; infeasible once too large).
    Scale {
        #[command(flatten)]
        plan: PlanArgs,
        /// The object.
        #[arg(long, default_value = "duck_vhacd.obj")]
        object: String,
        /// The gripper.
        #[arg(long, default_value = "three-finger")]
        gripper: String,
        /// r_max of the object at factor 1 (metres).
        #[arg(long, default_value_t = 0.04)]
        size: f64,
        /// The factors.
        #[arg(long, value_delimiter = ',', default_value = "1,2,4,8")]
        factors: Vec<f64>,
        /// Where the table goes.
        #[arg(long, default_value = "docs/results/planner-scale.md")]
        out: String,
    },
    /// Figs. 7-8: the planner's Q1 against the annealing baseline at equal time, at ten times it and for 45,000 steps.
    Anneal {
        #[command(flatten)]
        plan: PlanArgs,
        #[command(flatten)]
        set: ObjectSet,
        /// The longer annealing run's time as a multiple of the plan's (at most 1: no longer run).
        #[arg(long, default_value_t = 10.0)]
        factor: f64,
        /// Steps of a third run, the baseline as the paper ran it (0: none).
        #[arg(long, default_value_t = 45_000)]
        iterations: usize,
        /// Where the table goes.
        #[arg(long, default_value = "docs/results/planner-anneal.md")]
        out: String,
    },
}

/// The test objects of Table III.
const DEFAULT_OBJECTS: &str =
    "bunny.obj,cylinder.obj,duck_vhacd.obj,mug.obj,prism.obj,teddy2_VHACD_CHs.obj,torus.obj";

/// The grippers of Table III.
const DEFAULT_GRIPPERS: &str = "three-finger,barrett";

/// The objects and grippers of the per-object benches.
#[derive(clap::Args, Clone)]
struct ObjectSet {
    /// Objects (file names in models/grasp/objects or paths).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = DEFAULT_OBJECTS
    )]
    objects: Vec<String>,
    /// Grippers: built-in names, gripper files or URDF hands (`.urdf`).
    #[arg(long, value_delimiter = ',', default_value = DEFAULT_GRIPPERS)]
    grippers: Vec<String>,
    /// The fingertip files of the URDF hands among `--grippers`, in their order.
    #[arg(long, value_delimiter = ',')]
    fingertips: Vec<std::path::PathBuf>,
    /// Folders of ROS packages for the URDF hands' `package://` meshes.
    #[arg(long = "package-path")]
    package_path: Vec<std::path::PathBuf>,
    /// Each object is scaled so that its r_max is this (metres).
    #[arg(long, default_value_t = 0.06)]
    size: f64,
    /// Instead of `--size`: each object is scaled, per gripper, so that its
    /// r_max is this times the gripper's mean fingertip reach (0.368 gives
    /// the 3-finger gripper 0.06 m and the Barrett hand 0.076 m).
    #[arg(long)]
    size_per_reach: Option<f64>,
}

impl ObjectSet {
    /// The objects' r_max with `gripper` (metres).
    fn size_for(&self, gripper: &Gripper) -> f64 {
        match self.size_per_reach {
            None => self.size,
            Some(f) => f * mean_tip_reach(gripper),
        }
    }

    /// The set's flags (the objects' and grippers' where not the default,
    /// and the scale's) and what the scale means, for a table's header.
    fn describe(&self, grippers: &[Gripper]) -> (String, String) {
        let (scale, meaning) = self.describe_scale(grippers);
        let mut flags = String::new();
        if self.objects.join(",") != DEFAULT_OBJECTS {
            flags += &format!("--objects {} ", self.objects.join(","));
        }
        if self.grippers.join(",") != DEFAULT_GRIPPERS {
            flags += &format!("--grippers {} ", self.grippers.join(","));
        }
        let paths = |v: &[std::path::PathBuf]| {
            v.iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(",")
        };
        if !self.fingertips.is_empty() {
            flags += &format!("--fingertips {} ", paths(&self.fingertips));
        }
        for p in &self.package_path {
            flags += &format!("--package-path {} ", p.display());
        }
        (flags + &scale, meaning)
    }

    /// The scale's flag and what it means.
    fn describe_scale(&self, grippers: &[Gripper]) -> (String, String) {
        match self.size_per_reach {
            None => (
                format!("--size {}", self.size),
                format!("Each object scaled to r_max = {} m.", self.size),
            ),
            Some(f) => {
                let each: Vec<String> = grippers
                    .iter()
                    .map(|g| format!("{} {:.4} m", g.name, self.size_for(g)))
                    .collect();
                (
                    format!("--size-per-reach {f}"),
                    format!(
                        "Each object scaled to r_max = {f} times the gripper's mean fingertip reach ({}).",
                        each.join(", ")
                    ),
                )
            }
        }
    }

    /// The grippers, each URDF hand with the next of `--fingertips`.
    fn load_grippers(&self) -> Result<Vec<Gripper>, String> {
        let packages = mixcone_grasp::PackagePath::with_environment(&self.package_path);
        let mut tips = self.fingertips.iter();
        self.grippers
            .iter()
            .map(|g| {
                let urdf = g.to_ascii_lowercase().ends_with(".urdf");
                let file = if urdf { tips.next() } else { None };
                Gripper::from_source(g, file.map(|p| p.as_path()), &packages)
                    .map_err(|e| e.to_string())
            })
            .collect()
    }
}

/// The mean over a gripper's fingers of [`Gripper::tip_reach`].
fn mean_tip_reach(gripper: &Gripper) -> f64 {
    let k = gripper.fingertips.len().max(1);
    (0..gripper.fingertips.len())
        .map(|f| gripper.tip_reach(f))
        .sum::<f64>()
        / k as f64
}

/// The planner's settings shared by the planner benches.
#[derive(clap::Args, Clone)]
struct PlanArgs {
    /// Surface samples, P.
    #[arg(long, default_value_t = 100)]
    points: usize,
    /// Grid cells, N.
    #[arg(long, default_value_t = 8)]
    cells: usize,
    /// Separating directions, S.
    #[arg(long, default_value_t = 8)]
    directions: usize,
    /// Seconds per plan.
    #[arg(long, default_value_t = 600.0)]
    time_limit: f64,
}

impl PlanArgs {
    fn options(&self) -> PlanOptions {
        PlanOptions {
            problem: PlanProblem {
                points: self.points,
                cells: self.cells,
                directions: self.directions,
                ..Default::default()
            },
            limits: PlanLimits {
                time_limit: Some(self.time_limit),
                ..Default::default()
            },
            ..Default::default()
        }
    }

    fn describe(&self) -> String {
        format!(
            "--points {} --cells {} --directions {} --time-limit {}",
            self.points, self.cells, self.directions, self.time_limit
        )
    }
}

/// An object file by shipped name or path, scaled so that its r_max is `size`.
fn object_at(name: &str, size: f64) -> Result<Object, String> {
    let path = if std::path::Path::new(name).exists() {
        std::path::PathBuf::from(name)
    } else {
        mixcone_grasp::object::catalogue::path(name)
    };
    let unit = Object::load(&path, 1.0).map_err(|e| e.to_string())?;
    Object::load(&path, size / unit.r_max).map_err(|e| e.to_string())
}

/// What a figure takes from a plan: its certified Q1 (if any) and seconds.
#[derive(Clone, Copy)]
struct PlanPoint {
    q1: Option<f64>,
    seconds: f64,
}

fn plan_row(
    object: &Object,
    gripper: &Gripper,
    options: &PlanOptions,
) -> Result<(String, PlanPoint), String> {
    let r = plan(object, gripper, options, &mut ()).map_err(|e| e.to_string())?;
    let best = r.grasps.first();
    let point = PlanPoint {
        q1: best.map(|g| g.q1),
        seconds: r.seconds.total,
    };
    let row = format!(
        "{} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.0}% |",
        r.status.as_str(),
        best.map_or("-".into(), |g| format!("{:.4}", g.q1)),
        r.gap.map_or("-".into(), |g| format!("{:.1e}", g)),
        best.map_or("-".into(), |g| format!("{:.4}", g.q1_search)),
        r.stats.nodes,
        r.stats.micp_solves,
        r.stats.unresolved_checks,
        r.stats.unverified,
        r.seconds.micp,
        r.seconds.total,
        100.0 * r.seconds.micp / r.seconds.total.max(1e-9),
    );
    Ok((row, point))
}

/// A figure's path stem beside a table's file: `docs/results/x.md` and
/// `-q1` give `docs/results/x-q1`.
fn figure_stem(out: &str, suffix: &str) -> std::path::PathBuf {
    let path = std::path::Path::new(out);
    let stem = path
        .file_stem()
        .map_or("figure".into(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}{suffix}"))
}

const PLAN_HEADER: &str = "status | Q1 (certified) | gap | Q1 (search) | nodes | MICP solves | unresolved | unverified | MICP s | total s | share in MICP |";

/// Comma-separated values, as the command lines print them.
fn join(values: &[usize]) -> String {
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// An IK algorithm by its `mixcone-grasp ik --backend` name.
fn micp_algorithm(name: &str) -> Result<MicpAlgorithm, String> {
    Ok(match name {
        "auto" => MicpAlgorithm::Auto,
        "bnb" => MicpAlgorithm::Bnb,
        "oa" => MicpAlgorithm::Oa,
        "oa_tree" => MicpAlgorithm::OaTree,
        "race" => MicpAlgorithm::Race,
        other => {
            return Err(format!(
                "unknown algorithm {other} (known: auto, bnb, oa, oa_tree, race)"
            ))
        }
    })
}

fn write_table(out: &str, table: &str) -> Result<(), String> {
    if let Some(dir) = std::path::Path::new(out).parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(out, table).map_err(|e| format!("{out}: {e}"))?;
    print!("{table}");
    Ok(())
}

/// An object file's name without its extension, for a figure's labels.
fn short_name(file: &str) -> String {
    std::path::Path::new(file)
        .file_stem()
        .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned())
}

fn table3(plan_args: &PlanArgs, set: &ObjectSet, out: &str) -> Result<(), String> {
    let grippers = set.load_grippers()?;
    let (flag, scaled) = set.describe(&grippers);
    let mut t = format!(
        "# The planner per object (Table III of Liu et al.)\n\nWritten by `mixcone-grasp-bench table3 {} {flag}` (release build) on {}. {scaled} Status `limit`: no proof, stopped by the time limit or with leaves left unproven (`unresolved` checks, or `unverified` answers that failed the exact acceptance); Q1 is then the best found. Q1 is the certified lower bound of the best grasp's Q1 and gap the relative gap of the search's certified bounds, `(bound - q1) / q1`.\n\n| object | gripper | {PLAN_HEADER}\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        plan_args.describe(),
        mixcone::machine::describe()
    );
    let mut progress = rows_progress(set.objects.len() * grippers.len());
    let mut done = 0;
    let mut points: Vec<Vec<PlanPoint>> = vec![Vec::new(); grippers.len()];
    for o in &set.objects {
        for (k, gripper) in grippers.iter().enumerate() {
            let g = &gripper.name;
            progress.update(done, || format!("planning {o} with {g}"));
            let object = object_at(o, set.size_for(gripper))?;
            let (row, point) = plan_row(&object, gripper, &plan_args.options())?;
            progress.println(&format!("{o} {g}: {row}"));
            writeln!(t, "| {o} | {g} | {row}").unwrap();
            points[k].push(point);
            done += 1;
        }
    }
    progress.finish();
    write_table(out, &t)?;
    let labels: Vec<String> = set.objects.iter().map(|o| short_name(o)).collect();
    let series = |f: fn(&PlanPoint) -> Option<f64>| -> Vec<(&str, Vec<Option<f64>>)> {
        grippers
            .iter()
            .zip(&points)
            .map(|(g, p)| (g.name.as_str(), p.iter().map(f).collect()))
            .collect()
    };
    mixcone_grasp::report::plots::bar_figure(
        &figure_stem(out, "-q1"),
        "Certified Q1 of the planned grasp (Table III of Liu et al.)",
        "Q1 (certified lower bound)",
        &labels,
        &series(|p| p.q1),
    )
    .map_err(|e| e.to_string())?;
    mixcone_grasp::report::plots::bar_figure(
        &figure_stem(out, "-seconds"),
        "Planning time per object",
        "seconds",
        &labels,
        &series(|p| Some(p.seconds)),
    )
    .map_err(|e| e.to_string())
}

fn scale_table(
    plan_args: &PlanArgs,
    object: &str,
    gripper: &str,
    size: f64,
    factors: &[f64],
    out: &str,
) -> Result<(), String> {
    let g = Gripper::named_or_file(gripper).map_err(|e| e.to_string())?;
    let mut t = format!(
        "# One object scaled (Fig. 6 of Liu et al.)\n\nWritten by `mixcone-grasp-bench scale {} --object {object} --gripper {gripper} --size {size}` (release build) on {}. r_max at factor 1: {size} m. The figure `planner-scale.svg` (and `.png`) beside this file plots the total seconds against the factor.\n\n| factor | r_max m | {PLAN_HEADER}\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        plan_args.describe(),
        mixcone::machine::describe()
    );
    let mut progress = rows_progress(factors.len());
    let mut seconds = Vec::new();
    for (done, &f) in factors.iter().enumerate() {
        progress.update(done as u64, || format!("planning at factor {f}"));
        let o = object_at(object, size * f)?;
        let (row, point) = plan_row(&o, &g, &plan_args.options())?;
        progress.println(&format!("x{f}: {row}"));
        writeln!(t, "| {f} | {:.3} | {row}", o.r_max).unwrap();
        seconds.push((f, point.seconds));
    }
    progress.finish();
    write_table(out, &t)?;
    mixcone_grasp::report::plots::line_figure(
        &figure_stem(out, ""),
        &format!(
            "Planning time against the object's scale ({object}, {gripper}; Fig. 6 of Liu et al.)"
        ),
        &[mixcone_grasp::report::plots::Panel {
            x: "scale factor",
            y: "seconds",
            curves: vec![mixcone_grasp::report::plots::Curve {
                name: "total seconds",
                points: seconds,
                colour: mixcone_grasp::report::plots::Colour(200, 30, 30),
            }],
        }],
    )
    .map_err(|e| e.to_string())
}

/// One column of the table: a formulation with an algorithm.
#[derive(Clone, Copy)]
struct Variant {
    key: &'static str,
    name: &'static str,
    dai: bool,
    algorithm: MicpAlgorithm,
}

const VARIANTS: [Variant; 5] = [
    Variant {
        key: "ours-race",
        name: "ours, race of branch-and-bound and the single tree",
        dai: false,
        algorithm: MicpAlgorithm::Race,
    },
    Variant {
        key: "ours-oa_tree",
        name: "ours, single-tree outer approximation",
        dai: false,
        algorithm: MicpAlgorithm::OaTree,
    },
    Variant {
        key: "ours-oa",
        name: "ours, outer approximation",
        dai: false,
        algorithm: MicpAlgorithm::Oa,
    },
    Variant {
        key: "ours-bnb",
        name: "ours, branch-and-bound",
        dai: false,
        algorithm: MicpAlgorithm::Bnb,
    },
    Variant {
        key: "dai",
        name: "Dai et al., outer approximation",
        dai: true,
        algorithm: MicpAlgorithm::Oa,
    },
];

#[derive(Default)]
struct Tally {
    binaries: usize,
    seconds: Vec<f64>,
    feasible: usize,
    infeasible: usize,
    limit: usize,
}

fn targets(g: &Gripper, seed: u64) -> Option<Vec<Contact>> {
    let q = random_free_configuration(g, seed, 1000)?;
    let k = g.forward(&q).ok()?;
    let mut rng = SplitMix64::new(seed ^ 0x7AB1E2);
    let r = rotation::exp(&Vector3::from_fn(|_, _| {
        (rng.uniform() - 0.5) * 2.0 * std::f64::consts::PI
    }));
    let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
    Some(k.contacts_on_object(&r, &t))
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

fn run_trial(
    g: &Gripper,
    ts: &[Contact],
    v: Variant,
    options: &IkOptions,
    tally: &mut Tally,
) -> Result<(), String> {
    // the time of one IK solve: the model's build and its solve (the count
    // of binaries, an encoding of its own, is taken outside it)
    let clock = Instant::now();
    let (result, seconds) = if v.dai {
        let d = DaiModel::build(g, ts, options).map_err(|e| e.to_string())?;
        let result = d.solve(options);
        let seconds = clock.elapsed().as_secs_f64();
        tally.binaries = d.binaries().map_err(|e| e.to_string())?;
        (result, seconds)
    } else {
        let m = IkModel::build(g, ts, options).map_err(|e| e.to_string())?;
        let result = m.solve_from(options, None);
        let seconds = clock.elapsed().as_secs_f64();
        tally.binaries = m.binaries().map_err(|e| e.to_string())?;
        (result, seconds)
    };
    match result {
        Ok(Some(_)) => tally.feasible += 1,
        Ok(None) => tally.infeasible += 1,
        Err(_) => tally.limit += 1,
    }
    tally
        .seconds
        .push(seconds.min(options.time_limit.unwrap_or(f64::INFINITY)));
    Ok(())
}

fn ik_table2(
    trials: usize,
    cells: &[usize],
    time_limit: f64,
    gripper: &str,
    keys: &[String],
    out: &str,
) -> Result<(), String> {
    let g = Gripper::named_or_file(gripper).map_err(|e| e.to_string())?;
    if let Some(k) = keys
        .iter()
        .find(|k| VARIANTS.iter().all(|v| v.key != k.as_str()))
    {
        return Err(format!(
            "unknown variant {k} (known: ours-oa, ours-oa_tree, ours-bnb, ours-race, dai)"
        ));
    }
    let variants: Vec<Variant> = VARIANTS
        .iter()
        .copied()
        .filter(|v| keys.iter().any(|k| k == v.key))
        .collect();
    let mut table = String::new();
    writeln!(table, "# IK solve times (Table II of Liu et al.)\n").unwrap();
    writeln!(
        table,
        "Written by `mixcone-grasp-bench ik-table2 --trials {trials} --cells {} --time-limit {time_limit} --gripper {gripper} --variants {}` \
         (release build, {} cores). Each trial: the fingertips of a random collision-free configuration of the \
         {} gripper under a random object pose as targets, eps = 0.05, one MICP solve (no local solve, no \
         collision rows). A solve stopped by the time limit counts at the limit, so a median or mean with stopped \
         solves is a lower bound. The paper (Gurobi, 6 cores): 0.034 / 1.231 / 48.4 s with its formulation at \
         N = 2 / 4 / 8, 23 / 288 / 8632 s with Dai et al.'s.\n",
        cells.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(","),
        keys.join(","),
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        g.name,
    )
    .unwrap();
    writeln!(table, "| N | formulation, algorithm | binaries | median s | mean s | feasible | infeasible | time limit |").unwrap();
    writeln!(table, "|---|---|---|---|---|---|---|---|").unwrap();
    for &n in cells {
        let mut tallies: Vec<Tally> = variants.iter().map(|_| Tally::default()).collect();
        for trial in 0..trials {
            let Some(ts) = targets(&g, 1000 * n as u64 + trial as u64) else {
                return Err("no collision-free configuration found".into());
            };
            for (v, tally) in variants.iter().zip(&mut tallies) {
                let options = IkOptions {
                    cells: n,
                    algorithm: v.algorithm,
                    time_limit: Some(time_limit),
                    ..Default::default()
                };
                run_trial(&g, &ts, *v, &options, tally)?;
                eprintln!(
                    "N = {n}, trial {trial}, {}: {:.3} s",
                    v.name,
                    tally.seconds.last().unwrap()
                );
            }
        }
        for (v, t) in variants.iter().zip(&tallies) {
            let mean = t.seconds.iter().sum::<f64>() / t.seconds.len().max(1) as f64;
            let bound = if t.limit > 0 { ">= " } else { "" };
            writeln!(
                table,
                "| {n} | {} | {} | {bound}{:.3} | {bound}{:.3} | {} | {} | {} |",
                v.name,
                t.binaries,
                median(&t.seconds),
                mean,
                t.feasible,
                t.infeasible,
                t.limit
            )
            .unwrap();
        }
    }
    if let Some(dir) = std::path::Path::new(out).parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(out, &table).map_err(|e| format!("{out}: {e}"))?;
    print!("{table}");
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    let result = match cli.command {
        Command::IkTable2 {
            trials,
            cells,
            time_limit,
            gripper,
            variants,
            out,
        } => ik_table2(trials, &cells, time_limit, &gripper, &variants, &out),
        Command::IkEncodings {
            trials,
            cells,
            time_limit,
            gripper,
            encodings,
            algorithms,
            export,
            out,
        } => ik_encodings::ik_encodings(&ik_encodings::EncodingBench {
            trials,
            cells: &cells,
            time_limit,
            gripper: &gripper,
            encodings: &encodings,
            algorithms: &algorithms,
            export: Some(&export),
            out: &out,
        }),
        Command::IkEndToEnd {
            trials,
            cells,
            time_limit,
            gripper,
            algorithm,
            export,
            scip,
            out,
        } => micp_algorithm(&algorithm).and_then(|a| {
            ik_end_to_end::ik_end_to_end(&ik_end_to_end::EndToEndBench {
                trials,
                cells: &cells,
                time_limit,
                gripper: &gripper,
                algorithm: a,
                algorithm_name: &algorithm,
                export: &export,
                scip: scip.as_deref(),
                out: &out,
            })
        }),
        Command::Table3 { plan, set, out } => table3(&plan, &set, &out),
        Command::Scale {
            plan,
            object,
            gripper,
            size,
            factors,
            out,
        } => scale_table(&plan, &object, &gripper, size, &factors, &out),
        Command::Anneal {
            plan,
            set,
            factor,
            iterations,
            out,
        } => anneal_table::anneal_table(&plan, &set, factor, iterations, &out),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mixcone-grasp-bench: {e}");
            ExitCode::from(2)
        }
    }
}
