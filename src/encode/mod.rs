//! The encoding pass: every constraint that no backend takes natively (SOS1,
//! SOS2, grids, piecewise-linear functions, indicators) is rewritten into linear
//! rows and binaries; rows, cones and explicit big-M rows pass through.
//!
//! The encoded model keeps the original variables first, at the same indices
//! and with the same names, and appends its auxiliary variables after them, so
//! lifting a solution back is taking the first `original_vars` values.
//!
//! ```
//! use mixcone::{Constraint, EncodingOptions, Model, VarDef};
//! let mut m = Model::new();
//! let w = m.add_vars(9, VarDef::continuous().bounds(0.0, 1.0)).unwrap();
//! m.add(w.iter().sum::<mixcone::LinExpr>().equals(1.0)).unwrap();
//! m.add(Constraint::sos2(w.clone(), (0..9).map(f64::from).collect::<Vec<_>>())).unwrap();
//! let enc = m.encode(&EncodingOptions::default()).unwrap();
//! assert_eq!(enc.model.stats().binaries, 3); // ceil(log2(8)) for 8 segments
//! assert!(enc.model.lower().is_ok());
//! ```

mod dlog;
mod gray;
mod implied;
mod incremental;
mod indicator;
mod linear;
mod log;
mod members;
mod multiple_choice;
mod sos;
mod triangulation;
mod zigzag;

use std::collections::{BTreeMap, HashSet};

use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use gray::bits_for;

use crate::constraint::{Constraint, GridSos2, PiecewiseLinear};
use crate::error::{constraint_place, ModelError};
use crate::var::VarDef;
use crate::{LinExpr, Model, Var};

use members::MemberBounds;

/// How an SOS set (and the SOS2 sets inside grids and piecewise-linear
/// functions) is turned into binaries, or kept for native branching.
///
/// The formulations follow Huchette and Vielma, "Nonconvex piecewise linear
/// functions: advanced formulations and simple modeling tools" (Operations
/// Research, 2023); each lives in its own file of this module, whose
/// documentation says what it consumes and produces. `n` is the number of
/// members, `d = n - 1` the number of SOS2 segments.
///
/// | encoding | name | binaries (SOS2) | members it takes |
/// |---|---|---|---|
/// | [`Logarithmic`](Self::Logarithmic) | `log` | `ceil(log2 d)` | bounded or convex weights |
/// | [`Linear`](Self::Linear) | `linear` | `d` | bounded or convex weights |
/// | [`ZigZag`](Self::ZigZag) | `zigzag` | `ceil(log2 d)` | convex weights |
/// | [`ZigZagInteger`](Self::ZigZagInteger) | `zigzag-integer` | `ceil(log2 d)` general integers | convex weights |
/// | [`LogarithmicIb`](Self::LogarithmicIb) | `log-ib` | `ceil(log2 d)`; on a grid also one per pair of axes | bounded or convex weights |
/// | [`MultipleChoice`](Self::MultipleChoice) | `mc` | `d` | bounded or convex weights |
/// | [`ConvexCombination`](Self::ConvexCombination) | `cc` | `d` | bounded or convex weights |
/// | [`Incremental`](Self::Incremental) | `incremental` | `d - 1` | convex weights |
/// | [`DisaggregatedLogarithmic`](Self::DisaggregatedLogarithmic) | `dlog` | `ceil(log2 d)` | convex weights |
/// | [`Native`](Self::Native) | `native` | none: the set is branched on | any, bounded or not |
/// | [`Auto`](Self::Auto) | `auto` | as `log`, or `native` where `log` cannot be built | any |
///
/// Convex weights are nonnegative members that a row of the model sums to
/// exactly 1 (the weights of grids and piecewise-linear functions always
/// are); "bounded" members have finite bounds, stated or implied by the rows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SosEncoding {
    /// Logarithmic independent branching (Vielma and Nemhauser 2011): SOS1
    /// with `ceil(log2 n)` binaries (binary codes), SOS2 with
    /// `ceil(log2(n-1))` binaries (Gray codes), two rows per binary.
    Logarithmic,
    /// One binary per member (SOS1, one-hot) or per segment (SOS2).
    Linear,
    /// The binary zig-zag formulation (Huchette and Vielma): logarithmic
    /// in size, with codes whose bits flip in a zig-zag rather than a Gray
    /// order, so branching on a bit splits the segments into interleaved halves.
    ZigZag,
    /// The integer zig-zag formulation: `ceil(log2 d)` general integer
    /// variables, bit `i` in `[0, 2^(k-i)]`, and unit-vector rows.
    ZigZagInteger,
    /// Logarithmic independent branching under its name in Huchette and
    /// Vielma: on SOS sets and one-axis grids the rows of
    /// [`Logarithmic`](Self::Logarithmic) (whose formulation it is); on grids
    /// of two axes or more, also the independent-branching selection of one
    /// simplex of each cell's J1 (in two dimensions union-jack)
    /// triangulation, one binary per pair of axes.
    LogarithmicIb,
    /// Multiple choice: every segment owns a binary and its own copy of
    /// its two members, bounded by the binary.
    MultipleChoice,
    /// Convex combination (Dantzig): one binary per segment, each weight
    /// at most the sum of its segments' binaries. For SOS sets these are
    /// the rows of [`Linear`](Self::Linear).
    ConvexCombination,
    /// Incremental (Markowitz and Manne): fill variables `delta` with
    /// binaries between consecutive ones.
    Incremental,
    /// Disaggregated logarithmic (Vielma, Ahmed and Nemhauser 2010): the
    /// multiple-choice copies, selected by `ceil(log2 d)` binaries.
    DisaggregatedLogarithmic,
    /// No binaries: the set stays an SOS constraint for a backend that
    /// branches on it natively (branch-and-bound, outer approximation).
    /// Needs no bounds on the members.
    Native,
    /// [`Logarithmic`](Self::Logarithmic) where it can be built,
    /// [`Native`](Self::Native) for sets whose members have no finite bounds.
    #[default]
    Auto,
}

impl SosEncoding {
    /// The encodings that produce binaries (all but `native` and `auto`).
    pub const BINARY: [SosEncoding; 9] = [
        SosEncoding::Logarithmic,
        SosEncoding::Linear,
        SosEncoding::ZigZag,
        SosEncoding::ZigZagInteger,
        SosEncoding::LogarithmicIb,
        SosEncoding::MultipleChoice,
        SosEncoding::ConvexCombination,
        SosEncoding::Incremental,
        SosEncoding::DisaggregatedLogarithmic,
    ];

    /// Every encoding, in the order of the table above.
    pub fn all() -> impl Iterator<Item = SosEncoding> {
        SosEncoding::BINARY
            .into_iter()
            .chain([SosEncoding::Native, SosEncoding::Auto])
    }

    /// The name on the command line (`--sos-encoding`).
    ///
    /// ```
    /// use mixcone::SosEncoding;
    /// for e in SosEncoding::all() {
    ///     assert_eq!(SosEncoding::from_name(e.name()), Some(e));
    /// }
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            SosEncoding::Logarithmic => "log",
            SosEncoding::Linear => "linear",
            SosEncoding::ZigZag => "zigzag",
            SosEncoding::ZigZagInteger => "zigzag-integer",
            SosEncoding::LogarithmicIb => "log-ib",
            SosEncoding::MultipleChoice => "mc",
            SosEncoding::ConvexCombination => "cc",
            SosEncoding::Incremental => "incremental",
            SosEncoding::DisaggregatedLogarithmic => "dlog",
            SosEncoding::Native => "native",
            SosEncoding::Auto => "auto",
        }
    }

    /// The encoding of a command-line name.
    pub fn from_name(name: &str) -> Option<SosEncoding> {
        SosEncoding::all().find(|e| e.name() == name)
    }

    /// Whether the encoding needs the members to be convex weights.
    pub fn needs_convex_weights(self) -> bool {
        matches!(
            self,
            SosEncoding::ZigZag
                | SosEncoding::ZigZagInteger
                | SosEncoding::Incremental
                | SosEncoding::DisaggregatedLogarithmic
        )
    }
}

/// Options of the encoding pass: a model-wide default and per-constraint choices.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct EncodingOptions {
    /// The encoding of every SOS set, grid and piecewise-linear function not overridden.
    pub sos: SosEncoding,
    /// Per-constraint choices, by constraint index.
    pub overrides: BTreeMap<usize, SosEncoding>,
    /// Keep SOS sets as SOS constraints (and state grids and piecewise-linear
    /// functions with SOS2 sets) instead of binaries, whatever the choices
    /// above: for formats that take SOS natively (MPS).
    pub keep_sos: bool,
    /// Keep indicators as indicators instead of big-M rows: for formats that
    /// take them (MPS `INDICATORS`).
    pub keep_indicators: bool,
}

impl EncodingOptions {
    /// The encoding chosen for the constraint at `index`.
    pub fn for_constraint(&self, index: usize) -> SosEncoding {
        self.overrides.get(&index).copied().unwrap_or(self.sos)
    }
}

/// Why a model could not be encoded.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EncodeError {
    /// An SOS member that is not a convex weight has an infinite bound, stated and implied by the rows.
    #[error("{place}: SOS member `{var}` needs finite bounds (it is not one of a set of convex weights summing to 1, and the rows imply no finite bound)")]
    UnboundedSosMember {
        /// The SOS constraint.
        place: String,
        /// The member's name.
        var: String,
    },
    /// An encoding that needs convex weights, asked of a set whose members are not.
    #[error("{place}: the `{encoding}` encoding needs convex weights (nonnegative members that a row sums to exactly 1); use `log`, `linear`, `mc`, `cc` or `native` for these members")]
    NeedsConvexWeights {
        /// The SOS constraint.
        place: String,
        /// The encoding's name.
        encoding: &'static str,
    },
    /// An indicator row whose big-M needs a bound that is infinite, stated and implied by the rows.
    #[error("{place}: big-M for the indicator row needs a finite {side} bound on `{var}` (none is stated or implied by the rows)")]
    UnboundedIndicator {
        /// The indicator constraint.
        place: String,
        /// The variable.
        var: String,
        /// `lower` or `upper`.
        side: &'static str,
    },
    /// The model is invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// An encoded model and the map back to the original.
#[derive(Clone, Debug)]
pub struct Encoded {
    /// The encoded model: only rows, cones, explicit big-M rows, bounds and integrality.
    pub model: Model,
    /// Number of original variables (the first ones of `model`).
    pub original_vars: usize,
    /// For every constraint of `model`, the index of the original constraint it comes from.
    pub origin: Vec<usize>,
}

impl Encoded {
    /// Values of the original variables from values of the encoded model's.
    pub fn lift(&self, values: &[f64]) -> Vec<f64> {
        values[..self.original_vars.min(values.len())].to_vec()
    }

    /// The handle in the encoded model of an original variable.
    pub fn var(&self, original: Var) -> Option<Var> {
        (original.index() < self.original_vars)
            .then(|| self.model.var_at(original.index()))
            .flatten()
    }
}

/// The state of one run of the pass.
pub(crate) struct Encoder<'a> {
    pub(crate) out: Model,
    pub(crate) origin: Vec<usize>,
    source: &'a Model,
    convex_sets: HashSet<Vec<usize>>,
    /// Index and label (`name` or `c<index>`) of the constraint being encoded.
    pub(crate) current: (usize, String),
    /// Bounds implied by the rows, computed when first needed.
    implied: Option<Vec<(f64, f64)>>,
    /// The LP relaxation for bounds that propagation cannot find, built when first needed.
    relaxation: Option<Option<implied::LpRelaxation>>,
}

impl<'a> Encoder<'a> {
    /// Adds a constraint of the encoded model that comes from the current original one.
    pub(crate) fn push(&mut self, c: impl Into<Constraint>) -> Result<(), ModelError> {
        self.out.add(c)?;
        self.origin.push(self.current.0);
        Ok(())
    }

    /// Adds the current original constraint itself, under its name.
    fn keep(&mut self, name: Option<String>, c: Constraint) -> Result<(), ModelError> {
        match name {
            Some(n) => self.out.add_named(n, c)?,
            None => self.out.add(c)?,
        };
        self.origin.push(self.current.0);
        Ok(())
    }

    /// Adds an auxiliary variable named after the current constraint when the name is free.
    pub(crate) fn aux(&mut self, def: VarDef, suffix: &str) -> Result<Var, ModelError> {
        let name = format!("{}.{suffix}", self.current.1);
        if self.out.var_by_name(&name).is_none() {
            self.out.add_var(def.named(name))
        } else {
            self.out.add_var(def)
        }
    }

    pub(crate) fn place(&self) -> String {
        constraint_place(self.current.0, self.source.constraint_name(self.current.0))
    }

    /// The bounds of an original variable: as stated; where a stated bound is
    /// infinite, tightened by propagation over the rows; where still infinite,
    /// by minimising and maximising the variable over the LP relaxation of the rows.
    pub(crate) fn bounds(&mut self, index: usize) -> (f64, f64) {
        let d = &self.out.vars[index];
        if d.lower.is_finite() && d.upper.is_finite() {
            return (d.lower, d.upper);
        }
        let source = self.source;
        let implied = self
            .implied
            .get_or_insert_with(|| implied::implied_bounds(source));
        let (lo, up) = implied[index];
        if lo.is_finite() && up.is_finite() {
            return (lo, up);
        }
        let relaxation = self
            .relaxation
            .get_or_insert_with(|| implied::LpRelaxation::new(source));
        let Some(lp) = relaxation else {
            return (lo, up);
        };
        let (l2, u2) = lp.bounds(index);
        let tightened = (lo.max(l2), up.min(u2));
        implied[index] = tightened;
        tightened
    }

    /// How the members of a set are bounded: convex weights, or finite bounds.
    pub(crate) fn member_bounds(&mut self, members: &[Var]) -> Result<MemberBounds, EncodeError> {
        let mut key: Vec<usize> = members.iter().map(|v| v.index()).collect();
        key.sort_unstable();
        let nonnegative = members
            .iter()
            .all(|&v| self.out.vars[v.index()].lower >= 0.0);
        if nonnegative && self.convex_sets.contains(&key) {
            return Ok(MemberBounds::Convex);
        }
        let mut bounds = Vec::with_capacity(members.len());
        for &v in members {
            let (lower, upper) = self.bounds(v.index());
            if !(lower.is_finite() && upper.is_finite()) {
                return Err(EncodeError::UnboundedSosMember {
                    place: self.place(),
                    var: self.out.var_name(v).to_string(),
                });
            }
            bounds.push((lower, upper));
        }
        Ok(MemberBounds::Bounded(bounds))
    }
}

impl Model {
    /// Runs the encoding pass (see the module documentation of [`Encoded`]).
    pub fn encode(&self, options: &EncodingOptions) -> Result<Encoded, EncodeError> {
        let mut out = Model::new();
        for def in &self.vars {
            out.add_var(def.clone())?;
        }
        let mut enc = Encoder {
            out,
            origin: Vec::with_capacity(self.constraints.len()),
            source: self,
            convex_sets: convex_sets(self),
            current: (0, String::new()),
            implied: None,
            relaxation: None,
        };
        let id = enc.out.id;
        for (index, c) in self.constraints.iter().enumerate() {
            let mut c = c.clone();
            for v in c.vars_mut() {
                v.model = id;
            }
            let name = self.constraint_names[index].clone();
            enc.current = (index, name.clone().unwrap_or_else(|| format!("c{index}")));
            let encoding = if options.keep_sos {
                SosEncoding::Native
            } else {
                options.for_constraint(index)
            };
            match c {
                Constraint::Linear(_)
                | Constraint::BigM(_)
                | Constraint::SecondOrderCone(_)
                | Constraint::RotatedCone(_) => enc.keep(name, c)?,
                Constraint::Sos1(ref s) | Constraint::Sos2(ref s) => {
                    let members = s.ordered();
                    // native sets need no bounds: none are looked for (that may take an LP)
                    let bounds = match encoding {
                        SosEncoding::Native => None,
                        SosEncoding::Auto => enc.member_bounds(&members).ok(),
                        _ => Some(enc.member_bounds(&members)?),
                    };
                    match (bounds, &c) {
                        (None, _) => enc.keep(name, c)?,
                        (Some(b), Constraint::Sos1(_)) => {
                            sos::encode_sos1(&mut enc, &members, &b, encoding)?
                        }
                        (Some(b), _) => sos::encode_sos2(&mut enc, &members, &b, encoding)?,
                    }
                }
                Constraint::Grid(g) => encode_grid(&mut enc, &g, encoding)?,
                Constraint::PiecewiseLinear(p) => encode_piecewise(&mut enc, &p, encoding)?,
                Constraint::Indicator(_) if options.keep_indicators => enc.keep(name, c)?,
                Constraint::Indicator(i) => indicator::encode_indicator(&mut enc, &i)?,
            }
        }
        let mut objective = self.objective.clone();
        for v in objective.vars_mut() {
            v.model = id;
        }
        enc.out.set_objective(self.sense, objective)?;
        Ok(Encoded {
            model: enc.out,
            original_vars: self.vars.len(),
            origin: enc.origin,
        })
    }
}

/// The sets of variables that some equality row sums to exactly 1 with unit coefficients.
fn convex_sets(model: &Model) -> HashSet<Vec<usize>> {
    let mut sets = HashSet::new();
    for c in &model.constraints {
        if let Constraint::Linear(r) = c {
            if r.lower != r.upper || r.upper - r.expr.constant() != 1.0 {
                continue;
            }
            let terms = r.expr.merged_terms();
            if terms.len() >= 2 && terms.iter().all(|(_, a)| *a == 1.0) {
                sets.insert(terms.iter().map(|(v, _)| v.index()).collect());
            }
        }
    }
    sets
}

/// A grid: `sum w = 1`, explicit marginal variables per axis (one row each),
/// and one SOS2 of convex weights per axis marginal; under `log-ib`, with
/// two axes or more, also the selection of one simplex of the cell's J1
/// triangulation ([`triangulation`]).
fn encode_grid(
    enc: &mut Encoder<'_>,
    g: &GridSos2,
    encoding: SosEncoding,
) -> Result<(), EncodeError> {
    enc.push(g.weights.iter().sum::<LinExpr>().equals(1.0))?;
    if g.axes.len() == 1 {
        return sos::encode_sos2(enc, &g.weights, &MemberBounds::Convex, encoding);
    }
    for (axis, points) in g.axes.iter().enumerate() {
        let mut sums = vec![LinExpr::new(); points.len()];
        for (flat, &w) in g.weights.iter().enumerate() {
            sums[g.multi_index(flat)[axis]].add_term(w, 1.0);
        }
        let mut marginal = Vec::with_capacity(points.len());
        for (j, sum) in sums.into_iter().enumerate() {
            let mu = enc.aux(
                VarDef::continuous().bounds(0.0, 1.0),
                &format!("mu{axis}[{j}]"),
            )?;
            enc.push(sum.equals(mu))?;
            marginal.push(mu);
        }
        sos::encode_sos2(enc, &marginal, &MemberBounds::Convex, encoding)?;
    }
    if encoding == SosEncoding::LogarithmicIb {
        triangulation::select_simplices(enc, g)?;
    }
    Ok(())
}

/// `y = f(x)`: convex weights on the breakpoints, `x` and `y` their
/// interpolation, and an SOS2 on the weights.
fn encode_piecewise(
    enc: &mut Encoder<'_>,
    p: &PiecewiseLinear,
    encoding: SosEncoding,
) -> Result<(), EncodeError> {
    let mut lambda = Vec::with_capacity(p.xs.len());
    for i in 0..p.xs.len() {
        lambda.push(enc.aux(
            VarDef::continuous().bounds(0.0, 1.0),
            &format!("lambda[{i}]"),
        )?);
    }
    enc.push(lambda.iter().sum::<LinExpr>().equals(1.0))?;
    let x: LinExpr = lambda.iter().zip(&p.xs).map(|(&l, &a)| (l, a)).collect();
    enc.push(p.x.clone().equals(x))?;
    let y: LinExpr = lambda.iter().zip(&p.ys).map(|(&l, &a)| (l, a)).collect();
    enc.push(p.y.clone().equals(y))?;
    sos::encode_sos2(enc, &lambda, &MemberBounds::Convex, encoding)
}
