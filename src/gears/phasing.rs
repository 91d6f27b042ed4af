//! Planet positions that assemble, and the phasing of the planets' meshes, computed from each
//! planet's actual angle and both meshes (sun–planet and planet–ring).
//!
//! References: the assembly condition of a simple planetary stage (Müller, *Die
//! Umlaufgetriebe*, 2nd ed. 1998, ch. 4; the Chinese Mechanical Design Handbook, planetary gear
//! chapter): a planet fits at carrier angle θ when (z_sun + z_ring) θ / 2π is whole, so the
//! assembly positions are θ = 2π n / (z_sun + z_ring), n whole. Mesh phasing after Parker and
//! Lin, *Mesh phasing relationships in planetary and epicyclic gears*, J. Mech. Des. 126 (2004)
//! 365–370: the sun mesh at planet k is offset from planet 1's by the fractional part of
//! z_sun θ_k / 2π of a tooth pitch, the ring mesh by the fractional part of z_ring θ_k / 2π; the
//! fundamental of the mesh excitation drives the stage's rotation when Σ_k exp(2πi γ_k) ≠ 0 and
//! its translation when Σ_k exp(i(2π γ_k ± θ_k)) ≠ 0.
//!
//! Sign convention: θ_k is measured counter-clockwise from planet 1 (looking at the stage from
//! the input side, as the figure draws it). The *geometric phase* of a mesh at planet k is
//! frac(z θ_k / 2π), the fraction of that gear's tooth pitch by which its teeth at planet k sit
//! ahead (counter-clockwise) of their position at planet 1. The *lag* is when the mesh at
//! planet k goes through the same point of its tooth-mesh cycle as planet 1's, as a fraction of
//! the mesh period, with the sun turning counter-clockwise relative to the carrier (the ring then
//! turns clockwise relative to the carrier): lag_sun = frac(z_sun θ_k / 2π) and
//! lag_ring = frac(−z_ring θ_k / 2π). For every assembling position the two lags are equal
//! (z_sun n + z_ring n is a multiple of z_sun + z_ring). Every phase is an exact ratio
//! (z n mod (z_sun + z_ring)) / (z_sun + z_ring), computed in integers.

use serde::Serialize;

pub use crate::design::SpacingChoice;

/// The spacing a set of planet positions has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// 360°/N apart.
    Equal,
    /// Unequal, in diametrically opposed pairs: no net radial force on the sun from the meshes.
    OpposedPairs,
    /// Unequal, neither equal nor in opposed pairs.
    Unequal,
}

impl Spacing {
    /// A short label.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Equal => "equal",
            Self::OpposedPairs => "opposed pairs",
            Self::Unequal => "unequal",
        }
    }
}

/// Planet positions that assemble.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Positions {
    /// Equal, opposed pairs or unequal.
    pub spacing: Spacing,
    /// n_k of θ_k = 2π n_k / (z_sun + z_ring), planet 1 at n = 0.
    pub slots: Vec<u32>,
    /// z_sun + z_ring, the number of assembly positions around the carrier.
    pub slot_count: u32,
    /// θ_k.
    pub angles_deg: Vec<f64>,
    /// The smallest angle between neighbouring planets.
    pub min_gap_deg: f64,
    /// |Σ_k exp(i θ_k)| / N: the net radial mesh force on the sun per planet force (0 for
    /// equal spacing and opposed pairs).
    pub radial_imbalance: f64,
}

impl Positions {
    fn from_slots(slots: Vec<u32>, slot_count: u32, spacing: Spacing) -> Self {
        let s = f64::from(slot_count);
        let angles_deg: Vec<f64> = slots.iter().map(|n| f64::from(*n) * 360.0 / s).collect();
        let n = slots.len();
        let min_gap = if n < 2 {
            360.0
        } else {
            (0..n)
                .map(|k| {
                    let next = if k + 1 < n { slots[k + 1] } else { slots[0] + slot_count };
                    f64::from(next - slots[k]) * 360.0 / s
                })
                .fold(f64::INFINITY, f64::min)
        };
        let (sx, sy) = slots.iter().fold((0.0, 0.0), |(x, y), k| {
            let a = std::f64::consts::TAU * f64::from(*k) / s;
            (x + a.cos(), y + a.sin())
        });
        let imbalance = if n == 0 { 0.0 } else { (sx * sx + sy * sy).sqrt() / n as f64 };
        Positions {
            spacing,
            slots,
            slot_count,
            angles_deg,
            min_gap_deg: min_gap,
            radial_imbalance: if imbalance < 1e-12 { 0.0 } else { imbalance },
        }
    }
}

/// Why no accepted spacing assembles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoAssembly {
    /// The positions nearest to equal spacing (they assemble, but the design does not accept
    /// them): phasing and adjacency are judged at these.
    pub nearest: Positions,
    /// Why the accepted spacings fail.
    pub reason: String,
}

/// Equal spacing: (z_sun + z_ring) / N whole.
pub(crate) fn equal_assembles(z_sun: u32, z_ring: u32, planets: u32) -> bool {
    planets > 0 && (z_sun + z_ring).is_multiple_of(planets)
}

/// The nearest assembly position to each equal-spacing angle: n_k = round(k S / N), halves
/// rounded up.
fn nearest(s: u32, planets: u32) -> Vec<u32> {
    (0..planets).map(|k| (2 * k * s + planets) / (2 * planets)).collect()
}

/// Whether [`positions`] places the planets (`Ok`), decided without placing them or writing
/// why not: the search's pre-check of every set it meets (a sweep meets thousands that do not
/// assemble, and `positions` builds and formats its nearest positions for each).
pub(crate) fn assembles(z_sun: u32, z_ring: u32, planets: u32, accept: SpacingChoice) -> bool {
    let s = z_sun + z_ring;
    if planets == 0 || s < planets {
        return false;
    }
    if equal_assembles(z_sun, z_ring, planets) {
        return true;
    }
    match accept {
        SpacingChoice::Equal => false,
        SpacingChoice::OpposedPairs => planets.is_multiple_of(2) && s.is_multiple_of(2),
        SpacingChoice::Any => true,
    }
}

/// The planet positions the accepted spacing gives, or why none assembles.
pub fn positions(z_sun: u32, z_ring: u32, planets: u32, accept: SpacingChoice) -> Result<Positions, NoAssembly> {
    let s = z_sun + z_ring;
    if planets == 0 || s < planets {
        let p = Positions::from_slots(vec![0], s.max(1), Spacing::Equal);
        return Err(NoAssembly { nearest: p, reason: format!("{planets} planets on {s} assembly positions") });
    }
    if equal_assembles(z_sun, z_ring, planets) {
        let slots = (0..planets).map(|k| k * (s / planets)).collect();
        return Ok(Positions::from_slots(slots, s, Spacing::Equal));
    }
    let near = nearest(s, planets);
    // Opposed pairs: the first half at the positions nearest to equal spacing, the second half
    // at those plus S/2 (a position only when S is even).
    let pairs = (planets.is_multiple_of(2) && s.is_multiple_of(2)).then(|| {
        let half: Vec<u32> = near[..(planets / 2) as usize].to_vec();
        let mut v = half.clone();
        v.extend(half.iter().map(|n| n + s / 2));
        v
    });
    let opposed = |v: &[u32]| {
        s.is_multiple_of(2) && planets.is_multiple_of(2) && {
            let h = (planets / 2) as usize;
            (0..h).all(|k| v[k + h] == v[k] + s / 2)
        }
    };
    let why_equal = format!("(z_sun + z_ring)/N = {s}/{planets} is not whole");
    match accept {
        SpacingChoice::Equal => Err(NoAssembly {
            nearest: Positions::from_slots(
                near.clone(),
                s,
                if opposed(&near) { Spacing::OpposedPairs } else { Spacing::Unequal },
            ),
            reason: why_equal,
        }),
        SpacingChoice::OpposedPairs => match pairs {
            Some(v) => Ok(Positions::from_slots(v, s, Spacing::OpposedPairs)),
            None => Err(NoAssembly {
                nearest: Positions::from_slots(near, s, Spacing::Unequal),
                reason: if planets.is_multiple_of(2) {
                    format!("{why_equal}, and opposed pairs need z_sun + z_ring = {s} even")
                } else {
                    format!("{why_equal}, and opposed pairs need an even number of planets")
                },
            }),
        },
        SpacingChoice::Any => {
            let kind = if opposed(&near) { Spacing::OpposedPairs } else { Spacing::Unequal };
            Ok(Positions::from_slots(near, s, kind))
        }
    }
}

/// A phasing class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhasingClass {
    /// Every planet's mesh at the same phase.
    InPhase,
    /// Half the planets at phase 0, half at 1/2 of a mesh cycle.
    CounterPhase,
    /// The phases step evenly through q ≥ 3 values j/q, each held by N/q planets.
    Sequential,
    /// Any other pattern.
    Mixed,
}

impl PhasingClass {
    /// A label.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::InPhase => "in phase",
            Self::CounterPhase => "counter-phase",
            Self::Sequential => "sequential",
            Self::Mixed => "mixed",
        }
    }
}

/// One planet's meshes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanetPhase {
    /// 1 for the first.
    pub planet: u32,
    /// θ_k.
    pub angle_deg: f64,
    /// frac(z_sun θ_k / 2π), of a sun tooth pitch.
    pub sun_mesh_phase: f64,
    /// frac(z_ring θ_k / 2π), of a ring tooth pitch.
    pub ring_mesh_phase: f64,
    /// frac(z_sun θ_k / 2π): the sun mesh's lag behind planet 1, of a mesh period.
    pub sun_mesh_lag: f64,
    /// frac(−z_ring θ_k / 2π): the ring mesh's lag behind planet 1, of a mesh period.
    pub ring_mesh_lag: f64,
}

/// The phasing of a stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phasing {
    /// The class of the stage: the sun mesh's and the ring mesh's when they agree, else mixed.
    pub class: PhasingClass,
    /// The sun meshes' class.
    pub sun_class: PhasingClass,
    /// The ring meshes' class.
    pub ring_class: PhasingClass,
    /// q of the phases j/q (1 in phase, 2 counter-phase, ≥ 3 sequential; None mixed).
    pub steps: Option<u32>,
    /// Each planet.
    pub planets: Vec<PlanetPhase>,
    /// The planets in the order their sun meshes pass the same point of the mesh cycle
    /// (sun turning counter-clockwise relative to the carrier; reversed for the other sense).
    pub sun_order: Vec<u32>,
    /// The same for the ring meshes.
    pub ring_order: Vec<u32>,
    /// |Σ_k exp(2πi lag_k)| / N of the sun mesh: 1 when the planets' mesh excitation adds up
    /// in the stage's rotation, 0 when it cancels (Parker and Lin 2004).
    pub rotational_excitation: f64,
    /// max over ± of |Σ_k exp(i(2π lag_k ± θ_k))| / N: the same for the translation of the
    /// central members.
    pub translational_excitation: f64,
}

/// The class of phases p_k / s (numerators in 0..s), and its step count q.
fn classify(p: &[u64], s: u64) -> (PhasingClass, Option<u32>) {
    let n = p.len() as u64;
    if n == 0 {
        return (PhasingClass::InPhase, Some(1));
    }
    for q in (1..=n).filter(|q| n.is_multiple_of(*q)) {
        // Every phase a multiple of 1/q (p q ≡ 0 mod s), each of the q values held N/q times.
        if p.iter().all(|x| (x * q).is_multiple_of(s)) {
            let mut counts = vec![0u64; q as usize];
            for x in p {
                counts[(x * q / s) as usize] += 1;
            }
            if counts.iter().all(|c| *c == n / q) {
                let class = match q {
                    1 => PhasingClass::InPhase,
                    2 => PhasingClass::CounterPhase,
                    _ => PhasingClass::Sequential,
                };
                return (class, Some(q as u32));
            }
        }
    }
    (PhasingClass::Mixed, None)
}

fn order(lags: &[u64]) -> Vec<u32> {
    let mut idx: Vec<u32> = (1..=lags.len() as u32).collect();
    idx.sort_by_key(|k| lags[(*k - 1) as usize]);
    idx
}

/// The phasing of planets at `positions` (from [`positions`] or its nearest fallback).
pub fn phasing(z_sun: u32, z_ring: u32, pos: &Positions) -> Phasing {
    let s = u64::from(pos.slot_count.max(1));
    let (zs, zr) = (u64::from(z_sun), u64::from(z_ring));
    let sun_p: Vec<u64> = pos.slots.iter().map(|n| zs * u64::from(*n) % s).collect();
    let ring_p: Vec<u64> = pos.slots.iter().map(|n| zr * u64::from(*n) % s).collect();
    let ring_lag: Vec<u64> = ring_p.iter().map(|x| (s - x) % s).collect();
    let (sun_class, steps) = classify(&sun_p, s);
    let (ring_class, ring_steps) = classify(&ring_lag, s);
    let class = if sun_class == ring_class && steps == ring_steps { sun_class } else { PhasingClass::Mixed };
    let fr = |x: u64| x as f64 / s as f64;
    let planets = pos
        .slots
        .iter()
        .enumerate()
        .map(|(k, _)| PlanetPhase {
            planet: k as u32 + 1,
            angle_deg: pos.angles_deg[k],
            sun_mesh_phase: fr(sun_p[k]),
            ring_mesh_phase: fr(ring_p[k]),
            sun_mesh_lag: fr(sun_p[k]),
            ring_mesh_lag: fr(ring_lag[k]),
        })
        .collect::<Vec<_>>();
    let n = planets.len().max(1) as f64;
    let tau = std::f64::consts::TAU;
    let resultant = |f: &dyn Fn(&PlanetPhase) -> f64| {
        let (x, y) = planets.iter().fold((0.0, 0.0), |(x, y), p| (x + f(p).cos(), y + f(p).sin()));
        let r = (x * x + y * y).sqrt() / n;
        if r < 1e-12 { 0.0 } else { r }
    };
    let rot = resultant(&|p| tau * p.sun_mesh_lag);
    let tr_plus = resultant(&|p| tau * p.sun_mesh_lag + p.angle_deg.to_radians());
    let tr_minus = resultant(&|p| tau * p.sun_mesh_lag - p.angle_deg.to_radians());
    Phasing {
        class,
        sun_class,
        ring_class,
        steps: if class == PhasingClass::Mixed { None } else { steps },
        sun_order: order(&sun_p),
        ring_order: order(&ring_lag),
        planets,
        rotational_excitation: rot,
        translational_excitation: tr_plus.max(tr_minus),
    }
}

impl Phasing {
    /// One line: the class, the phases per planet and the order of excitation.
    pub(crate) fn describe(&self) -> String {
        let list = |f: &dyn Fn(&PlanetPhase) -> f64| {
            self.planets.iter().map(|p| format!("{:.3}", f(p))).collect::<Vec<_>>().join(", ")
        };
        let ord = |v: &[u32]| v.iter().map(u32::to_string).collect::<Vec<_>>().join(" → ");
        let what = match (self.class, self.steps) {
            (PhasingClass::InPhase, _) => "every planet's meshes at the same phase".to_string(),
            (PhasingClass::CounterPhase, _) => "half the planets half a mesh cycle from the other half".to_string(),
            (PhasingClass::Sequential, Some(q)) => {
                format!("the planets' mesh phases step through the {q} values j/{q} of a mesh cycle")
            }
            _ => "the planets' mesh phases follow no even pattern".to_string(),
        };
        format!(
            "{}: {what}; planets at {} deg; sun-mesh phase {}, ring-mesh phase {} (of a tooth pitch, counter-clockwise); excitation order sun {}, ring {}",
            self.class.as_str(),
            list(&|p| p.angle_deg),
            list(&|p| p.sun_mesh_phase),
            list(&|p| p.ring_mesh_phase),
            ord(&self.sun_order),
            ord(&self.ring_order),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn assembles_is_whether_positions_places_the_planets() {
        // Against `positions` itself (the named source), over every sun up to 60 and rings up to
        // 200 in steps of 7, 0 to 8 planets and each accepted spacing: equal spacing whole or not, opposed
        // pairs of odd and even sums, sums below the planets.
        let mut seen = [0usize; 2];
        for accept in [SpacingChoice::Equal, SpacingChoice::OpposedPairs, SpacingChoice::Any] {
            for zs in 1..=60 {
                for zr in (zs..=200).step_by(7) {
                    for n in 0..=8 {
                        let placed = positions(zs, zr, n, accept).is_ok();
                        assert_eq!(assembles(zs, zr, n, accept), placed, "{zs}/{zr}, {n} planets, {accept:?}");
                        seen[usize::from(placed)] += 1;
                    }
                }
            }
        }
        assert!(seen[0] > 1000 && seen[1] > 1000, "{seen:?}");
    }

    fn check(ph: &Phasing, angles: &[f64], sun: &[f64], ring: &[f64]) {
        assert_eq!(ph.planets.len(), angles.len());
        for (k, p) in ph.planets.iter().enumerate() {
            assert_abs_diff_eq!(p.angle_deg, angles[k], epsilon = 5e-4);
            assert_abs_diff_eq!(p.sun_mesh_phase, sun[k], epsilon = 5e-4);
            assert_abs_diff_eq!(p.ring_mesh_phase, ring[k], epsilon = 5e-4);
        }
    }

    #[test]
    fn four_planets_sun_mod_four_two_is_counter_phase() {
        // 14/14/42, 4 planets: S = 56, 56/4 = 14 whole: θ = 0, 90, 180, 270°.
        // Sun: 14 θ/360 = 0, 3.5, 7, 10.5 → 0, 0.5, 0, 0.5. Ring: 42 θ/360 = 0, 10.5, 21, 31.5
        // → 0, 0.5, 0, 0.5. Two pairs of planets in opposite phase: counter-phase (q = 2).
        let pos = positions(14, 42, 4, SpacingChoice::Equal).unwrap();
        assert_eq!(pos.spacing, Spacing::Equal);
        let ph = phasing(14, 42, &pos);
        check(&ph, &[0.0, 90.0, 180.0, 270.0], &[0.0, 0.5, 0.0, 0.5], &[0.0, 0.5, 0.0, 0.5]);
        assert_eq!(ph.class, PhasingClass::CounterPhase);
        assert_eq!(ph.steps, Some(2));
        // Σ exp(iπk) = 1 − 1 + 1 − 1 = 0; Σ exp(i(πk ± πk/2)) = Σ (∓i)^k... = 0: both cancel.
        assert_abs_diff_eq!(ph.rotational_excitation, 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(ph.translational_excitation, 0.0, epsilon = 1e-12);
        // 50/50/150 likewise: 200/4 = 50, 50 · 50/200 = 12.5 → 0.5 at planet 2.
        let ph = phasing(50, 150, &positions(50, 150, 4, SpacingChoice::Equal).unwrap());
        assert_eq!(ph.class, PhasingClass::CounterPhase);
    }

    #[test]
    fn unequal_52_49_150_is_mixed() {
        // 52 + 150 = 202; 202/4 = 50.5 not whole: equal spacing does not assemble.
        assert!(positions(52, 150, 4, SpacingChoice::Equal).is_err());
        // Opposed pairs: n = round(50.5) = 51 (half up), then 0 + 101, 51 + 101 = 152.
        // θ_2 = 51 · 360/202 = 90.891°, θ_3 = 180°, θ_4 = 152 · 360/202 = 270.891°.
        let pos = positions(52, 150, 4, SpacingChoice::OpposedPairs).unwrap();
        assert_eq!(pos.spacing, Spacing::OpposedPairs);
        assert_eq!(pos.slots, vec![0, 51, 101, 152]);
        assert_abs_diff_eq!(pos.radial_imbalance, 0.0, epsilon = 1e-12);
        // Smallest gap: 270.891 − 180 = 90.891 and 360 − 270.891 = 89.109°.
        assert_abs_diff_eq!(pos.min_gap_deg, 89.109, epsilon = 5e-4);
        let ph = phasing(52, 150, &pos);
        // Sun: 52 · 51/202 = 13.1287 → 0.129; 52 · 101/202 = 26 → 0; 52 · 152/202 = 39.1287
        // → 0.129. Ring: 150 · 51/202 = 37.8713 → 0.871 (planet 2 is 0.871 of a ring-mesh
        // cycle off planet 1); 150 · 101/202 = 75 → 0; 150 · 152/202 = 112.8713 → 0.871.
        check(&ph, &[0.0, 90.891, 180.0, 270.891], &[0.0, 0.1287, 0.0, 0.1287], &[0.0, 0.8713, 0.0, 0.8713]);
        assert_eq!(ph.class, PhasingClass::Mixed);
        // Lags: sun 0, 0.129, 0, 0.129; ring frac(−0.871) = 0.129: the same, as for every
        // assembling position. Order: planets 1, 3 (lag 0), then 2, 4.
        for p in &ph.planets {
            assert_abs_diff_eq!(p.sun_mesh_lag, p.ring_mesh_lag, epsilon = 1e-12);
        }
        assert_eq!(ph.sun_order, vec![1, 3, 2, 4]);
        assert_eq!(ph.ring_order, vec![1, 3, 2, 4]);
        // "any" spacing gives the same positions here (round(151.5) = 152 = 51 + 101).
        assert_eq!(positions(52, 150, 4, SpacingChoice::Any).unwrap().slots, vec![0, 51, 101, 152]);
    }

    #[test]
    fn three_planets_sun_multiple_of_three_in_phase() {
        // 21/43/108: S = 129, 129/3 = 43: θ = 0, 120, 240°. Sun: 21/3 = 7 → 0, 0, 0;
        // ring: 108/3 = 36 → 0, 0, 0. In phase: Σ exp(0) = 3, rotational excitation 1;
        // translational: Σ exp(±iθ_k) = 0.
        let pos = positions(21, 108, 3, SpacingChoice::Equal).unwrap();
        let ph = phasing(21, 108, &pos);
        check(&ph, &[0.0, 120.0, 240.0], &[0.0; 3], &[0.0; 3]);
        assert_eq!(ph.class, PhasingClass::InPhase);
        assert_abs_diff_eq!(ph.rotational_excitation, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(ph.translational_excitation, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn the_papers_17_37_91_is_sequential() {
        // S = 108, 108/3 = 36: θ = 0, 120, 240°. Sun: 17 · 1/3 = 5.667 → 0.667, 17 · 2/3
        // = 11.333 → 0.333. Ring: 91/3 = 30.333 → 0.333, 182/3 = 60.667 → 0.667. Phases
        // 0, 2/3, 1/3: sequential with q = 3.
        let pos = positions(17, 91, 3, SpacingChoice::Equal).unwrap();
        let ph = phasing(17, 91, &pos);
        check(&ph, &[0.0, 120.0, 240.0], &[0.0, 2.0 / 3.0, 1.0 / 3.0], &[0.0, 1.0 / 3.0, 2.0 / 3.0]);
        assert_eq!(ph.class, PhasingClass::Sequential);
        assert_eq!(ph.steps, Some(3));
        // Lags 0, 2/3, 1/3 (sun) and frac(−1/3) = 2/3, frac(−2/3) = 1/3 (ring): planet 1, then
        // 3, then 2: the excitation travels clockwise, against the sun's relative rotation.
        assert_eq!(ph.sun_order, vec![1, 3, 2]);
        assert_eq!(ph.ring_order, vec![1, 3, 2]);
        // Rotation cancels (Σ exp(2πi k 2/3) = 0); translation with the − sign:
        // 2π · 2k/3 − 2πk/3 = 2πk/3 → cancels; with +: 2πk → |Σ| = 3: excited, 1.
        assert_abs_diff_eq!(ph.rotational_excitation, 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(ph.translational_excitation, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn unequal_spacing_that_is_not_in_pairs() {
        // 17/91 with 5 planets: S = 108, 108/5 = 21.6. Nearest positions round(21.6 k):
        // 0, 22 (21.6), 43 (43.2), 65 (64.8), 86 (86.4): θ = 0, 73.333, 143.333, 216.667,
        // 286.667°. Opposed pairs need an even number of planets.
        assert!(positions(17, 91, 5, SpacingChoice::OpposedPairs).is_err());
        let pos = positions(17, 91, 5, SpacingChoice::Any).unwrap();
        assert_eq!(pos.slots, vec![0, 22, 43, 65, 86]);
        assert_eq!(pos.spacing, Spacing::Unequal);
        // Smallest gap 143.333 − 73.333 = 70° (n 22 → 43: 21 · 360/108).
        assert_abs_diff_eq!(pos.min_gap_deg, 70.0, epsilon = 1e-9);
        let ph = phasing(17, 91, &pos);
        // Sun: 17 n mod 108 = 0, 374 − 324 = 50, 731 − 648 = 83, 1105 − 1080 = 25,
        // 1462 − 1404 = 58 → 0, 0.463, 0.769, 0.231, 0.537: no even pattern, mixed.
        let sun: Vec<f64> = [0.0, 50.0, 83.0, 25.0, 58.0].iter().map(|x| x / 108.0).collect();
        let ring: Vec<f64> = [0.0, 58.0, 25.0, 83.0, 50.0].iter().map(|x| x / 108.0).collect();
        check(&ph, &pos.angles_deg.clone(), &sun, &ring);
        assert_eq!(ph.class, PhasingClass::Mixed);
        assert_eq!(ph.sun_order, vec![1, 4, 2, 5, 3]);
        assert!(pos.radial_imbalance > 0.0);
    }

    #[test]
    fn sequential_four_planets_and_six_planets_in_three_steps() {
        // 13/?/59 (S = 72, 72/4 = 18): sun 13 · 18 k/72 = 3.25 k → 0, 0.25, 0.5, 0.75: q = 4.
        let ph = phasing(13, 59, &positions(13, 59, 4, SpacingChoice::Equal).unwrap());
        assert_eq!((ph.class, ph.steps), (PhasingClass::Sequential, Some(4)));
        assert_eq!(ph.sun_order, vec![1, 2, 3, 4]);
        // 20/?/88 with 6 planets (S = 108, 18 each): sun 20 · 18 k/108 = 3.333 k → 0, 1/3,
        // 2/3, 0, 1/3, 2/3: each of three values held by two planets: sequential, q = 3.
        let ph = phasing(20, 88, &positions(20, 88, 6, SpacingChoice::Equal).unwrap());
        assert_eq!((ph.class, ph.steps), (PhasingClass::Sequential, Some(3)));
    }

    #[test]
    fn more_planets_than_assembly_positions_is_refused_whatever_the_spacing() {
        // z_sun + z_ring = 4 + 7 = 11 positions around the carrier: 12 planets cannot be placed.
        for accept in [SpacingChoice::Equal, SpacingChoice::OpposedPairs, SpacingChoice::Any] {
            let err = positions(4, 7, 12, accept).unwrap_err();
            assert_eq!(err.reason, "12 planets on 11 assembly positions");
        }
    }

    fn gcd(a: u32, b: u32) -> u32 {
        if b == 0 { a } else { gcd(b, a % b) }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// At every assembling position the sun- and ring-mesh lags agree (z_sun n + z_ring n
        /// is a multiple of z_sun + z_ring), and equal spacing's class follows from
        /// q = N / gcd(z_sun, N): phases k z_sun / N take the q values j/q, N/q times each.
        #[test]
        fn lags_agree_and_equal_spacing_classes_follow_z_sun_mod_n(
            zs in 3u32..200, extra in 3u32..400, n in 1u32..=12
        ) {
            let zr = zs + extra;
            // More planets than assembly positions cannot assemble at all: `positions` refuses
            // them (tested on its own below); the property is about sets that do assemble.
            proptest::prop_assume!(zs + zr >= n);
            let pos = positions(zs, zr, n, SpacingChoice::Any).unwrap();
            let ph = phasing(zs, zr, &pos);
            for p in &ph.planets {
                proptest::prop_assert!((p.sun_mesh_lag - p.ring_mesh_lag).abs() < 1e-12);
                proptest::prop_assert!((0.0..1.0).contains(&p.sun_mesh_phase));
                proptest::prop_assert!((0.0..1.0).contains(&p.ring_mesh_phase));
            }
            proptest::prop_assert!(ph.rotational_excitation.is_finite() && ph.translational_excitation.is_finite());
            if pos.spacing == Spacing::Equal {
                let q = n / gcd(zs, n);
                let want = match q {
                    1 => PhasingClass::InPhase,
                    2 => PhasingClass::CounterPhase,
                    _ => PhasingClass::Sequential,
                };
                proptest::prop_assert_eq!(ph.class, want);
                proptest::prop_assert_eq!(ph.steps, Some(q));
            }
            let gaps: f64 = pos.min_gap_deg * f64::from(n);
            proptest::prop_assert!(gaps <= 360.0 + 1e-9);
        }
    }
}
