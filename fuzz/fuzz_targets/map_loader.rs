//! Fuzzes the map and config loaders: any bytes give a value or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let rr = hybridnav::config::Config::default().robot.body_radius;
        if let Ok(map) = hybridnav::scenario::Map::from_ron_str(text, "fuzz.ron", rr) {
            assert!(map.validate(rr).is_ok());
        }
        let _ = hybridnav::config::Config::from_ron_str(text, "fuzz.ron");
    }
});
