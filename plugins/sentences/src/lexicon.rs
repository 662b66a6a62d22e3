//! The closed lexicon: every word the sentences use, with every inflected
//! form spelled out, so no suffix rule can misspell `flies` or `geese`.
//!
//! Lists are grouped by what they may combine with: creatures are subjects
//! (they can sing and sleep), things are objects and companions, places end
//! prepositional phrases. Words were chosen to read naturally in every
//! combination the grammar allows (no stative verbs such as `know`, which
//! sound wrong in the progressive).

use super::{Agreement, Tense};

/// A countable noun.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Noun {
    /// fox
    pub singular: &'static str,
    /// foxes
    pub plural: &'static str,
}

/// A verb and its five forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Verb {
    /// sing (infinitive, and present for all but the third person singular)
    pub base: &'static str,
    /// sings (present, third person singular)
    pub third: &'static str,
    /// sang (simple past)
    pub past: &'static str,
    /// sung (past participle, after have)
    pub participle: &'static str,
    /// singing (present participle, after be)
    pub ing: &'static str,
}

const fn n(singular: &'static str, plural: &'static str) -> Noun {
    Noun { singular, plural }
}

const fn v(
    base: &'static str,
    third: &'static str,
    past: &'static str,
    participle: &'static str,
    ing: &'static str,
) -> Verb {
    Verb {
        base,
        third,
        past,
        participle,
        ing,
    }
}

/// The indefinite article's placeholder in the determiner lists; composition
/// turns it into `a` or `an` from the next word.
pub const ARTICLE: &str = "a";

/// Determiners of singular nouns.
pub const SINGULAR_DETERMINERS: &[&str] =
    &["the", ARTICLE, "this", "that", "every", "my", "our", "one"];

/// Determiners of plural nouns.
pub const PLURAL_DETERMINERS: &[&str] = &[
    "the", "some", "these", "those", "many", "my", "our", "two", "three", "several",
];

/// Subject pronouns of singular number.
pub const SINGULAR_PRONOUNS: &[(&str, Agreement)] = &[
    (
        "I",
        Agreement {
            person: 1,
            plural: false,
        },
    ),
    (
        "you",
        Agreement {
            person: 2,
            plural: false,
        },
    ),
    (
        "he",
        Agreement {
            person: 3,
            plural: false,
        },
    ),
    (
        "she",
        Agreement {
            person: 3,
            plural: false,
        },
    ),
    (
        "it",
        Agreement {
            person: 3,
            plural: false,
        },
    ),
];

/// Subject pronouns of plural number.
pub const PLURAL_PRONOUNS: &[(&str, Agreement)] = &[
    (
        "we",
        Agreement {
            person: 1,
            plural: true,
        },
    ),
    (
        "you",
        Agreement {
            person: 2,
            plural: true,
        },
    ),
    (
        "they",
        Agreement {
            person: 3,
            plural: true,
        },
    ),
];

/// Proper names (third person singular, no determiner).
pub const NAMES: &[&str] = &[
    "Alice", "Omar", "Mei", "Hugo", "Ada", "Kofi", "Lena", "Ravi", "Ingrid", "Tomas",
];

/// Creatures: the subjects.
pub const CREATURES: &[Noun] = &[
    n("fox", "foxes"),
    n("owl", "owls"),
    n("cat", "cats"),
    n("dog", "dogs"),
    n("child", "children"),
    n("sailor", "sailors"),
    n("painter", "painters"),
    n("robot", "robots"),
    n("giraffe", "giraffes"),
    n("elephant", "elephants"),
    n("octopus", "octopuses"),
    n("mouse", "mice"),
    n("goose", "geese"),
    n("wolf", "wolves"),
    n("woman", "women"),
    n("man", "men"),
    n("astronaut", "astronauts"),
    n("inventor", "inventors"),
    n("knight", "knights"),
    n("eagle", "eagles"),
    n("baker", "bakers"),
    n("unicorn", "unicorns"),
];

/// Things: objects of transitive verbs, and companions (`with a kite`).
pub const THINGS: &[Noun] = &[
    n("apple", "apples"),
    n("umbrella", "umbrellas"),
    n("letter", "letters"),
    n("kite", "kites"),
    n("map", "maps"),
    n("song", "songs"),
    n("lantern", "lanterns"),
    n("key", "keys"),
    n("box", "boxes"),
    n("knife", "knives"),
    n("leaf", "leaves"),
    n("story", "stories"),
    n("piano", "pianos"),
    n("hat", "hats"),
    n("egg", "eggs"),
    n("idea", "ideas"),
    n("orange", "oranges"),
    n("book", "books"),
    n("feather", "feathers"),
    n("violin", "violins"),
];

/// Places: the ends of prepositional phrases (always singular).
pub const PLACES: &[Noun] = &[
    n("forest", "forests"),
    n("river", "rivers"),
    n("station", "stations"),
    n("kitchen", "kitchens"),
    n("library", "libraries"),
    n("market", "markets"),
    n("mountain", "mountains"),
    n("island", "islands"),
    n("harbour", "harbours"),
    n("attic", "attics"),
    n("orchard", "orchards"),
    n("garden", "gardens"),
    n("bridge", "bridges"),
];

/// Opinion adjectives (first in English order).
pub const OPINION: &[&str] = &[
    "lovely", "strange", "clever", "gentle", "brave", "curious", "elegant", "honest", "odd",
    "unusual", "ugly", "wise",
];

/// Size adjectives (after opinion).
pub const SIZE: &[&str] = &[
    "tiny", "little", "big", "enormous", "tall", "small", "huge", "immense",
];

/// Colour adjectives (after size).
pub const COLOUR: &[&str] = &[
    "red", "green", "blue", "golden", "silver", "orange", "purple", "grey", "amber", "white",
];

/// Adjectives for objects.
pub const OBJECT_ADJECTIVES: &[&str] = &[
    "old", "useful", "heavy", "broken", "shiny", "secret", "empty", "ancient", "wooden", "eerie",
];

/// Verbs without an object: creatures do them.
pub const INTRANSITIVE: &[Verb] = &[
    v("sleep", "sleeps", "slept", "slept", "sleeping"),
    v("sing", "sings", "sang", "sung", "singing"),
    v("dance", "dances", "danced", "danced", "dancing"),
    v("laugh", "laughs", "laughed", "laughed", "laughing"),
    v("wait", "waits", "waited", "waited", "waiting"),
    v("swim", "swims", "swam", "swum", "swimming"),
    v("run", "runs", "ran", "run", "running"),
    v("fly", "flies", "flew", "flown", "flying"),
    v("dream", "dreams", "dreamed", "dreamed", "dreaming"),
    v("wander", "wanders", "wandered", "wandered", "wandering"),
    v(
        "whisper",
        "whispers",
        "whispered",
        "whispered",
        "whispering",
    ),
    v("hide", "hides", "hid", "hidden", "hiding"),
    v("sit", "sits", "sat", "sat", "sitting"),
    v("cry", "cries", "cried", "cried", "crying"),
    v("rest", "rests", "rested", "rested", "resting"),
    v("arrive", "arrives", "arrived", "arrived", "arriving"),
];

/// Verbs with an object.
pub const TRANSITIVE: &[Verb] = &[
    v("chase", "chases", "chased", "chased", "chasing"),
    v("watch", "watches", "watched", "watched", "watching"),
    v("find", "finds", "found", "found", "finding"),
    v("carry", "carries", "carried", "carried", "carrying"),
    v("paint", "paints", "painted", "painted", "painting"),
    v("draw", "draws", "drew", "drawn", "drawing"),
    v("read", "reads", "read", "read", "reading"),
    v("build", "builds", "built", "built", "building"),
    v("catch", "catches", "caught", "caught", "catching"),
    v("write", "writes", "wrote", "written", "writing"),
    v("hold", "holds", "held", "held", "holding"),
    v("open", "opens", "opened", "opened", "opening"),
    v("follow", "follows", "followed", "followed", "following"),
    v("sell", "sells", "sold", "sold", "selling"),
    v("bring", "brings", "brought", "brought", "bringing"),
    v("hide", "hides", "hid", "hidden", "hiding"),
];

/// Manner adverbs (after the verb phrase).
pub const MANNER: &[&str] = &[
    "quietly",
    "happily",
    "slowly",
    "eagerly",
    "carefully",
    "bravely",
    "gracefully",
    "loudly",
    "patiently",
    "secretly",
];

/// Prepositions of place.
pub const PLACE_PREPOSITIONS: &[&str] = &[
    "in", "near", "behind", "beside", "under", "above", "beyond", "inside", "outside",
];

/// Prepositions of a subject's phrase, and whether their noun is a
/// companion thing (`with a kite`) or else a place (`from the harbour`).
pub const MODIFIER_PREPOSITIONS: &[(&str, bool)] = &[
    ("with", true),
    ("without", true),
    ("from", false),
    ("near", false),
    ("beside", false),
];

/// A conjunction joining the second clause.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Conjunction {
    /// `, and` / `, but` / `, so`: an independent clause after a comma.
    Coordinating(&'static str),
    /// `because` / `while` ...: a subordinate clause, and whether it is a
    /// time clause (which takes the present after a future main clause).
    Subordinating((&'static str, bool)),
}

/// Subordinating conjunctions, and whether each opens a time clause.
pub const SUBORDINATING: &[(&str, bool)] = &[
    ("because", false),
    ("although", false),
    ("when", true),
    ("while", true),
    ("before", true),
    ("after", true),
];

/// Subordinating conjunctions that do not open a time clause.
pub const REASONS: &[(&str, bool)] = &[("because", false), ("although", false)];

/// Every conjunction the second clause may start with.
pub const CONJUNCTIONS: &[Conjunction] = &[
    Conjunction::Coordinating("and"),
    Conjunction::Coordinating("but"),
    Conjunction::Coordinating("so"),
    Conjunction::Subordinating(("because", false)),
    Conjunction::Subordinating(("although", false)),
    Conjunction::Subordinating(("when", true)),
    Conjunction::Subordinating(("while", true)),
    Conjunction::Subordinating(("before", true)),
    Conjunction::Subordinating(("after", true)),
];

/// Time adverbs that fit a tense (fronted with a comma in statements, last
/// in questions). Present-tense ones also fit the present perfect, which
/// refuses a finished time like `yesterday`.
pub fn time_adverbs(tense: Tense) -> &'static [&'static str] {
    match tense {
        Tense::Past => &["yesterday", "last night", "long ago", "that evening"],
        Tense::Present => &["today", "now", "at last"],
        Tense::Future => &["tomorrow", "soon", "next week", "one day"],
    }
}
