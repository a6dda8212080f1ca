//! The top view of a 3-D cargo (issue 18), through the binary, on `data/top_view/crate_on_slope.stow`:
//! a crate dropped in a box on a 15° side slope slides down it (along +y of the mount frame,
//! e1 = hull x being level) and strikes the wall at y = 0.2 m.
//!
//! `stow plot run` draws the time histories and the top view side by side: the SVG's walls
//! outline, read back in pixels, is the walls on one scale across and up; the path, mapped
//! back to metres through it, starts at `at`, stays at x = 0.1 m (nothing pushes along e1),
//! and reaches the largest y that `stow run` reports; the strike's cross sits on the wall.
//! The PNG is a picture with the outline's colour. `stow run` writes the outputs the author
//! named only, and `stow report` has the figure.

use crate::figures::{parse_svg, read_png, scratch, stderr, stow};

const SCENARIO: &str = "tests/data/top_view/crate_on_slope.stow";

/// The walls' outline as SVG writes it (`crate::plot::WALL`), and the first series' colour.
const WALL: &str = "#5A5A5A";
const BLACK: &str = "#000000";

/// The points of every `<polyline>` of this stroke colour, px.
fn polylines(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(stroke))
        .map(|n| {
            let points = n.attribute("points").unwrap_or("");
            points
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect()
        })
        .collect()
}

/// The largest `y` of the run, as `stow run --json` reports it, m.
fn largest_y() -> f64 {
    let o = stow(&["run", SCENARIO, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let outputs = summary["outputs"].as_object().expect("outputs");
    let names: Vec<&String> = outputs.keys().collect();
    assert_eq!(names, ["floor", "wall", "y"], "`stow run` records the author's outputs only");
    outputs["y"]["max"].as_f64().expect("a number")
}

#[test]
fn plot_run_draws_the_paths_inside_the_walls_beside_the_time_histories() {
    let dir = scratch("top-view");
    let path = dir.join("crate.svg");
    let out = path.to_str().expect("UTF-8 temp path");
    let o = stow(&["plot", "run", SCENARIO, "-o", out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&path).expect("written");
    let svg = parse_svg(&text);
    assert_eq!(svg.size, (2100, 920), "the time histories (1200 px) and the top view (900 px)");
    for label in [
        "crate_on_slope: floor, wall, y",
        "crate_on_slope: top view",
        "cargo c in box",
        "x (e1, forward) [m]",
        "y (e2) [m]",
        "walls",
        "body (marker: start)",
        "wall strike (1)",
    ] {
        assert!(svg.has_text(label), "`{label}` in {:?}", svg.texts);
    }

    // The outline: a closed rectangle of the walls, 0.6 m by 0.4 m on one scale.
    let outlines = polylines(&text, WALL);
    let outline = outlines.iter().find(|p| p.len() == 5).expect("the walls' outline");
    assert_eq!(outline[0], outline[4], "closed");
    let (left, right) = (outline[0].0, outline[1].0);
    let (bottom, top) = (outline[0].1, outline[2].1);
    assert!(left >= 1200.0, "in the right-hand figure: {outline:?}");
    let across = (right - left) / 0.6;
    let up = (bottom - top) / 0.4;
    assert!((across - up).abs() <= 2.0 / 0.4, "{across} px/m across, {up} px/m up");
    let metres = |(px, py): (f64, f64)| (-0.3 + (px - left) / across, -0.2 + (bottom - py) / up);
    let pixel = 1.0 / across;

    // The path: the one long black polyline right of the split.
    let path = polylines(&text, BLACK)
        .into_iter()
        .find(|p| p.len() > 20 && p[0].0 > 1200.0)
        .expect("the particle's path");
    let points: Vec<(f64, f64)> = path.into_iter().map(metres).collect();
    let start = points[0];
    assert!((start.0 - 0.1).abs() <= pixel && start.1.abs() <= pixel, "starts at `at`: {start:?}");
    assert!(points.iter().all(|p| (p.0 - 0.1).abs() <= pixel), "no force along e1: x stays 0.1 m");
    let highest = points.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let expected = largest_y();
    assert!((highest - expected).abs() <= pixel, "the path reaches y = {highest} m, the run {expected} m");

    // The strike: a cross in the path's colour whose centre is on the wall y = 0.2 m.
    let crosses: Vec<(f64, f64)> = polylines(&text, BLACK)
        .into_iter()
        .filter(|p| p.len() == 5 && p[0].0 > 1200.0 && p[0] != p[4])
        .map(|p| metres(p[2]))
        .collect();
    let [strike] = crosses.as_slice() else { panic!("one strike: {crosses:?}") };
    assert!((strike.0 - 0.1).abs() <= pixel && (strike.1 - 0.2).abs() <= pixel, "on the wall: {strike:?}");

    let png = dir.join("crate.png");
    let o = stow(&["plot", "run", SCENARIO, "-o", png.to_str().expect("UTF-8")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let picture = read_png(&png);
    assert_eq!((picture.width, picture.height), (2100, 920));
    assert!(picture.colours() > 50 && picture.has_colour([90, 90, 90]), "a picture with the walls drawn");
}

#[test]
fn the_report_of_a_3d_cargo_has_its_top_view() {
    let dir = scratch("top-view-report");
    let path = dir.join("report.html");
    let o = stow(&["report", SCENARIO, "-o", path.to_str().expect("UTF-8")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(&path).expect("written");
    let at = html.find("<figure id=\"figure-top-view\">").expect("the top view's figure");
    let figure = &html[at..at + html[at..].find("</figure>").expect("closed")];
    let svg =
        &figure[figure.find("<svg").expect("an inline SVG")..figure.find("</svg>").expect("closed") + 6];
    let summary = parse_svg(svg);
    assert!(summary.has_text("cargo c in box") && summary.has_text("wall strike (1)"), "{:?}", summary.texts);
    assert_eq!(polylines(svg, WALL).iter().filter(|p| p.len() == 5).count(), 1, "the walls' outline");
    assert!(figure.contains("<figcaption>The top view (cargo c in box)"), "{figure:.300}");
    // The paths are recorded for the figure, not listed among the outputs.
    assert!(!html.contains("<td>c.body.x</td>") && html.contains("<td>y</td>"));
}
