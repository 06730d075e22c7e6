//! The send side: turns what a robot wants to say into frames no larger than its MTU,
//! numbering them and splitting a body over several frames when it does not fit in one.
//!
//! Frames are written back to back into one caller-provided buffer; [`Frames`] walks them
//! (each frame's length is in its header). [`MAX_BATCH`] bytes always suffice, and that
//! buffer is the only one: a message's cells and its body are written into its far end and
//! cut into frames in place, front to back (a frame never reaches the part of the body still
//! to cut), so sending costs a robot no stack buffer of its own. The messages built from a
//! map (updates, finals, catch-up answers and digests) therefore need a buffer of at least
//! [`MAX_BATCH`] bytes; a shorter one is [`EncodeError::BufferTooSmall`].

use crate::grid::Dims;
use crate::map::KnownMapView;
use crate::util::move_within;

#[cfg(doc)]
use super::RELAYED_LEN;
use super::delta::{self, DirtySet};
use super::digest::{self, ENTRY_LEN};
use super::frame::{HEADER_LEN, Header, OVERHEAD, seal_frame};
use super::{EncodeError, MAX_BODY, MAX_FRAGMENTS, MAX_MTU, MIN_MTU, Message, Relayed, State};

/// Bytes of a message body besides its cells or digest entries, at most: the variant, a
/// position, a goal (3 bytes each as varints), the delta's variant and start (1 + 3).
/// Deltas and digests are cut to `MAX_BODY - BODY_RESERVE` bytes.
pub const BODY_RESERVE: usize = 12;

/// A buffer of this many bytes holds every batch of frames, whatever the MTU.
pub const MAX_BATCH: usize = MAX_BODY + MAX_FRAGMENTS * OVERHEAD;

/// The frames of one message, back to back in the caller's buffer.
#[derive(Clone, Copy, Debug)]
pub struct Frames<'a> {
    bytes: &'a [u8],
}

impl<'a> Frames<'a> {
    /// All the frames' bytes.
    pub const fn bytes(&self) -> &'a [u8] {
        self.bytes
    }
}

impl<'a> Iterator for Frames<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        let len = usize::from(*self.bytes.get(HEADER_LEN - 1)?) + OVERHEAD;
        let (f, rest) = self.bytes.split_at_checked(len)?;
        self.bytes = rest;
        Some(f)
    }
}

/// One robot's sender: its index, its MTU and its frame counter (4 bytes).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Encoder {
    me: u8,
    mtu: u8,
    seq: u16,
}

impl Encoder {
    /// The encoder of robot `me` with frames of at most `mtu` bytes; `None` unless
    /// `MIN_MTU <= mtu <= MAX_MTU`.
    pub const fn new(me: u8, mtu: usize) -> Option<Self> {
        if mtu < MIN_MTU || mtu > MAX_MTU {
            return None;
        }
        Some(Encoder {
            me,
            mtu: mtu as u8,
            seq: 0,
        })
    }

    /// The MTU.
    pub const fn mtu(&self) -> usize {
        self.mtu as usize
    }

    /// The sequence number of the next frame.
    pub const fn next_seq(&self) -> u16 {
        self.seq
    }

    /// Encodes `msg` in round `round` as one or more frames into `out`.
    pub fn encode<'o>(
        &mut self,
        round: u16,
        msg: &Message<'_>,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        let at = out.len().saturating_sub(MAX_BODY);
        let n = match out.get_mut(at..).map(|tail| msg.write_body(tail)) {
            Some(Ok(n)) => n,
            // A body that did not fit in a buffer shorter than a batch.
            _ if out.len() < MAX_BATCH => {
                return Err(EncodeError::BufferTooSmall { needed: MAX_BATCH });
            }
            Some(Err(e)) => return Err(e),
            None => return Err(EncodeError::TooLarge),
        };
        self.frames(round, at, n, out)
    }

    /// Cuts the body of `n` bytes at `out[at..]` into frames at the front of `out`:
    /// `ceil(n / (mtu - 10))` fragments of equal size but the last.
    fn frames<'o>(
        &mut self,
        round: u16,
        at: usize,
        n: usize,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        let Some(piece) = self.mtu().checked_sub(OVERHEAD).filter(|&p| p > 0) else {
            return Err(EncodeError::Invalid);
        };
        let count = n.div_ceil(piece).max(1);
        if count > MAX_FRAGMENTS || n == 0 {
            return Err(EncodeError::TooLarge);
        }
        let needed = n + count * OVERHEAD;
        if at.checked_add(n).is_none_or(|end| end > out.len()) {
            return Err(EncodeError::Invalid);
        }
        if out.len() < needed {
            return Err(EncodeError::BufferTooSmall { needed });
        }
        // The body moves to the very end: at least `count * OVERHEAD` bytes before it, so
        // frame k (at k * (piece + OVERHEAD), its header and CRC around its chunk) ends
        // before the body's chunk k + 1 begins.
        let start = out.len() - n;
        if !move_within(out, at..at + n, start) {
            return Err(EncodeError::Invalid);
        }
        let mut w = 0;
        for k in 0..count {
            let from = start + k * piece;
            let len = piece.min(n - k * piece);
            if !move_within(out, from..from + len, w + HEADER_LEN) {
                return Err(EncodeError::Invalid);
            }
            let h = Header {
                sender: self.me,
                round,
                seq: self.seq.wrapping_add(k as u16),
                index: k as u8,
                count: count as u8,
            };
            let rest = out.get_mut(w..).unwrap_or(&mut []);
            w += seal_frame(&h, len, rest)?;
        }
        self.seq = self.seq.wrapping_add(count as u16);
        Ok(Frames {
            bytes: out.get(..w).unwrap_or(&[]),
        })
    }

    /// Splits `out` into the room for a message's cells or digest entries (the front) and
    /// for its body (the last [`MAX_BODY`] bytes, from the returned index); an error if
    /// `out` is shorter than a batch.
    fn rooms(out: &mut [u8]) -> Result<(usize, &mut [u8], &mut [u8]), EncodeError> {
        if out.len() < MAX_BATCH {
            return Err(EncodeError::BufferTooSmall { needed: MAX_BATCH });
        }
        let at = out.len() - MAX_BODY;
        let (front, body) = out.split_at_mut(at);
        Ok((at, front, body))
    }

    /// An [`Message::Update`]: `state` and as many of `dirty`'s cells as fit in one body,
    /// which leave `dirty` (the rest stay for the next update). Cells of `dirty` that `map`
    /// does not know are dropped from it.
    pub fn encode_update<'o, const W: usize>(
        &mut self,
        round: u16,
        state: State,
        map: &KnownMapView,
        dirty: &mut DirtySet<W>,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        self.encode_cells(round, Cells::Update(state), map, dirty, out)
    }

    /// A [`Message::Final`]: as [`encode_update`](Self::encode_update), for the sender's last
    /// turn.
    pub fn encode_final<'o, const W: usize>(
        &mut self,
        round: u16,
        state: State,
        map: &KnownMapView,
        dirty: &mut DirtySet<W>,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        self.encode_cells(round, Cells::Final(state), map, dirty, out)
    }

    /// A [`Message::CatchUp`] for robot `to`: as many of `pending`'s cells (from
    /// [`digest::select`]) as fit in one body, which leave `pending`.
    pub fn encode_catch_up<'o, const W: usize>(
        &mut self,
        round: u16,
        to: u8,
        map: &KnownMapView,
        pending: &mut DirtySet<W>,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        self.encode_cells(round, Cells::CatchUp(to), map, pending, out)
    }

    /// A [`Message::Relay`]: the teammates' states `states` ([`RELAYED_LEN`] bytes each, as
    /// [`RelayedState::write`](super::RelayedState::write) writes them) and as many of
    /// `cells`' cells as fit in the rest of one body, which leave `cells`.
    pub fn encode_relay<'o, const W: usize>(
        &mut self,
        round: u16,
        states: &[u8],
        map: &KnownMapView,
        cells: &mut DirtySet<W>,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        // The states' length prefix is one byte while they are under 128 bytes.
        if states.len() + 1 + BODY_RESERVE > MAX_BODY {
            return Err(EncodeError::TooLarge);
        }
        Relayed::new(states, map.dims()).map_err(|_| EncodeError::Invalid)?;
        self.encode_cells(round, Cells::Relay(states), map, cells, out)
    }

    fn encode_cells<'o, const W: usize>(
        &mut self,
        round: u16,
        kind: Cells<'_>,
        map: &KnownMapView,
        dirty: &mut DirtySet<W>,
        out: &'o mut [u8],
    ) -> Result<Frames<'o>, EncodeError> {
        let state = match kind {
            Cells::Update(s) | Cells::Final(s) => Some(s),
            Cells::CatchUp(_) | Cells::Relay(_) => None,
        };
        check_state(state, map.dims())?;
        let room = match kind {
            Cells::Relay(states) => MAX_BODY - BODY_RESERVE - states.len() - 1,
            _ => MAX_BODY - BODY_RESERVE,
        };
        let (sizes, end) = delta::measure(map, dirty, room);
        let (packing, _) = sizes.best();
        let (at, cells, body) = Self::rooms(out)?;
        let d = delta::write(map, dirty, end, packing, cells).ok_or(EncodeError::TooLarge)?;
        let msg = match kind {
            Cells::Update(state) => Message::Update { state, delta: d },
            Cells::Final(state) => Message::Final { state, delta: d },
            Cells::CatchUp(to) => Message::CatchUp { to, delta: d },
            Cells::Relay(states) => Message::Relay {
                states: Relayed::new(states, map.dims()).map_err(|_| EncodeError::Invalid)?,
                delta: d,
            },
        };
        let n = msg.write_body(body)?;
        let frames = self.frames(round, at, n, out)?;
        dirty.clear_below(end);
        Ok(frames)
    }

    /// A [`Message::Digest`] of `map`'s blocks from `first`, as many as fit in one body.
    /// Returns the frames and the first block not covered (`None` when the digest reached
    /// the map's last block).
    pub fn encode_digest<'o>(
        &mut self,
        round: u16,
        state: State,
        map: &KnownMapView,
        first: usize,
        out: &'o mut [u8],
    ) -> Result<(Frames<'o>, Option<usize>), EncodeError> {
        check_state(Some(state), map.dims())?;
        let (at, room, body) = Self::rooms(out)?;
        let entries = room
            .get_mut(..(MAX_BODY - BODY_RESERVE) / ENTRY_LEN * ENTRY_LEN)
            .ok_or(EncodeError::BufferTooSmall { needed: MAX_BATCH })?;
        let digest = digest::write(map, first, entries);
        let next = first + digest.len();
        let msg = Message::Digest { state, digest };
        let n = msg.write_body(body)?;
        let frames = self.frames(round, at, n, out)?;
        Ok((frames, (next < digest::blocks(map.dims())).then_some(next)))
    }
}

/// Which message carries cells.
#[derive(Clone, Copy)]
enum Cells<'s> {
    Update(State),
    Final(State),
    CatchUp(u8),
    Relay(&'s [u8]),
}

fn check_state(state: Option<State>, dims: Dims) -> Result<(), EncodeError> {
    match state {
        Some(s) if s.pos.index() >= dims.len() || s.goal.index() >= dims.len() => {
            Err(EncodeError::Invalid)
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Terrain;
    use crate::map::KnownMap;

    #[test]
    fn a_full_15x15_map_fits_one_body() {
        let d = Dims::new(15, 15).unwrap();
        let mut map: KnownMap<225> = KnownMap::new(d).unwrap();
        let mut dirty = DirtySet::<8>::new();
        for c in d.cells() {
            if !d.is_ring(c) {
                dirty.learn(
                    &mut map,
                    c,
                    if c.index() % 2 == 0 {
                        Terrain::Wall
                    } else {
                        Terrain::Free
                    },
                );
            }
        }
        let c = d.cell(1, 1).unwrap();
        let mut out = [0u8; MAX_BATCH];
        let mut tx = Encoder::new(0, 64).unwrap();
        let st = State { pos: c, goal: c };
        let n = tx
            .encode_update(0, st, &map, &mut dirty, &mut out)
            .unwrap()
            .count();
        assert!(dirty.is_empty());
        assert_eq!(n, 2);
        assert_eq!(tx.next_seq(), 2);
    }

    /// Frames cut in place are the frames of the body cut from a copy, whatever the buffer.
    #[test]
    fn frames_cut_in_place_equal_frames_cut_from_a_copy() {
        use crate::wire::frame::write_frame;
        let d = Dims::new(15, 15).unwrap();
        let mut map: KnownMap<225> = KnownMap::new(d).unwrap();
        let mut all = DirtySet::<8>::new();
        for c in d.cells().filter(|&c| !d.is_ring(c) && c.index() % 3 != 0) {
            all.learn(&mut map, c, Terrain::Free);
        }
        let c = d.cell(2, 3).unwrap();
        let st = State { pos: c, goal: c };
        for mtu in [MIN_MTU, 27, 64, MAX_MTU] {
            let (mut a, mut b) = ([0u8; MAX_BATCH], [0u8; 2 * MAX_BATCH + 7]);
            let (mut da, mut db) = (all.clone(), all.clone());
            let mut ta = Encoder::new(3, mtu).unwrap();
            let mut tb = ta.clone();
            let fa = ta
                .encode_update(9, st, &map, &mut da, &mut a)
                .unwrap()
                .bytes();
            let fb = tb
                .encode_update(9, st, &map, &mut db, &mut b)
                .unwrap()
                .bytes();
            assert_eq!(fa, fb, "mtu {mtu}");
            // The same body, framed by write_frame from a copy.
            let mut body = [0u8; MAX_BODY];
            let mut at = 0;
            for f in (Frames { bytes: fa }) {
                let len = usize::from(f[HEADER_LEN - 1]);
                body[at..at + len].copy_from_slice(&f[HEADER_LEN..HEADER_LEN + len]);
                at += len;
            }
            let piece = mtu - OVERHEAD;
            let count = at.div_ceil(piece);
            let mut want = [0u8; MAX_BATCH];
            let mut w = 0;
            for (k, chunk) in body[..at].chunks(piece).enumerate() {
                let h = Header {
                    sender: 3,
                    round: 9,
                    seq: k as u16,
                    index: k as u8,
                    count: count as u8,
                };
                w += write_frame(&h, chunk, &mut want[w..]).unwrap();
            }
            assert_eq!(fa, &want[..w], "mtu {mtu}");
            assert!(count > 1 || mtu == MAX_MTU, "mtu {mtu}: {count} fragments");
        }
    }

    #[test]
    fn small_buffers_and_bad_mtus_are_errors() {
        assert!(Encoder::new(0, 17).is_none());
        assert!(Encoder::new(0, 256).is_none());
        let d = Dims::new(15, 15).unwrap();
        let map: KnownMap<225> = KnownMap::new(d).unwrap();
        let c = d.cell(1, 1).unwrap();
        let mut tx = Encoder::new(0, 27).unwrap();
        let st = State { pos: c, goal: c };
        let mut out = [0u8; 20];
        assert!(matches!(
            tx.encode_digest(0, st, &map, 0, &mut out),
            Err(EncodeError::BufferTooSmall { .. })
        ));
        assert_eq!(tx.next_seq(), 0);
        let far = Dims::new(20, 20).unwrap().cell(19, 19).unwrap();
        let mut out = [0u8; MAX_BATCH];
        let bad = State { pos: far, goal: c };
        assert!(tx.encode_digest(0, bad, &map, 0, &mut out).is_err());
    }
}
