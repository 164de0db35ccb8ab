//! FMI 2.0 Co-Simulation export layer, with no physics in it.
//!
//! A model implements [`Model`] and declares its interface once as a [`Description`] (the
//! variable table); [`export_fmi2!`] then emits the 34 FMI 2.0 common and co-simulation C entry
//! points for it, and [`xml::model_description`] writes its `modelDescription.xml` from the same
//! table, [`html::documentation_html`] its documentation page.
//!
//! An FMU declares its variables once, with [`variables!`]: a struct whose fields are handles of each
//! variable's type ([`vr::Real`], [`vr::Integer`], [`vr::Boolean`], [`vr::Choice`]), each with its typed
//! declaration ([`Var`]: causality, variability, start, unit, min/max, description); the macro's `declare`
//! adds them to a [`TableBuilder`] in field order and returns the struct of handles, by which the model
//! reads and writes its [`Values`]. Enumerations are Rust enums implementing [`Choice`] ([`choice!`]),
//! read back as their items ([`Values::choice`]).
//!
//! The modules depend one way: [`capabilities`] (the `<CoSimulation>` flags) imports nothing of the crate,
//! [`description`] (the table's types) nothing but it; [`mod@choice`] (enumerations as Rust enums) the
//! description's `Enumeration`; [`xml`] and [`html`] write from the description; [`guid`] hashes what
//! [`xml`] writes; [`instance`] (the entry points) and [`describe`] (the describe binaries' command line)
//! use them; [`vr`] (the handles, and the typed access to the instance's [`Values`]), [`table`] (the
//! builder) and [`declare`] (the declaration macro over it) sit beside them, used by the FMU crates only.

pub mod abi;
pub mod capabilities;
pub mod choice;
pub mod declare;
pub mod describe;
pub mod description;
pub mod guid;
pub mod html;
pub mod instance;
pub mod logger;
mod markup;
pub mod resource;
pub mod statics;
pub mod table;
#[cfg(any(test, feature = "test-support"))]
pub mod test_support;
pub mod vr;
pub mod xml;

pub use choice::Choice;
pub use declare::{family, Declare};
pub use description::*;
pub use instance::{Context, Failure, Instance, Model, Values};
pub use table::{TableBuilder, Var};

/// The FMI 2.0 functions a co-simulation FMU exports: the whole dynamic symbol table of ours.
pub const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Emits the 34 `extern "C"` FMI 2.0 entry points for a [`Model`] type, and the two tests every
/// FMU crate runs (its variable table is valid; its committed modelDescription.xml is current).
/// Invoke it once, in the cdylib crate of one FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[cfg(test)]
        mod __fmi2_table_tests {
            #[allow(unused_imports)]
            use super::*;
            use $crate::Model as _;
            #[test]
            fn table_is_valid() {
                <$model>::description().validate().unwrap();
            }
            #[test]
            fn committed_model_description_is_current() {
                $crate::committed_model_description_is_current(<$model>::description(), env!("CARGO_MANIFEST_DIR")).unwrap();
            }
        }

        mod __fmi2_entry_points {
            use super::*;
            use std::os::raw::c_char;
            use $crate::abi::*;
            use $crate::instance as i;
            type M = $model;

            /// Frees the FMU's tables when the library is unloaded ([`$crate::statics`]). The
            /// entry sits here, in the cdylib itself, because the linker may drop a `#[used]`
            /// static that lives in a dependency's object file.
            #[cfg(all(target_os = "linux", not(test)))]
            #[used]
            #[link_section = ".fini_array"]
            static __FMI2_UNLOAD: extern "C" fn() = $crate::statics::unload;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                i::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                i::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                i::set_debug_logging::<M>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                i::instantiate::<M>(name, ty, guid, res, f, visible, logging_on)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                i::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_def: fmi2Boolean,
                tol: f64,
                start: f64,
                stop_def: fmi2Boolean,
                stop: f64,
            ) -> fmi2Status {
                i::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                i::enter_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                i::exit_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                i::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                i::reset::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                i::get_real::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                i::get_integer::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                i::get_boolean::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                i::get_string::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                i::set_real::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                i::set_integer::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                i::set_boolean::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                i::set_string::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                i::get_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                i::set_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                i::free_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                i::serialized_fmu_state_size::<M>(c, s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, size: usize) -> fmi2Status {
                i::serialize_fmu_state::<M>(c, s, b, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                i::deserialize_fmu_state::<M>(c, b, size, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _z: *const fmi2ValueReference,
                _nz: usize,
                _dv: *const fmi2Real,
                _dz: *mut fmi2Real,
            ) -> fmi2Status {
                i::get_directional_derivative::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                order: *const fmi2Integer,
                v: *const fmi2Real,
            ) -> fmi2Status {
                i::set_real_input_derivatives::<M>(c, vr, n, order, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                order: *const fmi2Integer,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                i::get_real_output_derivatives::<M>(c, vr, n, order, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status {
                i::do_step::<M>(c, t, h, no_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                i::cancel_step::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status {
                i::get_status::<M>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status {
                i::get_real_status::<M>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status {
                i::get_integer_status::<M>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status {
                i::get_boolean_status::<M>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status {
                i::get_string_status::<M>(c, k, v)
            }
        }
    };
}

/// The test every FMU crate runs: the committed `modelDescription/<modelIdentifier>.xml` (beside the
/// crate, in the workspace) is what the variable table generates now, its version is [`RELEASE`]'s, and a GUID the description gives
/// ahead of time ([`DescriptionCache::ahead_of_time`]) is the table's.
pub fn committed_model_description_is_current(d: &Description, crate_dir: &str) -> Result<(), String> {
    if d.version != RELEASE.version {
        return Err(format!(
            "{} is version {}, but RELEASE (its generationDateAndTime) is {}",
            d.model_identifier, d.version, RELEASE.version
        ));
    }
    let fresh = xml::model_description(d, d.guid());
    let path = std::path::Path::new(crate_dir).join("..").join("modelDescription").join(format!("{}.xml", d.model_identifier));
    match std::fs::read_to_string(&path) {
        Ok(committed) if committed == fresh => {}
        _ => return Err(format!("{} is stale or missing: run `cargo xtask fmu` and commit it", path.display())),
    }
    match d.guid_cache.ahead() {
        Some(g) if g != d.guid() => Err(format!(
            "the GUID given ahead of time, {}, is not the table's {} (the binary was built before {} was written: build again)",
            g,
            d.guid(),
            path.display()
        )),
        _ => Ok(()),
    }
}

/// The GUID of the committed `modelDescription/<model_identifier>.xml` of the crate that invokes it, read
/// at compile time (a `&'static str`; the file itself is not linked in), for
/// [`DescriptionCache::ahead_of_time`]. Cargo rebuilds the crate when the file changes. Its use: a
/// library loaded afresh for every instance need not write and hash its whole XML in `fmi2Instantiate`.
#[macro_export]
macro_rules! committed_guid {
    ($model_identifier:literal) => {{
        const GUID: [u8; $crate::guid::GUID_LEN] =
            $crate::guid::guid_in(include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/", $model_identifier, ".xml")));
        const S: &str = match ::core::str::from_utf8(&GUID) {
            Ok(s) => s,
            Err(_) => panic!("the committed GUID is not UTF-8"),
        };
        S
    }};
}
