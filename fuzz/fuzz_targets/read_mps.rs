//! Fuzzes the Mps reader (and its writer on whatever parses).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| common::check_reader(data, mixcone::io::Format::Mps));
