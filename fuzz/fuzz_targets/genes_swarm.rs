//! Gene vectors fed to the `swarm` species (see species.rs).
#![no_main]

mod species;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    species::run(species_swarm::species_module(), data);
});
