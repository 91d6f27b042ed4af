//! Preliminary module by bending fatigue, the paper's Eq. (8):
//! m = K_m ∛(T K_A K_FΣ K_Fp Y_Fa1 / (φ_d z_a² σ_Flim)), T the sun torque per planet in N·m,
//! σ_Flim in N/mm², m in mm (the planetary-gear handbook form the paper quotes; K_m = 12.1 for
//! spur and 11.5 for helical gears there). The result is rounded up to ISO 54:1996.

use serde::Serialize;

use crate::design::{ModuleSizing, SeriesChoice};
use crate::error::SizingError;
use crate::finite::Finite;
use crate::standards;

/// The Eq. (8) inputs of one evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct SizingInputs {
    /// T: the sun torque per planet.
    pub torque_per_planet_nm: f64,
    /// K_m.
    pub k_m: f64,
    /// K_A.
    pub application_factor: f64,
    /// K_FΣ.
    pub k_f_sigma: f64,
    /// K_Fp.
    pub k_fp: f64,
    /// Y_Fa1.
    pub y_fa1: f64,
    /// φ_d.
    pub phi_d: f64,
    /// z_a.
    pub z_sun: u32,
    /// σ_Flim.
    pub sigma_flim_mpa: f64,
}

/// The interval of one factor, the others held, that still gives the chosen module.
#[derive(Debug, Clone, Serialize)]
pub struct FactorRange {
    /// The factor's name (snake_case symbol).
    pub factor: &'static str,
    /// Its value in this evaluation.
    pub value: f64,
    /// Lower end (exclusive).
    pub low: f64,
    /// Upper end (inclusive).
    pub high: f64,
}

/// Result of Eq. (8).
#[derive(Debug, Clone, Serialize)]
pub struct Sizing {
    /// The inputs.
    #[serde(serialize_with = "crate::finite::audited")]
    pub inputs: SizingInputs,
    /// m from Eq. (8).
    pub calculated_mm: f64,
    /// The module used (rounded up, or fixed by the design).
    pub chosen_mm: f64,
    /// `series I`, `series II` or `fixed by the design`.
    pub chosen_from: &'static str,
    /// The next smaller module of the series (the lower end of the interval that gives the
    /// chosen one).
    pub next_smaller_mm: f64,
    /// Each factor's interval for the chosen module.
    #[serde(serialize_with = "crate::finite::audited")]
    pub ranges: Vec<FactorRange>,
}

// The finiteness audit's first walk over the sizing (`crate::finite::Finite`; issue 14: the
// chosen set's sizing and gear set were walked through serde in every ratio variant): every field named,
// so that a field added fails to compile here until it is checked or said to hold no number.

impl Finite for SizingInputs {
    fn is_finite(&self) -> bool {
        let SizingInputs {
            torque_per_planet_nm,
            k_m,
            application_factor,
            k_f_sigma,
            k_fp,
            y_fa1,
            phi_d,
            z_sun: _,
            sigma_flim_mpa,
        } = *self;
        [torque_per_planet_nm, k_m, application_factor, k_f_sigma, k_fp, y_fa1, phi_d, sigma_flim_mpa]
            .iter()
            .all(|v| v.is_finite())
    }
}

impl Finite for FactorRange {
    fn is_finite(&self) -> bool {
        let FactorRange { factor: _, value, low, high } = *self;
        value.is_finite() && low.is_finite() && high.is_finite()
    }
}

impl Finite for Sizing {
    fn is_finite(&self) -> bool {
        let Sizing { inputs, calculated_mm, chosen_mm, chosen_from: _, next_smaller_mm, ranges } = self;
        inputs.is_finite()
            && [*calculated_mm, *chosen_mm, *next_smaller_mm].iter().all(|v| v.is_finite())
            && ranges.is_finite()
    }
}

/// m = K_m ∛(T K_A K_FΣ K_Fp Y_Fa1 / (φ_d z_a² σ_Flim)) (the paper's Eq. (8)).
pub(crate) fn eq8(i: &SizingInputs) -> f64 {
    let x = i.torque_per_planet_nm * i.application_factor * i.k_f_sigma * i.k_fp * i.y_fa1
        / (i.phi_d * f64::from(i.z_sun).powi(2) * i.sigma_flim_mpa);
    i.k_m * x.cbrt() // Eq. (8)
}

/// The series values in use, ascending, each with its series name (built once per choice: the
/// tooth-count search asks for them at every candidate).
pub fn series(choice: SeriesChoice) -> &'static [(f64, &'static str)] {
    static FIRST: std::sync::OnceLock<Vec<(f64, &'static str)>> = std::sync::OnceLock::new();
    static BOTH: std::sync::OnceLock<Vec<(f64, &'static str)>> = std::sync::OnceLock::new();
    let build = |both: bool| {
        let s = standards::module_series();
        let mut v: Vec<(f64, &'static str)> = s.first_mm.iter().map(|m| (*m, "series I")).collect();
        if both {
            v.extend(s.second_mm.iter().map(|m| (*m, "series II")));
        }
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    match choice {
        SeriesChoice::FirstAndSecond => BOTH.get_or_init(|| build(true)),
        _ => FIRST.get_or_init(|| build(false)),
    }
}

/// Sizes the module; `fixed` overrides the rounding. None when Eq. (8) exceeds the series.
pub fn size(inputs: SizingInputs, choice: SeriesChoice, fixed: Option<f64>) -> Option<Sizing> {
    let m = eq8(&inputs);
    if !m.is_finite() {
        return None;
    }
    let series = series(choice);
    let (chosen, from) = match fixed {
        Some(f) => (f, "fixed by the design"),
        None => {
            let hit = series.iter().find(|(v, _)| *v >= m * (1.0 - 1e-12))?;
            (hit.0, hit.1)
        }
    };
    let smaller = series.iter().rev().find(|(v, _)| *v < chosen * (1.0 - 1e-12)).map_or(0.0, |s| s.0);
    // m ∝ f^(1/3) for numerator factors and f^(−1/3) for denominator ones: the chosen module
    // holds while m_calc lies in (smaller, chosen].
    let lo = (smaller / m).powi(3);
    let hi = (chosen / m).powi(3);
    let num = |factor, value: f64| FactorRange { factor, value, low: value * lo, high: value * hi };
    let den = |factor, value: f64| FactorRange {
        factor,
        value,
        low: value / hi,
        high: if lo > 0.0 { value / lo } else { f64::MAX },
    };
    let ranges = vec![
        num("torque_per_planet_nm", inputs.torque_per_planet_nm),
        num("application_factor", inputs.application_factor),
        num("k_f_sigma", inputs.k_f_sigma),
        num("k_fp", inputs.k_fp),
        num("y_fa1", inputs.y_fa1),
        den("phi_d", inputs.phi_d),
        den("sigma_flim_mpa", inputs.sigma_flim_mpa),
    ];
    Some(Sizing { inputs, calculated_mm: m, chosen_mm: chosen, chosen_from: from, next_smaller_mm: smaller, ranges })
}

/// Y_Fa1 and φ_d as the design gives them or as derived: Y_Fa1 from the sun's virtual number of
/// teeth in `standards/tooth_form_factor.toml`, φ_d from the sun's face width and reference
/// diameter. Returns (y_fa1, its source, phi_d, its source), or
/// [`SizingError::BelowToothFormTable`] when z_v lies outside the table. The search needs only
/// the numbers: `derived_values`.
pub fn derived_factors(
    ms: &ModuleSizing,
    z_v_sun: f64,
    face_width_sun_mm: Option<f64>,
    d_sun_mm: f64,
) -> Result<(f64, String, f64, String), SizingError> {
    let (y, phi) = derived_values(ms, z_v_sun, face_width_sun_mm, d_sun_mm)?;
    let ys = match ms.y_fa1 {
        Some(_) => "module_sizing.y_fa1".to_string(),
        None => format!("interpolated at z_v = {z_v_sun:.2} in {}", standards::tooth_form().source),
    };
    let ps = match (ms.phi_d, face_width_sun_mm) {
        (Some(_), _) => "module_sizing.phi_d".to_string(),
        (None, Some(b)) => format!("b_sun / d_sun = {b} / {d_sun_mm:.3}"),
        (None, None) => "default 0.8 (no sun face width given)".to_string(),
    };
    Ok((y, ys, phi, ps))
}

/// The numbers of [`derived_factors`] without their sources: (y_fa1, phi_d). The tooth-count
/// search calls it for every trial module of every candidate, so it builds no text unless z_v
/// lies outside the table.
pub(crate) fn derived_values(
    ms: &ModuleSizing,
    z_v_sun: f64,
    face_width_sun_mm: Option<f64>,
    d_sun_mm: f64,
) -> Result<(f64, f64), SizingError> {
    let y = match ms.y_fa1 {
        Some(y) => y,
        None => {
            let t = standards::tooth_form();
            match standards::interpolate(&t.z_v, &t.y_fa, z_v_sun) {
                Some(y) => y,
                None => {
                    return Err(SizingError::BelowToothFormTable {
                        z_v: z_v_sun,
                        first: t.z_v.first().copied().unwrap_or(0.0),
                        last: t.z_v.last().copied().unwrap_or(0.0),
                    });
                }
            }
        }
    };
    let phi = match (ms.phi_d, face_width_sun_mm) {
        (Some(p), _) => p,
        (None, Some(b)) => b / d_sun_mm,
        (None, None) => 0.8,
    };
    Ok((y, phi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn inputs() -> SizingInputs {
        SizingInputs {
            torque_per_planet_nm: 100.0,
            k_m: 11.5,
            application_factor: 1.5,
            k_f_sigma: 1.8,
            k_fp: 1.15,
            y_fa1: 2.854,
            phi_d: 1.0,
            z_sun: 17,
            sigma_flim_mpa: 500.0,
        }
    }

    #[test]
    fn eq8_by_hand() {
        // X = 100 · 1.5 · 1.8 · 1.15 · 2.854 / (1.0 · 289 · 500) = 886.17 / 144 500 = 0.0061327;
        // ∛X = 0.183041; m = 11.5 · 0.183041 = 2.10498 mm.
        assert_relative_eq!(eq8(&inputs()), 2.10498, epsilon = 1e-5);
    }

    #[test]
    fn rounds_up_to_the_series_and_reports_the_interval() {
        // 2.105 → series I: 2.5 (next smaller 2.0); series I and II: 2.25.
        let s = size(inputs(), SeriesChoice::First, None).unwrap();
        assert_eq!(s.chosen_mm, 2.5);
        assert_eq!(s.next_smaller_mm, 2.0);
        let ka = s.ranges.iter().find(|r| r.factor == "application_factor").unwrap();
        // K_A may range over 1.5 · (2/2.10498)³ = 1.2866 to 1.5 · (2.5/2.10498)³ = 2.5128.
        assert_relative_eq!(ka.low, 1.2866, max_relative = 1e-4);
        assert_relative_eq!(ka.high, 2.5128, max_relative = 1e-4);
        let s2 = size(inputs(), SeriesChoice::FirstAndSecond, None).unwrap();
        assert_eq!(s2.chosen_mm, 2.25);
        assert_eq!(s2.chosen_from, "series II");
    }

    #[test]
    fn larger_torque_never_gives_a_smaller_module() {
        let mut last = 0.0;
        for t in [10.0, 50.0, 100.0, 500.0, 2000.0] {
            let s = size(SizingInputs { torque_per_planet_nm: t, ..inputs() }, SeriesChoice::First, None).unwrap();
            assert!(s.chosen_mm >= last);
            last = s.chosen_mm;
        }
    }

    #[test]
    fn a_sizing_s_own_finiteness_check_is_the_serde_walk_s() {
        // Sizing's Finite (with its inputs' and ranges') replaces the serde walk of the sizing
        // in the sweep's audit: on a sizing by hand it, the serde form (`serde_form_is_finite`,
        // every field as the JSON has it) and the first walk (which reads the inputs and the
        // ranges through `audited`) all say finite, and with a NaN or an infinity put in any
        // one number the impl names all three say not.
        use crate::finite::{Finite, serde_form_is_finite, walk_is_finite};
        let s = size(inputs(), SeriesChoice::First, None).unwrap();
        assert_eq!((s.is_finite(), serde_form_is_finite(&s), walk_is_finite(&s)), (true, true, true));
        type Poke = fn(&mut Sizing);
        const NAN: f64 = f64::NAN;
        let pokes: &[Poke] = &[
            |s| s.inputs.torque_per_planet_nm = NAN,
            |s| s.inputs.k_m = NAN,
            |s| s.inputs.application_factor = NAN,
            |s| s.inputs.k_f_sigma = NAN,
            |s| s.inputs.k_fp = f64::INFINITY,
            |s| s.inputs.y_fa1 = NAN,
            |s| s.inputs.phi_d = NAN,
            |s| s.inputs.sigma_flim_mpa = NAN,
            |s| s.calculated_mm = NAN,
            |s| s.chosen_mm = NAN,
            |s| s.next_smaller_mm = f64::NEG_INFINITY,
            |s| s.ranges[6].value = NAN,
            |s| s.ranges[0].low = NAN,
            |s| s.ranges[3].high = NAN,
        ];
        for (i, poke) in pokes.iter().enumerate() {
            let mut bad = s.clone();
            poke(&mut bad);
            assert_eq!(
                (bad.is_finite(), serde_form_is_finite(&bad), walk_is_finite(&bad)),
                (false, false, false),
                "poke {i}"
            );
        }
    }
}
