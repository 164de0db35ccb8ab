//! For tests that drive the generic entry points of [`crate::instance`] in process, without a packaged FMU:
//! this crate's own and the FMU crates' counted set-up tests (`tests/init_cost.rs`). Compiled for this
//! crate's tests and with the `test-support` feature, which those crates enable as a dev-dependency only.

use crate::abi::*;
use crate::instance as fmi;
use crate::statics;
use crate::Model;
use std::ffi::{c_char, c_void, CStr, CString};
use std::time::{Duration, Instant};

/// A master's logger with the fixed arguments plus the one "%s" argument the layer always passes.
pub type FixedLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, *const c_char);

/// Callbacks with `logger` as the master's logger and `env` as its environment. The logger is variadic;
/// Rust cannot define a variadic function on stable, so `logger` takes the one "%s" argument, which is how
/// the x86-64 and AArch64 (non-Apple) C calling conventions deliver it.
pub fn callbacks(logger: FixedLogger, env: *mut c_void) -> fmi2CallbackFunctions {
    let logger = unsafe {
        std::mem::transmute::<
            FixedLogger,
            unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
        >(logger)
    };
    fmi2CallbackFunctions { logger: Some(logger), allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: env }
}

/// A logger that drops every message.
pub extern "C" fn quiet(_: fmi2ComponentEnvironment, _: fmi2String, _: fmi2Status, _: fmi2String, _: fmi2String, _: *const c_char) {}

/// The two masters a set-up is counted under: one that keeps the library loaded (100 instances), and one
/// that loads it per instance (20), as FMPy's `FMU2Slave` does. (name, instances, loaded afresh for each)
pub const MASTERS: [(&str, u64, bool); 2] = [("loaded once", 100, false), ("loaded per instance", 20, true)];

/// One instance of `M` from fmi2Instantiate to fmi2FreeInstance (default experiment set-up, initialised,
/// terminated); the times of fmi2Instantiate and of fmi2ExitInitializationMode.
pub fn cycle<M: Model>(guid: &CStr) -> (Duration, Duration) {
    let (name, f) = (CString::new("cost").unwrap(), callbacks(quiet, std::ptr::null_mut()));
    unsafe {
        let t0 = Instant::now();
        let c = fmi::instantiate::<M>(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &f, 0, 0);
        let t_inst = t0.elapsed();
        assert!(!c.is_null());
        assert_eq!(fmi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi::enter_initialization_mode::<M>(c), fmi2OK);
        let t1 = Instant::now();
        assert_eq!(fmi::exit_initialization_mode::<M>(c), fmi2OK);
        let t_exit = t1.elapsed();
        assert_eq!(fmi::terminate::<M>(c), fmi2OK);
        fmi::free_instance::<M>(c);
        (t_inst, t_exit)
    }
}

/// `n` [`cycle`]s of `M` with the GUID `guid`, in a library unloaded before each (`fresh`: what the
/// library's `.fini_array` hook runs at `dlclose`, [`statics::release_all`]) or kept loaded. Holds that no
/// fmi2Instantiate wrote and hashed the modelDescription.xml (the GUID is the one given ahead of time) and
/// prints the median times, which are not asserted. The test that calls it must be the only one in its
/// process: nothing else may touch the library's tables while they are freed.
pub fn set_up_instances<M: Model>(guid: &str, n: u64, fresh: bool) {
    let guid = CString::new(guid).unwrap();
    let mut times = vec![];
    for _ in 0..n {
        if fresh {
            assert!(statics::release_all() > 0, "the unload freed the library's tables");
        }
        times.push(cycle::<M>(&guid));
        assert!(!M::description().guid_cache.guid_computed(), "fmi2Instantiate wrote and hashed the modelDescription.xml");
    }
    let median = |mut v: Vec<Duration>| {
        v.sort();
        v[v.len() / 2].as_secs_f64() * 1e3
    };
    println!(
        "  median fmi2Instantiate {:.3} ms, fmi2ExitInitializationMode {:.3} ms (not asserted)",
        median(times.iter().map(|t| t.0).collect()),
        median(times.iter().map(|t| t.1).collect())
    );
}
