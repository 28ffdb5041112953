//! The calibration's command line: `habrisk parachutes`, `[parachute] type`, `[model]
//! calibration` and `habrisk calibrate`'s refusals (its fit on real flights is in
//! tests/validation_real_data.rs).

mod common;

use habrisk::physics::calibration::Calibration;
use habrisk::plan::{DescentSpec, DragChoice, FlightPlan};

const PLAN: &str = "[launch]\ntime = \"2026-05-02T14:00:00Z\"\nlatitude = 39.6\nlongitude = -104.0\n\
    altitude = 1600.0\n[balloon]\ntype = \"k1500\"\ngas = \"hydrogen\"\nneck_lift = 3.4\n\
    [payload]\nmass = 2.6\n[parachute]\ntype = \"rocketman-12ft\"\n";

#[test]
fn the_parachute_table_lists_rocketman_12ft() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::habrisk(&["parachutes"], dir.path());
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("rocketman-12ft"), "{text}");
    let out = common::habrisk(&["parachutes", "--json"], dir.path());
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 9);
}

#[test]
fn a_plan_names_its_parachute_and_gets_the_calibrated_defaults() {
    let plan = FlightPlan::parse(PLAN, "p.toml".as_ref()).unwrap();
    let shipped = Calibration::shipped();
    // BC = f · C_d A / m = 1.278 × (1.0 × π × 2.33² / 4) / 2.6.
    let expect = shipped.parachute_drag_factor * 4.263_8 / 2.6;
    match plan.descent {
        Some(DescentSpec::BallisticCoefficient { m2_per_kg }) => {
            assert!((m2_per_kg - expect).abs() < 1e-3, "{m2_per_kg} vs {expect}")
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(plan.balloon.unwrap().drag, DragChoice::Calibrated);
    assert_eq!(plan.uncertainty.burst_shape, shipped.burst_weibull_shape);
    let e = FlightPlan::parse(
        &PLAN.replace("rocketman-12ft", "rocketman-13ft"),
        "p.toml".as_ref(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("p.toml: parachute.type: unknown parachute"),
        "{e}"
    );
    let e = FlightPlan::parse(
        &PLAN.replace(
            "type = \"rocketman-12ft\"",
            "type = \"rocketman-12ft\"\ndescent_rate = 5.0",
        ),
        "p.toml".as_ref(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("not several"), "{e}");
}

#[test]
fn a_plan_reads_its_calibration_file() {
    let dir = tempfile::tempdir().unwrap();
    let cal = Calibration {
        burst_weibull_shape: 12.0,
        descent_density_exponent: 0.6,
        source: "test".to_string(),
        ..Calibration::EOSS
    };
    std::fs::write(dir.path().join("cal.toml"), cal.to_toml("a test fit")).unwrap();
    let text = format!("{PLAN}[model]\ncalibration = \"cal.toml\"\n");
    let plan = FlightPlan::parse(&text, &dir.path().join("p.toml")).unwrap();
    assert_eq!(plan.calibration, cal);
    assert_eq!(plan.uncertainty.burst_shape, 12.0);
    // A missing or broken file is bad input naming the key.
    let text = format!("{PLAN}[model]\ncalibration = \"nope.toml\"\n");
    let e = FlightPlan::parse(&text, &dir.path().join("p.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("model.calibration"), "{e}");
    let text = format!("{PLAN}[model]\ncalibrate = \"cal.toml\"\n");
    assert!(FlightPlan::parse(&text, &dir.path().join("p.toml")).is_err());
}

#[test]
fn calibrate_refuses_what_it_cannot_fit() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("log.csv"),
        "time,lat,lon,alt\n0,40,-104,1500\n",
    )
    .unwrap();
    let out = common::habrisk(&["calibrate", "log.csv", "--out", "c.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    // A generic CSV log is read (calibrate reads every log format); one row is not a flight.
    assert!(err.contains("log.csv: line 2: only one data row"), "{err}");
    let out = common::habrisk(&["calibrate", "--out", "c.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(!dir.path().join("c.toml").exists());
}
