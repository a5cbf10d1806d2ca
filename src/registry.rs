//! The ordered list of backends that `auto` chooses from.

use mixcone_api::{Backend, Capabilities, StandardForm};

use crate::SolveError;

/// A backend of a [`Registry`], with the forms it is preferred for.
struct Entry {
    backend: Box<dyn Backend>,
    /// Taken only for the forms this holds for, with what it says.
    only_for: Option<Condition>,
}

/// A property of a form that a registry entry is kept for.
#[derive(Clone, Copy)]
struct Condition {
    holds: fn(&StandardForm) -> bool,
    says: &'static str,
}

/// An ordered list of backends; the first one that can take a model solves it.
///
/// An entry may be kept for the forms of one kind
/// ([`Registry::register_for_feasibility`]); the others pass it by.
///
/// ```
/// use mixcone::Registry;
/// let registry = Registry::default();
/// assert_eq!(registry.names()[..2], ["clarabel", "highs"]);
/// assert!(registry
///     .entries()
///     .contains(&("bnb", Some("feasibility problems: a zero objective"))));
/// ```
pub struct Registry {
    backends: Vec<Entry>,
}

const FEASIBILITY: Condition = Condition {
    holds: StandardForm::is_feasibility,
    says: "feasibility problems: a zero objective",
};

impl Default for Registry {
    /// The default registry, in this order: Clarabel for LP and SOCP, HiGHS for
    /// MILP, branch-and-bound over Clarabel for MISOCP feasibility problems,
    /// on a machine of two cores or more the race of branch-and-bound and
    /// the single tree for the other MISOCP, then single-tree outer
    /// approximation (one tree over warm HiGHS linear programs, Clarabel
    /// subproblems), outer approximation over MILP masters and
    /// branch-and-bound; each as far as its Cargo features are on.
    ///
    /// The race has the least shifted geometric mean on the CBLIB benchmark
    /// set (`docs/results/cblib.md`), whose instances all have objectives,
    /// and on the synthetic instances of its families at larger sizes
    /// (`docs/results/families.md`), where each of the two racers alone is
    /// several times slower than the other on some family: it runs both on
    /// two threads and returns the proof of least work, so its answer is
    /// the same on every run. On one core the single tree, the faster of
    /// the two on the CBLIB set, comes first instead. A feasibility problem has no
    /// objective gains to prune by: its nodes fall only to proofs of
    /// infeasibility, which the conic relaxation gives as soon as the node
    /// is empty and the linear outer approximation only once its cuts close
    /// around it. On the gripper's IK read from CBF (ten targets each)
    /// branch-and-bound takes medians of 0.12 s and 1.5 s at N = 4 and 8
    /// against the single tree's 0.52 s and 5.1 s
    /// (`docs/results/ik-end-to-end.md`).
    fn default() -> Self {
        let mut registry = Registry::empty();
        #[cfg(feature = "clarabel")]
        registry.register(crate::backends::clarabel());
        #[cfg(feature = "highs")]
        registry.register(crate::backends::highs());
        #[cfg(feature = "clarabel")]
        registry.register_for_feasibility(crate::backends::branch_and_bound());
        #[cfg(all(feature = "highs", feature = "clarabel"))]
        {
            if two_cores() {
                registry.register(crate::backends::race());
            }
            registry
                .register(crate::backends::single_tree_outer_approximation())
                .register(crate::backends::outer_approximation());
        }
        #[cfg(feature = "clarabel")]
        registry.register(crate::backends::branch_and_bound());
        registry
    }
}

/// Whether the machine has two cores or more for the race's two threads.
#[cfg(all(feature = "highs", feature = "clarabel"))]
fn two_cores() -> bool {
    std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2)
}

impl Registry {
    /// An empty registry.
    pub fn empty() -> Self {
        Registry {
            backends: Vec::new(),
        }
    }

    /// Adds a backend at the end (lowest priority).
    pub fn register(&mut self, backend: Box<dyn Backend>) -> &mut Self {
        self.backends.push(Entry {
            backend,
            only_for: None,
        });
        self
    }

    /// Adds a backend at the end that is taken only for feasibility
    /// problems (a zero objective); other forms pass it by.
    pub fn register_for_feasibility(&mut self, backend: Box<dyn Backend>) -> &mut Self {
        self.backends.push(Entry {
            backend,
            only_for: Some(FEASIBILITY),
        });
        self
    }

    /// Names of the registered backends in priority order.
    pub fn names(&self) -> Vec<&str> {
        self.backends.iter().map(|e| e.backend.name()).collect()
    }

    /// Each backend's name in priority order, with the kind of form it is
    /// kept for (`None`: any it can take).
    pub fn entries(&self) -> Vec<(&str, Option<&'static str>)> {
        self.backends
            .iter()
            .map(|e| (e.backend.name(), e.only_for.map(|c| c.says)))
            .collect()
    }

    /// The first backend that can take `form` (and is kept for its kind),
    /// or the first capability none has.
    pub fn choose(&self, form: &StandardForm) -> Result<&dyn Backend, SolveError> {
        let mut refusals = Vec::new();
        let mut first = None;
        let kept_for = |e: &Entry| e.only_for.is_none_or(|c| (c.holds)(form));
        for e in self.backends.iter().filter(|e| kept_for(e)) {
            match e.backend.capabilities().missing_for(form) {
                None => return Ok(e.backend.as_ref()),
                Some(cap) => {
                    first = first.or(Some(cap));
                    refusals.push(format!("{} lacks {cap}", e.backend.name()));
                }
            }
        }
        Err(SolveError::NoBackend {
            needs: Capabilities::required_by(form).describe(),
            refusals: if refusals.is_empty() {
                "no backend is registered".to_string()
            } else {
                refusals.join("; ")
            },
            capability: first.unwrap_or("any backend"),
        })
    }
}
