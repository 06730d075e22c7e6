//! The receive side: per-sender duplicate and staleness detection over a 16-frame window,
//! reassembly of fragmented messages in a few shared slots, and a count of every drop.
//!
//! Memory: 6 bytes per teammate plus one [`MAX_BODY`]-byte buffer per slot (about 140 bytes),
//! all inside the [`Receiver`] the caller owns (docs/wire-format.md §5).

use crate::grid::Dims;

use super::frame::read_frame;
use super::{DecodeError, MAX_BODY, Message};

/// Frames of one sender remembered for duplicate detection: a frame at most 15 behind the
/// newest is checked against the window; an older one is stale.
pub const WINDOW: u16 = 16;

/// What the receiver did with frames, by outcome.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Complete messages delivered.
    pub delivered: u16,
    /// Fragments stored while waiting for the rest.
    pub fragments: u16,
    /// Frames whose CRC did not match.
    pub bad_crc: u16,
    /// Frames shorter than their header says (or than a header).
    pub truncated: u16,
    /// Frames of another version.
    pub unknown_version: u16,
    /// Frames from a robot outside the team, or from this robot itself.
    pub foreign_sender: u16,
    /// Frames or bodies that do not parse.
    pub malformed: u16,
    /// Bodies that name cells outside the map.
    pub out_of_range: u16,
    /// Frames already received.
    pub duplicate: u16,
    /// Frames older than the window.
    pub stale: u16,
    /// Incomplete messages dropped to make room for another (their fragments are lost).
    pub evicted: u16,
    /// Senders that restarted their counters (a newer round with an old sequence number).
    pub restarts: u16,
}

impl Stats {
    fn count(&mut self, e: DecodeError) {
        let c = match e {
            DecodeError::BadCrc => &mut self.bad_crc,
            DecodeError::Truncated => &mut self.truncated,
            DecodeError::UnknownVersion(_) => &mut self.unknown_version,
            DecodeError::ForeignSender(_) => &mut self.foreign_sender,
            DecodeError::Malformed => &mut self.malformed,
            DecodeError::OutOfRange => &mut self.out_of_range,
            DecodeError::Duplicate => &mut self.duplicate,
            DecodeError::Stale => &mut self.stale,
        };
        *c = c.saturating_add(1);
    }

    /// Frames dropped, for any reason.
    pub fn dropped(&self) -> u32 {
        [
            self.bad_crc,
            self.truncated,
            self.unknown_version,
            self.foreign_sender,
            self.malformed,
            self.out_of_range,
            self.duplicate,
            self.stale,
        ]
        .iter()
        .map(|&n| u32::from(n))
        .sum()
    }
}

/// The sequence window of one teammate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Peer {
    newest: u16,
    /// Bit `k`: frame `newest - k` was received. 0: nothing received yet.
    seen: u16,
    round: u16,
}

/// A message being reassembled.
#[derive(Clone, Debug)]
struct Slot {
    /// Fragments of the message; 0 when the slot is free.
    count: u8,
    sender: u8,
    /// Sequence number of fragment 0.
    first: u16,
    /// Bit `i`: fragment `i` is here.
    have: u16,
    /// Payload length of every fragment but the last; 0 until one has arrived.
    piece: u8,
    /// Payload length of the last fragment, kept at the end of `buf` until all are here.
    last: u8,
    /// When the slot was last used (the receiver's frame counter), for eviction.
    used: u16,
    buf: [u8; MAX_BODY],
}

impl Slot {
    const FREE: Slot = Slot {
        count: 0,
        sender: 0,
        first: 0,
        have: 0,
        piece: 0,
        last: 0,
        used: 0,
        buf: [0; MAX_BODY],
    };
}

/// The receive state of one robot for a team of up to `PEERS` robots (indices
/// `0..PEERS`), with `SLOTS` messages in reassembly at once.
///
/// ```
/// use mazeswarm_core::wire::{Encoder, Message, Receiver, State, Delta, MAX_BATCH};
/// let dims = mazeswarm_core::Dims::new(15, 15).unwrap();
/// let here = dims.cell(1, 1).unwrap();
/// let mut tx = Encoder::new(0, 27).unwrap();
/// let mut rx = Receiver::<10, 2>::new(1, 10, dims).unwrap();
/// let msg = Message::Update { state: State { pos: here, goal: here }, delta: Delta::EMPTY };
/// let mut out = [0u8; MAX_BATCH];
/// let frames = tx.encode(7, &msg, &mut out)?;
/// for f in frames {
///     assert_eq!(rx.receive(f), Ok(Some(msg)));
/// }
/// # Ok::<(), mazeswarm_core::wire::EncodeError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Receiver<const PEERS: usize, const SLOTS: usize> {
    me: u8,
    team: u8,
    dims: Dims,
    clock: u16,
    peers: [Peer; PEERS],
    slots: [Slot; SLOTS],
    stats: Stats,
}

impl<const PEERS: usize, const SLOTS: usize> Receiver<PEERS, SLOTS> {
    const CAPACITY_OK: () = assert!(
        PEERS > 0 && PEERS <= 256 && SLOTS > 0,
        "PEERS must be 1..=256 and SLOTS at least 1"
    );

    /// The receiver of robot `me` in a team of `team` robots on a map of `dims`; `None` if
    /// `team` is 0 or more than `PEERS`, or `me` is not below `team`.
    pub fn new(me: u8, team: usize, dims: Dims) -> Option<Self> {
        let () = Self::CAPACITY_OK;
        if team == 0 || team > PEERS || usize::from(me) >= team {
            return None;
        }
        Some(Receiver {
            me,
            team: u8::try_from(team - 1).ok()?,
            dims,
            clock: 0,
            peers: [Peer::default(); PEERS],
            slots: [const { Slot::FREE }; SLOTS],
            stats: Stats::default(),
        })
    }

    /// What happened so far.
    pub const fn stats(&self) -> &Stats {
        &self.stats
    }

    /// Forgets `sender`'s window and its messages in reassembly (e.g. after it rebooted).
    pub fn forget(&mut self, sender: u8) {
        if let Some(p) = self.peers.get_mut(usize::from(sender)) {
            *p = Peer::default();
        }
        for s in &mut self.slots {
            if s.count != 0 && s.sender == sender {
                s.count = 0;
            }
        }
    }

    /// Takes one received frame. Returns the message it completes, `None` if it is a
    /// fragment of a message still incomplete, or why it was dropped (and counts that).
    pub fn receive<'a>(&'a mut self, frame: &'a [u8]) -> Result<Option<Message<'a>>, DecodeError> {
        self.clock = self.clock.wrapping_add(1);
        match self.take(frame) {
            Ok(Some(Body::Frame(body))) => self.deliver(body),
            Ok(Some(Body::Slot(i, len))) => {
                let dims = self.dims;
                let (stats, slots) = (&mut self.stats, &self.slots);
                let body = slots.get(i).and_then(|s| s.buf.get(..len)).unwrap_or(&[]);
                match Message::parse(body, dims) {
                    Ok(m) => {
                        stats.delivered = stats.delivered.saturating_add(1);
                        Ok(Some(m))
                    }
                    Err(e) => {
                        stats.count(e);
                        Err(e)
                    }
                }
            }
            Ok(None) => {
                self.stats.fragments = self.stats.fragments.saturating_add(1);
                Ok(None)
            }
            Err(e) => {
                self.stats.count(e);
                Err(e)
            }
        }
    }

    fn deliver<'a>(&mut self, body: &'a [u8]) -> Result<Option<Message<'a>>, DecodeError> {
        match Message::parse(body, self.dims) {
            Ok(m) => {
                self.stats.delivered = self.stats.delivered.saturating_add(1);
                Ok(Some(m))
            }
            Err(e) => {
                self.stats.count(e);
                Err(e)
            }
        }
    }

    fn take<'f>(&mut self, bytes: &'f [u8]) -> Result<Option<Body<'f>>, DecodeError> {
        let f = read_frame(bytes)?;
        let h = f.header;
        if h.sender > self.team || h.sender == self.me {
            return Err(DecodeError::ForeignSender(h.sender));
        }
        self.window(h.sender, h.seq, h.round)?;
        if h.count == 1 {
            return Ok(Some(Body::Frame(f.payload)));
        }
        self.fragment(h.sender, h.seq, h.index, h.count, f.payload)
    }

    /// Duplicate and staleness check; records the frame as seen.
    fn window(&mut self, sender: u8, seq: u16, round: u16) -> Result<(), DecodeError> {
        let Some(p) = self.peers.get_mut(usize::from(sender)) else {
            return Err(DecodeError::ForeignSender(sender));
        };
        if p.seen == 0 {
            *p = Peer {
                newest: seq,
                seen: 1,
                round,
            };
            return Ok(());
        }
        let ahead = seq.wrapping_sub(p.newest) as i16;
        if ahead > 0 {
            p.seen = p.seen.checked_shl(ahead as u32).unwrap_or(0) | 1;
            p.newest = seq;
            if (round.wrapping_sub(p.round) as i16) > 0 {
                p.round = round;
            }
            return Ok(());
        }
        // Not ahead, yet from a newer round than any frame seen from this sender: it
        // restarted its counter (a duplicate or a late frame is never from a newer round).
        if (round.wrapping_sub(p.round) as i16) > 0 {
            *p = Peer {
                newest: seq,
                seen: 1,
                round,
            };
            self.stats.restarts = self.stats.restarts.saturating_add(1);
            for s in &mut self.slots {
                if s.count != 0 && s.sender == sender {
                    s.count = 0;
                }
            }
            return Ok(());
        }
        let behind = u32::from(ahead.unsigned_abs());
        if behind < u32::from(WINDOW) {
            let bit = 1u16 << behind;
            if p.seen & bit != 0 {
                return Err(DecodeError::Duplicate);
            }
            p.seen |= bit;
            return Ok(());
        }
        Err(DecodeError::Stale)
    }

    fn fragment<'f>(
        &mut self,
        sender: u8,
        seq: u16,
        index: u8,
        count: u8,
        payload: &[u8],
    ) -> Result<Option<Body<'f>>, DecodeError> {
        let first = seq.wrapping_sub(u16::from(index));
        let clock = self.clock;
        let i = match self
            .slots
            .iter()
            .position(|s| s.count == count && s.sender == sender && s.first == first)
        {
            Some(i) => i,
            None => {
                let i = match self.slots.iter().position(|s| s.count == 0) {
                    Some(i) => i,
                    None => {
                        self.stats.evicted = self.stats.evicted.saturating_add(1);
                        self.slots
                            .iter()
                            .enumerate()
                            .max_by_key(|(_, s)| clock.wrapping_sub(s.used))
                            .map_or(0, |(i, _)| i)
                    }
                };
                if let Some(s) = self.slots.get_mut(i) {
                    s.count = count;
                    s.sender = sender;
                    s.first = first;
                    s.have = 0;
                    s.piece = 0;
                    s.last = 0;
                }
                i
            }
        };
        let Some(s) = self.slots.get_mut(i) else {
            return Err(DecodeError::Malformed);
        };
        s.used = clock;
        match store(s, index, payload) {
            Ok(Some(len)) => {
                s.count = 0;
                Ok(Some(Body::Slot(i, len)))
            }
            Ok(None) => Ok(None),
            Err(e) => {
                s.count = 0;
                Err(e)
            }
        }
    }
}

enum Body<'f> {
    Frame(&'f [u8]),
    Slot(usize, usize),
}

/// Stores one fragment; returns the body's length once every fragment is there.
fn store(s: &mut Slot, index: u8, payload: &[u8]) -> Result<Option<usize>, DecodeError> {
    let n = payload.len();
    let rest = usize::from(s.count) - 1;
    let len = u8::try_from(n).map_err(|_| DecodeError::Malformed)?;
    if index == s.count - 1 {
        s.last = len;
    } else if s.piece == 0 {
        s.piece = len;
    } else if s.piece != len {
        return Err(DecodeError::Malformed);
    }
    // The body must fit: `rest` full pieces and the last, each at least one byte.
    let piece = usize::from(s.piece.max(1));
    let last = usize::from(s.last.max(1));
    if rest * piece + last > MAX_BODY {
        return Err(DecodeError::Malformed);
    }
    let at = if index == s.count - 1 {
        MAX_BODY - n
    } else {
        usize::from(index) * piece
    };
    let Some(dst) = s.buf.get_mut(at..at + n) else {
        return Err(DecodeError::Malformed);
    };
    dst.copy_from_slice(payload);
    s.have |= 1 << index;
    let all = (1u32 << s.count) - 1;
    if u32::from(s.have) != all {
        return Ok(None);
    }
    let body = rest * usize::from(s.piece) + usize::from(s.last);
    let last = usize::from(s.last);
    if !crate::util::move_within(&mut s.buf, MAX_BODY - last..MAX_BODY, body - last) {
        return Err(DecodeError::Malformed);
    }
    Ok(Some(body))
}

#[cfg(test)]
mod tests {
    use super::super::{Encoder, MAX_BATCH, State};
    use super::*;
    use crate::grid::Terrain;
    use crate::map::KnownMap;
    use crate::wire::DirtySet;

    fn full_map() -> KnownMap<225> {
        let d = Dims::new(15, 15).unwrap();
        let mut m = KnownMap::new(d).unwrap();
        for c in d.cells() {
            m.learn(
                c,
                if c.index() % 3 == 0 {
                    Terrain::Wall
                } else {
                    Terrain::Free
                },
            );
        }
        m
    }

    fn frames<'o>(tx: &mut Encoder, out: &'o mut [u8; MAX_BATCH]) -> heapless::Vec<&'o [u8], 16> {
        let map = full_map();
        let d = map.dims();
        let mut dirty = DirtySet::<8>::new();
        for c in d.cells() {
            if !d.is_ring(c) {
                dirty.mark(c);
            }
        }
        let c = d.cell(1, 1).unwrap();
        let st = State { pos: c, goal: c };
        tx.encode_update(3, st, &map, &mut dirty, out)
            .unwrap()
            .collect()
    }

    #[test]
    fn reordered_and_duplicated_fragments() {
        let d = Dims::new(15, 15).unwrap();
        let mut tx = Encoder::new(2, 27).unwrap();
        let mut out = [0u8; MAX_BATCH];
        let fs = frames(&mut tx, &mut out);
        assert!(fs.len() > 2);
        let mut rx = Receiver::<10, 1>::new(0, 10, d).unwrap();
        let mut got = 0;
        for f in fs.iter().rev() {
            assert_eq!(rx.receive(f).map(|m| m.is_some()).ok(), Some(f == &fs[0]));
            if f == &fs[0] {
                got += 1;
            }
            assert_eq!(rx.receive(f), Err(DecodeError::Duplicate));
        }
        assert_eq!(got, 1);
        assert_eq!(rx.stats().delivered, 1);
        assert_eq!(rx.stats().duplicate as usize, fs.len());
    }

    #[test]
    fn foreign_stale_and_restart() {
        let d = Dims::new(15, 15).unwrap();
        let mut rx = Receiver::<4, 1>::new(0, 3, d).unwrap();
        let c = d.cell(1, 1).unwrap();
        let m = Message::Update {
            state: State { pos: c, goal: c },
            delta: super::super::Delta::EMPTY,
        };
        let mut out = [0u8; MAX_BATCH];
        let mut me = Encoder::new(0, 64).unwrap();
        let f = me.encode(1, &m, &mut out).unwrap().next().unwrap();
        assert_eq!(rx.receive(f), Err(DecodeError::ForeignSender(0)));
        let mut out = [0u8; MAX_BATCH];
        let mut far = Encoder::new(3, 64).unwrap();
        let f = far.encode(1, &m, &mut out).unwrap().next().unwrap();
        assert_eq!(rx.receive(f), Err(DecodeError::ForeignSender(3)));

        let mut tx = Encoder::new(1, 64).unwrap();
        let mut old = [0u8; MAX_BATCH];
        let n = tx.encode(5, &m, &mut old).unwrap().next().unwrap().len();
        for _ in 0..20 {
            let mut out = [0u8; MAX_BATCH];
            let f = tx.encode(6, &m, &mut out).unwrap().next().unwrap();
            assert!(rx.receive(f).is_ok());
        }
        // A frame 20 behind, from an earlier round: stale.
        assert_eq!(rx.receive(&old[..n]), Err(DecodeError::Stale));
        // The sender restarts (sequence 0 again) in a later round, and again two frames
        // later: sequence 0 is then within the window, but the round is newer.
        let mut again = Encoder::new(1, 64).unwrap();
        let mut out = [0u8; MAX_BATCH];
        let f = again.encode(9, &m, &mut out).unwrap().next().unwrap();
        assert_eq!(rx.receive(f), Ok(Some(m)));
        assert_eq!(rx.stats().restarts, 1);
        let mut out = [0u8; MAX_BATCH];
        let f = again.encode(9, &m, &mut out).unwrap().next().unwrap();
        assert_eq!(rx.receive(f), Ok(Some(m)));
        let mut again = Encoder::new(1, 64).unwrap();
        let mut out = [0u8; MAX_BATCH];
        let f = again.encode(10, &m, &mut out).unwrap().next().unwrap();
        assert_eq!(rx.receive(f), Ok(Some(m)));
        assert_eq!(rx.stats().restarts, 2);
        // A copy of that frame is a duplicate, not a third restart.
        assert_eq!(rx.receive(f), Err(DecodeError::Duplicate));
    }
}
