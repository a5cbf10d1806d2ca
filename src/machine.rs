//! The machine a benchmark ran on, for the header of a results table.

/// The logical cores this process may use and the CPU's model name (from
/// `/proc/cpuinfo`, "an unnamed CPU" where there is none), as
/// `2 cores of AMD EPYC ...`.
///
/// ```
/// let machine = mixcone::machine::describe();
/// assert!(machine.contains(" cores of "));
/// ```
pub fn describe() -> String {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "an unnamed CPU".into());
    format!("{cores} cores of {cpu}")
}
