//! Helpers shared by the grasp crate's tests.

use mixcone_grasp::Contact;
use nalgebra::{Point3, Vector3};

/// Twelve frictionless contacts whose wrenches are `+-v_k` for six
/// orthogonal `v_k` of length sqrt(2) (lambda = 1): a cross-polytope of
/// inradius sqrt(2) / sqrt(6) = 1 / sqrt(3). A contact of normal `n` at
/// `n x m` has moment `(n x m) x n = m`; its opposite, normal `-n` at
/// `n x m - n / 2`, has moment `-m`.
pub fn cross_polytope_grasp() -> Vec<Contact> {
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    let mut out = Vec::new();
    for k in 0..3 {
        let n = e[k];
        for s in [1.0, -1.0] {
            let m = s * e[(k + 1) % 3];
            let p = n.cross(&m);
            out.push(Contact {
                point: Point3::from(p),
                inward_normal: n,
            });
            out.push(Contact {
                point: Point3::from(p - 0.5 * n),
                inward_normal: -n,
            });
        }
    }
    out
}
