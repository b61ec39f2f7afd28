//! A raw protocol client for tests that misbehave on purpose (the ambassador never would).

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

use cb3a_rti::wire::{PROTOCOL_VERSION, encode_frame, pb};
use prost::Message;

pub struct Raw {
    pub s: TcpStream,
    buf: Vec<u8>,
}

impl Raw {
    pub fn open(addr: &str) -> Raw {
        let s = TcpStream::connect(addr).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        Raw { s, buf: Vec::new() }
    }

    pub fn send(&mut self, id: u64, body: pb::client_frame::Body) {
        let mut out = Vec::new();
        encode_frame(&pb::ClientFrame { id, body: Some(body) }, &mut out);
        self.s.write_all(&out).unwrap();
    }

    pub fn hello(&mut self, version: u32) {
        self.hello_with_secret(version, "");
    }

    pub fn hello_with_secret(&mut self, version: u32, secret: &str) {
        self.send(
            0,
            pb::client_frame::Body::Hello(pb::Hello {
                protocol_version: version,
                client_name: "raw".into(),
                secret: secret.into(),
            }),
        );
    }

    /// The next frame, or None at end of stream.
    pub fn next(&mut self) -> Option<pb::ServerFrame> {
        loop {
            let mut slice = &self.buf[..];
            if let Ok(f) = pb::ServerFrame::decode_length_delimited(&mut slice) {
                let used = self.buf.len() - slice.len();
                self.buf.drain(..used);
                return Some(f);
            }
            let mut chunk = [0u8; 4096];
            match self.s.read(&mut chunk) {
                Ok(0) => return None,
                Ok(n) => self.buf.extend_from_slice(&chunk[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => return None,
                Err(e) => panic!("read: {e} (a closed connection was expected)"),
            }
        }
    }

    pub fn welcome(addr: &str) -> Raw {
        let mut r = Raw::open(addr);
        r.hello(PROTOCOL_VERSION);
        assert!(matches!(r.next().unwrap().body, Some(pb::server_frame::Body::Welcome(_))));
        r
    }

    /// Sends a request and returns the matching response result.
    pub fn call(&mut self, id: u64, body: pb::client_frame::Body) -> pb::response::Result {
        self.send(id, body);
        loop {
            if let Some(pb::server_frame::Body::Response(r)) = self.next().unwrap().body
                && r.id == id
            {
                return r.result.unwrap();
            }
        }
    }

    /// Everything until the server closes the stream (panics on timeout).
    pub fn until_closed(&mut self) -> Vec<pb::ServerFrame> {
        let mut v = Vec::new();
        while let Some(f) = self.next() {
            v.push(f);
        }
        v
    }

    /// Whether the server closed the stream within `wait` (nothing else may arrive).
    pub fn closed_within(&mut self, wait: Duration) -> bool {
        self.s.set_read_timeout(Some(wait)).unwrap();
        let mut chunk = [0u8; 64];
        let r = match self.s.read(&mut chunk) {
            Ok(0) => true,
            Ok(n) => panic!("unexpected {n} bytes from the server"),
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => true,
            Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {
                false
            }
            Err(e) => panic!("read: {e}"),
        };
        self.s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        r
    }
}
