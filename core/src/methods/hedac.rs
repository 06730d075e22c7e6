//! `hedac` — the heat-equation-driven field of Crnkovic, Ivic and Zovko 2023 (docs/model.md §6).
//!
//! At the start of each round a field `u` is relaxed with Jacobi sweeps from zero; unknown
//! cells are its sources. Each agent then steps to the free or unknown, unoccupied neighbour
//! (S, N, E, W) with the strictly greatest `u`. The number type of the field is a parameter
//! ([`FieldNum`]): `f64` as published, `f32`, or 16.16 fixed point for FPU-less cores.

use core::fmt::Debug;

use fixed::types::I16F16;

use crate::grid::{Cell, Dir};
use crate::methods::{Method, MethodKind, ParamError, Properties, StopPolicy};
use crate::search::{BfsView, Layout};
use crate::sense::AgentId;
use crate::stop::StopReason;
use crate::team::TeamView;

/// The published alpha.
pub const DEFAULT_ALPHA: f64 = 10.0;
/// The published number of Jacobi sweeps per round.
pub const DEFAULT_ITERATIONS: u32 = 100;
/// Largest accepted number of sweeps per round.
pub const MAX_ITERATIONS: u32 = crate::error::MAX_HEDAC_ITERATIONS;
/// Rounds without any move (over the whole run) after which HEDAC stops as `stalled`.
pub const STALL_ROUNDS: u32 = 10;

/// The number type of the HEDAC field.
pub trait FieldNum: Copy + PartialOrd + Debug {
    /// 0.
    const ZERO: Self;
    /// Converts (saturating where the type is bounded).
    fn from_f64(v: f64) -> Self;
    /// `self + other` (saturating where bounded).
    fn add(self, other: Self) -> Self;
    /// `self / other`, `other > 0` (saturating where bounded).
    fn div(self, other: Self) -> Self;
}

impl FieldNum for f64 {
    const ZERO: Self = 0.0;
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        self + other
    }
    #[inline(always)]
    fn div(self, other: Self) -> Self {
        self / other
    }
}

impl FieldNum for f32 {
    const ZERO: Self = 0.0;
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        self + other
    }
    #[inline(always)]
    fn div(self, other: Self) -> Self {
        self / other
    }
}

impl FieldNum for I16F16 {
    const ZERO: Self = I16F16::ZERO;
    fn from_f64(v: f64) -> Self {
        I16F16::saturating_from_num(v)
    }
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        self.saturating_add(other)
    }
    #[inline(always)]
    fn div(self, other: Self) -> Self {
        // A zero denominator (alpha 0 on a cell with no open neighbour) saturates instead
        // of panicking: `saturating_div` panics on division by zero.
        match self.checked_div(other) {
            Some(q) => q,
            None if other == I16F16::ZERO && self == I16F16::ZERO => I16F16::ZERO,
            None if (self < I16F16::ZERO) != (other < I16F16::ZERO) => I16F16::MIN,
            None => I16F16::MAX,
        }
    }
}

/// The number type of HEDAC's field, chosen at run time ([`Params::hedac_field`](super::Params)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum HedacField {
    /// 64-bit float, as published.
    #[default]
    F64,
    /// 32-bit float.
    F32,
    /// 16.16 fixed point ([`I16F16`]), for cores without an FPU.
    Fixed,
}

impl HedacField {
    /// Every field type.
    pub const ALL: [HedacField; 3] = [HedacField::F64, HedacField::F32, HedacField::Fixed];

    /// The name the CLI and the outputs use: `f64`, `f32` or `fixed`.
    pub const fn name(self) -> &'static str {
        match self {
            HedacField::F64 => "f64",
            HedacField::F32 => "f32",
            HedacField::Fixed => "fixed",
        }
    }
}

impl core::fmt::Display for HedacField {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for HedacField {
    type Err = UnknownField;

    fn from_str(s: &str) -> Result<Self, UnknownField> {
        HedacField::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or(UnknownField)
    }
}

/// A field type name that is not `f64`, `f32` or `fixed`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownField;

impl core::fmt::Display for UnknownField {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("unknown HEDAC field type (expected f64, f32 or fixed)")
    }
}

/// HEDAC with a field of `T`, for maps of at most `CELLS` cells.
#[derive(Clone, Debug)]
pub struct Hedac<T, const CELLS: usize> {
    alpha: f64,
    iterations: u32,
    /// Two Jacobi buffers; `u_in_a` says which holds the final field.
    a: [T; CELLS],
    b: [T; CELLS],
    u_in_a: bool,
    source: [T; CELLS],
    den: [T; CELLS],
    open: [bool; CELLS],
}

impl<T: FieldNum, const CELLS: usize> Hedac<T, CELLS> {
    /// HEDAC with `alpha` and `iterations` sweeps per round, checked: alpha must be finite
    /// and above 0 and `iterations` at most [`MAX_ITERATIONS`].
    pub fn try_new(alpha: f64, iterations: u32) -> Result<Self, ParamError> {
        if !(alpha.is_finite() && alpha > 0.0) {
            return Err(ParamError::HedacAlpha(alpha));
        }
        if iterations > MAX_ITERATIONS {
            return Err(ParamError::HedacIterations(iterations));
        }
        Ok(Self::new(alpha, iterations))
    }

    /// HEDAC with `alpha` and `iterations` sweeps per round, unchecked: an alpha that is not
    /// finite and above 0 gives a meaningless field (never a panic); [`try_new`](Self::try_new)
    /// rejects it.
    pub fn new(alpha: f64, iterations: u32) -> Self {
        Hedac {
            alpha,
            iterations,
            a: [T::ZERO; CELLS],
            b: [T::ZERO; CELLS],
            u_in_a: true,
            source: [T::ZERO; CELLS],
            den: [T::ZERO; CELLS],
            open: [false; CELLS],
        }
    }

    /// The field computed at the start of the current round (0 on the outer ring).
    pub fn field(&self) -> &[T] {
        if self.u_in_a { &self.a } else { &self.b }
    }

    /// Recomputes the field from the team's map (what `begin_round` does).
    pub fn compute<const AGENTS: usize>(&mut self, team: &TeamView<AGENTS>) {
        self.compute_with(team, true);
    }

    /// [`compute`](Self::compute); with `settle`, the sweeps stop early once one changes no
    /// cell, which leaves the same field: from a sweep that reproduces its input exactly, every
    /// further sweep does too (the same arithmetic on the same numbers), so only the last one,
    /// which also keeps the blocked cells, remains to be done. From `u = 0` the f64 field of a
    /// 15x15 maze settles after some 30 to 60 of the 100 sweeps.
    fn compute_with<const AGENTS: usize>(&mut self, team: &TeamView<AGENTS>, settle: bool) {
        let map = team.map();
        let dims = map.dims();
        let n = dims.len();
        let (rows, cols) = (dims.rows(), dims.cols());
        let s = T::from_f64(map.known_count() as f64);
        for ((c, open), source) in dims
            .cells()
            .zip(self.open.iter_mut())
            .zip(self.source.iter_mut())
        {
            *open = map.is_passable(c, true);
            *source = if map.is_unknown(c) { s } else { T::ZERO };
        }
        let open = &self.open;
        let is_open = |i: usize| open.get(i).copied().unwrap_or(false);
        for r in 0..rows {
            for c in 0..cols {
                let i = r * cols + c;
                let open_neighbours = usize::from(r + 1 < rows && is_open(i + cols))
                    + usize::from(r > 0 && is_open(i.wrapping_sub(cols)))
                    + usize::from(c + 1 < cols && is_open(i + 1))
                    + usize::from(c > 0 && is_open(i.wrapping_sub(1)));
                if let Some(d) = self.den.get_mut(i) {
                    *d = T::from_f64(open_neighbours as f64 + self.alpha);
                }
            }
        }
        self.a.iter_mut().take(n).for_each(|v| *v = T::ZERO);
        self.b.iter_mut().take(n).for_each(|v| *v = T::ZERO);
        self.u_in_a = true;
        if rows < 3 || cols < 3 {
            return;
        }
        let mut it = 0;
        while it < self.iterations {
            let last = it + 1 == self.iterations;
            let (src, dst) = if self.u_in_a {
                (&self.a, &mut self.b)
            } else {
                (&self.b, &mut self.a)
            };
            let changed = sweep(
                src,
                dst,
                &self.source,
                &self.den,
                &self.open,
                rows,
                cols,
                last,
            );
            self.u_in_a = !self.u_in_a;
            it = if settle && !changed && !last {
                // Settled: skip to the last sweep.
                self.iterations - 1
            } else {
                it + 1
            };
        }
    }
}

/// One Jacobi sweep over the interior: `dst = (W + E + N + S + source) / den`, summed in the
/// published order. Intermediate sweeps keep only open cells (a blocked cell never feeds a
/// neighbour); the last one keeps every interior cell, since a cell vacated during the round
/// is read. The outer ring stays 0. Returns whether any cell changed (a blocked cell is 0
/// before and after an intermediate sweep).
///
/// The interior rows are swept as one run of indices, from `(1, 1)` to `(rows - 2, cols - 2)`,
/// over nine slices of one length, so the loop has no bounds checks and vectorises; each
/// cell's arithmetic is the same as row by row, so the field is the same bit for bit. The
/// run also passes over the ring cells at the ends of the interior rows, which are set back
/// to 0 afterwards (a closed ring is blocked, so they are 0 in an intermediate sweep anyway).
/// Only the rows whose neighbours fit in the buffers are swept (a map larger than the
/// method's capacity: the rows beyond it keep 0).
#[allow(
    clippy::too_many_arguments,
    clippy::needless_range_loop,
    reason = "one hot loop over the field's parts, indexed (see below)"
)]
#[expect(
    clippy::indexing_slicing,
    reason = "every slice is re-sliced to the loop's length m (checked, so no panic path on \
              targets where the compiler cannot prove the lengths equal) and indexed below m: \
              no index can fail, and on x86-64 the compiler drops every check and unrolls the \
              vectorised loop (a zip of the nine slices vectorised without unrolling: 7% \
              more instructions on 63x63)"
)]
#[inline(never)]
fn sweep<T: FieldNum>(
    src: &[T],
    dst: &mut [T],
    source: &[T],
    den: &[T],
    open: &[bool],
    rows: usize,
    cols: usize,
    last: bool,
) -> bool {
    let len = src
        .len()
        .min(dst.len())
        .min(source.len())
        .min(den.len())
        .min(open.len());
    // The last interior row whose row below fits in the buffers.
    let last_row = rows
        .saturating_sub(2)
        .min((len / cols.max(1)).saturating_sub(2));
    if last_row == 0 || cols < 3 {
        return false;
    }
    let start = cols + 1;
    let end = (last_row + 1) * cols - 1;
    let (Some(w), Some(e), Some(n), Some(s), Some(mid)) = (
        src.get(start - 1..end - 1),
        src.get(start + 1..end + 1),
        src.get(start - cols..end - cols),
        src.get(start + cols..end + cols),
        src.get(start..end),
    ) else {
        return false;
    };
    let (Some(out), Some(q), Some(d), Some(o)) = (
        dst.get_mut(start..end),
        source.get(start..end),
        den.get(start..end),
        open.get(start..end),
    ) else {
        return false;
    };
    let mut changed = false;
    // Every slice re-sliced to the loop's length: the compiler drops the checks.
    let m = mid.len();
    let (Some(w), Some(e), Some(n), Some(s), Some(q), Some(d), Some(o), Some(out)) = (
        w.get(..m),
        e.get(..m),
        n.get(..m),
        s.get(..m),
        q.get(..m),
        d.get(..m),
        o.get(..m),
        out.get_mut(..m),
    ) else {
        return false;
    };
    for k in 0..m {
        // Branch-free: every cell's arithmetic, the blocked ones' dropped.
        let u = w[k].add(e[k]).add(n[k]).add(s[k]).add(q[k]).div(d[k]);
        let v = if last || o[k] { u } else { T::ZERO };
        changed |= v != mid[k];
        out[k] = v;
    }
    // The ring cells the run passed over: (r, cols - 1) and (r + 1, 0), side by side.
    for r in 1..last_row {
        if let Some(pair) = dst.get_mut((r + 1) * cols - 1..(r + 1) * cols + 1) {
            pair.fill(T::ZERO);
        }
    }
    changed
}

/// What hedac declares about itself: no goals, and its agents always move, so they stall rather
/// than get stuck, and a run with nothing reachable left would never end by HEDAC's own rules.
const PROPERTIES: Properties = Properties::builtin(MethodKind::Hedac)
    .with_goals(false)
    .with_stop_policy(StopPolicy::new(STALL_ROUNDS, StopReason::Stalled, true));

impl<T: FieldNum, const CELLS: usize, const AGENTS: usize, S: Layout> Method<AGENTS, S>
    for Hedac<T, CELLS>
{
    fn properties(&self) -> Properties {
        PROPERTIES
    }

    fn begin_round(&mut self, team: &TeamView<AGENTS>) {
        self.compute(team);
    }

    fn assign(&mut self, _team: &mut TeamView<AGENTS>, _bfs: &mut BfsView<'_, S>, _initial: bool) {}

    fn next_cell(
        &mut self,
        team: &TeamView<AGENTS>,
        agent: AgentId,
        _bfs: &mut BfsView<'_, S>,
    ) -> Option<Cell> {
        let map = team.map();
        let dims = map.dims();
        let at = team.position(agent);
        let u = self.field();
        let mut best: Option<(Cell, T)> = None;
        for d in Dir::SNEW {
            let Some(y) = dims.step(at, d) else { continue };
            if !map.is_passable(y, true) {
                continue;
            }
            let Some(&v) = u.get(y.index()) else { continue };
            if best.is_none_or(|(_, b)| v > b) {
                best = Some((y, v));
            }
        }
        best.map(|(c, _)| c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::Bfs;
    use crate::team::Team;
    use crate::team::team_from_ascii;

    #[test]
    fn zero_field_takes_the_first_legal_neighbour_s_n_e_w() {
        // With no sweeps the field is 0 everywhere: the first legal neighbour in S, N, E, W.
        let mut team: Team<64, 2> = team_from_ascii("#####\n#...#\n#.0.#\n#.1.#\n#####", 2);
        let mut h: Hedac<f64, 64> = Hedac::new(10.0, 0);
        Method::<2>::begin_round(&mut h, &team);
        let d = team.dims();
        let step = Method::<2>::next_cell(&mut h, &team, 0, &mut Bfs::<64>::new().view());
        // S holds agent 1 (anti-collision), so N.
        assert_eq!(step.map(|c| d.coords(c)), Some((1, 2)));
        team.map.set_occupied(d.cell(3, 2).unwrap(), false);
        let step = Method::<2>::next_cell(&mut h, &team, 0, &mut Bfs::<64>::new().view());
        assert_eq!(step.map(|c| d.coords(c)), Some((3, 2)));
    }

    #[test]
    fn a_settled_field_is_the_field_of_every_sweep() {
        use crate::{Config, Explorer, maze};
        use rand_core::SeedableRng;
        for seed in 0..12u64 {
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
            let p = [0.85, 0.15, 0.5][seed as usize % 3];
            let side = [9, 15, 21][seed as usize % 3];
            let mut world: crate::grid::Grid<441> =
                maze::generate(side, side, p, &mut rng).unwrap();
            let mut starts = heapless::Vec::<_, 4>::new();
            maze::place_agents(&world, 1 + seed as usize % 4, &mut rng, &mut starts).unwrap();
            let mut ex: Explorer<441, 4, Hedac<f64, 441>> =
                Explorer::new(&world, &starts, Hedac::new(10.0, 100), Config::default()).unwrap();
            let mut settled = 0;
            for _ in 0..60 {
                for iterations in [0, 1, 2, 40, 100, 250] {
                    let mut fast: Hedac<f64, 441> = Hedac::new(10.0, iterations);
                    let mut full: Hedac<f64, 441> = Hedac::new(10.0, iterations);
                    fast.compute_with(ex.team(), true);
                    full.compute_with(ex.team(), false);
                    assert_eq!(
                        fast.field(),
                        full.field(),
                        "seed {seed}, {iterations} sweeps"
                    );
                    let mut f32s: Hedac<f32, 441> = Hedac::new(10.0, iterations);
                    let mut f32f: Hedac<f32, 441> = Hedac::new(10.0, iterations);
                    f32s.compute_with(ex.team(), true);
                    f32f.compute_with(ex.team(), false);
                    assert_eq!(f32s.field(), f32f.field());
                    let mut fxs: Hedac<I16F16, 441> = Hedac::new(10.0, iterations);
                    let mut fxf: Hedac<I16F16, 441> = Hedac::new(10.0, iterations);
                    fxs.compute_with(ex.team(), true);
                    fxf.compute_with(ex.team(), false);
                    assert_eq!(fxs.field(), fxf.field());
                }
                settled += 1;
                if ex.step_round(&mut world).unwrap().is_some() {
                    break;
                }
            }
            assert!(settled > 1);
        }
    }

    /// The published relaxation written plainly, row by row over the interior, for every
    /// sweep (no settling): the model the vectorised sweep must equal bit for bit.
    fn plain_field<T: FieldNum, const CELLS: usize>(
        team: &TeamView<4>,
        alpha: f64,
        iterations: u32,
    ) -> [T; CELLS] {
        let map = team.map();
        let d = map.dims();
        let (rows, cols) = (d.rows(), d.cols());
        let open = |r: usize, c: usize| map.is_passable(d.cell(r, c).unwrap(), true);
        let mut u = [T::ZERO; CELLS];
        let s = T::from_f64(map.known_count() as f64);
        for it in 0..iterations {
            let mut next = [T::ZERO; CELLS];
            for r in 1..rows - 1 {
                for c in 1..cols - 1 {
                    let i = r * cols + c;
                    let den = usize::from(open(r + 1, c))
                        + usize::from(open(r - 1, c))
                        + usize::from(open(r, c + 1))
                        + usize::from(open(r, c - 1));
                    let src = if map.is_unknown(d.cell(r, c).unwrap()) {
                        s
                    } else {
                        T::ZERO
                    };
                    let v = u[i - 1]
                        .add(u[i + 1])
                        .add(u[i - cols])
                        .add(u[i + cols])
                        .add(src)
                        .div(T::from_f64(den as f64 + alpha));
                    if it + 1 == iterations || open(r, c) {
                        next[i] = v;
                    }
                }
            }
            u = next;
        }
        u
    }

    #[test]
    fn the_field_is_the_plain_relaxation_bit_for_bit() {
        // Generated mazes of both densities and odd shapes, partly explored, some with ring
        // cells learned free (the sweep's run passes over the ring): f64, f32 and 16.16 fields
        // equal the row-by-row relaxation exactly, after 1, 2, 7 and 100 sweeps.
        use crate::grid::Terrain;
        use crate::{Config, Explorer, maze};
        use rand_core::SeedableRng;
        for seed in 0..18u64 {
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
            let p = [0.85, 0.15, 0.5][seed as usize % 3];
            let (rows, cols) = [(15, 15), (9, 21), (21, 5), (3, 5)][seed as usize % 4];
            let agents = if rows * cols < 50 {
                1
            } else {
                1 + seed as usize % 4
            };
            let mut world: crate::grid::Grid<441> =
                maze::generate(rows, cols, p, &mut rng).unwrap();
            let mut starts = heapless::Vec::<_, 4>::new();
            maze::place_agents(&world, agents, &mut rng, &mut starts).unwrap();
            let mut ex: Explorer<441, 4, Hedac<f64, 441>> =
                Explorer::new(&world, &starts, Hedac::new(10.0, 100), Config::default()).unwrap();
            for round in 0..6 {
                let mut team = ex.team().clone();
                if seed % 2 == 1 && round % 2 == 1 {
                    let d = team.dims();
                    for c in d.cells().filter(|&c| d.is_ring(c)).step_by(3) {
                        team.map.learn(c, Terrain::Free);
                    }
                }
                for iterations in [1, 2, 7, 100] {
                    let alpha = [10.0, 0.5][iterations as usize % 2];
                    let mut h: Hedac<f64, 441> = Hedac::new(alpha, iterations);
                    h.compute(&team);
                    let want: [f64; 441] = plain_field(&team, alpha, iterations);
                    assert_eq!(h.field(), &want[..], "seed {seed}, {iterations} sweeps");
                    let mut h: Hedac<f32, 441> = Hedac::new(alpha, iterations);
                    h.compute(&team);
                    let want: [f32; 441] = plain_field(&team, alpha, iterations);
                    assert_eq!(h.field(), &want[..], "f32, seed {seed}");
                    let mut h: Hedac<I16F16, 441> = Hedac::new(alpha, iterations);
                    h.compute(&team);
                    let want: [I16F16; 441] = plain_field(&team, alpha, iterations);
                    assert_eq!(h.field(), &want[..], "I16F16, seed {seed}");
                }
                if ex.step_round(&mut world).unwrap().is_some() {
                    break;
                }
            }
        }
    }

    #[test]
    fn the_field_pulls_towards_unknown_cells() {
        let team: Team<64, 1> = team_from_ascii("#######\n#??.0.#\n#######", 2);
        let mut h: Hedac<f64, 64> = Hedac::new(10.0, 100);
        Method::<1>::begin_round(&mut h, &team);
        let d = team.dims();
        let u = |r, c| h.field()[d.cell(r, c).unwrap().index()];
        assert!(u(1, 1) > u(1, 2) && u(1, 2) > u(1, 3) && u(1, 3) > u(1, 5));
        let step = Method::<1>::next_cell(&mut h, &team, 0, &mut Bfs::<64>::new().view());
        assert_eq!(step.map(|c| d.coords(c)), Some((1, 3)));
        // f32 and fixed point agree here.
        let mut h32: Hedac<f32, 64> = Hedac::new(10.0, 100);
        Method::<1>::begin_round(&mut h32, &team);
        assert_eq!(
            Method::<1>::next_cell(&mut h32, &team, 0, &mut Bfs::<64>::new().view()),
            step
        );
        let mut hfx: Hedac<I16F16, 64> = Hedac::new(10.0, 100);
        Method::<1>::begin_round(&mut hfx, &team);
        assert_eq!(
            Method::<1>::next_cell(&mut hfx, &team, 0, &mut Bfs::<64>::new().view()),
            step
        );
    }
}
