//! Accuracy values per gear for its ISO 1328 grade, in both editions, and the fit data that turn
//! tooth thickness into drawing allowances: the DIN 3967 deviation series and tolerance classes
//! and the ISO 286 tolerance fields of the centre distance (tables in `standards/`).
//!
//! References: ISO 1328-1:1995 clause 5.2–5.3 and Annex (the formulas of the grade-5 values and
//! the step √2 between grades, with d, m_n and b at the geometric means of their ranges);
//! ISO 1328-2:1997 Annex B (runout F_r = 0.8 F_p at grade 5); ISO/TR 10064-1:1992 (f_pb =
//! f_pt cos α_t); ISO 1328-1:2013 clause 5.2 (the formulas of the tolerances at grade A, with the
//! actual d, m_n and b); DIN 3967:1978 (tooth thickness allowances, Tables 1 and 2, data in
//! `standards/din3967.toml`); ISO 286-1:2010 Table 1 (standard tolerance grades IT, data in
//! `standards/iso286.toml`).

use serde::Serialize;

/// Range limits of ISO 1328-1:1995 (clause 5.3): reference diameter d, mm.
const D_RANGES_MM: [f64; 13] =
    [5.0, 20.0, 50.0, 125.0, 280.0, 560.0, 1000.0, 1600.0, 2500.0, 4000.0, 6000.0, 8000.0, 10000.0];
/// Range limits of ISO 1328-1:1995: normal module m_n, mm.
const M_RANGES_MM: [f64; 9] = [0.5, 2.0, 3.5, 6.0, 10.0, 16.0, 25.0, 40.0, 70.0];
/// Range limits of ISO 1328-1:1995: face width b, mm.
const B_RANGES_MM: [f64; 10] = [4.0, 10.0, 20.0, 40.0, 80.0, 160.0, 250.0, 400.0, 650.0, 1000.0];

/// The geometric mean of the limits of the ISO 1328-1:1995 range holding `x` (ranges closed at
/// their upper limit), and whether `x` lies outside every range (then `x` itself is used).
fn range_mean(x: f64, limits: &[f64]) -> (f64, bool) {
    let x = x.abs();
    match limits.windows(2).find(|w| x > w[0] && x <= w[1]) {
        Some(w) => ((w[0] * w[1]).sqrt(), false),
        None if x == limits[0] => ((limits[0] * limits[1]).sqrt(), false),
        None => (x, true),
    }
}

/// Rounds a tolerance as ISO 1328-1:1995 clause 5.2 (and the 2013 edition, clause 5.2.1)
/// prescribe: above 10 µm to a whole µm, from 5 to 10 µm to 0.5 µm, below 5 µm to 0.1 µm.
pub(crate) fn round_tolerance_um(v: f64) -> f64 {
    if v > 10.0 {
        round_half_away(v)
    } else if v >= 5.0 {
        round_half_away(2.0 * v) / 2.0
    } else {
        round_half_away(10.0 * v) / 10.0
    }
}

/// `x.round()` (halves away from zero), the same bits, by an integer conversion where `x` is
/// below 2^52 in magnitude: there `f64::round` is a library call on the baseline x86-64 target
/// (~25 instructions), the conversion two instructions. t = trunc(x) is exact and so is x − t,
/// so x − t >= 1/2 is the exact test of rounding away from zero; larger, infinite and NaN `x`
/// take `f64::round`.
pub(crate) fn round_half_away(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = (x as i64) as f64;
        let r = if (x - t).abs() >= 0.5 { t + x.signum() } else { t };
        // −0.4 rounds to −0, as f64::round gives.
        r.copysign(x)
    } else {
        x.round()
    }
}

/// The step between grades, √2^(Q−5) (ISO 1328-1:1995 clause 5.2; 2013 clause 5.2.1).
fn grade_step(grade: u32) -> f64 {
    ((f64::from(grade) - 5.0) / 2.0).exp2()
}

/// The ISO 1328-1:1995 tolerances of one gear at its grade, µm (rounded as the standard says).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Iso1328_1995 {
    /// Single pitch f_pt: 0.3 (m + 0.4 √d) + 4 at grade 5.
    pub f_pt_um: f64,
    /// Base pitch f_pb = f_pt cos α_t (ISO/TR 10064-1), from the rounded f_pt.
    pub f_pb_um: f64,
    /// Total cumulative pitch F_p: 0.3 m + 1.25 √d + 7 at grade 5.
    pub cumulative_pitch_f_p_um: f64,
    /// Total profile F_α: 3.2 √m + 0.22 √d + 0.7 at grade 5.
    pub total_profile_f_alpha_um: f64,
    /// Profile form f_fα: 2.5 √m + 0.17 √d + 0.5 at grade 5.
    pub profile_form_f_f_alpha_um: f64,
    /// Profile slope f_Hα: 2 √m + 0.14 √d + 0.5 at grade 5.
    pub profile_slope_f_h_alpha_um: f64,
    /// Total helix F_β: 0.1 √d + 0.63 √b + 4.2 at grade 5.
    pub total_helix_f_beta_um: f64,
    /// Helix form f_fβ: 0.07 √d + 0.45 √b + 3 at grade 5.
    pub helix_form_f_f_beta_um: f64,
    /// Helix slope f_Hβ = f_fβ.
    pub helix_slope_f_h_beta_um: f64,
    /// Runout F_r = 0.8 F_p at grade 5 (ISO 1328-2:1997 Annex B).
    pub runout_f_r_um: f64,
}

/// The ISO 1328-1:2013 tolerances of one gear at its grade, µm (rounded as clause 5.2.1 says).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Iso1328_2013 {
    /// Single pitch f_pT: 0.001 d + 0.4 m_n + 5 at grade 5.
    pub f_pt_um: f64,
    /// Total cumulative pitch F_pT: 0.002 d + 0.55 √d + 0.7 m_n + 12 at grade 5.
    pub cumulative_pitch_f_p_um: f64,
    /// Total profile F_αT = √(f_HαT² + f_fαT²).
    pub total_profile_f_alpha_um: f64,
    /// Profile form f_fαT: 0.55 m_n + 5 at grade 5.
    pub profile_form_f_f_alpha_um: f64,
    /// Profile slope f_HαT (±): 0.4 m_n + 0.001 d + 4 at grade 5.
    pub profile_slope_f_h_alpha_um: f64,
    /// Total helix F_βT = √(f_HβT² + f_fβT²).
    pub total_helix_f_beta_um: f64,
    /// Helix form f_fβT: 0.07 √d + 0.45 √b + 4 at grade 5.
    pub helix_form_f_f_beta_um: f64,
    /// Helix slope f_HβT (±): 0.05 √d + 0.35 √b + 4 at grade 5.
    pub helix_slope_f_h_beta_um: f64,
    /// Runout F_rT = 0.9 F_pT.
    pub runout_f_r_um: f64,
}

/// Accuracy values of one gear in both editions.
#[derive(Debug, Clone, Serialize)]
pub struct Accuracy {
    /// The grade (the same number in both editions).
    pub grade: u32,
    /// ISO 1328-1:1995, which ISO 6336:2006 refers to (the rating uses its f_pb and f_fα).
    pub iso1328_1995: Iso1328_1995,
    /// ISO 1328-1:2013.
    pub iso1328_2013: Iso1328_2013,
    /// Inputs outside the standards' ranges, as notes.
    pub notes: Vec<String>,
}

/// The accuracy values of a gear of reference diameter `d_mm` (magnitude), normal module
/// `m_n_mm`, face width `b_mm`, transverse pressure angle `alpha_t` (rad) and ISO 1328 `grade`.
pub fn accuracy(d_mm: f64, m_n_mm: f64, b_mm: f64, alpha_t: f64, grade: u32) -> Accuracy {
    let (d, _) = range_mean(d_mm, &D_RANGES_MM);
    let (m, _) = range_mean(m_n_mm, &M_RANGES_MM);
    let (b, _) = range_mean(b_mm, &B_RANGES_MM);
    let mut notes = iso1328_1995_range_notes(d_mm, m_n_mm, b_mm);
    if !(1..=11).contains(&grade) {
        notes.push(format!("ISO 1328-1:2013 defines grades 1 to 11; grade {grade} extrapolates its formulas"));
    }
    let iso1995 = iso1328_1995_at(d, m, b, alpha_t, grade);
    let q = grade_step(grade);
    // ISO 1328-1:2013 takes the gear's own d, m_n and b (no ranges); the derived totals are
    // combined before rounding.
    let (d, m, b) = (d_mm.abs(), m_n_mm.abs(), b_mm.abs());
    let f_ha = (0.4 * m + 0.001 * d + 4.0) * q; // ISO 1328-1:2013 Eq. (12)
    let f_fa = (0.55 * m + 5.0) * q; // ISO 1328-1:2013 Eq. (11)
    let f_hb = (0.05 * d.sqrt() + 0.35 * b.sqrt() + 4.0) * q; // ISO 1328-1:2013 Eq. (15)
    let f_fb = (0.07 * d.sqrt() + 0.45 * b.sqrt() + 4.0) * q; // ISO 1328-1:2013 Eq. (14)
    let f_p13 = (0.002 * d + 0.55 * d.sqrt() + 0.7 * m + 12.0) * q; // ISO 1328-1:2013 Eq. (9)
    let iso2013 = Iso1328_2013 {
        f_pt_um: round_tolerance_um((0.001 * d + 0.4 * m + 5.0) * q), // ISO 1328-1:2013 Eq. (7)
        cumulative_pitch_f_p_um: round_tolerance_um(f_p13),
        total_profile_f_alpha_um: round_tolerance_um(f_ha.hypot(f_fa)), // ISO 1328-1:2013 Eq. (13)
        profile_form_f_f_alpha_um: round_tolerance_um(f_fa),
        profile_slope_f_h_alpha_um: round_tolerance_um(f_ha),
        total_helix_f_beta_um: round_tolerance_um(f_hb.hypot(f_fb)), // ISO 1328-1:2013 Eq. (16)
        helix_form_f_f_beta_um: round_tolerance_um(f_fb),
        helix_slope_f_h_beta_um: round_tolerance_um(f_hb),
        runout_f_r_um: round_tolerance_um(0.9 * f_p13), // ISO 1328-1:2013 Eq. (17)
    };
    Accuracy { grade, iso1328_1995: iso1995, iso1328_2013: iso2013, notes }
}

/// A note for each of d, m_n and b outside the ranges of ISO 1328-1:1995 (whose formulas then
/// take the value itself): the notes [`accuracy`] gives, and the rating's for its f_pb, f_fα, F_β.
pub(crate) fn iso1328_1995_range_notes(d_mm: f64, m_n_mm: f64, b_mm: f64) -> Vec<String> {
    let mut notes = Vec::new();
    for (limits, name, v) in
        [(&D_RANGES_MM[..], "d", d_mm), (&M_RANGES_MM[..], "m_n", m_n_mm), (&B_RANGES_MM[..], "b", b_mm)]
    {
        if let (Some(lo), Some(hi)) = (limits.first(), limits.last())
            && range_mean(v, limits).1
        {
            notes.push(format!(
                "ISO 1328-1:1995: {name} = {:.3} mm is outside its ranges ({lo} to {hi} mm); the tolerance formulas take the value itself",
                v.abs()
            ));
        }
    }
    notes
}

/// The ISO 1328-1:1995 tolerances of a gear of reference diameter `d_mm`, normal module `m_n_mm`
/// and face width `b_mm` at `grade`, with f_pb at the transverse pressure angle `alpha_t` (rad):
/// the values [`accuracy`] gives, without its notes (the rating takes its f_pb, f_fα and F_β
/// from here, so that the formulas have one home).
pub fn iso1328_1995(d_mm: f64, m_n_mm: f64, b_mm: f64, alpha_t: f64, grade: u32) -> Iso1328_1995 {
    let (d, _) = range_mean(d_mm, &D_RANGES_MM);
    let (m, _) = range_mean(m_n_mm, &M_RANGES_MM);
    let (b, _) = range_mean(b_mm, &B_RANGES_MM);
    iso1328_1995_at(d, m, b, alpha_t, grade)
}

/// The three tolerances of ISO 1328-1:1995 the rating takes (K_v, K_Hα and K_Hβ), µm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RatingTolerances {
    /// Base pitch f_pb = f_pt cos α_t.
    pub f_pb_um: f64,
    /// Profile form f_fα.
    pub profile_form_f_f_alpha_um: f64,
    /// Total helix F_β.
    pub total_helix_f_beta_um: f64,
}

/// [`iso1328_1995`]'s f_pb, f_fα and F_β alone, with cos α_t already found: the rating's, by
/// the same formulas (the same bits), without the six values it does not take.
#[cfg(test)]
pub(crate) fn iso1328_1995_rating(d_mm: f64, m_n_mm: f64, b_mm: f64, cos_alpha_t: f64, grade: u32) -> RatingTolerances {
    let (d, _) = range_mean(d_mm, &D_RANGES_MM);
    let (m, _) = range_mean(m_n_mm, &M_RANGES_MM);
    let (b, _) = range_mean(b_mm, &B_RANGES_MM);
    rating_at(d, m, b, cos_alpha_t, grade_step(grade))
}

/// f_pb, f_fα and F_β of ISO 1328-1:1995 at the range means d, m, b and grade step q.
fn rating_at(d: f64, m: f64, b: f64, cos_alpha_t: f64, q: f64) -> RatingTolerances {
    RatingTolerances {
        f_pb_um: f_pt_1995(d, m, q) * cos_alpha_t, // ISO/TR 10064-1:1992: f_pb = f_pt cos α_t
        profile_form_f_f_alpha_um: f_f_alpha_1995(d, m, q), // ISO 1328-1:1995 Eq. (5)
        total_helix_f_beta_um: f_beta_1995(d, b, q), // ISO 1328-1:1995 Eq. (7)
    }
}

/// f_pb, f_fα and F_β by [`iso1328_1995`]'s formulas (the test-only `iso1328_1995_rating`) of
/// both gears of a mesh (reference diameters `d_mm`, grades `grades`, the mesh's m_n and b), the
/// same bits, with the range means of m_n and b (and the grade step of equal grades) found
/// once; and whether any of d, m_n, b lies outside the ranges of ISO 1328-1:1995, where
/// [`iso1328_1995_range_notes`] has a note (a mesh inside them, the usual case, builds no note
/// text).
pub(crate) fn iso1328_1995_rating_pair(
    d_mm: [f64; 2],
    m_n_mm: f64,
    b_mm: f64,
    cos_alpha_t: f64,
    grades: [u32; 2],
) -> ([RatingTolerances; 2], bool) {
    let (m, m_out) = range_mean(m_n_mm, &M_RANGES_MM);
    let (b, b_out) = range_mean(b_mm, &B_RANGES_MM);
    let (d1, d1_out) = range_mean(d_mm[0], &D_RANGES_MM);
    let (d2, d2_out) = range_mean(d_mm[1], &D_RANGES_MM);
    let q1 = grade_step(grades[0]);
    let q2 = if grades[1] == grades[0] { q1 } else { grade_step(grades[1]) };
    ([rating_at(d1, m, b, cos_alpha_t, q1), rating_at(d2, m, b, cos_alpha_t, q2)], m_out || b_out || d1_out || d2_out)
}

/// f_pt at the range means and grade step q (ISO 1328-1:1995 Eq. (1)).
fn f_pt_1995(d: f64, m: f64, q: f64) -> f64 {
    round_tolerance_um((0.3 * (m + 0.4 * d.sqrt()) + 4.0) * q) // ISO 1328-1:1995 Eq. (1)
}

/// f_fα at the range means and grade step q (ISO 1328-1:1995 Eq. (5)).
fn f_f_alpha_1995(d: f64, m: f64, q: f64) -> f64 {
    round_tolerance_um((2.5 * m.sqrt() + 0.17 * d.sqrt() + 0.5) * q) // ISO 1328-1:1995 Eq. (5)
}

/// F_β at the range means and grade step q (ISO 1328-1:1995 Eq. (7)).
fn f_beta_1995(d: f64, b: f64, q: f64) -> f64 {
    round_tolerance_um((0.1 * d.sqrt() + 0.63 * b.sqrt() + 4.2) * q) // ISO 1328-1:1995 Eq. (7)
}

/// ISO 1328-1:1995 at the range means d, m, b.
fn iso1328_1995_at(d: f64, m: f64, b: f64, alpha_t: f64, grade: u32) -> Iso1328_1995 {
    let q = grade_step(grade);
    let r = |v5: f64| round_tolerance_um(v5 * q);
    let f_pt = f_pt_1995(d, m, q); // ISO 1328-1:1995 Eq. (1)
    let f_p = 0.3 * m + 1.25 * d.sqrt() + 7.0; // ISO 1328-1:1995 Eq. (3)
    let f_ffb = r(0.07 * d.sqrt() + 0.45 * b.sqrt() + 3.0); // ISO 1328-1:1995 Eq. (9)
    Iso1328_1995 {
        f_pt_um: f_pt,
        f_pb_um: f_pt * alpha_t.cos(), // ISO/TR 10064-1:1992: f_pb = f_pt cos α_t
        cumulative_pitch_f_p_um: r(f_p),
        total_profile_f_alpha_um: r(3.2 * m.sqrt() + 0.22 * d.sqrt() + 0.7), // ISO 1328-1:1995 Eq. (4)
        profile_form_f_f_alpha_um: f_f_alpha_1995(d, m, q),                  // ISO 1328-1:1995 Eq. (5)
        profile_slope_f_h_alpha_um: r(2.0 * m.sqrt() + 0.14 * d.sqrt() + 0.5), // ISO 1328-1:1995 Eq. (6)
        total_helix_f_beta_um: f_beta_1995(d, b, q),                         // ISO 1328-1:1995 Eq. (7)
        helix_form_f_f_beta_um: f_ffb,
        helix_slope_f_h_beta_um: f_ffb, // ISO 1328-1:1995 Eq. (9): f_Hβ = f_fβ
        runout_f_r_um: r(0.8 * f_p),    // ISO 1328-2:1997 Annex B
    }
}

pub use crate::standards::fits::{
    CENTER_DISTANCE_FIELDS, CenterDistanceField, DIN3967_TOML, Din3967, DinCell, ISO286_TOML, Iso286, ItRow,
    ThicknessFit, din3967, iso286,
};

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn iso_1328_1995_of_the_commercial_report() {
        // kisssoft-helical-pair-24-95.toml [accuracy], grade 6 (step √2), m_n = 14 (10..16: m = 12.649),
        // d1 = 341.18 (280..560: 395.98, √ = 19.899), d2 = 1350.52 (1000..1600: 1264.91, √ = 35.566),
        // b = 360 (250..400: 316.23, √ = 17.783), √m = 3.5566:
        // F_p1 = (3.795 + 24.874 + 7) √2 = 50.44 → 50, F_p2 = (3.795 + 44.457 + 7) √2 = 78.14 → 78;
        // F_α1 = (11.381 + 4.378 + 0.7) √2 = 23.28 → 23, F_α2 = (11.381 + 7.824 + 0.7) √2 = 28.15 → 28;
        // f_Hα1 = (7.113 + 2.786 + 0.5) √2 = 14.71 → 15, f_Hα2 = (7.113 + 4.979 + 0.5) √2 = 17.81 → 18;
        // f_fβ1 = (1.393 + 8.002 + 3) √2 = 17.53 → 18, f_fβ2 = (2.490 + 8.002 + 3) √2 = 19.08 → 19;
        // F_r1 = 0.8 · 35.669 √2 = 40.36 → 40, F_r2 = 0.8 · 55.252 √2 = 62.51 → 63.
        let at = 20.284f64.to_radians();
        let p = accuracy(341.183, 14.0, 360.0, at, 6).iso1328_1995;
        let w = accuracy(1350.517, 14.0, 360.0, at, 6).iso1328_1995;
        let got = [
            (p.f_pt_um, 14.0),
            (w.f_pt_um, 17.0),
            (p.cumulative_pitch_f_p_um, 50.0),
            (w.cumulative_pitch_f_p_um, 78.0),
            (p.total_profile_f_alpha_um, 23.0),
            (w.total_profile_f_alpha_um, 28.0),
            (p.profile_form_f_f_alpha_um, 18.0),
            (w.profile_form_f_f_alpha_um, 22.0),
            (p.profile_slope_f_h_alpha_um, 15.0),
            (w.profile_slope_f_h_alpha_um, 18.0),
            (p.total_helix_f_beta_um, 25.0),
            (w.total_helix_f_beta_um, 27.0),
            (p.helix_form_f_f_beta_um, 18.0),
            (w.helix_form_f_f_beta_um, 19.0),
            (p.helix_slope_f_h_beta_um, 18.0),
            (w.helix_slope_f_h_beta_um, 19.0),
            (p.runout_f_r_um, 40.0),
            (w.runout_f_r_um, 63.0),
        ];
        for (i, (ours, theirs)) in got.iter().enumerate() {
            assert_eq!(ours, theirs, "value {i}");
        }
        // f_pb = 14 cos 20.284° = 13.132 (the report prints 13.10: 0.25 % apart, see docs/validation.md).
        assert_relative_eq!(p.f_pb_um, 13.132, epsilon = 1e-3);
    }

    #[test]
    fn the_ratings_three_tolerances_are_the_whole_sets_bit_for_bit() {
        // iso1328_1995_rating computes only f_pb, f_fα and F_β: over diameters, modules and
        // face widths across (and outside) every range and all grades, each is the value of
        // the whole set to the bit (a formula changed in one place and not the other fails).
        for d in [3.0, 5.0, 20.0, 36.0, 74.0, 125.0, 400.0, 1500.0, 12000.0] {
            for m in [0.3, 0.5, 2.0, 3.5, 6.0, 16.0, 40.0, 80.0] {
                for b in [2.0, 4.0, 20.0, 36.0, 250.0, 1200.0] {
                    for grade in 1..=12 {
                        let at = 20.6f64.to_radians();
                        let whole = iso1328_1995(d, m, b, at, grade);
                        let lean = iso1328_1995_rating(d, m, b, at.cos(), grade);
                        assert_eq!(lean.f_pb_um.to_bits(), whole.f_pb_um.to_bits(), "f_pb at {d} {m} {b} Q{grade}");
                        assert_eq!(lean.profile_form_f_f_alpha_um.to_bits(), whole.profile_form_f_f_alpha_um.to_bits());
                        assert_eq!(lean.total_helix_f_beta_um.to_bits(), whole.total_helix_f_beta_um.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn rounding_halves_away_is_f64_round_bit_for_bit() {
        // round_half_away against f64::round over the halves and their neighbours, signed zeros,
        // values just below 1/2 (0.49999999999999994 rounds to 0), the limit 2^52 and beyond,
        // infinities, NaN and a million pseudo-random values of every magnitude (a test of
        // x − t > 1/2, or a lost sign of zero, fails).
        let mut xs = vec![0.0, -0.0, 0.5, -0.5, 1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994];
        xs.extend([
            4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ]);
        for k in 0..2000 {
            let h = f64::from(k) + 0.5;
            xs.extend([h, -h, h.next_up(), h.next_down(), -h.next_up(), 0.1 * f64::from(k)]);
        }
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..1_000_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            xs.push(f64::from_bits(s));
            xs.push((s >> 11) as f64 / (1u64 << 40) as f64);
        }
        for x in xs {
            assert_eq!(round_half_away(x).to_bits(), x.round().to_bits(), "{x:e}");
        }
    }

    #[test]
    fn a_meshs_tolerances_are_each_gears_bit_for_bit() {
        // iso1328_1995_rating_pair finds the range means of m_n and b once for both gears: each
        // gear's three values are iso1328_1995_rating's to the bit (over sizes inside and outside
        // the ranges, equal and different grades), and it says "outside" exactly when one of the
        // gears has a range note (a pair taking a gear's d for the other's, or missing a range,
        // fails).
        let sizes = [3.0, 5.0, 20.0, 36.0, 74.0, 400.0, 12000.0];
        for d1 in sizes {
            for d2 in sizes {
                for m in [0.3, 0.5, 2.0, 6.0, 80.0] {
                    for b in [2.0, 4.0, 20.0, 1200.0] {
                        for grades in [[6, 6], [5, 8], [12, 1]] {
                            let ca = 20.6f64.to_radians().cos();
                            let (pair, outside) = iso1328_1995_rating_pair([d1, d2], m, b, ca, grades);
                            for (t, (d, g)) in pair.iter().zip([(d1, grades[0]), (d2, grades[1])]) {
                                let one = iso1328_1995_rating(d, m, b, ca, g);
                                let bits = |r: &RatingTolerances| {
                                    [r.f_pb_um, r.profile_form_f_f_alpha_um, r.total_helix_f_beta_um].map(f64::to_bits)
                                };
                                assert_eq!(bits(t), bits(&one), "{d} {m} {b} Q{g}");
                            }
                            let noted = !iso1328_1995_range_notes(d1, m, b).is_empty()
                                || !iso1328_1995_range_notes(d2, m, b).is_empty();
                            assert_eq!(outside, noted, "{d1} {d2} {m} {b}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn iso_1328_2013_by_hand() {
        // Grade 6, d = 341.183, m_n = 14, b = 360 (√d = 18.4711, √b = 18.9737), step √2 = 1.414214:
        // f_pT = (0.341183 + 5.6 + 5) √2 = 15.473 → 15;
        // F_pT = (0.682366 + 10.1591 + 9.8 + 12) √2 = 46.163 → 46;
        // f_fαT = (7.7 + 5) √2 = 17.960 → 18; f_HαT = (5.6 + 0.341183 + 4) √2 = 14.059 → 14;
        // F_αT = √(17.960² + 14.059²) = 22.809 → 23;
        // f_fβT = (1.292977 + 8.538165 + 4) √2 = 19.560 → 20; f_HβT = (0.923555 + 6.640795 + 4) √2 = 16.354 → 16;
        // F_βT = √(19.560² + 16.354²) = 25.496 → 25; F_rT = 0.9 · 46.163 = 41.547 → 42.
        let a = accuracy(341.183, 14.0, 360.0, 0.35, 6).iso1328_2013;
        assert_eq!(a.f_pt_um, 15.0);
        assert_eq!(a.cumulative_pitch_f_p_um, 46.0);
        assert_eq!(a.profile_form_f_f_alpha_um, 18.0);
        assert_eq!(a.profile_slope_f_h_alpha_um, 14.0);
        assert_eq!(a.total_profile_f_alpha_um, 23.0);
        assert_eq!(a.helix_form_f_f_beta_um, 20.0);
        assert_eq!(a.helix_slope_f_h_beta_um, 16.0);
        assert_eq!(a.total_helix_f_beta_um, 25.0);
        assert_eq!(a.runout_f_r_um, 42.0);
    }
}
