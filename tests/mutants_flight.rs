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

/// Up at 5 m/s from 150 m (flat ground at 150 m) to a 20 000 m burst, down at 10 m/s: by hand
/// the burst is 19 850 / 5 = 3 970 s after launch and the landing 19 850 / 10 = 1 985 s later,
/// at 5 955 s. With a 7 s step both events fall inside a step (3 970 = 567 · 7 + 1; 1 985 =
/// 283 · 7 + 4), so both are located by the in-step search, and the times the path points
/// carry (what the zone checks and the CSV read) must be those instants.
/// (Caught: `integrator.rs:527` the event iterate evaluated at `t + θ·h` → `t + θ/h`, which
/// stamped the burst 1 − 1/49 s early.)
#[test]
fn events_inside_a_step_carry_the_time_of_the_event() {
    let weather = BuiltinWeather::new("midlatitude", 150.0).expect("built-in profile");
    let launch_unix_s = 1.777e9;
    let setup = FlightSetup {
        weather: &weather,
        wind: &NoPerturbation,
        launch_unix_s,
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
    let r = fly(&setup, &ascent, &ConstantFall, start, &mut |_| {}).expect("covered");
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
