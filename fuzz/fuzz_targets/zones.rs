//! The zone GeoJSON loader (schema, limits, rings, validation) on arbitrary text.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = habrisk::geofence::ZoneSet::from_geojson_str(&text, "fuzz.geojson");
});
