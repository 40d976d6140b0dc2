//! The folders of host-sim import each other only as ARCHITECTURE.md's layering table
//! allows (the table between `<!-- layering:begin -->` and `<!-- layering:end -->`: a
//! folder, the folders it may import, and modules it must never import). Test modules
//! (`#[cfg(test)]`, at the end of a file) are not checked.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One row of the table: the folders a folder may import and the module paths it never may.
#[derive(Debug, Default)]
struct Rule {
    may: Vec<String>,
    never: Vec<String>,
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The names in backticks of a table cell.
fn names(cell: &str) -> Vec<String> {
    cell.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The rules of ARCHITECTURE.md's layering table.
fn rules(architecture: &str) -> Result<BTreeMap<String, Rule>, String> {
    let begin = architecture.find("<!-- layering:begin -->").ok_or("no layering:begin marker")?;
    let end = architecture.find("<!-- layering:end -->").ok_or("no layering:end marker")?;
    let mut rules = BTreeMap::new();
    for line in architecture[begin..end].lines().filter(|l| l.starts_with('|')).skip(2) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let [_, folder, may, never, ..] = cells[..] else { return Err(format!("bad row {line:?}")) };
        let folder = names(folder).pop().ok_or(format!("no folder in {line:?}"))?;
        rules.insert(folder, Rule { may: names(may), never: names(never) });
    }
    Ok(rules)
}

/// Every path `crate::a::b...` in `source`, groups `crate::{a::b, c}` expanded one level.
fn crate_paths(source: &str) -> Vec<String> {
    let mut paths = Vec::new();
    let mut rest = source;
    while let Some(i) = rest.find("crate::") {
        let after = &rest[i + "crate::".len()..];
        let preceded = rest[..i].chars().next_back().is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$');
        if !preceded {
            if let Some(group) = after.strip_prefix('{') {
                let close = group.find('}').unwrap_or(group.len());
                paths.extend(group[..close].split(',').map(|p| p.trim().to_string()).filter(|p| !p.is_empty()));
            } else {
                let path: String =
                    after.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
                paths.push(path.trim_end_matches(':').to_string());
            }
        }
        rest = after;
    }
    paths
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read src").flatten() {
        let p = entry.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The imports of each folder's files that break `rules`.
fn violations(src: &Path, rules: &BTreeMap<String, Rule>) -> Vec<String> {
    let mut files = Vec::new();
    sources(src, &mut files);
    let mut broken = Vec::new();
    for file in files {
        let rel = file.strip_prefix(src).expect("under src");
        let Some(folder) = rel.components().next().and_then(|c| c.as_os_str().to_str()) else { continue };
        let folder = folder.trim_end_matches(".rs");
        let Some(rule) = rules.get(folder) else {
            if rel.components().count() > 1 {
                broken.push(format!("{}: folder {folder} has no row in the layering table", rel.display()));
            }
            continue;
        };
        let text = std::fs::read_to_string(&file).expect("read source");
        // A file's test module (last, by convention) may check against anything.
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        for path in crate_paths(code) {
            let top = path.split("::").next().unwrap_or("");
            // Paths whose first part is no folder are the crate root's (macros, the core).
            let allowed = top == folder || !rules.contains_key(top) || rule.may.iter().any(|m| m == top);
            let never = rule.never.iter().find(|n| path == **n || path.starts_with(&format!("{n}::")));
            if !allowed || never.is_some() {
                broken.push(format!("{}: crate::{path}", rel.display()));
            }
        }
    }
    broken
}

#[test]
fn folders_import_as_the_layering_table_says() {
    let architecture = std::fs::read_to_string(root().join("../ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let rules = rules(&architecture).expect("layering table");
    for folder in ["numeric", "imaging", "scene", "experiment", "commands"] {
        assert!(rules.contains_key(folder), "no rule for {folder}: {rules:?}");
    }
    let broken = violations(&root().join("src"), &rules);
    assert!(broken.is_empty(), "imports against ARCHITECTURE.md's layering:\n{}", broken.join("\n"));
}

#[test]
fn a_broken_rule_is_found() {
    let rules = rules(
        "<!-- layering:begin -->\n| folder | may import | never |\n|---|---|---|\n\
         | `scene` | `numeric` | `numeric::reference` |\n| `experiment` | `scene` | |\n<!-- layering:end -->",
    )
    .expect("table");
    let tmp = tempfile::tempdir().expect("temporary directory");
    let dir = tmp.path();
    std::fs::create_dir_all(dir.join("scene")).expect("mkdir");
    let file = dir.join("scene/a.rs");
    let write = |text: &str| std::fs::write(&file, text).expect("write");
    write("use crate::numeric::fragment::FragmentF64;\nuse crate::scene::world;\n");
    assert_eq!(violations(dir, &rules), Vec::<String>::new());
    write("use crate::{numeric::fragment, experiment::render};\n");
    assert_eq!(violations(dir, &rules), ["scene/a.rs: crate::experiment::render"]);
    write("/// [`x`](crate::numeric::reference::footprint)\n#[cfg(test)]\nuse crate::experiment::x;\n");
    assert_eq!(violations(dir, &rules), ["scene/a.rs: crate::numeric::reference::footprint"]);
    write("use crate::with_format;\nuse crate::footprint_core::Face;\n");
    assert_eq!(violations(dir, &rules), Vec::<String>::new());
}
