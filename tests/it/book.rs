//! The book's structure (a doc-sync check, not evidence about the physics): mdBook builds what
//! `docs/SUMMARY.md` lists and silently creates an empty page for a listed file that does not
//! exist, so every chapter it lists must exist, every chapter in `docs/` must be listed, and
//! every relative link of the README and the book must reach a file of the repository (a
//! renamed chapter or image otherwise leaves a dead link on every git host).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.md` file under `dir`, recursively.
fn markdown(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            markdown(&p, out);
        } else if p.extension().is_some_and(|x| x == "md") {
            out.push(p);
        }
    }
}

/// The targets of the inline links `[text](target)` and images `![alt](target)` of `text`,
/// outside code blocks and code spans.
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Code spans hold no links.
        let mut plain = String::new();
        for (k, part) in line.split('`').enumerate() {
            if k % 2 == 0 {
                plain.push_str(part);
            }
        }
        let mut rest = plain.as_str();
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(end) = after.find(')') else { break };
            out.push(after[..end].to_string());
            rest = &after[end + 1..];
        }
    }
    out
}

#[test]
fn the_summary_lists_every_chapter_and_only_chapters_that_exist() {
    let docs = root().join("docs");
    let summary = std::fs::read_to_string(docs.join("SUMMARY.md")).unwrap();
    let listed: Vec<PathBuf> = link_targets(&summary)
        .into_iter()
        .filter(|t| !t.is_empty())
        .map(|t| docs.join(t))
        .collect();
    for p in &listed {
        assert!(
            p.is_file(),
            "docs/SUMMARY.md lists {}, which does not exist",
            p.display()
        );
    }
    let mut all = Vec::new();
    markdown(&docs, &mut all);
    for p in all.iter().filter(|p| !p.ends_with("SUMMARY.md")) {
        assert!(
            listed.contains(p),
            "{} is not in docs/SUMMARY.md: mdBook would leave it out of the book",
            p.display()
        );
    }
    // A check that can fail: the summary lists at least the chapters this test knows of.
    assert!(listed.iter().any(|p| p.ends_with("closed-chains.md")));
}

#[test]
fn every_relative_link_of_the_readme_and_the_book_reaches_a_file() {
    let mut files = vec![
        root().join("README.md"),
        root().join("ARCHITECTURE.md"),
        root().join("CONTRIBUTING.md"),
    ];
    markdown(&root().join("docs"), &mut files);
    let mut checked = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for t in link_targets(&text) {
            let t = t.split_whitespace().next().unwrap_or("");
            if t.is_empty() || t.starts_with('#') || t.contains("://") || t.starts_with("mailto:") {
                continue;
            }
            let path = t.split('#').next().unwrap();
            let target = f.parent().unwrap().join(path);
            assert!(
                target.exists(),
                "{}: the link ({t}) reaches nothing ({} does not exist)",
                f.display(),
                target.display()
            );
            checked += 1;
        }
    }
    // The README and the book link to each other dozens of times: a parser that found none
    // would pass vacuously.
    assert!(checked > 50, "only {checked} relative links found");
}

#[test]
fn the_link_parser_sees_links_and_skips_code() {
    let text = "see [a](x.md) and ![b](y.png#z)\n`[c](no.md)`\n```\n[d](no2.md)\n```\n[e](w.md)";
    assert_eq!(link_targets(text), ["x.md", "y.png#z", "w.md"]);
}
