//! The commands behind the command line, as library functions: each reads its inputs, runs the
//! pipeline of [`crate::assess`] and writes its outputs atomically (a temporary folder renamed
//! into place), so that `main.rs` only parses flags and maps results to exit codes.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::assess::{self, AssessSettings, Assessment, FlightSummary, Summary};
use crate::error::{Error, Result};
use crate::geofence::{ZoneIndex, ZoneSet};
use crate::outcome::{Decision, FlightStatus};
use crate::output::{self, event_point, rfc3339};
use crate::plan::{DescentSpec, FlightPlan};
use crate::report::{
    self, FileHash, LandingPoint, Manifest, OutputDir, PathSample, Provenance, ReportData,
    TemplateTexts, ZoneOutline,
};
use crate::weather::Weather;

mod shard;
mod window;

pub use shard::{SHARD_FILE, Shard, merge};
pub use window::{WindowOptions, WindowRun, WindowSlot, parse_duration, window};

/// The options of `habrisk assess`, as recorded in the manifest for `verify`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AssessOptions {
    pub plan: PathBuf,
    pub zones: Vec<PathBuf>,
    pub weather: Vec<PathBuf>,
    pub members: Option<u64>,
    pub seed: Option<u64>,
    pub out: Option<PathBuf>,
    pub force: bool,
    pub confidence: Option<f64>,
    pub threads: Option<usize>,
    pub template: Option<PathBuf>,
    pub basemap: Option<PathBuf>,
    pub command_line: Vec<String>,
    /// `--until-decided`: sequential looks up to `max_members`.
    #[serde(default)]
    pub until_decided: bool,
    #[serde(default)]
    pub max_members: Option<u64>,
    /// `--shard K/N`: run only the members i with i % N == K.
    #[serde(default)]
    pub shard: Option<Shard>,
}

/// What `assess` hands back to the command line.
pub struct AssessRun {
    pub decision: Decision,
    pub summary_json: String,
    /// A human table for the terminal.
    pub table: String,
    pub out: PathBuf,
}

/// The outputs of `assess`, in the order they are written.
pub const ASSESS_OUTPUTS: [&str; 6] = [
    "summary.json",
    "zones.csv",
    "members.csv",
    "landings.geojson",
    "paths.kml",
    "report.pdf",
];

/// The zone folder used when `--zones` is not given: `zones/` in the current folder, else the
/// one shipped beside the crate's sources.
pub fn default_zone_paths() -> Vec<PathBuf> {
    let here = PathBuf::from("zones");
    if here.is_dir() {
        vec![here]
    } else {
        vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("zones")]
    }
}

/// The output folder used when `--out` is not given: `out/<plan file stem>`.
fn default_out(plan: &Path) -> PathBuf {
    let stem = plan
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "assessment".to_string());
    PathBuf::from("out").join(stem)
}

/// A progress bar on stderr counting `unit` (indicatif draws nothing when stderr is not a
/// terminal).
fn progress_bar(len: u64, show: bool, unit: &str) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{{prefix}} [{{bar:40}}] {{pos}}/{{len}} {unit} ({{per_sec}}, {{eta}} left)"
    )) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix("habrisk");
    bar
}

/// A path made absolute against the current folder (left as it is if that fails).
fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

/// The options with every input path absolute and the default zones filled in: what the run
/// reads, records in its provenance and `verify` re-runs, wherever it is started from.
fn resolved(opts: &AssessOptions) -> AssessOptions {
    let zones = if opts.zones.is_empty() {
        default_zone_paths()
    } else {
        opts.zones.clone()
    };
    AssessOptions {
        plan: absolute(&opts.plan),
        zones: zones.iter().map(|p| absolute(p)).collect(),
        weather: opts.weather.iter().map(|p| absolute(p)).collect(),
        template: opts.template.as_deref().map(absolute),
        basemap: opts.basemap.as_deref().map(absolute),
        ..opts.clone()
    }
}

/// The inputs of an assessment, loaded.
struct Loaded {
    plan: FlightPlan,
    zones: ZoneSet,
    template: TemplateTexts,
    basemap: Vec<geo::LineString<f64>>,
    weather: Box<dyn Weather>,
}

/// Load everything `opts` (resolved) names.
fn load_inputs(opts: &AssessOptions) -> Result<Loaded> {
    let plan = FlightPlan::load(&opts.plan)?;
    let zones = ZoneSet::load(&opts.zones)?;
    let template = match &opts.template {
        Some(p) => TemplateTexts::load(p)?,
        None => TemplateTexts::shipped()?,
    };
    let basemap = match &opts.basemap {
        Some(p) => report::load_basemap(p)?,
        None => Vec::new(),
    };
    let weather = assess::load_weather(&plan, &opts.weather)?;
    Ok(Loaded {
        plan,
        zones,
        template,
        basemap,
        weather,
    })
}

/// The command-line checks shared by `assess` and its variants.
fn check_options(opts: &AssessOptions) -> Result<()> {
    if opts.until_decided && opts.max_members.is_none() {
        return Err(Error::input(
            "command line",
            "--until-decided",
            "needs --max-members M: the looks are fixed before the first member runs",
        ));
    }
    if opts.max_members.is_some() && !opts.until_decided {
        return Err(Error::input(
            "command line",
            "--max-members",
            "only means something with --until-decided",
        ));
    }
    if opts.until_decided && opts.shard.is_some() {
        return Err(Error::input(
            "command line",
            "--shard",
            "cannot be combined with --until-decided (the looks need every member's outcome): run fixed-size shards and merge them",
        ));
    }
    check_run_flags(opts.members, opts.confidence, opts.threads)
}

/// The checks of the flags every ensemble command shares (`--members`, `--confidence`,
/// `--threads`), before anything is loaded.
pub(crate) fn check_run_flags(
    members: Option<u64>,
    confidence: Option<f64>,
    threads: Option<usize>,
) -> Result<()> {
    if members == Some(0) {
        return Err(Error::input(
            "command line",
            "--members",
            "need at least 1 member",
        ));
    }
    if let Some(n) = threads
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(Error::input(
            "command line",
            "--threads",
            format!("{n} threads: use 1 to {MAX_THREADS}"),
        ));
    }
    if let Some(c) = confidence
        && !(c > 0.5 && c < 1.0)
    {
        return Err(Error::input(
            "command line",
            "--confidence",
            format!("{c} is not between 0.5 and 1 (exclusive)"),
        ));
    }
    Ok(())
}

/// Most worker threads `--threads` accepts (far beyond any machine's cores; a larger number is a
/// typo that would only make thousands of idle threads).
pub const MAX_THREADS: usize = 1024;

/// `habrisk assess` (with `--shard K/N`: one slice of the members, see [`shard`]).
pub fn assess(opts: &AssessOptions, show_progress: bool) -> Result<AssessRun> {
    check_options(opts)?;
    let opts = &resolved(opts);
    let inputs = load_inputs(opts)?;
    if opts.shard.is_some() {
        return shard::run_shard(opts, inputs, show_progress);
    }
    let Loaded {
        plan,
        zones,
        template,
        basemap,
        weather,
    } = inputs;
    let out_target = opts.out.clone().unwrap_or_else(|| default_out(&opts.plan));
    // Refuse an existing folder before the long run, not after.
    let out = OutputDir::create(&out_target, opts.force)?;
    let index = ZoneIndex::new(&zones);
    let settings = AssessSettings {
        members: opts.members,
        seed: opts.seed,
        confidence: opts.confidence,
        threads: opts.threads,
        until_decided_max: opts.max_members.filter(|_| opts.until_decided),
    };
    // ≥ 1: the plan refuses 0 members and check_run_flags refuses `--members 0`.
    let members = settings.members.unwrap_or(plan.members);
    let bar = progress_bar(
        settings.until_decided_max.unwrap_or(members).max(members),
        show_progress,
        "members",
    );
    let a = assess::assess(&plan, weather.as_ref(), &zones, &index, &settings, &|n| {
        bar.inc(n)
    })?;
    bar.finish_and_clear();
    write_assessment(
        out,
        opts,
        &plan,
        &zones,
        weather.as_ref(),
        template,
        basemap,
        &a,
    )
}

/// Write every output of an assessment into `out` and commit it (shared by `assess` and
/// `merge`, so that both give the same files).
#[allow(clippy::too_many_arguments)]
fn write_assessment(
    out: OutputDir,
    opts: &AssessOptions,
    plan: &FlightPlan,
    zones: &ZoneSet,
    weather: &dyn Weather,
    template: TemplateTexts,
    basemap: Vec<geo::LineString<f64>>,
    a: &Assessment,
) -> Result<AssessRun> {
    let summary_json = to_json(&a.summary)?;
    out.write("summary.json", &summary_json)?;
    out.write("zones.csv", output::zones_csv(&a.summary.zones))?;
    out.write("members.csv", output::members_csv(&a.outcomes, &a.zone_ids))?;

    let mut inputs = vec![hash_input("plan", &opts.plan)?];
    for f in &zones.files {
        inputs.push(hash_input("zones", f)?);
    }
    for f in &a.summary.weather.files {
        inputs.push(hash_input("weather", Path::new(f))?);
    }
    if let Some(t) = &opts.template {
        inputs.push(hash_input("template", t)?);
    }
    if let Some(b) = &opts.basemap {
        inputs.push(hash_input("basemap", b)?);
    }
    let mut data = report_data(plan, a, zones, weather, template, basemap);
    data.provenance = Provenance {
        inputs,
        outputs: Vec::new(),
        command_line: opts.command_line.clone(),
        version: crate::VERSION.to_string(),
        seed: a.summary.seed,
    };
    report::write::write_report_files(
        &out,
        &mut data,
        &ASSESS_OUTPUTS[..3],
        Some(recorded_options(opts)?),
    )?;
    let out_path = out.commit()?;
    let table = summary_table(&a.summary, &out_path);
    Ok(AssessRun {
        decision: a.summary.decision,
        summary_json,
        table,
        out: out_path,
    })
}

/// The options as `verify` re-runs them: no output folder, no thread count (results do not
/// depend on it).
fn recorded_options(opts: &AssessOptions) -> Result<serde_json::Value> {
    let recorded = AssessOptions {
        out: None,
        force: false,
        threads: None,
        ..opts.clone()
    };
    serde_json::to_value(recorded).map_err(|e| Error::Internal(format!("options to JSON: {e}")))
}

fn hash_input(role: &str, path: &Path) -> Result<FileHash> {
    Ok(FileHash {
        role: role.to_string(),
        path: path.display().to_string(),
        sha256: report::sha256_file(path)?,
    })
}

fn to_json<T: Serialize>(value: &T) -> Result<String> {
    let mut s =
        serde_json::to_string_pretty(value).map_err(|e| Error::Internal(format!("JSON: {e}")))?;
    s.push('\n');
    Ok(s)
}

fn sample(p: &crate::flight::PathPoint, launch_unix_s: f64) -> PathSample {
    PathSample {
        t_s: p.time_unix_s - launch_unix_s,
        lat: p.lat_deg,
        lon: p.lon_deg,
        alt_m: p.alt_m,
        pressure_pa: p.pressure_pa.is_finite().then_some(p.pressure_pa),
    }
}

/// The report's plain data from an assessment.
fn report_data(
    plan: &FlightPlan,
    a: &Assessment,
    zones: &ZoneSet,
    weather: &dyn Weather,
    texts: TemplateTexts,
    basemap: Vec<geo::LineString<f64>>,
) -> ReportData {
    let t0 = plan.launch.time_unix_s();
    let s = &a.summary;
    let info = weather.info();
    let launch = match &s.nominal {
        Some(n) => n.launch.clone(),
        None => event_point(
            &crate::flight::PathPoint {
                time_unix_s: t0,
                lat_deg: plan.launch.latitude_deg,
                lon_deg: plan.launch.longitude_deg,
                alt_m: plan.launch.altitude_m.unwrap_or(0.0),
                pressure_pa: f64::NAN,
                terrain_m: f64::NAN,
            },
            t0,
        ),
    };
    let payload = match (plan.payload_mass_kg, plan.descent) {
        (Some(m), Some(DescentSpec::SeaLevelRate { mps })) => {
            format!("{m} kg; parachute {mps} m/s at sea level")
        }
        (Some(m), Some(DescentSpec::BallisticCoefficient { m2_per_kg })) => {
            format!("{m} kg; parachute BC {m2_per_kg} m²/kg")
        }
        _ => "not modelled (standard profile)".to_string(),
    };
    ReportData {
        title: "habrisk pre-flight assessment".to_string(),
        decision: s.decision,
        synthetic_weather: info.synthetic,
        launch,
        balloon: s.profile.clone(),
        payload,
        weather: match &info.run {
            Some(run) => format!("{} (run {run})", info.description),
            None => info.description.clone(),
        },
        members: s.members,
        unknown: s.unknown,
        seed: s.seed,
        confidence: s.confidence,
        alpha_per_zone: s.alpha_per_zone,
        zones: s.zones.clone(),
        any_restricted: s.any_restricted,
        zone_outlines: zones
            .zones
            .iter()
            .map(|z| ZoneOutline {
                id: z.id.clone(),
                name: z.name.clone(),
                kind: z.kind,
                footprint: z.footprint.clone(),
            })
            .collect(),
        nominal_path: a
            .nominal_track
            .iter()
            .map(|p| sample(&p.point, t0))
            .collect(),
        sample_paths: a
            .outcomes
            .iter()
            .filter_map(|o| {
                o.path
                    .as_ref()
                    .map(|p| p.iter().map(|q| sample(q, o.launch.time_unix_s)).collect())
            })
            .collect(),
        landings: a
            .outcomes
            .iter()
            .filter(|o| o.end.lat_deg.is_finite())
            .map(|o| LandingPoint {
                member: o.member,
                lat: o.end.lat_deg,
                lon: o.end.lon_deg,
                status: o.status,
                time: rfc3339(o.end.time_unix_s),
            })
            .collect(),
        burst_altitudes_m: a
            .outcomes
            .iter()
            .filter_map(|o| o.burst.map(|b| b.alt_m))
            .collect(),
        flight_times_s: a
            .outcomes
            .iter()
            .filter(|o| o.status == FlightStatus::Landed)
            .map(|o| o.end.time_unix_s - o.launch.time_unix_s)
            .collect(),
        dispersion: s.landing.clone(),
        basemap,
        assumptions: assumptions(plan, s),
        provenance: Provenance::default(),
        texts,
    }
}

/// Every setting behind the numbers, for the report's assumptions page.
fn assumptions(plan: &FlightPlan, s: &Summary) -> Vec<(String, String)> {
    let u = &plan.uncertainty;
    let mut v = vec![
        ("profile".to_string(), s.profile.clone()),
        (
            "time step".to_string(),
            format!("{} s (RK4)", plan.flight.time_step_s),
        ),
        (
            "maximum flight time".to_string(),
            format!("{} s", plan.flight.max_duration_s),
        ),
        (
            "thermal model".to_string(),
            if plan.thermal_enabled {
                "on (paper eqs 4–13)"
            } else {
                "off (gas at ambient)"
            }
            .to_string(),
        ),
        (
            "uncertainty".to_string(),
            if u.enabled { "on" } else { "off" }.to_string(),
        ),
    ];
    if u.enabled {
        v.extend([
            ("gas mass sd (relative)".to_string(), u.gas_mass.to_string()),
            ("Cd scale sd".to_string(), u.drag_scale.to_string()),
            (
                "wind direction sd".to_string(),
                format!("{}°", u.wind_direction_deg),
            ),
            ("wind speed factor sd".to_string(), u.wind_speed.to_string()),
            (
                "burst diameter".to_string(),
                format!("Weibull k = {}, scale 1.1212 × nominal", u.burst_shape),
            ),
            (
                "ballistic coefficient sd".to_string(),
                u.ballistic_coefficient.to_string(),
            ),
            (
                "launch time sd".to_string(),
                format!("{} s", u.launch_time_s),
            ),
            (
                "standard profile sds (ascent, burst, descent)".to_string(),
                format!(
                    "{}, {}, {}",
                    u.ascent_rate, u.burst_altitude, u.descent_rate
                ),
            ),
        ]);
    }
    v.push(("confidence".to_string(), s.confidence.to_string()));
    v.push((
        "default threshold".to_string(),
        plan.default_threshold.to_string(),
    ));
    v.push(("seed".to_string(), s.seed.to_string()));
    v.push(("intervals".to_string(), assess::INTERVAL_NOTE.to_string()));
    v
}

/// A terminal table of an assessment.
pub fn summary_table(s: &Summary, out: &Path) -> String {
    use std::fmt::Write;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "habrisk {} — decision: {}",
        s.version,
        s.decision.as_str()
    );
    if let Some(w) = &s.warning {
        let _ = writeln!(t, "WARNING: {w}");
    }
    let _ = writeln!(
        t,
        "{} members ({} landed, {} left the weather, {} still aloft at the time limit), seed {}, confidence {}, one-sided level per zone {:.5}",
        s.members,
        s.status.landed,
        s.status.left_coverage,
        s.status.max_time,
        s.seed,
        s.confidence,
        s.alpha_per_zone
    );
    let _ = writeln!(
        t,
        "{:<14} {:<20} {:>9}  {:<30} {:<30} {:>8}  decision",
        "zone", "kind", "threshold", "entry p [interval]", "landing p [interval]", "bound"
    );
    for z in &s.zones {
        let _ = writeln!(
            t,
            "{:<14} {:<20} {:>9}  {:<30} {:<30} {:>8.5}  {}",
            z.id,
            z.kind.as_str(),
            z.threshold,
            format!("{:.4} [{:.4}, {:.4}]", z.entry.p, z.entry.lo, z.entry.hi),
            format!(
                "{:.4} [{:.4}, {:.4}]",
                z.landing.p, z.landing.lo, z.landing.hi
            ),
            z.bound,
            z.decision.as_str()
        );
    }
    let _ = writeln!(
        t,
        "any restricted airspace entered: {:.4} [{:.4}, {:.4}] ({} members)",
        s.any_restricted.p, s.any_restricted.lo, s.any_restricted.hi, s.any_restricted.k
    );
    if let Some(q) = &s.sequential {
        let _ = writeln!(
            t,
            "sequential: {} of {} planned looks taken (looks at {} members, up to {}), α per look {:.5}{}",
            q.looks_taken,
            q.looks_planned,
            q.looks
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            q.max_members,
            q.alpha_per_look,
            if q.looks_taken < q.looks_planned {
                "; stopped early: every zone decided"
            } else {
                ""
            }
        );
    }
    if let Some(n) = s.members_to_decide {
        let _ = writeln!(t, "about {n} members would likely decide it");
    }
    if let Some(n) = &s.nominal {
        let _ = writeln!(
            t,
            "nominal flight: {}; burst {}; landing {:.4}°N {:.4}°E at {} after {:.0} min",
            n.status.as_str(),
            n.burst
                .as_ref()
                .map_or("none".to_string(), |b| format!("{:.0} m", b.alt)),
            n.landing.lat,
            n.landing.lon,
            n.landing.time,
            n.flight_time_s / 60.0
        );
    }
    let _ = writeln!(t, "{}", s.note);
    let _ = writeln!(t, "wrote {}", out.display());
    t
}

/// The options of `habrisk simulate`.
#[derive(Clone, Debug, Default)]
pub struct SimulateOptions {
    pub plan: PathBuf,
    pub weather: Vec<PathBuf>,
    pub out: Option<PathBuf>,
    pub force: bool,
}

/// What `simulate` hands back.
pub struct SimulateRun {
    pub summary: FlightSummary,
    pub summary_json: String,
    pub table: String,
    pub out: PathBuf,
}

/// `habrisk simulate`: the nominal flight.
pub fn simulate(opts: &SimulateOptions) -> Result<SimulateRun> {
    let plan = FlightPlan::load(&opts.plan)?;
    let weather = assess::load_weather(&plan, &opts.weather)?;
    let out = OutputDir::create(
        &opts.out.clone().unwrap_or_else(|| {
            let mut p = default_out(&opts.plan);
            p.set_extension("simulate");
            p
        }),
        opts.force,
    )?;
    let (result, track) = assess::nominal_flight(&plan, weather.as_ref())?;
    let summary = FlightSummary::of(&result);
    let summary_json = to_json(&summary)?;
    let t0 = result.launch.point.time_unix_s;
    out.write("trajectory.csv", output::trajectory_csv(&track, t0))?;
    let path: Vec<PathSample> = track.iter().map(|p| sample(&p.point, t0)).collect();
    let name = format!("habrisk nominal flight, launch {}", summary.launch.time);
    out.write("trajectory.kml", report::kml::trajectory_kml(&path, &name))?;
    out.write(
        "trajectory.geojson",
        report::geojson::trajectory_geojson(&path, &name),
    )?;
    out.write("summary.json", &summary_json)?;
    let out_path = out.commit()?;
    let table = format!(
        "nominal flight: {}; launch {} at {:.4}°N {:.4}°E; burst {}; landing {:.4}°N {:.4}°E {:.0} m at {} after {:.0} min\nwrote {}\n",
        summary.status.as_str(),
        summary.launch.time,
        summary.launch.lat,
        summary.launch.lon,
        summary
            .burst
            .as_ref()
            .map_or("none".to_string(), |b| format!(
                "{:.0} m at {}",
                b.alt, b.time
            )),
        summary.landing.lat,
        summary.landing.lon,
        summary.landing.alt,
        summary.landing.time,
        summary.flight_time_s / 60.0,
        out_path.display()
    );
    Ok(SimulateRun {
        summary,
        summary_json,
        table,
        out: out_path,
    })
}

/// `habrisk balloons`.
pub fn balloons(json: bool) -> String {
    if json {
        let rows: Vec<serde_json::Value> = crate::physics::balloons::table()
            .iter()
            .map(|b| {
                serde_json::json!({
                    "code": b.code,
                    "manufacturer": b.manufacturer.name(),
                    "mass_kg": b.mass_kg,
                    "burst_diameter_m": b.burst_diameter_m,
                    "drag_coefficient": b.drag_coefficient,
                })
            })
            .collect();
        let mut s = serde_json::to_string_pretty(&rows).unwrap_or_default();
        s.push('\n');
        s
    } else {
        crate::physics::balloons::balloons_table_text()
    }
}

/// `habrisk verify DIR`: check every archived file's hash, re-run the assessment from the
/// manifest into a temporary folder and compare every output. Exit code 0 when all match, 5 when
/// something does not (each problem is printed by name).
pub fn verify(dir: &Path) -> Result<i32> {
    let manifest = Manifest::read(dir)?;
    let options = manifest.options.clone().ok_or_else(|| {
        Error::input(
            dir.join(report::manifest::MANIFEST_FILE).display(),
            "options",
            "the manifest does not record the assessment's options: cannot re-run it",
        )
    })?;
    let mut opts: AssessOptions = serde_json::from_value(options).map_err(|e| {
        Error::input(
            dir.join(report::manifest::MANIFEST_FILE).display(),
            "options",
            format!("unreadable options: {e}"),
        )
    })?;
    let mut problems = report::verify_outputs(dir, Path::new(""), &manifest);
    let scratch = tempfile::tempdir_in(std::env::temp_dir())
        .map_err(|e| Error::io(std::env::temp_dir().display(), e))?;
    opts.out = Some(scratch.path().join("rerun"));
    opts.force = false;
    opts.command_line = manifest.command_line.clone();
    let rerun = assess(&opts, false)?;
    let rerun_manifest = Manifest::read(&rerun.out)?;
    problems.extend(report::compare_outputs(&manifest, &rerun_manifest));
    if problems.is_empty() {
        println!(
            "verified {}: every input and output hash matches, and a re-run gives the same {} outputs",
            dir.display(),
            manifest.outputs.len()
        );
        Ok(0)
    } else {
        for p in &problems {
            println!("{p}");
        }
        println!("{}: {} problem(s)", dir.display(), problems.len());
        Ok(5)
    }
}
