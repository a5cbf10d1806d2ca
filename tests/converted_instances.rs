//! The external instances converted to the other formats: the converted files
//! hold the same problem (the same standard form where the format can say it
//! all) and solve to the same optimum.

use std::path::{Path, PathBuf};

use mixcone::io::{read_model, write_model};
use mixcone::{EncodingOptions, Model, SosEncoding, Status};

fn instances(sub: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/instances")
        .join(sub)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mixcone-converted-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn convert(model: &Model, to: &Path, encoding: &EncodingOptions) -> Model {
    write_model(model, to, encoding).unwrap_or_else(|e| panic!("{e}"));
    read_model(to).unwrap_or_else(|e| panic!("{e}"))
}

fn assert_optimum(model: &Model, optimum: f64, what: &str) {
    let s = model.solve().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(s.status, Status::Optimal, "{what}");
    let obj = s.objective.unwrap();
    assert!(
        (obj - optimum).abs() <= 1e-4 * optimum.abs().max(1e-9),
        "{what}: {obj} vs {optimum}"
    );
    assert!(s.check.is_feasible(), "{what}: {:?}", s.check.violations);
}

/// (file, reference optimum) from the instances README.
const CBLIB: &[(&str, f64)] = &[
    ("classical_20_0.cbf", -0.0822951533),
    ("classical_30_0.cbf", -0.0798144957),
    ("clay0203m.cbf", 41573.2618),
    ("estein4_A.cbf", 0.801365494),
    ("estein4_B.cbf", 1.18808604),
    ("estein5_A.cbf", 1.04537249),
    ("pp-n10-d10.cbf", 72.4812748),
    ("robust_20_0.cbf", -0.0797848593),
    ("shortfall_20_0.cbf", -1.09048946),
    ("sssd-weak-15-4.cbf", 327997.916),
    ("tls2.cbf", 5.3),
];

/// MPS holds no cones, so CBLIB goes to JSON and back to CBF. Every converted
/// file lowers to exactly the original's standard form; all but
/// sssd-weak-15-4 (whose solve, 20 s, is in tests/misocp.rs and gains nothing
/// from an identical form) are solved again from the converted files.
#[test]
fn cblib_converted_to_json_and_cbf_is_the_same_problem() {
    let enc = EncodingOptions::default();
    for &(file, optimum) in CBLIB {
        let original = read_model(instances("cblib").join(file)).unwrap();
        let form = original.lower().unwrap().form;
        let stem = file.trim_end_matches(".cbf");
        let json = convert(&original, &scratch(&format!("{stem}.json")), &enc);
        let cbf = convert(&json, &scratch(&format!("{stem}.cbf")), &enc);
        for (what, m) in [("json", &json), ("cbf", &cbf)] {
            assert_eq!(m.lower().unwrap().form, form, "{file} as {what}");
        }
        if !file.starts_with("sssd") {
            assert_optimum(&cbf, optimum, &format!("{file} via json and cbf"));
        }
    }
}

/// (file, reference optimum) of the MILP-representable SOS instances.
const SOS: &[(&str, f64)] = &[
    ("findRoot.mps", 1.0),
    ("pcu_0.1.mps", 0.185145653),
    ("ex1sos.mps", -9.0),
];

/// SOS instances to JSON and MPS (SOS kept) and to CBF (SOS encoded, with each
/// encoding): every converted file solves to the reference optimum.
#[test]
fn sos_instances_converted_to_every_format_solve_to_the_same_optimum() {
    for &(file, optimum) in SOS {
        let original = read_model(instances("sos").join(file)).unwrap();
        let stem = file.trim_end_matches(".mps");
        let stats = original.stats();
        for ext in ["json", "mps"] {
            let m = convert(
                &original,
                &scratch(&format!("{stem}.{ext}")),
                &EncodingOptions::default(),
            );
            assert_eq!(m.stats(), stats, "{file} as {ext} keeps its SOS sets");
            assert_optimum(&m, optimum, &format!("{file} as {ext}"));
        }
        for sos in [SosEncoding::Logarithmic, SosEncoding::Linear] {
            let enc = EncodingOptions {
                sos,
                ..Default::default()
            };
            let path = scratch(&format!("{stem}-{sos:?}.cbf"));
            let m = convert(&original, &path, &enc);
            assert_eq!(m.stats().sos1 + m.stats().sos2, 0, "{file}: CBF has no SOS");
            assert_optimum(&m, optimum, &format!("{file} as CBF ({sos:?})"));
        }
    }
}
