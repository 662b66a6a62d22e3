//! The three world species (bouncing balls, animal microworld, swarm) as
//! the real `cet` binary sees them: each plugin passes `cet check-plugin`,
//! and twenty generations of forty raise the mean of every reward term and
//! lower the mean of every penalty term, with the default weights.

use cet_e2e::{check_and_evolve, Sense};

#[test]
fn balls_evolve_to_jump_higher_and_travel_further() {
    check_and_evolve(
        "species-balls",
        "balls",
        None,
        &[("height", Sense::Reward), ("distance", Sense::Reward)],
    );
}

#[test]
fn turtles_evolve_to_eat_more_and_be_eaten_less() {
    check_and_evolve(
        "species-microworld",
        "microworld",
        None,
        &[("food", Sense::Reward), ("eaten", Sense::Penalty)],
    );
}

#[test]
fn swarms_evolve_to_move_together_and_stay_close() {
    // Short evaluations: a debug build of a 300-bit swarm is slow, and the
    // forces show within a second and a half.
    check_and_evolve(
        "species-swarm",
        "swarm",
        Some("1.5"),
        &[("coherence", Sense::Reward), ("compactness", Sense::Reward)],
    );
}
