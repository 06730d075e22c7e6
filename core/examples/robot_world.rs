//! Embedding the planner behind your own [`World`]: the robots' range sensors and drives.
//!
//! On a robot, the planner never sees the maze. It asks the world two things: how far a
//! sensor sees along a direction (`look`), and to drive one cell (`drive`). Here both are
//! played by a small "hardware" model — a hidden ASCII maze, time-of-flight sensors that read
//! whole cells, and wheel odometry that counts every drive command — exactly where a real
//! robot's drivers would go. The planner is built with [`Explorer::blind`]: it knows only the
//! maze's dimensions and where the robots start.
//!
//! Run it with `cargo run -p mazeswarm-core --example robot_world`.

use mazeswarm_core::methods::CuNew;
use mazeswarm_core::{AgentId, Cell, Config, Dims, Dir, Explorer, Step, World};

/// The hidden maze: what the robots' sensors and wheels run into.
const MAZE: [&str; 9] = [
    "#########",
    "#...#...#",
    "#.#.#.#.#",
    "#.#...#.#",
    "#.#####.#",
    "#.......#",
    "###.#.###",
    "#...#...#",
    "#########",
];

/// Why a sensor reading or a drive failed. A real driver would have bus errors here.
#[derive(Debug)]
enum HwError {
    /// A drive command into a wall: the bumper fired. The planner never asks for one.
    Bumper { agent: AgentId, at: (usize, usize) },
}

impl std::fmt::Display for HwError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HwError::Bumper { agent, at } => write!(f, "robot {agent} bumped into {at:?}"),
        }
    }
}

/// The robots' hardware: sensors that measure free cells along a ray, and drives.
struct Hardware {
    dims: Dims,
    odometry: Vec<u32>,
    readings: u32,
}

impl Hardware {
    fn wall(&self, row: isize, col: isize) -> bool {
        let (Ok(r), Ok(c)) = (usize::try_from(row), usize::try_from(col)) else {
            return true;
        };
        MAZE.get(r)
            .and_then(|line| line.as_bytes().get(c))
            .is_none_or(|&b| b == b'#')
    }
}

impl World for Hardware {
    type Error = HwError;

    /// A time-of-flight sensor pointed along `dir`: free cells before the first wall, up to
    /// `range` cells (diagonal rays step diagonally, as the model's sensing does).
    fn look(&mut self, _agent: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, HwError> {
        self.readings += 1;
        let (r, c) = self.dims.coords(from);
        let (dr, dc) = dir.delta();
        let mut free = 0;
        for k in 1..=isize::from(range) {
            if self.wall(
                r as isize + k * isize::from(dr),
                c as isize + k * isize::from(dc),
            ) {
                break;
            }
            free += 1;
        }
        Ok(free)
    }

    /// One cell of driving; the wheels refuse to enter a wall.
    fn drive(&mut self, agent: AgentId, from: Cell, dir: Dir) -> Result<(), HwError> {
        let (r, c) = self.dims.coords(from);
        let (dr, dc) = dir.delta();
        let (nr, nc) = (r as isize + isize::from(dr), c as isize + isize::from(dc));
        if self.wall(nr, nc) {
            return Err(HwError::Bumper {
                agent,
                at: (nr as usize, nc as usize),
            });
        }
        if let Some(n) = self.odometry.get_mut(agent) {
            *n += 1;
        }
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dims = Dims::new(MAZE.len(), MAZE[0].len()).ok_or("bad maze dimensions")?;
    let starts = [dims.cell(1, 1), dims.cell(7, 7)]
        .map(|c| c.ok_or("a start outside the maze"))
        .into_iter()
        .collect::<Result<Vec<Cell>, _>>()?;
    let mut hw = Hardware {
        dims,
        odometry: vec![0; starts.len()],
        readings: 0,
    };
    // Capacity fixed at compile time (81 cells, 2 robots); the maze may be smaller.
    let mut planner: Explorer<81, 2, CuNew> =
        Explorer::blind(dims, &starts, CuNew::default(), Config::default())?;

    planner
        .begin(&mut hw)
        .map_err(|e| format!("first sensing: {e}"))?;
    let stop = loop {
        match planner
            .step_agent(&mut hw)
            .map_err(|e| format!("round {}: {e}", planner.rounds()))?
        {
            Step::Finished(reason) => break reason,
            Step::Moved { .. } | Step::Stayed { .. } => {}
        }
    };
    println!(
        "stopped {} after {} rounds; {} moves; {} sensor readings",
        stop.name(),
        planner.rounds(),
        planner.cost(),
        hw.readings
    );
    for (k, (&p, n)) in planner.positions().iter().zip(&hw.odometry).enumerate() {
        println!("robot {k}: at {:?}, drove {n} cells", dims.coords(p));
    }
    let map = planner.map();
    println!(
        "known interior cells: {} of {}",
        map.known_interior(),
        dims.interior_len()
    );
    Ok(())
}
