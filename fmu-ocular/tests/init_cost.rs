//! The cost of an OcularPlant instance's set-up (fmi2Instantiate to fmi2ExitInitializationMode with the
//! default pulse_step = rule, a 10 deg saccade), held by counting work, not by timing it (issue 11: under a
//! millisecond; fmi2ExitInitializationMode was 21-28 ms, a bisection of the pulse width with a full
//! saccade simulation per step): a return to that search (about 24 landing simulations and 250 000
//! right-hand sides of the plant), to a variable table built per instance, or to the modelDescription.xml
//! written and hashed in every fmi2Instantiate fails here on any machine. The times are printed, not
//! asserted.
//!
//! Two masters (`fmi2_export::test_support`, shared with fmu-stress): one that keeps the library loaded
//! (100 instances), and one that loads it per instance, as FMPy's `FMU2Slave` does. This file holds one
//! test, so nothing else in its process touches the library's tables while they are freed.

use biomech::ocular::count;
use fmi2_export::test_support::{set_up_instances, MASTERS};
use fmu_ocular::OcularFmu;

#[test]
fn the_set_up_of_an_instance_is_counted() {
    for (phase, n, fresh) in MASTERS {
        let (tables, work) = (fmu_ocular::table_builds(), count::work());
        set_up_instances::<OcularFmu>(fmi2_export::committed_guid!("OcularPlant"), n, fresh);
        let (w, builds) = (count::work() - work, fmu_ocular::table_builds() - tables);
        println!("{phase}, {n} instances: {builds} table build(s), {w:?}");
        assert_eq!(builds, if fresh { n } else { 1 }, "the variable table is built once per loaded library");
        // every initialisation searches the pulse width: 3 trials for the default 10 deg saccade, about 7 600
        // right-hand sides; the eye stops on the target within the nonlinear flight after the pulse, so the
        // linearisation of the plant at the target (the landing window's tail) is not needed (at most one)
        assert_eq!((w.pulse_searches, w.full_windows), (n, 0), "{w:?}");
        assert!(w.tail_models <= n, "{w:?}");
        assert!(w.landings <= 4 * n, "{w:?}");
        assert!(w.rhs <= 10_000 * n, "{w:?}");
    }
}
