//! `cu_new` — the paper's method, New-CU-DIFFGOAL-PATH (docs/model.md §5.8).
//!
//! Among the nearest cells still free to be chosen, an agent takes the one with the best
//! normalised sum of Manhattan distances to the whole team plus `lambda` times the unexplored
//! cells seen along the rule-SNEW path to it. Agents do not share goals while there are at
//! least as many unknown cells as agents. Path: rule SNEW.

use heapless::Vec;

use crate::grid::Cell;
use crate::methods::nf::nearest;
use crate::methods::{Method, MethodKind, Properties};
use crate::search::{BfsView, Blocking, Layout, PathRule};
use crate::sense::{AgentId, unex};
use crate::team::TeamView;
use crate::util::first_n;

/// The paper's lambda.
pub const DEFAULT_LAMBDA: f64 = 0.2;

/// The paper's cost-utility method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CuNew {
    lambda: f64,
}

impl Default for CuNew {
    fn default() -> Self {
        CuNew::new(DEFAULT_LAMBDA)
    }
}

impl CuNew {
    /// cu_new with the given lambda.
    pub const fn new(lambda: f64) -> Self {
        CuNew { lambda }
    }

    /// The lambda in use.
    pub const fn lambda(&self) -> f64 {
        self.lambda
    }

    /// `choose(agent, R)`: searches from the agent only as far as the nearest cells of R;
    /// `reserved` are the cells not in R.
    fn choose<const AGENTS: usize, S: Layout>(
        &self,
        team: &TeamView<AGENTS>,
        agent: AgentId,
        bfs: &mut BfsView<'_, S>,
        reserved: &[Cell],
    ) -> Cell {
        let at = team.position(agent);
        let map = team.map();
        // On a robot's own map (decentralized runs only): first the cells no teammate is
        // presumed to have seen, while any is reachable (docs/decentralized.md §14) ...
        let fresh = map.presumed_count() > 0
            && nearest(map, bfs, at, Blocking::Agents, |c| {
                map.is_unknown(c) && !reserved.contains(&c) && !map.is_presumed_seen(c)
            })
            .is_some();
        let free_to_take = |c: Cell| {
            map.is_unknown(c) && !reserved.contains(&c) && !(fresh && map.is_presumed_seen(c))
        };
        // ... and among them the robot's zone first, while it has cells to choose.
        let zoned = team.is_zoned(agent)
            && nearest(map, bfs, at, Blocking::Agents, |c| {
                free_to_take(c) && team.in_zone(agent, c)
            })
            .is_some();
        let in_r = |c: Cell| free_to_take(c) && (!zoned || team.in_zone(agent, c));
        let Some(near) = nearest(map, bfs, at, Blocking::Agents, in_r) else {
            return at;
        };
        if near.count == 1 {
            return near.first;
        }
        let dims = team.dims();
        let range = team.view_range();
        let nearest = || bfs.reached(near.level.clone()).filter(|&c| in_r(c));
        // The team's coordinates, once: Manhattan distances without a division per agent.
        let team_rc: Vec<(u16, u16), AGENTS> = first_n(team.active_positions().map(|p| {
            let (r, c) = dims.coords(p);
            (r as u16, c as u16)
        }));
        let mnm = |k: Cell| -> u32 {
            let (r, c) = dims.coords(k);
            let (r, c) = (r as u16, c as u16);
            team_rc
                .iter()
                .map(|&(pr, pc)| u32::from(r.abs_diff(pr)) + u32::from(c.abs_diff(pc)))
                .sum()
        };
        let jgr = |k: Cell| -> u32 {
            let mut sum = 0;
            bfs.walk_back_from(&dims, k, near.distance, PathRule::Snew, |x| {
                sum += unex(map, x, range)
            });
            sum
        };
        // Both terms of the first `KEPT` candidates, for the second pass: their path sums
        // walked back together, each cell's `Unex` counted once (`merged_jgr`).
        const KEPT: usize = 8;
        let mut kept = [(0u32, 0u32); KEPT];
        let kept_jgr = merged_jgr::<KEPT, S>(bfs, &dims, nearest(), near.distance, |x| {
            unex(map, x, range)
        });
        let (mut max_mnm, mut max_jgr) = (0u32, 0u32);
        for (n, k) in nearest().enumerate() {
            let terms = match (kept.get_mut(n), kept_jgr.get(n)) {
                (Some(slot), Some(&j)) => {
                    *slot = (mnm(k), j);
                    *slot
                }
                _ => (mnm(k), jgr(k)),
            };
            max_mnm = max_mnm.max(terms.0);
            max_jgr = max_jgr.max(terms.1);
        }
        let norm = |v: u32, max: u32| if max == 0 { 0.0 } else { v as f64 / max as f64 };
        // The first cell in row-major order with a score strictly greater than every earlier
        // one: the greatest score, ties to the smallest cell (scores are never below 0).
        let mut best = -1.0;
        let mut goal = near.first;
        for (n, k) in nearest().enumerate() {
            let (m, j) = kept.get(n).copied().unwrap_or_else(|| (mnm(k), jgr(k)));
            let score = norm(m, max_mnm) + self.lambda * norm(j, max_jgr);
            if score > best || (score == best && k < goal) {
                best = score;
                goal = k;
            }
        }
        debug_assert!(!bfs.is_unreached(goal));
        goal
    }
}

/// The rule-SNEW path sums of `value` (cu_new's `jgr`) of the first `N` of `goals`, all
/// reached by the last search at distance `d`: the sum over every cell from the goal back to
/// the start, both included, as [`BfsView::walk_back_from`] visits them (0 for a goal not at
/// `d`). The paths are walked back together, a level at a time; paths that meet share the
/// rest of the way (a cell's step back depends on the cell alone), so from there on only the
/// first of them walks on and `value` is evaluated once per cell of the paths' union instead
/// of once per cell of each path. The same sums, added in another order.
fn merged_jgr<const N: usize, S: Layout>(
    bfs: &BfsView<'_, S>,
    dims: &crate::grid::Dims,
    goals: impl Iterator<Item = Cell>,
    d: u16,
    mut value: impl FnMut(Cell) -> u32,
) -> Vec<u32, N> {
    // Per goal: where its walk is, its sum so far, and whether it still walks; a goal whose
    // walk met an earlier one's takes that one's sum plus the difference at the meeting
    // (`joined`, in wrapping arithmetic: the true result is never negative).
    let mut cur: Vec<Cell, N> = Vec::new();
    let mut sum: Vec<u32, N> = Vec::new();
    let mut walking: Vec<bool, N> = Vec::new();
    let mut joined: Vec<Option<(usize, u32)>, N> = Vec::new();
    for k in goals.take(N) {
        let at = bfs.is_at(k, d);
        let _ = cur.push(k);
        let _ = sum.push(if at { value(k) } else { 0 });
        let _ = walking.push(at);
        let _ = joined.push(None);
    }
    let n = cur.len();
    let mut level = d;
    loop {
        let mut moved = false;
        for i in 0..n {
            if let (Some(w), Some(c)) = (walking.get_mut(i), cur.get_mut(i)) {
                if *w {
                    match bfs.step_back_from(dims, *c, level, PathRule::Snew) {
                        Some(prev) => {
                            *c = prev;
                            moved = true;
                        }
                        None => *w = false,
                    }
                }
            }
        }
        if !moved {
            break;
        }
        level = level.saturating_sub(1);
        // First the meetings, on the sums before this level's cell (a walk that meets an
        // earlier one stops), then the cell's value for the walks that go on.
        for i in 0..n {
            if walking.get(i) != Some(&true) {
                continue;
            }
            let c = cur.get(i).copied();
            let first = (0..i).find(|&j| walking.get(j) == Some(&true) && cur.get(j).copied() == c);
            if let Some(j) = first {
                let diff = sum
                    .get(i)
                    .copied()
                    .unwrap_or(0)
                    .wrapping_sub(sum.get(j).copied().unwrap_or(0));
                if let (Some(w), Some(o)) = (walking.get_mut(i), joined.get_mut(i)) {
                    *w = false;
                    *o = Some((j, diff));
                }
            }
        }
        for i in 0..n {
            if let (Some(true), Some(&c)) = (walking.get(i).copied(), cur.get(i)) {
                if let Some(s) = sum.get_mut(i) {
                    *s += value(c);
                }
            }
        }
    }
    // A goal joins an earlier one, whose sum is final by then.
    for i in 0..n {
        if let Some(Some((j, diff))) = joined.get(i).copied() {
            let base = sum.get(j).copied().unwrap_or(0);
            if let Some(s) = sum.get_mut(i) {
                *s = base.wrapping_add(diff);
            }
        }
    }
    sum
}

/// The DIFFGOAL assignment (docs/model.md §5.8), shared by cu_new and cu_zone: each agent in
/// order that needs a goal gets `choose(team, agent, reserved)`, where `reserved` holds the
/// unknown goals already taken (agents do not share goals while there are at least as many
/// unknown cells as agents).
pub(crate) fn assign_distinct<const AGENTS: usize>(
    team: &mut TeamView<AGENTS>,
    initial: bool,
    mut choose: impl FnMut(&mut TeamView<AGENTS>, AgentId, &[Cell]) -> Cell,
) {
    let distinct = team.map().unknown_count() >= team.active_agents().count();
    // The cells removed from R: at most one per agent.
    let mut reserved: Vec<Cell, AGENTS> = Vec::new();
    if distinct {
        for i in team.active_agents() {
            let g = team.goal(i);
            if team.map().is_unknown(g) && !reserved.contains(&g) {
                let _ = reserved.push(g);
            }
        }
    }
    for i in 0..team.len() {
        if !team.is_active(i) || !team.is_planned(i) || team.keeps_goal(i, initial) {
            continue;
        }
        let at = team.position(i);
        let goal = choose(team, i, &reserved);
        team.set_goal(i, goal);
        if goal != at && distinct && !reserved.contains(&goal) {
            // Full only if an agent's kept goal and its new goal were both reserved, which
            // needs an unknown goal in an initial assignment; R then just keeps it.
            let _ = reserved.push(goal);
        }
    }
}

/// What cu_new declares about itself.
const PROPERTIES: Properties = Properties::builtin(MethodKind::CuNew)
    .with_order(true)
    .with_zones(true)
    .with_presumed(true);

impl<const AGENTS: usize, S: Layout> Method<AGENTS, S> for CuNew {
    fn properties(&self) -> Properties {
        PROPERTIES
    }

    fn assign(&mut self, team: &mut TeamView<AGENTS>, bfs: &mut BfsView<'_, S>, initial: bool) {
        let unknown = team.map().unknown_count();
        if unknown == 0 {
            return;
        }
        assign_distinct(team, initial, |team, i, reserved| {
            self.choose(team, i, bfs, reserved)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::Bfs;
    use crate::team::Team;
    use crate::team::team_from_ascii;

    fn coords<const A: usize>(team: &Team<128, A>) -> Vec<(usize, usize), A> {
        let d = team.dims();
        team.goals().iter().map(|&g| d.coords(g)).collect()
    }

    #[test]
    fn one_method_plans_alike_on_teams_of_any_capacity() {
        // The same picture held at map capacities 40, 128 and 441, with search scratch of
        // other capacities (in bytes for the smallest): the views erase the capacity, so the
        // one implementation gives the same goals and the same first steps.
        let text = "##########\n#1.?.0.?.#\n#..#.?#..#\n##########";
        let mut small: Team<40, 2> = team_from_ascii(text, 2);
        let mut mid: Team<128, 2> = team_from_ascii(text, 2);
        let mut large: Team<441, 2> = team_from_ascii(text, 2);
        let mut m = CuNew::default();
        Method::<2, u8>::assign(&mut m, &mut small, &mut Bfs::<40, u8>::new().view(), true);
        Method::<2>::assign(&mut m, &mut mid, &mut Bfs::<200>::new().view(), true);
        Method::<2>::assign(&mut m, &mut large, &mut Bfs::<441>::new().view(), true);
        assert_eq!(small.goals(), mid.goals());
        assert_eq!(large.goals(), mid.goals());
        for agent in 0..2 {
            let step = |team: &TeamView<2>| {
                Method::<2>::next_cell(&mut m.clone(), team, agent, &mut Bfs::<441>::new().view())
            };
            assert_eq!(step(&small), step(&mid));
            assert_eq!(step(&large), step(&mid));
            assert!(step(&mid).is_some());
        }
    }

    #[test]
    fn path_sums_walked_together_are_each_paths_own() {
        // Every level of searches in an open room (paths from many goals meet), a room with
        // pillars and a corridor loop, from several starts: the merged sums of the first N
        // goals of each level (N below, at and above the level's size) equal each goal's own
        // walk back, for a value that differs from cell to cell.
        let maps = [
            "#########\n#.......#\n#.......#\n#.......#\n#.......#\n#.......#\n#########",
            "#########\n#.......#\n#.#.#.#.#\n#.......#\n#.#.#.#.#\n#.......#\n#########",
            "#########\n#.......#\n#.#####.#\n#.#...#.#\n#.#.#.#.#\n#...#...#\n#########",
        ];
        let value = |c: Cell| 1 + (u32::from(c.0) * 7919) % 31;
        let mut levels = 0;
        for text in maps {
            let team: Team<128, 1> = team_from_ascii(&text.replacen('.', "0", 1), 2);
            let map = team.map();
            let dims = team.dims();
            let mut scratch: Bfs<128> = Bfs::new();
            for start in dims.cells().filter(|&c| !map.is_wall(c)).step_by(3) {
                let mut bfs = scratch.view();
                bfs.run(map, start, Blocking::NoAgents, None);
                let max = bfs
                    .reached(0..bfs.reached_len())
                    .map(|c| bfs.distance(c).unwrap());
                for d in 0..=max.max().unwrap() {
                    let level: Vec<Cell, 128> = bfs
                        .reached(0..bfs.reached_len())
                        .filter(|&c| bfs.distance(c) == Some(d))
                        .collect();
                    let own: Vec<u32, 128> = level
                        .iter()
                        .map(|&k| {
                            let mut sum = 0;
                            assert!(bfs.walk_back_from(&dims, k, d, PathRule::Snew, |x| {
                                sum += value(x)
                            }));
                            sum
                        })
                        .collect();
                    let merged = merged_jgr::<8, u16>(&bfs, &dims, level.iter().copied(), d, value);
                    assert_eq!(merged.len(), level.len().min(8));
                    assert_eq!(&merged[..], &own[..merged.len()], "start {start:?}, d {d}");
                    let two = merged_jgr::<2, u16>(&bfs, &dims, level.iter().copied(), d, value);
                    assert_eq!(&two[..], &own[..two.len()]);
                    // A goal not at `d` sums to 0, as a walk from it visits nothing.
                    let off =
                        merged_jgr::<2, u16>(&bfs, &dims, level.iter().copied(), d + 1, value);
                    assert!(off.iter().all(|&v| v == 0));
                    levels += usize::from(level.len() > 2);
                }
            }
        }
        assert!(levels > 20);
    }

    #[test]
    fn ties_go_to_the_best_normalised_score() {
        // Agent 0 at (1,5): (1,3) and (1,7) are both 2 away. mnm over the whole team:
        // (1,3) -> 2 + 2 = 4, (1,7) -> 2 + 6 = 8; the path Unex sums are 3 and 3.
        // Scores 4/8 + 0.2 * 1 = 0.7 and 8/8 + 0.2 = 1.2: (1,7). Agent 1 gets the rest.
        let mut team: Team<128, 2> = team_from_ascii("##########\n#1.?.0.?.#\n##########", 2);
        Method::<2>::assign(
            &mut CuNew::default(),
            &mut team,
            &mut Bfs::<128>::new().view(),
            true,
        );
        assert_eq!(&coords(&team)[..], &[(1, 7), (1, 3)]);
    }

    #[test]
    fn unex_along_the_path_breaks_equal_mnm() {
        // One agent at (1,4): (1,2) and (1,6) are 2 away with equal mnm (2). Unex (R = 2)
        // along the SNEW paths: (1,2) 1 + (1,3) 2 + (1,4) 2 = 5; (1,6) 2 + (1,5) 2 + (1,4) 2
        // = 6. Scores 1 + 0.2 * 5/6 and 1 + 0.2: (1,6).
        let mut team: Team<128, 1> = team_from_ascii("###########\n#??.0.???.#\n###########", 2);
        let mut bfs: Bfs<128> = Bfs::new();
        Method::<1>::assign(&mut CuNew::default(), &mut team, &mut bfs.view(), true);
        assert_eq!(&coords(&team)[..], &[(1, 6)]);
        // With lambda 0 both score 1: the first in row-major order wins.
        let mut team: Team<128, 1> = team_from_ascii("###########\n#.?.0.?..##\n###########", 2);
        Method::<1>::assign(&mut CuNew::new(0.0), &mut team, &mut bfs.view(), true);
        assert_eq!(&coords(&team)[..], &[(1, 2)]);
    }

    #[test]
    fn cells_presumed_seen_come_after_the_others() {
        // One agent at (1,4): (1,2) is 2 away, (1,7) 3. Presumed seen by a teammate, (1,2)
        // gives way to (1,7); with every unknown cell presumed seen the marks change nothing.
        let text = "##########\n#.?.0..?.#\n##########";
        let mut bfs: Bfs<128> = Bfs::new();
        let mut goal = |marked: &[(usize, usize)]| {
            let mut team: Team<128, 1> = team_from_ascii(text, 2);
            let d = team.dims();
            for &(r, c) in marked {
                assert!(team.map.set_presumed_seen(d.cell(r, c).unwrap(), true));
            }
            Method::<1>::assign(&mut CuNew::default(), &mut team, &mut bfs.view(), true);
            coords(&team)[0]
        };
        assert_eq!(goal(&[]), (1, 2));
        assert_eq!(goal(&[(1, 2)]), (1, 7));
        assert_eq!(goal(&[(1, 2), (1, 7)]), (1, 2));
    }

    #[test]
    fn kept_goals_are_reserved_only_while_unknown_cells_suffice() {
        let text = "#########\n#?.1...?#\n#########\n#0......#\n#########";
        // Two agents, two unknown cells: agent 0 keeps (1,1), so agent 1 must take (1,7).
        let mut team: Team<128, 2> = team_from_ascii(text, 2);
        let g = team.dims().cell(1, 1).unwrap();
        team.set_goal(0, g);
        Method::<2>::assign(
            &mut CuNew::default(),
            &mut team,
            &mut Bfs::<128>::new().view(),
            false,
        );
        assert_eq!(&coords(&team)[..], &[(1, 1), (1, 7)]);
        // Three agents, two unknown cells: no reservation, agent 1 takes the nearest (1,1);
        // agent 2, shut in row 3 with nothing unknown, keeps its own cell.
        let text3 = "#########\n#?.1...?#\n#########\n#0.....2#\n#########";
        let mut team: Team<128, 3> = team_from_ascii(text3, 2);
        let g = team.dims().cell(1, 1).unwrap();
        team.set_goal(0, g);
        Method::<3>::assign(
            &mut CuNew::default(),
            &mut team,
            &mut Bfs::<128>::new().view(),
            false,
        );
        assert_eq!(&coords(&team)[..], &[(1, 1), (1, 1), (3, 7)]);
    }
}
