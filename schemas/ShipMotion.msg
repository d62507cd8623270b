# lashsim/msg/ShipMotion v1: The ship's motion at its motion reference point, one per step.
# Ship axes x forward, y to port, z up; surge, sway, heave in m (earth axes moving with
# the mean speed); roll, pitch, yaw in rad (Z-Y-X Euler angles; positive roll lowers
# starboard, positive pitch lowers the bow).
# Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
uint64 step             # Exchange step index.
float64 t               # Simulated time. [s]
float64[6] disp         # Surge, sway, heave, roll, pitch, yaw. [m, rad]
float64[6] vel          # Their rates. [m/s, rad/s]
float64[6] acc          # Their accelerations. [m/s^2, rad/s^2]
float64 wave_elevation  # Wave elevation at the reference point. [m]
