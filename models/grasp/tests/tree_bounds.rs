//! KD-tree structure, bounding spheres (against an exact method on small
//! nodes), normal cones (containment, against a dense search) and eps'.

use mixcone_grasp::directions::sphere_directions;
use mixcone_grasp::{
    bounding_sphere, eps_prime, normal_cone, objects, sample_surface, KdTree, NodeBounds, Object,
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
fn eps_prime_adds_half_angles() {
    // the half-angle of eps is 2 asin(sqrt(eps)/2)
    let angle = |e: f64| 2.0 * (e.sqrt() / 2.0).asin();
    let chord = |a: f64| (2.0 * (a / 2.0).sin()).powi(2);
    for (x, e) in [(0.0, 0.05), (0.3, 0.05), (1.0, 0.2), (2.0, 0.05)] {
        let expected = chord(angle(x) + angle(e));
        assert!((eps_prime(x, e) - expected).abs() < 1e-12);
    }
    assert_eq!(eps_prime(3.9, 0.5), 4.0);
    assert!(NodeBounds::compute(&KdTree::build(&[]), &samples("prism.obj", 1.0, 4), -1.0).is_err());
}
