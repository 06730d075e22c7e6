//! The goal phase after every round: one goal group per robot (itself, then every robot
//! within range, itself included again: the leader is listed twice), the group's maps merged
//! `[FREE]`, and goals assigned by the method's rule to the group's entries in order.
//! docs/paper2.md §6.

use mazeswarm_core::MethodKind;

use super::grid::{AGENT, Dims, INF, SNEW, Search, UNKNOWN, WALL, unex};
use super::team::Team;

/// The methods' parameters under the p2 model.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rule {
    pub(crate) kind: MethodKind,
    /// cu_new's lambda.
    pub(crate) lambda_new: f64,
    /// cu_jgr's lambda.
    pub(crate) lambda_jgr: f64,
}

/// Scratch for one goal phase.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    pub(crate) search: Search,
    per_entry: Vec<Vec<u32>>,
    /// The group's merged map.
    merged: Vec<u8>,
    group: Vec<usize>,
    /// cu_new's unknown cells still to hand out, and an entry's candidates.
    in_u: Vec<bool>,
    cand: Vec<usize>,
}

/// Planning grid: `Unknown` and `Free` passable.
fn plan_pass(g: &[u8]) -> impl Fn(usize) -> bool + '_ {
    |c| g.get(c).is_some_and(|&v| v != WALL && v != AGENT)
}

/// The goal phase: every robot leads its group in index order.
pub(crate) fn goal_phase(team: &mut Team, rule: &Rule, initial: bool, s: &mut Scratch) {
    let n = team.n();
    let mut group = std::mem::take(&mut s.group);
    let mut g = std::mem::take(&mut s.merged);
    for i in 0..n {
        group.clear();
        group.push(i);
        group.extend((0..n).filter(|&j| team.distance(i, j) <= team.range));
        team.group_merge_into(&group, &mut g);
        if g.contains(&UNKNOWN) {
            match rule.kind {
                MethodKind::CuNew => cu_new(team, &group, &g, rule.lambda_new, initial, s),
                MethodKind::CuBso | MethodKind::FloodFill => {
                    costed(team, &group, &g, rule.kind == MethodKind::CuBso, s);
                }
                _ => one_by_one(team, &group, &g, rule, initial, s),
            }
        }
        if let Some(f) = team.flag.get_mut(i) {
            *f = true;
        }
    }
    s.group = group;
    s.merged = g;
}

/// An entry is skipped when its robot led an earlier group, or (after the first phase) its
/// goal is still unknown in the group's map.
fn skipped(team: &Team, g: &[u8], m: usize, initial: bool) -> bool {
    let flagged = team.flag.get(m).copied().unwrap_or(true);
    let goal = team.goal.get(m).copied().unwrap_or(0);
    flagged || (!initial && g.get(goal) == Some(&UNKNOWN))
}

/// `K_m`: the cells of `m`'s region, in its order, unknown in `g`, not its own cell.
fn region_unknown(team: &Team, g: &[u8], m: usize) -> Vec<usize> {
    let at = team.pos.get(m).copied().unwrap_or(usize::MAX);
    team.region_order(m)
        .iter()
        .copied()
        .filter(|&x| x != at && g.get(x) == Some(&UNKNOWN))
        .collect()
}

fn set_goal(team: &mut Team, m: usize, goal: usize) {
    if let Some(gm) = team.goal.get_mut(m) {
        *gm = goal;
    }
}

/// nf, cu_jgr, cu_mnm: each entry in order, on its own distances.
fn one_by_one(
    team: &mut Team,
    group: &[usize],
    g: &[u8],
    rule: &Rule,
    initial: bool,
    s: &mut Scratch,
) {
    let dims = team.dims;
    let range = team.view_range;
    for &m in group {
        if skipped(team, g, m, initial) {
            continue;
        }
        let at = team.pos.get(m).copied().unwrap_or(0);
        if rule.kind == MethodKind::CuJgr {
            s.search.bfs(dims, at, plan_pass(g));
        } else {
            // nf and cu_mnm read only the nearest candidates.
            let r = team.region(m);
            s.search.bfs_until(dims, at, plan_pass(g), |x| {
                x != at && r.get(x) == Some(&true) && g.get(x) == Some(&UNKNOWN)
            });
        }
        let cands: Vec<(usize, u32)> = region_unknown(team, g, m)
            .into_iter()
            .map(|x| (x, s.search.at(x)))
            .filter(|&(_, d)| d != INF)
            .collect();
        let choice = match rule.kind {
            MethodKind::CuJgr => {
                let lmax = cands.iter().map(|&(_, d)| d + 1).max().unwrap_or(1);
                let area = std::f64::consts::PI * f64::from(range) * f64::from(range);
                let mut best = (-1.0, None);
                for &(x, d) in &cands {
                    let score = f64::from(unex(g, dims, x, range)) / area
                        - rule.lambda_jgr * (f64::from(d + 1) / f64::from(lmax));
                    if score > best.0 {
                        best = (score, Some(x));
                    }
                }
                best.1
            }
            MethodKind::CuMnm => {
                let dmin = cands.iter().map(|&(_, d)| d).min();
                let mut best: (i64, Option<usize>) = (-1, None);
                for &(x, d) in &cands {
                    if Some(d) != dmin {
                        continue;
                    }
                    let u: usize = group
                        .iter()
                        .filter_map(|&e| team.pos.get(e))
                        .filter(|&&p| p != at)
                        .map(|&p| dims.manhattan(x, p))
                        .sum();
                    if u as i64 > best.0 {
                        best = (u as i64, Some(x));
                    }
                }
                best.1
            }
            // nf: the first nearest.
            _ => {
                let mut best: Option<(usize, u32)> = None;
                for &(x, d) in &cands {
                    if best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((x, d));
                    }
                }
                best.map(|(x, _)| x)
            }
        };
        set_goal(team, m, choice.unwrap_or(at));
    }
}

/// CU-LVP (cu_new in the p2 model).
fn cu_new(team: &mut Team, group: &[usize], g: &[u8], lambda: f64, initial: bool, s: &mut Scratch) {
    let dims = team.dims;
    let range = team.view_range;
    let mut in_u = std::mem::take(&mut s.in_u);
    in_u.clear();
    in_u.extend(g.iter().map(|&v| v == UNKNOWN));
    let mut u_len = in_u.iter().filter(|&&b| b).count();
    let l = group.len();
    if u_len >= l {
        for &m in group {
            let goal = team.goal.get(m).copied().unwrap_or(0);
            let flagged = team.flag.get(m).copied().unwrap_or(false);
            if in_u.get(goal) == Some(&true) && (flagged || !initial) {
                if let Some(b) = in_u.get_mut(goal) {
                    *b = false;
                }
                u_len -= 1;
            }
        }
    }
    let exclusive = u_len >= l;
    // An entry's candidates: `K_m` (its region's cells in order, unknown in `g`, not its
    // own cell) still in `in_u`; read when the entry comes (the cells handed out before it
    // are out of `in_u` and so out of its list, as the published code removes them).
    let mut cand = std::mem::take(&mut s.cand);
    let positions: Vec<usize> = group
        .iter()
        .filter_map(|&e| team.pos.get(e).copied())
        .collect();
    let area = std::f64::consts::PI * f64::from(range) * f64::from(range);
    for &m in group {
        if skipped(team, g, m, initial) {
            continue;
        }
        let at = team.pos.get(m).copied().unwrap_or(0);
        cand.clear();
        cand.extend(
            team.region_order(m)
                .iter()
                .copied()
                .filter(|&x| x != at && in_u.get(x) == Some(&true)),
        );
        if cand.is_empty() {
            set_goal(team, m, at);
            continue;
        }
        // Only the nearest candidates matter.
        {
            let (r, u) = (team.region(m), &in_u);
            s.search.bfs_until(dims, at, plan_pass(g), |x| {
                x != at
                    && r.get(x) == Some(&true)
                    && g.get(x) == Some(&UNKNOWN)
                    && u.get(x) == Some(&true)
            });
        }
        let dmin = cand.iter().map(|&x| s.search.at(x)).min().unwrap_or(INF);
        let choice = if dmin == INF {
            at
        } else {
            let nearest: Vec<usize> = cand
                .iter()
                .copied()
                .filter(|&x| s.search.at(x) == dmin)
                .collect();
            match nearest.as_slice() {
                [one] => *one,
                _ => {
                    let mnm: Vec<f64> = nearest
                        .iter()
                        .map(|&k| {
                            positions
                                .iter()
                                .map(|&p| dims.manhattan(k, p))
                                .sum::<usize>() as f64
                        })
                        .collect();
                    // The published sum of Unex over the SNEW path, in f64 through PI R^2
                    // and back, truncated (its array is integer after a group merge).
                    let jgr: Vec<f64> = nearest
                        .iter()
                        .map(|&k| {
                            let sum: f64 = s
                                .search
                                .path(dims, k, &SNEW)
                                .iter()
                                .map(|&x| f64::from(unex(g, dims, x, range)) / area * area)
                                .sum();
                            sum.trunc()
                        })
                        .collect();
                    let mx = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
                    let (mm, mj) = (mx(&mnm), mx(&jgr));
                    let mut best = (-1.0, at);
                    for (i, &k) in nearest.iter().enumerate() {
                        let a = if mm > 0.0 {
                            mnm.get(i).copied().unwrap_or(0.0) / mm
                        } else {
                            0.0
                        };
                        let b = if mj > 0.0 {
                            jgr.get(i).copied().unwrap_or(0.0) / mj
                        } else {
                            0.0
                        };
                        let score = a + lambda * b;
                        if score > best.0 {
                            best = (score, k);
                        }
                    }
                    best.1
                }
            }
        };
        set_goal(team, m, choice);
        if exclusive {
            // Out of every later entry's candidates (and the searches' targets).
            if let Some(b) = in_u.get_mut(choice) {
                *b = false;
            }
        }
    }
    s.in_u = in_u;
    s.cand = cand;
}

/// cu_bso (`bso`) and flood_fill: every unflagged entry reassigned on costs with agents not
/// blocking, among its region's unknown cells.
fn costed(team: &mut Team, group: &[usize], g: &[u8], bso: bool, s: &mut Scratch) {
    let dims: Dims = team.dims;
    let f: Vec<usize> = (0..dims.len())
        .filter(|&x| g.get(x) == Some(&UNKNOWN))
        .collect();
    // Each cell's position in `f`.
    let mut in_f = vec![usize::MAX; dims.len()];
    for (j, &x) in f.iter().enumerate() {
        if let Some(v) = in_f.get_mut(x) {
            *v = j;
        }
    }
    s.per_entry.clear();
    for &e in group {
        let at = team.pos.get(e).copied().unwrap_or(0);
        s.search
            .bfs(dims, at, |c| g.get(c).is_some_and(|&v| v != WALL));
        s.per_entry
            .push(f.iter().map(|&x| s.search.at(x)).collect());
    }
    for (i, &m) in group.iter().enumerate() {
        if team.flag.get(m).copied().unwrap_or(true) {
            continue;
        }
        let at = team.pos.get(m).copied().unwrap_or(0);
        let Some(own) = s.per_entry.get(i) else {
            continue;
        };
        // The region's cells (in its order) that are in `f`, as indices into `f`.
        let cands: Vec<usize> = team
            .region_order(m)
            .iter()
            .filter_map(|&x| in_f.get(x).copied().filter(|&j| j != usize::MAX))
            .collect();
        let cost = |j: usize| own.get(j).copied().unwrap_or(INF);
        let goal = if bso {
            let p = |j: usize| {
                s.per_entry
                    .iter()
                    .enumerate()
                    .filter(|&(k, c)| k != i && c.get(j).copied().unwrap_or(INF) < cost(j))
                    .count()
            };
            let ps: Vec<usize> = cands.iter().map(|&j| p(j)).collect();
            let pmin = ps.iter().copied().min();
            let best: Vec<usize> = cands
                .iter()
                .zip(&ps)
                .filter(|&(_, &pj)| Some(pj) == pmin)
                .map(|(&j, _)| j)
                .collect();
            match best.as_slice() {
                [] => Some(at),
                [one] => f.get(*one).copied(),
                _ => first_cheapest(&best, cost).and_then(|j| f.get(j).copied()),
            }
        } else {
            Some(
                first_cheapest(&cands, cost)
                    .and_then(|j| f.get(j).copied())
                    .unwrap_or(at),
            )
        };
        if let Some(goal) = goal {
            set_goal(team, m, goal);
        }
    }
}

/// The first index with the smallest finite cost.
fn first_cheapest(js: &[usize], cost: impl Fn(usize) -> u32) -> Option<usize> {
    let mut best: Option<(usize, u32)> = None;
    for &j in js {
        let c = cost(j);
        if c != INF && best.is_none_or(|(_, b)| c < b) {
            best = Some((j, c));
        }
    }
    best.map(|(j, _)| j)
}
