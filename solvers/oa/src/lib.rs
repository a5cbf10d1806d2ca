//! Outer approximation for mixed-integer second-order-cone programs, in the
//! manner of Pajarito: a MILP master holds the linear rows and tangent cuts of
//! every cone; each master solution's integers are fixed in a conic subproblem
//! whose optimum is a feasible point and whose cone values give new tangent
//! cuts; the master's dual bound is a lower bound throughout.
//!
//! Every iteration also adds the cuts that separate the master point from the
//! cones it violates, so the master point is cut off unless it is feasible.
//! A subproblem without proof adds only those cuts; the search stops with a
//! proof only when the gap closes.
//!
//! Every master is asked only for points better than the incumbent (the
//! incumbent less the gap is its cutoff), so a master with no such point
//! proves the incumbent optimal. While the search improves the incumbent, a
//! master stops at its first improving solution (early termination, as in
//! Bonmin's OA); after an iteration that improved nothing the next master is
//! solved to the gap, so the bound moves. A master stopped early still
//! reports a valid dual bound. [`OuterApproximation::early_masters`] turns
//! early termination off.
//!
//! Forms with special ordered sets need a master that branches on them
//! ([`OuterApproximation::with_sos_master`]); each subproblem then fixes the
//! members outside the master point's SOS pattern to zero, as it fixes the
//! integers.
//!
//! ```
//! use mixcone_api::{Backend, ConeBlock, ConeKind, ConeRows, CscMatrix, Sense, SolveOptions, StandardForm, Status};
//! use mixcone_oa::OuterApproximation;
//! use mixcone_clarabel::ClarabelBackend;
//! use mixcone_highs::HighsBackend;
//!
//! // maximise x + y over integers with x^2 + y^2 <= 2.5^2 -> 3
//! let form = StandardForm {
//!     sense: Sense::Maximize,
//!     objective: vec![1.0, 1.0],
//!     col_lower: vec![-5.0, -5.0],
//!     col_upper: vec![5.0, 5.0],
//!     integer: vec![true, true],
//!     cones: ConeRows {
//!         matrix: CscMatrix::from_triplets(3, 2, &[(1, 0, 1.0), (2, 1, 1.0)]).unwrap(),
//!         offset: vec![2.5, 0.0, 0.0],
//!         blocks: vec![ConeBlock { kind: ConeKind::SecondOrder, dim: 3 }],
//!     },
//!     ..Default::default()
//! };
//! let oa = OuterApproximation::new(Box::new(HighsBackend::default()), Box::new(ClarabelBackend::default()));
//! let sol = oa.solve(&form, &SolveOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 3.0).abs() < 1e-6);
//! ```

#![warn(missing_docs)]

mod cones;
mod feasibility;
mod outer;

pub use outer::TangentCuts;

use std::time::Instant;

use mixcone_api::{
    progress_line, Backend, BackendError, BoundPropagator, BoundSession, Capabilities, Solution,
    SolveOptions, StandardForm, Status,
};

use cones::{linear_part, Cut, Soc};

/// Outer approximation over a MILP master and a continuous conic backend.
pub struct OuterApproximation {
    master: Box<dyn Backend>,
    /// The master for forms with special ordered sets, when `master` does
    /// not branch on them (HiGHS does not).
    sos_master: Option<Box<dyn Backend>>,
    conic: Box<dyn Backend>,
    /// Iteration limit (default 500).
    pub max_iterations: usize,
    /// Cone violation, relative to the size of the point, below which a point counts as feasible (default 1e-6).
    pub feasibility_tolerance: f64,
    /// Stop each master at its first point better than the incumbent
    /// (default true); when false every master is solved to the gap.
    pub early_masters: bool,
}

impl OuterApproximation {
    /// `master` solves the MILP masters (HiGHS), `conic` the subproblems (Clarabel).
    pub fn new(master: Box<dyn Backend>, conic: Box<dyn Backend>) -> Self {
        OuterApproximation {
            master,
            sos_master: None,
            conic,
            max_iterations: 500,
            feasibility_tolerance: 1e-6,
            early_masters: true,
        }
    }

    /// Solves the masters of forms with special ordered sets with `master`
    /// (a backend that branches on them natively, such as branch-and-bound
    /// over an LP backend). The subproblems fix the members outside the
    /// master point's SOS pattern to zero, as they fix its integers.
    pub fn with_sos_master(mut self, master: Box<dyn Backend>) -> Self {
        self.sos_master = Some(master);
        self
    }

    /// The master backend for `form`.
    fn master_for(&self, form: &StandardForm) -> &dyn Backend {
        match &self.sos_master {
            Some(m) if form.has_sos() && !self.master.capabilities().sos => m.as_ref(),
            _ => self.master.as_ref(),
        }
    }
}

impl Backend for OuterApproximation {
    fn name(&self) -> &str {
        "oa"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            integer: true,
            soc: true,
            rsoc: true,
            sos: self.master.capabilities().sos || self.sos_master.is_some(),
        }
    }

    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError> {
        form.validate()?;
        self.ensure_supports(form)?;
        Run::new(self, form, options)?.go()
    }
}

struct Run<'a> {
    oa: &'a OuterApproximation,
    form: &'a StandardForm,
    options: &'a SolveOptions,
    cones: Vec<Soc>,
    cuts: Vec<Cut>,
    /// The conic backend's session on the continuous relaxation: the
    /// relaxation itself and every subproblem with the integers fixed.
    conic: Box<dyn BoundSession + 'a>,
    /// Bound propagation over the form's rows, applied to each subproblem's box.
    propagator: BoundPropagator,
    /// The session on the feasibility subproblem, built at its first use.
    feasibility: Option<Box<dyn BoundSession + 'a>>,
    sign: f64,
    start: Instant,
    incumbent: Option<(f64, Vec<f64>)>,
    bound: f64,
    iterations: u64,
    /// The masters' and subproblems' work ([`Solution::work`]).
    work: u64,
    nodes: u64,
    last_report: f64,
    /// Improving incumbents found (starts not counted).
    improvements: u64,
}

impl<'a> Run<'a> {
    fn new(
        oa: &'a OuterApproximation,
        form: &'a StandardForm,
        options: &'a SolveOptions,
    ) -> Result<Self, BackendError> {
        let (cones, mut cuts) = Soc::all(form);
        for c in &cones {
            cuts.extend(c.initial());
        }
        let mut relaxed = form.clone();
        relaxed.integer.iter_mut().for_each(|b| *b = false);
        relaxed.sos.clear();
        let conic = oa.conic.session(&relaxed)?;
        Ok(Run {
            oa,
            form,
            options,
            cones,
            cuts,
            conic,
            propagator: BoundPropagator::new(form, 1e-6),
            feasibility: None,
            sign: form.sense.sign(),
            start: Instant::now(),
            incumbent: None,
            bound: f64::NEG_INFINITY,
            iterations: 0,
            work: 0,
            nodes: 0,
            last_report: 0.0,
            improvements: 0,
        })
    }

    fn remaining(&self) -> SolveOptions {
        self.options
            .for_inner_solve(self.start.elapsed().as_secs_f64())
    }

    /// The master: the form's rows and the cuts, no cones.
    fn master_form(&self) -> StandardForm {
        linear_part(self.form, &self.cones, &self.cuts)
    }

    /// One progress line per iteration on stderr (at most one a second).
    fn report(&mut self, last: bool) {
        let now = self.start.elapsed().as_secs_f64();
        if !self.options.progress || (!last && now - self.last_report < 1.0) {
            return;
        }
        self.last_report = now;
        let sign = self.sign;
        let incumbent = self.incumbent.as_ref().map(|(v, _)| sign * v);
        let bound = self.bound.is_finite().then_some(sign * self.bound);
        let counters = [
            ("iterations", self.iterations),
            ("cuts", self.cuts.len() as u64),
            ("master nodes", self.nodes),
        ];
        eprintln!("{}", progress_line("oa", &counters, incumbent, bound, now));
    }

    /// A point of the original columns with the master's lifted columns after it.
    fn master_point(&self, x: &[f64]) -> Vec<f64> {
        let mut full = x.to_vec();
        for c in &self.cones {
            full.extend(c.lifted_values(x));
        }
        full
    }

    fn gap_closed(&self) -> bool {
        match &self.incumbent {
            // the first test is the second without the rounding of v - (v - tol)
            Some((v, _)) => {
                self.bound >= self.master_cutoff() || v - self.bound <= self.tolerance(*v)
            }
            None => false,
        }
    }

    /// The gap allowed at an incumbent of value `v`.
    fn tolerance(&self, v: f64) -> f64 {
        self.options.abs_gap.max(self.options.rel_gap * v.abs())
    }

    /// The user's cutoff in the internal, minimised sense.
    fn user_cutoff(&self) -> f64 {
        self.options.cutoff.map_or(f64::INFINITY, |c| self.sign * c)
    }

    /// What a master point must beat (internal sense): the incumbent less
    /// the gap, or the user's cutoff.
    fn master_cutoff(&self) -> f64 {
        let by_incumbent = self
            .incumbent
            .as_ref()
            .map_or(f64::INFINITY, |(v, _)| v - self.tolerance(*v));
        by_incumbent.min(self.user_cutoff())
    }

    fn feasible(&self, x: &[f64]) -> bool {
        self.form
            .is_feasible_within(x, self.oa.feasibility_tolerance)
    }

    fn offer(&mut self, x: Vec<f64>) {
        if self.feasible(&x) {
            let v = self.sign * self.form.objective_value(&x);
            if v < self.user_cutoff() && self.incumbent.as_ref().is_none_or(|(w, _)| v < *w) {
                self.incumbent = Some((v, x));
                self.improvements += 1;
            }
        }
    }

    /// Cuts that exclude an integer assignment whose conic subproblem (the
    /// box `[lower, upper]`) is infeasible: tangents at the optimum of the
    /// feasibility subproblem ([`feasibility`]) on every cone it leaves
    /// tight or violated. Without an optimum it adds nothing.
    fn feasibility_cuts(&mut self, lower: &[f64], upper: &[f64]) -> Result<(), BackendError> {
        let options = self.remaining();
        let session = match &mut self.feasibility {
            Some(s) => s,
            None => self.feasibility.insert(
                self.oa
                    .conic
                    .session(&feasibility::feasibility_form(self.form))?,
            ),
        };
        let (mut lo, mut up) = (lower.to_vec(), upper.to_vec());
        lo.push(0.0);
        up.push(f64::INFINITY);
        let s = session.solve_within(&lo, &up, &options)?;
        self.work = self.work.saturating_add(s.work);
        if let (Status::Optimal, Some(mut y)) = (s.status, s.x) {
            y.truncate(self.form.num_cols());
            let tol = self.oa.feasibility_tolerance * y.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let cuts: Vec<Cut> = self
                .cones
                .iter()
                .filter(|c| c.slack(&y) <= tol)
                .flat_map(|c| c.cuts_at(&y, None))
                .collect();
            self.cuts.extend(cuts);
        }
        Ok(())
    }

    /// Tangent cuts at the optimum of the continuous relaxation, where the
    /// master's first points will be: Pajarito's first step. A relaxation
    /// without proof only loses these cuts; infeasibility of the relaxation
    /// is a proof for the whole problem.
    fn relaxation_cuts(&mut self) -> Result<Option<Status>, BackendError> {
        let options = self.remaining();
        let s = self
            .conic
            .solve_within(&self.form.col_lower, &self.form.col_upper, &options)?;
        self.work = self.work.saturating_add(s.work);
        match (s.status, s.x) {
            (Status::Optimal, Some(x)) => {
                self.bound = self
                    .bound
                    .max(self.sign * s.objective.unwrap_or(f64::NEG_INFINITY));
                let cuts: Vec<Cut> = self
                    .cones
                    .iter()
                    .flat_map(|c| c.cuts_at(&x, None))
                    .collect();
                self.cuts.extend(cuts);
                Ok(None)
            }
            (Status::Infeasible, _) => Ok(Some(Status::Infeasible)),
            _ => Ok(None),
        }
    }

    /// Outer approximation (Duran and Grossmann; Pajarito's loop): tangent
    /// cuts at the continuous relaxation, then masters and conic
    /// subproblems until the gap closes or a limit stops it.
    fn go(mut self) -> Result<Solution, BackendError> {
        self.offer_start();
        self.improvements = 0;
        let status = match self.relaxation_cuts()? {
            Some(status) => status,
            None => self.iterate()?,
        };
        Ok(self.finish(status))
    }

    /// The user's start, its integers rounded, as a first incumbent.
    fn offer_start(&mut self) {
        if let Some(x) = self.options.start.clone() {
            if x.len() == self.form.num_cols() {
                let mut x = x;
                self.form.round_integers(&mut x);
                self.offer(x);
            }
        }
    }

    /// The time and solution limits.
    fn limit_reached(&self) -> Option<Status> {
        if self
            .options
            .time_limit
            .is_some_and(|t| self.start.elapsed().as_secs_f64() >= t)
        {
            return Some(Status::TimeLimit);
        }
        if self
            .options
            .solution_limit
            .is_some_and(|n| self.improvements >= n.max(1))
        {
            return Some(Status::SolutionLimit);
        }
        None
    }

    /// Master, conic subproblem and separation, until a status ends it.
    fn iterate(&mut self) -> Result<Status, BackendError> {
        // whether the next master may stop at its first improving point
        // (a form without cones learns no cuts: its first master is the
        // problem itself, solved to the gap at once)
        let mut early = !self.cones.is_empty();
        for _ in 0..self.oa.max_iterations {
            self.report(false);
            if let Some(status) = self.limit_reached() {
                return Ok(status);
            }
            let improvements_before = self.improvements;
            let cutoff = self.master_cutoff();
            let full = match self.solve_master(cutoff, early)? {
                Master::Point(full) => full,
                Master::Ended(status) => return Ok(status),
            };
            if self.gap_closed() {
                return Ok(Status::Optimal);
            }
            let x = full[..self.form.num_cols()].to_vec();
            let point = self.offer_master_point(&x);
            if self.gap_closed() {
                return Ok(Status::Optimal);
            }
            let before = self.cuts.len();
            self.solve_subproblem(&point)?;
            let separated = self.separate_at(&full, &x);
            // an early master pays only while its points improve the incumbent
            early = self.improvements > improvements_before;
            if self.gap_closed() {
                return Ok(Status::Optimal);
            }
            if !separated && self.cuts.len() == before && self.improvements == improvements_before {
                // nothing new (no cut, no better incumbent to cut off by):
                // the master would repeat itself
                return Ok(Status::NumericalError);
            }
        }
        Ok(Status::NodeLimit)
    }

    /// The master MILP over the cuts so far, started from the incumbent
    /// (which lies on every cone, so on every tangent cut) and cut off at
    /// `cutoff`; its point, or the status that ends the loop. Its bound
    /// raises the search's.
    fn solve_master(&mut self, cutoff: f64, early: bool) -> Result<Master, BackendError> {
        let mut master_options = self.remaining();
        master_options.solution_limit = None;
        master_options.start = self.incumbent.as_ref().map(|(_, x)| self.master_point(x));
        master_options.cutoff = cutoff.is_finite().then_some(self.sign * cutoff);
        if self.oa.early_masters && early {
            master_options.solution_limit = Some(1);
        }
        let master_form = self.master_form();
        let master = self
            .oa
            .master_for(&master_form)
            .solve(&master_form, &master_options)?;
        self.iterations += 1;
        self.nodes += master.nodes;
        self.work = self.work.saturating_add(master.work);
        let master_bound = match master.status {
            Status::Optimal => master.bound.or(master.objective),
            Status::SolutionLimit if master.x.is_some() => master.bound,
            Status::Infeasible | Status::Cutoff => {
                // The master relaxes the problem: no point beats the cutoff.
                if cutoff.is_finite() {
                    self.bound = self.bound.max(cutoff);
                }
                return Ok(Master::Ended(if self.incumbent.is_some() {
                    Status::Optimal
                } else if self.options.cutoff.is_some() {
                    Status::Cutoff
                } else {
                    Status::Infeasible
                }));
            }
            Status::TimeLimit => return Ok(Master::Ended(Status::TimeLimit)),
            _ => return Ok(Master::Ended(Status::NumericalError)),
        };
        let Some(full) = master.x else {
            return Ok(Master::Ended(Status::NumericalError));
        };
        // a bound of the master holds for the points that beat its cutoff
        let b = master_bound.map_or(f64::NEG_INFINITY, |b| (self.sign * b).min(cutoff));
        self.bound = self.bound.max(b);
        Ok(Master::Point(full))
    }

    /// The master point with its integers rounded, offered as an incumbent
    /// (it is one when it satisfies the cones).
    fn offer_master_point(&mut self, x: &[f64]) -> Vec<f64> {
        let mut point = x.to_vec();
        self.form.round_integers(&mut point);
        if self.feasible(&point) {
            self.offer(point.clone());
        }
        point
    }

    /// The conic subproblem with the integers (and SOS patterns) of
    /// `point` fixed: tangent cuts at its optimum and the optimum as an
    /// incumbent, or feasibility cuts when it is infeasible.
    fn solve_subproblem(&mut self, point: &[f64]) -> Result<(), BackendError> {
        let (mut lower, mut upper) = (self.form.col_lower.clone(), self.form.col_upper.clone());
        let pinned = self
            .form
            .pin_discrete_choices(point, &mut lower, &mut upper);
        // rows that force continuous columns to a point (the weights
        // the fixed binaries exclude) would leave the subproblem no interior
        let refuted = !pinned || !self.propagator.tighten(&mut lower, &mut upper);
        let options = self.remaining();
        let s = if refuted {
            Solution::with_status(Status::Infeasible)
        } else {
            self.conic.solve_within(&lower, &upper, &options)?
        };
        self.work = self.work.saturating_add(s.work);
        if let (Status::Optimal, Some(y)) = (s.status, s.x) {
            let mut y = y;
            self.form.round_integers(&mut y);
            let cuts: Vec<Cut> = self
                .cones
                .iter()
                .flat_map(|c| c.cuts_at(&y, None))
                .collect();
            self.cuts.extend(cuts);
            self.offer(y);
        } else if s.status == Status::Infeasible && !refuted {
            // the certificate's rows refute this assignment in every later
            // master (a box the rows refute has no certificate, and no
            // feasibility subproblem either)
            let certified: Vec<Cut> = self
                .conic
                .certificate_cuts()
                .iter()
                .filter_map(Cut::from_upper_row)
                .collect();
            self.cuts.extend(certified);
            self.feasibility_cuts(&lower, &upper)?;
        }
        Ok(())
    }

    /// Tangent cuts at the master point on every cone it violates; whether
    /// there was one.
    fn separate_at(&mut self, full: &[f64], x: &[f64]) -> bool {
        let tol = self.oa.feasibility_tolerance * x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let cuts: Vec<Cut> = self
            .cones
            .iter()
            .filter(|c| c.slack(x) < -tol)
            .flat_map(|c| c.cuts_at(full, Some(tol)))
            .collect();
        let separated = !cuts.is_empty();
        self.cuts.extend(cuts);
        separated
    }

    /// The solution at `status`, with the incumbent and the bound.
    fn finish(mut self, status: Status) -> Solution {
        self.report(true);
        let sign = self.sign;
        let objective = self.incumbent.as_ref().map(|(v, _)| sign * v);
        let bound = match (&self.incumbent, status) {
            (Some((v, _)), Status::Optimal) => self.bound.min(*v),
            _ => self.bound,
        };
        Solution {
            status,
            objective,
            bound: bound.is_finite().then_some(sign * bound),
            x: self.incumbent.map(|(_, x)| x),
            nodes: self.nodes,
            iterations: self.iterations,
            work: self.work,
            seconds: self.start.elapsed().as_secs_f64(),
        }
    }
}

/// What a master gave: a point to go on from, or the loop's status.
enum Master {
    Point(Vec<f64>),
    Ended(Status),
}
