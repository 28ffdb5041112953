//! The GRIB2 reader against real NOAA GFS files committed in `fixtures/` (`fixtures/grib2`, and
//! the 2026-05-01 18Z DC run one file per forecast hour in `fixtures/gfs/2026050118_dc`) and the
//! values ecCodes decodes from them (`fixture_reference_values_eccodes.json`). The files that
//! cannot be committed are in `grib_real_data.rs`.

mod common;

use std::path::{Path, PathBuf};

use habrisk::atmosphere::geometric_from_geopotential;
use habrisk::weather::Weather;
use habrisk::weather::cube::CropRegion;
use habrisk::weather::grib::{GribField, load_gfs, read_fields, weather_info};

fn grib_dir() -> PathBuf {
    common::repo().join("fixtures/grib2")
}

/// (discipline, category, number, surface type) of an ecCodes shortName/typeOfLevel.
fn numbers(short: &str, level_type: &str) -> (u8, u8, u8, u8) {
    let st = if level_type == "isobaricInhPa" {
        100
    } else {
        1
    };
    match short {
        "gh" | "orog" => (0, 3, 5, st),
        "t" => (0, 0, 0, st),
        "u" => (0, 2, 2, st),
        "v" => (0, 2, 3, st),
        "sp" => (0, 3, 0, st),
        "lsm" => (2, 0, 0, st),
        "avg_al" => (0, 19, 1, st),
        other => panic!("unknown shortName {other}"),
    }
}

fn stats(v: &[f32]) -> (f64, f64, f64) {
    let min = v.iter().copied().fold(f32::INFINITY, f32::min) as f64;
    let max = v.iter().copied().fold(f32::NEG_INFINITY, f32::max) as f64;
    let mean = v.iter().map(|x| f64::from(*x)).sum::<f64>() / v.len() as f64;
    (min, max, mean)
}

fn check_against_eccodes(dir: &Path, file: &str) {
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(common::data_file(
            dir,
            "fixture_reference_values_eccodes.json",
        ))
        .unwrap(),
    )
    .unwrap();
    let expected = reference[file].as_array().unwrap();
    let fields = read_fields(&common::data_file(dir, file)).unwrap();
    assert_eq!(
        fields.len(),
        expected.len(),
        "{file}: one decoded field per ecCodes field"
    );
    for (f, e) in fields.iter().zip(expected) {
        let what = format!(
            "{file} {} {} {} {}",
            f.place, e["shortName"], e["typeOfLevel"], e["level"]
        );
        let (d, c, n, st) = numbers(
            e["shortName"].as_str().unwrap(),
            e["typeOfLevel"].as_str().unwrap(),
        );
        assert_eq!(f.discipline, d, "{what}");
        assert_eq!(
            (f.category, f.number, f.surface_type),
            (Some(c), Some(n), Some(st)),
            "{what}"
        );
        if st == 100 {
            let hpa = e["level"].as_f64().unwrap();
            assert!(
                (f.surface_value.unwrap() - hpa * 100.0).abs() < 1e-6,
                "{what}"
            );
        }
        assert_eq!(f.packing as u64, e["drt"].as_u64().unwrap(), "{what}");
        let (min, max, mean) = stats(&f.values);
        let tol = 1e-4 * e["max"].as_f64().unwrap().abs().max(1.0);
        assert!(
            (min - e["min"].as_f64().unwrap()).abs() < tol,
            "{what} min {min}"
        );
        assert!(
            (max - e["max"].as_f64().unwrap()).abs() < tol,
            "{what} max {max}"
        );
        assert!(
            (mean - e["mean"].as_f64().unwrap()).abs() < tol,
            "{what} mean {mean}"
        );
        let at = |lat: f64, lon: f64| f64::from(f.value_at(lat, lon).unwrap());
        assert!(
            (at(90.0, 0.0) - e["value_lat90_lon0"].as_f64().unwrap()).abs() < tol,
            "{what} (90N, 0E)"
        );
        assert!(
            (at(40.0, 282.5) - e["value_lat40_lon282p5"].as_f64().unwrap()).abs() < tol,
            "{what} (40N, 282.5E)"
        );
        // The same node through the −180..180 convention.
        assert_eq!(f.value_at(40.0, -77.5), f.value_at(40.0, 282.5));
    }
}

#[test]
fn four_level_fixture_matches_eccodes() {
    let dir = grib_dir();
    check_against_eccodes(&dir, "fixture_gfs2p5_2011100800_f072_uvgt_4lev.grib2");
}

#[test]
fn all_level_fixture_with_surface_matches_eccodes() {
    let dir = grib_dir();
    check_against_eccodes(
        &dir,
        "fixture_gfs2p5_2011100800_f072_uvgt_allplev_sfc.grib2",
    );
}

#[test]
fn v_is_not_lost_in_shared_messages() {
    let dir = grib_dir();
    let fields = read_fields(&common::data_file(
        &dir,
        "fixture_gfs2p5_2011100800_f072_uvgt_4lev.grib2",
    ))
    .unwrap();
    // 12 messages hold 16 fields: U and V share a message at each level.
    assert_eq!(fields.len(), 16);
    let v: Vec<&GribField> = fields
        .iter()
        .filter(|f| f.number == Some(3) && f.category == Some(2))
        .collect();
    assert_eq!(v.len(), 4, "one VGRD per level");
    assert!(
        v.iter().all(|f| f.place.ends_with("field 2")),
        "V is the second field of its message"
    );
    // The loaded weather has both components: at (40N, 282.5E) and 250 hPa ecCodes gives
    // u = 9.4 at 100 hPa... check through the reference values of 250 hPa here.
    let w = load_gfs(
        &[common::data_file(
            &dir,
            "fixture_gfs2p5_2011100800_f072_uvgt_4lev.grib2",
        )],
        None,
        None,
    );
    // One valid time only: load works, the cube covers that instant.
    let w = w.unwrap();
    let info = w.info();
    assert_eq!(info.kind, "gfs");
    assert_eq!(info.run.as_deref(), Some("2011-10-08T00:00:00+00:00"));
    let t = info.coverage.time_start_unix_s;
    assert_eq!(t, info.coverage.time_end_unix_s);
    let hgt100 = fields
        .iter()
        .find(|f| f.category == Some(3) && f.surface_value == Some(10_000.0))
        .unwrap();
    let u100 = fields
        .iter()
        .find(|f| f.category == Some(2) && f.number == Some(2) && f.surface_value == Some(10_000.0))
        .unwrap();
    let v100 = fields
        .iter()
        .find(|f| f.category == Some(2) && f.number == Some(3) && f.surface_value == Some(10_000.0))
        .unwrap();
    let z = geometric_from_geopotential(f64::from(hgt100.value_at(40.0, 282.5).unwrap()));
    let a = w.air(t, 40.0, -77.5, z).unwrap();
    assert!((a.wind_east_mps - 9.4).abs() < 1e-3, "{a:?}");
    assert!((a.wind_north_mps - -1.14).abs() < 1e-3, "{a:?}");
    assert!((a.wind_east_mps - f64::from(u100.value_at(40.0, 282.5).unwrap())).abs() < 1e-4);
    assert!((a.wind_north_mps - f64::from(v100.value_at(40.0, 282.5).unwrap())).abs() < 1e-4);
}

#[test]
fn three_packings_of_one_field_decode_equal_to_eccodes() {
    let dir = grib_dir();
    let mut decoded = Vec::new();
    for (drt, name) in [(0, "0"), (3, "3"), (40, "40")] {
        let fields = read_fields(&common::data_file(
            &dir,
            &format!("fixture_gfs2p5_2004120912_f072_uv250_tmpl5_{name}.grib2"),
        ))
        .unwrap();
        assert_eq!(fields.len(), 2, "u and v");
        assert!(fields.iter().all(|f| f.packing == drt));
        let (u, v) = (&fields[0], &fields[1]);
        assert_eq!((u.number, v.number), (Some(2), Some(3)));
        let (min, max, mean) = stats(&u.values);
        assert!(
            (min - -35.0).abs() < 1e-4 && (max - 84.7).abs() < 1e-4,
            "5.{drt} u {min} {max}"
        );
        assert!((mean - 14.136396).abs() < 1e-4, "5.{drt} u mean {mean}");
        assert!((u.values[0] as f64 - -6.2).abs() < 1e-4, "u[0,0]");
        assert!(
            (u.values[20 * 144 + 40] as f64 - 31.3).abs() < 1e-4,
            "u[20,40]"
        );
        let (min, max, mean) = stats(&v.values);
        assert!(
            (min - -64.2).abs() < 1e-4 && (max - 57.8).abs() < 1e-4,
            "5.{drt} v {min} {max}"
        );
        assert!((mean - 0.011558).abs() < 1e-4, "5.{drt} v mean {mean}");
        decoded.push((u.values.clone(), v.values.clone()));
    }
    for d in &decoded[1..] {
        for (a, b) in
            d.0.iter()
                .zip(&decoded[0].0)
                .chain(d.1.iter().zip(&decoded[0].1))
        {
            assert!((a - b).abs() < 1e-4, "{a} vs {b}");
        }
    }
}

#[test]
fn zero_bit_constant_field_decodes() {
    let dir = grib_dir();
    let f = read_fields(&common::data_file(
        &dir,
        "gribrs_gdas.t12z.pgrb2.0p25.f000.46",
    ))
    .unwrap();
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].packing, 3);
    assert_eq!(f[0].values.len(), 1440 * 721);
    let first = f[0].values[0];
    assert!(first.is_finite());
    assert!(f[0].values.iter().all(|x| *x == first));
}

#[test]
fn real_dc_region_files_load_and_interpolate_at_nodes() {
    let files = common::dc_gfs_files();
    let info = weather_info(&files).unwrap();
    println!("{info}");
    assert!(info.contains("usable for a flight: yes"), "{info}");
    let w = load_gfs(&files, None, None).unwrap();
    let i = w.info();
    assert_eq!(i.run.as_deref(), Some("2026-05-01T18:00:00+00:00"));
    assert!(!i.synthetic);
    let t0 = chrono::DateTime::parse_from_rfc3339("2026-05-01T18:00:00Z")
        .unwrap()
        .timestamp() as f64;
    assert_eq!(i.coverage.time_start_unix_s, t0);
    assert_eq!(i.coverage.time_end_unix_s, t0 + 24.0 * 3600.0);
    assert_eq!(
        (i.coverage.lat_min_deg, i.coverage.lat_max_deg),
        (28.0, 48.0)
    );
    assert_eq!(
        (i.coverage.lon_min_deg, i.coverage.lon_max_deg),
        (-86.0, -66.0)
    );
    assert_eq!(w.cube().levels_pa().len(), 31);
    assert_eq!(w.cube().times_unix_s().len(), 9);
    let cols = w.columns();
    assert_eq!(
        (cols.dlat_deg, cols.dlon_deg, cols.lat0_deg, cols.lon0_deg),
        (0.5, 0.5, 28.0, -86.0)
    );
    // At a node (39N, 283E = -77E), f006, 500 hPa: the grid values, at the geometric height of
    // the node's geopotential height.
    let fields: Vec<GribField> = files.iter().flat_map(|f| read_fields(f).unwrap()).collect();
    let t6 = t0 + 6.0 * 3600.0;
    let pick = |cat: u8, num: u8| {
        fields
            .iter()
            .find(|f| {
                f.category == Some(cat)
                    && f.number == Some(num)
                    && f.surface_value == Some(50_000.0)
                    && f.valid_unix_s as f64 == t6
            })
            .unwrap()
            .value_at(39.0, 283.0)
            .unwrap() as f64
    };
    let z = geometric_from_geopotential(pick(3, 5));
    assert!(
        z > pick(3, 5),
        "geometric height is above the geopotential height"
    );
    let a = w.air(t6, 39.0, -77.0, z).unwrap();
    assert!((a.wind_east_mps - pick(2, 2)).abs() < 1e-4, "{a:?}");
    assert!((a.wind_north_mps - pick(2, 3)).abs() < 1e-4, "{a:?}");
    assert!((a.temperature_k - pick(0, 0)).abs() < 1e-3, "{a:?}");
    assert!((a.pressure_pa - 50_000.0).abs() < 1e-6 * 50_000.0, "{a:?}");
    // Surface HGT is 0 m in this file.
    assert_eq!(w.surface(t6, 39.0, -77.0).unwrap().terrain_m, 0.0);
    // Outside in time, space and height.
    assert!(w.air(t0 - 1.0, 39.0, -77.0, 5000.0).is_err());
    assert!(
        w.air(t0 + 24.0 * 3600.0 + 1.0, 39.0, -77.0, 5000.0)
            .is_err()
    );
    assert!(w.air(t6, 48.1, -77.0, 5000.0).is_err());
    assert!(w.air(t6, 39.0, -65.9, 5000.0).is_err());
    assert!(w.air(t6, 39.0, -77.0, 60_000.0).is_err());
    // Cropped around a DC launch at 20Z for a 3 h flight: smaller, same answers.
    let crop = CropRegion::around_launch(39.0, -77.0, t0 + 2.0 * 3600.0, 3.0 * 3600.0);
    let c = load_gfs(&files, Some(&crop), None).unwrap();
    assert!(c.cube().memory_bytes() < w.cube().memory_bytes());
    assert_eq!(
        c.cube().times_unix_s().len(),
        3,
        "f000, f003, f006 bracket 19Z..24Z"
    );
    let b = c.air(t0 + 4.0 * 3600.0, 38.3, -76.1, 12_345.0).unwrap();
    let a = w.air(t0 + 4.0 * 3600.0, 38.3, -76.1, 12_345.0).unwrap();
    assert_eq!(a, b);
}

#[test]
fn different_runs_are_refused_unless_one_is_chosen() {
    let dir = grib_dir();
    let a = common::data_file(&dir, "fixture_gfs2p5_2011100800_f072_uvgt_4lev.grib2");
    let both: Vec<PathBuf> = std::iter::once(a).chain(common::dc_gfs_files()).collect();
    let e = load_gfs(&both, None, None).unwrap_err().to_string();
    assert!(e.contains("2 different GFS runs"), "{e}");
    let run = chrono::DateTime::parse_from_rfc3339("2026-05-01T18:00:00Z")
        .unwrap()
        .to_utc();
    // Choosing the run keeps only its fields; the 2.5° grid of the other run is then not mixed in.
    let w = load_gfs(&both, None, Some(run)).unwrap();
    assert_eq!(w.cube().times_unix_s().len(), 9);
}

#[test]
fn weather_info_reports_the_2011_file() {
    let dir = grib_dir();
    let info = weather_info(&[common::data_file(
        &dir,
        "fixture_gfs2p5_2011100800_f072_uvgt_allplev_sfc.grib2",
    )])
    .unwrap();
    println!("{info}");
    assert!(info.contains("2011-10-08T00:00:00+00:00"), "{info}");
    assert!(info.contains("26 levels"), "{info}");
    assert!(info.contains("only one valid time"), "{info}");
    assert!(info.contains("surface albedo: 1 field"), "{info}");
}

/// The committed split of the DC run: one file per forecast hour, named for it, each holding
/// that hour's 125 messages of one run (the README's `gfs.t18z.pgrb2.0p50.f0*` glob).
#[test]
fn the_dc_run_is_one_file_per_forecast_hour() {
    let t0 = chrono::DateTime::parse_from_rfc3339("2026-05-01T18:00:00Z")
        .unwrap()
        .timestamp();
    for (h, file) in common::DC_GFS_HOURS.iter().zip(common::dc_gfs_files()) {
        let fields = read_fields(&file).unwrap();
        assert!(
            fields
                .iter()
                .all(|f| f.valid_unix_s == t0 + i64::from(*h) * 3600),
            "{}: every field valid at f{h:03}",
            file.display()
        );
        assert!(fields.iter().all(|f| f.run_unix_s == t0));
        // 31 levels × HGT, TMP, UGRD, VGRD + surface HGT.
        assert_eq!(fields.len(), 31 * 4 + 1, "{}", file.display());
    }
}

/// The packing resolution of every isobaric HGT, TMP, UGRD and VGRD field in a GRIB2 file, read
/// from the raw bytes independently of habrisk's reader: per message, section 4 (octets 10–11
/// template, 12–13 category and number, 23 surface type, 24 scale factor, 25–28 scaled value)
/// and section 5 (octets 16–17 binary scale E, 18–19 decimal scale D, both sign and magnitude;
/// WMO GRIB2 regulation 92.9.4): the packed values are R + X·2^E / 10^D with X an integer, so
/// 2^E·10^−D is the file's own step. Returns ((category, number, pressure Pa), step).
fn packing_steps(path: &Path) -> Vec<((u8, u8, f64), f64)> {
    let b = std::fs::read(path).unwrap();
    let signed = |hi: u8, lo: u8| {
        let m = i32::from(u16::from_be_bytes([hi & 0x7f, lo]));
        if hi & 0x80 != 0 { -m } else { m }
    };
    let mut out = Vec::new();
    let mut m = 0;
    while m + 16 <= b.len() && &b[m..m + 4] == b"GRIB" {
        let total = u64::from_be_bytes(b[m + 8..m + 16].try_into().unwrap()) as usize;
        let mut s = m + 16;
        let mut key = None;
        while s + 5 <= m + total && &b[s..s + 4] != b"7777" {
            let len = u32::from_be_bytes(b[s..s + 4].try_into().unwrap()) as usize;
            let sec = &b[s..s + len];
            match sec[4] {
                4 => {
                    let scaled = f64::from(u32::from_be_bytes(sec[24..28].try_into().unwrap()));
                    key = (sec[22] == 100).then(|| {
                        (
                            sec[9],
                            sec[10],
                            scaled / 10f64.powi(i32::from(sec[23] as i8)),
                        )
                    });
                }
                5 => {
                    if let Some(k) = key.take() {
                        let (e, d) = (signed(sec[15], sec[16]), signed(sec[17], sec[18]));
                        out.push((k, 2f64.powi(e) / 10f64.powi(d)));
                    }
                }
                _ => {}
            }
            s += len;
        }
        m += total;
    }
    out
}

#[test]
fn sixteen_bit_member_storage_rounds_within_the_files_own_packing_step() {
    // Issue 14: NWP ensemble members are held in 16-bit fixed point (Cube::compact). On the real
    // GFS DC files (41 × 41 points, 9 times), the largest rounding of every level and field (half
    // its fixed-point step) must stay below the step NCEP packed that field with, so the 16-bit
    // cube adds less than the file's own resolution. Measured: winds 0.001 m/s packing, 16-bit
    // steps 0.21–1.72 × it (the jet levels, widest ranges, the highest); heights 0.1 gpm
    // packing, steps ≤ 0.14 × it; temperature 0.01 K packing, steps ≤ 0.009 × it. Geometric
    // height is compared with the HGT step scaled by dz/dH ≤ 1.01 below 32 km (USSA 1976
    // eq 18: (r₀/(r₀ − H))²).
    let files = common::dc_gfs_files();
    let w = load_gfs(&files, None, None).unwrap();
    let mut q = w.cube().clone();
    q.compact().unwrap();
    let levels = q.levels_pa().to_vec();
    let mut file_step = vec![[f64::INFINITY; 4]; levels.len()];
    for f in &files {
        for ((cat, num, p), step) in packing_steps(f) {
            let field = match (cat, num) {
                (3, 5) => 0,
                (2, 2) => 1,
                (2, 3) => 2,
                (0, 0) => 3,
                _ => continue,
            };
            if let Some(k) = levels.iter().position(|l| (l - p).abs() < 1e-6) {
                file_step[k][field] = file_step[k][field].min(step);
            }
        }
    }
    let mut ratio_max = 0.0f64;
    for (k, fs) in file_step.iter().enumerate() {
        for (f, &packed) in fs.iter().enumerate() {
            assert!(
                packed.is_finite(),
                "no packing step read for level {k} field {f}"
            );
            let ours = q.compact_step(k, f).unwrap();
            let allowed = if f == 0 { 1.01 * packed } else { packed };
            assert!(
                0.5 * ours < allowed,
                "{} hPa field {f}: 16-bit rounding {} not below the file's step {packed}",
                levels[k] / 100.0,
                0.5 * ours
            );
            // Heights and temperatures far finer than their packing.
            assert!(
                f == 1 || f == 2 || ours < 0.2 * allowed,
                "{k} {f}: {ours} vs {packed}"
            );
            ratio_max = ratio_max.max(0.5 * ours / allowed);
        }
    }
    println!("largest 16-bit rounding / file packing step: {ratio_max:.3}");
    // And the cube answers the same air to that resolution.
    let t = 1_777_658_400.0 + 4.0 * 3600.0; // 2026-05-01T22:00Z, f004 of the 18Z run
    for (lat, lon, alt) in [
        (38.3, -76.1, 12_345.0),
        (41.7, -80.2, 3_000.0),
        (35.0, -70.0, 26_000.0),
    ] {
        let a = w.cube().air_at(t, lat, lon, alt).unwrap();
        let b = q.air_at(t, lat, lon, alt).unwrap();
        assert!((a.u_mps - b.u_mps).abs() < 0.01 && (a.v_mps - b.v_mps).abs() < 0.01);
        assert!((a.temperature_k - b.temperature_k).abs() < 0.01);
    }
}
