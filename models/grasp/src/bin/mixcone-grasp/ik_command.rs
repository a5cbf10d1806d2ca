//! `mixcone-grasp ik`: one IK solve with either formulation.

use mixcone_grasp::{
    solve_grasp_ik, DaiModel, GraspError, Gripper, IkAnswer, IkModel, IkOptions, IkRequest,
    LocalOptions, LocalStart, MicpAlgorithm, Object,
};
use serde_json::{json, Value};

use crate::commands::{pretty, read_contacts};
use crate::output::vector;

/// The `ik` command's settings.
pub struct IkArgs {
    pub gripper: String,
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
    pub json: bool,
}

pub fn ik(args: &IkArgs) -> Result<String, GraspError> {
    let g = Gripper::named_or_file(&args.gripper)?;
    let targets = read_contacts(&args.targets)?;
    let object = match &args.object {
        Some((path, scale)) => Some(Object::load(path, *scale)?),
        None => None,
    };
    let options = IkOptions {
        cells: args.cells,
        eps: args.eps,
        algorithm: args.algorithm,
        time_limit: args.time_limit,
        node_limit: None,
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
    // (answer, exact, local_hit, micp_solves, collisions_added, binaries)
    let (answer, exact, local_hit, solves, collisions, binaries) = if args.dai {
        let d = DaiModel::build(&g, &targets, &options)?;
        export(&d.model)?;
        let binaries = d.binaries()?;
        match d.solve(&options)? {
            None => (None, false, false, 1, 0, binaries),
            Some((values, _)) => {
                let a = d.reconstruct(&g, &targets, &values)?;
                let (a, exact) = polish(&g, &targets, object.as_ref(), a, args.eps)?;
                (Some(a), exact, false, 1, 0, binaries)
            }
        }
    } else {
        let model = IkModel::build(&g, &targets, &options)?;
        export(&model.model)?;
        let binaries = model.binaries()?;
        let request = IkRequest {
            ik: options.clone(),
            local: args.local.then(LocalOptions::default),
            directions: args.directions,
            ..Default::default()
        };
        let o = solve_grasp_ik(&g, object.as_ref(), &targets, &request)?;
        if let (None, Some(why)) = (&o.answer, &o.unresolved) {
            return Err(GraspError::Solve {
                what: "IK".into(),
                message: format!("no proof either way: {why}"),
            });
        }
        let binaries = if o.micp_solves > 0 {
            o.binaries
        } else {
            binaries
        };
        (
            o.answer,
            o.exact,
            o.local_hit,
            o.micp_solves,
            o.collisions_added,
            binaries,
        )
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
        "formulation": if args.dai { "dai" } else { "ours" },
        "gripper": g.name,
    });
    Ok(if args.json {
        pretty(&v)
    } else {
        summary(&v, answer.as_ref())
    })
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
    let warm = LocalStart {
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

fn summary(v: &Value, answer: Option<&IkAnswer>) -> String {
    match answer {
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
