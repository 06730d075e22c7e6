//! A robot's serial link to the rest of its body (docs/hil.md): the messages between a
//! robot's planner and what surrounds it — its range sensor, its drive and its radio — as one
//! byte stream, for a UART between a planner MCU and the board that owns the sensors, the
//! motors and the radio module (and for `cargo xtask hil`, where that board is the host).
//!
//! Each message is a [`postcard`] body followed by its CRC-16 (the radio frames' own,
//! [`CRC16`]), COBS-encoded and ended by a zero byte: a receiver that
//! starts in the middle of a message, or hears garbage, drops bytes up to the next zero and
//! counts one damaged message ([`Decoder`]). Messages borrow their byte fields (radio frames,
//! maps) from the buffer they were decoded in; nothing is allocated.
//!
//! ```
//! use mazeswarm_core::serial::{Decoder, ToRobot, encode};
//! let mut wire = [0u8; 64];
//! let n = encode(&ToRobot::Sensed(3), &mut wire).unwrap();
//! assert_eq!(wire[n - 1], 0); // the delimiter
//! let mut rx = Decoder::<64>::new();
//! let mut decoded = 0;
//! for &b in &wire[..n] {
//!     // `feed` takes the bytes; `message` decodes the one a delimiter completed.
//!     if let Some(Ok(())) = rx.feed(b) {
//!         assert_eq!(rx.message::<ToRobot>(), Ok(ToRobot::Sensed(3)));
//!         decoded += 1;
//!     }
//! }
//! assert_eq!(decoded, 1);
//! ```

use serde::{Deserialize, Serialize};

use postcard::ser_flavors::Flavor;
use postcard::ser_flavors::crc::CrcModifier;

use crate::grid::Dims;
use crate::map::{Knowledge, KnownMapView};
use crate::robot::RelayPolicy;
use crate::wire::frame::CRC16;

/// The version of this protocol, which a robot announces in [`FromRobot::Ready`]: a host
/// talks only to a firmware of its own version (postcard bodies carry no field names, so a
/// field added to a message changes its bytes). 2: [`Setup`] carries the relay policy and
/// the radio's range, [`Sent`] the relay counters.
pub const PROTOCOL: u8 = 2;

/// The largest message body, bytes: a radio frame of the largest MTU with its envelope, or a
/// 2-bit map of 1,024 cells.
pub const MAX_BODY: usize = 300;

/// The largest encoded message: body, CRC, COBS overhead and the delimiter.
pub const MAX_ENCODED: usize = MAX_BODY + 2 + MAX_BODY / 254 + 2;

/// What a robot's planner is told or answered.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ToRobot<'a> {
    /// Who the robot is and the exploration it takes part in; answered by
    /// [`FromRobot::Ready`] or [`FromRobot::Failed`].
    Setup(Setup<'a>),
    /// Sense from the start and broadcast the first view; answered by looks, frames to send
    /// and [`FromRobot::Acted`].
    Start,
    /// A radio frame heard; answered by [`FromRobot::Heard`].
    Hear(&'a [u8]),
    /// Take in what was heard since the last turn; answered by [`FromRobot::Caught`].
    CatchUp,
    /// Plan, move, sense and broadcast; answered by looks, a drive, frames to send and
    /// [`FromRobot::Acted`].
    Act,
    /// The answer to [`FromRobot::Look`]: free cells along the ray.
    Sensed(u8),
    /// The answer to [`FromRobot::Drive`]: whether the move was made.
    Drove(bool),
    /// Answered by [`FromRobot::Status`].
    Status,
    /// Answered by [`FromRobot::Summary`].
    Summary,
}

/// The exploration a robot takes part in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Setup<'a> {
    /// Rows of the maze.
    pub rows: u16,
    /// Columns of the maze.
    pub cols: u16,
    /// This robot's index in the team.
    pub me: u8,
    /// Every robot's start, as row-major cell indices, two bytes each, little-endian.
    pub starts: &'a [u8],
    /// The method's name (`cu_new`, `nf`, ...).
    pub method: &'a str,
    /// The method's lambda, where it has one.
    pub lambda: f64,
    /// View range.
    pub view_range: u8,
    /// Round limit (0: the core's default).
    pub round_limit: u32,
    /// The radio's largest frame, bytes.
    pub mtu: u16,
    /// Rounds after which an unheard teammate's claims lapse.
    pub expiry: u32,
    /// Zones on.
    pub zones: bool,
    /// What the robot forwards of what it heard (docs/decentralized.md §15); postcard writes
    /// it as its variant's index: 0 off, 1 deltas, 2 all.
    pub relay: RelayPolicy,
    /// The radio's rated range in Manhattan cells, which relays judge who may lack what by
    /// (`None`: infinite, nothing is relayed).
    pub comm_range: Option<u32>,
}

/// What a robot's planner says or asks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum FromRobot<'a> {
    /// At boot (the port is ready: nothing sent before it is heard) and after a setup: set
    /// up, with this capacity.
    Ready {
        /// The protocol version it speaks ([`PROTOCOL`]).
        protocol: u8,
        /// Cells the firmware holds at most.
        cells: u32,
        /// Robots it holds at most.
        agents: u8,
    },
    /// The setup or a request could not be done, and why.
    Failed(&'a str),
    /// Read the range sensor along `dir` (an index into [`Dir::RAYS`](crate::Dir::RAYS)), at
    /// most `range` cells, from cell `from`; answered by [`ToRobot::Sensed`].
    Look {
        /// The robot's cell.
        from: u16,
        /// The ray.
        dir: u8,
        /// The most cells to read.
        range: u8,
    },
    /// Move one cell along `dir` (an index into [`Dir::RAYS`](crate::Dir::RAYS)) from `from`;
    /// answered by [`ToRobot::Drove`].
    Drive {
        /// The robot's cell.
        from: u16,
        /// The direction.
        dir: u8,
    },
    /// A radio frame to broadcast.
    Send(&'a [u8]),
    /// What the robot made of a frame it heard.
    Heard(HeardKind),
    /// Caught up: the round the robot's replica has ended and the goal it now follows.
    Caught {
        /// The last ended round.
        ended_round: u32,
        /// The goal (row-major index).
        goal: u16,
    },
    /// The turn (or the start) is over.
    Acted {
        /// The robot worked this turn (it sent a report and is not done).
        acted: bool,
        /// The robot has stopped for good.
        done: bool,
        /// Its known map after the turn ([`pack_map`]).
        map: &'a [u8],
        /// SysTick ticks the turn took (instructions under `qemu -icount shift=0`).
        ticks: u32,
        /// The link's counters so far.
        sent: Sent,
    },
    /// Whether the robot has something to send and whether it knows every cell, counting
    /// reports heard but not yet taken in.
    Status {
        /// A digest or a catch-up answer is due.
        pending: bool,
        /// Its map, with its inbox, is complete.
        knows_all: bool,
    },
    /// The robot's figures at the end of a run.
    Summary(Summary),
}

/// A robot link's counters of what it sent (`robot::LinkStats`' first four and its relay
/// counters).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sent {
    /// Frames sent.
    pub frames: u32,
    /// Bytes of the frames sent.
    pub bytes: u32,
    /// Cells carried by the frames sent.
    pub cells: u32,
    /// Digests sent.
    pub digests: u32,
    /// Relay messages sent.
    pub relays: u32,
    /// Cells carried by the relays sent (also in `cells`).
    pub cells_relayed: u32,
    /// Teammates' states forwarded in the relays sent.
    pub states_relayed: u32,
}

/// What a robot made of a frame it heard (`robot::Heard` without its payload).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HeardKind {
    /// A teammate's report, kept for the next catch-up.
    Report,
    /// Cells of a catch-up answer, this many new.
    Learned(u16),
    /// A digest or a fragment.
    Nothing,
    /// Dropped: damaged, duplicate, stale, foreign or malformed.
    Dropped,
    /// Dropped: a report for which the inbox had no room.
    InboxFull,
}

/// A robot's figures at the end of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Summary {
    /// Rounds the robot's replica played.
    pub rounds: u32,
    /// Its stop reason ([`StopReason::code`](crate::StopReason::code)), or 255 if it has
    /// not stopped.
    pub stop: u8,
    /// Livelocks its replica broke.
    pub cycles_broken: u32,
    /// Times a teammate's claims lapsed.
    pub lapses: u32,
    /// Moves the world refused.
    pub bumps: u32,
    /// Radio frames sent.
    pub frames_sent: u32,
    /// Bytes of the radio frames sent.
    pub bytes_sent: u32,
    /// Cells carried by the frames sent.
    pub cells_sent: u32,
    /// Digests sent.
    pub digests_sent: u32,
    /// Serial messages dropped as damaged.
    pub serial_dropped: u32,
    /// Deepest stack seen, bytes (0 where not measured).
    pub stack_used: u32,
    /// `size_of` of the robot's planner.
    pub planner_bytes: u32,
    /// `size_of` of its radio link.
    pub link_bytes: u32,
    /// `size_of` of its inbox.
    pub inbox_bytes: u32,
    /// Clock ticks that 4,000,000 instructions take (0: unknown); turns' ticks into
    /// instructions.
    pub calibration: u32,
}

/// Why a message could not be encoded or decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SerialError {
    /// The message does not fit the buffer.
    TooLong,
    /// Not COBS, or shorter than its CRC.
    Framing,
    /// The CRC does not match.
    Crc,
    /// The body is not a message.
    Body,
}

/// Encodes `msg` into `out` (body, CRC-16, COBS, delimiter) and returns its length. The
/// encoding streams through postcard's CRC flavor into a checked COBS flavor of its own: no
/// buffer besides `out`.
pub fn encode<T: Serialize>(msg: &T, out: &mut [u8]) -> Result<usize, SerialError> {
    let cobs = CobsSlice::new(out).ok_or(SerialError::TooLong)?;
    postcard::serialize_with_flavor(msg, CrcModifier::new(cobs, CRC16.digest()))
        .map_err(|_| SerialError::TooLong)
}

/// A postcard flavor that COBS-encodes into a slice as it goes, byte for byte as postcard's
/// `Cobs<Slice>` (the `cobs` crate's encoder), but every write checked: a full slice is
/// [`postcard::Error::SerializeBufferFull`], never a panic.
#[derive(Debug)]
struct CobsSlice<'a> {
    out: &'a mut [u8],
    /// Bytes written.
    len: usize,
    /// Where the current block's code byte goes.
    code_at: usize,
    /// The current block's code: 1 + its bytes so far.
    code: u8,
}

impl<'a> CobsSlice<'a> {
    /// The encoder, with the first block's code byte reserved (`None`: `out` is empty).
    fn new(out: &'a mut [u8]) -> Option<Self> {
        *out.first_mut()? = 0;
        Some(CobsSlice {
            out,
            len: 1,
            code_at: 0,
            code: 1,
        })
    }

    fn put(&mut self, b: u8) -> postcard::Result<()> {
        let slot = self
            .out
            .get_mut(self.len)
            .ok_or(postcard::Error::SerializeBufferFull)?;
        *slot = b;
        self.len += 1;
        Ok(())
    }

    /// Writes the current block's code and starts the next block at the end.
    fn close_block(&mut self) -> postcard::Result<()> {
        let slot = self
            .out
            .get_mut(self.code_at)
            .ok_or(postcard::Error::SerializeBufferFull)?;
        *slot = self.code;
        self.code_at = self.len;
        self.code = 1;
        Ok(())
    }
}

impl Flavor for CobsSlice<'_> {
    type Output = usize;

    fn try_push(&mut self, data: u8) -> postcard::Result<()> {
        if data == 0 {
            self.close_block()?;
            return self.put(0);
        }
        self.code += 1;
        self.put(data)?;
        if self.code == 0xFF {
            self.close_block()?;
            self.put(0)?;
        }
        Ok(())
    }

    fn finalize(mut self) -> postcard::Result<usize> {
        let slot = self
            .out
            .get_mut(self.code_at)
            .ok_or(postcard::Error::SerializeBufferFull)?;
        *slot = self.code;
        self.put(0)?;
        Ok(self.len)
    }
}

/// Decodes the COBS frame at the start of `buf` in place (up to its first zero byte, or all
/// of it), as the `cobs` crate's `decode_in_place` does, every index checked; the decoded
/// length (`None`: not COBS).
fn cobs_decode_in_place(buf: &mut [u8]) -> Option<usize> {
    if buf.is_empty() {
        return None;
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    let (mut src, mut dst) = (0, 0);
    while src < end {
        let code = *buf.get(src)?;
        if src + usize::from(code) > end && code != 1 {
            return None;
        }
        src += 1;
        for _ in 1..code {
            let b = *buf.get(src)?;
            *buf.get_mut(dst)? = b;
            src += 1;
            dst += 1;
        }
        if code != 0xFF && src < end {
            *buf.get_mut(dst)? = 0;
            dst += 1;
        }
    }
    Some(dst)
}

/// Reassembles messages from a byte stream: bytes are pushed one at a time, and each zero
/// byte ends a message. Up to `N` encoded bytes per message; a longer one is dropped whole.
#[derive(Clone, Debug)]
pub struct Decoder<const N: usize> {
    buf: [u8; N],
    len: usize,
    overflow: bool,
    dropped: u32,
    /// Length of the last decoded body (valid until the next push).
    body: usize,
}

impl<const N: usize> Default for Decoder<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Decoder<N> {
    /// An empty decoder.
    pub const fn new() -> Self {
        Decoder {
            buf: [0; N],
            len: 0,
            overflow: false,
            dropped: 0,
            body: 0,
        }
    }

    /// Messages dropped so far: damaged, too long or not messages.
    pub const fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Takes one byte; at a delimiter, the message it ends (or why it was dropped; an empty
    /// message between two delimiters is skipped).
    pub fn push<'a, T: Deserialize<'a>>(&'a mut self, byte: u8) -> Option<Result<T, SerialError>> {
        match self.feed(byte)? {
            Ok(()) => Some(self.message()),
            Err(e) => Some(Err(e)),
        }
    }

    /// Takes one byte; at a delimiter, `Ok` if a whole, undamaged body is ready for
    /// [`message`](Self::message) (until the next byte), or why it was dropped.
    pub fn feed(&mut self, byte: u8) -> Option<Result<(), SerialError>> {
        if byte != 0 {
            match self.buf.get_mut(self.len) {
                Some(b) => {
                    *b = byte;
                    self.len += 1;
                }
                None => self.overflow = true,
            }
            return None;
        }
        let (len, overflow) = (self.len, self.overflow);
        self.len = 0;
        self.overflow = false;
        self.body = 0;
        if len == 0 && !overflow {
            return None;
        }
        let r = if overflow {
            Err(SerialError::TooLong)
        } else {
            self.unpack(len)
        };
        Some(match r {
            Ok(body) => {
                self.body = body;
                Ok(())
            }
            Err(e) => {
                self.dropped = self.dropped.saturating_add(1);
                Err(e)
            }
        })
    }

    /// The message whose body [`feed`](Self::feed) last completed; a body that is not a `T`
    /// is counted as dropped.
    pub fn message<'a, T: Deserialize<'a>>(&'a mut self) -> Result<T, SerialError> {
        let bytes = self.buf.get(..self.body).unwrap_or(&[]);
        match postcard::from_bytes(bytes) {
            Ok(msg) => Ok(msg),
            Err(_) => {
                self.dropped = self.dropped.saturating_add(1);
                Err(SerialError::Body)
            }
        }
    }

    /// COBS-decodes the `len` bytes in place and checks the CRC; the body's length.
    fn unpack(&mut self, len: usize) -> Result<usize, SerialError> {
        let frame = self.buf.get_mut(..len).ok_or(SerialError::Framing)?;
        let n = cobs_decode_in_place(frame).ok_or(SerialError::Framing)?;
        let body = n.checked_sub(2).ok_or(SerialError::Framing)?;
        let (data, crc) = frame.split_at_checked(body).ok_or(SerialError::Framing)?;
        let got = crc
            .first_chunk::<2>()
            .map(|&c| u16::from_le_bytes(c))
            .ok_or(SerialError::Framing)?;
        if CRC16.checksum(data) != got {
            return Err(SerialError::Crc);
        }
        Ok(body)
    }
}

/// Bytes of a map of `cells` cells at 2 bits per cell.
pub const fn packed_len(cells: usize) -> usize {
    cells.div_ceil(4)
}

/// Writes `map` at 2 bits per cell (0 unknown, 1 free, 2 wall; cell `i` in bits `2 (i % 4)`
/// of byte `i / 4`) into `out`; returns the bytes written (`None`: `out` is too short).
pub fn pack_map(map: &KnownMapView, out: &mut [u8]) -> Option<usize> {
    let dims = map.dims();
    let n = packed_len(dims.len());
    let out = out.get_mut(..n)?;
    out.fill(0);
    for c in dims.cells() {
        let v = match map.knowledge(c) {
            Knowledge::Unknown => 0u8,
            Knowledge::Free => 1,
            Knowledge::Wall => 2,
        };
        if let Some(b) = out.get_mut(c.index() / 4) {
            *b |= v << (2 * (c.index() % 4));
        }
    }
    Some(n)
}

/// The knowledge of cell `index` in a map written by [`pack_map`] for `dims` (`None`: out of
/// the map or a value that is not knowledge).
pub fn unpack_cell(packed: &[u8], dims: Dims, index: usize) -> Option<Knowledge> {
    if index >= dims.len() {
        return None;
    }
    let b = packed.get(index / 4)?;
    match (b >> (2 * (index % 4))) & 3 {
        0 => Some(Knowledge::Unknown),
        1 => Some(Knowledge::Free),
        2 => Some(Knowledge::Wall),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Terrain;
    use crate::map::KnownMap;

    /// Encodes `msg`, feeds the bytes one by one and checks that exactly `msg` comes out.
    fn roundtrip(msg: &FromRobot<'_>) {
        let mut wire = [0u8; MAX_ENCODED];
        let n = encode(msg, &mut wire).unwrap();
        assert!(
            wire[..n - 1].iter().all(|&b| b != 0),
            "COBS leaves no zero inside"
        );
        let mut rx = Decoder::<MAX_ENCODED>::new();
        let mut decoded = 0;
        for &b in &wire[..n] {
            if let Some(r) = rx.push::<FromRobot>(b) {
                assert_eq!(&r.unwrap(), msg);
                decoded += 1;
            }
        }
        assert_eq!(decoded, 1);
    }

    #[test]
    fn messages_survive_the_stream() {
        let m = FromRobot::Look {
            from: 300,
            dir: 7,
            range: 2,
        };
        roundtrip(&m);
        let frame: [u8; 256] = core::array::from_fn(|i| i as u8);
        roundtrip(&FromRobot::Send(&frame[..255]));
        let s = FromRobot::Summary(Summary {
            rounds: 77,
            stack_used: 1234,
            ..Summary::default()
        });
        roundtrip(&s);
    }

    /// Protocol 2's setup carries the relay policy as its variant's index (0 off, 1 deltas,
    /// 2 all, as docs/hil.md says) and the range, and survives the stream.
    #[test]
    fn the_setup_carries_the_relay_policy_and_range() {
        let starts = [8u8, 0, 12, 0];
        let setup = |relay, comm_range| Setup {
            rows: 7,
            cols: 7,
            me: 1,
            starts: &starts,
            method: "nf",
            lambda: 0.2,
            view_range: 2,
            round_limit: 0,
            mtu: 64,
            expiry: 10,
            zones: false,
            relay,
            comm_range,
        };
        for (k, relay) in [RelayPolicy::Off, RelayPolicy::Deltas, RelayPolicy::All]
            .into_iter()
            .enumerate()
        {
            for range in [None, Some(3), Some(70_000)] {
                let msg = ToRobot::Setup(setup(relay, range));
                let mut wire = [0u8; MAX_ENCODED];
                let n = encode(&msg, &mut wire).unwrap();
                let mut rx = Decoder::<MAX_ENCODED>::new();
                let got = wire[..n].iter().find_map(|&b| rx.feed(b)).unwrap();
                assert_eq!(got, Ok(()));
                assert_eq!(rx.message::<ToRobot>(), Ok(msg.clone()));
                // The body ends with the policy's index and the range.
                let body = postcard::to_slice(&msg, &mut [0u8; 64]).unwrap().to_vec();
                let tail = match range {
                    None => 1,
                    Some(3) => 2,
                    Some(_) => 4,
                };
                assert_eq!(body[body.len() - tail - 1], k as u8, "{relay:?} {range:?}");
            }
        }
    }

    #[test]
    fn garbage_and_damage_are_dropped_and_counted() {
        let mut wire = [0u8; 64];
        let n = encode(&ToRobot::Drove(true), &mut wire).unwrap();
        let mut rx = Decoder::<64>::new();
        // Garbage, then a flipped bit, then the message intact.
        let mut bad = wire;
        bad[1] ^= 0x10;
        let garbage = [7, 7, 0, 255, 0];
        let stream = garbage.iter().chain(&bad[..n]).chain(&wire[..n]);
        let mut good = 0;
        let mut errors = 0;
        for &b in stream {
            match rx.push::<ToRobot>(b) {
                Some(Ok(ToRobot::Drove(true))) => good += 1,
                Some(Ok(other)) => panic!("decoded {other:?}"),
                Some(Err(_)) => errors += 1,
                None => {}
            }
        }
        assert_eq!(good, 1);
        assert_eq!(errors, 3);
        assert_eq!(rx.dropped(), 3);
    }

    #[test]
    fn an_overlong_message_is_dropped_whole() {
        let mut rx = Decoder::<8>::new();
        let mut results = heapless::Vec::<_, 4>::new();
        for b in [1u8; 20].into_iter().chain([0]) {
            if let Some(r) = rx.push::<ToRobot>(b) {
                results.push(r.err()).unwrap();
            }
        }
        assert_eq!(results, [Some(SerialError::TooLong)]);
    }

    /// The checked COBS encoder and decoder give the bytes of postcard's `Cobs<Slice>` flavor
    /// and of the `cobs` crate's decoder, on bodies with zeros, runs of 254 and 255 non-zero
    /// bytes and more, and refuse a buffer one byte short.
    #[test]
    fn checked_cobs_equals_the_crates() {
        use postcard::ser_flavors::{Cobs, Slice};
        let mut seed = 0x2545_f491_u32;
        let mut byte = |zeros: u32| {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            if seed % 100 < zeros {
                0
            } else {
                (seed >> 8) as u8 | 1
            }
        };
        for (len, zeros) in [
            (0, 0),
            (1, 0),
            (1, 100),
            (252, 0),
            (253, 0),
            (254, 0),
            (255, 0),
            (290, 0),
            (290, 10),
            (290, 50),
            (200, 100),
        ] {
            let body: heapless::Vec<u8, 300> = (0..len).map(|_| byte(zeros)).collect();
            let msg = FromRobot::Send(&body);
            let (mut ours, mut theirs) = ([0u8; MAX_ENCODED], [0u8; MAX_ENCODED]);
            let n = encode(&msg, &mut ours).unwrap();
            let cobs = Cobs::try_new(Slice::new(&mut theirs)).unwrap();
            let want =
                postcard::serialize_with_flavor(&msg, CrcModifier::new(cobs, CRC16.digest()))
                    .map(|s: &mut [u8]| s.len())
                    .unwrap();
            assert_eq!(
                ours[..n],
                theirs[..want],
                "body of {len} bytes, {zeros}% zeros"
            );
            assert_eq!(encode(&msg, &mut ours[..n - 1]), Err(SerialError::TooLong));
            let (mut a, mut b) = (ours, ours);
            let got = cobs_decode_in_place(&mut a[..n - 1]);
            let want = cobs::decode_in_place(&mut b[..n - 1]).ok();
            assert_eq!((got, a), (want, b));
        }
        // Frames that are not COBS: both refuse them alike.
        for bad in [&[5u8, 1, 2][..], &[], &[0], &[3, 1, 0, 1], &[0xFF, 1]] {
            let (mut a, mut b) = ([0u8; 8], [0u8; 8]);
            a[..bad.len()].copy_from_slice(bad);
            b[..bad.len()].copy_from_slice(bad);
            assert_eq!(
                cobs_decode_in_place(&mut a[..bad.len()]),
                cobs::decode_in_place(&mut b[..bad.len()]).ok(),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn maps_pack_at_two_bits() {
        let dims = Dims::new(5, 7).unwrap();
        let mut map = KnownMap::<35>::new(dims).unwrap();
        let a = dims.cell(1, 1).unwrap();
        let b = dims.cell(2, 3).unwrap();
        map.learn(a, Terrain::Free);
        map.learn(b, Terrain::Wall);
        let mut out = [0u8; 16];
        let n = pack_map(&map, &mut out).unwrap();
        assert_eq!(n, packed_len(35));
        for c in dims.cells() {
            assert_eq!(
                unpack_cell(&out[..n], dims, c.index()),
                Some(map.knowledge(c))
            );
        }
        assert_eq!(unpack_cell(&out[..n], dims, 35), None);
        assert!(pack_map(&map, &mut out[..3]).is_none());
    }
}
