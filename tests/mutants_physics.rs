//! Tests written for mutants that the sampled `cargo-mutants` runs of `src/physics` found alive
//! (docs/testing.md, "Mutation testing"). Each states the mutant it catches and takes its
//! expected value from a hand calculation, not from the program.

use habrisk::physics::drag::{DragModel, LatexDragLaw, terminal_speed};
use std::f64::consts::PI;

/// A root on the latex law's fall itself (the levels have closed forms; the fall needs the
/// solver). The fall is a cubic smoothstep in ln Re between ln C_d,low and ln C_d,high, so at
/// the geometric middle of a fall from Re 1e5 to 2e5 (Re = √2·1e5, t = ½, smoothstep ½) C_d is
/// the geometric mean √(0.5 · 0.45) = 0.474 342. For a sphere of radius 1 m (A = π m²) in air of
/// ρ = 1 kg/m³, μ = 1.8e-5 Pa·s that Re is w = Re μ / (2 ρ r) = 1.272 792 m/s, and the net force
/// that holds it is the drag F = ½ ρ w² C_d A = 1.207 1 N. C_d·Re² rises across this fall
/// (its steepest log–log slope 1.5·ln(0.5/0.45)/ln 2 = 0.23 is below 2), so the root is unique.
/// (Written for the mutant `(b − a) * k / n` → `(b − a) / k / n` of the old sub-interval scan,
/// which returned the upper level's root; the scan now serves only laws whose C_d·Re² falls.)
#[test]
fn a_latex_law_whose_drag_rises_through_the_transition_has_its_root_on_the_fall() {
    let law = LatexDragLaw {
        cd_low: 0.5,
        cd_high: 0.45,
        re_transition: 1.0e5,
        re_width: 1.0e5,
    };
    let (rho, mu, r) = (1.0, 1.8e-5, 1.0);
    let area = PI * r * r;
    let re = 2f64.sqrt() * 1.0e5;
    let cd = (0.5f64 * 0.45).sqrt();
    assert!((cd - 0.474_342).abs() < 1e-6, "hand value {cd}");
    let w = re * mu / (2.0 * rho * r);
    assert!((w - 1.272_792).abs() < 1e-6, "hand value {w}");
    let force_n = 0.5 * rho * w * w * cd * area;
    assert!((force_n - 1.207_1).abs() < 1e-4, "hand value {force_n}");
    let t = terminal_speed(DragModel::Latex(law), 1.0, force_n, rho, r, area, mu);
    assert!((t.reynolds / re - 1.0).abs() < 1e-10, "Re {}", t.reynolds);
    assert!((t.speed_mps / w - 1.0).abs() < 1e-10, "w {}", t.speed_mps);
    assert!((t.cd - cd).abs() < 1e-10, "C_d {}", t.cd);
}

/// At the J2000.0 epoch itself (JD 2451545.0 = Unix 946 728 000 s, so Julian centuries t = 0
/// exactly) the ephemeris is finite and continuous: within the one-second change of its
/// neighbours. The obliquity polynomial (Meeus eq 22.2, ε₀ = 23°26′21.448″ − 46.815″ t −
/// 0.000 59″ t² + 0.001 813″ t³) is a polynomial, so nothing may blow up at t = 0.
/// (Caught: `sun.rs:92` `0.000 59 − t · 0.001 813` → `0.000 59 / t · 0.001 813`, NaN at t = 0 —
/// elsewhere it moves ε by under 1e-8°.)
#[test]
fn the_ephemeris_is_finite_and_continuous_at_the_j2000_epoch() {
    use habrisk::physics::sun::solar_ephemeris;
    let j2000_unix_s = (2_451_545.0 - 2_440_587.5) * 86_400.0;
    assert_eq!(j2000_unix_s, 946_728_000.0);
    let at = solar_ephemeris(j2000_unix_s);
    let (before, after) = (
        solar_ephemeris(j2000_unix_s - 1.0),
        solar_ephemeris(j2000_unix_s + 1.0),
    );
    for (name, x, lo, hi) in [
        (
            "declination",
            at.declination_rad,
            before.declination_rad,
            after.declination_rad,
        ),
        (
            "sin δ",
            at.sin_declination,
            before.sin_declination,
            after.sin_declination,
        ),
        (
            "distance",
            at.distance_au,
            before.distance_au,
            after.distance_au,
        ),
        (
            "equation of time",
            at.equation_of_time_min,
            before.equation_of_time_min,
            after.equation_of_time_min,
        ),
    ] {
        assert!(x.is_finite(), "{name} at J2000.0: {x}");
        let (lo, hi) = (lo.min(hi), lo.max(hi));
        assert!(
            x >= lo - 1e-12 && x <= hi + 1e-12,
            "{name}: {x} not within [{lo}, {hi}]"
        );
    }
    // Early January: the Sun near −23° declination, the Earth near perihelion (0.983 AU).
    assert!((at.declination_rad.to_degrees() + 23.0).abs() < 0.1);
    assert!((at.distance_au - 0.9833).abs() < 0.001);
}

/// The gas's relaxation rate λ_g = −(∂Q̇_cg/∂T_g)/(c_p m_g) − ((γ − 1)/γ)(dp/dt)/p with
/// dp/dt = −ρ g w (hydrostatic), by hand for 2 kg of helium (c_p = 5/2 · R*/M = 2.5 · 8314.32 /
/// 4.002 602 = 5 193.07 J/(kg·K), γ = 5/3 so (γ − 1)/γ = 0.4) at sea level (ISA ρ = 1.225 kg/m³,
/// p = 101 325 Pa, g = 9.806 65 m/s²): ascending at 5 m/s the adiabatic part is 0.4 · 1.225 ·
/// 9.806 65 · 5 / 101 325 = 2.3713e-4 /s (expansion cools the gas faster the warmer it is), a
/// conduction slope of −20 W/K adds 20 / (5 193.07 · 2) = 1.9256e-3 /s, and descending at 5 m/s
/// the adiabatic part changes sign. (Caught: `thermal.rs:525` `− (γ−1)/γ …` → `+`, which the
/// exponential integrator absorbs in its remainder, so no flight moved.)
#[test]
fn the_gas_relaxation_rate_has_the_adiabatic_term_with_its_sign() {
    use habrisk::physics::gas::HELIUM;
    use habrisk::physics::thermal::{ThermalSlopes, gas_relaxation_rate_per_s};
    use habrisk::weather::AirState;
    let air = AirState {
        wind_east_mps: 0.0,
        wind_north_mps: 0.0,
        temperature_k: 288.15,
        pressure_pa: 101_325.0,
        density_kg_m3: 1.225,
    };
    let slopes = |conduction_w_per_k: f64| ThermalSlopes {
        net_to_film_per_film_w_per_k: -1.0,
        to_gas_per_gas_w_per_k: conduction_w_per_k,
    };
    let cp: f64 = 2.5 * 8314.32 / 4.002_602;
    assert!((cp - 5193.07).abs() < 0.01, "c_p {cp}");
    let adiabatic: f64 = 0.4 * 1.225 * 9.806_65 * 5.0 / 101_325.0;
    assert!((adiabatic - 2.3713e-4).abs() < 1e-8, "{adiabatic}");
    let conduction: f64 = 20.0 / (cp * 2.0);
    assert!((conduction - 1.9256e-3).abs() < 1e-7, "{conduction}");
    for (slope, w, expected) in [
        (0.0, 5.0, adiabatic),
        (-20.0, 0.0, conduction),
        (-20.0, 5.0, conduction + adiabatic),
        (-20.0, -5.0, conduction - adiabatic),
        // Descending with no conduction the rate would be negative: held at 0.
        (0.0, -5.0, 0.0),
    ] {
        let got = gas_relaxation_rate_per_s(&slopes(slope), &HELIUM, 2.0, &air, w);
        assert!(
            (got - expected).abs() < 1e-12,
            "slope {slope} W/K, w {w} m/s: λ_g {got} vs {expected}"
        );
    }
}

/// Meeus (1998) Example 25.a, 1992 October 13.0 (JDE 2 448 908.5, read here as UT: the program
/// takes UT for TD), the low-accuracy method habrisk implements: apparent declination
/// −7.785 07°, R = 0.997 66 AU, printed to those digits. At the printed precision the nutation
/// in longitude (−0.004 78° sin Ω) and in obliquity (+0.002 56° cos Ω, Ω = 125.04° − 1 934.136° T
/// = 264.65°) are both visible: together they move δ by about 0.0009°.
/// (Caught: `sun.rs:88` `125.04 − 1934.136 T` → `125.04 / 1934.136 · T`, Ω ≈ 0, which the
/// 0.003° tolerance of the module's own test let through.)
#[test]
fn meeus_example_25a_to_its_printed_digits() {
    use habrisk::physics::sun::solar_ephemeris;
    let jde = 2_448_908.5;
    let e = solar_ephemeris((jde - 2_440_587.5) * 86_400.0);
    let dec = e.declination_rad.to_degrees();
    assert!((dec - -7.785_07).abs() < 1e-5, "δ {dec}°");
    assert!(
        (e.distance_au - 0.997_66).abs() < 1e-5,
        "R {}",
        e.distance_au
    );
}

/// Morrison's fit (2013, eq 8.83) tends to Stokes' C_d = 24/Re as Re → 0 (Stokes 1851): at Re =
/// 0.01 its other terms add 0.0052 + 0.147 to 2 400, 6e-5 of it. So a sphere of r = 0.1 mm in
/// air (ρ = 1.2 kg/m³, μ = 1.8e-5 Pa·s) pulled by Stokes' drag at w = Re μ / (2 ρ r) = 7.5e-4 m/s,
/// F = 6 π μ r w = 2.545e-11 N, falls at that speed to 1e-4. This is the branch where the
/// solver's starting bracket (C_d between 0.05 and 1) must be widened downwards: C_d > 1 below
/// Re ≈ 100.
/// (Caught: `drag.rs:346` the widening loop `while g(a) > 0` → `< 0`, which left the bracket
/// without the root and fell back to the constant-C_d guess, Re ≈ 0.07.)
#[test]
fn a_morrison_sphere_in_the_stokes_regime_falls_at_the_stokes_speed() {
    let (rho, mu, r): (f64, f64, f64) = (1.2, 1.8e-5, 1.0e-4);
    let w_stokes = 0.01 * mu / (2.0 * rho * r);
    assert!((w_stokes - 7.5e-4).abs() < 1e-12);
    let force_n = 6.0 * PI * mu * r * w_stokes;
    assert!((force_n - 2.545e-11).abs() < 1e-14, "{force_n}");
    let t = terminal_speed(DragModel::Morrison, 1.0, force_n, rho, r, PI * r * r, mu);
    assert!(
        (t.speed_mps / w_stokes - 1.0).abs() < 1e-4,
        "w {} vs Stokes {w_stokes}",
        t.speed_mps
    );
    assert!((t.reynolds - 0.01).abs() < 1e-6, "Re {}", t.reynolds);
}

/// `PhysicalAscent`'s equality is "the same parameters (the cache is not compared)": so it is
/// reflexive — a clone, and the original after it has been evaluated (its cache filled), equal
/// the original — and an ascent with another gas mass or payload is another ascent.
/// (Caught: `ascent.rs:92` `gas_mass_kg == other.gas_mass_kg` → `!=`, which made every ascent
/// unequal to itself; no flight compares ascents.)
#[test]
fn an_ascent_equals_its_clone_and_not_an_ascent_with_other_masses() {
    use habrisk::flight::{Conditions, FlightState, VerticalModel};
    use habrisk::physics::ascent::PhysicalAscent;
    use habrisk::physics::gas::{GasProperties, HELIUM};
    use habrisk::physics::thermal::LATEX_FILM;
    static GAS: GasProperties = HELIUM;
    let make = |gas_kg: f64, payload_kg: f64| {
        PhysicalAscent::new(
            &GAS,
            gas_kg,
            1.5,
            payload_kg,
            DragModel::Constant(0.25),
            1.0,
            9.44,
            Some(LATEX_FILM),
        )
    };
    let a = make(0.6, 2.0);
    let copy = a.clone();
    assert!(a == copy);
    let air = habrisk::atmosphere::standard_at(100.0);
    let at = Conditions {
        time_unix_s: 1_777_730_400.0,
        air: habrisk::weather::AirState {
            wind_east_mps: 0.0,
            wind_north_mps: 0.0,
            temperature_k: air.temperature_k,
            pressure_pa: air.pressure_pa,
            density_kg_m3: air.density_kg_m3,
        },
        surface: habrisk::weather::SurfaceState {
            terrain_m: 0.0,
            albedo: None,
            ground_temperature_k: None,
        },
    };
    let state = FlightState {
        t_s: 0.0,
        lat_deg: 52.0,
        lon_deg: 0.0,
        alt_m: 100.0,
        gas_temperature_k: 288.0,
        film_temperature_k: 288.0,
    };
    assert!(a.rates(&state, &at).vertical_speed_mps > 0.0);
    assert!(
        a == copy,
        "an evaluated ascent (cache filled) still equals its clone"
    );
    assert!(a != make(0.61, 2.0), "another gas mass");
    assert!(a != make(0.6, 2.1), "another payload");
}
