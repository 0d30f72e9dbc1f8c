//! End to end in a real browser: serves the Trunk-built site (`dist/`) on loopback, drives
//! headless Chromium through ChromeDriver (WebDriver), waits for the learned policy to
//! load, presses Plan, checks that routes are drawn and metrics shown, exports the plan and
//! validates the downloaded GeoJSON, then plans with every planner the page offers, the
//! learned ones included. A second run serves the site without the policy's files and
//! checks that the page says so and that a learned choice still plans, with `kc+ls`. A
//! third plans the paper's U8-R160 in the page's planning worker, records its planning
//! time and checks that the page's thread stays free meanwhile, then cancels a plan. A
//! fourth is a whole field campaign (five regions drawn, four drones, watch, export,
//! reload); a fifth the optional tile background, served by the test's own server; a
//! sixth imports a GeoJSON survey and a broken file through the file input; a seventh
//! plans a campaign of sorties in the worker and flies, downloads and checks each sortie.
//! Run by `cargo xtask test`, which builds the site first.

// Tests may be long: `too_many_lines` (clippy.toml) binds the crates' own code.
#![allow(clippy::too_many_lines)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};
use base64::Engine;
use serde_json::{json, Value};

const ELEMENT_KEY: &str = "element-6066-11e4-a52e-4f735466cecf";

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript",
        Some("wasm") => "application/wasm",
        Some("css") => "text/css",
        Some("json") | Some("geojson") => "application/json",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => "application/octet-stream",
    }
}

/// The learned policy's files in the built site, which the page fetches at start.
const POLICY_FILES: &[&str] = &[
    "assets/policy/encoder.onnx",
    "assets/policy/decoder.onnx",
    "assets/policy/mapdp/encoder.onnx",
    "assets/policy/mapdp/decoder.onnx",
    "assets/policy/mapdp/levels.onnx",
    "assets/policy/camp/encoder.onnx",
    "assets/policy/camp/decoder.onnx",
    "assets/policy/camp/levels.onnx",
];

/// How the server answers for [`POLICY_FILES`].
#[derive(Debug, Clone, Copy)]
enum PolicyFiles {
    /// Served after a pause, so the page is seen while its policy loads.
    Delayed(Duration),
    /// Answered 404, as if the site had been deployed without them.
    Missing,
    /// Served as bytes that are not ONNX.
    Malformed,
}

/// Requests for map tiles (`/tiles/...`) that any server of this test binary answered.
static TILE_REQUESTS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// The tile every `/tiles/{z}/{x}/{y}.png` request gets: a 1 × 1 green PNG.
const TILE_PNG: &str =
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR4nGPIWuEPAALhAWKq0d/kAAAAAElFTkSuQmCC";

/// A static file server for `dist/` on an ephemeral loopback port, in a background thread.
/// It also serves map tiles under `/tiles/`, counting the requests.
fn serve(dist: PathBuf, policy: PolicyFiles) -> Result<u16> {
    let listener = TcpListener::bind("127.0.0.1:0")?;
    let port = listener.local_addr()?.port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let dist = dist.clone();
            std::thread::spawn(move || {
                let _ = answer(stream, &dist, policy);
            });
        }
    });
    Ok(port)
}

fn answer(mut stream: TcpStream, dist: &Path, policy: PolicyFiles) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    loop {
        let mut header = String::new();
        if reader.read_line(&mut header)? == 0 || header == "\r\n" {
            break;
        }
    }
    let path = request.split_whitespace().nth(1).unwrap_or("/");
    let path = path.split('?').next().unwrap_or("/");
    let rel = path.trim_start_matches('/');
    let file = if rel.is_empty() || rel.contains("..") {
        dist.join("index.html")
    } else {
        dist.join(rel)
    };
    if rel.starts_with("tiles/") {
        TILE_REQUESTS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        let png = base64::engine::general_purpose::STANDARD
            .decode(TILE_PNG)
            .unwrap_or_default();
        write!(
            stream,
            "HTTP/1.1 200 OK\r\nContent-Type: image/png\r\nAccess-Control-Allow-Origin: *\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
            png.len()
        )?;
        return stream.write_all(&png);
    }
    let body = match policy {
        _ if !POLICY_FILES.contains(&rel) => std::fs::read(&file),
        PolicyFiles::Delayed(pause) => {
            std::thread::sleep(pause);
            std::fs::read(&file)
        }
        PolicyFiles::Missing => Err(std::io::ErrorKind::NotFound.into()),
        PolicyFiles::Malformed => Ok(b"<!doctype html><title>not a policy</title>".to_vec()),
    };
    match body {
        Ok(body) => {
            write!(
                stream,
                "HTTP/1.1 200 OK\r\nContent-Type: {}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                content_type(&file),
                body.len()
            )?;
            stream.write_all(&body)
        }
        Err(_) => stream
            .write_all(b"HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"),
    }
}

/// A ChromeDriver process and one WebDriver session, ended on drop.
struct Browser {
    driver: Child,
    base: String,
    session: String,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = ureq::delete(&format!("{}/session/{}", self.base, self.session)).call();
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn free_port() -> Result<u16> {
    Ok(TcpListener::bind("127.0.0.1:0")?.local_addr()?.port())
}

fn post(url: &str, body: Value) -> Result<Value> {
    let mut resp = ureq::post(url)
        .config()
        .http_status_as_error(false)
        .build()
        .send_json(&body)
        .with_context(|| format!("POST {url}"))?;
    let status = resp.status();
    let v: Value = resp.body_mut().read_json()?;
    if !status.is_success() {
        bail!("POST {url}: {status}: {}", v["value"]["message"]);
    }
    Ok(v["value"].clone())
}

fn get(url: &str) -> Result<Value> {
    let mut resp = ureq::get(url)
        .config()
        .http_status_as_error(false)
        .build()
        .call()
        .with_context(|| format!("GET {url}"))?;
    let status = resp.status();
    let v: Value = resp.body_mut().read_json()?;
    if !status.is_success() {
        bail!("GET {url}: {status}: {}", v["value"]["message"]);
    }
    Ok(v["value"].clone())
}

impl Browser {
    fn start(downloads: &Path) -> Result<Browser> {
        let chromedriver =
            std::env::var("CHROMEDRIVER").unwrap_or_else(|_| "/usr/bin/chromedriver".into());
        let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
        let port = free_port()?;
        let driver = Command::new(&chromedriver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .with_context(|| format!("starting {chromedriver}"))?;
        let base = format!("http://127.0.0.1:{port}");
        let deadline = Instant::now() + Duration::from_secs(20);
        while get(&format!("{base}/status")).is_err() {
            if Instant::now() > deadline {
                bail!("chromedriver did not answer on {base}");
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let profile = downloads.join("profile");
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium,
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                         "--disable-background-networking", "--disable-component-update", "--disable-sync",
                         "--no-first-run", "--window-size=1280,960",
                         format!("--user-data-dir={}", profile.display())],
                "prefs": {"download.default_directory": downloads.display().to_string(),
                          "download.prompt_for_download": false}
            }
        }}});
        let mut browser = Browser {
            driver,
            base: base.clone(),
            session: String::new(),
        };
        let created = post(&format!("{base}/session"), caps)?;
        browser.session = created["sessionId"]
            .as_str()
            .ok_or_else(|| anyhow!("no session id in {created}"))?
            .to_string();
        // Headless Chromium saves downloads only where told through DevTools.
        let _ = browser.cmd(
            "goog/cdp/execute",
            json!({"cmd": "Browser.setDownloadBehavior",
                   "params": {"behavior": "allow", "downloadPath": downloads.display().to_string()}}),
        );
        Ok(browser)
    }

    fn cmd(&self, path: &str, body: Value) -> Result<Value> {
        post(
            &format!("{}/session/{}/{path}", self.base, self.session),
            body,
        )
    }

    fn goto(&self, url: &str) -> Result<()> {
        self.cmd("url", json!({"url": url})).map(|_| ())
    }

    fn find(&self, css: &str) -> Result<String> {
        let v = self.cmd("element", json!({"using": "css selector", "value": css}))?;
        v[ELEMENT_KEY]
            .as_str()
            .map(str::to_string)
            .ok_or_else(|| anyhow!("no element for {css}"))
    }

    fn wait_for(&self, css: &str, timeout: Duration) -> Result<String> {
        let deadline = Instant::now() + timeout;
        loop {
            match self.find(css) {
                Ok(e) => return Ok(e),
                Err(e) if Instant::now() > deadline => {
                    return Err(e.context(format!("waiting for {css}")))
                }
                Err(_) => std::thread::sleep(Duration::from_millis(100)),
            }
        }
    }

    fn click(&self, element: &str) -> Result<()> {
        self.cmd(&format!("element/{element}/click"), json!({}))
            .map(|_| ())
    }

    fn attribute(&self, element: &str, name: &str) -> Result<Option<String>> {
        let v = get(&format!(
            "{}/session/{}/element/{element}/attribute/{name}",
            self.base, self.session
        ))?;
        Ok(v.as_str().map(str::to_string))
    }

    fn script(&self, js: &str) -> Result<Value> {
        self.cmd("execute/sync", json!({"script": js, "args": []}))
    }

    fn screenshot(&self, path: &Path) -> Result<()> {
        let v = get(&format!(
            "{}/session/{}/screenshot",
            self.base, self.session
        ))?;
        let png = base64::engine::general_purpose::STANDARD.decode(v.as_str().unwrap_or(""))?;
        std::fs::write(path, png)?;
        Ok(())
    }

    /// Clicks (or, with `double` on the last point, double-clicks) the canvas at each of
    /// `points`, given in CSS pixels from its centre, through WebDriver's pointer actions:
    /// the page sees real pointer, mouse and dblclick events.
    fn click_canvas_at(&self, canvas: &str, points: &[(i64, i64)], double: bool) -> Result<()> {
        let origin = json!({ ELEMENT_KEY: canvas });
        let mut actions = Vec::new();
        for (k, &(x, y)) in points.iter().enumerate() {
            actions.push(
                json!({"type": "pointerMove", "duration": 50, "origin": origin, "x": x, "y": y}),
            );
            let clicks = if double && k + 1 == points.len() {
                2
            } else {
                1
            };
            for _ in 0..clicks {
                actions.push(json!({"type": "pointerDown", "button": 0}));
                actions.push(json!({"type": "pointerUp", "button": 0}));
            }
            actions.push(json!({"type": "pause", "duration": 350}));
        }
        self.pointer_actions(json!(actions))
    }

    /// Performs one mouse's WebDriver pointer `actions` (a JSON array).
    fn pointer_actions(&self, actions: Value) -> Result<()> {
        self.cmd(
            "actions",
            json!({"actions": [{"type": "pointer", "id": "mouse",
                                "parameters": {"pointerType": "mouse"}, "actions": actions}]}),
        )
        .map(|_| ())
    }

    /// Drags on the canvas from `from` to `to` (CSS pixels from its centre) with the
    /// mouse button held, as the rectangle and circle tools are used.
    fn drag_canvas(&self, canvas: &str, from: (i64, i64), to: (i64, i64)) -> Result<()> {
        let origin = json!({ ELEMENT_KEY: canvas });
        let actions = json!([
            {"type": "pointerMove", "duration": 50, "origin": origin, "x": from.0, "y": from.1},
            {"type": "pointerDown", "button": 0},
            {"type": "pointerMove", "duration": 150, "origin": origin, "x": (from.0 + to.0) / 2, "y": (from.1 + to.1) / 2},
            {"type": "pointerMove", "duration": 150, "origin": origin, "x": to.0, "y": to.1},
            {"type": "pointerUp", "button": 0},
            {"type": "pause", "duration": 350},
        ]);
        self.pointer_actions(json!(actions))
    }

    /// Waits until `element`'s whole-number attribute `name` is `want`.
    fn wait_for_number(&self, element: &str, name: &str, want: usize, what: &str) -> Result<()> {
        let deadline = Instant::now() + Duration::from_secs(10);
        while self.number_attribute(element, name)? != Some(want) {
            if Instant::now() > deadline {
                bail!(
                    "{what}: {name} is {:?}, not {want}; status {:?}",
                    self.attribute(element, name)?,
                    self.status()?
                );
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        Ok(())
    }

    /// The text of the element `css` finds.
    fn text(&self, css: &str) -> Result<String> {
        let text = self.script(&format!("return document.querySelector({css:?}).innerText"))?;
        Ok(text.as_str().unwrap_or_default().to_string())
    }

    /// A whole-number attribute of `element` (missing or empty: `None`).
    fn number_attribute(&self, element: &str, name: &str) -> Result<Option<usize>> {
        match self.attribute(element, name)?.as_deref() {
            None | Some("") => Ok(None),
            Some(v) => Ok(Some(v.parse()?)),
        }
    }

    /// Sets a form control's value as typing would: an `input` event, then `change`.
    fn set_value(&self, css: &str, value: &str) -> Result<()> {
        self.script(&format!(
            "const e = document.querySelector({css:?}); e.value = {value:?}; e.dispatchEvent(new Event('input', {{bubbles: true}})); e.dispatchEvent(new Event('change', {{bubbles: true}}));"
        ))
        .map(|_| ())
    }

    /// The status line's text.
    fn status(&self) -> Result<String> {
        let text = self.script("return document.getElementById('status').innerText")?;
        Ok(text.as_str().unwrap_or_default().to_string())
    }

    /// Waits until the page's learned policy is in `state` (`loaded` or `failed`), and
    /// fails early if it settles otherwise.
    fn wait_for_policy(&self, state: &str, timeout: Duration) -> Result<()> {
        let deadline = Instant::now() + timeout;
        loop {
            let status = self.find("#status")?;
            match self.attribute(&status, "data-policy")?.as_deref() {
                Some(got) if got == state => return Ok(()),
                Some("loading") | None if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(100))
                }
                got => bail!(
                    "the policy is {got:?}, expected {state:?}: status {:?}",
                    self.status()?
                ),
            }
        }
    }

    /// Chooses `choice` (e.g. `U8-R160`, `empty`) in the scenario chooser as a user would.
    fn load_scenario(&self, choice: &str) -> Result<()> {
        self.script(&format!(
            "const s = document.getElementById('scenario'); s.value = {choice:?}; s.dispatchEvent(new Event('change', {{bubbles: true}}));"
        ))
        .map(|_| ())
    }

    /// Chooses `planner` in the select as a user would (a `change` event).
    fn choose_planner(&self, planner: &str) -> Result<()> {
        self.script(&format!(
            "const s = document.getElementById('planner'); s.value = {planner:?}; s.dispatchEvent(new Event('change', {{bubbles: true}}));"
        ))
        .map(|_| ())
    }

    /// Presses Plan and waits for the status line to start with `Planned with <ran> `;
    /// returns the line.
    fn plan(&self, ran: &str, timeout: Duration) -> Result<String> {
        self.click(&self.find("#plan-button")?)?;
        let done = format!("Planned with {ran} ");
        let deadline = Instant::now() + timeout;
        loop {
            let status = self.status()?;
            if status.starts_with(&done) {
                return Ok(status);
            }
            if Instant::now() > deadline {
                bail!("planning with {ran} did not finish: status {status:?}");
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Types `text` into the "think for" field as a user would (a `change` event).
    fn set_think_for(&self, text: &str) -> Result<()> {
        self.script(&format!(
            "const t = document.getElementById('think-for'); t.value = {text:?}; t.dispatchEvent(new Event('change', {{bubbles: true}}));"
        ))?;
        Ok(())
    }

    /// The objective the metrics table shows.
    fn objective(&self) -> Result<f64> {
        let objective = self.find("#metric-objective")?;
        Ok(self
            .attribute(&objective, "data-value")?
            .ok_or_else(|| anyhow!("#metric-objective has no data-value"))?
            .parse()?)
    }

    /// The number of routes the map says it drew.
    fn routes_drawn(&self) -> Result<usize> {
        let map = self.find("canvas#map")?;
        Ok(self
            .attribute(&map, "data-routes-drawn")?
            .unwrap_or_default()
            .parse()?)
    }
}

/// The Trunk-built site: `$SWARD_DIST` or the workspace's `dist/`.
fn built_site() -> Result<PathBuf> {
    let dist = std::env::var("SWARD_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../dist"));
    if !dist.join("index.html").exists() {
        bail!(
            "{} has no index.html: build the site first (cargo xtask test does)",
            dist.display()
        );
    }
    for file in POLICY_FILES {
        if !dist.join(file).exists() {
            bail!("{} has no {file}: rebuild the site", dist.display());
        }
    }
    Ok(dist)
}

/// A fresh `output/e2e/<test>` with its `downloads` folder (one per test, so tests may
/// run side by side).
fn output_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("output/e2e")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("downloads")).expect("output dir");
    dir
}

/// The first file with `extension` to appear in `dir` (Chromium names a download in
/// progress `.crdownload`, so one with its own extension has arrived).
fn wait_for_download(dir: &Path, extension: &str, timeout: Duration) -> Result<PathBuf> {
    let deadline = Instant::now() + timeout;
    loop {
        let found = std::fs::read_dir(dir)?
            .flatten()
            .map(|e| e.path())
            .find(|p| p.extension().is_some_and(|x| x == extension));
        if let Some(p) = found {
            return Ok(p);
        }
        if Instant::now() > deadline {
            bail!("no .{extension} file appeared in {}", dir.display());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// One test's page: its output folder, the site's address, and a browser on it.
struct Page {
    out: PathBuf,
    url: String,
    browser: Browser,
}

/// Serves the built site (the policy's files as `policy` says) and opens it in a fresh
/// browser whose downloads go to `output/e2e/<test>/downloads`; returns once the page
/// shows its Plan button.
fn open_page(test: &str, policy: PolicyFiles) -> Result<Page> {
    let dist = built_site()?;
    let out = output_dir(test);
    let port = serve(dist, policy)?;
    let browser = Browser::start(&out.join("downloads"))?;
    let url = format!("http://127.0.0.1:{port}/");
    browser.goto(&url)?;
    browser.wait_for("#plan-button", Duration::from_secs(60))?;
    Ok(Page { out, url, browser })
}

#[path = "../pinned.rs"]
mod pinned;

/// The shipped planning worker, the very file the page starts, plans every pinned
/// instance with every planner exactly as the native build does: each answer, turned into
/// a plan natively, is the pinned plan to the last bit of every metric (the learned
/// planners run tract's wasm32 kernels in it, the core's planners libm's arithmetic).
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn the_shipped_worker_plans_every_pinned_instance_as_natively() -> Result<()> {
    let Page { browser, .. } = open_page("worker-pinned", PolicyFiles::Delayed(Duration::ZERO))?;
    browser.script(
        "window.__answers = {};
         const worker = new Worker('sward-worker_loader.js');
         window.__worker_started = false;
         worker.onmessage = (event) => {
           const m = JSON.parse(event.data);
           if (m === 'Started') { window.__worker_started = true; }
           if (m.Planned) { window.__answers[m.Planned.id] = m.Planned.solved; }
           if (m.Failed) { window.__answers[m.Failed.id] = { error: m.Failed.error }; }
         };
         window.__pinned_worker = worker;",
    )?;
    // What is posted before the worker has installed its handler is lost: wait for it.
    let started = Instant::now();
    while browser.script("return window.__worker_started;")? != json!(true) {
        if started.elapsed() > Duration::from_secs(60) {
            bail!("the worker did not say it started");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let planners: Vec<&str> = sward_policy::planners::catalog()
        .iter()
        .map(|i| i.name)
        .collect();
    let mut asked = Vec::new();
    for (name, text, _) in pinned::INSTANCES {
        for planner in &planners {
            let id = asked.len() + 1;
            let message = json!({"Plan": {"id": id, "instance": text, "planner": planner}});
            browser.script(&format!(
                "window.__pinned_worker.postMessage({});",
                serde_json::to_string(&message.to_string())?
            ))?;
            asked.push((id, name, text, *planner));
        }
    }
    let deadline = Instant::now() + PLAN_TIMEOUT;
    let answers: Value = loop {
        let answers = browser.script("return window.__answers;")?;
        if answers.as_object().map_or(0, |a| a.len()) == asked.len() {
            break answers;
        }
        if Instant::now() > deadline {
            bail!("the worker answered {answers} of {} requests", asked.len());
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let mut differences = Vec::new();
    for (id, name, text, planner) in asked {
        let answer = &answers[id.to_string()];
        if let Some(error) = answer.get("error") {
            differences.push(format!("{planner} on {name}: {error}"));
            continue;
        }
        if answer["planner"] != planner {
            differences.push(format!("{planner} on {name}: {} ran", answer["planner"]));
            continue;
        }
        let solution: sward_core::planner::Solution =
            serde_json::from_value(answer["solution"].clone())?;
        let instance = sward_core::Instance::from_json(text)?.instance;
        let problem = sward_core::Problem::new(&instance);
        let plan = pinned::routes_and_metrics(sward_core::planner::to_plan(
            &problem, planner, &solution, 0.0,
        ));
        if pinned::expected(&instance.name, planner).as_ref() != Some(&plan) {
            differences.push(format!(
                "{planner} on {name}: the worker's plan is not the pinned one"
            ));
        }
    }
    eprintln!(
        "e2e: the shipped worker planned {} pinned requests, {} differ",
        answers.as_object().map_or(0, |a| a.len()),
        differences.len()
    );
    assert!(differences.is_empty(), "{}", differences.join("\n"));
    Ok(())
}

/// Planning in the browser can be slow: the learned planners run tract in wasm32.
const PLAN_TIMEOUT: Duration = Duration::from_secs(300);

/// The walking skeleton end to end: the page loads its embedded scenario and the learned
/// policy, Plan draws one route per flying UAV and shows the metrics, Export downloads
/// valid GeoJSON, and every planner of `sward solve`, learned ones included, plans there.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn plan_and_export_in_headless_chromium() -> Result<()> {
    let Page { out, browser, .. } =
        open_page("site", PolicyFiles::Delayed(Duration::from_secs(4)))?;
    let downloads = out.join("downloads");
    let plan_button = browser.find("#plan-button")?;
    let map = browser.find("canvas#map")?;
    assert_eq!(
        browser.attribute(&map, "data-routes-drawn")?.as_deref(),
        Some("0")
    );
    // The policy's files come late: until they are in, the learned planners cannot be
    // chosen and say why, while the core's plan as usual (below).
    let learned = browser.script(
        "return Array.from(document.querySelectorAll('#planner option[data-learned=true]')).map(o => [o.value, o.disabled, o.innerText])",
    )?;
    let learned: Vec<(String, bool, String)> = serde_json::from_value(learned)?;
    assert_eq!(
        learned
            .iter()
            .map(|(name, ..)| name.as_str())
            .collect::<Vec<_>>(),
        learned_planners()
    );
    let status = browser.find("#status")?;
    assert_eq!(
        browser.attribute(&status, "data-policy")?.as_deref(),
        Some("loading")
    );
    for (name, disabled, label) in &learned {
        assert!(
            *disabled && label.contains("loading"),
            "{name} while the policy loads: disabled {disabled}, label {label:?}"
        );
    }
    browser.screenshot(&out.join("loaded.png"))?;
    let chosen = browser.script("return document.getElementById('planner').value")?;
    assert_eq!(chosen, "best", "a fresh page plans with best");
    // "Think for": a fresh page lets the searching planners think for a second, and the
    // field is off for a planner that does not search.
    let think_for = browser.find("#think-for")?;
    assert_eq!(
        browser.script("return document.getElementById('think-for').value")?,
        "1"
    );
    assert_eq!(browser.attribute(&think_for, "disabled")?, None);

    browser.choose_planner("greedy")?;
    assert!(browser.attribute(&think_for, "disabled")?.is_some());
    browser.click(&plan_button)?;
    let objective = browser.wait_for("#metric-objective", Duration::from_secs(30))?;
    let value: f64 = browser
        .attribute(&objective, "data-value")?
        .ok_or_else(|| anyhow!("#metric-objective has no data-value"))?
        .parse()?;
    assert!(value > 0.0, "objective {value}");
    let routes = browser.routes_drawn()?;
    assert!(routes >= 1, "no route drawn");
    let metrics_text = browser.script("return document.getElementById('metrics').innerText")?;
    assert!(
        metrics_text
            .as_str()
            .is_some_and(|t| t.to_lowercase().contains("objective")),
        "metrics table: {metrics_text}"
    );
    browser.screenshot(&out.join("planned.png"))?;

    let export = browser.find("#export-button")?;
    browser.click(&export)?;
    let file = wait_for_download(&downloads, "geojson", Duration::from_secs(20))?;
    // The file may still be flushing: wait until its size matches what the page reports.
    let expected: usize = {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(v) = browser.attribute(&export, "data-exported-bytes")? {
                break v.parse()?;
            }
            if Instant::now() > deadline {
                bail!("#export-button has no data-exported-bytes");
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    };
    let mut text = String::new();
    let deadline = Instant::now() + Duration::from_secs(10);
    while text.len() != expected && Instant::now() < deadline {
        text.clear();
        std::fs::File::open(&file)?.read_to_string(&mut text)?;
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(text.len(), expected, "downloaded bytes");
    let exported = text.clone();
    check_downloaded_missions(&browser, &downloads, &out)?;
    let loading = Instant::now();
    browser.wait_for_policy("loaded", Duration::from_secs(120))?;
    eprintln!(
        "e2e: the learned policy was in {:.1} s after the export",
        loading.elapsed().as_secs_f64()
    );
    // Every planner of `sward solve` is reachable from the page's planner choice.
    let planners = browser.script(
        "return Array.from(document.querySelectorAll('#planner option')).map(o => o.value)",
    )?;
    let planners: Vec<String> = serde_json::from_value(planners)?;
    for name in sward_policy::planners::catalog().iter().map(|i| i.name) {
        assert!(
            planners.iter().any(|p| p == name),
            "{name} is not in the page's planner list {planners:?}"
        );
    }
    let mut objectives = Vec::new();
    for name in &planners {
        browser.choose_planner(name)?;
        let status = browser.plan(name, PLAN_TIMEOUT)?;
        let v = browser.objective()?;
        assert!(v > 0.0, "{name}: objective {v}");
        assert!(browser.routes_drawn()? >= 1, "{name}: no route drawn");
        eprintln!("e2e: {status}");
        objectives.push((name.clone(), v));
    }
    eprintln!("e2e: objectives in the page: {objectives:?}");
    // A think-for the page refuses leaves the one in force; one it takes is how long
    // best plans (its search runs until the limit).
    browser.choose_planner("best")?;
    browser.set_think_for("-3")?;
    let refused = browser.status()?;
    assert!(
        refused.starts_with("Think for: \"-3\" is not"),
        "status: {refused:?}"
    );
    assert_eq!(
        browser.script("return document.getElementById('think-for').value")?,
        "1"
    );
    browser.set_think_for("0.5")?;
    let status = browser.plan("best", PLAN_TIMEOUT)?;
    let planning_ms = reported_planning_ms(&status)?;
    assert!(
        planning_ms >= 400.0,
        "best with 0.5 s to think planned in {planning_ms} ms: {status:?}"
    );
    // The demo's plan is some way below its Lagrangian bound: "Prove bound" tightens it.
    let proved = prove_bound(&browser, browser.objective()?)?;
    eprintln!("e2e: {proved}");
    browser.screenshot(&out.join("learned.png"))?;
    let text = exported;
    let summary =
        sward_tests::check_geojson(&text).map_err(|e| anyhow!("exported GeoJSON: {e}"))?;
    assert_eq!(summary.routes, routes, "one LineString per drawn route");
    assert!(summary.regions >= 60 && summary.stops >= routes);
    eprintln!(
        "e2e: objective {value}, {routes} routes, {} bytes of GeoJSON, screenshots in {}",
        text.len(),
        out.display()
    );
    Ok(())
}

/// "Download missions" with the waypoint format: the zip holds one `QGC WPL 110` file per
/// route drawn, and pymavlink (as ground stations and upload scripts) loads each.
fn check_downloaded_missions(browser: &Browser, downloads: &Path, out: &Path) -> Result<()> {
    browser.script(
        "const s = document.getElementById('missions-format'); s.value = 'wpl'; s.dispatchEvent(new Event('change', {bubbles: true}));",
    )?;
    let button = browser.find("#missions-button")?;
    browser.click(&button)?;
    let zip_path = wait_for_download(downloads, "zip", Duration::from_secs(20))?;
    let expected: usize = {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(v) = browser.attribute(&button, "data-missions-bytes")? {
                break v.parse()?;
            }
            if Instant::now() > deadline {
                bail!(
                    "#missions-button has no data-missions-bytes: {}",
                    browser.status()?
                );
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    };
    let deadline = Instant::now() + Duration::from_secs(10);
    while std::fs::metadata(&zip_path)?.len() as usize != expected && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(50));
    }
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&zip_path)?)?;
    assert_eq!(
        archive.len(),
        browser.routes_drawn()?,
        "one mission per route drawn"
    );
    for k in 0..archive.len() {
        let mut file = archive.by_index(k)?;
        let name = file.name().to_string();
        assert!(name.ends_with(".waypoints"), "{name}");
        let mut text = String::new();
        file.read_to_string(&mut text)?;
        assert!(text.starts_with("QGC WPL 110\n"), "{name}: {text}");
        let path = out.join(&name);
        std::fs::write(&path, &text)?;
        let loaded = Command::new("python3")
            .args(["-c", "import sys\nfrom pymavlink import mavwp\nw = mavwp.MAVWPLoader()\nprint(w.load(sys.argv[1]))"])
            .arg(&path)
            .output()
            .context("python3 runs (with pymavlink: cargo xtask install installs it)")?;
        let count = String::from_utf8_lossy(&loaded.stdout).trim().to_string();
        assert!(
            loaded.status.success() && count == (text.lines().count() - 1).to_string(),
            "pymavlink on {name}: {count:?} {}",
            String::from_utf8_lossy(&loaded.stderr)
        );
    }
    eprintln!("e2e: {}", browser.status()?);
    Ok(())
}

/// Waits until the download `path` has `expected` bytes (Chromium may still be writing
/// it), and returns them.
fn downloaded_bytes(path: &Path, expected: usize) -> Result<Vec<u8>> {
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let bytes = std::fs::read(path)?;
        if bytes.len() == expected {
            return Ok(bytes);
        }
        if Instant::now() > deadline {
            bail!(
                "{} has {} bytes, not {expected}",
                path.display(),
                bytes.len()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Waits for `element`'s whole-number attribute `name` to be set, and returns it.
fn wait_for_attribute(browser: &Browser, element: &str, name: &str) -> Result<usize> {
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        if let Some(v) = browser.number_attribute(element, name)? {
            return Ok(v);
        }
        if Instant::now() > deadline {
            bail!("no {name}: status {:?}", browser.status()?);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// "Plan campaign" on the demo, in the planning worker, with `kc+ls` thinking 0.3 s a
/// sortie and 5 minutes between sorties: it plans sorties until every eligible circle is
/// restored, and the campaign panel shows one tab per sortie. Each tab puts its sortie on
/// the map and in the metrics (the objective its tab says). Sortie 2's missions download
/// as a zip named after it, and pymavlink loads each file. The campaign's own file,
/// checked by the core's evaluator against the demo with the page's fleet, is feasible
/// sortie by sortie, with the totals the page shows, and every sortie's missions come in
/// one zip, a folder a sortie. An edit then drops the campaign.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn a_campaign_is_planned_in_the_worker_and_flown_sortie_by_sortie() -> Result<()> {
    let Page { out, browser, .. } = open_page("campaign-sorties", PolicyFiles::Missing)?;
    let downloads = out.join("downloads");
    // The policy's failure says so on the status line: let it, before the checks of it.
    browser.wait_for_policy("failed", Duration::from_secs(60))?;
    let fleet: usize = browser
        .script("return document.getElementById('uav-count').value")?
        .as_str()
        .unwrap_or_default()
        .parse()?;
    browser.choose_planner("kc+ls")?;
    browser.set_think_for("0.3")?;
    browser.set_value("#turnaround", "5")?;
    assert_eq!(
        browser.status()?,
        "Campaigns now take 5 min 00 s between sorties."
    );
    browser.set_value("#turnaround", "-2")?;
    assert!(
        browser.status()?.starts_with("Turnaround: \"-2\" is not"),
        "{}",
        browser.status()?
    );
    browser.click(&browser.find("#campaign-button")?)?;
    let deadline = Instant::now() + Duration::from_secs(120);
    let summary = loop {
        let status = browser.status()?;
        if status.starts_with("Campaign of ") {
            break status;
        }
        if Instant::now() > deadline {
            bail!("the campaign did not finish: status {status:?}");
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    eprintln!("e2e: {summary}");
    assert!(
        summary.contains("every eligible circle restored"),
        "{summary}"
    );
    let panel = browser.find("#campaign")?;
    let sorties = wait_for_attribute(&browser, &panel, "data-sorties")?;
    assert!(sorties >= 2, "{sorties} sorties");
    let circles = browser.number_attribute(&panel, "data-circles")?;
    assert_eq!(circles, browser.number_attribute(&panel, "data-eligible")?);
    assert_eq!(
        browser.attribute(&panel, "data-feasible")?.as_deref(),
        Some("true")
    );
    let makespan_s: f64 = browser
        .attribute(&panel, "data-makespan-s")?
        .unwrap_or_default()
        .parse()?;
    let mut shown_circles = 0;
    for k in (1..=sorties).rev() {
        browser.click(&browser.find(&format!("#sortie-{k}"))?)?;
        // The tabs are drawn again with the new selection.
        let tab = browser.find(&format!("#sortie-{k}"))?;
        let status = browser.status()?;
        assert!(
            status.starts_with(&format!("Sortie {k} of {sorties}, planned with kc+ls in ")),
            "{status}"
        );
        assert_eq!(
            browser.attribute(&tab, "aria-selected")?.as_deref(),
            Some("true")
        );
        let want: f64 = browser
            .attribute(&tab, "data-objective")?
            .unwrap_or_default()
            .parse()?;
        let got = browser.objective()?;
        assert!(
            (got - want).abs() <= 1e-6 * want.max(1.0),
            "sortie {k}: {got} against {want}"
        );
        assert!(browser.routes_drawn()? >= 1, "sortie {k}: no route drawn");
        shown_circles += browser.number_attribute(&tab, "data-circles")?.unwrap_or(0);
        if k == 2 {
            browser.screenshot(&out.join("sortie2.png"))?;
        }
    }
    assert_eq!(Some(shown_circles), circles);
    // The tabs went from the last to the first: show sortie 2 and fly it.
    browser.click(&browser.find("#sortie-2")?)?;
    check_downloaded_missions(&browser, &downloads, &out)?;
    let zip = wait_for_download(&downloads, "zip", Duration::from_secs(5))?;
    let zip_name = zip
        .file_name()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned();
    assert!(zip_name.contains("-sortie2-"), "{zip_name}");

    let export = browser.find("#campaign-export")?;
    browser.click(&export)?;
    let file = wait_for_download(&downloads, "json", Duration::from_secs(20))?;
    let bytes = downloaded_bytes(
        &file,
        wait_for_attribute(&browser, &export, "data-campaign-bytes")?,
    )?;
    let campaign = sward_core::campaign::Campaign::from_json(std::str::from_utf8(&bytes)?)?;
    assert_eq!(
        (campaign.sorties.len(), campaign.turnaround_s),
        (sorties, 300.0)
    );
    let mut demo =
        sward_core::Instance::from_json(include_str!("../../web/assets/demo.sward.json"))?.instance;
    demo.fleet.uavs = fleet;
    let checked = sward_core::campaign::evaluate_campaign(&demo, &campaign);
    assert!(checked.feasible, "the downloaded campaign fails the check");
    assert_eq!(Some(checked.metrics.circles as usize), circles);
    assert!(
        (checked.metrics.makespan_s - makespan_s).abs() < 1e-2,
        "makespan"
    );

    // An edit (one UAV fewer) leaves the campaign behind: it goes.
    browser.set_value("#uav-count", &(fleet - 1).to_string())?;
    let deadline = Instant::now() + Duration::from_secs(10);
    while browser.script("return document.getElementById('campaign') !== null")? == json!(true) {
        if Instant::now() > deadline {
            bail!(
                "the campaign stayed after an edit: status {:?}",
                browser.status()?
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    Ok(())
}

/// How long the end-to-end test lets "Prove bound" run, in seconds.
const PROVE_FOR_S: &str = "3";

/// Sets "prove for" to [`PROVE_FOR_S`], presses "Prove bound" on the plan shown (scoring
/// `objective`) and waits for the worker's
/// column generation: the bound it shows is no looser than the Lagrangian one before it
/// and no lower than the plan, and the metrics table names its method. Returns the
/// status line.
fn prove_bound(browser: &Browser, objective: f64) -> Result<String> {
    let bound_of = |cell: &str| -> Result<(f64, String)> {
        Ok((
            browser
                .attribute(cell, "data-value")?
                .unwrap_or_default()
                .parse()?,
            browser.attribute(cell, "data-method")?.unwrap_or_default(),
        ))
    };
    let (lagrangian, method) = bound_of(&browser.find("#metric-bound")?)?;
    assert_eq!(method, "lagrangian-lp");
    assert!(browser.text("#metric-bound")?.ends_with("(Lagrangian)"));
    let prove = browser.find("#prove-bound-button")?;
    assert_eq!(
        browser.attribute(&prove, "disabled")?,
        None,
        "Prove bound is off with the gap at {}",
        browser.text("#metric-gap-bound")?
    );
    // A "prove for" the page refuses leaves the one in force; the one it takes is how
    // long the column generation runs, at most (a few seconds here, not the default 30).
    browser.set_value("#prove-for", "0")?;
    let refused = browser.status()?;
    assert!(
        refused.starts_with("Prove for: \"0\" is not") && !refused.contains('\n'),
        "status: {refused:?}"
    );
    assert_eq!(
        browser.script("return document.getElementById('prove-for').value")?,
        "30"
    );
    browser.set_value("#prove-for", PROVE_FOR_S)?;
    assert_eq!(
        browser.status()?,
        format!("Prove bound now runs the column generation for up to {PROVE_FOR_S} s.")
    );
    browser.click(&prove)?;
    let deadline = Instant::now() + Duration::from_secs(90);
    let proved = loop {
        let status = browser.status()?;
        if status.starts_with("Column generation ") {
            break status;
        }
        if Instant::now() > deadline {
            bail!("Prove bound did not finish: status {status:?}");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let (bound, method) = bound_of(&browser.find("#metric-bound")?)?;
    assert!(
        bound <= lagrangian && bound >= objective - 1e-6,
        "bound {bound} ({method}) against the Lagrangian {lagrangian} and the plan {objective}"
    );
    let label = match method.as_str() {
        "lagrangian-lp" => "(Lagrangian)",
        "column-generation" => "(column generation)",
        other => bail!("a bound by {other:?}"),
    };
    assert!(browser.text("#metric-bound")?.ends_with(label));
    Ok(proved)
}

/// The learned planners, as the page lists them: the registry's catalog.
fn learned_planners() -> Vec<&'static str> {
    sward_policy::planners::learned().map(|i| i.name).collect()
}

/// Without usable policy files (missing, or not ONNX) the page says, in its status line,
/// that the learned planners are unavailable, and a learned choice plans with `kc+ls`,
/// saying so.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn learned_planners_fall_back_without_the_policy() -> Result<()> {
    let dist = built_site()?;
    let out = output_dir("no-policy");
    let browser = Browser::start(&out.join("downloads"))?;
    let cases = [
        (PolicyFiles::Missing, "missing", "HTTP 404"),
        (
            PolicyFiles::Malformed,
            "malformed",
            "not a usable ONNX model",
        ),
    ];
    for (files, case, reason) in cases {
        let port = serve(dist.clone(), files)?;
        browser.goto(&format!("http://127.0.0.1:{port}/"))?;
        browser.wait_for("#plan-button", Duration::from_secs(60))?;
        browser.wait_for_policy("failed", Duration::from_secs(120))?;
        let status = browser.status()?;
        eprintln!("e2e: policy {case}: {status}");
        assert!(
            status.starts_with("The learned policy could not be loaded (")
                && status.contains(reason)
                && status.ends_with(
                    "; the learned planners are unavailable, planning with kc+ls instead"
                ),
            "status: {status:?}"
        );
        assert!(!status.contains('\n'), "not one line: {status:?}");
        browser.screenshot(&out.join(format!("{case}.png")))?;

        for name in ["kc-bfprl", "bfprl", "mapdp", "camp"] {
            browser.choose_planner(name)?;
            let status = browser.plan("kc+ls", PLAN_TIMEOUT)?;
            eprintln!("e2e: {status}");
            assert!(
                status.contains(&format!("instead of {name}")),
                "the fallback is not reported: {status:?}"
            );
            assert!(browser.routes_drawn()? >= 1, "{name}: no route drawn");
            assert!(browser.objective()? > 0.0, "{name}: nothing planned");
            let caption =
                browser.script("return document.querySelector('#metrics caption').innerText")?;
            assert!(
                caption.as_str().is_some_and(|c| c.contains("with kc+ls")),
                "caption {caption}"
            );
        }
        browser.screenshot(&out.join(format!("{case}-fallback.png")))?;
    }
    Ok(())
}

/// The planning time the status line reports: `Planned with P in 1,234.5 ms…`.
fn reported_planning_ms(status: &str) -> Result<f64> {
    let after = status
        .split_once(" in ")
        .map(|(_, rest)| rest)
        .ok_or_else(|| anyhow!("no time in {status:?}"))?;
    let number = after
        .split_once(" ms")
        .map(|(n, _)| n)
        .ok_or_else(|| anyhow!("no ms in {status:?}"))?;
    Ok(number.replace(',', "").parse()?)
}

/// Plans at least this long are told apart from the page's own work on its main thread
/// (taking the worker's messages, drawing the result): a plan made on the main thread
/// would be one task of about its whole length, so the longest main-thread task of such a
/// plan must stay under half of it. Two durations of one run compared, not a speed
/// target (the figures go to `timing.json`): under load both grow.
const DISTINGUISHABLE_PLAN_MS: f64 = 400.0;

/// The paper's largest configuration in the page: U8-R160 (generated by the page with
/// seed 1) plans with `kc+ls`, `mapdp`, `camp` and `kc-bfprl` in the planning worker into drawn,
/// non-empty plans, with progress shown on the way, and, for plans long enough to tell
/// ([`DISTINGUISHABLE_PLAN_MS`]), no main-thread task (the Performance API's long-task
/// entries) of half the plan's length or more while it plans.
/// The planning time the page reports and the longest task go to
/// `output/e2e/u8-r160/timing.json` and the log. Then a plan is cancelled half way: the
/// page says so, keeps the work, and plans again afterwards.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn u8_r160_plans_in_the_worker_and_the_page_stays_responsive() -> Result<()> {
    let Page { out, browser, .. } = open_page("u8-r160", PolicyFiles::Delayed(Duration::ZERO))?;
    browser.wait_for_policy("loaded", Duration::from_secs(120))?;
    browser.load_scenario("U8-R160")?;
    let status = browser.status()?;
    assert!(
        status.starts_with("Loaded U8-R160-wmix-s1: 160 regions, 8 UAVs"),
        "status: {status:?}"
    );
    // Edits must not re-plan here: the timing is of the Plan button's plans, each with
    // its planner's own budget ("think for" 0), not a time limit.
    browser.script(
        "const c = document.getElementById('auto-replan'); if (c.checked) { c.click(); }",
    )?;
    browser.set_think_for("0")?;
    browser.script(
        "window.swardLongest = 0; new PerformanceObserver(list => { for (const e of list.getEntries()) { window.swardLongest = Math.max(window.swardLongest, e.duration); } }).observe({type: 'longtask'});",
    )?;
    let mut rows = Vec::new();
    // kc-bfprl last: the cancel check below re-plans with the planner chosen last.
    for planner in ["kc+ls", "mapdp", "camp", "kc-bfprl"] {
        browser.choose_planner(planner)?;
        // Let the page settle after the choice, then time only the plan.
        std::thread::sleep(Duration::from_millis(300));
        browser.script("window.swardLongest = 0")?;
        let status = browser.plan(planner, PLAN_TIMEOUT)?;
        // Long-task entries arrive after the task that they time.
        std::thread::sleep(Duration::from_millis(500));
        let planning_ms = reported_planning_ms(&status)?;
        let longest_task_ms = browser
            .script("return window.swardLongest")?
            .as_f64()
            .unwrap_or_default();
        assert!(browser.routes_drawn()? >= 1, "{planner}: no route drawn");
        assert!(browser.objective()? > 0.0, "{planner}: nothing planned");
        eprintln!(
            "e2e: U8-R160 {planner}: page reports {planning_ms} ms, longest main-thread task {longest_task_ms} ms"
        );
        rows.push(json!({
            "planner": planner,
            "planning_ms": planning_ms,
            "longest_main_thread_task_ms": longest_task_ms,
        }));
        assert!(
            planning_ms < DISTINGUISHABLE_PLAN_MS || longest_task_ms < planning_ms / 2.0,
            "{planner}: a main-thread task took {longest_task_ms} ms of a {planning_ms} ms \
             plan: the plan did not run in the worker"
        );
    }
    browser.screenshot(&out.join("u8-r160.png"))?;
    std::fs::write(
        out.join("timing.json"),
        serde_json::to_string_pretty(&json!({ "scenario": "U8-R160-wmix-s1", "runs": rows }))?,
    )?;

    // Progress and Cancel: a learned plan (kc-bfprl's, the last timed) is stopped once
    // the bar has moved.
    let objective_before = browser.objective()?;
    browser.click(&browser.find("#plan-button")?)?;
    let deadline = Instant::now() + PLAN_TIMEOUT;
    let done = loop {
        let bar = browser.find("#plan-progress")?;
        let done: Option<f64> = browser
            .attribute(&bar, "data-done")?
            .and_then(|d| d.parse().ok());
        match done {
            Some(done) if done > 0.0 => break done,
            _ if Instant::now() > deadline => bail!("no progress shown: {:?}", browser.status()?),
            _ => std::thread::sleep(Duration::from_millis(20)),
        }
    };
    let planning = browser.status()?;
    assert!(
        planning.starts_with("Planning with kc-bfprl… "),
        "status: {planning:?}"
    );
    browser.screenshot(&out.join("progress.png"))?;
    browser.click(&browser.find("#cancel-button")?)?;
    let status = browser.status()?;
    eprintln!("e2e: cancelled at {done:.2}: {status}");
    if status.starts_with("Planned with ") {
        eprintln!("e2e: the plan finished before Cancel reached it");
    } else {
        assert_eq!(
            status, "Cancelled planning with kc-bfprl; the work is unchanged.",
            "status"
        );
        assert_eq!(
            browser.objective()?,
            objective_before,
            "the last plan stays shown"
        );
        let plan_button = browser.find("#plan-button")?;
        assert_eq!(browser.attribute(&plan_button, "disabled")?, None);
    }
    // A fresh worker loads the policy again and plans.
    browser.wait_for_policy("loaded", Duration::from_secs(120))?;
    browser.plan("kc-bfprl", PLAN_TIMEOUT)?;
    assert!(
        browser.objective()? > 0.0,
        "nothing planned after the cancel"
    );
    Ok(())
}

/// How one region of the campaign is drawn.
#[derive(Debug, Clone, Copy)]
enum Shape {
    /// Polygon tool: a click per vertex, a double click on the last.
    Polygon(&'static [(i64, i64)]),
    /// Rectangle tool: a drag from corner to corner.
    Rectangle((i64, i64), (i64, i64)),
    /// Circle tool: a drag from the centre out to the rim.
    Circle((i64, i64), (i64, i64)),
}

/// The campaign's five regions (CSS pixels from the map's centre, where the depot is),
/// each with the degradation the user gives it.
const CAMPAIGN: [(&str, Shape, f64); 5] = [
    (
        "polygon",
        Shape::Polygon(&[
            (-270, -160),
            (-150, -180),
            (-120, -90),
            (-200, -40),
            (-280, -90),
        ]),
        0.65,
    ),
    (
        "polygon",
        Shape::Polygon(&[(120, -180), (250, -160), (170, -60)]),
        0.4,
    ),
    ("rectangle", Shape::Rectangle((-260, 40), (-140, 140)), 0.8),
    ("circle", Shape::Circle((180, 90), (240, 90)), 0.3),
    (
        "polygon",
        Shape::Polygon(&[(-60, 120), (60, 120), (50, 200), (-50, 200)]),
        0.55,
    ),
];

/// A whole field campaign as an ecologist does it, from the README's page and nothing
/// else: start an empty field at the demo's depot, draw five degraded regions with the
/// polygon, rectangle and circle tools (real pointer events) and set each one's
/// degradation with its slider (undoing and redoing one), plan for four drones with the
/// default learned planner, raise a degradation and see the plan follow on its own, play,
/// pause and scrub the mission clock, read the plots and the gap to the bound, export the
/// plan as GeoJSON and find the five regions in it with their degradations, then reload
/// the page and find the work restored. Screenshots of each step go to
/// `output/e2e/campaign/`.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn a_whole_campaign_of_five_regions_and_four_drones_survives_a_reload() -> Result<()> {
    let Page { out, url, browser } = open_page("campaign", PolicyFiles::Delayed(Duration::ZERO))?;
    let downloads = out.join("downloads");
    browser.screenshot(&out.join("1-opened.png"))?;

    browser.load_scenario("empty")?;
    let map = browser.find("canvas#map")?;
    browser.wait_for_number(&map, "data-regions", 0, "the empty field")?;
    let status = browser.status()?;
    assert!(
        status.starts_with("An empty field at the same depot"),
        "status: {status:?}"
    );
    // A drawn field flies a real airframe (docs/PHYSICS.md), and says what it can do;
    // another preset is one choice away, and undo brings the first back.
    let airframe = || browser.script("return document.getElementById('airframe').value");
    assert_eq!(airframe()?, "dji-agras-t40");
    let endurance = browser.text("#endurance")?;
    assert!(
        endurance.contains("min empty") && endurance.contains("25 % reserve"),
        "endurance: {endurance:?}"
    );
    browser.set_value("#airframe", "dji-matrice-600-pro")?;
    assert_eq!(airframe()?, "dji-matrice-600-pro");
    assert_ne!(
        browser.text("#endurance")?,
        endurance,
        "the endurance follows"
    );
    browser.click(&browser.find("#undo-button")?)?;
    assert_eq!(airframe()?, "dji-agras-t40", "undo brings the T40 back");

    let degradation = || -> Result<f64> {
        Ok(browser
            .script("return document.getElementById('region-degradation-value').value")?
            .as_str()
            .unwrap_or_default()
            .parse()?)
    };
    for (k, (tool, shape, level)) in CAMPAIGN.iter().enumerate() {
        browser.click(&browser.find(&format!("#tool-{tool}"))?)?;
        match *shape {
            Shape::Polygon(points) => browser.click_canvas_at(&map, points, true)?,
            Shape::Rectangle(from, to) | Shape::Circle(from, to) => {
                browser.drag_canvas(&map, from, to)?
            }
        }
        browser.wait_for_number(
            &map,
            "data-regions",
            k + 1,
            &format!("region {} ({tool})", k + 1),
        )?;
        assert_eq!(
            browser.number_attribute(&map, "data-selected")?,
            Some(k),
            "the new region is selected"
        );
        browser.wait_for("#region-panel", Duration::from_secs(5))?;
        browser.set_value("#region-degradation", &level.to_string())?;
        assert_eq!(degradation()?, *level, "region {}", k + 1);
    }
    browser.screenshot(&out.join("2-drawn.png"))?;

    // Undo puts the last region's old degradation back, redo the new one.
    browser.click(&browser.find("#undo-button")?)?;
    assert_ne!(degradation()?, 0.55, "undo restores the degradation");
    browser.click(&browser.find("#redo-button")?)?;
    assert_eq!(degradation()?, 0.55, "redo applies it again");
    browser.screenshot(&out.join("3-degradation.png"))?;

    // A no-fly zone drawn with the rectangle tool between the first two regions, with
    // its safety margin (docs/AIRSPACE.md): the routes go round it.
    browser.set_value("#draw-target", "no-fly")?;
    browser.set_value("#zone-margin", "6")?;
    browser.click(&browser.find("#tool-rectangle")?)?;
    browser.drag_canvas(&map, (-60, -170), (60, -110))?;
    browser.wait_for_number(&map, "data-zones", 1, "the drawn no-fly zone")?;
    let said = browser.status()?;
    assert!(
        said.starts_with("Added no-fly zone z1 with a 6 m margin"),
        "status: {said:?}"
    );
    assert_eq!(
        browser.number_attribute(&map, "data-regions")?,
        Some(CAMPAIGN.len()),
        "a zone is no region"
    );
    browser.set_value("#draw-target", "region")?;
    browser.click(&browser.find("#tool-select")?)?;

    // A fleet size the document refuses holds Plan back, saying why, until mended.
    browser.set_value("#uav-count", "0")?;
    browser.click(&browser.find("#plan-button")?)?;
    let refused = browser.status()?;
    assert!(
        refused.starts_with("Fleet size must be a whole number"),
        "Plan with a refused fleet size: {refused:?}"
    );
    let status = browser.find("#status")?;
    assert_eq!(
        browser.attribute(&status, "data-planning")?.as_deref(),
        Some("false"),
        "Plan went ahead with a refused fleet size"
    );
    browser.set_value("#uav-count", "4")?;
    browser.wait_for_policy("loaded", Duration::from_secs(120))?;
    // The page's default planner, best, thinking for its default second.
    let status = browser.plan("best", PLAN_TIMEOUT)?;
    eprintln!("e2e: campaign: {status}");
    let routes = browser.routes_drawn()?;
    assert!((1..=4).contains(&routes), "{routes} routes for four drones");
    let unserved = browser.text("#unserved")?;
    eprintln!("e2e: campaign: unserved: {unserved:?}");
    let objective = browser.objective()?;
    browser.screenshot(&out.join("4-planned.png"))?;

    // Re-plan on edit: a higher degradation (still restorable) re-plans on its own, to a
    // higher objective.
    browser.set_value("#region-degradation", "0.75")?;
    let deadline = Instant::now() + PLAN_TIMEOUT;
    loop {
        let now = browser
            .find("#metric-objective")
            .and_then(|_| browser.objective());
        match now {
            Ok(now) if now > objective => break,
            _ if Instant::now() > deadline => {
                bail!("no new plan after the edit: status {:?}", browser.status()?)
            }
            _ => std::thread::sleep(Duration::from_millis(100)),
        }
    }
    let status = browser.status()?;
    assert!(
        status.starts_with("Planned with best in "),
        "status: {status:?}"
    );
    eprintln!("e2e: campaign: re-planned on the edit: {status}");

    // The mission clock: Play moves it forward, and the map follows it.
    let mission_time = || -> Result<f64> {
        Ok(browser
            .attribute(&map, "data-mission-time")?
            .unwrap_or_default()
            .parse()
            .unwrap_or(0.0))
    };
    let start = mission_time()?;
    browser.click(&browser.find("#play-button")?)?;
    let deadline = Instant::now() + Duration::from_secs(20);
    while mission_time()? <= start + 10.0 {
        if Instant::now() > deadline {
            bail!("the mission clock did not advance from {start} s");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    browser.click(&browser.find("#play-button")?)?;
    let paused_at = mission_time()?;
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(mission_time()?, paused_at, "Pause holds the clock");
    browser.set_value("#timeline", "300")?;
    let deadline = Instant::now() + Duration::from_secs(5);
    while mission_time()? != 300.0 {
        if Instant::now() > deadline {
            bail!("scrubbing to 300 s left the clock at {} s", mission_time()?);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    for plot in ["#energy-plot", "#payload-plot"] {
        browser.find(plot)?;
    }
    let bound = browser.find("#metric-gap-bound")?;
    let gap: f64 = browser
        .attribute(&bound, "data-value")?
        .ok_or_else(|| anyhow!("#metric-gap-bound has no data-value"))?
        .parse()?;
    assert!((0.0..1.0).contains(&gap), "gap to the bound {gap}");
    browser.screenshot(&out.join("4b-animated.png"))?;
    browser.script("document.getElementById('energy-plot').scrollIntoView()")?;
    browser.screenshot(&out.join("4c-plots.png"))?;
    browser.script("window.scrollTo(0, 0)")?;

    browser.click(&browser.find("#export-button")?)?;
    let file = wait_for_download(&downloads, "geojson", Duration::from_secs(20))?;
    let deadline = Instant::now() + Duration::from_secs(10);
    let text = loop {
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        if sward_tests::check_geojson(&text).is_ok() || Instant::now() > deadline {
            break text;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    sward_tests::check_geojson(&text).map_err(|e| anyhow!("exported GeoJSON: {e}"))?;
    let exported: Value = serde_json::from_str(&text)?;
    let levels: Vec<f64> = exported["features"]
        .as_array()
        .ok_or_else(|| anyhow!("no features"))?
        .iter()
        .filter(|f| f["properties"]["kind"] == "region" && f["geometry"]["type"] == "Polygon")
        .filter_map(|f| f["properties"]["degradation"].as_f64())
        .collect();
    for level in [0.65, 0.4, 0.8, 0.3, 0.75] {
        assert!(
            levels.contains(&level),
            "no exported region polygon has degradation {level}: {levels:?}"
        );
    }

    // Reload: the autosave brings the five regions back.
    browser.goto(&url)?;
    browser.wait_for("#plan-button", Duration::from_secs(60))?;
    let map = browser.find("canvas#map")?;
    assert_eq!(
        browser.number_attribute(&map, "data-regions")?,
        Some(CAMPAIGN.len()),
        "the drawn regions are restored after a reload"
    );
    assert_eq!(
        browser.number_attribute(&map, "data-zones")?,
        Some(1),
        "the no-fly zone is restored after a reload"
    );
    let status = browser.status()?;
    assert!(
        status.starts_with("Restored your work"),
        "status: {status:?}"
    );
    assert_eq!(
        browser.script("return document.getElementById('uav-count').value")?,
        "4"
    );
    browser.screenshot(&out.join("5-reloaded.png"))?;
    eprintln!("e2e: campaign screenshots in {}", out.display());
    Ok(())
}

/// The background layer: off by default, so the page requests no tile (it works
/// offline); on with a tile URL it draws tiles under the regions; a URL without its
/// `{z}/{x}/{y}` is refused with a note, and switching it off stops the drawing.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn the_background_layer_draws_tiles_only_when_asked() -> Result<()> {
    let Page { out, url, browser } = open_page("tiles", PolicyFiles::Delayed(Duration::ZERO))?;
    let tiles = format!("{url}tiles/{{z}}/{{x}}/{{y}}.png");
    let map = browser.find("canvas#map")?;
    std::thread::sleep(Duration::from_secs(1));
    let requests = || TILE_REQUESTS.load(std::sync::atomic::Ordering::SeqCst);
    assert_eq!(requests(), 0, "tiles were requested with the layer off");
    assert_eq!(browser.number_attribute(&map, "data-tiles-drawn")?, Some(0));

    browser.click(&browser.find("#tiles-on")?)?;
    browser.set_value("#tiles-url", &tiles)?;
    browser.set_value("#tiles-attribution", "Test tiles")?;
    let deadline = Instant::now() + Duration::from_secs(20);
    let drawn = loop {
        match browser.number_attribute(&map, "data-tiles-drawn")? {
            Some(n) if n > 0 => break n,
            _ if Instant::now() > deadline => {
                bail!("no tile drawn: note {:?}", browser.text("#tiles-note")?)
            }
            _ => std::thread::sleep(Duration::from_millis(100)),
        }
    };
    eprintln!("e2e: tiles: {drawn} drawn from {} requests", requests());
    assert!(
        requests() >= drawn,
        "{drawn} tiles drawn from {} requests",
        requests()
    );
    browser.screenshot(&out.join("tiles.png"))?;

    browser.set_value("#tiles-url", "http://127.0.0.1/tiles/{z}/{x}.png")?;
    let note = browser.text("#tiles-note")?;
    assert!(note.contains("{y}"), "note: {note:?}");
    browser.wait_for_number(&map, "data-tiles-drawn", 0, "a bad URL")?;

    browser.set_value("#tiles-url", &tiles)?;
    browser.click(&browser.find("#tiles-on")?)?;
    browser.wait_for_number(&map, "data-tiles-drawn", 0, "the layer switched off")?;
    Ok(())
}

/// A field surveyed elsewhere, as GeoJSON: a depot point, two degraded polygons and one
/// polygon without its degradation.
const SURVEY_GEOJSON: &str = r#"{ "type": "FeatureCollection", "features": [
  {"type": "Feature", "properties": {"name": "depot"},
   "geometry": {"type": "Point", "coordinates": [10.0, 50.0]}},
  {"type": "Feature", "properties": {"id": "meadow", "degradation": 0.55},
   "geometry": {"type": "Polygon", "coordinates": [[[10.001, 50.001], [10.0015, 50.001],
     [10.0015, 50.0013], [10.001, 50.0013], [10.001, 50.001]]]}},
  {"type": "Feature", "properties": {"id": "slope", "degradation": 0.7},
   "geometry": {"type": "MultiPolygon", "coordinates": [[[[9.999, 49.999], [9.9995, 49.999],
     [9.9995, 49.9993], [9.999, 49.999]]]]}},
  {"type": "Feature", "properties": {"id": "bad"},
   "geometry": {"type": "Polygon", "coordinates": [[[10.002, 50.002], [10.0025, 50.002],
     [10.0025, 50.0025], [10.002, 50.002]]]}}
] }"#;

/// Importing a file as a user does (the file input, through WebDriver): a GeoJSON survey
/// replaces the field with a report of what was skipped and why, a broken file is refused
/// in one line and changes nothing, and undo brings the field from before the import back.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn an_imported_survey_reports_what_it_skipped_and_a_broken_file_changes_nothing() -> Result<()> {
    let Page { out, browser, .. } = open_page("import", PolicyFiles::Delayed(Duration::ZERO))?;
    let map = browser.find("canvas#map")?;
    let before = browser
        .number_attribute(&map, "data-regions")?
        .ok_or_else(|| anyhow!("canvas#map has no data-regions"))?;
    let choose_file = |name: &str, text: &str| -> Result<()> {
        let path = out.join(name);
        std::fs::write(&path, text)?;
        let input = browser.find("#import-file")?;
        browser
            .cmd(
                &format!("element/{input}/value"),
                json!({"text": path.display().to_string()}),
            )
            .map(|_| ())
    };

    choose_file("survey.geojson", SURVEY_GEOJSON)?;
    browser.wait_for_number(&map, "data-regions", 2, "the imported survey")?;
    let status = browser.status()?;
    assert!(
        status.starts_with("Imported 2 regions, skipped 1")
            && status.ends_with("Ctrl+Z brings back what was there."),
        "status: {status:?}"
    );
    let report = browser.text("#import-report")?;
    assert!(
        report.contains("Skipped feature 4 (bad): missing degradation")
            && report.contains("The landing site was reset to the depot: carried to the imported depot it would lie "),
        "report: {report:?}"
    );
    let lon = browser.script("return document.getElementById('origin-lon').value")?;
    assert_eq!(
        lon.as_str().and_then(|v| v.parse::<f64>().ok()),
        Some(10.0),
        "the depot is the file's"
    );
    browser.screenshot(&out.join("imported.png"))?;

    choose_file(
        "broken.geojson",
        "{ \"type\": \"FeatureCollection\", \"features\": [",
    )?;
    let deadline = Instant::now() + Duration::from_secs(10);
    let status = loop {
        let status = browser.status()?;
        if status.starts_with("Not imported (broken.geojson): ") || Instant::now() > deadline {
            break status;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(
        status.starts_with("Not imported (broken.geojson): Not a JSON file: ")
            && status.ends_with("; your work is unchanged.")
            && !status.contains('\n'),
        "status: {status:?}"
    );
    assert_eq!(
        browser.number_attribute(&map, "data-regions")?,
        Some(2),
        "the survey stays"
    );

    browser.click(&browser.find("#undo-button")?)?;
    browser.wait_for_number(&map, "data-regions", before, "undo of the import")?;
    Ok(())
}
