//! A planetary stage as a design of its own (`[design] kind = "planetary_stage"`): the NGW
//! stage's teeth, planets, module, helix, shifts or centre distance and face widths
//! (`[planetary]`, the drivetrain's keys), its input torque and speed on a named member with
//! another member held (`[load]`), life, K_A, K_γ and the rest of `[rating]`, materials, and each
//! gear's blank and tolerances (`[sun]`, `[planet]`, `[ring]`). It is rated by the same code as
//! the drivetrain's stage, without a vehicle.

use serde::Serialize;

use super::model::{Blank, GivenTolerances};
use super::reader::{Range, Section};
use super::{BasicRack, MaterialChoice, PlanetarySpec, RatingSettings, read_basic_rack};

/// A member of the stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Member {
    /// The sun.
    Sun,
    /// The carrier.
    Carrier,
    /// The ring.
    Ring,
}

impl Member {
    /// The member's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Member::Sun => "sun",
            Member::Carrier => "carrier",
            Member::Ring => "ring",
        }
    }
}

/// The stage's load: torque and speed on the input member, another member held.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StageLoad {
    /// The driven (input) member.
    pub input_member: Member,
    /// The held member.
    pub held_member: Member,
    /// Input torque, N·m.
    pub input_torque_nm: f64,
    /// Input speed, 1/min.
    pub input_speed_rpm: f64,
}

/// One gear's blank and tolerances in a stage.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct StageGear {
    /// Bore, web and rim (C_R and the reduced mass).
    pub blank: Blank,
    /// Tolerances given as values.
    pub tolerances: GivenTolerances,
    /// The ring's outer diameter, for its rim thickness (ring only).
    pub outer_diameter_mm: Option<f64>,
}

/// A planetary-stage design.
#[derive(Debug, Clone, Serialize)]
pub struct StageDesign {
    /// `design.name`.
    pub name: String,
    /// Teeth, planets, module, helix, shifts, face widths (`[planetary]`).
    pub planetary: PlanetarySpec,
    /// The tool.
    pub basic_rack: BasicRack,
    /// Materials of sun, planet and ring.
    pub materials: MaterialChoice,
    /// Rating settings (life, K_A, K_γ, S_min, lubricant, roughness, grades, overrides).
    pub rating: RatingSettings,
    /// The load.
    pub load: StageLoad,
    /// Sun, planet and ring blanks and tolerances.
    pub gears: [StageGear; 3],
    /// The input member's load spectrum (`[duty]`), when given.
    pub duty: Option<super::duty::PairDuty>,
    /// `[manufacturing]`: thickness allowances, balls, centre distance tolerance (sun, planet, ring).
    pub manufacturing: super::manufacturing::ManufacturingSpec,
    /// `[efficiency]`: the friction coefficient of the mesh power loss.
    pub efficiency: super::efficiency::EfficiencySpec,
    /// `[scuffing]`: the oil's FZG load stage and the scuffing settings.
    pub scuffing: crate::design::scuffing::Spec,
    /// Keys that took their defaults.
    pub defaulted: Vec<String>,
}

fn member(s: &Section, key: &'static str, default: Option<&'static str>) -> Option<Member> {
    match s.choice(key, &["sun", "carrier", "ring"], default)? {
        "sun" => Some(Member::Sun),
        "carrier" => Some(Member::Carrier),
        _ => Some(Member::Ring),
    }
}

fn read_gear(t: &Section, ring: bool) -> StageGear {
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
    let outer = if ring { t.f64_opt("outer_diameter_mm", Range::ge_le(1.0, 20000.0)) } else { None };
    let tol = |k: &'static str| t.f64_opt(k, Range::ge_le(0.1, 1000.0));
    let g = StageGear {
        blank: Blank {
            bore_diameter_mm: if ring { 0.0 } else { t.f64_or("bore_diameter_mm", 0.0, Range::ge_le(0.0, 20000.0)) },
            web_ratio: web,
            rim_ratio: rim,
        },
        tolerances: GivenTolerances {
            f_pt_um: tol("f_pt_um"),
            f_pb_um: tol("f_pb_um"),
            f_f_alpha_um: tol("f_f_alpha_um"),
            f_beta_um: tol("f_beta_um"),
        },
        outer_diameter_mm: outer,
    };
    t.finish();
    g
}

/// Reads the stage design from the root section. `planetary` is the already read
/// `[planetary]` table (its teeth and module are required here).
pub(super) fn read(root: &Section, name: String, planetary: Option<PlanetarySpec>) -> Option<StageDesign> {
    let basic_rack = read_basic_rack(&root.table("basic_rack"));
    let materials = super::read_materials(&root.table("materials"));
    let planets = planetary.as_ref().map_or(3, |p| p.planets);
    let rating = super::read_rating(&root.table("rating"), planets);
    let l = root.table("load");
    let input_member = member(&l, "input_member", None);
    if !l.has("input_member") {
        l.reader().problem_of(
            crate::error::ProblemKind::Missing,
            l.key("input_member"),
            None,
            "missing; one of sun, carrier, ring is required",
        );
    }
    let held_member = member(&l, "held_member", Some("ring"));
    if let (Some(a), Some(b)) = (input_member, held_member)
        && a == b
    {
        l.reader().problem(
            l.key("held_member"),
            l.raw("held_member"),
            format!("the held member cannot be the input member ({})", a.as_str()),
        );
    }
    let torque = l.f64_req("input_torque_nm", Range::ge_le(0.01, 1e9));
    let speed = l.f64_req("input_speed_rpm", Range::ge_le(0.1, 1e6));
    l.finish();
    let gears = [
        read_gear(&root.table("sun"), false),
        read_gear(&root.table("planet"), false),
        read_gear(&root.table("ring"), true),
    ];
    let manufacturing = super::manufacturing::read(&root.table("manufacturing"), &["sun", "planet", "ring"]);
    let efficiency = super::efficiency::read(&root.table("efficiency"));
    let scuffing = super::scuffing::read(&root.table("scuffing"));
    let duty = match (speed, &rating) {
        (Some(n), Some(r)) => super::duty::read_spectrum(&root.table("duty"), r.life_h, n, r.beyond_endurance, false),
        _ => {
            root.has("duty");
            Some(None)
        }
    };
    let p = planetary?;
    let pt = root.table("planetary");
    if p.teeth.is_none() {
        pt.reader().problem_of(
            crate::error::ProblemKind::Missing,
            pt.key("teeth"),
            None,
            "missing; a planetary stage design gives its tooth counts (sun, planet, ring)",
        );
    }
    if p.normal_module_mm.is_none() {
        pt.reader().problem_of(
            crate::error::ProblemKind::Missing,
            pt.key("normal_module_mm"),
            None,
            "missing; a planetary stage design gives its module",
        );
    }
    for (k, v) in [
        ("face_width_sun_mm", p.face_width_sun_mm),
        ("face_width_planet_mm", p.face_width_planet_mm),
        ("face_width_ring_mm", p.face_width_ring_mm),
    ] {
        if v.is_none() {
            pt.reader().problem_of(
                crate::error::ProblemKind::Missing,
                pt.key(k),
                None,
                "missing; a planetary stage design gives each face width",
            );
        }
    }
    Some(StageDesign {
        name,
        planetary: p,
        basic_rack,
        materials: materials?,
        rating: rating?,
        load: StageLoad {
            input_member: input_member?,
            held_member: held_member?,
            input_torque_nm: torque?,
            input_speed_rpm: speed?,
        },
        gears,
        duty: duty?,
        manufacturing,
        efficiency,
        scuffing,
        defaulted: Vec::new(),
    })
}
