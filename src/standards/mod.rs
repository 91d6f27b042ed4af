//! Data tables of `standards/`, embedded with `include_str!` so the binary needs no data folder:
//! the ground floor of the crate, imported by every stage and importing none. Each file names
//! its source (a `source` field or its header); each table is parsed once, and a test loads
//! every bundled table strictly, so that a broken one fails the build's tests loudly instead
//! of reading as empty.
//!
//! Here: the ISO 54 module series, the Y_Fa / Y_Sa table, the fuzzy PID rule base, ISO 3
//! preferred numbers and interpolation; in the submodules the gear materials, the friction
//! materials, the clutch and brake catalogues and the DIN 3967 and ISO 286 fit tables (`fits`,
//! read by `fit_tables`, whose strict parse `build.rs` runs on the bundled files to write them
//! into the binary as constants: a broken fit table stops the build).

pub mod catalogues;
pub mod fit_tables;
pub mod fits;
pub mod friction_materials;
pub mod gear_materials;
pub mod load_sharing;

use serde::Deserialize;

/// ISO 54:1996 normal module series.
#[derive(Debug, Clone, Deserialize)]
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
#[derive(Debug, Clone, Deserialize)]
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

/// The bundled module series.
pub const MODULE_SERIES_TOML: &str = include_str!("../../standards/module_series.toml");
/// The bundled tooth form factor table.
pub const TOOTH_FORM_TOML: &str = include_str!("../../standards/tooth_form_factor.toml");

/// The module series, parsed once (the bundled file is checked by a test, so parsing cannot
/// fail at run time unless the binary was built from a broken file).
pub fn module_series() -> &'static ModuleSeries {
    static CELL: std::sync::OnceLock<ModuleSeries> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        toml::from_str(MODULE_SERIES_TOML).unwrap_or_else(|_| ModuleSeries {
            source: "unavailable".into(),
            unit: "mm".into(),
            first_mm: Vec::new(),
            second_mm: Vec::new(),
        })
    })
}

/// The Y_Fa / Y_Sa table, parsed once.
pub(crate) fn tooth_form() -> &'static ToothFormTable {
    static CELL: std::sync::OnceLock<ToothFormTable> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        toml::from_str(TOOTH_FORM_TOML).unwrap_or_else(|_| ToothFormTable {
            source: "unavailable".into(),
            unit_z_v: "1".into(),
            unit_y_fa: "1".into(),
            unit_y_sa: "1".into(),
            z_v: Vec::new(),
            y_fa: Vec::new(),
            y_sa: Vec::new(),
        })
    })
}

/// Linear interpolation in a monotonic table; None outside its range.
pub(crate) fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    if xs.len() < 2 || xs.len() != ys.len() || x < xs[0] || x > xs[xs.len() - 1] {
        return None;
    }
    let i = xs.windows(2).position(|w| x <= w[1])?;
    let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
    Some(ys[i] + t * (ys[i + 1] - ys[i]))
}

/// The fuzzy self-tuning PID rule base (`standards/fuzzy_pid.toml`).
#[derive(Debug, Clone, Deserialize)]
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

/// The bundled fuzzy rule base.
pub const FUZZY_PID_TOML: &str = include_str!("../../standards/fuzzy_pid.toml");

/// The three 7×7 rule tables as values (−3 … +3), [ΔK_p, ΔK_i, ΔK_d][e][ec]; a term that is not
/// in `terms` reads as 0 (the bundled file is checked by a test).
pub(crate) fn fuzzy_pid_tables() -> &'static [[[f64; 7]; 7]; 3] {
    static CELL: std::sync::OnceLock<[[[f64; 7]; 7]; 3]> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let mut out = [[[0.0; 7]; 7]; 3];
        if let Ok(r) = toml::from_str::<FuzzyRuleBase>(FUZZY_PID_TOML) {
            for (t, table) in [&r.delta_kp, &r.delta_ki, &r.delta_kd].into_iter().enumerate() {
                for (i, row) in table.iter().enumerate().take(7) {
                    for (j, term) in row.iter().enumerate().take(7) {
                        let idx = r.terms.iter().position(|x| x == term);
                        out[t][i][j] = idx.and_then(|k| r.values.get(k).copied()).unwrap_or(0.0);
                    }
                }
            }
        }
        out
    })
}

/// ISO 3 preferred-number mantissas of one decade, [1, 10).
#[derive(Debug, Clone, Deserialize)]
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

/// ISO 3:1973 preferred numbers (`standards/preferred_numbers.toml`).
pub const PREFERRED_NUMBERS_TOML: &str = include_str!("../../standards/preferred_numbers.toml");

/// The preferred numbers, parsed once.
pub(crate) fn preferred_numbers() -> Option<&'static PreferredNumbers> {
    static CELL: std::sync::OnceLock<Option<PreferredNumbers>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| toml::from_str(PREFERRED_NUMBERS_TOML).ok()).as_ref()
}

/// The mantissas of preferred-number series `name` (R10, R20 or R40), parsed once.
pub(crate) fn preferred_series(name: &str) -> Option<&'static [f64]> {
    let f = preferred_numbers()?;
    match name {
        "R10" => Some(&f.r10),
        "R20" => Some(&f.r20),
        "R40" => Some(&f.r40),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn increasing(v: &[f64]) -> bool {
        v.windows(2).all(|w| w[1] > w[0])
    }

    #[test]
    fn every_table_parses_and_is_monotonic() {
        let m: ModuleSeries = toml::from_str(MODULE_SERIES_TOML).unwrap();
        assert!(increasing(&m.first_mm) && increasing(&m.second_mm));
        assert!(m.source.contains("ISO 54") && m.unit == "mm");
        let t: ToothFormTable = toml::from_str(TOOTH_FORM_TOML).unwrap();
        assert!(increasing(&t.z_v));
        assert_eq!([t.unit_z_v.as_str(), &t.unit_y_fa, &t.unit_y_sa], ["1"; 3]);
        assert_eq!(t.z_v.len(), t.y_fa.len());
        assert_eq!(t.z_v.len(), t.y_sa.len());
        // Y_Fa falls and Y_Sa rises with the number of teeth.
        assert!(t.y_fa.windows(2).all(|w| w[1] < w[0]));
        assert!(t.y_sa.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn every_bundled_table_loads_strictly_with_its_source() {
        // Each table as the program reads it, but failing on any error instead of falling back.
        let gears = gear_materials::parse(gear_materials::MATERIALS_TOML).unwrap();
        assert!(gears.len() >= 3 && gears.iter().all(|m| !m.source.is_empty()));
        assert_eq!(gear_materials::bundled().len(), gears.len());
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Friction {
            material: Vec<friction_materials::FrictionMaterial>,
        }
        let f: Friction = toml::from_str(friction_materials::FRICTION_TOML).unwrap();
        assert!(!f.material.is_empty());
        assert_eq!(friction_materials::friction_materials().len(), f.material.len());
        assert!(friction_materials::FRICTION_TOML.contains("Shigley"));
        for (brake, text) in [(false, catalogues::CLUTCH_CATALOGUE_TOML), (true, catalogues::BRAKE_CATALOGUE_TOML)] {
            let c = catalogues::parse_catalogue(text).unwrap();
            assert!(!c.source.is_empty() && !c.size.is_empty());
            assert_eq!(catalogues::bundled_catalogue(brake).unwrap().size.len(), c.size.len());
        }
        let m: ModuleSeries = toml::from_str(MODULE_SERIES_TOML).unwrap();
        assert!(!m.source.is_empty() && !module_series().first_mm.is_empty());
        let t: ToothFormTable = toml::from_str(TOOTH_FORM_TOML).unwrap();
        assert!(!t.source.is_empty() && !tooth_form().z_v.is_empty());
        let r: FuzzyRuleBase = toml::from_str(FUZZY_PID_TOML).unwrap();
        assert!(!r.source.is_empty());
        let p: PreferredNumbers = toml::from_str(PREFERRED_NUMBERS_TOML).unwrap();
        assert!(p.source.contains("ISO 3"));
        // The fit tables: build.rs read them into the binary with this reader (a broken file
        // stops the build); here the files are read again and must be what the binary holds.
        let din = fit_tables::parse_din3967("standards/din3967.toml", fits::DIN3967_TOML).unwrap();
        assert!(din.source.contains("DIN 3967") && din == *fits::din3967());
        let iso = fit_tables::parse_iso286("standards/iso286.toml", fits::ISO286_TOML).unwrap();
        assert!(iso.source.contains("ISO 286") && iso == *fits::iso286());
        // R10 is 10^(k/10) rounded: 1.00, 1.25, 1.60, 2.00, 2.50, 3.15, 4.00, 5.00, 6.30, 8.00.
        assert_eq!(preferred_series("R10").unwrap(), [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0]);
        for s in ["R10", "R20", "R40"] {
            assert!(increasing(preferred_series(s).unwrap()), "{s}");
        }
    }

    #[test]
    fn interpolation_by_hand() {
        // Between z_v = 18 (2.91) and 19 (2.85): at 18.93, 2.91 − 0.93 · 0.06 = 2.8542.
        let t = tooth_form();
        let y = interpolate(&t.z_v, &t.y_fa, 18.93).unwrap();
        assert!((y - 2.8542).abs() < 1e-9);
        assert!(interpolate(&t.z_v, &t.y_fa, 16.0).is_none());
    }

    #[test]
    fn fuzzy_rule_base_is_complete() {
        let r: FuzzyRuleBase = toml::from_str(FUZZY_PID_TOML).unwrap();
        assert!(increasing(&r.values) && r.values.len() == 7 && r.terms.len() == 7);
        for t in [&r.delta_kp, &r.delta_ki, &r.delta_kd] {
            assert_eq!(t.len(), 7);
            assert!(t.iter().all(|row| row.len() == 7 && row.iter().all(|x| r.terms.contains(x))));
        }
        // The textbook table: a large negative error with a falling error wants K_p up most
        // (PB), a large positive error with a rising one wants it down most (NB).
        let v = fuzzy_pid_tables();
        assert_eq!(v[0][0][0], 3.0);
        assert_eq!(v[0][6][6], -3.0);
        assert_eq!(v[1][3][3], 0.0);
    }
}
