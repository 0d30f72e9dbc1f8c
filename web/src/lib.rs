//! Sward's web workbench, the page (`sward-web`, [`run_page`]): mounts the Leptos
//! application on the `<body>`. The planning worker beside it is the `sward-worker`
//! crate (`web/worker`), whose protocol, planning rules and clock the page links.
//!
//! Architecture invariant: the page does not link tract. It links `sward-worker` without
//! its `runtime` feature; the page knows of the learned models what the worker reports.

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]
// Tests sum what they check; the page itself computes no metric (web/clippy.toml).
#![cfg_attr(test, allow(clippy::disallowed_methods))]

// The pure state, natively unit-tested (the DOM only at its edges).
mod state;
// The Leptos components.
mod ui;

/// Starts the page: mounts the workbench on the document's `<body>`.
pub fn run_page() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(ui::app::App);
}
