//! The p2 run loop: the initial state, rounds of one move per robot in index order (each
//! followed by its sense, a counted broadcast and the observer's update), then region merging,
//! reassignment and the goal phase; it stops when the observer's union is complete, or after
//! a round in which every robot stood still (HEDAC: at the tenth round without a move).
//! docs/paper2.md §6.

use mazeswarm_core::MethodKind;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::goals::{Rule, Scratch, goal_phase};
use super::grid::{AGENT, LEX, SNEW, WALL};
use super::hedac;
use super::observer::CentralObserver;
use super::region::{MergeMemo, initial_regions, merge_regions, reassign_regions, voronoi};
use super::team::Team;
use super::{P2Stop, Tally};

/// Runs one exploration of the prepared team to its stop.
pub(crate) fn run(
    team: &mut Team,
    rule: &Rule,
    hedac_params: (f64, u32),
    round_limit: u32,
    rng: &mut Xoshiro256PlusPlus,
) -> (Tally, CentralObserver) {
    let dims = team.dims;
    let n = team.n();
    let is_hedac = rule.kind == MethodKind::Hedac;
    let mut s = Scratch::default();
    let v0 = voronoi(dims, &team.pos);
    let mut obs = CentralObserver::new(dims, v0.clone());
    initial_regions(team, &v0);
    for k in 0..n {
        team.close_ring(k);
    }
    let mut memo = MergeMemo::new(n);
    merge_regions(team, &mut obs, &mut memo);
    let mut t = Tally {
        pairs: team.broadcast(),
        ..Tally::default()
    };
    obs.observe(team);
    reassign_regions(team, &obs, is_hedac, &mut s.search);
    if !is_hedac {
        goal_phase(team, rule, true, &mut s);
    }
    let mut field = hedac::Field::default();
    let mut stalled = 0;
    loop {
        if obs.complete() {
            t.stopped = P2Stop::Complete;
            break;
        }
        if t.rounds >= round_limit {
            t.stopped = P2Stop::RoundLimit;
            break;
        }
        t.rounds += 1;
        let mut standstills = 0;
        for k in 0..n {
            let at = team.pos.get(k).copied().unwrap_or(0);
            let next = if is_hedac {
                let next = hedac::step(
                    team,
                    k,
                    hedac_params.0,
                    hedac_params.1,
                    &mut s.search,
                    &mut field,
                );
                if let Some(g) = team.goal.get_mut(k) {
                    *g = next;
                }
                (next != at).then_some(next)
            } else {
                path_step(team, k, rule.kind, &mut s, rng)
            };
            match next {
                Some(c) => {
                    if n > 1 {
                        team.count_departure(k);
                    }
                    if let Some(p) = team.pos.get_mut(k) {
                        *p = c;
                    }
                    t.cost += 1;
                }
                None => {
                    standstills += 1;
                    team.clear_visits(k);
                }
            }
            team.sense(k);
            if let Some(f) = team.flag.get_mut(k) {
                *f = false;
            }
            t.pairs += team.broadcast();
            obs.observe_sensed(team, k);
        }
        merge_regions(team, &mut obs, &mut memo);
        reassign_regions(team, &obs, is_hedac, &mut s.search);
        if is_hedac {
            if standstills == n {
                // Every robot's counters were cleared as it stood still, the last one's too.
                stalled += 1;
                if stalled >= 10 {
                    t.stopped = if obs.complete() {
                        P2Stop::Complete
                    } else {
                        P2Stop::Stalled
                    };
                    break;
                }
            }
        } else {
            goal_phase(team, rule, false, &mut s);
            if standstills == n {
                t.stopped = if obs.complete() {
                    P2Stop::Complete
                } else {
                    P2Stop::Stuck
                };
                break;
            }
        }
    }
    (t, obs)
}

/// The second cell of robot `k`'s path to its goal on its own map, with the cells it left
/// more than four times blocked; `None` if the path has fewer than two cells.
fn path_step(
    team: &Team,
    k: usize,
    kind: MethodKind,
    s: &mut Scratch,
    rng: &mut Xoshiro256PlusPlus,
) -> Option<usize> {
    let dims = team.dims;
    let at = team.pos.get(k).copied().unwrap_or(0);
    let goal = team.goal.get(k).copied().unwrap_or(at);
    let (m, v) = (team.map(k), team.visits(k));
    // Only the cells nearer than the goal matter to its path.
    s.search.bfs_until(
        dims,
        at,
        |c| m.get(c).is_some_and(|&x| x != WALL && x != AGENT) && v.get(c).is_some_and(|&n| n <= 4),
        |c| c == goal,
    );
    let path = match kind {
        MethodKind::Nf | MethodKind::CuJgr => s.search.path(dims, goal, &LEX),
        MethodKind::CuMnm => s.search.random_path(dims, goal, rng),
        _ => s.search.path(dims, goal, &SNEW),
    };
    path.get(1).copied()
}
