//! The radio wire format: what robots that plan apart tell each other, as frames a real
//! radio can carry (BLE, LoRa, 802.15.4: 27 to 255 bytes).
//!
//! The contract (docs/wire-format.md):
//!
//! - a **frame** is at most the MTU (a run-time parameter, [`DEFAULT_MTU`] 64 bytes,
//!   [`MIN_MTU`]`..=`[`MAX_MTU`]): an 8-byte header (version, sender, round, sequence
//!   number, fragment index and count, payload length), the payload and a CRC-16 ([`frame`]);
//! - a **message** ([`Message`]) is a postcard body of at most [`MAX_BODY`] bytes, in one
//!   frame or in up to 16 fragments: a robot's state with the cells it learned
//!   ([`Message::Update`], [`Message::Final`] for its last), a digest of its map
//!   ([`Message::Digest`]) or a catch-up answer ([`Message::CatchUp`]) ([`message`]);
//! - cells travel packed 2 bits each over a window or run-length encoded, whichever is
//!   smaller ([`delta`]); the catch-up exchange compares per-block digests ([`digest`]);
//! - the [`Encoder`] writes frames into a caller's buffer; the [`Receiver`] takes any byte
//!   string and gives a message, `None` (a fragment kept for later) or a [`DecodeError`],
//!   dropping duplicates and stale frames and counting every drop ([`reassembly`]). No input
//!   makes either panic; both are fuzzed.
//!
//! ```
//! use mazeswarm_core::{Dims, KnownMap, Terrain};
//! use mazeswarm_core::wire::{self, DirtySet, Encoder, Message, Receiver, State, MAX_BATCH};
//!
//! let dims = Dims::new(15, 15).unwrap();
//! // Robot 0 learns two cells and sends an update with a 27-byte MTU.
//! let mut map = KnownMap::<225>::new(dims).unwrap();
//! let mut dirty = DirtySet::<{ wire::dirty_words(225) }>::new();
//! let here = dims.cell(1, 1).unwrap();
//! dirty.learn(&mut map, here, Terrain::Free);
//! dirty.learn(&mut map, dims.cell(1, 2).unwrap(), Terrain::Wall);
//! let mut tx = Encoder::new(0, 27).unwrap();
//! let mut out = [0u8; MAX_BATCH];
//! let state = State { pos: here, goal: dims.cell(5, 5).unwrap() };
//! let frames = tx.encode_update(1, state, &map, &mut dirty, &mut out)?;
//! assert!(dirty.is_empty());
//!
//! // Robot 1 of a team of 4 receives it and merges it into its own map.
//! let mut rx = Receiver::<4, 1>::new(1, 4, dims).unwrap();
//! let mut theirs = KnownMap::<225>::new(dims).unwrap();
//! for f in frames {
//!     assert!(f.len() <= 27);
//!     if let Ok(Some(Message::Update { state: s, delta })) = rx.receive(f) {
//!         assert_eq!(s, state);
//!         assert_eq!(wire::apply(&mut theirs, &delta).learned, 2);
//!     }
//! }
//! assert_eq!(theirs.knowledge(dims.cell(1, 2).unwrap()), mazeswarm_core::Knowledge::Wall);
//! // The same frame again is a duplicate.
//! let again = tx.encode_update(1, state, &map, &mut dirty, &mut out)?;
//! assert_eq!(again.count(), 1);
//! # Ok::<(), wire::EncodeError>(())
//! ```

use core::fmt;

pub mod delta;
pub mod digest;
pub mod encoder;
pub mod frame;
pub mod message;
pub mod reassembly;

pub use delta::{Applied, Delta, DirtySet, Packing, apply, apply_and_mark, dirty_words};
pub use digest::{Digest, select};
pub use encoder::{Encoder, Frames, MAX_BATCH};
pub use frame::{Frame, Header, read_frame};
pub use message::{Message, RELAYED_LEN, Relayed, RelayedState, State};
pub use reassembly::{Receiver, Stats};

/// The format's version: the first byte of every frame.
pub const VERSION: u8 = 1;
/// The MTU a robot uses unless told otherwise.
pub const DEFAULT_MTU: usize = 64;
/// The largest message body, in bytes: the reassembly buffer of one slot.
pub const MAX_BODY: usize = 128;
/// The most fragments of one message (4 bits in the header).
pub const MAX_FRAGMENTS: usize = 16;
/// The smallest MTU: header, CRC and a sixteenth of the largest body.
pub const MIN_MTU: usize = frame::OVERHEAD + MAX_BODY.div_ceil(MAX_FRAGMENTS);
/// The largest MTU (the length byte counts up to 255 - 10 payload bytes).
pub const MAX_MTU: usize = 255;

/// Why received bytes gave no message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum DecodeError {
    /// The CRC does not match: the frame was damaged.
    BadCrc,
    /// Shorter than a header, or than the length its header states.
    Truncated,
    /// A version this code does not speak.
    UnknownVersion(u8),
    /// The sender is not a teammate (outside the team, or this robot itself).
    ForeignSender(u8),
    /// The bytes are not a valid frame or body (bad length, fragment fields, encoding).
    Malformed,
    /// A cell or block outside the receiver's map.
    OutOfRange,
    /// A frame already received.
    Duplicate,
    /// A frame older than the receiver's window.
    Stale,
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DecodeError::BadCrc => f.write_str("bad CRC"),
            DecodeError::Truncated => f.write_str("truncated frame"),
            DecodeError::UnknownVersion(v) => write!(f, "unknown version {v}"),
            DecodeError::ForeignSender(s) => write!(f, "frame from robot {s}, not a teammate"),
            DecodeError::Malformed => f.write_str("malformed frame or message"),
            DecodeError::OutOfRange => f.write_str("cell outside the map"),
            DecodeError::Duplicate => f.write_str("duplicate frame"),
            DecodeError::Stale => f.write_str("stale frame"),
        }
    }
}

/// Why a message could not be encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum EncodeError {
    /// The output buffer is shorter than the frames (`needed` bytes; [`MAX_BATCH`] always
    /// suffices).
    BufferTooSmall {
        /// Bytes the frames need.
        needed: usize,
    },
    /// The body exceeds [`MAX_BODY`] bytes or 16 fragments.
    TooLarge,
    /// A field out of range (a cell beyond `u16`, or outside the map; bad fragment fields).
    Invalid,
}

impl fmt::Display for EncodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EncodeError::BufferTooSmall { needed } => {
                write!(f, "output buffer too small: {needed} bytes needed")
            }
            EncodeError::TooLarge => write!(f, "message larger than {MAX_BODY} bytes"),
            EncodeError::Invalid => f.write_str("field out of range"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_of_the_wire_state_for_15x15_and_10_teammates() {
        // 10 teammates besides this robot: a team of 11.
        let rx = size_of::<Receiver<11, 1>>();
        let rx2 = size_of::<Receiver<11, 2>>();
        let tx = size_of::<Encoder>();
        let dirty = size_of::<DirtySet<{ dirty_words(225) }>>();
        assert!(rx <= 256, "{rx}");
        assert!(rx2 <= 400, "{rx2}");
        assert_eq!(tx, 4);
        assert_eq!(dirty, 32);
    }

    #[test]
    fn errors_display() {
        let mut s: heapless::String<64> = heapless::String::new();
        use core::fmt::Write;
        write!(s, "{}", DecodeError::ForeignSender(12)).unwrap();
        assert_eq!(s, "frame from robot 12, not a teammate");
    }
}
