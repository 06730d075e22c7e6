//! Breadth-first distances on the planning grid and the path rules of docs/model.md §3.
//!
//! Unknown cells are passable (optimistic), known walls block, and other agents block when
//! asked to. Distances read as `u16` with [`INF`] for unreachable cells. Paths are rebuilt by
//! walking back from the goal, one cell at a time, to a neighbour one step closer to the start.
//!
//! How a search keeps its state is its [`Layout`]:
//!
//! - a [`Width`], `u16` (any map) or `u8` (maps of at most 255 cells), keeps one integer per
//!   cell for its distance and one per cell in its queue: 4 or 2 bytes per cell (a 15x15
//!   maze's [`Bfs`]: 900 or 450 bytes);
//! - [`Packed`] keeps one `u16` per cell: the queue's entry at that position (14 bits) and,
//!   beside it, the cell's distance modulo 3 (2 bits; the fourth value: not reached). 2 bytes
//!   per cell on maps of up to 16,384 cells (a 64x64 map's [`Bfs`]: 8 KiB instead of 16).
//!
//! All decide exactly the same. A distance modulo 3 is enough for the level order and for
//! walking back: two neighbours a search reached differ by at most one step (each was
//! expanded before the search went a level past it), so the neighbour one step closer is
//! the one whose residue is one less. What it cannot give is a cell's absolute distance: the
//! methods that read those take a [`Width`] ([`BfsView::distance`], [`BfsView::run_into`],
//! [`walk_back`] and [`first_step`] on a distance slice); the others take any [`Layout`] and
//! walk back from a distance the search returned ([`BfsView::run_to`],
//! [`BfsView::run_nearest`], [`BfsView::first_step_from`], [`BfsView::walk_back_from`]).

use core::fmt::Debug;
use core::ops::Range;

use heapless::{Vec, VecView};

use crate::grid::{Cell, Dims, Dir};
use crate::map::{AGENT, KnownMapView, WALL};

/// Distance of a cell the search did not reach.
pub const INF: u16 = u16::MAX;

mod sealed {
    pub trait Sealed {}
    impl Sealed for u8 {}
    impl Sealed for u16 {}
    impl Sealed for super::Packed {}
}

/// How a search keeps its state: per cell a [`Slot`](Layout::Slot), per queued cell an
/// [`Entry`](Layout::Entry). Implemented by the [`Width`]s `u16` and `u8` and by [`Packed`];
/// sealed.
pub trait Layout: Copy + Eq + Debug + sealed::Sealed + 'static {
    /// What the search keeps per cell of the map.
    type Slot: Copy + Debug + 'static;
    /// What the search keeps per cell in its queue.
    type Entry: Copy + Debug + 'static;
    /// The most cells a map searched in this layout may have.
    const MAX_CELLS: usize;
    /// A slot of a cell not reached.
    #[doc(hidden)]
    const EMPTY: Self::Slot;
    /// Whether cell index `i` of `slots` was reached at distance `d` (`d` below [`INF`]).
    #[doc(hidden)]
    fn is_at(slots: &[Self::Slot], i: usize, d: u16) -> bool;
    /// Whether cell index `i` of `slots` exists and was not reached.
    #[doc(hidden)]
    fn unreached(slots: &[Self::Slot], i: usize) -> bool;
    /// The cells queued at `range` of the queue, in order.
    #[doc(hidden)]
    fn queued<'a>(
        slots: &'a [Self::Slot],
        queue: &'a [Self::Entry],
        range: Range<usize>,
    ) -> impl Iterator<Item = Cell> + 'a;
    /// Marks every cell of `slots` not reached; `queue` lists the cells reached.
    #[doc(hidden)]
    fn forget(slots: &mut [Self::Slot], queue: &[Self::Entry]);
    /// [`search`] over the layout's storage (`slots` reads not reached for every cell,
    /// `queue` is empty).
    #[doc(hidden)]
    fn search(
        map: &KnownMapView,
        starts: &[Cell],
        blocking: Blocking,
        target: Option<Cell>,
        slots: &mut [Self::Slot],
        queue: &mut VecView<Self::Entry>,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)>;
}

/// The integer a search keeps per cell, for a distance or a cell's index: `u16` (maps of up
/// to 65,535 cells) or `u8` (maps of at most [`MAX_CELLS`](Layout::MAX_CELLS) = 255 cells,
/// whose distances and indices are all below 255). Its distances are absolute.
pub trait Width: Layout<Slot = Self, Entry = Self> {
    /// The distance of a cell not reached.
    const INF: Self;
    /// The value as a `u16` ([`INF`] for `Self::INF`).
    fn wide(self) -> u16;
    /// A distance or a cell's index below `Self::INF` (callers keep to
    /// [`MAX_CELLS`](Layout::MAX_CELLS)).
    fn narrow(v: u16) -> Self;
}

macro_rules! width_layout {
    ($t:ty) => {
        impl Layout for $t {
            type Slot = $t;
            type Entry = $t;
            const MAX_CELLS: usize = <$t>::MAX as usize;
            const EMPTY: $t = <$t>::MAX;
            #[inline(always)]
            fn is_at(slots: &[$t], i: usize, d: u16) -> bool {
                at(slots, i) == Some(d)
            }
            #[inline(always)]
            fn unreached(slots: &[$t], i: usize) -> bool {
                slots.get(i) == Some(&<$t>::MAX)
            }
            #[inline(always)]
            fn queued<'a>(
                _: &'a [$t],
                queue: &'a [$t],
                range: Range<usize>,
            ) -> impl Iterator<Item = Cell> + 'a {
                queue
                    .get(range)
                    .unwrap_or(&[])
                    .iter()
                    .map(|&c| Cell(c.wide()))
            }
            fn forget(slots: &mut [$t], queue: &[$t]) {
                if queue.len() >= slots.len() / 4 {
                    slots.fill(<$t>::MAX);
                } else {
                    for &c in queue {
                        if let Some(d) = slots.get_mut(usize::from(c.wide())) {
                            *d = <$t>::MAX;
                        }
                    }
                }
            }
            #[inline(always)]
            fn search(
                map: &KnownMapView,
                starts: &[Cell],
                blocking: Blocking,
                target: Option<Cell>,
                slots: &mut [$t],
                queue: &mut VecView<$t>,
                accept: impl FnMut(Cell) -> bool,
            ) -> Option<(u16, Range<usize>)> {
                let mut store = Split { dist: slots, queue };
                search(map, starts, blocking, target, &mut store, accept)
            }
        }
    };
}

width_layout!(u16);
width_layout!(u8);

impl Width for u16 {
    const INF: u16 = INF;
    #[inline(always)]
    fn wide(self) -> u16 {
        self
    }
    #[inline(always)]
    fn narrow(v: u16) -> u16 {
        v
    }
}

impl Width for u8 {
    const INF: u8 = u8::MAX;
    #[inline(always)]
    fn wide(self) -> u16 {
        if self == u8::MAX {
            INF
        } else {
            u16::from(self)
        }
    }
    #[inline(always)]
    fn narrow(v: u16) -> u8 {
        // Below 255 on maps of at most 255 cells.
        v as u8
    }
}

/// The layout of one `u16` per cell: the queue's entry at that position in the low 14 bits,
/// the cell's own distance modulo 3 in the high 2 (both bits set: not reached). Maps of up to
/// 16,384 cells (128x128); the searches decide as a [`Width`]'s, but give no absolute
/// distance of a cell (see [the module](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Packed;

impl Packed {
    /// The high bits of a cell not reached.
    const NOT_REACHED: u16 = 0b11 << 14;
    /// The low bits: a queued cell's index.
    const INDEX: u16 = (1 << 14) - 1;

    /// The high bits of a cell at distance `d`.
    #[inline(always)]
    const fn level(d: u16) -> u16 {
        (d % 3) << 14
    }
}

impl Layout for Packed {
    type Slot = u16;
    /// Zero-sized: the queue's entries are the low bits of the slots; the queue keeps only
    /// its length.
    type Entry = ();
    const MAX_CELLS: usize = 1 << 14;
    /// Not reached, and all ones: a byte pattern, so a new scratch is one `memset` (with
    /// `NOT_REACHED` alone, 0xC000, the compiler built a fresh scratch on the stack and
    /// copied it, 8 KiB more stack on the 64x64 firmware).
    const EMPTY: u16 = u16::MAX;
    #[inline(always)]
    fn is_at(slots: &[u16], i: usize, d: u16) -> bool {
        d != INF
            && slots
                .get(i)
                .is_some_and(|&w| w & Packed::NOT_REACHED == Packed::level(d))
    }
    #[inline(always)]
    fn unreached(slots: &[u16], i: usize) -> bool {
        slots
            .get(i)
            .is_some_and(|&w| w & Packed::NOT_REACHED == Packed::NOT_REACHED)
    }
    #[inline(always)]
    fn queued<'a>(
        slots: &'a [u16],
        queue: &'a [()],
        range: Range<usize>,
    ) -> impl Iterator<Item = Cell> + 'a {
        let words = if range.end <= queue.len() {
            slots.get(range).unwrap_or(&[])
        } else {
            &[]
        };
        words.iter().map(|&w| Cell(w & Packed::INDEX))
    }
    fn forget(slots: &mut [u16], queue: &[()]) {
        if queue.len() >= slots.len() / 4 {
            for w in slots.iter_mut() {
                *w |= Packed::NOT_REACHED;
            }
        } else {
            for k in 0..queue.len() {
                let Some(&w) = slots.get(k) else { break };
                if let Some(x) = slots.get_mut(usize::from(w & Packed::INDEX)) {
                    *x |= Packed::NOT_REACHED;
                }
            }
        }
    }
    #[inline(always)]
    fn search(
        map: &KnownMapView,
        starts: &[Cell],
        blocking: Blocking,
        target: Option<Cell>,
        slots: &mut [u16],
        queue: &mut VecView<()>,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)> {
        let mut store = PackedStore {
            words: slots,
            queue,
        };
        search(map, starts, blocking, target, &mut store, accept)
    }
}

/// The state [`search`] writes: a cell's level and the queue.
trait Store {
    /// What a cell holds for a distance.
    type Level: Copy;
    /// The level of distance `d`.
    fn level(d: u16) -> Self::Level;
    /// Gives cell `i` the level `l` if it exists and has none; whether it did.
    fn reach(&mut self, i: usize, l: Self::Level) -> bool;
    /// Appends cell `i` to the queue; false if the queue is full.
    fn push(&mut self, i: usize) -> bool;
    /// The queue's length.
    fn len(&self) -> usize;
    /// The `k`-th queued cell.
    fn queued(&self, k: usize) -> Option<usize>;
    /// Whether `accept` takes one of the cells queued at `range`.
    fn any(&self, range: Range<usize>, accept: impl FnMut(Cell) -> bool) -> bool;
}

/// A [`Width`]'s store: a distance slice and a queue, of widths of their own.
struct Split<'a, D, Q> {
    dist: &'a mut [D],
    queue: &'a mut VecView<Q>,
}

impl<D: Width, Q: Width> Store for Split<'_, D, Q> {
    type Level = D;
    #[inline(always)]
    fn level(d: u16) -> D {
        D::narrow(d)
    }
    #[inline(always)]
    fn reach(&mut self, i: usize, l: D) -> bool {
        match self.dist.get_mut(i) {
            Some(x) if *x == D::INF => {
                *x = l;
                true
            }
            _ => false,
        }
    }
    #[inline(always)]
    fn push(&mut self, i: usize) -> bool {
        self.queue.push(Q::narrow(i as u16)).is_ok()
    }
    #[inline(always)]
    fn len(&self) -> usize {
        self.queue.len()
    }
    #[inline(always)]
    fn queued(&self, k: usize) -> Option<usize> {
        self.queue.get(k).map(|q| usize::from(q.wide()))
    }
    #[inline(always)]
    fn any(&self, range: Range<usize>, mut accept: impl FnMut(Cell) -> bool) -> bool {
        self.queue
            .get(range)
            .unwrap_or(&[])
            .iter()
            .any(|&c| accept(Cell(c.wide())))
    }
}

/// [`Packed`]'s store: the words, and the queue's length.
struct PackedStore<'a> {
    words: &'a mut [u16],
    queue: &'a mut VecView<()>,
}

impl Store for PackedStore<'_> {
    type Level = u16;
    #[inline(always)]
    fn level(d: u16) -> u16 {
        Packed::level(d)
    }
    #[inline(always)]
    fn reach(&mut self, i: usize, l: u16) -> bool {
        match self.words.get_mut(i) {
            Some(w) if *w & Packed::NOT_REACHED == Packed::NOT_REACHED => {
                *w = (*w & Packed::INDEX) | l;
                true
            }
            _ => false,
        }
    }
    #[inline(always)]
    fn push(&mut self, i: usize) -> bool {
        let k = self.queue.len();
        match self.words.get_mut(k) {
            // Cell indices are below `MAX_CELLS` = 2^14 (checked before the search).
            Some(w) if self.queue.push(()).is_ok() => {
                *w = (*w & Packed::NOT_REACHED) | (i as u16 & Packed::INDEX);
                true
            }
            _ => false,
        }
    }
    #[inline(always)]
    fn len(&self) -> usize {
        self.queue.len()
    }
    #[inline(always)]
    fn queued(&self, k: usize) -> Option<usize> {
        if k < self.queue.len() {
            self.words.get(k).map(|&w| usize::from(w & Packed::INDEX))
        } else {
            None
        }
    }
    #[inline(always)]
    fn any(&self, range: Range<usize>, accept: impl FnMut(Cell) -> bool) -> bool {
        <Packed as Layout>::queued(self.words, self.queue, range).any(accept)
    }
}

/// The distance `dist` holds for cell index `i` as a `u16` (`None` past its end).
#[inline(always)]
fn at<S: Width>(dist: &[S], i: usize) -> Option<u16> {
    dist.get(i).map(|d| d.wide())
}

/// Whether other agents block a search (the searching agent's own cell never does).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blocking {
    /// Cells holding another agent are blocked (the planning grid of section 3).
    Agents,
    /// Agents do not block (cu_bso's and flood_fill's cost).
    NoAgents,
}

/// How a path is rebuilt from its goal (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathRule {
    /// First neighbour one step closer in the order S, N, E, W.
    Snew,
    /// First neighbour one step closer in the order N, S, W, E.
    Nswe,
    /// The neighbour one step closer with the smallest `(row, col)`.
    Lex,
}

impl PathRule {
    /// The neighbour order the rule tries.
    pub const fn order(self) -> [Dir; 4] {
        match self {
            PathRule::Snew => Dir::SNEW,
            PathRule::Nswe => Dir::NSWE,
            PathRule::Lex => Dir::LEX,
        }
    }
}

/// Breadth-first search over a caller-provided distance slice (one entry per cell of the
/// map), with `queue` as the FIFO. Stops early once `target` (if any) has its distance.
pub fn bfs_into<D: Width, Q: Width>(
    map: &KnownMapView,
    start: Cell,
    blocking: Blocking,
    target: Option<Cell>,
    dist: &mut [D],
    queue: &mut VecView<Q>,
) {
    bfs_multi_into(map, &[start], blocking, target, dist, queue);
}

/// Breadth-first search from several starts at once (distance to the nearest start).
pub fn bfs_multi_into<D: Width, Q: Width>(
    map: &KnownMapView,
    starts: &[Cell],
    blocking: Blocking,
    target: Option<Cell>,
    dist: &mut [D],
    queue: &mut VecView<Q>,
) {
    let n = map.dims().len();
    let Some(dist) = dist.get_mut(..n) else {
        return;
    };
    if n > D::MAX_CELLS.min(Q::MAX_CELLS) {
        return;
    }
    dist.fill(D::INF);
    queue.clear();
    let mut store = Split { dist, queue };
    search(map, starts, blocking, target, &mut store, |_| false);
}

/// The search itself, level by level. Every cell of the map must read not reached in `store`
/// and its queue must be empty. After each complete level (every cell at distance `d` has its
/// distance; none farther has one), if `accept` takes one of the level's cells the search
/// ends: the level's distance and its range in the queue are returned. Reaching `target`
/// also ends it: then its distance and its place in the queue are returned.
///
/// Every cell reached is pushed on the queue once, in order of distance, so the queue is also
/// the list of the cells whose distance was set.
#[inline(always)]
fn search<St: Store>(
    map: &KnownMapView,
    starts: &[Cell],
    blocking: Blocking,
    target: Option<Cell>,
    store: &mut St,
    mut accept: impl FnMut(Cell) -> bool,
) -> Option<(u16, Range<usize>)> {
    let dims = map.dims();
    let flags = map.flag_slice();
    let zero = St::level(0);
    for &s in starts {
        if !store.reach(s.index(), zero) {
            continue;
        }
        if !store.push(s.index()) {
            return None;
        }
        if target == Some(s) {
            let k = store.len() - 1;
            return Some((0, k..k + 1));
        }
    }
    let mask = if blocking == Blocking::Agents {
        WALL | AGENT
    } else {
        WALL
    };
    let target = target.map_or(usize::MAX, Cell::index);
    let cols = dims.cols();
    let rows = dims.rows();
    // With the ring a known wall, only the start can lie on it; every other cell the search
    // expands is interior, its four neighbours inside the grid. From a start on the ring a
    // neighbour index either leaves the grid (rejected below) or wraps onto another ring cell,
    // a wall. So the index arithmetic needs no edge checks.
    let ring_closed = map.ring_closed();
    let mut head = 0;
    let mut level_start = 0;
    let mut d: u16 = 0;
    loop {
        let level_end = store.len();
        if store.any(level_start..level_end, &mut accept) {
            return Some((d, level_start..level_end));
        }
        if level_start == level_end {
            return None;
        }
        d = d.saturating_add(1);
        let level = St::level(d);
        while head < level_end {
            let i = store.queued(head)?;
            head += 1;
            let next = if ring_closed {
                [
                    i.wrapping_sub(cols),
                    i.wrapping_add(cols),
                    i.wrapping_sub(1),
                    i.wrapping_add(1),
                ]
            } else {
                let (r, c) = (i / cols, i % cols);
                [
                    if r > 0 { i - cols } else { usize::MAX },
                    if r + 1 < rows { i + cols } else { usize::MAX },
                    if c > 0 { i - 1 } else { usize::MAX },
                    if c + 1 < cols { i + 1 } else { usize::MAX },
                ]
            };
            // Order of expansion does not change BFS distances.
            for j in next {
                let Some(&f) = flags.get(j) else {
                    continue;
                };
                if f & mask == 0 && store.reach(j, level) {
                    // Each cell is pushed once: at most the map's cells, within capacity.
                    if !store.push(j) {
                        return None;
                    }
                    if j == target {
                        let k = store.len() - 1;
                        return Some((d, k..k + 1));
                    }
                }
            }
        }
        level_start = level_end;
    }
}

/// The neighbour of `cur` (at distance `d`, not checked) one step closer to the start, by
/// `rule`.
#[inline]
fn back<L: Layout>(
    dims: &Dims,
    slots: &[L::Slot],
    cur: Cell,
    d: u16,
    rule: PathRule,
) -> Option<Cell> {
    if d == 0 || d == INF || cur.index() >= dims.len() {
        return None;
    }
    // One division for the cell's row and column, then the neighbours by index.
    let (r, c) = dims.coords(cur);
    let (i, cols) = (cur.index(), dims.cols());
    rule.order()
        .into_iter()
        .filter_map(|dir| match dir {
            Dir::N if r > 0 => Some(i - cols),
            Dir::S if r + 1 < dims.rows() => Some(i + cols),
            Dir::W if c > 0 => Some(i - 1),
            Dir::E if c + 1 < cols => Some(i + 1),
            _ => None,
        })
        .find(|&n| L::is_at(slots, n, d - 1))
        .map(|n| Cell(n as u16))
}

/// Walks back from `goal` at distance `d`: `visit` on every cell to the start; false
/// (visiting nothing) if the goal is not at `d`.
fn walk_back_in<L: Layout>(
    dims: &Dims,
    slots: &[L::Slot],
    goal: Cell,
    d: u16,
    rule: PathRule,
    mut visit: impl FnMut(Cell),
) -> bool {
    if d == INF || !L::is_at(slots, goal.index(), d) {
        return false;
    }
    let (mut cur, mut d) = (goal, d);
    visit(cur);
    while let Some(prev) = back::<L>(dims, slots, cur, d, rule) {
        visit(prev);
        cur = prev;
        d -= 1;
    }
    true
}

/// The first move toward `goal` at distance `d`.
fn first_step_in<L: Layout>(
    dims: &Dims,
    slots: &[L::Slot],
    goal: Cell,
    d: u16,
    rule: PathRule,
) -> Option<Cell> {
    if d == 0 || d == INF || goal.index() >= dims.len() || !L::is_at(slots, goal.index(), d) {
        return None;
    }
    let (mut cur, mut d) = (goal, d);
    // Each step back lowers the distance by one: at most `d` steps.
    while d > 1 {
        cur = back::<L>(dims, slots, cur, d, rule)?;
        d -= 1;
    }
    Some(cur)
}

/// The neighbour of `cur` one step closer to the start, by `rule`.
#[inline]
pub fn step_back<S: Width>(dims: &Dims, dist: &[S], cur: Cell, rule: PathRule) -> Option<Cell> {
    let d = at(dist, cur.index())?;
    back::<S>(dims, dist, cur, d, rule)
}

/// The cells one step closer to the start than `cur`, in S, N, E, W order.
pub fn closer_neighbours<S: Width>(dims: &Dims, dist: &[S], cur: Cell) -> Vec<Cell, 4> {
    let mut out = Vec::new();
    let d = at(dist, cur.index()).unwrap_or(INF);
    if d == 0 || d == INF {
        return out;
    }
    for dir in Dir::SNEW {
        if let Some(n) = dims.step(cur, dir) {
            if at(dist, n.index()) == Some(d - 1) {
                // At most four neighbours: the push cannot fail.
                let _ = out.push(n);
            }
        }
    }
    out
}

/// Walks the rule's path back from `goal`; calls `visit` on every cell from the goal to the
/// start, both included. Returns false (visiting nothing) if `goal` is unreachable.
pub fn walk_back<S: Width>(
    dims: &Dims,
    dist: &[S],
    goal: Cell,
    rule: PathRule,
    visit: impl FnMut(Cell),
) -> bool {
    match at(dist, goal.index()) {
        Some(d) if d != INF => walk_back_in::<S>(dims, dist, goal, d, rule, visit),
        _ => false,
    }
}

/// `path[1]` of the rule's path to `goal`: the first move. `None` if the goal is the start or
/// unreachable.
pub fn first_step<S: Width>(dims: &Dims, dist: &[S], goal: Cell, rule: PathRule) -> Option<Cell> {
    let d = at(dist, goal.index())?;
    first_step_in::<S>(dims, dist, goal, d, rule)
}

/// Scratch memory of one breadth-first search in layout `L` (`u16` by default; `u8` for a
/// capacity of at most 255 cells, [`Packed`] for at most 16,384, checked at compile time).
/// One caller-owned value serves every search of a planner.
#[derive(Clone, Debug)]
pub struct Bfs<const CELLS: usize, L: Layout = u16> {
    dist: [L::Slot; CELLS],
    queue: Vec<L::Entry, CELLS>,
}

impl<const CELLS: usize, L: Layout> Default for Bfs<CELLS, L> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const CELLS: usize, L: Layout> Bfs<CELLS, L> {
    const FITS: () = assert!(
        CELLS <= L::MAX_CELLS,
        "the capacity is beyond the layout's: a u8 search takes at most 255 cells, a Packed one 16,384"
    );

    /// Empty scratch.
    pub const fn new() -> Self {
        let () = Self::FITS;
        Bfs {
            dist: [L::EMPTY; CELLS],
            queue: Vec::new(),
        }
    }

    /// The scratch with its capacity erased: every search below runs through it.
    #[inline]
    pub fn view(&mut self) -> BfsView<'_, L> {
        BfsView {
            dist: &mut self.dist,
            queue: self.queue.as_mut_view(),
        }
    }

    /// Runs a search from `start`; see [`BfsView::run`].
    pub fn run(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        target: Option<Cell>,
    ) {
        self.view().run(map, start, blocking, target);
    }

    /// See [`BfsView::run_to`].
    pub fn run_to(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        goal: Cell,
    ) -> Option<u16> {
        self.view().run_to(map, start, blocking, goal)
    }

    /// See [`BfsView::run_nearest`].
    pub fn run_nearest(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)> {
        self.view().run_nearest(map, start, blocking, accept)
    }

    /// See [`BfsView::run_nearest_multi`].
    pub fn run_nearest_multi(
        &mut self,
        map: &KnownMapView,
        starts: &[Cell],
        blocking: Blocking,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)> {
        self.view().run_nearest_multi(map, starts, blocking, accept)
    }

    /// See [`BfsView::run_multi`].
    pub fn run_multi(&mut self, map: &KnownMapView, starts: &[Cell], blocking: Blocking) {
        self.view().run_multi(map, starts, blocking);
    }

    /// The slots of the last search; see [`BfsView::dist`].
    pub fn dist(&self) -> &[L::Slot] {
        &self.dist
    }

    /// Whether the last search did not reach cell `c` (a cell of the scratch).
    pub fn is_unreached(&self, c: Cell) -> bool {
        L::unreached(&self.dist, c.index())
    }

    /// See [`BfsView::first_step_from`].
    pub fn first_step_from(&self, dims: &Dims, goal: Cell, d: u16, rule: PathRule) -> Option<Cell> {
        first_step_in::<L>(dims, &self.dist, goal, d, rule)
    }

    /// See [`BfsView::walk_back_from`].
    pub fn walk_back_from(
        &self,
        dims: &Dims,
        goal: Cell,
        d: u16,
        rule: PathRule,
        visit: impl FnMut(Cell),
    ) -> bool {
        walk_back_in::<L>(dims, &self.dist, goal, d, rule, visit)
    }

    /// The cells the last search reached; see [`BfsView::reached`].
    pub fn reached(&self, range: Range<usize>) -> impl Iterator<Item = Cell> + '_ {
        L::queued(&self.dist, &self.queue, range)
    }

    /// Number of cells the last search reached.
    pub fn reached_len(&self) -> usize {
        self.queue.len()
    }
}

impl<const CELLS: usize, S: Width> Bfs<CELLS, S> {
    /// See [`BfsView::run_into`].
    pub fn run_into<D: Width>(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        dist: &mut [D],
    ) {
        self.view().run_into(map, start, blocking, dist);
    }

    /// Distance of one cell from the last search's start, `None` if unreachable.
    pub fn distance(&self, c: Cell) -> Option<u16> {
        distance(&self.dist, c)
    }
}

/// A [`Bfs`] with its capacity erased ([`Bfs::view`]): the searches themselves, written once
/// for every capacity.
#[derive(Debug)]
pub struct BfsView<'a, L: Layout = u16> {
    dist: &'a mut [L::Slot],
    queue: &'a mut VecView<L::Entry>,
}

fn distance<S: Width>(dist: &[S], c: Cell) -> Option<u16> {
    match at(dist, c.index()).unwrap_or(INF) {
        INF => None,
        d => Some(d),
    }
}

impl<L: Layout> BfsView<'_, L> {
    // Invariant: `dist` reads not reached everywhere but at the cells listed in `queue`
    // (those the last search reached). A new search resets just those: a search that stops
    // early costs what it visits, not the whole map.
    fn clean(&mut self) {
        L::forget(self.dist, self.queue);
        self.queue.clear();
    }

    fn go(
        &mut self,
        map: &KnownMapView,
        starts: &[Cell],
        blocking: Blocking,
        target: Option<Cell>,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)> {
        self.clean();
        let n = map.dims().len();
        if n > L::MAX_CELLS {
            return None;
        }
        let dist = self.dist.get_mut(..n)?;
        L::search(map, starts, blocking, target, dist, self.queue, accept)
    }

    /// Runs a search from `start`; see [`bfs_into`].
    pub fn run(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        target: Option<Cell>,
    ) {
        self.go(map, &[start], blocking, target, |_| false);
    }

    /// Runs a search from `start` until it reaches `goal`; the goal's distance (`None`:
    /// unreachable).
    pub fn run_to(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        goal: Cell,
    ) -> Option<u16> {
        self.go(map, &[start], blocking, Some(goal), |_| false)
            .map(|(d, _)| d)
    }

    /// Runs a search from `start` only as far as the nearest cells that `accept` takes: it
    /// stops once every cell at their distance has its distance (cells farther are not
    /// reached). Returns that distance and the range of [`reached`](Self::reached) holding the
    /// cells at it (those accepted among them, and others), or `None` if no reachable cell is
    /// accepted (the search then covered everything reachable).
    pub fn run_nearest(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)> {
        self.run_nearest_multi(map, &[start], blocking, accept)
    }

    /// [`run_nearest`](Self::run_nearest) from several starts at once.
    pub fn run_nearest_multi(
        &mut self,
        map: &KnownMapView,
        starts: &[Cell],
        blocking: Blocking,
        accept: impl FnMut(Cell) -> bool,
    ) -> Option<(u16, Range<usize>)> {
        self.go(map, starts, blocking, None, accept)
    }

    /// Runs a search from several starts at once (agents block per `blocking`).
    pub fn run_multi(&mut self, map: &KnownMapView, starts: &[Cell], blocking: Blocking) {
        self.go(map, starts, blocking, None, |_| false);
    }

    /// The slots of the last search: for a [`Width`], its distances ([`Width::INF`] =
    /// unreachable, or not reached by a search that stopped early; read them with
    /// [`Width::wide`], or pass them to [`walk_back`], [`step_back`] and [`first_step`]).
    pub fn dist(&self) -> &[L::Slot] {
        self.dist
    }

    /// Whether the last search did not reach cell `c` (a cell of the scratch).
    pub fn is_unreached(&self, c: Cell) -> bool {
        L::unreached(self.dist, c.index())
    }

    /// `path[1]` of the rule's path to `goal`, which the last search reached at distance `d`
    /// (as [`run_to`](Self::run_to) or [`run_nearest`](Self::run_nearest) returned it): the
    /// first move. `None` if the goal is the start, or not at `d`.
    pub fn first_step_from(&self, dims: &Dims, goal: Cell, d: u16, rule: PathRule) -> Option<Cell> {
        first_step_in::<L>(dims, self.dist, goal, d, rule)
    }

    /// Walks the rule's path back from `goal`, which the last search reached at distance `d`;
    /// calls `visit` on every cell from the goal to the start, both included. Returns false
    /// (visiting nothing) if the goal is not at `d`.
    pub fn walk_back_from(
        &self,
        dims: &Dims,
        goal: Cell,
        d: u16,
        rule: PathRule,
        visit: impl FnMut(Cell),
    ) -> bool {
        walk_back_in::<L>(dims, self.dist, goal, d, rule, visit)
    }

    /// The cells the last search reached, in order of distance (for a search that stopped
    /// early, those with a distance), or those in `range` of that order.
    pub fn reached(&self, range: Range<usize>) -> impl Iterator<Item = Cell> + '_ {
        L::queued(self.dist, self.queue, range)
    }

    /// Number of cells the last search reached.
    pub fn reached_len(&self) -> usize {
        self.queue.len()
    }

    /// Whether the last search reached `c` at distance `d` (never for `d` = [`INF`]): where
    /// [`walk_back_from`](Self::walk_back_from) from `c` at `d` visits anything.
    pub fn is_at(&self, c: Cell, d: u16) -> bool {
        d != INF && L::is_at(self.dist, c.index(), d)
    }

    /// One step of [`walk_back_from`](Self::walk_back_from): the neighbour of `cur` (reached
    /// at distance `d`, not checked) one step closer to the start by `rule`; `None` at the
    /// start (`d` = 0).
    pub fn step_back_from(&self, dims: &Dims, cur: Cell, d: u16, rule: PathRule) -> Option<Cell> {
        back::<L>(dims, self.dist, cur, d, rule)
    }
}

impl<S: Width> BfsView<'_, S> {
    /// Runs a search writing into another distance slice, using this scratch's queue.
    pub fn run_into<D: Width>(
        &mut self,
        map: &KnownMapView,
        start: Cell,
        blocking: Blocking,
        dist: &mut [D],
    ) {
        // Leaves `self.dist` all INF, so the queue's new content keeps the invariant.
        self.clean();
        bfs_into(map, start, blocking, None, dist, self.queue);
    }

    /// Distance of one cell from the last search's start, `None` if unreachable.
    pub fn distance(&self, c: Cell) -> Option<u16> {
        distance(self.dist, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Grid, Terrain};
    use crate::map::KnownMap;

    fn known(text: &str) -> KnownMap<64> {
        let g: Grid<64> = Grid::from_ascii(text).unwrap();
        let d = g.dims();
        let mut m = KnownMap::new(d).unwrap();
        for c in d.cells() {
            m.learn(c, g.terrain(c));
        }
        m
    }

    #[test]
    fn distances_and_rules() {
        // Open 3x3 interior: from (1,1) to (3,3) there are several shortest paths.
        let m = known("#####\n#...#\n#...#\n#...#\n#####");
        let d = m.dims();
        let mut bfs: Bfs<64> = Bfs::new();
        let s = d.cell(1, 1).unwrap();
        let g = d.cell(3, 3).unwrap();
        bfs.run(&m, s, Blocking::Agents, None);
        assert_eq!(bfs.distance(g), Some(4));
        // SNEW walking back from (3,3): prefers S, then N: N of (3,3) is (2,3) at 3.
        let mut path: Vec<Cell, 16> = Vec::new();
        walk_back(&d, bfs.dist(), g, PathRule::Snew, |c| path.push(c).unwrap());
        let rc: Vec<(usize, usize), 16> = path.iter().map(|&c| d.coords(c)).collect();
        assert_eq!(&rc[..], &[(3, 3), (2, 3), (1, 3), (1, 2), (1, 1)]);
        // LEX prefers the smaller (row, col): also N first here, then W.
        assert_eq!(first_step(&d, bfs.dist(), g, PathRule::Lex), d.cell(1, 2));
        // NSWE: N, then S, then W: from (3,3) N=(2,3); from (2,3) N=(1,3); then W.
        assert_eq!(first_step(&d, bfs.dist(), g, PathRule::Nswe), d.cell(1, 2));
        let g2 = d.cell(3, 1).unwrap();
        assert_eq!(first_step(&d, bfs.dist(), g2, PathRule::Snew), d.cell(2, 1));
        assert_eq!(first_step(&d, bfs.dist(), s, PathRule::Snew), None);
    }

    #[test]
    fn agents_block_only_when_asked() {
        let mut m = known("#####\n#...#\n#####");
        let d = m.dims();
        m.set_occupied(d.cell(1, 2).unwrap(), true);
        let mut bfs: Bfs<64> = Bfs::new();
        bfs.run(&m, d.cell(1, 1).unwrap(), Blocking::Agents, None);
        assert_eq!(bfs.distance(d.cell(1, 3).unwrap()), None);
        bfs.run(&m, d.cell(1, 1).unwrap(), Blocking::NoAgents, None);
        assert_eq!(bfs.distance(d.cell(1, 3).unwrap()), Some(2));
    }

    #[test]
    fn unknown_is_passable() {
        let g: Grid<64> = Grid::from_ascii("#####\n#...#\n#####").unwrap();
        let d = g.dims();
        let mut m = KnownMap::<64>::new(d).unwrap();
        m.learn(d.cell(1, 1).unwrap(), Terrain::Free);
        let mut bfs: Bfs<64> = Bfs::new();
        bfs.run(
            &m,
            d.cell(1, 1).unwrap(),
            Blocking::Agents,
            Some(d.cell(1, 3).unwrap()),
        );
        assert_eq!(bfs.distance(d.cell(1, 3).unwrap()), Some(2));
    }

    #[test]
    fn views_of_other_capacities_search_alike() {
        // A 5x5 map held at capacity 64, searched through views with scratch of capacity 25
        // (exactly the map), 100 and, in bytes, 30: the same distances. Scratch too small for
        // the map reaches nothing rather than panicking.
        let m = known("#####\n#...#\n#.#.#\n#...#\n#####");
        let view: &KnownMapView = &m;
        assert_eq!(view.capacity(), 64);
        let d = m.dims();
        let s = d.cell(1, 1).unwrap();
        let mut owned: Bfs<64> = Bfs::new();
        owned.run(&m, s, Blocking::Agents, None);
        let mut exact: Bfs<25> = Bfs::new();
        let mut large: Bfs<100> = Bfs::new();
        let mut bytes: Bfs<30, u8> = Bfs::new();
        exact.view().run(view, s, Blocking::Agents, None);
        large.view().run(view, s, Blocking::Agents, None);
        bytes.view().run(view, s, Blocking::Agents, None);
        for c in d.cells() {
            assert_eq!(exact.distance(c), owned.distance(c));
            assert_eq!(large.distance(c), owned.distance(c));
            assert_eq!(bytes.distance(c), owned.distance(c));
        }
        assert_eq!(owned.distance(d.cell(3, 3).unwrap()), Some(4));
        assert_eq!(large.reached_len(), owned.reached_len());
        let mut small: Bfs<24> = Bfs::new();
        small.view().run(view, s, Blocking::Agents, None);
        assert_eq!((small.reached_len(), small.distance(s)), (0, None));
    }
}
