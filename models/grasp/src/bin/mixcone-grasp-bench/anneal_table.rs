//! Figs. 7-8 of Liu et al.: the planner's certified Q1 against the annealing
//! baseline's, in the restricted space and in GraspIt's own setting, the
//! baseline given the planner's time, ten times it, and the paper's 45,000
//! steps.

use std::fmt::Write as _;

use mixcone_grasp::{anneal, plan, AnnealContacts, AnnealOptions};

use crate::{object_at, rows_progress, write_table, ObjectSet, PlanArgs};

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
    let mut runs: Vec<String> = vec!["equal time".into()];
    if longer {
        runs.push(format!("{factor}x time"));
    }
    if iterations > 0 {
        runs.push(format!("{iterations} steps"));
    }
    let mut header =
        String::from("| object | gripper | plan status | plan Q1 | plan gap | plan s |");
    let mut rule = String::from("|---|---|---|---|---|---|");
    for run in &runs {
        for model in ["samples", "surface"] {
            write!(header, " anneal Q1 ({model}), {run} | steps | s |").unwrap();
            rule.push_str("---|---|---|");
        }
    }
    header.push_str(" plan against surface baseline |");
    rule.push_str("---|");
    let mut t = format!(
        "# The planner against the annealing baseline (Figs. 7-8 of Liu et al.)\n\n\
         Written by `mixcone-grasp-bench anneal {} {flag} --factor {factor} --iterations {iterations}` (release build) on {}. \
         {scaled} The baseline is GraspIt's simulated annealing with auto-grasp \
         (`mixcone_grasp::anneal`) in two settings. `samples`: its contacts snap to the planner's \
         samples and its candidates pass the planner's kinematics check (the restricted space). \
         `surface`: GraspIt's own setting, the contacts where the fingers close on the surface, \
         settled by the local exact solve. Each runs for the plan's total time (equal time){}, \
         then checks its candidates for at most as long again; its seconds include both.{} \
         Every Q1 is the certified lower bound (`WrenchSpace::q1_certified`, relative gap at most \
         1e-3) of a configuration that passes the exact acceptance (`GraspCheck`); `-`: no grasp \
         found. The last column is the plan's Q1 minus the best surface baseline's.\n\n{header}\n{rule}\n",
        plan_args.describe(),
        mixcone::machine::describe(),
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
    let q =
        |g: Option<&mixcone_grasp::Grasp>| g.map_or("-".to_string(), |g| format!("{:.4}", g.q1));
    let mut progress = rows_progress(set.objects.len() * grippers.len());
    let mut done = 0;
    let mut figures: Vec<Figure> = grippers.iter().map(|_| Figure::default()).collect();
    for o in &set.objects {
        for (gripper, figure) in grippers.iter().zip(&mut figures) {
            let g = &gripper.name;
            progress.update(done, || format!("{o} with {g}: plan, then the baselines"));
            done += 1;
            let object = object_at(o, set.size_for(gripper))?;
            let options = plan_args.options();
            let p = plan(&object, gripper, &options, &mut ()).map_err(|e| e.to_string())?;
            let best = p.grasps.first();
            let mut row = format!(
                "| {o} | {g} | {} | {} | {} | {:.1} |",
                p.status.as_str(),
                q(best),
                p.gap.map_or("-".into(), |g| format!("{g:.1e}")),
                p.seconds.total
            );
            let timed = |scale: f64| AnnealOptions {
                iterations: usize::MAX,
                time_limit: Some(scale * p.seconds.total),
                check_time_limit: Some(scale * p.seconds.total),
                ..AnnealOptions::matching(&options)
            };
            let mut settings = vec![timed(1.0)];
            if longer {
                settings.push(timed(factor));
            }
            if iterations > 0 {
                settings.push(AnnealOptions {
                    iterations,
                    time_limit: None,
                    check_time_limit: Some(600.0),
                    ..AnnealOptions::matching(&options)
                });
            }
            let mut surface_best: Option<f64> = None;
            let mut samples_best: Option<f64> = None;
            for setting in settings {
                for contacts in [AnnealContacts::Samples, AnnealContacts::Surface] {
                    let run = AnnealOptions {
                        contacts,
                        ..setting.clone()
                    };
                    let a = anneal(&object, gripper, &run).map_err(|e| e.to_string())?;
                    if let Some(found) = &a.grasp {
                        let best = match contacts {
                            AnnealContacts::Surface => &mut surface_best,
                            AnnealContacts::Samples => &mut samples_best,
                        };
                        *best = Some(best.map_or(found.q1, |b: f64| b.max(found.q1)));
                    }
                    write!(
                        row,
                        " {} | {} | {:.1} |",
                        q(a.grasp.as_ref()),
                        a.iterations,
                        a.anneal_seconds + a.check_seconds
                    )
                    .unwrap();
                }
            }
            figure.labels.push(crate::short_name(o));
            figure.plan.push(best.map(|g| g.q1));
            figure.samples.push(samples_best);
            figure.surface.push(surface_best);
            let planned = best.map_or(0.0, |g| g.q1);
            write!(
                row,
                " {} |",
                surface_best.map_or("above (no baseline grasp)".into(), |b| format!(
                    "{:+.4}",
                    planned - b
                ))
            )
            .unwrap();
            progress.println(&row);
            writeln!(t, "{row}").unwrap();
        }
    }
    progress.finish();
    write_table(out, &t)?;
    for (gripper, figure) in grippers.iter().zip(figures) {
        figure.draw(out, &gripper.name)?;
    }
    Ok(())
}

/// One gripper's figure of the anneal table: per object, the plan's and
/// the best baselines' Q1.
#[derive(Default)]
struct Figure {
    labels: Vec<String>,
    plan: Vec<Option<f64>>,
    samples: Vec<Option<f64>>,
    surface: Vec<Option<f64>>,
}

impl Figure {
    /// Writes the figure beside the table `out`, as `<stem>-<gripper>.svg`
    /// and `.png` (the gripper's name kept to letters, digits, `-` and `_`).
    fn draw(self, out: &str, gripper: &str) -> Result<(), String> {
        let name: String = gripper
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        mixcone_grasp::report::plots::bar_figure(
            &crate::figure_stem(out, &format!("-{name}")),
            &format!(
                "Certified Q1, {gripper}: the planner against annealing (Figs. 7-8 of Liu et al.)"
            ),
            "Q1 (certified lower bound)",
            &self.labels,
            &[
                ("plan", self.plan),
                ("anneal, samples (best run)", self.samples),
                ("anneal, surface (best run)", self.surface),
            ],
        )
        .map_err(|e| e.to_string())
    }
}
