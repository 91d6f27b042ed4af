//! Inline SVG figures for the HTML report: (a) the planetary stage to scale with involute tooth
//! outlines in mesh position, (b) the propulsion motor's torque–speed envelope with every load
//! case's operating point, (c) safety factors against their minimums. Numbers are written with
//! fixed decimals so that the output is byte-for-byte repeatable.

use crate::Analysis;
use crate::gears::mesh::CutGear;
use crate::gears::stage::GearSet;
use crate::ids::Side;
use crate::report::format::{num, push_fixed};
use crate::report::html::escape;
use crate::vehicle::motor::Envelope;

pub mod plot;

/// Angular half-thickness of a tooth at radius r (mm), for r within its involute.
fn half_angle(g: &CutGear, r: f64) -> f64 {
    let i = &g.involute;
    let rb = 0.5 * i.base_diameter_mm.abs();
    let rr = r.max(rb * 1.000_001);
    let sign = if i.spec.teeth < 0 { -1.0 } else { 1.0 };
    let s = i.at(sign * 2.0 * rr).transverse_thickness_mm;
    s / (2.0 * rr)
}

/// Outline of a gear's teeth as (x, y) points around its centre, rotated by `rot` (rad): each
/// flank sampled at 24 radii (the involute above the base circle, radial below it), joined by
/// arcs along the tip and the root circles, so that the drawing is smooth at any zoom.
fn outline(g: &CutGear, rot: f64) -> Vec<(f64, f64)> {
    let i = &g.involute;
    let z = i.spec.teeth.unsigned_abs() as usize;
    let internal = i.spec.teeth < 0;
    let ra = 0.5 * g.tip_diameter_mm.abs();
    let rf = 0.5 * g.root_diameter_mm.abs();
    let rb = 0.5 * i.base_diameter_mm.abs();
    let steps = 24;
    let pitch = std::f64::consts::TAU / z as f64;
    let half = |r: f64| if !internal && r < rb { half_angle(g, rb) } else { half_angle(g, r) };
    let flank: Vec<(f64, f64)> = (0..=steps)
        .map(|k| {
            let r = rf + (ra - rf) * k as f64 / steps as f64;
            (r, half(r))
        })
        .collect();
    // An arc of radius r from angle a0 to a1 (exclusive of both ends), about 0.02 rad a step.
    let arc = |pts: &mut Vec<(f64, f64)>, r: f64, a0: f64, a1: f64| {
        let n = ((a1 - a0).abs() / 0.02).ceil().max(1.0) as usize;
        for k in 1..n {
            let a = a0 + (a1 - a0) * k as f64 / n as f64;
            pts.push((r * a.cos(), r * a.sin()));
        }
    };
    let mut pts = Vec::with_capacity(z * (2 * steps + 40));
    for k in 0..z {
        let c = rot + pitch * k as f64;
        for &(r, a) in &flank {
            pts.push((r * (c - a).cos(), r * (c - a).sin()));
        }
        let tip = flank[steps].1;
        arc(&mut pts, ra, c - tip, c + tip);
        for &(r, a) in flank.iter().rev() {
            pts.push((r * (c + a).cos(), r * (c + a).sin()));
        }
        let root = flank[0].1;
        arc(&mut pts, rf, c + root, c + pitch - root);
    }
    pts
}

fn path(pts: &[(f64, f64)], cx: f64, cy: f64, scale: f64) -> String {
    let mut d = String::with_capacity(pts.len() * 14 + 1);
    for (n, (x, y)) in pts.iter().enumerate() {
        d.push(if n == 0 { 'M' } else { 'L' });
        push_fixed(&mut d, cx + x * scale, 2);
        d.push(',');
        push_fixed(&mut d, cy - y * scale, 2);
    }
    d.push('Z');
    d
}

/// A circle as a path of four quarter arcs (absolute), for an even-odd fill with an outline.
fn circle(cx: f64, cy: f64, r: f64) -> String {
    format!(
        "M{:.2},{cy:.2}A{r:.2},{r:.2} 0 0,0 {cx:.2},{:.2}A{r:.2},{r:.2} 0 0,0 {:.2},{cy:.2}A{r:.2},{r:.2} 0 0,0 {cx:.2},{:.2}A{r:.2},{r:.2} 0 0,0 {:.2},{cy:.2}Z",
        cx + r,
        cy - r,
        cx - r,
        cy + r,
        cx + r
    )
}

/// Text with a white halo, readable over the teeth.
fn halo(x: f64, y: f64, size: f64, anchor: &str, s: &str) -> String {
    plot::text(x, y, size, anchor, s).replacen(
        "<text ",
        "<text paint-order=\"stroke\" stroke=\"#fff\" stroke-width=\"3\" ",
        1,
    )
}

/// (a) The stage to scale, teeth in mesh: sun tooth on the +x axis; each planet turned so that a
/// space meets the sun's tooth phase on its line of centres (φ_j = θ_j + π + π/z_p + 2π f_j/z_p,
/// f_j the sun's tooth phase at θ_j); the ring turned to the first planet's phase likewise.
/// Reference (pitch) circles dash-dotted, the carrier circle dashed, the centre distance a_w
/// dimensioned, each member labelled; planets whose tip circles overlap are drawn red.
pub fn stage(g: &GearSet) -> String {
    let f = StageFrame::of(g);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" role=\"img\" aria-label=\"planetary stage to scale\"><title>Planetary stage {}/{}/{}, {} planets, to scale</title>",
        g.teeth.sun,
        g.teeth.planet,
        g.teeth.ring,
        g.planets,
        w = f.width,
        h = f.height
    );
    let angles = planet_angles(g);
    let collisions = stage_gears(g, &f, &angles, &mut out);
    stage_reference_circles(g, &f, &angles, &mut out);
    let t0 = angles.first().copied().unwrap_or(0.0);
    stage_center_distance(&f, g.center_distance_mm, t0, &mut out);
    let ly = stage_labels(g, &f, t0, &mut out);
    stage_key(f.size + 16.0, ly, &mut out);
    stage_caption(g, &f, collisions, &mut out);
    out.push_str("</svg>");
    out
}

/// The drawing's square of `size` px (the stage, centred at (cx, cy)) with a label column to its
/// right and a caption band below; `scale` px per mm fits the ring's rim into the square.
struct StageFrame {
    size: f64,
    width: f64,
    height: f64,
    ring_outer_mm: f64,
    scale: f64,
    cx: f64,
    cy: f64,
}

impl StageFrame {
    fn of(g: &GearSet) -> StageFrame {
        let size = 560.0;
        let ring_outer_mm = 0.5 * g.ring.root_diameter_mm + crate::gears::stage::MIN_RIM_MODULES * g.normal_module_mm;
        StageFrame {
            size,
            width: 760.0,
            height: size + 64.0,
            ring_outer_mm,
            scale: (size / 2.0 - 12.0) / ring_outer_mm,
            cx: size / 2.0,
            cy: size / 2.0,
        }
    }

    /// A planet's centre at carrier angle `theta` (rad), in px.
    fn planet_centre(&self, a: f64, theta: f64) -> (f64, f64) {
        (self.cx + a * theta.cos() * self.scale, self.cy - a * theta.sin() * self.scale)
    }
}

/// The planets' angles (rad): the assembly's own (unequal spacing too), else 360°/N.
fn planet_angles(g: &GearSet) -> Vec<f64> {
    if g.phasing.planets.len() == g.planets as usize {
        g.phasing.planets.iter().map(|p| p.angle_deg.to_radians()).collect()
    } else {
        (0..g.planets).map(|j| std::f64::consts::TAU * f64::from(j) / f64::from(g.planets)).collect()
    }
}

/// The ring, the sun and the planets in mesh position, with the centres marked; returns how many
/// planets are drawn red because their tip circles overlap a neighbour's (the adjacency
/// condition failed).
fn stage_gears(g: &GearSet, f: &StageFrame, angles: &[f64], out: &mut String) -> usize {
    let (cx, cy, scale) = (f.cx, f.cy, f.scale);
    let (zs, zp, zr) = (f64::from(g.teeth.sun), f64::from(g.teeth.planet), f64::from(g.teeth.ring));
    let two_pi = std::f64::consts::TAU;
    let pi = std::f64::consts::PI;
    // Ring: planet 0 sits at θ = 0 turned by φ_0; its tooth nearest the ring contact is δ_p off
    // that line, which maps to (z_p/z_r) δ_p on the ring, where a ring space must be:
    // ψ = (z_p/z_r) δ_p − π/z_r.
    let phi0 = pi + pi / zp;
    let delta_p = phi0 - two_pi / zp * (phi0 * zp / two_pi).round();
    let ring_pts = outline(&g.ring.cut, zp / zr * delta_p - pi / zr);
    out.push_str(&format!(
        "<path class=\"gear ring\" d=\"{}{}\" fill=\"#c9ced6\" fill-rule=\"evenodd\" stroke=\"#333\" stroke-width=\"0.6\"/>",
        circle(cx, cy, f.ring_outer_mm * scale),
        path(&ring_pts, cx, cy, scale)
    ));
    out.push_str(&format!(
        "<path class=\"gear sun\" d=\"{}\" fill=\"#e8b04a\" stroke=\"#333\" stroke-width=\"0.6\"/>",
        path(&outline(&g.sun.cut, 0.0), cx, cy, scale)
    ));
    let a = g.center_distance_mm;
    let tip = g.planet.tip_diameter_mm;
    let mut sorted = angles.to_vec();
    sorted.sort_by(f64::total_cmp);
    let clash = |theta: f64| {
        sorted.len() > 1
            && sorted.iter().any(|&o| {
                let d = (theta - o).rem_euclid(two_pi);
                let d = d.min(two_pi - d);
                d > 1e-9 && 2.0 * a * (d / 2.0).sin() < tip
            })
    };
    let mut collisions = 0;
    for &theta in angles {
        let fr = (theta * zs / two_pi).fract();
        let fr = if fr > 0.5 { fr - 1.0 } else { fr };
        let phi = theta + pi + pi / zp + two_pi * fr / zp;
        let (px, py) = f.planet_centre(a, theta);
        let bad = clash(theta);
        collisions += usize::from(bad);
        out.push_str(&format!(
            "<path class=\"gear planet{}\" d=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>",
            if bad { " collides" } else { "" },
            path(&outline(&g.planet.cut, phi), px, py, scale),
            if bad { "#ef9a9a" } else { "#7aa6d8" },
            if bad { RED } else { "#333" },
            if bad { "1.5" } else { "0.6" }
        ));
        out.push_str(&format!("<circle cx=\"{px:.2}\" cy=\"{py:.2}\" r=\"2\" fill=\"#333\"/>"));
    }
    out.push_str(&format!("<circle cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"2\" fill=\"#333\"/>"));
    collisions
}

/// The dash-dot pattern of reference circles.
const DASH_DOT: &str = "stroke-dasharray=\"10 3 2 3\"";

/// Reference (pitch) circles, dash-dot, and the carrier circle through the planet centres.
fn stage_reference_circles(g: &GearSet, f: &StageFrame, angles: &[f64], out: &mut String) {
    let (cx, cy, scale) = (f.cx, f.cy, f.scale);
    for (r, c) in [(g.sun.reference_diameter_mm / 2.0, cx), (g.ring.reference_diameter_mm.abs() / 2.0, cx)] {
        out.push_str(&format!(
            "<circle class=\"pitch\" cx=\"{c:.2}\" cy=\"{cy:.2}\" r=\"{:.2}\" fill=\"none\" stroke=\"#000\" stroke-width=\"0.9\" {DASH_DOT}/>",
            r * scale
        ));
    }
    let a = g.center_distance_mm;
    for &theta in angles {
        let (px, py) = f.planet_centre(a, theta);
        out.push_str(&format!(
            "<circle class=\"pitch\" cx=\"{px:.2}\" cy=\"{py:.2}\" r=\"{:.2}\" fill=\"none\" stroke=\"#000\" stroke-width=\"0.9\" {DASH_DOT}/>",
            g.planet.reference_diameter_mm / 2.0 * scale
        ));
    }
    out.push_str(&format!(
        "<circle class=\"carrier\" cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"{:.2}\" fill=\"none\" stroke=\"#555\" stroke-width=\"0.7\" stroke-dasharray=\"4 3\"/>",
        a * scale
    ));
}

/// The centre distance `a` (mm), dimensioned along the line of centres of the first planet (at
/// carrier angle `t0`, rad): extension lines, the dimension line with its two arrows, the value.
fn stage_center_distance(f: &StageFrame, a: f64, t0: f64, out: &mut String) {
    let (cx, cy, scale) = (f.cx, f.cy, f.scale);
    let (ux, uy) = (t0.cos(), -t0.sin());
    let (nx, ny) = (-uy, ux);
    let off = -16.0;
    let (x1, y1) = (cx + nx * off, cy + ny * off);
    let (x2, y2) = (cx + (a * scale) * ux + nx * off, cy + (a * scale) * uy + ny * off);
    out.push_str(&format!(
        "<g class=\"dimension\"><line x1=\"{cx:.2}\" y1=\"{cy:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#000\" stroke-width=\"0.6\"/><line x1=\"{:.2}\" y1=\"{:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#000\" stroke-width=\"0.6\"/><line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"#000\" stroke-width=\"0.9\"/>",
        cx + nx * (off - 4.0),
        cy + ny * (off - 4.0),
        cx + a * scale * ux,
        cy + a * scale * uy,
        cx + a * scale * ux + nx * (off - 4.0),
        cy + a * scale * uy + ny * (off - 4.0),
    ));
    for (px, py, dir) in [(x1, y1, 1.0), (x2, y2, -1.0)] {
        let (bx, by) = (px + dir * ux * 8.0, py + dir * uy * 8.0);
        out.push_str(&format!(
            "<path d=\"M{px:.2},{py:.2}L{:.2},{:.2}L{:.2},{:.2}Z\" fill=\"#000\"/>",
            bx + nx * 2.5,
            by + ny * 2.5,
            bx - nx * 2.5,
            by - ny * 2.5
        ));
    }
    out.push_str(&halo(
        (x1 + x2) / 2.0 + nx * 8.0,
        (y1 + y2) / 2.0 + ny * 8.0,
        11.0,
        "middle",
        &format!("a_w = {a:.3} mm"),
    ));
    out.push_str("</g>");
}

/// Ring, planet and sun labels with leader lines into the column right of the drawing; returns
/// the height the column has reached.
fn stage_labels(g: &GearSet, f: &StageFrame, t0: f64, out: &mut String) -> f64 {
    let (cx, cy, scale) = (f.cx, f.cy, f.scale);
    let lx = f.size + 16.0;
    let mut ly = 40.0;
    let mut label = |tx: f64, ty: f64, lines: &[String]| {
        out.push_str(&format!(
            "<line class=\"leader\" x1=\"{tx:.2}\" y1=\"{ty:.2}\" x2=\"{:.2}\" y2=\"{:.2}\" stroke=\"#555\" stroke-width=\"0.6\"/><circle cx=\"{tx:.2}\" cy=\"{ty:.2}\" r=\"1.8\" fill=\"#555\"/>",
            lx - 4.0,
            ly - 4.0
        ));
        for (k, l) in lines.iter().enumerate() {
            out.push_str(&plot::text(lx, ly + 14.0 * k as f64, if k == 0 { 12.0 } else { 10.0 }, "start", l));
        }
        ly += 14.0 * lines.len() as f64 + 18.0;
    };
    let rr = g.ring.reference_diameter_mm.abs() / 2.0;
    let ring_outer = f.ring_outer_mm;
    let ring_at = (
        cx + (rr + 0.6 * (ring_outer - rr)) * scale * std::f64::consts::FRAC_1_SQRT_2,
        cy - (rr + 0.6 * (ring_outer - rr)) * scale * std::f64::consts::FRAC_1_SQRT_2,
    );
    label(
        ring_at.0,
        ring_at.1,
        &[
            format!("ring, z = {}", g.teeth.ring),
            format!("d = {:.2} mm", g.ring.reference_diameter_mm.abs()),
            format!("d_a = {:.2}, d_f = {:.2} mm", g.ring.tip_diameter_mm.abs(), g.ring.root_diameter_mm.abs()),
        ],
    );
    let a = g.center_distance_mm;
    let p_at = (
        cx + a * t0.cos() * scale + 0.35 * g.planet.reference_diameter_mm * scale * std::f64::consts::FRAC_1_SQRT_2,
        cy - a * t0.sin() * scale - 0.35 * g.planet.reference_diameter_mm * scale * std::f64::consts::FRAC_1_SQRT_2,
    );
    label(
        p_at.0,
        p_at.1,
        &[
            format!("planet, z = {} (× {})", g.teeth.planet, g.planets),
            format!("d = {:.2} mm", g.planet.reference_diameter_mm),
            format!("d_a = {:.2}, d_f = {:.2} mm", g.planet.tip_diameter_mm, g.planet.root_diameter_mm),
        ],
    );
    label(
        cx + 0.2 * g.sun.reference_diameter_mm * scale,
        cy - 0.2 * g.sun.reference_diameter_mm * scale,
        &[
            format!("sun, z = {}", g.teeth.sun),
            format!("d = {:.2} mm", g.sun.reference_diameter_mm),
            format!("d_a = {:.2}, d_f = {:.2} mm", g.sun.tip_diameter_mm, g.sun.root_diameter_mm),
        ],
    );
    ly
}

/// The key of the line styles, at (lx, ly).
fn stage_key(lx: f64, ly: f64, out: &mut String) {
    out.push_str(&format!(
        "<line x1=\"{lx:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#222\" {DASH_DOT}/>",
        ly,
        lx + 28.0,
        ly
    ));
    out.push_str(&plot::text(lx + 34.0, ly + 4.0, 10.0, "start", "reference circles"));
    out.push_str(&format!(
        "<line x1=\"{lx:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#555\" stroke-dasharray=\"4 3\"/>",
        ly + 16.0,
        lx + 28.0,
        ly + 16.0
    ));
    out.push_str(&plot::text(lx + 34.0, ly + 20.0, 10.0, "start", "carrier circle"));
}

/// The caption band under the drawing: the stage's data, then the collisions or the view.
fn stage_caption(g: &GearSet, f: &StageFrame, collisions: usize, out: &mut String) {
    let cap = f.size + 22.0;
    out.push_str(&plot::text(
        8.0,
        cap,
        12.0,
        "start",
        &format!(
            "z = {}/{}/{}, {} planets, m_n = {} mm, α_n = {}°, β = {:.3}°, a_w = {:.3} mm, ratio {:.4}",
            g.teeth.sun,
            g.teeth.planet,
            g.teeth.ring,
            g.planets,
            g.normal_module_mm,
            g.normal_pressure_angle_deg,
            g.helix_angle_deg,
            g.center_distance_mm,
            g.ratio
        ),
    ));
    let second = if collisions > 0 {
        format!(
            "{collisions} planets drawn red: their tip circles (d_a = {:.2} mm) overlap a neighbour's",
            g.planet.tip_diameter_mm
        )
    } else {
        format!(
            "seen from the input side, to scale; planet 1 on the +x axis, ring Ø{:.1} mm at the root + {} m_n rim",
            2.0 * f.ring_outer_mm,
            crate::gears::stage::MIN_RIM_MODULES
        )
    };
    out.push_str(&plot::text(8.0, cap + 18.0, 11.0, "start", &second));
}

/// Colours shared by the figures.
const GREEN: &str = "#2e7d32";
const RED: &str = "#c62828";
const BLUE: &str = "#1565c0";
const ENVELOPE: &str = "#1b5e20";

/// (b) The propulsion motor's peak and rated envelopes with each case's points for both sides:
/// the demand (red when beyond the peak envelope, green within) and, where coupling moves it,
/// where the motor runs with the device (blue). Every point carries its load case's number;
/// the key beside the plot names the cases.
pub fn envelope(a: &Analysis) -> String {
    let (w, h) = (780.0, 440.0);
    let (left, right, top, bottom) = (70.0, 530.0, 20.0, 380.0);
    let m = &a.design.propulsion_motor;
    let peak = Envelope::peak(m);
    let rated = Envelope::rated(m);
    let n_max = a
        .load_cases
        .iter()
        .flat_map(|c| [c.outer.motor_speed_rpm, c.inner.motor_speed_rpm])
        .map(finite)
        .fold(m.max_speed_rpm, f64::max);
    let t_max = a
        .load_cases
        .iter()
        .flat_map(|c| [c.outer.motor_torque_nm.abs(), c.inner.motor_torque_nm.abs()])
        .map(finite)
        .fold(m.max_torque_nm, f64::max);
    let xt = plot::nice_ticks(0.0, n_max, 5);
    let yt = plot::nice_ticks(0.0, t_max, 6);
    let x = plot::Scale { d0: xt.lo, d1: xt.hi, p0: left, p1: right };
    let y = plot::Scale { d0: yt.lo, d1: yt.hi, p0: bottom, p1: top };
    let curve = |e: &Envelope| {
        (0..=200)
            .map(|k| {
                let n = e.max_speed_rpm * k as f64 / 200.0;
                format!("{}{:.2},{:.2}", if k == 0 { "M" } else { "L" }, x.at(n), y.at(e.torque_at(n)))
            })
            .collect::<String>()
    };
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" role=\"img\" aria-label=\"motor envelope\"><title>Propulsion motor envelope and load cases</title>"
    );
    out.push_str(&plot::x_axis(&x, &xt, bottom, Some(top), "motor speed n [1/min]"));
    out.push_str(&plot::y_axis(&y, &yt, left, Some(right), "motor torque |T| [N·m]", 18.0));
    out.push_str(&format!(
        "<path class=\"series\" d=\"{}\" fill=\"none\" stroke=\"{ENVELOPE}\" stroke-width=\"2\"/>",
        curve(&peak)
    ));
    out.push_str(&format!(
        "<path class=\"series\" d=\"{}\" fill=\"none\" stroke=\"{ENVELOPE}\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\"/>",
        curve(&rated)
    ));
    let mut labels = plot::Labels::new(plot::Rect { x: left + 2.0, y: top, w: right - left - 2.0, h: bottom - top });
    out.push_str(&envelope_points(a, &x, &y, &mut labels));
    out.push_str(&envelope_key(a, right + 18.0, top, h));
    out.push_str("</svg>");
    out
}

/// Each load case's demand on both sides (red beyond the peak envelope, green within) and,
/// where coupling moves it, the motor's point with the device (blue) tied to it; one number
/// label per case and spot.
fn envelope_points(a: &Analysis, x: &plot::Scale, y: &plot::Scale, labels: &mut plot::Labels) -> String {
    let mut points = String::new();
    let mut placed: Vec<(usize, f64, f64)> = Vec::new();
    let mut markers: Vec<(usize, f64, f64)> = Vec::new();
    for (k, (c, cc)) in a.load_cases.iter().zip(&a.couplings).enumerate() {
        for (side, t, sc) in [(Side::Outer, &c.outer, &cc.outer), (Side::Inner, &c.inner, &cc.inner)] {
            let (px, py) = (x.at(finite(t.motor_speed_rpm)), y.at(finite(t.motor_torque_nm.abs())));
            let beyond = !t.limits.within_peak();
            if beyond {
                let (qx, qy) = (x.at(finite(sc.propulsion.speed_rpm)), y.at(finite(sc.propulsion.torque_nm.abs())));
                points.push_str(&format!(
                    "<line x1=\"{px:.2}\" y1=\"{py:.2}\" x2=\"{qx:.2}\" y2=\"{qy:.2}\" stroke=\"{BLUE}\" stroke-width=\"0.8\"/>"
                ));
                points.push_str(&format!(
                    "<rect class=\"point coupled\" x=\"{:.2}\" y=\"{:.2}\" width=\"6\" height=\"6\" fill=\"{BLUE}\"><title>{}</title></rect>",
                    qx - 3.0,
                    qy - 3.0,
                    escape(&format!(
                        "{} {side}, with the device: {:.1} N·m at {:.0} 1/min",
                        c.name, sc.propulsion.torque_nm, sc.propulsion.speed_rpm
                    ))
                ));
                // The line ties it to its demand point: a label of its own would only crowd.
                labels.block(plot::Rect { x: qx - 4.0, y: qy - 4.0, w: 8.0, h: 8.0 });
            }
            points.push_str(&format!(
                "<circle class=\"point demand\" cx=\"{px:.2}\" cy=\"{py:.2}\" r=\"3.5\" fill=\"{}\"><title>{}</title></circle>",
                if beyond { RED } else { GREEN },
                escape(&format!(
                    "{} {side}: {:.1} N·m at {:.0} 1/min",
                    c.name, t.motor_torque_nm, t.motor_speed_rpm
                ))
            ));
            markers.push((k, px, py));
        }
    }
    for &(_, mx, my) in &markers {
        labels.block(plot::Rect { x: mx - 4.0, y: my - 4.0, w: 8.0, h: 8.0 });
    }
    // One label per load case and spot: the two sides of a straight-line case coincide.
    for &(k, mx, my) in &markers {
        if placed.iter().any(|&(j, px, py)| j == k && (px - mx).abs() < 3.0 && (py - my).abs() < 3.0) {
            continue;
        }
        placed.push((k, mx, my));
        points.push_str(&labels.place(mx, my, 3.5, 10.0, &(k + 1).to_string()));
    }
    points
}

/// The legend and the key of the load cases' numbers, from (lx, top) down to the figure's
/// height `h`.
fn envelope_key(a: &Analysis, lx: f64, top: f64, h: f64) -> String {
    let mut out = String::new();
    let (legend, b) = plot::legend(
        lx,
        top,
        &[
            (plot::Swatch::Line(ENVELOPE, false, 2.0), "peak envelope"),
            (plot::Swatch::Line(ENVELOPE, true, 1.2), "rated envelope"),
            (plot::Swatch::Dot(GREEN), "demand within the peak"),
            (plot::Swatch::Dot(RED), "demand beyond the peak"),
            (plot::Swatch::Square(BLUE), "motor with the device"),
        ],
    );
    out.push_str(&legend);
    let mut ky = b.y + b.h + 18.0;
    out.push_str(&plot::text(lx, ky, 11.0, "start", "load cases (both tracks):"));
    for (k, c) in a.load_cases.iter().enumerate() {
        ky += 14.0;
        if ky > h - 6.0 {
            break;
        }
        let name: String = c.name.chars().take(30).collect();
        out.push_str(&plot::text(lx + 8.0, ky, 10.0, "start", &format!("{}  {name}", k + 1)));
    }
    out
}

/// A value to plot: a non-finite one at 0.
fn finite(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

/// One bar of a margin chart: a label, the margin (≥ 1 passes) and what it is made of.
pub struct Margin {
    /// The row's label (what is checked, where).
    pub label: String,
    /// value / allowed (or allowed / value): 1 is the limit, below 1 fails.
    pub ratio: f64,
    /// The numbers behind the ratio, shown beside the bar.
    pub detail: String,
    /// The bar's colour when it passes.
    pub colour: &'static str,
}

/// Horizontal bars of margins on one linear scale with the limit 1.0 drawn across; bars beyond
/// the scale end are cut with a break mark and keep their value. Failing bars are red.
fn margins(title: &str, rows: &[Margin], legend: &[(plot::Swatch, &str)]) -> String {
    let label_w = rows.iter().map(|r| plot::text_width(&r.label, 10.0)).fold(60.0, f64::max) + 16.0;
    let (w, row_h) = (780.0, 18.0);
    let (left, right, top) = (label_w.min(300.0), 560.0, 28.0);
    let bottom = top + row_h * rows.len().max(1) as f64;
    // The legend goes under the axis title.
    let h = bottom + 52.0 + 16.0 * legend.len() as f64 + 8.0;
    let largest = rows.iter().map(|r| r.ratio).filter(|r| r.is_finite()).fold(1.0, f64::max);
    // The scale ends near 3 so that a critical 1.2 is not dwarfed by a 7.6 elsewhere.
    let xt = plot::nice_ticks(0.0, largest.clamp(1.5, 3.0), 6);
    let x = plot::Scale { d0: xt.lo, d1: xt.hi, p0: left, p1: right };
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w:.0} {h:.0}\" width=\"{w:.0}\" height=\"{h:.0}\" role=\"img\" aria-label=\"{t}\"><title>{t}</title>",
        t = escape(title)
    );
    out.push_str(&plot::x_axis(&x, &xt, bottom, Some(top), "margin S / S_min, capacity / demand (1 = the limit)"));
    // Values go on top of the limit line, so they are written after it.
    let mut values = String::new();
    for (k, r) in rows.iter().enumerate() {
        let y0 = top + row_h * k as f64 + 3.0;
        let bh = row_h - 6.0;
        // +inf (nothing limits) runs off the scale; NaN or -inf (not computed) is an empty red bar.
        let ratio = if r.ratio.is_finite() {
            r.ratio.max(0.0)
        } else if r.ratio == f64::INFINITY {
            xt.hi * 10.0
        } else {
            0.0
        };
        let cut = ratio > xt.hi;
        let end = x.at(ratio.min(xt.hi));
        // The checks allow 1e-6 of rounding (a pack sized to its demand sits at 1.0).
        let fail = ratio < 1.0 - 1e-6;
        out.push_str(&plot::text(left - 8.0, y0 + bh - 2.0, 10.0, "end", &r.label));
        out.push_str(&format!(
            "<rect class=\"bar{}\" x=\"{left:.1}\" y=\"{y0:.1}\" width=\"{:.1}\" height=\"{bh:.1}\" fill=\"{}\" stroke=\"#333\" stroke-width=\"0.5\"><title>{}</title></rect>",
            if fail { " fail" } else { "" },
            end - left,
            if fail { RED } else { r.colour },
            escape(&format!("{}: {}", r.label, r.detail))
        ));
        if cut {
            // Break mark: two slanted white strokes across the bar's end.
            for dx in [-9.0, -5.0] {
                out.push_str(&format!(
                    "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#fff\" stroke-width=\"2\"/>",
                    end + dx - 2.0,
                    y0 + bh,
                    end + dx + 2.0,
                    y0
                ));
            }
        }
        let value = if r.ratio.is_finite() {
            format!("{:.2}", r.ratio)
        } else if r.ratio == f64::INFINITY {
            "no limit reached".into()
        } else {
            "not computed".into()
        };
        let note = format!("{value}{}  ({})", if cut { " →" } else { "" }, r.detail);
        let max_chars = ((w - end - 8.0) / (0.6 * 9.0)).floor().max(0.0) as usize;
        let note: String = note.chars().take(max_chars).collect();
        values.push_str(&halo(end + 5.0, y0 + bh - 2.0, 9.0, "start", &note));
    }
    // The limit.
    out.push_str(&format!(
        "<line class=\"limit\" x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{bottom:.1}\" stroke=\"{RED}\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>",
        x.at(1.0),
        top - 6.0
    ));
    out.push_str(&plot::text(x.at(1.0), top - 9.0, 10.0, "middle", "limit 1.0"));
    out.push_str(&values);
    if !legend.is_empty() {
        out.push_str(&plot::legend(left, bottom + 46.0, legend).0);
    }
    out.push_str("</svg>");
    out
}

/// (c) Safety per gear and mesh as S/S_min on one scale: contact S_H/S_Hmin and bending
/// S_F/S_Fmin at their governing load cases, with the limit 1.0.
pub fn safety(a: &Analysis) -> String {
    let Some(r) = &a.rating else { return String::new() };
    let (sh_min, sf_min) = r.min_safety;
    let mut rows = Vec::new();
    for g in &r.governing {
        let at = format!("{} / {}", g.mesh.label(), g.gear);
        rows.push(Margin {
            label: format!("{at}, contact"),
            ratio: g.s_h / sh_min,
            detail: format!("S_H {}, S_Hmin {}", num(g.s_h, 2), num(sh_min, 2)),
            colour: "#7aa6d8",
        });
        rows.push(Margin {
            label: format!("{at}, bending"),
            ratio: g.s_f / sf_min,
            detail: format!("S_F {}, S_Fmin {}", num(g.s_f, 2), num(sf_min, 2)),
            colour: "#e8b04a",
        });
    }
    margins(
        "Safety as S/S_min per gear and mesh",
        &rows,
        &[
            (plot::Swatch::Bar("#7aa6d8"), "contact S_H/S_Hmin"),
            (plot::Swatch::Bar("#e8b04a"), "bending S_F/S_Fmin"),
            (plot::Swatch::Bar(RED), "below the limit"),
        ],
    )
}

/// (g) The clutches and brake: each check's margin as capacity (or limit) over demand on the
/// safety figure's scale, failing ones red, with the numbers beside each bar.
pub fn devices(a: &Analysis) -> String {
    let d = &a.device_results;
    let mut rows = Vec::new();
    for (name, r, spec) in [
        ("clutch 1", &d.clutch_1, &a.design.clutch_1),
        ("clutch 2", &d.clutch_2, &a.design.clutch_2),
        ("brake 1", &d.brake_1, &a.design.brake_1),
    ] {
        rows.extend(device_margins(name, r, spec));
    }
    if rows.is_empty() {
        return String::new();
    }
    margins(
        "Clutches and brake: capacity or limit over demand",
        &rows,
        &[(plot::Swatch::Bar("#9ccc65"), "within its limit"), (plot::Swatch::Bar(RED), "beyond its limit")],
    )
}

/// The margins of one device's checks that have a number on each side.
pub(crate) fn device_margins(
    name: &str,
    r: &crate::clutch::DeviceResult,
    spec: &crate::design::DeviceSpec,
) -> Vec<Margin> {
    let mut rows = Vec::new();
    let mut add = |what: &str, limit: f64, value: f64, detail: String| {
        if value > 0.0 && limit.is_finite() && value.is_finite() {
            rows.push(Margin { label: format!("{name}: {what}"), ratio: limit / value, detail, colour: "#9ccc65" });
        }
    };
    let Some(p) = &r.design else { return rows };
    let m = &spec.friction_material;
    if let Some(max) = spec.max_friction_diameter_mm {
        add("friction diameter", max, p.outer_diameter_mm, format!("d_o {:.1} mm, max {max} mm", p.outer_diameter_mm));
    }
    add(
        "pressure",
        m.max_pressure_mpa,
        p.max_pressure_mpa,
        format!("p {:.3}, max {} N/mm²", p.max_pressure_mpa, m.max_pressure_mpa),
    );
    add("p·v", m.pv_limit_mpa_m_s, p.pv_mpa_m_s, format!("{:.3}, max {} N/mm²·m/s", p.pv_mpa_m_s, m.pv_limit_mpa_m_s));
    add(
        "sliding speed",
        m.max_sliding_speed_m_s,
        p.sliding_speed_m_s,
        format!("{:.2}, max {} m/s", p.sliding_speed_m_s, m.max_sliding_speed_m_s),
    );
    add(
        "static capacity",
        p.static_capacity_nm,
        r.required_static_nm,
        format!("{:.0} N·m for {:.0} N·m", p.static_capacity_nm, r.required_static_nm),
    );
    add(
        "dynamic capacity",
        p.dynamic_capacity_nm,
        r.required_dynamic_nm,
        format!("{:.0} N·m for {:.0} N·m", p.dynamic_capacity_nm, r.required_dynamic_nm),
    );
    if let Some(max) = spec.pack.max_envelope_diameter_mm {
        add("envelope Φ", max, p.envelope_diameter_mm, format!("{:.1} mm, max {max} mm", p.envelope_diameter_mm));
    }
    if let Some(max) = spec.pack.max_envelope_length_mm {
        add("envelope length", max, p.envelope_length_mm, format!("{:.1} mm, max {max} mm", p.envelope_length_mm));
    }
    if let Some(e) = &r.engagement {
        // The rise allowed above the start temperature over the rise of one engagement.
        let start = e.peak_temperature_c - e.temperature_rise_k;
        add(
            "temperature rise",
            m.max_temperature_c - start,
            e.temperature_rise_k,
            format!("+{:.1} K, max {} °C", e.temperature_rise_k, m.max_temperature_c),
        );
        add(
            "energy per area",
            m.energy_per_area_j_mm2,
            e.energy_per_area_j_mm2,
            format!("{:.4}, max {} J/mm²", e.energy_per_area_j_mm2, m.energy_per_area_j_mm2),
        );
        add(
            "slip power",
            e.permissible_slip_power_w,
            e.slip_power_w,
            format!("{:.0} W, max {:.0} W", e.slip_power_w, e.permissible_slip_power_w),
        );
        add(
            "mean friction power",
            e.permissible_power_w,
            e.mean_power_w,
            format!("{:.1} W, max {:.1} W", e.mean_power_w, e.permissible_power_w),
        );
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::plot::check::{assert_inside, count, element_box, texts};
    use super::*;

    fn ngw() -> Analysis {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        crate::analyse(crate::design::load(std::path::Path::new(path)).unwrap())
    }

    #[test]
    fn a_margin_not_computed_is_a_red_empty_bar_and_never_prints_nan() {
        let row = |ratio: f64| Margin {
            label: "sun, contact".into(),
            ratio,
            detail: format!("S_H {}, S_Hmin {}", num(ratio, 2), num(1.0, 2)),
            colour: "#7aa6d8",
        };
        let svg = margins("t", &[row(f64::NAN), row(f64::INFINITY), row(1.5)], &[]);
        for bad in ["NaN", "inf"] {
            assert!(!svg.contains(bad), "{bad} in {svg}");
        }
        assert!(svg.contains("not computed  (S_H n/a, S_Hmin 1.00)"), "{svg}");
        assert!(svg.contains("no limit reached"), "{svg}");
        // Only the NaN row fails (the red bar), and it has no width.
        assert_eq!(svg.matches("class=\"bar fail\"").count(), 1, "{svg}");
        assert!(svg.contains("width=\"0.0\" height=\"12.0\" fill=\"#c62828\""), "{svg}");
    }

    /// The tick labels of the axis group `class`, as numbers.
    fn tick_values(doc: &roxmltree::Document, class: &str) -> Vec<f64> {
        let g = doc.descendants().find(|n| n.attribute("class") == Some(class)).expect(class);
        let mut v: Vec<f64> = g
            .children()
            .filter(|n| n.tag_name().name() == "text")
            .filter_map(|n| n.text().and_then(|t| t.parse().ok()))
            .collect();
        v.sort_by(f64::total_cmp);
        v
    }

    /// Whether the values step evenly by 1, 2 or 5 × 10^k from a multiple of that step.
    fn round_ticks(v: &[f64]) -> bool {
        let step = v[1] - v[0];
        let mag = 10f64.powf(step.log10().floor());
        [1.0, 2.0, 5.0, 10.0].iter().any(|m| (step / mag - m).abs() < 1e-9)
            && v.windows(2).all(|w| ((w[1] - w[0]) - step).abs() < 1e-9 * step)
            && v.iter().all(|x| ((x / step) - (x / step).round()).abs() < 1e-9)
    }

    #[test]
    fn envelope_has_round_ticks_units_a_legend_and_labelled_points() {
        let a = ngw();
        let svg = envelope(&a);
        let doc = assert_inside(&svg);
        let xs = tick_values(&doc, "axis x-axis");
        let ys = tick_values(&doc, "axis y-axis");
        assert!(round_ticks(&xs) && round_ticks(&ys), "{xs:?} {ys:?}");
        // Table 2's 9000 1/min maximum speed lies on the axis, not past its end.
        assert!(*xs.last().unwrap() >= a.design.propulsion_motor.max_speed_rpm, "{xs:?}");
        let all = texts(&doc);
        assert!(all.iter().any(|t| t == "motor speed n [1/min]") && all.iter().any(|t| t == "motor torque |T| [N·m]"));
        assert_eq!(count(&doc, "g", "legend"), 1);
        for entry in ["peak envelope", "rated envelope", "demand within the peak", "demand beyond the peak"] {
            assert!(all.iter().any(|t| t == entry), "legend lacks {entry}");
        }
        assert_eq!(count(&doc, "circle", "demand"), 2 * a.load_cases.len());
        // Every case's number is written in the plot (not only in a hover title), and the key
        // names every case.
        for (k, c) in a.load_cases.iter().enumerate() {
            assert!(all.iter().any(|t| *t == (k + 1).to_string()), "no label {}", k + 1);
            assert!(all.iter().any(|t| t.ends_with(&c.name)), "key lacks {}", c.name);
        }
    }

    #[test]
    fn safety_is_one_scale_of_s_over_s_min_with_the_limit() {
        let a = ngw();
        let r = a.rating.as_ref().unwrap();
        let svg = safety(&a);
        let doc = assert_inside(&svg);
        assert_eq!(count(&doc, "rect", "bar"), 2 * r.governing.len());
        assert_eq!(count(&doc, "line", "limit"), 1);
        let xs = tick_values(&doc, "axis x-axis");
        assert!(round_ticks(&xs) && xs.contains(&1.0), "{xs:?}");
        // The scale ends at 3 at most: the critical contact margin keeps at least a third of
        // the longest bar's length whatever S_F is (issue 15: S_F = 7.6 dwarfed S_H = 1.63).
        assert!(*xs.last().unwrap() <= 3.0);
        let widths: Vec<f64> = doc
            .descendants()
            .filter(|n| n.attribute("class").is_some_and(|c| c.starts_with("bar")))
            .map(|n| element_box(&n).unwrap().w)
            .collect();
        let longest = widths.iter().copied().fold(0.0, f64::max);
        let ratios: Vec<f64> =
            r.governing.iter().flat_map(|g| [g.s_h / r.min_safety.0, g.s_f / r.min_safety.1]).collect();
        let smallest = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let k = ratios.iter().position(|&x| x == smallest).unwrap();
        // (widths are written to 0.1 px)
        assert!(widths[k] / longest >= smallest / 3.0 - 1e-3, "{widths:?}");
    }

    #[test]
    fn every_failing_clutch_and_brake_check_is_a_red_bar() {
        let a = ngw();
        let svg = devices(&a);
        let doc = assert_inside(&svg);
        let d = &a.device_results;
        let mut failing = 0;
        for (name, r) in [("clutch 1", &d.clutch_1), ("clutch 2", &d.clutch_2), ("brake 1", &d.brake_1)] {
            for c in r.checks.iter().filter(|c| !c.pass && c.name == "friction diameter") {
                failing += 1;
                let label = format!("{name}: {}", c.name);
                let bar = doc
                    .descendants()
                    .find(|n| {
                        n.tag_name().name() == "rect"
                            && n.children().any(|t| t.text().is_some_and(|t| t.starts_with(&format!("{label}:"))))
                    })
                    .unwrap_or_else(|| panic!("no bar for {label}"));
                assert_eq!(bar.attribute("class"), Some("bar fail"), "{label}");
            }
        }
        // designs/ngw.toml: every device's pack is wider than its max_friction_diameter_mm.
        assert_eq!(failing, 3);
        assert_eq!(count(&doc, "rect", "fail"), 3, "only the failing checks are red");
    }

    #[test]
    fn stage_drawing_has_pitch_circles_dimension_labels_and_a_clear_caption() {
        let a = ngw();
        let g = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()).unwrap();
        let svg = stage(g);
        let doc = assert_inside(&svg);
        let n = g.planets as usize;
        assert_eq!(count(&doc, "path", "gear"), 2 + n);
        assert_eq!(count(&doc, "circle", "pitch"), 2 + n);
        assert_eq!(count(&doc, "circle", "carrier"), 1);
        assert_eq!(count(&doc, "g", "dimension"), 1);
        assert_eq!(count(&doc, "path", "collides"), 0);
        let all = texts(&doc);
        assert!(all.contains(&format!("a_w = {:.3} mm", g.center_distance_mm)));
        for member in ["ring, z = 91", "sun, z = 17"] {
            assert!(all.iter().any(|t| t == member), "{member}");
        }
        // The caption lies below the ring's outer circle.
        let ring = doc.descendants().find(|n| n.attribute("class") == Some("gear ring")).unwrap();
        let ring_bottom = element_box(&ring).unwrap().y + element_box(&ring).unwrap().h;
        let caption = doc.descendants().find(|n| n.text().is_some_and(|t| t.starts_with("z = 17/37/91"))).unwrap();
        assert!(element_box(&caption).unwrap().y > ring_bottom, "caption overlaps the ring");
        // Smooth: no straight segment of the sun's outline longer than 2 px.
        let sun = doc.descendants().find(|n| n.attribute("class") == Some("gear sun")).unwrap();
        let pts: Vec<(f64, f64)> = sun
            .attribute("d")
            .unwrap()
            .trim_end_matches('Z')
            .split(['M', 'L'])
            .filter(|s| !s.is_empty())
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        let longest = pts.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).fold(0.0, f64::max);
        assert!(longest < 2.0, "a {longest:.2} px segment");
    }

    #[test]
    fn planets_whose_tips_overlap_are_drawn_red() {
        // Six planets on ngw's 17/37/91 stage: 17 + 91 = 108 assembles with 6, but the centres
        // are 2 a_w sin(30°) = 70 mm apart, less than the planet tip diameter (about 101 mm).
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml")).unwrap();
        let text = text.replacen("planets = 3 ", "planets = 6 ", 1);
        let d = crate::design::parse_in("six.toml", &text, std::path::Path::new(env!("CARGO_MANIFEST_DIR")));
        let Ok(d) = d else { panic!("six planets should parse: {:?}", d.err()) };
        let a = crate::analyse(d);
        let g = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()).expect("the set is built, and fails");
        assert!(!g.pass(), "the adjacency condition fails");
        assert_eq!(g.planets, 6);
        let svg = stage(g);
        let doc = assert_inside(&svg);
        assert_eq!(count(&doc, "path", "collides"), 6);
        assert!(texts(&doc).iter().any(|t| t.contains("overlap")));
    }
}
