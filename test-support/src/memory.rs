//! How much memory a piece of work takes at its peak, as Linux counts it for the process: the
//! resident set's high-water mark (`VmHWM`), reset through `/proc/self/clear_refs` just before
//! the work. A test measuring this should be the only test of its binary, so that nothing else
//! runs in the process meanwhile.

/// A `kB` field of `/proc/self/status`, in bytes.
fn status_bytes(field: &str) -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kb: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// What `work` returned, its peak resident bytes above what was resident before it, and
/// what stays resident after it; an error names what Linux would not tell.
pub fn peak_above<T>(work: impl FnOnce() -> T) -> Result<(T, usize, usize), String> {
    // Writing 5 resets the peak to the current resident set (Linux 4.0 and later).
    std::fs::write("/proc/self/clear_refs", "5").map_err(|e| format!("/proc/self/clear_refs: {e}"))?;
    let before = status_bytes("VmRSS:").ok_or("no VmRSS in /proc/self/status")?;
    let out = work();
    let peak = status_bytes("VmHWM:").ok_or("no VmHWM in /proc/self/status")?;
    let after = status_bytes("VmRSS:").ok_or("no VmRSS in /proc/self/status")?;
    Ok((out, peak.saturating_sub(before), after.saturating_sub(before)))
}
