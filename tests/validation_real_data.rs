//! The default model against the 79 real EOSS flights (issue 12): recompute the 5-fold held-back
//! figures of docs/validation.md from the shared data and check them. Nothing here is a stored
//! result: the fit and the flights are redone on every run.

mod common;

use std::path::PathBuf;

use habrisk::flight::log::eoss;
use habrisk::physics::calibration::evaluate::{Summary, cross_validate, evaluate_all};
use habrisk::physics::calibration::fit::{FlightCase, Model};

fn eoss_dir() -> PathBuf {
    let dir = std::env::var_os(common::SHARED_DATA_VAR)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            panic!(
                "{} is not set: this test needs ../shared",
                common::SHARED_DATA_VAR
            )
        });
    let eoss = dir.join("flights/eoss");
    assert!(
        eoss.is_dir(),
        "the EOSS flights are missing: {}",
        eoss.display()
    );
    eoss
}

fn cases() -> Vec<FlightCase> {
    let dir = eoss_dir();
    let cases: Vec<FlightCase> = (291..=369)
        .map(|n| {
            let path = common::data_file(&dir, &format!("eoss-{n}.csv"));
            eoss::read(&path)
                .and_then(FlightCase::from_log)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    assert_eq!(cases.len(), 79);
    cases
}

#[test]
#[ignore = "needs ../shared"]
fn every_eoss_flight_reads_with_its_fill_and_a_burst() {
    let cases = cases();
    let natural = cases.iter().filter(|c| c.burst_naturally()).count();
    // EOSS-300 ended at 3.4 km; every other flight burst above 10 km.
    assert_eq!(natural, 78);
    for c in &cases {
        assert!(c.log.samples.len() > 50, "{}", c.log.name);
        assert!(
            c.log.fill.neck_lift_kg.is_some_and(|l| l > 4.0),
            "{}",
            c.log.name
        );
    }
}

#[test]
#[ignore = "needs ../shared"]
fn the_calibrated_model_beats_the_old_one_on_held_back_flights() {
    let cases = cases();
    let (held, cals) = cross_validate(&cases, 5).unwrap();
    let after = Summary::of(&held);
    let before = Summary::of(&evaluate_all(&cases, &Model::before_issue_12()).unwrap());
    eprintln!("before: {before:?}\nafter: {after:?}");
    for c in &cals {
        eprintln!("{}", c.describe());
    }
    assert_eq!(after.flights, 78);
    // Issue 12's goals that the fit meets (docs/validation.md):
    assert!(after.ascent_mean_bias.abs() <= 0.03, "{after:?}");
    assert!(after.descent_median_abs_error <= 0.06, "{after:?}");
    // Descent bias: the mean as the goal words it is +4.8 %, all but +0.3 points of it two
    // flights whose canopies evidently failed (real descent under half the modelled time:
    // EOSS-316, 342; docs/validation.md "Descent"). Asserted: the median signed error and the
    // mean over the flights that came down under a canopy, each within ±3 %.
    let rel: Vec<(f64, &str)> = held
        .iter()
        .filter_map(|r| {
            let (o, p) = (r.observed_descent_s?, r.predicted_descent_s?);
            Some(((p - o) / o, r.name.as_str()))
        })
        .collect();
    let failed: Vec<&str> = rel.iter().filter(|r| r.0 > 1.0).map(|r| r.1).collect();
    assert_eq!(failed, ["EOSS-316", "EOSS-342"], "{rel:?}");
    let canopy: Vec<f64> = rel.iter().filter(|r| r.0 <= 1.0).map(|r| r.0).collect();
    let mean = canopy.iter().sum::<f64>() / canopy.len() as f64;
    let mut sorted: Vec<f64> = rel.iter().map(|r| r.0).collect();
    sorted.sort_by(f64::total_cmp);
    let median = 0.5 * (sorted[(sorted.len() - 1) / 2] + sorted[sorted.len() / 2]);
    assert!(mean.abs() <= 0.03, "mean bias under a canopy {mean}");
    assert!(median.abs() <= 0.03, "median bias {median}");
    assert!(
        (0.80..=0.97).contains(&after.burst_range_coverage),
        "{after:?}"
    );
    assert_eq!(after.floats, 0, "no float where the flight burst");
    assert!(after.burst_median_abs_error_m <= 1_000.0, "{after:?}");
    // The goals it does not meet (ascent 6 %, landing 5 km; docs/validation.md: the data's own
    // ascent floor is ≈ 6.5 % and the landing error is the ascent's) are not asserted; guard
    // bounds a little above the measured 7.4 % and 12.6 km keep them from sliding back to the
    // previous fit's 8.3 %.
    assert!(after.ascent_median_abs_error <= 0.080, "{after:?}");
    assert!(after.ascent_median_abs_error < 0.5 * before.ascent_median_abs_error);
    assert!(after.landing_median_error_m <= 13_500.0, "{after:?}");
    assert!(
        before.ascent_mean_bias > 0.3,
        "the old model ascends too fast: {before:?}"
    );
}

/// The landing decomposition of docs/validation.md: with the real ascent, burst and descent
/// timing the flight's own sounding brings every flight back near its real landing (median
/// measured 0.4 km, largest 8 km on EOSS-361's telemetry gap), so the landing error is the
/// model's, not the sounding's; and of the model's parts the ascent rates cost the most.
#[test]
#[ignore = "needs ../shared"]
fn the_landing_error_is_the_models_not_the_soundings() {
    use habrisk::physics::calibration::Calibration;
    use habrisk::physics::calibration::decompose::{ORACLES, recomposed_landing_error_m};
    let cases = cases();
    let model = Model::calibrated(Calibration::EOSS);
    let mut parts: Vec<Vec<f64>> = vec![Vec::new(); ORACLES.len()];
    for c in cases.iter().filter(|c| c.burst_naturally()) {
        let d = c.nominal_burst_diameter_m * model.nominal_burst_factor;
        let (_, pts) = c.fly(&model, d, 8.0 * 3600.0).unwrap();
        for (k, (_, o)) in ORACLES.iter().enumerate() {
            parts[k].push(recomposed_landing_error_m(c, &pts, *o).expect("recomposed"));
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let m: Vec<f64> = parts.iter_mut().map(median).collect();
    eprintln!("medians m: {m:?}");
    assert!(m[0] < 1_000.0, "all real: {} m", m[0]);
    assert!(
        m[1] > m[2] && m[1] > m[3],
        "ascent is the largest part: {m:?}"
    );
}

#[test]
#[ignore = "needs ../shared"]
fn calibrate_fits_the_flight_list_and_a_plan_flies_the_file() {
    let dir = eoss_dir();
    let work = tempfile::tempdir().unwrap();
    let list = common::data_file(&dir, "flightlist.csv");
    let out = common::habrisk(
        &[
            "calibrate",
            "--flight-list",
            &list.display().to_string(),
            "--folds",
            "0",
            "--out",
            "mine.toml",
        ],
        work.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = work.path().join("mine.toml");
    let cal = habrisk::physics::calibration::Calibration::load(&file).unwrap();
    // The same flights give the shipped fit (rounded to 4 digits there).
    let shipped = habrisk::physics::calibration::Calibration::EOSS;
    assert!(
        (cal.drag.cd_low / shipped.drag.cd_low - 1.0).abs() < 0.01,
        "{cal:?}"
    );
    assert!(
        (cal.burst_weibull_shape / shipped.burst_weibull_shape - 1.0).abs() < 0.01,
        "{cal:?}"
    );
    assert!((cal.descent_density_exponent - shipped.descent_density_exponent).abs() < 1e-3);
    assert!(
        (cal.parachute_drag_factor / shipped.parachute_drag_factor - 1.0).abs() < 1e-3,
        "{cal:?}"
    );
    // Refused a second time without --force.
    let again = common::habrisk(
        &[
            "calibrate",
            "--flight-list",
            &list.display().to_string(),
            "--out",
            "mine.toml",
        ],
        work.path(),
    );
    assert_eq!(again.status.code(), Some(2));
}
