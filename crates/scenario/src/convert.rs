//! From the file's units to the model's SI parameters, and the step check.

use lashsim_model as model;
use lashsim_model::TrailerModel;
use lashsim_seakeeping::{
    Decay, Harmonic, HarmonicDof, KNOT, MotionSource, Oscillator, Ramp, RaoTable, Replay, Response, ShipResponseModel,
    Spectrum, StaticAttitude, WaveComponent, WaveMotion,
};

use crate::ScenarioError;
use crate::schema::*;

const T: f64 = 1e3; // t → kg
const MN: f64 = 1e6; // MN → N
const KN: f64 = 1e3; // kN → N

/// A scenario made ready to run.
#[derive(Debug)]
pub struct Built {
    /// The trailer model, settled and with its lashings set up.
    pub model: TrailerModel,
    /// The ship-motion source.
    pub motion: MotionSource,
    /// Exchange step, s.
    pub step: f64,
    /// RK4 steps per exchange step.
    pub substeps: usize,
    /// Number of exchange steps in the run.
    pub steps: u64,
    /// The stiffest mode and the largest stable step.
    pub stability: model::Stability,
    /// The part of the run that peaks, means and utilisation are taken over.
    pub statistics: StatisticsWindow,
    /// What a lashing's peak is judged against.
    pub criterion: Criterion,
    /// When the cargo counts as lost.
    pub limits: model::Limits,
    /// Every how many steps a recording keeps one (`output.decimation`).
    pub decimation: u64,
    /// How often a recording draws the 3D scene, Hz (`output.scene_rate_hz`); `None` without
    /// one (`output.scene = false`).
    pub scene_rate_hz: Option<f64>,
}

/// The part of a run that statistics are taken over: from `from_s` to the end.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StatisticsWindow {
    /// Start of the window, s.
    pub from_s: f64,
    /// Where the start comes from, in words, for every summary to print.
    pub reason: String,
    /// Whether the window holds the source's start-up transient: a run shorter than the
    /// motion's settling time, a source that never settles, or a start set earlier by hand.
    pub includes_start_up: bool,
}

impl StatisticsWindow {
    /// Whether a sample at time `t` is inside the window.
    pub fn holds(&self, t: f64) -> bool {
        t >= self.from_s - 1e-9
    }
}

impl Lashing {
    /// Its force element in SI units: linear from `stiffness_mn_per_m`, or tabulated from
    /// `load_elongation` (validation makes sure exactly one is given).
    pub fn element(&self) -> model::elements::LashingElement {
        use model::elements::{LashingElement, TabulatedLashing};
        let damping = self.damping_kn_s_per_m * KN;
        match (&self.load_elongation, self.stiffness_mn_per_m) {
            (Some(c), _) => LashingElement::Tabulated(TabulatedLashing::new(
                c.elongation_percent.iter().map(|e| e / 100.0).collect(),
                c.force_kn.iter().map(|f| f * KN).collect(),
                damping,
            )),
            (None, k) => LashingElement::linear(k.unwrap_or(f64::NAN) * MN, damping),
        }
    }
}

impl Scenario {
    fn section_index(&self, name: &str) -> usize {
        self.trailer.sections.iter().position(|s| s.name == name).expect("validated")
    }

    /// The trailer-frame origin in ship axes, relative to the motion reference point, m.
    ///
    /// `placement.x_over_l` places the trailer's centre of gravity; the origin (station 0 on
    /// the deck) is found from it along the trailer's yawed x axis.
    pub fn trailer_origin_in_ship(&self) -> [f64; 3] {
        let sh = &self.ship;
        let deck = sh.decks.iter().find(|d| d.name == self.placement.deck).expect("validated");
        let total: f64 = self.trailer.sections.iter().map(|s| s.mass_t).sum();
        let cg_station = self.trailer.sections.iter().map(|s| s.mass_t * s.station_m).sum::<f64>() / total;
        let yaw = self.placement.yaw_deg.to_radians();
        let cg = [
            self.placement.x_over_l * sh.length_bp_m - sh.motion_reference_from_ap_m,
            self.placement.y_from_centreline_m,
            deck.height_above_keel_m - sh.motion_reference_above_keel_m,
        ];
        [cg[0] - cg_station * yaw.cos(), cg[1] - cg_station * yaw.sin(), cg[2]]
    }

    /// The model's parameters in SI units.
    pub fn trailer_params(&self) -> model::TrailerParams {
        let t = &self.trailer;
        model::TrailerParams {
            chassis: t.chassis,
            spine_height: t.spine_height_m,
            cg_above_spine: t.cg_above_spine_m,
            sections: t
                .sections
                .iter()
                .map(|s| model::Section {
                    name: s.name.clone(),
                    station: s.station_m,
                    mass: s.mass_t * T,
                    roll_inertia: s.roll_inertia_t_m2 * T,
                    pitch_inertia: s.pitch_inertia_t_m2 * T,
                })
                .collect(),
            spine: model::Spine {
                torsional_stiffness: t.spine.torsional_stiffness_mn_m_per_rad * MN,
                // Validation has checked that each is given or comes from the preset.
                bending_stiffness: t.spine.bending_stiffness_mn_m2().unwrap_or(f64::NAN) * MN,
                lateral_bending_stiffness: t.spine.lateral_bending_stiffness_mn_m2().unwrap_or(f64::NAN) * MN,
                axial_stiffness: t.spine.axial_stiffness_mn().unwrap_or(f64::NAN) * MN,
                damping_ratio: t.spine.damping_ratio,
                coordinates: t.spine.coordinates,
                mode_cutoff: t.spine.modes_below_hz() * std::f64::consts::TAU,
            },
            supports: t
                .supports
                .iter()
                .map(|s| model::Support {
                    name: s.name.clone(),
                    kind: s.kind,
                    section: self.section_index(&s.section),
                    half_width: s.half_width_m,
                    below_spine: s.below_spine_m,
                    stiffness: s.stiffness_mn_per_m * MN,
                    damping: s.damping_kn_s_per_m * KN,
                    tangential_stiffness: s.tangential_stiffness_mn_per_m * MN,
                    tangential_damping: s.tangential_damping_kn_s_per_m * KN,
                    friction: s.friction_coefficient,
                })
                .collect(),
            lashings: self
                .lashings
                .iter()
                .map(|l| model::Lashing {
                    id: l.id.clone(),
                    section: self.section_index(&l.section),
                    side: l.side,
                    spar_half_width: l.spar_half_width_m,
                    spar_below_spine: l.spar_below_spine_m,
                    deck_point: l.deck_point_m,
                    law: l.element(),
                    msl: l.msl_kn * KN,
                    breaking_load: l.breaking_load_kn() * KN,
                    pretension: l.pretension_kn * KN,
                })
                .collect(),
            placement: model::Placement {
                origin_in_ship: self.trailer_origin_in_ship(),
                yaw: self.placement.yaw_deg.to_radians(),
            },
            gravity: self.ship.gravity_m_per_s2,
            runaway_displacement: self.solver.runaway_limit,
            drive: {
                let mut d = [false; 6];
                for m in &self.ship.drive {
                    d[m.index()] = true;
                }
                d
            },
        }
    }

    /// The built-in response model of the ship.
    pub fn response_model(&self) -> ShipResponseModel {
        let o = |c: OscillatorConfig| Oscillator {
            period: c.period_s,
            damping_ratio: c.damping_ratio,
            quadratic: c.quadratic_damping,
            added_mass_fraction: c.added_mass_fraction,
        };
        let m = &self.ship.motions;
        ShipResponseModel {
            roll: o(m.roll),
            pitch: o(m.pitch),
            heave: o(m.heave),
            length: self.ship.length_bp_m,
            breadth: self.ship.breadth_m,
            draught: self.ship.draught_m,
        }
    }

    /// The files the scenario reads (a motion CSV, a WAMIT `.4` table), resolved: a command
    /// must never write its output over one of them.
    pub fn input_files(&self) -> Vec<std::path::PathBuf> {
        match &self.motion {
            Motion::Csv(c) => vec![self.resolve(&c.file)],
            Motion::RegularWave(w) => w.rao.iter().map(|r| self.resolve(&r.file)).collect(),
            Motion::IrregularSea(w) => w.rao.iter().map(|r| self.resolve(&r.file)).collect(),
            _ => Vec::new(),
        }
    }

    fn resolve(&self, file: &str) -> std::path::PathBuf {
        let p = std::path::Path::new(file);
        match &self.base_dir {
            Some(d) if p.is_relative() => d.join(p),
            _ => p.to_path_buf(),
        }
    }

    fn response(&self, rao: &Option<RaoFile>, field: &str) -> Result<Response, (String, String)> {
        let Some(r) = rao else { return Ok(Response::Model(self.response_model())) };
        let path = self.resolve(&r.file);
        let text = crate::bounded::read_text(&path, "an RAO file", crate::bounded::DATA_LIMIT)
            .map_err(|e| (format!("{field}.rao.file"), e))?;
        let table = RaoTable::parse(&text, &path.display().to_string(), r.ulen_m)
            .map_err(|e| (format!("{field}.rao.file"), e.to_string()))?;
        Ok(Response::Rao(std::sync::Arc::new(table)))
    }

    /// The ship-motion source; files it names (RAO tables, CSV) are read here. An error is
    /// `(field, reason)`.
    pub fn motion_source(&self) -> Result<MotionSource, (String, String)> {
        let g = self.ship.gravity_m_per_s2;
        Ok(match &self.motion {
            Motion::Still => MotionSource::Still,
            Motion::Static(s) => MotionSource::Static(StaticAttitude {
                heel: s.heel_deg.to_radians(),
                trim: s.trim_deg.to_radians(),
                ramp: Ramp { duration: s.ramp_s },
            }),
            Motion::Harmonic(h) => {
                let tr = |d: Option<HarmonicTranslation>| {
                    d.map(|d| HarmonicDof {
                        amplitude: d.amplitude_m,
                        period: d.period_s,
                        phase: d.phase_deg.to_radians(),
                    })
                };
                let rot = |d: Option<HarmonicRotation>| {
                    d.map(|d| HarmonicDof {
                        amplitude: d.amplitude_deg.to_radians(),
                        period: d.period_s,
                        phase: d.phase_deg.to_radians(),
                    })
                };
                MotionSource::Harmonic(Harmonic {
                    dofs: [tr(h.surge), tr(h.sway), tr(h.heave), rot(h.roll), rot(h.pitch), rot(h.yaw)],
                    ramp: Ramp { duration: h.ramp_s },
                })
            }
            Motion::RegularWave(w) => MotionSource::Waves(WaveMotion {
                components: vec![WaveComponent {
                    amplitude: w.height_m / 2.0,
                    omega: std::f64::consts::TAU / w.period_s,
                    phase: w.phase_deg.to_radians(),
                }],
                heading: w.heading_deg.to_radians(),
                speed: w.speed_kn.unwrap_or(self.ship.speed_kn) * KNOT,
                response: self.response(&w.rao, "motion.regular-wave")?,
                ramp: Ramp { duration: w.ramp_s },
                gravity: g,
            }),
            Motion::IrregularSea(w) => {
                let spectrum = match w.spectrum {
                    SpectrumKind::Jonswap => Spectrum::Jonswap { hs: w.hs_m, tp: w.tp_s, gamma: w.gamma },
                    SpectrumKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz { hs: w.hs_m, tp: w.tp_s },
                };
                MotionSource::Waves(WaveMotion {
                    components: spectrum.discretise(w.components, w.seed),
                    heading: w.heading_deg.to_radians(),
                    speed: w.speed_kn.unwrap_or(self.ship.speed_kn) * KNOT,
                    response: self.response(&w.rao, "motion.irregular-sea")?,
                    ramp: Ramp { duration: w.ramp_s },
                    gravity: g,
                })
            }
            Motion::Decay(d) => MotionSource::Decay(Decay {
                model: self.response_model(),
                roll: d.roll_deg.to_radians(),
                pitch: d.pitch_deg.to_radians(),
                heave: d.heave_m,
            }),
            Motion::Csv(c) => {
                let path = self.resolve(&c.file);
                let text = crate::bounded::read_text(&path, "a motion file", crate::bounded::DATA_LIMIT)
                    .map_err(|e| ("motion.csv.file".to_string(), e))?;
                let replay = Replay::parse(&text, &path.display().to_string())
                    .map_err(|e| ("motion.csv.file".to_string(), e.to_string()))?;
                let (a, b) = replay.span();
                if b - a + 1e-9 < self.solver.duration_s {
                    return Err((
                        "solver.duration_s".into(),
                        format!(
                            "the run is {} s but {} covers only {:.3} s",
                            self.solver.duration_s,
                            path.display(),
                            b - a
                        ),
                    ));
                }
                MotionSource::Replay(std::sync::Arc::new(replay))
            }
        })
    }

    /// The statistics window: `output.statistics_from_s`, or by default from when the
    /// motion has settled ([`MotionSource::start_up`]); the whole run, said so, where the run
    /// ends before that.
    pub fn statistics_window(&self, motion: &MotionSource) -> StatisticsWindow {
        let duration = self.solver.duration_s;
        let settled = motion.start_up();
        if let Some(from) = self.output.statistics_from_s {
            let early = settled.as_ref().is_none_or(|(t, _)| from < *t - 1e-9);
            return StatisticsWindow {
                from_s: from,
                reason: match &settled {
                    Some((t, why)) if early => format!(
                        "output.statistics_from_s; before the motion settles at {} s ({why}), so it holds start-up transient",
                        crate::num((t * 10.0).round() / 10.0)
                    ),
                    None => "output.statistics_from_s; the motion never settles (an undamped oscillator)".into(),
                    _ => "output.statistics_from_s".into(),
                },
                includes_start_up: early,
            };
        }
        match settled {
            Some((t, why)) if t < duration => {
                StatisticsWindow { from_s: t, reason: format!("default: {why}"), includes_start_up: false }
            }
            Some((t, why)) => StatisticsWindow {
                from_s: 0.0,
                reason: format!(
                    "whole run, start-up included: the {} s run ends before the motion settles at {} s ({why}); lengthen solver.duration_s",
                    crate::num(duration),
                    crate::num((t * 10.0).round() / 10.0)
                ),
                includes_start_up: true,
            },
            None => StatisticsWindow {
                from_s: 0.0,
                reason: "whole run, start-up included: an undamped oscillator never settles".into(),
                includes_start_up: true,
            },
        }
    }

    /// Number of exchange steps in the run.
    pub fn steps(&self) -> u64 {
        (self.solver.duration_s / self.solver.step_s).round() as u64
    }

    /// Build the model and check the step against its stiffest mode. `file` names the
    /// scenario in errors.
    pub fn build(&self, file: &str) -> Result<Built, ScenarioError> {
        let err = |field: &str, reason: String| ScenarioError {
            file: file.to_string(),
            position: None,
            field: Some(field.to_string()),
            reason,
        };
        let model = TrailerModel::new(self.trailer_params()).map_err(|e| err("trailer", e.to_string()))?;
        let stability = model.stability();
        let h = self.solver.step_s / self.solver.substeps as f64;
        // Keep a 10 % margin below the stability limit: damping and the nonlinear springs
        // move the eigenvalues a little from the undamped linearisation.
        let limit = 0.9 * stability.max_step;
        if !(limit > 0.0 && limit.is_finite()) || self.solver.step_s / limit > crate::validate::MAX_SUBSTEPS as f64 {
            return Err(err(
                "trailer",
                format!(
                    "the stiffest spring, {} (ω = {} rad/s), needs an integration step below {} s, more than {} \
                     substeps of solver.step_s {} s: make it softer or the step smaller",
                    stability.stiffest,
                    crate::num(stability.omega_max),
                    crate::num(limit),
                    crate::validate::MAX_SUBSTEPS,
                    self.solver.step_s
                ),
            ));
        }
        if h > limit {
            let need = (self.solver.step_s / limit).ceil() as usize;
            // ETDRK4 (the modal chassis) can be held below that spring's own limit when the
            // spine's modes are barely damped: say so, or the figures look inconsistent.
            let why = if !model.kept_mode_frequencies().is_empty()
                && stability.max_step < 0.9 * model::RK4_IMAGINARY_LIMIT / stability.omega_max
            {
                " (ETDRK4 on this model: with the spine's modes this lightly damped, trailer.spine.damping_ratio, \
                 its limit is below that spring's own; docs/model.md, \"Step check\")"
            } else {
                ""
            };
            return Err(err(
                "solver.substeps",
                format!(
                    "the integration step of {:.3} ms (solver.step_s {} s / {} substeps) is too large for the stiffest \
                     spring, {} (ω = {:.0} rad/s): the largest stable step is {:.3} ms{why}; set solver.substeps to {need} or more",
                    h * 1e3,
                    self.solver.step_s,
                    self.solver.substeps,
                    stability.stiffest,
                    stability.omega_max,
                    limit * 1e3
                ),
            ));
        }
        let motion = self.motion_source().map_err(|(f, r)| err(&f, r))?;
        lashsim_seakeeping::MotionGenerator::new(motion.clone(), self.solver.step_s)
            .and_then(|mut g| g.sample(0))
            .map_err(|e| err("motion", e.to_string()))?;
        let statistics = self.statistics_window(&motion);
        Ok(Built {
            model,
            motion,
            step: self.solver.step_s,
            substeps: self.solver.substeps,
            steps: self.steps(),
            stability,
            statistics,
            criterion: self.verdict.criterion,
            limits: model::Limits {
                displacement: self.verdict.max_displacement_m,
                tilt: self.verdict.max_tilt_deg.to_radians(),
            },
            decimation: self.output.decimation as u64,
            scene_rate_hz: self.output.scene.then_some(self.output.scene_rate_hz),
        })
    }
}
