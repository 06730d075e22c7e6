//! Map knowledge on the wire: a set of cells with their known values, packed 2 bits per cell
//! over a window or run-length encoded, whichever is smaller; the robot's "dirty since the
//! last frame" bitset; and merging a received delta into a [`KnownMap`](crate::map::KnownMap).
//!
//! Two encodings (docs/wire-format.md §4):
//!
//! - **Packed**: the cells `start .. start + len` in row-major order, 2 bits each, four to a
//!   byte, least significant bits first: `0` no news, `1` free, `2` wall (`3` is malformed).
//! - **Runs**: from `start`, a list of LEB128 tokens `skip << 3 | (run - 1) << 1 | wall`:
//!   skip `skip` cells (no news), then `run` (1..=4) cells of the same value.
//!
//! A receiver only fills cells it does not know ([`apply`]). Knowledge is never overwritten:
//! on a conflict (the delta says free, the map says wall, or the other way round) the map
//! keeps its own value and the conflict is counted.

use crate::grid::{Cell, Dims, Terrain};
use crate::map::{Knowledge, KnownMapView};

use super::DecodeError;

const FREE: u8 = 1;
const WALL: u8 = 2;
/// Longest run of one token.
const MAX_RUN: usize = 4;

/// Number of `u32` words of a [`DirtySet`] for a map of `cells` cells.
pub const fn dirty_words(cells: usize) -> usize {
    cells.div_ceil(32)
}

/// A fixed-capacity set of cells, one bit each: the cells a robot has learned and not yet
/// sent. `WORDS` is [`dirty_words`] of the map's capacity (8 words, 32 bytes, for 15x15).
///
/// ```
/// use mazeswarm_core::wire::{DirtySet, dirty_words};
/// let mut d = DirtySet::<{ dirty_words(225) }>::new();
/// let c = mazeswarm_core::Dims::new(15, 15).unwrap().cell(3, 4).unwrap();
/// assert!(d.mark(c));
/// assert_eq!(d.len(), 1);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DirtySet<const WORDS: usize> {
    bits: [u32; WORDS],
}

impl<const WORDS: usize> Default for DirtySet<WORDS> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const WORDS: usize> DirtySet<WORDS> {
    /// An empty set.
    pub const fn new() -> Self {
        DirtySet { bits: [0; WORDS] }
    }

    /// Number of cells the set can hold.
    pub const fn capacity(&self) -> usize {
        WORDS * 32
    }

    /// Adds `c`; false if it is beyond the capacity.
    pub fn mark(&mut self, c: Cell) -> bool {
        self.mark_index(c.index())
    }

    fn mark_index(&mut self, i: usize) -> bool {
        match self.bits.get_mut(i / 32) {
            Some(w) => {
                *w |= 1 << (i % 32);
                true
            }
            None => false,
        }
    }

    /// Removes `c`.
    pub fn unmark(&mut self, c: Cell) {
        self.unmark_index(c.index());
    }

    fn unmark_index(&mut self, i: usize) {
        if let Some(w) = self.bits.get_mut(i / 32) {
            *w &= !(1 << (i % 32));
        }
    }

    /// True if `c` is in the set.
    pub fn contains(&self, c: Cell) -> bool {
        self.contains_index(c.index())
    }

    fn contains_index(&self, i: usize) -> bool {
        self.bits
            .get(i / 32)
            .is_some_and(|w| w & (1 << (i % 32)) != 0)
    }

    /// Number of cells in the set.
    pub fn len(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// True if the set is empty.
    pub fn is_empty(&self) -> bool {
        self.bits.iter().all(|&w| w == 0)
    }

    /// Empties the set.
    pub fn clear(&mut self) {
        self.bits = [0; WORDS];
    }

    /// Removes every cell with an index below `end`.
    pub fn clear_below(&mut self, end: usize) {
        for (k, w) in self.bits.iter_mut().enumerate() {
            let lo = k * 32;
            if lo + 32 <= end {
                *w = 0;
            } else if lo < end {
                *w &= !((1u32 << (end - lo)) - 1);
            }
        }
    }

    /// The cell indices in the set, in increasing order.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.bits.iter().enumerate().flat_map(|(k, &w)| {
            let mut w = w;
            core::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros() as usize;
                w &= w - 1;
                Some(k * 32 + b)
            })
        })
    }

    /// Records `t` on `c` in `map` and, if the cell was unknown, marks it. Returns whether
    /// it was new.
    pub fn learn(&mut self, map: &mut KnownMapView, c: Cell, t: Terrain) -> bool {
        let new = map.learn(c, t);
        if new {
            self.mark(c);
        }
        new
    }

    /// Marks every cell known in `after` but unknown in `before` (two snapshots of one
    /// robot's map, e.g. around a planner step); returns how many were marked.
    pub fn mark_changes(&mut self, before: &KnownMapView, after: &KnownMapView) -> usize {
        let mut n = 0;
        for c in after.dims().cells() {
            if before.is_unknown(c) && !after.is_unknown(c) && self.mark(c) {
                n += 1;
            }
        }
        n
    }
}

/// How a delta's cells are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Packing {
    /// 2 bits per cell over a window.
    Packed,
    /// Run-length tokens.
    Runs,
}

/// A validated set of cells with their known values, borrowed from a frame or a buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Delta<'a> {
    pub(crate) packing: Packing,
    pub(crate) start: u16,
    /// Packed: number of cells of the window. Runs: unused (0).
    pub(crate) len: u16,
    pub(crate) bytes: &'a [u8],
}

impl<'a> Delta<'a> {
    /// The empty delta.
    pub const EMPTY: Delta<'static> = Delta {
        packing: Packing::Runs,
        start: 0,
        len: 0,
        bytes: &[],
    };

    /// Checks a packed window of `len` cells from `start` against `dims`.
    pub fn packed(start: u16, len: u16, bits: &'a [u8], dims: Dims) -> Result<Self, DecodeError> {
        let n = usize::from(len);
        if bits.len() != n.div_ceil(4) {
            return Err(DecodeError::Malformed);
        }
        if usize::from(start) + n > dims.len() {
            return Err(DecodeError::OutOfRange);
        }
        for i in 0..n {
            if symbol(bits, i) == 3 {
                return Err(DecodeError::Malformed);
            }
        }
        // Padding bits of the last byte must be zero: one encoding per delta.
        if n % 4 != 0 && bits.last().is_some_and(|&b| b >> (2 * (n % 4)) != 0) {
            return Err(DecodeError::Malformed);
        }
        Ok(Delta {
            packing: Packing::Packed,
            start,
            len,
            bytes: bits,
        })
    }

    /// Checks run tokens from `start` against `dims`.
    pub fn runs(start: u16, tokens: &'a [u8], dims: Dims) -> Result<Self, DecodeError> {
        let mut pos = usize::from(start);
        let mut rest = tokens;
        if pos > dims.len() {
            return Err(DecodeError::OutOfRange);
        }
        while !rest.is_empty() {
            let (t, r) = read_token(rest)?;
            rest = r;
            pos = pos + t.skip + t.run;
            if pos > dims.len() {
                return Err(DecodeError::OutOfRange);
            }
        }
        Ok(Delta {
            packing: Packing::Runs,
            start,
            len: 0,
            bytes: tokens,
        })
    }

    /// The encoding used.
    pub const fn packing(&self) -> Packing {
        self.packing
    }

    /// The encoded bytes (without the start and length fields).
    pub const fn encoded(&self) -> &'a [u8] {
        self.bytes
    }

    /// The cells and their values, in increasing order.
    pub fn cells(&self) -> DeltaCells<'a> {
        DeltaCells {
            packing: self.packing,
            pos: usize::from(self.start),
            end: usize::from(self.start) + usize::from(self.len),
            i: 0,
            bytes: self.bytes,
            run_left: 0,
            run_wall: false,
        }
    }

    /// Number of cells.
    pub fn count(&self) -> usize {
        self.cells().count()
    }

    /// True if the delta has no cells.
    pub fn is_empty(&self) -> bool {
        self.cells().next().is_none()
    }
}

/// Iterator over a [`Delta`]'s cells.
#[derive(Clone, Debug)]
pub struct DeltaCells<'a> {
    packing: Packing,
    /// Packed: next cell index. Runs: next cell index.
    pos: usize,
    end: usize,
    /// Packed: next symbol in `bytes`.
    i: usize,
    bytes: &'a [u8],
    run_left: usize,
    run_wall: bool,
}

impl Iterator for DeltaCells<'_> {
    type Item = (Cell, Terrain);

    fn next(&mut self) -> Option<(Cell, Terrain)> {
        match self.packing {
            Packing::Packed => {
                while self.pos < self.end {
                    let s = symbol(self.bytes, self.i);
                    let c = Cell(self.pos as u16);
                    self.i += 1;
                    self.pos += 1;
                    match s {
                        FREE => return Some((c, Terrain::Free)),
                        WALL => return Some((c, Terrain::Wall)),
                        _ => {}
                    }
                }
                None
            }
            Packing::Runs => {
                if self.run_left == 0 {
                    let (t, rest) = read_token(self.bytes).ok()?;
                    self.bytes = rest;
                    self.pos += t.skip;
                    self.run_left = t.run;
                    self.run_wall = t.wall;
                }
                let c = Cell(u16::try_from(self.pos).ok()?);
                self.pos += 1;
                self.run_left -= 1;
                Some((
                    c,
                    if self.run_wall {
                        Terrain::Wall
                    } else {
                        Terrain::Free
                    },
                ))
            }
        }
    }
}

fn symbol(bits: &[u8], i: usize) -> u8 {
    bits.get(i / 4).map_or(0, |b| (b >> (2 * (i % 4))) & 3)
}

struct Token {
    skip: usize,
    run: usize,
    wall: bool,
}

/// LEB128, at most 3 bytes (values below 2^21).
fn read_token(bytes: &[u8]) -> Result<(Token, &[u8]), DecodeError> {
    let mut v: u32 = 0;
    for (k, &b) in bytes.iter().enumerate().take(3) {
        v |= u32::from(b & 0x7F) << (7 * k);
        if b & 0x80 == 0 {
            let rest = bytes.get(k + 1..).unwrap_or(&[]);
            let t = Token {
                skip: (v >> 3) as usize,
                run: ((v >> 1) & 3) as usize + 1,
                wall: v & 1 != 0,
            };
            return Ok((t, rest));
        }
    }
    Err(DecodeError::Malformed)
}

fn varint_len(v: usize) -> usize {
    match v {
        0..0x80 => 1,
        0x80..0x4000 => 2,
        _ => 3,
    }
}

fn push_varint(out: &mut [u8], at: &mut usize, mut v: usize) -> bool {
    loop {
        let Some(b) = out.get_mut(*at) else {
            return false;
        };
        *at += 1;
        if v < 0x80 {
            *b = v as u8;
            return true;
        }
        *b = (v as u8 & 0x7F) | 0x80;
        v >>= 7;
    }
}

/// Bytes that the packed and the run encodings would take for a set of cells in a message
/// body: everything but the start cell, which both have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Sizes {
    /// Cells covered.
    pub cells: usize,
    /// Packed: the window's length, the bytes' length and `ceil(window / 4)` bytes.
    pub packed: usize,
    /// Runs: the tokens' length and the tokens.
    pub runs: usize,
}

impl Sizes {
    /// The smaller encoding (packed on a tie) and its byte count.
    pub fn best(&self) -> (Packing, usize) {
        if self.runs < self.packed {
            (Packing::Runs, self.runs)
        } else {
            (Packing::Packed, self.packed)
        }
    }
}

/// Which of `dirty`'s cells fit in `budget` encoded bytes, taken in increasing order:
/// returns the sizes and `end`, one past the last cell looked at. The cells of `dirty`
/// below `end` are the ones to send (those `map` does not know are skipped, and may be
/// dropped from the set); the cells from `end` on are left for a later message.
pub fn measure<const W: usize>(
    map: &KnownMapView,
    dirty: &DirtySet<W>,
    budget: usize,
) -> (Sizes, usize) {
    let mut s = Sizes {
        cells: 0,
        packed: 2,
        runs: 1,
    };
    let mut first = None;
    let mut tokens = 0;
    let mut prev: Option<(usize, bool, usize)> = None; // (index, wall, run length)
    for i in dirty.indices() {
        let Some(wall) = known(map, i) else { continue };
        let start = *first.get_or_insert(i);
        let window = i - start + 1;
        let bits = window.div_ceil(4);
        let (t, run) = match prev {
            Some((p, w, r)) if p + 1 == i && w == wall && r < MAX_RUN => (tokens, r + 1),
            Some((p, _, _)) => (tokens + varint_len((i - p - 1) << 3), 1),
            None => (1, 1),
        };
        let packed = varint_len(window) + varint_len(bits) + bits;
        let runs = varint_len(t) + t;
        if packed.min(runs) > budget {
            return (s, i);
        }
        s = Sizes {
            cells: s.cells + 1,
            packed,
            runs,
        };
        tokens = t;
        prev = Some((i, wall, run));
    }
    (s, dirty.capacity())
}

fn known(map: &KnownMapView, i: usize) -> Option<bool> {
    let c = map.dims().cell_at(i)?;
    match map.knowledge(c) {
        Knowledge::Unknown => None,
        Knowledge::Free => Some(false),
        Knowledge::Wall => Some(true),
    }
}

/// Encodes the cells of `dirty` below `end` that `map` knows with `packing` into `out`;
/// returns the delta, borrowing `out`, or `None` if `out` is too small.
pub fn write<'o, const W: usize>(
    map: &KnownMapView,
    dirty: &DirtySet<W>,
    end: usize,
    packing: Packing,
    out: &'o mut [u8],
) -> Option<Delta<'o>> {
    let cells = || {
        dirty
            .indices()
            .take_while(move |&i| i < end)
            .filter_map(|i| known(map, i).map(|w| (i, w)))
    };
    let first = cells().next().map_or(0, |(i, _)| i);
    let start = u16::try_from(first).ok()?;
    match packing {
        Packing::Packed => {
            let len = cells().last().map_or(0, |(i, _)| i - first + 1);
            let bytes = out.get_mut(..len.div_ceil(4))?;
            bytes.fill(0);
            for (i, wall) in cells() {
                let k = i - first;
                let b = bytes.get_mut(k / 4)?;
                *b |= (if wall { WALL } else { FREE }) << (2 * (k % 4));
            }
            Some(Delta {
                packing,
                start,
                len: u16::try_from(len).ok()?,
                bytes,
            })
        }
        Packing::Runs => {
            let mut at = 0;
            // (byte of the open token, its value, its run length, the index after it)
            let mut open: Option<(usize, bool, usize)> = None;
            let mut next = first;
            for (i, wall) in cells() {
                match open {
                    Some((t, w, r)) if next == i && w == wall && r < MAX_RUN => {
                        // The run field is bits 1-2 of the token's first byte.
                        let b = out.get_mut(t)?;
                        *b += 2;
                        open = Some((t, w, r + 1));
                    }
                    _ => {
                        let t = at;
                        if !push_varint(out, &mut at, ((i - next) << 3) | usize::from(wall)) {
                            return None;
                        }
                        open = Some((t, wall, 1));
                    }
                }
                next = i + 1;
            }
            Some(Delta {
                packing,
                start,
                len: 0,
                bytes: out.get(..at)?,
            })
        }
    }
}

/// What merging a delta did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Applied {
    /// Cells the map did not know and now does.
    pub learned: usize,
    /// Cells the map already knew with the same value.
    pub agreed: usize,
    /// Cells the map knew with the other value: kept as they were.
    pub conflicts: usize,
    /// Cells outside the map (only if the delta was checked against other dimensions).
    pub outside: usize,
}

/// Merges `delta` into `map`: fills the cells `map` does not know, keeps the others.
pub fn apply(map: &mut KnownMapView, delta: &Delta<'_>) -> Applied {
    merge(map, delta, |_| {})
}

/// As [`apply`], and marks each newly learned cell in `relay` (so the robot can pass on
/// what it heard).
pub fn apply_and_mark<const W: usize>(
    map: &mut KnownMapView,
    delta: &Delta<'_>,
    relay: &mut DirtySet<W>,
) -> Applied {
    merge(map, delta, |c| {
        relay.mark(c);
    })
}

fn merge(map: &mut KnownMapView, delta: &Delta<'_>, mut on_learn: impl FnMut(Cell)) -> Applied {
    let mut a = Applied::default();
    let dims = map.dims();
    for (c, t) in delta.cells() {
        let Some(c) = dims.cell_at(c.index()) else {
            a.outside += 1;
            continue;
        };
        match (map.knowledge(c), t) {
            (Knowledge::Unknown, _) => {
                map.learn(c, t);
                on_learn(c);
                a.learned += 1;
            }
            (Knowledge::Free, Terrain::Free) | (Knowledge::Wall, Terrain::Wall) => a.agreed += 1,
            _ => a.conflicts += 1,
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::KnownMap;

    fn setup() -> (KnownMap<225>, DirtySet<8>) {
        let d = Dims::new(15, 15).unwrap();
        (KnownMap::new(d).unwrap(), DirtySet::new())
    }

    #[test]
    fn dirty_set_basics() {
        let (_, mut s) = setup();
        let d = Dims::new(15, 15).unwrap();
        assert!(s.is_empty());
        s.mark(d.cell(14, 14).unwrap());
        s.mark(d.cell(0, 3).unwrap());
        assert_eq!(s.indices().collect::<heapless::Vec<_, 4>>(), [3, 224]);
        s.unmark(d.cell(0, 3).unwrap());
        assert_eq!(s.len(), 1);
        assert!(!s.mark(Dims::new(20, 20).unwrap().cell(19, 19).unwrap()));
        assert_eq!(s.capacity(), 256);
    }

    #[test]
    fn both_packings_roundtrip() {
        let (mut map, mut dirty) = setup();
        let d = map.dims();
        let cells = [
            (1, 1, Terrain::Free),
            (1, 2, Terrain::Free),
            (1, 3, Terrain::Wall),
            (3, 7, Terrain::Free),
            (9, 9, Terrain::Wall),
        ];
        for &(r, c, t) in &cells {
            dirty.learn(&mut map, d.cell(r, c).unwrap(), t);
        }
        let (sizes, end) = measure(&map, &dirty, 1000);
        assert_eq!(sizes.cells, 5);
        assert_eq!(end, 256);
        for p in [Packing::Packed, Packing::Runs] {
            let mut buf = [0xFFu8; 64];
            let delta = write(&map, &dirty, end, p, &mut buf).unwrap();
            let n = delta.encoded().len();
            let want = match p {
                Packing::Packed => sizes.packed - varint_len(delta.len.into()) - varint_len(n),
                Packing::Runs => sizes.runs - varint_len(n),
            };
            assert_eq!(n, want);
            let (start, len) = (delta.start, delta.len);
            let bytes: heapless::Vec<u8, 64> = heapless::Vec::from_slice(delta.encoded()).unwrap();
            let back = match p {
                Packing::Packed => Delta::packed(start, len, &bytes, d).unwrap(),
                Packing::Runs => Delta::runs(start, &bytes, d).unwrap(),
            };
            let got: heapless::Vec<_, 8> = back.cells().collect();
            let want: heapless::Vec<_, 8> = cells
                .iter()
                .map(|&(r, c, t)| (d.cell(r, c).unwrap(), t))
                .collect();
            assert_eq!(got, want, "{p:?}");
            let mut other = KnownMap::<225>::new(d).unwrap();
            assert_eq!(apply(&mut other, &back).learned, 5);
        }
    }

    #[test]
    fn budget_cuts_the_delta() {
        let (mut map, mut dirty) = setup();
        let d = map.dims();
        for r in 1..14 {
            for c in 1..14 {
                let t = if (r + c) % 3 == 0 {
                    Terrain::Wall
                } else {
                    Terrain::Free
                };
                dirty.learn(&mut map, d.cell(r, c).unwrap(), t);
            }
        }
        let (sizes, end) = measure(&map, &dirty, 10);
        assert!(sizes.best().1 <= 10);
        assert!(end > 0 && end < 225);
    }

    #[test]
    fn conflicts_keep_the_map() {
        let (mut map, _) = setup();
        let d = map.dims();
        let c = d.cell(2, 2).unwrap();
        map.learn(c, Terrain::Wall);
        let delta = Delta::packed(c.index() as u16, 1, &[FREE], d).unwrap();
        let a = apply(&mut map, &delta);
        assert_eq!(a.conflicts, 1);
        assert_eq!(map.knowledge(c), Knowledge::Wall);
    }

    #[test]
    fn bad_deltas_are_errors() {
        let d = Dims::new(15, 15).unwrap();
        assert_eq!(
            Delta::packed(224, 2, &[0b0101], d),
            Err(DecodeError::OutOfRange)
        );
        assert_eq!(Delta::packed(0, 2, &[0b11], d), Err(DecodeError::Malformed));
        assert_eq!(
            Delta::packed(0, 1, &[0b0101], d),
            Err(DecodeError::Malformed)
        );
        assert_eq!(Delta::packed(0, 5, &[0], d), Err(DecodeError::Malformed));
        assert_eq!(
            Delta::runs(0, &[0x80, 0x80, 0x80], d),
            Err(DecodeError::Malformed)
        );
        assert_eq!(
            Delta::runs(0, &[0xFF, 0x7F], d),
            Err(DecodeError::OutOfRange)
        );
        assert_eq!(Delta::runs(226, &[], d), Err(DecodeError::OutOfRange));
    }
}
