//! Gene vectors fed to the `sine` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_sine::species_module(), data);
});
