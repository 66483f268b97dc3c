//! Patterns out to Juggling Lab (JML) and Passist (JIF) and back (issue 17, items 2-4):
//! the files of 3, 531, 441, 97531, (4,4), (6x,4)*, [43]41 and passing patterns checked
//! by this file's own reading of Juggling Lab's loader rules and of the JIF schema's
//! fields and types (independent of the library's importer), then read back by
//! `export::import` and compared with the pattern's own throws.
//!
//! The rules are those of Juggling Lab's loader (jkboyce/jugglinglab: JMLDefs.java's DTD,
//! JMLPattern.readJML and layoutPattern at d3cdd8a9, the Kotlin JmlPattern.assertValid at
//! 4b85ad61), the types those of Passist's schema (helbling/passist
//! static/jif.schema.json at b66a98de), which declares no required keys: the keys the
//! issue lists are taken as required.

use cascade::flight::{Ideal, Model, QuadraticDrag};
use cascade::pattern::export::{self, ExportError, ImportError};
use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
use cascade::pattern::siteswap::ValidSiteswap;
use serde_json::Value;
use std::collections::HashMap;

const PATTERNS: [&str; 10] = [
    "3",
    "531",
    "441",
    "97531",
    "(4,4)",
    "(6x,4)*",
    "[43]41",
    "<3p|3p>",
    "<3p|3p|3p>",
    "<4p 3|3 4p>",
];

fn juggle(pattern: &str, model: Model) -> Juggle {
    Juggle::new(
        ValidSiteswap::parse(pattern).unwrap(),
        Timing::new(0.25, Dwell::Ratio(0.3)).unwrap(),
        Hands::default(),
        model,
    )
    .unwrap()
}

fn models() -> [Model; 2] {
    [
        Model::Ideal(Ideal::new(9.80665).unwrap()),
        Model::Quadratic(QuadraticDrag::new(9.80665, 7.82e-3).unwrap()),
    ]
}

/// A permutation of 1..n in cycle notation or as a mapping, 0-based; None if it is not one.
fn perm_of(s: &str, n: usize) -> Option<Vec<usize>> {
    let mut p: Vec<usize> = (0..n).collect();
    let s = s.trim();
    if let Some(rest) = s.strip_prefix('(') {
        for cycle in rest.trim_end_matches(')').split(")(") {
            let c: Vec<usize> = cycle
                .split(',')
                .map(|x| x.trim().parse::<usize>().ok().filter(|&k| k >= 1 && k <= n))
                .collect::<Option<_>>()?;
            for k in 0..c.len() {
                p[c[k] - 1] = c[(k + 1) % c.len()] - 1;
            }
        }
    } else {
        let v: Vec<usize> = s
            .split(',')
            .map(|x| x.trim().parse().ok())
            .collect::<Option<_>>()?;
        if v.len() != n {
            return None;
        }
        p = v.iter().map(|&k: &usize| k.wrapping_sub(1)).collect();
    }
    let mut seen = vec![false; n];
    for &k in &p {
        if k >= n || std::mem::replace(&mut seen[k], true) {
            return None;
        }
    }
    Some(p)
}

/// Juggling Lab's loader rules, read from the file alone (module docs).
fn check_jml(text: &str) -> Result<(), String> {
    if !text.starts_with("<?xml version=\"1.0\"?>\n<!DOCTYPE jml SYSTEM \"file://jml.dtd\">\n") {
        return Err("no XML prolog and DOCTYPE".into());
    }
    let opt = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, opt).map_err(|e| e.to_string())?;
    let jml = doc.root_element();
    if jml.tag_name().name() != "jml" || jml.attribute("version") != Some("3") {
        return Err("root is not <jml version=\"3\">".into());
    }
    let kids: Vec<_> = jml.children().filter(|n| n.is_element()).collect();
    if kids.len() != 1 || kids[0].tag_name().name() != "pattern" {
        return Err("<jml> holds one <pattern>".into());
    }
    let pattern = kids[0];
    // the DTD's order: title?, info?, basepattern?, prop*, setup, symmetry+, (event|position)*
    let names: Vec<&str> = pattern
        .children()
        .filter(|n| n.is_element())
        .map(|n| n.tag_name().name())
        .collect();
    let rank = |n: &str| match n {
        "title" => Some(0),
        "info" => Some(1),
        "basepattern" => Some(2),
        "prop" => Some(3),
        "setup" => Some(4),
        "symmetry" => Some(5),
        "event" | "position" => Some(6),
        _ => None,
    };
    let ranks: Vec<u32> = names
        .iter()
        .map(|n| rank(n))
        .collect::<Option<_>>()
        .ok_or("unknown element")?;
    let count = |n: &str| names.iter().filter(|m| **m == n).count();
    if ranks.windows(2).any(|w| w[1] < w[0])
        || ["title", "info", "basepattern"]
            .iter()
            .any(|n| count(n) > 1)
        || count("setup") != 1
        || count("symmetry") == 0
    {
        return Err(format!("elements out of the DTD's order: {names:?}"));
    }
    let el = |name: &'static str| pattern.children().filter(move |n| n.has_tag_name(name));
    let props = el("prop").count();
    if el("prop").any(|p| p.attribute("type").is_none()) {
        return Err("a <prop> without type".into());
    }
    let setup = el("setup").next().unwrap();
    let jugglers: usize = setup
        .attribute("jugglers")
        .unwrap_or("1")
        .parse()
        .map_err(|_| "jugglers")?;
    let paths: usize = setup
        .attribute("paths")
        .ok_or("paths")?
        .parse()
        .map_err(|_| "paths")?;
    let assign: Vec<usize> = setup
        .attribute("props")
        .ok_or("props")?
        .split(',')
        .map(|p| p.parse().map_err(|_| "prop number".to_string()))
        .collect::<Result<_, _>>()?;
    if assign.len() != paths || assign.iter().any(|&p| p < 1 || p > props) {
        return Err("prop assignments".into());
    }
    for k in 1..=props {
        if !assign.contains(&k) {
            return Err(format!("Prop {k} is not used by any path"));
        }
    }
    let delays: Vec<_> = el("symmetry")
        .filter(|s| s.attribute("type") == Some("delay"))
        .collect();
    if delays.len() != 1 {
        return Err(format!("{} delay symmetries", delays.len()));
    }
    let delay: f64 = delays[0]
        .attribute("delay")
        .ok_or("delay")?
        .parse()
        .map_err(|_| "delay")?;
    if delay < 0.001 {
        return Err("loop time under 1 ms".into());
    }
    let perm = perm_of(delays[0].attribute("pperm").ok_or("pperm")?, paths).ok_or("pperm")?;
    for p in el("position") {
        let t: f64 = p
            .attribute("t")
            .ok_or("position t")?
            .parse()
            .map_err(|_| "t")?;
        if !(0.0..delay).contains(&t) || p.attribute("z").is_none() {
            return Err("position outside [0, delay) or without z".into());
        }
    }
    // transitions (t, hand, is throw, path)
    let mut trs: Vec<(f64, usize, bool, usize)> = Vec::new();
    let mut hand_times: HashMap<usize, Vec<f64>> = HashMap::new();
    for e in el("event") {
        for a in ["x", "y", "z", "t"] {
            e.attribute(a)
                .ok_or(format!("event without {a}"))?
                .parse::<f64>()
                .map_err(|_| a)?;
        }
        let t: f64 = e.attribute("t").unwrap().parse().unwrap();
        if !(0.0..delay).contains(&t) {
            return Err(format!("event at {t} outside [0, {delay})"));
        }
        let hand = e.attribute("hand").ok_or("hand")?;
        let (j, side) = hand.split_once(':').ok_or("hand syntax")?;
        let j: usize = j.parse().map_err(|_| "juggler")?;
        let h = match side {
            "right" => 0,
            "left" => 1,
            _ => return Err(format!("hand {hand}")),
        };
        if j < 1 || j > jugglers {
            return Err("juggler out of range".into());
        }
        let hand = 2 * (j - 1) + h;
        hand_times.entry(hand).or_default().push(t);
        for tr in e.children().filter(|n| n.is_element()) {
            let path: usize = tr
                .attribute("path")
                .ok_or("path")?
                .parse()
                .map_err(|_| "path")?;
            if path < 1 || path > paths {
                return Err("path out of range".into());
            }
            match tr.tag_name().name() {
                "throw" => {
                    if tr.attribute("type").is_none() {
                        return Err("a throw without type".into());
                    }
                    trs.push((t, hand, true, path - 1))
                }
                "catch" => trs.push((t, hand, false, path - 1)),
                "holding" => {}
                other => return Err(format!("<{other}> in an event")),
            }
        }
    }
    // a switchdelay "(1,1*)": each event again half a period later in the other hand,
    // its paths mapped by σ, where σ∘σ is the delay's pperm (Kotlin's assertValid)
    let others: Vec<_> = el("symmetry")
        .filter(|s| s.attribute("type") != Some("delay"))
        .collect();
    match &others[..] {
        [] => {}
        [sd] if sd.attribute("type") == Some("switchdelay") && jugglers == 1 => {
            if sd.attribute("jperm") != Some("(1,1*)") {
                return Err("switchdelay jperm".into());
            }
            let sigma = perm_of(sd.attribute("pperm").ok_or("pperm")?, paths).ok_or("pperm")?;
            if (0..paths).any(|p| sigma[sigma[p]] != perm[p]) {
                return Err("switchdelay not compatible with the delay".into());
            }
            let mut inverse = vec![0; paths];
            for (k, &v) in perm.iter().enumerate() {
                inverse[v] = k;
            }
            let half = 0.5 * delay;
            let images: Vec<_> = trs
                .iter()
                .map(|&(t, hand, throw, p)| {
                    if t + half < delay {
                        (t + half, hand ^ 1, throw, sigma[p])
                    } else {
                        (t + half - delay, hand ^ 1, throw, inverse[sigma[p]])
                    }
                })
                .collect();
            trs.extend(images);
            let mut more = Vec::new();
            for (&h, ts) in &hand_times {
                for &t in ts {
                    more.push((h ^ 1, (t + half) % delay));
                }
            }
            for (h, t) in more {
                hand_times.entry(h).or_default().push(t);
            }
        }
        _ => return Err("symmetries other than a delay and one switchdelay".into()),
    }
    for hand in 0..2 * jugglers {
        let ts = hand_times
            .get_mut(&hand)
            .ok_or(format!("no events for hand {hand}"))?;
        ts.sort_by(f64::total_cmp);
        for k in 0..ts.len() {
            let next = if k + 1 < ts.len() {
                ts[k + 1]
            } else {
                ts[0] + delay
            };
            if ts.len() > 1 && next - ts[k] < 0.001 - 1e-12 {
                return Err(format!("hand {hand}: events {} s apart", next - ts[k]));
            }
        }
    }
    // every path unrolled over the order of pperm: throw, catch, throw, ..., each carry
    // in one hand
    let mut order = 1;
    let mut q: Vec<usize> = (0..paths).collect();
    loop {
        q = q.iter().map(|&k| perm[k]).collect();
        if q.iter().enumerate().all(|(i, &k)| i == k) {
            break;
        }
        order += 1;
    }
    let mut lines: Vec<Vec<(f64, usize, bool)>> = vec![Vec::new(); paths];
    let mut power: Vec<usize> = (0..paths).collect();
    for k in 0..order {
        for &(t, hand, throw, p) in &trs {
            lines[power[p]].push((t + k as f64 * delay, hand, throw));
        }
        power = power.iter().map(|&x| perm[x]).collect();
    }
    for (p, line) in lines.iter_mut().enumerate() {
        if line.is_empty() {
            return Err(format!("No events for path {}", p + 1));
        }
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        for k in 0..line.len() {
            let (a, b) = (line[k], line[(k + 1) % line.len()]);
            if a.2 == b.2 {
                return Err(format!("successive throws or catches on path {}", p + 1));
            }
            if !a.2 && a.1 != b.1 {
                return Err(format!("hand changed during carry on path {}", p + 1));
            }
        }
    }
    Ok(())
}

/// The JIF schema's fields and types (module docs), and Passist's reading of them: every
/// throw of a prop is followed, `duration` beats later, by its next throw from the limb
/// it was thrown to, through `repetition`'s permutations.
fn check_jif(text: &str) -> Result<(), String> {
    let v: Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let obj = v.as_object().ok_or("not an object")?;
    let int = |x: &Value| x.is_i64() || x.is_u64();
    let get =
        |o: &serde_json::Map<String, Value>, k: &str| o.get(k).cloned().ok_or(format!("no {k}"));
    for k in [
        "meta",
        "jugglers",
        "limbs",
        "props",
        "throws",
        "repetition",
        "timeStretchFactor",
    ] {
        get(obj, k)?;
    }
    let meta = obj["meta"].as_object().ok_or("meta")?;
    get(meta, "name")?.as_str().ok_or("meta.name")?;
    let jugglers = obj["jugglers"].as_array().ok_or("jugglers")?;
    for j in jugglers {
        let j = j.as_object().ok_or("juggler")?;
        get(j, "name")?.as_str().ok_or("name")?;
        for k in ["position", "lookAt"] {
            let a = get(j, k)?;
            let a = a.as_array().ok_or(k)?;
            if !(2..=3).contains(&a.len()) || !a.iter().all(int) {
                return Err(format!("{k}: 2 or 3 integers"));
            }
        }
    }
    let limbs = obj["limbs"].as_array().ok_or("limbs")?;
    for l in limbs {
        let j = l["juggler"].as_u64().ok_or("limb juggler")?;
        if j as usize >= jugglers.len() {
            return Err("limb of no juggler".into());
        }
        let t = l["type"].as_str().ok_or("limb type")?;
        if t != "right hand" && t != "left hand" {
            return Err(format!("limb type {t}"));
        }
    }
    let props = obj["props"].as_array().ok_or("props")?;
    for p in props {
        p["color"].as_str().ok_or("color")?;
        p["type"].as_str().ok_or("prop type")?;
    }
    let rep = obj["repetition"].as_object().ok_or("repetition")?;
    let period = get(rep, "period")?.as_u64().ok_or("period: an integer")? as f64;
    let perm = |k: &str, n: usize| -> Result<Vec<usize>, String> {
        let a = rep.get(k).and_then(Value::as_array).ok_or(k)?;
        let v: Vec<usize> = a
            .iter()
            .map(|x| x.as_u64().map(|x| x as usize))
            .collect::<Option<_>>()
            .ok_or(k)?;
        let mut seen = vec![false; n];
        if v.len() != n
            || v.iter()
                .any(|&x| x >= n || std::mem::replace(&mut seen[x], true))
        {
            return Err(format!("{k} is not a permutation of {n}"));
        }
        Ok(v)
    };
    let lp = perm("limbPermutation", limbs.len())?;
    let pp = perm("propPermutation", props.len())?;
    if !obj["timeStretchFactor"].as_f64().is_some_and(|x| x > 0.0) {
        return Err("timeStretchFactor".into());
    }
    // (time, duration, from, to, prop)
    let mut throws = Vec::new();
    for t in obj["throws"].as_array().ok_or("throws")? {
        let (time, duration) = (
            t["time"].as_f64().ok_or("time")?,
            t["duration"].as_f64().ok_or("duration")?,
        );
        for k in ["from", "to", "prop"] {
            if !int(&t[k]) {
                return Err(format!("throw {k}: an integer"));
            }
        }
        t["label"].as_str().ok_or("label")?;
        let (from, to, prop) = (
            t["from"].as_u64().unwrap() as usize,
            t["to"].as_u64().unwrap() as usize,
            t["prop"].as_u64().unwrap() as usize,
        );
        if !(0.0..period).contains(&time)
            || duration < 0.0
            || from >= limbs.len()
            || to >= limbs.len()
            || prop >= props.len()
        {
            return Err("a throw out of range".into());
        }
        throws.push((time, duration, from, to, prop));
    }
    // unrolled over enough periods for every prop's orbit
    let reps = 4 * props.len().max(1) + 8;
    let mut all = Vec::new();
    let (mut l, mut p): (Vec<usize>, Vec<usize>) =
        ((0..limbs.len()).collect(), (0..props.len()).collect());
    for k in 0..reps {
        for &(t, d, from, to, prop) in &throws {
            all.push((t + k as f64 * period, d, l[from], l[to], p[prop]));
        }
        l = l.iter().map(|&x| lp[x]).collect();
        p = p.iter().map(|&x| pp[x]).collect();
    }
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let horizon = (reps - 2) as f64 * period;
    for (i, &(t, d, _, to, prop)) in all.iter().enumerate() {
        if t + d >= horizon {
            continue;
        }
        let next = all[i + 1..]
            .iter()
            .find(|x| x.4 == prop)
            .ok_or("a prop never thrown again")?;
        if (next.0 - (t + d)).abs() > 1e-9 || next.2 != to {
            return Err(format!(
                "prop {prop} thrown at {t} for {d} beats is next thrown at {} from limb {}",
                next.0, next.2
            ));
        }
    }
    Ok(())
}

/// The patterns whose second half period mirrors the first (the other hand, half a
/// period later: odd periods, `*`) get a switchdelay and list half the events, as
/// Juggling Lab writes them; the others (a sync pattern, a multiplex) the delay alone.
#[test]
fn switchdelay_where_the_pattern_has_one() {
    for (pattern, has) in [
        ("3", true),
        ("531", true),
        ("97531", true),
        ("(6x,4)*", true),
        ("(4,4)", false),
        ("441", true),
        ("<3p|3p>", false),
    ] {
        let text = export::jml(&juggle(pattern, models()[1]), pattern).unwrap();
        assert_eq!(text.contains("type=\"switchdelay\""), has, "{pattern}");
        assert_eq!(text.matches("type=\"delay\"").count(), 1);
    }
}

/// Issue 17, "done when" 2: the JML and JIF of every pattern keep the loader's rules and
/// the schema, and read back (`export::import`) to the pattern's throws: release times,
/// hands and flight times to 1e-6 s (the file's 6 decimals), points to 1e-7 m (6
/// decimals of a centimetre), and the JIF's beats exactly.
#[test]
fn files_keep_the_rules_and_round_trip() {
    for model in models() {
        for pattern in PATTERNS {
            let j = juggle(pattern, model);
            let b = j.timing().beat_s();
            let period = j.siteswap().hand_period() as f64 * b;
            let text = export::jml(&j, pattern).unwrap();
            check_jml(&text).unwrap_or_else(|e| panic!("{pattern} JML: {e}\n{text}"));
            let jif = serde_json::to_string_pretty(&export::jif(&j, pattern).unwrap()).unwrap();
            check_jif(&jif).unwrap_or_else(|e| panic!("{pattern} JIF: {e}\n{jif}"));
            let flying: Vec<_> = j.plans().iter().filter(|p| p.value > 0).collect();
            for (file, format) in [(&text, "jml"), (&jif, "jif")] {
                let back =
                    export::import(file).unwrap_or_else(|e| panic!("{pattern} {format}: {e}"));
                assert_eq!(back.format, format);
                assert_eq!(back.balls, j.balls(), "{pattern}");
                assert_eq!(back.throws.len(), flying.len(), "{pattern} {format}");
                assert!((back.period_s - period).abs() < 1e-12, "{pattern}");
                for plan in &flying {
                    let r = (plan.beat as f64 * b).rem_euclid(period);
                    let got = back
                        .throws
                        .iter()
                        .find(|t| {
                            t.hand == plan.hand
                                && (t.time_s - r).abs() < 1e-6
                                && t.catch_hand == plan.catch_hand
                        })
                        .unwrap_or_else(|| {
                            panic!(
                                "{pattern} {format}: no throw of {} from {} at {r}",
                                plan.label, plan.hand
                            )
                        });
                    assert!(
                        (got.flight_time_s - plan.flight_time_s).abs() < 1e-6,
                        "{pattern} {format}"
                    );
                    if let (Some(f), Some(c)) = (got.release_m, got.catch_m) {
                        for k in 0..3 {
                            assert!(
                                (f[k] - plan.from_m[k]).abs() < 1e-7,
                                "{pattern}: release {f:?} vs {:?}",
                                plan.from_m
                            );
                            assert!(
                                (c[k] - plan.to_m[k]).abs() < 1e-7,
                                "{pattern}: catch {c:?} vs {:?}",
                                plan.to_m
                            );
                        }
                    }
                }
            }
        }
    }
}

/// The checks can fail: files broken one rule at a time are refused by this file's
/// reading and by the importer, each naming what is wrong.
#[test]
fn broken_files_are_refused() {
    // 51: a delay symmetry alone (its two halves are not mirror images)
    let j = juggle("51", models()[0]);
    let good = export::jml(&j, "51").unwrap();
    assert!(!good.contains("switchdelay"));
    check_jml(&good).unwrap();
    let broken = [
        (
            good.replace(
                "<symmetry type=\"delay\"",
                "<symmetry type=\"delay\" pperm=\"(1)\" delay=\"1\"/>\n<symmetry type=\"delay\"",
            ),
            "delay symmetr",
        ),
        (
            good.replace(
                "<prop type=\"ball\"/>",
                "<prop type=\"ball\"/>\n<prop type=\"ball\"/>",
            ),
            "Prop 2 is not used",
        ),
        (good.replacen("<catch path=\"2\"/>", "", 1), "uccessive"),
        (good.replace("t=\"0.25\"", "t=\"0.1005\""), "too close"),
        (
            good.replace(
                "paths=\"3\" props=\"1,1,1\"",
                "paths=\"4\" props=\"1,1,1,1\"",
            ),
            "path 4",
        ),
    ];
    for (text, why) in &broken {
        assert!(
            check_jml(text).is_err(),
            "the test's reading accepts: {why}"
        );
        match export::import(text) {
            Err(ImportError::Rule(m)) => assert!(m.contains(why), "{m} (wanted {why})"),
            other => panic!("{why}: {other:?}"),
        }
    }
    // 3: a switchdelay, as Juggling Lab writes the cascade; one whose σ² is not the
    // delay's pperm is refused
    let j = juggle("3", models()[0]);
    let good = export::jml(&j, "3").unwrap();
    assert!(good.contains(
        "<symmetry type=\"delay\" pperm=\"(1,3,2)\" delay=\"0.5\"/>\n<symmetry type=\"switchdelay\" jperm=\"(1,1*)\" pperm=\"(1,2,3)\"/>"
    ));
    let bad = good.replace(
        "jperm=\"(1,1*)\" pperm=\"(1,2,3)\"",
        "jperm=\"(1,1*)\" pperm=\"(1,3,2)\"",
    );
    assert!(check_jml(&bad).is_err());
    match export::import(&bad) {
        Err(ImportError::Rule(m)) => assert!(m.contains("not compatible"), "{m}"),
        other => panic!("{other:?}"),
    }
    let jif = serde_json::to_string(&export::jif(&j, "3").unwrap()).unwrap();
    for (text, what) in [
        (jif.replace("\"from\":0", "\"from\":7"), "rule"),
        (
            jif.replace("\"timeStretchFactor\":", "\"timeStretchFactor\":-"),
            "rule",
        ),
        (jif.replacen('}', "},", 1), "json"),
        ("[1, 2]".to_string(), "unknown"),
    ] {
        let e = export::import(&text).unwrap_err();
        let kind = match e {
            ImportError::Rule(_) => "rule",
            ImportError::Json(_) => "json",
            ImportError::Unknown => "unknown",
            ImportError::Xml(_) => "xml",
        };
        assert_eq!(kind, what, "{e}");
    }
    assert!(matches!(export::import("<jml"), Err(ImportError::Xml(_))));
}

/// A dwell of 0 puts a catch and a throw of one hand at the same instant, which Juggling
/// Lab refuses (1 ms apart): the export says so instead of writing such a file.
#[test]
fn a_zero_dwell_is_refused_for_juggling_lab() {
    let j = Juggle::new(
        ValidSiteswap::parse("3").unwrap(),
        Timing::new(0.25, Dwell::Seconds(0.0)).unwrap(),
        Hands::default(),
        models()[0],
    )
    .unwrap();
    assert!(matches!(
        export::jml(&j, "3"),
        Err(ExportError::TooClose { .. })
    ));
    // Passist takes it: the dwell is only a drawing key there
    check_jif(&serde_json::to_string(&export::jif(&j, "3").unwrap()).unwrap()).unwrap();
}

/// The ball permutation after a period against a count by hand: the 3-ball cascade's
/// hand period of 2 beats moves each ball on by two throws, a 3-cycle; 531's period of
/// 6 beats (two periods of 3) returns every ball where it was.
#[test]
fn ball_permutations_are_the_orbits() {
    let j = juggle("3", models()[0]);
    let l = export::labels(&j);
    let p = &l.perm;
    assert_eq!(p.len(), 3);
    assert!(
        (0..3).all(|k| p[k] as usize != k)
            && (0..3).all(|k| p[p[p[k] as usize] as usize] as usize == k)
    );
    let j = juggle("531", models()[0]);
    let l = export::labels(&j);
    assert!(
        l.perm.iter().enumerate().all(|(k, &v)| v as usize == k),
        "{:?}",
        l.perm
    );
}
