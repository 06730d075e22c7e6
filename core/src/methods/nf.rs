//! `nf` — nearest frontier (Yamauchi 1998), docs/model.md §5.3.
//!
//! Each agent in order keeps its goal, or takes the first unknown cell (row-major) at the
//! smallest finite distance. Path: rule LEX.

use core::ops::Range;

use crate::grid::Cell;
use crate::map::KnownMapView;
use crate::methods::{Method, MethodKind, Properties};
use crate::search::{BfsView, Blocking, Layout, PathRule};
use crate::team::TeamView;

/// Nearest frontier.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Nf;

/// The nearest cells that `accept` takes, as [`nearest`] finds them.
#[derive(Clone, Debug)]
pub(crate) struct Nearest {
    /// The first of them in row-major order.
    pub first: Cell,
    /// How many there are.
    pub count: usize,
    /// Their distance.
    pub distance: u16,
    /// Where the cells at their distance are in the search's [`Bfs::reached`] order.
    pub level: Range<usize>,
}

/// Searches from `at` (on the planning grid per `blocking`) only as far as the smallest finite
/// distance of a cell that `accept` takes; `bfs` then holds the distances up to it. The same
/// cells, first and count as scanning every cell of the map in row-major order after a full
/// search, since every cell at that distance has been reached.
pub(crate) fn nearest<S: Layout>(
    map: &KnownMapView,
    bfs: &mut BfsView<'_, S>,
    at: Cell,
    blocking: Blocking,
    accept: impl Fn(Cell) -> bool,
) -> Option<Nearest> {
    let (distance, level) = bfs.run_nearest(map, at, blocking, &accept)?;
    let mut first: Option<Cell> = None;
    let mut count = 0;
    for c in bfs.reached(level.clone()).filter(|&c| accept(c)) {
        count += 1;
        if first.is_none_or(|f| c < f) {
            first = Some(c);
        }
    }
    first.map(|first| Nearest {
        first,
        count,
        distance,
        level,
    })
}

/// What nf declares about itself.
const PROPERTIES: Properties = Properties::builtin(MethodKind::Nf)
    .with_order(true)
    .with_path_rule(PathRule::Lex)
    .with_zones(true);

impl<const AGENTS: usize, S: Layout> Method<AGENTS, S> for Nf {
    fn properties(&self) -> Properties {
        PROPERTIES
    }

    fn assign(&mut self, team: &mut TeamView<AGENTS>, bfs: &mut BfsView<'_, S>, initial: bool) {
        if team.map().unknown_count() == 0 {
            return;
        }
        for i in 0..team.len() {
            if !team.is_active(i) || !team.is_planned(i) || team.keeps_goal(i, initial) {
                continue;
            }
            let at = team.position(i);
            let map = team.map();
            // A robot's zone (decentralized runs only) first, while it has cells to choose.
            let zoned = || {
                nearest(map, bfs, at, Blocking::Agents, |c| {
                    map.is_unknown(c) && team.in_zone(i, c)
                })
            };
            let goal = team
                .is_zoned(i)
                .then(zoned)
                .flatten()
                .or_else(|| nearest(map, bfs, at, Blocking::Agents, |c| map.is_unknown(c)))
                .map_or(at, |n| n.first);
            team.set_goal(i, goal);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::Bfs;
    use crate::team::Team;
    use crate::team::team_from_ascii;

    fn goals(text: &str, initial: bool, set: &[(usize, (usize, usize))]) -> [(usize, usize); 2] {
        let mut team: Team<64, 2> = team_from_ascii(text, 1);
        let d = team.dims();
        for &(i, (r, c)) in set {
            team.set_goal(i, d.cell(r, c).unwrap());
        }
        let mut bfs: Bfs<64> = Bfs::new();
        Method::<2>::assign(&mut Nf, &mut team, &mut bfs.view(), initial);
        let g = team.goals();
        [d.coords(g[0]), d.coords(*g.get(1).unwrap_or(&g[0]))]
    }

    #[test]
    fn first_nearest_in_row_major_order() {
        // (1,1) and (1,5) are both 2 away; row-major order takes (1,1).
        assert_eq!(goals("#######\n#?.0.?#\n#######", true, &[])[0], (1, 1));
    }

    #[test]
    fn keeps_an_unknown_goal_except_initially() {
        let t = "#######\n#?.0.?#\n#######";
        assert_eq!(goals(t, false, &[(0, (1, 5))])[0], (1, 5));
        assert_eq!(goals(t, true, &[(0, (1, 5))])[0], (1, 1));
        // A goal that became known is reassigned.
        assert_eq!(goals(t, false, &[(0, (1, 4))])[0], (1, 1));
    }

    #[test]
    fn other_agents_block_and_nowhere_means_own_cell() {
        // Agent 1 stands between agent 0 and the only unknown cell.
        assert_eq!(
            goals("#######\n#0.1.?#\n#######", true, &[]),
            [(1, 1), (1, 5)]
        );
        // An unknown cell behind a known wall is unreachable.
        assert_eq!(goals("#######\n#?#0..#\n#######", true, &[])[0], (1, 3));
    }
}
