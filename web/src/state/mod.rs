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
    /// The state layer stands on its own: no module of it uses a component, so all of it
    /// is testable natively, without a browser.
    #[test]
    fn no_state_module_uses_a_component() {
        let modules = [
            ("autosave", include_str!("autosave.rs")),
            ("commands", include_str!("commands.rs")),
            ("document", include_str!("document.rs")),
            ("fields", include_str!("fields.rs")),
            ("files", include_str!("files.rs")),
            ("format", include_str!("format.rs")),
            ("history", include_str!("history.rs")),
            ("map_input", include_str!("map_input.rs")),
            ("mission", include_str!("mission.rs")),
            ("missions", include_str!("missions.rs")),
            ("planning", include_str!("planning.rs")),
            ("plots", include_str!("plots.rs")),
            ("policy", include_str!("policy.rs")),
            ("scene", include_str!("scene.rs")),
            ("status", include_str!("status.rs")),
            ("tiles", include_str!("tiles.rs")),
            ("tools", include_str!("tools.rs")),
            ("view", include_str!("view.rs")),
        ];
        for (name, text) in modules {
            assert!(
                !text.contains("crate::ui") && !text.contains("leptos::"),
                "state::{name} uses a component or Leptos"
            );
        }
    }
}
