//! The command line's definition: every subcommand, flag, default and help text, and
//! nothing that runs.
//!
//! The binary lives in `src/bin/mazeswarm/` rather than beside the library in `src/`: its
//! modules (this one, the value parsers in [`parse`], and one module per
//! command body: `run`, `replay`, `maze`, `sweep`, `merge`, `report`, `bench`) are the
//! program's, not the library's, and `src/` keeps only what `mazeswarm_sim` exports. As in
//! ripgrep's `crates/core/flags/`, the definition stays apart from what runs it: `main`
//! parses with [`Cli`] and hands each command's arguments to its module.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use mazeswarm_core::MethodKind;

use crate::parse;

/// Multi-robot exploration of unknown mazes: the SETN 2024 cost-utility method (cu_new) and
/// its six baselines, on the same no_std planner that runs on a robot.
#[derive(Parser, Debug)]
#[command(name = "mazeswarm", version, propagate_version = true)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// Explore one generated maze and print its metrics.
    ///
    /// While it runs, rounds and coverage are shown on stderr when stderr is a terminal.
    /// Example: mazeswarm run --method nf --agents 6 --obstacle-prob 0.15 --render
    Run(RunArgs),
    /// Replay scenario files (docs/scenario-format.md); print one JSON line per file, in order.
    ///
    /// Each line has name, method, rounds, cost, stopped, coverage, efficiency, the other
    /// metrics, trace and goals (goal-based methods); docs/metrics.md §3 lists every field. A
    /// bad file is reported on stderr and the exit status is 2.
    Replay(ReplayArgs),
    /// Print a generated maze (one row per line, to look at), or with --agents a whole
    /// scenario file (maze, starts, method) that `replay` reads.
    ///
    /// The maze and starts are those `run` explores with the same --size, --obstacle-prob,
    /// --seed and --agents. Example: mazeswarm maze --agents 4 > s.json && mazeswarm replay s.json
    Maze(MazeArgs),
    /// The paper's experiment: every method on the same generated mazes, in parallel, with
    /// statistics, Copeland ranking, plots and a report in --out.
    ///
    /// The defaults are the paper's protocol (docs/model.md §8): all seven methods, 15x15,
    /// agents 1,2,4,6,8,10, p 0.85 and 0.15, 1000 runs each, view range 2, lambda 0.2
    /// (cu_new) and 0.8 (cu_jgr). Example: mazeswarm sweep --runs 100 --out out/quick
    ///
    /// It starts with a line saying how many explorations it runs, then an estimate of the
    /// time (once one exploration of each group, method and condition is timed), and shows a
    /// progress bar with the time left (on a terminal; otherwise a line at every tenth). Each
    /// finished exploration is kept in --out (sweep.partial.json and runs.partial.csv) until
    /// the outputs are written: a sweep that was interrupted is finished by
    /// `mazeswarm sweep --resume DIR`, into the outputs the uninterrupted sweep would have
    /// written, byte for byte (with --timing off; with timing on, the resumed runs' times are
    /// measured anew).
    Sweep(SweepArgs),
    /// Join the outputs of `sweep --shard K/N` runs into the outputs of a single sweep.
    Merge(MergeArgs),
    /// Hardware in the loop: one generated maze explored with every robot's planner on its
    /// own emulated Cortex-M (QEMU lm3s6965evb running the `robot` firmware), over serial.
    ///
    /// Takes run's flags and prints what `run --comm-range ...` prints for them (the same
    /// rounds, cost, trace checksum and communication, or the firmware decided differently),
    /// plus each robot firmware's figures. `cargo xtask hil` builds the firmware and checks
    /// the match. Example: mazeswarm hil --firmware robot.elf --agents 3 --comm-range 3
    #[command(mut_arg("method", |a| a.help(
        "Method: cu_new or nf, the two methods the robot firmware carries"
    )))]
    Hil(HilArgs),
    /// Rebuild summary.csv, copeland.csv, the plots and report.md from a sweep's runs.csv.
    Report(ReportArgs),
    /// Measurements behind BENCHMARKS.md (Markdown on stdout).
    #[command(subcommand, subcommand_required = true, arg_required_else_help = false)]
    Bench(BenchCommand),
}

/// Which model a run uses.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Model {
    /// mazeswarm's own: the team planner, or the radio planner.
    Ours,
    /// The follow-up paper's limited-communication model (docs/paper2.md §6).
    P2,
}

impl From<Model> for mazeswarm_sim::run::Model {
    fn from(m: Model) -> Self {
        match m {
            Model::Ours => mazeswarm_sim::run::Model::Ours,
            Model::P2 => mazeswarm_sim::run::Model::P2,
        }
    }
}

/// A named experiment: its methods, sizes, agents, densities, lambdas and runs.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Preset {
    /// The paper's experiment (the defaults of the flags).
    Paper,
    /// cu_new with lambda 0, 0.1, 0.2, 0.3, 0.5, 0.8, 1 on 15, 31, 63 and 127, p 0.15, 0.5
    /// and 0.85, 2, 4, 8 and 16 agents; 8000 runs per group on 15x15, 900 on 31x31, 450 on
    /// 63x63, 220 on 127x127: a 95% CI of the best lambda's mean rounds narrower than 2% of
    /// the mean in 44 of the 48 cells (docs/results/lambda-study; about 30 CPU-minutes).
    LambdaStudy,
    /// The follow-up paper's experiment (docs/paper2.md): every method decentralized, radio
    /// range floor(max(rows, cols) / 4), 15x15 and 31x31, p 0.85 and 0.15, 1 to 10 agents
    /// (31x31 also 15 and 20), 500 runs, view range 2; the follow-up paper's own model
    /// (`p2`) on the same mazes and starts; the team planner on the same mazes as the
    /// reference; the report compares with the follow-up paper's table and, pairwise on the
    /// same mazes, our radio planners with the p2 model.
    Paper2,
}

#[derive(Args, Debug)]
pub(crate) struct MergeArgs {
    /// The shards' output directories.
    #[arg(required = true)]
    pub(crate) dirs: Vec<PathBuf>,
    /// Where to write the merged outputs.
    #[arg(long, default_value = "out/sweep")]
    pub(crate) out: PathBuf,
    #[command(flatten)]
    pub(crate) paper: PaperArg,
}

#[derive(Args, Debug)]
pub(crate) struct ReportArgs {
    /// A sweep's output directory (with runs.csv and sweep.json).
    pub(crate) dir: PathBuf,
    #[command(flatten)]
    pub(crate) paper: PaperArg,
}

#[derive(Args, Debug)]
pub(crate) struct ReplayArgs {
    /// Scenario files.
    #[arg(required = true)]
    pub(crate) files: Vec<PathBuf>,
    /// Show the known map round by round, as `run --render` does, on stderr (stdout carries
    /// the JSON lines).
    #[arg(long)]
    pub(crate) render: bool,
    #[command(flatten)]
    pub(crate) gif: GifArgs,
    #[command(flatten)]
    pub(crate) comm: CommArgs,
    /// The model: `ours` (the team planner, or the radio planner with --decentralized or a
    /// radio flag) or `p2`, the follow-up paper's on the scenario's maze and starts
    /// (docs/paper2.md §6; no trace, no radio flags).
    #[arg(long, value_enum, default_value_t = Model::Ours)]
    pub(crate) model: Model,
}

#[derive(Args, Debug, Clone)]
pub(crate) struct GifArgs {
    /// Write an animated GIF of the run to FILE: the known map (light grey unknown, white
    /// free, dark wall), each agent as a disc in its own colour and its goal as a square of
    /// that colour, one frame per round after the initial one, titled with method, round and
    /// coverage. `replay` takes exactly one scenario file with it.
    #[arg(long, value_name = "FILE")]
    pub(crate) gif: Option<PathBuf>,
    /// Side of a maze cell in the GIF, pixels (2..=64).
    #[arg(long, default_value_t = 16, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u16).range(2..=64), requires = "gif")]
    pub(crate) gif_cell: u16,
    /// Delay between GIF frames, milliseconds (20..=60000); the last frame stays four times
    /// as long.
    #[arg(long, default_value_t = 200, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u16).range(20..=60000), requires = "gif")]
    pub(crate) gif_delay: u16,
}

#[derive(Args, Debug)]
pub(crate) struct SweepArgs {
    /// Finish the interrupted sweep in DIR (its --out): run the explorations it had not
    /// finished and write its outputs. Takes no other flag but --threads.
    #[arg(long, value_name = "DIR", conflicts_with_all = [
        "preset", "methods", "sizes", "agents", "obstacle_probs", "runs", "lambdas",
        "jgr_lambda", "view_range", "seed", "out", "shard", "timing", "paper", "energy",
        "fail_rounds", "loss_probs", "comm_ranges", "comm_model", "mtu", "claim_expiry",
        "zones", "no_zones", "presume", "model",
    ])]
    pub(crate) resume: Option<PathBuf>,
    /// A named experiment instead of --agents, --obstacle-probs, --lambdas, --jgr-lambda and
    /// --comm-ranges (which may then not be given); --methods and --sizes then choose some of
    /// the preset's, --runs replaces its runs; --seed, --out, --shard, --threads, --timing,
    /// faults and --energy still apply.
    #[arg(long, value_enum)]
    pub(crate) preset: Option<Preset>,
    /// `p2`: the follow-up paper's model runs the sweep's methods too, as condition `p2` on
    /// the same mazes and starts (beside the team planner's reference runs and any radio
    /// conditions), and the report compares our radio planners with it pairwise
    /// (docs/paper2.md §6). `ours`: our planners only. Default: ours, but p2 with --preset
    /// paper2, which runs both.
    #[arg(long, value_enum)]
    pub(crate) model: Option<Model>,
    /// Methods, comma-separated, in the order of every table (Copeland ties go to the first);
    /// each at most once, as every other list. Default: cu_new,nf,cu_mnm,cu_jgr,cu_bso,
    /// flood_fill,hedac. With --preset: some of the preset's methods, to run only those.
    #[arg(long, value_delimiter = ',', value_parser = parse::method)]
    pub(crate) methods: Vec<MethodKind>,
    /// Maze sides, comma-separated (5..=255; generated as 2*floor(n/2)+1). Default: 15. With
    /// --preset: some of the preset's sizes, to run only those.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = parse::size)]
    pub(crate) sizes: Vec<u16>,
    /// Team sizes, comma-separated (1..=64).
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,6,8,10", allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
    pub(crate) agents: Vec<u16>,
    /// Obstacle probabilities, comma-separated, each in [0, 1].
    #[arg(long, value_delimiter = ',', default_value = "0.85,0.15", allow_negative_numbers = true, value_parser = parse::prob)]
    pub(crate) obstacle_probs: Vec<f64>,
    /// Runs per (size, p, agents) group. Default: 1000. With --preset: the runs of every
    /// group instead of the preset's.
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub(crate) runs: Option<u32>,
    /// Lambdas of cu_new, comma-separated: several make a lambda sweep (rounds against lambda).
    #[arg(long, value_delimiter = ',', default_value = "0.2", allow_negative_numbers = true, value_parser = parse::lambda)]
    pub(crate) lambdas: Vec<f64>,
    /// Lambda of cu_jgr.
    #[arg(long, default_value_t = 0.8, allow_negative_numbers = true, value_parser = parse::lambda)]
    pub(crate) jgr_lambda: f64,
    /// View range R.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::value_parser!(u8).range(1..))]
    pub(crate) view_range: u8,
    /// Base seed: mazes and starts derive from it and the group, the same for every method.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = parse::seed)]
    pub(crate) seed: u64,
    /// Output directory (created if need be; checked before any exploration). Figures of an
    /// earlier sweep there that this one does not draw are removed from its plots/.
    #[arg(long, default_value = "out/sweep")]
    pub(crate) out: PathBuf,
    /// Run only shard K of N (1-based): the runs i with i % N == K - 1. Join with `merge`.
    /// A shard that holds no run (N larger than --runs) is warned of, and still written.
    #[arg(long, allow_negative_numbers = true, value_parser = parse::shard)]
    pub(crate) shard: Option<(u32, u32)>,
    /// Measure planning time (off: the timing columns are blank and outputs are
    /// byte-identical for a seed, whatever the threads).
    #[arg(long, default_value = "on", value_parser = ["on", "off"])]
    pub(crate) timing: String,
    /// Worker threads (default: one per core).
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub(crate) threads: Option<u16>,
    #[command(flatten)]
    pub(crate) paper: PaperArg,
    #[command(flatten)]
    pub(crate) energy: EnergyArg,
    /// Fault settings besides the fault-free one: agent 0 fails at each of these rounds.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) fail_rounds: Vec<u32>,
    /// Fault settings: message loss probabilities (observations a round late); with
    /// --comm-ranges, the probability that a frame is lost, for each range. Not 0: the
    /// loss-free condition always runs.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = parse::prob)]
    pub(crate) loss_probs: Vec<f64>,
    /// Radio ranges, each a decentralized condition on the same mazes beside the team
    /// planner's (docs/decentralized.md): cells (Manhattan distance), `inf` or `quarter`
    /// (floor(max(rows, cols) / 4), the follow-up paper's). Example: 1,2,3,5,8,inf.
    #[arg(long, value_delimiter = ',', value_name = "R,...", value_parser = parse::comm_range_of_sweep)]
    pub(crate) comm_ranges: Vec<mazeswarm_sim::air::CommRange>,
    /// Who in range hears in the decentralized conditions: manhattan (the default) or los.
    /// This and the radio flags below need a decentralized condition (--comm-ranges or
    /// --preset paper2).
    #[arg(long, value_name = "MODEL", value_parser = parse::comm_model)]
    pub(crate) comm_model: Option<mazeswarm_sim::air::CommModel>,
    /// Largest radio frame in bytes in the decentralized conditions (18..=255; default 64).
    #[arg(long, value_name = "BYTES", allow_negative_numbers = true, value_parser = parse::mtu)]
    pub(crate) mtu: Option<usize>,
    /// Rounds after which a teammate not heard from stops blocking its cell and holding its
    /// goal, in the decentralized conditions (1..; default 10).
    #[arg(long, value_name = "ROUNDS", allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) claim_expiry: Option<u32>,
    /// Zones in the decentralized conditions, in teams of at most 8 robots (see `run
    /// --zones`; only cu_new and nf read them, so at least one of them must be among
    /// --methods). The paper2 preset has them.
    #[arg(long, conflicts_with = "no_zones")]
    pub(crate) zones: bool,
    /// No zones, even where the preset has them (`--preset paper2 --no-zones`).
    #[arg(long)]
    pub(crate) no_zones: bool,
    /// What robots are told of cells their teammates have seen, in the decentralized
    /// conditions: off (the default) or oracle (see `run --presume`; only cu_new reads it, so
    /// oracle needs it among --methods).
    #[arg(long, value_name = "MODE")]
    pub(crate) presume: Option<mazeswarm_sim::air::Presume>,
    /// What robots forward of what they heard, in the decentralized conditions (see `run
    /// --relay`): off, deltas (the default) or all.
    #[arg(long, value_name = "POLICY")]
    pub(crate) relay: Option<mazeswarm_sim::air::Relay>,
}

#[derive(Args, Debug, Clone, Copy)]
pub(crate) struct EnergyArg {
    /// Energy prices in joules, KEY=J,...: move (one cell), turn90, turn180, idle (a round
    /// standing still), tx and rx (a radio byte). Keys not given keep the default, a
    /// TurtleBot3 Burger on 0.3 m cells (docs/metrics.md):
    /// move=10.9,turn90=4.42,turn180=8.84,idle=6.14,tx=1.15e-7,rx=1.1e-7. Default: those
    /// prices (`default`).
    #[arg(
        long,
        value_name = "PRICES",
        default_value = "default",
        hide_default_value = true
    )]
    pub(crate) energy: mazeswarm_sim::energy::Prices,
}

#[derive(Args, Debug, Clone)]
pub(crate) struct PaperArg {
    /// The paper's table to compare with, in the form of data/reference/paper-15x15.csv
    /// (default: that table, built into the program). A missing or malformed file is an error.
    #[arg(long, value_name = "FILE")]
    pub(crate) paper: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub(crate) enum BenchCommand {
    /// Golden replay time against the published code's, and agent-steps per second of every
    /// method on 15x15 mazes with 1 and 10 agents.
    Speed {
        /// Directory of golden scenarios (default: the repository's data/reference/golden).
        #[arg(long, value_name = "DIR")]
        goldens: Option<PathBuf>,
        /// Replays of each golden file.
        #[arg(long, default_value_t = 20, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
        repeats: u32,
        /// Generated mazes per (method, p, agents) cell.
        #[arg(long, default_value_t = 200, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
        runs: u32,
    },
    /// Time per agent step of every method against the number of cells (large maps), as a
    /// table on stdout and a log-log plot.
    Scaling {
        /// Maze sides (5..=255).
        #[arg(long, value_delimiter = ',', default_value = "15,31,63,127,255", allow_negative_numbers = true, value_parser = parse::size)]
        sizes: Vec<u16>,
        /// Agents (1..=64).
        #[arg(long, default_value_t = 16, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
        agents: u16,
        /// Obstacle probability.
        #[arg(long, default_value_t = 0.85, allow_negative_numbers = true, value_parser = parse::prob)]
        obstacle_prob: f64,
        /// Generated mazes per method and size.
        #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
        runs: u32,
        /// Where to write the plot (PNG and SVG; the extension is added).
        #[arg(long, default_value = "out/scaling")]
        plot: PathBuf,
    },
    /// µs per agent step (CPU time) of the chosen methods on generated mazes, for every team
    /// size and obstacle probability: issue 27's target table (cu_new at most 1 µs on 15x15 for
    /// every team size of the paper). Prints the agent steps of the whole command too, to
    /// divide an instruction count by. Example: mazeswarm bench steps --methods cu_new --runs 200
    Steps {
        /// Methods, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "cu_new,nf,cu_jgr", value_parser = parse::method)]
        methods: Vec<MethodKind>,
        /// Maze side (5..=255).
        #[arg(long, default_value_t = 15, allow_negative_numbers = true, value_parser = parse::size)]
        size: u16,
        /// Team sizes, comma-separated (1..=64).
        #[arg(long, value_delimiter = ',', default_value = "1,2,4,6,8,10", allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
        agents: Vec<u16>,
        /// Obstacle probabilities, comma-separated, each in [0, 1].
        #[arg(long, value_delimiter = ',', default_value = "0.85,0.15", allow_negative_numbers = true, value_parser = parse::prob)]
        obstacle_probs: Vec<f64>,
        /// Generated mazes per (method, p, agents) cell.
        #[arg(long, default_value_t = 200, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
        runs: u32,
    },
    /// How often HEDAC with an f32 or 16.16 fixed-point field reproduces the f64 decisions,
    /// on the hedac goldens and generated 15x15 mazes.
    HedacField {
        /// Directory of golden scenarios (default: the repository's data/reference/golden).
        #[arg(long, value_name = "DIR")]
        goldens: Option<PathBuf>,
        /// Generated mazes per density.
        #[arg(long, default_value_t = 200, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
        runs: u32,
    },
}

#[derive(Args, Debug, Clone)]
pub(crate) struct MazeOpts {
    /// Side of the maze; generated mazes are 2*floor(size/2)+1 cells wide (5..=255).
    #[arg(long, default_value_t = 15, allow_negative_numbers = true, value_parser = parse::size)]
    pub(crate) size: u16,
    /// Obstacle probability p in [0, 1]: 0.85 gives corridors, 0.15 an almost open room.
    #[arg(long, default_value_t = 0.85, allow_negative_numbers = true, value_parser = parse::prob)]
    pub(crate) obstacle_prob: f64,
    /// Seed of the maze and the starts.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = parse::seed)]
    pub(crate) seed: u64,
}

#[derive(Args, Debug)]
pub(crate) struct RunArgs {
    /// Method: cu_new, nf, cu_mnm, cu_jgr, cu_bso, flood_fill, hedac, or cu_zone (beyond
    /// the paper, docs/methods-beyond.md).
    #[arg(long, default_value = "cu_new", value_parser = parse::method)]
    pub(crate) method: MethodKind,
    /// The model: `ours` (the team planner, or the radio planner with --decentralized /
    /// --comm-range) or `p2`, the follow-up paper's as its published code runs it (own maps,
    /// a broadcast after every move within floor(max(rows, cols) / 4), Voronoi regions, a
    /// central observer; docs/paper2.md §6; cu_new under it is CU-LVP).
    #[arg(long, value_enum, default_value_t = Model::Ours)]
    pub(crate) model: Model,
    #[command(flatten)]
    pub(crate) maze: MazeOpts,
    /// Number of agents (1..=64).
    #[arg(long, default_value_t = 4, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
    pub(crate) agents: u16,
    /// View range R in cells (1..=255, at most the maze's side).
    #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::value_parser!(u8).range(1..))]
    pub(crate) view_range: u8,
    #[command(flatten)]
    pub(crate) params: ParamArgs,
    /// Show the known map round by round (unknown '?' or '~', free '.', wall '#', agents
    /// 0-9a-zA-Z then '@', '$' and '+', goals '*'); on stderr with --json, so that stdout
    /// stays one JSON line. On a radio run: what the robots know together (the union of
    /// their maps), or robot K's own map with --view-of K.
    #[arg(long)]
    pub(crate) render: bool,
    /// With --render or --gif on a radio run: show robot K's own map instead of the union.
    #[arg(long, value_name = "K", allow_negative_numbers = true, value_parser = parse::robot)]
    pub(crate) view_of: Option<usize>,
    /// Print the result as one JSON line instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    #[command(flatten)]
    pub(crate) faults: FaultArgs,
    #[command(flatten)]
    pub(crate) energy: EnergyArg,
    #[command(flatten)]
    pub(crate) comm: CommArgs,
    #[command(flatten)]
    pub(crate) gif: GifArgs,
}

#[derive(Args, Debug)]
pub(crate) struct HilArgs {
    #[command(flatten)]
    pub(crate) run: RunArgs,
    /// The robot firmware's ELF: firmware-example's `robot` binary, built for
    /// thumbv7m-none-eabi (`cargo xtask hil` builds it and passes it here).
    #[arg(long, value_name = "ELF")]
    pub(crate) firmware: PathBuf,
    /// The emulator (default: $QEMU_SYSTEM_ARM, or qemu-system-arm on the PATH).
    #[arg(long, value_name = "PROGRAM")]
    pub(crate) qemu: Option<PathBuf>,
    /// Kill robot K's emulator at the start of round R: the run finds it gone and treats it
    /// as failed, as --fail K@R does. (The robot firmware carries cu_new and nf.)
    #[arg(long, value_name = "K@R", allow_negative_numbers = true, value_parser = parse::fail)]
    pub(crate) kill: Option<(usize, u32)>,
    /// Inject a burst of random bytes on robot K's serial line before each of its turns; its
    /// firmware drops and counts them, and decides as without them.
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub(crate) garbage: Option<usize>,
}

/// One planner per robot, each with its own map, talking over a radio (docs/decentralized.md).
#[derive(Args, Debug, Clone, Copy)]
pub(crate) struct CommArgs {
    /// Run decentralized: every robot its own planner and map, sharing what it learns by
    /// radio (with perfect communication it decides exactly as the team planner).
    #[arg(long)]
    pub(crate) decentralized: bool,
    /// Radio range in cells (Manhattan distance at send time), `inf`, or `quarter`
    /// (floor(max(rows, cols) / 4), the follow-up paper's); implies --decentralized.
    /// Default when on the radio: inf.
    #[arg(long, value_name = "R|inf|quarter", allow_negative_numbers = true, value_parser = parse::comm_range)]
    pub(crate) comm_range: Option<mazeswarm_sim::air::CommRange>,
    /// Who in range hears: `manhattan` (through walls, as the follow-up paper) or `los` (only
    /// along a line of sight through free cells); implies --decentralized. Default when on
    /// the radio: manhattan.
    #[arg(long, value_name = "MODEL", value_parser = parse::comm_model)]
    pub(crate) comm_model: Option<mazeswarm_sim::air::CommModel>,
    /// Largest radio frame in bytes (18..=255; BLE, LoRa and 802.15.4 carry 27 to 255);
    /// implies --decentralized. Default when on the radio: 64.
    #[arg(long, value_name = "BYTES", allow_negative_numbers = true, value_parser = parse::mtu)]
    pub(crate) mtu: Option<usize>,
    /// Rounds after which a teammate not heard from stops blocking its cell and holding its
    /// goal (1..; default 10); implies --decentralized.
    #[arg(long, value_name = "ROUNDS", allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) claim_expiry: Option<u32>,
    /// Zones: while a robot has not heard some teammate, it chooses its goals among the cells
    /// nearest to the start of a robot it has heard (cu_new and nf); implies --decentralized.
    /// Only in teams of at most 8 robots: a larger team's zones are a few cells each, and
    /// cost rounds on the pilots (docs/decentralized.md §17); a larger team runs as without.
    #[arg(long)]
    pub(crate) zones: bool,
    /// Cells a robot is told that a teammate has probably seen, so that cu_new prefers the
    /// others: `off` (the default: it knows what it saw and heard) or `oracle` (an
    /// experiment, no real robot's knowledge: at every round, every cell that some robot
    /// knows, as the follow-up paper's CU-LVP reads when it picks a robot's next region);
    /// implies --decentralized. Default when on the radio: off.
    #[arg(long, value_name = "MODE")]
    pub(crate) presume: Option<mazeswarm_sim::air::Presume>,
    /// What a robot forwards of what it heard to teammates that may lack it
    /// (docs/decentralized.md §15): `off`, `deltas` (cells learned from teammates) or `all`
    /// (cells, and teammates' positions, goals, claims and final reports); implies
    /// --decentralized. Default when on the radio: deltas (chosen on a pilot).
    #[arg(long, value_name = "POLICY")]
    pub(crate) relay: Option<mazeswarm_sim::air::Relay>,
}

#[derive(Args, Debug, Clone)]
pub(crate) struct FaultArgs {
    /// A robot fails: AGENT@ROUND (0-based agent; it does not act from that round on and
    /// stays as an obstacle). Repeat for several robots: --fail 0@10 --fail 2@25.
    #[arg(long, value_name = "K@R", allow_negative_numbers = true, value_parser = parse::fail)]
    pub(crate) fail: Vec<(usize, u32)>,
    /// Loss probability in [0, 1]: per robot and turn that its observations reach the team a
    /// round late; on a radio run, per frame and receiver that the frame is lost.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse::prob)]
    pub(crate) loss_prob: f64,
}

#[derive(Args, Debug, Clone, Copy)]
pub(crate) struct ParamArgs {
    /// Lambda of cu_new (default 0.2) and cu_jgr (default 0.8); >= 0.
    #[arg(long, allow_negative_numbers = true, value_parser = parse::lambda)]
    pub(crate) lambda: Option<f64>,
    /// HEDAC's alpha (> 0).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = parse::alpha)]
    pub(crate) hedac_alpha: f64,
    /// HEDAC's Jacobi sweeps per round (1..=100000).
    #[arg(long, default_value_t = 100, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) hedac_iterations: u32,
    /// HEDAC's field number type: f64 (as published), f32, or fixed (16.16 fixed point).
    #[arg(long, default_value = "f64", value_parser = parse::hedac_field)]
    pub(crate) hedac_field: mazeswarm_core::methods::HedacField,
    /// Seed of a method's own random source (cu_mnm's path ties).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = parse::seed)]
    pub(crate) method_seed: u64,
}

#[derive(Args, Debug)]
pub(crate) struct MazeArgs {
    #[command(flatten)]
    pub(crate) maze: MazeOpts,
    /// Print a whole scenario with this many agents placed on distinct free cells (1..=64).
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
    pub(crate) agents: Option<u16>,
    /// The scenario's method (with --agents).
    #[arg(long, default_value = "cu_new", value_parser = parse::method)]
    pub(crate) method: MethodKind,
}
