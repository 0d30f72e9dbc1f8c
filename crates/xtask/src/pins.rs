//! The wasm32 dependency graphs, checked before anything compiles: the page links no
//! tract, and the page and the worker resolve every dependency they share with the same
//! features (the pins of `web/pins`), so that Trunk's worker build reuses what the
//! browser tests' build and the page's build compiled.

use std::collections::{BTreeMap, BTreeSet};

use anyhow::{bail, Context, Result};

use crate::process::{cargo, root};

/// The shared packages whose features may differ, and why: the worker's own crate and the
/// policy are built with the learned runtime (tract) only in the worker; the page turns
/// on far more of the DOM's API than the worker, and the worker's small web-sys
/// compiles in seconds.
const MAY_DIFFER: [&str; 3] = ["sward-worker", "sward-policy", "web-sys"];

/// The host package whose features the pins' `[build-dependencies]` hold alike: the root
/// of every derive both builds run (a feature of its differs, and serde_derive, serde
/// and all above them compile twice).
const HOST_ROOT: &str = "proc-macro2";

/// Each package of one resolution (name and version) and the features it is built with.
type Resolution = BTreeMap<String, BTreeSet<String>>;

/// Fails when the page links tract, or when the page and the worker build a shared
/// dependency with different features.
pub fn check() -> Result<()> {
    let page = resolve("sward-web", "normal,no-proc-macro")?;
    if let Some(tract) = page.keys().find(|package| package.starts_with("tract")) {
        bail!("the page (sward-web) links tract: {tract}");
    }
    if !page.keys().any(|package| package.starts_with("leptos ")) {
        bail!("cargo tree of the page lists no leptos: the check looks at the wrong graph");
    }
    let worker = resolve("sward-worker", "normal,no-proc-macro")?;
    let mut differ = differences(&page, &worker);
    let host = |package: &str| resolve(package, "normal,build").map(|r| only(r, HOST_ROOT));
    differ.extend(differences(&host("sward-web")?, &host("sward-worker")?));
    if !differ.is_empty() {
        for line in &differ {
            eprintln!("xtask: {line}");
        }
        bail!(
            "the page and the worker resolve {} shared dependencies with different features: \
             pin their union in web/pins/Cargo.toml, or the worker's build compiles them again",
            differ.len()
        );
    }
    eprintln!(
        "xtask: the page links no tract, and it shares {} wasm32 dependencies with the \
         worker, each with the same features",
        page.keys()
            .filter(|package| worker.contains_key(*package))
            .count()
    );
    Ok(())
}

/// The resolution of `package` for wasm32 along `edges` (`cargo tree -e`).
fn resolve(package: &str, edges: &str) -> Result<Resolution> {
    let out = cargo()
        .current_dir(root())
        .args(["tree", "-p", package, "--target", "wasm32-unknown-unknown"])
        .args(["-e", edges, "--prefix", "none", "--no-dedupe"])
        .args(["--format", "{p}|{f}"])
        .output()
        .context("running cargo tree")?;
    if !out.status.success() {
        bail!(
            "cargo tree -p {package} failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(parse_tree(&String::from_utf8_lossy(&out.stdout)))
}

/// The packages and features of `cargo tree --format '{p}|{f}'`'s lines.
fn parse_tree(text: &str) -> Resolution {
    let mut resolution = Resolution::new();
    for line in text.lines() {
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        // "(*)" marks a package printed before, "(proc-macro)" a compiler-side one.
        let package = package
            .trim()
            .trim_end_matches("(*)")
            .trim_end_matches("(proc-macro)")
            .trim()
            .to_string();
        let features = features.trim().trim_end_matches("(*)").trim().to_string();
        resolution.entry(package).or_default().insert(features);
    }
    resolution
}

/// `resolution` kept to the versions of the package named `name`.
fn only(resolution: Resolution, name: &str) -> Resolution {
    let prefix = format!("{name} v");
    resolution
        .into_iter()
        .filter(|(package, _)| package.starts_with(&prefix))
        .collect()
}

/// One line for each package of both resolutions (but [`MAY_DIFFER`]) built with other
/// features in each.
fn differences(page: &Resolution, worker: &Resolution) -> Vec<String> {
    page.iter()
        .filter(|(package, _)| {
            let name = package.split(' ').next().unwrap_or_default();
            !MAY_DIFFER.contains(&name)
        })
        .filter_map(|(package, in_page)| {
            let in_worker = worker.get(package)?;
            (in_page != in_worker).then(|| {
                format!("{package}: the page's features {in_page:?}, the worker's {in_worker:?}")
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What cargo tree prints, marks and all.
    const TREE: &str = "sward-web v0.1.0 (/w/web)|\n\
                        serde v1.0.230|default,derive,rc,std\n\
                        serde v1.0.230|default,derive,rc,std (*)\n\
                        serde_derive v1.0.230 (proc-macro)|default\n\
                        web-sys v0.3.107|Window,default,std\n";

    #[test]
    fn the_tree_lines_give_each_package_its_features_without_the_marks() {
        let resolution = parse_tree(TREE);
        assert_eq!(resolution.len(), 4);
        assert_eq!(
            resolution["serde v1.0.230"],
            BTreeSet::from(["default,derive,rc,std".to_string()])
        );
        assert!(resolution.contains_key("serde_derive v1.0.230"));
    }

    #[test]
    fn a_shared_package_with_other_features_is_named_and_web_sys_is_allowed() {
        let page = parse_tree(TREE);
        let worker = parse_tree(
            "serde v1.0.230|default,derive,std\nweb-sys v0.3.107|default,std\nzip v2.0.0|\n",
        );
        let lines = differences(&page, &worker);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(lines[0].starts_with("serde v1.0.230: "), "{}", lines[0]);
        assert!(differences(&page, &page).is_empty());
    }

    #[test]
    fn only_keeps_the_named_package_not_its_namesakes() {
        let resolution =
            parse_tree("proc-macro2 v1.0.107|default\nproc-macro2-diagnostics v0.10.1|\n");
        assert_eq!(only(resolution, "proc-macro2").len(), 1);
    }
}
