# lashsim/msg/Lashings v1: every lashing's state at the end of a step, in scenario order.
uint64 step                  # exchange step index
float64 t                    # simulated time, s
lashsim/Lashing[] lashings   # one per lashing
================================================================================
MSG: lashsim/Lashing
# One lashing. Forces and moments in deck (ship) axes; moments about the trailer's nominal
# centre of gravity.
float64 tension       # N, never negative
float64[3] force      # force of the lashing on the trailer, N
float64 length        # m
float64 elongation    # L - L0, m (negative while slack)
float64 utilisation   # tension / MSL
bool slack            # carries no load
float64[3] moment     # moment of the lashing on the trailer, N m
