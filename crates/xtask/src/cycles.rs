//! `cargo xtask cycles`: the import circles between the files of each crate. File A
//! depends on file B when A names an item that B defines: in a private `use`, or in a
//! path in code or in a macro's tokens (`crate::`, `super::`, `self::`, a child module's
//! name, or a name the module imported). `mod` declarations are no dependency, nor are
//! re-exports (`pub use`, `pub(crate) use`), which are followed to the file that defines
//! the name; a re-exported name that its own file uses is. `#[cfg(test)]` code is left
//! out: tests may reach anywhere. Every strongly connected component of more than one
//! file is a circle, reported with one named item for each of its edges.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use proc_macro2::{TokenStream, TokenTree};
use syn::visit::Visit;

/// The folders holding crates whose `src/` is checked: each folder of `crates/`, plus
/// these.
const MORE_CRATES: &[&str] = &["web", "web/worker"];

/// Far more than any chain of re-exports: a loop of globs or re-exports ends here.
const MAX_DEPTH: u32 = 8;

/// `cargo xtask cycles`: reports the circles of every crate and fails when there is one.
pub fn main() -> Result<()> {
    let root = crate::process::root();
    let mut circles = Vec::new();
    let mut files = 0;
    let roots = crate_roots(&root)?;
    for crate_root in &roots {
        let read = |path: &Path| std::fs::read_to_string(path).ok();
        let graph = Graph::load(crate_root, &read)?;
        files += graph.files.len();
        let label = crate_root
            .strip_prefix(&root)
            .unwrap_or(crate_root)
            .display()
            .to_string();
        for circle in graph.circles() {
            circles.push(format!("{label}: {circle}"));
        }
    }
    if !circles.is_empty() {
        for circle in &circles {
            eprintln!("xtask: import circle in {circle}");
        }
        bail!(
            "{} import circles between files of a crate (each file above names an item of the next)",
            circles.len()
        );
    }
    eprintln!(
        "xtask: no import circles between the {files} files of {} crate roots",
        roots.len()
    );
    Ok(())
}

/// The root files (`src/lib.rs`, `src/main.rs`, `src/bin/*.rs`) of every checked crate.
fn crate_roots(root: &Path) -> Result<Vec<PathBuf>> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .context("listing crates/")?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|dir| dir.join("Cargo.toml").is_file())
        .collect();
    dirs.sort();
    dirs.extend(MORE_CRATES.iter().map(|dir| root.join(dir)));
    let mut roots = Vec::new();
    for dir in dirs {
        let src = dir.join("src");
        for name in ["lib.rs", "main.rs"] {
            if src.join(name).is_file() {
                roots.push(src.join(name));
            }
        }
        if let Ok(bins) = std::fs::read_dir(src.join("bin")) {
            let mut bins: Vec<PathBuf> = bins
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .filter(|path| path.extension().is_some_and(|e| e == "rs"))
                .collect();
            bins.sort();
            roots.extend(bins);
        }
    }
    if roots.is_empty() {
        bail!("no crate roots found under {}", root.display());
    }
    Ok(roots)
}

/// One module of a crate: an inline `mod x { .. }` lives in its parent's file.
#[derive(Default)]
struct Module {
    file: usize,
    parent: Option<usize>,
    children: BTreeMap<String, usize>,
    /// The items it defines (functions, types, traits, constants, macros...).
    items: BTreeSet<String>,
    /// The names its `use` items bind, private or re-exported, to the paths they name.
    uses: BTreeMap<String, Vec<String>>,
    /// The paths of its glob imports (`use x::*`).
    globs: Vec<Vec<String>>,
}

/// Where a path leads.
enum Found {
    Module(usize),
    /// An item by name, in the module that defines it (or the deepest module reached).
    Item(usize, String),
}

/// A path that a module names: in a private `use` (which may name a child module) or in
/// code (where a lone name counts only when the module imported it).
struct Reference {
    module: usize,
    path: Vec<String>,
    in_use: bool,
}

/// The modules of one crate root and what their files name.
struct Graph {
    /// Each file's name relative to the crate's `src/`.
    files: Vec<String>,
    modules: Vec<Module>,
    references: Vec<Reference>,
}

impl Graph {
    /// Reads the crate from `root_file` on, following `mod` declarations; `read` gives a
    /// file's text or None where it does not exist.
    fn load(root_file: &Path, read: &dyn Fn(&Path) -> Option<String>) -> Result<Graph> {
        let src = root_file.parent().unwrap_or(Path::new("")).to_path_buf();
        let mut graph = Graph {
            files: Vec::new(),
            modules: vec![Module::default()],
            references: Vec::new(),
        };
        let text = read(root_file).with_context(|| format!("reading {}", root_file.display()))?;
        graph.load_file(root_file, &text, 0, &src, &src, read)?;
        Ok(graph)
    }

    /// Loads the file `path` as module `module`, whose child modules' files lie in `dir`.
    fn load_file(
        &mut self,
        path: &Path,
        text: &str,
        module: usize,
        dir: &Path,
        src: &Path,
        read: &dyn Fn(&Path) -> Option<String>,
    ) -> Result<()> {
        let file = syn::parse_file(text).with_context(|| format!("parsing {}", path.display()))?;
        let name = path.strip_prefix(src).unwrap_or(path);
        self.files.push(name.display().to_string());
        self.modules[module].file = self.files.len() - 1;
        if is_test(&file.attrs) {
            return Ok(());
        }
        let here = path.parent().unwrap_or(Path::new(""));
        self.load_items(&file.items, module, dir, here, src, read)
    }

    /// Records the items, uses, child modules and references of one module's items.
    fn load_items(
        &mut self,
        items: &[syn::Item],
        module: usize,
        dir: &Path,
        here: &Path,
        src: &Path,
        read: &dyn Fn(&Path) -> Option<String>,
    ) -> Result<()> {
        for item in items {
            if is_test(item_attrs(item)) {
                continue;
            }
            match item {
                syn::Item::Mod(m) => {
                    let name = m.ident.to_string();
                    let child = self.modules.len();
                    self.modules.push(Module {
                        file: self.modules[module].file,
                        parent: Some(module),
                        ..Module::default()
                    });
                    self.modules[module].children.insert(name.clone(), child);
                    if let Some((_, content)) = &m.content {
                        self.load_items(content, child, &dir.join(&name), here, src, read)?;
                    } else {
                        let (path, text) = module_file(&m.attrs, &name, dir, here, read)?;
                        // A file named by `#[path]` or `mod.rs` holds its children beside it.
                        let child_dir = if path_attr(&m.attrs).is_some()
                            || path.file_name().is_some_and(|f| f == "mod.rs")
                        {
                            path.parent().unwrap_or(Path::new("")).to_path_buf()
                        } else {
                            dir.join(&name)
                        };
                        self.load_file(&path, &text, child, &child_dir, src, read)?;
                    }
                }
                syn::Item::Use(u) => self.add_use(module, u),
                _ => {
                    if let Some(name) = item_name(item) {
                        self.modules[module].items.insert(name);
                    }
                    let mut visitor = CodeVisitor::default();
                    visitor.visit_item(item);
                    for u in &visitor.uses {
                        self.add_use(module, u);
                    }
                    self.references
                        .extend(visitor.paths.into_iter().map(|path| Reference {
                            module,
                            path,
                            in_use: false,
                        }));
                }
            }
        }
        Ok(())
    }

    /// Binds the names of a `use`; a private one is also a reference to each of them.
    fn add_use(&mut self, module: usize, u: &syn::ItemUse) {
        let mut leaves = Vec::new();
        use_leaves(&u.tree, &mut Vec::new(), &mut leaves);
        let private = matches!(u.vis, syn::Visibility::Inherited);
        for (name, path) in leaves {
            match name {
                Some(name) => {
                    if private {
                        self.references.push(Reference {
                            module,
                            path: path.clone(),
                            in_use: true,
                        });
                    }
                    if name != "_" {
                        self.modules[module].uses.insert(name, path);
                    }
                }
                None => self.modules[module].globs.push(path),
            }
        }
    }

    /// Where `path`, written in module `from`, leads.
    fn resolve(&self, from: usize, path: &[String], depth: u32) -> Option<Found> {
        let (first, rest) = path.split_first()?;
        if depth > MAX_DEPTH {
            return None;
        }
        let mut at = match first.as_str() {
            "crate" => Found::Module(0),
            "self" => Found::Module(from),
            "super" => Found::Module(self.modules[from].parent?),
            _ => self.member(from, first, depth)?,
        };
        for segment in rest {
            at = match at {
                Found::Module(m) if segment == "super" => Found::Module(self.modules[m].parent?),
                Found::Module(m) => self
                    .member(m, segment, depth)
                    .unwrap_or_else(|| Found::Item(m, segment.clone())),
                // A variant, a method or an associated item: the file is the item's.
                Found::Item(..) => break,
            };
        }
        Some(at)
    }

    /// The name `name` inside module `m`: a child module, an item, a name it imports, or
    /// a name one of its globs brings.
    fn member(&self, m: usize, name: &str, depth: u32) -> Option<Found> {
        if depth > MAX_DEPTH {
            return None;
        }
        let module = &self.modules[m];
        if let Some(&child) = module.children.get(name) {
            return Some(Found::Module(child));
        }
        if module.items.contains(name) {
            return Some(Found::Item(m, name.to_string()));
        }
        if let Some(path) = module.uses.get(name) {
            return self.resolve(m, path, depth + 1);
        }
        module
            .globs
            .iter()
            .find_map(|glob| match self.resolve(m, glob, depth + 1)? {
                Found::Module(g) if g != m => self.member(g, name, depth + 1),
                _ => None,
            })
    }

    /// The file that a reference depends on, with the item it names there.
    fn target(&self, reference: &Reference) -> Option<(usize, String)> {
        let module = &self.modules[reference.module];
        if let [name] = reference.path.as_slice() {
            // A lone name in code is a local (perhaps named like a child module), an item
            // of its own file, or a name it imported.
            let local = module.children.contains_key(name) || module.items.contains(name);
            let imported = module.uses.contains_key(name) || !module.globs.is_empty();
            if !reference.in_use && (local || !imported) {
                return None;
            }
        }
        match self.resolve(reference.module, &reference.path, 0)? {
            // A module named alone (`use crate::plan;`) is no item: what code names
            // through it is.
            Found::Module(_) => None,
            Found::Item(m, name) => Some((self.modules[m].file, name)),
        }
    }

    /// Every dependency between two files, with the first item named for it.
    fn edges(&self) -> BTreeMap<(usize, usize), String> {
        let mut edges = BTreeMap::new();
        for reference in &self.references {
            let from = self.modules[reference.module].file;
            if let Some((to, item)) = self.target(reference) {
                if to != from {
                    edges.entry((from, to)).or_insert(item);
                }
            }
        }
        edges
    }

    /// The strongly connected components of more than one file, each as one line: its
    /// files, then each of its edges with the item named.
    fn circles(&self) -> Vec<String> {
        let edges = self.edges();
        let mut next = vec![Vec::new(); self.files.len()];
        for &(from, to) in edges.keys() {
            next[from].push(to);
        }
        let mut lines = Vec::new();
        for component in strongly_connected(&next) {
            if component.len() < 2 {
                continue;
            }
            let mut files: Vec<&str> = component.iter().map(|&f| self.files[f].as_str()).collect();
            files.sort_unstable();
            let mut inside: Vec<String> = edges
                .iter()
                .filter(|((a, b), _)| component.contains(a) && component.contains(b))
                .map(|((a, b), item)| format!("{} -> {} ({item})", self.files[*a], self.files[*b]))
                .collect();
            inside.sort();
            lines.push(format!("{}: {}", files.join(", "), inside.join("; ")));
        }
        lines.sort();
        lines
    }
}

/// The file of `mod name;`: its `#[path]` (relative to the declaring file's folder), or
/// `dir/name.rs`, or `dir/name/mod.rs`.
fn module_file(
    attrs: &[syn::Attribute],
    name: &str,
    dir: &Path,
    here: &Path,
    read: &dyn Fn(&Path) -> Option<String>,
) -> Result<(PathBuf, String)> {
    let candidates = match path_attr(attrs) {
        Some(path) => vec![here.join(path)],
        None => vec![
            dir.join(format!("{name}.rs")),
            dir.join(name).join("mod.rs"),
        ],
    };
    for path in &candidates {
        if let Some(text) = read(path) {
            return Ok((path.clone(), text));
        }
    }
    bail!(
        "no file for module {name} (looked for {})",
        candidates[0].display()
    )
}

fn path_attr(attrs: &[syn::Attribute]) -> Option<String> {
    attrs.iter().find_map(|attr| match &attr.meta {
        syn::Meta::NameValue(nv) if nv.path.is_ident("path") => match &nv.value {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) => Some(s.value()),
            _ => None,
        },
        _ => None,
    })
}

/// Whether the attributes make an item test code: `#[test]` (or a `..::test`, or
/// `wasm_bindgen_test`) or a `cfg` that holds only in tests.
fn is_test(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|attr| {
        let path = attr.path();
        let last = path.segments.last().map(|s| s.ident.to_string());
        if matches!(last.as_deref(), Some("test" | "wasm_bindgen_test")) {
            return true;
        }
        path.is_ident("cfg")
            && attr
                .parse_args::<syn::Meta>()
                .is_ok_and(|meta| needs_test(&meta))
    })
}

/// Whether a `cfg` predicate holds only when `test` does.
fn needs_test(meta: &syn::Meta) -> bool {
    let nested = |list: &syn::MetaList| {
        list.parse_args_with(
            syn::punctuated::Punctuated::<syn::Meta, syn::Token![,]>::parse_terminated,
        )
        .map(|metas| metas.into_iter().collect::<Vec<_>>())
        .unwrap_or_default()
    };
    match meta {
        syn::Meta::Path(path) => path.is_ident("test"),
        syn::Meta::List(list) if list.path.is_ident("all") => nested(list).iter().any(needs_test),
        syn::Meta::List(list) if list.path.is_ident("any") => {
            let metas = nested(list);
            !metas.is_empty() && metas.iter().all(needs_test)
        }
        _ => false,
    }
}

fn item_attrs(item: &syn::Item) -> &[syn::Attribute] {
    match item {
        syn::Item::Const(i) => &i.attrs,
        syn::Item::Enum(i) => &i.attrs,
        syn::Item::ExternCrate(i) => &i.attrs,
        syn::Item::Fn(i) => &i.attrs,
        syn::Item::ForeignMod(i) => &i.attrs,
        syn::Item::Impl(i) => &i.attrs,
        syn::Item::Macro(i) => &i.attrs,
        syn::Item::Mod(i) => &i.attrs,
        syn::Item::Static(i) => &i.attrs,
        syn::Item::Struct(i) => &i.attrs,
        syn::Item::Trait(i) => &i.attrs,
        syn::Item::TraitAlias(i) => &i.attrs,
        syn::Item::Type(i) => &i.attrs,
        syn::Item::Union(i) => &i.attrs,
        syn::Item::Use(i) => &i.attrs,
        _ => &[],
    }
}

/// The name an item defines in its module, if any.
fn item_name(item: &syn::Item) -> Option<String> {
    let ident = match item {
        syn::Item::Const(i) => &i.ident,
        syn::Item::Enum(i) => &i.ident,
        syn::Item::Fn(i) => &i.sig.ident,
        syn::Item::Macro(i) => i.ident.as_ref()?,
        syn::Item::Static(i) => &i.ident,
        syn::Item::Struct(i) => &i.ident,
        syn::Item::Trait(i) => &i.ident,
        syn::Item::TraitAlias(i) => &i.ident,
        syn::Item::Type(i) => &i.ident,
        syn::Item::Union(i) => &i.ident,
        _ => return None,
    };
    Some(ident.to_string())
}

/// The leaves of a use tree: (the name bound, or None for a glob; the path named).
fn use_leaves(
    tree: &syn::UseTree,
    prefix: &mut Vec<String>,
    out: &mut Vec<(Option<String>, Vec<String>)>,
) {
    match tree {
        syn::UseTree::Path(p) => {
            prefix.push(p.ident.to_string());
            use_leaves(&p.tree, prefix, out);
            prefix.pop();
        }
        syn::UseTree::Name(n) => {
            let name = n.ident.to_string();
            if name == "self" {
                // `use a::b::{self}` binds `b`.
                if let Some(last) = prefix.last() {
                    out.push((Some(last.clone()), prefix.clone()));
                }
            } else {
                let mut path = prefix.clone();
                path.push(name.clone());
                out.push((Some(name), path));
            }
        }
        syn::UseTree::Rename(r) => {
            let mut path = prefix.clone();
            if r.ident != "self" {
                path.push(r.ident.to_string());
            }
            out.push((Some(r.rename.to_string()), path));
        }
        syn::UseTree::Glob(_) => out.push((None, prefix.clone())),
        syn::UseTree::Group(g) => {
            for tree in &g.items {
                use_leaves(tree, prefix, out);
            }
        }
    }
}

/// Collects the paths named in an item's code and in its macros' tokens, leaving out
/// test code and attributes, and the `use` items nested in its blocks.
#[derive(Default)]
struct CodeVisitor {
    paths: Vec<Vec<String>>,
    uses: Vec<syn::ItemUse>,
}

impl<'ast> Visit<'ast> for CodeVisitor {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        if is_test(item_attrs(item)) {
            return;
        }
        match item {
            syn::Item::Use(u) => self.uses.push(u.clone()),
            _ => syn::visit::visit_item(self, item),
        }
    }

    fn visit_impl_item(&mut self, item: &'ast syn::ImplItem) {
        let attrs = match item {
            syn::ImplItem::Const(i) => &i.attrs,
            syn::ImplItem::Fn(i) => &i.attrs,
            syn::ImplItem::Type(i) => &i.attrs,
            syn::ImplItem::Macro(i) => &i.attrs,
            _ => return syn::visit::visit_impl_item(self, item),
        };
        if !is_test(attrs) {
            syn::visit::visit_impl_item(self, item);
        }
    }

    fn visit_attribute(&mut self, _: &'ast syn::Attribute) {}

    fn visit_path(&mut self, path: &'ast syn::Path) {
        if path.leading_colon.is_none() {
            self.paths
                .push(path.segments.iter().map(|s| s.ident.to_string()).collect());
        }
        syn::visit::visit_path(self, path);
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        token_paths(mac.tokens.clone(), &mut self.paths);
        syn::visit::visit_macro(self, mac);
    }
}

/// The paths (`a::b::c`) in a macro's tokens, at any depth of brackets: those that do not
/// follow a `.` (a field or method) or a `::`.
fn token_paths(tokens: TokenStream, out: &mut Vec<Vec<String>>) {
    let tokens: Vec<TokenTree> = tokens.into_iter().collect();
    let punct =
        |i: usize, c: char| matches!(tokens.get(i), Some(TokenTree::Punct(p)) if p.as_char() == c);
    let mut i = 0;
    while i < tokens.len() {
        match &tokens[i] {
            TokenTree::Group(group) => token_paths(group.stream(), out),
            TokenTree::Ident(ident) => {
                let follows = i > 0
                    && (punct(i - 1, '.') || (punct(i - 1, ':') && i > 1 && punct(i - 2, ':')));
                let mut path = vec![ident.to_string()];
                while punct(i + 1, ':') && punct(i + 2, ':') {
                    let Some(TokenTree::Ident(next)) = tokens.get(i + 3) else {
                        break;
                    };
                    path.push(next.to_string());
                    i += 3;
                }
                if !follows {
                    out.push(path);
                }
            }
            _ => {}
        }
        i += 1;
    }
}

/// Tarjan's strongly connected components of a graph given as each node's successors.
fn strongly_connected(next: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        next: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        counter: usize,
        components: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State<'_>, v: usize) {
        s.index[v] = Some(s.counter);
        s.low[v] = s.counter;
        s.counter += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in &s.next[v] {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            s.components.push(component);
        }
    }
    let n = next.len();
    let mut s = State {
        next,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        counter: 0,
        components: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.components
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The circles of a crate held in memory: (path under `src/`, text) for each file.
    fn circles_of(files: &[(&str, &str)]) -> Vec<String> {
        let files: BTreeMap<PathBuf, String> = files
            .iter()
            .map(|(path, text)| (Path::new("src").join(path), (*text).to_string()))
            .collect();
        let read = |path: &Path| files.get(path).cloned();
        Graph::load(Path::new("src/lib.rs"), &read)
            .unwrap()
            .circles()
    }

    #[test]
    fn a_circle_is_found_with_an_item_for_each_edge() {
        let circles = circles_of(&[
            ("lib.rs", "mod a; mod b; mod c;"),
            ("a.rs", "use crate::b::B; pub struct A; fn f(_: B) {}"),
            ("b.rs", "pub struct B; fn g() -> crate::c::C { todo!() }"),
            // Named only inside a macro's tokens.
            (
                "c.rs",
                "pub struct C; fn h() { let _ = vec![super::a::A]; }",
            ),
        ]);
        assert_eq!(
            circles,
            ["a.rs, b.rs, c.rs: a.rs -> b.rs (B); b.rs -> c.rs (C); c.rs -> a.rs (A)"]
        );
    }

    #[test]
    fn re_exports_are_followed_but_are_no_edge() {
        // The parent re-exports its children's items, and they import each other's
        // through it: kc.rs depends on registry.rs, the parent on neither.
        let files = [
            ("lib.rs", "mod planner; pub use planner::Kc;"),
            (
                "planner/mod.rs",
                "mod kc; mod registry; pub use kc::Kc; pub use registry::{Planner, NAME};",
            ),
            (
                "planner/registry.rs",
                "pub trait Planner {} pub const NAME: &str = \"\";",
            ),
            (
                "planner/kc.rs",
                "use super::Planner; pub struct Kc; impl Planner for Kc {} \
                 fn name() -> &'static str { crate::planner::NAME }",
            ),
        ];
        assert_eq!(circles_of(&files), Vec::<String>::new());
        // A re-exported name used in the file that re-exports it is an edge, and the
        // child uses the parent: a circle.
        let mut files = files;
        files[1].1 = "mod kc; mod registry; pub use kc::Kc; pub use registry::{Planner, NAME}; \
                      pub fn all() -> Vec<Box<dyn Planner>> { vec![Box::new(Kc)] } \
                      pub struct Tuning;";
        files[2].1 = "pub trait Planner {} pub const NAME: &str = \"\"; \
                      fn t(_: super::Tuning) {}";
        assert_eq!(
            circles_of(&files),
            ["planner/kc.rs, planner/mod.rs, planner/registry.rs: \
                 planner/kc.rs -> planner/registry.rs (Planner); \
                 planner/mod.rs -> planner/kc.rs (Kc); \
                 planner/mod.rs -> planner/registry.rs (Planner); \
                 planner/registry.rs -> planner/mod.rs (Tuning)"]
        );
    }

    #[test]
    fn test_code_is_left_out() {
        let circles = circles_of(&[
            ("lib.rs", "mod a; mod b; #[cfg(test)] mod fixtures;"),
            (
                "a.rs",
                "use crate::b::B; pub struct A; \
                 #[cfg(test)] mod tests { use crate::b::B; }",
            ),
            (
                "b.rs",
                "pub struct B; \
                 #[cfg(test)] mod tests { use crate::a::A; fn f() -> A { A } } \
                 #[cfg(all(test, feature = \"x\"))] fn g() -> crate::a::A { crate::a::A } \
                 #[test] fn t() { let _ = crate::a::A; }",
            ),
            // fixtures.rs is not there: a test module's file is not even read.
        ]);
        assert_eq!(circles, Vec::<String>::new());
    }

    #[test]
    fn a_lone_name_counts_only_when_imported() {
        // `a` is both a child module and a local variable of the parent; `b::B` is a path.
        let circles = circles_of(&[
            ("lib.rs", "mod a; mod b; fn f(a: u8) -> u8 { a }"),
            ("a.rs", "pub fn x() -> u8 { crate::f(1) }"),
            (
                "b.rs",
                "use crate::a; pub struct B; fn g() -> u8 { a::x() }",
            ),
        ]);
        assert_eq!(circles, Vec::<String>::new());
    }
}
