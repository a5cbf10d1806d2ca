//! The `mixcone-grasp` command: JSON keys of every subcommand (a contract),
//! one-line errors with exit code 2.

use std::process::Command;

use serde_json::Value;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mixcone-grasp"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}\n{out}"))
}

fn object(name: &str) -> String {
    mixcone_grasp::object::catalogue::path(name)
        .display()
        .to_string()
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mixcone-grasp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn sample_prints_points_normals_and_spacing() {
    let cylinder = object("cylinder.obj");
    let args = [
        "sample", "--object", &cylinder, "--points", "20", "--seed", "3", "--json",
    ];
    let v = json(&args);
    assert_eq!(v["points"].as_array().unwrap().len(), 20);
    assert_eq!(v["outward_normals"].as_array().unwrap().len(), 20);
    assert!(v["min_distance"].as_f64().unwrap() > 0.0);
    // deterministic for a seed
    assert_eq!(v, json(&args));
}

#[test]
fn tree_prints_every_node_with_its_bounds() {
    let v = json(&[
        "tree",
        "--object",
        &object("duck_vhacd.obj"),
        "--scale",
        "0.1",
        "--points",
        "16",
        "--eps",
        "0.1",
        "--json",
    ]);
    assert_eq!(v["points"].as_array().unwrap().len(), 16);
    assert_eq!(v["inward_normals"].as_array().unwrap().len(), 16);
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 31);
    for key in [
        "members",
        "center",
        "radius2",
        "axis",
        "cone_eps",
        "eps_prime",
    ] {
        assert!(nodes.iter().all(|n| !n[key].is_null()), "{key}");
    }
    assert_eq!(nodes[0]["members"].as_array().unwrap().len(), 16);
}

#[test]
fn metric_reads_contacts_and_prints_q1_and_qvew() {
    let file = temp("contacts.json");
    // three contacts around the cylinder's middle, pushing inwards
    let contacts = serde_json::json!({
        "points": [[0.05, 0.0, 0.0], [-0.025, 0.043, 0.0], [-0.025, -0.043, 0.0]],
        "inward_normals": [[-1.0, 0.0, 0.0], [0.5, -0.866, 0.0], [0.5, 0.866, 0.0]],
    });
    std::fs::write(&file, contacts.to_string()).unwrap();
    let path = file.display().to_string();
    let v = json(&[
        "metric",
        "--object",
        &object("cylinder.obj"),
        "--contacts",
        &path,
        "--mu",
        "0.7",
        "--json",
    ]);
    let (q1, qvew) = (v["q1"].as_f64().unwrap(), v["qvew"].as_f64().unwrap());
    assert!(q1 > 0.0 && qvew > 0.0, "{v}");
    assert!(v["q1_search"].as_f64().unwrap() >= q1 - 1e-12);
    // the certified bracket: q1 is its lower bound
    let upper = v["q1_upper"].as_f64().unwrap();
    assert!(q1 <= upper && v["gap"].as_f64().unwrap() <= 1e-3, "{v}");
    assert_eq!(v["force_closure"], serde_json::json!(true));
    let frictionless = json(&[
        "metric",
        "--object",
        &object("cylinder.obj"),
        "--contacts",
        &path,
        "--mu",
        "0",
        "--json",
    ]);
    assert_eq!(
        frictionless["q1"].as_f64().unwrap(),
        0.0,
        "three planar frictionless contacts resist no out-of-plane force"
    );
}

#[test]
fn fk_prints_links_fingertips_joints_and_limits() {
    for (gripper, dofs) in [
        ("three-finger", 9),
        ("three-finger-small", 9),
        ("barrett", 4),
    ] {
        for joints in ["mid", "random:7"] {
            let v = json(&["fk", "--gripper", gripper, "--joints", joints, "--json"]);
            assert_eq!(v["joints"].as_array().unwrap().len(), dofs);
            assert_eq!(v["joint_limits"].as_array().unwrap().len(), dofs);
            assert_eq!(v["fingertips"].as_array().unwrap().len(), 3);
            let link = &v["links"][0];
            assert_eq!(link["rotation"].as_array().unwrap().len(), 3);
            assert_eq!(link["translation"].as_array().unwrap().len(), 3);
            assert!(link["name"].is_string());
            let n = &v["fingertips"][0]["normal"];
            let norm: f64 = (0..3)
                .map(|i| n[i].as_f64().unwrap().powi(2))
                .sum::<f64>()
                .sqrt();
            assert!((norm - 1.0).abs() < 1e-9);
        }
    }
    let v = json(&[
        "fk",
        "--gripper",
        "barrett",
        "--joints",
        "0,0.5,0.5,0.5",
        "--json",
    ]);
    assert_eq!(v["joints"], serde_json::json!([0.0, 0.5, 0.5, 0.5]));
    // a gripper file works like a built-in name
    let file = mixcone_grasp::hand::gripper::builtin_path("barrett");
    let w = json(&[
        "fk",
        "--gripper",
        &file.display().to_string(),
        "--joints",
        "0,0.5,0.5,0.5",
        "--json",
    ]);
    assert_eq!(v["fingertips"], w["fingertips"]);
}

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    let cases: Vec<Vec<String>> = vec![
        vec!["sample".into(), "--object".into(), "no-such.obj".into()],
        vec![
            "sample".into(),
            "--object".into(),
            object("prism.obj"),
            "--points".into(),
            "1".into(),
        ],
        vec![
            "tree".into(),
            "--object".into(),
            object("prism.obj"),
            "--eps".into(),
            "-1".into(),
        ],
        vec![
            "fk".into(),
            "--gripper".into(),
            "barrett".into(),
            "--joints".into(),
            "1,2".into(),
        ],
        vec![
            "fk".into(),
            "--gripper".into(),
            "barrett".into(),
            "--joints".into(),
            "0,9,0,0".into(),
        ],
        vec![
            "fk".into(),
            "--gripper".into(),
            "no-such-hand".into(),
            "--joints".into(),
            "mid".into(),
        ],
        vec![
            "fk".into(),
            "--gripper".into(),
            "barrett".into(),
            "--joints".into(),
            "random:x".into(),
        ],
        vec![
            "metric".into(),
            "--object".into(),
            object("prism.obj"),
            "--contacts".into(),
            "missing.json".into(),
        ],
        vec!["sample".into(), "--points".into(), "3".into()],
    ];
    for args in cases {
        let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let (code, out, err) = run(&a);
        assert_eq!(code, 2, "{a:?}: {out} {err}");
        assert!(out.is_empty(), "{a:?}");
        if !a.contains(&"3") {
            assert_eq!(err.trim().lines().count(), 1, "{a:?}: {err}");
            assert!(err.starts_with("mixcone-grasp: "), "{err}");
        }
    }
}

/// A targets file for the fingertips of `gripper` at `joints`, and the file's path.
fn targets_at(gripper: &str, joints: &str, name: &str) -> String {
    targets_of(&["--gripper", gripper], joints, name)
}

/// [`targets_at`] for a gripper given by its arguments (a URDF hand's too).
fn targets_of(hand: &[&str], joints: &str, name: &str) -> String {
    let mut args = vec!["fk"];
    args.extend_from_slice(hand);
    args.extend(["--joints", joints, "--json"]);
    let fk = json(&args);
    let tips = fk["fingertips"].as_array().unwrap();
    let v = serde_json::json!({
        "points": tips.iter().map(|t| t["point"].clone()).collect::<Vec<_>>(),
        "inward_normals": tips.iter().map(|t| t["normal"].clone()).collect::<Vec<_>>(),
    });
    let path = temp(name);
    std::fs::write(&path, v.to_string()).unwrap();
    path.display().to_string()
}

#[test]
fn ik_prints_the_contract_keys_and_exports_the_micp() {
    let targets = targets_at("three-finger", "random:16", "ik-targets.json");
    let cbf = temp("ik.cbf");
    let cbf = cbf.to_str().unwrap();
    let v = json(&[
        "ik",
        "--gripper",
        "three-finger",
        "--targets",
        &targets,
        "--cells",
        "2",
        "--json",
        "--export",
        cbf,
    ]);
    for key in [
        "feasible",
        "joints",
        "object_pose",
        "binaries",
        "seconds",
        "collisions_added",
        "residuals",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["feasible"], true);
    assert_eq!(v["status"], "feasible");
    assert_eq!(v["binaries"], 12);
    assert_eq!(v["joints"].as_array().unwrap().len(), 9);
    let rotation = &v["object_pose"]["rotation"];
    assert_eq!(rotation.as_array().unwrap().len(), 3);
    assert_eq!(v["object_pose"]["translation"].as_array().unwrap().len(), 3);
    assert!(v["residuals"]["position"].as_f64().unwrap() < 1e-4);
    // the exported MICP reads back with the same binaries
    let model = mixcone::io::read_model(cbf).unwrap();
    // (CBF has integer columns; the 0/1 bounds make them binaries)
    let stats = model.stats();
    assert_eq!(stats.binaries + stats.integers, 12);
    assert!(stats.cones >= 3);
    // straight to the MICP with branch-and-bound: feasible too, in one or more solves
    let v = json(&[
        "ik",
        "--gripper",
        "three-finger",
        "--targets",
        &targets,
        "--cells",
        "2",
        "--json",
        "--no-local",
        "--backend",
        "bnb",
    ]);
    assert_eq!(v["feasible"], true, "{v}");
    assert!(v["micp_solves"].as_u64().unwrap() >= 1);
    // each MICP solve says so on stderr, unless --quiet
    let args = [
        "ik",
        "--gripper",
        "three-finger",
        "--targets",
        &targets,
        "--cells",
        "2",
        "--no-local",
        "--backend",
        "bnb",
    ];
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("ik: MICP solve 1"), "{err}");
    let (_, _, err) = run(&[&args[..], &["--quiet"]].concat());
    assert!(!err.contains("ik: MICP solve"), "{err}");
}

/// The whole command has a time limit by default; a run that ends at it
/// says `limit` and exits with 1, and proves nothing.
#[test]
fn ik_ends_at_its_total_time_limit_with_status_limit() {
    // fingertips of a configuration whose fingers overlap each other
    let targets = targets_at(
        "three-finger",
        "0,0.5,0.75,0,0.5,0,0,0.5,0.75",
        "ik-self-colliding.json",
    );
    let (code, out, err) = run(&[
        "ik",
        "--gripper",
        "three-finger",
        "--targets",
        &targets,
        "--cells",
        "2",
        "--no-local",
        "--total-time-limit",
        "1e-9",
        "--json",
    ]);
    assert_eq!(code, 1, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "limit", "{v}");
    assert_eq!(v["feasible"], false);
    assert!(v["unresolved"].as_str().unwrap().contains("budget"), "{v}");
    // a limit that is no time at all is refused
    let (code, _, err) = run(&[
        "ik",
        "--gripper",
        "three-finger",
        "--targets",
        &targets,
        "--total-time-limit",
        "-1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--total-time-limit"), "{err}");
}

#[test]
fn ik_proves_targets_beyond_reach_infeasible_with_both_formulations() {
    let far = temp("ik-far.json");
    std::fs::write(
        &far,
        r#"{"points": [[0.0, 0.5, 0.0], [0.0, -0.5, 0.0]], "inward_normals": [[0, -1, 0], [0, 1, 0]]}"#,
    )
    .unwrap();
    let far = far.to_str().unwrap();
    let two = env!("CARGO_MANIFEST_DIR").to_string() + "/tests/data/two-finger.json";
    for formulation in ["ours", "dai"] {
        let v = json(&[
            "ik",
            "--gripper",
            &two,
            "--targets",
            far,
            "--cells",
            "2",
            "--formulation",
            formulation,
            "--json",
        ]);
        assert_eq!(v["feasible"], false, "{formulation}: {v}");
        assert_eq!(v["status"], "infeasible", "{formulation}: {v}");
        assert!(v["joints"].is_null());
    }
    // a target count that does not match the fingers
    let (code, _, err) = run(&["ik", "--gripper", "three-finger", "--targets", far]);
    assert_eq!(code, 2);
    assert!(err.contains("3 fingers"), "{err}");
    // the Dai et al. formulation refuses coupled joints
    let targets = targets_at("barrett", "mid", "ik-barrett.json");
    let (code, _, err) = run(&[
        "ik",
        "--gripper",
        "barrett",
        "--targets",
        &targets,
        "--formulation",
        "dai",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("own degree of freedom"), "{err}");
}

#[test]
fn plan_prints_the_contract_keys_and_writes_its_files() {
    // the embedded object scaled far beyond the hand: proven infeasible at once
    let out = temp("plan-out");
    let out = out.to_str().unwrap();
    let v = json(&[
        "plan", "--points", "12", "--cells", "2", "--scale", "20", "--quiet", "--json", "--out",
        out,
    ]);
    for key in [
        "status",
        "q1",
        "q1_upper",
        "gap",
        "q1_search",
        "joints",
        "gripper_pose",
        "contacts",
        "nodes",
        "cut_by_bound",
        "cut_by_kinematics",
        "micp_solves",
        "local_hits",
        "seconds",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["status"], "infeasible");
    assert!(v["q1"].is_null() && v["joints"].is_null());
    assert!(v["cut_by_kinematics"].as_u64().unwrap() > 0);
    for phase in ["precompute", "search", "micp", "local", "total"] {
        assert!(v["seconds"][phase].as_f64().unwrap() >= 0.0, "{phase}");
    }
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{out}/result.json")).unwrap())
            .unwrap();
    assert_eq!(written["status"], "infeasible");
    let svg = std::fs::read_to_string(format!("{out}/convergence.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("polyline") && svg.contains("BBNodes"));
    let png = std::fs::read(format!("{out}/convergence.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // bad options are one-line errors
    let (code, _, err) = run(&["plan", "--points", "2"]);
    assert_eq!(code, 2);
    assert!(err.contains("one sample per finger"), "{err}");
}

#[test]
fn anneal_prints_the_plan_keys_and_writes_its_files() {
    let out = temp("anneal-out");
    let out = out.to_str().unwrap();
    let v = json(&[
        "anneal",
        "--points",
        "12",
        "--cells",
        "2",
        "--iterations",
        "3000",
        "--json",
        "--out",
        out,
    ]);
    for key in [
        "status",
        "q1",
        "q1_search",
        "joints",
        "gripper_pose",
        "contacts",
        "samples",
        "iterations",
        "accepted",
        "candidates",
        "checked",
        "micp_solves",
        "seconds",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    // walk 0 finds a grasp on the embedded prism within 3000 steps
    assert_eq!(v["status"], "found", "{v}");
    assert_eq!(v["iterations"], 3000);
    assert_eq!(v["joints"].as_array().unwrap().len(), 9);
    assert_eq!(v["contacts"]["points"].as_array().unwrap().len(), 3);
    let q1 = v["q1"].as_f64().unwrap();
    assert!(q1 >= 0.0 && q1 <= v["q1_search"].as_f64().unwrap() + 1e-12);
    for phase in ["anneal", "check", "total"] {
        assert!(v["seconds"][phase].as_f64().unwrap() >= 0.0, "{phase}");
    }
    let rotation = &v["gripper_pose"]["rotation"];
    assert_eq!(rotation.as_array().unwrap().len(), 3);
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{out}/result.json")).unwrap())
            .unwrap();
    assert_eq!(written["samples"], v["samples"]);
    let svg = std::fs::read_to_string(format!("{out}/grasp.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    assert!(std::fs::read_to_string(format!("{out}/scene.obj"))
        .unwrap()
        .contains("\nf "));
    // the walk's figure (Q1 and energy against steps), the views, the glb
    let figure = std::fs::read_to_string(format!("{out}/anneal.svg")).unwrap();
    assert!(figure.contains("steps") && figure.contains("energy"));
    for png in ["anneal.png", "grasp.png"] {
        assert_eq!(
            &std::fs::read(format!("{out}/{png}")).unwrap()[1..4],
            b"PNG"
        );
    }
    gltf::import(format!("{out}/scene.glb")).expect("a valid glb");
    // a spent check budget checks nothing and claims nothing
    let v = json(&[
        "anneal",
        "--points",
        "12",
        "--cells",
        "2",
        "--iterations",
        "300",
        "--check-time-limit",
        "0",
        "--json",
    ]);
    assert_eq!(v["status"], "none", "{v}");
    assert_eq!(v["checked"], 0);
    assert!(v["candidates"].as_u64().unwrap() > 0, "{v}");
    // bad options are one-line errors
    for (args, says) in [
        (&["anneal", "--points", "2"][..], "one sample per finger"),
        (&["anneal", "--candidates", "0"][..], "candidates"),
        (&["anneal", "--directions", "0"][..], "directions"),
        (&["plan", "--directions", "0"][..], "directions"),
        (&["anneal", "--time-limit", "-1"][..], "time_limit"),
        (&["anneal", "--time-limit", "NaN"][..], "time_limit"),
        (
            &["anneal", "--check-time-limit", "-1"][..],
            "check_time_limit",
        ),
    ] {
        let (code, _, err) = run(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(
            err.contains(says) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}

#[test]
fn batch_shards_cover_every_job_once_and_resume() {
    let dir = temp("batch");
    std::fs::create_dir_all(&dir).unwrap();
    let manifest = dir.join("manifest.json");
    // oversized objects: each job is proven infeasible in milliseconds
    let jobs: Vec<Value> = (0..5)
        .map(|k| {
            serde_json::json!({
                "id": format!("job{k}"),
                "scale": 20.0 + k as f64,
                "options": {"points": 12, "cells": 2, "seed": k},
            })
        })
        .collect();
    std::fs::write(&manifest, serde_json::json!({ "jobs": jobs }).to_string()).unwrap();
    let m = manifest.to_str().unwrap();
    let mut seen = Vec::new();
    for shard in ["0/2", "1/2"] {
        let out = dir.join(format!("out-{}.jsonl", &shard[..1]));
        let o = out.to_str().unwrap();
        let (code, text, err) = run(&["batch", m, "--shard", shard, "--out", o, "--threads", "2"]);
        assert_eq!(code, 0, "{err}");
        assert!(text.contains("run"), "{text}");
        let lines: Vec<Value> = std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        for l in &lines {
            assert_eq!(l["status"], "infeasible", "{l}");
            seen.push(l["id"].as_str().unwrap().to_string());
        }
        // a second run finds every job done and appends nothing
        let (code, text, _) = run(&["batch", m, "--shard", shard, "--out", o]);
        assert_eq!(code, 0);
        assert!(
            text.contains(&format!("{} already done, 0 run", lines.len())),
            "{text}"
        );
        assert_eq!(
            std::fs::read_to_string(&out).unwrap().lines().count(),
            lines.len()
        );
    }
    seen.sort();
    assert_eq!(seen, ["job0", "job1", "job2", "job3", "job4"]);
    // bad shard specs and manifests are one-line errors
    for shard in ["2/2", "x", "1/0"] {
        let (code, _, err) = run(&["batch", m, "--shard", shard]);
        assert_eq!(code, 2, "{shard}");
        assert!(err.contains("--shard"), "{err}");
    }
    std::fs::write(&manifest, r#"{"jobs": [{"options": {"pointz": 3}}]}"#).unwrap();
    let (code, _, err) = run(&["batch", m]);
    assert_eq!(code, 2);
    assert!(err.contains("pointz"), "{err}");
}

fn bh282_args() -> [String; 4] {
    let hands = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hands");
    [
        "--gripper".into(),
        hands
            .join("barrett_hand_description/urdf/bh282.urdf")
            .display()
            .to_string(),
        "--fingertips".into(),
        hands.join("bh282.fingertips.json").display().to_string(),
    ]
}

#[test]
fn fk_takes_a_urdf_hand_and_lists_its_independent_joints_in_file_order() {
    let hand = bh282_args();
    let mut args: Vec<&str> = vec!["fk"];
    args.extend(hand.iter().map(String::as_str));
    args.extend(["--joints", "0.1,0.2,0.3,0.4", "--json"]);
    let v = json(&args);
    assert_eq!(v["joints"], serde_json::json!([0.1, 0.2, 0.3, 0.4]));
    assert_eq!(
        v["joint_names"],
        serde_json::json!([
            "bh_j32_joint",
            "bh_j11_joint",
            "bh_j12_joint",
            "bh_j22_joint"
        ])
    );
    // the file's own rounding of pi
    let spread_upper: f64 = "3.1416".parse().unwrap();
    assert_eq!(v["joint_limits"][1], serde_json::json!([0.0, spread_upper]));
    assert_eq!(v["fingertips"].as_array().unwrap().len(), 3);
    // without its fingertip file a URDF hand is refused in one line
    let (code, _, err) = run(&["fk", "--gripper", &hand[1], "--joints", "mid"]);
    assert_eq!(code, 2);
    assert!(err.contains("--fingertips"), "{err}");
}

#[test]
fn plan_runs_with_the_urdf_barrett_hand_and_finds_the_built_in_hands_optimum() {
    // the ROS description and GraspIt's numbers describe one hand: on the
    // cylinder at the paper's settings both prove the same certified optimum
    let hand = bh282_args();
    let cylinder = object("cylinder.obj");
    let plan_with = |gripper: &[&str]| {
        let mut args = vec![
            "plan",
            "--object",
            &cylinder,
            "--scale",
            "1.092",
            "--time-limit",
            "600",
            "--quiet",
            "--json",
        ];
        args.extend_from_slice(gripper);
        json(&args)
    };
    let urdf = plan_with(&hand.iter().map(String::as_str).collect::<Vec<_>>());
    let builtin = plan_with(&["--gripper", "barrett"]);
    assert_eq!(urdf["status"], "optimal", "{urdf}");
    assert_eq!(builtin["status"], "optimal");
    let (a, b) = (
        urdf["q1"].as_f64().unwrap(),
        builtin["q1"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-3 * b, "{a} against {b}");
    assert_eq!(urdf["joints"].as_array().unwrap().len(), 4);
    assert!(urdf["residuals"].is_object(), "{}", urdf["residuals"]);
}

#[test]
fn ik_reaches_fk_targets_of_the_urdf_hand_through_its_micp_with_the_mimic_joints_coupled() {
    let hand = bh282_args();
    let hand: Vec<&str> = hand.iter().map(String::as_str).collect();
    let path = targets_of(&hand, "0.9,0.6,1.1,0.8", "urdf-ik-targets.json");
    // straight to the MICP: its grid interpolates the URDF's chains, the
    // distal joints following their proximal ones
    let mut args: Vec<&str> = vec!["ik"];
    args.extend_from_slice(&hand);
    args.extend(["--targets", &path, "--cells", "4", "--no-local", "--json"]);
    let v = json(&args);
    assert_eq!(v["status"], "feasible", "{v}");
    assert_eq!(v["joints"].as_array().unwrap().len(), 4);
    assert!(
        v["residuals"]["position"].as_f64().unwrap() < 1e-4,
        "{}",
        v["residuals"]
    );
}

#[test]
fn batch_jobs_take_a_urdf_hand_relative_to_the_manifest() {
    let dir = temp("urdf-batch");
    std::fs::create_dir_all(&dir).unwrap();
    let hands = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hands");
    let manifest = serde_json::json!({"jobs": [{
        "id": "bh282",
        "gripper": hands.join("barrett_hand_description/urdf/bh282.urdf"),
        "fingertips": hands.join("bh282.fingertips.json"),
        "scale": 20.0,
        "options": {"points": 12, "cells": 2}
    }]});
    let file = dir.join("manifest.json");
    std::fs::write(&file, manifest.to_string()).unwrap();
    let out = dir.join("out.jsonl");
    let (code, _, err) = run(&[
        "batch",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let line: Value = serde_json::from_str(
        std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(line["gripper"], "bhand", "{line}");
    assert!(line["status"].is_string(), "{line}");
}

#[test]
fn plan_runs_with_the_urdf_hand_on_every_test_object() {
    // small settings and a short limit: each plan ends with a status, and a
    // grasp it reports passed the exact acceptance
    let hand = bh282_args();
    for name in mixcone_grasp::object::catalogue::NAMES {
        let object = object(name);
        // the Barrett rows of Table III: r_max = 0.076 m
        let r_max = mixcone_grasp::Object::load(&object, 1.0).unwrap().r_max;
        let scale = format!("{}", 0.076 / r_max);
        let mut args = vec![
            "plan",
            "--object",
            &object,
            "--scale",
            &scale,
            "--points",
            "12",
            "--cells",
            "2",
            "--time-limit",
            "10",
            "--quiet",
            "--json",
        ];
        args.extend(hand.iter().map(String::as_str));
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{name}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let status = v["status"].as_str().unwrap();
        assert!(
            ["optimal", "infeasible", "limit"].contains(&status),
            "{name}: {status}"
        );
        if !v["q1"].is_null() {
            assert!(v["q1"].as_f64().unwrap() > 0.0, "{name}");
            assert!(
                v["residuals"]["position"].as_f64().unwrap() <= 1e-5,
                "{name}: {v}"
            );
        }
    }
}
