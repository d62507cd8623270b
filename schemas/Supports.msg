# lashsim/msg/Supports v1: trestle and suspension forces at the end of a step.
uint64 step                  # exchange step index
float64 t                    # simulated time, s
lashsim/Support[] supports   # one per support, in scenario order
================================================================================
MSG: lashsim/Support
# One support (trestle or suspension), both sides. Deck axes; moments about the trailer's
# nominal centre of gravity.
float64 port_normal          # vertical reaction of the port contact on the trailer, N
float64[2] port_friction     # its friction force (x, y), N
float64 starboard_normal     # vertical reaction of the starboard contact, N
float64[2] starboard_friction
float64[3] force             # total force of the support on the trailer, N
float64[3] moment            # total moment, N m
