//! The fuzz harness in CI (issue 9): a fixed-seed run over mutants of every bundled design
//! (`tests/fuzz_support`). No panic, no non-finite number in any result or rendering, every
//! problem with its key. The long run is `cargo run --release --example fuzz -- --cases N`.

mod fuzz_support;

use std::path::Path;

use fuzz_support::{
    Outcome, campaign, campaign_threads, campaign_with, non_finite_word, non_finite_words, run_case,
    without_non_finite_words,
};

/// The binary's allocator (src/main.rs), as in examples/fuzz.rs.
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

/// Cases per CI run: a few thousand in seconds (most mutants are refused by the reader).
const CASES: u64 = 2000;

#[test]
fn mutated_designs_never_panic_nor_print_non_finite_numbers() {
    let t = campaign(0x00C0_FFEE, CASES, 0, 10);
    let shown: Vec<String> = t
        .failures
        .iter()
        .map(|(file, case, reason, text)| format!("{file} case {case}: {reason}\n--- mutant ---\n{text}\n"))
        .collect();
    assert_eq!(t.failed, 0, "{} of {} cases failed:\n{}", t.failed, t.cases, shown.join("\n"));
    // The campaign reached every stage: some mutants were read and analysed, some refused.
    assert!(t.analysed > 0 && t.invalid > 0 && t.syntax > 0, "{t:?}");
}

#[test]
fn every_bundled_design_runs_clean() {
    for s in fuzz_support::seeds() {
        let r = run_case(&s.text, s.path.parent().unwrap());
        assert_eq!(r, Ok(Outcome::Analysed), "{}", s.path.display());
    }
}

#[test]
fn the_non_finite_word_finder_finds_words_only() {
    assert_eq!(non_finite_word("S_H = NaN"), Some("NaN"));
    assert_eq!(non_finite_word("│ inf │"), Some("inf"));
    assert_eq!(non_finite_word("-inf,"), Some("inf"));
    assert_eq!(non_finite_word("information, infinite, nano, financial"), None);
    assert_eq!(non_finite_word("Infinity"), Some("Infinity"));
    assert_eq!(non_finite_word("x=nan"), Some("nan"));
    assert_eq!(non_finite_word("inf_x, x_inf, 2inf, infinity, NaNa, éinf, infé"), None);
    assert_eq!(non_finite_word("(inf)"), Some("inf"));
    assert_eq!(non_finite_word(""), None);
    assert_eq!(non_finite_word("n"), None);
    assert_eq!(non_finite_word("N"), None);
}

#[test]
fn the_one_pass_finder_finds_every_word_where_a_search_per_word_does() {
    // The reference: each word searched for on its own, with the word test of `word_at` before
    // the one-pass finder (issue 9's harness, d304a21).
    fn per_word(text: &str) -> Vec<(usize, &'static str)> {
        let mut found = Vec::new();
        for w in ["NaN", "nan", "inf", "Infinity"] {
            let mut from = 0;
            while let Some(i) = text[from..].find(w) {
                let at = from + i;
                let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
                if !word(text[..at].chars().next_back()) && !word(text[at + w.len()..].chars().next()) {
                    found.push((at, w));
                }
                from = at + w.len();
            }
        }
        found.sort();
        found
    }
    // Texts made of the words, their near misses and separators, from a fixed generator.
    let parts = [
        "NaN", "nan", "inf", "Infinity", "-inf", "n", "N", "a", "i", "f", "_", " ", ",", "é", "│", "na", "in", "nf",
        "NaNa", "innan", "\n", "
", "nan_", "1", "Inf",
    ];
    let mut rng = fuzz_support::Rng::new(9);
    for _ in 0..20_000 {
        let text: String = (0..1 + rng.below(12)).map(|_| parts[rng.below(parts.len())]).collect();
        let one_pass: Vec<(usize, &str)> = non_finite_words(&text).collect();
        assert_eq!(one_pass, per_word(&text), "{text:?}");
        assert_eq!(non_finite_word(&text), one_pass.first().map(|w| w.1), "{text:?}");
        let cleaned = without_non_finite_words(&text);
        assert_eq!(non_finite_word(&cleaned), None, "{text:?} → {cleaned:?}");
    }
}

#[test]
fn the_shared_document_renders_as_each_format_does() {
    // run_case renders each format from one document; the CLI calls each format's entry point.
    for s in fuzz_support::seeds() {
        let dir = s.path.parent().unwrap();
        let (public, harness) =
            (fuzz_support::public_renderings(&s.text, dir), fuzz_support::harness_renderings(&s.text, dir));
        assert_eq!(public.len(), harness.len(), "{}", s.path.display());
        for (k, (p, h)) in public.iter().zip(&harness).enumerate() {
            assert!(p == h, "{}: rendering {k} differs", s.path.display());
        }
    }
}

#[test]
fn the_tally_and_the_failures_are_the_same_for_any_thread_count() {
    // A runner that fails about one case in three, from the mutant's text, so that the failure
    // list is long and its order shows; blocks of cases finish out of order on 3 and 7 threads.
    fn judged(text: &str, _: &Path) -> Result<Outcome, String> {
        let h = text.bytes().fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b)));
        match h % 6 {
            0 | 1 => Err(format!("failure {h}")),
            2 => Ok(Outcome::Syntax),
            3 => Ok(Outcome::Invalid),
            _ => Ok(Outcome::Analysed),
        }
    }
    let one = campaign_with(5, 700, 3, 40, 1, judged);
    assert!(one.failed > 100 && one.failures.len() == 40, "{}", one.failed);
    assert!(one.failures.windows(2).all(|w| w[0].1 < w[1].1), "failures in case order");
    for threads in [2, 3, 7] {
        assert_eq!(campaign_with(5, 700, 3, 40, threads, judged).outcome(), one.outcome(), "{threads} threads");
    }
    // And the real harness on a few cases.
    assert_eq!(campaign_threads(11, 120, 0, 10, 3).outcome(), campaign(11, 120, 0, 10).outcome());
}

#[test]
fn a_non_finite_word_in_the_design_text_alone_is_not_a_failure() {
    // Case 660952 of the long run (seed 9): a byte edit wrote "inf" into a comment, which the
    // Markdown and HTML reports reprint; that is the user's text, not a computed value.
    assert_eq!(without_non_finite_words("# inf and NaN, information\nx = 1"), "# n_a and n_a, information\nx = 1");
    let s = fuzz_support::seeds().into_iter().find(|s| s.path.ends_with("ngw.toml")).unwrap();
    let text = format!("# a comment with inf and NaN in it\n{}", s.text);
    assert_eq!(run_case(&text, s.path.parent().unwrap()), Ok(Outcome::Analysed));
}

#[test]
fn a_bore_beyond_the_root_refused_with_its_key_is_not_a_failure() {
    // Case 22167 of the 200 000-case run at 46686dd (seed 0xC0FFEE): the wheel's bore scaled by
    // 10 lies beyond its root circle; the pair's body check refuses it naming the key, the value
    // and the bound (issue 9 item 6), which the harness had counted as an unnamed refusal.
    let s = fuzz_support::seeds().into_iter().find(|s| s.path.ends_with("kisssoft-helical-pair-24-95.toml")).unwrap();
    assert!(s.text.contains("bore_diameter_mm = 1193.32"));
    let text = s.text.replacen("bore_diameter_mm = 1193.32", "bore_diameter_mm = 11933.2", 1);
    assert_eq!(run_case(&text, s.path.parent().unwrap()), Ok(Outcome::NonFiniteRefused));
    // A refusal naming nothing still fails.
    assert!(!fuzz_support::names_its_field_and_inputs("fuzz.toml: something went wrong; give up"));
    assert!(!fuzz_support::names_its_field_and_inputs("fuzz.toml: the gear has no rim = bad"));
}
