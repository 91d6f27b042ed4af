//! The life factors of one gear at its load cycles: Z_NT (ISO 6336-2:2006 Table 2) and Y_NT
//! (ISO 6336-3:2006 Table 3) from the curves of `rating::life`, and where the cycles lie
//! between the static limb and the endurance knee, for the limited-life interpolation of the
//! other factors (ISO 6336-2:2006 and ISO 6336-3:2006 clause 10).

use super::Rec;
use crate::rating::Symbol;
use crate::rating::life::{self, BeyondEndurance, CurveLogs, LifeCurve};
use crate::rating::materials::IsoClass;

/// A gear's two life curves (by its material class) and the rule beyond the knee.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Prepared {
    contact: LifeCurve,
    bending: LifeCurve,
    logs: [CurveLogs; 2],
    beyond: BeyondEndurance,
}

impl Prepared {
    /// The curves of material class `class`.
    pub fn new(class: IsoClass, beyond: BeyondEndurance) -> Self {
        let (contact, bending) = (life::contact_curve(class), life::bending_curve(class));
        Prepared { contact, bending, logs: curve_logs(class), beyond }
    }

    /// Z_NT at `n` cycles and the position t_H of `n` on the contact curve (0 on the static
    /// limb, 1 at the knee and beyond). Beyond 10^10 cycles on the descending line the factor
    /// is held at 0.85, with a note.
    #[inline(always)]
    pub fn contact<const G: bool>(&self, n: f64, c: &mut Rec<'_, G>) -> (f64, f64) {
        if life::beyond_curve_end(n, self.beyond) {
            let which = c.which().unwrap_or("gear");
            c.note(
                format!(
                    "{which}: N_L = {n:.3e} beyond 10^10 cycles: Z_NT and Y_NT held at 0.85, where the curves of ISO 6336-2:2006 Table 2 and ISO 6336-3:2006 Table 3 end"
                )
                .into(),
            );
        }
        let z_nt = c.put(Symbol::ZNT, life::factor_with(&self.contact, &self.logs[0], n, self.beyond));
        (z_nt, life::position_with(&self.contact, &self.logs[0], n))
    }

    /// The position t_F of `n` on the bending curve.
    pub(crate) fn bending_position(&self, n: f64) -> f64 {
        life::position_with(&self.bending, &self.logs[1], n)
    }

    /// Y_NT at `n` cycles.
    pub fn y_nt(&self, n: f64) -> f64 {
        life::factor_with(&self.bending, &self.logs[1], n, self.beyond)
    }
}

/// The [`CurveLogs`] of the contact and bending curves of `class`, found once per process: they
/// are the class's constants, and finding them was four `ln` calls for every gear prepared.
fn curve_logs(class: IsoClass) -> [CurveLogs; 2] {
    static LOGS: std::sync::OnceLock<[[CurveLogs; 2]; 3]> = std::sync::OnceLock::new();
    let all = LOGS.get_or_init(|| {
        [IsoClass::Eh, IsoClass::V, IsoClass::NV]
            .map(|c| [life::contact_curve(c).logs(), life::bending_curve(c).logs()])
    });
    all[match class {
        IsoClass::Eh => 0,
        IsoClass::V => 1,
        IsoClass::NV => 2,
    }]
}

/// x^t for a life-curve position t in [0, 1], without a pow call at either end: a factor's
/// limited-life value between 1 at the static limb (t = 0) and its value at the knee (t = 1),
/// log-linear in the cycles (ISO 6336-2:2006, ISO 6336-3:2006 clause 10).
pub(crate) fn pow_life(x: f64, t: f64) -> f64 {
    if t >= 1.0 || x == 1.0 {
        x
    } else if t <= 0.0 {
        1.0
    } else {
        x.powf(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn limited_life_interpolation_by_hand() {
        // ISO 6336-2:2006 clause 10: log Z runs linearly in log N from the static limb (Z = 1
        // for Z_L Z_v Z_R) to the knee; half-way (t = 0.5) the factor 0.9 is √0.9 = 0.948683.
        assert_relative_eq!(pow_life(0.9, 0.5), 0.9f64.sqrt(), epsilon = 1e-15);
        assert_eq!(pow_life(0.9, 0.0), 1.0);
        assert_eq!(pow_life(0.9, 1.0), 0.9);
        assert_eq!(pow_life(0.9, 2.0), 0.9);
    }

    #[test]
    fn each_class_takes_the_logarithms_of_its_own_curves() {
        // The logarithms kept per class are those of the class's own curves, bit for bit (a
        // class read from another's slot fails: the three classes' curves differ).
        for class in [IsoClass::Eh, IsoClass::V, IsoClass::NV] {
            let kept = curve_logs(class);
            let own = [life::contact_curve(class).logs(), life::bending_curve(class).logs()];
            for (k, o) in kept.iter().zip(&own) {
                assert_eq!(
                    (k.span.to_bits(), k.exponent.to_bits()),
                    (o.span.to_bits(), o.exponent.to_bits()),
                    "{class:?}"
                );
            }
        }
    }

    #[test]
    fn positions_on_the_case_hardened_curves() {
        // Eh: contact knee 5·10^7 (ISO 6336-2:2006 Table 2), bending knee 3·10^6 from its static
        // limb at 10^3 (ISO 6336-3:2006 Table 3). N = 10^6 on the bending curve:
        // t = ln(10^6/10^3) / ln(3·10^6/10^3) = 6.907755 / 8.006368 = 0.862782.
        let p = Prepared::new(IsoClass::Eh, BeyondEndurance::Descending);
        assert_relative_eq!(p.bending_position(1e6), 6.907755 / 8.006368, epsilon = 1e-6);
        assert_eq!(p.bending_position(1e9), 1.0);
        assert_eq!(p.bending_position(10.0), 0.0);
        // Y_NT beyond the knee on the descending line: (N/3e6)^(ln 0.85 / ln(1e10/3e6)); at
        // N = 3e8: 100^(−0.162519/8.111728) = 100^(−0.0200351) = e^(−0.0922652) = 0.911864.
        assert_relative_eq!(p.y_nt(3e8), 0.911864, epsilon = 1e-6);
    }
}
