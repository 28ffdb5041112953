//! The real thing (issue 17 item 5): whole members on the **real GFS cube** (the public-domain
//! GFS 0.5° DC-region file, run 2026-05-01 18Z: `fixtures/gfs_0p50_2026050118_dc_region.grib2`
//! once it is committed there, else `$HABRISK_SHARED_DATA/grib2/…`), one thread, launch at the
//! starter plan's site 2026-05-02T14:00Z, wind error field on, every segment checked against
//! a zone set, no output files:
//! - `standard_gfs/dc_zones`: the standard profile (5 m/s to 30 km, 5 m/s sea-level descent, 60 s
//!   step) against the 8 shipped DC zones (`zones/`);
//! - `standard_gfs/corridor_10000`: the same members against 10 000 small zones (0.4–1.2 km
//!   polygons) spread over the flights' corridor itself (39.4–40.8 N, 78.2–75.2 W), so that every
//!   path meets hundreds of candidate boxes and enters many zones (the issue's goal: ≤ 2× the
//!   cost of the DC zones);
//! - `physical_gfs/dc_zones`: the starter plan's full physics (`templates/flight.toml`, k3000,
//!   thermal model on, 20 s step) against the DC zones.
//!
//! Criterion reports members per second; one element is one member.
//! Run: `HABRISK_SHARED_DATA=../shared/data cargo bench --bench gfs`.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use habrisk::assess::Prepared;
use habrisk::geofence::{ZoneIndex, ZoneSet};
use habrisk::plan::FlightPlan;
use habrisk::weather::grib::load_gfs;

#[path = "support/corridor.rs"]
mod corridor;

const GFS_DC: &str = "gfs_0p50_2026050118_dc_region.grib2";

/// The real GFS DC file: `fixtures/` first, else the shared data folder.
fn gfs_file() -> PathBuf {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(GFS_DC);
    if fixture.is_file() {
        return fixture;
    }
    let Some(dir) = std::env::var_os("HABRISK_SHARED_DATA") else {
        panic!(
            "benches/gfs.rs needs the real GFS DC file: commit it as fixtures/{GFS_DC} or set \
             HABRISK_SHARED_DATA to the shared data folder (../shared/data)"
        );
    };
    let p = PathBuf::from(dir).join("grib2").join(GFS_DC);
    assert!(p.is_file(), "{} is missing", p.display());
    p
}

/// A plan file: `body` with the launch of the starter plan and the GFS file as weather.
fn plan(dir: &Path, name: &str, body: &str) -> FlightPlan {
    let path = dir.join(name);
    let text = format!(
        "{body}\n[weather]\ngrib = [{:?}]\n",
        gfs_file().display().to_string()
    );
    std::fs::write(&path, text).expect("write plan");
    FlightPlan::load(&path).expect("bench plan")
}

const STANDARD: &str = r#"
[launch]
time = "2026-05-02T14:00:00Z"
latitude = 39.657178
longitude = -77.934144
altitude = 150.0

[flight]
profile = "standard"
time_step = 60.0
ascent_rate = 5.0
burst_altitude = 30000.0
descent_rate = 5.0

[ensemble]
members = 1000
seed = 1
"#;

/// The corridor-dense zone set (`benches/corridor.rs`).
fn corridor_zones(n: usize) -> ZoneSet {
    let text = corridor::corridor_geojson(n);
    ZoneSet::from_geojson_str(&text, "corridor.geojson").expect("corridor zones")
}

fn members(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().expect("temp dir");
    let standard = plan(dir.path(), "standard.toml", STANDARD);
    let starter = std::fs::read_to_string(root.join("templates/flight.toml")).expect("starter");
    let starter = starter.replace("[weather]\nbuiltin = \"midlatitude\"\n", "");
    let physical = plan(dir.path(), "physical.toml", &starter);
    let weather = load_gfs(&[gfs_file()], None, None).expect("GFS DC file");
    let dc = ZoneSet::load(&[root.join("zones")]).expect("DC zones");
    let corridor = corridor_zones(10_000);
    // Members past the map's sample paths: what most of a large run is.
    let n = 500u64;
    let ids: Vec<u64> = (1000..1000 + n).collect();
    for (group, plan, sets) in [
        (
            "standard_gfs",
            &standard,
            vec![("dc_zones", &dc), ("corridor_10000", &corridor)],
        ),
        ("physical_gfs", &physical, vec![("dc_zones", &dc)]),
    ] {
        let mut g = c.benchmark_group(group);
        g.sample_size(10);
        g.throughput(Throughput::Elements(n));
        for (name, zones) in sets {
            let index = ZoneIndex::new(zones);
            let prepared = Prepared::new(plan, &weather, &index, plan.seed).expect("models");
            let entered: usize = prepared
                .run(&ids, Some(1), &|_| {})
                .expect("run")
                .iter()
                .map(|o| o.entries.len())
                .sum();
            eprintln!(
                "{group}/{name}: {} zones, {:.1} zones entered per member",
                zones.zones.len(),
                entered as f64 / n as f64
            );
            g.bench_function(name, |b| {
                b.iter(|| black_box(prepared.run(&ids, Some(1), &|_| {}).expect("run")))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, members);
criterion_main!(benches);
