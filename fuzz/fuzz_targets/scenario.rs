//! Scenario parsing and validation from arbitrary bytes: an error value or a scenario, never
//! a panic; a scenario that parses replays (small mazes only, to keep the fuzzer fast).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mazeswarm_sim::Scenario;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(s) = Scenario::from_json(&text, "fuzz") {
        if s.maze.len() * s.maze[0].len() <= 1024 {
            let _ = mazeswarm_sim::replay(&s);
        }
    }
});
