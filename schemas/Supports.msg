# lashsim/msg/Supports v1: Trestle and suspension forces at the end of a step.
# Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
uint64 step                 # Exchange step index.
float64 t                   # Simulated time. [s]
lashsim/Support[] supports  # One per support, in scenario order.
================================================================================
MSG: lashsim/Support
# One support (trestle or suspension), both sides. Deck axes; moments about the
# trailer's nominal centre of gravity.
float64 port_normal            # Vertical reaction of the port contact on the trailer. [N]
float64[2] port_friction       # Its friction force (x, y). [N]
float64 starboard_normal       # Vertical reaction of the starboard contact. [N]
float64[2] starboard_friction  # Its friction force (x, y). [N]
float64[3] force               # Total force of the support on the trailer. [N]
float64[3] moment              # Total moment of the support on the trailer. [N m]
