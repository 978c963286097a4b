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

/// First comment line of a case file, without the `#`.
pub fn summary_line(text: &str) -> &str {
    text.lines().find_map(|l| l.strip_prefix('#')).map_or("", str::trim)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
            assert!(!summary_line(text).is_empty(), "{name} needs a leading comment");
            flexhelix_case::parse_case(text, &dir).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}
