//! NWP ensemble members (GEFS: GRIB2 product definition template 4.1) read by habrisk's GRIB2
//! reader. The files are written by habrisk's own writer with known, different winds per member,
//! so every expectation is a number the test chose, not one the reader produced.

use std::path::{Path, PathBuf};

use chrono::{DateTime, TimeZone, Utc};
use habrisk::error::Error;
use habrisk::weather::Weather;
use habrisk::weather::grib::{EnsembleMember, load_gfs, load_gfs_members, weather_info};
use habrisk::weather::grib_writer::{
    GFS_LEVELS_PA, Grib2Writer, GridSpec, standard_atmosphere_run_into,
};

const GRID: GridSpec = GridSpec {
    ni: 21,
    nj: 17,
    lat_first_deg: 34.0,
    lon_first_deg: 277.0,
    dlat_deg: 0.5,
    dlon_deg: 0.5,
};

fn run() -> DateTime<Utc> {
    Utc.with_ymd_and_hms(2026, 5, 1, 0, 0, 0).unwrap()
}

/// GEFS's control (`gec00`: code table 4.6 type 1, perturbation 0) and perturbed members
/// (`gepNN`: type 3), in an ensemble of `size`.
fn member(perturbation: u8, size: u8) -> EnsembleMember {
    EnsembleMember {
        kind: if perturbation == 0 { 1 } else { 3 },
        perturbation,
        size,
    }
}

/// A file of the US Standard Atmosphere with a uniform wind (u, v) at the given forecast hours,
/// written as `member` (template 4.1) or as a deterministic run (template 4.0).
fn write(
    dir: &Path,
    name: &str,
    member: Option<EnsembleMember>,
    hours: &[u32],
    (u, v): (f64, f64),
) -> PathBuf {
    let mut w = Grib2Writer::new();
    w.member = member;
    let path = dir.join(name);
    standard_atmosphere_run_into(w, run(), &GRID, hours, &GFS_LEVELS_PA, u, v)
        .unwrap()
        .write_to(&path)
        .unwrap();
    path
}

fn wind_at(w: &dyn Weather) -> (f64, f64) {
    let t = run().timestamp() as f64 + 3.0 * 3600.0;
    let a = w.air(t, 38.0, -78.0, 10_000.0).unwrap();
    (a.wind_east_mps, a.wind_north_mps)
}

fn input_reason(e: Error) -> String {
    match e {
        Error::Input {
            file,
            place,
            reason,
        } => format!("{file} | {place} | {reason}"),
        other => panic!("expected an input error, got {other}"),
    }
}

const HOURS: [u32; 3] = [0, 3, 6];

#[test]
fn each_member_of_an_ensemble_keeps_its_own_wind() {
    let dir = tempfile::tempdir().unwrap();
    let files = vec![
        write(dir.path(), "gec00", Some(member(0, 3)), &HOURS, (10.0, 0.0)),
        write(dir.path(), "gep01", Some(member(1, 3)), &HOURS, (0.0, 7.0)),
        write(
            dir.path(),
            "gep02",
            Some(member(2, 3)),
            &HOURS,
            (-4.0, -3.0),
        ),
    ];
    let members = load_gfs_members(&files, None, None).unwrap();
    let got: Vec<(u8, u8, (f64, f64))> = members
        .iter()
        .map(|(m, w)| {
            let m = m.expect("an ensemble member");
            let (u, v) = wind_at(w);
            (
                m.perturbation,
                m.kind,
                ((u * 1e3).round(), (v * 1e3).round()),
            )
        })
        .collect();
    assert_eq!(
        got,
        vec![
            (0, 1, (10_000.0, 0.0)),
            (1, 3, (0.0, 7_000.0)),
            (2, 3, (-4_000.0, -3_000.0)),
        ]
    );
    // Each member's provenance names its own file only.
    for ((_, w), f) in members.iter().zip(&files) {
        assert_eq!(w.info().files, vec![f.display().to_string()]);
        assert!(w.info().description.contains("NWP ensemble member"));
    }
}

#[test]
fn members_mixed_in_one_file_are_told_apart() {
    let dir = tempfile::tempdir().unwrap();
    let a = write(dir.path(), "a", Some(member(1, 2)), &HOURS, (3.0, 0.0));
    let b = write(dir.path(), "b", Some(member(2, 2)), &HOURS, (0.0, 5.0));
    let both = dir.path().join("both.grib2");
    let bytes = [std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap()].concat();
    std::fs::write(&both, bytes).unwrap();
    let members = load_gfs_members(std::slice::from_ref(&both), None, None).unwrap();
    assert_eq!(members.len(), 2);
    assert!((wind_at(&members[0].1).0 - 3.0).abs() < 1e-3);
    assert!((wind_at(&members[1].1).1 - 5.0).abs() < 1e-3);
}

#[test]
fn one_member_alone_flies_like_the_deterministic_run_of_the_same_field() {
    let dir = tempfile::tempdir().unwrap();
    let det = write(dir.path(), "gfs", None, &HOURS, (6.0, -2.0));
    let one = write(
        dir.path(),
        "gep07",
        Some(member(7, 31)),
        &HOURS,
        (6.0, -2.0),
    );
    let wd = load_gfs(&[det], None, None).unwrap();
    let wm = load_gfs(&[one], None, None).unwrap();
    let t0 = run().timestamp() as f64;
    for (dt, lat, lon, alt) in [
        (0.0, 35.0, -82.0, 500.0),
        (5_000.0, 38.3, -78.7, 12_345.0),
        (21_000.0, 41.9, -73.2, 31_000.0),
    ] {
        assert_eq!(
            wd.air(t0 + dt, lat, lon, alt).unwrap(),
            wm.air(t0 + dt, lat, lon, alt).unwrap()
        );
        assert_eq!(
            wd.surface(t0 + dt, lat, lon).unwrap(),
            wm.surface(t0 + dt, lat, lon).unwrap()
        );
    }
    assert!(wm.info().description.contains("member 7"));
}

#[test]
fn several_members_are_not_silently_flown_as_one() {
    let dir = tempfile::tempdir().unwrap();
    let files = vec![
        write(dir.path(), "gec00", Some(member(0, 2)), &HOURS, (1.0, 0.0)),
        write(dir.path(), "gep01", Some(member(1, 2)), &HOURS, (2.0, 0.0)),
    ];
    let why = input_reason(load_gfs(&files, None, None).unwrap_err());
    assert!(why.contains("2 members"), "{why}");
    assert!(why.contains("0 (control), 1"), "{why}");
    let info = weather_info(&files).unwrap();
    assert!(
        info.contains("NWP ensemble members (2): 0 (control), 1"),
        "{info}"
    );
    // Usable for a flight: as an NWP ensemble, member i on NWP member i mod 2.
    assert!(!info.contains("NOT USABLE FOR A FLIGHT"), "{info}");
    assert!(info.contains("NWP member i mod 2"), "{info}");
    // A member missing a forecast hour makes the set unusable, and `weather info` says so.
    let mut short = files.clone();
    short.push(write(
        dir.path(),
        "gep02",
        Some(member(2, 3)),
        &HOURS[..2],
        (3.0, 0.0),
    ));
    let info = weather_info(&short).unwrap();
    assert!(info.contains("NOT USABLE FOR A FLIGHT"), "{info}");
}

#[test]
fn deterministic_and_ensemble_fields_together_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let files = vec![
        write(dir.path(), "gfs", None, &HOURS, (1.0, 0.0)),
        write(dir.path(), "gep01", Some(member(1, 31)), &HOURS, (2.0, 0.0)),
    ];
    for e in [
        load_gfs(&files, None, None).unwrap_err(),
        load_gfs_members(&files, None, None).unwrap_err(),
    ] {
        let why = input_reason(e);
        assert!(why.contains("mixed with NWP ensemble fields"), "{why}");
        assert!(why.contains("gfs") && why.contains("gep01"), "{why}");
    }
}

#[test]
fn a_member_missing_forecast_hours_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let files = vec![
        write(dir.path(), "gec00", Some(member(0, 3)), &HOURS, (1.0, 0.0)),
        write(dir.path(), "gep01", Some(member(1, 3)), &HOURS, (2.0, 0.0)),
        write(
            dir.path(),
            "gep02",
            Some(member(2, 3)),
            &HOURS[..2],
            (3.0, 0.0),
        ),
    ];
    let why = input_reason(load_gfs_members(&files, None, None).unwrap_err());
    assert!(why.contains("gep02"), "{why}");
    assert!(why.contains("member 2"), "{why}");
    assert!(why.contains("valid times differ"), "{why}");
}

#[test]
fn one_perturbation_number_with_two_ensemble_types_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let odd = EnsembleMember {
        kind: 2,
        perturbation: 1,
        size: 31,
    };
    let files = vec![
        write(dir.path(), "gep01", Some(member(1, 31)), &HOURS, (2.0, 0.0)),
        write(dir.path(), "other", Some(odd), &HOURS, (2.0, 0.0)),
    ];
    let why = input_reason(load_gfs_members(&files, None, None).unwrap_err());
    assert!(why.contains("negatively perturbed"), "{why}");
    assert!(why.contains("positively perturbed"), "{why}");
}
