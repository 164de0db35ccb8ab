//! Prints the generated modelDescription.xml / documentation of the GaitSkeleton FMU
//! (used by `cargo xtask fmu`).
fn main() {
    fmi2_export::describe::main::<fmu_gait::GaitFmu>(fmu_gait::DOCUMENTATION);
}
