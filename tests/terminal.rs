//! `check` on a terminal (issue 15): the summary first, `--detail`, `--quiet`, every line within
//! 100 columns, colour with `--color` and NO_COLOR, results on stdout and diagnostics on stderr.

mod common;

use std::path::Path;

use common::{root, run_in};
use unicode_width::UnicodeWidthStr;

/// Runs the binary in the repository with `args` and extra environment `env` (NO_COLOR and
/// CLICOLOR_FORCE removed first, so the caller's shell does not leak in).
fn run_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_coupler-design"));
    c.current_dir(root()).args(args).env_remove("NO_COLOR").env_remove("CLICOLOR_FORCE");
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn designs() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(root().join("designs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| Path::new("designs").join(p.file_name().unwrap()).display().to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn no_check_line_exceeds_100_columns_on_any_bundled_design() {
    for d in designs() {
        for extra in [&[][..], &["--detail", "all"][..]] {
            let mut args = vec!["check", d.as_str()];
            args.extend(extra);
            let (code, out, err) = run_in(&root(), &args);
            assert!(code == 0 || code == 1, "{d}: {err}");
            for (i, line) in out.lines().enumerate() {
                assert!(line.width() <= 100, "{d} {extra:?} line {}: {} columns: {line}", i + 1, line.width());
            }
        }
    }
}

#[test]
fn the_summary_comes_first_with_the_failing_checks_and_the_governing_safety() {
    let (code, out, _) = run_in(&root(), &["check", "designs/ngw.toml"]);
    assert_eq!(code, 1);
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[3].starts_with("verdict: FAIL ("), "the verdict after the title block: {out}");
    // Every failing check of the JSON document is in the summary.
    let (_, json, _) = run_in(&root(), &["check", "designs/ngw.toml", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    let failing: Vec<&str> = doc["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["pass"] == false)
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert!(!failing.is_empty());
    for name in &failing {
        assert!(out.contains(name), "{name} missing from the summary");
    }
    assert!(out.contains(&format!("failing checks ({} of ", failing.len())));
    // The lowest S/S_min of each gear by hand from the JSON: min(S_H/1, S_F/1.4).
    for g in doc["rating_governing"].as_array().unwrap() {
        let ratio = (g["s_h"].as_f64().unwrap() / 1.0).min(g["s_f"].as_f64().unwrap() / 1.4);
        let row = format!("{} ({})", g["gear"].as_str().unwrap(), g["mesh"].as_str().unwrap().replace('_', "–"));
        let line = out.lines().find(|l| l.contains(&row)).unwrap_or_else(|| panic!("{row}"));
        assert!(line.contains(&format!("{ratio:.3}")), "{line}");
    }
    // The detail tables stay out unless asked for.
    assert!(!out.contains("load cases (Eqs. (1)–(7)"), "{out}");
}

#[test]
fn detail_shows_the_sections_asked_for() {
    let caption_loads = "load cases (Eqs. (1)–(7), analogue of Table 3)";
    let caption_ratings = "ratings (ISO 6336-2/-3:2006 method B, analogue of Table 8)";
    let (code, out, _) = run_in(&root(), &["check", "designs/ngw.toml", "--detail", "loads"]);
    assert_eq!(code, 1);
    assert!(out.contains(caption_loads) && !out.contains(caption_ratings), "{out}");
    let (_, out, _) = run_in(&root(), &["check", "designs/ngw.toml", "--detail", "loads,ratings"]);
    assert!(out.contains(caption_loads) && out.contains(caption_ratings));
    let (_, twice, _) = run_in(&root(), &["check", "designs/ngw.toml", "--detail", "loads", "--detail", "ratings"]);
    assert_eq!(out, twice, "repeated --detail is the same as a list");
    let (_, all, _) = run_in(&root(), &["check", "designs/ngw.toml", "--detail", "all"]);
    for caption in [caption_loads, caption_ratings, "EM clutches and brake (section 3.4", "\nchecks\n", "notes:"] {
        assert!(all.contains(caption), "{caption}");
    }
    assert!(all.lines().last().unwrap().starts_with("verdict: FAIL"), "the checks section ends with the verdict");
    // Every kind offers its own sections.
    let (code, out, _) = run_in(&root(), &["check", "designs/iso-tr-6336-30-example-1.toml", "--detail", "ratings"]);
    // Exit 1: the example's one failing check is the flash-temperature scuffing check (issue 16;
    // validation_iso_tr_6336_30.rs), which its reference does not rate.
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("ratings (ISO 6336-1/-2/-3:2006 method B)") && out.contains("factors"));
    let (_, out, _) = run_in(&root(), &["check", "designs/em-brake-hub.toml", "--detail", "clutches"]);
    assert!(out.contains("engagement"), "{out}");
}

#[test]
fn an_unknown_detail_section_is_a_usage_error() {
    let (code, out, err) = run_in(&root(), &["check", "designs/ngw.toml", "--detail", "nosuch"]);
    assert_eq!(code, 2);
    assert!(out.is_empty(), "nothing on stdout: {out}");
    assert!(
        err.contains("--detail") && err.contains("nosuch") && err.contains("ratings, ") && err.contains("all"),
        "{err}"
    );
    // A gear pair has no load cases.
    let (code, _, err) = run_in(&root(), &["check", "designs/iso-tr-6336-30-example-1.toml", "--detail", "loads"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, _) = run_in(&root(), &["check", "designs/ngw.toml", "-q", "--detail", "loads"]);
    assert_eq!(code, 2, "--quiet and --detail conflict");
}

#[test]
fn quiet_prints_the_verdict_line_only() {
    for (design, expect) in [("designs/ngw.toml", 1), ("designs/ngw-study.toml", 0)] {
        let (code, out, err) = run_in(&root(), &["check", design, "--quiet"]);
        assert_eq!(code, expect, "{err}");
        assert_eq!(out.lines().count(), 1, "{out}");
        let (_, all, _) = run_in(&root(), &["check", design, "--detail", "all"]);
        assert_eq!(out.trim_end(), all.lines().last().unwrap(), "the verdict line of the full output");
        let word = if expect == 0 { "verdict: PASS (" } else { "verdict: FAIL (" };
        assert!(out.starts_with(word), "{out}");
        let (_, short, _) = run_in(&root(), &["check", design, "-q"]);
        assert_eq!(short, out);
    }
}

#[test]
fn no_color_turns_the_colour_off() {
    let esc = '\u{1b}';
    let args = ["check", "designs/ngw.toml"];
    // In a pipe, auto means no colour; CLICOLOR_FORCE asks for it anyway.
    let (_, plain, _) = run_env(&args, &[]);
    assert!(!plain.contains(esc));
    let (_, forced, _) = run_env(&args, &[("CLICOLOR_FORCE", "1")]);
    assert!(forced.contains("\u{1b}[38;5;9m\u{1b}[1mFAIL\u{1b}[0m"), "FAIL in red: {forced}");
    assert!(forced.contains("\u{1b}[38;5;10mpass\u{1b}[39m"), "pass in green");
    // NO_COLOR wins over CLICOLOR_FORCE; an empty NO_COLOR does not count.
    let (_, off, _) = run_env(&args, &[("CLICOLOR_FORCE", "1"), ("NO_COLOR", "1")]);
    assert!(!off.contains(esc), "{off}");
    assert_eq!(off, plain);
    let (_, empty, _) = run_env(&args, &[("CLICOLOR_FORCE", "1"), ("NO_COLOR", "")]);
    assert!(empty.contains(esc));
    // The flag is explicit: always colours, never does not.
    let (_, always, _) = run_env(&["check", "designs/ngw.toml", "--color", "always"], &[("NO_COLOR", "1")]);
    assert!(always.contains(esc));
    let (_, never, _) = run_env(&["check", "designs/ngw.toml", "--color", "never"], &[("CLICOLOR_FORCE", "1")]);
    assert_eq!(never, plain);
    // Colour changes no character but the escapes: stripped, the text is the plain one.
    let mut stripped = String::new();
    let mut in_escape = false;
    for c in forced.chars() {
        match (in_escape, c) {
            (false, '\u{1b}') => in_escape = true,
            (true, 'm') => in_escape = false,
            (false, c) => stripped.push(c),
            _ => {}
        }
    }
    assert_eq!(stripped, plain);
}

#[test]
fn results_go_to_stdout_and_diagnostics_to_stderr() {
    let (code, out, err) = run_in(&root(), &["check", "designs/nosuch.toml"]);
    assert_eq!(code, 2);
    assert!(out.is_empty(), "{out}");
    assert!(err.starts_with("error: "), "{err}");
    let (code, out, err) = run_in(&root(), &["check", "designs/ngw.toml"]);
    assert_eq!(code, 1);
    assert!(err.is_empty(), "{err}");
    assert!(out.contains("verdict: FAIL"));
}
