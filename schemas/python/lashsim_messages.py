"""ctypes mirrors of lashsim's shared-memory payloads (see ../lashsim_messages.h).

Each payload class names its iceoryx2 type with `type_name()` and its service with
`service_name(run)`, so that the `iceoryx2` Python package (0.10) opens lashsim's
services with it:

    service = node.service_builder(iox2.ServiceName.new(Lashings.service_name(run))) \
        .publish_subscribe(Lashings).open_or_create()

Memory order is wire order. Units are SI.

Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
"""

import ctypes

MAX_DOF = 96
MAX_LASHINGS = 32
MAX_SUPPORTS = 8


class ShipMotion(ctypes.Structure):
    """The ship's motion at its motion reference point, one per step.
    Ship axes x forward, y to port, z up; surge, sway, heave in m (earth axes moving with
    the mean speed); roll, pitch, yaw in rad (Z-Y-X Euler angles; positive roll lowers
    starboard, positive pitch lowers the bow).

    168 bytes, aligned to 8.
    """

    _fields_ = [
        ("step", ctypes.c_uint64),  # Exchange step index.
        ("t", ctypes.c_double),  # Simulated time. [s]
        ("disp", ctypes.c_double * 6),  # Surge, sway, heave, roll, pitch, yaw. [m, rad]
        ("vel", ctypes.c_double * 6),  # Their rates. [m/s, rad/s]
        ("acc", ctypes.c_double * 6),  # Their accelerations. [m/s^2, rad/s^2]
        ("wave_elevation", ctypes.c_double),  # Wave elevation at the reference point. [m]
    ]

    TOPIC = "ship/motion"

    @staticmethod
    def type_name() -> str:
        return "lashsim::ShipMotion::v1"

    @classmethod
    def service_name(cls, run: str, live: bool = True) -> str:
        return f"lashsim/{run}/{'live/' if live else ''}{cls.TOPIC}"


class Anchor(ctypes.Structure):
    """One friction anchor: where a support side's stick-slip friction spring is anchored.

    16 bytes, aligned to 8.
    """

    _fields_ = [
        ("x", ctypes.c_double),  # Deck x of the anchor. [m]
        ("y", ctypes.c_double),  # Deck y of the anchor. [m]
    ]


class TrailerState(ctypes.Structure):
    """The trailer's generalised coordinates relative to the deck.
    Rigid chassis: x, y, z (m), pitch, yaw (rad), then one roll (rad) per section.
    Flexible chassis (modal, the default): the rigid chassis's, then the amplitude of each
    kept spine mode (its largest component's, m or rad), vertical modes before lateral.
    Flexible chassis (nodal): x, y, z (m), roll, pitch (rad) of each section in turn.
    The run description names every coordinate.

    1816 bytes, aligned to 8.
    """

    _fields_ = [
        ("step", ctypes.c_uint64),  # Exchange step index.
        ("t", ctypes.c_double),  # Simulated time. [s]
        ("n_dof", ctypes.c_uint32),  # Number of coordinates used, of `q` and of `v`. (On the wire: the length of its sequences.)
        ("n_anchors", ctypes.c_uint32),  # Number of friction anchors used (two per support: port, starboard). (On the wire: the length of its sequences.)
        ("q", ctypes.c_double * MAX_DOF),  # Coordinates (m or rad). The first `n_dof` are used.
        ("v", ctypes.c_double * MAX_DOF),  # Their rates (m/s or rad/s). The first `n_dof` are used.
        ("anchors", Anchor * (2 * MAX_SUPPORTS)),  # Friction anchors, port then starboard of each support in turn. The first `n_anchors` are used.
    ]

    TOPIC = "trailer/state"

    @staticmethod
    def type_name() -> str:
        return "lashsim::TrailerState::v2"

    @classmethod
    def service_name(cls, run: str, live: bool = True) -> str:
        return f"lashsim/{run}/{'live/' if live else ''}{cls.TOPIC}"


class Lashing(ctypes.Structure):
    """One lashing. Forces and moments in deck (ship) axes; moments about the trailer's
    nominal centre of gravity.

    88 bytes, aligned to 8.
    """

    _fields_ = [
        ("tension", ctypes.c_double),  # Tension, never negative. [N]
        ("force", ctypes.c_double * 3),  # Force of the lashing on the trailer. [N]
        ("length", ctypes.c_double),  # Length. [m]
        ("elongation", ctypes.c_double),  # Elongation L - L0 (negative while slack). [m]
        ("utilisation", ctypes.c_double),  # Tension / MSL. [1]
        ("slack", ctypes.c_uint8),  # 1 while slack (carries no load), else 0. (0 or 1; bool on the wire)
        ("reserved", ctypes.c_uint8 * 7),  # Padding, zero. (Not on the wire.)
        ("moment", ctypes.c_double * 3),  # Moment of the lashing on the trailer. [N m]
    ]


class Lashings(ctypes.Structure):
    """Every lashing's state at the end of a step, in scenario order.

    2840 bytes, aligned to 8.
    """

    _fields_ = [
        ("step", ctypes.c_uint64),  # Exchange step index.
        ("t", ctypes.c_double),  # Simulated time. [s]
        ("count", ctypes.c_uint32),  # Number of lashings used. (On the wire: the length of its sequences.)
        ("reserved", ctypes.c_uint32),  # Padding, zero. (Not on the wire.)
        ("lashings", Lashing * MAX_LASHINGS),  # One per lashing. The first `count` are used.
    ]

    TOPIC = "trailer/lashings"

    @staticmethod
    def type_name() -> str:
        return "lashsim::Lashings::v2"

    @classmethod
    def service_name(cls, run: str, live: bool = True) -> str:
        return f"lashsim/{run}/{'live/' if live else ''}{cls.TOPIC}"


class Support(ctypes.Structure):
    """One support (trestle or suspension), both sides. Deck axes; moments about the
    trailer's nominal centre of gravity.

    96 bytes, aligned to 8.
    """

    _fields_ = [
        ("port_normal", ctypes.c_double),  # Vertical reaction of the port contact on the trailer. [N]
        ("port_friction", ctypes.c_double * 2),  # Its friction force (x, y). [N]
        ("starboard_normal", ctypes.c_double),  # Vertical reaction of the starboard contact. [N]
        ("starboard_friction", ctypes.c_double * 2),  # Its friction force (x, y). [N]
        ("force", ctypes.c_double * 3),  # Total force of the support on the trailer. [N]
        ("moment", ctypes.c_double * 3),  # Total moment of the support on the trailer. [N m]
    ]


class Supports(ctypes.Structure):
    """Trestle and suspension forces at the end of a step.

    792 bytes, aligned to 8.
    """

    _fields_ = [
        ("step", ctypes.c_uint64),  # Exchange step index.
        ("t", ctypes.c_double),  # Simulated time. [s]
        ("count", ctypes.c_uint32),  # Number of supports used. (On the wire: the length of its sequences.)
        ("reserved", ctypes.c_uint32),  # Padding, zero. (Not on the wire.)
        ("supports", Support * MAX_SUPPORTS),  # One per support, in scenario order. The first `count` are used.
    ]

    TOPIC = "trailer/supports"

    @staticmethod
    def type_name() -> str:
        return "lashsim::Supports::v1"

    @classmethod
    def service_name(cls, run: str, live: bool = True) -> str:
        return f"lashsim/{run}/{'live/' if live else ''}{cls.TOPIC}"


class LashingInfo(ctypes.Structure):
    """One lashing of a run, as the scenario names it.

    56 bytes, aligned to 8.
    """

    _fields_ = [
        ("id", ctypes.c_char * 32),  # Its id (`L1`): the name every command, file and monitor gives it. (UTF-8, NUL-padded; a string on the wire.)
        ("side", ctypes.c_uint8),  # 0 on the trailer's port side, 1 on its starboard side.
        ("reserved", ctypes.c_uint8 * 7),  # Padding, zero. (Not on the wire.)
        ("msl", ctypes.c_double),  # Maximum securing load. [N]
        ("breaking_load", ctypes.c_double),  # Breaking load: at this tension it parts (infinite for one that never does). [N]
    ]


class SupportInfo(ctypes.Structure):
    """One support of a run.

    32 bytes, aligned to 1.
    """

    _fields_ = [
        ("name", ctypes.c_char * 32),  # Its name, as the scenario gives it. (UTF-8, NUL-padded; a string on the wire.)
    ]


class DofInfo(ctypes.Structure):
    """One generalised coordinate of a run's trailer model.

    56 bytes, aligned to 1.
    """

    _fields_ = [
        ("name", ctypes.c_char * 48),  # Its name, e.g. `chassis x` or `section trestle roll`. (UTF-8, NUL-padded; a string on the wire.)
        ("angle", ctypes.c_uint8),  # 1 if it is an angle (rad), 0 if a length (m).
        ("reserved", ctypes.c_uint8 * 7),  # Padding, zero. (Not on the wire.)
    ]


class RunDescription(ctypes.Structure):
    """What a run is: its id and scenario, and the names of its lashings, supports and
    coordinates in the order the other messages carry them. Published once, latched, on
    `lashsim/<run>/run/description` (a late subscriber gets it), so that any monitor can
    name a lashing `L1` without the scenario file.

    7680 bytes, aligned to 8.
    """

    _fields_ = [
        ("run_id", ctypes.c_char * 72),  # Run id. (UTF-8, NUL-padded; a string on the wire.)
        ("scenario_name", ctypes.c_char * 128),  # Scenario name. (UTF-8, NUL-padded; a string on the wire.)
        ("version", ctypes.c_char * 32),  # lashsim version that runs it. (UTF-8, NUL-padded; a string on the wire.)
        ("step_s", ctypes.c_double),  # Exchange step. [s]
        ("n_lashings", ctypes.c_uint32),  # Number of lashings used. (On the wire: the length of its sequences.)
        ("n_supports", ctypes.c_uint32),  # Number of supports used. (On the wire: the length of its sequences.)
        ("n_dof", ctypes.c_uint32),  # Number of coordinates used. (On the wire: the length of its sequences.)
        ("reserved", ctypes.c_uint32),  # Padding, zero. (Not on the wire.)
        ("lashings", LashingInfo * MAX_LASHINGS),  # The lashings, in message order. The first `n_lashings` are used.
        ("supports", SupportInfo * MAX_SUPPORTS),  # The supports, in message order. The first `n_supports` are used.
        ("dofs", DofInfo * MAX_DOF),  # The coordinates, in the order of `TrailerState.q`. The first `n_dof` are used.
    ]

    TOPIC = "run/description"

    @staticmethod
    def type_name() -> str:
        return "lashsim::RunDescription::v2"

    @classmethod
    def service_name(cls, run: str, live: bool = True) -> str:
        return f"lashsim/{run}/{'live/' if live else ''}{cls.TOPIC}"


class TrailerEvent(ctypes.Structure):
    """One event of a run, published when it happens on the reliable `trailer/events`: a
    lashing parted, a support side lifted off or landed, a support started or stopped
    sliding, the cargo was lost (`docs/verdict.md`).

    80 bytes, aligned to 8.
    """

    _fields_ = [
        ("step", ctypes.c_uint64),  # Exchange step in which it was seen.
        ("t", ctypes.c_double),  # When it happened (a parting is located within its step). [s]
        ("kind", ctypes.c_uint32),  # What: 0 lashing-parted, 1 lifted-off, 2 landed, 3 sliding-started, 4 sliding-stopped, 5 cargo-lost.
        ("index", ctypes.c_uint32),  # Of which lashing, support side (support i: 2i port, 2i + 1 starboard) or support; for cargo-lost, 0 by displacement and 1 by tilt.
        ("value", ctypes.c_double),  # The figure with it: a tension (N), a reaction (N), a slide (m), a displacement (m) or a tilt (rad). [N, m or rad]
        ("subject", ctypes.c_char * 48),  # Its subject by name: a lashing id, a support side (`trestle port`), a support, or `displacement` / `tilt`. (UTF-8, NUL-padded; a string on the wire.)
    ]

    TOPIC = "trailer/events"

    @staticmethod
    def type_name() -> str:
        return "lashsim::TrailerEvent::v1"

    @classmethod
    def service_name(cls, run: str, live: bool = True) -> str:
        return f"lashsim/{run}/{'live/' if live else ''}{cls.TOPIC}"


CHANNELS = [ShipMotion, TrailerState, Lashings, Supports, RunDescription, TrailerEvent]
