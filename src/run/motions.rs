//! Turning a system's motion specifications into motions: reading tables through the
//! loader, generating courses. Data errors keep the file, row and column the reader found.

use std::fmt;

use crate::diag::Span;
use crate::ir::System;
use crate::motion::{
    self, CHANNEL_NAMES, CanonicalLayout, ColumnSpec, ImuLayout, KinematicsLayout, Layout, Motion,
    ReadOptions, RoadClass, SpikeWarning,
};
use crate::sema::Loader;
use crate::spec::{CourseSpec, MotionSpec, TableFormat, TableSpec};

/// A motion that could not be made.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionError {
    /// What went wrong: the reader's message names the file, row and column.
    pub message: String,
    /// The `table(...)` or `course(...)` in the model.
    pub span: Span,
}

impl fmt::Display for MotionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// The motions of a run, and the spike warnings of the tables read (each with the span of
/// the `table(...)` it came from, and a message that names the file, line and column).
pub type LoadedMotions = (Vec<Motion>, Vec<(Span, String)>);

/// Reads or generates every vehicle's motion. Returns the motions (in the system's vehicle
/// order, each table shifted to start at t = 0) and the spike warnings of the tables read.
pub fn load_motions(system: &System, loader: &mut dyn Loader) -> Result<LoadedMotions, MotionError> {
    let mut motions = Vec::with_capacity(system.vehicles.len());
    let mut spikes = Vec::new();
    // One warning per file, however many vehicles read it.
    let mut warned: Vec<&std::path::Path> = Vec::new();
    for v in &system.vehicles {
        let m = match &v.motion {
            MotionSpec::Stationary { g } => Motion::Stationary { g: *g },
            MotionSpec::Table(spec) => {
                let (m, warnings) = read_table(spec, loader)?;
                if !warned.contains(&spec.path.as_path())
                    && let Some(message) = spike_summary(&spec.path.display().to_string(), &warnings)
                {
                    spikes.push((spec.span, message));
                    warned.push(&spec.path);
                }
                m
            }
            MotionSpec::Course(spec) => generate_course(spec)?,
        };
        motions.push(m);
    }
    Ok((motions, spikes))
}

/// The spike warnings of one table as one message: how many, and the largest few by
/// line and column (a recorded log can have dozens; one line each drowned every command's
/// output).
fn spike_summary(file: &str, warnings: &[SpikeWarning]) -> Option<String> {
    /// Spikes named in the message; the rest are counted.
    const LISTED: usize = 3;
    if warnings.is_empty() {
        return None;
    }
    let mut largest: Vec<&SpikeWarning> = warnings.iter().collect();
    largest.sort_by(|a, b| b.deviation.total_cmp(&a.deviation).then(a.line.cmp(&b.line)));
    let listed: Vec<String> = largest.iter().take(LISTED).map(|w| w.to_string()).collect();
    let more = warnings.len().saturating_sub(LISTED);
    let count = warnings.len();
    let mut message = if count == 1 {
        format!("{file}: one sample looks like a spike: {}", listed[0])
    } else {
        format!("{file}: {count} samples look like spikes; the largest: {}", listed.join("; "))
    };
    if more > 0 {
        message.push_str(&format!("; and {more} more"));
    }
    Some(message)
}

fn read_table(spec: &TableSpec, loader: &mut dyn Loader) -> Result<(Motion, Vec<SpikeWarning>), MotionError> {
    let fail = |message: String| MotionError { message, span: spec.span };
    let bytes = loader
        .data_file(&spec.path)
        .map_err(|e| fail(format!("cannot read the motion table `{}`: {e}", spec.path.display())))?;
    let column = |channel: &str| {
        let name = spec.columns.iter().find(|(c, _)| c == channel).map_or(channel, |(_, n)| n.as_str());
        let scale = spec.units.iter().find(|(c, _)| c == channel).map_or(1.0, |(_, f)| *f);
        ColumnSpec::scaled(name, scale)
    };
    // The model gives the offset from the measuring point to the centre of mass; the readers
    // want the measuring point's position relative to the centre of mass.
    let position = spec.offset.map(|x| -x);
    let layout = match spec.format {
        TableFormat::Canonical => Layout::Canonical(CanonicalLayout {
            time: column(motion::TIME_COLUMN),
            channels: CHANNEL_NAMES.map(column),
            position,
        }),
        TableFormat::Imu => Layout::Imu(ImuLayout {
            time: column("time"),
            gyro: [column("wx"), column("wy"), column("wz")],
            accelerometer: [column("ax"), column("ay"), column("az")],
            imu_position: position,
        }),
        TableFormat::Kinematics => Layout::Kinematics(KinematicsLayout {
            time: column("time"),
            acceleration: [column("ax"), column("ay"), column("az")],
            attitude: [column("roll"), column("pitch"), column("yaw")],
            angular_velocity: [column("wx"), column("wy"), column("wz")],
            position,
            ..KinematicsLayout::default()
        }),
    };
    let options = ReadOptions {
        from: spec.from,
        to: spec.to,
        repeat: spec.repeat as usize,
        scale: spec.scale,
        spike_threshold: spec.spike_threshold,
    };
    let name = spec.path.display().to_string();
    let read =
        motion::read_motion(bytes.as_slice(), &name, &layout, &options).map_err(|e| fail(e.to_string()))?;
    let table = if read.table.start_time() != 0.0 {
        read.table.shifted(-read.table.start_time()).map_err(|e| fail(e.to_string()))?
    } else {
        read.table
    };
    Ok((Motion::Table(table), read.spikes))
}

fn generate_course(spec: &CourseSpec) -> Result<Motion, MotionError> {
    let fail = |message: String| MotionError { message, span: spec.span };
    let class = road_class(spec.class)
        .ok_or_else(|| fail(format!("`{}` is not an ISO 8608 road class", spec.class)))?;
    let mut course = motion::CourseSpec::new(class, spec.speed, spec.length, spec.seed);
    course.sample_rate = spec.sample_rate;
    let table = course.generate().map_err(|e| fail(e.to_string()))?;
    Ok(Motion::Table(table))
}

/// The road class of a letter `A` to `H`.
pub fn road_class(letter: char) -> Option<RoadClass> {
    Some(match letter {
        'A' => RoadClass::A,
        'B' => RoadClass::B,
        'C' => RoadClass::C,
        'D' => RoadClass::D,
        'E' => RoadClass::E,
        'F' => RoadClass::F,
        'G' => RoadClass::G,
        'H' => RoadClass::H,
        _ => return None,
    })
}
