//! Vehicles' motions: `stationary(g)`, `table(...)` (a recorded motion in one of three
//! layouts, its columns, units, window and spike threshold) and `course(...)` (the synthetic
//! road course).
//!
//! Only what the call says is checked here; the data files are read by `motion` at run time.

use std::path::Path;

use crate::diag::{Problem, Span, suggest};
use crate::sema::eval::Scope;
use crate::sema::scenario::*;
use crate::sema::value::{CallArg, Value};
use crate::sema::{Checker, Purpose};
use crate::syntax::ast;
use crate::units::{Dim, STANDARD_GRAVITY};

impl Checker<'_> {
    /// `motion = stationary(...) | table(...) | course(...)`.
    pub(super) fn motion(&mut self, scope: &Scope, body: &ast::Block) -> Option<MotionSpec> {
        let mut props = self.props(scope, body, "vehicle", &["motion"]);
        let Some((value, span)) = props.take("motion") else {
            return Some(MotionSpec::Stationary { g: STANDARD_GRAVITY });
        };
        let (name, args) = match value {
            Value::Symbol(s) => (s, Vec::new()),
            Value::Call { name, args } => (name, args),
            Value::Error => return None,
            other => {
                self.type_mismatch("a motion", "`stationary`, `table(...)` or `course(...)`", &other, span);
                return None;
            }
        };
        match name.as_str() {
            "stationary" => {
                let mut a = self.call_props("stationary", &["g"], args, span);
                let g = match a.take("g") {
                    Some((v, s)) => {
                        self.const_number(&v, s, "the gravity of `stationary`", Some(Dim::ACCELERATION))?
                    }
                    None => STANDARD_GRAVITY,
                };
                if g.is_nan() || g < 0.0 {
                    self.report(
                        Problem::Negative { what: "the gravity".into(), value: crate::diag::number(g) },
                        span,
                    );
                }
                Some(MotionSpec::Stationary { g })
            }
            "table" => self.table(args, span).map(MotionSpec::Table),
            "course" => self.course(args, span).map(MotionSpec::Course),
            other => {
                let suggestion = suggest(other, ["stationary", "table", "course"]);
                self.report(Problem::UnknownFunction { name: other.to_string(), suggestion }, span);
                None
            }
        }
    }

    fn table(&mut self, args: Vec<CallArg>, span: Span) -> Option<TableSpec> {
        let params = [
            "path",
            "format",
            "columns",
            "units",
            "offset",
            "repeat",
            "from",
            "to",
            "scale",
            "spike_threshold",
        ];
        let mut a = self.call_props("table", &params, args, span);
        // Every argument is checked, so one bad value does not hide the next.
        let written = match a.take("path") {
            Some((Value::Str(s), _)) => Some(s),
            Some((Value::Error, _)) => None,
            Some((other, s)) => {
                self.type_mismatch("the file of `table`", "a string", &other, s);
                None
            }
            None => {
                self.report(Problem::MissingArgument { callee: "table".into(), name: "path".into() }, span);
                None
            }
        };
        let format = match a.take("format") {
            None => Some(TableFormat::Canonical),
            Some((v, s)) => self
                .expect_choice(&v, s, "table format", &["canonical", "imu", "kinematics"])
                .map(|choice| match choice {
                    "imu" => TableFormat::Imu,
                    "kinematics" => TableFormat::Kinematics,
                    _ => TableFormat::Canonical,
                }),
        };
        // The channels a layout reads, with their dimensions: `columns` and `units` may name
        // only these, and a unit must have its channel's dimension.
        let channels = table_channels(format.unwrap_or(TableFormat::Canonical));
        let channel_names: Vec<&str> = channels.iter().map(|(n, _)| *n).collect();
        let unknown_channel = |this: &mut Self, what: &str, channel: &str, span: Span| {
            let suggestion = suggest(channel, channel_names.iter().copied());
            this.report(
                Problem::UnknownField {
                    base: what.to_string(),
                    field: channel.to_string(),
                    choices: channel_names.iter().map(|n| n.to_string()).collect(),
                    suggestion,
                },
                span,
            );
        };
        let mut columns = Vec::new();
        if let Some((v, s)) = a.take("columns") {
            match v {
                Value::Record(entries) => {
                    for (channel, value, vspan) in entries {
                        if !channel_names.contains(&channel.as_str()) {
                            unknown_channel(self, "columns", &channel, vspan);
                            continue;
                        }
                        match value {
                            Value::Str(col) => columns.push((channel, col)),
                            Value::Symbol(col) => columns.push((channel, col)),
                            other => {
                                self.type_mismatch("a column name", "a string", &other, vspan);
                            }
                        }
                    }
                }
                Value::Error => {}
                other => {
                    self.type_mismatch("`columns`", "a record `{ wx = \"gyro_x\", ... }`", &other, s);
                }
            }
        }
        let mut units = Vec::new();
        if let Some((v, s)) = a.take("units") {
            match v {
                Value::Record(entries) => {
                    for (channel, value, vspan) in entries {
                        let Some(&(_, want)) = channels.iter().find(|(n, _)| *n == channel) else {
                            unknown_channel(self, "units", &channel, vspan);
                            continue;
                        };
                        // A unit is written as a quantity of one: `1 gn`, `1 deg/s`, or a bare
                        // unit name, which the grammar reads as a name: `gn`.
                        let factor = match &value {
                            Value::Symbol(word) => match crate::units::unit(word) {
                                Some(u) if u.dim == want => Some(u.factor),
                                Some(u) => {
                                    self.report(
                                        Problem::DimensionMismatch {
                                            context: format!("the unit of `{channel}`"),
                                            expected: want.describe(),
                                            found: u.dim.describe(),
                                        },
                                        vspan,
                                    );
                                    continue;
                                }
                                None => None,
                            },
                            Value::Num { .. } => {
                                match self.const_number(&value, vspan, "a column unit", Some(want)) {
                                    Some(f) => Some(f),
                                    // Reported (a wrong dimension): not again as a bad kind.
                                    None => continue,
                                }
                            }
                            _ => None,
                        };
                        match factor {
                            Some(f) if f.is_finite() && f != 0.0 => units.push((channel, f)),
                            Some(f) => {
                                let value = crate::diag::number(f);
                                let what = format!("the unit of `{channel}`");
                                self.report(Problem::NotPositive { what, value }, vspan);
                            }
                            None => {
                                self.type_mismatch(
                                    "a column unit",
                                    "a unit such as `1 gn` or `1 deg/s`",
                                    &value,
                                    vspan,
                                );
                            }
                        }
                    }
                }
                Value::Error => {}
                other => {
                    self.type_mismatch("`units`", "a record `{ ax = 1 gn, ... }`", &other, s);
                }
            }
        }
        let offset = match a.take("offset") {
            None => Some([0.0; 3]),
            Some((v, s)) => self.const_vector3(&v, s, "the offset of the IMU", Dim::LENGTH),
        };
        let repeat = match a.take("repeat") {
            None => Some(1),
            Some((v, s)) => self.const_integer(&v, s, "`repeat`").and_then(|n| {
                if n < 1 {
                    self.report(Problem::NotPositive { what: "`repeat`".into(), value: n.to_string() }, s);
                    return None;
                }
                Some(u32::try_from(n).unwrap_or(u32::MAX))
            }),
        };
        // `spike_threshold = off` silences W0504 for this table; a number (robust standard
        // deviations) tunes it.
        let spike_threshold = match a.take("spike_threshold") {
            None => Some(Some(crate::motion::DEFAULT_SPIKE_THRESHOLD)),
            Some((Value::Symbol(w), _)) if w == "off" => Some(None),
            Some((v, s)) => self.positive_const(&v, s, "`spike_threshold`", Dim::NONE).map(Some),
        };
        let mut optional = |name: &str, what: &'static str, dim: Dim| match a.take(name) {
            None => Some(None),
            Some((v, s)) => self.const_number(&v, s, what, Some(dim)).map(Some),
        };
        let from = optional("from", "the start of the window", Dim::TIME);
        let to = optional("to", "the end of the window", Dim::TIME);
        let scale = optional("scale", "`scale`", Dim::NONE);
        let written = written?;
        let base = self.base_dirs.last().cloned().unwrap_or_default();
        let path = base.join(&written);
        self.check_data_file(&path, &written, span);
        Some(TableSpec {
            path,
            written,
            format: format?,
            columns,
            units,
            offset: offset?,
            repeat: repeat?,
            from: from?,
            to: to?,
            scale: scale?.unwrap_or(1.0),
            spike_threshold: spike_threshold?,
            span,
        })
    }

    fn check_data_file(&mut self, path: &Path, written: &str, span: Span) {
        if let Err(e) = self.loader.data_file_exists(path) {
            let reason = e.to_string();
            let problem = Problem::MissingDataFile { path: written.to_string(), reason: reason.clone() };
            match self.purpose {
                Purpose::Check => self.report(problem, span),
                Purpose::Run => {
                    self.report(Problem::DataFile { path: written.to_string(), message: reason }, span)
                }
            }
        }
    }

    fn course(&mut self, args: Vec<CallArg>, span: Span) -> Option<CourseSpec> {
        let mut a = self.call_props("course", &["class", "speed", "length", "seed", "sample"], args, span);
        // Every argument is checked, so one bad value does not hide the next.
        let class = match a.take("class") {
            Some((v, s)) => self
                .expect_choice(&v, s, "road class", &["A", "B", "C", "D", "E", "F", "G", "H"])
                .and_then(|choice| choice.chars().next()),
            None => {
                self.report(Problem::MissingArgument { callee: "course".into(), name: "class".into() }, span);
                None
            }
        };
        let mut required = |this: &mut Self, name: &'static str, what: &'static str, dim: Dim| match a
            .take(name)
        {
            Some((v, s)) => {
                let x = this.const_number(&v, s, what, Some(dim))?;
                if x <= 0.0 {
                    this.report(Problem::NotPositive { what: what.into(), value: x.to_string() }, s);
                    return None;
                }
                Some(x)
            }
            None => {
                this.report(Problem::MissingArgument { callee: "course".into(), name: name.into() }, span);
                None
            }
        };
        let speed = required(self, "speed", "the speed of a course", Dim::VELOCITY);
        let length = required(self, "length", "the length of a course", Dim::LENGTH);
        let seed = match a.take("seed") {
            None => Some(1),
            Some((v, s)) => self.const_integer(&v, s, "a seed").and_then(|n| match u64::try_from(n) {
                Ok(seed) => Some(seed),
                Err(_) => {
                    self.report(Problem::Negative { what: "a seed".into(), value: n.to_string() }, s);
                    None
                }
            }),
        };
        let sample_rate = match a.take("sample") {
            None => Some(1000.0),
            Some((v, s)) => self.positive_const(&v, s, "the sample rate of a course", Dim::FREQUENCY),
        };
        Some(CourseSpec {
            class: class?,
            speed: speed?,
            length: length?,
            seed: seed?,
            sample_rate: sample_rate?,
            span,
        })
    }
}

/// The channels a table layout reads (the keys `columns` and `units` may name), with the
/// dimension of each.
fn table_channels(format: TableFormat) -> Vec<(&'static str, Dim)> {
    let angular_velocity = Dim::FREQUENCY;
    let angular_acceleration = Dim::FREQUENCY.pow(2).unwrap_or(Dim::FREQUENCY);
    let gyro = [("wx", angular_velocity), ("wy", angular_velocity), ("wz", angular_velocity)];
    let acceleration = [("ax", Dim::ACCELERATION), ("ay", Dim::ACCELERATION), ("az", Dim::ACCELERATION)];
    match format {
        TableFormat::Canonical => {
            let mut c = vec![("t", Dim::TIME)];
            c.extend([("fx", Dim::ACCELERATION), ("fy", Dim::ACCELERATION), ("fz", Dim::ACCELERATION)]);
            c.extend(gyro);
            c.extend([
                ("alpha_x", angular_acceleration),
                ("alpha_y", angular_acceleration),
                ("alpha_z", angular_acceleration),
            ]);
            c
        }
        TableFormat::Imu => {
            let mut c = vec![("time", Dim::TIME)];
            c.extend(gyro);
            c.extend(acceleration);
            c
        }
        TableFormat::Kinematics => {
            let mut c = vec![("time", Dim::TIME)];
            c.extend(acceleration);
            c.extend([("roll", Dim::NONE), ("pitch", Dim::NONE), ("yaw", Dim::NONE)]);
            c.extend(gyro);
            c
        }
    }
}
