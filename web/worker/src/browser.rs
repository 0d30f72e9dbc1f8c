//! Small reads of the browser that the page and the worker share: the millisecond clock
//! and a JavaScript error as text.

use wasm_bindgen::{JsCast, JsValue};
use web_sys::WorkerGlobalScope;

/// Milliseconds from the high-resolution clock of the page or the worker this runs in
/// (the coarser `Date.now()` where there is none).
pub fn now_ms() -> f64 {
    let performance = match web_sys::window() {
        Some(window) => window.performance(),
        None => js_sys::global()
            .dyn_into::<WorkerGlobalScope>()
            .ok()
            .and_then(|scope| scope.performance()),
    };
    performance.map_or_else(js_sys::Date::now, |performance| performance.now())
}

/// A JavaScript error as one line: its message, or the string thrown; a value that says
/// nothing is "the browser refused".
pub fn describe(error: &JsValue) -> String {
    error
        .dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| error.as_string())
        .unwrap_or_else(|| "the browser refused".to_string())
}
