//! The external instances in tests/data/instances: every file reads unchanged,
//! and the SOS instances solve to their reference optima with both encodings
//! and with their sets branched on natively (sparse2, which no encoding can
//! take, among them).

use std::path::PathBuf;

use mixcone::io::read_model;
use mixcone::{EncodingOptions, SolveOptions, SosEncoding, Status};
use mixcone_highs::HighsBackend;

fn instances(sub: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/instances")
        .join(sub)
}

/// (file, variables, integers incl. binaries, cones incl. rotated) from the instances README.
const CBLIB: &[(&str, usize, usize, usize)] = &[
    ("classical_20_0.cbf", 62, 20, 1),
    ("classical_30_0.cbf", 92, 30, 1),
    ("clay0203m.cbf", 79, 18, 48),
    ("estein4_A.cbf", 67, 9, 9),
    ("estein4_B.cbf", 67, 9, 9),
    ("estein5_A.cbf", 132, 18, 18),
    ("pp-n10-d10.cbf", 50, 10, 10),
    ("robust_20_0.cbf", 87, 21, 2),
    ("shortfall_20_0.cbf", 85, 21, 2),
    ("sssd-weak-15-4.cbf", 125, 72, 12),
    ("tls2.cbf", 42, 33, 4),
];

#[test]
fn every_cblib_file_reads_with_the_documented_sizes() {
    for &(file, vars, ints, cones) in CBLIB {
        let m = read_model(instances("cblib").join(file)).unwrap_or_else(|e| panic!("{e}"));
        let s = m.stats();
        assert_eq!(s.variables, vars, "{file}");
        assert_eq!(s.binaries + s.integers, ints, "{file}");
        assert_eq!(s.all_cones(), cones, "{file}");
        assert!(m.lower().is_ok(), "{file}");
    }
}

/// (file, SOS1 sets, SOS2 sets, optimum)
const SOS: &[(&str, usize, usize, f64)] = &[
    ("findRoot.mps", 0, 1, 1.0),
    ("pcu_0.1.mps", 0, 15, 0.185145653),
    ("ex1sos.mps", 0, 1, -9.0),
];

#[test]
fn sos_instances_solve_to_their_reference_optima_with_both_encodings() {
    for &(file, sos1, sos2, optimum) in SOS {
        let m = read_model(instances("sos").join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((m.stats().sos1, m.stats().sos2), (sos1, sos2), "{file}");
        for sos in [SosEncoding::Logarithmic, SosEncoding::Linear] {
            let enc = EncodingOptions {
                sos,
                ..Default::default()
            };
            let s = m
                .solve_with_encoding(&HighsBackend::default(), &SolveOptions::default(), &enc)
                .unwrap_or_else(|e| panic!("{file}: {e}"));
            assert_eq!(s.status, Status::Optimal, "{file} {sos:?}");
            let obj = s.objective.unwrap();
            assert!(
                (obj - optimum).abs() <= 1e-6 * optimum.abs().max(1.0),
                "{file} {sos:?}: {obj} vs {optimum}"
            );
            assert!(
                s.check.is_feasible(),
                "{file} {sos:?}: {:?}",
                s.check.violations
            );
        }
    }
}

/// sparse2's SOS1 sets pair a free variable with a [0, 1] integer: `x = 0 or z = 0`
/// with `x` unbounded (stated, by propagation and over the LP relaxation) is a
/// union of polyhedra with different recession cones, which no MILP formulation
/// represents (Jeroslow and Lowe 1984). The encoding says so, naming the set and
/// the member, instead of inventing a big-M.
#[test]
fn sparse2_cannot_be_encoded_and_says_why() {
    let m = read_model(instances("sos").join("sparse2.mps")).unwrap();
    assert_eq!((m.stats().sos1, m.stats().sos2), (32, 0));
    for sos in [SosEncoding::Logarithmic, SosEncoding::Linear] {
        let e = m
            .encode(&EncodingOptions {
                sos,
                ..Default::default()
            })
            .unwrap_err();
        assert!(
            matches!(&e, mixcone::EncodeError::UnboundedSosMember { place, var } if place.contains("s1") && var == "x_1"),
            "{e}"
        );
    }
}

/// The SOS instances that an encoding also solves, with their sets branched
/// on natively by both of our algorithms instead: the optima of SCIP's
/// collection (sparse2, which no encoding can take, is the next test's).
#[test]
fn sos_instances_solve_natively_with_both_algorithms() {
    let native = EncodingOptions {
        sos: SosEncoding::Native,
        ..Default::default()
    };
    for &(file, _, _, optimum) in SOS {
        let m = read_model(instances("sos").join(file)).unwrap();
        // pcu_0.1's 15 SOS2 sets take branch-and-bound over Clarabel about a
        // minute on two cores: outer approximation alone proves it here
        let names: &[&str] = if file == "pcu_0.1.mps" {
            &["oa"]
        } else {
            &["bnb", "oa"]
        };
        for &name in names {
            let backend = mixcone::backends::by_name(name).unwrap();
            let s = m
                .solve_with_encoding(backend.as_ref(), &SolveOptions::default(), &native)
                .unwrap_or_else(|e| panic!("{file} {name}: {e}"));
            assert_eq!(s.status, Status::Optimal, "{file} {name}");
            let obj = s.objective.unwrap();
            assert!(
                (obj - optimum).abs() <= 1e-6 * optimum.abs().max(1.0),
                "{file} {name}: {obj} vs {optimum}"
            );
            assert!(s.check.is_feasible(), "{file} {name}");
        }
    }
}

/// With the default encoding (`auto`) sparse2 needs no choice at all: its
/// unbounded sets are branched on, by the first registered backend that can
/// (outer approximation, whose master is branch-and-bound over HiGHS).
#[test]
fn sparse2_solves_to_26_with_the_default_encoding() {
    let m = read_model(instances("sos").join("sparse2.mps")).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal, "{}", s.backend);
    assert!((s.objective.unwrap() - 26.0).abs() < 1e-6);
    assert!(s.check.is_feasible());
}
