//! `nf` — nearest frontier (Yamauchi 1998), docs/model.md §5.3.
//!
//! Each agent in order keeps its goal, or takes the first unknown cell (row-major) at the
//! smallest finite distance. Path: rule LEX.

use crate::grid::Cell;
use crate::methods::{Method, MethodKind, goal_step};
use crate::search::{Bfs, Blocking, INF, PathRule};
use crate::sense::AgentId;
use crate::team::Team;

/// Nearest frontier.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Nf;

/// The first unknown cell in row-major order at the smallest finite distance of the last
/// search in `bfs`, accepted by `allowed`.
pub(crate) fn nearest_unknown<const CELLS: usize, const AGENTS: usize>(
    team: &Team<CELLS, AGENTS>,
    bfs: &Bfs<CELLS>,
    mut allowed: impl FnMut(Cell) -> bool,
) -> Option<(Cell, u16, usize)> {
    let dist = bfs.dist();
    let mut best: Option<(Cell, u16, usize)> = None;
    for c in team.map().unknown_cells() {
        let d = dist[c.index()];
        if d == INF || !allowed(c) {
            continue;
        }
        match &mut best {
            Some((_, bd, n)) if d == *bd => *n += 1,
            Some((_, bd, _)) if d > *bd => {}
            _ => best = Some((c, d, 1)),
        }
    }
    best
}

impl<const CELLS: usize, const AGENTS: usize> Method<CELLS, AGENTS> for Nf {
    fn kind(&self) -> MethodKind {
        MethodKind::Nf
    }

    fn assign(&mut self, team: &mut Team<CELLS, AGENTS>, bfs: &mut Bfs<CELLS>, initial: bool) {
        if team.map().unknown_count() == 0 {
            return;
        }
        for i in 0..team.len() {
            if !team.is_active(i) || team.keeps_goal(i, initial) {
                continue;
            }
            let at = team.position(i);
            bfs.run(team.map(), at, Blocking::Agents, None);
            let goal = nearest_unknown(team, bfs, |_| true).map_or(at, |(c, _, _)| c);
            team.set_goal(i, goal);
        }
    }

    fn next_cell(
        &mut self,
        team: &Team<CELLS, AGENTS>,
        agent: AgentId,
        bfs: &mut Bfs<CELLS>,
    ) -> Option<Cell> {
        goal_step(team, agent, bfs, PathRule::Lex)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::team::team_from_ascii;

    fn goals(text: &str, initial: bool, set: &[(usize, (usize, usize))]) -> [(usize, usize); 2] {
        let mut team: Team<64, 2> = team_from_ascii(text, 1);
        let d = team.dims();
        for &(i, (r, c)) in set {
            team.set_goal(i, d.cell(r, c).unwrap());
        }
        let mut bfs = Bfs::new();
        Method::<64, 2>::assign(&mut Nf, &mut team, &mut bfs, initial);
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
