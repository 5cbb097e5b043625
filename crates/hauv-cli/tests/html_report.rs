//! `hauv verify --html` in a real headless browser (Chromium from the distribution's
//! packages, installed by `.ci/run`). Without a browser this test fails: it does not skip.
//!
//! The page must load without errors and without any network resource, have one section per
//! claim, and its MathML must be laid out by the browser: every `<math>` element is a
//! `MathMLElement` with a non-zero box, and fractions stack (the numerator's box sits above
//! the denominator's), which an unrendered tag soup would not do. No `<mi>` may hold a word
//! that is not a declared display form or a function name. A screenshot is written to
//! the test's target directory and its path printed.

mod common;
use common::hauv;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// The browser: `$HAUV_CHROMIUM`, else the first of chromium, chromium-browser,
/// google-chrome on the PATH.
fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("HAUV_CHROMIUM") {
        return PathBuf::from(p);
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        for dir in std::env::split_paths(&path) {
            let cand = dir.join(name);
            if cand.is_file() {
                return cand;
            }
        }
    }
    panic!(
        "no headless browser: install Debian's chromium (`apt-get install chromium`, as .ci/run does) \
         or set HAUV_CHROMIUM; the HTML report cannot be checked without one"
    );
}

/// Runs the browser on `url` with `extra` flags; (stdout, stderr). Killed after 120 s.
fn browse(profile: &Path, extra: &[&str], url: &str) -> (String, String) {
    let child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the browser starts");
    // read the pipes while it runs (a full pipe would stall it); a watchdog kills it at 120 s
    let pid = child.id();
    let (done, finished) = std::sync::mpsc::channel::<()>();
    let watchdog = std::thread::spawn(move || {
        if finished.recv_timeout(Duration::from_secs(120)).is_err() {
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            return true;
        }
        false
    });
    let out = child.wait_with_output().unwrap();
    done.send(()).ok();
    assert!(
        !watchdog.join().unwrap(),
        "the browser did not finish within 120 s"
    );
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Measures the page after load; the result is written into `<pre id="probe">`.
const PROBE: &str = r#"<script>
(function () {
  var out = {errors: window.__errors || []};
  var maths = Array.prototype.slice.call(document.querySelectorAll('math'));
  out.math = maths.length;
  out.mathml_elements = maths.filter(function (m) { return m instanceof MathMLElement; }).length;
  out.empty_boxes = maths.filter(function (m) {
    var r = m.getBoundingClientRect(); return !(r.width > 0 && r.height > 0);
  }).length;
  var fr = Array.prototype.slice.call(document.querySelectorAll('mfrac'));
  out.fractions = fr.length;
  out.stacked_fractions = fr.filter(function (f) {
    var a = f.children[0].getBoundingClientRect(), b = f.children[1].getBoundingClientRect();
    return a.bottom <= b.top + 1;
  }).length;
  // a word in an <mi> must be a declared display form or a function name
  out.undeclared_words = Array.prototype.slice.call(document.querySelectorAll('mi')).filter(function (e) {
    var letters = (e.textContent.match(/\p{L}/gu) || []).length;
    return letters > 1 && !e.closest('[data-display]') && !e.hasAttribute('data-fn');
  }).map(function (e) { return e.textContent; });
  out.display_forms = document.querySelectorAll('[data-display]').length;
  out.stands_for = document.querySelectorAll('.stands-for math').length;
  out.claims = document.querySelectorAll('section.claim').length;
  out.errata = document.querySelectorAll('#errata li.erratum').length;
  out.certified = parseInt(document.querySelector('#count-certified span').textContent, 10);
  var pre = document.createElement('pre'); pre.id = 'probe';
  pre.textContent = JSON.stringify(out); document.body.appendChild(pre);
})();
</script>"#;

#[test]
fn html_report_renders_in_a_headless_browser() {
    let browser = chromium();
    let dir = tempfile::tempdir().unwrap();
    let (html, json) = (dir.path().join("report.html"), dir.path().join("v.json"));
    let (code, _, err) = hauv(&[
        "verify",
        "--samples",
        "300",
        "--html",
        html.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let page = std::fs::read_to_string(&html).unwrap();
    let verdicts: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let claims = verdicts.as_array().unwrap();
    // self-contained: no script, no stylesheet or image from elsewhere
    for bad in ["<script", "src=\"http", "href=\"http", "@import", "url("] {
        assert!(!page.contains(bad), "the page references `{bad}`");
    }
    // the probe: the page plus a script that records errors and measures the layout
    let probe_page = page
        .replacen(
            "<head>",
            "<head><script>window.__errors=[];window.addEventListener('error',function(e){window.__errors.push(String(e.message||e.type))},true);</script>",
            1,
        )
        .replacen("</body>", &format!("{PROBE}</body>"), 1);
    let probe = dir.path().join("probe.html");
    std::fs::write(&probe, probe_page).unwrap();
    let url = format!("file://{}", probe.display());
    let (dom, log) = browse(&dir.path().join("profile1"), &["--dump-dom"], &url);
    let start = dom.find("<pre id=\"probe\">").unwrap_or_else(|| {
        panic!(
            "{} did not run the probe; its log:\n{log}",
            browser.display()
        )
    });
    let body = &dom[start + "<pre id=\"probe\">".len()..];
    let m: serde_json::Value = serde_json::from_str(&body[..body.find("</pre>").unwrap()])
        .unwrap_or_else(|e| panic!("probe output: {e}"));
    println!("layout probe: {m}");
    assert_eq!(m["errors"].as_array().unwrap().len(), 0, "{m}");
    for bad in ["Uncaught", "Failed to load resource"] {
        assert!(!log.contains(bad), "browser log reports `{bad}`:\n{log}");
    }
    assert_eq!(m["claims"].as_u64().unwrap() as usize, claims.len(), "{m}");
    // "fails" and "fails (refuted by certificate)"
    let failing = claims
        .iter()
        .filter(|c| c["verdict"].as_str().unwrap().starts_with("fails"))
        .count();
    assert_eq!(m["errata"].as_u64().unwrap() as usize, failing, "{m}");
    let certified = claims
        .iter()
        .filter(|c| c["exact"]["verdict"] == "certified")
        .count();
    assert_eq!(m["certified"].as_u64().unwrap() as usize, certified, "{m}");
    // every form of every claim is a <math> element (plus the errata's corrected forms)
    assert!(m["math"].as_u64().unwrap() as usize >= claims.len(), "{m}");
    assert_eq!(m["mathml_elements"], m["math"], "{m}");
    assert_eq!(m["empty_boxes"], 0, "{m}");
    assert!(m["fractions"].as_u64().unwrap() > 0, "{m}");
    assert_eq!(m["stacked_fractions"], m["fractions"], "{m}");
    // the paper's symbols: no identifier is a word no one declared, the forms are used, and
    // names that stand for an expression show it
    assert_eq!(m["undeclared_words"].as_array().unwrap().len(), 0, "{m}");
    assert!(m["display_forms"].as_u64().unwrap() > 100, "{m}");
    assert!(m["stands_for"].as_u64().unwrap() > 10, "{m}");
    // the screenshot, for a person to look at
    let shot = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("verify-report.png");
    let (_, log) = browse(
        &dir.path().join("profile2"),
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1280,2400",
            "--hide-scrollbars",
        ],
        &format!("file://{}", html.display()),
    );
    let png = std::fs::read(&shot).unwrap_or_else(|e| panic!("no screenshot ({e}):\n{log}"));
    assert!(png.len() > 10_000 && png.starts_with(b"\x89PNG"), "{log}");
    println!("screenshot: {}", shot.display());
}
