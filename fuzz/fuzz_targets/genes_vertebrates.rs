//! Gene vectors fed to the `vertebrates` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_vertebrates::species_module(), data);
});
