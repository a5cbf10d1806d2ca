//! Q1 and Q_VEW: a closed form, zero without force closure, monotone in the
//! contact set, invariant under rigid motions.

use mixcone_grasp::metric::search_directions;
use mixcone_grasp::{Contact, WrenchSpace, DEFAULT_DIRECTIONS};
use nalgebra::{Point3, Rotation3, Vector3};
use proptest::prelude::*;

mod common;
use common::cross_polytope_grasp;

fn contact(p: [f64; 3], n: [f64; 3]) -> Contact {
    Contact {
        point: Point3::from(p),
        inward_normal: Vector3::from(n).normalize(),
    }
}

#[test]
fn q1_of_the_cross_polytope_grasp_is_one_over_sqrt_3() {
    let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.0).unwrap();
    let grasp = cross_polytope_grasp();
    // the construction: orthogonal primitive wrenches of length sqrt(2)
    let exact = 1.0 / 3f64.sqrt();
    let refined = ws.q1_refined(&grasp);
    assert!(refined >= exact - 1e-9, "{refined} below the exact {exact}");
    assert!(
        refined <= 1.01 * exact,
        "{refined} not within 1% of {exact}"
    );
    let search = ws.q1_on(&grasp, &search_directions(DEFAULT_DIRECTIONS));
    assert!(search >= exact - 1e-12);
    assert!(
        refined <= search + 1e-12,
        "refining never ends above the search value"
    );
    // friction only adds wrenches
    let with_friction = WrenchSpace::new(Point3::origin(), 1.0, 0.7).unwrap();
    assert!(with_friction.q1_refined(&grasp) >= refined - 1e-9);
}

#[test]
fn grasps_without_force_closure_score_zero() {
    let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.0).unwrap();
    let dirs = search_directions(DEFAULT_DIRECTIONS);
    // two opposite frictionless contacts resist no torque about their line
    let pinch = [
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    assert_eq!(ws.q1_on(&pinch, &dirs), 0.0);
    assert_eq!(ws.q1_refined(&pinch), 0.0);
    // with friction, three contacts pushing the same way cannot pull back
    let ws = WrenchSpace::new(Point3::origin(), 1.0, 0.7).unwrap();
    let push = [
        contact([0.5, 0.0, -1.0], [0.0, 0.0, 1.0]),
        contact([-0.5, 0.3, -1.0], [0.0, 0.0, 1.0]),
        contact([0.0, -0.5, -1.0], [0.0, 0.1, 1.0]),
    ];
    assert_eq!(ws.q1_on(&push, &dirs), 0.0);
    assert_eq!(ws.q1_refined(&push), 0.0);
}

#[test]
fn q1_is_invariant_under_a_rigid_motion_of_contacts_and_object() {
    let grasp = [
        contact([0.0, 0.0, 1.0], [0.0, 0.2, -1.0]),
        contact([0.9, 0.0, -0.4], [-1.0, 0.1, 0.5]),
        contact([-0.8, 0.3, -0.5], [1.0, -0.2, 0.6]),
        contact([0.1, -0.9, 0.0], [0.0, 1.0, 0.1]),
    ];
    let c = Point3::new(0.05, -0.02, 0.01);
    let ws = WrenchSpace::new(c, 1.2, 0.5).unwrap();
    let base = ws.q1_refined(&grasp);
    assert!(base > 0.0);
    let dirs = search_directions(256);
    for (axis, angle, shift) in [
        ([1.0, 2.0, 3.0], 0.7, [0.3, -1.0, 2.0]),
        ([0.0, -1.0, 0.2], 2.5, [5.0, 0.0, 0.0]),
    ] {
        let r =
            Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::from(axis)), angle);
        let t = Vector3::from(shift);
        let moved: Vec<Contact> = grasp
            .iter()
            .map(|k| Contact {
                point: r * k.point + t,
                inward_normal: r * k.inward_normal,
            })
            .collect();
        let ws2 = WrenchSpace::new(r * c + t, 1.2, 0.5).unwrap();
        let q = ws2.q1_refined(&moved);
        assert!((q - base).abs() <= 0.01 * base, "{q} vs {base}");
        assert!((ws2.qvew(&moved) - ws.qvew(&grasp)).abs() <= 1e-9 * ws.qvew(&grasp));
        // a translation alone leaves even the fixed-direction value unchanged
        let shifted: Vec<Contact> = grasp
            .iter()
            .map(|k| Contact {
                point: k.point + t,
                inward_normal: k.inward_normal,
            })
            .collect();
        let ws3 = WrenchSpace::new(c + t, 1.2, 0.5).unwrap();
        assert!((ws3.q1_on(&shifted, &dirs) - ws.q1_on(&grasp, &dirs)).abs() < 1e-12);
    }
}

fn arb_contact() -> impl Strategy<Value = Contact> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-1.0..1.0f64),
    )
        .prop_filter("a normal", |(_, n)| Vector3::from(*n).norm() > 0.1)
        .prop_map(|(p, n)| contact(p, n))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn both_metrics_are_monotone_in_the_contact_set(
        contacts in prop::collection::vec(arb_contact(), 2..7),
        keep in prop::collection::vec(any::<bool>(), 7),
        mu in 0.0..1.0f64,
    ) {
        let ws = WrenchSpace::new(Point3::origin(), 1.0, mu).unwrap();
        let dirs = search_directions(DEFAULT_DIRECTIONS);
        let subset: Vec<Contact> = contacts.iter().zip(&keep).filter(|(_, k)| **k).map(|(c, _)| *c).collect();
        prop_assert!(ws.q1_on(&subset, &dirs) <= ws.q1_on(&contacts, &dirs));
        prop_assert!(ws.qvew(&subset) <= ws.qvew(&contacts) * (1.0 + 1e-9) + 1e-12);
    }
}

#[test]
fn bad_parameters_are_refused() {
    assert!(WrenchSpace::new(Point3::origin(), 0.0, 0.5).is_err());
    assert!(WrenchSpace::new(Point3::origin(), 1.0, -0.1).is_err());
    assert!(WrenchSpace::new(Point3::origin(), 1.0, f64::NAN).is_err());
}
