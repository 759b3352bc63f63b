//! REPORT.md: our results of Sect. 5 beside the paper's, with the figures, saying plainly where
//! they differ.

use std::fmt::Write;

use hh_swarm::sim::facade::Layout;
use serde::{Deserialize, Serialize};

use super::paper;
use super::summary::{ReproduceSummary, ordered};

/// Our improvement counts as close to the paper's within this many percentage points.
pub const IMPROVEMENT_TOLERANCE_POINTS: f64 = 5.0;
/// Our share of e(t) above 0 counts as close to the paper's within this fraction.
pub const SHARE_TOLERANCE: f64 = 0.05;
/// Significance level for the Mann–Whitney U tests.
pub const ALPHA: f64 = 0.05;

/// Where the figures are, as links relative to REPORT.md.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// Fig. 6.
    pub area_per_iteration: String,
    /// Fig. 7.
    pub efficiency_gain: String,
    /// Fig. 8.
    pub selectors: String,
    /// Fig. 5, in the order to show them (by layout, then iteration).
    pub maps: Vec<MapFigure>,
}

/// One cleaning map (Fig. 5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapFigure {
    pub layout: Layout,
    pub iteration: usize,
    pub path: String,
}

/// The text of REPORT.md.
pub fn render_report(summary: &ReproduceSummary, figures: &Figures) -> String {
    let mut differences = Vec::new();
    let mut body = String::new();
    hyper_parameter_section(&mut body, summary);
    learning_section(&mut body, &mut differences, summary, figures);
    saturation_section(&mut body, summary);
    selector_section(&mut body, &mut differences, summary, figures);
    exploitation_section(&mut body, summary);
    baseline_section(&mut body, &mut differences, summary);
    maps_section(&mut body, figures);

    let mut out = String::new();
    out.push_str("# Reproducing Sect. 5 of \"Hyper-heuristic Online Learning for Self-assembling Swarm Robots\"\n\n");
    out.push_str(
        "Our simulator is not the paper's Webots set-up, so our numbers are not the paper's. \
         Every figure below stands beside the paper's, and where they disagree the text says so.\n\n",
    );
    out.push_str("## Where our results differ from the paper\n\n");
    if differences.is_empty() {
        out.push_str("Nowhere beyond the tolerances stated below.\n\n");
    }
    for d in &differences {
        let _ = writeln!(out, "- {d}");
    }
    if !differences.is_empty() {
        out.push('\n');
    }
    out.push_str(&body);
    out
}

fn learning_section(
    out: &mut String,
    differences: &mut Vec<String>,
    summary: &ReproduceSummary,
    figures: &Figures,
) {
    out.push_str("## Learning against no learning (Sect. 5.2, Fig. 6 and Fig. 7)\n\n");
    out.push_str("Learning is the roulette wheel; no learning picks a random heuristic at each decision. Runs per layout: ");
    let runs: Vec<String> = summary
        .learning
        .iter()
        .map(|l| {
            format!(
                "{} {} with, {} without",
                l.layout, l.learning_runs, l.no_learning_runs
            )
        })
        .collect();
    let _ = writeln!(out, "{}.\n", runs.join("; "));
    let _ = writeln!(
        out,
        "![Mean area cleaned per iteration, learning vs no learning (cf. Fig. 6)]({})\n",
        figures.area_per_iteration
    );
    out.push_str("Improvement of learning over no learning, (Σ learning − Σ no learning) / Σ no learning, on the total area cleaned (overall: pooled over the layouts):\n\n");
    out.push_str("| Layout | Ours | Paper | Ours − paper |\n|---|---:|---:|---:|\n");
    let rows = summary
        .learning
        .iter()
        .map(|l| (l.layout.to_string(), paper::improvement_percent(l.layout)))
        .chain([("overall".to_string(), paper::OVERALL_IMPROVEMENT_PERCENT)]);
    for (name, theirs) in rows {
        let Some(&ours) = summary.improvement_percent.get(&name) else {
            continue;
        };
        let _ = writeln!(
            out,
            "| {name} | {ours:.2} % | {theirs:.2} % | {:+.2} points |",
            ours - theirs
        );
        differences.extend(improvement_difference(&name, ours, theirs));
    }
    out.push('\n');

    let points: usize = summary.learning.iter().map(|l| l.gain.len()).sum();
    let _ = writeln!(
        out,
        "![e(t) per iteration with its least-squares trend (cf. Fig. 7)]({})\n",
        figures.efficiency_gain
    );
    let _ = writeln!(
        out,
        "Points of e(t) above 0: **ours {} of {points} ({:.1} %)**, the paper 95 %.\n",
        (summary.e_positive_share * points as f64).round(),
        summary.e_positive_share * 100.0
    );
    if (summary.e_positive_share - paper::E_POSITIVE_SHARE).abs() > SHARE_TOLERANCE + 1e-9 {
        differences.push(format!(
            "e(t) is above 0 at {:.1} % of our points, against 95 % in the paper.",
            summary.e_positive_share * 100.0
        ));
    }
    out.push_str("| Layout | e(t) > 0 | e at the last iteration | Trend slope per iteration |\n|---|---:|---:|---:|\n");
    for l in &summary.learning {
        let last = l.gain.last().copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            out,
            "| {} | {:.1} % | {last:+.4} | {:+.5} |",
            l.layout,
            l.e_positive_share * 100.0,
            l.trend.slope
        );
        if l.trend.slope <= 0.0 {
            differences.push(format!(
                "In {}, the trend of e(t) does not rise (slope {:+.5} per iteration); the paper's rises.",
                l.layout, l.trend.slope
            ));
        }
    }
    out.push('\n');
}

/// A plain sentence saying how our improvement differs from the paper's, or `None` when it is
/// positive and within [`IMPROVEMENT_TOLERANCE_POINTS`] of it.
fn improvement_difference(name: &str, ours: f64, theirs: f64) -> Option<String> {
    let place = if name == "overall" {
        "Over all layouts".to_string()
    } else {
        format!("In {name}")
    };
    let diff = ours - theirs;
    if ours <= 0.0 {
        Some(format!(
            "{place}, learning did not improve on no learning ({ours:.2} %); the paper reports {theirs:.2} %."
        ))
    } else if diff.abs() > IMPROVEMENT_TOLERANCE_POINTS {
        let side = if diff > 0.0 { "above" } else { "below" };
        Some(format!(
            "{place}, our improvement of {ours:.2} % is {:.2} points {side} the paper's {theirs:.2} %.",
            diff.abs()
        ))
    } else {
        None
    }
}

fn selector_section(
    out: &mut String,
    differences: &mut Vec<String>,
    summary: &ReproduceSummary,
    figures: &Figures,
) {
    out.push_str("## Roulette wheel, greedy and simple random selection (Sect. 5.3, Fig. 8)\n\n");
    let layouts = || {
        Layout::ALL
            .into_iter()
            .filter(|l| summary.mean_total_area.contains_key(&l.to_string()))
    };
    let runs: Vec<String> = layouts()
        .filter_map(|layout| {
            let by = summary.selector_runs.get(&layout.to_string())?;
            let each: Vec<String> = ordered(by).map(|(s, n)| format!("{s} {n}")).collect();
            Some(format!("{layout}: {}", each.join(", ")))
        })
        .collect();
    let _ = writeln!(out, "Runs: {}.\n", runs.join("; "));
    let _ = writeln!(
        out,
        "![Total area cleaned per run by selector (cf. Fig. 8)]({})\n",
        figures.selectors
    );
    out.push_str("Mean total area cleaned per run (unit areas) and the best selector:\n\n");
    out.push_str("| Layout | roulette | greedy | random | Best (ours) | Best (paper) |\n|---|---:|---:|---:|---|---|\n");
    for layout in layouts() {
        let name = layout.to_string();
        let means = &summary.mean_total_area[&name];
        let cell = |s: &str| means.get(s).map_or("–".into(), |m| format!("{m:.2}"));
        let ours = summary.best_selector.get(&name).map_or("–", String::as_str);
        let theirs = paper::best_selector(layout);
        let _ = writeln!(
            out,
            "| {name} | {} | {} | {} | {ours} | {theirs} |",
            cell(paper::ROULETTE),
            cell(paper::GREEDY),
            cell(paper::RANDOM)
        );
        if ours != theirs {
            differences.push(format!(
                "In {name}, our best selector is {ours}; the paper's is {theirs}."
            ));
        }
    }
    out.push('\n');

    out.push_str("Two-sided Mann–Whitney U tests with tie correction (U of the first selector; significant at p < 0.05):\n\n");
    out.push_str("| Layout | Test | U | p | Ours | Paper |\n|---|---|---:|---:|---|---|\n");
    for row in &summary.mann_whitney {
        let layout = row.layout.to_string();
        let mean = |s: &str| {
            summary.mean_total_area[&layout]
                .get(s)
                .copied()
                .unwrap_or(f64::NAN)
        };
        let (better, worse) = if mean(&row.a) >= mean(&row.b) {
            (&row.a, &row.b)
        } else {
            (&row.b, &row.a)
        };
        let significant = row.p < ALPHA;
        let ours = if significant {
            format!("{better} better, significant")
        } else {
            format!("no significant difference ({better} higher)")
        };
        let versus_random = row.b == paper::RANDOM;
        let theirs = if versus_random {
            format!("{} significantly better", row.a)
        } else {
            format!("{} better", paper::best_selector(row.layout))
        };
        let _ = writeln!(
            out,
            "| {layout} | {} vs {} | {:.1} | {} | {ours} | {theirs} |",
            row.a,
            row.b,
            row.u,
            format_p(row.p)
        );
        if versus_random && !(significant && *better == row.a) {
            differences.push(format!(
                "In {layout}, {} is not significantly better than {} (p = {}; {better} has the higher mean, {worse} the lower); the paper finds it significantly better.",
                row.a,
                row.b,
                format_p(row.p)
            ));
        }
    }
    out.push('\n');

    out.push_str("Sample variance of the total area per run (unit areas²):\n\n");
    out.push_str("| Layout | roulette | greedy | random |\n|---|---:|---:|---:|\n");
    for layout in layouts() {
        let name = layout.to_string();
        let v = summary.variance.get(&name);
        let cell = |s: &str| {
            v.and_then(|v| v.get(s))
                .map_or("–".into(), |x| format!("{x:.3}"))
        };
        let _ = writeln!(
            out,
            "| {name} | {} | {} | {} |",
            cell(paper::ROULETTE),
            cell(paper::GREEDY),
            cell(paper::RANDOM)
        );
    }
    out.push('\n');
    match summary.roulette_variance_reduction_percent {
        Some(ours) => {
            let _ = writeln!(
                out,
                "Over the layouts, the roulette wheel has **{:.2} % {} variance** than greedy (1 − Σ var roulette / Σ var greedy); the paper reports {:.2} % less.\n",
                ours.abs(),
                if ours >= 0.0 { "less" } else { "more" },
                paper::ROULETTE_VARIANCE_REDUCTION_PERCENT
            );
            if ours <= 0.0 {
                differences.push(format!(
                    "The roulette wheel does not have less variance than greedy ({:.2} % more); the paper finds {:.2} % less.",
                    -ours,
                    paper::ROULETTE_VARIANCE_REDUCTION_PERCENT
                ));
            }
        }
        None => out.push_str(
            "The variance comparison needs at least 2 runs of both roulette and greedy; there were fewer.\n\n",
        ),
    }
}

/// The vote acceptance the issue asks of a swarm that exploits (issue 9's target, not the paper's).
pub const ACCEPTED_SHARE_TARGET: f64 = 0.7;

fn hyper_parameter_section(out: &mut String, summary: &ReproduceSummary) {
    let Some(hyper) = &summary.hyper_parameters else {
        return;
    };
    out.push_str(
        "## Hyper-parameters of this batch

",
    );
    let _ = writeln!(
        out,
        "{} The protocol sets each arm's selector itself (roulette wheel, greedy, simple random); \
         the learning arm of Sect. 5.2 is the roulette wheel.
",
        hh_swarm::run::parameters::source_sentence(summary.scenario.as_deref(), hyper)
    );
    out.push_str(&hyper.markdown_table());
    out.push('\n');
    if !summary.repository.is_empty() {
        let _ = writeln!(
            out,
            "Behaviour repository of every arm: {}.\n",
            summary.repository.join(", ")
        );
    }
}

fn saturation_section(out: &mut String, summary: &ReproduceSummary) {
    if summary.late_to_early_area_ratio.is_empty() {
        return;
    }
    let w = summary.saturation_window;
    out.push_str(
        "### Dirt saturation

",
    );
    let _ = writeln!(
        out,
        "Mean area cleaned per iteration in the last {w} iterations over that in the first {w} \
         (the two arms of Sect. 5.2 together). Near 1 the robots still find as much dirt late in a \
         run as early; well below 1 there is little dirt left, every arm cleans about the same \
         leftovers, and saturation flattens the differences between them.
"
    );
    out.push_str("| Layout | last / first |\n|---|---:|\n");
    for layout in Layout::ALL {
        if let Some(r) = summary.late_to_early_area_ratio.get(&layout.to_string()) {
            let _ = writeln!(out, "| {layout} | {r:.2} |");
        }
    }
    out.push('\n');
}

fn exploitation_section(out: &mut String, summary: &ReproduceSummary) {
    if summary.exploitation_by_arm.is_empty() {
        return;
    }
    out.push_str(
        "## Does the swarm exploit what it learns?

",
    );
    let uniform = summary.max_selection_entropy;
    let uniform_text = uniform.map_or_else(String::new, |u| {
        format!(
            " A uniform choice over the repository's {} behaviours gives {u:.2} bits; a swarm that \
             always runs one behaviour, 0.",
            2f64.powf(u).round()
        )
    });
    let _ = writeln!(
        out,
        "**Vote accepted**: the share of group decisions accepted by the group rule before the \
         vote's binding last round (the rest ended in its fallback: the last proposal, taken \
         whatever the tally). **Selection entropy**: the entropy, in bits, of the distribution of \
         the chosen behaviours over a run's iterations, averaged over the runs.{uniform_text} \
         The headline columns are the learning arm ({}); issue 9 asks for an accepted share of at \
         least {ACCEPTED_SHARE_TARGET}.
",
        summary.learning_arm
    );
    out.push_str(
        "| Layout | vote accepted (roulette) | entropy, bits (roulette) | vote accepted (greedy) | entropy (greedy) | vote accepted (random) | entropy (random) |\n|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for layout in Layout::ALL {
        let name = layout.to_string();
        let Some(arms) = summary.exploitation_by_arm.get(&name) else {
            continue;
        };
        let cells: Vec<String> = [paper::ROULETTE, paper::GREEDY, paper::RANDOM]
            .iter()
            .flat_map(|arm| match arms.get(*arm) {
                Some(a) => [
                    a.vote_accepted_share
                        .map_or("–".into(), |s| format!("{:.1} %", s * 100.0)),
                    format!("{:.2}", a.selection_entropy),
                ],
                None => ["–".into(), "–".into()],
            })
            .collect();
        let _ = writeln!(out, "| {name} | {} |", cells.join(" | "));
    }
    out.push('\n');
    out.push_str(&exploitation_reading(summary));
    out.push('\n');
}

/// What the learning arm's numbers say, plainly.
fn exploitation_reading(summary: &ReproduceSummary) -> String {
    let mean = |m: &std::collections::BTreeMap<String, f64>| {
        (!m.is_empty()).then(|| m.values().sum::<f64>() / m.len() as f64)
    };
    let (Some(accepted), Some(entropy)) = (
        mean(&summary.vote_accepted_share),
        mean(&summary.selection_entropy),
    ) else {
        return String::new();
    };
    let mut text = format!(
        "Reading: over the layouts the learning arm's votes were accepted before the last round in \
         {:.1} % of decisions, and its choices carried {entropy:.2} bits",
        accepted * 100.0
    );
    if let Some(max) = summary.max_selection_entropy {
        let _ = write!(text, " of a possible {max:.2}");
        if max > 0.0 && entropy >= 0.9 * max {
            text.push_str(
                ": near uniform, so the swarm spreads its choices over the behaviours rather than \
                 exploiting the ones that clean best",
            );
        } else if max > 0.0 && entropy <= 0.5 * max {
            text.push_str(": concentrated on a few behaviours, so the swarm exploits");
        } else {
            text.push_str(": partly concentrated");
        }
    }
    text.push('.');
    if accepted < ACCEPTED_SHARE_TARGET {
        text.push_str(
            " Most decisions falling to the fallback means the robots' own picks rarely matched \
             a proposal: their selectors disagree, as near-uniform choices do.",
        );
    } else {
        text.push_str(" Most proposals were accepted: the robots' selectors agree.");
    }
    text.push('\n');
    text
}

fn baseline_section(out: &mut String, differences: &mut Vec<String>, summary: &ReproduceSummary) {
    if summary.single_behaviour_detail.is_empty() {
        return;
    }
    out.push_str("## Each behaviour alone (the fixed-behaviour baseline)\n\n");
    out.push_str(
        "The classic single-heuristic baseline: a repository of one behaviour, which the swarm runs \
         for the whole run, on the same seeds as the first runs of every arm (paired). Beside it, \
         learning (roulette) and no learning (random) on those seeds. Means per run; area in unit \
         areas.\n\n",
    );
    for layout in Layout::ALL {
        let name = layout.to_string();
        let Some(b) = summary.single_behaviour_detail.get(&name) else {
            continue;
        };
        let _ = writeln!(out, "### {name}\n");
        out.push_str(
            "| arm | runs | mean total area | surfaces reached | robots lost |\n|---|---:|---:|---:|---:|\n",
        );
        let row = |out: &mut String, label: &str, r: &super::BaselineRow| {
            let _ = writeln!(
                out,
                "| {label} | {} | {:.2} | {:.2} of {} | {:.2} |",
                r.runs, r.mean_total_area, r.mean_surfaces_reached, r.surfaces, r.mean_robots_lost
            );
        };
        let order = hh_swarm::robot::behaviours::BehaviourKind::ALL.map(|k| k.name());
        let mut names: Vec<&String> = b.behaviours.keys().collect();
        names.sort_by_key(|n| order.iter().position(|o| o == n).unwrap_or(usize::MAX));
        for n in names {
            row(out, &format!("{n} alone"), &b.behaviours[n]);
        }
        if let Some(l) = &b.learning {
            row(out, "learning (roulette)", l);
        }
        if let Some(nl) = &b.no_learning {
            row(out, "no learning (random)", nl);
        }
        out.push('\n');
        if let (Some(best), Some(gain)) = (&b.best_behaviour, b.learning_over_best_percent) {
            let verb = if gain > 0.0 { "beats" } else { "does not beat" };
            let _ = writeln!(
                out,
                "Learning {verb} the best behaviour alone, {best}: {gain:+.1} % on the mean area.\n"
            );
            if gain <= 0.0 && matches!(layout, Layout::Gaps | Layout::GapsObstacles) {
                differences.push(format!(
                    "In {name}, learning does not beat the best behaviour alone ({best}, {gain:+.1} %); \
                     the paper's point is that no single behaviour cleans several surfaces."
                ));
            }
        }
    }
}

fn maps_section(out: &mut String, figures: &Figures) {
    if figures.maps.is_empty() {
        return;
    }
    out.push_str("## Cleaning maps (Fig. 5)\n\n");
    out.push_str("Lighter is cleaner; gaps are black, obstacles red.\n\n");
    for layout in Layout::ALL {
        let maps: Vec<&MapFigure> = figures.maps.iter().filter(|m| m.layout == layout).collect();
        if maps.is_empty() {
            continue;
        }
        let _ = writeln!(out, "### {layout}\n");
        for m in maps {
            let _ = writeln!(out, "![{layout}, iteration {}]({})", m.iteration, m.path);
        }
        out.push('\n');
    }
}

fn format_p(p: f64) -> String {
    if p < 1e-3 {
        format!("{p:.2e}")
    } else {
        format!("{p:.4}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn improvement_differences_are_said_plainly() {
        assert_eq!(improvement_difference("flat", 30.0, 28.86), None);
        assert_eq!(
            improvement_difference("gaps", 5.0, 21.51).as_deref(),
            Some("In gaps, our improvement of 5.00 % is 16.51 points below the paper's 21.51 %.")
        );
        assert_eq!(
            improvement_difference("overall", -1.0, 27.52).as_deref(),
            Some(
                "Over all layouts, learning did not improve on no learning (-1.00 %); the paper reports 27.52 %."
            )
        );
    }

    #[test]
    fn p_values_keep_their_digits() {
        assert_eq!(format_p(0.04567), "0.0457");
        assert_eq!(format_p(6.8e-8), "6.80e-8");
    }
}
