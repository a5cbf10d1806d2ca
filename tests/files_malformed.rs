//! Malformed MPS and CBF input: every section, each error with its kind and line.

use mixcone::io::{parse, read_model, Format, ParseErrorKind as K};

fn mps_err(text: &str) -> (K, usize) {
    let e = parse(text, Format::Mps).unwrap_err();
    (e.kind, e.line)
}

fn cbf_err(text: &str) -> (K, usize) {
    let e = parse(text, Format::Cbf).unwrap_err();
    (e.kind, e.line)
}

const MPS: &str = "NAME t
ROWS
 N obj
 L c1
COLUMNS
    x obj 1 c1 2
RHS
    rhs c1 4
BOUNDS
 UP bnd x 3
ENDATA
";

#[test]
fn a_good_mps_file_reads() {
    let m = parse(MPS, Format::Mps).unwrap();
    assert_eq!(m.num_vars(), 1);
    assert_eq!(m.num_constraints(), 1);
}

#[test]
fn mps_errors_name_kind_and_line() {
    // truncated: no ENDATA
    assert_eq!(mps_err(&MPS.replace("ENDATA\n", "")), (K::Truncated, 10));
    // unknown section
    assert_eq!(
        mps_err(&MPS.replace("BOUNDS", "BOUNDZ")),
        (K::UnknownKeyword, 9)
    );
    // unknown row type
    assert_eq!(
        mps_err(&MPS.replace(" L c1", " Q c1")),
        (K::UnknownKeyword, 4)
    );
    // duplicate row
    assert_eq!(mps_err(&MPS.replace(" L c1", " L c1\n L c1")), (K::Name, 5));
    // bad number in COLUMNS
    assert_eq!(mps_err(&MPS.replace("c1 2", "c1 two")), (K::BadNumber, 6));
    // unknown row in COLUMNS, RHS, RANGES
    assert_eq!(
        mps_err(&MPS.replace("obj 1 c1 2", "obj 1 c9 2")),
        (K::Name, 6)
    );
    assert_eq!(mps_err(&MPS.replace("rhs c1 4", "rhs c9 4")), (K::Name, 8));
    assert_eq!(
        mps_err(&MPS.replace("BOUNDS", "RANGES\n    rng c9 1\nBOUNDS")),
        (K::Name, 10)
    );
    // wrong field counts
    assert_eq!(
        mps_err(&MPS.replace("obj 1 c1 2", "obj 1 c1")),
        (K::Syntax, 6)
    );
    assert_eq!(
        mps_err(&MPS.replace("rhs c1 4", "rhs c1 4 c1 5 6")),
        (K::Syntax, 8)
    );
    // unknown column and unknown bound type in BOUNDS
    assert_eq!(
        mps_err(&MPS.replace("UP bnd x 3", "UP bnd y 3")),
        (K::Name, 10)
    );
    assert_eq!(
        mps_err(&MPS.replace("UP bnd x 3", "XX bnd x 3")),
        (K::UnknownKeyword, 10)
    );
    assert_eq!(
        mps_err(&MPS.replace("UP bnd x 3", "UP bnd x NaN")),
        (K::BadNumber, 10)
    );
    // bounds that cross: the line of the bound
    assert_eq!(
        mps_err(&MPS.replace("UP bnd x 3", "LO bnd x 5\n UP bnd x 3")),
        (K::Model, 11)
    );
    // SOS: member before header, unknown member, repeated member
    assert_eq!(
        mps_err(&MPS.replace("ENDATA", "SOS\n    x 1\nENDATA")),
        (K::Syntax, 12)
    );
    assert_eq!(
        mps_err(&MPS.replace("ENDATA", "SOS\n S1 SOS s\n    y 1\nENDATA")),
        (K::Name, 13)
    );
    assert_eq!(
        mps_err(&MPS.replace("ENDATA", "SOS\n S1 SOS s\n    x 1\n    x 2\nENDATA")),
        (K::Model, 12)
    );
    // content after ENDATA, data before the first section
    assert_eq!(mps_err(&format!("{MPS}ROWS\n")), (K::Syntax, 12));
    assert_eq!(mps_err(&format!("   x obj 1\n{MPS}")), (K::Syntax, 1));
    // unknown marker
    assert_eq!(
        mps_err(&MPS.replace("COLUMNS\n", "COLUMNS\n    M 'MARKER' 'INTWHAT'\n")),
        (K::UnknownKeyword, 6)
    );
}

const CBF: &str = "VER
3
OBJSENSE
MIN
VAR
3 2
L+ 1
Q 2
INT
1
0
CON
1 1
L- 1
OBJACOORD
1
0 1
ACOORD
2
0 0 1
0 1 1
BCOORD
1
0 -4
";

#[test]
fn a_good_cbf_file_reads() {
    let m = parse(CBF, Format::Cbf).unwrap();
    assert_eq!(m.num_vars(), 3);
    assert_eq!(m.stats().cones, 1);
}

#[test]
fn cbf_errors_name_kind_and_line() {
    // wrong counts: domains cover 3 of 4
    assert_eq!(cbf_err(&CBF.replace("3 2\nL+", "4 2\nL+")), (K::Count, 6));
    // a count larger than the entries: the next keyword is read as an entry
    assert_eq!(
        cbf_err(&CBF.replace("ACOORD\n2", "ACOORD\n5")),
        (K::Syntax, 22)
    );
    // truncated inside ACOORD
    let cut = &CBF[..CBF.find("0 1 1\n").unwrap()];
    assert_eq!(cbf_err(cut), (K::Truncated, 20));
    // bad numbers
    assert_eq!(
        cbf_err(&CBF.replace("0 1 1\n", "0 1 x\n")),
        (K::BadNumber, 21)
    );
    assert_eq!(cbf_err(&CBF.replace("0 -4", "0 inf")), (K::BadNumber, 24));
    assert_eq!(
        cbf_err(&CBF.replace("INT\n1", "INT\none")),
        (K::BadNumber, 10)
    );
    // unknown keyword and domain
    assert_eq!(
        cbf_err(&CBF.replace("BCOORD", "BCOORDS")),
        (K::UnknownKeyword, 22)
    );
    assert_eq!(
        cbf_err(&CBF.replace("L- 1", "L* 1")),
        (K::UnknownKeyword, 14)
    );
    // out-of-range indices
    assert_eq!(cbf_err(&CBF.replace("0 1 1\n", "0 7 1\n")), (K::Index, 21));
    assert_eq!(cbf_err(&CBF.replace("0 1 1\n", "3 1 1\n")), (K::Index, 21));
    assert_eq!(
        cbf_err(&CBF.replace("INT\n1\n0", "INT\n1\n3")),
        (K::Index, 11)
    );
    // a declared size beyond the reader's limit (found by the read_cbf fuzz
    // target: it used to be allocated before any entry arrived)
    let huge = "VER\n3\nVAR\n1000000000000 1\nF 1000000000000\n";
    assert_eq!(cbf_err(huge), (K::Count, 4));
    let huge_domain = "VER\n3\nVAR\n1 1\nF 99999999999999\n";
    assert_eq!(cbf_err(huge_domain), (K::Count, 5));
    // unsupported: PSD, power and exponential cones, version 4
    assert_eq!(
        cbf_err(&format!("{CBF}PSDVAR\n1\n2\n")),
        (K::Unsupported, 25)
    );
    assert_eq!(cbf_err(&CBF.replace("L- 1", "EXP 1")), (K::Unsupported, 14));
    assert_eq!(
        cbf_err(&CBF.replace("L- 1", "@0:POW 1")),
        (K::Unsupported, 14)
    );
    assert_eq!(
        cbf_err(&CBF.replace("VER\n3", "VER\n4")),
        (K::Unsupported, 2)
    );
    // the first keyword must be VER; an empty file is truncated
    assert_eq!(cbf_err(&CBF.replace("VER\n3\n", "")).0, K::Syntax);
    assert_eq!(cbf_err("# only a comment\n").0, K::Truncated);
    // a rotated cone of size 1
    assert_eq!(cbf_err(&CBF.replace("L- 1", "QR 1")), (K::Count, 14));
}

#[test]
fn file_errors_name_the_file_and_line() {
    let dir = std::env::temp_dir().join(format!("mixcone-malformed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.mps");
    std::fs::write(&path, MPS.replace("c1 2", "c1 two")).unwrap();
    let e = read_model(&path).unwrap_err();
    assert_eq!(e.line(), Some(6));
    assert!(
        e.to_string().starts_with(&format!("{}:6:", path.display())),
        "{e}"
    );
    let e = read_model(dir.join("model.txt")).unwrap_err();
    assert!(e.to_string().contains("unknown model format"), "{e}");
    let e = read_model(dir.join("missing.cbf")).unwrap_err();
    assert!(e.to_string().contains("missing.cbf"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A second VAR or CON section with fewer entries, after entries that refer
/// to the first, is refused at its line (it once indexed past the end).
#[test]
fn repeated_cbf_sections_are_refused_at_their_line() {
    let one_per_line = |s: &str| s.split(" / ").collect::<Vec<_>>().join("\n") + "\n";
    let var_again = one_per_line("VER / 3 / VAR / 2 1 / F 2 / INT / 1 / 1 / VAR / 1 1 / F 1");
    assert_eq!(cbf_err(&var_again), (K::Syntax, 9));
    for entries in [
        "OBJACOORD / 1 / 1 2.0",
        "ACOORD / 1 / 1 1 2.0",
        "BCOORD / 1 / 1 2.0",
    ] {
        let text = one_per_line(&format!(
            "VER / 3 / VAR / 2 1 / F 2 / CON / 2 1 / L+ 2 / {entries} / CON / 1 1 / L+ 1"
        ));
        let (kind, _) = cbf_err(&text);
        assert_eq!(kind, K::Syntax, "{entries}");
    }
}

/// A header may not declare more than a file of its length can describe:
/// a 32-byte file asking for 2^24 variables or rows fails at once, with
/// its line, instead of allocating gigabytes.
#[test]
fn a_tiny_cbf_file_cannot_declare_millions_of_entries() {
    for section in ["VAR", "CON"] {
        let text = format!("VER\n3\n{section}\n16777216 1\nF 16777216\n");
        let clock = std::time::Instant::now();
        assert_eq!(cbf_err(&text), (K::Count, 4), "{section}");
        assert!(clock.elapsed().as_secs_f64() < 1.0);
    }
    // more domains than entries, and domains past the declared size
    assert_eq!(cbf_err("VER\n3\nVAR\n1 3\nF 1\nF 1\nF 1\n"), (K::Count, 4));
    assert_eq!(cbf_err("VER\n3\nVAR\n2 2\nF 2\nF 1\n"), (K::Count, 6));
}

#[test]
fn malformed_indicators_name_kind_and_line() {
    let with = |section: &str| MPS.replace("ENDATA", &format!("INDICATORS\n{section}\nENDATA"));
    let bin = MPS
        .replace("    x obj 1 c1 2", "    x obj 1 c1 2\n    b obj 1")
        .replace(" UP bnd x 3", " UP bnd x 3\n BV bnd b");
    let bin_with = |section: &str| bin.replace("ENDATA", &format!("INDICATORS\n{section}\nENDATA"));
    assert!(parse(&bin_with(" IF c1 b 0"), Format::Mps).is_ok());
    assert_eq!(mps_err(&bin_with(" IF c1 b")), (K::Syntax, 14));
    assert_eq!(mps_err(&bin_with(" IF c9 b 1")), (K::Name, 14));
    assert_eq!(mps_err(&bin_with(" IF obj b 1")), (K::Model, 14));
    assert_eq!(mps_err(&bin_with(" IF c1 b 2")), (K::BadNumber, 14));
    assert_eq!(mps_err(&bin_with(" IF c1 b 1\n IF c1 b 0")), (K::Name, 15));
    // x is continuous in [0, 3]: no indicator's switch
    assert_eq!(mps_err(&with(" IF c1 x 1")), (K::Model, 12));
}
