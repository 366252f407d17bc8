c_wp_Ns_per_m: 100        # Table 1
J_m_kgm2: 4.0e-7          # Table 1 "0.0004", read as g·m² (MODEL.md §8)
J_wb_kgm2: 0.0082         # Table 1
J_wg_kgm2: 0.0036         # Table 1
J_ws_kgm2: 3.0e-6         # Table 1 "0.0030", read as g·m² (MODEL.md §8)
k_wp_N_per_m: 1.3e+6      # Table 1 (printed "Nm/m")
m_cp_kg: 0.75             # Table 1
m_wb_kg: 0.87             # Table 1
n: 164                    # Table 1
R_wb_m: 0.1               # Table 1
S_wb0_m: 0.002            # Table 1
alpha_deg: 10             # Table 1
K_t_Nm_per_A: 0.025       # NOT in the paper: MODEL.md §8 (3300 N reinforced at 4 A)
I_max_A: 4                # paper §5 ("4 A max")
R_m_ohm: 1.0              # NOT in the paper: chosen
eta_worm: 1.0             # option, off (lossless, as the paper)
T_c_m_Nm: 0.5             # option, off (as the paper)
omega_loss_rad_s: 0.01    # tanh speed scale of the loss options (inactive while they are off)
clutch:                   # the friction plate the wedge presses (same as data/clutch/table1_friction.yaml)
  mu_s: 0.14              # Table 1
  mu_k: 0.12              # Table 1
  varsigma_s_per_rad: 6   # Table 1
  xi_s_per_m: 100         # Table 1
  R_cp_m: 0.105           # Table 1
  N_interfaces: 8         # NOT in the paper: chosen (data/clutch/README.md)
