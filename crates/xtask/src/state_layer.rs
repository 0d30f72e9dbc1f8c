//! The page's state layer stands on its own: no module under `web/src/state` names a
//! component (`crate::ui`) or Leptos, so all of it is testable without a page. The
//! modules are the folder's own listing, so a new one cannot escape the check.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// The state layer's folder, relative to the workspace root.
const STATE: &str = "web/src/state";

/// What a state module must not name: the components' modules and the UI framework.
const FORBIDDEN: [&str; 2] = ["crate::ui", "leptos"];

/// Fails naming each state module that uses a component or Leptos.
pub fn check() -> Result<()> {
    let folder = crate::process::root().join(STATE);
    let files = rust_files(&folder)?;
    if !files.iter().any(|path| path.ends_with("view.rs")) {
        bail!(
            "the listing of {} misses view.rs: the check looks at the wrong folder",
            folder.display()
        );
    }
    let mut offenders = Vec::new();
    for path in &files {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        offenders
            .extend(names_forbidden(&text).map(|what| format!("{} names {what}", path.display())));
    }
    if !offenders.is_empty() {
        for line in &offenders {
            eprintln!("xtask: {line}");
        }
        bail!(
            "{} state modules use a component or Leptos: the state layer must stand apart",
            offenders.len()
        );
    }
    eprintln!(
        "xtask: none of the {} state modules names a component or Leptos",
        files.len()
    );
    Ok(())
}

/// The first forbidden name `text` holds, if any.
fn names_forbidden(text: &str) -> Option<&'static str> {
    FORBIDDEN.into_iter().find(|name| text.contains(name))
}

/// Every `.rs` file under `folder`, its subfolders included, in a stable order.
fn rust_files(folder: &Path) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let entries =
        std::fs::read_dir(folder).with_context(|| format!("listing {}", folder.display()))?;
    for entry in entries {
        let path = entry
            .with_context(|| format!("listing {}", folder.display()))?
            .path();
        if path.is_dir() {
            files.extend(rust_files(&path)?);
        } else if path.extension().is_some_and(|extension| extension == "rs") {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_module_naming_leptos_or_a_component_is_refused() {
        assert_eq!(names_forbidden("use leptos::prelude::*;"), Some("leptos"));
        assert_eq!(
            names_forbidden("use crate::ui::map::MapPanel;"),
            Some("crate::ui")
        );
        assert_eq!(names_forbidden("use crate::state::view::View;"), None);
    }

    #[test]
    fn the_listing_reaches_into_subfolders() {
        let folder = std::env::temp_dir().join(format!("sward-state-layer-{}", std::process::id()));
        std::fs::create_dir_all(folder.join("inner")).unwrap();
        std::fs::write(folder.join("a.rs"), "").unwrap();
        std::fs::write(folder.join("inner/b.rs"), "").unwrap();
        std::fs::write(folder.join("notes.md"), "").unwrap();
        let files = rust_files(&folder).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
        assert_eq!(files, [folder.join("a.rs"), folder.join("inner/b.rs")]);
    }

    #[test]
    fn the_real_state_layer_passes() {
        check().unwrap();
    }
}
