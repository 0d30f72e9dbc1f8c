//! `sward import-top`: a Chao team-orienteering file as a `sward-instance/1`.

use anyhow::{Context, Result};

use crate::io::{read_text, write_text};

#[derive(clap::Args, Debug)]
pub struct Args {
    file: String,
    /// Instance name (default: the file's stem).
    #[arg(long)]
    name: Option<String>,
    #[arg(short, long, default_value = "-")]
    output: String,
}

pub fn run(args: Args) -> Result<()> {
    let file = &args.file;
    let text = read_text(file)?;
    let name = args.name.unwrap_or_else(|| {
        std::path::Path::new(file)
            .file_stem()
            .and_then(|s| s.to_str())
            .map(|s| s.trim_end_matches(".txt").to_string())
            .unwrap_or_else(|| "top".to_string())
    });
    let instance =
        sward_core::top::import_top(&name, &text).with_context(|| format!("TOP file {file}"))?;
    write_text(&args.output, &instance.to_json())
}
