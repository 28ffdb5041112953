//! Tests written for mutants that the sampled `cargo-mutants` runs of `src/flight` found alive
//! (docs/testing.md, "Mutation testing"). Each states the mutant it catches and takes its
//! expected value from a hand calculation, not from the program.

use habrisk::flight::integrator::{FlightSetup, NoPerturbation, fly};
use habrisk::flight::standard::ConstantAscent;
use habrisk::flight::{Conditions, FlightState, VerticalModel, VerticalRates};
use habrisk::outcome::FlightStatus;
use habrisk::weather::builtin::BuiltinWeather;

/// A constant 10 m/s fall that only the ground ends.
struct ConstantFall;

impl VerticalModel for ConstantFall {
    fn rates(&self, _s: &FlightState, _at: &Conditions) -> VerticalRates {
        VerticalRates {
            vertical_speed_mps: -10.0,
            ..VerticalRates::default()
        }
    }
    fn terminator(&self, _s: &FlightState, _at: &Conditions) -> Option<f64> {
        None
    }
    fn radius_m(&self, _s: &FlightState, _at: &Conditions) -> f64 {
        0.0
    }
}

/// Launch of the constant-rate flight, Unix s.
const LAUNCH_UNIX_S: f64 = 1.777e9;

/// The constant-rate flight of the tests below, on the built-in profile without wind error:
/// launched at 39° N 77° W from 150 m (flat ground at 150 m), up at 5 m/s to a 20 000 m burst,
/// down at 10 m/s, 7 s steps. Returns the result and every observed track point.
fn up_and_down() -> (
    habrisk::flight::integrator::FlightResult,
    Vec<habrisk::flight::integrator::TrackPoint>,
) {
    let weather = BuiltinWeather::new("midlatitude", 150.0).expect("built-in profile");
    let setup = FlightSetup {
        weather: &weather,
        wind: &NoPerturbation,
        launch_unix_s: LAUNCH_UNIX_S,
        time_step_s: 7.0,
        max_duration_s: 20_000.0,
    };
    let start = FlightState {
        t_s: 0.0,
        lat_deg: 39.0,
        lon_deg: -77.0,
        alt_m: 150.0,
        gas_temperature_k: 288.0,
        film_temperature_k: 288.0,
    };
    let ascent = ConstantAscent {
        ascent_rate_mps: 5.0,
        burst_altitude_m: 20_000.0,
    };
    let mut track = Vec::new();
    let r = fly(&setup, &ascent, &ConstantFall, start, &mut |p| {
        track.push(*p)
    })
    .expect("covered");
    (r, track)
}

/// Up at 5 m/s from 150 m (flat ground at 150 m) to a 20 000 m burst, down at 10 m/s: by hand
/// the burst is 19 850 / 5 = 3 970 s after launch and the landing 19 850 / 10 = 1 985 s later,
/// at 5 955 s. With a 7 s step both events fall inside a step (3 970 = 567 · 7 + 1; 1 985 =
/// 283 · 7 + 4), so both are located by the in-step search, and the times the path points
/// carry (what the zone checks and the CSV read) must be those instants.
/// (Caught: `integrator.rs:527` the event iterate evaluated at `t + θ·h` → `t + θ/h`, which
/// stamped the burst 1 − 1/49 s early.)
#[test]
fn events_inside_a_step_carry_the_time_of_the_event() {
    let launch_unix_s = LAUNCH_UNIX_S;
    let (r, _) = up_and_down();
    assert_eq!(r.status, FlightStatus::Landed);
    let burst = r.burst.expect("burst");
    for (what, p, t_s, alt_m) in [
        ("burst", burst, 3970.0, 20_000.0),
        ("landing", r.end, 5955.0, 150.0),
    ] {
        assert!(
            (p.state.t_s - t_s).abs() < 1e-6,
            "{what}: t {} s",
            p.state.t_s
        );
        assert!(
            (p.state.alt_m - alt_m).abs() < 1e-5,
            "{what}: {} m",
            p.state.alt_m
        );
        assert!(
            (p.point.time_unix_s - (launch_unix_s + t_s)).abs() < 1e-6,
            "{what}: stamped {} s after launch",
            p.point.time_unix_s - launch_unix_s
        );
    }
}

/// The flight's result names the same burst point the track carries: the observed point at
/// the burst instant (3 970 s by hand, as above), the last of the ascent, with the ascent's
/// 5 m/s and its phase, and the track holds it once. (Was: the result's copy relabelled
/// `Phase::Descent`, which nothing read — the second sample's `integrator.rs:623` survivor,
/// "equivalent for the program"; the relabelling is gone and this pins the one burst point.)
#[test]
fn the_result_s_burst_is_the_track_s_burst_point() {
    use habrisk::flight::integrator::{Phase, TrackPoint};
    let (r, track) = up_and_down();
    let burst = r.burst.expect("burst");
    let at_burst: Vec<&TrackPoint> = track
        .iter()
        .filter(|p| (p.state.t_s - 3970.0).abs() < 1e-6)
        .collect();
    assert_eq!(at_burst.len(), 1, "{at_burst:?}");
    assert_eq!(*at_burst[0], burst);
    assert_eq!(burst.phase, Phase::Ascent);
    assert!((burst.vertical_speed_mps - 5.0).abs() < 1e-12);
    let k = track.iter().position(|p| *p == burst).unwrap();
    assert!(track[..k].iter().all(|p| p.phase == Phase::Ascent));
    assert!(track[k + 1..].iter().all(|p| p.phase == Phase::Descent));
}

/// A model that does not integrate the gas and film temperatures (rates 0, the default
/// `temperatures_k`) reports the state's: the launch values, 288 K gas and 280 K film, at every
/// point of the track, in that order.
/// (Caught: `flight/mod.rs:80` the default `temperatures_k` → (−1, 1).)
#[test]
fn a_model_without_thermal_rates_reports_the_launch_temperatures() {
    let weather = BuiltinWeather::new("midlatitude", 150.0).expect("built-in profile");
    let setup = FlightSetup {
        weather: &weather,
        wind: &NoPerturbation,
        launch_unix_s: 1.777e9,
        time_step_s: 20.0,
        max_duration_s: 20_000.0,
    };
    let start = FlightState {
        t_s: 0.0,
        lat_deg: 39.0,
        lon_deg: -77.0,
        alt_m: 150.0,
        gas_temperature_k: 288.0,
        film_temperature_k: 280.0,
    };
    let ascent = ConstantAscent {
        ascent_rate_mps: 5.0,
        burst_altitude_m: 5_000.0,
    };
    let mut points = 0;
    let r = fly(&setup, &ascent, &ConstantFall, start, &mut |p| {
        points += 1;
        assert_eq!((p.gas_temperature_k, p.film_temperature_k), (288.0, 280.0));
    })
    .expect("covered");
    assert_eq!(r.status, FlightStatus::Landed);
    assert!(points > 40, "{points} points");
}

/// The haversine distance on the sphere of R = 6 371 009 m (`atmosphere::R_EARTH`, the IUGG
/// mean radius) is R times the central angle: one degree along a meridian is R·π/180 =
/// 111 195.08 m, equator to pole R·π/2 = 10 007 557.5 m, and a quarter of the equator the
/// same. (Caught: `log/analysis.rs:80` `dp / 2.0` → `dp * 2.0` in `ground_distance_m`, the
/// log's landing distance and the hindcast's landing error; the log tests move their points
/// only east.)
#[test]
fn the_ground_distance_is_the_radius_times_the_central_angle() {
    use habrisk::flight::log::analysis::ground_distance_m;
    let r = 6_371_009.0_f64;
    let one_degree = r * std::f64::consts::PI / 180.0;
    assert!(
        (one_degree - 111_195.08).abs() < 0.01,
        "hand value {one_degree}"
    );
    let quarter = r * std::f64::consts::FRAC_PI_2;
    assert!((quarter - 10_007_557.5).abs() < 0.1, "hand value {quarter}");
    for (lat1, lon1, lat2, lon2, expect) in [
        (40.0, -104.0, 41.0, -104.0, one_degree),
        (-0.5, 10.0, 0.5, 10.0, one_degree),
        (0.0, 0.0, 90.0, 0.0, quarter),
        (0.0, -45.0, 0.0, 45.0, quarter),
    ] {
        let d = ground_distance_m(lat1, lon1, lat2, lon2);
        assert!(
            (d - expect).abs() < 1e-6 * expect,
            "({lat1}, {lon1}) → ({lat2}, {lon2}): {d} m, expected {expect} m"
        );
    }
}

/// A log whose descent slows as it falls, sampled at every whole kilometre: burst at 5 000 m
/// at t = 1 000 s, then 20, 16, 12, 8 and 5 m/s through the bands 5–4, 4–3, 3–2, 2–1 and 1–0
/// km (50, 62.5, 83.33, 125 and 200 s). Each band's rate is then exactly its own speed, by
/// hand. (Caught: `log/analysis.rs:206` `a.alt_m >= z` → `<` in `first_crossing`, which took
/// each crossing from the first segment below it, extrapolated — the same time on the
/// constant-rate logs of the other tests, 1 000 m / 62.5 s = 16 m/s for the top band here.)
#[test]
fn a_descent_that_slows_has_the_rate_of_each_band() {
    use habrisk::flight::log::analysis::metrics;
    use habrisk::flight::log::{FlightFill, FlightLog, LogSample};
    let sample = |t: f64, alt: f64| LogSample {
        time_unix_s: t,
        lat_deg: 40.0,
        lon_deg: -104.0 + t * 1e-5,
        alt_m: alt,
        pressure_pa: None,
        temperature_k: None,
    };
    // Up at 5 m/s from the ground to 5 000 m, one sample each 100 s.
    let mut samples: Vec<LogSample> = (0..=10)
        .map(|k| sample(100.0 * k as f64, 500.0 * k as f64))
        .collect();
    let speeds = [20.0, 16.0, 12.0, 8.0, 5.0];
    let (mut t, mut z) = (1_000.0, 5_000.0);
    for v in speeds {
        t += 1_000.0 / v;
        z -= 1_000.0;
        samples.push(sample(t, z));
    }
    let log = FlightLog {
        source: "slowing.csv".into(),
        name: "slowing".into(),
        samples,
        fill: FlightFill::default(),
    };
    let m = metrics(&log).unwrap();
    assert_eq!(m.burst.map(|b| b.alt_m), Some(5_000.0));
    assert!((m.descent_time_s.unwrap() - 520.833_333).abs() < 1e-5);
    let bands: Vec<(f64, f64)> = m
        .descent_bands
        .iter()
        .map(|b| (b.bottom_m, b.rate_mps))
        .collect();
    assert_eq!(bands.len(), 5, "{bands:?}");
    for (bottom, rate) in bands {
        let expect = speeds[4 - (bottom / 1_000.0) as usize];
        assert!(
            (rate - expect).abs() < 1e-9,
            "band from {bottom} m: {rate} m/s, expected {expect} m/s"
        );
    }
    for b in &m.ascent_bands {
        assert!((b.rate_mps - 5.0).abs() < 1e-9, "{b:?}");
    }
}

/// `flight_list_names` reads the EOSS `flightlist.csv` (one row per balloon, so a flight with
/// two balloons has two rows) and names each flight once, in the order listed; the fields are
/// trimmed. The list below is written by hand, so its names are the expectation. (Caught:
/// `log/eoss.rs:252` `read_table` → a one-cell `xyzzy` table; only the `../shared` tests read
/// an EOSS list, and they are ignored without the data.)
#[test]
fn the_eoss_flight_list_names_each_flight_once_in_order() {
    use habrisk::flight::log::eoss::flight_list_names;
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("flightlist.csv");
    std::fs::write(
        &list,
        "flight, balloon, neckload\nEOSS-300, 1500gm, 6.1\nEOSS-301 , 3000gm, 9.0\n\
         EOSS-301, 3000gm, 9.0\n, 800gm, 2.0\nEOSS-299, 1200gm, 5.5\n",
    )
    .unwrap();
    assert_eq!(
        flight_list_names(&list).unwrap(),
        ["EOSS-300", "EOSS-301", "EOSS-299"]
    );
}

#[path = "support/hand_log.rs"]
mod hand_log;

/// A flight's own winds are its ascent's until the real burst and its descent's after it: a
/// hand-written log drifting 10 m/s east on the way up and 10 m/s north on the way down gives,
/// at 10 km, east ≈ 10 and north ≈ 0 during the ascent, east ≈ 0 and north ≈ 10 after the burst
/// (to the 250 m layers' averaging; 0.5 m/s allowed). (Caught: `log/sounding.rs:108` the switch
/// guard `t >= switch_unix_s` → `false`, which flew the whole flight on the ascent's winds.)
#[test]
fn a_flight_s_own_winds_switch_to_the_descent_s_at_the_real_burst() {
    use habrisk::flight::log::sounding::FlightWinds;
    use habrisk::weather::Weather;
    let log = hand_log::log(3.6, |_| (10.0, 0.0), |_| (0.0, 10.0));
    let winds = FlightWinds::from_log(&log).unwrap();
    let burst = hand_log::LAUNCH_UNIX_S + hand_log::TO_BURST_S;
    assert!(
        (winds.switch_unix_s - burst).abs() < 10.0,
        "{}",
        winds.switch_unix_s
    );
    for (t, east, north) in [(burst - 1_000.0, 10.0, 0.0), (burst + 500.0, 0.0, 10.0)] {
        let a = winds.air(t, 39.6, -104.0, 10_000.0).unwrap();
        assert!(
            (a.wind_east_mps - east).abs() < 0.5 && (a.wind_north_mps - north).abs() < 0.5,
            "at {} s from the burst: ({}, {}) m/s",
            t - burst,
            a.wind_east_mps,
            a.wind_north_mps
        );
    }
}

/// A simulated path cut at the log's last altitude ends exactly there: up at 5 m/s from 150 m
/// to 20 km, down at 10 m/s (as above), cut at 1 234.5 m, reached by hand at
/// 3 970 + (20 000 − 1 234.5)/10 = 5 846.55 s, between the descent's 7 s steps (from the burst at
/// 3 970 s) at 5 846 s and 5 853 s; the
/// cut point lies between those two points. (Caught: `log/analysis.rs:177` the cut point's
/// interpolation `x + f·(y − x)` → `x − f·(y − x)`, which extrapolated above the step's start.)
#[test]
fn a_path_cut_at_an_altitude_ends_at_that_altitude_and_instant() {
    use habrisk::flight::log::analysis::metrics_of_path;
    let launch_unix_s = LAUNCH_UNIX_S;
    let (_, track) = up_and_down();
    let m = metrics_of_path(&track, Some(1_234.5)).expect("metrics");
    let end = m.landing;
    assert!((end.alt_m - 1_234.5).abs() < 1e-6, "{} m", end.alt_m);
    assert!(
        (end.time_unix_s - launch_unix_s - 5_846.55).abs() < 1e-6,
        "{} s",
        end.time_unix_s - launch_unix_s
    );
    let at = |t: f64| {
        track
            .iter()
            .find(|p| (p.state.t_s - t).abs() < 1e-6)
            .unwrap()
            .point
    };
    let (a, b) = (at(5_846.0), at(5_853.0));
    let between = |x: f64, lo: f64, hi: f64| x >= lo.min(hi) && x <= lo.max(hi);
    assert!(between(end.lat_deg, a.lat_deg, b.lat_deg));
    assert!(between(end.lon_deg, a.lon_deg, b.lon_deg));
}

/// A hindcast flies from the log's launch instant to the fraction of a second: the hand log's
/// fixes shifted by 0.25 s put its launch at a quarter second past, and the plan flown must
/// start then. (Caught: `hindcast/mod.rs:240` the launch's nanoseconds `(t − ⌊t⌋)·1e9` →
/// `(t − ⌊t⌋)/1e9`, which started the flight 0.25 s early.)
#[test]
fn a_hindcast_starts_at_the_log_s_launch_to_the_fraction_of_a_second() {
    use habrisk::flight::hindcast::launch_for;
    use habrisk::flight::log::analysis::metrics;
    use habrisk::plan::FlightPlan;
    let mut log = hand_log::log(3.6, |_| (5.0, 0.0), |_| (5.0, 0.0));
    for s in &mut log.samples {
        s.time_unix_s += 0.25;
    }
    let real = metrics(&log).unwrap();
    assert_eq!(real.launch.time_unix_s.fract(), 0.25);
    let plan = FlightPlan::parse(
        "[launch]\ntime = \"2026-05-02T12:00:00Z\"\nlatitude = 40.0\nlongitude = -105.0\n\
         [balloon]\ntype = \"k1500\"\ngas = \"hydrogen\"\nneck_lift = 3.6\n[payload]\nmass = 2.6\n\
         [parachute]\ntype = \"rocketman-12ft\"\n",
        "p.toml".as_ref(),
    )
    .unwrap();
    let (flown, used) = launch_for(&plan, &real, false).unwrap();
    assert_eq!(flown.launch.time_unix_s(), real.launch.time_unix_s);
    assert!(used.time.contains(":00.25"), "{}", used.time);
    assert_eq!(used.source, "log");
}
