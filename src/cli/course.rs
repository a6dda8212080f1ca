//! `stow course`: writes a synthetic ISO 8608 durability course as a canonical motion table,
//! or as an RPC III file when the output's name ends in `.rsp`, `.drv` or `.tim`.

use std::path::Path;

use super::Error;
use super::atomic::{OutputPath, write_file};
use crate::motion::{self, RoadClass};
use crate::sema::{self, units::Dim};

/// `stow course --class E --speed 21mph --length 300m --seed 1 -o FILE`.
pub fn course(
    class: char,
    speed: &str,
    length: &str,
    seed: u64,
    rate: Option<&str>,
    out: &Path,
    quiet: bool,
) -> Result<(), Error> {
    let target = OutputPath::check(out, &[]).map_err(Error::Usage)?;
    let class = RoadClass::from_letter(class.to_ascii_uppercase()).ok_or(Error::RoadClass(class))?;
    let value = |text: &str, dim: Dim, what: &str| match sema::constant(text, dim) {
        Ok(v) if v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{what} must be positive, not {v}")),
        Err(m) => Err(format!("{what} `{text}`: {m}")),
    };
    let parsed = (|| -> Result<(f64, f64, Option<f64>), String> {
        let speed = value(speed, Dim::VELOCITY, "the speed")?;
        let length = value(length, Dim::LENGTH, "the length")?;
        let rate = rate.map(|r| value(r, Dim::FREQUENCY, "the sample rate")).transpose()?;
        Ok((speed, length, rate))
    })();
    let (speed, length, rate) = parsed.map_err(Error::Usage)?;
    let mut spec = motion::CourseSpec::new(class, speed, length, seed);
    if let Some(rate) = rate {
        spec.sample_rate = rate;
    }
    let table = spec.generate().map_err(|e| Error::Usage(e.to_string()))?;
    let mut bytes = Vec::new();
    if crate::data::rpc3::has_rpc3_extension(out) {
        motion::write_rpc3(&table, &mut bytes)
    } else {
        motion::write_canonical(&table, &mut bytes)
    }
    .map_err(|e| Error::Usage(e.to_string()))?;
    write_file(&target, &bytes).map_err(Error::write_failed)?;
    if quiet {
        return Ok(());
    }
    note!(
        "wrote {}: class {} at {speed:.4} m/s over {:.3} m, {} samples ({:.3} s)",
        out.display(),
        class.letter(),
        spec.lap_length().unwrap_or(length),
        table.len(),
        table.duration()
    );
    Ok(())
}
