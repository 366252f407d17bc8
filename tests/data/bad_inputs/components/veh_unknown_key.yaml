J_v_kgm2: 11.3            # ≈ m_v R_tr²/i_d² = 11.2
k_v_Nm_per_rad: 15000
c_v_Nms_per_rad: 150
m_v_kg: 1705
A_v_m2: 2
c_aero: 0.3
rho_kg_per_m3: 1.2
mu_R: 0.015
R_tr_m: 0.314
i_d: 3.87
g_m_per_s2: 9.81
omega_eps_rad_s: 0.1      # NOT in the paper: tanh smoothing of rolling resistance through rest
