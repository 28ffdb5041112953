//! `habrisk weather fetch`, `--fetch` and multi-file `--weather` against an HTTP server the tests
//! start on 127.0.0.1 ([`fetch_server`]), serving GRIB2 fixtures the project's writer makes and
//! their wgrib2-style `.idx`, in both layouts (NOMADS grib filter and object store), with every
//! fault of issue 13. Nothing here talks to anything but 127.0.0.1.

mod fetch_server;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use fetch_server::*;

#[test]
fn object_store_fetch_equals_the_fixture_and_a_second_fetch_makes_no_request() {
    let s = Server::start();
    let tmp = tempfile::tempdir().unwrap();
    let cache = tmp.path().join("cache").display().to_string();
    let base = s.base();
    let o = habrisk(&fetch_args("aws", &base, &cache), tmp.path(), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let paths: Vec<PathBuf> = String::from_utf8(o.stdout.clone())
        .unwrap()
        .lines()
        .map(PathBuf::from)
        .collect();
    assert_eq!(paths.len(), 3, "{}", text(&o));
    for (p, h) in paths.iter().zip(HOURS) {
        assert!(p.starts_with(&cache), "{}", p.display());
        assert_same_fields(p, h);
        // Smaller than the whole fixture: cropped, and RH left out.
        assert!(std::fs::metadata(p).unwrap().len() < fixture_hour(h).0.len() as u64 / 2);
    }
    // Only the index and the needed byte ranges were asked: never the whole file.
    let log = s.requests();
    assert!(
        log.iter()
            .all(|(t, r, _)| t.ends_with(".idx") || r.is_some()),
        "{log:?}"
    );
    let n = log.len();
    let again = habrisk(&fetch_args("aws", &base, &cache), tmp.path(), &[]);
    assert_eq!(again.status.code(), Some(0), "{}", text(&again));
    assert_eq!(again.stdout, o.stdout);
    assert_eq!(s.requests().len(), n, "a cached request makes no request");
    // weather info says what was fetched.
    let info = habrisk(
        &["weather", "info", &paths[0].display().to_string()],
        tmp.path(),
        &[],
    );
    assert_eq!(info.status.code(), Some(0), "{}", text(&info));
    let out = String::from_utf8_lossy(&info.stdout);
    assert!(
        out.contains("fetched from aws")
            && out.contains("forecast hour 18")
            && out.contains("2026-05-01T18:00:00"),
        "{out}"
    );
}

#[test]
fn nomads_filter_fetch_equals_the_fixture() {
    let s = Server::start();
    let tmp = tempfile::tempdir().unwrap();
    let cache = tmp.path().join("cache").display().to_string();
    let o = habrisk(&fetch_args("nomads", &s.base(), &cache), tmp.path(), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let paths: Vec<&str> = std::str::from_utf8(&o.stdout).unwrap().lines().collect();
    assert_eq!(paths.len(), 3);
    for (p, h) in paths.iter().zip(HOURS) {
        // The filter cuts server side: the file is the server's answer, byte for byte.
        assert_eq!(std::fs::read(p).unwrap(), fixture_hour(h).0);
    }
    let log = s.requests();
    assert_eq!(log.len(), 3);
    let q = &log[0].0;
    assert!(q.starts_with("/cgi-bin/filter_gfs_0p50.pl?dir=%2Fgfs.20260501%2F18%2Fatmos&file=gfs.t18z.pgrb2full.0p50.f018"), "{q}");
    for part in [
        "&var_HGT=on",
        "&var_TMP=on",
        "&var_UGRD=on",
        "&var_VGRD=on",
        "&lev_500_mb=on",
        "&lev_surface=on",
        "&subregion=&toplat=49&bottomlat=30&leftlon=-91&rightlon=-65",
    ] {
        assert!(q.contains(part), "{q} lacks {part}");
    }
}

#[test]
fn nomads_requests_are_spaced_a_second_apart_by_default() {
    let s = Server::start();
    let tmp = tempfile::tempdir().unwrap();
    let cache = tmp.path().join("cache").display().to_string();
    let mut c = Command::new(env!("CARGO_BIN_EXE_habrisk"));
    let o = c
        .args(fetch_args("nomads", &s.base(), &cache))
        .current_dir(tmp.path())
        .env_remove("HABRISK_FETCH_MIN_INTERVAL")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let log = s.requests();
    for w in log.windows(2) {
        assert!(
            w[1].2 - w[0].2 >= Duration::from_millis(950),
            "NOMADS' one request per second"
        );
    }
}

/// The fixture hours written into `d` as `fixture.fHHH.grib2`, their paths.
fn write_fixture_hours(d: &Path) -> Vec<String> {
    HOURS
        .iter()
        .map(|&h| {
            let p = d.join(format!("fixture.f{h:03}.grib2"));
            std::fs::write(&p, fixture_hour(h).0).unwrap();
            p.display().to_string()
        })
        .collect()
}

/// `habrisk assess PLAN --members 40 --out OUT --weather FILES…` in `d`.
fn assess_40_on_files(d: &Path, plan: &str, out: &str, files: &[String]) -> std::process::Output {
    let mut args = vec!["assess", plan, "--members", "40", "--out", out, "--weather"];
    args.extend(files.iter().map(String::as_str));
    habrisk(&args, d, &[])
}

#[test]
fn assess_on_fetched_files_equals_assess_on_the_fixture_and_works_offline() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let fixtures = write_fixture_hours(d);
    let plan = write_plan(d, "builtin = \"midlatitude\"");
    let plan_s = plan.display().to_string();
    let direct = assess_40_on_files(d, &plan_s, "direct", &fixtures);
    assert!(
        matches!(direct.status.code(), Some(0 | 3 | 4)),
        "{}",
        text(&direct)
    );

    let s = Server::start();
    let base = s.base();
    let cache = d.join("cache").display().to_string();
    let fetch = |out: &str| {
        habrisk(
            &[
                "assess",
                &plan_s,
                "--members",
                "40",
                "--out",
                out,
                "--fetch",
                "--run",
                RUN,
                "--source",
                "aws",
                "--base-url",
                &base,
                "--cache",
                &cache,
            ],
            d,
            &[],
        )
    };
    let fetched = fetch("fetched");
    assert_eq!(
        fetched.status.code(),
        direct.status.code(),
        "{}",
        text(&fetched)
    );
    let members = |dir: &str| std::fs::read(d.join(dir).join("members.csv")).unwrap();
    assert_eq!(
        members("fetched"),
        members("direct"),
        "members.csv byte-identical"
    );
    // Provenance: the fetched files and their hashes.
    let manifest = std::fs::read_to_string(d.join("fetched/manifest.json")).unwrap();
    assert!(
        manifest.contains(".aws.grib2") && manifest.matches("sha256").count() >= 3,
        "{manifest}"
    );

    // Offline: the server gone, the cached request still runs.
    drop(s);
    std::thread::sleep(Duration::from_millis(50));
    let offline = fetch("offline");
    assert_eq!(
        offline.status.code(),
        direct.status.code(),
        "{}",
        text(&offline)
    );
    assert_eq!(members("offline"), members("direct"));

    // The plan's own `[weather] fetch` table, the cache from XDG_CACHE_HOME.
    let s = Server::start();
    let xdg = d.join("xdg");
    let plan2 = write_plan(
        d,
        &format!(
            "fetch = {{ run = \"{RUN}\", source = \"aws\", base_url = \"{}\" }}",
            s.base()
        ),
    );
    let o = habrisk(
        &[
            "assess",
            &plan2.display().to_string(),
            "--members",
            "40",
            "--out",
            "planned",
        ],
        d,
        &[("XDG_CACHE_HOME", &xdg.display().to_string())],
    );
    assert_eq!(o.status.code(), direct.status.code(), "{}", text(&o));
    assert_eq!(members("planned"), members("direct"));
    assert!(
        grib_files(&xdg.join("habrisk"))
            .iter()
            .any(|p| p.to_string_lossy().ends_with(".aws.grib2"))
    );
}

#[test]
fn weather_takes_several_files_after_one_flag_in_either_order() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let fixtures = write_fixture_hours(d);
    let plan = write_plan(d, "builtin = \"midlatitude\"")
        .display()
        .to_string();
    let f: Vec<&str> = fixtures.iter().map(String::as_str).collect();
    let after = habrisk(
        &[&["simulate", &plan, "--out", "a", "--weather"][..], &f[..]].concat(),
        d,
        &[],
    );
    assert_eq!(after.status.code(), Some(0), "{}", text(&after));
    let before = habrisk(
        &[
            &["simulate", "--out", "b", "--weather"][..],
            &f[..],
            &[plan.as_str()][..],
        ]
        .concat(),
        d,
        &[],
    );
    assert_eq!(before.status.code(), Some(0), "{}", text(&before));
    let repeated = habrisk(
        &[
            "simulate",
            &plan,
            "--out",
            "c",
            "--weather",
            f[0],
            "--weather",
            f[1],
            "--weather",
            f[2],
        ],
        d,
        &[],
    );
    assert_eq!(repeated.status.code(), Some(0), "{}", text(&repeated));
    let traj = |dir: &str| std::fs::read(d.join(dir).join("trajectory.csv")).unwrap();
    assert_eq!(traj("a"), traj("b"));
    assert_eq!(traj("a"), traj("c"));
    // Not the built-in weather: the GRIB files were read.
    let summary = std::fs::read_to_string(d.join("a/summary.json")).unwrap();
    assert!(!summary.contains("synthetic"), "{summary}");
    // Without a plan at all: a clear error, exit 2.
    let none = habrisk(&[&["simulate", "--weather"][..], &f[..]].concat(), d, &[]);
    assert_eq!(none.status.code(), Some(2), "{}", text(&none));
}

#[test]
fn a_plan_fetch_table_with_an_unknown_key_or_value_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    for table in [
        "fetch = { run = \"latest\", sorce = \"aws\" }",
        "fetch = { run = \"yesterday\" }",
        "fetch = { source = \"ftp\" }",
    ] {
        let plan = write_plan(tmp.path(), table).display().to_string();
        let o = habrisk(
            &["simulate", &plan, "--out", "x", "--cache", "c"],
            tmp.path(),
            &[],
        );
        assert_eq!(o.status.code(), Some(2), "{table}: {}", text(&o));
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("plan.toml"),
            "{}",
            text(&o)
        );
    }
}

#[test]
fn simulate_and_window_fetch_too() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let fixtures = write_fixture_hours(d);
    let plan = write_plan(d, "builtin = \"midlatitude\"")
        .display()
        .to_string();
    let s = Server::start();
    let (base, cache) = (s.base(), d.join("cache").display().to_string());
    let fetch_flags = [
        "--fetch",
        "--run",
        RUN,
        "--source",
        "nomads",
        "--base-url",
        &base,
        "--cache",
        &cache,
    ];
    let f: Vec<&str> = fixtures.iter().map(String::as_str).collect();
    let direct = habrisk(
        &[&["simulate", &plan, "--out", "s1", "--weather"][..], &f[..]].concat(),
        d,
        &[],
    );
    assert_eq!(direct.status.code(), Some(0), "{}", text(&direct));
    let fetched = habrisk(
        &[&["simulate", &plan, "--out", "s2"][..], &fetch_flags[..]].concat(),
        d,
        &[],
    );
    assert_eq!(fetched.status.code(), Some(0), "{}", text(&fetched));
    let traj = |dir: &str| std::fs::read(d.join(dir).join("trajectory.csv")).unwrap();
    assert_eq!(traj("s1"), traj("s2"));
    // One launch slot of a window, fetched the same way.
    let slot = [
        "--from",
        "2026-05-02T14:00:00Z",
        "--to",
        "2026-05-02T14:00:00Z",
        "--every",
        "1h",
        "--members",
        "20",
    ];
    let w1 = habrisk(
        &[
            &["window", &plan, "--out", "w1"][..],
            &slot[..],
            &["--weather"][..],
            &f[..],
        ]
        .concat(),
        d,
        &[],
    );
    let w2 = habrisk(
        &[
            &["window", &plan, "--out", "w2"][..],
            &slot[..],
            &fetch_flags[..],
        ]
        .concat(),
        d,
        &[],
    );
    assert_eq!(
        w1.status.code(),
        w2.status.code(),
        "{}\n{}",
        text(&w1),
        text(&w2)
    );
    let csv = |dir: &str| std::fs::read(d.join(dir).join("window.csv")).unwrap();
    assert_eq!(csv("w1"), csv("w2"));
    // --fetch and --weather together are refused.
    let both = habrisk(
        &[
            &["simulate", &plan, "--out", "s3", "--weather", f[0]][..],
            &fetch_flags[..],
        ]
        .concat(),
        d,
        &[],
    );
    assert_eq!(both.status.code(), Some(2), "{}", text(&both));
}

#[test]
#[ignore = "needs ../shared"]
fn a_real_gfs_crop_keeps_every_value_bit_for_bit() {
    use habrisk::weather::fetch::crop::CropBox;
    // Regional 0.5° GFS around DC (28–48 N, 274–294 E).
    assert_real_crop(
        "grib2/gfs_0p50_2026050118_dc_region.grib2",
        CropBox {
            south_deg: 35.0,
            north_deg: 42.0,
            west_deg: -80.0,
            east_deg: -72.5,
        },
        0.5,
    );
    // Global 2.5° GFS, a box over the 0° meridian (the columns wrap round the globe).
    assert_real_crop(
        "grib2/fixture_gfs2p5_2011100800_f072_uvgt_4lev.grib2",
        CropBox {
            south_deg: 40.0,
            north_deg: 60.0,
            west_deg: -10.0,
            east_deg: 10.0,
        },
        2.5,
    );
}

#[test]
fn gefs_members_are_fetched_from_both_files_of_the_object_store_layout() {
    let s = Server::start();
    let tmp = tempfile::tempdir().unwrap();
    let cache = tmp.path().join("cache").display().to_string();
    let base = s.base();
    let mut args = fetch_args("gcs", &base, &cache);
    args.extend(["--model", "gefs", "--members", "c00,p01"]);
    let o = habrisk(&args, tmp.path(), &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let paths: Vec<&str> = std::str::from_utf8(&o.stdout).unwrap().lines().collect();
    assert_eq!(paths.len(), 6, "{}", text(&o));
    assert!(
        paths[0].contains(".f018.c00.") && paths[5].contains(".f024.p01."),
        "{paths:?}"
    );
    for (k, p) in paths.iter().enumerate() {
        // The a and b files together hold every level of the member's fixture, template 4.1
        // and all (the crop keeps section 4 as it is).
        assert_same_member_fields(Path::new(p), HOURS[k % 3], Some(GEFS_MEMBERS[k / 3].1));
    }
    let log = s.requests();
    assert!(
        log.iter().any(
            |(t, _, _)| t == "/gefs.20260501/18/atmos/pgrb2bp5/gep01.t18z.pgrb2b.0p50.f024.idx"
        )
    );
    // A member the server lacks fails naming it.
    let mut args = fetch_args("gcs", &base, &cache);
    args.extend(["--model", "gefs", "--members", "p02"]);
    let o = habrisk(&args, tmp.path(), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("member p02"),
        "{}",
        text(&o)
    );
}

#[test]
fn an_assessment_flies_the_fetched_gefs_members_from_fetch_to_report() {
    // Issue 14, end to end: fetch the control and p01 (both files of each, object-store
    // layout), assess on them; members alternate c00, p01 (i mod 2), p01's 6 m/s more
    // northward wind lands its members further north, and the summary and report say so.
    let s = Server::start();
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let cache = d.join("cache").display().to_string();
    let base = s.base();
    let mut args = fetch_args("aws", &base, &cache);
    args.extend(["--model", "gefs", "--members", "c00,p01"]);
    let o = habrisk(&args, d, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let files: Vec<String> = std::str::from_utf8(&o.stdout)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(files.len(), 6, "{}", text(&o));
    let plan = write_plan(d, "builtin = \"midlatitude\"");
    let a = assess_40_on_files(d, &plan.display().to_string(), "gefs", &files);
    assert!(matches!(a.status.code(), Some(0 | 3 | 4)), "{}", text(&a));
    let out = d.join("gefs");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["nwp_members"],
        serde_json::json!([0, 1]),
        "{summary}"
    );
    let mut rdr = csv::Reader::from_path(out.join("members.csv")).unwrap();
    let head = rdr.headers().unwrap().clone();
    let col = |name: &str| {
        head.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}: {head:?}"))
    };
    let (member, nwp, lat) = (col("member"), col("nwp_member"), col("end_lat"));
    let mut north = [Vec::new(), Vec::new()];
    for r in rdr.records() {
        let r = r.unwrap();
        let i: u64 = r[member].parse().unwrap();
        let p: usize = r[nwp].parse().unwrap();
        assert_eq!(p as u64, i % 2, "member {i} flies NWP member i mod 2");
        if let Ok(la) = r[lat].parse::<f64>() {
            north[p].push(la);
        }
    }
    let mean = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
    assert_eq!(north[0].len() + north[1].len(), 40);
    // 6 m/s for about two hours aloft: tens of km, far beyond the model's spread.
    assert!(
        mean(&north[1]) > mean(&north[0]) + 0.1,
        "p01 lands north of c00: {} vs {}",
        mean(&north[1]),
        mean(&north[0])
    );
    assert!(out.join("report.pdf").is_file());
}
