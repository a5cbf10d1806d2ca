//! The `mixcone` command: JSON keys, exit codes, conversions.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn mixcone(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mixcone"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn instance(path: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/instances")
        .join(path)
        .display()
        .to_string()
}

fn temp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("mixcone-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).display().to_string()
}

#[test]
fn solve_json_has_the_contract_keys_and_exit_zero() {
    let (code, out, _) = mixcone(&["solve", &instance("sos/ex1sos.mps"), "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    for key in [
        "status",
        "objective",
        "bound",
        "nodes",
        "seconds",
        "backend",
        "values",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["status"], "optimal");
    assert!((v["objective"].as_f64().unwrap() + 9.0).abs() < 1e-6);
    assert_eq!(v["values"]["x3"].as_f64().map(f64::round), Some(3.0));
}

#[test]
fn both_encodings_and_backends_by_flag() {
    for enc in ["log", "linear"] {
        let (code, out, err) = mixcone(&[
            "solve",
            &instance("sos/pcu_0.1.mps"),
            "--sos-encoding",
            enc,
            "--backend",
            "highs",
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert!((v["objective"].as_f64().unwrap() - 0.185145653).abs() < 1e-6);
        assert_eq!(v["backend"], "highs");
        // HiGHS branches on pcu_0.1; its node count (an int64 info) is reported
        assert!(v["nodes"].as_u64().unwrap() >= 1, "{v}");
    }
}

#[test]
fn bad_input_exits_two_with_file_and_line() {
    let path = temp("broken.mps");
    std::fs::write(
        &path,
        "NAME x\nROWS\n N obj\nCOLUMNS\n    x obj one\nENDATA\n",
    )
    .unwrap();
    let (code, out, err) = mixcone(&["solve", &path]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(&format!("{path}:5:")), "{err}");
    let (code, _, err) = mixcone(&["solve", "nonexistent.cbf"]);
    assert_eq!(code, 2);
    assert!(err.contains("nonexistent.cbf"), "{err}");
    let (code, _, _) = mixcone(&["solve", &path, "--backend", "nonsense"]);
    assert_eq!(code, 2, "usage errors exit 2");
    let (code, _, _) = mixcone(&["frobnicate"]);
    assert_eq!(code, 2);
}

#[test]
fn the_time_limit_has_a_default_and_takes_inf_but_no_negative() {
    let (code, out, _) = mixcone(&["solve", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("[default: 600]"), "{out}");
    let file = instance("sos/ex1sos.mps");
    let (code, out, _) = mixcone(&["solve", &file, "--time-limit", "inf", "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "optimal");
    for bad in ["-1", "nan"] {
        let (code, out, err) = mixcone(&["solve", &file, "--time-limit", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(out.is_empty() && err.contains("--time-limit"), "{err}");
    }
}

#[test]
fn a_cutoff_beyond_the_optimum_is_a_proof() {
    // ex1sos minimises to -9
    let file = instance("sos/ex1sos.mps");
    for backend in ["highs", "bnb", "oa"] {
        for (cutoff, status) in [("-9.5", "cutoff"), ("-8.5", "optimal")] {
            let (code, out, err) = mixcone(&[
                "solve",
                &file,
                "--backend",
                backend,
                "--cutoff",
                cutoff,
                "--json",
                "--quiet",
            ]);
            assert_eq!(code, 0, "{backend}: {err}");
            let v: Value = serde_json::from_str(&out).unwrap();
            assert_eq!(v["status"], status, "{backend} {cutoff}: {v}");
            if status == "optimal" {
                assert!(
                    (v["objective"].as_f64().unwrap() + 9.0).abs() < 1e-6,
                    "{backend}: {v}"
                );
            }
        }
    }
    let (code, _, err) = mixcone(&["solve", &file, "--cutoff", "NaN"]);
    assert_eq!(code, 2);
    assert!(err.contains("--cutoff"), "{err}");
}

#[test]
fn infeasible_is_definitive() {
    let path = temp("infeasible.json");
    let mut m = mixcone::Model::new();
    let x = m.continuous(0.0, 1.0).unwrap();
    m.add(x.geq(2.0)).unwrap();
    std::fs::write(&path, m.to_json()).unwrap();
    let (code, out, _) = mixcone(&["solve", &path, "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "infeasible");
    assert!(v["objective"].is_null());
}

#[test]
fn stats_json_counts_before_and_after_encoding() {
    let (code, out, _) = mixcone(&["stats", &instance("sos/pcu_0.1.mps"), "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    for side in ["original", "encoded"] {
        for key in ["variables", "binaries", "integers", "rows", "cones", "sos"] {
            assert!(v[side][key].is_u64(), "{side}.{key}");
        }
    }
    assert_eq!(v["original"]["sos"], 15);
    assert_eq!(v["encoded"]["sos"], 0);
    // 12 sets of 13 members (4 bits each) and 3 of 4 members (2 bits each)
    let added =
        v["encoded"]["binaries"].as_u64().unwrap() - v["original"]["binaries"].as_u64().unwrap();
    assert_eq!(added, 12 * 4 + 3 * 2);
    let (_, out, _) = mixcone(&[
        "stats",
        &instance("sos/pcu_0.1.mps"),
        "--json",
        "--sos-encoding",
        "linear",
    ]);
    let v: Value = serde_json::from_str(&out).unwrap();
    let added =
        v["encoded"]["binaries"].as_u64().unwrap() - v["original"]["binaries"].as_u64().unwrap();
    assert_eq!(added, 12 * 12 + 3 * 3);
}

#[test]
fn converted_sos_instances_solve_to_the_same_optimum() {
    for (file, optimum) in [
        ("sos/findRoot.mps", 1.0),
        ("sos/pcu_0.1.mps", 0.185145653),
        ("sos/ex1sos.mps", -9.0),
    ] {
        for ext in ["cbf", "json", "mps"] {
            let out_path = temp(&format!("{}.{ext}", file.replace('/', "_")));
            let (code, _, err) = mixcone(&["convert", &instance(file), &out_path]);
            assert_eq!(code, 0, "{err}");
            let (code, out, err) = mixcone(&["solve", &out_path, "--json"]);
            assert_eq!(code, 0, "{file} as {ext}: {err}");
            let v: Value = serde_json::from_str(&out).unwrap();
            let obj = v["objective"].as_f64().unwrap();
            assert!(
                (obj - optimum).abs() <= 1e-6 * optimum.abs().max(1.0),
                "{file} as {ext}: {obj}"
            );
        }
    }
}

#[test]
fn cblib_instances_convert_to_json_and_back_to_cbf() {
    let path = temp("clay.json");
    let (code, _, err) = mixcone(&["convert", &instance("cblib/clay0203m.cbf"), &path]);
    assert_eq!(code, 0, "{err}");
    let back = temp("clay.cbf");
    assert_eq!(mixcone(&["convert", &path, &back]).0, 0);
    let a = mixcone::io::read_model(instance("cblib/clay0203m.cbf")).unwrap();
    let b = mixcone::io::read_model(&back).unwrap();
    assert_eq!(a.stats(), b.stats());
    // MPS cannot hold the cones: a clear refusal
    let (code, _, err) = mixcone(&[
        "convert",
        &instance("cblib/clay0203m.cbf"),
        &temp("clay.mps"),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("cones"), "{err}");
}

#[test]
fn progress_goes_to_stderr_unless_quiet() {
    let file = instance("cblib/estein4_A.cbf");
    let auto_progress = match std::thread::available_parallelism().map_or(1, |n| n.get()) {
        1 => "oa_tree: nodes",
        _ => "bnb: nodes",
    };
    for (backend, head) in [
        ("bnb", "bnb: nodes"),
        ("oa", "oa: iterations"),
        ("oa_tree", "oa_tree: nodes"),
        // the race's progress is its first racer's
        ("auto", auto_progress),
    ] {
        let (code, out, err) = mixcone(&["solve", &file, "--backend", backend, "--json"]);
        assert_eq!(code, 0);
        assert!(
            serde_json::from_str::<Value>(&out).is_ok(),
            "stdout stays one JSON object"
        );
        let last = err.lines().last().unwrap_or_default();
        assert!(
            last.starts_with(head) && last.contains("incumbent") && last.contains("gap"),
            "{backend}: {err}"
        );
        let (code, _, err) = mixcone(&["solve", &file, "--backend", backend, "--json", "--quiet"]);
        assert_eq!(code, 0);
        assert!(err.is_empty(), "{err}");
    }
}

/// The objective `mixcone solve FILE --backend BACKEND --json --quiet` prints, checking exit 0 and the backend.
fn objective_with(file: &str, backend: &str) -> f64 {
    let (code, out, err) = mixcone(&["solve", file, "--backend", backend, "--json", "--quiet"]);
    assert_eq!(code, 0, "{backend}: {err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    if backend != "auto" {
        assert_eq!(v["backend"], backend);
    }
    v["objective"].as_f64().unwrap()
}

#[test]
fn every_backend_flag_runs() {
    // a MILP every integer backend takes, a MISOCP for our two algorithms, an SOCP for Clarabel
    for backend in ["auto", "highs", "good_lp", "bnb", "oa"] {
        let obj = objective_with(&instance("sos/ex1sos.mps"), backend);
        assert!((obj + 9.0).abs() < 1e-6, "{backend}: {obj}");
    }
    for backend in ["bnb", "oa", "oa_tree"] {
        let obj = objective_with(&instance("cblib/estein4_A.cbf"), backend);
        assert!((obj - 0.801365494).abs() < 1e-4, "{backend}: {obj}");
    }
    let path = temp("socp.json");
    let mut m = mixcone::Model::new();
    let x = m.continuous(-2.0, 2.0).unwrap();
    m.add(mixcone::Constraint::soc(1.0, [x.into()])).unwrap();
    m.maximize(x).unwrap();
    std::fs::write(&path, m.to_json()).unwrap();
    assert!((objective_with(&path, "clarabel") - 1.0).abs() < 1e-6);
}

/// `mixcone-bench` names the folder it ran as seen from where it ran (the
/// repository), never as one machine's absolute path.
#[test]
fn the_bench_table_names_its_folder_relative_to_the_working_directory() {
    let root = std::env::temp_dir().join(format!("mixcone-bench-{}", std::process::id()));
    let folder = root.join("instances");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(
        instance("cblib/estein4_A.cbf"),
        folder.join("estein4_A.cbf"),
    )
    .unwrap();
    let out = root.join("table.md");
    let status = Command::new(env!("CARGO_BIN_EXE_mixcone-bench"))
        .current_dir(&root)
        .args([folder.to_str().unwrap(), "--time-limit", "30", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(status.status.success(), "{status:?}");
    let table = std::fs::read_to_string(&out).unwrap();
    assert!(
        table.starts_with("# MISOCP benchmark: instances\n"),
        "{table}"
    );
    assert!(!table.contains(root.to_str().unwrap()), "{table}");
    assert!(table.contains("| estein4_A.cbf |"), "{table}");
}

#[test]
fn every_sos_encoding_name_is_accepted_and_solves_or_says_why() {
    for enc in [
        "log",
        "linear",
        "zigzag",
        "zigzag-integer",
        "log-ib",
        "mc",
        "cc",
        "incremental",
        "dlog",
        "native",
        "auto",
    ] {
        let (code, out, err) = mixcone(&[
            "solve",
            &instance("sos/ex1sos.mps"),
            "--sos-encoding",
            enc,
            "--json",
            "--quiet",
        ]);
        if code == 2 {
            // the convex-weight formulations refuse ex1sos's general members, by name
            assert!(err.contains("needs convex weights"), "{enc}: {err}");
            assert!(err.contains(&format!("`{enc}`")), "{enc}: {err}");
            continue;
        }
        assert_eq!(code, 0, "{enc}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["status"], "optimal", "{enc}");
        assert!(
            (v["objective"].as_f64().unwrap() + 9.0).abs() < 1e-6,
            "{enc}"
        );
    }
}
