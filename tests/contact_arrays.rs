//! Contact arrays (`contact floor[i]: p[i] on shelf` in a `for` loop): a column of particles
//! each on its own contact, declared by a loop, runs exactly as the same column written out
//! by hand with one plain-named contact per particle, on both backends: the same system, the
//! same samples to the bit, the same events. Its elements are outputs from the model and from
//! the scenario (`col.floor[2].force`), and its events are named after them
//! (`col.floor[2].touchdown`).

use std::path::Path;

use stow::diag::SourceMap;
use stow::pipeline::{self, BackendKind, Preparation, Prepared};
use stow::run::{RunOptions, RunRecord};
use stow::sema::MemoryLoader;

/// Particles in the column.
const N: usize = 5;

/// Prepares a scenario given as text (with the embedded stdlib), or panics with its
/// diagnostics.
fn prepare_text(text: &str) -> Prepared {
    let mut loader = MemoryLoader::new().with("m.stow", text);
    let mut sources = SourceMap::new();
    match pipeline::prepare(Path::new("m.stow"), &mut loader, &mut sources, &[]) {
        (Preparation::Ready(p), _) => *p,
        (_, diags) => panic!("the model does not prepare: {diags:?}\n{text}"),
    }
}

/// The column dropped 5 mm on a course (so that every contact lifts off and strikes again),
/// with the contacts written by `contacts` and read by `outputs`. Contact `i` is stiffer
/// with `i` and has its own restitution, so that no two behave alike.
fn column(contacts: &str, outputs: &str) -> String {
    format!(
        "model column(n = {N}, total = 5 kg) {{
            particle p[n] {{ mass = total / n }}
            for i in 0..n - 1 {{
                spring p[i] -- p[i + 1] {{ stiffness = 40 kN/m }}
                damper p[i] -- p[i + 1] {{ damping = 15 N*s/m }}
            }}
            {contacts}
        }}
        vehicle truck {{ motion = course(class = F, speed = 21 mph, length = 8 m, seed = 5) }}
        mount box on truck {{ at = (-1, 0, 0.8) m }}
        cargo col = column() in box {{ start = drop(5 mm) }}
        {outputs}
        simulate {{ until = 0.5 s; sample = 2 kHz }}"
    )
}

/// The properties of contact `i`, as an expression of `i` (a loop variable or a number).
fn properties(i: &str) -> String {
    format!(
        "{{ stiffness = 100 kN/m * ({i} + 1); damping = 30 N*s/m; shelf_mass = 0.2 kg; restitution = 0.1 * {i} }}"
    )
}

fn run(prepared: &Prepared, kind: BackendKind) -> RunRecord {
    let params = prepared.lowered.system.default_params();
    pipeline::run(prepared, kind, &params, &RunOptions::default()).expect("a run").0
}

#[test]
fn a_loop_of_contacts_runs_as_the_contacts_written_out_by_hand() {
    let in_loop = column(
        &format!("for i in 0..n {{ contact floor[i]: p[i] on shelf {} }}", properties("i")),
        "output second = col.floor[1].force
        output third = col.floor[2].force
        output top_gap = col.floor[4].gap",
    );
    let by_hand: String = (0..N)
        .map(|i| format!("contact floor{i}: p[{i}] on shelf {}\n", properties(&i.to_string())))
        .collect();
    let by_hand = column(
        &by_hand,
        "output second = col.floor1.force
        output third = col.floor2.force
        output top_gap = col.floor4.gap",
    );
    let (looped, written) = (prepare_text(&in_loop), prepare_text(&by_hand));
    let (a, b) = (&looped.lowered.system, &written.lowered.system);
    assert_eq!((a.n_states(), a.modes.len(), a.guards.len()), (b.n_states(), b.modes.len(), b.guards.len()));
    for (i, (g, h)) in a.guards.iter().zip(&b.guards).enumerate() {
        assert_eq!(g.name, format!("col.floor[{i}]"));
        assert_eq!(h.name, format!("col.floor{i}"));
    }
    for kind in [BackendKind::Interpreter, BackendKind::Jit] {
        let (x, y) = (run(&looped, kind), run(&written, kind));
        assert_eq!(x.series, y.series, "{kind:?}: the samples");
        let events = |r: &RunRecord| -> Vec<(usize, String, u64, u64, u64)> {
            r.events
                .iter()
                .map(|e| {
                    let kind = e.kind.name().to_string();
                    (e.guard, kind, e.time.to_bits(), e.velocity_before.to_bits(), e.velocity_after.to_bits())
                })
                .collect()
        };
        assert_eq!(events(&x), events(&y), "{kind:?}: the events");
        // Every contact of the column strikes and leaves, and the outputs are its elements'.
        for i in 0..N {
            assert!(x.events.iter().any(|e| e.guard == i && e.kind.name() == "touchdown"), "floor[{i}]");
            assert!(x.events.iter().any(|e| e.guard == i && e.kind.name() == "lift_off"), "floor[{i}]");
        }
        assert!(x.series[0].iter().any(|&f| f > 0.0) && x.series[1].iter().any(|&f| f > 0.0));
    }
}

#[test]
fn a_contact_array_is_read_inside_its_model_after_the_loop() {
    let inside = column(
        &format!(
            "for i in 0..n {{ contact floor[i]: p[i] on shelf {} }}
            output middle = floor[2].force + floor[n - 1].gap * 1 N/m",
            properties("i")
        ),
        "output middle = col.middle
        output direct = col.floor[2].force + col.floor[4].gap * 1 N/m",
    );
    let prepared = prepare_text(&inside);
    let record = run(&prepared, BackendKind::Interpreter);
    assert_eq!(record.names, ["middle", "direct"]);
    assert_eq!(record.series[0], record.series[1]);
    assert!(record.series[0].iter().any(|&f| f > 1.0));
}
