//! Acceptance tests of the ship-motion sources (issue 4).

use std::f64::consts::{PI, TAU};

use lashsim_seakeeping::waves::encounter_frequency;
use lashsim_seakeeping::{
    Decay, DeckPoint, Harmonic, HarmonicDof, KNOT, MotionSource, Oscillator, Ramp, RaoTable, Replay, Response,
    ShipMotion, ShipResponseModel, Spectrum, WaveComponent, WaveMotion, dof,
};
use nalgebra::Vector3;

const G: f64 = 9.81;

fn paper_ship(quadratic_roll: f64) -> ShipResponseModel {
    ShipResponseModel {
        roll: Oscillator { period: 10.0, damping_ratio: 0.05, quadratic: quadratic_roll, added_mass_fraction: 0.0 },
        pitch: Oscillator { period: 8.5, damping_ratio: 0.3, quadratic: 0.0, added_mass_fraction: 0.0 },
        heave: Oscillator { period: 5.5, damping_ratio: 0.3, quadratic: 0.0, added_mass_fraction: 0.0 },
        length: 111.8,
        breadth: 18.9,
        draught: 4.9,
    }
}

/// One regular wave of amplitude `a` (m), frequency `omega` (rad/s) and `phase`, met at
/// heading `mu` (rad) and speed `u` (m/s), through `response`, after a `ramp_s` start.
fn regular_wave(response: Response, a: f64, omega: f64, phase: f64, mu: f64, u: f64, ramp_s: f64) -> MotionSource {
    MotionSource::Waves(WaveMotion {
        components: vec![WaveComponent { amplitude: a, omega, phase }],
        heading: mu,
        speed: u,
        response,
        ramp: Ramp { duration: ramp_s },
        gravity: G,
    })
}

fn series(source: &MotionSource, step: f64, duration: f64) -> Vec<ShipMotion> {
    let mut g = source.generator(step).unwrap();
    (0..=(duration / step).round() as u64).map(|k| g.sample(k).unwrap()).collect()
}

/// Acceptance 1: the paper's case meets the waves every 9.25 s.
#[test]
fn the_papers_case_has_an_encounter_period_of_9_25_s() {
    let we = encounter_frequency(TAU / 13.18, 24.0 * KNOT, 135f64.to_radians(), G);
    let te = TAU / we;
    assert!((te - 9.25).abs() < 0.01, "T_e = {te}");
    // Head seas shorten the encounter period, slow following seas lengthen it.
    assert!(TAU / encounter_frequency(TAU / 13.18, 24.0 * KNOT, PI, G) < te);
    assert!(TAU / encounter_frequency(TAU / 13.18, 5.0 * KNOT, 0.0, G) > 13.18);
}

/// Up-crossing times (linear interpolation) and positive peaks of one coordinate.
fn crossings_and_peaks(samples: &[ShipMotion], d: usize) -> (Vec<f64>, Vec<f64>) {
    let mut ups = Vec::new();
    let mut peaks = Vec::new();
    for w in samples.windows(3) {
        let (a, b, c) = (w[0].disp[d], w[1].disp[d], w[2].disp[d]);
        if a < 0.0 && b >= 0.0 {
            ups.push(w[0].t + (w[1].t - w[0].t) * (-a) / (b - a));
        }
        if b > a && b >= c && b > 0.0 {
            // Parabola through the three samples for the peak value.
            let denom = a - 2.0 * b + c;
            peaks.push(if denom != 0.0 { b - (a - c).powi(2) / (8.0 * denom) } else { b });
        }
    }
    (ups, peaks)
}

/// Acceptance 2: free decay has the paper's periods, and the logarithmic decrement gives back
/// the damping ratio (quadratic damping off: the decrement measures the linear part).
#[test]
fn free_decay_has_the_natural_periods_and_damping() {
    let model = paper_ship(0.0);
    for (d, initial, osc) in [(dof::ROLL, 10f64.to_radians(), model.roll), (dof::PITCH, 3f64.to_radians(), model.pitch)]
    {
        let (roll, pitch) = if d == dof::ROLL { (initial, 0.0) } else { (0.0, initial) };
        let src = MotionSource::Decay(Decay { model, roll, pitch, heave: 0.0 });
        let s = series(&src, 0.01, 60.0);
        let (ups, peaks) = crossings_and_peaks(&s, d);
        assert!(ups.len() >= 2 && peaks.len() >= 2, "{} crossings, {} peaks", ups.len(), peaks.len());
        let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
        assert!((period / osc.period - 1.0).abs() < 0.01, "{}: period {period} s vs {}", dof::NAMES[d], osc.period);
        let delta = (peaks[0] / peaks[1]).ln();
        let zeta = delta / (4.0 * PI * PI + delta * delta).sqrt();
        assert!((zeta / osc.damping_ratio - 1.0).abs() < 0.05, "{}: ζ {zeta} vs {}", dof::NAMES[d], osc.damping_ratio);
        eprintln!("{} decay: period {period:.4} s, ζ {zeta:.4}", dof::NAMES[d]);
    }
}

/// The wave as a raft the size of the waterplane would see it, by quadrature on a grid: the
/// least-squares plane through the elevation `ζ = a·e^{−kT/2}·cos(ψ − k·r)` over
/// `|x| ≤ L/2, |y| ≤ B/2` (its mean is the heave, its slopes the roll and pitch: on a
/// symmetric rectangle the three fits decouple into `∫ζ/A`, `∫y·ζ/∫y²`, `∫x·ζ/∫x²`), and the
/// mean and lever-weighted slope of the horizontal particle displacement
/// `ξ = a·e^{−kT/2}·sin(ψ − k·r)` along the wave's direction. A second formulation of
/// [`ShipResponseModel::excitation`]'s closed forms: sums over 400 × 100 points, no sinc.
/// Returns surge, sway, heave, roll, pitch, yaw at phase ψ.
fn plane_fit(m: &ShipResponseModel, a: f64, omega: f64, mu: f64, psi: f64) -> [f64; 6] {
    let k = omega * omega / G;
    let (kx, ky) = (k * mu.cos(), -k * mu.sin());
    let amp = a * (-k * m.draught / 2.0).exp();
    let (nx, ny) = (400, 100);
    let mut s = [0.0f64; 8]; // Σζ, Σyζ, Σy², Σxζ, Σx², Σξx, Σξy, Σx·ξy
    for i in 0..nx {
        let x = ((i as f64 + 0.5) / nx as f64 - 0.5) * m.length;
        for j in 0..ny {
            let y = ((j as f64 + 0.5) / ny as f64 - 0.5) * m.breadth;
            let phase = psi - kx * x - ky * y;
            let (zeta, xi) = (amp * phase.cos(), amp * phase.sin());
            let (xi_x, xi_y) = (xi * mu.cos(), -xi * mu.sin());
            for (acc, v) in s.iter_mut().zip([zeta, y * zeta, y * y, x * zeta, x * x, xi_x, xi_y, x * xi_y]) {
                *acc += v;
            }
        }
    }
    let n = (nx * ny) as f64;
    // Roll lowers starboard (−y) for positive φ: φ = ∂ζ/∂y; pitch lowers the bow: θ = −∂ζ/∂x;
    // yaw turns the bow to port (+y): ψ = ∂ξ_y/∂x.
    [s[5] / n, s[6] / n, s[0] / n, s[1] / s[2], -s[3] / s[4], s[7] / s[4]]
}

/// The built-in excitation is the plane fit of the wave over the waterplane, for every mode,
/// heading and wavelength from λ/L = 0.5 to 3 (and very long waves): each closed form checked
/// against the quadrature above, in phase (ψ = 0) and in quadrature (ψ = π/2).
#[test]
fn every_mode_sees_the_wave_averaged_over_the_waterplane() {
    let m = paper_ship(0.0);
    for lambda_over_l in [0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 50.0] {
        let k = TAU / (lambda_over_l * m.length);
        let omega = (k * G).sqrt();
        for mu_deg in [0.0f64, 30.0, 90.0, 135.0, 180.0, 250.0] {
            let mu = mu_deg.to_radians();
            let e = m.excitation(&WaveComponent { amplitude: 1.3, omega, phase: 0.0 }, mu, G);
            let sin_part = plane_fit(&m, 1.3, omega, mu, PI / 2.0);
            let cos_part = plane_fit(&m, 1.3, omega, mu, 0.0);
            // heave and yaw go with cos ψ, the others with sin ψ (and vanish at ψ = 0).
            let want = [sin_part[0], sin_part[1], cos_part[2], sin_part[3], sin_part[4], cos_part[5]];
            let got = [e.surge, e.sway, e.heave, e.roll, e.pitch, e.yaw];
            let scale = [1.3, 1.3, 1.3, 1.3 * k, 1.3 * k, 1.3 * k];
            for d in 0..6 {
                let tol = 2e-4 * scale[d];
                assert!(
                    (got[d] - want[d]).abs() <= tol,
                    "λ/L {lambda_over_l}, μ {mu_deg}°, {}: closed form {} vs quadrature {}",
                    dof::NAMES[d],
                    got[d],
                    want[d]
                );
                let other = if matches!(d, 2 | 5) { sin_part[d] } else { cos_part[d] };
                assert!(other.abs() <= tol, "{}: out-of-phase part {other}", dof::NAMES[d]);
            }
        }
    }
}

/// The paper's case (H 4.725 m, T 13.18 s, 135°): the roll excitation averaged along the
/// length is 1/1.156 of the unaveraged one (the issue's ×1.15): `G_L = sin b/b` with
/// `b = k·cos 45°·L/2 = 0.0232·0.707·55.9 = 0.9165`, `sin(0.9165)/0.9165 = 0.8655`, by hand.
#[test]
fn the_papers_roll_excitation_is_averaged_along_the_length() {
    let m = paper_ship(0.0);
    let omega = TAU / 13.18;
    let e = m.excitation(&WaveComponent { amplitude: 1.0, omega, phase: 0.0 }, 135f64.to_radians(), G);
    let short = ShipResponseModel { length: 1e-6, ..m };
    let e0 = short.excitation(&WaveComponent { amplitude: 1.0, omega, phase: 0.0 }, 135f64.to_radians(), G);
    assert!((e.roll / e0.roll - 0.8655).abs() < 5e-4, "{}", e.roll / e0.roll);
}

/// A body that moves with the water feels gravity and the water's acceleration together
/// normal to the wave surface: in beam seas long against the ship, at zero speed, the lateral
/// specific force on the deck is `a·ω²·(H − 1)·sin ψ` to first order (gravity tilted by the
/// roll `H·k·a`, less the sway acceleration `ω²·a` of the water), vanishing as the roll's
/// transfer function H → 1. So roll and sway must come with opposite signs, and in head seas
/// pitch and surge likewise. The closed form is written out here; H is the oscillator's.
#[test]
fn a_ship_in_long_waves_feels_no_side_force() {
    let model = paper_ship(0.0);
    let a = 1.0;
    for (mu_deg, axis, osc) in [(90.0f64, 1usize, model.roll), (180.0, 0, model.pitch)] {
        let period = 60.0;
        let omega = TAU / period;
        let src = regular_wave(Response::Model(model), a, omega, 0.0, mu_deg.to_radians(), 0.0, 60.0);
        let s = series(&src, 0.05, 1500.0);
        let tail = &s[s.len() - 1200..];
        let felt = tail
            .iter()
            .map(|m| {
                lashsim_seakeeping::ShipKinematics::from_motion(m, G).specific_force_at(&Vector3::zeros())[axis].abs()
            })
            .fold(0.0, f64::max);
        let wn = TAU / osc.period / (1.0 - osc.damping_ratio.powi(2)).sqrt();
        let h = nalgebra::Complex::new(wn * wn, 0.0)
            / nalgebra::Complex::new(wn * wn - omega * omega, 2.0 * osc.damping_ratio * wn * omega);
        // The averaging over the hull is 1 to 1e-4 at λ = 5.6 km; the depth factor e^{−kT/2} multiplies both.
        let k = omega * omega / G;
        let want = a * (-k * model.draught / 2.0).exp() * omega * omega * (h - 1.0).norm();
        let unbalanced = a * omega * omega;
        eprintln!("μ {mu_deg}: felt {felt:.3e} m/s², closed form {want:.3e}, gravity tilt alone {unbalanced:.3e}");
        assert!((felt - want).abs() < 0.05 * want + 1e-6, "μ {mu_deg}: {felt} vs {want}");
        assert!(felt < 0.1 * unbalanced);
    }
}

/// A WAMIT table of the built-in model's own zero-speed transfer functions at the given
/// periods and WAMIT headings: roll_eq = R·sin ψ = Re{−i·R·e^{iψ}}, heave_eq = Z·cos ψ, and
/// surge, sway and yaw following the water (transfer function 1).
fn model_rao_table(model: &ShipResponseModel, periods: &[f64], betas: &[f64]) -> std::sync::Arc<RaoTable> {
    let i = nalgebra::Complex::new(0.0, 1.0);
    let mut text = String::new();
    for &per in periods {
        let w = TAU / per;
        for &beta in betas {
            let e = model.excitation(&WaveComponent { amplitude: 1.0, omega: w, phase: 0.0 }, (-beta).to_radians(), G);
            let modes = [
                -i * e.surge,
                -i * e.sway,
                model.heave.transfer(w) * e.heave,
                -i * model.roll.transfer(w) * e.roll,
                -i * model.pitch.transfer(w) * e.pitch,
                nalgebra::Complex::new(e.yaw, 0.0),
            ];
            for (m, x) in modes.iter().enumerate() {
                text += &format!("{per} {beta} {} {} {} {} {}\n", m + 1, x.norm(), x.arg().to_degrees(), x.re, x.im);
            }
        }
    }
    std::sync::Arc::new(RaoTable::parse(&text, "model.4", 1.0).unwrap())
}

/// Acceptance 3: in a regular wave the steady roll, pitch and heave amplitudes are the linear
/// model's transfer function (written out here) times the raft's plane fit of the wave (the
/// quadrature above), and surge, sway and yaw move with the averaged water's acceleration.
#[test]
fn regular_wave_steady_state_matches_the_transfer_function() {
    let model = paper_ship(0.0);
    let (h, t, mu, u) = (4.725, 13.18, 135f64.to_radians(), 24.0 * KNOT);
    let a = h / 2.0;
    let omega = TAU / t;
    let src = regular_wave(Response::Model(model), a, omega, 0.3, mu, u, 20.0);
    let s = series(&src, 0.01, 600.0);
    let tail = &s[s.len() - 3000..];
    let amp = |d: usize| tail.iter().map(|m| m.disp[d].abs()).fold(0.0, f64::max);
    let we = omega - omega * omega * u * mu.cos() / G;
    let transfer = |o: &Oscillator| {
        let wn = TAU / o.period / (1.0 - o.damping_ratio.powi(2)).sqrt();
        wn * wn / ((wn * wn - we * we).powi(2) + (2.0 * o.damping_ratio * wn * we).powi(2)).sqrt()
    };
    let fit_sin = plane_fit(&model, a, omega, mu, PI / 2.0);
    let fit_cos = plane_fit(&model, a, omega, mu, 0.0);
    let roll = fit_sin[3].abs() * transfer(&model.roll);
    let pitch = fit_sin[4].abs() * transfer(&model.pitch);
    let heave = fit_cos[2].abs() * transfer(&model.heave);
    // Surge, sway and yaw: the water's acceleration met at ω_e, so the water's displacement
    // times (ω/ω_e)² (here 0.493: T_e = 9.254 s against T = 13.18 s).
    let follow = (omega / we).powi(2);
    // The encounter frequency written out above is the library's (a second formulation).
    assert!((we - encounter_frequency(omega, u, mu, G)).abs() < 1e-12, "{we}");
    for (d, want) in [
        (dof::ROLL, roll),
        (dof::PITCH, pitch),
        (dof::HEAVE, heave),
        (dof::SURGE, fit_sin[0].abs() * follow),
        (dof::SWAY, fit_sin[1].abs() * follow),
        (dof::YAW, fit_cos[5].abs() * follow),
    ] {
        let got = amp(d);
        eprintln!("{}: simulated {got:.5}, analytic {want:.5}", dof::NAMES[d]);
        assert!((got / want - 1.0).abs() < 0.01, "{}: {got} vs analytic {want}", dof::NAMES[d]);
    }
    // The paper's steep wave: the simulated roll about 7.6° (8.5° before the length averaging).
    let simulated = amp(dof::ROLL).to_degrees();
    assert!(simulated > 5.0 && simulated < 15.0, "{simulated}");
}

fn sea_with(components: Vec<WaveComponent>) -> MotionSource {
    MotionSource::Waves(WaveMotion {
        components,
        heading: 90f64.to_radians(),
        speed: 0.0,
        response: Response::Model(paper_ship(0.5)),
        ramp: Ramp { duration: 0.0 },
        gravity: G,
    })
}

const SPECTRUM: Spectrum = Spectrum::Jonswap { hs: 4.0, tp: 10.0, gamma: 3.3 };

/// Normalised (unbiased) autocorrelation of `x` at every lag, by FFT with zero padding.
fn autocorrelation(x: &[f64]) -> Vec<f64> {
    use rustfft::{FftPlanner, num_complex::Complex};
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let m = (2 * n).next_power_of_two();
    let mut buf: Vec<Complex<f64>> = (0..m).map(|i| Complex::new(if i < n { x[i] - mean } else { 0.0 }, 0.0)).collect();
    let mut planner = FftPlanner::new();
    planner.plan_fft_forward(m).process(&mut buf);
    for c in &mut buf {
        *c = Complex::new(c.norm_sqr(), 0.0);
    }
    planner.plan_fft_inverse(m).process(&mut buf);
    let r0 = buf[0].re;
    (0..n).map(|l| buf[l].re / r0 * n as f64 / (n - l) as f64).collect()
}

/// Welch periodogram: (frequency rad/s, power) with Hann windows, 50 % overlap.
fn welch(x: &[f64], dt: f64, seg: usize) -> Vec<(f64, f64)> {
    use rustfft::{FftPlanner, num_complex::Complex};
    let fft = FftPlanner::new().plan_fft_forward(seg);
    let w: Vec<f64> = (0..seg).map(|i| 0.5 - 0.5 * (TAU * i as f64 / seg as f64).cos()).collect();
    let mut acc = vec![0.0; seg / 2];
    let mut count = 0;
    let mut start = 0;
    while start + seg <= x.len() {
        let mut buf: Vec<Complex<f64>> = (0..seg).map(|i| Complex::new(x[start + i] * w[i], 0.0)).collect();
        fft.process(&mut buf);
        for (a, c) in acc.iter_mut().zip(&buf) {
            *a += c.norm_sqr();
        }
        count += 1;
        start += seg / 2;
    }
    acc.iter().enumerate().map(|(i, a)| (TAU * i as f64 / (seg as f64 * dt), a / count as f64)).collect()
}

/// Acceptance 4: a three-hour irregular sea has the spectrum's Hs and peak, never repeats, and
/// is reproducible from its seed.
#[test]
fn three_hours_of_irregular_sea() {
    let src = sea_with(SPECTRUM.discretise(200, 7));
    let dt = 0.5;
    let s = series(&src, dt, 3.0 * 3600.0);
    let eta: Vec<f64> = s.iter().map(|m| m.wave_elevation).collect();
    let mean = eta.iter().sum::<f64>() / eta.len() as f64;
    let m0 = eta.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / eta.len() as f64;
    let hs = 4.0 * m0.sqrt();
    eprintln!("Hs from 4√m₀: {hs:.4} m");
    assert!((hs / 4.0 - 1.0).abs() < 0.03, "Hs from 4√m₀ = {hs} m");

    // The spectral peak of the record: a Welch periodogram, band-averaged over one
    // five discretisation bins (a single line of a discrete spectrum is not a density).
    let p = welch(&eta, dt, 4096);
    let (lo, hi) = SPECTRUM.band();
    let bin = (hi - lo) / 200.0;
    let half = ((2.5 * bin) / (p[1].0 - p[0].0)).round() as usize;
    let smooth: Vec<(f64, f64)> =
        (half + 1..p.len() - half).map(|i| (p[i].0, p[i - half..=i + half].iter().map(|x| x.1).sum::<f64>())).collect();
    let peak = smooth.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
    let wp = SPECTRUM.peak_frequency();
    eprintln!("spectral peak {peak:.4} rad/s, ω_p {wp:.4}, bin {bin:.4}");
    assert!((peak - wp).abs() <= bin, "spectral peak at {peak:.4} rad/s, Tp's {wp:.4} ± {bin:.4}");

    // No repetition: the autocorrelation stays low at every lag from 5 minutes to 2 hours.
    let rho = autocorrelation(&eta);
    let worst = rho[(300.0 / dt) as usize..(7200.0 / dt) as usize].iter().fold(0.0f64, |a, r| a.max(r.abs()));
    eprintln!("largest autocorrelation beyond 5 min: {worst:.3}");
    // A narrow-band sea keeps a residual sample autocorrelation of a few tenths at long lags;
    // a repetition would bring it back near 1, as the control below shows.
    assert!(worst < 0.5, "the sea repeats: autocorrelation {worst}");
    // The check bites: the same spectrum on equally spaced frequencies repeats every 2π/Δω.
    let mut uniform = SPECTRUM.discretise(200, 7);
    let first = (lo / bin).round();
    for (i, c) in uniform.iter_mut().enumerate() {
        c.omega = (first + i as f64) * bin;
    }
    let c: Vec<f64> = series(&sea_with(uniform), dt, 3.0 * 3600.0).iter().map(|m| m.wave_elevation).collect();
    let rc = autocorrelation(&c);
    let repeat = (TAU / bin / dt).round() as usize;
    eprintln!(
        "control on equally spaced frequencies: autocorrelation {:.3} at {:.0} s",
        rc[repeat],
        repeat as f64 * dt
    );
    assert!(rc[repeat] > 0.9, "control autocorrelation at its period: {}", rc[repeat]);

    // Same seed: bit-identical; another seed: different.
    let bits = |seed: u64| -> Vec<u64> {
        series(&sea_with(SPECTRUM.discretise(200, seed)), dt, 600.0)
            .iter()
            .flat_map(|m| m.disp.iter().chain(&m.vel).chain(&m.acc).map(|x| x.to_bits()).collect::<Vec<_>>())
            .collect()
    };
    assert_eq!(bits(7), bits(7));
    assert_ne!(bits(7), bits(8));
}

fn write_rao() -> String {
    // Three periods, headings 0°, 90° and 180°, all six modes; each value unique.
    let mut text = String::from("# PER BETA I MOD PHA RE IM\n");
    for (pi, per) in [6.0, 10.0, 14.0].iter().enumerate() {
        for (hi, beta) in [0.0, 90.0, 180.0].iter().enumerate() {
            for mode in 1..=6 {
                let re = 0.1 * mode as f64 + 0.01 * pi as f64 + 0.001 * hi as f64;
                let im = -0.05 * mode as f64 + 0.02 * pi as f64;
                let m = (re * re + im * im).sqrt();
                let pha = im.atan2(re).to_degrees();
                text += &format!("{per:.4E} {beta:.4E} {mode} {m:.6E} {pha:.6E} {re:.6E} {im:.6E}\n");
            }
        }
    }
    text
}

/// Acceptance 5: a WAMIT `.4` file is read back; at a table point the interpolated RAO is the
/// table's value (rotations divided by ULEN).
#[test]
fn wamit_rao_file_round_trips_at_table_points() {
    let text = write_rao();
    let dir = std::env::temp_dir().join(format!("lashsim-rao-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ship.4");
    std::fs::write(&path, &text).unwrap();
    let ulen = 2.0;
    let table = RaoTable::parse(&std::fs::read_to_string(&path).unwrap(), "ship.4", ulen).unwrap();
    // WAMIT β = 90° is lashsim's μ = 270°; β = 180° is μ = 180° (head seas); β = 0 is μ = 0.
    for (pi, per) in [6.0f64, 10.0, 14.0].iter().enumerate() {
        for (hi, mu) in [(1usize, 270.0f64), (2, 180.0), (0, 0.0)] {
            let rao = table.at(TAU / per, mu.to_radians()).unwrap();
            for mode in 1..=6 {
                let re = 0.1 * mode as f64 + 0.01 * pi as f64 + 0.001 * hi as f64;
                let im = -0.05 * mode as f64 + 0.02 * pi as f64;
                let s = if mode >= 4 { 1.0 / ulen } else { 1.0 };
                let got = rao[mode - 1];
                assert!(
                    (got.re - re * s).abs() < 1e-9 && (got.im - im * s).abs() < 1e-9,
                    "per {per} μ {mu} mode {mode}: {got}"
                );
            }
        }
    }
    assert!(table.at(TAU / 20.0, 0.0).is_err(), "a period outside the table is refused");
    // Port–starboard mirror: μ = 90° is β = 270°, mirrored from β = 90° with sway, roll, yaw reversed.
    let m = table.at(TAU / 10.0, 90f64.to_radians()).unwrap();
    let p = table.at(TAU / 10.0, 270f64.to_radians()).unwrap();
    assert_eq!(m[2], p[2]);
    assert_eq!(m[3], -p[3]);
}

/// Acceptance 8 (RAO part): missing modes or headings are refused with file, line and reason.
#[test]
fn rao_files_with_missing_modes_or_headings_are_refused() {
    let text = write_rao();
    let missing_mode: String =
        text.lines().filter(|l| !l.starts_with("1.0000E1 9.0000E1 4 ")).map(|l| format!("{l}\n")).collect();
    assert!(missing_mode.len() < text.len());
    let e = RaoTable::parse(&missing_mode, "ship.4", 1.0).unwrap_err();
    assert!(e.reason.contains("mode 4 is missing at period 10 s, heading 90°"), "{e}");
    assert!(e.line > 0, "{e}");
    let missing_heading: String =
        text.lines().filter(|l| !l.starts_with("6.0000E0 1.8000E2")).map(|l| format!("{l}\n")).collect();
    assert!(missing_heading.len() < text.len());
    let e = RaoTable::parse(&missing_heading, "ship.4", 1.0).unwrap_err();
    assert!(e.reason.contains("heading 180° is missing at period 6 s"), "{e}");
    let e = RaoTable::parse("6.0 0.0 3 1.0 0.0 1.0\n", "short.4", 1.0).unwrap_err();
    assert!(e.to_string().starts_with("short.4:1: expected 7 fields"), "{e}");
}

/// Acceptance 6: the deck point's acceleration equals finite differences of its trajectory.
#[test]
fn deck_point_acceleration_matches_finite_differences() {
    let mut dofs = [None; 6];
    let motions =
        [(1.0, 11.0, 0.1), (0.8, 9.0, 0.7), (2.0, 8.0, 1.3), (0.2, 9.25, 0.0), (0.06, 8.5, 1.0), (0.03, 20.0, 2.0)];
    for (i, (a, t, p)) in motions.into_iter().enumerate() {
        dofs[i] = Some(HarmonicDof { amplitude: a, period: t, phase: p });
    }
    let src = MotionSource::Harmonic(Harmonic { dofs, ramp: Ramp { duration: 0.0 } });
    // Position 4 of the paper's Figure 21: 45 m forward, 8.5 m to port, 8 m up.
    let r = Vector3::new(45.0, 8.5, 8.0);
    let h = 1e-3;
    for &t in &[3.0, 17.5, 41.2] {
        let p = |t: f64| DeckPoint::at(&src.sample(t), &r).position;
        let fd = (p(t + h) - 2.0 * p(t) + p(t - h)) / (h * h);
        let v_fd = (p(t + h) - p(t - h)) / (2.0 * h);
        let d = DeckPoint::at(&src.sample(t), &r);
        assert!((d.acceleration - fd).norm() < 0.005 * d.acceleration.norm(), "t={t}: {} vs {fd}", d.acceleration);
        assert!((d.velocity - v_fd).norm() < 0.005 * d.velocity.norm());
    }
}

/// Acceptance 7: CSV replay of a known signal recovers its rates and accelerations.
#[test]
fn csv_replay_recovers_rates_and_accelerations() {
    let (wr, wh) = (TAU / 9.0, TAU / 7.0);
    let mut text = String::from("time_s,roll_deg,heave_m\n");
    for i in 0..=600 {
        let t = i as f64 * 0.1;
        text += &format!("{t},{},{}\n", 10.0 * (wr * t).sin(), 2.0 * (wh * t).cos());
    }
    let replay = Replay::parse(&text, "motion.csv").unwrap();
    let a = 10f64.to_radians();
    let mut worst = [0.0f64; 3];
    for i in 0..500 {
        let t = 5.0 + i as f64 * 0.0997;
        let m = replay.sample(t);
        let (roll, rate, acc) = (a * (wr * t).sin(), a * wr * (wr * t).cos(), -a * wr * wr * (wr * t).sin());
        worst[0] = worst[0].max((m.disp[dof::ROLL] - roll).abs() / a);
        worst[1] = worst[1].max((m.vel[dof::ROLL] - rate).abs() / (a * wr));
        worst[2] = worst[2].max((m.acc[dof::ROLL] - acc).abs() / (a * wr * wr));
        let hacc = -2.0 * wh * wh * (wh * t).cos();
        assert!((m.acc[dof::HEAVE] - hacc).abs() < 0.005 * 2.0 * wh * wh);
    }
    eprintln!(
        "replay errors relative to amplitude: displacement {:.2e}, rate {:.2e}, acceleration {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|w| *w < 0.005), "{worst:?}");
}

/// Acceptance 8 (CSV part): bad input is refused with file, line and reason.
#[test]
fn bad_csv_is_refused_with_line_and_reason() {
    let ok = "time_s,roll_deg\n0,0\n0.1,1\n0.2,2\n0.3,3\n";
    assert!(Replay::parse(ok, "m.csv").is_ok());
    let e = Replay::parse("time_s,roll_deg\n0,0\n0.1,1\n0.1,2\n0.3,3\n", "m.csv").unwrap_err();
    assert_eq!(e.line, 4);
    assert!(e.to_string().starts_with("m.csv:4: time 0.1 s does not increase"), "{e}");
    let e = Replay::parse("time_s,roll_deg\n0,0\n0.1,NaN\n0.2,2\n0.3,3\n", "m.csv").unwrap_err();
    assert_eq!(e.line, 3);
    assert!(e.reason.contains("must be finite"), "{e}");
    let e = Replay::parse("time_s,roll_deg,pitch_deg\n0,0,0\n0.1,1\n0.2,2,0\n0.3,3,0\n", "m.csv").unwrap_err();
    assert_eq!(e.line, 3);
    assert!(e.reason.contains("a column is missing"), "{e}");
    let e = Replay::parse("time_s,roll\n0,0\n0.1,1\n0.2,2\n0.3,3\n", "m.csv").unwrap_err();
    assert_eq!(e.line, 1);
    assert!(e.reason.contains("column `roll` has no unit"), "{e}");
    let e = Replay::parse("roll_deg\n0\n1\n2\n3\n", "m.csv").unwrap_err();
    assert!(e.reason.contains("no `time_s` column"), "{e}");
    let e = Replay::parse("time_s,roll_m\n0,0\n0.1,1\n0.2,2\n0.3,3\n", "m.csv").unwrap_err();
    assert!(e.reason.contains("unit `m` is not one of deg, rad"), "{e}");
    // Issue 31, N20: a heave of 10³⁰⁰ m was accepted. Each limit is named in the unit of its
    // column, and the number is printed short.
    let e = Replay::parse("time_s,heave_m\n0,0\n0.1,1e300\n0.2,2\n0.3,3\n", "m.csv").unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(e.reason.contains("`heave_m` is 1e300: beyond ±50"), "{e}");
    let e = Replay::parse("time_s,roll_rad\n0,0\n0.1,1\n0.2,1.6\n0.3,0\n", "m.csv").unwrap_err();
    assert!(e.reason.contains("`roll_rad` is 1.6: beyond ±1.5707963267948966"), "{e}");
    let e = Replay::parse("time_s,pitch_deg\n0,0\n0.1,1\n0.2,-90.5\n0.3,0\n", "m.csv").unwrap_err();
    assert!(e.reason.contains("`pitch_deg` is -90.5: beyond ±90"), "{e}");
    let e = Replay::parse("time_s,wave_elevation_m\n0,0\n0.1,61\n0.2,0\n0.3,0\n", "m.csv").unwrap_err();
    assert!(e.reason.contains("beyond ±60"), "{e}");
    // At the limits, accepted: a capsizing roll of 89.9°, a heave of 49 m.
    Replay::parse("time_s,roll_deg,heave_m\n0,0,0\n0.1,89.9,49\n0.2,0,-49\n0.3,0,0\n", "m.csv").unwrap();
}

/// The RAO path against the built-in model, a second formulation: a table written from the
/// model's own transfer functions (zero speed, at the wave's frequency) must give the same
/// steady motion in the frequency domain as the model integrated in time. This checks the
/// table's phase, heading (β = −μ) and mirror conventions end to end.
#[test]
fn rao_superposition_matches_the_time_domain_model() {
    let model = paper_ship(0.0);
    let (a, period) = (2.0, 11.0);
    let omega = TAU / period;
    // Table at WAMIT β = 0, 60, 120, 180, i.e. μ = 0, 300, 240, 180; periods around 11 s.
    let table = model_rao_table(&model, &[10.0, period, 12.0], &[0.0, 60.0, 120.0, 180.0]);
    for mu_deg in [120.0f64, 180.0, 60.0] {
        let wave = |response| regular_wave(response, a, omega, 0.7, mu_deg.to_radians(), 0.0, 20.0);
        let td = series(&wave(Response::Model(model)), 0.01, 400.0);
        let fd = series(&wave(Response::Rao(table.clone())), 0.01, 400.0);
        for d in 0..6 {
            let amp = td[td.len() - 2000..].iter().map(|m| m.disp[d].abs()).fold(0.0, f64::max);
            let diff = td[td.len() - 2000..]
                .iter()
                .zip(&fd[fd.len() - 2000..])
                .map(|(x, y)| (x.disp[d] - y.disp[d]).abs())
                .fold(0.0, f64::max);
            // Head seas do not roll, sway or yaw; otherwise every mode moves.
            let still = mu_deg == 180.0 && matches!(d, dof::ROLL | dof::SWAY | dof::YAW);
            assert!(still || amp > 1e-4, "μ {mu_deg}: {} does not move", dof::NAMES[d]);
            assert!(
                diff <= 0.01 * amp.max(1e-9),
                "μ {mu_deg} {}: RAO and model differ by {diff} of {amp}",
                dof::NAMES[d]
            );
        }
    }
}

/// Issue 14: a zero-speed table is read at the wave's own frequency, and time runs at the
/// encounter frequency. The reference is the time-domain model at 24 kn with stiff, quasi-
/// static oscillators (0.5 s periods, ζ = 0.05, so H ≈ 1 within 0.2 % at both the wave and the encounter frequency
/// and the hull's speed-dependent dynamics drop out): its motion is the raft's plane fit of
/// the wave (k = ω²/g), met at ω_e. The table holds the same model's transfer functions at
/// zero speed. Read by wave frequency, the two agree to 1.5 %; read at the encounter frequency
/// (the old lookup) the slopes would come out at k_e/k ≈ 2 times too steep.
#[test]
fn a_zero_speed_rao_table_is_read_at_the_wave_frequency() {
    let stiff = Oscillator { period: 0.5, damping_ratio: 0.05, quadratic: 0.0, added_mass_fraction: 0.0 };
    let model = ShipResponseModel { roll: stiff, pitch: stiff, heave: stiff, ..paper_ship(0.0) };
    let (a, period, mu, u) = (2.0, 13.18, 135f64.to_radians(), 24.0 * KNOT);
    let omega = TAU / period;
    // The table spans the wave frequency and the encounter frequency alike.
    let periods = [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0];
    let table = model_rao_table(&model, &periods, &[0.0, 45.0, 90.0, 135.0, 180.0]);
    let wave = |response| regular_wave(response, a, omega, 0.4, mu, u, 20.0);
    let td = series(&wave(Response::Model(model)), 0.005, 200.0);
    let fd = series(&wave(Response::Rao(table)), 0.005, 200.0);
    let we = encounter_frequency(omega, u, mu, G);
    assert!(we / omega > 1.4, "the case must be one where the two frequencies differ: {we} vs {omega}");
    for d in [dof::HEAVE, dof::ROLL, dof::PITCH, dof::SWAY, dof::YAW] {
        let tail = td.len() - 8000..;
        let amp = td[tail.clone()].iter().map(|m| m.disp[d].abs()).fold(0.0, f64::max);
        let diff =
            td[tail.clone()].iter().zip(&fd[tail]).map(|(x, y)| (x.disp[d] - y.disp[d]).abs()).fold(0.0, f64::max);
        assert!(amp > 1e-4, "{} does not move", dof::NAMES[d]);
        assert!(diff <= 0.015 * amp, "{}: RAO at speed and time domain differ by {diff} of {amp}", dof::NAMES[d]);
    }
}

/// The added-mass fraction μ: `(M + A)ẍ + B·ẋ + C·x = C·x_eq + A·ẍ_eq` has, for a regular
/// excitation at ω_e, the steady amplitude `|ω_n² − μω_e²| / |ω_n² − ω_e² + 2iζω_nω_e|·x_eq`
/// (written out here), which the time integration must reach; μ → 1 (all the inertia the
/// water's) makes the body follow the raft at every frequency.
#[test]
fn the_added_mass_fraction_takes_its_share_of_the_excitation() {
    let omega = TAU / 13.18;
    let (mu_h, u) = (90f64.to_radians(), 0.0);
    for fraction in [0.4, 0.999] {
        let roll = Oscillator { period: 10.0, damping_ratio: 0.05, quadratic: 0.0, added_mass_fraction: fraction };
        let model = ShipResponseModel { roll, ..paper_ship(0.0) };
        let src = regular_wave(Response::Model(model), 1.0, omega, 0.0, mu_h, u, 20.0);
        let s = series(&src, 0.01, 900.0);
        let got = s[s.len() - 3000..].iter().map(|m| m.disp[dof::ROLL].abs()).fold(0.0, f64::max);
        let phi_eq = plane_fit(&model, 1.0, omega, mu_h, PI / 2.0)[3].abs();
        let wn = TAU / 10.0 / (1.0f64 - 0.05 * 0.05).sqrt();
        let h = (wn * wn - fraction * omega * omega).abs()
            / ((wn * wn - omega * omega).powi(2) + (2.0 * 0.05 * wn * omega).powi(2)).sqrt();
        assert!((got / (h * phi_eq) - 1.0).abs() < 0.01, "μ {fraction}: {got} vs {}", h * phi_eq);
        if fraction > 0.99 {
            // Up to the damping's share, 1 − |ω_n² − ω²|/|ω_n² − ω² + 2iζω_nω| = 1.4 % here.
            assert!((got / phi_eq - 1.0).abs() < 0.02, "follows the raft: {got} vs {phi_eq}");
        }
    }
}
