//! Work estimates: a solve's effort as a count that depends only on what the
//! solver did (its iterations) and on the sizes of the systems it solved,
//! never on the clock, so that it is the same on every run and machine.
//! [`Race`](crate::Race) compares its racers by it.
//!
//! One unit is about a microsecond on the machine the estimates were fitted
//! on (two cores of an AMD EPYC), over the node solves of branch-and-bound
//! and of the single tree on the CBLIB instances of `tests/data/instances`,
//! the IK models of the grasp planner and instances of the CBLIB families
//! at larger sizes:
//!
//! - an interior-point iteration factors and solves one KKT system; it
//!   took 0.017 to 0.061 us per entry of the conic data's rows, columns and
//!   nonzeros, and counts 0.05 per entry ([`interior_point`]);
//! - a simplex solve from a kept basis took about 20 us to start and 21 to
//!   86 us per iteration, which hypersparsity makes hard to tell from the
//!   sizes, and counts 20 plus 35 per iteration ([`simplex`]).

/// Entries of the conic data (rows, columns, nonzeros) per unit of one
/// interior-point iteration.
const ENTRIES_PER_UNIT: u64 = 20;

/// Units to start a simplex solve.
const SIMPLEX_START: u64 = 20;

/// Units per simplex iteration.
const SIMPLEX_ITERATION: u64 = 35;

/// The work of `iterations` interior-point iterations on conic data of
/// `rows` rows, `cols` columns and `nonzeros` nonzeros.
///
/// ```
/// use mixcone_api::work;
/// assert_eq!(work::interior_point(10, 100, 50, 850), 500);
/// assert_eq!(work::interior_point(0, 100, 50, 850), 0);
/// ```
pub fn interior_point(iterations: u64, rows: usize, cols: usize, nonzeros: usize) -> u64 {
    let entries = (rows as u64)
        .saturating_add(cols as u64)
        .saturating_add(nonzeros as u64);
    iterations.saturating_mul((entries / ENTRIES_PER_UNIT).max(1))
}

/// The work of one simplex solve of `iterations` iterations.
///
/// ```
/// use mixcone_api::work;
/// assert_eq!(work::simplex(0), 20);
/// assert_eq!(work::simplex(10), 370);
/// ```
pub fn simplex(iterations: u64) -> u64 {
    SIMPLEX_START.saturating_add(iterations.saturating_mul(SIMPLEX_ITERATION))
}
