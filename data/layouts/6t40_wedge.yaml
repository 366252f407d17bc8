# Actuator layout: a dual-wedge actuator (data/actuators/dual_wedge_consistent.yaml) on every
# shifting clutch of the 6T40 (MODEL.md §5: C1234, CB1R, CB26, C35R, C456), an
# all-electromechanical transmission. Read by docs/scripts/gen_all_shifts.py, which writes the
# shift scenarios of data/scenarios/all_shifts/ from it (README.md).
#
# orientation maps the clutch's driveline slip into the actuator frame (MODEL.md §2). It is a
# mounting convention, not a tuning knob: the §4.1 rule picks the on-coming slope from the
# slip at the command, and the held off-going block sits on the slope its reaction drags it
# onto (the generator finds it from the settle run), whatever the sign. Chosen:
# - CB26 -1 and CB1R +1: the paper's conventions (scenarios a, d, e): CB26 slips -0.641 ω_in
#   in 1st (Slope A for 1->2) and +1.000 ω_in in 5th (Slope B for 5->6).
# - C35R +1: as scenario (e) (same convention as CB1R).
# - C1234 and C456 +1 (not in the paper; rotating clutch C456 like C35R).
# The dual wedge is symmetric about its neutral, so flipping an orientation flips the slope
# letters, not the physics (the 2->1 kick-down's CB1R that did not hold 1st was the slope rule,
# not its orientation: README.md "Kick-downs"). The on-coming block engages on the slope its new
# gear's reaction drags it onto: the §4.1 rule's for every upshift and power-off downshift, the
# other one (`wrong_slope`) for the kick-downs.
name: 6t40_wedge
kind: wedge
actuators:
  - {clutch: C1234, orientation: 1, hardware: ../actuators/dual_wedge_consistent.yaml}
  - {clutch: CB1R, orientation: 1, hardware: ../actuators/dual_wedge_consistent.yaml}
  - {clutch: CB26, orientation: -1, hardware: ../actuators/dual_wedge_consistent.yaml}
  - {clutch: C35R, orientation: 1, hardware: ../actuators/dual_wedge_consistent.yaml}
  - {clutch: C456, orientation: 1, hardware: ../actuators/dual_wedge_consistent.yaml}
