//! The documentation's references exist: every relative link of the Markdown pages (README,
//! ARCHITECTURE, CONTRIBUTING, VERIFICATION, docs/), every repository path they name in code
//! (inline or in a command block), every `--example` and `--bench` a command runs; and nothing
//! points outside the repository (a user's clone has only what is in it).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn pages() -> Vec<PathBuf> {
    let r = root();
    let mut v: Vec<PathBuf> = [
        "README.md",
        "ARCHITECTURE.md",
        "CONTRIBUTING.md",
        "VERIFICATION.md",
    ]
    .iter()
    .map(|f| r.join(f))
    .collect();
    for e in std::fs::read_dir(r.join("docs")).expect("docs/ exists") {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            v.push(p);
        }
    }
    v
}

/// `[text](target)` targets, in order.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        match after.find(')') {
            Some(j) => {
                out.push(after[..j].to_string());
                rest = &after[j..];
            }
            None => break,
        }
    }
    out
}

/// The top-level directories whose paths a page may name.
const TOP: [&str; 10] = [
    "crates/",
    "examples/",
    "slurm/",
    "derivations/",
    "proofs/",
    "docs/",
    "tests/",
    ".ci/",
    "scripts/",
    ".cargo/",
];

/// Tokens of code (inline spans and fenced blocks) that name a repository path: they start
/// with a top-level directory and hold no placeholder (`CRATE`, `…`, `*`, `{`, `<`).
fn named_paths(text: &str) -> Vec<String> {
    let mut code = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            code.push_str(line);
            code.push('\n');
        } else {
            // inline code spans
            let mut parts = line.split('`');
            parts.next();
            while let (Some(inside), _) = (parts.next(), parts.next()) {
                code.push_str(inside);
                code.push('\n');
            }
        }
    }
    code.split(|c: char| c.is_whitespace() || "()[],;:'\"=".contains(c))
        .map(|t| t.trim_end_matches(['.', '`']))
        .filter(|t| TOP.iter().any(|d| t.starts_with(d)))
        .filter(|t| {
            !["CRATE", "…", "*", "{", "<", "NAME", "$"]
                .iter()
                .any(|p| t.contains(p))
        })
        .map(str::to_string)
        .collect()
}

/// A placeholder in a command (`NAME`, `PKG`): capitals only.
fn placeholder(w: &str) -> bool {
    !w.is_empty() && w.chars().all(|c| c.is_ascii_uppercase() || c == '_')
}

/// `--example NAME` and `-p PKG --bench NAME` in the pages' commands (placeholders skipped).
fn targets(text: &str) -> (Vec<String>, Vec<(String, String)>) {
    let (mut examples, mut benches) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let pkg = w
            .windows(2)
            .find(|p| p[0] == "-p")
            .map(|p| p[1].trim_matches('`').to_string());
        for p in w.windows(2) {
            let name = p[1].trim_matches(|c: char| c == '`' || c == ')' || c == ',' || c == ':');
            if placeholder(name) {
                continue;
            }
            if p[0] == "--example" {
                examples.push(name.to_string());
            }
            if p[0] == "--bench"
                && let Some(pkg) = &pkg
                && !placeholder(pkg)
            {
                benches.push((pkg.clone(), name.to_string()));
            }
        }
    }
    (examples, benches)
}

fn example_exists(r: &Path, name: &str) -> bool {
    if r.join("examples").join(format!("{name}.rs")).is_file() {
        return true;
    }
    std::fs::read_dir(r.join("crates")).unwrap().any(|c| {
        c.unwrap()
            .path()
            .join("examples")
            .join(format!("{name}.rs"))
            .is_file()
    })
}

#[test]
fn every_link_path_example_and_bench_the_docs_name_exists() {
    let r = root();
    let mut missing = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let name = page.strip_prefix(&r).unwrap().display().to_string();
        let dir = page.parent().unwrap();
        for l in links(&text) {
            if l.starts_with("http://") || l.starts_with("https://") || l.starts_with('#') {
                continue;
            }
            let file = l.split('#').next().unwrap();
            checked += 1;
            if !dir.join(file).exists() {
                missing.push(format!("{name}: link ({l})"));
            }
        }
        for p in named_paths(&text) {
            checked += 1;
            if !r.join(&p).exists() {
                missing.push(format!("{name}: path `{p}`"));
            }
        }
        let (examples, benches) = targets(&text);
        for e in examples {
            checked += 1;
            if !example_exists(&r, &e) {
                missing.push(format!("{name}: --example {e}"));
            }
        }
        for (pkg, b) in benches {
            checked += 1;
            let dir = if pkg == "hauv-suite" {
                r.clone()
            } else {
                r.join("crates").join(&pkg)
            };
            if !dir.join("benches").join(format!("{b}.rs")).is_file() {
                missing.push(format!("{name}: -p {pkg} --bench {b}"));
            }
        }
        assert!(
            !text.contains("../shared"),
            "{name} points outside the repository (../shared)"
        );
    }
    assert!(
        missing.is_empty(),
        "{} of {checked} references missing:\n{}",
        missing.len(),
        missing.join("\n")
    );
    // the pages do name things: a parser that found nothing would pass vacuously
    assert!(checked > 100, "only {checked} references found");
}

/// The checker's parts find what they should (a negative check of the test above).
#[test]
fn the_reference_scanner_finds_links_paths_and_targets() {
    let text = "see [a](docs/a.md#x) and [b](https://x.org), `crates/hauv-model/src/lib.rs`\n\
                ```sh\ncargo run --release -p hauv-sim --example station_keeping\n\
                cargo bench -p hauv-alloc --bench allocation\nls crates/CRATE/tests/\n\
                scripts/bench-compare OLD NEW -p PKG --bench NAME\n```\n";
    assert_eq!(links(text), ["docs/a.md#x", "https://x.org"]);
    assert_eq!(
        named_paths(text),
        ["crates/hauv-model/src/lib.rs", "scripts/bench-compare"]
    );
    let (e, b) = targets(text);
    assert_eq!(e, ["station_keeping"]);
    assert_eq!(b, [("hauv-alloc".to_string(), "allocation".to_string())]);
    assert!(!example_exists(&root(), "no_such_example"));
}
