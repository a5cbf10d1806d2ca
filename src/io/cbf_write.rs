//! CBF writer (version 3). CBF has no SOS sets or indicators: the model is
//! encoded with the given options, lowered, and written from the standard form.
//! Column bounds other than `[0, inf)`, `(-inf, 0]`, free or fixed at 0 become rows.

use std::fmt::Write;

use mixcone_api::{ConeKind, Sense, StandardForm};

use super::cbf_domain::Domain as Dom;
use super::mps_write::num;

/// A constraint row `g = a'x + b` with its domain: (domain, terms, b).
type DomainRow = (Dom, Vec<(usize, f64)>, f64);

/// Consecutive blocks of equal linear domains merged; cone blocks kept apart.
fn blocks(doms: &[(Dom, usize)]) -> Vec<(Dom, usize)> {
    let mut out: Vec<(Dom, usize)> = Vec::new();
    for &(d, n) in doms {
        match out.last_mut() {
            Some((last, k)) if *last == d && !d.is_cone() => *k += n,
            _ => out.push((d, n)),
        }
    }
    out
}

/// Writes a standard form as CBF.
pub fn write_cbf(form: &StandardForm) -> String {
    let n = form.num_cols();
    let mut var_doms = Vec::with_capacity(n);
    // constraint rows g = a'x + b with their domain
    let mut rows: Vec<DomainRow> = Vec::new();
    for j in 0..n {
        let (l, u) = (form.col_lower[j], form.col_upper[j]);
        let dom = match (l, u) {
            (0.0, 0.0) => Dom::Zero,
            (0.0, u) if u == f64::INFINITY => Dom::NonNeg,
            (l, 0.0) if l == f64::NEG_INFINITY => Dom::NonPos,
            _ => Dom::Free,
        };
        if dom == Dom::Free {
            if l == u {
                rows.push((Dom::Zero, vec![(j, 1.0)], -l));
            } else {
                if l.is_finite() {
                    rows.push((Dom::NonNeg, vec![(j, 1.0)], -l));
                }
                if u.is_finite() {
                    rows.push((Dom::NonPos, vec![(j, 1.0)], -u));
                }
            }
        }
        var_doms.push((dom, 1));
    }
    let by_row = form.rows.transpose();
    for i in 0..form.num_rows() {
        let terms: Vec<(usize, f64)> = if by_row.ncols > i {
            (by_row.colptr[i]..by_row.colptr[i + 1])
                .map(|k| (by_row.rowval[k], by_row.nzval[k]))
                .collect()
        } else {
            Vec::new()
        };
        let (l, u) = (form.row_lower[i], form.row_upper[i]);
        if l == u {
            rows.push((Dom::Zero, terms, -u));
            continue;
        }
        if l.is_finite() {
            rows.push((Dom::NonNeg, terms.clone(), -l));
        }
        if u.is_finite() {
            rows.push((Dom::NonPos, terms.clone(), -u));
        }
        if !l.is_finite() && !u.is_finite() {
            rows.push((Dom::Free, terms, 0.0));
        }
    }
    let mut con_doms: Vec<(Dom, usize)> = rows.iter().map(|r| (r.0, 1)).collect();
    let cone_rows = form.cones.matrix.transpose();
    let mut cone_entries = Vec::new();
    for (block, start) in form.cones.blocks.iter().zip(form.cones.block_starts()) {
        let dom = match block.kind {
            ConeKind::SecondOrder => Dom::Soc,
            ConeKind::RotatedSecondOrder => Dom::RotatedSoc,
        };
        con_doms.push((dom, block.dim));
        for i in start..start + block.dim {
            let terms: Vec<(usize, f64)> = if cone_rows.ncols > i {
                (cone_rows.colptr[i]..cone_rows.colptr[i + 1])
                    .map(|k| (cone_rows.rowval[k], cone_rows.nzval[k]))
                    .collect()
            } else {
                Vec::new()
            };
            cone_entries.push((terms, form.cones.offset[i]));
        }
    }
    let all_rows: Vec<(Vec<(usize, f64)>, f64)> = rows
        .into_iter()
        .map(|(_, t, b)| (t, b))
        .chain(cone_entries)
        .collect();

    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "# written by mixcone\nVER\n3\n");
    let sense = if form.sense == Sense::Maximize {
        "MAX"
    } else {
        "MIN"
    };
    let _ = writeln!(w, "OBJSENSE\n{sense}\n");
    let vb = blocks(&var_doms);
    let _ = writeln!(w, "VAR\n{n} {}", vb.len());
    for (d, k) in vb {
        let _ = writeln!(w, "{} {k}", d.name());
    }
    let ints: Vec<usize> = (0..n).filter(|&j| form.integer[j]).collect();
    if !ints.is_empty() {
        let _ = writeln!(w, "\nINT\n{}", ints.len());
        for j in ints {
            let _ = writeln!(w, "{j}");
        }
    }
    let cb = blocks(&con_doms);
    if !all_rows.is_empty() {
        let _ = writeln!(w, "\nCON\n{} {}", all_rows.len(), cb.len());
        for (d, k) in cb {
            let _ = writeln!(w, "{} {k}", d.name());
        }
    }
    let obj: Vec<(usize, f64)> = form
        .objective
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, c)| *c != 0.0)
        .collect();
    if !obj.is_empty() {
        let _ = writeln!(w, "\nOBJACOORD\n{}", obj.len());
        for (j, c) in obj {
            let _ = writeln!(w, "{j} {}", num(c));
        }
    }
    if form.objective_constant != 0.0 {
        let _ = writeln!(w, "\nOBJBCOORD\n{}", num(form.objective_constant));
    }
    let nnz: usize = all_rows.iter().map(|(t, _)| t.len()).sum();
    if nnz > 0 {
        let _ = writeln!(w, "\nACOORD\n{nnz}");
        for (i, (terms, _)) in all_rows.iter().enumerate() {
            for (j, v) in terms {
                let _ = writeln!(w, "{i} {j} {}", num(*v));
            }
        }
    }
    let b: Vec<(usize, f64)> = all_rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.1 != 0.0)
        .map(|(i, r)| (i, r.1))
        .collect();
    if !b.is_empty() {
        let _ = writeln!(w, "\nBCOORD\n{}", b.len());
        for (i, v) in b {
            let _ = writeln!(w, "{i} {}", num(v));
        }
    }
    out
}
