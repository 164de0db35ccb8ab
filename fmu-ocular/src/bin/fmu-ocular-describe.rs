//! Prints the generated modelDescription.xml / documentation of the OcularPlant FMU
//! (used by `cargo xtask fmu`).
fn main() {
    fmi2_export::describe::main::<fmu_ocular::OcularFmu>(fmu_ocular::DOCUMENTATION);
}
