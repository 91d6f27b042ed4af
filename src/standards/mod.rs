//! Data tables of `standards/`, embedded with `include_str!` so the binary needs no data folder:
//! the ground floor of the crate, imported by every stage and importing none. Each file names
//! its source (a `source` field or its header) and has a strict reader (unknown fields refused,
//! axes checked). `build.rs` runs every one of those readers on the bundled files and writes
//! what they read into the binary as Rust, so a broken bundled table stops the build with its
//! file and cause, and the program parses none of them at run time; a test reads them all
//! again and compares them with what the binary holds.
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
mod tables;

pub use tables::{
    FUZZY_PID_TOML, FuzzyRuleBase, MODULE_SERIES_TOML, ModuleSeries, PREFERRED_NUMBERS_TOML, PreferredNumbers,
    TOOTH_FORM_TOML, ToothFormTable, parse_fuzzy_pid, parse_module_series, parse_preferred_numbers, parse_tooth_form,
};

/// The module series: build.rs parsed `standards/module_series.toml` with
/// [`parse_module_series`] and wrote it as Rust (a broken file stops the build), so the program
/// builds it from literals instead of parsing it.
pub fn module_series() -> &'static ModuleSeries {
    static CELL: std::sync::OnceLock<ModuleSeries> = std::sync::OnceLock::new();
    CELL.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/module_series.rs")))
}

/// The Y_Fa / Y_Sa table, written into the binary by build.rs from [`parse_tooth_form`] of
/// `standards/tooth_form_factor.toml` (its parse was 0.16 M instructions per process).
pub(crate) fn tooth_form() -> &'static ToothFormTable {
    static CELL: std::sync::OnceLock<ToothFormTable> = std::sync::OnceLock::new();
    CELL.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/tooth_form.rs")))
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

/// The fuzzy PID rule base: build.rs read `standards/fuzzy_pid.toml` with [`parse_fuzzy_pid`]
/// (which refuses a term that is not in `terms`; a broken bundled file stops the build) and
/// wrote it into the binary.
pub(crate) fn fuzzy_rule_base() -> &'static FuzzyRuleBase {
    static CELL: std::sync::OnceLock<FuzzyRuleBase> = std::sync::OnceLock::new();
    CELL.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/fuzzy_pid.rs")))
}

/// The three 7×7 rule tables of [`fuzzy_rule_base`] as values (−3 … +3), indexed
/// `[table][e][ec]` with the tables ΔK_p, ΔK_i, ΔK_d in that order.
pub(crate) fn fuzzy_pid_tables() -> &'static [[[f64; 7]; 7]; 3] {
    static CELL: std::sync::OnceLock<[[[f64; 7]; 7]; 3]> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let mut out = [[[0.0; 7]; 7]; 3];
        let r = fuzzy_rule_base();
        for (t, table) in [&r.delta_kp, &r.delta_ki, &r.delta_kd].into_iter().enumerate() {
            for (i, row) in table.iter().enumerate().take(7) {
                for (j, term) in row.iter().enumerate().take(7) {
                    let idx = r.terms.iter().position(|x| x == term);
                    out[t][i][j] = idx.and_then(|k| r.values.get(k).copied()).unwrap_or(0.0);
                }
            }
        }
        out
    })
}

/// The preferred numbers, written into the binary by build.rs from [`parse_preferred_numbers`]
/// of `standards/preferred_numbers.toml`.
pub(crate) fn preferred_numbers() -> &'static PreferredNumbers {
    static CELL: std::sync::OnceLock<PreferredNumbers> = std::sync::OnceLock::new();
    CELL.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/preferred_numbers.rs")))
}

/// The mantissas of preferred-number series `name` (R10, R20 or R40), parsed once.
pub(crate) fn preferred_series(name: &str) -> Option<&'static [f64]> {
    let f = preferred_numbers();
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
        let m = parse_module_series("standards/module_series.toml", MODULE_SERIES_TOML).unwrap();
        assert!(increasing(&m.first_mm) && increasing(&m.second_mm));
        assert!(m.source.contains("ISO 54") && m.unit == "mm");
        let t = parse_tooth_form("standards/tooth_form_factor.toml", TOOTH_FORM_TOML).unwrap();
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
        // build.rs wrote the rows into the binary from this same parse: the binary's are the file's.
        assert_eq!(gear_materials::bundled(), &gears[..]);
        let f = friction_materials::parse("standards/friction_materials.toml", friction_materials::FRICTION_TOML);
        let f = f.unwrap();
        assert!(!f.is_empty());
        // build.rs wrote these five tables into the binary from the same parses.
        assert_eq!(friction_materials::friction_materials(), &f[..]);
        assert!(friction_materials::FRICTION_TOML.contains("Shigley"));
        for (brake, text) in [(false, catalogues::CLUTCH_CATALOGUE_TOML), (true, catalogues::BRAKE_CATALOGUE_TOML)] {
            let c = catalogues::parse_catalogue(text).unwrap();
            assert!(!c.source.is_empty() && !c.size.is_empty());
            assert_eq!(catalogues::bundled_catalogue(brake), Some(&c));
        }
        let m = parse_module_series("standards/module_series.toml", MODULE_SERIES_TOML).unwrap();
        assert!(!m.source.is_empty() && *module_series() == m);
        let t = parse_tooth_form("standards/tooth_form_factor.toml", TOOTH_FORM_TOML).unwrap();
        assert!(!t.source.is_empty() && *tooth_form() == t);
        let r = parse_fuzzy_pid("standards/fuzzy_pid.toml", FUZZY_PID_TOML).unwrap();
        assert!(!r.source.is_empty() && *fuzzy_rule_base() == r);
        let p = parse_preferred_numbers("standards/preferred_numbers.toml", PREFERRED_NUMBERS_TOML).unwrap();
        assert!(p.source.contains("ISO 3") && *preferred_numbers() == p);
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
        let r = parse_fuzzy_pid("standards/fuzzy_pid.toml", FUZZY_PID_TOML).unwrap();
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

    #[test]
    fn the_small_tables_refuse_what_they_cannot_use() {
        let ms =
            "source = \"ISO 54:1996 Table 1\"\nunit = \"mm\"\nfirst_mm = [1.0, 1.25]\nsecond_mm = [1.125, 1.375]\n";
        assert!(parse_module_series("m.toml", ms).is_ok());
        let e = parse_module_series("m.toml", &ms.replace("[1.0, 1.25]", "[1.25, 1.0]")).unwrap_err();
        assert_eq!(e.to_string(), "m.toml: first_mm: at least two values, increasing");
        let e = parse_module_series("m.toml", &ms.replace("unit = \"mm\"", "unit = \"in\"")).unwrap_err();
        assert_eq!(e.to_string(), "m.toml: unit = \"in\": the program reads this column in \"mm\"");
        let e = parse_module_series("m.toml", &format!("{ms}third_mm = [1.0]\n")).unwrap_err().to_string();
        assert!(e.contains("unknown field `third_mm`"), "{e}");
        let tf = "source = \"s\"\nunit_z_v = \"1\"\nunit_y_fa = \"1\"\nunit_y_sa = \"1\"\nz_v = [17.0, 18.0]\ny_fa = [2.97, 2.91]\ny_sa = [1.52, 1.53]\n";
        assert!(parse_tooth_form("t.toml", tf).is_ok());
        let e = parse_tooth_form("t.toml", &tf.replace("y_sa = [1.52, 1.53]", "y_sa = [1.52]")).unwrap_err();
        assert_eq!(e.to_string(), "t.toml: y_sa: holds 1 values; 2 needed, one per z_v");
        // The bundled rule base with one cell misspelt: refused, not read as 0.
        let bad = FUZZY_PID_TOML.replacen("\"PB\", \"PB\"", "\"PB\", \"BP\"", 1);
        assert_ne!(bad, FUZZY_PID_TOML);
        let e = parse_fuzzy_pid("f.toml", &bad).unwrap_err().to_string();
        assert!(
            e.starts_with("f.toml: delta_kp[0][1] = \"BP\": not a term; allowed NB, NM, NS, ZO, PS, PM, PB"),
            "{e}"
        );
        let pn = "source = \"ISO 3\"\nr10 = [1.0, 1.25]\nr20 = [1.0, 1.12]\nr40 = [1.0, 10.0]\n";
        let e = parse_preferred_numbers("p.toml", pn).unwrap_err();
        assert_eq!(e.to_string(), "p.toml: r40: mantissas of one decade: each in [1, 10)");
    }
}
