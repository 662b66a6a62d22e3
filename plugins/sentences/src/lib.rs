//! # Sentences
//!
//! Random, grammatically correct English sentences, the thesis' only
//! non-graphical behavior object: the genes choose the grammatical structure
//! (statement, question or exclamation; tense and aspect; negation; a fronted
//! or final time adverb; pronoun, name or noun phrase subjects with up to
//! three adjectives in English order, a prepositional phrase or a relative
//! clause; intransitive or transitive verbs; a manner adverb; a place; a
//! second, coordinated or subordinate clause) and every word.
//!
//! The sentence is composed once, at build, from the genes alone, so the same
//! genes always say the same thing whatever the seed: evolution selects
//! sentences, not luck. The seed only sets the rhythm with which the words
//! appear, one by one, like someone typing; after that the sentence stays.
//!
//! Grammar is guaranteed by construction rather than checked afterwards:
//! every word comes from a closed lexicon with all its inflected forms
//! spelled out (no suffix rules to get wrong), determiners are picked from
//! lists that agree with the noun's number, the finite verb is chosen from
//! the subject's person and number, time clauses after a future main clause
//! take the present tense, and `a`/`an` is decided from the next word's sound.
//! The tests compose thousands of random genomes and check all of that on the
//! output.
//!
//! One fitness function, `length`, rewards longer, more elaborate sentences.

#![warn(missing_docs)]

use phenotype_api::{
    export_species, Bounds, Declared, Descriptor, DrawList, FitnessInfo, Gene, GeneInfo, Genes,
    Manifest, Phenotype, Rgba, Rng, Species, Term, View,
};

pub mod lexicon;

use lexicon::{Noun, Verb};

/// The picture space of the text view (y up). The text starts at its
/// top-left corner, with a margin; the host wraps it to the window's width.
pub const BOUNDS: Bounds = Bounds::new(-1.0, -1.0, 1.0, 1.0);

/// Where the text's top-left corner sits.
pub const ANCHOR: [f32; 2] = [-0.92, 0.92];

/// Height of the text, in view units: about twelve lines fit the picture.
pub const TEXT_SIZE: f32 = 0.13;

/// Dark ink, readable on the light paper a text window shows.
pub const INK: Rgba = Rgba::rgb(28, 28, 36);

/// The most words this grammar can produce (each fitness value is a share
/// of it). A test composes the longest possible sentence and checks it.
pub const MAX_WORDS: usize = 29;

/// Share of an optional gene's range that means "none", so that about half
/// of random sentences have each optional part.
const NONE_SHARE: f32 = 0.5;

/// Seconds before each word appears: a base delay plus a delay per letter,
/// times a random factor from the seed (see [`REVEAL_JITTER`]).
const REVEAL_BASE: f32 = 0.06;
const REVEAL_PER_LETTER: f32 = 0.015;
/// The random factor on each word's delay lies in `1 ± REVEAL_JITTER`.
const REVEAL_JITTER: f32 = 0.3;

/// Every gene, fitness term and behaviour descriptor of the species, by
/// name: each is declared once, in [`SLOTS`], and the manifest lists them
/// in that order, so a handle is its slot.
pub struct Slots {
    /// Statement, question or exclamation.
    pub kind: Gene<usize>,
    /// Past, present or future.
    pub tense: Gene<usize>,
    /// Simple, progressive or perfect.
    pub aspect: Gene<usize>,
    /// Affirmative or negative main clause.
    pub negation: Gene<bool>,
    /// Time adverb (none or one matching the tense).
    pub time: Gene<f32>,
    /// Subject: pronoun, name or noun phrase.
    pub subject_form: Gene<usize>,
    /// Subject singular or plural.
    pub subject_number: Gene<usize>,
    /// Which pronoun, when the subject is one.
    pub pronoun: Gene<f32>,
    /// Which name, when the subject is one.
    pub name: Gene<usize>,
    /// The subject's determiner.
    pub determiner: Gene<f32>,
    /// Opinion adjective (none or one).
    pub opinion: Gene<f32>,
    /// Size adjective (none or one).
    pub size: Gene<f32>,
    /// Colour adjective (none or one).
    pub colour: Gene<f32>,
    /// The subject's noun.
    pub noun: Gene<usize>,
    /// The subject's modifier: none, a prepositional phrase or a relative clause.
    pub modifier: Gene<usize>,
    /// Preposition of the subject's prepositional phrase.
    pub modifier_preposition: Gene<usize>,
    /// Noun of the subject's prepositional phrase.
    pub modifier_noun: Gene<f32>,
    /// Verb of the subject's relative clause.
    pub relative_verb: Gene<usize>,
    /// Intransitive or transitive main verb.
    pub frame: Gene<usize>,
    /// The main verb.
    pub verb: Gene<usize>,
    /// Object singular or plural.
    pub object_number: Gene<usize>,
    /// The object's determiner.
    pub object_determiner: Gene<f32>,
    /// The object's adjective (none or one).
    pub object_adjective: Gene<f32>,
    /// The object's noun.
    pub object_noun: Gene<usize>,
    /// Manner adverb (none or one).
    pub adverb: Gene<f32>,
    /// Place preposition (none or one).
    pub place: Gene<f32>,
    /// The place's determiner.
    pub place_determiner: Gene<usize>,
    /// The place's noun.
    pub place_noun: Gene<usize>,
    /// Conjunction of a second clause (none or one).
    pub conjunction: Gene<f32>,
    /// Second clause's subject: pronoun or noun phrase.
    pub clause_subject: Gene<usize>,
    /// Second clause's subject singular or plural.
    pub clause_number: Gene<usize>,
    /// Second clause's pronoun or noun.
    pub clause_noun: Gene<f32>,
    /// Second clause's determiner.
    pub clause_determiner: Gene<f32>,
    /// Second clause's aspect.
    pub clause_aspect: Gene<usize>,
    /// Second clause's verb: intransitive or transitive.
    pub clause_frame: Gene<usize>,
    /// Second clause's verb.
    pub clause_verb: Gene<usize>,
    /// Second clause's object singular or plural.
    pub clause_object_number: Gene<usize>,
    /// Second clause's object noun.
    pub clause_object_noun: Gene<usize>,
    /// The length reward.
    pub length: Term,
    /// Descriptor `tense`: the main clause's tense (named apart from the
    /// tense gene).
    pub main_tense: Descriptor,
    /// Descriptor `description`: share of the describing words the grammar
    /// allows.
    pub description: Descriptor,
    /// Descriptor `clauses`: number of clauses.
    pub clauses: Descriptor,
}

/// Number of genes.
pub const GENES: usize = 38;

/// The sentence kinds, in the order of the kind gene's choices.
const KINDS: [Kind; 3] = [Kind::Statement, Kind::Question, Kind::Exclamation];
/// The tenses, in the order of the tense gene's choices.
const TENSES: [Tense; 3] = [Tense::Past, Tense::Present, Tense::Future];
/// The aspects, in the order of both aspect genes' choices.
const ASPECTS: [Aspect; 3] = [Aspect::Simple, Aspect::Progressive, Aspect::Perfect];
/// The aspect genes' choice labels, in the order of [`ASPECTS`].
const ASPECT_NAMES: [&str; 3] = ["simple", "progressive", "perfect"];
/// The choices of every singular-or-plural gene (index 1 is plural).
const NUMBERS: [&str; 2] = ["singular", "plural"];
/// The choices of both verb-frame genes (index 1 is transitive).
const FRAMES: [&str; 2] = ["intransitive", "transitive"];

// The verb genes are one choice over both verb lists (the frame gene says
// which list), so the lists must be as long as each other.
const _: () = assert!(lexicon::INTRANSITIVE.len() == lexicon::TRANSITIVE.len());

/// The declarations, in genome (and slot) order: the one place each
/// gene's meaning and range is written (see [`Slots`]).
///
/// Genes that pick from one fixed list are choices labelled with that
/// list's words. Two kinds of gene are not, because no declared kind says
/// what they do, so they are real numbers from 0 to 1 read raw:
///
/// - optional parts (an adjective, an adverb, a second clause): the lower
///   half means none, the upper half picks a word in equal shares;
/// - picks from a list that depends on other genes (a pronoun from the
///   singular or the plural ones, a determiner for the noun's number): the
///   value is a position along whichever list applies.
pub static SLOTS: Declared<Slots> = Declared::new(|d| {
    use lexicon as lx;
    let nouns = |list: &[lexicon::Noun]| list.iter().map(|n| n.singular).collect::<Vec<_>>();
    let verbs = |list: &[lexicon::Verb]| list.iter().map(|v| v.base).collect::<Vec<_>>();
    // "sleep / chase": the intransitive and the transitive verb of one choice.
    let paired: Vec<String> = lx::INTRANSITIVE
        .iter()
        .zip(lx::TRANSITIVE)
        .map(|(i, t)| format!("{} / {}", i.base, t.base))
        .collect();
    let paired: Vec<&str> = paired.iter().map(String::as_str).collect();
    let determiners: Vec<&str> = lx::SINGULAR_DETERMINERS
        .iter()
        .map(|&d| if d == lx::ARTICLE { "a/an" } else { d })
        .collect();
    let prepositions: Vec<&str> = lx::MODIFIER_PREPOSITIONS.iter().map(|p| p.0).collect();
    let choice = GeneInfo::choice;
    let share = |id: &str, label: &str| GeneInfo::real(id, label, 0.0, 1.0);
    Slots {
        kind: d.gene(
            choice("kind", "Kind", &["statement", "question", "exclamation"])
                .doc("Ends with a full stop, a question mark (and inverts) or an exclamation mark")
        ),
        tense: d.gene(
            choice("tense", "Tense", &["past", "present", "future"])
                .doc("When the main clause happens")
        ),
        aspect: d.gene(
            choice("aspect", "Aspect", &ASPECT_NAMES)
                .doc("Simple (sings), progressive (is singing) or perfect (has sung)")
        ),
        negation: d.gene(
            GeneInfo::toggle("negation", "Negation").doc("A negative main clause (does not sing)")
        ),
        time: d.gene(
            share("time", "Time adverb")
                .doc("Lower half none, upper half an adverb matching the tense (yesterday, now, soon)")
        ),
        subject_form: d.gene(
            choice(
                "subject-form",
                "Subject form",
                &["pronoun", "name", "noun phrase", "noun phrase"],
            )
            .doc("What the subject is (a noun phrase half the time)")
        ),
        subject_number: d.gene(
            choice("subject-number", "Subject number", &NUMBERS)
                .doc("Number of a pronoun or noun phrase subject")
        ),
        pronoun: d.gene(
            share("pronoun", "Pronoun").doc(
                "Which pronoun, when the subject is one: a position along I, you, he, she, it, or \
                 along we, you, they when plural",
            )
        ),
        name: d.gene(
            choice("name", "Name", lx::NAMES).doc("Which name, when the subject is one")
        ),
        determiner: d.gene(
            share("determiner", "Determiner").doc(
                "The subject's determiner: a position along the singular ones (the, a, this...) or \
                 the plural ones (the, some, these...)",
            )
        ),
        opinion: d.gene(
            share("opinion", "Opinion adjective")
                .doc("Lower half none, upper half an opinion adjective (clever, strange)")
        ),
        size: d.gene(
            share("size", "Size adjective")
                .doc("Lower half none, upper half a size adjective (tiny, enormous)")
        ),
        colour: d.gene(
            share("colour", "Colour adjective")
                .doc("Lower half none, upper half a colour (red, silver)")
        ),
        noun: d.gene(
            choice("noun", "Noun", &nouns(lx::CREATURES)).doc("The subject's noun")
        ),
        modifier: d.gene(
            choice(
                "modifier",
                "Modifier",
                &["none", "phrase", "relative clause"],
            )
            .doc("What follows the subject's noun: a phrase (with a kite) or a clause (that sings)")
        ),
        modifier_preposition: d.gene(
            choice(
                "modifier-preposition",
                "Modifier preposition",
                &prepositions,
            )
            .doc(
                "Preposition of the subject's phrase (with and without take a thing, the rest a place)",
            )
        ),
        modifier_noun: d.gene(
            share("modifier-noun", "Modifier noun").doc(
                "Noun of the subject's phrase: a position along the things or the places, as the \
                 preposition wants",
            )
        ),
        relative_verb: d.gene(
            choice("relative-verb", "Relative verb", &verbs(lx::INTRANSITIVE))
                .doc("Verb of the subject's relative clause (the next one if it is the main verb)")
        ),
        frame: d.gene(
            choice("frame", "Verb frame", &FRAMES)
                .doc("Whether the main verb takes an object (sleeps, chases a kite)")
        ),
        verb: d.gene(
            choice("verb", "Verb", &paired).doc(
                "The main verb: the first of the pair when intransitive, the second when transitive",
            )
        ),
        object_number: d.gene(
            choice("object-number", "Object number", &NUMBERS).doc("Number of the object")
        ),
        object_determiner: d.gene(
            share("object-determiner", "Object determiner")
                .doc("The object's determiner: a position along the ones for its number")
        ),
        object_adjective: d.gene(
            share("object-adjective", "Object adjective")
                .doc("Lower half none, upper half an adjective for the object (old, shiny)")
        ),
        object_noun: d.gene(
            choice("object-noun", "Object noun", &nouns(lx::THINGS)).doc("The object's noun")
        ),
        adverb: d.gene(
            share("adverb", "Adverb").doc("Lower half none, upper half a manner adverb (quietly)")
        ),
        place: d.gene(
            share("place", "Place")
                .doc("Lower half none, upper half a place preposition (in, under, beyond...)")
        ),
        place_determiner: d.gene(
            choice("place-determiner", "Place determiner", &determiners).doc("The place's determiner")
        ),
        place_noun: d.gene(
            choice("place-noun", "Place noun", &nouns(lx::PLACES)).doc("The place")
        ),
        conjunction: d.gene(
            share("conjunction", "Conjunction").doc(
                "Lower half none, upper half a second clause (and, but, because, while...); a \
                 question or a present perfect swaps one that does not fit for one that does",
            )
        ),
        clause_subject: d.gene(
            choice(
                "clause-subject",
                "Clause subject",
                &["pronoun", "noun phrase"],
            )
            .doc("Second clause's subject")
        ),
        clause_number: d.gene(
            choice("clause-number", "Clause number", &NUMBERS)
                .doc("Number of the second clause's subject")
        ),
        clause_noun: d.gene(
            share("clause-noun", "Clause noun").doc(
                "Second clause's subject word: a position along the pronouns of its number, or the \
                 creatures",
            )
        ),
        clause_determiner: d.gene(
            share("clause-determiner", "Clause determiner")
                .doc("Second clause's determiner: a position along the ones for its number")
        ),
        clause_aspect: d.gene(
            choice("clause-aspect", "Clause aspect", &ASPECT_NAMES)
                .doc("Second clause's aspect (time clauses stay simple)")
        ),
        clause_frame: d.gene(
            choice("clause-frame", "Clause frame", &FRAMES)
                .doc("Whether the second clause's verb takes an object")
        ),
        clause_verb: d.gene(
            choice("clause-verb", "Clause verb", &paired).doc(
                "Second clause's verb: the first of the pair when intransitive, the second when \
                 transitive",
            )
        ),
        clause_object_number: d.gene(
            choice("clause-object-number", "Clause object number", &NUMBERS)
                .doc("Number of the second clause's object")
        ),
        clause_object_noun: d.gene(
            choice(
                "clause-object-noun",
                "Clause object noun",
                &nouns(lx::THINGS),
            )
            .doc("Second clause's object noun")
        ),
        length: d.term(FitnessInfo::reward(
            "length",
            "Length",
            1.0,
            "Words in the sentence over 29, the most this grammar makes (2 words 0.07, 29 words 1)",
        )),
        main_tense: d.descriptor(
            "tense",
            "Tense",
            "When the main clause happens: 0 past, 0.5 present, 1 future",
        ),
        description: d.descriptor(
            "description",
            "Description",
            "Adjectives and adverbs over the most the grammar allows (6): 0 bare, 1 every one",
        ),
        clauses: d.descriptor(
            "clauses",
            "Clauses",
            "Clauses beyond the main one: 0 a simple sentence, 0.5 one more (a relative or a \
             second clause), 1 both",
        ),
    }
});

/// Statement, question or exclamation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Ends with a full stop.
    Statement,
    /// Inverted (`Does the fox sleep?`), ends with a question mark.
    Question,
    /// A statement ending with an exclamation mark.
    Exclamation,
}

/// When the action happens.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tense {
    /// slept, was sleeping, had slept
    Past,
    /// sleeps, is sleeping, has slept
    Present,
    /// will sleep, will be sleeping, will have slept
    Future,
}

/// How the action unfolds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aspect {
    /// sleeps
    Simple,
    /// is sleeping
    Progressive,
    /// has slept
    Perfect,
}

/// What a finite verb agrees with: the subject's person (1 to 3) and number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Agreement {
    /// 1 (I, we), 2 (you) or 3 (everything else).
    pub person: u8,
    /// Plural subject.
    pub plural: bool,
}

impl Agreement {
    /// Third person singular: the one that takes `sleeps`, `is`, `has`, `does`.
    pub fn third_singular(self) -> bool {
        self.person == 3 && !self.plural
    }

    const THIRD_SINGULAR: Self = Self {
        person: 3,
        plural: false,
    };
}

/// The grammatical role of a token, kept so the tests can check grammar on
/// the structure as well as on the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tag {
    /// `a` or `an`.
    Article,
    /// Any other determiner.
    Determiner,
    /// An adjective.
    Adjective,
    /// A common noun, singular or plural.
    Noun {
        /// Plural form.
        plural: bool,
    },
    /// A proper name (third person singular).
    Name,
    /// A subject pronoun.
    Pronoun(Agreement),
    /// A preposition.
    Preposition,
    /// The relative pronoun `that`.
    Relative,
    /// An auxiliary: be, have, do or will.
    Auxiliary,
    /// A main verb form.
    Verb,
    /// `not`.
    Not,
    /// A manner or time adverb.
    Adverb,
    /// A conjunction.
    Conjunction,
    /// A comma (no space before it).
    Comma,
    /// The final punctuation (no space before it).
    End,
}

/// One word (or several fixed words, like `last night`) or punctuation mark.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token {
    /// The text, lower case except names and `I` (the sentence's first
    /// letter is capitalised when rendering).
    pub text: &'static str,
    /// Its role.
    pub tag: Tag,
}

/// A clause's agreement record: its subject, its finite verb and the tense
/// and aspect they were composed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Clause {
    /// Token index of the subject's head (noun, name or pronoun).
    pub subject_head: usize,
    /// Person and number of the subject.
    pub subject: Agreement,
    /// Token index of the finite verb (auxiliary or main verb).
    pub finite: usize,
    /// Token index of the main verb (the finite one in `sings`).
    pub main: usize,
    /// Tense.
    pub tense: Tense,
    /// Aspect.
    pub aspect: Aspect,
    /// Negated (`not` follows the finite auxiliary, or the subject in a question).
    pub negated: bool,
    /// Inverted: the finite auxiliary comes before the subject.
    pub inverted: bool,
    /// The main verb.
    pub verb: Verb,
}

/// A composed sentence: its tokens and the clauses they form.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sentence {
    /// Statement, question or exclamation.
    pub kind: Kind,
    /// Every token, in order, articles resolved.
    pub tokens: Vec<Token>,
    /// The main clause first, then a relative clause and a second clause if
    /// present.
    pub clauses: Vec<Clause>,
}

impl Sentence {
    /// The sentence as text: words separated by single spaces, no space
    /// before punctuation, the first letter capitalised.
    pub fn render(&self) -> String {
        let mut out = String::with_capacity(self.tokens.len() * 8);
        for t in &self.tokens {
            if !out.is_empty() && !matches!(t.tag, Tag::Comma | Tag::End) {
                out.push(' ');
            }
            if out.is_empty() {
                let mut chars = t.text.chars();
                if let Some(first) = chars.next() {
                    out.extend(first.to_uppercase());
                    out.push_str(chars.as_str());
                }
            } else {
                out.push_str(t.text);
            }
        }
        out
    }
}

/// Whether `word` starts with a vowel sound, which takes `an`.
///
/// The first letter decides, with the exceptions English spelling needs:
/// a silent `h` (hour, honest, heir, honour) sounds like a vowel, and a `u`,
/// `eu` or `o` pronounced "you" or "won" (unicorn, useful, euro, one) like a
/// consonant. Only the lexicon's words need to be right; the tests check the
/// lexicon's words that start with those letters.
pub fn starts_with_vowel_sound(word: &str) -> bool {
    let w = word.to_ascii_lowercase();
    const SILENT_H: [&str; 4] = ["hour", "honest", "heir", "honour"];
    const YOU_OR_WON: [&str; 6] = ["uni", "use", "usu", "eu", "one", "once"];
    if SILENT_H.iter().any(|p| w.starts_with(p)) {
        return true;
    }
    if YOU_OR_WON.iter().any(|p| w.starts_with(p)) {
        return false;
    }
    w.starts_with(['a', 'e', 'i', 'o', 'u'])
}

/// The gene (declared as a real number from 0 to 1) as an item of `list`,
/// or `None` over the lower [`NONE_SHARE`] of its range.
fn optional<T: Copy>(genes: &Genes<'_>, gene: Gene<f32>, list: &[T]) -> Option<T> {
    let u = genes.get_unit(gene);
    if u < NONE_SHARE || list.is_empty() {
        return None;
    }
    let k = ((u - NONE_SHARE) / (1.0 - NONE_SHARE) * list.len() as f32) as usize;
    list.get(k.min(list.len() - 1)).copied()
}

/// A choice gene as an item of `list`, the list its choices were
/// declared from (never empty: the lexicon's lists are consts).
fn pick<T: Copy>(genes: &Genes<'_>, gene: Gene<usize>, list: &[T]) -> T {
    list[genes.get(gene).min(list.len() - 1)]
}

/// The gene (declared as a real number from 0 to 1) as an item of `list`,
/// each item an equal share: for genes whose list depends on other genes,
/// which no single declared choice can name.
fn share<T: Copy>(genes: &Genes<'_>, gene: Gene<f32>, list: &[T]) -> T {
    let n = list.len();
    let k = (genes.get_unit(gene) * n as f32).floor() as usize;
    list[k.min(n - 1)]
}

/// The finite and non-finite words of a verb phrase, finite first.
///
/// `inverted` asks for a question's word order, which needs an auxiliary
/// first: plain present and past take `do`/`does`/`did`.
fn verb_chain(
    verb: Verb,
    agr: Agreement,
    tense: Tense,
    aspect: Aspect,
    negated: bool,
    inverted: bool,
) -> Vec<Token> {
    let aux = |text| Token {
        text,
        tag: Tag::Auxiliary,
    };
    let main = |text| Token {
        text,
        tag: Tag::Verb,
    };
    let not = Token {
        text: "not",
        tag: Tag::Not,
    };
    let be = match (tense, agr.person, agr.plural) {
        (Tense::Present, 1, false) => "am",
        (Tense::Present, _, _) if agr.third_singular() => "is",
        (Tense::Present, _, _) => "are",
        (Tense::Past, 1 | 3, false) => "was",
        _ => "were",
    };
    let have = match tense {
        Tense::Past => "had",
        _ if agr.third_singular() => "has",
        _ => "have",
    };
    let mut chain = Vec::with_capacity(4);
    if tense == Tense::Future {
        chain.push(aux("will"));
        if negated {
            chain.push(not);
        }
        match aspect {
            Aspect::Simple => chain.push(main(verb.base)),
            Aspect::Progressive => chain.extend([aux("be"), main(verb.ing)]),
            Aspect::Perfect => chain.extend([aux("have"), main(verb.participle)]),
        }
        return chain;
    }
    let (first, rest) = match aspect {
        Aspect::Progressive => (aux(be), main(verb.ing)),
        Aspect::Perfect => (aux(have), main(verb.participle)),
        Aspect::Simple if negated || inverted => {
            let does = match tense {
                Tense::Past => "did",
                _ if agr.third_singular() => "does",
                _ => "do",
            };
            (aux(does), main(verb.base))
        }
        Aspect::Simple => {
            let form = match tense {
                Tense::Past => verb.past,
                _ if agr.third_singular() => verb.third,
                _ => verb.base,
            };
            return vec![main(form)];
        }
    };
    chain.push(first);
    if negated {
        chain.push(not);
    }
    chain.push(rest);
    chain
}

/// Composes sentences token by token.
struct Composer {
    tokens: Vec<Token>,
    clauses: Vec<Clause>,
}

impl Composer {
    fn push(&mut self, text: &'static str, tag: Tag) -> usize {
        self.tokens.push(Token { text, tag });
        self.tokens.len() - 1
    }

    fn extend(&mut self, tokens: &[Token]) {
        self.tokens.extend_from_slice(tokens);
    }

    /// Determiner, adjectives and noun; returns the noun's token index.
    fn noun_phrase(
        &mut self,
        determiner: Token,
        adjectives: &[&'static str],
        noun: Noun,
        plural: bool,
    ) -> usize {
        self.tokens.push(determiner);
        for &a in adjectives {
            self.push(a, Tag::Adjective);
        }
        let text = if plural { noun.plural } else { noun.singular };
        self.push(text, Tag::Noun { plural })
    }

    /// Sets every `a` to `an` before a vowel sound.
    fn resolve_articles(&mut self) {
        for i in 0..self.tokens.len() {
            if self.tokens[i].tag != Tag::Article {
                continue;
            }
            let vowel = self
                .tokens
                .get(i + 1)
                .is_some_and(|next| starts_with_vowel_sound(next.text));
            self.tokens[i].text = if vowel { "an" } else { "a" };
        }
    }
}

/// A determiner token for a noun of this number, from gene `i` (a share
/// of the singular or the plural determiners).
fn determiner(genes: &Genes<'_>, gene: Gene<f32>, plural: bool) -> Token {
    let list = if plural {
        lexicon::PLURAL_DETERMINERS
    } else {
        lexicon::SINGULAR_DETERMINERS
    };
    determiner_token(share(genes, gene, list))
}

/// The token of a determiner (the article's `a` or `an` is settled later,
/// by `resolve_articles`, once the next word is known).
fn determiner_token(text: &'static str) -> Token {
    let tag = if text == lexicon::ARTICLE {
        Tag::Article
    } else {
        Tag::Determiner
    };
    Token { text, tag }
}

/// Composes the sentence the genes describe. Everything comes from the
/// genes: the same genes always give the same sentence.
pub fn compose(genes: &Genes<'_>) -> Sentence {
    let kind = pick(genes, SLOTS.kind, &KINDS);
    let tense = pick(genes, SLOTS.tense, &TENSES);
    let aspect = pick(genes, SLOTS.aspect, &ASPECTS);
    let negated = genes.get(SLOTS.negation);
    let inverted = kind == Kind::Question;
    let time = optional(genes, SLOTS.time, lexicon::time_adverbs(tense));

    let mut c = Composer {
        tokens: Vec::with_capacity(40),
        clauses: Vec::with_capacity(3),
    };

    // A statement fronts its time adverb with a comma; a question keeps it
    // for the end ("Did the fox sleep yesterday?").
    if let (Some(t), false) = (time, inverted) {
        c.push(t, Tag::Adverb);
        c.push(",", Tag::Comma);
    }

    // The main clause's subject and verb.
    let verb_frame = genes.get(SLOTS.frame);
    let verb = if verb_frame == 0 {
        pick(genes, SLOTS.verb, lexicon::INTRANSITIVE)
    } else {
        pick(genes, SLOTS.verb, lexicon::TRANSITIVE)
    };
    let plural = genes.get(SLOTS.subject_number) == 1;
    let form = genes.get(SLOTS.subject_form);
    let subject = match form {
        0 => {
            let list = if plural {
                lexicon::PLURAL_PRONOUNS
            } else {
                lexicon::SINGULAR_PRONOUNS
            };
            let (text, agr) = share(genes, SLOTS.pronoun, list);
            Subject::Pronoun(text, agr)
        }
        1 => Subject::Name(pick(genes, SLOTS.name, lexicon::NAMES)),
        _ => Subject::Phrase(plural),
    };
    let agr = subject.agreement();
    let chain = verb_chain(verb, agr, tense, aspect, negated, inverted);
    let finite_offset = if inverted {
        c.extend(&chain[..1]);
        c.tokens.len() - 1
    } else {
        0
    };
    let head = match subject {
        Subject::Pronoun(text, agr) => c.push(text, Tag::Pronoun(agr)),
        Subject::Name(text) => c.push(text, Tag::Name),
        Subject::Phrase(plural) => {
            let det = determiner(genes, SLOTS.determiner, plural);
            let adjectives: Vec<&'static str> = [
                optional(genes, SLOTS.opinion, lexicon::OPINION),
                optional(genes, SLOTS.size, lexicon::SIZE),
                optional(genes, SLOTS.colour, lexicon::COLOUR),
            ]
            .into_iter()
            .flatten()
            .collect();
            let noun = pick(genes, SLOTS.noun, lexicon::CREATURES);
            let head = c.noun_phrase(det, &adjectives, noun, plural);
            match genes.get(SLOTS.modifier) {
                1 => {
                    // "with a kite", "from the harbour": companions take an
                    // article, places "the".
                    let (prep, companion) = pick(
                        genes,
                        SLOTS.modifier_preposition,
                        lexicon::MODIFIER_PREPOSITIONS,
                    );
                    c.push(prep, Tag::Preposition);
                    if companion {
                        let noun = share(genes, SLOTS.modifier_noun, lexicon::THINGS);
                        let article = Token {
                            text: lexicon::ARTICLE,
                            tag: Tag::Article,
                        };
                        c.noun_phrase(article, &[], noun, false);
                    } else {
                        let noun = share(genes, SLOTS.modifier_noun, lexicon::PLACES);
                        let the = Token {
                            text: "the",
                            tag: Tag::Determiner,
                        };
                        c.noun_phrase(the, &[], noun, false);
                    }
                }
                2 => {
                    // "that sings": agrees with the head noun, in the main tense.
                    c.push("that", Tag::Relative);
                    // Never the main verb itself ("the owls that sing sing").
                    let list = lexicon::INTRANSITIVE;
                    let mut k = genes.get(SLOTS.relative_verb).min(list.len() - 1);
                    if list[k].base == verb.base {
                        k = (k + 1) % list.len();
                    }
                    let rel = list[k];
                    let rel_agr = Agreement { person: 3, plural };
                    let words = verb_chain(rel, rel_agr, tense, Aspect::Simple, false, false);
                    let finite = c.tokens.len();
                    c.extend(&words);
                    c.clauses.push(Clause {
                        subject_head: head,
                        subject: rel_agr,
                        finite,
                        main: c.tokens.len() - 1,
                        tense,
                        aspect: Aspect::Simple,
                        negated: false,
                        inverted: false,
                        verb: rel,
                    });
                }
                _ => {}
            }
            head
        }
    };
    let finite = if inverted {
        finite_offset
    } else {
        c.tokens.len()
    };
    c.extend(if inverted { &chain[1..] } else { &chain[..] });
    // The main clause goes first in the record.
    c.clauses.insert(
        0,
        Clause {
            subject_head: head,
            subject: agr,
            finite,
            main: c.tokens.len() - 1,
            tense,
            aspect,
            negated,
            inverted,
            verb,
        },
    );

    // The rest of the verb phrase.
    if verb_frame == 1 {
        let plural = genes.get(SLOTS.object_number) == 1;
        let det = determiner(genes, SLOTS.object_determiner, plural);
        let adjective = optional(genes, SLOTS.object_adjective, lexicon::OBJECT_ADJECTIVES);
        let noun = pick(genes, SLOTS.object_noun, lexicon::THINGS);
        c.noun_phrase(det, adjective.as_slice(), noun, plural);
    }
    if let Some(adverb) = optional(genes, SLOTS.adverb, lexicon::MANNER) {
        c.push(adverb, Tag::Adverb);
    }
    if let Some(prep) = optional(genes, SLOTS.place, lexicon::PLACE_PREPOSITIONS) {
        c.push(prep, Tag::Preposition);
        let det = determiner_token(pick(
            genes,
            SLOTS.place_determiner,
            lexicon::SINGULAR_DETERMINERS,
        ));
        let noun = pick(genes, SLOTS.place_noun, lexicon::PLACES);
        c.noun_phrase(det, &[], noun, false);
    }
    if let (Some(t), true) = (time, inverted) {
        c.push(t, Tag::Adverb);
    }

    // A second clause.
    if let Some(conj) = optional(genes, SLOTS.conjunction, lexicon::CONJUNCTIONS) {
        // A question cannot be coordinated with a statement: it takes a
        // subordinate clause instead ("Did the fox sleep because...?"). And
        // "has sung when the owl sleeps" mixes a finished present with a
        // time: a present perfect takes a reason or a concession instead.
        let present_perfect = tense == Tense::Present && aspect == Aspect::Perfect;
        let allowed = if present_perfect {
            lexicon::REASONS
        } else {
            lexicon::SUBORDINATING
        };
        let conj = match conj {
            lexicon::Conjunction::Coordinating(_) if inverted => {
                lexicon::Conjunction::Subordinating(share(genes, SLOTS.conjunction, allowed))
            }
            lexicon::Conjunction::Subordinating((_, true)) if present_perfect => {
                lexicon::Conjunction::Subordinating(share(genes, SLOTS.conjunction, allowed))
            }
            _ => conj,
        };
        let (clause_tense, clause_aspect) = match conj {
            lexicon::Conjunction::Coordinating(text) => {
                c.push(",", Tag::Comma);
                c.push(text, Tag::Conjunction);
                (tense, pick_aspect(genes))
            }
            lexicon::Conjunction::Subordinating((text, temporal)) => {
                c.push(text, Tag::Conjunction);
                if temporal {
                    // Time clauses keep a simple aspect, and after a future
                    // main clause they take the present ("will sleep when
                    // the owl sings").
                    let t = if tense == Tense::Future {
                        Tense::Present
                    } else {
                        tense
                    };
                    (t, Aspect::Simple)
                } else {
                    (tense, pick_aspect(genes))
                }
            }
        };
        let plural = genes.get(SLOTS.clause_number) == 1;
        let (head, agr) = if genes.get(SLOTS.clause_subject) == 0 {
            let list = if plural {
                lexicon::PLURAL_PRONOUNS
            } else {
                lexicon::SINGULAR_PRONOUNS
            };
            let (text, agr) = share(genes, SLOTS.clause_noun, list);
            (c.push(text, Tag::Pronoun(agr)), agr)
        } else {
            let det = determiner(genes, SLOTS.clause_determiner, plural);
            let noun = share(genes, SLOTS.clause_noun, lexicon::CREATURES);
            let head = c.noun_phrase(det, &[], noun, plural);
            (head, Agreement { person: 3, plural })
        };
        let transitive = genes.get(SLOTS.clause_frame) == 1;
        let verb = if transitive {
            pick(genes, SLOTS.clause_verb, lexicon::TRANSITIVE)
        } else {
            pick(genes, SLOTS.clause_verb, lexicon::INTRANSITIVE)
        };
        let finite = c.tokens.len();
        let words = verb_chain(verb, agr, clause_tense, clause_aspect, false, false);
        c.extend(&words);
        c.clauses.push(Clause {
            subject_head: head,
            subject: agr,
            finite,
            main: c.tokens.len() - 1,
            tense: clause_tense,
            aspect: clause_aspect,
            negated: false,
            inverted: false,
            verb,
        });
        if transitive {
            let plural = genes.get(SLOTS.clause_object_number) == 1;
            let noun = pick(genes, SLOTS.clause_object_noun, lexicon::THINGS);
            let the = Token {
                text: "the",
                tag: Tag::Determiner,
            };
            c.noun_phrase(the, &[], noun, plural);
        }
    }

    let end = match kind {
        Kind::Statement => ".",
        Kind::Question => "?",
        Kind::Exclamation => "!",
    };
    c.push(end, Tag::End);
    c.resolve_articles();
    Sentence {
        kind,
        tokens: c.tokens,
        clauses: c.clauses,
    }
}

/// The second clause's aspect gene.
fn pick_aspect(genes: &Genes<'_>) -> Aspect {
    pick(genes, SLOTS.clause_aspect, &ASPECTS)
}

/// The main clause's subject before it is written out.
#[derive(Debug, Clone, Copy)]
enum Subject {
    Pronoun(&'static str, Agreement),
    Name(&'static str),
    Phrase(bool),
}

impl Subject {
    fn agreement(self) -> Agreement {
        match self {
            Self::Pronoun(_, agr) => agr,
            Self::Name(_) => Agreement::THIRD_SINGULAR,
            Self::Phrase(plural) => Agreement { person: 3, plural },
        }
    }
}

// The behaviour descriptors ([`Slots::main_tense`], `description` and
// `clauses`).
//
// The sentence is the behaviour (the typing rhythm is only how it is
// shown), so these describe the whole sentence, whatever has appeared so
// far: when it happens, how richly it describes, and how it is built, the
// differences a reader notices first. None is its length, which the
// fitness already rewards.

/// Number of behaviour descriptors.
pub const DESCRIPTORS: usize = 3;

/// The most describing words (adjectives and adverbs) a sentence can have:
/// opinion, size and colour adjectives on the subject, one on the object, a
/// manner adverb and a time adverb. A test checks the longest sentence
/// reaches it.
pub const MAX_DESCRIBING: usize = 6;

/// The most clauses: the main one, a relative clause and a second clause.
pub const MAX_CLAUSES: usize = 3;

/// The descriptors of `sentence`, each in `[0, 1]`: the main clause's tense
/// (past 0, present 0.5, future 1), its adjectives and adverbs over
/// [`MAX_DESCRIBING`], and its clauses beyond the first over the most
/// there can be beyond it (0 simple, 1 a relative and a second clause).
pub fn describe(sentence: &Sentence) -> [f32; DESCRIPTORS] {
    let tense = match sentence.clauses.first().map(|c| c.tense) {
        Some(Tense::Past) => 0.0,
        Some(Tense::Present) | None => 0.5,
        Some(Tense::Future) => 1.0,
    };
    let describing = sentence
        .tokens
        .iter()
        .filter(|t| matches!(t.tag, Tag::Adjective | Tag::Adverb))
        .count();
    let clauses = sentence.clauses.len().saturating_sub(1);
    let s = &*SLOTS;
    let mut out = [0.0; DESCRIPTORS];
    out[s.main_tense] = tense;
    out[s.description] = describing as f32 / MAX_DESCRIBING as f32;
    out[s.clauses] = clauses as f32 / (MAX_CLAUSES - 1) as f32;
    out.map(|d| d.clamp(0.0, 1.0))
}

/// The sentences species.
pub struct Sentences;

/// A sentence being typed out, word by word, then held.
#[derive(Debug, Clone)]
pub struct SentencePhenotype {
    sentence: Sentence,
    text: String,
    /// Byte offset just after each word (its punctuation included).
    word_ends: Vec<usize>,
    /// When each word appears, seconds; the first at 0.
    reveal_at: Vec<f32>,
    /// Words shown so far (at least one).
    shown: usize,
    time: f32,
    length: f32,
    /// The behaviour descriptors, in slot order, computed once at build.
    descriptors: [f32; DESCRIPTORS],
}

impl SentencePhenotype {
    /// Composes the sentence for `genes`; `seed` sets the typing rhythm.
    pub fn new(genes: &Genes<'_>, seed: u64) -> Self {
        let sentence = compose(genes);
        let text = sentence.render();
        let word_ends: Vec<usize> = text
            .char_indices()
            .filter(|&(_, ch)| ch == ' ')
            .map(|(i, _)| i)
            .chain([text.len()])
            .collect();
        let mut rng = Rng::new(seed);
        let mut at = 0.0;
        let reveal_at = text
            .split(' ')
            .enumerate()
            .map(|(i, word)| {
                if i > 0 {
                    let jitter = rng.range(1.0 - REVEAL_JITTER, 1.0 + REVEAL_JITTER);
                    at += (REVEAL_BASE + REVEAL_PER_LETTER * word.len() as f32) * jitter;
                }
                at
            })
            .collect();
        let words = word_ends.len();
        let descriptors = describe(&sentence);
        Self {
            descriptors,
            sentence,
            text,
            word_ends,
            reveal_at,
            shown: 1,
            time: 0.0,
            length: words as f32 / MAX_WORDS as f32,
        }
    }

    /// The composed sentence.
    pub fn sentence(&self) -> &Sentence {
        &self.sentence
    }

    /// The whole text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The part shown now: whole words, from the start.
    pub fn shown(&self) -> &str {
        let end = self
            .word_ends
            .get(self.shown.saturating_sub(1))
            .copied()
            .unwrap_or(self.text.len());
        self.text.get(..end).unwrap_or(&self.text)
    }

    /// Number of words.
    pub fn words(&self) -> usize {
        self.word_ends.len()
    }

    /// The length fitness: words over [`MAX_WORDS`].
    pub fn length(&self) -> f32 {
        self.length
    }

    /// Seconds until the whole sentence is shown.
    pub fn reveal_time(&self) -> f32 {
        self.reveal_at.last().copied().unwrap_or(0.0)
    }
}

impl Species for Sentences {
    type Phenotype = SentencePhenotype;

    fn manifest() -> Manifest {
        Manifest::new("sentences", "Sentences", "1.0.0")
            .explanation(
                "Random English sentences that are always grammatical: the only behavior objects \
             made of words instead of pictures. The genes choose the structure and every word: \
             statement, question or exclamation; past, present or future; simple, progressive \
             (is singing) or perfect (has sung); negative or not; a time adverb that fits the \
             tense; a pronoun, a name or a noun phrase as the subject, with up to three \
             adjectives in English order (opinion, size, colour), a phrase (with a kite) or a \
             relative clause (that sings); an intransitive or a transitive verb with its \
             object; a manner adverb; a place; and a second clause joined by and, but, so, \
             because, although, when, while, before or after. Optional parts are present when \
             their gene is in the upper half. Grammar comes from construction: every word's \
             forms are spelled out in a closed lexicon, determiners agree with their noun, \
             verbs with their subject, time clauses after a future take the present, and a or \
             an follows the next word's sound. The sentence depends on the genes alone; the \
             seed only sets the typing rhythm with which its words appear. The length fitness \
             rewards longer, more elaborate sentences: the number of words over the most this \
             grammar can make (29), so two-word sentences score 0.07 and the longest 1.",
            )
            .declare(&SLOTS)
            .duration(1.0)
            .view(View::text(BOUNDS))
    }

    fn build(genes: &Genes<'_>, seed: u64) -> Result<SentencePhenotype, String> {
        Ok(SentencePhenotype::new(genes, seed))
    }
}

impl Phenotype for SentencePhenotype {
    fn step(&mut self, dt: f32) {
        self.time += dt;
        while self.shown < self.reveal_at.len() && self.reveal_at[self.shown] <= self.time {
            self.shown += 1;
        }
    }

    fn draw(&self, out: &mut DrawList) {
        // One text primitive: the host wraps it to the window's width.
        out.text_at(ANCHOR, TEXT_SIZE, INK, self.shown());
    }

    fn fitness(&self, terms: &mut [f32]) {
        terms[SLOTS.length] = self.length;
    }

    fn descriptor(&self, out: &mut [f32]) {
        // Already in slot order (see `describe`).
        out.copy_from_slice(&self.descriptors);
    }
}

export_species!(Sentences);

#[cfg(test)]
mod tests;
