//! Sward's web workbench: mounts the Leptos application on the page's `<body>`; the
//! learned policy it offers is fetched beside it (see [`policy`]).

mod app;
mod autosave;
mod canvas;
mod document;
mod download;
mod fields;
mod files;
mod format;
mod history;
mod map;
mod mission;
mod panels;
mod planning;
mod plots;
mod policy;
mod results;
mod tools;
mod view;
mod workbench;

fn main() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(app::App);
}
