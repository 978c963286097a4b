//! The shipped example cases, embedded in the binary.

/// The shipped example cases: (file name, contents).
pub const SHIPPED_CASES: &[(&str, &str)] = &[
    ("close-coil-axial-flow.toml", include_str!("../../../cases/close-coil-axial-flow.toml")),
    ("close-coil-axial-flow-sbt.toml", include_str!("../../../cases/close-coil-axial-flow-sbt.toml")),
    ("close-coil-pulled-nonlinear.toml", include_str!("../../../cases/close-coil-pulled-nonlinear.toml")),
    ("close-coil-rotation.toml", include_str!("../../../cases/close-coil-rotation.toml")),
    ("end-force-axis.toml", include_str!("../../../cases/end-force-axis.toml")),
    ("end-force-tip.toml", include_str!("../../../cases/end-force-tip.toml")),
    ("euler-column.toml", include_str!("../../../cases/euler-column.toml")),
    ("field-electric.toml", include_str!("../../../cases/field-electric.toml")),
    ("field-magnetic.toml", include_str!("../../../cases/field-magnetic.toml")),
    ("left-handed-rotation.toml", include_str!("../../../cases/left-handed-rotation.toml")),
    ("open-coil-axial-flow.toml", include_str!("../../../cases/open-coil-axial-flow.toml")),
    ("open-coil-rotation-sbt.toml", include_str!("../../../cases/open-coil-rotation-sbt.toml")),
    ("open-coil-rotation.toml", include_str!("../../../cases/open-coil-rotation.toml")),
    ("spring-in-syrup.toml", include_str!("../../../cases/spring-in-syrup.toml")),
    ("straight-rod-sbt.toml", include_str!("../../../cases/straight-rod-sbt.toml")),
    ("twist-stiff-flagellum.toml", include_str!("../../../cases/twist-stiff-flagellum.toml")),
    ("weight.toml", include_str!("../../../cases/weight.toml")),
];

/// The first sentence of a case file's leading comment, without the `#`s: the comment lines
/// are joined and cut after the first full stop that ends a sentence (not one of `Sec.`, `Eq.`,
/// `Fig.`, `e.g.`, ...), so no description is cut mid-sentence.
pub fn summary_line(text: &str) -> String {
    let mut joined = String::new();
    for line in text.lines() {
        let Some(c) = line.trim_start().strip_prefix('#') else {
            break;
        };
        let c = c.trim();
        if c.is_empty() {
            break;
        }
        if !joined.is_empty() {
            joined.push(' ');
        }
        joined.push_str(c);
    }
    match sentence_end(&joined) {
        Some(i) => joined[..=i].to_string(),
        None => joined,
    }
}

/// Abbreviations whose full stop does not end a sentence.
const ABBREVIATIONS: &[&str] =
    &["sec.", "secs.", "eq.", "eqs.", "fig.", "figs.", "e.g.", "i.e.", "cf.", "vs.", "ref."];

/// Byte index of the first `.`, `?` or `!` that ends a sentence: followed by a space or the end,
/// and not the stop of an abbreviation.
fn sentence_end(text: &str) -> Option<usize> {
    let b = text.as_bytes();
    (0..b.len()).find(|&i| {
        if !matches!(b[i], b'.' | b'?' | b'!') || !(i + 1 == b.len() || b[i + 1] == b' ') {
            return false;
        }
        let word_start = text[..i].rfind([' ', '(']).map_or(0, |j| j + 1);
        let word = text[word_start..=i].to_ascii_lowercase();
        // An initial (`S. marcescens`) does not end a sentence either.
        let initial = word.len() == 2 && text[word_start..].starts_with(|c: char| c.is_ascii_uppercase());
        !initial && !ABBREVIATIONS.contains(&word.as_str())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn summaries_are_whole_first_sentences() {
        let t = "# A helix (Sec. III C, Fig. 5) rotating\n# at 100 Hz, e.g. a flagellum. More text\n# here.\n[filament]\n";
        assert_eq!(summary_line(t), "A helix (Sec. III C, Fig. 5) rotating at 100 Hz, e.g. a flagellum.");
        assert_eq!(summary_line("# R = 0.01 um and no stop\n"), "R = 0.01 um and no stop");
        assert_eq!(summary_line("[filament]\n"), "");
    }

    #[test]
    fn docs_case_file_md_is_current() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/case-file.md");
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == flexhelix_case::case_reference(),
            "docs/case-file.md is stale: run `cargo run -p flexhelix-cli -- case-reference > docs/case-file.md`"
        );
    }

    #[test]
    fn every_case_in_cases_is_embedded_and_parses() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .filter(|n| n.ends_with(".toml"))
            .collect();
        on_disk.sort();
        let mut embedded: Vec<String> = SHIPPED_CASES.iter().map(|(n, _)| n.to_string()).collect();
        embedded.sort();
        assert_eq!(on_disk, embedded);
        for (name, text) in SHIPPED_CASES {
            let summary = summary_line(text);
            assert!(!summary.is_empty(), "{name} needs a leading comment");
            assert!(
                sentence_end(&summary) == Some(summary.len() - 1),
                "{name}: `flexhelix cases` would cut `{summary}` mid-sentence"
            );
            flexhelix_case::parse_case(text, &dir).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
