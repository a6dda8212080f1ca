//! The paths of 3-D cargos' particles across the floor (docs/physics.md §8), as outputs a
//! run records: what a top view draws.
//!
//! A run records outputs only. [`add_path_outputs`] appends, for each particle of each 3-D
//! cargo, two hidden outputs that are its states `CARGO.PARTICLE.x` and `.y` (with their
//! rates, the right-hand side of those states), and says which they are and which guards
//! are the particle's walls. It changes nothing else: the states, the right-hand side, the
//! guards and the existing outputs (and their indices) stay as they were, so a run of the
//! extended system integrates the same steps and records the same values, with two more
//! columns per particle when hidden outputs are recorded. A system without 3-D cargos is
//! left untouched.
//!
//! Nothing here runs or draws: `stow plot run` and `stow report` call it before their run.

use super::derivative::TimeDerivative;
use super::switches::Degree;
use super::system::{OutputDef, System};
use crate::expr::Node;
use crate::units::Dim;

/// One particle's path: the outputs that hold its position and the guards of its walls.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParticleOutputs {
    /// The particle's name within its cargo: `body`, `p[2]`.
    pub particle: String,
    /// The outputs of its position along e1 and e2 (indices into `System::outputs`).
    pub outputs: [usize; 2],
    /// Its walls' guards (indices into `System::guards`): those whose events report the
    /// particle's velocity along e1 or e2.
    pub walls: Vec<usize>,
}

/// A 3-D cargo's paths.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CargoPaths {
    /// The cargo (an index into `System::cargos`).
    pub cargo: usize,
    /// Its particles, in the order they are declared.
    pub particles: Vec<ParticleOutputs>,
}

/// Appends the hidden outputs of every 3-D cargo's particles' `x` and `y` to `system` and
/// says where they are; empty (and `system` unchanged) when it has no 3-D cargo.
pub fn add_path_outputs(system: &mut System) -> Vec<CargoPaths> {
    let mut found = Vec::new();
    let boxes: Vec<_> = system.starts.iter().flat_map(|b| b.boxes.iter().cloned()).collect();
    for start in boxes {
        let Some(cargo) = system.cargos.iter().position(|c| c.name == start.cargo) else { continue };
        let prefix = format!("{}.", start.cargo);
        let mut particles = Vec::new();
        for (_, lateral) in &start.particles {
            let x_name = &system.states[lateral[0].q as usize].name;
            let particle = x_name.strip_prefix(&prefix).and_then(|n| n.strip_suffix(".x")).unwrap_or(x_name);
            let particle = particle.to_string();
            let outputs = [lateral[0].q, lateral[1].q].map(|state| push_state_output(system, state));
            let velocities = [lateral[0].v, lateral[1].v];
            let walls =
                (0..system.guards.len()).filter(|&g| velocities.contains(&system.guards[g].body.0)).collect();
            particles.push(ParticleOutputs { particle, outputs, walls });
        }
        found.push(CargoPaths { cargo, particles });
    }
    found
}

/// Appends a hidden output that is state `state`, named and dimensioned as the state is;
/// returns its index.
fn push_state_output(system: &mut System, state: u32) -> usize {
    let info = &system.states[state as usize];
    let (name, span) = (info.name.clone(), info.span);
    let expr = system.pool.leaf(Node::State(state), span);
    let rate = TimeDerivative::new(&system.rhs, system.inputs.len()).of(&mut system.pool, expr);
    let curved = Degree::default().curved(&system.pool, expr);
    system.outputs.push(OutputDef { name, unit: "m".into(), dim: Dim::LENGTH, expr, visible: false, span });
    system.output_rates.push(rate);
    system.curved_outputs.push(curved);
    system.outputs.len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_PARTICLES: &str = "
vehicle hull { motion = stationary }
mount box on hull {
    at     = (0, 0, 0) m
    normal = (0, 0.2588190451, 0.9659258263)
}
model pair(mass = 5 kg) {
    particle a { mass = mass }
    particle b { mass = mass }
    spring a -- b { stiffness = 10 kN/m }
    contact floor: a on shelf { stiffness = 2 MN/m }
    contact sides: b on walls { stiffness = 5 MN/m }
}
model single(mass = 5 kg) {
    particle a { mass = mass }
    contact floor: a on shelf { stiffness = 2 MN/m }
}
cargo one = pair() in box {
    space = 3d
    start = drop(5 mm)
    walls = { x = -0.3 m .. 0.3 m, y = -0.2 m .. 0.2 m }
}
cargo flat = single() in box { start = drop(5 mm) }
output z = flat.a.q
simulate { until = 0.1 s }
";

    fn system() -> System {
        crate::pipeline::compile_text(TWO_PARTICLES).unwrap_or_else(|e| panic!("{e}")).system
    }

    #[test]
    fn each_particle_of_a_3d_cargo_gets_its_x_and_y_as_hidden_outputs() {
        let mut system = system();
        let before = system.outputs.len();
        let paths = add_path_outputs(&mut system);
        assert_eq!(paths.len(), 1, "the 1-D cargo has no path");
        assert_eq!(system.cargos[paths[0].cargo].name, "one");
        let names: Vec<&str> = paths[0].particles.iter().map(|p| p.particle.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        assert_eq!(system.outputs.len(), before + 4);
        assert_eq!((system.output_rates.len(), system.curved_outputs.len()), (before + 4, before + 4));
        for p in &paths[0].particles {
            for (o, axis) in p.outputs.iter().zip(["x", "y"]) {
                let output = &system.outputs[*o];
                assert_eq!(output.name, format!("one.{}.{axis}", p.particle));
                assert!(!output.visible && output.unit == "m");
                let state = system.states.iter().position(|s| s.name == output.name).expect("a state");
                assert_eq!(system.pool.node(output.expr), Node::State(state as u32));
                // The rate of a state is its right-hand side.
                assert_eq!(system.output_rates[*o], system.rhs[state]);
            }
        }
        // Only `b` strikes the walls: its four planes.
        let walls: Vec<&str> =
            paths[0].particles[1].walls.iter().map(|&g| system.guards[g].name.as_str()).collect();
        assert_eq!(walls, ["one.sides.x_lo", "one.sides.x_hi", "one.sides.y_lo", "one.sides.y_hi"]);
        assert!(paths[0].particles[0].walls.is_empty());
    }

    #[test]
    fn a_system_without_3d_cargo_is_left_as_it_was() {
        let start = TWO_PARTICLES.find("cargo one").expect("the 3-D cargo");
        let end = TWO_PARTICLES.find("cargo flat").expect("the 1-D cargo");
        let flat = format!("{}{}", &TWO_PARTICLES[..start], &TWO_PARTICLES[end..])
            .replace("contact sides: b on walls { stiffness = 5 MN/m }", "");
        let mut system = crate::pipeline::compile_text(&flat).unwrap_or_else(|e| panic!("{e}")).system;
        let (outputs, nodes) = (system.outputs.len(), system.pool.len());
        assert!(add_path_outputs(&mut system).is_empty());
        assert_eq!((system.outputs.len(), system.pool.len()), (outputs, nodes));
    }
}
