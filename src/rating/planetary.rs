//! The planetary stage rated over every load case and side: the sun–planet mesh (external) and
//! the planet–ring mesh (internal), each gear's contact and bending safety, and the case that
//! governs each gear. Loads: F_t = 2000 T_sun / (d_sun n_p) per planet mesh with K_γ; speeds
//! relative to the carrier from the Willis equation; load cycles
//! N = 60 n_rel t (times n_p for sun and ring, which meet every planet each revolution).
//! A load case's hours are the life times its share; a stage spends half of them as the outer
//! side and half as the inner (turns to either side equally often). A case with no share is
//! a peak: its cycles are zero and it is rated on the static limb of the life curves.

use serde::Serialize;

use crate::check::{Check, Note};

use crate::design::stage::StageGear;
use crate::design::{BasicRack, Design, MaterialChoice, PlanetaryKv, PlanetarySpec, RatingSettings, StageScope};
use crate::gears::kinematics;
use crate::gears::stage::GearSet;
use crate::ids::{GearId, MeshId, Side};
use crate::rating::iso6336_3::{InternalToothForm, ShaperCutter};
use crate::rating::{
    Dynamics, Factors, GearInput, Method, PairInput, PairLoad, PairRating, PreparedMesh, Resonance, Symbol,
};
use crate::units::load_cycles;
use crate::vehicle::coupling::CaseCoupling;

/// One gear of one mesh in one load case and side.
#[derive(Debug, Clone, Serialize)]
pub struct RatingRow {
    /// `sun_planet` or `planet_ring`.
    pub mesh: MeshId,
    /// The load case.
    pub load_case: String,
    /// `outer` or `inner`; None for a planetary stage's one load point (`-`).
    #[serde(serialize_with = "crate::ids::side_or_dash")]
    pub side: Option<Side>,
    /// `sun`, `planet` or `ring`.
    pub gear: GearId,
    /// σ_H.
    pub sigma_h_mpa: f64,
    /// σ_HP.
    pub sigma_hp_mpa: f64,
    /// S_H.
    pub s_h: f64,
    /// σ_F.
    pub sigma_f_mpa: f64,
    /// σ_FP.
    pub sigma_fp_mpa: f64,
    /// S_F.
    pub s_f: f64,
    /// Every factor.
    pub factors: Factors,
}

// The finiteness audit's first walk over the rows (`crate::finite::Finite`): every field
// named, so that a field added fails to compile here until it is checked.
impl crate::finite::Finite for RatingRow {
    fn is_finite(&self) -> bool {
        let RatingRow {
            mesh: _,
            load_case: _,
            side: _,
            gear: _,
            sigma_h_mpa,
            sigma_hp_mpa,
            s_h,
            sigma_f_mpa,
            sigma_fp_mpa,
            s_f,
            factors,
        } = self;
        [*sigma_h_mpa, *sigma_hp_mpa, *s_h, *sigma_f_mpa, *sigma_fp_mpa, *s_f].iter().all(|v| v.is_finite())
            && crate::finite::Finite::is_finite(factors)
    }
}

impl crate::finite::Finite for Factors {
    fn is_finite(&self) -> bool {
        self.all_finite()
    }
}

/// The lowest safety of one gear in one mesh over all cases.
#[derive(Debug, Clone, Serialize)]
pub struct Governing {
    /// Mesh.
    pub mesh: MeshId,
    /// Gear.
    pub gear: GearId,
    /// Lowest S_H and where.
    pub s_h: f64,
    /// The case and side of the lowest S_H.
    pub s_h_case: String,
    /// The load case and side of the lowest S_H as identities, to find its row by.
    #[serde(skip)]
    pub s_h_at: (String, Option<Side>),
    /// σ_H and σ_HP there.
    pub sigma_h_mpa: f64,
    /// σ_HP there.
    pub sigma_hp_mpa: f64,
    /// Lowest S_F.
    pub s_f: f64,
    /// The case and side of the lowest S_F.
    pub s_f_case: String,
    /// σ_F there.
    pub sigma_f_mpa: f64,
    /// σ_FP there.
    pub sigma_fp_mpa: f64,
}

/// The stage's rating.
#[derive(Debug, Clone, Serialize)]
pub struct StageRating {
    /// Every row.
    #[serde(serialize_with = "crate::finite::audited")]
    pub rows: Vec<RatingRow>,
    /// Per mesh and gear, the governing case.
    pub governing: Vec<Governing>,
    /// S_Hmin, S_Fmin.
    pub min_safety: (f64, f64),
    /// Notes of every pair rating, without repeats, with their severity.
    pub notes: Vec<Note>,
    /// Per mesh, where it runs against its resonance speed: the load case and side with the
    /// highest resonance ratio N in the main resonance range, or the highest N of all.
    pub resonance: Vec<MeshResonance>,
    /// K_γ against the usual value of the planet count, when it differs (a warning when lower).
    pub k_gamma_note: Option<KGammaNote>,
}

/// One mesh's resonance over the load cases (ISO 6336-1:2006 6.5).
#[derive(Debug, Clone, Serialize)]
pub struct MeshResonance {
    /// `sun_planet` or `planet_ring`.
    pub mesh: MeshId,
    /// The load case and side shown (`2 B steady (outer)`).
    pub case: String,
    /// N = n_1/n_E1 there.
    pub ratio_n: f64,
    /// N_S there.
    pub lower_limit_n_s: f64,
    /// How many rated load points lie in the main resonance range.
    pub in_main_range: usize,
    #[serde(skip)]
    resonance: Resonance,
}

impl MeshResonance {
    /// The check: no load point in the main resonance range (ISO 6336-1:2006 6.5).
    pub fn check(&self) -> Check {
        let mesh = self.mesh.label();
        let more = match self.in_main_range {
            0 | 1 => String::new(),
            k => format!(" (and {} more load points)", k - 1),
        };
        Check::new(
            crate::detail!("resonance: {mesh} mesh"),
            self.in_main_range == 0,
            crate::detail!("{}: {}{more}", self.case, self.resonance.detail()),
        )
    }

    /// Follows the load points of a mesh: the first in the main range with the highest N wins,
    /// else the highest N.
    fn update(slot: &mut Option<MeshResonance>, mesh: MeshId, case: &str, side: Option<Side>, r: Resonance) {
        let main = r.in_main_range();
        let take = match slot {
            None => true,
            Some(s) => {
                let was = s.resonance.in_main_range();
                (main && !was) || (main == was && r.ratio_n > s.ratio_n)
            }
        };
        let count = slot.as_ref().map_or(0, |s| s.in_main_range) + usize::from(main);
        if take {
            *slot = Some(MeshResonance {
                mesh,
                case: crate::detail!("{case} ({})", crate::ids::side_text(side)),
                ratio_n: r.ratio_n,
                lower_limit_n_s: r.lower_limit_n_s,
                in_main_range: count,
                resonance: r,
            });
        } else if let Some(s) = slot {
            s.in_main_range = count;
        }
    }
}

/// K_γ of the design against the usual value of its planet count
/// (`usual_k_gamma` of [`crate::standards::load_sharing`]).
#[derive(Debug, Clone, Serialize)]
pub struct KGammaNote {
    /// The design's K_γ.
    pub k_gamma: f64,
    /// The usual value.
    pub usual: f64,
    /// Planets.
    pub planets: u32,
}

impl KGammaNote {
    /// The note when `k_gamma` differs from the usual value for `planets`.
    pub fn of(k_gamma: f64, planets: u32) -> Option<KGammaNote> {
        let usual = crate::standards::load_sharing::usual_k_gamma(planets);
        ((k_gamma - usual).abs() > 1e-9).then_some(KGammaNote { k_gamma, usual, planets })
    }

    /// Whether it is a warning: a K_γ below the usual value takes the planets' load sharing as
    /// better than usual, which the design must justify (a floating member, measurements).
    pub(crate) fn is_warning(&self) -> bool {
        self.k_gamma < self.usual
    }

    /// The clause behind it.
    pub const CLAUSE: &'static str = "ISO 6336-1:2006 (K_γ in ISO 6336-2:2006 Eq. (4), ISO 6336-3:2006 Eq. (1)); usual values: AGMA 6123-B06 Table 5, application level 1";

    /// The note: a warning when K_γ is below the usual value, information when above, with
    /// its clause.
    pub fn note(&self) -> Note {
        let n = if self.is_warning() { Note::warning(self.text()) } else { Note::info(self.text()) };
        n.citing(Self::CLAUSE)
    }

    /// The text.
    pub fn text(&self) -> String {
        let (k, u, n) = (self.k_gamma, self.usual, self.planets);
        if self.is_warning() {
            format!(
                "rating.load_sharing_factor K_γ = {k} is below the usual {u:.2} for {n} planets ({}): the heaviest loaded planet is taken to carry less than usual, which needs a floating member or load-sharing measurements to justify; otherwise raise K_γ",
                crate::standards::load_sharing::USUAL_K_GAMMA_SOURCE
            )
        } else {
            format!(
                "rating.load_sharing_factor K_γ = {k} is above the usual {u:.2} for {n} planets ({}): conservative",
                crate::standards::load_sharing::USUAL_K_GAMMA_SOURCE
            )
        }
    }
}

/// Rates the stage over the load cases.
pub fn rate(d: &Design, g: &GearSet, couplings: &[CaseCoupling]) -> StageRating {
    rate_with(d, g, couplings, None, None)
}

/// What a stage's rating keeps so that it can be rated again at other life hours
/// ([`rate_at_life`]): its two prepared meshes and each rated load point's pair ratings with
/// their loads, in the order rated, with what the meshes were prepared from (their inputs less
/// the load, as the sweep's reuse keys a prepared mesh) and the K_v rule the ratings took.
/// It holds its meshes by `Rc`, shared with the sweep's prepared-mesh store, so it is neither
/// `Send` nor `Sync` (review-20a F11): a memo stays on the thread that made it.
#[derive(Debug, Clone, Default)]
pub struct StageMemo {
    meshes: Option<std::rc::Rc<[PreparedMesh; 2]>>,
    keys: Option<[crate::rating::reuse::PairKey; 2]>,
    k_v: PlanetaryKv,
    points: Vec<([PairLoad; 2], [PairRating; 2])>,
}

impl StageMemo {
    /// Whether the memo's meshes are those `inputs` prepare and its ratings took `k_v`.
    fn fits(&self, inputs: &[PairInput; 2], k_v: PlanetaryKv) -> bool {
        self.k_v == k_v
            && self.meshes.is_some()
            && self.keys.as_ref().is_some_and(|k| k.iter().zip(inputs).all(|(k, p)| k.matches(Method::default(), p)))
    }
}

/// [`rate`], keeping what [`rate_at_life`] takes to rate the stage again at other hours.
pub fn rate_kept(d: &Design, g: &GearSet, couplings: &[CaseCoupling]) -> (StageRating, StageMemo) {
    let mut memo = StageMemo::default();
    let r = rate_with(d, g, couplings, None, Some(&mut memo));
    (r, memo)
}

/// What [`rate`] returns for `d`, bit for bit, from `memo`, kept by [`rate_kept`]: fastest when
/// the memo's design differs from `d` at most in the hours of its load cases (`rating.life_h`,
/// the load cases' `life_share_pct`), with the same gear set and couplings: the hours change only the
/// load cycles, so each load point is rated again at its new cycles
/// ([`PreparedMesh::rate_at_cycles`]: the life factors, permissible stresses and safeties)
/// rather than from its loads. A load point whose force, speed or K_A is not the memo's is
/// rated afresh, and a memo whose meshes are not those of `d` and `g` (another gear set,
/// material, lubricant, setting or override: their inputs less the load are compared whole, as
/// the sweep's reuse compares a prepared mesh's) or whose ratings took another
/// `rating.planetary_k_v` is not taken at all: a memo of another design is still answered
/// right, only slower.
pub fn rate_at_life(d: &Design, g: &GearSet, couplings: &[CaseCoupling], memo: &StageMemo) -> StageRating {
    rate_with(d, g, couplings, Some(memo), None)
}

/// [`rate`], from a memo's prior ratings where given, keeping its own where asked.
fn rate_with(
    d: &Design,
    g: &GearSet,
    couplings: &[CaseCoupling],
    from: Option<&StageMemo>,
    mut keep: Option<&mut StageMemo>,
) -> StageRating {
    let r = &d.rating;
    let n_p = f64::from(g.planets);
    let none = crate::rating::Overrides::new();
    // The memo, once its meshes are known to be this design's (at the first load point).
    let mut from = from;
    let mut checked = false;
    let mut prepared: Option<std::rc::Rc<[PreparedMesh; 2]>> = None;
    let mut prepared_keys: Option<[crate::rating::reuse::PairKey; 2]> = None;
    // In a sweep, the number the meshes' load points are kept under (rating::reuse).
    let mut stage_id: Option<u64> = None;
    // A quiet run reads the stage's numbers only: its notes are not collected.
    let quiet = crate::quiet();
    let mut point = 0usize;
    let mut resonance: [Option<MeshResonance>; 2] = [None, None];
    let mut rows: Vec<RatingRow> = Vec::with_capacity(8 * couplings.len());
    let mut notes: Vec<(MeshId, Note)> = Vec::new();
    // Each load point rated into this buffer (its notes' storage kept from point to point).
    let mut scratch: [PairRating; 2] = Default::default();
    for (case, spec) in couplings.iter().zip(&d.load_cases) {
        let hours = r.life_h * spec.life_share_pct / 100.0 / 2.0;
        for (side, s) in [(Side::Outer, &case.outer), (Side::Inner, &case.inner)] {
            let t_sun = s.sun_torque_nm.abs();
            if t_sun <= 0.0 {
                continue;
            }
            let n_sun = s.propulsion.speed_rpm;
            let n_ring = s.ring_speed_rpm;
            let sp = kinematics::speeds(g.teeth, n_sun, n_ring);
            let cyc_sun = load_cycles(sp.sun_relative_rpm.abs(), hours) * n_p;
            let cyc_planet = load_cycles(sp.planet_relative_rpm.abs(), hours);
            let cyc_ring = load_cycles(sp.ring_relative_rpm.abs(), hours) * n_p;
            let f_t = crate::units::N_PER_NM_PER_MM_DIAMETER * t_sun / (g.sun.reference_diameter_mm * n_p);
            // Both sides of a symmetric case (a pivot turn) carry the same load: rate once.
            if side == Side::Inner
                && (s.sun_torque_nm.abs() - case.outer.sun_torque_nm.abs()).abs() < 1e-12
                && s.propulsion.speed_rpm == case.outer.propulsion.speed_rpm
                && s.ring_speed_rpm == case.outer.ring_speed_rpm
            {
                let n = rows.len();
                let outer: Vec<RatingRow> = rows[n.saturating_sub(4)..]
                    .iter()
                    .filter(|r| r.load_case == case.name && r.side == Some(Side::Outer))
                    .cloned()
                    .collect();
                if outer.len() == 4 {
                    rows.extend(outer.into_iter().map(|r| RatingRow { side: Some(Side::Inner), ..r }));
                    continue;
                }
            }
            let loads = stage_loads(r.application_factor, f_t, &sp, [cyc_sun, cyc_planet, cyc_ring]);
            // The meshes are prepared once, at the first load case: nothing of them but the
            // loads changes from one case to the next. A memo's are taken only when they are
            // what this design's inputs prepare.
            let inputs = || pair_inputs(d, g, [cyc_sun, cyc_planet, cyc_ring], f_t, &sp, &none);
            if !checked {
                checked = true;
                from = from.filter(|m| m.fits(&inputs(), r.planetary_k_v));
            }
            let meshes: &[PreparedMesh; 2] = match from.and_then(|m| m.meshes.as_ref()) {
                // Read where they are (a prepared mesh is a few kB).
                Some(m) => m,
                None => prepared.get_or_insert_with(|| {
                    let ins = inputs();
                    if keep.is_some() {
                        prepared_keys =
                            Some(ins.each_ref().map(|p| crate::rating::reuse::PairKey::of(Method::default(), p)));
                    }
                    // In a sweep, the meshes of an earlier stage rating of these inputs, shared.
                    let (id, meshes) = crate::rating::reuse::stage_meshes(&ins, r.planetary_k_v, || {
                        [Method::default().prepare(&ins[0]), Method::default().prepare(&ins[1])]
                    });
                    stage_id = id;
                    meshes
                }),
            };
            // The memo's rating of this point at the new cycles, when its loads are these.
            let prior = from.and_then(|m| m.points.get(point)).filter(|(l, _)| same_but_cycles(l, &loads));
            point += 1;
            // Read in place: a pair rating is large, and each move of it is a copy.
            let again = prior.and_then(|(_, pr)| {
                let sun_planet = meshes[0].rate_at_cycles(&pr[0], loads[0].load_cycles)?;
                Some([sun_planet, meshes[1].rate_at_cycles(&pr[1], loads[1].load_cycles)?])
            });
            // Each rated point read where it is (in a sweep, perhaps in the point store).
            let mut read = |rated: &[PairRating; 2]| {
                for (k, (mesh, pr)) in MeshId::BOTH.into_iter().zip(rated).enumerate() {
                    MeshResonance::update(&mut resonance[k], mesh, &case.name, Some(side), pr.resonance);
                    push_rows(&mut rows, (!quiet).then_some(&mut notes), mesh, &case.name, Some(side), pr);
                }
                if let Some(m) = keep.as_deref_mut() {
                    m.points.push((loads, rated.clone()));
                }
            };
            match again {
                Some(rated) => {
                    #[cfg(test)]
                    AGAIN.with(|n| n.set(n.get() + 1));
                    read(&rated)
                }
                None => crate::rating::reuse::stage_point(
                    stage_id,
                    &loads,
                    &mut scratch,
                    |out| rate_prepared_into(meshes, &loads, r.planetary_k_v, out),
                    read,
                ),
            }
        }
    }
    if let Some(m) = keep {
        // Kept from a fresh rating only (rate_kept): a rating from a memo keeps nothing.
        (m.meshes, m.keys, m.k_v) = (prepared, prepared_keys, r.planetary_k_v);
    }
    let governing = governing(&rows);
    let mut notes = within_mesh(notes);
    if !quiet {
        notes.push(k_v_note(r.planetary_k_v).into());
    }
    StageRating {
        rows,
        governing,
        min_safety: (r.min_safety_contact, r.min_safety_bending),
        notes,
        resonance: resonance.into_iter().flatten().collect(),
        k_gamma_note: KGammaNote::of(r.load_sharing_factor, g.planets),
    }
}

/// What rating a stage needs from its design: the drivetrain's [`Design`] and a
/// planetary-stage design both give it, so both rate by the same code.
#[derive(Debug, Clone, Copy)]
pub struct StageContext<'a> {
    /// Rating settings.
    pub rating: &'a RatingSettings,
    /// Materials of sun, planet and ring.
    pub materials: &'a MaterialChoice,
    /// The tool.
    pub basic_rack: &'a BasicRack,
    /// The stage's specification (the ring's cutter).
    pub planetary: &'a PlanetarySpec,
    /// Sun, planet and ring blanks and tolerances.
    pub gears: [StageGear; 3],
}

impl<'a> StageContext<'a> {
    /// The context of a drivetrain design (solid blanks, ISO 1328 tolerances).
    pub fn of(d: &'a Design) -> Self {
        StageContext {
            rating: &d.rating,
            materials: &d.materials,
            basic_rack: &d.basic_rack,
            planetary: &d.planetary,
            gears: [StageGear::default(); 3],
        }
    }
}

/// The two pair inputs of one load point: the sun–planet and planet–ring meshes with their
/// cycles `[sun, planet, ring]`, tangential force and member speeds.
pub fn pair_inputs<'a>(
    d: &'a Design,
    g: &GearSet,
    cycles: [f64; 3],
    f_t: f64,
    sp: &kinematics::Speeds,
    none: &'a crate::rating::Overrides,
) -> [PairInput<'a>; 2] {
    stage_pair_inputs(StageContext::of(d), g, cycles, f_t, sp, none)
}

/// [`pair_inputs`] for any [`StageContext`]. K_v of each mesh by method B with the reduced mass
/// of ISO 6336-1:2006 6.5.9 for planetary gears: sun–planet with the sun's mass shared by the
/// planets, m_red = m_s m_p / (m_s + n_p m_p); planet–ring with the ring taken as infinitely
/// heavy, m_red = m_p. Each mesh keeps its own K_v, as the standard rates each mesh.
pub(crate) fn stage_pair_inputs<'a>(
    c: StageContext<'a>,
    g: &GearSet,
    cycles: [f64; 3],
    f_t: f64,
    sp: &kinematics::Speeds,
    none: &'a crate::rating::Overrides,
) -> [PairInput<'a>; 2] {
    let r = c.rating;
    let mats = c.materials;
    let over = |scope: StageScope| r.overrides.get(&scope).unwrap_or(none);
    let gi = |cut, m, idx: usize, cycles, alt, gear: GearId| gear_input(c, cut, m, idx, cycles, alt, over(gear.into()));
    let mut sp_in = pair_input(
        c,
        gi(g.sun.cut, &mats.sun, 0, cycles[0], false, GearId::Sun),
        gi(g.planet.cut, &mats.planet, 1, cycles[1], true, GearId::Planet),
        g.sun_planet.clone(),
        over(MeshId::SunPlanet.into()),
    );
    sp_in.f_t_n = f_t;
    sp_in.n1_rpm = sp.sun_relative_rpm;
    sp_in.dynamics = Dynamics::SunPlanet { planets: g.planets };
    let mut pr_in = pair_input(
        c,
        gi(g.planet.cut, &mats.planet, 1, cycles[1], true, GearId::Planet),
        gi(g.ring.cut, &mats.ring, 2, cycles[2], false, GearId::Ring),
        g.planet_ring.clone(),
        over(MeshId::PlanetRing.into()),
    );
    pr_in.f_t_n = f_t;
    pr_in.n1_rpm = sp.planet_relative_rpm;
    pr_in.dynamics = Dynamics::PlanetRing;
    pr_in.internal_form = ring_form(c.planetary, c.basic_rack, g);
    [sp_in, pr_in]
}

fn gear_input<'a>(
    c: StageContext<'a>,
    gear: crate::gears::mesh::CutGear,
    m: &'a crate::rating::materials::Material,
    idx: usize,
    cycles: f64,
    alternating: bool,
    overrides: &'a crate::rating::Overrides,
) -> GearInput<'a> {
    let q = c.materials.quality.index();
    GearInput {
        gear,
        material: m,
        sigma_hlim_mpa: m.sigma_hlim_mpa[q],
        sigma_flim_mpa: m.sigma_flim_mpa[q],
        accuracy_grade: c.rating.accuracy_grades[idx],
        flank_rz_um: c.rating.flank_roughness_rz_um,
        root_rz_um: c.rating.root_roughness_rz_um,
        load_cycles: cycles,
        alternating_bending: alternating,
        overrides,
        blank: c.gears[idx].blank,
        tolerances: c.gears[idx].tolerances,
    }
}

fn pair_input<'a>(
    c: StageContext<'a>,
    g1: GearInput<'a>,
    g2: GearInput<'a>,
    mesh: crate::gears::mesh::Mesh,
    overrides: &'a crate::rating::Overrides,
) -> PairInput<'a> {
    let r = c.rating;
    PairInput {
        g1,
        g2,
        mesh,
        f_t_n: 0.0,
        n1_rpm: 0.0,
        k_a: r.application_factor,
        k_gamma: r.load_sharing_factor,
        dynamics: Dynamics::Parallel,
        nu40_mm2_s: r.lubricant_viscosity_40c_mm2_s,
        tip_relief_um: r.tip_relief_um,
        misalignment_um: r.misalignment_um,
        rack: (c.basic_rack.dedendum_coefficient, c.basic_rack.root_radius_coefficient),
        internal_form: InternalToothForm::Rack, // set by `stage_pair_inputs` for the ring
        s_min: (r.min_safety_contact, r.min_safety_bending),
        beyond: r.beyond_endurance,
        alternating_factor: r.idler_bending_factor,
        overrides,
        root_forms: None,
    }
}

/// How the ring's tooth form is found: its pinion-type cutter (`planetary.ring_cutter_*`, or
/// the documented default cutter of [`ShaperCutter::default_for`]), or the rack substitute
/// when `planetary.ring_tooth_form = "rack"`.
pub(crate) fn ring_form(p: &PlanetarySpec, rack: &BasicRack, g: &GearSet) -> InternalToothForm {
    if p.ring_tooth_form_rack {
        return InternalToothForm::Rack;
    }
    let ring = g.ring.cut.involute.spec;
    let rho = p.ring_cutter_tip_radius_coefficient.unwrap_or(rack.root_radius_coefficient);
    InternalToothForm::Cutter(match p.ring_cutter_teeth {
        Some(z0) => ShaperCutter { teeth: z0, profile_shift: p.ring_cutter_shift, tip_radius_coefficient: rho },
        None => ShaperCutter::default_for(ring.normal_module_mm, ring.teeth.unsigned_abs(), rho),
    })
}

/// One load point of a stage rated: both meshes, each gear's contact and bending, with the
/// sun torque `t_sun_nm`, the members' speeds and `hours` at this point; load cycles
/// N = 60 n_rel t, times n_p for the sun and the ring (each meets every planet once per
/// revolution relative to the carrier). Rows are named by `case` and `side`; with them the
/// notes and each mesh's resonance.
pub(crate) fn rate_point(
    c: StageContext,
    g: &GearSet,
    t_sun_nm: f64,
    sp: &kinematics::Speeds,
    hours: f64,
    case: &str,
    side: Option<Side>,
) -> (Vec<RatingRow>, Vec<Note>, Vec<MeshResonance>) {
    let n_p = f64::from(g.planets);
    let cycles = [
        load_cycles(sp.sun_relative_rpm.abs(), hours) * n_p,
        load_cycles(sp.planet_relative_rpm.abs(), hours),
        load_cycles(sp.ring_relative_rpm.abs(), hours) * n_p,
    ];
    let f_t = crate::units::N_PER_NM_PER_MM_DIAMETER * t_sun_nm.abs() / (g.sun.reference_diameter_mm * n_p);
    let none = crate::rating::Overrides::new();
    let [sp_in, pr_in] = stage_pair_inputs(c, g, cycles, f_t, sp, &none);
    let mut rows = Vec::with_capacity(4);
    let mut notes = Vec::new();
    let rated = rate_meshes(&sp_in, &pr_in, c.rating.planetary_k_v);
    let mut resonance = [None, None];
    for (k, (mesh, pr)) in MeshId::BOTH.into_iter().zip(&rated).enumerate() {
        MeshResonance::update(&mut resonance[k], mesh, case, side, pr.resonance);
        push_rows(&mut rows, Some(&mut notes), mesh, case, side, pr);
    }
    let mut notes = within_mesh(notes);
    notes.push(k_v_note(c.rating.planetary_k_v).into());
    (rows, notes, resonance.into_iter().flatten().collect())
}

/// The note naming how the stage's meshes took K_v.
fn k_v_note(variant: PlanetaryKv) -> &'static str {
    match variant {
        PlanetaryKv::PerMesh => {
            "K_v: each mesh rated with its own (rating.planetary_k_v = \"per_mesh\"; ISO 6336-1:2006 rates each mesh with the reduced mass of 6.5.9)"
        }
        PlanetaryKv::LargerOfMeshes => {
            "K_v: both meshes rated with the larger of the two meshes' K_v (rating.planetary_k_v = \"larger_of_meshes\"); a lifted mesh keeps its own as k_v_own"
        }
    }
}

/// The loads of the sun–planet and planet–ring meshes at one load point: the tangential force
/// `f_t` per planet mesh, each pinion's speed relative to the carrier (sun, planet), and the
/// cycles `[sun, planet, ring]`.
pub(crate) fn stage_loads(k_a: f64, f_t: f64, sp: &kinematics::Speeds, cycles: [f64; 3]) -> [PairLoad; 2] {
    [
        PairLoad { f_t_n: f_t, n1_rpm: sp.sun_relative_rpm, k_a, load_cycles: [cycles[0], cycles[1]] },
        PairLoad { f_t_n: f_t, n1_rpm: sp.planet_relative_rpm, k_a, load_cycles: [cycles[1], cycles[2]] },
    ]
}

/// Rates the sun–planet and planet–ring meshes of one load point. With
/// [`PlanetaryKv::LargerOfMeshes`] the mesh with the smaller K_v is rated again with the other
/// mesh's K_v (its own kept as `k_v_own`); a mesh whose K_v the design overrides keeps it.
pub(crate) fn rate_meshes(sp_in: &PairInput, pr_in: &PairInput, variant: PlanetaryKv) -> [PairRating; 2] {
    let meshes = [Method::default().prepare(sp_in), Method::default().prepare(pr_in)];
    rate_prepared(&meshes, &[sp_in.load(), pr_in.load()], variant)
}

/// [`rate_meshes`] on meshes already prepared, at their loads.
pub(crate) fn rate_prepared(
    meshes: &[PreparedMesh; 2],
    loads: &[PairLoad; 2],
    variant: PlanetaryKv,
) -> [PairRating; 2] {
    let mut out: [PairRating; 2] = Default::default();
    rate_prepared_into(meshes, loads, variant, &mut out);
    out
}

/// [`rate_prepared`] into `out`, a caller's buffer holding any earlier ratings (each mesh
/// rated by [`PreparedMesh::rate_into`]: `out` becomes what [`rate_prepared`] returns, and the
/// storage of its notes is kept, except for a mesh lifted to the larger K_v, whose rating is
/// made anew: review-20a F5).
pub(crate) fn rate_prepared_into(
    meshes: &[PreparedMesh; 2],
    loads: &[PairLoad; 2],
    variant: PlanetaryKv,
    out: &mut [PairRating; 2],
) {
    meshes[0].rate_into(&loads[0], &mut out[0]);
    meshes[1].rate_into(&loads[1], &mut out[1]);
    if variant == PlanetaryKv::PerMesh {
        return;
    }
    let kv = [out[0].mesh_factors[Symbol::KV], out[1].mesh_factors[Symbol::KV]];
    let larger = kv[0].max(kv[1]);
    for (i, mesh) in meshes.iter().enumerate() {
        if kv[i] >= larger || mesh.k_v_given() {
            continue;
        }
        let mut r = mesh.rate_with_k_v(&loads[i], larger);
        r.notes.push("K_v of the other mesh, the larger (rating.planetary_k_v = \"larger_of_meshes\")".into());
        r.mesh_factors.insert(Symbol::KVOwn, kv[i]);
        for g in &mut r.gears {
            g.factors.insert(Symbol::KVOwn, kv[i]);
        }
        out[i] = r;
    }
}

#[cfg(test)]
thread_local! {
    /// How many load points were rated again from a memo (for the tests).
    static AGAIN: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Whether two load points' loads differ at most in their load cycles.
fn same_but_cycles(a: &[PairLoad; 2], b: &[PairLoad; 2]) -> bool {
    a.iter().zip(b).all(|(a, b)| PairLoad { load_cycles: b.load_cycles, ..*a } == *b)
}

/// The governing rows of a set of rating rows (lowest S_H and S_F per mesh and gear).
pub(crate) fn governing_rows(rows: &[RatingRow]) -> Vec<Governing> {
    governing(rows)
}

/// Each mesh's notes as `mesh: text`, each keeping its severity.
fn within_mesh(notes: Vec<(MeshId, Note)>) -> Vec<Note> {
    notes.into_iter().map(|(mesh, n)| Note { text: format!("{mesh}: {}", n.text).into(), ..n }).collect()
}

/// Each gear's row of a pair rating, and its notes that are not yet in `notes` (None: not
/// collected, in a quiet run).
fn push_rows(
    rows: &mut Vec<RatingRow>,
    notes: Option<&mut Vec<(MeshId, Note)>>,
    mesh: MeshId,
    case: &str,
    side: Option<Side>,
    pr: &PairRating,
) {
    if let Some(notes) = notes {
        for n in &pr.notes {
            if !notes.iter().any(|(m, x)| *m == mesh && x == n) {
                notes.push((mesh, n.clone()));
            }
        }
    }
    for (gear, gr) in mesh.gears().into_iter().zip(&pr.gears) {
        rows.push(RatingRow {
            mesh,
            load_case: case.to_string(),
            side,
            gear,
            sigma_h_mpa: gr.sigma_h_mpa,
            sigma_hp_mpa: gr.sigma_hp_mpa,
            s_h: gr.s_h,
            sigma_f_mpa: gr.sigma_f_mpa,
            sigma_fp_mpa: gr.sigma_fp_mpa,
            s_f: gr.s_f,
            factors: gr.factors.clone(),
        });
    }
}

/// The governing rows; in a quiet run without the texts of their cases (only the numbers are
/// read).
fn governing(rows: &[RatingRow]) -> Vec<Governing> {
    let quiet = crate::quiet();
    let mut out: Vec<Governing> = Vec::with_capacity(4);
    for (mesh, gear) in MeshId::BOTH.into_iter().flat_map(|m| m.gears().map(|g| (m, g))) {
        let mine = || rows.iter().filter(|r| r.mesh == mesh && r.gear == gear);
        let Some(h) = mine().min_by(|a, b| a.s_h.total_cmp(&b.s_h)) else { continue };
        let Some(f) = mine().min_by(|a, b| a.s_f.total_cmp(&b.s_f)) else { continue };
        out.push(Governing {
            mesh,
            gear,
            s_h: h.s_h,
            s_h_case: crate::detail!("{} ({})", h.load_case, crate::ids::side_text(h.side)),
            // Read by the reports only (never quiet).
            s_h_at: (if quiet { String::new() } else { h.load_case.clone() }, h.side),
            sigma_h_mpa: h.sigma_h_mpa,
            sigma_hp_mpa: h.sigma_hp_mpa,
            s_f: f.s_f,
            s_f_case: crate::detail!("{} ({})", f.load_case, crate::ids::side_text(f.side)),
            sigma_f_mpa: f.sigma_f_mpa,
            sigma_fp_mpa: f.sigma_fp_mpa,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rating::ResonanceRange;

    /// The K_v rule a design does not use.
    fn the_other_rule(rule: PlanetaryKv) -> PlanetaryKv {
        match rule {
            PlanetaryKv::PerMesh => PlanetaryKv::LargerOfMeshes,
            PlanetaryKv::LargerOfMeshes => PlanetaryKv::PerMesh,
        }
    }

    fn res(n: f64) -> Resonance {
        let range = if n <= 0.85 {
            ResonanceRange::Subcritical
        } else if n <= 1.15 {
            ResonanceRange::Main
        } else if n < 1.5 {
            ResonanceRange::Intermediate
        } else {
            ResonanceRange::Supercritical
        };
        Resonance { ratio_n: n, lower_limit_n_s: 0.85, range }
    }

    #[test]
    fn the_resonance_check_fails_on_any_load_point_in_the_main_range() {
        // Load points at N = 0.4, 0.95 (main range, ISO 6336-1:2006 6.5: N_S = 0.85 < N <= 1.15),
        // 1.3 (intermediate) and 1.05 (main): the check fails and shows the main-range point of
        // the highest N, 1.05, and one more.
        let mut slot = None;
        for (case, n) in [("a", 0.4), ("b", 0.95), ("c", 1.3), ("d", 1.05)] {
            MeshResonance::update(&mut slot, MeshId::SunPlanet, case, Some(Side::Outer), res(n));
        }
        let m = slot.unwrap();
        assert_eq!((m.case.as_str(), m.ratio_n, m.in_main_range), ("d (outer)", 1.05, 2));
        let c = m.check();
        let (name, pass, detail) = (c.name, c.pass, c.detail);
        assert_eq!(name, "resonance: sun–planet mesh");
        assert!(!pass);
        assert!(detail.starts_with("d (outer): N = n_1/n_E1 = 1.050 lies in the main resonance range"), "{detail}");
        assert!(detail.ends_with("(and 1 more load points)"), "{detail}");
        // Outside the main range everywhere: it passes and shows the highest N.
        let mut slot = None;
        for (case, n) in [("a", 0.4), ("c", 1.3), ("e", 0.6)] {
            MeshResonance::update(&mut slot, MeshId::PlanetRing, case, Some(Side::Inner), res(n));
        }
        let m = slot.unwrap();
        assert!(m.check().pass);
        assert_eq!(m.case, "c (inner)");
    }

    #[test]
    fn a_stage_rated_again_at_other_hours_is_the_stage_rated_afresh() {
        // The bundled designs/ngw.toml stage (its chosen gear set and couplings), kept at its
        // 3000 h and rated again at other life hours and load-case shares: bit for bit what
        // rating it afresh at those hours gives (every row's factors, the governing cases, the
        // notes in order, the resonance), with each mesh's own K_v and with the larger of the
        // two (a lifted mesh's K_v,own and note), on either rule beyond the knee. The hours run
        // from a few seconds (every gear on or near its static limb) through the knees to 10^7 h
        // (past 10^10 cycles, where the factors are held at 0.85 with a note).
        use crate::design::BeyondEndurance;
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        let a =
            crate::analyse(crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap());
        let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.as_ref().unwrap();
        let c = &a.couplings;
        let mut compared = 0;
        for variant in [PlanetaryKv::PerMesh, PlanetaryKv::LargerOfMeshes] {
            for beyond in [BeyondEndurance::Descending, BeyondEndurance::Flat] {
                let mut d = a.design.clone();
                (d.rating.planetary_k_v, d.rating.beyond_endurance) = (variant, beyond);
                let (kept, memo) = rate_kept(&d, g, c);
                assert!(format!("{kept:?}") == format!("{:?}", rate(&d, g, c)));
                for life_h in [1e-3, 0.5, 20.0, 3000.0, 4.5e4, 1e7] {
                    let mut e = d.clone();
                    e.rating.life_h = life_h;
                    let want = format!("{:?}", rate(&e, g, c));
                    let before = AGAIN.with(|n| n.get());
                    assert!(format!("{:?}", rate_at_life(&e, g, c, &memo)) == want, "{variant:?} {beyond:?} {life_h}");
                    // Every rated load point was taken from the memo, none rated afresh.
                    assert_eq!(AGAIN.with(|n| n.get()) - before, memo.points.len());
                    assert!(memo.points.len() >= 18, "{}", memo.points.len());
                    if life_h != d.rating.life_h {
                        assert!(want != format!("{kept:?}"), "the hours change the rating ({life_h} h)");
                    }
                    // Another share of the hours for the first load case that has one.
                    let k = e.load_cases.iter().position(|l| l.life_share_pct > 0.0).unwrap();
                    e.load_cases[k].life_share_pct *= 3.0;
                    let want = format!("{:?}", rate(&e, g, c));
                    assert!(format!("{:?}", rate_at_life(&e, g, c, &memo)) == want, "{variant:?} {life_h} share");
                    compared += 2;
                }
                if variant == PlanetaryKv::LargerOfMeshes {
                    let lifted = kept.rows.iter().any(|r| r.factors.value(Symbol::KVOwn).is_some());
                    assert!(lifted, "a mesh takes the other's K_v somewhere");
                }
            }
        }
        assert_eq!(compared, 2 * 2 * 6 * 2);
        // A memo of other loads is not taken for them: a design with twice the life and another
        // application factor rated from the 3000 h memo is still rated right.
        let (_, memo) = rate_kept(&a.design, g, c);
        let mut e = a.design.clone();
        (e.rating.life_h, e.rating.application_factor) = (6000.0, 1.4);
        let before = AGAIN.with(|n| n.get());
        assert!(format!("{:?}", rate_at_life(&e, g, c, &memo)) == format!("{:?}", rate(&e, g, c)));
        assert_eq!(AGAIN.with(|n| n.get()), before, "no load point of other loads is taken from the memo");
        // Nor a memo of other meshes or another K_v rule (review-11 R1: the memo's prepared
        // meshes were taken whatever the design): another ring material, another lubricant
        // viscosity, another accuracy grade, the other K_v rule, each at other hours, are rated
        // as rated afresh, with no point from the memo.
        let mut others = Vec::new();
        let mut e = a.design.clone();
        e.materials.ring.sigma_flim_mpa[1] *= 0.9;
        others.push(("ring material", e));
        let mut e = a.design.clone();
        e.rating.lubricant_viscosity_40c_mm2_s *= 1.5;
        others.push(("viscosity", e));
        let mut e = a.design.clone();
        e.rating.accuracy_grades[1] += 1;
        others.push(("accuracy grade", e));
        let mut e = a.design.clone();
        e.rating.planetary_k_v = the_other_rule(e.rating.planetary_k_v);
        others.push(("K_v rule", e));
        for (what, mut e) in others {
            e.rating.life_h = 4500.0;
            let want = format!("{:?}", rate(&e, g, c));
            let before = AGAIN.with(|n| n.get());
            assert!(format!("{:?}", rate_at_life(&e, g, c, &memo)) == want, "{what}");
            assert_eq!(AGAIN.with(|n| n.get()), before, "{what}: no point taken from a memo of other meshes");
            let mut same = a.design.clone();
            same.rating.life_h = 4500.0;
            assert!(want != format!("{:?}", rate(&same, g, c)), "{what} changes the rating");
        }
    }

    #[test]
    fn a_sweep_takes_a_load_point_rated_before_only_for_the_same_meshes_rule_and_loads() {
        // The bundled designs/ngw.toml stage. In a sweep a stage rated a second time keeps its
        // load points' pair ratings and the third takes every one of them; a design that moves
        // the cycles (the life), the loads (K_A, one load case's torque), a mesh (a material,
        // an accuracy grade, the lubricant) or the K_v rule is rated, bit for bit, as afresh
        // (every row's factors, the governing cases, the notes, the resonance), and differs
        // from the first: a key that missed any of them would give the first design's rating.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        let a =
            crate::analyse(crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap());
        let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.as_ref().unwrap();
        let base = (a.design.clone(), a.couplings.clone());
        // Each with whether some of its points are those of the first.
        type Variant = (Design, Vec<CaseCoupling>);
        let mut others: Vec<(&str, Variant, bool)> = Vec::new();
        let mut x = base.clone();
        x.0.rating.life_h *= 1.5;
        others.push(("the life", x, false));
        let mut x = base.clone();
        x.0.rating.application_factor += 0.1;
        others.push(("K_A", x, false));
        let mut x = base.clone();
        x.0.materials.ring.sigma_flim_mpa[1] *= 0.9;
        others.push(("the ring's σ_Flim", x, false));
        let mut x = base.clone();
        x.0.rating.accuracy_grades[0] += 1;
        others.push(("the sun's accuracy grade", x, false));
        let mut x = base.clone();
        x.0.rating.lubricant_viscosity_40c_mm2_s *= 1.5;
        others.push(("ν40", x, false));
        let mut x = base.clone();
        x.0.rating.planetary_k_v = the_other_rule(x.0.rating.planetary_k_v);
        others.push(("the K_v rule", x, false));
        // One load case's outer sun torque: that point only is rated again.
        let mut x = base.clone();
        let k = x.1.iter().position(|c| c.outer.sun_torque_nm.abs() > 0.0).unwrap();
        x.1[k].outer.sun_torque_nm *= 1.1;
        others.push(("one load case's sun torque", x, true));
        let rate_of = |(d, c): &Variant| format!("{:?}", rate(d, g, c));
        let fresh_base = rate_of(&base);
        let fresh: Vec<String> = others.iter().map(|(_, x, _)| rate_of(x)).collect();
        let hits = || crate::rating::reuse::POINT_HITS.with(|n| n.get());
        crate::rating::reuse::within(|| {
            crate::rating::reuse::clear();
            assert!(rate_of(&base) == fresh_base);
            assert!(rate_of(&base) == fresh_base);
            let h0 = hits();
            assert!(rate_of(&base) == fresh_base, "taken");
            // Every rated load point taken (as many as a memo keeps).
            let points = hits() - h0;
            assert_eq!(points, rate_kept(&base.0, g, &base.1).1.points.len());
            assert!(points >= 12, "{points} load points taken");
            for ((what, x, some), want) in others.iter().zip(&fresh) {
                assert!(*want != fresh_base, "{what} changes the rating");
                let h = hits();
                // The life's points are rated afresh on the first design's meshes (the same
                // inputs less the load: shared, not prepared again); another K_A, torque, mesh
                // or K_v rule is another key, and its points are taken only from a point of its
                // own rating with the same loads (two cases of one torque and speed).
                assert!(rate_of(x) == *want, "{what}");
                // Not every point is taken (the life leaves the peaks' zero cycles alone, so
                // those points are; a load case's torque moves its own point only).
                let (taken, rated) = (hits() - h, rate_kept(&x.0, g, &x.1).1.points.len());
                assert!(taken < rated && (!*some || taken > 0), "{what}: {taken} of {rated} points taken");
                assert!(rate_of(&base) == fresh_base, "{what}: the first again");
            }
            crate::rating::reuse::clear();
        });
        // The other K_v rule: a life variant's points rated into the stage's buffer on the
        // meshes shared from a rating made under it (a lifted mesh's K_v,own and its "larger of
        // the meshes" note; within one rating, review-20a F6) are still the fresh rating's, bit for bit
        // (review-18a F5: only the memo's test covered this rule).
        let mut other_rule = base.clone();
        other_rule.0.rating.planetary_k_v = the_other_rule(base.0.rating.planetary_k_v);
        let mut longer = other_rule.clone();
        longer.0.rating.life_h *= 1.5;
        let (fresh_rule, fresh_longer) = (rate_of(&other_rule), rate_of(&longer));
        assert!(fresh_rule != fresh_longer && fresh_rule != fresh_base);
        crate::rating::reuse::within(|| {
            crate::rating::reuse::clear();
            assert!(rate_of(&other_rule) == fresh_rule);
            assert!(rate_of(&other_rule) == fresh_rule);
            assert!(rate_of(&longer) == fresh_longer, "the other rule's life variant");
            assert!(rate_of(&other_rule) == fresh_rule, "the first again, from the store");
            crate::rating::reuse::clear();
        });
    }

    #[test]
    fn k_gamma_against_the_usual_value_of_the_planet_count() {
        // Usual K_γ (AGMA 6123-B06 Table 5, application level 1): 1.0 for 3 planets, 1.25 for 4.
        assert!(KGammaNote::of(1.0, 3).is_none());
        let low = KGammaNote::of(1.1, 4).unwrap();
        assert!(low.is_warning());
        assert_eq!(low.note().severity, crate::check::Severity::Warning);
        assert!(low.note().clause.unwrap().contains("AGMA 6123-B06"));
        assert!(low.text().starts_with("rating.load_sharing_factor K_γ = 1.1 is below the usual 1.25 for 4 planets"));
        let high = KGammaNote::of(1.1, 3).unwrap();
        assert!(!high.is_warning());
        assert!(high.text().ends_with("conservative"));
    }
}
