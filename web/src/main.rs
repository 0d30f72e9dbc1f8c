//! Sward's web workbench: mounts the Leptos application on the page's `<body>`; the
//! learned policy it offers is fetched beside it (see [`policy`]).

mod app;
mod autosave;
mod canvas;
mod document;
mod download;
mod files;
mod format;
mod history;
mod planning;
mod policy;
mod tools;
mod view;

fn main() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(app::App);
}
