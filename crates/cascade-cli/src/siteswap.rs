//! `cascade siteswap` and `cascade pattern`: siteswap notation, and patterns flown with
//! real flight physics.

use crate::flags::named;
use crate::model_flags::ModelFlags;
use crate::outln;
use crate::output::{check_write, sig, AtomicFile};
use crate::UserError;
use cascade::param::Param;
use cascade::pattern::juggle::{Dwell, Hands, Juggle, JuggleError, JugglerPlace, Timing};
use cascade::pattern::report::{self, PatternReport};
use cascade::pattern::siteswap::{analyze, Analysis, PatternError, ValidSiteswap};
use clap::Args;
use std::path::PathBuf;

/// Analyze a siteswap: validity (and why not), balls, period, states, ground state,
/// primality and orbits.
///
/// Notation (Juggling Lab's): async throws 0-9, a-z (a = 10) and {49} for any value;
/// multiplex [..] (with / between throws: [3p/2]); sync pairs (a,b), left hand first,
/// with x for a crossing throw and ! for a pair that takes one beat, mixed freely with
/// async throws; R / L before an async throw for its hand; a trailing * for the repeat
/// with hands swapped; (531^2) for a repeated subpattern; passing <a|b|...> with p (to
/// the next juggler) or pN (to juggler N) after the value and its x; throw modifiers B
/// (bounce; BB twice; then L, F, HL or HF), F, H (hold), T (throw a 2); at most 20000
/// characters. Hands are 0 right, 1 left. States count the balls landing on each coming
/// beat with the same digits, then {36}, {37}, ...: async "11100", sync "(left,right)",
/// one per juggler in <..|..>. Exit code 0 for a valid pattern, 1 for a well-formed but
/// invalid one, 2 for one that cannot be parsed.
///
/// Examples: cascade siteswap 531; cascade siteswap '(4,2x)*' --json;
/// cascade siteswap '<3p|3p><3|3>'; cascade siteswap '41x(4x,3)'
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct SiteswapArgs {
    /// The pattern: at most 20000 characters. Its states count the balls landing on each
    /// coming beat as 0-9, a-z (10-35), then {36}, {37}, ...
    #[arg(value_name = "PATTERN", allow_hyphen_values = true)]
    pub pattern: String,

    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn print_analysis(a: &Analysis) -> Result<(), UserError> {
    outln!("pattern         {}", a.pattern);
    if a.valid {
        outln!(
            "valid           {} balls, period {} beats{}",
            a.balls.unwrap_or(0),
            a.period,
            if a.minimal_period != a.period {
                format!(" (repeats every {})", a.minimal_period)
            } else {
                String::new()
            }
        );
        let mut kind = if a.synchronous {
            "synchronous".to_string()
        } else if a.vanilla && !a.multiplex {
            "asynchronous (vanilla)".to_string()
        } else if a.vanilla {
            "asynchronous".to_string()
        } else {
            "mixed (asynchronous throws with pairs or hand specifiers)".to_string()
        };
        if a.multiplex {
            kind.push_str(", multiplex");
        }
        if a.jugglers > 1 {
            kind.push_str(&format!(", passing between {} jugglers", a.jugglers));
        }
        outln!("kind            {kind}");
        outln!(
            "state           {} ({}), {}",
            if a.ground_state {
                "ground state"
            } else {
                "excited"
            },
            a.ground.as_deref().unwrap_or(""),
            if a.prime {
                "prime"
            } else {
                "composite (visits a state twice)"
            }
        );
        outln!("states          {}", a.states.join(" -> "));
        for o in &a.orbits {
            outln!(
                "orbit           {} ({} ball{})",
                o.throws.join(" "),
                o.balls,
                if o.balls == 1 { "" } else { "s" }
            );
        }
    } else {
        let at = a
            .position
            .map(|p| format!(" (at position {p})"))
            .unwrap_or_default();
        outln!("invalid         {}{at}", a.reason.as_deref().unwrap_or(""));
    }
    Ok(())
}

/// Runs `cascade siteswap`; returns the exit code (0 valid, 1 invalid).
pub fn run_siteswap(a: SiteswapArgs) -> Result<u8, UserError> {
    let an = analyze(&a.pattern).map_err(|source| PatternError::Unreadable {
        pattern: a.pattern.clone(),
        source,
    })?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&an)?);
    } else {
        print_analysis(&an)?;
    }
    Ok(if an.valid { 0 } else { 1 })
}

/// Fly a siteswap: the timing with dwell, the launch of every throw (ideal and
/// drag-corrected) aimed in space from its hand's throw point to the catching hand's
/// catch point, and a collision check of all balls in flight (the closest approach of
/// their centres in 3D).
///
/// Hands (x horizontal, y up, z depth): throw points hand-separation apart (hand 0 at
/// x = -w/2, hand 1 at +w/2, y = 0), catches catch-offset further out and catch-height
/// above (below, if negative); each hand's throw and catch points at its own depth z
/// (--depth-offset; default 0, the paper's plane). A throw of value s flies
/// s·beat - dwell.
///
/// Example: cascade pattern 531 --beat 0.25 --dwell-ratio 0.5 --ball beanbag
#[derive(Args, Debug)]
#[command(verbatim_doc_comment)]
pub struct PatternArgs {
    /// The pattern (siteswap): at most 20000 characters. Its states count the balls
    /// landing on each coming beat as 0-9, a-z (10-35), then {36}, {37}, ...
    #[arg(value_name = "PATTERN", allow_hyphen_values = true)]
    pub pattern: String,

    #[command(flatten)]
    pub juggle: JuggleFlags,

    /// Ball radius for the collision check, m (> 0); default: the --ball's radius, else 0.0325.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub ball_radius: Option<f64>,

    /// Hand periods to simulate (> 0): a hand period is the pattern's period in beats, made
    /// even (doubled when odd) so that each hand is back where it began.
    #[arg(
        long,
        value_name = "N",
        default_value_t = report::DEFAULT_PERIODS,
        allow_negative_numbers = true
    )]
    pub periods: f64,

    /// Write every ball's position to this CSV (t_s, ball, x_m, y_m, z_m, state).
    #[arg(long, value_name = "OUT.csv")]
    pub trajectory: Option<PathBuf>,

    /// Sample spacing of --trajectory, s (> 0).
    #[arg(
        long,
        value_name = "S",
        default_value_t = report::DEFAULT_SAMPLE_STEP_S,
        allow_negative_numbers = true
    )]
    pub sample_step: f64,

    #[command(flatten)]
    pub model: ModelFlags,

    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

pub fn run_pattern(a: PatternArgs) -> Result<(), UserError> {
    let report = pattern_report(&a)?;
    if let Some(path) = &a.trajectory {
        let mut f = AtomicFile::create(path)?;
        check_write(report.write_trajectory_csv(f.writer()))?;
        f.commit()?;
    }

    if a.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    print_pattern(&report)
}

/// The report the flags ask for (the one library call of `cascade pattern`).
pub fn pattern_report(a: &PatternArgs) -> Result<PatternReport, UserError> {
    let juggle = planned(&a.pattern, &a.juggle, &a.model)?;
    let mut report = juggle
        .report()
        .periods(a.periods)
        .sample_step_s(a.sample_step);
    if let Some(r) = a.ball_radius {
        report = report.ball_radius_m(r);
    }
    let report = report.run().map_err(|e| match e {
        JuggleError::TooManySamples { .. } => {
            UserError::new("--periods / --sample-step asks for more than 10 000 000 ball positions (sample times × balls)")
        }
        e => named(e, &[(Param::SampleStep, "--sample-step")]),
    })?;
    Ok(report)
}

/// `pattern` planned with the timing, hands and model the flags give (errors name them):
/// what `pattern`, `robot` and `export` start from.
pub fn planned(
    pattern: &str,
    flags: &JuggleFlags,
    model: &ModelFlags,
) -> Result<Juggle, UserError> {
    let siteswap = ValidSiteswap::parse(pattern)?;
    let (timing, hands) = flags.timing_and_hands()?;
    let model = model.model()?;
    Juggle::new(siteswap, timing, hands, model).map_err(|e| juggle_error(e, &timing))
}

/// The text of `cascade pattern`.
fn print_pattern(report: &PatternReport) -> Result<(), UserError> {
    print_analysis(&report.analysis)?;
    let (t, sh) = (&report.timing, &report.shannon);
    outln!(
        "timing          beat {} s, dwell {} s (ratio {}), vacant {} s",
        sig(t.beat_s, 6),
        sig(t.dwell_s, 6),
        sig(t.dwell_ratio, 4),
        sig(t.vacant_s, 6)
    );
    if sh.uniform {
        outln!(
            "Shannon         (F + D)·H = {} s, (V + D)·N = {} s: {}",
            sig(sh.lhs_f_plus_d_times_h, 8),
            sig(sh.rhs_v_plus_d_times_n, 8),
            if sh.holds { "holds" } else { "FAILS" }
        );
    }
    let hands = &report.hands;
    // the 3D settings are named where they differ from the paper's plane
    let mut extra = String::new();
    if hands.catch_height_m() != 0.0 {
        extra += &format!(", {} m above the throws", hands.catch_height_m());
    }
    let planar = hands.is_planar();
    let jugglers = report.analysis.jugglers;
    if !planar && jugglers == 1 {
        let z = hands.depth_offset_m();
        extra += &format!(", hands at depths {} m and {} m", z[0], z[1]);
    }
    if jugglers > 1 {
        let places = hands.jugglers_at();
        let at = if places.is_empty() {
            format!("{} m apart facing each other", hands.passing_distance_m())
        } else {
            let each: Vec<String> = places
                .iter()
                .map(|p| format!("({}, {}) m facing {}°", p.x_m, p.z_m, p.facing_deg))
                .collect();
            format!("at {}", each.join(", "))
        };
        extra +=
            &format!(", {jugglers} jugglers {at} (hand 2j: juggler j's right, 2j + 1 its left)");
    }
    outln!(
        "hands           throw points {} m apart, catches {} m further out{extra}; model {}",
        hands.separation_m(),
        hands.catch_offset_m(),
        report.model
    );
    let azimuth_head = if planar { "" } else { "  azimuth °" };
    outln!("throw  hand  beat  flight s  distance m  speed m/s  angle °   apex m   ideal m/s  ideal °   Δspeed %  Δangle °{azimuth_head}");
    let period = report.analysis.period;
    for p in report
        .throws
        .iter()
        .filter(|p| p.value > 0 && p.beat < period)
    {
        let apex = p
            .apex_height_m
            .map_or(format!("{:>7}", "-"), |a| format!("{a:>7.4}"));
        let azimuth = if planar {
            String::new()
        } else {
            format!("  {:>9.3}", p.azimuth_deg)
        };
        outln!(
            "{:<6} {:>4} {:>5}  {:>8.4}  {:>10.3}  {:>9.4}  {:>7.3}  {apex}  {:>9.4}  {:>7.3}  {:>+8.3}  {:>+8.4}{azimuth}",
            p.label,
            p.hand,
            p.beat,
            p.flight_time_s,
            p.distance_m,
            p.speed_m_s,
            p.angle_deg,
            p.ideal_speed_m_s,
            p.ideal_angle_deg,
            p.speed_correction_percent,
            p.angle_correction_deg
        );
    }
    let c = &report.collision;
    match c.closest {
        Some(cl) => {
            let z = if planar {
                String::new()
            } else {
                format!(", z = {} m", sig(cl.z_m, 4))
            };
            outln!(
                "closest         balls {} and {}: {} m apart at t = {} s, at x = {} m, y = {} m{z} (ball radius {} m)",
                cl.balls[0],
                cl.balls[1],
                sig(cl.distance_m, 4),
                sig(cl.t_s, 5),
                sig(cl.x_m, 4),
                sig(cl.y_m, 4),
                c.ball_radius_m
            );
            if c.touching {
                outln!(
                    "warning: balls {} and {} collide in flight (closer than one diameter, {} m)",
                    cl.balls[0],
                    cl.balls[1],
                    2.0 * c.ball_radius_m
                );
            } else {
                outln!("collisions      none (closest approach above one diameter)");
            }
        }
        None => outln!("collisions      none (never two balls in flight at once)"),
    }
    Ok(())
}

/// A planning failure, under the flags that set what it names: the flight time and the
/// two points of a throw come from the timing and hand flags.
pub fn juggle_error(e: JuggleError, timing: &Timing) -> UserError {
    match e {
        JuggleError::Design {
            value,
            hand,
            source,
        } => UserError::new(format!(
            "throw {value} from hand {hand}: {source}; it flies {value} × --beat {} s - dwell {} s \
             between the points of --hand-separation, --catch-offset, --catch-height, --depth-offset",
            timing.beat_s(),
            timing.dwell_s()
        )),
        e => e.into(),
    }
}

/// The timing and hand flags of `pattern` and `montecarlo`.
#[derive(Args, Debug, Clone)]
pub struct JuggleFlags {
    /// Beat b, s (> 0): time between successive throws.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub beat: f64,

    /// Dwell as a ratio of the hand's cycle, r = D/(D+V) in [0, 1); D = 2·r·beat.
    #[arg(
        long,
        value_name = "R",
        allow_negative_numbers = true,
        conflicts_with = "dwell"
    )]
    pub dwell_ratio: Option<f64>,

    /// Dwell D, s, in [0, 2·beat). Default 0 (the paper's model).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub dwell: Option<f64>,

    /// Throw 1s early, as Juggling Lab does: a 1 that the dwell leaves less than half a
    /// beat of flight leaves D - beat/2 before its beat and flies half a beat (off: every
    /// throw leaves on its beat, and a dwell that leaves a 1 no flight is refused).
    #[arg(long)]
    pub early_ones: bool,

    #[command(flatten)]
    pub hands: HandFlags,
}

/// The hand flags of `pattern`, `montecarlo` and `animate`.
#[derive(Args, Debug, Clone)]
pub struct HandFlags {
    /// Distance between the hands' throw points, m (≥ 0).
    #[arg(
        long,
        value_name = "M",
        default_value_t = Hands::DEFAULT_SEPARATION_M,
        allow_negative_numbers = true
    )]
    pub hand_separation: f64,

    /// How far outside its throw point each hand catches, m (≥ 0).
    #[arg(
        long,
        value_name = "M",
        default_value_t = Hands::DEFAULT_CATCH_OFFSET_M,
        allow_negative_numbers = true
    )]
    pub catch_offset: f64,

    /// Height of the catch points above the throw points, m (negative: below), in
    /// [-1e6, 1e6]. Default 0: the paper's catch at release height.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub catch_height: f64,

    /// Depth z of each hand's throw and catch points, m, in [-10, 10]. One value Z puts
    /// hand 0 (at -x) at z = -Z and hand 1 at z = +Z (mirrored: the layout turned half a
    /// turn about the vertical maps each hand onto the other); two values Z0,Z1 give hand
    /// 0's and hand 1's. Default 0: the paper's plane.
    #[arg(
        long,
        value_name = "Z|Z0,Z1",
        value_delimiter = ',',
        allow_negative_numbers = true,
        num_args = 1..=2,
        action = clap::ArgAction::Set
    )]
    pub depth_offset: Vec<f64>,

    /// Passing patterns: the distance between two jugglers, m (in (0, 50]); several
    /// stand on a circle of this diameter, facing its centre, juggler 1 facing +z.
    #[arg(
        long,
        value_name = "M",
        default_value_t = Hands::DEFAULT_PASSING_DISTANCE_M,
        allow_negative_numbers = true
    )]
    pub passing_distance: f64,

    /// Passing patterns: where juggler 1, 2, ... stands and faces, one X,Z,FACING per
    /// juggler in order (m, m, degrees from +x toward +z: 90 faces +z, the viewer);
    /// instead of the circle of --passing-distance.
    #[arg(long, value_name = "X,Z,FACING", value_parser = parse_place, allow_negative_numbers = true)]
    pub juggler_at: Vec<JugglerPlace>,

    /// Bounced throws (B): the floor's height relative to the throw points, m (in
    /// [-1000, 0)).
    #[arg(
        long,
        value_name = "M",
        default_value_t = cascade::pattern::bounce::DEFAULT_FLOOR_HEIGHT_M,
        allow_negative_numbers = true
    )]
    pub floor_height: f64,

    /// Bounced throws: the coefficient of restitution, the vertical speed a bounce keeps
    /// (in (0, 1]; default √0.9 = 0.9487: 90 % of the energy, as Juggling Lab).
    #[arg(
        long,
        value_name = "E",
        default_value_t = cascade::pattern::bounce::DEFAULT_RESTITUTION,
        allow_negative_numbers = true
    )]
    pub restitution: f64,
}

impl JuggleFlags {
    /// The timing and hand geometry, checked by the library (errors name the flags).
    pub fn timing_and_hands(&self) -> Result<(Timing, Hands), UserError> {
        let dwell = match (self.dwell_ratio, self.dwell) {
            (Some(r), _) => Dwell::Ratio(r),
            (None, Some(d)) => Dwell::Seconds(d),
            (None, None) => Dwell::Seconds(0.0),
        };
        let timing = Timing::new(self.beat, dwell)?.with_early_ones(self.early_ones);
        Ok((timing, self.hands.hands()?))
    }
}

/// "X,Z,FACING" (m, m, degrees).
fn parse_place(s: &str) -> Result<JugglerPlace, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("'{s}' is not X,Z,FACING (three numbers: m, m, degrees)"))?;
    match v[..] {
        [x_m, z_m, facing_deg] => Ok(JugglerPlace {
            facing_deg,
            x_m,
            z_m,
        }),
        _ => Err(format!(
            "'{s}' is not X,Z,FACING (three numbers: m, m, degrees)"
        )),
    }
}

impl HandFlags {
    /// Hand 0's and hand 1's depths.
    pub fn depths(&self) -> Result<[f64; 2], UserError> {
        Ok(match self.depth_offset[..] {
            [] => [0.0; 2],
            [z] => [-Param::DepthOffset.check(z)?, z],
            [z0, z1] => [z0, z1],
            _ => {
                return Err(UserError::new(format!(
                    "--depth-offset takes one value Z (hands at -Z and +Z) or two, Z0,Z1; got {}",
                    self.depth_offset.len()
                )))
            }
        })
    }

    /// The hand geometry, checked by the library (errors name the flags).
    pub fn hands(&self) -> Result<Hands, UserError> {
        let depth = self.depths()?;
        let hands = Hands::builder()
            .separation_m(self.hand_separation)
            .catch_offset_m(self.catch_offset)
            .catch_height_m(self.catch_height)
            .depth_offset_m(depth)
            .passing_distance_m(self.passing_distance)
            .floor_height_m(self.floor_height)
            .restitution(self.restitution)
            .jugglers_at(self.juggler_at.clone())
            .build()?;
        Ok(hands)
    }
}
