//! A gear-pair design's report content (`[design] kind = "gear_pair"`): the pair and its load,
//! both gears' stresses and safeties, every factor, the drawing data, the mesh power loss, the
//! life over a load spectrum, the notes and the checks, and the CSV folder's tables.

use crate::PairAnalysis;
use crate::design::symbol::Symbol;
use crate::report::document::{self, Block, DataTable, Section, SectionId, Table};
use crate::report::format::{num, precise as n};

/// The methods line of the pair's report.
pub const METHODS: &str = "Methods: ISO 21771:2007 for the geometry; ISO 6336-1/-2/-3:2006 method B for the rating (every factor below names its symbol); ISO 6336-6:2019 (Palmgren–Miner) for the life over the load spectrum.";

/// The sections, in the order `check` prints them.
pub fn sections(a: &PairAnalysis) -> Vec<Section> {
    let d = &a.design;
    let m = &a.mesh;
    let mut out = Vec::new();
    let mut s = Section::new(SectionId::Gears, "gear pair");
    s.push(Block::Para(format!(
        "gear pair {}/{}{}, m_n = {} mm, α_n = {}°, β = {}°, b = {} mm, a_w = {:.3} mm, α_wt = {:.4}°, ε_α = {:.4}, ε_β = {:.4}",
        d.pinion_teeth,
        d.wheel_teeth,
        if d.internal_wheel { " (internal wheel)" } else { "" },
        d.normal_module_mm,
        d.normal_pressure_angle_deg,
        d.helix_angle_deg,
        d.face_width_mm,
        m.working_center_distance_mm,
        m.working_pressure_angle_deg,
        m.contact_ratio_alpha,
        m.contact_ratio_beta
    )));
    s.push(Block::Line(format!(
        "load: T1 = {} N·m at {} 1/min for {} h; load cycles {:.4e} (pinion), {:.4e} (wheel)",
        d.pinion_torque_nm, d.pinion_speed_rpm, d.life_h, a.load_cycles[0], a.load_cycles[1]
    )));
    out.push(s);
    let mut s = Section::new(SectionId::Ratings, "ratings and load factors");
    s.table(ratings_table(a));
    s.table(factors_table(a));
    out.push(s);
    let mut s = Section::new(SectionId::Drawings, "drawing data");
    s.extend(super::drawing::text(&a.drawings));
    s.extend(super::drawing::efficiency_text(&a.efficiency));
    out.push(s);
    let mut s = Section::new(SectionId::Scuffing, "scuffing");
    s.extend(super::scuffing::text(&a.scuffing));
    out.push(s);
    if let Some(l) = &a.life {
        let mut s = Section::new(SectionId::Life, "life over the load spectrum");
        s.extend(super::life::text(l));
        out.push(s);
    }
    let notes = notes(a);
    if !notes.is_empty() {
        let mut s = Section::new(SectionId::Notes, "notes");
        s.push(Block::Para("notes:".into()));
        s.extend(notes.into_iter().map(Block::Item).collect());
        out.push(s);
    }
    out.push(document::check_list_section(&a.checks));
    out
}

/// The rating's, the drawing data's and the efficiency's notes, in that order.
pub fn notes(a: &PairAnalysis) -> Vec<String> {
    a.rating
        .notes
        .iter()
        .map(|n| n.to_string())
        .chain(a.drawings.notes.iter().cloned())
        .chain(a.efficiency.notes.iter().cloned())
        .chain(a.scuffing.notes.iter().map(|n| n.to_string()))
        .collect()
}

fn ratings_table(a: &PairAnalysis) -> Table {
    let d = &a.design;
    let mut t = Table::new(&["gear", "σ_H [MPa]", "σ_HP [MPa]", "S_H", "σ_F [MPa]", "σ_FP [MPa]", "S_F"]);
    for (name, g) in [("pinion", &a.rating.gears[0]), ("wheel", &a.rating.gears[1])] {
        t.add_row(vec![
            name.to_string(),
            num(g.sigma_h_mpa, 2),
            num(g.sigma_hp_mpa, 2),
            num(g.s_h, 4),
            num(g.sigma_f_mpa, 2),
            num(g.sigma_fp_mpa, 2),
            num(g.s_f, 4),
        ]);
    }
    t.right_from(1);
    t.captioned(format!(
        "ratings (ISO 6336-1/-2/-3:2006 method B); S_Hmin = {}, S_Fmin = {}",
        d.min_safety.0, d.min_safety.1
    ))
}

fn factors_table(a: &PairAnalysis) -> Table {
    let mut t = Table::new(&["factor", "pinion", "wheel"]);
    for (k, v) in a.rating.gears[0].factors.entries() {
        let w = a.rating.gears[1].factors.value(k).unwrap_or(f64::NAN);
        let show = |x: f64| if k == Symbol::LoadCycles { format!("{x:.4e}") } else { num(x, 5) };
        t.add_row(vec![k.as_str().to_string(), show(v), show(w)]);
    }
    t.right_from(1);
    t.captioned("factors")
}

/// The CSV folder's tables.
pub fn data(a: &PairAnalysis) -> Vec<DataTable> {
    let mut t = DataTable::new(
        "ratings.csv",
        &["gear", "load_cycles", "sigma_h_mpa", "sigma_hp_mpa", "s_h", "sigma_f_mpa", "sigma_fp_mpa", "s_f"],
    );
    for ((name, g), cycles) in ["pinion", "wheel"].iter().zip(&a.rating.gears).zip(a.load_cycles) {
        t.add_row(vec![
            (*name).into(),
            format!("{cycles:e}"),
            n(g.sigma_h_mpa),
            n(g.sigma_hp_mpa),
            n(g.s_h),
            n(g.sigma_f_mpa),
            n(g.sigma_fp_mpa),
            n(g.s_f),
        ]);
    }
    let mut f = DataTable::new("mesh_factors.csv", &["factor", "value"]);
    for (k, v) in a.rating.mesh_factors.iter() {
        f.add_row(vec![k.to_string(), n(*v)]);
    }
    let mut out = vec![t, f];
    if let Some(l) = &a.life {
        out.extend(super::life::data(l));
    }
    // The drawing data and the mesh power loss, as a stage's CSV folder has them.
    out.extend(super::drawing::data(&a.drawings));
    out.push(super::drawing::efficiency_data(&a.efficiency));
    out.push(super::scuffing::data(&a.scuffing));
    out.push(document::checks_data(&a.checks));
    // Every note the document lists (the rating's, the drawing data's, the efficiency's and the
    // scuffing's), as the other formats have them.
    out.push(document::notes_data(&notes(a)));
    out
}
