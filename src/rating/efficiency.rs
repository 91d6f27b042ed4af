//! Mesh power loss and efficiency: the load-dependent tooth friction loss of a mesh,
//! P_VZ = P_roll μ_m H_V, with Ohlendorf's loss factor H_V and a mean coefficient of friction μ_m
//! that the design gives or Niemann's formula estimates.
//!
//! References: Niemann, Winter, Maschinenelemente Band II (2nd ed., Springer 1989), clause 21.4
//! (H_V = π (u + 1)/(z1 u cos β_b) (1 − ε_α + ε_1² + ε_2²) after Ohlendorf, for ε_α < 2, and the
//! mean coefficient μ_mz = 0.048 (F_bt/b / (v_Σc ρ_C))^0.2 η_oil^−0.05 R_a^0.25 X_L, X_L = 1 for
//! mineral oil); ISO/TR 14179-2:2001 uses the same H_V. For a planetary stage the loss is that of
//! the rolling power in the carrier's frame, summed over the planets.

use serde::Serialize;

/// What the efficiency figures are: mesh efficiency, the load-dependent tooth friction loss only.
/// ISO/TR 14179-2:2001 writes a gear unit's power loss as the sum
/// P_V = P_VZP + P_VZ0 + P_VLP + P_VL0 + P_VD + P_VX; only P_VZP is computed, because the others
/// need what a design here does not give: the oil level or injection flow and the housing
/// (P_VZ0, churning and windage), the bearings (P_VLP, P_VL0) and the seals (P_VD).
pub const SCOPE: &str = "mesh efficiency: load-dependent tooth friction loss P_VZP only; not included (ISO/TR 14179-2:2001's P_V = P_VZP + P_VZ0 + P_VLP + P_VL0 + P_VD + P_VX): no-load gear losses P_VZ0 (churning, windage), bearing losses P_VLP and P_VL0, seal losses P_VD; the gear unit's efficiency is lower";

/// Ohlendorf's loss factor H_V of a mesh; `u` = z2/z1, negative for an internal mesh;
/// `eps` = (ε_1, ε_2), the addendum contact ratios of pinion and wheel.
pub fn loss_factor_h_v(z1: f64, u: f64, beta_b: f64, eps: (f64, f64)) -> f64 {
    let eps_a = eps.0 + eps.1;
    std::f64::consts::PI * (u + 1.0) / (z1 * u * beta_b.cos()) * (1.0 - eps_a + eps.0 * eps.0 + eps.1 * eps.1)
}

/// Niemann's mean coefficient of friction μ_mz from the load per face width F_bt/b (N/mm), the
/// sum velocity at the pitch point v_Σc = 2 v_t sin α_wt (m/s), the normal radius of relative
/// curvature ρ_C (mm), the oil's dynamic viscosity at its temperature (mPa·s) and R_a (µm).
pub(crate) fn mu_niemann(f_bt_per_b: f64, v_sum: f64, rho_c: f64, eta_oil: f64, ra_um: f64) -> f64 {
    0.048 * (f_bt_per_b / (v_sum * rho_c)).powf(0.2) * eta_oil.powf(-0.05) * ra_um.powf(0.25)
}

/// How μ_m is found: a design input (`design::model`).
pub use crate::design::FrictionInputs;

/// One mesh's loss at one load.
#[derive(Debug, Clone, Serialize)]
pub struct MeshLoss {
    /// `pair`, `sun_planet`, `planet_ring`.
    pub mesh: crate::ids::RatedMesh,
    /// Rolling power through one mesh (carrier frame for a planetary stage), kW.
    pub rolling_power_kw: f64,
    /// ε_1, ε_2.
    pub addendum_contact_ratios: [f64; 2],
    /// H_V.
    pub loss_factor_h_v: f64,
    /// μ_m used.
    pub friction_coefficient: f64,
    /// `given` or `Niemann`.
    pub friction_method: &'static str,
    /// Niemann's μ_mz (shown beside a given μ_m).
    pub niemann_friction_coefficient: f64,
    /// Loss of one mesh P_VZ = P_roll μ_m H_V, kW.
    pub power_loss_kw: f64,
    /// 1 − P_VZ / P_roll.
    pub efficiency: f64,
}

/// A mesh's geometry for its loss: z1, u (signed), β_b (rad), α_wt (rad), d_b1, d_w1, d_w2
/// (signed like z2) in mm, the tip diameters (signed) and the face width b.
#[derive(Debug, Clone, Copy)]
pub struct LossGeometry {
    /// z1.
    pub z1: f64,
    /// z2 (negative for an internal gear).
    pub z2: f64,
    /// β_b, rad.
    pub beta_b: f64,
    /// α_wt, rad.
    pub alpha_wt: f64,
    /// d_b1, d_b2 (magnitudes), mm.
    pub base_diameters_mm: [f64; 2],
    /// d_w1, d_w2 (magnitudes), mm.
    pub working_diameters_mm: [f64; 2],
    /// d_a1, d_a2 (magnitudes), mm.
    pub tip_diameters_mm: [f64; 2],
    /// b, mm.
    pub face_width_mm: f64,
}

impl LossGeometry {
    /// The geometry of the mesh of `g1` (external) and `g2` (signed).
    pub fn of(
        g1: &crate::gears::mesh::CutGear,
        g2: &crate::gears::mesh::CutGear,
        mesh: &crate::gears::mesh::Mesh,
    ) -> Self {
        let (i1, i2) = (&g1.involute, &g2.involute);
        LossGeometry {
            z1: f64::from(i1.spec.teeth),
            z2: f64::from(i2.spec.teeth),
            beta_b: i1.base_helix_angle_deg.to_radians(),
            alpha_wt: mesh.working_pressure_angle_deg.to_radians(),
            base_diameters_mm: [i1.base_diameter_mm.abs(), i2.base_diameter_mm.abs()],
            working_diameters_mm: mesh.working_pitch_diameters_mm,
            tip_diameters_mm: [g1.tip_diameter_mm.abs(), g2.tip_diameter_mm.abs()],
            face_width_mm: mesh.face_width_mm,
        }
    }
}

/// The loss of `mesh` carrying pinion torque `t1_nm` at pinion speed `n1_rpm` (relative to the
/// carrier in a planetary stage).
pub(crate) fn mesh_loss(
    mesh: crate::ids::RatedMesh,
    g: &LossGeometry,
    t1_nm: f64,
    n1_rpm: f64,
    f: &FrictionInputs,
) -> MeshLoss {
    let internal = g.z2 < 0.0;
    let tan_a = |k: usize| ((g.tip_diameters_mm[k] / g.base_diameters_mm[k]).powi(2) - 1.0).max(0.0).sqrt();
    let tw = g.alpha_wt.tan();
    let e1 = g.z1 / (2.0 * std::f64::consts::PI) * (tan_a(0) - tw);
    let e2 = g.z2 / (2.0 * std::f64::consts::PI) * (tan_a(1) - tw); // signed z2: positive for both kinds
    let h_v = loss_factor_h_v(g.z1, g.z2 / g.z1, g.beta_b, (e1, e2));
    let t = t1_nm.abs();
    let omega = crate::units::rev_per_min_to_rad_s(n1_rpm.abs());
    let p_roll = t * omega / crate::units::W_PER_KW;
    let f_bt = crate::units::tangential_force_n(t, g.base_diameters_mm[0]); // N
    let v_t = crate::units::circumferential_speed_m_s(std::f64::consts::PI * g.working_diameters_mm[0], n1_rpm.abs()); // m/s
    let v_sum = 2.0 * v_t * g.alpha_wt.sin();
    let (r1, r2) =
        (0.5 * g.working_diameters_mm[0] * g.alpha_wt.sin(), 0.5 * g.working_diameters_mm[1] * g.alpha_wt.sin());
    let rho_t = if internal { r1 * r2 / (r2 - r1) } else { r1 * r2 / (r1 + r2) };
    let rho_c = rho_t / g.beta_b.cos();
    // A mesh that does not roll (v_Σc = 0) has no rolling power and no loss; Niemann's μ_mz,
    // which divides by v_Σc, is then not defined and shown as 0 with the method "not rolling".
    let rolling = v_sum > 1e-9;
    let mu_n = if rolling {
        mu_niemann(f_bt / g.face_width_mm, v_sum, rho_c, f.oil_dynamic_viscosity_mpa_s, f.flank_roughness_ra_um)
    } else {
        0.0
    };
    let (mu, method) = match (f.friction_coefficient, rolling) {
        (Some(m), _) => (m, "given"),
        (None, true) => (mu_n, "Niemann"),
        (None, false) => (0.0, "not rolling"),
    };
    let loss = p_roll * mu * h_v;
    MeshLoss {
        mesh,
        rolling_power_kw: p_roll,
        addendum_contact_ratios: [e1, e2],
        loss_factor_h_v: h_v,
        friction_coefficient: mu,
        friction_method: method,
        niemann_friction_coefficient: mu_n,
        power_loss_kw: loss,
        efficiency: if p_roll > 0.0 { 1.0 - loss / p_roll } else { 1.0 },
    }
}

/// The loss of a design at one load: every mesh and the whole.
#[derive(Debug, Clone, Serialize)]
pub struct Efficiency {
    /// Each mesh (one planet's for a planetary stage).
    pub meshes: Vec<MeshLoss>,
    /// Input power, kW.
    pub input_power_kw: f64,
    /// Load-dependent tooth loss of all meshes (all planets), kW.
    pub power_loss_kw: f64,
    /// Mesh efficiency 1 − loss / input power (tooth friction only: no bearing, seal, churning or
    /// windage loss, see [`SCOPE`]).
    pub efficiency: f64,
    /// What the figure covers and excludes ([`SCOPE`]).
    pub scope: &'static str,
    /// Defaults taken.
    pub notes: Vec<String>,
}

/// The efficiency of `meshes` (each counted `count` times) against `input_power_kw`.
pub fn total(meshes: Vec<MeshLoss>, count: f64, input_power_kw: f64, notes: Vec<String>) -> Efficiency {
    let loss: f64 = meshes.iter().map(|m| m.power_loss_kw).sum::<f64>() * count;
    let p = input_power_kw.abs();
    Efficiency {
        meshes,
        input_power_kw: p,
        power_loss_kw: loss,
        efficiency: if p > 0.0 { 1.0 - loss / p } else { 1.0 },
        scope: SCOPE,
        notes,
    }
}

/// A planetary stage's loss at one load: the sun torque `t_sun_nm` (all planets), the members'
/// speeds `sp` (absolute and relative to the carrier). Each planet meshes with the sun and the
/// ring; the losses follow the rolling power in the carrier's frame, the planet's torque in the
/// ring mesh carrying the sun mesh's force. The input power is the sum of the members' positive
/// powers with the ideal torques T_s, T_r = k T_s, T_c = −(1 + k) T_s (k = z_r/z_s).
pub(crate) fn stage_loss(
    g: &crate::gears::stage::GearSet,
    t_sun_nm: f64,
    sp: &crate::gears::kinematics::Speeds,
    f: &FrictionInputs,
    notes: Vec<String>,
) -> Efficiency {
    let np = f64::from(g.planets);
    let sp_geo = LossGeometry::of(&g.sun.cut, &g.planet.cut, &g.sun_planet);
    let pr_geo = LossGeometry::of(&g.planet.cut, &g.ring.cut, &g.planet_ring);
    let f_wt = crate::units::N_PER_NM_PER_MM_DIAMETER * t_sun_nm / np / g.sun_planet.working_pitch_diameters_mm[0];
    let t_p = crate::units::torque_at_diameter_nm(f_wt, g.planet_ring.working_pitch_diameters_mm[0]);
    let meshes = vec![
        mesh_loss(crate::ids::MeshId::SunPlanet.into(), &sp_geo, t_sun_nm / np, sp.sun_relative_rpm, f),
        mesh_loss(crate::ids::MeshId::PlanetRing.into(), &pr_geo, t_p, sp.planet_relative_rpm, f),
    ];
    let k = f64::from(g.teeth.ring) / f64::from(g.teeth.sun);
    let w = crate::units::rev_per_min_to_rad_s;
    let p_in: f64 = [(t_sun_nm, sp.sun_rpm), (k * t_sun_nm, sp.ring_rpm), (-(1.0 + k) * t_sun_nm, sp.carrier_rpm)]
        .iter()
        .map(|(t, n)| (t * w(*n) / crate::units::W_PER_KW).max(0.0))
        .sum();
    total(meshes, np, p_in, notes)
}

/// One load case's (and side's) loss of a drivetrain's NGW stage.
#[derive(Debug, Clone, Serialize)]
pub struct CaseEfficiency {
    /// The load case.
    pub load_case: String,
    /// `outer` or `inner`.
    pub side: crate::ids::Side,
    /// Sun torque, N·m.
    pub sun_torque_nm: f64,
    /// The stage's loss and efficiency there.
    pub efficiency: Efficiency,
}

/// The drivetrain's NGW stage at every load case and side that loads its sun (each side's stage
/// on its own: the same rolling-power method as a planetary-stage design, tooth friction only).
pub(crate) fn drivetrain_cases(
    d: &crate::design::Design,
    g: &crate::gears::stage::GearSet,
    couplings: &[crate::vehicle::coupling::CaseCoupling],
) -> Vec<CaseEfficiency> {
    crate::rating::reuse::efficiency(d, g, couplings, || cases_of(d, g, couplings))
}

/// [`drivetrain_cases`], computed.
fn cases_of(
    d: &crate::design::Design,
    g: &crate::gears::stage::GearSet,
    couplings: &[crate::vehicle::coupling::CaseCoupling],
) -> Vec<CaseEfficiency> {
    let (inputs, mut notes) =
        d.efficiency.inputs(d.rating.lubricant_viscosity_40c_mm2_s, d.rating.flank_roughness_rz_um);
    // A quiet run reads no note (a sweep's variants): each case's copy of them is not made.
    if crate::quiet() {
        notes.clear();
    }
    let mut out = Vec::with_capacity(2 * couplings.len());
    for c in couplings {
        for (side, s) in crate::ids::sides(&c.outer, &c.inner) {
            if s.sun_torque_nm == 0.0 {
                continue;
            }
            let sp = crate::gears::kinematics::speeds(g.teeth, s.propulsion.speed_rpm, s.ring_speed_rpm);
            out.push(CaseEfficiency {
                load_case: c.name.clone(),
                side,
                sun_torque_nm: s.sun_torque_nm,
                efficiency: stage_loss(g, s.sun_torque_nm, &sp, &inputs, notes.clone()),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn report_geometry() -> LossGeometry {
        // kisssoft-helical-pair-24-95.toml: z = 24/95, m_n = 14, β = 10°, α_wt = 22.856°,
        // d_b = 320.026/1266.770, d_w = 347.294/1374.706, d_a = 380.747/1395.376, b = 360.
        LossGeometry {
            z1: 24.0,
            z2: 95.0,
            beta_b: 9.391f64.to_radians(),
            alpha_wt: 22.856f64.to_radians(),
            base_diameters_mm: [320.026, 1266.770],
            working_diameters_mm: [347.294, 1374.706],
            tip_diameters_mm: [380.747, 1395.376],
            face_width_mm: 360.0,
        }
    }

    #[test]
    fn a_sweep_reuses_the_efficiency_only_for_what_it_reads() {
        // designs/ngw-study.toml's stage. In a sweep the efficiency seen a second time is kept
        // and the third time taken; ν40, R_z, a given μ_m, one side's sun torque, one side's
        // ring speed, a load case's name and the planet-ring mesh's working pitch diameter each
        // change it, and each is what it is afresh, to the byte: a key that missed one of them
        // would give the first design's efficiency.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw-study.toml");
        let a = crate::analyse(
            crate::design::parse("designs/ngw-study.toml", &std::fs::read_to_string(path).unwrap()).unwrap(),
        );
        type Inputs =
            (crate::design::Design, crate::gears::stage::GearSet, Vec<crate::vehicle::coupling::CaseCoupling>);
        let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.clone().unwrap();
        let base: Inputs = (a.design.clone(), g, a.couplings.clone());
        let mut others: Vec<(&str, Inputs)> = Vec::new();
        let mut x = base.clone();
        x.0.rating.lubricant_viscosity_40c_mm2_s *= 1.3;
        others.push(("ν40", x));
        let mut x = base.clone();
        x.0.rating.flank_roughness_rz_um *= 1.3;
        others.push(("R_z", x));
        let mut x = base.clone();
        x.0.efficiency.friction_coefficient = Some(0.05);
        others.push(("μ_m", x));
        let k = base.2.iter().position(|c| c.outer.sun_torque_nm != 0.0 && c.outer.ring_speed_rpm != 0.0).unwrap();
        let mut x = base.clone();
        x.2[k].outer.sun_torque_nm *= 1.1;
        others.push(("a sun torque", x));
        let mut x = base.clone();
        x.2[k].outer.ring_speed_rpm *= 1.1;
        others.push(("a ring speed", x));
        let mut x = base.clone();
        x.2[k].name.push_str(" renamed");
        others.push(("a load case's name", x));
        let mut x = base.clone();
        x.1.planet_ring.working_pitch_diameters_mm[0] *= 1.01;
        others.push(("the planet-ring mesh", x));
        let run = |(d, g, c): &Inputs| serde_json::to_string(&drivetrain_cases(d, g, c)).unwrap();
        let fresh_base = run(&base);
        let fresh: Vec<String> = others.iter().map(|(_, x)| run(x)).collect();
        let kept = crate::rating::reuse::efficiency_entries;
        crate::rating::reuse::within(|| {
            crate::rating::reuse::clear();
            assert!(run(&base) == fresh_base);
            assert_eq!(kept(), 0);
            assert!(run(&base) == fresh_base);
            assert_eq!(kept(), 1);
            for ((what, x), want) in others.iter().zip(&fresh) {
                assert!(*want != fresh_base, "{what} changes the efficiency");
                assert!(run(&base) == fresh_base && run(&base) == fresh_base);
                assert!(run(x) == *want, "{what}");
                assert!(run(x) == *want, "{what}, kept");
                assert!(run(x) == *want, "{what}, taken");
            }
            // Quiet: without notes, made, kept or taken, and a run that is not quiet is not
            // given such a result (the design takes defaults, so it has notes).
            crate::rating::reuse::clear();
            let quiet = crate::with_quiet(|| [0, 1, 2].map(|_| drivetrain_cases(&base.0, &base.1, &base.2)));
            assert!(quiet.iter().flatten().all(|c| c.efficiency.notes.is_empty()));
            assert_eq!(kept(), 1);
            assert!(fresh_base.contains("\"notes\":[\"efficiency: "), "the design takes defaults");
            assert!(run(&base) == fresh_base);
            crate::rating::reuse::clear();
        });
    }

    #[test]
    fn loss_of_the_commercial_report_by_hand() {
        // tan α_a1 = √((380.747/320.026)² − 1) = 0.644574, tan α_wt = 0.421512:
        // ε_1 = 24/2π · 0.223062 = 0.852035; tan α_a2 = √((1395.376/1266.770)² − 1) = 0.461901,
        // ε_2 = 95/2π · 0.040389 = 0.610671 (ε_α = 1.4627, the report's 1.463);
        // H_V = π · 4.958333 / (24 · 3.958333 · cos 9.391°) · (1 − 1.462706 + 0.725964 + 0.372919)
        //     = 0.166196 · 0.636177 = 0.105730.
        // With the report's μ_m = 0.030 (printed to three decimals, so 0.0295 .. 0.0305) and
        // P = 40953 N·m · 1165.9 · π/30 = 5000.0 kW: P_VZ = 5000 · 0.030 · 0.10573 = 15.860 kW,
        // inside 15.595 .. 16.124 kW, the band of the report's 15.635 kW; η = 99.683 % (99.687 %).
        let f = FrictionInputs {
            friction_coefficient: Some(0.030),
            oil_dynamic_viscosity_mpa_s: 30.0,
            flank_roughness_ra_um: 0.6,
        };
        let l = mesh_loss(crate::ids::RatedMesh::Pair, &report_geometry(), 40953.0, 1165.9, &f);
        assert_relative_eq!(l.addendum_contact_ratios[0], 0.852035, epsilon = 1e-5);
        assert_relative_eq!(l.addendum_contact_ratios[1], 0.610671, epsilon = 1e-5);
        assert_relative_eq!(l.loss_factor_h_v, 0.105730, max_relative = 1e-4);
        assert_relative_eq!(l.rolling_power_kw, 5000.0, max_relative = 1e-4);
        let band = (5000.0 * 0.0295 * l.loss_factor_h_v, 5000.0 * 0.0305 * l.loss_factor_h_v);
        assert!(band.0 <= 15.635 && 15.635 <= band.1, "{band:?}");
        assert_relative_eq!(100.0 * l.efficiency, 99.687, epsilon = 0.005);
    }

    #[test]
    fn niemann_coefficient_by_hand_and_internal_sign() {
        // F_bt/b = 2000 · 40953 / 320.026 / 360 = 710.93 N/mm; v_t = π 347.294 1165.9 / 60000 = 21.201 m/s,
        // v_Σc = 2 · 21.201 · sin 22.856° = 16.470 m/s; ρ_1 = 67.447, ρ_2 = 266.979 mm,
        // ρ_C = 53.845 / cos 9.391° = 54.576 mm; η_oil = 30 mPa·s, R_a = 0.6 µm:
        // μ = 0.048 · (710.93 / 898.86)^0.2 · 30^−0.05 · 0.6^0.25 = 0.048 · 0.954176 · 0.843614 · 0.880112 = 0.034006.
        let f = FrictionInputs {
            friction_coefficient: None,
            oil_dynamic_viscosity_mpa_s: 30.0,
            flank_roughness_ra_um: 0.6,
        };
        let l = mesh_loss(crate::ids::RatedMesh::Pair, &report_geometry(), 40953.0, 1165.9, &f);
        assert_relative_eq!(l.friction_coefficient, 0.034006, max_relative = 1e-4);
        assert_eq!(l.friction_method, "Niemann");
        // An internal mesh with the same ε: (u + 1)/u for u = −3 is 2/3, against 4/3 for u = +3.
        let ext = loss_factor_h_v(20.0, 3.0, 0.0, (0.8, 0.8));
        let int = loss_factor_h_v(20.0, -3.0, 0.0, (0.8, 0.8));
        assert_relative_eq!(int / ext, 0.5, epsilon = 1e-12);
    }
}
