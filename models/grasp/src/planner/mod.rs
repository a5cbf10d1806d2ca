//! The two-level branch-and-bound of Liu et al. (Algorithms 2 and 3).
//!
//! A BBNode is one KD-tree node `X^i` per finger. Its upper bound is the
//! monotone metric on the union of the nodes' samples, `Q(X^1 u ... u X^K)`
//! (Q1 over a fixed direction set: exactly monotone, so no grasp below a
//! BBNode beats it), and, when the sets of K samples are few enough to list,
//! the Q1 of the best tuple the BBNode holds, which is exact and never
//! higher (`tuples.rs`). BBNodes are explored best-first on that bound; a
//! non-leaf BBNode is split on its largest `X^i`. With the list, the local
//! solve first tries the best tuples, so the search starts with an
//! incumbent (`seed.rs`). A leaf (one sample per
//! finger) is accepted when the bottom-up kinematics check passes:
//! memoised feasibility per BBNode (true, false, unknown), a leaf below an
//! infeasible BBNode cut at once, ancestors marked feasible from a feasible
//! descendant (Lemma 5.1), and an infeasible leaf sending the check to its
//! parent BBNode (spheres and cones of Eqs. 6 and 8), each check warm-started
//! from the nearest feasible ancestor's answer (`check.rs`); an ancestor
//! holding few tuples above the incumbent is passed over, and spare threads
//! check the next leaves. Before any of that, a BBNode two of whose
//! fingers' bounding spheres lie further apart than those fingertips can
//! ever be is cut (the triangle inequality over the finger chains, exact).
//! With a cyclically symmetric gripper, a BBNode that holds no tuple whose
//! first finger has the smallest sample index is cut too: every tuple has
//! exactly one such cyclic shift, and the shifts are one grasp turned with
//! the hand (`symmetry.rs`). When the queue empties, the incumbent is
//! optimal in the restricted space (the samples); with no incumbent, no
//! feasible grasp exists there.
//!
//! A check that ends without proof (time limit, numerical trouble), or a
//! leaf whose answer fails the exact acceptance, is never taken for
//! infeasible: the BBNode counts as unproven and the plan's status becomes
//! `limit` unless its bound is at most the incumbent's certified Q1 or
//! within the certified Q1's tolerance of it (`gap` then covers it).

mod check;
mod joint;
mod options;
mod result;
mod search;
mod seed;
mod tuples;
mod walk;

use std::time::Instant;

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::object::Object;

pub(crate) use options::check_space;
pub use options::{
    PlanLimits, PlanOptions, PlanProblem, SearchPolicy, DEFAULT_REFUTE_MIN_TUPLES,
    DEFAULT_REFUTE_NODES, DEFAULT_SEED_TUPLES, DEFAULT_TUPLE_LIMIT,
};
pub use result::{Grasp, PhaseSeconds, PlanResult, PlanStats, PlanStatus, Progress};
pub use walk::PlanObserver;

use search::Search;

/// Plans the best grasp of `object` with `gripper`.
///
/// ```no_run
/// use mixcone_grasp::{plan, Gripper, Object, PlanOptions, PlanProblem};
/// let object = Object::load(mixcone_grasp::objects::path("cylinder.obj"), 0.05).unwrap();
/// let hand = Gripper::builtin("three-finger").unwrap();
/// let options = PlanOptions {
///     problem: PlanProblem { points: 12, cells: 2, ..Default::default() },
///     ..Default::default()
/// };
/// let result = plan(&object, &hand, &options, &mut ()).unwrap();
/// println!("{} with {} grasps", result.status.as_str(), result.grasps.len());
/// ```
pub fn plan(
    object: &Object,
    gripper: &Gripper,
    options: &PlanOptions,
    observer: &mut dyn PlanObserver,
) -> Result<PlanResult, GraspError> {
    let clock = Instant::now();
    options.validate(gripper)?;
    // the plan's parallel work runs on threads of its own, so plans side by
    // side in one process do not wait for each other's checks
    let pool = plan_pool(options.policy.threads)?;
    pool.install(|| {
        let search = Search::prepare(object, gripper, options, clock)?;
        walk::search_best_first(search, options, clock, observer)
    })
}

/// The number of threads a plan checks on: `threads`, or one per core
/// when it is 0 ([`SearchPolicy::threads`]).
pub(crate) fn resolved_threads(threads: usize) -> usize {
    match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

/// A rayon pool of the plan's threads.
fn plan_pool(threads: usize) -> Result<rayon::ThreadPool, GraspError> {
    let threads = resolved_threads(threads);
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("mixcone-grasp-plan-{i}"))
        .build()
        .map_err(|e| GraspError::Input {
            what: "PlanOptions::policy.threads".into(),
            message: format!("no pool of {threads} threads: {e}"),
        })
}
