//! `rotordyn report` end to end, checked as a person would: the files are there, the PNGs show
//! axes and labels, and `index.html` renders in headless Chromium with its figures.

use crate::support::{bin, tempdir};
use std::path::{Path, PathBuf};
use std::process::Command;

fn report(dir: &Path) -> PathBuf {
    let out = bin()
        .args([
            "report",
            "--out",
            "rep",
            "--quiet",
            // a coarser grid than the default keeps the test short; the pipeline is the same
            "--set",
            "sweep.points=90",
            "--set",
            "campbell.points=11",
        ])
        .current_dir(dir)
        .output()
        .expect("run rotordyn");
    assert!(
        out.status.success(),
        "report failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("Resonances of the sweep") && stdout.contains("index.html"),
        "{stdout}"
    );
    dir.join("rep")
}

/// Fraction of non-white pixels in a rectangle of the image (fractions of width and height).
fn ink(img: &image::RgbImage, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let (w, h) = img.dimensions();
    let (xa, xb) = ((x0 * w as f64) as u32, (x1 * w as f64) as u32);
    let (ya, yb) = ((y0 * h as f64) as u32, (y1 * h as f64) as u32);
    let mut dark = 0usize;
    let mut all = 0usize;
    for y in ya..yb {
        for x in xa..xb {
            let p = img.get_pixel(x, y);
            all += 1;
            if p.0.iter().map(|v| *v as u32).sum::<u32>() < 600 {
                dark += 1;
            }
        }
    }
    dark as f64 / all.max(1) as f64
}

fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

#[test]
fn report_writes_every_artefact_and_renders_in_a_browser() {
    let dir = tempdir();
    let rep = report(dir.path());
    every_artefact_is_written(&rep);
    the_summary_has_the_resonances_with_their_fields(&rep);
    the_pngs_show_axes_and_labels(&rep);
    let svgs = the_page_is_self_contained(&rep);
    the_page_renders_in_chromium(dir.path(), &rep, svgs);
}

/// The report's files, each more than 100 bytes.
fn every_artefact_is_written(rep: &Path) {
    let mut expect = vec![
        "index.html",
        "summary.json",
        "modes.csv",
        "modes.txt",
        "campbell.csv",
        "campbell.svg",
        "campbell.png",
        "sweep.csv",
        "sweep.json",
        "resonances.csv",
    ];
    let coords = ["xA", "yA", "xB", "yB", "zA"];
    let sweep_plots: Vec<String> = coords
        .iter()
        .flat_map(|c| [format!("sweep_{c}.svg"), format!("sweep_{c}.png")])
        .collect();
    expect.extend(sweep_plots.iter().map(String::as_str));
    let paper: Vec<String> = ["0.9858", "0.5619", "0.3746", "0.5098"]
        .iter()
        .flat_map(|w| {
            [
                format!("orbit_{w}.csv"),
                format!("orbit_{w}.png"),
                format!("orbit_{w}_spectrum.png"),
                format!("orbit_{w}_lines.csv"),
            ]
        })
        .collect();
    expect.extend(paper.iter().map(String::as_str));
    for f in &expect {
        let m = std::fs::metadata(rep.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(m.len() > 100, "{f} is empty");
    }
}

/// `summary.json`: inputs, derived quantities and the resonances with their fields.
fn the_summary_has_the_resonances_with_their_fields(rep: &Path) {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(rep.join("summary.json")).unwrap()).unwrap();
    assert!(v["inputs"]["rotor"]["shaft_length_m"].is_number());
    assert!(v["derived"]["omega1_rad_s"].as_f64().unwrap() > 0.0);
    let res = v["resonances"].as_array().unwrap();
    assert!(res.len() >= 3, "too few resonances: {res:?}");
    for r in res {
        assert!(r["omega_bar"].as_f64().unwrap() > 0.0);
        assert!(["soft", "hard", "linear"].contains(&r["character"].as_str().unwrap()));
        for k in ["mode", "n", "shape", "whirl", "loops"] {
            assert!(!r[k].is_null(), "resonance without {k}: {r}");
        }
    }
    // the main resonance of the largest mode 3 response is found and is soft, as in the paper
    let main3 = res
        .iter()
        .find(|r| r["n"] == 1 && (r["mode"] == 3 || r["mode"] == 2))
        .expect("main cylindrical resonance");
    assert_eq!(main3["character"], "soft");
    // every resonance got its orbit files
    for r in res {
        let stem = format!("resonance_{:.4}", r["omega_bar"].as_f64().unwrap());
        assert!(
            rep.join(format!("{stem}.png")).exists(),
            "{stem}.png missing"
        );
    }
}

/// Ink in the plot area, in the x-label band, in the y-label band and in the title band.
fn the_pngs_show_axes_and_labels(rep: &Path) {
    for f in [
        "sweep_yB.png",
        "campbell.png",
        "orbit_0.5619.png",
        "orbit_0.5619_spectrum.png",
    ] {
        let img = image::open(rep.join(f)).unwrap().to_rgb8();
        assert!(
            img.width() >= 600 && img.height() >= 500,
            "{f}: {}x{}",
            img.width(),
            img.height()
        );
        assert!(
            ink(&img, 0.12, 0.95, 0.1, 0.85) > 0.005,
            "{f}: empty plot area"
        );
        assert!(
            ink(&img, 0.3, 0.7, 0.9, 1.0) > 0.002,
            "{f}: no x-axis label"
        );
        assert!(
            ink(&img, 0.0, 0.06, 0.3, 0.7) > 0.002,
            "{f}: no y-axis label"
        );
        assert!(ink(&img, 0.2, 0.8, 0.0, 0.06) > 0.002, "{f}: no title");
    }
}

/// `index.html`: figures inline, nothing fetched, every section; its number of inline figures.
fn the_page_is_self_contained(rep: &Path) -> usize {
    let html = std::fs::read_to_string(rep.join("index.html")).unwrap();
    let svgs = html.matches("<svg").count();
    assert!(svgs >= 10, "{svgs} inline figures");
    for bad in ["<img", "<script src", "<link", "src=\"http"] {
        assert!(
            !html.contains(bad),
            "index.html refers to an external resource ({bad})"
        );
    }
    for heading in [
        "Natural frequencies and modes",
        "Frequency response",
        "Resonances",
        "The paper's orbits",
    ] {
        assert!(html.contains(heading), "section {heading} missing");
    }

    svgs
}

/// Headless Chromium (when installed) loads the page with all `svgs` figures and renders text
/// and figures (a screenshot into `dir`).
fn the_page_renders_in_chromium(dir: &Path, rep: &Path, svgs: usize) {
    let Some(browser) = chromium() else {
        eprintln!(
            "note: chromium is not installed; the browser check is skipped (.ci/run installs it)"
        );
        return;
    };
    let profile = tempdir();
    let url = format!("file://{}", rep.join("index.html").display());
    let flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ];
    let dom = Command::new(&browser)
        .args(flags)
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(["--dump-dom", &url])
        .output()
        .expect("run chromium");
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("rotordyn report"),
        "the page did not load: {}",
        &dom[..dom.len().min(300)]
    );
    assert_eq!(
        dom.matches("<svg").count(),
        svgs,
        "the browser's document lost figures"
    );
    let shot = dir.join("shot.png");
    let status = Command::new(&browser)
        .args(flags)
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args([
            "--window-size=1200,2000",
            &format!("--screenshot={}", shot.display()),
            &url,
        ])
        .output()
        .expect("run chromium");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let img = image::open(&shot).unwrap().to_rgb8();
    // the rendered page has text and figures, not a blank or an error page
    assert!(
        ink(&img, 0.0, 1.0, 0.0, 1.0) > 0.01,
        "the rendered page is blank"
    );
}
