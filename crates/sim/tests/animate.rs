//! `vtol-sim animate`: the GIF is written whole (it decodes, every frame at the asked size)
//! and has the asked number of frames; bad options exit 2 and write nothing.

use std::path::{Path, PathBuf};

mod common;

use common::{run, s};

fn tmp(tag: &str) -> PathBuf {
    common::fresh_dir("animate", tag)
}

/// A 1 s V-B run at a 5 ms step.
fn run_dir(dir: &Path) -> PathBuf {
    let sc = common::write(dir, "sc.toml", &common::paper_text(1.0, 0.005, "[\"png\"]"));
    let out = dir.join("run");
    let o = run(&["run", s(&sc), "--out", s(&out), "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn gif_is_written_whole_and_decodes() {
    let dir = tmp("gif");
    let out = run_dir(&dir);
    let o = run(&[
        "animate",
        s(&out),
        "--fps",
        "4",
        "--duration",
        "1.5",
        "--size",
        "320x240",
        "--still",
        "2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = std::fs::File::open(out.join("formation.gif")).unwrap_or_else(|e| panic!("{e}"));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(file).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((decoder.width(), decoder.height()), (320, 240));
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap_or_else(|e| panic!("{e}")) {
        assert!(frame.width <= 320 && frame.height <= 240);
        frames += 1;
    }
    // round(4 fps · 1.5 s) = 6 frames.
    assert_eq!(frames, 6);
    let png = std::fs::read(out.join("formation.png")).unwrap_or_default();
    assert!(png.starts_with(b"\x89PNG"), "no PNG still");
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .map(|d| {
            d.filter_map(|e| e.ok()?.file_name().into_string().ok())
                .collect()
        })
        .unwrap_or_default();
    assert!(
        leftovers.iter().all(|n: &String| !n.contains(".tmp")),
        "{leftovers:?}"
    );
}

#[test]
fn bad_animation_options_write_nothing() {
    let dir = tmp("bad");
    let out = run_dir(&dir);
    for args in [["--fps", "0"], ["--duration", "NaN"], ["--size", "10x10"]] {
        let o = run(&["animate", s(&out), args[0], args[1]]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        assert!(!out.join("formation.gif").exists(), "{args:?}");
    }
}
