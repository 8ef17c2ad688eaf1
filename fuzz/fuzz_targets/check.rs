//! `cargo fuzz run check`: scenario texts through the checker, the rendering of its
//! diagnostics, the `--explain` round trip and a short mission (see `../entry.rs`).
#![no_main]

#[path = "../entry.rs"]
mod entry;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // `file "…"` paths start where the seed corpus's map files are.
    let base = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/valid"));
    entry::check_everything(data, base);
});
