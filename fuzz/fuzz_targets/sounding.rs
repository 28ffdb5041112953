//! The sounding CSV parser on arbitrary text.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = habrisk::weather::sounding::Sounding::parse(&text, "fuzz.csv", 0.0);
});
