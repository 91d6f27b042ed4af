//! A plain gear pair as a design of its own (`[design] kind = "gear_pair"`): two gears, their
//! load and materials, rated by the same ISO 6336 core as the planetary stage. It lets a
//! published pair example, such as ISO/TR 6336-30 Example 1, run through `coupler-design check`.

use serde::Serialize;

use super::model::{BeyondEndurance, Material, Overrides, PairScope, Quality};
use super::model::{Blank, GivenTolerances, InternalToothForm, ShaperCutter};
use super::reader::{Range, Section};
use super::{BasicRack, read_basic_rack};
use crate::standards::gear_materials::catalogue;

/// A gear pair design.
#[derive(Debug, Clone, Serialize)]
pub struct PairDesign {
    /// `design.name`.
    pub name: String,
    /// z1 (pinion, external).
    pub pinion_teeth: u32,
    /// z2 (wheel).
    pub wheel_teeth: u32,
    /// The wheel is an internal gear.
    pub internal_wheel: bool,
    /// m_n.
    pub normal_module_mm: f64,
    /// α_n.
    pub normal_pressure_angle_deg: f64,
    /// β.
    pub helix_angle_deg: f64,
    /// b.
    pub face_width_mm: f64,
    /// x1.
    pub profile_shift_pinion: f64,
    /// x2 (ISO 21771 convention).
    pub profile_shift_wheel: f64,
    /// d_a1 given, else d + 2 m_n (h_a + x).
    pub pinion_tip_diameter_mm: Option<f64>,
    /// d_a2 given (magnitude), else from the rack.
    pub wheel_tip_diameter_mm: Option<f64>,
    /// The tool.
    pub basic_rack: BasicRack,
    /// T1.
    pub pinion_torque_nm: f64,
    /// n1.
    pub pinion_speed_rpm: f64,
    /// Service life.
    pub life_h: f64,
    /// Pinion material.
    pub pinion_material: Material,
    /// Wheel material.
    pub wheel_material: Material,
    /// ISO 6336-5 quality.
    pub quality: Quality,
    /// K_A.
    pub application_factor: f64,
    /// S_Hmin, S_Fmin.
    pub min_safety: (f64, f64),
    /// ν40.
    pub lubricant_viscosity_40c_mm2_s: f64,
    /// Each gear's own data (pinion, wheel): face width, grade, roughness, blank, tolerances.
    pub gears: [PairGear; 2],
    /// How an internal wheel's tooth form is found (its cutter, or the rack substitute).
    pub internal_form: InternalToothForm,
    /// Whether tips not given are shortened by k m_n (k <= 0) to keep the basic rack's bottom
    /// clearance at the working centre distance, as the planetary stage's external mesh is.
    pub tip_shortening: bool,
    /// C_a.
    pub tip_relief_um: Option<f64>,
    /// F_βx.
    pub misalignment_um: Option<f64>,
    /// Beyond the endurance knee.
    pub beyond_endurance: BeyondEndurance,
    /// Overrides by scope (`mesh`, `pinion`, `wheel`; all three, empty where none given).
    pub overrides: std::collections::BTreeMap<PairScope, Overrides>,
    /// The load spectrum (`[duty]`), when given.
    pub duty: Option<super::duty::PairDuty>,
    /// `[manufacturing]`: thickness allowances, balls, centre distance tolerance (pinion, wheel).
    pub manufacturing: super::manufacturing::ManufacturingSpec,
    /// `[efficiency]`: the friction coefficient of the mesh power loss.
    pub efficiency: super::efficiency::EfficiencySpec,
    /// `[scuffing]`: the oil's FZG load stage and the scuffing settings.
    pub scuffing: crate::design::scuffing::Spec,
    /// Keys that took their defaults.
    pub defaulted: Vec<String>,
}

/// One gear's own data in a pair (`[pinion]`, `[wheel]`; each key defaults to the pair's or
/// the rating's value).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PairGear {
    /// b of this gear.
    pub face_width_mm: f64,
    /// ISO 1328-1:1995 accuracy grade.
    pub accuracy_grade: u32,
    /// Flank roughness R_z.
    pub flank_roughness_rz_um: f64,
    /// Root roughness R_z.
    pub root_roughness_rz_um: f64,
    /// The blank: bore, web and rim.
    pub blank: Blank,
    /// Outer diameter of an internal wheel's rim (for its thin-rim check).
    pub outer_diameter_mm: Option<f64>,
    /// Tolerances given as values.
    pub tolerances: GivenTolerances,
}

/// Reads `[pinion]` or `[wheel]`: the gear's own data over the shared defaults.
fn read_gear(t: &Section, face_width: Option<f64>, grade: u32, rz: (f64, f64), internal: bool) -> Option<PairGear> {
    let b = match face_width {
        Some(b) => t.f64_or("face_width_mm", b, Range::ge_le(4.0, 1000.0)),
        None => t.f64_req("face_width_mm", Range::ge_le(4.0, 1000.0))?,
    };
    let grade = t.u32_or("accuracy_grade", grade, 1, 12);
    let flank = t.f64_or("flank_roughness_rz_um", rz.0, Range::ge_le(0.1, 40.0));
    let root = t.f64_or("root_roughness_rz_um", rz.1, Range::ge_le(0.1, 40.0));
    let bore = t.f64_or("bore_diameter_mm", 0.0, Range::ge_le(0.0, 20000.0));
    let web = t.f64_opt("web_thickness_ratio", Range::ge_le(0.05, 2.0));
    let rim = t.f64_opt("rim_thickness_modules", Range::ge_le(0.5, 100.0));
    if web.is_some() != rim.is_some() {
        t.reader().problem_of(
            crate::error::ProblemKind::Missing,
            t.key(if web.is_some() { "rim_thickness_modules" } else { "web_thickness_ratio" }),
            None,
            "missing: C_R (ISO 6336-1:2006 Eq. (69)) needs both the web ratio b_s/b and the rim thickness s_R/m_n",
        );
    }
    let outer = t.f64_opt("outer_diameter_mm", Range::ge_le(1.0, 20000.0));
    if outer.is_some() && !internal {
        t.reader().problem(t.key("outer_diameter_mm"), t.raw("outer_diameter_mm"), "only an internal wheel takes an outer (rim) diameter; an external gear's rim is given by rim_thickness_modules");
    }
    let tol = |k: &'static str| t.f64_opt(k, Range::ge_le(0.1, 1000.0));
    let tolerances = GivenTolerances {
        f_pt_um: tol("f_pt_um"),
        f_pb_um: tol("f_pb_um"),
        f_f_alpha_um: tol("f_f_alpha_um"),
        f_beta_um: tol("f_beta_um"),
    };
    t.finish();
    Some(PairGear {
        face_width_mm: b,
        accuracy_grade: grade,
        flank_roughness_rz_um: flank,
        root_roughness_rz_um: root,
        blank: Blank { bore_diameter_mm: bore, web_ratio: web, rim_ratio: rim },
        outer_diameter_mm: outer,
        tolerances,
    })
}

/// `[pair]`'s tooth counts and whether the wheel is internal: both counts are required, and an
/// internal wheel needs more teeth than its pinion.
fn read_teeth(p: &Section) -> (Option<u32>, Option<u32>, bool) {
    let z1 = p.u32_opt("pinion_teeth", 3, 500);
    let z2 = p.u32_opt("wheel_teeth", 3, 2000);
    for k in ["pinion_teeth", "wheel_teeth"] {
        if !p.has(k) {
            p.reader().problem_of(
                crate::error::ProblemKind::Missing,
                p.key(k),
                None,
                "missing; a whole number of teeth is required",
            );
        }
    }
    let internal = p.bool_or("internal_wheel", false);
    if let (true, Some(a), Some(b)) = (internal, z1, z2)
        && b <= a
    {
        p.reader().problem(
            p.key("wheel_teeth"),
            p.raw("wheel_teeth"),
            format!("an internal wheel needs more teeth than its pinion ({a}); give at least {}", a + 1),
        );
    }
    (z1, z2, internal)
}

/// How an internal wheel is cut: by a rack, or by a pinion-type cutter (given, or the default
/// for the pair).
struct WheelCutting {
    rack_form: bool,
    cutter_teeth: Option<u32>,
    cutter_shift: f64,
    cutter_rho: Option<f64>,
}

impl WheelCutting {
    /// `[pair]`'s `wheel_tooth_form` and `wheel_cutter_*` keys, which only an internal wheel takes.
    fn read(p: &Section, internal: bool) -> WheelCutting {
        let rack_form = p.choice("wheel_tooth_form", &["cutter", "rack"], Some("cutter")) == Some("rack");
        let cutter_teeth = p.u32_opt("wheel_cutter_teeth", 8, 400);
        let cutter_shift = p.f64_or("wheel_cutter_shift", 0.0, Range::ge_le(-1.0, 1.5));
        let cutter_rho = p.f64_opt("wheel_cutter_tip_radius_coefficient", Range::ge_le(0.05, 0.6));
        if !internal {
            reject_cutter_keys(p);
        }
        WheelCutting { rack_form, cutter_teeth, cutter_shift, cutter_rho }
    }

    /// The tooth form; the cutter's tip radius coefficient defaults to the rack's `rack_rho`.
    fn form(&self, rack_rho: f64, m_n: f64, z2: u32) -> InternalToothForm {
        if self.rack_form {
            return InternalToothForm::Rack;
        }
        let rho = self.cutter_rho.unwrap_or(rack_rho);
        InternalToothForm::Cutter(match self.cutter_teeth {
            Some(z0) => ShaperCutter { teeth: z0, profile_shift: self.cutter_shift, tip_radius_coefficient: rho },
            None => ShaperCutter::default_for(m_n, z2, rho),
        })
    }
}

/// `[rating]`'s scalars that both gears share.
struct RatingBasics {
    application_factor: f64,
    /// S_Hmin, S_Fmin.
    min_safety: (f64, f64),
    /// ν_40, mm²/s.
    nu40: f64,
    /// Flank and root R_z, µm.
    rz: (f64, f64),
    grade: u32,
}

impl RatingBasics {
    fn read(r: &Section) -> RatingBasics {
        let application_factor = r.f64_or("application_factor", 1.0, Range::ge_le(1.0, 4.0));
        let min_safety = (
            r.f64_or("min_safety_contact", 1.0, Range::ge_le(0.5, 5.0)),
            r.f64_or("min_safety_bending", 1.4, Range::ge_le(0.5, 5.0)),
        );
        let nu40 = r.f64_or("lubricant_viscosity_40c_mm2_s", 220.0, Range::ge_le(10.0, 3200.0));
        let rz = (
            r.f64_or("flank_roughness_rz_um", 3.0, Range::ge_le(0.1, 40.0)),
            r.f64_or("root_roughness_rz_um", 10.0, Range::ge_le(0.1, 40.0)),
        );
        let grade = r.u32_or("accuracy_grade", 6, 1, 12);
        RatingBasics { application_factor, min_safety, nu40, rz, grade }
    }
}

/// `[load]`: the pinion's torque (N·m) and speed (1/min), both required, and the life (h).
fn read_load(l: &Section) -> (Option<f64>, Option<f64>, f64) {
    let torque = l.f64_req("pinion_torque_nm", Range::ge_le(0.01, 1e7));
    let speed = l.f64_req("pinion_speed_rpm", Range::ge_le(0.1, 100000.0));
    let life = l.f64_or("life_h", 10000.0, Range::ge_le(0.0, 1e6));
    l.finish();
    (torque, speed, life)
}

/// An external wheel is not cut by a pinion-type cutter: each cutter key given is a problem.
fn reject_cutter_keys(p: &Section) {
    for k in ["wheel_cutter_teeth", "wheel_cutter_shift", "wheel_cutter_tip_radius_coefficient", "wheel_tooth_form"] {
        if p.has(k) {
            p.reader().problem(
                p.key(k),
                p.raw(k),
                "only an internal wheel (internal_wheel = true) is cut by a pinion-type cutter here",
            );
        }
    }
}

/// `[materials]`: the pinion's and the wheel's material by name (the bundled table and the
/// file's own), both required, and the material quality.
fn read_materials(mt: &Section) -> (Option<Material>, Option<Material>, Quality) {
    let all = catalogue(&super::read_extra_materials(mt));
    let names: Vec<&str> = all.iter().map(|m| m.name.as_str()).collect();
    let pick = |key: &'static str| {
        let name = mt.string_opt(key)?;
        let found = all.iter().find(|m| m.name == name).cloned();
        if found.is_none() {
            mt.reader().problem_of(
                crate::error::ProblemKind::Value,
                mt.key(key),
                mt.raw(key),
                format!("unknown material; known: {}", names.join(", ")),
            );
        }
        found
    };
    let pm = pick("pinion");
    let wm = pick("wheel");
    for k in ["pinion", "wheel"] {
        if !mt.has(k) {
            mt.reader().problem_of(
                crate::error::ProblemKind::Missing,
                mt.key(k),
                None,
                format!("missing; one of {} is required", names.join(", ")),
            );
        }
    }
    let quality = match mt.choice("quality", &["ML", "MQ", "ME"], Some("MQ")) {
        Some("ML") => Quality::ML,
        Some("ME") => Quality::ME,
        _ => Quality::MQ,
    };
    mt.finish();
    (pm, wm, quality)
}

/// `[rating.overrides]`: given ISO 6336 factors for the mesh and for each gear.
fn read_overrides(o: &Section) -> std::collections::BTreeMap<PairScope, Overrides> {
    let mut overrides = std::collections::BTreeMap::new();
    for scope in PairScope::ALL {
        let t = o.table(scope.key());
        let mut f = Overrides::new();
        for k in scope.allowed() {
            if let Some(v) = t.f64_opt(k.as_str(), Range::ge_le(0.01, 10.0)) {
                f.insert(*k, v);
            }
        }
        t.finish();
        overrides.insert(scope, f);
    }
    o.finish();
    overrides
}

/// Reads the pair design from the root section.
pub(super) fn read(root: &Section, name: String) -> Option<PairDesign> {
    let p = root.table("pair");
    let (z1, z2, internal) = read_teeth(&p);
    let m = p.f64_req("normal_module_mm", Range::ge_le(0.5, 50.0));
    let alpha = p.f64_or("normal_pressure_angle_deg", 20.0, Range::ge_le(10.0, 35.0));
    let beta = p.f64_or("helix_angle_deg", 0.0, Range::ge_lt(0.0, 45.0));
    let b = p.f64_opt("face_width_mm", Range::ge_le(4.0, 1000.0));
    let x1 = p.f64_or("profile_shift_pinion", 0.0, Range::ge_le(-1.0, 1.5));
    let x2 = p.f64_or("profile_shift_wheel", 0.0, Range::ge_le(-1.0, 1.5));
    let da1 = p.f64_opt("pinion_tip_diameter_mm", Range::ge_le(1.0, 20000.0));
    let da2 = p.f64_opt("wheel_tip_diameter_mm", Range::ge_le(1.0, 20000.0));
    let tip_shortening = p.bool_or("tip_shortening", true);
    let cutting = WheelCutting::read(&p, internal);
    p.finish();
    let basic_rack = read_basic_rack(&root.table("basic_rack"));
    let rack_rho = basic_rack.root_radius_coefficient;
    let (torque, speed, life) = read_load(&root.table("load"));
    let (pm, wm, quality) = read_materials(&root.table("materials"));
    let r = root.table("rating");
    let RatingBasics { application_factor, min_safety, nu40, rz, grade } = RatingBasics::read(&r);
    let pinion = read_gear(&root.table("pinion"), b, grade, rz, false);
    let wheel = read_gear(&root.table("wheel"), b, grade, rz, internal);
    let tip_relief = r.f64_opt("tip_relief_um", Range::ge_le(0.0, 500.0));
    let misalignment = r.f64_opt("misalignment_um", Range::ge_le(0.0, 500.0));
    let beyond = match r.choice("beyond_endurance", &["descending", "flat"], Some("descending")) {
        Some("flat") => BeyondEndurance::Flat,
        _ => BeyondEndurance::Descending,
    };
    let overrides = read_overrides(&r.table("overrides"));
    r.finish();
    let manufacturing = super::manufacturing::read(&root.table("manufacturing"), &["pinion", "wheel"]);
    let efficiency = super::efficiency::read(&root.table("efficiency"));
    let scuffing = super::scuffing::read(&root.table("scuffing"));
    let duty = match (speed, life) {
        (Some(n), l) => super::duty::read_pair(&root.table("duty"), l, n, beyond),
        _ => Some(None),
    };
    Some(PairDesign {
        name,
        pinion_teeth: z1?,
        wheel_teeth: z2?,
        internal_wheel: internal,
        normal_module_mm: m?,
        normal_pressure_angle_deg: alpha,
        helix_angle_deg: beta,
        face_width_mm: pinion?.face_width_mm.min(wheel?.face_width_mm),
        profile_shift_pinion: x1,
        profile_shift_wheel: x2,
        pinion_tip_diameter_mm: da1,
        wheel_tip_diameter_mm: da2,
        basic_rack,
        pinion_torque_nm: torque?,
        pinion_speed_rpm: speed?,
        life_h: life,
        pinion_material: pm?,
        wheel_material: wm?,
        quality,
        application_factor,
        min_safety,
        lubricant_viscosity_40c_mm2_s: nu40,
        gears: [pinion?, wheel?],
        internal_form: cutting.form(rack_rho, m?, z2?),
        tip_shortening,
        tip_relief_um: tip_relief,
        misalignment_um: misalignment,
        beyond_endurance: beyond,
        overrides,
        duty: duty?,
        manufacturing,
        efficiency,
        scuffing,
        defaulted: Vec::new(),
    })
}
