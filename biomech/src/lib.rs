//! The physics of Martin & Schovanec, "The Control and Mechanics of Human Movement Systems",
//! as plain safe Rust with no FMI in it. The FMU crates (`fmu-*`) are thin glue over this crate,
//! so the ocular and gait models reuse the same musculotendon code as the muscle FMU.

pub mod gait;
pub mod muscle;
pub mod ocular;
pub mod ode;
pub mod roots;
pub mod stress;
pub mod v3;
