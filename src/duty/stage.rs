//! The planetary stage's life over a drivetrain's duty: each load case of `[duty]` on each
//! side (half its hours to each: turns to either side are taken as equally often, as the
//! rating does) is a bin of the sun torque; both meshes are rated per bin by the rating stage
//! ([`crate::rating::planetary::pair_inputs`]) and each gear's flank and root summed by Miner.
//! Load cycles per bin as in the rating: N = 60 n_rel t, times the planets for sun and ring.

use crate::design::Design;
use crate::design::duty::{DutySettings, ShareOf};
use crate::duty::{
    BinLoad, BinPrep, BinSpec, DutyResult, Failure, GearLife, Spectrum, SpectrumBin, StaticCheck, bin_preps,
    miner_prepared, rate_bin,
};
use crate::gears::kinematics;
use crate::gears::stage::GearSet;
use crate::rating::planetary::StageContext;
use crate::rating::reuse::{PairKey, Recent, SeenOnce};
use crate::rating::{Method, Overrides, PairInput, PairLoad, PreparedMesh};
use crate::vehicle::coupling::CaseCoupling;

/// One load point of the stage: the two meshes' loads at its sun torque and speeds.
struct Point {
    spec: BinSpec,
    inputs: [PairLoad; 2],
    /// Cycles of sun, planet, ring.
    cycles: [f64; 3],
}

/// One bin of a stage's spectrum: the sun's torque and the sun's and ring's speeds.
#[derive(Debug, Clone)]
pub struct StagePoint {
    /// Label.
    pub label: String,
    /// Sun torque (magnitude), N·m.
    pub sun_torque_nm: f64,
    /// Sun speed, 1/min.
    pub sun_speed_rpm: f64,
    /// Ring speed, 1/min.
    pub ring_speed_rpm: f64,
    /// Time over the duty, h.
    pub hours: f64,
}

/// The stage's life over the design's duty, with the devices' wear.
pub fn life(d: &Design, g: &GearSet, couplings: &[CaseCoupling], devices: &crate::clutch::DeviceResults) -> DutyResult {
    let duty = &d.duty;
    let mut points = Vec::new();
    let mut sim_notes = Vec::new();
    let mut engagements = Vec::new();
    for share in duty.shares.iter().filter(|s| s.of == ShareOf::Manoeuvre) {
        match simulated_points(d, devices, &share.load_case, share.hours) {
            Ok((p, e)) => {
                points.extend(p);
                engagements.extend(e);
            }
            Err(e) => {
                sim_notes.push(format!("manoeuvre \"{}\" not simulated, its share left out: {e}", share.load_case))
            }
        }
    }
    for share in duty.shares.iter().filter(|s| s.of == ShareOf::LoadCase) {
        let Some(case) = couplings.iter().find(|c| c.name == share.load_case) else { continue };
        for (side, sc) in crate::ids::sides(&case.outer, &case.inner) {
            points.push(StagePoint {
                label: format!("{} ({side})", case.name),
                sun_torque_nm: sc.sun_torque_nm.abs(),
                sun_speed_rpm: sc.propulsion.speed_rpm,
                ring_speed_rpm: sc.ring_speed_rpm,
                hours: share.hours / 2.0,
            });
        }
    }
    let mut r = points_life(StageContext::of(d), g, &points, &duty.settings);
    if duty.from_life_shares {
        r.notes.insert(
            0,
            crate::detail!(
                "no [duty]: the duty is rating.life_h = {} h shared by load_cases[].life_share_pct, the rest unloaded",
                duty.settings.life_h
            ),
        );
    }
    r.notes.extend(sim_notes);
    if duty.shares.iter().any(|s| s.of == ShareOf::Manoeuvre) {
        r.notes.push("simulated manoeuvres counted by time at level of the sun torque on each side (ISO 6336-6:2019 Annex A: a tooth's load cycles follow the revolutions at each level), 20 classes, half the share's hours to each side".to_string());
    }
    r.devices = crate::duty::devices::wear(d, couplings, devices, &engagements);
    let devices_first = DutyResult::find_first(&[], &r.devices);
    if let Some(dv) = devices_first
        && r.first_to_fail.as_ref().is_none_or(|f| dv.life_h < f.life_h)
    {
        r.first_to_fail = Some(dv);
    }
    r
}

/// The life of a stage's gears over `points` (the sun's spectrum), rated in `ctx`.
pub(crate) fn points_life(ctx: StageContext, g: &GearSet, stage_points: &[StagePoint], s: &DutySettings) -> DutyResult {
    let mut notes = Vec::new();
    if s.application_factor == 1.0 {
        notes.push("K_A = 1 on the duty: ISO 6336-6:2019 takes the load spectrum as the whole load; raise duty.application_factor for shocks the spectrum does not hold".to_string());
    }
    let none = Overrides::new();
    let (spectrum, points, inputs) = load_points(ctx, g, stage_points, s, &none);
    // In a sweep, the whole life of an earlier variant whose duty this is.
    reused_life(ctx, spectrum, &points, inputs.as_ref(), s, |spectrum| {
        gears_life(ctx, spectrum, &points, inputs.as_ref(), s, notes)
    })
}

/// The gears' life over the rated points (the rest of [`points_life`]).
fn gears_life(
    ctx: StageContext,
    spectrum: Spectrum,
    points: &[Point],
    inputs: Option<&[PairInput; 2]>,
    s: &DutySettings,
    mut notes: Vec<String>,
) -> DutyResult {
    let (loads, statics, preps) = match inputs {
        Some(inputs) => rated_bins(ctx, inputs, points, s),
        None => Default::default(),
    };
    let r = ctx.rating;
    use crate::ids::{GearId::*, MeshId::*, RatedGear};
    let names = [(SunPlanet, Sun), (SunPlanet, Planet), (PlanetRing, Planet), (PlanetRing, Ring)];
    // The planet's root in both meshes at once: one root, two sets of bins.
    let planet_root: Vec<BinLoad> = loads[1][1].iter().chain(loads[2][1].iter()).cloned().collect();
    let planet_root = (!planet_root.is_empty()).then(|| {
        // Each bin's prep is its own (bin_preps is a function of each bin alone).
        let p: Vec<BinPrep> = preps[1][1].iter().chain(&preps[2][1]).copied().collect();
        miner_prepared(Failure::Root, planet_root, &p, r.min_safety_bending, s.life_h)
    });
    let mut gears = Vec::with_capacity(4);
    for (((k, [fl, rt]), st), [pf, pr]) in loads.into_iter().enumerate().zip(statics).zip(&preps) {
        gears.push(GearLife {
            mesh: names[k].0.into(),
            gear: names[k].1.into(),
            flank: miner_prepared(Failure::Flank, fl, pf, r.min_safety_contact, s.life_h),
            root: miner_prepared(Failure::Root, rt, pr, r.min_safety_bending, s.life_h),
            static_check: st,
        });
    }
    if gears.iter().any(|g| g.gear == RatedGear::Stage(Planet)) {
        notes.push("the planet's flanks in its two meshes are different flanks and are summed apart; its root sees both meshes (reversed bending, Y_M): each mesh's root sum is shown, and the planet root's life is that of both sums together (planet_root_both_meshes)".to_string());
    }
    let mut first_to_fail = DutyResult::find_first(&gears, &[]);
    if let Some(l) = &planet_root
        && let Some(h) = l.life_h
        && first_to_fail.as_ref().is_none_or(|f| h < f.life_h)
    {
        first_to_fail = Some(crate::duty::FirstToFail { part: "planet root (both meshes)".into(), life_h: h });
    }
    DutyResult::of_gears(s, spectrum, gears, planet_root, first_to_fail, notes)
}

/// What a stage's life reads besides its meshes' inputs ([`PairKey`]), as bits: the duty's
/// settings (life, K_A, curve, beyond the knee, pitting), the minimum safeties and the gears'
/// classes, every spectrum bin (label, torque, speed, hours) and every point with load (label,
/// torque, speed, hours, cycles of sun, planet and ring, both meshes' loads), and the quiet
/// switch (a quiet life's first part to fail, when a gear's flank or root, has no text: final
/// review, review-15a F1; reuse is on only in a sweep's quiet variants, so no output reaches it
/// today, and the study's first part to fail is the planet root, whose text is fixed, so no
/// test shows it).
#[derive(Clone, PartialEq)]
struct LifeKey {
    quiet: bool,
    meshes: Option<[PairKey; 2]>,
    settings:
        ([u64; 4], crate::design::duty::SnCurve, crate::rating::life::BeyondEndurance, crate::design::duty::Pitting),
    classes: [[crate::rating::materials::IsoClass; 2]; 2],
    spectrum: Vec<(String, [u64; 3])>,
    points: Vec<(String, [u64; 6], [[u64; 5]; 2])>,
}

impl LifeKey {
    fn settings(
        ctx: StageContext,
        s: &DutySettings,
    ) -> ([u64; 4], crate::design::duty::SnCurve, crate::rating::life::BeyondEndurance, crate::design::duty::Pitting)
    {
        let r = ctx.rating;
        let bits = [s.life_h, s.application_factor, r.min_safety_contact, r.min_safety_bending].map(f64::to_bits);
        (bits, s.sn_curve, s.beyond_endurance, s.pitting)
    }

    fn classes(ctx: StageContext) -> [[crate::rating::materials::IsoClass; 2]; 2] {
        let m = ctx.materials;
        [[m.sun.iso_class, m.planet.iso_class], [m.planet.iso_class, m.ring.iso_class]]
    }

    fn bin(b: &SpectrumBin) -> [u64; 3] {
        [b.torque_nm, b.speed_rpm, b.hours].map(f64::to_bits)
    }

    fn point(p: &Point) -> ([u64; 6], [[u64; 5]; 2]) {
        let q = &p.spec;
        let nums = [q.torque_nm, q.speed_rpm, q.hours, p.cycles[0], p.cycles[1], p.cycles[2]].map(f64::to_bits);
        (nums, p.inputs.map(|l| [l.f_t_n, l.n1_rpm, l.k_a, l.load_cycles[0], l.load_cycles[1]].map(f64::to_bits)))
    }

    /// Whether this key is that of the given duty (every field compared, without building a
    /// key).
    fn matches(
        &self,
        ctx: StageContext,
        spectrum: &Spectrum,
        points: &[Point],
        inputs: Option<&[PairInput; 2]>,
        s: &DutySettings,
    ) -> bool {
        let LifeKey { quiet, meshes, settings, classes, spectrum: bins, points: kept } = self;
        let method = Method::default();
        *quiet == crate::quiet()
            && *settings == LifeKey::settings(ctx, s)
            && *classes == LifeKey::classes(ctx)
            && bins.len() == spectrum.bins.len()
            && kept.len() == points.len()
            && bins.iter().zip(&spectrum.bins).all(|((label, x), b)| *x == LifeKey::bin(b) && *label == b.label)
            && kept
                .iter()
                .zip(points)
                .all(|((label, nums, loads), p)| (*nums, *loads) == LifeKey::point(p) && *label == p.spec.label)
            && match (meshes, inputs) {
                (None, None) => true,
                (Some(k), Some(i)) => k[0].matches(method, &i[0]) && k[1].matches(method, &i[1]),
                _ => false,
            }
    }

    fn of(
        ctx: StageContext,
        spectrum: &Spectrum,
        points: &[Point],
        inputs: Option<&[PairInput; 2]>,
        s: &DutySettings,
    ) -> LifeKey {
        let method = Method::default();
        LifeKey {
            quiet: crate::quiet(),
            meshes: inputs.map(|i| [PairKey::of(method, &i[0]), PairKey::of(method, &i[1])]),
            settings: LifeKey::settings(ctx, s),
            classes: LifeKey::classes(ctx),
            spectrum: spectrum.bins.iter().map(|b| (b.label.clone(), LifeKey::bin(b))).collect(),
            points: points
                .iter()
                .map(|p| {
                    let (nums, loads) = LifeKey::point(p);
                    (p.spec.label.clone(), nums, loads)
                })
                .collect(),
        }
    }

    /// A fingerprint of the duty's numbers, the settings and the gears' materials (equal keys
    /// give equal fingerprints where the key holds the materials; a duty with no loaded point
    /// holds none, so its fingerprints may differ and such a life is not kept: cost only,
    /// review-20a F8): it decides only whether a life is kept, never whether one is
    /// taken. The materials are in it because a sweep of a material and the life together
    /// (the bench's keys that do not feed the search) gives every duty once per material: a
    /// fingerprint of the duty alone took the second material's life for the first's duty come
    /// again, and kept a copy of a life that no variant took (issue 14).
    fn fingerprint(ctx: StageContext, spectrum: &Spectrum, points: &[Point], s: &DutySettings) -> u64 {
        let mix = fingerprint_mix;
        let h = spectrum.bins.iter().flat_map(LifeKey::bin).fold(points.len() as u64, mix);
        let h = points.iter().fold(h, |h, p| {
            let (nums, loads) = LifeKey::point(p);
            nums.into_iter().chain(loads.into_iter().flatten()).fold(h, mix)
        });
        let h = LifeKey::settings(ctx, s).0.into_iter().fold(h, mix);
        let m = ctx.materials;
        [&m.sun, &m.planet, &m.ring].into_iter().fold(h, |h, mat| {
            let h = mix(mix(h, mat.sigma_hlim_mpa[1].to_bits()), mat.sigma_flim_mpa[1].to_bits());
            mat.name.bytes().fold(mix(h, mat.name.len() as u64), |h, b| mix(h, u64::from(b)))
        })
    }
}

thread_local! {
    /// The lives of a sweep's recent duties (issue 14: a sweep of the devices changes nothing
    /// of the stage's duty), and the fingerprints of duties seen once and not kept.
    static LIVES: std::cell::RefCell<Recent<LifeKey, DutyResult>> = const { std::cell::RefCell::new(Recent::new(4)) };
    static LIVES_SEEN: std::cell::RefCell<SeenOnce> = const { std::cell::RefCell::new(SeenOnce::new()) };
}

/// The stage's life (`compute`), in a sweep taken from an earlier variant whose duty is this
/// one ([`LifeKey`]: the meshes, the settings, the spectrum and every rated point, bit for bit).
/// A life is kept when its duty comes a second time: in a sweep of the life or of the load
/// cases every variant's duty is new and nothing is cloned into the store.
fn reused_life(
    ctx: StageContext,
    spectrum: Spectrum,
    points: &[Point],
    inputs: Option<&[PairInput; 2]>,
    s: &DutySettings,
    compute: impl FnOnce(Spectrum) -> DutyResult,
) -> DutyResult {
    if !crate::rating::reuse::on() {
        return compute(spectrum);
    }
    let hit = LIVES.with_borrow_mut(|store| store.find_by(|k| k.matches(ctx, &spectrum, points, inputs, s)));
    if let Some(v) = hit {
        return v;
    }
    let print = LifeKey::fingerprint(ctx, &spectrum, points, s);
    let seen = LIVES_SEEN.with_borrow_mut(|q| q.again(print));
    // The key from the spectrum as given (a copy, only for a life that is kept).
    let key = seen.then(|| LifeKey::of(ctx, &spectrum, points, inputs, s));
    let v = compute(spectrum);
    if let Some(key) = key {
        LIVES.with_borrow_mut(|store| store.keep(key, v.clone()));
    }
    v
}

/// What the duty's bin ratings and static checks read besides the two meshes' preparation
/// inputs: each point with load's label, torque, speed and both meshes' loads without their
/// cycles (a bin is rated at the cycles of its S–N curve's points, the static check at none),
/// the gears' classes, the duty's curve settings and the minimum safeties. A point's hours
/// and cycles are the one thing of it the ratings do not read: [`rated_bins`] copies them into
/// each bin.
#[derive(Clone, PartialEq)]
struct BinsKey {
    points: Vec<(String, f64, f64, [PairLoad; 2])>,
    classes: [[crate::rating::materials::IsoClass; 2]; 2],
    sn_curve: crate::design::duty::SnCurve,
    beyond: crate::rating::life::BeyondEndurance,
    pitting: crate::design::duty::Pitting,
    min_safety: (f64, f64),
}

impl BinsKey {
    /// Whether `points` and the rest are this key (every field compared, as `==` on a key
    /// built from them would, without building one).
    fn matches(
        &self,
        points: &[Point],
        classes: &[[crate::rating::materials::IsoClass; 2]; 2],
        s: &DutySettings,
        min_safety: (f64, f64),
    ) -> bool {
        let BinsKey { points: kept, classes: c, sn_curve, beyond, pitting, min_safety: m } = self;
        *m == min_safety
            && c == classes
            && *sn_curve == s.sn_curve
            && *beyond == s.beyond_endurance
            && *pitting == s.pitting
            && kept.len() == points.len()
            && kept.iter().zip(points).all(|((label, t, n, loads), p)| {
                *t == p.spec.torque_nm
                    && *n == p.spec.speed_rpm
                    && *loads == p.inputs.map(without_cycles)
                    && *label == p.spec.label
            })
    }
}

/// A load without its cycles (what the bins' ratings read of it).
fn without_cycles(l: PairLoad) -> PairLoad {
    PairLoad { load_cycles: [0.0, 0.0], ..l }
}

/// Per mesh and gear, the flank and root loads of every point, the static checks, and per mesh
/// and gear each flank and root bin's [`BinPrep`] (a function of its stress and curve, which
/// the hours do not change).
type RatedBins = ([[Vec<BinLoad>; 2]; 4], Vec<StaticCheck>, [[Vec<BinPrep>; 2]; 4]);

thread_local! {
    /// The bin ratings of a sweep's recent duties, by their meshes' inputs and [`BinsKey`]
    /// (issue 14: a sweep of `rating.life_h` changes every bin's hours and nothing the ratings
    /// read), each kept only the second time its inputs come (their [`bins_fingerprint`] in
    /// `BINS_SEEN`): a sweep that moves a load every variant copies nothing into it.
    static BINS: std::cell::RefCell<Recent<([PairKey; 2], BinsKey), RatedBins>> =
        const { std::cell::RefCell::new(Recent::new(4)) };
    /// Fingerprints of bin ratings made once and not kept ([`bins_fingerprint`]).
    static BINS_SEEN: std::cell::RefCell<SeenOnce> = const { std::cell::RefCell::new(SeenOnce::new()) };
}

/// One step of the store fingerprints' hash ([`bins_fingerprint`], `LifeKey::fingerprint`):
/// a rotate, xor and odd multiply of the bits taken so far.
fn fingerprint_mix(h: u64, x: u64) -> u64 {
    (h.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95)
}

/// A fingerprint of what the bins of `points` on the meshes of `inputs` are rated from: each
/// point's torque and speed and both meshes' F_t and n_1 (not K_A: a sweep of K_A alone keeps a
/// rating every second variant that the store's key, which holds K_A, never gives out: a copy
/// for nothing, never a wrong take), and of each mesh its working centre distance, face widths
/// and both gears' σ_Hlim and σ_Flim, as bits (equal inputs, equal fingerprints). It decides
/// only whether a rating is kept, never whether one is taken.
fn bins_fingerprint(inputs: &[PairInput; 2], points: &[Point]) -> u64 {
    let mix = fingerprint_mix;
    let h = inputs.iter().fold(points.len() as u64, |h, p| {
        [
            p.mesh.working_center_distance_mm,
            p.g1.gear.face_width_mm,
            p.g2.gear.face_width_mm,
            p.g1.sigma_hlim_mpa,
            p.g1.sigma_flim_mpa,
            p.g2.sigma_hlim_mpa,
            p.g2.sigma_flim_mpa,
        ]
        .into_iter()
        .fold(h, |h, x| mix(h, x.to_bits()))
    });
    points.iter().fold(h, |h, p| {
        let [a, b] = &p.inputs;
        [p.spec.torque_nm, p.spec.speed_rpm, a.f_t_n, a.n1_rpm, b.f_t_n, b.n1_rpm]
            .into_iter()
            .fold(h, |h, x| mix(h, x.to_bits()))
    })
}

/// Forgets the duty's reused bin ratings on this thread (after a panic in a sweep's worker).
pub(crate) fn clear_reuse() {
    crate::duty::clear_hints();
    Recent::clear(&BINS);
    BINS_SEEN.with_borrow_mut(|q| q.clear());
    Recent::clear(&LIVES);
    LIVES_SEEN.with_borrow_mut(|q| q.clear());
}

/// Both meshes prepared from `inputs`, every point's bins rated on them and the static check
/// at the duty's peak sun torque (K_A = 1, on the static limb), with each bin's [`BinPrep`]; in
/// a sweep reused from an earlier variant whose meshes and [`BinsKey`] are the same (kept in
/// `BINS` the second time its inputs came), with this duty's hours and cycles put into the
/// bins (a prep reads neither).
fn rated_bins(ctx: StageContext, inputs: &[PairInput; 2], points: &[Point], s: &DutySettings) -> RatedBins {
    let r = ctx.rating;
    let mats = ctx.materials;
    let classes = [[mats.sun.iso_class, mats.planet.iso_class], [mats.planet.iso_class, mats.ring.iso_class]];
    let min_safety = (r.min_safety_contact, r.min_safety_bending);
    let key = || BinsKey {
        points: points
            .iter()
            .map(|p| (p.spec.label.clone(), p.spec.torque_nm, p.spec.speed_rpm, p.inputs.map(without_cycles)))
            .collect(),
        classes,
        sn_curve: s.sn_curve,
        beyond: s.beyond_endurance,
        pitting: s.pitting,
        min_safety,
    };
    let method = Method::default();
    let compute = || {
        // Shared with the sweep's store of prepared meshes, not copied out of it.
        let shared = inputs.each_ref().map(|p| crate::rating::reuse::prepared_shared(method, p));
        let prepared = [&*shared[0], &*shared[1]];
        let loads = rate_points(classes, points, prepared, s);
        // The static check at the duty's peak sun torque, K_A = 1, on the static limb.
        let peak = points.iter().max_by(|a, b| a.spec.torque_nm.total_cmp(&b.spec.torque_nm));
        let statics: Vec<StaticCheck> = match peak {
            Some(p) => (0..2)
                .flat_map(|m| {
                    let q = PairLoad { k_a: 1.0, load_cycles: [0.0, 0.0], ..p.inputs[m] };
                    StaticCheck::of_rating(&prepared[m].rate(&q), &p.spec.label, p.spec.torque_nm, min_safety)
                })
                .collect(),
            None => Vec::new(),
        };
        let preps = loads.each_ref().map(|g| g.each_ref().map(|b| bin_preps(b)));
        (loads, statics, preps)
    };
    let matches = |(k, rest): &([PairKey; 2], BinsKey)| {
        rest.matches(points, &classes, s, min_safety)
            && k[0].matches(method, &inputs[0])
            && k[1].matches(method, &inputs[1])
    };
    // Kept the second time its inputs come (their fingerprint seen before): in a sweep whose
    // every variant moves a load (a ratio sweep moves the ring speeds) nothing is copied into
    // the store; a sweep of the hours takes the rating from the third variant on.
    let (mut loads, statics, preps) = if !crate::rating::reuse::on() {
        compute()
    } else if let Some(v) = BINS.with_borrow_mut(|store| store.find_by(matches)) {
        v
    } else {
        let seen = BINS_SEEN.with_borrow_mut(|q| q.again(bins_fingerprint(inputs, points)));
        let v = compute();
        if seen {
            let k = ([PairKey::of(method, &inputs[0]), PairKey::of(method, &inputs[1])], key());
            BINS.with_borrow_mut(|store| store.keep(k, v.clone()));
        }
        v
    };
    // Every point has both meshes' bins, pushed in point order (`rate_points`).
    for (j, p) in points.iter().enumerate() {
        for (k, bins) in loads.iter_mut().enumerate() {
            let cycles = p.cycles[k / 2 + k % 2];
            for b in bins.iter_mut().map(|v| &mut v[j]) {
                b.hours = p.spec.hours;
                b.cycles = cycles;
            }
        }
    }
    (loads, statics, preps)
}

/// The stage points as loads of both meshes: the spectrum (every point), the points with load
/// (their meshes' loads and the cycles of sun, planet and ring: N = 60 n_rel t, times the
/// planets for sun and ring), and both meshes' inputs, made at the first point with load
/// (only the loads change from bin to bin; None when no point has load).
fn load_points<'a>(
    ctx: StageContext<'a>,
    g: &GearSet,
    stage_points: &[StagePoint],
    s: &DutySettings,
    none: &'a Overrides,
) -> (Spectrum, Vec<Point>, Option<[PairInput<'a>; 2]>) {
    let n_p = f64::from(g.planets);
    let mut prepared: Option<[PairInput<'a>; 2]> = None;
    let mut points: Vec<Point> = Vec::new();
    let mut spectrum = Spectrum { member: "sun".into(), bins: Vec::new() };
    for sp_pt in stage_points {
        let (t_sun, hours, label) = (sp_pt.sun_torque_nm, sp_pt.hours, sp_pt.label.clone());
        spectrum.bins.push(SpectrumBin {
            label: label.clone(),
            torque_nm: t_sun,
            speed_rpm: sp_pt.sun_speed_rpm,
            hours,
        });
        if t_sun <= 0.0 || hours <= 0.0 {
            continue;
        }
        let sp = kinematics::speeds(g.teeth, sp_pt.sun_speed_rpm, sp_pt.ring_speed_rpm);
        let cycles = [
            crate::units::load_cycles(sp.sun_relative_rpm.abs(), hours) * n_p,
            crate::units::load_cycles(sp.planet_relative_rpm.abs(), hours),
            crate::units::load_cycles(sp.ring_relative_rpm.abs(), hours) * n_p,
        ];
        let f_t = crate::units::N_PER_NM_PER_MM_DIAMETER * t_sun / (g.sun.reference_diameter_mm * n_p);
        prepared.get_or_insert_with(|| {
            let mut inputs = crate::rating::planetary::stage_pair_inputs(ctx, g, cycles, f_t, &sp, none);
            for p in inputs.iter_mut() {
                p.beyond = s.beyond_endurance;
            }
            inputs
        });
        let inputs = crate::rating::planetary::stage_loads(s.application_factor, f_t, &sp, cycles);
        points.push(Point {
            spec: BinSpec { label, torque_nm: t_sun, speed_rpm: sp_pt.sun_speed_rpm, hours, cycles: [0.0, 0.0] },
            inputs,
            cycles,
        });
    }
    (spectrum, points, prepared)
}

/// Per mesh and gear (sun and planet of sun/planet, planet and ring of planet/ring): the flank
/// and root loads of every point.
fn rate_points(
    classes: [[crate::rating::materials::IsoClass; 2]; 2],
    points: &[Point],
    prepared: [&PreparedMesh; 2],
    s: &DutySettings,
) -> [[Vec<BinLoad>; 2]; 4] {
    let mut loads: [[Vec<BinLoad>; 2]; 4] = Default::default();
    for p in points {
        for (m, cyc) in [(0usize, [p.cycles[0], p.cycles[1]]), (1, [p.cycles[1], p.cycles[2]])] {
            let (mesh, base) = (prepared[m], p.inputs[m]);
            let rate = |c: [f64; 2]| mesh.rate(&PairLoad { load_cycles: c, ..base });
            let spec = BinSpec { cycles: cyc, ..p.spec.clone() };
            let [a, b] = rate_bin(&rate, classes[m], s.sn_curve, s.beyond_endurance, s.pitting, &spec, None);
            for (gi, [fl, rt]) in [a, b].into_iter().enumerate() {
                loads[2 * m + gi][0].push(fl);
                loads[2 * m + gi][1].push(rt);
            }
        }
    }
    loads
}

/// Torque classes of a simulated manoeuvre's spectrum.
const SIMULATED_CLASSES: usize = 20;

/// A simulated manoeuvre as stage points, with the devices' closings of its run: its sun torque on each side counted by time at level
/// into [`SIMULATED_CLASSES`] classes up to the run's peak (each rated at its upper edge), with
/// the time-weighted mean sun and ring speeds of each class (the ring turns with the steering
/// motor through gear pair 1 in power coupling, and stands otherwise, as the coupling stage
/// takes it). The manoeuvre's `hours` are shared half to each side, as the load cases' are.
pub(crate) fn simulated_points(
    d: &Design,
    devices: &crate::clutch::DeviceResults,
    name: &str,
    hours: f64,
) -> Result<(Vec<StagePoint>, Option<crate::clutch::SimulatedEngagements>), crate::simulate::SimError> {
    let spec =
        d.simulation.as_ref().ok_or_else(|| crate::simulate::SimError::NoSimulation { path: "design".into() })?;
    let Some(m) = spec.manoeuvres.iter().find(|m| m.name == name) else { return Ok((Vec::new(), None)) };
    let caps = crate::simulate::Capacities::from_devices(devices);
    // Sampled at every step, so the time at each torque level is counted as the integration ran
    // it (a floor of 1 ms here silently skipped steps of a finer `simulation.step_s`).
    let run = crate::simulate::run(d, spec, &caps, m, true, spec.step_s)?;
    // The devices' closings and friction work of one run, for their wear over the share.
    let engagements = crate::clutch::SimulatedEngagements {
        manoeuvre: name.to_string(),
        hours,
        duration_s: m.duration_s,
        closings: run.summary.element_engagements,
        energy_j: run.summary.element_slip_energy_j,
    };
    let samples = &run.samples;
    let total_s = samples.last().map_or(0.0, |x| x.t_s) - samples.first().map_or(0.0, |x| x.t_s);
    let mut out = Vec::new();
    if total_s <= 0.0 {
        return Ok((out, Some(engagements)));
    }
    for (k, side) in crate::ids::Side::BOTH.into_iter().enumerate() {
        let ring = |x: &crate::simulate::Sample| {
            if x.sides[k].mode == crate::vehicle::coupling::Mode::Power {
                x.steering_motor_speed_rpm / d.coupling.gear_pair_1_ratio
            } else {
                0.0
            }
        };
        let top = samples.iter().map(|x| x.sides[k].sun_torque_nm.abs()).filter(|t| t.is_finite()).fold(0.0, f64::max);
        if top <= 0.0 {
            continue;
        }
        let mut time = [0.0; SIMULATED_CLASSES];
        let mut sun = [0.0; SIMULATED_CLASSES];
        let mut rng = [0.0; SIMULATED_CLASSES];
        for w in samples.windows(2) {
            let dt = w[1].t_s - w[0].t_s;
            let t = 0.5 * (w[0].sides[k].sun_torque_nm.abs() + w[1].sides[k].sun_torque_nm.abs());
            if !(dt > 0.0 && t.is_finite()) {
                continue;
            }
            let c = (((t / top) * SIMULATED_CLASSES as f64).ceil() as usize).clamp(1, SIMULATED_CLASSES) - 1;
            time[c] += dt;
            sun[c] += dt * 0.5 * (w[0].sides[k].motor_speed_rpm + w[1].sides[k].motor_speed_rpm);
            rng[c] += dt * 0.5 * (ring(&w[0]) + ring(&w[1]));
        }
        for c in (0..SIMULATED_CLASSES).rev().filter(|&c| time[c] > 0.0) {
            out.push(StagePoint {
                label: format!(
                    "{name} ({side}) {:.0}–{:.0} N·m",
                    top * c as f64 / SIMULATED_CLASSES as f64,
                    top * (c + 1) as f64 / SIMULATED_CLASSES as f64
                ),
                sun_torque_nm: top * (c + 1) as f64 / SIMULATED_CLASSES as f64,
                sun_speed_rpm: sun[c] / time[c],
                ring_speed_rpm: rng[c] / time[c],
                hours: 0.5 * hours * time[c] / total_s,
            });
        }
    }
    Ok((out, Some(engagements)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(life_h: &str, min_safety_bending: &str) -> crate::Analysis {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let text = std::fs::read_to_string(path)
            .unwrap()
            .replace("life_h = 3000.0", life_h)
            .replace("min_safety_bending = 1.4 ", min_safety_bending);
        crate::analyse(crate::design::parse("designs/ngw-study.toml", &text).unwrap())
    }

    fn json(a: &crate::Analysis) -> String {
        serde_json::to_string(a.life.as_ref().unwrap()).unwrap()
    }

    /// designs/ngw-study.toml with each `(from, to)` replaced once, analysed.
    /// (A comment `#K_A` or `#curve` after `[scuffing]` sets the duty's K_A to 1.25 or its
    /// curve to the interpolated one, which the file's keys cannot: it has no `[duty]`.)
    fn study_with(edits: &[(&str, &str)]) -> crate::Analysis {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let mut text = std::fs::read_to_string(path).unwrap();
        for (from, to) in edits {
            assert!(text.contains(from), "{from}");
            text = text.replacen(from, to, 1);
        }
        let mut d = crate::design::parse("designs/ngw-study.toml", &text).unwrap();
        if text.contains("[scuffing] #K_A") {
            d.duty.settings.application_factor = 1.25;
        }
        if text.contains("[scuffing] #curve") {
            d.duty.settings.sn_curve = crate::design::duty::SnCurve::Interpolated;
        }
        crate::analyse(d)
    }

    #[test]
    fn a_sweep_takes_a_whole_life_only_for_the_same_duty() {
        // In a sweep a stage's life seen a second time is kept and the third time taken, to
        // the byte the life computed afresh. A device's service factor leaves the duty as it
        // is (taken); the life, one load case's share, another's radius, the ring's material, the
        // ring's accuracy grade, S_Fmin, the duty's K_A and its S–N curve each change it, and each
        // is what it is afresh: a key
        // that missed one of them would give the first design's life.
        let base: Vec<(&str, &str)> = Vec::new();
        let same = vec![("service_factor = 1.5", "service_factor = 1.8")];
        let others: Vec<(&str, Vec<(&str, &str)>)> = vec![
            ("the life", vec![("life_h = 3000.0", "life_h = 4500.0")]),
            ("a load case's share", vec![("life_share_pct = 10.0", "life_share_pct = 12.0")]),
            (
                "a load case's radius (its torques and speeds)",
                vec![(
                    "radius_in_treads = 2.0\nyaw_rate_rad_s = 1.309\nlife_share_pct = 10.0",
                    "radius_in_treads = 2.5\nyaw_rate_rad_s = 1.309\nlife_share_pct = 10.0",
                )],
            ),
            ("the ring's material", vec![("ring = \"42CrMo\"", "ring = \"34CrNiMo6\"")]),
            ("the ring's accuracy grade", vec![("accuracy_grade_ring = 7", "accuracy_grade_ring = 8")]),
            ("S_Fmin", vec![("min_safety_bending = 1.4 ", "min_safety_bending = 1.5 ")]),
            ("the duty's K_A", vec![("[scuffing]", "[scuffing] #K_A")]),
            ("the duty's curve", vec![("[scuffing]", "[scuffing] #curve")]),
        ];
        // The gears' part of a life (the devices' wear, and so the first part to fail, follow
        // the devices).
        let gears = |a: &crate::Analysis| {
            let mut l = a.life.clone().unwrap();
            (l.devices, l.first_to_fail) = (Vec::new(), None);
            serde_json::to_string(&l).unwrap()
        };
        let fresh_base = json(&study_with(&base));
        let fresh_same = json(&study_with(&same));
        assert!(fresh_same != fresh_base && gears(&study_with(&same)) == gears(&study_with(&base)));
        let fresh: Vec<String> = others.iter().map(|(_, e)| json(&study_with(e))).collect();
        let kept = || LIVES.with_borrow(|s| s.entries_len());
        crate::rating::reuse::within(|| {
            clear_reuse();
            assert!(json(&study_with(&base)) == fresh_base);
            assert_eq!(kept(), 0);
            assert!(json(&study_with(&base)) == fresh_base);
            assert_eq!(kept(), 1);
            assert!(json(&study_with(&same)) == fresh_same, "a device's service factor");
            assert_eq!(kept(), 1, "taken");
            for ((what, edits), want) in others.iter().zip(&fresh) {
                assert!(*want != fresh_base, "{what} changes the life");
                // The first design's life kept (again, when the store of four let it go).
                assert!(json(&study_with(&base)) == fresh_base && json(&study_with(&base)) == fresh_base);
                assert!(json(&study_with(edits)) == *want, "{what}");
                assert!(json(&study_with(edits)) == *want, "{what}, kept");
                assert!(json(&study_with(edits)) == *want, "{what}, taken");
            }
            clear_reuse();
        });
    }

    #[test]
    fn a_sweep_reuses_the_bin_ratings_for_other_hours_and_not_for_other_inputs() {
        // Outside a sweep each duty is computed afresh.
        let fresh_4500 = json(&study("life_h = 4500.0", "min_safety_bending = 1.4 "));
        let fresh_1_5 = json(&study("life_h = 4500.0", "min_safety_bending = 1.5 "));
        assert_ne!(fresh_4500, json(&study("life_h = 3000.0", "min_safety_bending = 1.4 ")));
        // Other accuracy grades, which a mesh's preparation reads (its PairKey) and so every bin
        // of it: the ring's (the planet–ring mesh) and the sun's (the sun–planet mesh), each
        // fresh at 3000 h and at 4500 h.
        let longer = ("life_h = 3000.0", "life_h = 4500.0");
        let grades = [
            ("accuracy_grade_ring = 7", "accuracy_grade_ring = 8"),
            ("accuracy_grade_sun = 6", "accuracy_grade_sun = 7"),
        ];
        let fresh_grades = grades.map(|g| [json(&study_with(&[g])), json(&study_with(&[g, longer]))]);
        for (f, g) in fresh_grades.iter().zip(&grades) {
            assert_ne!(f[0], json(&study_with(&[])), "{} moves the life", g.1);
        }
        let entries = || BINS.with_borrow(|s| s.entries_len());
        crate::rating::reuse::within(|| {
            clear_reuse();
            // Kept the second time its inputs come (the same duty's hours are no part of them).
            study("life_h = 3000.0", "min_safety_bending = 1.4 ");
            assert_eq!(entries(), 0, "kept only when seen again");
            study("life_h = 3000.0", "min_safety_bending = 1.4 ");
            assert_eq!(entries(), 1);
            // Other hours: the same entry, every bin's hours and cycles this duty's own, the
            // duty to the byte what it is computed afresh.
            let a = study("life_h = 4500.0", "min_safety_bending = 1.4 ");
            assert_eq!(entries(), 1);
            assert_eq!(json(&a), fresh_4500);
            // Another S_Fmin, which the static checks read: not taken, and kept when it comes
            // again (the fingerprint leaves S_Fmin out: its second sighting is this one).
            let b = study("life_h = 4500.0", "min_safety_bending = 1.5 ");
            assert_eq!(json(&b), fresh_1_5);
            let b = study("life_h = 4500.0", "min_safety_bending = 1.5 ");
            assert_eq!(entries(), 2);
            assert_eq!(json(&b), fresh_1_5);
            let b = study("life_h = 4500.0", "min_safety_bending = 1.5 ");
            assert_eq!(json(&b), fresh_1_5, "taken");
            // Each other grade: never the kept bins of the design's grades, at its first, second
            // (kept) or third sighting, which is at other hours so that the whole-life store
            // (LIVES, keyed by the hours too) does not answer it and the bins are taken from
            // this store (review-21b F1).
            for (i, (g, fresh)) in grades.iter().zip(&fresh_grades).enumerate() {
                for k in 0..2 {
                    assert_eq!(json(&study_with(&[*g])), fresh[0], "{}, sighting {}", g.1, k + 1);
                }
                assert_eq!(entries(), 3 + i, "{} kept at its second sighting", g.1);
                assert_eq!(json(&study_with(&[*g, longer])), fresh[1], "{} at 4500 h, taken", g.1);
                assert_eq!(entries(), 3 + i, "{} at 4500 h is the kept entry", g.1);
            }
            clear_reuse();
        });
    }
}
