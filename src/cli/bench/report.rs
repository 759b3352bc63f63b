//! The benchmark's report: per-domain tables (mean, median, sd, rank by median, Formula-1
//! points), the overall standing, the Friedman test over the domains (and over the paired
//! domain × seed instances) with critical-difference diagrams, and every run as CSV and JSON.

use std::fmt::Write as _;
use std::path::Path;

use hh_core::bench::{Bench, Direction};
use hh_experiment::report::cd_plot::CdDiagram;
use hh_experiment::report::ranking::{Friedman, formula_one_points, friedman, ranks};
use hh_experiment::report::{write_csv, write_json, write_text};
use serde::Serialize;

use super::StoredRun;
use crate::cli::CliError;

/// How the benchmark ran.
pub struct Meta {
    pub batch_seed: u64,
    pub threads: usize,
    pub wall_seconds: f64,
    pub resumed: usize,
}

/// One configuration in one domain.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub config: String,
    pub runs: usize,
    pub mean: f64,
    pub median: f64,
    pub sd: f64,
    /// Rank by median within the domain (1 = best; ties share).
    pub rank: f64,
    /// Formula-1 points in the domain.
    pub points: f64,
    pub mean_wall_seconds: f64,
}

/// One domain's table.
#[derive(Clone, Debug, Serialize)]
pub struct DomainTable {
    pub domain: String,
    pub size: String,
    pub direction: Direction,
    pub rows: Vec<Row>,
}

/// A configuration's standing over all domains.
#[derive(Clone, Debug, Serialize)]
pub struct Standing {
    pub place: usize,
    pub config: String,
    pub points: f64,
    pub mean_rank: f64,
}

/// `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub seeds: Vec<u64>,
    pub batch_seed: u64,
    pub configs: Vec<hh_core::bench::NamedConfig>,
    pub domains: Vec<DomainTable>,
    /// Best first: by total points, then by mean rank.
    pub overall: Vec<Standing>,
    pub winner: String,
    /// Where `default` (`AgentConfig::default()`) placed, if it ran.
    pub default_place: Option<usize>,
    /// The Friedman test with the domains as blocks (each configuration's median).
    pub friedman_domains: Option<Friedman>,
    /// The Friedman test with every (domain, seed) as a block (paired runs).
    pub friedman_instances: Option<Friedman>,
    pub threads: usize,
    pub wall_seconds: f64,
}

/// One row of `runs.csv`.
#[derive(Serialize)]
struct CsvRow<'a> {
    domain: &'a str,
    config: &'a str,
    seed: u64,
    score: f64,
    iterations: u64,
    wall_seconds: f64,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => (s[n / 2 - 1] + s[n / 2]) / 2.0,
    }
}

/// The sample standard deviation (n − 1); 0 for one value.
fn sd(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// Computes the summary of `runs` (in `bench.keys()` order).
pub fn summarise(bench: &Bench<'_>, sizes: &[String], runs: &[StoredRun], meta: &Meta) -> Summary {
    let (nd, nc, ns) = (bench.domains.len(), bench.configs.len(), bench.seeds.len());
    let at = |d: usize, c: usize, s: usize| &runs[(d * nc + c) * ns + s];
    let mut domains = Vec::with_capacity(nd);
    let mut median_blocks = Vec::with_capacity(nd);
    let mut instance_blocks = Vec::with_capacity(nd * ns);
    for (d, domain) in bench.domains.iter().enumerate() {
        let direction = domain.direction();
        let scores: Vec<Vec<f64>> = (0..nc)
            .map(|c| (0..ns).map(|s| at(d, c, s).run.outcome.score).collect())
            .collect();
        let medians: Vec<f64> = scores.iter().map(|v| median(v)).collect();
        let better: Vec<f64> = medians
            .iter()
            .map(|&m| direction.higher_is_better(m))
            .collect();
        let (rank, points) = (ranks(&better), formula_one_points(&better));
        let rows = (0..nc)
            .map(|c| Row {
                config: bench.configs[c].name.clone(),
                runs: ns,
                mean: mean(&scores[c]),
                median: medians[c],
                sd: sd(&scores[c]),
                rank: rank[c],
                points: points[c],
                mean_wall_seconds: mean(
                    &(0..ns)
                        .map(|s| at(d, c, s).wall_seconds)
                        .collect::<Vec<_>>(),
                ),
            })
            .collect();
        instance_blocks.extend((0..ns).map(|s| {
            scores
                .iter()
                .map(|per_seed| direction.higher_is_better(per_seed[s]))
                .collect::<Vec<f64>>()
        }));
        median_blocks.push(better);
        domains.push(DomainTable {
            domain: domain.name().to_owned(),
            size: sizes[d].clone(),
            direction,
            rows,
        });
    }
    let friedman_domains = friedman(&median_blocks).ok();
    let friedman_instances = friedman(&instance_blocks).ok();
    let mut overall: Vec<Standing> = (0..nc)
        .map(|c| Standing {
            place: 0,
            config: bench.configs[c].name.clone(),
            points: domains.iter().map(|t| t.rows[c].points).sum(),
            mean_rank: mean(&domains.iter().map(|t| t.rows[c].rank).collect::<Vec<_>>()),
        })
        .collect();
    overall.sort_by(|a, b| {
        b.points
            .total_cmp(&a.points)
            .then(a.mean_rank.total_cmp(&b.mean_rank))
    });
    for (i, s) in overall.iter_mut().enumerate() {
        s.place = i + 1;
    }
    Summary {
        seeds: bench.seeds.clone(),
        batch_seed: meta.batch_seed,
        configs: bench.configs.clone(),
        winner: overall[0].config.clone(),
        default_place: overall
            .iter()
            .find(|s| s.config == "default")
            .map(|s| s.place),
        domains,
        overall,
        friedman_domains,
        friedman_instances,
        threads: meta.threads,
        wall_seconds: meta.wall_seconds,
    }
}

/// A number as the tables show it: 4 significant digits, no more than 3 decimals.
fn num(x: f64) -> String {
    let decimals = if x.abs() >= 1000.0 {
        1
    } else if x.abs() >= 10.0 {
        2
    } else {
        3
    };
    format!("{x:.decimals$}")
}

/// Points, which are halves and quarters when tied: at most two decimals, no trailing zeros.
fn points(x: f64) -> String {
    let text = format!("{x:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

fn p_value(p: f64) -> String {
    if p < 1e-4 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

fn friedman_paragraph(out: &mut String, what: &str, f: &Friedman, names: &[String]) {
    let _ = writeln!(
        out,
        "Friedman test over {} {what}: χ²_F = {:.3} ({} degrees of freedom), p = {}; Iman–Davenport F_F = {:.3}, p = {}. {}",
        f.blocks,
        f.chi_square,
        f.treatments - 1,
        p_value(f.p_chi_square),
        f.iman_davenport_f,
        p_value(f.p_f),
        match f.critical_difference {
            Some(cd) => format!(
                "Nemenyi's critical difference at α = 0.05: {cd:.2} (mean ranks further apart differ significantly)."
            ),
            None => "No Nemenyi table value for this many configurations.".into(),
        }
    );
    let mut order: Vec<usize> = (0..names.len()).collect();
    order.sort_by(|&a, &b| f.mean_ranks[a].total_cmp(&f.mean_ranks[b]));
    let ranked: Vec<String> = order
        .iter()
        .map(|&i| format!("{} {:.2}", names[i], f.mean_ranks[i]))
        .collect();
    let _ = writeln!(out, "Mean ranks: {}.\n", ranked.join(", "));
}

/// A markdown table: `header`, then `rows`; the first column left-aligned, the others right.
fn table(out: &mut String, header: &[&str], rows: impl Iterator<Item = Vec<String>>) {
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let align: Vec<&str> = (0..header.len())
        .map(|i| if i == 0 { "---" } else { "---:" })
        .collect();
    let _ = writeln!(out, "|{}|", align.join("|"));
    for row in rows {
        let _ = writeln!(out, "| {} |", row.join(" | "));
    }
}

/// The markdown of REPORT.md.
pub fn markdown(s: &Summary, meta: &Meta) -> String {
    let mut out = String::from("# Selection strategies across domains\n\n");
    let _ = writeln!(
        out,
        "`swarm-hh bench`: {} configurations × {} domains × {} seeds (batch seed {}), {} runs in {:.1} s on {} threads ({} read back from an earlier run).\n",
        s.configs.len(),
        s.domains.len(),
        s.seeds.len(),
        s.batch_seed,
        s.configs.len() * s.domains.len() * s.seeds.len(),
        s.wall_seconds,
        s.threads,
        meta.resumed
    );
    let default_sentence = match s.default_place {
        Some(p) => format!(
            " `AgentConfig::default()` (`default`) places {p} of {}.",
            s.overall.len()
        ),
        None => " `AgentConfig::default()` (`default`) was not among the configurations.".into(),
    };
    let _ = writeln!(
        out,
        "**{} wins overall** with {} Formula-1 points (mean rank {:.2}).{default_sentence}\n",
        s.winner,
        points(s.overall[0].points),
        s.overall[0].mean_rank
    );
    out.push_str("## Overall\n\n");
    table(
        &mut out,
        &["place", "configuration", "points", "mean rank"],
        s.overall.iter().map(|st| {
            vec![
                st.place.to_string(),
                st.config.clone(),
                points(st.points),
                format!("{:.2}", st.mean_rank),
            ]
        }),
    );
    out.push_str(
        "\nPoints: CHeSC's Formula-1 scheme, 10, 8, 6, 5, 4, 3, 2, 1 for places 1–8 of each \
         domain by median score (ties share the points of the places they hold), summed over \
         the domains; places break ties by mean rank.\n\n",
    );
    out.push_str("## Statistics\n\n");
    let names: Vec<String> = s.configs.iter().map(|c| c.name.clone()).collect();
    match &s.friedman_domains {
        Some(f) => friedman_paragraph(&mut out, "domains (each configuration's median)", f, &names),
        None => {
            out.push_str("The Friedman test needs at least two domains and two configurations.\n\n")
        }
    }
    if s.friedman_domains.is_some() {
        out.push_str("![Critical-difference diagram over the domains](cd.png)\n\n");
    }
    if let Some(f) = &s.friedman_instances {
        friedman_paragraph(
            &mut out,
            "paired instances (every domain × seed: the configurations ran the same seeds)",
            f,
            &names,
        );
        out.push_str(
            "![Critical-difference diagram over the paired instances](cd-instances.png)\n\n",
        );
    }
    for t in &s.domains {
        let _ = writeln!(
            out,
            "## {}\n\n{}; score {} is better.\n",
            t.domain,
            t.size,
            t.direction.better()
        );
        let mut rows = t.rows.clone();
        rows.sort_by(|a, b| a.rank.total_cmp(&b.rank));
        table(
            &mut out,
            &[
                "configuration",
                "mean",
                "median",
                "sd",
                "rank",
                "points",
                "s per run",
            ],
            rows.iter().map(|r| {
                vec![
                    r.config.clone(),
                    num(r.mean),
                    num(r.median),
                    num(r.sd),
                    r.rank.to_string(),
                    points(r.points),
                    format!("{:.2}", r.mean_wall_seconds),
                ]
            }),
        );
        out.push('\n');
    }
    out.push_str(
        "## Configurations\n\n| name | configuration (TOML of `AgentConfig`) |\n|---|---|\n",
    );
    for c in &s.configs {
        let toml = toml::to_string(&c.config)
            .unwrap_or_default()
            .replace('\n', " ")
            .replace('|', "\\|");
        let _ = writeln!(out, "| {} | `{}` |", c.name, toml.trim());
    }
    out.push_str("\nFiles: `summary.json` (these tables and tests), `runs.csv` and `runs.json` (every run), `cd.svg` and `cd-instances.svg` (the diagrams as SVG), `runs/` (the stored runs a new call resumes from).\n");
    out
}

/// Writes every file of the report and returns its summary.
pub fn write(
    out: &Path,
    bench: &Bench<'_>,
    sizes: &[String],
    runs: &[StoredRun],
    meta: Meta,
) -> Result<Summary, CliError> {
    let summary = summarise(bench, sizes, runs, &meta);
    write_json(&out.join("summary.json"), &summary)?;
    write_json(&out.join("runs.json"), &runs)?;
    write_csv(
        &out.join("runs.csv"),
        runs.iter().map(|r| CsvRow {
            domain: &r.run.domain,
            config: &r.run.config,
            seed: r.run.seed,
            score: r.run.outcome.score,
            iterations: r.run.outcome.iterations,
            wall_seconds: r.wall_seconds,
        }),
    )?;
    let names: Vec<String> = bench.configs.iter().map(|c| c.name.clone()).collect();
    for (f, file, what) in [
        (&summary.friedman_domains, "cd", "domains"),
        (
            &summary.friedman_instances,
            "cd-instances",
            "paired instances",
        ),
    ] {
        if let Some(f) = f {
            let title = format!(
                "Mean rank over {} {what} (1 = best); bars join configurations Nemenyi does not tell apart",
                f.blocks
            );
            let diagram = CdDiagram {
                title: &title,
                names: &names,
                mean_ranks: &f.mean_ranks,
                critical_difference: f.critical_difference,
            };
            diagram.png(&out.join(format!("{file}.png")))?;
            diagram.svg(&out.join(format!("{file}.svg")))?;
        }
    }
    write_text(&out.join("REPORT.md"), &markdown(&summary, &meta))?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_sample_sd_by_hand() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        // Mean 5, squared deviations 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32, over n − 1 = 7.
        let v = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert!((sd(&v) - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!(sd(&[3.0]), 0.0);
        assert_eq!(points(6.625), "6.62");
        assert_eq!(points(9.0), "9");
        assert_eq!(points(34.5), "34.5");
    }
}
