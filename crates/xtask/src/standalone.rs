//! The repository stands alone: no tracked file names the folder that once lay beside
//! the checkout (the specification and benchmark files it came from), since a clone
//! anywhere else has nothing there.

use std::process::Command;

use anyhow::{bail, Context, Result};

/// The folder named, spelled in halves so that this file does not name it.
fn beside() -> String {
    ["..", "shared"].join("/")
}

/// Fails with each line of a tracked text file (Cargo.lock and binary files aside) that
/// names the folder beside the checkout.
pub fn check() -> Result<()> {
    let root = crate::process::root();
    let out = Command::new("git")
        .current_dir(&root)
        .args(["ls-files", "-z"])
        .output()
        .context("running git ls-files")?;
    if !out.status.success() {
        bail!(
            "git ls-files failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let listing = String::from_utf8_lossy(&out.stdout);
    let mut lines = Vec::new();
    let mut files = 0;
    for path in listing.split('\0').filter(|p| !p.is_empty()) {
        // A tracked file deleted in the working tree names nothing.
        if let Ok(bytes) = std::fs::read(root.join(path)) {
            files += 1;
            lines.extend(lines_naming(path, &bytes));
        }
    }
    if !lines.is_empty() {
        for line in &lines {
            eprintln!("xtask: {line}");
        }
        bail!(
            "{} lines of tracked files name {}, which a clone elsewhere does not have",
            lines.len(),
            beside()
        );
    }
    eprintln!(
        "xtask: none of the {files} tracked files names {}",
        beside()
    );
    Ok(())
}

/// The lines of one file that name the folder beside the checkout, as `path:line: text`;
/// none for Cargo.lock or a binary file.
fn lines_naming(path: &str, bytes: &[u8]) -> Vec<String> {
    let name = path.rsplit('/').next().unwrap_or(path);
    if name == "Cargo.lock" || bytes.contains(&0) {
        return Vec::new();
    }
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Vec::new();
    };
    let needle = beside();
    text.lines()
        .enumerate()
        .filter(|(_, line)| line.contains(&needle))
        .map(|(n, line)| format!("{path}:{}: {}", n + 1, line.trim()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_text_file_naming_the_folder_is_found_by_line() {
        let text = format!("# Title\nsee {}/spec/FORMAT.md\nend\n", beside());
        assert_eq!(
            lines_naming("docs/a.md", text.as_bytes()),
            [format!("docs/a.md:2: see {}/spec/FORMAT.md", beside())]
        );
        assert!(lines_naming("docs/b.md", b"nothing here\n").is_empty());
    }

    #[test]
    fn the_lock_file_and_binary_files_are_skipped() {
        let text = format!("source = \"{}\"\n", beside());
        assert!(lines_naming("Cargo.lock", text.as_bytes()).is_empty());
        let mut binary = text.into_bytes();
        binary.push(0);
        assert!(lines_naming("assets/model.onnx", &binary).is_empty());
    }
}
