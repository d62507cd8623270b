//! Waves: dispersion, encounter frequency, spectra and their discretisation.
//!
//! # Heading convention
//! The heading μ is the angle between the ship's course and the direction in which the waves
//! travel: μ = 0° following seas (waves from astern), 90° beam seas from port, 180° head seas.
//! In ship axes the waves travel along `(cos μ, −sin μ)`, so for 0° < μ < 180° they come from
//! port. The encounter frequency is `ω_e = ω − ω²·U·cos μ / g` (deep water). With the paper's
//! case (13.18 s, 24 kn, μ = 135°) this gives the paper's encounter period of 9.25 s; the
//! paper's text calls 135° "stern quartering, head seas 0°", which its own numbers contradict.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

/// One knot in m/s.
pub const KNOT: f64 = 1852.0 / 3600.0;

/// Deep-water wave number `k = ω²/g`, rad/m.
pub fn wave_number(omega: f64, g: f64) -> f64 {
    omega * omega / g
}

/// Encounter frequency `ω_e = ω − ω²·U·cos μ / g`, rad/s (may be negative in following seas).
pub fn encounter_frequency(omega: f64, speed: f64, heading: f64, g: f64) -> f64 {
    omega - omega * omega * speed * heading.cos() / g
}

/// One regular wave component: elevation `a·cos(k·r − ω_e·t + ε)` at ship point r.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveComponent {
    /// Amplitude, m.
    pub amplitude: f64,
    /// Wave (absolute) frequency ω, rad/s.
    pub omega: f64,
    /// Phase ε, rad.
    pub phase: f64,
}

/// A wave spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Spectrum {
    /// Pierson–Moskowitz / Bretschneider (two-parameter, ITTC):
    /// `S(ω) = 5/16·Hs²·ω_p⁴·ω⁻⁵·exp(−5/4·(ω_p/ω)⁴)`.
    PiersonMoskowitz {
        /// Significant wave height, m.
        hs: f64,
        /// Peak period, s.
        tp: f64,
    },
    /// JONSWAP: the same shape times the peak enhancement `γ^r`,
    /// `r = exp(−(ω − ω_p)²/(2σ²ω_p²))`, σ = 0.07 below and 0.09 above the peak, scaled so that
    /// its zeroth moment is `Hs²/16`.
    Jonswap {
        /// Significant wave height, m.
        hs: f64,
        /// Peak period, s.
        tp: f64,
        /// Peak enhancement factor γ (1 gives Pierson–Moskowitz).
        gamma: f64,
    },
}

impl Spectrum {
    /// Peak frequency, rad/s.
    pub fn peak_frequency(&self) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz { tp, .. } | Spectrum::Jonswap { tp, .. } => std::f64::consts::TAU / tp,
        }
    }
    /// Significant wave height, m.
    pub fn hs(&self) -> f64 {
        match *self {
            Spectrum::PiersonMoskowitz { hs, .. } | Spectrum::Jonswap { hs, .. } => hs,
        }
    }

    fn shape(&self, omega: f64) -> f64 {
        let wp = self.peak_frequency();
        let pm = 5.0 / 16.0 * wp.powi(4) * omega.powi(-5) * (-1.25 * (wp / omega).powi(4)).exp();
        match *self {
            Spectrum::PiersonMoskowitz { .. } => pm,
            Spectrum::Jonswap { gamma, .. } => {
                let sigma = if omega <= wp { 0.07 } else { 0.09 };
                let r = (-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
                pm * gamma.powf(r)
            }
        }
    }

    /// Spectral density S(ω), m²·s/rad, normalised so that ∫S dω = Hs²/16.
    pub fn density(&self, omega: f64) -> f64 {
        self.density_with(omega, self.unit_m0())
    }

    fn density_with(&self, omega: f64, unit_m0: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        self.hs().powi(2) * self.shape(omega) / unit_m0
    }

    /// 16·∫ shape dω for Hs = 1 (1 for Pierson–Moskowitz): Simpson's rule in ln ω over
    /// 0.2..60 ω_p, outside which the shape holds less than 1e-7 of the energy.
    fn unit_m0(&self) -> f64 {
        let wp = self.peak_frequency();
        let (a, b, n) = ((0.2 * wp).ln(), (60.0 * wp).ln(), 20_000usize);
        let h = (b - a) / n as f64;
        let f = |x: f64| {
            let w = x.exp();
            self.shape(w) * w
        };
        let sum: f64 = (0..=n)
            .map(|i| {
                let c = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                c * f(a + i as f64 * h)
            })
            .sum();
        16.0 * sum * h / 3.0
    }

    /// The band the discretisation covers: 0.5·ω_p to 4·ω_p, which holds all but 0.49 % of a
    /// Pierson–Moskowitz spectrum's energy (closed form: 1 − (e^(−1.25/4⁴) − e^(−1.25·2⁴)))
    /// and all but 0.32 % of a JONSWAP spectrum's with γ = 3.3 (numerical quadrature).
    pub fn band(&self) -> (f64, f64) {
        let wp = self.peak_frequency();
        (0.5 * wp, 4.0 * wp)
    }

    /// `n` components with seeded random phases. The band is cut into `n` equal bins and each
    /// component's frequency is drawn uniformly inside its bin, so that the sum never repeats
    /// (equal spacing Δω would repeat every 2π/Δω); its amplitude is `√(2·S(ω)·Δω)`. The same
    /// seed gives bit-identical components on every platform (ChaCha8).
    pub fn discretise(&self, n: usize, seed: u64) -> Vec<WaveComponent> {
        let (a, b) = self.band();
        let dw = (b - a) / n as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut uniform = move || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let norm = self.unit_m0();
        (0..n)
            .map(|i| {
                let omega = a + (i as f64 + uniform()) * dw;
                let phase = std::f64::consts::TAU * uniform();
                WaveComponent { amplitude: (2.0 * self.density_with(omega, norm) * dw).sqrt(), omega, phase }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectra_integrate_to_hs_squared_over_16() {
        for s in [Spectrum::PiersonMoskowitz { hs: 4.0, tp: 10.0 }, Spectrum::Jonswap { hs: 4.0, tp: 10.0, gamma: 3.3 }]
        {
            let (a, b, n) = (0.01, 20.0, 400_000);
            let h = (b - a) / n as f64;
            let norm = s.unit_m0();
            let m0: f64 = (0..n).map(|i| s.density_with(a + (i as f64 + 0.5) * h, norm)).sum::<f64>() * h;
            assert!((4.0 * m0.sqrt() / 4.0 - 1.0).abs() < 1e-4, "{s:?}: Hs {}", 4.0 * m0.sqrt());
        }
    }

    #[test]
    fn pierson_moskowitz_has_the_closed_form_normalisation() {
        // For PM the shape integrates to Hs²/16 analytically: the numeric factor must be 1.
        let s = Spectrum::PiersonMoskowitz { hs: 1.0, tp: 8.0 };
        assert!((s.unit_m0() - 1.0).abs() < 1e-6, "{}", s.unit_m0());
        // And the discretised band keeps all but a fraction of a per cent of the energy.
        let m0: f64 = s.discretise(400, 7).iter().map(|c| c.amplitude * c.amplitude / 2.0).sum();
        assert!((m0 * 16.0 - 1.0).abs() < 0.01, "{}", m0 * 16.0);
    }
}
