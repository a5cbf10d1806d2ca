//! Racing: several backends solve the same form at once, one thread each,
//! and the proof that took the least work wins.
//!
//! Work is the racers' own estimate of their effort ([`Solution::work`],
//! [`crate::work`]: iterations weighted by the sizes of the systems they
//! solved), never seconds, so the answer does not depend on the machine's
//! timing: a racer is stopped (through [`SolveOptions::pace`]) only once
//! another has proven its answer in no more work than the stopped one has
//! already done, and of the proofs that
//! finish, the one with the least work wins, ties to the racer listed
//! first. The racer whose proof takes the least work is never stopped, so
//! every run returns its answer. When no racer proves anything, the answer
//! is the best incumbent any racer found with the best bound any proved.
//! Progress lines, when asked for, come from the first racer.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::backend::{Backend, BackendError, Capabilities, Pace, SolveOptions};
use crate::form::{Sense, StandardForm};
use crate::solution::Solution;

/// One racer: how to make its backend.
#[derive(Clone, Copy, Debug)]
pub struct Racer {
    /// Makes the racer's backend, inside the racer's own thread (backends
    /// need not be `Send`). Its solutions report their work
    /// ([`Solution::work`]) and it asks [`SolveOptions::pace`] with the
    /// work done so far.
    pub make: fn() -> Box<dyn Backend>,
}

/// A backend that races others (see the module documentation).
///
/// ```
/// use mixcone_api::{Backend, Race, Racer};
/// // a race needs at least one racer; here none can take anything
/// let race = Race::new("race", Vec::new());
/// assert_eq!(race.name(), "race");
/// assert!(!race.capabilities().integer);
/// ```
pub struct Race {
    name: String,
    racers: Vec<Racer>,
    capabilities: Capabilities,
}

impl Race {
    /// A race of `racers`, in order of preference on ties. It takes what
    /// every racer takes.
    pub fn new(name: impl Into<String>, racers: Vec<Racer>) -> Race {
        let capabilities = racers
            .iter()
            .map(|r| (r.make)().capabilities())
            .reduce(|a, b| Capabilities {
                integer: a.integer && b.integer,
                soc: a.soc && b.soc,
                rsoc: a.rsoc && b.rsoc,
                sos: a.sos && b.sos,
            })
            .unwrap_or_default();
        Race {
            name: name.into(),
            racers,
            capabilities,
        }
    }
}

impl Backend for Race {
    fn name(&self) -> &str {
        &self.name
    }

    fn capabilities(&self) -> Capabilities {
        self.capabilities
    }

    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError> {
        self.ensure_supports(form)?;
        if self.racers.is_empty() {
            return Err(BackendError::Solver {
                backend: self.name.clone(),
                message: "a race needs at least one racer".into(),
            });
        }
        let clock = Instant::now();
        // the least work of a proof so far
        let least = Arc::new(AtomicU64::new(u64::MAX));
        let finished: Vec<Finish> = std::thread::scope(|scope| {
            let runs: Vec<_> = self
                .racers
                .iter()
                .enumerate()
                .map(|(i, racer)| {
                    let paced = racer_options(options, i, &least);
                    let least = Arc::clone(&least);
                    scope.spawn(move || {
                        let result = (racer.make)().solve(form, &paced);
                        if let Ok(s) = &result {
                            if s.status.is_definitive() {
                                least.fetch_min(s.work, Ordering::SeqCst);
                            }
                        }
                        Finish { result }
                    })
                })
                .collect();
            runs.into_iter()
                .map(|run| {
                    run.join().unwrap_or_else(|_| Finish {
                        result: Err(BackendError::Solver {
                            backend: self.name.clone(),
                            message: "a racer panicked".into(),
                        }),
                    })
                })
                .collect()
        });
        let mut answer = winner(finished, form.sense)?;
        answer.seconds = clock.elapsed().as_secs_f64();
        Ok(answer)
    }
}

/// A racer's result.
struct Finish {
    result: Result<Solution, BackendError>,
}

/// Racer `i`'s options: the race's own, with progress from the first racer
/// only and a pace that stops it once a proof took no more work than it has
/// done (and whenever the race's own pace says so).
fn racer_options(options: &SolveOptions, i: usize, least: &Arc<AtomicU64>) -> SolveOptions {
    let mut paced = options.clone();
    paced.progress = options.progress && i == 0;
    let outer = options.pace.clone();
    let least = Arc::clone(least);
    paced.pace = Some(Pace(Arc::new(move |work: u64| {
        // having done `work`, this racer's proof would take more: it cannot
        // beat a proof of at most that
        work < least.load(Ordering::SeqCst) && outer.as_ref().is_none_or(|p| p.go_on(work))
    })));
    paced
}

/// The proof with the least work (ties to the first racer); with no proof,
/// the best incumbent with the best bound; with no result at all, the first
/// error.
fn winner(finished: Vec<Finish>, sense: Sense) -> Result<Solution, BackendError> {
    let proof = finished
        .iter()
        .enumerate()
        .filter_map(|(i, f)| match &f.result {
            Ok(s) if s.status.is_definitive() => Some((s.work, i)),
            _ => None,
        })
        .min();
    if let Some((_, i)) = proof {
        return finished
            .into_iter()
            .nth(i)
            .map(|f| f.result)
            .expect("the index is one of the racers'");
    }
    let mut first_error = None;
    let mut best: Option<Solution> = None;
    let mut bound: Option<f64> = None;
    let mut nodes = 0;
    let better = |a: f64, b: f64| match sense {
        Sense::Minimize => a < b,
        Sense::Maximize => a > b,
    };
    for f in finished {
        match f.result {
            Err(e) => {
                first_error.get_or_insert(e);
            }
            Ok(s) => {
                nodes += s.nodes;
                if let Some(b) = s.bound {
                    // each racer's bound is valid, so the tightest one is
                    bound = Some(bound.map_or(b, |c| if better(c, b) { b } else { c }));
                }
                let improves = match (&best, s.objective) {
                    (None, _) => true,
                    (Some(_), None) => false,
                    (Some(c), Some(v)) => c.objective.is_none_or(|w| better(v, w)),
                };
                if improves {
                    best = Some(s);
                }
            }
        }
    }
    match best {
        Some(mut s) => {
            s.bound = bound;
            s.nodes = nodes;
            Ok(s)
        }
        None => Err(first_error.expect("a race has at least one racer")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solution::Status;

    /// A racer that "proves" optimality after `nodes` nodes of `work` each,
    /// asking the pace before every node as the searches do.
    struct Scripted {
        name: &'static str,
        nodes: u64,
        work_per_node: u64,
        objective: f64,
    }

    impl Backend for Scripted {
        fn name(&self) -> &str {
            self.name
        }

        fn capabilities(&self) -> Capabilities {
            Capabilities::default()
        }

        fn solve(
            &self,
            _: &StandardForm,
            options: &SolveOptions,
        ) -> Result<Solution, BackendError> {
            let mut s = Solution::with_status(Status::Optimal);
            for node in 0..self.nodes {
                let work = node * self.work_per_node;
                if options.pace.as_ref().is_some_and(|p| !p.go_on(work)) {
                    s.status = Status::NodeLimit;
                    break;
                }
                // each node takes time: a race by the clock would go to the
                // racer of fewer nodes
                std::thread::sleep(std::time::Duration::from_millis(1));
                s.nodes = node + 1;
                s.work = s.nodes * self.work_per_node;
            }
            s.objective = Some(self.objective);
            Ok(s)
        }
    }

    /// Few expensive nodes against many cheap ones.
    fn few_heavy_nodes() -> Box<dyn Backend> {
        Box::new(Scripted {
            name: "few heavy nodes",
            nodes: 3,
            work_per_node: 100,
            objective: 1.0,
        })
    }

    fn many_light_nodes() -> Box<dyn Backend> {
        Box::new(Scripted {
            name: "many light nodes",
            nodes: 40,
            work_per_node: 1,
            objective: 2.0,
        })
    }

    #[test]
    fn the_proof_of_least_work_wins_not_the_one_of_fewest_nodes() {
        let race = Race::new(
            "race",
            vec![
                Racer {
                    make: few_heavy_nodes,
                },
                Racer {
                    make: many_light_nodes,
                },
            ],
        );
        let form = StandardForm::default();
        for _ in 0..3 {
            let s = race.solve(&form, &SolveOptions::default()).unwrap();
            assert_eq!(s.status, Status::Optimal);
            // 40 nodes of work 1 beat 3 nodes of work 100
            assert_eq!((s.nodes, s.work, s.objective), (40, 40, Some(2.0)));
        }
    }
}
