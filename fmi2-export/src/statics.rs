//! Tables built once per loaded library, and freed when the library is unloaded.
//!
//! Rust never drops a `static`: a table built on first use into a `OnceLock` stays on the heap
//! after `dlclose` has unmapped the only code that knows about it, so a master that loads the FMU
//! once per run (FMPy's `simulate_fmu` in a sweep) loses the tables on every run. An
//! [`UnloadCell`] is a once-initialised cell that registers itself here, and the library's unload
//! hook ([`unload`], put into the cdylib's `.fini_array` by `export_fmi2!`; the ELF loader runs it
//! on `dlclose` and at exit) frees every registered value.
//!
//! The rule: the tables are freed at unload only if no instance is alive. A master that unloads
//! or exits with instances still alive keeps them (a leak of a process that is going away is
//! better than a table freed under a thread that may still be in a call).

use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};
use std::sync::Mutex;

/// A value built on first use (thread-safe, at most once while it lives) and freed by [`unload`].
pub struct UnloadCell<T: Send + Sync + 'static> {
    value: AtomicPtr<T>,
    init: Mutex<()>,
}

impl<T: Send + Sync + 'static> Default for UnloadCell<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Send + Sync + 'static> UnloadCell<T> {
    pub const fn new() -> Self {
        UnloadCell { value: AtomicPtr::new(std::ptr::null_mut()), init: Mutex::new(()) }
    }

    /// The value, built by `f` on the first call. A panic in `f` leaves the cell empty.
    /// (The built case inline, one load: every FMI call reads its tables through here.)
    #[inline]
    pub fn get_or_init(&'static self, f: impl FnOnce() -> T) -> &'static T {
        let p = self.value.load(Ordering::Acquire);
        if !p.is_null() {
            // SAFETY: a non-null pointer is a live Box, freed only by `unload`, after which no
            // code of the library runs.
            return unsafe { &*p };
        }
        self.build(f)
    }

    #[cold]
    #[inline(never)]
    fn build(&'static self, f: impl FnOnce() -> T) -> &'static T {
        let _guard = self.init.lock().unwrap_or_else(|e| e.into_inner());
        let p = self.value.load(Ordering::Acquire);
        if !p.is_null() {
            return unsafe { &*p };
        }
        let b = Box::into_raw(Box::new(f()));
        register(self);
        self.value.store(b, Ordering::Release);
        unsafe { &*b }
    }

    /// Whether the value has been built (and not freed).
    pub fn is_built(&self) -> bool {
        !self.value.load(Ordering::Acquire).is_null()
    }
}

trait Release: Sync {
    /// Drops the value, if any. Safety: no reference to it may be used afterwards.
    unsafe fn release(&self);
}

impl<T: Send + Sync + 'static> Release for UnloadCell<T> {
    unsafe fn release(&self) {
        let p = self.value.swap(std::ptr::null_mut(), Ordering::AcqRel);
        if !p.is_null() {
            drop(Box::from_raw(p));
        }
    }
}

/// Room for every cell of one library (an FMU has two or three). A fixed array, so that the
/// registry itself owns no heap memory that would outlive the library.
const MAX_CELLS: usize = 16;
static REGISTRY: Mutex<[Option<&'static dyn Release>; MAX_CELLS]> = Mutex::new([None; MAX_CELLS]);

fn register(cell: &'static dyn Release) {
    let mut r = REGISTRY.lock().unwrap_or_else(|e| e.into_inner());
    let this = cell as *const dyn Release as *const ();
    if r.iter().flatten().any(|c| std::ptr::eq(*c as *const dyn Release as *const (), this)) {
        return;
    }
    // Full: the cell is kept for the life of the process (a leak at unload, never a crash).
    if let Some(slot) = r.iter_mut().find(|s| s.is_none()) {
        *slot = Some(cell);
    }
}

static LIVE_INSTANCES: AtomicUsize = AtomicUsize::new(0);

/// Tests that create instances hold it shared; the test of the instance count holds it alone.
#[cfg(test)]
pub(crate) static TEST_LOCK: std::sync::RwLock<()> = std::sync::RwLock::new(());

pub(crate) fn instance_created() {
    LIVE_INSTANCES.fetch_add(1, Ordering::AcqRel);
}

pub(crate) fn instance_freed() {
    LIVE_INSTANCES.fetch_sub(1, Ordering::AcqRel);
}

/// Instances of this library not yet freed.
pub fn live_instances() -> usize {
    LIVE_INSTANCES.load(Ordering::Acquire)
}

/// The unload hook: frees every registered cell if no instance is alive; returns how many cells
/// it freed. `export_fmi2!` puts it into the library's `.fini_array`.
pub extern "C" fn unload() {
    release_all();
}

/// [`unload`]'s body, with its count (for tests).
pub fn release_all() -> usize {
    if live_instances() != 0 {
        return 0;
    }
    let mut r = REGISTRY.lock().unwrap_or_else(|e| e.into_inner());
    let mut n = 0;
    for slot in r.iter_mut() {
        if let Some(c) = slot.take() {
            // SAFETY: no instance is alive, so no call is using a table; the library is going.
            unsafe { c.release() };
            n += 1;
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicBool;

    static DROPPED: AtomicBool = AtomicBool::new(false);
    struct Probe(Vec<u8>);
    impl Drop for Probe {
        fn drop(&mut self) {
            DROPPED.store(true, Ordering::SeqCst);
        }
    }
    static CELL: UnloadCell<Probe> = UnloadCell::new();

    #[test]
    fn built_once_freed_at_unload_and_rebuilt_after() {
        let _alone = TEST_LOCK.write().unwrap_or_else(|e| e.into_inner());
        let mut calls = 0;
        let a = CELL.get_or_init(|| {
            calls += 1;
            Probe(vec![1; 1000])
        }) as *const Probe;
        let b = CELL.get_or_init(|| {
            calls += 1;
            Probe(vec![2; 1000])
        }) as *const Probe;
        assert_eq!((a, calls), (b, 1));
        // an instance alive: nothing is freed
        instance_created();
        assert_eq!(release_all(), 0);
        assert!(CELL.is_built() && !DROPPED.load(Ordering::SeqCst));
        instance_freed();
        assert!(release_all() >= 1);
        assert!(!CELL.is_built() && DROPPED.load(Ordering::SeqCst));
        // a library that is used again after a release builds afresh
        assert_eq!(CELL.get_or_init(|| Probe(vec![3; 10])).0[0], 3);
    }
}
