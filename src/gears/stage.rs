//! The NGW stage's geometry: three gears (ISO 21771:2007) and two meshes, with the conditions a
//! planetary stage must meet: ratio, concentricity (equal working centre distances within a
//! stated tolerance), assembly at the spacing the design accepts (`gears::phasing`), adjacency
//! of the planets at their smallest gap, undercut, tip thickness, contact ratio, clearances,
//! and the internal mesh's interference checks; and the planets' mesh phasing.

use std::fmt;

use serde::Serialize;

use crate::check::Check;

use crate::design::{BasicRack, PlanetarySpec, RingTip, Teeth};
use crate::finite::Finite;
use crate::format::Fixed;
use crate::gears::involute::{GearSpec, Involute};
use crate::gears::mesh::{
    CutGear, Mesh, rack_root_form_diameter_mm, shaper_root_form_diameter_mm, shift_sum_for_center_distance,
    working_pressure_angle,
};
use crate::gears::phasing::{self, Phasing, Positions};
use crate::ids::{GearId, GearKind, MeshId};
use crate::units::DEG_PER_RAD;

pub use crate::error::StageError;

/// The thinnest rim below an internal gear's root, in normal modules: ISO 6336-3:2006 has no
/// rim factor Y_B and assumes a rim that does not bend; 3.5 m_n is the ring rim this crate
/// assumes for a stage (its mass, `whatif`'s ring outer diameter d_f + 2 · 3.5 m_n) and
/// checks a given outer diameter against (assumed: ISO 6336-3:2019 takes Y_B = 1 from
/// s_R / h_t >= 1.2, about 2.7 m_n for h_t = 2.25 m_n; 3.5 m_n keeps a margin on it).
pub const MIN_RIM_MODULES: f64 = 3.5;

/// Which condition of the stage a [`Condition`] judges (or, [`ConditionKind::NotBuilt`], that
/// the tooth search could not build a candidate's stage at all). Displays, serialises and
/// orders as its name, the text the checks, the JSON `conditions` and the search's failure
/// counts print.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ConditionKind {
    /// The ratio against `planetary.target_ratio`: `ratio`.
    Ratio,
    /// Equal working centre distances of both meshes: `concentricity`.
    Concentricity,
    /// A gear's profile shift within `planetary.max_profile_shift`: `profile shift sun`.
    ProfileShift(GearId),
    /// The planets assemble at a spacing the design accepts: `assembly`.
    Assembly,
    /// Neighbouring planets' tips keep their gap: `adjacency`.
    Adjacency,
    /// An external gear's profile shift above its undercut limit: `undercut sun`.
    Undercut(GearId),
    /// `planetary.min_sun_teeth`: `sun teeth`.
    SunTeeth,
    /// `planetary.max_ring_reference_diameter_mm`: `ring diameter`.
    RingDiameter,
    /// A gear's normal tip thickness: `tip thickness ring`.
    TipThickness(GearId),
    /// The ring's tip circle outside its base circle: `ring tip outside its base circle`.
    RingTipOutsideBase,
    /// A mesh's contact ratio: `contact ratio sun–planet`.
    ContactRatio(MeshId),
    /// A mesh's tip clearances: `tip clearance planet–ring`.
    TipClearance(MeshId),
    /// A mesh's involute interference: `involute interference planet–ring`.
    InvoluteInterference(MeshId),
    /// Contact of a gear of a mesh on its involute, above (the ring: below) its root form
    /// circle: `contact on the involute: ring in planet–ring`.
    ContactOnInvolute(GearId, MeshId),
    /// The planet–ring tip overlap (G_s): `tip overlap interference planet–ring`.
    TipOverlapPlanetRing,
    /// Not a condition of a built set: the search's reason for a candidate whose stage could
    /// not be built: `stage not built`.
    NotBuilt,
}

impl ConditionKind {
    /// The name printed in checks and reports.
    pub fn name(self) -> &'static str {
        use ConditionKind as K;
        use GearId::{Planet, Ring, Sun};
        use MeshId::{PlanetRing, SunPlanet};
        match self {
            K::Ratio => "ratio",
            K::Concentricity => "concentricity",
            K::ProfileShift(Sun) => "profile shift sun",
            K::ProfileShift(Planet) => "profile shift planet",
            K::ProfileShift(Ring) => "profile shift ring",
            K::Assembly => "assembly",
            K::Adjacency => "adjacency",
            K::Undercut(Sun) => "undercut sun",
            K::Undercut(Planet) => "undercut planet",
            K::Undercut(Ring) => "undercut ring",
            K::SunTeeth => "sun teeth",
            K::RingDiameter => "ring diameter",
            K::TipThickness(Sun) => "tip thickness sun",
            K::TipThickness(Planet) => "tip thickness planet",
            K::TipThickness(Ring) => "tip thickness ring",
            K::RingTipOutsideBase => "ring tip outside its base circle",
            K::ContactRatio(SunPlanet) => "contact ratio sun–planet",
            K::ContactRatio(PlanetRing) => "contact ratio planet–ring",
            K::TipClearance(SunPlanet) => "tip clearance sun–planet",
            K::TipClearance(PlanetRing) => "tip clearance planet–ring",
            K::InvoluteInterference(SunPlanet) => "involute interference sun–planet",
            K::InvoluteInterference(PlanetRing) => "involute interference planet–ring",
            K::ContactOnInvolute(Sun, SunPlanet) => "contact on the involute: sun in sun–planet",
            K::ContactOnInvolute(Planet, SunPlanet) => "contact on the involute: planet in sun–planet",
            K::ContactOnInvolute(Ring, SunPlanet) => "contact on the involute: ring in sun–planet",
            K::ContactOnInvolute(Sun, PlanetRing) => "contact on the involute: sun in planet–ring",
            K::ContactOnInvolute(Planet, PlanetRing) => "contact on the involute: planet in planet–ring",
            K::ContactOnInvolute(Ring, PlanetRing) => "contact on the involute: ring in planet–ring",
            K::TipOverlapPlanetRing => "tip overlap interference planet–ring",
            K::NotBuilt => "stage not built",
        }
    }

    /// Whether a failure of this condition makes the set impossible to assemble as one stage:
    /// the meshes are not concentric (no common centre distance) or neighbouring planets
    /// collide (their tips overlap).
    pub fn blocks_assembly(self) -> bool {
        matches!(self, ConditionKind::Concentricity | ConditionKind::Adjacency)
    }
}

impl fmt::Display for ConditionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Ord for ConditionKind {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.name().cmp(other.name())
    }
}

impl PartialOrd for ConditionKind {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Serialize for ConditionKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// One judged condition of the stage: the crate's one [`Check`] with the kind of condition it
/// judges, which code acting on a condition matches on (the check's name is the kind's name,
/// empty in a quiet run like every explanatory text). Reads as its check, and serialises as it.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// Which condition.
    pub kind: ConditionKind,
    /// The judgement.
    pub check: Check,
}

impl std::ops::Deref for Condition {
    type Target = Check;
    fn deref(&self) -> &Check {
        &self.check
    }
}

impl Serialize for Condition {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.check.serialize(s)
    }
}

fn cond(kind: ConditionKind, pass: bool, detail: impl Into<String>) -> Condition {
    let name = if crate::quiet::quiet() { String::new() } else { kind.name().to_owned() };
    Condition { kind, check: Check::new(name, pass, detail) }
}

/// One gear as reported (diameters as magnitudes).
#[derive(Debug, Clone, Serialize)]
pub struct GearReport {
    /// Number of teeth.
    pub teeth: u32,
    /// `external` or `internal`.
    pub kind: GearKind,
    /// d.
    pub reference_diameter_mm: f64,
    /// d_b.
    pub base_diameter_mm: f64,
    /// d_a.
    pub tip_diameter_mm: f64,
    /// d_f.
    pub root_diameter_mm: f64,
    /// d_Ff, where known.
    pub root_form_diameter_mm: Option<f64>,
    /// b.
    pub face_width_mm: f64,
    /// x (ISO 21771 convention).
    pub profile_shift: f64,
    /// z_n.
    pub virtual_teeth: f64,
    /// s_an, normal tooth thickness at the tip.
    pub tip_normal_thickness_mm: f64,
    /// x_min for no undercut (external gears).
    pub undercut_limit_shift: Option<f64>,
    /// Span count k of the base tangent length (external gears).
    pub span_teeth: Option<u32>,
    /// W_k (external gears).
    pub base_tangent_length_mm: Option<f64>,
    /// The signed gear, for the rating stage.
    #[serde(skip)]
    pub cut: CutGear,
}

/// The stage's geometry and conditions.
#[derive(Debug, Clone, Serialize)]
pub struct GearSet {
    /// Tooth counts.
    pub teeth: Teeth,
    /// Number of planets.
    pub planets: u32,
    /// i = 1 + z_ring / z_sun.
    pub ratio: f64,
    /// (i / target − 1) · 100.
    pub ratio_error_pct: f64,
    /// m_n.
    pub normal_module_mm: f64,
    /// m_t.
    pub transverse_module_mm: f64,
    /// α_n.
    pub normal_pressure_angle_deg: f64,
    /// α_t.
    pub transverse_pressure_angle_deg: f64,
    /// β.
    pub helix_angle_deg: f64,
    /// Where β comes from.
    pub helix_source: String,
    /// Working centre distance of both meshes (the sun–planet value).
    pub center_distance_mm: f64,
    /// Tip alteration of sun and planet, in modules (negative shortens; ISO 21771 5.2.4).
    pub tip_alteration_modules: f64,
    /// Δh_a of the ring's tip correction, in modules.
    pub ring_tip_correction_modules: f64,
    /// The sun.
    #[serde(serialize_with = "crate::finite::audited")]
    pub sun: GearReport,
    /// A planet.
    #[serde(serialize_with = "crate::finite::audited")]
    pub planet: GearReport,
    /// The ring.
    #[serde(serialize_with = "crate::finite::audited")]
    pub ring: GearReport,
    /// Sun–planet mesh (external).
    #[serde(serialize_with = "crate::finite::audited")]
    pub sun_planet: Mesh,
    /// Planet–ring mesh (internal).
    #[serde(serialize_with = "crate::finite::audited")]
    pub planet_ring: Mesh,
    /// Planet positions (deg) when they are not equally spaced; None when they are.
    pub unequal_spacing_deg: Option<Vec<f64>>,
    /// The planet positions: those the accepted spacing gives, else the assembling positions
    /// nearest to equal spacing (and the assembly condition fails).
    #[serde(serialize_with = "crate::finite::audited")]
    pub positions: Positions,
    /// Whether the design accepts those positions (the assembly condition).
    pub spacing_accepted: bool,
    /// How the planets' meshes are phased, at those positions.
    #[serde(serialize_with = "crate::finite::audited")]
    pub phasing: Phasing,
    /// Every condition.
    #[serde(serialize_with = "crate::finite::audited")]
    pub conditions: Vec<Condition>,
    /// Notes (methods, limits).
    pub notes: Vec<String>,
}

impl GearSet {
    /// Whether every condition holds.
    pub fn pass(&self) -> bool {
        self.conditions.iter().all(|c| c.pass)
    }

    /// The first failing condition, for ranking tables.
    pub(crate) fn first_failure(&self) -> Option<&Condition> {
        self.conditions.iter().find(|c| !c.pass)
    }

    /// The failed condition that makes the set impossible to assemble as one stage: the meshes
    /// are not concentric (no common centre distance) or neighbouring planets collide (their
    /// tips overlap). Such a set is neither rated nor drawn.
    pub(crate) fn blocking_failure(&self) -> Option<&Condition> {
        self.conditions.iter().find(|c| !c.pass && c.kind.blocks_assembly())
    }
}

// The finiteness audit's first walk over a gear set (`crate::finite::Finite`; issue 14: the
// chosen set's sizing and gear set were walked through serde in every ratio variant, 8.2 k):
// every field named, so that a field added fails to compile here until it is checked or said
// to hold no number (counts, kinds, classes and texts hold none). The meshes' and the
// phasing's are kept here, beside the set that holds them; the set's gears, meshes, positions,
// phasing and conditions are read through `crate::finite::audited` by any serde first walk
// of the set (the audit of an analysis outside a sweep, of a search's every candidate).

impl Finite for GearSet {
    fn is_finite(&self) -> bool {
        let GearSet {
            teeth: _,
            planets: _,
            ratio,
            ratio_error_pct,
            normal_module_mm,
            transverse_module_mm,
            normal_pressure_angle_deg,
            transverse_pressure_angle_deg,
            helix_angle_deg,
            helix_source: _,
            center_distance_mm,
            tip_alteration_modules,
            ring_tip_correction_modules,
            sun,
            planet,
            ring,
            sun_planet,
            planet_ring,
            unequal_spacing_deg,
            positions,
            spacing_accepted: _,
            phasing,
            conditions,
            notes: _,
        } = self;
        [
            *ratio,
            *ratio_error_pct,
            *normal_module_mm,
            *transverse_module_mm,
            *normal_pressure_angle_deg,
            *transverse_pressure_angle_deg,
            *helix_angle_deg,
            *center_distance_mm,
            *tip_alteration_modules,
            *ring_tip_correction_modules,
        ]
        .iter()
        .all(|v| v.is_finite())
            && sun.is_finite()
            && planet.is_finite()
            && ring.is_finite()
            && sun_planet.is_finite()
            && planet_ring.is_finite()
            && unequal_spacing_deg.is_finite()
            && positions.is_finite()
            && phasing.is_finite()
            && conditions.is_finite()
    }
}

/// One gear (its signed gear is not serialised).
impl Finite for GearReport {
    fn is_finite(&self) -> bool {
        let GearReport {
            teeth: _,
            kind: _,
            reference_diameter_mm,
            base_diameter_mm,
            tip_diameter_mm,
            root_diameter_mm,
            root_form_diameter_mm,
            face_width_mm,
            profile_shift,
            virtual_teeth,
            tip_normal_thickness_mm,
            undercut_limit_shift,
            span_teeth: _,
            base_tangent_length_mm,
            cut: _,
        } = self;
        [
            *reference_diameter_mm,
            *base_diameter_mm,
            *tip_diameter_mm,
            *root_diameter_mm,
            *face_width_mm,
            *profile_shift,
            *virtual_teeth,
            *tip_normal_thickness_mm,
        ]
        .iter()
        .all(|v| v.is_finite())
            && [root_form_diameter_mm, undercut_limit_shift, base_tangent_length_mm].iter().all(|v| v.is_finite())
    }
}

/// A condition serialises as its check (its kind is a name).
impl Finite for Condition {
    fn is_finite(&self) -> bool {
        let Condition { kind: _, check } = self;
        check.is_finite()
    }
}

/// A mesh's geometry (its kind is a name, the contact flags are verdicts).
impl Finite for Mesh {
    fn is_finite(&self) -> bool {
        let Mesh {
            kind: _,
            reference_center_distance_mm,
            working_center_distance_mm,
            working_pressure_angle_deg,
            working_pitch_diameters_mm,
            contact_ratio_alpha,
            contact_ratio_beta,
            contact_ratio_gamma,
            face_width_mm,
            tip_clearances_mm,
            active_root_diameters_mm,
            contact_on_involute: _,
            involute_interference_margin_mm,
            tip_overlap_g_s,
        } = self;
        [
            *reference_center_distance_mm,
            *working_center_distance_mm,
            *working_pressure_angle_deg,
            *contact_ratio_alpha,
            *contact_ratio_beta,
            *contact_ratio_gamma,
            *face_width_mm,
            *involute_interference_margin_mm,
        ]
        .iter()
        .all(|v| v.is_finite())
            && working_pitch_diameters_mm.is_finite()
            && tip_clearances_mm.is_finite()
            && active_root_diameters_mm.is_finite()
            && tip_overlap_g_s.is_finite()
    }
}

/// The planet positions (the spacing is a name, the slots are counts).
impl Finite for Positions {
    fn is_finite(&self) -> bool {
        let Positions { spacing: _, slots: _, slot_count: _, angles_deg, min_gap_deg, radial_imbalance } = self;
        angles_deg.is_finite() && min_gap_deg.is_finite() && radial_imbalance.is_finite()
    }
}

/// The phasing (its classes are names, its steps and orders counts).
impl Finite for Phasing {
    fn is_finite(&self) -> bool {
        let Phasing {
            class: _,
            sun_class: _,
            ring_class: _,
            steps: _,
            planets,
            sun_order: _,
            ring_order: _,
            rotational_excitation,
            translational_excitation,
        } = self;
        planets.iter().all(|p| {
            let phasing::PlanetPhase {
                planet: _,
                angle_deg,
                sun_mesh_phase,
                ring_mesh_phase,
                sun_mesh_lag,
                ring_mesh_lag,
            } = *p;
            [angle_deg, sun_mesh_phase, ring_mesh_phase, sun_mesh_lag, ring_mesh_lag].iter().all(|v| v.is_finite())
        }) && rotational_excitation.is_finite()
            && translational_excitation.is_finite()
    }
}

/// The resolved face widths of sun, planet and ring.
#[derive(Debug, Clone, Copy)]
pub struct FaceWidths {
    /// Sun.
    pub sun_mm: f64,
    /// Planet.
    pub planet_mm: f64,
    /// Ring.
    pub ring_mm: f64,
}

fn external_center_distance(p: &PlanetarySpec, t: Teeth, m_n: f64, beta_deg: f64, xs: f64) -> f64 {
    let g = Involute::new(GearSpec {
        teeth: t.sun as i32,
        normal_module_mm: m_n,
        normal_pressure_angle_deg: p.normal_pressure_angle_deg,
        helix_angle_deg: beta_deg,
        profile_shift: xs,
    });
    let alpha_n = p.normal_pressure_angle_deg / DEG_PER_RAD;
    let aw = working_pressure_angle(t.sun as i32, t.planet as i32, g.alpha_t(), alpha_n, xs + p.profile_shift_planet);
    0.5 * g.transverse_module_mm * f64::from(t.sun + t.planet) * g.alpha_t().cos() / aw.cos()
}

/// β (deg) at which the sun–planet working centre distance equals `a` (a_w rises with β):
/// regula falsi (Illinois) within the bracket [0, max helix], to 1e-12 mm.
fn helix_for_center_distance(p: &PlanetarySpec, t: Teeth, m_n: f64, xs: f64, a: f64) -> Result<f64, StageError> {
    let (mut lo, mut hi) = (0.0, p.max_helix_angle_deg);
    let (a_lo, a_hi) = (external_center_distance(p, t, m_n, lo, xs), external_center_distance(p, t, m_n, hi, xs));
    if a < a_lo - 1e-9 {
        return Err(StageError::BelowSpur { a_mm: a, spur_mm: a_lo, sun: t.sun, planet: t.planet, m_n_mm: m_n });
    }
    if a > a_hi {
        return Err(StageError::HelixBeyondLimit { a_mm: a, max_helix_deg: p.max_helix_angle_deg, m_n_mm: m_n });
    }
    let (mut f_lo, mut f_hi) = (a_lo - a, a_hi - a);
    let mut side = 0;
    let mut x = lo;
    for _ in 0..100 {
        x = if f_hi != f_lo { hi - f_hi * (hi - lo) / (f_hi - f_lo) } else { 0.5 * (lo + hi) };
        let f = external_center_distance(p, t, m_n, x, xs) - a;
        if f.abs() < 1e-12 || (hi - lo).abs() < 1e-13 {
            break;
        }
        if f < 0.0 {
            lo = x;
            f_lo = f;
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = x;
            f_hi = f;
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
    }
    Ok(x)
}

/// The helix angle (deg) and sun reference diameter the stage would have at module `m_n`,
/// without building it: what Eq. (8) needs to judge a module (an error when β cannot be had).
pub fn probe(p: &PlanetarySpec, t: Teeth, m_n: f64) -> Result<(f64, f64), StageError> {
    let beta = match (p.helix_angle_deg, p.center_distance_mm) {
        (Some(b), _) => b,
        (None, Some(a)) => helix_for_center_distance(p, t, m_n, p.profile_shift_sun.unwrap_or(0.0), a)?,
        (None, None) => 0.0,
    };
    Ok((beta, f64::from(t.sun) * m_n / beta.to_radians().cos()))
}

/// Builds the stage for fixed teeth, planets and normal module.
pub fn build(
    p: &PlanetarySpec,
    rack: &BasicRack,
    t: Teeth,
    planets: u32,
    m_n: f64,
    widths: FaceWidths,
) -> Result<GearSet, StageError> {
    let mut notes = Vec::new();
    let StageGeometry {
        beta,
        helix_source,
        shifts,
        m_t,
        alpha_t,
        k,
        delta_ha,
        gears: [sun, planet, ring],
        sun_planet,
        planet_ring,
    } = geometry(p, rack, t, m_n, widths, &mut notes)?;
    let hf = rack.dedendum_coefficient;

    let report = |g: &CutGear, kind: GearKind| gear_report(g, kind, hf, rack.root_radius_coefficient);
    let sun_r = report(&sun, GearKind::External);
    let planet_r = report(&planet, GearKind::External);
    let ring_r = report(&ring, GearKind::Internal);

    let mut c = Vec::new();
    let (ratio, err) = ratio_and_concentricity(p, t, &sun_planet, &planet_ring, &mut c);
    shift_limits(p, shifts, &mut c);
    let (positions, assembles) = assembly(p, t, planets, &mut c);
    let unequal = (positions.spacing != phasing::Spacing::Equal).then(|| positions.angles_deg.clone());
    adjacency(
        p,
        planets,
        &positions,
        sun_planet.working_center_distance_mm,
        planet_r.tip_diameter_mm,
        &mut c,
        &mut notes,
    );
    gear_conditions(p, t, m_n, [&sun_r, &planet_r, &ring_r], &mut c);
    let sides = [
        (MeshId::SunPlanet, &sun_planet, [&sun_r, &planet_r]),
        (MeshId::PlanetRing, &planet_ring, [&planet_r, &ring_r]),
    ];
    mesh_conditions(beta, sides, &mut c);
    let phasing = phasing::phasing(t.sun, t.ring, &positions);
    Ok(GearSet {
        teeth: t,
        planets,
        ratio,
        ratio_error_pct: err,
        normal_module_mm: m_n,
        transverse_module_mm: m_t,
        normal_pressure_angle_deg: p.normal_pressure_angle_deg,
        transverse_pressure_angle_deg: alpha_t * DEG_PER_RAD,
        helix_angle_deg: beta,
        helix_source,
        center_distance_mm: sun_planet.working_center_distance_mm,
        tip_alteration_modules: k,
        ring_tip_correction_modules: delta_ha,
        sun: sun_r,
        planet: planet_r,
        ring: ring_r,
        sun_planet,
        planet_ring,
        unequal_spacing_deg: unequal,
        positions,
        spacing_accepted: assembles,
        phasing,
        conditions: c,
        notes,
    })
}

/// A stage's geometry from its tooth counts and module, before any condition is judged.
struct StageGeometry {
    /// β, degrees.
    beta: f64,
    /// Where β comes from.
    helix_source: String,
    /// x_s, x_p, x_r.
    shifts: [f64; 3],
    /// m_t, mm.
    m_t: f64,
    /// α_t, rad.
    alpha_t: f64,
    /// The external pair's tip alteration k, modules (a shortening only).
    k: f64,
    /// The ring's tip correction Δh_a, modules.
    delta_ha: f64,
    /// Sun, planet, ring.
    gears: [CutGear; 3],
    sun_planet: Mesh,
    planet_ring: Mesh,
}

/// The geometry: the helix angle and the profile shifts (ISO 21771 Eqs. (112), (113) solved for
/// β or Σx), the tip alterations, the three gears cut and their two meshes.
fn geometry(
    p: &PlanetarySpec,
    rack: &BasicRack,
    t: Teeth,
    m_n: f64,
    widths: FaceWidths,
    notes: &mut Vec<String>,
) -> Result<StageGeometry, StageError> {
    if t.ring <= t.planet {
        return Err(StageError::RingNotLargerThanPlanet {
            ring: t.ring,
            planet: t.planet,
            standard: t.sun + 2 * t.planet,
        });
    }
    let xp = p.profile_shift_planet;
    let alpha_n = p.normal_pressure_angle_deg / DEG_PER_RAD;
    let (zs, zp, zr) = (t.sun as i32, t.planet as i32, -(t.ring as i32));
    let spec = |z: i32, x: f64, beta: f64| gear_spec(p, m_n, z, x, beta);
    let (beta, helix_source, xs) = helix_and_sun_shift(p, t, m_n, notes)?;
    let sun_i = Involute::new(spec(zs, xs, beta));
    let m_t = sun_i.transverse_module_mm;
    let alpha_t = sun_i.alpha_t();
    let aw_ext = external_center_distance(p, t, m_n, beta, xs);
    let xr = match p.profile_shift_ring {
        Some(x) => x,
        None => {
            let sum = shift_sum_for_center_distance(zp, zr, m_t, alpha_t, alpha_n, -aw_ext)
                .ok_or(StageError::PlanetRingUnreachable { a_mm: aw_ext })?;
            sum - xp
        }
    };
    let planet_i = Involute::new(spec(zp, xp, beta));
    let ring_i = Involute::new(spec(zr, xr, beta));
    // Tip alteration of the external pair: k m_n = a_w − a − (x_s + x_p) m_n (ISO 21771 5.2.4);
    // only a shortening is applied, to keep the bottom clearance of the basic rack.
    let a_ext = 0.5 * m_t * f64::from(zs + zp);
    let k = ((aw_ext - a_ext) / m_n - (xs + xp)).min(0.0);
    let ha = rack.addendum_coefficient;
    let delta_ha = match p.ring_tip {
        RingTip::Handbook => ha * ha / (f64::from(t.ring) * alpha_t.tan().powi(2)),
        RingTip::None => 0.0,
    };
    let [sun, planet, ring] =
        cut_gears(p, rack, m_n, [(sun_i, xs), (planet_i, xp), (ring_i, xr)], (k, delta_ha), widths, notes);
    let sun_planet = Mesh::new(&sun, &planet);
    let planet_ring = Mesh::new(&planet, &ring);
    Ok(StageGeometry {
        beta,
        helix_source,
        shifts: [xs, xp, xr],
        m_t,
        alpha_t,
        k,
        delta_ha,
        gears: [sun, planet, ring],
        sun_planet,
        planet_ring,
    })
}

/// The three cut gears of the involutes with their shifts: tips with the external pair's tip
/// alteration `k` and the ring's tip correction `delta_ha` (in modules), roots and root form
/// diameters from the basic rack (the ring's from its shaper cutter, when given).
fn cut_gears(
    p: &PlanetarySpec,
    rack: &BasicRack,
    m_n: f64,
    [(sun_i, xs), (planet_i, xp), (ring_i, xr)]: [(Involute, f64); 3],
    (k, delta_ha): (f64, f64),
    widths: FaceWidths,
    notes: &mut Vec<String>,
) -> [CutGear; 3] {
    let ha = rack.addendum_coefficient;
    let hf = rack.dedendum_coefficient;
    let tip = |g: &Involute, x: f64, alt: f64| g.reference_diameter_mm + 2.0 * m_n * (ha + x + alt);
    let root = |g: &Involute, x: f64| g.reference_diameter_mm - 2.0 * m_n * (hf - x);
    let rack_ff = |g: &Involute| rack_root_form_diameter_mm(g, hf * m_n, rack.root_radius_coefficient * m_n);
    let ring_ff = p
        .ring_cutter_teeth
        .and_then(|z0| shaper_root_form_diameter_mm(&ring_i, z0 as i32, p.ring_cutter_shift, (hf) * m_n));
    if p.ring_cutter_teeth.is_none() {
        notes.push(
            "ring root form diameter unknown (planetary.ring_cutter_teeth not given): contact on the ring's involute near its root is not checked".into(),
        );
    }
    let sun = CutGear {
        involute: sun_i,
        tip_diameter_mm: tip(&sun_i, xs, k),
        root_diameter_mm: root(&sun_i, xs),
        root_form_diameter_mm: Some(rack_ff(&sun_i)),
        face_width_mm: widths.sun_mm,
    };
    let planet = CutGear {
        involute: planet_i,
        tip_diameter_mm: tip(&planet_i, xp, k),
        root_diameter_mm: root(&planet_i, xp),
        root_form_diameter_mm: Some(rack_ff(&planet_i)),
        face_width_mm: widths.planet_mm,
    };
    let ring = CutGear {
        involute: ring_i,
        tip_diameter_mm: tip(&ring_i, xr, -delta_ha),
        root_diameter_mm: root(&ring_i, xr),
        root_form_diameter_mm: ring_ff.map(|d| -d),
        face_width_mm: widths.ring_mm,
    };
    [sun, planet, ring]
}

/// One gear of the stage: `z` teeth (negative for the internal ring, ISO 21771), profile shift
/// `x` and helix angle `beta` in degrees, on the stage's module and pressure angle.
fn gear_spec(p: &PlanetarySpec, m_n: f64, z: i32, x: f64, beta: f64) -> GearSpec {
    GearSpec {
        teeth: z,
        normal_module_mm: m_n,
        normal_pressure_angle_deg: p.normal_pressure_angle_deg,
        helix_angle_deg: beta,
        profile_shift: x,
    }
}

/// The helix angle, where it comes from, and the sun's profile shift: given, from the centre
/// distance (β solved, ISO 21771 Eq. (112)), the shift sum distributed to meet a centre
/// distance with a given β (Eq. (113)), or spur.
fn helix_and_sun_shift(
    p: &PlanetarySpec,
    t: Teeth,
    m_n: f64,
    notes: &mut Vec<String>,
) -> Result<(f64, String, f64), StageError> {
    let xp = p.profile_shift_planet;
    let alpha_n = p.normal_pressure_angle_deg / DEG_PER_RAD;
    let (zs, zp) = (t.sun as i32, t.planet as i32);
    let spec = |z: i32, x: f64, beta: f64| gear_spec(p, m_n, z, x, beta);
    Ok(match (p.helix_angle_deg, p.center_distance_mm) {
        (Some(b), None) => (b, "given".to_string(), p.profile_shift_sun.unwrap_or(0.0)),
        (None, Some(a)) => {
            let xs = p.profile_shift_sun.unwrap_or(0.0);
            let b = helix_for_center_distance(p, t, m_n, xs, a)?;
            (b, crate::detail!("from centre distance {a} mm"), xs)
        }
        (Some(b), Some(a)) => {
            let g = Involute::new(spec(zs, 0.0, b));
            let sum = shift_sum_for_center_distance(zs, zp, g.transverse_module_mm, g.alpha_t(), alpha_n, a)
                .ok_or(StageError::SunPlanetUnreachable { a_mm: a, helix_deg: b })?;
            notes.push(crate::detail!(
                "sun profile shift distributed to meet the centre distance {a} mm: x_sun + x_planet = {sum}",
                sum = Fixed(sum, 4)
            ));
            (b, "given".to_string(), sum - xp)
        }
        (None, None) => {
            (0.0, "spur (no helix angle or centre distance given)".to_string(), p.profile_shift_sun.unwrap_or(0.0))
        }
    })
}

/// The ratio against its target: the ratio, its error, % and the ratio condition. The only
/// part of a built stage that reads `planetary.target_ratio` (see [`retarget`]).
fn ratio_condition(p: &PlanetarySpec, t: Teeth) -> (f64, f64, Condition) {
    let (ratio, err, ratio_ok) = ratio_judgement(p, t);
    let c = cond(
        ConditionKind::Ratio,
        ratio_ok,
        crate::detail!(
            "i = 1 + {}/{} = {}, |error| = {} % {} {} % (planetary.ratio_tolerance_pct; error {err:+.3} %)",
            t.ring,
            t.sun,
            Fixed(ratio, 4),
            Fixed(err.abs(), 3),
            if ratio_ok { "<=" } else { ">" },
            p.ratio_tolerance_pct
        ),
    );
    (ratio, err, c)
}

/// The ratio of `t`, its error against `p`'s target, % and whether the ratio condition holds:
/// the numbers [`ratio_condition`] judges, without its text.
fn ratio_judgement(p: &PlanetarySpec, t: Teeth) -> (f64, f64, bool) {
    let ratio = 1.0 + f64::from(t.ring) / f64::from(t.sun);
    let err = (ratio / p.target_ratio - 1.0) * 100.0;
    (ratio, err, err.abs() <= p.ratio_tolerance_pct + 1e-12)
}

/// What [`retarget`] would make of `g`'s ratio error and of [`GearSet::pass`] for `p`, without
/// changing (or copying) `g`: the search reads no more of a kept set before it rates it whole.
pub(crate) fn retargeted_judgement(g: &GearSet, p: &PlanetarySpec) -> (f64, bool) {
    let (_, err, ratio_ok) = ratio_judgement(p, g.teeth);
    // The condition `retarget` replaces, judged anew; every other as it was.
    let at = g.conditions.iter().position(|k| k.kind == ConditionKind::Ratio);
    (err, g.conditions.iter().enumerate().all(|(i, k)| if Some(i) == at { ratio_ok } else { k.pass }))
}

/// `g`, built by [`build`] for a design that differs from `p` at most in
/// `planetary.target_ratio` and `planetary.ratio_tolerance_pct`, made what [`build`] gives for
/// `p`: nothing else of a stage reads them, so only its ratio error and its ratio condition
/// are computed again (the same function, so the same bits and text).
pub(crate) fn retarget(g: &mut GearSet, p: &PlanetarySpec) {
    let (_, err, c) = ratio_condition(p, g.teeth);
    g.ratio_error_pct = err;
    if let Some(at) = g.conditions.iter().position(|k| k.kind == ConditionKind::Ratio) {
        g.conditions[at] = c;
    }
}

/// The ratio against its target and the concentricity of the two meshes' working centre
/// distances; returns the ratio and its error, %.
fn ratio_and_concentricity(
    p: &PlanetarySpec,
    t: Teeth,
    sun_planet: &Mesh,
    planet_ring: &Mesh,
    c: &mut Vec<Condition>,
) -> (f64, f64) {
    let (ratio, err, ratio_cond) = ratio_condition(p, t);
    c.push(ratio_cond);
    let gap_a = (sun_planet.working_center_distance_mm - planet_ring.working_center_distance_mm).abs();
    let standard = t.ring == t.sun + 2 * t.planet;
    let tol = p.concentricity_tolerance_mm;
    let concentric = gap_a <= tol;
    c.push(cond(
        ConditionKind::Concentricity,
        concentric,
        crate::detail!(
            "a_w sun–planet {} mm, planet–ring {} mm: |Δa_w| = {} mm {} {tol} mm (planetary.concentricity_tolerance_mm){}",
            Fixed(sun_planet.working_center_distance_mm, 4),
            Fixed(planet_ring.working_center_distance_mm, 4),
            Fixed(gap_a, 4),
            if concentric { "<=" } else { ">" },
            if standard {
                crate::detail!("; z_ring = z_sun + 2 z_planet ({} = {} + 2·{})", t.ring, t.sun, t.planet)
            } else if concentric {
                crate::detail!(
                    "; z_ring ≠ z_sun + 2 z_planet ({} ≠ {} + 2·{}), made up by the profile shifts",
                    t.ring,
                    t.sun,
                    t.planet
                )
            } else {
                crate::detail!(
                    "; z_ring ≠ z_sun + 2 z_planet ({} ≠ {} + 2·{}) and the given profile shifts do not make it up",
                    t.ring,
                    t.sun,
                    t.planet
                )
            }
        ),
    ));
    (ratio, err)
}

/// Each gear's profile shift against planetary.max_profile_shift.
fn shift_limits(p: &PlanetarySpec, [xs, xp, xr]: [f64; 3], c: &mut Vec<Condition>) {
    for (name, x) in [(GearId::Sun, xs), (GearId::Planet, xp), (GearId::Ring, xr)] {
        if x.abs() > p.max_profile_shift + 1e-12 {
            c.push(cond(
                ConditionKind::ProfileShift(name),
                false,
                crate::detail!("x = {} exceeds ±{} (planetary.max_profile_shift)", Fixed(x, 4), p.max_profile_shift),
            ));
        }
    }
}

/// Where the planets sit and whether the spacing assembles (planetary.spacing accepts it).
fn assembly(p: &PlanetarySpec, t: Teeth, planets: u32, c: &mut Vec<Condition>) -> (Positions, bool) {
    let placed = phasing::positions(t.sun, t.ring, planets, p.spacing);
    let assembles = placed.is_ok();
    let (positions, why) = match placed {
        Ok(pos) => (pos, None),
        Err(e) => (e.nearest, Some(e.reason)),
    };
    let slots = t.sun + t.ring;
    let angles =
        || positions.angles_deg.iter().map(|a| crate::detail!("{}", Fixed(*a, 3))).collect::<Vec<_>>().join(", ");
    c.push(cond(
        ConditionKind::Assembly,
        assembles,
        match (&why, positions.spacing) {
            (None, phasing::Spacing::Equal) => crate::detail!(
                "(z_sun + z_ring)/planets = ({} + {})/{planets} = {}: equal spacing",
                t.sun,
                t.ring,
                slots / planets
            ),
            (None, kind) => crate::detail!(
                "({} + {})/{planets} is not whole; {} spacing accepted (planetary.spacing = \"{}\") at θ = 2π n/{slots}: {} deg",
                t.sun,
                t.ring,
                kind.as_str(),
                p.spacing.as_str(),
                angles()
            ),
            (Some(reason), _) => crate::detail!(
                "{reason}; planetary.spacing = \"{}\" does not accept the unequal spacing that assembles at {} deg (set planetary.spacing = \"opposed_pairs\" or \"any\")",
                p.spacing.as_str(),
                angles()
            ),
        },
    ));
    (positions, assembles)
}

/// The tip gap of neighbouring planets at working centre distance `a_w_mm`, and the note of
/// an unequal spacing's imbalance.
fn adjacency(
    p: &PlanetarySpec,
    planets: u32,
    positions: &Positions,
    a_w_mm: f64,
    d_a_planet_mm: f64,
    c: &mut Vec<Condition>,
    notes: &mut Vec<String>,
) {
    let span = 2.0 * a_w_mm * (positions.min_gap_deg.to_radians() / 2.0).sin();
    let gap = span - d_a_planet_mm;
    let adjacent_ok = planets < 2 || gap >= p.min_planet_tip_gap_mm;
    c.push(cond(
        ConditionKind::Adjacency,
        adjacent_ok,
        crate::detail!(
            "2 a_w sin(Δθ_min/2) − d_a,planet = {} − {} = {} mm {} min {} mm (Δθ_min = {}°)",
            Fixed(span, 3),
            Fixed(d_a_planet_mm, 3),
            Fixed(gap, 3),
            if adjacent_ok { ">=" } else { "<" },
            p.min_planet_tip_gap_mm,
            Fixed(positions.min_gap_deg, 3)
        ),
    ));
    if positions.radial_imbalance > 0.0 && !crate::quiet::quiet() {
        notes.push(format!(
            "unequal planet spacing: the planets' mesh forces leave a net radial force on the sun of {:.3} of one planet's force times the number of planets, and the carrier is out of balance by the same fraction of the planets' mass",
            positions.radial_imbalance
        ));
    }
}

/// The single gears' conditions: undercut, the sun's teeth, the ring's diameter, tip
/// thicknesses and the ring's tip outside its base circle.
fn gear_conditions(
    p: &PlanetarySpec,
    t: Teeth,
    m_n: f64,
    [sun_r, planet_r, ring_r]: [&GearReport; 3],
    c: &mut Vec<Condition>,
) {
    for g in [(GearId::Sun, sun_r), (GearId::Planet, planet_r)] {
        if let Some(xmin) = g.1.undercut_limit_shift {
            let ok = g.1.profile_shift >= xmin - 1e-12;
            c.push(cond(
                ConditionKind::Undercut(g.0),
                ok,
                crate::detail!(
                    "x = {} {} x_min = {}",
                    Fixed(g.1.profile_shift, 4),
                    if ok { ">=" } else { "<" },
                    Fixed(xmin, 4)
                ),
            ));
        }
    }
    if t.sun < p.min_sun_teeth {
        c.push(cond(
            ConditionKind::SunTeeth,
            false,
            crate::detail!("z_sun = {} < planetary.min_sun_teeth = {}", t.sun, p.min_sun_teeth),
        ));
    }
    if let Some(max) = p.max_ring_reference_diameter_mm {
        let ok = ring_r.reference_diameter_mm <= max;
        c.push(cond(
            ConditionKind::RingDiameter,
            ok,
            crate::detail!(
                "d_ring = {} mm {} max {max} mm (planetary.max_ring_reference_diameter_mm)",
                Fixed(ring_r.reference_diameter_mm, 3),
                if ok { "<=" } else { ">" }
            ),
        ));
    }
    for (name, g) in [(GearId::Sun, sun_r), (GearId::Planet, planet_r), (GearId::Ring, ring_r)] {
        let min = p.min_tip_thickness_modules * m_n;
        let ok = g.tip_normal_thickness_mm >= min;
        c.push(cond(
            ConditionKind::TipThickness(name),
            ok,
            crate::detail!(
                "s_an = {} mm {} min {} mm = {} m_n",
                Fixed(g.tip_normal_thickness_mm, 3),
                if ok { ">=" } else { "<" },
                Fixed(min, 3),
                p.min_tip_thickness_modules
            ),
        ));
    }
    let ok = ring_r.tip_diameter_mm > ring_r.base_diameter_mm;
    c.push(cond(
        ConditionKind::RingTipOutsideBase,
        ok,
        crate::detail!(
            "d_a,ring = {} mm {} d_b,ring = {} mm",
            Fixed(ring_r.tip_diameter_mm, 3),
            if ok { ">" } else { "<=" },
            Fixed(ring_r.base_diameter_mm, 3)
        ),
    ));
}

/// Each mesh's conditions: contact ratio, tip clearance, involute interference, contact on
/// each gear's involute, and the planet–ring tip overlap.
fn mesh_conditions(beta: f64, meshes: [(MeshId, &Mesh, [&GearReport; 2]); 2], c: &mut Vec<Condition>) {
    for (id, m, reports) in meshes {
        let eps = if beta > 0.0 { m.contact_ratio_gamma } else { m.contact_ratio_alpha };
        let alpha_ok = m.contact_ratio_alpha >= 1.0;
        let ok = alpha_ok || (beta > 0.0 && eps >= 1.2);
        c.push(cond(
            ConditionKind::ContactRatio(id),
            ok,
            crate::detail!(
                "ε_α = {} {} 1, ε_β = {}{}",
                Fixed(m.contact_ratio_alpha, 3),
                if alpha_ok { ">=" } else { "<" },
                Fixed(m.contact_ratio_beta, 3),
                if beta > 0.0 {
                    crate::detail!(
                        ", ε_γ = {} {} 1.2 (helical: either suffices)",
                        Fixed(m.contact_ratio_gamma, 3),
                        if m.contact_ratio_gamma >= 1.2 { ">=" } else { "<" }
                    )
                } else {
                    String::new()
                }
            ),
        ));
        let rel0 = |v: f64| if v > 0.0 { ">" } else { "<=" };
        c.push(cond(
            ConditionKind::TipClearance(id),
            m.tip_clearances_mm.iter().all(|c| *c > 0.0),
            crate::detail!(
                "{} mm {} 0 and {} mm {} 0",
                Fixed(m.tip_clearances_mm[0], 3),
                rel0(m.tip_clearances_mm[0]),
                Fixed(m.tip_clearances_mm[1], 3),
                rel0(m.tip_clearances_mm[1])
            ),
        ));
        let ok = m.involute_interference_margin_mm >= -1e-9;
        c.push(cond(
            ConditionKind::InvoluteInterference(id),
            ok,
            crate::detail!(
                "margin along the line of action {} mm {} 0",
                Fixed(m.involute_interference_margin_mm, 3),
                if ok { ">=" } else { "<" }
            ),
        ));
        for (gi, (gname, gear)) in id.gears().into_iter().zip(reports).enumerate() {
            if let (Some(ok), Some(d_ff)) = (m.contact_on_involute[gi], gear.root_form_diameter_mm) {
                // External gears: contact must stay outside the form circle (d_Nf >= d_Ff);
                // the ring: inside it (d_Nf <= d_Ff).
                let internal = gear.kind == GearKind::Internal;
                let rel = match (internal, ok) {
                    (false, true) => ">=",
                    (false, false) => "<",
                    (true, true) => "<=",
                    (true, false) => ">",
                };
                c.push(cond(
                    ConditionKind::ContactOnInvolute(gname, id),
                    ok,
                    crate::detail!(
                        "active root diameter d_Nf = {} mm {rel} root form diameter d_Ff = {} mm",
                        Fixed(m.active_root_diameters_mm[gi], 4),
                        Fixed(d_ff, 4)
                    ),
                ));
            }
        }
    }
    if let Some(gs) = meshes[1].1.tip_overlap_g_s {
        c.push(cond(
            ConditionKind::TipOverlapPlanetRing,
            gs >= 0.0,
            crate::detail!("G_s = {} {} 0", Fixed(gs, 4), if gs >= 0.0 { ">=" } else { "<" }),
        ));
    }
}

/// The single-gear geometry of a cut gear (ISO 21771:2007): diameters, virtual teeth, normal tip
/// thickness, the undercut limit (for the basic rack's dedendum `hf` and root radius `rho_fp`,
/// in modules) and the base tangent length.
pub(crate) fn gear_report(g: &CutGear, kind: GearKind, hf: f64, rho_fp: f64) -> GearReport {
    let i = &g.involute;
    let alpha_n = i.spec.normal_pressure_angle_deg / DEG_PER_RAD;
    let at_tip = i.at(g.tip_diameter_mm);
    let beta_a = (i.beta().tan() * g.tip_diameter_mm / i.reference_diameter_mm).atan();
    let external = i.spec.teeth > 0;
    let undercut = external.then(|| {
        // x_min = h_fP* − ρ_fP* (1 − sin α_n) − z sin² α_t / (2 cos β) (ISO 21771 5.3.5)
        hf - rho_fp * (1.0 - alpha_n.sin())
            - f64::from(i.spec.teeth) * i.alpha_t().sin().powi(2) / (2.0 * i.beta().cos())
    });
    let w = i.base_tangent_length();
    GearReport {
        teeth: i.spec.teeth.unsigned_abs(),
        kind,
        reference_diameter_mm: i.reference_diameter_mm.abs(),
        base_diameter_mm: i.base_diameter_mm.abs(),
        tip_diameter_mm: g.tip_diameter_mm.abs(),
        root_diameter_mm: g.root_diameter_mm.abs(),
        root_form_diameter_mm: g.root_form_diameter_mm.map(f64::abs),
        face_width_mm: g.face_width_mm,
        profile_shift: i.spec.profile_shift,
        virtual_teeth: i.virtual_teeth().abs(),
        tip_normal_thickness_mm: at_tip.transverse_thickness_mm * beta_a.cos(),
        undercut_limit_shift: undercut,
        span_teeth: w.map(|w| w.0),
        base_tangent_length_mm: w.map(|w| w.1),
        cut: *g,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ngw() -> crate::design::Design {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap()
    }

    const TEETH: Teeth = Teeth { sun: 17, planet: 37, ring: 91 };

    #[test]
    fn helix_from_the_centre_distance_by_hand() {
        // Unshifted gears: a_w = a = m_n (z_s + z_p) / (2 cos β), so cos β = 2.5 · 54 / (2 · 70)
        // = 0.964 286, β = 15.3589° (the paper's section 3.3.1), d_sun = 17 · 2.5 / cos β = 44.0741 mm.
        let d = ngw();
        let (beta, d_sun) = probe(&d.planetary, TEETH, 2.5).unwrap();
        assert!((beta - (135.0f64 / 140.0).acos().to_degrees()).abs() < 1e-9);
        assert!((beta - 15.3589).abs() < 5e-5);
        assert!((d_sun - 42.5 / (135.0f64 / 140.0)).abs() < 1e-9);
    }

    #[test]
    fn a_centre_distance_below_the_spur_value_is_an_error_whose_text_survives_a_quiet_run() {
        // Spur value 2.5 · (17 + 37) / 2 = 67.5 mm > 60 mm: no helix angle shortens it.
        let mut d = ngw();
        d.planetary.center_distance_mm = Some(60.0);
        let w = FaceWidths { sun_mm: 43.0, planet_mm: 48.0, ring_mm: 43.0 };
        let e = crate::quiet::with_quiet(|| build(&d.planetary, &d.basic_rack, TEETH, 3, 2.5, w)).unwrap_err();
        assert_eq!(e, StageError::BelowSpur { a_mm: 60.0, spur_mm: 67.5, sun: 17, planet: 37, m_n_mm: 2.5 });
        assert_eq!(
            e.to_string(),
            "centre distance 60 mm is below the spur value 67.500 mm of 17 + 37 teeth at m_n = 2.5 mm"
        );
    }

    #[test]
    fn conditions_carry_their_kind_and_print_its_name() {
        // The names the checks, the JSON `conditions` and tests/paper_table7.rs have printed
        // since before the kinds (`ratio`, `concentricity`, `contact on the involute: planet in
        // sun–planet`, `tip overlap interference planet–ring`, ...); tests/paper_table7.rs finds
        // the ring's contact on the involute of the paper's stage by its name.
        let d = ngw();
        let w = FaceWidths { sun_mm: 43.0, planet_mm: 48.0, ring_mm: 43.0 };
        let g = build(&d.planetary, &d.basic_rack, TEETH, 3, 2.5, w).unwrap();
        let name = |k: ConditionKind| g.conditions.iter().find(|c| c.kind == k).map(|c| c.name.clone());
        use GearId::{Planet, Ring, Sun};
        use MeshId::{PlanetRing, SunPlanet};
        for (kind, text) in [
            (ConditionKind::Ratio, "ratio"),
            (ConditionKind::Concentricity, "concentricity"),
            (ConditionKind::Assembly, "assembly"),
            (ConditionKind::Adjacency, "adjacency"),
            (ConditionKind::Undercut(Sun), "undercut sun"),
            (ConditionKind::TipThickness(Ring), "tip thickness ring"),
            (ConditionKind::RingTipOutsideBase, "ring tip outside its base circle"),
            (ConditionKind::ContactRatio(SunPlanet), "contact ratio sun–planet"),
            (ConditionKind::TipClearance(PlanetRing), "tip clearance planet–ring"),
            (ConditionKind::InvoluteInterference(PlanetRing), "involute interference planet–ring"),
            (ConditionKind::ContactOnInvolute(Planet, SunPlanet), "contact on the involute: planet in sun–planet"),
            (ConditionKind::TipOverlapPlanetRing, "tip overlap interference planet–ring"),
        ] {
            assert_eq!(name(kind).as_deref(), Some(text), "{kind:?}");
            assert_eq!(serde_json::to_string(&kind).unwrap(), format!("\"{text}\""));
        }
        // A condition serialises as its check: name, pass, detail and nothing else.
        let v = serde_json::to_value(&g.conditions[0]).unwrap();
        assert_eq!(v.as_object().unwrap().keys().collect::<Vec<_>>(), ["detail", "name", "pass"]);
    }

    #[test]
    fn colliding_planets_block_the_set_in_a_quiet_run_too() {
        // Six planets on a_w = 70 mm: neighbours 60° apart are 2 · 70 · sin 30° = 70 mm apart,
        // less than the planet's tip diameter (about 37 · 2.59 + 2 · 2.5 ≈ 100 mm): they collide.
        // A quiet run leaves the names empty; the set is still found blocking, by its kind.
        let d = ngw();
        let w = FaceWidths { sun_mm: 43.0, planet_mm: 48.0, ring_mm: 43.0 };
        let g = crate::quiet::with_quiet(|| build(&d.planetary, &d.basic_rack, TEETH, 6, 2.5, w)).unwrap();
        let b = g.blocking_failure().expect("adjacency fails");
        assert_eq!((b.kind, b.name.as_str(), b.pass), (ConditionKind::Adjacency, "", false));
        let g = build(&d.planetary, &d.basic_rack, TEETH, 3, 2.5, w).unwrap();
        assert!(g.blocking_failure().is_none());
    }

    #[test]
    fn a_gear_set_s_own_finiteness_check_is_the_serde_walk_s() {
        // GearSet's Finite (with its gears', meshes', positions' and phasing's) replaces the
        // serde walk of the set in the sweep's audit: on the paper's stage it, the serde form
        // (`serde_form_is_finite`, every field as the JSON has it) and the first walk (which
        // reads the parts through `audited`) all say finite, and with a NaN or an infinity put
        // in any one number the impl names all three say not.
        use crate::finite::{Finite, serde_form_is_finite, walk_is_finite};
        let d = ngw();
        let w = FaceWidths { sun_mm: 43.0, planet_mm: 48.0, ring_mm: 43.0 };
        let g = build(&d.planetary, &d.basic_rack, TEETH, 3, 2.5, w).unwrap();
        assert_eq!((g.is_finite(), serde_form_is_finite(&g), walk_is_finite(&g)), (true, true, true));
        assert!(!g.conditions.is_empty() && !g.phasing.planets.is_empty() && !g.positions.angles_deg.is_empty());
        type Poke = fn(&mut GearSet);
        const NAN: f64 = f64::NAN;
        let pokes: &[Poke] = &[
            |g| g.ratio = NAN,
            |g| g.ratio_error_pct = NAN,
            |g| g.normal_module_mm = NAN,
            |g| g.transverse_module_mm = NAN,
            |g| g.normal_pressure_angle_deg = NAN,
            |g| g.transverse_pressure_angle_deg = NAN,
            |g| g.helix_angle_deg = f64::INFINITY,
            |g| g.center_distance_mm = NAN,
            |g| g.tip_alteration_modules = NAN,
            |g| g.ring_tip_correction_modules = NAN,
            // Each gear, and every number of a gear.
            |g| g.sun.reference_diameter_mm = NAN,
            |g| g.planet.reference_diameter_mm = NAN,
            |g| g.ring.reference_diameter_mm = NAN,
            |g| g.planet.base_diameter_mm = NAN,
            |g| g.planet.tip_diameter_mm = NAN,
            |g| g.planet.root_diameter_mm = f64::NEG_INFINITY,
            |g| g.planet.root_form_diameter_mm = Some(NAN),
            |g| g.planet.face_width_mm = NAN,
            |g| g.planet.profile_shift = NAN,
            |g| g.planet.virtual_teeth = NAN,
            |g| g.planet.tip_normal_thickness_mm = NAN,
            |g| g.planet.undercut_limit_shift = Some(NAN),
            |g| g.planet.base_tangent_length_mm = Some(NAN),
            // Each mesh, and every number of a mesh.
            |g| g.sun_planet.reference_center_distance_mm = NAN,
            |g| g.planet_ring.reference_center_distance_mm = NAN,
            |g| g.planet_ring.working_center_distance_mm = NAN,
            |g| g.planet_ring.working_pressure_angle_deg = NAN,
            |g| g.planet_ring.working_pitch_diameters_mm[1] = NAN,
            |g| g.planet_ring.contact_ratio_alpha = NAN,
            |g| g.planet_ring.contact_ratio_beta = NAN,
            |g| g.planet_ring.contact_ratio_gamma = NAN,
            |g| g.planet_ring.face_width_mm = NAN,
            |g| g.planet_ring.tip_clearances_mm[0] = NAN,
            |g| g.planet_ring.active_root_diameters_mm[1] = NAN,
            |g| g.planet_ring.involute_interference_margin_mm = NAN,
            |g| g.planet_ring.tip_overlap_g_s = Some(NAN),
            |g| g.unequal_spacing_deg = Some(vec![0.0, NAN]),
            |g| g.positions.angles_deg[1] = NAN,
            |g| g.positions.min_gap_deg = NAN,
            |g| g.positions.radial_imbalance = NAN,
            |g| g.phasing.planets[1].angle_deg = NAN,
            |g| g.phasing.planets[2].sun_mesh_phase = NAN,
            |g| g.phasing.planets[0].ring_mesh_phase = NAN,
            |g| g.phasing.planets[1].sun_mesh_lag = NAN,
            |g| g.phasing.planets[2].ring_mesh_lag = NAN,
            |g| g.phasing.rotational_excitation = NAN,
            |g| g.phasing.translational_excitation = NAN,
        ];
        for (i, poke) in pokes.iter().enumerate() {
            let mut bad = g.clone();
            poke(&mut bad);
            assert_eq!(
                (bad.is_finite(), serde_form_is_finite(&bad), walk_is_finite(&bad)),
                (false, false, false),
                "poke {i}"
            );
        }
    }
}
