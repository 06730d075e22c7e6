//! `mazeswarm run`: one generated maze explored, on the team planner or the radio planner,
//! its metrics as text or one JSON line, the known map shown round by round (`--render`) or
//! as a GIF (`--gif`). The flags are made into the library's [`RunSettings`] and run through
//! it, as the Python package runs them.

use std::io::Write;
use std::process::ExitCode;

use mazeswarm_sim::run::{Outcome, RunSettings};
use mazeswarm_sim::sim::{Planner, Record, RoundView, RunResult};

use crate::cli::{Model, RunArgs};
use crate::output;

impl RunArgs {
    /// The run's settings, as the flags give them.
    pub(crate) fn settings(&self) -> RunSettings {
        let (o, p, c) = (&self.maze, &self.params, &self.comm);
        let mut s = RunSettings::default();
        s.model = self.model.into();
        s.method = self.method;
        s.size = o.size.into();
        s.obstacle_prob = o.obstacle_prob;
        s.seed = o.seed;
        s.agents = self.agents.into();
        s.view_range = self.view_range;
        s.lambda = p.lambda;
        s.hedac_alpha = p.hedac_alpha;
        s.hedac_iterations = p.hedac_iterations;
        s.hedac_field = p.hedac_field;
        s.method_seed = p.method_seed;
        s.fail = self.faults.fail.clone();
        s.loss_prob = self.faults.loss_prob;
        s.decentralized = c.decentralized;
        s.comm_range = c.comm_range;
        s.comm_model = c.comm_model;
        s.mtu = c.mtu;
        s.claim_expiry = c.claim_expiry;
        s.zones = c.zones;
        s.presume = c.presume;
        s.relay = c.relay;
        s.energy = self.energy.energy;
        s
    }
}

/// `mazeswarm run`.
pub(crate) fn run(a: RunArgs) -> anyhow::Result<ExitCode> {
    let settings = a.settings();
    // Every setting checked before anything is written or run.
    let setup = settings.check()?;
    if a.model == Model::P2 {
        let shown = [
            (a.render, "--render"),
            (a.gif.gif.is_some(), "--gif"),
            (a.view_of.is_some(), "--view-of"),
        ];
        if let Some((_, flag)) = shown.iter().find(|(set, _)| *set) {
            anyhow::bail!("{flag} does not work with --model p2 (it records no trace)");
        }
        let out = settings.run_checked(&setup, Record::default())?;
        if a.json {
            outln!("{}", serde_json::to_string(&out.result)?)?;
        } else {
            print_text(
                &mut std::io::stdout().lock(),
                &settings,
                &out,
                &Planner::P2,
                "",
            )?;
        }
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(k) = a.view_of {
        if !settings.is_radio() {
            anyhow::bail!(
                "--view-of shows one robot's own map, which only a radio run has (add --comm-range R)"
            );
        }
        if k >= settings.agents {
            anyhow::bail!(
                "--view-of names robot {k}, but there are {} robots (0..{})",
                settings.agents,
                settings.agents
            );
        }
        if !a.render && a.gif.gif.is_none() {
            anyhow::bail!("--view-of chooses what --render or --gif shows: give one of them");
        }
    }
    if a.gif.gif.is_some() {
        mazeswarm_sim::gif::image_size(setup.maze.rows, setup.maze.cols, a.gif.gif_cell)?;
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
        on_round: Some(&mut hook),
        view_of: a.view_of,
        ..Record::default()
    };
    let out = settings.run_checked(&setup, record);
    bar.finish_and_clear();
    let out = out?;
    if let Some(g) = gif {
        g.finish()?;
    }
    if a.json {
        outln!("{}", serde_json::to_string(&out.result)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    let planner = setup.spec.planner;
    print_text(&mut std::io::stdout().lock(), &settings, &out, &planner, "")?;
    Ok(ExitCode::SUCCESS)
}

/// A run's result as text: the same fields for every run, then on a radio run its radio's;
/// `where_` says where the robots ran (empty for this process).
pub(crate) fn print_text(
    w: &mut impl Write,
    s: &RunSettings,
    out: &Outcome,
    planner: &Planner,
    where_: &str,
) -> std::io::Result<()> {
    let r: &RunResult = &out.result;
    let p = s.params();
    let planner_name = match planner {
        Planner::Team => "team planner".to_owned(),
        Planner::Radio(c) => format!(
            "radio planner, range {} ({}){where_}",
            c.range.map_or("inf".to_owned(), |r| r.to_string()),
            c.model.name()
        ),
        Planner::P2 => format!(
            "p2 model (the follow-up paper's), broadcast range {}",
            r.p2.map_or(0, |p| p.broadcast_range)
        ),
    };
    writeln!(
        w,
        "method {}  maze {}x{} p={} seed={}  agents {}  view range {}  {planner_name}",
        s.method, out.rows, out.cols, s.obstacle_prob, s.seed, s.agents, s.view_range
    )?;
    if let Some(l) = p.lambda.or(s.method.default_lambda()) {
        writeln!(w, "lambda           {l}")?;
    }
    writeln!(w, "stopped          {}", r.stopped)?;
    match r.comm {
        Some(_) => writeln!(
            w,
            "rounds           {}  (until the union of the robots' maps is complete)",
            r.rounds
        )?,
        None => writeln!(w, "rounds           {}", r.rounds)?,
    }
    writeln!(w, "cost             {}  (moves up to then)", r.cost)?;
    writeln!(w, "coverage         {:.4}", r.coverage)?;
    writeln!(
        w,
        "efficiency       {:.4}  (published: {:.4})",
        r.efficiency, r.published_efficiency
    )?;
    writeln!(
        w,
        "map quality      {:.4}  (published: {:.4})",
        r.map_quality, r.published_map_quality
    )?;
    if let Some(act) = r.measured_activity() {
        writeln!(
            w,
            "energy           {:.1} J  ({} moves, {} + {} turns of 90/180 degrees, {} idle robot-rounds, {} + {} radio bytes sent/received)",
            r.energy_j,
            act.moves,
            act.turns_90,
            act.turns_180,
            act.idle_rounds,
            act.radio_tx_bytes,
            act.radio_rx_bytes
        )?;
    }
    match (r.rounds_lower_bound, r.cost_lower_bound) {
        (Some(lb), Some(clb)) => {
            let gap = r.gap.map_or("-".to_owned(), |g| format!("{g:.3}"));
            writeln!(w, "lower bound      {lb} rounds, {clb} moves  (gap {gap})")?;
        }
        _ => writeln!(
            w,
            "lower bound      -  (the maze cannot be explored completely)"
        )?,
    }
    writeln!(
        w,
        "unknown left     {} ({} unreachable)",
        r.unknown_left, r.unreachable_left
    )?;
    if !s.fail.is_empty() || s.loss_prob > 0.0 {
        let fails: Vec<String> = s.fail.iter().map(|(k, r)| format!("{k}@{r}")).collect();
        writeln!(
            w,
            "faults           fail {}  loss {}",
            if fails.is_empty() {
                "-".to_owned()
            } else {
                fails.join(",")
            },
            s.loss_prob
        )?;
    }
    if let Some(p) = &r.p2 {
        writeln!(
            w,
            "comm_cost        {} cells  ({} ordered pairs x 2 x rows x cols, as the paper counts)",
            p.comm_cost, p.comm_pairs
        )?;
        writeln!(
            w,
            "comm_bytes_2bit  {} bytes  (the same exchanges at 2 bits a cell)",
            p.comm_bytes_2bit
        )?;
    } else {
        writeln!(w, "messages delayed {}", r.messages_delayed)?;
        writeln!(w, "cycles broken    {}", r.cycles_broken)?;
        writeln!(w, "trace checksum   {}", r.trace_checksum)?;
    }
    writeln!(w, "planning time    {:.6} s", r.planning_s)?;
    writeln!(
        w,
        "exploration time {:.6} s  (planning / agents x rounds)",
        r.exploration_time_s
    )?;
    if let Some(c) = &r.comm {
        if !c.presume.is_off() {
            writeln!(
                w,
                "presume          {}  (an experiment: robots told every cell some robot knows)",
                c.presume.name()
            )?;
        }
        writeln!(
            w,
            "zones            {}  claim expiry {} rounds  MTU {} bytes",
            if c.zones { "on" } else { "off" },
            c.claim_expiry,
            c.mtu
        )?;
        match c.rounds_all_know {
            Some(n) => writeln!(w, "rounds_all_know  {n}  (every robot's own map complete)")?,
            None => writeln!(w, "rounds_all_know  -  (some robot's map never completed)")?,
        }
        writeln!(
            w,
            "simulated        {} rounds, {} moves in all (robots go on after the union is complete)",
            c.rounds_simulated, c.cost_all
        )?;
        writeln!(
            w,
            "radio            {} frames ({} bytes) sent, {} cells carried; {} frames received",
            c.comm_frames, c.comm_bytes, c.comm_cells, c.frames_received
        )?;
        writeln!(
            w,
            "                 {} bytes heard (summed over receivers), {} bytes sent for nobody",
            c.comm_bytes_heard, c.comm_bytes_wasted
        )?;
        writeln!(
            w,
            "                 {} frames lost, {} rejected; {} digests, {} cells caught up",
            c.frames_dropped, c.frames_rejected, c.digests, c.cells_caught_up
        )?;
        writeln!(
            w,
            "                 {} claim lapses, {} bumps",
            c.lapses, c.bumps
        )?;
        writeln!(
            w,
            "relay            {}: {} relays, {} cells and {} states forwarded",
            c.relay.name(),
            c.relays,
            c.cells_relayed,
            c.states_relayed
        )?;
        writeln!(w, "robot stops      {}", c.robot_stops.join(" "))?;
    }
    Ok(())
}
