use mixcone_grasp::{plan, Gripper, Object, PlanOptions};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let o = Object::load(
        mixcone_grasp::objects::path(&args[1]),
        args[2].parse().unwrap(),
    )
    .unwrap();
    let g = Gripper::builtin(&args[3]).unwrap();
    let md: usize = args[4].parse().unwrap();
    let local = args[5] == "1";
    let r = plan(
        &o,
        &g,
        &PlanOptions {
            points: 12,
            cells: 2,
            metric_directions: md,
            local,
            ..Default::default()
        },
        &mut (),
    )
    .unwrap();
    println!(
        "{:?} nodes {} micp {} local {} {:?}",
        r.status, r.nodes, r.micp_solves, r.local_hits, r.seconds
    );
}
