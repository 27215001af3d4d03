//! Integration tests of kitevtol-core: one binary made of modules, one per area.

/// A rayon pool of `threads` threads, for the same-bits-for-any-thread-count checks.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

mod equilibrium;
mod integrators;
mod layers;
mod plant;
mod scenario;
mod sim;
