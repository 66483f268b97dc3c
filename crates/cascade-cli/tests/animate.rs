//! `cascade animate` end to end: the page is one self-contained file carrying the
//! library's scene, within its size budget; the GIF decodes as asked; bad input exits 2
//! and writes nothing. (The page itself is exercised in Chromium by browser-tests/.)

mod common;
use common::{cascade, json, stderr, tmpdir};

/// The JSON inside `<script type="application/json" id="ID">…</script>` of a page.
fn embedded(html: &str, id: &str) -> serde_json::Value {
    let open = format!("<script type=\"application/json\" id=\"{id}\">");
    let start = html.find(&open).expect("the element") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end].replace("<\\/", "</")).unwrap()
}

#[test]
fn the_page_is_self_contained_and_carries_the_librarys_scene() {
    let dir = tmpdir("animate-page");
    let out = dir.join("531.html");
    let args = [
        "animate",
        "531",
        "--beat",
        "0.27",
        "--dwell-ratio",
        "0.3",
        "--quadratic-drag",
        "0.02",
    ];
    let mut with_out = args.to_vec();
    with_out.extend(["--out", out.to_str().unwrap()]);
    let r = cascade(&with_out);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let html = std::fs::read_to_string(&out).unwrap();
    // nothing is fetched: no external script, style, image or request
    for needle in [
        "src=\"http",
        "href=\"http",
        "<link",
        "fetch(",
        "XMLHttpRequest",
        "import(",
    ] {
        assert!(
            !html.contains(needle),
            "the page refers outside itself: {needle}"
        );
    }
    // the scene in the page is the one --json prints (the same library call)
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let scene = json(&cascade(&with_json));
    assert_eq!(embedded(&html, "cascade-scene"), scene);
    // and it is the pattern's: 3 balls, hand period 6 beats, flights of v·b - D
    assert_eq!(scene["balls"], 3);
    assert_eq!(scene["period_beats"], 6);
    let (b, d) = (0.27, 2.0 * 0.3 * 0.27);
    for th in scene["throws"].as_array().unwrap() {
        let v = th["value"].as_f64().unwrap();
        let f = th["flight_time_s"].as_f64().unwrap();
        // F = v·b - D, computed by the library in the same order
        assert!((f - (v * b - d)).abs() < 1e-15, "{th}");
    }
    // without --interactive the library is not embedded
    assert!(html.contains("<script type=\"text/plain\" id=\"cascade-wasm\"></script>"));
}

#[test]
fn a_seven_ball_page_keeps_within_its_size_budget() {
    let dir = tmpdir("animate-size");
    let (plain, inter) = (dir.join("7.html"), dir.join("7i.html"));
    let r = cascade(&["animate", "7", "--out", plain.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let r = cascade(&[
        "animate",
        "7",
        "--interactive",
        "--out",
        inter.to_str().unwrap(),
    ]);
    // the interactive page needs the library built for wasm32-unknown-unknown
    assert_eq!(
        r.status.code(),
        Some(0),
        "{} (rustup target add wasm32-unknown-unknown)",
        stderr(&r)
    );
    let (a, b) = (
        std::fs::metadata(&plain).unwrap().len(),
        std::fs::metadata(&inter).unwrap().len(),
    );
    // the budgets: 300 KB, and 500 KB with the library
    assert!(a < 300_000, "7-ball page {a} bytes");
    assert!(b < 500_000, "7-ball interactive page {b} bytes");
    // the embedded module is base64 of a gzip stream (magic 1f 8b → "H4sI")
    let html = std::fs::read_to_string(&inter).unwrap();
    assert!(html.contains("<script type=\"text/plain\" id=\"cascade-wasm\">H4sI"));
}

#[test]
fn the_gif_has_the_frames_and_size_asked_for() {
    let dir = tmpdir("animate-gif");
    let path = dir.join("3.gif");
    let r = cascade(&[
        "animate",
        "3",
        "--gif",
        path.to_str().unwrap(),
        "--fps",
        "20",
        "--seconds",
        "1.5",
        "--width",
        "320",
        "--height",
        "200",
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(&path).unwrap()).unwrap();
    assert_eq!((dec.width(), dec.height()), (320, 200));
    let mut frames = 0;
    let mut centis = 0u32;
    while let Some(f) = dec.read_next_frame().unwrap() {
        frames += 1;
        centis += f.delay as u32;
        assert_eq!((f.width, f.height), (320, 200));
    }
    // 1.5 s at 20 frames/s; the delays (1/100 s) add up to the length
    assert_eq!(frames, 30);
    assert_eq!(centis, 150);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tmpdir("animate-bad");
    let out = dir.join("x.html");
    let gif = dir.join("x.gif");
    let o = out.to_str().unwrap();
    let g = gif.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["animate", "54", "--out", o],
            "'54' is not a valid pattern",
        ),
        (
            vec!["animate", "5p1", "--out", o],
            "cannot read the pattern",
        ),
        // the 1 of 531 would fly 0.25 - 0.45 s
        (
            vec!["animate", "531", "--dwell-ratio", "0.9", "--out", o],
            "--dwell-ratio must be in",
        ),
        (
            vec!["animate", "3", "--dwell", "0.6", "--out", o],
            "--dwell",
        ),
        (vec!["animate", "3", "--beat", "-1", "--out", o], "--beat"),
        (
            vec!["animate", "3", "--quadratic-drag", "-2", "--out", o],
            "--quadratic-drag",
        ),
        (
            vec!["animate", "3", "--gif", g, "--fps", "0"],
            "--fps must be in [1, 50]",
        ),
        (
            vec!["animate", "3", "--gif", g, "--width", "5"],
            "--width must be in [16, 2000]",
        ),
        (
            vec!["animate", "3", "--gif", g, "--seconds", "1e9"],
            "--seconds must be in (0, 60]",
        ),
        (vec!["animate", "3"], "give --out"),
    ];
    for (args, want) in cases {
        let r = cascade(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {}", stderr(&r));
        assert!(stderr(&r).contains(want), "{args:?}: {}", stderr(&r));
        assert!(!out.exists() && !gif.exists(), "{args:?} wrote a file");
    }
    // one output that cannot be written leaves the other unwritten too
    let r = cascade(&[
        "animate",
        "3",
        "--out",
        o,
        "--gif",
        "/nonexistent-dir/x.gif",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        !out.exists(),
        "the page was written though the GIF could not be"
    );
    let r = cascade(&["animate", "3", "--out", "/nonexistent-dir/x.html"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        stderr(&r).contains("/nonexistent-dir/x.html"),
        "{}",
        stderr(&r)
    );
    // nothing left beside the target either (no temporary file)
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}
