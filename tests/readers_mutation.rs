//! Structured mutations of real instances against the CBF, MPS and JSON
//! readers, on the stable toolchain: truncated files, duplicated, dropped
//! and swapped lines, repeated sections, blown-up header counts, numbers
//! replaced by `nan`, `inf`, `1e400`, `2^64` or junk, non-UTF-8 bytes, and
//! deeply nested JSON. Every reader must answer each with a model or a
//! typed error naming a line of the file, without a panic, quickly (no
//! huge allocation: a header may not declare more than its file can hold).
//!
//! The mutations are deterministic (a fixed seed); the whole suite is
//! bounded to well under a minute.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use mixcone::io::{parse, read_model, FileError, Format};

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const BAD_NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e400",
    "18446744073709551616",
    "16777216",
    "4294967296",
    "-1",
    "0x1p3",
    "1..2",
    "",
    "☃",
];

/// One mutation of `text` (lines kept as strings).
fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return String::new();
    }
    let n = lines.len();
    match rng.below(8) {
        0 => {
            // truncate at a byte
            let cut = rng.below(text.len());
            let mut cut = cut;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            return text[..cut].to_string();
        }
        1 => {
            let i = rng.below(n);
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        2 => {
            lines.remove(rng.below(n));
        }
        3 => {
            let (i, j) = (rng.below(n), rng.below(n));
            lines.swap(i, j);
        }
        4 => {
            // repeat a block of lines (a section, or part of one) elsewhere
            let start = rng.below(n);
            let end = (start + 1 + rng.below(8)).min(n);
            let block: Vec<String> = lines[start..end].to_vec();
            let at = rng.below(n);
            for (k, l) in block.into_iter().enumerate() {
                lines.insert(at + k, l);
            }
        }
        _ => {
            // replace a numeric token (or any token) by a bad number
            let i = rng.below(n);
            let mut fields: Vec<String> = lines[i].split_whitespace().map(str::to_string).collect();
            if !fields.is_empty() {
                let numeric: Vec<usize> = (0..fields.len())
                    .filter(|&k| fields[k].parse::<f64>().is_ok())
                    .collect();
                let k = if numeric.is_empty() {
                    rng.below(fields.len())
                } else {
                    numeric[rng.below(numeric.len())]
                };
                fields[k] = BAD_NUMBERS[rng.below(BAD_NUMBERS.len())].to_string();
                lines[i] = fields.join(" ");
            }
        }
    }
    lines.join("\n") + "\n"
}

/// Runs one reader on `text`: it must not panic, must finish quickly, and
/// an error must name a line within the file (0 for the file as a whole).
fn check(text: &str, format: Format, what: &str) {
    let lines = text.lines().count() + 1;
    let clock = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(|| parse(text, format)));
    let elapsed = clock.elapsed();
    let result = outcome.unwrap_or_else(|_| panic!("{what}: the reader panicked on:\n{text}"));
    assert!(
        elapsed < Duration::from_secs(2),
        "{what}: {elapsed:?} on a {}-byte file",
        text.len()
    );
    if let Err(e) = result {
        assert!(e.line <= lines, "{what}: line {} of {lines}: {e}", e.line);
        assert!(!e.message.is_empty(), "{what}: an error without a message");
    }
}

fn instances(ext: &str) -> Vec<(String, String)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/instances");
    let mut out = Vec::new();
    for sub in ["cblib", "sos"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == ext))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            out.push((f.file_name().unwrap().to_string_lossy().into_owned(), text));
        }
    }
    out
}

/// Mutations per instance file, chosen so that the suite stays short.
const MUTATIONS: usize = 60;

#[test]
fn mutated_cbf_files_never_panic_and_name_their_line() {
    let mut rng = Rng(0xCBF);
    for (name, text) in instances("cbf") {
        for k in 0..MUTATIONS {
            let mut m = mutate(&text, &mut rng);
            if k % 3 == 0 {
                m = mutate(&m, &mut rng);
            }
            check(&m, Format::Cbf, &format!("{name} #{k}"));
        }
    }
}

#[test]
fn mutated_mps_files_never_panic_and_name_their_line() {
    let mut rng = Rng(0x3395);
    for (name, text) in instances("mps") {
        for k in 0..MUTATIONS {
            let mut m = mutate(&text, &mut rng);
            if k % 3 == 0 {
                m = mutate(&m, &mut rng);
            }
            check(&m, Format::Mps, &format!("{name} #{k}"));
        }
    }
}

/// JSON models from the instances (written by the library itself), mutated
/// line by line and in their nesting.
#[test]
fn mutated_json_models_never_panic_and_name_their_line() {
    let mut rng = Rng(0x15);
    for (name, text) in instances("cbf").into_iter().take(4) {
        let model = parse(&text, Format::Cbf).unwrap();
        let json = model.to_json();
        for k in 0..MUTATIONS {
            let m = mutate(&json, &mut rng);
            check(&m, Format::Json, &format!("{name}.json #{k}"));
        }
    }
    // nesting far deeper than any model: refused, never a stack overflow
    for depth in [64, 4096, 100_000] {
        let deep = "[".repeat(depth) + &"]".repeat(depth);
        check(&deep, Format::Json, &format!("depth {depth}"));
        let objects = "{\"a\":".repeat(depth) + "1" + &"}".repeat(depth);
        check(&objects, Format::Json, &format!("object depth {depth}"));
    }
}

/// Bytes that are not UTF-8: a typed error naming the line, from every reader.
#[test]
fn non_utf8_files_are_refused_at_their_line() {
    let dir = std::env::temp_dir().join(format!("mixcone-mutation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["cbf", "mps", "json"] {
        let path = dir.join(format!("bad.{ext}"));
        std::fs::write(&path, b"first line\nsecond \xff\xfe line\n").unwrap();
        match read_model(&path) {
            Err(FileError::Parse { error, .. }) => assert_eq!(error.line, 2, "{ext}: {error}"),
            other => panic!("{ext}: {:?}", other.map(|m| m.num_vars())),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
