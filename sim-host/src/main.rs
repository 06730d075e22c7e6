//! `mazeswarm`: multi-robot maze exploration from the command line.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use mazeswarm_core::MethodKind;
use mazeswarm_core::methods::Params;
use mazeswarm_sim::sim::{
    FieldType, Maze, MethodSpec, Record, RoundHook, RoundView, replay_line_with, simulate,
};

/// Multi-robot exploration of unknown mazes: the SETN 2024 cost-utility method (cu_new) and
/// its six baselines, on the same no_std planner that runs on a robot.
#[derive(Parser, Debug)]
#[command(name = "mazeswarm", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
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
    /// Print a generated maze (one row per line), or a whole scenario with --agents.
    Maze(MazeArgs),
    /// The paper's experiment: every method on the same generated mazes, in parallel, with
    /// statistics, Copeland ranking, plots and a report in --out.
    ///
    /// The defaults are the paper's protocol (docs/model.md §8): all seven methods, 15x15,
    /// agents 1,2,4,6,8,10, p 0.85 and 0.15, 1000 runs each, view range 2, lambda 0.2
    /// (cu_new) and 0.8 (cu_jgr). Example: mazeswarm sweep --runs 100 --out out/quick
    Sweep(SweepArgs),
    /// Join the outputs of `sweep --shard K/N` runs into the outputs of a single sweep.
    Merge {
        /// The shards' output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the merged outputs.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        #[command(flatten)]
        paper: PaperArg,
    },
    /// Rebuild summary.csv, copeland.csv, the plots and report.md from a sweep's runs.csv.
    Report {
        /// A sweep's output directory (with runs.csv and sweep.json).
        dir: PathBuf,
        #[command(flatten)]
        paper: PaperArg,
    },
    /// Measurements behind BENCHMARKS.md (Markdown on stdout).
    #[command(subcommand, subcommand_required = true, arg_required_else_help = false)]
    Bench(BenchCommand),
}

/// A named experiment: its methods, sizes, agents, densities, lambdas and runs.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Preset {
    /// The paper's experiment (the defaults of the flags).
    Paper,
    /// cu_new with lambda 0, 0.1, 0.2, 0.3, 0.5, 0.8, 1 on 15, 31, 63 and 127, p 0.15, 0.5
    /// and 0.85, 2, 4, 8 and 16 agents; 8000 runs per group on 15x15, 900 on 31x31, 450 on
    /// 63x63, 220 on 127x127, enough for a 95% CI of the mean rounds narrower than 2% of the
    /// mean (see docs/results/lambda-study).
    LambdaStudy,
}

#[derive(Args, Debug)]
struct ReplayArgs {
    /// Scenario files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Show the known map round by round, as `run --render` does, on stderr (stdout carries
    /// the JSON lines).
    #[arg(long)]
    render: bool,
    #[command(flatten)]
    gif: GifArgs,
}

#[derive(Args, Debug, Clone)]
struct GifArgs {
    /// Write an animated GIF of the run to FILE: the known map (light grey unknown, white
    /// free, dark wall), each agent as a disc in its own colour and its goal as a square of
    /// that colour, one frame per round after the initial one, titled with method, round and
    /// coverage. `replay` takes exactly one scenario file with it.
    #[arg(long, value_name = "FILE")]
    gif: Option<PathBuf>,
    /// Side of a maze cell in the GIF, pixels (2..=64).
    #[arg(long, default_value_t = 16, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u16).range(2..=64), requires = "gif")]
    gif_cell: u16,
    /// Delay between GIF frames, milliseconds (20..=60000); the last frame stays four times
    /// as long.
    #[arg(long, default_value_t = 200, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u16).range(20..=60000), requires = "gif")]
    gif_delay: u16,
}

impl GifArgs {
    fn writer(&self) -> anyhow::Result<Option<mazeswarm_sim::gif::GifWriter>> {
        let Some(path) = &self.gif else {
            return Ok(None);
        };
        let opts = mazeswarm_sim::gif::GifOptions {
            cell: self.gif_cell,
            delay_ms: self.gif_delay,
        };
        mazeswarm_sim::gif::GifWriter::create(path, opts)
            .map(Some)
            .map_err(anyhow::Error::msg)
    }
}

#[derive(Args, Debug)]
struct SweepArgs {
    /// A named experiment instead of --methods, --sizes, --agents, --obstacle-probs,
    /// --lambdas, --jgr-lambda and --runs (which may then not be given); --seed, --out,
    /// --shard, --threads, --timing, faults and --energy still apply.
    #[arg(long, value_enum)]
    preset: Option<Preset>,
    /// Methods, comma-separated, in the order of every table (Copeland ties go to the first).
    #[arg(long, value_delimiter = ',', value_parser = parse_method,
          default_value = "cu_new,nf,cu_mnm,cu_jgr,cu_bso,flood_fill,hedac")]
    methods: Vec<MethodKind>,
    /// Maze sides, comma-separated (5..=255; generated as 2*floor(n/2)+1).
    #[arg(long, value_delimiter = ',', default_value = "15", allow_negative_numbers = true, value_parser = parse_size)]
    sizes: Vec<u16>,
    /// Team sizes, comma-separated (1..=64).
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,6,8,10", allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
    agents: Vec<u16>,
    /// Obstacle probabilities, comma-separated, each in [0, 1].
    #[arg(long, value_delimiter = ',', default_value = "0.85,0.15", allow_negative_numbers = true, value_parser = parse_prob)]
    obstacle_probs: Vec<f64>,
    /// Runs per (size, p, agents) group.
    #[arg(long, default_value_t = 1000, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    runs: u32,
    /// Lambdas of cu_new, comma-separated: several make a lambda sweep (rounds against lambda).
    #[arg(long, value_delimiter = ',', default_value = "0.2", allow_negative_numbers = true, value_parser = parse_lambda)]
    lambdas: Vec<f64>,
    /// Lambda of cu_jgr.
    #[arg(long, default_value_t = 0.8, allow_negative_numbers = true, value_parser = parse_lambda)]
    jgr_lambda: f64,
    /// View range R.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::value_parser!(u8).range(1..))]
    view_range: u8,
    /// Base seed: mazes and starts derive from it and the group, the same for every method.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = parse_seed)]
    seed: u64,
    /// Output directory.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
    /// Run only shard K of N (1-based): the runs i with i % N == K - 1. Join with `merge`.
    #[arg(long, allow_negative_numbers = true, value_parser = parse_shard)]
    shard: Option<(u32, u32)>,
    /// Measure planning time (off: the timing columns are blank and outputs are
    /// byte-identical for a seed, whatever the threads).
    #[arg(long, default_value = "on", value_parser = ["on", "off"])]
    timing: String,
    /// Worker threads (default: one per core).
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
    #[command(flatten)]
    paper: PaperArg,
    #[command(flatten)]
    energy: EnergyArg,
    /// Fault settings besides the fault-free one: agent 0 fails at each of these rounds.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
    fail_rounds: Vec<u32>,
    /// Fault settings: message loss probabilities (observations a round late).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = parse_prob)]
    loss_probs: Vec<f64>,
}

#[derive(Args, Debug, Clone, Copy)]
struct EnergyArg {
    /// Energy prices in joules, KEY=J,...: move (one cell), turn90, turn180, idle (a round
    /// standing still), tx and rx (a radio byte). Keys not given keep the default, a
    /// TurtleBot3 Burger on 0.3 m cells (docs/metrics.md):
    /// move=10.9,turn90=4.42,turn180=8.84,idle=6.14,tx=1.15e-7,rx=1.1e-7.
    #[arg(long, value_name = "PRICES", default_value = "default")]
    energy: mazeswarm_sim::energy::Prices,
}

#[derive(Args, Debug, Clone)]
struct PaperArg {
    /// The paper's table to compare with, in the form of data/reference/paper-15x15.csv
    /// (default: that table, built into the program). A missing or malformed file is an error.
    #[arg(long, value_name = "FILE")]
    paper: Option<PathBuf>,
}

impl PaperArg {
    fn load(&self) -> anyhow::Result<mazeswarm_sim::report::PaperTable> {
        mazeswarm_sim::report::PaperTable::load(self.paper.as_deref())
            .map_err(|e| anyhow::anyhow!("--paper {e}"))
    }
}

fn parse_shard(s: &str) -> Result<(u32, u32), String> {
    let (k, n) = s.split_once('/').ok_or("expected K/N, such as 2/4")?;
    let k: u32 = k
        .trim()
        .parse()
        .map_err(|_| format!("{k:?} is not a number"))?;
    let n: u32 = n
        .trim()
        .parse()
        .map_err(|_| format!("{n:?} is not a number"))?;
    if n == 0 || k == 0 || k > n {
        return Err(format!("shard {k}/{n}: K must be in 1..=N"));
    }
    Ok((k, n))
}

#[derive(Subcommand, Debug)]
enum BenchCommand {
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
        #[arg(long, value_delimiter = ',', default_value = "15,31,63,127,255", allow_negative_numbers = true, value_parser = parse_size)]
        sizes: Vec<u16>,
        /// Agents (1..=64).
        #[arg(long, default_value_t = 16, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
        agents: u16,
        /// Obstacle probability.
        #[arg(long, default_value_t = 0.85, allow_negative_numbers = true, value_parser = parse_prob)]
        obstacle_prob: f64,
        /// Generated mazes per method and size.
        #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..))]
        runs: u32,
        /// Where to write the plot (PNG and SVG; the extension is added).
        #[arg(long, default_value = "out/scaling")]
        plot: PathBuf,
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
struct MazeOpts {
    /// Side of the maze; generated mazes are 2*floor(size/2)+1 cells wide (5..=255).
    #[arg(long, default_value_t = 15, allow_negative_numbers = true, value_parser = parse_size)]
    size: u16,
    /// Obstacle probability p in [0, 1]: 0.85 gives corridors, 0.15 an almost open room.
    #[arg(long, default_value_t = 0.85, allow_negative_numbers = true, value_parser = parse_prob)]
    obstacle_prob: f64,
    /// Seed of the maze and the starts.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = parse_seed)]
    seed: u64,
}

#[derive(Args, Debug)]
struct RunArgs {
    /// Method: cu_new, nf, cu_mnm, cu_jgr, cu_bso, flood_fill or hedac.
    #[arg(long, default_value = "cu_new", value_parser = parse_method)]
    method: MethodKind,
    #[command(flatten)]
    maze: MazeOpts,
    /// Number of agents (1..=64).
    #[arg(long, default_value_t = 4, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
    agents: u16,
    /// View range R in cells (1..=255, at most the maze's side).
    #[arg(long, default_value_t = 2, allow_negative_numbers = true, value_parser = clap::value_parser!(u8).range(1..))]
    view_range: u8,
    #[command(flatten)]
    params: ParamArgs,
    /// Show the known map round by round (unknown '?' or '~', free '.', wall '#', agents
    /// 0-9a-z, goals '*'); on stderr with --json, so that stdout stays one JSON line.
    #[arg(long)]
    render: bool,
    /// Print the result as one JSON line instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    faults: FaultArgs,
    #[command(flatten)]
    energy: EnergyArg,
    #[command(flatten)]
    gif: GifArgs,
}

#[derive(Args, Debug, Clone, Copy)]
struct FaultArgs {
    /// A robot fails: AGENT@ROUND (0-based agent; it does not act from that round on and
    /// stays as an obstacle).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_fail)]
    fail: Option<(usize, u32)>,
    /// Probability per robot and turn that its observations reach the team a round late.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_prob)]
    loss_prob: f64,
}

fn parse_fail(s: &str) -> Result<(usize, u32), String> {
    let (a, r) = s
        .split_once('@')
        .ok_or("expected AGENT@ROUND, such as 0@10")?;
    let a: usize = a
        .trim()
        .parse()
        .map_err(|_| format!("agent {a:?} is not a number"))?;
    let r: u32 = r
        .trim()
        .parse()
        .map_err(|_| format!("round {r:?} is not a number"))?;
    if r == 0 {
        return Err("rounds count from 1".into());
    }
    Ok((a, r))
}

#[derive(Args, Debug, Clone, Copy)]
struct ParamArgs {
    /// Lambda of cu_new (default 0.2) and cu_jgr (default 0.8); >= 0.
    #[arg(long, allow_negative_numbers = true, value_parser = parse_lambda)]
    lambda: Option<f64>,
    /// HEDAC's alpha (> 0).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = parse_alpha)]
    hedac_alpha: f64,
    /// HEDAC's Jacobi sweeps per round (1..=100000).
    #[arg(long, default_value_t = 100, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    hedac_iterations: u32,
    /// HEDAC's field number type.
    #[arg(long, value_enum, default_value_t = FieldType::F64)]
    hedac_field: FieldType,
    /// Seed of a method's own random source (cu_mnm's path ties).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = parse_seed)]
    method_seed: u64,
}

impl ParamArgs {
    fn params(&self) -> Params {
        Params {
            lambda: self.lambda,
            hedac_alpha: self.hedac_alpha,
            hedac_iterations: self.hedac_iterations,
            seed: self.method_seed,
        }
    }
}

#[derive(Args, Debug)]
struct MazeArgs {
    #[command(flatten)]
    maze: MazeOpts,
    /// Print a whole scenario with this many agents placed on distinct free cells (1..=64).
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u16).range(1..=64))]
    agents: Option<u16>,
    /// The scenario's method (with --agents).
    #[arg(long, default_value = "cu_new", value_parser = parse_method)]
    method: MethodKind,
}

fn parse_method(s: &str) -> Result<MethodKind, String> {
    s.parse::<MethodKind>().map_err(|e| e.to_string())
}

/// The smallest maze side: a generated 5x5 maze always has free cells, a 3x3 one none.
const MIN_SIZE: u16 = 5;

fn parse_size(s: &str) -> Result<u16, String> {
    let n: i64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a whole number"))?;
    let side = |n: i64| 2 * (n / 2) + 1;
    match n {
        5..=255 => Ok(n as u16),
        ..0 => Err(format!("{n} is negative; the smallest size is {MIN_SIZE}")),
        0..=3 => Err(format!(
            "{n} is too small: a {0}x{0} maze has no free cell; the smallest size is {MIN_SIZE}",
            side(n)
        )),
        4 => Err(format!(
            "4 would make the same 5x5 maze as 5 (sides are odd); the smallest size is {MIN_SIZE}"
        )),
        _ => Err(format!("{n} is not in {MIN_SIZE}..=255")),
    }
}

fn parse_seed(s: &str) -> Result<u64, String> {
    let t = s.trim();
    match t.parse::<u64>() {
        Ok(n) => Ok(n),
        Err(_) if t.starts_with('-') && t[1..].parse::<u64>().is_ok() => Err(format!(
            "{t} is negative: seeds are whole numbers in 0..={}",
            u64::MAX
        )),
        Err(_) => Err(format!("{t:?} is not a whole number in 0..={}", u64::MAX)),
    }
}

fn parse_prob(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(p) if (0.0..=1.0).contains(&p) => Ok(p),
        Ok(p) => Err(format!("{p} is outside [0, 1]")),
        Err(e) => Err(e.to_string()),
    }
}

fn parse_lambda(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(l) if l.is_finite() && l >= 0.0 => Ok(l),
        Ok(l) => Err(format!("{l} must be a finite number >= 0")),
        Err(e) => Err(e.to_string()),
    }
}

fn parse_alpha(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(a) if a.is_finite() && a > 0.0 => Ok(a),
        Ok(a) => Err(format!("{a} must be a finite number > 0")),
        Err(e) => Err(e.to_string()),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprint!("{}", usage_error(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Run(a) => cmd_run(a),
        Command::Replay(a) => return cmd_replay(&a),
        Command::Maze(a) => cmd_maze(a),
        Command::Sweep(a) => cmd_sweep(a),
        Command::Merge { dirs, out, paper } => cmd_merge(&dirs, &out, &paper),
        Command::Report { dir, paper } => cmd_report(&dir, &paper),
        Command::Bench(b) => match b {
            BenchCommand::Speed {
                goldens,
                repeats,
                runs,
            } => mazeswarm_sim::goldens_or_default(goldens.as_deref())
                .and_then(|g| mazeswarm_sim::bench::report(&g, repeats, runs)),
            BenchCommand::HedacField { goldens, runs } => {
                mazeswarm_sim::goldens_or_default(goldens.as_deref())
                    .and_then(|g| mazeswarm_sim::bench::hedac_fields(&g, runs))
            }
            BenchCommand::Scaling {
                sizes,
                agents,
                obstacle_prob,
                runs,
                plot,
            } => {
                let sizes: Vec<usize> = sizes.iter().map(|&s| usize::from(s)).collect();
                mazeswarm_sim::bench::scaling(&sizes, agents.into(), obstacle_prob, runs).and_then(
                    |(md, pts)| {
                        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
                        for (m, cells, s) in pts {
                            match lines.iter_mut().find(|l| l.0 == m) {
                                Some(l) => l.1.push((cells, s * 1e6)),
                                None => lines.push((m, vec![(cells, s * 1e6)])),
                            }
                        }
                        if let Some(dir) = plot.parent() {
                            std::fs::create_dir_all(dir)
                                .map_err(|e| format!("{}: {e}", dir.display()))?;
                        }
                        let title =
                            format!("Time per agent step, {agents} agents, p = {obstacle_prob}");
                        mazeswarm_sim::plot::loglog(
                            &plot,
                            &title,
                            "cells",
                            "µs per agent step",
                            &lines,
                        )?;
                        Ok(md)
                    },
                )
            }
        }
        .map(|md| print!("{md}"))
        .map_err(anyhow::Error::msg),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mazeswarm: {e}");
            ExitCode::from(2)
        }
    }
}

/// What to print for a command line clap rejects: one line naming the problem, as for every
/// other bad input; but when something is missing, what is missing and the usage (clap's
/// text after that first line says which arguments or subcommands are expected).
fn usage_error(e: &clap::Error) -> String {
    use clap::error::ErrorKind;
    let text = e.render().to_string();
    match e.kind() {
        // `mazeswarm` alone: the help, as it is.
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => text,
        ErrorKind::MissingRequiredArgument | ErrorKind::MissingSubcommand => {
            format!("mazeswarm: {}", text.trim_start_matches("error: "))
        }
        _ => {
            let first = text.lines().next().unwrap_or("invalid arguments");
            format!("mazeswarm: {}\n", first.trim_start_matches("error: "))
        }
    }
}

/// The known map as text, round by round: on stdout, or on stderr when stdout carries JSON;
/// on a terminal as an animation (screen cleared, a pause between rounds).
fn text_frames(to_stderr: bool) -> impl FnMut(u32, &str) + Send {
    let animate = if to_stderr {
        std::io::stderr().is_terminal()
    } else {
        std::io::stdout().is_terminal()
    };
    move |round: u32, pic: &str| {
        let mut out: Box<dyn Write> = if to_stderr {
            Box::new(std::io::stderr().lock())
        } else {
            Box::new(std::io::stdout().lock())
        };
        if animate {
            let _ = write!(out, "\x1b[2J\x1b[H");
        }
        let _ = writeln!(out, "{pic}");
        let _ = out.flush();
        if animate && round > 0 {
            std::thread::sleep(std::time::Duration::from_millis(60));
        }
    }
}

/// Rounds and coverage of a long run on stderr, when it is a terminal (nothing otherwise).
fn run_progress() -> anyhow::Result<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return Ok(indicatif::ProgressBar::hidden());
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{wide_bar}] {msg}")
            .map_err(|e| anyhow::anyhow!("{e}"))?,
    );
    Ok(bar)
}

fn cmd_run(a: RunArgs) -> anyhow::Result<()> {
    let o = &a.maze;
    let (maze, starts) = Maze::generate(o.size.into(), o.obstacle_prob, a.agents.into(), o.seed)?;
    let side = maze.rows.max(maze.cols);
    if usize::from(a.view_range) > side {
        anyhow::bail!(
            "--view-range {} is larger than the maze's side {side}",
            a.view_range
        );
    }
    let spec = MethodSpec {
        kind: a.method,
        params: a.params.params(),
        field: a.params.hedac_field,
        view_range: a.view_range,
        round_limit: None,
        faults: mazeswarm_sim::sim::Faults {
            fail: a.faults.fail,
            loss: a.faults.loss_prob,
        },
    };
    if let Some((agent, _)) = a.faults.fail {
        if agent >= usize::from(a.agents) {
            anyhow::bail!(
                "--fail names agent {agent}, but there are {} agents (0..{})",
                a.agents,
                a.agents
            );
        }
    }

    if a.gif.gif.is_some() {
        mazeswarm_sim::gif::image_size(maze.rows, maze.cols, a.gif.gif_cell)
            .map_err(anyhow::Error::msg)?;
    }
    let mut gif = a.gif.writer()?;
    let mut text = a.render.then(|| text_frames(a.json));
    // The text frames already show the run: no progress bar over them.
    let bar = if a.render {
        indicatif::ProgressBar::hidden()
    } else {
        run_progress()?
    };
    let mut hook = |v: &RoundView<'_>| {
        if let Some(show) = text.as_mut() {
            show(v.round, &v.picture());
        }
        if let Some(g) = gif.as_mut() {
            g.frame(v);
        }
        if !bar.is_hidden() {
            bar.set_position((v.coverage * 1000.0) as u64);
            bar.set_message(format!(
                "round {}, {:.1}% known",
                v.round,
                v.coverage * 100.0
            ));
        }
    };
    let record = Record {
        trace: false,
        on_round: Some(&mut hook),
    };
    let r = simulate(&maze, &starts, &spec, record);
    bar.finish_and_clear();
    let r = r?
        .priced(&a.energy.energy.model())
        .bounded(mazeswarm_sim::bound::of(&maze, &starts, spec.view_range));
    if let Some(g) = gif {
        g.finish().map_err(anyhow::Error::msg)?;
    }
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(());
    }
    println!(
        "method {}  maze {}x{} p={} seed={}  agents {}  view range {}",
        a.method, maze.rows, maze.cols, o.obstacle_prob, o.seed, a.agents, a.view_range
    );
    println!("stopped          {}", r.stopped);
    println!("rounds           {}", r.rounds);
    println!("cost             {}", r.cost);
    println!("coverage         {:.4}", r.coverage);
    println!("efficiency       {:.4}", r.efficiency);
    println!("map quality      {:.4}", r.map_quality);
    let act = &r.activity;
    println!(
        "energy           {:.1} J  ({} moves, {} + {} turns of 90/180 degrees, {} idle robot-rounds)",
        r.energy_j, act.moves, act.turns_90, act.turns_180, act.idle_rounds
    );
    if let (Some(lb), Some(clb)) = (r.rounds_lower_bound, r.cost_lower_bound) {
        let gap = r.gap.map_or("-".to_owned(), |g| format!("{g:.3}"));
        println!("lower bound      {lb} rounds, {clb} moves  (gap {gap})");
    }
    if r.unknown_left > 0 {
        println!(
            "unknown left     {} ({} unreachable)",
            r.unknown_left, r.unreachable_left
        );
    }
    if r.messages_delayed > 0 {
        println!("messages delayed {}", r.messages_delayed);
    }
    println!("planning time    {:.6} s", r.planning_s);
    println!(
        "exploration time {:.6} s  (planning / agents x rounds)",
        r.exploration_time_s
    );
    Ok(())
}

fn cmd_replay(a: &ReplayArgs) -> ExitCode {
    let files = &a.files;
    if a.gif.gif.is_some() && files.len() != 1 {
        eprintln!(
            "mazeswarm: --gif animates one scenario: give exactly one file, not {}",
            files.len()
        );
        return ExitCode::from(2);
    }
    let mut gif = match a.gif.writer() {
        Ok(g) => g,
        Err(e) => {
            eprintln!("mazeswarm: {e}");
            return ExitCode::from(2);
        }
    };
    let mut text = a.render.then(|| text_frames(true));
    let mut failed = false;
    let mut out = std::io::stdout().lock();
    for f in files {
        let mut hook = |v: &RoundView<'_>| {
            if let Some(show) = text.as_mut() {
                show(v.round, &v.picture());
            }
            if let Some(g) = gif.as_mut() {
                g.frame(v);
            }
        };
        let hook: Option<&mut RoundHook<'_>> = if a.render || a.gif.gif.is_some() {
            Some(&mut hook)
        } else {
            None
        };
        match replay_line_with(f, hook) {
            Ok(l) => {
                if writeln!(out, "{l}").is_err() {
                    return ExitCode::from(2);
                }
            }
            Err(e) => {
                let _ = out.flush();
                eprintln!("mazeswarm: {}: {e}", f.display());
                failed = true;
            }
        }
    }
    if let Some(g) = gif.take() {
        if failed {
            // Dropped: the temporary file goes, no GIF of a bad scenario.
            drop(g);
        } else if let Err(e) = g.finish() {
            eprintln!("mazeswarm: {e}");
            failed = true;
        }
    }
    if failed {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    }
}

fn cmd_maze(a: MazeArgs) -> anyhow::Result<()> {
    let o = &a.maze;
    let agents = a.agents.map_or(1, usize::from);
    let (maze, starts) = Maze::generate(o.size.into(), o.obstacle_prob, agents, o.seed)?;
    if a.agents.is_none() {
        for row in maze.to_rows() {
            println!("{row}");
        }
        return Ok(());
    }
    let name = format!(
        "{}-{}x{}-p{}-a{}-seed{}",
        a.method, maze.rows, maze.cols, o.obstacle_prob, agents, o.seed
    );
    let scenario = serde_json::json!({
        "name": name,
        "method": a.method.name(),
        "params": { "view_range": 2 },
        "maze": maze.to_rows(),
        "starts": starts.iter().map(|&(r, c)| [r, c]).collect::<Vec<_>>(),
    });
    println!("{}", serde_json::to_string(&scenario)?);
    Ok(())
}

fn build_pool(threads: Option<u16>) -> anyhow::Result<()> {
    let mut b = rayon::ThreadPoolBuilder::new().stack_size(16 << 20);
    if let Some(t) = threads {
        b = b.num_threads(t.into());
    }
    b.build_global()
        .map_err(|e| anyhow::anyhow!("cannot start the worker threads: {e}"))
}

fn cmd_sweep(a: SweepArgs) -> anyhow::Result<()> {
    use mazeswarm_sim::sweep::{SweepConfig, Variant};
    // Read the paper's table before hours of work, not after.
    let paper = a.paper.load()?;
    let mut variants = Vec::new();
    for &m in &a.methods {
        if variants.iter().any(|v: &Variant| v.method == m) {
            anyhow::bail!("--methods lists {m} twice");
        }
        match m {
            MethodKind::CuNew => variants.extend(a.lambdas.iter().map(|&l| Variant {
                method: m,
                lambda: Some(l),
            })),
            MethodKind::CuJgr => variants.push(Variant {
                method: m,
                lambda: Some(a.jgr_lambda),
            }),
            _ => variants.push(Variant {
                method: m,
                lambda: None,
            }),
        }
    }
    let protocol = match a.preset {
        None => SweepConfig {
            variants,
            sizes: a.sizes.iter().map(|&s| usize::from(s)).collect(),
            agents: a.agents.iter().map(|&s| usize::from(s)).collect(),
            obstacle_probs: a.obstacle_probs.clone(),
            runs: a.runs,
            ..SweepConfig::paper()
        },
        Some(preset) => {
            let defaults = SweepConfig::paper();
            let given = [
                ("--methods", variants != defaults.variants),
                ("--sizes", a.sizes != [15]),
                ("--agents", a.agents != [1, 2, 4, 6, 8, 10]),
                (
                    "--obstacle-probs",
                    a.obstacle_probs != defaults.obstacle_probs,
                ),
                ("--runs", a.runs != defaults.runs),
            ];
            if let Some((flag, _)) = given.iter().find(|g| g.1) {
                anyhow::bail!("--preset fixes the protocol: leave out {flag}");
            }
            match preset {
                Preset::Paper => defaults,
                Preset::LambdaStudy => SweepConfig::lambda_study(),
            }
        }
    };
    let cfg = SweepConfig {
        variants: protocol.variants,
        sizes: protocol.sizes,
        agents: protocol.agents,
        obstacle_probs: protocol.obstacle_probs,
        runs: protocol.runs,
        runs_by_size: protocol.runs_by_size,
        view_range: a.view_range,
        seed: a.seed,
        timing: a.timing == "on",
        shard: a.shard,
        faults: a
            .fail_rounds
            .iter()
            .map(|&r| mazeswarm_sim::sim::Faults {
                fail: Some((0, r)),
                loss: 0.0,
            })
            .chain(a.loss_probs.iter().map(|&q| mazeswarm_sim::sim::Faults {
                fail: None,
                loss: q,
            }))
            .collect(),
        energy: a.energy.energy,
    };
    let smallest = cfg
        .sizes
        .iter()
        .map(|&s| mazeswarm_core::maze::generated_side(s))
        .min()
        .unwrap_or(0);
    if usize::from(cfg.view_range) > smallest {
        anyhow::bail!(
            "--view-range {} is larger than the smallest maze side {smallest}",
            cfg.view_range
        );
    }
    build_pool(a.threads)?;
    let total = cfg.len() as u64;
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(total)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{wide_bar}] {pos}/{len} explorations, {per_sec}, ETA {eta}",
        )
        .map_err(|e| anyhow::anyhow!("{e}"))?,
    );
    let t = std::time::Instant::now();
    let rows = mazeswarm_sim::sweep::run(&cfg, &|| bar.inc(1)).map_err(anyhow::Error::msg)?;
    let wall = t.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let ctx = mazeswarm_sim::report::Context {
        command: Some(command_line()),
        wall_s: Some(wall),
        paper: Some(paper),
    };
    mazeswarm_sim::report::write_all(&a.out, &cfg, &rows, &ctx).map_err(anyhow::Error::msg)?;
    eprintln!(
        "mazeswarm: {} explorations in {wall:.1} s; wrote {}",
        rows.len(),
        a.out.join("report.md").display()
    );
    Ok(())
}

fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    format!("mazeswarm {}", args.join(" "))
}

fn cmd_merge(dirs: &[PathBuf], out: &std::path::Path, paper: &PaperArg) -> anyhow::Result<()> {
    let paper = paper.load()?;
    let (cfg, rows) = mazeswarm_sim::sweep::merge(dirs).map_err(anyhow::Error::msg)?;
    let ctx = mazeswarm_sim::report::Context {
        command: Some(command_line()),
        wall_s: None,
        paper: Some(paper),
    };
    mazeswarm_sim::report::write_all(out, &cfg, &rows, &ctx).map_err(anyhow::Error::msg)?;
    eprintln!(
        "mazeswarm: merged {} explorations into {}",
        rows.len(),
        out.display()
    );
    Ok(())
}

fn cmd_report(dir: &std::path::Path, paper: &PaperArg) -> anyhow::Result<()> {
    let paper = paper.load()?;
    let cfg = mazeswarm_sim::sweep::read_config(dir).map_err(anyhow::Error::msg)?;
    let rows =
        mazeswarm_sim::sweep::read_runs(&dir.join("runs.csv")).map_err(anyhow::Error::msg)?;
    let ctx = mazeswarm_sim::report::Context {
        command: None,
        wall_s: None,
        paper: Some(paper),
    };
    mazeswarm_sim::report::report(dir, &cfg, &rows, &ctx).map_err(anyhow::Error::msg)?;
    eprintln!("mazeswarm: rebuilt the report in {}", dir.display());
    Ok(())
}
