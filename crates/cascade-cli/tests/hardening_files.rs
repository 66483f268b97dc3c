//! Issue 11, the files and counts items (6, 7, 8, 9, 11, 13): the real `cascade` binary
//! on output files that are devices, FIFOs, symlinks or directories, on signals in the
//! middle of a write, and on counts too large to run or to trust. Each test asserts the
//! exit code, that the message names the flag or file and the limit, and that no
//! temporary file is left behind.

use std::io::{Read, Write};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{cascade, stderr, tmpdir};

/// The hidden temporary files in `dir` (the only files starting with a dot and ending in
/// ".tmp" that the program makes).
fn temps(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
        .collect()
}

/// A small Monte Carlo run (20 trials of 50 throws unless `extra` says otherwise), with
/// extra flags.
fn mc(extra: &[&str]) -> Output {
    let mut args = vec![
        "montecarlo",
        "--pattern",
        "3",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.65",
        "--sigma-time",
        "0.02",
        "--quiet",
    ];
    for (flag, value) in [("--trials", "20"), ("--throws", "50")] {
        if !extra.contains(&flag) {
            args.extend([flag, value]);
        }
    }
    args.extend_from_slice(extra);
    cascade(&args)
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// A shard document, parsed.
fn shard_json(text: &str) -> serde_json::Value {
    let v: serde_json::Value = serde_json::from_str(text).expect("a JSON shard");
    assert_eq!(v["format"], "cascade-montecarlo-shard");
    v
}

/// Item 6: `--output` onto /dev/null, a FIFO, a symlink and a dangling symlink writes
/// through them: the device stays a device, the FIFO's reader gets the document, a link
/// stays a link and its target gets the bytes.
#[test]
fn item6_output_onto_devices_fifos_and_symlinks() {
    let d = tmpdir("item6");

    // /dev/null: written directly, still a character device afterwards (never renamed
    // over: this machine runs the tests as root)
    let out = mc(&["--shard", "0/1", "--output", "/dev/null"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let m = std::fs::symlink_metadata("/dev/null").unwrap();
    assert!(
        m.file_type().is_char_device(),
        "/dev/null is no longer a device"
    );
    assert!(temps(Path::new("/dev")).is_empty());

    // a FIFO: its reader gets the whole document, and it is still a FIFO
    let fifo = d.join("pipe");
    let st = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(st.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut s = String::new();
            std::fs::File::open(&fifo)
                .unwrap()
                .read_to_string(&mut s)
                .unwrap();
            s
        })
    };
    let out = mc(&["--shard", "0/1", "--output", p(&fifo)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let got = reader.join().unwrap();
    let v = shard_json(&got);
    assert_eq!(v["totals"]["trials"], 20, "the reader got the whole shard");
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());

    // a symlink to an existing file (relative target): the target is replaced, the
    // link stays
    std::fs::write(d.join("real.json"), "old\n").unwrap();
    std::os::unix::fs::symlink("real.json", d.join("link.json")).unwrap();
    let out = mc(&["--shard", "0/1", "--output", p(&d.join("link.json"))]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(d.join("link.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    shard_json(&std::fs::read_to_string(d.join("real.json")).unwrap());

    // a dangling symlink: its target is created, the link stays a link
    std::os::unix::fs::symlink(d.join("new.json"), d.join("dangling.json")).unwrap();
    let out = mc(&["--shard", "0/1", "--output", p(&d.join("dangling.json"))]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(d.join("dangling.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::symlink_metadata(d.join("new.json"))
        .unwrap()
        .file_type()
        .is_file());
    shard_json(&std::fs::read_to_string(d.join("new.json")).unwrap());

    // a symlink into a folder that does not exist: refused naming the link, nothing made
    std::os::unix::fs::symlink(d.join("nowhere/x.json"), d.join("broken.json")).unwrap();
    let out = mc(&["--shard", "0/1", "--output", p(&d.join("broken.json"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("broken.json"), "{}", stderr(&out));
    assert!(!stderr(&out).contains(".tmp"), "{}", stderr(&out));

    assert!(temps(&d).is_empty(), "{:?}", temps(&d));
    let _ = std::fs::remove_dir_all(&d);
}

/// Waits until `dir` holds a temporary file (the program has started writing).
fn wait_for_temp(dir: &Path) {
    let t0 = Instant::now();
    while temps(dir).is_empty() {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "no temporary file appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Item 7: the temporary file is removed on every error path and on SIGINT/SIGTERM,
/// the destination is untouched, and no message names the temporary file.
#[test]
fn item7_no_temporary_file_survives_errors_or_signals() {
    let d = tmpdir("item7");

    // the output is a directory: refused before anything is written, naming the path
    std::fs::create_dir(d.join("adir")).unwrap();
    let out = mc(&["--shard", "0/1", "--output", p(&d.join("adir"))]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("adir") && e.contains("directory"), "{e}");
    assert!(!e.contains(".tmp"), "{e}");
    assert!(temps(&d).is_empty(), "{:?}", temps(&d));
    // the same through flights
    let input = d.join("in.csv");
    std::fs::write(&input, "speed_m_s,angle_deg\n6,50\n7,45\n").unwrap();
    let out = cascade(&[
        "flights",
        "--input",
        p(&input),
        "--output",
        p(&d.join("adir")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!stderr(&out).contains(".tmp"), "{}", stderr(&out));
    assert!(temps(&d).is_empty(), "{:?}", temps(&d));

    // a bad row stops flights: the old destination stays as it was
    let dest = d.join("out.csv");
    std::fs::write(&dest, "old\n").unwrap();
    std::fs::write(&input, "speed_m_s,angle_deg\n6,50\n-7,45\n").unwrap();
    let out = cascade(&["flights", "--input", p(&input), "--output", p(&dest)]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&dest).unwrap(), "old\n");
    assert!(temps(&d).is_empty(), "{:?}", temps(&d));

    // SIGINT and SIGTERM while flights waits for more input: the handler removes the
    // temporary file and exits 128 + the signal (130, 143)
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_cascade"))
            .args(["flights", "--input", "-", "--output", p(&dest)])
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        stdin
            .write_all(b"speed_m_s,angle_deg\n6,50\n7,45\n")
            .unwrap();
        stdin.flush().unwrap();
        wait_for_temp(&d);
        let st = Command::new("kill")
            .args([&format!("-{sig}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(st.success());
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(20),
                "SIG{sig} did not end it"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        drop(stdin);
        assert_eq!(status.code(), Some(code), "SIG{sig}");
        assert!(temps(&d).is_empty(), "SIG{sig}: {:?}", temps(&d));
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "old\n", "SIG{sig}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

fn schedule(extra: &[&str]) -> Output {
    let mut args = vec![
        "schedule",
        "--speed",
        "5",
        "--angle",
        "45",
        "--gravity",
        "9.8",
    ];
    args.extend_from_slice(extra);
    cascade(&args)
}

/// Item 8: samples × balls in flight is bounded before anything is computed (the
/// message names the flags and the limit), an infinite sample count is refused, not
/// wrapped; an accepted schedule has exactly the rows the closed form gives.
#[test]
fn item8_schedule_counts_are_bounded() {
    let t0 = Instant::now();
    let out = schedule(&["--balls", "1000000000", "--period", "0.9"]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    for word in ["--balls 1000000000", "--cycles", "--step", "10 000 000"] {
        assert!(e.contains(word), "{word}: {e}");
    }
    // refused up front, not after growing to gigabytes (it used to run for minutes)
    assert!(t0.elapsed() < Duration::from_secs(10));
    for (args, word) in [
        (
            &["--balls", "3", "--period", "0.9", "--step", "1e-320"][..],
            "--step 1e-320",
        ),
        (
            &["--balls", "3", "--period", "1e308"][..],
            "--period 1e308 s / --step 0.01 asks for more than 1e308 samples",
        ),
        (
            &["--balls", "3", "--beat", "0.3", "--cycles", "1000000"][..],
            "10 000 000",
        ),
    ] {
        let out = schedule(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = stderr(&out);
        assert!(e.contains(word) && e.contains("--cycles"), "{args:?}: {e}");
    }

    // 13 samples (t = 0.07 i up to T = 0.9); throw j (released at 0.3 j) is aloft while
    // 0 <= t - 0.3 j <= T_f = 2·5·sin 45° / 9.8 (ideal flight, eq. 2); no boundary is hit
    let out = schedule(&[
        "--balls", "3", "--period", "0.9", "--cycles", "1", "--step", "0.07", "--format", "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let tf = 2.0 * 5.0 * 45f64.to_radians().sin() / 9.8;
    let want: usize = (0..13)
        .map(|i| {
            let t = 0.07 * i as f64;
            (0..4)
                .filter(|&j| (0.0..=tf).contains(&(t - 0.3 * j as f64)))
                .count()
        })
        .sum();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), want);
    assert!(rows
        .iter()
        .all(|r| r["x_m"].as_f64().unwrap().is_finite() && r["y_m"].as_f64().unwrap().is_finite()));
    // item 13: the period as given, not converted to a beat and back
    assert_eq!(v["period_s"].as_f64(), Some(0.9));
    assert!(String::from_utf8_lossy(&out.stdout).contains("\"period_s\": 0.9,"));
}

/// Item 9: trials × throws is bounded (message names both flags, the limit and the way
/// past it), counts get their ranges from the library, and flags that would be ignored
/// are refused.
#[test]
fn item9_montecarlo_work_is_bounded() {
    let t0 = Instant::now();
    let out = mc(&["--trials", "18446744073709551615"]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    for word in [
        "--trials 18446744073709551615",
        "--throws 50",
        "10000000000",
        "--no-work-limit",
    ] {
        assert!(e.contains(word), "{word}: {e}");
    }
    assert!(t0.elapsed() < Duration::from_secs(10));
    // a sweep multiplies by its values
    let out = mc(&[
        "--trials",
        "100000000",
        "--throws",
        "60",
        "--sweep",
        "sigma-time",
        "--values",
        "0.1,0.2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("× 2 --values"), "{}", stderr(&out));

    let cases: &[(&[&str], &str)] = &[
        (
            &["--trials", "-1"],
            "--trials must be a whole number >= 1, got -1",
        ),
        (
            &["--trials", "0"],
            "--trials must be a whole number >= 1, got 0",
        ),
        (&["--throws", "2000000"], "--throws must be in [1, 1000000]"),
        (
            &["--threads", "-1"],
            "--threads must be in [1, 4096], got -1",
        ),
        (
            &["--shard", "-1/2"],
            "--shard must be I/N with 0 <= I < N, got \"-1/2\"",
        ),
        (
            &["--shard", "2/2"],
            "--shard must be I/N with 0 <= I < N, got 2/2",
        ),
        (&["--shard", "1/0"], "--shard must be I/N"),
        (&["--values", "0.1"], "--sweep"),
        (&["--nu", "3"], "--nu"),
        (&["--shard", "0/2", "--plot", "x.svg"], "--plot"),
    ];
    for (args, msg) in cases {
        let out = mc(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(msg), "{args:?}: {}", stderr(&out));
    }
    // a huge --shard is not echoed in full
    let long = format!("{}/2", "9".repeat(100_000));
    let out = mc(&["--shard", &long]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).len() < 300, "{} bytes", stderr(&out).len());

    // --no-work-limit goes past the limit on purpose: 10001 × 1e6 > 1e10, but noise far
    // beyond the bounds ends every trial within a few throws
    let out = cascade(&[
        "montecarlo",
        "--pattern",
        "3",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.65",
        "--sigma-time",
        "1",
        "--sigma-speed",
        "5",
        "--sigma-angle",
        "60",
        "--trials",
        "10001",
        "--throws",
        "1000000",
        "--quiet",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = cascade(&[
        "montecarlo",
        "--pattern",
        "3",
        "--beat",
        "0.25",
        "--dwell-ratio",
        "0.65",
        "--sigma-time",
        "1",
        "--sigma-speed",
        "5",
        "--sigma-angle",
        "60",
        "--trials",
        "10001",
        "--throws",
        "1000000",
        "--quiet",
        "--json",
        "--no-work-limit",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // every trial fails: 10001 failures, split exactly among the causes
    assert_eq!(v["failed_trials"], 10001);
    let c = &v["failures_by_cause"];
    let sum: u64 = ["reach", "hand_busy", "collision"]
        .iter()
        .map(|k| c[k].as_u64().unwrap())
        .sum();
    assert_eq!(sum, 10001);

    // --output with a sweep writes the sweep (it used to be ignored)
    let d = tmpdir("item9");
    let f = d.join("sweep.json");
    let out = mc(&[
        "--sweep",
        "sigma-time",
        "--values",
        "0,0.5",
        "--output",
        p(&f),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
    let pts = v["sweep"]["points"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    assert_eq!(pts[0]["failed_trials"], 0, "no noise, no drop");
    let _ = std::fs::remove_dir_all(&d);
}

/// Item 11: merge checks every count of a shard (index against count, causes against
/// failures, totals against the slice), refuses a file that is too long before reading
/// it, and merges real shards to consistent totals.
#[test]
fn item11_merge_checks_every_count() {
    let d = tmpdir("item11");
    let files: Vec<PathBuf> = (0..2)
        .map(|i| {
            let f = d.join(format!("s{i}.json"));
            let out = mc(&["--shard", &format!("{i}/2"), "--output", p(&f)]);
            assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
            f
        })
        .collect();
    let merged = cascade(&["merge", p(&files[0]), p(&files[1]), "--json"]);
    assert_eq!(merged.status.code(), Some(0), "{}", stderr(&merged));
    let v: serde_json::Value = serde_json::from_slice(&merged.stdout).unwrap();
    let c = &v["failures_by_cause"];
    let causes: u64 = ["reach", "hand_busy", "collision"]
        .iter()
        .map(|k| c[k].as_u64().unwrap())
        .sum();
    assert_eq!(causes, v["failed_trials"].as_u64().unwrap());
    assert_eq!(v["trials"], 20);

    let original: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&files[1]).unwrap()).unwrap();
    let edited = |name: &str, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = original.clone();
        edit(&mut v);
        let f = d.join(name);
        std::fs::write(&f, v.to_string()).unwrap();
        cascade(&["merge", p(&files[0]), p(&f)])
    };
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "index.json",
            Box::new(|v| v["shard"]["index"] = 7.into()),
            "there is no shard 7/2",
        ),
        (
            "causes.json",
            Box::new(|v| v["totals"]["by_cause"] = vec![u64::MAX, 1, 0].into()),
            "do not add up",
        ),
        (
            "wrap.json",
            Box::new(|v| {
                v["totals"]["by_cause"] = vec![u64::MAX, 0, 0].into();
                v["totals"]["failures_at"][0] = u64::MAX.into();
            }),
            "do not add up",
        ),
        (
            "hist.json",
            Box::new(|v| v["totals"]["timing"]["sum_sq_q"] = "-5".into()),
            "do not add up",
        ),
        (
            "slice.json",
            Box::new(|v| v["shard"]["trials_start"] = 0.into()),
            "are not shard 1/2 of 20 trials",
        ),
    ];
    for (name, edit, msg) in &cases {
        let out = edited(name, edit.as_ref());
        assert_eq!(out.status.code(), Some(2), "{name}");
        let e = stderr(&out);
        assert!(e.contains(name) && e.contains(msg), "{name}: {e}");
    }

    // a file longer than any shard: refused unread, naming the file and the limit
    let big = d.join("big.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    let t0 = Instant::now();
    let out = cascade(&["merge", p(&files[0]), p(&big)]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("big.json") && e.contains("67108864 bytes"),
        "{e}"
    );
    assert!(t0.elapsed() < Duration::from_secs(5));
    let _ = std::fs::remove_dir_all(&d);
}

/// Item 13: the survival line names its last point once (it printed "1000: 0, 1000: 0").
#[test]
fn item13_survival_ends_once() {
    for throws in ["1000", "100", "7"] {
        let out = mc(&["--throws", throws]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let text = String::from_utf8_lossy(&out.stdout);
        let line = text.lines().find(|l| l.starts_with("survival")).unwrap();
        let marks: Vec<&str> = line["survival".len()..]
            .split(',')
            .map(|m| m.trim().split(':').next().unwrap())
            .collect();
        let mut want: Vec<&str> = ["1", "10", "100"]
            .into_iter()
            .filter(|m| m.parse::<u64>().unwrap() < throws.parse().unwrap())
            .collect();
        want.push(throws);
        assert_eq!(marks, want, "{line}");
    }
}
