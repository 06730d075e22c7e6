//! Frame decoding from arbitrary bytes: `read_frame` and a `Receiver` (duplicate windows,
//! reassembly) give a value or an error, never a panic; every message that comes out
//! re-encodes to a message that decodes equal, and merges into a map without panicking.
//!
//! The input is cut into frames: each starts with one length byte, then that many bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mazeswarm_core::wire::{self, Encoder, MAX_BATCH, Message, Receiver};
use mazeswarm_core::{Dims, KnownMap};

fuzz_target!(|data: &[u8]| {
    let _ = wire::read_frame(data);
    let dims = Dims::new(15, 15).unwrap();
    let mut rx = Receiver::<11, 2>::new(0, 11, dims).unwrap();
    let mut map = KnownMap::<225>::new(dims).unwrap();
    let mut rest = data;
    while let Some((&n, tail)) = rest.split_first() {
        let (frame, tail) = tail.split_at(usize::from(n).min(tail.len()));
        rest = tail;
        let _ = wire::read_frame(frame);
        if let Ok(Some(m)) = rx.receive(frame) {
            check(&m, dims);
            match m {
                Message::Update { delta, .. } | Message::CatchUp { delta, .. } => {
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
