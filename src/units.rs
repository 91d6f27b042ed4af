//! The units convention of coupler-design.
//!
//! - The vehicle model (the paper's Eqs. 1–7) computes in SI: m, kg, N, N·m, rad/s, m/s, W.
//! - Motor speeds are reported in 1/min (`_rpm`) and powers in kW, as in the paper's Tables 2–6.
//! - Gear geometry and rating (ISO 21771, ISO 6336) compute in the standards' own units: mm, N,
//!   N/mm² (= MPa), m/s, 1/min, because their empirical constants assume them.
//!
//! Every field and design-file key carries its unit in its name (`_mm`, `_m`, `_nm`, `_rpm`,
//! `_kw`, `_mpa`, `_deg`, `_rad_s`, ...). Conversions happen at module boundaries through the
//! named constants and functions below, never with a bare literal inside a formula.

use std::f64::consts::PI;

/// 1 rad/s expressed in 1/min: 30/π (the paper's 9549 = 1000·30/π when P is in kW).
pub const RPM_PER_RAD_S: f64 = 30.0 / PI;
/// Watts in one kilowatt.
pub const W_PER_KW: f64 = 1000.0;
/// Metres per second in one km/h.
pub const M_S_PER_KMH: f64 = 1.0 / 3.6;
/// Millimetres in one metre.
pub const MM_PER_M: f64 = 1000.0;
/// km/h in one metre per second: 3.6 (the paper's Eq. (10) writes ω = v / (3.6 R) with v in km/h).
pub const KMH_PER_M_S: f64 = 3.6;
/// Joules in one kilojoule.
pub const J_PER_KJ: f64 = 1000.0;
/// Micrometres in one millimetre.
pub const UM_PER_MM: f64 = 1000.0;
/// Milliseconds in one second.
pub const MS_PER_S: f64 = 1000.0;
/// Degrees in one radian.
pub const DEG_PER_RAD: f64 = 180.0 / PI;

/// Converts a rotational speed in 1/min to rad/s.
pub fn rpm_to_rad_s(n_rpm: f64) -> f64 {
    n_rpm / RPM_PER_RAD_S
}

/// Converts rad/s to 1/min.
pub fn rad_s_to_rpm(omega_rad_s: f64) -> f64 {
    omega_rad_s * RPM_PER_RAD_S
}

/// Mechanical power in kW of a torque in N·m at a speed in 1/min: P = T·ω (the paper's
/// Eq. (5), P = T·n / 9549).
///
/// ```
/// // Table 6, 0 B "without": the propulsion motor at 150 N·m and 344 1/min gives 5.4 kW.
/// let p = coupler_design::units::power_kw(150.0, 344.0);
/// assert!((p - 5.4).abs() < 0.05);
/// ```
pub fn power_kw(torque_nm: f64, speed_rpm: f64) -> f64 {
    torque_nm * rpm_to_rad_s(speed_rpm) / W_PER_KW
}

/// Torque in N·m that a power in kW gives at a speed in 1/min: T = P/ω.
pub fn torque_from_power_nm(power_kw: f64, speed_rpm: f64) -> f64 {
    power_kw * W_PER_KW / rpm_to_rad_s(speed_rpm)
}

/// Speed in 1/min at which a power in kW gives a torque in N·m: n = P/T.
pub fn speed_from_power_rpm(power_kw: f64, torque_nm: f64) -> f64 {
    rad_s_to_rpm(power_kw * W_PER_KW / torque_nm)
}

/// Minutes per hour: a member turning at n (1/min) for t (h) makes 60 · n · t load cycles.
pub const MIN_PER_H: f64 = 60.0;

/// Load cycles of a member turning at `speed_rpm` for `hours`: N = 60 · n · t.
pub fn load_cycles(speed_rpm: f64, hours: f64) -> f64 {
    MIN_PER_H * speed_rpm * hours
}

/// Hours a member turning at `speed_rpm` needs for `cycles` load cycles: t = N / (60 · n).
pub fn hours_for_cycles(cycles: f64, speed_rpm: f64) -> f64 {
    cycles / (MIN_PER_H * speed_rpm)
}

/// Seconds in one hour.
pub const S_PER_H: f64 = 3600.0;
/// Seconds in one minute.
pub const S_PER_MIN: f64 = 60.0;
/// Radians in one revolution: 2π.
pub const RAD_PER_REV: f64 = 2.0 * PI;
/// mm/min in one m/s: a circumference in mm times a speed in 1/min is this many m/s times
/// 60 000.
pub const MM_PER_MIN_PER_M_S: f64 = MM_PER_M * S_PER_MIN;

/// rad/s of a speed in 1/min, ω = n · 2π / 60, in that order. The same conversion as
/// [`rpm_to_rad_s`] (n / (30/π)), which rounds differently in the last bit; the mesh loss has
/// always used this order, and keeps its bits.
pub fn rev_per_min_to_rad_s(n_rpm: f64) -> f64 {
    n_rpm * RAD_PER_REV / S_PER_MIN
}

/// The speed in m/s of a circle of `circumference_mm` (π d) turning at `speed_rpm`:
/// v = π d n / 60 000 (ISO 6336-1:2006, the pitch line velocity v with d in mm, n in 1/min).
pub fn circumferential_speed_m_s(circumference_mm: f64, speed_rpm: f64) -> f64 {
    circumference_mm * speed_rpm / MM_PER_MIN_PER_M_S
}
/// Square millimetres in one square metre.
pub const MM2_PER_M2: f64 = 1.0e6;
/// kg/mm³ in one kg/m³ (a density in the standards' mm): 10⁻⁹.
pub const KG_MM3_PER_KG_M3: f64 = 1e-9;
/// ν ρ over η: a kinematic viscosity in mm²/s times a density in kg/m³ is this many times the
/// dynamic viscosity in mPa·s (η = ν ρ, ν = 10⁻⁶ m²/s per mm²/s, 1 Pa·s = 10³ mPa·s).
pub const MM2_S_KG_M3_PER_MPA_S: f64 = 1000.0;

/// F_t = 2000 · T / d: the factor that makes a torque in N·m at a diameter in mm a force in N
/// (F = T / (d/2), d in m = d_mm / 1000).
pub const N_PER_NM_PER_MM_DIAMETER: f64 = 2.0 * MM_PER_M;

/// The tangential force in N of a torque in N·m at a diameter in mm: F_t = 2000 · T / d
/// (ISO 6336-1:2006 Eq. (3)).
pub fn tangential_force_n(torque_nm: f64, diameter_mm: f64) -> f64 {
    N_PER_NM_PER_MM_DIAMETER * torque_nm / diameter_mm
}

/// The torque in N·m of a tangential force in N at a diameter in mm: T = F_t · d / 2000.
pub fn torque_at_diameter_nm(force_n: f64, diameter_mm: f64) -> f64 {
    force_n * diameter_mm / N_PER_NM_PER_MM_DIAMETER
}

/// The mean-stress factor of an idler's (a planet's) reversed bending: σ_FP takes 0.7 of σ_FE
/// (ISO 6336-3:2006, idler gears; ISO 6336-5:2003 gives the same 0.7 of σ_Flim for fully
/// reversed loading). The drivetrain's `planetary.idler_bending_factor` defaults to it; a gear
/// pair and the library's default input take it as it is.
pub const IDLER_BENDING_FACTOR: f64 = 0.7;

/// The steering motor rotor's moment of inertia, kg·m², when the design gives none: assumed
/// (no source; a 40 kW permanent-magnet motor's rotor is of this order). The simulation's
/// `simulation.steering_rotor_inertia_kgm2` and clutch 2's driven side default to it.
pub const ASSUMED_STEERING_ROTOR_INERTIA_KGM2: f64 = 0.03;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn paper_power_constant_is_30000_over_pi() {
        // The paper's Eq. (5) divides T·n by 9549; 30 000/π = 9549.297.
        assert_relative_eq!(power_kw(1.0, 1.0) * 9549.297, 1.0, max_relative = 1e-6);
    }

    #[test]
    fn power_and_torque_round_trip() {
        // Table 2: 40 kW at 150 N·m is reached at 40 000/(150·π/30) = 2546.5 1/min.
        assert_relative_eq!(speed_from_power_rpm(40.0, 150.0), 2546.479, epsilon = 1e-3);
        assert_relative_eq!(torque_from_power_nm(40.0, 2546.479), 150.0, epsilon = 1e-4);
    }

    #[test]
    fn load_cycles_by_hand() {
        // 1500 1/min for 10 000 h: 60 · 1500 · 10 000 = 9 · 10^8 cycles, and back.
        assert_relative_eq!(load_cycles(1500.0, 10_000.0), 9.0e8);
        assert_relative_eq!(hours_for_cycles(9.0e8, 1500.0), 10_000.0);
    }

    #[test]
    fn tangential_force_by_hand() {
        // 500 N·m on a 100 mm circle: the lever is 0.05 m, so F = 500 / 0.05 = 10 000 N; back.
        assert_relative_eq!(tangential_force_n(500.0, 100.0), 10_000.0);
        assert_relative_eq!(torque_at_diameter_nm(10_000.0, 100.0), 500.0);
        // 1 h = 60 min · 60 s; 1 m² = (1000 mm)²; 1 kg/m³ = 1 kg / (1000 mm)³.
        assert_relative_eq!(S_PER_H, 60.0 * 60.0);
        assert_relative_eq!(MM2_PER_M2, MM_PER_M * MM_PER_M);
        assert_relative_eq!(KG_MM3_PER_KG_M3, 1.0 / (MM_PER_M * MM_PER_M * MM_PER_M));
    }

    #[test]
    fn speeds_by_hand_in_the_order_the_formulas_wrote() {
        // 60 1/min is one revolution a second: 2π rad/s. A 100 mm circle (π · 100 mm) at
        // 600 1/min moves π · 100 · 600 mm/min = π · 100 · 600 / 60 000 m/s = π m/s.
        assert_relative_eq!(rev_per_min_to_rad_s(60.0), 2.0 * PI, max_relative = 1e-15);
        assert_relative_eq!(circumferential_speed_m_s(PI * 100.0, 600.0), PI, max_relative = 1e-15);
        // The mesh loss and K_v wrote n·π/30 and π d n / 60 000 inline; the named conversions
        // keep those bits (n·2π/60 rounds as n·π/30: doubling is exact), which the outputs'
        // byte-identity relies on. rpm_to_rad_s, n / (30/π), differs in the last bit for some n.
        let mut last_bit_differs = false;
        for n in [1.0, 7.3, 344.0, 1234.567, 2546.479, 9000.0, 1e-3, 3.3e5] {
            assert_eq!(rev_per_min_to_rad_s(n).to_bits(), (n * PI / 30.0).to_bits(), "{n}");
            assert_eq!(circumferential_speed_m_s(PI * 57.0, n).to_bits(), (PI * 57.0 * n / 60_000.0).to_bits(), "{n}");
            last_bit_differs |= rpm_to_rad_s(n).to_bits() != (n * PI / 30.0).to_bits();
        }
        assert!(last_bit_differs, "rpm_to_rad_s could replace rev_per_min_to_rad_s");
    }
}
