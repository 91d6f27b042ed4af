//! Speeds of the NGW members from the Willis equation:
//! (n_sun − n_carrier) / (n_ring − n_carrier) = −z_ring / z_sun, and the planet's speed relative
//! to the carrier (n_planet − n_carrier) = −(n_sun − n_carrier) z_sun / z_planet.

use serde::Serialize;

use crate::design::Teeth;

/// Speeds of all members, signed, 1/min.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Speeds {
    /// Sun.
    pub sun_rpm: f64,
    /// Ring.
    pub ring_rpm: f64,
    /// Carrier.
    pub carrier_rpm: f64,
    /// Planet, absolute.
    pub planet_rpm: f64,
    /// Planet relative to the carrier (sets its load cycles).
    pub planet_relative_rpm: f64,
    /// Sun relative to the carrier.
    pub sun_relative_rpm: f64,
    /// Ring relative to the carrier.
    pub ring_relative_rpm: f64,
}

/// Member speeds for given sun and ring speeds.
pub fn speeds(t: Teeth, sun_rpm: f64, ring_rpm: f64) -> Speeds {
    let (zs, zp, zr) = (f64::from(t.sun), f64::from(t.planet), f64::from(t.ring));
    let carrier = (zs * sun_rpm + zr * ring_rpm) / (zs + zr); // Willis: n_s + k n_r = (1 + k) n_c
    let planet_rel = -(sun_rpm - carrier) * zs / zp;
    Speeds {
        sun_rpm,
        ring_rpm,
        carrier_rpm: carrier,
        planet_rpm: carrier + planet_rel,
        planet_relative_rpm: planet_rel,
        sun_relative_rpm: sun_rpm - carrier,
        ring_relative_rpm: ring_rpm - carrier,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn paper_stage_with_the_ring_held() {
        // 17/37/91, ring held, sun at 6.353·100: carrier 100 1/min; planet relative
        // −(635.29 − 100)·17/37 = −245.95 1/min; the ring relative −100, and the planet's
        // pitch speed on the ring equals its speed on the sun: 245.95·37 = 535.29·17 = 100·91.
        let t = Teeth { sun: 17, planet: 37, ring: 91 };
        let s = speeds(t, 100.0 * 108.0 / 17.0, 0.0);
        assert_relative_eq!(s.carrier_rpm, 100.0, epsilon = 1e-9);
        assert_relative_eq!(s.planet_relative_rpm, -(108.0 / 17.0 * 100.0 - 100.0) * 17.0 / 37.0, epsilon = 1e-9);
        assert_relative_eq!(s.planet_relative_rpm.abs() * 37.0, s.ring_relative_rpm.abs() * 91.0, epsilon = 1e-9);
    }
}
