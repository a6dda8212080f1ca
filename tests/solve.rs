//! Validation of the hybrid integrator against closed forms, invariants, convergence
//! and an independent reference, on hand-written systems (`solve/systems.rs`).

mod systems;

mod accuracy;
mod errors;
mod events;
pub mod sand_bag;
