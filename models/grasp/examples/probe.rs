use mixcone_grasp::{plan, Gripper, Object, PlanOptions};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scale: f64 = args[2].parse().unwrap();
    let o = Object::load(mixcone_grasp::objects::path(&args[1]), scale).unwrap();
    println!("r_max {}", o.r_max);
    let g = Gripper::builtin(&args[3]).unwrap();
    let points: usize = args[4].parse().unwrap();
    let cells: usize = args[5].parse().unwrap();
    let r = plan(
        &o,
        &g,
        &PlanOptions {
            points,
            cells,
            time_limit: Some(120.0),
            ..Default::default()
        },
        &mut (),
    )
    .unwrap();
    println!(
        "{:?} q1 {:?} nodes {} cut_bound {} cut_kin {} micp {} local {} {:?}",
        r.status,
        r.grasps
            .first()
            .map(|g| (g.q1_search, g.q1, g.samples.clone())),
        r.nodes,
        r.cut_by_bound,
        r.cut_by_kinematics,
        r.micp_solves,
        r.local_hits,
        r.seconds
    );
}
