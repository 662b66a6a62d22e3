//! Gene vectors fed to the `balls` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_balls::species_module(), data);
});
