"""ctypes mirrors of lashsim's shared-memory payloads (see ../lashsim_messages.h).

Each class names its iceoryx2 type with `type_name()`, so that the `iceoryx2` Python
package (0.10) opens lashsim's services with it:

    service = node.service_builder(iox2.ServiceName.new(f"lashsim/{run}/live/trailer/lashings")) \
        .publish_subscribe(Lashings).open_or_create()

Units are SI. The tests check these sizes against the Rust types.
"""

import ctypes

MAX_DOF = 96
MAX_LASHINGS = 32
MAX_SUPPORTS = 8


class ShipMotion(ctypes.Structure):
    """Ship motion at the reference point."""

    _fields_ = [
        ("step", ctypes.c_uint64),
        ("t", ctypes.c_double),
        ("disp", ctypes.c_double * 6),
        ("vel", ctypes.c_double * 6),
        ("acc", ctypes.c_double * 6),
        ("wave_elevation", ctypes.c_double),
    ]

    @staticmethod
    def type_name() -> str:
        return "lashsim::ShipMotion::v1"


class TrailerState(ctypes.Structure):
    """The trailer's state: the first n_dof coordinates and n_anchors anchors are used."""

    _fields_ = [
        ("step", ctypes.c_uint64),
        ("t", ctypes.c_double),
        ("n_dof", ctypes.c_uint32),
        ("n_anchors", ctypes.c_uint32),
        ("q", ctypes.c_double * MAX_DOF),
        ("v", ctypes.c_double * MAX_DOF),
        ("anchors", (ctypes.c_double * 2) * (2 * MAX_SUPPORTS)),
    ]

    @staticmethod
    def type_name() -> str:
        return "lashsim::TrailerState::v1"


class Lashing(ctypes.Structure):
    """One lashing."""

    _fields_ = [
        ("tension", ctypes.c_double),
        ("force", ctypes.c_double * 3),
        ("length", ctypes.c_double),
        ("elongation", ctypes.c_double),
        ("utilisation", ctypes.c_double),
        ("slack", ctypes.c_uint8),  # before moment, as on the wire
        ("reserved", ctypes.c_uint8 * 7),
        ("moment", ctypes.c_double * 3),
    ]


class Lashings(ctypes.Structure):
    """Every lashing, in scenario order: the first `count` are used."""

    _fields_ = [
        ("step", ctypes.c_uint64),
        ("t", ctypes.c_double),
        ("count", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("lashings", Lashing * MAX_LASHINGS),
    ]

    @staticmethod
    def type_name() -> str:
        return "lashsim::Lashings::v2"


class Support(ctypes.Structure):
    """One support, port and starboard contacts."""

    _fields_ = [
        ("port_normal", ctypes.c_double),
        ("port_friction", ctypes.c_double * 2),
        ("starboard_normal", ctypes.c_double),
        ("starboard_friction", ctypes.c_double * 2),
        ("force", ctypes.c_double * 3),
        ("moment", ctypes.c_double * 3),
    ]


class Supports(ctypes.Structure):
    """Every support, in scenario order: the first `count` are used."""

    _fields_ = [
        ("step", ctypes.c_uint64),
        ("t", ctypes.c_double),
        ("count", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("supports", Support * MAX_SUPPORTS),
    ]

    @staticmethod
    def type_name() -> str:
        return "lashsim::Supports::v1"
