//! The summary a report opens with, for every design kind: the verdict, the governing safety of
//! each gear against its minimum, each device's torque margin, the failing checks with the
//! figures behind them, and the warnings. `check` prints it first; the detail sections follow
//! on request (`--detail`).

use crate::Check;
use crate::ids::{RatedGear, RatedMesh};
use crate::report::document::{Align, Block, Note, Section, SectionId, Severity, Table};
use crate::report::format::{num, pass_fail};

/// One gear's governing safeties and their minimums.
pub struct GearSafety<'a> {
    /// The gear (sun, pinion).
    pub gear: RatedGear,
    /// Its mesh (sun–planet, pair).
    pub mesh: RatedMesh,
    /// The lowest contact safety and its minimum.
    pub s_h: (f64, f64),
    /// Where the lowest contact safety occurs ("" when there is one load).
    pub s_h_case: &'a str,
    /// The lowest bending safety and its minimum.
    pub s_f: (f64, f64),
    /// Where the lowest bending safety occurs.
    pub s_f_case: &'a str,
}

/// One clutch or brake: its name, what it must carry and what it can, and its failing checks.
pub struct DeviceMargin {
    /// "EM clutch 1".
    pub name: String,
    /// The required dynamic torque, N·m.
    pub required_nm: f64,
    /// The dynamic capacity at the material's p_max, N·m (None without a pack).
    pub capacity_nm: Option<f64>,
    /// Whether its checks pass.
    pub pass: bool,
}

impl DeviceMargin {
    /// From a device result of the clutch stage.
    pub fn of(name: &str, d: &crate::clutch::DeviceResult) -> Self {
        DeviceMargin {
            name: name.to_string(),
            required_nm: d.required_dynamic_nm,
            capacity_nm: d.design.as_ref().map(|p| p.capacity_at_max_pressure_nm),
            pass: d.pass,
        }
    }
}

/// The gears' table: the lower of S_H/S_Hmin and S_F/S_Fmin governs each gear.
pub(crate) fn gear_table(gears: &[GearSafety]) -> Table {
    let mut t = Table::new(&["gear", "S_H", "S_F", "S/S_min", "governs", "result"]);
    for g in gears {
        let (rh, rf) = (g.s_h.0 / g.s_h.1, g.s_f.0 / g.s_f.1);
        let contact = rh <= rf || rf.is_nan();
        let at = |case: &str| if case.is_empty() { String::new() } else { format!(", {case}") };
        let governs = if contact { format!("contact{}", at(g.s_h_case)) } else { format!("bending{}", at(g.s_f_case)) };
        let gear =
            if g.mesh == RatedMesh::Pair { g.gear.to_string() } else { format!("{} ({})", g.gear, g.mesh.label()) };
        t.add_row(vec![
            gear,
            num(g.s_h.0, 3),
            num(g.s_f.0, 3),
            num(rh.min(rf), 3),
            governs,
            pass_fail(rh >= 1.0 && rf >= 1.0).into(),
        ])
        .verdict_cell(5, rh >= 1.0 && rf >= 1.0);
    }
    t.right_from(1);
    t.align(4, Align::Left).align(5, Align::Left);
    let minima = gears.first().map_or(String::new(), |g| format!("S_Hmin = {}, S_Fmin = {}; ", g.s_h.1, g.s_f.1));
    t.captioned(format!(
        "governing safety per gear (ISO 6336-2/-3:2006; {minima}S/S_min is the lower of S_H/S_Hmin and S_F/S_Fmin)"
    ))
}

/// The devices' table: the torque margin is the dynamic capacity at p_max over the required
/// dynamic torque (service factor included).
pub(crate) fn device_table(devices: &[DeviceMargin]) -> Table {
    let mut t = Table::new(&["device", "required T [N·m]", "capacity at p_max [N·m]", "margin", "result"]);
    for d in devices {
        t.add_row(vec![
            d.name.clone(),
            num(d.required_nm, 1),
            d.capacity_nm.map_or("-".into(), |c| num(c, 1)),
            d.capacity_nm.map_or("-".into(), |c| num(c / d.required_nm, 3)),
            pass_fail(d.pass).into(),
        ])
        .verdict_cell(4, d.pass);
    }
    t.right_from(1);
    t.align(4, Align::Left);
    t.captioned("devices (margin = capacity at p_max / required dynamic torque, service factor included)")
}

/// The failing checks with the figures behind each.
pub(crate) fn failing_table(checks: &[Check]) -> Option<Table> {
    let failing: Vec<&Check> = checks.iter().filter(|c| !c.pass).collect();
    if failing.is_empty() {
        return None;
    }
    let mut t = Table::new(&["failing check", "figures"]);
    for c in &failing {
        t.add_row(vec![c.name.clone(), c.detail.clone()]);
    }
    Some(t.captioned(format!("failing checks ({} of {})", failing.len(), checks.len())))
}

/// The summary section: the verdict line, the `facts` (the gear set, the first part to fail
/// over the duty), the gears' and devices' tables, the failing checks, and the warnings and
/// errors among the notes, most severe first.
pub fn section(
    verdict: Block,
    facts: &[String],
    gears: &[GearSafety],
    devices: &[DeviceMargin],
    checks: &[Check],
    notes: &[Note],
) -> Section {
    let mut s = Section::new(SectionId::Summary, "Summary");
    s.push(verdict);
    for (i, f) in facts.iter().enumerate() {
        s.push(if i == 0 { Block::Para(f.clone()) } else { Block::Line(f.clone()) });
    }
    if !gears.is_empty() {
        s.table(gear_table(gears));
    }
    if !devices.is_empty() {
        s.table(device_table(devices));
    }
    if let Some(t) = failing_table(checks) {
        s.table(t);
    }
    let serious: Vec<&Note> = notes.iter().filter(|n| n.severity <= Severity::Warning).collect();
    let info = notes.len() - serious.len();
    if !serious.is_empty() {
        s.push(Block::Para(format!("warnings ({})", serious.len())));
        for n in serious {
            s.push(Block::Note(n.severity, format!("{}: {}", n.severity.as_str(), n.text)));
        }
    }
    if info > 0 {
        let more = if info < notes.len() { "more " } else { "" };
        s.push(Block::Para(format!("{info} {more}notes (information) in the notes section (check --detail notes)")));
    }
    s
}
