//! Cost of one evaluation of the physical ascent's rates (eq 19 with C_d(Re) solved, and with the
//! thermal model on: solar position, radiation, convection, eqs 4 and 6), the unit of work the
//! RK4 integrator repeats four times a step; and the cost of one whole full-physics member of the
//! ensemble (the starter plan `templates/flight.toml`, thermal model on, at the default step, on
//! the built-in weather, with the wind error field and the shipped DC zones checked), the unit
//! behind the target of 10 000 members in ≤ 10 s on 2 cores (≲ 2 ms per member per core).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use habrisk::atmosphere::standard_at;
use habrisk::flight::{Conditions, FlightState, VerticalModel};
use habrisk::physics::ascent::PhysicalAscent;
use habrisk::physics::drag::DragModel;
use habrisk::physics::gas::HELIUM;
use habrisk::physics::thermal::LATEX_FILM;
use habrisk::weather::{AirState, SurfaceState};

fn conditions(z: f64) -> Conditions {
    let s = standard_at(z);
    Conditions {
        // 2024-06-21 17:09 UTC: the Sun up at 39° N 76.9° W.
        time_unix_s: 1_718_989_740.0,
        air: AirState {
            wind_east_mps: 5.0,
            wind_north_mps: 1.0,
            temperature_k: s.temperature_k,
            pressure_pa: s.pressure_pa,
            density_kg_m3: s.density_kg_m3,
        },
        surface: SurfaceState {
            terrain_m: 0.0,
            albedo: None,
            ground_temperature_k: None,
        },
    }
}

fn state(z: f64, t: f64) -> FlightState {
    FlightState {
        t_s: 100.0,
        lat_deg: 39.0,
        lon_deg: -76.9,
        alt_m: z,
        gas_temperature_k: t + 10.0,
        film_temperature_k: t + 15.0,
    }
}

fn bench_rates(c: &mut Criterion) {
    // k1500 with 2 kg neck lift (0.5612 kg helium) and 1 kg payload.
    let make =
        |drag, film| PhysicalAscent::new(&HELIUM, 0.561_222, 1.5, 1.0, drag, 1.0, 9.44, film);
    let points: Vec<(FlightState, Conditions)> = [0.0, 8_000.0, 16_000.0, 24_000.0, 32_000.0]
        .iter()
        .map(|&z| {
            let at = conditions(z);
            (state(z, at.air.temperature_k), at)
        })
        .collect();
    for (name, model) in [
        ("rates thermal off conner", make(DragModel::Conner, None)),
        (
            "rates thermal on conner",
            make(DragModel::Conner, Some(LATEX_FILM)),
        ),
        (
            "rates thermal on morrison",
            make(DragModel::Morrison, Some(LATEX_FILM)),
        ),
        (
            "rates thermal off constant cd",
            make(DragModel::Constant(0.25), None),
        ),
    ] {
        c.bench_function(name, |b| {
            let mut i = 0;
            b.iter(|| {
                let (s, at) = &points[i % points.len()];
                i += 1;
                black_box(model.rates(black_box(s), black_box(at)))
            })
        });
    }
}

fn bench_parts(c: &mut Criterion) {
    let mut t = 1_718_989_740.0;
    c.bench_function("sun position", |b| {
        b.iter(|| {
            t += 7.0;
            black_box(habrisk::physics::sun::sun_position(
                black_box(t),
                39.0,
                -76.9,
            ))
        })
    });
}

fn bench_member(c: &mut Criterion) {
    use habrisk::ensemble::{EnsembleSpec, run_member};
    use habrisk::geofence::{ZoneIndex, ZoneSet};
    use std::path::{Path, PathBuf};
    let plan = habrisk::plan::FlightPlan::load(Path::new("templates/flight.toml")).expect("plan");
    assert!(
        plan.thermal_enabled,
        "the starter plan has the thermal model on"
    );
    let weather = habrisk::assess::load_weather(&plan, &[]).expect("weather");
    let (models, _) = habrisk::assess::profile_models(&plan, weather.as_ref()).expect("models");
    let zones = ZoneSet::load(&[PathBuf::from("zones")]).expect("zones");
    let index = ZoneIndex::new(&zones);
    let spec = EnsembleSpec {
        weather: weather.as_ref(),
        models: models.as_ref(),
        zones: &index,
        uncertainty: &plan.uncertainty,
        seed: plan.seed,
        launch: habrisk::assess::launch_site(&plan),
        time_step_s: habrisk::plan::DEFAULT_TIME_STEP_S,
        max_duration_s: plan.flight.max_duration_s,
        keep_paths_below: 0,
        keep_every_s: 60.0,
    };
    let name = format!(
        "member full physics thermal on dt {} s dc zones",
        habrisk::plan::DEFAULT_TIME_STEP_S
    );
    let mut i = 0u64;
    c.bench_function(&name, |b| {
        b.iter(|| {
            i += 1;
            black_box(run_member(black_box(&spec), i))
        })
    });
}

criterion_group!(benches, bench_rates, bench_parts, bench_member);
criterion_main!(benches);
