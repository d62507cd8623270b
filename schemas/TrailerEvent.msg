# lashsim/msg/TrailerEvent v1: One event of a run, published when it happens on the reliable `trailer/events`: a
# lashing parted, a support side lifted off or landed, a support started or stopped
# sliding, the cargo was lost (`docs/verdict.md`).
# Generated from crates/messages/src/lib.rs (`message!`); do not edit: change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.
uint64 step     # Exchange step in which it was seen.
float64 t       # When it happened (a parting is located within its step). [s]
uint32 kind     # What: 0 lashing-parted, 1 lifted-off, 2 landed, 3 sliding-started, 4 sliding-stopped, 5 cargo-lost.
uint32 index    # Of which lashing, support side (support i: 2i port, 2i + 1 starboard) or support; for cargo-lost, 0 by displacement and 1 by tilt.
float64 value   # The figure with it: a tension (N), a reaction (N), a slide (m), a displacement (m) or a tilt (rad). [N, m or rad]
string subject  # Its subject by name: a lashing id, a support side (`trestle port`), a support, or `displacement` / `tilt`.
