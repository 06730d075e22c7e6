//! The map digest of the catch-up exchange: per block of 16 cells, how many are known and an
//! 11-bit hash of what is known, in 2 bytes.
//!
//! Two robots that meet after being apart each send a digest ([`Message::Digest`]); each
//! answers the other's with the blocks where the digests differ and the other does not
//! already know the whole block ([`select`]), as a [`Message::CatchUp`]
//! (docs/wire-format.md §6).
//!
//! [`Message::Digest`]: super::Message::Digest
//! [`Message::CatchUp`]: super::Message::CatchUp

use crate::grid::{Cell, Dims};
use crate::map::{Knowledge, KnownMapView};

use super::frame::CRC16;
use super::{DecodeError, DirtySet};

/// Cells per block: the cells `16 b .. 16 b + 16` in row-major order form block `b`.
pub const BLOCK_CELLS: usize = 16;
/// Bytes per block in a digest.
pub const ENTRY_LEN: usize = 2;

/// Number of blocks of a map of `dims`.
pub const fn blocks(dims: Dims) -> usize {
    dims.len().div_ceil(BLOCK_CELLS)
}

/// Number of cells of block `b` (the last block may be short).
pub const fn block_len(dims: Dims, b: usize) -> usize {
    let start = b * BLOCK_CELLS;
    let n = dims.len();
    if start >= n {
        0
    } else if n - start < BLOCK_CELLS {
        n - start
    } else {
        BLOCK_CELLS
    }
}

/// One block's digest entry: `known << 11 | hash`, where `hash` is the low 11 bits of the
/// CRC-16 of the block's cells packed 2 bits each (0 unknown, 1 free, 2 wall) into 4 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Entry(pub u16);

impl Entry {
    /// Known cells of the block.
    pub const fn known(self) -> usize {
        (self.0 >> 11) as usize
    }

    /// The block of `map`.
    pub fn of(map: &KnownMapView, b: usize) -> Entry {
        let dims = map.dims();
        let mut packed = [0u8; BLOCK_CELLS / 4];
        let mut known = 0u16;
        for k in 0..block_len(dims, b) {
            let Some(c) = dims.cell_at(b * BLOCK_CELLS + k) else {
                break;
            };
            let v = match map.knowledge(c) {
                Knowledge::Unknown => 0,
                Knowledge::Free => 1,
                Knowledge::Wall => 2,
            };
            known += u16::from(v != 0);
            if let Some(byte) = packed.get_mut(k / 4) {
                *byte |= v << (2 * (k % 4));
            }
        }
        Entry((known << 11) | (CRC16.checksum(&packed) & 0x07FF))
    }
}

/// A validated digest of the blocks `first .. first + len`, borrowed from a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Digest<'a> {
    pub(crate) first: u16,
    pub(crate) entries: &'a [u8],
}

impl<'a> Digest<'a> {
    /// Checks `entries` (2 bytes each, little-endian) of the blocks from `first` against
    /// `dims`.
    pub fn new(first: u16, entries: &'a [u8], dims: Dims) -> Result<Self, DecodeError> {
        if entries.len() % ENTRY_LEN != 0 {
            return Err(DecodeError::Malformed);
        }
        let d = Digest { first, entries };
        if usize::from(first) + d.len() > blocks(dims) {
            return Err(DecodeError::OutOfRange);
        }
        for (b, e) in d.iter() {
            if e.known() > block_len(dims, b) {
                return Err(DecodeError::Malformed);
            }
        }
        Ok(d)
    }

    /// The first block.
    pub const fn first(&self) -> usize {
        self.first as usize
    }

    /// Number of blocks.
    pub const fn len(&self) -> usize {
        self.entries.len() / ENTRY_LEN
    }

    /// True if the digest has no blocks.
    pub const fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// `(block, entry)` pairs.
    pub fn iter(&self) -> impl Iterator<Item = (usize, Entry)> + 'a {
        let first = self.first();
        self.entries
            .chunks_exact(ENTRY_LEN)
            .enumerate()
            .map(move |(k, e)| match e {
                [a, b] => (first + k, Entry(u16::from_le_bytes([*a, *b]))),
                _ => (first + k, Entry(0)),
            })
    }

    /// The encoded entries.
    pub const fn encoded(&self) -> &'a [u8] {
        self.entries
    }
}

/// Writes the entries of `map`'s blocks from `first` into `out`, as many as fit in `out` and
/// in the map; returns the digest.
pub fn write<'o>(map: &KnownMapView, first: usize, out: &'o mut [u8]) -> Digest<'o> {
    let n = blocks(map.dims())
        .saturating_sub(first)
        .min(out.len() / ENTRY_LEN);
    for (k, e) in out.chunks_exact_mut(ENTRY_LEN).take(n).enumerate() {
        e.copy_from_slice(&Entry::of(map, first + k).0.to_le_bytes());
    }
    Digest {
        first: u16::try_from(first).unwrap_or(u16::MAX),
        entries: out.get(..n * ENTRY_LEN).unwrap_or(&[]),
    }
}

/// The catch-up answer to a teammate's digest: marks in `out` the known interior cells of
/// every block where `map` knows something, the teammate does not know the whole block, and
/// the two entries differ. Returns the number of blocks selected.
pub fn select<const W: usize>(
    map: &KnownMapView,
    theirs: &Digest<'_>,
    out: &mut DirtySet<W>,
) -> usize {
    let dims = map.dims();
    let mut selected = 0;
    for (b, e) in theirs.iter() {
        let mine = Entry::of(map, b);
        let ring = ring_cells(dims, b);
        // Every robot knows the ring: a block is worth sending only for its interior.
        if mine.known() <= ring || e.known() >= block_len(dims, b) || mine == e {
            continue;
        }
        selected += 1;
        for k in 0..block_len(dims, b) {
            if let Some(c) = dims.cell_at(b * BLOCK_CELLS + k) {
                if !dims.is_ring(c) && !map.is_unknown(c) {
                    out.mark(c);
                }
            }
        }
    }
    selected
}

fn ring_cells(dims: Dims, b: usize) -> usize {
    (0..block_len(dims, b))
        .filter_map(|k| dims.cell_at(b * BLOCK_CELLS + k))
        .filter(|&c: &Cell| dims.is_ring(c))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Terrain;
    use crate::map::KnownMap;

    #[test]
    fn digest_of_15x15() {
        let d = Dims::new(15, 15).unwrap();
        let a: KnownMap<225> = KnownMap::new(d).unwrap();
        assert_eq!(blocks(d), 15);
        assert_eq!(block_len(d, 14), 1);
        let mut buf = [0u8; 64];
        let dg = write(&a, 0, &mut buf);
        assert_eq!(dg.len(), 15);
        assert_eq!(dg.iter().next().unwrap().1.known(), 16);
        let back = Digest::new(0, dg.encoded(), d).unwrap();
        assert_eq!(back.iter().count(), 15);
        assert_eq!(
            Digest::new(14, &[0, 0, 0, 0], d),
            Err(DecodeError::OutOfRange)
        );
        assert_eq!(Digest::new(0, &[0], d), Err(DecodeError::Malformed));
        assert_eq!(Digest::new(14, &[0, 0x10], d), Err(DecodeError::Malformed));
    }

    #[test]
    fn select_sends_what_differs() {
        let d = Dims::new(15, 15).unwrap();
        let mut a: KnownMap<225> = KnownMap::new(d).unwrap();
        let b: KnownMap<225> = KnownMap::new(d).unwrap();
        a.learn(d.cell(1, 1).unwrap(), Terrain::Free);
        a.learn(d.cell(7, 7).unwrap(), Terrain::Wall);
        let mut buf = [0u8; 64];
        let theirs = write(&b, 0, &mut buf);
        let mut out = DirtySet::<8>::new();
        assert_eq!(select(&a, &theirs, &mut out), 2);
        assert_eq!(out.len(), 2);
        // And nothing the other way: b knows nothing a lacks.
        let mut buf2 = [0u8; 64];
        let mine = write(&a, 0, &mut buf2);
        let mut out2 = DirtySet::<8>::new();
        assert_eq!(select(&b, &mine, &mut out2), 0);
    }
}
