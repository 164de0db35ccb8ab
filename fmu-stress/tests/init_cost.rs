//! The cost of a TibiaStress instance's set-up (fmi2Instantiate to fmi2ExitInitializationMode), held by
//! counting work, not by timing it (issue 11: under a millisecond; it was 11 ms + 190 ms, then 7 ms +
//! 2.7 ms): a return to a set-up that writes and hashes the 1.2 MB modelDescription.xml in every
//! fmi2Instantiate, builds the variable table per instance, builds the sections more than once per
//! loaded library, or does the trigonometry per section, fails here on any machine. The times are
//! printed, not asserted.
//!
//! Two masters (`fmi2_export::test_support`, shared with fmu-ocular): one that keeps the library loaded
//! (100 instances), and one that loads it per instance, as FMPy's `FMU2Slave` does. This file holds one
//! test, so nothing else in its process touches the library's tables while they are freed.

use biomech::stress::count;
use fmi2_export::test_support::{set_up_instances, MASTERS};
use fmu_stress::StressFmu;

#[test]
fn the_set_up_of_an_instance_is_counted() {
    let n_sections = 51; // the default
    for (phase, n, fresh) in MASTERS {
        let (tables, work) = (fmu_stress::table_builds(), count::work());
        set_up_instances::<StressFmu>(fmi2_export::committed_guid!("TibiaStress"), n, fresh);
        let (w, builds) = (count::work() - work, fmu_stress::table_builds() - tables);
        println!("{phase}, {n} instances: {builds} table build(s), {w:?}");
        if !fresh {
            // one variable table, one set of prepared sections
            assert_eq!(builds, 1, "the variable table is built once per loaded library");
            assert_eq!((w.sections, w.angle_tables), (n_sections, 1), "the prepared sections are kept while the library is loaded");
        } else {
            // every load builds the table and the sections once, and no XML
            assert_eq!(builds, n);
            assert_eq!((w.sections, w.angle_tables), (n * n_sections, n), "one section geometry per section, one angle table per tibia");
            // two halves and at most two caps per section (8 chords' parts were integrated per section before)
            assert!(w.clipped_parts <= n * 4 * n_sections, "{w:?}");
        }
    }
}
