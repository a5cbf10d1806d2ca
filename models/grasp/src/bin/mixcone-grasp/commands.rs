//! The subcommands: each returns the text to print or an error.

use mixcone_grasp::{
    sample_surface, Contact, GraspError, Gripper, KdTree, NodeBounds, Object, SampleOptions,
    SurfaceSamples, WrenchSpace,
};
use nalgebra::{Point3, Vector3};
use serde_json::{json, Value};

use crate::output::{point, points, read_triple, vector, vectors, HandSource};
use crate::{ObjectArgs, SampleArgs};

fn load(object: &ObjectArgs) -> Result<Object, GraspError> {
    Object::load(&object.object, object.scale)
}

fn samples(object: &Object, args: &SampleArgs) -> Result<SurfaceSamples, GraspError> {
    sample_surface(
        object,
        &SampleOptions {
            points: args.points,
            seed: args.seed,
            ..Default::default()
        },
    )
}

pub fn pretty(v: &Value) -> String {
    serde_json::to_string_pretty(v).expect("JSON values serialise")
}

pub fn sample(
    object: &ObjectArgs,
    args: &SampleArgs,
    json_out: bool,
) -> Result<String, GraspError> {
    let o = load(object)?;
    let s = samples(&o, args)?;
    let v = json!({
        "points": points(&s.points),
        "outward_normals": vectors(&s.outward_normals),
        "min_distance": s.min_distance,
    });
    Ok(if json_out {
        pretty(&v)
    } else {
        format!(
            "{} samples on {} (r_max {:.6}), minimum distance {:.6}",
            s.points.len(),
            object.object,
            o.r_max,
            s.min_distance
        )
    })
}

pub fn tree(
    object: &ObjectArgs,
    args: &SampleArgs,
    eps: f64,
    json_out: bool,
) -> Result<String, GraspError> {
    let o = load(object)?;
    let s = samples(&o, args)?;
    let tree = KdTree::build(&s.points);
    let bounds = NodeBounds::compute(&tree, &s, eps)?;
    let nodes: Vec<Value> = tree
        .nodes
        .iter()
        .zip(&bounds)
        .map(|(n, b)| {
            json!({
                "members": n.members,
                "parent": n.parent,
                "children": n.children.map(|(l, r)| vec![l, r]),
                "center": point(&b.sphere.center),
                "radius2": b.sphere.radius2,
                "axis": vector(&b.cone.axis),
                "cone_eps": b.cone.eps,
                "eps_prime": b.eps_prime,
            })
        })
        .collect();
    if json_out {
        return Ok(pretty(&json!({
            "points": points(&s.points),
            "inward_normals": vectors(&s.inward_normals()),
            "nodes": nodes,
        })));
    }
    let depth = tree.nodes.iter().map(|n| n.depth).max().unwrap_or(0);
    Ok(format!(
        "{} nodes over {} samples, depth {depth}; root sphere radius {:.6}, root cone eps {:.4}",
        tree.nodes.len(),
        s.points.len(),
        bounds[0].sphere.radius2.sqrt(),
        bounds[0].cone.eps
    ))
}

pub fn read_contacts(path: &str) -> Result<Vec<Contact>, GraspError> {
    let bad = |message: String| GraspError::Input {
        what: path.to_string(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|source| GraspError::Io {
        path: path.to_string(),
        source,
    })?;
    let v: Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("line {}: {e}", e.line())))?;
    let list = |key: &str| -> Result<Vec<[f64; 3]>, GraspError> {
        let a = v
            .get(key)
            .and_then(|a| a.as_array())
            .ok_or_else(|| bad(format!("needs an array \"{key}\"")))?;
        a.iter()
            .enumerate()
            .map(|(i, x)| {
                read_triple(x)
                    .filter(|t| t.iter().all(|c| c.is_finite()))
                    .ok_or_else(|| bad(format!("{key}[{i}] is not three finite numbers")))
            })
            .collect()
    };
    let (ps, ns) = (list("points")?, list("inward_normals")?);
    if ps.len() != ns.len() {
        return Err(bad(format!(
            "{} points but {} inward_normals",
            ps.len(),
            ns.len()
        )));
    }
    ps.iter()
        .zip(&ns)
        .enumerate()
        .map(|(i, (p, n))| {
            let n = Vector3::from(*n);
            if n.norm() < 1e-9 {
                return Err(bad(format!("inward_normals[{i}] is zero")));
            }
            Ok(Contact {
                point: Point3::from(*p),
                inward_normal: n.normalize(),
            })
        })
        .collect()
}

pub fn metric(
    object: &ObjectArgs,
    contacts: &str,
    mu: f64,
    directions: usize,
    json_out: bool,
) -> Result<String, GraspError> {
    if directions == 0 {
        return Err(GraspError::Input {
            what: "--directions".into(),
            message: "needs at least one direction".into(),
        });
    }
    let o = load(object)?;
    let cs = read_contacts(contacts)?;
    let ws = WrenchSpace::new(o.centroid, o.r_max, mu)?;
    let q1 = ws.q1_certified(&cs, &mixcone_grasp::Q1Options::default());
    let search = ws.q1_on(&cs, &mixcone_grasp::metric::search_directions(directions));
    let qvew = ws.qvew(&cs);
    Ok(if json_out {
        pretty(&json!({
            "q1": q1.lower,
            "q1_upper": q1.upper,
            "gap": q1.gap(),
            "force_closure": q1.in_force_closure(),
            "q1_search": search,
            "qvew": qvew,
        }))
    } else {
        format!(
            "q1 {:.6} (certified; at most {:.6}, gap {:.2e}; search {search:.6}), qvew {qvew:.6e}",
            q1.lower,
            q1.upper,
            q1.gap()
        )
    })
}

fn parse_joints(g: &Gripper, spec: &str) -> Result<Vec<f64>, GraspError> {
    if spec == "mid" {
        return Ok(g.mid());
    }
    if let Some(seed) = spec.strip_prefix("random:") {
        let seed: u64 = seed.parse().map_err(|_| GraspError::Input {
            what: "--joints".into(),
            message: format!("random:SEED needs an integer seed, got {seed}"),
        })?;
        return Ok(g.random(seed));
    }
    spec.split(',')
        .map(|s| {
            s.trim().parse::<f64>().map_err(|_| GraspError::Input {
                what: "--joints".into(),
                message: format!("{s:?} is not a number (give a,b,c,..., mid or random:SEED)"),
            })
        })
        .collect()
}

pub fn fk(gripper: &HandSource, joints: &str, json_out: bool) -> Result<String, GraspError> {
    let g = gripper.load()?;
    let q = parse_joints(&g, joints)?;
    let k = g.forward(&q)?;
    let links: Vec<Value> = g
        .links
        .iter()
        .zip(&k.links)
        .map(|(l, pose)| {
            let r = pose.rotation.to_rotation_matrix();
            let m = r.matrix();
            let rows: Vec<Value> = (0..3)
                .map(|i| json!([m[(i, 0)], m[(i, 1)], m[(i, 2)]]))
                .collect();
            let t = pose.translation.vector;
            json!({"name": l.name, "rotation": rows, "translation": [t.x, t.y, t.z]})
        })
        .collect();
    let tips: Vec<Value> = k
        .tip_points
        .iter()
        .zip(&k.tip_normals)
        .map(|(p, n)| json!({"point": point(p), "normal": vector(n)}))
        .collect();
    if json_out {
        return Ok(pretty(&json!({
            "gripper": g.name,
            "joints": q,
            "joint_names": g.dofs.iter().map(|d| d.name.as_str()).collect::<Vec<_>>(),
            "joint_limits": g.limits().iter().map(|(a, b)| vec![*a, *b]).collect::<Vec<_>>(),
            "links": links,
            "fingertips": tips,
        })));
    }
    let mut out = format!("{}: joints {:?}\n", g.name, q);
    for (i, (p, n)) in k.tip_points.iter().zip(&k.tip_normals).enumerate() {
        out += &format!(
            "fingertip {}: point ({:.4}, {:.4}, {:.4}) normal ({:.3}, {:.3}, {:.3})\n",
            i + 1,
            p.x,
            p.y,
            p.z,
            n.x,
            n.y,
            n.z
        );
    }
    Ok(out.trim_end().to_string())
}
