//! Reports: golden Markdown and JSON of designs/ngw.toml, the HTML report's structure, figures
//! and escaping, determinism, and writes that fail leaving nothing behind.
//!
//! The golden files are regression guards: they fix the whole output so that any change shows
//! in review. Their numbers are validated against their sources by the other test files
//! (Tables 3, 6, 7, the ISO/TR 6336-30 example, the clutch examples); regenerate them with
//! `UPDATE_GOLDEN=1 cargo test --test reports` after a change you mean, and read the diff.

mod common;

use common::{root, run_in, scratch};

fn golden(name: &str, produced: &str) {
    let path = root().join("tests/golden").join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, produced).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("{} missing: run with UPDATE_GOLDEN=1", path.display()));
    if expected != produced {
        let line = expected.lines().zip(produced.lines()).position(|(a, b)| a != b).unwrap_or(0);
        panic!(
            "{name} differs from the golden file at line {}:\n  golden:   {}\n  produced: {}",
            line + 1,
            expected.lines().nth(line).unwrap_or(""),
            produced.lines().nth(line).unwrap_or("")
        );
    }
}

fn report(format: &str, name: &str) -> String {
    let dir = scratch(&format!("report-{name}"));
    let out = dir.join(name);
    let (code, _, err) =
        run_in(&root(), &["report", "designs/ngw.toml", "-o", out.to_str().unwrap(), "--format", format]);
    assert_eq!(code, 1, "{err}"); // the paper's design fails checks; the report is written
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn markdown_report_is_golden() {
    golden("ngw.md", &report("md", "ngw.md"));
}

#[test]
fn json_report_is_golden() {
    golden("ngw.json", &report("json", "ngw.json"));
}

#[test]
fn reports_are_deterministic() {
    assert_eq!(report("html", "a.html"), report("html", "b.html"));
    assert_eq!(report("md", "a.md"), report("md", "b.md"));
}

/// Every non-void element closes, in order.
fn balanced(html: &str) -> Result<usize, String> {
    const VOID: &[&str] = &["meta", "br", "hr", "img", "input", "link", "!doctype"];
    let mut stack: Vec<String> = Vec::new();
    let mut count = 0;
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        let after = &rest[i + 1..];
        let end = after.find('>').ok_or("unclosed '<'")?;
        let tag = &after[..end];
        rest = &after[end + 1..];
        let self_closing = tag.ends_with('/');
        let name: String = tag
            .trim_start_matches('/')
            .split(|c: char| c.is_whitespace() || c == '/')
            .next()
            .unwrap_or("")
            .to_lowercase();
        if name.is_empty() || VOID.contains(&name.as_str()) || self_closing {
            continue;
        }
        count += 1;
        if tag.starts_with('/') {
            match stack.pop() {
                Some(open) if open == name => {}
                other => return Err(format!("</{name}> closes {other:?}")),
            }
        } else {
            stack.push(name);
        }
    }
    if stack.is_empty() { Ok(count) } else { Err(format!("unclosed: {stack:?}")) }
}

#[test]
fn html_report_parses_has_three_figures_and_escapes_the_name() {
    let dir = scratch("report-escape");
    let text = common::ngw_text().replacen(
        "name = \"NGW power-coupling steering device (Zhai et al. 2017)\"",
        "name = \"<script>alert(1)</script>\"",
        1,
    );
    std::fs::write(dir.join("x.toml"), text).unwrap();
    let (code, _, err) = run_in(&dir, &["report", "x.toml", "-o", "x.html"]);
    assert_eq!(code, 1, "{err}");
    let html = std::fs::read_to_string(dir.join("x.html")).unwrap();
    balanced(&html).unwrap();
    for id in ["figure-stage", "figure-envelope", "figure-safety"] {
        let at = html.find(&format!("<figure id=\"{id}\"><svg")).unwrap_or_else(|| panic!("{id}"));
        assert!(html[at..].contains("</svg>"));
    }
    assert!(!html.contains("<script>"), "the design name must be escaped");
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
    // Self-contained: no reference to anything outside the file.
    for bad in ["http://", "https://", "src=", "<link"] {
        let outside = html.match_indices(bad).filter(|(i, _)| !html[..*i].ends_with("xmlns=\"")).count();
        assert_eq!(outside, 0, "{bad}");
    }
}

#[test]
fn csv_report_is_a_folder_of_tables() {
    let dir = scratch("report-csv");
    let (code, _, _) = run_in(&root(), &["report", "designs/ngw.toml", "-o", dir.join("out").to_str().unwrap()]);
    assert_eq!(code, 1);
    for f in [
        "load_cases.csv",
        "coupling.csv",
        "gears.csv",
        "meshes.csv",
        "ratings.csv",
        "devices.csv",
        "checks.csv",
        "notes.csv",
        "defaulted.csv",
    ] {
        let t = std::fs::read_to_string(dir.join("out").join(f)).unwrap_or_else(|_| panic!("{f}"));
        assert!(t.lines().count() >= 2, "{f}");
    }
    // 10 load cases × 2 sides.
    assert_eq!(std::fs::read_to_string(dir.join("out/load_cases.csv")).unwrap().lines().count(), 21);
}

#[test]
fn a_failed_write_leaves_no_partial_report() {
    let dir = scratch("report-fail");
    // The target is a non-empty folder: the final rename fails.
    std::fs::create_dir_all(dir.join("r.html/inside")).unwrap();
    let (code, _, err) = run_in(&root(), &["report", "designs/ngw.toml", "-o", dir.join("r.html").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.starts_with("error: ") && err.contains("r.html: cannot write"), "{err}");
    let left: Vec<_> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(left, vec!["r.html".to_string()], "temporary files left behind: {left:?}");
}

#[test]
fn the_design_file_is_never_overwritten() {
    let dir = scratch("report-protect");
    std::fs::write(dir.join("d.toml"), common::ngw_text()).unwrap();
    let (code, _, err) = run_in(&dir, &["report", "d.toml", "-o", "d.toml", "--format", "md"]);
    assert_eq!(code, 2);
    assert_eq!(err, "error: d.toml: cannot write: refusing to overwrite the design file\n");
    assert_eq!(std::fs::read_to_string(dir.join("d.toml")).unwrap(), common::ngw_text());
}
