//! The search itself: nodes, the best-bound queue with dives, incumbents, limits.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::rc::Rc;
use std::time::Instant;

use mixcone_api::{
    progress_line, Backend, BackendError, BoundPropagator, BoundSession, OuterSession, Solution,
    SolveOptions, SosSplit, StandardForm, Status,
};

use crate::branching::{PseudoCosts, DOWN, UP};
use crate::BranchAndBound;

mod outer;
mod probe;
mod strong;

/// One bound change on the path from the root, shared between siblings' descendants.
struct Change {
    col: usize,
    lower: f64,
    upper: f64,
    parent: Option<Rc<Change>>,
}

/// How a node came about, for the pseudo-costs.
#[derive(Clone, Copy)]
struct Origin {
    col: usize,
    dir: usize,
    distance: f64,
    parent_bound: f64,
}

struct Node {
    /// Lower bound on the node's optimum (minimisation), from its parent.
    bound: f64,
    depth: usize,
    changes: Option<Rc<Change>>,
    origin: Option<Origin>,
    /// How often the node's linear program was solved again after a
    /// conic subproblem at its integral point (single-tree outer approximation).
    retries: u8,
}

/// Heap entry: smallest bound first, deeper first on ties.
struct Queued(Node);

impl PartialEq for Queued {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Queued {}
impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .0
            .bound
            .total_cmp(&self.0.bound)
            .then(self.0.depth.cmp(&other.0.depth))
    }
}

pub(crate) struct Search<'a> {
    bnb: &'a BranchAndBound,
    form: &'a StandardForm,
    options: &'a SolveOptions,
    /// The relaxation: integrality dropped, integer bounds rounded inwards.
    relaxed: StandardForm,
    /// The relaxation backend's session on `relaxed`: nodes change only bounds.
    session: Box<dyn BoundSession + 'a>,
    /// The linear outer approximation of `relaxed` whose programs relax
    /// the nodes, in single-tree outer approximation.
    outer: Option<Box<dyn OuterSession + 'a>>,
    /// Conic subproblems solved at integral points of `outer`.
    subproblems: u64,
    /// Relaxations of children solved by strong branching.
    strong_solves: u64,
    /// Bound propagation over the linear rows, when enabled.
    propagator: Option<BoundPropagator>,
    /// +1 to minimise, -1 to maximise: internal values are `sign * objective`.
    sign: f64,
    start: Instant,
    incumbent: Option<(f64, Vec<f64>)>,
    /// Smallest bound of a leaf whose relaxation gave no proof.
    unresolved: f64,
    /// Smallest bound of a node pruned by the incumbent (at least the cutoff).
    pruned: f64,
    nodes: u64,
    iterations: u64,
    /// The inner solves' work ([`Solution::work`]), which the pace reads.
    work: u64,
    pseudo: PseudoCosts,
    /// Branching priorities found by probing, for a form that states none
    /// (empty when probing found no order).
    inferred_priority: Vec<i32>,
    /// Probing proved the root box empty: the search has no node to open.
    root_proven_empty: bool,
    /// When the last progress line was printed.
    last_report: f64,
    /// Improving incumbents found by the search (starts not counted).
    improvements: u64,
}

/// The open nodes: the best-bound queue and the node being dived into.
struct Open {
    heap: BinaryHeap<Queued>,
    dive: Option<Node>,
}

impl Open {
    /// The dive's next node, else the best-bound one.
    fn next(&mut self) -> Option<Node> {
        self.dive
            .take()
            .or_else(|| self.heap.pop().map(|Queued(n)| n))
    }

    /// The bound at the top of the queue (the smallest).
    fn best_bound(&self) -> f64 {
        self.heap.peek().map_or(f64::INFINITY, |Queued(n)| n.bound)
    }

    /// The smallest bound of the queued nodes.
    fn min_bound(&self) -> f64 {
        self.heap
            .iter()
            .map(|Queued(n)| n.bound)
            .fold(f64::INFINITY, f64::min)
    }
}

enum Stop {
    Done,
    Time,
    Nodes,
    Solutions,
}

impl<'a> Search<'a> {
    pub(crate) fn new(
        bnb: &'a BranchAndBound,
        form: &'a StandardForm,
        options: &'a SolveOptions,
    ) -> Result<Self, BackendError> {
        let mut relaxed = form.clone();
        for j in 0..relaxed.num_cols() {
            if relaxed.integer[j] {
                relaxed.col_lower[j] = (relaxed.col_lower[j] - bnb.integrality_tolerance).ceil();
                relaxed.col_upper[j] = (relaxed.col_upper[j] + bnb.integrality_tolerance).floor();
                relaxed.integer[j] = false;
            }
        }
        relaxed.sos.clear(); // branched on here, never seen by the relaxation
        let session = bnb.relaxation.session(&relaxed)?;
        let outer = match &bnb.outer {
            Some(o) => Some(o.outer_session(&relaxed)?),
            None => None,
        };
        let propagator = bnb
            .propagation
            .then(|| BoundPropagator::new(form, bnb.integrality_tolerance));
        let mut search = Search {
            bnb,
            form,
            options,
            relaxed,
            session,
            outer,
            subproblems: 0,
            strong_solves: 0,
            propagator,
            sign: form.sense.sign(),
            start: Instant::now(),
            incumbent: None,
            unresolved: f64::INFINITY,
            pruned: f64::INFINITY,
            nodes: 0,
            iterations: 0,
            work: 0,
            pseudo: PseudoCosts::new(form.num_cols()),
            inferred_priority: Vec::new(),
            root_proven_empty: false,
            last_report: 0.0,
            improvements: 0,
        };
        if bnb.probing {
            search.probe();
        }
        Ok(search)
    }

    /// Probes the root box ([`probe`]): the binaries it fixes are fixed in
    /// the relaxation's bounds, which every node box starts from. In a
    /// feasibility problem (a zero objective) that states no priorities,
    /// the inference counts become the branching priorities: there are no
    /// objective gains for the pseudo-costs to measure, and what a binary
    /// decides is the best prior. With an objective the pseudo-costs
    /// choose by measured gains, and counts ranked above them branched
    /// sssd-weak-15-4's twelve binaries of count 5 before its sixty of
    /// count 3, which doubled the single tree's nodes. Both sides of a
    /// binary empty prove the form infeasible.
    fn probe(&mut self) {
        let (mut lower, mut upper) = (
            self.relaxed.col_lower.clone(),
            self.relaxed.col_upper.clone(),
        );
        if !self.propagate(&mut lower, &mut upper) {
            return; // the root node proves it
        }
        let probing = self.probe_root(&lower, &upper);
        if probing.infeasible {
            self.root_proven_empty = true;
            return;
        }
        for (col, value) in probing.fixed {
            self.relaxed.col_lower[col] = value;
            self.relaxed.col_upper[col] = value;
        }
        if self.form.branch_priority.is_empty() && self.form.is_feasibility() {
            self.inferred_priority = probing.counts;
        }
    }

    /// The branching priority of `col`: the form's, else probing's.
    fn priority(&self, col: usize) -> i32 {
        if self.form.branch_priority.is_empty() {
            self.inferred_priority.get(col).copied().unwrap_or(0)
        } else {
            self.form.priority(col)
        }
    }

    /// One progress line on stderr: nodes, open nodes, incumbent, bound, gap, time.
    fn report(&mut self, open: usize, bound: f64, last: bool) {
        let now = self.elapsed();
        if !self.options.progress || (!last && now - self.last_report < 1.0) {
            return;
        }
        self.last_report = now;
        let sign = self.sign;
        let incumbent = self.incumbent.as_ref().map(|(v, _)| sign * v);
        let bound = bound.is_finite().then_some(sign * bound);
        let mut counters = vec![("nodes", self.nodes), ("open", open as u64)];
        if let Some(outer) = &self.outer {
            counters.push(("cuts", outer.cuts() as u64));
            counters.push(("subproblems", self.subproblems));
        }
        if self.strong_solves > 0 {
            counters.push(("strong", self.strong_solves));
        }
        eprintln!(
            "{}",
            progress_line(self.bnb.name(), &counters, incumbent, bound, now)
        );
    }

    /// Nodes whose bound is at least this cannot improve the incumbent by the gap.
    fn cutoff(&self) -> f64 {
        let by_incumbent = match &self.incumbent {
            Some((v, _)) => v - self.options.abs_gap.max(self.options.rel_gap * v.abs()),
            None => f64::INFINITY,
        };
        by_incumbent.min(self.user_cutoff())
    }

    /// The cutoff of the options in the internal, minimised sense.
    fn user_cutoff(&self) -> f64 {
        self.options.cutoff.map_or(f64::INFINITY, |c| self.sign * c)
    }

    fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Accepts `x` as incumbent if it is feasible for the original form (after
    /// rounding the integers, and if needed after a solve with them fixed) and
    /// better. Returns whether it (or its polish) was feasible.
    fn offer(&mut self, x: &[f64]) -> Result<bool, BackendError> {
        let mut point = x.to_vec();
        self.form.round_integers(&mut point);
        if !self.point_is_feasible(&point) {
            let (lower, upper) = (
                self.relaxed.col_lower.clone(),
                self.relaxed.col_upper.clone(),
            );
            match self.polish_within(&point, &lower, &upper, false)? {
                (Status::Optimal, Some(y)) => point = y,
                _ => return Ok(false),
            }
        }
        Ok(self.accept(point))
    }

    /// The continuous part re-solved with the discrete choices of `point`
    /// fixed, within the box `[lower, upper]` (tightened by propagation
    /// when `propagated`, as the subproblems of outer approximation are):
    /// its status and its optimum, integers rounded. An outer approximation
    /// learns the tangent cuts at that optimum, and from a subproblem
    /// (`propagated`) that the solve proves infeasible its certificate cuts.
    fn polish_within(
        &mut self,
        point: &[f64],
        lower: &[f64],
        upper: &[f64],
        propagated: bool,
    ) -> Result<(Status, Option<Vec<f64>>), BackendError> {
        let (mut lower, mut upper) = (lower.to_vec(), upper.to_vec());
        if !self
            .form
            .pin_discrete_choices(point, &mut lower, &mut upper)
            || (propagated && !self.propagate(&mut lower, &mut upper))
        {
            return Ok((Status::Infeasible, None));
        }
        let s = self.relaxation_solve(&lower, &upper)?;
        if propagated && s.status == Status::Infeasible {
            self.learn_certificates()?;
        }
        match (s.status, s.x) {
            (Status::Optimal, Some(mut y)) => {
                self.form.round_integers(&mut y);
                if let Some(outer) = self.outer.as_mut() {
                    outer.cut_at(&y)?;
                }
                Ok((Status::Optimal, Some(y)))
            }
            (status, _) => Ok((status, None)),
        }
    }

    /// Hands the certificate cuts of the last conic solve, an infeasible
    /// subproblem at an integral point of the outer approximation, to the
    /// outer approximation when the option is on.
    ///
    /// Measured and left out: the polishes of rounded points (their
    /// assignments are not the linear program's; their rows sent the
    /// single tree on the IK's ik-n8-t9 file from 187 nodes to 2,444), and
    /// dual optima (their rows are the cones' tangents at the subproblem's
    /// optimum, aggregated, which the disaggregated tangents of `cut_at`
    /// already hold: on CBLIB they only grew the linear programs,
    /// sssd-weak-15-4's search from 26,637 nodes to 30,364).
    fn learn_certificates(&mut self) -> Result<(), BackendError> {
        match self.outer.as_mut() {
            Some(outer) if self.bnb.certificate_cuts => {
                outer.add_cuts(&self.session.certificate_cuts())
            }
            _ => Ok(()),
        }
    }

    /// Takes `point` as the incumbent when it satisfies the form and is
    /// better; whether it satisfies the form.
    fn accept(&mut self, point: Vec<f64>) -> bool {
        if !self.point_is_feasible(&point) {
            return false;
        }
        let value = self.sign * self.form.objective_value(&point);
        if value < self.user_cutoff() && self.incumbent.as_ref().is_none_or(|(v, _)| value < *v) {
            self.incumbent = Some((value, point));
            self.improvements += 1;
        }
        true
    }

    /// Whether `x` satisfies the original form within the incumbent tolerance.
    fn point_is_feasible(&self, x: &[f64]) -> bool {
        self.form
            .is_feasible_within(x, self.bnb.feasibility_tolerance)
    }

    /// Counts a child cut off (infeasible or pruned) for its branching variable.
    fn record_cutoff(&mut self, origin: Option<Origin>) {
        if let Some(o) = origin {
            self.pseudo.record_cutoff(o.col, o.dir);
        }
    }

    /// The relaxation under the column box `[lower, upper]`.
    fn relaxation_solve(&mut self, lower: &[f64], upper: &[f64]) -> Result<Solution, BackendError> {
        let opts = self.options.for_inner_solve(self.elapsed());
        let s = self.session.solve_within(lower, upper, &opts)?;
        self.iterations += s.iterations;
        self.work = self.work.saturating_add(s.work);
        Ok(s)
    }

    /// The column box of `node`: the relaxation's, tightened along its path.
    fn node_box(&self, node: &Node) -> (Vec<f64>, Vec<f64>) {
        let (mut lower, mut upper) = (
            self.relaxed.col_lower.clone(),
            self.relaxed.col_upper.clone(),
        );
        let mut chain = Vec::with_capacity(node.depth);
        let mut at = node.changes.as_ref();
        while let Some(c) = at {
            chain.push(c);
            at = c.parent.as_ref();
        }
        for c in chain.into_iter().rev() {
            lower[c.col] = lower[c.col].max(c.lower);
            upper[c.col] = upper[c.col].min(c.upper);
        }
        (lower, upper)
    }

    fn child(
        &self,
        node: &Node,
        bound: f64,
        col: usize,
        lower: f64,
        upper: f64,
        origin: Option<Origin>,
    ) -> Node {
        Node {
            bound,
            depth: node.depth + 1,
            changes: Some(Rc::new(Change {
                col,
                lower,
                upper,
                parent: node.changes.clone(),
            })),
            origin,
            retries: 0,
        }
    }

    /// Tightens the box by the rows (when propagation is on) and the SOS
    /// sets, in turn until neither changes it (at most a few rounds);
    /// false when they prove it empty.
    fn propagate(&self, lower: &mut [f64], upper: &mut [f64]) -> bool {
        for _ in 0..4 {
            if let Some(p) = &self.propagator {
                if !p.tighten(lower, upper) {
                    return false;
                }
            }
            let mut changed = false;
            for set in &self.form.sos {
                match set.propagate(lower, upper) {
                    None => return false,
                    Some(c) => changed |= c,
                }
            }
            if !changed {
                break;
            }
        }
        true
    }

    /// A child of `node` whose box fixes the given columns to zero.
    fn zeroed_child(&self, node: &Node, bound: f64, columns: &[usize]) -> Node {
        let mut changes = node.changes.clone();
        for &col in columns {
            changes = Some(Rc::new(Change {
                col,
                lower: 0.0,
                upper: 0.0,
                parent: changes,
            }));
        }
        Node {
            bound,
            depth: node.depth + 1,
            changes,
            origin: None,
            retries: 0,
        }
    }

    /// Queues the two children of an SOS branching of `set`; the one that
    /// keeps more of `x` (the relaxation's leaning) is dived into.
    fn branch_on_sos(
        &self,
        node: &Node,
        bound: f64,
        set: usize,
        split: SosSplit,
        x: Option<&[f64]>,
    ) -> (Node, Node) {
        let columns = &self.form.sos[set].columns;
        let zeroed =
            |positions: &[usize]| -> Vec<usize> { positions.iter().map(|&p| columns[p]).collect() };
        let lost = |positions: &[usize]| -> f64 {
            x.map_or(0.0, |x| {
                positions.iter().map(|&p| x[columns[p]].abs()).sum()
            })
        };
        let left = self.zeroed_child(node, bound, &zeroed(&split.left));
        let right = self.zeroed_child(node, bound, &zeroed(&split.right));
        if lost(&split.left) <= lost(&split.right) {
            (left, right)
        } else {
            (right, left)
        }
    }

    /// The SOS set `x` violates most (relative to its members' size), with
    /// the branching that separates `x`.
    fn violated_sos(&self, x: &[f64]) -> Option<(usize, SosSplit)> {
        let tolerance = self.bnb.feasibility_tolerance;
        self.form
            .sos
            .iter()
            .enumerate()
            .filter_map(|(k, set)| {
                let scale = set.magnitude(x).max(1.0);
                let violation = set.violation(x) / scale;
                (violation > tolerance)
                    .then(|| set.split_at(x, tolerance * scale))
                    .flatten()
                    .map(|split| (k, split, violation))
            })
            .max_by(|a, b| a.2.total_cmp(&b.2))
            .map(|(k, split, _)| (k, split))
    }

    /// Splits `node`'s box `[lower, upper]` in two on its widest unfixed
    /// integer, both halves queued with `bound`; with every integer fixed,
    /// the node stays unresolved (its bound keeps the answer from being a
    /// proof).
    fn split_widest(
        &mut self,
        node: &Node,
        bound: f64,
        lower: &[f64],
        upper: &[f64],
        heap: &mut BinaryHeap<Queued>,
    ) {
        let widest = (0..lower.len())
            .filter(|&j| self.form.integer[j] && lower[j] < upper[j])
            .max_by(|&a, &b| (upper[a] - lower[a]).total_cmp(&(upper[b] - lower[b])));
        let Some(col) = widest else {
            // with every integer fixed, an SOS set the box leaves open is split
            let open = self
                .form
                .sos
                .iter()
                .enumerate()
                .find_map(|(k, set)| set.split_open(lower, upper).map(|split| (k, split)));
            match open {
                Some((set, split)) => {
                    let (first, second) = self.branch_on_sos(node, bound, set, split, None);
                    heap.push(Queued(first));
                    heap.push(Queued(second));
                }
                None => self.unresolved = self.unresolved.min(bound),
            }
            return;
        };
        let (lo, up) = (lower[col], upper[col]);
        let mid = if lo.is_finite() && up.is_finite() {
            ((lo + up) / 2.0).floor()
        } else if lo.is_finite() {
            lo
        } else if up.is_finite() {
            up - 1.0
        } else {
            0.0
        };
        heap.push(Queued(self.child(
            node,
            bound,
            col,
            f64::NEG_INFINITY,
            mid,
            None,
        )));
        heap.push(Queued(self.child(
            node,
            bound,
            col,
            mid + 1.0,
            f64::INFINITY,
            None,
        )));
    }

    /// Best-bound branch-and-bound with dives: each node's box is
    /// presolved by bound propagation, its relaxation solved, and the node
    /// pruned on a proof, accepted as an incumbent, or split.
    pub(crate) fn run(mut self) -> Result<Solution, BackendError> {
        self.offer_starts()?;
        let mut open = Open {
            heap: BinaryHeap::new(),
            dive: (!self.root_proven_empty).then_some(Node {
                bound: f64::NEG_INFINITY,
                depth: 0,
                changes: None,
                origin: None,
                retries: 0,
            }),
        };
        let stop = loop {
            let Some(node) = open.next() else {
                break Stop::Done;
            };
            if self.options.progress {
                let open_min = open.best_bound().min(node.bound);
                self.report(open.heap.len() + 1, open_min.min(self.unresolved), false);
            }
            if node.bound >= self.cutoff() {
                self.pruned = self.pruned.min(node.bound);
                continue;
            }
            if let Some(stop) = self.limit_reached() {
                open.heap.push(Queued(node));
                break stop;
            }
            self.nodes += 1;
            self.process(node, &mut open)?;
        };
        let open_bound = open.min_bound();
        let count = open.heap.len();
        Ok(self.finish(stop, open_bound, count))
    }

    /// The solver's warm start and the user's start, as incumbents.
    fn offer_starts(&mut self) -> Result<(), BackendError> {
        let starts = [self.bnb.warm_start.clone(), self.options.start.clone()];
        for x in starts.into_iter().flatten() {
            if x.len() == self.form.num_cols() {
                self.offer(&x)?;
            }
        }
        self.improvements = 0;
        Ok(())
    }

    /// The time, node and solution limits.
    fn limit_reached(&self) -> Option<Stop> {
        if self.options.time_limit.is_some_and(|t| self.elapsed() >= t) {
            return Some(Stop::Time);
        }
        if self.options.node_limit.is_some_and(|n| self.nodes >= n) {
            return Some(Stop::Nodes);
        }
        if self
            .options
            .pace
            .as_ref()
            .is_some_and(|p| !p.go_on(self.work))
        {
            return Some(Stop::Nodes);
        }
        if self
            .options
            .solution_limit
            .is_some_and(|n| self.improvements >= n.max(1))
        {
            return Some(Stop::Solutions);
        }
        None
    }

    /// One node: its box presolved, its relaxation solved, and the verdict.
    fn process(&mut self, node: Node, open: &mut Open) -> Result<(), BackendError> {
        let (mut lower, mut upper) = self.node_box(&node);
        if lower.iter().zip(&upper).any(|(l, u)| l > u) {
            return Ok(()); // empty box: infeasible
        }
        if !self.propagate(&mut lower, &mut upper) {
            self.record_cutoff(node.origin);
            return Ok(()); // the rows or the SOS sets prove the box empty
        }
        let at_root = node.depth == 0 && node.retries == 0;
        let (s, in_cones) = self.node_relaxation(&lower, &upper, at_root)?;
        match (s.status, s.x.as_ref()) {
            (Status::Infeasible, _) => self.record_cutoff(node.origin),
            (Status::Optimal, Some(x)) => {
                let bound = self.relaxation_bound(&node, &s);
                if bound >= self.cutoff() {
                    self.record_cutoff(node.origin);
                    self.pruned = self.pruned.min(bound);
                    return Ok(());
                }
                let fractional = self.fractional(x);
                if fractional.is_empty() {
                    self.integral_point(&node, bound, x, &lower, &upper, in_cones, open)?;
                } else {
                    if at_root {
                        self.offer(x)?; // rounding heuristic at the root
                    }
                    let candidates = self.of_highest_priority(&fractional);
                    if let Some(b) = self.strong_branching(bound, &candidates, &lower, &upper)? {
                        // both children of a candidate are proven empty or cut off
                        self.record_cutoff(node.origin);
                        self.pruned = self.pruned.min(b);
                        return Ok(());
                    }
                    self.branch_on_fraction(&node, bound, x, &candidates, open);
                }
            }
            _ => self.unproven_relaxation(&node, &s, &lower, &upper, open)?,
        }
        Ok(())
    }

    /// The node's bound from an optimal relaxation (the lesser of its value
    /// and its verified dual bound, less a safety margin, and never below
    /// the parent's), recorded in the pseudo-costs.
    fn relaxation_bound(&mut self, node: &Node, s: &Solution) -> f64 {
        let bound = self.proven_bound(s).max(node.bound);
        if let Some(o) = node.origin {
            self.pseudo
                .record(o.col, o.dir, o.distance, bound - o.parent_bound);
        }
        bound
    }

    /// The bound an optimal relaxation proves (internal sense): the lesser
    /// of its value and its verified dual bound, less a safety margin.
    fn proven_bound(&self, s: &Solution) -> f64 {
        let value = self.sign * s.objective.unwrap_or(f64::NAN);
        let dual = s.bound.map_or(value, |b| self.sign * b);
        let bound = value.min(dual);
        bound - 1e-9 * (1.0 + bound.abs())
    }

    /// The integer columns whose relaxed values are fractional.
    fn fractional(&self, x: &[f64]) -> Vec<(usize, f64)> {
        (0..x.len())
            .filter(|&j| self.form.integer[j])
            .map(|j| (j, x[j]))
            .filter(|&(_, v)| (v - v.round()).abs() > self.bnb.integrality_tolerance)
            .collect()
    }

    /// The candidates of the highest branching priority
    /// ([`Search::priority`]) among `fractional`.
    fn of_highest_priority(&self, fractional: &[(usize, f64)]) -> Vec<(usize, f64)> {
        if self.form.branch_priority.is_empty() && self.inferred_priority.is_empty() {
            return fractional.to_vec();
        }
        let highest = fractional
            .iter()
            .map(|&(j, _)| self.priority(j))
            .max()
            .unwrap_or(0);
        fractional
            .iter()
            .copied()
            .filter(|&(j, _)| self.priority(j) == highest)
            .collect()
    }

    /// An integral relaxation point: split a violated SOS set, else offer it
    /// as an incumbent; a point the form refutes proves nothing, so the box
    /// is split (or, with every integer fixed, left unresolved). A point of
    /// an outer approximation outside the cones (`in_cones` false) goes to
    /// its conic subproblem ([`Search::outside_the_cones`]).
    #[allow(clippy::too_many_arguments)]
    fn integral_point(
        &mut self,
        node: &Node,
        bound: f64,
        x: &[f64],
        lower: &[f64],
        upper: &[f64],
        in_cones: bool,
        open: &mut Open,
    ) -> Result<(), BackendError> {
        if let Some((set, split)) = self.violated_sos(x) {
            let (first, second) = self.branch_on_sos(node, bound, set, split, Some(x));
            open.heap.push(Queued(second));
            open.dive = Some(first);
            return Ok(());
        }
        if !in_cones {
            return self.outside_the_cones(node, bound, x, lower, upper, open);
        }
        if !self.offer(x)? {
            self.split_widest(node, bound, lower, upper, &mut open.heap);
        }
        Ok(())
    }

    /// Branches on the fractional column the pseudo-costs choose, diving
    /// into the nearer side.
    fn branch_on_fraction(
        &mut self,
        node: &Node,
        bound: f64,
        x: &[f64],
        fractional: &[(usize, f64)],
        open: &mut Open,
    ) {
        let col = self.pseudo.choose(fractional);
        let v = x[col];
        let (fl, ce) = (v.floor(), v.ceil());
        let origin = |dir, distance| {
            Some(Origin {
                col,
                dir,
                distance,
                parent_bound: bound,
            })
        };
        let down = self.child(
            node,
            bound,
            col,
            f64::NEG_INFINITY,
            fl,
            origin(DOWN, v - fl),
        );
        let up = self.child(node, bound, col, ce, f64::INFINITY, origin(UP, ce - v));
        let (first, second) = if v - fl < 0.5 { (down, up) } else { (up, down) };
        open.heap.push(Queued(second));
        open.dive = Some(first);
    }

    /// A relaxation without proof: its dual point may still give a
    /// verified bound (the backend reports one only when it holds); a
    /// single point is decided by evaluation, any other box is split.
    fn unproven_relaxation(
        &mut self,
        node: &Node,
        s: &Solution,
        lower: &[f64],
        upper: &[f64],
        open: &mut Open,
    ) -> Result<(), BackendError> {
        let verified = s.bound.map(|b| self.sign * b).filter(|b| !b.is_nan());
        let bound = verified.map_or(node.bound, |b| b.max(node.bound));
        if bound >= self.cutoff() {
            self.pruned = self.pruned.min(bound);
            return Ok(());
        }
        if lower.iter().zip(upper).all(|(l, u)| l == u) {
            if self.point_is_feasible(lower) {
                self.offer(lower)?;
            }
            return Ok(());
        }
        self.split_widest(node, bound, lower, upper, &mut open.heap);
        Ok(())
    }

    fn finish(mut self, stop: Stop, open_bound: f64, open: usize) -> Solution {
        let best_value = self.incumbent.as_ref().map(|(v, _)| *v);
        let mut bound = open_bound.min(self.unresolved).min(self.pruned);
        if let Some(v) = best_value {
            bound = bound.min(v);
        }
        self.report(open, bound, true);
        let status = match stop {
            Stop::Time => Status::TimeLimit,
            Stop::Nodes => Status::NodeLimit,
            Stop::Solutions => Status::SolutionLimit,
            Stop::Done if self.unresolved < self.cutoff() => Status::NumericalError,
            Stop::Done if best_value.is_some() => Status::Optimal,
            Stop::Done if self.options.cutoff.is_some() => {
                bound = bound.max(self.user_cutoff());
                Status::Cutoff
            }
            Stop::Done => Status::Infeasible,
        };
        let sign = self.sign;
        let to_user = |v: f64| sign * v;
        let seconds = self.elapsed();
        Solution {
            status,
            objective: best_value.map(to_user),
            bound: bound.is_finite().then(|| to_user(bound)),
            x: self.incumbent.map(|(_, x)| x),
            nodes: self.nodes,
            iterations: self.iterations,
            work: self.work,
            seconds,
        }
    }
}
