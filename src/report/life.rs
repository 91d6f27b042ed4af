//! Life over the duty in every format: the terminal (and so Markdown and HTML) tables, the CSV
//! files and the two SVG figures (damage per bin, the S–N curve with the spectrum on it).
//! Nothing here computes: the numbers are the duty stage's ([`crate::duty::DutyResult`]).

use crate::duty::{DutyResult, GearLife, Life};
use crate::ids::RatedMesh;
use crate::report::document::{Block, DataTable, Table};
use crate::report::format::{html as escape, num, sci};

pub use crate::report::format::hours;

/// The tables of the life over the duty, for `check` and the reports.
pub fn text(r: &DutyResult) -> Vec<Block> {
    let mut out = vec![life_table(r), static_table(r)];
    out.extend(wear_table(r));
    out.extend(bins_table(r));
    out.push(Block::Para(match &r.first_to_fail {
        Some(f) => format!("first part to fail: {} after {} h", f.part, hours(Some(f.life_h))),
        None => "first part to fail: none (no part is damaged by the duty)".to_string(),
    }));
    out
}

/// Each gear's flank and root over the duty (and the planet's root in both meshes together):
/// Miner's damage sum, the equivalent safety against S_min, the life.
fn life_table(r: &DutyResult) -> Block {
    let mut t =
        Table::new(&["mesh", "gear", "damage", "damage sum D", "S_eq", "S_min", "life [h]", "governing bin", "result"]);
    for g in &r.gears {
        for l in [&g.flank, &g.root] {
            t.add_row_with_verdict(life_row(g.mesh.label(), g.gear.as_str(), l), l.pass());
        }
    }
    if let Some(l) = &r.planet_root_both_meshes {
        t.add_row_with_verdict(life_row("both", "planet", l), l.pass());
    }
    t.right_from(3);
    Block::Table(t.captioned(format!(
        "life over the duty (ISO 6336-6:2019 Palmgren–Miner; {} h, K_A = {}, S–N curve {}); S_eq is the factor on every stress at which D reaches 1",
        r.duty_h,
        r.application_factor,
        r.sn_curve.as_str()
    )))
}

/// One row of the life table, its verdict cell left to [`Table::add_row_with_verdict`].
fn life_row(mesh: &str, gear: &str, l: &Life) -> Vec<String> {
    vec![
        mesh.to_string(),
        gear.to_string(),
        l.failure.as_str().to_string(),
        sci(l.damage_sum),
        l.equivalent_safety.map_or("-".into(), |s| num(s, 3)),
        num(l.min_safety, 2),
        hours(l.life_h),
        l.governing_bin.clone().unwrap_or_else(|| "-".into()),
    ]
}

/// Each gear's static check at the duty's peak.
fn static_table(r: &DutyResult) -> Block {
    let mut t = Table::new(&["mesh", "gear", "peak bin", "T [N·m]", "σ_H [MPa]", "S_H", "σ_F [MPa]", "S_F", "result"]);
    for g in &r.gears {
        let s = &g.static_check;
        t.add_row_with_verdict(
            vec![
                g.mesh.label().to_string(),
                g.gear.to_string(),
                s.bin.clone(),
                num(s.torque_nm, 1),
                num(s.sigma_h_mpa, 1),
                num(s.s_h, 3),
                num(s.sigma_f_mpa, 1),
                num(s.s_f, 3),
            ],
            s.pass(),
        );
    }
    t.right_from(3);
    Block::Table(
        t.captioned("static check at the duty's peak (K_A = 1, the static limb N <= N_static of ISO 6336-2/-3:2006)"),
    )
}

/// The clutches' and the brake's lining wear over the duty (None without devices).
fn wear_table(r: &DutyResult) -> Option<Block> {
    if r.devices.is_empty() {
        return None;
    }
    let mut t = Table::new(&[
        "device",
        "engagements",
        "energy [J]",
        "wear life [engagements]",
        "worn share [%]",
        "life [h]",
        "basis",
    ]);
    for d in &r.devices {
        t.add_row(vec![
            d.device.to_string(),
            sci(d.engagements),
            num(d.energy_per_engagement_j, 1),
            d.wear_life_engagements.map_or("no wear rate".into(), sci),
            d.wear_fraction.map_or("-".into(), |f| num(100.0 * f, 3)),
            hours(d.life_h),
            d.basis.clone(),
        ]);
    }
    t.right_from(1);
    Some(Block::Table(t.captioned("clutch and brake lining wear over the duty")))
}

/// Damage per bin of every gear's flank and root (and, for a pair, Table C.2's columns).
fn bins_table(r: &DutyResult) -> Vec<Block> {
    let Some(first) = r.gears.first() else { return Vec::new() };
    let mut head: Vec<String> = vec!["bin".into(), format!("T_{} [N·m]", r.spectrum.member), "time [h]".into()];
    for g in &r.gears {
        let m = if g.mesh == RatedMesh::Pair { String::new() } else { format!(" ({})", g.mesh.label()) };
        head.push(format!("U {} flank{m}", g.gear));
        head.push(format!("U {} root{m}", g.gear));
    }
    let mut t = Table::new(&head);
    for (i, b) in first.flank.bins.iter().enumerate() {
        let mut row = vec![b.load.label.clone(), num(b.load.torque_nm, 1), num(b.load.hours, 2)];
        for g in &r.gears {
            row.push(g.flank.bins.get(i).map_or("-".into(), |x| sci(x.damage)));
            row.push(g.root.bins.get(i).map_or("-".into(), |x| sci(x.damage)));
        }
        t.add_row(row);
    }
    t.right_from(1);
    let mut out = vec![Block::Table(t.captioned("damage per bin at the actual stresses (U = n / N)"))];
    // The governing gear's flank at its equivalent safety: the analogue of ISO 6336-6 Table C.2.
    let g = governing(r).unwrap_or(first);
    let l = &g.flank;
    let mut t = Table::new(&[
        "bin",
        "T [N·m]",
        "cycles",
        "K_Hβ",
        "K_Hβ (ISO 6336-1)",
        "K_v",
        "σ_H [MPa]",
        "σ_H·S_eq [MPa]",
        "Z_NT",
        "N_i",
        "U_i",
    ]);
    for b in l.bins.iter().filter(|b| b.load.cycles > 0.0) {
        t.add_row(vec![
            b.load.label.clone(),
            num(b.load.torque_nm, 1),
            sci(b.load.cycles),
            num(b.load.k_h_beta, 3),
            b.load.k_h_beta_computed.map_or("-".into(), |k| num(k, 3)),
            num(b.load.k_v, 4),
            num(b.load.stress_mpa, 1),
            num(b.stress_at_safety_mpa, 1),
            num(b.life_factor_at_safety, 3),
            b.permissible_cycles_at_safety.map_or("no damage".into(), sci),
            sci(b.damage_at_safety),
        ]);
    }
    t.right_from(1);
    out.push(Block::Table(t.captioned(format!(
        "{} flank{} at its equivalent safety S_eq = {} (analogue of ISO 6336-6:2019 Table C.2)",
        g.gear,
        if g.mesh == RatedMesh::Pair { String::new() } else { format!(" ({})", g.mesh.label()) },
        l.equivalent_safety.map_or("-".into(), |s| num(s, 4))
    ))));
    out
}

/// The gear and damage with the lowest equivalent safety relative to its minimum.
fn governing(r: &DutyResult) -> Option<&GearLife> {
    r.gears.iter().min_by(|a, b| {
        let k = |g: &GearLife| g.flank.equivalent_safety.map_or(f64::INFINITY, |s| s / g.flank.min_safety);
        k(a).total_cmp(&k(b))
    })
}

/// The life that governs a figure: the first part to fail's, else the lowest equivalent safety.
fn figure_life(r: &DutyResult) -> Option<(&GearLife, &Life)> {
    let mut best: Option<(&GearLife, &Life, f64)> = None;
    for g in &r.gears {
        for l in [&g.flank, &g.root] {
            let k = l.equivalent_safety.map_or(f64::INFINITY, |s| s / l.min_safety);
            if best.is_none_or(|b| k < b.2) {
                best = Some((g, l, k));
            }
        }
    }
    best.map(|(g, l, _)| (g, l))
}

/// The data tables of the life over the duty: `life.csv`, `life_bins.csv`,
/// `life_devices.csv`, `life_first_to_fail.csv`.
pub fn data(r: &DutyResult) -> Vec<DataTable> {
    vec![life_data(r), bins_data(r), devices_data(r), first_to_fail_data(r)]
}

fn full(x: f64) -> String {
    num(x, 6)
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:e}"))
}

fn life_data(r: &DutyResult) -> DataTable {
    let mut t = DataTable::new(
        "life.csv",
        &[
            "mesh",
            "gear",
            "damage",
            "damage_sum",
            "equivalent_safety",
            "min_safety",
            "life_h",
            "governing_bin",
            "pass",
            "static_bin",
            "static_torque_nm",
            "static_s_h",
            "static_s_f",
            "static_pass",
        ],
    );
    for g in &r.gears {
        for l in [&g.flank, &g.root] {
            let st = &g.static_check;
            t.add_row(vec![
                g.mesh.as_str().into(),
                g.gear.as_str().into(),
                l.failure.as_str().into(),
                format!("{:e}", l.damage_sum),
                opt(l.equivalent_safety),
                full(l.min_safety),
                opt(l.life_h),
                l.governing_bin.clone().unwrap_or_default(),
                l.pass().to_string(),
                st.bin.clone(),
                full(st.torque_nm),
                full(st.s_h),
                full(st.s_f),
                st.pass().to_string(),
            ]);
        }
    }
    t
}

fn bins_data(r: &DutyResult) -> DataTable {
    let mut t = DataTable::new(
        "life_bins.csv",
        &[
            "mesh",
            "gear",
            "damage",
            "bin",
            "torque_nm",
            "speed_rpm",
            "hours",
            "cycles",
            "k_h_beta",
            "k_v",
            "stress_mpa",
            "permissible_cycles",
            "damage_u",
            "stress_at_safety_mpa",
            "life_factor_at_safety",
            "permissible_cycles_at_safety",
            "damage_at_safety",
        ],
    );
    for g in &r.gears {
        for l in [&g.flank, &g.root] {
            for x in &l.bins {
                t.add_row(vec![
                    g.mesh.as_str().into(),
                    g.gear.as_str().into(),
                    l.failure.as_str().into(),
                    x.load.label.clone(),
                    full(x.load.torque_nm),
                    full(x.load.speed_rpm),
                    full(x.load.hours),
                    format!("{:e}", x.load.cycles),
                    full(x.load.k_h_beta),
                    full(x.load.k_v),
                    full(x.load.stress_mpa),
                    opt(x.permissible_cycles),
                    format!("{:e}", x.damage),
                    full(x.stress_at_safety_mpa),
                    full(x.life_factor_at_safety),
                    opt(x.permissible_cycles_at_safety),
                    format!("{:e}", x.damage_at_safety),
                ]);
            }
        }
    }
    t
}

fn devices_data(r: &DutyResult) -> DataTable {
    let mut t = DataTable::new(
        "life_devices.csv",
        &[
            "device",
            "engagements",
            "energy_per_engagement_j",
            "wear_life_engagements",
            "wear_fraction",
            "life_h",
            "basis",
        ],
    );
    for x in &r.devices {
        t.add_row(vec![
            x.device.into(),
            format!("{:e}", x.engagements),
            full(x.energy_per_engagement_j),
            opt(x.wear_life_engagements),
            opt(x.wear_fraction),
            opt(x.life_h),
            x.basis.clone(),
        ]);
    }
    t
}

fn first_to_fail_data(r: &DutyResult) -> DataTable {
    let mut t = DataTable::new("life_first_to_fail.csv", &["part", "life_h"]);
    if let Some(x) = &r.first_to_fail {
        t.add_row(vec![x.part.clone(), format!("{:e}", x.life_h)]);
    }
    t
}

fn svg_open(w: f64, h: f64, label: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" role=\"img\" aria-label=\"{0}\"><title>{0}</title>",
        escape(label)
    )
}

/// Damage per bin of the governing gear and damage (bars, log scale of U from 1e-8 up).
pub(crate) fn damage_svg(r: &DutyResult) -> String {
    let Some((g, l)) = figure_life(r) else { return String::new() };
    let (w, h, left, bottom) = (720.0, 320.0, 70.0, 90.0);
    let bins: Vec<_> = l.bins.iter().collect();
    let n = bins.len().max(1);
    let top = bins.iter().map(|b| b.damage).fold(0.0f64, f64::max);
    let title = format!("damage per bin: {} {} ({})", g.gear, l.failure.as_str(), g.mesh.label());
    let mut out = svg_open(w, h, &title);
    let floor = if top > 0.0 { (top.log10() - 8.0).floor() } else { -8.0 };
    let ceil = if top > 0.0 { top.log10().ceil() } else { 0.0 };
    let y = |u: f64| {
        let t = if u > 0.0 { ((u.log10() - floor) / (ceil - floor)).clamp(0.0, 1.0) } else { 0.0 };
        h - bottom - t * (h - bottom - 20.0)
    };
    let slot = (w - left - 10.0) / n as f64;
    out.push_str(&format!(
        "<line x1=\"{left}\" y1=\"{:.0}\" x2=\"{:.0}\" y2=\"{:.0}\" stroke=\"#333\"/><line x1=\"{left}\" y1=\"20\" x2=\"{left}\" y2=\"{:.0}\" stroke=\"#333\"/>",
        h - bottom,
        w - 10.0,
        h - bottom,
        h - bottom
    ));
    let mut e = floor as i32;
    while e <= ceil as i32 {
        let yy = y(10f64.powi(e));
        out.push_str(&format!(
            "<text x=\"{:.0}\" y=\"{:.1}\" font-size=\"9\" text-anchor=\"end\" font-family=\"sans-serif\">1e{e}</text>",
            left - 4.0,
            yy + 3.0
        ));
        e += 2;
    }
    for (k, b) in bins.iter().enumerate() {
        let x = left + slot * k as f64 + 0.1 * slot;
        if b.damage > 0.0 {
            out.push_str(&format!(
                "<rect x=\"{x:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"#7aa6d8\" stroke=\"#333\" stroke-width=\"0.3\"/>",
                y(b.damage),
                0.8 * slot,
                (h - bottom) - y(b.damage)
            ));
        }
        if n <= 60 {
            let cx = x + 0.4 * slot;
            out.push_str(&format!(
                "<text x=\"{cx:.1}\" y=\"{:.1}\" font-size=\"8\" text-anchor=\"end\" font-family=\"sans-serif\" transform=\"rotate(-60 {cx:.1} {:.1})\">{}</text>",
                h - bottom + 10.0,
                h - bottom + 10.0,
                escape(&b.load.label)
            ));
        }
    }
    out.push_str(&format!(
        "<text x=\"{left}\" y=\"14\" font-size=\"11\" font-family=\"sans-serif\">{}: U = n/N per bin (log scale), D = {}</text></svg>",
        escape(&title),
        sci(l.damage_sum)
    ));
    out
}

/// The governing gear's S–N curve with the spectrum on it: the stresses at the equivalent
/// safety against the cumulative cycles (highest stress first), log-log, as ISO 6336-6:2019
/// Fig. C.1 draws it, with the stresses at S = 1.
pub(crate) fn sn_svg(r: &DutyResult) -> String {
    let Some((g, l)) = figure_life(r) else { return String::new() };
    let Some(first) = l.bins.iter().find(|b| b.load.cycles > 0.0) else { return String::new() };
    let curve = first.load.curve;
    let s = l.equivalent_safety.unwrap_or(1.0);
    let (w, h, left, bottom) = (720.0, 360.0, 70.0, 50.0);
    let (n_lo, n_hi) = (2.0f64, 10.5f64); // log10 of cycles
    let mut bins: Vec<_> = l.bins.iter().filter(|b| b.load.cycles > 0.0).collect();
    bins.sort_by(|a, b| b.load.stress_mpa.total_cmp(&a.load.stress_mpa));
    let s_max = bins.iter().map(|b| b.load.stress_mpa * s).fold(curve.sigma_static_mpa, f64::max) * 1.1;
    let s_min = bins.iter().map(|b| b.load.stress_mpa).fold(curve.sigma_far_mpa, f64::min) * 0.8;
    let (ls_lo, ls_hi) = (s_min.max(1.0).log10(), s_max.max(2.0).log10());
    let x = |n: f64| left + (n.max(1.0).log10() - n_lo).clamp(0.0, n_hi - n_lo) / (n_hi - n_lo) * (w - left - 10.0);
    let y = |sg: f64| {
        h - bottom - (sg.max(1.0).log10() - ls_lo).clamp(0.0, ls_hi - ls_lo) / (ls_hi - ls_lo) * (h - bottom - 20.0)
    };
    let title = format!("S–N curve and spectrum: {} {} ({})", g.gear, l.failure.as_str(), g.mesh.label());
    let mut out = svg_open(w, h, &title);
    out.push_str(&format!(
        "<rect x=\"{left}\" y=\"20\" width=\"{:.0}\" height=\"{:.0}\" fill=\"none\" stroke=\"#333\"/>",
        w - left - 10.0,
        h - bottom - 20.0
    ));
    for e in 2..=10 {
        let xx = x(10f64.powi(e));
        out.push_str(&format!("<text x=\"{xx:.1}\" y=\"{:.0}\" font-size=\"9\" text-anchor=\"middle\" font-family=\"sans-serif\">1e{e}</text>", h - bottom + 12.0));
    }
    for k in 0..=4 {
        let sg = 10f64.powf(ls_lo + (ls_hi - ls_lo) * k as f64 / 4.0);
        out.push_str(&format!("<text x=\"{:.0}\" y=\"{:.1}\" font-size=\"9\" text-anchor=\"end\" font-family=\"sans-serif\">{sg:.0}</text>", left - 4.0, y(sg) + 3.0));
    }
    // The curve, sampled in log N.
    let mut pts = Vec::new();
    for k in 0..=170 {
        let n = 10f64.powf(n_lo + (n_hi - n_lo) * k as f64 / 170.0);
        pts.push(format!("{:.2},{:.2}", x(n), y(curve.strength_mpa(n))));
    }
    out.push_str(&format!("<polyline points=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"2\"/>", pts.join(" ")));
    // The spectrum as steps: stress against cumulative cycles, at S_eq and at S = 1.
    for (factor, colour) in [(s, "#c62828"), (1.0, "#1f5fa8")] {
        let mut cum = 0.0f64;
        let mut p = Vec::new();
        for b in &bins {
            let sg = b.load.stress_mpa * factor;
            p.push(format!("{:.2},{:.2}", x(cum.max(10f64.powf(n_lo))), y(sg)));
            cum += b.load.cycles;
            p.push(format!("{:.2},{:.2}", x(cum), y(sg)));
        }
        out.push_str(&format!(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\"/>",
            p.join(" ")
        ));
    }
    out.push_str(&format!(
        "<text x=\"{left}\" y=\"14\" font-size=\"11\" font-family=\"sans-serif\">{}: black S–N curve, blue spectrum (σ vs cumulative cycles), red spectrum × S_eq = {}</text></svg>",
        // The heading fits the figure's width (the browser test measures it).
        escape(&format!("{} {} ({})", g.gear, l.failure.as_str(), g.mesh.label())),
        num(s, 3)
    ));
    out
}
