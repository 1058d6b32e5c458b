//! BERT uncased WordPiece, driven by a Hugging Face `tokenizer.json`: the same
//! normaliser, pre-tokeniser and greedy longest-match-first WordPiece as the `tokenizers`
//! library's `BertNormalizer`, `BertPreTokenizer` and `WordPiece` model, and the
//! `[CLS] … [SEP]` template of sentence-transformers.
//!
//! - Added tokens (`[CLS]`, `[MASK]`, …) that occur literally in the text are matched
//!   first, on the raw text, as the library does.
//! - Normaliser: clean text (drop NUL, U+FFFD and control characters; every whitespace
//!   character becomes a space), a space on each side of a CJK ideograph, strip accents
//!   (NFD, then drop non-spacing marks; on when `strip_accents` is null and `lowercase`
//!   is on, as in the original BERT), lower-case (per character).
//! - Pre-tokeniser: split on whitespace (dropped) and punctuation (each its own word):
//!   ASCII punctuation plus Unicode P*.
//! - WordPiece: greedy longest match from the left, `##` for continuations; a word longer
//!   than `max_input_chars_per_word`, or one that cannot be covered, becomes `[UNK]`.

use super::unicode_tables::{is_nonspacing_mark, is_other, is_punctuation};
use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;
use unicode_normalization::UnicodeNormalization;

/// A BERT WordPiece tokenizer.
#[derive(Debug, Clone)]
pub struct WordPiece {
    vocab: HashMap<String, u32>,
    /// Longest vocabulary entry, in characters (without the continuation prefix): no
    /// longer candidate can match.
    longest: usize,
    added: Vec<(String, u32)>,
    prefix: String,
    max_input_chars_per_word: usize,
    clean_text: bool,
    handle_chinese_chars: bool,
    strip_accents: bool,
    lowercase: bool,
    unk: u32,
    cls: u32,
    sep: u32,
    pad: u32,
}

impl WordPiece {
    /// Parse `tokenizer.json` text; `file` names it in errors.
    pub fn from_json(text: &str, file: &Path) -> Result<Self, super::error::EmbedError> {
        let bad = |d: String| super::error::EmbedError::bad_file(file, d);
        let v: Value = serde_json::from_str(text)
            .map_err(|e| bad(format!("not valid JSON ({e}); is it a tokenizer.json?")))?;
        let model = v
            .get("model")
            .ok_or_else(|| bad("no \"model\" section".into()))?;
        match model.get("type").and_then(Value::as_str) {
            Some("WordPiece") | None => {}
            Some(other) => {
                return Err(bad(format!(
                    "the tokenizer model is {other:?}, not WordPiece (a different model family?)"
                )));
            }
        }
        let vocab_v = model
            .get("vocab")
            .and_then(Value::as_object)
            .ok_or_else(|| bad("model.vocab is missing or not a map".into()))?;
        let mut vocab = HashMap::with_capacity(vocab_v.len());
        let mut longest = 0;
        for (tok, id) in vocab_v {
            let id = id
                .as_u64()
                .and_then(|i| u32::try_from(i).ok())
                .ok_or_else(|| bad(format!("model.vocab[{tok:?}] is not a token id")))?;
            longest = longest.max(tok.chars().count());
            vocab.insert(tok.clone(), id);
        }
        if vocab.is_empty() {
            return Err(bad("model.vocab is empty".into()));
        }
        let str_of = |key: &str, default: &str| -> String {
            model
                .get(key)
                .and_then(Value::as_str)
                .unwrap_or(default)
                .to_string()
        };
        let unk_token = str_of("unk_token", "[UNK]");
        let prefix = str_of("continuing_subword_prefix", "##");
        let max_input_chars_per_word = model
            .get("max_input_chars_per_word")
            .and_then(Value::as_u64)
            .map_or(100, |n| n.min(100_000) as usize);

        let n = match v.get("normalizer") {
            Some(Value::Null) | None => {
                return Err(bad(
                    "no normalizer: whereto expects BERT's (BertNormalizer)".into(),
                ));
            }
            Some(n) => n,
        };
        let ty = n.get("type").and_then(Value::as_str).unwrap_or("");
        if ty != "BertNormalizer" {
            return Err(bad(format!(
                "normalizer {ty:?} is not supported (whereto implements BertNormalizer)"
            )));
        }
        let flag = |k: &str| n.get(k).and_then(Value::as_bool);
        let clean_text = flag("clean_text").unwrap_or(true);
        let handle_chinese_chars = flag("handle_chinese_chars").unwrap_or(true);
        let lowercase = flag("lowercase").unwrap_or(true);
        // null: decided by `lowercase`, as in the original BERT.
        let strip_accents = flag("strip_accents").unwrap_or(lowercase);
        if let Some(p) = v.get("pre_tokenizer").filter(|p| !p.is_null()) {
            let ty = p.get("type").and_then(Value::as_str).unwrap_or("");
            if ty != "BertPreTokenizer" {
                return Err(bad(format!(
                    "pre-tokenizer {ty:?} is not supported (whereto implements BertPreTokenizer)"
                )));
            }
        }

        let id_of = |t: &str| {
            vocab
                .get(t)
                .copied()
                .ok_or_else(|| bad(format!("the vocabulary has no {t} token")))
        };
        let unk = id_of(&unk_token)?;
        let cls = id_of("[CLS]")?;
        let sep = id_of("[SEP]")?;
        let pad = id_of("[PAD]")?;

        let mut added = Vec::new();
        if let Some(list) = v.get("added_tokens").and_then(Value::as_array) {
            for t in list {
                let content = t.get("content").and_then(Value::as_str);
                let id = t
                    .get("id")
                    .and_then(Value::as_u64)
                    .and_then(|i| u32::try_from(i).ok());
                if let (Some(c), Some(id)) = (content, id)
                    && !c.is_empty()
                {
                    added.push((c.to_string(), id));
                }
            }
        }
        // Longest first, so "[MASK]" wins over a shorter token it starts with.
        added.sort_by(|a, b| b.0.len().cmp(&a.0.len()).then(a.0.cmp(&b.0)));

        Ok(WordPiece {
            vocab,
            longest,
            added,
            prefix,
            max_input_chars_per_word,
            clean_text,
            handle_chinese_chars,
            strip_accents,
            lowercase,
            unk,
            cls,
            sep,
            pad,
        })
    }

    /// The largest token id (for checking it against the embedding matrix).
    pub fn max_id(&self) -> u32 {
        let v = self.vocab.values().copied().max().unwrap_or(0);
        let a = self.added.iter().map(|(_, id)| *id).max().unwrap_or(0);
        v.max(a)
    }

    /// The `[PAD]` id.
    pub fn pad_id(&self) -> u32 {
        self.pad
    }

    /// Token ids of `text` as the model sees it: `[CLS]`, at most `max_len - 2` word
    /// pieces, `[SEP]` (sentence-transformers truncates the same way).
    pub fn encode(&self, text: &str, max_len: usize) -> Vec<u32> {
        let keep = max_len.saturating_sub(2);
        let mut ids = Vec::with_capacity(16);
        ids.push(self.cls);
        let mut pieces = Vec::new();
        for segment in self.split_added(text) {
            match segment {
                Segment::Added(id) => pieces.push(id),
                Segment::Text(t) => self.tokenize_into(t, &mut pieces),
            }
            if pieces.len() >= keep {
                break;
            }
        }
        pieces.truncate(keep);
        ids.extend(pieces);
        ids.push(self.sep);
        ids
    }

    /// The word pieces of `text` (no special tokens), as strings; for tests and debugging.
    pub fn tokens(&self, text: &str) -> Vec<String> {
        let by_id: HashMap<u32, &str> =
            self.vocab.iter().map(|(t, id)| (*id, t.as_str())).collect();
        let ids = self.encode(text, usize::MAX);
        ids[1..ids.len() - 1]
            .iter()
            .map(|id| by_id.get(id).copied().unwrap_or("?").to_string())
            .collect()
    }

    fn split_added<'a>(&self, text: &'a str) -> Vec<Segment<'a>> {
        if self.added.is_empty() {
            return vec![Segment::Text(text)];
        }
        let mut out = Vec::new();
        let mut start = 0;
        let mut i = 0;
        while i < text.len() {
            let rest = &text[i..];
            if let Some((tok, id)) = self
                .added
                .iter()
                .find(|(t, _)| rest.starts_with(t.as_str()))
            {
                if start < i {
                    out.push(Segment::Text(&text[start..i]));
                }
                out.push(Segment::Added(*id));
                i += tok.len();
                start = i;
            } else {
                i += rest.chars().next().map_or(1, char::len_utf8);
            }
        }
        if start < text.len() {
            out.push(Segment::Text(&text[start..]));
        }
        out
    }

    /// Normalise, pre-tokenise and WordPiece one stretch of text.
    fn tokenize_into(&self, text: &str, out: &mut Vec<u32>) {
        let normalized = self.normalize(text);
        let mut word = String::new();
        for c in normalized.chars() {
            if c.is_whitespace() {
                self.flush_word(&mut word, out);
            } else if is_bert_punctuation(c) {
                self.flush_word(&mut word, out);
                word.push(c);
                self.flush_word(&mut word, out);
            } else {
                word.push(c);
            }
        }
        self.flush_word(&mut word, out);
    }

    fn normalize(&self, text: &str) -> String {
        let mut s = String::with_capacity(text.len() + 8);
        for c in text.chars() {
            if self.clean_text {
                if c == '\0' || c == '\u{FFFD}' || is_control(c) {
                    continue;
                }
                if is_whitespace(c) {
                    s.push(' ');
                    continue;
                }
            }
            if self.handle_chinese_chars && is_chinese_char(c) {
                s.push(' ');
                s.push(c);
                s.push(' ');
            } else {
                s.push(c);
            }
        }
        if self.strip_accents {
            s = s.nfd().filter(|c| !is_nonspacing_mark(*c)).collect();
        }
        if self.lowercase {
            // Per character, as the tokenizers library does (no final-sigma rule).
            s = s.chars().flat_map(char::to_lowercase).collect();
        }
        s
    }

    fn flush_word(&self, word: &mut String, out: &mut Vec<u32>) {
        if word.is_empty() {
            return;
        }
        self.wordpiece(word, out);
        word.clear();
    }

    fn wordpiece(&self, word: &str, out: &mut Vec<u32>) {
        let chars: Vec<(usize, char)> = word.char_indices().collect();
        if chars.len() > self.max_input_chars_per_word {
            out.push(self.unk);
            return;
        }
        let byte_at = |i: usize| chars.get(i).map_or(word.len(), |(b, _)| *b);
        let mut pieces = Vec::new();
        let mut start = 0;
        let mut candidate = String::new();
        while start < chars.len() {
            let mut end = chars.len().min(start + self.longest);
            let mut found = None;
            while end > start {
                candidate.clear();
                if start > 0 {
                    candidate.push_str(&self.prefix);
                }
                candidate.push_str(&word[byte_at(start)..byte_at(end)]);
                if let Some(id) = self.vocab.get(candidate.as_str()) {
                    found = Some(*id);
                    break;
                }
                end -= 1;
            }
            match found {
                Some(id) => {
                    pieces.push(id);
                    start = end;
                }
                None => {
                    out.push(self.unk);
                    return;
                }
            }
        }
        out.extend(pieces);
    }
}

enum Segment<'a> {
    Added(u32),
    Text(&'a str),
}

/// BERT's punctuation: all ASCII punctuation (including `$ + < = > ^ \` | ~`, which
/// Unicode calls symbols) and Unicode P*.
fn is_bert_punctuation(c: char) -> bool {
    c.is_ascii_punctuation() || is_punctuation(c)
}

fn is_whitespace(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r') || c.is_whitespace()
}

fn is_control(c: char) -> bool {
    !matches!(c, '\t' | '\n' | '\r') && is_other(c)
}

/// The CJK ideograph blocks of the original BERT.
fn is_chinese_char(c: char) -> bool {
    matches!(c as u32,
        0x4E00..=0x9FFF
        | 0x3400..=0x4DBF
        | 0x20000..=0x2A6DF
        | 0x2A700..=0x2B73F
        | 0x2B740..=0x2B81F
        | 0x2B920..=0x2CEAF
        | 0xF900..=0xFAFF
        | 0x2F800..=0x2FA1F)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tiny tokenizer.json in the real file's shape.
    fn tiny() -> WordPiece {
        let vocab = [
            "[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", "un", "##aff", "##able", "hello",
            "world", "!", ",", "cafe", "a", "##b", "$", "野", "口", "the", "kettle", "##s",
        ];
        let map: serde_json::Map<String, Value> = vocab
            .iter()
            .enumerate()
            .map(|(i, t)| (t.to_string(), Value::from(i)))
            .collect();
        let json = serde_json::json!({
            "added_tokens": [{"id": 4, "content": "[MASK]", "special": true}],
            "normalizer": {"type": "BertNormalizer", "clean_text": true,
                "handle_chinese_chars": true, "strip_accents": null, "lowercase": true},
            "pre_tokenizer": {"type": "BertPreTokenizer"},
            "model": {"type": "WordPiece", "unk_token": "[UNK]",
                "continuing_subword_prefix": "##", "max_input_chars_per_word": 9, "vocab": map}
        });
        WordPiece::from_json(&json.to_string(), Path::new("tokenizer.json")).unwrap()
    }

    #[test]
    fn greedy_longest_match_and_specials() {
        let t = tiny();
        assert_eq!(t.encode("unaffable", 512), vec![2, 5, 6, 7, 3]);
        assert_eq!(t.tokens("Hello, WORLD!"), ["hello", ",", "world", "!"]);
        // A word that cannot be covered is one [UNK]; so is an over-long one.
        assert_eq!(t.tokens("unx hello"), ["[UNK]", "hello"]);
        assert_eq!(t.tokens("abbbbbbbbb"), ["[UNK]"]);
        assert_eq!(
            t.tokens("abbbbbbbb"),
            ["a", "##b", "##b", "##b", "##b", "##b", "##b", "##b", "##b"]
        );
        assert_eq!(t.tokens("kettles"), ["kettle", "##s"]);
    }

    #[test]
    fn normaliser_cleans_accents_cjk_and_controls() {
        let t = tiny();
        assert_eq!(t.tokens("Café"), ["cafe"]);
        assert_eq!(t.tokens("CAFE\u{301}"), ["cafe"]);
        assert_eq!(t.tokens("hello\u{7}world"), ["[UNK]"]);
        assert_eq!(
            t.tokens("hello\u{200B}\tworld\u{A0}!"),
            ["hello", "world", "!"]
        );
        assert_eq!(t.tokens("hello\u{A0}world"), ["hello", "world"]);
        assert_eq!(t.tokens("野口"), ["野", "口"]);
        assert_eq!(t.tokens("$hello"), ["$", "hello"]);
        assert_eq!(t.tokens("   "), Vec::<String>::new());
    }

    #[test]
    fn added_tokens_match_raw_text_and_truncation_keeps_the_ends() {
        let t = tiny();
        assert_eq!(t.encode("the [MASK] kettle", 512), vec![2, 18, 4, 19, 3]);
        assert_eq!(t.encode("the [mask]", 512), vec![2, 18, 1, 1, 1, 3]);
        let ids = t.encode("hello hello hello hello", 4);
        assert_eq!(ids, vec![2, 8, 8, 3]);
        assert_eq!(t.encode("", 256), vec![2, 3]);
    }

    #[test]
    fn foreign_files_are_errors() {
        let p = Path::new("t.json");
        for bad in [
            "not json",
            "{}",
            r#"{"model": {"type": "BPE", "vocab": {}}}"#,
            r#"{"normalizer": {"type": "BertNormalizer"}, "model": {"vocab": {"a": 0}}}"#,
            r#"{"normalizer": {"type": "NFC"}, "model": {"vocab": {"[UNK]": 0}}}"#,
            r#"{"normalizer": {"type": "BertNormalizer"}, "model": {"vocab": {"[UNK]": -1}}}"#,
        ] {
            assert!(WordPiece::from_json(bad, p).is_err(), "{bad}");
        }
    }
}
