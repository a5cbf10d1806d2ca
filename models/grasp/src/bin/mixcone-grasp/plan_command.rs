//! `mixcone-grasp plan`: the planner with a progress line, a result JSON,
//! pictures and the scene.

use std::time::Instant;

use mixcone_grasp::report::progress::Progress;
use mixcone_grasp::{plan, GraspError, Gripper, Object, PlanObserver, PlanOptions, PlanResult};
use serde_json::{json, Value};

use crate::commands::pretty;
use crate::output::{contacts, gripper_pose, load_scene, residuals, write_files, HandSource};
use crate::render;

/// The `plan` command's settings.
pub struct PlanArgs {
    pub object: Option<String>,
    pub scale: f64,
    pub gripper: HandSource,
    pub options: PlanOptions,
    pub out: Option<String>,
    pub json: bool,
    pub quiet: bool,
}

/// The plan's progress: a bar over its time limit (seconds) on a
/// terminal, one line a second otherwise.
struct PlanProgress {
    clock: Instant,
    shown: Progress,
}

impl PlanObserver for PlanProgress {
    fn update(&mut self, nodes: u64, incumbent: f64, bound: f64, micp_solves: u64) {
        let now = self.clock.elapsed().as_secs_f64();
        self.shown.update(now as u64, || {
            let gap = if incumbent > 0.0 {
                format!("{:.2}%", 100.0 * (bound - incumbent) / incumbent)
            } else {
                "inf".to_string()
            };
            format!(
                "nodes {nodes} | incumbent Q1 {incumbent:.5} | bound {bound:.5} | gap {gap} | MICP solves {micp_solves} | {now:.1} s"
            )
        });
    }
}

pub fn result_json(r: &PlanResult, object: &str, gripper: &str) -> Value {
    let best = r.grasps.first();
    let grasps: Vec<Value> = r
        .grasps
        .iter()
        .map(|g| {
            json!({
                "q1": g.q1, "q1_upper": g.q1_upper, "q1_search": g.q1_search,
                "joints": g.ik.joints, "samples": g.samples,
                "contacts": contacts(&g.contacts), "residuals": residuals(&g.check),
            })
        })
        .collect();
    let mut v = json!({
        "status": r.status.as_str(),
        "q1": best.map(|g| g.q1),
        "q1_upper": best.map(|g| g.q1_upper),
        "q1_search": best.map(|g| g.q1_search),
        "bound": r.bound,
        "gap": r.gap,
        "residuals": best.map(|g| residuals(&g.check)),
        "joints": best.map(|g| g.ik.joints.clone()),
        "gripper_pose": best.map(gripper_pose),
        "contacts": best.map(|g| contacts(&g.contacts)),
        "seconds": r.seconds,
        "grasps": grasps,
        "object": object,
        "gripper": gripper,
    });
    // the counts, one key each (`nodes`, `micp_solves`, ...)
    if let (Some(out), Ok(Value::Object(stats))) =
        (v.as_object_mut(), serde_json::to_value(r.stats))
    {
        out.extend(stats);
    }
    v
}

pub fn plan_command(args: &PlanArgs) -> Result<String, GraspError> {
    let (object, object_name, gripper) =
        load_scene(args.object.as_deref(), args.scale, &args.gripper)?;
    let mut progress = PlanProgress {
        clock: Instant::now(),
        shown: Progress::new(
            args.quiet,
            args.options.limits.time_limit.map(|t| t.ceil() as u64),
            "s",
        ),
    };
    let result = plan(&object, &gripper, &args.options, &mut progress)?;
    progress.shown.finish();
    let v = result_json(&result, &object_name, &gripper.name);
    if let Some(dir) = &args.out {
        write_outputs(dir, &v, &result, &object, &gripper, args.options.problem.mu)?;
    }
    Ok(if args.json {
        pretty(&v)
    } else {
        let best = result.grasps.first();
        format!(
            "{}: Q1 {} (certified, gap {}; search {}), {} nodes ({} cut by bound, {} by kinematics), {} MICP solves, {} local hits, {:.2} s{}",
            result.status.as_str(),
            best.map_or("-".into(), |g| format!("{:.5}", g.q1)),
            result.gap.map_or("-".into(), |g| format!("{:.2e}", g)),
            best.map_or("-".into(), |g| format!("{:.5}", g.q1_search)),
            result.stats.nodes,
            result.stats.cut_by_bound,
            result.stats.cut_by_kinematics,
            result.stats.micp_solves,
            result.stats.local_hits,
            result.seconds.total,
            args.out.as_ref().map_or(String::new(), |d| format!("; wrote {d}/result.json and pictures")),
        )
    })
}

fn write_outputs(
    dir: &str,
    v: &Value,
    result: &PlanResult,
    object: &Object,
    gripper: &Gripper,
    mu: f64,
) -> Result<(), GraspError> {
    let mut files = vec![("result.json", pretty(v))];
    if let Some(best) = result.grasps.first() {
        files.push(("grasp.svg", render::grasp_svg(object, gripper, best)));
        files.push(("scene.obj", render::scene_obj(object, gripper, best)));
    }
    write_files(dir, &files)?;
    let dir = std::path::Path::new(dir);
    mixcone_grasp::report::plots::convergence(&result.history, &dir.join("convergence"))?;
    if let Some(best) = result.grasps.first() {
        render::grasp_views_png(object, gripper, best, mu, &dir.join("grasp.png"))?;
        render::scene_glb(object, gripper, best, mu, &dir.join("scene.glb"))?;
    }
    Ok(())
}
