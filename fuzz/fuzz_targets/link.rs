//! A robot's radio link from arbitrary bytes: `robot::Link::receive` between a robot's turns
//! never panics, every report it yields names only teammates and cells of the map, nothing the
//! robot knew changes, and the robot goes on to plan its turn and send frames within its MTU.
//!
//! The input is a mode byte, then frames, each one length byte and that many bytes. With bit
//! 0 of the mode set, each frame gets a valid version, a sender in the team, its length and
//! its CRC, so that the fuzzer explores the messages behind the checks (reports, digests,
//! catch-up answers). The mode's other bits pick the robot's index.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mazeswarm_core::methods::CuNew;
use mazeswarm_core::robot::{Heard, Link, Robot, RobotConfig};
use mazeswarm_core::wire;
use mazeswarm_core::{Config, Grid, Knowledge};

const MAZE: &str = "###############\n#.....#.......#\n#.###.#.#####.#\n#.#...#.....#.#\n#.#.#######.#.#\n#.#.........#.#\n#.#####.#####.#\n#.......#.....#\n#.#####.#.###.#\n#.#...#.#...#.#\n#.#.#.#.###.#.#\n#...#.#.....#.#\n#####.#######.#\n#.............#\n###############";

fuzz_target!(|data: &[u8]| {
    let Ok(mut world) = Grid::<225>::from_ascii(MAZE) else {
        return;
    };
    let d = world.dims();
    let starts = [d.cell(1, 1), d.cell(13, 13), d.cell(7, 7)].map(|c| c.unwrap());
    let Some((&mode, mut rest)) = data.split_first() else {
        return;
    };
    let me = usize::from(mode >> 1) % 3;
    let mut robot: Robot<225, 4, CuNew> =
        Robot::new(d, &starts, me, CuNew::default(), Config::default(), RobotConfig::default())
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
});
