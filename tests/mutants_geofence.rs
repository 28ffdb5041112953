//! Geofence tests written for mutants that the sampled `cargo-mutants` runs of `src/geofence`
//! found alive (docs/testing.md, "Mutation testing"): the earliest entry of a multi-part zone,
//! the half-open crossing rule at a vertex, segments and landings across the antimeridian, a
//! path touching an edge, the loader's bounds, RFC 3339 fractions, interval intersections.
//! Each expected value comes from the construction of the case, not from the program.

use habrisk::geofence::ZoneIndex;

#[path = "support/geofence.rs"]
mod support;
use support::*;

#[test]
fn one_segment_through_both_parts_of_a_zone_enters_at_the_first_part_it_meets() {
    // The same two squares (0–0.01° and 0.02–0.03° of longitude), crossed by one segment at
    // 0.001°/s along 0.005°N. Eastbound from −0.005°: the west part is met at t = 5 s (lon 0),
    // the east part only at t = 25 s. Westbound from 0.035°: the east part at t = 5 s (lon
    // 0.03). Whichever order the index yields the parts in, one of the two directions meets
    // the later part first, so keeping the earliest entry is checked both ways.
    let f = r#"{"type":"Feature","properties":{"id":"two","kind":"restricted_airspace"},
      "geometry":{"type":"MultiPolygon","coordinates":[
        [[[0,0],[0.01,0],[0.01,0.01],[0,0.01],[0,0]]],
        [[[0.02,0],[0.03,0],[0.03,0.01],[0.02,0.01],[0.02,0]]]]}}"#;
    let set = zones(f);
    for (from, to, lon, t) in [(-0.005, 0.035, 0.0, 5.0), (0.035, -0.005, 0.03, 5.0)] {
        let ev = run(
            &set,
            &[pt(0.0, from, 0.005, 1000.0), pt(40.0, to, 0.005, 1000.0)],
        );
        assert_eq!(ev.entries.len(), 1, "{from} → {to}");
        let e = &ev.entries[0];
        assert!(
            (e.lon_deg - lon).abs() < 1e-9,
            "{from} → {to}: entered at {}",
            e.lon_deg
        );
        assert!(
            (e.time_unix_s - t).abs() < 1e-6,
            "{from} → {to}: at {} s",
            e.time_unix_s
        );
    }
}

#[test]
fn a_point_level_with_a_vertex_is_inside_by_the_half_open_rule() {
    // A pentagon (0,0) (2,0) (3,0.5) (2,1) (0,1): the ray east from a point at 0.5°N passes
    // through the vertex (3, 0.5) where an edge rising to it meets one rising from it. The
    // half-open rule (an edge counts when one end is strictly above the ray, the other not)
    // counts that crossing once, so points at 0.5°N west of the vertex are inside and east of
    // it outside — by construction of the polygon, not by the program.
    let f = r#"{"type":"Feature","properties":{"id":"pent","kind":"no_landing"},
      "geometry":{"type":"Polygon","coordinates":[[[0,0],[2,0],[3,0.5],[2,1],[0,1],[0,0]]]}}"#;
    let set = zones(f);
    let index = ZoneIndex::new(&set);
    for lon in [0.5, 1.0, 2.5, 2.9] {
        assert!(
            index.footprint_contains(0, lon, 0.5),
            "{lon}°E, 0.5°N is inside"
        );
    }
    assert!(
        !index.footprint_contains(0, 3.5, 0.5),
        "3.5°E, 0.5°N is outside"
    );
}

#[test]
fn a_segment_across_the_antimeridian_is_the_short_way_round() {
    // 179.9°E → 179.9°W is 0.2° of longitude across the antimeridian, not 359.8° through
    // Greenwich: a zone at 0–1°E on the same parallel is never entered, in either direction.
    let set = zones(&square("greenwich", 0.0, 0.0, 1.0, SFC, UNL));
    for (from, to) in [(179.9, -179.9), (-179.9, 179.9)] {
        let ev = run(
            &set,
            &[pt(0.0, from, 0.5, 1000.0), pt(60.0, to, 0.5, 1000.0)],
        );
        assert!(ev.entries.is_empty(), "{from} → {to}: {:?}", ev.entries);
    }
}

#[test]
fn a_path_that_only_touches_a_zone_edge_enters_it() {
    // The footprint is closed: a path that comes up to the west edge of the square at 0°E
    // (point 2 exactly on it) and turns away enters at that point, t = 30 s.
    let set = zones(&square("touched", 0.0, 0.0, 1.0, SFC, UNL));
    let ev = run(
        &set,
        &[
            pt(0.0, -0.01, 0.5, 1000.0),
            pt(30.0, 0.0, 0.5, 1000.0),
            pt(60.0, -0.01, 0.6, 1000.0),
        ],
    );
    assert_eq!(ev.entries.len(), 1, "{:?}", ev.entries);
    assert!((ev.entries[0].time_unix_s - 30.0).abs() < 1e-9);
    assert_eq!(ev.entries[0].lon_deg, 0.0);
}

#[test]
fn a_landing_given_beyond_the_antimeridian_is_the_same_place() {
    // A longitude and the same longitude ± 360° are one place: a landing reported as
    // −189.5° (= 170.5°E) is in a zone at 170–171°E, one reported as 189.5° (= −170.5°) in a
    // zone at 171–170°W.
    let east = zones(&square("east", 170.0, 0.0, 1.0, SFC, UNL));
    let west = zones(&square("west", -171.0, 0.0, 1.0, SFC, UNL));
    for (set, lon) in [(&east, -189.5), (&west, 189.5)] {
        let index = ZoneIndex::new(set);
        let mut tr = index.tracker();
        tr.landing(&pt(0.0, lon, 0.5, 0.0));
        assert_eq!(tr.finish().landed_in, vec![0], "landing at {lon}");
    }
}

#[test]
fn limits_at_their_bounds_load_and_beyond_them_are_refused() {
    // A circle's radius must be > 0 and ≤ 5 000 km; a vertical limit may reach 100 km but
    // not exceed it ("above 100 km: a unit mistake?").
    let circle = |r: &str| {
        format!(
            r#"{{"type":"Feature","properties":{{"id":"z1","kind":"no_landing","radius_m":{r}}},
            "geometry":{{"type":"Point","coordinates":[-76.9,39.0]}}}}"#
        )
    };
    for r in ["0", "-5", "5000000.5"] {
        let msg = load_err(&circle(r));
        assert!(msg.contains("radius_m"), "radius {r}: {msg}");
    }
    assert_eq!(zones(&circle("5000000")).zones.len(), 1);
    let upper = |v: &str| {
        square(
            "z1",
            0.0,
            0.0,
            0.01,
            SFC,
            &format!(r#"{{"value":{v},"uom":"m","ref":"MSL"}}"#),
        )
    };
    assert_eq!(zones(&upper("100000")).zones.len(), 1);
    let msg = load_err(&upper("100000.5"));
    assert!(msg.contains("above 100 km"), "{msg}");
}

#[test]
fn rfc3339_times_keep_their_fraction_of_a_second_and_offset() {
    use habrisk::geofence::schema::parse_rfc3339;
    // 2026-05-01T18:00:00Z is 20 574 days and 18 h after 1970-01-01: 1 777 658 400 s.
    let t0 = 20_574.0 * 86_400.0 + 18.0 * 3600.0;
    assert_eq!(t0, 1_777_658_400.0);
    assert_eq!(parse_rfc3339("2026-05-01T18:00:00Z"), Some(t0));
    assert_eq!(parse_rfc3339("2026-05-01T18:00:00.25Z"), Some(t0 + 0.25));
    assert_eq!(parse_rfc3339("2026-05-01T20:00:00.5+02:00"), Some(t0 + 0.5));
    assert_eq!(parse_rfc3339("yesterday"), None);
}

#[test]
fn an_intersection_is_open_at_an_end_where_either_interval_is_open() {
    use habrisk::geofence::vertical::ParamInterval;
    let iv = |lo, hi, lo_open, hi_open| ParamInterval {
        lo,
        hi,
        lo_open,
        hi_open,
    };
    // [0.2, 0.6] ∩ (0.2, 0.6) = (0.2, 0.6), whichever is asked; [0.6, 0.6] ∩ [0, 0.6) holds no
    // point, [0.6, 0.6] ∩ [0, 0.6] holds s = 0.6 (the set identities, not the program).
    let (closed, open) = (iv(0.2, 0.6, false, false), iv(0.2, 0.6, true, true));
    assert_eq!(closed.intersect(&open), open);
    assert_eq!(open.intersect(&closed), open);
    let point = iv(0.6, 0.6, false, false);
    assert!(point.intersect(&iv(0.0, 0.6, false, true)).is_empty());
    assert!(iv(0.0, 0.6, false, true).intersect(&point).is_empty());
    assert!(!point.intersect(&iv(0.0, 0.6, false, false)).is_empty());
    assert!(point.intersect(&iv(0.6, 1.0, true, false)).is_empty());
}
