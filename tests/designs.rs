//! Every bundled design runs through the binary, in text and JSON, with a defined exit code and
//! no NaN or infinity in its output.

mod common;

#[test]
fn every_bundled_design_runs() {
    let dir = common::root().join("designs");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        n += 1;
        let rel = format!("designs/{}", path.file_name().unwrap().to_string_lossy());
        for args in
            [vec!["check", rel.as_str()], vec!["check", rel.as_str(), "--format", "json"], vec!["loads", rel.as_str()]]
        {
            let (code, out, err) = common::run_in(&common::root(), &args);
            assert!(code == 0 || code == 1, "{args:?}: exit {code}: {err}");
            assert_eq!(err, "", "{args:?}");
            // Tokens, not substrings: "resonance" holds "nan".
            let bad = out
                .split(|c: char| !c.is_alphanumeric())
                .find(|w| matches!(w.to_lowercase().as_str(), "nan" | "inf" | "infinity"));
            assert!(bad.is_none(), "{args:?} prints {bad:?}");
        }
    }
    assert!(n >= 1);
}
