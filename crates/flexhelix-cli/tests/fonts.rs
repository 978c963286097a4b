//! Figures need nothing from the system: with fontconfig pointed at a configuration that has no
//! font directory (and an empty HOME, so no ~/.fonts either), `reproduce` and `sweep` still write
//! every PNG and SVG, the PNGs at print size. Issue 12, items 2 and 8: without system fonts,
//! `reproduce` exited 1 with "Font loading error" after fig3.csv, and `sweep` wrote no plot.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexhelix-fonts-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `flexhelix args` with a fontconfig that knows no fonts.
fn without_fonts(args: &[&str], home: &Path) -> Output {
    let conf = home.join("fonts.conf");
    std::fs::write(
        &conf,
        "<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n<fontconfig>\n  \
         <cachedir>/nonexistent/flexhelix-font-cache</cachedir>\n</fontconfig>\n",
    )
    .unwrap();
    Command::new(env!("CARGO_BIN_EXE_flexhelix"))
        .args(args)
        .env("FONTCONFIG_FILE", &conf)
        .env("FONTCONFIG_PATH", home)
        .env("HOME", home)
        .env("XDG_DATA_HOME", home)
        .env("XDG_CONFIG_HOME", home)
        .env("XDG_DATA_DIRS", home)
        .output()
        .unwrap()
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

fn check_figure(dir: &Path, name: &str) {
    let (w, h) = png_size(&dir.join(format!("{name}.png")));
    assert!(w >= 1800 && h >= 1350, "{name}.png is {w} x {h}, below 1800 x 1350");
    let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"), "{name}.svg is not an SVG");
    assert!(svg.contains("<text") || svg.contains("<path"), "{name}.svg has no vector content");
    assert!(!svg.contains("<image"), "{name}.svg embeds a raster image: {name}");
}

#[test]
fn reproduce_writes_every_figure_without_system_fonts() {
    let home = scratch("reproduce");
    let out = home.join("out");
    let o = without_fonts(&["reproduce", "--quiet", "--out", out.to_str().unwrap()], &home);
    assert!(o.status.success(), "reproduce without fonts: {}", String::from_utf8_lossy(&o.stderr));
    for fig in ["fig3", "fig4", "fig5", "fig6", "fig7", "fig8"] {
        check_figure(&out, fig);
    }
    let _ = std::fs::remove_dir_all(&home);
}

#[test]
fn sweep_writes_its_plot_without_system_fonts() {
    let home = scratch("sweep");
    let out = home.join("out");
    let sweep = root().join("sweeps/pitch-rotation.toml");
    let o =
        without_fonts(&["sweep", sweep.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"], &home);
    assert!(o.status.success(), "sweep without fonts: {}", String::from_utf8_lossy(&o.stderr));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.to_lowercase().contains("font"), "{stderr}");
    check_figure(&out, "dz");
    let _ = std::fs::remove_dir_all(&home);
}
