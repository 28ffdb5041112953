//! A flight on real GRIB2 bytes (written by habrisk's own writer) whose answer is known by hand:
//! a uniform 10 m/s west wind on the US Standard Atmosphere, the standard profile (5 m/s up to
//! 30 km, 5 m/s sea-level descent). The balloon stays on its parallel and moves east by
//! Δλ = (u / cos φ) ∫ dt / (R + h(t)), with dt = dh / w(h) on ascent and descent.

use chrono::{TimeZone, Utc};
use habrisk::atmosphere::{R_EARTH, RHO0, standard_at};
use habrisk::ensemble::{EnsembleSpec, LaunchSite, NoZones, StandardModels, nominal_track};
use habrisk::outcome::FlightStatus;
use habrisk::plan::Uncertainty;
use habrisk::weather::Weather;
use habrisk::weather::grib::load_gfs;
use habrisk::weather::grib_writer::{GFS_LEVELS_PA, GridSpec, standard_atmosphere_run};

/// ∫ dh / (w(h) (R + h)) from 0 to `top`, and the time ∫ dh / w(h), by fine midpoint quadrature.
fn by_hand(top: f64, w: impl Fn(f64) -> f64) -> (f64, f64) {
    let n = 300_000;
    let dh = top / n as f64;
    let (mut angle, mut time) = (0.0, 0.0);
    for i in 0..n {
        let h = (i as f64 + 0.5) * dh;
        angle += dh / (w(h) * (R_EARTH + h));
        time += dh / w(h);
    }
    (angle, time)
}

#[test]
fn a_uniform_west_wind_lands_where_the_hand_calculation_says() {
    let dir = tempfile::tempdir().unwrap();
    let run = Utc.with_ymd_and_hms(2026, 5, 1, 18, 0, 0).unwrap();
    let grid = GridSpec {
        ni: 61,
        nj: 41,
        lat_first_deg: 30.0,
        lon_first_deg: 270.0,
        dlat_deg: 0.5,
        dlon_deg: 0.5,
    };
    let file = dir.path().join("uniform.grib2");
    standard_atmosphere_run(run, &grid, &[0, 3, 6, 9], &GFS_LEVELS_PA, 10.0, 0.0)
        .unwrap()
        .write_to(&file)
        .unwrap();
    let weather = load_gfs(&[file], None, None).unwrap();
    assert!(!weather.info().synthetic);

    let (lat, lon) = (39.0f64, -77.0f64);
    let models = StandardModels {
        ascent_rate_mps: 5.0,
        burst_altitude_m: 30_000.0,
        descent_rate_mps: 5.0,
    };
    let uncertainty = Uncertainty {
        enabled: false,
        ..Uncertainty::default()
    };
    let spec = EnsembleSpec {
        weather: &weather,
        models: &models,
        zones: &NoZones,
        uncertainty: &uncertainty,
        seed: 1,
        launch: LaunchSite {
            time_unix_s: run.timestamp() as f64 + 3600.0,
            lat_deg: lat,
            lon_deg: lon,
            alt_m: Some(0.0),
        },
        time_step_s: 10.0,
        max_duration_s: 6.0 * 3600.0,
        keep_paths_below: 0,
        keep_every_s: 60.0,
    };
    let (result, _) = nominal_track(&spec).unwrap();
    assert_eq!(result.status, FlightStatus::Landed);

    let (up_angle, up_time) = by_hand(30_000.0, |_| 5.0);
    let (down_angle, down_time) = by_hand(30_000.0, |h| {
        5.0 * (RHO0 / standard_at(h).density_kg_m3).sqrt()
    });
    let expected_lon = lon + (10.0 / lat.to_radians().cos() * (up_angle + down_angle)).to_degrees();
    let end = result.end.point;
    let east_error_m = (end.lon_deg - expected_lon).to_radians() * R_EARTH * lat.to_radians().cos();
    let north_error_m = (end.lat_deg - lat).to_radians() * R_EARTH;
    assert!(east_error_m.abs() < 100.0, "east error {east_error_m} m");
    assert!(north_error_m.abs() < 1.0, "north error {north_error_m} m");
    let flight_time = end.time_unix_s - spec.launch.time_unix_s;
    assert!(
        (flight_time - (up_time + down_time)).abs() < 20.0,
        "{flight_time} s vs {} s",
        up_time + down_time
    );
    // The burst is at 30 km, located inside its step.
    let burst = result.burst.unwrap().point;
    assert!((burst.alt_m - 30_000.0).abs() < 0.01);
}
