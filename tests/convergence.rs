//! The default RK4 step meets the convergence criterion of the study (docs/convergence.md,
//! `examples/convergence.rs`): on the starter plan `templates/flight.toml` (physical profile,
//! thermal model on, built-in weather), flown nominally, halving `DEFAULT_TIME_STEP_S` moves the
//! landing by less than 50 m, for a daytime and a night launch, with the starter's k3000 and with
//! the smallest balloon of the table. Deterministic (no timing). The same on the real GFS file:
//! tests/convergence_gfs.rs.
//!
//! Halving only compares the program with itself at two coarse steps; each case is also flown at
//! the study's smallest step, 1.25 s (docs/convergence.md: converged there to the millimetre), as
//! the reference, and the default-step landing must lie within what the study reports for 20 s
//! against 1.25 s on the starter's default (EOSS-calibrated) drag law: 0.076 m by day and
//! 0.498 m at night for the starter, 3.172 m and 4.532 m for the k50; tolerances those figures
//! with about 10 % margin: 0.085, 0.55, 3.5 and 5.0 m. A forward-Euler position and altitude
//! update (a wrong integrator; on Conner's law it still met the 50 m halving criterion for the
//! k50) fails them: 253 m by day and 315 m at night from the reference for the starter, 9.8 m for
//! the k50 by day, 404 m on GFS by day (tests/convergence_gfs.rs), checked 2026-12-17 (on the
//! fit before the refit, whose figures above differ from these by under 1 m) by making
//! that change in src/flight/integrator.rs (`out[i] += h * k1[i]` for the RK4 sum). A refit of the
//! calibration moves these figures: rerun `cargo run --release --example convergence` and the
//! k50 and GFS plans of docs/convergence.md, and update the tolerances with the tables.

use std::path::Path;

use habrisk::assess::{load_weather, nominal_flight};
use habrisk::flight::integrator::FlightResult;
use habrisk::outcome::FlightStatus;
use habrisk::plan::{DEFAULT_TIME_STEP_S, FlightPlan};

/// Great-circle distance (Haversine) on the integrator's sphere, m.
fn haversine_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let (p1, p2) = (lat1.to_radians(), lat2.to_radians());
    let a = ((p2 - p1) / 2.0).sin().powi(2)
        + p1.cos() * p2.cos() * ((lon2 - lon1).to_radians() / 2.0).sin().powi(2);
    2.0 * habrisk::atmosphere::R_EARTH * a.sqrt().min(1.0).asin()
}

fn starter_plan(launch: &str) -> FlightPlan {
    let mut plan = FlightPlan::load(Path::new("templates/flight.toml")).expect("starter plan");
    plan.launch.time = launch.parse().expect("time");
    assert!(plan.thermal_enabled);
    // The study is of the default law, the EOSS calibration (the starter names none).
    assert_eq!(
        plan.balloon.as_ref().map(|b| b.drag),
        Some(habrisk::plan::DragChoice::Calibrated)
    );
    plan
}

fn fly(plan: &FlightPlan, dt: f64) -> (FlightResult, Vec<habrisk::flight::integrator::TrackPoint>) {
    let weather = load_weather(plan, &[]).expect("weather");
    let mut plan = plan.clone();
    plan.flight.time_step_s = dt;
    nominal_flight(&plan, weather.as_ref()).expect("covered launch")
}

/// The starter plan with a 50 g balloon (k50, 0.15 kg neck lift, 50 g payload, 3 m/s): the
/// smallest balloon of the table, whose gas has the shortest thermal time constant.
fn small_balloon_plan(launch: &str) -> FlightPlan {
    let path = Path::new("templates/flight.toml");
    let text = std::fs::read_to_string(path).expect("starter plan");
    let text = text
        .replace("type = \"k3000\"", "type = \"k50\"")
        .replace("gas_mass = 2.657", "neck_lift = 0.15")
        .replace("mass = 7.77", "mass = 0.05")
        .replace("descent_rate = 5.5", "descent_rate = 3.0");
    let mut plan = FlightPlan::parse(&text, path).expect("small-balloon plan");
    assert_eq!(
        plan.balloon.as_ref().and_then(|b| b.type_code.as_deref()),
        Some("k50")
    );
    plan.launch.time = launch.parse().expect("time");
    plan
}

/// The study's smallest step, s: its landings agree with the 2.5 s ones to 1 mm (day) and
/// 8 mm (k50 at night), docs/convergence.md.
const REFERENCE_STEP_S: f64 = 1.25;

fn check(launch: &str, tolerance_m: f64) {
    check_plan(&starter_plan(launch), launch, "k3000", tolerance_m);
}

fn check_plan(plan: &FlightPlan, launch: &str, code: &str, tolerance_m: f64) {
    let plan = plan.clone();
    let (a, _) = fly(&plan, DEFAULT_TIME_STEP_S);
    let (reference, _) = fly(&plan, REFERENCE_STEP_S);
    assert_eq!(reference.status, FlightStatus::Landed);
    let error = haversine_m(
        a.end.point.lat_deg,
        a.end.point.lon_deg,
        reference.end.point.lat_deg,
        reference.end.point.lon_deg,
    );
    eprintln!("{launch} {code}: landing {error:.3} m from the {REFERENCE_STEP_S} s reference");
    assert!(
        error < tolerance_m,
        "{launch} {code}: {error} m from the converged reference (tolerance {tolerance_m} m)"
    );
    let (b, track) = fly(&plan, DEFAULT_TIME_STEP_S / 2.0);
    assert_eq!(a.status, FlightStatus::Landed);
    assert_eq!(b.status, FlightStatus::Landed);
    let shift = haversine_m(
        a.end.point.lat_deg,
        a.end.point.lon_deg,
        b.end.point.lat_deg,
        b.end.point.lon_deg,
    );
    eprintln!("{launch}: landing moves {shift:.3} m when {DEFAULT_TIME_STEP_S} s halves");
    assert!(shift < 50.0, "{launch}: {shift} m");
    // The burst is located inside its step: the balloon is then at its burst diameter.
    let burst = b.burst.expect("burst");
    // The nominal flight flies the median of the burst distribution (issue 12 fix 4a).
    let d = habrisk::physics::balloons::lookup(code)
        .expect("table balloon")
        .burst_diameter_m
        * habrisk::physics::calibration::weibull_median(
            plan.uncertainty.burst_scale,
            plan.uncertainty.burst_shape,
        );
    let at_burst = track
        .iter()
        .find(|p| p.state.t_s == burst.state.t_s)
        .expect("burst point in the track");
    assert!(
        (2.0 * at_burst.radius_m - d).abs() < 1e-4,
        "{} vs {d}",
        2.0 * at_burst.radius_m
    );
    // Burst altitudes agree to well under a step's climb (the event is not quantised to steps).
    let burst_a = a.burst.expect("burst").point.alt_m;
    assert!(
        (burst_a - burst.point.alt_m).abs() < 1.0,
        "{burst_a} vs {}",
        burst.point.alt_m
    );
}

#[test]
fn halving_the_default_step_moves_a_daytime_landing_less_than_50_m() {
    check("2026-05-02T14:00:00Z", 0.085);
}

#[test]
fn halving_the_default_step_moves_a_night_landing_less_than_50_m() {
    check("2026-05-02T04:00:00Z", 0.55);
}

#[test]
fn halving_the_default_step_moves_a_small_balloon_landing_less_than_50_m() {
    for (launch, tolerance_m) in [("2026-05-02T14:00:00Z", 3.5), ("2026-05-02T04:00:00Z", 5.0)] {
        check_plan(&small_balloon_plan(launch), launch, "k50", tolerance_m);
    }
}
