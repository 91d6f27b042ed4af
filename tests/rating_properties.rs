//! Property tests of the rating: safety falls as torque rises, and no factor is NaN, for the
//! paper's stage at any torque and speed.

mod common;

use coupler_design::rating::planetary::rate;
use coupler_design::vehicle::coupling::{Mode, OperatingPoint};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn safety_falls_as_torque_rises(t in 20.0f64..600.0, factor in 1.05f64..3.0, n in 50.0f64..6000.0) {
        let a = common::ngw();
        let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.as_ref().unwrap();
        // One case, one side, at two torques; the same speed and cycles.
        let mut case = a.couplings[6].clone(); // 2 B steady: ring held, a fatigue share
        let run = |torque: f64, case: &mut coupler_design::vehicle::coupling::CaseCoupling| {
            case.outer.sun_torque_nm = torque;
            case.outer.propulsion = OperatingPoint { torque_nm: torque, speed_rpm: n, power_kw: 0.0 };
            case.outer.ring_speed_rpm = 0.0;
            case.outer.mode = Mode::None;
            case.inner.sun_torque_nm = 0.0;
            let mut d = a.design.clone();
            d.load_cases = vec![a.design.load_cases[6].clone()];
            rate(&d, g, std::slice::from_ref(case))
        };
        let lo = run(t, &mut case);
        let hi = run(t * factor, &mut case);
        prop_assert_eq!(lo.rows.len(), hi.rows.len());
        for (l, h) in lo.rows.iter().zip(&hi.rows) {
            prop_assert!(h.s_h < l.s_h, "{} {}: S_H {} -> {}", l.mesh, l.gear, l.s_h, h.s_h);
            prop_assert!(h.s_f < l.s_f, "{} {}: S_F {} -> {}", l.mesh, l.gear, l.s_f, h.s_f);
            for (k, v) in l.factors.iter().chain(h.factors.iter()) {
                prop_assert!(v.is_finite(), "{k} = {v}");
            }
        }
    }
}
