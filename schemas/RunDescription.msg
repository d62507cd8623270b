# lashsim/msg/RunDescription v2: What a run is: its id and scenario, and the names of its lashings, supports and
# coordinates in the order the other messages carry them. Published once, latched, on
# `lashsim/<run>/run/description` (a late subscriber gets it), so that any monitor can
# name a lashing `L1` without the scenario file.
# Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
string run_id                   # Run id.
string scenario_name            # Scenario name.
string version                  # lashsim version that runs it.
float64 step_s                  # Exchange step. [s]
lashsim/LashingInfo[] lashings  # The lashings, in message order.
lashsim/SupportInfo[] supports  # The supports, in message order.
lashsim/DofInfo[] dofs          # The coordinates, in the order of `TrailerState.q`.
================================================================================
MSG: lashsim/LashingInfo
# One lashing of a run, as the scenario names it.
string id              # Its id (`L1`): the name every command, file and monitor gives it.
uint8 side             # 0 on the trailer's port side, 1 on its starboard side.
float64 msl            # Maximum securing load. [N]
float64 breaking_load  # Breaking load: at this tension it parts (infinite for one that never does). [N]
================================================================================
MSG: lashsim/SupportInfo
# One support of a run.
string name  # Its name, as the scenario gives it.
================================================================================
MSG: lashsim/DofInfo
# One generalised coordinate of a run's trailer model.
string name  # Its name, e.g. `chassis x` or `section trestle roll`.
uint8 angle  # 1 if it is an angle (rad), 0 if a length (m).
