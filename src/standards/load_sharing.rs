//! The usual load sharing factor K_γ of a planetary stage by its number of planets.
//!
//! ISO 6336-1:2006 defines K_γ (the share of the heaviest loaded of several load paths, in
//! σ_H and σ_F: ISO 6336-2:2006 Eq. (4), ISO 6336-3:2006 Eq. (1)) but does not tabulate it for
//! planetary gears. The values here are those of AGMA 6123-B06 (Table 5, mesh load factor of
//! the heaviest loaded planet, application level 1: typical values without load-sharing
//! measurements), as used in ISO 6336 practice for planetary stages; they are not values of
//! ISO 6336. With three planets and a floating member the load divides statically, so K_γ = 1.

/// The source of `usual_k_gamma`, for notes and reports.
pub const USUAL_K_GAMMA_SOURCE: &str =
    "usual values of AGMA 6123-B06 Table 5, application level 1; ISO 6336-1:2006 tabulates none";

/// The usual K_γ for `planets` planets (AGMA 6123-B06 Table 5, application level 1): 1.0 up to
/// 3 planets, 1.25, 1.35, 1.44, 1.47 for 4 to 7, 1.5 for 8 and more.
pub(crate) fn usual_k_gamma(planets: u32) -> f64 {
    match planets {
        0..=3 => 1.0,
        4 => 1.25,
        5 => 1.35,
        6 => 1.44,
        7 => 1.47,
        _ => 1.5,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_rises_with_the_planets() {
        let v: Vec<f64> = (1..=10).map(usual_k_gamma).collect();
        assert!(v.windows(2).all(|w| w[1] >= w[0]));
        assert_eq!((usual_k_gamma(3), usual_k_gamma(4), usual_k_gamma(12)), (1.0, 1.25, 1.5));
    }
}
