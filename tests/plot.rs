//! `stow plot`: every figure kind written as SVG and as PNG by the binary, then read back.
//! An SVG must be well-formed XML with an `<svg>` root, carry its title, its axis labels
//! with units and a legend, and draw a path per series; a PNG must decode, have the figure's
//! size and not be blank (many colours, ink in a plausible share, the series' colours
//! present). Also: the same input gives byte-identical files, and bad requests are usage
//! errors that write nothing.

use std::path::Path;

use crate::figures::{Picture, parse_svg, read_png, scratch, stderr, stow};

/// The styles' colours as SVG writes them (see `src/plot/style.rs`).
const BLACK: &str = "#000000";
const VERMILLION: &str = "#D55E00";
const SKY_BLUE: &str = "#56B4E9";

fn run_plot(args: &[&str], out: &Path) {
    let mut all: Vec<&str> = args.to_vec();
    let out = out.to_str().expect("UTF-8 temp path");
    all.extend(["-o", out]);
    let o = stow(&all);
    assert_eq!(o.status.code(), Some(0), "stow {}: {}", all.join(" "), stderr(&o));
    assert_eq!(stderr(&o), format!("wrote {out}\n"));
}

/// A PNG that is a picture: the size asked for, many colours, ink but not too much.
fn assert_is_a_picture(p: &Picture, size: (u32, u32)) {
    assert_eq!((p.width, p.height), size);
    assert_eq!(p.rgb.len(), (size.0 * size.1 * 3) as usize);
    assert!(
        p.colours() > 50,
        "only {} colours: text and curves are anti-aliased, so expect many",
        p.colours()
    );
    let ink = p.ink();
    assert!((0.02..0.6).contains(&ink), "{:.1}% of the pixels are not white", ink * 100.0);
}

#[test]
fn plot_run_draws_the_drop_test_contact_force() {
    let dir = scratch("plot-run");
    let svg_path = dir.join("drop.svg");
    run_plot(&["plot", "run", "models/drop_test.stow"], &svg_path);
    let svg = parse_svg(&std::fs::read_to_string(&svg_path).expect("written"));
    assert_eq!(svg.size, (1200, 540), "one panel: the default size of a one-unit figure");
    assert!(svg.has_text("drop_test: contact"), "title: {:?}", svg.texts);
    assert!(svg.has_text("time [s]") && svg.has_text("contact [N]"), "axis labels: {:?}", svg.texts);
    // The legend: the series and the events (3 touchdowns, 2 lift-offs; see `stow run`).
    assert!(
        svg.has_text("contact") && svg.has_text("impact (3)") && svg.has_text("lift-off (2)"),
        "{:?}",
        svg.texts
    );
    assert_eq!(svg.long_polylines(BLACK, 500), 1, "one path for the one series");

    let png_path = dir.join("drop.png");
    run_plot(&["plot", "run", "models/drop_test.stow"], &png_path);
    let png = read_png(&png_path);
    assert_is_a_picture(&png, (1200, 540));
    assert!(png.has_colour([0, 0, 0]), "the black series is drawn");
}

#[test]
fn plot_run_overlays_outputs_of_one_unit_and_stacks_the_others() {
    let dir = scratch("plot-run-overlay");
    let path = dir.join("box.svg");
    let args = ["plot", "run", "models/stowage_box.stow", "--outputs", "contact,gload,quasi_static"];
    run_plot(&args, &path);
    let svg = parse_svg(&std::fs::read_to_string(&path).expect("written"));
    assert_eq!(svg.size, (1200, 920), "two panels: newtons and g");
    assert!(svg.has_text("contact, quasi_static [N]") && svg.has_text("gload [-]"), "{:?}", svg.texts);
    for colour in [BLACK, VERMILLION, SKY_BLUE] {
        assert_eq!(svg.long_polylines(colour, 500), 1, "one path for the series drawn in {colour}");
    }
    // 55 touchdowns: too many for lines, so they are ticks, and the legend counts them.
    assert!(svg.has_text("impact (55)") && svg.has_text("lift-off (55)"), "{:?}", svg.texts);

    // A window: only the samples in it, so the path is shorter.
    let zoom = dir.join("zoom.svg");
    run_plot(
        &["plot", "run", "models/stowage_box.stow", "--outputs", "contact", "--from", "29s", "--to", "30.5s"],
        &zoom,
    );
    let svg = parse_svg(&std::fs::read_to_string(&zoom).expect("written"));
    let points = svg.polylines.iter().filter(|(s, _)| s == BLACK).map(|p| p.1).max().unwrap_or(0);
    assert!((1000..=1502).contains(&points), "1.5 s at 1 kHz is 1501 samples, not reduced: {points}");

    let png = dir.join("box.png");
    run_plot(&args, &png);
    let picture = read_png(&png);
    assert_is_a_picture(&picture, (1200, 920));
    assert!(
        picture.has_colour([213, 94, 0]) && picture.has_colour([86, 180, 233]),
        "the series' colours are drawn"
    );
}

#[test]
fn plot_run_can_draw_the_fatigue_stresses() {
    let dir = scratch("plot-run-stress");
    let path = dir.join("stress.svg");
    run_plot(
        &[
            "plot",
            "run",
            "models/stowage_box.stow",
            "--outputs",
            "bolt_hole.quasi_static.stress,bolt_hole.particle.stress",
        ],
        &path,
    );
    let svg = parse_svg(&std::fs::read_to_string(&path).expect("written"));
    assert!(svg.has_text("stress [MPa]"), "stresses are drawn in MPa: {:?}", svg.texts);
    assert_eq!(svg.long_polylines(BLACK, 500) + svg.long_polylines(VERMILLION, 500), 2);
}

#[test]
fn plot_material_draws_the_three_curves_with_log_axes() {
    let dir = scratch("plot-material");
    let svg_path = dir.join("m.svg");
    run_plot(&["plot", "material", "steel_uml(uts = 300 MPa)"], &svg_path);
    let svg = parse_svg(&std::fs::read_to_string(&svg_path).expect("written"));
    assert_eq!(svg.size, (1400, 1100));
    assert!(svg.has_text("Material steel_uml(uts = 300 MPa)"), "{:?}", svg.texts);
    for panel in ["Cyclic stress–strain", "Strain–life (Coffin–Manson–Basquin)", "Smith–Watson–Topper"]
    {
        assert!(svg.has_text(panel), "panel {panel}: {:?}", svg.texts);
    }
    for label in
        ["stress amplitude σa [MPa]", "strain amplitude εa [%]", "reversals to failure 2N", "σmax·εa [MPa]"]
    {
        assert!(svg.has_text(label), "axis {label}: {:?}", svg.texts);
    }
    // Log axes are labelled in powers of ten.
    assert!(svg.has_text("10⁸") && svg.has_text("10⁻³"), "{:?}", svg.texts);
    // The constants, from the Uniform Material Law (REFERENCES.md): σ'f = 1.5 × 300 MPa.
    assert!(svg.has_text("450 MPa") && svg.has_text("495 MPa"), "{:?}", svg.texts);
    assert!(svg.long_polylines(BLACK, 100) >= 3, "the cyclic, total strain–life and SWT curves");

    let png_path = dir.join("m.png");
    run_plot(&["plot", "material", "steel_uml(uts = 300 MPa)"], &png_path);
    assert_is_a_picture(&read_png(&png_path), (1400, 1100));
}

#[test]
fn plot_rainflow_draws_the_histogram_and_the_matrix() {
    let dir = scratch("plot-rainflow");
    // ASTM E1049-85's example history (REFERENCES.md): 3.5 cycles with ranges 3 to 9.
    let csv = dir.join("astm.csv");
    std::fs::write(&csv, "t,s\n0,-2\n1,1\n2,-3\n3,5\n4,-1\n5,3\n6,-4\n7,4\n8,-2\n").expect("writable");
    let csv = csv.to_str().expect("UTF-8");
    let svg_path = dir.join("r.svg");
    run_plot(&["plot", "rainflow", csv, "--column", "s", "--bins", "3"], &svg_path);
    let svg = parse_svg(&std::fs::read_to_string(&svg_path).expect("written"));
    assert!(svg.has_text("Rainflow cycles of s (astm.csv)"), "{:?}", svg.texts);
    assert!(
        svg.has_text("range of s") && svg.has_text("mean of s") && svg.has_text("cycles"),
        "{:?}",
        svg.texts
    );
    // 4 cycles in all (0.5 + 1.5 + 0.5 + 1 + 0.5); three bins of width 3: (0,3] holds the
    // half cycle of range 3, (3,6] 1.5 + 0.5 of ranges 4 and 6, (6,9] 1 + 0.5 of 8 and 9.
    assert!(svg.has_text("4 cycles in 3 bins"), "{:?}", svg.texts);
    for count in ["0.5", "2", "1.5"] {
        assert!(svg.has_text(count), "a bar labelled {count}: {:?}", svg.texts);
    }

    let png_path = dir.join("r.png");
    run_plot(&["plot", "rainflow", csv, "--column", "s", "--bins", "3"], &png_path);
    assert_is_a_picture(&read_png(&png_path), (1500, 720));
}

#[test]
fn plot_fatigue_draws_damage_and_life_per_case() {
    let dir = scratch("plot-fatigue");
    let svg_path = dir.join("d.svg");
    run_plot(&["plot", "fatigue", "models/stowage_box.stow"], &svg_path);
    let svg = parse_svg(&std::fs::read_to_string(&svg_path).expect("written"));
    assert!(svg.has_text("stowage_box: fatigue damage and life"), "{:?}", svg.texts);
    assert!(
        svg.has_text("damage per duty cycle [-]") && svg.has_text("life [duty cycles]"),
        "{:?}",
        svg.texts
    );
    assert!(svg.has_text("quasi_static") && svg.has_text("particle"), "{:?}", svg.texts);
    // The shipped box's quasi-static damage is calibrated to the paper's 0.27 (0.2730,
    // counted as a repeated segment).
    assert!(svg.has_text("0.273"), "{:?}", svg.texts);
    assert!(
        svg.texts.iter().any(|t| t.starts_with("2.32") && t.ends_with('%')),
        "the particle case's change: {:?}",
        svg.texts
    );
    // The damage bars (one per case at the one location) are filled in the second style's
    // colour, the life bars in the sixth's (blue).
    assert_eq!(
        svg.rect_fills.iter().filter(|f| *f == VERMILLION).count(),
        2 + 1,
        "two bars and the legend swatch"
    );
    assert!(svg.rect_fills.iter().any(|f| f == "#0072B2"), "the life bars");

    let png_path = dir.join("d.png");
    run_plot(&["plot", "fatigue", "models/stowage_box.stow"], &png_path);
    assert_is_a_picture(&read_png(&png_path), (1400, 670));
}

#[test]
fn figures_are_byte_identical_run_to_run() {
    let dir = scratch("plot-deterministic");
    for ext in ["svg", "png"] {
        let a = dir.join(format!("a.{ext}"));
        let b = dir.join(format!("b.{ext}"));
        run_plot(&["plot", "run", "models/drop_test.stow", "--size", "800x500"], &a);
        run_plot(&["plot", "run", "models/drop_test.stow", "--size", "800x500"], &b);
        assert_eq!(std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"), "{ext} differs");
    }
    assert_eq!((read_png(&dir.join("a.png")).width, read_png(&dir.join("a.png")).height), (800, 500));
}

#[test]
fn bad_requests_are_usage_errors_that_write_nothing() {
    let dir = scratch("plot-errors");
    let out = |name: &str| dir.join(name).to_str().expect("UTF-8").to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["plot".into(), "run".into(), "models/drop_test.stow".into(), "-o".into(), out("x.pdf")],
            "the figure's file name must end in `.svg` or `.png`",
        ),
        (
            vec![
                "plot".into(),
                "run".into(),
                "models/drop_test.stow".into(),
                "--outputs".into(),
                "contakt".into(),
                "-o".into(),
                out("x.svg"),
            ],
            "there is no output `contakt`; the outputs are contact",
        ),
        (
            vec![
                "plot".into(),
                "run".into(),
                "models/drop_test.stow".into(),
                "--size".into(),
                "big".into(),
                "-o".into(),
                out("x.svg"),
            ],
            "`--size big` must be WIDTHxHEIGHT in pixels",
        ),
        (
            vec!["plot".into(), "fatigue".into(), "models/drop_test.stow".into(), "-o".into(), out("x.svg")],
            "has no `fatigue` block",
        ),
    ];
    for (args, message) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = stow(&args);
        assert_eq!(o.status.code(), Some(2), "stow {}: {}", args.join(" "), stderr(&o));
        assert!(stderr(&o).contains(message), "stow {}: {}", args.join(" "), stderr(&o));
    }
    let o = stow(&["plot", "run", "models/drop_test.stow", "--size", "50x50", "-o", &out("tiny.svg")]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("each side must be from 200 to 10000 px"), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&dir).expect("listable").flatten().map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "nothing is written on an error: {left:?}");
}

#[test]
fn every_figure_the_documents_show_is_made_by_the_tool() {
    let root = crate::support::crate_root();
    let script = std::fs::read_to_string(root.join("docs/figures/make.sh")).expect("the figure script");
    let mut shown = 0;
    for (document, prefix) in [("README.md", "](docs/figures/"), ("docs/tutorial.md", "](figures/")] {
        let text = std::fs::read_to_string(root.join(document)).expect("the document");
        for (at, _) in text.match_indices(prefix) {
            let rest = &text[at + prefix.len()..];
            let name = &rest[..rest.find(')').expect("a closed link")];
            let picture = read_png(&root.join("docs/figures").join(name));
            assert!(picture.colours() > 50, "{document}: {name} is blank");
            assert!(
                script.contains(&format!("-o $out/{name}")),
                "{document}: docs/figures/make.sh does not make {name}"
            );
            shown += 1;
        }
    }
    assert!(shown >= 7, "the documents show {shown} figures");
}
