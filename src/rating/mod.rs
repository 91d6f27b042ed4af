//! Strength rating of a mesh, method-neutral: what a pair's rating takes ([`PairInput`], the
//! load of one load case [`PairLoad`]), what it gives ([`PairRating`], every factor kept in
//! [`Factors`]), and the [`Method`] that rates it. ISO 6336 method B, 2006 edition
//! (ISO 6336-1:2006, ISO 6336-2:2006, ISO 6336-3:2006, with ISO 6336-5:2016 material data and
//! ISO 1328-1:1995 tolerances) is the one implemented, in `iso6336_2006/`; its equations are in
//! `iso6336_1`, `iso6336_2`, `iso6336_3` and `life`. A mesh is prepared once (everything that
//! does not depend on the load) and rated per load case. `planetary` drives it over the load
//! cases of a planetary stage, `gear_pair` over a pair's.

pub mod efficiency;
pub mod gear_pair;
pub mod iso6336_1;
pub mod iso6336_2;
pub mod iso6336_2006;
pub mod iso6336_3;
pub mod life;
/// The gear materials, from the ground floor (`standards::gear_materials`).
pub use crate::standards::gear_materials as materials;
pub mod planetary;
pub mod reuse;
pub mod scuffing;
/// The factor symbols, from the design model (`design::symbol`).
pub use crate::design::symbol;

use serde::Serialize;

use crate::gears::mesh::{CutGear, Mesh};

pub use iso6336_2006::bending::root_form;
use life::BeyondEndurance;
use materials::Material;
pub use symbol::Symbol;

/// Factors by their symbol: a fixed array indexed by [`Symbol`] with a mask of those recorded,
/// so that recording or reading a factor is a store or a load, and a rating allocates nothing
/// for them. Iteration and the JSON map follow the symbols' declaration order, which is the
/// order a rating computes them.
#[derive(Debug, Clone, PartialEq)]
pub struct Factors {
    present: u128,
    values: [f64; Symbol::COUNT],
}

// `Factors::present` keeps one bit per symbol: a 129th symbol would overflow the shift.
const _: () = assert!(Symbol::COUNT <= 128, "Factors::present is a u128: widen it for more symbols");

impl Default for Factors {
    fn default() -> Self {
        Factors { present: 0, values: [0.0; Symbol::COUNT] }
    }
}

impl Factors {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records a factor (a second record of the same symbol replaces the first).
    #[inline(always)]
    pub fn insert(&mut self, s: Symbol, value: f64) {
        self.present |= 1u128 << s.index();
        self.values[s.index()] = value;
    }

    /// Stores the value of `s` without marking it recorded: a recorder that gathers the
    /// symbols it stores marks them all at once ([`Self::mark`]).
    #[inline(always)]
    pub(crate) fn put_value(&mut self, s: Symbol, value: f64) {
        self.values[s.index()] = value;
    }

    /// Marks the symbols of the mask `present` (bit i for `Symbol::ALL[i]`) recorded.
    #[inline(always)]
    pub(crate) fn mark(&mut self, present: u128) {
        self.present |= present;
    }

    /// How many factors are recorded.
    pub fn len(&self) -> usize {
        self.present.count_ones() as usize
    }

    /// Forgets every recorded factor (a buffer rated into again: [`PreparedMesh::rate_into`]).
    #[inline]
    pub fn clear(&mut self) {
        *self = Factors::default();
    }

    /// True when none is recorded.
    pub fn is_empty(&self) -> bool {
        self.present == 0
    }

    /// The value of `s`, if recorded.
    #[inline(always)]
    pub fn value(&self, s: Symbol) -> Option<f64> {
        (self.present & (1u128 << s.index()) != 0).then(|| self.values[s.index()])
    }

    /// The value of the symbol whose key is `name`, if recorded.
    pub fn get(&self, name: &str) -> Option<&f64> {
        let s = Symbol::from_key(name)?;
        (self.present & (1u128 << s.index()) != 0).then(|| &self.values[s.index()])
    }

    /// Keys in the order recorded.
    pub fn keys(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.iter().map(|(k, _)| k)
    }

    /// (key, value) pairs in the order recorded.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &f64)> + '_ {
        self.slots().map(|i| (Symbol::ALL[i].as_str(), &self.values[i]))
    }

    /// The recorded symbols and their values, in declaration order.
    pub(crate) fn entries(&self) -> impl Iterator<Item = (Symbol, f64)> + '_ {
        self.slots().map(|i| (Symbol::ALL[i], self.values[i]))
    }

    /// Whether every recorded value is finite (the finiteness audit's first walk, issue 14):
    /// the whole array is tested, since a slot never recorded holds 0.
    pub(crate) fn all_finite(&self) -> bool {
        // v · 0 is ±0 for a finite v and NaN for an infinity or a NaN, so four running sums of
        // them are 0 exactly when every value is finite: no branch per value, and the four
        // lanes are independent, so they run as vector adds (a stage's 48 rows of 69 slots
        // were 13 k instructions of a sweep variant's audit tested one by one).
        let chunks = self.values.chunks_exact(4);
        let rest = chunks.remainder();
        let mut lanes = [0.0f64; 4];
        for c in chunks {
            for (lane, v) in lanes.iter_mut().zip(c) {
                *lane += v * 0.0;
            }
        }
        rest.iter().all(|v| v.is_finite()) && lanes[0] + lanes[1] + lanes[2] + lanes[3] == 0.0
    }

    /// The indices of the recorded symbols, in declaration order: the set bits of `present`,
    /// visited directly rather than by testing all [`Symbol::COUNT`] of them.
    fn slots(&self) -> impl Iterator<Item = usize> + '_ {
        let mut bits = self.present;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                i
            })
        })
    }
}

// `Factors::slots` takes bit i for `Symbol::ALL[i]`: the array lists the symbols by their index.
const _: () = {
    let mut i = 0;
    while i < Symbol::COUNT {
        assert!(Symbol::ALL[i].index() == i, "Symbol::ALL must list the symbols in declaration order");
        i += 1;
    }
};

impl std::ops::Index<&str> for Factors {
    type Output = f64;
    fn index(&self, name: &str) -> &f64 {
        self.get(name).unwrap_or(&f64::NAN)
    }
}

impl std::ops::Index<Symbol> for Factors {
    type Output = f64;
    fn index(&self, s: Symbol) -> &f64 {
        if self.present & (1u128 << s.index()) != 0 { &self.values[s.index()] } else { &f64::NAN }
    }
}

impl Serialize for Factors {
    /// A map of key to value (the JSON). The finiteness audit's first walk (`finite`, which
    /// asks only whether some number is NaN or infinite; `finite::is_first_walk`) takes the sum
    /// of the values instead: it is finite when every value is (a sum
    /// that overflows sends the audit to its second walk, which is human-readable and names the
    /// field or finds none), so that a sweep does not visit ~40 keyed entries per rated gear
    /// and load case to find nothing.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        if crate::finite::is_first_walk(&s) {
            return s.serialize_f64(self.slots().map(|i| self.values[i]).sum());
        }
        let mut m = s.serialize_map(Some(self.len()))?;
        for (k, v) in self.iter() {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// Factor values given by the design, by symbol (inputs).
pub use crate::design::Overrides;

/// One gear of a pair to rate.
#[derive(Debug, Clone)]
pub struct GearInput<'a> {
    /// The cut gear (signed, ISO 21771).
    pub gear: CutGear,
    /// Its material.
    pub material: &'a Material,
    /// σ_Hlim of the chosen quality.
    pub sigma_hlim_mpa: f64,
    /// σ_Flim of the chosen quality.
    pub sigma_flim_mpa: f64,
    /// ISO 1328 accuracy grade.
    pub accuracy_grade: u32,
    /// Flank roughness R_z, µm.
    pub flank_rz_um: f64,
    /// Root roughness R_z, µm.
    pub root_rz_um: f64,
    /// Load cycles of this gear in this mesh.
    pub load_cycles: f64,
    /// Bending alternates (an idler such as a planet): σ_FP takes the mean-stress factor.
    pub alternating_bending: bool,
    /// Overrides of this gear's factors.
    pub overrides: &'a Overrides,
    /// The gear's blank: bore, web and rim (C_R and the reduced mass of K_v).
    pub blank: Blank,
    /// Tolerances given as values, overriding the ISO 1328-1:1995 formulas.
    pub tolerances: GivenTolerances,
}

/// A gear blank and its given tolerances are design inputs (`design::model`).
pub use crate::design::{Blank, GivenTolerances};

/// The dynamic system a mesh belongs to, for the reduced mass of K_v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dynamics {
    /// Two gears on their own shafts.
    Parallel,
    /// Sun with `planets` planets: m_red = m_s m_p / (m_s + n_p m_p).
    SunPlanet {
        /// Number of planets.
        planets: u32,
    },
    /// Planet on a (much heavier) ring: m_red = m_p.
    PlanetRing,
}

/// Everything one pair's rating needs.
#[derive(Debug, Clone)]
pub struct PairInput<'a> {
    /// Pinion (external).
    pub g1: GearInput<'a>,
    /// Wheel (external, or internal with negative teeth).
    pub g2: GearInput<'a>,
    /// The mesh geometry.
    pub mesh: Mesh,
    /// Nominal tangential force per mesh at the reference circle, F_t, N.
    pub f_t_n: f64,
    /// Pinion speed (relative to the carrier in a planetary stage), 1/min.
    pub n1_rpm: f64,
    /// K_A.
    pub k_a: f64,
    /// K_γ.
    pub k_gamma: f64,
    /// For K_v.
    pub dynamics: Dynamics,
    /// ν40 of the lubricant, mm²/s.
    pub nu40_mm2_s: f64,
    /// Tip relief C_a, µm; None takes C_ay of running-in.
    pub tip_relief_um: Option<f64>,
    /// F_βx, µm; None takes F_β of ISO 1328 at the pinion's grade.
    pub misalignment_um: Option<f64>,
    /// Tool dedendum h_fP / m_n and tip radius ρ_fP / m_n.
    pub rack: (f64, f64),
    /// How an internal wheel's Y_F and Y_S are found (ignored for an external wheel).
    pub internal_form: iso6336_3::InternalToothForm,
    /// Minimum safety factors (contact, bending).
    pub s_min: (f64, f64),
    /// Beyond the endurance knee.
    pub beyond: BeyondEndurance,
    /// Mean-stress factor of alternating bending.
    pub alternating_factor: f64,
    /// Overrides of mesh factors.
    pub overrides: &'a Overrides,
    /// Y_F, Y_S and the root geometry of both gears when already known: they depend on the
    /// geometry only, so a stage rated over many load cases computes them once.
    pub root_forms: Option<[iso6336_3::RootForm; 2]>,
}

/// One gear's result.
#[derive(Debug, Clone, Default, Serialize)]
pub struct GearRating {
    /// σ_H.
    pub sigma_h_mpa: f64,
    /// σ_HP.
    pub sigma_hp_mpa: f64,
    /// S_H = σ_Hlim Z_NT Z_L Z_v Z_R Z_W Z_X / σ_H.
    pub s_h: f64,
    /// σ_F.
    pub sigma_f_mpa: f64,
    /// σ_FP.
    pub sigma_fp_mpa: f64,
    /// S_F = σ_Flim Y_ST Y_NT Y_δrelT Y_RrelT Y_X (Y_M) / σ_F.
    pub s_f: f64,
    /// Every factor of this gear (mesh factors included).
    pub factors: Factors,
}

/// A pair's result ([`PairRating::default`] is an empty one: a buffer for
/// [`PreparedMesh::rate_into`]).
#[derive(Debug, Clone, Default, Serialize)]
pub struct PairRating {
    /// Mesh-level factors and intermediate values.
    pub mesh_factors: Factors,
    /// Pinion and wheel.
    pub gears: [GearRating; 2],
    /// Limits applied and methods used outside their range, each with its severity (the
    /// intermediate resonance range is a warning, the others information).
    pub notes: Vec<crate::check::Note>,
    /// Where the mesh runs against its resonance speed (its figures are in the factors too).
    #[serde(skip)]
    pub resonance: Resonance,
    /// What [`PreparedMesh::rate_at_cycles`] takes from this rating to rate it again at other
    /// load cycles.
    #[serde(skip)]
    pub(crate) again: Again,
}

/// Where a rating's notes of each part end and the mesh's Z_L Z_v Z_R, for
/// [`PreparedMesh::rate_at_cycles`]: the notes run the mesh's, the pinion's, the wheel's, then
/// any a caller added (a planetary stage's "larger of the meshes" K_v).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Again {
    /// The number of the mesh's notes.
    pub mesh_notes: u32,
    /// The number of the mesh's and both gears' notes.
    pub gear_notes_end: u32,
    /// Z_L Z_v Z_R as the gears took it.
    pub z_lvr: f64,
    /// Whether the rating is as [`PreparedMesh::rate`] made it, in the mesh's order of gears
    /// and notes: false by default and for a pair rated with its gears' roles exchanged
    /// (`gear_pair::rate` swaps the gears and puts a note first), which cannot be rated again.
    pub rerate: bool,
}

pub use iso6336_1::ResonanceRange;

/// Where a mesh runs against its resonance speed (ISO 6336-1:2006 6.5): the resonance ratio
/// N = n_1/n_E1, the lower limit N_S of the main resonance range and the range N lies in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resonance {
    /// N = n_1/n_E1 (ISO 6336-1:2006 Eq. (9)).
    pub ratio_n: f64,
    /// N_S (Eqs. (11), (12)).
    pub lower_limit_n_s: f64,
    /// The range of N.
    pub range: ResonanceRange,
}

impl Default for Resonance {
    fn default() -> Self {
        Resonance { ratio_n: 0.0, lower_limit_n_s: 0.85, range: ResonanceRange::Subcritical }
    }
}

impl Resonance {
    /// Whether N lies in the main resonance range N_S < N <= 1.15, where ISO 6336-1:2006 6.5
    /// says a gear is not to run (K_v of Eq. (20) is an estimate there, not a rating).
    pub(crate) fn in_main_range(&self) -> bool {
        self.range == ResonanceRange::Main
    }

    /// The check's figures: N against the main range.
    pub fn detail(&self) -> String {
        let (n, n_s) = (self.ratio_n, self.lower_limit_n_s);
        if self.in_main_range() {
            format!(
                "N = n_1/n_E1 = {n:.3} lies in the main resonance range N_S = {n_s:.3} < N <= 1.15 (ISO 6336-1:2006 6.5, Eq. (20)): running at this speed is to be avoided; change the speed, the mass or the stiffness"
            )
        } else {
            format!(
                "N = n_1/n_E1 = {n:.3}, outside the main resonance range N_S = {n_s:.3} < N <= 1.15 (ISO 6336-1:2006 6.5)"
            )
        }
    }
}

/// The load of one load case on a pair: what changes from one load case to the next on the
/// same mesh (everything else of a [`PairInput`] is the mesh's, rated once by
/// [`Method::prepare`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairLoad {
    /// Nominal tangential force per mesh at the reference circle, F_t, N.
    pub f_t_n: f64,
    /// Pinion speed (relative to the carrier in a planetary stage), 1/min.
    pub n1_rpm: f64,
    /// K_A.
    pub k_a: f64,
    /// Load cycles of pinion and wheel.
    pub load_cycles: [f64; 2],
}

impl PairInput<'_> {
    /// The load-case part of this input.
    pub fn load(&self) -> PairLoad {
        PairLoad {
            f_t_n: self.f_t_n,
            n1_rpm: self.n1_rpm,
            k_a: self.k_a,
            load_cycles: [self.g1.load_cycles, self.g2.load_cycles],
        }
    }
}

/// A rating method and edition. ISO 6336:2006 method B is the one implemented; a second
/// method or edition (ISO 6336:2019, AGMA 2101) becomes a variant here with its own folder
/// beside `iso6336_2006/`, behind the same [`PairInput`], [`PairLoad`] and [`PairRating`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// ISO 6336-1/-2/-3:2006, method B.
    #[default]
    Iso6336_2006B,
}

impl Method {
    /// The load-independent part of a mesh's rating: geometry, stiffness, tolerances, tooth
    /// forms, materials and the design's overrides resolved once. Rate its load cases with
    /// [`PreparedMesh::rate`]. The load-case part of `p` ([`PairInput::load`]) is not used.
    pub fn prepare(self, p: &PairInput) -> PreparedMesh {
        reuse::prepared(self, p, || self.prepare_fresh(p))
    }

    /// [`Self::prepare`] without the sweep's store: the one place a method's mesh is built, for
    /// the store's two lookups (`reuse::prepared`, `reuse::prepared_shared`), so that a mesh is
    /// the same whichever of them prepared it first (review-21b F3).
    pub(crate) fn prepare_fresh(self, p: &PairInput) -> PreparedMesh {
        match self {
            Method::Iso6336_2006B => PreparedMesh(Prepared::Iso6336_2006B(iso6336_2006::Mesh::new(p))),
        }
    }
}

/// A mesh prepared for rating by one [`Method`] (see [`Method::prepare`]).
#[derive(Debug, Clone)]
pub struct PreparedMesh(Prepared);

#[derive(Debug, Clone)]
enum Prepared {
    Iso6336_2006B(iso6336_2006::Mesh),
}

impl PreparedMesh {
    /// Rates one load case on the mesh.
    #[inline]
    pub fn rate(&self, load: &PairLoad) -> PairRating {
        match &self.0 {
            Prepared::Iso6336_2006B(m) => m.rate(load, None),
        }
    }

    /// [`Self::rate`] into `out`, a caller's buffer holding any earlier rating (of any mesh) or
    /// [`PairRating::default`]: `out` becomes what [`Self::rate`] returns, and the storage of its
    /// notes is kept, so that a caller rating many load cases allocates no notes after the first
    /// and does not move the 1.9 kB result about.
    #[inline]
    pub fn rate_into(&self, load: &PairLoad, out: &mut PairRating) {
        match &self.0 {
            Prepared::Iso6336_2006B(m) => m.rate_over(load, None, out),
        }
    }

    /// Rates one load case with K_v taken as `k_v` where the design does not give it, without
    /// a note of its own (the caller says why): a planetary stage's "larger of the meshes".
    pub(crate) fn rate_with_k_v(&self, load: &PairLoad, k_v: f64) -> PairRating {
        match &self.0 {
            Prepared::Iso6336_2006B(m) => m.rate(load, Some(k_v)),
        }
    }

    /// `prior`, a rating of this mesh (by [`PreparedMesh::rate`], or by a planetary stage's
    /// rating, which may add its K_v note and K_v,own after), rated again at the load cycles
    /// `load_cycles` of pinion and wheel: what rating the same load at those cycles returns, bit
    /// for bit (factors, stresses, notes and their order), without rating the load again. The
    /// cycles change only the life factors (Z_NT, Y_NT) and the limited-life interpolation of
    /// ISO 6336-2:2006 and ISO 6336-3:2006 clause 10, hence the permissible stresses and the
    /// safeties; the stresses, the load factors and the mesh's notes are the prior's. Since
    /// 8c06096 no sweep calls it (the stage's point store rates each load point afresh into a
    /// buffer, which costs less than finding a kept rating of the same loads); the stage's
    /// `StageMemo` / `rate_at_life` and the rating bench's `cycles-*` cases do.
    /// `None` when `prior`'s record of its parts says it is not such a rating: not made by
    /// [`PreparedMesh::rate`], rated by `gear_pair::rate` with its gears exchanged, or with
    /// fewer notes than it was made with. A caller that reorders a rating's public `gears` or
    /// `notes` in another way is not detected: rate again only a rating as it was returned.
    pub fn rate_at_cycles(&self, prior: &PairRating, load_cycles: [f64; 2]) -> Option<PairRating> {
        match &self.0 {
            Prepared::Iso6336_2006B(m) => m.rate_at_cycles(prior, load_cycles),
        }
    }

    /// Whether the design gives this mesh's K_v.
    pub(crate) fn k_v_given(&self) -> bool {
        match &self.0 {
            Prepared::Iso6336_2006B(m) => m.k_v_given(),
        }
    }

    /// Y_F, Y_S and the root geometry of pinion and wheel.
    pub fn root_forms(&self) -> [iso6336_3::RootForm; 2] {
        match &self.0 {
            Prepared::Iso6336_2006B(m) => m.root_forms(),
        }
    }
}

/// Rates one pair (ISO 6336-1/-2/-3:2006, method B), by [`rate_pair_into`]: the same result as
/// [`Method::prepare`] and one [`PreparedMesh::rate`] (with no sweep store on, the mesh is built
/// where it is rated). A caller with several load cases on one mesh prepares it once.
pub fn rate_pair(p: &PairInput) -> PairRating {
    let mut out = PairRating::default();
    rate_pair_into(p, &mut out);
    out
}

/// [`rate_pair`] into `out`, a caller's buffer holding any earlier rating or
/// [`PairRating::default`] (see [`PreparedMesh::rate_into`]). Where no sweep's stores are on
/// (`reuse::on`), the mesh is prepared on this frame and rated where it lies: moved into a
/// [`PreparedMesh`] through the store's lookup it was two copies more of its ~1.5 kB (about
/// 300 instructions a rating). The bits are the same either way (the store keeps what
/// preparing gives).
pub fn rate_pair_into(p: &PairInput, out: &mut PairRating) {
    if reuse::on() {
        return Method::default().prepare(p).rate_into(&p.load(), out);
    }
    match Method::default() {
        Method::Iso6336_2006B => iso6336_2006::Mesh::new(p).rate_over(&p.load(), None, out),
    }
}
