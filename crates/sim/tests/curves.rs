//! `vtol_sim::curves::draw_panels`: an SVG grid with every title and legend label, and the
//! refusals (no panels, a non-positive log floor, no finite point).

use std::path::PathBuf;

use vtol_sim::curves::{Curve, Panel, draw_panels};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vtol-curves-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn draws_every_panel_and_label() {
    let a: Vec<(f64, f64)> = (0..100)
        .map(|k| (k as f64 * 0.1, (-(k as f64) * 0.1).exp()))
        .collect();
    let b: Vec<(f64, f64)> = a.iter().map(|&(t, y)| (t, 2.0 * y)).collect();
    let panels: Vec<Panel> = ["first", "second", "third"]
        .iter()
        .map(|t| Panel {
            title: format!("{t} panel"),
            y_label: "e (m)",
            y_floor: 1e-6,
            curves: vec![
                Curve {
                    label: "law-a",
                    points: &a,
                },
                Curve {
                    label: "law-b",
                    points: &b,
                },
            ],
        })
        .collect();
    let path = scratch("ok").join("f.svg");
    draw_panels(&path, 2, (400, 300), &panels).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for needle in [
        "first panel",
        "second panel",
        "third panel",
        "law-a",
        "law-b",
        "t (s)",
    ] {
        assert!(svg.contains(needle), "{needle} missing");
    }
}

#[test]
fn refuses_bad_panels() {
    let dir = scratch("bad");
    let pts = [(0.0, 1.0), (1.0, 0.5)];
    let nan = [(f64::NAN, 1.0)];
    let panel = |floor: f64, points: &'static [(f64, f64)]| Panel {
        title: "p".into(),
        y_label: "y",
        y_floor: floor,
        curves: vec![Curve { label: "c", points }],
    };
    let pts: &'static [(f64, f64)] = Box::leak(Box::new(pts));
    let nan: &'static [(f64, f64)] = Box::leak(Box::new(nan));
    assert!(draw_panels(&dir.join("a.svg"), 1, (200, 200), &[]).is_err());
    let e = draw_panels(&dir.join("b.svg"), 1, (200, 200), &[panel(0.0, pts)]).unwrap_err();
    assert!(e.contains("y_floor"), "{e}");
    let e = draw_panels(&dir.join("c.svg"), 1, (200, 200), &[panel(1e-3, nan)]).unwrap_err();
    assert!(e.contains("no finite points"), "{e}");
}
