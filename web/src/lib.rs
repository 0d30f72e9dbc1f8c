//! Sward's web workbench, as two programs built from this library by Trunk: the page
//! (`sward-web`, [`run_page`]) mounts the Leptos application on the `<body>`, and the
//! planning worker (`sward-worker`, `worker::run`) plans in a Web Worker beside it, with
//! the learned policy, so the page's thread stays free while a plan is made.
//!
//! Architecture invariant: the page does not link tract. The worker and the learned
//! policy's runtime come with the `worker` feature (on by default), which Trunk leaves
//! off for the page; the page knows of the policy what the worker reports.

// The shared edge: the clock and JavaScript errors, for the page and the worker.
mod browser;
// The pure state, natively unit-tested (the DOM only at its edges).
mod state;
// The Leptos components.
mod ui;
// The planning worker and the protocol between it and the page.
pub mod worker;

/// Starts the page: mounts the workbench on the document's `<body>`.
pub fn run_page() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(ui::app::App);
}
