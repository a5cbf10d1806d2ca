//! Figs. 7-8 of the seed paper: the planner's Q1 against the annealing
//! baseline's, the baseline given the planner's time, ten times it, and the
//! paper's 45,000 steps.

use std::fmt::Write as _;

use mixcone_grasp::{anneal, plan, AnnealOptions};

use crate::{object_at, write_table, ObjectSet, PlanArgs};

/// One row per object and gripper: the plan, then annealing at equal time,
/// at `factor` times the plan's time (when `factor > 1`) and for
/// `iterations` steps (when not 0), in the same restricted space.
pub fn anneal_table(
    plan_args: &PlanArgs,
    set: &ObjectSet,
    factor: f64,
    iterations: usize,
    out: &str,
) -> Result<(), String> {
    let grippers = set.load_grippers()?;
    let (flag, scaled) = set.describe(&grippers);
    let longer = factor > 1.0;
    let mut header = String::from(
        "| object | gripper | plan status | plan Q1 | plan Q1 (search) | plan s | anneal Q1 (search), equal time | steps | s |",
    );
    let mut rule = String::from("|---|---|---|---|---|---|---|---|---|");
    if longer {
        write!(header, " anneal Q1 (search), {factor}x time | steps | s |").unwrap();
        rule.push_str("---|---|---|");
    }
    if iterations > 0 {
        write!(
            header,
            " anneal Q1 (search), {iterations} steps | steps | s |"
        )
        .unwrap();
        rule.push_str("---|---|---|");
    }
    let mut t = format!(
        "# The planner against the annealing baseline (the seed paper's Figs. 7-8)\n\n\
         Written by `mixcone-grasp-bench anneal {} {flag} --factor {factor} --iterations {iterations}` (release build). \
         {scaled} The baseline (GraspIt's simulated annealing with \
         auto-grasp, `mixcone_grasp::anneal`) searches the planner's restricted space: its contacts \
         snap to the same samples and its candidates pass the same kinematics check. It runs for the \
         plan's total time (equal time){}, then checks its candidates for at most as long again; its \
         seconds include both.{} Q1 is the refined value, Q1 (search) the monotone one the \
         planner maximises; `-`: no grasp found.\n\n{header}\n{rule}\n",
        plan_args.describe(),
        if longer {
            format!(" and for {factor} times it")
        } else {
            String::new()
        },
        if iterations > 0 {
            format!(
                " A last run takes {iterations} steps, the paper's count for GraspIt, without a \
                 time limit (its checks at most 600 s)."
            )
        } else {
            String::new()
        },
    );
    let q = |g: Option<&mixcone_grasp::Grasp>| {
        g.map_or("-".to_string(), |g| {
            format!("{:.4} ({:.4})", g.q1, g.q1_search)
        })
    };
    for o in &set.objects {
        for (g, gripper) in set.grippers.iter().zip(&grippers) {
            let object = object_at(o, set.size_for(gripper))?;
            let options = plan_args.options();
            let p = plan(&object, gripper, &options, &mut ()).map_err(|e| e.to_string())?;
            let best = p.grasps.first();
            let mut row = format!(
                "| {o} | {g} | {} | {} | {} | {:.1} |",
                p.status.as_str(),
                best.map_or("-".into(), |b| format!("{:.4}", b.q1)),
                best.map_or("-".into(), |b| format!("{:.4}", b.q1_search)),
                p.seconds.total
            );
            let timed = |scale: f64| AnnealOptions {
                iterations: usize::MAX,
                time_limit: Some(scale * p.seconds.total),
                check_time_limit: Some(scale * p.seconds.total),
                ..AnnealOptions::matching(&options)
            };
            let mut runs = vec![timed(1.0)];
            if longer {
                runs.push(timed(factor));
            }
            if iterations > 0 {
                runs.push(AnnealOptions {
                    iterations,
                    time_limit: None,
                    check_time_limit: Some(600.0),
                    ..AnnealOptions::matching(&options)
                });
            }
            for run in runs {
                let a = anneal(&object, gripper, &run).map_err(|e| e.to_string())?;
                write!(
                    row,
                    " {} | {} | {:.1} |",
                    q(a.grasp.as_ref()),
                    a.iterations,
                    a.anneal_seconds + a.check_seconds
                )
                .unwrap();
            }
            eprintln!("{row}");
            writeln!(t, "{row}").unwrap();
        }
    }
    write_table(out, &t)
}
