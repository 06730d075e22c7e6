//! The serial link's promises (core/src/serial.rs) as properties, the stable twin of the
//! `serial` fuzz target: arbitrary bytes never panic a decoder and drop at most one message
//! per delimiter; messages survive garbage between them, in order and intact.

use mazeswarm_core::serial::{Decoder, FromRobot, MAX_ENCODED, ToRobot, encode};
use proptest::prelude::*;

/// A message of every shape the host sends, from plain numbers.
fn message(kind: u8, a: u8, frame: &[u8]) -> ToRobot<'_> {
    match kind % 7 {
        0 => ToRobot::Start,
        1 => ToRobot::Hear(frame),
        2 => ToRobot::CatchUp,
        3 => ToRobot::Act,
        4 => ToRobot::Sensed(a),
        5 => ToRobot::Drove(a % 2 == 0),
        _ => ToRobot::Status,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(data in proptest::collection::vec(any::<u8>(), 0..600)) {
        let mut to = Box::new(Decoder::<MAX_ENCODED>::new());
        let mut from = Box::new(Decoder::<MAX_ENCODED>::new());
        let delimiters = data.iter().filter(|&&b| b == 0).count() as u32;
        for &b in &data {
            if let Some(Ok(())) = to.feed(b) {
                let _ = to.message::<ToRobot>();
            }
            if let Some(Ok(())) = from.feed(b) {
                let _ = from.message::<FromRobot>();
            }
        }
        prop_assert!(to.dropped() <= delimiters);
        prop_assert!(from.dropped() <= delimiters);
    }

    #[test]
    fn messages_survive_garbage_between_them(
        msgs in proptest::collection::vec(
            (any::<u8>(), any::<u8>(), proptest::collection::vec(any::<u8>(), 0..64)),
            1..8,
        ),
        garbage in proptest::collection::vec(proptest::collection::vec(1u8..=255, 0..40), 8),
    ) {
        let mut stream = Vec::new();
        let mut bursts = 0;
        for (k, (kind, a, frame)) in msgs.iter().enumerate() {
            let g = &garbage[k % garbage.len()];
            if !g.is_empty() {
                // A burst ended by a delimiter: one message's worth of noise.
                stream.extend_from_slice(g);
                stream.push(0);
                bursts += 1;
            }
            let mut out = [0u8; MAX_ENCODED];
            let n = encode(&message(*kind, *a, frame), &mut out).unwrap();
            stream.extend_from_slice(&out[..n]);
        }
        let mut rx = Box::new(Decoder::<MAX_ENCODED>::new());
        let mut got = 0;
        let mut wrong = 0;
        for &b in &stream {
            if let Some(Ok(())) = rx.feed(b) {
                if let Ok(m) = rx.message::<ToRobot>() {
                    let (kind, a, frame) = &msgs[got.min(msgs.len() - 1)];
                    if m == message(*kind, *a, frame) {
                        got += 1;
                    } else {
                        wrong += 1;
                    }
                }
            }
        }
        // Every message arrives; a burst of noise could pass the CRC only by chance (2^-16),
        // and would then have to be a well-formed message too.
        prop_assert_eq!(got, msgs.len());
        prop_assert!(wrong == 0 || wrong as u32 <= bursts);
        prop_assert!(rx.dropped() as usize + wrong <= bursts as usize);
    }
}
