# lashsim/msg/ShipMotion v1: the ship's motion at its motion reference point, one per step.
# Ship axes x forward, y to port, z up; surge, sway, heave in m (earth axes moving with the
# mean speed); roll, pitch, yaw in rad (Z-Y-X Euler angles; positive roll lowers starboard,
# positive pitch lowers the bow).
uint64 step             # exchange step index
float64 t               # simulated time, s
float64[6] disp         # surge, sway, heave (m), roll, pitch, yaw (rad)
float64[6] vel          # their rates (m/s, rad/s)
float64[6] acc          # their accelerations (m/s^2, rad/s^2)
float64 wave_elevation  # wave elevation at the reference point, m
