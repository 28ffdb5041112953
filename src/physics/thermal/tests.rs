//! Tests of the thermal model: radiation, convection, the film balance and the gas rate.

use super::*;
use crate::physics::gas::HELIUM;

fn air_at(z: f64) -> AirState {
    let s = standard_at(z);
    AirState {
        wind_east_mps: 0.0,
        wind_north_mps: 0.0,
        temperature_k: s.temperature_k,
        pressure_pa: s.pressure_pa,
        density_kg_m3: s.density_kg_m3,
    }
}

#[test]
fn film_bands_sum_to_one() {
    let f = LATEX_FILM;
    assert!(
        (f.solar_absorptivity + f.solar_reflectivity + f.solar_transmissivity - 1.0).abs() < 1e-12
    );
    assert!((f.ir_absorptivity + f.ir_reflectivity + f.ir_transmissivity - 1.0).abs() < 1e-12);
}

/// α + τ + ρ = 1 makes the absorbed fraction of the inner emission α/(1 − ρ), so the net
/// emission factor equals the absorbed fraction of an isotropic field: a film in an
/// isothermal black enclosure neither heats nor cools (Kirchhoff).
#[test]
fn film_in_an_isothermal_black_enclosure_stays_in_balance() {
    let f = LATEX_FILM;
    assert!((f.ir_emission_factor() - f.ir_absorbed_fraction()).abs() < 1e-12);
    let t: f64 = 250.0;
    let black = STEFAN_BOLTZMANN * t.powi(4);
    let rad = Radiation {
        direct_solar_w_m2: 0.0,
        reflected_solar_w_m2: 0.0,
        ground_ir_w_m2: black,
        sky_ir_w_m2: black,
        earth_view_fraction: 0.3,
    };
    let mut air = air_at(10_000.0);
    air.temperature_k = t;
    let state = CanopyState {
        radius_m: 2.0,
        airspeed_mps: 5.0,
        film_temperature_k: t,
        gas_temperature_k: t,
    };
    let q = heat_flows(&f, &HELIUM, &air, &rad, &state);
    assert!(q.net_to_film_w().abs() < 1e-9 * q.emitted_ir_w, "{q:?}");
}

#[test]
fn transmissivities_and_view_factor_limits() {
    // Sun overhead at sea level: m = 1, τ = ½(e^−0.65 + e^−0.095) = 0.7158.
    assert!((direct_transmissivity(P0, 1.0) - 0.715_8).abs() < 1e-4);
    // Top of the atmosphere: τ = 1.
    assert!((direct_transmissivity(0.0, 0.3) - 1.0).abs() < 1e-12);
    assert!((ir_transmissivity(P0) - 1.0).abs() < 1e-3);
    assert!((ir_transmissivity(0.0) - 0.716).abs() < 1e-12);
    assert!((earth_view_fraction(0.0) - 0.5).abs() < 1e-12);
    // 30 km: R/(R+z) = 0.995313, √(1 − k²) = 0.096712, fraction 0.451644.
    assert!((earth_view_fraction(30_000.0) - 0.451_644).abs() < 1e-5);
    assert!(sky_ir_w_m2(0.0) == 300.0 && sky_ir_w_m2(20_000.0) == 50.0);
}

#[test]
fn air_conductivity_matches_the_1976_table() {
    // USSA 1976 table: k(288.15 K) = 2.5326e-2 W/(m K); k(216.65 K) = 1.9518e-2.
    assert!((air_thermal_conductivity_w_per_m_k(288.15) - 2.5326e-2).abs() < 2e-5);
    assert!((air_thermal_conductivity_w_per_m_k(216.65) - 1.9518e-2).abs() < 2e-5);
}

/// Hand calculation of the forced convection coefficient: sea level, r = 1 m, 5 m/s.
/// μ = 1.7894e-5, k = 0.025326, Pr = 1004.7·1.7894e-5/0.025326 = 0.70988,
/// Re = 1.225·5·2/1.7894e-5 = 684 587, Nu = 2 + 0.47·827.40·0.89237 = 349.02,
/// h = 349.02·0.025326/2 = 4.420 W/(m² K).
#[test]
fn forced_convection_hand_calculation() {
    let air = air_at(0.0);
    let s = CanopyState {
        radius_m: 1.0,
        airspeed_mps: 5.0,
        film_temperature_k: 288.15,
        gas_temperature_k: 288.15,
    };
    let h = air_convection_coefficient(&air, &s);
    assert!((h - 4.420).abs() < 0.01, "{h}");
}

/// Farley's turbulent forced form at the same point: Re = 684 587 ≥ 5e4, so
/// Nu = (0.0262 Re^0.8 − 615) Pr^⅓ = (0.0262·46 595.4 − 615)·0.89237 = 540.41,
/// h = 540.41·0.025326/2 = 6.843 W/(m² K); at 1 m/s (Re = 136 917, inside 5e4 … 2.9e5 where
/// the turbulent form is negative) only natural convection is left, at ΔT = 0 Nu = 2:
/// h = 2·0.025326/2 = 0.025326 W/(m² K). Below 5e4 the forms are the default's.
#[test]
fn farley_forced_convection_hand_calculation() {
    let air = air_at(0.0);
    let mu = sutherland_air_viscosity_pa_s(air.temperature_k);
    let farley =
        |v: f64| Convection::air(ConvectionForms::Farley, &air, mu, 1.0, v).coefficient(288.15);
    assert!((farley(5.0) - 6.843).abs() < 0.01, "{}", farley(5.0));
    assert!((farley(1.0) - 0.025326).abs() < 2e-5, "{}", farley(1.0));
    let default = |v: f64| {
        Convection::air(ConvectionForms::RanzMarshall, &air, mu, 1.0, v).coefficient(288.15)
    };
    // Re = 1.225·0.3·2/1.7894e-5 = 41 075 < 5e4: both forms give 2 + 0.47 Re^½ Pr^⅓.
    assert_eq!(farley(0.3), default(0.3));
    assert!((default(5.0) - 4.420).abs() < 0.01);
}

/// The natural forms at Ra = 1e8 and 1e9 by hand: 2 + 0.6 Ra^¼ = 62 (1e8) and 108.70
/// (1e9); Farley outside switches to 0.1 Ra^0.34 = 0.1·10^3.06 = 114.82 above 1.5e8, inside
/// 2.5 (2 + 0.6 Ra^¼) = 155 below 1.35e8 and 0.325 Ra^0.333 = 0.325·10^2.997 = 322.76 above.
/// The slope d(Nu·ΔT)/dΔT with Ra = c ΔT is a + (1 + n) b Ra^n: 77, 192.5, 1.34·114.82.
#[test]
fn farley_natural_convection_hand_calculation() {
    let close = |a: f64, b: f64, tol: f64| assert!((a - b).abs() < tol, "{a} vs {b}");
    let (nu, slope) = NaturalForm::Sphere.nusselt_and_slope(1e8);
    close(nu, 62.0, 1e-9);
    close(slope, 77.0, 1e-9);
    assert_eq!(
        NaturalForm::FarleyOutside.nusselt_and_slope(1e8),
        (nu, slope)
    );
    let (nu, slope) = NaturalForm::FarleyInside.nusselt_and_slope(1e8);
    close(nu, 155.0, 1e-9);
    close(slope, 192.5, 1e-9);
    close(NaturalForm::Sphere.nusselt_and_slope(1e9).0, 108.70, 0.01);
    let (nu, slope) = NaturalForm::FarleyOutside.nusselt_and_slope(1e9);
    close(nu, 114.82, 0.01);
    close(slope, 1.34 * 114.82, 0.02);
    close(
        NaturalForm::FarleyInside.nusselt_and_slope(1e9).0,
        322.76,
        0.01,
    );
    // The slope is the derivative of Nu(c ΔT)·ΔT (c = 1e8 / K, ΔT = 2 K, central difference).
    for form in [
        NaturalForm::Sphere,
        NaturalForm::FarleyOutside,
        NaturalForm::FarleyInside,
    ] {
        let g = |dt: f64| form.nusselt_and_slope(1e8 * dt).0 * dt;
        let numeric = (g(2.0 + 1e-6) - g(2.0 - 1e-6)) / 2e-6;
        close(form.nusselt_and_slope(2e8).1, numeric, 1e-4 * numeric);
    }
}

/// The film balance with Farley's forms differs from the default's only through h: both
/// convections of a 1 m canopy at 5 m/s, 10 K warmer than the air and 5 K warmer than the gas.
#[test]
fn farley_forms_reach_the_film_balance() {
    let air = air_at(0.0);
    let rad = Radiation {
        direct_solar_w_m2: 900.0,
        reflected_solar_w_m2: 100.0,
        ground_ir_w_m2: 350.0,
        sky_ir_w_m2: 200.0,
        earth_view_fraction: 0.5,
    };
    let s = CanopyState {
        radius_m: 1.0,
        airspeed_mps: 5.0,
        film_temperature_k: 298.15,
        gas_temperature_k: 293.15,
    };
    let farley = FilmProperties {
        convection: ConvectionForms::Farley,
        ..LATEX_FILM
    };
    let a = FilmBalance::new(&LATEX_FILM, &HELIUM, &air, &rad, &s).flows(298.15);
    let b = FilmBalance::new(&farley, &HELIUM, &air, &rad, &s).flows(298.15);
    // Outside: forced wins in both, h 4.420 vs 6.843 W/(m² K), times 4π·(−10 K).
    let area = 4.0 * PI;
    assert!((a.convection_from_air_w / (area * -10.0) - 4.420).abs() < 0.01);
    assert!((b.convection_from_air_w / (area * -10.0) - 6.843).abs() < 0.01);
    // Inside: natural, 2.5× the default below Ra = 1.35e8.
    let ra = Convection::gas(
        ConvectionForms::Farley,
        &HELIUM,
        air.pressure_pa,
        293.15,
        1.0,
    )
    .rayleigh_per_k
        * 5.0;
    assert!(ra < 1.35e8, "{ra}");
    assert!((b.convection_to_gas_w / a.convection_to_gas_w - 2.5).abs() < 1e-12);
    assert_eq!(a.emitted_ir_w, b.emitted_ir_w);
}

#[test]
fn rising_helium_at_ambient_cools_at_13_7_k_per_km() {
    let air = air_at(0.0);
    let rate = gas_temperature_rate_k_per_s(0.0, &HELIUM, 0.5, air.temperature_k, &air, 1.0);
    // (2/5)·g/R_air = 0.4·9.80665/287.053 = 13.665 K/km.
    assert!((rate * 1000.0 + 13.665).abs() < 0.01, "{rate}");
}

/// The algebraic solution satisfies eq 6 as the paper writes it: with X = dT_g/dt and
/// dV/dt = V (X/T_g − ṗ/p) from the ideal gas law, X = Q̇/(c_v m_g) + (1 − γ)(T_g/V) dV/dt.
#[test]
fn gas_rate_satisfies_eq_6_with_the_volume_rate() {
    let air = air_at(15_000.0);
    let (q, m, tg, w) = (35.0, 0.56, 230.0, 5.5);
    for gas in [&HELIUM, &crate::physics::gas::HYDROGEN] {
        let x = gas_temperature_rate_k_per_s(q, gas, m, tg, &air, w);
        let v = m * gas.gas_constant_j_per_kg_k * tg / air.pressure_pa;
        let p_dot = -air.density_kg_m3 * G0 * w;
        let v_dot = v * (x / tg - p_dot / air.pressure_pa);
        let eq6 = q / (gas.cv_j_per_kg_k * m) + (1.0 - gas.gamma) * tg / v * v_dot;
        assert!((x - eq6).abs() < 1e-12, "{} {x} {eq6}", gas.name);
    }
}

#[test]
fn fast_viscosity_is_the_1976_formula() {
    for t in [150.0, 186.87, 216.65, 250.0, 288.15, 320.0] {
        let a = sutherland_air_viscosity_pa_s(t);
        let b = crate::atmosphere::air_viscosity_pa_s(t);
        assert!((a - b).abs() < 1e-14 * b, "{t} {a} {b}");
    }
    // USSA 1976 table: μ(288.15 K) = 1.7894e-5 Pa s.
    assert!((sutherland_air_viscosity_pa_s(288.15) - 1.7894e-5).abs() < 1e-9);
}
