//! Handing the memory a finished run freed back to the system, so that a long batch stays
//! flat.
//!
//! A run allocates its wind field, its series and its work arrays (megabytes) and frees them
//! at its end. With glibc's allocator those large blocks come first from `mmap`; each one freed
//! raises the threshold below which later ones come from the heaps instead (the dynamic
//! `M_MMAP_THRESHOLD`), and the heaps of the worker threads then keep freed pages: without
//! a trim, 3 000 default landings on 2 threads (`benches/batch.py --threads 2 --scenario
//! landing --runs 3000`) reach a resident size of 153 MiB in the first half of the batch and
//! 195 MiB in the second. `malloc_trim(0)` after each run returns the free pages of every
//! heap (2 000 landings straight through the engine, resident size after the first and the
//! last 500: 43.5 and 50.7 MiB without it, 35.1 and 35.8 MiB with it). Elsewhere than glibc
//! this is a no-op.

/// Returns the free heap pages to the system (glibc), a no-op elsewhere.
pub(super) fn release_free_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only reorganises the allocator's free lists; it takes no pointer
    // from us and is thread-safe (it locks each arena).
    unsafe {
        libc::malloc_trim(0);
    }
}
