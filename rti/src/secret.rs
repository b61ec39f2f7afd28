//! The shared secret that admits federates to a server listening beyond loopback.
//!
//! The server refuses to listen on a non-loopback address without one; federates present
//! it in `Hello`. Clients take it from [`set_client_secret`] or, failing that, from the
//! environment variable [`SECRET_ENV`]. This keeps strangers on the network out of a
//! federation; it does not encrypt the traffic.

use std::net::SocketAddr;
use std::sync::OnceLock;

use crate::error::RtiError;

/// The environment variable holding the secret, for `cb3a rti` and every client.
pub const SECRET_ENV: &str = "CB3A_RTI_SECRET";

static CLIENT_SECRET: OnceLock<String> = OnceLock::new();

/// Sets the secret this process's TCP ambassadors present (once; later calls are ignored
/// and return false). Without it they use [`SECRET_ENV`].
pub fn set_client_secret(secret: impl Into<String>) -> bool {
    CLIENT_SECRET.set(secret.into()).is_ok()
}

/// The secret a client sends in `Hello` (empty if none).
pub(crate) fn client_secret() -> String {
    match CLIENT_SECRET.get() {
        Some(s) => s.clone(),
        None => std::env::var(SECRET_ENV).unwrap_or_default(),
    }
}

/// Whether `given` equals `expected`, in time independent of where they differ (so the
/// secret cannot be guessed byte by byte from response times).
pub(crate) fn same_secret(given: &str, expected: &str) -> bool {
    let (a, b) = (given.as_bytes(), expected.as_bytes());
    let mut diff = a.len() ^ b.len();
    for (i, &y) in b.iter().enumerate() {
        let x = a.get(i).copied().unwrap_or(0);
        diff |= usize::from(x ^ y);
    }
    diff == 0
}

/// Refuses to serve `addr` beyond loopback without a secret.
pub(crate) fn check_listen(addr: SocketAddr, secret: Option<&str>) -> Result<(), RtiError> {
    if addr.ip().is_loopback() || secret.is_some_and(|s| !s.is_empty()) {
        return Ok(());
    }
    Err(RtiError::ConnectionFailed {
        reason: format!(
            "refusing to listen on {addr} without a shared secret: anyone who can reach it could join. \
             Set one (`cb3a rti --secret`, or {SECRET_ENV}) and give it to the federates, or listen on 127.0.0.1"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn secrets_compare_whole() {
        assert!(same_secret("abc", "abc"));
        assert!(!same_secret("abd", "abc"));
        assert!(!same_secret("ab", "abc"));
        assert!(!same_secret("abcd", "abc"));
        assert!(!same_secret("", "abc"));
    }

    #[test]
    fn beyond_loopback_needs_a_secret() {
        let any: SocketAddr = "0.0.0.0:1".parse().unwrap();
        let lo: SocketAddr = "127.0.0.1:1".parse().unwrap();
        assert!(check_listen(lo, None).is_ok());
        assert!(check_listen(any, None).is_err());
        assert!(check_listen(any, Some("")).is_err());
        assert!(check_listen(any, Some("s3cret")).is_ok());
    }
}
