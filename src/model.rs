//! The model: variables, symbolic constraints and a linear objective.

use std::collections::HashMap;

use mixcone_api::Sense;

use crate::constraint::{Constraint, GridSos2, PiecewiseLinear};
use crate::error::{constraint_place, ModelError};
use crate::grid::Grid;
use crate::var::{fresh_model_id, ModelId, Var, VarDef, VarKind};
use crate::LinExpr;

/// A handle to a constraint of one model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ConstraintId {
    pub(crate) model: ModelId,
    pub(crate) index: u32,
}

impl ConstraintId {
    /// Position of the constraint in its model (0-based, in order of addition).
    pub fn index(self) -> usize {
        self.index as usize
    }
}

/// A mixed-integer conic model stated symbolically.
///
/// ```
/// use mixcone::{Constraint, Model};
///
/// // maximise x + y  subject to  ||(x, y)|| <= 1,  x <= 0.8
/// let mut m = Model::new();
/// let x = m.continuous(-10.0, 10.0).unwrap();
/// let y = m.continuous(-10.0, 10.0).unwrap();
/// m.add(Constraint::soc(1.0, [x.into(), y.into()])).unwrap();
/// m.add(x.leq(0.8)).unwrap();
/// m.maximize(x + y).unwrap();
/// let sol = m.solve().unwrap();
/// assert_eq!(sol.status, mixcone::Status::Optimal);
/// assert!((sol.objective.unwrap() - 2f64.sqrt()).abs() < 1e-6);
/// ```
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) id: ModelId,
    pub(crate) vars: Vec<VarDef>,
    var_index: HashMap<String, usize>,
    pub(crate) constraints: Vec<Constraint>,
    pub(crate) constraint_names: Vec<Option<String>>,
    constraint_index: HashMap<String, usize>,
    pub(crate) sense: Sense,
    pub(crate) objective: LinExpr,
}

impl Default for Model {
    fn default() -> Self {
        Model::new()
    }
}

impl Model {
    /// An empty model: no variables, no constraints, minimise 0.
    pub fn new() -> Self {
        Model {
            id: fresh_model_id(),
            vars: Vec::new(),
            var_index: HashMap::new(),
            constraints: Vec::new(),
            constraint_names: Vec::new(),
            constraint_index: HashMap::new(),
            sense: Sense::Minimize,
            objective: LinExpr::new(),
        }
    }

    // ---- variables -------------------------------------------------------

    /// Adds a variable. Errors on NaN bounds, `lower > upper`, a binary with
    /// bounds outside [0, 1], and a name already taken.
    pub fn add_var(&mut self, mut def: VarDef) -> Result<Var, ModelError> {
        let index = self.vars.len();
        let place = match &def.name {
            Some(n) => format!("variable `{n}`"),
            None => format!("variable {index}"),
        };
        check_bounds(&place, def.kind, def.lower, def.upper)?;
        let name = match def.name.take() {
            Some(n) => {
                if self.var_index.contains_key(&n) {
                    return Err(ModelError::DuplicateName(n));
                }
                n
            }
            None => self.generated_name(index),
        };
        self.var_index.insert(name.clone(), index);
        def.name = Some(name);
        self.vars.push(def);
        Ok(Var {
            model: self.id,
            index: index as u32,
        })
    }

    fn generated_name(&self, index: usize) -> String {
        let base = format!("x{index}");
        if !self.var_index.contains_key(&base) {
            return base;
        }
        (1..)
            .map(|k| format!("{base}_{k}"))
            .find(|n| !self.var_index.contains_key(n))
            .expect("an unused suffix exists")
    }

    /// Adds a continuous variable with the given bounds.
    pub fn continuous(&mut self, lower: f64, upper: f64) -> Result<Var, ModelError> {
        self.add_var(VarDef::continuous().bounds(lower, upper))
    }

    /// Adds an integer variable with the given bounds.
    pub fn integer(&mut self, lower: f64, upper: f64) -> Result<Var, ModelError> {
        self.add_var(VarDef::integer().bounds(lower, upper))
    }

    /// Adds a binary variable.
    pub fn binary(&mut self) -> Result<Var, ModelError> {
        self.add_var(VarDef::binary())
    }

    /// Adds `n` variables like `def`; a name in `def` becomes `name[0]`, `name[1]`, ...
    pub fn add_vars(&mut self, n: usize, def: VarDef) -> Result<Vec<Var>, ModelError> {
        (0..n)
            .map(|i| {
                let mut d = def.clone();
                d.name = def.name.as_ref().map(|s| format!("{s}[{i}]"));
                self.add_var(d)
            })
            .collect()
    }

    /// Number of variables.
    pub fn num_vars(&self) -> usize {
        self.vars.len()
    }

    /// All variable handles in order.
    pub fn vars(&self) -> impl Iterator<Item = Var> + '_ {
        (0..self.vars.len() as u32).map(move |index| Var {
            model: self.id,
            index,
        })
    }

    /// The handle of the variable at `index`, if there is one.
    pub fn var_at(&self, index: usize) -> Option<Var> {
        (index < self.vars.len()).then_some(Var {
            model: self.id,
            index: index as u32,
        })
    }

    /// The definition of a variable of this model (`None` for a foreign handle).
    pub fn var_def(&self, v: Var) -> Option<&VarDef> {
        self.owns(v).then(|| &self.vars[v.index()])
    }

    /// The name of a variable (`"<foreign>"` for a handle of another model).
    pub fn var_name(&self, v: Var) -> &str {
        self.var_def(v)
            .and_then(|d| d.name.as_deref())
            .unwrap_or("<foreign>")
    }

    /// The variable with the given name.
    pub fn var_by_name(&self, name: &str) -> Option<Var> {
        self.var_index.get(name).and_then(|&i| self.var_at(i))
    }

    /// Changes a variable's bounds, with the same checks as [`Model::add_var`].
    pub fn set_bounds(&mut self, v: Var, lower: f64, upper: f64) -> Result<(), ModelError> {
        self.check_owned(v, "set_bounds")?;
        let def = &mut self.vars[v.index()];
        let place = format!("variable `{}`", def.name.as_deref().unwrap_or(""));
        check_bounds(&place, def.kind, lower, upper)?;
        def.lower = lower;
        def.upper = upper;
        Ok(())
    }

    /// True when `v` was made by this model.
    pub fn owns(&self, v: Var) -> bool {
        v.model == self.id && v.index() < self.vars.len()
    }

    pub(crate) fn check_owned(&self, v: Var, place: &str) -> Result<(), ModelError> {
        if self.owns(v) {
            Ok(())
        } else {
            Err(ModelError::ForeignVar {
                place: place.to_string(),
                index: v.index(),
            })
        }
    }

    // ---- constraints -----------------------------------------------------

    /// Adds a constraint after checking it (see [`ModelError`] for what is refused).
    pub fn add(&mut self, c: impl Into<Constraint>) -> Result<ConstraintId, ModelError> {
        self.push_constraint(None, c.into())
    }

    /// Adds a named constraint; names are unique within the model.
    pub fn add_named(
        &mut self,
        name: impl Into<String>,
        c: impl Into<Constraint>,
    ) -> Result<ConstraintId, ModelError> {
        self.push_constraint(Some(name.into()), c.into())
    }

    fn push_constraint(
        &mut self,
        name: Option<String>,
        c: Constraint,
    ) -> Result<ConstraintId, ModelError> {
        let index = self.constraints.len();
        if let Some(n) = &name {
            if self.constraint_index.contains_key(n) {
                return Err(ModelError::DuplicateName(n.clone()));
            }
        }
        let place = constraint_place(index, name.as_deref());
        self.validate_constraint(&c, &place)?;
        if let Some(n) = &name {
            self.constraint_index.insert(n.clone(), index);
        }
        self.constraints.push(c);
        self.constraint_names.push(name);
        Ok(ConstraintId {
            model: self.id,
            index: index as u32,
        })
    }

    /// Number of constraints.
    pub fn num_constraints(&self) -> usize {
        self.constraints.len()
    }

    /// The constraints in order.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// A constraint of this model.
    pub fn constraint(&self, id: ConstraintId) -> Option<&Constraint> {
        (id.model == self.id)
            .then(|| self.constraints.get(id.index()))
            .flatten()
    }

    /// The name of the constraint at `index`, if it has one.
    pub fn constraint_name(&self, index: usize) -> Option<&str> {
        self.constraint_names.get(index).and_then(|n| n.as_deref())
    }

    /// The constraint with the given name.
    pub fn constraint_by_name(&self, name: &str) -> Option<ConstraintId> {
        self.constraint_index.get(name).map(|&i| ConstraintId {
            model: self.id,
            index: i as u32,
        })
    }

    /// Adds a grid of convex weights with an SOS2 on every axis marginal
    /// (see [`GridSos2`]). `axes[k]` are the breakpoints of axis `k`, at least two,
    /// strictly increasing. Returns the weight variables indexed by grid point.
    ///
    /// ```
    /// use mixcone::Model;
    /// let mut m = Model::new();
    /// let grid = m.add_grid(vec![vec![0.0, 1.0, 2.0], vec![-1.0, 1.0]]).unwrap();
    /// assert_eq!(grid.weights().len(), 6);
    /// // x = sum over grid points of (first coordinate) * weight;
    /// // the two points with first coordinate 0 contribute no term
    /// let x = grid.interpolate(|p| p[0]);
    /// assert_eq!(x.terms().len(), 4);
    /// ```
    pub fn add_grid(&mut self, axes: Vec<Vec<f64>>) -> Result<Grid, ModelError> {
        let index = self.constraints.len();
        let place = constraint_place(index, None);
        crate::validate::check_axes(&place, &axes)?;
        let count = crate::validate::grid_points(&place, &axes)?;
        let weights = self.add_vars(count, VarDef::continuous().bounds(0.0, 1.0))?;
        let sos = GridSos2 { axes, weights };
        let id = self.add(Constraint::Grid(sos.clone()))?;
        Ok(Grid::new(sos, id))
    }

    /// Adds `y = f(x)` for the piecewise-linear `f` through `(xs[i], ys[i])`
    /// and returns the new variable `y` (bounded by the range of `ys`).
    ///
    /// ```
    /// use mixcone::Model;
    /// let mut m = Model::new();
    /// let x = m.continuous(0.0, 2.0).unwrap();
    /// let y = m.add_piecewise_linear(x, &[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0]).unwrap();
    /// assert!(m.check(&[0.5, 0.5], 1e-9).unwrap().is_feasible());
    /// assert!(!m.check(&[0.5, 0.7], 1e-9).unwrap().is_feasible());
    /// # let _ = y;
    /// ```
    pub fn add_piecewise_linear(
        &mut self,
        x: impl Into<LinExpr>,
        xs: &[f64],
        ys: &[f64],
    ) -> Result<Var, ModelError> {
        let place = constraint_place(self.constraints.len(), None);
        crate::validate::check_breakpoints(&place, xs, ys)?;
        let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let x = x.into();
        crate::validate::check_expr(self, &x, &place)?;
        let y = self.continuous(lo, hi)?;
        self.add(Constraint::PiecewiseLinear(PiecewiseLinear {
            x,
            y: y.into(),
            xs: xs.to_vec(),
            ys: ys.to_vec(),
        }))?;
        Ok(y)
    }

    // ---- objective -------------------------------------------------------

    /// Sets the objective and its sense.
    pub fn set_objective(
        &mut self,
        sense: Sense,
        expr: impl Into<LinExpr>,
    ) -> Result<(), ModelError> {
        let expr = expr.into();
        crate::validate::check_expr(self, &expr, "objective")?;
        self.sense = sense;
        self.objective = expr;
        Ok(())
    }

    /// Minimise `expr`.
    pub fn minimize(&mut self, expr: impl Into<LinExpr>) -> Result<(), ModelError> {
        self.set_objective(Sense::Minimize, expr)
    }

    /// Maximise `expr`.
    pub fn maximize(&mut self, expr: impl Into<LinExpr>) -> Result<(), ModelError> {
        self.set_objective(Sense::Maximize, expr)
    }

    /// The objective expression.
    pub fn objective(&self) -> &LinExpr {
        &self.objective
    }

    /// The objective's sense.
    pub fn sense(&self) -> Sense {
        self.sense
    }

    /// The objective's value at `values`.
    pub fn objective_value(&self, values: &[f64]) -> f64 {
        self.objective.value(values)
    }
}

pub(crate) fn check_bounds(
    place: &str,
    kind: VarKind,
    lower: f64,
    upper: f64,
) -> Result<(), ModelError> {
    for v in [lower, upper] {
        if v.is_nan() {
            return Err(ModelError::NonFinite {
                place: place.to_string(),
                value: v,
            });
        }
    }
    if lower == f64::INFINITY || upper == f64::NEG_INFINITY || lower > upper {
        return Err(ModelError::InvalidBounds {
            place: place.to_string(),
            lower,
            upper,
        });
    }
    if kind == VarKind::Binary && (lower < 0.0 || upper > 1.0) {
        return Err(ModelError::BinaryBounds {
            place: place.to_string(),
            lower,
            upper,
        });
    }
    Ok(())
}
