//! HEDAC under the p2 model: every robot computes the field on its own map with every cell
//! outside its region walled off, and steps up it; a robot with no reachable unknown cell
//! in its region falls back to an nf goal and follows its SNEW path. docs/paper2.md §6.

use super::grid::{AGENT, Dims, FREE, INF, SNEW, Search, UNKNOWN, WALL};
use super::team::Team;

/// The field of docs/model.md §6 on `a` (alpha, `iterations` Jacobi sweeps from 0), f64, as
/// written: every cell, every neighbour. The reference [`Field::compute`] is checked against.
#[cfg(test)]
pub(crate) fn field(a: &[u8], dims: Dims, alpha: f64, iterations: u32, u: &mut Vec<f64>) {
    let len = dims.len();
    let known = a.iter().filter(|&&v| v != UNKNOWN).count() as f64;
    let open: Vec<f64> = a
        .iter()
        .map(|&v| if v == FREE || v == UNKNOWN { 1.0 } else { 0.0 })
        .collect();
    // Neighbours inside the grid, and each cell's denominator.
    let nbrs: Vec<[usize; 4]> = (0..len)
        .map(|x| {
            let mut n = [usize::MAX; 4];
            for (slot, d) in n.iter_mut().zip(SNEW) {
                if let Some(y) = dims.offset(x, d, 1) {
                    *slot = y;
                }
            }
            n
        })
        .collect();
    let src: Vec<f64> = a
        .iter()
        .map(|&v| if v == UNKNOWN { known } else { 0.0 })
        .collect();
    let den: Vec<f64> = nbrs
        .iter()
        .map(|n| {
            n.iter()
                .map(|&y| open.get(y).copied().unwrap_or(0.0))
                .sum::<f64>()
                + alpha
        })
        .collect();
    u.clear();
    u.resize(len, 0.0);
    let mut next = vec![0.0; len];
    for _ in 0..iterations {
        for (x, out) in next.iter_mut().enumerate() {
            let mut s = src.get(x).copied().unwrap_or(0.0);
            if let Some(n) = nbrs.get(x) {
                for &y in n {
                    s += open.get(y).copied().unwrap_or(0.0) * u.get(y).copied().unwrap_or(0.0);
                }
            }
            *out = s / den.get(x).copied().unwrap_or(alpha);
        }
        std::mem::swap(u, &mut next);
    }
}

/// The field of docs/model.md §6, computed as [`field`] does to the last bit, with its buffers
/// kept between calls. Every value is finite and at least 0, so a closed neighbour's term
/// `0 x u` adds `+0` and changes no sum: a sweep adds the open neighbours only, in SNEW order,
/// over the open cells only (only they feed other cells); the closed cells' values, which
/// the step still reads, come from the last sweep, done over every cell.
#[derive(Debug, Default)]
pub(crate) struct Field {
    /// The field, one value per cell.
    pub(crate) u: Vec<f64>,
    /// The open cells.
    cells: Vec<usize>,
    /// Each cell's place in `cells` (`usize::MAX`: closed).
    place: Vec<usize>,
    /// Per open cell: its source, its denominator and its open neighbours' places in SNEW
    /// order, padded with the place of a value that stays `+0`.
    src: Vec<f64>,
    den: Vec<f64>,
    nbrs: Vec<[u32; 4]>,
    cur: Vec<f64>,
    next: Vec<f64>,
}

impl Field {
    pub(crate) fn compute(&mut self, a: &[u8], dims: Dims, alpha: f64, iterations: u32) {
        let len = dims.len();
        let (rows, cols) = (dims.rows, dims.cols);
        let known = a.iter().filter(|&&v| v != UNKNOWN).count() as f64;
        let is_open = |v: Option<&u8>| v.is_some_and(|&v| v == FREE || v == UNKNOWN);
        self.cells.clear();
        self.place.clear();
        self.place.resize(len, usize::MAX);
        for (x, v) in a.iter().enumerate() {
            if is_open(Some(v)) {
                if let Some(p) = self.place.get_mut(x) {
                    *p = self.cells.len();
                }
                self.cells.push(x);
            }
        }
        let zero = self.cells.len() as u32;
        let nbrs_of = |x: usize| {
            let (r, c) = (x / cols, x % cols);
            [
                (r + 1 < rows).then(|| x + cols),
                (r > 0).then(|| x.wrapping_sub(cols)),
                (c + 1 < cols).then(|| x + 1),
                (c > 0).then(|| x.wrapping_sub(1)),
            ]
        };
        self.src.clear();
        self.den.clear();
        self.nbrs.clear();
        for &x in &self.cells {
            let mut slots = [zero; 4];
            let mut k = 0;
            let mut den = 0.0;
            for y in nbrs_of(x).into_iter().flatten() {
                if is_open(a.get(y)) {
                    den += 1.0;
                    if let Some(s) = slots.get_mut(k) {
                        *s = self.place.get(y).copied().unwrap_or(0) as u32;
                    }
                    k += 1;
                }
            }
            self.src.push(if a.get(x) == Some(&UNKNOWN) {
                known
            } else {
                0.0
            });
            self.den.push(den + alpha);
            self.nbrs.push(slots);
        }
        let m = self.cells.len();
        self.cur.clear();
        self.cur.resize(m + 1, 0.0);
        self.next.clear();
        self.next.resize(m + 1, 0.0);
        for _ in 1..iterations {
            for (i, out) in self.next.iter_mut().take(m).enumerate() {
                let (Some(&src), Some(&den), Some(n)) =
                    (self.src.get(i), self.den.get(i), self.nbrs.get(i))
                else {
                    continue;
                };
                let at = |j: u32| self.cur.get(j as usize).copied().unwrap_or(0.0);
                *out = (src + at(n[0]) + at(n[1]) + at(n[2]) + at(n[3])) / den;
            }
            std::mem::swap(&mut self.cur, &mut self.next);
        }
        self.u.clear();
        self.u.resize(len, 0.0);
        if iterations == 0 {
            return;
        }
        // The last sweep, every cell, from the open cells' values of the sweep before.
        for (x, out) in self.u.iter_mut().enumerate() {
            let mut s = if a.get(x) == Some(&UNKNOWN) {
                known
            } else {
                0.0
            };
            let mut den = 0.0;
            for y in nbrs_of(x).into_iter().flatten() {
                if let Some(&p) = self.place.get(y).filter(|&&p| p != usize::MAX) {
                    den += 1.0;
                    s += self.cur.get(p).copied().unwrap_or(0.0);
                }
            }
            *out = s / (den + alpha);
        }
    }
}

/// Robot `k`'s next cell (its own if none): the field on its walled-off map, or its nf
/// fallback's path.
pub(crate) fn step(
    team: &mut Team,
    k: usize,
    alpha: f64,
    iterations: u32,
    search: &mut Search,
    fld: &mut Field,
) -> usize {
    let dims = team.dims;
    let at = team.pos.get(k).copied().unwrap_or(0);
    let a: Vec<u8> = team
        .map(k)
        .iter()
        .zip(team.region(k))
        .map(|(&v, &inr)| if inr { v } else { WALL })
        .collect();
    fld.compute(&a, dims, alpha, iterations);
    let u = &mut fld.u;
    let reachable = search.bfs_until(
        dims,
        at,
        |c| a.get(c).is_some_and(|&v| v != WALL && v != AGENT),
        |c| a.get(c) == Some(&UNKNOWN),
    ) != INF;
    if !reachable {
        fallback_goal(team, k, search);
        let goal = team.goal.get(k).copied().unwrap_or(at);
        let m = team.map(k);
        search.bfs_until(
            dims,
            at,
            |c| m.get(c).is_some_and(|&v| v != WALL && v != AGENT),
            |c| c == goal,
        );
        for &x in search.path(dims, goal, &SNEW) {
            if let Some(v) = u.get_mut(x) {
                *v = f64::INFINITY;
            }
        }
    }
    let (m, visits) = (team.map(k), team.visits(k));
    let mut best = (f64::NEG_INFINITY, at);
    for d in SNEW {
        let Some(y) = dims.offset(at, d, 1) else {
            continue;
        };
        let open = m.get(y).is_some_and(|&v| v == UNKNOWN || v == FREE)
            && visits.get(y).is_some_and(|&c| c <= 4);
        let uy = u.get(y).copied().unwrap_or(f64::NEG_INFINITY);
        if open && uy > best.0 {
            best = (uy, y);
        }
    }
    best.1
}

/// The nf rule for robot `k` alone on its own map (an unknown goal is kept; a map without
/// unknown cells leaves the goal as it is).
fn fallback_goal(team: &mut Team, k: usize, search: &mut Search) {
    let dims = team.dims;
    let at = team.pos.get(k).copied().unwrap_or(0);
    let m = team.map(k);
    if !m.contains(&UNKNOWN) {
        return;
    }
    let goal = team.goal.get(k).copied().unwrap_or(at);
    if m.get(goal) == Some(&UNKNOWN) {
        return;
    }
    search.bfs(dims, at, |c| {
        m.get(c).is_some_and(|&v| v != WALL && v != AGENT)
    });
    let mut best: Option<(usize, u32)> = None;
    for &x in team.region_order(k) {
        let d = search.at(x);
        if x != at && m.get(x) == Some(&UNKNOWN) && d != INF && best.is_none_or(|(_, b)| d < b) {
            best = Some((x, d));
        }
    }
    let g = best.map_or(at, |(x, _)| x);
    if let Some(gk) = team.goal.get_mut(k) {
        *gk = g;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_is_largest_next_to_unknown_cells() {
        // A corridor of 5 free cells, the last unknown.
        let dims = Dims { rows: 3, cols: 7 };
        let mut a = vec![WALL; 21];
        a[8..12].fill(FREE);
        a[12] = UNKNOWN;
        let mut u = Vec::new();
        field(&a, dims, 10.0, 100, &mut u);
        assert!(u[11] > u[10] && u[10] > u[9] && u[9] > u[8], "{u:?}");
        assert!(u[8] > 0.0);
    }

    #[test]
    fn the_open_cells_field_is_the_reference_one_to_the_bit() {
        let dims = Dims { rows: 13, cols: 17 };
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut fld = Field::default();
        let mut u = Vec::new();
        for case in 0..60 {
            let a: Vec<u8> = (0..dims.len())
                .map(|i| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    if dims.on_ring(i) {
                        WALL
                    } else {
                        [UNKNOWN, FREE, FREE, WALL, AGENT][(x % 5) as usize]
                    }
                })
                .collect();
            let iterations = [100, 1, 0, 7][case % 4];
            field(&a, dims, 10.0, iterations, &mut u);
            fld.compute(&a, dims, 10.0, iterations);
            let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&fld.u), bits(&u), "case {case}");
        }
    }
}
