//! Every relative link of the generated report.md (and of the errata.md written beside it), of
//! docs/*.md and of README.md resolves: the file exists, and a `#fragment` names a heading of it
//! (GitHub's anchors). Issue 12, item 6: report.md linked to `docs/errata.md#...`, which is not
//! in the output folder.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// The targets of the Markdown links `[text](target)` of `md`, outside code spans and blocks.
fn links(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut fenced = false;
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Drop inline code spans.
        let mut plain = String::new();
        for (i, part) in line.split('`').enumerate() {
            if i % 2 == 0 {
                plain.push_str(part);
            }
        }
        let mut rest = plain.as_str();
        while let Some(i) = rest.find("](") {
            let tail = &rest[i + 2..];
            let Some(close) = tail.find(')') else { break };
            let target = tail[..close].split_whitespace().next().unwrap_or("").to_string();
            out.push(target);
            rest = &tail[close..];
        }
    }
    out
}

/// GitHub's anchor of a heading: lower case, punctuation but `-` and `_` dropped, spaces to `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file's headings (with GitHub's `-1`, `-2` for repeats) and of its
/// explicit `<a id="...">` / `<a name="...">` tags.
fn anchors(md: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut fenced = false;
    for line in md.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        if let Some(h) = line.strip_prefix('#') {
            let text = h.trim_start_matches('#').replace('`', "");
            let base = slug(&text);
            let mut s = base.clone();
            let mut k = 1;
            while seen.contains(&s) {
                s = format!("{base}-{k}");
                k += 1;
            }
            seen.insert(s);
        }
        for key in ["id=\"", "name=\""] {
            let mut rest = line;
            while let Some(i) = rest.find(key) {
                let tail = &rest[i + key.len()..];
                if let Some(j) = tail.find('"') {
                    seen.insert(tail[..j].to_string());
                }
                rest = &tail[tail.find('"').map_or(tail.len(), |j| j + 1)..];
            }
        }
    }
    seen
}

/// Broken relative links of the Markdown file `path`, as `path: target (why)`.
fn broken(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut bad = Vec::new();
    for target in links(&text) {
        if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        let (file, fragment) = match target.split_once('#') {
            Some((f, a)) => (f, Some(a)),
            None => (target.as_str(), None),
        };
        let file_path = if file.is_empty() { path.to_path_buf() } else { path.parent().unwrap().join(file) };
        if !file_path.exists() {
            bad.push(format!("{}: {target} (no such file {})", path.display(), file_path.display()));
            continue;
        }
        if let Some(a) = fragment
            && file_path.extension().is_some_and(|e| e == "md")
        {
            let doc = std::fs::read_to_string(&file_path).unwrap();
            if !anchors(&doc).contains(a) {
                bad.push(format!(
                    "{}: {target} (no heading `#{a}` in {})",
                    path.display(),
                    file_path.display()
                ));
            }
        }
    }
    bad
}

#[test]
fn the_checker_finds_a_broken_link() {
    let dir = std::env::temp_dir().join(format!("flexhelix-links-self-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("b.md"), "# A heading, with `code`\n\n## Twice\n## Twice\n").unwrap();
    std::fs::write(
        dir.join("a.md"),
        "[ok](b.md) [ok](b.md#a-heading-with-code) [ok](b.md#twice-1) [ok](#top) `[not](a link)`\n\
         # Top\n[bad](missing.md) [bad](b.md#nowhere) [web](https://example.org/x)\n",
    )
    .unwrap();
    let bad = broken(&dir.join("a.md"));
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(bad.len(), 2, "{bad:#?}");
    assert!(bad[0].contains("missing.md") && bad[1].contains("#nowhere"), "{bad:#?}");
}

#[test]
fn every_relative_link_of_the_docs_and_the_readme_resolves() {
    let root = root();
    let mut files = vec![root.join("README.md")];
    for e in std::fs::read_dir(root.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    files.sort();
    let bad: Vec<String> = files.iter().flat_map(|f| broken(f)).collect();
    assert!(bad.is_empty(), "broken links:\n{}", bad.join("\n"));
}

#[test]
fn every_relative_link_of_the_generated_report_resolves() {
    let dir = std::env::temp_dir().join(format!("flexhelix-links-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_flexhelix"))
        .args(["reproduce", "--quiet", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(links(&report).iter().any(|l| l.contains("errata.md#")), "report.md links into the errata");
    let mut bad = broken(&dir.join("report.md"));
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") && !p.ends_with("report.md") {
            bad.extend(broken(&p));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(bad.is_empty(), "broken links in the reproduce output:\n{}", bad.join("\n"));
}

/// Issue 12, item 7: docs/sweep.md advised pandas' `float_precision="round_trip"`, which pandas 3.1
/// deprecates (every mode uses one converter now).
#[test]
fn the_docs_advise_no_deprecated_pandas_option() {
    let root = root();
    for e in std::fs::read_dir(root.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(!text.contains("float_precision=\""), "{} advises float_precision", p.display());
        }
    }
}
