//! Conic Benchmark Format (CBF) reader, versions 1 to 3: VER, OBJSENSE, VAR and
//! CON with domains F, L+, L-, L=, Q, QR; INT; OBJACOORD, OBJBCOORD, ACOORD,
//! BCOORD. PSD, exponential and power cones are refused with their line.
//!
//! Semantics (CBLIB): constraints are `g = A x + b` in the CON domains;
//! `Q`: `g1 >= ||g2..||`; `QR`: `2 g1 g2 >= ||g3..||^2`, `g1, g2 >= 0`.
//! Variable domains become bounds (`L+`, `L-`, `L=`) or cones over the variables,
//! and linear rows on one variable (how CBF writes other bounds) become bounds.

use super::cbf_domain::Domain;
use super::error::{ParseError, ParseErrorKind as K};
use super::lines::{count, meaningful_lines, number, Line};
use crate::constraint::Constraint;
use crate::var::{VarDef, VarKind};
use crate::{LinExpr, Model, Sense};

struct Cbf {
    sense: Sense,
    vars: Vec<(Domain, usize)>,
    nvars: usize,
    cons: Vec<(Domain, usize)>,
    ncons: usize,
    integer: Vec<usize>,
    objective: Vec<(usize, f64)>,
    objective_constant: f64,
    a: Vec<(usize, usize, f64)>,
    b: Vec<(usize, f64)>,
}

/// The lines of the file as a cursor, so sections can read their entries.
struct Cursor<'a> {
    lines: Vec<Line<'a>>,
    at: usize,
}

impl<'a> Cursor<'a> {
    fn next(&mut self, what: &str) -> Result<Line<'a>, ParseError> {
        let last = self.lines.last().map_or(0, |l| l.number);
        let line = self.lines.get(self.at).ok_or_else(|| {
            ParseError::new(last, K::Truncated, format!("the file ends inside {what}"))
        })?;
        self.at += 1;
        Ok(line.clone())
    }
}

fn fields<'l>(line: &'l Line<'_>, n: usize, what: &str) -> Result<&'l [&'l str], ParseError> {
    if line.fields.len() == n {
        Ok(&line.fields)
    } else {
        Err(ParseError::new(
            line.number,
            K::Syntax,
            format!("{what} needs {n} fields, found {}", line.fields.len()),
        ))
    }
}

fn index(field: &str, line: &Line<'_>, bound: usize, what: &str) -> Result<usize, ParseError> {
    let i = count(field, line.number, what)?;
    if i >= bound {
        return Err(ParseError::new(
            line.number,
            K::Index,
            format!("{what} {i} out of range (0..{bound})"),
        ));
    }
    Ok(i)
}

/// Reads a CBF document.
pub fn read_cbf(text: &str) -> Result<Model, ParseError> {
    let mut cur = Cursor {
        lines: meaningful_lines(text, &['#']).collect(),
        at: 0,
    };
    let mut f = Cbf {
        sense: Sense::Minimize,
        vars: Vec::new(),
        nvars: 0,
        cons: Vec::new(),
        ncons: 0,
        integer: Vec::new(),
        objective: Vec::new(),
        objective_constant: 0.0,
        a: Vec::new(),
        b: Vec::new(),
    };
    let mut seen_ver = false;
    let (mut seen_var, mut seen_con) = (false, false);
    // what a header may declare: no more than the reader's limit, nor
    // more than a file of this length can plausibly describe
    let most = MAX_CBF_SIZE.min(
        SIZE_PER_BYTE
            .saturating_mul(text.len())
            .saturating_add(SIZE_FLOOR),
    );
    while cur.at < cur.lines.len() {
        let line = cur.next("a section")?;
        let line = &line;
        let (number, keyword) = (line.number, line.fields[0]);
        if !seen_ver && keyword != "VER" {
            return Err(ParseError::new(
                number,
                K::Syntax,
                "a CBF file starts with VER",
            ));
        }
        match keyword {
            "VER" => {
                let l = &cur.next("VER")?;
                let v = count(fields(l, 1, "VER")?[0], l.number, "version")?;
                if !(1..=3).contains(&v) {
                    return Err(ParseError::new(
                        l.number,
                        K::Unsupported,
                        format!("CBF version {v} (this reader takes 1 to 3)"),
                    ));
                }
                seen_ver = true;
            }
            "OBJSENSE" => {
                let l = &cur.next("OBJSENSE")?;
                f.sense = match fields(l, 1, "OBJSENSE")?[0] {
                    "MIN" => Sense::Minimize,
                    "MAX" => Sense::Maximize,
                    w => {
                        return Err(ParseError::new(
                            l.number,
                            K::UnknownKeyword,
                            format!("unknown objective sense `{w}`"),
                        ))
                    }
                };
            }
            "VAR" | "CON" => {
                let seen = if keyword == "VAR" {
                    &mut seen_var
                } else {
                    &mut seen_con
                };
                if std::mem::replace(seen, true) {
                    return Err(ParseError::new(
                        number,
                        K::Syntax,
                        format!("a second {keyword} section (a CBF file has at most one)"),
                    ));
                }
                let l = &cur.next(keyword)?;
                let h = fields(l, 2, keyword)?;
                let (total, blocks) = (
                    size(h[0], l.number, "size", most)?,
                    count(h[1], l.number, "block count")?,
                );
                if blocks > total {
                    return Err(ParseError::new(
                        l.number,
                        K::Count,
                        format!("{keyword} declares {blocks} domains for {total} entries"),
                    ));
                }
                let mut list = Vec::new();
                let mut covered = 0;
                for _ in 0..blocks {
                    let l = &cur.next(keyword)?;
                    let d = fields(l, 2, "a domain line")?;
                    let dom = Domain::parse(l, d[0])?;
                    let dim = size(d[1], l.number, "domain size", most)?;
                    let min = match dom {
                        Domain::RotatedSoc => 2,
                        _ => 1,
                    };
                    if dim < min {
                        return Err(ParseError::new(
                            l.number,
                            K::Count,
                            format!("a {} domain of size {dim}", d[0]),
                        ));
                    }
                    covered += dim;
                    if covered > total {
                        return Err(ParseError::new(
                            l.number,
                            K::Count,
                            format!(
                                "{keyword} domains cover more than the {total} entries declared"
                            ),
                        ));
                    }
                    list.push((dom, dim));
                }
                if covered != total {
                    return Err(ParseError::new(
                        l.number,
                        K::Count,
                        format!(
                            "{keyword} declares {total} entries but its domains cover {covered}"
                        ),
                    ));
                }
                if keyword == "VAR" {
                    f.vars = list;
                    f.nvars = total;
                } else {
                    f.cons = list;
                    f.ncons = total;
                }
            }
            "INT" => {
                let n = entries(&mut cur, "INT")?;
                for _ in 0..n {
                    let l = &cur.next("INT")?;
                    f.integer.push(index(
                        fields(l, 1, "an INT entry")?[0],
                        l,
                        f.nvars,
                        "variable",
                    )?);
                }
            }
            "OBJACOORD" => {
                let n = entries(&mut cur, keyword)?;
                for _ in 0..n {
                    let l = &cur.next(keyword)?;
                    let e = fields(l, 2, "an OBJACOORD entry")?;
                    f.objective
                        .push((index(e[0], l, f.nvars, "variable")?, finite(e[1], l)?));
                }
            }
            "OBJBCOORD" => {
                let l = &cur.next(keyword)?;
                f.objective_constant = finite(fields(l, 1, "OBJBCOORD")?[0], l)?;
            }
            "ACOORD" => {
                let n = entries(&mut cur, keyword)?;
                for _ in 0..n {
                    let l = &cur.next(keyword)?;
                    let e = fields(l, 3, "an ACOORD entry")?;
                    f.a.push((
                        index(e[0], l, f.ncons, "constraint")?,
                        index(e[1], l, f.nvars, "variable")?,
                        finite(e[2], l)?,
                    ));
                }
            }
            "BCOORD" => {
                let n = entries(&mut cur, keyword)?;
                for _ in 0..n {
                    let l = &cur.next(keyword)?;
                    let e = fields(l, 2, "a BCOORD entry")?;
                    f.b.push((index(e[0], l, f.ncons, "constraint")?, finite(e[1], l)?));
                }
            }
            "PSDVAR" | "PSDCON" | "HCOORD" | "DCOORD" | "FCOORD" | "OBJFCOORD" | "POWCONES"
            | "POW*CONES" | "EXPCONES" => {
                return Err(ParseError::new(
                    number,
                    K::Unsupported,
                    format!(
                        "`{keyword}` (semidefinite, power or exponential cones) is not supported"
                    ),
                ));
            }
            other => {
                return Err(ParseError::new(
                    number,
                    K::UnknownKeyword,
                    format!("unknown keyword `{other}`"),
                ))
            }
        }
    }
    if !seen_ver {
        return Err(ParseError::new(0, K::Truncated, "empty file (no VER)"));
    }
    let last = cur.lines.last().map_or(0, |l| l.number);
    build(f).map_err(|e| ParseError::new(last, K::Model, e.to_string()))
}

fn entries(cur: &mut Cursor<'_>, what: &str) -> Result<usize, ParseError> {
    let l = &cur.next(what)?;
    count(fields(l, 1, what)?[0], l.number, "entry count")
}

fn finite(field: &str, line: &Line<'_>) -> Result<f64, ParseError> {
    let v = number(field, line.number, "coefficient")?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ParseError::new(
            line.number,
            K::BadNumber,
            format!("`{field}` is not finite"),
        ))
    }
}

fn build(f: Cbf) -> Result<Model, crate::ModelError> {
    let mut m = Model::new();
    let integer = {
        let mut v = vec![false; f.nvars];
        f.integer.iter().for_each(|&j| v[j] = true);
        v
    };
    let mut var_cones = Vec::new();
    let mut j = 0;
    for &(dom, dim) in &f.vars {
        let (lower, upper) = match dom {
            Domain::NonNeg => (0.0, f64::INFINITY),
            Domain::NonPos => (f64::NEG_INFINITY, 0.0),
            Domain::Zero => (0.0, 0.0),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        if matches!(dom, Domain::Soc | Domain::RotatedSoc) {
            var_cones.push((dom, j, dim));
        }
        for &is_int in &integer[j..j + dim] {
            let kind = if is_int {
                VarKind::Integer
            } else {
                VarKind::Continuous
            };
            m.add_var(VarDef {
                kind,
                lower,
                upper,
                name: None,
                priority: 0,
            })?;
        }
        j += dim;
    }
    let handles: Vec<crate::Var> = m.vars().collect();
    let var = |k: usize| handles[k];
    let mut rows: Vec<LinExpr> = vec![LinExpr::new(); f.ncons];
    for &(i, k, v) in &f.a {
        rows[i].add_term(var(k), v);
    }
    for &(i, v) in &f.b {
        rows[i].add_constant(v);
    }
    let cone = |dom: Domain, g: Vec<LinExpr>| -> Constraint {
        let mut g = g.into_iter();
        match dom {
            Domain::Soc => {
                let t = g.next().expect("a cone has at least one entry");
                Constraint::soc(t, g)
            }
            _ => {
                let u = g.next().expect("a rotated cone has at least two entries");
                let v = g.next().expect("a rotated cone has at least two entries");
                Constraint::rotated_soc(u, v, g)
            }
        }
    };
    let domain_bounds = |k: usize| {
        m.var_def(var(k))
            .map_or((f64::NEG_INFINITY, f64::INFINITY), |d| (d.lower, d.upper))
    };
    let bound_rows = bound_rows(&f.cons, &rows, domain_bounds);
    for (&k, &(lower, upper)) in &bound_rows.bounds {
        m.set_bounds(var(k), lower, upper)?;
    }
    let mut i = 0;
    let mut rows = rows.into_iter().enumerate();
    for &(dom, dim) in &f.cons {
        let block: Vec<(usize, LinExpr)> = rows.by_ref().take(dim).collect();
        match dom {
            Domain::Soc | Domain::RotatedSoc => {
                let mut block: Vec<LinExpr> = block.into_iter().map(|(_, g)| g).collect();
                if block.len() == 1 && dom == Domain::Soc {
                    m.add(block.remove(0).geq(0.0))?;
                } else {
                    m.add(cone(dom, block))?;
                }
            }
            _ => {
                for (r, g) in block {
                    if bound_rows.absorbed.contains(&r) {
                        continue;
                    }
                    let row = match dom {
                        Domain::Free => g.between(f64::NEG_INFINITY, f64::INFINITY),
                        Domain::NonNeg => g.geq(0.0),
                        Domain::NonPos => g.leq(0.0),
                        _ => g.equals(0.0),
                    };
                    m.add(row)?;
                }
            }
        }
        i += dim;
    }
    debug_assert_eq!(i, f.ncons);
    for (dom, start, dim) in var_cones {
        let g: Vec<LinExpr> = (start..start + dim)
            .map(|k| LinExpr::from(var(k)))
            .collect();
        if dim == 1 && dom == Domain::Soc {
            m.add(g[0].clone().geq(0.0))?;
        } else {
            m.add(cone(dom, g))?;
        }
    }
    let mut objective: LinExpr = f.objective.iter().map(|&(k, v)| (var(k), v)).collect();
    objective.add_constant(f.objective_constant);
    m.set_objective(f.sense, objective)?;
    Ok(m)
}

/// Linear rows on a single variable (`±x + b` in `L+`, `L-` or `L=`), which
/// is how CBF writes bounds other than a variable domain's, and the bounds
/// they make. A variable whose rows would leave it an empty interval keeps
/// them as rows, so the model stays what the file says and a solver proves
/// it infeasible.
struct BoundRows {
    /// Per variable: the bounds of its own domain met with its rows'.
    bounds: std::collections::BTreeMap<usize, (f64, f64)>,
    /// The rows taken as bounds.
    absorbed: std::collections::BTreeSet<usize>,
}

fn bound_rows(
    cons: &[(Domain, usize)],
    rows: &[LinExpr],
    domain_bounds: impl Fn(usize) -> (f64, f64),
) -> BoundRows {
    let mut found: std::collections::BTreeMap<usize, (f64, f64, Vec<usize>)> = Default::default();
    let mut r = 0;
    for &(dom, dim) in cons {
        for g in &rows[r..r + dim] {
            if let Some((k, lower, upper)) = single_variable_bound(dom, g) {
                let entry = found.entry(k).or_insert_with(|| {
                    let (l, u) = domain_bounds(k);
                    (l, u, Vec::new())
                });
                entry.0 = entry.0.max(lower);
                entry.1 = entry.1.min(upper);
                entry.2.push(r);
            }
            r += 1;
        }
    }
    let mut out = BoundRows {
        bounds: Default::default(),
        absorbed: Default::default(),
    };
    for (k, (lower, upper, from)) in found {
        if lower <= upper {
            out.bounds.insert(k, (lower, upper));
            out.absorbed.extend(from);
        }
    }
    out
}

/// The bounds `[lower, upper]` on variable `k` that row `g` in `dom` states
/// when `g = a x_k + b` with `a = ±1`.
fn single_variable_bound(dom: Domain, g: &LinExpr) -> Option<(usize, f64, f64)> {
    let terms = g.merged_terms();
    // a coefficient of one keeps the row's violation the bound's
    let [(v, a)] = terms.as_slice() else {
        return None;
    };
    if a.abs() != 1.0 {
        return None;
    }
    let at = -g.constant() / a;
    let (nonneg, nonpos) = match dom {
        Domain::NonNeg => (true, false),
        Domain::NonPos => (false, true),
        Domain::Zero => (true, true),
        _ => return None,
    };
    // a x + b >= 0 is x >= at for a > 0 and x <= at for a < 0
    let (mut lower, mut upper) = (f64::NEG_INFINITY, f64::INFINITY);
    if nonneg {
        if *a > 0.0 {
            lower = at;
        } else {
            upper = at;
        }
    }
    if nonpos {
        if *a > 0.0 {
            upper = upper.min(at);
        } else {
            lower = lower.max(at);
        }
    }
    at.is_finite().then_some((v.index(), lower, upper))
}

/// The most variables or constraint rows a CBF file may declare: sizes are
/// allocated before the entries arrive, so an absurd size would exhaust
/// memory instead of failing with a line number.
pub(crate) const MAX_CBF_SIZE: usize = 1 << 24;

/// Entries a header may declare per byte of the file, beyond
/// [`SIZE_FLOOR`]: a variable or row that no entry mentions costs the file
/// nothing, but real instances mention nearly all of theirs.
const SIZE_PER_BYTE: usize = 64;

/// Entries any header may declare, however short the file.
const SIZE_FLOOR: usize = 4096;

/// A declared size: a count no larger than `most` (at most [`MAX_CBF_SIZE`]).
fn size(field: &str, line: usize, what: &str, most: usize) -> Result<usize, ParseError> {
    let n = count(field, line, what)?;
    if n > most {
        return Err(ParseError::new(
            line,
            K::Count,
            format!(
                "{what} {n} exceeds what the reader takes from a file of this length ({most}; \
                 at most {MAX_CBF_SIZE})"
            ),
        ));
    }
    Ok(n)
}
