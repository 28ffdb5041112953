//! Flights against references that do not come from habrisk (issue 18 item 2): the US Standard
//! Atmosphere 1976 written out here from its defining equations and checked against the
//! published Table I, the burst crossing it implies, and the CUSF burst calculator's closed form
//! for the starter flight's ascent.
//!
//! Source of the table values: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I
//! (geometric altitude, temperature, pressure), as transcribed in the `ambiance` test data
//! (airinnova/ambiance `tests/table_data.py`): 1 000 m 281.651 K 8.98763e4 Pa; 11 019 m
//! (H 11 000 m′) 216.650 K 2.26320e4 Pa; 15 000 m 216.650 K 1.21118e4 Pa; 20 063 m (H 20 000 m′)
//! 216.650 K 5.47487e3 Pa; 25 000 m 221.552 K 2.54921e3 Pa; 32 162 m (H 32 000 m′) 228.650 K
//! 8.68014e2 Pa; 41 266 m 253.850 K 2.42394e2 Pa.
//!
//! Drag laws are named explicitly (`drag = 0.25`, the CUSF constant C_d) so that a change of the
//! default latex drag law does not move these references.

use std::path::Path;

use habrisk::assess::{load_weather, nominal_flight};
use habrisk::flight::{Conditions, FlightState, VerticalModel};
use habrisk::outcome::FlightStatus;
use habrisk::physics::balloon::PhysicalBalloon;
use habrisk::plan::FlightPlan;
use habrisk::weather::{AirState, SurfaceState};

const G0: f64 = 9.80665;
const R_STAR: f64 = 8314.32; // J/(kmol K), USSA 1976
const M_AIR: f64 = 28.9644; // kg/kmol
const R0: f64 = 6_356_766.0; // m, USSA 1976 geopotential radius
const R_HE: f64 = R_STAR / 4.002_602; // J/(kg K)

/// Layer bases of the 1976 standard up to 47 km′: geopotential height m′, temperature K,
/// pressure Pa (Table I at the bases), lapse rate K/m′ (Table 4).
const BASES: [(f64, f64, f64, f64); 4] = [
    (0.0, 288.15, 101_325.0, -0.0065),
    (11_000.0, 216.65, 2.263_20e4, 0.0),
    (20_000.0, 216.65, 5.474_87e3, 0.001),
    (32_000.0, 228.65, 8.680_14e2, 0.0028),
];

/// (T K, p Pa) of the 1976 standard at geometric height `z` (0–47 km), from eqs 18, 23, 33a/b.
fn ussa(z: f64) -> (f64, f64) {
    let h = R0 * z / (R0 + z);
    let &(hb, tb, pb, lapse) = BASES.iter().rev().find(|b| h >= b.0).unwrap_or(&BASES[0]);
    let gmr = G0 * M_AIR / R_STAR;
    let t = tb + lapse * (h - hb);
    let p = if lapse == 0.0 {
        pb * (-gmr * (h - hb) / tb).exp()
    } else {
        pb * (tb / t).powf(gmr / lapse)
    };
    (t, p)
}

fn density(z: f64) -> f64 {
    let (t, p) = ussa(z);
    p * M_AIR / (R_STAR * t)
}

/// The geometric height where gas at ambient temperature fills a sphere of diameter `d`:
/// m R_He T(z)/p(z) = π d³/6, by bisection (T/p grows monotonically with height).
fn burst_crossing_m(gas_kg: f64, d: f64) -> f64 {
    let v_burst = std::f64::consts::PI * d.powi(3) / 6.0;
    let excess = |z: f64| {
        let (t, p) = ussa(z);
        gas_kg * R_HE * t / p - v_burst
    };
    let (mut lo, mut hi) = (0.0, 47_000.0);
    assert!(excess(lo) < 0.0 && excess(hi) > 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_reference_atmosphere_reproduces_the_1976_table() {
    for (z, t, p) in [
        (1_000.0, 281.651, 8.987_63e4),
        (11_019.0, 216.650, 2.263_20e4),
        (15_000.0, 216.650, 1.211_18e4),
        (20_063.0, 216.650, 5.474_87e3),
        (25_000.0, 221.552, 2.549_21e3),
        (32_162.0, 228.650, 8.680_14e2),
        (41_266.0, 253.850, 2.423_94e2),
    ] {
        let (tz, pz) = ussa(z);
        // Table heights are rounded to the metre (a metre is 0.0065 K and 1.6e-4 of p at most).
        assert!((tz - t).abs() < 0.01, "T at {z}: {tz} vs {t}");
        assert!(((pz - p) / p).abs() < 2e-4, "p at {z}: {pz} vs {p}");
        // habrisk's atmosphere against the same table.
        let s = habrisk::atmosphere::standard_at(z);
        assert!((s.temperature_k - t).abs() < 0.01, "habrisk T at {z}");
        assert!(((s.pressure_pa - p) / p).abs() < 2e-4, "habrisk p at {z}");
    }
}

fn conditions(z: f64) -> Conditions {
    let s = habrisk::atmosphere::standard_at(z);
    Conditions {
        time_unix_s: 0.0,
        air: AirState {
            wind_east_mps: 0.0,
            wind_north_mps: 0.0,
            temperature_k: s.temperature_k,
            pressure_pa: s.pressure_pa,
            density_kg_m3: s.density_kg_m3,
        },
        surface: SurfaceState {
            terrain_m: 0.0,
            albedo: None,
            ground_temperature_k: None,
        },
    }
}

fn state(z: f64) -> FlightState {
    FlightState {
        t_s: 0.0,
        lat_deg: 39.0,
        lon_deg: -76.9,
        alt_m: z,
        gas_temperature_k: 0.0,
        film_temperature_k: 0.0,
    }
}

/// A constant-C_d, thermal-off balloon marched up through the standard atmosphere until its
/// diameter reaches the burst diameter, against the USSA 1976 crossing computed above from the
/// table's layer bases: k1500 (D 9.44 m) with 0.6 kg helium 34 019 m, h1200 (9.1 m) with
/// 0.5 kg 34 483 m, k600 (6.02 m) with 0.25 kg 30 981 m. For comparison the burst calculators'
/// closed form (CUSF burst calculator: h = −H ln(V_launch/V_burst), H = 7238.3 m, V_launch at
/// 288.15 K and 101 325 Pa) gives 34 907, 35 430 and 31 475 m: the standard atmosphere's
/// pressure falls faster than e^(−z/7238 m) (mean scale height from the ground to 34 km
/// 6.78 km), which outweighs the cold air's shrinking of the gas that the closed form ignores,
/// so the burst is 1.6–2.7 % lower.
#[test]
fn a_balloon_at_ambient_temperature_bursts_where_the_1976_table_gives_its_burst_volume() {
    for (code, gas_kg, crossing_m, closed_form_m) in [
        ("k1500", 0.6, 34_019.0, 34_907.0),
        ("h1200", 0.5, 34_483.0, 35_430.0),
        ("k600", 0.25, 30_981.0, 31_475.0),
    ] {
        let text = format!(
            "[launch]\ntime = \"2024-06-21T17:00:00Z\"\nlatitude = 39.0\nlongitude = -76.9\n\
             altitude = 0.0\n[balloon]\ntype = \"{code}\"\ngas_mass = {gas_kg}\ndrag = 0.25\n\
             [payload]\nmass = 0.5\n[parachute]\ndescent_rate = 5.0\n[thermal]\nenabled = false\n"
        );
        let plan = FlightPlan::parse(&text, Path::new("test-plan.toml")).expect("plan");
        let b = PhysicalBalloon::from_plan(&plan, &conditions(0.0).air).expect("balloon");
        let a = b.ascent(&b.nominal_draw());
        let d = b.nominal_burst_diameter_m();
        let reference = burst_crossing_m(gas_kg, d);
        assert!((reference - crossing_m).abs() < 1.0, "{code}: {reference}");
        // The program: the terminator 2r − D marched up 1 m at a time, then interpolated.
        let f = |z: f64| a.terminator(&state(z), &conditions(z)).unwrap_or(f64::NAN);
        let (mut z, mut prev) = (0.0, f(0.0));
        assert!(prev < 0.0);
        while z < 50_000.0 {
            let next = f(z + 1.0);
            if next >= 0.0 {
                z += -prev / (next - prev);
                break;
            }
            prev = next;
            z += 1.0;
        }
        let v_launch = gas_kg * R_HE * 288.15 / 101_325.0;
        let h_closed = -7238.3 * (v_launch / (std::f64::consts::PI * d.powi(3) / 6.0)).ln();
        eprintln!(
            "{code}: program {z:.2} m, USSA 1976 table {reference:.2} m, CUSF closed form {h_closed:.0} m"
        );
        assert!((z - reference).abs() < 0.1, "{code}: {z} vs {reference}");
        assert!((h_closed - closed_form_m).abs() < 2.0, "{code}: {h_closed}");
    }
}

/// The starter plan (templates/flight.toml: k3000, 2.657 kg helium, 7.77 kg payload, launch
/// 150 m) with the CUSF burst calculator's constant C_d 0.25 and the thermal model off, flown on
/// the built-in weather (USSA 1976 temperature and pressure). With the gas at ambient the net lift
/// is constant, ρV − m = m_g (R_He/R_air − 1) − m_b − m_p = 5.8001 kg, and the ascent rate is the
/// CUSF closed form w = √(2 g L / (C_d ρ π r²)) at every height (CUSF burst calculator, ascent
/// rate from free lift; its own constants ρ_air 1.2050, ρ_He 0.1786 kg/m³ give 6.33 m/s and a
/// 31 472 m burst from the 7238.3 m scale height — 10 % slower and 843 m higher than with the
/// 1976 atmosphere's densities, which is what the program uses). At 150 m (T 287.1750 K,
/// p 99 536.0 Pa, ρ 1.207 456 kg/m³): V 15.9236 m³, r 1.56093 m, w = 7.0177 m/s. The burst is
/// the USSA crossing for the nominal diameter (for the table's D 13.0 m it is 30 629.4 m; the
/// nominal flies D times the burst distribution's median), reached after ∫dz/w — quadrature here.
#[test]
fn the_starter_flight_at_the_cusf_drag_rises_at_the_closed_form_rate_and_bursts_at_the_1976_crossing()
 {
    let path = Path::new("templates/flight.toml");
    let text = std::fs::read_to_string(path).expect("starter plan");
    assert!(text.contains("enabled = true"));
    // The starter flies the default (calibrated) law; this test sets the CUSF constant itself.
    assert!(
        !text.lines().any(|l| l.trim_start().starts_with("drag")),
        "the starter names no drag law"
    );
    let text = text
        .replace("[balloon]\n", "[balloon]\ndrag = 0.25\n")
        .replace("enabled = true", "enabled = false");
    let plan = FlightPlan::parse(&text, path).expect("starter plan with C_d 0.25");
    assert!(!plan.thermal_enabled);
    assert_eq!(
        plan.balloon.as_ref().map(|b| b.drag),
        Some(habrisk::plan::DragChoice::Constant(0.25))
    );
    let weather = load_weather(&plan, &[]).expect("built-in weather");
    let (flight, track) = nominal_flight(&plan, weather.as_ref()).expect("nominal flight");
    assert_eq!(flight.status, FlightStatus::Landed);

    // The nominal flight bursts at the table's 13.0 m times the fitted burst distribution's
    // median (issue 12: the nominal is the ensemble's central flight).
    let (m_g, m_b, m_p, cd) = (2.657, 3.0, 7.77, 0.25);
    let d_burst = 13.0 * plan.calibration.nominal_burst_factor();
    let lift = m_g * (R_HE * M_AIR / R_STAR - 1.0) - m_b - m_p;
    assert!((lift - 5.8001).abs() < 1e-4, "{lift}");
    let rate = |z: f64| {
        let (t, p) = ussa(z);
        let v = m_g * R_HE * t / p;
        let r = (3.0 * v / (4.0 * std::f64::consts::PI)).cbrt();
        (2.0 * G0 * lift / (cd * density(z) * std::f64::consts::PI * r * r)).sqrt()
    };
    let w0 = flight.launch.vertical_speed_mps;
    assert!((rate(150.0) - 7.0177).abs() < 1e-4, "hand {}", rate(150.0));
    assert!((w0 - rate(150.0)).abs() < 1e-6 * w0, "launch rate {w0}");

    let burst = flight.burst.expect("the starter bursts");
    assert!((burst_crossing_m(m_g, 13.0) - 30_629.4).abs() < 0.1);
    let crossing = burst_crossing_m(m_g, d_burst);
    // Time to burst: Simpson's rule on 1/w over 0.5 m panels.
    let n = (((crossing - 150.0) / 0.5).ceil() as usize) & !1;
    let h = (crossing - 150.0) / n as f64;
    let mut sum = 1.0 / rate(150.0) + 1.0 / rate(crossing);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } / rate(150.0 + i as f64 * h);
    }
    let t_burst = sum * h / 3.0;
    eprintln!(
        "starter, C_d 0.25, thermal off: launch {w0:.5} m/s; burst {:.3} m (USSA {crossing:.3} m) \
         at {:.2} s (quadrature {t_burst:.2} s)",
        burst.point.alt_m, burst.state.t_s
    );
    assert!(
        (burst.point.alt_m - crossing).abs() < 0.1,
        "{}",
        burst.point.alt_m
    );
    assert!(
        (burst.state.t_s - t_burst).abs() < 0.05,
        "{}",
        burst.state.t_s
    );
    // Along the way the program's rate is the closed form at each track point's height.
    for p in track.iter().filter(|p| p.state.t_s < burst.state.t_s) {
        let z = p.state.alt_m;
        assert!(
            (p.vertical_speed_mps - rate(z)).abs() < 1e-6 * rate(z),
            "at {z} m: {} vs {}",
            p.vertical_speed_mps,
            rate(z)
        );
    }
}
