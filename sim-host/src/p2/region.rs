//! Regions: the Voronoi partition of the starts, the merging of regions of robots in range
//! (one greedy clique per robot), and the reassignment of a robot whose region is fully known
//! to the nearest region with cells nobody knows (which reads the observer, `[CENTRAL]`).
//! docs/paper2.md §6.

use super::grid::{AGENT, Dims, Search, UNKNOWN, WALL};
use super::observer::CentralObserver;
use super::pyset::PySet;
use super::team::Team;

/// Every interior cell gets the lowest index with the smallest Manhattan distance to its
/// start; the ring gets `-1`.
pub(crate) fn voronoi(dims: Dims, starts: &[usize]) -> Vec<i32> {
    (0..dims.len())
        .map(|x| {
            if dims.on_ring(x) {
                return -1;
            }
            let mut best = (usize::MAX, -1);
            for (k, &s) in starts.iter().enumerate() {
                let d = dims.manhattan(x, s);
                if d < best.0 {
                    best = (d, k as i32);
                }
            }
            best.1
        })
        .collect()
}

/// The cells owned by `label`, as membership.
fn cells_of(obs: &CentralObserver, dims: Dims, label: i32) -> Vec<bool> {
    (0..dims.len()).map(|x| obs.owner(x) == label).collect()
}

/// Initial regions: robot `k` gets the cells with initial owner `k`.
pub(crate) fn initial_regions(team: &mut Team, v0: &[i32]) {
    for k in 0..team.n() {
        let r: Vec<bool> = v0.iter().map(|&o| o == k as i32).collect();
        team.set_region(k, &r);
    }
}

/// What [`merge_regions`] remembers between rounds: per robot, its last two merges' inputs
/// (the versions of the lists it started from and merged, in order) and their results.
#[derive(Debug, Default)]
pub(crate) struct MergeMemo {
    seen: Vec<[(Vec<u64>, Vec<usize>); 2]>,
    /// Which of `seen[k]` is the older.
    older: Vec<usize>,
    key: Vec<u64>,
    set: PySet,
    pending: Vec<(usize, Vec<usize>)>,
    /// Per robot: its merge is computed this round (not remembered).
    todo: Vec<bool>,
}

impl MergeMemo {
    pub(crate) fn new(n: usize) -> MergeMemo {
        MergeMemo {
            seen: (0..n).map(|_| Default::default()).collect(),
            older: vec![0; n],
            todo: vec![false; n],
            ..MergeMemo::default()
        }
    }
}

/// Region merging: for each robot `i` a greedy clique (`i`, then every `j` in range of `i`
/// and within range or at distance 0 of every member so far), duplicates dropped; every
/// member of a clique adds the other members' regions as they were before this call. Then
/// the observer's ownership map is recomputed.
pub(crate) fn merge_regions(team: &mut Team, obs: &mut CentralObserver, memo: &mut MergeMemo) {
    let n = team.n();
    let mut cliques: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        let mut q = vec![i];
        for j in 0..n {
            if team.in_range(i, j) && q.iter().all(|&m| team.distance(m, j) <= team.range) {
                q.push(j);
            }
        }
        // By position (row, then column), as the published code sorts its cliques.
        q.sort_by_key(|&k| team.pos.get(k).copied().unwrap_or(0));
        let mut members = q.clone();
        members.sort_unstable();
        if !cliques.iter().any(|c| {
            let mut m = c.clone();
            m.sort_unstable();
            m == members
        }) {
            cliques.push(q);
        }
    }
    // The published code's sets, in CPython's order (Q2): a member starts from `set` of its
    // own old list, then `|=` the `set` of every other member's old list, clique by clique.
    // The same inputs give the same list (equal versions are equal lists), so a robot whose
    // inputs are those of one of its last two merges gets that merge's result without the
    // set operations, and one alone whose list is its set's keeps it.
    let MergeMemo {
        seen,
        older,
        key,
        set,
        pending,
        todo,
    } = memo;
    todo.clear();
    todo.resize(n, false);
    let key_of = |team: &Team, key: &mut Vec<u64>, a: usize| {
        key.clear();
        key.push(team.version(a));
        for q in cliques.iter().filter(|q| q.contains(&a)) {
            for &b in q {
                if a != b {
                    key.push(b as u64);
                    key.push(team.version(b));
                }
            }
        }
    };
    for a in 0..n {
        key_of(team, key, a);
        if key.len() == 1 && team.is_fixed(a) == Some(true) {
            continue;
        }
        let Some(s) = seen.get(a) else { continue };
        if let Some((_, out)) = s.iter().find(|(k, _)| k == key) {
            if out.as_slice() != team.region_order(a) {
                pending.push((a, out.clone()));
            }
            continue;
        }
        if let Some(t) = todo.get_mut(a) {
            *t = true;
        }
    }
    // The sets the computed merges read: their own and their clique partners'.
    for a in 0..n {
        if todo.get(a) != Some(&true) {
            continue;
        }
        team.build_set(a);
        for q in cliques.iter().filter(|q| q.contains(&a)) {
            for &b in q {
                team.build_set(b);
            }
        }
    }
    for a in 0..n {
        if todo.get(a) != Some(&true) {
            continue;
        }
        key_of(team, key, a);
        if key.len() == 1 && team.is_fixed(a) == Some(true) {
            continue;
        }
        let Some(own) = team.cached_set(a) else {
            continue;
        };
        set.assign(own);
        for q in cliques.iter().filter(|q| q.contains(&a)) {
            for &b in q {
                if a != b {
                    if let Some(other) = team.cached_set(b) {
                        set.merge(other, &team.hash);
                    }
                }
            }
        }
        let (Some(s), Some(o)) = (seen.get_mut(a), older.get_mut(a)) else {
            continue;
        };
        if let Some((k, out)) = s.get_mut(*o) {
            k.clone_from(key);
            set.write_list(out);
            if out.as_slice() != team.region_order(a) {
                pending.push((a, out.clone()));
            }
        }
        *o = 1 - (*o).min(1);
    }
    for (k, list) in pending.drain(..) {
        team.set_region_list(k, &list);
    }
    if team.regions_changed {
        obs.set_owners(team);
        team.regions_changed = false;
    }
}

/// Region reassignment `[CENTRAL]`: every robot whose region is fully known on its own map
/// takes the region of the first (row-major) of the nearest cells that no robot knows
/// (breadth-first on its map, `Unknown` passable, `Wall` and `Agent` blocked), as it was
/// labelled before this call; with none reachable, the unheld ring cells. `keep` (HEDAC)
/// adds the new region to the old one instead of replacing it.
pub(crate) fn reassign_regions(
    team: &mut Team,
    obs: &CentralObserver,
    keep: bool,
    search: &mut Search,
) {
    let dims = team.dims;
    for k in 0..team.n() {
        let done = {
            let (m, r) = (team.map(k), team.region(k));
            r.iter().zip(m).all(|(&inr, &v)| !inr || v != UNKNOWN)
        };
        if !done {
            continue;
        }
        let at = team.pos.get(k).copied().unwrap_or(0);
        {
            let m = team.map(k);
            // Only the nearest cells nobody knows matter.
            search.bfs_until(
                dims,
                at,
                |c| m.get(c).is_some_and(|&v| v != WALL && v != AGENT),
                |c| obs.unknown_to_all(c),
            );
        }
        let mut best: Option<(u32, usize)> = None;
        for x in 0..dims.len() {
            let d = search.at(x);
            if d != u32::MAX && obs.unknown_to_all(x) && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, x));
            }
        }
        let label = best.map_or(-1, |(_, x)| obs.owner(x));
        let cells = cells_of(obs, dims, label);
        if keep {
            // HEDAC: `list(set(old) | set(new))`.
            let new: Vec<usize> = (0..cells.len())
                .filter(|&x| cells.get(x) == Some(&true))
                .collect();
            let u = PySet::from_list(team.region_order(k), &team.hash)
                .union(&PySet::from_list(&new, &team.hash), &team.hash);
            team.set_region_list(k, &u.to_list());
        } else {
            team.set_region(k, &cells);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voronoi_ties_go_to_the_lower_index() {
        let dims = Dims { rows: 5, cols: 5 };
        // Starts (1,1) and (1,3): column 2 is equally far from both, and goes to robot 0.
        let v = voronoi(dims, &[6, 8]);
        assert_eq!(v[7], 0);
        assert_eq!(v[17], 0);
        assert_eq!(v[18], 1);
        assert_eq!(v[0], -1);
        assert_eq!(v[12], 0);
        assert_eq!(v[13], 1);
    }
}
