//! Names safe for whitespace-separated formats, unique within their kind.

use std::collections::HashSet;

/// Hands out names without whitespace, unique among those handed out.
#[derive(Default)]
pub(crate) struct NameTable {
    taken: HashSet<String>,
}

impl NameTable {
    /// `wanted` with whitespace replaced by `_` (or `fallback` when empty), made unique by a suffix.
    pub(crate) fn claim(&mut self, wanted: Option<&str>, fallback: &str) -> String {
        let base: String = match wanted {
            Some(w) if !w.trim().is_empty() => w
                .chars()
                .map(|c| if c.is_whitespace() { '_' } else { c })
                .collect(),
            _ => fallback.to_string(),
        };
        let mut name = base.clone();
        let mut k = 1;
        while !self.taken.insert(name.clone()) {
            name = format!("{base}_{k}");
            k += 1;
        }
        name
    }
}
