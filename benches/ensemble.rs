//! Ensemble throughput:
//! - `standard_profile_dt60`: members per second of the standard profile at a 60 s step on one
//!   thread (target ≥ 20 000/s per core: ten times Tawhiri's ≈ 0.5 ms per in-process
//!   prediction), on the built-in weather with the wind error field on and no zones;
//! - `full_physics_dc_zones`: the starter plan (`templates/flight.toml`: the paper's physical
//!   model with the thermal model, at the plan's default time step) on the built-in weather,
//!   every segment checked against the shipped DC zones (`zones/`), 200 members on 2 threads
//!   (target: 10 000 members in ≤ 10 s on 2 cores, i.e. ≤ 0.2 s per 200; the implied time for
//!   10 000 is printed, and criterion reports members per second).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use habrisk::assess::{Prepared, load_weather};
use habrisk::ensemble::{self, EnsembleSpec, LaunchSite, NoZones, StandardModels};
use habrisk::geofence::{ZoneIndex, ZoneSet};
use habrisk::plan::{FlightPlan, Uncertainty};
use habrisk::weather::builtin::BuiltinWeather;
use std::path::Path;
use std::time::Instant;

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

fn full_physics_dc_zones(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let plan = FlightPlan::load(&root.join("templates/flight.toml")).expect("starter plan");
    let weather = load_weather(&plan, &[]).expect("built-in weather");
    let zones = ZoneSet::load(&[root.join("zones")]).expect("DC zones");
    let index = ZoneIndex::new(&zones);
    let prepared = Prepared::new(&plan, weather.as_ref(), &index, plan.seed).expect("models");
    // Members past the map's sample paths: what most of a 10 000-member run is.
    let n = 200u64;
    let ids: Vec<u64> = (1000..1000 + n).collect();
    let t = Instant::now();
    let outcomes = prepared.run(&ids, Some(2), &|_| {}).expect("run");
    let once = t.elapsed().as_secs_f64();
    eprintln!(
        "full physics + DC zones: {n} members in {once:.3} s on 2 threads → 10 000 members ≈ {:.1} s ({} zones, time step {} s)",
        once * 10_000.0 / n as f64,
        zones.zones.len(),
        plan.flight.time_step_s
    );
    black_box(outcomes);
    let mut group = c.benchmark_group("full_physics_dc_zones");
    group.sample_size(10);
    group.throughput(Throughput::Elements(n));
    group.bench_function("members_two_threads", |b| {
        b.iter(|| black_box(prepared.run(&ids, Some(2), &|_| {}).expect("run")))
    });
    group.finish();
}

criterion_group!(benches, standard_profile, full_physics_dc_zones);
criterion_main!(benches);
