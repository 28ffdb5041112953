//! The flight plan parser (TOML + validation) on arbitrary text.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = habrisk::plan::FlightPlan::parse(&text, std::path::Path::new("fuzz.toml"));
});
