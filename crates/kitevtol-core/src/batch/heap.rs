//! Handing the memory a finished run freed back to the system, so that a long batch stays
//! flat.
//!
//! A run allocates its wind field, its series and its work arrays (megabytes) and frees them
//! at its end. With glibc's allocator those large blocks come first from `mmap`; each one freed
//! raises the threshold below which later ones come from the heaps instead (the dynamic
//! `M_MMAP_THRESHOLD`), and the heaps of the worker threads then keep freed pages.
//! `malloc_trim(0)` after each run returns the free pages of every heap: 2 000 default
//! landings on 2 threads straight through the engine (`_core.run_batch`) hold 43.5 MiB
//! after the first 500 and 50.7 MiB after the last 500 without it, 35.1 and 35.8 MiB with it;
//! a call takes ~0.65 ms. Elsewhere than glibc this is a no-op.

/// Returns the free heap pages to the system (glibc), a no-op elsewhere.
pub(super) fn release_free_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only reorganises the allocator's free lists; it takes no pointer
    // from us and is thread-safe (it locks each arena).
    unsafe {
        libc::malloc_trim(0);
    }
}
