//! The built-in balloon table against the CUSF burst calculator data it was re-typed from
//! (`shared/data/balloons/balloons.csv`), and the default step's convergence on a real GFS file.
//! Run with HABRISK_SHARED_DATA=/work/shared/data.

mod common;

use habrisk::physics::balloons::{lookup, table};

#[test]
fn the_balloon_table_matches_the_cusf_data_row_for_row() {
    let Some(dir) = common::shared_data("the_balloon_table_matches_the_cusf_data_row_for_row")
    else {
        return;
    };
    let path = common::data_file(&dir, "balloons/balloons.csv");
    let mut reader = csv::Reader::from_path(&path).expect("readable csv");
    let mut rows = 0;
    for record in reader.records() {
        let r = record.expect("csv row");
        let (maker, code) = (&r[0], &r[1]);
        let mass_g: f64 = r[2].parse().expect("mass");
        let diameter: f64 = r[3].parse().expect("diameter");
        let cd: f64 = r[4].parse().expect("cd");
        let b = lookup(code).unwrap_or_else(|| panic!("{code} missing from the table"));
        assert_eq!(b.manufacturer.name(), maker, "{code}");
        assert!((b.mass_kg * 1000.0 - mass_g).abs() < 1e-9, "{code} mass");
        assert_eq!(b.burst_diameter_m, diameter, "{code} diameter");
        assert_eq!(b.drag_coefficient, cd, "{code} cd");
        rows += 1;
    }
    assert_eq!(rows, table().len(), "the table has rows the data does not");
}

/// The convergence criterion of the default step (tests/convergence.rs, docs/convergence.md) on
/// real weather: the starter plan on the GFS 0.5° DC file (run 2026-05-01 18Z), flown nominally
/// by day and by night; halving `DEFAULT_TIME_STEP_S` moves the landing less than 50 m (the
/// study found 1.2 m and 6.1 m).
#[test]
fn halving_the_default_step_on_gfs_moves_the_landing_less_than_50_m() {
    use habrisk::assess::{load_weather, nominal_flight};
    use habrisk::plan::{DEFAULT_TIME_STEP_S, FlightPlan};
    let Some(dir) =
        common::shared_data("halving_the_default_step_on_gfs_moves_the_landing_less_than_50_m")
    else {
        return;
    };
    let grib = common::data_file(&dir, "grib2/gfs_0p50_2026050118_dc_region.grib2");
    let path = std::path::Path::new("templates/flight.toml");
    let text = std::fs::read_to_string(path)
        .expect("starter plan")
        .replace(
            "builtin = \"midlatitude\"",
            &format!("grib = [{:?}]", grib.display().to_string()),
        );
    let base = FlightPlan::parse(&text, path).expect("plan on GFS");
    for launch in ["2026-05-02T14:00:00Z", "2026-05-02T04:00:00Z"] {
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
        let (a, b) = (land(DEFAULT_TIME_STEP_S), land(DEFAULT_TIME_STEP_S / 2.0));
        let (p1, p2) = (a.0.to_radians(), b.0.to_radians());
        let h = ((p2 - p1) / 2.0).sin().powi(2)
            + p1.cos() * p2.cos() * ((b.1 - a.1).to_radians() / 2.0).sin().powi(2);
        let shift = 2.0 * habrisk::atmosphere::R_EARTH * h.sqrt().asin();
        eprintln!("GFS {launch}: landing moves {shift:.3} m when {DEFAULT_TIME_STEP_S} s halves");
        assert!(shift < 50.0, "{launch}: {shift} m");
    }
}
