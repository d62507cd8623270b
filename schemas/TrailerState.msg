# lashsim/msg/TrailerState v1: the trailer's generalised coordinates relative to the deck.
# Rigid chassis: x, y, z (m), pitch, yaw (rad), then one roll (rad) per section.
# Flexible chassis: x, y, z (m), roll, pitch (rad) of each section in turn.
uint64 step          # exchange step index
float64 t            # simulated time, s
float64[] q          # coordinates (m, rad)
float64[] v          # their rates (m/s, rad/s)
float64[] anchors    # friction anchors, x and y per support side (m)
