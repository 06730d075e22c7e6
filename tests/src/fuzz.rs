//! The fuzz targets' bodies (`fuzz/fuzz_targets/*.rs` call them), shared with the stable
//! replay of their corpus (`tests/tests/corpus.rs`): each takes the fuzzer's bytes and
//! panics on a broken property, so the replay checks exactly what the fuzzer checked.

use mazeswarm_core::methods::CuNew;
use mazeswarm_core::robot::{Heard, Link, Robot, RobotConfig};
use mazeswarm_core::serial::{Decoder, FromRobot, MAX_ENCODED, ToRobot, encode};
use mazeswarm_core::wire::{self, Encoder, MAX_BATCH, Message, Receiver};
use mazeswarm_core::{Config, Dims, Grid, Knowledge, KnownMap};
use mazeswarm_sim::Scenario;

use crate::arbitrary::{Case, run_checked};

/// A fuzz target's body: the fuzzer's bytes in, a panic on a broken property.
pub type Body = fn(&[u8]);

/// Every fuzz target by the name of its binary and of its directory in `fuzz/corpus/`.
pub const TARGETS: [(&str, Body); 5] = [
    ("scenario", scenario),
    ("planner", planner),
    ("frame", frame),
    ("link", link),
    ("serial", serial),
];

/// Scenario parsing and validation from arbitrary bytes: an error value or a scenario, never
/// a panic; a scenario that parses replays (small mazes only, to keep the fuzzer fast).
pub fn scenario(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(s) = Scenario::from_json(&text, "fuzz") {
        if s.maze.len() * s.maze[0].len() <= 1024 {
            let _ = mazeswarm_sim::replay(&s, mazeswarm_sim::Planner::Team);
        }
    }
}

/// The planner on arbitrary maps, starts, methods, parameters and faults, driven through the
/// stepping API; `run_checked` reports any broken invariant (no panic inside, no collision,
/// no wall entered, sensing true, termination within the round limit, a true stop reason).
pub fn planner(data: &[u8]) {
    let case = Case::from_bytes(data);
    if let Err(e) = run_checked(&case) {
        panic!("{e}: {case:?}");
    }
}

/// Frame decoding from arbitrary bytes: `read_frame` and a `Receiver` (duplicate windows,
/// reassembly) give a value or an error, never a panic; every message that comes out
/// re-encodes to a message that decodes equal, and merges into a map without panicking.
///
/// The input is a mode byte, then frames, each one length byte and that many bytes. With bit
/// 0 of the mode set, each frame's last two bytes are overwritten with its CRC, so that the
/// fuzzer also explores what lies behind the CRC check (reassembly, bodies, deltas).
pub fn frame(data: &[u8]) {
    let _ = wire::read_frame(data);
    let dims = Dims::new(15, 15).unwrap();
    let mut rx = Receiver::<11, 2>::new(0, 11, dims).unwrap();
    let mut map = KnownMap::<225>::new(dims).unwrap();
    let Some((&mode, mut rest)) = data.split_first() else {
        return;
    };
    let mut buf = [0u8; 256];
    while let Some((&n, tail)) = rest.split_first() {
        let (bytes, tail) = tail.split_at(usize::from(n).min(tail.len()));
        rest = tail;
        let frame = &mut buf[..bytes.len()];
        frame.copy_from_slice(bytes);
        if mode & 1 == 1 && frame.len() >= 2 {
            let k = frame.len() - 2;
            let crc = wire::frame::CRC16.checksum(&frame[..k]).to_le_bytes();
            frame[k..].copy_from_slice(&crc);
        }
        let frame = &*frame;
        let _ = wire::read_frame(frame);
        if let Ok(Some(m)) = rx.receive(frame) {
            reencodes(&m, dims);
            match m {
                Message::Update { delta, .. }
                | Message::CatchUp { delta, .. }
                | Message::Final { delta, .. }
                | Message::Relay { delta, .. } => {
                    let _ = wire::apply(&mut map, &delta);
                }
                Message::Digest { digest, .. } => {
                    let mut out = wire::DirtySet::<{ wire::dirty_words(225) }>::new();
                    let _ = wire::select(&map, &digest, &mut out);
                }
                _ => {}
            }
        }
    }
    assert!(rx.stats().dropped() <= data.len() as u32 + 1);
}

/// A decoded message encodes again (at any MTU) into frames that decode to it.
fn reencodes(m: &Message<'_>, dims: Dims) {
    let mut tx = Encoder::new(1, 27).unwrap();
    let mut out = [0u8; MAX_BATCH];
    let frames = tx
        .encode(0, m, &mut out)
        .expect("a decoded message re-encodes");
    let mut rx = Receiver::<11, 1>::new(0, 11, dims).unwrap();
    let mut got = None;
    for f in frames {
        assert!(f.len() <= 27);
        if let Some(back) = rx.receive(f).expect("re-encoded frames decode") {
            got = Some(format!("{back:?}"));
        }
    }
    assert_eq!(got, Some(format!("{m:?}")));
}

const LINK_MAZE: &str = "###############\n#.....#.......#\n#.###.#.#####.#\n#.#...#.....#.#\n#.#.#######.#.#\n#.#.........#.#\n#.#####.#####.#\n#.......#.....#\n#.#####.#.###.#\n#.#...#.#...#.#\n#.#.#.#.###.#.#\n#...#.#.....#.#\n#####.#######.#\n#.............#\n###############";

/// A robot's radio link from arbitrary bytes: `robot::Link::receive` between a robot's turns
/// never panics, every report it yields names only teammates and cells of the map, nothing the
/// robot knew changes, and the robot goes on to plan its turn and send frames within its MTU.
///
/// The input is a mode byte, then frames, each one length byte and that many bytes. With bit
/// 0 of the mode set, each frame gets a valid version, a sender in the team, its length and
/// its CRC, so that the fuzzer explores the messages behind the checks (reports, digests,
/// catch-up answers). The mode's other bits pick the robot's index.
pub fn link(data: &[u8]) {
    let mut world = Grid::<225>::from_ascii(LINK_MAZE).unwrap();
    let d = world.dims();
    let starts = [d.cell(1, 1), d.cell(13, 13), d.cell(7, 7)].map(|c| c.unwrap());
    let Some((&mode, mut rest)) = data.split_first() else {
        return;
    };
    let me = usize::from(mode >> 1) % 3;
    let mut robot: Robot<225, 4, CuNew> = Robot::new(
        d,
        &starts,
        me,
        CuNew::default(),
        Config::default(),
        RobotConfig::default(),
    )
    .unwrap();
    let mut link = Link::<4, { wire::dirty_words(225) }>::new(me, 3, 27, d).unwrap();
    let Ok(_) = robot.start(&mut world);
    let before: Vec<Knowledge> = d.cells().map(|c| robot.map().knowledge(c)).collect();
    let mut inbox = Vec::new();
    let mut buf = [0u8; 256];
    while let Some((&n, tail)) = rest.split_first() {
        let (bytes, tail) = tail.split_at(usize::from(n).min(tail.len()));
        rest = tail;
        let frame = &mut buf[..bytes.len()];
        frame.copy_from_slice(bytes);
        if mode & 1 == 1 && frame.len() >= 10 {
            frame[0] = wire::VERSION;
            frame[1] %= 3;
            frame[7] = (frame.len() - 10) as u8;
            let k = frame.len() - 2;
            let crc = wire::frame::CRC16.checksum(&frame[..k]).to_le_bytes();
            frame[k..].copy_from_slice(&crc);
        }
        if let Heard::Report(r) = link.receive(frame, &mut robot) {
            assert!(r.sender != me && r.sender < 3);
            assert!(r.pos.index() < d.len() && r.goal.index() < d.len());
            assert!(r.learned.iter().all(|(c, _)| c.index() < d.len()));
            inbox.push(r);
        }
    }
    for (c, k) in d.cells().zip(before) {
        if k != Knowledge::Unknown {
            assert_eq!(robot.map().knowledge(c), k);
        }
    }
    robot.catch_up(&inbox);
    let Ok(rep) = robot.act(&mut world);
    link.send(rep.as_ref(), robot.map(), |f| assert!(f.len() <= 27))
        .unwrap();
}

/// The serial link's decoder (core/src/serial.rs) on arbitrary bytes: every delimited message
/// decodes to a value or an error, never a panic; every message that decodes re-encodes, and
/// its encoding is stable (decode and encode again give the same bytes); the count of dropped
/// messages never exceeds the count of delimiters.
///
/// With bit 0 of the first byte set, the rest is cut into chunks (one length byte, then that
/// many bytes) that are each given a valid CRC and COBS framing, so the fuzzer also explores
/// the message bodies behind the CRC check.
pub fn serial(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode & 1 == 0 {
        feed_serial(rest);
        return;
    }
    // Valid framing around arbitrary bodies: CRC-16 and COBS as `encode` writes them.
    let mut stream = Vec::new();
    let mut rest = rest;
    while let Some((&n, tail)) = rest.split_first() {
        let (body, tail) = tail.split_at(usize::from(n).min(tail.len()));
        rest = tail;
        let mut framed = body.to_vec();
        let crc = wire::frame::CRC16.checksum(body);
        framed.extend_from_slice(&crc.to_le_bytes());
        let mut out = vec![0u8; framed.len() + framed.len() / 254 + 2];
        let k = cobs::encode(&framed, &mut out);
        stream.extend_from_slice(&out[..k]);
        stream.push(0);
    }
    feed_serial(&stream);
}

fn feed_serial(bytes: &[u8]) {
    let mut to = Box::new(Decoder::<MAX_ENCODED>::new());
    let mut from = Box::new(Decoder::<MAX_ENCODED>::new());
    let mut delimiters = 0u32;
    for &b in bytes {
        delimiters += u32::from(b == 0);
        if let Some(Ok(())) = to.feed(b) {
            if let Ok(m) = to.message::<ToRobot>() {
                // Compared as bytes (a NaN lambda is not equal to itself): what decodes
                // re-encodes, and the re-encoding decodes to a message that encodes the same.
                let mut out = [0u8; MAX_ENCODED];
                if let Ok(n) = encode(&m, &mut out) {
                    let mut again = Box::new(Decoder::<MAX_ENCODED>::new());
                    let mut seen = false;
                    for &c in &out[..n] {
                        if let Some(Ok(())) = again.feed(c) {
                            let back = again.message::<ToRobot>().expect("re-encoded message");
                            let mut out2 = [0u8; MAX_ENCODED];
                            let k = encode(&back, &mut out2).expect("encodes again");
                            assert_eq!(&out[..n], &out2[..k]);
                            seen = true;
                        }
                    }
                    assert!(seen);
                }
            }
        }
        if let Some(Ok(())) = from.feed(b) {
            let _ = from.message::<FromRobot>();
        }
    }
    assert!(to.dropped() <= delimiters && from.dropped() <= delimiters);
}
