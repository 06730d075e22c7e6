//! A sweep under way, kept in its output directory so that `sweep --resume DIR` can finish it
//! when it was interrupted (killed, a machine's restart, a job's time limit).
//!
//! Two files, beside the outputs of any earlier sweep there, which they never touch:
//!
//! - [`STATE`], `sweep.partial.json`: the settings, the command and the paper's table to
//!   compare with, written atomically before the first exploration;
//! - [`JOURNAL`], `runs.partial.csv`: one line appended per finished exploration, its row as
//!   `runs.csv` has it after a checksum of the row (FNV-1a, 16 hexadecimal digits, a space).
//!
//! A line counts only when it is whole (ends in a newline) and its checksum matches; anything
//! else (a line cut by a kill) is dropped and its exploration run again. The outputs
//! (`sweep.json`, `runs.csv`, ...) are written only when every exploration is done, each
//! atomically, and the two files removed after them: a directory never shows a partial sweep
//! as a complete one. The rows read back are the rows written (CSV prints floats in their
//! shortest form that reads back to the same value), so the resumed outputs are the
//! uninterrupted ones, byte for byte.

use std::io::{Seek as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::{RunRow, SweepConfig, SweepError, write_atomic};

/// The settings of the sweep under way.
pub const STATE: &str = "sweep.partial.json";
/// The rows it has finished.
pub const JOURNAL: &str = "runs.partial.csv";

/// What a resumed sweep needs besides its rows: `sweep.partial.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// The command line that started the sweep.
    pub command: String,
    /// The paper's table it compares with, as `--paper FILE` gave it (`None`: the built-in
    /// one); the report names it so.
    pub paper: Option<PathBuf>,
    /// That file's absolute path, to read it from anywhere.
    #[serde(default)]
    pub paper_file: Option<PathBuf>,
    /// The settings.
    pub config: SweepConfig,
}

/// The journal of a sweep under way: append a row as each exploration finishes.
#[derive(Debug)]
pub struct Journal {
    dir: PathBuf,
    file: Mutex<std::fs::File>,
}

/// The checksum of a journal line's row.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `row` as one line of the journal.
fn line(row: &RunRow) -> Result<Vec<u8>, SweepError> {
    let csv = |source| SweepError::Csv {
        path: None,
        line: None,
        source,
    };
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.serialize(row).map_err(csv)?;
    let record = w
        .into_inner()
        .map_err(|e| csv(csv::Error::from(e.into_error())))?;
    let record = record.strip_suffix(b"\n").unwrap_or(&record);
    let mut out = format!("{:016x} ", fnv1a(record)).into_bytes();
    out.extend_from_slice(record);
    out.push(b'\n');
    Ok(out)
}

/// The row of a journal line (without its newline), if the line is whole and sound.
fn parse(line: &[u8]) -> Option<RunRow> {
    let (sum, record) = (line.get(..16)?, line.get(17..)?);
    if line.get(16) != Some(&b' ') {
        return None;
    }
    let sum = u64::from_str_radix(std::str::from_utf8(sum).ok()?, 16).ok()?;
    if sum != fnv1a(record) {
        return None;
    }
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(record);
    rd.deserialize().next()?.ok()
}

impl Journal {
    /// Starts the journal of a new sweep in `dir` (created if need be) and writes its state.
    /// Fails if `dir` holds an interrupted sweep: starting again would lose its runs.
    pub fn start(dir: &Path, state: &State) -> Result<Journal, SweepError> {
        if dir.join(STATE).exists() {
            return Err(SweepError::Interrupted {
                dir: dir.to_path_buf(),
            });
        }
        std::fs::create_dir_all(dir).map_err(SweepError::io(dir))?;
        let path = dir.join(JOURNAL);
        // The journal first, emptied: a state never points at an older sweep's rows.
        let file = std::fs::File::create(&path).map_err(SweepError::io(&path))?;
        let p = dir.join(STATE);
        let json = serde_json::to_string_pretty(state).map_err(|source| SweepError::Json {
            path: p.clone(),
            source,
        })?;
        write_atomic(&p, json.as_bytes()).map_err(SweepError::io(&p))?;
        Ok(Journal {
            dir: dir.to_path_buf(),
            file: Mutex::new(file),
        })
    }

    /// Opens the interrupted sweep in `dir`: its state and the rows it had finished, in the
    /// order they finished, each once. Lines that are not whole and sound are dropped (and
    /// their runs run again); what follows the last whole line is cut off before new lines go
    /// after it.
    pub fn resume(dir: &Path) -> Result<(State, Vec<RunRow>, Journal), SweepError> {
        let p = dir.join(STATE);
        let text = match std::fs::read_to_string(&p) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(SweepError::NothingToResume {
                    dir: dir.to_path_buf(),
                    complete: dir.join("sweep.json").exists(),
                });
            }
            Err(e) => return Err(SweepError::io(&p)(e)),
        };
        let state: State =
            serde_json::from_str(&text).map_err(|source| SweepError::Json { path: p, source })?;
        let path = dir.join(JOURNAL);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
            Err(e) => return Err(SweepError::io(&path)(e)),
        };
        let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let mut seen = std::collections::HashSet::new();
        let rows = bytes[..whole]
            .split(|&b| b == b'\n')
            .filter_map(parse)
            .filter(|r| seen.insert((r.key(), r.fault.label())))
            .collect();
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(SweepError::io(&path))?;
        file.set_len(whole as u64).map_err(SweepError::io(&path))?;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(SweepError::io(&path))?;
        Ok((
            state,
            rows,
            Journal {
                dir: dir.to_path_buf(),
                file: Mutex::new(file),
            },
        ))
    }

    /// Appends a finished exploration's row, in one write.
    pub fn append(&self, row: &RunRow) -> Result<(), SweepError> {
        let bytes = line(row)?;
        let path = || self.dir.join(JOURNAL);
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(&bytes).map_err(|e| SweepError::io(&path())(e))
    }

    /// The sweep's outputs are written: removes the state, then the journal.
    pub fn finish(self) -> Result<(), SweepError> {
        let state = self.dir.join(STATE);
        std::fs::remove_file(&state).map_err(SweepError::io(&state))?;
        drop(self.file);
        let journal = self.dir.join(JOURNAL);
        std::fs::remove_file(&journal).map_err(SweepError::io(&journal))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(run: u32) -> RunRow {
        RunRow {
            method: "cu_new".into(),
            lambda: Some(0.2),
            size: 15,
            obstacle_prob: 0.85,
            agents: 2,
            run,
            maze_seed: 12_345_678_901_234,
            rounds: 40,
            cost: 71,
            efficiency: 1.0 / 3.0,
            map_quality: 0.1 + 0.2,
            coverage: 1.0,
            stopped: mazeswarm_core::StopReason::Explored,
            fault: "rangequarter+loss0.1".parse().unwrap(),
            unreachable_left: 0,
            planning_s: None,
            exploration_time_s: Some(1e-7),
            turns_90: Some(3),
            turns_180: Some(1),
            idle_rounds: Some(2),
            radio_tx_bytes: Some(10),
            radio_rx_bytes: Some(20),
            energy_j: Some(123.456_789_012_345_67),
            rounds_lower_bound: Some(30),
            cost_lower_bound: None,
            gap: Some(4.0 / 3.0),
            rounds_all_know: None,
            comm_bytes: 5,
            comm_frames: 6,
            comm_cells: 7,
            frames_dropped: 8,
            comm_cost: Some(9),
            comm_bytes_2bit: None,
        }
    }

    #[test]
    fn a_line_reads_back_as_its_row_and_a_damaged_one_not_at_all() {
        let l = line(&row(3)).unwrap();
        assert_eq!(l.last(), Some(&b'\n'));
        let body = &l[..l.len() - 1];
        assert_eq!(parse(body), Some(row(3)));
        // Cut anywhere, or one byte changed: dropped.
        for cut in 0..body.len() {
            assert_eq!(parse(&body[..cut]), None, "cut at {cut}");
        }
        let mut bad = body.to_vec();
        let at = bad.len() - 2;
        bad[at] ^= 1;
        assert_eq!(parse(&bad), None);
    }

    #[test]
    fn resume_keeps_whole_lines_and_cuts_the_torn_tail() {
        let dir = std::env::temp_dir().join(format!("mazeswarm-journal-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let state = State {
            command: "mazeswarm sweep".into(),
            paper: None,
            paper_file: None,
            config: SweepConfig::paper(),
        };
        let j = Journal::start(&dir, &state).unwrap();
        j.append(&row(0)).unwrap();
        j.append(&row(1)).unwrap();
        j.append(&row(0)).unwrap();
        drop(j);
        assert!(matches!(
            Journal::start(&dir, &state),
            Err(SweepError::Interrupted { .. })
        ));
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(dir.join(JOURNAL))
            .unwrap();
        let torn = line(&row(2)).unwrap();
        f.write_all(&torn[..torn.len() - 1]).unwrap();
        drop(f);
        let (s, rows, j) = Journal::resume(&dir).unwrap();
        assert_eq!(s, state);
        assert_eq!(rows, vec![row(0), row(1)]);
        j.append(&row(2)).unwrap();
        drop(j);
        let (_, rows, j) = Journal::resume(&dir).unwrap();
        assert_eq!(rows, vec![row(0), row(1), row(2)]);
        j.finish().unwrap();
        assert!(!dir.join(STATE).exists() && !dir.join(JOURNAL).exists());
        assert!(matches!(
            Journal::resume(&dir),
            Err(SweepError::NothingToResume {
                complete: false,
                ..
            })
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
