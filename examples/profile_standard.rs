//! Profiling harness: 2 000 standard-profile members at a 60 s step on one thread, built-in
//! weather (for `perf record` / `valgrind --tool=callgrind`).
use habrisk::ensemble::{self, EnsembleSpec, LaunchSite, NoZones, StandardModels};
use habrisk::plan::Uncertainty;
use habrisk::weather::builtin::BuiltinWeather;

fn main() {
    let weather = BuiltinWeather::new("midlatitude", 150.0).expect("built-in profile");
    let models = StandardModels {
        ascent_rate_mps: 5.0,
        burst_altitude_m: 30_000.0,
        descent_rate_mps: 5.0,
    };
    let uncertainty = Uncertainty::default();
    let spec = EnsembleSpec {
        weather: &weather,
        models: &models,
        zones: &NoZones,
        uncertainty: &uncertainty,
        seed: 1,
        launch: LaunchSite {
            time_unix_s: 1.777e9,
            lat_deg: 39.657,
            lon_deg: -77.934,
            alt_m: None,
        },
        time_step_s: 60.0,
        max_duration_s: 6.0 * 3600.0,
        keep_paths_below: 0,
        keep_every_s: 60.0,
    };
    let ids: Vec<u64> = (0..2000).collect();
    let out = ensemble::run(&spec, &ids, Some(1), &|_| {}).expect("run");
    println!(
        "{} members, last lands at {:.4} {:.4}",
        out.len(),
        out[1999].end.lat_deg,
        out[1999].end.lon_deg
    );
}
