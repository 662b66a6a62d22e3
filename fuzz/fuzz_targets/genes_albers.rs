//! Gene vectors fed to the `albers` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_albers::species_module(), data);
});
