//! The instance reader never panics, and what it accepts is sound.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(loaded) = sward_core::Instance::from_json(&sward_core_fuzz::text_of(data)) {
        sward_core_fuzz::exercise(&loaded.instance);
    }
});
