//! The team's state in the p2 model: every robot's own map, position, goal, region, visit
//! counters and leader flag; sensing, the broadcast after every move (counted) and the goal
//! groups' map merges (not counted, `[FREE]`). docs/paper2.md §6.

use super::grid::{AGENT, Dims, FREE, UNKNOWN, WALL, sense};
use super::pyset::PySet;

/// One listed region of a robot with its CPython set, built when first needed.
#[derive(Clone, Debug)]
struct Listed {
    list: Vec<usize>,
    /// A number no other list of this run had (equal versions, equal lists).
    version: u64,
    set: PySet,
    /// `set` is `set(list)`.
    fresh: bool,
    /// `list(set(list)) == list`, known once `fresh`.
    fixed: bool,
}

impl Listed {
    fn new(version: u64) -> Listed {
        Listed {
            list: Vec::new(),
            version,
            set: PySet::new(),
            fresh: false,
            fixed: false,
        }
    }
}

/// The robots' own state: nothing here is central.
#[derive(Clone, Debug)]
pub(crate) struct Team {
    pub(crate) dims: Dims,
    /// The maze: `true` = free.
    pub(crate) truth: Vec<bool>,
    pub(crate) view_range: u8,
    /// Broadcast range (Manhattan).
    pub(crate) range: usize,
    pub(crate) pos: Vec<usize>,
    /// Every robot's map, `n` maps of `dims.len()` cells back to back.
    maps: Vec<u8>,
    pub(crate) goal: Vec<usize>,
    /// Every robot's region as membership, `n` x `dims.len()`.
    region: Vec<bool>,
    /// Every robot's region as the published code lists it (the order breaks ties): its
    /// current list and the one before it, each with its set.
    lists: Vec<[Listed; 2]>,
    /// Which of `lists[k]` is current.
    cur: Vec<usize>,
    /// CPython's hash of every cell's `(row, col)` tuple (for the set order of merges).
    pub(crate) hash: Vec<u64>,
    next_version: u64,
    /// Some region changed since the observer's ownership map was last rebuilt.
    pub(crate) regions_changed: bool,
    /// How often each robot left each cell since its last standstill.
    visits: Vec<u32>,
    pub(crate) flag: Vec<bool>,
}

impl Team {
    pub(crate) fn new(
        dims: Dims,
        truth: Vec<bool>,
        view_range: u8,
        range: usize,
        starts: &[usize],
    ) -> Team {
        let (n, len) = (starts.len(), dims.len());
        let mut t = Team {
            dims,
            truth,
            view_range,
            range,
            pos: starts.to_vec(),
            maps: vec![UNKNOWN; n * len],
            goal: starts.to_vec(),
            region: vec![false; n * len],
            lists: (0..n as u64)
                .map(|k| [Listed::new(2 * k), Listed::new(2 * k + 1)])
                .collect(),
            cur: vec![0; n],
            next_version: 2 * n as u64,
            regions_changed: true,
            hash: (0..len)
                .map(|i| {
                    let (r, c) = dims.rc(i);
                    super::pyset::tuple_hash(r, c)
                })
                .collect(),
            visits: vec![0; n * len],
            flag: vec![false; n],
        };
        for k in 0..n {
            t.sense(k);
        }
        t
    }

    pub(crate) fn n(&self) -> usize {
        self.pos.len()
    }

    pub(crate) fn map(&self, k: usize) -> &[u8] {
        let len = self.dims.len();
        self.maps.get(k * len..(k + 1) * len).unwrap_or(&[])
    }

    pub(crate) fn map_mut(&mut self, k: usize) -> &mut [u8] {
        let len = self.dims.len();
        self.maps.get_mut(k * len..(k + 1) * len).unwrap_or(&mut [])
    }

    pub(crate) fn region(&self, k: usize) -> &[bool] {
        let len = self.dims.len();
        self.region.get(k * len..(k + 1) * len).unwrap_or(&[])
    }

    fn listed(&self, k: usize) -> Option<&Listed> {
        let c = self.cur.get(k).copied().unwrap_or(0);
        self.lists.get(k).and_then(|l| l.get(c))
    }

    /// Robot `k`'s region in its listed order.
    pub(crate) fn region_order(&self, k: usize) -> &[usize] {
        self.listed(k).map_or(&[], |l| l.list.as_slice())
    }

    /// Sets robot `k`'s region to `cells` (membership), listed row-major.
    pub(crate) fn set_region(&mut self, k: usize, cells: &[bool]) {
        let list: Vec<usize> = (0..cells.len())
            .filter(|&x| cells.get(x) == Some(&true))
            .collect();
        self.set_region_list(k, &list);
    }

    /// Sets robot `k`'s region to the cells of `list`, in that order. A list equal to the
    /// one before the current one gets that one's version and set back (regions merged
    /// round after round often alternate between two orders).
    pub(crate) fn set_region_list(&mut self, k: usize, list: &[usize]) {
        if self.region_order(k) == list {
            return;
        }
        self.regions_changed = true;
        let c = self.cur.get(k).copied().unwrap_or(0);
        let other = 1 - c.min(1);
        let next = &mut self.next_version;
        if let Some(slot) = self.lists.get_mut(k).and_then(|l| l.get_mut(other)) {
            if slot.list != list {
                slot.list.clear();
                slot.list.extend_from_slice(list);
                slot.version = *next;
                *next += 1;
                slot.fresh = false;
            }
        }
        if let Some(cur) = self.cur.get_mut(k) {
            *cur = other;
        }
        let len = self.dims.len();
        if let Some(r) = self.region.get_mut(k * len..(k + 1) * len) {
            r.fill(false);
            for &x in list {
                if let Some(b) = r.get_mut(x) {
                    *b = true;
                }
            }
        }
    }

    /// Builds `set(list)` of robot `k`'s current list if it is stale.
    pub(crate) fn build_set(&mut self, k: usize) {
        let c = self.cur.get(k).copied().unwrap_or(0);
        let hash = &self.hash;
        if let Some(l) = self.lists.get_mut(k).and_then(|l| l.get_mut(c)) {
            if !l.fresh {
                l.set.assign_list(&l.list, hash);
                l.fixed = l.set.lists_as(&l.list);
                l.fresh = true;
            }
        }
    }

    /// `set(list)` of robot `k`'s current list, if built.
    pub(crate) fn cached_set(&self, k: usize) -> Option<&PySet> {
        self.listed(k).filter(|l| l.fresh).map(|l| &l.set)
    }

    /// `list(set(list)) == list` for robot `k`'s current list; `None` until its set is built.
    pub(crate) fn is_fixed(&self, k: usize) -> Option<bool> {
        self.listed(k).filter(|l| l.fresh).map(|l| l.fixed)
    }

    /// The version of robot `k`'s listed region: equal versions, equal lists.
    pub(crate) fn version(&self, k: usize) -> u64 {
        self.listed(k).map_or(u64::MAX, |l| l.version)
    }

    pub(crate) fn visits(&self, k: usize) -> &[u32] {
        let len = self.dims.len();
        self.visits.get(k * len..(k + 1) * len).unwrap_or(&[])
    }

    /// Counts one more departure of `k` from its cell.
    pub(crate) fn count_departure(&mut self, k: usize) {
        let i = k * self.dims.len() + self.pos.get(k).copied().unwrap_or(0);
        if let Some(v) = self.visits.get_mut(i) {
            *v += 1;
        }
    }

    pub(crate) fn clear_visits(&mut self, k: usize) {
        let len = self.dims.len();
        if let Some(v) = self.visits.get_mut(k * len..(k + 1) * len) {
            v.fill(0);
        }
    }

    /// Robot `k` senses from its cell; its map's `Agent` marks become `Free`.
    pub(crate) fn sense(&mut self, k: usize) {
        let (dims, range) = (self.dims, self.view_range);
        let at = self.pos.get(k).copied().unwrap_or(0);
        let len = dims.len();
        if let Some(m) = self.maps.get_mut(k * len..(k + 1) * len) {
            sense(m, &self.truth, dims, at, range);
        }
    }

    /// Marks `k`'s own cell `Agent` and its ring `Wall` (the initial state's last touch).
    pub(crate) fn close_ring(&mut self, k: usize) {
        let dims = self.dims;
        let at = self.pos.get(k).copied().unwrap_or(0);
        let m = self.map_mut(k);
        for (i, v) in m.iter_mut().enumerate() {
            if dims.on_ring(i) {
                *v = WALL;
            }
        }
        if let Some(v) = m.get_mut(at) {
            *v = AGENT;
        }
    }

    /// Two robots are in broadcast range: `0 < d <= B`.
    pub(crate) fn in_range(&self, i: usize, j: usize) -> bool {
        let d = self.distance(i, j);
        d > 0 && d <= self.range
    }

    pub(crate) fn distance(&self, i: usize, j: usize) -> usize {
        match (self.pos.get(i), self.pos.get(j)) {
            (Some(&a), Some(&b)) => self.dims.manhattan(a, b),
            _ => usize::MAX,
        }
    }

    /// The broadcast after every move: every robot marks itself; then, in index order, every
    /// ordered pair `(i, j)` in range fills `i`'s unknown cells from `j`'s map as it is now
    /// (so knowledge runs along chains of increasing index in one call) and marks both
    /// robots. Returns the number of ordered pairs that exchanged.
    pub(crate) fn broadcast(&mut self) -> u64 {
        let (n, len) = (self.n(), self.dims.len());
        for k in 0..n {
            let at = self.pos.get(k).copied().unwrap_or(0);
            let m = self.map_mut(k);
            // Unconditional stores, so that the loop runs on whole vectors.
            for v in m.iter_mut() {
                *v = if *v == AGENT { FREE } else { *v };
            }
            if let Some(v) = m.get_mut(at) {
                *v = AGENT;
            }
        }
        let mut pairs = 0;
        for i in 0..n {
            for j in 0..n {
                if !self.in_range(i, j) {
                    continue;
                }
                let (mi, mj) = if i < j {
                    let (a, b) = self.maps.split_at_mut(j * len);
                    (&mut a[i * len..(i + 1) * len], &b[..len])
                } else {
                    let (a, b) = self.maps.split_at_mut(i * len);
                    (&mut b[..len], &a[j * len..(j + 1) * len])
                };
                for (x, &y) in mi.iter_mut().zip(mj) {
                    *x = if *x == UNKNOWN { y } else { *x };
                }
                for p in [self.pos[i], self.pos[j]] {
                    if let Some(v) = mi.get_mut(p) {
                        *v = AGENT;
                    }
                }
                pairs += 1;
            }
        }
        pairs
    }

    /// A goal group's merge `[FREE]`: the union of the members' maps (ring `Wall`, `Agent`
    /// read as `Free`), `Agent` at exactly the members' cells, written into every member's
    /// map. Returns the merged map.
    #[cfg(test)]
    pub(crate) fn group_merge(&mut self, members: &[usize]) -> Vec<u8> {
        let mut g = Vec::new();
        self.group_merge_into(members, &mut g);
        g
    }

    /// [`group_merge`](Self::group_merge) into `g` (its allocation reused).
    pub(crate) fn group_merge_into(&mut self, members: &[usize], g: &mut Vec<u8>) {
        let dims = self.dims;
        g.clear();
        g.resize(dims.len(), UNKNOWN);
        union_into(g, dims, members.iter().map(|&k| self.map(k)));
        for &k in members {
            if let Some(v) = self.pos.get(k).and_then(|&p| g.get_mut(p)) {
                *v = AGENT;
            }
        }
        let len = dims.len();
        let mut last = usize::MAX;
        for &k in members {
            // The leader is listed twice: its map is written once.
            if k != last {
                if let Some(m) = self.maps.get_mut(k * len..(k + 1) * len) {
                    m.copy_from_slice(g);
                }
            }
            last = k;
        }
    }
}

/// `out :=` ring `Wall`, every other cell the first known value of `maps` (`Agent` read as
/// `Free`); `out` is all `Unknown` on entry.
pub(crate) fn union_into<'a>(out: &mut [u8], dims: Dims, maps: impl Iterator<Item = &'a [u8]>) {
    for m in maps {
        // Unconditional stores, so that the loop runs on whole vectors.
        for (o, &v) in out.iter_mut().zip(m) {
            let v = if v == AGENT { FREE } else { v };
            *o = if *o == UNKNOWN { v } else { *o };
        }
    }
    ring_walls(out, dims);
}

/// Writes `Wall` on the ring of `out` (row 0, the last row, column 0, the last column).
pub(crate) fn ring_walls(out: &mut [u8], dims: Dims) {
    let (rows, cols) = (dims.rows, dims.cols);
    if let Some(top) = out.get_mut(..cols) {
        top.fill(WALL);
    }
    if let Some(bottom) = out.get_mut((rows.saturating_sub(1)) * cols..rows * cols) {
        bottom.fill(WALL);
    }
    for r in 1..rows.saturating_sub(1) {
        for c in [r * cols, r * cols + cols - 1] {
            if let Some(v) = out.get_mut(c) {
                *v = WALL;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3x9 open corridor row between walls: robots at columns 1, 4 and 7 of row 1.
    fn corridor() -> Team {
        let dims = Dims { rows: 3, cols: 9 };
        let truth = (0..27)
            .map(|i| i / 9 == 1 && i % 9 != 0 && i % 9 != 8)
            .collect();
        Team::new(dims, truth, 1, 3, &[10, 13, 16])
    }

    #[test]
    fn broadcast_counts_ordered_pairs_and_chains_along_indices() {
        let mut t = corridor();
        // 0-1 and 1-2 are 3 apart (in range), 0-2 6 apart (not): ordered pairs (0,1),
        // (1,0), (1,2), (2,1).
        assert_eq!(t.broadcast(), 4);
        // Robot 1 pulled robot 2's cells; robot 0 pulled from 1 before that: it does not
        // know (1,6), which only robot 2 saw.
        assert_eq!(t.map(1)[15], FREE);
        assert_eq!(t.map(0)[15], UNKNOWN);
        // Robot 2 got robot 1's map after 1 pulled robot 0's: a chain against the index
        // order does not run in one call, but 1 < 2, so 2 knows robot 0's west cell.
        assert_eq!(t.map(2)[9], WALL);
        assert_eq!(
            t.map(2)[10],
            AGENT,
            "robot 0's mark came with robot 1's map"
        );
        assert_eq!(t.map(0)[16], UNKNOWN);
    }

    #[test]
    fn group_merge_marks_exactly_the_members() {
        let mut t = corridor();
        t.broadcast();
        let g = t.group_merge(&[0, 1]);
        assert_eq!(g[10], AGENT);
        assert_eq!(g[13], AGENT);
        assert_eq!(g[16], FREE, "robot 2 is not a member: its cell reads free");
        assert_eq!(t.map(0), &g[..]);
        assert_eq!(t.map(1), &g[..]);
        assert!(
            g.iter()
                .enumerate()
                .all(|(i, &v)| !dims_ring(i) || v == WALL)
        );
    }

    fn dims_ring(i: usize) -> bool {
        Dims { rows: 3, cols: 9 }.on_ring(i)
    }
}
