# Hydraulic clutch piston, 6T40-like (MODEL.md §6): the baseline of Figs 11–13 (3.a–3.d) and
# the off-going clutch of the dyno test. NOTHING here is printed in the paper: all chosen,
# plausible for a GM 6T40 clutch (F_n ≈ 5000 N at 10 bar). Keys: HydraulicParams
# (core/actuator/hydraulic.h); reasoning in data/actuators/README.md.
A_p_m2: 5.5e-3            # chosen: annulus ≈ r 52–67 mm; 5.5e-3·10 bar − 500 = 5000 N
F_return_N: 500           # chosen: return-spring preload, kiss point at 0.91 bar
k_return_N_per_m: 0       # option, off: constant preload, F_n = A_p p − F_return exactly
tau_p_s: 0.03             # chosen: solenoid valve + line, 20–50 ms typical
s_fill_m: 1.5e-3          # chosen: pack clearance ≈ 0.19 mm × 8 interfaces
c_fill_Ns_per_m: 4.0e+4   # chosen: fill ≈ 0.09 s after a 3 bar step
k_pack_N_per_m: 1.3e+6    # plate pack beyond the fill: Table 1's k_wp (the pack the wedge presses); F_n = k_pack (s - s_fill), continuous contact (issue 20 §3)
p_max_bar: 16             # chosen: line-pressure limit
clutch:                   # the clutch it presses (same as data/clutch/table1_friction.yaml)
  mu_s: 0.14              # Table 1
  mu_k: 0.12              # Table 1
  varsigma_s_per_rad: 6   # Table 1
  xi_s_per_m: 100         # Table 1
  R_cp_m: 0.105           # Table 1
  N_interfaces: 8         # NOT in the paper: chosen (data/clutch/README.md)
