//! `mixcone-grasp ik`: one IK solve with either formulation.

use mixcone_grasp::{
    solve_grasp_ik, Configuration, DaiModel, GraspError, Gripper, IkAnswer, IkModel, IkOptions,
    IkRequest, LocalOptions, MicpAlgorithm, Object,
};
use serde_json::{json, Value};

use crate::commands::{pretty, read_contacts};
use crate::output::{vector, HandSource};

/// The `ik` command's settings.
pub struct IkArgs {
    pub gripper: HandSource,
    pub targets: String,
    pub object: Option<(String, f64)>,
    pub cells: usize,
    pub eps: f64,
    pub dai: bool,
    pub algorithm: MicpAlgorithm,
    pub export: Option<String>,
    pub local: bool,
    pub directions: usize,
    pub time_limit: Option<f64>,
    pub total_time_limit: f64,
    pub quiet: bool,
    pub json: bool,
}

/// What `ik` settled: a configuration, a proof that none exists, or neither
/// within its limits (`status` in the JSON; exit codes 0, 0 and 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkStatus {
    Feasible,
    Infeasible,
    Limit,
}

impl IkStatus {
    fn as_str(self) -> &'static str {
        match self {
            IkStatus::Feasible => "feasible",
            IkStatus::Infeasible => "infeasible",
            IkStatus::Limit => "limit",
        }
    }

    /// Whether the answer is settled (the command's exit code 0).
    pub fn is_definitive(self) -> bool {
        self != IkStatus::Limit
    }
}

pub fn ik(args: &IkArgs) -> Result<(String, IkStatus), GraspError> {
    if !(args.total_time_limit.is_finite() && args.total_time_limit > 0.0) {
        return Err(GraspError::Input {
            what: "--total-time-limit".into(),
            message: format!(
                "must be a positive number of seconds, got {}",
                args.total_time_limit
            ),
        });
    }
    let g = args.gripper.load()?;
    let targets = read_contacts(&args.targets)?;
    let object = match &args.object {
        Some((path, scale)) => Some(Object::load(path, *scale)?),
        None => None,
    };
    let options = IkOptions {
        cells: args.cells,
        eps: args.eps,
        algorithm: args.algorithm,
        // one MICP (Dai et al.'s) never runs past the whole command's limit
        time_limit: Some(
            args.time_limit
                .map_or(args.total_time_limit, |t| t.min(args.total_time_limit)),
        ),
        node_limit: None,
        progress: !args.quiet,
        ..Default::default()
    };
    let clock = std::time::Instant::now();
    let export = |model: &mixcone::Model| -> Result<(), GraspError> {
        match &args.export {
            Some(path) => mixcone::io::write_model(model, path, &Default::default()).map_err(|e| {
                GraspError::Input {
                    what: "--export".into(),
                    message: e.to_string(),
                }
            }),
            None => Ok(()),
        }
    };
    let mut colliding: Vec<String> = Vec::new();
    let run = if args.dai {
        let d = DaiModel::build(&g, &targets, &options)?;
        export(&d.model)?;
        let binaries = d.binaries()?;
        let micp_clock = std::time::Instant::now();
        let solved = d.solve(&options);
        let micp_seconds = micp_clock.elapsed().as_secs_f64();
        let mut run = IkRun {
            micp_solves: 1,
            binaries,
            micp_seconds,
            first_micp_seconds: micp_seconds,
            ..IkRun::default()
        };
        match solved {
            Ok(None) => {}
            Ok(Some((values, _))) => {
                let a = d.reconstruct(&g, &targets, &values)?;
                let (a, exact) = polish(&g, &targets, object.as_ref(), a, args.eps)?;
                run.answer = Some(a);
                run.exact = exact;
            }
            Err(e) if e.is_unproven_solve() => run.unresolved = Some(e.to_string()),
            Err(e) => return Err(e),
        }
        run
    } else {
        let model = IkModel::build(&g, &targets, &options)?;
        export(&model.model)?;
        let binaries = model.binaries()?;
        let request = IkRequest {
            ik: IkOptions {
                time_limit: args.time_limit,
                ..options.clone()
            },
            local: args.local.then(LocalOptions::default),
            directions: args.directions,
            time_budget: Some(args.total_time_limit),
            ..Default::default()
        };
        let o = solve_grasp_ik(&g, object.as_ref(), &targets, &request)?;
        colliding.clone_from(&o.colliding);
        IkRun {
            answer: o.answer().cloned(),
            exact: o.exact(),
            local_hit: o.local_hit(),
            micp_solves: o.micp_solves,
            collisions_added: o.collisions_added,
            binaries: if o.micp_solves > 0 {
                o.binaries
            } else {
                binaries
            },
            unresolved: o.unresolved().map(|why| why.to_string()),
            micp_seconds: o.micp_seconds,
            first_micp_seconds: o.first_micp_seconds,
        }
    };
    let IkRun {
        answer,
        exact,
        local_hit,
        micp_solves: solves,
        collisions_added: collisions,
        binaries,
        unresolved,
        micp_seconds,
        first_micp_seconds,
    } = run;
    let status = match (&answer, &unresolved) {
        (Some(_), _) => IkStatus::Feasible,
        (None, None) => IkStatus::Infeasible,
        (None, Some(_)) => IkStatus::Limit,
    };
    let seconds = clock.elapsed().as_secs_f64();
    let pose = answer.as_ref().map(|a| {
        let m = a.rotation.matrix();
        json!({
            "rotation": (0..3).map(|i| json!([m[(i, 0)], m[(i, 1)], m[(i, 2)]])).collect::<Vec<_>>(),
            "translation": vector(&a.translation),
        })
    });
    let v = json!({
        "status": status.as_str(),
        "unresolved": unresolved,
        "colliding": colliding,
        "feasible": answer.is_some(),
        "joints": answer.as_ref().map(|a| a.joints.clone()),
        "object_pose": pose,
        "binaries": binaries,
        "seconds": seconds,
        "collisions_added": collisions,
        "residuals": answer.as_ref().map(|a| json!({
            "position": a.position_residual,
            "normal": a.normal_residual,
        })),
        "exact": exact,
        "local_hit": local_hit,
        "micp_solves": solves,
        "micp_seconds": micp_seconds,
        "first_micp_seconds": first_micp_seconds,
        "formulation": if args.dai { "dai" } else { "ours" },
        "gripper": g.name,
    });
    let text = if args.json {
        pretty(&v)
    } else {
        summary(&v, answer.as_ref(), unresolved.as_deref())
    };
    Ok((text, status))
}

/// What one `ik` run found and did.
#[derive(Default)]
struct IkRun {
    answer: Option<IkAnswer>,
    exact: bool,
    local_hit: bool,
    micp_solves: usize,
    collisions_added: usize,
    binaries: usize,
    unresolved: Option<String>,
    /// Seconds in MICP solves, and in the first of them (before any
    /// collision row).
    micp_seconds: f64,
    first_micp_seconds: f64,
}

/// The local solve from a relaxed answer: the exact configuration when it converges.
fn polish(
    g: &Gripper,
    targets: &[mixcone_grasp::Contact],
    object: Option<&Object>,
    a: IkAnswer,
    eps: f64,
) -> Result<(IkAnswer, bool), GraspError> {
    let finger: Vec<_> = targets
        .iter()
        .map(|&c| mixcone_grasp::FingerTarget::Point(c))
        .collect();
    let warm = Configuration {
        joints: a.joints.clone(),
        rotation: a.rotation,
        translation: a.translation,
    };
    let options = LocalOptions {
        eps,
        starts: 1,
        ..Default::default()
    };
    Ok(
        match mixcone_grasp::solve_local(g, &finger, object, Some(&warm), &options)? {
            Some(exact) => (exact, true),
            None => (a, false),
        },
    )
}

fn summary(v: &Value, answer: Option<&IkAnswer>, unresolved: Option<&str>) -> String {
    match answer {
        None if unresolved.is_some() => format!(
            "no proof either way in {:.3} s: {}{}",
            v["seconds"].as_f64().unwrap_or(0.0),
            unresolved.unwrap_or_default(),
            match v["colliding"].as_array() {
                Some(pairs) if !pairs.is_empty() => format!(
                    "; the last MICP answer collides: {}",
                    pairs
                        .iter()
                        .filter_map(|p| p.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                _ => String::new(),
            }
        ),
        None => format!(
            "infeasible (proven by the MICP, {} binaries) in {:.3} s",
            v["binaries"], v["seconds"].as_f64().unwrap_or(0.0)
        ),
        Some(a) => format!(
            "feasible{}: joints {:?}, position residual {:.2e}, normal residual {:.3}, {} binaries, {} MICP solves, {} collisions added, {:.3} s",
            if v["exact"].as_bool() == Some(true) { " (exact)" } else { " (within the grid's resolution)" },
            a.joints.iter().map(|x| (x * 1e4).round() / 1e4).collect::<Vec<_>>(),
            a.position_residual,
            a.normal_residual,
            v["binaries"],
            v["micp_solves"],
            v["collisions_added"],
            v["seconds"].as_f64().unwrap_or(0.0)
        ),
    }
}
