//! The friction-pack designer: for a required dynamic and static torque it searches every
//! allowed number of friction surfaces (odd and even), and for each one sizes the face:
//!
//! - both diameters given: checks the face; the fewest surfaces that carry the torque win;
//! - the outer diameter given (a round catalogue size): solves the inner one, the largest that
//!   carries the torque (the narrowest face, so the least axial force), rounded down to the
//!   diameter series when one is given;
//! - the inner diameter given (a shaft or hub): solves the outer one, the smallest, rounded up;
//! - neither given: the outer diameter at the design's d_i/d_o ratio (the drivetrain's original
//!   sizing), or, with a series, the outer diameter rounded up and the inner one solved.
//!
//! Every count is kept as an alternative with the reason it was rejected or not chosen.
//!
//! Relations (Budynas & Nisbett, Shigley's Mechanical Engineering Design, 10th ed., 16-5;
//! Bhandari, Design of Machine Elements, chapter "Friction clutches"), lengths in mm, forces in
//! N, pressure in N/mm²:
//! - uniform wear: F = 2π p_a r_i (r_o − r_i), T = z μ F (r_o + r_i)/2, mean pressure
//!   F/A = p_a · 2 r_i/(r_o + r_i);
//! - uniform pressure: F = π p (r_o² − r_i²), T = z μ F · (2/3)(r_o³ − r_i³)/(r_o² − r_i²);
//! - a groove allowance a adds area for the grooves: gross = net (1 + a), so F and T at a given
//!   pressure scale by 1/(1 + a) (the pressure acts on the lands only);
//! - limits: the peak pressure p ≤ p_max; the mean pressure times the sliding speed at r_m,
//!   p_m v ≤ (p v)_max at engagement; the friction power at the start of slip over the net area
//!   of every face, T ω / A ≤ q_max.

use serde::Serialize;

use super::friction;
use crate::design::device::{PackOptions, PressureModel, SurfaceParity};
use crate::units::MM_PER_M;

use std::f64::consts::PI;

/// What the designer must meet and the limits it works within.
#[derive(Debug, Clone)]
pub struct PackRequest<'a> {
    /// Required dynamic torque (with the service factor), N·m.
    pub dynamic_torque_nm: f64,
    /// Required static torque (with the service factor), N·m.
    pub static_torque_nm: f64,
    /// μ slipping.
    pub mu_dynamic: f64,
    /// μ holding.
    pub mu_static: f64,
    /// p_max, N/mm².
    pub max_pressure_mpa: f64,
    /// (p v)_max at engagement, N/mm² · m/s.
    pub pv_limit_mpa_m_s: f64,
    /// q_max, friction power at the start of slip per mm² of net face, W/mm².
    pub slip_power_limit_w_mm2: f64,
    /// Slip speed at engagement, rad/s.
    pub slip_rad_s: f64,
    /// d_i/d_o of the free sizing.
    pub inner_outer_ratio: f64,
    /// Largest friction outer diameter, mm.
    pub max_outer_diameter_mm: Option<f64>,
    /// Largest number of surfaces.
    pub max_surfaces: u32,
    /// A dry single disc: one or two faces only.
    pub single_disc: bool,
    /// The design's options.
    pub options: &'a PackOptions,
}

/// One face geometry with its force and pressure.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Face {
    /// d_o, mm.
    pub outer_diameter_mm: f64,
    /// d_i, mm.
    pub inner_diameter_mm: f64,
    /// z.
    pub surfaces: u32,
    /// Peak pressure at the design force (at r_i for uniform wear), N/mm².
    pub pressure_mpa: f64,
}

/// One surface count the designer looked at.
#[derive(Debug, Clone, Serialize)]
pub struct Alternative {
    /// z.
    pub surfaces: u32,
    /// d_o, mm (0 when no face could be sized).
    pub outer_diameter_mm: f64,
    /// d_i, mm (0 when no face could be sized).
    pub inner_diameter_mm: f64,
    /// Whether the face meets every limit.
    pub feasible: bool,
    /// Whether it was chosen.
    pub chosen: bool,
    /// Why it was rejected or not chosen (empty in a quiet run).
    pub reason: String,
}

/// Why no surface count works, with every count looked at. The text is formatted in `Display`
/// from the typed failure, so it is the same in a quiet run.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{failure}")]
pub struct PackError {
    /// Why no count works.
    pub failure: PackFailure,
    /// Every count looked at.
    pub alternatives: Vec<Alternative>,
}

/// Why the search found no surface count.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PackFailure {
    /// The design's options allow no surface count.
    #[error(
        "no surface count allowed (min_surfaces = {min_surfaces}, max_surfaces = {max_surfaces}, surface_parity = {parity:?})"
    )]
    NoCount {
        /// `min_surfaces`.
        min_surfaces: u32,
        /// The largest count allowed.
        max_surfaces: u32,
        /// `surface_parity`.
        parity: SurfaceParity,
    },
    /// Every count looked at fails: (z, why) for each.
    #[error("no surface count meets the duty: {}", show_counts(.0))]
    NoneMeets(Vec<(u32, CountFailure)>),
}

/// "z = 2: …; z = 4: …".
fn show_counts(counts: &[(u32, CountFailure)]) -> String {
    counts.iter().map(|(z, why)| format!("z = {z}: {why}")).collect::<Vec<_>>().join("; ")
}

/// Why one surface count is not feasible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CountFailure {
    /// Its face cannot be sized.
    #[error("{0}")]
    Face(FaceError),
    /// Its face is sized but wider than the envelope allows.
    #[error("d_o = {outer_diameter_mm:.1} mm > max_friction_diameter_mm = {max_mm}")]
    TooLarge {
        /// d_o, mm.
        outer_diameter_mm: f64,
        /// `max_friction_diameter_mm` (0 when not given).
        max_mm: f64,
    },
}

/// The figures of a face against its limits, for an error's text: formatted in `Display` ("d_o
/// = … mm, d_i = … mm" and each limit missed; empty when none is), never through the quiet
/// switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceMiss {
    /// d_o, mm.
    pub outer_diameter_mm: f64,
    /// d_i, mm.
    pub inner_diameter_mm: f64,
    /// The peak pressure the torques need, N/mm².
    pub p_need_mpa: f64,
    /// The peak pressure allowed (p_max, or lower where p·v binds), N/mm².
    pub p_allow_mpa: f64,
    /// `max_pressure_mpa`.
    pub max_pressure_mpa: f64,
    /// `pv_limit_mpa_m_s`.
    pub pv_limit_mpa_m_s: f64,
    /// The friction power at the start of slip, W/mm².
    pub slip_power_w_mm2: f64,
    /// `slip_power_limit_w_mm2`.
    pub slip_power_limit_w_mm2: f64,
}

impl std::fmt::Display for FaceMiss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut r = Vec::new();
        if self.p_need_mpa > self.p_allow_mpa * (1.0 + 1e-9) {
            if self.p_allow_mpa < self.max_pressure_mpa {
                r.push(format!(
                    "needs p = {:.3} N/mm², above {:.3} N/mm² that p·v ≤ {} allows at engagement",
                    self.p_need_mpa, self.p_allow_mpa, self.pv_limit_mpa_m_s
                ));
            } else {
                r.push(format!("needs p = {:.3} N/mm² > p_max = {}", self.p_need_mpa, self.max_pressure_mpa));
            }
        }
        if self.slip_power_w_mm2 > self.slip_power_limit_w_mm2 * (1.0 + 1e-9) {
            r.push(format!(
                "slip power {:.3} W/mm² > {} W/mm² at engagement",
                self.slip_power_w_mm2, self.slip_power_limit_w_mm2
            ));
        }
        if r.is_empty() {
            Ok(())
        } else {
            write!(f, "d_o = {:.1} mm, d_i = {:.1} mm {}", self.outer_diameter_mm, self.inner_diameter_mm, r.join("; "))
        }
    }
}

/// Why one surface count cannot be sized. Formatted in `Display` from its numbers; an
/// alternative's `reason` shows it through the quiet switch, like every reason of a sweep's
/// candidates.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FaceError {
    /// No inner diameter in the ratio range carries the torque at the given outer diameter.
    #[error(
        "no inner diameter from {lo_mm:.1} to {hi_mm:.1} mm (d_i/d_o {min_ratio} to {max_ratio}) carries the torque; best {best}"
    )]
    NoInnerDiameter {
        /// The smallest inner diameter tried, mm.
        lo_mm: f64,
        /// The largest, mm.
        hi_mm: f64,
        /// `min_inner_outer_ratio`.
        min_ratio: f64,
        /// `max_inner_outer_ratio`.
        max_ratio: f64,
        /// The limits the best point misses.
        best: FaceMiss,
    },
    /// Even the widest face fails at the given inner diameter.
    #[error("even the widest face (d_i/d_o = {min_ratio}) fails: {why}")]
    WidestFaceFails {
        /// `min_inner_outer_ratio`.
        min_ratio: f64,
        /// The limits it misses.
        why: FaceMiss,
    },
    /// The diameter series has no value in the range.
    #[error("no {series} value between {from_mm:.1} and {to_mm:.1} mm")]
    NoSeriesValue {
        /// The series, as shown.
        series: String,
        /// From, mm.
        from_mm: f64,
        /// To, mm.
        to_mm: f64,
    },
    /// The face misses a limit.
    #[error("{why}")]
    Fails {
        /// The limits it misses.
        why: FaceMiss,
    },
}

/// The designer's answer.
#[derive(Debug, Clone)]
pub struct PackSearch {
    /// The chosen face.
    pub face: Face,
    /// Every count looked at, the chosen one included.
    pub alternatives: Vec<Alternative>,
    /// How the face was sized.
    pub method: String,
}

/// Net area over gross: the grooves take a/(1 + a) of the gross face.
pub(crate) fn net_share(o: &PackOptions) -> f64 {
    1.0 / (1.0 + o.groove_allowance_pct / 100.0)
}

/// Axial force per unit peak pressure of one face, N per N/mm² (radii in mm).
pub(crate) fn force_per_pressure(model: PressureModel, net: f64, r_o: f64, r_i: f64) -> f64 {
    match model {
        PressureModel::UniformWear => net * friction::uniform_wear_force_n(1.0, r_i, r_o),
        PressureModel::UniformPressure => net * friction::uniform_pressure_force_n(1.0, r_i, r_o),
    }
}

/// Friction radius: T = z μ F r_f. Uniform wear (r_o + r_i)/2; uniform pressure
/// (2/3)(r_o³ − r_i³)/(r_o² − r_i²).
pub(crate) fn friction_radius_mm(model: PressureModel, r_o: f64, r_i: f64) -> f64 {
    match model {
        PressureModel::UniformWear => 0.5 * (r_o + r_i),
        PressureModel::UniformPressure => 2.0 / 3.0 * (r_o.powi(3) - r_i.powi(3)) / (r_o * r_o - r_i * r_i),
    }
}

/// Mean over peak pressure: uniform wear 2 r_i/(r_o + r_i), uniform pressure 1.
pub(crate) fn mean_over_peak(model: PressureModel, r_o: f64, r_i: f64) -> f64 {
    match model {
        PressureModel::UniformWear => 2.0 * r_i / (r_o + r_i),
        PressureModel::UniformPressure => 1.0,
    }
}

/// The figures of a face geometry against the limits.
#[derive(Debug, Clone, Copy)]
struct Eval {
    /// Peak pressure the torques need.
    p_need: f64,
    /// Peak pressure allowed: p_max, or lower where p·v binds.
    p_allow: f64,
    /// Friction power at the start of slip per mm² of net face.
    q: f64,
}

fn eval(req: &PackRequest, d_o: f64, d_i: f64, z: u32) -> Eval {
    let o = req.options;
    let (r_o, r_i) = (0.5 * d_o, 0.5 * d_i);
    let net = net_share(o);
    let lever = friction_radius_mm(o.pressure_model, r_o, r_i);
    let zf = f64::from(z);
    // The force both torques need: T_dyn = z μ_d F r_f and T_st = z μ_s F r_f.
    let f_need =
        (req.dynamic_torque_nm / req.mu_dynamic).max(req.static_torque_nm / req.mu_static) * MM_PER_M / (zf * lever);
    let p_need = f_need / force_per_pressure(o.pressure_model, net, r_o, r_i);
    let v = req.slip_rad_s * 0.5 * (r_o + r_i) / MM_PER_M;
    let c = mean_over_peak(o.pressure_model, r_o, r_i);
    let p_pv = if v > 0.0 { req.pv_limit_mpa_m_s / (c * v) } else { f64::INFINITY };
    let area = zf * net * PI * (r_o * r_o - r_i * r_i);
    Eval { p_need, p_allow: req.max_pressure_mpa.min(p_pv), q: req.dynamic_torque_nm * req.slip_rad_s / area }
}

/// Within the limits; the 1e-12 absorbs rounding only, so a solved boundary stays inside the
/// checks' 1e-9.
fn feasible(req: &PackRequest, e: &Eval) -> bool {
    e.p_need <= e.p_allow * (1.0 + 1e-12) && e.q <= req.slip_power_limit_w_mm2 * (1.0 + 1e-12)
}

/// The figures of a face against its limits (its `Display` is empty when it meets them).
fn why(req: &PackRequest, d_o: f64, d_i: f64, e: &Eval) -> FaceMiss {
    FaceMiss {
        outer_diameter_mm: d_o,
        inner_diameter_mm: d_i,
        p_need_mpa: e.p_need,
        p_allow_mpa: e.p_allow,
        max_pressure_mpa: req.max_pressure_mpa,
        pv_limit_mpa_m_s: req.pv_limit_mpa_m_s,
        slip_power_w_mm2: e.q,
        slip_power_limit_w_mm2: req.slip_power_limit_w_mm2,
    }
}

fn counts(req: &PackRequest) -> Vec<u32> {
    let o = req.options;
    if let Some(z) = o.surfaces {
        return vec![z];
    }
    let hi = if req.single_disc { req.max_surfaces.min(2) } else { req.max_surfaces };
    (o.min_surfaces..=hi).filter(|z| o.parity.allows(*z)).collect()
}

/// The largest inner diameter in the ratio range for which the face of outer diameter `d_o`
/// meets every limit; Err with the reason at the best point when none does.
fn solve_inner(req: &PackRequest, d_o: f64, z: u32) -> Result<f64, FaceError> {
    let o = req.options;
    let (lo, hi) = (o.min_inner_outer_ratio * d_o, o.max_inner_outer_ratio * d_o);
    let ok = |d: f64| feasible(req, &eval(req, d_o, d, z));
    if ok(hi) {
        return Ok(hi);
    }
    // Scan down from the narrowest face; the capacity rises towards d_o/√3 (uniform wear).
    const STEPS: usize = 64;
    let mut prev = hi;
    let mut best = (f64::INFINITY, hi);
    for k in 1..=STEPS {
        let d = hi - (hi - lo) * k as f64 / STEPS as f64;
        let e = eval(req, d_o, d, z);
        if feasible(req, &e) {
            // Bisect between the infeasible `prev` and the feasible `d`.
            let (mut a, mut b) = (d, prev);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if ok(m) { a = m } else { b = m }
            }
            return Ok(a);
        }
        let worst = (e.p_need / e.p_allow).max(e.q / req.slip_power_limit_w_mm2);
        if worst < best.0 {
            best = (worst, d);
        }
        prev = d;
    }
    let d = best.1;
    Err(FaceError::NoInnerDiameter {
        lo_mm: lo,
        hi_mm: hi,
        min_ratio: o.min_inner_outer_ratio,
        max_ratio: o.max_inner_outer_ratio,
        best: why(req, d_o, d, &eval(req, d_o, d, z)),
    })
}

/// The smallest outer diameter in the ratio range for which the face of inner diameter `d_i`
/// meets every limit (the capacity rises with d_o).
fn solve_outer(req: &PackRequest, d_i: f64, z: u32) -> Result<f64, FaceError> {
    let o = req.options;
    let (lo, hi) = (d_i / o.max_inner_outer_ratio, d_i / o.min_inner_outer_ratio);
    let ok = |d: f64| feasible(req, &eval(req, d, d_i, z));
    if ok(lo) {
        return Ok(lo);
    }
    if !ok(hi) {
        return Err(FaceError::WidestFaceFails {
            min_ratio: o.min_inner_outer_ratio,
            why: why(req, hi, d_i, &eval(req, hi, d_i, z)),
        });
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if ok(m) { b = m } else { a = m }
    }
    Ok(b)
}

/// The drivetrain's original free sizing at d_i/d_o = k: the outer radius from the torque at
/// p_max, the pressure lowered to meet p·v, the radius grown to meet the slip-power limit.
/// Returns (r_o, p).
fn free_outer(req: &PackRequest, z: u32) -> (f64, f64) {
    let o = req.options;
    let k = req.inner_outer_ratio;
    let net = net_share(o);
    let omega = req.slip_rad_s;
    // The torque as the dynamic friction sees it: the static requirement governs when
    // T_st/μ_s > T_dyn/μ_d.
    let t_nmm = req.dynamic_torque_nm.max(req.static_torque_nm * req.mu_dynamic / req.mu_static) * MM_PER_M;
    let m = req.mu_dynamic;
    let radius_at = |p: f64| match o.pressure_model {
        PressureModel::UniformWear => friction::outer_radius_for_torque_mm(t_nmm, m, p * net, k, z),
        // T = z μ p net (2π/3)(1 − k³) r_o³.
        PressureModel::UniformPressure => {
            (t_nmm / (f64::from(z) * m * p * net * 2.0 * PI / 3.0 * (1.0 - k.powi(3)))).cbrt()
        }
    };
    // p_mean v at pressure p: at a fixed torque r_o ∝ p^(−1/3), so p_mean v ∝ p^(2/3) and one
    // step p = p_max (limit / pv)^(3/2) meets the limit exactly.
    let pv_at = |p: f64| {
        let r_o = radius_at(p);
        let r_i = k * r_o;
        let f = net * p * force_per_pressure(o.pressure_model, 1.0, r_o, r_i);
        let p_mean = f / (net * PI * (r_o * r_o - r_i * r_i));
        (r_o, p_mean * omega * 0.5 * (r_o + r_i) / MM_PER_M)
    };
    let mut p = req.max_pressure_mpa;
    let (mut r_o, pv) = pv_at(p);
    if pv > req.pv_limit_mpa_m_s {
        p *= (req.pv_limit_mpa_m_s / pv).powf(1.5);
        r_o = pv_at(p).0;
    }
    // Friction power at the start of slip over the net faces: q ∝ 1/r_o², so r_o grows by
    // √(q/q_max) and p falls by its cube (T ∝ p r_o³).
    let faces_mm2 = f64::from(z) * PI * r_o * r_o * (1.0 - k * k) * net;
    let q = req.dynamic_torque_nm * omega / faces_mm2;
    if q > req.slip_power_limit_w_mm2 {
        let grow = (q / req.slip_power_limit_w_mm2).sqrt();
        r_o *= grow;
        p /= grow.powi(3);
    }
    (r_o, p)
}

fn face(req: &PackRequest, d_o: f64, d_i: f64, z: u32) -> Face {
    Face { outer_diameter_mm: d_o, inner_diameter_mm: d_i, surfaces: z, pressure_mpa: eval(req, d_o, d_i, z).p_need }
}

fn fits(req: &PackRequest, d_o: f64) -> bool {
    req.max_outer_diameter_mm.is_none_or(|max| d_o <= max + 1e-9)
}

/// The face of the first of `values` (series diameters, mm) that `try_one` sizes; else the last
/// failure, or `none` when there is no value.
fn first_sized(
    values: impl IntoIterator<Item = f64>,
    mut try_one: impl FnMut(f64) -> Result<Face, FaceError>,
    none: impl FnOnce() -> FaceError,
) -> Result<Face, FaceError> {
    let mut last = None;
    for v in values {
        match try_one(v) {
            Ok(f) => return Ok(f),
            Err(e) => last = Some(e),
        }
    }
    Err(last.unwrap_or_else(none))
}

/// Sizes one surface count by the design's mode; Err with the reason it cannot be sized.
fn size_count(req: &PackRequest, z: u32) -> Result<Face, FaceError> {
    let o = req.options;
    let series = o.series.as_ref();
    let checked = |d_o: f64, d_i: f64| -> Result<Face, FaceError> {
        let e = eval(req, d_o, d_i, z);
        if feasible(req, &e) {
            Ok(face(req, d_o, d_i, z))
        } else {
            Err(FaceError::Fails { why: why(req, d_o, d_i, &e) })
        }
    };
    // The last failure of a series scan, or that the series has no value in the range.
    let none_between = |s: &crate::design::device::DiameterSeries, from_mm: f64, to_mm: f64| FaceError::NoSeriesValue {
        series: s.show(),
        from_mm,
        to_mm,
    };
    // Rounds a solved inner diameter down the series until the face carries the torque.
    let inner_down = |d_o: f64, d_i: f64| -> Result<Face, FaceError> {
        match series {
            None => checked(d_o, d_i),
            Some(s) => {
                let lo = o.min_inner_outer_ratio * d_o;
                let mut vals = s.values_between(lo, d_i);
                vals.reverse();
                first_sized(vals, |v| checked(d_o, v), || none_between(s, lo, d_i))
            }
        }
    };
    match (o.outer_diameter_mm, o.inner_diameter_mm) {
        (Some(d_o), Some(d_i)) => checked(d_o, d_i),
        (Some(d_o), None) => {
            let d_i = solve_inner(req, d_o, z)?;
            inner_down(d_o, d_i)
        }
        (None, Some(d_i)) => {
            let d_o = solve_outer(req, d_i, z)?;
            match series {
                None => checked(d_o, d_i),
                Some(s) => {
                    let hi = d_i / o.min_inner_outer_ratio;
                    first_sized(s.values_between(d_o, hi), |v| checked(v, d_i), || none_between(s, d_o, hi))
                }
            }
        }
        (None, None) => {
            let (r_o, p) = free_outer(req, z);
            match series {
                None => {
                    let d_o = 2.0 * r_o;
                    Ok(Face {
                        outer_diameter_mm: d_o,
                        inner_diameter_mm: req.inner_outer_ratio * d_o,
                        surfaces: z,
                        pressure_mpa: p,
                    })
                }
                // A round outer diameter at or above the free one, then the inner one solved.
                Some(s) => {
                    let d_free = 2.0 * r_o;
                    let cap = req.max_outer_diameter_mm.map_or(4.0 * d_free, |m| m.max(d_free));
                    first_sized(
                        s.values_between(d_free, cap).into_iter().take(40),
                        |v| solve_inner(req, v, z).and_then(|d_i| inner_down(v, d_i)),
                        || none_between(s, d_free, cap),
                    )
                }
            }
        }
    }
}

/// Surface count `z` as an alternative of the search, with its face when it could be sized and
/// why it is not feasible when it is not.
fn alternative(req: &PackRequest, z: u32) -> (Alternative, Option<Face>, Option<CountFailure>) {
    let o = req.options;
    match size_count(req, z) {
        Ok(f) => {
            let fit = fits(req, f.outer_diameter_mm);
            let failure = (!fit).then(|| CountFailure::TooLarge {
                outer_diameter_mm: f.outer_diameter_mm,
                max_mm: req.max_outer_diameter_mm.unwrap_or(0.0),
            });
            let alt = Alternative {
                surfaces: z,
                outer_diameter_mm: f.outer_diameter_mm,
                inner_diameter_mm: f.inner_diameter_mm,
                feasible: fit,
                chosen: false,
                reason: failure.as_ref().map_or_else(String::new, |e| crate::detail!("{e}")),
            };
            (alt, Some(f), failure)
        }
        // With both diameters given the face is known even when it fails.
        Err(e) => (
            Alternative {
                surfaces: z,
                outer_diameter_mm: o.outer_diameter_mm.filter(|_| o.inner_diameter_mm.is_some()).unwrap_or(0.0),
                inner_diameter_mm: o.inner_diameter_mm.filter(|_| o.outer_diameter_mm.is_some()).unwrap_or(0.0),
                feasible: false,
                chosen: false,
                reason: crate::detail!("{e}"),
            },
            None,
            Some(CountFailure::Face(e)),
        ),
    }
}

/// How the search sized the face, for the report.
fn search_method(req: &PackRequest) -> String {
    let o = req.options;
    let method = match (o.outer_diameter_mm, o.inner_diameter_mm) {
        (Some(_), Some(_)) => "both diameters given; the fewest surfaces that carry the torque".to_string(),
        (Some(_), None) => "outer diameter given; the largest inner diameter that carries the torque".to_string(),
        (None, Some(_)) => "inner diameter given; the smallest outer diameter that carries the torque".to_string(),
        (None, None) if o.series.is_some() => {
            "outer diameter rounded up to the series, the largest inner diameter that carries the torque".to_string()
        }
        (None, None) => crate::detail!("outer diameter at d_i/d_o = {}", req.inner_outer_ratio),
    };
    match &o.series {
        Some(s) if o.outer_diameter_mm.is_none() || o.inner_diameter_mm.is_none() => {
            crate::detail!("{method}; diameters rounded to {}", s.show())
        }
        _ => method,
    }
}

/// Runs the search. `volume` gives the envelope volume of a face (the free sizing without a
/// diameter limit chooses the smallest). Err names the reason no count works, with the
/// alternatives.
pub fn design(req: &PackRequest, volume: &dyn Fn(&Face) -> f64) -> Result<PackSearch, PackError> {
    let o = req.options;
    let zs = counts(req);
    if zs.is_empty() {
        return Err(PackError {
            failure: PackFailure::NoCount {
                min_surfaces: o.min_surfaces,
                max_surfaces: req.max_surfaces,
                parity: o.parity,
            },
            alternatives: Vec::new(),
        });
    }
    let free = !o.fixes_geometry();
    let mut alts = Vec::with_capacity(zs.len());
    let mut faces: Vec<(usize, Face)> = Vec::new();
    let mut failures = Vec::new();
    for z in zs {
        let (alt, face, failure) = alternative(req, z);
        alts.push(alt);
        if let Some(e) = failure {
            failures.push((z, e));
        }
        if let Some(f) = face {
            faces.push((alts.len() - 1, f));
        }
    }
    // The choice: the fewest surfaces that fit; in the free sizing without a diameter limit the
    // smallest envelope; when nothing fits the free sizing keeps the smallest diameter (its
    // diameter check then fails), a fixed geometry fails.
    let pick = if free && req.max_outer_diameter_mm.is_none() {
        faces.iter().min_by(|a, b| volume(&a.1).total_cmp(&volume(&b.1))).copied()
    } else {
        faces.iter().find(|(i, _)| alts[*i].feasible).copied().or_else(|| {
            if free {
                faces.iter().min_by(|a, b| a.1.outer_diameter_mm.total_cmp(&b.1.outer_diameter_mm)).copied()
            } else {
                None
            }
        })
    };
    let Some((ci, chosen)) = pick else {
        // Nothing was picked, so every count failed (a feasible face would have been).
        return Err(PackError { failure: PackFailure::NoneMeets(failures), alternatives: alts });
    };
    for (i, a) in alts.iter_mut().enumerate() {
        if i == ci {
            a.chosen = true;
        } else if a.feasible && a.reason.is_empty() {
            a.reason = if free && req.max_outer_diameter_mm.is_none() {
                crate::detail!("feasible; larger envelope than z = {}", chosen.surfaces)
            } else {
                crate::detail!("feasible; more surfaces than z = {}", chosen.surfaces)
            };
        }
    }
    let method = search_method(req);
    Ok(PackSearch { face: chosen, alternatives: alts, method })
}

/// The disc arrangement z surfaces imply: (discs on the outer member, discs on the inner member,
/// description). z + 1 discs alternate; an even z puts both end plates on the outer member (the
/// axial force closes within it), an odd z puts them on different members (the reaction crosses a
/// thrust bearing or the hub's retaining ring).
pub(crate) fn arrangement(z: u32, single_disc: bool) -> (u32, u32, String) {
    if single_disc {
        let faces = if z == 1 { "one lined face" } else { "two lined faces" };
        return (0, 1, crate::detail!("a single disc with {faces}"));
    }
    if z.is_multiple_of(2) {
        let n = z / 2;
        (n + 1, n, crate::detail!("{} outer + {n} inner discs; both end plates on the outer member", n + 1))
    } else {
        let n = z.div_ceil(2);
        (
            n,
            n,
            crate::detail!(
                "{n} outer + {n} inner discs; the end plates on different members, so the axial reaction crosses a thrust bearing"
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::device::SurfaceParity;

    fn options() -> PackOptions {
        PackOptions {
            outer_diameter_mm: None,
            inner_diameter_mm: None,
            surfaces: None,
            min_surfaces: 1,
            parity: SurfaceParity::Any,
            series: None,
            groove_allowance_pct: 0.0,
            min_inner_outer_ratio: 0.45,
            max_inner_outer_ratio: 0.8,
            pressure_model: PressureModel::UniformWear,
            max_envelope_diameter_mm: None,
            max_envelope_length_mm: None,
        }
    }

    fn request(o: &PackOptions, t: f64) -> PackRequest<'_> {
        PackRequest {
            dynamic_torque_nm: t,
            static_torque_nm: t,
            mu_dynamic: 0.1,
            mu_static: 0.1,
            max_pressure_mpa: 1.0,
            pv_limit_mpa_m_s: 1e9,
            slip_power_limit_w_mm2: 1e9,
            slip_rad_s: 0.0,
            inner_outer_ratio: 0.6,
            max_outer_diameter_mm: None,
            max_surfaces: 20,
            single_disc: false,
            options: o,
        }
    }

    #[test]
    fn fixed_outer_solves_the_narrowest_face() {
        // D = 200, z = 3, μ = 0.1, p_a = 1: T(d) = z μ π p d (D² − d²)/8 (uniform wear, N·mm).
        // For T = 300 N·m: d (40000 − d²) = 8 · 300000 / (3 · 0.1 · π) = 2 546 479.1; the
        // cubic's roots in (0, 200) are 73.649 mm and 152.732 mm (bisection of the cubic);
        // the designer takes the larger (the narrowest face): d_i/d_o = 0.764 ≤ 0.8. The
        // pressure limit is met to 1e-12, so d to about 1e-10 relative.
        let mut o = options();
        o.outer_diameter_mm = Some(200.0);
        o.surfaces = Some(3);
        let r = request(&o, 300.0);
        let s = design(&r, &|_| 0.0).unwrap();
        let d = s.face.inner_diameter_mm;
        let c = 8.0 * 300000.0 / (3.0 * 0.1 * PI);
        assert!((d * (40000.0 - d * d) - c).abs() / c < 1e-10);
        assert!((d - 152.732).abs() < 0.001, "{d}");
        assert!((s.face.pressure_mpa - 1.0).abs() < 1e-10);
    }

    #[test]
    fn odd_counts_are_searched_and_the_fewest_wins() {
        // Both diameters fixed, D = 150, d = 75, μ = 0.1, p_a = 0.3: one surface carries
        // μ π p d (D² − d²)/8 = 0.1 π 0.3 · 75 · 16875/8 = 14 910.3 N·mm; 70 N·m needs
        // 70000/14910.3 = 4.69, so 5 surfaces: 3 outer + 3 inner discs.
        let mut o = options();
        o.outer_diameter_mm = Some(150.0);
        o.inner_diameter_mm = Some(75.0);
        let mut r = request(&o, 70.0);
        r.max_pressure_mpa = 0.3;
        let s = design(&r, &|_| 0.0).unwrap();
        assert_eq!(s.face.surfaces, 5);
        assert_eq!(arrangement(5, false).0, 3);
        assert_eq!(arrangement(5, false).1, 3);
        assert!(s.alternatives[3].reason.contains("p_max"), "{:?}", s.alternatives[3]);
        assert!(s.alternatives[5].reason.contains("more surfaces"));
        // Even counts only: 6.
        let mut even = o.clone();
        even.parity = SurfaceParity::Even;
        let r = PackRequest { options: &even, ..r };
        assert_eq!(design(&r, &|_| 0.0).unwrap().face.surfaces, 6);
    }

    #[test]
    fn the_error_keeps_its_text_in_a_quiet_run() {
        // Both diameters fixed, D = 150, d = 75, μ = 0.1, p_max = 0.3, z = 3 only: one surface
        // carries 14 910.3 N·mm at 0.3 N/mm² (as above), so 70 N·m needs
        // p = 0.3 · 70000/(3 · 14 910.3) = 0.469 N/mm² > 0.3. The sweep's quiet switch blanks
        // the alternatives' reasons but never the error.
        let mut o = options();
        o.outer_diameter_mm = Some(150.0);
        o.inner_diameter_mm = Some(75.0);
        o.surfaces = Some(3);
        let mut r = request(&o, 70.0);
        r.max_pressure_mpa = 0.3;
        let expected =
            "no surface count meets the duty: z = 3: d_o = 150.0 mm, d_i = 75.0 mm needs p = 0.469 N/mm² > p_max = 0.3";
        let quiet = crate::with_quiet(|| design(&r, &|_| 0.0).unwrap_err());
        assert_eq!(quiet.to_string(), expected);
        assert_eq!(quiet.alternatives[0].reason, "");
        let loud = design(&r, &|_| 0.0).unwrap_err();
        assert_eq!(loud.to_string(), expected);
        assert_eq!(loud.alternatives[0].reason, "d_o = 150.0 mm, d_i = 75.0 mm needs p = 0.469 N/mm² > p_max = 0.3");
        // No count allowed: z fixed at 3 but only even counts.
        let mut even = o.clone();
        even.parity = SurfaceParity::Even;
        even.surfaces = None;
        even.min_surfaces = 3;
        let r = PackRequest { max_surfaces: 3, options: &even, ..r };
        let e = crate::with_quiet(|| design(&r, &|_| 0.0).unwrap_err());
        assert_eq!(
            e.to_string(),
            "no surface count allowed (min_surfaces = 3, max_surfaces = 3, surface_parity = Even)"
        );
    }

    #[test]
    fn groove_allowance_scales_force_and_torque() {
        // 5 % added area: the same face carries 1/1.05 of its torque at the same pressure, so
        // with both diameters fixed the pressure needed rises by 1.05.
        let mut o = options();
        o.outer_diameter_mm = Some(150.0);
        o.inner_diameter_mm = Some(75.0);
        o.surfaces = Some(8);
        let r = request(&o, 100.0);
        let p0 = design(&r, &|_| 0.0).unwrap().face.pressure_mpa;
        o.groove_allowance_pct = 5.0;
        let r = request(&o, 100.0);
        let p1 = design(&r, &|_| 0.0).unwrap().face.pressure_mpa;
        assert!((p1 / p0 - 1.05).abs() < 1e-12);
        // p0 by hand: F = T/(z μ r_m) = 100000/(8 · 0.1 · 56.25) = 2222.2 N; p = F/(2π r_i (r_o − r_i))
        // = 2222.2/(2π · 37.5 · 37.5) = 0.25151 N/mm².
        assert!((p0 - 0.25151).abs() < 1e-5, "{p0}");
    }

    #[test]
    fn series_rounds_outer_up_and_inner_down() {
        // Free: z = 2, T = 100 N·m, μ = 0.1, p = 1, k = 0.6: r_o = (T/(z μ π p k(1 − k²)))^(1/3)
        // = (100000/(2 · 0.1 · π · 0.6 · 0.64))^(1/3) = 74.55 mm, d_o = 149.1 → R20 160 mm; the
        // inner diameter solved at 160: 0.8 · 160 = 128 needs p = 100000/(2 · 0.1 · 72) /
        // (2π · 64 · 16) = 1.079 > 1; d (160² − d²) = 8T/(z μ π p) = 1 273 239.5 holds between
        // 120 (1 344 000, enough) and 125 (1 246 875, short), so d* ≈ 123.6, rounded down to
        // R20: 112 mm. By hand at 112: F = 100000/(0.2 · 68) = 7352.9 N,
        // p = 7352.9/(2π · 56 · 24) = 0.8707 ≤ 1.
        let mut o = options();
        o.series = Some(crate::design::device::DiameterSeries::Preferred(
            "R20".into(),
            crate::design::device::preferred_series("R20").unwrap(),
        ));
        o.surfaces = Some(2);
        let r = request(&o, 100.0);
        let s = design(&r, &|_| 0.0).unwrap();
        assert_eq!(s.face.outer_diameter_mm, 160.0);
        assert_eq!(s.face.inner_diameter_mm, 112.0);
        assert!((s.face.pressure_mpa - 0.8707).abs() < 1e-4, "{}", s.face.pressure_mpa);
    }

    #[test]
    fn fixed_inner_solves_the_outer() {
        // d = 100, z = 4, μ = 0.1, p = 1, T = 200 N·m: D² = d² + 8T/(z μ π p d)
        // = 10000 + 1 600 000/(4 · 0.1 · π · 100) = 10000 + 12 732.4, D = 150.77 mm.
        let mut o = options();
        o.inner_diameter_mm = Some(100.0);
        o.surfaces = Some(4);
        let r = request(&o, 200.0);
        let s = design(&r, &|_| 0.0).unwrap();
        assert!((s.face.outer_diameter_mm - (10000.0f64 + 1_600_000.0 / (0.4 * PI * 100.0)).sqrt()).abs() < 1e-6);
        assert!((s.face.outer_diameter_mm - 150.77).abs() < 0.01);
    }
}
