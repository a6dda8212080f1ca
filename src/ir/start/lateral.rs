//! A 3-D cargo's start across the normal (docs/physics.md §8), once its heights and contact
//! forces are known: its particles at `(x0, y0)`, at rest; settled, the particles that floor
//! friction does not hold at their static offset through the lateral springs under the
//! lateral specific force (rotation terms dropped, as along the normal), and the floor bristle
//! at the deflection that holds the whole cargo's lateral load, refused when that needs more
//! than the presliding displacement, or on a slope with no friction. Then every particle with a wall or lid contact must be
//! inside its plane.

use super::{StartError, banded_solve};
use crate::expr::ExprId;
use crate::ir::system::{StartBlock, StartBox};

/// Sets the states of `b` (a 3-D cargo of `block`) in `y`; `forces` are the block's contact
/// forces at the start.
pub(super) fn start(
    b: &StartBox,
    block: &StartBlock,
    forces: &[f64],
    eval: &mut dyn FnMut(ExprId) -> f64,
    y: &mut [f64],
) -> Result<(), StartError> {
    let non_finite = || StartError::NonFinite { mount: block.mount.clone() };
    let at = b.at.map(&mut *eval);
    for &(_, axes) in &b.particles {
        for (axis, states) in axes.iter().enumerate() {
            y[states.q as usize] = at[axis];
            y[states.v as usize] = 0.0;
        }
    }
    if b.settled {
        let force = b.lateral_force.map(&mut *eval);
        if !force.iter().chain(&at).all(|v| v.is_finite()) {
            return Err(non_finite());
        }
        offsets(b, block, force, eval, y)?;
        hold(b, block, forces, force, eval, y)?;
    }
    for (state, bound, above, name) in &b.planes {
        let (value, bound) = (y[*state as usize], eval(*bound));
        let gap = if *above { bound - value } else { value - bound };
        if !gap.is_finite() {
            return Err(non_finite());
        }
        if gap < 0.0 {
            return Err(StartError::OutsideBox { span: b.span, plane: name.clone(), by: -gap });
        }
    }
    Ok(())
}

/// The static lateral offsets, per axis, of the particles that friction does not hold:
/// `Σ k_t (x_j − x_n) = −m_j f` with the particle friction holds at `(x0, y0)`. On a level
/// floor (`f = 0` along the axis) every particle stays at `(x0, y0)`, an equilibrium; on a
/// slope with no friction nothing holds the cargo (refused as `μ = 0`).
fn offsets(
    b: &StartBox,
    block: &StartBlock,
    force: [f64; 2],
    eval: &mut dyn FnMut(ExprId) -> f64,
    y: &mut [f64],
) -> Result<(), StartError> {
    let held: Vec<usize> = b.holds.iter().map(|h| block.contacts[h.contact].particle).collect();
    if held.is_empty() {
        let lateral = force[0].hypot(force[1]);
        if lateral == 0.0 {
            return Ok(());
        }
        return Err(StartError::Slides {
            cargo: b.cargo.clone(),
            span: b.span,
            mu: 0.0,
            slope: lateral.atan2(eval(block.specific_force)).to_degrees(),
            holds: 0.0,
        });
    }
    let unknown: Vec<usize> = b.particles.iter().map(|&(i, _)| i).filter(|i| !held.contains(i)).collect();
    if unknown.is_empty() {
        return Ok(());
    }
    let index_of = |i: usize| unknown.iter().position(|&u| u == i);
    let springs: Vec<(usize, usize, f64)> = b.springs.iter().map(|&(a, c, k)| (a, c, eval(k))).collect();
    let states_of = |i: usize| b.particles.iter().find(|(p, _)| *p == i).map(|(_, s)| *s);
    for (axis, &f) in force.iter().enumerate() {
        if f == 0.0 {
            continue;
        }
        let mut entries = Vec::new();
        let mut load: Vec<f64> = unknown.iter().map(|&i| -eval(block.particles[i].mass) * f).collect();
        for &(a, c, k) in &springs {
            let known = |i: usize| states_of(i).map_or(0.0, |s| y[s[axis].q as usize]);
            for (this, other) in [(a, c), (c, a)] {
                let Some(row) = index_of(this) else { continue };
                entries.push((row, row, k));
                match index_of(other) {
                    Some(col) => entries.push((row, col, -k)),
                    None => load[row] += k * known(other),
                }
            }
        }
        // A particle no spring path joins to the held one leaves the system singular.
        let adrift = || {
            let particle = unknown
                .iter()
                .copied()
                .find(|&i| !springs.iter().any(|&(a, c, k)| k != 0.0 && (a == i || c == i)))
                .unwrap_or(unknown[0]);
            let particle = b.names.get(&particle).cloned().unwrap_or_default();
            StartError::Adrift { cargo: b.cargo.clone(), span: b.span, particle }
        };
        banded_solve(unknown.len(), &entries, &mut load).ok_or_else(adrift)?;
        for (&i, x) in unknown.iter().zip(&load) {
            if !x.is_finite() {
                return Err(StartError::NonFinite { mount: block.mount.clone() });
            }
            if let Some(s) = states_of(i) {
                y[s[axis].q as usize] = *x;
            }
        }
    }
    Ok(())
}

/// The floor bristle that holds the cargo's lateral load `M f`: `F_t = −μ F_n z_b / z_max`
/// = `M f`, so `z_b = −M f z_max / (μ F_n)`, which must stay within `z_max`.
fn hold(
    b: &StartBox,
    block: &StartBlock,
    forces: &[f64],
    force: [f64; 2],
    eval: &mut dyn FnMut(ExprId) -> f64,
    y: &mut [f64],
) -> Result<(), StartError> {
    // The checker allows one floor particle held by friction in a settled cargo.
    let Some(h) = b.holds.first() else { return Ok(()) };
    let total: f64 = b.particles.iter().map(|&(i, _)| eval(block.particles[i].mass)).sum();
    let (mu, z_max) = (eval(h.mu), eval(h.presliding));
    let normal = forces.get(h.contact).copied().unwrap_or(0.0);
    let lateral = force[0].hypot(force[1]);
    if lateral == 0.0 {
        return Ok(());
    }
    let deflection = force.map(|f| -total * f * z_max / (mu * normal));
    let size = deflection[0].hypot(deflection[1]);
    // A NaN (no normal force to hold with) cannot hold either.
    if size.is_nan() || size > z_max {
        let s = eval(block.specific_force);
        let degrees = |tangent: f64| tangent.atan().to_degrees();
        return Err(StartError::Slides {
            cargo: b.cargo.clone(),
            span: b.span,
            mu,
            slope: lateral.atan2(s).to_degrees(),
            holds: degrees(mu * normal / (total * s)),
        });
    }
    for (state, z) in h.bristle.iter().zip(deflection) {
        y[*state as usize] = z;
    }
    Ok(())
}
