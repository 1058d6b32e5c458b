//! `whereto questionnaire`: ask the 12 items line by line (terminal or pipe), storing each
//! answer the moment it is given, or take all 12 at once with `--answers`.

use anyhow::Context;
use std::io::{BufRead, IsTerminal, Write};
use std::path::Path;
use whereto::constructs::{Construct, Weights};
use whereto::questionnaire::{self, ITEMS, N_ITEMS, ScaleLegend};
use whereto::store::{Change, NewEvent, ProfileState, Source, Store};

/// Arguments of `whereto questionnaire`.
#[derive(clap::Args, Debug, Clone)]
pub struct QuestionnaireArgs {
    /// Whose answers these are (created if new).
    #[arg(long, value_name = "NAME")]
    pub user: String,
    /// Answer for one scene (room) only; without it the answers hold for all rooms.
    #[arg(long, value_name = "ID")]
    pub scene: Option<String>,
    /// All 12 answers (1–5) at once, in canonical order spatial_1..3, habitual_1..3,
    /// semantic_1..3, commonsense_1..3; e.g. 4,4,5,5,5,5,2,2,3,1,1,1.
    #[arg(long, value_name = "A1,...,A12")]
    pub answers: Option<String>,
    /// Start over: earlier answers of this scope are set aside (they stay in history).
    #[arg(long)]
    pub restart: bool,
}

/// Run `whereto questionnaire` on stdin/stdout.
pub fn run(args: &QuestionnaireArgs, db: &Path) -> anyhow::Result<()> {
    // Validate everything before touching the database: bad input writes nothing.
    let values = args
        .answers
        .as_deref()
        .map(questionnaire::parse_answers_csv)
        .transpose()?;
    if args.scene.as_deref().is_some_and(|s| s.trim().is_empty()) {
        anyhow::bail!("--scene needs a scene id (leave it out to answer for all rooms)");
    }
    // Answers for a room are kept under its scene id: the scene must exist.
    let scene_id = match args.scene.as_deref() {
        Some(s) => Some(existing_scene_id(s)?),
        None => None,
    };
    let args = &QuestionnaireArgs {
        scene: scene_id,
        ..args.clone()
    };
    let scope = args.scene.as_deref();
    let store = super::common::open_store(db)?;
    let result = run_with(&store, args, values, scope);
    super::common::print_store_warnings(&store);
    result
}

fn run_with(
    store: &Store,
    args: &QuestionnaireArgs,
    values: Option<[u8; N_ITEMS]>,
    scope: Option<&str>,
) -> anyhow::Result<()> {
    store.ensure_user(&args.user)?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if let Some(values) = values {
        store_all(store, args, values)?;
        return print_summary(&mut out, &store.state(&args.user, scope)?);
    }
    if args.restart {
        store.record(&args.user, restart_event(scope))?;
    }
    let stdin = std::io::stdin();
    let echo = !stdin.is_terminal();
    ask(store, &args.user, scope, &mut stdin.lock(), &mut out, echo)
}

/// The id of the scene `--scene` names (a reference scene or a scene file).
fn existing_scene_id(arg: &str) -> anyhow::Result<String> {
    let shown = whereto::text::sanitize_snippet(arg, 80);
    match whereto::scenes::load_scene(arg) {
        Ok(scene) => Ok(scene.id),
        Err(whereto::scene::SceneError::NotFound { known, .. }) => anyhow::bail!(
            "--scene '{shown}': there is no such scene; answers for one room need an existing scene: {} or the path of a scene file",
            known.join(", ")
        ),
        Err(e) => Err(anyhow::Error::new(e).context(format!("--scene '{shown}'"))),
    }
}

fn restart_event(scope: Option<&str>) -> NewEvent {
    NewEvent::new(Change::QuestionnaireRestart, Source::Questionnaire).scoped(scope)
}

/// Record all 12 answers (after an optional restart) in one transaction.
fn store_all(store: &Store, args: &QuestionnaireArgs, values: [u8; N_ITEMS]) -> anyhow::Result<()> {
    let scope = args.scene.as_deref();
    let mut events: Vec<NewEvent> = Vec::with_capacity(N_ITEMS + 1);
    if args.restart {
        events.push(restart_event(scope));
    }
    events.extend(ITEMS.iter().zip(values).map(|(it, value)| {
        NewEvent::new(Change::Answer { item: it.id, value }, Source::Questionnaire).scoped(scope)
    }));
    store.record_all(&args.user, events)?;
    Ok(())
}

/// Where the answers hold, for messages.
fn scope_label(scope: Option<&str>) -> String {
    match scope {
        Some(s) => format!("the scene '{}'", whereto::text::sanitize_snippet(s, 80)),
        None => "all rooms".to_string(),
    }
}

/// The interactive loop: one item per line, resuming at the first unanswered item of
/// this (user, scope)'s order. `echo` repeats each answer (for piped input).
pub fn ask(
    store: &Store,
    user: &str,
    scope: Option<&str>,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
    echo: bool,
) -> anyhow::Result<()> {
    let order = questionnaire::order_for(user, scope);
    let mut answers = *store.state(user, scope)?.own_answers();
    let Some(start) = answers.first_unanswered(&order) else {
        writeln!(
            out,
            "{user} has already answered all {N_ITEMS} statements for {}.",
            scope_label(scope)
        )?;
        writeln!(out, "Run again with --restart to answer them afresh.")?;
        return print_summary(out, &store.state(user, scope)?);
    };
    intro(out, user, scope, answers.answered())?;
    for (pos, &k) in order.iter().enumerate().skip(start) {
        if answers.get(ITEMS[k].id).is_some() {
            continue;
        }
        let Some(value) = ask_item(out, input, pos, k, echo)? else {
            return stopped(out, user, scope, answers.answered());
        };
        let event = NewEvent::new(
            Change::Answer {
                item: ITEMS[k].id,
                value,
            },
            Source::Questionnaire,
        )
        .scoped(scope);
        store.record(user, event)?;
        answers.set(ITEMS[k].id, value)?;
    }
    writeln!(out)?;
    writeln!(out, "All {N_ITEMS} statements answered. Thank you!")?;
    print_summary(out, &store.state(user, scope)?)
}

fn intro(
    out: &mut dyn Write,
    user: &str,
    scope: Option<&str>,
    answered: usize,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "Questionnaire for {user} ({}): {N_ITEMS} statements about how you put things away.",
        scope_label(scope)
    )?;
    let place = scope.map_or_else(String::new, |s| format!(" in '{s}'"));
    writeln!(
        out,
        "Think of the last time you tidied up{place}. For each statement, type how much you agree (1-5) and press Enter; q stops (your answers are kept)."
    )?;
    if answered > 0 {
        writeln!(out, "Resuming: {answered} of {N_ITEMS} already answered.")?;
    }
    Ok(())
}

/// Ask one item until a valid answer arrives. `None` at end of input or on `q`.
fn ask_item(
    out: &mut dyn Write,
    input: &mut dyn BufRead,
    pos: usize,
    k: usize,
    echo: bool,
) -> anyhow::Result<Option<u8>> {
    writeln!(out)?;
    writeln!(out, "({}/{N_ITEMS}) {}", pos + 1, ITEMS[k].text)?;
    writeln!(out, "  {ScaleLegend}")?;
    loop {
        write!(out, "answer [1-5]: ")?;
        out.flush()?;
        // Invalid UTF-8 reads lossily: an answer not understood, asked again.
        let Some(line) = whereto::input::read_line_lossy(input, whereto::input::MAX_LINE_BYTES)
            .context("reading the answer")?
        else {
            writeln!(out)?;
            return Ok(None);
        };
        if echo {
            writeln!(out, "{}", whereto::text::sanitize_line(line.trim_end()))?;
        }
        if matches!(line.trim(), "q" | "quit") {
            return Ok(None);
        }
        match questionnaire::parse_answer_line(&line) {
            Ok(v) => return Ok(Some(v)),
            Err(e) => writeln!(out, "  {e}")?,
        }
    }
}

fn stopped(
    out: &mut dyn Write,
    user: &str,
    scope: Option<&str>,
    answered: usize,
) -> anyhow::Result<()> {
    out.flush()?;
    let again = match scope {
        Some(s) => format!("whereto questionnaire --user {user} --scene {s}"),
        None => format!("whereto questionnaire --user {user}"),
    };
    eprintln!(
        "Stopped: {answered} of {N_ITEMS} statements answered and saved; run `{again}` to resume."
    );
    Ok(())
}

/// The weights the answers give, naming the constructs (fine once answering is done).
fn print_summary(out: &mut dyn Write, st: &ProfileState) -> anyhow::Result<()> {
    let (answers, answers_scope) = st.answers();
    match &st.weights {
        Some(w) => {
            writeln!(out, "Weights ({}):", st.weights_source)?;
            write_weight_bars(out, w)?;
            writeln!(out, "{}", whereto::profile::plain_words(w))?;
        }
        None => writeln!(
            out,
            "No weights yet: {} of {N_ITEMS} answered.",
            answers.answered()
        )?,
    }
    if st.scope.is_some() && answers_scope.is_none() && st.weights.is_some() {
        writeln!(
            out,
            "(The scene has no complete answers of its own; the answers for all rooms apply.)"
        )?;
    }
    Ok(())
}

/// `  spatial practicality         0.342  ███████`
pub fn write_weight_bars(out: &mut dyn Write, w: &Weights) -> std::io::Result<()> {
    for c in Construct::ALL {
        let v = w.get(c);
        let bar = "█".repeat((v * 40.0).round() as usize);
        writeln!(out, "  {:<28} {v:.3}  {bar}", c.title())?;
    }
    Ok(())
}
