#![no_main]
//! Fuzzes the Stl reader: any bytes must give a soup or an error, never a panic, and a soup
//! that is read must be structurally valid and survive a write → read round trip.

use egregium_io::{Format, NonFinite, ReadOptions, WriteOptions, read_bytes, write_to};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let opts = ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    };
    if let Ok(loaded) = read_bytes(data, Format::Stl, &opts) {
        loaded.soup.validate().expect("a soup the reader returns is valid");
        let mut out = Vec::new();
        if write_to(&mut out, &loaded.soup, Format::Stl, &WriteOptions::default()).is_ok() {
            read_bytes(&out, Format::Stl, &opts).expect("what the writer wrote reads back");
        }
    }
});
