# lashsim/msg/Lashings v2: Every lashing's state at the end of a step, in scenario order.
# Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
uint64 step                 # Exchange step index.
float64 t                   # Simulated time. [s]
lashsim/Lashing[] lashings  # One per lashing.
================================================================================
MSG: lashsim/Lashing
# One lashing. Forces and moments in deck (ship) axes; moments about the trailer's
# nominal centre of gravity.
float64 tension      # Tension, never negative. [N]
float64[3] force     # Force of the lashing on the trailer. [N]
float64 length       # Length. [m]
float64 elongation   # Elongation L - L0 (negative while slack). [m]
float64 utilisation  # Tension / MSL. [1]
bool slack           # 1 while slack (carries no load), else 0.
float64[3] moment    # Moment of the lashing on the trailer. [N m]
