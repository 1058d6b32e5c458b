//! Words: normalisation of an utterance into lower-case tokens, and the small helpers
//! that look for phrases in them.

/// Lower-case words; contractions expanded ("don't" → "do not"); commas and semicolons
/// kept as "," tokens (clause breaks); numbers keep their sign, decimal point and `%`.
pub fn normalize(text: &str) -> Vec<String> {
    let mut s = crate::text::sanitize(text)
        .to_lowercase()
        .replace(['’', '‘', '`'], "'");
    s.push(' ');
    for (a, b) in [
        ("can't", "can not"),
        ("cannot", "can not"),
        ("won't", "will not"),
        ("n't", " not"),
        ("'m", " am"),
        ("'re", " are"),
        ("'d", " would"),
        ("'ll", " will"),
        ("'ve", " have"),
        ("what's", "what is"),
        ("where's", "where is"),
        ("it's", "it is"),
        ("that's", "that is"),
        ("let's", "let us"),
        ("here's", "here is"),
        ("there's", "there is"),
        ("who's", "who is"),
        ("how's", "how is"),
        // "the tea towel's not allowed": 's as "is" before these words…
        ("'s not ", " is not "),
        ("'s never ", " is never "),
        ("'s always ", " is always "),
        ("'s allowed ", " is allowed "),
        ("'s fine ", " is fine "),
        ("'s ok ", " is ok "),
        ("'s okay ", " is okay "),
        ("'s the ", " is the "),
        ("'s more ", " is more "),
        ("'s less ", " is less "),
        // …else a possessive: "people's expectations" → "people expectations".
        ("'s ", " "),
    ] {
        s = s.replace(a, b);
    }
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    for (k, &c) in chars.iter().enumerate() {
        let next_digit = chars.get(k + 1).is_some_and(|n| n.is_ascii_digit());
        let keep = c.is_alphanumeric() || c == '%' || ((c == '.' || c == '-') && next_digit);
        if keep {
            out.push(c);
        } else if c == ',' || c == ';' {
            out.push_str(" , ");
        } else if c == '/' {
            out.push_str(" per ");
        } else if c == '>' {
            out.push_str(" more than ");
        } else if c == '<' {
            out.push_str(" less than ");
        } else if c == ':' {
            out.push_str(" : ");
        } else {
            out.push(' ');
        }
    }
    let mut words = Vec::new();
    for (k, t) in out.split_whitespace().enumerate() {
        // "y there?": why, as a first word.
        if k == 0 && t == "y" {
            words.push("why".to_string());
            continue;
        }
        match unapostrophed(t) {
            Some(expanded) => words.extend(expanded.iter().map(|x| x.to_string())),
            None => words.push(t.to_string()),
        }
    }
    words
}

/// Contractions typed without their apostrophe ("dont", "doesnt", "im") and spoken
/// forms ("wanna").
fn unapostrophed(t: &str) -> Option<&'static [&'static str]> {
    Some(match t {
        "dont" => &["do", "not"],
        "doesnt" => &["does", "not"],
        "didnt" => &["did", "not"],
        "isnt" => &["is", "not"],
        "arent" => &["are", "not"],
        "wasnt" => &["was", "not"],
        "werent" => &["were", "not"],
        "cant" => &["can", "not"],
        "shouldnt" => &["should", "not"],
        "wouldnt" => &["would", "not"],
        "couldnt" => &["could", "not"],
        "mustnt" => &["must", "not"],
        "havent" => &["have", "not"],
        "hasnt" => &["has", "not"],
        "im" => &["i", "am"],
        "ive" => &["i", "have"],
        "youre" => &["you", "are"],
        "theyre" => &["they", "are"],
        "thats" => &["that", "is"],
        "whats" => &["what", "is"],
        "wheres" => &["where", "is"],
        "lets" => &["let", "us"],
        "wanna" => &["want", "to"],
        "gonna" => &["going", "to"],
        "kinda" => &["kind", "of"],
        "sorta" => &["sort", "of"],
        "u" => &["you"],
        "ur" => &["your"],
        "pls" | "plz" | "plse" => &["please"],
        "thx" => &["thanks"],
        "n" => &["and"],
        "wat" | "wot" => &["what"],
        "evry" | "everey" => &["every"],
        "alot" => &["a", "lot"],
        "realy" => &["really"],
        "cos" | "coz" | "cuz" | "becuase" | "becasue" => &["because"],
        "tho" => &["though"],
        "b4" => &["before"],
        _ => return None,
    })
}

pub(super) fn find(w: &[&str], pat: &[&str]) -> Option<usize> {
    if pat.is_empty() || pat.len() > w.len() {
        return None;
    }
    (0..=w.len() - pat.len()).find(|&i| w[i..i + pat.len()] == *pat)
}

pub(super) fn has(w: &[&str], pat: &[&str]) -> bool {
    find(w, pat).is_some()
}

pub(super) fn starts(w: &[&str], pat: &[&str]) -> bool {
    w.len() >= pat.len() && w[..pat.len()] == *pat
}

pub(super) fn join(w: &[&str]) -> String {
    w.join(" ")
}

pub(super) const POLITE_LEADS: &[&[&str]] = &[
    &["please"],
    &["ok"],
    &["okay"],
    &["so"],
    &["well"],
    &["hey"],
    &["now"],
    &["also"],
    &["and"],
    &["can", "you"],
    &["could", "you"],
    &["would", "you"],
    &["i", "want", "you", "to"],
    &["i", "would", "like", "you", "to"],
    &["make", "sure", "you"],
    &["make", "sure", "to"],
    &["from", "now", "on"],
    &["you", "should"],
    &["always"],
    &["hi"],
    &["hello"],
    &["um"],
    &["uh"],
    &["hmm"],
    &["oh"],
    &["right"],
    &["alright"],
    &["actually"],
    &["honestly"],
    &["basically"],
    &["i", "think"],
    &["i", "guess"],
    &["i", "feel", "like"],
    &["i", "would", "say"],
    &["you", "know"],
    &["to", "be", "honest"],
    &["if", "possible"],
    &["for", "me"],
    &["nah"],
    &["nope"],
    &["yeah"],
    &["yes"],
    &["ok", "so"],
    &["look"],
    &["listen"],
    &["by", "the", "way"],
    &["one", "more", "thing"],
    &["on", "reflection"],
    &["possibly"],
    &["kindly"],
    &["i", "suppose"],
    &["i", "reckon"],
    &["i", "guess"],
    &["is", "there", "any", "chance"],
    &["would", "you", "mind"],
    &["could", "you", "possibly"],
    &["do", "you", "think", "you", "could"],
    &["would", "it", "be", "possible", "to"],
    &["would", "it", "be", "possible"],
    &["it", "would", "be", "nice", "if"],
    &["it", "would", "be", "rather", "nice", "if"],
    &["i", "would", "be", "grateful", "if", "you", "could"],
];

/// Endings that add nothing ("what are my weights right now", "bye, full stop").
pub(super) const TRAILERS: &[&[&str]] = &[
    &["would", "you", "say"],
    &["would", "you"],
    &["could", "you"],
    &["will", "you"],
    &["can", "you"],
    &["if", "you", "would"],
    &["do", "you", "think"],
    &["from", "now", "on"],
    &["after", "all"],
    &["every", "time"],
    &["right", "now"],
    &["at", "the", "moment"],
    &["thank", "you"],
    &["to", "you"],
    &["for", "me"],
    &["full", "stop"],
    &["period"],
    &["end", "of", "story"],
    &["if", "you", "can"],
    &["if", "possible"],
];

/// Whether the utterance is a question: a question mark, or a question word or an
/// auxiliary verb first ("can the kettle go in the drawers").
pub(super) fn is_question(text: &str, w: &[&str]) -> bool {
    text.trim_end().ends_with('?')
        || w.first().is_some_and(|first| {
            matches!(
                *first,
                "why"
                    | "what"
                    | "where"
                    | "how"
                    | "which"
                    | "could"
                    | "would"
                    | "can"
                    | "should"
                    | "is"
                    | "are"
                    | "does"
                    | "do"
                    | "did"
                    | "will"
                    | "wouldn"
                    | "isn"
            )
        })
}

pub(super) fn strip_politeness<'a, 'b>(mut w: &'b [&'a str]) -> &'b [&'a str] {
    loop {
        let before = w.len();
        for lead in POLITE_LEADS {
            if starts(w, lead) && w.len() > lead.len() {
                w = &w[lead.len()..];
            }
        }
        while let Some(last) = w.last() {
            // ("now and then" keeps its "then")
            let after_and = w.len() > 1 && w[w.len() - 2] == "and";
            if matches!(
                *last,
                "please" | "thanks" | "now" | "," | "ok" | "then" | "anyway" | "thx" | "cheers"
            ) && w.len() > 1
                && !after_and
            {
                w = &w[..w.len() - 1];
            } else {
                break;
            }
        }
        for tail in TRAILERS {
            if w.len() > tail.len() && w.ends_with(tail) {
                w = &w[..w.len() - tail.len()];
            }
        }
        if w.len() == before {
            return w;
        }
    }
}

/// A count for a message: plain up to a million, else in scientific notation (never a
/// 309-digit number).
pub(super) fn format_count(v: f64) -> String {
    if !v.is_finite() || v.abs() >= 1e6 {
        format!("{v:.3e}")
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}
