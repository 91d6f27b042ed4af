//! Shared helpers for the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use coupler_design::{Analysis, analyse, design};

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The paper's design, analysed.
pub fn ngw() -> Analysis {
    let d = design::load(&root().join("designs/ngw.toml")).expect("designs/ngw.toml is valid");
    analyse(d)
}

/// The text of designs/ngw.toml.
pub fn ngw_text() -> String {
    std::fs::read_to_string(root().join("designs/ngw.toml")).expect("readable")
}

/// A fresh scratch directory under the target folder.
pub fn scratch(name: &str) -> PathBuf {
    let dir = root().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Runs the binary in `dir` with `args`; returns (exit code, stdout, stderr).
pub fn run_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_coupler-design"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The paper's Eq. (4) by hand: n = i_g · 30/(π r_z) · ω · track lever arm, with Table 1's
/// i_g = 6.35, r_z = 0.15 m and the inferred ω = 1.309 rad/s: 404.2536 · 1.309 · arm.
pub fn hand_speed_rpm(arm_m: f64) -> f64 {
    6.35 * 30.0 / (std::f64::consts::PI * 0.15) * 1.309 * arm_m
}
