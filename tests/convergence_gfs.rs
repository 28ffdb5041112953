//! The default step's convergence on real GFS: the committed 2026-05-01 18Z 0.5° DC run
//! (`fixtures/gfs/2026050118_dc`, one file per forecast hour).

mod common;

/// Great-circle distance (Haversine) on the integrator's sphere, m.
fn haversine_m(a: (f64, f64), b: (f64, f64)) -> f64 {
    let (p1, p2) = (a.0.to_radians(), b.0.to_radians());
    let h = ((p2 - p1) / 2.0).sin().powi(2)
        + p1.cos() * p2.cos() * ((b.1 - a.1).to_radians() / 2.0).sin().powi(2);
    2.0 * habrisk::atmosphere::R_EARTH * h.sqrt().min(1.0).asin()
}

/// The study's smallest step, s (docs/convergence.md: there the GFS landings agree with the
/// 2.5 s ones to a few centimetres).
const REFERENCE_STEP_S: f64 = 1.25;

/// The study's 20 s-against-1.25 s landing distances on this GFS run with the starter's default
/// (EOSS-calibrated) drag law, m (docs/convergence.md; a refit of the calibration moves them).
const DAY_M: f64 = 1.212;
const NIGHT_M: f64 = 5.857;

/// The default step on real weather (docs/convergence.md, "starter plan, real GFS"): the starter
/// plan on the GFS 0.5° DC files (run 2026-05-01 18Z, `fixtures/gfs`), flown nominally by day
/// and by night, lands within the study's 20 s-against-1.25 s distance of the converged
/// 1.25 s reference (tolerances: the study's figures, DAY_M and NIGHT_M, with 10 % margin), and
/// halving `DEFAULT_TIME_STEP_S` moves the landing less than the 50 m criterion.
#[test]
fn the_default_step_on_gfs_lands_at_the_converged_reference() {
    use habrisk::assess::{load_weather, nominal_flight};
    use habrisk::plan::{DEFAULT_TIME_STEP_S, FlightPlan};
    let grib: Vec<String> = common::dc_gfs_files()
        .iter()
        .map(|f| f.display().to_string())
        .collect();
    let path = std::path::Path::new("templates/flight.toml");
    let text = std::fs::read_to_string(path)
        .expect("starter plan")
        .replace("builtin = \"midlatitude\"", &format!("grib = {grib:?}"));
    let base = FlightPlan::parse(&text, path).expect("plan on GFS");
    for (launch, tolerance_m) in [
        ("2026-05-02T14:00:00Z", 1.1 * DAY_M),
        ("2026-05-02T04:00:00Z", 1.1 * NIGHT_M),
    ] {
        let mut plan = base.clone();
        plan.launch.time = launch.parse().expect("time");
        let weather = load_weather(&plan, &[]).expect("GFS file");
        let land = |dt: f64| {
            let mut p = plan.clone();
            p.flight.time_step_s = dt;
            let (r, _) = nominal_flight(&p, weather.as_ref()).expect("covered");
            assert_eq!(
                r.status,
                habrisk::outcome::FlightStatus::Landed,
                "{launch} {dt}"
            );
            (r.end.point.lat_deg, r.end.point.lon_deg)
        };
        let a = land(DEFAULT_TIME_STEP_S);
        let error = haversine_m(a, land(REFERENCE_STEP_S));
        eprintln!("GFS {launch}: landing {error:.3} m from the {REFERENCE_STEP_S} s reference");
        assert!(
            error < tolerance_m,
            "{launch}: {error} m from the converged reference (tolerance {tolerance_m} m)"
        );
        let shift = haversine_m(a, land(DEFAULT_TIME_STEP_S / 2.0));
        eprintln!("GFS {launch}: landing moves {shift:.3} m when {DEFAULT_TIME_STEP_S} s halves");
        assert!(shift < 50.0, "{launch}: {shift} m");
    }
}
