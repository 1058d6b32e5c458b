//! `whereto scene new`: a names-only scene file (`{"id", "name", "receptacles",
//! "objects"}`, see `scene::names_only`) from a few typed lines — the room's name, then
//! its receptacles, then its objects, each list comma- or line-separated and ended by a
//! blank line — or from `--name`, `--receptacles "a, b"` and `--objects "x, y"` (what
//! is not given on the command line is asked for on stdin). A receptacle may end with
//! its height, `top shelf (1.8 m)`, how many things it holds, `basket (holds 10)`, or
//! both, `top shelf (1.8 m, holds 10)`, and an object with how often it is used, `socks
//! (7 a week)`. The file is checked by the same parser and derivation as any scene file
//! before anything is written, and is written safely (`output::write_file`): to stdout
//! by default, else to a new file, or over an existing regular file only with `--force`.

use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::{Value, json};
use std::io::{BufRead, IsTerminal, Write};
use std::path::{Path, PathBuf};
use whereto::dialogue::Embeddings;
use whereto::scene::{names_derived, names_only};

#[derive(Args, Debug)]
pub struct NewArgs {
    /// The room's name, e.g. "Laundry corner" (asked for when not given).
    #[arg(long)]
    pub name: Option<String>,
    /// The scene's id [default: derived from the name, e.g. laundry_corner].
    #[arg(long)]
    pub id: Option<String>,
    /// The receptacles, comma-separated, e.g. "basket, drawer, top shelf (1.8 m)" (asked
    /// for when not given).
    #[arg(long, value_name = "LIST")]
    pub receptacles: Option<String>,
    /// The objects, comma-separated, e.g. "yellow shirt, socks (7 a week)" (asked for when
    /// not given).
    #[arg(long, value_name = "LIST")]
    pub objects: Option<String>,
    /// Where to write the scene file: a new file, or `-` for stdout.
    #[arg(long, value_name = "FILE|-", default_value = "-")]
    pub out: PathBuf,
    /// Replace FILE when it exists (a regular file only).
    #[arg(long)]
    pub force: bool,
}

/// Which list an item is in.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Receptacle,
    Object,
}

impl Kind {
    fn plural(self) -> &'static str {
        match self {
            Kind::Receptacle => "receptacles",
            Kind::Object => "objects",
        }
    }
}

/// The number in `text` before `unit` words (`1.8 m`, `7 a week`), if it is exactly that.
fn number_then(text: &str, units: &[&str]) -> Option<f64> {
    let t = text.trim().to_lowercase();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (num, rest) = t.split_at(split);
    let rest = rest.trim();
    if num.is_empty() || !units.contains(&rest) {
        return None;
    }
    num.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// How many things a receptacle holds: `holds 10`, `10 things`, `10 items`.
fn capacity(text: &str) -> Option<u64> {
    let t = text.trim().to_lowercase();
    let (said, holds) = match t.strip_prefix("holds ") {
        Some(rest) => (rest.trim(), true),
        None => (t.as_str(), false),
    };
    let digits = said
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(said.len());
    let (num, unit) = said.split_at(digits);
    let unit = unit.trim();
    let unit_ok = matches!(unit, "things" | "thing" | "items" | "item" | "objects")
        || holds && unit.is_empty();
    if num.is_empty() || !unit_ok {
        return None;
    }
    num.parse().ok()
}

/// A number as JSON: whole numbers without a decimal point (`7`, not `7.0`).
fn number(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 1e9 {
        json!(x as i64)
    } else {
        json!(x)
    }
}

/// `1 object`, `3 objects`.
fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// One typed item: a name, or a name and its height (receptacles) or usage (objects)
/// in a final `( … )`. A final parenthesis without a digit is part of the name.
fn item(text: &str, kind: Kind, where_: &str) -> Result<Value> {
    let text = text.trim();
    let annotated = text
        .strip_suffix(')')
        .and_then(|t| t.rfind('(').map(|k| (t[..k].trim(), &t[k + 1..])))
        .filter(|(_, inner)| inner.chars().any(|c| c.is_ascii_digit()));
    let Some((name, inner)) = annotated else {
        return Ok(json!(text));
    };
    let shown = whereto::text::sanitize_snippet(text, 80);
    match kind {
        Kind::Receptacle => {
            // A height, how many things it holds, or both: "(1.8 m)", "(holds 10)",
            // "(1.8 m, holds 10)".
            let mut v = json!({"name": name});
            for part in inner.split([',', ';']) {
                let part = part.trim();
                if let Some(h) = number_then(part, &["m", "metres", "meters", "metre", "meter"]) {
                    v["height_m"] = number(h);
                } else if let Some(c) = capacity(part) {
                    v["capacity"] = json!(c);
                } else {
                    bail!(
                        "{where_}: '{shown}': expected a height in metres or how many things it holds, e.g. 'top shelf (1.8 m)', 'basket (holds 10)' or 'top shelf (1.8 m, holds 10)'"
                    );
                }
            }
            Ok(v)
        }
        Kind::Object => {
            let u = number_then(
                inner,
                &[
                    "a week",
                    "per week",
                    "/week",
                    "/wk",
                    "times a week",
                    "x a week",
                ],
            )
            .with_context(|| {
                format!(
                    "{where_}: '{shown}': expected how often it is used, e.g. 'socks (7 a week)'"
                )
            })?;
            Ok(json!({"name": name, "usage_per_week": number(u)}))
        }
    }
}

/// The items of one comma-separated line.
fn items(line: &str, kind: Kind, where_: &str, out: &mut Vec<Value>) -> Result<()> {
    // Commas inside a final "( … )" belong to it: "top shelf (1.8 m, holds 10)".
    let mut depth = 0i32;
    let parts = line.split(|c: char| {
        match c {
            '(' => depth += 1,
            ')' => depth = (depth - 1).max(0),
            _ => {}
        }
        c == ',' && depth == 0
    });
    for part in parts {
        if !part.trim().is_empty() {
            out.push(item(part, kind, where_)?);
        }
    }
    Ok(())
}

/// Reads the typed lines, prompting on stderr when stdin is a terminal.
struct Typed<'a> {
    input: &'a mut dyn BufRead,
    prompt: bool,
    line_no: usize,
}

impl Typed<'_> {
    fn ask(&self, text: &str) {
        if self.prompt {
            eprint!("{text}");
            let _ = std::io::stderr().flush();
        }
    }

    fn line(&mut self) -> Result<Option<String>> {
        let line = whereto::input::read_line_lossy(self.input, whereto::input::MAX_LINE_BYTES)
            .context("reading the scene from stdin")?;
        if line.is_some() {
            self.line_no += 1;
        }
        Ok(line)
    }

    /// The room's name: the first line that is not blank.
    fn name(&mut self) -> Result<String> {
        loop {
            self.ask("Room name: ");
            match self.line()? {
                Some(l) if !l.trim().is_empty() => return Ok(l.trim().to_string()),
                Some(_) => continue,
                None => bail!("no room name given: type one, or use --name"),
            }
        }
    }

    /// One list: lines of comma-separated items, up to a blank line or the end.
    fn list(&mut self, kind: Kind) -> Result<Vec<Value>> {
        self.ask(&format!(
            "{} (comma- or line-separated; a blank line ends the list):\n",
            match kind {
                Kind::Receptacle => "Receptacles, e.g. basket, drawer, top shelf (1.8 m)",
                Kind::Object => "Objects, e.g. yellow shirt, socks (7 a week)",
            }
        ));
        let mut out = Vec::new();
        loop {
            self.ask("> ");
            let Some(line) = self.line()? else { break };
            if line.trim().is_empty() {
                break;
            }
            let where_ = format!("line {}", self.line_no);
            items(&line, kind, &where_, &mut out)?;
        }
        Ok(out)
    }
}

/// The scene file for the arguments, reading what they leave out from `input`.
fn build(args: &NewArgs, input: &mut dyn BufRead, prompt: bool) -> Result<Value> {
    let mut typed = Typed {
        input,
        prompt,
        line_no: 0,
    };
    let name = match &args.name {
        Some(n) if n.trim().is_empty() => bail!("--name: expected the room's name"),
        Some(n) => n.trim().to_string(),
        None => typed.name()?,
    };
    let mut lists = Vec::new();
    for (kind, given) in [
        (Kind::Receptacle, &args.receptacles),
        (Kind::Object, &args.objects),
    ] {
        let list = match given {
            Some(text) => {
                let mut out = Vec::new();
                items(text, kind, &format!("--{}", kind.plural()), &mut out)?;
                out
            }
            None => typed.list(kind)?,
        };
        lists.push(list);
    }
    for (k, kind, given) in [
        (0, Kind::Receptacle, &args.receptacles),
        (1, Kind::Object, &args.objects),
    ] {
        if given.is_none() && lists[k].is_empty() {
            bail!(
                "no {} were typed: type the room's name, then its receptacles and a blank line, \
                 then its objects (e.g. `printf 'Hall\\nhook, shoe rack\\n\\numbrella, keys\\n' \
                 | whereto scene new`), or give --{}",
                kind.plural(),
                kind.plural()
            );
        }
    }
    let id = match &args.id {
        Some(id) => id.trim().to_string(),
        None => names_only::id_from_name(&name),
    };
    Ok(json!({
        "id": id,
        "name": name,
        "receptacles": lists[0],
        "objects": lists[1],
    }))
}

/// Check the file exactly as loading it would (the names-only parser, then the derived
/// scene through the scene validator; the names need no vectors for that), and say what
/// the person may not expect.
fn validate(v: &Value, source: &str) -> Result<Vec<String>> {
    if !names_only::is_names_only(v) {
        bail!("{source}: not a names-only scene");
    }
    let parsed = names_only::parse(v, source)?;
    let derived = names_derived::derive(&parsed, &Embeddings::none());
    let file = names_derived::to_scene_file(&parsed, &derived, source)?;
    whereto::scene::from_scene_file(file, source)?;
    let mut notes = Vec::new();
    let mut twice = |names: Vec<(&str, &str)>, what: &str| {
        for (k, (name, id)) in names.iter().enumerate() {
            let first = names[..k]
                .iter()
                .find(|(n, _)| n.to_lowercase() == name.to_lowercase());
            if let Some((_, first_id)) = first {
                notes.push(format!(
                    "the {what} '{}' is listed twice: their ids are {first_id} and {id}",
                    whereto::text::sanitize_snippet(name, 80)
                ));
            }
        }
    };
    twice(
        parsed
            .receptacles
            .iter()
            .map(|r| (r.name.as_str(), r.id.as_str()))
            .collect(),
        "receptacle",
    );
    twice(
        parsed
            .objects
            .iter()
            .map(|o| (o.name.as_str(), o.id.as_str()))
            .collect(),
        "object",
    );
    if whereto::scene::reference(&parsed.id).is_some() {
        notes.push(format!(
            "the id '{}' is also a reference scene's: a person's demonstrations and facts of the one apply to the other (choose another with --id)",
            parsed.id
        ));
    }
    Ok(notes)
}

/// Write `text` to `path`: a new file, or an existing regular file with `force`.
fn write(path: &Path, text: &str, force: bool) -> Result<()> {
    if let Ok(m) = std::fs::symlink_metadata(path)
        && m.is_file()
        && !force
    {
        bail!(
            "{} exists; nothing was written (--force replaces it)",
            path.display()
        );
    }
    // A symlink, device, FIFO or directory is refused here whatever --force says.
    whereto::output::write_file(path, text.as_bytes())?;
    Ok(())
}

pub fn run(args: &NewArgs) -> Result<()> {
    let stdin = std::io::stdin();
    let prompt = stdin.is_terminal();
    let v = build(args, &mut stdin.lock(), prompt)?;
    let source = "the new scene";
    let notes = validate(&v, source).context("nothing was written")?;
    for n in &notes {
        eprintln!("note: {}", whereto::text::sanitize(n));
    }
    let text = whereto::output::json_pretty(&v) + "\n";
    let len = |k: &str| v[k].as_array().map_or(0, Vec::len);
    if whereto::output::is_stdout(&args.out) {
        whereto::output::write_file_or_stdout(&args.out, text.as_bytes())?;
        return Ok(());
    }
    write(&args.out, &text, args.force)?;
    let shown = args.out.display();
    eprintln!(
        "wrote the scene {} ({}, {}) to {shown}; plan it with `whereto plan --scene {shown} --profile balanced`",
        v["id"].as_str().unwrap_or_default(),
        count(len("receptacles"), "receptacle"),
        count(len("objects"), "object")
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_read_names_heights_and_usage() {
        let mut out = Vec::new();
        items(
            "basket, top shelf (1.8 m),, mug (blue)",
            Kind::Receptacle,
            "t",
            &mut out,
        )
        .unwrap();
        assert_eq!(
            out,
            vec![
                json!("basket"),
                json!({"name": "top shelf", "height_m": 1.8}),
                json!("mug (blue)")
            ]
        );
        let mut out = Vec::new();
        items(
            "basket (holds 3), top shelf (1.8 m, holds 10), box (12 things)",
            Kind::Receptacle,
            "t",
            &mut out,
        )
        .unwrap();
        assert_eq!(
            out,
            vec![
                json!({"name": "basket", "capacity": 3}),
                json!({"name": "top shelf", "height_m": 1.8, "capacity": 10}),
                json!({"name": "box", "capacity": 12}),
            ]
        );
        let e = items("bin (holds 3 or 4)", Kind::Receptacle, "t", &mut out).unwrap_err();
        assert!(
            e.to_string().contains(
                "'bin (holds 3 or 4)': expected a height in metres or how many things it holds"
            ),
            "{e}"
        );
        let mut out = Vec::new();
        items("socks (7 a week)", Kind::Object, "t", &mut out).unwrap();
        assert_eq!(out, vec![json!({"name": "socks", "usage_per_week": 7})]);
        let e = items("socks (7)", Kind::Object, "line 3", &mut out).unwrap_err();
        assert!(
            e.to_string()
                .contains("line 3: 'socks (7)': expected how often it is used"),
            "{e}"
        );
        let e = items(
            "shelf (tall 2)",
            Kind::Receptacle,
            "--receptacles",
            &mut out,
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("--receptacles: 'shelf (tall 2)'"),
            "{e}"
        );
    }
}
