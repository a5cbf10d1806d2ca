//! Free-format MPS writer. SOS sets are written as SOS sets and indicators
//! as an `INDICATORS` section (`IF row column value`, as Gurobi and CPLEX
//! write them); grids and piecewise-linear functions are encoded first, as
//! SOS2 sets; cones cannot be written to MPS.

use std::fmt::Write;

use mixcone_api::Sense;

use super::names::NameTable;
use crate::constraint::{Constraint, LinearRow};
use crate::encode::{EncodeError, EncodingOptions};
use crate::var::VarKind;
use crate::Model;

/// Why a model cannot be written as MPS.
#[derive(Debug)]
pub enum MpsWriteError {
    /// The model has a cone.
    Cone,
    /// Encoding indicators, grids or piecewise-linear functions failed.
    Encode(EncodeError),
}

/// Writes `model` as free MPS.
pub fn write_mps(model: &Model) -> Result<String, MpsWriteError> {
    let stats = model.stats();
    if stats.all_cones() > 0 {
        return Err(MpsWriteError::Cone);
    }
    let encoded;
    let m = if stats.grids + stats.piecewise_linear > 0 {
        let opts = EncodingOptions {
            keep_sos: true,
            keep_indicators: true,
            ..Default::default()
        };
        encoded = model.encode(&opts).map_err(MpsWriteError::Encode)?.model;
        &encoded
    } else {
        model
    };
    let mut rows: Vec<(String, LinearRow)> = Vec::new();
    let mut sos: Vec<(String, u8, &crate::SosSet)> = Vec::new();
    // (row position, binary, active) of every indicator row
    let mut indicators: Vec<(usize, crate::Var, bool)> = Vec::new();
    let mut names = NameTable::default();
    let obj_name = names.claim(Some("obj"), "obj");
    for (i, c) in m.constraints().iter().enumerate() {
        let name = m.constraint_name(i);
        match c {
            Constraint::Linear(r) => rows.push((names.claim(name, &format!("c{i}")), r.clone())),
            Constraint::BigM(b) => {
                for (k, r) in b.rows().into_iter().enumerate() {
                    rows.push((
                        names.claim(
                            name.map(|n| format!("{n}.{k}")).as_deref(),
                            &format!("c{i}.{k}"),
                        ),
                        r,
                    ));
                }
            }
            Constraint::Sos1(s) => sos.push((names.claim(name, &format!("s{i}")), 1, s)),
            Constraint::Sos2(s) => sos.push((names.claim(name, &format!("s{i}")), 2, s)),
            Constraint::Indicator(ind) => {
                indicators.push((rows.len(), ind.binary, ind.active));
                rows.push((names.claim(name, &format!("c{i}")), ind.row.clone()));
            }
            _ => {
                unreachable!("encoded above: only rows, big-M rows, SOS sets and indicators remain")
            }
        }
    }
    let mut col_names = NameTable::default();
    let cols: Vec<String> = m
        .vars()
        .map(|v| col_names.claim(Some(m.var_name(v)), &format!("x{}", v.index())))
        .collect();

    // column-wise entries: (row position, coefficient); the objective is row None
    let n = m.num_vars();
    let mut entries: Vec<Vec<(Option<usize>, f64)>> = vec![Vec::new(); n];
    for (v, a) in m.objective().merged_terms() {
        entries[v.index()].push((None, a));
    }
    for (r, (_, row)) in rows.iter().enumerate() {
        for (v, a) in row.expr.merged_terms() {
            entries[v.index()].push((Some(r), a));
        }
    }

    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "NAME mixcone");
    if m.sense() == Sense::Maximize {
        let _ = writeln!(w, "OBJSENSE\n    MAX");
    }
    let _ = writeln!(w, "ROWS\n N  {obj_name}");
    for (name, row) in &rows {
        let t = match (row.lower.is_finite(), row.upper.is_finite()) {
            _ if row.lower == row.upper => "E",
            (true, true) | (true, false) => "G",
            (false, true) => "L",
            (false, false) => "N",
        };
        let _ = writeln!(w, " {t}  {name}");
    }
    let _ = writeln!(w, "COLUMNS");
    let mut in_integers = false;
    for (j, col) in cols.iter().enumerate() {
        let integer = m
            .var_def(m.var_at(j).expect("column of the model"))
            .is_some_and(|d| d.kind.is_integral());
        if integer != in_integers {
            let marker = if integer { "'INTORG'" } else { "'INTEND'" };
            let _ = writeln!(w, "    MARKER 'MARKER' {marker}");
            in_integers = integer;
        }
        if entries[j].is_empty() {
            // a column must appear to exist
            let _ = writeln!(w, "    {col} {obj_name} 0");
        }
        for &(r, a) in &entries[j] {
            let row = r.map_or(obj_name.as_str(), |r| rows[r].0.as_str());
            let _ = writeln!(w, "    {col} {row} {}", num(a));
        }
    }
    if in_integers {
        let _ = writeln!(w, "    MARKER 'MARKER' 'INTEND'");
    }
    let _ = writeln!(w, "RHS");
    let constant = m.objective().constant();
    if constant != 0.0 {
        let _ = writeln!(w, "    RHS {obj_name} {}", num(-constant));
    }
    let mut ranges = Vec::new();
    for (name, row) in &rows {
        let c = row.expr.constant();
        let (lo, up) = (row.lower - c, row.upper - c);
        let rhs = if lo.is_finite() { lo } else { up };
        if rhs.is_finite() && rhs != 0.0 {
            let _ = writeln!(w, "    RHS {name} {}", num(rhs));
        }
        if lo.is_finite() && up.is_finite() && lo != up {
            ranges.push((name, up - lo));
        }
    }
    if !ranges.is_empty() {
        let _ = writeln!(w, "RANGES");
        for (name, r) in ranges {
            let _ = writeln!(w, "    RNG {name} {}", num(r));
        }
    }
    let _ = writeln!(w, "BOUNDS");
    for (v, col) in m.vars().zip(&cols) {
        let d = m.var_def(v).expect("variable of the model");
        if d.kind == VarKind::Binary {
            let _ = writeln!(w, " BV BND {col}");
            if d.lower == d.upper {
                let _ = writeln!(w, " FX BND {col} {}", num(d.lower));
            }
            continue;
        }
        match (d.lower, d.upper) {
            (l, u) if l == u => {
                let _ = writeln!(w, " FX BND {col} {}", num(l));
            }
            (l, u) if l == f64::NEG_INFINITY && u == f64::INFINITY => {
                let _ = writeln!(w, " FR BND {col}");
            }
            (l, u) => {
                if l == f64::NEG_INFINITY {
                    let _ = writeln!(w, " MI BND {col}");
                } else if l != 0.0 {
                    let _ = writeln!(w, " LO BND {col} {}", num(l));
                }
                if u.is_finite() {
                    let _ = writeln!(w, " UP BND {col} {}", num(u));
                }
            }
        }
    }
    if !sos.is_empty() {
        let _ = writeln!(w, "SOS");
        for (name, order, set) in sos {
            let _ = writeln!(w, " S{order} SOS {name}");
            for (v, wt) in set.vars.iter().zip(&set.weights) {
                let _ = writeln!(w, "    {} {}", cols[v.index()], num(*wt));
            }
        }
    }
    if !indicators.is_empty() {
        let _ = writeln!(w, "INDICATORS");
        for (r, binary, active) in indicators {
            let value = u8::from(active);
            let _ = writeln!(w, " IF {} {} {value}", rows[r].0, cols[binary.index()]);
        }
    }
    let _ = writeln!(w, "ENDATA");
    Ok(out)
}

/// A number in the shortest form that reads back exactly.
pub(crate) fn num(v: f64) -> String {
    format!("{v:?}")
}
