//! The sentences, sine biomorph and blinkers species as the real `cet`
//! binary sees them: each plugin passes `cet check-plugin`, and twenty
//! generations of forty raise the mean of every reward term and lower the
//! mean of every penalty term, with the default weights.

use cet_e2e::{check_and_evolve, Sense};

#[test]
fn sentences_evolve_to_say_more() {
    let (_, last) = check_and_evolve(
        "species-sentences",
        "sentences",
        None,
        &[("length", Sense::Reward)],
    );
    // Length is a share of the longest sentence the grammar makes.
    assert!(last[3] <= 1.0, "{last:?}");
}

#[test]
fn sine_curves_evolve_to_be_intricate_and_symmetric() {
    let (_, last) = check_and_evolve(
        "species-sine",
        "sine",
        None,
        &[("intricacy", Sense::Reward), ("symmetry", Sense::Reward)],
    );
    assert!(last[4] <= 1.0, "{last:?}");
}

#[test]
fn blinkers_evolve_to_grab_attention_without_breaking_wcag() {
    check_and_evolve(
        "species-blinkers",
        "blinkers",
        None,
        &[("attention", Sense::Reward), ("flash-rate", Sense::Penalty)],
    );
}
