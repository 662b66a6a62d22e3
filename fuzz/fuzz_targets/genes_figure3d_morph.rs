//! Gene vectors fed to the `figure3d-morph` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_figure3d_morph::species_module(), data);
});
