//! The team library from the window: browsing the team's entries, branching
//! from one into the population, publishing an individual, rating,
//! retracting, lineages, and notices when a colleague publishes.
//!
//! The library may be a PostgreSQL server across a network, so the session
//! never waits on it: one connection lives on a worker thread that takes
//! [`Request`]s in order and reports what came of each, and
//! [`Session::tick`] reads the reports. Publishing evaluates the individual
//! and renders its thumbnail on that thread too.
//!
//! Which entry an individual descends from is kept per species and id
//! (`library_links`, saved with the session): an individual branched from
//! an entry is linked to it, one published is linked to its new entry, and
//! every generation the history keeps passes its links on to the children
//! of linked parents. So what is evolved from a colleague's character and
//! published again names it as its library parent.

use std::{
    collections::BTreeMap,
    sync::{mpsc, Arc},
    time::Duration,
};

use super::{worker::Worker, Incoming, Session};
use crate::{
    genotype::Population,
    library::{Entry, Filter, Library, Location},
    plugin::Species,
    sharing::{self, Publication, ReplayCheck, Words},
};

/// How often the library is asked for entries published since, in
/// seconds of real time.
pub const POLL_SECONDS: f32 = 5.0;

/// Per species, per individual id, the library entry it descends from.
pub(super) type Links = BTreeMap<String, BTreeMap<u64, String>>;

/// The library connection's state, as the panel shows it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Connection {
    /// Opening the library (a server may take a while).
    Opening,
    /// Open: what it is ("library.sqlite at ...", a URL without password).
    Open(String),
    /// It could not be opened: why.
    Failed(String),
}

/// What the user says of an individual they publish from the window.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PublishForm {
    /// The title (not empty).
    pub title: String,
    /// Tags, comma-separated.
    pub tags: String,
    /// Free notes.
    pub notes: String,
}

/// What the connection thread is asked to do.
enum Request {
    List,
    Poll(i64),
    Publish(Box<(Publication, Words)>),
    Branch(String, Arc<Species>),
    /// Entry, member, stars.
    Rate(String, String, u8),
    /// Entry, member.
    Retract(String, String),
    Lineage(String),
}

/// What came of a request.
enum Reply {
    Opened(Result<String, String>),
    Listed(Result<Vec<Entry>, String>),
    Polled(Result<Vec<Entry>, String>),
    Published {
        species: String,
        id: u64,
        result: Result<Entry, String>,
    },
    Branched(Result<(Entry, ReplayCheck), String>),
    Updated(Result<Entry, String>),
    Lineage(Result<(String, Vec<(i32, Entry)>), String>),
}

/// The open library, its connection thread and what the panel shows.
pub(super) struct Team {
    location: Location,
    member: String,
    requests: mpsc::Sender<Request>,
    connection: Worker<(), Reply>,
    state: Connection,
    /// Entries listed (retracted ones left out), newest first.
    entries: Vec<Entry>,
    /// The newest creation time seen: polls ask for what is newer.
    newest_ms: i64,
    since_poll: f32,
    /// Requests sent whose replies have not come.
    waiting: usize,
    /// The lineage asked for last: its entry id and its members.
    lineage: Option<(String, Vec<(i32, Entry)>)>,
    /// A branched entry, ready for the user to place.
    branched: Option<Incoming>,
    /// The last poll's error: a server gone away is said once, not at
    /// every poll.
    poll_error: Option<String>,
}

impl Team {
    fn send(&mut self, request: Request) {
        if self.requests.send(request).is_ok() {
            self.waiting += 1;
        }
    }
}

/// Serves `requests` on one connection to `location` until the session
/// drops its end or asks the worker to stop.
fn serve(
    location: &Location,
    requests: &mpsc::Receiver<Request>,
    reporter: &super::worker::Reporter<Reply>,
) {
    let mut library = match Library::open(location) {
        Ok(l) => l,
        Err(e) => {
            reporter.report(Reply::Opened(Err(e.to_string())));
            return;
        }
    };
    reporter.report(Reply::Opened(Ok(library.describe())));
    // After a database error (a server restarted, a network gone) the next
    // request opens the library afresh, so the window recovers by itself.
    let mut broken = false;
    loop {
        let request = match requests.recv_timeout(Duration::from_millis(200)) {
            Ok(r) => r,
            Err(mpsc::RecvTimeoutError::Timeout) if !reporter.stopped() => continue,
            Err(_) => return,
        };
        if broken {
            if let Ok(again) = Library::open(location) {
                library = again;
                broken = false;
            }
        }
        let mut text = |e: crate::library::LibraryError| {
            use crate::library::LibraryError as E;
            broken |= matches!(e, E::Database(_) | E::Unreachable { .. });
            e.to_string()
        };
        let reply = match request {
            Request::List => Reply::Listed(library.list(&Filter::default()).map_err(&mut text)),
            Request::Poll(since) => {
                Reply::Polled(library.published_since(since).map_err(&mut text))
            }
            Request::Publish(job) => {
                let (publication, words) = *job;
                let result = sharing::new_entry(&publication, words)
                    .and_then(|new| library.publish(new).map_err(&mut text));
                Reply::Published {
                    species: publication.species.id().to_owned(),
                    id: publication.individual.id,
                    result,
                }
            }
            Request::Branch(id, species) => Reply::Branched(
                library
                    .find(&id)
                    .map_err(&mut text)
                    .and_then(|e| sharing::check_replay(&species, &e).map(|c| (e, c))),
            ),
            Request::Rate(id, member, stars) => {
                Reply::Updated(library.rate(&id, &member, stars).map_err(&mut text))
            }
            Request::Retract(id, member) => {
                Reply::Updated(library.retract(&id, &member).map_err(&mut text))
            }
            Request::Lineage(id) => Reply::Lineage(
                library
                    .lineage(&id)
                    .map(|l| (id.clone(), l))
                    .map_err(&mut text),
            ),
        };
        if !reporter.report(reply) {
            return;
        }
    }
}

/// Links the individuals of `population` (a generation the history keeps)
/// whose parents descend from a library entry to that entry, unless they
/// are linked already.
pub(super) fn inherit(links: &mut Links, species: &str, population: &Population) {
    let Some(by_id) = links.get_mut(species) else {
        return;
    };
    for ind in &population.individuals {
        if by_id.contains_key(&ind.id) {
            continue;
        }
        if let Some(entry) = ind.parents.iter().find_map(|p| by_id.get(p)).cloned() {
            by_id.insert(ind.id, entry);
        }
    }
}

impl Session {
    // ---- the connection ---------------------------------------------------

    /// Opens the team library at `location` as `member` (on a thread of
    /// its own: the answer comes as [`Self::library_connection`]), lists
    /// its entries, and from then on asks every [`POLL_SECONDS`] what was
    /// published since. A library already open is closed first.
    pub fn connect_library(&mut self, location: Location, member: String) {
        let (requests, incoming) = mpsc::channel();
        let at = location.clone();
        match Worker::start("library", move |r| serve(&at, &incoming, &r)) {
            Ok(connection) => {
                let mut team = Team {
                    location,
                    member,
                    requests,
                    connection,
                    state: Connection::Opening,
                    entries: Vec::new(),
                    newest_ms: 0,
                    since_poll: 0.0,
                    waiting: 0,
                    lineage: None,
                    branched: None,
                    poll_error: None,
                };
                team.send(Request::List);
                self.team = Some(team);
            }
            Err(e) => self.notify(true, format!("cannot open the library: {e}")),
        }
    }

    /// Opens the library again where it was opened (after it failed, or
    /// to start afresh).
    pub fn reconnect_library(&mut self) {
        if let Some(team) = self.team.take() {
            self.connect_library(team.location, team.member);
        }
    }

    /// The library's state, if one was opened.
    pub fn library_connection(&self) -> Option<&Connection> {
        self.team.as_ref().map(|t| &t.state)
    }

    /// Who the user is in the library, if one was opened.
    pub fn library_member(&self) -> Option<&str> {
        self.team.as_ref().map(|t| t.member.as_str())
    }

    /// The library's entries as last listed, newest first (retracted ones
    /// left out; entries of species not loaded here included).
    pub fn library_entries(&self) -> &[Entry] {
        self.team.as_ref().map_or(&[], |t| t.entries.as_slice())
    }

    /// Whether a request to the library is on its way (listing,
    /// publishing, a replay check).
    pub fn library_busy(&self) -> bool {
        self.team.as_ref().is_some_and(|t| t.waiting > 0)
    }

    /// Lists the library's entries again (ratings and retractions by
    /// others show).
    pub fn refresh_library(&mut self) {
        if let Some(team) = &mut self.team {
            team.send(Request::List);
        }
    }

    // ---- publishing -------------------------------------------------------

    /// The library entry individual `index` of the shown population
    /// descends from: its own link (it was branched or published), else
    /// its parents'.
    pub fn library_parent(&self, index: usize) -> Option<String> {
        let species = self.species()?.id();
        let ind = self.population()?.individuals.get(index)?;
        let links = self.library_links.get(species)?;
        links
            .get(&ind.id)
            .or_else(|| ind.parents.iter().find_map(|p| links.get(p)))
            .cloned()
    }

    /// Publishes individual `index` of the shown population as `form`
    /// says, with the seed, clock, weights and gesture it is scored with
    /// here, and its library parent (see [`Self::library_parent`]). It is
    /// evaluated and its thumbnail rendered on the library's thread; a
    /// notice says when it is in. The error says why it cannot be sent.
    pub fn publish(&mut self, index: usize, form: &PublishForm) -> Result<(), String> {
        let title = form.title.trim();
        if title.is_empty() {
            return Err("a title is needed to publish".into());
        }
        if self.team.is_none() {
            return Err("no library is open".into());
        }
        let species = Arc::clone(self.species().ok_or("no species is shown")?);
        let pop = self.population().ok_or("no population")?;
        let individual = pop
            .individuals
            .get(index)
            .ok_or_else(|| format!("there is no window {index}"))?
            .clone();
        let seed = self.engine.seed_of(pop, index);
        let settings = &self.state().ok_or("no species state")?.settings;
        let weights = species
            .manifest()
            .fitness
            .iter()
            .map(|f| f.id.to_string())
            .zip(settings.weights.iter().copied())
            .collect();
        let gesture = settings
            .gesture
            .as_ref()
            .map(crate::gesture_file::to_toml)
            .transpose()?;
        let duration = settings.duration;
        let parent = self.library_parent(index);
        let team = self.team.as_mut().ok_or("no library is open")?;
        let words = Words {
            title: title.to_owned(),
            author: team.member.clone(),
            tags: form
                .tags
                .split(',')
                .map(str::trim)
                .filter(|t| !t.is_empty())
                .map(str::to_owned)
                .collect(),
            notes: form.notes.trim().to_owned(),
            parent,
        };
        let id = individual.id;
        team.send(Request::Publish(Box::new((
            Publication {
                species,
                individual,
                seed,
                duration,
                weights,
                gesture,
                thumbnail: None,
            },
            words,
        ))));
        self.notify(false, format!("publishing #{id} \"{title}\"..."));
        Ok(())
    }

    // ---- branching, rating, lineage ---------------------------------------

    /// Asks for entry `id` to come into the population: it is checked to
    /// replay here first (a notice says how it went), then
    /// [`Self::branched`] hands it over for the user to place. The error
    /// says why it cannot: no library, or its species is not loaded here.
    pub fn branch(&mut self, id: &str) -> Result<(), String> {
        let team = self.team.as_ref().ok_or("no library is open")?;
        let entry = team
            .entries
            .iter()
            .chain(
                team.lineage
                    .iter()
                    .flat_map(|(_, l)| l.iter().map(|(_, e)| e)),
            )
            .find(|e| e.id == id)
            .ok_or_else(|| format!("entry {id} is not listed"))?;
        let species = self.catalog.get(&entry.species).cloned().ok_or_else(|| {
            format!(
                "entry {} is a `{}`, a species not loaded here",
                entry.short_id(),
                entry.species
            )
        })?;
        let id = entry.id.clone();
        if let Some(team) = &mut self.team {
            team.send(Request::Branch(id, species));
        }
        Ok(())
    }

    /// An entry [`Self::branch`] brought, ready to be placed (once).
    pub fn branched(&mut self) -> Option<Incoming> {
        self.team.as_mut()?.branched.take()
    }

    /// Rates entry `id` `stars` (1 to 5) as the user; rating again changes
    /// it.
    pub fn rate_entry(&mut self, id: &str, stars: u8) {
        if let Some(team) = &mut self.team {
            let member = team.member.clone();
            team.send(Request::Rate(id.to_owned(), member, stars));
        }
    }

    /// Retracts the user's own entry `id`: it leaves the listing and stays
    /// in lineages.
    pub fn retract_entry(&mut self, id: &str) {
        if let Some(team) = &mut self.team {
            let member = team.member.clone();
            team.send(Request::Retract(id.to_owned(), member));
        }
    }

    /// Asks for entry `id`'s lineage across the library (see
    /// [`Self::library_lineage`]).
    pub fn show_lineage(&mut self, id: &str) {
        if let Some(team) = &mut self.team {
            team.send(Request::Lineage(id.to_owned()));
        }
    }

    /// The lineage asked for last: the entry's id, then its ancestors
    /// (oldest first, negative depths), itself (0) and its descendants.
    pub fn library_lineage(&self) -> Option<&(String, Vec<(i32, Entry)>)> {
        self.team.as_ref()?.lineage.as_ref()
    }

    /// Closes the lineage view.
    pub fn close_lineage(&mut self) {
        if let Some(team) = &mut self.team {
            team.lineage = None;
        }
    }

    /// The library entry the shown species' individual `id` was branched
    /// from or published as, if any.
    pub fn library_link(&self, id: u64) -> Option<&str> {
        let species = self.species()?.id();
        self.library_links
            .get(species)?
            .get(&id)
            .map(String::as_str)
    }

    // ---- each frame -------------------------------------------------------

    /// Reads what the library thread reported and polls for colleagues'
    /// entries every [`POLL_SECONDS`] of `dt`.
    pub(super) fn poll_team(&mut self, dt: f32) {
        let Some(team) = &mut self.team else {
            return;
        };
        let replies: Vec<Reply> = team.connection.reports().collect();
        // A connection thread that ended by itself (it cannot while the
        // session holds its channel, short of a bug) answers nothing more.
        if replies.is_empty()
            && team.connection.is_finished()
            && !matches!(team.state, Connection::Failed(_))
        {
            team.state =
                Connection::Failed("the library's connection stopped; Retry opens it again".into());
            team.waiting = 0;
        }
        team.since_poll += dt.max(0.0);
        let open = matches!(team.state, Connection::Open(_));
        if open && team.since_poll >= POLL_SECONDS && team.waiting == 0 {
            team.since_poll = 0.0;
            let since = team.newest_ms;
            team.send(Request::Poll(since));
        }
        for reply in replies {
            self.take_reply(reply);
        }
    }

    fn take_reply(&mut self, reply: Reply) {
        let Some(team) = &mut self.team else {
            return;
        };
        if !matches!(reply, Reply::Opened(_)) {
            team.waiting = team.waiting.saturating_sub(1);
        }
        let mut notices: Vec<(bool, String)> = Vec::new();
        match reply {
            Reply::Opened(Ok(describe)) => team.state = Connection::Open(describe),
            Reply::Opened(Err(e)) => {
                notices.push((true, e.clone()));
                team.state = Connection::Failed(e);
                team.waiting = 0;
            }
            Reply::Listed(Ok(entries)) => {
                team.newest_ms = entries
                    .iter()
                    .map(|e| e.created_ms)
                    .max()
                    .unwrap_or(0)
                    .max(team.newest_ms);
                team.entries = entries;
            }
            Reply::Polled(Ok(entries)) => {
                if team.poll_error.take().is_some() {
                    notices.push((false, "the library answers again".to_owned()));
                }
                for e in entries {
                    team.newest_ms = team.newest_ms.max(e.created_ms);
                    if team.entries.iter().any(|k| k.id == e.id) {
                        continue;
                    }
                    if e.author != team.member {
                        notices.push((
                            false,
                            format!(
                                "{} published \"{}\" ({}) to the library",
                                e.author, e.title, e.species
                            ),
                        ));
                    }
                    team.entries.push(e);
                }
                team.entries
                    .sort_by(|a, b| b.created_ms.cmp(&a.created_ms).then(a.id.cmp(&b.id)));
            }
            Reply::Published {
                species,
                id,
                result,
            } => match result {
                Ok(e) => {
                    notices.push((
                        false,
                        format!(
                            "published #{id} as {} \"{}\"{}",
                            e.short_id(),
                            e.title,
                            e.parent.as_ref().map_or(String::new(), |p| format!(
                                ", branched from {}",
                                &p[..8.min(p.len())]
                            ))
                        ),
                    ));
                    team.newest_ms = team.newest_ms.max(e.created_ms);
                    self.library_links
                        .entry(species)
                        .or_default()
                        .insert(id, e.id.clone());
                    team.entries.retain(|k| k.id != e.id);
                    team.entries.insert(0, e);
                }
                Err(err) => notices.push((true, format!("could not publish #{id}: {err}"))),
            },
            Reply::Branched(Ok((e, check))) => {
                notices.push((!check.same, check.message));
                match self
                    .catalog
                    .get(&e.species)
                    .ok_or_else(|| format!("`{}` is not loaded here", e.species))
                    .and_then(|s| sharing::individual_of(s, &e))
                {
                    Ok(ind) => {
                        team.branched = Some(Incoming {
                            species: e.species.clone(),
                            genes: ind.genes,
                            seed: ind.seed,
                            id: ind.id,
                            parents: Vec::new(),
                            generation: ind.generation,
                            fitness: None,
                            origin: format!(
                                "branched from \"{}\" by {} ({})",
                                e.title,
                                e.author,
                                e.short_id()
                            ),
                            action: "Branch from the library",
                            library: Some(e.id.clone()),
                        });
                    }
                    Err(err) => notices.push((true, format!("cannot branch: {err}"))),
                }
            }
            Reply::Updated(Ok(e)) => {
                if let Some((_, line)) = &mut team.lineage {
                    for (_, k) in line.iter_mut().filter(|(_, k)| k.id == e.id) {
                        *k = e.clone();
                    }
                }
                if e.retracted {
                    notices.push((false, format!("retracted {} \"{}\"", e.short_id(), e.title)));
                    team.entries.retain(|k| k.id != e.id);
                } else if let Some(k) = team.entries.iter_mut().find(|k| k.id == e.id) {
                    *k = e;
                }
            }
            Reply::Lineage(Ok(line)) => team.lineage = Some(line),
            Reply::Polled(Err(e)) => {
                if team.poll_error.as_ref() != Some(&e) {
                    notices.push((true, format!("library: {e}")));
                    team.poll_error = Some(e);
                }
            }
            Reply::Listed(Err(e))
            | Reply::Branched(Err(e))
            | Reply::Updated(Err(e))
            | Reply::Lineage(Err(e)) => notices.push((true, format!("library: {e}"))),
        }
        for (error, text) in notices {
            self.notify(error, text);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genotype::Individual;

    fn generation(n: u32, ids_parents: &[(u64, &[u64])]) -> Population {
        Population {
            species: "s".into(),
            species_version: "1".into(),
            gene_ids: vec!["g".into()],
            generation: n,
            individuals: ids_parents
                .iter()
                .map(|(id, parents)| Individual {
                    id: *id,
                    genes: vec![0.5],
                    parents: parents.to_vec(),
                    generation: n,
                    fitness: None,
                    seed: None,
                })
                .collect(),
            next_id: 100,
            weights: Vec::new(),
        }
    }

    #[test]
    fn links_pass_to_the_children_of_linked_parents_generation_after_generation() {
        let mut links = Links::new();
        links.entry("s".into()).or_default().insert(2, "ann".into());
        links.entry("s".into()).or_default().insert(3, "bob".into());
        // 4 descends from 2 alone, 5 from 1 (unlinked) x 3, 6 from nobody linked.
        inherit(
            &mut links,
            "s",
            &generation(1, &[(4, &[2]), (5, &[1, 3]), (6, &[1])]),
        );
        inherit(
            &mut links,
            "s",
            &generation(2, &[(7, &[4]), (8, &[6]), (9, &[5, 4])]),
        );
        let s = &links["s"];
        assert_eq!(s.get(&4).map(String::as_str), Some("ann"));
        assert_eq!(s.get(&5).map(String::as_str), Some("bob"));
        assert_eq!(s.get(&6), None);
        assert_eq!(s.get(&7).map(String::as_str), Some("ann"));
        assert_eq!(s.get(&8), None);
        // The first linked parent names it.
        assert_eq!(s.get(&9).map(String::as_str), Some("bob"));
        // Another species' generations take nothing from these.
        inherit(&mut links, "t", &generation(1, &[(4, &[2])]));
        assert!(!links.contains_key("t"));
    }
}
