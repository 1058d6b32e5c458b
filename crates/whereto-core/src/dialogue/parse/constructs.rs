//! Which construct a person is talking about: a lexicon of everyday words and phrases
//! per construct (with the words that could mean two, such as "tidiness"), and, for
//! descriptions the lexicon does not know, similarity to each construct's description
//! ([`crate::dialogue::semantic::CONSTRUCT_PHRASES`]).

use super::reading_types::Context;
use super::words::join;
use crate::constructs::Construct::{self, Commonsense, Habitual, Semantic, Spatial};
use crate::dialogue::semantic::constructs_by_similarity;

/// Phrases naming one construct, or (more than one) a word that could mean either.
pub(super) const LEXICON: &[(&[&str], &[Construct])] = &[
    // spatial practicality
    (&["spatial"], &[Spatial]),
    (&["spatially"], &[Spatial]),
    (&["space"], &[Spatial]),
    (&["layout"], &[Spatial]),
    (&["fit"], &[Spatial]),
    (&["fits"], &[Spatial]),
    (&["practical"], &[Spatial]),
    (&["practicality"], &[Spatial]),
    (&["natural", "spot"], &[Spatial]),
    (&["natural", "spots"], &[Spatial]),
    (&["natural", "place"], &[Spatial]),
    (&["natural", "places"], &[Spatial]),
    (&["natural", "home"], &[Spatial]),
    (&["where", "it", "naturally", "fits"], &[Spatial]),
    (&["where", "they", "naturally", "fit"], &[Spatial]),
    (&["where", "things", "naturally", "fit"], &[Spatial]),
    (&["where", "things", "naturally", "go"], &[Spatial]),
    (&["where", "it", "fits"], &[Spatial]),
    (&["where", "they", "fit"], &[Spatial]),
    (&["where", "things", "fit"], &[Spatial]),
    (&["naturally", "fits"], &[Spatial]),
    (&["position"], &[Spatial]),
    (&["positions"], &[Spatial]),
    (&["positioning"], &[Spatial]),
    (&["location"], &[Spatial]),
    (&["locations"], &[Spatial]),
    (&["distance"], &[Spatial]),
    (&["distances"], &[Spatial]),
    (&["point", "of", "use"], &[Spatial]),
    (&["near", "where", "i", "use"], &[Spatial]),
    (&["close", "to", "where", "i", "use"], &[Spatial]),
    (&["near", "where", "they", "are", "used"], &[Spatial]),
    (&["close", "to", "where", "they", "are", "used"], &[Spatial]),
    (&["where", "they", "are", "used"], &[Spatial]),
    (&["where", "it", "is", "used"], &[Spatial]),
    (&["where", "i", "use", "them"], &[Spatial]),
    (&["where", "i", "use", "it"], &[Spatial]),
    (&["where", "i", "use"], &[Spatial]),
    (&["where", "we", "use"], &[Spatial]),
    (&["where", "they", "get", "used"], &[Spatial]),
    (&["closer", "to", "where"], &[Spatial]),
    (&["close", "to", "where"], &[Spatial]),
    (&["near", "to", "where"], &[Spatial]),
    (&["near", "where"], &[Spatial]),
    // habitual convenience
    (&["habitual"], &[Habitual]),
    (&["habit"], &[Habitual]),
    (&["habits"], &[Habitual]),
    (&["convenience"], &[Habitual]),
    (&["convenient"], &[Habitual]),
    (&["conveniently"], &[Habitual]),
    (&["handy"], &[Habitual]),
    (&["handier"], &[Habitual]),
    (&["handiness"], &[Habitual]),
    (&["routine"], &[Habitual]),
    (&["routines"], &[Habitual]),
    (&["reach"], &[Habitual]),
    (&["reachable"], &[Habitual]),
    (&["reaching"], &[Habitual]),
    (&["within", "reach"], &[Habitual]),
    (&["within", "easy", "reach"], &[Habitual]),
    (&["easy", "to", "reach"], &[Habitual]),
    (&["easy", "to", "grab"], &[Habitual]),
    (&["easier", "to", "grab"], &[Habitual]),
    (&["easier", "to", "reach"], &[Habitual]),
    (&["easier", "to", "get", "to"], &[Habitual]),
    (&["grab"], &[Habitual]),
    (&["grabbing"], &[Habitual]),
    (&["quickly"], &[Habitual]),
    (&["grab", "quickly"], &[Habitual]),
    (&["quick", "to", "grab"], &[Habitual]),
    (&["quick", "to", "get"], &[Habitual]),
    (&["easy", "to", "get", "to"], &[Habitual]),
    (&["close", "at", "hand"], &[Habitual]),
    (&["at", "hand"], &[Habitual]),
    (&["to", "hand"], &[Habitual]),
    (&["accessible"], &[Habitual]),
    (&["accessibility"], &[Habitual]),
    (&["access"], &[Habitual]),
    (&["use", "often"], &[Habitual]),
    (&["use", "most"], &[Habitual]),
    (&["used", "often"], &[Habitual]),
    (&["frequently", "used"], &[Habitual]),
    (&["usage"], &[Habitual]),
    (&["ergonomic"], &[Habitual]),
    (&["ergonomics"], &[Habitual]),
    (&["bending"], &[Habitual]),
    (&["stretching"], &[Habitual]),
    // semantic coherence
    (&["semantic"], &[Semantic]),
    (&["semantics"], &[Semantic]),
    (&["semantically"], &[Semantic]),
    (&["coherence"], &[Semantic]),
    (&["coherent"], &[Semantic]),
    (&["group"], &[Semantic]),
    (&["groups"], &[Semantic]),
    (&["grouping"], &[Semantic]),
    (&["grouped"], &[Semantic]),
    (&["together"], &[Semantic]),
    (&["related"], &[Semantic]),
    (&["similar"], &[Semantic]),
    (&["categories"], &[Semantic]),
    (&["category"], &[Semantic]),
    (&["categorised"], &[Semantic]),
    (&["categorized"], &[Semantic]),
    (&["sorted"], &[Semantic]),
    (&["sorting"], &[Semantic]),
    (&["belong", "together"], &[Semantic]),
    (&["go", "together"], &[Semantic]),
    (&["where", "they", "belong"], &[Semantic, Commonsense]),
    (&["where", "it", "belongs"], &[Semantic, Commonsense]),
    (&["where", "things", "belong"], &[Semantic, Commonsense]),
    (&["like", "with", "like"], &[Semantic]),
    (&["same", "kind"], &[Semantic]),
    (&["by", "kind"], &[Semantic]),
    (&["by", "type"], &[Semantic]),
    (&["matching"], &[Semantic]),
    (&["associated"], &[Semantic]),
    // commonsense appropriateness
    (&["commonsense"], &[Commonsense]),
    (&["common", "sense"], &[Commonsense]),
    (&["other", "people"], &[Commonsense]),
    (&["people"], &[Commonsense]),
    (&["expect"], &[Commonsense]),
    (&["expected"], &[Commonsense]),
    (&["expects"], &[Commonsense]),
    (&["expectation"], &[Commonsense]),
    (&["expectations"], &[Commonsense]),
    (&["normal"], &[Commonsense]),
    (&["normally"], &[Commonsense]),
    (&["usual"], &[Commonsense]),
    (&["conventional"], &[Commonsense]),
    (&["convention"], &[Commonsense]),
    (&["conventions"], &[Commonsense]),
    (&["typical"], &[Commonsense]),
    (&["typically"], &[Commonsense]),
    (&["what", "most", "people"], &[Commonsense]),
    (&["appropriate"], &[Commonsense]),
    (&["appropriateness"], &[Commonsense]),
    (&["everyone"], &[Commonsense]),
    (&["everybody"], &[Commonsense]),
    (&["others"], &[Commonsense]),
    (&["guests"], &[Commonsense]),
    (&["guest"], &[Commonsense]),
    (&["visitors"], &[Commonsense]),
    (&["visitor"], &[Commonsense]),
    (&["neighbours"], &[Commonsense]),
    (&["neighbors"], &[Commonsense]),
    (&["appearance"], &[Commonsense]),
    (&["appearances"], &[Commonsense]),
    (&["looks"], &[Commonsense]),
    (&["how", "it", "looks"], &[Commonsense]),
    (&["how", "things", "look"], &[Commonsense]),
    (&["proper"], &[Commonsense]),
    (&["properly"], &[Commonsense]),
    (&["standard"], &[Commonsense]),
    (&["traditional"], &[Commonsense]),
    (&["social"], &[Commonsense]),
    (&["socially"], &[Commonsense]),
    (&["etiquette"], &[Commonsense]),
    (&["presentable"], &[Commonsense]),
    (&["anyone"], &[Commonsense]),
    (&["anybody"], &[Commonsense]),
    (&["would", "look", "for"], &[Commonsense]),
    (&["expect", "to", "find"], &[Commonsense]),
    (&["able", "to", "find"], &[Commonsense]),
    (&["can", "find"], &[Commonsense]),
    (&["find", "things"], &[Commonsense]),
    // words that could mean two constructs: ask
    (&["tidy"], &[Semantic, Commonsense]),
    (&["tidier"], &[Semantic, Commonsense]),
    (&["tidiness"], &[Semantic, Commonsense]),
    (&["tidily"], &[Semantic, Commonsense]),
    (&["neat"], &[Semantic, Commonsense]),
    (&["neater"], &[Semantic, Commonsense]),
    (&["neatness"], &[Semantic, Commonsense]),
    (&["neatly"], &[Semantic, Commonsense]),
    (&["orderly"], &[Semantic, Commonsense]),
    (&["organised"], &[Semantic, Commonsense]),
    (&["organized"], &[Semantic, Commonsense]),
    (&["organisation"], &[Semantic, Commonsense]),
    (&["organization"], &[Semantic, Commonsense]),
    (&["organising"], &[Semantic, Commonsense]),
    (&["organizing"], &[Semantic, Commonsense]),
    (&["messy"], &[Semantic, Commonsense]),
    (&["mess"], &[Semantic, Commonsense]),
    (&["clutter"], &[Semantic, Commonsense]),
    (&["cluttered"], &[Semantic, Commonsense]),
    (&["efficient"], &[Spatial, Habitual]),
    (&["efficiency"], &[Spatial, Habitual]),
    (&["efficiently"], &[Spatial, Habitual]),
    (&["sensible"], &[Spatial, Commonsense]),
    (&["natural"], &[Spatial, Commonsense]),
    (&["naturally"], &[Spatial, Commonsense]),
    (&["close", "by"], &[Spatial, Habitual]),
    (&["logical"], &[Spatial, Semantic]),
    (&["makes", "sense"], &[Spatial, Semantic]),
];

/// A construct named in an utterance: one, or (more than one) a word that could mean
/// either, starting at token `start`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Mention {
    pub constructs: Vec<Construct>,
    pub start: usize,
}

/// Mark the first match of each pattern as consumed; whether any matched.
pub(super) fn consume(w: &[&str], used: &mut [bool], patterns: &[&[&str]]) -> bool {
    let mut any = false;
    let mut sorted: Vec<&[&str]> = patterns.to_vec();
    sorted.sort_by_key(|p| std::cmp::Reverse(p.len()));
    for p in sorted {
        if p.len() > w.len() || p.is_empty() {
            continue;
        }
        for i in 0..=w.len() - p.len() {
            if w[i..i + p.len()] == *p && !used[i..i + p.len()].iter().any(|&u| u) {
                used[i..i + p.len()].iter_mut().for_each(|u| *u = true);
                any = true;
            }
        }
    }
    any
}

/// The constructs named in `w` by the lexicon, in order, marking their words used
/// (single-letter codes only count in "s 0.5" forms, elsewhere).
pub(super) fn mentions(w: &[&str], used: &mut [bool]) -> Vec<Mention> {
    let mut entries: Vec<&(&[&str], &[Construct])> = LEXICON.iter().collect();
    entries.sort_by_key(|(p, _)| std::cmp::Reverse(p.len()));
    let mut found: Vec<Mention> = Vec::new();
    for (pat, cs) in entries {
        if pat.len() > w.len() {
            continue;
        }
        for i in 0..=w.len() - pat.len() {
            if w[i..i + pat.len()] == **pat && !used[i..i + pat.len()].iter().any(|&u| u) {
                used[i..i + pat.len()].iter_mut().for_each(|u| *u = true);
                found.push(Mention {
                    constructs: cs.to_vec(),
                    start: i,
                });
            }
        }
    }
    found.sort_by_key(|m| m.start);
    // The same construct twice is one mention; a clear mention settles an ambiguous one
    // that includes it ("tidy and grouped" → semantic).
    let clear: Vec<Construct> = found
        .iter()
        .filter(|m| m.constructs.len() == 1)
        .map(|m| m.constructs[0])
        .collect();
    let mut out: Vec<Mention> = Vec::new();
    for m in found {
        let settled = m.constructs.len() > 1 && m.constructs.iter().any(|c| clear.contains(c));
        if !settled && !out.iter().any(|o| o.constructs == m.constructs) {
            out.push(m);
        }
    }
    out
}

/// The construct a description in the person's words is about, by similarity: one, or
/// two that are too close to choose between; `None` when nothing is similar enough (or
/// there are no vectors).
pub(super) fn described(cx: &Context, words: &[&str]) -> Option<Vec<Construct>> {
    // One stray word ("think", "showroom") is no description.
    if words.len() < 2 {
        return None;
    }
    let text = join(words);
    let ranked = constructs_by_similarity(cx.vectors, &text)?;
    let t = cx.vectors.thresholds();
    let (best, top) = *ranked.first()?;
    if top < t.construct_floor {
        return None;
    }
    let close: Vec<Construct> = ranked
        .iter()
        .take_while(|(_, s)| top - s < t.construct_margin)
        .map(|(c, _)| *c)
        .take(2)
        .collect();
    Some(if close.len() > 1 { close } else { vec![best] })
}
