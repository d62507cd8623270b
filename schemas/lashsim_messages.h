/*
 * lashsim message payloads for C and C++ monitors: the shared-memory layouts of the
 * `#[repr(C)]` payloads, published on the iceoryx2 services
 *
 *   lashsim/<run>/ship/motion          lashsim_ShipMotion       "lashsim::ShipMotion::v1"
 *   lashsim/<run>/trailer/state        lashsim_TrailerState     "lashsim::TrailerState::v2"
 *   lashsim/<run>/trailer/lashings     lashsim_Lashings         "lashsim::Lashings::v2"
 *   lashsim/<run>/trailer/supports     lashsim_Supports         "lashsim::Supports::v1"
 *   lashsim/<run>/run/description      lashsim_RunDescription   "lashsim::RunDescription::v2"
 *   lashsim/<run>/trailer/events       lashsim_TrailerEvent     "lashsim::TrailerEvent::v1"
 *
 * and their lossy live copies under lashsim/<run>/live/..., which is where a monitor should
 * subscribe (it can then neither slow the run nor take samples from the recorder). The
 * user header is empty ("()"). Open a service with the payload's type name, size and
 * alignment; C++ picks the type name up from IOX2_TYPE_NAME.
 *
 * Memory order is wire order: the fields come in the order of the `.msg` schemas, with
 * sequence lengths and padding added. Units are SI (m, rad, s, N, N m).
 *
 * Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
 */
#ifndef LASHSIM_MESSAGES_H
#define LASHSIM_MESSAGES_H

#include <stdint.h>

#define LASHSIM_MAX_DOF 96
#define LASHSIM_MAX_LASHINGS 32
#define LASHSIM_MAX_SUPPORTS 8

#define LASHSIM_SHIP_MOTION_TYPE_NAME "lashsim::ShipMotion::v1"
#define LASHSIM_SHIP_MOTION_TOPIC "ship/motion"
#define LASHSIM_TRAILER_STATE_TYPE_NAME "lashsim::TrailerState::v2"
#define LASHSIM_TRAILER_STATE_TOPIC "trailer/state"
#define LASHSIM_LASHINGS_TYPE_NAME "lashsim::Lashings::v2"
#define LASHSIM_LASHINGS_TOPIC "trailer/lashings"
#define LASHSIM_SUPPORTS_TYPE_NAME "lashsim::Supports::v1"
#define LASHSIM_SUPPORTS_TOPIC "trailer/supports"
#define LASHSIM_RUN_DESCRIPTION_TYPE_NAME "lashsim::RunDescription::v2"
#define LASHSIM_RUN_DESCRIPTION_TOPIC "run/description"
#define LASHSIM_TRAILER_EVENT_TYPE_NAME "lashsim::TrailerEvent::v1"
#define LASHSIM_TRAILER_EVENT_TOPIC "trailer/events"

#ifdef __cplusplus
#define LASHSIM_TYPE_NAME(name) static constexpr const char* IOX2_TYPE_NAME = name;
#else
#define LASHSIM_TYPE_NAME(name)
#endif

/* The ship's motion at its motion reference point, one per step.
 * Ship axes x forward, y to port, z up; surge, sway, heave in m (earth axes moving with
 * the mean speed); roll, pitch, yaw in rad (Z-Y-X Euler angles; positive roll lowers
 * starboard, positive pitch lowers the bow).
 * 168 bytes, aligned to 8. */
typedef struct lashsim_ShipMotion {
    LASHSIM_TYPE_NAME(LASHSIM_SHIP_MOTION_TYPE_NAME)
    uint64_t step; /* Exchange step index. */
    double t; /* Simulated time. [s] */
    double disp[6]; /* Surge, sway, heave, roll, pitch, yaw. [m, rad] */
    double vel[6]; /* Their rates. [m/s, rad/s] */
    double acc[6]; /* Their accelerations. [m/s^2, rad/s^2] */
    double wave_elevation; /* Wave elevation at the reference point. [m] */
} lashsim_ShipMotion;

/* One friction anchor: where a support side's stick-slip friction spring is anchored.
 * 16 bytes, aligned to 8. */
typedef struct lashsim_Anchor {
    double x; /* Deck x of the anchor. [m] */
    double y; /* Deck y of the anchor. [m] */
} lashsim_Anchor;

/* The trailer's generalised coordinates relative to the deck.
 * Rigid chassis: x, y, z (m), pitch, yaw (rad), then one roll (rad) per section.
 * Flexible chassis (modal, the default): the rigid chassis's, then the amplitude of each
 * kept spine mode (its largest component's, m or rad), vertical modes before lateral.
 * Flexible chassis (nodal): x, y, z (m), roll, pitch (rad) of each section in turn.
 * The run description names every coordinate.
 * 1816 bytes, aligned to 8. */
typedef struct lashsim_TrailerState {
    LASHSIM_TYPE_NAME(LASHSIM_TRAILER_STATE_TYPE_NAME)
    uint64_t step; /* Exchange step index. */
    double t; /* Simulated time. [s] */
    uint32_t n_dof; /* Number of coordinates used, of `q` and of `v`. (On the wire: the length of its sequences.) */
    uint32_t n_anchors; /* Number of friction anchors used (two per support: port, starboard). (On the wire: the length of its sequences.) */
    double q[LASHSIM_MAX_DOF]; /* Coordinates (m or rad). The first `n_dof` are used. */
    double v[LASHSIM_MAX_DOF]; /* Their rates (m/s or rad/s). The first `n_dof` are used. */
    lashsim_Anchor anchors[2 * LASHSIM_MAX_SUPPORTS]; /* Friction anchors, port then starboard of each support in turn. The first `n_anchors` are used. */
} lashsim_TrailerState;

/* One lashing. Forces and moments in deck (ship) axes; moments about the trailer's
 * nominal centre of gravity.
 * 88 bytes, aligned to 8. */
typedef struct lashsim_Lashing {
    double tension; /* Tension, never negative. [N] */
    double force[3]; /* Force of the lashing on the trailer. [N] */
    double length; /* Length. [m] */
    double elongation; /* Elongation L - L0 (negative while slack). [m] */
    double utilisation; /* Tension / MSL. [1] */
    uint8_t slack; /* 1 while slack (carries no load), else 0. (0 or 1; bool on the wire) */
    uint8_t reserved[7]; /* Padding, zero. (Not on the wire.) */
    double moment[3]; /* Moment of the lashing on the trailer. [N m] */
} lashsim_Lashing;

/* Every lashing's state at the end of a step, in scenario order.
 * 2840 bytes, aligned to 8. */
typedef struct lashsim_Lashings {
    LASHSIM_TYPE_NAME(LASHSIM_LASHINGS_TYPE_NAME)
    uint64_t step; /* Exchange step index. */
    double t; /* Simulated time. [s] */
    uint32_t count; /* Number of lashings used. (On the wire: the length of its sequences.) */
    uint32_t reserved; /* Padding, zero. (Not on the wire.) */
    lashsim_Lashing lashings[LASHSIM_MAX_LASHINGS]; /* One per lashing. The first `count` are used. */
} lashsim_Lashings;

/* One support (trestle or suspension), both sides. Deck axes; moments about the
 * trailer's nominal centre of gravity.
 * 96 bytes, aligned to 8. */
typedef struct lashsim_Support {
    double port_normal; /* Vertical reaction of the port contact on the trailer. [N] */
    double port_friction[2]; /* Its friction force (x, y). [N] */
    double starboard_normal; /* Vertical reaction of the starboard contact. [N] */
    double starboard_friction[2]; /* Its friction force (x, y). [N] */
    double force[3]; /* Total force of the support on the trailer. [N] */
    double moment[3]; /* Total moment of the support on the trailer. [N m] */
} lashsim_Support;

/* Trestle and suspension forces at the end of a step.
 * 792 bytes, aligned to 8. */
typedef struct lashsim_Supports {
    LASHSIM_TYPE_NAME(LASHSIM_SUPPORTS_TYPE_NAME)
    uint64_t step; /* Exchange step index. */
    double t; /* Simulated time. [s] */
    uint32_t count; /* Number of supports used. (On the wire: the length of its sequences.) */
    uint32_t reserved; /* Padding, zero. (Not on the wire.) */
    lashsim_Support supports[LASHSIM_MAX_SUPPORTS]; /* One per support, in scenario order. The first `count` are used. */
} lashsim_Supports;

/* One lashing of a run, as the scenario names it.
 * 56 bytes, aligned to 8. */
typedef struct lashsim_LashingInfo {
    char id[32]; /* Its id (`L1`): the name every command, file and monitor gives it. (UTF-8, NUL-padded; a string on the wire.) */
    uint8_t side; /* 0 on the trailer's port side, 1 on its starboard side. */
    uint8_t reserved[7]; /* Padding, zero. (Not on the wire.) */
    double msl; /* Maximum securing load. [N] */
    double breaking_load; /* Breaking load: at this tension it parts (infinite for one that never does). [N] */
} lashsim_LashingInfo;

/* One support of a run.
 * 32 bytes, aligned to 1. */
typedef struct lashsim_SupportInfo {
    char name[32]; /* Its name, as the scenario gives it. (UTF-8, NUL-padded; a string on the wire.) */
} lashsim_SupportInfo;

/* One generalised coordinate of a run's trailer model.
 * 56 bytes, aligned to 1. */
typedef struct lashsim_DofInfo {
    char name[48]; /* Its name, e.g. `chassis x` or `section trestle roll`. (UTF-8, NUL-padded; a string on the wire.) */
    uint8_t angle; /* 1 if it is an angle (rad), 0 if a length (m). */
    uint8_t reserved[7]; /* Padding, zero. (Not on the wire.) */
} lashsim_DofInfo;

/* What a run is: its id and scenario, and the names of its lashings, supports and
 * coordinates in the order the other messages carry them. Published once, latched, on
 * `lashsim/<run>/run/description` (a late subscriber gets it), so that any monitor can
 * name a lashing `L1` without the scenario file.
 * 7680 bytes, aligned to 8. */
typedef struct lashsim_RunDescription {
    LASHSIM_TYPE_NAME(LASHSIM_RUN_DESCRIPTION_TYPE_NAME)
    char run_id[72]; /* Run id. (UTF-8, NUL-padded; a string on the wire.) */
    char scenario_name[128]; /* Scenario name. (UTF-8, NUL-padded; a string on the wire.) */
    char version[32]; /* lashsim version that runs it. (UTF-8, NUL-padded; a string on the wire.) */
    double step_s; /* Exchange step. [s] */
    uint32_t n_lashings; /* Number of lashings used. (On the wire: the length of its sequences.) */
    uint32_t n_supports; /* Number of supports used. (On the wire: the length of its sequences.) */
    uint32_t n_dof; /* Number of coordinates used. (On the wire: the length of its sequences.) */
    uint32_t reserved; /* Padding, zero. (Not on the wire.) */
    lashsim_LashingInfo lashings[LASHSIM_MAX_LASHINGS]; /* The lashings, in message order. The first `n_lashings` are used. */
    lashsim_SupportInfo supports[LASHSIM_MAX_SUPPORTS]; /* The supports, in message order. The first `n_supports` are used. */
    lashsim_DofInfo dofs[LASHSIM_MAX_DOF]; /* The coordinates, in the order of `TrailerState.q`. The first `n_dof` are used. */
} lashsim_RunDescription;

/* One event of a run, published when it happens on the reliable `trailer/events`: a
 * lashing parted, a support side lifted off or landed, a support started or stopped
 * sliding, the cargo was lost (`docs/verdict.md`).
 * 80 bytes, aligned to 8. */
typedef struct lashsim_TrailerEvent {
    LASHSIM_TYPE_NAME(LASHSIM_TRAILER_EVENT_TYPE_NAME)
    uint64_t step; /* Exchange step in which it was seen. */
    double t; /* When it happened (a parting is located within its step). [s] */
    uint32_t kind; /* What: 0 lashing-parted, 1 lifted-off, 2 landed, 3 sliding-started, 4 sliding-stopped, 5 cargo-lost. */
    uint32_t index; /* Of which lashing, support side (support i: 2i port, 2i + 1 starboard) or support; for cargo-lost, 0 by displacement and 1 by tilt. */
    double value; /* The figure with it: a tension (N), a reaction (N), a slide (m), a displacement (m) or a tilt (rad). [N, m or rad] */
    char subject[48]; /* Its subject by name: a lashing id, a support side (`trestle port`), a support, or `displacement` / `tilt`. (UTF-8, NUL-padded; a string on the wire.) */
} lashsim_TrailerEvent;

#endif /* LASHSIM_MESSAGES_H */
