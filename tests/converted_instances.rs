//! The external instances converted to the other formats: the converted files
//! hold the same problem (the same standard form where the format can say it
//! all) and solve to the same optimum.

mod common;

use std::path::{Path, PathBuf};

use common::{shared_instance, CBLIB_OPTIMA};
use mixcone::io::{read_model, write_model};
use mixcone::{EncodingOptions, Model, SosEncoding, Status};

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

/// MPS holds no cones, so CBLIB goes to JSON and back to CBF. Every converted
/// file lowers to exactly the original's standard form; all but
/// sssd-weak-15-4 (whose solve, 20 s, is in tests/misocp.rs and gains nothing
/// from an identical form) are solved again from the converted files.
#[test]
fn cblib_converted_to_json_and_cbf_is_the_same_problem() {
    let enc = EncodingOptions::default();
    for &(file, optimum) in CBLIB_OPTIMA {
        let original = read_model(shared_instance("cblib", file)).unwrap();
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
        let original = read_model(shared_instance("sos", file)).unwrap();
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
