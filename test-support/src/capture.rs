//! A writer that keeps what is written in memory, shared between its clones: tests point a
//! log subscriber at it (tracing's `with_writer`) and read the log back to check a reason.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

/// In-memory bytes behind a lock; every clone writes to and reads the same buffer.
#[derive(Debug, Clone, Default)]
pub struct SharedBuf(Arc<Mutex<Vec<u8>>>);

impl SharedBuf {
    pub fn new() -> Self {
        Self::default()
    }

    /// Everything written so far, as text (invalid UTF-8 replaced).
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.lock()).into_owned()
    }

    /// A writer that panicked mid-test must not hide what was logged before it.
    fn lock(&self) -> MutexGuard<'_, Vec<u8>> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl std::io::Write for SharedBuf {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.lock().extend_from_slice(bytes);
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::SharedBuf;
    use std::io::Write;

    #[test]
    fn clones_share_one_buffer() {
        let buf = SharedBuf::new();
        let mut writer = buf.clone();
        writer.write_all(b"first ").unwrap();
        buf.clone().write_all(b"second").unwrap();
        assert_eq!(buf.text(), "first second");
    }
}
