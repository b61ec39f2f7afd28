//! Gives the heap memory a burst left free back to the operating system.
//!
//! glibc raises its mmap threshold each time a large mmapped block is freed (up to 32 MiB),
//! so after the first burst the server's large buffers (partial frames, send queues) come
//! from the heap arenas instead. Freed, they stay in the arenas as long as anything lives
//! above them, and resident memory ratchets up from burst to burst (measured: 237 MB kept
//! after a 200 MB burst). `malloc_trim(0)` walks every arena and returns free pages
//! wherever they are. It is called once a burst is over, not on every free: it costs a
//! walk of the heap.

/// Returns the free heap pages to the system; true if any were returned. A no-op (false)
/// where the C library is not glibc.
pub fn release_free_memory() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: malloc_trim takes a plain integer (the pad to keep at the top of the
        // heap), touches only the allocator's own state under its locks, and is safe to
        // call from any thread at any time.
        #[allow(unsafe_code)]
        let released = unsafe { libc::malloc_trim(0) };
        released == 1
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn freed_memory_is_returned() {
        // Many mid-sized blocks, freed while a small one allocated after them lives on:
        // without a trim their pages would stay resident.
        let blocks: Vec<Vec<u8>> = (0..256).map(|i| vec![i as u8; 256 * 1024]).collect();
        let pin = Box::new([1u8; 64]);
        drop(blocks);
        let returned = super::release_free_memory();
        assert!(returned || !cfg!(all(target_os = "linux", target_env = "gnu")));
        assert_eq!(pin[0], 1);
    }
}
