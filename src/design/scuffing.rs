//! `[scuffing]`: the oil and the settings of the scuffing check (ISO/TS 6336-20/-21:2017, or
//! ISO/TR 13989-1/-2:2000 by `edition`), for every design kind: the spec and its tables of
//! names live here, below the rating, which applies them (`rating::scuffing`, `impl Spec`).

use super::reader::{Range, Section};
use serde::Serialize;

/// Which edition's formulas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Edition {
    /// ISO/TS 6336-20:2017 and ISO/TS 6336-21:2017 (the default).
    Ts2017,
    /// ISO/TR 13989-1:2000 and ISO/TR 13989-2:2000 (what the KISSsoft reference follows).
    Tr2000,
}

impl Edition {
    /// The documents, as printed in the output.
    pub fn documents(self) -> &'static str {
        match self {
            Edition::Ts2017 => "ISO/TS 6336-20:2017 (flash), ISO/TS 6336-21:2017 (integral)",
            Edition::Tr2000 => "ISO/TR 13989-1:2000 (flash), ISO/TR 13989-2:2000 (integral)",
        }
    }

    /// Parses the design key's value.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "iso_ts_6336_2017" => Some(Edition::Ts2017),
            "iso_tr_13989_2000" => Some(Edition::Tr2000),
            _ => None,
        }
    }

    /// The values the design key allows.
    pub const NAMES: &'static [&'static str] = &["iso_ts_6336_2017", "iso_tr_13989_2000"];
}

/// The oil's base (`scuffing.oil_base`), which sets the lubricant factor X_L.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OilBase {
    /// Mineral oil.
    Mineral,
    /// Polyalphaolefin.
    Polyalphaolefin,
    /// Polyglycol, not soluble in water.
    NonWaterSolublePolyglycol,
    /// Polyglycol, soluble in water.
    WaterSolublePolyglycol,
    /// Traction fluid.
    TractionFluid,
    /// Phosphate ester.
    PhosphateEster,
}

impl OilBase {
    /// Every base, in the order the design file's reference lists them.
    pub const ALL: [OilBase; 6] = [
        OilBase::Mineral,
        OilBase::Polyalphaolefin,
        OilBase::NonWaterSolublePolyglycol,
        OilBase::WaterSolublePolyglycol,
        OilBase::TractionFluid,
        OilBase::PhosphateEster,
    ];

    /// The name the design file uses.
    pub fn as_str(self) -> &'static str {
        match self {
            OilBase::Mineral => "mineral",
            OilBase::Polyalphaolefin => "polyalphaolefin",
            OilBase::NonWaterSolublePolyglycol => "non_water_soluble_polyglycol",
            OilBase::WaterSolublePolyglycol => "water_soluble_polyglycol",
            OilBase::TractionFluid => "traction_fluid",
            OilBase::PhosphateEster => "phosphate_ester",
        }
    }

    /// The lubricant factor X_L (ISO/TR 13989-1:2000's table of X_L by base oil as we
    /// reconstruct it: mineral 1.0, polyalphaolefin 0.8, non-water-soluble polyglycol 0.7,
    /// water-soluble polyglycol 0.6, traction fluid 1.5, phosphate ester 1.3; only the mineral
    /// value is confirmed by the reference report).
    pub fn x_l(self) -> f64 {
        match self {
            OilBase::Mineral => 1.0,
            OilBase::Polyalphaolefin => 0.8,
            OilBase::NonWaterSolublePolyglycol => 0.7,
            OilBase::WaterSolublePolyglycol => 0.6,
            OilBase::TractionFluid => 1.5,
            OilBase::PhosphateEster => 1.3,
        }
    }
}

/// How the mesh is lubricated (`scuffing.lubrication`), which sets X_S.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LubricationMethod {
    /// Dip lubrication.
    Dip,
    /// Injection lubrication.
    Injection,
    /// Spray of the mesh.
    Spray,
}

impl LubricationMethod {
    /// Every method.
    pub const ALL: [LubricationMethod; 3] =
        [LubricationMethod::Dip, LubricationMethod::Injection, LubricationMethod::Spray];

    /// The name the design file uses.
    pub fn as_str(self) -> &'static str {
        match self {
            LubricationMethod::Dip => "dip",
            LubricationMethod::Injection => "injection",
            LubricationMethod::Spray => "spray",
        }
    }

    /// The lubrication factor X_S: dip and injection 1.0, spray of the mesh 1.2
    /// (ISO/TR 13989-1:2000).
    pub fn x_s(self) -> f64 {
        match self {
            LubricationMethod::Dip | LubricationMethod::Injection => 1.0,
            LubricationMethod::Spray => 1.2,
        }
    }
}

/// The `[scuffing]` section as read: None takes the default, with a note.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spec {
    /// `scuffing.edition`.
    pub edition: Edition,
    /// `scuffing.fzg_load_stage`.
    pub fzg_load_stage: Option<u32>,
    /// `scuffing.oil_temperature_c`.
    pub oil_temperature_c: Option<f64>,
    /// `scuffing.oil_viscosity_100c_mm2_s`.
    pub nu100_mm2_s: Option<f64>,
    /// `scuffing.oil_density_15c_kg_m3`.
    pub density_15c_kg_m3: Option<f64>,
    /// `scuffing.oil_base`.
    pub oil_base: OilBase,
    /// `scuffing.lubrication`.
    pub lubrication: LubricationMethod,
    /// `scuffing.welding_factor`: X_W.
    pub welding_factor: f64,
    /// `scuffing.relative_welding_factor`: X_WrelT.
    pub relative_welding_factor: f64,
    /// `scuffing.thermal_contact_coefficient`: B_M of every gear, N/(mm s^0.5 K).
    pub thermal_contact_coefficient: f64,
    /// `scuffing.min_safety_flash`.
    pub min_safety_flash: f64,
    /// `scuffing.min_safety_integral`.
    pub min_safety_integral: f64,
}

impl Default for Spec {
    fn default() -> Self {
        Spec {
            edition: Edition::Ts2017,
            fzg_load_stage: None,
            oil_temperature_c: None,
            nu100_mm2_s: None,
            density_15c_kg_m3: None,
            oil_base: OilBase::Mineral,
            lubrication: LubricationMethod::Dip,
            welding_factor: 1.0,
            relative_welding_factor: 1.0,
            thermal_contact_coefficient: 13.78,
            min_safety_flash: 2.0,
            min_safety_integral: 1.8,
        }
    }
}

/// Reads `[scuffing]`; an absent table gives the defaults (each noted where it is used).
pub fn read(t: &Section) -> Spec {
    let d = Spec::default();
    let edition = t
        .choice("edition", Edition::NAMES, Some("iso_ts_6336_2017"))
        .and_then(Edition::parse)
        .unwrap_or(Edition::Ts2017);
    let bases = OilBase::ALL.map(OilBase::as_str);
    let methods = LubricationMethod::ALL.map(LubricationMethod::as_str);
    let s = Spec {
        edition,
        fzg_load_stage: t.u32_opt("fzg_load_stage", 1, 14),
        oil_temperature_c: t.f64_opt("oil_temperature_c", Range::ge_le(-40.0, 200.0)),
        nu100_mm2_s: t.f64_opt("oil_viscosity_100c_mm2_s", Range::ge_le(1.0, 500.0)),
        density_15c_kg_m3: t.f64_opt("oil_density_15c_kg_m3", Range::ge_le(700.0, 1300.0)),
        oil_base: t
            .choice("oil_base", &bases, Some("mineral"))
            .and_then(|n| OilBase::ALL.into_iter().find(|b| b.as_str() == n))
            .unwrap_or(d.oil_base),
        lubrication: t
            .choice("lubrication", &methods, Some("dip"))
            .and_then(|n| LubricationMethod::ALL.into_iter().find(|m| m.as_str() == n))
            .unwrap_or(d.lubrication),
        welding_factor: t.f64_or("welding_factor", d.welding_factor, Range::ge_le(0.3, 2.0)),
        relative_welding_factor: t.f64_or("relative_welding_factor", d.relative_welding_factor, Range::ge_le(0.3, 2.0)),
        thermal_contact_coefficient: t.f64_or(
            "thermal_contact_coefficient",
            d.thermal_contact_coefficient,
            Range::ge_le(1.0, 50.0),
        ),
        min_safety_flash: t.f64_or("min_safety_flash", d.min_safety_flash, Range::ge_le(1.0, 10.0)),
        min_safety_integral: t.f64_or("min_safety_integral", d.min_safety_integral, Range::ge_le(1.0, 10.0)),
    };
    t.finish();
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// designs/ngw.toml with `[scuffing]` set to `keys`, read whole.
    fn read_text(keys: &str) -> Result<Spec, String> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
        let mut table: toml::Table = std::fs::read_to_string(dir.join("ngw.toml")).unwrap().parse().unwrap();
        table.insert("scuffing".into(), toml::Value::Table(keys.parse().unwrap()));
        super::super::from_table("designs/ngw.toml", &table, &dir).map(|d| d.scuffing).map_err(|e| e.to_string())
    }

    #[test]
    fn oil_bases_and_lubrication_methods_by_the_design_file_reference() {
        // docs/design-file.md, [scuffing]: oil_base "mineral", "polyalphaolefin",
        // "non_water_soluble_polyglycol", "water_soluble_polyglycol", "traction_fluid",
        // "phosphate_ester" with X_L 1.0, 0.8, 0.7, 0.6, 1.5, 1.3; lubrication "dip",
        // "injection", "spray" with X_S 1.0, 1.0, 1.2.
        let bases: Vec<_> = OilBase::ALL.iter().map(|b| (b.as_str(), b.x_l())).collect();
        assert_eq!(
            bases,
            [
                ("mineral", 1.0),
                ("polyalphaolefin", 0.8),
                ("non_water_soluble_polyglycol", 0.7),
                ("water_soluble_polyglycol", 0.6),
                ("traction_fluid", 1.5),
                ("phosphate_ester", 1.3)
            ]
        );
        let methods: Vec<_> = LubricationMethod::ALL.iter().map(|m| (m.as_str(), m.x_s())).collect();
        assert_eq!(methods, [("dip", 1.0), ("injection", 1.0), ("spray", 1.2)]);
        assert_eq!(
            serde_json::to_string(&OilBase::NonWaterSolublePolyglycol).unwrap(),
            "\"non_water_soluble_polyglycol\""
        );
        assert_eq!(serde_json::to_string(&LubricationMethod::Spray).unwrap(), "\"spray\"");
    }

    #[test]
    fn the_reader_takes_each_name_and_refuses_others_with_the_allowed_list() {
        let s = read_text("oil_base = \"traction_fluid\"\nlubrication = \"spray\"\n").unwrap();
        assert_eq!((s.oil_base, s.lubrication), (OilBase::TractionFluid, LubricationMethod::Spray));
        let s = read_text("").unwrap();
        assert_eq!((s.oil_base, s.lubrication), (OilBase::Mineral, LubricationMethod::Dip));
        let e = read_text("lubrication = \"splash\"\n").unwrap_err();
        assert!(e.contains("scuffing.lubrication = \"splash\": allowed \"dip\", \"injection\", \"spray\""), "{e}");
    }
}
