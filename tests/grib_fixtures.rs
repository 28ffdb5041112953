//! The GRIB2 reader and the cube on fixtures written by habrisk's own GRIB2 writer: analytic
//! fields whose interpolated values are known exactly. Self-contained (temporary files only).

use std::path::{Path, PathBuf};

use chrono::{DateTime, TimeZone, Utc};
use habrisk::Error;
use habrisk::atmosphere::{
    geopotential_from_geometric, pressure_altitude_m, standard_at, standard_at_geopotential,
};
use habrisk::weather::Weather;
use habrisk::weather::cube::CropRegion;
use habrisk::weather::grib::{load_gfs, read_fields, weather_info};
use habrisk::weather::grib_writer::{
    Field, GFS_LEVELS_PA, Grib2Writer, GridSpec, Level, Packing, Parameter, analytic_run,
    standard_atmosphere_run,
};

fn run() -> DateTime<Utc> {
    Utc.with_ymd_and_hms(2026, 5, 1, 18, 0, 0).unwrap()
}

fn t_of(hours: f64) -> f64 {
    run().timestamp() as f64 + hours * 3600.0
}

/// 1° grid 30..40 N, 270..280 E (−90..−80), north to south, 0..360 longitudes (GFS style).
fn gfs_grid() -> GridSpec {
    GridSpec {
        ni: 11,
        nj: 11,
        lat_first_deg: 40.0,
        lon_first_deg: 270.0,
        dlat_deg: -1.0,
        dlon_deg: 1.0,
    }
}

/// The same points, south to north, −180..180 longitudes.
fn flipped_grid() -> GridSpec {
    GridSpec {
        ni: 11,
        nj: 11,
        lat_first_deg: 30.0,
        lon_first_deg: -90.0,
        dlat_deg: 1.0,
        dlon_deg: 1.0,
    }
}

const LEVELS: [f64; 6] = [100_000.0, 85_000.0, 70_000.0, 50_000.0, 25_000.0, 10_000.0];
const HOURS: [u32; 3] = [0, 3, 6];

/// Geometric height of level k: linear in lat, lon and time (so trilinear interpolation is exact).
fn z_lin(p: f64, lat: f64, lon: f64, h: f64) -> f64 {
    let lon = if lon > 180.0 { lon - 360.0 } else { lon };
    let base = habrisk::atmosphere::geometric_from_geopotential(pressure_altitude_m(p));
    base + 2.0 * (lat - 30.0) + 3.0 * (lon + 90.0) + 0.5 * h
}

/// Wind and temperature linear in geometric height, lat, lon and time.
fn truth(param: Parameter, z: f64, lat: f64, lon: f64, h: f64) -> f64 {
    let lon = if lon > 180.0 { lon - 360.0 } else { lon };
    if param == Parameter::UGRD {
        0.001 * z + 0.3 * lat - 0.2 * lon + 0.1 * h
    } else if param == Parameter::VGRD {
        -0.0005 * z + 0.1 * lon - 0.2 * h
    } else {
        288.0 - 0.0065 * z + 0.05 * lat + 0.3 * h
    }
}

fn linear_file(dir: &Path, name: &str, grid: &GridSpec) -> PathBuf {
    let w = analytic_run(
        run(),
        grid,
        &HOURS,
        &LEVELS,
        |param, p, fh, lat, lon| {
            let h = f64::from(fh);
            let z = z_lin(p, lat, lon, h);
            if param == Parameter::HGT {
                geopotential_from_geometric(z)
            } else {
                truth(param, z, lat, lon, h)
            }
        },
        Some(&|lat, _| geopotential_from_geometric(100.0 + 10.0 * (lat - 30.0))),
    )
    .unwrap();
    let path = dir.join(name);
    w.write_to(&path).unwrap();
    path
}

/// Equal up to floating-point rounding of the interpolation weights.
fn same_air(a: habrisk::weather::AirState, b: habrisk::weather::AirState) -> bool {
    let c = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(1.0);
    c(a.wind_east_mps, b.wind_east_mps)
        && c(a.wind_north_mps, b.wind_north_mps)
        && c(a.temperature_k, b.temperature_k)
        && c(a.pressure_pa, b.pressure_pa)
        && c(a.density_kg_m3, b.density_kg_m3)
}

fn expect_input_error(r: habrisk::Result<impl std::fmt::Debug>, file: &Path, words: &str) {
    match r {
        Err(Error::Input {
            file: f,
            place,
            reason,
        }) => {
            assert_eq!(f, file.display().to_string(), "{place}: {reason}");
            assert!(
                format!("{place}: {reason}").contains(words),
                "{place}: {reason}"
            );
        }
        other => panic!("expected an input error about {words}, got {other:?}"),
    }
}

#[test]
fn written_fields_read_back_equal() {
    let dir = tempfile::tempdir().unwrap();
    let path = linear_file(dir.path(), "lin.grib2", &gfs_grid());
    let fields = read_fields(&path).unwrap();
    // Per hour: 6 levels × (HGT, TMP, UGRD+VGRD) + surface HGT.
    assert_eq!(fields.len(), 3 * (6 * 4 + 1));
    let g = gfs_grid();
    for f in fields.iter().filter(|f| f.surface_type == Some(100)) {
        let p = f.surface_value.unwrap();
        let h = (f.valid_unix_s - run().timestamp()) as f64 / 3600.0;
        let param = Parameter {
            discipline: f.discipline,
            category: f.category.unwrap(),
            number: f.number.unwrap(),
        };
        for (x, (lat, lon)) in f.values.iter().zip(g.points()) {
            let z = z_lin(p, lat, lon, h);
            let want = if param == Parameter::HGT {
                geopotential_from_geometric(z)
            } else {
                truth(param, z, lat, lon, h)
            };
            // 24-bit packing: a quantum of range / 2^24, then f32.
            assert!(
                (f64::from(*x) - want).abs() < 1e-5 * want.abs().max(1.0),
                "{} {x} vs {want}",
                f.place
            );
        }
    }
}

#[test]
fn interpolation_is_exact_for_linear_fields() {
    let dir = tempfile::tempdir().unwrap();
    let path = linear_file(dir.path(), "lin.grib2", &gfs_grid());
    let w = load_gfs(&[path], None, None).unwrap();
    for &(lat, lon, h, dz) in &[
        (31.3, -88.2, 1.0, 0.3),
        (35.0, -85.0, 4.5, 0.75),
        (39.99, -80.01, 5.9, 0.1),
        (30.0, -90.0, 0.0, 0.5),
    ] {
        for k in 0..LEVELS.len() - 1 {
            let z0 = z_lin(LEVELS[k], lat, lon, h);
            let z1 = z_lin(LEVELS[k + 1], lat, lon, h);
            let z = z0 + dz * (z1 - z0);
            let a = w.air(t_of(h), lat, lon, z).unwrap();
            let tol = 2e-3;
            assert!(
                (a.wind_east_mps - truth(Parameter::UGRD, z, lat, lon, h)).abs() < tol,
                "u at {lat} {lon} {h} {z}"
            );
            assert!(
                (a.wind_north_mps - truth(Parameter::VGRD, z, lat, lon, h)).abs() < tol,
                "v"
            );
            assert!(
                (a.temperature_k - truth(Parameter::TMP, z, lat, lon, h)).abs() < tol,
                "T"
            );
            // Pressure log-linear between the levels.
            let ln_p = LEVELS[k].ln() + dz * (LEVELS[k + 1].ln() - LEVELS[k].ln());
            assert!((a.pressure_pa.ln() - ln_p).abs() < 1e-6, "p");
            assert!(
                (a.density_kg_m3 - a.pressure_pa / (habrisk::atmosphere::R_AIR * a.temperature_k))
                    .abs()
                    < 1e-12
            );
        }
    }
    // Terrain: written as geopotential, read as geometric height, bilinear.
    let s = w.surface(t_of(1.0), 32.5, -85.0).unwrap();
    assert!((s.terrain_m - 125.0).abs() < 1e-3, "{s:?}");
    assert_eq!((s.albedo, s.ground_temperature_k), (None, None));
}

#[test]
fn outside_the_cube_is_out_of_coverage() {
    let dir = tempfile::tempdir().unwrap();
    let w = load_gfs(
        &[linear_file(dir.path(), "lin.grib2", &gfs_grid())],
        None,
        None,
    )
    .unwrap();
    let z = 5000.0;
    assert!(w.air(t_of(3.0), 35.0, -85.0, z).is_ok());
    assert!(
        w.air(t_of(-0.01), 35.0, -85.0, z).is_err(),
        "before the first valid time"
    );
    assert!(w.air(t_of(6.01), 35.0, -85.0, z).is_err(), "after the last");
    assert!(w.air(t_of(3.0), 29.99, -85.0, z).is_err(), "south");
    assert!(w.air(t_of(3.0), 40.01, -85.0, z).is_err(), "north");
    assert!(w.air(t_of(3.0), 35.0, -90.01, z).is_err(), "west");
    assert!(w.air(t_of(3.0), 35.0, -79.99, z).is_err(), "east");
    assert!(w.air(t_of(3.0), 35.0, 100.0, z).is_err(), "far away");
    assert!(
        w.air(t_of(3.0), 35.0, -85.0, 17_000.0).is_err(),
        "above the 100 hPa top"
    );
    assert!(
        w.air(t_of(3.0), 35.0, -85.0, -1_500.0).is_err(),
        "far below the lowest level"
    );
    assert!(w.surface(t_of(3.0), 29.0, -85.0).is_err());
    let c = w.info().coverage;
    assert_eq!(
        (c.lat_min_deg, c.lat_max_deg, c.lon_min_deg, c.lon_max_deg),
        (30.0, 40.0, -90.0, -80.0)
    );
    assert_eq!(
        (c.time_start_unix_s, c.time_end_unix_s),
        (t_of(0.0), t_of(6.0))
    );
}

#[test]
fn longitude_convention_and_scan_direction_do_not_matter() {
    let dir = tempfile::tempdir().unwrap();
    let a = load_gfs(
        &[linear_file(dir.path(), "a.grib2", &gfs_grid())],
        None,
        None,
    )
    .unwrap();
    let b = load_gfs(
        &[linear_file(dir.path(), "b.grib2", &flipped_grid())],
        None,
        None,
    )
    .unwrap();
    // East to west too.
    let e2w = GridSpec {
        lon_first_deg: 280.0,
        dlon_deg: -1.0,
        ..gfs_grid()
    };
    let c = load_gfs(&[linear_file(dir.path(), "c.grib2", &e2w)], None, None).unwrap();
    assert_eq!(a.columns(), b.columns());
    assert_eq!(a.columns(), c.columns());
    assert_eq!(a.info().coverage, b.info().coverage);
    for &(lat, lon, h, z) in &[(31.3, -88.2, 1.0, 800.0), (36.6, -81.5, 4.0, 12_000.0)] {
        let x = a.air(t_of(h), lat, lon, z).unwrap();
        let y = b.air(t_of(h), lat, lon, z).unwrap();
        let w = c.air(t_of(h), lat, lon, z).unwrap();
        assert!(same_air(x, y), "{x:?} {y:?}");
        assert!(same_air(x, w), "{x:?} {w:?}");
        // The same point named with a 0..360 longitude.
        let lon360 = lon + 360.0;
        assert!(same_air(a.air(t_of(h), lat, lon360, z).unwrap(), x));
    }
    let cols = a.columns();
    assert_eq!(
        (cols.lat0_deg, cols.lon0_deg, cols.dlat_deg, cols.dlon_deg),
        (30.0, -90.0, 1.0, 1.0)
    );
}

#[test]
fn uniform_west_wind_on_the_standard_atmosphere() {
    let dir = tempfile::tempdir().unwrap();
    let grid = GridSpec {
        ni: 9,
        nj: 9,
        lat_first_deg: 43.0,
        lon_first_deg: 279.0,
        dlat_deg: -1.0,
        dlon_deg: 1.0,
    };
    let w = standard_atmosphere_run(run(), &grid, &HOURS, &GFS_LEVELS_PA, 10.0, 0.0).unwrap();
    let path = dir.path().join("ussa.grib2");
    w.write_to(&path).unwrap();
    let wx = load_gfs(&[path], None, None).unwrap();
    for z in [
        0.0, 1_000.0, 5_000.0, 11_000.0, 20_000.0, 30_000.0, 40_000.0,
    ] {
        let a = wx.air(t_of(2.0), 39.0, -77.0, z).unwrap();
        let s = standard_at(z);
        assert!(
            (a.wind_east_mps - 10.0).abs() < 1e-5 && a.wind_north_mps.abs() < 1e-5,
            "{z}: {a:?}"
        );
        // Between levels, linear T and log-linear p approximate the standard profile closely
        // (2.2 K off at the 11 km tropopause kink, between 250 and 200 hPa).
        assert!(
            (a.temperature_k - s.temperature_k).abs() < 2.5,
            "{z}: {} vs {}",
            a.temperature_k,
            s.temperature_k
        );
        assert!(
            (a.pressure_pa / s.pressure_pa - 1.0).abs() < 2e-3,
            "{z}: {} vs {}",
            a.pressure_pa,
            s.pressure_pa
        );
    }
    // At a level's own height the standard values are exact.
    let h500 = pressure_altitude_m(50_000.0);
    let z500 = habrisk::atmosphere::geometric_from_geopotential(h500);
    let a = wx.air(t_of(2.0), 39.0, -77.0, z500).unwrap();
    assert!((a.pressure_pa - 50_000.0).abs() < 0.05);
    assert!((a.temperature_k - standard_at_geopotential(h500).temperature_k).abs() < 1e-3);
    // Below 1000 hPa (≈ 111 m): the standard lapse rate continues to sea level and below.
    let a = wx.air(t_of(2.0), 39.0, -77.0, -300.0).unwrap();
    let s = standard_at(-300.0);
    assert!(
        (a.temperature_k - s.temperature_k).abs() < 0.01
            && (a.pressure_pa / s.pressure_pa - 1.0).abs() < 1e-4,
        "{a:?} {s:?}"
    );
}

#[test]
fn a_file_without_vgrd_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let grid = gfs_grid();
    let mut w = Grib2Writer::new();
    for &p in &LEVELS {
        for param in [Parameter::HGT, Parameter::TMP, Parameter::UGRD] {
            let values = grid.sample(|_, _| {
                if param == Parameter::HGT {
                    pressure_altitude_m(p)
                } else {
                    250.0
                }
            });
            w.add_message(
                run(),
                &grid,
                &[Field {
                    parameter: param,
                    level: Level::Isobaric { pressure_pa: p },
                    forecast_hours: 0,
                    values,
                }],
            )
            .unwrap();
        }
    }
    let path = dir.path().join("no_v.grib2");
    w.write_to(&path).unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&path), None, None),
        &path,
        "no VGRD",
    );
    let info = weather_info(std::slice::from_ref(&path)).unwrap();
    assert!(
        info.contains("NOT USABLE FOR A FLIGHT") && info.contains("VGRD"),
        "{info}"
    );
    assert!(info.contains("VGRD  isobaric: none"), "{info}");
}

#[test]
fn one_level_only_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let w = standard_atmosphere_run(run(), &gfs_grid(), &HOURS, &[50_000.0], 10.0, 0.0).unwrap();
    let path = dir.path().join("one.grib2");
    w.write_to(&path).unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&path), None, None),
        &path,
        "at least two",
    );
    let info = weather_info(std::slice::from_ref(&path)).unwrap();
    assert!(info.contains("NOT USABLE FOR A FLIGHT"), "{info}");
}

#[test]
fn truncated_empty_and_foreign_files_are_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good = linear_file(dir.path(), "good.grib2", &gfs_grid());
    let bytes = std::fs::read(&good).unwrap();
    let cut = dir.path().join("cut.grib2");
    std::fs::write(&cut, &bytes[..bytes.len() - 1000]).unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&cut), None, None),
        &cut,
        "truncated",
    );
    expect_input_error(weather_info(std::slice::from_ref(&cut)), &cut, "truncated");
    let empty = dir.path().join("empty.grib2");
    std::fs::write(&empty, b"").unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&empty), None, None),
        &empty,
        "empty",
    );
    let text = dir.path().join("page.html");
    std::fs::write(&text, b"<html>404 Not Found</html>").unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&text), None, None),
        &text,
        "not a GRIB2 file",
    );
    // GRIB edition 1.
    let mut g1 = bytes.clone();
    g1[7] = 1;
    let ed1 = dir.path().join("ed1.grb");
    std::fs::write(&ed1, &g1).unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&ed1), None, None),
        &ed1,
        "edition 1",
    );
    // A corrupt section length inside the first message.
    let mut bad = bytes.clone();
    bad[16..20].copy_from_slice(&3u32.to_be_bytes());
    let corrupt = dir.path().join("corrupt.grib2");
    std::fs::write(&corrupt, &bad).unwrap();
    expect_input_error(
        load_gfs(std::slice::from_ref(&corrupt), None, None),
        &corrupt,
        "message 1",
    );
    // Garbage in the packed data: no panic, either decoded numbers or an error naming the file.
    for seed in 0..20u64 {
        let mut garbled = bytes.clone();
        let mut x = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        for _ in 0..200 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let i = (x >> 33) as usize % garbled.len();
            garbled[i] ^= (x >> 17) as u8 | 1;
        }
        let p = dir.path().join(format!("garbled{seed}.grib2"));
        std::fs::write(&p, &garbled).unwrap();
        if let Err(e) = load_gfs(std::slice::from_ref(&p), None, None) {
            assert!(matches!(e, Error::Input { .. }), "{e}");
            assert!(e.to_string().contains(&p.display().to_string()), "{e}");
        }
    }
}

#[test]
fn a_level_missing_at_one_forecast_hour_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let grid = gfs_grid();
    let a = standard_atmosphere_run(run(), &grid, &[0], &LEVELS, 10.0, 0.0).unwrap();
    let b = standard_atmosphere_run(run(), &grid, &[3], &LEVELS[..5], 10.0, 0.0).unwrap();
    let (pa, pb) = (dir.path().join("f000.grib2"), dir.path().join("f003.grib2"));
    a.write_to(&pa).unwrap();
    b.write_to(&pb).unwrap();
    let e = load_gfs(&[pa, pb.clone()], None, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&pb.display().to_string()) && e.contains("100 hPa"),
        "{e}"
    );
}

#[test]
fn files_of_one_run_combine_and_different_runs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let grid = gfs_grid();
    let mut paths = Vec::new();
    for h in HOURS {
        let w = standard_atmosphere_run(run(), &grid, &[h], &LEVELS, 10.0, 0.0).unwrap();
        let p = dir.path().join(format!("gfs.t18z.f{h:03}"));
        w.write_to(&p).unwrap();
        paths.push(p);
    }
    let w = load_gfs(&paths, None, None).unwrap();
    assert_eq!(w.cube().times_unix_s().len(), 3);
    assert_eq!(w.info().files.len(), 3);
    assert_eq!(w.info().run.as_deref(), Some("2026-05-01T18:00:00+00:00"));
    let other_run = Utc.with_ymd_and_hms(2026, 5, 1, 12, 0, 0).unwrap();
    let o = standard_atmosphere_run(other_run, &grid, &[6, 9], &LEVELS, 5.0, 0.0).unwrap();
    let po = dir.path().join("gfs.t12z");
    o.write_to(&po).unwrap();
    let mut all = paths.clone();
    all.push(po);
    let e = load_gfs(&all, None, None).unwrap_err().to_string();
    assert!(
        e.contains("2 different GFS runs") && e.contains("2026-05-01T12:00:00+00:00"),
        "{e}"
    );
    let w12 = load_gfs(&all, None, Some(other_run)).unwrap();
    assert_eq!(w12.cube().times_unix_s().len(), 2);
    assert!(
        (w12.air(t_of(-6.0 + 7.0), 35.0, -85.0, 3000.0)
            .unwrap()
            .wind_east_mps
            - 5.0)
            .abs()
            < 1e-5
    );
    let e = load_gfs(
        &all,
        None,
        Some(Utc.with_ymd_and_hms(2026, 5, 2, 0, 0, 0).unwrap()),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no field of the GFS run"), "{e}");
}

#[test]
fn cropping_keeps_the_answers_and_refuses_a_region_outside() {
    let dir = tempfile::tempdir().unwrap();
    let path = linear_file(dir.path(), "lin.grib2", &gfs_grid());
    let full = load_gfs(std::slice::from_ref(&path), None, None).unwrap();
    // 1 h flight from (35N, 85W) at +1 h: 360 km margin, 3.2° of latitude.
    let crop = CropRegion::around_launch(35.0, -85.0, t_of(1.0), 3600.0);
    let c = load_gfs(std::slice::from_ref(&path), Some(&crop), None).unwrap();
    assert!(c.cube().memory_bytes() < full.cube().memory_bytes());
    assert_eq!(
        c.cube().times_unix_s(),
        &[t_of(0.0), t_of(3.0)],
        "0 h..3 h bracket 0 h..3 h"
    );
    let cov = c.info().coverage;
    assert!(
        cov.lat_min_deg <= crop.lat_min_deg && cov.lat_max_deg >= crop.lat_max_deg,
        "{cov:?} {crop:?}"
    );
    assert!(
        cov.lon_min_deg <= crop.lon_min_deg && cov.lon_max_deg >= crop.lon_max_deg,
        "{cov:?} {crop:?}"
    );
    for &(lat, lon, h, z) in &[(35.0, -85.0, 1.0, 9_000.0), (37.1, -82.4, 2.5, 300.0)] {
        assert!(same_air(
            c.air(t_of(h), lat, lon, z).unwrap(),
            full.air(t_of(h), lat, lon, z).unwrap()
        ));
    }
    assert!(
        c.air(t_of(5.0), 35.0, -85.0, 3000.0).is_err(),
        "cropped away in time"
    );
    let far = CropRegion::around_launch(-20.0, 40.0, t_of(1.0), 3600.0);
    let e = load_gfs(std::slice::from_ref(&path), Some(&far), None).unwrap_err();
    assert!(
        matches!(e, Error::Input { .. }) && e.to_string().contains("the flight needs"),
        "{e}"
    );
    let late = CropRegion::around_launch(35.0, -85.0, t_of(48.0), 3600.0);
    let e = load_gfs(std::slice::from_ref(&path), Some(&late), None).unwrap_err();
    assert!(
        e.to_string()
            .contains("the files cover 2026-05-01T18:00:00+00:00 to"),
        "{e}"
    );
}

#[test]
fn a_global_grid_wraps_at_the_antimeridian_and_crops_across_it() {
    let dir = tempfile::tempdir().unwrap();
    // 10° global grid, 0..350 E, wind u = longitude-dependent so wrapping is visible.
    let grid = GridSpec {
        ni: 36,
        nj: 19,
        lat_first_deg: 90.0,
        lon_first_deg: 0.0,
        dlat_deg: -10.0,
        dlon_deg: 10.0,
    };
    let w = analytic_run(
        run(),
        &grid,
        &[0, 6],
        &LEVELS,
        |param, p, _, _, lon| {
            if param == Parameter::HGT {
                pressure_altitude_m(p)
            } else if param == Parameter::UGRD {
                (lon.to_radians()).cos() * 10.0
            } else if param == Parameter::TMP {
                250.0
            } else {
                0.0
            }
        },
        None,
    )
    .unwrap();
    let path = dir.path().join("global.grib2");
    w.write_to(&path).unwrap();
    let g = load_gfs(std::slice::from_ref(&path), None, None).unwrap();
    assert_eq!(g.info().coverage.lon_min_deg, -180.0);
    assert_eq!(g.info().coverage.lon_max_deg, 180.0);
    assert!(g.info().description.contains("terrain taken as 0 m"));
    let z = 5000.0;
    // Between 350 E and 0 E: halfway, linear between cos(350°)·10 and 10.
    let a = g.air(t_of(1.0), 20.0, -5.0, z).unwrap();
    let want = 0.5 * (10.0 + 10.0 * 350f64.to_radians().cos());
    assert!((a.wind_east_mps - want).abs() < 1e-4, "{a:?}");
    assert!(g.air(t_of(1.0), 20.0, 179.9, z).is_ok() && g.air(t_of(1.0), 90.0, -180.0, z).is_ok());
    // A crop around a launch on the antimeridian keeps both sides and the same values.
    let crop = CropRegion::around_launch(0.0, 179.0, t_of(1.0), 3600.0);
    assert!(crop.lon_min_deg > crop.lon_max_deg);
    let c = load_gfs(std::slice::from_ref(&path), Some(&crop), None).unwrap();
    assert!(c.cube().axes().nlon < 36);
    for lon in [177.0, 179.5, -179.5, -176.0] {
        assert!(
            same_air(
                c.air(t_of(1.0), 1.0, lon, z).unwrap(),
                g.air(t_of(1.0), 1.0, lon, z).unwrap()
            ),
            "{lon}"
        );
    }
    assert!(c.air(t_of(1.0), 1.0, 0.0, z).is_err());
}

#[test]
fn surface_fields_convert_units_and_a_constant_field_packs_in_zero_bits() {
    let dir = tempfile::tempdir().unwrap();
    let grid = gfs_grid();
    let mut w = standard_atmosphere_run(run(), &grid, &[0, 3], &LEVELS, 10.0, 0.0).unwrap();
    w.packing = Packing {
        bits_per_value: 0,
        decimal_scale: 0,
    };
    for h in [0u32, 3] {
        let albedo = Field {
            parameter: Parameter::ALBEDO,
            level: Level::Ground,
            forecast_hours: h,
            values: vec![25.0; 121],
        };
        let tg = Field {
            parameter: Parameter::TMP,
            level: Level::Ground,
            forecast_hours: h,
            values: vec![290.0 + f64::from(h); 121],
        };
        w.add_message(run(), &grid, &[albedo, tg]).unwrap();
    }
    let path = dir.path().join("sfc.grib2");
    w.write_to(&path).unwrap();
    let f = read_fields(&path).unwrap();
    let last = f.last().unwrap();
    assert_eq!(last.values, vec![293.0f32; 121], "0-bit constant field");
    let wx = load_gfs(std::slice::from_ref(&path), None, None).unwrap();
    let s = wx.surface(t_of(1.5), 35.0, -85.0).unwrap();
    assert!((s.albedo.unwrap() - 0.25).abs() < 1e-6);
    assert!((s.ground_temperature_k.unwrap() - 291.5).abs() < 1e-4);
    assert_eq!(s.terrain_m, 0.0);
    let info = weather_info(&[path]).unwrap();
    assert!(
        info.contains("surface albedo: 2 fields") && info.contains("ground temperature: 2 fields"),
        "{info}"
    );
}
