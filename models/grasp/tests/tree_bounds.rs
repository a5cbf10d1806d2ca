//! KD-tree structure, bounding spheres (against an exact method on small
//! nodes), normal cones (containment, against a dense search) and eps'.

use mixcone_grasp::math::directions::sphere_directions;
use mixcone_grasp::objects;
use mixcone_grasp::{
    bounding_sphere, eps_prime, normal_cone, sample_surface, KdTree, NodeBounds, Object,
    SampleOptions,
};
use nalgebra::{Matrix3, Point3, Vector3};

fn samples(name: &str, scale: f64, points: usize) -> mixcone_grasp::SurfaceSamples {
    let o = Object::load(objects::path(name), scale).unwrap();
    sample_surface(
        &o,
        &SampleOptions {
            points,
            ..Default::default()
        },
    )
    .unwrap()
}

/// The smallest sphere through 2, 3 or 4 points on its boundary, if any.
fn sphere_through(ps: &[Point3<f64>]) -> Option<(Point3<f64>, f64)> {
    let a = ps[0];
    let centre = match ps.len() {
        2 => Point3::from((a.coords + ps[1].coords) / 2.0),
        3 => {
            let (u, v) = (ps[1] - a, ps[2] - a);
            let w = u.cross(&v);
            if w.norm_squared() < 1e-24 {
                return None;
            }
            a + (u.norm_squared() * v.cross(&w) + v.norm_squared() * w.cross(&u))
                / (2.0 * w.norm_squared())
        }
        4 => {
            let rows: Vec<Vector3<f64>> = (1..4).map(|i| 2.0 * (ps[i] - a)).collect();
            let m = Matrix3::from_rows(&[
                rows[0].transpose(),
                rows[1].transpose(),
                rows[2].transpose(),
            ]);
            let rhs =
                Vector3::from_fn(|i, _| ps[i + 1].coords.norm_squared() - a.coords.norm_squared());
            Point3::from(m.lu().solve(&rhs)?)
        }
        _ => return None,
    };
    Some((centre, (a - centre).norm_squared()))
}

/// The minimal enclosing sphere by brute force over every 2-, 3- and 4-point support set.
fn exact_min_sphere(ps: &[Point3<f64>]) -> f64 {
    let n = ps.len();
    let mut best = f64::INFINITY;
    let mut consider = |sub: Vec<Point3<f64>>| {
        if let Some((c, r2)) = sphere_through(&sub) {
            if ps
                .iter()
                .all(|p| (p - c).norm_squared() <= r2 * (1.0 + 1e-9) + 1e-15)
            {
                best = best.min(r2);
            }
        }
    };
    for i in 0..n {
        for j in i + 1..n {
            consider(vec![ps[i], ps[j]]);
            for k in j + 1..n {
                consider(vec![ps[i], ps[j], ps[k]]);
                for l in k + 1..n {
                    consider(vec![ps[i], ps[j], ps[k], ps[l]]);
                }
            }
        }
    }
    best
}

#[test]
fn the_tree_splits_at_the_median_of_the_widest_axis_down_to_single_samples() {
    let s = samples("bunny.obj", 0.1, 100);
    let tree = KdTree::build(&s.points);
    assert_eq!(tree.nodes.len(), 199);
    for (i, node) in tree.nodes.iter().enumerate() {
        match node.children {
            None => assert_eq!(node.members.len(), 1),
            Some((l, r)) => {
                let (a, b) = (&tree.nodes[l], &tree.nodes[r]);
                assert_eq!((a.parent, b.parent), (Some(i), Some(i)));
                assert!(a.members.len().abs_diff(b.members.len()) <= 1, "balanced");
                let mut union = [a.members.clone(), b.members.clone()].concat();
                union.sort_unstable();
                assert_eq!(union, node.members);
                // the widest axis of the node's points separates the halves
                let extent = |k: usize| {
                    let v: Vec<f64> = node.members.iter().map(|&m| s.points[m][k]).collect();
                    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                        - v.iter().cloned().fold(f64::INFINITY, f64::min)
                };
                let axis = (0..3)
                    .max_by(|&x, &y| extent(x).total_cmp(&extent(y)))
                    .unwrap();
                let left_max = a
                    .members
                    .iter()
                    .map(|&m| s.points[m][axis])
                    .fold(f64::NEG_INFINITY, f64::max);
                let right_min = b
                    .members
                    .iter()
                    .map(|&m| s.points[m][axis])
                    .fold(f64::INFINITY, f64::min);
                assert!(left_max <= right_min, "node {i}");
            }
        }
    }
    for i in 0..100 {
        let leaf = tree.leaf_of(i).unwrap();
        assert_eq!(tree.nodes[leaf].members, vec![i]);
        assert_eq!(*tree.path_to_root(leaf).last().unwrap(), 0);
    }
}

#[test]
fn spheres_contain_their_members_and_are_minimal() {
    let s = samples("duck_vhacd.obj", 0.1, 40);
    let tree = KdTree::build(&s.points);
    let bounds = NodeBounds::compute(&tree, &s, 0.05).unwrap();
    let mut compared = 0;
    for (node, b) in tree.nodes.iter().zip(&bounds) {
        let pts: Vec<_> = node.members.iter().map(|&m| s.points[m]).collect();
        for p in &pts {
            assert!((p - b.sphere.center).norm_squared() <= b.sphere.radius2 + 1e-12);
        }
        if (2..=10).contains(&pts.len()) {
            let exact = exact_min_sphere(&pts);
            assert!(
                (b.sphere.radius2 - exact).abs() <= 1e-6 * exact + 1e-12,
                "{} vs exact {exact}",
                b.sphere.radius2
            );
            compared += 1;
        }
    }
    assert!(compared > 10);
    // and a hand-made case: a regular tetrahedron's circumsphere
    let t = [
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ]
    .map(Point3::from);
    let sp = bounding_sphere(&t).unwrap();
    assert!((sp.radius2 - 3.0).abs() < 1e-6 && sp.center.coords.norm() < 1e-6);
}

#[test]
fn cones_contain_every_member_normal_and_are_near_minimal() {
    let s = samples("bunny.obj", 0.1, 60);
    let tree = KdTree::build(&s.points);
    let bounds = NodeBounds::compute(&tree, &s, 0.05).unwrap();
    let inward = s.inward_normals();
    let dense = sphere_directions(30_011);
    for (node, b) in tree.nodes.iter().zip(&bounds) {
        let ns: Vec<Vector3<f64>> = node.members.iter().map(|&m| inward[m]).collect();
        assert!((b.cone.axis.norm() - 1.0).abs() < 1e-9);
        for n in &ns {
            assert!((n - b.cone.axis).norm_squared() <= b.cone.eps + 1e-12);
        }
        // a dense search over unit axes never beats it by more than its own resolution
        let searched = dense
            .iter()
            .map(|m| {
                ns.iter()
                    .map(|n| (n - m).norm_squared())
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            b.cone.eps <= searched + 1e-9,
            "eps {} vs dense {searched}",
            b.cone.eps
        );
        assert!(b.eps_prime >= b.cone.eps && b.eps_prime <= 4.0);
    }
    // two normals 90 degrees apart: axis halfway, eps = 2 - sqrt(2)
    let c = normal_cone(&[Vector3::x(), Vector3::y()]).unwrap();
    assert!((c.axis - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-6);
    assert!((c.eps - (2.0 - 2f64.sqrt())).abs() < 1e-6);
    // opposite normals: a half-space cone at least
    let c = normal_cone(&[Vector3::z(), -Vector3::z()]).unwrap();
    assert!((c.eps - 2.0).abs() < 1e-6);
}

#[test]
fn eps_prime_adds_chords_and_is_at_least_the_sum_of_half_angles() {
    let angle = |e: f64| 2.0 * (e.sqrt() / 2.0).asin();
    let chord = |a: f64| (2.0 * (a / 2.0).sin()).powi(2);
    for (x, e) in [(0.0f64, 0.05f64), (0.3, 0.05), (1.0, 0.2), (2.0, 0.05)] {
        let expected = (x.sqrt() + e.sqrt()).powi(2).min(4.0);
        assert!((eps_prime(x, e) - expected).abs() < 1e-12);
        // never below Appendix A's threshold for exact rotations
        assert!(eps_prime(x, e) >= chord((angle(x) + angle(e)).min(std::f64::consts::PI)) - 1e-12);
    }
    assert_eq!(eps_prime(3.9, 0.5), 4.0);
    assert!(NodeBounds::compute(&KdTree::build(&[]), &samples("prism.obj", 1.0, 4), -1.0).is_err());
}

/// The MICP's rotation and tip normal are convex combinations, so they can
/// shrink: `R = diag(1, 0.85, 0.85)` is the mean of two turns about x. With
/// the cone's axis and a member's normal 0.3 rad either side of y about z,
/// and the tip normal `R n - sqrt(eps) e_x`, the leaf's row holds with
/// equality. The parent's row then needs `(sqrt(eps_X) + sqrt(eps))^2`,
/// above what adding the half-angles gives; eps' must cover it.
#[test]
fn eps_prime_stays_a_relaxation_under_shrunk_rotations_and_normals() {
    use mixcone_grasp::eps_prime;
    use nalgebra::{Matrix3, Rotation3, Vector3};
    let eps: f64 = 0.05;
    let about_z = |a: f64| Rotation3::from_axis_angle(&Vector3::z_axis(), a) * Vector3::y();
    let (axis, normal) = (about_z(-0.3), about_z(0.3));
    let half_turn = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.85f64.acos());
    let r: Matrix3<f64> = (half_turn.matrix() + half_turn.inverse().matrix()) / 2.0;
    assert!((r - Matrix3::from_diagonal(&Vector3::new(1.0, 0.85, 0.85))).norm() < 1e-12);
    let tip = r * normal - eps.sqrt() * Vector3::x();
    assert!(
        tip.norm() <= 1.0,
        "an interpolated unit normal is no longer than 1"
    );
    let leaf_row = (tip - r * normal).norm_squared();
    assert!(leaf_row <= eps + 1e-12);
    let cone_eps = (normal - axis).norm_squared();
    let parent_row = (tip - r * axis).norm_squared();
    let half = |e: f64| 2.0 * (e.sqrt() / 2.0).asin();
    let added_angles = (2.0 * ((half(cone_eps) + half(eps)) / 2.0).sin()).powi(2);
    assert!(
        parent_row > added_angles + 0.02,
        "the example needs more than the angles give"
    );
    assert!(parent_row <= eps_prime(cone_eps, eps) * (1.0 + 1e-12));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
    /// For any contraction `R` (a convex combination of rotations), unit
    /// normals `n`, `m` and a tip normal of length at most 1 on the leaf's
    /// row, the parent's row holds with eps'.
    #[test]
    fn eps_prime_covers_every_contraction(
        turns in proptest::collection::vec((proptest::array::uniform3(-3.0..3.0f64), 0.0..1.0f64), 1..4),
        n in proptest::array::uniform3(-1.0..1.0f64),
        m in proptest::array::uniform3(-1.0..1.0f64),
        off in proptest::array::uniform3(-1.0..1.0f64),
        eps in 0.001..0.5f64,
    ) {
        use nalgebra::{Matrix3, Rotation3, Vector3};
        let total: f64 = turns.iter().map(|t| t.1).sum::<f64>().max(1e-9);
        let r: Matrix3<f64> = turns.iter().fold(Matrix3::zeros(), |s, (w, a)| {
            s + Rotation3::new(Vector3::from(*w)).matrix() * (*a / total)
        });
        let (n, m) = (Vector3::from(n), Vector3::from(m));
        proptest::prop_assume!(n.norm() > 0.1 && m.norm() > 0.1);
        let (n, m) = (n.normalize(), m.normalize());
        let mut tip = r * n + Vector3::from(off).normalize() * eps.sqrt() * 0.999;
        if tip.norm() > 1.0 {
            tip /= tip.norm();
        }
        proptest::prop_assume!((tip - r * n).norm_squared() <= eps);
        let cone_eps = (n - m).norm_squared();
        proptest::prop_assert!(
            (tip - r * m).norm_squared() <= mixcone_grasp::eps_prime(cone_eps, eps) * (1.0 + 1e-12) + 1e-15
        );
    }
}
