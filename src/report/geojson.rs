//! `landings.geojson` for QGIS: one Point feature per member end point with its status and time.
//! Numbers have fixed decimals so the same data gives the same bytes.

use std::fmt::Write;

use crate::report::model::{PathSample, ReportData};

/// GeoJSON FeatureCollection with one Point feature per member end point: properties
/// `member`, `status`, `time`.
pub fn landings_geojson(data: &ReportData) -> String {
    // Written by hand rather than through serde so that numbers have fixed decimals.
    let mut s = String::from("{\"type\":\"FeatureCollection\",\"features\":[\n");
    for (i, l) in data.landings.iter().enumerate() {
        let time = serde_json::to_string(&l.time).unwrap_or_else(|_| "\"\"".to_string());
        // JSON has no NaN: a non-finite position (which the pipeline should never hand over)
        // becomes a null geometry, keeping the member's row.
        let geometry = if l.lon.is_finite() && l.lat.is_finite() {
            format!(
                "{{\"type\":\"Point\",\"coordinates\":[{:.6},{:.6}]}}",
                l.lon, l.lat
            )
        } else {
            "null".to_string()
        };
        let _ = write!(
            s,
            "{{\"type\":\"Feature\",\"geometry\":{geometry},\"properties\":{{\"member\":{},\"status\":\"{}\",\"time\":{time}}}}}",
            l.member,
            l.status.as_str()
        );
        s.push_str(if i + 1 < data.landings.len() {
            ",\n"
        } else {
            "\n"
        });
    }
    s.push_str("]}\n");
    s
}

/// GeoJSON Feature with the 3-D LineString of one flight (`simulate`'s `trajectory.geojson`):
/// coordinates `[lon, lat, alt_m]`, property `name`.
pub fn trajectory_geojson(path: &[PathSample], name: &str) -> String {
    let name = serde_json::to_string(name).unwrap_or_else(|_| "\"\"".to_string());
    let mut s = format!(
        "{{\"type\":\"Feature\",\"properties\":{{\"name\":{name}}},\"geometry\":{{\"type\":\"LineString\",\"coordinates\":["
    );
    let finite = path
        .iter()
        .filter(|p| p.lat.is_finite() && p.lon.is_finite() && p.alt_m.is_finite());
    for (i, p) in finite.enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "[{:.6},{:.6},{:.2}]", p.lon, p.lat, p.alt_m);
    }
    s.push_str("]}}\n");
    s
}
