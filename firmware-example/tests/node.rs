//! The `robot` binary's control loop (`node::serve`) on the host, over an in-memory serial
//! port: it refuses what it cannot do, drops garbage, and explores a maze alone exactly as
//! core's `Robot` does when asked the same questions.

use std::sync::mpsc::{Receiver, Sender, channel};

use mazeswarm_core::grid::{Dir, Grid};
use mazeswarm_core::methods::Nf;
use mazeswarm_core::robot::{Heard, Link, RelayPolicy, Report, Robot, RobotConfig};
use mazeswarm_core::sense::free_run;
use mazeswarm_core::serial::{
    Decoder, FromRobot, HeardKind, MAX_ENCODED, Sent, Setup, ToRobot, encode,
};
use mazeswarm_core::wire::dirty_words;
use mazeswarm_core::{Config, World};
use mazeswarm_firmware_example::node::{Meter, PortError, serve};

/// One end of a serial line: bytes in from a channel, bytes out to another.
struct Line {
    rx: Receiver<u8>,
    tx: Sender<u8>,
}

impl embedded_io::ErrorType for Line {
    type Error = embedded_io::ErrorKind;
}

impl embedded_io::Read for Line {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        match (buf.first_mut(), self.rx.recv()) {
            (Some(b), Ok(v)) => {
                *b = v;
                Ok(1)
            }
            (None, _) => Ok(0),
            // The other end hung up: end of stream.
            (_, Err(_)) => Ok(0),
        }
    }
}

impl embedded_io::Write for Line {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        for &b in buf {
            self.tx
                .send(b)
                .map_err(|_| embedded_io::ErrorKind::BrokenPipe)?;
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

struct NoMeter;

impl Meter for NoMeter {
    fn ticks(&mut self) -> u64 {
        0
    }
    fn calibration(&mut self) -> u32 {
        0
    }
    fn stack_used(&mut self) -> u32 {
        0
    }
}

/// The host's end, with the firmware's `serve` on a thread at the other.
struct Host {
    tx: Sender<u8>,
    rx: Receiver<u8>,
    decoder: Box<Decoder<MAX_ENCODED>>,
    thread: Option<std::thread::JoinHandle<PortError>>,
}

/// A received message, detached from the decoder.
#[derive(Debug, PartialEq)]
enum Got {
    Ready,
    Failed(String),
    Look { from: u16, dir: u8, range: u8 },
    Drive { from: u16, dir: u8 },
    Send(Vec<u8>),
    Caught { goal: u16 },
    Acted { done: bool, sent: Sent },
    Heard(HeardKind),
    Other(String),
}

impl Host {
    fn new() -> Host {
        let (to_fw, fw_rx) = channel();
        let (fw_tx, from_fw) = channel();
        let thread = std::thread::spawn(move || {
            let mut line = Line {
                rx: fw_rx,
                tx: fw_tx,
            };
            serve(&mut line, &mut NoMeter)
        });
        Host {
            tx: to_fw,
            rx: from_fw,
            decoder: Box::new(Decoder::new()),
            thread: Some(thread),
        }
    }

    fn raw(&self, bytes: &[u8]) {
        for &b in bytes {
            self.tx.send(b).unwrap();
        }
    }

    fn send(&self, msg: &ToRobot<'_>) {
        let mut buf = [0u8; MAX_ENCODED];
        let n = encode(msg, &mut buf).unwrap();
        self.raw(&buf[..n]);
    }

    fn recv(&mut self) -> Got {
        loop {
            let b = self.rx.recv().expect("the firmware hung up");
            if let Some(r) = self.decoder.feed(b) {
                r.expect("the firmware sent a damaged message");
                break;
            }
        }
        match self.decoder.message::<FromRobot>().unwrap() {
            FromRobot::Ready { .. } => Got::Ready,
            FromRobot::Failed(w) => Got::Failed(w.to_owned()),
            FromRobot::Look { from, dir, range } => Got::Look { from, dir, range },
            FromRobot::Drive { from, dir } => Got::Drive { from, dir },
            FromRobot::Send(f) => Got::Send(f.to_vec()),
            FromRobot::Caught { goal, .. } => Got::Caught { goal },
            FromRobot::Acted { done, sent, .. } => Got::Acted { done, sent },
            FromRobot::Heard(k) => Got::Heard(k),
            other => Got::Other(format!("{other:?}")),
        }
    }

    /// Answers looks and drives from `world` for robot `me` until the turn is over.
    fn serve_turn<W: World>(&mut self, world: &mut W) -> bool {
        self.serve_turn_sending(world, &mut Vec::new()).0
    }

    /// As [`serve_turn`](Self::serve_turn), keeping the frames the robot sends in `out`;
    /// whether it is done, and its link's counters.
    fn serve_turn_sending<W: World>(
        &mut self,
        world: &mut W,
        out: &mut Vec<Vec<u8>>,
    ) -> (bool, Sent) {
        loop {
            match self.recv() {
                Got::Look { from, dir, range } => {
                    let n = world
                        .look(0, cell(from), Dir::RAYS[usize::from(dir)], range)
                        .unwrap_or(0);
                    self.send(&ToRobot::Sensed(n));
                }
                Got::Drive { from, dir } => {
                    let ok = world
                        .drive(0, cell(from), Dir::RAYS[usize::from(dir)])
                        .is_ok();
                    self.send(&ToRobot::Drove(ok));
                }
                Got::Send(f) => out.push(f),
                Got::Acted { done, sent } => return (done, sent),
                other => panic!("unexpected {other:?} during a turn"),
            }
        }
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        // Hang up: the firmware's port reaches its end and `serve` returns.
        let (tx, _) = channel();
        self.tx = tx;
        if let Some(t) = self.thread.take() {
            assert_eq!(t.join().unwrap(), PortError::Io);
        }
    }
}

const MAZE: &str = "#######\n#.....#\n#.###.#\n#.....#\n#.#.#.#\n#.....#\n#######";

fn world() -> Grid<49> {
    Grid::from_ascii(MAZE).unwrap()
}

fn cell(i: u16) -> mazeswarm_core::Cell {
    world().dims().cell_at(usize::from(i)).unwrap()
}

fn setup<'a>(starts: &'a [u8], method: &'a str) -> Setup<'a> {
    Setup {
        rows: 7,
        cols: 7,
        me: 0,
        starts,
        method,
        lambda: 0.2,
        view_range: 2,
        round_limit: 0,
        mtu: 64,
        expiry: 10,
        zones: false,
        relay: RelayPolicy::Deltas,
        comm_range: Some(3),
    }
}

#[test]
fn refuses_what_it_cannot_do_and_drops_garbage() {
    let mut host = Host::new();
    assert_eq!(host.recv(), Got::Ready, "the port is announced at boot");
    // Garbage, a damaged message, then requests before any setup.
    host.raw(&[9, 9, 9, 0, 0xFF, 0x13, 0]);
    host.send(&ToRobot::Status);
    assert_eq!(host.recv(), Got::Failed("no setup yet".into()));
    let start = (8u16).to_le_bytes();
    host.send(&ToRobot::Setup(setup(&start, "hedac")));
    assert!(matches!(host.recv(), Got::Failed(w) if w.contains("method")));
    let mut nan = setup(&start, "cu_new");
    nan.lambda = f64::NAN;
    host.send(&ToRobot::Setup(nan));
    assert!(matches!(host.recv(), Got::Failed(w) if w.contains("lambda")));
    let mut big = setup(&start, "nf");
    big.rows = 31;
    big.cols = 31;
    host.send(&ToRobot::Setup(big));
    assert!(matches!(host.recv(), Got::Failed(w) if w.contains("capacity")));
    // And still takes a good setup.
    host.send(&ToRobot::Setup(setup(&start, "nf")));
    assert_eq!(host.recv(), Got::Ready);
}

#[test]
fn explores_alone_as_cores_robot_does() {
    // Core's robot, asked directly.
    let mut truth = world();
    let d = truth.dims();
    let start = d.cell(1, 1).unwrap();
    let mut robot: Robot<49, 1, Nf> = Robot::new(
        d,
        &[start],
        0,
        Nf,
        Config::default(),
        RobotConfig::default(),
    )
    .unwrap();
    let Ok(_) = robot.start(&mut truth);
    let mut goals = Vec::new();
    while !robot.is_done() {
        robot.catch_up(&[]);
        goals.push(robot.goal().index() as u16);
        let Ok(_) = robot.act(&mut truth);
    }

    // The firmware over the line, with a world of its own.
    let mut host = Host::new();
    assert_eq!(host.recv(), Got::Ready);
    let starts = (start.index() as u16).to_le_bytes();
    host.send(&ToRobot::Setup(setup(&starts, "nf")));
    assert_eq!(host.recv(), Got::Ready);
    let mut world = OneRobot {
        grid: world(),
        at: start,
    };
    host.send(&ToRobot::Start);
    assert!(!host.serve_turn(&mut world));
    let mut fw_goals = Vec::new();
    for _ in 0..200 {
        // Noise before every turn changes nothing.
        host.raw(&[1, 2, 3, 0]);
        host.send(&ToRobot::CatchUp);
        match host.recv() {
            Got::Caught { goal } => fw_goals.push(goal),
            other => panic!("unexpected {other:?}"),
        }
        host.send(&ToRobot::Act);
        if host.serve_turn(&mut world) {
            break;
        }
    }
    assert_eq!(fw_goals, goals, "the same goal at every turn");
    assert_eq!(world.at, robot.position(), "and the same end");
}

/// Three robots on a maze, every frame heard by everyone: the firmware, playing robot 1,
/// sends the same frames as core's robot 1 with its link, relays included (with a range of
/// 1 cell its robot believes every teammate lacks what the others said, so it forwards
/// cells and, with `all`, states), and decides the same.
#[test]
fn relays_as_cores_link_does() {
    for relay in [RelayPolicy::Deltas, RelayPolicy::All, RelayPolicy::Off] {
        let d = world().dims();
        let starts = [
            d.cell(1, 1).unwrap(),
            d.cell(3, 3).unwrap(),
            d.cell(5, 5).unwrap(),
        ];
        let mut robots: Vec<Robot<49, 3, Nf>> = (0..3)
            .map(|i| {
                Robot::new(d, &starts, i, Nf, Config::default(), RobotConfig::default()).unwrap()
            })
            .collect();
        let mut links: Vec<Link<3, { dirty_words(49) }>> = (0..3)
            .map(|i| {
                let mut l = Link::new(i, 3, 64, d).unwrap();
                l.set_relay(relay, Some(1));
                l
            })
            .collect();
        let mut worlds: Vec<OneRobot> = starts
            .iter()
            .map(|&at| OneRobot { grid: world(), at })
            .collect();
        let mut fw_world = OneRobot {
            grid: world(),
            at: starts[1],
        };
        let mut inboxes: Vec<Vec<Report>> = vec![Vec::new(); 3];

        let mut host = Host::new();
        assert_eq!(host.recv(), Got::Ready);
        let bytes: Vec<u8> = starts
            .iter()
            .flat_map(|c| (c.index() as u16).to_le_bytes())
            .collect();
        let mut s = setup(&bytes, "nf");
        s.me = 1;
        s.relay = relay;
        s.comm_range = Some(1);
        host.send(&ToRobot::Setup(s));
        assert_eq!(host.recv(), Got::Ready);

        let mut relays = 0;
        for round in 0..60 {
            for i in 0..3 {
                // Core's robot i.
                let mut out = Vec::new();
                let rep = if round == 0 {
                    Some(robots[i].start(&mut worlds[i]).unwrap())
                } else {
                    let inbox = std::mem::take(&mut inboxes[i]);
                    robots[i].catch_up(&inbox);
                    robots[i].act(&mut worlds[i]).unwrap()
                };
                if rep.is_some() || links[i].has_pending(robots[i].map()) {
                    links[i]
                        .send(rep.as_ref(), robots[i].map(), |f| out.push(f.to_vec()))
                        .unwrap();
                    links[i]
                        .send_relay(&robots[i], |f| out.push(f.to_vec()))
                        .unwrap();
                }
                if i == 1 {
                    // The firmware's robot 1, asked the same.
                    let mut fw_out = Vec::new();
                    if round > 0 {
                        host.send(&ToRobot::CatchUp);
                        assert!(
                            matches!(host.recv(), Got::Caught { goal } if goal == robots[1].goal().index() as u16)
                        );
                        host.send(&ToRobot::Act);
                    } else {
                        host.send(&ToRobot::Start);
                    }
                    let (_, sent) = host.serve_turn_sending(&mut fw_world, &mut fw_out);
                    assert_eq!(
                        fw_out, out,
                        "{relay:?}: round {round}: other frames than core's"
                    );
                    let l = links[1].stats();
                    assert_eq!(
                        (sent.relays, sent.cells_relayed, sent.states_relayed),
                        (l.relays_sent, l.cells_relayed, l.states_relayed)
                    );
                    relays = sent.relays;
                }
                for f in &out {
                    for j in (0..3).filter(|&j| j != i) {
                        if let Heard::Report(r) = links[j].receive(f, &mut robots[j]) {
                            inboxes[j].push(r);
                        }
                        if j == 1 {
                            host.send(&ToRobot::Hear(f));
                            assert!(matches!(host.recv(), Got::Heard(_)));
                        }
                    }
                }
            }
            if robots.iter().all(|r| r.is_done()) {
                break;
            }
        }
        assert_eq!(fw_world.at, robots[1].position(), "{relay:?}: the same end");
        if relay == RelayPolicy::Off {
            assert_eq!(relays, 0);
        } else {
            assert!(relays > 0, "{relay:?}: nothing relayed, nothing tested");
        }
    }
}

/// One robot's world for the firmware: the maze and where the robot is.
struct OneRobot {
    grid: Grid<49>,
    at: mazeswarm_core::Cell,
}

impl World for OneRobot {
    type Error = ();

    fn look(
        &mut self,
        _: usize,
        from: mazeswarm_core::Cell,
        dir: Dir,
        range: u8,
    ) -> Result<u8, ()> {
        Ok(free_run(&self.grid, from, dir, range))
    }

    fn drive(&mut self, _: usize, from: mazeswarm_core::Cell, dir: Dir) -> Result<(), ()> {
        let to = self.grid.dims().step(from, dir).ok_or(())?;
        if !self.grid.is_free(to) {
            return Err(());
        }
        self.at = to;
        Ok(())
    }
}
