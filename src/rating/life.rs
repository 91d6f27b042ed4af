//! Life factors Z_NT (ISO 6336-2:2006 Table 2) and Y_NT (ISO 6336-3:2006 Table 3): a static
//! limb up to N_static, a log-log line to the endurance knee N_ref where the factor is 1, and
//! beyond it either the "normal" descending line to 0.85 at 10^10 cycles or a flat 1.0
//! (optimum lubrication, material, manufacturing and experience).

use serde::Serialize;

use crate::rating::materials::IsoClass;

/// Beyond the endurance knee.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BeyondEndurance {
    /// Descends to 0.85 at 10^10 cycles.
    Descending,
    /// Stays at 1.0.
    Flat,
}

/// A life curve: (N_static, factor at static), (N_ref, 1.0).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct LifeCurve {
    /// Load cycles at the end of the static limb.
    pub n_static: f64,
    /// The factor on the static limb.
    pub static_value: f64,
    /// Load cycles at the endurance knee.
    pub n_ref: f64,
}

/// Z_NT curve of ISO 6336-2:2006 Table 2 ("no pitting permitted" lines).
pub fn contact_curve(c: IsoClass) -> LifeCurve {
    match c {
        IsoClass::Eh | IsoClass::V => LifeCurve { n_static: 1e5, static_value: 1.6, n_ref: 5e7 },
        IsoClass::NV => LifeCurve { n_static: 1e5, static_value: 1.3, n_ref: 2e6 },
    }
}

/// Y_NT curve of ISO 6336-3:2006 Table 3.
pub fn bending_curve(c: IsoClass) -> LifeCurve {
    match c {
        IsoClass::Eh => LifeCurve { n_static: 1e3, static_value: 2.5, n_ref: 3e6 },
        IsoClass::V => LifeCurve { n_static: 1e4, static_value: 2.5, n_ref: 3e6 },
        IsoClass::NV => LifeCurve { n_static: 1e3, static_value: 1.6, n_ref: 3e6 },
    }
}

/// Where a number of cycles lies on a curve: 0 on the static limb, 1 at or beyond the knee,
/// the log-linear position between.
pub fn position(curve: &LifeCurve, n: f64) -> f64 {
    if n <= curve.n_static {
        0.0
    } else if n >= curve.n_ref {
        1.0
    } else {
        (n / curve.n_static).ln() / (curve.n_ref / curve.n_static).ln()
    }
}

/// The life factor at `n` cycles.
pub fn factor(curve: &LifeCurve, n: f64, beyond: BeyondEndurance) -> f64 {
    if n <= curve.n_static {
        curve.static_value
    } else if n <= curve.n_ref {
        // log Z = log Z_st · log(N_ref/N) / log(N_ref/N_st)
        let t = (curve.n_ref / n).ln() / (curve.n_ref / curve.n_static).ln();
        curve.static_value.powf(t)
    } else {
        match beyond {
            BeyondEndurance::Flat => 1.0,
            BeyondEndurance::Descending => {
                let exponent = 0.85f64.ln() / (1e10 / curve.n_ref).ln();
                (n / curve.n_ref).powf(exponent)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn case_hardened_contact_curve_by_hand() {
        let c = contact_curve(IsoClass::Eh);
        assert_eq!(factor(&c, 1e4, BeyondEndurance::Descending), 1.6);
        assert_relative_eq!(factor(&c, 5e7, BeyondEndurance::Descending), 1.0, epsilon = 1e-12);
        // ISO/TR 6336-30 Example 1: N = 1.08e9: (21.6)^(ln 0.85/ln 200) = 0.9100;
        // N = 1.783e8: (3.566)^(−0.030674) = 0.9618.
        assert_relative_eq!(factor(&c, 1.08e9, BeyondEndurance::Descending), 0.91, epsilon = 5e-4);
        assert_relative_eq!(factor(&c, 1.783e8, BeyondEndurance::Descending), 0.962, epsilon = 5e-4);
        assert_eq!(factor(&c, 1e9, BeyondEndurance::Flat), 1.0);
        // Half-way in log N between 1e5 and 5e7: 1.6^0.5 = 1.2649.
        let mid = (1e5f64 * 5e7).sqrt();
        assert_relative_eq!(factor(&c, mid, BeyondEndurance::Flat), 1.6f64.sqrt(), epsilon = 1e-9);
    }

    #[test]
    fn bending_curves() {
        assert_eq!(factor(&bending_curve(IsoClass::Eh), 500.0, BeyondEndurance::Flat), 2.5);
        assert_eq!(factor(&bending_curve(IsoClass::NV), 500.0, BeyondEndurance::Flat), 1.6);
        assert_relative_eq!(factor(&bending_curve(IsoClass::V), 3e6, BeyondEndurance::Flat), 1.0, epsilon = 1e-12);
    }
}
