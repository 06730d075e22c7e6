//! The grid: dimensions, cells, compass directions and the true world map.
//!
//! Cells are `(row, col)` with row 0 at the top, stored row-major. A [`Cell`] is a validated
//! index into one [`Dims`]; the ordering of cells is row-major order.
//!
//! ```
//! use mazeswarm_core::grid::{Dims, Dir, Grid, Terrain};
//! let g: Grid<25> = Grid::from_ascii("#####\n#...#\n#.#.#\n#...#\n#####").unwrap();
//! let c = g.dims().cell(1, 1).unwrap();
//! assert_eq!(g.terrain(c), Terrain::Free);
//! assert_eq!(g.dims().step(c, Dir::S).map(|s| g.terrain(s)), Some(Terrain::Free));
//! ```

use core::fmt;
use core::num::NonZeroU16;

/// Largest number of cells any capacity may hold: cell indices and distances are `u16`.
pub const MAX_CELLS: usize = u16::MAX as usize;

/// Height and width of a maze, chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dims {
    rows: u16,
    // Non-zero, so dividing a cell index by it needs no zero check (and no panic site).
    cols: NonZeroU16,
}

impl Dims {
    /// A 1x1 grid (placeholder dimensions of an empty container).
    pub const ONE: Dims = Dims {
        rows: 1,
        cols: NonZeroU16::MIN,
    };

    /// Dimensions of `rows x cols`, or `None` if either is 0 or the grid has more than
    /// [`MAX_CELLS`] cells.
    pub const fn new(rows: usize, cols: usize) -> Option<Dims> {
        if rows == 0 || cols == 0 || rows > MAX_CELLS || cols > MAX_CELLS {
            return None;
        }
        let Some(nz) = NonZeroU16::new(cols as u16) else {
            return None;
        };
        match rows.checked_mul(cols) {
            Some(n) if n <= MAX_CELLS => Some(Dims {
                rows: rows as u16,
                cols: nz,
            }),
            _ => None,
        }
    }

    /// Number of rows.
    pub const fn rows(&self) -> usize {
        self.rows as usize
    }

    /// Number of columns.
    pub const fn cols(&self) -> usize {
        self.cols.get() as usize
    }

    /// Number of cells.
    pub const fn len(&self) -> usize {
        self.rows as usize * self.cols.get() as usize
    }

    /// Always false: a grid has at least one cell.
    pub const fn is_empty(&self) -> bool {
        false
    }

    /// Number of interior cells (the grid without its outer ring).
    pub const fn interior_len(&self) -> usize {
        let r = self.rows as usize;
        let c = self.cols.get() as usize;
        if r < 3 || c < 3 { 0 } else { (r - 2) * (c - 2) }
    }

    /// The cell at `(row, col)`, if inside.
    pub const fn cell(&self, row: usize, col: usize) -> Option<Cell> {
        if row < self.rows as usize && col < self.cols.get() as usize {
            Some(Cell((row * self.cols.get() as usize + col) as u16))
        } else {
            None
        }
    }

    /// The cell with row-major index `index`, if inside.
    pub const fn cell_at(&self, index: usize) -> Option<Cell> {
        if index < self.len() {
            Some(Cell(index as u16))
        } else {
            None
        }
    }

    /// Row of a cell.
    pub const fn row(&self, c: Cell) -> usize {
        // 16-bit division: cheaper than a 64-bit one on most targets.
        (c.0 / self.cols.get()) as usize
    }

    /// Column of a cell.
    pub const fn col(&self, c: Cell) -> usize {
        (c.0 % self.cols.get()) as usize
    }

    /// `(row, col)` of a cell.
    pub const fn coords(&self, c: Cell) -> (usize, usize) {
        let cols = self.cols.get();
        ((c.0 / cols) as usize, (c.0 % cols) as usize)
    }

    /// The cell `k` steps from `c` in direction `d`, if inside.
    pub fn offset(&self, c: Cell, d: Dir, k: usize) -> Option<Cell> {
        let (dr, dc) = d.delta();
        let r = self.row(c) as isize + dr as isize * k as isize;
        let col = self.col(c) as isize + dc as isize * k as isize;
        if r < 0 || col < 0 {
            return None;
        }
        self.cell(r as usize, col as usize)
    }

    /// The neighbour of `c` in direction `d`, if inside.
    #[inline]
    pub fn step(&self, c: Cell, d: Dir) -> Option<Cell> {
        let cols = self.cols.get() as usize;
        let i = c.0 as usize;
        let (row, col) = self.coords(c);
        match d {
            Dir::N if row > 0 => Some(Cell((i - cols) as u16)),
            Dir::S if row + 1 < self.rows as usize => Some(Cell((i + cols) as u16)),
            Dir::W if col > 0 => Some(Cell((i - 1) as u16)),
            Dir::E if col + 1 < cols => Some(Cell((i + 1) as u16)),
            Dir::N | Dir::S | Dir::W | Dir::E => None,
            _ => self.offset(c, d, 1),
        }
    }

    /// True if `c` lies on the outer ring.
    pub const fn is_ring(&self, c: Cell) -> bool {
        let (r, col) = self.coords(c);
        r == 0 || col == 0 || r + 1 == self.rows as usize || col + 1 == self.cols.get() as usize
    }

    /// Manhattan distance between two cells.
    pub const fn manhattan(&self, a: Cell, b: Cell) -> u32 {
        let (ar, ac) = self.coords(a);
        let (br, bc) = self.coords(b);
        (ar.abs_diff(br) + ac.abs_diff(bc)) as u32
    }

    /// All cells in row-major order.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + use<> {
        (0..self.len() as u16).map(Cell)
    }
}

/// A cell of one [`Dims`]: a row-major index. Ordering is row-major order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Cell(pub(crate) u16);

impl Cell {
    /// The row-major index.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// One of the eight compass directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dir {
    /// (-1, 0)
    N,
    /// (+1, 0)
    S,
    /// (0, -1)
    W,
    /// (0, +1)
    E,
    /// (-1, -1)
    NW,
    /// (-1, +1)
    NE,
    /// (+1, -1)
    SW,
    /// (+1, +1)
    SE,
}

impl Dir {
    /// The eight sensing rays, in the order of docs/model.md §2.
    pub const RAYS: [Dir; 8] = [
        Dir::N,
        Dir::S,
        Dir::W,
        Dir::E,
        Dir::NW,
        Dir::NE,
        Dir::SW,
        Dir::SE,
    ];
    /// Neighbour order S, N, E, W (rule SNEW, HEDAC's move order).
    pub const SNEW: [Dir; 4] = [Dir::S, Dir::N, Dir::E, Dir::W];
    /// Neighbour order N, S, W, E (rule NSWE).
    pub const NSWE: [Dir; 4] = [Dir::N, Dir::S, Dir::W, Dir::E];
    /// Neighbour order of increasing `(row, col)`: N, W, E, S (rule LEX).
    pub const LEX: [Dir; 4] = [Dir::N, Dir::W, Dir::E, Dir::S];

    /// `(d_row, d_col)`.
    pub const fn delta(self) -> (i8, i8) {
        match self {
            Dir::N => (-1, 0),
            Dir::S => (1, 0),
            Dir::W => (0, -1),
            Dir::E => (0, 1),
            Dir::NW => (-1, -1),
            Dir::NE => (-1, 1),
            Dir::SW => (1, -1),
            Dir::SE => (1, 1),
        }
    }

    /// The direction that leads from `from` to its orthogonal neighbour `to`.
    pub fn between(dims: &Dims, from: Cell, to: Cell) -> Option<Dir> {
        // Only one direction can lead there: guess it from the indices, then check it.
        let (f, t, cols) = (from.index(), to.index(), dims.cols());
        let dir = if t == f + cols {
            Dir::S
        } else if t + cols == f {
            Dir::N
        } else if t == f + 1 {
            Dir::E
        } else if t + 1 == f {
            Dir::W
        } else {
            return None;
        };
        (dims.step(from, dir) == Some(to)).then_some(dir)
    }
}

/// What a cell of the true world is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Terrain {
    /// Passable.
    Free,
    /// Blocked.
    #[default]
    Wall,
}

/// Why a text maze could not be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParseError {
    /// No rows, or an empty first row.
    Empty,
    /// A row whose length differs from the first row's.
    Ragged {
        /// The row (0-based).
        row: usize,
        /// Its length.
        len: usize,
        /// The first row's length.
        expected: usize,
    },
    /// A character other than `#` and `.`.
    BadChar {
        /// The row (0-based).
        row: usize,
        /// The column (0-based).
        col: usize,
        /// The character.
        ch: char,
    },
    /// More cells than the grid's capacity.
    TooLarge {
        /// Rows read.
        rows: usize,
        /// Columns read.
        cols: usize,
        /// Cell capacity.
        capacity: usize,
    },
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ParseError::Empty => write!(f, "the maze has no rows"),
            ParseError::Ragged { row, len, expected } => write!(
                f,
                "maze row {row} has {len} characters, row 0 has {expected}"
            ),
            ParseError::BadChar { row, col, ch } => write!(
                f,
                "maze row {row} column {col} holds {ch:?}; only '#' (wall) and '.' (free) are allowed"
            ),
            ParseError::TooLarge {
                rows,
                cols,
                capacity,
            } => write!(
                f,
                "the maze is {rows}x{cols} = {} cells, more than the capacity of {capacity}",
                rows.saturating_mul(cols)
            ),
        }
    }
}

/// The true world: a grid of [`Terrain`] with capacity `CELLS`, size chosen at run time.
#[derive(Clone, Debug)]
pub struct Grid<const CELLS: usize> {
    dims: Dims,
    cells: [Terrain; CELLS],
}

impl<const CELLS: usize> Grid<CELLS> {
    const CAPACITY_OK: () = assert!(CELLS > 0 && CELLS <= MAX_CELLS, "CELLS must be 1..=65535");

    /// An all-wall grid of `dims`, or `None` if it exceeds the capacity.
    pub const fn new(dims: Dims) -> Option<Self> {
        let () = Self::CAPACITY_OK;
        if dims.len() > CELLS {
            return None;
        }
        Some(Grid {
            dims,
            cells: [Terrain::Wall; CELLS],
        })
    }

    /// A 1x1 all-wall grid, to be [`reset`](Self::reset) before use; `const`, so a grid can
    /// be a `static` or be built in place.
    pub const fn empty() -> Self {
        let () = Self::CAPACITY_OK;
        Grid {
            dims: Dims::ONE,
            cells: [Terrain::Wall; CELLS],
        }
    }

    /// Makes this an all-wall grid of `dims`; false (and unchanged) if it exceeds the capacity.
    pub fn reset(&mut self, dims: Dims) -> bool {
        if dims.len() > CELLS {
            return false;
        }
        self.dims = dims;
        self.cells
            .iter_mut()
            .take(dims.len())
            .for_each(|t| *t = Terrain::Wall);
        true
    }

    /// The cell capacity.
    pub const fn capacity(&self) -> usize {
        CELLS
    }

    /// Reads a maze written one row per line with `#` for walls and `.` for free cells.
    /// Blank lines at the end and `\r` are ignored.
    pub fn from_ascii(text: &str) -> Result<Self, ParseError> {
        Self::from_rows(
            text.lines()
                .map(|l| l.trim_end_matches('\r'))
                .filter(|l| !l.is_empty()),
        )
    }

    /// Reads a maze from its rows (`#` wall, `.` free).
    pub fn from_rows<'a, I>(rows: I) -> Result<Self, ParseError>
    where
        I: IntoIterator<Item = &'a str> + Clone,
    {
        let mut n_rows = 0usize;
        let mut n_cols = 0usize;
        for (r, line) in rows.clone().into_iter().enumerate() {
            let len = line.chars().count();
            if r == 0 {
                n_cols = len;
            } else if len != n_cols {
                return Err(ParseError::Ragged {
                    row: r,
                    len,
                    expected: n_cols,
                });
            }
            if let Some((c, ch)) = line
                .chars()
                .enumerate()
                .find(|&(_, ch)| ch != '#' && ch != '.')
            {
                return Err(ParseError::BadChar { row: r, col: c, ch });
            }
            n_rows += 1;
        }
        if n_rows == 0 || n_cols == 0 {
            return Err(ParseError::Empty);
        }
        let too_large = ParseError::TooLarge {
            rows: n_rows,
            cols: n_cols,
            capacity: CELLS,
        };
        let dims = Dims::new(n_rows, n_cols).ok_or(too_large)?;
        let mut grid = Self::new(dims).ok_or(too_large)?;
        let mut i = 0;
        for line in rows {
            for ch in line.chars() {
                if let Some(t) = grid.cells.get_mut(i) {
                    *t = if ch == '#' {
                        Terrain::Wall
                    } else {
                        Terrain::Free
                    };
                }
                i += 1;
            }
        }
        Ok(grid)
    }

    /// The grid's dimensions.
    pub const fn dims(&self) -> Dims {
        self.dims
    }

    /// The terrain of a cell (wall for a cell outside the grid's capacity).
    #[inline]
    pub fn terrain(&self, c: Cell) -> Terrain {
        self.cells.get(c.index()).copied().unwrap_or(Terrain::Wall)
    }

    /// True if `c` is free.
    #[inline]
    pub fn is_free(&self, c: Cell) -> bool {
        self.terrain(c) == Terrain::Free
    }

    /// Sets the terrain of a cell (a cell outside the capacity is ignored).
    pub fn set(&mut self, c: Cell, t: Terrain) {
        if let Some(cell) = self.cells.get_mut(c.index()) {
            *cell = t;
        }
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.cells
            .iter()
            .take(self.dims.len())
            .filter(|&&t| t == Terrain::Free)
            .count()
    }

    /// The first cell of the outer ring that is not a wall, if any.
    pub fn open_ring_cell(&self) -> Option<Cell> {
        self.dims
            .cells()
            .find(|&c| self.dims.is_ring(c) && self.is_free(c))
    }

    /// Writes row `r` as `#`/`.` characters.
    pub fn write_row<W: fmt::Write>(&self, r: usize, out: &mut W) -> fmt::Result {
        for col in 0..self.dims.cols() {
            let free = self.dims.cell(r, col).is_some_and(|c| self.is_free(c));
            out.write_char(if free { '.' } else { '#' })?;
        }
        Ok(())
    }
}

impl<const CELLS: usize> fmt::Display for Grid<CELLS> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for r in 0..self.dims.rows() {
            self.write_row(r, f)?;
            f.write_str("\n")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dims_reject_zero_and_oversize() {
        assert!(Dims::new(0, 5).is_none());
        assert!(Dims::new(256, 256).is_none());
        assert_eq!(Dims::new(255, 255).map(|d| d.len()), Some(65025));
    }

    #[test]
    fn steps_stay_inside() {
        let d = Dims::new(3, 4).unwrap();
        let c = d.cell(0, 0).unwrap();
        assert_eq!(d.step(c, Dir::N), None);
        assert_eq!(d.step(c, Dir::W), None);
        assert_eq!(d.step(c, Dir::E), d.cell(0, 1));
        assert_eq!(d.step(c, Dir::S), d.cell(1, 0));
        assert_eq!(d.step(c, Dir::SE), d.cell(1, 1));
        assert_eq!(d.offset(c, Dir::SE, 3), None);
        assert_eq!(d.manhattan(c, d.cell(2, 3).unwrap()), 5);
    }

    #[test]
    fn lex_order_is_row_major() {
        let d = Dims::new(5, 5).unwrap();
        let c = d.cell(2, 2).unwrap();
        let order: [Cell; 4] = Dir::LEX.map(|dir| d.step(c, dir).unwrap());
        assert!(order.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn parse_errors() {
        assert_eq!(Grid::<100>::from_ascii("").unwrap_err(), ParseError::Empty);
        assert!(matches!(
            Grid::<100>::from_ascii("###\n##\n###").unwrap_err(),
            ParseError::Ragged {
                row: 1,
                len: 2,
                expected: 3
            }
        ));
        assert!(matches!(
            Grid::<100>::from_ascii("###\n#x#\n###").unwrap_err(),
            ParseError::BadChar {
                row: 1,
                col: 1,
                ch: 'x'
            }
        ));
        assert!(matches!(
            Grid::<4>::from_ascii("###\n#.#\n###").unwrap_err(),
            ParseError::TooLarge { .. }
        ));
        let g = Grid::<9>::from_ascii("###\n#.#\n###\n").unwrap();
        assert_eq!(g.free_count(), 1);
        assert_eq!(g.open_ring_cell(), None);
    }
}
