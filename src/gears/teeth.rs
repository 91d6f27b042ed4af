//! NGW tooth-count selection and the sized stage: every (z_sun, z_planet, z_ring, planets) near
//! the target ratio, each sized by Eq. (8) (or given a module: fixed, or derived from a target
//! ring diameter), built (ISO 21771) and judged, ranked by the objective the design or the user
//! picks (`gears::ranking`). The search streams: it keeps the best [`KEPT_CANDIDATES`] and
//! counts the rest, with the condition each failed first.

use serde::Serialize;

use crate::design::{Design, MAX_SEARCH_CANDIDATES, RingDiameterKind, SearchObjective, Teeth};
use crate::error::SizingError;
use crate::gears::ranking::{self, Gate, Rater, Score, StrengthMargin};
use crate::gears::sizing::{self, Sizing, SizingInputs};
use crate::gears::stage::{self, ConditionKind, FaceWidths, GearSet};

/// The torque the sun must carry and the load case that sets it.
#[derive(Debug, Clone, Serialize)]
pub struct SunLoad {
    /// Largest sun torque over all load cases and both sides.
    pub torque_nm: f64,
    /// The load case that sets it.
    pub load_case: String,
    /// Why it governs.
    pub reason: String,
}

/// One tooth-count candidate.
#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    /// Tooth counts.
    pub teeth: Teeth,
    /// Number of planets.
    pub planets: u32,
    /// i = 1 + z_ring / z_sun.
    pub ratio: f64,
    /// (i / target − 1) · 100.
    pub ratio_error_pct: f64,
    /// Eq. (8) for this candidate (None when it could not be evaluated).
    pub sizing: Option<Sizing>,
    /// The built stage (None when it could not be built; see `reason`).
    pub gear_set: Option<GearSet>,
    /// Whether every condition holds.
    pub feasible: bool,
    /// The first failing condition, or why the stage could not be built.
    pub reason: String,
    /// The score it is ranked by, with its terms (None when the stage was not built, or for
    /// `strength` when it fails a condition and is not rated).
    pub score: Option<Score>,
    /// min S_H/S_Hmin and min S_F/S_Fmin of the check's own ISO 6336 rating of this set over
    /// every load case and side (sets that meet every condition, when the search had the
    /// rating at hand): the strength gate of the ranking.
    pub strength: Option<StrengthMargin>,
    /// Whether the set was rated (a rated set without margins could not be evaluated and
    /// ranks as one that misses them).
    #[serde(skip)]
    pub rated: bool,
}

impl Candidate {
    /// Whether the rating meets both minimum safeties: None when the set was not rated.
    pub fn strength_ok(&self) -> Option<bool> {
        self.rated.then(|| self.strength.is_some_and(|m| m.contact >= 1.0 && m.bending >= 1.0))
    }
}

/// The module derived from a target ring diameter: every length of the stage scales with m_n
/// when β and the profile shifts do not depend on it (no centre distance is given with a
/// target), so m_n = D_target / D(m_n = 1) for the reference diameter d = z m_n / cos β or the
/// root diameter |d_f| = |d| + 2 m_n (h_fP* + x_ring) (ISO 21771 Eq. (25), internal sign).
pub(crate) fn module_for_ring_diameter(d: &Design, t: Teeth, planets: u32) -> Result<Option<f64>, SizingError> {
    let p = &d.planetary;
    let Some(target) = p.ring_diameter_target else { return Ok(None) };
    let unit = FaceWidths { sun_mm: 1.0, planet_mm: 1.0, ring_mm: 1.0 };
    let g = stage::build(p, &d.basic_rack, t, planets, 1.0, unit)?;
    let per_module = match target.kind {
        RingDiameterKind::Reference => g.ring.reference_diameter_mm,
        RingDiameterKind::Root => g.ring.root_diameter_mm,
    };
    if !(per_module.is_finite() && per_module > 0.0) {
        return Err(SizingError::NoModuleForRingTarget { per_module_mm: per_module });
    }
    let m = target.diameter_mm / per_module;
    // The range planetary.normal_module_mm accepts.
    if !(m > 0.05 && m <= 100.0) {
        return Err(SizingError::RingTargetModuleOutOfRange { m_n_mm: m, target_mm: target.diameter_mm });
    }
    Ok(Some(m))
}

/// Sizes and builds one candidate. Y_Fa1, φ_d and (with a given centre distance) the helix
/// angle depend on the module, so Eq. (8) is evaluated at each series module in turn: the
/// chosen module is the smallest whose own geometry builds and satisfies m >= m_calc(m).
pub(crate) fn evaluate(
    d: &Design,
    t: Teeth,
    planets: u32,
    sun: &SunLoad,
) -> Result<(Option<Sizing>, GearSet), SizingError> {
    let p = &d.planetary;
    let fixed = fixed_module(d, t, planets)?;
    let one = fixed.map(|f| [(f.0, f.1)]);
    let trial: &[(f64, &str)] = match &one {
        Some(m) => m,
        None => sizing::series(p.module_series),
    };
    let mut skipped: Vec<String> = Vec::new();
    for &(m, _) in trial {
        let (beta, d_sun) = match stage::probe(p, t, m) {
            Ok(x) => x,
            Err(e) => {
                skipped.push(format!("m_n = {m} mm: {e}"));
                continue;
            }
        };
        let z_v = f64::from(t.sun) / beta.to_radians().cos().powi(3);
        let (y_fa1, phi_d) = match sizing::derived_values(&d.module_sizing, z_v, p.face_width_sun_mm, d_sun) {
            Ok(f) => f,
            Err(e) if fixed.is_some() => {
                // The module is the design's: the geometry stands without Eq. (8).
                let mut set = stage::build(p, &d.basic_rack, t, planets, m, face_widths(p, 0.8 * d_sun))?;
                set.notes.push(format!("Eq. (8) not evaluated: {e}"));
                return Ok((None, set));
            }
            Err(e) => return Err(e),
        };
        let inputs = sizing_inputs(d, t, planets, sun, y_fa1, phi_d);
        let calc = sizing::eq8(&inputs);
        if fixed.is_none() && m < calc * (1.0 - 1e-12) {
            continue;
        }
        let s = sizing::size(inputs, p.module_series, Some(m)).ok_or(SizingError::Eq8NotEvaluated)?;
        let s = Sizing { chosen_from: fixed.map_or_else(|| series_name(p, m), |f| f.1), ..s };
        // The face width not given is φ_d d_sun.
        let mut set = stage::build(p, &d.basic_rack, t, planets, m, face_widths(p, phi_d * d_sun))?;
        if let Some((m_fixed, from)) = fixed
            && m_fixed < calc
        {
            set.notes.push(format!("m_n = {m_fixed:.4} mm ({from}) is below Eq. (8)'s {calc:.3} mm"));
        }
        if !skipped.is_empty() {
            set.notes.push(format!("smaller modules meeting Eq. (8) could not be built: {}", skipped.join("; ")));
        }
        return Ok((Some(s), set));
    }
    Err(no_module_builds(&skipped))
}

/// The module the design fixes (planetary.normal_module_mm, else from the ring diameter
/// target), with where it comes from; None when Eq. (8) chooses it from the series.
fn fixed_module(d: &Design, t: Teeth, planets: u32) -> Result<Option<(f64, &'static str)>, SizingError> {
    Ok(match (d.planetary.normal_module_mm, module_for_ring_diameter(d, t, planets)?) {
        (Some(m), _) => Some((m, "fixed by the design")),
        (None, Some(m)) => Some((m, "from planetary.ring_diameter_target_mm")),
        (None, None) => None,
    })
}

/// The stage's face widths: each as the design gives it, else `default_mm`.
fn face_widths(p: &crate::design::PlanetarySpec, default_mm: f64) -> FaceWidths {
    FaceWidths {
        sun_mm: p.face_width_sun_mm.unwrap_or(default_mm),
        planet_mm: p.face_width_planet_mm.unwrap_or(default_mm),
        ring_mm: p.face_width_ring_mm.unwrap_or(default_mm),
    }
}

/// The inputs of the paper's Eq. (8) for `t` with `planets` sharing the sun's torque, at
/// Y_Fa1 and φ_d of the module tried.
fn sizing_inputs(d: &Design, t: Teeth, planets: u32, sun: &SunLoad, y_fa1: f64, phi_d: f64) -> SizingInputs {
    let ms = &d.module_sizing;
    SizingInputs {
        torque_per_planet_nm: sun.torque_nm / f64::from(planets),
        k_m: ms.k_m,
        application_factor: ms.application_factor,
        k_f_sigma: ms.k_f_sigma,
        k_fp: ms.k_fp,
        y_fa1,
        phi_d,
        z_sun: t.sun,
        sigma_flim_mpa: ms.sigma_flim_mpa,
    }
}

/// Why no module was chosen: the modules that could not be built (`skipped`, smallest first),
/// or none in the series meeting Eq. (8).
fn no_module_builds(skipped: &[String]) -> SizingError {
    match (skipped.first(), skipped.last()) {
        (Some(first), Some(last)) if skipped.len() > 1 => {
            SizingError::NoSeriesModuleBuilds { first: first.clone(), last: last.clone() }
        }
        (Some(only), _) => SizingError::OnlyModuleFails { only: only.clone() },
        _ => SizingError::BeyondSeries,
    }
}

fn series_name(p: &crate::design::PlanetarySpec, m: f64) -> &'static str {
    sizing::series(p.module_series).iter().find(|s| (s.0 - m).abs() < 1e-12).map_or("series I", |s| s.1)
}

/// How many ranked candidates a search keeps (the best by its ranking); the rest are counted,
/// not kept, so a search's memory does not grow with its size.
pub const KEPT_CANDIDATES: usize = 200;

/// A ranked search: the best [`KEPT_CANDIDATES`] and the counts of all evaluated.
#[derive(Debug, Clone, Default)]
pub struct Ranked {
    /// The best candidates, ranked.
    pub kept: Vec<Candidate>,
    /// How many were evaluated.
    pub total: usize,
    /// How many of those meet every condition.
    pub feasible: usize,
    /// How many of the feasible ones were rated and miss a minimum safety.
    pub weak: usize,
    /// Of those that do not: the condition each fails first, with how many, most first.
    pub first_failures: Vec<(ConditionKind, usize)>,
    /// Conditions that are the only one a candidate fails, with how many: what fixing that
    /// one condition would gain, most first.
    pub sole_failures: Vec<(ConditionKind, usize)>,
}

/// A tooth-count set of the search, known before it is sized or built.
#[derive(Debug, Clone, Copy)]
struct Slot {
    teeth: Teeth,
    planets: u32,
    ratio_error_pct: f64,
}

/// Every tooth-count set of the search in its enumeration order: for each number of planets and
/// z_sun, every z_ring in the ratio band with z_ring >= z_sun + 6, and z_planet = (z_ring −
/// z_sun)/2 or both neighbours when that is not whole.
fn slots(d: &Design, planets: std::ops::RangeInclusive<u32>) -> Vec<Slot> {
    let p = &d.planetary;
    let i = p.target_ratio;
    let tol = p.ratio_tolerance_pct / 100.0;
    let counts = planets.end().saturating_sub(*planets.start()) + 1;
    let size = p.search_size_at(p.ratio_tolerance_pct, counts).min(MAX_SEARCH_CANDIDATES);
    let mut out = Vec::with_capacity(size as usize);
    for n in planets {
        for zs in p.min_sun_teeth..=p.max_sun_teeth {
            let zsf = f64::from(zs);
            let (lo, hi) = ring_band(zs, i, tol);
            for zr in lo..=hi {
                let diff = zr - zs;
                // The ratio is the ring's and the sun's: once for both planets of an odd difference.
                let ratio = 1.0 + f64::from(zr) / zsf;
                let ratio_error_pct = (ratio / i - 1.0) * 100.0;
                let mut push = |zp: u32| {
                    if zp >= 3 {
                        out.push(Slot { teeth: Teeth { sun: zs, planet: zp, ring: zr }, planets: n, ratio_error_pct });
                    }
                };
                if diff % 2 == 0 {
                    push(diff / 2);
                } else {
                    push((diff - 1) / 2);
                    push(diff.div_ceil(2));
                }
            }
        }
    }
    out
}

/// The ring counts of z_sun's band for a target ratio `i` and tolerance `tol` (a fraction):
/// from ⌈z_sun (i (1 − tol) − 1)⌉, at least z_sun + 6, to ⌊z_sun (i (1 + tol) − 1)⌋ (none when
/// the first is above the last). `(x.ceil().max(m) as u32, x.floor() as u32)` for every `x`,
/// without the library calls `ceil` and `floor` are on a target without SSE4.1 (about 25
/// instructions each, twice a sun in every search: issue 14): a cast to u32 truncates
/// towards zero and saturates, so it is the floor's cast at and above zero, and 0 below zero
/// and for NaN, as the floor's cast is.
fn ring_band(zs: u32, i: f64, tol: f64) -> (u32, u32) {
    let zsf = f64::from(zs);
    let (below, above) = (zsf * (i * (1.0 - tol) - 1.0), zsf * (i * (1.0 + tol) - 1.0));
    let t = below as u32;
    // ⌈x⌉ is the truncation, or one more when x is above it (saturating as the cast of ⌈x⌉).
    let ceil = if f64::from(t) < below { t.saturating_add(1) } else { t };
    (ceil.max(zs + 6), above as u32)
}

/// Values equal to 1e-9 are ties: a ring diameter of 300 mm met exactly by every set of a
/// target (or a ratio error of 0) must fall to the next key, not to rounding noise.
fn q(x: f64) -> f64 {
    // `round` without its library call, bit for bit.
    if x.abs() < 1e12 { crate::gears::tolerances::round_half_away(x * 1e9) } else { x }
}

/// A candidate's place in the ranking, as a small copyable key: the search sorts these (and
/// indices), never the candidate records.
#[derive(Debug, Clone, Copy)]
struct RankKey {
    feasible: bool,
    /// The ISO 6336 rating was run and misses S_Hmin or S_Fmin (or could not be evaluated).
    weak: bool,
    score: f64,
    ratio_error: f64,
    /// −min(S_H/S_Hmin, S_F/S_Fmin) of the rating, 0 when not rated.
    strength: f64,
    ring_d: f64,
    sun: u32,
    planets: u32,
    /// The enumeration order: equal keys keep it (as a stable sort would).
    seq: usize,
}

impl RankKey {
    fn of(c: &Candidate, seq: usize) -> Self {
        RankKey {
            feasible: c.feasible,
            weak: c.feasible && c.strength_ok() == Some(false),
            score: q(score_value(c)),
            ratio_error: q(c.ratio_error_pct.abs()),
            strength: q(c.strength.map_or(0.0, |m| -m.contact.min(m.bending))),
            ring_d: q(ring_d(c)),
            sun: c.teeth.sun,
            planets: c.planets,
            seq,
        }
    }

    /// Feasible first; of those, the sets whose rating meets the minimum safeties; then the
    /// objective's score, |ratio error|, the strength margin (larger first), the ring diameter,
    /// fewer sun teeth, fewer planets.
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.feasible
            .cmp(&self.feasible)
            .then(self.weak.cmp(&o.weak))
            .then(self.score.total_cmp(&o.score))
            .then(self.ratio_error.total_cmp(&o.ratio_error))
            .then(self.strength.total_cmp(&o.strength))
            .then(self.ring_d.total_cmp(&o.ring_d))
            .then(self.sun.cmp(&o.sun))
            .then(self.planets.cmp(&o.planets))
            .then(self.seq.cmp(&o.seq))
    }
}

/// Every candidate within the ratio tolerance for planets in `planets`, ranked: feasible ones
/// first, then by the design's objective (`gears::ranking`; `strength` by the stage ratings the
/// pipeline passes in), |ratio error|, ring diameter and sun teeth. Only the best
/// [`KEPT_CANDIDATES`] are kept: the list is ranked and cut whenever it doubles that (ranked by
/// a total order that ends in the enumeration order, so the kept ones are those a ranking of
/// all would put first, in the same order).
pub fn candidates(d: &Design, planets: std::ops::RangeInclusive<u32>, sun: &SunLoad) -> Ranked {
    candidates_rated(d, planets, sun, None)
}

/// [`candidates`], with `rater` for the strength gate and the `strength` objective (it rates
/// only the candidates that meet every condition).
pub(crate) fn candidates_rated(
    d: &Design,
    planets: std::ops::RangeInclusive<u32>,
    sun: &SunLoad,
    rater: Option<Rater>,
) -> Ranked {
    let mut failures: std::collections::BTreeMap<ConditionKind, usize> = std::collections::BTreeMap::new();
    let mut sole: std::collections::BTreeMap<ConditionKind, usize> = std::collections::BTreeMap::new();
    let mut out = Ranked::default();
    let mut kept: Vec<(RankKey, Candidate)> = Vec::with_capacity(2 * KEPT_CANDIDATES);
    let mut order: Vec<usize> = Vec::with_capacity(2 * KEPT_CANDIDATES);
    // Ranks `kept` and cuts it to `KEPT_CANDIDATES`, moving each record once.
    let cut = |kept: &mut Vec<(RankKey, Candidate)>, order: &mut Vec<usize>| {
        order.clear();
        order.extend(0..kept.len());
        order.sort_unstable_by(|a, b| kept[*a].0.cmp(&kept[*b].0));
        order.truncate(KEPT_CANDIDATES);
        let mut slots: Vec<Option<(RankKey, Candidate)>> = kept.drain(..).map(Some).collect();
        kept.extend(order.iter().filter_map(|i| slots[*i].take()));
    };
    for (seq, s) in slots(d, planets).into_iter().enumerate() {
        let c = candidate_rated(d, s.teeth, s.planets, sun, rater);
        out.total += 1;
        out.feasible += usize::from(c.feasible);
        out.weak += usize::from(c.feasible && c.strength_ok() == Some(false));
        if !c.feasible {
            let name = c.gear_set.as_ref().and_then(|g| g.first_failure()).map_or(ConditionKind::NotBuilt, |f| f.kind);
            *failures.entry(name).or_insert(0) += 1;
            if let Some(g) = &c.gear_set {
                let mut failing = g.conditions.iter().filter(|k| !k.pass);
                if let (Some(only), None) = (failing.next(), failing.next()) {
                    *sole.entry(only.kind).or_insert(0) += 1;
                }
            }
        }
        kept.push((RankKey::of(&c, seq), c));
        if kept.len() >= 2 * KEPT_CANDIDATES {
            cut(&mut kept, &mut order);
        }
    }
    cut(&mut kept, &mut order);
    out.kept = kept.into_iter().map(|(_, c)| c).collect();
    let by_count = |m: std::collections::BTreeMap<ConditionKind, usize>| {
        let mut f: Vec<(ConditionKind, usize)> = m.into_iter().collect();
        f.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        f
    };
    out.first_failures = by_count(failures);
    out.sole_failures = by_count(sole);
    out
}

/// The objective's score of a feasible candidate; the ones that fail rank by ratio error alone
/// (a score is no reason to prefer one failing set to another).
fn score_value(c: &Candidate) -> f64 {
    if c.feasible { c.score.as_ref().map_or(f64::MAX, |s| s.value) } else { 0.0 }
}

fn ring_d(c: &Candidate) -> f64 {
    c.gear_set.as_ref().map_or(f64::MAX, |g| g.ring.reference_diameter_mm)
}

/// The score of a set known from its tooth counts alone, before it is built: for the objectives
/// whose score is (`ratio_error`, `hunting_tooth`), the search can evaluate candidates in
/// ranking order and stop at the first that meets every condition.
fn score_before_build(objective: SearchObjective, s: &Slot) -> Option<f64> {
    match objective {
        SearchObjective::RatioError => Some(s.ratio_error_pct.abs()),
        SearchObjective::HuntingTooth => {
            let (a, b) = ranking::common_factors(s.teeth);
            Some(f64::from(u8::from(a > 1) + u8::from(b > 1)))
        }
        SearchObjective::Size | SearchObjective::Strength | SearchObjective::Phasing => None,
    }
}

/// The tooth-count search of one design, for a sweep that keeps only the best set: its sets in
/// ranking order as far as the tooth counts decide it, each evaluated (sized, built and judged)
/// when first needed and kept for the next variant with the same search inputs
/// ([`READS`] and the sun torque). Only the strength gate's rating depends on the variant.
/// The ranking order is found as far as a search walks it (a heap of the sets' keys, popped in
/// order), not sorted whole: a search stops after a few groups. A set evaluated for an earlier
/// search that differs only in the ratio's target or tolerance is taken from this thread's
/// `Evaluations`, retargeted.
#[derive(Debug, Clone)]
pub struct Memo {
    /// The sets not ranked yet.
    pending: Pending,
    /// How many sets the search holds.
    count: usize,
    /// The sets ranked so far: enumeration index, set and group (score, |ratio error|), in
    /// ranking order; all of them, in enumeration order, when the objective is not known before
    /// the build.
    order: Vec<(usize, Slot, (f64, f64))>,
    /// What is known of each set, by enumeration index.
    evaluated: Vec<Eval>,
    /// The smallest module any set can get (for the concentricity pre-check), 0 when unknown.
    smallest_module_mm: f64,
    /// What this memo's last search kept for the next.
    last: Option<Last>,
}

/// The sets of a [`Memo`] not ranked yet.
#[derive(Debug, Clone)]
enum Pending {
    /// Every set in enumeration order and the keys (score, |ratio error|, enumeration index)
    /// of those not ranked yet: a heap, smallest first.
    Sets { slots: Vec<Slot>, heap: std::collections::BinaryHeap<std::cmp::Reverse<OrderKey>> },
    /// The ratio-error objective: each sun's sets below the target (walked down from it) and at
    /// or above it (walked up), each a run already in ranking order, merged by a heap of the
    /// runs' next keys ([`Runs`]).
    Runs(Runs),
}

/// The sets of the ratio-error objective as runs in ranking order, merged. For one number of
/// planets and z_sun, the ratio error ((1 + z_ring/z_sun)/i − 1)·100 is non-decreasing in
/// z_ring (each operation rounds monotonically), so |error| and its quantised key [`q`] are
/// non-decreasing walking down from the target below it and up from it at and above it; the
/// two planets of an odd difference share a key and follow each other in the enumeration. A
/// run walked down meets its enumeration indices in falling order, so it is in ranking order
/// only if its keys rise strictly: neighbouring rings' errors differ by about 100/(z_sun i) %,
/// above a key's step of 1e-9 % wherever z_sun i < 1e9 (beyond, the memo ranks every set by
/// [`Pending::Sets`]).
#[derive(Debug, Clone)]
struct Runs {
    /// Each run with its next set, enumeration index and key.
    runs: Vec<(Run, (Slot, usize, OrderKey))>,
    /// The next key of each run not walked to its end, with the run's index.
    heads: std::collections::BinaryHeap<std::cmp::Reverse<(OrderKey, usize)>>,
    target: f64,
}

/// One run of [`Runs`]: the sets of one number of planets and z_sun on one side of the target.
#[derive(Debug, Clone, Copy)]
struct Run {
    planets: u32,
    sun: u32,
    /// The enumeration index of the sun's first set, and its first z_ring.
    base: usize,
    lo: u32,
    /// The next z_ring, the last one (inclusive), and whether the run walks down.
    next: u32,
    last: u32,
    down: bool,
    /// Whether the next set is the second planet of an odd difference.
    second: bool,
}

impl Run {
    /// The run's next set, its enumeration index and its key.
    fn head(&self, target: f64) -> (Slot, usize, OrderKey) {
        let (zs, zr) = (self.sun, self.next);
        let diff = zr - zs;
        let odd = diff % 2 == 1;
        let planet = if self.second { diff.div_ceil(2) } else { (diff - u32::from(odd)) / 2 };
        // Sets before it in the sun's block: one per ring, two for each odd difference.
        let d_lo = self.lo - zs;
        let seq = self.base + (zr - self.lo) as usize + (diff / 2 - d_lo / 2) as usize + usize::from(self.second);
        // As `slots` computes it.
        let ratio = 1.0 + f64::from(zr) / f64::from(zs);
        let ratio_error_pct = (ratio / target - 1.0) * 100.0;
        let slot = Slot { teeth: Teeth { sun: zs, planet, ring: zr }, planets: self.planets, ratio_error_pct };
        let err = q(ratio_error_pct.abs());
        (slot, seq, OrderKey::new(err, err, seq))
    }

    /// Steps to the next set; false at the run's end.
    fn advance(&mut self) -> bool {
        if !self.second && (self.next - self.sun) % 2 == 1 {
            self.second = true;
            return true;
        }
        self.second = false;
        if self.next == self.last {
            return false;
        }
        if self.down {
            self.next -= 1;
        } else {
            self.next += 1;
        }
        true
    }
}

impl Runs {
    /// The runs of `d`'s search over `planets`, and how many sets they hold; None where a
    /// walked-down run might hold equal keys (see [`Runs`]).
    fn of(d: &Design, planets: std::ops::RangeInclusive<u32>) -> Option<(Runs, usize)> {
        let p = &d.planetary;
        let i = p.target_ratio;
        let tol = p.ratio_tolerance_pct / 100.0;
        // Every ring count below 10^9 and every sun below 10^9 (so that `hi + 1` and `zs + 6`
        // cannot overflow a u32, review-18b F1: a design built in code may give any tolerance;
        // a file is held to a ratio of 20 and 20 %); else the caller sorts the whole list.
        let widest = f64::from(p.max_sun_teeth) * i * (1.0 + tol.abs());
        if !(i.is_finite() && i > 0.0 && tol.is_finite() && widest < 1e9 && p.max_sun_teeth < 1_000_000_000) {
            return None;
        }
        let err = |zs: u32, zr: u32| ((1.0 + f64::from(zr) / f64::from(zs)) / i - 1.0) * 100.0;
        let suns = p.max_sun_teeth.saturating_sub(p.min_sun_teeth) as usize + 1;
        let mut runs = Vec::with_capacity(2 * suns * planets.clone().count());
        let mut base = 0usize;
        for n in planets {
            for zs in p.min_sun_teeth..=p.max_sun_teeth {
                // The band as `slots` finds it.
                let (lo, hi) = ring_band(zs, i, tol);
                if lo > hi {
                    continue;
                }
                // The first ring at or above the target (error >= 0; errors rise with z_ring).
                let (mut a, mut b) = (lo, hi + 1);
                while a < b {
                    let m = a + (b - a) / 2;
                    if err(zs, m) < 0.0 { a = m + 1 } else { b = m }
                }
                let run = Run { planets: n, sun: zs, base, lo, next: a, last: hi, down: false, second: false };
                if a > lo {
                    let down = Run { next: a - 1, last: lo, down: true, ..run };
                    runs.push((down, down.head(i)));
                }
                if a <= hi {
                    runs.push((run, run.head(i)));
                }
                let (d_lo, d_hi) = (lo - zs, hi - zs);
                base += (hi - lo + 1) as usize + (d_hi.div_ceil(2) - d_lo / 2) as usize;
            }
        }
        let heads = runs.iter().enumerate().map(|(r, (_, head))| std::cmp::Reverse((head.2, r))).collect();
        Some((Runs { runs, heads, target: i }, base))
    }

    /// The next set in ranking order: its enumeration index, the set and its key.
    fn pop(&mut self) -> Option<(usize, Slot, OrderKey)> {
        // The least head is replaced by its run's next in place (one sift down instead of a pop
        // and a push); keys are distinct (they end in the enumeration index), so the order
        // popped is the same.
        let mut top = self.heads.peek_mut()?;
        let std::cmp::Reverse((_, r)) = *top;
        let (run, head) = &mut self.runs[r];
        let (slot, seq, key) = *head;
        if run.advance() {
            *head = run.head(self.target);
            *top = std::cmp::Reverse((head.2, r));
        } else {
            std::collections::binary_heap::PeekMut::pop(top);
        }
        Some((seq, slot, key))
    }
}

/// A tooth-count set's identity: z_sun, z_planet, z_ring, planets.
type SetId = (u32, u32, u32, u32);

/// What a search keeps of the last it made for the next (see [`Memo::best`]).
#[derive(Debug, Clone, Copy, Default)]
struct Last {
    /// The set it chose: rated first.
    set: Option<SetId>,
    /// The part of a rating (one mesh at one load point) where that set's margin was
    /// smallest: sets are bounded there before any set is rated.
    part: Option<usize>,
    /// The part whose bound last decided that a set is not rated whole: tried first.
    decider: Option<usize>,
}

fn set_id(s: &Slot) -> SetId {
    (s.teeth.sun, s.teeth.planet, s.teeth.ring, s.planets)
}

/// A set's place in the ranking order as far as its tooth counts decide it: its score and
/// |ratio error| (both quantised, [`q`]) in `f64::total_cmp`'s order, then its enumeration
/// index, which makes the order total. The numbers are held as the integers whose order is
/// `total_cmp`'s ([`total_order`]), so the heap compares integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct OrderKey(i64, i64, usize);

impl OrderKey {
    fn new(score: f64, err: f64, seq: usize) -> Self {
        OrderKey(total_order(score), total_order(err), seq)
    }

    /// The score and |ratio error|, the bits they were made from.
    fn group(self) -> (f64, f64) {
        (from_total_order(self.0), from_total_order(self.1))
    }
}

/// `x` as the integer whose order is `f64::total_cmp`'s (the transform it applies to both
/// sides: negative numbers' magnitude bits flipped).
fn total_order(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    b ^ (((b >> 63) as u64) >> 1) as i64
}

/// The `f64` of [`total_order`]'s integer (the transform keeps the sign bit, so it undoes itself).
fn from_total_order(k: i64) -> f64 {
    f64::from_bits((k ^ (((k >> 63) as u64) >> 1) as i64) as u64)
}

/// What the memo knows of one set.
#[derive(Debug, Clone)]
enum Eval {
    /// Not looked at yet.
    Unknown,
    /// Fails a condition decided from its tooth counts alone ([`surely_infeasible`]): not built;
    /// or, taken from this thread's [`Evaluations`], fails one the ratio's target does not
    /// decide ([`fails_whatever_the_ratio`]): not copied.
    Infeasible,
    /// Sized, built and judged; shared by the memo and this thread's [`Evaluations`], which
    /// holds a set as it was first evaluated (a copy of the candidate cost about 3 k
    /// instructions, for every set a sweep's search built).
    Done(std::rc::Rc<Candidate>),
    /// Taken from this thread's [`Evaluations`], evaluated for another ratio target and shared
    /// as it is there, with its ratio error and feasibility at this search's target: all the
    /// search reads of it before it rates it whole (its gear set's bound reads no ratio). It is
    /// retargeted ([`retargeted`], a copy of its gear set) only when rated whole or chosen; most
    /// kept sets a ratio sweep's search looks at are only bounded. Boxed by an `Rc` of its own
    /// so that an `Eval` stays two words: a search's `evaluated` starts as one `Unknown` for
    /// each of its sets (a third word cost about 2 k instructions a ratio variant).
    Kept(std::rc::Rc<(std::rc::Rc<Candidate>, Retarget)>),
}

/// What [`retargeted`] changes of a kept set that the search reads before it rates the set
/// whole: its ratio error, % and whether it meets every condition at the new target.
#[derive(Debug, Clone, Copy)]
struct Retarget {
    ratio_error_pct: f64,
    feasible: bool,
}

impl Eval {
    /// Whether the set is known to meet every condition.
    fn feasible(&self) -> bool {
        match self {
            Eval::Done(c) => c.feasible,
            Eval::Kept(k) => k.1.feasible,
            Eval::Unknown | Eval::Infeasible => false,
        }
    }

    /// The built set's geometry (the same in a kept set as in its retargeted copy).
    fn gear_set(&self) -> Option<&GearSet> {
        match self {
            Eval::Done(c) => c.gear_set.as_ref(),
            Eval::Kept(k) => k.0.gear_set.as_ref(),
            Eval::Unknown | Eval::Infeasible => None,
        }
    }

    /// The set's key before it is rated (enumeration index `seq`) for `d`: for a kept set, the
    /// key of its retargeted copy ([`RankKey::of`] of [`retargeted`]), made without the copy.
    fn unrated_key(&self, d: &Design, seq: usize) -> Option<RankKey> {
        match self {
            Eval::Done(c) => Some(RankKey::of(c, seq)),
            Eval::Kept(k) => {
                let (c, r) = &**k;
                let g = c.gear_set.as_ref()?;
                // As `judged` scores the retargeted set: unrated, at the new ratio error.
                let p = &d.planetary;
                let score =
                    || ranking::score_at_error(p.search_objective, p.phasing_preference, g, None, r.ratio_error_pct);
                Some(RankKey {
                    feasible: r.feasible,
                    weak: false,
                    score: q(if r.feasible { score().map_or(f64::MAX, |s| s.value) } else { 0.0 }),
                    ratio_error: q(r.ratio_error_pct.abs()),
                    strength: q(0.0),
                    ring_d: q(g.ring.reference_diameter_mm),
                    sun: c.teeth.sun,
                    planets: c.planets,
                    seq,
                })
            }
            Eval::Unknown | Eval::Infeasible => None,
        }
    }

    /// The set's candidate for `d` (not rated): a copy, retargeted for a kept set.
    fn candidate(&self, d: &Design) -> Option<Candidate> {
        match self {
            Eval::Done(c) => Some((**c).clone()),
            Eval::Kept(k) => Some(retargeted(d, &k.0)),
            Eval::Unknown | Eval::Infeasible => None,
        }
    }
}

/// Whether a set surely fails a condition of `stage::build`, decided before it is sized or
/// built: the assembly at the accepted spacing (`phasing::assembles`: whether the
/// `phasing::positions` the build judges places the planets), and, with the helix angle and
/// every profile shift given, the concentricity: both working centre distances are then m_n
/// times their value at m_n = 1 (α_wt follows from the teeth and shifts alone, ISO 21771
/// Eq. (112)), so a gap above twice the tolerance at the smallest module the set can get fails
/// at every module. A sweep that keeps only the best set skips such sets; the full ranking
/// builds every one (it lists why each fails).
fn surely_infeasible(p: &crate::design::PlanetarySpec, t: Teeth, planets: u32, smallest_module_mm: f64) -> bool {
    if !crate::gears::phasing::assembles(t.sun, t.ring, planets, p.spacing) {
        return true;
    }
    let (Some(beta), None, Some(xr)) = (p.helix_angle_deg, p.center_distance_mm, p.profile_shift_ring) else {
        return false;
    };
    if smallest_module_mm <= 0.0 {
        return false;
    }
    use crate::gears::involute::{GearSpec, Involute};
    let (xs, xp) = (p.profile_shift_sun.unwrap_or(0.0), p.profile_shift_planet);
    let g = Involute::new(GearSpec {
        teeth: t.sun as i32,
        normal_module_mm: 1.0,
        normal_pressure_angle_deg: p.normal_pressure_angle_deg,
        helix_angle_deg: beta,
        profile_shift: xs,
    });
    let (m_t, alpha_t) = (g.transverse_module_mm, g.alpha_t());
    let alpha_n = p.normal_pressure_angle_deg / crate::units::DEG_PER_RAD;
    let a_w = |z1: i32, z2: i32, x_sum: f64| {
        let w = crate::gears::mesh::working_pressure_angle(z1, z2, alpha_t, alpha_n, x_sum);
        (0.5 * m_t * f64::from(z1 + z2)).abs() * alpha_t.cos() / w.cos()
    };
    let (zs, zp, zr) = (t.sun as i32, t.planet as i32, -(t.ring as i32));
    let gap = (a_w(zs, zp, xs + xp) - a_w(zp, zr, xp + xr)).abs();
    gap * smallest_module_mm > 2.0 * p.concentricity_tolerance_mm + 1e-9
}

/// The sections of a drivetrain design the tooth-count search reads, besides the sun torque of
/// the load cases: a sweep reuses a search when none of them is re-read and the sun torque is
/// the same (see `design::partial`).
pub const READS: &[&str] = &["planetary", "basic_rack", "module_sizing"];

impl Memo {
    /// The search of `d` (its planets range), nothing evaluated yet.
    pub fn new(d: &Design) -> Self {
        Self::walked(d, true)
    }

    /// [`Memo::new`]; with `walk` false, the ratio-error objective's sets are ranked by the
    /// heap of all their keys ([`Pending::Sets`]) as every other objective's, the fallback
    /// where [`Runs::of`] refuses a search (and the tests' way to take it).
    fn walked(d: &Design, walk: bool) -> Self {
        let p = &d.planetary;
        let objective = p.search_objective;
        let planets = p.planets..=p.planets_max;
        let runs = if walk && objective == SearchObjective::RatioError { Runs::of(d, planets.clone()) } else { None };
        let (pending, order, count) = match runs {
            Some((runs, count)) => (Pending::Runs(runs), Vec::with_capacity(16), count),
            None => {
                let slots = slots(d, planets);
                let n = slots.len();
                let ordered = slots.first().is_some_and(|s| score_before_build(objective, s).is_some());
                if ordered {
                    // Each set's key once (the hunting-tooth score takes two gcds). The
                    // enumeration index breaks every tie, so the order is total: the heap pops
                    // the one order a stable sort gives.
                    let keys: Vec<std::cmp::Reverse<OrderKey>> = slots
                        .iter()
                        .enumerate()
                        .map(|(i, s)| {
                            let err = q(s.ratio_error_pct.abs());
                            let score = q(score_before_build(objective, s).unwrap_or(0.0));
                            std::cmp::Reverse(OrderKey::new(score, err, i))
                        })
                        .collect();
                    let heap = std::collections::BinaryHeap::from(keys);
                    (Pending::Sets { slots, heap }, Vec::with_capacity(16), n)
                } else {
                    let order = slots.iter().enumerate().map(|(i, s)| (i, *s, (0.0, 0.0))).collect();
                    (Pending::Sets { slots, heap: std::collections::BinaryHeap::new() }, order, n)
                }
            }
        };
        let smallest_module_mm = match (p.normal_module_mm, p.ring_diameter_target) {
            (Some(m), _) => m,
            (None, Some(_)) => 0.0,
            (None, None) => sizing::series(p.module_series).first().map_or(0.0, |s| s.0),
        };
        Memo { pending, count, order, evaluated: vec![Eval::Unknown; count], smallest_module_mm, last: None }
    }

    /// How many sets the search holds.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether the search holds no set.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The `k`-th set in ranking order (enumeration index, set and group), ranked as far as
    /// needed; None past the last.
    fn ranked(&mut self, k: usize) -> Option<(usize, Slot, (f64, f64))> {
        while self.order.len() <= k {
            let (seq, slot, key) = match &mut self.pending {
                Pending::Sets { slots, heap } => {
                    let std::cmp::Reverse(key) = heap.pop()?;
                    (key.2, slots[key.2], key)
                }
                Pending::Runs(runs) => runs.pop()?,
            };
            self.order.push((seq, slot, key.group()));
        }
        Some(self.order[k])
    }

    /// The best set of the search, rated with `gate` for the strength gate, evaluating sets in
    /// ranking order and stopping after the first group (equal score and ratio error) that
    /// holds a feasible set whose rating passes (without one, every set is looked at, and the
    /// best that misses its rating is the choice); the same set a full ranking puts first. None
    /// when no set is feasible. The second value counts the sets built for this call (sets
    /// built for an earlier variant, or skipped by `surely_infeasible`, are not counted).
    ///
    /// The best is the least of a total order (its `RankKey` ends in the enumeration index),
    /// so the order in which sets are rated does not change it: the set that was best in this
    /// memo's (or thread's) last search is rated first in its group. With a gate's bound
    /// ([`Gate::bound`]: one mesh rated at one load point, the part that gave the best so far
    /// its smallest margin, or the last search's best), a set is not rated whole when its key
    /// with the bound in place of its margin ranks after the best so far, and it is rated whole
    /// only at the end, if no set passes, when the bound shows it misses a minimum safety (it
    /// then ranks after every set that passes). Not for the `strength` objective, whose score
    /// is the margin.
    pub fn best(&mut self, d: &Design, sun: &SunLoad, gate: Option<&Gate>) -> (Option<Candidate>, usize) {
        // The best so far, with the part of its rating that gave its smallest margin.
        let mut best: Best = None;
        let mut used = 0;
        let mut key = SearchKey::default();
        let mut k = 0;
        let bounded = d.planetary.search_objective != SearchObjective::Strength;
        let Last { set: last, part: mut hint, mut decider } = match self.last {
            Some(l) => l,
            None => kept_best(d, sun, &mut key).unwrap_or_default(),
        };
        // Feasible sets whose bound shows they miss a minimum safety: rated whole only if no set
        // passes (they rank after every one that does).
        let mut weak: Vec<usize> = Vec::new();
        let mut members: Vec<(usize, Slot)> = Vec::new();
        while let Some((_, _, group)) = self.ranked(k) {
            // The group's feasible sets, each evaluated when first needed. Without an objective
            // scored before the build every set is in one group.
            members.clear();
            while let Some((seq, slot, g)) = self.ranked(k) {
                if g != group {
                    break;
                }
                k += 1;
                if matches!(self.evaluated[seq], Eval::Unknown) {
                    let (e, built) = evaluation(d, slot, sun, self.smallest_module_mm, &mut key);
                    used += usize::from(built);
                    self.evaluated[seq] = e;
                }
                if self.evaluated[seq].feasible() {
                    members.push((seq, slot));
                }
            }
            if let Some(at) = members.iter().position(|(_, s)| Some(set_id(s)) == last) {
                members[..=at].rotate_right(1);
            }
            for &(seq, slot) in &members {
                let base = &self.evaluated[seq];
                let Some(unrated) = base.unrated_key(d, seq) else { continue };
                let (Some(gate), Some(g)) = (gate, base.gear_set()) else {
                    // Nothing to rate it by: its key is known.
                    if best.as_ref().is_none_or(|(b, ..)| unrated.cmp(b).is_lt())
                        && let Some(c) = base.candidate(d)
                    {
                        best = Some((unrated, c, None));
                    }
                    continue;
                };
                // Bounded at the part that gave the best its smallest margin, else at the last
                // such part of this memo or thread.
                // Then at its neighbour (the other mesh at that point); first at the part that
                // last decided.
                // The set chosen last is rated whole at once: it is likely the best again.
                let first = best.is_none() && Some(set_id(&slot)) == last;
                let part = best.as_ref().and_then(|b| b.2).or(hint).filter(|_| bounded && !first);
                let parts = part.map_or([None; 3], |p| {
                    let d = decider.filter(|q| *q == p || *q == p ^ 1).unwrap_or(p);
                    [decider.filter(|q| *q != p && *q != p ^ 1), Some(d), Some(d ^ 1)]
                });
                let mut decided = None;
                for part in parts.into_iter().flatten() {
                    let Some(m) = (gate.bound)(g, part) else { continue };
                    if best.as_ref().is_some_and(|(b, ..)| surely_after(unrated, m, b)) {
                        decided = Some(false);
                    } else if surely_weak(m) {
                        decided = Some(true);
                    } else {
                        continue;
                    }
                    decider = Some(part);
                    break;
                }
                match decided {
                    Some(false) => continue,
                    Some(true) => {
                        weak.push(seq);
                        continue;
                    }
                    None => {}
                }
                hint = rate_into_best(d, base, seq, gate, &mut best).or(hint);
            }
            // A set whose rating passes ends the search at the end of its group; one that
            // misses it ranks after every set that passes, so the search goes on.
            if best.as_ref().is_some_and(|(b, ..)| !b.weak) {
                break;
            }
        }
        if best.as_ref().is_none_or(|(b, ..)| b.weak)
            && let Some(gate) = gate
        {
            // No set passes: the best is the least of the weak ones.
            for seq in weak {
                rate_into_best(d, &self.evaluated[seq], seq, gate, &mut best);
            }
        }
        let point = best.as_ref().and_then(|b| b.2).or(hint);
        let best = best.map(|(_, c, _)| c);
        if let Some(c) = &best {
            let id = (c.teeth.sun, c.teeth.planet, c.teeth.ring, c.planets);
            let last = Last { set: Some(id), part: point, decider };
            self.last = Some(last);
            keep_best(last, key.words.as_deref());
        }
        (best, used)
    }
}

/// The best so far of [`Memo::best`]: its key, the set, and the part of its rating that gave
/// its smallest margin.
type Best = Option<(RankKey, Candidate, Option<usize>)>;

/// `base`'s candidate for `d` ([`Eval::candidate`]) rated whole by `gate`, kept in `best` when
/// its key (enumeration index `seq`) ranks before the best's; the part of its rating that gave
/// its smallest margin (None when the set is not evaluated). The candidate is made in place
/// and moved once (a candidate is a large record).
fn rate_into_best(d: &Design, base: &Eval, seq: usize, gate: &Gate, best: &mut Best) -> Option<usize> {
    let mut c = base.candidate(d)?;
    let g = c.gear_set.as_ref();
    let (strength, point) = g.map_or((None, None), |g| (gate.rate)(g));
    c.strength = strength;
    c.rated = g.is_some();
    if let (Some(g), SearchObjective::Strength) = (c.gear_set.as_ref(), d.planetary.search_objective) {
        c.score = ranking::score(SearchObjective::Strength, d.planetary.phasing_preference, g, c.strength);
    }
    let key = RankKey::of(&c, seq);
    if best.as_ref().is_none_or(|(b, ..)| key.cmp(b).is_lt()) {
        *best = Some((key, c, point));
    }
    point
}

/// Whether a set whose min(S_H/S_Hmin, S_F/S_Fmin) is at most `bound` surely misses a minimum
/// safety (ranks as `weak`): its margin is below 1.
fn surely_weak(bound: f64) -> bool {
    (0.0..1.0).contains(&bound)
}

/// Whether a feasible set whose key before rating is `unrated`, with min(S_H/S_Hmin,
/// S_F/S_Fmin) of its rating at most `bound`, surely ranks after `best`. Its rated key differs
/// from `unrated` only in `weak` and `strength` (the objective is not `strength`), and ranks at
/// or after the key with the bound in place of its margin: a bound below 1 makes it weak, and
/// a weak set ranks after every set that is not; of two sets alike in `weak`, its strength key
/// q(−margin) is at least q(−bound) (q is monotone on the bound's range [0, 1e11], and a set
/// rated without margins keeps the key q(0) ≥ q(−bound)). The bound is one mesh's rows at one
/// load point of the whole rating, so the margin, the least over every row, is at most the
/// bound; a rating with a row that is not finite has no margin (`strength_margin`), and a
/// bound over such a row is None (`strength_bound`): neither case is skipped unsoundly.
fn surely_after(unrated: RankKey, bound: f64, best: &RankKey) -> bool {
    if !(0.0..=1e11).contains(&bound) {
        return false;
    }
    let at_bound = RankKey { weak: bound < 1.0, strength: q(-bound), ..unrated };
    at_bound.cmp(best).is_gt()
}

/// How many evaluated sets a thread keeps in its [`Evaluations`]; beyond, they are dropped
/// all at once (so memory stays flat).
const EVALUATIONS_KEPT: usize = 256;

/// The sets this thread evaluated (sized, built and judged, not rated) for the searches of one
/// set of inputs less the ratio's target and tolerance ([`evaluation_key`]), by tooth counts
/// and planets: neighbouring ratios of a sweep search mostly the same sets, and only the
/// ratio's error and condition of a set depend on the target ([`retargeted`]). Each held as
/// evaluated for the ratio it was first needed at.
#[derive(Default)]
struct Evaluations {
    key: Vec<u64>,
    sets: std::collections::HashMap<SetId, Eval, std::hash::BuildHasherDefault<SetHasher>>,
    /// What this thread's last search of these inputs kept for the next.
    best: Option<Last>,
}

thread_local! {
    static EVALUATIONS: std::cell::RefCell<Evaluations> = std::cell::RefCell::new(Evaluations::default());
}

/// A search's [`evaluation_key`], made when first needed, and whether this thread's
/// [`Evaluations`] were found (or made) to be the key's in this search.
#[derive(Default)]
struct SearchKey {
    words: Option<Vec<u64>>,
    matched: bool,
}

/// The hasher of [`Evaluations`]' sets: their identity is four small integers, and the
/// default hasher (SipHash, made against adversarial keys) cost more than the search's
/// look-up itself. Only where a set is looked for depends on it, never what is found.
#[derive(Default)]
struct SetHasher(u64);

impl std::hash::Hasher for SetHasher {
    fn finish(&self) -> u64 {
        self.0 ^ (self.0 >> 29)
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u32(u32::from(*b));
        }
    }

    fn write_u32(&mut self, x: u32) {
        self.0 = (self.0.rotate_left(23) ^ u64::from(x)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

/// Everything the evaluation of a set reads, but the ratio's target and tolerance, as words:
/// every field of the sections [`READS`] (each named, so that a field added to one cannot be
/// left out: the destructuring would not compile), numbers by their bits, then the sun torque's
/// bits and whether the run is quiet (a quiet set's texts are empty).
fn evaluation_key(d: &Design, sun: &SunLoad) -> Vec<u64> {
    use crate::design::{BasicRack, ModuleSizing, PlanetarySpec, RingDiameterTarget};
    fn num(k: &mut Vec<u64>, x: f64) {
        k.push(x.to_bits());
    }
    fn opt(k: &mut Vec<u64>, x: Option<f64>) {
        match x {
            Some(x) => k.extend([1, x.to_bits()]),
            None => k.push(0),
        }
    }
    let mut k = Vec::with_capacity(64);
    let PlanetarySpec {
        target_ratio: _,
        ratio_tolerance_pct: _,
        planets,
        planets_max,
        teeth,
        min_sun_teeth,
        max_sun_teeth,
        max_ring_reference_diameter_mm,
        min_planet_tip_gap_mm,
        normal_module_mm,
        module_series,
        helix_angle_deg,
        center_distance_mm,
        max_helix_angle_deg,
        normal_pressure_angle_deg,
        profile_shift_sun,
        profile_shift_planet,
        profile_shift_ring,
        max_profile_shift,
        face_width_sun_mm,
        face_width_planet_mm,
        face_width_ring_mm,
        ring_tip,
        ring_cutter_teeth,
        ring_cutter_shift,
        ring_cutter_tip_radius_coefficient,
        ring_tooth_form_rack,
        min_tip_thickness_modules,
        spacing,
        concentricity_tolerance_mm,
        search_objective,
        phasing_preference,
        ring_diameter_target,
    } = &d.planetary;
    k.extend([u64::from(*planets), u64::from(*planets_max), u64::from(*min_sun_teeth), u64::from(*max_sun_teeth)]);
    match teeth {
        Some(Teeth { sun, planet, ring }) => k.extend([1, u64::from(*sun), u64::from(*planet), u64::from(*ring)]),
        None => k.push(0),
    }
    opt(&mut k, *max_ring_reference_diameter_mm);
    num(&mut k, *min_planet_tip_gap_mm);
    opt(&mut k, *normal_module_mm);
    k.push(*module_series as u64);
    opt(&mut k, *helix_angle_deg);
    opt(&mut k, *center_distance_mm);
    num(&mut k, *max_helix_angle_deg);
    num(&mut k, *normal_pressure_angle_deg);
    opt(&mut k, *profile_shift_sun);
    num(&mut k, *profile_shift_planet);
    opt(&mut k, *profile_shift_ring);
    num(&mut k, *max_profile_shift);
    opt(&mut k, *face_width_sun_mm);
    opt(&mut k, *face_width_planet_mm);
    opt(&mut k, *face_width_ring_mm);
    k.push(*ring_tip as u64);
    k.push(ring_cutter_teeth.map_or(0, |z| 1 + u64::from(z)));
    num(&mut k, *ring_cutter_shift);
    opt(&mut k, *ring_cutter_tip_radius_coefficient);
    k.push(u64::from(*ring_tooth_form_rack));
    num(&mut k, *min_tip_thickness_modules);
    k.push(*spacing as u64);
    num(&mut k, *concentricity_tolerance_mm);
    k.push(*search_objective as u64);
    k.push(*phasing_preference as u64);
    match ring_diameter_target {
        Some(RingDiameterTarget { diameter_mm, kind }) => k.extend([1, diameter_mm.to_bits(), *kind as u64]),
        None => k.push(0),
    }
    let BasicRack { addendum_coefficient, dedendum_coefficient, root_radius_coefficient } = &d.basic_rack;
    k.extend([addendum_coefficient.to_bits(), dedendum_coefficient.to_bits(), root_radius_coefficient.to_bits()]);
    let ModuleSizing { k_m, application_factor, k_f_sigma, k_fp, y_fa1, phi_d, sigma_flim_mpa } = &d.module_sizing;
    k.extend([k_m.to_bits(), application_factor.to_bits(), k_f_sigma.to_bits(), k_fp.to_bits()]);
    opt(&mut k, *y_fa1);
    opt(&mut k, *phi_d);
    num(&mut k, *sigma_flim_mpa);
    k.extend([sun.torque_nm.to_bits(), u64::from(crate::quiet::quiet())]);
    k
}

/// The evaluation of `slot` for `d` (not rated): this thread's earlier one for the same
/// [`evaluation_key`] retargeted, else made (and kept); the second value says whether the set
/// was built for this call. `key` is the search's evaluation key, made when first needed.
fn evaluation(d: &Design, slot: Slot, sun: &SunLoad, smallest_module_mm: f64, key: &mut SearchKey) -> (Eval, bool) {
    // Kept only within a sweep's worker, as every store of `rating::reuse`: outside it (every
    // `check`, every test's fresh side) each set is evaluated afresh.
    if !crate::quiet::reuse_on() {
        return evaluate_fresh(d, slot, sun, smallest_module_mm);
    }
    // The store is compared with the key at a search's first set only: nothing else changes
    // it during the search (no search runs inside one).
    let matched = std::mem::replace(&mut key.matched, true);
    let key = key.words.get_or_insert_with(|| evaluation_key(d, sun));
    let id = set_id(&slot);
    let kept = EVALUATIONS.with_borrow_mut(|ev| {
        if !matched && ev.key != *key {
            ev.key.clone_from(key);
            ev.sets.clear();
            ev.best = None;
        }
        match ev.sets.get(&id) {
            // Retargeting changes only the ratio's condition: a set that fails another (or
            // could not be built) fails at every target, and the search reads no more of it.
            Some(Eval::Done(c)) if fails_whatever_the_ratio(c) => Some(Eval::Infeasible),
            Some(Eval::Done(c)) => Some(kept(d, c)),
            Some(Eval::Infeasible) => Some(Eval::Infeasible),
            Some(Eval::Unknown | Eval::Kept(..)) | None => None,
        }
    });
    if let Some(e) = kept {
        return (e, false);
    }
    let (e, built) = evaluate_fresh(d, slot, sun, smallest_module_mm);
    EVALUATIONS.with_borrow_mut(|ev| {
        if ev.sets.len() >= EVALUATIONS_KEPT {
            ev.sets.clear();
        }
        ev.sets.insert(id, e.clone());
    });
    (e, built)
}

/// The kept evaluation `c` (built and failing no condition but perhaps the ratio's) shared for
/// the search of `d`, with its ratio error and feasibility at `d`'s target.
fn kept(d: &Design, c: &std::rc::Rc<Candidate>) -> Eval {
    match &c.gear_set {
        Some(g) => {
            let (ratio_error_pct, feasible) = stage::retargeted_judgement(g, &d.planetary);
            Eval::Kept(std::rc::Rc::new((c.clone(), Retarget { ratio_error_pct, feasible })))
        }
        // Not reached (such a set fails whatever the ratio): copied as before.
        None => Eval::Done(std::rc::Rc::new(retargeted(d, c))),
    }
}

/// Whether `c` is infeasible at every ratio target: it could not be built, or its stage fails
/// a condition other than the ratio's (the only one [`retargeted`] judges again).
fn fails_whatever_the_ratio(c: &Candidate) -> bool {
    c.gear_set.as_ref().is_none_or(|g| g.conditions.iter().any(|k| !k.pass && k.kind != ConditionKind::Ratio))
}

/// The set chosen by this thread's last search whose inputs less the ratio are those of `d`
/// and `sun` (within a sweep's reuse only); `key` is the evaluation key, made when first needed.
fn kept_best(d: &Design, sun: &SunLoad, key: &mut SearchKey) -> Option<Last> {
    if !crate::quiet::reuse_on() {
        return None;
    }
    let key = key.words.get_or_insert_with(|| evaluation_key(d, sun));
    EVALUATIONS.with_borrow(|ev| if ev.key == *key { ev.best } else { None })
}

/// Keeps `id` as the set this thread's searches of `key` chose last (when the key was made for
/// this search and the store holds its sets).
fn keep_best(last: Last, key: Option<&[u64]>) {
    if let Some(key) = key
        && crate::quiet::reuse_on()
    {
        EVALUATIONS.with_borrow_mut(|ev| {
            if ev.key == key {
                ev.best = Some(last);
            }
        });
    }
}

/// The evaluation of `slot` for `d`, made now; the second value says whether the set was built.
fn evaluate_fresh(d: &Design, slot: Slot, sun: &SunLoad, smallest_module_mm: f64) -> (Eval, bool) {
    if surely_infeasible(&d.planetary, slot.teeth, slot.planets, smallest_module_mm) {
        (Eval::Infeasible, false)
    } else {
        (Eval::Done(std::rc::Rc::new(candidate_rated(d, slot.teeth, slot.planets, sun, None))), true)
    }
}

/// Forgets this thread's evaluated sets (a sweep worker's panic may have left a search half
/// made; entries are inserted whole, but the store is cleared with the others all the same).
pub fn clear_reuse() {
    EVALUATIONS.with_borrow_mut(|e| {
        e.key.clear();
        e.sets.clear();
        e.best = None;
    });
}

/// Evaluates one tooth-count set (scored by the design's objective; `strength` unrated).
pub fn candidate(d: &Design, t: Teeth, planets: u32, sun: &SunLoad) -> Candidate {
    candidate_rated(d, t, planets, sun, None)
}

/// Evaluates one tooth-count set and scores it, rating it with `rater` for the strength gate
/// and the `strength` objective when it meets every condition.
pub(crate) fn candidate_rated(d: &Design, t: Teeth, planets: u32, sun: &SunLoad, rater: Option<Rater>) -> Candidate {
    let c = match evaluate(d, t, planets, sun) {
        Ok((s, g)) => judged(d, t, planets, s, g),
        Err(e) => unbuilt(d, t, planets, e.to_string()),
    };
    rate_candidate(d, c, rater)
}

/// The candidate of a built set `g` sized by `s`, judged and scored for `d` (not rated).
fn judged(d: &Design, t: Teeth, planets: u32, s: Option<Sizing>, g: GearSet) -> Candidate {
    let ratio = 1.0 + f64::from(t.ring) / f64::from(t.sun);
    let err = (ratio / d.planetary.target_ratio - 1.0) * 100.0;
    let feasible = g.pass();
    let reason = match g.first_failure() {
        None => "every condition holds".to_string(),
        Some(c) => crate::detail!("{}: {}", c.name, c.detail),
    };
    let score = ranking::score(d.planetary.search_objective, d.planetary.phasing_preference, &g, None);
    Candidate {
        teeth: t,
        planets,
        ratio,
        ratio_error_pct: err,
        sizing: s,
        gear_set: Some(g),
        feasible,
        reason,
        score,
        strength: None,
        rated: false,
    }
}

/// The candidate of a set that could not be sized or built, for `reason`.
fn unbuilt(d: &Design, t: Teeth, planets: u32, reason: String) -> Candidate {
    let ratio = 1.0 + f64::from(t.ring) / f64::from(t.sun);
    Candidate {
        teeth: t,
        planets,
        ratio,
        ratio_error_pct: (ratio / d.planetary.target_ratio - 1.0) * 100.0,
        sizing: None,
        gear_set: None,
        feasible: false,
        reason,
        score: None,
        strength: None,
        rated: false,
    }
}

/// `c`, evaluated (not rated) for a design whose search inputs are those of `d` but for
/// `planetary.target_ratio` and `planetary.ratio_tolerance_pct`, as [`candidate_rated`] would
/// evaluate it for `d`: the stage is retargeted ([`stage::retarget`]) and judged again; a set
/// that could not be built keeps its reason (sizing and building do not read the ratio).
fn retargeted(d: &Design, c: &Candidate) -> Candidate {
    match &c.gear_set {
        Some(g) => {
            let mut g = g.clone();
            stage::retarget(&mut g, &d.planetary);
            judged(d, c.teeth, c.planets, c.sizing.clone(), g)
        }
        None => unbuilt(d, c.teeth, c.planets, c.reason.clone()),
    }
}

/// Rates a feasible candidate with `rater` (the strength gate and, for `strength`, its score).
fn rate_candidate(d: &Design, mut c: Candidate, rater: Option<Rater>) -> Candidate {
    if let (Some(r), true, Some(g)) = (rater, c.feasible, c.gear_set.as_ref()) {
        c.strength = r(g);
        c.rated = true;
        if d.planetary.search_objective == SearchObjective::Strength {
            c.score = ranking::score(SearchObjective::Strength, d.planetary.phasing_preference, g, c.strength);
        }
    }
    c
}

/// Feasible alternatives when the requested planets give none: other numbers of planets
/// (2 to 8), then the requested ones with five times the ratio tolerance. Together they
/// evaluate at most [`MAX_SEARCH_CANDIDATES`]: a search that would exceed what remains is
/// skipped and named in the second value.
pub fn alternatives(d: &Design, sun: &SunLoad) -> (Vec<Candidate>, Vec<String>) {
    let p = &d.planetary;
    let mut found: Vec<Candidate> = Vec::new();
    let mut skipped = Vec::new();
    let mut budget = MAX_SEARCH_CANDIDATES;
    for n in (2..=8).filter(|n| *n < p.planets || *n > p.planets_max) {
        let size = p.search_size_at(p.ratio_tolerance_pct, 1);
        if size > budget {
            skipped.push(format!("{n} planets ({size} candidates)"));
            continue;
        }
        budget -= size;
        found.extend(candidates(d, n..=n, sun).kept.into_iter().filter(|c| c.feasible).take(1));
    }
    let mut wide = d.clone();
    wide.planetary.ratio_tolerance_pct = (p.ratio_tolerance_pct * 5.0).min(20.0);
    let size = wide.planetary.search_size();
    if size > budget {
        skipped.push(format!("± {} % ({size} candidates)", wide.planetary.ratio_tolerance_pct));
    } else {
        found.extend(candidates(&wide, p.planets..=p.planets_max, sun).kept.into_iter().filter(|c| c.feasible).take(2));
    }
    found.sort_by(|a, b| a.ratio_error_pct.abs().total_cmp(&b.ratio_error_pct.abs()));
    found.truncate(3);
    (found, skipped)
}

/// The gear stage of a design: the ranked search, and the set used downstream.
#[derive(Debug, Clone, Serialize)]
pub struct GearStage {
    /// The sun load that sizes the module.
    pub sun_load: SunLoad,
    /// Candidates, ranked (only when the design does not fix the teeth): the best
    /// [`KEPT_CANDIDATES`] of them.
    pub candidates: Vec<Candidate>,
    /// How many candidates the search evaluated.
    pub candidates_total: usize,
    /// How many of those meet every condition.
    pub feasible_total: usize,
    /// The set used: the design's fixed teeth, or the best feasible candidate.
    pub chosen: Option<Candidate>,
    /// When nothing feasible was found: the nearest feasible alternatives.
    pub alternatives: Vec<Candidate>,
    /// Why the chosen set was chosen, or why none was.
    pub choice: String,
    /// The objective that ranked the list.
    pub objective: SearchObjective,
    /// Of the candidates that fail: the condition each fails first, with how many, most first.
    pub first_failures: Vec<(ConditionKind, usize)>,
    /// Conditions that are the only one some candidates fail, with how many, most first.
    pub sole_failures: Vec<(ConditionKind, usize)>,
    /// When nothing is feasible: the most frequent first failures and the remedies for each.
    pub advice: String,
}

impl GearStage {
    /// A stage that lists no candidates, alternatives or failures: `total` candidates counted,
    /// none counted feasible, `chosen` the set used.
    fn unlisted(
        sun_load: SunLoad,
        total: usize,
        chosen: Option<Candidate>,
        choice: String,
        objective: SearchObjective,
    ) -> GearStage {
        GearStage {
            sun_load,
            candidates: Vec::new(),
            candidates_total: total,
            feasible_total: 0,
            chosen,
            alternatives: Vec::new(),
            choice,
            objective,
            first_failures: Vec::new(),
            sole_failures: Vec::new(),
            advice: String::new(),
        }
    }
}

/// Runs the gear stage, ranking by the design's objective (`strength` needs the stage ratings
/// that the pipeline, [`crate::analyse`], passes in).
pub fn select(d: &Design, sun: SunLoad) -> GearStage {
    select_rated(d, sun, None)
}

/// Runs the gear stage with `rater` for the `strength` objective.
pub(crate) fn select_rated(d: &Design, sun: SunLoad, rater: Option<Rater>) -> GearStage {
    let p = &d.planetary;
    let objective = p.search_objective;
    if let Some(t) = p.teeth {
        return fixed_teeth_stage(d, t, sun);
    }
    let Ranked { kept: all, total, feasible, weak, first_failures, sole_failures } =
        candidates_rated(d, p.planets..=p.planets_max, &sun, rater);
    let advice = if feasible == 0 { ranking::advice(&sole_failures, &first_failures, total, p) } else { String::new() };
    let stage = |candidates, chosen, alternatives, choice, advice| GearStage {
        sun_load: sun.clone(),
        candidates,
        candidates_total: total,
        feasible_total: feasible,
        chosen,
        alternatives,
        choice,
        objective,
        first_failures: first_failures.clone(),
        sole_failures: sole_failures.clone(),
        advice,
    };
    match all.iter().find(|c| c.feasible).cloned() {
        Some(best) => {
            let weak = if weak > 0 {
                format!(", {weak} of them with a rating below S_Hmin or S_Fmin, ranked after the others")
            } else {
                String::new()
            };
            let choice = format!(
                "best of {total} candidates ({feasible} meet every condition{weak}), ranked by {} (objective {})",
                ranking::describe(objective),
                objective.as_str()
            );
            stage(all, Some(best), Vec::new(), choice, advice)
        }
        None => {
            let (alt, choice) = nothing_feasible(d, &sun, total, &advice);
            stage(all, None, alt, choice, advice)
        }
    }
}

/// The gear stage of a design that fixes its tooth counts: nothing to rank, the rating stage
/// rates the set once.
fn fixed_teeth_stage(d: &Design, t: Teeth, sun: SunLoad) -> GearStage {
    let p = &d.planetary;
    let c = candidate(d, t, p.planets, &sun);
    let choice = format!("tooth counts fixed by the design ({}/{}/{}, {} planets)", t.sun, t.planet, t.ring, p.planets);
    GearStage::unlisted(sun, 0, Some(c), choice, p.search_objective)
}

/// When none of the `total` candidates is feasible: the nearest feasible alternatives and the
/// choice's text, with `advice` and the alternatives named.
fn nothing_feasible(d: &Design, sun: &SunLoad, total: usize, advice: &str) -> (Vec<Candidate>, String) {
    let p = &d.planetary;
    let (alt, skipped) = alternatives(d, sun);
    let skipped = if skipped.is_empty() {
        String::new()
    } else {
        format!(" (not searched, beyond the bound of {MAX_SEARCH_CANDIDATES} candidates: {})", skipped.join(", "))
    };
    let names = if alt.is_empty() {
        format!("none found with 2 to 8 planets or five times the tolerance{skipped}")
    } else {
        alt.iter()
            .map(|c| {
                format!(
                    "{}/{}/{} with {} planets (i = {:.4}, {:+.3} %)",
                    c.teeth.sun, c.teeth.planet, c.teeth.ring, c.planets, c.ratio, c.ratio_error_pct
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
            + &skipped
    };
    let choice = format!(
        "no {} set meets every condition for i = {} ± {} % ({} candidates tried); {advice}; nearest feasible: {names}",
        if p.planets == p.planets_max {
            format!("{}-planet", p.planets)
        } else {
            format!("{}- to {}-planet", p.planets, p.planets_max)
        },
        p.target_ratio,
        p.ratio_tolerance_pct,
        total
    );
    (alt, choice)
}

/// [`select_rated`] for a sweep that keeps only the chosen set: the search of `memo` (built for
/// this design's search inputs, see [`Memo`]) evaluated in ranking order up to the best set,
/// which is the one [`select_rated`] would choose, with `gate` for the strength gate. The
/// stage lists no candidates; when no set is feasible, the full search runs for its advice and
/// alternatives, except in a quiet run.
pub(crate) fn select_memo(d: &Design, sun: SunLoad, gate: Option<&Gate>, memo: &mut Memo) -> GearStage {
    let p = &d.planetary;
    let whole = |g: &GearSet| gate.and_then(|r| (r.rate)(g).0);
    let rater: Option<Rater> = if gate.is_some() { Some(&whole) } else { None };
    if p.teeth.is_some() {
        return select_rated(d, sun, rater);
    }
    let (best, used) = memo.best(d, &sun, gate);
    let Some(best) = best else {
        if !crate::quiet() {
            return select_rated(d, sun, rater);
        }
        // No set is feasible: a quiet sweep keeps no reasons (it runs the failures it reports
        // again, in full), so it needs neither the advice nor the alternatives.
        return GearStage::unlisted(sun, memo.len(), None, String::new(), p.search_objective);
    };
    let choice = crate::detail!(
        "best of {} candidates, ranked by {} (objective {}); evaluated in ranking order, {used} of them, up to the first that meets every condition{}",
        memo.len(),
        ranking::describe(p.search_objective),
        p.search_objective.as_str(),
        if gate.is_some() { " and the rating's minimum safeties" } else { "" }
    );
    GearStage::unlisted(sun, memo.len(), Some(best), choice, p.search_objective)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> Design {
        let text = include_str!("../../designs/ngw-study.toml");
        crate::design::parse("designs/ngw-study.toml", text).expect("the study design reads")
    }

    fn sun() -> SunLoad {
        SunLoad { torque_nm: 271.6, load_case: "0 B dynamic".into(), reason: String::new() }
    }

    #[test]
    fn a_kept_evaluation_retargeted_is_the_fresh_one_bit_for_bit() {
        // Every set of the study's search at ratios 5.0 to 5.4, evaluated at one target and
        // tolerance and retargeted to another, against its fresh evaluation there: the same
        // record to the last bit and character (Debug prints every field, numbers exactly),
        // loud and quiet. The targets move sets across the tolerance, so the ratio condition
        // both passes and fails, and some sets cannot be built at all.
        let base = study();
        let sun = sun();
        let (mut compared, mut ratio_failed, mut unbuilt_seen, mut changed, mut not_copied) = (0, 0, 0, 0, 0);
        for quiet in [false, true] {
            for (from, to, tol, spur) in [(5.0, 5.013, 1.0, false), (5.2, 5.23, 0.5, false), (5.4, 5.1, 2.0, true)] {
                let mut a = base.clone();
                if spur {
                    // β from a centre distance: sets that cannot reach it are not built.
                    a.planetary.helix_angle_deg = None;
                    a.planetary.center_distance_mm = Some(62.0);
                    a.planetary.normal_module_mm = Some(1.5);
                }
                a.planetary.target_ratio = from;
                let mut b = a.clone();
                b.planetary.target_ratio = to;
                b.planetary.ratio_tolerance_pct = tol;
                let mut run = || {
                    // The sets of both targets: those of the new one only fail the ratio at the old.
                    let range = a.planetary.planets..=a.planetary.planets_max;
                    for s in slots(&a, range.clone()).into_iter().chain(slots(&b, range)) {
                        let old = candidate_rated(&a, s.teeth, s.planets, &sun, None);
                        let fresh = candidate_rated(&b, s.teeth, s.planets, &sun, None);
                        let again = retargeted(&b, &old);
                        assert_eq!(format!("{again:?}"), format!("{fresh:?}"), "{:?} {from} -> {to}", s.teeth);
                        // A kept set the search takes as infeasible without retargeting it is
                        // infeasible at the new target.
                        if fails_whatever_the_ratio(&old) {
                            assert!(!fresh.feasible, "{:?} {from} -> {to}", s.teeth);
                            not_copied += 1;
                        }
                        compared += 1;
                        ratio_failed +=
                            usize::from(fresh.gear_set.as_ref().is_some_and(|g| {
                                g.conditions.iter().any(|c| c.kind == ConditionKind::Ratio && !c.pass)
                            }));
                        unbuilt_seen += usize::from(fresh.gear_set.is_none());
                        changed += usize::from(format!("{old:?}") != format!("{fresh:?}"));
                    }
                };
                if quiet { crate::with_quiet(&mut run) } else { run() }
            }
        }
        assert!(compared > 500 && ratio_failed > 0 && unbuilt_seen > 0, "{compared} {ratio_failed} {unbuilt_seen}");
        assert!(not_copied > 0 && not_copied < compared, "{not_copied} of {compared}");
        // The retargeting did something: most records differ between the two targets.
        assert!(changed * 2 > compared, "{changed} of {compared}");
    }

    #[test]
    fn an_evaluation_is_two_words() {
        // A search's `evaluated` is filled with `Unknown` for every set it holds.
        assert_eq!(std::mem::size_of::<Eval>(), 2 * std::mem::size_of::<usize>());
    }

    #[test]
    fn a_kept_set_judged_at_a_new_target_is_its_fresh_evaluation_there() {
        // What the search reads of a kept set without copying it ([`Eval::Kept`]: feasibility,
        // the key before rating, the geometry the bound rates) and the copy it rates or
        // chooses, against the set's fresh evaluation at the new target, for every objective,
        // loud and quiet: the same bits (Debug prints every number exactly).
        let base = study();
        let sun = sun();
        let objectives = [
            SearchObjective::RatioError,
            SearchObjective::Size,
            SearchObjective::Strength,
            SearchObjective::Phasing,
            SearchObjective::HuntingTooth,
        ];
        let (mut compared, mut became_feasible, mut became_infeasible, mut key_moved) = (0, 0, 0, 0);
        for quiet in [false, true] {
            for objective in objectives {
                for (from, to, tol) in [(5.0, 5.013, 1.0), (5.2, 5.23, 0.5), (5.4, 5.1, 2.0)] {
                    let mut a = base.clone();
                    a.planetary.search_objective = objective;
                    a.planetary.target_ratio = from;
                    let mut b = a.clone();
                    b.planetary.target_ratio = to;
                    b.planetary.ratio_tolerance_pct = tol;
                    let mut run = || {
                        let range = a.planetary.planets..=a.planetary.planets_max;
                        for (seq, s) in slots(&a, range.clone()).into_iter().chain(slots(&b, range)).enumerate() {
                            let old = std::rc::Rc::new(candidate_rated(&a, s.teeth, s.planets, &sun, None));
                            if fails_whatever_the_ratio(&old) {
                                continue;
                            }
                            let fresh = candidate_rated(&b, s.teeth, s.planets, &sun, None);
                            let e = kept(&b, &old);
                            let at = format!("{objective:?} {:?} {from} -> {to}", s.teeth);
                            assert!(matches!(e, Eval::Kept(..)), "{at}");
                            assert_eq!(e.feasible(), fresh.feasible, "{at}");
                            let key = e.unrated_key(&b, seq).map(|k| format!("{k:?}"));
                            assert_eq!(key, Some(format!("{:?}", RankKey::of(&fresh, seq))), "{at}");
                            assert_eq!(format!("{:?}", e.candidate(&b)), format!("{:?}", Some(&fresh)), "{at}");
                            // The bound rates the kept set's geometry: that of the fresh one.
                            let geometry = |g: &GearSet| {
                                format!("{:?}", (&g.sun, &g.planet, &g.ring, &g.sun_planet, &g.planet_ring, g.planets))
                            };
                            assert_eq!(e.gear_set().map(geometry), fresh.gear_set.as_ref().map(geometry), "{at}");
                            compared += 1;
                            became_feasible += usize::from(fresh.feasible && !old.feasible);
                            became_infeasible += usize::from(!fresh.feasible && old.feasible);
                            key_moved += usize::from(key != Some(format!("{:?}", RankKey::of(&old, seq))));
                        }
                    };
                    if quiet { crate::with_quiet(&mut run) } else { run() }
                }
            }
        }
        // The targets move sets across the tolerance both ways, and the keys with them.
        assert!(
            compared > 1000 && became_feasible > 0 && became_infeasible > 0,
            "{compared} {became_feasible} {became_infeasible}"
        );
        assert!(key_moved * 2 > compared, "{key_moved} of {compared}");
    }

    #[test]
    fn the_ring_band_is_the_library_ceil_and_floor_s() {
        // The fresh computation: the band as the search computed it with `ceil` and `floor`.
        let library = |zs: u32, i: f64, tol: f64| {
            let zsf = f64::from(zs);
            (
                (zsf * (i * (1.0 - tol) - 1.0)).ceil().max(f64::from(zs + 6)) as u32,
                (zsf * (i * (1.0 + tol) - 1.0)).floor() as u32,
            )
        };
        // Whole and fractional products, negative, NaN, infinite and beyond u32 (a design built
        // in code may give any ratio and tolerance), and the neighbours of each by one ulp.
        let mut ratios = vec![0.0, 0.5, 1.0, 1.000_000_000_1, 2.0, 5.0, 5.1, 6.35, 7.0, 20.0, 1e9, 1e12];
        ratios.extend([-3.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN_POSITIVE]);
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..2000 {
            // xorshift: ratios from 0 to 25.
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            ratios.push((x >> 11) as f64 / (1u64 << 53) as f64 * 25.0);
        }
        let ulps =
            |v: f64| [v, f64::from_bits(v.to_bits().wrapping_add(1)), f64::from_bits(v.to_bits().wrapping_sub(1))];
        let tols = [0.0, 0.001, 0.01, 0.2, 1.0, 2.5, -0.3, f64::NAN, f64::INFINITY];
        let mut n = 0;
        for zs in [1, 3, 17, 18, 40, 60, 1000, 123_456, 999_999_999] {
            for &i in &ratios {
                for i in ulps(i) {
                    for &tol in &tols {
                        for tol in ulps(tol) {
                            assert_eq!(ring_band(zs, i, tol), library(zs, i, tol), "z_sun {zs}, i {i:e}, tol {tol:e}");
                            n += 1;
                        }
                    }
                }
            }
        }
        assert!(n > 400_000);
        // Products that are whole numbers: the band's ends themselves (6.35 · 20 − 20 = 107).
        assert_eq!(ring_band(20, 6.35, 0.0), library(20, 6.35, 0.0));
        assert_eq!(ring_band(17, 6.0, 0.0), (85, 85));
    }

    #[test]
    fn the_heap_keys_order_as_total_cmp_and_give_back_their_numbers() {
        // Every pair of a spread of numbers (both zeros, subnormals, infinities, NaNs of either
        // sign, the quantised values of the search): the integers compare as total_cmp does,
        // and each gives back its number's bits.
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -f64::MIN_POSITIVE / 4.0,
            -0.0,
            0.0,
            f64::MIN_POSITIVE / 4.0,
            1.0,
            q(0.3141),
            q(0.3142),
            1e21,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for a in xs {
            assert_eq!(from_total_order(total_order(a)).to_bits(), a.to_bits(), "{a}");
            for b in xs {
                assert_eq!(total_order(a).cmp(&total_order(b)), a.total_cmp(&b), "{a} {b}");
            }
        }
        // q rounds as f64::round: halves away from zero, and −0.4e-9 to −0.
        for x in [0.5e-9, -0.5e-9, 1.5e-9, 2.5e-9, -0.4e-9, 0.123_456_789_5, 999.999_999_999_5, 2e6] {
            assert_eq!(q(x).to_bits(), (x * 1e9).round().to_bits(), "{x}");
        }
    }

    #[test]
    fn the_evaluation_key_holds_every_input_but_the_ratio() {
        let d = study();
        let sun = sun();
        let key = |d: &Design, s: &SunLoad| evaluation_key(d, s);
        let k0 = key(&d, &sun);
        // The ratio's target and tolerance are not in it (a kept set is retargeted).
        let mut x = d.clone();
        x.planetary.target_ratio = 5.123;
        x.planetary.ratio_tolerance_pct = 3.0;
        assert_eq!(key(&x, &sun), k0);
        // Each input an evaluation reads is: the planetary section, the basic rack, the
        // module sizing, the sun torque and the quietness.
        type Change = Box<dyn Fn(&mut Design)>;
        let changes: Vec<(&str, Change)> = vec![
            ("helix", Box::new(|d| d.planetary.helix_angle_deg = Some(14.0))),
            ("planets", Box::new(|d| d.planetary.planets_max = 4)),
            ("module", Box::new(|d| d.planetary.normal_module_mm = Some(2.0))),
            ("face width", Box::new(|d| d.planetary.face_width_sun_mm = Some(30.0))),
            ("shift", Box::new(|d| d.planetary.profile_shift_planet = 0.1)),
            ("objective", Box::new(|d| d.planetary.search_objective = SearchObjective::Size)),
            ("gap", Box::new(|d| d.planetary.min_planet_tip_gap_mm = 2.5)),
            ("rack", Box::new(|d| d.basic_rack.addendum_coefficient = 0.9)),
            ("root radius", Box::new(|d| d.basic_rack.root_radius_coefficient = 0.3)),
            ("k_m", Box::new(|d| d.module_sizing.k_m += 0.5)),
            ("sigma", Box::new(|d| d.module_sizing.sigma_flim_mpa += 1.0)),
        ];
        for (what, change) in &changes {
            let mut x = d.clone();
            change(&mut x);
            assert_ne!(key(&x, &sun), k0, "{what}");
        }
        // A change in the last bit of a number is a change.
        let mut x = d.clone();
        x.planetary.normal_pressure_angle_deg = f64::from_bits(x.planetary.normal_pressure_angle_deg.to_bits() + 1);
        assert_ne!(key(&x, &sun), k0, "α_n, one bit");
        let other = SunLoad { torque_nm: f64::from_bits(sun.torque_nm.to_bits() + 1), ..sun.clone() };
        assert_ne!(key(&d, &other), k0, "sun torque");
        assert_ne!(crate::with_quiet(|| key(&d, &sun)), k0, "quiet");
    }

    #[test]
    fn a_set_skipped_by_its_bound_is_one_the_whole_rating_ranks_after_the_best() {
        // A gate whose margins are made up from the tooth counts (some sets pass, some miss),
        // and whose bound is either exact or none (every feasible set of a group rated whole):
        // both choose the same set, to its margins, and the exact bound rates fewer sets whole.
        // A bound below the margin (which `Gate::bound` must never be) chooses another set.
        use std::cell::Cell;
        let margin = |g: &GearSet| {
            let m = f64::from((g.teeth.sun * 7 + g.teeth.planet * 3 + g.planets) % 13) / 6.0;
            StrengthMargin { contact: m, bending: 1.05 * m }
        };
        let base = study();
        let sun = sun();
        let (mut whole_exact, mut whole_none, mut differs) = (0, 0, 0);
        // Every objective (review-19 M1: strength and phasing were left out).
        for objective in [
            SearchObjective::RatioError,
            SearchObjective::HuntingTooth,
            SearchObjective::Size,
            SearchObjective::Strength,
            SearchObjective::Phasing,
        ] {
            for step in 0..25 {
                let mut d = base.clone();
                d.planetary.search_objective = objective;
                d.planetary.target_ratio = 5.0 + 0.08 * f64::from(step);
                d.planetary.planets_max = 4;
                let run = |bound: &dyn Fn(f64) -> Option<f64>, whole: &Cell<usize>| {
                    let rate = |g: &GearSet| {
                        whole.set(whole.get() + 1);
                        (Some(margin(g)), Some(0))
                    };
                    let bound = |g: &GearSet, _: usize| bound(margin(g).contact);
                    let gate = Gate { rate: &rate, bound: &bound };
                    let (c, _) = Memo::new(&d).best(&d, &sun, Some(&gate));
                    c.map(|c| (c.teeth, c.planets, c.strength.map(|m| m.contact.to_bits())))
                };
                let (exact, none, low) = (Cell::new(0), Cell::new(0), Cell::new(0));
                let chosen = run(&Some, &exact);
                assert_eq!(chosen, run(&|_| None, &none), "{objective:?} i = {}", d.planetary.target_ratio);
                differs += usize::from(chosen != run(&|m| Some(m - 0.2), &low));
                whole_exact += exact.get();
                whole_none += none.get();
            }
        }
        assert!(whole_exact < whole_none, "{whole_exact} rated whole with the bound, {whole_none} without");
        assert!(differs > 0);
    }

    #[test]
    fn the_ratio_error_walk_s_fallback_ranks_and_chooses_as_the_walk() {
        // review-18b F2: where `Runs::of` refuses a search (a target or tolerance that is not
        // finite, a ratio of 0 or below, a band reaching 10^9 rings), the memo ranks the
        // ratio-error sets by the heap of all their keys. Runs::of refuses exactly those; and
        // the fallback (taken here on the study's searches, which the walk accepts) pops the
        // sets in the walk's order, each with its numbers to the bit, and chooses the walk's set.
        let base = study();
        let sun = sun();
        let refused = |f: &dyn Fn(&mut Design)| {
            let mut d = base.clone();
            f(&mut d);
            Runs::of(&d, d.planetary.planets..=d.planetary.planets_max).is_none()
        };
        assert!(!refused(&|_| {}), "the study's search is walked");
        assert!(refused(&|d| d.planetary.target_ratio = f64::NAN));
        assert!(refused(&|d| d.planetary.target_ratio = 0.0));
        assert!(refused(&|d| d.planetary.target_ratio = -6.0));
        assert!(refused(&|d| d.planetary.ratio_tolerance_pct = f64::INFINITY));
        // max z_sun · i · (1 + tol) reaches 10^9: 2·10^8 · 5 · 1.01.
        assert!(refused(&|d| (d.planetary.max_sun_teeth, d.planetary.target_ratio) = (200_000_000, 5.0)));
        // A sun of 10^9 teeth whose band stays below 10^9 rings (i (1 + tol) < 1): the u32 guard.
        assert!(refused(&|d| (d.planetary.max_sun_teeth, d.planetary.target_ratio) = (1_000_000_000, 0.5)));
        for (target, tol, planets, planets_max) in
            [(5.3, 1.0, 3, 3), (6.0, 2.0, 3, 5), (6.35, 1.0, 3, 3), (7.77, 5.0, 2, 4)]
        {
            let mut d = base.clone();
            d.planetary.search_objective = SearchObjective::RatioError;
            d.planetary.target_ratio = target;
            d.planetary.ratio_tolerance_pct = tol;
            (d.planetary.planets, d.planetary.planets_max) = (planets, planets_max);
            let mut walk = Memo::walked(&d, true);
            let mut sorted = Memo::walked(&d, false);
            assert!(matches!(walk.pending, Pending::Runs(_)) && matches!(sorted.pending, Pending::Sets { .. }));
            assert_eq!(walk.len(), sorted.len(), "{target}");
            assert!(walk.len() > 20, "{target}");
            let bits = |(seq, s, g): (usize, Slot, (f64, f64))| {
                (seq, s.teeth, s.planets, s.ratio_error_pct.to_bits(), g.0.to_bits(), g.1.to_bits())
            };
            for k in 0..walk.len() {
                assert_eq!(walk.ranked(k).map(bits), sorted.ranked(k).map(bits), "{target}: set {k}");
            }
            assert!(walk.ranked(walk.len()).is_none() && sorted.ranked(sorted.len()).is_none());
            let chosen = |mut m: Memo| format!("{:?}", m.best(&d, &sun, None));
            assert_eq!(chosen(Memo::walked(&d, false)), chosen(Memo::walked(&d, true)), "{target}");
        }
    }

    #[test]
    fn the_memo_ranks_as_a_stable_sort_and_chooses_as_a_fresh_search() {
        // The heap pops the sets in the order a stable sort of (score, |ratio error|) gives;
        // and a search over neighbouring ratios, with this thread's kept evaluations, chooses
        // what a search without them chooses, to the bit.
        let base = study();
        let sun = sun();
        // The ratio-error objective merges runs walked from the target (`Runs`): targets whose
        // band holds a ratio exactly (6.0 = 1 + 75/15), wide and narrow bands, several planets.
        let cases = [
            (SearchObjective::RatioError, 5.3, 1.0, 3, 3),
            (SearchObjective::RatioError, 6.0, 2.0, 3, 5),
            (SearchObjective::RatioError, 4.1234, 0.3, 3, 3),
            (SearchObjective::RatioError, 7.77, 5.0, 2, 4),
            (SearchObjective::HuntingTooth, 5.3, 1.0, 3, 3),
        ];
        for (objective, target, tol, planets, planets_max) in cases {
            let mut d = base.clone();
            d.planetary.search_objective = objective;
            d.planetary.target_ratio = target;
            d.planetary.ratio_tolerance_pct = tol;
            (d.planetary.planets, d.planetary.planets_max) = (planets, planets_max);
            let mut m = Memo::new(&d);
            assert_eq!(matches!(m.pending, Pending::Runs(_)), objective == SearchObjective::RatioError);
            let s = slots(&d, d.planetary.planets..=d.planetary.planets_max);
            assert!(s.len() > 20, "{target}");
            assert_eq!(m.len(), s.len(), "{target}");
            let mut sorted: Vec<usize> = (0..s.len()).collect();
            let key =
                |i: usize| (q(score_before_build(objective, &s[i]).unwrap_or(0.0)), q(s[i].ratio_error_pct.abs()));
            sorted.sort_by(|a, b| key(*a).0.total_cmp(&key(*b).0).then(key(*a).1.total_cmp(&key(*b).1)));
            let popped: Vec<(usize, Slot, (f64, f64))> = (0..s.len()).map(|k| m.ranked(k).unwrap()).collect();
            assert_eq!(popped.iter().map(|p| p.0).collect::<Vec<_>>(), sorted, "{objective:?} {target}");
            for (seq, slot, group) in popped {
                let want = &s[seq];
                assert_eq!((slot.teeth, slot.planets), (want.teeth, want.planets), "{target}");
                assert_eq!(slot.ratio_error_pct.to_bits(), want.ratio_error_pct.to_bits(), "{target}");
                assert_eq!([group.0.to_bits(), group.1.to_bits()], [key(seq).0.to_bits(), key(seq).1.to_bits()]);
            }
            assert!(m.ranked(s.len()).is_none());
        }
        let (mut built_warm, mut built_fresh) = (0, 0);
        for step in 0..40 {
            let mut d = base.clone();
            d.planetary.target_ratio = 5.0 + 0.002 * f64::from(step);
            // Kept sets within a sweep's reuse only; outside it the search evaluates afresh.
            let (warm, built) = crate::quiet::with_reuse(|| Memo::new(&d).best(&d, &sun, None));
            built_warm += built;
            let (fresh, built) = Memo::new(&d).best(&d, &sun, None);
            built_fresh += built;
            assert_eq!(format!("{warm:?}"), format!("{fresh:?}"), "i = {}", d.planetary.target_ratio);
        }
        // Neighbouring ratios mostly search the same sets (the test would not tell otherwise).
        assert!(built_warm * 3 < built_fresh, "{built_warm} sets built with the kept ones, {built_fresh} without");
    }
}
