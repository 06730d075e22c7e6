//! `mazeswarm run`: one generated maze explored, its metrics as text or one JSON line, the
//! known map shown round by round (`--render`) or as a GIF (`--gif`).

use std::process::ExitCode;

use mazeswarm_core::methods::Params;
use mazeswarm_sim::sim::{Faults, Maze, MethodSpec, Record, RoundView, simulate};

use crate::cli::{ParamArgs, RunArgs};
use crate::output;

impl ParamArgs {
    pub(crate) fn params(&self) -> Params {
        Params {
            lambda: self.lambda,
            hedac_alpha: self.hedac_alpha,
            hedac_iterations: self.hedac_iterations,
            seed: self.method_seed,
        }
    }
}

/// A generated maze, its starts (row, column) and the method to run.
pub(crate) type Setup = (Maze, Vec<(usize, usize)>, MethodSpec);

/// The maze, the starts and the method of `run`'s arguments, checked.
pub(crate) fn setup(a: &RunArgs) -> anyhow::Result<Setup> {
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
        faults: Faults {
            fail: a.faults.fail,
            loss: a.faults.loss_prob,
            range: None,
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
    Ok((maze, starts, spec))
}

/// `mazeswarm run`.
pub(crate) fn run(a: RunArgs) -> anyhow::Result<ExitCode> {
    let (maze, starts, spec) = setup(&a)?;
    let o = &a.maze;
    if let Some(comm) = a.comm.comm(a.faults.loss_prob) {
        return run_decentralized(&a, &maze, &starts, &spec, comm);
    }
    if a.gif.gif.is_some() {
        mazeswarm_sim::gif::image_size(maze.rows, maze.cols, a.gif.gif_cell)?;
    }
    let mut gif = a.gif.writer()?;
    let mut text = a.render.then(|| output::text_frames(a.json));
    // The text frames already show the run: no progress bar over them.
    let bar = if a.render {
        indicatif::ProgressBar::hidden()
    } else {
        output::run_progress()?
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
        g.finish()?;
    }
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(ExitCode::SUCCESS);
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
    Ok(ExitCode::SUCCESS)
}

/// `run --decentralized` / `--comm-range`: one planner per robot.
fn run_decentralized(
    a: &RunArgs,
    maze: &Maze,
    starts: &[(usize, usize)],
    spec: &MethodSpec,
    comm: mazeswarm_sim::decentral::Comm,
) -> anyhow::Result<ExitCode> {
    if a.render || a.gif.gif.is_some() {
        anyhow::bail!("--render and --gif do not work with a decentralized run yet");
    }
    let mut r = mazeswarm_sim::decentral::simulate_decentralized(
        maze,
        starts,
        spec,
        Record::default(),
        comm,
    )?;
    r.run = r
        .run
        .priced(&a.energy.energy.model())
        .bounded(mazeswarm_sim::bound::of(maze, starts, spec.view_range));
    if a.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(ExitCode::SUCCESS);
    }
    let (run, c) = (&r.run, &r.comm);
    let range = c.comm_range.map_or("inf".to_owned(), |r| r.to_string());
    println!(
        "method {}  maze {}x{}  agents {}  decentralized, radio range {range} ({})",
        a.method,
        maze.rows,
        maze.cols,
        starts.len(),
        c.comm_model.name()
    );
    if !c.presume.is_off() {
        println!(
            "presume          {}  (an experiment: robots told every cell some robot knows)",
            c.presume.name()
        );
    }
    println!("stopped          {}", run.stopped);
    println!(
        "rounds           {}  (the union of the robots' maps complete)",
        run.rounds
    );
    match c.rounds_all_know {
        Some(n) => println!("rounds_all_know  {n}  (every robot's own map complete)"),
        None => println!("rounds_all_know  -  (some robot's map never completed)"),
    }
    println!("cost             {}", run.cost);
    println!("coverage         {:.4}", run.coverage);
    println!(
        "radio            {} frames ({} bytes, MTU {}) sent, {} cells carried",
        c.comm_frames, c.comm_bytes, c.mtu, c.comm_cells
    );
    println!(
        "                 {} frames lost, {} rejected; {} digests, {} cells caught up",
        c.frames_dropped, c.frames_rejected, c.digests, c.cells_caught_up
    );
    Ok(ExitCode::SUCCESS)
}
