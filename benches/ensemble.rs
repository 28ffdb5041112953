//! Ensemble throughput: members per second of the standard profile at a 60 s step on one thread
//! (target ≥ 20 000/s per core: ten times Tawhiri's ≈ 0.5 ms per in-process prediction), on the
//! built-in weather with the wind error field on and no zones.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use habrisk::ensemble::{self, EnsembleSpec, LaunchSite, NoZones, StandardModels};
use habrisk::plan::Uncertainty;
use habrisk::weather::builtin::BuiltinWeather;

fn standard_profile(c: &mut Criterion) {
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
    let mut group = c.benchmark_group("standard_profile_dt60");
    let n = 1000u64;
    let ids: Vec<u64> = (0..n).collect();
    group.throughput(Throughput::Elements(n));
    group.bench_function("members_one_thread", |b| {
        b.iter(|| black_box(ensemble::run(&spec, &ids, Some(1), &|_| {}).expect("run")))
    });
    group.finish();
}

criterion_group!(benches, standard_profile);
criterion_main!(benches);
