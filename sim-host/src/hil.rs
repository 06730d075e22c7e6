//! Hardware in the loop (docs/hil.md): every robot's planner and radio link run in the
//! `robot` firmware on its own emulated microcontroller (`qemu-system-arm -machine
//! lm3s6965evb`), and this host is everything around them — the true maze, the robots'
//! sensors and wheels, and the air between them.
//!
//! Each robot is a [`QemuNode`]: one QEMU process whose UART0 is its standard input and
//! output, spoken to in core's serial protocol ([`mazeswarm_core::serial`]). The run's loop
//! is the decentralized simulation's own ([`Node`]): a robot's turn is a `CatchUp` and an
//! `Act`, during which the firmware asks for each sensor reading and the drive, and hands
//! over the frames it broadcasts; the host relays each frame to the robots in range under
//! the comm model, after the loss model. So a hardware-in-the-loop run gives the same
//! rounds, cost, trace and communication as `mazeswarm run --comm-range ...` with the same
//! flags, or the firmware decides differently from the host.
//!
//! Faults go through the real path: a robot's QEMU process killed at a round ([`HilFaults::kill`])
//! is found gone and treated as failed (as `--fail` does), and garbage injected on one
//! robot's serial line ([`HilFaults::garbage`]) is dropped and counted by its firmware.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use mazeswarm_core::grid::{Dims, Dir};
use mazeswarm_core::robot::{DEFAULT_EXPIRY, LinkStats};
use mazeswarm_core::serial::{
    self, Decoder, FromRobot, HeardKind, MAX_ENCODED, Setup, Summary, ToRobot,
};
use mazeswarm_core::{Cell, Knowledge, MethodKind, StopReason, World};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

use crate::air::Comm;
use crate::air::Presume;
use crate::node::{Node, NodeSummary, Took};
use crate::sim::radio::Run;
use crate::sim::{Maze, Planner, Record, RunResult, RunSpec, SimError};
use crate::tier::{InTier, Tier};

/// How long a robot may take to answer one message.
const ANSWER_TIME: Duration = Duration::from_secs(20);

/// Faults injected through the real path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HilFaults {
    /// `(robot, round)`: the robot's QEMU process is killed at the start of that round.
    pub kill: Option<(usize, u32)>,
    /// Robot whose serial line gets garbage before each of its turns: random bytes ended by a
    /// zero, which its firmware must drop and count.
    pub garbage: Option<usize>,
}

/// What a hardware-in-the-loop run adds to the decentralized result: each robot firmware's
/// own figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HilRobot {
    /// The robot.
    pub robot: usize,
    /// Its process was killed (`HilFaults::kill`).
    pub killed: bool,
    /// Turns it played (its start included).
    pub turns: u32,
    /// SysTick ticks of all its turns (QEMU runs with `-icount shift=0`, so they count
    /// instructions exactly; the firmware's calibration converts them).
    pub ticks: u64,
    /// Instructions per turn, on average (`None`: unknown, its process was killed before it
    /// reported its calibration).
    pub instructions_per_turn: Option<f64>,
    /// Largest turn, instructions (`None` as above).
    pub instructions_max: Option<u64>,
    /// Radio bytes it sent per round, on average.
    pub bytes_per_round: f64,
    /// Serial messages its firmware dropped as damaged.
    pub serial_dropped: u32,
    /// Garbage bursts injected on its line.
    pub garbage_sent: u32,
    /// Its deepest stack, bytes.
    pub stack_used: u32,
    /// `size_of` of its planner (core's `Robot`), bytes.
    pub planner_bytes: u32,
    /// `size_of` of its radio link, bytes.
    pub link_bytes: u32,
    /// `size_of` of its inbox of reports, bytes.
    pub inbox_bytes: u32,
}

/// A hardware-in-the-loop run: the decentralized result and the firmware's figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HilResult {
    /// The run, as `mazeswarm run --comm-range ...` reports it.
    #[serde(flatten)]
    pub result: RunResult,
    /// Each robot's firmware.
    pub hil: Vec<HilRobot>,
}

/// Why a hardware-in-the-loop run failed.
#[derive(Debug)]
pub enum HilError {
    /// The setup (maze, starts, method) was refused.
    Sim(SimError),
    /// A robot's emulator could not be started, or the run asks for what the firmware
    /// cannot do.
    Spawn(String),
    /// A robot broke the protocol, failed, or did not answer.
    Robot {
        /// Which robot.
        robot: usize,
        /// What happened.
        what: String,
    },
}

impl std::fmt::Display for HilError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HilError::Sim(e) => write!(f, "{e}"),
            HilError::Spawn(e) => write!(f, "{e}"),
            HilError::Robot { robot, what } => write!(f, "robot {robot}: {what}"),
        }
    }
}

impl std::error::Error for HilError {}

impl From<SimError> for HilError {
    fn from(e: SimError) -> Self {
        HilError::Sim(e)
    }
}

/// The methods the `robot` firmware carries.
pub const FIRMWARE_METHODS: [MethodKind; 2] = [MethodKind::CuNew, MethodKind::Nf];

/// Runs one exploration of `maze` from `starts` with every robot on its own QEMU running
/// `firmware` (the `robot` binary's ELF); `qemu` is the emulator's program. The radio is that
/// of `spec`'s radio planner (a perfect one for a spec on the team planner): the host is the
/// world and the air, as in every radio run of [`simulate`](crate::simulate).
pub fn run_hil(
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &RunSpec,
    firmware: &Path,
    qemu: &Path,
    faults: HilFaults,
) -> Result<HilResult, HilError> {
    let comm = match spec.planner {
        Planner::Team => Comm::PERFECT,
        Planner::Radio(c) => c,
        Planner::P2 => {
            return Err(HilError::Spawn(
                "the robot firmware runs our planner, not the p2 model".into(),
            ));
        }
    };
    if !FIRMWARE_METHODS.contains(&spec.kind) {
        return Err(HilError::Spawn(format!(
            "the robot firmware carries cu_new and nf, not {}",
            spec.kind
        )));
    }
    if comm.presume != Presume::Off {
        return Err(HilError::Spawn(format!(
            "--presume {} is a simulator experiment: the robot firmware's serial protocol has no message for it",
            comm.presume.name()
        )));
    }
    if let Some((k, _)) = faults.kill {
        if k >= starts.len() {
            return Err(HilError::Spawn(format!(
                "--kill names robot {k}, but there are {} robots",
                starts.len()
            )));
        }
    }
    let tier = Tier::of(maze.rows, maze.cols, starts.len()).map_err(SimError::from)?;
    tier.dispatch(HilJob {
        maze,
        starts,
        spec,
        comm,
        firmware,
        qemu,
        faults,
    })
}

struct HilJob<'a> {
    maze: &'a Maze,
    starts: &'a [(usize, usize)],
    spec: &'a RunSpec,
    comm: Comm,
    firmware: &'a Path,
    qemu: &'a Path,
    faults: HilFaults,
}

impl InTier for HilJob<'_> {
    type Output = Result<HilResult, HilError>;

    fn run<const C: usize, const A: usize, const WORDS: usize>(self) -> Self::Output {
        let mut cells = Vec::new();
        let run = Run::<C>::prepare::<A>(self.maze, self.starts, self.spec, self.comm, &mut cells)?;
        let dims = run.grid().dims();
        let n = run.starts().len();
        let mut nodes = Vec::with_capacity(n);
        for i in 0..n {
            nodes.push(QemuNode::spawn(self.qemu, self.firmware, i, dims)?);
        }
        let mut starts = Vec::with_capacity(2 * n);
        for c in run.starts() {
            starts.extend_from_slice(&(c.index() as u16).to_le_bytes());
        }
        let config = run.config();
        for (i, node) in nodes.iter_mut().enumerate() {
            let setup = Setup {
                rows: dims.rows() as u16,
                cols: dims.cols() as u16,
                me: i as u8,
                starts: &starts,
                method: self.spec.kind.name(),
                lambda: self.spec.params.lambda_for(self.spec.kind),
                view_range: config.view_range,
                round_limit: config.round_limit.unwrap_or(0),
                mtu: self.comm.mtu as u16,
                expiry: self.comm.expiry.unwrap_or(DEFAULT_EXPIRY),
                zones: self.comm.zones,
                relay: self.comm.relay.policy(),
                comm_range: self.comm.range,
            };
            node.setup(&setup)?;
            if self.faults.kill.is_some_and(|(k, _)| k == i) {
                node.kill_at = self.faults.kill.map(|(_, r)| r);
            }
            if self.faults.garbage == Some(i) {
                node.garbage = Some(Xoshiro256PlusPlus::seed_from_u64(0x6761_7262 ^ i as u64));
            }
        }
        let kind = self.spec.kind;
        let result = run.drive(&mut nodes, kind.name(), true, Record::default())?;
        let rounds = result
            .comm
            .as_ref()
            .map_or(result.rounds, |c| c.rounds_simulated)
            .max(1);
        let hil = nodes
            .iter()
            .enumerate()
            .map(|(i, node)| {
                let s = node.figures.unwrap_or_default();
                // Ticks to instructions, from the firmware's own calibration.
                let per_tick = (s.calibration > 0).then(|| 4.0e6 / f64::from(s.calibration));
                HilRobot {
                    robot: i,
                    killed: node.killed,
                    turns: node.turns,
                    ticks: node.ticks,
                    instructions_per_turn: per_tick
                        .map(|k| node.ticks as f64 * k / f64::from(node.turns.max(1))),
                    instructions_max: per_tick
                        .map(|k| (f64::from(node.ticks_max) * k).round() as u64),
                    bytes_per_round: f64::from(node.sent.bytes_sent) / f64::from(rounds),
                    serial_dropped: s.serial_dropped,
                    garbage_sent: node.garbage_sent,
                    stack_used: s.stack_used,
                    planner_bytes: s.planner_bytes,
                    link_bytes: s.link_bytes,
                    inbox_bytes: s.inbox_bytes,
                }
            })
            .collect();
        Ok(HilResult { result, hil })
    }
}

/// One robot on its own emulated LM3S6965.
pub struct QemuNode {
    me: usize,
    child: Child,
    stdin: ChildStdin,
    bytes: Receiver<Vec<u8>>,
    pending: Vec<u8>,
    at: usize,
    rx: Box<Decoder<MAX_ENCODED>>,
    tx: Vec<u8>,
    dims: Dims,
    map: Vec<u8>,
    done: bool,
    sent: LinkStats,
    turns: u32,
    ticks: u64,
    ticks_max: u32,
    kill_at: Option<u32>,
    killed: bool,
    garbage: Option<Xoshiro256PlusPlus>,
    garbage_sent: u32,
    figures: Option<Summary>,
}

impl std::fmt::Debug for QemuNode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QemuNode")
            .field("me", &self.me)
            .field("pid", &self.child.id())
            .finish_non_exhaustive()
    }
}

impl Drop for QemuNode {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl QemuNode {
    /// Starts robot `me`'s emulator with `firmware`.
    pub fn spawn(qemu: &Path, firmware: &Path, me: usize, dims: Dims) -> Result<Self, HilError> {
        let mut child = Command::new(qemu)
            .args(["-cpu", "cortex-m3", "-machine", "lm3s6965evb", "-nographic"])
            .args(["-monitor", "none", "-serial", "stdio"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .args(["-icount", "shift=0,align=off", "-kernel"])
            .arg(firmware)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| HilError::Spawn(format!("cannot start {}: {e}", qemu.display())))?;
        let (Some(stdin), Some(mut stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(HilError::Spawn("no pipes to the emulator".into()));
        };
        let (tx, bytes) = channel();
        std::thread::spawn(move || {
            let mut buf = [0u8; 512];
            while let Ok(n) = stdout.read(&mut buf) {
                if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        Ok(QemuNode {
            me,
            child,
            stdin,
            bytes,
            pending: Vec::new(),
            at: 0,
            rx: Box::new(Decoder::new()),
            tx: vec![0; MAX_ENCODED],
            dims,
            map: vec![0; serial::packed_len(dims.len())],
            done: false,
            sent: LinkStats::default(),
            turns: 0,
            ticks: 0,
            ticks_max: 0,
            kill_at: None,
            killed: false,
            garbage: None,
            garbage_sent: 0,
            figures: None,
        })
    }

    fn fail(&self, what: impl Into<String>) -> HilError {
        HilError::Robot {
            robot: self.me,
            what: what.into(),
        }
    }

    fn send(&mut self, msg: &ToRobot<'_>) -> Result<(), HilError> {
        let n = serial::encode(msg, &mut self.tx).map_err(|e| self.fail(format!("{e:?}")))?;
        self.write(n)
    }

    fn write(&mut self, n: usize) -> Result<(), HilError> {
        let bytes = &self.tx[..n];
        if let Err(e) = self
            .stdin
            .write_all(bytes)
            .and_then(|()| self.stdin.flush())
        {
            return Err(self.fail(format!("its serial line failed: {e}")));
        }
        Ok(())
    }

    /// Waits for the next whole message (damaged ones are skipped).
    fn wait(&mut self) -> Result<(), HilError> {
        loop {
            while self.at < self.pending.len() {
                let b = self.pending[self.at];
                self.at += 1;
                if let Some(Ok(())) = self.rx.feed(b) {
                    return Ok(());
                }
            }
            self.pending.clear();
            self.at = 0;
            match self.bytes.recv_timeout(ANSWER_TIME) {
                Ok(chunk) => self.pending = chunk,
                Err(RecvTimeoutError::Timeout) => {
                    return Err(self.fail(format!("no answer within {ANSWER_TIME:?}")));
                }
                Err(RecvTimeoutError::Disconnected) => {
                    // Its output is closed: say what the emulator said last, if anything.
                    let _ = self.child.wait();
                    let mut said = String::new();
                    if let Some(mut e) = self.child.stderr.take() {
                        let _ = e.read_to_string(&mut said);
                    }
                    let said = said
                        .lines()
                        .find(|l| !l.trim().is_empty())
                        .unwrap_or("")
                        .trim()
                        .to_owned();
                    return Err(self.fail(if said.is_empty() {
                        "its emulator has exited".to_owned()
                    } else {
                        format!("its emulator has exited: {said}")
                    }));
                }
            }
        }
    }

    fn recv(&mut self) -> Result<FromRobot<'_>, HilError> {
        loop {
            self.wait()?;
            if self.rx.message::<FromRobot<'_>>().is_ok() {
                break;
            }
        }
        let me = self.me;
        self.rx.message().map_err(|e| HilError::Robot {
            robot: me,
            what: format!("{e:?}"),
        })
    }

    fn setup(&mut self, setup: &Setup<'_>) -> Result<(), HilError> {
        // The firmware announces its port once it is set up; bytes before would be lost.
        match self.recv()? {
            FromRobot::Ready { protocol, .. } if protocol == serial::PROTOCOL => {}
            FromRobot::Ready { protocol, .. } => {
                return Err(self.fail(format!(
                    "its firmware speaks serial protocol {protocol}, this host {}: rebuild the firmware (cargo xtask hil does)",
                    serial::PROTOCOL
                )));
            }
            other => {
                let other = format!("{other:?}");
                return Err(self.fail(format!("booted with {other}")));
            }
        }
        self.send(&ToRobot::Setup(setup.clone()))?;
        match self.recv()? {
            FromRobot::Ready { .. } => Ok(()),
            FromRobot::Failed(why) => {
                let why = why.to_owned();
                Err(self.fail(format!("refused the setup: {why}")))
            }
            other => {
                let other = format!("{other:?}");
                Err(self.fail(format!("answered the setup with {other}")))
            }
        }
    }

    /// Serves the robot's sensor readings and drive commands and collects its frames until
    /// its turn is over; true if it worked.
    fn serve<W: World>(&mut self, world: &mut W, out: &mut Vec<Vec<u8>>) -> Result<bool, HilError> {
        let me = self.me;
        loop {
            let cell = |dims: Dims, i: u16| dims.cell_at(usize::from(i));
            let ray = |d: u8| Dir::RAYS.get(usize::from(d)).copied();
            let dims = self.dims;
            let answer = match self.recv()? {
                FromRobot::Look { from, dir, range } => {
                    let (Some(c), Some(d)) = (cell(dims, from), ray(dir)) else {
                        return Err(self.fail("asked to look from outside the maze"));
                    };
                    ToRobot::Sensed(world.look(me, c, d, range).unwrap_or(0))
                }
                FromRobot::Drive { from, dir } => {
                    let (Some(c), Some(d)) = (cell(dims, from), ray(dir)) else {
                        return Err(self.fail("asked to drive from outside the maze"));
                    };
                    ToRobot::Drove(world.drive(me, c, d).is_ok())
                }
                FromRobot::Send(frame) => {
                    out.push(frame.to_vec());
                    continue;
                }
                FromRobot::Acted {
                    acted,
                    done,
                    map,
                    ticks,
                    sent,
                } => {
                    let map = map.to_vec();
                    if map.len() != self.map.len() {
                        return Err(self.fail("sent a map of the wrong size"));
                    }
                    self.map = map;
                    self.done = done;
                    self.turns += 1;
                    self.ticks += u64::from(ticks);
                    self.ticks_max = self.ticks_max.max(ticks);
                    self.sent = LinkStats {
                        frames_sent: sent.frames,
                        bytes_sent: sent.bytes,
                        cells_sent: sent.cells,
                        digests_sent: sent.digests,
                        relays_sent: sent.relays,
                        cells_relayed: sent.cells_relayed,
                        states_relayed: sent.states_relayed,
                        ..self.sent
                    };
                    return Ok(acted);
                }
                FromRobot::Failed(why) => {
                    let why = why.to_owned();
                    return Err(self.fail(format!("failed: {why}")));
                }
                other => {
                    let other = format!("{other:?}");
                    return Err(self.fail(format!("sent {other} during its turn")));
                }
            };
            self.send(&answer)?;
        }
    }

    /// Random bytes ended by a zero, straight onto the serial line.
    fn inject_garbage(&mut self) -> Result<(), HilError> {
        let Some(rng) = self.garbage.as_mut() else {
            return Ok(());
        };
        let len = 4 + (rng.next_u32() % 24) as usize;
        for b in &mut self.tx[..len] {
            // No zero inside: one burst, one dropped message.
            *b = (rng.next_u32() % 255) as u8 + 1;
        }
        self.tx[len] = 0;
        self.garbage_sent += 1;
        self.write(len + 1)
    }

    fn status(&mut self) -> Result<(bool, bool), HilError> {
        self.send(&ToRobot::Status)?;
        match self.recv()? {
            FromRobot::Status { pending, knows_all } => Ok((pending, knows_all)),
            other => {
                let other = format!("{other:?}");
                Err(self.fail(format!("answered a status request with {other}")))
            }
        }
    }
}

impl<const C: usize> Node<C> for QemuNode {
    type Error = HilError;

    fn start<W: World>(&mut self, world: &mut W, out: &mut Vec<Vec<u8>>) -> Result<(), HilError> {
        self.send(&ToRobot::Start)?;
        self.serve(world, out).map(|_| ())
    }

    fn catch_up(&mut self) -> Result<(u32, Cell), HilError> {
        self.inject_garbage()?;
        self.send(&ToRobot::CatchUp)?;
        match self.recv()? {
            FromRobot::Caught { ended_round, goal } => {
                let dims = self.dims;
                let goal = dims
                    .cell_at(usize::from(goal))
                    .ok_or_else(|| self.fail("named a goal outside the maze"))?;
                Ok((ended_round, goal))
            }
            other => {
                let other = format!("{other:?}");
                Err(self.fail(format!("answered a catch-up with {other}")))
            }
        }
    }

    fn act<W: World>(&mut self, world: &mut W, out: &mut Vec<Vec<u8>>) -> Result<bool, HilError> {
        self.send(&ToRobot::Act)?;
        self.serve(world, out)
    }

    fn alive(&mut self, round: u32) -> bool {
        if self.kill_at.is_some_and(|r| r <= round) && !self.killed {
            let _ = self.child.kill();
            let _ = self.child.wait();
            self.killed = true;
        }
        matches!(self.child.try_wait(), Ok(None))
    }

    fn hear(&mut self, frame: &[u8]) -> Result<Took, HilError> {
        self.send(&ToRobot::Hear(frame))?;
        match self.recv()? {
            FromRobot::Heard(kind) => Ok(match kind {
                HeardKind::Report => Took::Report,
                HeardKind::Learned(n) => Took::Learned(usize::from(n)),
                HeardKind::Nothing => Took::Nothing,
                HeardKind::Dropped | HeardKind::InboxFull => Took::Rejected,
            }),
            other => {
                let other = format!("{other:?}");
                Err(self.fail(format!("answered a frame with {other}")))
            }
        }
    }

    fn pending(&mut self) -> Result<bool, HilError> {
        self.status().map(|(p, _)| p)
    }

    fn knows_all(&mut self) -> Result<bool, HilError> {
        self.status().map(|(_, k)| k)
    }

    fn is_done(&self) -> bool {
        self.done
    }

    fn knowledge(&self, c: Cell) -> Knowledge {
        serial::unpack_cell(&self.map, self.dims, c.index()).unwrap_or(Knowledge::Unknown)
    }

    fn link_stats(&self) -> LinkStats {
        self.sent
    }

    fn summary(&mut self) -> Result<NodeSummary, HilError> {
        self.send(&ToRobot::Summary)?;
        let s = match self.recv()? {
            FromRobot::Summary(s) => s,
            other => {
                let other = format!("{other:?}");
                return Err(self.fail(format!("answered a summary request with {other}")));
            }
        };
        self.figures = Some(s);
        Ok(NodeSummary {
            rounds: s.rounds,
            stop: StopReason::from_code(s.stop),
            cycles_broken: s.cycles_broken,
            lapses: s.lapses,
            bumps: s.bumps,
        })
    }
}

/// The emulator: `$QEMU_SYSTEM_ARM`, or `qemu-system-arm` on the `PATH`.
pub fn default_qemu() -> PathBuf {
    std::env::var_os("QEMU_SYSTEM_ARM").map_or_else(|| "qemu-system-arm".into(), PathBuf::from)
}
