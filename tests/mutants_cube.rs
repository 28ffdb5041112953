//! Tests written for mutants that the sampled `cargo-mutants` runs of `src/weather/cube*` found
//! alive (docs/testing.md, "Mutation testing"). Each states the mutant it catches and takes its
//! expected value from the input it wrote or from a hand calculation, not from the program.

use chrono::{TimeZone, Utc};
use habrisk::weather::Weather;
use habrisk::weather::cube::CropRegion;
use habrisk::weather::grib::load_gfs;
use habrisk::weather::grib_writer::{Field, GridSpec, Level, Parameter, standard_atmosphere_run};

fn region(lon_min_deg: f64, lon_max_deg: f64) -> CropRegion {
    CropRegion {
        lat_min_deg: 30.0,
        lat_max_deg: 40.0,
        lon_min_deg,
        lon_max_deg,
        time_start_unix_s: 0.0,
        time_end_unix_s: 3600.0,
    }
}

/// The eastward width of a longitude range, by hand: −180 → −170 and 170 → 180 are 10°, 170 →
/// −170 across the antimeridian 20°, −180 → 180 every longitude (360°). A range that only
/// touches the antimeridian at one end is not "every longitude".
/// (Caught: `cube.rs:103` `lon_min ≤ −180 && lon_max ≥ 180` → `||`, which gave 360° for the
/// first two.)
#[test]
fn a_longitude_range_touching_the_antimeridian_at_one_end_keeps_its_width() {
    for (lo, hi, width) in [
        (-180.0, -170.0, 10.0),
        (170.0, 180.0, 10.0),
        (170.0, -170.0, 20.0),
        (-77.5, -76.0, 1.5),
        (-180.0, 180.0, 360.0),
    ] {
        let got = region(lo, hi).lon_width_deg();
        assert!((got - width).abs() < 1e-12, "{lo} → {hi}: {got}°");
    }
}

/// A 3 × 3 grid, two forecast hours, three isobaric levels of the US Standard Atmosphere 1976
/// with a uniform wind u = 10 m/s, v = −4 m/s, written by habrisk's GRIB2 writer and read back:
/// the cube keeps the levels bottom to top as written (1 000, 500, 200 hPa) and every node holds
/// the wind written and, at 200 hPa (above the 11 km tropopause at 226.32 hPa and below the
/// 20 km one at 54.75 hPa), the isothermal layer's 216.65 K (USSA 1976 Table 4).
/// (Caught: `cube.rs:341` `levels_pa` → `[0.0]`; `cube.rs:388` the node index `… + field` →
/// `… − field`, which read another field or underflowed.)
#[test]
fn the_cube_keeps_the_written_levels_and_node_values() {
    let dir = tempfile::tempdir().unwrap();
    let run = Utc.with_ymd_and_hms(2026, 5, 1, 18, 0, 0).unwrap();
    let grid = GridSpec {
        ni: 3,
        nj: 3,
        lat_first_deg: 40.0,
        lon_first_deg: 280.0,
        dlat_deg: -1.0,
        dlon_deg: 1.0,
    };
    let levels = [100_000.0, 50_000.0, 20_000.0];
    let path = dir.path().join("ussa.grib2");
    standard_atmosphere_run(run, &grid, &[0, 3], &levels, 10.0, -4.0)
        .unwrap()
        .write_to(&path)
        .unwrap();
    let weather = load_gfs(&[path], None, None).unwrap();
    let cube = weather.cube();
    assert_eq!(cube.levels_pa(), &levels);
    for t in 0..2 {
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    let node = |field| cube.node(t, i, j, k, field).expect("inside the cube");
                    assert!((node(1) - 10.0).abs() < 1e-3, "u at {t} {i} {j} {k}");
                    assert!((node(2) + 4.0).abs() < 1e-3, "v at {t} {i} {j} {k}");
                }
                let t_200_hpa = cube.node(t, i, j, 2, 3).expect("inside the cube");
                assert!(
                    (t_200_hpa - 216.65).abs() < 1e-3,
                    "T at 200 hPa {t_200_hpa}"
                );
            }
        }
    }
    assert_eq!(cube.node(2, 0, 0, 0, 1), None, "a third forecast hour");
    assert_eq!(cube.node(0, 0, 0, 3, 1), None, "a fourth level");
}

/// Ground temperature written at forecast hours 0, 3 and 6 as 290, 299 and 326 K (290 + h²) is
/// linear in time between its valid times: at hour 1.5 (290 + 299)/2 = 294.5 K, at hour 4.5
/// (299 + 326)/2 = 312.5 K, and held at 326 K after hour 6 (the cube's coverage ends there).
/// (Caught: `cube.rs:735` the earlier field of the interval read at offset `k · n2` → `k / n2`,
/// which is the same for the first interval and read hour 0 for the second: 308 K.)
#[test]
fn a_surface_series_of_three_times_is_linear_within_each_interval() {
    let dir = tempfile::tempdir().unwrap();
    let run = Utc.with_ymd_and_hms(2026, 5, 1, 18, 0, 0).unwrap();
    let t_of = |hours: f64| run.timestamp() as f64 + hours * 3600.0;
    let grid = GridSpec {
        ni: 3,
        nj: 3,
        lat_first_deg: 40.0,
        lon_first_deg: 280.0,
        dlat_deg: -1.0,
        dlon_deg: 1.0,
    };
    let levels = [100_000.0, 50_000.0, 20_000.0];
    let mut w = standard_atmosphere_run(run, &grid, &[0, 3, 6], &levels, 10.0, 0.0).unwrap();
    for h in [0u32, 3, 6] {
        let tg = Field {
            parameter: Parameter::TMP,
            level: Level::Ground,
            forecast_hours: h,
            values: vec![290.0 + f64::from(h * h); 9],
        };
        w.add_message(run, &grid, &[tg]).unwrap();
    }
    let path = dir.path().join("sfc.grib2");
    w.write_to(&path).unwrap();
    let wx = load_gfs(&[path], None, None).unwrap();
    for (hours, expected_k) in [
        (0.0, 290.0),
        (1.5, 294.5),
        (3.0, 299.0),
        (4.5, 312.5),
        (6.0, 326.0),
    ] {
        let s = wx.surface(t_of(hours), 39.0, -79.0).unwrap();
        let got = s.ground_temperature_k.expect("ground temperature written");
        assert!(
            (got - expected_k).abs() < 0.01,
            "hour {hours}: {got} K vs {expected_k} K"
        );
    }
}
