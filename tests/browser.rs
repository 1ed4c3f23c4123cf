//! The HTML pages in a real browser (headless Chromium): the script runs without errors, the
//! scene is drawn with the robot where the trace says, the controls change the frame, and the
//! batch report sorts and replays. Skips with a message only when no Chromium is found outside
//! CI; in CI (`CI` set) a missing Chromium fails.

use crate::common::map_path;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hybridnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hybridnav")).args(args).output().expect("binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hybridnav-browser-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Chromium, from `HYBRIDNAV_CHROMIUM` or the usual names on PATH.
fn chromium() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("HYBRIDNAV_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser", "google-chrome"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

fn browser_or_skip(test: &str) -> Option<PathBuf> {
    let found = chromium();
    if found.is_none() {
        assert!(std::env::var_os("CI").is_none(), "{test}: CI must have Chromium (.ci/run installs it)");
        eprintln!("{test}: skipped, no Chromium found (apt-get install chromium)");
    }
    found
}

/// Chromium headless with a fresh profile and no background traffic.
fn headless(browser: &Path, profile: &Path) -> Command {
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--force-device-scale-factor=1",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    cmd
}

/// The page's DOM after its script ran.
fn dump_dom(browser: &Path, dir: &Path, url: &str) -> String {
    let out = headless(browser, &dir.join("profile-dom"))
        .args(["--virtual-time-budget=5000", "--window-size=900,1600", "--dump-dom", url])
        .output()
        .expect("chromium runs");
    assert!(out.status.success(), "chromium: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A screenshot of the page, decoded to RGBA.
fn screenshot(browser: &Path, dir: &Path, url: &str, name: &str) -> (u32, u32, Vec<u8>) {
    let file = dir.join(name);
    let out = headless(browser, &dir.join("profile-shot"))
        .args(["--virtual-time-budget=5000", "--window-size=900,1600"])
        .arg(format!("--screenshot={}", file.display()))
        .arg(url)
        .output()
        .expect("chromium runs");
    assert!(out.status.success() && file.exists(), "chromium: {}", String::from_utf8_lossy(&out.stderr));
    let decoder = png::Decoder::new(std::fs::File::open(&file).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let rgba: Vec<u8> = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2], if channels == 4 { p[3] } else { 255 }])
        .collect();
    (info.width, info.height, rgba)
}

/// The value of `data-NAME="…"` on the first element that has it.
fn attribute<'a>(dom: &'a str, name: &str) -> Option<&'a str> {
    let key = format!("data-{name}=\"");
    let at = dom.find(&key)? + key.len();
    Some(&dom[at..at + dom[at..].find('"')?])
}

fn pair(text: &str) -> (f64, f64) {
    let (a, b) = text.split_once(',').expect("x,y");
    (a.parse().unwrap(), b.parse().unwrap())
}

/// The centroid of the robot's magenta pixels.
fn magenta((w, _, rgba): &(u32, u32, Vec<u8>)) -> Option<(f64, f64)> {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for (i, p) in rgba.chunks(4).enumerate() {
        if p[0] > 240 && p[1] < 20 && p[2] > 240 {
            sx += (i as u32 % w) as f64;
            sy += (i as u32 / w) as f64;
            n += 1.0;
        }
    }
    (n > 20.0).then(|| (sx / n, sy / n))
}

fn file_url(path: &Path) -> String {
    format!("file://{}", path.display())
}

/// `run --html` on cluttered-room: the script runs without errors, every control (buttons,
/// slider, keys, speed, the minimum-clearance link, a click on a plot, play/pause) changes the
/// frame through real DOM events, and a 5 s frame shows the robot where the trace puts it.
#[test]
fn replay_page_runs_draws_the_robot_where_the_trace_says_and_its_controls_work() {
    let Some(browser) = browser_or_skip("replay page") else { return };
    let dir = scratch("replay");
    let html = dir.join("room.html");
    let trace = dir.join("room.csv");
    let out = hybridnav(&[
        "run",
        map_path("cluttered-room.ron").to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(!page.contains("http://") && !page.contains("https://"), "the page names no network address");

    let dom = dump_dom(&browser, &dir, &format!("{}#selftest", file_url(&html)));
    assert_eq!(attribute(&dom, "ready"), Some("1"), "the script ran to its end");
    assert_eq!(attribute(&dom, "error"), None, "a script error: {:?}", attribute(&dom, "error"));
    assert_eq!(attribute(&dom, "selftest"), Some("pass"));

    // The frame at t = 5 s: its robot is the trace's, and the screenshot has it there.
    let url = format!("{}#t=5", file_url(&html));
    let dom = dump_dom(&browser, &dir, &url);
    assert_eq!(attribute(&dom, "time"), Some("5.0000"));
    let (wx, wy) = pair(attribute(&dom, "robot-world").unwrap());
    let row = std::fs::read_to_string(&trace).unwrap().lines().find(|l| l.starts_with("5.0000,")).unwrap().to_owned();
    let cols: Vec<f64> = row.split(',').skip(1).take(2).map(|v| v.parse().unwrap()).collect();
    assert!((wx - cols[0]).abs() < 1e-4 && (wy - cols[1]).abs() < 1e-4, "page ({wx}, {wy}) vs trace {row}");
    let (px, py) = pair(attribute(&dom, "robot-px").unwrap());
    let (ox, oy) = pair(attribute(&dom, "scene-rect").unwrap());
    let shot = screenshot(&browser, &dir, &url, "t5.png");
    let lit = shot.2.chunks(4).filter(|p| p[0] < 200 || p[1] < 200 || p[2] < 200).count();
    assert!(lit > 10_000, "the page is drawn ({lit} non-white pixels)");
    let (mx, my) = magenta(&shot).expect("the robot is drawn");
    assert!(
        (mx - (ox + px)).abs() < 3.0 && (my - (oy + py)).abs() < 3.0,
        "robot at ({mx}, {my}), expected ({}, {})",
        ox + px,
        oy + py
    );

    // Another time, another picture: the robot has moved.
    let later = screenshot(&browser, &dir, &format!("{}#t=12", file_url(&html)), "t12.png");
    let (lx, ly) = magenta(&later).expect("the robot is drawn");
    assert!((lx - mx).hypot(ly - my) > 20.0, "the robot moved between 5 s and 12 s");
}

/// `stress --html` on the shipped BARN worlds: the report lists every episode, sorts by a
/// column, and replays the failing world in the same page.
#[test]
fn report_page_sorts_and_replays_a_failure() {
    let Some(browser) = browser_or_skip("report page") else { return };
    let dir = scratch("report");
    let html = dir.join("barn.html");
    // Without the boundary escape, world 58 fails: a failure to replay.
    let config = dir.join("no-escape.ron");
    std::fs::write(&config, "(extensions: (boundary_escape: (enabled: false)))").unwrap();
    let barn = map_path("barn");
    let out = hybridnav(&[
        "stress",
        barn.to_str().unwrap(),
        "--config",
        config.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.code().is_some_and(|c| c <= 1), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let episodes = report["episodes"].as_array().unwrap();
    let failing: Vec<u64> = episodes
        .iter()
        .filter(|e| e["outcome"] != "reached" || e["verdict"] == "collision")
        .map(|e| e["index"].as_u64().unwrap())
        .collect();
    assert!(!failing.is_empty(), "barn-58 fails without guidance and escape");
    let shortest = episodes
        .iter()
        .min_by(|a, b| a["path_length_m"].as_f64().unwrap().total_cmp(&b["path_length_m"].as_f64().unwrap()))
        .unwrap()["index"]
        .as_u64()
        .unwrap();

    let url = format!("{}#sort=path_length_m&replay={}&t=10", file_url(&html), failing[0]);
    let dom = dump_dom(&browser, &dir, &url);
    assert_eq!(attribute(&dom, "ready"), Some("1"));
    assert_eq!(attribute(&dom, "error"), None, "a script error: {:?}", attribute(&dom, "error"));
    assert_eq!(dom.matches("<tr data-index=").count(), episodes.len(), "one row per episode");
    assert_eq!(attribute(&dom, "sorted-by"), Some("path_length_m:up"));
    assert_eq!(attribute(&dom, "first-row"), Some(shortest.to_string().as_str()));
    assert_eq!(attribute(&dom, "replaying"), Some(failing[0].to_string().as_str()));
    assert_eq!(attribute(&dom, "time"), Some("10.0000"), "the failure's replay scrubbed to 10 s");

    // A replay opened a second time in the page still passes the controls' self-check.
    let dom = dump_dom(&browser, &dir, &format!("{}#replay={}&selftest", file_url(&html), failing[0]));
    assert_eq!(attribute(&dom, "error"), None, "a script error: {:?}", attribute(&dom, "error"));
    assert_eq!(attribute(&dom, "selftest"), Some("pass"));
}

/// A 120 s episode's replay stays under 2 MB.
#[test]
fn a_120_s_replay_is_under_2_mb() {
    let dir = scratch("size");
    let cfg = dir.join("long.ron");
    std::fs::write(&cfg, "(episode: (stuck_window: 1000.0))").unwrap();
    let html = dir.join("long.html");
    // A target walled in by twelve obstacles: the robot circles outside for the whole 120 s.
    let ring: Vec<String> = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 12.0;
            format!("(x: {}, y: {}, radius: 0.02)", 0.6 + 0.15 * a.cos(), 0.5 + 0.15 * a.sin())
        })
        .collect();
    let map = dir.join("ring.ron");
    std::fs::write(
        &map,
        format!("(start: (x: 0.0, y: 0.0, heading: 0.0), target: (x: 0.6, y: 0.5), obstacles: [{}])", ring.join(", ")),
    )
    .unwrap();
    let out = hybridnav(&[
        "run",
        map.to_str().unwrap(),
        "--config",
        cfg.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
        "--json",
    ]);
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["outcome"], "timeout");
    assert_eq!(report["steps"], 12_000);
    let size = std::fs::metadata(&html).unwrap().len();
    assert!(size < 2_000_000, "{size} bytes");
}

/// `run --gif`: an animated GIF whose frames show the robot moving.
#[test]
fn gif_animates_the_run() {
    let dir = scratch("gif");
    let gif = dir.join("room.gif");
    let out = hybridnav(&["run", map_path("cluttered-room.ron").to_str().unwrap(), "--gif", gif.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    let (w, h) = (decoder.width() as u32, decoder.height() as u32);
    let mut robots = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!((frame.width as u32, frame.height as u32), (w, h));
        robots.push(magenta(&(w, h, frame.buffer.to_vec())).expect("every frame shows the robot"));
    }
    assert_eq!(robots.len(), 80);
    let (first, last) = (robots[0], robots[robots.len() - 1]);
    assert!((first.0 - last.0).hypot(first.1 - last.1) > 100.0, "the robot crosses the picture: {first:?} → {last:?}");
}

/// The `falsify --html` page loads without a script error, lists the failures it kept, each with
/// a replay that opens, and carries the search curve.
#[test]
fn falsify_page_lists_and_replays_what_the_search_found() {
    let Some(browser) = browser_or_skip("falsify page") else { return };
    let dir = scratch("falsify");
    let map = dir.join("base.ron");
    let out = hybridnav(&["gen", "--seed", "10417302387917868542", "-o", map.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let html = dir.join("search.html");
    let out = hybridnav(&[
        "falsify",
        map.to_str().unwrap(),
        "--preset",
        "paper",
        "--budget",
        "100",
        "--keep",
        "4",
        "--html",
        html.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let best = report["best"]["episode"]["index"].as_u64().unwrap();
    let dom = dump_dom(&browser, &dir, &format!("{}#replay={best}", file_url(&html)));
    assert_eq!(attribute(&dom, "ready"), Some("1"));
    assert_eq!(attribute(&dom, "error"), None, "a script error: {:?}", attribute(&dom, "error"));
    assert_eq!(dom.matches("<tr data-index=").count(), 4, "the four failures kept");
    assert_eq!(attribute(&dom, "replaying"), Some(best.to_string().as_str()), "the best failure's replay opened");
    assert!(dom.contains("id=\"hn-curve\"") && dom.contains("lowest so far"), "the search curve");
}
