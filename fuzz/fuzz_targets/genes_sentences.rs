//! Gene vectors fed to the `sentences` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_sentences::species_module(), data);
});
