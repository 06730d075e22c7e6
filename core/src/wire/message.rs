//! The messages a robot sends, and their bodies: postcard (serde) encodings of a small enum.
//!
//! A body is at most [`MAX_BODY`] bytes and travels in one frame or is split over up to 16
//! (docs/wire-format.md §3). Integers are postcard varints (LEB128); byte strings are a varint
//! length and the bytes. [`Message::parse`] checks every field against the receiver's map
//! dimensions, so a parsed message only names cells of the map.

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::grid::{Cell, Dims};

use super::{DecodeError, Delta, Digest, EncodeError, MAX_BODY, Packing};

/// What a robot says about itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct State {
    /// Where it stands.
    pub pos: Cell,
    /// Its goal (its own cell if it has none).
    pub goal: Cell,
}

/// A message, as the encoder takes it and the decoder gives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Message<'a> {
    /// The sender's state and the cells it learned since its last update (possibly none).
    Update {
        /// Position and goal.
        state: State,
        /// Newly known cells.
        delta: Delta<'a>,
    },
    /// The sender's state and a digest of (part of) its map: the first step of the catch-up
    /// exchange, sent when a teammate comes into range after being apart.
    Digest {
        /// Position and goal.
        state: State,
        /// The digest.
        digest: Digest<'a>,
    },
    /// The answer to a teammate's digest: the sender's knowledge of the blocks that differ.
    CatchUp {
        /// The teammate whose digest this answers (others may use it too).
        to: u8,
        /// The cells.
        delta: Delta<'a>,
    },
    /// The sender has stopped for good (its own map is complete, or its planner stopped): it
    /// stays at `state.pos` from now on and sends nothing more but catch-up answers.
    Final {
        /// Where it stays (its goal is its own cell).
        state: State,
        /// Newly known cells, as in an update.
        delta: Delta<'a>,
    },
    /// What the sender heard and forwards to teammates that may not have heard it
    /// (docs/decentralized.md §15): teammates' latest states and cells it learned from
    /// teammates.
    Relay {
        /// Teammates' states, as their own updates (or final reports) gave them.
        states: Relayed<'a>,
        /// Cells learned from teammates.
        delta: Delta<'a>,
    },
}

/// Bytes of one relayed state: teammate, flags, round (2), position (2), goal (2).
pub const RELAYED_LEN: usize = 8;

/// One teammate's state in a [`Message::Relay`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RelayedState {
    /// Whose state it is.
    pub about: u8,
    /// The round of the update that said it (16 bits, as a frame's header).
    pub round: u16,
    /// Its position and goal.
    pub state: State,
    /// It came in a final report: the teammate has stopped for good.
    pub done: bool,
}

impl RelayedState {
    /// Writes its [`RELAYED_LEN`] bytes: `about`, flags (bit 0: done), then round,
    /// position and goal, little-endian.
    pub fn write(&self, out: &mut [u8; RELAYED_LEN]) -> Result<(), EncodeError> {
        let (pos, goal) = (index(self.state.pos)?, index(self.state.goal)?);
        let [r0, r1] = self.round.to_le_bytes();
        let [p0, p1] = pos.to_le_bytes();
        let [g0, g1] = goal.to_le_bytes();
        *out = [self.about, u8::from(self.done), r0, r1, p0, p1, g0, g1];
        Ok(())
    }
}

/// The states of a [`Message::Relay`], [`RELAYED_LEN`] bytes each, checked against the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Relayed<'a> {
    bytes: &'a [u8],
    dims: Dims,
}

impl<'a> Relayed<'a> {
    /// States from their bytes (a whole number of entries, flags 0 or 1, cells inside `dims`).
    pub fn new(bytes: &'a [u8], dims: Dims) -> Result<Self, DecodeError> {
        if bytes.len() % RELAYED_LEN != 0 {
            return Err(DecodeError::Malformed);
        }
        for e in bytes.chunks_exact(RELAYED_LEN) {
            let b = |k: usize| e.get(k).copied().unwrap_or(0);
            if b(1) > 1 {
                return Err(DecodeError::Malformed);
            }
            cell(u16::from_le_bytes([b(4), b(5)]), dims)?;
            cell(u16::from_le_bytes([b(6), b(7)]), dims)?;
        }
        Ok(Relayed { bytes, dims })
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.bytes.len() / RELAYED_LEN
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    /// The bytes.
    pub const fn bytes(&self) -> &'a [u8] {
        self.bytes
    }

    /// The states, in order.
    pub fn iter(&self) -> impl Iterator<Item = RelayedState> + 'a {
        let dims = self.dims;
        self.bytes.chunks_exact(RELAYED_LEN).filter_map(move |e| {
            let b = |k: usize| e.get(k).copied().unwrap_or(0);
            let w = |k: usize| u16::from_le_bytes([b(k), b(k + 1)]);
            Some(RelayedState {
                about: b(0),
                done: b(1) == 1,
                round: w(2),
                state: State {
                    pos: cell(w(4), dims).ok()?,
                    goal: cell(w(6), dims).ok()?,
                },
            })
        })
    }
}

impl fmt::Display for Message<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Message::Update { state, delta } => write!(
                f,
                "update: at {}, goal {}, {} cells",
                state.pos.index(),
                state.goal.index(),
                delta.count()
            ),
            Message::Digest { state, digest } => write!(
                f,
                "digest: at {}, goal {}, blocks {}..{}",
                state.pos.index(),
                state.goal.index(),
                digest.first(),
                digest.first() + digest.len()
            ),
            Message::CatchUp { to, delta } => {
                write!(f, "catch-up for robot {to}: {} cells", delta.count())
            }
            Message::Final { state, delta } => write!(
                f,
                "final: stays at {}, {} cells",
                state.pos.index(),
                delta.count()
            ),
            Message::Relay { states, delta } => {
                write!(f, "relay: {} states, {} cells", states.len(), delta.count())
            }
        }
    }
}

/// The serde form of a body. The variant order is part of the format (its index is the
/// body's first byte): append only.
#[derive(Serialize, Deserialize)]
enum Body<'a> {
    Update {
        pos: u16,
        goal: u16,
        #[serde(borrow)]
        delta: WireDelta<'a>,
    },
    Digest {
        pos: u16,
        goal: u16,
        first: u16,
        #[serde(borrow)]
        entries: &'a [u8],
    },
    CatchUp {
        to: u8,
        #[serde(borrow)]
        delta: WireDelta<'a>,
    },
    Final {
        pos: u16,
        goal: u16,
        #[serde(borrow)]
        delta: WireDelta<'a>,
    },
    Relay {
        #[serde(borrow)]
        states: &'a [u8],
        #[serde(borrow)]
        delta: WireDelta<'a>,
    },
}

#[derive(Serialize, Deserialize)]
enum WireDelta<'a> {
    Packed {
        start: u16,
        len: u16,
        #[serde(borrow)]
        bits: &'a [u8],
    },
    Runs {
        start: u16,
        #[serde(borrow)]
        tokens: &'a [u8],
    },
}

impl<'a> WireDelta<'a> {
    fn of(d: &Delta<'a>) -> Self {
        match d.packing {
            Packing::Packed => WireDelta::Packed {
                start: d.start,
                len: d.len,
                bits: d.bytes,
            },
            Packing::Runs => WireDelta::Runs {
                start: d.start,
                tokens: d.bytes,
            },
        }
    }

    fn check(self, dims: Dims) -> Result<Delta<'a>, DecodeError> {
        match self {
            WireDelta::Packed { start, len, bits } => Delta::packed(start, len, bits, dims),
            WireDelta::Runs { start, tokens } => Delta::runs(start, tokens, dims),
        }
    }
}

fn cell(i: u16, dims: Dims) -> Result<Cell, DecodeError> {
    dims.cell_at(usize::from(i)).ok_or(DecodeError::OutOfRange)
}

fn index(c: Cell) -> Result<u16, EncodeError> {
    u16::try_from(c.index()).map_err(|_| EncodeError::Invalid)
}

impl<'a> Message<'a> {
    /// Parses a message body against the receiver's map dimensions.
    ///
    /// Errors: [`DecodeError::Malformed`] if the bytes are not one whole body (unknown
    /// variant, short, trailing bytes, bad packing), [`DecodeError::OutOfRange`] if a cell or
    /// block lies outside `dims`.
    pub fn parse(body: &'a [u8], dims: Dims) -> Result<Self, DecodeError> {
        if body.len() > MAX_BODY {
            return Err(DecodeError::Malformed);
        }
        let (b, rest) =
            postcard::take_from_bytes::<Body<'a>>(body).map_err(|_| DecodeError::Malformed)?;
        if !rest.is_empty() {
            return Err(DecodeError::Malformed);
        }
        Ok(match b {
            Body::Update { pos, goal, delta } => Message::Update {
                state: State {
                    pos: cell(pos, dims)?,
                    goal: cell(goal, dims)?,
                },
                delta: delta.check(dims)?,
            },
            Body::Digest {
                pos,
                goal,
                first,
                entries,
            } => Message::Digest {
                state: State {
                    pos: cell(pos, dims)?,
                    goal: cell(goal, dims)?,
                },
                digest: Digest::new(first, entries, dims)?,
            },
            Body::CatchUp { to, delta } => Message::CatchUp {
                to,
                delta: delta.check(dims)?,
            },
            Body::Final { pos, goal, delta } => Message::Final {
                state: State {
                    pos: cell(pos, dims)?,
                    goal: cell(goal, dims)?,
                },
                delta: delta.check(dims)?,
            },
            Body::Relay { states, delta } => Message::Relay {
                states: Relayed::new(states, dims)?,
                delta: delta.check(dims)?,
            },
        })
    }

    /// Writes the body into `out`; returns its length. Errors if it does not fit in `out` or
    /// in [`MAX_BODY`] bytes.
    pub fn write_body(&self, out: &mut [u8]) -> Result<usize, EncodeError> {
        let body = match *self {
            Message::Update { state, delta } => Body::Update {
                pos: index(state.pos)?,
                goal: index(state.goal)?,
                delta: WireDelta::of(&delta),
            },
            Message::Digest { state, digest } => Body::Digest {
                pos: index(state.pos)?,
                goal: index(state.goal)?,
                first: digest.first,
                entries: digest.entries,
            },
            Message::CatchUp { to, delta } => Body::CatchUp {
                to,
                delta: WireDelta::of(&delta),
            },
            Message::Final { state, delta } => Body::Final {
                pos: index(state.pos)?,
                goal: index(state.goal)?,
                delta: WireDelta::of(&delta),
            },
            Message::Relay { states, delta } => Body::Relay {
                states: states.bytes,
                delta: WireDelta::of(&delta),
            },
        };
        let limit = out.len().min(MAX_BODY);
        let out = out.get_mut(..limit).unwrap_or(&mut []);
        match postcard::to_slice(&body, out) {
            Ok(b) => Ok(b.len()),
            Err(_) => Err(EncodeError::TooLarge),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn update_body_bytes() {
        let d = Dims::new(15, 15).unwrap();
        let c = d.cell(7, 7).unwrap();
        let delta = Delta::packed(c.index() as u16 + 1, 3, &[0b10_01_01], d).unwrap();
        let m = Message::Update {
            state: State { pos: c, goal: c },
            delta,
        };
        let mut out = [0u8; MAX_BODY];
        let n = m.write_body(&mut out).unwrap();
        // variant 0, pos 112 (1 byte), goal 112, packed 0, start 113, len 3, 1 byte of bits.
        assert_eq!(&out[..n], &[0, 112, 112, 0, 113, 3, 1, 0b10_01_01]);
        assert_eq!(Message::parse(&out[..n], d), Ok(m));
        assert_eq!(
            Message::parse(&out[..n - 1], d),
            Err(DecodeError::Malformed)
        );
        let mut longer = out;
        longer[n] = 0;
        assert_eq!(
            Message::parse(&longer[..n + 1], d),
            Err(DecodeError::Malformed)
        );
        // The same bytes on a smaller map name cells outside it.
        let small = Dims::new(5, 5).unwrap();
        assert_eq!(
            Message::parse(&out[..n], small),
            Err(DecodeError::OutOfRange)
        );
    }

    /// The example frame of docs/wire-format.md §7.
    #[test]
    fn the_documented_example_frame() {
        let d = Dims::new(15, 15).unwrap();
        let c = d.cell(7, 7).unwrap();
        let delta = Delta::packed(113, 3, &[0x25], d).unwrap();
        let m = Message::Update {
            state: State { pos: c, goal: c },
            delta,
        };
        let mut tx = super::super::Encoder::new(1, 64).unwrap();
        let mut out = [0u8; super::super::MAX_BATCH];
        let f = tx.encode(3, &m, &mut out).unwrap().bytes();
        let hex = [
            0x01, 0x01, 0x03, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x70, 0x70, 0x00, 0x71, 0x03,
            0x01, 0x25, 0x14, 0x23,
        ];
        assert_eq!(f, &hex);
    }

    #[test]
    fn a_relay_round_trips_and_bad_states_are_refused() {
        let d = Dims::new(15, 15).unwrap();
        let st = RelayedState {
            about: 2,
            round: 300,
            state: State {
                pos: d.cell(3, 4).unwrap(),
                goal: d.cell(5, 6).unwrap(),
            },
            done: true,
        };
        let mut bytes = [0u8; RELAYED_LEN];
        st.write(&mut bytes).unwrap();
        assert_eq!(bytes, [2, 1, 44, 1, 49, 0, 81, 0]);
        let m = Message::Relay {
            states: Relayed::new(&bytes, d).unwrap(),
            delta: Delta::EMPTY,
        };
        let mut out = [0u8; MAX_BODY];
        let n = m.write_body(&mut out).unwrap();
        // Variant 4, 8 state bytes with their length, the empty delta.
        assert_eq!(n, 1 + 1 + 8 + 3);
        let back = Message::parse(&out[..n], d).unwrap();
        assert_eq!(back, m);
        let Message::Relay { states, .. } = back else {
            panic!("{back:?}")
        };
        assert_eq!(states.iter().collect::<heapless::Vec<_, 2>>(), [st]);
        let mut flags = bytes;
        flags[1] = 2;
        assert_eq!(Relayed::new(&flags, d), Err(DecodeError::Malformed));
        assert_eq!(Relayed::new(&bytes[..7], d), Err(DecodeError::Malformed));
        let mut far = bytes;
        far[5] = 9;
        assert_eq!(Relayed::new(&far, d), Err(DecodeError::OutOfRange));
    }

    #[test]
    fn unknown_variant_is_malformed() {
        let d = Dims::new(15, 15).unwrap();
        assert_eq!(Message::parse(&[7, 0, 0], d), Err(DecodeError::Malformed));
        assert_eq!(Message::parse(&[], d), Err(DecodeError::Malformed));
    }
}
