//! `REPORT.md`: the comparison as tables, the findings in plain words, the usage contrast.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::stats::MannWhitney;
use super::{
    ArmSummary, LayoutComparison, RendezvousReport, SIGNIFICANCE, USAGE_PNG, behaviour_names,
};

/// The whole report.
pub(super) fn render(r: &RendezvousReport) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Rendezvous: learning against no learning\n");
    let _ = writeln!(
        md,
        "{} runs per layout and arm (run seeds derived from batch seed {}; each seed runs once \
         with learning and once without, on the same facade and start positions). {} robots \
         start scattered over all surfaces; {} iterations of T = {} s; learning selector `{}`, \
         no learning = a random behaviour at each decision. Each robot's objective is how much \
         its distance to the swarm's centroid, estimated from radio beacons, shrank over the \
         interval, divided by T. The swarm has gathered when its diameter (the largest distance \
         between two live robots, measured from the simulation) is at most {} m.\n",
        r.runs, r.seed, r.robots, r.iterations, r.interval_s, r.selector, r.gather_threshold_m
    );
    hyper_parameters(&mut md, r);
    distance_table(&mut md, r);
    outcome_table(&mut md, r);
    tests_table(&mut md, r);
    let _ = writeln!(md, "## Findings\n");
    for c in &r.layouts {
        let _ = writeln!(md, "- **{}**: {}", c.layout, c.finding);
    }
    let _ = writeln!(md);
    usage_section(&mut md, r);
    md
}

fn hyper_parameters(md: &mut String, r: &RendezvousReport) {
    let _ = writeln!(md, "## Hyper-parameters of this batch\n");
    let _ = writeln!(
        md,
        "{} The cleaning runs of the usage contrast take the same values.\n",
        hh_swarm::run::parameters::source_sentence(r.scenario.as_deref(), &r.hyper_parameters)
    );
    let _ = writeln!(md, "{}", r.hyper_parameters.markdown_table());
}

/// The retargeting in one number per layout: how far rendezvous usage is from cleaning usage.
fn distance_table(md: &mut String, r: &RendezvousReport) {
    let Some(distance) = &r.usage_distance else {
        return;
    };
    let source = r
        .scenario
        .as_deref()
        .map_or_else(|| "the built-in defaults".to_owned(), |s| format!("`{s}`"));
    let _ = writeln!(md, "## Does the objective change what the swarm chooses?\n");
    let _ = writeln!(
        md,
        "Total-variation distance between the heuristic usage of rendezvous (learning arm, \
         `{}`) and of cleaning (same layouts, robots, seeds and selector), with the \
         hyper-parameters of {source}: ½ Σ |p_i − q_i| over the behaviours, 0 when the two tasks \
         choose alike, 1 when they never choose the same behaviour. Below 0.1 the two usages \
         barely differ.\n",
        r.selector
    );
    let _ = writeln!(
        md,
        "| layout | total-variation distance | reading |\n|---|---:|---|"
    );
    for c in &r.layouts {
        let Some(d) = distance.get(&c.layout.to_string()) else {
            continue;
        };
        let reading = if *d < 0.1 {
            "barely differs"
        } else {
            "the objective changed the usage"
        };
        let _ = writeln!(md, "| {} | {d:.2} | {reading} |", c.layout);
    }
    let _ = writeln!(md);
}

fn outcome_table(md: &mut String, r: &RendezvousReport) {
    let _ = writeln!(md, "## Time to gather and final diameter\n");
    let _ = writeln!(
        md,
        "| layout | arm | gathered | mean iterations to gather (gathered runs) | mean start \
         diameter (m) | mean final diameter (m) | mean robots lost |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for c in &r.layouts {
        for (arm, a) in [("learning", &c.learning), ("no learning", &c.no_learning)] {
            let _ = writeln!(
                md,
                "| {} | {arm} | {}/{} ({:.0} %) | {} | {:.2} | {:.2} | {:.2} |",
                c.layout,
                a.gathered,
                a.runs,
                100.0 * a.gathered_share,
                a.mean_iterations_to_gather
                    .map_or_else(|| "never".to_owned(), |m| format!("{m:.1}")),
                a.mean_initial_diameter_m,
                a.mean_final_diameter_m,
                a.mean_robots_lost
            );
        }
    }
    let _ = writeln!(md);
}

fn tests_table(md: &mut String, r: &RendezvousReport) {
    let _ = writeln!(
        md,
        "Two-sided Mann–Whitney U tests, learning against no learning (normal approximation \
         with tie and continuity correction; exact for small samples without ties). For the \
         time to gather, a run that never gathered counts as {} iterations (iterations + 1).\n",
        r.iterations + 1
    );
    let _ = writeln!(
        md,
        "| layout | U (final diameter) | p (final diameter) | U (iterations to gather) | p \
         (iterations to gather) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for c in &r.layouts {
        let (d, t) = (&c.final_diameter_test, &c.gather_time_test);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            c.layout,
            d.u_learning,
            p_value(d.p),
            t.u_learning,
            p_value(t.p)
        );
    }
    let _ = writeln!(md);
}

fn usage_section(md: &mut String, r: &RendezvousReport) {
    let _ = writeln!(md, "## Heuristic usage\n");
    let _ = writeln!(
        md,
        "Share of all iterations in which the swarm chose each behaviour. Without learning the \
         choice is random, so its shares only show what chance gives."
    );
    match &r.cleaning_usage {
        Some(_) => {
            let _ = writeln!(
                md,
                "The cleaning column is the cleaning task's usage on the same layout: the same \
                 engine and behaviours, a different objective.\n"
            );
        }
        None => {
            let _ = writeln!(
                md,
                "No cleaning usage was given, so the contrast with the cleaning task is not \
                 shown.\n"
            );
        }
    }
    for c in &r.layouts {
        let cleaning = r
            .cleaning_usage
            .as_ref()
            .and_then(|u| u.get(&c.layout.to_string()));
        let _ = writeln!(md, "### {}\n", c.layout);
        let (extra_head, extra_rule) = match cleaning {
            Some(_) => (" cleaning |", "---|"),
            None => ("", ""),
        };
        let _ = writeln!(
            md,
            "| behaviour | mean f_t when chosen (mm/s) | rendezvous, learning | rendezvous, no \
             learning |{extra_head}\n|---|---|---|---|{extra_rule}"
        );
        for name in behaviour_names() {
            let share = |u: &BTreeMap<String, f64>| percent(u.get(name).copied().unwrap_or(0.0));
            let f = c.mean_objective_by_behaviour.get(name);
            let f = f.map_or_else(|| "—".to_owned(), |f| format!("{:.1}", 1000.0 * f));
            let (with, none) = (share(&c.learning.usage), share(&c.no_learning.usage));
            let clean = cleaning.map_or_else(String::new, |u| format!(" {} |", share(u)));
            let _ = writeln!(md, "| {name} | {f} | {with} | {none} |{clean}");
        }
        let sentences = [exploitation(c), contrast(c, cleaning)];
        let sentences: Vec<&str> = sentences
            .iter()
            .map(String::as_str)
            .filter(|t| !t.is_empty())
            .collect();
        let _ = writeln!(md, "\n{}\n", sentences.join(" "));
    }
    let _ = writeln!(md, "![heuristic usage]({USAGE_PNG})");
}

/// Whether learning concentrated on the behaviour the objective ranks highest, in one sentence.
fn exploitation(c: &LayoutComparison) -> String {
    let Some((best, f)) = top(&c.mean_objective_by_behaviour) else {
        return String::new();
    };
    let share = c.learning.usage.get(best).copied().unwrap_or(0.0);
    let chance = 1.0 / behaviour_names().count() as f64;
    let verdict = if share >= 1.5 * chance {
        "learning concentrated on it"
    } else {
        "learning did not concentrate on it"
    };
    format!(
        "The objective ranks {best} highest (mean f_t {:.1} mm/s); with learning the swarm chose \
         it in {} of the iterations against {} by chance: {verdict}.",
        1000.0 * f,
        percent(share),
        percent(chance)
    )
}

/// The usage contrast of one layout: each task's usage described, and how far apart they are.
fn contrast(c: &LayoutComparison, cleaning: Option<&BTreeMap<String, f64>>) -> String {
    let rendezvous = format!("With learning, rendezvous {}.", describe(&c.learning.usage));
    let Some(cleaning) = cleaning else {
        return rendezvous;
    };
    let distance = super::total_variation(&c.learning.usage, cleaning);
    let verdict = if distance < 0.1 {
        "the two tasks' usage barely differs"
    } else {
        "the objective changed the usage"
    };
    format!(
        "{rendezvous} Cleaning {}. Total variation distance between the two usages: {distance:.2} \
         (0 identical, 1 disjoint): {verdict}.",
        describe(cleaning)
    )
}

/// "chose X most (s %)" when one behaviour stands out (at least 1.5 × the chance share),
/// otherwise the range of the shares.
fn describe(usage: &BTreeMap<String, f64>) -> String {
    let chance = 1.0 / behaviour_names().count() as f64;
    match top(usage) {
        Some((name, share)) if share >= 1.5 * chance => {
            format!("chose {name} most ({})", percent(share))
        }
        _ => {
            let shares = behaviour_names().map(|n| usage.get(n).copied().unwrap_or(0.0));
            let (low, high) = shares.fold((1.0f64, 0.0f64), |(l, h), s| (l.min(s), h.max(s)));
            format!(
                "spread its choices about evenly ({}–{} per behaviour)",
                percent(low),
                percent(high)
            )
        }
    }
}

/// The most used behaviour and its share (the first by name on ties).
fn top(usage: &BTreeMap<String, f64>) -> Option<(&str, f64)> {
    usage
        .iter()
        .fold(None, |best: Option<(&str, f64)>, (n, &s)| match best {
            Some((_, b)) if b >= s => best,
            _ => Some((n.as_str(), s)),
        })
}

/// One layout's finding: counts, means and what the tests say, plainly.
pub(super) fn finding(
    learning: &ArmSummary,
    none: &ArmSummary,
    diameter: &MannWhitney,
    time: &MannWhitney,
) -> String {
    let when = |a: &ArmSummary| {
        a.mean_iterations_to_gather
            .map_or_else(String::new, |m| format!(" (mean {m:.1} iterations)"))
    };
    let half = (learning.runs * none.runs) as f64 / 2.0;
    let diameter_verdict = verdict(
        "final diameters",
        diameter,
        half,
        ["smaller with learning", "larger with learning"],
    );
    let time_verdict = verdict(
        "times to gather",
        time,
        half,
        ["learning gathers sooner", "learning gathers later"],
    );
    format!(
        "with learning the swarm gathered in {} of {} runs{}, without learning in {} of {}{}; \
         the mean final diameter was {:.2} m with learning against {:.2} m without. \
         {diameter_verdict} {time_verdict}",
        learning.gathered,
        learning.runs,
        when(learning),
        none.gathered,
        none.runs,
        when(none),
        learning.mean_final_diameter_m,
        none.mean_final_diameter_m
    )
}

/// "The {what} differ significantly (p): {side}." or "… do not differ significantly (p).";
/// `sides` reads U below `half` (learning's values smaller) and above it.
fn verdict(what: &str, test: &MannWhitney, half: f64, sides: [&str; 2]) -> String {
    let p = p_value(test.p);
    if test.p < SIGNIFICANCE {
        let side = sides[usize::from(test.u_learning >= half)];
        format!("The {what} differ significantly ({p}): {side}.")
    } else {
        format!("The {what} do not differ significantly ({p}).")
    }
}

fn p_value(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".to_owned()
    } else {
        format!("p = {p:.3}")
    }
}

fn percent(share: f64) -> String {
    format!("{:.0} %", 100.0 * share)
}
