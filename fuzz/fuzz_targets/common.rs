//! What every reader target checks: any input either parses or gets a typed
//! error (never a panic), and a model that parsed writes back in the same
//! format and parses again to a model with the same counts.

use mixcone::io::{parse, to_text, Format};
use mixcone::EncodingOptions;

pub fn check_reader(data: &[u8], format: Format) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(model) = parse(text, format) else {
        return;
    };
    let Ok(written) = to_text(&model, format, &EncodingOptions::default()) else {
        return;
    };
    let again = parse(&written, format)
        .unwrap_or_else(|e| panic!("a written model does not read back: {e}\n{written}"));
    assert_eq!(
        model.stats(),
        again.stats(),
        "a round trip changed the model's counts:\n{written}"
    );
}
