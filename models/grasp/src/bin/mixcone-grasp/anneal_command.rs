//! `mixcone-grasp anneal`: the annealing baseline with the plan command's
//! outputs (result JSON, grasp picture, scene).

use mixcone_grasp::report::progress::Progress;
use mixcone_grasp::{
    anneal_observed, AnnealObserver, AnnealOptions, AnnealResult, GraspError, Gripper, Object,
};
use serde_json::{json, Value};

use crate::commands::pretty;
use crate::output::{contacts, gripper_pose, load_scene, residuals, write_files, HandSource};
use crate::render;

/// The `anneal` command's settings.
pub struct AnnealArgs {
    pub object: Option<String>,
    pub scale: f64,
    pub gripper: HandSource,
    pub options: AnnealOptions,
    pub out: Option<String>,
    pub quiet: bool,
    pub json: bool,
}

/// The walk's progress (a bar over the steps), then the checks'.
struct AnnealProgress {
    shown: Progress,
    iterations: u64,
}

impl AnnealObserver for AnnealProgress {
    fn step(&mut self, steps: usize, energy: f64, best_energy: f64) {
        self.shown.update(steps as u64, || {
            format!("step {steps} | energy {energy:.2} | lowest {best_energy:.2}")
        });
    }

    fn checked(&mut self, checked: usize, of: usize) {
        self.shown.update(self.iterations, || {
            format!("checked {checked} of {of} candidates")
        });
    }
}

/// The result JSON: the plan command's grasp keys (`q1`, `q1_search`,
/// `joints`, `gripper_pose`, `contacts`, `seconds`), with `status` "found"
/// (a checked grasp, no proof of optimality) or "none".
pub fn result_json(r: &AnnealResult, object: &str, gripper: &str) -> Value {
    let g = r.grasp.as_ref();
    json!({
        "status": if g.is_some() { "found" } else { "none" },
        "q1": g.map(|g| g.q1),
        "q1_upper": g.map(|g| g.q1_upper),
        "q1_search": g.map(|g| g.q1_search),
        "residuals": g.map(|g| residuals(&g.check)),
        "joints": g.map(|g| g.ik.joints.clone()),
        "gripper_pose": g.map(gripper_pose),
        "contacts": g.map(|g| contacts(&g.contacts)),
        "contact_model": match r.contacts {
            mixcone_grasp::AnnealContacts::Samples => "samples",
            mixcone_grasp::AnnealContacts::Surface => "surface",
        },
        "samples": g.map(|g| g.samples.clone()),
        "iterations": r.iterations,
        "accepted": r.accepted,
        "grasping_steps": r.grasping_steps,
        "best_energy": r.best_energy,
        "candidates": r.candidates,
        "checked": r.checked,
        "unresolved_checks": r.unresolved_checks,
        "micp_solves": r.micp_solves,
        "seconds": {
            "anneal": r.anneal_seconds,
            "check": r.check_seconds,
            "total": r.anneal_seconds + r.check_seconds,
        },
        "object": object,
        "gripper": gripper,
    })
}

pub fn anneal_command(args: &AnnealArgs) -> Result<String, GraspError> {
    let (object, object_name, gripper) =
        load_scene(args.object.as_deref(), args.scale, &args.gripper)?;
    let iterations = args.options.iterations as u64;
    let mut progress = AnnealProgress {
        shown: Progress::new(args.quiet, Some(iterations), "steps"),
        iterations,
    };
    let result = anneal_observed(&object, &gripper, &args.options, &mut progress)?;
    progress.shown.finish();
    let v = result_json(&result, &object_name, &gripper.name);
    if let Some(dir) = &args.out {
        write_outputs(dir, &v, &result, &object, &gripper, args.options.mu)?;
    }
    Ok(if args.json {
        pretty(&v)
    } else {
        let g = result.grasp.as_ref();
        format!(
            "{}: Q1 {} (search {}), {} steps ({} with every contact), {} of {} candidates checked, {:.2} s{}",
            if g.is_some() { "found" } else { "none" },
            g.map_or("-".into(), |g| format!("{:.5}", g.q1)),
            g.map_or("-".into(), |g| format!("{:.5}", g.q1_search)),
            result.iterations,
            result.grasping_steps,
            result.checked,
            result.candidates,
            result.anneal_seconds + result.check_seconds,
            args.out.as_ref().map_or(String::new(), |d| format!("; wrote {d}/result.json")),
        )
    })
}

fn write_outputs(
    dir: &str,
    v: &Value,
    result: &AnnealResult,
    object: &Object,
    gripper: &Gripper,
    mu: f64,
) -> Result<(), GraspError> {
    let mut files = vec![("result.json", pretty(v))];
    if let Some(g) = &result.grasp {
        files.push(("grasp.svg", render::grasp_svg(object, gripper, g)));
        files.push(("scene.obj", render::scene_obj(object, gripper, g)));
    }
    write_files(dir, &files)?;
    let dir = std::path::Path::new(dir);
    mixcone_grasp::report::plots::anneal_energy(&result.history, &dir.join("anneal"))?;
    if let Some(g) = &result.grasp {
        render::grasp_views_png(object, gripper, g, mu, &dir.join("grasp.png"))?;
        render::scene_glb(object, gripper, g, mu, &dir.join("scene.glb"))?;
    }
    Ok(())
}
