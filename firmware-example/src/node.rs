//! The `robot` binary's control loop: one robot's planner (core's
//! [`Robot`](mazeswarm_core::robot::Robot)) and radio link
//! ([`Link`](mazeswarm_core::robot::Link)), driven over one serial port in core's serial
//! protocol ([`mazeswarm_core::serial`], docs/hil.md).
//!
//! The port is anything that implements `embedded-io`'s [`Read`] and [`Write`]: the
//! LM3S6965's UART0 under QEMU (`board::Uart0`), a real board's UART, or a byte buffer in a
//! host test. The other end owns the robot's body: it answers every sensor reading
//! ([`FromRobot::Look`]) and drive command ([`FromRobot::Drive`]), carries the radio frames
//! ([`FromRobot::Send`], [`ToRobot::Hear`]) and paces the turns ([`ToRobot::CatchUp`],
//! [`ToRobot::Act`]). Nothing here uses semihosting: the loop runs over a real UART as it is.
//!
//! Everything is in fixed capacity ([`CELLS`], [`AGENTS`], [`INBOX`], [`MAX_MTU`]): a bigger
//! maze, team or frame is refused at setup with [`FromRobot::Failed`].

use embedded_io::{Read, Write};
use heapless::Vec;
use mazeswarm_core::grid::{Cell, Dims, Dir};
use mazeswarm_core::methods::{CuNew, Nf};
use mazeswarm_core::robot::{Heard, Link, RelayPolicy, Report, Robot, RobotConfig};
use mazeswarm_core::serial::{
    self, Decoder, FromRobot, HeardKind, Sent, SerialError, Setup, Summary, ToRobot,
};
use mazeswarm_core::wire::dirty_words;
use mazeswarm_core::{AgentId, Config, Method, World};

/// Cells of the largest maze the firmware takes (15x15).
pub const CELLS: usize = 225;
/// Robots of the largest team it takes.
pub const AGENTS: usize = 10;
/// Reports it keeps between two turns: one per teammate and one more (a report sent in
/// several parts, or one heard late). A report beyond is dropped and counted
/// ([`HeardKind::InboxFull`]).
pub const INBOX: usize = AGENTS;
/// The integer its searches keep per cell: bytes, as a 15x15 maze has fewer than 255 cells
/// (the planner's search scratch takes 450 bytes instead of 900, and decides the same).
pub type Scratch = u8;
/// The largest radio frame it takes, bytes.
pub const MAX_MTU: usize = 64;
/// The largest serial message it receives: a frame of [`MAX_MTU`] with its envelope.
const RX: usize = MAX_MTU + 16;
/// The largest serial message it sends: its map at 2 bits per cell with the turn's figures.
const TX: usize = serial::packed_len(CELLS) + 32;
const WORDS: usize = dirty_words(CELLS);

/// The reports heard since the robot's last turn.
pub type Inbox = Vec<Report, INBOX>;

/// Why the loop stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PortError {
    /// The port failed or reached its end.
    Io,
    /// The other end sent a message that does not fit the protocol at this point.
    Protocol,
    /// The other end refused a move (a robot in the way): the planner takes it as a turn
    /// spent in place.
    Blocked,
}

/// How a run ended.
enum Next {
    /// A new setup is waiting in the decoder.
    Setup,
    /// The setup was refused: wait for another.
    Wait,
}

/// The serial port with its decoder and its send buffer, and the meter that times the
/// waits on it.
struct Port<'p, P, T> {
    io: &'p mut P,
    meter: &'p mut T,
    rx: Decoder<RX>,
    tx: [u8; TX],
    /// Ticks spent waiting for the other end (left out of a turn's figure).
    waited: u64,
}

impl<P: Read + Write, T: Meter> Port<'_, P, T> {
    fn send(&mut self, msg: &FromRobot<'_>) -> Result<(), PortError> {
        let n = serial::encode(msg, &mut self.tx).map_err(|_| PortError::Protocol)?;
        let bytes = self.tx.get(..n).ok_or(PortError::Protocol)?;
        self.io.write_all(bytes).map_err(|_| PortError::Io)?;
        self.io.flush().map_err(|_| PortError::Io)
    }

    /// Reads until a whole, undamaged message has arrived (damaged ones are dropped and
    /// counted by the decoder); [`message`](Self::message) then decodes it.
    fn wait(&mut self) -> Result<(), PortError> {
        let mut byte = [0u8; 1];
        loop {
            let t0 = self.meter.ticks();
            let n = self.io.read(&mut byte);
            self.waited += self.meter.ticks().saturating_sub(t0);
            let n = n.map_err(|_| PortError::Io)?;
            if n == 0 {
                return Err(PortError::Io);
            }
            if let Some(Ok(())) = self.rx.feed(byte[0]) {
                return Ok(());
            }
        }
    }

    fn message(&mut self) -> Result<ToRobot<'_>, SerialError> {
        self.rx.message()
    }

    /// The next well-formed message (bodies that are no message are dropped and counted).
    fn next(&mut self) -> Result<ToRobot<'_>, PortError> {
        loop {
            self.wait()?;
            // Decoded twice (once to test, once to hand out) so that the borrow of the
            // decoder's buffer ends in the loop; bodies are a few dozen bytes.
            if self.rx.message::<ToRobot<'_>>().is_ok() {
                return self.message().map_err(|_| PortError::Protocol);
            }
        }
    }
}

/// The robot's body seen through the port: every reading and every move is asked of the
/// other end.
struct Body<'a, 'p, P, T> {
    port: &'a mut Port<'p, P, T>,
}

fn ray(dir: Dir) -> u8 {
    Dir::RAYS.iter().position(|&d| d == dir).unwrap_or(0) as u8
}

impl<P: Read + Write, T: Meter> World for Body<'_, '_, P, T> {
    type Error = PortError;

    fn look(&mut self, _: AgentId, from: Cell, dir: Dir, range: u8) -> Result<u8, PortError> {
        self.port.send(&FromRobot::Look {
            from: from.index() as u16,
            dir: ray(dir),
            range,
        })?;
        match self.port.next()? {
            ToRobot::Sensed(n) => Ok(n.min(range)),
            _ => Err(PortError::Protocol),
        }
    }

    fn drive(&mut self, _: AgentId, from: Cell, dir: Dir) -> Result<(), PortError> {
        self.port.send(&FromRobot::Drive {
            from: from.index() as u16,
            dir: ray(dir),
        })?;
        match self.port.next()? {
            ToRobot::Drove(true) => Ok(()),
            // A refused move: the robot stays and takes the cell as held.
            ToRobot::Drove(false) => Err(PortError::Blocked),
            _ => Err(PortError::Protocol),
        }
    }
}

/// What the board measures for the figures: a clock (SysTick ticks) and the deepest stack.
pub trait Meter {
    /// Ticks of a free-running clock.
    fn ticks(&mut self) -> u64;
    /// Ticks that 4,000,000 instructions take (0 if unknown): turns ticks into instructions.
    fn calibration(&mut self) -> u32;
    /// Deepest stack so far, bytes (0 if not measured).
    fn stack_used(&mut self) -> u32;
}

/// Serves setups and runs until the port fails.
pub fn serve<P: Read + Write, T: Meter>(io: &mut P, meter: &mut T) -> PortError {
    let mut port = Port {
        io,
        meter,
        rx: Decoder::new(),
        tx: [0; TX],
        waited: 0,
    };
    // Announce the port: a host may only talk once the UART is set up (bytes that arrive
    // before are lost), so it waits for this.
    if let Err(e) = port.send(&FromRobot::Ready {
        protocol: serial::PROTOCOL,
        cells: CELLS as u32,
        agents: AGENTS as u8,
    }) {
        return e;
    }
    let mut have = false;
    loop {
        if !have {
            if let Err(e) = port.wait() {
                return e;
            }
        }
        have = false;
        let Some(outcome) = method_of(&mut port) else {
            continue;
        };
        let result = match outcome {
            Err(why) => port.send(&FromRobot::Failed(why)).map(|()| Next::Wait),
            Ok((Which::CuNew, lambda)) => session(&mut port, CuNew::new(lambda)),
            Ok((Which::Nf, _)) => session(&mut port, Nf),
        };
        match result {
            Ok(Next::Setup) => have = true,
            Ok(Next::Wait) => {}
            Err(e) => return e,
        }
    }
}

/// The method of the setup waiting in the decoder, and its lambda (`Err`: why the setup is
/// refused; `None`: the message is no message). The setup is read into a [`Plan`] in this
/// function's own frame, gone before the session starts: the session reads it again.
#[inline(never)]
fn method_of<P: Read + Write, T: Meter>(
    port: &mut Port<'_, P, T>,
) -> Option<Result<(Which, f64), &'static str>> {
    match port.message() {
        Ok(ToRobot::Setup(s)) => Some(Plan::of(&s).map(|p| (p.method, p.lambda))),
        // Anything before a setup is answered with a refusal.
        Ok(_) => Some(Err("no setup yet")),
        Err(_) => None,
    }
}

#[derive(Clone, Copy, Debug)]
enum Which {
    CuNew,
    Nf,
}

/// A setup read into owned values.
struct Plan {
    dims: Dims,
    starts: Vec<Cell, AGENTS>,
    me: AgentId,
    method: Which,
    lambda: f64,
    config: Config,
    mtu: usize,
    robot: RobotConfig,
    relay: RelayPolicy,
    comm_range: Option<u32>,
}

impl Plan {
    fn of(s: &Setup<'_>) -> Result<Plan, &'static str> {
        let dims = Dims::new(usize::from(s.rows), usize::from(s.cols)).ok_or("bad maze size")?;
        if dims.len() > CELLS {
            return Err("maze larger than the firmware's capacity");
        }
        if usize::from(s.mtu) > MAX_MTU {
            return Err("MTU larger than the firmware's");
        }
        if !s.lambda.is_finite() || s.lambda < 0.0 {
            return Err("lambda must be finite and at least 0");
        }
        let method = match s.method {
            "cu_new" => Which::CuNew,
            "nf" => Which::Nf,
            _ => return Err("method not in this firmware (cu_new, nf)"),
        };
        let mut starts = Vec::new();
        for pair in s.starts.chunks(2) {
            let [lo, hi] = pair else {
                return Err("bad starts");
            };
            let c = dims
                .cell_at(usize::from(u16::from_le_bytes([*lo, *hi])))
                .ok_or("start outside the maze")?;
            starts
                .push(c)
                .map_err(|_| "team larger than the firmware's capacity")?;
        }
        Ok(Plan {
            dims,
            starts,
            me: usize::from(s.me),
            method,
            lambda: s.lambda,
            config: Config::new()
                .with_view_range(s.view_range)
                .with_round_limit((s.round_limit > 0).then_some(s.round_limit)),
            mtu: usize::from(s.mtu),
            robot: RobotConfig::with_expiry(s.expiry).with_zones(s.zones),
            relay: s.relay,
            comm_range: s.comm_range,
        })
    }
}

/// Sets `robot` and `link` up from the setup still waiting in the decoder (read again into a
/// [`Plan`], in this function's frame only); `Err`: why it is refused.
#[inline(never)]
fn set_up<P: Read + Write, T: Meter, M: Method<AGENTS, Scratch>>(
    port: &mut Port<'_, P, T>,
    robot: &mut Robot<CELLS, AGENTS, M, Scratch>,
    link: &mut Option<Link<AGENTS, WORDS>>,
) -> Result<(), &'static str> {
    let plan = match port.message() {
        Ok(ToRobot::Setup(s)) => Plan::of(&s)?,
        _ => return Err("no setup"),
    };
    robot
        .reset(plan.dims, &plan.starts, plan.me, plan.config, plan.robot)
        .map_err(|_| "the planner refused the setup")?;
    *link = Link::new(plan.me, plan.starts.len(), plan.mtu, plan.dims);
    let l = link.as_mut().ok_or("no radio link for this MTU")?;
    l.set_relay(plan.relay, plan.comm_range);
    Ok(())
}

/// One run: serves the robot's requests until the next setup (left in the decoder for
/// [`serve`]) or a port failure. Its frame holds the robot, its link and its inbox; each
/// request is served in a function of its own (not inlined), so that the locals of one
/// (a report, the packed map, the summary) are not on the stack under another's deepest
/// calls (the catch-up's assignment; `robot.ram_total`).
// Not inlined: each method's session has its own frame, and only one is live at a time.
#[inline(never)]
fn session<P: Read + Write, T: Meter, M: Method<AGENTS, Scratch>>(
    port: &mut Port<'_, P, T>,
    method: M,
) -> Result<Next, PortError> {
    let refuse =
        |port: &mut Port<'_, P, T>, why| port.send(&FromRobot::Failed(why)).map(|()| Next::Wait);
    // Built in place: no `Result` of a whole planner or link on the stack.
    let mut robot: Robot<CELLS, AGENTS, M, Scratch> = Robot::idle(method);
    let mut link = None;
    if let Err(why) = set_up(port, &mut robot, &mut link) {
        return refuse(port, why);
    }
    let Some(link) = link.as_mut() else {
        return refuse(port, "no radio link for this MTU");
    };
    let mut inbox = Inbox::new();
    port.send(&FromRobot::Ready {
        protocol: serial::PROTOCOL,
        cells: CELLS as u32,
        agents: AGENTS as u8,
    })?;
    loop {
        port.wait()?;
        let msg = match port.message() {
            Ok(m) => m,
            Err(_) => continue,
        };
        match msg {
            ToRobot::Setup(_) => return Ok(Next::Setup),
            ToRobot::Hear(frame) => {
                let kind = hear(frame, link, &mut robot, &mut inbox);
                port.send(&FromRobot::Heard(kind))?;
            }
            ToRobot::Start | ToRobot::Act => {
                let start = matches!(msg, ToRobot::Start);
                if let Err(why) = turn(port, &mut robot, link, start)? {
                    return refuse(port, why);
                }
            }
            ToRobot::CatchUp => {
                robot.catch_up(&inbox);
                inbox.clear();
                port.send(&FromRobot::Caught {
                    ended_round: robot.ended_round(),
                    goal: robot.goal().index() as u16,
                })?;
            }
            ToRobot::Status => {
                let pending = link.has_pending(robot.map());
                let knows_all = robot.knows_all(&inbox);
                port.send(&FromRobot::Status { pending, knows_all })?;
            }
            ToRobot::Summary => summary(port, &robot, link)?,
            ToRobot::Sensed(_) | ToRobot::Drove(_) => {
                port.send(&FromRobot::Failed("an answer to no question"))?;
            }
        }
    }
}

/// A radio frame heard: a report goes to the inbox, catch-up and relayed cells into the map.
#[inline(never)]
fn hear<M: Method<AGENTS, Scratch>>(
    frame: &[u8],
    link: &mut Link<AGENTS, WORDS>,
    robot: &mut Robot<CELLS, AGENTS, M, Scratch>,
    inbox: &mut Inbox,
) -> HeardKind {
    match link.receive(frame, robot) {
        Heard::Report(r) => match inbox.push(r) {
            Ok(()) => HeardKind::Report,
            Err(_) => HeardKind::InboxFull,
        },
        Heard::Learned(n) => HeardKind::Learned(n as u16),
        Heard::Nothing => HeardKind::Nothing,
        Heard::Dropped(_) => HeardKind::Dropped,
    }
}

/// The robot's start or turn ([`play`]) and its figures ([`acted`]); `Ok(Err(why))`: a
/// frame could not be encoded. Each part has its own frame: the report and the frames' state
/// of the one are not on the stack under the other, nor the packed map under the turn's
/// deepest calls.
fn turn<P: Read + Write, T: Meter, M: Method<AGENTS, Scratch>>(
    port: &mut Port<'_, P, T>,
    robot: &mut Robot<CELLS, AGENTS, M, Scratch>,
    link: &mut Link<AGENTS, WORDS>,
    start: bool,
) -> Result<Result<(), &'static str>, PortError> {
    let t0 = port.meter.ticks();
    port.waited = 0;
    let worked = match play(port, robot, link, start)? {
        Ok(w) => w,
        Err(why) => return Ok(Err(why)),
    };
    // The turn's own work: its time less the waits for the other end's answers (the
    // frames' sending is in it).
    let ticks = port
        .meter
        .ticks()
        .saturating_sub(t0)
        .saturating_sub(port.waited);
    acted(port, robot, link, worked, ticks)?;
    Ok(Ok(()))
}

/// The robot senses, moves and sends its frames through the port: its report and catch-up
/// messages, then what it forwards of what it heard (relays on; docs/decentralized.md §15),
/// as the host's robot does. True if it worked (sent a report and is not done).
#[inline(never)]
fn play<P: Read + Write, T: Meter, M: Method<AGENTS, Scratch>>(
    port: &mut Port<'_, P, T>,
    robot: &mut Robot<CELLS, AGENTS, M, Scratch>,
    link: &mut Link<AGENTS, WORDS>,
    start: bool,
) -> Result<Result<bool, &'static str>, PortError> {
    let mut body = Body { port };
    let report = if start {
        robot.start(&mut body).map(Some)
    } else {
        robot.act(&mut body)
    };
    let report = report?;
    let pending = link.has_pending(robot.map());
    if report.is_some() || pending {
        let mut failed = Ok(());
        let mut emit = |f: &[u8]| {
            if failed.is_ok() {
                failed = port.send(&FromRobot::Send(f));
            }
        };
        let sent = link
            .send(report.as_ref(), robot.map(), &mut emit)
            .and_then(|()| link.send_relay(&*robot, &mut emit));
        failed?;
        if sent.is_err() {
            return Ok(Err("a frame could not be encoded"));
        }
    }
    Ok(Ok(report.is_some_and(|r| !r.done)))
}

/// The end of a turn: the robot's map (packed here, in this frame only), its link's
/// counters and the turn's ticks.
#[inline(never)]
fn acted<P: Read + Write, T: Meter, M: Method<AGENTS, Scratch>>(
    port: &mut Port<'_, P, T>,
    robot: &Robot<CELLS, AGENTS, M, Scratch>,
    link: &Link<AGENTS, WORDS>,
    worked: bool,
    ticks: u64,
) -> Result<(), PortError> {
    let mut map = [0u8; serial::packed_len(CELLS)];
    let n = serial::pack_map(robot.map(), &mut map).unwrap_or(0);
    let l = link.stats();
    port.send(&FromRobot::Acted {
        sent: Sent {
            frames: l.frames_sent,
            bytes: l.bytes_sent,
            cells: l.cells_sent,
            digests: l.digests_sent,
            relays: l.relays_sent,
            cells_relayed: l.cells_relayed,
            states_relayed: l.states_relayed,
        },
        acted: worked,
        done: robot.is_done(),
        map: map.get(..n).unwrap_or(&[]),
        ticks: u32::try_from(ticks).unwrap_or(u32::MAX),
    })
}

/// The robot's figures at the end of a run.
#[inline(never)]
fn summary<P: Read + Write, T: Meter, M: Method<AGENTS, Scratch>>(
    port: &mut Port<'_, P, T>,
    robot: &Robot<CELLS, AGENTS, M, Scratch>,
    link: &Link<AGENTS, WORDS>,
) -> Result<(), PortError> {
    let (s, l) = (robot.stats(), *link.stats());
    let summary = Summary {
        rounds: robot.replica().rounds(),
        stop: robot.stop_reason().map_or(255, |r| r.code()),
        cycles_broken: robot.replica().cycles_broken(),
        lapses: s.lapses,
        bumps: s.bumps,
        frames_sent: l.frames_sent,
        bytes_sent: l.bytes_sent,
        cells_sent: l.cells_sent,
        digests_sent: l.digests_sent,
        serial_dropped: port.rx.dropped(),
        stack_used: port.meter.stack_used(),
        planner_bytes: core::mem::size_of::<Robot<CELLS, AGENTS, M, Scratch>>() as u32,
        link_bytes: core::mem::size_of::<Link<AGENTS, WORDS>>() as u32,
        inbox_bytes: core::mem::size_of::<Inbox>() as u32,
        calibration: port.meter.calibration(),
    };
    port.send(&FromRobot::Summary(summary))
}
