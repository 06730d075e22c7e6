//! Statistics of a sweep: per-group summaries of every [`Metric`] with 95% confidence
//! intervals, Copeland ranking (docs/model.md §8), the paper's table to compare with, and the
//! paired statistics of two methods on the same mazes: [`paired`] (confidence interval and
//! sign test) and [`paired_diff`] (mean difference, its standard error, z and the verdict
//! better / tie / worse at 95%). The report's sections read them
//! ([`report`](crate::report)).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use crate::metric::Metric;
use crate::sweep::{Group, RunRow, SweepConfig, Variant};

/// Count, mean, sample standard deviation, standard error and 95% interval.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Samples.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub std: f64,
    /// Standard error of the mean.
    pub sem: f64,
    /// Lower end of the 95% confidence interval of the mean.
    pub ci95_low: f64,
    /// Upper end.
    pub ci95_high: f64,
}

/// Student's t quantile for a 95% two-sided interval with `df` degrees of freedom: a table
/// up to 30, then the Cornish-Fisher expansion (error below 1e-4).
pub fn t95(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => TABLE[df - 1],
        _ => {
            let z: f64 = 1.959_964;
            let d = df as f64;
            z + (z.powi(3) + z) / (4.0 * d)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * d * d)
                + (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z)
                    / (384.0 * d.powi(3))
        }
    }
}

impl Summary {
    /// The summary of `xs`.
    pub fn of(xs: &[f64]) -> Summary {
        let n = xs.len();
        if n == 0 {
            return Summary::default();
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        let std = var.sqrt();
        let sem = std / (n as f64).sqrt();
        let h = if n > 1 { t95(n - 1) * sem } else { 0.0 };
        Summary {
            count: n,
            mean,
            std,
            sem,
            ci95_low: mean - h,
            ci95_high: mean + h,
        }
    }
}

/// One row of `summary.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// Method.
    pub method: String,
    /// Lambda.
    pub lambda: Option<f64>,
    /// Requested side.
    pub size: usize,
    /// Obstacle probability.
    pub obstacle_prob: f64,
    /// Agents.
    pub agents: usize,
    /// The metric (`explored` is the completion rate).
    pub metric: Metric,
    /// Samples.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
    /// Standard error.
    pub sem: f64,
    /// 95% interval, low.
    pub ci95_low: f64,
    /// 95% interval, high.
    pub ci95_high: f64,
}

fn matches(r: &RunRow, v: &Variant, g: &Group) -> bool {
    r.fault.is_none() && r.is_of(v, g)
}

/// Summaries of every metric for every variant and group, in the configuration's order.
pub fn summarise(cfg: &SweepConfig, rows: &[RunRow]) -> Vec<SummaryRow> {
    let mut out = Vec::new();
    for g in cfg.groups() {
        for v in &cfg.variants {
            let sel: Vec<&RunRow> = rows.iter().filter(|r| matches(r, v, &g)).collect();
            if sel.is_empty() {
                continue;
            }
            for metric in Metric::ALL {
                let xs: Vec<f64> = sel.iter().filter_map(|r| metric.value(r)).collect();
                if xs.is_empty() {
                    continue;
                }
                let s = Summary::of(&xs);
                out.push(SummaryRow {
                    method: v.method.name().to_owned(),
                    lambda: v.lambda,
                    size: g.size,
                    obstacle_prob: g.p,
                    agents: g.agents,
                    metric,
                    count: s.count,
                    mean: s.mean,
                    std: s.std,
                    sem: s.sem,
                    ci95_low: s.ci95_low,
                    ci95_high: s.ci95_high,
                });
            }
        }
    }
    out
}

/// The summary of `metric` for `v` in group `g`.
pub fn find<'a>(
    sum: &'a [SummaryRow],
    v: &Variant,
    g: &Group,
    metric: Metric,
) -> Option<&'a SummaryRow> {
    sum.iter().find(|s| {
        s.method == v.method.name()
            && s.lambda == v.lambda
            && s.size == g.size
            && s.obstacle_prob == g.p
            && s.agents == g.agents
            && s.metric == metric
    })
}

/// The mean of `metric` for `v` in group `g`, from summaries.
pub fn mean_of(sum: &[SummaryRow], v: &Variant, g: &Group, metric: Metric) -> Option<f64> {
    find(sum, v, g, metric).map(|s| s.mean)
}

/// Copeland points of `n` entries from a table of means: `means[e][k]` is entry `e`'s mean on
/// agent count `k` (NaN if missing). For each pair, the entry better on more agent counts gets
/// 1 point, 0.5 each on a draw; equal means go to the entry listed first.
pub fn copeland(means: &[Vec<f64>], larger_is_better: bool) -> Vec<f64> {
    let n = means.len();
    let mut points = vec![0.0; n];
    for a in 0..n {
        for b in a + 1..n {
            let (mut wa, mut wb) = (0, 0);
            for (x, y) in means[a].iter().zip(&means[b]) {
                if x.is_nan() || y.is_nan() {
                    continue;
                }
                let a_better = if larger_is_better { x >= y } else { x <= y };
                if a_better {
                    wa += 1;
                } else {
                    wb += 1;
                }
            }
            match wa.cmp(&wb) {
                std::cmp::Ordering::Greater => points[a] += 1.0,
                std::cmp::Ordering::Less => points[b] += 1.0,
                std::cmp::Ordering::Equal => {
                    points[a] += 0.5;
                    points[b] += 0.5;
                }
            }
        }
    }
    points
}

/// One row of `copeland.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CopelandRow {
    /// Metric.
    pub metric: Metric,
    /// Method.
    pub method: String,
    /// Lambda.
    pub lambda: Option<f64>,
    /// Requested side.
    pub size: usize,
    /// Obstacle probability, or `total`.
    pub obstacle_prob: String,
    /// Points.
    pub points: f64,
}

/// Copeland points of every variant per metric, size and obstacle probability, and totals.
pub fn copeland_table(cfg: &SweepConfig, sum: &[SummaryRow]) -> Vec<CopelandRow> {
    let mut out = Vec::new();
    for metric in Metric::RANKED {
        let larger = metric.larger_is_better();
        for &size in &cfg.sizes {
            let mut total = vec![0.0; cfg.variants.len()];
            let mut any = false;
            for &p in &cfg.obstacle_probs {
                let means: Vec<Vec<f64>> = cfg
                    .variants
                    .iter()
                    .map(|v| {
                        cfg.agents_for(size)
                            .iter()
                            .map(|&agents| {
                                mean_of(sum, v, &Group { size, p, agents }, metric)
                                    .unwrap_or(f64::NAN)
                            })
                            .collect()
                    })
                    .collect();
                if means.iter().all(|m| m.iter().all(|x| x.is_nan())) {
                    continue;
                }
                any = true;
                let pts = copeland(&means, larger);
                for (i, v) in cfg.variants.iter().enumerate() {
                    total[i] += pts[i];
                    out.push(CopelandRow {
                        metric,
                        method: v.method.name().to_owned(),
                        lambda: v.lambda,
                        size,
                        obstacle_prob: p.to_string(),
                        points: pts[i],
                    });
                }
            }
            if any {
                for (i, v) in cfg.variants.iter().enumerate() {
                    out.push(CopelandRow {
                        metric,
                        method: v.method.name().to_owned(),
                        lambda: v.lambda,
                        size,
                        obstacle_prob: "total".to_owned(),
                        points: total[i],
                    });
                }
            }
        }
    }
    out
}

/// A paired comparison of one variant with the baseline on one metric, over a set of runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Paired {
    /// Runs paired.
    pub n: usize,
    /// Mean of (variant - baseline).
    pub mean_diff: f64,
    /// 95% confidence interval of the mean difference.
    pub ci95: (f64, f64),
    /// Mean of (variant / baseline - 1), per run (baseline 0 runs left out).
    pub mean_rel: f64,
    /// Runs where the variant is lower (better), equal, higher.
    pub wins: usize,
    /// Ties.
    pub ties: usize,
    /// Losses.
    pub losses: usize,
    /// Two-sided sign-test p-value (normal approximation with continuity correction).
    pub sign_p: f64,
}

/// Two-sided p-value of a sign test with `w` wins and `l` losses (ties dropped).
pub fn sign_test(w: usize, l: usize) -> f64 {
    let n = (w + l) as f64;
    if n == 0.0 {
        return 1.0;
    }
    let z = ((w as f64 - n / 2.0).abs() - 0.5).max(0.0) / (n.sqrt() / 2.0);
    (2.0 * (1.0 - normal_cdf(z))).min(1.0)
}

/// The standard normal distribution function (Abramowitz and Stegun 7.1.26 for erf; error
/// below 1.5e-7).
pub fn normal_cdf(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t
            + 0.254_829_592)
            * t
            * (-x * x).exp();
    let erf = if x >= 0.0 { y } else { -y };
    0.5 * (1.0 + erf)
}

/// Pairs `(variant, baseline)` values.
pub fn paired(pairs: &[(f64, f64)]) -> Paired {
    let diffs: Vec<f64> = pairs.iter().map(|(v, b)| v - b).collect();
    let s = Summary::of(&diffs);
    let rel: Vec<f64> = pairs
        .iter()
        .filter(|(_, b)| *b > 0.0)
        .map(|(v, b)| v / b - 1.0)
        .collect();
    let half = if s.count > 1 {
        t95(s.count - 1) * s.sem
    } else {
        f64::NAN
    };
    let wins = diffs.iter().filter(|&&d| d < 0.0).count();
    let losses = diffs.iter().filter(|&&d| d > 0.0).count();
    Paired {
        n: s.count,
        mean_diff: s.mean,
        ci95: (s.mean - half, s.mean + half),
        mean_rel: Summary::of(&rel).mean,
        wins,
        ties: diffs.len() - wins - losses,
        losses,
        sign_p: sign_test(wins, losses),
    }
}

/// The verdict of a paired comparison at 95%, where lower is better (rounds, cost,
/// communication): the first of the pair is `Better` when its mean difference is below 0 by
/// more than the 95% critical value times its standard error, `Worse` when above, else `Tie`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Significantly lower.
    Better,
    /// No significant difference (or fewer than two pairs).
    Tie,
    /// Significantly higher.
    Worse,
}

impl Verdict {
    /// `better`, `tie` or `worse`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Better => "better",
            Verdict::Tie => "tie",
            Verdict::Worse => "worse",
        }
    }
}

/// The paired difference of `(a, b)` values, `a - b`, on the same mazes and starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairedDiff {
    /// Pairs.
    pub n: usize,
    /// Mean of `a - b`.
    pub mean: f64,
    /// Its standard error: the sample standard deviation of the differences (n - 1) over
    /// `sqrt(n)`.
    pub sem: f64,
    /// `mean / sem` (0 when every difference is 0, infinite when all are equal and not 0;
    /// NaN with fewer than two pairs).
    pub z: f64,
    /// Two-sided p-value of `z` under the normal approximation (NaN with fewer than two
    /// pairs).
    pub p: f64,
    /// `Better` / `Tie` / `Worse` at 95%: `|z|` against Student's 0.975 quantile for `n - 1`
    /// degrees of freedom (1.96 for large `n`, where the normal approximation holds).
    pub verdict: Verdict,
    /// Two-sided p-value of the Wilcoxon signed-rank test on the same differences
    /// ([`wilcoxon`]), which does not assume them normal: a check beside `z` for skewed
    /// metrics such as communication (NaN where it is undefined).
    pub wilcoxon_p: f64,
}

/// The Wilcoxon signed-rank test of differences `d` against a median of 0, two-sided, in
/// its normal approximation: zero differences are dropped (Wilcoxon's treatment), tied
/// absolute differences get their mean rank, and the variance is corrected for the ties:
/// with `n` non-zero differences, `W+` the rank sum of the positive ones,
/// `z = (W+ - n(n+1)/4) / sqrt(n(n+1)(2n+1)/24 - sum(t^3 - t)/48)` over the tie groups of
/// sizes `t`, no continuity correction (as `scipy.stats.wilcoxon(d, correction=False,
/// method="approx")`). Returns `(z, p)`; `(0, 1)` when every difference is 0, NaN when
/// there are none.
pub fn wilcoxon(d: &[f64]) -> (f64, f64) {
    let mut a: Vec<(f64, bool)> = d
        .iter()
        .filter(|x| **x != 0.0 && !x.is_nan())
        .map(|&x| (x.abs(), x > 0.0))
        .collect();
    if d.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = a.len();
    if n == 0 {
        return (0.0, 1.0);
    }
    a.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (mut w_plus, mut ties) = (0.0, 0.0);
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && a.get(j + 1).map(|x| x.0) == a.get(i).map(|x| x.0) {
            j += 1;
        }
        // Ranks i+1 ..= j+1 share their mean.
        let rank = (i + j + 2) as f64 / 2.0;
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        w_plus += rank * a.get(i..=j).map_or(0, |g| g.iter().filter(|x| x.1).count()) as f64;
        i = j + 1;
    }
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties / 48.0;
    if var <= 0.0 {
        return (0.0, 1.0);
    }
    let z = (w_plus - mean) / var.sqrt();
    (z, (2.0 * (1.0 - normal_cdf(z.abs()))).clamp(0.0, 1.0))
}

/// The paired difference of `pairs`, `a - b` for each `(a, b)`, with its verdict at 95%.
pub fn paired_diff(pairs: &[(f64, f64)]) -> PairedDiff {
    let diffs: Vec<f64> = pairs.iter().map(|(a, b)| a - b).collect();
    let s = Summary::of(&diffs);
    if s.count < 2 {
        return PairedDiff {
            n: s.count,
            mean: s.mean,
            sem: f64::NAN,
            z: f64::NAN,
            p: f64::NAN,
            verdict: Verdict::Tie,
            wilcoxon_p: f64::NAN,
        };
    }
    let z = if s.sem > 0.0 {
        s.mean / s.sem
    } else if s.mean == 0.0 {
        0.0
    } else {
        s.mean.signum() * f64::INFINITY
    };
    let p = (2.0 * (1.0 - normal_cdf(z.abs()))).clamp(0.0, 1.0);
    let crit = t95(s.count - 1);
    let verdict = if z < -crit {
        Verdict::Better
    } else if z > crit {
        Verdict::Worse
    } else {
        Verdict::Tie
    };
    PairedDiff {
        n: s.count,
        mean: s.mean,
        sem: s.sem,
        z,
        p,
        verdict,
        wilcoxon_p: wilcoxon(&diffs).1,
    }
}

/// One row of the paper's `paper-15x15.csv`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperRow {
    /// Method.
    pub method: String,
    /// Agents.
    pub agents: usize,
    /// Obstacle probability.
    pub obstacle_prob: f64,
    /// Runs.
    pub runs: usize,
    /// Mean rounds.
    pub rounds_mean: f64,
    /// Std of rounds.
    pub rounds_std: f64,
    /// Mean cost.
    pub cost_mean: f64,
    /// Std of cost.
    pub cost_std: f64,
    /// Mean efficiency.
    pub efficiency_mean: f64,
    /// Std of efficiency.
    pub efficiency_std: f64,
    /// Mean time of one round, seconds.
    pub round_time_mean_s: f64,
    /// Mean time of one agent step, seconds.
    pub agent_step_time_mean_s: f64,
    /// Mean exploration time, seconds.
    pub experiment_time_mean_s: f64,
}

/// The paper's table (`data/reference/paper-15x15.csv`), built into the program so that every
/// sweep and report can compare with it from any working directory.
pub const PAPER_15X15: &str = include_str!("../../data/reference/paper-15x15.csv");

/// Why a paper table could not be read.
#[derive(Debug)]
pub enum PaperError {
    /// The file could not be read.
    Read {
        /// Which.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The text is not a table in the form of `paper-15x15.csv`.
    NotATable {
        /// The file, if it was one.
        path: Option<PathBuf>,
        /// What the CSV reader said (`None`: the table has no rows).
        source: Option<csv::Error>,
    },
}

impl std::fmt::Display for PaperError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PaperError::Read { path, source } => write!(f, "{}: {source}", path.display()),
            PaperError::NotATable { path, source } => {
                if let Some(p) = path {
                    write!(f, "{}: ", p.display())?;
                }
                match source {
                    Some(e) => write!(f, "not a paper table: {e}"),
                    None => f.write_str("not a paper table: no rows"),
                }
            }
        }
    }
}

/// The message names the cause, so there is no separate source.
impl std::error::Error for PaperError {}

/// Parses a table in the form of `paper-15x15.csv`. An empty table is an error: a file that
/// compares with nothing is almost surely the wrong file.
pub fn parse_paper(text: &str) -> Result<Vec<PaperRow>, PaperError> {
    let rows: Vec<PaperRow> = csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .collect::<Result<_, _>>()
        .map_err(|e| PaperError::NotATable {
            path: None,
            source: Some(e),
        })?;
    if rows.is_empty() {
        return Err(PaperError::NotATable {
            path: None,
            source: None,
        });
    }
    Ok(rows)
}

/// The built-in paper table.
pub fn builtin_paper() -> Vec<PaperRow> {
    // Checked by a unit test: the embedded table parses.
    parse_paper(PAPER_15X15).unwrap_or_default()
}

/// Reads a paper table from a file; a missing or malformed file is an error naming it.
pub fn read_paper(path: &Path) -> Result<Vec<PaperRow>, PaperError> {
    let text = std::fs::read_to_string(path).map_err(|source| PaperError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_paper(&text).map_err(|e| match e {
        PaperError::NotATable { source, .. } => PaperError::NotATable {
            path: Some(path.to_path_buf()),
            source,
        },
        other => other,
    })
}

impl PaperRow {
    /// The paper's mean and standard deviation of a metric.
    pub fn metric(&self, m: Metric) -> Option<(f64, f64)> {
        match m {
            Metric::Rounds => Some((self.rounds_mean, self.rounds_std)),
            Metric::Cost => Some((self.cost_mean, self.cost_std)),
            Metric::Efficiency => Some((self.efficiency_mean, self.efficiency_std)),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mazeswarm_core::MethodKind;

    #[test]
    fn sign_test_and_pairs() {
        // 60 wins and 40 losses: z = (10 - 0.5) / 5 = 1.9, p about 0.0574.
        assert!((sign_test(60, 40) - 0.0574).abs() < 1e-3);
        assert_eq!(sign_test(0, 0), 1.0);
        assert!(sign_test(50, 50) > 0.9);
        let p = paired(&[(9.0, 10.0), (8.0, 10.0), (10.0, 10.0), (12.0, 10.0)]);
        assert_eq!((p.n, p.wins, p.ties, p.losses), (4, 2, 1, 1));
        assert!((p.mean_diff - (-0.25)).abs() < 1e-12);
        assert!((p.mean_rel - (-0.025)).abs() < 1e-12);
        assert!(p.ci95.0 < p.mean_diff && p.mean_diff < p.ci95.1);
    }

    #[test]
    fn paired_differences_on_hand_computed_values() {
        // Differences 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 (a = b + d): mean 5.5, sample variance
        // 82.5 / 9 = 9.1667, sd 3.02765, SE 0.957427, z 5.74456; t95(9) = 2.262: worse.
        let pairs: Vec<(f64, f64)> = (1..=10).map(|d| (100.0 + f64::from(d), 100.0)).collect();
        let d = paired_diff(&pairs);
        assert_eq!(d.n, 10);
        assert!((d.mean - 5.5).abs() < 1e-12);
        assert!((d.sem - 0.957_427).abs() < 1e-6, "{}", d.sem);
        assert!((d.z - 5.744_563).abs() < 1e-5, "{}", d.z);
        assert!(d.p < 1e-7, "{}", d.p);
        assert_eq!(d.verdict, Verdict::Worse);
        // The pairs the other way round: the same size, lower, better.
        let swapped: Vec<(f64, f64)> = pairs.iter().map(|&(a, b)| (b, a)).collect();
        let s = paired_diff(&swapped);
        assert!((s.mean + 5.5).abs() < 1e-12 && (s.z + d.z).abs() < 1e-12);
        assert_eq!(s.verdict, Verdict::Better);
        // Differences -1, 1, -1, 1, 2: mean 0.4, variance (1.96 * 2 + 0.36 * 2 + 2.56) / 4
        // = 1.8, SE sqrt(1.8 / 5) = 0.6, z 0.6667, p = 2 (1 - Phi(0.6667)) = 0.50499; tie.
        let d = paired_diff(&[(0.0, 1.0), (1.0, 0.0), (2.0, 3.0), (4.0, 3.0), (5.0, 3.0)]);
        assert!((d.mean - 0.4).abs() < 1e-12);
        assert!((d.sem - 0.6).abs() < 1e-12, "{}", d.sem);
        assert!((d.z - 2.0 / 3.0).abs() < 1e-12);
        assert!((d.p - 0.504_985).abs() < 1e-5, "{}", d.p);
        assert_eq!(d.verdict, Verdict::Tie);
        // All differences equal and not 0: infinitely significant; all 0: a tie.
        let d = paired_diff(&[(3.0, 1.0), (4.0, 2.0), (5.0, 3.0)]);
        assert_eq!((d.mean, d.sem, d.verdict), (2.0, 0.0, Verdict::Worse));
        assert!(d.z.is_infinite() && d.p == 0.0);
        let d = paired_diff(&[(1.0, 1.0), (2.0, 2.0)]);
        assert_eq!((d.z, d.verdict), (0.0, Verdict::Tie));
        // Fewer than two pairs: no verdict but a tie, and no z.
        let d = paired_diff(&[(5.0, 1.0)]);
        assert_eq!((d.n, d.verdict), (1, Verdict::Tie));
        assert!(d.z.is_nan() && d.sem.is_nan());
        assert_eq!(paired_diff(&[]).n, 0);
    }

    #[test]
    fn wilcoxon_signed_rank_on_hand_computed_values() {
        // 1..=10, no ties, no zeros: W+ = 55, mean 27.5, variance 10 * 11 * 21 / 24 = 96.25,
        // z = 27.5 / 9.8107 = 2.80306, p = 0.005062 (scipy's approx, no correction).
        let d: Vec<f64> = (1..=10).map(f64::from).collect();
        let (z, p) = wilcoxon(&d);
        assert!((z - 2.803_060).abs() < 1e-5, "{z}");
        assert!((p - 0.005_062).abs() < 1e-5, "{p}");
        // Zeros dropped and ties: 1, 2, 2, -3, 4, 0, 5, -1, 6, 7 -> 9 non-zero; |d| ranks
        // 1.5 1.5 (the two 1s), 3.5 3.5 (the 2s), 5 (the -3), 6, 7, 8, 9. W+ = 1.5 + 3.5 +
        // 3.5 + 6 + 7 + 8 + 9 = 38.5, mean 22.5; variance 9 * 10 * 19 / 24 - (6 + 6) / 48 =
        // 71.0; z = 16 / sqrt(71) = 1.898851, p = 0.057584.
        let (z, p) = wilcoxon(&[1.0, 2.0, 2.0, -3.0, 4.0, 0.0, 5.0, -1.0, 6.0, 7.0]);
        assert!((z - 1.898_851).abs() < 1e-5, "{z}");
        assert!((p - 0.057_584).abs() < 1e-5, "{p}");
        // Four tied 1s and a 2: W+ = 2.5 + 2.5 + 5 = 10, mean 7.5, variance 13.75 - 60 / 48
        // = 12.5, z = 2.5 / sqrt(12.5) = 1 / sqrt(2), p = 0.479500. Signs reversed: z negated, p the same.
        let (z, p) = wilcoxon(&[-1.0, 1.0, -1.0, 1.0, 2.0]);
        assert!(
            (z - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12 && (p - 0.479_500).abs() < 1e-5,
            "{z} {p}"
        );
        let (zr, pr) = wilcoxon(&[1.0, -1.0, 1.0, -1.0, -2.0]);
        assert!((zr + z).abs() < 1e-12 && (pr - p).abs() < 1e-12);
        // All zero: no evidence; none: undefined.
        assert_eq!(wilcoxon(&[0.0, 0.0]), (0.0, 1.0));
        assert!(wilcoxon(&[]).1.is_nan());
        // paired_diff carries it: a skewed sample whose t test sees a tie (one large
        // difference inflates the SE) but whose ranks are all on one side.
        let pairs: Vec<(f64, f64)> = (0..12)
            .map(|i| (if i == 0 { 100.0 } else { 1.0 }, 0.0))
            .collect();
        let d = paired_diff(&pairs);
        assert_eq!(d.verdict, Verdict::Tie, "z {}", d.z);
        assert!(d.wilcoxon_p < 0.001, "{}", d.wilcoxon_p);
    }

    #[test]
    fn the_normal_distribution_function() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.959_964) - 0.975).abs() < 1e-6);
        assert!((normal_cdf(-1.0) - 0.158_655).abs() < 1e-6);
    }

    #[test]
    fn summary_and_interval() {
        let s = Summary::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.mean, 2.5);
        assert!((s.std - 1.290_994).abs() < 1e-6);
        assert!((t95(3) - 3.182).abs() < 0.01, "{}", t95(3));
        assert!((t95(30) - 2.042).abs() < 0.002);
        assert!((t95(31) - 2.040).abs() < 0.001, "{}", t95(31));
        assert!((t95(999) - 1.962).abs() < 0.001);
        assert!((s.ci95_high - s.mean - 3.182 * s.sem).abs() < 0.02);
    }

    #[test]
    fn copeland_pairs_and_ties() {
        // Three entries, two agent counts, smaller is better.
        let means = vec![vec![1.0, 5.0], vec![2.0, 4.0], vec![3.0, 3.0]];
        // 0 vs 1: one each -> 0.5 each; 0 vs 2: one each -> 0.5; 1 vs 2: 1 wins first, 2 second.
        assert_eq!(copeland(&means, false), vec![1.0, 1.0, 1.0]);
        // Equal means go to the entry listed first.
        assert_eq!(copeland(&[vec![1.0], vec![1.0]], false), vec![1.0, 0.0]);
        assert_eq!(copeland(&[vec![1.0], vec![2.0]], true), vec![0.0, 1.0]);
    }

    /// docs/model.md §8: on the paper's averages cu_new ranks first on rounds, cost and
    /// efficiency (12 of 12) and on exploration time (11.5, nf 10.5).
    #[test]
    fn the_papers_own_ranking() {
        let paper = builtin_paper();
        assert_eq!(paper.len(), 84, "7 methods x 6 agent counts x 2 densities");
        let cfg = SweepConfig::paper();
        let mut sum = Vec::new();
        for r in &paper {
            let kind: MethodKind = r.method.parse().unwrap();
            for (metric, mean) in [
                (Metric::Rounds, r.rounds_mean),
                (Metric::Cost, r.cost_mean),
                (Metric::Efficiency, r.efficiency_mean),
                (Metric::ExplorationTimeS, r.experiment_time_mean_s),
            ] {
                sum.push(SummaryRow {
                    method: r.method.clone(),
                    lambda: kind.default_lambda(),
                    size: 15,
                    obstacle_prob: r.obstacle_prob,
                    agents: r.agents,
                    metric,
                    count: r.runs,
                    mean,
                    std: 0.0,
                    sem: 0.0,
                    ci95_low: mean,
                    ci95_high: mean,
                });
            }
        }
        let table = copeland_table(&cfg, &sum);
        let total = |metric: Metric, method: &str| {
            table
                .iter()
                .find(|r| r.metric == metric && r.method == method && r.obstacle_prob == "total")
                .unwrap()
                .points
        };
        for m in [Metric::Rounds, Metric::Cost, Metric::Efficiency] {
            assert_eq!(total(m, "cu_new"), 12.0, "{m}");
        }
        assert_eq!(total(Metric::ExplorationTimeS, "cu_new"), 11.5);
        assert_eq!(total(Metric::ExplorationTimeS, "nf"), 10.5);
    }
}
