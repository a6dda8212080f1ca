//! Validation of the hybrid integrator against closed forms, invariants, convergence
//! and an independent reference, on hand-written systems (`solve/systems.rs`).

#[path = "solve/systems.rs"]
mod systems;

#[path = "solve/accuracy.rs"]
mod accuracy;
#[path = "solve/errors.rs"]
mod errors;
#[path = "solve/events.rs"]
mod events;
#[path = "solve/sand_bag.rs"]
mod sand_bag;
