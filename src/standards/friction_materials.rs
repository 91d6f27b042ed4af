//! Friction materials of the EM clutches and brake (`standards/friction_materials.toml`:
//! Shigley's Table 16-3 and generic design values, each column's source in the file).

use serde::{Deserialize, Serialize};

/// How a friction material runs: dry or in oil (`lubrication` of a row).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lubrication {
    /// In air.
    Dry,
    /// In oil.
    Wet,
}

impl Lubrication {
    /// Both, as the file names them.
    pub const ALL: [Lubrication; 2] = [Lubrication::Dry, Lubrication::Wet];

    /// The name: `dry`, `wet`.
    pub fn as_str(self) -> &'static str {
        match self {
            Lubrication::Dry => "dry",
            Lubrication::Wet => "wet",
        }
    }
}

impl std::fmt::Display for Lubrication {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A friction material row of `standards/friction_materials.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionMaterial {
    /// Name.
    pub name: String,
    /// `dry` or `wet`.
    pub lubrication: Lubrication,
    /// μ when slipping.
    pub mu_dynamic: f64,
    /// μ when holding.
    pub mu_static: f64,
    /// p_max, N/mm².
    pub max_pressure_mpa: f64,
    /// Continuous temperature limit, °C.
    pub max_temperature_c: f64,
    /// Highest sliding speed, m/s.
    pub max_sliding_speed_m_s: f64,
    /// p·v limit at engagement, N/mm² · m/s.
    pub pv_limit_mpa_m_s: f64,
    /// Permissible energy of one engagement per mm² of face, J/mm².
    pub energy_per_area_j_mm2: f64,
    /// Permissible friction power while slipping, per mm² of all faces, W/mm².
    pub slip_power_per_area_w_mm2: f64,
    /// Permissible friction power averaged over an hour, per mm² of all faces, W/mm².
    pub mean_power_per_area_w_mm2: f64,
    /// Worn volume per joule, mm³/J (0: unknown).
    pub wear_rate_mm3_per_j: f64,
    /// Specific heat of the plates, J/(kg K).
    pub specific_heat_j_kgk: f64,
}

impl FrictionMaterial {
    /// Every number of the row with its key, so that the reader can refuse a non-finite one
    /// (TOML reads `nan` and `inf`; build.rs could not write them as Rust literals, and no
    /// clutch rule holds for them). Destructured whole: a field added fails to compile here
    /// until it is listed.
    fn numbers(&self) -> [(&'static str, f64); 11] {
        let FrictionMaterial {
            name: _,
            lubrication: _,
            mu_dynamic,
            mu_static,
            max_pressure_mpa,
            max_temperature_c,
            max_sliding_speed_m_s,
            pv_limit_mpa_m_s,
            energy_per_area_j_mm2,
            slip_power_per_area_w_mm2,
            mean_power_per_area_w_mm2,
            wear_rate_mm3_per_j,
            specific_heat_j_kgk,
        } = *self;
        [
            ("mu_dynamic", mu_dynamic),
            ("mu_static", mu_static),
            ("max_pressure_mpa", max_pressure_mpa),
            ("max_temperature_c", max_temperature_c),
            ("max_sliding_speed_m_s", max_sliding_speed_m_s),
            ("pv_limit_mpa_m_s", pv_limit_mpa_m_s),
            ("energy_per_area_j_mm2", energy_per_area_j_mm2),
            ("slip_power_per_area_w_mm2", slip_power_per_area_w_mm2),
            ("mean_power_per_area_w_mm2", mean_power_per_area_w_mm2),
            ("wear_rate_mm3_per_j", wear_rate_mm3_per_j),
            ("specific_heat_j_kgk", specific_heat_j_kgk),
        ]
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    material: Vec<FrictionMaterial>,
}

/// The bundled friction materials.
pub const FRICTION_TOML: &str = include_str!("../../standards/friction_materials.toml");
/// The bundled friction materials: build.rs parsed `standards/friction_materials.toml` with
/// [`parse`] and wrote the rows as Rust (a broken file stops the build), so the program builds
/// them from literals instead of parsing the file twice (0.48 M instructions per process).
/// Absent from the build script itself, which is what writes them.
#[cfg(bundled_tables)]
pub fn friction_materials() -> &'static [FrictionMaterial] {
    static CELL: std::sync::OnceLock<Vec<FrictionMaterial>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| include!(concat!(env!("OUT_DIR"), "/friction_materials.rs")))
}

/// Why a friction material file cannot be read: every problem, one a line, each naming the
/// file (and, for a value, its dotted key, the value and what is allowed).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", .0.join("\n"))]
pub struct FrictionFileError(pub Vec<String>);

/// Parses a friction material file shown as `file`. An unknown `lubrication` is named with its
/// key and the values allowed (`file: material[1].lubrication = "damp": allowed "dry", "wet"`),
/// every one at once, and so is a number that is not finite (`material[0].mu_dynamic = nan:
/// allowed a finite number`); any other problem is the toml crate's, prefixed by the file.
pub fn parse(file: &str, text: &str) -> Result<Vec<FrictionMaterial>, FrictionFileError> {
    let fail = |e: toml::de::Error| FrictionFileError(vec![format!("{file}: {}", e.to_string().trim_end())]);
    let table: toml::Table = toml::from_str(text).map_err(fail)?;
    let rows = table.get("material").and_then(|m| m.as_array()).map_or(&[][..], |a| a.as_slice());
    let allowed = Lubrication::ALL.map(|l| format!("\"{l}\"")).join(", ");
    let problems: Vec<String> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, row)| {
            let v = row.get("lubrication")?;
            let known = v.as_str().is_some_and(|s| Lubrication::ALL.iter().any(|l| l.as_str() == s));
            (!known).then(|| format!("{file}: material[{i}].lubrication = {v}: allowed {allowed}"))
        })
        .collect();
    if !problems.is_empty() {
        return Err(FrictionFileError(problems));
    }
    let materials = toml::from_str::<MaterialFile>(text).map(|f| f.material).map_err(fail)?;
    let not_finite: Vec<String> = materials
        .iter()
        .enumerate()
        .flat_map(|(i, m)| {
            m.numbers().into_iter().filter(|(_, v)| !v.is_finite()).map(move |(key, v)| {
                // TOML's spelling of the value, as the file has it.
                let v = if v.is_nan() {
                    "nan"
                } else if v > 0.0 {
                    "inf"
                } else {
                    "-inf"
                };
                format!("{file}: material[{i}].{key} = {v}: allowed a finite number")
            })
        })
        .collect();
    if !not_finite.is_empty() {
        return Err(FrictionFileError(not_finite));
    }
    if materials.is_empty() {
        // The design reader's default is the first material: a file without one has no default.
        return Err(FrictionFileError(vec![format!("{file}: material: at least one [[material]] is needed")]));
    }
    Ok(materials)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_lubrication_names_the_file_key_value_and_the_allowed_values() {
        let row = |name: &str, lubrication: &str| {
            FRICTION_TOML
                .split("[[material]]")
                .nth(1)
                .unwrap()
                .replace("sintered_bronze_wet", name)
                .replace("lubrication = \"wet\"", &format!("lubrication = {lubrication}"))
        };
        let text = format!(
            "[[material]]{}[[material]]{}[[material]]{}",
            row("a", "\"wet\""),
            row("b", "\"damp\""),
            row("c", "3")
        );
        let e = parse("extra.toml", &text).unwrap_err();
        assert_eq!(
            e.to_string(),
            "extra.toml: material[1].lubrication = \"damp\": allowed \"dry\", \"wet\"\n\
             extra.toml: material[2].lubrication = 3: allowed \"dry\", \"wet\""
        );
        let ok =
            parse("extra.toml", &format!("[[material]]{}[[material]]{}", row("a", "\"wet\""), row("b", "\"dry\"")))
                .unwrap();
        assert_eq!(ok.iter().map(|m| m.lubrication).collect::<Vec<_>>(), [Lubrication::Wet, Lubrication::Dry]);
        // A file without a material has no default for the design reader to take.
        assert_eq!(
            parse("extra.toml", "material = []\n").unwrap_err().to_string(),
            "extra.toml: material: at least one [[material]] is needed"
        );
        let swap = |text: &str, from: &str, to: &str| {
            assert!(text.contains(from), "the bundled first row has {from}");
            text.replace(from, to)
        };
        // A non-finite number (TOML reads nan and inf) is refused by its key, every one at
        // once: build.rs writes the rows as Rust, where NaN is no literal, and no clutch rule
        // holds for it.
        let broken = format!(
            "[[material]]{}[[material]]{}",
            swap(&row("a", "\"wet\""), "mu_dynamic = 0.07", "mu_dynamic = nan"),
            swap(&row("b", "\"wet\""), "max_pressure_mpa = 3.4", "max_pressure_mpa = -inf")
        );
        assert_eq!(
            parse("extra.toml", &broken).unwrap_err().to_string(),
            "extra.toml: material[0].mu_dynamic = nan: allowed a finite number\n\
             extra.toml: material[1].max_pressure_mpa = -inf: allowed a finite number"
        );
        // Any other fault is the toml crate's, after the file's name.
        assert!(parse("extra.toml", "[[material]]\nname = 1\n").unwrap_err().to_string().starts_with("extra.toml: "));
    }

    #[test]
    fn the_bundled_table_names_its_lubrication_as_the_json_document_does() {
        // standards/friction_materials.toml: `lubrication (dry | wet)`; the JSON row keeps it.
        let m = friction_materials();
        assert_eq!(m.iter().find(|m| m.name == "sintered_bronze_wet").unwrap().lubrication, Lubrication::Wet);
        assert_eq!(serde_json::to_string(&Lubrication::Dry).unwrap(), "\"dry\"");
        assert_eq!(serde_json::to_string(&Lubrication::Wet).unwrap(), "\"wet\"");
    }
}
