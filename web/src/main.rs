//! Sward's web workbench: mounts the Leptos application on the page's `<body>`; the
//! learned policy it offers is fetched beside it (see [`policy`]).

mod app;
mod canvas;
mod download;
mod format;
mod planning;
mod policy;
mod view;

fn main() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(app::App);
}
