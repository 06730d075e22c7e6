//! Sensing (docs/model.md §2) and the `Unex` count of unexplored cells in view (§5.2).
//!
//! The planner never reads the truth directly: it asks a [`World`] how far each of the eight
//! rays sees, as a range sensor would answer. [`Grid`] is the simulated world.

use core::convert::Infallible;

use crate::grid::{Cell, Dims, Dir, Grid, Terrain};
use crate::map::{AGENT, KNOWN, KnownMapView, WALL};

/// Index of an agent in the team's fixed order.
pub type AgentId = usize;

/// What the planner needs from the world (a simulator, or a robot's sensors and drive).
///
/// Every operation is fallible, as in embedded-hal; a simulated world uses
/// [`Infallible`].
pub trait World {
    /// The error of a failed sensor reading or move.
    type Error;

    /// The number of free cells agent `agent` at `from` sees along `dir` before the first
    /// wall, the edge of the grid, or `range` cells, whichever comes first.
    fn look(&mut self, agent: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, Self::Error>;

    /// Moves agent `agent` one cell from `from` in the orthogonal direction `dir`.
    /// The planner only asks for moves into known-free, unoccupied cells.
    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), Self::Error> {
        let _ = (agent, from, dir);
        Ok(())
    }

    /// Whether what agent `agent` senses in this turn reaches the team now. A message that
    /// does not is delivered one round late, at the start of the agent's next turn. The
    /// default is a perfect link.
    fn delivered(&mut self, agent: AgentId) -> bool {
        let _ = agent;
        true
    }
}

impl<const CELLS: usize> World for Grid<CELLS> {
    type Error = Infallible;

    fn look(&mut self, _agent: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, Infallible> {
        Ok(free_run(self, from, dir, range))
    }
}

impl<W: World + ?Sized> World for &mut W {
    type Error = W::Error;

    fn look(&mut self, agent: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, W::Error> {
        (**self).look(agent, from, dir, range)
    }

    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), W::Error> {
        (**self).drive(agent, from, dir)
    }

    fn delivered(&mut self, agent: AgentId) -> bool {
        (**self).delivered(agent)
    }
}

/// Free cells along a ray of the true grid, as [`World::look`] reports them.
pub fn free_run<const CELLS: usize>(grid: &Grid<CELLS>, from: Cell, dir: Dir, range: u8) -> u8 {
    let dims = grid.dims();
    if from.index() >= dims.len() {
        let mut n = 0;
        while n < range {
            match dims.offset(from, dir, n as usize + 1) {
                Some(c) if grid.terrain(c) == Terrain::Free => n += 1,
                _ => break,
            }
        }
        return n;
    }
    let (inside, delta) = ray(&dims, dims.coords(from), dir, range);
    let mut i = from.index() as isize;
    let mut n = 0;
    for _ in 0..inside {
        i += delta;
        if !grid.is_free(Cell(i as u16)) {
            break;
        }
        n += 1;
    }
    n
}

/// Senses from `at` and merges what is seen into `map`: the own cell is free; along each ray
/// the reported free cells, then the wall that ended the ray if it is inside the grid.
/// A reading larger than the range, or past the edge, is clipped.
pub fn sense<W: World>(
    map: &mut KnownMapView,
    world: &mut W,
    agent: AgentId,
    at: Cell,
    range: u8,
) -> Result<(), W::Error> {
    let dims = map.dims();
    if at.index() >= dims.len() {
        return sense_by_offsets(map, world, agent, at, range);
    }
    let (r, c) = dims.coords(at);
    map.learn_sensed(at, Terrain::Free);
    for dir in Dir::RAYS {
        let seen = world.look(agent, at, dir, range)?.min(range);
        // The reported free cells while inside the grid, then the wall that ended the ray if
        // it is inside.
        let (inside, delta) = ray(&dims, (r, c), dir, range);
        let free = usize::from(seen).min(inside);
        let mut i = at.index() as isize;
        for _ in 0..free {
            i += delta;
            map.learn_sensed(Cell(i as u16), Terrain::Free);
        }
        if seen < range && usize::from(seen) < inside {
            map.learn_sensed(Cell((i + delta) as u16), Terrain::Wall);
        }
    }
    Ok(())
}

/// [`sense`] step by step with [`Dims::offset`] (for a cell outside the map).
fn sense_by_offsets<W: World>(
    map: &mut KnownMapView,
    world: &mut W,
    agent: AgentId,
    at: Cell,
    range: u8,
) -> Result<(), W::Error> {
    let dims = map.dims();
    map.learn(at, Terrain::Free);
    for dir in Dir::RAYS {
        let seen = world.look(agent, at, dir, range)?.min(range);
        let mut k = 1usize;
        while k <= seen as usize {
            match dims.offset(at, dir, k) {
                Some(c) => {
                    map.learn(c, Terrain::Free);
                }
                None => break,
            }
            k += 1;
        }
        if k == seen as usize + 1 && seen < range {
            if let Some(c) = dims.offset(at, dir, k) {
                map.learn(c, Terrain::Wall);
            }
        }
    }
    Ok(())
}

/// How many steps `k = 1, 2, ...` along `dir` from `(r, c)` stay inside a `rows x cols`
/// grid, at most `range`; and the index offset of one step.
#[inline]
fn ray(dims: &Dims, (r, c): (usize, usize), dir: Dir, range: u8) -> (usize, isize) {
    let (dr, dc) = dir.delta();
    let mut k = usize::from(range);
    match dr {
        -1 => k = k.min(r),
        1 => k = k.min(dims.rows().saturating_sub(r + 1)),
        _ => {}
    }
    match dc {
        -1 => k = k.min(c),
        1 => k = k.min(dims.cols().saturating_sub(c + 1)),
        _ => {}
    }
    (k, isize::from(dr) * dims.cols() as isize + isize::from(dc))
}

/// `Unex(x)`: unknown cells the eight rays reach from `x` on the known map, steps `1..=range`
/// inside the grid; a ray ends (without counting) at a known wall or an agent's cell.
pub fn unex(map: &KnownMapView, x: Cell, range: u8) -> u32 {
    let dims: Dims = map.dims();
    if x.index() >= dims.len() {
        return unex_by_offsets(map, x, range);
    }
    let flags = map.flag_slice();
    let i0 = x.index();
    if map.ring_closed() && flags.get(i0).is_some_and(|&f| f & WALL == 0) {
        // `x` is not a wall, so it is not on the ring, which is all wall: every ray meets a
        // wall before it could leave the grid, and needs no edge checks.
        let cols = dims.cols();
        let deltas = [
            cols.wrapping_neg(),
            cols,
            usize::MAX,
            1,
            cols.wrapping_neg().wrapping_sub(1),
            cols.wrapping_neg().wrapping_add(1),
            cols.wrapping_sub(1),
            cols.wrapping_add(1),
        ];
        // The paper's ranges with the steps unrolled (a fixed trip count per ray).
        return match range {
            1 => rays_closed::<1>(flags, i0, &deltas),
            2 => rays_closed::<2>(flags, i0, &deltas),
            3 => rays_closed::<3>(flags, i0, &deltas),
            _ => rays_closed_steps(flags, i0, &deltas, usize::from(range)),
        };
    }
    let at = dims.coords(x);
    let mut count = 0;
    for dir in Dir::RAYS {
        let (steps, delta) = ray(&dims, at, dir, range);
        let mut i = x.index() as isize;
        for _ in 0..steps {
            i += delta;
            let f = flags.get(i as usize).copied().unwrap_or(WALL);
            if f & (WALL | AGENT) != 0 {
                break;
            }
            if f & KNOWN == 0 {
                count += 1;
            }
        }
    }
    count
}

/// [`unex`]'s count on a closed ring from interior cell index `i0`, `R` steps along each of
/// the eight index offsets `deltas`: [`rays_closed_steps`] with a trip count fixed at
/// compile time, so that the steps unroll.
#[inline(always)]
fn rays_closed<const R: usize>(flags: &[u8], i0: usize, deltas: &[usize; 8]) -> u32 {
    rays_closed_steps(flags, i0, deltas, R)
}

/// [`unex`]'s count on a closed ring from interior cell index `i0`, `steps` steps along each
/// of the eight index offsets `deltas`. A step that leaves the slice reads as a wall.
#[inline(always)]
fn rays_closed_steps(flags: &[u8], i0: usize, deltas: &[usize; 8], steps: usize) -> u32 {
    let mut count = 0;
    for &delta in deltas {
        let mut i = i0;
        for _ in 0..steps {
            i = i.wrapping_add(delta);
            let f = flags.get(i).copied().unwrap_or(WALL);
            if f & (WALL | AGENT) != 0 {
                break;
            }
            count += u32::from(f & KNOWN == 0);
        }
    }
    count
}

/// [`unex`] step by step with [`Dims::offset`] (for a cell outside the map).
fn unex_by_offsets(map: &KnownMapView, x: Cell, range: u8) -> u32 {
    let dims: Dims = map.dims();
    let mut count = 0;
    for dir in Dir::RAYS {
        for k in 1..=range as usize {
            let Some(c) = dims.offset(x, dir, k) else {
                break;
            };
            if map.is_wall(c) || map.is_occupied(c) {
                break;
            }
            if map.is_unknown(c) {
                count += 1;
            }
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Knowledge;
    use crate::map::KnownMap;

    fn grid() -> Grid<49> {
        Grid::from_ascii("#######\n#.....#\n#.#...#\n#.....#\n#...#.#\n#.....#\n#######").unwrap()
    }

    #[test]
    fn rays_stop_at_walls_and_diagonals_skip_sides() {
        let mut g = grid();
        let d = g.dims();
        let mut m: KnownMap<49> = KnownMap::new(d).unwrap();
        let at = d.cell(1, 1).unwrap();
        sense(&mut m, &mut g, 0, at, 2).unwrap();
        // SE ray: (2,2) is a wall, seen, and ends the ray.
        assert_eq!(m.knowledge(d.cell(2, 2).unwrap()), Knowledge::Wall);
        assert_eq!(m.knowledge(d.cell(3, 3).unwrap()), Knowledge::Unknown);
        // S ray sees (2,1), (3,1); E ray sees (1,2), (1,3).
        for (r, c) in [(2, 1), (3, 1), (1, 2), (1, 3)] {
            assert_eq!(m.knowledge(d.cell(r, c).unwrap()), Knowledge::Free);
        }
        assert_eq!(m.knowledge(d.cell(4, 1).unwrap()), Knowledge::Unknown);
        assert_eq!(m.knowledge(d.cell(1, 4).unwrap()), Knowledge::Unknown);
    }

    #[test]
    fn unex_on_a_closed_ring_is_the_step_by_step_count() {
        // The unrolled rays (ranges 1 to 3) and the loop (4, 5) against the count step by
        // step with offsets, at every cell of a map part known, part unknown, with agents,
        // for ranges 0 to 5.
        let g = grid();
        let d = g.dims();
        let mut m: KnownMap<49> = KnownMap::new(d).unwrap();
        for (k, c) in d.cells().enumerate() {
            if k % 3 != 1 {
                m.learn(c, g.terrain(c));
            }
        }
        m.set_occupied(d.cell(3, 3).unwrap(), true);
        m.set_occupied(d.cell(1, 4).unwrap(), true);
        assert!(m.ring_closed());
        let mut seen = 0;
        for range in 0..=5 {
            for c in d.cells() {
                let n = unex(&m, c, range);
                assert_eq!(n, unex_by_offsets(&m, c, range), "cell {c:?} range {range}");
                seen += n;
            }
        }
        assert!(seen > 100);
    }

    #[test]
    fn sensing_learns_as_learn_does() {
        // Sensing from every free cell of a grid with ranges 1 to 3 gives the map that
        // learning the same cells one by one gives: knowledge, unknown count, ring.
        let mut g = grid();
        let d = g.dims();
        for range in 1..=3 {
            let free: heapless::Vec<Cell, 49> = d
                .cells()
                .filter(|&c| g.terrain(c) == Terrain::Free)
                .collect();
            for at in free {
                let mut sensed: KnownMap<49> = KnownMap::new(d).unwrap();
                sense(&mut sensed, &mut g, 0, at, range).unwrap();
                let mut learned: KnownMap<49> = KnownMap::new(d).unwrap();
                for c in d.cells() {
                    if sensed.knowledge(c) != Knowledge::Unknown {
                        learned.learn(c, g.terrain(c));
                    }
                }
                assert_eq!(sensed.unknown_count(), learned.unknown_count());
                assert_eq!(sensed.ring_closed(), learned.ring_closed());
                assert!(sensed.unknown_count() < d.interior_len());
            }
        }
        // A world that reports every ray free to its end: the ring cells it reports are
        // known walls learned free, which opens the ring; the interior cells seen are counted
        // once each.
        struct AllFree;
        impl World for AllFree {
            type Error = Infallible;
            fn look(&mut self, _: AgentId, _: Cell, _: Dir, range: u8) -> Result<u8, Infallible> {
                Ok(range)
            }
        }
        let mut m: KnownMap<49> = KnownMap::new(d).unwrap();
        sense(&mut m, &mut AllFree, 0, d.cell(3, 3).unwrap(), 2).unwrap();
        assert!(m.ring_closed());
        assert_eq!(m.unknown_count(), d.interior_len() - 17);
        sense(&mut m, &mut AllFree, 0, d.cell(1, 1).unwrap(), 2).unwrap();
        assert!(!m.ring_closed());
        assert_eq!(m.knowledge(d.cell(0, 1).unwrap()), Knowledge::Free);
    }

    #[test]
    fn unex_counts_unknown_and_stops_at_agents() {
        let d = grid().dims();
        let mut m: KnownMap<49> = KnownMap::new(d).unwrap();
        let x = d.cell(3, 3).unwrap();
        // All 16 ray cells are interior and unknown.
        assert_eq!(unex(&m, x, 2), 16);
        m.set_occupied(d.cell(2, 3).unwrap(), true);
        assert_eq!(unex(&m, x, 2), 14);
        m.learn(d.cell(4, 3).unwrap(), Terrain::Free);
        assert_eq!(unex(&m, x, 2), 13);
    }
}
