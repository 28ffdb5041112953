//! `habrisk calibrate` on logs the tests write (issue 12): five flights are flown by habrisk with
//! a known constant drag coefficient, a known burst factor each and a table parachute, written
//! as generic CSV (one with its own column names) and GPX logs, listed with their fill in a
//! habrisk flight list, and calibrated on: the fit must give back the drag, the burst factors'
//! distribution and the descent law they were flown with. Bad lists and logs exit 2 naming the
//! file and the row.

use std::path::Path;

use habrisk::assess::{load_weather, nominal_flight};
use habrisk::flight::integrator::TrackPoint;
use habrisk::physics::balloons;
use habrisk::physics::calibration::Calibration;
use habrisk::physics::calibration::fit::fit_weibull;
use habrisk::plan::FlightPlan;
use habrisk::report::tables::rfc3339;

mod common;
use common::habrisk;

/// The drag coefficient every synthetic flight flies (a constant: both fitted levels must find it).
const CD: f64 = 0.30;

/// One synthetic flight: balloon type, hydrogen neck lift (kg), payload (kg), launch time, burst
/// factor on the type's nominal diameter, and how its log is written.
struct Synthetic {
    balloon: &'static str,
    neck_lift_kg: f64,
    payload_kg: f64,
    time: &'static str,
    burst_factor: f64,
    log: Log,
}

#[derive(Clone, Copy)]
enum Log {
    /// Generic CSV with the default column names.
    Csv,
    /// Generic CSV with the operator's own column names (the list's `columns` cell names them).
    CsvNamed,
    Gpx,
}

const FLIGHTS: [Synthetic; 5] = [
    Synthetic {
        balloon: "k1500",
        neck_lift_kg: 3.6,
        payload_kg: 2.4,
        time: "2026-05-02T14:00:00Z",
        burst_factor: 0.93,
        log: Log::Csv,
    },
    Synthetic {
        balloon: "k2000",
        neck_lift_kg: 4.6,
        payload_kg: 3.0,
        time: "2026-06-13T15:30:00Z",
        burst_factor: 0.97,
        log: Log::CsvNamed,
    },
    Synthetic {
        balloon: "k1000",
        neck_lift_kg: 2.6,
        payload_kg: 1.6,
        time: "2026-07-04T16:00:00Z",
        burst_factor: 1.0,
        log: Log::Gpx,
    },
    Synthetic {
        balloon: "k3000",
        neck_lift_kg: 6.4,
        payload_kg: 4.2,
        time: "2026-08-22T13:30:00Z",
        burst_factor: 1.03,
        log: Log::Csv,
    },
    Synthetic {
        balloon: "k1500",
        neck_lift_kg: 4.0,
        payload_kg: 2.0,
        time: "2026-09-19T17:00:00Z",
        burst_factor: 1.06,
        log: Log::Gpx,
    },
];

/// Fly a synthetic flight on the built-in weather near EOSS's launch site: constant C_d, the
/// exact burst diameter (no draw: burst_shape 0 as the fit flies its cases), the shipped
/// descent law with the Rocketman 12 ft parachute.
fn fly(f: &Synthetic) -> Vec<TrackPoint> {
    let nominal = balloons::lookup(f.balloon).unwrap().burst_diameter_m;
    let text = format!(
        "[launch]\ntime = \"{}\"\nlatitude = 39.6\nlongitude = -104.0\naltitude = 1600.0\n\
         [balloon]\ntype = \"{}\"\ngas = \"hydrogen\"\nneck_lift = {}\ndrag = {CD}\n\
         burst_diameter = {}\n[payload]\nmass = {}\n[parachute]\ntype = \"rocketman-12ft\"\n\
         [weather]\nbuiltin = \"midlatitude\"\n[ensemble]\nmembers = 1\n",
        f.time,
        f.balloon,
        f.neck_lift_kg,
        f.burst_factor * nominal,
        f.payload_kg
    );
    let mut plan = FlightPlan::parse(&text, "synthetic.toml".as_ref()).unwrap();
    plan.uncertainty.burst_shape = 0.0;
    let weather = load_weather(&plan, &[]).unwrap();
    nominal_flight(&plan, weather.as_ref()).unwrap().1
}

fn csv_log(track: &[TrackPoint], header: &str) -> String {
    let mut s = format!("{header}\n");
    for p in track {
        let q = &p.point;
        s.push_str(&format!(
            "{},{:.6},{:.6},{:.2},{:.1}\n",
            rfc3339(q.time_unix_s),
            q.lat_deg,
            q.lon_deg,
            q.alt_m,
            q.pressure_pa
        ));
    }
    s
}

fn gpx_log(track: &[TrackPoint]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"habrisk test\" \
         xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><trkseg>\n",
    );
    for p in track {
        let q = &p.point;
        s.push_str(&format!(
            "<trkpt lat=\"{:.6}\" lon=\"{:.6}\"><ele>{:.2}</ele><time>{}</time></trkpt>\n",
            q.lat_deg,
            q.lon_deg,
            q.alt_m,
            rfc3339(q.time_unix_s)
        ));
    }
    s.push_str("</trkseg></trk>\n</gpx>\n");
    s
}

const LIST_HEADER: &str =
    "log,format,columns,balloon,gas,neck_lift_kg,payload_kg,parachute,burst_diameter_m";

/// Write the five logs and their flight list into `dir`; returns the list's text.
fn write_flights(dir: &Path) -> String {
    let mut list = format!("{LIST_HEADER}\n");
    for (i, f) in FLIGHTS.iter().enumerate() {
        let track = fly(f);
        let (name, text, columns) = match f.log {
            Log::Csv => (
                format!("f{i}.csv"),
                csv_log(&track, "time,lat,lon,alt,pressure_pa"),
                "",
            ),
            Log::CsvNamed => (
                format!("f{i}.csv"),
                csv_log(&track, "UTC,Latitude,Longitude,GPS Alt,Baro"),
                "\"time=UTC,lat=Latitude,lon=Longitude,alt=GPS Alt,pressure_pa=Baro\"",
            ),
            Log::Gpx => (format!("f{i}.gpx"), gpx_log(&track), ""),
        };
        std::fs::write(dir.join(&name), text).unwrap();
        let format = if matches!(f.log, Log::Gpx) { "gpx" } else { "" };
        list.push_str(&format!(
            "{name},{format},{columns},{},hydrogen,{},{},rocketman-12ft,\n",
            f.balloon, f.neck_lift_kg, f.payload_kg
        ));
    }
    list
}

#[test]
fn calibrate_recovers_the_drag_burst_and_descent_of_flights_habrisk_flew() {
    let dir = tempfile::tempdir().unwrap();
    let list = write_flights(dir.path());
    std::fs::write(dir.path().join("flights.csv"), &list).unwrap();
    let out = habrisk(
        &[
            "calibrate",
            "--flight-list",
            "flights.csv",
            "--out",
            "cal.toml",
            "--folds",
            "0",
        ],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cal = Calibration::load(&dir.path().join("cal.toml")).unwrap();
    eprintln!("recovered: {cal:?}");
    // Drag: both levels of the two-level law find the constant C_d (found: +1.3 % and −1.7 %).
    // Tolerance 3 %: the fit flies
    // each flight on the sounding its log implies (winds from the GPS drift in 250 m layers,
    // temperature from the logged pressure, the US standard atmosphere for the GPX logs that
    // have none) rather than on the built-in weather the flight was flown on.
    for (level, cd) in [("low", cal.drag.cd_low), ("high", cal.drag.cd_high)] {
        assert!(
            (cd / CD - 1.0).abs() < 0.03,
            "cd_{level} {cd} vs the flown {CD}"
        );
    }
    // Burst: the Weibull fitted to the known factors by the same maximum likelihood; the factors
    // the fit measures (canopy diameter at the logged burst altitude over the nominal) differ
    // from the flown ones only by the sounding's temperature error there.
    let known: Vec<f64> = FLIGHTS.iter().map(|f| f.burst_factor).collect();
    let (scale, shape) = fit_weibull(&known).unwrap();
    assert!(
        (cal.burst_weibull_scale / scale - 1.0).abs() < 0.02,
        "scale {} vs {scale}",
        cal.burst_weibull_scale
    );
    assert!(
        (cal.burst_weibull_shape / shape - 1.0).abs() < 0.25,
        "shape {} vs {shape}",
        cal.burst_weibull_shape
    );
    // Descent: the shipped law the flights descended on (density exponent and parachute factor).
    let shipped = Calibration::EOSS;
    assert!(
        (cal.descent_density_exponent - shipped.descent_density_exponent).abs() < 0.01,
        "k {} vs {}",
        cal.descent_density_exponent,
        shipped.descent_density_exponent
    );
    assert!(
        (cal.parachute_drag_factor / shipped.parachute_drag_factor - 1.0).abs() < 0.02,
        "f {} vs {}",
        cal.parachute_drag_factor,
        shipped.parachute_drag_factor
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("on 5 flights"), "{stdout}");
    assert!(stdout.contains("written: cal.toml"), "{stdout}");
}

/// Run calibrate on `list` (written as flights.csv in `dir`) and return its exit code and
/// stderr; nothing may be written.
fn refused(dir: &Path, list: &str) -> (Option<i32>, String) {
    std::fs::write(dir.join("flights.csv"), list).unwrap();
    let out = habrisk(
        &[
            "calibrate",
            "--flight-list",
            "flights.csv",
            "--out",
            "bad.toml",
            "--folds",
            "0",
        ],
        dir,
    );
    assert!(!dir.join("bad.toml").exists());
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_lists_and_logs_exit_2_naming_the_file_and_row() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A good log with its fill for the row before the bad one.
    std::fs::write(
        d.join("ok.csv"),
        csv_log(&fly(&FLIGHTS[0]), "time,lat,lon,alt,pressure_pa"),
    )
    .unwrap();
    let row = "ok.csv,,,k1500,hydrogen,3.6,2.4,rocketman-12ft,";
    // A row without its payload mass.
    let (code, err) = refused(
        d,
        &format!("{LIST_HEADER}\n{row}\nok.csv,,,k1500,hydrogen,3.6,,rocketman-12ft,\n"),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flights.csv: row 2: no payload_kg, and the log does not give it"),
        "{err}"
    );
    // A row without its log.
    let (code, err) = refused(
        d,
        &format!("{LIST_HEADER}\n,,,k1500,hydrogen,3.6,2.4,rocketman-12ft,\n"),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("flights.csv: row 1: no `log`"), "{err}");
    // A log that is not there: the row and the file are named.
    let (code, err) = refused(
        d,
        &format!("{LIST_HEADER}\nnope.csv,,,k1500,hydrogen,3.6,2.4,rocketman-12ft,\n"),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flights.csv: row 1:") && err.contains("nope.csv"),
        "{err}"
    );
    // An unreadable log: its own line is named behind the row.
    std::fs::write(
        d.join("broken.csv"),
        "time,lat,lon,alt\n0,40,-104,1500\n60,40,-104,x\n",
    )
    .unwrap();
    let (code, err) = refused(
        d,
        &format!("{LIST_HEADER}\n{row}\nbroken.csv,,,k1500,hydrogen,3.6,2.4,rocketman-12ft,\n"),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flights.csv: row 2: ") && err.contains("broken.csv: line 3"),
        "{err}"
    );
    // A misspelt fill column, an unknown balloon, a bad number.
    let (code, err) = refused(d, &format!("{},payload_g\n{row},\n", LIST_HEADER));
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flights.csv: line 1: unknown column `payload_g`"),
        "{err}"
    );
    let (code, err) = refused(
        d,
        &format!("{LIST_HEADER}\n{}\n", row.replace("k1500", "k1501")),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flights.csv: row 1: unknown balloon `k1501`"),
        "{err}"
    );
    let (code, err) = refused(
        d,
        &format!("{LIST_HEADER}\n{}\n", row.replace("3.6", "-3.6")),
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flights.csv: row 1: neck_lift_kg `-3.6` is not a positive number"),
        "{err}"
    );
    // Logs on the command line with named columns that the file does not have.
    let out = habrisk(
        &[
            "calibrate",
            "ok.csv",
            "--columns",
            "alt=Altitude",
            "--out",
            "bad.toml",
        ],
        d,
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("ok.csv: line 1: no `Altitude` column"),
        "{err}"
    );
    assert!(!d.join("bad.toml").exists());
}
