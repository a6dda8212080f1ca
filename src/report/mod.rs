//! The run report: one self-contained HTML page that says what was run, on what inputs,
//! with what loads and what fatigue result, and how to run it again.
//!
//! [`Report`] holds the values (the CLI gathers them from the scenario, the run and the
//! fatigue evaluation, and renders the figures with `crate::plot`); [`render_html`] turns
//! them into the page. Sections, each an element with a fixed `id` so tests and links can
//! find it: `scenario` (mounts, vehicles, parameters), `inputs` (the g-load at each mount),
//! `loads` (output statistics and time-history figures), `events`, `fatigue` (the damage
//! table with each case's change against the first, and figures), `solver` (integrator
//! statistics) and `reproduce` (the exact command).
//!
//! Architecture invariants:
//!
//! - Pure: values in, a `String` out. No IO, no clock: the page carries no date, so the same
//!   run gives the same page (the solver's wall times are the only numbers that vary).
//! - Self-contained: figures are inline SVG, the style sheet is inline, there are no scripts
//!   and no external references; the page opens offline.
//! - Every text that comes from a model or the command line is escaped.

mod html;

use std::fmt::Write as _;

pub use html::escape;
use html::{number, table};

/// One mount: where it sits on its vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct MountRow {
    /// The mount's name.
    pub name: String,
    /// The vehicle it is bolted to.
    pub vehicle: String,
    /// The point P in hull axes, m.
    pub at: [f64; 3],
    /// The shelf normal (unit), hull axes.
    pub normal: [f64; 3],
    /// "rigid" or the flexible shelf's constants.
    pub shelf: String,
}

/// One runtime parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRow {
    /// Its full name: `bag.ratio`.
    pub name: String,
    /// Its value, SI.
    pub value: f64,
    /// Its SI unit (`-` for a number).
    pub unit: String,
}

/// Summary numbers of a signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalRow {
    /// What it is: a mount's name, an output's name.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Smallest value.
    pub min: f64,
    /// Its time, s.
    pub t_min: f64,
    /// Largest value.
    pub max: f64,
    /// Its time, s.
    pub t_max: f64,
    /// Mean.
    pub mean: f64,
    /// Root mean square.
    pub rms: f64,
}

/// One fatigue case of one block, at the block's critical location.
#[derive(Debug, Clone, PartialEq)]
pub struct FatigueRow {
    /// The block.
    pub block: String,
    /// The critical location.
    pub location: String,
    /// The case.
    pub case: String,
    /// Damage per duty cycle.
    pub damage: f64,
    /// Life in duty cycles.
    pub life: f64,
    /// Life with the safety factors, `(life / hi, life / lo)`.
    pub life_safety: Option<(f64, f64)>,
    /// Damage against the block's first case, percent.
    pub change_pct: Option<f64>,
    /// Cycles counted in one pass.
    pub cycles: f64,
}

/// A figure of the report: an inline SVG with a caption.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFigure {
    /// The element id: `figure-loads`.
    pub id: String,
    /// The caption.
    pub caption: String,
    /// The SVG document (as `crate::plot::render_svg` makes it).
    pub svg: String,
}

/// Everything a report shows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file as given on the command line.
    pub file: String,
    /// `stow` and its version.
    pub tool: String,
    /// The command that reproduces this report.
    pub command: String,
    /// The vehicles and their motions, described.
    pub vehicles: Vec<(String, String)>,
    /// The mounts.
    pub mounts: Vec<MountRow>,
    /// The cargos: name, model and how they start.
    pub cargos: Vec<(String, String, String)>,
    /// The runtime parameters.
    pub parameters: Vec<ParamRow>,
    /// The g-load at each mount over the run.
    pub inputs: Vec<SignalRow>,
    /// The outputs over the run.
    pub outputs: Vec<SignalRow>,
    /// Figures of the loads.
    pub load_figures: Vec<ReportFigure>,
    /// Event counts by contact and kind.
    pub events: Vec<(String, usize)>,
    /// The first touchdown, s.
    pub first_touchdown: Option<f64>,
    /// The fatigue results.
    pub fatigue: Vec<FatigueRow>,
    /// Figures of the fatigue results.
    pub fatigue_figures: Vec<ReportFigure>,
    /// Integrator settings and statistics: label, value.
    pub solver: Vec<(String, String)>,
    /// Warnings the compiler gave, rendered.
    pub warnings: Vec<String>,
}

const STYLE: &str = "\
body{font-family:'DejaVu Sans',Verdana,sans-serif;margin:0 auto;max-width:1160px;padding:24px 32px;color:#1a1a1a;line-height:1.45}\
h1{font-size:1.9em;margin:0 0 .2em}h2{font-size:1.35em;margin:1.8em 0 .5em;border-bottom:2px solid #333;padding-bottom:.15em}\
h3{font-size:1.1em;margin:1.2em 0 .4em}p.lead{color:#444;margin-top:0}\
table{border-collapse:collapse;margin:.4em 0 1em;font-variant-numeric:tabular-nums}\
th,td{border:1px solid #bbb;padding:.28em .7em;text-align:right}th{background:#eee}\
td:first-child,th:first-child{text-align:left}td.text,th.text{text-align:left}\
figure{margin:1em 0 1.6em}figure svg{width:100%;height:auto;border:1px solid #ddd}\
figcaption{font-size:.95em;color:#333;margin-top:.3em}\
pre{background:#f4f4f4;border:1px solid #ccc;padding:.7em 1em;overflow-x:auto;white-space:pre-wrap}\
.increase{color:#a0290b;font-weight:bold}.decrease{color:#0b5a2a;font-weight:bold}\
nav a{margin-right:1em}";

/// The report as one HTML page.
pub fn render_html(report: &Report) -> String {
    let mut out =
        String::with_capacity(64 * 1024 + report.load_figures.iter().map(|f| f.svg.len()).sum::<usize>());
    let title = format!("stow report: {}", report.scenario);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        escape(&title)
    );
    let _ = writeln!(out, "<header id=\"top\"><h1>{}</h1>", escape(&title));
    let _ = writeln!(
        out,
        "<p class=\"lead\">Scenario <code>{}</code>, run by {}.</p>",
        escape(&report.file),
        escape(&report.tool)
    );
    out.push_str(
        "<nav><a href=\"#scenario\">Scenario</a><a href=\"#inputs\">Inputs</a><a href=\"#loads\">Loads</a><a href=\"#events\">Events</a><a href=\"#fatigue\">Fatigue</a><a href=\"#solver\">Solver</a><a href=\"#reproduce\">Reproduce</a></nav></header>\n",
    );
    scenario_section(&mut out, report);
    inputs_section(&mut out, report);
    loads_section(&mut out, report);
    events_section(&mut out, report);
    fatigue_section(&mut out, report);
    solver_section(&mut out, report);
    reproduce_section(&mut out, report);
    out.push_str("</body>\n</html>\n");
    out
}

fn scenario_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"scenario\">\n<h2>Scenario</h2>\n");
    out.push_str("<h3>Vehicles</h3>\n");
    let rows: Vec<Vec<String>> = r.vehicles.iter().map(|(n, m)| vec![escape(n), escape(m)]).collect();
    out.push_str(&table(&["vehicle", "motion"], &rows, &[1]));
    out.push_str("<h3>Mounts</h3>\n");
    let vector = |v: &[f64; 3]| format!("({}, {}, {})", number(v[0]), number(v[1]), number(v[2]));
    let rows: Vec<Vec<String>> = r
        .mounts
        .iter()
        .map(|m| {
            vec![escape(&m.name), escape(&m.vehicle), vector(&m.at), vector(&m.normal), escape(&m.shelf)]
        })
        .collect();
    out.push_str(&table(
        &["mount", "on", "position P [m], hull axes", "shelf normal", "shelf"],
        &rows,
        &[1, 4],
    ));
    if !r.cargos.is_empty() {
        out.push_str("<h3>Cargo</h3>\n");
        let rows: Vec<Vec<String>> =
            r.cargos.iter().map(|(n, m, s)| vec![escape(n), escape(m), escape(s)]).collect();
        out.push_str(&table(&["cargo", "model", "start"], &rows, &[1, 2]));
    }
    out.push_str("<h3>Parameters</h3>\n");
    let rows: Vec<Vec<String>> =
        r.parameters.iter().map(|p| vec![escape(&p.name), number(p.value), escape(&p.unit)]).collect();
    out.push_str(&table(&["parameter", "value", "unit"], &rows, &[2]));
    if !r.warnings.is_empty() {
        out.push_str("<h3>Warnings</h3>\n");
        for w in &r.warnings {
            let _ = writeln!(out, "<pre>{}</pre>", escape(w));
        }
    }
    out.push_str("</section>\n");
}

fn signal_rows(rows: &[SignalRow]) -> Vec<Vec<String>> {
    rows.iter()
        .map(|s| {
            vec![
                escape(&s.name),
                escape(&s.unit),
                number(s.min),
                number(s.t_min),
                number(s.max),
                number(s.t_max),
                number(s.mean),
                number(s.rms),
            ]
        })
        .collect()
}

const SIGNAL_HEADER: [&str; 8] = ["", "unit", "min", "at t [s]", "max", "at t [s]", "mean", "rms"];

fn inputs_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"inputs\">\n<h2>Inputs</h2>\n");
    out.push_str(
        "<p>The g-load at each mount: the hull's specific force carried to the mount point and projected on the shelf normal, in units of standard gravity (1 at rest, below 0 when the shelf falls faster than gravity).</p>\n",
    );
    let mut header = SIGNAL_HEADER;
    header[0] = "mount";
    out.push_str(&table(&header, &signal_rows(&r.inputs), &[1]));
    out.push_str("</section>\n");
}

fn figures(out: &mut String, list: &[ReportFigure]) {
    for f in list {
        let _ = writeln!(out, "<figure id=\"{}\">", escape(&f.id));
        out.push_str(strip_prolog(&f.svg));
        let _ = writeln!(out, "\n<figcaption>{}</figcaption>\n</figure>", escape(&f.caption));
    }
}

/// The SVG without an XML declaration, which has no place inside HTML.
fn strip_prolog(svg: &str) -> &str {
    let svg = svg.trim_start();
    if svg.starts_with("<?xml") { svg.find("?>").map_or(svg, |i| svg[i + 2..].trim_start()) } else { svg }
}

fn loads_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"loads\">\n<h2>Loads</h2>\n");
    let mut header = SIGNAL_HEADER;
    header[0] = "output";
    out.push_str(&table(&header, &signal_rows(&r.outputs), &[1]));
    figures(out, &r.load_figures);
    out.push_str("</section>\n");
}

fn events_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"events\">\n<h2>Events</h2>\n");
    if r.events.is_empty() {
        out.push_str("<p>No impacts and no lift-offs: the cargo stayed in contact (or never landed).</p>\n");
    } else {
        let rows: Vec<Vec<String>> = r.events.iter().map(|(n, c)| vec![escape(n), c.to_string()]).collect();
        out.push_str(&table(&["event", "count"], &rows, &[]));
        if let Some(t) = r.first_touchdown {
            let _ = writeln!(out, "<p>First touchdown at t = {} s.</p>", number(t));
        }
    }
    out.push_str("</section>\n");
}

fn life_text(v: f64) -> String {
    if v.is_finite() {
        number(v)
    } else if v.is_nan() {
        // A pseudo-damage has no life.
        "-".into()
    } else {
        "infinite".into()
    }
}

fn fatigue_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"fatigue\">\n<h2>Fatigue</h2>\n");
    if r.fatigue.is_empty() {
        out.push_str("<p>The scenario has no <code>fatigue</code> block.</p>\n</section>\n");
        return;
    }
    out.push_str(
        "<p>Damage per duty cycle at each block's critical location, by Miner's rule; life is 1 / damage in duty cycles, divided by the safety factor's range. The change is each case's damage against the block's first case (the quasi-static, restrained-mass load when the scenario follows the seed paper).</p>\n",
    );
    let rows: Vec<Vec<String>> = r
        .fatigue
        .iter()
        .map(|f| {
            let change = match f.change_pct {
                Some(p) if p > 0.0 => format!("<span class=\"increase\">{p:+.0}%</span>"),
                Some(p) => format!("<span class=\"decrease\">{p:+.0}%</span>"),
                None => "reference".into(),
            };
            vec![
                escape(&f.block),
                escape(&f.location),
                escape(&f.case),
                number(f.damage),
                life_text(f.life),
                f.life_safety
                    .map_or("-".into(), |(lo, hi)| format!("{} .. {}", life_text(lo), life_text(hi))),
                change,
                number(f.cycles),
            ]
        })
        .collect();
    out.push_str(&table(
        &[
            "block",
            "critical location",
            "case",
            "damage / duty cycle",
            "life [duty cycles]",
            "life with safety",
            "change",
            "cycles / pass",
        ],
        &rows,
        &[1, 2],
    ));
    figures(out, &r.fatigue_figures);
    out.push_str("</section>\n");
}

fn solver_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"solver\">\n<h2>Solver</h2>\n");
    let rows: Vec<Vec<String>> = r.solver.iter().map(|(k, v)| vec![escape(k), escape(v)]).collect();
    out.push_str(&table(&["", "value"], &rows, &[1]));
    out.push_str("</section>\n");
}

fn reproduce_section(out: &mut String, r: &Report) {
    out.push_str("<section id=\"reproduce\">\n<h2>Reproduce</h2>\n");
    out.push_str("<p>From the folder the report was made in:</p>\n");
    let _ = writeln!(out, "<pre><code>{}</code></pre>", escape(&r.command));
    out.push_str("</section>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Report {
        Report {
            scenario: "box <1>".into(),
            file: "models/a&b.stow".into(),
            tool: "stow 0.1.0".into(),
            command: "stow report 'models/a&b.stow' -o r.html".into(),
            load_figures: vec![ReportFigure {
                id: "figure-loads".into(),
                caption: "loads".into(),
                svg: "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>".into(),
            }],
            ..Report::default()
        }
    }

    #[test]
    fn every_section_is_there_and_text_is_escaped() {
        let page = render_html(&sample());
        for id in ["scenario", "inputs", "loads", "events", "fatigue", "solver", "reproduce"] {
            assert!(page.contains(&format!("<section id=\"{id}\">")), "section {id} is missing");
        }
        assert!(page.contains("stow report: box &lt;1&gt;"));
        assert!(page.contains("models/a&amp;b.stow"));
        assert!(!page.contains("<?xml"), "the SVG's XML declaration must not be inside the page");
        assert!(page.contains("<figure id=\"figure-loads\">\n<svg"));
    }

    #[test]
    fn the_page_has_no_external_references() {
        let page = render_html(&sample());
        for pattern in ["<script", "<link", "src=", "http://", "https://"] {
            let hits: Vec<_> = page.match_indices(pattern).collect();
            // The SVG namespace is an identifier, not a reference that is fetched.
            let allowed = if pattern == "http://" { page.matches("http://www.w3.org/").count() } else { 0 };
            assert_eq!(hits.len(), allowed, "the page contains `{pattern}`");
        }
    }
}
