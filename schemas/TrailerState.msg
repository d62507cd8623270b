# lashsim/msg/TrailerState v2: The trailer's generalised coordinates relative to the deck.
# Rigid chassis: x, y, z (m), pitch, yaw (rad), then one roll (rad) per section.
# Flexible chassis (modal, the default): the rigid chassis's, then the amplitude of each
# kept spine mode (its largest component's, m or rad), vertical modes before lateral.
# Flexible chassis (nodal): x, y, z (m), roll, pitch (rad) of each section in turn.
# The run description names every coordinate.
# Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
uint64 step               # Exchange step index.
float64 t                 # Simulated time. [s]
float64[] q               # Coordinates (m or rad).
float64[] v               # Their rates (m/s or rad/s).
lashsim/Anchor[] anchors  # Friction anchors, port then starboard of each support in turn.
================================================================================
MSG: lashsim/Anchor
# One friction anchor: where a support side's stick-slip friction spring is anchored.
float64 x  # Deck x of the anchor. [m]
float64 y  # Deck y of the anchor. [m]
