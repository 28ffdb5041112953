//! Every parser entry point against random bytes and mutated valid inputs (proptest, the stable
//! stand-in for cargo-fuzz; see docs/hardening.md). Each must return `Ok` or `Err` — never panic,
//! not even a panic that the library catches itself (the `grib` crate's decoder runs under
//! `catch_unwind`, and a caught panic still prints "panicked at" on the user's terminal) — and an
//! `Err` must name the file it was given.
//!
//! The number of cases per property is small by default so that `cargo test` stays fast;
//! `PROPTEST_CASES=20000 cargo test --release --test hostile_proptest` is the long run.

use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::Once;

use chrono::{TimeZone, Utc};
use habrisk::geofence::{ImportFormat, ZoneSet};
use habrisk::plan::FlightPlan;
use habrisk::report::manifest::Manifest;
use habrisk::report::model::TemplateTexts;
use habrisk::weather::cube::CropRegion;
use habrisk::weather::grib::{load_gfs, read_fields, weather_info};
use habrisk::weather::grib_writer::{GridSpec, standard_atmosphere_run};
use habrisk::weather::sounding::Sounding;
use proptest::prelude::*;
use proptest::test_runner::Config;

// ---- panic accounting --------------------------------------------------------------------

thread_local! {
    /// Panics raised on this thread (caught or not) since it started.
    static PANICS: Cell<usize> = const { Cell::new(0) };
}

/// Installs (once) a hook that counts panics per thread before printing them as usual.
fn count_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            PANICS.with(|p| p.set(p.get() + 1));
            default(info);
        }));
    });
}

/// Runs `f`, failing the case when it panicked (even if the panic was caught inside `f`) or when
/// its error does not name `file`.
fn no_panic<T>(
    file: &str,
    f: impl FnOnce() -> habrisk::Result<T>,
) -> std::result::Result<(), TestCaseError> {
    count_panics();
    let before = PANICS.with(Cell::get);
    let r = f();
    let after = PANICS.with(Cell::get);
    prop_assert_eq!(
        before,
        after,
        "a panic was raised (and caught) inside the parser"
    );
    if let Err(e) = r {
        let m = e.to_string();
        prop_assert!(
            m.contains(file),
            "the message does not name {}: {}",
            file,
            m
        );
        if let habrisk::Error::Input { place, reason, .. } = &e {
            prop_assert!(!place.trim().is_empty(), "no place in: {}", m);
            prop_assert!(!reason.trim().is_empty(), "no reason in: {}", m);
        }
        prop_assert!(
            !matches!(e, habrisk::Error::Internal(_)),
            "bad input reported as an internal error: {}",
            m
        );
    }
    Ok(())
}

fn cases(default: u32) -> Config {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    Config {
        cases: n,
        // Shrinking a GRIB2 file is slow and the regressions are kept by hand (below and in
        // hostile_inputs.rs), not in proptest-regressions files.
        max_shrink_iters: 2000,
        failure_persistence: None,
        ..Config::default()
    }
}

// ---- mutations ---------------------------------------------------------------------------

/// Text a hostile user (or a broken editor) puts into a file.
const TOKENS: [&str; 30] = [
    "nan",
    "inf",
    "-inf",
    "NaN",
    "-1",
    "-0.0",
    "0",
    "1e309",
    "-1e309",
    "1e-320",
    "99999999999999999999999",
    "\"",
    "'",
    "[",
    "]",
    "{",
    "}",
    "\n",
    "=",
    ",",
    ":",
    "[[",
    "\u{feff}",
    "é",
    "😀",
    "null",
    "true",
    "\\",
    "#",
    "\0",
];

#[derive(Clone, Debug)]
enum Mutation {
    Flip {
        pos: usize,
        bit: u8,
    },
    Set {
        pos: usize,
        byte: u8,
    },
    Insert {
        pos: usize,
        bytes: Vec<u8>,
    },
    Delete {
        pos: usize,
        len: usize,
    },
    Token {
        pos: usize,
        token: usize,
        replace: usize,
    },
    Truncate {
        pos: usize,
    },
    /// Copies a slice of the input elsewhere (duplicates keys, features, GRIB2 sections).
    Duplicate {
        from: usize,
        len: usize,
        to: usize,
    },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<usize>(), 0u8..8).prop_map(|(pos, bit)| Mutation::Flip { pos, bit }),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(pos, byte)| Mutation::Set { pos, byte }),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(pos, bytes)| Mutation::Insert { pos, bytes }),
        1 => (any::<usize>(), 1usize..64).prop_map(|(pos, len)| Mutation::Delete { pos, len }),
        4 => (any::<usize>(), 0..TOKENS.len(), 0usize..12)
            .prop_map(|(pos, token, replace)| Mutation::Token { pos, token, replace }),
        1 => any::<usize>().prop_map(|pos| Mutation::Truncate { pos }),
        1 => (any::<usize>(), 1usize..200, any::<usize>())
            .prop_map(|(from, len, to)| Mutation::Duplicate { from, len, to }),
    ]
}

fn apply(base: &[u8], muts: &[Mutation]) -> Vec<u8> {
    let mut b = base.to_vec();
    for m in muts {
        let n = b.len();
        let at = |p: usize| if n == 0 { 0 } else { p % (n + 1) };
        match m {
            Mutation::Flip { pos, bit } => {
                if n > 0 {
                    b[pos % n] ^= 1 << bit;
                }
            }
            Mutation::Set { pos, byte } => {
                if n > 0 {
                    b[pos % n] = *byte;
                }
            }
            Mutation::Insert { pos, bytes } => {
                let p = at(*pos);
                b.splice(p..p, bytes.iter().copied());
            }
            Mutation::Delete { pos, len } => {
                let p = at(*pos);
                let e = (p + len).min(n);
                b.drain(p..e);
            }
            Mutation::Token {
                pos,
                token,
                replace,
            } => {
                let p = at(*pos);
                let e = (p + replace).min(n);
                b.splice(p..e, TOKENS[*token].bytes());
            }
            Mutation::Truncate { pos } => b.truncate(at(*pos)),
            Mutation::Duplicate { from, len, to } => {
                let f = at(*from);
                let e = (f + len).min(n);
                let piece: Vec<u8> = b[f..e].to_vec();
                let t = at(*to);
                b.splice(t..t, piece);
            }
        }
    }
    b
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    prop::collection::vec(mutation(), 1..6)
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

// ---- valid seeds -------------------------------------------------------------------------

const PLAN: &str = include_str!("../templates/flight.toml");
const STANDARD_PLAN: &str = include_str!("hostile/standard.toml");
const ZONES: &str = include_str!("hostile/zones.geojson");
const OPENAIR: &str = include_str!("hostile/airspace.txt");
const SOUNDING: &str = include_str!("hostile/sounding.csv");
const TEMPLATE: &str = include_str!("../templates/report.toml");
const MANIFEST: &str = include_str!("hostile/manifest.json");
const FAA: &str = include_str!("hostile/faa_adds.geojson");

/// A small valid GFS-like run: 4 × 3 grid, 4 levels, 2 forecast hours, terrain.
fn grib_seed() -> Vec<u8> {
    let grid = GridSpec {
        ni: 4,
        nj: 3,
        lat_first_deg: 40.0,
        lon_first_deg: 282.0,
        dlat_deg: -0.5,
        dlon_deg: 0.5,
    };
    let run = Utc.with_ymd_and_hms(2026, 5, 1, 12, 0, 0).unwrap();
    let levels = [100_000.0, 50_000.0, 10_000.0, 1_000.0];
    standard_atmosphere_run(run, &grid, &[0, 3], &levels, 10.0, -3.0)
        .unwrap()
        .bytes()
        .to_vec()
}

fn grib_crop() -> CropRegion {
    CropRegion::around_launch(39.5, -77.5, 1_777_644_000.0, 3.0 * 3600.0)
}

// ---- the entry points --------------------------------------------------------------------

fn plan(bytes: &[u8]) -> std::result::Result<(), TestCaseError> {
    let t = text(bytes);
    no_panic("hostile_plan.toml", || {
        FlightPlan::parse(&t, Path::new("hostile_plan.toml"))
    })
}

fn zones(bytes: &[u8]) -> std::result::Result<(), TestCaseError> {
    let t = text(bytes);
    no_panic("hostile_zones.geojson", || {
        ZoneSet::from_geojson_str(&t, "hostile_zones.geojson")
    })
}

fn import(bytes: &[u8], format: ImportFormat) -> std::result::Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("hostile_import.txt");
    std::fs::write(&path, bytes).unwrap();
    let name = path.display().to_string();
    no_panic(&name, || habrisk::geofence::import(format, &path))?;
    // What an import writes must load (or be refused) cleanly too.
    if let Ok(json) = habrisk::geofence::import(format, &path) {
        no_panic("imported.geojson", || {
            ZoneSet::from_geojson_str(&json, "imported.geojson")
        })?;
    }
    Ok(())
}

fn sounding(bytes: &[u8]) -> std::result::Result<(), TestCaseError> {
    let t = text(bytes);
    no_panic("hostile_sounding.csv", || {
        Sounding::parse(&t, "hostile_sounding.csv", 0.0)
    })
}

fn template(bytes: &[u8]) -> std::result::Result<(), TestCaseError> {
    let t = text(bytes);
    no_panic("hostile_report.toml", || {
        TemplateTexts::parse(&t, "hostile_report.toml")
    })
}

fn manifest(bytes: &[u8]) -> std::result::Result<(), TestCaseError> {
    let t = text(bytes);
    no_panic("hostile_manifest.json", || {
        Manifest::parse(&t, "hostile_manifest.json")
    })
}

fn grib(bytes: &[u8]) -> std::result::Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let path: PathBuf = dir.path().join("hostile.grib2");
    std::fs::write(&path, bytes).unwrap();
    let name = path.display().to_string();
    let paths = [path.clone()];
    no_panic(&name, || load_gfs(&paths, None, None))?;
    no_panic(&name, || load_gfs(&paths, Some(&grib_crop()), None))?;
    no_panic(&name, || weather_info(&paths))?;
    no_panic(&name, || read_fields(&path))?;
    Ok(())
}

// ---- properties --------------------------------------------------------------------------

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn plan_survives_mutation(m in mutations()) {
        plan(&apply(PLAN.as_bytes(), &m))?;
        plan(&apply(STANDARD_PLAN.as_bytes(), &m))?;
    }

    #[test]
    fn plan_survives_random_bytes(b in prop::collection::vec(any::<u8>(), 0..512)) {
        plan(&b)?;
    }

    #[test]
    fn zones_survive_mutation(m in mutations()) {
        zones(&apply(ZONES.as_bytes(), &m))?;
    }

    #[test]
    fn zones_survive_random_bytes(b in prop::collection::vec(any::<u8>(), 0..512)) {
        zones(&b)?;
    }

    #[test]
    fn openair_survives_mutation(m in mutations()) {
        import(&apply(OPENAIR.as_bytes(), &m), ImportFormat::OpenAir)?;
    }

    #[test]
    fn openair_survives_random_bytes(b in prop::collection::vec(any::<u8>(), 0..512)) {
        import(&b, ImportFormat::OpenAir)?;
    }

    #[test]
    fn faa_survives_mutation(m in mutations()) {
        import(&apply(FAA.as_bytes(), &m), ImportFormat::Faa)?;
    }

    #[test]
    fn sounding_survives_mutation(m in mutations()) {
        sounding(&apply(SOUNDING.as_bytes(), &m))?;
    }

    #[test]
    fn sounding_survives_random_bytes(b in prop::collection::vec(any::<u8>(), 0..512)) {
        sounding(&b)?;
    }

    #[test]
    fn template_survives_mutation(m in mutations()) {
        template(&apply(TEMPLATE.as_bytes(), &m))?;
    }

    #[test]
    fn manifest_survives_mutation(m in mutations()) {
        manifest(&apply(MANIFEST.as_bytes(), &m))?;
    }

    #[test]
    fn grib_survives_mutation(m in mutations()) {
        grib(&apply(&grib_seed(), &m))?;
    }

    #[test]
    fn grib_survives_random_bytes(b in prop::collection::vec(any::<u8>(), 0..1024)) {
        grib(&b)?;
        // Past the magic: random bytes behind a plausible indicator section.
        let mut g = b"GRIB\0\0\0\x02".to_vec();
        g.extend_from_slice(&((16 + b.len()) as u64).to_be_bytes());
        g.extend_from_slice(&b);
        grib(&g)?;
    }
}

/// The seeds themselves are valid: the mutations start from inputs every parser accepts.
#[test]
fn the_seeds_are_valid() {
    FlightPlan::parse(PLAN, Path::new("plan.toml")).unwrap();
    FlightPlan::parse(STANDARD_PLAN, Path::new("plan.toml")).unwrap();
    assert_eq!(
        ZoneSet::from_geojson_str(ZONES, "z").unwrap().zones.len(),
        3
    );
    Sounding::parse(SOUNDING, "s.csv", 0.0).unwrap();
    TemplateTexts::parse(TEMPLATE, "t.toml").unwrap();
    Manifest::parse(MANIFEST, "m.json").unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (name, body, format) in [
        ("a.txt", OPENAIR, ImportFormat::OpenAir),
        ("f.geojson", FAA, ImportFormat::Faa),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, body).unwrap();
        let json = habrisk::geofence::import(format, &p).unwrap();
        assert!(
            !ZoneSet::from_geojson_str(&json, name)
                .unwrap()
                .zones
                .is_empty()
        );
    }
    let p = dir.path().join("g.grib2");
    std::fs::write(&p, grib_seed()).unwrap();
    load_gfs(std::slice::from_ref(&p), None, None).unwrap();
    load_gfs(&[p], Some(&grib_crop()), None).unwrap();
}

/// Found by cargo-fuzz (target `grib`, crash-15ddcac4…, input `77 79 c8`): one byte XORed with
/// 0xC8 at offset 0x7779 mod the file length of the fuzz target's seed turns a field into
/// run-length packing (template 5.200) whose parameters overflowed a shift inside the `grib`
/// crate. Replayed here on the fuzz target's seed: every single-byte XOR with 0xC8 of the
/// packing sections must be refused without a panic.
#[test]
fn grib_fuzz_crasher_run_length_shift_overflow() {
    let grid = GridSpec {
        ni: 4,
        nj: 3,
        lat_first_deg: 40.0,
        lon_first_deg: 282.0,
        dlat_deg: -0.5,
        dlon_deg: 0.5,
    };
    let run = Utc.with_ymd_and_hms(2026, 5, 1, 12, 0, 0).unwrap();
    let seed = standard_atmosphere_run(
        run,
        &grid,
        &[0, 3],
        &[100_000.0, 50_000.0, 1_000.0],
        10.0,
        -3.0,
    )
    .unwrap()
    .bytes()
    .to_vec();
    let at = 0x7779 % seed.len();
    let mut b = seed.clone();
    b[at] ^= 0xC8;
    grib(&b).unwrap();
    for at in 0..seed.len().min(400) {
        let mut b = seed.clone();
        b[at] ^= 0xC8;
        grib(&b).unwrap();
    }
}
