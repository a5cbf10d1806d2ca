//! One shared shape for the progress lines that long searches print on stderr.

/// A progress line: the algorithm, its counters, the incumbent and bound (in
/// the model's own sense; `None` when there is none yet), the relative gap and
/// the elapsed seconds.
///
/// ```
/// use mixcone_api::progress_line;
///
/// let line = progress_line("oa", &[("iterations", 3)], Some(2.0), Some(1.5), 0.25);
/// assert!(line.starts_with("oa: iterations       3"));
/// assert!(line.contains("gap") && line.contains("25.000%"));
/// ```
pub fn progress_line(
    algorithm: &str,
    counters: &[(&str, u64)],
    incumbent: Option<f64>,
    bound: Option<f64>,
    seconds: f64,
) -> String {
    let show = |v: Option<f64>| match v {
        Some(v) if v.is_finite() => format!("{v:.9}"),
        _ => "-".to_string(),
    };
    let gap = match (incumbent, bound) {
        (Some(i), Some(b)) if i.is_finite() && b.is_finite() => {
            format!("{:.3}%", 100.0 * (i - b).abs() / i.abs().max(1e-9))
        }
        _ => "-".to_string(),
    };
    let counts: Vec<String> = counters
        .iter()
        .map(|(name, n)| format!("{name} {n:>7}"))
        .collect();
    format!(
        "{algorithm}: {}  incumbent {:>16}  bound {:>16}  gap {:>9}  {seconds:>7.1}s",
        counts.join("  "),
        show(incumbent),
        show(bound),
        gap
    )
}
