//! `flood_fill` — the flood-fill baseline (docs/model.md §5.7).
//!
//! Every round each agent takes the first unknown cell at its smallest distance with agents
//! not blocking (the first unknown cell if none is reachable). Path: rule NSWE.

use crate::methods::nf::nearest;
use crate::methods::{Method, MethodKind, Properties};
use crate::search::{BfsView, Blocking, Layout, PathRule};
use crate::team::TeamView;

/// The flood-fill baseline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FloodFill;

/// What flood_fill declares about itself.
const PROPERTIES: Properties = Properties::builtin(MethodKind::FloodFill)
    .with_order(true)
    .with_path_rule(PathRule::Nswe);

impl<const AGENTS: usize, S: Layout> Method<AGENTS, S> for FloodFill {
    fn properties(&self) -> Properties {
        PROPERTIES
    }

    fn assign(&mut self, team: &mut TeamView<AGENTS>, bfs: &mut BfsView<'_, S>, _initial: bool) {
        if team.map().unknown_count() == 0 {
            return;
        }
        for i in 0..team.len() {
            if !team.is_active(i) || !team.is_planned(i) {
                continue;
            }
            let map = team.map();
            // The first unknown cell in row-major order at the smallest distance; the first
            // unknown cell of all if none is reachable.
            let goal = match nearest(map, bfs, team.position(i), Blocking::NoAgents, |c| {
                map.is_unknown(c)
            }) {
                Some(n) => n.first,
                None => match map.unknown_cells().next() {
                    Some(c) => c,
                    None => continue,
                },
            };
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

    fn goals(text: &str) -> heapless::Vec<(usize, usize), 2> {
        let mut team: Team<64, 2> = team_from_ascii(text, 2);
        Method::<2>::assign(
            &mut FloodFill,
            &mut team,
            &mut Bfs::<64>::new().view(),
            false,
        );
        let d = team.dims();
        team.goals().iter().map(|&g| d.coords(g)).collect()
    }

    #[test]
    fn agents_do_not_block_the_cost() {
        // Agent 1 stands in the corridor; agent 0 still targets (1,5).
        assert_eq!(&goals("#######\n#0.1.?#\n#######")[..], &[(1, 5), (1, 5)]);
    }

    #[test]
    fn nothing_reachable_takes_the_first_unknown_cell() {
        assert_eq!(
            &goals("########\n#0#..?.#\n##?#####\n########")[..],
            &[(1, 5)]
        );
    }
}
