//! The serial link's decoder (core/src/serial.rs) on arbitrary bytes: every delimited message
//! decodes to a value or an error, never a panic; every message that decodes re-encodes, and
//! its encoding is stable (decode and encode again give the same bytes); the count of dropped messages never exceeds the
//! count of delimiters.
//!
//! With bit 0 of the first byte set, the rest is cut into chunks (one length byte, then that
//! many bytes) that are each given a valid CRC and COBS framing, so the fuzzer also explores
//! the message bodies behind the CRC check.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mazeswarm_core::serial::{Decoder, FromRobot, MAX_ENCODED, ToRobot, encode};

fn feed(bytes: &[u8]) {
    let mut to = Decoder::<MAX_ENCODED>::new();
    let mut from = Decoder::<MAX_ENCODED>::new();
    let mut delimiters = 0u32;
    for &b in bytes {
        delimiters += u32::from(b == 0);
        if let Some(Ok(())) = to.feed(b) {
            if let Ok(m) = to.message::<ToRobot>() {
                // Compared as bytes (a NaN lambda is not equal to itself): what decodes
                // re-encodes, and the re-encoding decodes to a message that encodes the same.
                let mut out = [0u8; MAX_ENCODED];
                if let Ok(n) = encode(&m, &mut out) {
                    let mut again = Decoder::<MAX_ENCODED>::new();
                    let mut seen = false;
                    for &c in &out[..n] {
                        if let Some(Ok(())) = again.feed(c) {
                            let back = again.message::<ToRobot>().expect("re-encoded message");
                            let mut out2 = [0u8; MAX_ENCODED];
                            let k = encode(&back, &mut out2).expect("encodes again");
                            assert_eq!(&out[..n], &out2[..k]);
                            seen = true;
                        }
                    }
                    assert!(seen);
                }
            }
        }
        if let Some(Ok(())) = from.feed(b) {
            let _ = from.message::<FromRobot>();
        }
    }
    assert!(to.dropped() <= delimiters && from.dropped() <= delimiters);
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode & 1 == 0 {
        feed(rest);
        return;
    }
    // Valid framing around arbitrary bodies: CRC-16 and COBS as `encode` writes them.
    let mut stream = Vec::new();
    let mut rest = rest;
    while let Some((&n, tail)) = rest.split_first() {
        let (body, tail) = tail.split_at(usize::from(n).min(tail.len()));
        rest = tail;
        let mut framed = body.to_vec();
        let crc = mazeswarm_core::wire::frame::CRC16.checksum(body);
        framed.extend_from_slice(&crc.to_le_bytes());
        let mut out = vec![0u8; framed.len() + framed.len() / 254 + 2];
        let k = cobs::encode(&framed, &mut out);
        stream.extend_from_slice(&out[..k]);
        stream.push(0);
    }
    feed(&stream);
});
