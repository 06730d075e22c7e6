//! Lower bounds on rounds and cost: what no team could beat on a maze from given starts, even
//! knowing the maze in advance (docs/lower-bound.md states and proves them).
//!
//! Every interior cell, free or wall, must become known, and a cell becomes known only when
//! an agent senses it (docs/model.md §2) from a free cell it has reached; the outer ring is known
//! from the start. `V(x)`, the *viewpoints* of `x`, are the free cells from which `x` is seen
//! on the true maze: `x` itself if free, and along each of the eight rays from `x` the cells
//! `1..=R` steps away up to (not including) the first wall — sight is symmetric between two
//! free cells, and a wall is seen from exactly the free cells whose ray reaches it. With `d`
//! the true-maze breadth-first distance through free cells (other agents ignored: a
//! relaxation), `D(x)` = the distance from the nearest start to `V(x)` and
//! `g(x, y)` = `d(V(x), V(y))`:
//!
//! - **sight**: rounds >= max over needed cells `x` of `D(x)`;
//! - **pigeonhole**: of any `A + 1` needed cells, one agent must see two, `x` then `y`, so
//!   rounds >= min over their pairs of `min(D(x), D(y)) + g(x, y)`;
//! - **tree**: the agents' walks, cut at the first sighting of each of a set `S` of needed
//!   cells, form a tree over a root (the starts) and `S` whose edges weigh at least `D` (root
//!   to a cell) and `g` (cell to cell), so cost >= MST, and rounds >= ceil(MST / A) because
//!   each agent moves at most once a round.
//!
//! `S` is chosen by farthest-point insertion (each new cell the needed cell farthest, in
//! `min(D, g)`, from the root and the cells already chosen); its first `A + 1` cells are the
//! pigeonhole set. Everything runs in caller-owned scratch ([`BoundScratch`]) with no
//! allocation; bad input is an error value.

use core::fmt;

use heapless::Vec;

use crate::grid::{Cell, Dir, Grid};
use crate::search::INF;

/// Flag: the cell must become known (an interior cell).
const NEEDED: u8 = 1;
/// Flag: the cell is in the terminal set `S`.
const TERMINAL: u8 = 2;
/// Flag: the terminal is in the spanning tree (Prim).
const IN_TREE: u8 = 4;
/// Flag: the terminal is in the set of the spanning tree being built.
const IN_SET: u8 = 16;
/// Flag: the cell is seen from few places (at most `range + 1` viewpoints: a dead end).
const HARD: u8 = 8;

/// Scratch memory of [`lower_bound`]: a few words per cell of capacity `CELLS`.
#[derive(Clone, Debug)]
pub struct BoundScratch<const CELLS: usize> {
    dist: [u16; CELLS],
    dmin: [u16; CELLS],
    key: [u16; CELLS],
    flags: [u8; CELLS],
    terminals: Vec<u16, CELLS>,
    queue: Vec<u16, CELLS>,
}

impl<const CELLS: usize> Default for BoundScratch<CELLS> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const CELLS: usize> BoundScratch<CELLS> {
    /// Empty scratch; `const`, so it can be a `static` or be built in place.
    pub const fn new() -> Self {
        BoundScratch {
            dist: [INF; CELLS],
            dmin: [INF; CELLS],
            key: [INF; CELLS],
            flags: [0; CELLS],
            terminals: Vec::new(),
            queue: Vec::new(),
        }
    }
}

/// The bounds of one maze and team (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LowerBound {
    /// Fewest rounds any team could need: the largest of the three round bounds.
    pub rounds: u32,
    /// Fewest moves any team could need: the larger of `sight` and `tree`.
    pub cost: u64,
    /// max over needed cells of the distance from the nearest start to a viewpoint.
    pub sight: u32,
    /// The pigeonhole bound on rounds over the first `A + 1` terminals (0 if there are fewer
    /// terminals at a positive distance).
    pub pigeonhole: u32,
    /// Weight of the minimum spanning tree over the root and the terminals.
    pub tree: u64,
    /// Number of terminals used.
    pub terminals: usize,
}

/// Why a bound could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BoundError {
    /// The maze has more cells than the scratch holds.
    TooLarge,
    /// The maze is smaller than 3x3.
    TooSmall,
    /// A cell of the outer ring is free.
    OpenBorder,
    /// No agents.
    NoAgents,
    /// A start outside the maze, on a wall or on the ring, or shared with an earlier agent.
    BadStart {
        /// Which agent.
        agent: usize,
    },
    /// View range 0.
    ViewRange,
    /// An interior cell that no agent can ever see: no run explores the maze completely.
    Unexplorable {
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
    },
}

impl fmt::Display for BoundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            BoundError::TooLarge => f.write_str("the maze is larger than the bound's scratch"),
            BoundError::TooSmall => f.write_str("the maze is smaller than 3x3"),
            BoundError::OpenBorder => f.write_str("a cell of the outer ring is free"),
            BoundError::NoAgents => f.write_str("no agents"),
            BoundError::BadStart { agent } => write!(
                f,
                "agent {agent} starts outside the interior, on a wall or on another's cell"
            ),
            BoundError::ViewRange => f.write_str("view range 0"),
            BoundError::Unexplorable { row, col } => write!(
                f,
                "cell ({row}, {col}) cannot be seen from any cell the agents can reach"
            ),
        }
    }
}

/// Calls `visit` on every viewpoint of `x`: the free cells from which an agent sees `x` with
/// view range `range` on the true maze.
///
/// Walks the rays by index (no division per step): [`lower_bound`] checks first that the
/// outer ring is walls, so a ray from any cell stops at a wall before it could leave the
/// grid; an index outside it still ends the ray, as a wall would.
fn for_each_viewpoint<const CELLS: usize>(
    grid: &Grid<CELLS>,
    x: Cell,
    range: u8,
    mut visit: impl FnMut(Cell),
) {
    if grid.is_free(x) {
        visit(x);
    }
    let cols = grid.dims().cols() as isize;
    for dir in Dir::RAYS {
        let (dr, dc) = dir.delta();
        let delta = isize::from(dr) * cols + isize::from(dc);
        let mut i = x.index() as isize;
        for _ in 0..range {
            // An agent at q sees x along the opposite ray when every cell between is free.
            i += delta;
            match u16::try_from(i) {
                Ok(q) if grid.is_free(Cell(q)) => visit(Cell(q)),
                _ => break,
            }
        }
    }
}

/// Calls `visit` on every cell seen from the free cell `q` (the cells of which `q` is a
/// viewpoint): `q` and, along each ray, the cells up to and including the first wall.
fn for_each_seen<const CELLS: usize>(
    grid: &Grid<CELLS>,
    q: Cell,
    range: u8,
    mut visit: impl FnMut(usize),
) {
    visit(q.index());
    let cols = grid.dims().cols() as isize;
    for dir in Dir::RAYS {
        let (dr, dc) = dir.delta();
        let delta = isize::from(dr) * cols + isize::from(dc);
        let mut i = q.index() as isize;
        for _ in 0..range {
            i += delta;
            let Ok(x) = u16::try_from(i) else {
                break;
            };
            visit(usize::from(x));
            if !grid.is_free(Cell(x)) {
                break;
            }
        }
    }
}

/// Lowers `key` of every cell with `flags & mask == want` to its distance to a viewpoint
/// (the `dist` of the cells in `queue`, which a search just reached): the same as taking
/// [`to_viewpoints`] of every such cell, but visiting only the cells reached.
fn lower_keys<const CELLS: usize>(
    grid: &Grid<CELLS>,
    range: u8,
    s: &mut BoundScratch<CELLS>,
    mask: u8,
    want: u8,
) {
    let BoundScratch {
        dist,
        key,
        flags,
        queue,
        ..
    } = s;
    for &q in queue.iter() {
        let Some(&dq) = dist.get(usize::from(q)) else {
            continue;
        };
        for_each_seen(grid, Cell(q), range, |x| {
            if let (Some(&f), Some(k)) = (flags.get(x), key.get_mut(x)) {
                if f & mask == want && dq < *k {
                    *k = dq;
                }
            }
        });
    }
}

/// The smallest `dist` over the viewpoints of `x` ([`INF`] if none is reached).
fn to_viewpoints<const CELLS: usize>(grid: &Grid<CELLS>, x: Cell, range: u8, dist: &[u16]) -> u16 {
    let mut best = INF;
    for_each_viewpoint(grid, x, range, |q| {
        if let Some(&d) = dist.get(q.index()) {
            best = best.min(d);
        }
    });
    best
}

/// Breadth-first distances through the free cells of the true maze from several sources,
/// exact below `limit` ([`INF`] for no limit); cells at `limit` or farther keep [`INF`]. The
/// queue ends holding every cell reached, in order of distance.
#[expect(
    clippy::indexing_slicing,
    reason = "every index is a cell of the grid, which `lower_bound` checked fits CELLS, the \
              length of every array of the scratch, or a terminal, one of those cells; \
              with `get` the bound's loops cost 10% more (host only)"
)]
fn grid_bfs<const CELLS: usize>(
    grid: &Grid<CELLS>,
    dist: &mut [u16],
    queue: &mut Vec<u16, CELLS>,
    limit: u16,
    mut sources: impl FnMut(&mut dyn FnMut(Cell)),
) {
    let dims = grid.dims();
    let n = dims.len().min(dist.len());
    // Below u16::MAX cells (a Cell is a u16 index), so this fits.
    let cols = dims.cols() as u16;
    dist[..n].fill(INF);
    queue.clear();
    sources(&mut |s: Cell| {
        if let Some(d) = dist.get_mut(s.index()) {
            if *d != 0 && grid.is_free(s) {
                *d = 0;
                // Each cell enters once: the queue (capacity CELLS) cannot overflow.
                let _ = queue.push(s.0);
            }
        }
    });
    let mut head = 0;
    while let Some(&i) = queue.get(head) {
        head += 1;
        let c = Cell(i);
        let Some(&d) = dist.get(c.index()) else {
            continue;
        };
        let next = d.saturating_add(1);
        if next >= limit {
            continue;
        }
        // A queued cell is free, so interior (the ring is walls): its four neighbours are
        // inside the grid, and an index that is not still reads as a wall.
        for nb in [
            i.wrapping_add(cols),
            i.wrapping_sub(cols),
            i.wrapping_add(1),
            i.wrapping_sub(1),
        ] {
            let nb = Cell(nb);
            if let Some(slot) = dist.get_mut(nb.index()) {
                if *slot == INF && grid.is_free(nb) {
                    *slot = next;
                    let _ = queue.push(nb.0);
                }
            }
        }
    }
}

/// Number of viewpoints of `x`.
fn viewpoints<const CELLS: usize>(grid: &Grid<CELLS>, x: Cell, range: u8) -> usize {
    let mut n = 0;
    for_each_viewpoint(grid, x, range, |_| n += 1);
    n
}

/// Prim's minimum spanning tree over the root (edge weight `D`) and the first `k` terminals
/// (edge weight `g`): its weight.
#[expect(
    clippy::indexing_slicing,
    reason = "every index is a cell of the grid, which `lower_bound` checked fits CELLS, the \
              length of every array of the scratch, or a terminal, one of those cells; \
              with `get` the bound's loops cost 10% more (host only)"
)]
fn spanning_tree<const CELLS: usize>(
    grid: &Grid<CELLS>,
    range: u8,
    k: usize,
    s: &mut BoundScratch<CELLS>,
) -> u64 {
    let k = k.min(s.terminals.len());
    for &t in &s.terminals[..k] {
        let i = usize::from(t);
        s.key[i] = s.dmin[i];
        s.flags[i] = (s.flags[i] & !IN_TREE) | IN_SET;
    }
    let mut tree = 0u64;
    for _ in 0..k {
        let mut pick: Option<(Cell, u16)> = None;
        for &t in &s.terminals[..k] {
            let i = usize::from(t);
            if s.flags[i] & IN_TREE == 0 && pick.is_none_or(|(_, w)| s.key[i] < w) {
                pick = Some((Cell(t), s.key[i]));
            }
        }
        let Some((x, w)) = pick else {
            break;
        };
        tree += u64::from(w);
        s.flags[x.index()] |= IN_TREE;
        // Only distances below the largest key left can lower one.
        let limit = s.terminals[..k]
            .iter()
            .map(|&t| usize::from(t))
            .filter(|&i| s.flags[i] & IN_TREE == 0)
            .map(|i| s.key[i])
            .max()
            .unwrap_or(0);
        grid_bfs(grid, &mut s.dist, &mut s.queue, limit, |push| {
            for_each_viewpoint(grid, x, range, &mut *push)
        });
        // The keys left to lower are those of the terminals outside the tree: when they are
        // fewer than the cells reached, each takes its distance to a viewpoint directly
        // (`to_viewpoints`, what `lower_keys` computes from the other side: the same keys).
        let left = k - s.terminals[..k]
            .iter()
            .filter(|&&t| s.flags[usize::from(t)] & IN_TREE != 0)
            .count();
        if left < s.queue.len() {
            for &t in &s.terminals[..k] {
                let i = usize::from(t);
                if s.flags[i] & IN_TREE == 0 {
                    let d = to_viewpoints(grid, Cell(t), range, &s.dist);
                    if d < s.key[i] {
                        s.key[i] = d;
                    }
                }
            }
        } else {
            lower_keys(grid, range, s, IN_SET | IN_TREE, IN_SET);
        }
    }
    for &t in &s.terminals[..k] {
        s.flags[usize::from(t)] &= !(IN_SET | IN_TREE);
    }
    tree
}

/// Computes the lower bounds for `grid` explored from `starts` with view range `range`,
/// using at most `max_terminals` terminals (0 gives the sight bound alone; the work grows
/// as `max_terminals` breadth-first searches).
#[expect(
    clippy::indexing_slicing,
    reason = "every index is a cell of the grid, which `lower_bound` checked fits CELLS, the \
              length of every array of the scratch, or a terminal, one of those cells; \
              with `get` the bound's loops cost 10% more (host only)"
)]
pub fn lower_bound<const CELLS: usize>(
    grid: &Grid<CELLS>,
    starts: &[Cell],
    range: u8,
    max_terminals: usize,
    s: &mut BoundScratch<CELLS>,
) -> Result<LowerBound, BoundError> {
    let dims = grid.dims();
    let n = dims.len();
    if n > CELLS {
        return Err(BoundError::TooLarge);
    }
    if dims.rows() < 3 || dims.cols() < 3 {
        return Err(BoundError::TooSmall);
    }
    if grid.open_ring_cell().is_some() {
        return Err(BoundError::OpenBorder);
    }
    if starts.is_empty() {
        return Err(BoundError::NoAgents);
    }
    if range == 0 {
        return Err(BoundError::ViewRange);
    }
    for (agent, &c) in starts.iter().enumerate() {
        if c.index() >= n || !grid.is_free(c) || starts[..agent].contains(&c) {
            return Err(BoundError::BadStart { agent });
        }
    }
    let agents = starts.len();

    // D(x) for every needed cell: one search from all starts at once.
    grid_bfs(grid, &mut s.dist, &mut s.queue, INF, |push| {
        for &c in starts {
            push(c);
        }
    });
    let mut sight = 0u16;
    for c in dims.cells() {
        let i = c.index();
        if dims.is_ring(c) {
            s.flags[i] = 0;
            s.dmin[i] = 0;
            continue;
        }
        s.flags[i] = if viewpoints(grid, c, range) <= usize::from(range) + 1 {
            NEEDED | HARD
        } else {
            NEEDED
        };
        let d = to_viewpoints(grid, c, range, &s.dist);
        if d == INF {
            let (row, col) = dims.coords(c);
            return Err(BoundError::Unexplorable { row, col });
        }
        s.dmin[i] = d;
        s.key[i] = d;
        sight = sight.max(d);
    }

    // Farthest-point insertion of the terminals; the pigeonhole bound over the first A + 1.
    s.terminals.clear();
    let mut pigeon = u32::MAX;
    let mut max_key = sight;
    while s.terminals.len() < max_terminals {
        // Cells seen from few places first (dead ends): they make the tree's edges long.
        let mut pick: Option<(Cell, u16)> = None;
        for hard_only in [true, false] {
            for c in dims.cells() {
                let i = c.index();
                if s.flags[i] & (NEEDED | TERMINAL) == NEEDED
                    && s.key[i] > 0
                    && pick.is_none_or(|(_, k)| s.key[i] > k)
                    && (!hard_only || s.flags[i] & HARD != 0)
                {
                    pick = Some((c, s.key[i]));
                }
            }
            if pick.is_some() {
                break;
            }
        }
        let Some((x, _)) = pick else {
            break;
        };
        s.flags[x.index()] |= TERMINAL;
        if s.terminals.push(x.0).is_err() {
            break;
        }
        // Only distances below the largest key can lower one, but the pigeonhole pairs of
        // the first A + 1 terminals need them all.
        let pigeon_set = s.terminals.len() <= agents + 1;
        let limit = if pigeon_set { INF } else { max_key };
        grid_bfs(grid, &mut s.dist, &mut s.queue, limit, |push| {
            for_each_viewpoint(grid, x, range, &mut *push)
        });
        lower_keys(grid, range, s, NEEDED | TERMINAL, NEEDED);
        max_key = dims
            .cells()
            .map(|c| c.index())
            .filter(|&i| s.flags[i] & (NEEDED | TERMINAL) == NEEDED)
            .map(|i| s.key[i])
            .max()
            .unwrap_or(0);
        if pigeon_set {
            let dx = s.dmin[x.index()];
            for &t in &s.terminals[..s.terminals.len() - 1] {
                let t = Cell(t);
                let g = to_viewpoints(grid, t, range, &s.dist);
                let pair = u32::from(dx.min(s.dmin[t.index()])) + u32::from(g);
                pigeon = pigeon.min(pair);
            }
        }
    }
    let pigeonhole = if s.terminals.len() > agents {
        pigeon
    } else {
        0
    };

    // Adding a terminal can lower the tree (a cell seen from far apart joins others like a
    // Steiner point), so the tree is taken over prefixes of the insertion order, A + 1 cells
    // and doubling, and the largest kept: each prefix is a valid set.
    let mut tree = 0u64;
    let mut k = (agents + 1).min(s.terminals.len());
    while k > 0 {
        tree = tree.max(spanning_tree(grid, range, k, s));
        if k == s.terminals.len() {
            break;
        }
        k = k.saturating_mul(2).min(s.terminals.len());
    }

    let sight = u32::from(sight);
    let per_agent = tree.div_ceil(agents as u64);
    let rounds = u64::from(sight.max(pigeonhole)).max(per_agent);
    Ok(LowerBound {
        rounds: u32::try_from(rounds).unwrap_or(u32::MAX),
        cost: u64::from(sight).max(tree),
        sight,
        pigeonhole,
        tree,
        terminals: s.terminals.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell<const C: usize>(g: &Grid<C>, r: usize, c: usize) -> Cell {
        g.dims().cell(r, c).unwrap()
    }

    #[test]
    fn a_corridor_needs_its_far_end_in_view() {
        // One agent at the left end of a 1x9 corridor; R = 2. The far cell (1,9) is seen
        // from (1,7) at the nearest, 6 moves away (the ring (1,10) is known from the start).
        let g: Grid<64> = Grid::from_ascii("###########\n#.........#\n###########").unwrap();
        let mut s = BoundScratch::new();
        let b = lower_bound(&g, &[cell(&g, 1, 1)], 2, 64, &mut s).unwrap();
        assert_eq!(b.sight, 6);
        assert_eq!(b.rounds, 6);
        assert_eq!(b.cost, 6);
        // Two agents at both ends: each sees its half; the middle cell (1,5) is 2 from (1,3).
        let b = lower_bound(&g, &[cell(&g, 1, 1), cell(&g, 1, 9)], 2, 64, &mut s).unwrap();
        assert_eq!(b.sight, 2);
        assert_eq!(b.rounds, 2);
        // From the middle, one agent must go both ways: sight 2 each way, pigeonhole 2 + 4;
        // the tree (root to either end, 2 + 2) is weaker here.
        let b = lower_bound(&g, &[cell(&g, 1, 5)], 2, 64, &mut s).unwrap();
        assert_eq!(b.sight, 2);
        assert_eq!(b.pigeonhole, 6);
        assert_eq!(b.rounds, 6);
        assert_eq!(b.tree, 4);
    }

    #[test]
    fn walls_count_and_every_bound_holds_on_a_comb() {
        // A corridor with four teeth; the agent starts at its top-left end. The bottom of the
        // last tooth (4,7) is seen from (2,7) at the nearest: 7 moves. The first two picks are
        // (4,7) and the wall (4,4) (seen from (3,3), 4 moves, or (3,5)), 5 apart in viewpoints:
        // pigeonhole 4 + 5 = 9. A tour that sees everything: down to (3,1) and back, down
        // (3,3) and back, down (3,5) and back, down to (2,7): 19 moves.
        let text = "#########\n#.......#\n#.#.#.#.#\n#.#.#.#.#\n#.#.#.#.#\n#########";
        let g: Grid<64> = Grid::from_ascii(text).unwrap();
        let mut s = BoundScratch::new();
        let b = lower_bound(&g, &[cell(&g, 1, 1)], 2, 64, &mut s).unwrap();
        assert_eq!(b.sight, 7, "{b:?}");
        assert_eq!(b.pigeonhole, 9, "{b:?}");
        assert!(b.rounds >= 9 && b.rounds <= 19, "{b:?}");
        assert!(b.cost >= u64::from(b.rounds) && b.cost <= 19, "{b:?}");
        // Without terminals only the sight bound is left.
        let b0 = lower_bound(&g, &[cell(&g, 1, 1)], 2, 0, &mut s).unwrap();
        assert_eq!((b0.rounds, b0.cost, b0.terminals), (7, 7, 0));
        // One agent per tooth top: each sees its tooth's bottom and walls within 2 moves.
        let starts = [
            cell(&g, 1, 1),
            cell(&g, 1, 3),
            cell(&g, 1, 5),
            cell(&g, 1, 7),
        ];
        let b = lower_bound(&g, &starts, 2, 64, &mut s).unwrap();
        assert_eq!(b.sight, 2, "{b:?}");
        assert_eq!(b.rounds, 2, "{b:?}");
    }

    #[test]
    fn bad_input_is_an_error() {
        let g: Grid<64> = Grid::from_ascii("#####\n#...#\n#####").unwrap();
        let mut s = BoundScratch::new();
        let c = cell(&g, 1, 1);
        assert_eq!(
            lower_bound(&g, &[], 2, 8, &mut s),
            Err(BoundError::NoAgents)
        );
        assert_eq!(
            lower_bound(&g, &[c, c], 2, 8, &mut s),
            Err(BoundError::BadStart { agent: 1 })
        );
        assert_eq!(
            lower_bound(&g, &[cell(&g, 0, 0)], 2, 8, &mut s),
            Err(BoundError::BadStart { agent: 0 })
        );
        assert_eq!(
            lower_bound(&g, &[c], 0, 8, &mut s),
            Err(BoundError::ViewRange)
        );
        let open: Grid<64> = Grid::from_ascii("#.###\n#...#\n#####").unwrap();
        assert_eq!(
            lower_bound(&open, &[c], 2, 8, &mut s),
            Err(BoundError::OpenBorder)
        );
        // A wall block in the middle of solid rock is never seen.
        let hidden: Grid<64> =
            Grid::from_ascii("#######\n#.#####\n#######\n#######\n#######\n#######").unwrap();
        assert_eq!(
            lower_bound(&hidden, &[cell(&hidden, 1, 1)], 1, 8, &mut s),
            Err(BoundError::Unexplorable { row: 1, col: 3 })
        );
    }
}
