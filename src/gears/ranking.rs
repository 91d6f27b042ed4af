//! The score a tooth-count candidate is ranked by, for the objective the user picks, with the
//! terms that make it up; and the advice when no candidate meets every condition.
//!
//! Before any objective: the sets that meet every condition, and of those the sets whose ISO
//! 6336 rating meets both minimum safeties (the strength gate), rank first. Objectives (a lower
//! score ranks first; ties fall to |ratio error|, then the larger strength margin, then the
//! ring's reference diameter, then fewer sun teeth and planets):
//! - `ratio_error`: |i / i_target − 1| in %.
//! - `size`: the ring's root diameter d_f (the outer diameter of its teeth), mm.
//! - `strength`: −min(S_H/S_Hmin, S_F/S_Fmin) over every gear, mesh and load case of an
//!   ISO 6336 rating (the check's own rating, through its public entry).
//! - `phasing`: the planets' mesh excitation left at the mesh frequency, rotational plus
//!   translational (each 0 to 1, Parker and Lin 2004; see `gears::phasing`).
//! - `hunting_tooth`: the number of meshes whose tooth counts share a factor (gcd(z_sun,
//!   z_planet) > 1, gcd(z_planet, z_ring) > 1): 0 when every tooth meets every mating tooth
//!   in turn, which spreads wear and a damaged tooth's effect over all teeth.

use serde::Serialize;

use crate::design::{PhasingPreference, PlanetarySpec, RingTip, SearchObjective, Teeth};
use crate::gears::phasing::PhasingClass;
use crate::gears::stage::{ConditionKind, GearSet};
use crate::ids::{GearId, MeshId};

/// One term of a score.
#[derive(Debug, Clone, Serialize)]
pub struct ScoreTerm {
    /// What it is (a symbol with its unit in brackets where it has one).
    pub name: &'static str,
    /// Its value.
    pub value: f64,
}

/// The score a candidate is ranked by.
#[derive(Debug, Clone, Serialize)]
pub struct Score {
    /// The objective.
    pub objective: SearchObjective,
    /// The score (lower ranks first).
    pub value: f64,
    /// The terms behind it, the first being the score's own.
    pub terms: Vec<ScoreTerm>,
}

/// The strength margins of a quick rating.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StrengthMargin {
    /// min S_H / S_Hmin.
    pub contact: f64,
    /// min S_F / S_Fmin.
    pub bending: f64,
}

/// A rating the `strength` objective calls (the pipeline passes one in: the search does not
/// import the rating stage, which comes after it).
pub type Rater<'a> = &'a dyn Fn(&GearSet) -> Option<StrengthMargin>;

/// A set's margins from its whole rating, with the part of it (see [`Gate::bound`]) that gave
/// its smallest margin.
pub type Rated = (Option<StrengthMargin>, Option<usize>);

/// The strength gate of a sweep's best-only search (`gears::teeth::Memo::best`): a set's whole
/// rating, and a bound of its margin from the rating of a part of it (one mesh at one load
/// point), so that a set that surely ranks after the best set found so far, or surely misses a
/// minimum safety, is not rated whole.
#[derive(Clone, Copy)]
pub struct Gate<'a> {
    /// The set's margins, as a [`Rater`] gives them, with the part (numbered as `bound` takes
    /// it) whose ratings give its smallest min(S_H/S_Hmin, S_F/S_Fmin); None when it has none.
    pub rate: &'a dyn Fn(&GearSet) -> Rated,
    /// min(S_H/S_Hmin, S_F/S_Fmin) over the ratings of the set's part `k` alone, as its whole
    /// rating rates that part: never below min(contact, bending) of `rate`'s margins, which are
    /// the least over every part. None when the set has no part `k`. Parts are numbered in
    /// pairs: `k ^ 1` is the other mesh at `k`'s load point.
    pub bound: &'a dyn Fn(&GearSet, usize) -> Option<f64>,
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// gcd(z_sun, z_planet) and gcd(z_planet, z_ring): 1 and 1 is a hunting-tooth set.
pub(crate) fn common_factors(t: Teeth) -> (u32, u32) {
    (gcd(t.sun, t.planet), gcd(t.planet, t.ring))
}

/// The score of a built set; None for `strength` when no rating is at hand or it failed.
/// `preference` shapes the `phasing` objective: a set of another class than the preferred one
/// scores 10 more (the excitation terms sum to at most 2, so the class decides first).
pub fn score(
    objective: SearchObjective,
    preference: PhasingPreference,
    g: &GearSet,
    strength: Option<StrengthMargin>,
) -> Option<Score> {
    score_at_error(objective, preference, g, strength, g.ratio_error_pct)
}

/// [`score`] of `g` with `ratio_error_pct` in place of its own ratio error (the score of a kept
/// set at another ratio target, without a retargeted copy of it).
pub(crate) fn score_at_error(
    objective: SearchObjective,
    preference: PhasingPreference,
    g: &GearSet,
    strength: Option<StrengthMargin>,
    ratio_error_pct: f64,
) -> Option<Score> {
    let err = ratio_error_pct.abs();
    let term = |name, value| ScoreTerm { name, value };
    let (value, terms) = match objective {
        SearchObjective::RatioError => {
            (err, vec![term("|ratio error| [%]", err), term("d_ring [mm]", g.ring.reference_diameter_mm)])
        }
        SearchObjective::Size => (
            g.ring.root_diameter_mm,
            vec![term("d_f,ring [mm]", g.ring.root_diameter_mm), term("|ratio error| [%]", err)],
        ),
        SearchObjective::Strength => {
            let s = strength?;
            let m = s.contact.min(s.bending);
            (
                -m,
                vec![
                    term("−min S/S_min", -m),
                    term("min S_H/S_Hmin", s.contact),
                    term("min S_F/S_Fmin", s.bending),
                    term("|ratio error| [%]", err),
                ],
            )
        }
        SearchObjective::Phasing => {
            let (r, t) = (g.phasing.rotational_excitation, g.phasing.translational_excitation);
            let wanted = match preference {
                PhasingPreference::LeastExcitation => None,
                PhasingPreference::InPhase => Some(PhasingClass::InPhase),
                PhasingPreference::CounterPhase => Some(PhasingClass::CounterPhase),
                PhasingPreference::Sequential => Some(PhasingClass::Sequential),
            };
            let mut terms = vec![term("class penalty + rotational + translational excitation", 0.0)];
            let penalty = match wanted {
                Some(c) => {
                    let miss = if g.phasing.class == c { 0.0 } else { 10.0 };
                    terms.push(term("class penalty (10 when not the preferred class)", miss));
                    miss
                }
                None => 0.0,
            };
            terms[0].value = penalty + r + t;
            terms.push(term("rotational excitation", r));
            terms.push(term("translational excitation", t));
            terms.push(term("|ratio error| [%]", err));
            (penalty + r + t, terms)
        }
        SearchObjective::HuntingTooth => {
            let (a, b) = common_factors(g.teeth);
            let n = f64::from(u8::from(a > 1) + u8::from(b > 1));
            (
                n,
                vec![
                    term("meshes without hunting teeth", n),
                    term("gcd(z_sun, z_planet)", f64::from(a)),
                    term("gcd(z_planet, z_ring)", f64::from(b)),
                    term("|ratio error| [%]", err),
                ],
            )
        }
    };
    Some(Score { objective, value, terms })
}

/// What the objective ranks by, in words, with the strength gate that comes before it: of the
/// sets that meet every condition, those whose ISO 6336 rating (the check's own, over every load
/// case and side) meets S_Hmin and S_Fmin rank before those that miss either, whatever the
/// objective; ties of the objective's score and of |ratio error| fall to the larger strength
/// margin, then the smaller ring. Ratio error alone chose a 1.25 mm module for 400 N·m of sun
/// torque (Eq. (8) sizes bending only, and only roughly); the gate ranks such a set last.
pub(crate) fn describe(objective: SearchObjective) -> &'static str {
    match objective {
        SearchObjective::RatioError => {
            "the smallest |ratio error| among the sets whose ISO 6336 rating meets S_Hmin and S_Fmin (the others after them), ties to the larger strength margin min(S_H/S_Hmin, S_F/S_Fmin)"
        }
        SearchObjective::Size => {
            "the smallest ring root diameter d_f,ring among the sets whose ISO 6336 rating meets S_Hmin and S_Fmin (the others after them), ties to the smaller |ratio error|, then the larger strength margin"
        }
        SearchObjective::Strength => "the largest strength margin min(S_H/S_Hmin, S_F/S_Fmin) of an ISO 6336 rating",
        SearchObjective::Phasing => {
            "the preferred phasing class (planetary.phasing_preference), then the smallest mesh excitation at the mesh frequency (rotational + translational), among the sets whose ISO 6336 rating meets S_Hmin and S_Fmin (the others after them)"
        }
        SearchObjective::HuntingTooth => {
            "hunting teeth in both meshes (fewest meshes whose tooth counts share a factor), among the sets whose ISO 6336 rating meets S_Hmin and S_Fmin (the others after them)"
        }
    }
}

/// The remedies for a condition that fails, naming the design keys.
pub(crate) fn remedy(condition: ConditionKind, p: &PlanetarySpec) -> String {
    use ConditionKind as K;
    use GearId::{Planet, Ring};
    use MeshId::PlanetRing;
    let ring_tip = if p.ring_tip == RingTip::None {
        "correct the ring's tip (planetary.ring_tip_correction = \"handbook\"), "
    } else {
        ""
    };
    match condition {
        K::ContactOnInvolute(Planet, PlanetRing) => format!(
            "{ring_tip}a positive planet profile shift (planetary.profile_shift_planet) or a smaller rack root radius (basic_rack.root_radius_coefficient, lowering the planet's form diameter)"
        ),
        K::InvoluteInterference(PlanetRing)
        | K::TipOverlapPlanetRing
        | K::RingTipOutsideBase
        | K::ContactOnInvolute(Ring, _) => format!(
            "{ring_tip}a positive planet profile shift (planetary.profile_shift_planet), more planet teeth, or a ring cutter with more teeth (planetary.ring_cutter_teeth)"
        ),
        K::ContactOnInvolute(..) => "a smaller rack root radius (basic_rack.root_radius_coefficient), a profile shift of the gear (planetary.profile_shift_sun, planetary.profile_shift_planet) or a shorter mating tip".into(),
        K::Undercut(_) => "more sun teeth (planetary.min_sun_teeth) or a positive profile shift (planetary.profile_shift_sun, planetary.profile_shift_planet)".into(),
        K::TipThickness(_) => "a smaller positive profile shift, a larger module with fewer teeth, or a lower planetary.min_tip_thickness_modules".into(),
        K::Adjacency => "fewer planets, a smaller planet (a lower ratio) or a smaller planetary.min_planet_tip_gap_mm".into(),
        K::Assembly => "accept unequal spacing (planetary.spacing = \"opposed_pairs\" or \"any\") or another number of planets".into(),
        K::Concentricity => "leave planetary.profile_shift_ring unset (it is then chosen to close the centre distances) or widen planetary.concentricity_tolerance_mm to the carrier's manufacturing tolerance".into(),
        K::RingDiameter => "a smaller module (planetary.normal_module_mm) or a larger planetary.max_ring_reference_diameter_mm".into(),
        K::ContactRatio(_) => "more teeth at a smaller module, or a helix angle (planetary.helix_angle_deg)".into(),
        K::TipClearance(_) => "a deeper rack dedendum (basic_rack.dedendum_coefficient) or a tip shortening".into(),
        K::ProfileShift(_) => "a larger planetary.max_profile_shift or a centre distance nearer the reference one".into(),
        K::Ratio => "a wider planetary.ratio_tolerance_pct".into(),
        K::SunTeeth => "a lower planetary.min_sun_teeth".into(),
        K::InvoluteInterference(MeshId::SunPlanet) | K::NotBuilt => {
            "another module (planetary.normal_module_mm or planetary.module_series) or wider tooth-count bounds".into()
        }
    }
}

/// The advice when no candidate meets every condition: first the conditions that are the only
/// one some candidates fail (fixing that one passes them), then the most frequent first
/// failures, each with its count and its remedies.
pub fn advice(
    sole: &[(ConditionKind, usize)],
    first: &[(ConditionKind, usize)],
    total: usize,
    p: &PlanetarySpec,
) -> String {
    let mut parts: Vec<String> =
        sole.iter().take(3).map(|(name, n)| format!("{n} of {total} fail only {name}: {}", remedy(*name, p))).collect();
    parts.extend(
        first
            .iter()
            .filter(|(name, _)| !sole.iter().take(3).any(|(s, _)| s == name))
            .take(3)
            .map(|(name, n)| format!("{name} fails first in {n} of {total}: {}", remedy(*name, p))),
    );
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hunting_teeth_by_hand() {
        // 17/37/91: 17 and 37 are prime, 91 = 7 · 13: gcd 1 and 1, a hunting-tooth set.
        assert_eq!(common_factors(Teeth { sun: 17, planet: 37, ring: 91 }), (1, 1));
        // 14/14/42: gcd(14, 14) = 14, gcd(14, 42) = 14.
        assert_eq!(common_factors(Teeth { sun: 14, planet: 14, ring: 42 }), (14, 14));
        // 21/43/108: 43 is prime: (1, 1). 24/36/96: gcd(24, 36) = 12, gcd(36, 96) = 12.
        assert_eq!(common_factors(Teeth { sun: 21, planet: 43, ring: 108 }), (1, 1));
        assert_eq!(common_factors(Teeth { sun: 24, planet: 36, ring: 96 }), (12, 12));
    }

    #[test]
    fn remedies_follow_the_failing_condition_and_its_gear_and_mesh() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        let mut p =
            crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap().planetary;
        use ConditionKind as K;
        use GearId::{Planet, Ring, Sun};
        use MeshId::{PlanetRing, SunPlanet};
        // The planet's contact in the internal mesh: its shift or the rack's root radius; in the
        // external mesh the general remedy for contact below the form circle.
        assert!(
            remedy(K::ContactOnInvolute(Planet, PlanetRing), &p)
                .contains("basic_rack.root_radius_coefficient, lowering")
        );
        assert!(remedy(K::ContactOnInvolute(Planet, SunPlanet), &p).ends_with("or a shorter mating tip"));
        assert!(remedy(K::ContactOnInvolute(Sun, SunPlanet), &p).ends_with("or a shorter mating tip"));
        // The ring's interferences: a ring cutter with more teeth.
        for k in [
            K::InvoluteInterference(PlanetRing),
            K::TipOverlapPlanetRing,
            K::RingTipOutsideBase,
            K::ContactOnInvolute(Ring, PlanetRing),
        ] {
            assert!(remedy(k, &p).contains("planetary.ring_cutter_teeth"), "{k}");
        }
        // The external mesh's interference and a stage that cannot be built: another module.
        assert!(remedy(K::InvoluteInterference(SunPlanet), &p).starts_with("another module"));
        assert!(remedy(K::NotBuilt, &p).starts_with("another module"));
        assert_eq!(remedy(K::Ratio, &p), "a wider planetary.ratio_tolerance_pct");
        assert!(remedy(K::Adjacency, &p).starts_with("fewer planets"));
        assert!(remedy(K::Concentricity, &p).contains("planetary.concentricity_tolerance_mm"));
        // An uncorrected ring tip is named first where the ring's tip is to blame.
        p.ring_tip = RingTip::None;
        assert!(remedy(K::TipOverlapPlanetRing, &p).starts_with("correct the ring's tip"));
        assert!(!remedy(K::Undercut(Sun), &p).starts_with("correct the ring's tip"));
    }
}
