//! Embeds the shipped learned models: every `.onnx` file under `web/assets/policy/`, in a
//! table keyed by its path under `web/assets/` (the paths a model's description in
//! `sward_policy::learned` gives), so that no list of the models' files is kept here.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The `.onnx` files below `dir`, sorted.
fn graphs(dir: &Path, found: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            graphs(&path, found)?;
        } else if path.extension().is_some_and(|e| e == "onnx") {
            found.push(path);
        }
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../web/assets");
    let root = assets.join("policy");
    // A directory is scanned whole: a graph added, changed or removed reruns this.
    println!("cargo:rerun-if-changed={}", root.display());
    let mut found = Vec::new();
    graphs(&root, &mut found)?;
    let mut table = String::from("&[\n");
    for path in found {
        let key = path
            .strip_prefix(&assets)?
            .components()
            .map(|c| c.as_os_str().to_string_lossy())
            .collect::<Vec<_>>()
            .join("/");
        let absolute = path.canonicalize()?;
        writeln!(table, "    ({key:?}, include_bytes!({absolute:?})),")?;
    }
    table.push(']');
    let out = PathBuf::from(std::env::var("OUT_DIR")?).join("shipped.rs");
    std::fs::write(out, table)?;
    Ok(())
}
