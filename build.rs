//! Reads the fit tables `standards/din3967.toml` and `standards/iso286.toml` with the library's
//! own strict reader (`src/standards/fit_tables.rs`, every row and `[[checked]]` check) and
//! writes them as Rust constants into `$OUT_DIR/fit_tables.rs`, which `standards::fits`
//! includes. A broken bundled table stops the build with its file and every problem; the
//! program never parses these tables (their toml parse was 1.3 M of the 4.1 M instructions of
//! `check designs/kisssoft-helical-pair-24-95.toml`). `standards::fits`' tests parse the same
//! files again and compare them with the constants. The other bundled tables (gear and friction
//! materials, the clutch and brake catalogues, the module series, the Y_Fa / Y_Sa table, the
//! fuzzy PID rule base, the preferred numbers) are read here with their own strict readers and
//! written as Rust expressions the library includes, so that the program parses no bundled
//! table at all; `standards`' tests compare each with a fresh parse of its file.

#[allow(dead_code)]
#[path = "src/standards/fit_tables.rs"]
mod fit_tables;
// The other bundled tables' readers, run here on the same embedded text the program parses at
// run time: a broken table stops the build instead of reading as empty.
#[allow(dead_code)]
#[path = "src/standards/catalogues.rs"]
mod catalogues;
#[allow(dead_code)]
#[path = "src/standards/friction_materials.rs"]
mod friction_materials;
#[allow(dead_code)]
#[path = "src/standards/gear_materials.rs"]
mod gear_materials;
#[allow(dead_code)]
#[path = "src/standards/tables.rs"]
mod tables;

use std::fmt::Write as _;

use fit_tables::{Din3967, DinTable, Iso286};

const DIN3967: &str = "standards/din3967.toml";
const ISO286: &str = "standards/iso286.toml";

fn main() {
    for path in [DIN3967, ISO286, "standards", "src/standards"] {
        println!("cargo::rerun-if-changed={path}");
    }
    println!("cargo::rustc-cfg=bundled_tables");
    let read = |path: &str| {
        std::fs::read_to_string(path).unwrap_or_else(|e| {
            eprintln!("{path}: cannot read the bundled table: {e}");
            std::process::exit(1)
        })
    };
    // Each bundled table read once by its strict reader; every problem of every table is
    // printed before the build stops.
    let mut problems = Vec::new();
    let din = take(fit_tables::parse_din3967(DIN3967, &read(DIN3967)), "", &mut problems);
    let iso = take(fit_tables::parse_iso286(ISO286, &read(ISO286)), "", &mut problems);
    let modules = take(
        tables::parse_module_series("standards/module_series.toml", tables::MODULE_SERIES_TOML),
        "",
        &mut problems,
    );
    let tooth_form =
        take(tables::parse_tooth_form("standards/tooth_form_factor.toml", tables::TOOTH_FORM_TOML), "", &mut problems);
    let fuzzy = take(tables::parse_fuzzy_pid("standards/fuzzy_pid.toml", tables::FUZZY_PID_TOML), "", &mut problems);
    let preferred = take(
        tables::parse_preferred_numbers("standards/preferred_numbers.toml", tables::PREFERRED_NUMBERS_TOML),
        "",
        &mut problems,
    );
    let friction = take(
        friction_materials::parse("standards/friction_materials.toml", friction_materials::FRICTION_TOML),
        "",
        &mut problems,
    );
    let materials =
        take(gear_materials::parse(gear_materials::MATERIALS_TOML), "standards/materials.toml: ", &mut problems);
    let clutch = take(
        catalogues::parse_catalogue(catalogues::CLUTCH_CATALOGUE_TOML),
        "standards/catalogues/em_clutches_generic.toml: ",
        &mut problems,
    );
    let brake = take(
        catalogues::parse_catalogue(catalogues::BRAKE_CATALOGUE_TOML),
        "standards/catalogues/em_brakes_generic.toml: ",
        &mut problems,
    );
    let (
        Some(din),
        Some(iso),
        Some(modules),
        Some(tooth_form),
        Some(fuzzy),
        Some(preferred),
        Some(friction),
        Some(materials),
        Some(clutch),
        Some(brake),
    ) = (din, iso, modules, tooth_form, fuzzy, preferred, friction, materials, clutch, brake)
    else {
        for e in problems {
            eprintln!("{e}");
        }
        std::process::exit(1)
    };
    let mut out = String::from("// Written by build.rs from standards/din3967.toml and standards/iso286.toml.\n");
    din3967(&mut out, &din);
    iso286(&mut out, &iso);
    let Some(dir) = std::env::var_os("OUT_DIR") else {
        eprintln!("build.rs: cargo sets no OUT_DIR");
        std::process::exit(1)
    };
    for (name, text) in [
        ("fit_tables.rs", out),
        ("gear_materials.rs", gear_materials_rust(&materials)),
        ("clutch_catalogue.rs", catalogue_rust(&clutch)),
        ("brake_catalogue.rs", catalogue_rust(&brake)),
        ("friction_materials.rs", friction_rust(&friction)),
        ("module_series.rs", module_series_rust(&modules)),
        ("tooth_form.rs", tooth_form_rust(&tooth_form)),
        ("fuzzy_pid.rs", fuzzy_pid_rust(&fuzzy)),
        ("preferred_numbers.rs", preferred_rust(&preferred)),
    ] {
        let target = std::path::Path::new(&dir).join(name);
        if let Err(e) = std::fs::write(&target, text) {
            eprintln!("{}: cannot write the bundled table: {e}", target.display());
            std::process::exit(1)
        }
    }
}

/// The bundled gear materials as one Rust expression (a `vec!` of `Material`s); `{:?}` of a
/// string is a valid literal, of an f64 the shortest text that reads back to the same value.
fn gear_materials_rust(ms: &[gear_materials::Material]) -> String {
    let mut out = String::from("vec![\n");
    for m in ms {
        let _ = writeln!(
            out,
            "    Material {{ name: String::from({:?}), treatment: Treatment::{:?}, iso_class: IsoClass::{:?}, \
             hardness: String::from({:?}), surface_hardness_hv: {:?}, core_hardness_hb: {:?}, \
             yield_strength_mpa: {:?}, sigma_hlim_mpa: {:?}, sigma_flim_mpa: {:?}, young_modulus_mpa: {:?}, \
             poisson_ratio: {:?}, density_kg_m3: {:?}, source: String::from({:?}) }},",
            m.name,
            m.treatment,
            m.iso_class,
            m.hardness,
            m.surface_hardness_hv,
            m.core_hardness_hb,
            m.yield_strength_mpa,
            m.sigma_hlim_mpa,
            m.sigma_flim_mpa,
            m.young_modulus_mpa,
            m.poisson_ratio,
            m.density_kg_m3,
            m.source
        );
    }
    out.push_str("]\n");
    out
}

/// A bundled catalogue as one Rust expression (a `Catalogue`).
fn catalogue_rust(c: &catalogues::Catalogue) -> String {
    let mut out =
        format!("Catalogue {{ source: String::from({:?}), kind: String::from({:?}), size: vec![\n", c.source, c.kind);
    for s in &c.size {
        let _ = writeln!(
            out,
            "    CatalogueSize {{ size: String::from({:?}), dynamic_torque_nm: {:?}, static_torque_nm: {:?}, \
             outer_diameter_mm: {:?}, length_mm: {:?}, max_speed_rpm: {:?}, inertia_kgm2: {:?}, \
             energy_per_engagement_j: {:?}, energy_per_hour_j: {:?} }},",
            s.size,
            s.dynamic_torque_nm,
            s.static_torque_nm,
            s.outer_diameter_mm,
            s.length_mm,
            s.max_speed_rpm,
            s.inertia_kgm2,
            s.energy_per_engagement_j,
            s.energy_per_hour_j
        );
    }
    out.push_str("] }\n");
    out
}

/// The bundled friction materials as one Rust expression (a `vec!` of `FrictionMaterial`s).
fn friction_rust(ms: &[friction_materials::FrictionMaterial]) -> String {
    let mut out = String::from("vec![\n");
    for m in ms {
        let _ = writeln!(
            out,
            "    FrictionMaterial {{ name: String::from({:?}), lubrication: Lubrication::{:?}, mu_dynamic: {:?}, \
             mu_static: {:?}, max_pressure_mpa: {:?}, max_temperature_c: {:?}, max_sliding_speed_m_s: {:?}, \
             pv_limit_mpa_m_s: {:?}, energy_per_area_j_mm2: {:?}, slip_power_per_area_w_mm2: {:?}, \
             mean_power_per_area_w_mm2: {:?}, wear_rate_mm3_per_j: {:?}, specific_heat_j_kgk: {:?} }},",
            m.name,
            m.lubrication,
            m.mu_dynamic,
            m.mu_static,
            m.max_pressure_mpa,
            m.max_temperature_c,
            m.max_sliding_speed_m_s,
            m.pv_limit_mpa_m_s,
            m.energy_per_area_j_mm2,
            m.slip_power_per_area_w_mm2,
            m.mean_power_per_area_w_mm2,
            m.wear_rate_mm3_per_j,
            m.specific_heat_j_kgk
        );
    }
    out.push_str("]\n");
    out
}

/// `String::from("…")`.
fn string(s: &str) -> String {
    format!("String::from({s:?})")
}

/// `vec![…]` of strings.
fn strings(v: &[String]) -> String {
    let items: Vec<String> = v.iter().map(|s| string(s)).collect();
    format!("vec![{}]", items.join(", "))
}

/// `vec![…]` of numbers (`{:?}` of an f64 reads back to the same value).
fn floats(v: &[f64]) -> String {
    format!("vec!{v:?}")
}

fn module_series_rust(m: &tables::ModuleSeries) -> String {
    format!(
        "ModuleSeries {{ source: {}, unit: {}, first_mm: {}, second_mm: {} }}\n",
        string(&m.source),
        string(&m.unit),
        floats(&m.first_mm),
        floats(&m.second_mm)
    )
}

fn tooth_form_rust(t: &tables::ToothFormTable) -> String {
    format!(
        "ToothFormTable {{ source: {}, unit_z_v: {}, unit_y_fa: {}, unit_y_sa: {}, z_v: {}, y_fa: {}, y_sa: {} }}\n",
        string(&t.source),
        string(&t.unit_z_v),
        string(&t.unit_y_fa),
        string(&t.unit_y_sa),
        floats(&t.z_v),
        floats(&t.y_fa),
        floats(&t.y_sa)
    )
}

fn fuzzy_pid_rust(r: &tables::FuzzyRuleBase) -> String {
    let rules = |t: &[Vec<String>]| {
        let rows: Vec<String> = t.iter().map(|row| strings(row)).collect();
        format!("vec![{}]", rows.join(", "))
    };
    format!(
        "FuzzyRuleBase {{ source: {}, terms: {}, values: {}, delta_kp: {}, delta_ki: {}, delta_kd: {} }}\n",
        string(&r.source),
        strings(&r.terms),
        floats(&r.values),
        rules(&r.delta_kp),
        rules(&r.delta_ki),
        rules(&r.delta_kd)
    )
}

fn preferred_rust(p: &tables::PreferredNumbers) -> String {
    format!(
        "PreferredNumbers {{ source: {}, r10: {}, r20: {}, r40: {} }}\n",
        string(&p.source),
        floats(&p.r10),
        floats(&p.r20),
        floats(&p.r40)
    )
}

/// The table `r` read, or `None` with its problem kept in `problems` (after `prefix`, where the
/// reader's own message does not name the file).
fn take<T, E: std::fmt::Display>(r: Result<T, E>, prefix: &str, problems: &mut Vec<String>) -> Option<T> {
    r.map_err(|e| problems.push(format!("{prefix}{e}"))).ok()
}

/// `Cow::Borrowed("…")`: `{:?}` writes a valid Rust string literal.
fn text(s: &str) -> String {
    format!("Cow::Borrowed({s:?})")
}

/// `Cow::Borrowed(&[…])` of numbers: `{:?}` of an f64 is the shortest text that reads back to
/// the same value, with a decimal point, so a valid f64 literal.
fn numbers<T: std::fmt::Debug>(v: &[T]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("Cow::Borrowed(&[{}])", items.join(", "))
}

fn din3967(out: &mut String, t: &Din3967) {
    let series: Vec<String> = t.series.iter().map(|s| text(s)).collect();
    let _ = writeln!(out, "static DIN3967: Din3967 = Din3967 {{");
    let _ = writeln!(out, "    source: {},", text(&t.source));
    let _ = writeln!(out, "    series: Cow::Borrowed(&[{}]),", series.join(", "));
    let _ = writeln!(out, "    classes: {},", numbers(&t.classes));
    let _ = writeln!(out, "    table_1_source: {},", text(&t.table_1_source));
    let _ = writeln!(out, "    table_2_source: {},", text(&t.table_2_source));
    let _ = writeln!(out, "    rows: Cow::Borrowed(&[");
    for r in t.rows.iter() {
        let _ = writeln!(
            out,
            "        Din3967Row {{ over_mm: {:?}, up_to_mm: {:?}, upper_allowance_um: {}, tolerance_um: {} }},",
            r.over_mm,
            r.up_to_mm,
            numbers(&r.upper_allowance_um),
            numbers(&r.tolerance_um)
        );
    }
    let _ = writeln!(out, "    ]),");
    let _ = writeln!(out, "    checked: Cow::Borrowed(&[");
    for c in t.checked.iter() {
        let table = match c.table {
            DinTable::UpperAllowance => "DinTable::UpperAllowance",
            DinTable::Tolerance => "DinTable::Tolerance",
        };
        let _ = writeln!(
            out,
            "        Din3967Checked {{ table: {table}, key: {}, over_mm: {:?}, up_to_mm: {:?}, value_um: {:?}, source: {} }},",
            text(&c.key),
            c.over_mm,
            c.up_to_mm,
            c.value_um,
            text(&c.source)
        );
    }
    let _ = writeln!(out, "    ]),");
    let _ = writeln!(out, "}};");
}

fn iso286(out: &mut String, t: &Iso286) {
    let _ = writeln!(out, "static ISO286: Iso286 = Iso286 {{");
    let _ = writeln!(out, "    source: {},", text(&t.source));
    let _ = writeln!(out, "    first_grade: {},", t.first_grade);
    let _ = writeln!(out, "    rows: Cow::Borrowed(&[");
    for r in t.rows.iter() {
        let _ = writeln!(
            out,
            "        ItRow {{ over_mm: {:?}, up_to_mm: {:?}, it_um: {} }},",
            r.over_mm,
            r.up_to_mm,
            numbers(&r.it_um)
        );
    }
    let _ = writeln!(out, "    ]),");
    let _ = writeln!(out, "}};");
}
