//! A flight log written by hand for the tests (`#[path = "support/hand_log.rs"] mod hand_log;`):
//! up at 5 m/s from 1 600 m to 20 km, down at 10 m/s, a fix every 10 s, drifting on winds the
//! test gives, with the fill of a 1500 g hydrogen flight.
#![allow(dead_code)]

use habrisk::flight::log::{FlightFill, FlightLog, LogSample};
use habrisk::plan::Gas;

pub const LAUNCH_ALT_M: f64 = 1_600.0;
pub const BURST_ALT_M: f64 = 20_000.0;
pub const ASCENT_MPS: f64 = 5.0;
pub const DESCENT_MPS: f64 = 10.0;
/// Launch, Unix s: 2026-05-02T14:00:00Z.
pub const LAUNCH_UNIX_S: f64 = 1_777_730_400.0;
/// Time from launch to burst, s (3 680).
pub const TO_BURST_S: f64 = (BURST_ALT_M - LAUNCH_ALT_M) / ASCENT_MPS;
/// Time from burst to the last fix, s (1 840).
pub const DESCENT_S: f64 = (BURST_ALT_M - LAUNCH_ALT_M) / DESCENT_MPS;

/// Wind (east, north) in m/s at an altitude in m.
pub type Wind = fn(f64) -> (f64, f64);

/// The log: positions advanced by the wind at the middle of each 10 s step (the ascent's wind
/// until the burst, the descent's after it) on the sphere of radius R + h, R = 6 371 009 m; no
/// pressure (a sounding built from it uses the standard atmosphere). Fill: 1500 g envelope of
/// 1.5 kg, neckload 2.6 kg (parachute 0.2 kg, a Rocketman 12 ft), hydrogen, the given neck lift.
pub fn log(neck_lift_kg: f64, ascent: Wind, descent: Wind) -> FlightLog {
    let (mut lat, mut lon) = (39.6_f64, -104.0_f64);
    let end_s = TO_BURST_S + DESCENT_S;
    let alt = |t: f64| {
        if t <= TO_BURST_S {
            LAUNCH_ALT_M + ASCENT_MPS * t
        } else {
            BURST_ALT_M - DESCENT_MPS * (t - TO_BURST_S)
        }
    };
    let mut samples = Vec::new();
    let mut t = 0.0;
    while t <= end_s + 1e-9 {
        samples.push(LogSample {
            time_unix_s: LAUNCH_UNIX_S + t,
            lat_deg: lat,
            lon_deg: lon,
            alt_m: alt(t),
            pressure_pa: None,
            temperature_k: None,
        });
        let zm = alt(t + 5.0);
        let (u, v) = if t + 5.0 <= TO_BURST_S {
            ascent(zm)
        } else {
            descent(zm)
        };
        let r = 6_371_009.0 + zm;
        lat += (v * 10.0 / r).to_degrees();
        lon += (u * 10.0 / (r * lat.to_radians().cos())).to_degrees();
        t += 10.0;
    }
    FlightLog {
        source: "hand.csv".into(),
        name: "hand".into(),
        samples,
        fill: FlightFill {
            balloon_size_g: Some(1500.0),
            balloon_mass_kg: Some(1.5),
            neckload_kg: Some(2.6),
            parachute_mass_kg: Some(0.2),
            parachute_name: Some("Rocketman".into()),
            parachute_diameter_m: Some(12.0 * 0.3048),
            neck_lift_kg: Some(neck_lift_kg),
            gas: Some(Gas::Hydrogen),
        },
    }
}
