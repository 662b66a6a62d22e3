//! Gene vectors fed to the `figure2d-morph` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_figure2d_morph::species_module(), data);
});
