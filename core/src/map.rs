//! The team's shared knowledge of the maze: each cell `Unknown`, `Free` or `Wall`, plus
//! which cells hold an agent.
//!
//! The outer ring is known to be wall from the start (docs/model.md §1). Counters of known and
//! unknown interior cells are kept up to date so coverage is O(1).
//!
//! The map is generic over its storage, as heapless's `Vec` and `VecView` are: a
//! [`KnownMap<CELLS>`] owns `[u8; CELLS]` and fixes the capacity at compile time; a
//! [`KnownMapView`] is the same map with the capacity erased (`[u8]`), which every
//! `&KnownMap<CELLS>` coerces to. The searches are written once against the view.
//!
//! ```
//! use mazeswarm_core::grid::Dims;
//! use mazeswarm_core::map::{KnownMap, KnownMapView};
//! let map: KnownMap<64> = KnownMap::new(Dims::new(5, 7).unwrap()).unwrap();
//! let view: &KnownMapView = &map;
//! assert_eq!((view.capacity(), view.unknown_count()), (64, 15));
//! ```

use core::ops::{Deref, DerefMut};

use crate::grid::{Cell, Dims, Grid, MAX_CELLS, Terrain};

pub(crate) const KNOWN: u8 = 1;
pub(crate) const WALL: u8 = 2;
pub(crate) const AGENT: u8 = 4;
/// An unknown cell that a teammate has probably seen ([`KnownMapView::set_presumed_seen`]).
pub(crate) const PRESUMED: u8 = 8;

/// What the team knows of one cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Knowledge {
    /// Not seen yet.
    Unknown,
    /// Seen free.
    Free,
    /// Seen wall (or on the outer ring).
    Wall,
}

/// The known map over the storage `S` of its cells' flags: `[u8; CELLS]` for a
/// [`KnownMap`], `[u8]` for a [`KnownMapView`].
#[derive(Clone, Debug)]
pub struct KnownMapInner<S: ?Sized> {
    dims: Dims,
    // At most `MAX_CELLS` interior cells: fits.
    unknown_interior: u16,
    // True once a cell of the outer ring has been learned free (only a world that breaks the
    // model reports one): searches then check every step against the grid's edges.
    ring_open: bool,
    // Unknown cells marked presumed seen (at most `MAX_CELLS`).
    presumed: u16,
    // Last, so that the storage can be unsized.
    cells: S,
}

/// The known map with capacity `CELLS`.
pub type KnownMap<const CELLS: usize> = KnownMapInner<[u8; CELLS]>;

/// A known map of any capacity: what `&KnownMap<CELLS>` coerces to.
pub type KnownMapView = KnownMapInner<[u8]>;

impl<const CELLS: usize> Deref for KnownMapInner<[u8; CELLS]> {
    type Target = KnownMapView;

    #[inline]
    fn deref(&self) -> &KnownMapView {
        self
    }
}

impl<const CELLS: usize> DerefMut for KnownMapInner<[u8; CELLS]> {
    #[inline]
    fn deref_mut(&mut self) -> &mut KnownMapView {
        self
    }
}

impl<const CELLS: usize> KnownMapInner<[u8; CELLS]> {
    const CAPACITY_OK: () = assert!(CELLS > 0 && CELLS <= MAX_CELLS, "CELLS must be 1..=65535");

    /// A map of `dims` where only the outer ring is known (as wall), or `None` if `dims`
    /// exceeds the capacity.
    pub fn new(dims: Dims) -> Option<Self> {
        let mut m = Self::empty();
        m.reset(dims).then_some(m)
    }

    /// A map of one cell, to be [`reset`](Self::reset) before use; `const`, so a map can be
    /// a `static` or be built in place.
    pub const fn empty() -> Self {
        let () = Self::CAPACITY_OK;
        KnownMapInner {
            dims: Dims::ONE,
            cells: [0; CELLS],
            unknown_interior: 0,
            ring_open: false,
            presumed: 0,
        }
    }

    /// The map with its capacity erased.
    #[inline]
    pub fn as_view(&self) -> &KnownMapView {
        self
    }

    /// The map with its capacity erased, to change.
    #[inline]
    pub fn as_mut_view(&mut self) -> &mut KnownMapView {
        self
    }
}

impl KnownMapView {
    /// The largest number of cells the map can hold.
    #[inline]
    pub const fn capacity(&self) -> usize {
        self.cells.len()
    }

    /// Forgets everything and starts over on `dims` (only the ring known). False, and the map
    /// unchanged, if `dims` exceeds the capacity.
    pub fn reset(&mut self, dims: Dims) -> bool {
        if dims.len() > self.cells.len() {
            return false;
        }
        self.dims = dims;
        self.unknown_interior = dims.interior_len() as u16;
        self.ring_open = false;
        self.presumed = 0;
        for (c, v) in dims.cells().zip(self.cells.iter_mut()) {
            *v = if dims.is_ring(c) { KNOWN | WALL } else { 0 };
        }
        true
    }

    /// The map's dimensions.
    pub const fn dims(&self) -> Dims {
        self.dims
    }

    /// The flags of `c`; a cell outside the capacity reads as a known wall.
    #[inline]
    pub(crate) fn flags(&self, c: Cell) -> u8 {
        self.cells.get(c.index()).copied().unwrap_or(KNOWN | WALL)
    }

    /// The flags of every cell of the map, row-major.
    #[inline]
    pub(crate) fn flag_slice(&self) -> &[u8] {
        self.cells.get(..self.dims.len()).unwrap_or(&[])
    }

    /// True while every cell of the outer ring is known to be a wall (always, unless a world
    /// reported a ring cell free): a search from any cell then never leaves the grid through
    /// an interior cell, so it needs no edge checks.
    #[inline]
    pub fn ring_closed(&self) -> bool {
        !self.ring_open
    }

    /// What is known of `c`.
    #[inline]
    pub fn knowledge(&self, c: Cell) -> Knowledge {
        let b = self.flags(c);
        if b & KNOWN == 0 {
            Knowledge::Unknown
        } else if b & WALL != 0 {
            Knowledge::Wall
        } else {
            Knowledge::Free
        }
    }

    /// True if `c` is not known yet.
    #[inline]
    pub fn is_unknown(&self, c: Cell) -> bool {
        self.flags(c) & KNOWN == 0
    }

    /// True if `c` is known to be a wall.
    #[inline]
    pub fn is_wall(&self, c: Cell) -> bool {
        self.flags(c) & WALL != 0
    }

    /// True if an agent stands on `c`.
    #[inline]
    pub fn is_occupied(&self, c: Cell) -> bool {
        self.flags(c) & AGENT != 0
    }

    /// True if a search may enter `c`: not a known wall, and, if `agents_block`, not occupied.
    #[inline]
    pub fn is_passable(&self, c: Cell, agents_block: bool) -> bool {
        let b = self.flags(c);
        let mask = if agents_block { WALL | AGENT } else { WALL };
        b & mask == 0
    }

    /// Records the true terrain of `c`. Returns true if the cell was unknown before (false,
    /// and nothing recorded, for a cell outside the capacity).
    #[inline]
    pub fn learn(&mut self, c: Cell, t: Terrain) -> bool {
        // A cell inside the capacity but outside this map's size is not of the map.
        if c.index() >= self.dims.len() {
            return false;
        }
        let Some(b) = self.cells.get_mut(c.index()) else {
            return false;
        };
        let was_unknown = *b & KNOWN == 0;
        let was_presumed = *b & PRESUMED != 0;
        // Ring cells are known walls from the start: only they can be known walls learned free
        // here (an interior wall is never relearned by a truthful world either).
        let wall_to_free = *b & WALL != 0 && t == Terrain::Free;
        *b = (*b & AGENT) | KNOWN | if t == Terrain::Wall { WALL } else { 0 };
        self.presumed -= u16::from(was_presumed);
        if was_unknown && !self.dims.is_ring(c) {
            self.unknown_interior -= 1;
        }
        if wall_to_free && self.dims.is_ring(c) {
            self.ring_open = true;
        }
        was_unknown
    }

    /// [`learn`](Self::learn) without its result, for sensing: the same change to the map,
    /// with the ring looked up only for a known wall learned free. A ring cell is known from
    /// [`reset`](Self::reset) on and no operation forgets a cell, so a cell that was unknown
    /// is interior: no division for its row and column on the common path.
    #[inline]
    pub(crate) fn learn_sensed(&mut self, c: Cell, t: Terrain) {
        if c.index() >= self.dims.len() {
            return;
        }
        let Some(b) = self.cells.get_mut(c.index()) else {
            return;
        };
        let was_unknown = *b & KNOWN == 0;
        let was_presumed = *b & PRESUMED != 0;
        let wall_to_free = *b & WALL != 0 && t == Terrain::Free;
        *b = (*b & AGENT) | KNOWN | if t == Terrain::Wall { WALL } else { 0 };
        self.presumed -= u16::from(was_presumed);
        // Saturating for a map never reset ([`empty`](KnownMapInner::empty): its one cell is
        // unknown and on the ring, and it has no interior); on a reset map never below 0.
        self.unknown_interior = self.unknown_interior.saturating_sub(u16::from(was_unknown));
        if wall_to_free && self.dims.is_ring(c) {
            self.ring_open = true;
        }
    }

    /// Marks or clears an agent on `c` (a cell outside the capacity is ignored).
    #[inline]
    pub fn set_occupied(&mut self, c: Cell, occupied: bool) {
        let Some(b) = self.cells.get_mut(c.index()) else {
            return;
        };
        if occupied {
            *b |= AGENT;
        } else {
            *b &= !AGENT;
        }
    }

    /// Marks or clears an unknown cell as *presumed seen*: a teammate has probably seen it,
    /// though this map does not know it yet (a robot's own map; docs/decentralized.md §14).
    /// A method may then prefer the other unknown cells (cu_new chooses among them while it
    /// can reach one). Learning the cell clears the mark; a known cell, or one outside the
    /// map, is never marked. Returns true if the mark changed.
    pub fn set_presumed_seen(&mut self, c: Cell, seen: bool) -> bool {
        if c.index() >= self.dims.len() {
            return false;
        }
        let Some(b) = self.cells.get_mut(c.index()) else {
            return false;
        };
        if *b & KNOWN != 0 || (*b & PRESUMED != 0) == seen {
            return false;
        }
        *b ^= PRESUMED;
        if seen {
            self.presumed += 1;
        } else {
            self.presumed -= 1;
        }
        true
    }

    /// True if `c` is unknown and marked presumed seen.
    #[inline]
    pub fn is_presumed_seen(&self, c: Cell) -> bool {
        self.flags(c) & (KNOWN | PRESUMED) == PRESUMED
    }

    /// Number of cells marked presumed seen (0 on a team planner's map).
    pub const fn presumed_count(&self) -> usize {
        self.presumed as usize
    }

    /// Number of interior cells still unknown.
    pub const fn unknown_count(&self) -> usize {
        self.unknown_interior as usize
    }

    /// Number of interior cells known.
    pub const fn known_interior(&self) -> usize {
        self.dims.interior_len() - self.unknown_interior as usize
    }

    /// Coverage: known interior cells / interior cells (1 for a grid without interior).
    pub fn coverage(&self) -> f64 {
        let n = self.dims.interior_len();
        if n == 0 {
            1.0
        } else {
            self.known_interior() as f64 / n as f64
        }
    }

    /// True when every interior cell is known.
    pub const fn is_complete(&self) -> bool {
        self.unknown_interior == 0
    }

    /// Unknown cells in row-major order (the set `U` of docs/model.md §5.1).
    pub fn unknown_cells(&self) -> impl Iterator<Item = Cell> + '_ {
        self.dims.cells().filter(|&c| self.is_unknown(c))
    }

    /// Number of known cells of the whole grid, ring included (HEDAC's `S`).
    pub fn known_count(&self) -> usize {
        self.dims.len() - self.unknown_interior as usize
    }

    /// Number of known interior cells whose value matches `truth`.
    pub fn matching_interior<const CELLS: usize>(&self, truth: &Grid<CELLS>) -> usize {
        self.dims
            .cells()
            .filter(|&c| !self.dims.is_ring(c))
            .filter(|&c| match self.knowledge(c) {
                Knowledge::Unknown => false,
                Knowledge::Free => truth.terrain(c) == Terrain::Free,
                Knowledge::Wall => truth.terrain(c) == Terrain::Wall,
            })
            .count()
    }

    /// The published code's map quality: 1 minus the cells where the map, with unknown read
    /// as wall, differs from the truth, over all cells.
    pub fn published_map_quality<const CELLS: usize>(&self, truth: &Grid<CELLS>) -> f64 {
        let wrong = self
            .dims
            .cells()
            .filter(|&c| {
                let known_free = self.knowledge(c) == Knowledge::Free;
                known_free != truth.is_free(c)
            })
            .count();
        1.0 - wrong as f64 / self.dims.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Unknown reads as wall, the ring counts, and the ratio is over all cells: a 4x5 grid
    /// with five free cells of six inside the ring.
    #[test]
    fn published_map_quality_reads_unknown_as_wall() {
        let truth: Grid<20> = Grid::from_ascii("#####\n#...#\n#..##\n#####").unwrap();
        let d = truth.dims();
        let mut m: KnownMap<20> = KnownMap::new(d).unwrap();
        // Nothing known: the five free cells are read as wall, 5 of 20 wrong.
        assert!((m.published_map_quality(&truth) - 0.75).abs() < 1e-12);
        m.learn(d.cell(1, 1).unwrap(), Terrain::Free);
        assert!((m.published_map_quality(&truth) - 0.8).abs() < 1e-12);
        // The wall inside, known or not, is never wrong.
        m.learn(d.cell(2, 3).unwrap(), Terrain::Wall);
        assert!((m.published_map_quality(&truth) - 0.8).abs() < 1e-12);
        for c in d.cells().filter(|&c| truth.is_free(c)) {
            m.learn(c, Terrain::Free);
        }
        assert!((m.published_map_quality(&truth) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ring_is_known_wall_and_counts_track() {
        let d = Dims::new(4, 5).unwrap();
        let mut m: KnownMap<20> = KnownMap::new(d).unwrap();
        assert_eq!(m.unknown_count(), 6);
        assert_eq!(m.knowledge(d.cell(0, 2).unwrap()), Knowledge::Wall);
        let c = d.cell(1, 1).unwrap();
        assert!(m.learn(c, Terrain::Free));
        assert!(!m.learn(c, Terrain::Free));
        assert_eq!(m.unknown_count(), 5);
        m.set_occupied(c, true);
        assert!(!m.is_passable(c, true));
        assert!(m.is_passable(c, false));
        assert_eq!(m.knowledge(c), Knowledge::Free);
        assert!(m.is_occupied(c));
        assert_eq!(m.unknown_cells().count(), 5);
    }

    #[test]
    fn a_cell_of_another_grid_never_panics() {
        let mut m: KnownMap<16> = KnownMap::new(Dims::new(4, 4).unwrap()).unwrap();
        let far = Dims::new(20, 20).unwrap().cell(19, 19).unwrap();
        assert_eq!(m.knowledge(far), Knowledge::Wall);
        assert!(!m.is_passable(far, false));
        assert!(!m.learn(far, Terrain::Free));
        m.set_occupied(far, true);
        assert_eq!(m.unknown_count(), 4);
        let mut g: Grid<16> = Grid::new(Dims::new(4, 4).unwrap()).unwrap();
        g.set(far, Terrain::Free);
        assert_eq!(g.terrain(far), Terrain::Wall);
    }

    #[test]
    fn only_unknown_cells_are_presumed_seen_until_learned() {
        let d = Dims::new(4, 5).unwrap();
        let mut m: KnownMap<20> = KnownMap::new(d).unwrap();
        let (a, b) = (d.cell(1, 1).unwrap(), d.cell(2, 3).unwrap());
        assert!(m.set_presumed_seen(a, true) && m.set_presumed_seen(b, true));
        assert!(!m.set_presumed_seen(a, true), "already marked");
        assert!(
            !m.set_presumed_seen(d.cell(0, 0).unwrap(), true),
            "the ring is known"
        );
        let far = Dims::new(20, 20).unwrap().cell(19, 19).unwrap();
        assert!(!m.set_presumed_seen(far, true));
        assert_eq!(m.presumed_count(), 2);
        assert!(m.is_presumed_seen(a) && m.is_unknown(a));
        // Learning a cell clears its mark; the counts of unknown cells do not see marks.
        m.learn(a, Terrain::Free);
        assert!(!m.is_presumed_seen(a));
        assert_eq!((m.presumed_count(), m.unknown_count()), (1, 5));
        assert!(!m.set_presumed_seen(a, true), "known now");
        assert!(m.set_presumed_seen(b, false));
        assert_eq!(m.presumed_count(), 0);
        m.set_presumed_seen(b, true);
        m.reset(d);
        assert_eq!(m.presumed_count(), 0);
        assert!(!m.is_presumed_seen(b));
    }

    #[test]
    fn oversize_is_rejected() {
        assert!(KnownMap::<10>::new(Dims::new(4, 4).unwrap()).is_none());
    }
}
