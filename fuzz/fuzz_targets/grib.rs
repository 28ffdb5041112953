//! The GRIB2 reader (structure check, the `grib` crate, assembly into a cube). Random bytes
//! rarely get past the first length check, so the input is mostly used as edits of a valid
//! small run written by habrisk's own writer: each 3-byte group (offset high, offset low, value)
//! XORs one byte; a first byte of 0xFF means "use the rest as the raw file".
#![no_main]
use std::sync::OnceLock;

use chrono::{TimeZone, Utc};
use habrisk::weather::grib::{load_gfs, weather_info};
use habrisk::weather::grib_writer::{GridSpec, standard_atmosphere_run};
use libfuzzer_sys::fuzz_target;

fn seed() -> &'static [u8] {
    static SEED: OnceLock<Vec<u8>> = OnceLock::new();
    SEED.get_or_init(|| {
        let grid = GridSpec {
            ni: 4,
            nj: 3,
            lat_first_deg: 40.0,
            lon_first_deg: 282.0,
            dlat_deg: -0.5,
            dlon_deg: 0.5,
        };
        let run = Utc.with_ymd_and_hms(2026, 5, 1, 12, 0, 0).unwrap();
        standard_atmosphere_run(
            run,
            &grid,
            &[0, 3],
            &[100_000.0, 50_000.0, 1_000.0],
            10.0,
            -3.0,
        )
        .unwrap()
        .bytes()
        .to_vec()
    })
}

fuzz_target!(|data: &[u8]| {
    let bytes: Vec<u8> = if data.first() == Some(&0xFF) {
        data[1..].to_vec()
    } else {
        let mut b = seed().to_vec();
        let n = b.len();
        for g in data.chunks_exact(3) {
            let at = (usize::from(g[0]) << 8 | usize::from(g[1])) % n;
            b[at] ^= g[2];
        }
        if data.len() % 3 == 1 {
            b.truncate(usize::from(data[data.len() - 1]) * n / 256);
        }
        b
    };
    let path = std::env::temp_dir().join(format!("habrisk-fuzz-{}.grib2", std::process::id()));
    if std::fs::write(&path, &bytes).is_ok() {
        let paths = [path];
        let _ = load_gfs(&paths, None, None);
        let _ = weather_info(&paths);
    }
});
