/*
 * lashsim message payloads for C and C++ monitors: the shared-memory layouts of the
 * `#[repr(C)]` types in crates/messages, published on the iceoryx2 services
 *
 *   lashsim/<run>/ship/motion         lashsim_ShipMotion    "lashsim::ShipMotion::v1"
 *   lashsim/<run>/trailer/state       lashsim_TrailerState  "lashsim::TrailerState::v1"
 *   lashsim/<run>/trailer/lashings    lashsim_Lashings      "lashsim::Lashings::v1"
 *   lashsim/<run>/trailer/supports    lashsim_Supports      "lashsim::Supports::v1"
 *
 * and their lossy live copies under lashsim/<run>/live/..., which is where a monitor should
 * subscribe (it can then neither slow the run nor take samples from the recorder). The
 * user header is empty ("()"). Open a service with the payload's type name, size and
 * alignment; C++ picks the type name up from IOX2_TYPE_NAME.
 *
 * Units are SI (m, rad, s, N, N m). tests/layout.rs checks every size, alignment and offset
 * here against the Rust types.
 */
#ifndef LASHSIM_MESSAGES_H
#define LASHSIM_MESSAGES_H

#include <stdint.h>

#define LASHSIM_MAX_DOF 96
#define LASHSIM_MAX_LASHINGS 32
#define LASHSIM_MAX_SUPPORTS 8

#define LASHSIM_SHIP_MOTION_TYPE_NAME "lashsim::ShipMotion::v1"
#define LASHSIM_TRAILER_STATE_TYPE_NAME "lashsim::TrailerState::v1"
#define LASHSIM_LASHINGS_TYPE_NAME "lashsim::Lashings::v2"
#define LASHSIM_SUPPORTS_TYPE_NAME "lashsim::Supports::v1"

#ifdef __cplusplus
#define LASHSIM_TYPE_NAME(name) static constexpr const char* IOX2_TYPE_NAME = name;
#else
#define LASHSIM_TYPE_NAME(name)
#endif

/* Ship motion at the reference point. */
typedef struct lashsim_ShipMotion {
    LASHSIM_TYPE_NAME(LASHSIM_SHIP_MOTION_TYPE_NAME)
    uint64_t step;         /* exchange step index */
    double t;              /* simulated time, s */
    double disp[6];        /* surge, sway, heave (m), roll, pitch, yaw (rad) */
    double vel[6];         /* their rates */
    double acc[6];         /* their accelerations */
    double wave_elevation; /* at the reference point, m */
} lashsim_ShipMotion;

/* The trailer's state: the first n_dof coordinates and n_anchors friction anchors are used. */
typedef struct lashsim_TrailerState {
    LASHSIM_TYPE_NAME(LASHSIM_TRAILER_STATE_TYPE_NAME)
    uint64_t step;
    double t;
    uint32_t n_dof;
    uint32_t n_anchors;
    double q[LASHSIM_MAX_DOF];                       /* coordinates, m and rad */
    double v[LASHSIM_MAX_DOF];                       /* rates */
    double anchors[2 * LASHSIM_MAX_SUPPORTS][2];     /* x, y per support side, m */
} lashsim_TrailerState;

/* One lashing. */
typedef struct lashsim_Lashing {
    double tension;     /* N, never negative */
    double force[3];    /* on the trailer, deck axes, N */
    double length;      /* m */
    double elongation;  /* L - L0, m (negative while slack) */
    double utilisation; /* tension / MSL */
    uint8_t slack;      /* 1 while slack; before moment, as on the wire */
    uint8_t reserved[7];
    double moment[3];   /* about the trailer's nominal centre of gravity, N m */
} lashsim_Lashing;

/* Every lashing, in scenario order: the first `count` are used. */
typedef struct lashsim_Lashings {
    LASHSIM_TYPE_NAME(LASHSIM_LASHINGS_TYPE_NAME)
    uint64_t step;
    double t;
    uint32_t count;
    uint32_t reserved;
    lashsim_Lashing lashings[LASHSIM_MAX_LASHINGS];
} lashsim_Lashings;

/* One support (trestle or suspension), port and starboard contacts. */
typedef struct lashsim_Support {
    double port_normal;           /* vertical reaction on the trailer, N */
    double port_friction[2];      /* friction force x, y, N */
    double starboard_normal;
    double starboard_friction[2];
    double force[3];              /* total force on the trailer, deck axes, N */
    double moment[3];             /* total moment about the nominal centre of gravity, N m */
} lashsim_Support;

/* Every support, in scenario order: the first `count` are used. */
typedef struct lashsim_Supports {
    LASHSIM_TYPE_NAME(LASHSIM_SUPPORTS_TYPE_NAME)
    uint64_t step;
    double t;
    uint32_t count;
    uint32_t reserved;
    lashsim_Support supports[LASHSIM_MAX_SUPPORTS];
} lashsim_Supports;

#endif /* LASHSIM_MESSAGES_H */
