//! The geofence rules of DESIGN.md and issue 5, one case per rule: corners clipped between two
//! points, passes over the top, a band entered only on descent, flight levels by pressure, AGL
//! over terrain, the antimeridian, holes, active times, circles, ArduPilot-style probes at every
//! vertex and edge, validation messages, and property tests.

use habrisk::flight::PathPoint;
use habrisk::geofence::{ZoneEvents, ZoneIndex, ZoneSet};
use proptest::prelude::*;

#[path = "support/geofence.rs"]
mod support;
use support::*;

#[test]
fn a_path_that_clips_a_corner_between_two_points_enters() {
    // Square 0..1 × 0..1; both points are outside, the straight segment cuts the corner at
    // (1, 1) − it passes through (0.9, 1.05)…(1.05, 0.9): x + y = 1.95 < 2.
    let set = zones(&square("sq", 0.0, 0.0, 0.01, SFC, UNL));
    let a = pt(0.0, 0.009, 0.0105, 1000.0);
    let b = pt(10.0, 0.0105, 0.009, 1000.0);
    let ev = run(&set, &[a, b]);
    assert_eq!(ev.entries.len(), 1, "{ev:?}");
    let e = ev.entries[0];
    // Entry where the segment meets the top edge y = 0.01: s = 0.5/1.5 = 1/3.
    assert!(
        (e.lat_deg - 0.01).abs() < 1e-12 && (e.lon_deg - 0.0095).abs() < 1e-12,
        "{e:?}"
    );
    assert!((e.time_unix_s - 10.0 / 3.0).abs() < 1e-9);
    // Shifted outward so that it misses the corner: no entry.
    let a = pt(0.0, 0.0095, 0.0116, 1000.0);
    let b = pt(10.0, 0.0116, 0.0095, 1000.0);
    assert!(run(&set, &[a, b]).entries.is_empty());
}

#[test]
fn a_pass_over_the_top_does_not_enter_and_a_pass_through_the_band_does() {
    let set = zones(&square(
        "p",
        0.0,
        0.0,
        0.01,
        SFC,
        r#"{"value":1500,"uom":"ft","ref":"MSL"}"#,
    ));
    // Level at 500 m (above 1500 ft = 457.2 m) straight across the zone.
    let over = [pt(0.0, -0.005, 0.005, 500.0), pt(60.0, 0.015, 0.005, 500.0)];
    assert!(run(&set, &over).entries.is_empty());
    // At 400 m it enters at the west edge (s = 0.25).
    let through = [pt(0.0, -0.005, 0.005, 400.0), pt(60.0, 0.015, 0.005, 400.0)];
    let ev = run(&set, &through);
    assert_eq!(ev.entries.len(), 1);
    assert!((ev.entries[0].time_unix_s - 15.0).abs() < 1e-9);
    assert!((ev.entries[0].lon_deg - 0.0).abs() < 1e-12);
    // Climbing through the ceiling while crossing: inside only for the part below 457.2 m.
    // alt(s) = 300 + 400 s; below the ceiling while s < 0.393; footprint from s = 0.25.
    let climb = [pt(0.0, -0.005, 0.005, 300.0), pt(60.0, 0.015, 0.005, 700.0)];
    let ev = run(&set, &climb);
    assert_eq!(ev.entries.len(), 1);
    assert!((ev.entries[0].alt_m - 400.0).abs() < 1e-6);
    // Climbing so fast that the ceiling is passed before the edge: no entry.
    let steep = [
        pt(0.0, -0.005, 0.005, 300.0),
        pt(60.0, 0.015, 0.005, 1300.0),
    ];
    // alt at the west edge (s = 0.25) is 550 m > 457.2 m.
    assert!(run(&set, &steep).entries.is_empty());
}

#[test]
fn a_band_entered_only_on_descent() {
    // Zone 2000..3000 m MSL over 0..0.01; the ascent happens far to the west, the descent
    // comes down through the band over the zone.
    let set = zones(&square(
        "band",
        0.0,
        0.0,
        0.01,
        r#"{"value":2000,"uom":"m","ref":"MSL"}"#,
        r#"{"value":3000,"uom":"m","ref":"MSL"}"#,
    ));
    let path = [
        pt(0.0, -0.5, 0.005, 0.0),
        pt(600.0, -0.5, 0.005, 3000.0),
        pt(1200.0, 0.005, 0.005, 10_000.0), // over the zone, above the band
        pt(1800.0, 0.005, 0.005, 1000.0),   // straight down through the band
        pt(1900.0, 0.005, 0.005, 0.0),
    ];
    let ev = run(&set, &path);
    assert_eq!(ev.entries.len(), 1, "{ev:?}");
    // Entered at the top of the band on the way down: alt 3000 at s = 7000/9000.
    let e = ev.entries[0];
    assert!((e.alt_m - 3000.0).abs() < 1e-6, "{e:?}");
    assert!((e.time_unix_s - (1200.0 + 600.0 * 7.0 / 9.0)).abs() < 1e-6);
    // The landing is inside the footprint too (landing ignores altitude limits).
    assert_eq!(ev.landed_in, vec![0]);
}

#[test]
fn a_flight_level_ceiling_is_compared_by_pressure() {
    let set = zones(&square(
        "sfra",
        0.0,
        0.0,
        0.01,
        SFC,
        r#"{"value":180,"uom":"FL","ref":"STD","inclusive":false}"#,
    ));
    let p_fl180 = habrisk::atmosphere::standard_at_geopotential(18_000.0 * 0.3048).pressure_pa;
    // A warm day: 5600 m geometric but the pressure is still 3 hPa above FL180's: inside.
    let mut a = pt(0.0, 0.005, 0.005, 5600.0);
    a.pressure_pa = p_fl180 + 300.0;
    let mut b = a;
    b.time_unix_s = 10.0;
    assert_eq!(run(&set, &[a, b]).entries.len(), 1);
    // A cold day: 5400 m geometric but the pressure is below FL180's: above the zone.
    a.alt_m = 5400.0;
    a.pressure_pa = p_fl180 - 300.0;
    let mut b = a;
    b.time_unix_s = 10.0;
    assert!(run(&set, &[a, b]).entries.is_empty());
    // Exactly at FL180 ("up to but not including"): outside.
    a.pressure_pa = p_fl180;
    let mut b = a;
    b.time_unix_s = 10.0;
    assert!(run(&set, &[a, b]).entries.is_empty());
}

#[test]
fn an_agl_floor_is_measured_over_the_terrain() {
    // Floor 300 m AGL. Level flight at 1000 m MSL over terrain at 800 m (200 m AGL): below the
    // floor; over terrain at 600 m (400 m AGL): inside.
    let set = zones(&square(
        "agl",
        0.0,
        0.0,
        0.01,
        r#"{"value":300,"uom":"m","ref":"AGL"}"#,
        UNL,
    ));
    let mut a = pt(0.0, 0.002, 0.005, 1000.0);
    let mut b = pt(10.0, 0.008, 0.005, 1000.0);
    a.terrain_m = 800.0;
    b.terrain_m = 800.0;
    assert!(run(&set, &[a, b]).entries.is_empty());
    a.terrain_m = 600.0;
    b.terrain_m = 600.0;
    assert_eq!(run(&set, &[a, b]).entries.len(), 1);
    // Terrain falling from 800 to 600 m under the segment: enters where it is 700 m + 300.
    a.terrain_m = 800.0;
    b.terrain_m = 600.0;
    let ev = run(&set, &[a, b]);
    assert!((ev.entries[0].time_unix_s - 5.0).abs() < 1e-9, "{ev:?}");
}

#[test]
fn an_antimeridian_zone() {
    // Written across the antimeridian: 179.5 → −179.5.
    let f = r#"{"type":"Feature","properties":{"id":"am","kind":"no_landing"},
      "geometry":{"type":"Polygon","coordinates":[[[179.5,-1],[-179.5,-1],[-179.5,1],[179.5,1],[179.5,-1]]]}}"#;
    let set = zones(f);
    // A segment crossing the antimeridian at the equator, from 179.0 to −179.0.
    let ev = run(
        &set,
        &[pt(0.0, 179.0, 0.0, 100.0), pt(100.0, -179.0, 0.0, 100.0)],
    );
    assert_eq!(ev.entries.len(), 1);
    assert!((ev.entries[0].lon_deg - 179.5).abs() < 1e-9);
    // A path wholly on the west side of the antimeridian, landing at −179.8.
    let ev = run(
        &set,
        &[pt(0.0, -179.9, 0.5, 100.0), pt(100.0, -179.8, 0.5, 0.0)],
    );
    assert_eq!(ev.entries.len(), 1);
    assert!((ev.entries[0].lon_deg + 179.9).abs() < 1e-9);
    assert_eq!(ev.landed_in, vec![0]);
    // And one far away on either side: nothing.
    let ev = run(
        &set,
        &[pt(0.0, 178.0, 0.5, 100.0), pt(100.0, 179.0, 0.5, 0.0)],
    );
    assert_eq!(ev, ZoneEvents::default());
    let ev = run(
        &set,
        &[pt(0.0, -178.0, 0.5, 100.0), pt(100.0, -179.0, 0.5, 0.0)],
    );
    assert_eq!(ev, ZoneEvents::default());
}

#[test]
fn a_hole_is_outside_the_zone() {
    let f = r#"{"type":"Feature","properties":{"id":"ring","kind":"no_landing"},
      "geometry":{"type":"Polygon","coordinates":[
        [[0,0],[0.04,0],[0.04,0.04],[0,0.04],[0,0]],
        [[0.01,0.01],[0.01,0.03],[0.03,0.03],[0.03,0.01],[0.01,0.01]]]}}"#;
    let set = zones(f);
    // Wholly inside the hole: no entry, no landing.
    let ev = run(
        &set,
        &[pt(0.0, 0.015, 0.02, 50.0), pt(10.0, 0.025, 0.02, 0.0)],
    );
    assert_eq!(ev, ZoneEvents::default());
    // From the hole out across the zone's body: enters at the hole's edge x = 0.03.
    let ev = run(
        &set,
        &[pt(0.0, 0.025, 0.02, 50.0), pt(10.0, 0.035, 0.02, 0.0)],
    );
    assert!((ev.entries[0].lon_deg - 0.03).abs() < 1e-12);
    assert_eq!(ev.landed_in, vec![0]);
}

#[test]
fn an_inactive_zone_counts_only_while_active() {
    // Active 2024-01-01T00:01:40Z .. 00:03:20Z (Unix 1704067300 .. 1704067400).
    let f = r#"{"type":"Feature","properties":{"id":"temp","kind":"restricted_airspace",
      "active":[{"start":"2024-01-01T00:01:40Z","end":"2024-01-01T00:03:20Z"}]},
      "geometry":{"type":"Polygon","coordinates":[[[0,0],[0.01,0],[0.01,0.01],[0,0.01],[0,0]]]}}"#;
    let set = zones(f);
    let t0 = 1_704_067_200.0; // 2024-01-01T00:00:00Z
    // The interval itself, both ends included.
    let z = &set.zones[0];
    for (t, active) in [
        (t0 + 60.0, false),
        (t0 + 100.0, true),
        (t0 + 150.0, true),
        (t0 + 200.0, true),
        (t0 + 250.0, false),
    ] {
        assert_eq!(z.is_active_at(t), active, "at t0 + {}", t - t0);
    }
    // Inside the footprint from t0 to t0 + 60: before activation.
    let ev = run(
        &set,
        &[
            pt(t0, 0.005, 0.005, 100.0),
            pt(t0 + 60.0, 0.006, 0.005, 100.0),
        ],
    );
    assert!(ev.entries.is_empty() && ev.landed_in.is_empty(), "{ev:?}");
    // Inside from t0 to t0 + 200: entry at activation, t0 + 100.
    let ev = run(
        &set,
        &[
            pt(t0, 0.005, 0.005, 100.0),
            pt(t0 + 200.0, 0.006, 0.005, 100.0),
        ],
    );
    assert_eq!(ev.entries.len(), 1);
    assert!((ev.entries[0].time_unix_s - (t0 + 100.0)).abs() < 1e-6);
    // Landing at t0 + 150 (active) counts; at t0 + 250 it does not.
    let ev = run(
        &set,
        &[
            pt(t0 + 140.0, 0.5, 0.5, 10.0),
            pt(t0 + 150.0, 0.005, 0.005, 0.0),
        ],
    );
    assert_eq!(ev.landed_in, vec![0]);
    let ev = run(
        &set,
        &[
            pt(t0 + 240.0, 0.5, 0.5, 10.0),
            pt(t0 + 250.0, 0.005, 0.005, 0.0),
        ],
    );
    assert!(ev.landed_in.is_empty());
}

#[test]
fn a_circle_zone_is_within_0_1_percent_of_its_radius() {
    use geo::{Destination, Geodesic, Point};
    let f = r#"{"type":"Feature","properties":{"id":"c","kind":"no_landing","radius_m":5000},
      "geometry":{"type":"Point","coordinates":[-76.9,39.0]}}"#;
    let set = zones(f);
    let index = ZoneIndex::new(&set);
    let c = Point::new(-76.9, 39.0);
    for k in 0..360 {
        let bearing = k as f64 + 0.37;
        let inside = Geodesic.destination(c, bearing, 5000.0 * 0.9999);
        let outside = Geodesic.destination(c, bearing, 5000.0 * 1.001);
        assert!(
            index.footprint_contains(0, inside.x(), inside.y()),
            "bearing {bearing}"
        );
        assert!(
            !index.footprint_contains(0, outside.x(), outside.y()),
            "bearing {bearing}"
        );
    }
}

/// ArduPilot-style probes (after its AC_Fence/polyfence tests): for every vertex and every edge
/// of a concave polygon, a point just inside and a point just outside, as landings and as tiny
/// segments.
#[test]
fn probes_just_inside_and_outside_every_vertex_and_edge() {
    // A counter-clockwise "C"-shaped polygon (reflex vertices at the notch), ~1 km across.
    let ring: Vec<[f64; 2]> = vec![
        [0.0, 0.0],
        [0.01, 0.0],
        [0.01, 0.003],
        [0.004, 0.003],
        [0.004, 0.007],
        [0.01, 0.007],
        [0.01, 0.01],
        [0.0, 0.01],
        [0.0, 0.0],
    ];
    let coords: Vec<String> = ring
        .iter()
        .map(|c| format!("[{},{}]", c[0], c[1]))
        .collect();
    let f = format!(
        r#"{{"type":"Feature","properties":{{"id":"c","kind":"no_landing"}},
        "geometry":{{"type":"Polygon","coordinates":[[{}]]}}}}"#,
        coords.join(",")
    );
    let set = zones(&f);
    let index = ZoneIndex::new(&set);
    let eps = 1e-7; // about 1 cm
    let n = ring.len() - 1;
    let land = |p: [f64; 2]| {
        let mut tr = index.tracker();
        tr.landing(&pt(0.0, p[0], p[1], 0.0));
        !tr.finish().landed_in.is_empty()
    };
    let seg = |p: [f64; 2], q: [f64; 2]| {
        let mut tr = index.tracker();
        tr.segment(&pt(0.0, p[0], p[1], 10.0), &pt(1.0, q[0], q[1], 10.0));
        !tr.finish().entries.is_empty()
    };
    for i in 0..n {
        let (a, b) = (ring[i], ring[i + 1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let inward = [-d[1] / len, d[0] / len]; // left of a CCW edge
        let m = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let inside = [m[0] + eps * inward[0], m[1] + eps * inward[1]];
        let outside = [m[0] - eps * inward[0], m[1] - eps * inward[1]];
        let far = [m[0] - 2.0 * eps * inward[0], m[1] - 2.0 * eps * inward[1]];
        assert!(land(inside), "edge {i}: inside probe");
        assert!(!land(outside), "edge {i}: outside probe");
        assert!(land(m), "edge {i}: a point on the boundary counts");
        assert!(seg(far, inside), "edge {i}: crossing in");
        assert!(!seg(far, outside), "edge {i}: staying out");
        // Vertex probes along the bisector.
        let prev = ring[(i + n - 1) % n];
        let u = [prev[0] - a[0], prev[1] - a[1]];
        let w = [b[0] - a[0], b[1] - a[1]];
        let (lu, lw) = ((u[0] * u[0] + u[1] * u[1]).sqrt(), len);
        let bis = [u[0] / lu + w[0] / lw, u[1] / lu + w[1] / lw];
        let lb = (bis[0] * bis[0] + bis[1] * bis[1]).sqrt();
        let bis = [bis[0] / lb, bis[1] / lb];
        // Convex (left turn prev → a → b) vertex: the bisector points inside.
        let turn = (a[0] - prev[0]) * (b[1] - a[1]) - (a[1] - prev[1]) * (b[0] - a[0]);
        let sign = if turn > 0.0 { 1.0 } else { -1.0 };
        let vin = [a[0] + sign * eps * bis[0], a[1] + sign * eps * bis[1]];
        let vout = [a[0] - sign * eps * bis[0], a[1] - sign * eps * bis[1]];
        assert!(land(vin), "vertex {i}: inside probe");
        assert!(!land(vout), "vertex {i}: outside probe");
        assert!(land(a), "vertex {i} itself counts");
    }
    // The notch is outside.
    assert!(!land([0.007, 0.005]));
    // A segment across the notch's mouth does not enter; one across the notch's back does.
    assert!(!seg([0.0045, 0.005], [0.011, 0.005]));
    assert!(seg([0.0035, 0.005], [0.0045, 0.005]));
}

#[test]
fn entries_are_first_per_zone_and_sorted_by_zone() {
    let set = zones(&format!(
        "{},{}",
        square("b", 0.02, 0.0, 0.01, SFC, UNL),
        square("a", 0.0, 0.0, 0.01, SFC, UNL)
    ));
    // West to east through "a" (index 1) then "b" (index 0), then back through "a".
    let path = [
        pt(0.0, -0.005, 0.005, 100.0),
        pt(10.0, 0.035, 0.005, 100.0),
        pt(20.0, 0.005, 0.005, 100.0),
    ];
    let ev = run(&set, &path);
    assert_eq!(
        ev.entries.iter().map(|e| e.zone).collect::<Vec<_>>(),
        vec![0, 1]
    );
    assert!((ev.entries[1].time_unix_s - 1.25).abs() < 1e-9); // first entry into "a"
    assert!((ev.entries[0].time_unix_s - 6.25).abs() < 1e-9);
    assert_eq!(ev.landed_in, vec![1]);
}

#[test]
fn a_path_starting_inside_enters_at_its_first_point() {
    let set = zones(&square("s", 0.0, 0.0, 0.01, SFC, UNL));
    let ev = run(
        &set,
        &[pt(5.0, 0.005, 0.005, 0.0), pt(15.0, 0.02, 0.005, 10.0)],
    );
    assert_eq!(ev.entries[0].time_unix_s, 5.0);
}

#[test]
fn properties_outside_the_schema_are_kept() {
    let f = r#"{"type":"Feature","properties":{"id":"k","kind":"no_landing","threshold":0.02,
      "source":"made up","operator_note":"call tower","class":"R"},
      "geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,0]]]}}"#;
    let set = zones(f);
    let z = &set.zones[0];
    assert_eq!(z.threshold, Some(0.02));
    assert_eq!(z.source.as_deref(), Some("made up"));
    assert_eq!(
        z.properties.get("operator_note").and_then(|v| v.as_str()),
        Some("call tower")
    );
    assert_eq!(z.properties.len(), 2);
}

#[test]
fn invalid_zones_are_refused_with_file_feature_and_reason() {
    let poly = |coords: &str, props: &str| {
        format!(
            r#"{{"type":"Feature","properties":{{"id":"z1","kind":"no_landing"{props}}},
            "geometry":{{"type":"Polygon","coordinates":[{coords}]}}}}"#
        )
    };
    let ok = "[[0,0],[1,0],[1,1],[0,0]]";
    let cases = [
        (poly("[[0,0],[1,0],[1,1],[0,1]]", ""), "not closed"),
        (poly("[[0,0],[1,0],[0,0]]", ""), "at least 4"),
        (
            poly("[[0,0],[1,1],[1,0],[0,1],[0,0]]", ""),
            "self-intersection",
        ),
        (poly("[[0,0],[1,0],[1,95],[0,0]]", ""), "latitude 95"),
        (poly("[[0,0],[400,0],[1,1],[0,0]]", ""), "longitude 400"),
        (poly(ok, r#","threshold":1.5"#), "threshold"),
        (
            poly(ok, r#","lower":{"value":5,"uom":"yd","ref":"MSL"}"#),
            "uom",
        ),
        (
            poly(ok, r#","lower":{"value":5,"uom":"m","ref":"GND"}"#),
            "ref",
        ),
        (
            poly(
                ok,
                r#","lower":{"value":5000,"uom":"ft","ref":"MSL"},"upper":{"value":1000,"uom":"ft","ref":"MSL"}"#,
            ),
            "floor",
        ),
        (
            poly(ok, r#","upper":{"value":50,"uom":"FL","ref":"MSL"}"#),
            "STD",
        ),
        (poly(ok, r#","active":[{"start":"yesterday"}]"#), "RFC 3339"),
    ];
    for (f, want) in &cases {
        let msg = load_err(f);
        assert!(msg.contains("bad.geojson"), "{msg}");
        assert!(msg.contains("feature z1"), "{msg}");
        assert!(msg.contains(want), "expected {want:?} in: {msg}");
    }
    let kind = load_err(
        r#"{"type":"Feature","properties":{"id":"z2","kind":"forbidden"},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,0]]]}}"#,
    );
    assert!(
        kind.contains("feature z2") && kind.contains("unknown kind"),
        "{kind}"
    );
    let dup = load_err(&format!("{},{}", poly(ok, ""), poly(ok, "")));
    assert!(dup.contains("duplicate"), "{dup}");
}

#[test]
fn duplicate_ids_across_files_and_folder_loading() {
    let dir = tempfile::tempdir().expect("temp dir");
    let f = |id: &str| {
        format!(
            r#"{{"type":"FeatureCollection","features":[{}]}}"#,
            square(id, 0.0, 0.0, 0.01, SFC, UNL)
        )
    };
    std::fs::write(dir.path().join("b.geojson"), f("two")).expect("write");
    std::fs::write(dir.path().join("a.json"), f("one")).expect("write");
    std::fs::write(dir.path().join("notes.txt"), "not a zone").expect("write");
    let set = ZoneSet::load(&[dir.path().to_path_buf()]).expect("folder loads");
    assert_eq!(
        set.zones.iter().map(|z| z.id.as_str()).collect::<Vec<_>>(),
        ["one", "two"]
    );
    std::fs::write(dir.path().join("c.geojson"), f("one")).expect("write");
    let err = ZoneSet::load(&[dir.path().to_path_buf()]).expect_err("duplicate id");
    let msg = err.to_string();
    assert!(
        msg.contains("c.geojson") && msg.contains("a.json") && msg.contains("one"),
        "{msg}"
    );
    assert_eq!(err.exit_code(), 2);
}

#[test]
fn check_report_lists_every_zone() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        square(
            "sfra",
            -77.1,
            38.8,
            0.1,
            SFC,
            r#"{"value":180,"uom":"FL","ref":"STD","inclusive":false}"#
        )
    );
    let p = dir.path().join("z.geojson");
    std::fs::write(&p, text).expect("write");
    let report = habrisk::geofence::check_report(&[p]).expect("report");
    assert!(
        report.starts_with("1 zones in 1 files: all valid"),
        "{report}"
    );
    assert!(report.contains("FL180 (not included)"), "{report}");
    assert!(report.contains("506.0 hPa"), "{report}");
    assert!(report.contains("area: 96."), "{report}"); // 0.1° × 0.1° at 38.85°N ≈ 96.3 km²
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A path whose bounding box misses the zone's never enters it.
    #[test]
    fn a_path_whose_box_misses_the_zone_never_enters(
        lon0 in -170.0f64..170.0, lat0 in -60.0f64..60.0, size in 0.001f64..0.5,
        steps in proptest::collection::vec((-0.3f64..0.3, -0.3f64..0.3), 1..30),
        side in 0usize..4,
    ) {
        use geo::BoundingRect;
        let set = zones(&square("z", lon0, lat0, size, SFC, UNL));
        // The loaded footprint's box (long edges were densified along great circles, which
        // bulge poleward of the written corners).
        let bb = set.zones[0].footprint.bounding_rect().expect("a box");
        let (w, e, s, n) = (bb.min().x, bb.max().x, bb.min().y, bb.max().y);
        // Start just off one side and keep the path on that side.
        let mut p = match side {
            0 => [w - 0.01, lat0 + 0.5 * size],
            1 => [e + 0.01, lat0 + 0.5 * size],
            2 => [lon0 + 0.5 * size, s - 0.01],
            _ => [lon0 + 0.5 * size, n + 0.01],
        };
        let mut path = vec![pt(0.0, p[0], p[1], 100.0)];
        for (i, (dx, dy)) in steps.iter().enumerate() {
            p = [p[0] + dx, p[1] + dy];
            p = match side {
                0 => [p[0].min(w - 1e-6), p[1]],
                1 => [p[0].max(e + 1e-6), p[1]],
                2 => [p[0], p[1].min(s - 1e-6)],
                _ => [p[0], p[1].max(n + 1e-6)],
            };
            path.push(pt(10.0 * (i + 1) as f64, p[0], p[1], 100.0));
        }
        let ev = run(&set, &path);
        prop_assert!(ev.entries.is_empty() && ev.landed_in.is_empty(), "{:?}", ev);
    }

    /// Translating a whole case (zone and path) keeps its answer.
    #[test]
    fn translation_keeps_the_answer(
        dx in -20.0f64..20.0, dy in -20.0f64..20.0,
        pts in proptest::collection::vec((-0.02f64..0.03, -0.02f64..0.03, 0.0f64..800.0), 2..12),
    ) {
        let upper = r#"{"value":500,"uom":"m","ref":"MSL"}"#;
        // Coordinates are snapped to a 2⁻²⁰ grid so that the translation is exact in binary.
        let snap = |v: f64| (v * 1_048_576.0).round() / 1_048_576.0;
        let (dx, dy) = (snap(dx), snap(dy));
        let base = zones(&square("z", 0.0, 40.0, 0.0078125, SFC, upper));
        let moved = zones(&square("z", dx, 40.0 + dy, 0.0078125, SFC, upper));
        let path: Vec<PathPoint> = pts.iter().enumerate()
            .map(|(i, (x, y, z))| pt(i as f64, snap(*x), 40.0 + snap(*y), *z)).collect();
        let path2: Vec<PathPoint> = path.iter()
            .map(|p| PathPoint { lon_deg: p.lon_deg + dx, lat_deg: p.lat_deg + dy, ..*p }).collect();
        let (e1, e2) = (run(&base, &path), run(&moved, &path2));
        prop_assert_eq!(e1.entries.len(), e2.entries.len());
        prop_assert_eq!(&e1.landed_in, &e2.landed_in);
        for (a, b) in e1.entries.iter().zip(&e2.entries) {
            prop_assert!((a.time_unix_s - b.time_unix_s).abs() < 1e-6);
            prop_assert!((a.alt_m - b.alt_m).abs() < 1e-3);
        }
    }
}

#[test]
fn the_index_is_shared_between_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<ZoneIndex>();
}

#[test]
fn openair_import_round_trips_through_the_loader() {
    use habrisk::geofence::{ImportFormat, LimitRef, import};
    let dir = tempfile::tempdir().expect("temp dir");
    let p = dir.path().join("test.txt");
    std::fs::write(
        &p,
        "* a circle, an arc sector and a polygon\n\
         AC R\nAN Circle\nAL GND\nAH FL95\nV X=39:00:00 N 077:00:00 W\nDC 2\n\
         AC Q\nAN Sector\nAL 1000FT AGL\nAH 5000FT AMSL\nAA 2026-06-01T12:00Z/NONE\n\
         V X=39:30:00 N 076:30:00 W\nDP 39:30:00 N 076:30:00 W\nV D=+\nDA 3,0,90\nDP 39:30:00 N 076:30:00 W\n",
    )
    .expect("write");
    let text = import(ImportFormat::OpenAir, &p).expect("import");
    let set = ZoneSet::from_geojson_str(&text, "imported").expect("loads back");
    assert_eq!(set.zones.len(), 2);
    let index = ZoneIndex::new(&set);
    // The circle: 2 NM = 3704 m about 39N 77W.
    assert!(index.footprint_contains(0, -77.0, 39.0 + 3690.0 / 111_000.0));
    assert!(!index.footprint_contains(0, -77.0, 39.0 + 3730.0 / 111_000.0));
    assert_eq!(set.zones[0].upper.reference, LimitRef::Std);
    // The sector spans bearings 0..90: north-east of the centre is inside, south-west is not.
    assert!(index.footprint_contains(1, -76.5 + 0.02, 39.5 + 0.02));
    assert!(!index.footprint_contains(1, -76.5 - 0.02, 39.5 - 0.02));
    assert_eq!(set.zones[1].lower.reference, LimitRef::Agl);
    assert_eq!(set.zones[1].active.len(), 1);
    assert!(set.zones[1].active[0].end_unix_s.is_infinite());
    assert!(set.zones.iter().all(|z| z.threshold.is_none()));
    // A bad record names its line.
    std::fs::write(&p, "AC R\nAN X\nAL GND\nAH sky high\n").expect("write");
    let msg = import(ImportFormat::OpenAir, &p)
        .expect_err("bad altitude")
        .to_string();
    assert!(msg.contains("line 4") && msg.contains("sky high"), "{msg}");
}

#[test]
fn long_edges_are_great_circles() {
    // A band 20° wide whose northern edge runs 45°N → 45°N: as a great circle it bulges to
    // 45.44°N at 10°E (tan φ = tan 45° / cos 10°), so 45.3°N, 10°E is inside, though it is
    // north of the straight longitude/latitude line.
    let f = r#"{"type":"Feature","properties":{"id":"wide","kind":"no_landing"},
      "geometry":{"type":"Polygon","coordinates":[[[0,40],[20,40],[20,45],[0,45],[0,40]]]}}"#;
    let set = zones(f);
    let index = ZoneIndex::new(&set);
    assert!(index.footprint_contains(0, 10.0, 45.3));
    assert!(!index.footprint_contains(0, 10.0, 45.5));
}

#[test]
fn a_multipolygon_zone() {
    let f = r#"{"type":"Feature","properties":{"id":"two","kind":"restricted_airspace"},
      "geometry":{"type":"MultiPolygon","coordinates":[
        [[[0,0],[0.01,0],[0.01,0.01],[0,0.01],[0,0]]],
        [[[0.02,0],[0.03,0],[0.03,0.01],[0.02,0.01],[0.02,0]]]]}}"#;
    let set = zones(f);
    // Between the two parts: nothing; into the second: an entry at its west edge.
    let ev = run(
        &set,
        &[pt(0.0, 0.012, 0.005, 10.0), pt(10.0, 0.018, 0.005, 10.0)],
    );
    assert!(ev.entries.is_empty());
    let ev = run(
        &set,
        &[pt(0.0, 0.015, 0.005, 10.0), pt(10.0, 0.025, 0.005, 0.0)],
    );
    assert!((ev.entries[0].lon_deg - 0.02).abs() < 1e-12);
    assert_eq!(ev.landed_in, vec![0]);
}

#[test]
fn a_zone_set_without_zones_is_refused_rather_than_a_silent_go() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("empty.geojson");
    std::fs::write(&f, r#"{"type":"FeatureCollection","features":[]}"#).unwrap();
    let e = habrisk::geofence::ZoneSet::load(&[f]).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(
        e.to_string().contains("empty.geojson") && e.to_string().contains("no zones"),
        "{e}"
    );
}

// ---- zone areas (issue 15): any winding, holes, circles ----------------------------------

fn area_km2(geometry: &str, extra: &str) -> f64 {
    let text = format!(
        r#"{{"type":"FeatureCollection","features":[{{"type":"Feature",
        "properties":{{"id":"z","kind":"no_landing"{extra}}},"geometry":{geometry}}}]}}"#
    );
    let set = habrisk::geofence::ZoneSet::from_geojson_str(&text, "t.geojson").unwrap();
    habrisk::geofence::geometry::footprint_area_m2(&set.zones[0].footprint) / 1e6
}

#[test]
fn a_ring_has_the_same_area_clockwise_and_counter_clockwise() {
    // 0.1° × 0.1° at 39°N: 11.12 km × 8.65 km ≈ 96.2 km².
    let ccw = area_km2(
        r#"{"type":"Polygon","coordinates":[[[-77,39],[-76.9,39],[-76.9,39.1],[-77,39.1],[-77,39]]]}"#,
        "",
    );
    let cw = area_km2(
        r#"{"type":"Polygon","coordinates":[[[-77,39],[-77,39.1],[-76.9,39.1],[-76.9,39],[-77,39]]]}"#,
        "",
    );
    assert!((ccw - cw).abs() < 1e-9, "{ccw} {cw}");
    assert!((ccw - 96.2).abs() < 0.3, "{ccw}");
}

#[test]
fn a_hole_is_subtracted_whatever_its_winding() {
    let outer = "[[-77,39],[-76.9,39],[-76.9,39.1],[-77,39.1],[-77,39]]";
    let hole_cw = "[[-76.97,39.03],[-76.97,39.07],[-76.93,39.07],[-76.93,39.03],[-76.97,39.03]]";
    let hole_ccw = "[[-76.97,39.03],[-76.93,39.03],[-76.93,39.07],[-76.97,39.07],[-76.97,39.03]]";
    let full = area_km2(
        &format!(r#"{{"type":"Polygon","coordinates":[{outer}]}}"#),
        "",
    );
    let hole = area_km2(
        &format!(r#"{{"type":"Polygon","coordinates":[{hole_ccw}]}}"#),
        "",
    );
    for h in [hole_cw, hole_ccw] {
        let a = area_km2(
            &format!(r#"{{"type":"Polygon","coordinates":[{outer},{h}]}}"#),
            "",
        );
        assert!((a - (full - hole)).abs() < 1e-6, "{a} vs {}", full - hole);
        assert!(a > 0.0);
    }
}

#[test]
fn a_circle_has_the_area_pi_r_squared_within_its_polygons_margin() {
    // The 72-gon circumscribes the circle: its area is π r² × 36 sin 5° / (π cos² 2.5°)
    // = 1.000 63 π r² (plane geometry; the ellipsoid adds far less at 5 km).
    for r in [804.672, 5556.0, 55_560.0] {
        let a = area_km2(
            r#"{"type":"Point","coordinates":[-77.036389,38.859444]}"#,
            &format!(r#","radius_m":{r}"#),
        );
        let expect = std::f64::consts::PI * r * r / 1e6 * 1.000_634;
        assert!(
            (a / expect - 1.0).abs() < 2e-3,
            "r {r}: {a} km² vs {expect}"
        );
    }
}

#[test]
fn zones_check_prints_the_zones_area_not_the_earths() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("z.geojson");
    std::fs::write(
        &f,
        r#"{"type":"FeatureCollection","features":[{"type":"Feature",
        "properties":{"id":"sfra","kind":"restricted_airspace","radius_m":55560},
        "geometry":{"type":"Point","coordinates":[-77.036389,38.859444]}}]}"#,
    )
    .unwrap();
    let out = habrisk::geofence::check_report(&[f]).unwrap();
    // π × 55.56² = 9 697.6 km² (× 1.000 63 for the polygon).
    assert!(out.contains("area: 970"), "{out}");
}
