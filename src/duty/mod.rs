//! Life over the duty: load spectra, Palmgren–Miner summation per gear, flank and root
//! (ISO 6336-6:2019), the equivalent safety factor, the life in hours, the static check at the
//! peak, and the wear life of the clutches and brake over the same duty.
//!
//! References: ISO 6336-6:2019 (clause 5, linear damage accumulation; Annex A, load spectra;
//! Annex C, the worked example this module is validated against); ISO 6336-2:2006 and
//! ISO 6336-3:2006 (the life factors Z_NT, Y_NT and the permissible stresses the S–N curves are
//! built from, through [`crate::rating::rate_pair`] and [`crate::rating::life`]).
//!
//! Method. Each bin of a spectrum is rated once by the rating stage at its own torque and speed
//! (so K_v and K_Hβ, which depend on the load, are the bin's own), with K_A =
//! `duty.application_factor`. The gear's S–N curve is log-log linear between the static point
//! (N_static), the knee (N_ref) and 10^10 cycles, from the same life curves the rating uses (see
//! [`crate::design::duty::SnCurve`] for the two ways of placing it). A bin's permissible cycles
//! N_i are where the curve meets its stress; its damage is U_i = n_i / N_i; a bin at or below a
//! flat endurance limit adds nothing. The damage sum D = Σ U_i (ISO 6336-6:2019 Eq. (1)). The
//! **equivalent safety** S is the factor on every bin's stress at which D reaches 1 (Annex C);
//! the **life** is the duty's hours divided by D at the actual stresses (S = 1).
//!
//! Spectra from a time history. [`time_at_level`] turns a sampled torque and speed history into
//! bins by time at level: a tooth sees one load cycle per revolution whatever the torque does
//! between, so the damage of a gear flank or root follows the revolutions spent at each torque
//! level (the load-duration distribution of ISO 6336-6:2019 Annex A), not the torque reversals a
//! rainflow count of a shaft would find. A drivetrain's `[[duty.shares]] manoeuvre = "..."`
//! runs the simulation stage and counts its sun torque this way
//! (`stage::simulated_points`).

pub mod devices;
pub mod pair;
pub mod stage;

use serde::Serialize;

use crate::design::duty::SnCurve;
use crate::rating::life::{self, BeyondEndurance, LifeCurve};

/// Cycles at the far end of the ISO 6336-2/-3 life curves, where the rating holds the life
/// factors at their floor.
pub const N_FAR: f64 = life::LONG_LIFE_CYCLES;

/// One bin of a load spectrum on a member: a torque level, its speed and the time at it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectrumBin {
    /// Label shown in reports (a bin number, a load case and side).
    pub label: String,
    /// Torque of the member, N·m (the bin's upper edge for a class).
    pub torque_nm: f64,
    /// Speed of the member, 1/min.
    pub speed_rpm: f64,
    /// Time at this level over the duty, h.
    pub hours: f64,
}

/// A load spectrum: bins of one member's torque with the time at each.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectrum {
    /// The member the torques and speeds are of (`pinion`, `sun`, ...).
    pub member: String,
    /// The bins, in any order.
    pub bins: Vec<SpectrumBin>,
}

/// Counts a sampled history into `classes` equal torque classes by time at level
/// (ISO 6336-6:2019 Annex A): each sample interval adds its duration to the class of its mean
/// torque (magnitude), and the class's speed is the time-weighted mean speed. Each class is
/// rated at its upper edge, as ISO 6336-6:2019 Table C.2 does. `t_s`, `torque_nm` and
/// `speed_rpm` are equally long and `t_s` rises; intervals of zero length add nothing.
pub fn time_at_level(member: &str, t_s: &[f64], torque_nm: &[f64], speed_rpm: &[f64], classes: usize) -> Spectrum {
    let n = t_s.len().min(torque_nm.len()).min(speed_rpm.len());
    let classes = classes.max(1);
    let mut top = 0.0f64;
    for &t in &torque_nm[..n] {
        if t.is_finite() {
            top = top.max(t.abs());
        }
    }
    let mut time = vec![0.0; classes];
    let mut speed_time = vec![0.0; classes];
    for i in 1..n {
        let dt = t_s[i] - t_s[i - 1];
        let tq = 0.5 * (torque_nm[i].abs() + torque_nm[i - 1].abs());
        let sp = 0.5 * (speed_rpm[i].abs() + speed_rpm[i - 1].abs());
        if !(dt > 0.0 && tq.is_finite() && sp.is_finite()) || top <= 0.0 {
            continue;
        }
        let k = (((tq / top) * classes as f64).ceil() as usize).clamp(1, classes) - 1;
        time[k] += dt;
        speed_time[k] += sp * dt;
    }
    let bins = (0..classes)
        .rev()
        .filter(|&k| time[k] > 0.0)
        .map(|k| SpectrumBin {
            label: format!("{:.0}–{:.0} N·m", top * k as f64 / classes as f64, top * (k + 1) as f64 / classes as f64),
            torque_nm: top * (k + 1) as f64 / classes as f64,
            speed_rpm: speed_time[k] / time[k],
            hours: time[k] / crate::units::S_PER_H,
        })
        .collect();
    Spectrum { member: member.to_string(), bins }
}

/// Which damage a life is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// Pitting of the flank (ISO 6336-2).
    Flank,
    /// Tooth root breakage (ISO 6336-3).
    Root,
}

impl Failure {
    /// `flank` or `root`.
    pub fn as_str(self) -> &'static str {
        match self {
            Failure::Flank => "flank",
            Failure::Root => "root",
        }
    }
}

/// An S–N curve, log-log linear between its points: the static point, the knee and N_FAR;
/// below the static point either flat (the single rating's static limb) or the limited-life
/// line continued (ISO 6336-6:2019 Annex C); flat beyond N_FAR, where the rating holds the
/// life factors at their floor (ISO 6336-2:2006 Table 2 and ISO 6336-3:2006 Table 3 end there).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SnPoints {
    /// N_static.
    pub n_static: f64,
    /// Strength at N_static, N/mm².
    pub sigma_static_mpa: f64,
    /// N_ref, the knee.
    pub n_knee: f64,
    /// The end of the flat stretch after the knee (equal to `n_knee` without one; 10^9 on the
    /// curve for limited pitting, ISO 6336-2:2006 Table 2).
    pub n_plateau_end: f64,
    /// Strength at the knee (the endurance strength), N/mm².
    pub sigma_knee_mpa: f64,
    /// Strength at N_FAR cycles, N/mm² (equal to the knee's when the curve is flat beyond it).
    pub sigma_far_mpa: f64,
    /// Whether the limited-life line continues below N_static.
    pub extended_below_static: bool,
}

impl SnPoints {
    /// Exponent of the limited-life line, log(σ_st/σ_ref) / log(N_ref/N_st).
    fn limited_slope(&self) -> f64 {
        (self.sigma_static_mpa / self.sigma_knee_mpa).ln() / (self.n_knee / self.n_static).ln()
    }

    /// Exponent beyond the knee (0 when flat).
    fn beyond_slope(&self) -> f64 {
        (self.sigma_knee_mpa / self.sigma_far_mpa).ln() / (N_FAR / self.n_plateau_end).ln()
    }

    /// Whether the curve stays at the endurance strength beyond the knee.
    pub fn flat_beyond_knee(&self) -> bool {
        self.sigma_far_mpa >= self.sigma_knee_mpa
    }

    /// The strength at `n` cycles, N/mm².
    pub(crate) fn strength_mpa(&self, n: f64) -> f64 {
        self.strength_with(n, || self.limited_slope(), || self.beyond_slope())
    }

    /// [`SnPoints::strength_mpa`] with the curve's exponents given or found when needed (the
    /// same arithmetic, the same values).
    fn strength_with(&self, n: f64, limited_slope: impl FnOnce() -> f64, beyond_slope: impl FnOnce() -> f64) -> f64 {
        if n <= self.n_static && !self.extended_below_static {
            self.sigma_static_mpa
        } else if n <= self.n_knee {
            self.sigma_knee_mpa * (self.n_knee / n.max(1.0)).powf(limited_slope())
        } else if n <= self.n_plateau_end {
            self.sigma_knee_mpa
        } else {
            self.sigma_knee_mpa * (self.n_plateau_end / n.min(N_FAR)).powf(beyond_slope())
        }
    }

    /// Whether `other` is this curve to the bit (so that its exponents are these: every field
    /// named, so that a field added must be compared).
    fn same_bits(&self, other: &SnPoints) -> bool {
        let SnPoints {
            n_static,
            sigma_static_mpa,
            n_knee,
            n_plateau_end,
            sigma_knee_mpa,
            sigma_far_mpa,
            extended_below_static,
        } = *other;
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        same(self.n_static, n_static)
            && same(self.sigma_static_mpa, sigma_static_mpa)
            && same(self.n_knee, n_knee)
            && same(self.n_plateau_end, n_plateau_end)
            && same(self.sigma_knee_mpa, sigma_knee_mpa)
            && same(self.sigma_far_mpa, sigma_far_mpa)
            && self.extended_below_static == extended_below_static
    }

    /// Cycles to failure at stress `sigma` (ISO 6336-6:2019: the S–N curve read at the bin's
    /// stress). None: at or below a flat endurance limit (or the floor at N_FAR), no damage.
    /// One: above a flat static limb the tooth breaks (or pits) at its first load cycle (the
    /// static check reports it), so the damage stays finite and the life short.
    pub fn permissible_cycles(&self, sigma: f64) -> Option<f64> {
        self.cycles_with(sigma, self.limited_slope(), self.beyond_slope()).map(|(n, _)| n)
    }

    /// [`SnPoints::permissible_cycles`] with the curve's two exponents given (computed once by
    /// a caller that reads the curve many times: the same arithmetic, the same values), and
    /// with the local slope −d ln N / d ln σ of the curve there (0 where N is held at 1).
    fn cycles_with(&self, sigma: f64, limited_slope: f64, beyond_slope: f64) -> Option<(f64, f64)> {
        if sigma <= 0.0 {
            return None;
        }
        if sigma > self.sigma_knee_mpa {
            if sigma > self.sigma_static_mpa && !self.extended_below_static {
                return Some((1.0, 0.0));
            }
            let p = limited_slope;
            if p <= 0.0 {
                return Some((1.0, 0.0));
            }
            let n = self.n_knee * (self.sigma_knee_mpa / sigma).powf(1.0 / p);
            Some(if n >= 1.0 { (n, 1.0 / p) } else { (n.max(1.0), 0.0) })
        } else {
            let p = beyond_slope;
            if p <= 0.0 || sigma <= self.sigma_far_mpa {
                None
            } else {
                Some((self.n_plateau_end * (self.sigma_knee_mpa / sigma).powf(1.0 / p), 1.0 / p))
            }
        }
    }
}

/// The points of an S–N curve from the rating's own strength at the knee and its life curve:
/// the Annex C curve puts the life factor on the endurance strength at every N.
pub(crate) fn annex_c_points(curve: &LifeCurve, beyond: BeyondEndurance, sigma_knee_mpa: f64) -> SnPoints {
    SnPoints {
        n_static: curve.n_static,
        sigma_static_mpa: sigma_knee_mpa * life::factor(curve, curve.n_static, beyond),
        n_knee: curve.n_ref,
        n_plateau_end: curve.n_ref,
        sigma_knee_mpa,
        sigma_far_mpa: sigma_knee_mpa * life::factor(curve, N_FAR, beyond),
        extended_below_static: true,
    }
}

/// The Annex C curve of ISO 6336-2:2006 Table 2's line for St, V, GGG, GTS, Eh and IF "when
/// limited pitting is permitted": Z_NT = 1.6 up to 6·10^5 cycles, 1.0 from 10^7 to 10^9, then
/// 0.85 at 10^10 (1.0 when flat beyond the knee). The rating's single rating has only the
/// curve for no pitting; this one serves the duty (`duty.pitting = "limited"`).
pub(crate) fn limited_pitting_points(beyond: BeyondEndurance, sigma_knee_mpa: f64) -> SnPoints {
    SnPoints {
        n_static: 6e5,
        sigma_static_mpa: 1.6 * sigma_knee_mpa,
        n_knee: 1e7,
        n_plateau_end: 1e9,
        sigma_knee_mpa,
        sigma_far_mpa: match beyond {
            BeyondEndurance::Flat => sigma_knee_mpa,
            BeyondEndurance::Descending => life::LONG_LIFE_FLOOR * sigma_knee_mpa,
        },
        extended_below_static: true,
    }
}

/// One bin as a gear sees it: its cycles, its stress at S = 1 and its S–N curve.
#[derive(Debug, Clone, Serialize)]
pub struct BinLoad {
    /// The bin's label.
    pub label: String,
    /// The spectrum member's torque, N·m.
    pub torque_nm: f64,
    /// The spectrum member's speed, 1/min.
    pub speed_rpm: f64,
    /// Time over the duty, h.
    pub hours: f64,
    /// The gear's load cycles over the duty.
    pub cycles: f64,
    /// σ_H or σ_F at the bin's load, N/mm².
    pub stress_mpa: f64,
    /// K_Hβ used (the bin's own, or given).
    pub k_h_beta: f64,
    /// K_Hβ computed by ISO 6336-1 when a given value replaced it.
    pub k_h_beta_computed: Option<f64>,
    /// K_v of the bin.
    pub k_v: f64,
    /// K_Hα of the bin (it rises above 1 at light loads).
    pub k_h_alpha: f64,
    /// The S–N curve at the bin's speed.
    pub curve: SnPoints,
}

/// One bin's result.
#[derive(Debug, Clone, Serialize)]
pub struct BinResult {
    /// The bin as rated.
    #[serde(flatten)]
    pub load: BinLoad,
    /// N_i at the actual stress (None: below a flat endurance limit).
    pub permissible_cycles: Option<f64>,
    /// U_i = n_i / N_i at the actual stress.
    pub damage: f64,
    /// σ · S at the equivalent safety, N/mm² (Table C.2's σ_H · S_H).
    pub stress_at_safety_mpa: f64,
    /// σ · S / σ_knee: the life factor (Z_NT or Y_NT on the Annex C curve) at N_i.
    pub life_factor_at_safety: f64,
    /// N_i at the equivalent safety.
    pub permissible_cycles_at_safety: Option<f64>,
    /// U_i at the equivalent safety.
    pub damage_at_safety: f64,
}

/// One gear's life for one kind of damage over the duty.
#[derive(Debug, Clone, Serialize)]
pub struct Life {
    /// Flank or root.
    pub failure: Failure,
    /// Every bin.
    pub bins: Vec<BinResult>,
    /// D = Σ n_i / N_i at the actual stresses.
    pub damage_sum: f64,
    /// The factor on every stress at which D reaches 1 (ISO 6336-6:2019 Annex C); None when no
    /// factor up to 10^6 damages the gear (no bin has cycles).
    pub equivalent_safety: Option<f64>,
    /// D at the equivalent safety (1 unless a flat endurance limit makes it jump).
    pub damage_sum_at_safety: f64,
    /// S_min.
    pub min_safety: f64,
    /// Hours of the duty.
    pub duty_h: f64,
    /// Hours until D reaches 1 (None: no bin damages the gear).
    pub life_h: Option<f64>,
    /// The bin with the largest damage (None: no damage).
    pub governing_bin: Option<String>,
    /// Bins whose stress exceeds the static strength (the static check covers them).
    pub above_static: Vec<String>,
}

impl Life {
    /// Whether the equivalent safety reaches S_min.
    pub fn pass(&self) -> bool {
        self.equivalent_safety.is_none_or(|s| s >= self.min_safety)
    }
}

/// D = Σ n_i / N_i(S σ_i).
pub fn damage_sum(bins: &[BinLoad], s: f64) -> f64 {
    bins.iter().map(|b| damage(b, s)).sum()
}

fn damage(b: &BinLoad, s: f64) -> f64 {
    if b.cycles <= 0.0 {
        return 0.0;
    }
    match b.curve.permissible_cycles(s * b.stress_mpa) {
        None => 0.0,
        Some(n) => b.cycles / n.max(1.0),
    }
}

/// What Miner's sums read of a bin besides its cycles and hours, found once from its stress
/// and curve (in a sweep kept with the bin's rating, which the hours do not change: see
/// `stage::rated_bins`): its curve's exponents, its permissible cycles at its stress, and the
/// logarithms [`log_bracket_from`] reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BinPrep {
    limited_slope: f64,
    beyond_slope: f64,
    /// 1 / `limited_slope` and 1 / `beyond_slope`.
    k_limited: f64,
    k_beyond: f64,
    /// N at the bin's stress, as [`SnPoints::permissible_cycles`] gives it.
    permissible_cycles: Option<f64>,
    /// ln(σ_knee / σ), ln N_knee and ln of the plateau's end.
    ln_ratio: f64,
    ln_knee: f64,
    ln_plateau_end: f64,
}

/// Each bin's [`BinPrep`]: a pure function of its stress and curve; a run of bins on the same
/// curve (the bins of one gear share it but for their speed's factors) takes the curve's
/// exponents and logarithms once, the same values (four logarithms a curve instead of a bin).
pub(crate) fn bin_preps(bins: &[BinLoad]) -> Vec<BinPrep> {
    let mut out: Vec<BinPrep> = Vec::with_capacity(bins.len());
    for (i, b) in bins.iter().enumerate() {
        let c = &b.curve;
        let (limited_slope, beyond_slope, ln_knee, ln_plateau_end) = match i.checked_sub(1) {
            Some(j) if bins[j].curve.same_bits(c) => {
                let p = &out[j];
                (p.limited_slope, p.beyond_slope, p.ln_knee, p.ln_plateau_end)
            }
            _ => {
                let ln_knee = c.n_knee.ln();
                let ln_pe = if c.n_plateau_end == c.n_knee { ln_knee } else { c.n_plateau_end.ln() };
                (c.limited_slope(), c.beyond_slope(), ln_knee, ln_pe)
            }
        };
        out.push(BinPrep {
            limited_slope,
            beyond_slope,
            k_limited: 1.0 / limited_slope,
            k_beyond: 1.0 / beyond_slope,
            permissible_cycles: c.cycles_with(b.stress_mpa, limited_slope, beyond_slope).map(|(n, _)| n),
            ln_ratio: (c.sigma_knee_mpa / b.stress_mpa).ln(),
            ln_knee,
            ln_plateau_end,
        });
    }
    out
}

/// A bin made ready for many damage sums: its curve's exponents computed once.
struct ReadyBin<'a> {
    bin: &'a BinLoad,
    prep: &'a BinPrep,
}

impl ReadyBin<'_> {
    /// [`damage`] (the same arithmetic) and its derivative d U / d ln S.
    fn damage(&self, s: f64) -> (f64, f64) {
        let b = self.bin;
        if b.cycles <= 0.0 {
            return (0.0, 0.0);
        }
        match b.curve.cycles_with(s * b.stress_mpa, self.prep.limited_slope, self.prep.beyond_slope) {
            None => (0.0, 0.0),
            Some((n, slope)) => {
                let u = b.cycles / n.max(1.0);
                (u, u * slope)
            }
        }
    }
}

/// The equivalent safety: the largest S with D(S) ≤ 1 (ISO 6336-6:2019 Annex C: the factor on
/// every bin's stress at which the Miner sum, Eq. (1), reaches 1), defined as the bisection on
/// log S between 10^-6 and 10^6 to a relative width of 10^-12 finds it (D rises with S, with a
/// step where a flat endurance limit is crossed). None when no factor up to 10^6 damages the
/// gear (no bin has cycles).
///
/// How it is found (issue 14). On an S–N curve log-log linear piece by piece each damage U_i =
/// n_i/N_i(S σ_i) is a power of S, U_i ∝ S^(1/p) with p the exponent of the piece the bin is
/// on (ISO 6336-2:2006 and -3:2006's life factor lines), so ln D is a log-sum-exp in ln S:
/// Newton's method on ln D(ln S) = 0, with the derivative Σ U_i/p_i / D summed alongside,
/// lands on the root in one step where every bin shares an exponent (the closed form
/// S = D(1)^(−p)) and in a few where they differ, started where the most damaging bin alone
/// reaches D = 1 and kept inside the bracket found so far (a bisection step where it would
/// leave it). That gives a bracket [a, b] with D(a) ≤ 1 < D(b) of relative width 10^-14. The
/// bisection is then replayed step by step, every midpoint below a or above b decided by D's
/// monotonicity instead of a sum (a margin of 10^-14, a hundred times the sums' last-bit
/// rounding at the curves' exponents of 5 and more), those inside summed as before: the
/// result is the bisection's own, bit for bit, from 6 sums instead of 47 (the mean over the
/// nine Miner sums of designs/ngw-study.toml; 15 over the test's 3000 random spectra).
/// Where it can, the bracket is found first on logarithms (`log_bracket_from`: Halley's steps
/// with one `exp` a bin) and only checked by two exact sums;
/// the exact Newton above runs where that check fails or the steps do not settle.
pub fn equivalent_safety(bins: &[BinLoad]) -> Option<f64> {
    equivalent_safety_with(bins, &bin_preps(bins))
}

/// The bins ready for their sums, each with its [`BinPrep`].
fn ready_bins<'a>(bins: &'a [BinLoad], preps: &'a [BinPrep]) -> Vec<ReadyBin<'a>> {
    // One prep a bin: a shorter list would drop bins from every sum (review-17 F2).
    debug_assert_eq!(bins.len(), preps.len(), "one BinPrep a bin");
    bins.iter().zip(preps).map(|(b, p)| ReadyBin { bin: b, prep: p }).collect()
}

/// [`equivalent_safety`] with each bin's [`BinPrep`] given.
fn equivalent_safety_with(bins: &[BinLoad], preps: &[BinPrep]) -> Option<f64> {
    let ready = ready_bins(bins, preps);
    // In a sweep, the steps on logarithms start from an earlier variant's root of the same
    // stresses and curves (a start only: the result does not depend on it).
    let hint = crate::rating::reuse::on().then(|| Hint::of(&ready));
    let start = hint.as_ref().and_then(Hint::start);
    // The root found on logarithms and checked by two exact sums; else Newton on exact sums.
    if let Some(((a, b), root)) = log_bracket_from(&ready, start) {
        if let Some(h) = hint {
            h.keep(root);
        }
        return replay_bisection(&ready, Some(a), Some(b));
    }
    let (a, b) = newton_bracket(&ready);
    replay_bisection(&ready, a, b)
}

/// Where a sweep's next equivalent safety of the same bins' stresses and curves starts its
/// steps on logarithms (issue 14): a sweep of the life moves only the bins' cycles, each by
/// the same factor λ, so that ln D moves by ln λ and the root u = ln S by about −ln λ / (d ln D
/// / d u); from there one of Halley's steps settles, instead of two or three from where the
/// most damaging bin alone reaches D = 1. Only a start: the bracket it leads to is checked by
/// the exact sums as any other (and the exact Newton runs where it fails), and the replayed
/// bisection's value does not depend on it. A fingerprint of the bins' stresses and knee
/// strengths finds the slot; a wrong start costs steps, never a bit of the result.
struct Hint {
    /// The fingerprint (never 0: 0 marks an empty slot).
    print: u64,
    /// Σ n_i over the bins with cycles.
    cycles: f64,
}

/// A root found on logarithms: u = ln S and d ln D / d u there, with the bins' Σ n_i.
#[derive(Clone, Copy)]
struct KeptRoot {
    print: u64,
    u: f64,
    slope: f64,
    cycles: f64,
}

/// How many roots a thread keeps for starts (a stage's life has nine Miner sums).
const HINT_SLOTS: usize = 32;

thread_local! {
    static ROOTS: std::cell::RefCell<[KeptRoot; HINT_SLOTS]> = const {
        std::cell::RefCell::new([KeptRoot { print: 0, u: 0.0, slope: 0.0, cycles: 0.0 }; HINT_SLOTS])
    };
}

impl Hint {
    fn of(ready: &[ReadyBin]) -> Hint {
        let mix = |h: u64, x: u64| (h.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
        let mut print = ready.len() as u64;
        let mut cycles = 0.0;
        for r in ready {
            print = mix(mix(print, r.bin.stress_mpa.to_bits()), r.bin.curve.sigma_knee_mpa.to_bits());
            if r.bin.cycles > 0.0 {
                cycles += r.bin.cycles;
            }
        }
        Hint { print: print | 1, cycles }
    }

    fn slot(&self) -> usize {
        (self.print % HINT_SLOTS as u64) as usize
    }

    /// The start: the kept root of these stresses moved by the cycles' ratio (None when none
    /// is kept, or it gives no finite start).
    fn start(&self) -> Option<f64> {
        let k = ROOTS.with_borrow(|r| r[self.slot()]);
        let u = k.u - (self.cycles / k.cycles).ln() / k.slope;
        (k.print == self.print && k.slope > 0.0 && u.is_finite()).then_some(u)
    }

    /// Keeps `root` (u and the slope there) for the next start.
    fn keep(&self, (u, slope): (f64, f64)) {
        ROOTS.with_borrow_mut(|r| r[self.slot()] = KeptRoot { print: self.print, u, slope, cycles: self.cycles });
    }
}

/// Forgets the kept roots on this thread (with the sweep's other stores).
pub(crate) fn clear_hints() {
    ROOTS.with_borrow_mut(|r| r.iter_mut().for_each(|k| k.print = 0));
}

/// One bin's damage on logarithms: U = n / N(S σ) with N = exp(ln N), where on each piece of
/// the curve ln N is linear in ln S (the exponents of [`SnPoints::cycles_with`], the pieces
/// chosen by the same comparisons of S σ with the curve's strengths). Only an approximation of
/// the exact damage (its sums round otherwise): it finds where D reaches 1 with one `exp` a bin
/// instead of a `pow`, and two exact sums then show the root between their points (or not, and
/// the exact Newton runs). (It took ln n once a bin and U as exp(ln n − ln N), as accurate: a
/// logarithm a bin more, about 5 000 instructions of a variant's nine sums, issue 14.)
struct LogBin<'a> {
    ready: &'a ReadyBin<'a>,
    /// ln(σ_knee / σ).
    ln_ratio: f64,
    /// ln N_knee and ln of the end of the plateau.
    ln_knee: f64,
    ln_plateau_end: f64,
    /// 1/p of the limited-life line and of the line beyond the knee.
    k_limited: f64,
    k_beyond: f64,
}

impl<'a> LogBin<'a> {
    fn of(r: &'a ReadyBin<'a>) -> Self {
        let p = r.prep;
        LogBin {
            ready: r,
            ln_ratio: p.ln_ratio,
            ln_knee: p.ln_knee,
            ln_plateau_end: p.ln_plateau_end,
            k_limited: p.k_limited,
            k_beyond: p.k_beyond,
        }
    }
}

impl LogBin<'_> {
    /// U at S = exp(`u`) (`s`), as [`ReadyBin::damage`] finds it but for the rounding, and the
    /// exponent of S it is a power of there (d ln U / d ln S).
    fn damage(&self, s: f64, u: f64) -> (f64, f64) {
        let r = self.ready;
        let (b, c) = (r.bin, &r.bin.curve);
        if b.cycles <= 0.0 {
            return (0.0, 0.0);
        }
        let sigma = s * b.stress_mpa;
        if sigma <= 0.0 {
            return (0.0, 0.0);
        }
        if sigma > c.sigma_knee_mpa {
            if (sigma > c.sigma_static_mpa && !c.extended_below_static) || r.prep.limited_slope <= 0.0 {
                return (b.cycles, 0.0);
            }
            let ln_n = self.ln_knee + self.k_limited * (self.ln_ratio - u);
            if ln_n < 0.0 {
                return (b.cycles, 0.0);
            }
            let x = b.cycles / ln_n.exp();
            (x, self.k_limited)
        } else if r.prep.beyond_slope <= 0.0 || sigma <= c.sigma_far_mpa {
            (0.0, 0.0)
        } else {
            let ln_n = self.ln_plateau_end + self.k_beyond * (self.ln_ratio - u);
            let x = b.cycles / ln_n.exp();
            (x, self.k_beyond)
        }
    }

    /// ln of the factor at which this bin alone reaches U = 1 (its strength at its cycles over
    /// its stress, [`SnPoints::strength_with`] on logarithms).
    fn ln_alone(&self) -> f64 {
        let (b, c) = (self.ready.bin, &self.ready.bin.curve);
        let n = b.cycles;
        if n <= c.n_static && !c.extended_below_static {
            (c.sigma_static_mpa / b.stress_mpa).ln()
        } else if n <= c.n_knee {
            self.ln_ratio + self.ready.prep.limited_slope * (self.ln_knee - n.ln().max(0.0))
        } else if n <= c.n_plateau_end {
            self.ln_ratio
        } else {
            self.ln_ratio + self.ready.prep.beyond_slope * (self.ln_plateau_end - n.min(N_FAR).ln())
        }
    }
}

/// Half the relative width of the bracket [`log_bracket_from`] checks around the root it finds on
/// logarithms: the logarithms' rounding moves that root by a few 10^-16 (ln D's error of some
/// 10^-15 times p, below 1 on every curve).
const LOG_ROOT_WIDTH: f64 = 6e-15;

/// Halley's steps on logarithms before [`log_bracket_from`] gives up (the exact Newton then runs).
const LOG_STEPS: usize = 8;

/// The bracket [a, b] of the equivalent safety, b/a − 1 of about 10^-14, found by Newton's
/// method on the bins' damage on logarithms ([`LogBin`]: ln D(u) = 0 in u = ln S, from where
/// the most damaging bin alone reaches U = 1, Halley's steps until one is below 10^-6, after
/// which the next would be below 10^-16 on a smooth piece) and checked by two exact sums,
/// D(a) ≤ 1 < D(b). Near a step of D or a change of piece the settled point can be much
/// farther off (about 10^-12, or on the wrong side of a step: the steps can settle on the
/// piece above a step whose own root lies below it, review-17 F1); the check is what makes the
/// bracket sound. None when the steps do not settle (D's pieces can make them cycle), the root
/// is not strictly inside the bisection's range or the check fails (the logarithms' rounding
/// put the root outside, a NaN, a step of D at a flat endurance limit or at the knee): the
/// caller then finds it on exact sums. Two exact
/// sums and a few rounds of one `exp` a bin instead of about six sums of a `pow` a bin
/// (issue 14).
#[cfg(test)]
fn log_bracket(ready: &[ReadyBin]) -> Option<(f64, f64)> {
    log_bracket_from(ready, None).map(|(bracket, _)| bracket)
}

/// The bracket on logarithms with its steps started at u = `start` (ln S) where given and inside the
/// bisection's range, else where the most damaging bin alone reaches U = 1; with the bracket,
/// the root on logarithms and d ln D / d u at the last step (a start for the next: [`Hint`]).
fn log_bracket_from(ready: &[ReadyBin], start: Option<f64>) -> Option<((f64, f64), (f64, f64))> {
    let mut logs: Vec<LogBin> = Vec::with_capacity(ready.len());
    for r in ready {
        if !(r.bin.cycles > 0.0 && r.bin.stress_mpa > 0.0) {
            continue;
        }
        logs.push(LogBin::of(r));
    }
    // Safeguarded as the exact Newton is: a bisection step where Newton's would leave the
    // bracket found so far or D gives no step.
    let (mut lo, mut hi) = (S_LO_END.ln(), S_HI_END.ln());
    let mut u = match start {
        Some(s) if s > lo && s < hi => s,
        _ => {
            let alone = logs.iter().map(LogBin::ln_alone).fold(f64::INFINITY, f64::min);
            if alone > lo && alone < hi { alone } else { 0.0 }
        }
    };
    let mut slope = f64::NAN;
    let mut settled = false;
    for _ in 0..LOG_STEPS {
        #[cfg(test)]
        LOG_EVALUATIONS.with(|n| n.set(n.get() + 1));
        let s = u.exp();
        // D and its first two derivatives in u (each U_i is a power of S on its piece).
        let (d, d1, d2) = logs
            .iter()
            .map(|l| l.damage(s, u))
            .fold((0.0, 0.0, 0.0), |(d, d1, d2), (x, k)| (d + x, d1 + x * k, d2 + x * k * k));
        if d <= 1.0 {
            lo = u;
        } else {
            hi = u;
        }
        // Halley's step on f = ln D (cubic convergence; Newton's where every bin shares its
        // exponent, f'' = 0, and then onto the root at once).
        let newton = if d > 0.0 && d1 > 0.0 {
            let (f, f1) = (d.ln(), d1 / d);
            let f2 = d2 / d - f1 * f1;
            slope = f1;
            u - 2.0 * f * f1 / (2.0 * f1 * f1 - f * f2)
        } else {
            f64::NAN
        };
        if (newton - u).abs() < 1e-6 {
            (u, settled) = (newton, true);
            break;
        }
        if newton > lo && newton < hi {
            u = newton;
        } else {
            u = 0.5 * (lo + hi);
        }
    }
    let root = u.exp();
    let (a, b) = (root * (1.0 - LOG_ROOT_WIDTH), root * (1.0 + LOG_ROOT_WIDTH));
    if !(settled && a > S_LO_END && b < S_HI_END) {
        #[cfg(test)]
        LOG_BRACKETS.with(|n| n.set([n.get()[0], n.get()[1], n.get()[2] + 1]));
        return None;
    }
    let d = |s: f64| damage_and_slope(ready, s).0;
    let found = d(a) <= 1.0 && d(b) > 1.0;
    #[cfg(test)]
    LOG_BRACKETS.with(|n| n.set([n.get()[0] + usize::from(found), n.get()[1] + usize::from(!found), n.get()[2]]));
    found.then_some(((a, b), (u, slope)))
}

#[cfg(test)]
thread_local! {
    /// How many brackets on logarithms held their check, failed it, and were not checked (the
    /// steps did not settle, or settled outside the bisection's range), for the tests.
    static LOG_BRACKETS: std::cell::Cell<[usize; 3]> = const { std::cell::Cell::new([0, 0, 0]) };
    /// How many times the steps on logarithms summed D and its derivatives (for the tests).
    static LOG_EVALUATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// The lower end of [`equivalent_safety`]'s bisection on S.
const S_LO_END: f64 = 1e-6;
/// The upper end of [`equivalent_safety`]'s bisection on S.
const S_HI_END: f64 = 1e6;
/// Relative width below which [`equivalent_safety`]'s Newton bracket is closed, and the margin
/// by which a midpoint is decided without a sum.
const S_MARGIN: f64 = 1e-14;

/// D(S) and d D / d ln S over the ready bins.
fn damage_and_slope(ready: &[ReadyBin], s: f64) -> (f64, f64) {
    ready.iter().map(|b| b.damage(s)).fold((0.0, 0.0), |(d, dd), (u, du)| (d + u, dd + du))
}

/// The smallest `ratio` over the bins that have cycles and stress (infinity when none has).
fn smallest_over_loaded(ready: &[ReadyBin], ratio: impl Fn(&BinLoad) -> f64) -> f64 {
    ready
        .iter()
        .filter(|r| r.bin.cycles > 0.0 && r.bin.stress_mpa > 0.0)
        .map(|r| ratio(r.bin))
        .fold(f64::INFINITY, f64::min)
}

/// Newton's method on ln D(ln S) = 0, safeguarded by bisection: the bracket `a` (D ≤ 1) and
/// `b` (D > 1) of the points summed, each None where no sum fell on its side.
fn newton_bracket(ready: &[ReadyBin]) -> (Option<f64>, Option<f64>) {
    // Below the lowest onset, S σ_i at or below every bin's floor σ_far, D is 0.
    let onset = smallest_over_loaded(ready, |b| b.curve.sigma_far_mpa / b.stress_mpa);
    // Start where the most damaging bin alone would reach D = 1 (its strength at its cycles
    // over its stress): D is at least 1 there, and Newton from that side of a convex ln D
    // stays on it and converges.
    let alone = ready
        .iter()
        .filter(|r| r.bin.cycles > 0.0 && r.bin.stress_mpa > 0.0)
        .map(|r| {
            r.bin.curve.strength_with(r.bin.cycles, || r.prep.limited_slope, || r.prep.beyond_slope) / r.bin.stress_mpa
        })
        .fold(f64::INFINITY, f64::min);
    let (mut a, mut b): (Option<f64>, Option<f64>) = (None, None);
    let mut s = if alone > S_LO_END && alone < S_HI_END { alone } else { 1.0 };
    // Newton's step is taken while it shrinks at least as fast as bisection's, else a
    // bisection step (`rtsafe`, Press et al., Numerical Recipes 9.4): D's pieces can make
    // Newton cycle between two points.
    let (mut step, mut step_before) = (f64::INFINITY, f64::INFINITY);
    // ln a and ln b, kept as the ends move (each the logarithm of the point it was summed at).
    let (mut la, mut lb) = (S_LO_END.ln(), S_HI_END.ln());
    for _ in 0..60 {
        let (ds, dds) = damage_and_slope(ready, s);
        let u = s.ln();
        if ds <= 1.0 {
            a = Some(s);
            la = u;
        } else {
            b = Some(s);
            lb = u;
        }
        if lb - la < S_MARGIN {
            break;
        }
        let next = if ds > 0.0 && dds > 0.0 {
            // Newton on ln D: u − ln D / (d ln D / d u).
            u - ds.ln() * ds / dds
        } else if ds == 0.0 {
            if onset >= S_HI_END {
                break;
            }
            // Just past the onset, where the first bin starts to count.
            onset.ln() + 1e-9
        } else {
            f64::NAN
        };
        // Half the width wanted inside either end: a step onto a root already found lands
        // across it, and the bracket closes.
        let inside = next.is_finite() && next > la - S_MARGIN && next < lb + S_MARGIN;
        let next = next.clamp(la + 0.5 * S_MARGIN, lb - 0.5 * S_MARGIN);
        let next = if inside && (2.0 * (next - u).abs() <= step_before || (next - u).abs() <= S_MARGIN) {
            (step_before, step) = (step, (next - u).abs());
            next
        } else {
            (step_before, step) = (step, 0.5 * (lb - la));
            0.5 * (la + lb)
        };
        let n = next.exp();
        if !(n > a.unwrap_or(0.0) && n < b.unwrap_or(f64::INFINITY) && (S_LO_END..=S_HI_END).contains(&n)) {
            break;
        }
        s = n;
    }
    (a, b)
}

/// The bisection on log S between [`S_LO_END`] and [`S_HI_END`] to a relative width of
/// 10^-12, replayed step by step with every midpoint outside the bracket `a`, `b` (widened by
/// [`S_MARGIN`]) decided by D's monotonicity instead of a sum.
fn replay_bisection(ready: &[ReadyBin], mut a: Option<f64>, mut b: Option<f64>) -> Option<f64> {
    let d = |s: f64| damage_and_slope(ready, s).0;
    // The bisection's two end tests, implied by the bracket where it lies inside the range.
    let (mut lo, mut hi) = (S_LO_END, S_HI_END);
    if !b.is_some_and(|b| b * (1.0 + S_MARGIN) <= hi) {
        if d(hi) <= 1.0 {
            return None;
        }
        b = Some(b.map_or(hi, |b| b.min(hi)));
    }
    if !a.is_some_and(|a| a * (1.0 - S_MARGIN) >= lo) {
        if d(lo) > 1.0 {
            return Some(lo);
        }
        a = Some(a.map_or(lo, |a| a.max(lo)));
    }
    let (below, above) = (a.unwrap_or(lo) * (1.0 - S_MARGIN), b.unwrap_or(hi) * (1.0 + S_MARGIN));
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        let within = if mid <= below {
            true
        } else if mid >= above {
            false
        } else {
            d(mid) <= 1.0
        };
        if within {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo - 1.0 < 1e-12 {
            break;
        }
    }
    Some(lo)
}

/// Miner summation of one gear and kind of damage over its bins.
pub(crate) fn miner(failure: Failure, bins: Vec<BinLoad>, min_safety: f64, duty_h: f64) -> Life {
    let preps = bin_preps(&bins);
    miner_prepared(failure, bins, &preps, min_safety, duty_h)
}

/// [`miner`] with each bin's [`BinPrep`] given (`bin_preps(&bins)`, perhaps kept from an
/// earlier duty whose bins had these stresses and curves).
pub(crate) fn miner_prepared(
    failure: Failure,
    bins: Vec<BinLoad>,
    preps: &[BinPrep],
    min_safety: f64,
    duty_h: f64,
) -> Life {
    let s_eq = equivalent_safety_with(&bins, preps);
    let s = s_eq.unwrap_or(f64::INFINITY);
    // Each bin's curve read twice, at its stress and at S times it, its exponents computed
    // once: the values of `permissible_cycles` and `damage`, the same arithmetic.
    let damage_of = |b: &BinLoad, n: Option<f64>| match n {
        Some(n) if b.cycles > 0.0 || b.cycles.is_nan() => b.cycles / n.max(1.0),
        _ => 0.0,
    };
    let results: Vec<BinResult> = bins
        .into_iter()
        .zip(preps)
        .map(|(b, p)| {
            let at_s = if s.is_finite() { s * b.stress_mpa } else { 0.0 };
            let n = p.permissible_cycles;
            let n_s = if s.is_finite() {
                b.curve.cycles_with(at_s, p.limited_slope, p.beyond_slope).map(|(n, _)| n)
            } else {
                None
            };
            BinResult {
                permissible_cycles: n,
                damage: damage_of(&b, n),
                stress_at_safety_mpa: at_s,
                life_factor_at_safety: at_s / b.curve.sigma_knee_mpa,
                permissible_cycles_at_safety: n_s,
                damage_at_safety: if s.is_finite() { damage_of(&b, n_s) } else { 0.0 },
                load: b,
            }
        })
        .collect();
    // D at the actual stresses (S = 1): `damage_sum(bins, 1.0)`, the same terms in order.
    let d1: f64 = results.iter().map(|r| r.damage).sum();
    let governing_bin = results
        .iter()
        .filter(|r| r.damage > 0.0)
        .max_by(|a, b| a.damage.total_cmp(&b.damage))
        .map(|r| r.load.label.clone());
    let above_static = results
        .iter()
        .filter(|r| r.load.cycles > 0.0 && r.load.stress_mpa > r.load.curve.sigma_static_mpa)
        .map(|r| r.load.label.clone())
        .collect();
    let damage_sum_at_safety = results.iter().map(|r| r.damage_at_safety).sum();
    Life {
        failure,
        bins: results,
        damage_sum: d1,
        equivalent_safety: s_eq,
        damage_sum_at_safety,
        min_safety,
        duty_h,
        life_h: (d1 > 0.0 && d1.is_finite()).then(|| duty_h / d1),
        governing_bin,
        above_static,
    }
}

/// One gear's static check at the duty's peak (K_A = 1, on the static limb).
#[derive(Debug, Clone, Serialize)]
pub struct StaticCheck {
    /// The peak bin's label.
    pub bin: String,
    /// The peak torque of the spectrum member, N·m.
    pub torque_nm: f64,
    /// σ_H there.
    pub sigma_h_mpa: f64,
    /// S_H on the static limb.
    pub s_h: f64,
    /// σ_F there.
    pub sigma_f_mpa: f64,
    /// S_F on the static limb.
    pub s_f: f64,
    /// S_Hmin, S_Fmin.
    pub min_safety: (f64, f64),
}

impl StaticCheck {
    /// Both gears' static checks from `r`, the rating at the peak bin `bin` of torque
    /// `torque_nm` (K_A = 1, on the static limb).
    pub(crate) fn of_rating(
        r: &crate::rating::PairRating,
        bin: &str,
        torque_nm: f64,
        min_safety: (f64, f64),
    ) -> Vec<StaticCheck> {
        r.gears
            .iter()
            .map(|g| StaticCheck {
                bin: bin.to_string(),
                torque_nm,
                sigma_h_mpa: g.sigma_h_mpa,
                s_h: g.s_h,
                sigma_f_mpa: g.sigma_f_mpa,
                s_f: g.s_f,
                min_safety,
            })
            .collect()
    }

    /// Whether both safeties reach their minimums.
    pub fn pass(&self) -> bool {
        self.s_h >= self.min_safety.0 && self.s_f >= self.min_safety.1
    }
}

/// One gear (of one mesh) over the duty.
#[derive(Debug, Clone, Serialize)]
pub struct GearLife {
    /// The mesh (`pair`, `sun_planet`, `planet_ring`).
    pub mesh: crate::ids::RatedMesh,
    /// The gear (`pinion`, `wheel`, `sun`, `planet`, `ring`).
    pub gear: crate::ids::RatedGear,
    /// Pitting.
    pub flank: Life,
    /// Root.
    pub root: Life,
    /// The static check at the peak.
    pub static_check: StaticCheck,
}

impl GearLife {
    /// The shorter of flank and root life (None: neither is damaged).
    pub fn life_h(&self) -> Option<f64> {
        match (self.flank.life_h, self.root.life_h) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

/// A device's wear over the duty.
#[derive(Debug, Clone, Serialize)]
pub struct DeviceWear {
    /// `clutch_1`, `clutch_2`, `brake_1`.
    pub device: &'static str,
    /// Engagements over the duty.
    pub engagements: f64,
    /// Friction work of one engagement, J.
    pub energy_per_engagement_j: f64,
    /// Engagements until the allowed wear (None: the material has no wear rate).
    pub wear_life_engagements: Option<f64>,
    /// Worn share of the allowed wear over the duty.
    pub wear_fraction: Option<f64>,
    /// Hours until the allowed wear (None: no wear rate, or the duty never engages it).
    pub life_h: Option<f64>,
    /// How the engagements were counted.
    pub basis: String,
}

/// The life of every part over the duty.
#[derive(Debug, Clone, Serialize)]
pub struct DutyResult {
    /// Design life the duty spans, h.
    pub duty_h: f64,
    /// K_A on the spectrum.
    pub application_factor: f64,
    /// The S–N curve used.
    pub sn_curve: SnCurve,
    /// The spectra as given or derived (one per mesh's input member).
    #[serde(serialize_with = "crate::finite::audited")]
    pub spectrum: Spectrum,
    /// Every gear of every mesh.
    #[serde(serialize_with = "crate::finite::audited")]
    pub gears: Vec<GearLife>,
    /// Clutches and brake.
    #[serde(serialize_with = "crate::finite::audited")]
    pub devices: Vec<DeviceWear>,
    /// A planetary stage's planet root over the bins of both its meshes (its root bends both
    /// ways, each mesh loading one side); None for a pair.
    #[serde(serialize_with = "crate::finite::audited")]
    pub planet_root_both_meshes: Option<Life>,
    /// The part that fails first and after how many hours (None: nothing wears out).
    pub first_to_fail: Option<FirstToFail>,
    /// Notes: assumptions, limits.
    pub notes: Vec<String>,
}

// The finiteness audit's first walk over the duty's results (`crate::finite::Finite`): every
// field named, so that a field added fails to compile here until it is checked.
impl crate::finite::Finite for SpectrumBin {
    fn is_finite(&self) -> bool {
        let SpectrumBin { label: _, torque_nm, speed_rpm, hours } = self;
        torque_nm.is_finite() && speed_rpm.is_finite() && hours.is_finite()
    }
}

impl crate::finite::Finite for Spectrum {
    fn is_finite(&self) -> bool {
        let Spectrum { member: _, bins } = self;
        crate::finite::Finite::is_finite(bins)
    }
}

impl crate::finite::Finite for SnPoints {
    fn is_finite(&self) -> bool {
        let SnPoints {
            n_static,
            sigma_static_mpa,
            n_knee,
            n_plateau_end,
            sigma_knee_mpa,
            sigma_far_mpa,
            extended_below_static: _,
        } = *self;
        [n_static, sigma_static_mpa, n_knee, n_plateau_end, sigma_knee_mpa, sigma_far_mpa].iter().all(|v| v.is_finite())
    }
}

impl crate::finite::Finite for BinLoad {
    fn is_finite(&self) -> bool {
        let BinLoad {
            label: _,
            torque_nm,
            speed_rpm,
            hours,
            cycles,
            stress_mpa,
            k_h_beta,
            k_h_beta_computed,
            k_v,
            k_h_alpha,
            curve,
        } = self;
        [*torque_nm, *speed_rpm, *hours, *cycles, *stress_mpa, *k_h_beta, *k_v, *k_h_alpha]
            .iter()
            .all(|v| v.is_finite())
            && crate::finite::Finite::is_finite(k_h_beta_computed)
            && crate::finite::Finite::is_finite(curve)
    }
}

impl crate::finite::Finite for BinResult {
    fn is_finite(&self) -> bool {
        let BinResult {
            load,
            permissible_cycles,
            damage,
            stress_at_safety_mpa,
            life_factor_at_safety,
            permissible_cycles_at_safety,
            damage_at_safety,
        } = self;
        load.is_finite()
            && permissible_cycles.is_finite()
            && [*damage, *stress_at_safety_mpa, *life_factor_at_safety, *damage_at_safety].iter().all(|v| v.is_finite())
            && permissible_cycles_at_safety.is_finite()
    }
}

impl crate::finite::Finite for Life {
    fn is_finite(&self) -> bool {
        let Life {
            failure: _,
            bins,
            damage_sum,
            equivalent_safety,
            damage_sum_at_safety,
            min_safety,
            duty_h,
            life_h,
            governing_bin: _,
            above_static: _,
        } = self;
        bins.is_finite()
            && [*damage_sum, *damage_sum_at_safety, *min_safety, *duty_h].iter().all(|v| v.is_finite())
            && equivalent_safety.is_finite()
            && life_h.is_finite()
    }
}

impl crate::finite::Finite for StaticCheck {
    fn is_finite(&self) -> bool {
        let StaticCheck { bin: _, torque_nm, sigma_h_mpa, s_h, sigma_f_mpa, s_f, min_safety } = *self;
        [torque_nm, sigma_h_mpa, s_h, sigma_f_mpa, s_f, min_safety.0, min_safety.1].iter().all(|v| v.is_finite())
    }
}

impl crate::finite::Finite for GearLife {
    fn is_finite(&self) -> bool {
        let GearLife { mesh: _, gear: _, flank, root, static_check } = self;
        flank.is_finite() && root.is_finite() && static_check.is_finite()
    }
}

impl crate::finite::Finite for DeviceWear {
    fn is_finite(&self) -> bool {
        let DeviceWear {
            device: _,
            engagements,
            energy_per_engagement_j,
            wear_life_engagements,
            wear_fraction,
            life_h,
            basis: _,
        } = self;
        engagements.is_finite()
            && energy_per_engagement_j.is_finite()
            && wear_life_engagements.is_finite()
            && wear_fraction.is_finite()
            && life_h.is_finite()
    }
}

/// The first part to fail.
#[derive(Debug, Clone, Serialize)]
pub struct FirstToFail {
    /// The part (`sun flank (sun_planet)`, `clutch_1 wear`, ...; empty in a quiet run).
    pub part: String,
    /// Hours until it fails.
    pub life_h: f64,
}

impl DutyResult {
    /// The result of a duty over gears alone (the devices' wear added by the caller).
    pub(crate) fn of_gears(
        s: &crate::design::duty::DutySettings,
        spectrum: Spectrum,
        gears: Vec<GearLife>,
        planet_root_both_meshes: Option<Life>,
        first_to_fail: Option<FirstToFail>,
        notes: Vec<String>,
    ) -> DutyResult {
        DutyResult {
            duty_h: s.life_h,
            application_factor: s.application_factor,
            sn_curve: s.sn_curve,
            spectrum,
            gears,
            devices: Vec::new(),
            planet_root_both_meshes,
            first_to_fail,
            notes,
        }
    }

    /// The part with the shortest life, gears (flank, root) and devices alike.
    pub(crate) fn find_first(gears: &[GearLife], devices: &[DeviceWear]) -> Option<FirstToFail> {
        // The first part of the shortest life wins; only its name is written.
        enum Part<'a> {
            Gear(&'a GearLife, &'a Life),
            Device(&'a DeviceWear),
        }
        let parts = gears
            .iter()
            .flat_map(|g| [Part::Gear(g, &g.flank), Part::Gear(g, &g.root)])
            .chain(devices.iter().map(Part::Device));
        let mut best: Option<(Part, f64)> = None;
        for part in parts {
            let h = match &part {
                Part::Gear(_, l) => l.life_h,
                Part::Device(d) => d.life_h,
            };
            if let Some(h) = h
                && best.as_ref().is_none_or(|(_, b)| h < *b)
            {
                best = Some((part, h));
            }
        }
        best.map(|(part, life_h)| FirstToFail {
            part: match part {
                Part::Gear(g, l) => crate::detail!("{} {} ({})", g.gear, l.failure.as_str(), g.mesh),
                Part::Device(d) => crate::detail!("{} lining wear", d.device),
            },
            life_h,
        })
    }

    /// The shortest life of any part, h (None: nothing wears out).
    pub fn min_life_h(&self) -> Option<f64> {
        self.first_to_fail.as_ref().map(|f| f.life_h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn eh_contact(beyond: BeyondEndurance) -> SnPoints {
        // Case-hardened Z_NT curve (ISO 6336-2:2006 Table 2): 1.6 at 1e5, 1 at 5e7, 0.85 at 1e10.
        annex_c_points(&life::contact_curve(crate::rating::materials::IsoClass::Eh), beyond, 1000.0)
    }

    fn bin(stress: f64, cycles: f64, curve: SnPoints) -> BinLoad {
        BinLoad {
            label: "b".into(),
            torque_nm: 1.0,
            speed_rpm: 1.0,
            hours: cycles / 60.0,
            cycles,
            stress_mpa: stress,
            k_h_beta: 1.0,
            k_h_beta_computed: None,
            k_v: 1.0,
            k_h_alpha: 1.0,
            curve,
        }
    }

    /// The equivalent safety as it was found before issue 14: plain bisection, every midpoint
    /// summed. The replayed bisection must give the same value bit for bit.
    fn bisection(bins: &[BinLoad]) -> Option<f64> {
        let (mut lo, mut hi) = (1e-6f64, 1e6f64);
        if damage_sum(bins, hi) <= 1.0 {
            return None;
        }
        if damage_sum(bins, lo) > 1.0 {
            return Some(lo);
        }
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if damage_sum(bins, mid) <= 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi / lo - 1.0 < 1e-12 {
                break;
            }
        }
        Some(lo)
    }

    #[test]
    fn equivalent_safety_is_the_bisections_own_bit_for_bit() {
        // Spectra of 1 to 12 bins over every kind of curve: flat or descending beyond the knee,
        // the static limb flat or extended, the limited-pitting curve with its plateau;
        // stresses from far below the endurance limit to above the static strength, cycles
        // from none to 10^11, and one bin in ten just above its curve's knee or plateau end,
        // N·(1 + 10^-(6..12)), where D has a step or a change of piece next to the root
        // (review-17 F1: there the steps on logarithms can settle on the wrong piece and the
        // check must send the case to the exact sums). A fixed linear congruential sequence, so
        // the cases are the same on every run.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let curves = [
            eh_contact(BeyondEndurance::Descending),
            eh_contact(BeyondEndurance::Flat),
            SnPoints { extended_below_static: false, ..eh_contact(BeyondEndurance::Descending) },
            limited_pitting_points(BeyondEndurance::Descending, 1000.0),
            limited_pitting_points(BeyondEndurance::Flat, 1000.0),
            annex_c_points(
                &life::bending_curve(crate::rating::materials::IsoClass::Eh),
                BeyondEndurance::Descending,
                500.0,
            ),
        ];
        let mut some = 0;
        for case in 0..3000 {
            let n = 1 + (uniform() * 12.0) as usize;
            let bins: Vec<BinLoad> = (0..n)
                .map(|k| {
                    let curve = curves[(case + k * (case % 2)) % curves.len()];
                    let stress = curve.sigma_knee_mpa * 10f64.powf(-1.5 + 2.0 * uniform());
                    let pick = uniform();
                    let cycles = if pick < 0.1 {
                        0.0
                    } else if pick < 0.2 {
                        let edge = if uniform() < 0.5 { curve.n_knee } else { curve.n_plateau_end };
                        edge * (1.0 + 10f64.powf(-6.0 - 6.0 * uniform()))
                    } else {
                        10f64.powf(11.0 * uniform())
                    };
                    bin(stress, cycles, curve)
                })
                .collect();
            let (new, old) = (equivalent_safety(&bins), bisection(&bins));
            assert_eq!(new.map(f64::to_bits), old.map(f64::to_bits), "case {case}: {new:?} against {old:?}");
            // The Newton on exact sums, which runs where the bracket on logarithms fails its
            // check, gives the same.
            let preps = bin_preps(&bins);
            let ready = ready_bins(&bins, &preps);
            let (a, b) = newton_bracket(&ready);
            let exact = replay_bisection(&ready, a, b);
            assert_eq!(exact.map(f64::to_bits), old.map(f64::to_bits), "case {case}, exact Newton");
            some += usize::from(new.is_some_and(|s| s > 1e-6));
            // The same spectra started from a kept root (review-20a F3): with reuse on, summed
            // again at their own cycles (the start is the root itself) and at cycles times
            // 1 + 10^-9 (a start a hair off, next to the knee or plateau end where the steps
            // can settle on the wrong piece): each is still the bisection's own.
            crate::rating::reuse::within(|| {
                for lambda in [1.0, 1.0, 1.0 + 1e-9] {
                    let b: Vec<BinLoad> =
                        bins.iter().map(|b| BinLoad { cycles: b.cycles * lambda, ..b.clone() }).collect();
                    let (started, plain) = (equivalent_safety(&b), bisection(&b));
                    assert_eq!(started.map(f64::to_bits), plain.map(f64::to_bits), "case {case}, started, λ {lambda}");
                }
            });
        }
        clear_hints();
        // Most cases have a safety strictly inside the bisection's range.
        assert!(some > 2000, "{some}");
        // Each of the three paths was taken: most safeties were found on logarithms and held
        // their check; some settled on the wrong side of a step of D and failed it (the exact
        // sums then found them, the same bits as the bisection above); the rest did not settle
        // (a root at a step the steps cycle around, or none inside the range).
        let [held, failed, unsettled] = LOG_BRACKETS.with(|n| n.get());
        assert!(held > 1500 && failed > 0 && unsettled > 0, "held {held}, failed {failed}, unsettled {unsettled}");
    }

    #[test]
    fn a_start_from_an_earlier_root_leaves_the_equivalent_safety_the_bisections_own() {
        // In a sweep the steps on logarithms start from a kept root of the same stresses and
        // curves moved by the cycles' ratio (`Hint`). The start must change nothing but the
        // work: over random spectra, each summed at its own cycles and then at the same cycles
        // times λ near 1 (a step of a sweep of the life), times λ far from 1, times another
        // factor on one bin only (a duty whose share moved: the start is off) and with its
        // stresses rotated (another slot, or a start of another spectrum), every equivalent
        // safety is the plain bisection's, bit for bit; and the life-like steps take fewer
        // steps on logarithms than without a start.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let curves = [
            eh_contact(BeyondEndurance::Descending),
            eh_contact(BeyondEndurance::Flat),
            limited_pitting_points(BeyondEndurance::Descending, 1000.0),
            annex_c_points(
                &life::bending_curve(crate::rating::materials::IsoClass::Eh),
                BeyondEndurance::Descending,
                500.0,
            ),
        ];
        let evaluations = || LOG_EVALUATIONS.with(|n| n.get());
        let (mut with_start, mut without, mut counted, mut steps_with) = (0, 0, 0, 0);
        crate::rating::reuse::within(|| {
            clear_hints();
            for case in 0..600 {
                let n = 1 + (uniform() * 12.0) as usize;
                let bins: Vec<BinLoad> = (0..n)
                    .map(|k| {
                        let curve = curves[(case + k * (case % 2)) % curves.len()];
                        let stress = curve.sigma_knee_mpa * 10f64.powf(-1.0 + 1.5 * uniform());
                        bin(stress, 10f64.powf(4.0 + 7.0 * uniform()), curve)
                    })
                    .collect();
                let times = |lambda: f64| -> Vec<BinLoad> {
                    bins.iter().map(|b| BinLoad { cycles: b.cycles * lambda, ..b.clone() }).collect()
                };
                // A step of a sweep of the life (1000 h to 1001 h is 10^-3), and a long jump.
                let (scaled, jumped) = (times(1.0 + 1e-3 * uniform()), times(0.5 + 1.5 * uniform()));
                let mut one = bins.clone();
                one[0].cycles *= 1.0 + 9.0 * uniform();
                let mut shuffled = bins.clone();
                shuffled.rotate_left(1);
                let spectra = [
                    ("own", &bins),
                    ("times λ", &scaled),
                    ("times a λ far from 1", &jumped),
                    ("one bin moved", &one),
                    ("rotated", &shuffled),
                ];
                for (what, b) in spectra {
                    let before = evaluations();
                    let new = equivalent_safety(b);
                    if what == "times λ" {
                        steps_with = evaluations() - before;
                    }
                    let old = bisection(b);
                    assert_eq!(
                        new.map(f64::to_bits),
                        old.map(f64::to_bits),
                        "case {case}, {what}: {new:?} against {old:?}"
                    );
                }
                // The same scaled spectrum without a start, for the count, where the steps
                // settle (elsewhere they run to their limit with a start or without).
                clear_hints();
                let before = evaluations();
                equivalent_safety(&scaled);
                let steps_without = evaluations() - before;
                if steps_without < LOG_STEPS {
                    (with_start, without, counted) = (with_start + steps_with, without + steps_without, counted + 1);
                }
            }
            clear_hints();
        });
        // Started from the kept root moved by λ, nearly every life-like step settles in one
        // step on logarithms (without a start, those with bins on pieces of other exponents
        // take two or three).
        assert!(counted > 300, "{counted} cases settled");
        assert!(
            with_start * 10 <= counted * 11 && with_start < without,
            "{with_start} steps with a start, {without} without, over {counted} cases"
        );
    }

    #[test]
    fn a_bracket_on_logarithms_that_fails_its_check_falls_back_to_the_exact_sums() {
        // Review-17 F1's cases (found with a port of these sums, confirmed by the exact sums
        // here): lives a hair above the knee, where D jumps from 0 to about 1 at σ_knee. The
        // steps on logarithms settle on the piece above the step, whose root lies below it,
        // where D is 0, so the two exact sums refuse the bracket; the result must still be the
        // plain bisection's, bit for bit.
        let cases = [
            // One bin on the limited-pitting curve, flat beyond 10^9, at N_knee·(1 + 2.3·10^-11).
            vec![bin(1935.3736801597138, 10000000.000231441, limited_pitting_points(BeyondEndurance::Flat, 1000.0))],
            // Two bins on the case-hardened curve flat beyond its knee at 5·10^7.
            vec![
                bin(1374.8588382586493, 50000001.39859478, eh_contact(BeyondEndurance::Flat)),
                bin(1027.0999360827702, 50000000.04022696, eh_contact(BeyondEndurance::Flat)),
            ],
        ];
        for (i, bins) in cases.iter().enumerate() {
            let preps = bin_preps(bins);
            let ready = ready_bins(bins, &preps);
            let [_, failed_before, _] = LOG_BRACKETS.with(|n| n.get());
            assert_eq!(log_bracket(&ready), None, "case {i}: the bracket on logarithms is refused");
            let [_, failed_after, _] = LOG_BRACKETS.with(|n| n.get());
            assert_eq!(failed_after, failed_before + 1, "case {i}: refused by its check, not unsettled");
            let (new, old) = (equivalent_safety(bins), bisection(bins));
            assert!(old.is_some_and(|s| s > 1e-6 && s < 1e6), "case {i}: a root inside the range");
            assert_eq!(new.map(f64::to_bits), old.map(f64::to_bits), "case {i}: {new:?} against {old:?}");
        }
    }

    #[test]
    fn a_bins_prep_reads_its_stress_and_curve_and_not_its_cycles_or_hours() {
        // A sweep keeps each bin's prep with its rating and puts another duty's hours and
        // cycles into the bin (duty::stage::rated_bins): the prep must be the same for any
        // cycles and hours, and a Miner sum on the kept prep the sum on a fresh one, while
        // another stress or curve makes another prep.
        let bits = |p: &BinPrep| {
            let BinPrep {
                limited_slope,
                beyond_slope,
                k_limited,
                k_beyond,
                permissible_cycles,
                ln_ratio,
                ln_knee,
                ln_plateau_end,
            } = *p;
            [
                limited_slope,
                beyond_slope,
                k_limited,
                k_beyond,
                permissible_cycles.unwrap_or(-1.0),
                ln_ratio,
                ln_knee,
                ln_plateau_end,
            ]
            .map(f64::to_bits)
        };
        let c = eh_contact(BeyondEndurance::Descending);
        let bins = vec![
            bin(1200.0, 2e6, c),
            bin(1000.0, 1e8, c),
            bin(900.0, 3e9, limited_pitting_points(BeyondEndurance::Descending, 1000.0)),
        ];
        let kept = bin_preps(&bins);
        let mut other = bins.clone();
        for (k, b) in other.iter_mut().enumerate() {
            (b.cycles, b.hours) = (b.cycles * 3.7 + k as f64, b.hours * 0.3);
        }
        let fresh = bin_preps(&other);
        assert_eq!(kept.iter().map(bits).collect::<Vec<_>>(), fresh.iter().map(bits).collect::<Vec<_>>());
        let json = |l: &Life| serde_json::to_string(l).unwrap();
        assert_eq!(
            json(&miner_prepared(Failure::Flank, other.clone(), &kept, 1.0, 10.0)),
            json(&miner(Failure::Flank, other.clone(), 1.0, 10.0))
        );
        let mut stressed = bins.clone();
        stressed[1].stress_mpa = 1100.0;
        assert_ne!(bits(&bin_preps(&stressed)[1]), bits(&kept[1]));
        let mut curved = bins.clone();
        curved[1].curve.sigma_knee_mpa = 990.0;
        assert_ne!(bits(&bin_preps(&curved)[1]), bits(&kept[1]));
    }

    #[test]
    fn a_run_of_bins_on_one_curve_shares_its_exponents_and_another_curve_has_its_own() {
        let c = eh_contact(BeyondEndurance::Descending);
        // Each field changed alone makes another curve (its bits), whose exponents are its own.
        let others = [
            SnPoints { n_static: 2e5, ..c },
            SnPoints { sigma_static_mpa: 1700.0, ..c },
            SnPoints { n_knee: 6e7, ..c },
            SnPoints { n_plateau_end: 1e8, ..c },
            SnPoints { sigma_knee_mpa: 990.0, ..c },
            SnPoints { sigma_far_mpa: 800.0, ..c },
            SnPoints { extended_below_static: false, ..c },
            SnPoints { sigma_far_mpa: -0.0, ..SnPoints { sigma_far_mpa: 0.0, ..c } },
        ];
        for o in others {
            assert!(!c.same_bits(&o) && !o.same_bits(&c) && o.same_bits(&o));
            let bins: Vec<BinLoad> = [c, c, o, o, c].iter().map(|k| bin(1100.0, 1e6, *k)).collect();
            let each: Vec<(u64, u64)> =
                bins.iter().map(|b| (b.curve.limited_slope().to_bits(), b.curve.beyond_slope().to_bits())).collect();
            let shared: Vec<(u64, u64)> =
                bin_preps(&bins).iter().map(|p| (p.limited_slope.to_bits(), p.beyond_slope.to_bits())).collect();
            assert_eq!(shared, each);
        }
        assert!(
            !SnPoints { sigma_far_mpa: 0.0, ..c }.same_bits(&SnPoints { sigma_far_mpa: -0.0, ..c }),
            "+0 and -0 are other bits"
        );
    }

    #[test]
    fn annex_c_curve_by_hand() {
        let c = eh_contact(BeyondEndurance::Descending);
        assert_relative_eq!(c.sigma_static_mpa, 1600.0, max_relative = 1e-12);
        assert_relative_eq!(c.sigma_far_mpa, 850.0, max_relative = 1e-12);
        // ISO 6336-6:2019 Table C.2, bin 3: Z_NT = 1.61 at N_i = 9.05e4, below N_static = 1e5:
        // (5e7/9.05e4)^(ln 1.6/ln 500) = 552.49^0.075627 = 1.6122.
        assert_relative_eq!(c.strength_mpa(9.05e4) / 1000.0, 1.6122, max_relative = 1e-4);
        let n = c.permissible_cycles(1612.2).unwrap();
        assert_relative_eq!(n, 9.05e4, max_relative = 1e-3);
        // Beyond the knee: 0.9 = (5e7/N)^(ln 0.85/ln 200) → N = 5e7 · 0.9^(−1/0.030674)
        // = 5e7 · exp(0.105361/0.030674) = 5e7 · 31.03 = 1.5514e9.
        let n = c.permissible_cycles(900.0).unwrap();
        assert_relative_eq!(n, 5e7 * 0.9f64.powf(-1.0 / (0.85f64.ln() / 200f64.ln()).abs()), max_relative = 1e-9);
        assert_relative_eq!(n, 1.5514e9, max_relative = 1e-3);
    }

    #[test]
    fn below_endurance_flat_adds_nothing_descending_adds_its_share() {
        // A bin at 0.95 of the endurance strength with 1e9 cycles.
        let flat = eh_contact(BeyondEndurance::Flat);
        assert_eq!(damage_sum(&[bin(950.0, 1e9, flat)], 1.0), 0.0);
        // Descending: N = 5e7 · (1/0.95)^(1/0.030674) = 5e7 · 5.3240 = 2.662e8; U = 1e9/2.662e8 = 3.757.
        let desc = eh_contact(BeyondEndurance::Descending);
        let p = (0.85f64.ln() / 200f64.ln()).abs();
        let n_i = 5e7 * (1.0 / 0.95f64).powf(1.0 / p);
        assert_relative_eq!(n_i, 2.662e8, max_relative = 2e-4);
        assert_relative_eq!(damage_sum(&[bin(950.0, 1e9, desc)], 1.0), 1e9 / n_i, max_relative = 1e-12);
        assert_relative_eq!(damage_sum(&[bin(950.0, 1e9, desc)], 1.0), 3.757, max_relative = 1.4e-4);
    }

    #[test]
    fn doubling_time_doubles_damage_and_halves_life() {
        let c = eh_contact(BeyondEndurance::Descending);
        let one = miner(Failure::Flank, vec![bin(1200.0, 2e6, c), bin(1000.0, 1e8, c)], 1.0, 100.0);
        let two = miner(Failure::Flank, vec![bin(1200.0, 4e6, c), bin(1000.0, 2e8, c)], 1.0, 200.0);
        assert_relative_eq!(two.damage_sum, 2.0 * one.damage_sum, max_relative = 1e-12);
        // The life in hours is the same: twice the damage over twice the time.
        assert_relative_eq!(two.life_h.unwrap(), one.life_h.unwrap(), max_relative = 1e-12);
        assert!(two.equivalent_safety.unwrap() < one.equivalent_safety.unwrap());
    }

    #[test]
    fn equivalent_safety_of_one_bin_is_strength_over_stress() {
        // One bin of 1e6 cycles at 1000 N/mm²: S = σ_lim(1e6)/σ = (5e7/1e6)^0.075627 = 1.3444.
        let c = eh_contact(BeyondEndurance::Descending);
        let l = miner(Failure::Flank, vec![bin(1000.0, 1e6, c)], 1.0, 1.0);
        assert_relative_eq!(l.equivalent_safety.unwrap(), 50f64.powf(1.6f64.ln() / 500f64.ln()), max_relative = 1e-9);
        assert_relative_eq!(l.damage_sum_at_safety, 1.0, max_relative = 1e-9);
    }

    #[test]
    fn limited_pitting_curve_by_hand() {
        // ISO 6336-2:2006 Table 2, limited pitting: 1.6 at 6e5, 1.0 from 1e7 to 1e9, 0.85 at 1e10.
        let c = limited_pitting_points(BeyondEndurance::Descending, 1000.0);
        assert_relative_eq!(c.strength_mpa(6e5), 1600.0, max_relative = 1e-12);
        assert_relative_eq!(c.strength_mpa(1e8), 1000.0, max_relative = 1e-12);
        assert_relative_eq!(c.strength_mpa(1e10), 850.0, max_relative = 1e-12);
        // At 0.9: N = 1e9 · (1/0.9)^(ln 10 / ln(1/0.85)) = 1e9 · 10^(0.105361/0.162519) = 4.449e9.
        let n = c.permissible_cycles(900.0).unwrap();
        assert_relative_eq!(n, 1e9 * 10f64.powf(0.105361 / 0.162519), max_relative = 1e-5);
        assert_relative_eq!(n, 4.449e9, max_relative = 1.2e-4);
        // At 1.3: on the limited-life line, log-linear from (6e5, 1.6) to (1e7, 1).
        let p = 1.6f64.ln() / (1e7f64 / 6e5).ln();
        assert_relative_eq!(
            c.permissible_cycles(1300.0).unwrap(),
            1e7 * (1.0 / 1.3f64).powf(1.0 / p),
            max_relative = 1e-9
        );
        // Just below the knee strength the permissible cycles start at the plateau's end, 1e9.
        assert_relative_eq!(
            c.permissible_cycles(999.0).unwrap(),
            1e9 * (1000.0 / 999.0f64).powf(1.0 / (1.0 / 0.85f64).ln() * 10f64.ln()),
            max_relative = 1e-9
        );
    }

    #[test]
    fn above_a_flat_static_limb_the_first_cycle_fails() {
        // The interpolated curve's static limb is flat: a stress above it breaks the tooth at
        // its first cycle, N_i = 1, so 500 such cycles are a damage of 500, finite.
        let mut c = eh_contact(BeyondEndurance::Descending);
        c.extended_below_static = false;
        assert_eq!(c.permissible_cycles(1700.0), Some(1.0));
        let l = miner(Failure::Flank, vec![bin(1700.0, 500.0, c)], 1.0, 10.0);
        assert_eq!(l.damage_sum, 500.0);
        assert_relative_eq!(l.life_h.unwrap(), 10.0 / 500.0);
        assert_eq!(l.above_static.len(), 1);
    }

    #[test]
    fn time_at_level_counts_time_in_classes() {
        // 10 s at 100 N·m, then 10 s at 50 N·m (the step interval is split by its mean, 75).
        let t = [0.0, 10.0, 10.0, 20.0];
        let q = [100.0, 100.0, 50.0, 50.0];
        let n = [600.0, 600.0, 300.0, 300.0];
        let s = time_at_level("sun", &t, &q, &n, 2);
        assert_eq!(s.bins.len(), 2);
        assert_relative_eq!(s.bins[0].torque_nm, 100.0);
        assert_relative_eq!(s.bins[0].hours * 3600.0, 10.0);
        assert_relative_eq!(s.bins[1].torque_nm, 50.0);
        assert_relative_eq!(s.bins[1].speed_rpm, 300.0);
    }
}

/// What one bin is, before its gears are rated.
#[derive(Debug, Clone)]
pub struct BinSpec {
    /// Label.
    pub label: String,
    /// The spectrum member's torque, N·m.
    pub torque_nm: f64,
    /// The spectrum member's speed, 1/min.
    pub speed_rpm: f64,
    /// Time over the duty, h.
    pub hours: f64,
    /// Load cycles of both gears of the mesh over the duty.
    pub cycles: [f64; 2],
}

/// Rates one bin of one mesh: `rate(cycles)` rates the mesh at the bin's load with the given
/// load cycles of its two gears (the rating stage's [`crate::rating::rate_pair`]), `classes`
/// are the gears' ISO 6336-5 classes. Returns, per gear, the flank and root loads with their
/// S–N curves: the Annex C curve from one rating beyond both knees, the interpolated curve
/// from the rating at N ≤ N_static, at each knee and at N_FAR.
pub fn rate_bin(
    rate: &dyn Fn([f64; 2]) -> crate::rating::PairRating,
    classes: [crate::rating::materials::IsoClass; 2],
    sn: SnCurve,
    beyond: BeyondEndurance,
    pitting: crate::design::duty::Pitting,
    spec: &BinSpec,
    k_h_beta_computed: Option<f64>,
) -> [[BinLoad; 2]; 2] {
    let far = rate([N_FAR, N_FAR]);
    let h_curves = classes.map(life::contact_curve);
    let f_curves = classes.map(life::bending_curve);
    let strength = |r: &crate::rating::PairRating, g: usize, flank: bool| {
        let x = &r.gears[g];
        if flank { x.s_h * x.sigma_h_mpa } else { x.s_f * x.sigma_f_mpa }
    };
    let points: [[SnPoints; 2]; 2] = match sn {
        SnCurve::AnnexC => [0, 1].map(|g| {
            let knee_h = strength(&far, g, true) / life::factor(&h_curves[g], N_FAR, beyond);
            let limited = pitting == crate::design::duty::Pitting::Limited
                && classes[g] != crate::rating::materials::IsoClass::NV;
            [
                if limited {
                    limited_pitting_points(beyond, knee_h)
                } else {
                    annex_c_points(&h_curves[g], beyond, knee_h)
                },
                annex_c_points(
                    &f_curves[g],
                    beyond,
                    strength(&far, g, false) / life::factor(&f_curves[g], N_FAR, beyond),
                ),
            ]
        }),
        SnCurve::Interpolated => {
            let st = rate([1.0, 1.0]);
            let knee_h = rate([h_curves[0].n_ref, h_curves[1].n_ref]);
            let knee_f = rate([f_curves[0].n_ref, f_curves[1].n_ref]);
            [0, 1].map(|g| {
                let pt = |c: &LifeCurve, flank: bool, knee: &crate::rating::PairRating| SnPoints {
                    n_static: c.n_static,
                    sigma_static_mpa: strength(&st, g, flank),
                    n_knee: c.n_ref,
                    n_plateau_end: c.n_ref,
                    sigma_knee_mpa: strength(knee, g, flank),
                    sigma_far_mpa: strength(&far, g, flank),
                    extended_below_static: false,
                };
                [pt(&h_curves[g], true, &knee_h), pt(&f_curves[g], false, &knee_f)]
            })
        }
    };
    let k_h_beta = far.mesh_factors.value(crate::rating::Symbol::KHBeta).unwrap_or(f64::NAN);
    let k_v = far.mesh_factors.value(crate::rating::Symbol::KV).unwrap_or(f64::NAN);
    let k_h_alpha = far.mesh_factors.value(crate::rating::Symbol::KHAlpha).unwrap_or(f64::NAN);
    [0, 1].map(|g| {
        let load = |flank: bool| BinLoad {
            label: spec.label.clone(),
            torque_nm: spec.torque_nm,
            speed_rpm: spec.speed_rpm,
            hours: spec.hours,
            cycles: spec.cycles[g],
            stress_mpa: if flank { far.gears[g].sigma_h_mpa } else { far.gears[g].sigma_f_mpa },
            k_h_beta,
            k_h_beta_computed,
            k_v,
            k_h_alpha,
            curve: points[g][if flank { 0 } else { 1 }],
        };
        [load(true), load(false)]
    })
}

/// The verdict's checks of a duty: each gear's equivalent safeties against S_min, its static
/// check at the peak, and each device's wear within the duty.
pub fn checks(r: &DutyResult) -> Vec<crate::check::Check> {
    let mut out = Vec::new();
    let hours = |h: Option<f64>| h.map_or("no damage".to_string(), |h| format!("{h:.4e} h"));
    for g in &r.gears {
        let mesh = match g.mesh {
            crate::ids::RatedMesh::Stage(m) => crate::detail!(" in {}", m.label()),
            crate::ids::RatedMesh::Pair => String::new(),
        };
        for l in [&g.flank, &g.root] {
            let sym = if l.failure == Failure::Flank { "S_H" } else { "S_F" };
            out.push(crate::check::Check {
                name: crate::detail!("life: {} {}{mesh}", g.gear, l.failure.as_str()),
                pass: l.pass(),
                detail: crate::detail!(
                    "{sym},eq = {} >= {} over {} h (ISO 6336-6:2019 Miner); damage {:.3e}, life {}{}",
                    l.equivalent_safety.map_or("none (no damage)".to_string(), |s| format!("{s:.3}")),
                    l.min_safety,
                    r.duty_h,
                    l.damage_sum,
                    hours(l.life_h),
                    l.governing_bin.as_ref().map(|b| format!(", governing bin {b}")).unwrap_or_default()
                ),
            });
        }
        let st = &g.static_check;
        out.push(crate::check::Check {
            name: crate::detail!("static: {}{mesh}", g.gear),
            pass: st.pass(),
            detail: crate::detail!(
                "peak {:.1} N·m ({}), K_A = 1, static limb: S_H = {:.3} >= {}, S_F = {:.3} >= {}",
                st.torque_nm,
                st.bin,
                st.s_h,
                st.min_safety.0,
                st.s_f,
                st.min_safety.1
            ),
        });
    }
    if let Some(l) = &r.planet_root_both_meshes {
        out.push(crate::check::Check {
            name: crate::detail!("life: planet root (both meshes)"),
            pass: l.pass(),
            detail: crate::detail!(
                "S_F,eq = {} >= {} over {} h, the bins of both meshes together; damage {:.3e}, life {}",
                l.equivalent_safety.map_or("none (no damage)".to_string(), |s| format!("{s:.3}")),
                l.min_safety,
                r.duty_h,
                l.damage_sum,
                hours(l.life_h)
            ),
        });
    }
    for d in &r.devices {
        if let Some(f) = d.wear_fraction {
            out.push(crate::check::Check {
                name: crate::detail!("life: {} lining wear", d.device),
                pass: f <= 1.0,
                detail: crate::detail!(
                    "{:.3e} engagements over {} h use {:.1} % of the allowed wear; life {}",
                    d.engagements,
                    r.duty_h,
                    100.0 * f,
                    hours(d.life_h)
                ),
            });
        }
    }
    out
}
