//! The modal data file of a structure (a mount's `structure = modal("box_modes.csv")`): the
//! box's normal modes from a finite-element run bolted at the mount, one row per mode.
//!
//! ```text
//! mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],phi:floor_centre [kg^-0.5],stress:weld [MPa/(kg^0.5*m)]
//! ```
//!
//! `mode` comes first and labels the mode; the other columns come in any order: the natural
//! frequency `f`, the damping ratio `zeta` (no unit), the participation factors `gamma_1` to
//! `gamma_3` along the mount frame's e1, e2, e3, then any number of `phi:POINT` (the e3
//! component of the mass-normalised mode shape at a contact point) and `stress:HOTSPOT` (the
//! modal stress at a hot spot). Every quantity column is converted to SI by its own header
//! unit (`data::csv::half_unit_factor`, which reads half powers), so a file in N, mm and t
//! reads as one in kg and m. The meaning of the numbers is `MODEL.md` §7 and
//! `docs/modal-data.md`; how to make the file from Nastran is there too.
//!
//! Bytes in, values out, through the shared CSV layer (`data::csv::Table`); every error is a
//! [`CsvError`] with the file, the line and the column. This module does not open files, and
//! does not know the scenario: whether a point or hot spot a model names exists is the
//! checker's question.

use std::collections::HashMap;

use crate::data::csv::{CsvError, CsvProblem, Header, Row, Table, half_unit_factor};
use crate::units::{Dim, HalfDim};

/// A structure's modes as read from its modal data file, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalData {
    /// The modes, in file order.
    pub modes: Vec<ModalMode>,
    /// The contact points: per point, the e3 mode-shape component of each mode, kg^-1/2.
    pub points: Vec<ModalShape>,
    /// The hot spots: per hot spot, the modal stress of each mode, Pa/(kg^1/2·m).
    pub hotspots: Vec<ModalShape>,
}

/// One mode of a [`ModalData`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModalMode {
    /// The `mode` cell as written (a label such as `7`).
    pub label: String,
    /// Natural frequency, Hz (> 0).
    pub frequency: f64,
    /// Damping ratio ζ (0 ≤ ζ < 1).
    pub damping: f64,
    /// Participation factors along e1, e2, e3, kg^1/2.
    pub participation: [f64; 3],
}

/// A contact point's mode shape or a hot spot's modal stress: one value per mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalShape {
    /// The point's or hot spot's name (after `phi:` / `stress:`).
    pub name: String,
    /// One value per mode, in SI.
    pub values: Vec<f64>,
}

/// The columns a modal file must have beside `mode`, as the header names them.
const REQUIRED: [&str; 5] = ["f", "zeta", "gamma_1", "gamma_2", "gamma_3"];

/// What every column of a modal file may be, for the message about one that is not.
const THE_COLUMNS: &str = "`mode` first, then `f [Hz]`, `zeta`, `gamma_1` to `gamma_3` [kg^0.5], \
    `phi:POINT [kg^-0.5]` and `stress:HOTSPOT [MPa/(kg^0.5*m)]`";

/// What a column of the modal file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Frequency,
    Damping,
    /// Along e1, e2, e3 (0, 1, 2).
    Participation(usize),
    /// The index into the points.
    Shape(usize),
    /// The index into the hot spots.
    Stress(usize),
}

impl Quantity {
    /// The dimension of the column's SI values and how a message names it.
    fn expected(self) -> (HalfDim, &'static str) {
        match self {
            Quantity::Frequency => (
                HalfDim::from_squared(Dim { length: 0, mass: 0, time: -2 }),
                "a frequency is in Hz, such as `f [Hz]`",
            ),
            Quantity::Damping => (HalfDim::NONE, "a damping ratio has no unit"),
            Quantity::Participation(_) => (
                HalfDim::from_squared(Dim::MASS),
                "a participation factor is in kg^0.5 (mass^1/2), such as `[kg^0.5]` or `[t^0.5]`",
            ),
            Quantity::Shape(_) => (
                HalfDim::from_squared(Dim { length: 0, mass: -1, time: 0 }),
                "a point's mode shape is in kg^-0.5 (mass^-1/2), such as `[kg^-0.5]` or `[t^-0.5]`",
            ),
            Quantity::Stress(_) => (
                HalfDim::from_squared(Dim { length: -4, mass: 1, time: -4 }),
                "a modal stress is in Pa per unit modal coordinate, such as `[MPa/(kg^0.5*m)]` or `[MPa/(t^0.5*mm)]`",
            ),
        }
    }
}

/// A quantity column: where it is, what it holds, its factor to SI.
struct Column {
    index: usize,
    quantity: Quantity,
    factor: f64,
}

/// Reads a modal data file. `file` names it in messages.
pub fn read(bytes: &[u8], file: &str) -> Result<ModalData, CsvError> {
    let mut table = Table::open(bytes, file)?;
    let layout = Layout::of(&table)?;
    let mut modes: Vec<ModalMode> = Vec::new();
    // Each label's line, for the message about a label seen twice (a map: files may be long).
    let mut label_lines: HashMap<String, u64> = HashMap::new();
    let mut points: Vec<ModalShape> =
        layout.points.iter().map(|name| ModalShape { name: name.clone(), values: Vec::new() }).collect();
    let mut hotspots: Vec<ModalShape> =
        layout.hotspots.iter().map(|name| ModalShape { name: name.clone(), values: Vec::new() }).collect();
    while let Some(row) = table.next_row()? {
        let label = mode_label(&row, &mut label_lines)?;
        let mut mode =
            ModalMode { label, frequency: f64::NAN, damping: f64::NAN, participation: [f64::NAN; 3] };
        for column in &layout.columns {
            let value = value_in_si(&row, column)?;
            match column.quantity {
                Quantity::Frequency => mode.frequency = check_frequency(&row, column.index, value)?,
                Quantity::Damping => mode.damping = check_damping(&row, column.index, value)?,
                Quantity::Participation(axis) => mode.participation[axis] = value,
                Quantity::Shape(point) => points[point].values.push(value),
                Quantity::Stress(hotspot) => hotspots[hotspot].values.push(value),
            }
        }
        modes.push(mode);
    }
    if modes.is_empty() {
        let message = format!("the modal file `{file}` has no modes: one row per mode follows the header");
        return Err(CsvError::in_file(file, CsvProblem::Content(message)));
    }
    Ok(ModalData { modes, points, hotspots })
}

/// The header of a modal file, understood.
struct Layout {
    columns: Vec<Column>,
    points: Vec<String>,
    hotspots: Vec<String>,
}

impl Layout {
    fn of(table: &Table<'_>) -> Result<Layout, CsvError> {
        let content = |message: String| CsvProblem::Content(message);
        let headers = table.headers();
        let first = &headers[0];
        if first.name != "mode" {
            let message =
                format!("the first column must be `mode`, the label of each mode, not `{}`", first.text);
            return Err(table.header_error(0, content(message)));
        }
        if first.unit.is_some() {
            let message = "the `mode` column holds labels and takes no unit".to_string();
            return Err(table.header_error(0, content(message)));
        }
        let mut layout = Layout { columns: Vec::new(), points: Vec::new(), hotspots: Vec::new() };
        // The column of each required quantity, by `REQUIRED`'s order.
        let mut required: [Option<usize>; 5] = [None; 5];
        for (index, header) in headers.iter().enumerate().skip(1) {
            let quantity = layout.quantity_of(table, index, header, &mut required)?;
            let factor = column_factor(table, index, header, quantity)?;
            layout.columns.push(Column { index, quantity, factor });
        }
        if let Some(missing) = required.iter().position(Option::is_none) {
            let name = REQUIRED[missing];
            let what = match name {
                "f" => "`f [Hz]`, the natural frequency of each mode".to_string(),
                "zeta" => "`zeta`, the damping ratio of each mode".to_string(),
                axis => format!(
                    "`{axis} [kg^0.5]`, the participation factor of each mode along e{}",
                    &axis["gamma_".len()..]
                ),
            };
            let message = format!("the modal file has no column {what}");
            return Err(CsvError::at_line(table.file(), table.header_line(), content(message)));
        }
        Ok(layout)
    }

    /// What the header at `index` names, recording it in `required` or the names.
    fn quantity_of(
        &mut self,
        table: &Table<'_>,
        index: usize,
        header: &Header,
        required: &mut [Option<usize>; 5],
    ) -> Result<Quantity, CsvError> {
        let content = |message: String| table.header_error(index, CsvProblem::Content(message));
        let name = header.name.as_str();
        if let Some(slot) = REQUIRED.iter().position(|r| *r == name) {
            if let Some(first) = required[slot] {
                return Err(content(format!(
                    "the column `{name}` appears twice, as columns {} and {}",
                    first + 1,
                    index + 1
                )));
            }
            required[slot] = Some(index);
            return Ok(match slot {
                0 => Quantity::Frequency,
                1 => Quantity::Damping,
                axis => Quantity::Participation(axis - 2),
            });
        }
        let (kind, names, what) = if let Some(point) = name.strip_prefix("phi:") {
            ("phi", &mut self.points, point)
        } else if let Some(hotspot) = name.strip_prefix("stress:") {
            ("stress", &mut self.hotspots, hotspot)
        } else {
            return Err(content(unknown_column(name)));
        };
        let noun = if kind == "phi" { "contact point" } else { "hot spot" };
        let what = what.trim();
        if what.is_empty() {
            return Err(content(format!(
                "`{kind}:` needs the name of a {noun}, such as `{kind}:floor_centre`"
            )));
        }
        if !is_name(what) {
            return Err(content(format!(
                "`{what}` is not a name for a {noun} (a letter or `_`, then letters, digits and `_`; not `if` or `else`): a model refers to it by name"
            )));
        }
        if names.iter().any(|n| n == what) {
            return Err(content(format!("the {noun} `{what}` has two `{kind}:` columns")));
        }
        names.push(what.to_string());
        let at = names.len() - 1;
        Ok(if kind == "phi" { Quantity::Shape(at) } else { Quantity::Stress(at) })
    }
}

/// The message for a header that is no column of a modal file, with the column meant.
fn unknown_column(name: &str) -> String {
    let lower = name.to_ascii_lowercase();
    if lower == "mode" {
        return "the column `mode` must be the first, and only once".to_string();
    }
    let meant = match lower.as_str() {
        "freq" | "frequency" | "fn" | "f_n" => Some("f [Hz]".to_string()),
        "damping" | "damping_ratio" | "xi" | "zeta_j" => Some("zeta".to_string()),
        _ => with_another_separator(name).or_else(|| crate::diag::suggest(name, REQUIRED)),
    };
    let meant = meant.map(|m| format!(" (did you mean `{m}`?)")).unwrap_or_default();
    format!("`{name}` is not a column of a modal file{meant}; its columns are {THE_COLUMNS}")
}

/// `phi:corner` for `phi_corner`, `phi.corner` or `Phi-corner`, and `stress:weld` for
/// `stres:weld`: a point's or hot spot's column written another way.
fn with_another_separator(name: &str) -> Option<String> {
    for prefix in ["phi", "stress"] {
        let Some(head) = name.get(..prefix.len()) else { continue };
        let rest = &name[prefix.len()..];
        if head.eq_ignore_ascii_case(prefix)
            && let Some(rest) = rest.strip_prefix(['_', '.', '-', ' ', '/']).filter(|r| !r.is_empty())
        {
            return Some(format!("{prefix}:{rest}"));
        }
    }
    let (prefix, rest) = name.split_once(':')?;
    let meant = crate::diag::suggest(&prefix.to_ascii_lowercase(), ["phi", "stress"]).or_else(|| {
        ["phi", "stress"].into_iter().find(|p| p.eq_ignore_ascii_case(prefix)).map(str::to_string)
    })?;
    Some(format!("{meant}:{rest}"))
}

/// A name a model can refer to: a letter or `_`, then letters, digits and `_`; not a keyword.
fn is_name(text: &str) -> bool {
    let mut chars = text.chars();
    let first = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') && text != "if" && text != "else"
}

/// The factor to SI of the column at `index`, its unit checked against `quantity`.
fn column_factor(
    table: &Table<'_>,
    index: usize,
    header: &Header,
    quantity: Quantity,
) -> Result<f64, CsvError> {
    let unit_error = |message: String| table.header_error(index, CsvProblem::HeaderUnit(message));
    let (expected, described) = quantity.expected();
    let unit = header.unit.as_deref().map(str::trim);
    if quantity == Quantity::Damping {
        return match unit {
            None | Some("-") | Some("1") => Ok(1.0),
            Some(unit) => Err(unit_error(format!(
                "`{unit}` is no unit for `zeta`: the damping ratio is a plain number; write `zeta` or `zeta [-]`"
            ))),
        };
    }
    let Some(unit) = unit else {
        return Err(unit_error(format!("the column `{}` needs a unit in `[...]`: {described}", header.name)));
    };
    let (factor, found) = half_unit_factor(unit).map_err(unit_error)?;
    // The language counts angles as plain numbers, so `rad/s` would pass for `Hz`, wrong by
    // 2π: no column of a modal file is per angle.
    let angle = unit.split(|c: char| !c.is_ascii_alphanumeric()).any(|name| name == "rad" || name == "deg");
    if angle {
        let message = match quantity {
            Quantity::Frequency => format!(
                "`{unit}` is an angular rate, but `f` is in cycles per second: give `f [Hz]` (ω / 2π)"
            ),
            _ => format!("`{unit}` has an angle, but {described}"),
        };
        return Err(unit_error(message));
    }
    if found != expected {
        return Err(unit_error(format!("`{unit}` is {}, but {described}", found.describe())));
    }
    Ok(factor)
}

/// The mode's label, checked: not empty, printable, not a label seen before (`seen` holds
/// each label's line, and takes this one).
fn mode_label(row: &Row<'_>, seen: &mut HashMap<String, u64>) -> Result<String, CsvError> {
    let content = |message: String| row.error(0, CsvProblem::Content(message));
    let label = row.cell(0).trim();
    if label.is_empty() {
        return Err(content("the mode has no label".into()));
    }
    if label.chars().any(char::is_control) {
        return Err(content("the mode's label has a control character".into()));
    }
    if let Some(first) = seen.insert(label.to_string(), row.line) {
        return Err(content(format!("the mode `{label}` appears twice, on lines {first} and {}", row.line)));
    }
    Ok(label.to_string())
}

/// The cell of `column` in SI: a finite number times the column's factor, still finite.
fn value_in_si(row: &Row<'_>, column: &Column) -> Result<f64, CsvError> {
    let value = row.number(column.index)? * column.factor;
    if !value.is_finite() {
        let message = format!("`{}` is too large once converted to SI", row.cell(column.index).trim());
        return Err(row.error(column.index, CsvProblem::Content(message)));
    }
    Ok(value)
}

/// The natural frequencies a structure's mode may have, Hz: below, the structure is not held
/// (its static sag under 1 g is kilometres; the file is a rigid-body mode in disguise or in the
/// wrong unit); above, no integrator can follow it.
pub const FREQUENCY_RANGE: (f64, f64) = (1e-3, 1e9);

/// A natural frequency above zero, within [`FREQUENCY_RANGE`]; zero or below is a rigid-body
/// mode or a wrong sign.
fn check_frequency(row: &Row<'_>, index: usize, hertz: f64) -> Result<f64, CsvError> {
    let (lo, hi) = FREQUENCY_RANGE;
    if (lo..=hi).contains(&hertz) {
        return Ok(hertz);
    }
    let cell = row.cell(index).trim();
    let message = if hertz > 0.0 {
        format!(
            "a frequency of `{cell}` ({} Hz) is outside the range of a structure's modes, 1 mHz to 1 GHz: below, the structure is not held at its mount; above, no integrator can follow the mode",
            crate::diag::number(hertz)
        )
    } else if hertz == 0.0 {
        format!(
            "a frequency of `{cell}` is a rigid-body mode: the structure must be bolted at its mount, where a normal-modes run has no zero frequency"
        )
    } else {
        format!("a frequency of `{cell}` is negative: a natural frequency is above 0")
    };
    Err(row.error(index, CsvProblem::Content(message)))
}

/// A damping ratio in [0, 1): below 1, a mode oscillates; modal damping is never negative.
fn check_damping(row: &Row<'_>, index: usize, ratio: f64) -> Result<f64, CsvError> {
    if (0.0..1.0).contains(&ratio) {
        return Ok(ratio);
    }
    let cell = row.cell(index).trim();
    let why = if ratio < 0.0 { "negative" } else { "not below 1 (a mode at or past critical damping)" };
    let message = format!("a damping ratio of `{cell}` is {why}: ζ is in [0, 1)");
    Err(row.error(index, CsvProblem::Content(message)))
}

#[cfg(test)]
mod tests;
