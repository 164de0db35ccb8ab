//! Prints the generated modelDescription.xml / documentation of the Musculotendon FMU
//! (used by `cargo xtask fmu`).
fn main() {
    fmi2_export::describe::main::<fmu_muscle::MuscleFmu>(fmu_muscle::DOCUMENTATION);
}
