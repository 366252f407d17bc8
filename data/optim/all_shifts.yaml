# Every shipped shift, each with its own calibration, optimised in parallel (one problem per
# thread): the 1->2 upshift at 15, 30 and 50 % throttle (one map over throttle in the DCM),
# the 5->6 upshift and the 2->1 power-off downshift. `wedgeshift optimise all_shifts.yaml`
# writes DIR/<problem>/ for each (as for one problem), DIR/calibration.dcm with every
# calibration and the KENNFELD maps over throttle, and DIR/report.html (the table of all
# problems, linking each one's before/after report).
name: all_shifts
problems:
  - {file: upshift_1_2_15pct.yaml, map: upshift_1_2, throttle_pct: 15}
  - {file: upshift_1_2_30pct.yaml, map: upshift_1_2, throttle_pct: 30}
  - {file: upshift_1_2_slope_a.yaml, map: upshift_1_2, throttle_pct: 50}
  - {file: upshift_5_6.yaml}
  - {file: downshift_2_1_power_off.yaml}
