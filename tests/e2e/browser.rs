//! End to end in a real browser: serves the Trunk-built site (`dist/`) on loopback, drives
//! headless Chromium through ChromeDriver (WebDriver), presses Plan, checks that routes are
//! drawn and metrics shown, exports the plan and validates the downloaded GeoJSON.
//! Run by `cargo xtask test`, which builds the site first.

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

/// A static file server for `dist/` on an ephemeral loopback port, in a background thread.
fn serve(dist: PathBuf) -> Result<u16> {
    let listener = TcpListener::bind("127.0.0.1:0")?;
    let port = listener.local_addr()?.port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let dist = dist.clone();
            std::thread::spawn(move || {
                let _ = answer(stream, &dist);
            });
        }
    });
    Ok(port)
}

fn answer(mut stream: TcpStream, dist: &Path) -> std::io::Result<()> {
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
    match std::fs::read(&file) {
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
}

fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("output/e2e");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("downloads")).expect("output dir");
    dir
}

fn wait_for_download(dir: &Path, timeout: Duration) -> Result<PathBuf> {
    let deadline = Instant::now() + timeout;
    loop {
        let found = std::fs::read_dir(dir)?
            .flatten()
            .map(|e| e.path())
            .find(|p| p.extension().is_some_and(|x| x == "geojson"));
        if let Some(p) = found {
            return Ok(p);
        }
        if Instant::now() > deadline {
            bail!("no .geojson file appeared in {}", dir.display());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The walking skeleton end to end: the page loads its embedded scenario, Plan draws one
/// route per flying UAV and shows the metrics, and Export downloads valid GeoJSON.
#[test]
#[ignore = "needs the Trunk-built site and Chromium: run by `cargo xtask test`"]
fn plan_and_export_in_headless_chromium() -> Result<()> {
    let dist = std::env::var("SWARD_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../dist"));
    if !dist.join("index.html").exists() {
        bail!(
            "{} has no index.html: build the site first (cargo xtask test does)",
            dist.display()
        );
    }
    let out = output_dir();
    let downloads = out.join("downloads");
    let port = serve(dist)?;
    let browser = Browser::start(&downloads)?;
    browser.goto(&format!("http://127.0.0.1:{port}/"))?;

    let plan_button = browser.wait_for("#plan-button", Duration::from_secs(60))?;
    let map = browser.find("canvas#map")?;
    assert_eq!(
        browser.attribute(&map, "data-routes-drawn")?.as_deref(),
        Some("0")
    );
    browser.screenshot(&out.join("loaded.png"))?;

    browser.click(&plan_button)?;
    let objective = browser.wait_for("#metric-objective", Duration::from_secs(30))?;
    let value: f64 = browser
        .attribute(&objective, "data-value")?
        .ok_or_else(|| anyhow!("#metric-objective has no data-value"))?
        .parse()?;
    assert!(value > 0.0, "objective {value}");
    let routes: usize = browser
        .attribute(&map, "data-routes-drawn")?
        .unwrap_or_default()
        .parse()?;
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
    let file = wait_for_download(&downloads, Duration::from_secs(20))?;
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
    // Every planner of `sward solve` is reachable from the page's planner choice.
    let planners = browser.script(
        "return Array.from(document.querySelectorAll('#planner option')).map(o => o.value)",
    )?;
    let planners: Vec<String> = serde_json::from_value(planners)?;
    for (name, _) in sward_core::planner::PLANNERS {
        assert!(
            planners.iter().any(|p| p == name),
            "{name} is not in the page's planner list {planners:?}"
        );
    }
    let mut objectives = Vec::new();
    for name in &planners {
        browser.script(&format!(
            "const s = document.getElementById('planner'); s.value = {name:?}; s.dispatchEvent(new Event('change', {{bubbles: true}}));"
        ))?;
        browser.click(&plan_button)?;
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let status = browser.script("return document.getElementById('status').innerText")?;
            if status
                .as_str()
                .is_some_and(|t| t.contains(&format!("Planned with {name} ")))
            {
                break;
            }
            if Instant::now() > deadline {
                bail!("planning with {name} did not finish: status {status}");
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let objective = browser.find("#metric-objective")?;
        let v: f64 = browser
            .attribute(&objective, "data-value")?
            .unwrap_or_default()
            .parse()?;
        assert!(v > 0.0, "{name}: objective {v}");
        objectives.push((name.clone(), v));
    }
    eprintln!("e2e: objectives in the page: {objectives:?}");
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
