//! Gene vectors fed to the `microworld` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_microworld::species_module(), data);
});
