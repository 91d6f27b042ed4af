//! The sweep's reuse of results whose inputs did not change (issue 14): a what-if worker runs
//! variant after variant of one design, and most stages see the same inputs in each (a sweep
//! of `rating.life_h` changes no force, speed or geometry, so no scuffing temperature). Within
//! [`within`] a stage asks its store (a [`Recent`], through [`Recent::get_or_by`] or its own
//! lookup, or a store of its own) for its result by the exact values it is computed from;
//! outside it (every `check`, every test) nothing is kept and each result is computed.
//!
//! The key is the whole input, compared for equality, so a hit returns what the computation
//! would return: the rule of what depends on what needs no upkeep. A stage keeps its most
//! recent entries (a few results; the load points' store up to `POINTS_KEPT`, 256), so memory
//! stays flat in the variant count.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::thread::LocalKey;

/// Runs `f` with reuse switched on for this thread (a sweep's worker wraps its loop in it).
/// The switch is [`crate::quiet::with_reuse`]'s, which the tooth-count search reads too.
pub fn within<T>(f: impl FnOnce() -> T) -> T {
    crate::quiet::with_reuse(f)
}

/// Whether reuse is on for this thread.
pub fn on() -> bool {
    crate::quiet::reuse_on()
}

/// The most recent results of one stage, by their inputs.
pub struct Recent<K, V> {
    entries: VecDeque<(K, V)>,
    /// Where the next lookup starts: a variant asks in the same order as the one before it, so
    /// the entry after the last hit is almost always the one asked for.
    next: usize,
    capacity: usize,
}

impl<K: PartialEq, V: Clone> Recent<K, V> {
    /// An empty store keeping at most `capacity` entries.
    pub const fn new(capacity: usize) -> Recent<K, V> {
        Recent { entries: VecDeque::new(), next: 0, capacity }
    }

    /// The result for `key` from `store` when reuse is on and it was computed before, else
    /// `compute()` (kept when reuse is on). Only the store's own tests call it now (every
    /// store of the pipeline takes [`Recent::get_or_by`] or a store of its own): it was made
    /// public to keep the dead-code lint quiet, and is a test helper instead (review-16 F4).
    #[cfg(test)]
    fn get_or(store: &'static LocalKey<RefCell<Recent<K, V>>>, key: K, compute: impl FnOnce() -> V) -> V {
        if !on() {
            return compute();
        }
        if let Some(v) = store.with_borrow_mut(|s| s.find_by(|k| *k == key)) {
            return v;
        }
        let v = compute();
        store.with_borrow_mut(|s| s.keep(key, v.clone()));
        v
    }

    /// The result for the input from `store` when reuse is on and it was computed before, else
    /// `compute()` (kept when reuse is on), for a key that is costly to build (it owns what the
    /// input borrows): `matches` compares an entry's key with the input, and `key` builds one
    /// only when the result is computed.
    pub fn get_or_by(
        store: &'static LocalKey<RefCell<Recent<K, V>>>,
        matches: impl Fn(&K) -> bool,
        key: impl FnOnce() -> K,
        compute: impl FnOnce() -> V,
    ) -> V {
        if !on() {
            return compute();
        }
        if let Some(v) = store.with_borrow_mut(|s| s.find_by(matches)) {
            return v;
        }
        let v = compute();
        let k = key();
        store.with_borrow_mut(|s| s.keep(k, v.clone()));
        v
    }

    /// A clone of the first entry whose key `matches`, looked up as [`Recent::get_or_by`] does.
    pub(crate) fn find_by(&mut self, matches: impl Fn(&K) -> bool) -> Option<V> {
        let n = self.entries.len();
        let i = (0..n).map(|k| (self.next + k) % n).find(|&i| matches(&self.entries[i].0))?;
        self.next = i + 1;
        Some(self.entries[i].1.clone())
    }

    /// Keeps `value` under `key`, the oldest entry dropped when full.
    pub(crate) fn keep(&mut self, key: K, value: V) {
        if self.entries.len() >= self.capacity {
            self.entries.pop_front();
        }
        self.entries.push_back((key, value));
        self.next = self.entries.len();
    }

    /// How many entries are kept (for tests).
    #[cfg(test)]
    pub(crate) fn entries_len(&self) -> usize {
        self.entries.len()
    }

    /// Forgets every entry (after a panic in a worker, whose entries may be half made).
    pub fn clear(store: &'static LocalKey<RefCell<Recent<K, V>>>) {
        store.with_borrow_mut(|s| {
            s.entries.clear();
            s.next = 0;
        });
    }
}

/// A fingerprint of a scuffing mesh for [`stage_fingerprint`]: equal meshes have equal
/// fingerprints (the bits of a few of its numbers).
fn fingerprint(m: &super::scuffing::ScuffingMesh) -> u64 {
    m.f_t_n.to_bits()
        ^ m.v_m_s.to_bits().rotate_left(13)
        ^ m.teeth[0].to_bits().rotate_left(29)
        ^ m.teeth[1].to_bits().rotate_left(43)
        ^ m.center_distance_mm.to_bits().rotate_left(53)
}

/// [`super::scuffing::rate`], reused in a sweep when the mesh and settings are those of an
/// earlier variant: the scuffing module's store (`scuffing::kept`, by a hash index; quiet,
/// without notes).
pub fn scuffing(m: &super::scuffing::ScuffingMesh, s: &super::scuffing::Settings) -> super::scuffing::ScuffingResult {
    super::scuffing::kept::rate(m, s)
}

// A reused scuffing result is walked by the audit only when its verdict does not say finite
// (outside a sweep, or when it held a NaN or an infinity when it was made).
impl crate::finite::Finite for super::scuffing::ScuffingResult {
    fn is_finite(&self) -> bool {
        self.audit.finite() || crate::finite::walk_is_finite(self)
    }
}

/// A stage's scuffing summary's key: the quiet switch, the `[scuffing]` section and ν40 (the
/// settings and their notes), and each load point's mesh input with its load case and side
/// (`scuffing::stage_inputs`: all that the summary reads of the gear set, the rating rows, the
/// materials and the roughness).
type StageScuffingKey = (
    bool,
    crate::design::scuffing::Spec,
    u64,
    Vec<(crate::ids::MeshId, String, Option<crate::ids::Side>, Option<super::scuffing::ScuffingMesh>)>,
);

thread_local! {
    static STAGE_SCUFFING: RefCell<Recent<StageScuffingKey, super::scuffing::ScuffingSummary>> =
        const { RefCell::new(Recent::new(4)) };
}

/// Fingerprints of inputs seen once and not kept, the last eight: a store keeps a result only
/// the second time its inputs come, so that a sweep whose every variant is new copies nothing
/// into it (the stage's scuffing, the efficiency, the life over the duty, the duty's bin
/// ratings, the clutch results). A fingerprint only decides whether a result is kept, never
/// whether one is taken.
pub(crate) struct SeenOnce(VecDeque<u64>);

impl SeenOnce {
    /// None seen.
    pub(crate) const fn new() -> Self {
        SeenOnce(VecDeque::new())
    }

    /// Whether `print` was seen once before, and is forgotten now; otherwise it is remembered,
    /// the oldest of eight let go.
    pub(crate) fn again(&mut self, print: u64) -> bool {
        match self.0.iter().position(|p| *p == print) {
            Some(at) => {
                self.0.remove(at);
                true
            }
            None => {
                if self.0.len() >= 8 {
                    self.0.pop_front();
                }
                self.0.push_back(print);
                false
            }
        }
    }

    /// Forgets every fingerprint.
    pub(crate) fn clear(&mut self) {
        self.0.clear();
    }
}

thread_local! {
    /// Fingerprints of the stage scuffing inputs seen once and not kept (see [`stage_scuffing`]).
    static STAGE_SCUFFING_SEEN: RefCell<SeenOnce> = const { RefCell::new(SeenOnce::new()) };
}

/// A fingerprint of a stage's scuffing inputs: equal inputs have equal fingerprints. It only
/// decides whether a summary is kept, never whether one is taken.
fn stage_fingerprint(inputs: &[super::scuffing::StageInput]) -> u64 {
    inputs.iter().fold(inputs.len() as u64, |h, i| {
        let x = i.input.as_ref().map_or(0, fingerprint) ^ (i.load_case.len() as u64) ^ ((i.mesh as u64) << 7);
        h.rotate_left(5) ^ x
    })
}

/// A stage's scuffing summary (`compute`), reused whole in a sweep when the quiet switch, the
/// `[scuffing]` section, ν40 and every load point's input are those of an earlier variant (a
/// sweep of the life, the devices or anything that moves no force, speed or factor of the
/// stage): the per-case lookups of [`scuffing`], the notes and the governing cases are not
/// made again. Its cases keep the audit verdicts they were made with. A summary is kept only
/// when its inputs come a second time (their fingerprint seen before): in a sweep whose every
/// variant moves a load (a ratio sweep moves the ring speed of the cases the steering motor
/// serves) nothing is cloned into the store.
pub(crate) fn stage_scuffing(
    spec: &crate::design::scuffing::Spec,
    nu40_mm2_s: f64,
    inputs: &[super::scuffing::StageInput],
    compute: impl FnOnce() -> super::scuffing::ScuffingSummary,
) -> super::scuffing::ScuffingSummary {
    let quiet = crate::quiet();
    let nu = nu40_mm2_s.to_bits();
    let matches = |(q, sp, n, points): &StageScuffingKey| {
        *q == quiet
            && *n == nu
            && points.len() == inputs.len()
            && points.iter().zip(inputs).all(|((m, c, side, x), i)| {
                *m == i.mesh && *side == i.side && *x == i.input && c.as_str() == i.load_case
            })
            && sp == spec
    };
    if !on() {
        return compute();
    }
    if let Some(v) = STAGE_SCUFFING.with_borrow_mut(|s| s.find_by(matches)) {
        return v;
    }
    let print = stage_fingerprint(inputs);
    let seen = STAGE_SCUFFING_SEEN.with_borrow_mut(|q| q.again(print));
    let v = compute();
    if seen {
        let key = (
            quiet,
            spec.clone(),
            nu,
            inputs.iter().map(|i| (i.mesh, i.load_case.to_string(), i.side, i.input)).collect(),
        );
        // A quiet run reads no note (the checks read the governing cases, the audit the
        // numbers): a quiet summary is kept without its notes, so that each variant that takes
        // it copies no text. The key holds the quiet switch, so a run that is not quiet never
        // takes it.
        let mut kept = v.clone();
        if quiet {
            kept.notes = Vec::new();
            for c in &mut kept.cases {
                c.result.notes = Vec::new();
            }
        }
        STAGE_SCUFFING.with_borrow_mut(|s| s.keep(key, kept));
    }
    v
}

/// What the drivetrain's efficiency reads: the quiet switch, `[efficiency]`, ν40 and R_z as
/// bits, the planets, the tooth counts, the three cut gears and both meshes, and each loaded
/// load case's name, side, sun torque, sun speed and ring speed as bits.
type EfficiencyKey = (
    bool,
    crate::design::efficiency::EfficiencySpec,
    [u64; 2],
    (u32, crate::design::model::Teeth, [crate::gears::mesh::CutGear; 3], [crate::gears::mesh::Mesh; 2]),
    Vec<(String, crate::ids::Side, [u64; 3])>,
);

thread_local! {
    static EFFICIENCY: RefCell<Recent<EfficiencyKey, Vec<super::efficiency::CaseEfficiency>>> =
        const { RefCell::new(Recent::new(4)) };
    static EFFICIENCY_SEEN: RefCell<SeenOnce> = const { RefCell::new(SeenOnce::new()) };
}

/// Each loaded load point of the drivetrain's couplings: name, side and the bits of its sun
/// torque, sun speed and ring speed (what the efficiency reads of a coupling).
fn efficiency_points(
    couplings: &[crate::vehicle::coupling::CaseCoupling],
) -> impl Iterator<Item = (&str, crate::ids::Side, [u64; 3])> {
    couplings.iter().flat_map(|c| {
        crate::ids::sides(&c.outer, &c.inner).into_iter().map(move |(side, s)| {
            (c.name.as_str(), side, [s.sun_torque_nm, s.propulsion.speed_rpm, s.ring_speed_rpm].map(f64::to_bits))
        })
    })
}

/// The drivetrain's efficiency per load case (`compute`), reused whole in a sweep when what it
/// reads ([`EfficiencyKey`]) is that of an earlier variant; kept on its second sighting (a
/// fingerprint of the points), and, quiet, without its notes (a quiet run reads none: the key
/// holds the quiet switch).
pub(crate) fn efficiency(
    d: &crate::design::Design,
    g: &crate::gears::stage::GearSet,
    couplings: &[crate::vehicle::coupling::CaseCoupling],
    compute: impl FnOnce() -> Vec<super::efficiency::CaseEfficiency>,
) -> Vec<super::efficiency::CaseEfficiency> {
    if !on() {
        return compute();
    }
    let quiet = crate::quiet();
    let bits = [d.rating.lubricant_viscosity_40c_mm2_s.to_bits(), d.rating.flank_roughness_rz_um.to_bits()];
    let cuts = [g.sun.cut, g.planet.cut, g.ring.cut];
    let matches = |(q, spec, b, (planets, teeth, c, meshes), points): &EfficiencyKey| {
        *q == quiet
            && *b == bits
            && *planets == g.planets
            && *teeth == g.teeth
            && *c == cuts
            && *spec == d.efficiency
            && points.iter().map(|(n, s, x)| (n.as_str(), *s, *x)).eq(efficiency_points(couplings))
            && meshes[0] == g.sun_planet
            && meshes[1] == g.planet_ring
    };
    if let Some(v) = EFFICIENCY.with_borrow_mut(|s| s.find_by(matches)) {
        return v;
    }
    let print = efficiency_points(couplings).fold(couplings.len() as u64, |h, (n, _, x)| {
        x.into_iter().fold(h ^ n.len() as u64, |h, x| (h.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95))
    });
    let seen = EFFICIENCY_SEEN.with_borrow_mut(|q| q.again(print));
    let v = compute();
    if seen {
        let key = (
            quiet,
            d.efficiency,
            bits,
            (g.planets, g.teeth, cuts, [g.sun_planet.clone(), g.planet_ring.clone()]),
            efficiency_points(couplings).map(|(n, s, x)| (n.to_string(), s, x)).collect(),
        );
        let mut kept = v.clone();
        if quiet {
            kept.iter_mut().for_each(|c| c.efficiency.notes = Vec::new());
        }
        EFFICIENCY.with_borrow_mut(|s| s.keep(key, kept));
    }
    v
}

#[cfg(test)]
pub(crate) fn efficiency_entries() -> usize {
    EFFICIENCY.with_borrow(|s| s.entries_len())
}

/// How many stage scuffing summaries are kept on this thread (for tests).
#[cfg(test)]
pub(crate) fn stage_scuffing_entries() -> usize {
    STAGE_SCUFFING.with_borrow(|s| s.entries_len())
}

/// What a mesh's preparation reads of one gear's input: [`super::GearInput`] without its
/// load cycles, owned.
#[derive(Debug, Clone, PartialEq)]
struct GearKey {
    gear: crate::gears::mesh::CutGear,
    material: super::materials::Material,
    sigma_hlim_mpa: f64,
    sigma_flim_mpa: f64,
    accuracy_grade: u32,
    flank_rz_um: f64,
    root_rz_um: f64,
    alternating_bending: bool,
    overrides: super::Overrides,
    blank: super::Blank,
    tolerances: super::GivenTolerances,
}

impl GearKey {
    /// Whether `g` prepares as this key (every field named: a field added to the input fails
    /// to compile here until it is part of the key or said to be unused).
    fn matches(&self, g: &super::GearInput) -> bool {
        let super::GearInput {
            gear,
            material,
            sigma_hlim_mpa,
            sigma_flim_mpa,
            accuracy_grade,
            flank_rz_um,
            root_rz_um,
            load_cycles: _,
            alternating_bending,
            overrides,
            blank,
            tolerances,
        } = g;
        self.gear == *gear
            && self.sigma_hlim_mpa == *sigma_hlim_mpa
            && self.sigma_flim_mpa == *sigma_flim_mpa
            && self.accuracy_grade == *accuracy_grade
            && self.flank_rz_um == *flank_rz_um
            && self.root_rz_um == *root_rz_um
            && self.alternating_bending == *alternating_bending
            && self.blank == *blank
            && self.tolerances == *tolerances
            && self.overrides == **overrides
            && self.material == **material
    }

    fn of(g: &super::GearInput) -> GearKey {
        GearKey {
            gear: g.gear,
            material: g.material.clone(),
            sigma_hlim_mpa: g.sigma_hlim_mpa,
            sigma_flim_mpa: g.sigma_flim_mpa,
            accuracy_grade: g.accuracy_grade,
            flank_rz_um: g.flank_rz_um,
            root_rz_um: g.root_rz_um,
            alternating_bending: g.alternating_bending,
            overrides: g.overrides.clone(),
            blank: g.blank,
            tolerances: g.tolerances,
        }
    }
}

/// What [`super::Method::prepare`] reads of a pair's input: [`super::PairInput`] without its
/// load case ([`super::PairInput::load`]), owned.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PairKey {
    method: super::Method,
    gears: [GearKey; 2],
    mesh: crate::gears::mesh::Mesh,
    k_gamma: f64,
    dynamics: super::Dynamics,
    nu40_mm2_s: f64,
    tip_relief_um: Option<f64>,
    misalignment_um: Option<f64>,
    rack: (f64, f64),
    internal_form: super::iso6336_3::InternalToothForm,
    s_min: (f64, f64),
    beyond: super::life::BeyondEndurance,
    alternating_factor: f64,
    overrides: super::Overrides,
    root_forms: Option<[super::iso6336_3::RootForm; 2]>,
}

impl PairKey {
    /// Whether `p` prepares as this key (every field named, as in [`GearKey::matches`]).
    pub(crate) fn matches(&self, method: super::Method, p: &super::PairInput) -> bool {
        let super::PairInput {
            g1,
            g2,
            mesh,
            f_t_n: _,
            n1_rpm: _,
            k_a: _,
            k_gamma,
            dynamics,
            nu40_mm2_s,
            tip_relief_um,
            misalignment_um,
            rack,
            internal_form,
            s_min,
            beyond,
            alternating_factor,
            overrides,
            root_forms,
        } = p;
        // The mesh first: the entries of one design's sweep differ from each other mostly in
        // their gear set, so a mismatch is found at its first fields, not after the settings
        // every entry shares (a store's lookup compares up to all of its 16 keys).
        self.mesh == *mesh
            && self.method == method
            && self.k_gamma == *k_gamma
            && self.dynamics == *dynamics
            && self.nu40_mm2_s == *nu40_mm2_s
            && self.tip_relief_um == *tip_relief_um
            && self.misalignment_um == *misalignment_um
            && self.rack == *rack
            && self.internal_form == *internal_form
            && self.s_min == *s_min
            && self.beyond == *beyond
            && self.alternating_factor == *alternating_factor
            && self.root_forms == *root_forms
            && self.overrides == **overrides
            && self.gears[0].matches(g1)
            && self.gears[1].matches(g2)
    }

    pub(crate) fn of(method: super::Method, p: &super::PairInput) -> PairKey {
        PairKey {
            method,
            gears: [GearKey::of(&p.g1), GearKey::of(&p.g2)],
            mesh: p.mesh.clone(),
            k_gamma: p.k_gamma,
            dynamics: p.dynamics,
            nu40_mm2_s: p.nu40_mm2_s,
            tip_relief_um: p.tip_relief_um,
            misalignment_um: p.misalignment_um,
            rack: p.rack,
            internal_form: p.internal_form,
            s_min: p.s_min,
            beyond: p.beyond,
            alternating_factor: p.alternating_factor,
            overrides: p.overrides.clone(),
            root_forms: p.root_forms,
        }
    }
}

thread_local! {
    /// Prepared meshes by what their preparation reads, each held once and shared
    /// ([`prepared_shared`] hands out the same mesh, [`prepared`] a copy of it).
    static PREPARED: RefCell<Recent<PairKey, std::rc::Rc<super::PreparedMesh>>> =
        const { RefCell::new(Recent::new(16)) };
}

/// A prepared mesh ([`super::Method::prepare`]: its tooth forms, tolerances and stiffness),
/// reused in a sweep when the pair's input but for its load case is that of an earlier
/// variant; a copy of the mesh the store holds (the crate's own callers share that one).
pub fn prepared(
    method: super::Method,
    p: &super::PairInput,
    compute: impl FnOnce() -> super::PreparedMesh,
) -> super::PreparedMesh {
    if !on() {
        return compute();
    }
    super::PreparedMesh::clone(&shared_or(method, p, compute))
}

/// The mesh `method` prepares from `p`, in a sweep the one this thread prepared before from
/// the same input less its load case ([`PairKey`], as [`prepared`] keys it), shared and not
/// copied: a few kB, of which a copy cost the strength gate's bound of a set and the duty's
/// bins about 1.5 k instructions each (issue 14). Prepared by the same
/// `Method::prepare_fresh` as [`super::Method::prepare`].
pub(crate) fn prepared_shared(method: super::Method, p: &super::PairInput) -> std::rc::Rc<super::PreparedMesh> {
    let fresh = || method.prepare_fresh(p);
    if !on() {
        return std::rc::Rc::new(fresh());
    }
    shared_or(method, p, fresh)
}

/// The store's mesh for `p`, or `compute()`'s, kept (reuse is on).
fn shared_or(
    method: super::Method,
    p: &super::PairInput,
    compute: impl FnOnce() -> super::PreparedMesh,
) -> std::rc::Rc<super::PreparedMesh> {
    Recent::get_or_by(&PREPARED, |k| k.matches(method, p), || PairKey::of(method, p), || std::rc::Rc::new(compute()))
}

/// A load point's loads as bits (equal bits, equal loads; +0 and −0 merely miss).
type LoadBits = [[u64; 5]; 2];

fn load_bits(loads: &[super::PairLoad; 2]) -> LoadBits {
    loads.map(|l| {
        [l.f_t_n.to_bits(), l.n1_rpm.to_bits(), l.k_a.to_bits(), l.load_cycles[0].to_bits(), l.load_cycles[1].to_bits()]
    })
}

/// A hasher for keys of a few exact bits (FxHash's multiply and rotate): the point store's
/// lookups are a few instructions, not a scan of its entries.
#[derive(Default)]
struct BitsHasher(u64);

impl std::hash::Hasher for BitsHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        // A slice of u64 (the loads' bits) is written as its bytes: eight at a time.
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.write_u64(u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]));
        }
        for b in chunks.remainder() {
            self.write_u64(u64::from(*b));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

type BitsMap<K, V> = std::collections::HashMap<K, V, std::hash::BuildHasherDefault<BitsHasher>>;

/// How many load points a thread keeps (and remembers as seen): between half of this many and
/// all of it, always the last half inserted (see [`Generations`]; review-20a F7).
const POINTS_KEPT: usize = 256;

/// A map of recent keys in two generations, so that it forgets its oldest keys and not all
/// at once: a key goes into the newer one, and when that holds `half` keys it becomes the
/// older one and the older one is let go. A key inserted within the last `half` insertions
/// is always found (review-18a F4: a store cleared whole when full forgot every load point of
/// a sweep with more points a variant than it held, and kept nothing).
pub(crate) struct Generations<K, V> {
    newer: BitsMap<K, V>,
    older: BitsMap<K, V>,
    half: usize,
}

impl<K: std::hash::Hash + Eq, V> Generations<K, V> {
    /// Empty, turning over every `half` keys.
    pub(crate) fn new(half: usize) -> Self {
        Generations { newer: BitsMap::default(), older: BitsMap::default(), half: half.max(1) }
    }

    /// The value of `key`, in either generation.
    pub(crate) fn get(&self, key: &K) -> Option<&V> {
        self.newer.get(key).or_else(|| self.older.get(key))
    }

    /// Takes `key` out, with its value if it was there (a key is in one generation at most:
    /// [`Generations::insert`] takes only a key that is in neither).
    pub(crate) fn remove(&mut self, key: &K) -> Option<V> {
        self.newer.remove(key).or_else(|| self.older.remove(key))
    }

    /// Puts `key`, which is in neither generation, into the newer one (turning the generations
    /// over first when it is full: the older one's storage, emptied, becomes the newer one, so
    /// that a turnover allocates nothing) and returns its value there.
    pub(crate) fn insert(&mut self, key: K, value: V) -> &V {
        debug_assert!(self.get(&key).is_none(), "a key is inserted only when it is in neither generation");
        if self.newer.len() >= self.half {
            std::mem::swap(&mut self.older, &mut self.newer);
            self.newer.clear();
        }
        self.newer.entry(key).or_insert(value)
    }

    /// Forgets every key.
    pub(crate) fn clear(&mut self) {
        self.newer.clear();
        self.older.clear();
    }

    /// How many keys are held (for tests).
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.newer.len() + self.older.len()
    }
}

/// The stage meshes' store's value: the number a stage's load points are kept under and the
/// two meshes prepared.
type StageMeshes = (u64, std::rc::Rc<[super::PreparedMesh; 2]>);

thread_local! {
    /// The stages' two meshes, by their inputs less the load and the K_v rule, each with the
    /// number its load points are kept under (never given twice on a thread) and the meshes
    /// prepared from those inputs (shared, so that a stage rating takes them without a copy).
    static STAGE_MESHES: RefCell<Recent<([PairKey; 2], crate::design::PlanetaryKv), StageMeshes>> =
        const { RefCell::new(Recent::new(8)) };
    static NEXT_STAGE: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    /// The pair ratings of recent load points, by their stage's number and their loads' bits.
    static POINTS: RefCell<Generations<(u64, LoadBits), [super::PairRating; 2]>> =
        RefCell::new(Generations::new(POINTS_KEPT / 2));
    /// Load points rated once and not kept.
    static POINTS_SEEN: RefCell<Generations<(u64, LoadBits), ()>> = RefCell::new(Generations::new(POINTS_KEPT / 2));
}

/// A stage's two meshes prepared from `inputs` (`prepare`), with the number under which the
/// stage's load points are kept in a sweep (None outside one). In a sweep both are those of
/// an earlier stage rating whose two meshes' inputs less the load ([`PairKey`], what
/// [`super::Method::prepare`] reads and its own store is keyed by) and K_v rule are these: the
/// same number, and the meshes shared, not prepared or copied again. A stage rating asks
/// once, at its first load point.
pub(crate) fn stage_meshes(
    inputs: &[super::PairInput; 2],
    k_v: crate::design::PlanetaryKv,
    prepare: impl FnOnce() -> [super::PreparedMesh; 2],
) -> (Option<u64>, std::rc::Rc<[super::PreparedMesh; 2]>) {
    if !on() {
        return (None, std::rc::Rc::new(prepare()));
    }
    let method = super::Method::default();
    let (id, meshes) = Recent::get_or_by(
        &STAGE_MESHES,
        |(k, rule)| *rule == k_v && k[0].matches(method, &inputs[0]) && k[1].matches(method, &inputs[1]),
        || ([PairKey::of(method, &inputs[0]), PairKey::of(method, &inputs[1])], k_v),
        || {
            let id = NEXT_STAGE.with(|n| {
                let id = n.get();
                n.set(id + 1);
                id
            });
            (id, std::rc::Rc::new(prepare()))
        },
    );
    (Some(id), meshes)
}

/// Whether `key` was seen before (and then forgotten, so that it counts once), else noted
/// among the recent keys: the "kept the second time" rule of the point store, by exact key.
fn seen_again<K: std::hash::Hash + Eq>(seen: &mut Generations<K, ()>, key: K) -> bool {
    if seen.remove(&key).is_some() {
        return true;
    }
    seen.insert(key, ());
    false
}

/// A stage's load point rated (`rate`: both meshes at `loads` by the stage's K_v rule, into
/// `scratch`, a caller's buffer whose notes' storage is kept from point to point) and read in
/// place by `read`; in a sweep taken from an earlier rating of the same point: the same stage
/// number ([`stage_meshes`]: the same meshes and K_v rule) and the same loads, cycles
/// included. A point is kept when it comes a second time: in a ratio sweep the load points a
/// neighbouring ratio did not move are taken; in a sweep of the life every point's cycles
/// change, nothing is kept, and each point is rated afresh into the buffer (cheaper than
/// rating a kept rating again at other cycles, which copies the whole rating: issue 14).
pub(crate) fn stage_point<R>(
    stage: Option<u64>,
    loads: &[super::PairLoad; 2],
    scratch: &mut [super::PairRating; 2],
    rate: impl FnOnce(&mut [super::PairRating; 2]),
    read: impl FnOnce(&[super::PairRating; 2]) -> R,
) -> R {
    let Some(id) = stage.filter(|_| on()) else {
        rate(scratch);
        return read(scratch);
    };
    let key = (id, load_bits(loads));
    let mut read = Some(read);
    let kept = POINTS.with_borrow(|s| s.get(&key).and_then(|v| read.take().map(|f| f(v))));
    if let Some(r) = kept {
        #[cfg(test)]
        POINT_HITS.with(|n| n.set(n.get() + 1));
        return r;
    }
    let Some(read) = read else { unreachable!("`read` is taken only on a hit") };
    rate(scratch);
    if POINTS_SEEN.with_borrow_mut(|s| seen_again(s, key)) {
        POINTS.with_borrow_mut(|s| {
            s.insert(key, scratch.clone());
        });
    }
    read(scratch)
}

#[cfg(test)]
thread_local! {
    /// How many load points were taken from the store (for tests).
    pub(crate) static POINT_HITS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// The inputs of a scuffing result kept on this thread (for tests that need a real mesh).
#[cfg(test)]
pub(crate) fn a_scuffing_key() -> Option<(super::scuffing::ScuffingMesh, super::scuffing::Settings)> {
    super::scuffing::kept::a_key()
}

/// Forgets every stage's entries on this thread.
pub fn clear() {
    super::scuffing::kept::clear();
    Recent::clear(&STAGE_SCUFFING);
    STAGE_SCUFFING_SEEN.with_borrow_mut(|s| s.clear());
    Recent::clear(&PREPARED);
    Recent::clear(&STAGE_MESHES);
    POINTS.with_borrow_mut(|s| s.clear());
    POINTS_SEEN.with_borrow_mut(|s| s.clear());
    Recent::clear(&EFFICIENCY);
    EFFICIENCY_SEEN.with_borrow_mut(|s| s.clear());
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn a_fingerprint_is_seen_again_once_and_eight_others_push_it_out() {
        let mut seen = SeenOnce::new();
        assert!(!seen.again(7), "first time");
        assert!(seen.again(7), "second time");
        assert!(!seen.again(7), "taken the second time, so new again");
        // 7 is remembered; eight others let it go (the oldest), seven would not.
        for p in 100..107 {
            assert!(!seen.again(p));
        }
        assert!(seen.again(7), "seven others keep it");
        assert!(!seen.again(7));
        for p in 200..208 {
            assert!(!seen.again(p));
        }
        assert!(!seen.again(7), "eight others let it go");
        seen.clear();
        assert!(!seen.again(200), "cleared");
    }

    thread_local! {
        static T: RefCell<Recent<u32, u32>> = const { RefCell::new(Recent::new(2)) };
    }

    #[test]
    fn the_seen_points_forget_their_oldest_not_all_at_once() {
        // Two generations of `half` keys: a key inserted within the last `half` insertions is
        // found; older ones go a generation at a time. A store cleared whole when full
        // (review-18a F4) forgot the key inserted just before its clear: here key `half - 1`
        // survives the turnover that the next insertion makes.
        let half = 4;
        let mut g: Generations<u64, u64> = Generations::new(half);
        for k in 0..half as u64 {
            g.insert(k, 10 * k);
        }
        g.insert(100, 1000);
        for k in 0..half as u64 {
            assert_eq!(g.get(&k), Some(&(10 * k)), "{k}: within the last generation");
        }
        assert_eq!(g.get(&100), Some(&1000));
        // Another `half` keys turn the generations over again: 0..half are let go.
        for k in 200..200 + half as u64 - 1 {
            g.insert(k, k);
        }
        g.insert(300, 300);
        assert!((0..half as u64).all(|k| g.get(&k).is_none()), "the oldest generation let go");
        assert_eq!(g.get(&100), Some(&1000), "the generation before kept");
        assert!(g.len() <= 2 * half);
        // The "seen again" rule: a key counts once.
        let mut seen: Generations<u64, ()> = Generations::new(half);
        assert!(!seen_again(&mut seen, 7));
        assert!(seen_again(&mut seen, 7));
        assert!(!seen_again(&mut seen, 7), "taken the second time, so new again");
        g.clear();
        assert_eq!(g.len(), 0);
    }

    #[test]
    fn computes_outside_a_sweep_and_reuses_inside() {
        let calls = Cell::new(0);
        let f = |k: u32| {
            Recent::get_or(&T, k, || {
                calls.set(calls.get() + 1);
                k * 10
            })
        };
        assert_eq!((f(1), f(1)), (10, 10));
        assert_eq!(calls.get(), 2, "outside `within` nothing is kept");
        within(|| {
            assert_eq!((f(1), f(1), f(2), f(1)), (10, 10, 20, 10));
            assert_eq!(calls.get(), 4, "1 and 2 computed once each");
            // A third key pushes out the oldest (capacity 2).
            assert_eq!(f(3), 30);
            assert_eq!(f(1), 10);
            assert_eq!(calls.get(), 6);
        });
        assert!(!on());
    }

    #[test]
    fn a_shared_prepared_mesh_is_the_fresh_one_and_shared_only_for_the_same_input() {
        use crate::rating::iso6336_2006::fixture::spur_18_37;
        use crate::rating::{Method, PairLoad};
        let p = spur_18_37(&[]);
        let load = PairLoad { f_t_n: 1500.0, n1_rpm: 700.0, k_a: 1.25, load_cycles: [2e5, 1e5] };
        // The fresh side: `Method::prepare` outside a sweep (no store).
        let fresh = Method::default().prepare(&p).rate(&load);
        let other = super::super::PairInput { f_t_n: 9000.0, n1_rpm: 3000.0, k_a: 1.5, ..spur_18_37(&[]) };
        let mut harder = spur_18_37(&[]);
        harder.g1.sigma_hlim_mpa = 1650.0;
        let mut rougher = spur_18_37(&[]);
        rougher.g2.root_rz_um *= 4.0;
        let fresh_harder = Method::default().prepare(&harder).rate(&load);
        let fresh_rougher = Method::default().prepare(&rougher).rate(&load);
        assert_ne!(fresh_harder.gears[0].s_h, fresh.gears[0].s_h);
        assert_ne!(fresh_rougher.gears[1].s_f, fresh.gears[1].s_f);
        // Outside a sweep: prepared afresh, as `Method::prepare`.
        assert_eq!(prepared_shared(Method::default(), &p).rate(&load).gears[0].factors, fresh.gears[0].factors);
        within(|| {
            clear();
            let first = prepared_shared(Method::default(), &p);
            // Another load case of the same mesh: the same mesh, shared, and the same rating.
            let again = prepared_shared(Method::default(), &other);
            assert!(std::rc::Rc::ptr_eq(&first, &again));
            assert_eq!(again.rate(&load).gears[0].factors, fresh.gears[0].factors);
            assert_eq!(again.rate(&load).gears[1].s_f, fresh.gears[1].s_f);
            // Another σ_Hlim or root roughness: prepared anew, rated as afresh.
            let h = prepared_shared(Method::default(), &harder);
            assert!(!std::rc::Rc::ptr_eq(&first, &h));
            assert_eq!(h.rate(&load).gears[0].s_h, fresh_harder.gears[0].s_h);
            let r = prepared_shared(Method::default(), &rougher);
            assert_eq!(r.rate(&load).gears[1].s_f, fresh_rougher.gears[1].s_f);
            // `Method::prepare` in a sweep copies the store's mesh: the same rating.
            assert_eq!(Method::default().prepare(&harder).rate(&load).gears[0].s_h, fresh_harder.gears[0].s_h);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 3);
            clear();
        });
    }

    #[test]
    fn a_prepared_mesh_is_reused_for_another_load_and_not_for_another_gear() {
        use crate::rating::iso6336_2006::fixture::spur_18_37;
        use crate::rating::{Method, PairLoad};
        let p = spur_18_37(&[]);
        let load = PairLoad { f_t_n: 1500.0, n1_rpm: 700.0, k_a: 1.25, load_cycles: [2e5, 1e5] };
        let fresh = Method::default().prepare(&p).rate(&load);
        // Another load case of the same mesh, and a harder material of the pinion.
        let other = super::super::PairInput { f_t_n: 9000.0, n1_rpm: 3000.0, k_a: 1.5, ..spur_18_37(&[]) };
        let mut harder = spur_18_37(&[]);
        harder.g1.sigma_hlim_mpa = 1650.0;
        let fresh_harder = Method::default().prepare(&harder).rate(&load);
        assert_ne!(fresh_harder.gears[0].s_h, fresh.gears[0].s_h);
        within(|| {
            clear();
            let first = Method::default().prepare(&p);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 1);
            // The load is no part of the key: the same entry, and the same rating.
            let again = Method::default().prepare(&other);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 1);
            assert_eq!(again.rate(&load).gears[0].factors, fresh.gears[0].factors);
            assert_eq!(first.rate(&load).gears[1].s_f, fresh.gears[1].s_f);
            // σ_Hlim is: a second entry, rated as it would be afresh.
            let h = Method::default().prepare(&harder);
            assert_eq!(PREPARED.with_borrow(|s| s.entries.len()), 2);
            assert_eq!(h.rate(&load).gears[0].s_h, fresh_harder.gears[0].s_h);
            clear();
        });
    }
}
