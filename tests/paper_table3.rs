//! Validation against the paper's Table 3 (dynamic and stationary steering torque, speed and
//! power of both motors): every one of its 70 cells, from designs/ngw.toml.
//!
//! Tolerances follow the printed digits: integers ±0.5, one decimal ±0.05. The V column is
//! truncated, not rounded, in the paper (0.26 m · 1.309 rad/s = 1.2253 km/h prints as 1.22,
//! 13 m · 1.309 = 61.26 km/h as 61.2), so V is checked as paper <= ours < paper + one unit.
//! Cells the physics does not reproduce keep the paper's value beside ours and the reason;
//! ours is then a hand calculation written out in the row.

mod common;

use coupler_design::vehicle::steering::LoadCase;

#[derive(Debug, Clone, Copy)]
enum Cell {
    /// Printed rounded to a step: |ours − paper| <= step / 2.
    Round(f64, f64),
    /// Printed truncated to a step: paper <= ours < paper + step.
    Trunc(f64, f64),
    /// The paper's value is not reproduced: ours must equal the hand value within 0.1 %, and
    /// must differ from the paper's by more than its rounding.
    Differs { paper: f64, hand: f64, step: f64, reason: &'static str },
}

fn check(case: &str, col: &str, cell: Cell, ours: f64) {
    match cell {
        Cell::Round(paper, step) => assert!(
            (ours - paper).abs() <= step / 2.0 + 1e-9,
            "{case} {col}: ours {ours:.4}, Table 3 prints {paper} (±{})",
            step / 2.0
        ),
        Cell::Trunc(paper, step) => assert!(
            ours >= paper - 1e-9 && ours < paper + step,
            "{case} {col}: ours {ours:.4}, Table 3 prints {paper} (truncated to {step})"
        ),
        Cell::Differs { paper, hand, step, reason } => {
            assert!(
                (ours - hand).abs() <= 1e-3 * hand.abs().max(1.0),
                "{case} {col}: ours {ours:.4}, hand calculation {hand:.4} ({reason})"
            );
            assert!(
                (ours - paper).abs() > step / 2.0,
                "{case} {col}: now matches Table 3's {paper}; drop the difference note ({reason})"
            );
        }
    }
}

fn row(l: &LoadCase, cells: [Cell; 7]) {
    let ours = [
        l.outer.motor_torque_nm,
        l.inner.motor_torque_nm,
        l.outer.motor_speed_rpm,
        l.inner.motor_speed_rpm,
        l.outer.motor_power_kw,
        l.inner.motor_power_kw,
        l.speed_kmh,
    ];
    let cols = ["T_L", "T_R", "n_L", "n_R", "P_L", "P_R", "V"];
    for i in 0..7 {
        check(&l.name, cols[i], cells[i], ours[i]);
    }
}

use Cell::{Round, Trunc};
const T: f64 = 1.0; // torque printed to 1 N·m
const N: f64 = 1.0; // speed printed to 1 1/min
const P: f64 = 0.1; // power printed to 0.1 kW

/// Hand calculation of the 0.5 B dynamic row (Eq. (3) with R_R = 0 at R = B/2):
/// μ = 1/(0.925 + 0.15·0.5) = 1.0; M_μ = 1.0·2000·9.81·1.7/4 = 8338.5 N·m;
/// R_L = 0.04·2000·9.81/2 = 392.4 N; δ m R dω/dt = 1.5·2000·0.65·1.309 = 2552.55 N;
/// J dω/dt = 3000·1.309 = 3927 N·m.
/// F_L − F_R = R_L + δ m R dω/dt = 2944.95 N; F_L + F_R = R_L + 2 (M_μ + J dω/dt)/B = 19262.4 N;
/// F_L = 11103.7 N, F_R = 8158.7 N; T = F · 0.15/(6.35 · 0.9): T_L = 291.44, T_R = 214.14 N·m;
/// P_L = 291.44 · 687.9 / 9549.3 = 20.99 kW.
const DYN_05B_T_L: f64 = 11103.675 * 0.15 / (6.35 * 0.9);
const DYN_05B_T_R: f64 = 8158.725 * 0.15 / (6.35 * 0.9);
const DYN_05B_REASON: &str = "Table 3 prints 258/181 N·m: their difference (77) agrees with Eq. (3) (ours 77.3), \
     but their sum (439) is 67 N·m below Eq. (3) with the μ and yaw acceleration that reproduce the other dynamic rows; \
     no single yaw acceleration gives both (difference → 1.30 rad/s², sum → 0.76 rad/s²)";

#[test]
fn table_3_dynamic_rows() {
    let a = common::ngw();
    let l = |name: &str| a.load_cases.iter().find(|l| l.name == name).expect(name).clone();
    // Table 3, "Dynamic", R = 0: 272 272 344 344 9.8 9.8 0
    row(
        &l("0 B dynamic"),
        [
            Round(272.0, T),
            Round(272.0, T),
            Round(344.0, N),
            Round(344.0, N),
            Round(9.8, P),
            Round(9.8, P),
            Round(0.0, 0.01),
        ],
    );
    // Table 3, "Dynamic", R = 0.2 B: 279 252 482 206 14.1 5.5 1.22
    row(
        &l("0.2 B dynamic"),
        [
            Round(279.0, T),
            Round(252.0, T),
            Round(482.0, N),
            Round(206.0, N),
            Round(14.1, P),
            Round(5.5, P),
            Trunc(1.22, 0.01),
        ],
    );
    // Table 3, "Dynamic", R = 0.5 B: 258 181 688 0 18.6 0 3.06
    let hand_n_l = common::hand_speed_rpm(1.3);
    row(
        &l("0.5 B dynamic"),
        [
            Cell::Differs { paper: 258.0, hand: DYN_05B_T_L, step: T, reason: DYN_05B_REASON },
            Cell::Differs { paper: 181.0, hand: DYN_05B_T_R, step: T, reason: DYN_05B_REASON },
            Round(688.0, N),
            Round(0.0, N),
            Cell::Differs {
                paper: 18.6,
                hand: DYN_05B_T_L * hand_n_l * std::f64::consts::PI / 30.0 / 1000.0,
                step: P,
                reason: DYN_05B_REASON,
            },
            Round(0.0, P),
            Trunc(3.06, 0.01),
        ],
    );
}

#[test]
fn table_3_stationary_rows() {
    let a = common::ngw();
    let l = |name: &str| a.load_cases.iter().find(|l| l.name == name).expect(name).clone();
    // Table 3, "Stationary" rows: T_L T_R n_L n_R P_L P_R V
    row(
        &l("0 B steady"),
        [
            Round(192.0, T),
            Round(192.0, T),
            Round(344.0, N),
            Round(344.0, N),
            Round(6.9, P),
            Round(6.9, P),
            Round(0.0, 0.01),
        ],
    );
    row(
        &l("0.2 B steady"),
        [
            Round(187.0, T),
            Round(187.0, T),
            Round(482.0, N),
            Round(206.0, N),
            Round(9.4, P),
            Round(4.0, P),
            Trunc(1.22, 0.01),
        ],
    );
    row(
        &l("0.5 B steady"),
        [
            Round(179.0, T),
            Round(168.0, T),
            Round(688.0, N),
            Round(0.0, N),
            Round(12.9, P),
            Round(0.0, P),
            Trunc(3.06, 0.01),
        ],
    );
    row(
        &l("2 B steady"),
        [
            Round(148.0, T),
            Round(-127.0, T),
            Round(1720.0, N),
            Round(1032.0, N),
            Round(26.6, P),
            Round(-13.7, P),
            Trunc(12.2, 0.1),
        ],
    );
    // 5 B: the paper prints n_L = 3096 and n_R = 3784, swapped: the outer track is the faster
    // (Eq. (4): ω (R + B/2) = 1.309 · 7.15 m/s for the outer, 1.309 · 5.85 for the inner), and
    // the paper's own P_L = 43.9 kW = 111 · 3784 / 9549 uses 3784 for the outer side.
    const SWAP: &str = "Table 3 prints the 5 B speeds in swapped columns; its P_L = 111 · 3784/9549 = 43.9 kW uses 3784 for the outer side";
    row(
        &l("5 B steady"),
        [
            Round(111.0, T),
            Round(-90.0, T),
            Cell::Differs { paper: 3096.0, hand: common::hand_speed_rpm(6.5 + 0.65), step: N, reason: SWAP },
            Cell::Differs { paper: 3784.0, hand: common::hand_speed_rpm(6.5 - 0.65), step: N, reason: SWAP },
            Round(43.9, P),
            Round(-29.2, P),
            Trunc(30.6, 0.1),
        ],
    );
    row(
        &l("8 B steady"),
        [
            Round(90.0, T),
            Round(-69.0, T),
            Round(5847.0, N),
            Round(5159.0, N),
            Round(54.8, P),
            Round(-37.2, P),
            Trunc(49.0, 0.1),
        ],
    );
    row(
        &l("10 B steady"),
        [
            Round(80.0, T),
            Round(-59.0, T),
            Round(7223.0, N),
            Round(6535.0, N),
            Round(60.3, P),
            Round(-40.5, P),
            Trunc(61.2, 0.1),
        ],
    );
}

#[test]
fn table_3_has_all_ten_rows() {
    // 10 rows × 7 columns = the 70 cells above.
    assert_eq!(common::ngw().load_cases.len(), 10);
}

#[test]
fn stationary_torques_by_hand() {
    // Hand calculation, 0 B steady (Eq. (3), dv/dt = dω/dt = 0, F_L = F_R):
    // μ = 1/0.925 = 1.08108; M_μ = 1.08108 · 2000 · 9.81 · 1.7/4 = 9014.6 N·m;
    // F = f m g/2 + M_μ/B = 392.4 + 6934.3 = 7326.7 N; T = 7326.7 · 0.15/(6.35 · 0.9) = 192.30 N·m.
    let a = common::ngw();
    let l = &a.load_cases[3];
    approx::assert_relative_eq!(l.steering_resistance_moment_nm, 9014.59, epsilon = 0.01);
    approx::assert_relative_eq!(l.outer.force_n, 7326.70, epsilon = 0.01);
    approx::assert_relative_eq!(l.outer.motor_torque_nm, 192.30, epsilon = 0.01);
    // 2 B steady (Eq. (6)): μ = 1/(0.925 + 0.3) = 0.81633; M_μ = 6807.3 N·m; M_μ/B = 5236.4 N;
    // F_L = 392.4 + 5236.4 = 5628.8 N (T_L = 147.73); the inner brakes with
    // 5236.4 − 392.4 = 4844.0 N (T_R = −127.13).
    let l = &a.load_cases[6];
    approx::assert_relative_eq!(l.outer.motor_torque_nm, 147.73, epsilon = 0.01);
    approx::assert_relative_eq!(l.inner.motor_torque_nm, -127.13, epsilon = 0.01);
    assert_eq!(l.equation, "Eq. (6)");
}
