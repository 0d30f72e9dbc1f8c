//! The TOP (Chao) reader never panics, and what it imports is sound.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = sward_core_fuzz::text_of(data);
    if let Ok(instance) = sward_core::top::import_top("fuzz", &text) {
        sward_core_fuzz::exercise(&instance);
    }
});
