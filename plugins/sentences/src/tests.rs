//! The sentences' tests: grammar over thousands of random genomes, exact
//! sentences for hand-built genomes, the length fitness and the typing.

use super::*;
use phenotype_api::{testing, Shape};

/// How many random genomes the grammar check composes.
const RANDOM_SENTENCES: usize = 5000;

/// A gene value that picks item `k` of `n` (the middle of its bucket).
fn choose(k: usize, n: usize) -> f32 {
    (k as f32 + 0.5) / n as f32
}

/// A gene value that picks item `k` of an optional list of `n`.
fn some(k: usize, n: usize) -> f32 {
    NONE_SHARE + (1.0 - NONE_SHARE) * choose(k, n)
}

/// A gene value meaning "none" for an optional gene.
const NONE: f32 = 0.25;

/// The plainest genome: a present simple statement, every option off,
/// subject the pronoun `she`, verb `sleep`.
fn plain() -> Vec<f32> {
    let mut g = vec![0.0; GENES];
    g[SLOTS.kind.index()] = choose(0, 3);
    g[SLOTS.tense.index()] = choose(1, 3);
    g[SLOTS.aspect.index()] = choose(0, 3);
    g[SLOTS.negation.index()] = choose(0, 2);
    g[SLOTS.subject_form.index()] = choose(0, 4);
    g[SLOTS.subject_number.index()] = choose(0, 2);
    g[SLOTS.pronoun.index()] = choose(3, 5);
    g[SLOTS.frame.index()] = choose(0, 2);
    g[SLOTS.verb.index()] = choose(0, lexicon::INTRANSITIVE.len());
    for i in [
        SLOTS.time.index(),
        SLOTS.opinion.index(),
        SLOTS.size.index(),
        SLOTS.colour.index(),
        SLOTS.object_adjective.index(),
        SLOTS.adverb.index(),
        SLOTS.place.index(),
        SLOTS.conjunction.index(),
    ] {
        g[i] = NONE;
    }
    g[SLOTS.modifier.index()] = choose(0, 3);
    g
}

/// The gene table, built once for all the tests' compositions.
fn table() -> &'static [GeneInfo] {
    SLOTS.declarations().genes()
}

fn say(genes: &[f32]) -> String {
    compose(&Genes::new(table(), genes)).render()
}

fn index_of(list: &[&str], item: &str) -> usize {
    list.iter().position(|x| *x == item).unwrap()
}

#[test]
fn manifest_is_valid_and_complete() {
    let m = Sentences::manifest();
    assert_eq!(m.validate(), Ok(()));
    assert_eq!(m.id.as_str(), "sentences");
    assert_eq!(m.view.kind, phenotype_api::ViewKind::TEXT);
    assert_eq!(m.genes.len(), GENES);
    assert!(m.genes.iter().all(|g| !g.doc.is_empty()));
    assert_eq!(
        m.gene_index("clause-object-noun"),
        Some(SLOTS.clause_object_noun.index())
    );
    assert_eq!(m.gene_index("place-noun"), Some(SLOTS.place_noun.index()));
    assert_eq!(m.fitness.len(), 1);
    assert_eq!(m.fitness[0].id.as_str(), "length");
    assert_eq!(m.fitness[0].sense.sign(), Some(1.0));
    assert!(m.explanation.contains("length"));
}

#[test]
fn passes_the_sdk_checks_and_is_deterministic() {
    assert_eq!(testing::check_species::<Sentences>(60, 6.0), Ok(()));
}

#[test]
fn hand_built_genomes_say_exactly_what_they_should() {
    let g = plain();
    assert_eq!(say(&g), "She sleeps.");

    let mut g = plain();
    g[SLOTS.pronoun.index()] = choose(0, 5);
    for (tense, aspect, expected) in [
        (1, 1, "I am sleeping."),
        (1, 2, "I have slept."),
        (0, 1, "I was sleeping."),
        (0, 2, "I had slept."),
        (2, 1, "I will be sleeping."),
        (2, 2, "I will have slept."),
    ] {
        g[SLOTS.tense.index()] = choose(tense, 3);
        g[SLOTS.aspect.index()] = choose(aspect, 3);
        assert_eq!(say(&g), expected);
    }
    g[SLOTS.pronoun.index()] = choose(1, 5);
    g[SLOTS.tense.index()] = choose(0, 3);
    g[SLOTS.aspect.index()] = choose(1, 3);
    assert_eq!(say(&g), "You were sleeping.");

    // A negative past question with a plural noun phrase and an object.
    let mut g = plain();
    g[SLOTS.kind.index()] = choose(1, 3);
    g[SLOTS.tense.index()] = choose(0, 3);
    g[SLOTS.negation.index()] = choose(1, 2);
    g[SLOTS.subject_form.index()] = choose(3, 4);
    g[SLOTS.subject_number.index()] = choose(1, 2);
    g[SLOTS.determiner.index()] = choose(0, lexicon::PLURAL_DETERMINERS.len());
    g[SLOTS.noun.index()] = choose(0, lexicon::CREATURES.len());
    g[SLOTS.frame.index()] = choose(1, 2);
    g[SLOTS.verb.index()] = choose(0, lexicon::TRANSITIVE.len());
    g[SLOTS.object_number.index()] = choose(1, 2);
    g[SLOTS.object_determiner.index()] = choose(0, lexicon::PLURAL_DETERMINERS.len());
    g[SLOTS.object_adjective.index()] = some(0, lexicon::OBJECT_ADJECTIVES.len());
    g[SLOTS.object_noun.index()] = choose(0, lexicon::THINGS.len());
    assert_eq!(say(&g), "Did the foxes not chase the old apples?");

    // A future main clause puts its time clause in the present.
    let mut g = plain();
    g[SLOTS.tense.index()] = choose(2, 3);
    g[SLOTS.time.index()] = some(0, 4);
    g[SLOTS.subject_form.index()] = choose(2, 4);
    g[SLOTS.determiner.index()] = choose(0, lexicon::SINGULAR_DETERMINERS.len());
    g[SLOTS.noun.index()] = choose(0, lexicon::CREATURES.len());
    g[SLOTS.conjunction.index()] = some(5, lexicon::CONJUNCTIONS.len());
    g[SLOTS.clause_subject.index()] = choose(1, 2);
    g[SLOTS.clause_number.index()] = choose(0, 2);
    g[SLOTS.clause_determiner.index()] = choose(0, lexicon::SINGULAR_DETERMINERS.len());
    g[SLOTS.clause_noun.index()] = choose(1, lexicon::CREATURES.len());
    g[SLOTS.clause_aspect.index()] = choose(2, 3);
    g[SLOTS.clause_frame.index()] = choose(0, 2);
    g[SLOTS.clause_verb.index()] = choose(1, lexicon::INTRANSITIVE.len());
    assert_eq!(say(&g), "Tomorrow, the fox will sleep when the owl sings.");
    // ... but a reason clause keeps the future and its aspect.
    g[SLOTS.conjunction.index()] = some(3, lexicon::CONJUNCTIONS.len());
    assert_eq!(
        say(&g),
        "Tomorrow, the fox will sleep because the owl will have sung."
    );
    // A question takes a subordinate clause even when the gene says "and".
    g[SLOTS.kind.index()] = choose(1, 3);
    g[SLOTS.conjunction.index()] = some(0, lexicon::CONJUNCTIONS.len());
    let q = say(&g);
    assert!(q.starts_with("Will the fox sleep tomorrow "), "{q}");
    assert!(!q.contains(", and") && q.ends_with('?'), "{q}");

    // Articles follow the next word's sound, exceptions included.
    let mut g = plain();
    g[SLOTS.kind.index()] = choose(2, 3);
    g[SLOTS.subject_form.index()] = choose(2, 4);
    g[SLOTS.determiner.index()] = choose(1, lexicon::SINGULAR_DETERMINERS.len());
    let unicorn = lexicon::CREATURES
        .iter()
        .position(|n| n.singular == "unicorn")
        .unwrap();
    g[SLOTS.noun.index()] = choose(unicorn, lexicon::CREATURES.len());
    assert_eq!(say(&g), "A unicorn sleeps!");
    let honest = index_of(lexicon::OPINION, "honest");
    g[SLOTS.opinion.index()] = some(honest, lexicon::OPINION.len());
    assert_eq!(say(&g), "An honest unicorn sleeps!");
    g[SLOTS.opinion.index()] = NONE;
    let enormous = index_of(lexicon::SIZE, "enormous");
    g[SLOTS.size.index()] = some(enormous, lexicon::SIZE.len());
    g[SLOTS.colour.index()] = some(index_of(lexicon::COLOUR, "red"), lexicon::COLOUR.len());
    assert_eq!(say(&g), "An enormous red unicorn sleeps!");
    g[SLOTS.modifier.index()] = choose(1, 3);
    g[SLOTS.modifier_preposition.index()] = choose(0, lexicon::MODIFIER_PREPOSITIONS.len());
    let umbrella = lexicon::THINGS
        .iter()
        .position(|n| n.singular == "umbrella")
        .unwrap();
    g[SLOTS.modifier_noun.index()] = choose(umbrella, lexicon::THINGS.len());
    assert_eq!(say(&g), "An enormous red unicorn with an umbrella sleeps!");
    // A relative clause agrees with its head noun.
    g[SLOTS.subject_number.index()] = choose(1, 2);
    g[SLOTS.determiner.index()] = choose(0, lexicon::PLURAL_DETERMINERS.len());
    g[SLOTS.modifier.index()] = choose(2, 3);
    g[SLOTS.relative_verb.index()] = choose(1, lexicon::INTRANSITIVE.len());
    assert_eq!(say(&g), "The enormous red unicorns that sing sleep!");
    g[SLOTS.subject_number.index()] = choose(0, 2);
    g[SLOTS.determiner.index()] = choose(0, lexicon::SINGULAR_DETERMINERS.len());
    assert_eq!(say(&g), "The enormous red unicorn that sings sleeps!");
}

/// What the finite verb of a clause must be, worked out from a table of
/// English agreement rather than from the composer's own code.
fn expected_finite(c: &Clause) -> &'static str {
    let a = c.subject;
    let third = a.person == 3 && !a.plural;
    let first_singular = a.person == 1 && !a.plural;
    let needs_aux = c.negated || c.inverted;
    match (c.tense, c.aspect) {
        (Tense::Future, _) => "will",
        (Tense::Present, Aspect::Progressive) if first_singular => "am",
        (Tense::Present, Aspect::Progressive) if third => "is",
        (Tense::Present, Aspect::Progressive) => "are",
        (Tense::Past, Aspect::Progressive) if first_singular || third => "was",
        (Tense::Past, Aspect::Progressive) => "were",
        (Tense::Present, Aspect::Perfect) if third => "has",
        (Tense::Present, Aspect::Perfect) => "have",
        (Tense::Past, Aspect::Perfect) => "had",
        (Tense::Present, Aspect::Simple) if needs_aux && third => "does",
        (Tense::Present, Aspect::Simple) if needs_aux => "do",
        (Tense::Past, Aspect::Simple) if needs_aux => "did",
        (Tense::Present, Aspect::Simple) if third => c.verb.third,
        (Tense::Present, Aspect::Simple) => c.verb.base,
        (Tense::Past, Aspect::Simple) => c.verb.past,
    }
}

/// Words that take the article against their first letter.
const AN_BEFORE_CONSONANT: &[&str] = &["honest"];
const A_BEFORE_VOWEL: &[&str] = &["unicorn", "useful", "one"];

fn takes_an(word: &str) -> bool {
    let w = word.to_lowercase();
    if AN_BEFORE_CONSONANT.contains(&w.as_str()) {
        return true;
    }
    if A_BEFORE_VOWEL.contains(&w.as_str()) {
        return false;
    }
    w.starts_with(['a', 'e', 'i', 'o', 'u'])
}

/// Every grammatical property the tests check, on one sentence.
fn check_grammar(genes: &[f32]) -> Result<(), String> {
    let s = compose(&Genes::new(table(), genes));
    let text = s.render();
    let fail = |why: &str| Err(format!("{why}: {text:?} from {genes:?}"));

    // Surface: capital, final punctuation matching the kind, spacing.
    if !text.chars().next().is_some_and(char::is_uppercase) {
        return fail("no capital letter");
    }
    let end = match s.kind {
        Kind::Statement => '.',
        Kind::Question => '?',
        Kind::Exclamation => '!',
    };
    if !text.ends_with(end) {
        return fail("wrong final punctuation");
    }
    if text[..text.len() - 1].contains(['.', '?', '!']) {
        return fail("punctuation inside");
    }
    if text.contains("  ") || text.starts_with(' ') || text.ends_with(' ') {
        return fail("stray space");
    }
    if [" ,", " .", " ?", " !", ",,"]
        .iter()
        .any(|p| text.contains(p))
    {
        return fail("space before punctuation");
    }
    if text
        .match_indices(',')
        .any(|(i, _)| !text[i + 1..].starts_with(' '))
    {
        return fail("comma not followed by a space");
    }
    if !text.is_ascii() || text.chars().any(|ch| ch.is_control()) {
        return fail("odd characters");
    }
    let words: Vec<&str> = text.split(' ').collect();
    if words.len() < 2 || words.len() > MAX_WORDS {
        return fail("word count out of range");
    }
    let bare = |w: &str| w.trim_end_matches([',', '.', '?', '!']).to_lowercase();
    for pair in words.windows(2) {
        let (a, b) = (bare(pair[0]), bare(pair[1]));
        if a == b {
            return fail("a doubled word");
        }
        if a == "a" && takes_an(&b) {
            return fail("`a` before a vowel sound");
        }
        if a == "an" && !takes_an(&b) {
            return fail("`an` before a consonant sound");
        }
    }
    // Capitals only at the start, on names and on `I`.
    for (i, w) in words.iter().enumerate().skip(1) {
        let first_upper = w.chars().next().is_some_and(char::is_uppercase);
        let trimmed = w.trim_end_matches([',', '.', '?', '!']);
        let proper = trimmed == "I" || lexicon::NAMES.contains(&trimmed);
        if first_upper && !proper {
            return fail(&format!("capital inside, word {i}"));
        }
    }

    // Structure: agreement in number, person and tense.
    let t = &s.tokens;
    if s.clauses.is_empty() {
        return fail("no clause");
    }
    for (k, c) in s.clauses.iter().enumerate() {
        let head = t[c.subject_head];
        let agr = match head.tag {
            Tag::Noun { plural } => Agreement { person: 3, plural },
            Tag::Name => Agreement {
                person: 3,
                plural: false,
            },
            Tag::Pronoun(a) => a,
            _ => return fail(&format!("clause {k}: subject head is {head:?}")),
        };
        if agr != c.subject {
            return fail(&format!(
                "clause {k}: subject {head:?} recorded as {:?}",
                c.subject
            ));
        }
        let finite = t[c.finite];
        if finite.text != expected_finite(c) {
            return fail(&format!(
                "clause {k}: finite verb `{}`, expected `{}` for {c:?}",
                finite.text,
                expected_finite(c)
            ));
        }
        let past = ["was", "were", "had", "did", c.verb.past];
        let present = [
            "am",
            "is",
            "are",
            "has",
            "have",
            "does",
            "do",
            c.verb.base,
            c.verb.third,
        ];
        let ok_tense = match c.tense {
            Tense::Past => past.contains(&finite.text),
            Tense::Present => {
                (present.contains(&finite.text) && !past.contains(&finite.text))
                    || (finite.text == c.verb.base && c.verb.base == c.verb.past)
            }
            Tense::Future => finite.text == "will",
        };
        if !ok_tense {
            return fail(&format!(
                "clause {k}: `{}` is not {:?}",
                finite.text, c.tense
            ));
        }
        if c.inverted != (c.finite < c.subject_head) {
            return fail(&format!("clause {k}: word order"));
        }
        // The main verb after an auxiliary has the form the auxiliary needs.
        let main = t[c.main];
        let v = c.verb;
        let ok = match (c.aspect, finite.tag) {
            _ if main.tag != Tag::Verb => false,
            (_, Tag::Verb) => c.main == c.finite,
            (Aspect::Progressive, _) => main.text == v.ing,
            (Aspect::Perfect, _) => main.text == v.participle,
            (Aspect::Simple, _) => main.text == v.base,
        };
        if !ok {
            return fail(&format!(
                "clause {k}: main verb `{}` after `{}`",
                main.text, finite.text
            ));
        }
        // Between the finite and the main verb (after the subject phrase in
        // a question) there are exactly the auxiliaries and `not` the tense,
        // aspect and negation call for.
        let middle = usize::from(c.negated)
            + usize::from(c.tense == Tense::Future && c.aspect != Aspect::Simple);
        let aux_or_not = |x: &Token| matches!(x.tag, Tag::Auxiliary | Tag::Not);
        if c.main > c.finite {
            let Some(start) = c.main.checked_sub(middle) else {
                return fail(&format!("clause {k}: verb phrase too short"));
            };
            let before_middle = start.checked_sub(1).map(|i| t[i]);
            let ok = t[start..c.main].iter().all(aux_or_not)
                && if c.inverted {
                    before_middle.is_some_and(|x| !aux_or_not(&x))
                } else {
                    start == c.finite + 1
                };
            if !ok {
                return fail(&format!("clause {k}: the verb phrase's words"));
            }
            // `not` comes first among them exactly when the clause is negated.
            if c.negated != (t[start].tag == Tag::Not) {
                return fail(&format!("clause {k}: negation"));
            }
        } else if c.negated {
            return fail(&format!("clause {k}: negated without an auxiliary"));
        }
    }
    let negations = t.iter().filter(|x| x.tag == Tag::Not).count();
    if negations > 1 || (negations == 1) != s.clauses[0].negated {
        return fail("negation count");
    }
    // Time clauses after a future main clause take the present.
    if let Some(conj) = t.iter().find(|x| x.tag == Tag::Conjunction) {
        let temporal = lexicon::SUBORDINATING
            .iter()
            .any(|&(w, temporal)| w == conj.text && temporal);
        if let Some(last) = s.clauses.last().filter(|_| temporal) {
            if last.tense == Tense::Future || last.aspect != Aspect::Simple {
                return fail("a time clause in the future or not simple");
            }
        }
        let main = s.clauses[0];
        if temporal && main.tense == Tense::Present && main.aspect == Aspect::Perfect {
            return fail("a time clause after a present perfect");
        }
        if s.kind == Kind::Question && ["and", "but", "so"].contains(&conj.text) {
            return fail("a question coordinated with a statement");
        }
    }

    // Determiners agree with their noun's number; adjectives in order.
    const SINGULAR_ONLY: [&str; 6] = ["a", "an", "this", "that", "every", "one"];
    const PLURAL_ONLY: [&str; 7] = ["these", "those", "many", "two", "three", "several", "some"];
    for (i, tok) in t.iter().enumerate() {
        let Tag::Noun { plural } = tok.tag else {
            continue;
        };
        let nouns = lexicon::CREATURES
            .iter()
            .chain(lexicon::THINGS)
            .chain(lexicon::PLACES);
        let form_ok = nouns
            .clone()
            .any(|n| tok.text == if plural { n.plural } else { n.singular });
        if !form_ok {
            return fail(&format!(
                "`{}` is not a {} noun",
                tok.text,
                if plural { "plural" } else { "singular" }
            ));
        }
        let mut j = i;
        let mut adjectives = Vec::new();
        while j > 0 && t[j - 1].tag == Tag::Adjective {
            j -= 1;
            adjectives.push(t[j].text);
        }
        let Some(det) = j.checked_sub(1).map(|d| t[d]) else {
            return fail("a noun without a determiner");
        };
        if !matches!(det.tag, Tag::Determiner | Tag::Article) {
            return fail(&format!("`{}` before a noun phrase", det.text));
        }
        let wrong = if plural {
            SINGULAR_ONLY.contains(&det.text)
        } else {
            PLURAL_ONLY.contains(&det.text)
        };
        if wrong {
            return fail(&format!("`{} {}`", det.text, tok.text));
        }
        adjectives.reverse();
        let rank = |a: &str| {
            [
                lexicon::OPINION,
                lexicon::SIZE,
                lexicon::COLOUR,
                lexicon::OBJECT_ADJECTIVES,
            ]
            .iter()
            .position(|list| list.contains(&a))
            .unwrap_or(9)
        };
        if adjectives.windows(2).any(|w| rank(w[0]) >= rank(w[1])) {
            return fail("adjectives out of English order");
        }
    }
    Ok(())
}

#[test]
fn thousands_of_random_genomes_are_all_grammatical() {
    let mut rng = Rng::new(2024);
    let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES], plain()];
    genomes.extend((0..RANDOM_SENTENCES).map(|_| testing::random_genes(&mut rng, GENES)));
    // Bucket edges, where rounding could pick a neighbour.
    for edge in [0.499_999, 0.5, 0.500_001, 0.333_333, 0.666_667, 0.999_999] {
        genomes.push(vec![edge; GENES]);
    }
    let mut kinds = [0usize; 3];
    let mut longest = 0;
    for g in &genomes {
        if let Err(e) = check_grammar(g) {
            panic!("{e}");
        }
        let s = compose(&Genes::new(table(), g));
        kinds[s.kind as usize] += 1;
        longest = longest.max(s.render().split(' ').count());
    }
    // Random genomes reach every kind and long sentences.
    assert!(kinds.iter().all(|&k| k > RANDOM_SENTENCES / 5), "{kinds:?}");
    assert!(longest >= 24, "{longest}");
}

#[test]
fn random_sentences_vary() {
    let mut rng = Rng::new(3);
    let texts: std::collections::HashSet<String> = (0..500)
        .map(|_| say(&testing::random_genes(&mut rng, GENES)))
        .collect();
    assert!(texts.len() > 495, "{}", texts.len());
}

#[test]
fn the_vowel_rule_knows_the_lexicons_exceptions() {
    assert!(starts_with_vowel_sound("honest"));
    assert!(starts_with_vowel_sound("umbrella"));
    assert!(starts_with_vowel_sound("unusual"));
    assert!(starts_with_vowel_sound("Omar"));
    assert!(!starts_with_vowel_sound("unicorn"));
    assert!(!starts_with_vowel_sound("useful"));
    assert!(!starts_with_vowel_sound("one"));
    assert!(!starts_with_vowel_sound("house"));
    // Every lexicon word after an article agrees with the test's own rule.
    let words = lexicon::CREATURES
        .iter()
        .chain(lexicon::THINGS)
        .chain(lexicon::PLACES)
        .map(|n| n.singular)
        .chain(lexicon::OPINION.iter().copied())
        .chain(lexicon::SIZE.iter().copied())
        .chain(lexicon::COLOUR.iter().copied())
        .chain(lexicon::OBJECT_ADJECTIVES.iter().copied());
    for w in words {
        assert_eq!(starts_with_vowel_sound(w), takes_an(w), "{w}");
    }
}

/// A genome for the longest sentence the grammar makes.
fn longest() -> Vec<f32> {
    let mut g = plain();
    g[SLOTS.tense.index()] = choose(2, 3);
    g[SLOTS.aspect.index()] = choose(2, 3);
    g[SLOTS.negation.index()] = choose(1, 2);
    g[SLOTS.time.index()] = some(2, 4);
    g[SLOTS.subject_form.index()] = choose(3, 4);
    for i in [
        SLOTS.opinion.index(),
        SLOTS.size.index(),
        SLOTS.colour.index(),
        SLOTS.object_adjective.index(),
    ] {
        g[i] = 0.9;
    }
    g[SLOTS.modifier.index()] = choose(1, 3);
    g[SLOTS.frame.index()] = choose(1, 2);
    g[SLOTS.adverb.index()] = 0.9;
    g[SLOTS.place.index()] = 0.9;
    g[SLOTS.conjunction.index()] = some(3, lexicon::CONJUNCTIONS.len());
    g[SLOTS.clause_subject.index()] = choose(1, 2);
    g[SLOTS.clause_aspect.index()] = choose(2, 3);
    g[SLOTS.clause_frame.index()] = choose(1, 2);
    g
}

#[test]
fn length_counts_words_over_the_longest_possible() {
    let short = testing::build::<Sentences>(&plain(), 1);
    assert_eq!(short.text(), "She sleeps.");
    assert_eq!(short.words(), 2);
    assert!((short.length() - 2.0 / 29.0).abs() < 1e-6);
    assert_eq!(testing::fitness(&short, 1), vec![short.length()]);

    let long = testing::build::<Sentences>(&longest(), 1);
    assert_eq!(long.words(), MAX_WORDS, "{}", long.text());
    assert_eq!(long.length(), 1.0);
    assert_eq!(check_grammar(&longest()), Ok(()));

    // Adding parts adds words and fitness, one step at a time.
    let mut g = plain();
    let mut last = testing::build::<Sentences>(&g, 1).length();
    for (i, v) in [
        (SLOTS.adverb.index(), 0.9),
        (SLOTS.place.index(), 0.9),
        (SLOTS.time.index(), 0.9),
        (SLOTS.conjunction.index(), 0.9),
    ] {
        g[i] = v;
        let now = testing::build::<Sentences>(&g, 1).length();
        assert!(now > last, "gene {i}: {last} -> {now}");
        last = now;
    }
}

#[test]
fn words_appear_one_by_one_then_the_sentence_stays() {
    let p0 = testing::build::<Sentences>(&longest(), 5);
    let full = p0.text().to_owned();
    let mut p = p0;
    assert_eq!(p.shown().split(' ').count(), 1);
    let mut seen = 1;
    let mut t = 0.0;
    while t < p.reveal_time() + 0.5 {
        p.step(testing::DT);
        t += testing::DT;
        let shown = p.shown();
        assert!(full.starts_with(shown), "{shown:?}");
        let n = shown.split(' ').count();
        assert!(
            n == seen || n == seen + 1,
            "jumped from {seen} to {n} words"
        );
        assert!(full.len() == shown.len() || full[shown.len()..].starts_with(' '));
        seen = n;
    }
    assert_eq!(p.shown(), full);
    assert!(
        p.reveal_time() > 1.0 && p.reveal_time() < 8.0,
        "{}",
        p.reveal_time()
    );

    // One text primitive, anchored inside the picture, in the ink colour.
    let out = testing::draw(&p);
    assert_eq!(out.commands().len(), 1);
    let c = out.commands()[0];
    assert_eq!(c.shape, Shape::TEXT);
    assert_eq!(out.text_of(&c), Some(full.as_str()));
    let at = out.points_of(&c).unwrap()[0];
    assert!(BOUNDS.contains(at.x, at.y) && BOUNDS.contains(at.x, at.y - c.size));
    assert_eq!(c.color, INK);
}

#[test]
fn the_seed_changes_the_rhythm_never_the_sentence() {
    let g = longest();
    let a = testing::build::<Sentences>(&g, 1);
    let b = testing::build::<Sentences>(&g, 2);
    assert_eq!(a.text(), b.text());
    assert_ne!(a.reveal_time(), b.reveal_time());
    assert_eq!(testing::fitness(&a, 1), testing::fitness(&b, 1));
}

#[test]
fn every_genome_draws_one_finite_text_inside_the_picture() {
    let mut rng = Rng::new(9);
    let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
    genomes.extend((0..200).map(|_| testing::random_genes(&mut rng, GENES)));
    for (k, g) in genomes.iter().enumerate() {
        let mut p = testing::build::<Sentences>(g, k as u64);
        for _ in 0..3 {
            let out = testing::draw(&p);
            assert_eq!(out.commands().len(), 1);
            let c = out.commands()[0];
            assert!(c.size > 0.0 && c.size.is_finite());
            let at = out.points_of(&c).unwrap()[0];
            assert!(at.is_finite() && BOUNDS.contains(at.x, at.y));
            assert!(!out.text_of(&c).unwrap_or("").is_empty());
            testing::run(&mut p, 2.0);
        }
        let f = testing::fitness(&p, 1)[0];
        assert!(f > 0.0 && f <= 1.0, "{f}");
    }
}

#[test]
fn the_gene_table_reads_genes_as_before() {
    // Composition now reads genes through the table. Each choice gene must
    // split its gene into as many equal shares as the list composition
    // picks from, exactly as the old `choice(i, n)` did, and every other
    // gene must read raw as before (from 0 to 1).
    use phenotype_api::GeneKind;
    let m = Sentences::manifest();
    let choices = [
        (SLOTS.kind.index(), 3),
        (SLOTS.tense.index(), 3),
        (SLOTS.aspect.index(), 3),
        (SLOTS.subject_form.index(), 4),
        (SLOTS.subject_number.index(), 2),
        (SLOTS.name.index(), lexicon::NAMES.len()),
        (SLOTS.noun.index(), lexicon::CREATURES.len()),
        (SLOTS.modifier.index(), 3),
        (
            SLOTS.modifier_preposition.index(),
            lexicon::MODIFIER_PREPOSITIONS.len(),
        ),
        (SLOTS.relative_verb.index(), lexicon::INTRANSITIVE.len()),
        (SLOTS.frame.index(), 2),
        (SLOTS.verb.index(), lexicon::INTRANSITIVE.len()),
        (SLOTS.verb.index(), lexicon::TRANSITIVE.len()),
        (SLOTS.object_number.index(), 2),
        (SLOTS.object_noun.index(), lexicon::THINGS.len()),
        (
            SLOTS.place_determiner.index(),
            lexicon::SINGULAR_DETERMINERS.len(),
        ),
        (SLOTS.place_noun.index(), lexicon::PLACES.len()),
        (SLOTS.clause_subject.index(), 2),
        (SLOTS.clause_number.index(), 2),
        (SLOTS.clause_aspect.index(), 3),
        (SLOTS.clause_frame.index(), 2),
        (SLOTS.clause_verb.index(), lexicon::INTRANSITIVE.len()),
        (SLOTS.clause_verb.index(), lexicon::TRANSITIVE.len()),
        (SLOTS.clause_object_number.index(), 2),
        (SLOTS.clause_object_noun.index(), lexicon::THINGS.len()),
    ];
    let old = |u: f32, n: usize| ((u * n as f32).floor() as usize).min(n - 1);
    let mut rng = Rng::new(41);
    let mut genomes: Vec<Vec<f32>> = (0..500)
        .map(|_| testing::random_genes(&mut rng, GENES))
        .collect();
    for edge in [0.0, 0.333_333, 0.499_999, 0.5, 0.666_667, 0.999_999, 1.0] {
        genomes.push(vec![edge; GENES]);
    }
    for (i, n) in choices {
        let g = &m.genes[i];
        assert_eq!((g.kind, g.choices.len()), (GeneKind::CHOICE, n), "{}", g.id);
        for u in &genomes {
            assert_eq!(Genes::new(&m.genes, u).choice(i), old(u[i], n), "{}", g.id);
        }
    }
    assert_eq!(m.genes[SLOTS.negation.index()].kind, GeneKind::TOGGLE);
    for u in &genomes {
        let negated = Genes::new(&m.genes, u).toggle(SLOTS.negation.index());
        assert_eq!(negated, old(u[SLOTS.negation.index()], 2) == 1);
    }
    for (i, g) in m.genes.iter().enumerate() {
        if i == SLOTS.negation.index() || choices.iter().any(|&(k, _)| k == i) {
            continue;
        }
        assert_eq!(
            (g.kind, g.min, g.max),
            (GeneKind::CONTINUOUS, 0.0, 1.0),
            "{}",
            g.id
        );
        for u in &genomes {
            assert_eq!(Genes::new(&m.genes, u).value(i), u[i], "{}", g.id);
        }
    }
    // Choice labels name the words they pick.
    let verb = &m.genes[SLOTS.verb.index()];
    assert_eq!(verb.display(0.0), "sleep / chase");
    assert_eq!(m.genes[SLOTS.noun.index()].display(0.0), "fox");
    assert_eq!(m.genes[SLOTS.place_determiner.index()].display(0.2), "a/an");
}

fn descriptors_of(genes: &[f32]) -> [f32; DESCRIPTORS] {
    let mut p = testing::build::<Sentences>(genes, 3);
    testing::run(&mut p, 1.0);
    let mut d = [0.0; DESCRIPTORS];
    p.descriptor(&mut d);
    d
}

#[test]
fn descriptors_are_in_range_and_tell_random_sentences_apart() {
    let m = Sentences::manifest();
    let ids: Vec<&str> = m.descriptors.iter().map(|d| d.id.as_str()).collect();
    assert_eq!(ids, ["tense", "description", "clauses"]);
    let mut rng = Rng::new(6);
    let mut genomes = vec![vec![0.0; GENES], vec![1.0; GENES]];
    genomes.extend((0..500).map(|_| testing::random_genes(&mut rng, GENES)));
    let all: Vec<[f32; DESCRIPTORS]> = genomes.iter().map(|g| descriptors_of(g)).collect();
    for (d, g) in all.iter().zip(&genomes) {
        assert!(d.iter().all(|v| (0.0..=1.0).contains(v)), "{d:?} {g:?}");
    }
    // Ten random sentences already spread over a good part of each axis.
    let spread = testing::descriptor_spread(&all[2..12]).unwrap_or_else(|e| panic!("{e}"));
    for (k, s) in spread.iter().enumerate() {
        assert!(*s > 0.1, "descriptor {k}: spread {s}");
    }
    // Over many, every value each descriptor can take turns up.
    for (k, steps) in [
        (SLOTS.main_tense.index(), 2),
        (SLOTS.description.index(), MAX_DESCRIBING),
        (SLOTS.clauses.index(), MAX_CLAUSES - 1),
    ] {
        for step in 0..=steps {
            let v = step as f32 / steps as f32;
            assert!(
                all.iter().any(|d| (d[k] - v).abs() < 1e-6),
                "descriptor {k} never {v}"
            );
        }
    }
}

#[test]
fn descriptors_read_the_sentence() {
    // "She sleeps.": present, bare, simple.
    assert_eq!(descriptors_of(&plain()), [0.5, 0.0, 0.0]);
    // The longest sentence: future, every describing word, a phrase (not a
    // relative clause) and a second clause.
    let long = descriptors_of(&longest());
    assert_eq!(long, [1.0, 1.0, 0.5]);
    let mut g = plain();
    g[SLOTS.tense.index()] = choose(0, 3);
    g[SLOTS.adverb.index()] = 0.9;
    g[SLOTS.subject_form.index()] = choose(2, 4);
    g[SLOTS.modifier.index()] = choose(2, 3);
    g[SLOTS.conjunction.index()] = 0.9;
    let d = descriptors_of(&g);
    assert_eq!(d, [0.0, 1.0 / MAX_DESCRIBING as f32, 1.0], "{}", say(&g));
    // The seed changes nothing but the rhythm, and the descriptors describe
    // the whole sentence from the start.
    let first = testing::build::<Sentences>(&g, 99);
    let mut at_once = [0.0; DESCRIPTORS];
    first.descriptor(&mut at_once);
    assert_eq!(at_once, d);
}
