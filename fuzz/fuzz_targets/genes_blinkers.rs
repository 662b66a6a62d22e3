//! Gene vectors fed to the `blinkers` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_blinkers::species_module(), data);
});
