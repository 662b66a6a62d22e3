//! Gene vectors fed to the `tree` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_tree::species_module(), data);
});
