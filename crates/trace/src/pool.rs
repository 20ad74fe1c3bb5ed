//! The crate's one thread-pool builder: a local rayon pool of a given size, for callers
//! that ask for a thread count instead of rayon's global pool (all cores). Results never
//! depend on the pool: every parallel loop of the crate assigns work to fixed indices.

use std::fmt;

/// Why a thread pool could not be started (the operating system's reason).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PoolError(String);

impl fmt::Display for PoolError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PoolError {}

/// A rayon pool of `threads` threads (0: rayon's default, one per core).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, PoolError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PoolError(e.to_string()))
}
