//! Zone-set builders and the path runner shared by `tests/geofence.rs` and
//! `tests/mutants_geofence.rs` (included with `#[path]`, so not a test binary of its own).

#![allow(dead_code)]

use habrisk::atmosphere::standard_at;
use habrisk::flight::PathPoint;
use habrisk::geofence::{ZoneEvents, ZoneIndex, ZoneSet};

pub fn pt(t: f64, lon: f64, lat: f64, alt: f64) -> PathPoint {
    PathPoint {
        time_unix_s: t,
        lat_deg: lat,
        lon_deg: lon,
        alt_m: alt,
        pressure_pa: standard_at(alt).pressure_pa,
        terrain_m: 0.0,
    }
}

pub fn zones(features: &str) -> ZoneSet {
    let text = format!(r#"{{"type":"FeatureCollection","features":[{features}]}}"#);
    match ZoneSet::from_geojson_str(&text, "test.geojson") {
        Ok(z) => z,
        Err(e) => panic!("zones did not load: {e}"),
    }
}

pub fn load_err(features: &str) -> String {
    let text = format!(r#"{{"type":"FeatureCollection","features":[{features}]}}"#);
    match ZoneSet::from_geojson_str(&text, "bad.geojson") {
        Ok(_) => panic!("invalid zones were accepted: {features}"),
        Err(e) => e.to_string(),
    }
}

/// A square zone [lon0, lon0+size] × [lat0, lat0+size] with the given limits.
pub fn square(id: &str, lon0: f64, lat0: f64, size: f64, lower: &str, upper: &str) -> String {
    let (l1, t1) = (lon0 + size, lat0 + size);
    format!(
        r#"{{"type":"Feature","properties":{{"id":"{id}","kind":"restricted_airspace","lower":{lower},"upper":{upper}}},
        "geometry":{{"type":"Polygon","coordinates":[[[{lon0},{lat0}],[{l1},{lat0}],[{l1},{t1}],[{lon0},{t1}],[{lon0},{lat0}]]]}}}}"#
    )
}

pub const SFC: &str = r#"{"ref":"SFC"}"#;
pub const UNL: &str = r#"{"ref":"UNL"}"#;

pub fn run(set: &ZoneSet, path: &[PathPoint]) -> ZoneEvents {
    let index = ZoneIndex::new(set);
    let mut tr = index.tracker();
    for w in path.windows(2) {
        tr.segment(&w[0], &w[1]);
    }
    if let Some(last) = path.last() {
        tr.landing(last);
    }
    tr.finish()
}
