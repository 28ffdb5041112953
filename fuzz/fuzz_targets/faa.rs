//! The FAA importer (ADDS GeoJSON or XNOTAM XML) on arbitrary text; what it writes must load
//! (or be refused) cleanly.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(features) = habrisk::geofence::faa::parse(&text, "fuzz.xml") {
        let json = habrisk::geofence::schema::feature_collection(features).to_string();
        let _ = habrisk::geofence::ZoneSet::from_geojson_str(&json, "imported.geojson");
    }
});
