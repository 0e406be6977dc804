#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| shieldpose_fuzz::harness::total_station_log(data));
