//! The GeoJSON reader never panics, and what it imports is sound.
#![no_main]
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use sward_core::Instance;

static BASE: OnceLock<Instance> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let base = BASE.get_or_init(|| sward_core_fuzz::seed_instances().remove(1));
    let text = sward_core_fuzz::text_of(data);
    if let Ok(imported) = sward_core::geojson_import::import(&text, base) {
        sward_core_fuzz::exercise(&imported.instance);
    }
});
