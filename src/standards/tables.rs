//! The formats of the small bundled tables (`standards/module_series.toml`,
//! `tooth_form_factor.toml`, `fuzzy_pid.toml`, `preferred_numbers.toml`) and their strict
//! parse: unknown fields refused, axes increasing, lengths matching, every value finite.
//! `build.rs` runs these parse functions on the bundled files (with the other readers), so a
//! broken bundled table stops the build with its file and every problem; the program runs the
//! same functions on the same embedded text. Compiled as a module of the library and of the
//! build script, so it uses nothing of the crate but `fit_tables` beside it.

use serde::Deserialize;

use super::fit_tables::{TableError, TableProblem, checked, from_toml};

/// ISO 54:1996 normal module series.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModuleSeries {
    /// Where the values come from.
    pub source: String,
    /// The unit of both series, as the file names it (`mm`).
    pub unit: String,
    /// Series I (preferred), mm.
    pub first_mm: Vec<f64>,
    /// Series II, mm.
    pub second_mm: Vec<f64>,
}

/// Y_Fa and Y_Sa against z_v.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToothFormTable {
    /// Where the values come from.
    pub source: String,
    /// The unit of `z_v`, as the file names it (`1`: a number).
    pub unit_z_v: String,
    /// The unit of `y_fa` (`1`).
    pub unit_y_fa: String,
    /// The unit of `y_sa` (`1`).
    pub unit_y_sa: String,
    /// Virtual number of teeth (increasing).
    pub z_v: Vec<f64>,
    /// Tooth form factor.
    pub y_fa: Vec<f64>,
    /// Stress correction factor.
    pub y_sa: Vec<f64>,
}

/// The fuzzy self-tuning PID rule base (`standards/fuzzy_pid.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyRuleBase {
    /// Where the rules come from.
    pub source: String,
    /// Linguistic terms, NB … PB.
    pub terms: Vec<String>,
    /// Their values, −3 … +3 (increasing).
    pub values: Vec<f64>,
    /// ΔK_p rules, rows e, columns ec.
    pub delta_kp: Vec<Vec<String>>,
    /// ΔK_i rules.
    pub delta_ki: Vec<Vec<String>>,
    /// ΔK_d rules.
    pub delta_kd: Vec<Vec<String>>,
}

/// ISO 3 preferred-number mantissas of one decade, [1, 10).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreferredNumbers {
    /// Where the values come from.
    pub source: String,
    /// Series R10.
    pub r10: Vec<f64>,
    /// Series R20.
    pub r20: Vec<f64>,
    /// Series R40.
    pub r40: Vec<f64>,
}

/// The bundled module series.
pub const MODULE_SERIES_TOML: &str = include_str!("../../standards/module_series.toml");
/// The bundled tooth form factor table.
pub const TOOTH_FORM_TOML: &str = include_str!("../../standards/tooth_form_factor.toml");
/// The bundled fuzzy rule base.
pub const FUZZY_PID_TOML: &str = include_str!("../../standards/fuzzy_pid.toml");
/// ISO 3:1973 preferred numbers (`standards/preferred_numbers.toml`).
pub const PREFERRED_NUMBERS_TOML: &str = include_str!("../../standards/preferred_numbers.toml");

/// The number of terms and the size of each rule table of the fuzzy PID (7 × 7).
pub const FUZZY_TERMS: usize = 7;

/// Parses and checks a module series: unit mm, both series increasing, finite and positive.
pub fn parse_module_series(path: &str, text: &str) -> Result<ModuleSeries, TableError> {
    let t: ModuleSeries = from_toml(path, text)?;
    let mut p = Vec::new();
    source(&t.source, &mut p);
    unit("unit", &t.unit, "mm", &mut p);
    axis("first_mm", &t.first_mm, &mut p);
    axis("second_mm", &t.second_mm, &mut p);
    checked(path, p).map(|()| t)
}

/// Parses and checks a Y_Fa / Y_Sa table: z_v increasing, one Y_Fa and one Y_Sa per z_v, every
/// value finite and positive, units `1`.
pub fn parse_tooth_form(path: &str, text: &str) -> Result<ToothFormTable, TableError> {
    let t: ToothFormTable = from_toml(path, text)?;
    let mut p = Vec::new();
    source(&t.source, &mut p);
    for (key, u) in [("unit_z_v", &t.unit_z_v), ("unit_y_fa", &t.unit_y_fa), ("unit_y_sa", &t.unit_y_sa)] {
        unit(key, u, "1", &mut p);
    }
    axis("z_v", &t.z_v, &mut p);
    for (key, v) in [("y_fa", &t.y_fa), ("y_sa", &t.y_sa)] {
        same_length(key, v.len(), "z_v", t.z_v.len(), &mut p);
        positive(key, v, &mut p);
    }
    checked(path, p).map(|()| t)
}

/// Parses and checks a fuzzy PID rule base: seven terms with increasing finite values, and
/// three 7 × 7 tables whose every cell is one of the terms.
pub fn parse_fuzzy_pid(path: &str, text: &str) -> Result<FuzzyRuleBase, TableError> {
    let t: FuzzyRuleBase = from_toml(path, text)?;
    let mut p = Vec::new();
    source(&t.source, &mut p);
    same_length("terms", t.terms.len(), "the rule tables' size", FUZZY_TERMS, &mut p);
    same_length("values", t.values.len(), "terms", t.terms.len(), &mut p);
    if t.values.iter().any(|v| !v.is_finite()) || !t.values.windows(2).all(|w| w[1] > w[0]) {
        p.push(TableProblem::new("values", None, "finite and increasing, one per term"));
    }
    for (key, table) in [("delta_kp", &t.delta_kp), ("delta_ki", &t.delta_ki), ("delta_kd", &t.delta_kd)] {
        same_length(key, table.len(), "rows (e)", FUZZY_TERMS, &mut p);
        for (i, row) in table.iter().enumerate() {
            same_length(&format!("{key}[{i}]"), row.len(), "columns (ec)", FUZZY_TERMS, &mut p);
            for (j, term) in row.iter().enumerate() {
                if !t.terms.contains(term) {
                    p.push(TableProblem::new(
                        format!("{key}[{i}][{j}]"),
                        Some(format!("{term:?}")),
                        format!("not a term; allowed {}", t.terms.join(", ")),
                    ));
                }
            }
        }
    }
    checked(path, p).map(|()| t)
}

/// Parses and checks ISO 3 preferred numbers: each series increasing within [1, 10).
pub fn parse_preferred_numbers(path: &str, text: &str) -> Result<PreferredNumbers, TableError> {
    let t: PreferredNumbers = from_toml(path, text)?;
    let mut p = Vec::new();
    source(&t.source, &mut p);
    for (key, v) in [("r10", &t.r10), ("r20", &t.r20), ("r40", &t.r40)] {
        axis(key, v, &mut p);
        if v.iter().any(|x| !(1.0..10.0).contains(x)) {
            p.push(TableProblem::new(key, None, "mantissas of one decade: each in [1, 10)"));
        }
    }
    checked(path, p).map(|()| t)
}

fn source(text: &str, p: &mut Vec<TableProblem>) {
    if text.trim().is_empty() {
        p.push(TableProblem::new("source", None, "empty; name the source (standard, edition, table)"));
    }
}

fn unit(key: &str, got: &str, want: &str, p: &mut Vec<TableProblem>) {
    if got != want {
        p.push(TableProblem::new(key, Some(format!("{got:?}")), format!("the program reads this column in {want:?}")));
    }
}

/// An axis: at least two values, finite, positive and increasing.
fn axis(key: &str, v: &[f64], p: &mut Vec<TableProblem>) {
    positive(key, v, p);
    if v.len() < 2 || !v.windows(2).all(|w| w[1] > w[0]) {
        p.push(TableProblem::new(key, None, "at least two values, increasing"));
    }
}

fn positive(key: &str, v: &[f64], p: &mut Vec<TableProblem>) {
    for (i, x) in v.iter().enumerate() {
        if !(x.is_finite() && *x > 0.0) {
            p.push(TableProblem::new(format!("{key}[{i}]"), Some(x.to_string()), "a finite number > 0"));
        }
    }
}

fn same_length(key: &str, got: usize, of: &str, want: usize, p: &mut Vec<TableProblem>) {
    if got != want {
        p.push(TableProblem::new(key, None, format!("holds {got} values; {want} needed, one per {of}")));
    }
}
