//! The two-level branch-and-bound: on a small case its optimum equals brute
//! force over every tuple of distinct samples (with the gripper's cyclic
//! symmetry: over one tuple per shift class) with the same exact kinematics
//! check; the plan is the same on one thread and on two; an object far larger than the gripper is proven infeasible; the
//! annealing baseline in the same restricted space never reports a grasp
//! better than the proven optimum.

use mixcone_grasp::{
    anneal, plan, sample_surface, solve_grasp_ik, Acceptance, AnnealOptions, Contact, GraspCheck,
    Gripper, IkOptions, IkRequest, Object, PlanOptions, PlanStatus, Q1Options, SampleOptions,
    WrenchSpace,
};
use mixcone_grasp::{PlanProblem, SearchPolicy};

fn small_case() -> (Object, Gripper, PlanOptions) {
    let object = Object::load(mixcone_grasp::object::catalogue::path("prism.obj"), 1.0).unwrap();
    let gripper = Gripper::builtin("three-finger").unwrap();
    let options = PlanOptions {
        problem: PlanProblem {
            points: 12,
            cells: 2,
            ..Default::default()
        },
        ..Default::default()
    };
    (object, gripper, options)
}

#[test]
fn the_optimum_equals_brute_force_over_all_tuples() {
    optimum_equals_brute_force(false);
}

#[test]
fn with_symmetry_the_optimum_equals_brute_force_over_canonical_tuples() {
    optimum_equals_brute_force(true);
}

/// The planner against every tuple of distinct samples, or with `symmetry`
/// (the 3-finger gripper is cyclic) every tuple whose first sample has the
/// smallest index.
fn optimum_equals_brute_force(symmetry: bool) {
    let (object, gripper, options) = small_case();
    let options = PlanOptions {
        policy: SearchPolicy {
            symmetry,
            ..options.policy.clone()
        },
        ..options
    };
    assert!(gripper.is_cyclic());
    let result = plan(&object, &gripper, &options, &mut ()).unwrap();
    assert_eq!(
        result.status,
        PlanStatus::Optimal,
        "unresolved {}, unverified {}, bound {}, grasps {:?}",
        result.stats.unresolved_checks,
        result.stats.unverified,
        result.bound,
        result
            .grasps
            .iter()
            .map(|g| (g.q1, &g.samples))
            .collect::<Vec<_>>()
    );
    // on Liu et al.'s bound alone the search is longer and meets
    // BBNodes without canonical tuples (with exact bounds, so few BBNodes
    // are popped here that it may meet none)
    let monotone = plan(
        &object,
        &gripper,
        &PlanOptions {
            policy: SearchPolicy {
                tuple_limit: 0,
                ..options.policy.clone()
            },
            ..options.clone()
        },
        &mut (),
    )
    .unwrap();
    assert_eq!(monotone.stats.cut_by_symmetry > 0, symmetry);
    assert!(symmetry || result.stats.cut_by_symmetry == 0);
    assert_eq!(monotone.grasps[0].q1, result.grasps[0].q1);
    assert_eq!(monotone.grasps[0].samples, result.grasps[0].samples);
    let best = &result.grasps[0];
    // brute force: every tuple of distinct samples by its certified Q1,
    // best first; the first whose kinematics check gives a configuration
    // that passes the exact acceptance is the optimum
    let samples = sample_surface(
        &object,
        &SampleOptions {
            points: options.problem.points,
            seed: options.problem.seed,
            ..Default::default()
        },
    )
    .unwrap();
    let space = WrenchSpace::new(object.centroid, object.r_max, options.problem.mu).unwrap();
    let contact = |i: usize| Contact {
        point: samples.points[i],
        inward_normal: -samples.outward_normals[i],
    };
    let p = options.problem.points;
    let mut tuples = Vec::new();
    for a in 0..p {
        for b in 0..p {
            for c in 0..p {
                let canonical = a < b && a < c;
                if a != b && b != c && a != c && (canonical || !symmetry) {
                    let q = space
                        .q1_certified(&[contact(a), contact(b), contact(c)], &Q1Options::default());
                    if q.in_force_closure() {
                        tuples.push((q.lower, [a, b, c]));
                    }
                }
            }
        }
    }
    tuples.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let request = IkRequest {
        ik: IkOptions {
            cells: options.problem.cells,
            eps: options.problem.eps,
            ..Default::default()
        },
        directions: options.problem.directions,
        ..Default::default()
    };
    let acceptance = Acceptance {
        eps: options.problem.eps,
        ..Acceptance::default()
    };
    let mut brute = None;
    for (q, t) in &tuples {
        if q + 1e-12 < best.q1 {
            break; // below the planner's optimum: it would have to be found above
        }
        let contacts: Vec<Contact> = t.iter().map(|&i| contact(i)).collect();
        let o = solve_grasp_ik(&gripper, Some(&object), &contacts, &request).unwrap();
        let accepted = o.answer().map(|a| {
            GraspCheck::of(&gripper, Some(&object), &contacts, a, &acceptance)
                .unwrap()
                .accepted
        });
        match (o.feasible(), accepted) {
            (Some(true), Some(true)) => {
                brute = Some((*q, *t));
                break;
            }
            (Some(false), _) => {}
            // an unresolved check above the optimum would make the planner's proof void
            _ => assert!(
                *q <= best.q1 + 1e-12
                    || result.stats.unresolved_checks + result.stats.unverified > 0,
                "unresolved {t:?} at {q}: {:?}",
                o.unresolved()
            ),
        }
    }
    let (q, t) = brute.expect("brute force finds a grasp at least as good");
    assert!(
        (q - best.q1).abs() < 1e-12,
        "planner {} at {:?}, brute force {q} at {t:?}",
        best.q1,
        best.samples
    );
    // the answer reaches its contacts, verified, and the accounting adds up
    assert_eq!(best.contacts.len(), 3);
    assert!(best.check.accepted);
    assert!(best.check.position_residual <= acceptance.tolerance);
    assert!(best.check.normal_residual <= options.problem.eps);
    assert!(best.q1 > 0.0 && best.q1 <= best.q1_upper && best.q1_upper <= best.q1_search + 1e-12);
    assert!(result.stats.nodes > 0 && result.stats.cut_by_bound > 0);
    assert!(result.bound >= best.q1_upper - 1e-12);
    let gap = result.gap.expect("a gap with a grasp");
    assert!(gap <= 2.0 * options.problem.q1_tolerance, "gap {gap}");
}

#[test]
fn an_object_far_larger_than_the_gripper_is_infeasible() {
    let object = Object::load(mixcone_grasp::object::catalogue::path("prism.obj"), 20.0).unwrap();
    let gripper = Gripper::builtin("three-finger").unwrap();
    let options = PlanOptions {
        problem: PlanProblem {
            points: 12,
            cells: 2,
            ..Default::default()
        },
        ..Default::default()
    };
    let result = plan(&object, &gripper, &options, &mut ()).unwrap();
    assert_eq!(
        result.status,
        PlanStatus::Infeasible,
        "{:?}",
        result.grasps.first().map(|g| &g.samples)
    );
    assert!(result.grasps.is_empty());
    assert!(result.stats.cut_by_kinematics > 0);
}

/// What a plan's observer sees of the thread it is called on.
#[derive(Default)]
struct ThreadsSeen {
    updates: usize,
    pool_sizes: Vec<usize>,
    names: Vec<String>,
}

impl mixcone_grasp::PlanObserver for ThreadsSeen {
    fn update(&mut self, _: u64, _: f64, _: f64, _: u64) {
        self.updates += 1;
        self.pool_sizes.push(rayon::current_num_threads());
        let name = std::thread::current().name().unwrap_or("").to_string();
        self.names.push(name);
    }
}

/// A plan runs on a thread pool of its own, of `threads` threads, not on
/// rayon's global pool: plans side by side in one process (tests, a
/// user's batch) then cannot starve each other's time limits.
#[test]
fn a_plan_runs_on_threads_of_its_own() {
    let object = Object::load(mixcone_grasp::object::catalogue::path("prism.obj"), 20.0).unwrap();
    let gripper = Gripper::builtin("three-finger").unwrap();
    let threads = rayon::current_num_threads() + 1;
    let options = PlanOptions {
        problem: PlanProblem {
            points: 12,
            cells: 2,
            ..Default::default()
        },
        policy: SearchPolicy {
            threads,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut seen = ThreadsSeen::default();
    let result = plan(&object, &gripper, &options, &mut seen).unwrap();
    assert_eq!(result.status, PlanStatus::Infeasible);
    assert!(seen.updates > 0);
    assert!(
        seen.pool_sizes.iter().all(|&n| n == threads),
        "{:?}",
        seen.pool_sizes
    );
    assert!(
        seen.names
            .iter()
            .all(|n| n.starts_with("mixcone-grasp-plan-")),
        "{:?}",
        seen.names
    );
}

/// Without friction three contacts are never in force closure (each
/// wrench set is a ray, and three rays cannot span the wrench space), so
/// every tuple's Q1 is 0: no grasp, proven without a kinematics check.
/// Without the force-closure cut the search would check every tuple and
/// report one of Q1 0 as optimal.
#[test]
fn without_force_closure_there_is_no_grasp() {
    let object = mixcone_grasp::object::catalogue::embedded(1.0).unwrap();
    let gripper = Gripper::builtin("three-finger").unwrap();
    let options = PlanOptions {
        problem: PlanProblem {
            points: 12,
            cells: 2,
            mu: 0.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let result = plan(&object, &gripper, &options, &mut ()).unwrap();
    assert_eq!(result.status, PlanStatus::Infeasible);
    assert!(result.grasps.is_empty());
    assert_eq!(result.stats.kinematics_checks, 0);
    assert_eq!(result.stats.micp_solves, 0);
    assert_eq!(result.bound, 0.0);
}

#[test]
fn annealing_never_beats_the_proven_optimum() {
    let (object, gripper, options) = small_case();
    let result = plan(&object, &gripper, &options, &mut ()).unwrap();
    assert_eq!(result.status, PlanStatus::Optimal);
    let optimum = result.grasps[0].q1;
    let mut found = 0;
    for walk_seed in 0..3 {
        let a = anneal(
            &object,
            &gripper,
            &AnnealOptions {
                iterations: 3000,
                walk_seed,
                ..AnnealOptions::matching(&options)
            },
        )
        .unwrap();
        assert_eq!(a.iterations, 3000);
        assert!(a.checked <= a.candidates.min(20));
        let Some(g) = a.grasp else { continue };
        found += 1;
        assert!(
            g.q1 <= optimum + 1e-12,
            "walk {walk_seed}: annealing {} at {:?} above the proven optimum {optimum} at {:?}",
            g.q1,
            g.samples,
            result.grasps[0].samples
        );
        assert!(g.check.accepted && g.q1 > 0.0 && g.q1 <= g.q1_upper);
        // the reported configuration's residuals are those of its fingertips
        let kin = gripper.forward(&g.ik.joints).unwrap();
        let worst = g
            .contacts
            .iter()
            .enumerate()
            .map(|(f, c)| {
                (kin.tip_points[f].coords - (g.ik.rotation * c.point.coords + g.ik.translation))
                    .norm()
            })
            .fold(0.0, f64::max);
        assert!(
            (worst - g.ik.position_residual).abs() < 1e-9,
            "walk {walk_seed}: fingertips {worst} from their contacts, reported {}",
            g.ik.position_residual
        );
    }
    assert!(found > 0, "no walk found a grasp in 3000 steps");
}

#[test]
fn a_plan_is_the_same_on_one_thread_and_on_two() {
    let (object, gripper, options) = small_case();
    plans_agree_on_one_thread_and_on_two(&object, &gripper, &options);
    // without the local solve every leaf's check is the same whenever it
    // runs, so the spare thread checks the next leaves ahead
    let two = plans_agree_on_one_thread_and_on_two(
        &object,
        &gripper,
        &PlanOptions {
            policy: SearchPolicy {
                local: false,
                ..options.policy.clone()
            },
            ..options
        },
    );
    assert!(two.stats.checked_ahead > 0);
}

/// Plans on one thread and on two, checks they agree, and returns the second.
fn plans_agree_on_one_thread_and_on_two(
    object: &Object,
    gripper: &Gripper,
    options: &PlanOptions,
) -> mixcone_grasp::PlanResult {
    let run = |threads| {
        let options = PlanOptions {
            policy: SearchPolicy {
                threads,
                ..options.policy.clone()
            },
            ..options.clone()
        };
        plan(object, gripper, &options, &mut ()).unwrap()
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.stats.checked_ahead, 0);
    assert_eq!(one.status, two.status);
    assert_eq!(
        (
            one.stats.nodes,
            one.stats.cut_by_bound,
            one.stats.cut_by_kinematics
        ),
        (
            two.stats.nodes,
            two.stats.cut_by_bound,
            two.stats.cut_by_kinematics
        )
    );
    let path = |r: &mixcone_grasp::PlanResult| -> Vec<(u64, f64, f64)> {
        r.history
            .iter()
            .map(|h| (h.nodes, h.incumbent, h.bound))
            .collect()
    };
    assert_eq!(path(&one), path(&two));
    assert_eq!(one.grasps.len(), two.grasps.len());
    for (a, b) in one.grasps.iter().zip(&two.grasps) {
        assert_eq!((&a.samples, a.q1), (&b.samples, b.q1));
        // (an MICP answer's residuals are NaN, so the fields one by one)
        assert_eq!(
            (&a.ik.joints, a.ik.rotation, a.ik.translation),
            (&b.ik.joints, b.ik.rotation, b.ik.translation),
            "the warm starts took another path"
        );
    }
    // two threads check ahead up the chain: never fewer checks
    assert!(
        two.stats.kinematics_checks >= one.stats.kinematics_checks,
        "{} checks on two threads, {} on one",
        two.stats.kinematics_checks,
        one.stats.kinematics_checks
    );
    two
}

#[test]
fn how_internal_bbnodes_are_checked_changes_the_work_not_the_optimum() {
    let (object, gripper, options) = small_case();
    // every internal BBNode on a chain is checked (by default, at these
    // few samples, none holds enough tuples above the incumbent)
    let options = PlanOptions {
        policy: SearchPolicy {
            refute_min_tuples: 0,
            ..options.policy.clone()
        },
        ..options
    };
    let run = |o: PlanOptions| plan(&object, &gripper, &o, &mut ()).unwrap();
    let default = run(options.clone());
    // every refutation gives up before its first node: no pruning above the leaves
    let no_nodes = run(PlanOptions {
        policy: SearchPolicy {
            refute_node_limit: Some(0),
            ..options.policy.clone()
        },
        ..options.clone()
    });
    // the paper's Algorithm 4 at every BBNode
    let full = run(PlanOptions {
        policy: SearchPolicy {
            internal_collisions: true,
            ..options.policy.clone()
        },
        ..options
    });
    for other in [&no_nodes, &full] {
        assert_eq!(other.status, PlanStatus::Optimal);
        assert_eq!(
            other.grasps[0].q1, default.grasps[0].q1,
            "{:?} against {:?}",
            other.grasps[0].samples, default.grasps[0].samples
        );
    }
    assert!(default.stats.refuted_internal > 0 && default.stats.unrefuted_at_limit == 0);
    assert_eq!(no_nodes.stats.refuted_internal, 0);
    assert!(no_nodes.stats.unrefuted_at_limit > 0);
    assert!(full.stats.refuted_internal > 0 && full.stats.unrefuted_at_limit == 0);
}

#[test]
fn exact_bounds_the_seed_and_fewer_refutations_change_the_work_not_the_optimum() {
    let (object, gripper, options) = small_case();
    let run = |o: PlanOptions| plan(&object, &gripper, &o, &mut ()).unwrap();
    let default = run(options.clone());
    // Liu et al.'s bound alone (no tuple list, so no seed either)
    let monotone = run(PlanOptions {
        policy: SearchPolicy {
            tuple_limit: 0,
            ..options.policy.clone()
        },
        ..options.clone()
    });
    let unseeded = run(PlanOptions {
        policy: SearchPolicy {
            seed_tuples: 0,
            ..options.policy.clone()
        },
        ..options.clone()
    });
    // every internal BBNode on a chain refuted, as in Algorithm 2
    let every = run(PlanOptions {
        policy: SearchPolicy {
            refute_min_tuples: 0,
            ..options.policy.clone()
        },
        ..options.clone()
    });
    // a list too long for the limit: the monotone bound
    let over = run(PlanOptions {
        policy: SearchPolicy {
            tuple_limit: 219, // C(12, 3) = 220
            ..options.policy.clone()
        },
        ..options
    });
    for other in [&monotone, &unseeded, &every, &over] {
        assert_eq!(other.status, PlanStatus::Optimal);
        assert_eq!(
            other.grasps[0].q1, default.grasps[0].q1,
            "{:?} against {:?}",
            other.grasps[0].samples, default.grasps[0].samples
        );
    }
    assert!(default.stats.seed_local_solves > 0 && unseeded.stats.seed_local_solves == 0);
    assert_eq!(monotone.stats.seed_local_solves, 0);
    assert_eq!(over.stats.nodes, monotone.stats.nodes);
    // the exact bound never pops more BBNodes than the monotone one
    assert!(
        unseeded.stats.nodes < monotone.stats.nodes,
        "{} BBNodes with exact bounds, {} without",
        unseeded.stats.nodes,
        monotone.stats.nodes
    );
    assert!(every.stats.refuted_internal >= default.stats.refuted_internal);
}

/// The Barrett hand's pairwise reach refuses tuples without an MICP and
/// proves the same: on the prism at P = 8, N = 2 (every leaf checked, no
/// refutations, no local solve, so that every tuple meets the MICP) both
/// plans prove that no grasp exists, the one with the reach from fewer
/// checks. The 3-finger gripper's pairs are not tabled: there it changes
/// nothing at all.
#[test]
fn the_pair_reach_changes_the_checks_not_the_proof() {
    let object = Object::load(mixcone_grasp::object::catalogue::path("prism.obj"), 1.0).unwrap();
    let barrett = Gripper::builtin("barrett").unwrap();
    let options = PlanOptions {
        problem: PlanProblem {
            points: 8,
            cells: 2,
            ..Default::default()
        },
        policy: SearchPolicy {
            local: false,
            refute_min_tuples: usize::MAX,
            reach_cells: 1 << 16,
            threads: 1,
            joint_reach: false,
            ..Default::default()
        },
        ..Default::default()
    };
    let with = plan(&object, &barrett, &options, &mut ()).unwrap();
    let without = plan(
        &object,
        &barrett,
        &PlanOptions {
            policy: SearchPolicy {
                pair_reach: false,
                ..options.policy.clone()
            },
            ..options.clone()
        },
        &mut (),
    )
    .unwrap();
    assert_eq!(without.status, PlanStatus::Infeasible);
    assert_eq!(with.status, PlanStatus::Infeasible);
    assert!(with.stats.reach_refused > 0 && without.stats.reach_refused == 0);
    assert!(
        with.stats.kinematics_checks < without.stats.kinematics_checks,
        "{} checks with the reach, {} without",
        with.stats.kinematics_checks,
        without.stats.kinematics_checks
    );
    let three = three_finger_small_case_unchanged_by(|o| PlanOptions {
        policy: SearchPolicy {
            pair_reach: false,
            ..o.policy.clone()
        },
        ..o
    });
    assert_eq!(three.stats.reach_refused, 0);
}

/// The joint reach of all fingertips refuses leaves without an MICP and
/// proves the same: on the Barrett hand's small prism case above both
/// plans prove that no grasp exists, the one with the joint reach from
/// fewer MICP solves, and the same on one thread and on two. The 3-finger
/// gripper's fingertips move more dofs than the test bisects: there it
/// changes nothing at all.
#[test]
fn the_joint_reach_changes_the_solves_not_the_proof() {
    let barrett = Gripper::builtin("barrett").unwrap();
    let options = PlanOptions {
        problem: PlanProblem {
            points: 10,
            cells: 2,
            ..Default::default()
        },
        policy: SearchPolicy {
            local: false,
            refute_min_tuples: usize::MAX,
            reach_cells: 1 << 16,
            threads: 1,
            ..Default::default()
        },
        ..Default::default()
    };
    let without_joint = PlanOptions {
        policy: SearchPolicy {
            joint_reach: false,
            ..options.policy.clone()
        },
        ..options.clone()
    };
    let small = Object::load(mixcone_grasp::object::catalogue::path("prism.obj"), 1.0).unwrap();
    let with = plan(&small, &barrett, &options, &mut ()).unwrap();
    let without = plan(&small, &barrett, &without_joint, &mut ()).unwrap();
    assert_eq!(with.status, PlanStatus::Infeasible);
    assert_eq!(without.status, PlanStatus::Infeasible);
    assert!(
        with.stats.joint_refused > 0 && without.stats.joint_refused == 0,
        "{} refused with, {} without; {} sets not in force closure",
        with.stats.joint_refused,
        without.stats.joint_refused,
        with.stats.not_force_closure
    );
    assert!(
        with.stats.micp_solves < without.stats.micp_solves,
        "{} MICP solves with the joint reach, {} without",
        with.stats.micp_solves,
        without.stats.micp_solves
    );
    // its verdicts, memoised and computed in parallel batches, leave the
    // search the same on any number of threads
    plans_agree_on_one_thread_and_on_two(&small, &barrett, &options);
    let three = three_finger_small_case_unchanged_by(|o| PlanOptions {
        policy: SearchPolicy {
            joint_reach: false,
            ..o.policy.clone()
        },
        ..o
    });
    // on the small grid a leaf goes straight from its local solve to the
    // MICP, and the 3-finger gripper's joint reach refuses nothing
    assert_eq!(three.stats.joint_refused, 0);
}

/// Above the small grids, a 3-finger leaf whose local solve fails meets
/// the pose reach at the acceptance's tolerance before its MICP: it
/// refuses leaves, and the plan proves the optimum the small grid does.
#[test]
fn the_pose_reach_refuses_leaves_before_their_micp() {
    let (object, three, small) = small_case();
    let finer = PlanOptions {
        problem: PlanProblem {
            cells: 5,
            ..small.problem.clone()
        },
        ..small.clone()
    };
    let a = plan(&object, &three, &small, &mut ()).unwrap();
    let b = plan(&object, &three, &finer, &mut ()).unwrap();
    assert_eq!(b.status, PlanStatus::Optimal);
    assert!(b.stats.joint_refused > 0, "{:?}", b.stats);
    assert_eq!(a.grasps[0].samples, b.grasps[0].samples);
}

/// Plans the 3-finger small case with its options and with `change` made
/// to them, asserts that both plans are the same (BBNodes, checks, the
/// optimum's tuple), and returns the first.
fn three_finger_small_case_unchanged_by(
    change: impl FnOnce(PlanOptions) -> PlanOptions,
) -> mixcone_grasp::PlanResult {
    let (object, three, small) = small_case();
    let a = plan(&object, &three, &small, &mut ()).unwrap();
    let b = plan(&object, &three, &change(small), &mut ()).unwrap();
    assert_eq!(
        (
            a.stats.nodes,
            a.stats.kinematics_checks,
            a.grasps[0].samples.clone()
        ),
        (
            b.stats.nodes,
            b.stats.kinematics_checks,
            b.grasps[0].samples.clone()
        )
    );
    a
}

/// The optimum owes nothing to the heuristics: on one thread and on two
/// (two run leaf checks ahead), with every internal BBNode refuted or none,
/// and with and without the seed, the plan is optimal at the same certified
/// Q1 and the same grasp.
#[test]
fn the_optimum_does_not_depend_on_the_heuristics() {
    let (object, gripper, options) = small_case();
    let mut answers = Vec::new();
    for threads in [1, 2] {
        for refute_min_tuples in [0, usize::MAX] {
            for seed_tuples in [0, mixcone_grasp::planner::DEFAULT_SEED_TUPLES] {
                let o = PlanOptions {
                    policy: SearchPolicy {
                        threads,
                        refute_min_tuples,
                        seed_tuples,
                        ..options.policy.clone()
                    },
                    ..options.clone()
                };
                let r = plan(&object, &gripper, &o, &mut ()).unwrap();
                assert_eq!(
                    r.status,
                    PlanStatus::Optimal,
                    "{threads} {refute_min_tuples} {seed_tuples}"
                );
                let g = &r.grasps[0];
                assert!(g.check.accepted);
                answers.push((
                    (threads, refute_min_tuples, seed_tuples),
                    g.q1,
                    g.samples.clone(),
                ));
            }
        }
    }
    let (_, q1, samples) = answers[0].clone();
    for (setting, q, s) in &answers {
        assert_eq!((*q, s), (q1, &samples), "{setting:?}");
    }
}

/// GraspIt's own setting: the contacts stay where the fingers close, off
/// the samples. A reported grasp is a real configuration (it passes the
/// exact acceptance at its contacts, which lie on the surface) with a
/// certified Q1, and the walk's counts add up.
#[test]
fn annealing_on_the_surface_reports_real_grasps() {
    let (object, gripper, options) = small_case();
    let surface = mixcone_grasp::object::surface::Surface::new(&object.mesh).unwrap();
    let mut found = 0;
    for walk_seed in 0..3 {
        let a = anneal(
            &object,
            &gripper,
            &AnnealOptions {
                iterations: 2000,
                walk_seed,
                contacts: mixcone_grasp::AnnealContacts::Surface,
                ..AnnealOptions::matching(&options)
            },
        )
        .unwrap();
        assert_eq!(a.iterations, 2000);
        assert!(a.checked <= a.candidates && a.candidates <= a.grasping_steps);
        let Some(g) = a.grasp else { continue };
        found += 1;
        assert!(g.samples.is_empty());
        assert!(
            g.check.accepted && g.q1 > 0.0 && g.q1 <= g.q1_upper,
            "{:?}",
            g.check
        );
        for c in &g.contacts {
            assert!(surface.closest(&c.point).distance < 1e-9);
        }
        let q = WrenchSpace::new(object.centroid, object.r_max, options.problem.mu)
            .unwrap()
            .q1_certified(&g.contacts, &Q1Options::default());
        assert_eq!(q.lower, g.q1);
    }
    // GraspIt's contact model leaves the pads' angle free, so the closed
    // hands settle onto their contacts (two of the three walks here)
    assert!(found >= 1, "no walk found a surface grasp");
}

/// Under a time limit the seed's local solves stop after a quarter of the
/// time left, so that the search gets its turn: on the torus with the
/// 3-finger gripper, where they fail, a thousand of them would take the
/// whole limit before the first BBNode.
#[test]
fn the_seed_leaves_the_search_its_time() {
    let path = mixcone_grasp::object::catalogue::path("torus.obj");
    let unit = Object::load(&path, 1.0).unwrap();
    let object = Object::load(&path, 0.06 / unit.r_max).unwrap();
    let gripper = Gripper::builtin("three-finger").unwrap();
    let options = PlanOptions {
        problem: PlanProblem {
            points: 40,
            cells: 2,
            ..Default::default()
        },
        limits: mixcone_grasp::PlanLimits {
            time_limit: Some(4.0),
            ..Default::default()
        },
        ..Default::default()
    };
    // the plan runs on threads of its own: the tests beside it keep the
    // global pool busy with their checks
    let result = plan(&object, &gripper, &options, &mut ()).unwrap();
    assert!(result.stats.nodes > 0, "{:?}", result.stats);
    assert!(
        result.stats.seed_local_solves < options.policy.seed_tuples as u64,
        "{:?}",
        result.stats
    );
}
