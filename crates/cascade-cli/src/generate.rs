//! `cascade generate` (the pattern generator) and `cascade transition` (the shortest
//! throws between two patterns): flags into `pattern::generate` and
//! `pattern::transition`, and their printing.

use crate::outln;
use crate::UserError;
use cascade::pattern::generate::{self, GenerateSpec, Ground};
use cascade::pattern::transition::{self, Transition};
use clap::Args;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// List every siteswap with B balls, throws up to H and period P (or P1-P2), found by
/// a search over the state graph, each pattern once up to rotation (written as its
/// greatest rotation: 531, not 315), repetitions such as 333333 included.
///
/// --prime keeps the patterns that visit no state twice (then --period may be left out:
/// no prime pattern is longer than the number of states); --ground keeps those through
/// the ground state (the balls landing as early as possible), --excited the others.
/// --sync lists synchronous patterns ((4,2x)... with even periods), --multiplex K lets a
/// hand throw up to K balls at once, --jugglers J lists passing patterns (<3p|3p>...).
/// With --multiplex, as in Juggling Lab, a hand catches balls together only from one
/// multiplexed throw (holds aside): --simultaneous-catches lifts that; --no-clusters
/// and --true-multiplex narrow the list further. With --jugglers, relabellings of the
/// jugglers are listed once (--juggler-permutations lists them all) and --connected
/// keeps the patterns in which every juggler is linked to the others by passes.
/// --include and --exclude are regular expressions over the pattern's text, written as
/// in Juggling Lab: [ ] ( ) | are plain characters (--exclude '[' drops multiplex);
/// each may be given several times: all includes must match, no exclude may.
/// Patterns are printed as they are found, one per line; --count prints only their
/// number, --json one object {"count": N, "patterns": [...]} (at most 1000000
/// patterns: use --limit or --count beyond). A search has at most 2000000 states.
///
/// Examples: cascade generate --balls 3 --max-throw 5 --period 3;
/// cascade generate --balls 5 --max-throw 7 --prime --count;
/// cascade generate --balls 6 --max-throw 4 --period 2 --jugglers 2
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct GenerateArgs {
    /// Balls, over all jugglers (0 to 1000).
    #[arg(long, value_name = "B")]
    pub balls: u32,

    /// Largest throw value, beats (1 to 35; 2 to 35 with --sync).
    #[arg(long, value_name = "H")]
    pub max_throw: u32,

    /// Period in beats, or a range P1-P2 (1 to 4096; a synchronous pair is 2 beats).
    /// Required unless --prime.
    #[arg(long, value_name = "P|P1-P2", value_parser = parse_period)]
    pub period: Option<(u64, u64)>,

    /// Only patterns through the ground state.
    #[arg(long, conflicts_with = "excited")]
    pub ground: bool,

    /// Only patterns that never pass through the ground state.
    #[arg(long)]
    pub excited: bool,

    /// Only prime patterns (no state visited twice within the period).
    #[arg(long)]
    pub prime: bool,

    /// Synchronous patterns: both hands throw together, even values, 'x' to cross.
    #[arg(long)]
    pub sync: bool,

    /// Most balls one hand throws at once (1 to 7; 1 = no multiplex).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub multiplex: u32,

    /// Jugglers (1 to 8); with more than 1, passing patterns in <..|..>.
    #[arg(long, value_name = "J", default_value_t = 1)]
    pub jugglers: u32,

    /// With --multiplex: let a hand catch balls from different throws at once (squeeze
    /// catches). By default, as in Juggling Lab, the balls a hand catches together
    /// (holds, 2s back into the same hand, aside) come from one multiplexed throw.
    #[arg(long)]
    pub simultaneous_catches: bool,

    /// With --multiplex: no clustered throws (two balls of one multiplex with the same
    /// value to the same hand, as in [33]).
    #[arg(long)]
    pub no_clusters: bool,

    /// With --multiplex: only patterns with a multiplexed throw that holds no ball (no
    /// 2 back into the same hand inside its brackets).
    #[arg(long)]
    pub true_multiplex: bool,

    /// With --jugglers: only patterns in which every juggler's throws reach juggler 1,
    /// directly or through the others.
    #[arg(long)]
    pub connected: bool,

    /// With --jugglers: list every relabelling of the jugglers. By default, as in
    /// Juggling Lab, a pattern is kept when each juggler's throws outrank the next
    /// juggler's by Juggling Lab's score (greater throws first, then throws to another
    /// hand, then passes), so <3p|3p><3|4p><3|3> and <3p|3p><4p|3><3|3> are listed once
    /// (ties keep both).
    #[arg(long)]
    pub juggler_permutations: bool,

    /// Keep only patterns whose text contains a match of this regular expression
    /// (repeatable). As in Juggling Lab, [ ] ( ) | stand for themselves, so siteswap
    /// text is written as it is ('[33]', '<3p|'); write \( \[ \| for their
    /// regular-expression meaning. ^ and $ anchor at the pattern's ends.
    #[arg(long, value_name = "REGEX")]
    pub include: Vec<String>,

    /// Drop patterns whose text contains a match of this regular expression
    /// (repeatable; written as for --include).
    #[arg(long, value_name = "REGEX")]
    pub exclude: Vec<String>,

    /// List every rotation of each pattern (531, 315 and 153).
    #[arg(long)]
    pub rotations: bool,

    /// Print only the number of patterns.
    #[arg(long, conflicts_with = "json")]
    pub count: bool,

    /// Stop after N patterns.
    #[arg(long, value_name = "N")]
    pub limit: Option<u64>,

    /// Print one JSON object: {"count": N, "patterns": [...]}.
    #[arg(long)]
    pub json: bool,
}

/// "5" or "3-7".
fn parse_period(s: &str) -> Result<(u64, u64), String> {
    let num = |t: &str| {
        t.trim().parse::<u64>().map_err(|_| {
            format!("'{s}' is not a period: write P or P1-P2 (whole beats, 1 to 4096)")
        })
    };
    match s.split_once('-') {
        Some((a, b)) => Ok((num(a)?, num(b)?)),
        None => num(s).map(|p| (p, p)),
    }
}

/// The library's spec from the flags.
pub fn spec(a: &GenerateArgs) -> GenerateSpec {
    let mut spec = GenerateSpec::new(a.balls, a.max_throw)
        .prime(a.prime)
        .sync(a.sync)
        .multiplex(a.multiplex)
        .jugglers(a.jugglers)
        .rotations(a.rotations)
        .simultaneous_catches(a.simultaneous_catches)
        .clusters(!a.no_clusters)
        .true_multiplex(a.true_multiplex)
        .connected(a.connected)
        .juggler_permutations(a.juggler_permutations)
        .ground(if a.ground {
            Ground::Ground
        } else if a.excited {
            Ground::Excited
        } else {
            Ground::Any
        });
    if let Some((lo, hi)) = a.period {
        spec = spec.period(lo, hi);
    }
    if let Some(n) = a.limit {
        spec = spec.limit(n);
    }
    spec.include = a.include.clone();
    spec.exclude = a.exclude.clone();
    spec
}

/// Runs `work` with a count of the patterns found so far on stderr (only on a
/// terminal), for a search that prints nothing until it ends.
fn with_progress<T>(work: impl FnOnce(&AtomicU64) -> T) -> T {
    let found = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let show = std::io::stderr().is_terminal();
    std::thread::scope(|s| {
        if show {
            s.spawn(|| {
                let t0 = std::time::Instant::now();
                let mut ticks = 0u32;
                while !stop.load(Ordering::Relaxed) {
                    // a short search ends without waiting out a whole refresh
                    std::thread::sleep(std::time::Duration::from_millis(20));
                    ticks += 1;
                    if ticks % 10 != 0 {
                        continue;
                    }
                    let n = found.load(Ordering::Relaxed);
                    eprint!(
                        "\rsearching: {n} patterns found, {:.0} s ",
                        t0.elapsed().as_secs_f64()
                    );
                    let _ = std::io::stderr().flush();
                }
                eprint!("\r{:width$}\r", "", width = 60);
            });
        }
        let r = work(&found);
        stop.store(true, Ordering::Relaxed);
        r
    })
}

pub fn run_generate(a: GenerateArgs) -> Result<(), UserError> {
    let spec = spec(&a);
    if a.count || a.json {
        let found = with_progress(|found| generate::generate(&spec, a.count, Some(found)))?;
        if a.json {
            outln!("{}", serde_json::to_string_pretty(&found)?);
        } else {
            outln!("{}", found.count);
        }
        return Ok(());
    }
    // stream: each pattern as it is found (a closed pipe ends the search quietly)
    let mut failed = None;
    generate::generate_each(&spec, |p| match crate::output::emit(format_args!("{p}")) {
        Ok(()) => ControlFlow::Continue(()),
        Err(e) => {
            failed = Some(e);
            ControlFlow::Break(())
        }
    })?;
    match failed {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The shortest throw sequences from the state FROM leaves after one period as written
/// to the one TO starts in, and back: one period of FROM, the way in, one period of TO
/// and the way back, written in a row, form a valid siteswap (printed as 'in a row'). An empty way means none is needed.
/// --all lists every shortest way (at most 10000 each), else the lowest. Both patterns
/// must have the same balls and jugglers; a transition only multiplexes where a pattern
/// does.
///
/// Between vanilla asynchronous patterns (solo or passing, no x) the hands do not
/// matter: a state is the balls landing on each coming beat (111 for 3), and a way is
/// plain throws (4, [43], <3p|4>). Otherwise (synchronous, mixed, x, hand specifiers)
/// the states are hand by hand, per beat (left,right): (1,1)(0,0)(0,1) for (4,2x)*.
/// FROM's state is the one it leaves after one period as written, and TO's is the one
/// it starts in with its first asynchronous throw from the right hand; each beat of
/// the way has its hands explicit: (a,b)! when both hands throw, R4 or L4 when one
/// does, 0 when none, and an R at the end when TO begins asynchronously. Write a
/// pattern ending in * in parentheses when another follows it: ((4,2x)*^1).
///
/// Examples: cascade transition 3 51; cascade transition 531 612 --all --json;
/// cascade transition 3 '(4,2x)*'; cascade transition '<3|3>' '<4p|2p>'
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct TransitionArgs {
    /// The pattern to leave.
    #[arg(value_name = "FROM", allow_hyphen_values = true)]
    pub from: String,

    /// The pattern to enter.
    #[arg(value_name = "TO", allow_hyphen_values = true)]
    pub to: String,

    /// Every shortest way, not only the lowest.
    #[arg(long)]
    pub all: bool,

    /// Print one JSON object (into, back: lists of throw strings).
    #[arg(long)]
    pub json: bool,
}

fn way(w: &str) -> &str {
    if w.is_empty() {
        "(none needed)"
    } else {
        w
    }
}

pub fn run_transition(a: TransitionArgs) -> Result<(), UserError> {
    let t: Transition = transition::transition(&a.from, &a.to, a.all)?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&t)?);
        return Ok(());
    }
    let plural = |n: u64| if n == 1 { "" } else { "s" };
    outln!(
        "from            {} (the way in starts from state {})",
        t.from,
        t.from_state
    );
    outln!("to              {} (starts in state {})", t.to, t.to_state);
    for w in &t.into {
        outln!(
            "into            {:<16} {} throw{}",
            way(w),
            t.into_beats,
            plural(t.into_beats)
        );
    }
    for w in &t.back {
        outln!(
            "back            {:<16} {} throw{}",
            way(w),
            t.back_beats,
            plural(t.back_beats)
        );
    }
    outln!("in a row        {} ({} balls)", t.in_a_row, t.balls);
    if t.truncated {
        outln!(
            "(more than {} ways: the lists stop there)",
            transition::MAX_LISTED
        );
    }
    Ok(())
}
