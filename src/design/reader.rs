//! A reader over a parsed TOML table that collects every problem in one pass.
//!
//! serde's `deny_unknown_fields` stops at the first problem and cannot suggest the nearest key,
//! so the design file is read key by key: each read records the key as known, checks its type
//! and range, and files a [`Problem`] instead of returning early. `finish` then reports every key
//! that no read asked for, with the nearest valid key suggested.

use std::cell::RefCell;
use std::fmt;

use toml::{Table, Value};

pub use crate::error::Problem;

/// An allowed interval for a number; `None` ends are open to infinity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    lo: Option<(f64, bool)>,
    hi: Option<(f64, bool)>,
}

impl Range {
    /// x > lo
    pub const fn gt(lo: f64) -> Self {
        Range { lo: Some((lo, false)), hi: None }
    }
    /// x >= lo
    pub const fn ge(lo: f64) -> Self {
        Range { lo: Some((lo, true)), hi: None }
    }
    /// lo < x <= hi
    pub(crate) const fn gt_le(lo: f64, hi: f64) -> Self {
        Range { lo: Some((lo, false)), hi: Some((hi, true)) }
    }
    /// lo <= x <= hi
    pub(crate) const fn ge_le(lo: f64, hi: f64) -> Self {
        Range { lo: Some((lo, true)), hi: Some((hi, true)) }
    }
    /// lo < x < hi
    pub const fn gt_lt(lo: f64, hi: f64) -> Self {
        Range { lo: Some((lo, false)), hi: Some((hi, false)) }
    }
    /// lo <= x < hi
    pub(crate) const fn ge_lt(lo: f64, hi: f64) -> Self {
        Range { lo: Some((lo, true)), hi: Some((hi, false)) }
    }

    /// Whether `x` lies in the range.
    pub fn contains(&self, x: f64) -> bool {
        let lo_ok = match self.lo {
            None => true,
            Some((l, true)) => x >= l,
            Some((l, false)) => x > l,
        };
        let hi_ok = match self.hi {
            None => true,
            Some((h, true)) => x <= h,
            Some((h, false)) => x < h,
        };
        lo_ok && hi_ok
    }
}

impl Range {
    /// The range after "a number": `in [0.1, 10]` for an interval, `> 0` for a half-line.
    pub(crate) fn phrase(&self) -> String {
        if self.lo.is_some() && self.hi.is_some() { format!("in {self}") } else { self.to_string() }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.lo, self.hi) {
            (None, None) => write!(f, "any finite number"),
            (Some((l, incl)), None) => write!(f, "{} {}", if incl { ">=" } else { ">" }, l),
            (None, Some((h, incl))) => write!(f, "{} {}", if incl { "<=" } else { "<" }, h),
            (Some((l, li)), Some((h, hi))) => {
                write!(f, "{}{}, {}{}", if li { "[" } else { "(" }, l, h, if hi { "]" } else { ")" })
            }
        }
    }
}

/// Collects problems and the keys that fell back to their defaults.
#[derive(Debug, Default)]
pub struct Reader {
    problems: RefCell<Vec<Problem>>,
    defaulted: RefCell<Vec<String>>,
    base: std::path::PathBuf,
}

impl Reader {
    /// A reader whose relative file names resolve against `base` (the design file's folder).
    pub(crate) fn with_base(base: &std::path::Path) -> Self {
        Reader { base: base.to_path_buf(), ..Default::default() }
    }

    /// The folder relative file names resolve against.
    pub(crate) fn base_dir(&self) -> &std::path::Path {
        &self.base
    }

    /// Files a problem.
    pub fn problem(&self, key: impl Into<String>, value: Option<&Value>, message: impl Into<String>) {
        self.problem_of(crate::error::ProblemKind::Other, key, value, message);
    }

    /// Records a problem of `kind` (a bad value, an unknown or a missing key).
    pub fn problem_of(
        &self,
        kind: crate::error::ProblemKind,
        key: impl Into<String>,
        value: Option<&Value>,
        message: impl Into<String>,
    ) {
        self.problems.borrow_mut().push(Problem {
            key: key.into(),
            value: value.map(show_value),
            message: message.into(),
            kind,
        });
    }

    /// Records a key that took its default (skipped while the pipeline is quiet).
    fn note_default(&self, text: String) {
        if !crate::quiet::quiet() {
            self.defaulted.borrow_mut().push(text);
        }
    }

    /// Whether any problem has been filed so far.
    pub fn has_problems(&self) -> bool {
        !self.problems.borrow().is_empty()
    }

    /// The problems and defaulted keys, in the order found.
    pub(crate) fn into_parts(self) -> (Vec<Problem>, Vec<String>) {
        (self.problems.into_inner(), self.defaulted.into_inner())
    }

    /// A view of a table at a dotted prefix.
    pub fn section<'r, 't>(&'r self, prefix: &str, table: Option<&'t Table>) -> Section<'r, 't> {
        self.section_at(prefix.to_string(), table)
    }

    /// [`Reader::section`] at an owned prefix. An absent table records no key and holds no
    /// index (its `finish` has nothing to report, and every read of it finds nothing).
    fn section_at<'r, 't>(&'r self, prefix: String, table: Option<&'t Table>) -> Section<'r, 't> {
        let (index, known) = match table {
            Some(t) => (t.iter().map(|(k, v)| (k.as_str(), v)).collect(), Vec::with_capacity(32)),
            None => (Vec::new(), Vec::new()),
        };
        Section { reader: self, prefix, table, index, found: std::cell::Cell::new(0), known: RefCell::new(known) }
    }
}

/// Shows a TOML value the way the user wrote it (strings quoted, tables abbreviated).
pub(crate) fn show_value(v: &Value) -> String {
    match v {
        Value::Table(_) => "{ ... }".to_string(),
        Value::Array(a) if a.len() > 6 => format!("[{} items]", a.len()),
        // toml prints 1e307 with 300 digits; a huge or tiny number is shown as written.
        Value::Float(x) if x.is_finite() && *x != 0.0 && !(1e-5..1e16).contains(&x.abs()) => format!("{x:e}"),
        other => other.to_string(),
    }
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// One table of the design file, read key by key.
pub struct Section<'r, 't> {
    reader: &'r Reader,
    prefix: String,
    table: Option<&'t Table>,
    /// The table's entries, looked up by a scan that compares lengths first (issue 14: a
    /// sweep's variant re-reads its sections, and most keys asked for are short and absent;
    /// the map's ordered search compared every key's bytes).
    index: Vec<(&'t str, &'t Value)>,
    /// Which of the first 64 entries of `index` a read found: `finish` passes them without
    /// comparing their keys with every key asked for.
    found: std::cell::Cell<u64>,
    known: RefCell<Vec<&'static str>>,
}

impl<'r, 't> Section<'r, 't> {
    /// The dotted key of `key` in this section.
    pub fn key(&self, key: &str) -> String {
        if self.prefix.is_empty() {
            return key.to_string();
        }
        let mut dotted = String::with_capacity(self.prefix.len() + 1 + key.len());
        dotted.push_str(&self.prefix);
        dotted.push('.');
        dotted.push_str(key);
        dotted
    }

    /// Whether the section exists in the file.
    pub(crate) fn present(&self) -> bool {
        self.table.is_some()
    }

    /// Whether the file sets `key` (and records it as known).
    pub fn has(&self, key: &'static str) -> bool {
        self.get(key).is_some()
    }

    /// The reader behind this section, for cross-field problems.
    pub fn reader(&self) -> &'r Reader {
        self.reader
    }

    fn get(&self, key: &'static str) -> Option<&'t Value> {
        self.table?;
        self.known.borrow_mut().push(key);
        let at = self.index.iter().position(|(k, _)| *k == key)?;
        if at < 64 {
            self.found.set(self.found.get() | 1 << at);
        }
        Some(self.index[at].1)
    }

    /// The raw value of `key`, for messages about cross-field problems.
    pub(crate) fn raw(&self, key: &str) -> Option<&'t Value> {
        self.table.and_then(|t| t.get(key))
    }

    fn number(&self, key: &str, v: &Value, range: Range) -> Option<f64> {
        let x = match v {
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            other => {
                self.reader.problem_of(
                    crate::error::ProblemKind::NotANumber,
                    self.key(key),
                    Some(v),
                    format!("expected a number {}, found {}", range.phrase(), type_name(other)),
                );
                return None;
            }
        };
        if !x.is_finite() {
            self.reader.problem_of(
                crate::error::ProblemKind::Value,
                self.key(key),
                Some(v),
                format!("must be a finite number {}", range.phrase()),
            );
            return None;
        }
        if !range.contains(x) {
            self.reader.problem_of(
                crate::error::ProblemKind::Value,
                self.key(key),
                Some(v),
                format!("out of range; allowed {range}"),
            );
            return None;
        }
        Some(x)
    }

    /// A required number in `range`.
    pub(crate) fn f64_req(&self, key: &'static str, range: Range) -> Option<f64> {
        match self.get(key) {
            Some(v) => self.number(key, v, range),
            None => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Missing,
                    self.key(key),
                    None,
                    format!("missing; a number {} is required", range.phrase()),
                );
                None
            }
        }
    }

    /// An optional number in `range`.
    pub(crate) fn f64_opt(&self, key: &'static str, range: Range) -> Option<f64> {
        self.get(key).and_then(|v| self.number(key, v, range))
    }

    /// A number in `range` with a documented default. A bad value yields the default so that
    /// later checks still run; the problem is filed all the same.
    pub(crate) fn f64_or(&self, key: &'static str, default: f64, range: Range) -> f64 {
        match self.get(key) {
            Some(v) => self.number(key, v, range).unwrap_or(default),
            None => {
                self.reader.note_default(crate::detail!("{} = {}", self.key(key), default));
                default
            }
        }
    }

    fn integer(&self, key: &str, v: &Value, lo: i64, hi: i64) -> Option<u32> {
        match v {
            Value::Integer(i) if (lo..=hi).contains(i) => Some(*i as u32),
            Value::Integer(_) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("out of range; allowed {lo} to {hi}"),
                );
                None
            }
            other => {
                self.reader.problem_of(
                    crate::error::ProblemKind::NotANumber,
                    self.key(key),
                    Some(v),
                    format!("expected a whole number from {lo} to {hi}, found {}", type_name(other)),
                );
                None
            }
        }
    }

    /// An optional whole number in lo..=hi.
    pub(crate) fn u32_opt(&self, key: &'static str, lo: i64, hi: i64) -> Option<u32> {
        self.get(key).and_then(|v| self.integer(key, v, lo, hi))
    }

    /// A whole number in lo..=hi with a default.
    pub(crate) fn u32_or(&self, key: &'static str, default: u32, lo: i64, hi: i64) -> u32 {
        match self.get(key) {
            Some(v) => self.integer(key, v, lo, hi).unwrap_or(default),
            None => {
                self.reader.note_default(crate::detail!("{} = {}", self.key(key), default));
                default
            }
        }
    }

    /// A boolean with a default.
    pub(crate) fn bool_or(&self, key: &'static str, default: bool) -> bool {
        match self.get(key) {
            Some(Value::Boolean(b)) => *b,
            Some(v) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("expected true or false, found {}", type_name(v)),
                );
                default
            }
            None => {
                self.reader.note_default(crate::detail!("{} = {}", self.key(key), default));
                default
            }
        }
    }

    /// A string, or `default` when absent.
    pub(crate) fn string_or(&self, key: &'static str, default: &str) -> String {
        match self.get(key) {
            Some(Value::String(s)) => s.clone(),
            Some(v) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("expected a string, found {}", type_name(v)),
                );
                default.to_string()
            }
            None => default.to_string(),
        }
    }

    /// An optional string.
    pub(crate) fn string_opt(&self, key: &'static str) -> Option<String> {
        match self.get(key) {
            Some(Value::String(s)) => Some(s.clone()),
            Some(v) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("expected a string, found {}", type_name(v)),
                );
                None
            }
            None => None,
        }
    }

    /// One of `choices`; `default` when absent (None makes the key required).
    pub fn choice(
        &self,
        key: &'static str,
        choices: &[&'static str],
        default: Option<&'static str>,
    ) -> Option<&'static str> {
        let allowed = || choices.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(", ");
        match self.get(key) {
            Some(Value::String(s)) => match choices.iter().find(|c| **c == s.as_str()) {
                Some(c) => Some(c),
                None => {
                    let v = Value::String(s.clone());
                    let hint = nearest(s, choices.iter().copied())
                        .map(|n| format!("; did you mean \"{n}\"?"))
                        .unwrap_or_default();
                    self.reader.problem_of(
                        crate::error::ProblemKind::Value,
                        self.key(key),
                        Some(&v),
                        format!("allowed {}{hint}", allowed()),
                    );
                    default
                }
            },
            Some(v) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("expected one of {}, found {}", allowed(), type_name(v)),
                );
                default
            }
            None => match default {
                Some(d) => {
                    self.reader.note_default(crate::detail!("{} = \"{}\"", self.key(key), d));
                    Some(d)
                }
                None => {
                    self.reader.problem_of(
                        crate::error::ProblemKind::Missing,
                        self.key(key),
                        None,
                        format!("missing; one of {} is required", allowed()),
                    );
                    None
                }
            },
        }
    }

    /// A sub-table; absent gives an empty section (its required keys then report as missing).
    pub fn table(&self, key: &'static str) -> Section<'r, 't> {
        let sub = match self.get(key) {
            Some(Value::Table(t)) => Some(t),
            Some(v) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("expected a table [{}], found {}", self.key(key), type_name(v)),
                );
                None
            }
            None => None,
        };
        self.reader.section_at(self.key(key), sub)
    }

    /// An array of tables `[[key]]`; each element is a section named `key[i]`.
    pub fn tables(&self, key: &'static str) -> Vec<Section<'r, 't>> {
        match self.get(key) {
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .filter_map(|(i, item)| {
                    let name = format!("{}[{}]", self.key(key), i);
                    match item {
                        Value::Table(t) => Some(self.reader.section_at(name, Some(t))),
                        other => {
                            self.reader.problem_of(
                                crate::error::ProblemKind::Value,
                                name,
                                Some(other),
                                format!("expected a table, found {}", type_name(other)),
                            );
                            None
                        }
                    }
                })
                .collect(),
            Some(v) => {
                self.reader.problem_of(
                    crate::error::ProblemKind::Value,
                    self.key(key),
                    Some(v),
                    format!("expected an array of tables [[{}]], found {}", self.key(key), type_name(v)),
                );
                Vec::new()
            }
            None => Vec::new(),
        }
    }

    /// Reports every key of the section that no read asked for, with the nearest known key.
    pub(crate) fn finish(&self) {
        if self.table.is_none() {
            return;
        }
        let known = self.known.borrow();
        let found = self.found.get();
        // `index` holds the table's entries in its order.
        for (at, &(k, v)) in self.index.iter().enumerate() {
            if (at < 64 && found & (1 << at) != 0) || known.contains(&k) {
                continue;
            }
            if k.is_empty() || k.contains('.') {
                // A quoted key is one key, whatever it holds: `"vehicle.mass_kg" = 1` under
                // [design] is a key named `vehicle.mass_kg`, not vehicle's mass.
                let shown = self.key(&format!("\"{}\"", k.replace('\\', "\\\\").replace('"', "\\\"")));
                let why = if k.is_empty() {
                    "an empty quoted key is not a key of any section".to_string()
                } else {
                    format!(
                        "a quoted key is one key, so its dots open no sections; write {k} without quotes, \
                         or set each part in its own [section]"
                    )
                };
                self.reader.problem_of(
                    crate::error::ProblemKind::UnknownKey,
                    shown,
                    Some(v),
                    format!("unknown key; {why}"),
                );
                continue;
            }
            let msg = match nearest(k, known.iter().copied()) {
                Some(n) => format!("unknown key; did you mean {}?", self.key(n)),
                None => {
                    let mut names: Vec<&str> = known.iter().copied().collect();
                    names.sort_unstable();
                    names.dedup();
                    format!("unknown key; allowed keys here: {}", names.join(", "))
                }
            };
            self.reader.problem_of(crate::error::ProblemKind::UnknownKey, self.key(k), Some(v), msg);
        }
    }
}

/// The candidate nearest to `word` by edit distance, when it is close enough to be a typo.
pub(crate) fn nearest<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(2);
    candidates
        .map(|c| (levenshtein(&word.to_lowercase(), &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= limit || c.starts_with(word) || word.starts_with(*c))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Levenshtein edit distance (insertions, deletions, substitutions), over chars.
pub(crate) fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_by_hand() {
        // kitten -> sitting: substitute k/s, e/i, insert g = 3 (the textbook example).
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("tread", "tread_m"), 2);
        assert_eq!(levenshtein("", "abc"), 3);
    }

    #[test]
    fn nearest_key_is_suggested() {
        let keys = ["tread_m", "mass_kg", "sprocket_radius_m"];
        assert_eq!(nearest("tread", keys.iter().copied()), Some("tread_m"));
        assert_eq!(nearest("mass_g", keys.iter().copied()), Some("mass_kg"));
        assert_eq!(nearest("colour", keys.iter().copied()), None);
    }

    #[test]
    fn each_problem_carries_its_kind() {
        // The sweep sorts a bad value of its own from a variant's failure by the kind alone.
        use crate::error::ProblemKind::*;
        let t: Table = toml::from_str("a = 5.0\nb = \"x\"\nc = 3\nd = 1.0\nf = 1.0\ng = 2.5").unwrap();
        let r = Reader::default();
        let s = r.section("v", Some(&t));
        s.f64_opt("a", Range::ge_le(0.0, 1.0));
        s.f64_opt("b", Range::ge_le(0.0, 1.0));
        s.choice("c", &["one"], None);
        s.f64_req("e", Range::ge_le(0.0, 1.0));
        s.f64_opt("f", Range::ge_le(0.0, 1.0));
        // A whole number given as 2.5 is not a number of the kind asked for, as "x" is for b.
        s.u32_opt("g", 1, 9);
        s.finish();
        r.problem("v.f", None, "a cross-check with another key");
        let got: Vec<(String, crate::error::ProblemKind)> =
            r.into_parts().0.into_iter().map(|p| (p.key, p.kind)).collect();
        let want = [
            ("v.a", Value),
            ("v.b", NotANumber),
            ("v.c", Value),
            ("v.e", Missing),
            ("v.g", NotANumber),
            ("v.d", UnknownKey),
            ("v.f", Other),
        ];
        assert_eq!(got, want.map(|(k, kind)| (k.to_string(), kind)));
    }

    #[test]
    fn finish_reports_the_keys_no_read_found_in_a_table_of_any_size() {
        // The first 64 entries found are marked by a bit, the rest compared by name: an
        // unknown key is reported on either side of the 64th entry, and a key read is not.
        let text: String = (0..80).map(|i| format!("k{i:02} = {i}\n")).collect();
        let t: Table = toml::from_str(&text).unwrap();
        const ASKED: [&str; 4] = ["k03", "k63", "k64", "k79"];
        let r = Reader::default();
        let s = r.section("v", Some(&t));
        for k in ASKED {
            assert!(s.f64_opt(k, Range::ge(0.0)).is_some());
        }
        s.finish();
        let unknown: Vec<String> = r.into_parts().0.into_iter().map(|p| p.key).collect();
        let want: Vec<String> = (0..80).map(|i| format!("v.k{i:02}")).filter(|k| !ASKED.contains(&&k[2..])).collect();
        assert_eq!(unknown, want);
    }

    #[test]
    fn range_display_and_contains() {
        assert_eq!(Range::gt_le(0.0, 1.0).to_string(), "(0, 1]");
        assert!(Range::gt_le(0.0, 1.0).contains(1.0));
        assert!(!Range::gt_le(0.0, 1.0).contains(0.0));
        assert_eq!(Range::gt(0.0).to_string(), "> 0");
    }
}
