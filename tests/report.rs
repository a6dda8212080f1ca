//! `stow report`: one self-contained HTML page. The page is checked as text (every section,
//! every figure an inline SVG that is well-formed XML, nothing fetched from outside, the
//! command that reproduces it), and then as a browser sees it: headless Chromium loads it
//! offline, and the DOM it builds must hold every section and figure, and its screenshot
//! must be a picture. Without Chromium (a user's machine) the browser test says so and
//! passes; `.ci/run` installs Chromium, so in CI it runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::figures::{decode_png, parse_svg, scratch, stderr, stow};

const SECTIONS: [&str; 7] = ["scenario", "inputs", "loads", "events", "fatigue", "solver", "reproduce"];

/// The figures of the stowage box's report.
const BOX_FIGURES: [&str; 5] = [
    "figure-outputs",
    "figure-outputs-peak",
    "figure-stress-bolt_hole",
    "figure-damage",
    "figure-material-bolt_hole",
];

fn make_report(model: &str, dir: &Path) -> (PathBuf, String) {
    let path = dir.join("report.html");
    let out = path.to_str().expect("UTF-8 temp path");
    let o = stow(&["report", model, "-o", out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), format!("wrote {out}\n"));
    let html = std::fs::read_to_string(&path).expect("the report is written");
    (path, html)
}

/// Every `<svg ...>...</svg>` of the page.
fn inline_svgs(html: &str) -> Vec<&str> {
    let mut found = Vec::new();
    let mut rest = html;
    while let Some(start) = rest.find("<svg") {
        let Some(len) = rest[start..].find("</svg>") else { break };
        found.push(&rest[start..start + len + "</svg>".len()]);
        rest = &rest[start + len..];
    }
    found
}

#[test]
fn the_stowage_box_report_has_every_section_and_figure() {
    let dir = scratch("report-box");
    let (_, html) = make_report("models/stowage_box.stow", &dir);
    assert!(html.starts_with("<!DOCTYPE html>"));
    for id in SECTIONS {
        assert!(html.contains(&format!("<section id=\"{id}\">")), "section {id}");
    }
    for id in BOX_FIGURES {
        assert!(html.contains(&format!("<figure id=\"{id}\">")), "figure {id}");
    }
    let svgs = inline_svgs(&html);
    assert_eq!(svgs.len(), BOX_FIGURES.len());
    for svg in &svgs {
        let summary = parse_svg(svg);
        assert!(!summary.texts.is_empty());
    }
    // The scenario: the mount pose of the paper (docs/physics.md §6), the cargo parameters with
    // their units, and the g-load at the mount.
    assert!(html.contains("(-2.00000, -1.25000, 1.25000)"), "the mount's position");
    assert!(
        html.contains("<td>bag.total</td><td>91.0000</td><td class=\"text\">kg</td>"),
        "a parameter with its unit"
    );
    assert!(html.contains("<td>bag.k</td><td>75000.0</td><td class=\"text\">N/m</td>"));
    assert!(html.contains("<td>box.gload</td>"), "the mount's g-load statistics");
    // The fatigue table: the quasi-static reference and the particle case's change.
    assert!(
        html.contains("<td class=\"text\">quasi_static</td><td>0.273005</td>"),
        "the calibrated 0.27, counted as a repeated segment"
    );
    assert!(html.contains("<span class=\"increase\">+"), "the particle case's increase");
    // Solver statistics and the command.
    assert!(html.contains("right-hand sides") && html.contains("Dormand–Prince"));
    let out = dir.join("report.html");
    assert!(html.contains(&format!("stow report models/stowage_box.stow -o {}", out.display())));
    // Self-contained: no scripts, no links, nothing with a source to fetch.
    for pattern in ["<script", "<link", "src=", "url(", "@import", "https://"] {
        assert!(!html.contains(pattern), "the page contains `{pattern}`");
    }
    let left: Vec<_> = std::fs::read_dir(&dir).expect("listable").flatten().map(|e| e.file_name()).collect();
    assert_eq!(left.len(), 1, "only the report, no temporary file: {left:?}");
}

#[test]
fn a_report_without_fatigue_says_so() {
    let dir = scratch("report-drop");
    let (_, html) = make_report("models/drop_test.stow", &dir);
    for id in SECTIONS {
        assert!(html.contains(&format!("<section id=\"{id}\">")), "section {id}");
    }
    assert!(html.contains("The scenario has no <code>fatigue</code> block."));
    assert!(html.contains("dropped from 0.05 m"), "the cargo's start");
    assert!(
        html.contains("First touchdown at t = 0.100964 s."),
        "sqrt(2h/g) = 0.10096 s (docs/physics.md §6)"
    );
    assert_eq!(inline_svgs(&html).len(), 1);
}

#[test]
fn a_report_needs_an_html_name() {
    let dir = scratch("report-name");
    let out = dir.join("report.svg");
    let o = stow(&["report", "models/drop_test.stow", "-o", out.to_str().expect("UTF-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the report's file name must end in `.html`"), "{}", stderr(&o));
    assert!(!out.exists());
}

/// Chromium, if this machine has it.
fn chromium() -> Option<PathBuf> {
    let names = ["chromium", "chromium-browser"];
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).flat_map(|dir| names.iter().map(move |n| dir.join(n))).find(|p| p.is_file())
}

/// Runs headless Chromium with `args` on `page`, killed after two minutes; its stdout goes
/// to `stdout` (a file: a pipe would fill and stall the browser while it is polled).
fn run_chromium(
    browser: &Path,
    profile: &Path,
    args: &[String],
    page: &Path,
    stdout: &Path,
) -> std::process::ExitStatus {
    let log = stdout.with_extension("log");
    let mut child = Command::new(browser)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"])
        .args(["--disable-component-update", "--disable-sync", "--no-first-run", "--hide-scrollbars"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(stdout).expect("writable"))
        .stderr(std::fs::File::create(&log).expect("writable"))
        .spawn()
        .expect("chromium starts");
    let started = Instant::now();
    // Poll rather than block, so a browser that hangs fails the test instead of the run.
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return status,
            Ok(None) if started.elapsed() > Duration::from_secs(120) => {
                let _ = child.kill();
                let _ = child.wait();
                panic!(
                    "chromium did not finish within two minutes; its log:\n{}",
                    std::fs::read_to_string(&log).unwrap_or_default()
                );
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(100)),
            Err(e) => panic!("waiting for chromium: {e}"),
        }
    }
}

#[test]
fn headless_chromium_renders_the_report() {
    let Some(browser) = chromium() else {
        // `.ci/run` installs a browser and sets STOW_REQUIRE_BROWSER, so CI cannot skip this.
        assert!(
            std::env::var_os("STOW_REQUIRE_BROWSER").is_none(),
            "STOW_REQUIRE_BROWSER is set but chromium is not installed"
        );
        println!("note: chromium is not installed; skipping the browser test (`.ci/run` installs it)");
        return;
    };
    let dir = scratch("report-chromium");
    let (page, _) = make_report("models/stowage_box.stow", &dir);
    let page = page.canonicalize().expect("an absolute path");

    let profile = dir.join("profile-dom");
    let dump = dir.join("dom.html");
    let status = run_chromium(&browser, &profile, &["--dump-dom".to_string()], &page, &dump);
    let log = || std::fs::read_to_string(dump.with_extension("log")).unwrap_or_default();
    assert!(status.success(), "chromium --dump-dom failed: {}", log());
    let dom = std::fs::read_to_string(&dump).expect("the DOM is written");
    for id in SECTIONS {
        assert!(dom.contains(&format!("<section id=\"{id}\">")), "section {id} is not in the DOM");
    }
    for id in BOX_FIGURES {
        assert!(dom.contains(&format!("<figure id=\"{id}\">")), "figure {id} is not in the DOM");
    }
    assert_eq!(dom.matches("<svg").count(), BOX_FIGURES.len(), "every figure is an SVG in the DOM");
    assert!(dom.contains("stow report: stowage_box"));

    let shot = dir.join("report.png");
    let profile = dir.join("profile-shot");
    let args = [format!("--screenshot={}", shot.display()), "--window-size=1200,3000".to_string()];
    let status = run_chromium(&browser, &profile, &args, &page, &dir.join("shot.txt"));
    assert!(status.success(), "chromium --screenshot failed: {}", log());
    let picture = decode_png(&std::fs::read(&shot).expect("the screenshot is written"));
    assert_eq!((picture.width, picture.height), (1200, 3000));
    assert!(picture.colours() > 100, "the screenshot has {} colours", picture.colours());
    let ink = picture.ink();
    assert!((0.03..0.7).contains(&ink), "{:.1}% of the screenshot is not white", ink * 100.0);
    // The first figure's series (black) and the second series' vermillion are on screen.
    assert!(picture.has_colour([213, 94, 0]), "the figures are drawn");
}
