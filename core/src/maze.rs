//! The maze generator of docs/model.md §7 and the placement of agents on distinct free cells.
//!
//! Generic over rand_core's [`Rng`]; the host seeds it with `Xoshiro256PlusPlus`.
//!
//! ```
//! use mazeswarm_core::maze::generate;
//! use rand_core::SeedableRng;
//! let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
//! let g: mazeswarm_core::grid::Grid<225> = generate(15, 15, 0.85, &mut rng).unwrap();
//! assert_eq!((g.dims().rows(), g.dims().cols()), (15, 15));
//! ```

use heapless::Vec;
use rand_core::Rng;

use crate::error::SetupError;
use crate::grid::{Cell, Dims, Dir, Grid, Terrain};
use crate::util::{below, unit_f64};

/// The side of the grid `generate` makes for a requested side: `2 * floor(n / 2) + 1`.
pub const fn generated_side(n: usize) -> usize {
    2 * (n / 2) + 1
}

/// Generates a maze of about `rows x cols` with obstacle probability `p` (docs/model.md §7).
pub fn generate<const CELLS: usize, R: Rng + ?Sized>(
    rows: usize,
    cols: usize,
    p: f64,
    rng: &mut R,
) -> Result<Grid<CELLS>, SetupError> {
    let mut grid = Grid::empty();
    generate_into(&mut grid, rows, cols, p, rng)?;
    Ok(grid)
}

/// [`generate`] into an existing grid, so a small target never holds two copies of a maze.
/// Besides the grid it needs one `u16` per cell of scratch (on the stack).
pub fn generate_into<const CELLS: usize, R: Rng + ?Sized>(
    grid: &mut Grid<CELLS>,
    rows: usize,
    cols: usize,
    p: f64,
    rng: &mut R,
) -> Result<(), SetupError> {
    if !(0.0..=1.0).contains(&p) {
        return Err(SetupError::ObstacleProbability(p));
    }
    let (gr, gc) = (generated_side(rows), generated_side(cols));
    if rows < 3 || cols < 3 {
        return Err(SetupError::MazeTooSmall { rows, cols });
    }
    let too_large = SetupError::MazeTooLarge {
        rows: gr,
        cols: gc,
        capacity: CELLS,
    };
    let dims = Dims::new(gr, gc).ok_or(too_large)?;
    if !grid.reset(dims) {
        return Err(too_large);
    }
    // At least 1 each (rows and cols are at least 3): no division by zero below.
    let (lr, lc) = (rows / 2, (cols / 2).max(1));
    let grid_cell = |i: usize, j: usize| dims.cell(2 * i + 1, 2 * j + 1);

    // 2. Depth-first carving; the start is not carved up front.
    let mut stack: Vec<u16, CELLS> = Vec::new();
    let _ = stack.push(0);
    let mut dirs = [Dir::N, Dir::S, Dir::W, Dir::E];
    while let Some(&top) = stack.last() {
        let (i, j) = (top as usize / lc, top as usize % lc);
        for k in (1..dirs.len()).rev() {
            // `below` is at most k: `min` only lets the compiler see the index is in range.
            dirs.swap(k, (below(rng, k as u32 + 1) as usize).min(k));
        }
        let mut pushed = false;
        for d in dirs {
            let (di, dj) = d.delta();
            let (ni, nj) = (i as isize + di as isize, j as isize + dj as isize);
            if ni < 0 || nj < 0 || ni as usize >= lr || nj as usize >= lc {
                continue;
            }
            let (ni, nj) = (ni as usize, nj as usize);
            let (Some(target), Some(here)) = (grid_cell(ni, nj), grid_cell(i, j)) else {
                continue;
            };
            if grid.is_free(target) {
                continue;
            }
            grid.set(target, Terrain::Free);
            if let Some(between) = dims.step(here, d) {
                grid.set(between, Terrain::Free);
            }
            // A lattice cell is pushed once per carving into it; at most every cell once
            // plus the start again, which fits CELLS.
            if stack.push((ni * lc + nj) as u16).is_err() {
                return Err(too_large);
            }
            pushed = true;
            break;
        }
        if !pushed {
            stack.pop();
        }
    }

    // 3. Crosses around the free cells of the carved maze: list them first (in the carving
    // stack, empty now), since the crosses free more cells.
    let mut carved = stack;
    carved.clear();
    for c in dims.cells().filter(|&c| grid.is_free(c)) {
        // At most CELLS free cells: the push cannot fail.
        let _ = carved.push(c.0);
    }
    for &i in &carved {
        if unit_f64(rng) < 1.0 - p {
            for d in Dir::SNEW {
                if let Some(n) = dims.step(Cell(i), d) {
                    grid.set(n, Terrain::Free);
                }
            }
        }
    }
    // 4.-6. Wall ring, open up cells boxed in by four walls, wall ring again.
    set_ring(grid);
    for c in dims.cells() {
        let mut ns = [Cell::default(); 4];
        let mut all_walls = true;
        for (k, d) in Dir::SNEW.into_iter().enumerate() {
            match dims.step(c, d) {
                Some(n) if !grid.is_free(n) => {
                    if let Some(slot) = ns.get_mut(k) {
                        *slot = n;
                    }
                }
                _ => {
                    all_walls = false;
                    break;
                }
            }
        }
        if all_walls {
            for n in ns {
                grid.set(n, Terrain::Free);
            }
        }
    }
    set_ring(grid);
    Ok(())
}

fn set_ring<const CELLS: usize>(grid: &mut Grid<CELLS>) {
    let dims = grid.dims();
    for c in dims.cells().filter(|&c| dims.is_ring(c)) {
        grid.set(c, Terrain::Wall);
    }
}

/// Places `n` agents on distinct free cells drawn uniformly, in order, into `out`.
pub fn place_agents<const CELLS: usize, const AGENTS: usize, R: Rng + ?Sized>(
    grid: &Grid<CELLS>,
    n: usize,
    rng: &mut R,
    out: &mut Vec<Cell, AGENTS>,
) -> Result<(), SetupError> {
    out.clear();
    if n == 0 {
        return Err(SetupError::NoAgents);
    }
    if n > AGENTS {
        return Err(SetupError::TooManyAgents {
            agents: n,
            capacity: AGENTS,
        });
    }
    let free = grid.free_count();
    if n > free {
        return Err(SetupError::NotEnoughFreeCells { agents: n, free });
    }
    let dims = grid.dims();
    while out.len() < n {
        let k = below(rng, free as u32) as usize;
        let Some(c) = dims.cells().filter(|&c| grid.is_free(c)).nth(k) else {
            continue;
        };
        if !out.contains(&c) {
            let _ = out.push(c);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::SeedableRng;
    use rand_xoshiro::Xoshiro256PlusPlus;

    #[test]
    fn sizes_are_odd_and_ring_is_wall() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let g: Grid<400> = generate(16, 10, 0.5, &mut rng).unwrap();
        assert_eq!((g.dims().rows(), g.dims().cols()), (17, 11));
        assert!(g.open_ring_cell().is_none());
        assert!(g.free_count() > 0);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        assert!(matches!(
            generate::<400, _>(2, 9, 0.5, &mut rng),
            Err(SetupError::MazeTooSmall { .. })
        ));
        assert!(matches!(
            generate::<100, _>(15, 15, 0.5, &mut rng),
            Err(SetupError::MazeTooLarge { .. })
        ));
        assert!(matches!(
            generate::<400, _>(9, 9, 1.5, &mut rng),
            Err(SetupError::ObstacleProbability(_))
        ));
        assert!(matches!(
            generate::<400, _>(9, 9, f64::NAN, &mut rng),
            Err(SetupError::ObstacleProbability(_))
        ));
        let g: Grid<81> = generate(9, 9, 0.5, &mut rng).unwrap();
        let mut out: Vec<Cell, 4> = Vec::new();
        assert!(matches!(
            place_agents(&g, 5, &mut rng, &mut out),
            Err(SetupError::TooManyAgents { .. })
        ));
        place_agents(&g, 4, &mut rng, &mut out).unwrap();
        assert_eq!(out.len(), 4);
        assert!(out.iter().all(|&c| g.is_free(c)));
    }
}
