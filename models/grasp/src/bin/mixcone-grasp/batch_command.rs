//! `mixcone-grasp batch MANIFEST --shard i/n`: plan many (object, gripper,
//! options) jobs, one JSON line per job, resumable, spread over machines by
//! shard index and over cores with rayon.
//!
//! The manifest is JSON: `{"jobs": [{"id": "duck-3f", "object":
//! "duck.obj", "scale": 0.1, "gripper": "three-finger", "options": {"points":
//! 100, ...}}, ...]}`. `id` defaults to the job's index, `object` to the
//! embedded prism (relative paths are relative to the manifest), `scale` to
//! 1, `gripper` to `three-finger`, `options` to the planner's defaults (any
//! field of `PlanOptions`). Job `k` belongs to shard `i` of `n` when
//! `k mod n = i`, so a job-array scheduler runs `--shard $INDEX/$COUNT`.
//! Jobs whose id already has a result line in the output are skipped.

use std::collections::HashSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use mixcone_grasp::{plan, GraspError, Gripper, Object, PlanOptions};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::{json, Value};

use mixcone_grasp::report::progress::Progress;

use crate::output::HandSource;
use crate::plan_command::result_json;
use mixcone_grasp::{PlanLimits, SearchPolicy};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    jobs: Vec<Job>,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Job {
    #[serde(default)]
    id: Option<String>,
    #[serde(default)]
    object: Option<String>,
    #[serde(default = "one")]
    scale: f64,
    #[serde(default = "three_finger")]
    gripper: String,
    /// A URDF hand's fingertip file (relative to the manifest).
    #[serde(default)]
    fingertips: Option<String>,
    /// Folders of ROS packages for `package://` meshes (relative to the manifest).
    #[serde(default)]
    package_path: Vec<String>,
    #[serde(default)]
    options: PlanOptions,
}

fn one() -> f64 {
    1.0
}

fn three_finger() -> String {
    "three-finger".into()
}

/// `i/n` with `i < n`.
pub fn parse_shard(spec: &str) -> Result<(usize, usize), GraspError> {
    let bad = || GraspError::Input {
        what: "--shard".into(),
        message: format!("expected i/n with 0 <= i < n, got {spec:?}"),
    };
    let (i, n) = spec.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The ids with a result line (not an error line) in `out`.
fn done_ids(out: &Path) -> Result<HashSet<String>, GraspError> {
    let text = match std::fs::read_to_string(out) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(HashSet::new()),
        Err(source) => {
            return Err(GraspError::Io {
                path: out.display().to_string(),
                source,
            })
        }
    };
    Ok(text
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|v| v.get("status").is_some())
        .filter_map(|v| v.get("id").and_then(|i| i.as_str()).map(str::to_string))
        .collect())
}

/// A job's gripper: its fingertip file and package folders are taken
/// relative to the manifest's folder, and so is a gripper file found there
/// (a built-in name stays a name, and any other path is taken as given).
fn hand_of(job: &Job, base: &Path) -> HandSource {
    let beside = base.join(&job.gripper);
    let builtin = Gripper::builtin_names().contains(&job.gripper.as_str());
    HandSource {
        gripper: if !builtin && beside.is_file() {
            beside.display().to_string()
        } else {
            job.gripper.clone()
        },
        fingertips: job.fingertips.as_ref().map(|t| base.join(t)),
        package_path: job.package_path.iter().map(|p| base.join(p)).collect(),
    }
}

fn run_job(job: &Job, base: &Path, time_limit: f64) -> Result<Value, GraspError> {
    let (object, name) = match &job.object {
        Some(p) => {
            let path = base.join(p);
            (Object::load(&path, job.scale)?, path.display().to_string())
        }
        None => (
            mixcone_grasp::object::catalogue::embedded(job.scale)?,
            "prism.obj (embedded)".into(),
        ),
    };
    let gripper = hand_of(job, base).load()?;
    // the jobs are the batch's parallelism: a plan checks one BBNode at a
    // time unless its options ask for more (the plan is the same either way)
    let options = PlanOptions {
        limits: PlanLimits {
            time_limit: job.options.limits.time_limit.or(Some(time_limit)),
            ..job.options.limits.clone()
        },
        policy: SearchPolicy {
            threads: job.options.policy.threads.max(1),
            ..job.options.policy.clone()
        },
        ..job.options.clone()
    };
    let result = plan(&object, &gripper, &options, &mut ())?;
    Ok(result_json(&result, &name, &gripper.name))
}

/// The batch's limits and progress.
pub struct BatchLimits {
    /// Seconds per job whose options give no `time_limit`.
    pub job_time_limit: f64,
    /// No progress bar or lines.
    pub quiet: bool,
}

pub fn batch(
    manifest: &str,
    shard: &str,
    out: Option<&str>,
    threads: Option<usize>,
    limits: &BatchLimits,
) -> Result<String, GraspError> {
    let (i, n) = parse_shard(shard)?;
    let text = std::fs::read_to_string(manifest).map_err(|source| GraspError::Io {
        path: manifest.to_string(),
        source,
    })?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| GraspError::Input {
        what: manifest.to_string(),
        message: format!("line {}: {e}", e.line()),
    })?;
    let base = Path::new(manifest)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let out: PathBuf = out
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(format!("batch-{i}-of-{n}.jsonl")));
    let done = done_ids(&out)?;
    let mine: Vec<(String, Job)> = m
        .jobs
        .iter()
        .enumerate()
        .filter(|(k, _)| k % n == i)
        .map(|(k, j)| (j.id.clone().unwrap_or_else(|| k.to_string()), j.clone()))
        .collect();
    let pending: Vec<&(String, Job)> = mine.iter().filter(|(id, _)| !done.contains(id)).collect();
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&out)
        .map_err(|source| GraspError::Io {
            path: out.display().to_string(),
            source,
        })?;
    let file = Mutex::new(file);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| GraspError::Input {
            what: "--threads".into(),
            message: e.to_string(),
        })?;
    let failures = Mutex::new(0usize);
    let progress = Mutex::new((
        Progress::new(limits.quiet, Some(pending.len() as u64), "jobs"),
        0u64,
    ));
    pool.install(|| {
        pending.par_iter().for_each(|(id, job)| {
            let line = match run_job(job, &base, limits.job_time_limit) {
                Ok(mut v) => {
                    v["id"] = json!(id);
                    v
                }
                Err(e) => {
                    *failures.lock().expect("not poisoned") += 1;
                    json!({"id": id, "error": e.to_string()})
                }
            };
            let mut f = file.lock().expect("not poisoned");
            let _ = writeln!(
                f,
                "{}",
                serde_json::to_string(&line).expect("JSON values serialise")
            );
            let _ = f.flush();
            drop(f);
            let mut p = progress.lock().expect("not poisoned");
            p.1 += 1;
            let (done, status) = (p.1, line["status"].as_str().unwrap_or("error").to_string());
            let total = pending.len();
            p.0.update(done, || {
                format!("job {id}: {status} ({done} of {total} done)")
            });
        });
    });
    progress.into_inner().expect("not poisoned").0.finish();
    let failures = *failures.lock().expect("not poisoned");
    Ok(format!(
        "shard {i}/{n}: {} jobs, {} already done, {} run ({} failed) -> {}",
        mine.len(),
        mine.len() - pending.len(),
        pending.len(),
        failures,
        out.display()
    ))
}
