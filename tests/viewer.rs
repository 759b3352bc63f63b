//! `swarm-hh view`: the replay page from real runs, checked in a real browser (headless
//! Chromium, the Debian `chromium` package; scripts/test.sh installs it and runs these with
//! `--include-ignored`), and its refusals of bad input.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{fresh_dir, swarm_hh, text};
use serde_json::Value;

/// A traced run of `args` (a `run` or `rendezvous` command line) in a fresh folder, and its page.
fn traced_run(name: &str, args: &[&str]) -> PathBuf {
    let dir = fresh_dir(name);
    let mut full = args.to_vec();
    full.extend(["--trace", "--out", dir.to_str().unwrap()]);
    let o = swarm_hh(&full);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = swarm_hh(&["view", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    dir
}

/// A short traced cleaning run in a folder of its own (tests run in parallel).
fn cleaning_run(name: &str) -> PathBuf {
    traced_run(
        name,
        &[
            "run",
            "--layout",
            "gaps",
            "--robots",
            "6",
            "--iterations",
            "3",
            "--seed",
            "5",
        ],
    )
}

fn rendezvous_run() -> PathBuf {
    traced_run(
        "rendezvous",
        &[
            "rendezvous",
            "--layout",
            "gaps",
            "--robots",
            "5",
            "--iterations",
            "2",
            "--seed",
            "2",
            "--run-all",
        ],
    )
}

/// The trace's records of one kind.
fn records(dir: &Path, kind: &str) -> Vec<Value> {
    std::fs::read_to_string(dir.join("trace.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<Value>(l).unwrap())
        .filter(|r| r["kind"] == kind)
        .collect()
}

/// Loads the page at `#place` (`frame=K`, `iteration=N`) in headless Chromium (1280 × 900, one pixel per CSS pixel, the
/// facade 600 px tall whatever the viewport, which differs between a DOM dump and a screenshot)
/// and returns the DOM after its scripts ran; with `screenshot`, also takes a screenshot of it
/// (a second load: Chromium does not do both in one).
fn load(page: &Path, place: &str, screenshot: Option<&Path>) -> String {
    let url = format!(
        "file://{}#{place}&height=600",
        page.canonicalize().unwrap().display()
    );
    let chromium = |what: &str| {
        let o = Command::new(std::env::var("CHROMIUM").unwrap_or_else(|_| "chromium".into()))
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--hide-scrollbars",
                "--window-size=1280,900",
                "--force-device-scale-factor=1",
                what,
                &url,
            ])
            .output()
            .expect("chromium runs (apt-get install chromium)");
        assert!(o.status.success(), "{}", text(&o.stderr));
        text(&o.stdout)
    };
    if let Some(png) = screenshot {
        chromium(&format!("--screenshot={}", png.display()));
    }
    chromium("--dump-dom")
}

/// The value of attribute `name` of `<body>` in a dumped DOM, unescaped.
fn body_attribute(dom: &str, name: &str) -> Option<String> {
    let body = &dom[dom.find("<body")?..];
    let body = &body[..body.find('>')?];
    let start = body.find(&format!(" {name}=\""))? + name.len() + 3;
    let value = &body[start..start + body[start..].find('"')?];
    Some(
        value
            .replace("&quot;", "\"")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&amp;", "&"),
    )
}

/// The robots the page reports drawing: `[{id, x, y, heading, tag, colour, px, py}]`.
fn shown_robots(dom: &str) -> Vec<Value> {
    let state = body_attribute(dom, "data-state").expect("the page sets data-state");
    serde_json::from_str::<Value>(&state)
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

#[test]
#[ignore = "needs chromium: run scripts/test.sh, or apt-get install chromium"]
fn the_page_counts_frames_and_robots_and_shows_the_traced_positions() {
    for dir in [cleaning_run("counts"), rendezvous_run()] {
        let frames = records(&dir, "frame");
        let header = &records(&dir, "header")[0];
        let k = frames.len() * 2 / 3;
        let dom = load(&dir.join("replay.html"), &format!("frame={k}"), None);
        let attr = |name| body_attribute(&dom, name).unwrap_or_default();
        assert_eq!(attr("data-frames"), frames.len().to_string());
        assert_eq!(attr("data-robots"), header["robots"].to_string());
        assert_eq!(attr("data-frame"), k.to_string());
        let shown = shown_robots(&dom);
        let traced = frames[k]["robots"].as_array().unwrap();
        assert_eq!(shown.len(), traced.len());
        for (s, t) in shown.iter().zip(traced) {
            assert_eq!(s["id"], t[0]);
            assert_eq!((&s["x"], &s["y"], &s["heading"]), (&t[1], &t[2], &t[3]));
            assert_eq!(s["tag"], t[4]);
        }
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[test]
#[ignore = "needs chromium: run scripts/test.sh, or apt-get install chromium"]
fn the_screenshot_has_each_robots_colour_where_the_trace_puts_it() {
    let dir = cleaning_run("screenshot");
    let frames = records(&dir, "frame");
    let k = frames.len() / 2;
    let png = dir.join("shot.png");
    let dom = load(&dir.join("replay.html"), &format!("frame={k}"), Some(&png));
    let image = Image::read(&png);
    let shown = shown_robots(&dom);
    assert_eq!(shown.len(), frames[k]["robots"].as_array().unwrap().len());
    for robot in &shown {
        let colour: Vec<u8> = serde_json::from_value(robot["colour"].clone()).unwrap();
        let (px, py) = (robot["px"].as_f64().unwrap(), robot["py"].as_f64().unwrap());
        // The body's centre, and a little behind it (the heading wedge is in front).
        let back = (
            px - 6.0 * robot["heading"].as_f64().unwrap().cos(),
            py + 6.0 * robot["heading"].as_f64().unwrap().sin(),
        );
        for (x, y) in [(px, py), back] {
            let got = image.pixel(x, y);
            assert!(
                close(&got, &colour),
                "robot {} at ({x:.0}, {y:.0}): pixel {got:?}, its colour {colour:?}",
                robot["id"]
            );
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
#[ignore = "needs chromium: run scripts/test.sh, or apt-get install chromium"]
fn jumping_to_an_iteration_shows_its_first_frame() {
    let dir = cleaning_run("jump");
    let frames = records(&dir, "frame");
    let period = records(&dir, "header")[0]["iteration_ticks"]
        .as_u64()
        .unwrap();
    let dom = load(&dir.join("replay.html"), "iteration=3", None);
    let k: usize = body_attribute(&dom, "data-frame").unwrap().parse().unwrap();
    let tick = |k: usize| frames[k]["tick"].as_u64().unwrap();
    // The first frame after iteration 2's last tick.
    assert!(
        tick(k) > 2 * period && tick(k - 1) <= 2 * period,
        "frame {k}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

fn close(a: &[u8], b: &[u8]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(*y) <= 12)
}

/// An RGB(A) screenshot.
struct Image {
    width: usize,
    height: usize,
    channels: usize,
    bytes: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Self {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut bytes = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut bytes).unwrap();
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        let channels = info.color_type.samples();
        Self {
            width: info.width as usize,
            height: info.height as usize,
            channels,
            bytes,
        }
    }

    /// The RGB of the pixel at page coordinates `(x, y)`.
    fn pixel(&self, x: f64, y: f64) -> Vec<u8> {
        let (i, j) = (x.floor() as usize, y.floor() as usize);
        assert!(
            i < self.width && j < self.height,
            "({x}, {y}) is off the screenshot"
        );
        let at = (j * self.width + i) * self.channels;
        self.bytes[at..at + 3].to_vec()
    }
}

#[test]
fn the_page_is_one_file_that_needs_no_network() {
    let dir = cleaning_run("one-file");
    let html = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    for outside in [
        "<script src",
        "<link",
        "http://",
        "https://",
        "<img",
        "@import",
    ] {
        assert!(
            !html.contains(outside),
            "the page refers outside itself: {outside}"
        );
    }
    assert!(html.contains("\"kind\":\"header\""), "the trace is inline");
    let o = swarm_hh(&[
        "view",
        dir.to_str().unwrap(),
        "--out",
        dir.join("other.html").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(dir.join("other.html")).unwrap(),
        html
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_fifty_iteration_ten_robot_replay_is_at_most_15_mb() {
    let dir = traced_run(
        "fifty",
        &[
            "run",
            "--layout",
            "gaps-obstacles",
            "--robots",
            "10",
            "--iterations",
            "50",
        ],
    );
    let bytes = dir.join("replay.html").metadata().unwrap().len();
    assert!(bytes <= 15_000_000, "{bytes} bytes");
    assert_eq!(
        records(&dir, "grid").len(),
        51,
        "the dirt map at the start and after each iteration"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn no_trace_a_cut_trace_or_another_version_is_one_line_exit_2_and_nothing_written() {
    let dir = cleaning_run("bad-input");
    let whole = std::fs::read_to_string(dir.join("trace.jsonl")).unwrap();
    let header_end = whole.find('\n').unwrap() + 1;
    let cases = [
        ("no trace", None),
        (
            "cut at a line end",
            Some(
                whole[..whole.len() * 2 / 3]
                    .rsplit_once('\n')
                    .unwrap()
                    .0
                    .to_owned()
                    + "\n",
            ),
        ),
        ("cut in a line", Some(whole[..whole.len() / 2].to_owned())),
        (
            "another version",
            Some(whole.replacen("\"version\":1", "\"version\":7", 1)),
        ),
        ("no header", Some(whole[header_end..].to_owned())),
    ];
    for (case, trace) in cases {
        let bad = fresh_dir("bad-view");
        std::fs::create_dir_all(&bad).unwrap();
        if let Some(t) = &trace {
            std::fs::write(bad.join("trace.jsonl"), t).unwrap();
        }
        let out = bad.join("replay.html");
        let o = swarm_hh(&[
            "view",
            bad.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{case}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{case}: {err}");
        assert!(!out.exists(), "{case}: a page was written");
        let expected = match case {
            "no trace" => "no trace.jsonl",
            "another version" => "version 7",
            "no header" => "header",
            _ => "truncated",
        };
        assert!(err.contains(expected), "{case}: {err}");
        std::fs::remove_dir_all(bad).unwrap();
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// The links of REPORT.md's replay section, each checked to be a page beside a trace.
fn replay_links(out: &Path) -> Vec<PathBuf> {
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    let section = &report[report.find("## Replays").expect("a replay section")..];
    let links: Vec<PathBuf> = section
        .lines()
        .filter_map(|l| Some(out.join(l.split_once("](")?.1.split_once(')')?.0)))
        .collect();
    for page in &links {
        assert!(page.exists(), "{}", page.display());
        assert!(page.with_file_name("trace.jsonl").exists());
    }
    links
}

/// The `metric` of each iteration record of the trace beside `page`.
fn traced_metrics(page: &Path) -> Vec<f64> {
    records(page.parent().unwrap(), "iteration")
        .iter()
        .map(|r| r["metric"].as_f64().unwrap())
        .collect()
}

#[test]
fn reproduce_trace_runs_replays_the_reported_runs_and_links_them() {
    let out = fresh_dir("reproduce-replays");
    let o = swarm_hh(&[
        "reproduce",
        "--runs-scale",
        "0.01",
        "--robots",
        "3",
        "--iterations",
        "2",
        "--trace-runs",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let links = replay_links(&out);
    assert_eq!(links.len(), 4, "one per layout");
    for (page, layout) in links
        .iter()
        .zip(["flat", "obstacles", "gaps", "gaps-obstacles"])
    {
        let stored = common::read_json(&out.join(format!("runs/{layout}/roulette/000.json")));
        let header = &records(page.parent().unwrap(), "header")[0];
        assert_eq!(header["seed"], stored["seed"]);
        let areas: Vec<f64> =
            serde_json::from_value(stored["area_cleaned_per_iteration"].clone()).unwrap();
        assert_eq!(traced_metrics(page), areas, "the replay is the stored run");
    }
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn rendezvous_trace_runs_replays_the_reported_runs_and_links_them() {
    let out = fresh_dir("rendezvous-replays");
    let o = swarm_hh(&[
        "rendezvous",
        "--layout",
        "gaps",
        "--runs",
        "2",
        "--robots",
        "3",
        "--iterations",
        "2",
        "--run-all",
        "--trace-runs",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let links = replay_links(&out);
    assert_eq!(links.len(), 2);
    for (index, page) in links.iter().enumerate() {
        let stored = common::read_json(&out.join(format!("runs/gaps-learning-{index:03}.json")));
        let header = &records(page.parent().unwrap(), "header")[0];
        assert_eq!(
            (&header["seed"], &header["domain"]),
            (&stored["seed"], &"rendezvous".into())
        );
        let diameters: Vec<f64> =
            serde_json::from_value(stored["diameter_per_iteration"].clone()).unwrap();
        assert_eq!(
            traced_metrics(page),
            diameters[1..],
            "the replay is the stored run"
        );
    }
    let one = swarm_hh(&[
        "rendezvous",
        "--trace-runs",
        "1",
        "--out",
        out.join("x").to_str().unwrap(),
    ]);
    assert_eq!(one.status.code(), Some(2), "--trace-runs without --runs");
    std::fs::remove_dir_all(out).unwrap();
}
