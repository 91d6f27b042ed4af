//! Inline SVG figures for the HTML report: (a) the planetary stage to scale with involute tooth
//! outlines in mesh position, (b) the propulsion motor's torque–speed envelope with every load
//! case's operating point, (c) safety factors against their minimums. Numbers are written with
//! fixed decimals so that the output is byte-for-byte repeatable.

use crate::Analysis;
use crate::gears::mesh::CutGear;
use crate::gears::stage::GearSet;
use crate::report::html::escape;
use crate::vehicle::motor::Envelope;

/// Angular half-thickness of a tooth at radius r (mm), for r within its involute.
fn half_angle(g: &CutGear, r: f64) -> f64 {
    let i = &g.involute;
    let rb = 0.5 * i.base_diameter_mm.abs();
    let rr = r.max(rb * 1.000_001);
    let sign = if i.spec.teeth < 0 { -1.0 } else { 1.0 };
    let s = i.at(sign * 2.0 * rr).transverse_thickness_mm;
    s / (2.0 * rr)
}

/// Outline of a gear's teeth as (x, y) points around its centre, rotated by `rot` (rad).
fn outline(g: &CutGear, rot: f64) -> Vec<(f64, f64)> {
    let i = &g.involute;
    let z = i.spec.teeth.unsigned_abs() as usize;
    let internal = i.spec.teeth < 0;
    let ra = 0.5 * g.tip_diameter_mm.abs();
    let rf = 0.5 * g.root_diameter_mm.abs();
    let rb = 0.5 * i.base_diameter_mm.abs();
    let steps = 8;
    let mut pts = Vec::with_capacity(z * (2 * steps + 6));
    let pitch = 2.0 * std::f64::consts::PI / z as f64;
    // Radii along a flank, from the root to the tip of the tooth.
    let flank: Vec<f64> = (0..=steps).map(|k| rf + (ra - rf) * k as f64 / steps as f64).collect();
    for k in 0..z {
        let c = rot + pitch * k as f64;
        // Leading flank, root to tip.
        for &r in &flank {
            let a = if !internal && r < rb { half_angle(g, rb) } else { half_angle(g, r) };
            pts.push((r * (c - a).cos(), r * (c - a).sin()));
        }
        // Trailing flank, tip to root.
        for &r in flank.iter().rev() {
            let a = if !internal && r < rb { half_angle(g, rb) } else { half_angle(g, r) };
            pts.push((r * (c + a).cos(), r * (c + a).sin()));
        }
    }
    pts
}

fn path(pts: &[(f64, f64)], cx: f64, cy: f64, scale: f64) -> String {
    let mut d = String::new();
    for (n, (x, y)) in pts.iter().enumerate() {
        d.push_str(&format!("{}{:.2},{:.2}", if n == 0 { "M" } else { "L" }, cx + x * scale, cy - y * scale));
    }
    d.push('Z');
    d
}

fn circle(cx: f64, cy: f64, r: f64) -> String {
    format!("M{:.2},{:.2}a{r:.2},{r:.2} 0 1,0 {:.2},0a{r:.2},{r:.2} 0 1,0 {:.2},0Z", cx - r, cy, 2.0 * r, -2.0 * r)
}

/// (a) The stage to scale, teeth in mesh: sun tooth on the +x axis; each planet turned so that a
/// space meets the sun's tooth phase on its line of centres (φ_j = θ_j + π + π/z_p + 2π f_j/z_p,
/// f_j the sun's tooth phase at θ_j); the ring turned to the first planet's phase likewise.
pub fn stage(g: &GearSet) -> String {
    let size = 560.0;
    let ring_outer = 0.5 * g.ring.root_diameter_mm + 3.5 * g.normal_module_mm;
    let scale = (size / 2.0 - 10.0) / ring_outer;
    let (cx, cy) = (size / 2.0, size / 2.0);
    let (zs, zp, zr) = (f64::from(g.teeth.sun), f64::from(g.teeth.planet), f64::from(g.teeth.ring));
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {size:.0} {size:.0}\" width=\"{size:.0}\" height=\"{size:.0}\" role=\"img\" aria-label=\"planetary stage to scale\"><title>Planetary stage {}/{}/{}, {} planets, to scale</title>",
        g.teeth.sun, g.teeth.planet, g.teeth.ring, g.planets
    );
    // Ring: rim circle and tooth boundary, even-odd fill.
    // Ring: planet 0 sits at θ = 0 turned by φ_0; its tooth nearest the ring contact is δ_p off
    // that line, which maps to (z_p/z_r) δ_p on the ring, where a ring space must be:
    // ψ = (z_p/z_r) δ_p − π/z_r.
    let phi0 = std::f64::consts::PI + std::f64::consts::PI / zp;
    let delta_p = phi0 - two_pi / zp * (phi0 * zp / two_pi).round();
    let ring_pts = outline(&g.ring.cut, zp / zr * delta_p - std::f64::consts::PI / zr);
    out.push_str(&format!(
        "<path d=\"{}{}\" fill=\"#c9ced6\" fill-rule=\"evenodd\" stroke=\"#333\" stroke-width=\"0.6\"/>",
        circle(cx, cy, ring_outer * scale),
        path(&ring_pts, cx, cy, scale)
    ));
    out.push_str(&format!(
        "<path d=\"{}\" fill=\"#e8b04a\" stroke=\"#333\" stroke-width=\"0.6\"/>",
        path(&outline(&g.sun.cut, 0.0), cx, cy, scale)
    ));
    let a = g.center_distance_mm;
    for j in 0..g.planets {
        let theta = two_pi * f64::from(j) / f64::from(g.planets);
        let f = (theta * zs / two_pi).fract();
        let f = if f > 0.5 { f - 1.0 } else { f };
        let phi = theta + std::f64::consts::PI + std::f64::consts::PI / zp + two_pi * f / zp;
        let (px, py) = (cx + a * theta.cos() * scale, cy - a * theta.sin() * scale);
        out.push_str(&format!(
            "<path d=\"{}\" fill=\"#7aa6d8\" stroke=\"#333\" stroke-width=\"0.6\"/>",
            path(&outline(&g.planet.cut, phi), px, py, scale)
        ));
        out.push_str(&format!("<circle cx=\"{px:.2}\" cy=\"{py:.2}\" r=\"2\" fill=\"#333\"/>"));
    }
    out.push_str(&format!("<circle cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"2\" fill=\"#333\"/>"));
    out.push_str(&format!(
        "<text x=\"8\" y=\"{:.0}\" font-size=\"12\" font-family=\"sans-serif\">z = {}/{}/{}, m_n = {} mm, a_w = {:.3} mm, ring Ø{:.1} mm</text></svg>",
        size - 8.0,
        g.teeth.sun,
        g.teeth.planet,
        g.teeth.ring,
        g.normal_module_mm,
        a,
        g.ring.reference_diameter_mm
    ));
    out
}

/// (b) The propulsion motor's peak and rated envelopes with each case's points for both sides:
/// the demand (red when beyond the peak envelope) and where coupling puts the motor (blue).
pub fn envelope(a: &Analysis) -> String {
    let (w, h, l, b) = (640.0, 400.0, 60.0, 40.0);
    let m = &a.design.propulsion_motor;
    let peak = Envelope::peak(m);
    let rated = Envelope::rated(m);
    let n_max = a
        .load_cases
        .iter()
        .flat_map(|c| [c.outer.motor_speed_rpm, c.inner.motor_speed_rpm])
        .fold(m.max_speed_rpm, f64::max);
    let t_max = a
        .load_cases
        .iter()
        .flat_map(|c| [c.outer.motor_torque_nm.abs(), c.inner.motor_torque_nm.abs()])
        .fold(m.max_torque_nm, f64::max)
        * 1.1;
    let x = |n: f64| l + n / n_max * (w - l - 10.0);
    let y = |t: f64| h - b - t / t_max * (h - b - 10.0);
    let curve = |e: &Envelope| {
        (0..=100)
            .map(|k| {
                let n = e.max_speed_rpm * k as f64 / 100.0;
                format!("{}{:.2},{:.2}", if k == 0 { "M" } else { "L" }, x(n), y(e.torque_at(n)))
            })
            .collect::<String>()
    };
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" role=\"img\" aria-label=\"motor envelope\"><title>Propulsion motor envelope and load cases</title>"
    );
    out.push_str(&format!("<line x1=\"{l}\" y1=\"{:.0}\" x2=\"{:.0}\" y2=\"{:.0}\" stroke=\"#333\"/><line x1=\"{l}\" y1=\"10\" x2=\"{l}\" y2=\"{:.0}\" stroke=\"#333\"/>", h - b, w - 10.0, h - b, h - b));
    for k in 0..=5 {
        let n = n_max * k as f64 / 5.0;
        let t = t_max * k as f64 / 5.0;
        out.push_str(&format!("<text x=\"{:.1}\" y=\"{:.0}\" font-size=\"10\" text-anchor=\"middle\" font-family=\"sans-serif\">{n:.0}</text>", x(n), h - b + 14.0));
        out.push_str(&format!("<text x=\"{:.0}\" y=\"{:.1}\" font-size=\"10\" text-anchor=\"end\" font-family=\"sans-serif\">{t:.0}</text>", l - 4.0, y(t) + 3.0));
    }
    out.push_str(&format!("<text x=\"{:.0}\" y=\"{:.0}\" font-size=\"11\" text-anchor=\"middle\" font-family=\"sans-serif\">motor speed [1/min]</text>", (w + l) / 2.0, h - 6.0));
    out.push_str(&format!("<text x=\"14\" y=\"{:.0}\" font-size=\"11\" font-family=\"sans-serif\" transform=\"rotate(-90 14 {:.0})\">|T| [N·m]</text>", h / 2.0, h / 2.0));
    out.push_str(&format!("<path d=\"{}\" fill=\"none\" stroke=\"#1b5e20\" stroke-width=\"2\"/>", curve(&peak)));
    out.push_str(&format!(
        "<path d=\"{}\" fill=\"none\" stroke=\"#1b5e20\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>",
        curve(&rated)
    ));
    for (c, cc) in a.load_cases.iter().zip(&a.couplings) {
        for (t, sc) in [(&c.outer, &cc.outer), (&c.inner, &cc.inner)] {
            let (px, py) = (x(t.motor_speed_rpm), y(t.motor_torque_nm.abs()));
            let beyond = !t.limits.within_peak();
            let (qx, qy) = (x(sc.propulsion.speed_rpm), y(sc.propulsion.torque_nm.abs()));
            if beyond {
                out.push_str(&format!("<line x1=\"{px:.2}\" y1=\"{py:.2}\" x2=\"{qx:.2}\" y2=\"{qy:.2}\" stroke=\"#1565c0\" stroke-width=\"0.8\"/>"));
                out.push_str(&format!("<circle cx=\"{qx:.2}\" cy=\"{qy:.2}\" r=\"3\" fill=\"#1565c0\"/>"));
            }
            out.push_str(&format!(
                "<circle cx=\"{px:.2}\" cy=\"{py:.2}\" r=\"3.5\" fill=\"{}\"><title>{}: {:.1} N·m at {:.0} 1/min</title></circle>",
                if beyond { "#c62828" } else { "#2e7d32" },
                escape(&c.name),
                t.motor_torque_nm,
                t.motor_speed_rpm
            ));
        }
    }
    out.push_str("<text x=\"70\" y=\"24\" font-size=\"11\" font-family=\"sans-serif\">solid: peak envelope, dashed: rated envelope</text>");
    out.push_str("<text x=\"70\" y=\"38\" font-size=\"11\" font-family=\"sans-serif\">red: demand beyond the peak envelope, green: within, blue: the motor with coupling</text></svg>");
    out
}

/// (c) Safety factors per gear and mesh (S_H and S_F) against their minimums.
pub fn safety(a: &Analysis) -> String {
    let Some(r) = &a.rating else { return String::new() };
    let (w, h, l, b) = (640.0, 300.0, 60.0, 60.0);
    let n = r.governing.len().max(1);
    let s_top = r.governing.iter().flat_map(|g| [g.s_h, g.s_f]).fold(r.min_safety.1 * 1.2, f64::max) * 1.08;
    let y = |s: f64| h - b - s / s_top * (h - b - 10.0);
    let slot = (w - l - 10.0) / n as f64;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" role=\"img\" aria-label=\"safety factors\"><title>Safety factors against their minimums</title>"
    );
    out.push_str(&format!(
        "<line x1=\"{l}\" y1=\"{:.0}\" x2=\"{:.0}\" y2=\"{:.0}\" stroke=\"#333\"/>",
        h - b,
        w - 10.0,
        h - b
    ));
    for (k, g) in r.governing.iter().enumerate() {
        let x0 = l + slot * k as f64 + slot * 0.15;
        let bw = slot * 0.3;
        for (j, (s, min, colour)) in
            [(g.s_h, r.min_safety.0, "#7aa6d8"), (g.s_f, r.min_safety.1, "#e8b04a")].into_iter().enumerate()
        {
            let bx = x0 + bw * j as f64;
            out.push_str(&format!("<rect x=\"{bx:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{colour}\" stroke=\"#333\" stroke-width=\"0.5\"/>", y(s), bw * 0.9, (h - b) - y(s)));
            out.push_str(&format!(
                "<line x1=\"{bx:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#c62828\" stroke-width=\"2\"/>",
                y(min),
                bx + bw * 0.9,
                y(min)
            ));
            out.push_str(&format!("<text x=\"{:.2}\" y=\"{:.2}\" font-size=\"9\" text-anchor=\"middle\" font-family=\"sans-serif\">{s:.2}</text>", bx + bw * 0.45, y(s) - 3.0));
        }
        out.push_str(&format!(
            "<text x=\"{:.2}\" y=\"{:.0}\" font-size=\"10\" text-anchor=\"middle\" font-family=\"sans-serif\">{} / {}</text>",
            x0 + bw,
            h - b + 14.0,
            escape(&g.mesh.replace('_', "–")),
            escape(g.gear)
        ));
    }
    out.push_str(&format!("<text x=\"{l}\" y=\"{:.0}\" font-size=\"11\" font-family=\"sans-serif\">blue: S_H, amber: S_F; red lines: S_Hmin = {}, S_Fmin = {}</text></svg>", h - 20.0, r.min_safety.0, r.min_safety.1));
    out
}
