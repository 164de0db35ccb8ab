//! Prints the generated modelDescription.xml / documentation of the TibiaStress FMU
//! (used by `cargo xtask fmu`).
fn main() {
    fmi2_export::describe::main::<fmu_stress::StressFmu>(fmu_stress::DOCUMENTATION);
}
