//! The assembled trailer model: geometry, generalised coordinates and the equations of motion.

use nalgebra::{DMatrix, Matrix3, Rotation3, Vector3};

use crate::Outputs;
use crate::equations::{eq12_lashing_length, eq13_15_point, eq22_24_lashing_force, eq25_36_inertial_force};
use crate::params::TrailerParams;
use lashsim_seakeeping::{ShipKinematics, ShipMotion};

/// Coordinates per section: x, y, z of its centre of mass, roll θ, pitch α.
pub const SECTION_DOF: usize = 5;
/// Names of the per-section coordinates.
pub const SECTION_DOF_NAMES: [&str; 5] = ["x", "y", "z", "roll", "pitch"];
/// Stride of the internal per-section arrays: the five coordinates and the section's yaw,
/// which is not a coordinate of its own but follows from the spine (see `yaw_map`).
pub(crate) const SEC: usize = 6;
/// Names of the rigid chassis' own coordinates (followed by one roll per section).
pub const CHASSIS_DOF_NAMES: [&str; 5] = ["x", "y", "z", "pitch", "yaw"];

/// The state of the trailer relative to the deck.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Simulated time, s.
    pub t: f64,
    /// Generalised coordinates (m, rad), relative to the unloaded nominal geometry.
    pub q: Vec<f64>,
    /// Their rates.
    pub v: Vec<f64>,
    /// Friction anchors, one (x, y) pair per support side, m (see `laws::friction_force`).
    pub anchors: Vec<[f64; 2]>,
}

/// The ship's loading expressed in the trailer frame, ready for evaluation at any point:
/// specific force `f(p) = c + A·p − 2ω×ṗ` at trailer-frame position `p`.
#[derive(Clone, Copy, Debug)]
pub struct FrameLoad {
    c: Vector3<f64>,
    a: Matrix3<f64>,
    omega: Vector3<f64>,
    omega_dot: Vector3<f64>,
}

impl FrameLoad {
    /// Specific force (N/kg) on a body at trailer-frame position `p` moving with relative
    /// velocity `p_vel`: gravity, the reference point's acceleration, the tangential
    /// `−ω̇×r` and centripetal `−ω×(ω×r)` terms (eqs 25–36 in vector form) and Coriolis
    /// `−2ω×ṗ`. `r` is measured from the ship's motion reference point.
    #[inline]
    pub fn specific_force(&self, p: &Vector3<f64>, p_vel: &Vector3<f64>) -> Vector3<f64> {
        self.c + self.a * p - 2.0 * self.omega.cross(p_vel)
    }
}

/// The plane a spine mode bends in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Plane {
    /// x, z and pitch (vertical bending with the axial stiffness).
    Vertical,
    /// y and roll, and the yaw they make (lateral bending).
    Lateral,
}

impl Plane {
    /// The section-array components (of `SEC`) a mode in this plane moves.
    pub(crate) fn comps(self) -> [usize; 3] {
        match self {
            Plane::Vertical => [0, 2, 4],
            Plane::Lateral => [1, 3, 5],
        }
    }
    pub(crate) fn name(self) -> &'static str {
        match self {
            Plane::Vertical => "vertical",
            Plane::Lateral => "lateral",
        }
    }
}

/// Rows (or modes) taken at once by `ModalPlane`'s products: a fixed-size block the compiler
/// keeps in registers and unrolls.
pub(crate) const BLOCK: usize = 6;

impl ModalPlane {
    /// `sec[j][at[r]] += Σ_k Φ[r][k]·a[j][k]` for each of the N vectors: the modes' motion
    /// added to the section arrays, coordinates and rates at once so that the shapes are read
    /// once for both. The sums run over the modes for a block of rows at once, so that the
    /// additions of one row do not wait on one another.
    #[inline]
    pub(crate) fn add_motions<const N: usize>(&self, a: [&[f64]; N], mut sec: [&mut [f64]; N]) {
        let rows = self.rows_padded;
        for (b, at) in self.at.chunks(BLOCK).enumerate() {
            let mut acc = [[0.0; BLOCK]; N];
            for k in 0..self.count {
                let col: &[f64; BLOCK] = self.by_col[k * rows + BLOCK * b..][..BLOCK].try_into().expect("padded");
                for (acc, a) in acc.iter_mut().zip(&a) {
                    let a = a[k];
                    for (x, phi) in acc.iter_mut().zip(col) {
                        *x += phi * a;
                    }
                }
            }
            for (sec, acc) in sec.iter_mut().zip(&acc) {
                for (&i, x) in at.iter().zip(acc) {
                    sec[i] += x;
                }
            }
        }
    }

    /// `out[k] = Σ_r Φ[r][k]·f[at[r]]`: the section forces projected on the modes, a block of
    /// modes at once.
    #[inline]
    pub(crate) fn project(&self, sec_f: &[f64], out: &mut [f64]) {
        let modes = self.modes_padded;
        for (b, out) in out.chunks_mut(BLOCK).enumerate() {
            let mut acc = [0.0; BLOCK];
            for (r, &i) in self.at.iter().enumerate() {
                let f = sec_f[i];
                let row: &[f64; BLOCK] = self.by_row[r * modes + BLOCK * b..][..BLOCK].try_into().expect("padded");
                for (x, phi) in acc.iter_mut().zip(row) {
                    *x += phi * f;
                }
            }
            out.copy_from_slice(&acc[..out.len()]);
        }
    }
}

/// One elastic mode of the spine kept by the modal flexible chassis.
#[derive(Clone, Debug)]
pub(crate) struct ElasticMode {
    /// Natural frequency of the spine's bending and axial stiffness alone, rad/s.
    pub(crate) omega: f64,
    pub(crate) plane: Plane,
    /// Its modal mass `φᵀ·M·φ`, kg (m or rad, per the scaling of the shape), and its inverse.
    pub(crate) mass: f64,
    pub(crate) inv_mass: f64,
}

/// The kept modes of one plane as a matrix: section-array component by mode, for `expand`
/// (by rows) and `reduce` (by columns). A mode's shape is scaled so that its largest nodal
/// component is 1 (m or rad): the mode's coordinate is that component's amplitude.
#[derive(Clone, Debug)]
pub(crate) struct ModalPlane {
    /// Index of the section-array entry of each row (three per section).
    pub(crate) at: Vec<usize>,
    /// Coordinate of its first mode; its modes follow.
    pub(crate) first: usize,
    pub(crate) count: usize,
    /// `at.len()` and `count` rounded up to whole blocks (`BLOCK`).
    pub(crate) rows_padded: usize,
    pub(crate) modes_padded: usize,
    /// Row-major, `at.len() × modes_padded`, zero beyond `count`.
    pub(crate) by_row: Vec<f64>,
    /// Row-major, `count × rows_padded`, zero beyond `at.len()`.
    pub(crate) by_col: Vec<f64>,
}

/// A lashing with its geometry resolved.
#[derive(Clone, Debug)]
pub(crate) struct LashGeom {
    pub(crate) section: usize,
    /// Spar end relative to the section's centre of mass, section axes.
    pub(crate) body: Vector3<f64>,
    pub(crate) deck: Vector3<f64>,
    /// Its law, energy and set-up.
    pub(crate) element: crate::elements::LashingElement,
    /// Tension at which it parts, N.
    pub(crate) breaking_load: f64,
    /// Whether it has parted: from then on it carries nothing.
    pub(crate) parted: bool,
}

/// One side of a support with its geometry resolved.
#[derive(Clone, Debug)]
pub(crate) struct ContactGeom {
    pub(crate) support: usize,
    pub(crate) section: usize,
    pub(crate) body: Vector3<f64>,
    pub(crate) nominal: Vector3<f64>,
    /// Its reaction, friction and energy.
    pub(crate) element: crate::elements::SupportContact,
}

/// How lashings act while [`TrailerModel::generalised_forces`] runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LashingLaw {
    /// Tension-only springs, the simulation.
    Spring,
    /// A constant tension equal to the pretension, for setting the lashings up.
    Pretension,
    /// Springs that also push: every lashing as stiff as when taut, for sizing the step.
    Bilateral,
}

/// Which force elements to include (the whole model, or one element to size it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Only {
    All,
    /// Everything but the kept modes' own stiffness and damping: the forces an exponential
    /// integrator treats explicitly (`integrate.rs`).
    Explicit,
    Inertia,
    Lashing(usize),
    Support(usize),
    Spine,
}

impl Only {
    fn all(self) -> bool {
        matches!(self, Only::All | Only::Explicit)
    }
    fn lashing(self, i: usize) -> bool {
        self.all() || self == Only::Lashing(i)
    }
    fn support(self, i: usize) -> bool {
        self.all() || self == Only::Support(i)
    }
    fn has(self, other: Only) -> bool {
        self.all() || self == other
    }
    /// The kept modes' own springs belong to the whole model only: `Spine` alone is the
    /// torsion (and the nodal spine's matrices), what the step check attributes a mode to.
    fn mode_springs(self) -> bool {
        matches!(self, Only::All)
    }
}

/// Scratch space for one evaluation of the equations of motion; no allocation per step.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(crate) sec_q: Vec<f64>,
    pub(crate) sec_v: Vec<f64>,
    pub(crate) sec_f: Vec<f64>,
    pub(crate) red: Vec<f64>,
    kin: Vec<SectionKin>,
    /// The largest tension over breaking load any intact lashing has had in an evaluation
    /// since the integrator last reset it: a cheap sign that one may part in this step.
    pub(crate) break_ratio: f64,
}

/// A section's orientation, angular velocity, and centre of mass position and velocity.
#[derive(Clone, Copy, Debug)]
struct SectionKin {
    rot: SectionRotation,
    omega: Vector3<f64>,
    cg: Vector3<f64>,
    cg_vel: Vector3<f64>,
}

impl Workspace {
    pub(crate) fn reduced(&self) -> &[f64] {
        &self.red
    }
}

/// The lashed trailer: parameters resolved into geometry and the constant matrices of the
/// chosen chassis model.
#[derive(Clone, Debug)]
pub struct TrailerModel {
    pub(crate) params: TrailerParams,
    pub(crate) n_sec: usize,
    pub(crate) ndof: usize,
    /// Whether the coordinates are the sections' own (the nodal flexible chassis); otherwise
    /// they are the rigid chassis's, followed by the kept elastic modes' amplitudes.
    pub(crate) nodal: bool,
    /// The elastic modes the modal flexible chassis keeps (none for the rigid chassis), in
    /// coordinate order: the vertical plane's, then the lateral's, each by frequency.
    pub(crate) modes: Vec<ElasticMode>,
    /// The same modes' shapes, one matrix per plane that keeps any.
    pub(crate) planes: Vec<ModalPlane>,
    pub(crate) cg_nominal: Vec<Vector3<f64>>,
    pub(crate) lashings: Vec<LashGeom>,
    pub(crate) contacts: Vec<ContactGeom>,
    /// Station about which the rigid chassis pitches and yaws (its centre of mass), m.
    pub(crate) x_ref: f64,
    /// Diagonal mass matrix in section coordinates.
    pub(crate) sec_mass: Vec<f64>,
    /// Inverse mass matrix of the rigid chassis's coordinates (the first `5 + n` of a rigid
    /// or modal chassis), row-major. The kept modes are mass-orthogonal to those coordinates
    /// and to one another, so a modal chassis's mass matrix is this block and `ElasticMode::mass`.
    pub(crate) rigid_mass_inv: Vec<f64>,
    /// Per section, the yaw angle as a linear combination of generalised coordinates:
    /// the chassis yaw for the rigid chassis, the slope of the spine's lateral line at the
    /// section's node for the flexible one.
    pub(crate) yaw_map: Vec<Vec<(usize, f64)>>,
    /// Spine stiffness and damping in generalised coordinates, one element per non-zero
    /// entry of its matrices.
    pub(crate) spine: Vec<crate::elements::SpineCoupling>,
    /// The kept modes' own stiffness `m_k·ω_k²` and modal damping `2ζ·ω_k·m_k`, one diagonal
    /// entry each: the linear part an exponential integrator takes exactly.
    pub(crate) mode_springs: Vec<crate::elements::SpineCoupling>,
    /// Spine couplings acting in section coordinates (rows and columns index the section
    /// arrays): the modal chassis's torsion between section rolls.
    pub(crate) spine_sections: Vec<crate::elements::SpineCoupling>,
    pub(crate) trailer_from_ship: Rotation3<f64>,
    pub(crate) origin_in_trailer: Vector3<f64>,
    pub(crate) equilibrium: State,
}

impl TrailerModel {
    /// The parameters the model was built from.
    pub fn params(&self) -> &TrailerParams {
        &self.params
    }
    /// Number of generalised coordinates.
    pub fn ndof(&self) -> usize {
        self.ndof
    }
    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        self.n_sec
    }
    /// The settled state on a level still deck, lashings at their pretension: where runs start.
    pub fn initial_state(&self) -> State {
        self.equilibrium.clone()
    }
    /// Rest length L₀ of each lashing after set-up, m.
    pub fn rest_lengths(&self) -> Vec<f64> {
        self.lashings.iter().map(|l| l.element.rest_length()).collect()
    }
    /// A fresh workspace for [`Self::accelerations`].
    pub fn workspace(&self) -> Workspace {
        let n = SEC * self.n_sec;
        let still = SectionKin {
            rot: SectionRotation::new(0.0, 0.0, 0.0),
            omega: Vector3::zeros(),
            cg: Vector3::zeros(),
            cg_vel: Vector3::zeros(),
        };
        Workspace {
            sec_q: vec![0.0; n],
            sec_v: vec![0.0; n],
            sec_f: vec![0.0; n],
            red: vec![0.0; self.ndof],
            kin: vec![still; self.n_sec],
            break_ratio: 0.0,
        }
    }

    /// Whether lashing `i` has parted.
    pub fn is_parted(&self, i: usize) -> bool {
        self.lashings[i].parted
    }

    /// Part lashing `i`: from now on it carries nothing. The integrator calls this at the
    /// instant its tension reaches its breaking load; a caller may too, to study a lashing
    /// lost by other means.
    pub fn part(&mut self, i: usize) {
        self.lashings[i].parted = true;
    }

    /// Each intact lashing's tension over its breaking load at `state`, with the ship still
    /// (a lashing's tension depends on the state alone), into `ratios`; 0 for a parted one.
    pub(crate) fn break_ratios(&self, state: &State, ws: &mut Workspace, ratios: &mut [f64]) {
        self.expand(&state.q, &mut ws.sec_q);
        self.expand(&state.v, &mut ws.sec_v);
        for (r, l) in ratios.iter_mut().zip(&self.lashings) {
            *r = if l.parted {
                0.0
            } else {
                let (p, p_vel) = self.point_motion(ws, l.section, &l.body);
                let (_, length, length_rate) = eq12_lashing_length(&l.deck, &p, &p_vel);
                l.element.tension(length, length_rate) / l.breaking_load
            };
        }
    }

    /// Name of generalised coordinate `i`, for messages.
    pub fn dof_name(&self, i: usize) -> String {
        let n = self.n_sec;
        if self.nodal {
            format!("section '{}' {}", self.params.sections[i / SECTION_DOF].name, SECTION_DOF_NAMES[i % SECTION_DOF])
        } else if i < 5 {
            format!("chassis {}", CHASSIS_DOF_NAMES[i])
        } else if i < 5 + n {
            format!("section '{}' roll", self.params.sections[i - 5].name)
        } else {
            let k = i - 5 - n;
            let m = &self.modes[k];
            let nth = self.modes[..=k].iter().filter(|o| o.plane == m.plane).count();
            format!("spine {} mode {nth} ({:.1} Hz)", m.plane.name(), m.omega / std::f64::consts::TAU)
        }
    }

    /// Whether coordinate `i` is an angle (a spine mode's amplitude is its largest component's,
    /// counted as neither).
    pub fn dof_is_angle(&self, i: usize) -> bool {
        if self.nodal { i % SECTION_DOF >= 3 } else { (3..5 + self.n_sec).contains(&i) }
    }

    /// The integrator this model's chassis takes: classical RK4, or ETDRK4 with kept modes.
    pub fn integrator(&self) -> &'static str {
        if self.modes.is_empty() { "RK4" } else { "ETDRK4" }
    }

    /// The chassis model in words, for summaries: "flexible chassis (modal): 11 rigid
    /// coordinates and 19 spine modes, 5.1 to 450.9 Hz".
    pub fn describe(&self) -> String {
        let n = self.ndof;
        match (self.params.chassis, self.nodal, self.modes.len()) {
            (crate::params::Chassis::Rigid, ..) => format!("rigid chassis: {n} coordinates"),
            (_, true, _) => format!("flexible chassis (nodal): {n} coordinates"),
            (_, false, 0) => {
                format!("flexible chassis (modal) keeping no spine mode, the rigid chassis: {n} coordinates")
            }
            (_, false, m) => {
                let hz: Vec<f64> = self.modes.iter().map(|m| m.omega / std::f64::consts::TAU).collect();
                let (lo, hi) = hz.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
                format!(
                    "flexible chassis (modal): {} rigid coordinates and {m} spine modes, {lo:.1} to {hi:.1} Hz",
                    n - m
                )
            }
        }
    }

    /// Natural frequencies of the spine's elastic modes the chassis keeps as coordinates,
    /// rad/s (empty for the rigid and the nodal flexible chassis).
    pub fn kept_mode_frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.omega).collect()
    }

    /// The ship's loading in the trailer frame.
    pub fn frame_load(&self, kin: &ShipKinematics) -> FrameLoad {
        let k = kin.rotated(&self.trailer_from_ship);
        let (c, a) = k.specific_force_affine();
        FrameLoad { c: c + a * self.origin_in_trailer, a, omega: k.omega_in_ship, omega_dot: k.omega_dot_in_ship }
    }

    /// The ship's loading for a motion sample.
    ///
    /// The motions that do not drive the trailer (`TrailerParams::drive`) are zero here, the
    /// one place where the ship's motion enters the model.
    pub fn frame_load_of(&self, m: &ShipMotion) -> FrameLoad {
        if self.params.drive == [true; 6] {
            return self.frame_load(&ShipKinematics::from_motion(m, self.params.gravity));
        }
        let mut d = *m;
        for (i, on) in self.params.drive.iter().enumerate() {
            if !on {
                (d.disp[i], d.vel[i], d.acc[i]) = (0.0, 0.0, 0.0);
            }
        }
        self.frame_load(&ShipKinematics::from_motion(&d, self.params.gravity))
    }

    /// Section coordinates (x, y, z, θ, α and the derived yaw ψ per section) from
    /// generalised coordinates (or their rates: the map is linear).
    pub fn expand(&self, q: &[f64], sec: &mut [f64]) {
        self.expand_rigid(q, sec);
        for p in &self.planes {
            p.add_motions([&q[p.first..p.first + p.count]], [&mut *sec]);
        }
    }

    /// `expand` of coordinates and rates at once: the modes' shapes are read once for both.
    fn expand_both(&self, q: &[f64], v: &[f64], sec_q: &mut [f64], sec_v: &mut [f64]) {
        self.expand_rigid(q, sec_q);
        self.expand_rigid(v, sec_v);
        for p in &self.planes {
            let r = p.first..p.first + p.count;
            p.add_motions([&q[r.clone()], &v[r]], [&mut *sec_q, &mut *sec_v]);
        }
    }

    /// `expand` but for the kept modes.
    fn expand_rigid(&self, q: &[f64], sec: &mut [f64]) {
        match self.nodal {
            true => {
                for j in 0..self.n_sec {
                    sec[SEC * j..SEC * j + SECTION_DOF].copy_from_slice(&q[SECTION_DOF * j..SECTION_DOF * (j + 1)]);
                }
            }
            false => {
                let zg = self.params.cg_above_spine;
                let (x, y, z, pitch, yaw) = (q[0], q[1], q[2], q[3], q[4]);
                for j in 0..self.n_sec {
                    let arm = self.params.sections[j].station - self.x_ref;
                    let roll = q[5 + j];
                    let s = &mut sec[SEC * j..SEC * (j + 1)];
                    // The spine node (zg below the centre of mass) moves with the chassis;
                    // the section rolls about it.
                    s[0] = x + zg * pitch;
                    s[1] = y + yaw * arm - zg * roll;
                    s[2] = z - pitch * arm;
                    s[3] = roll;
                    s[4] = pitch;
                }
            }
        }
        for (j, map) in self.yaw_map.iter().enumerate() {
            sec[SEC * j + 5] = map.iter().map(|&(i, w)| w * q[i]).sum();
        }
    }

    /// Generalised forces from section forces: the transpose of [`Self::expand`].
    fn reduce(&self, sec_f: &[f64], out: &mut [f64]) {
        match self.nodal {
            true => {
                for j in 0..self.n_sec {
                    out[SECTION_DOF * j..SECTION_DOF * (j + 1)].copy_from_slice(&sec_f[SEC * j..SEC * j + SECTION_DOF]);
                }
            }
            false => {
                let zg = self.params.cg_above_spine;
                out[..5].fill(0.0);
                for j in 0..self.n_sec {
                    let arm = self.params.sections[j].station - self.x_ref;
                    let f = &sec_f[SEC * j..SEC * (j + 1)];
                    out[0] += f[0];
                    out[1] += f[1];
                    out[2] += f[2];
                    out[3] += zg * f[0] - arm * f[2] + f[4];
                    out[4] += arm * f[1];
                    out[5 + j] = -zg * f[1] + f[3];
                }
                for p in &self.planes {
                    p.project(sec_f, &mut out[p.first..p.first + p.count]);
                }
            }
        }
        for (j, map) in self.yaw_map.iter().enumerate() {
            let m = sec_f[SEC * j + 5];
            for &(i, w) in map {
                out[i] += w * m;
            }
        }
    }

    /// Generalised accelerations `q̈ = M⁻¹·Q(q, q̇, t)`: the equations of motion.
    pub fn accelerations(
        &self,
        q: &[f64],
        v: &[f64],
        anchors: &[[f64; 2]],
        load: &FrameLoad,
        ws: &mut Workspace,
        acc: &mut [f64],
    ) {
        self.generalised_forces(q, v, anchors, load, LashingLaw::Spring, Only::All, ws, None);
        let Workspace { red, .. } = ws;
        self.solve_mass(red, acc);
    }

    /// The accelerations of every force but the kept modes' own stiffness and damping (which
    /// `mode_springs` holds): the part of `accelerations` an exponential integrator takes
    /// explicitly.
    pub(crate) fn explicit_accelerations(
        &self,
        q: &[f64],
        v: &[f64],
        anchors: &[[f64; 2]],
        load: &FrameLoad,
        ws: &mut Workspace,
        acc: &mut [f64],
    ) {
        self.generalised_forces(q, v, anchors, load, LashingLaw::Spring, Only::Explicit, ws, None);
        self.solve_mass(&ws.red, acc);
    }

    /// `acc = M⁻¹·f`.
    fn solve_mass(&self, f: &[f64], acc: &mut [f64]) {
        match self.nodal {
            true => {
                for ((a, f), m) in acc.iter_mut().zip(f).zip(&self.sec_mass) {
                    *a = f / m;
                }
            }
            false => {
                let n = 5 + self.n_sec;
                let (rigid, elastic) = acc.split_at_mut(n);
                for (i, a) in rigid.iter_mut().enumerate() {
                    let row = &self.rigid_mass_inv[i * n..(i + 1) * n];
                    *a = row.iter().zip(f).map(|(m, f)| m * f).sum();
                }
                for ((a, f), mode) in elastic.iter_mut().zip(&f[n..]).zip(&self.modes) {
                    *a = f * mode.inv_mass;
                }
            }
        }
    }

    /// The coordinates of the kept modes (empty for the rigid and the nodal chassis).
    pub(crate) fn mode_coordinates(&self) -> std::ops::Range<usize> {
        if self.nodal { self.ndof..self.ndof } else { 5 + self.n_sec..self.ndof }
    }

    /// Generalised forces on the trailer, left in `ws.red`; with `out`, also the per-element
    /// forces for the step's outputs.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn generalised_forces(
        &self,
        q: &[f64],
        v: &[f64],
        anchors: &[[f64; 2]],
        load: &FrameLoad,
        law: LashingLaw,
        only: Only,
        ws: &mut Workspace,
        mut out: Option<&mut Outputs>,
    ) {
        let Workspace { sec_q, sec_v, sec_f, red, kin, break_ratio } = ws;
        self.expand_both(q, v, sec_q, sec_v);
        sec_f.fill(0.0);
        let z_axis = Vector3::z();

        // Per-section kinematics, once per evaluation and shared by every element on the
        // section. R = Rz(ψ)·Ry(α)·Rx(θ): the section rolls about the spine, which pitches and yaws.
        // A rigid chassis's sections share one pitch (and often one yaw): each angle's sine
        // and cosine are reused while it repeats, bit for bit, from one section to the next.
        // A modal chassis's sections pitch and yaw with the chassis and a little more, by its
        // elastic modes: their sines and cosines come from the chassis's by the angle-addition
        // formulas (`Near`).
        let mut angles = [SinCos::default(); 3];
        let near = (!self.modes.is_empty()).then(|| [Near::new(q[3]), Near::new(q[4])]);
        for (j, k) in kin.iter_mut().enumerate() {
            let s = &sec_q[SEC * j..SEC * (j + 1)];
            let d = &sec_v[SEC * j..SEC * (j + 1)];
            let (pitch, yaw) = match &near {
                Some([pitch, yaw]) => (pitch.of(s[4]), yaw.of(s[5])),
                None => (angles[1].of(s[4]), angles[2].of(s[5])),
            };
            let rot = SectionRotation::from_sin_cos(angles[0].of(s[3]), pitch, yaw);
            *k = SectionKin {
                rot,
                omega: rot.e_roll * d[3] + rot.e_pitch * d[4] + z_axis * d[5],
                cg: self.cg_nominal[j] + Vector3::new(s[0], s[1], s[2]),
                cg_vel: Vector3::new(d[0], d[1], d[2]),
            };
        }
        let section = |j: usize| {
            let k = &kin[j];
            (k.rot, k.omega, k.cg, k.cg_vel)
        };
        // Apply force `f` at offset `r` (from the centre of mass) on section j.
        let apply = |sec_f: &mut [f64], j: usize, rot: &SectionRotation, r: &Vector3<f64>, f: &Vector3<f64>| {
            let m = r.cross(f);
            let s = &mut sec_f[SEC * j..SEC * (j + 1)];
            s[0] += f.x;
            s[1] += f.y;
            s[2] += f.z;
            s[3] += m.dot(&rot.e_roll);
            s[4] += m.dot(&rot.e_pitch);
            s[5] += m.z;
        };

        // Gravity and the ship's inertial loading on each lumped mass: eqs (25)–(36) in
        // vector form, plus the Coriolis force of the relative velocity and the moments of the
        // ship's angular acceleration on each section's own inertia.
        if only.has(Only::Inertia) {
            for (j, sec) in self.params.sections.iter().enumerate() {
                let (rot, _, cg, cg_vel) = section(j);
                let f = eq25_36_inertial_force(load, &cg, &cg_vel, sec.mass);
                let s = &mut sec_f[SEC * j..SEC * (j + 1)];
                s[0] += f.x;
                s[1] += f.y;
                s[2] += f.z;
                s[3] -= sec.roll_inertia * load.omega_dot.dot(&rot.e_roll);
                s[4] -= sec.pitch_inertia * load.omega_dot.dot(&rot.e_pitch);
            }
        }

        // Lashings, eqs (11)–(24).
        for (i, l) in self.lashings.iter().enumerate() {
            if l.parted {
                if let Some(o) = out.as_deref_mut() {
                    o.set_parted(i);
                }
                continue;
            }
            if !only.lashing(i) {
                continue;
            }
            let (rot, omega, cg, cg_vel) = section(l.section);
            let r = rot.apply(&l.body);
            let (p, p_vel) = eq13_15_point(&cg, &cg_vel, &omega, &r);
            let (span, length, length_rate) = eq12_lashing_length(&l.deck, &p, &p_vel);
            let tension = match law {
                LashingLaw::Spring => {
                    let t = l.element.tension(length, length_rate);
                    *break_ratio = break_ratio.max(t / l.breaking_load);
                    t
                }
                LashingLaw::Pretension => self.params.lashings[i].pretension,
                LashingLaw::Bilateral => l.element.bilateral_tension(length, length_rate),
            };
            let force = eq22_24_lashing_force(&span, length, tension);
            apply(sec_f, l.section, &rot, &r, &force);
            if let Some(o) = out.as_deref_mut() {
                o.set_lashing(i, tension, force, length, l.element.elongation(length), r, cg);
            }
        }

        // Trestle and suspension, eqs (5)–(10), with friction at each contact, eqs (38), (41)–(42).
        for (i, c) in self.contacts.iter().enumerate() {
            if !only.support(c.support) {
                continue;
            }
            let (rot, omega, cg, cg_vel) = section(c.section);
            let r = rot.apply(&c.body);
            let (p, p_vel) = eq13_15_point(&cg, &cg_vel, &omega, &r);
            let normal = c.element.reaction(c.nominal.z - p.z, -p_vel.z);
            let a = anchors[i];
            let stretch = [p.x - c.nominal.x - a[0], p.y - c.nominal.y - a[1]];
            let [fx, fy] = c.element.friction_force(normal, stretch, [p_vel.x, p_vel.y]);
            let force = Vector3::new(fx, fy, normal);
            apply(sec_f, c.section, &rot, &r, &force);
            if let Some(o) = out.as_deref_mut() {
                o.set_contact(i, force, r, cg);
            }
        }

        if only.has(Only::Spine) {
            for s in &self.spine_sections {
                sec_f[s.row] += s.force(sec_q, sec_v);
            }
        }
        self.reduce(sec_f, red);
        // The spine on the generalised coordinates: the rigid chassis's torsion (S_K), or the
        // nodal chassis's torsion, bending and axial stiffness, with their damping; and the
        // modal chassis's kept modes' own springs, which ETDRK4's explicit stages leave out.
        if only.has(Only::Spine) {
            for s in &self.spine {
                red[s.row] += s.force(q, v);
            }
        }
        if only.mode_springs() {
            for s in &self.mode_springs {
                red[s.row] += s.force(q, v);
            }
        }
    }

    /// The step's outputs: per-lashing and per-support forces for a state and ship sample.
    pub fn outputs(&self, state: &State, ship: &ShipMotion, ws: &mut Workspace, out: &mut Outputs) {
        let load = self.frame_load_of(ship);
        out.reset(self);
        out.t = state.t;
        self.generalised_forces(
            &state.q,
            &state.v,
            &state.anchors,
            &load,
            LashingLaw::Spring,
            Only::All,
            ws,
            Some(out),
        );
    }

    /// Slide the friction anchors after a completed step (see `laws::slide_anchor`).
    pub fn update_anchors(&self, state: &mut State, ws: &mut Workspace) {
        if !self.contacts.iter().any(|c| c.element.has_friction()) {
            return;
        }
        self.expand(&state.q, &mut ws.sec_q);
        self.expand(&state.v, &mut ws.sec_v);
        for (i, c) in self.contacts.iter().enumerate() {
            let (p, p_vel) = self.point_motion(ws, c.section, &c.body);
            let normal = c.element.reaction(c.nominal.z - p.z, -p_vel.z);
            let disp = [p.x - c.nominal.x, p.y - c.nominal.y];
            state.anchors[i] = c.element.slide(normal, disp, state.anchors[i]);
        }
    }

    /// Position and velocity (trailer frame) of a point fixed to section j, from `ws.sec_q/sec_v`.
    pub(crate) fn point_motion(&self, ws: &Workspace, j: usize, body: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let s = &ws.sec_q[SEC * j..SEC * (j + 1)];
        let d = &ws.sec_v[SEC * j..SEC * (j + 1)];
        let rot = SectionRotation::new(s[3], s[4], s[5]);
        let r = rot.apply(body);
        let omega = rot.e_roll * d[3] + rot.e_pitch * d[4] + Vector3::z() * d[5];
        let cg = self.cg_nominal[j] + Vector3::new(s[0], s[1], s[2]);
        eq13_15_point(&cg, &Vector3::new(d[0], d[1], d[2]), &omega, &r)
    }

    /// Total mechanical energy, J, for a ship held still or at a constant attitude
    /// (the potential of the loading is only defined when the ship does not rotate).
    pub fn energy(&self, state: &State, ship: &ShipMotion) -> f64 {
        let load = self.frame_load_of(ship);
        let mut ws = self.workspace();
        self.expand(&state.q, &mut ws.sec_q);
        self.expand(&state.v, &mut ws.sec_v);
        let mut e = 0.0;
        for j in 0..self.n_sec {
            let m = &self.sec_mass[SECTION_DOF * j..SECTION_DOF * (j + 1)];
            let d = &ws.sec_v[SEC * j..SEC * j + SECTION_DOF];
            e += 0.5 * m.iter().zip(d).map(|(m, v)| m * v * v).sum::<f64>();
            let (p, _) = self.point_motion(&ws, j, &Vector3::zeros());
            e -= m[0] * load.c.dot(&p);
        }
        for l in self.lashings.iter().filter(|l| !l.parted) {
            let (p, _) = self.point_motion(&ws, l.section, &l.body);
            e += l.element.potential_energy((l.deck - p).norm());
        }
        for (i, c) in self.contacts.iter().enumerate() {
            let (p, _) = self.point_motion(&ws, c.section, &c.body);
            let a = state.anchors[i];
            let stretch = [p.x - c.nominal.x - a[0], p.y - c.nominal.y - a[1]];
            e += c.element.potential_energy(c.nominal.z - p.z, stretch);
        }
        for s in &self.spine {
            e += s.potential_energy(&state.q);
        }
        for s in &self.mode_springs {
            e += s.potential_energy(&state.q);
        }
        for s in &self.spine_sections {
            e += s.potential_energy(&ws.sec_q);
        }
        e
    }

    // ---- construction ------------------------------------------------------------------

    /// Mass matrix of the generalised coordinates (dense).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        let t = self.transform();
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&self.sec_mass));
        t.transpose() * m * t
    }

    /// The constant map T from generalised to section coordinates (`sec = T·q`).
    pub fn transform(&self) -> DMatrix<f64> {
        let n = SECTION_DOF * self.n_sec;
        let mut t = DMatrix::zeros(n, self.ndof);
        let mut e = vec![0.0; self.ndof];
        let mut sec = vec![0.0; SEC * self.n_sec];
        for k in 0..self.ndof {
            e.fill(0.0);
            e[k] = 1.0;
            self.expand(&e, &mut sec);
            for j in 0..self.n_sec {
                for d in 0..SECTION_DOF {
                    t[(SECTION_DOF * j + d, k)] = sec[SEC * j + d];
                }
            }
        }
        t
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn forces_into(
        &self,
        q: &[f64],
        anchors: &[[f64; 2]],
        load: &FrameLoad,
        law: LashingLaw,
        only: Only,
        ws: &mut Workspace,
        out: &mut [f64],
    ) {
        let v = vec![0.0; self.ndof];
        self.generalised_forces(q, &v, anchors, load, law, only, ws, None);
        out.copy_from_slice(&ws.red);
    }

    pub(crate) fn element_names(&self) -> Vec<(Only, String)> {
        let mut v: Vec<(Only, String)> = self
            .params
            .lashings
            .iter()
            .enumerate()
            .map(|(i, l)| (Only::Lashing(i), format!("lashing '{}'", l.id)))
            .collect();
        v.extend(
            self.params.supports.iter().enumerate().map(|(i, s)| (Only::Support(i), format!("support '{}'", s.name))),
        );
        v.push((Only::Spine, "spine".to_string()));
        v
    }

    /// Nominal (unloaded) centre of mass of section j in the trailer frame, m.
    pub fn cg_nominal(&self, j: usize) -> Vector3<f64> {
        self.cg_nominal[j]
    }
    /// Position of section j's centre of mass in the trailer frame for a state, m.
    pub fn cg_in_trailer(&self, state: &State, j: usize) -> Vector3<f64> {
        let mut sec = vec![0.0; SEC * self.n_sec];
        self.expand(&state.q, &mut sec);
        self.cg_nominal[j] + Vector3::new(sec[SEC * j], sec[SEC * j + 1], sec[SEC * j + 2])
    }
    /// The trailer-frame origin relative to the ship's motion reference point, in trailer axes, m.
    pub fn origin_in_trailer(&self) -> Vector3<f64> {
        self.origin_in_trailer
    }
    /// Rotation taking ship-axes vectors into trailer axes.
    pub fn trailer_from_ship(&self) -> Rotation3<f64> {
        self.trailer_from_ship
    }
    /// Number of support contacts (two per support).
    pub fn n_contacts(&self) -> usize {
        self.contacts.len()
    }

    /// Where each support contact (the trailer's footprint on the deck) is at `state`, x and y
    /// in the trailer frame, m, into `xy`; and each section's roll, rad, into `roll`.
    pub fn footprint(&self, state: &State, ws: &mut Workspace, xy: &mut [[f64; 2]], roll: &mut [f64]) {
        self.expand(&state.q, &mut ws.sec_q);
        ws.sec_v.fill(0.0);
        for (c, p) in self.contacts.iter().zip(xy.iter_mut()) {
            let (at, _) = self.point_motion(ws, c.section, &c.body);
            *p = [at.x, at.y];
        }
        for (j, r) in roll.iter_mut().enumerate() {
            *r = ws.sec_q[SEC * j + 3];
        }
    }
}

/// Largest undamped natural frequency of `M·q̈ + K·q = 0`, rad/s.
pub(crate) fn max_frequency(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Option<f64> {
    let (w, _) = modes(m, k)?;
    w.iter().cloned().fold(None, |acc: Option<f64>, x| Some(acc.map_or(x, |a| a.max(x))))
}

/// Undamped natural frequencies (rad/s, ascending) and mass-normalised mode shapes of
/// `M·q̈ + K·q = 0`, by the symmetric eigenproblem `L⁻¹·K·L⁻ᵀ` with `M = L·Lᵀ`.
pub fn modes(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let chol = m.clone().cholesky()?;
    let l = chol.l();
    let l_inv = l.clone().try_inverse()?;
    let ksym = &l_inv * k * l_inv.transpose();
    let ksym = (&ksym + ksym.transpose()) * 0.5;
    let eig = ksym.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let freqs = order.iter().map(|&i| eig.eigenvalues[i].max(0.0).sqrt()).collect();
    let mut shapes = DMatrix::zeros(m.nrows(), m.nrows());
    for (c, &i) in order.iter().enumerate() {
        let phi = l_inv.transpose() * eig.eigenvectors.column(i);
        shapes.set_column(c, &phi);
    }
    Some((freqs, shapes))
}

/// Orientation of a section, `R = Rz(ψ)·Ry(α)·Rx(θ)`, with the axes of its roll and pitch.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SectionRotation {
    st: f64,
    ct: f64,
    sa: f64,
    ca: f64,
    sp: f64,
    cp: f64,
    /// Axis of the section's roll: `Rz(ψ)·Ry(α)·x̂`.
    e_roll: Vector3<f64>,
    /// Axis of its pitch: `Rz(ψ)·ŷ`.
    e_pitch: Vector3<f64>,
}

/// `sin_cos` of the last angle asked for, to reuse when the next one is the same number.
#[derive(Clone, Copy, Debug)]
struct SinCos {
    angle: u64,
    sin_cos: (f64, f64),
}

impl Default for SinCos {
    fn default() -> Self {
        Self { angle: f64::NAN.to_bits(), sin_cos: (f64::NAN, f64::NAN) }
    }
}

impl SinCos {
    /// `angle.sin_cos()`, exactly: computed unless `angle` has the last angle's bits.
    #[inline]
    fn of(&mut self, angle: f64) -> (f64, f64) {
        if angle.to_bits() != self.angle {
            *self = Self { angle: angle.to_bits(), sin_cos: angle.sin_cos() };
        }
        self.sin_cos
    }
}

/// `sin_cos` of angles near a base angle, `x = a + δ`, from the base's by
/// `sin(a + δ) = sin a·cos δ + cos a·sin δ` and `cos(a + δ) = cos a·cos δ − sin a·sin δ`,
/// with `sin δ` and `cos δ` from their Taylor series while `|δ| ≤ 0.01` (truncated after the
/// δ⁷ and δ⁶ terms: the first omitted terms are below 3·10⁻²¹, far under an ulp), and from
/// `sin_cos` itself beyond. Accurate to an ulp or two, not bit-equal to `sin_cos`; as
/// deterministic.
#[derive(Clone, Copy, Debug)]
struct Near {
    angle: f64,
    sin: f64,
    cos: f64,
}

impl Near {
    fn new(angle: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self { angle, sin, cos }
    }

    #[inline]
    fn of(&self, x: f64) -> (f64, f64) {
        let d = x - self.angle;
        if d == 0.0 {
            return (self.sin, self.cos);
        }
        if d.abs() > 1e-2 {
            return x.sin_cos();
        }
        let d2 = d * d;
        let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        let cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
        (self.sin * cd + self.cos * sd, self.cos * cd - self.sin * sd)
    }
}

impl SectionRotation {
    #[inline]
    pub(crate) fn new(roll: f64, pitch: f64, yaw: f64) -> Self {
        Self::from_sin_cos(roll.sin_cos(), pitch.sin_cos(), yaw.sin_cos())
    }

    #[inline]
    fn from_sin_cos((st, ct): (f64, f64), (sa, ca): (f64, f64), (sp, cp): (f64, f64)) -> Self {
        Self {
            st,
            ct,
            sa,
            ca,
            sp,
            cp,
            e_roll: Vector3::new(cp * ca, sp * ca, -sa),
            e_pitch: Vector3::new(-sp, cp, 0.0),
        }
    }

    #[inline]
    pub(crate) fn apply(&self, b: &Vector3<f64>) -> Vector3<f64> {
        let (y1, z1) = (b.y * self.ct - b.z * self.st, b.y * self.st + b.z * self.ct);
        let (x2, z2) = (b.x * self.ca + z1 * self.sa, -b.x * self.sa + z1 * self.ca);
        Vector3::new(x2 * self.cp - y1 * self.sp, x2 * self.sp + y1 * self.cp, z2)
    }
}
