//! What can be wrong with the input of a run.

use core::fmt;

use crate::grid::ParseError;

/// The most Jacobi sweeps per round HEDAC takes (`methods::hedac::MAX_ITERATIONS`).
pub const MAX_HEDAC_ITERATIONS: u32 = 100_000;

/// Why an explorer, a maze or a placement could not be set up.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SetupError {
    /// The maze has more cells than the capacity.
    MazeTooLarge {
        /// Rows asked for.
        rows: usize,
        /// Columns asked for.
        cols: usize,
        /// Cell capacity.
        capacity: usize,
    },
    /// The maze is smaller than 3x3.
    MazeTooSmall {
        /// Rows asked for.
        rows: usize,
        /// Columns asked for.
        cols: usize,
    },
    /// A cell of the outer ring is free: the model knows the ring to be wall.
    OpenBorder {
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
    },
    /// No agents.
    NoAgents,
    /// More agents than the capacity.
    TooManyAgents {
        /// Agents asked for.
        agents: usize,
        /// Agent capacity.
        capacity: usize,
    },
    /// More agents than free cells to place them on.
    NotEnoughFreeCells {
        /// Agents asked for.
        agents: usize,
        /// Free cells.
        free: usize,
    },
    /// A start outside the maze.
    StartOutside {
        /// Which agent.
        agent: usize,
    },
    /// A start on a wall (or on the outer ring).
    StartOnWall {
        /// Which agent.
        agent: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
    },
    /// Two agents start on the same cell.
    SharedStart {
        /// The later agent.
        agent: usize,
        /// The earlier agent on that cell.
        other: usize,
    },
    /// View range 0 or larger than the maze's larger side.
    ViewRange {
        /// The range asked for.
        range: u8,
        /// The largest allowed.
        max: usize,
    },
    /// An obstacle probability outside `[0, 1]`.
    ObstacleProbability(f64),
    /// A method parameter out of range.
    Param(ParamError),
    /// A text maze that could not be read.
    Parse(ParseError),
    /// A robot's planner for a robot the team does not have.
    NoSuchRobot {
        /// The robot asked for.
        robot: usize,
        /// Robots in the team.
        agents: usize,
    },
}

impl From<ParamError> for SetupError {
    fn from(e: ParamError) -> Self {
        SetupError::Param(e)
    }
}

impl From<ParseError> for SetupError {
    fn from(e: ParseError) -> Self {
        SetupError::Parse(e)
    }
}

impl fmt::Display for SetupError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SetupError::MazeTooLarge {
                rows,
                cols,
                capacity,
            } => write!(
                f,
                "the maze is {rows}x{cols}, more than the {capacity} cells supported"
            ),
            SetupError::MazeTooSmall { rows, cols } => {
                write!(f, "the maze is {rows}x{cols}; it must be at least 3x3")
            }
            SetupError::OpenBorder { row, col } => write!(
                f,
                "cell ({row}, {col}) of the outer ring is free; the outer ring must be walls"
            ),
            SetupError::NoAgents => write!(f, "there are no agents"),
            SetupError::TooManyAgents { agents, capacity } => {
                write!(f, "{agents} agents, more than the {capacity} supported")
            }
            SetupError::NotEnoughFreeCells { agents, free } => {
                write!(f, "{agents} agents do not fit on {free} free cells")
            }
            SetupError::StartOutside { agent } => {
                write!(f, "agent {agent} starts outside the maze")
            }
            SetupError::StartOnWall { agent, row, col } => {
                write!(f, "agent {agent} starts on a wall at ({row}, {col})")
            }
            SetupError::SharedStart { agent, other } => {
                write!(f, "agent {agent} starts on the same cell as agent {other}")
            }
            SetupError::ViewRange { range, max } => {
                write!(f, "view range {range} is out of range 1..={max}")
            }
            SetupError::ObstacleProbability(p) => {
                write!(f, "obstacle probability {p} is outside [0, 1]")
            }
            SetupError::Param(e) => e.fmt(f),
            SetupError::Parse(e) => e.fmt(f),
            SetupError::NoSuchRobot { robot, agents } => {
                write!(f, "robot {robot} is not one of the team's {agents}")
            }
        }
    }
}

impl core::error::Error for SetupError {}
impl core::error::Error for ParseError {}
impl core::error::Error for ParamError {}

/// A parameter out of its range.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ParamError {
    /// Lambda must be finite and at least 0.
    Lambda(f64),
    /// Alpha must be finite and greater than 0.
    HedacAlpha(f64),
    /// At most [`MAX_HEDAC_ITERATIONS`] iterations.
    HedacIterations(u32),
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ParamError::Lambda(v) => write!(f, "lambda must be a finite number >= 0, got {v}"),
            ParamError::HedacAlpha(v) => {
                write!(f, "hedac_alpha must be a finite number > 0, got {v}")
            }
            ParamError::HedacIterations(v) => write!(
                f,
                "hedac_iterations must be at most {}, got {v}",
                MAX_HEDAC_ITERATIONS
            ),
        }
    }
}
