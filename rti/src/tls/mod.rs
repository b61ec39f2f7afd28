//! Optional TLS (rustls) for the native and the Federate Protocol connections.
//!
//! * Servers: [`ServerTls`] holds the certificate chain and key (`cb3a rti --tls-cert FILE
//!   --tls-key FILE`). Each accepted connection is decrypted by a small relay in front of
//!   the unchanged server (see [`ServerTls`]), so every limit of [`crate::ServerLimits`]
//!   applies to TLS connections as to plain ones.
//! * Clients: `tls://HOST:PORT` (native) and `fedpros://HOST:PORT` (Federate Protocol)
//!   endpoints verify the server against the trust root of [`set_client_tls_ca`] or, failing
//!   that, the PEM file named by [`TLS_CA_ENV`]. There is no built-in list of public roots:
//!   an RTI certificate is normally issued by the federation's own CA.
//!
//! TLS encrypts and authenticates the server; it does not admit federates. Listening
//! beyond loopback still requires the shared secret (`--secret`), which TLS keeps from
//! being read off the network.

pub(crate) mod client;
mod server;

use std::path::{Path, PathBuf};
use std::sync::{Arc, RwLock};

use rustls::pki_types::pem::PemObject;
use rustls::pki_types::{CertificateDer, PrivateKeyDer};

pub use server::ServerTls;

/// The environment variable naming the PEM file of CA certificates that clients trust.
pub const TLS_CA_ENV: &str = "CB3A_RTI_TLS_CA";

/// What went wrong loading TLS material.
#[derive(Debug, thiserror::Error)]
pub enum TlsError {
    /// A PEM file could not be read or parsed.
    #[error("TLS: {what} {}: {reason}", path.display())]
    File {
        /// What the file should hold ("certificate", "private key", "trust root").
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// Why it was rejected.
        reason: String,
    },
    /// rustls refused the combination (a key that does not match the certificate, ...).
    #[error("TLS configuration: {0}")]
    Config(#[from] rustls::Error),
}

/// ring rather than rustls's default aws-lc-rs: no C/CMake build of aws-lc on every
/// machine and CI run. rustls marks ring's provider deprecated for lacking post-quantum key
/// exchange; classical ECDHE is what both ends get.
#[allow(deprecated)]
fn provider() -> Arc<rustls::crypto::CryptoProvider> {
    Arc::new(rustls::crypto::ring::default_provider())
}

/// Every certificate in the PEM file at `path` (at least one).
fn certificates(path: &Path, what: &'static str) -> Result<Vec<CertificateDer<'static>>, TlsError> {
    let file_error = |reason: String| TlsError::File { what, path: path.to_path_buf(), reason };
    let certs = CertificateDer::pem_file_iter(path)
        .map_err(|e| file_error(e.to_string()))?
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| file_error(e.to_string()))?;
    if certs.is_empty() {
        return Err(file_error("no CERTIFICATE block in the file".into()));
    }
    Ok(certs)
}

/// The private key in the PEM file at `path` (PKCS#8, PKCS#1 or SEC1).
fn private_key(path: &Path) -> Result<PrivateKeyDer<'static>, TlsError> {
    PrivateKeyDer::from_pem_file(path).map_err(|e| TlsError::File {
        what: "private key",
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

static CLIENT_ROOTS: RwLock<Option<Arc<rustls::ClientConfig>>> = RwLock::new(None);

/// Sets the CA certificates (a PEM file) this process's `tls://` and `fedpros://`
/// ambassadors trust, replacing any set before. Without it they read [`TLS_CA_ENV`].
pub fn set_client_tls_ca(path: impl AsRef<Path>) -> Result<(), TlsError> {
    let config = client_config(path.as_ref())?;
    if let Ok(mut roots) = CLIENT_ROOTS.write() {
        *roots = Some(config);
    }
    Ok(())
}

fn client_config(ca: &Path) -> Result<Arc<rustls::ClientConfig>, TlsError> {
    let mut roots = rustls::RootCertStore::empty();
    for cert in certificates(ca, "trust root")? {
        roots.add(cert).map_err(|e| TlsError::File {
            what: "trust root",
            path: ca.to_path_buf(),
            reason: e.to_string(),
        })?;
    }
    let config = rustls::ClientConfig::builder_with_provider(provider())
        .with_safe_default_protocol_versions()?
        .with_root_certificates(roots)
        .with_no_client_auth();
    Ok(Arc::new(config))
}

/// The client configuration for a TLS endpoint, or why there is none.
pub(crate) fn client_roots() -> Result<Arc<rustls::ClientConfig>, String> {
    if let Some(c) = CLIENT_ROOTS.read().ok().and_then(|r| r.clone()) {
        return Ok(c);
    }
    match std::env::var_os(TLS_CA_ENV) {
        Some(path) => client_config(Path::new(&path)).map_err(|e| e.to_string()),
        None => Err(format!(
            "a TLS endpoint needs a trust root: the CA certificate that signed the RTI's \
             certificate, as a PEM file (`--tls-ca FILE` or {TLS_CA_ENV})"
        )),
    }
}
