//! The page's state as pure data and functions, natively unit-tested, the DOM only at its
//! edges: what the user edits (`document`) and how (`history`, `tools`, `view`, and what
//! the map's input and the page's commands ask: `map_input`, `commands`), how it is kept
//! (`autosave`) and exchanged (`files`, and `missions`: the flight files of a plan),
//! planning runs and their results (`planning`,
//! `mission`, `plots`) and what the map shows of them (`scene`), the learned policy's
//! state (`policy`), the tile background's arithmetic (`tiles`), and the shared
//! formatting and messages (`fields`, `format`, `status`).

pub mod autosave;
pub mod commands;
pub mod document;
pub mod fields;
pub mod files;
pub mod format;
pub mod history;
pub mod map_input;
pub mod mission;
pub mod missions;
pub mod planning;
pub mod plots;
pub mod policy;
pub mod scene;
pub mod status;
pub mod tiles;
pub mod tools;
pub mod view;

#[cfg(test)]
mod tests {
    /// Read from the files (natively only: the browser has no file system).
    #[cfg(not(target_arch = "wasm32"))]
    mod on_disk {
        use std::path::{Path, PathBuf};

        /// Every `.rs` file under `folder`, its subfolders included.
        fn rust_files(folder: &Path) -> Vec<PathBuf> {
            let mut files = Vec::new();
            let entries = std::fs::read_dir(folder)
                .unwrap_or_else(|error| panic!("cannot list {}: {error}", folder.display()));
            for entry in entries {
                let path = entry.expect("a folder entry").path();
                if path.is_dir() {
                    files.extend(rust_files(&path));
                } else if path.extension().is_some_and(|extension| extension == "rs") {
                    files.push(path);
                }
            }
            files
        }

        /// The state layer stands on its own: no module of it uses a component or Leptos, so
        /// all of it is testable natively, without a browser. The modules are the folder's
        /// own listing, so a new one cannot escape the check.
        #[test]
        fn no_state_module_uses_a_component() {
            let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/state");
            let files = rust_files(&folder);
            for path in &files {
                let text = std::fs::read_to_string(path)
                    .unwrap_or_else(|error| panic!("cannot read {}: {error}", path.display()));
                // This file's own tests name what they look for.
                let code = if path.ends_with("state/mod.rs") {
                    text.split("#[cfg(test)]").next().unwrap_or_default()
                } else {
                    text.as_str()
                };
                assert!(
                    !code.contains("crate::ui") && !code.contains("leptos"),
                    "{} uses a component or Leptos",
                    path.display()
                );
            }
            assert!(
                files.iter().any(|path| path.ends_with("state/view.rs")),
                "the listing of {} misses view.rs",
                folder.display()
            );
        }
    }
}
