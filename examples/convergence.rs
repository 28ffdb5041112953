//! Convergence study of the RK4 time step (issue 4 item 4; docs/convergence.md).
//!
//! Flies the starter plan `templates/flight.toml` (physical profile, thermal model on, built-in
//! weather) nominally — no uncertainty — at a daytime (14:00Z) and a night (04:00Z) launch for
//! dt = 120, 60, 40, 20, 10, 5, 2.5, 1.25 s, and prints landing, burst altitude, flight time, the landing
//! shift against the next-smaller step and the distance from the smallest step's landing (great-circle distance, Haversine, m).
//!
//! Run: `cargo run --release --example convergence [-- [--plan FILE] DT...]` (another plan,
//! other steps, largest first).

use std::path::Path;

use chrono::{DateTime, Utc};
use habrisk::assess::{load_weather, nominal_flight};
use habrisk::plan::FlightPlan;

/// Mean Earth radius, m (the integrator's R).
const R_EARTH_M: f64 = habrisk::atmosphere::R_EARTH;

/// Great-circle distance between two points (Haversine), m.
fn haversine_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let (p1, p2) = (lat1.to_radians(), lat2.to_radians());
    let dp = p2 - p1;
    let dl = (lon2 - lon1).to_radians();
    let a = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
    2.0 * R_EARTH_M * a.sqrt().min(1.0).asin()
}

struct Row {
    dt: f64,
    lat: f64,
    lon: f64,
    burst_m: f64,
    flight_s: f64,
    seconds: f64,
}

fn fly(plan: &FlightPlan, dt: f64) -> habrisk::Result<Row> {
    let weather = load_weather(plan, &[])?;
    let mut plan = plan.clone();
    plan.flight.time_step_s = dt;
    let start = std::time::Instant::now();
    let (r, _) = nominal_flight(&plan, weather.as_ref())?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(Row {
        dt,
        lat: r.end.point.lat_deg,
        lon: r.end.point.lon_deg,
        burst_m: r.burst.map_or(f64::NAN, |b| b.point.alt_m),
        flight_s: r.end.point.time_unix_s - r.launch.point.time_unix_s,
        seconds,
    })
}

fn main() -> habrisk::Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    // `--plan FILE`: another plan (e.g. one on a GFS file that covers both launches).
    let plan_path = match args.iter().position(|a| a == "--plan") {
        Some(i) if i + 1 < args.len() => {
            let p = args.remove(i + 1);
            args.remove(i);
            p
        }
        _ => "templates/flight.toml".to_string(),
    };
    let base = FlightPlan::load(Path::new(&plan_path))?;
    // Steps from the command line (largest first), else the study's.
    let mut steps: Vec<f64> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if steps.is_empty() {
        steps = vec![120.0, 60.0, 40.0, 20.0, 10.0, 5.0, 2.5, 1.25];
    }
    for (label, time) in [
        ("day", "2026-05-02T14:00:00Z"),
        ("night", "2026-05-02T04:00:00Z"),
    ] {
        let mut plan = base.clone();
        plan.launch.time = time
            .parse::<DateTime<Utc>>()
            .map_err(|e| habrisk::Error::Internal(e.to_string()))?;
        plan.uncertainty.enabled = false;
        let rows: Vec<Row> = steps
            .iter()
            .map(|&dt| fly(&plan, dt))
            .collect::<habrisk::Result<_>>()?;
        println!(
            "\n{label} launch {time}, thermal {}:\n",
            if plan.thermal_enabled { "on" } else { "off" }
        );
        println!(
            "| dt (s) | landing lat (°N) | landing lon (°E) | burst alt (m) | flight time (s) | shift vs next row (m) | from the smallest step (m) | wall (ms) |"
        );
        println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
        // The smallest step's landing is the converged reference of the study.
        let finest = rows.last().map(|r| (r.lat, r.lon));
        for (i, r) in rows.iter().enumerate() {
            let shift = rows.get(i + 1).map_or("—".to_string(), |n| {
                format!("{:.3}", haversine_m(r.lat, r.lon, n.lat, n.lon))
            });
            let from_finest =
                finest.map_or(f64::NAN, |(lat, lon)| haversine_m(r.lat, r.lon, lat, lon));
            println!(
                "| {} | {:.7} | {:.7} | {:.2} | {:.2} | {} | {:.3} | {:.1} |",
                r.dt,
                r.lat,
                r.lon,
                r.burst_m,
                r.flight_s,
                shift,
                from_finest,
                r.seconds * 1e3
            );
        }
    }
    Ok(())
}
