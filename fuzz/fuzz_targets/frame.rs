//! Frame decoding from arbitrary bytes: `read_frame` and a `Receiver` (duplicate windows,
//! reassembly) give a value or an error, never a panic; every message that comes out
//! re-encodes to a message that decodes equal, and merges into a map without panicking.
//!
//! The input is a mode byte, then frames, each one length byte and that many bytes. With bit
//! 0 of the mode set, each frame's last two bytes are overwritten with its CRC, so that the
//! fuzzer also explores what lies behind the CRC check (reassembly, bodies, deltas).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mazeswarm_core::wire::{self, Encoder, MAX_BATCH, Message, Receiver};
use mazeswarm_core::{Dims, KnownMap};

fuzz_target!(|data: &[u8]| {
    let _ = wire::read_frame(data);
    let dims = Dims::new(15, 15).unwrap();
    let mut rx = Receiver::<11, 2>::new(0, 11, dims).unwrap();
    let mut map = KnownMap::<225>::new(dims).unwrap();
    let Some((&mode, mut rest)) = data.split_first() else {
        return;
    };
    let mut buf = [0u8; 256];
    while let Some((&n, tail)) = rest.split_first() {
        let (bytes, tail) = tail.split_at(usize::from(n).min(tail.len()));
        rest = tail;
        let frame = &mut buf[..bytes.len()];
        frame.copy_from_slice(bytes);
        if mode & 1 == 1 && frame.len() >= 2 {
            let k = frame.len() - 2;
            let crc = wire::frame::CRC16.checksum(&frame[..k]).to_le_bytes();
            frame[k..].copy_from_slice(&crc);
        }
        let frame = &*frame;
        let _ = wire::read_frame(frame);
        if let Ok(Some(m)) = rx.receive(frame) {
            check(&m, dims);
            match m {
                Message::Update { delta, .. }
                | Message::CatchUp { delta, .. }
                | Message::Final { delta, .. } => {
                    let _ = wire::apply(&mut map, &delta);
                }
                Message::Digest { digest, .. } => {
                    let mut out = wire::DirtySet::<{ wire::dirty_words(225) }>::new();
                    let _ = wire::select(&map, &digest, &mut out);
                }
                _ => {}
            }
        }
    }
    assert!(rx.stats().dropped() <= data.len() as u32 + 1);
});

/// A decoded message encodes again (at any MTU) into frames that decode to it.
fn check(m: &Message<'_>, dims: Dims) {
    let mut tx = Encoder::new(1, 27).unwrap();
    let mut out = [0u8; MAX_BATCH];
    let frames = tx.encode(0, m, &mut out).expect("a decoded message re-encodes");
    let mut rx = Receiver::<11, 1>::new(0, 11, dims).unwrap();
    let mut got = None;
    for f in frames {
        assert!(f.len() <= 27);
        if let Some(back) = rx.receive(f).expect("re-encoded frames decode") {
            got = Some(format!("{back:?}"));
        }
    }
    assert_eq!(got, Some(format!("{m:?}")));
}
