//! The central observer: everything the published code reads that no robot has (`[CENTRAL]`,
//! docs/paper2.md §4). It holds the union of every robot's map (the stop rule's coverage and
//! "cells nobody knows"), the ownership map of every robot's region and the initial Voronoi
//! partition. No robot plans on it; only the stop rule and the region reassignment read it.

use super::grid::{AGENT, Dims, UNKNOWN, sensed_cells};
use super::team::{Team, union_into};

/// `[CENTRAL]` state of a p2 run: not a robot's knowledge.
#[derive(Clone, Debug)]
pub(crate) struct CentralObserver {
    dims: Dims,
    /// The union of all maps, ring `Wall`, `Agent` at every robot's cell.
    union: Vec<u8>,
    /// For each cell the lowest index whose region holds it, else its initial owner.
    owner: Vec<i32>,
    /// The initial Voronoi partition (`-1` on the ring).
    initial: Vec<i32>,
    /// Known interior cells of `union`.
    known_interior: usize,
}

impl CentralObserver {
    pub(crate) fn new(dims: Dims, initial: Vec<i32>) -> CentralObserver {
        CentralObserver {
            dims,
            union: vec![UNKNOWN; dims.len()],
            owner: initial.clone(),
            initial,
            known_interior: 0,
        }
    }

    /// Rebuilds the union from every robot's map (after every move).
    pub(crate) fn observe(&mut self, team: &Team) {
        self.union.fill(UNKNOWN);
        union_into(
            &mut self.union,
            self.dims,
            (0..team.n()).map(|k| team.map(k)),
        );
        for &p in &team.pos {
            if let Some(v) = self.union.get_mut(p) {
                *v = AGENT;
            }
        }
        let dims = self.dims;
        self.known_interior = self
            .union
            .iter()
            .enumerate()
            .filter(|&(i, &v)| v != UNKNOWN && !dims.on_ring(i))
            .count();
    }

    /// Updates the union after robot `k`'s move: sensing is the only way a cell becomes
    /// known to some robot (exchanges and merges copy what a robot knows already), so only
    /// the cells `k` sensed from its cell can be new. The same as [`observe`](Self::observe)
    /// after the move, for every read the observer offers.
    pub(crate) fn observe_sensed(&mut self, team: &Team, k: usize) {
        let at = team.pos.get(k).copied().unwrap_or(0);
        let dims = self.dims;
        let (union, known) = (&mut self.union, &mut self.known_interior);
        sensed_cells(&team.truth, dims, at, team.view_range, |c, t| {
            if let Some(v) = union.get_mut(c) {
                if *v == UNKNOWN {
                    *v = t;
                    if !dims.on_ring(c) {
                        *known += 1;
                    }
                }
            }
        });
    }

    /// The stop rule: every interior cell is known to some robot.
    pub(crate) fn complete(&self) -> bool {
        self.known_interior >= self.dims.interior()
    }

    /// Coverage of the union (docs/model.md §1).
    pub(crate) fn coverage(&self) -> f64 {
        let all = self.dims.interior().max(1);
        self.known_interior as f64 / all as f64
    }

    /// No robot knows `x`.
    pub(crate) fn unknown_to_all(&self, x: usize) -> bool {
        self.union.get(x) == Some(&UNKNOWN)
    }

    /// Who owns `x` (the lowest holder, else the initial owner; `-1` for an unheld ring cell).
    pub(crate) fn owner(&self, x: usize) -> i32 {
        self.owner.get(x).copied().unwrap_or(-1)
    }

    /// Recomputes the ownership map from every robot's region.
    pub(crate) fn set_owners(&mut self, team: &Team) {
        for (x, o) in self.owner.iter_mut().enumerate() {
            *o = (0..team.n())
                .find(|&k| team.region(k).get(x) == Some(&true))
                .map_or_else(|| self.initial.get(x).copied().unwrap_or(-1), |k| k as i32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Maze;

    /// Robots walking at random, sensing, exchanging and merging maps as a run does: the
    /// union kept up from what each robot sensed is the one rebuilt from every map.
    #[test]
    fn the_union_kept_up_from_sensing_is_the_rebuilt_one() {
        let (maze, starts) = Maze::generate(15, 0.5, 5, 3).unwrap();
        let dims = Dims { rows: 15, cols: 15 };
        let cells: Vec<usize> = starts.iter().map(|&(r, c)| r * 15 + c).collect();
        let mut team = Team::new(dims, maze.free.clone(), 2, 3, &cells);
        for k in 0..team.n() {
            team.close_ring(k);
        }
        team.broadcast();
        let mut kept = CentralObserver::new(dims, vec![0; dims.len()]);
        kept.observe(&team);
        let mut x = 7u64;
        for step in 0..400 {
            let k = step % team.n();
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let at = team.pos[k];
            let nb = [at + 15, at - 15, at + 1, at - 1][(x >> 33) as usize % 4];
            if maze.free[nb] && !team.pos.contains(&nb) {
                team.pos[k] = nb;
            }
            team.sense(k);
            team.broadcast();
            if step % 7 == 0 {
                team.group_merge(&[k, (k + 1) % team.n()]);
            }
            kept.observe_sensed(&team, k);
            let mut rebuilt = kept.clone();
            rebuilt.observe(&team);
            assert_eq!(kept.known_interior, rebuilt.known_interior, "step {step}");
            for c in 0..dims.len() {
                assert_eq!(
                    kept.unknown_to_all(c),
                    rebuilt.unknown_to_all(c),
                    "cell {c}"
                );
            }
        }
        assert!(kept.coverage() > 0.5, "{}", kept.coverage());
    }
}
