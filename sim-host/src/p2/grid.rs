//! The p2 model's grid: a robot's map as one byte per cell (`Unknown`, `Free`, `Wall`,
//! `Agent`), sensing (docs/model.md §2) and `Unex` (§5) on it, and the breadth-first searches
//! and path rules (SNEW, LEX, random ties) the methods plan with (docs/paper2.md §6).
//!
//! The core's `KnownMap` has no "an agent stands here as far as I know" value that a merge
//! copies, which is what this model's maps carry, so the p2 model keeps its own byte maps.

use mazeswarm_core::util::below;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Not known.
pub(crate) const UNKNOWN: u8 = 0;
/// Known free.
pub(crate) const FREE: u8 = 1;
/// Known wall.
pub(crate) const WALL: u8 = 2;
/// "An agent stands here, as far as this map knows": known free, blocked for planning.
pub(crate) const AGENT: u8 = 3;

/// Distance of an unreached cell.
pub(crate) const INF: u32 = u32::MAX;

/// Compass steps as (row, column) deltas.
pub(crate) const S: (isize, isize) = (1, 0);
pub(crate) const N: (isize, isize) = (-1, 0);
pub(crate) const E: (isize, isize) = (0, 1);
pub(crate) const W: (isize, isize) = (0, -1);
/// Rule SNEW's order.
pub(crate) const SNEW: [(isize, isize); 4] = [S, N, E, W];
/// Rule LEX: the neighbour with the smallest (row, column) first.
pub(crate) const LEX: [(isize, isize); 4] = [N, W, E, S];
/// The eight rays of sensing.
const RAYS: [(isize, isize); 8] = [N, S, W, E, (-1, -1), (-1, 1), (1, -1), (1, 1)];

/// Rows and columns of the grid; cells are row-major indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Dims {
    pub(crate) rows: usize,
    pub(crate) cols: usize,
}

impl Dims {
    pub(crate) fn len(self) -> usize {
        self.rows * self.cols
    }

    pub(crate) fn rc(self, i: usize) -> (usize, usize) {
        (i / self.cols, i % self.cols)
    }

    /// The cell `k` steps from `i` in direction `d`, if inside the grid.
    pub(crate) fn offset(self, i: usize, d: (isize, isize), k: isize) -> Option<usize> {
        let (r, c) = self.rc(i);
        let (r, c) = (r as isize + d.0 * k, c as isize + d.1 * k);
        if r < 0 || c < 0 || r >= self.rows as isize || c >= self.cols as isize {
            None
        } else {
            Some(r as usize * self.cols + c as usize)
        }
    }

    pub(crate) fn manhattan(self, a: usize, b: usize) -> usize {
        let ((ra, ca), (rb, cb)) = (self.rc(a), self.rc(b));
        ra.abs_diff(rb) + ca.abs_diff(cb)
    }

    pub(crate) fn on_ring(self, i: usize) -> bool {
        let (r, c) = self.rc(i);
        r == 0 || c == 0 || r + 1 == self.rows || c + 1 == self.cols
    }

    /// Cells of the interior (the grid without its ring).
    pub(crate) fn interior(self) -> usize {
        self.rows.saturating_sub(2) * self.cols.saturating_sub(2)
    }
}

/// Senses from `at` on `map` (docs/model.md §2: own cell, eight rays of `range` steps, a
/// wall ends a ray), then turns every `Agent` mark of the map into `Free`.
pub(crate) fn sense(map: &mut [u8], truth: &[bool], dims: Dims, at: usize, range: u8) {
    sensed_cells(truth, dims, at, range, |c, t| {
        if let Some(m) = map.get_mut(c) {
            *m = t;
        }
    });
    for m in map.iter_mut() {
        *m = if *m == AGENT { FREE } else { *m };
    }
}

/// The cells a robot at `at` senses (its own, then the eight rays of `range` steps, a wall
/// ending a ray), each with its true value (`Free` or `Wall`).
pub(crate) fn sensed_cells(
    truth: &[bool],
    dims: Dims,
    at: usize,
    range: u8,
    mut f: impl FnMut(usize, u8),
) {
    let truth_of = |i: usize| {
        if truth.get(i).copied().unwrap_or(false) {
            FREE
        } else {
            WALL
        }
    };
    f(at, FREE);
    for d in RAYS {
        for k in 1..=isize::from(range) {
            let Some(c) = dims.offset(at, d, k) else {
                break;
            };
            let t = truth_of(c);
            f(c, t);
            if t == WALL {
                break;
            }
        }
    }
}

/// `Unex(x)`: unknown cells the eight rays reach from `x`, `range` steps inside the grid; a
/// known wall or an `Agent` mark ends a ray uncounted.
pub(crate) fn unex(map: &[u8], dims: Dims, x: usize, range: u8) -> u32 {
    let mut n = 0;
    for d in RAYS {
        for k in 1..=isize::from(range) {
            let Some(c) = dims.offset(x, d, k) else {
                break;
            };
            match map.get(c).copied().unwrap_or(WALL) {
                WALL | AGENT => break,
                UNKNOWN => n += 1,
                _ => {}
            }
        }
    }
    n
}

/// Reusable scratch for the searches.
#[derive(Debug, Default, Clone)]
pub(crate) struct Search {
    pub(crate) dist: Vec<u32>,
    queue: Vec<usize>,
    path: Vec<usize>,
    cands: Vec<usize>,
}

impl Search {
    /// Breadth-first distances from `from` over the cells for which `pass` holds (the start
    /// whatever it holds), 4-connected.
    pub(crate) fn bfs(&mut self, dims: Dims, from: usize, pass: impl Fn(usize) -> bool) {
        self.bfs_until(dims, from, pass, |_| false);
    }

    /// As [`bfs`](Self::bfs), but stops as soon as every cell up to the distance of the
    /// nearest cell for which `target` holds has its distance (cells farther away may be
    /// unreached or reached); returns that distance ([`INF`] if no target was reached, the
    /// search then complete). Distances up to it, and so every shortest path to a target at
    /// that distance, are those of the complete search.
    pub(crate) fn bfs_until(
        &mut self,
        dims: Dims,
        from: usize,
        pass: impl Fn(usize) -> bool,
        target: impl Fn(usize) -> bool,
    ) -> u32 {
        let (rows, cols) = (dims.rows, dims.cols);
        self.dist.clear();
        self.dist.resize(dims.len(), INF);
        self.queue.clear();
        let mut found = INF;
        if let Some(d) = self.dist.get_mut(from) {
            *d = 0;
            self.queue.push(from);
            if target(from) {
                found = 0;
            }
        }
        let mut head = 0;
        while let Some(&c) = self.queue.get(head) {
            let dc = self.dist.get(c).copied().unwrap_or(INF);
            if dc >= found {
                break;
            }
            head += 1;
            let (r, col) = (c / cols, c % cols);
            // SNEW order.
            let nbs = [
                (r + 1 < rows).then(|| c + cols),
                (r > 0).then(|| c.wrapping_sub(cols)),
                (col + 1 < cols).then(|| c + 1),
                (col > 0).then(|| c.wrapping_sub(1)),
            ];
            for nb in nbs.into_iter().flatten() {
                if let Some(x) = self.dist.get_mut(nb) {
                    if *x == INF && pass(nb) {
                        *x = dc + 1;
                        self.queue.push(nb);
                        if found == INF && target(nb) {
                            found = dc + 1;
                        }
                    }
                }
            }
        }
        found
    }

    /// Distance of `c` from the last search's start.
    pub(crate) fn at(&self, c: usize) -> u32 {
        self.dist.get(c).copied().unwrap_or(INF)
    }

    /// The path from the last search's start to `goal`, walking back from the goal to the
    /// first neighbour in `order` one step closer; empty if `goal` was not reached.
    pub(crate) fn path(&mut self, dims: Dims, goal: usize, order: &[(isize, isize)]) -> &[usize] {
        self.walk_back(dims, goal, |cands: &[usize]| cands.first().copied(), order)
    }

    /// As [`path`](Self::path), each step back chosen uniformly among the neighbours one step
    /// closer (the published A*'s hash-order ties, docs/model.md §5 cu_mnm).
    pub(crate) fn random_path(
        &mut self,
        dims: Dims,
        goal: usize,
        rng: &mut Xoshiro256PlusPlus,
    ) -> &[usize] {
        self.walk_back(
            dims,
            goal,
            |cands: &[usize]| {
                let k = below(rng, cands.len() as u32) as usize;
                cands.get(k).copied()
            },
            &SNEW,
        )
    }

    fn walk_back(
        &mut self,
        dims: Dims,
        goal: usize,
        mut pick: impl FnMut(&[usize]) -> Option<usize>,
        order: &[(isize, isize)],
    ) -> &[usize] {
        self.path.clear();
        let mut d = self.at(goal);
        if d == INF {
            return &self.path;
        }
        self.path.push(goal);
        let mut c = goal;
        while d > 0 {
            self.cands.clear();
            for &o in order {
                if let Some(nb) = dims.offset(c, o, 1) {
                    if self.dist.get(nb) == Some(&(d - 1)) {
                        self.cands.push(nb);
                    }
                }
            }
            let Some(next) = pick(&self.cands) else {
                self.path.clear();
                return &self.path;
            };
            self.path.push(next);
            c = next;
            d -= 1;
        }
        self.path.reverse();
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> (Dims, Vec<bool>) {
        let dims = Dims {
            rows: rows.len(),
            cols: rows.first().map_or(0, |r| r.len()),
        };
        (
            dims,
            rows.iter()
                .flat_map(|r| r.bytes().map(|b| b == b'.'))
                .collect(),
        )
    }

    #[test]
    fn sensing_stops_at_walls_and_clears_agent_marks() {
        let (dims, truth) = grid(&["#######", "#.....#", "#.#...#", "#.....#", "#######"]);
        let mut map = vec![UNKNOWN; dims.len()];
        map[dims.cols * 3 + 5] = AGENT;
        // At (1, 1): south sees (2,1) and (3,1); east sees (1,2), (1,3); the SE diagonal hits
        // the wall at (2,2) and stops there.
        sense(&mut map, &truth, dims, dims.cols + 1, 2);
        assert_eq!(map[dims.cols * 2 + 2], WALL);
        assert_eq!(map[dims.cols * 3 + 3], UNKNOWN);
        assert_eq!(map[dims.cols + 3], FREE);
        assert_eq!(map[dims.cols + 4], UNKNOWN);
        assert_eq!(map[dims.cols * 3 + 1], FREE);
        assert_eq!(map[dims.cols * 3 + 5], FREE, "agent marks become free");
    }

    #[test]
    fn unex_counts_unknown_and_stops_at_agents() {
        let dims = Dims { rows: 5, cols: 5 };
        let mut map = vec![UNKNOWN; 25];
        let x = 12;
        assert_eq!(unex(&map, dims, x, 2), 16);
        map[7] = AGENT; // north neighbour: ends the N ray uncounted
        assert_eq!(unex(&map, dims, x, 2), 14);
        map[13] = FREE; // known free: not counted, the ray goes on
        assert_eq!(unex(&map, dims, x, 2), 13);
    }

    #[test]
    fn path_rules_break_ties_in_their_order() {
        let dims = Dims { rows: 5, cols: 5 };
        let mut s = Search::default();
        // From (3,1) to (1,3): walking back from the goal, S (2,3) and W (1,2) are both one
        // step closer; SNEW takes S, LEX the smaller (row, column), W.
        s.bfs(dims, 16, |_| true);
        assert_eq!(s.path(dims, 8, &SNEW), [16, 17, 18, 13, 8]);
        assert_eq!(s.path(dims, 8, &LEX), [16, 11, 6, 7, 8]);
        assert_eq!(s.path(dims, 16, &SNEW), [16]);
        // A blocked goal: no path.
        s.bfs(dims, 16, |c| c != 8);
        assert!(s.path(dims, 8, &SNEW).is_empty());
    }

    #[test]
    fn a_search_stopped_at_the_nearest_target_agrees_with_the_complete_one() {
        let dims = Dims { rows: 9, cols: 11 };
        let (mut full, mut early) = (Search::default(), Search::default());
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut stopped_early = 0;
        for _ in 0..200 {
            let open: Vec<bool> = (0..dims.len()).map(|_| next() % 4 != 0).collect();
            let targets: Vec<bool> = (0..dims.len()).map(|_| next() % 13 == 0).collect();
            let from = (next() % dims.len() as u64) as usize;
            let pass = |c: usize| open[c];
            full.bfs(dims, from, pass);
            let d = early.bfs_until(dims, from, pass, |c| targets[c]);
            let nearest = (0..dims.len())
                .filter(|&c| targets[c])
                .map(|c| full.at(c))
                .min()
                .unwrap_or(INF);
            assert_eq!(d, nearest);
            for c in 0..dims.len() {
                if full.at(c) <= d {
                    assert_eq!(early.at(c), full.at(c), "cell {c}");
                } else {
                    assert!(early.at(c) == INF || early.at(c) == full.at(c));
                }
            }
            if early.dist.iter().filter(|&&v| v != INF).count()
                < full.dist.iter().filter(|&&v| v != INF).count()
            {
                stopped_early += 1;
            }
        }
        assert!(stopped_early > 50, "{stopped_early}");
    }
}
