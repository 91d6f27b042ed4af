//! EM clutches and brake: duty from the coupling modes (the paper's section 3.4), design of the
//! friction pack (uniform wear), magnet force and armature area, engagement energy and heat, wear
//! life, and selection from a catalogue.
//!
//! Duty. EM clutch 1 joins the steering motor to gear 1 (the ring) for power coupling; EM clutch
//! 2 joins it to gear 3 (the sun) for torque coupling; brake 1 holds the ring. The holding
//! torque of each is the largest the coupling stage puts through it. The engagement is taken at
//! its worst: clutch 1 engages while the ring stands (held until then) and the steering motor
//! runs at the speed of the power-coupling case, against the full holding torque; clutch 2 joins
//! a standing steering motor to the running sun path (no load torque); brake 1 stops the ring from
//! its fastest power-coupling speed. Each may be overridden in the design file.
//!
//! Pack. T = z μ F (r_o + r_i)/2 with F = 2π p r_i (r_o − r_i) (uniform wear), for the required
//! dynamic torque (duty × service factor), the pressure limited by the material's p_max and by
//! its p·v limit at the engagement's slip speed. The magnet pulls F (1 + spring share) with
//! F = B² A / (2 μ0) (Maxwell), which sets the armature area.
//!
//! Layout: the friction materials and the catalogue format re-exported from the ground floor
//! ([`crate::standards::friction_materials`], [`crate::standards::catalogues`]), [`friction`]
//! (the plate clutch relations), `duty` (the drivetrain devices' duty), [`pack`] (the
//! designer's search), [`engagement`] (slip, energy, heat, wear life), [`catalogue`] (size
//! choice), this file (the pack's figures and [`rate`], which every device runs), [`standalone`]
//! (clutch and brake designs and their service checks).

pub mod catalogue;
mod duty;
pub mod engagement;
pub mod friction;
pub mod pack;
pub mod standalone;

/// The catalogue format and the bundled catalogues live on the ground floor (`standards`).
pub use crate::standards::catalogues::{
    BRAKE_CATALOGUE_TOML, CLUTCH_CATALOGUE_TOML, Catalogue, CatalogueError, CatalogueSize, parse_catalogue,
};
/// The friction materials live on the ground floor (`standards`).
pub use crate::standards::friction_materials::{FRICTION_TOML, FrictionMaterial, friction_materials};
pub use catalogue::{CatalogueChoiceResult, NoSizeError, SizeLimit, SizeShortfall, choose};
pub use duty::{DutyEngagements, SimulatedEngagements, duty_engagements};
pub use engagement::{Engagement, allowed_wear_volume_mm3, wear_life_engagements};

use serde::Serialize;

use crate::check::Check;
use crate::design::device::PressureModel;
use crate::design::{Design, Device, DeviceSpec, PackKind};
use crate::gears::stage::GearSet;
use crate::units::{MM_PER_M, rpm_to_rad_s};
use crate::vehicle::coupling::CaseCoupling;

/// Permeability of vacuum, H/m.
pub const MU_0: f64 = 4.0e-7 * std::f64::consts::PI;
/// Density of steel plates, kg/m³.
pub const STEEL_DENSITY_KG_M3: f64 = 7850.0;

/// What a device must carry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Duty {
    /// Largest holding torque.
    pub static_torque_nm: f64,
    /// Torque while slipping at engagement.
    pub dynamic_torque_nm: f64,
    /// Load torque on the driven side during slip.
    pub load_torque_nm: f64,
    /// Slip speed at engagement.
    pub slip_speed_rpm: f64,
    /// Highest speed of the device.
    pub max_speed_rpm: f64,
    /// Inertia brought up to (or down from) speed, at the device shaft.
    pub driven_inertia_kgm2: f64,
    /// Where the figures come from.
    pub basis: String,
    /// The case that sets the holding torque.
    pub governing_load_case: Option<String>,
}

/// The friction pack designed for the duty.
#[derive(Debug, Clone, Serialize)]
pub struct PackDesign {
    /// Friction face outer diameter.
    pub outer_diameter_mm: f64,
    /// Friction face inner diameter.
    pub inner_diameter_mm: f64,
    /// z.
    pub friction_surfaces: u32,
    /// Discs in the pack.
    pub discs: u32,
    /// F.
    pub axial_force_n: f64,
    /// p_max at r_i (uniform wear).
    pub max_pressure_mpa: f64,
    /// Mean pressure F / A.
    pub mean_pressure_mpa: f64,
    /// Sliding speed at r_m at engagement.
    pub sliding_speed_m_s: f64,
    /// p_mean · v.
    pub pv_mpa_m_s: f64,
    /// Dynamic torque capacity z μ_d F r_m.
    pub dynamic_capacity_nm: f64,
    /// Static capacity z μ_s F r_m.
    pub static_capacity_nm: f64,
    /// Magnet force F (1 + spring share).
    pub magnet_force_n: f64,
    /// Armature pole area at the design flux density.
    pub armature_area_mm2: f64,
    /// Envelope diameter.
    pub envelope_diameter_mm: f64,
    /// Envelope length.
    pub envelope_length_mm: f64,
    /// How the envelope was estimated.
    pub envelope_basis: String,
    /// Whether the friction diameter meets `max_friction_diameter_mm`.
    pub fits_diameter: bool,
    /// Discs on the outer member (housing side).
    pub outer_discs: u32,
    /// Discs on the inner member (hub side).
    pub inner_discs: u32,
    /// The disc arrangement the surface count implies.
    pub arrangement: String,
    /// Pressure distribution of the capacities.
    pub pressure_model: PressureModel,
    /// Area added for grooves, %.
    pub groove_allowance_pct: f64,
    /// Net friction area of every surface (grooves taken off), mm².
    pub net_face_area_mm2: f64,
    /// Axial force at the material's p_max.
    pub force_at_max_pressure_n: f64,
    /// Dynamic capacity at the material's p_max.
    pub capacity_at_max_pressure_nm: f64,
    /// Every surface count the designer looked at, with why it was rejected or not chosen.
    pub alternatives: Vec<pack::Alternative>,
}

/// One check of a device: the crate's one [`Check`] type.
pub type DeviceCheck = Check;

/// One device's result.
#[derive(Debug, Clone, Serialize)]
pub struct DeviceResult {
    /// Which device.
    pub device: Device,
    /// Duty.
    pub duty: Duty,
    /// Service factor.
    pub service_factor: f64,
    /// Required dynamic rating (duty × service factor).
    pub required_dynamic_nm: f64,
    /// Required static rating.
    pub required_static_nm: f64,
    /// The pack, when one could be designed.
    pub design: Option<PackDesign>,
    /// The engagement, when the pack exists.
    pub engagement: Option<Engagement>,
    /// The catalogue size, when a catalogue is used and one fits.
    pub catalogue_choice: Option<CatalogueChoiceResult>,
    /// Every check.
    pub checks: Vec<DeviceCheck>,
    /// Whether every check holds.
    pub pass: bool,
    /// The paper's section 3.4 figures for comparison (torque, diameter, length).
    pub paper: (f64, f64, f64),
    /// The audit's verdict when a sweep reuses the result ([`reused`]):
    /// audited once, when made; not part of the output.
    #[serde(skip)]
    pub audit: crate::finite::Verdict,
    /// Which entry of a sweep's device store this result is a copy of (`give_back`); not
    /// part of the output.
    #[serde(skip)]
    pub(crate) lent: Lent,
}

// A reused device result is walked by the audit only when its verdict does not say finite
// (outside a sweep, or when it held a NaN or an infinity when it was made).
impl crate::finite::Finite for DeviceResult {
    fn is_finite(&self) -> bool {
        self.audit.finite() || self.numbers_finite()
    }
}

impl DeviceResult {
    /// Whether every number the result serialises is finite, without a walk through serde
    /// (issue 14: the serde walk was 7.9 k instructions of a ratio variant, whose devices are
    /// rated afresh: b18a5cd's measured drop). Every field of every part is named, so that a field added fails to
    /// compile until it is checked or said to hold no number (u32 counts and texts hold none).
    fn numbers_finite(&self) -> bool {
        let DeviceResult {
            device: _,
            duty,
            service_factor,
            required_dynamic_nm,
            required_static_nm,
            design,
            engagement,
            catalogue_choice,
            checks,
            pass: _,
            paper,
            audit: _,
            lent: _,
        } = self;
        let Duty {
            static_torque_nm,
            dynamic_torque_nm,
            load_torque_nm,
            slip_speed_rpm,
            max_speed_rpm,
            driven_inertia_kgm2,
            basis: _,
            governing_load_case: _,
        } = duty;
        let numbers = [
            *static_torque_nm,
            *dynamic_torque_nm,
            *load_torque_nm,
            *slip_speed_rpm,
            *max_speed_rpm,
            *driven_inertia_kgm2,
            *service_factor,
            *required_dynamic_nm,
            *required_static_nm,
            paper.0,
            paper.1,
            paper.2,
        ];
        numbers.iter().all(|v| v.is_finite())
            && design.as_ref().is_none_or(pack_finite)
            && engagement.as_ref().is_none_or(engagement_finite)
            && catalogue_choice.as_ref().is_none_or(catalogue_finite)
            && crate::finite::Finite::is_finite(checks)
    }
}

/// Whether every number of a pack design is finite (see [`DeviceResult::numbers_finite`]).
fn pack_finite(p: &PackDesign) -> bool {
    let PackDesign {
        outer_diameter_mm,
        inner_diameter_mm,
        friction_surfaces: _,
        discs: _,
        axial_force_n,
        max_pressure_mpa,
        mean_pressure_mpa,
        sliding_speed_m_s,
        pv_mpa_m_s,
        dynamic_capacity_nm,
        static_capacity_nm,
        magnet_force_n,
        armature_area_mm2,
        envelope_diameter_mm,
        envelope_length_mm,
        envelope_basis: _,
        fits_diameter: _,
        outer_discs: _,
        inner_discs: _,
        arrangement: _,
        pressure_model,
        groove_allowance_pct,
        net_face_area_mm2,
        force_at_max_pressure_n,
        capacity_at_max_pressure_nm,
        alternatives,
    } = p;
    // A choice of two, no number.
    let (PressureModel::UniformWear | PressureModel::UniformPressure) = pressure_model;
    [
        outer_diameter_mm,
        inner_diameter_mm,
        axial_force_n,
        max_pressure_mpa,
        mean_pressure_mpa,
        sliding_speed_m_s,
        pv_mpa_m_s,
        dynamic_capacity_nm,
        static_capacity_nm,
        magnet_force_n,
        armature_area_mm2,
        envelope_diameter_mm,
        envelope_length_mm,
        groove_allowance_pct,
        net_face_area_mm2,
        force_at_max_pressure_n,
        capacity_at_max_pressure_nm,
    ]
    .iter()
    .all(|v| v.is_finite())
        && alternatives.iter().all(|a| {
            let pack::Alternative {
                surfaces: _,
                outer_diameter_mm,
                inner_diameter_mm,
                feasible: _,
                chosen: _,
                reason: _,
            } = a;
            outer_diameter_mm.is_finite() && inner_diameter_mm.is_finite()
        })
}

/// Whether every number of an engagement is finite (see [`DeviceResult::numbers_finite`]).
fn engagement_finite(e: &engagement::Engagement) -> bool {
    let engagement::Engagement {
        slip_time_s,
        energy_j,
        temperature_rise_k,
        peak_temperature_c,
        energy_per_area_j_mm2,
        slip_power_w,
        permissible_slip_power_w,
        mean_power_w,
        permissible_power_w,
        wear_life_engagements,
        model: _,
    } = e;
    [
        slip_time_s,
        energy_j,
        temperature_rise_k,
        peak_temperature_c,
        energy_per_area_j_mm2,
        slip_power_w,
        permissible_slip_power_w,
        mean_power_w,
        permissible_power_w,
    ]
    .iter()
    .all(|v| v.is_finite())
        && wear_life_engagements.is_none_or(f64::is_finite)
}

/// Whether every number of a catalogue choice is finite (see [`DeviceResult::numbers_finite`]).
fn catalogue_finite(c: &catalogue::CatalogueChoiceResult) -> bool {
    let catalogue::CatalogueChoiceResult { source: _, size, smaller_failed: _, why: _ } = c;
    let crate::standards::catalogues::CatalogueSize {
        size: _,
        dynamic_torque_nm,
        static_torque_nm,
        outer_diameter_mm,
        length_mm,
        max_speed_rpm,
        inertia_kgm2,
        energy_per_engagement_j,
        energy_per_hour_j,
    } = size;
    [
        dynamic_torque_nm,
        static_torque_nm,
        outer_diameter_mm,
        length_mm,
        max_speed_rpm,
        inertia_kgm2,
        energy_per_engagement_j,
        energy_per_hour_j,
    ]
    .iter()
    .all(|v| v.is_finite())
}

/// Results for the three devices.
#[derive(Debug, Clone, Serialize)]
pub struct DeviceResults {
    /// EM clutch 1.
    #[serde(serialize_with = "crate::finite::audited")]
    pub clutch_1: DeviceResult,
    /// EM clutch 2.
    #[serde(serialize_with = "crate::finite::audited")]
    pub clutch_2: DeviceResult,
    /// Brake 1.
    #[serde(serialize_with = "crate::finite::audited")]
    pub brake_1: DeviceResult,
}

/// Records a device check; its name, an explanatory text, is skipped in a quiet run as its
/// detail is (`crate::detail!`; `Check::within` drops a quiet check's name anyway).
fn check(checks: &mut Vec<DeviceCheck>, name: &str, pass: bool, detail: String) {
    let name = if crate::quiet() { String::new() } else { name.to_string() };
    checks.push(DeviceCheck { name, pass, detail });
}

/// Designs the pack for the required dynamic and static ratings (N·m), or checks the design's
/// given pack: the pressure it needs for those torques. The search over surface counts and its
/// rejected alternatives are in [`pack`].
pub fn design_pack(spec: &DeviceSpec, torque_nm: f64, slip_rpm: f64) -> Result<PackDesign, pack::PackError> {
    design_pack_for(spec, torque_nm, torque_nm, slip_rpm)
}

/// [`design_pack`] with a static requirement of its own.
pub fn design_pack_for(
    spec: &DeviceSpec,
    dynamic_nm: f64,
    static_nm: f64,
    slip_rpm: f64,
) -> Result<PackDesign, pack::PackError> {
    let omega = rpm_to_rad_s(slip_rpm);
    let o = &spec.pack;
    if let Some((d_o, d_i, z)) = spec.fixed_pack {
        let f = pack::Face {
            outer_diameter_mm: d_o,
            inner_diameter_mm: d_i,
            surfaces: z,
            pressure_mpa: given_pressure(spec, dynamic_nm, static_nm, d_o, d_i, z),
        };
        return Ok(pack_from(spec, &f, omega, "given by the design", Vec::new()));
    }
    let req = request(spec, o, dynamic_nm, static_nm, omega);
    let volume = |f: &pack::Face| {
        let e = envelope(spec, f);
        e.diameter_mm.powi(2) * e.length_mm
    };
    pack::design(&req, &volume)
        .map(|s| pack_from(spec, &s.face, omega, &crate::detail!("designed ({})", s.method), s.alternatives))
}

fn request<'a>(
    spec: &'a DeviceSpec,
    o: &'a crate::design::device::PackOptions,
    dynamic_nm: f64,
    static_nm: f64,
    omega: f64,
) -> pack::PackRequest<'a> {
    let m = &spec.friction_material;
    pack::PackRequest {
        dynamic_torque_nm: dynamic_nm,
        static_torque_nm: static_nm,
        mu_dynamic: m.mu_dynamic,
        mu_static: m.mu_static,
        max_pressure_mpa: m.max_pressure_mpa,
        pv_limit_mpa_m_s: m.pv_limit_mpa_m_s,
        slip_power_limit_w_mm2: m.slip_power_per_area_w_mm2,
        slip_rad_s: omega,
        inner_outer_ratio: spec.inner_outer_ratio,
        max_outer_diameter_mm: spec.max_friction_diameter_mm,
        max_surfaces: spec.max_surfaces,
        single_disc: spec.kind == PackKind::DrySingleFace,
        options: o,
    }
}

/// The peak pressure a given pack needs for both torques: T = z μ F r_f.
fn given_pressure(spec: &DeviceSpec, dynamic_nm: f64, static_nm: f64, d_o: f64, d_i: f64, z: u32) -> f64 {
    let m = &spec.friction_material;
    let o = &spec.pack;
    let (r_o, r_i) = (0.5 * d_o, 0.5 * d_i);
    let t_nmm = dynamic_nm.max(static_nm * m.mu_dynamic / m.mu_static) * MM_PER_M;
    let f = t_nmm / (f64::from(z) * m.mu_dynamic * pack::friction_radius_mm(o.pressure_model, r_o, r_i));
    f / pack::force_per_pressure(o.pressure_model, pack::net_share(o), r_o, r_i)
}

/// A face's axial force, magnet force and pole area, disc count and envelope: the part of
/// [`pack_from`] the designer's volume needs (issue 14: the search built a whole pack, its
/// texts included, for each face it weighed, about 30 a device).
struct Envelope {
    net: f64,
    force_n: f64,
    magnet_force_n: f64,
    armature_area_mm2: f64,
    single: bool,
    discs: u32,
    diameter_mm: f64,
    length_mm: f64,
}

fn envelope(spec: &DeviceSpec, face: &pack::Face) -> Envelope {
    let o = &spec.pack;
    let (r_o, r_i, z, p) =
        (0.5 * face.outer_diameter_mm, 0.5 * face.inner_diameter_mm, face.surfaces, face.pressure_mpa);
    let net = pack::net_share(o);
    let f = net
        * match o.pressure_model {
            PressureModel::UniformWear => friction::uniform_wear_force_n(p, r_i, r_o),
            PressureModel::UniformPressure => friction::uniform_pressure_force_n(p, r_i, r_o),
        };
    let f_mag = f * (1.0 + spec.spring_force_fraction);
    let area = 2.0 * MU_0 * f_mag / spec.flux_density_t.powi(2) * crate::units::MM2_PER_M2; // F = B² A/(2 μ0), A in mm²
    let single = spec.kind == PackKind::DrySingleFace;
    let discs = if single { 1 } else { z + 1 };
    let od = 2.0 * r_o;
    let env_d = (od * od + 4.0 * area / std::f64::consts::PI).sqrt() + 2.0 * spec.housing_wall_mm;
    let env_l = f64::from(discs) * spec.plate_thickness_mm
        + spec.armature_thickness_mm
        + spec.coil_length_mm
        + 2.0 * spec.housing_wall_mm;
    Envelope {
        net,
        force_n: f,
        magnet_force_n: f_mag,
        armature_area_mm2: area,
        single,
        discs,
        diameter_mm: env_d,
        length_mm: env_l,
    }
}

fn pack_from(
    spec: &DeviceSpec,
    face: &pack::Face,
    omega: f64,
    origin: &str,
    alternatives: Vec<pack::Alternative>,
) -> PackDesign {
    let m = &spec.friction_material;
    let o = &spec.pack;
    let (r_o, r_i, z, p) =
        (0.5 * face.outer_diameter_mm, 0.5 * face.inner_diameter_mm, face.surfaces, face.pressure_mpa);
    let Envelope {
        net,
        force_n: f,
        magnet_force_n: f_mag,
        armature_area_mm2: area,
        single,
        discs,
        diameter_mm: env_d,
        length_mm: env_l,
    } = envelope(spec, face);
    let area_face = net * std::f64::consts::PI * (r_o * r_o - r_i * r_i);
    let p_mean = f / area_face;
    let v = omega * 0.5 * (r_o + r_i) / MM_PER_M;
    let (outer_discs, inner_discs, arrangement) = pack::arrangement(z, single);
    let od = 2.0 * r_o;
    let torque = |mu: f64, force: f64| match o.pressure_model {
        PressureModel::UniformWear => friction::uniform_wear_torque_nmm(mu, force, r_i, r_o, z),
        PressureModel::UniformPressure => friction::uniform_pressure_torque_nmm(mu, force, r_i, r_o, z),
    } / MM_PER_M;
    let f_pmax = f / p * m.max_pressure_mpa;
    PackDesign {
        outer_diameter_mm: od,
        inner_diameter_mm: 2.0 * r_i,
        friction_surfaces: z,
        discs,
        axial_force_n: f,
        max_pressure_mpa: p,
        mean_pressure_mpa: p_mean,
        sliding_speed_m_s: v,
        pv_mpa_m_s: p_mean * v,
        dynamic_capacity_nm: torque(m.mu_dynamic, f),
        static_capacity_nm: torque(m.mu_static, f),
        magnet_force_n: f_mag,
        armature_area_mm2: area,
        envelope_diameter_mm: env_d,
        envelope_length_mm: env_l,
        envelope_basis: crate::detail!(
            "pack {origin}; magnet pole area as an annulus outside the friction face, {} mm walls; length: {} discs of {} mm, armature {} mm, coil {} mm, walls",
            spec.housing_wall_mm,
            discs,
            spec.plate_thickness_mm,
            spec.armature_thickness_mm,
            spec.coil_length_mm
        ),
        fits_diameter: spec.max_friction_diameter_mm.is_none_or(|max| od <= max + 1e-9),
        outer_discs,
        inner_discs,
        arrangement,
        pressure_model: o.pressure_model,
        groove_allowance_pct: o.groove_allowance_pct,
        net_face_area_mm2: area_face * f64::from(z),
        force_at_max_pressure_n: f_pmax,
        capacity_at_max_pressure_nm: torque(m.mu_dynamic, f_pmax),
        alternatives,
    }
}

fn device(
    d: &Design,
    spec: &DeviceSpec,
    couplings: &[CaseCoupling],
    g: Option<&GearSet>,
    paper: (f64, f64, f64),
) -> DeviceResult {
    reused(spec, duty::duty(d, spec, couplings, g), paper)
}

/// What [`rate`] reads: the device's settings, its duty and the paper's figures,
/// and whether its texts are written ([`crate::quiet()`]).
type DeviceKey = (bool, crate::design::DeviceSpec, Duty, (f64, f64, f64));

/// A sweep worker's device results by their inputs ([`DeviceKey`]), and the results it lent
/// to a variant and got back (issue 14: a variant of a sweep that keeps the devices' inputs
/// cloned three results from the store, 12 k instructions, and dropped them at its end).
///
/// A result handed out carries the number of its entry ([`DeviceResult::lent`]); given back
/// unchanged after the variant ([`give_back`]), it is handed out again, moved instead of
/// cloned, the next time its entry is asked for. The key decides every hit; the number only
/// says which entry's copy a given-back result is. An entry is kept the second time its inputs
/// come (`SeenOnce`): a sweep whose every variant moves the duty (a ratio sweep) clones
/// nothing into the store.
struct DeviceStore {
    /// Key, result, entry number; at most [`DeviceStore::CAPACITY`].
    entries: std::collections::VecDeque<(DeviceKey, DeviceResult, u64)>,
    /// Results given back, by entry number; only of entries still kept.
    back: Vec<DeviceResult>,
    seen: crate::rating::reuse::SeenOnce,
}

impl DeviceStore {
    const CAPACITY: usize = 6;

    const fn new() -> Self {
        DeviceStore {
            entries: std::collections::VecDeque::new(),
            back: Vec::new(),
            seen: crate::rating::reuse::SeenOnce::new(),
        }
    }

    /// The result of the entry whose key `matches`: its given-back copy moved out, else a
    /// clone; None when no entry matches.
    fn take(&mut self, matches: impl Fn(&DeviceKey) -> bool) -> Option<DeviceResult> {
        let (_, kept, id) = self.entries.iter().find(|(k, _, _)| matches(k))?;
        match self.back.iter().position(|r| r.lent.0 == *id) {
            Some(at) => Some(self.back.swap_remove(at)),
            None => Some(kept.clone()),
        }
    }

    /// Keeps `r` under `key` (the oldest entry and its given-back copy dropped when full),
    /// and returns it numbered as the entry's.
    fn keep(&mut self, key: DeviceKey, mut r: DeviceResult) -> DeviceResult {
        if self.entries.len() >= Self::CAPACITY
            && let Some((_, _, old)) = self.entries.pop_front()
        {
            self.back.retain(|b| b.lent.0 != old);
        }
        r.lent = Lent(NEXT_ENTRY.fetch_add(1, std::sync::atomic::Ordering::Relaxed));
        self.entries.push_back((key, r.clone(), r.lent.0));
        r
    }

    /// Takes back `r`, a result this store handed out, unchanged, when its entry is still
    /// kept and holds no given-back copy; anything else is dropped.
    fn give_back(&mut self, r: DeviceResult) {
        let id = r.lent.0;
        if id != 0 && self.entries.iter().any(|(_, _, e)| *e == id) && self.back.iter().all(|b| b.lent.0 != id) {
            self.back.push(r);
        }
    }
}

/// Which entry of the sweep's device store a result is a copy of (0: none); not part of the
/// output.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Lent(u64);

/// The next entry's number, shared by every thread and never reset (from 1: 0 is "not lent"):
/// a number per store and reset by `clear_reuse` let a result lent before a clear, or by
/// another thread's store, be given back as the copy of another entry that drew the same
/// number, and handed out for that entry's inputs (review-16 F2).
static NEXT_ENTRY: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

thread_local! {
    static DEVICES: std::cell::RefCell<DeviceStore> = const { std::cell::RefCell::new(DeviceStore::new()) };
}

/// A fingerprint of a device's inputs: equal inputs have equal fingerprints. It only decides
/// whether a result is kept, never whether one is taken.
fn device_fingerprint(quiet: bool, spec: &DeviceSpec, duty: &Duty, paper: [u64; 3]) -> u64 {
    let numbers = [
        duty.static_torque_nm,
        duty.dynamic_torque_nm,
        duty.load_torque_nm,
        duty.slip_speed_rpm,
        duty.max_speed_rpm,
        duty.driven_inertia_kgm2,
        spec.service_factor,
    ];
    let h = numbers.iter().fold(u64::from(quiet) ^ (spec.device as u64) << 3, |h, x| h.rotate_left(11) ^ x.to_bits());
    paper.iter().fold(h, |h, p| h.rotate_left(7) ^ p)
}

/// [`rate`] (the pack designed for the duty, its engagement and catalogue
/// choice), reused in a sweep when the device's settings and duty are those of an earlier
/// variant (a sweep of the rating, the materials or the load cases' hours changes neither);
/// audited once, when made. A result reused is lent (`give_back`).
pub fn reused(spec: &crate::design::DeviceSpec, duty: Duty, paper: (f64, f64, f64)) -> DeviceResult {
    if !crate::rating::reuse::on() {
        return rate(spec, duty, paper);
    }
    let quiet = crate::quiet();
    let paper_bits = paper_bits(paper);
    let matches =
        |(q, s, d, p): &DeviceKey| *q == quiet && paper_bits == self::paper_bits(*p) && *d == duty && s == spec;
    if let Some(r) = DEVICES.with_borrow_mut(|s| s.take(matches)) {
        return r;
    }
    let print = device_fingerprint(quiet, spec, &duty, paper_bits);
    let seen = DEVICES.with_borrow_mut(|s| s.seen.again(print));
    let mut r = rate(spec, duty.clone(), paper);
    r.audit = crate::finite::Verdict::from_finite(r.numbers_finite());
    if !seen {
        return r;
    }
    DEVICES.with_borrow_mut(|s| s.keep((quiet, spec.clone(), duty, paper), r))
}

/// Gives a sweep variant's device results back to this thread's store when done with them,
/// unchanged: a result the store lent is moved out again for the next variant that asks for
/// its inputs ([`DeviceStore`]); the rest are dropped.
pub(crate) fn give_back(r: DeviceResults) {
    if !crate::rating::reuse::on() {
        return;
    }
    DEVICES.with_borrow_mut(|s| {
        for d in [r.clutch_1, r.clutch_2, r.brake_1] {
            s.give_back(d);
        }
    });
}

/// The paper's figures as bits (equal figures, equal bits; the figures are constants).
fn paper_bits(p: (f64, f64, f64)) -> [u64; 3] {
    [p.0.to_bits(), p.1.to_bits(), p.2.to_bits()]
}

/// Forgets this thread's reused device results (after a panic in a sweep's worker).
pub fn clear_reuse() {
    DEVICES.with_borrow_mut(|s| *s = DeviceStore::new());
}

/// Sizes and checks one device for its duty: the pack (see [`pack`]), pressure, p·v, sliding
/// speed, static capacity, the engagement (temperature, energy, slip and mean power), the
/// envelope limits when given, and the catalogue choice. The drivetrain and the stand-alone
/// designs both run it.
pub fn rate(spec: &DeviceSpec, duty: Duty, paper: (f64, f64, f64)) -> DeviceResult {
    let sf = spec.service_factor;
    let req_dyn = duty.dynamic_torque_nm * sf;
    let req_static = duty.static_torque_nm * sf;
    let mut checks = Vec::with_capacity(16);
    let (design, eng) = if duty.static_torque_nm <= 0.0 {
        check(&mut checks, "duty", true, "the device never carries torque in these load cases".into());
        (None, None)
    } else {
        match design_pack_for(spec, req_dyn, req_static, duty.slip_speed_rpm) {
            Err(e) => {
                check(&mut checks, "pack", false, crate::detail!("{e}"));
                (None, None)
            }
            Ok(p) => {
                pack_checks(spec, &p, req_static, &mut checks);
                let e = engagement::engagement(spec, &duty, &p);
                match &e {
                    None => check(
                        &mut checks,
                        "engagement",
                        false,
                        crate::detail!(
                            "dynamic capacity {:.1} N·m does not exceed the load torque {:.1} N·m",
                            p.dynamic_capacity_nm,
                            duty.load_torque_nm
                        ),
                    ),
                    Some(e) => engagement_checks(spec, e, &mut checks),
                }
                (Some(p), e)
            }
        }
    };
    let catalogue_choice = catalogue_checked(spec, &duty, (req_dyn, req_static), eng.as_ref(), &mut checks);
    let pass = checks.iter().all(|c| c.pass);
    DeviceResult {
        device: spec.device,
        duty,
        service_factor: sf,
        required_dynamic_nm: req_dyn,
        required_static_nm: req_static,
        design,
        engagement: eng,
        catalogue_choice,
        checks,
        pass,
        paper,
        audit: crate::finite::Verdict::default(),
        lent: Lent::default(),
    }
}

/// The checks of a designed pack: its friction diameter, pressure, p·v, sliding speed, static
/// capacity and envelope against the friction material's and the design's limits.
fn pack_checks(spec: &DeviceSpec, p: &PackDesign, req_static: f64, checks: &mut Vec<DeviceCheck>) {
    let m = &spec.friction_material;
    if let Some(max) = spec.max_friction_diameter_mm {
        check(
            checks,
            "friction diameter",
            p.fits_diameter,
            crate::detail!(
                "d_o = {:.1} mm with {} surfaces (max {max} mm, up to {} surfaces)",
                p.outer_diameter_mm,
                p.friction_surfaces,
                spec.max_surfaces
            ),
        );
    }
    check(
        checks,
        "pressure",
        p.max_pressure_mpa <= m.max_pressure_mpa * (1.0 + 1e-9),
        crate::detail!("p = {:.3} N/mm² (max {} for {})", p.max_pressure_mpa, m.max_pressure_mpa, m.name),
    );
    check(
        checks,
        "p·v at engagement",
        p.pv_mpa_m_s <= m.pv_limit_mpa_m_s * (1.0 + 1e-6),
        crate::detail!("{:.3} N/mm²·m/s (max {})", p.pv_mpa_m_s, m.pv_limit_mpa_m_s),
    );
    check(
        checks,
        "sliding speed",
        p.sliding_speed_m_s <= m.max_sliding_speed_m_s,
        crate::detail!("{:.2} m/s (max {})", p.sliding_speed_m_s, m.max_sliding_speed_m_s),
    );
    check(
        checks,
        "static capacity",
        p.static_capacity_nm >= req_static * (1.0 - 1e-9),
        crate::detail!("{:.1} N·m >= {req_static:.1} N·m", p.static_capacity_nm),
    );
    if let Some(max) = spec.pack.max_envelope_diameter_mm {
        check(
            checks,
            "envelope diameter",
            p.envelope_diameter_mm <= max,
            crate::detail!("Φ {:.1} mm (max {max} mm)", p.envelope_diameter_mm),
        );
    }
    if let Some(max) = spec.pack.max_envelope_length_mm {
        check(
            checks,
            "envelope length",
            p.envelope_length_mm <= max,
            crate::detail!("L {:.1} mm (max {max} mm)", p.envelope_length_mm),
        );
    }
}

/// The checks of one engagement: temperature, energy per area, slip power and mean friction
/// power against the friction material's limits.
fn engagement_checks(spec: &DeviceSpec, e: &Engagement, checks: &mut Vec<DeviceCheck>) {
    let m = &spec.friction_material;
    check(
        checks,
        "temperature",
        e.peak_temperature_c <= m.max_temperature_c,
        crate::detail!(
            "{:.1} °C after one engagement (+{:.1} K; max {} °C)",
            e.peak_temperature_c,
            e.temperature_rise_k,
            m.max_temperature_c
        ),
    );
    check(
        checks,
        "energy per engagement",
        e.energy_per_area_j_mm2 <= m.energy_per_area_j_mm2,
        crate::detail!("{:.4} J/mm² (max {})", e.energy_per_area_j_mm2, m.energy_per_area_j_mm2),
    );
    check(
        checks,
        "slip power",
        e.slip_power_w <= e.permissible_slip_power_w * (1.0 + 1e-9),
        crate::detail!("{:.0} W at the start of slip (max {:.0} W)", e.slip_power_w, e.permissible_slip_power_w),
    );
    check(
        checks,
        "mean friction power",
        e.mean_power_w <= e.permissible_power_w,
        crate::detail!(
            "{:.1} W at {} per hour (max {:.1} W)",
            e.mean_power_w,
            spec.engagements_per_hour,
            e.permissible_power_w
        ),
    );
}

/// The catalogue size for the requirements (dynamic, static N·m), with its check, when the
/// design names a catalogue and the device carries torque.
fn catalogue_checked(
    spec: &DeviceSpec,
    duty: &Duty,
    (req_dyn, req_static): (f64, f64),
    eng: Option<&Engagement>,
    checks: &mut Vec<DeviceCheck>,
) -> Option<CatalogueChoiceResult> {
    catalogue::catalogue_for(spec).and_then(|cat| {
        if duty.static_torque_nm <= 0.0 {
            return None;
        }
        // The catalogue size slips with its own rated torque; the pack's energy is a close
        // estimate of its engagement energy.
        let w = eng.map_or(0.0, |e| e.energy_j);
        match choose(cat, req_dyn, req_static, duty.max_speed_rpm, w, spec.engagements_per_hour) {
            Ok(c) => {
                check(checks, "catalogue", true, crate::detail!("{} ({})", c.size.size, cat.source));
                Some(c)
            }
            Err(e) => {
                check(checks, "catalogue", false, crate::detail!("{e}"));
                None
            }
        }
    })
}

/// The paper's section 3.4: torques and envelopes (Φ × length).
pub const PAPER_CLUTCH_1: (f64, f64, f64) = (150.0, 90.0, 100.0);
/// EM clutch 2.
pub const PAPER_CLUTCH_2: (f64, f64, f64) = (130.0, 90.0, 100.0);
/// Brake 1.
pub const PAPER_BRAKE_1: (f64, f64, f64) = (1500.0, 310.0, 55.0);

/// Sizes the three devices.
pub(crate) fn size_devices(d: &Design, couplings: &[CaseCoupling], g: Option<&GearSet>) -> DeviceResults {
    DeviceResults {
        clutch_1: device(d, &d.clutch_1, couplings, g, PAPER_CLUTCH_1),
        clutch_2: device(d, &d.clutch_2, couplings, g, PAPER_CLUTCH_2),
        brake_1: device(d, &d.brake_1, couplings, g, PAPER_BRAKE_1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_device_result_is_reused_for_its_settings_and_duty_and_for_nothing_else() {
        use crate::rating::reuse::within;
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        let d = crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        let duty = crate::analyse(d.clone()).device_results.clutch_1.duty;
        let spec = &d.clutch_1;
        let json = |r: &DeviceResult| serde_json::to_string(r).unwrap();
        let fresh = json(&crate::with_quiet(|| rate(spec, duty.clone(), PAPER_CLUTCH_1)));
        // A field of each part of the key changed: the settings, the duty, the texts.
        let mut wider = spec.clone();
        wider.service_factor = 1.75;
        let fresh_wider = json(&crate::with_quiet(|| rate(&wider, duty.clone(), PAPER_CLUTCH_1)));
        let mut heavier = duty.clone();
        heavier.dynamic_torque_nm *= 1.1;
        let fresh_heavier = json(&crate::with_quiet(|| rate(spec, heavier.clone(), PAPER_CLUTCH_1)));
        let loud = json(&rate(spec, duty.clone(), PAPER_CLUTCH_1));
        assert!(fresh != fresh_wider && fresh != fresh_heavier && fresh != loud);
        let kept = || DEVICES.with_borrow(|s| s.entries.len());
        let quiet = |spec: &DeviceSpec, duty: &Duty| crate::with_quiet(|| reused(spec, duty.clone(), PAPER_CLUTCH_1));
        within(|| {
            clear_reuse();
            let first = quiet(spec, &duty);
            assert_eq!(kept(), 0, "inputs seen once are not kept");
            let again = quiet(spec, &duty);
            assert_eq!(kept(), 1, "kept the second time");
            let third = quiet(spec, &duty);
            assert_eq!(kept(), 1, "the same inputs: the same entry");
            for r in [&first, &again, &third] {
                assert_eq!(json(r), fresh);
            }
            assert!(third.audit.finite(), "audited when made");
            // Each change of the key misses: computed afresh, and kept on its second sighting.
            for _ in 0..2 {
                assert_eq!(json(&quiet(&wider, &duty)), fresh_wider);
                assert_eq!(json(&quiet(spec, &heavier)), fresh_heavier);
            }
            assert_eq!(kept(), 3);
            // Not quiet: the texts are written, so not the quiet run's result.
            assert_eq!(json(&reused(spec, duty.clone(), PAPER_CLUTCH_1)), loud);
            assert_eq!(json(&reused(spec, duty.clone(), PAPER_CLUTCH_1)), loud);
            assert_eq!(kept(), 4);
            clear_reuse();
        });
    }

    #[test]
    fn a_device_result_given_back_goes_to_its_own_inputs_only() {
        use crate::rating::reuse::within;
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        let d = crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        let devices = crate::analyse(d.clone()).device_results;
        let duty = devices.clutch_1.duty.clone();
        let spec = &d.clutch_1;
        let json = |r: &DeviceResult| serde_json::to_string(r).unwrap();
        let mut wider = spec.clone();
        wider.service_factor = 1.75;
        let (fresh, fresh_wider) = crate::with_quiet(|| {
            (json(&rate(spec, duty.clone(), PAPER_CLUTCH_1)), json(&rate(&wider, duty.clone(), PAPER_CLUTCH_1)))
        });
        assert_ne!(fresh, fresh_wider);
        let back = || DEVICES.with_borrow(|s| s.back.len());
        within(|| {
            clear_reuse();
            let get = |s: &DeviceSpec| crate::with_quiet(|| reused(s, duty.clone(), PAPER_CLUTCH_1));
            for _ in 0..2 {
                get(spec);
                get(&wider);
            }
            let others = |r: DeviceResult| DeviceResults {
                clutch_1: r,
                clutch_2: devices.clutch_2.clone(),
                brake_1: devices.brake_1.clone(),
            };
            // Both kept; both lent and given back, the wider one first; then asked for in
            // either order: each goes to the variant that asks for its own inputs, moved out of
            // the store (a pick by position, first or last, fails one of the orders).
            for wider_first in [false, true] {
                let (a, b) = (get(spec), get(&wider));
                give_back(others(b));
                give_back(others(a));
                assert_eq!(back(), 2, "the two lent results back; the others were not lent");
                let (x, y) = if wider_first {
                    let y = json(&get(&wider));
                    (json(&get(spec)), y)
                } else {
                    (json(&get(spec)), json(&get(&wider)))
                };
                assert_eq!((x, y), (fresh.clone(), fresh_wider.clone()));
                assert_eq!(back(), 0);
            }
            // A result not given back is cloned from its entry.
            assert_eq!(json(&get(spec)), fresh);
            // A result given back twice is kept once.
            let a = get(spec);
            give_back(others(a.clone()));
            give_back(others(a));
            assert_eq!(back(), 1);
            clear_reuse();
            // A result lent before the store was cleared is not taken back as the copy of an
            // entry made after: with entry numbers per store, reset by the clear, the wider
            // spec's new entry drew the number the old result carries, and its inputs were
            // then handed the other spec's result (review-16 F2).
            get(spec);
            let stale = get(spec);
            assert_ne!(stale.lent, Lent::default(), "kept the second time, so lent");
            clear_reuse();
            for _ in 0..2 {
                get(&wider);
            }
            give_back(others(stale));
            assert_eq!(back(), 0, "a result of an entry no longer kept is dropped");
            assert_eq!(json(&get(&wider)), fresh_wider);
            clear_reuse();
        });
        // Outside a sweep nothing is kept.
        give_back(devices);
        assert_eq!(back(), 0);
    }

    #[test]
    fn a_device_result_s_own_finiteness_check_is_the_serde_walk_s() {
        // numbers_finite replaces the audit's serde walk of a device result: on the bundled
        // drivetrains' results both say finite, and with a NaN put in any one number that the
        // result serialises both say not (each part present in some result: the pack, its
        // alternatives, the engagement and its wear life, a catalogue choice).
        type Poke = fn(&mut DeviceResult) -> bool;
        let pokes: &[Poke] = &[
            |r| std::mem::replace(&mut r.duty.static_torque_nm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.duty.dynamic_torque_nm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.duty.load_torque_nm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.duty.slip_speed_rpm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.duty.max_speed_rpm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.duty.driven_inertia_kgm2, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.service_factor, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.required_dynamic_nm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.required_static_nm, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.paper.0, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.paper.1, f64::NAN).is_finite(),
            |r| std::mem::replace(&mut r.paper.2, f64::INFINITY).is_finite(),
        ];
        let pack: &[fn(&mut PackDesign) -> &mut f64] = &[
            |p| &mut p.outer_diameter_mm,
            |p| &mut p.inner_diameter_mm,
            |p| &mut p.axial_force_n,
            |p| &mut p.max_pressure_mpa,
            |p| &mut p.mean_pressure_mpa,
            |p| &mut p.sliding_speed_m_s,
            |p| &mut p.pv_mpa_m_s,
            |p| &mut p.dynamic_capacity_nm,
            |p| &mut p.static_capacity_nm,
            |p| &mut p.magnet_force_n,
            |p| &mut p.armature_area_mm2,
            |p| &mut p.envelope_diameter_mm,
            |p| &mut p.envelope_length_mm,
            |p| &mut p.groove_allowance_pct,
            |p| &mut p.net_face_area_mm2,
            |p| &mut p.force_at_max_pressure_n,
            |p| &mut p.capacity_at_max_pressure_nm,
            |p| &mut p.alternatives[0].outer_diameter_mm,
            |p| &mut p.alternatives[0].inner_diameter_mm,
        ];
        let engagement: &[fn(&mut engagement::Engagement) -> &mut f64] = &[
            |e| &mut e.slip_time_s,
            |e| &mut e.energy_j,
            |e| &mut e.temperature_rise_k,
            |e| &mut e.peak_temperature_c,
            |e| &mut e.energy_per_area_j_mm2,
            |e| &mut e.slip_power_w,
            |e| &mut e.permissible_slip_power_w,
            |e| &mut e.mean_power_w,
            |e| &mut e.permissible_power_w,
        ];
        let size: &[fn(&mut crate::standards::catalogues::CatalogueSize) -> &mut f64] = &[
            |s| &mut s.dynamic_torque_nm,
            |s| &mut s.static_torque_nm,
            |s| &mut s.outer_diameter_mm,
            |s| &mut s.length_mm,
            |s| &mut s.max_speed_rpm,
            |s| &mut s.inertia_kgm2,
            |s| &mut s.energy_per_engagement_j,
            |s| &mut s.energy_per_hour_j,
        ];
        let both = |r: &DeviceResult| (r.numbers_finite(), crate::finite::walk_is_finite(r));
        let mut seen = [0usize; 5];
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let Ok(d) = crate::design::parse(path.to_str().unwrap(), &text) else { continue };
            let results = crate::analyse(d).device_results;
            for r in [results.clutch_1, results.clutch_2, results.brake_1] {
                assert_eq!(both(&r), (true, true), "{}", path.display());
                for poke in pokes {
                    let mut bad = r.clone();
                    assert!(poke(&mut bad));
                    assert_eq!(both(&bad), (false, false));
                }
                if let Some(p) = &r.design {
                    seen[0] += 1;
                    seen[1] += usize::from(!p.alternatives.is_empty());
                    for field in pack.iter().take(if p.alternatives.is_empty() { 17 } else { pack.len() }) {
                        let mut bad = r.clone();
                        *field(bad.design.as_mut().unwrap()) = f64::NAN;
                        assert_eq!(both(&bad), (false, false));
                    }
                }
                if let Some(e) = &r.engagement {
                    seen[2] += 1;
                    for field in engagement {
                        let mut bad = r.clone();
                        *field(bad.engagement.as_mut().unwrap()) = f64::NAN;
                        assert_eq!(both(&bad), (false, false));
                    }
                    if e.wear_life_engagements.is_some() {
                        seen[3] += 1;
                        let mut bad = r.clone();
                        bad.engagement.as_mut().unwrap().wear_life_engagements = Some(f64::INFINITY);
                        assert_eq!(both(&bad), (false, false));
                    }
                }
                if r.catalogue_choice.is_some() {
                    seen[4] += 1;
                    for field in size {
                        let mut bad = r.clone();
                        *field(&mut bad.catalogue_choice.as_mut().unwrap().size) = f64::NAN;
                        assert_eq!(both(&bad), (false, false));
                    }
                }
            }
        }
        assert!(seen.iter().all(|n| *n > 0), "{seen:?}");
    }

    #[test]
    fn a_device_result_outside_a_sweep_is_computed() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
        let d = crate::design::parse("designs/ngw.toml", &std::fs::read_to_string(path).unwrap()).unwrap();
        let duty = crate::analyse(d.clone()).device_results.clutch_1.duty;
        let spec = &d.clutch_1;
        // Outside a sweep: computed, and not audited.
        assert!(!reused(spec, duty, PAPER_CLUTCH_1).audit.finite());
    }

    #[test]
    fn catalogue_errors_are_typed() {
        assert_eq!(
            parse_catalogue("source = \"x\"\nkind = \"em_brake\"\nsize = []\n").unwrap_err(),
            CatalogueError::Empty
        );
        let bad = "source = \"x\"\nkind = \"em_brake\"\n[[size]]\nsize = \"S\"\ndynamic_torque_nm = 0.0\nstatic_torque_nm = 1.0\nouter_diameter_mm = 1.0\nlength_mm = 1.0\nmax_speed_rpm = 1.0\ninertia_kgm2 = 0.0\nenergy_per_engagement_j = 1.0\nenergy_per_hour_j = 1.0\n";
        let e = parse_catalogue(bad).unwrap_err();
        assert!(matches!(e, CatalogueError::BadRatings(_)));
        assert_eq!(e.to_string(), "size \"S\": dynamic_torque_nm = 0: allowed a finite number > 0");
        // Every problem at once, each by its key and value; a zero inertia is allowed, a
        // non-finite one is not (build.rs writes the bundled rows as Rust, where NaN is no
        // literal).
        let worse =
            bad.replace("inertia_kgm2 = 0.0", "inertia_kgm2 = nan").replace("length_mm = 1.0", "length_mm = -inf");
        assert_eq!(
            parse_catalogue(&worse).unwrap_err().to_string(),
            "size \"S\": dynamic_torque_nm = 0: allowed a finite number > 0\n\
             size \"S\": length_mm = -inf: allowed a finite number > 0\n\
             size \"S\": inertia_kgm2 = nan: allowed a finite number >= 0"
        );
        assert!(matches!(parse_catalogue("nonsense"), Err(CatalogueError::Format(_))));
    }

    #[test]
    fn bundled_files_parse() {
        assert_eq!(friction_materials().len(), 4);
        for text in [CLUTCH_CATALOGUE_TOML, BRAKE_CATALOGUE_TOML] {
            let c = parse_catalogue(text).unwrap();
            // Sizes rise in torque and diameter together.
            let mut s = c.size.clone();
            s.sort_by(|a, b| a.dynamic_torque_nm.total_cmp(&b.dynamic_torque_nm));
            assert!(s.windows(2).all(|w| w[1].outer_diameter_mm > w[0].outer_diameter_mm));
            assert!(c.source.contains("not a manufacturer"));
        }
        for m in friction_materials() {
            assert!(m.mu_static >= m.mu_dynamic && m.mu_dynamic > 0.0 && m.mu_dynamic <= 1.0, "{}", m.name);
        }
    }

    #[test]
    fn a_given_single_face_rated_for_a_duty_by_hand() {
        // The textbook's single dry face of designs/textbook-ex-11-1-single-plate.toml (d_o = 200,
        // d_i = 100 mm, μ = 0.2, p_max = 1 N/mm², one face, uniform wear), here for a duty of
        // 200 N·m that engages a 0.5 kg·m² driven side from rest against 100 N·m at 750 1/min.
        // Uniform wear (Shigley 16-5): at p_a = 1 the disc is pressed with F = 2π p_a r_i (r_o − r_i)
        // = 2π · 50 · 50 = 15 707.96 N and its two lined faces (z = 2) carry T = z μ F (r_o + r_i)/2
        // = 2 · 0.2 · 15 707.96 · 75 = 471.239 N·m, so 200 N·m needs p_a = 200 / 471.239 =
        // 0.424413 N/mm². The engagement (driven side):
        // Δω = 750 π/30 = 78.5398 rad/s, t = J Δω / (T_c − T_L) = 0.5 · 78.5398 / 100 = 0.392699 s,
        // W = ½ J Δω² T_c / (T_c − T_L) = 0.25 · 6168.50 · 2 = 3084.25 J, slip power T_c Δω =
        // 15 707.96 W.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/textbook-ex-11-1-single-plate.toml");
        let crate::design::AnyDesign::Device(dd) = crate::design::load_any(&path).unwrap() else {
            panic!("a device design")
        };
        let duty = Duty {
            static_torque_nm: 200.0,
            dynamic_torque_nm: 200.0,
            load_torque_nm: 100.0,
            slip_speed_rpm: 750.0,
            max_speed_rpm: 750.0,
            driven_inertia_kgm2: 0.5,
            basis: String::new(),
            governing_load_case: None,
        };
        let r = rate(&dd.device, duty, (0.0, 0.0, 0.0));
        let p = r.design.as_ref().unwrap();
        assert_eq!(p.friction_surfaces, 2);
        assert_relative_eq!(p.capacity_at_max_pressure_nm, 471.239, epsilon = 1e-3);
        assert_relative_eq!(p.force_at_max_pressure_n, 15_707.96, epsilon = 0.01);
        assert_relative_eq!(p.max_pressure_mpa, 200.0 / 471.238_898, max_relative = 1e-6);
        let e = r.engagement.as_ref().unwrap();
        assert_eq!(e.model, "driven");
        assert_relative_eq!(p.dynamic_capacity_nm, 200.0, max_relative = 1e-9);
        // 0.5 · (750 π/30) / 100 = π/8 exactly.
        assert_relative_eq!(e.slip_time_s, std::f64::consts::FRAC_PI_8, max_relative = 1e-12);
        assert_relative_eq!(e.energy_j, 3084.25, epsilon = 0.01);
        assert_relative_eq!(e.slip_power_w, 15_707.96, epsilon = 0.01);
        // The pressure is within p_max, so its check passes; the device carries the duty.
        assert!(r.checks.iter().any(|c| c.name == "pressure" && c.pass), "{:?}", r.checks);
    }
}
