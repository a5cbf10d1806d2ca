//! Free-format MPS reader: ROWS, COLUMNS (with INTORG / INTEND markers), RHS,
//! RANGES, BOUNDS (UP LO FX FR MI PL BV LI UI), OBJSENSE, SOS (S1 / S2),
//! INDICATORS (`IF row column value`, as Gurobi and CPLEX write them: the row
//! holds only when the binary column takes the value).
//!
//! SOS set headers are accepted as ` S1 SOS name priority`, ` S1 SOS name` and
//! ` S1 name`; member lines as `column weight` or `set column weight`.
//! `BV` columns become binaries; other integer columns stay general integers
//! whatever their bounds. Extra `N` rows are kept as free rows.

use std::collections::HashMap;

use mixcone_api::Sense;

use super::error::{ParseError, ParseErrorKind as K};
use super::lines::{meaningful_lines, number, Line};
use crate::constraint::Constraint;
use crate::var::{VarDef, VarKind};
use crate::{LinExpr, Model};

#[derive(Clone, Copy, PartialEq)]
enum RowType {
    Objective,
    Free,
    Equal,
    Less,
    Greater,
}

struct RowData {
    name: String,
    kind: RowType,
    rhs: f64,
    range: Option<f64>,
    terms: Vec<(usize, f64)>,
}

struct ColData {
    name: String,
    integer: bool,
    lower: Option<f64>,
    upper: Option<f64>,
    binary: bool,
    /// Line of the last bound given, for errors about the bounds.
    bound_line: usize,
}

struct IndicatorData {
    line: usize,
    row: usize,
    col: usize,
    active: bool,
}

struct SosData {
    line: usize,
    name: String,
    order: u8,
    members: Vec<(usize, f64)>,
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Name,
    ObjSense,
    Rows,
    Columns,
    Rhs,
    Ranges,
    Bounds,
    Sos,
    Indicators,
    End,
}

#[derive(Default)]
struct Reader {
    sense: Option<Sense>,
    rows: Vec<RowData>,
    row_index: HashMap<String, usize>,
    objective_row: Option<usize>,
    cols: Vec<ColData>,
    col_index: HashMap<String, usize>,
    objective: Vec<(usize, f64)>,
    objective_constant: f64,
    integer_block: bool,
    sos: Vec<SosData>,
    indicators: Vec<IndicatorData>,
}

/// Reads a free MPS document.
pub fn read_mps(text: &str) -> Result<Model, ParseError> {
    let mut r = Reader::default();
    let mut section = Section::None;
    let mut last_line = 0;
    for line in meaningful_lines(text, &['*']) {
        last_line = line.number;
        if section == Section::End {
            return Err(err(&line, K::Syntax, "content after ENDATA"));
        }
        if line.header {
            section = r.header(&line)?;
            continue;
        }
        match section {
            Section::None | Section::Name => {
                return Err(err(&line, K::Syntax, "data before the first section"))
            }
            Section::ObjSense => r.objsense(&line, line.fields[0])?,
            Section::Rows => r.row(&line)?,
            Section::Columns => r.column(&line)?,
            Section::Rhs => r.rhs(&line)?,
            Section::Ranges => r.range(&line)?,
            Section::Bounds => r.bound(&line)?,
            Section::Sos => r.sos_line(&line)?,
            Section::Indicators => r.indicator(&line)?,
            Section::End => unreachable!("checked above"),
        }
    }
    if section != Section::End {
        return Err(ParseError::new(
            last_line,
            K::Truncated,
            "the file ends before ENDATA",
        ));
    }
    r.build(last_line)
}

fn err(line: &Line<'_>, kind: K, message: impl Into<String>) -> ParseError {
    ParseError::new(line.number, kind, message)
}

impl Reader {
    fn header(&mut self, line: &Line<'_>) -> Result<Section, ParseError> {
        let s = match line.fields[0] {
            "NAME" => Section::Name,
            "OBJSENSE" => {
                if let Some(v) = line.fields.get(1) {
                    self.objsense(line, v)?;
                }
                Section::ObjSense
            }
            "ROWS" => Section::Rows,
            "COLUMNS" => Section::Columns,
            "RHS" => Section::Rhs,
            "RANGES" => Section::Ranges,
            "BOUNDS" => Section::Bounds,
            "SOS" => Section::Sos,
            "INDICATORS" => Section::Indicators,
            "ENDATA" => Section::End,
            other => {
                return Err(err(
                    line,
                    K::UnknownKeyword,
                    format!("unknown section `{other}`"),
                ))
            }
        };
        Ok(s)
    }

    fn objsense(&mut self, line: &Line<'_>, word: &str) -> Result<(), ParseError> {
        self.sense = Some(match word {
            "MAX" | "MAXIMIZE" | "MAXIMISE" => Sense::Maximize,
            "MIN" | "MINIMIZE" | "MINIMISE" => Sense::Minimize,
            other => {
                return Err(err(
                    line,
                    K::UnknownKeyword,
                    format!("unknown objective sense `{other}`"),
                ))
            }
        });
        Ok(())
    }

    fn row(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        let [t, name] = line.fields[..] else {
            return Err(err(line, K::Syntax, "a ROWS line needs a type and a name"));
        };
        let kind = match t {
            "N" if self.objective_row.is_none() => RowType::Objective,
            "N" => RowType::Free,
            "E" => RowType::Equal,
            "L" => RowType::Less,
            "G" => RowType::Greater,
            other => {
                return Err(err(
                    line,
                    K::UnknownKeyword,
                    format!("unknown row type `{other}`"),
                ))
            }
        };
        if self.row_index.contains_key(name) {
            return Err(err(line, K::Name, format!("row `{name}` declared twice")));
        }
        if kind == RowType::Objective {
            self.objective_row = Some(self.rows.len());
        }
        self.row_index.insert(name.to_string(), self.rows.len());
        self.rows.push(RowData {
            name: name.to_string(),
            kind,
            rhs: 0.0,
            range: None,
            terms: Vec::new(),
        });
        Ok(())
    }

    fn row_of(&self, line: &Line<'_>, name: &str) -> Result<usize, ParseError> {
        self.row_index
            .get(name)
            .copied()
            .ok_or_else(|| err(line, K::Name, format!("unknown row `{name}`")))
    }

    fn col_of(&self, line: &Line<'_>, name: &str) -> Result<usize, ParseError> {
        self.col_index
            .get(name)
            .copied()
            .ok_or_else(|| err(line, K::Name, format!("unknown column `{name}`")))
    }

    fn column(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        let f = &line.fields;
        if f.len() >= 3 && f[1].trim_matches('\'') == "MARKER" {
            match f[2].trim_matches('\'') {
                "INTORG" => self.integer_block = true,
                "INTEND" => self.integer_block = false,
                other => {
                    return Err(err(
                        line,
                        K::UnknownKeyword,
                        format!("unknown marker `{other}`"),
                    ))
                }
            }
            return Ok(());
        }
        if f.len() != 3 && f.len() != 5 {
            return Err(err(
                line,
                K::Syntax,
                "a COLUMNS line needs a column and one or two (row, value) pairs",
            ));
        }
        let col = match self.col_index.get(f[0]) {
            Some(&c) => c,
            None => {
                self.col_index.insert(f[0].to_string(), self.cols.len());
                self.cols.push(ColData {
                    name: f[0].to_string(),
                    integer: self.integer_block,
                    lower: None,
                    upper: None,
                    binary: false,
                    bound_line: line.number,
                });
                self.cols.len() - 1
            }
        };
        for pair in f[1..].chunks(2) {
            let row = self.row_of(line, pair[0])?;
            let value = number(pair[1], line.number, "coefficient")?;
            if !value.is_finite() {
                return Err(err(line, K::BadNumber, "an infinite coefficient"));
            }
            match self.rows[row].kind {
                RowType::Objective => self.objective.push((col, value)),
                _ => self.rows[row].terms.push((col, value)),
            }
        }
        Ok(())
    }

    /// The (row, value) pairs of an RHS or RANGES line, whose set name is optional.
    fn pairs<'a>(line: &'a Line<'a>) -> Result<&'a [&'a str], ParseError> {
        match line.fields.len() {
            2 | 4 => Ok(&line.fields[..]),
            3 | 5 => Ok(&line.fields[1..]),
            _ => Err(err(
                line,
                K::Syntax,
                "expected an optional set name and one or two (row, value) pairs",
            )),
        }
    }

    fn rhs(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        for pair in Self::pairs(line)?.chunks(2) {
            let row = self.row_of(line, pair[0])?;
            let value = number(pair[1], line.number, "right-hand side")?;
            if Some(row) == self.objective_row {
                self.objective_constant = -value;
            } else {
                self.rows[row].rhs = value;
            }
        }
        Ok(())
    }

    fn range(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        for pair in Self::pairs(line)?.chunks(2) {
            let row = self.row_of(line, pair[0])?;
            let value = number(pair[1], line.number, "range")?;
            if matches!(self.rows[row].kind, RowType::Objective | RowType::Free) {
                return Err(err(
                    line,
                    K::Syntax,
                    format!("a range on the free row `{}`", pair[0]),
                ));
            }
            self.rows[row].range = Some(value);
        }
        Ok(())
    }

    fn bound(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        let f = &line.fields;
        let t = f[0];
        let needs_value = !matches!(t, "FR" | "MI" | "PL" | "BV");
        // with or without a bound-set name
        let (col_field, value_field) = match (needs_value, f.len()) {
            (true, 4) => (f[2], Some(f[3])),
            (true, 3) => (f[1], Some(f[2])),
            (false, 3) if t == "BV" && number(f[2], line.number, "bound").is_ok() => (f[1], None),
            (false, 3) | (false, 4) => (f[2], None),
            (false, 2) => (f[1], None),
            _ => {
                return Err(err(
                    line,
                    K::Syntax,
                    format!("a {t} bound line has the wrong number of fields"),
                ))
            }
        };
        let col = self.col_of(line, col_field)?;
        let value = value_field
            .map(|v| number(v, line.number, "bound"))
            .transpose()?;
        let c = &mut self.cols[col];
        c.bound_line = line.number;
        match (t, value) {
            ("UP", Some(v)) => {
                c.upper = Some(v);
                if v < 0.0 && c.lower.is_none() {
                    c.lower = Some(f64::NEG_INFINITY);
                }
            }
            ("LO", Some(v)) => c.lower = Some(v),
            ("FX", Some(v)) => {
                c.lower = Some(v);
                c.upper = Some(v);
            }
            ("LI", Some(v)) => {
                c.integer = true;
                c.lower = Some(v);
            }
            ("UI", Some(v)) => {
                c.integer = true;
                c.upper = Some(v);
            }
            ("FR", None) => {
                c.lower = Some(f64::NEG_INFINITY);
                c.upper = Some(f64::INFINITY);
            }
            ("MI", None) => c.lower = Some(f64::NEG_INFINITY),
            ("PL", None) => c.upper = Some(f64::INFINITY),
            ("BV", None) => {
                c.binary = true;
                c.lower = Some(0.0);
                c.upper = Some(1.0);
            }
            (other, _) => {
                return Err(err(
                    line,
                    K::UnknownKeyword,
                    format!("unknown bound type `{other}`"),
                ))
            }
        }
        Ok(())
    }

    fn sos_line(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        let f = &line.fields;
        if let Some(order) = match f[0] {
            "S1" => Some(1),
            "S2" => Some(2),
            _ => None,
        } {
            // ` S1 SOS name priority`, ` S1 SOS name`, ` S1 name [priority]`
            let name = match f.get(1..) {
                Some([sos, name, ..]) if *sos == "SOS" && number(name, 0, "").is_err() => name,
                Some([name, ..]) => name,
                _ => "sos",
            };
            self.sos.push(SosData {
                line: line.number,
                name: name.to_string(),
                order,
                members: Vec::new(),
            });
            return Ok(());
        }
        let (col, weight) = match f.len() {
            2 => (f[0], f[1]),
            3 => (f[1], f[2]),
            _ => {
                return Err(err(
                    line,
                    K::Syntax,
                    "an SOS member line needs a column and a weight",
                ))
            }
        };
        let col = self.col_of(line, col)?;
        let weight = number(weight, line.number, "SOS weight")?;
        match self.sos.last_mut() {
            Some(set) => set.members.push((col, weight)),
            None => {
                return Err(err(
                    line,
                    K::Syntax,
                    "an SOS member before any S1 or S2 header",
                ))
            }
        }
        Ok(())
    }

    fn indicator(&mut self, line: &Line<'_>) -> Result<(), ParseError> {
        let ["IF", row, col, value] = line.fields[..] else {
            return Err(err(
                line,
                K::Syntax,
                "an INDICATORS line is `IF row column value`",
            ));
        };
        let row = self.row_of(line, row)?;
        if matches!(self.rows[row].kind, RowType::Objective | RowType::Free) {
            return Err(err(
                line,
                K::Model,
                format!("indicator row `{}` is an N row", self.rows[row].name),
            ));
        }
        if let Some(earlier) = self.indicators.iter().find(|i| i.row == row) {
            return Err(err(
                line,
                K::Name,
                format!(
                    "row `{}` already has an indicator (line {})",
                    self.rows[row].name, earlier.line
                ),
            ));
        }
        let col = self.col_of(line, col)?;
        let active = match value {
            "1" => true,
            "0" => false,
            other => {
                return Err(err(
                    line,
                    K::BadNumber,
                    format!("an indicator value is 0 or 1, not `{other}`"),
                ))
            }
        };
        let c = &mut self.cols[col];
        let in_unit_interval = c.lower.unwrap_or(0.0) >= 0.0 && c.upper.is_some_and(|u| u <= 1.0);
        if !(c.binary || c.integer && in_unit_interval) {
            return Err(err(
                line,
                K::Model,
                format!("indicator column `{}` is not binary", c.name),
            ));
        }
        c.binary = true;
        self.indicators.push(IndicatorData {
            line: line.number,
            row,
            col,
            active,
        });
        Ok(())
    }

    fn build(self, last_line: usize) -> Result<Model, ParseError> {
        let model_error =
            |e: crate::ModelError| ParseError::new(last_line, K::Model, e.to_string());
        let mut m = Model::new();
        for c in &self.cols {
            let integer = c.integer || c.binary;
            let lower = c.lower.unwrap_or(0.0);
            let upper = c
                .upper
                .unwrap_or(if c.binary { 1.0 } else { f64::INFINITY });
            let kind = match (c.binary, integer) {
                (true, _) => VarKind::Binary,
                (false, true) => VarKind::Integer,
                _ => VarKind::Continuous,
            };
            let def = VarDef {
                kind,
                lower,
                upper,
                name: Some(c.name.clone()),
                priority: 0,
            };
            m.add_var(def)
                .map_err(|e| ParseError::new(c.bound_line, K::Model, e.to_string()))?;
        }
        let handles: Vec<crate::Var> = m.vars().collect();
        let var = |i: usize| handles[i];
        let indicator_of = |r: usize| self.indicators.iter().find(|i| i.row == r);
        for (r, row) in self.rows.iter().enumerate() {
            let expr: LinExpr = row.terms.iter().map(|&(c, a)| (var(c), a)).collect();
            let (lo, up) = match (row.kind, row.range) {
                (RowType::Objective, _) => continue,
                (RowType::Free, _) => (f64::NEG_INFINITY, f64::INFINITY),
                (RowType::Equal, None) => (row.rhs, row.rhs),
                (RowType::Equal, Some(r)) if r >= 0.0 => (row.rhs, row.rhs + r),
                (RowType::Equal, Some(r)) => (row.rhs + r, row.rhs),
                (RowType::Less, None) => (f64::NEG_INFINITY, row.rhs),
                (RowType::Less, Some(r)) => (row.rhs - r.abs(), row.rhs),
                (RowType::Greater, None) => (row.rhs, f64::INFINITY),
                (RowType::Greater, Some(r)) => (row.rhs, row.rhs + r.abs()),
            };
            let c = match indicator_of(r) {
                Some(i) => Constraint::indicator(var(i.col), i.active, expr.between(lo, up)),
                None => expr.between(lo, up).into(),
            };
            let line = indicator_of(r).map_or(last_line, |i| i.line);
            m.add_named(row.name.clone(), c)
                .map_err(|e| ParseError::new(line, K::Model, e.to_string()))?;
        }
        for set in &self.sos {
            let vars = set.members.iter().map(|&(c, _)| var(c)).collect::<Vec<_>>();
            let weights = set.members.iter().map(|&(_, w)| w).collect::<Vec<_>>();
            let c = if set.order == 1 {
                Constraint::sos1(vars, weights)
            } else {
                Constraint::sos2(vars, weights)
            };
            let name = if m.constraint_by_name(&set.name).is_some() {
                format!("{}#{}", set.name, set.line)
            } else {
                set.name.clone()
            };
            m.add_named(name, c)
                .map_err(|e| ParseError::new(set.line, K::Model, e.to_string()))?;
        }
        let mut objective: LinExpr = self.objective.iter().map(|&(c, a)| (var(c), a)).collect();
        objective.add_constant(self.objective_constant);
        m.set_objective(self.sense.unwrap_or_default(), objective)
            .map_err(model_error)?;
        Ok(m)
    }
}
