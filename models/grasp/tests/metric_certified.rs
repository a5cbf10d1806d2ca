//! The certified Q1: its bracket holds the exact value in closed-form cases,
//! never rises above any direction's support, is monotone under adding
//! contacts, and is 0 exactly without force closure.

use mixcone_grasp::math::directions::wrench_directions;
use mixcone_grasp::metric::{Q1Bracket, Q1Options, FORCE_CLOSURE_FLOOR};
use mixcone_grasp::{Contact, WrenchSpace};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

mod common;
use common::cross_polytope_grasp;

fn contact(p: [f64; 3], n: [f64; 3]) -> Contact {
    Contact {
        point: Point3::from(p),
        inward_normal: Vector3::from(n).normalize(),
    }
}

fn certified(ws: &WrenchSpace, contacts: &[Contact]) -> Q1Bracket {
    let q = ws.q1_certified(contacts, &Q1Options::default());
    assert!(q.lower >= 0.0 && q.lower <= q.upper, "{q:?}");
    assert!(q.lower == 0.0 || q.lower > FORCE_CLOSURE_FLOOR, "{q:?}");
    q
}

#[test]
fn the_cross_polytope_grasp_is_bracketed_at_one_over_root_three() {
    let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.0).unwrap();
    let q = certified(&ws, &cross_polytope_grasp());
    let exact = 1.0 / 3f64.sqrt();
    assert!(
        q.lower <= exact + 1e-12 && exact <= q.upper + 1e-12,
        "{q:?}"
    );
    assert!(q.gap() <= 1e-3, "{q:?}");
}

/// Contacts at the centres of the faces of the cube `[-1, 1]^3`, normals inward.
fn cube_face_centres() -> Vec<Contact> {
    let mut faces = Vec::new();
    for k in 0..3 {
        for s in [1.0, -1.0] {
            let mut p = [0.0; 3];
            p[k] = s;
            faces.push(contact(p, [-p[0], -p[1], -p[2]]));
        }
    }
    faces
}

#[test]
fn frictionless_contacts_at_the_centres_of_a_cubes_faces_resist_no_torque() {
    // every normal passes through the centroid: the wrenches are +-e_k in
    // force space, and Q1 = 0 exactly
    let ws = WrenchSpace::new(Point3::origin(), 3f64.sqrt(), 0.0).unwrap();
    let faces = cube_face_centres();
    let q = certified(&ws, &faces);
    assert_eq!((q.lower, q.upper), (0.0, 0.0));
}

#[test]
fn with_friction_the_cube_grasp_is_in_force_closure_below_the_pure_torque_support() {
    // a pure torque about x meets the four contacts on the y and z faces
    // with tangential arm 1: its support is mu lambda
    let (mu, r_max) = (0.5, 3f64.sqrt());
    let ws = WrenchSpace::new(Point3::origin(), r_max, mu).unwrap();
    let faces = cube_face_centres();
    let q = certified(&ws, &faces);
    assert!(q.in_force_closure(), "{q:?}");
    assert!(q.upper <= mu / r_max * (1.0 + 2e-3), "{q:?}");
    assert!(q.gap() <= 1e-3, "{q:?}");
}

#[test]
fn a_radius_below_the_floor_is_no_force_closure() {
    // with friction mu the cube grasp's Q1 is at most mu / r_max: at mu =
    // 1e-12 it is positive but below the floor, so rounding cannot certify
    // it; at mu = 1e-4 it is far above the floor (and above the absolute
    // tolerance, below which the bracket stops refining)
    let r_max = 3f64.sqrt();
    let faces = cube_face_centres();
    let tiny = certified(
        &WrenchSpace::new(Point3::origin(), r_max, 1e-12).unwrap(),
        &faces,
    );
    assert_eq!(tiny.lower, 0.0, "{tiny:?}");
    assert!(!tiny.in_force_closure());
    assert!(tiny.upper <= FORCE_CLOSURE_FLOOR, "{tiny:?}");
    let small = certified(
        &WrenchSpace::new(Point3::origin(), r_max, 1e-4).unwrap(),
        &faces,
    );
    assert!(small.in_force_closure(), "{small:?}");
    assert!(small.lower > FORCE_CLOSURE_FLOOR, "{small:?}");
}

#[test]
fn sets_without_force_closure_are_zero_on_both_sides() {
    let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.7).unwrap();
    let pinch = [
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    let q = certified(&ws, &pinch);
    assert!(q.lower == 0.0 && q.upper <= 1e-12, "{q:?}");
    let push = [
        contact([0.5, 0.0, -1.0], [0.0, 0.0, 1.0]),
        contact([-0.5, 0.3, -1.0], [0.0, 0.0, 1.0]),
        contact([0.0, -0.5, -1.0], [0.0, 0.1, 1.0]),
    ];
    assert_eq!(
        certified(&ws, &push),
        Q1Bracket {
            lower: 0.0,
            upper: 0.0
        }
    );
    assert_eq!(
        certified(&ws, &[]),
        Q1Bracket {
            lower: 0.0,
            upper: 0.0
        }
    );
}

/// Contacts on the unit sphere with inward normals tilted by up to about 30°.
fn arb_contact() -> impl Strategy<Value = Contact> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-0.5..0.5f64),
    )
        .prop_filter("a point off the centre", |(p, _)| {
            Vector3::from(*p).norm() > 0.2
        })
        .prop_map(|(p, tilt)| {
            let p = Vector3::from(p).normalize();
            let n = (-p + Vector3::from(tilt)).normalize();
            Contact {
                point: Point3::from(p),
                inward_normal: n,
            }
        })
}

/// The least support over a dense set of directions: an upper bound of Q1
/// that owes nothing to the bracket's code.
fn dense_upper(ws: &WrenchSpace, contacts: &[Contact]) -> f64 {
    wrench_directions(2048)
        .iter()
        .map(|d| ws.grasp_support(contacts, d))
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn the_lower_bound_is_below_every_directions_support(
        contacts in prop::collection::vec(arb_contact(), 3..6),
        mu in 0.1..1.0f64,
    ) {
        let ws = WrenchSpace::new(Point3::new(0.05, -0.02, 0.0), 1.0, mu).unwrap();
        let q = certified(&ws, &contacts);
        let dense = dense_upper(&ws, &contacts);
        prop_assert!(q.lower <= dense + 1e-12, "{q:?} above the dense minimum {dense}");
        if q.in_force_closure() {
            // refined to the relative gap, or to the absolute one for a tiny Q1
            prop_assert!(q.gap() <= 1e-3 || q.upper - q.lower <= 1e-6, "{q:?}");
        }
        if dense == 0.0 {
            prop_assert_eq!(q.lower, 0.0);
        }
    }

    #[test]
    fn adding_a_contact_never_drops_the_upper_bound_below_the_lower(
        contacts in prop::collection::vec(arb_contact(), 3..5),
        extra in arb_contact(),
        mu in 0.1..1.0f64,
    ) {
        let ws = WrenchSpace::new(Point3::origin(), 1.0, mu).unwrap();
        let before = certified(&ws, &contacts);
        let mut more = contacts.clone();
        more.push(extra);
        let after = certified(&ws, &more);
        // Q1 is monotone: upper(S + c) >= Q1(S + c) >= Q1(S) >= lower(S)
        prop_assert!(after.upper >= before.lower - 1e-12, "{before:?} then {after:?}");
        prop_assert!(after.upper + 1e-12 >= before.lower);
    }

    #[test]
    fn a_coarse_independent_inner_polytope_stays_below_the_upper_bound(
        contacts in prop::collection::vec(arb_contact(), 3..5),
        mu in 0.1..1.0f64,
    ) {
        // With twice the polygon's edges and no refinement, the lower bound
        // comes from another polytope; the upper bound must still be above it.
        let ws = WrenchSpace::new(Point3::origin(), 1.0, mu).unwrap();
        let q = certified(&ws, &contacts);
        let coarse = ws.q1_certified(&contacts, &Q1Options {
            initial_edges: 24,
            max_points: 1,
            ..Q1Options::default()
        });
        prop_assert!(coarse.lower <= q.upper + 1e-12, "{coarse:?} vs {q:?}");
        prop_assert!(q.lower <= coarse.upper + 1e-12, "{q:?} vs {coarse:?}");
    }
}
