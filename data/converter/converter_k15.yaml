# Torque converter curves of eqs A.2–A.4 (the paper's Fig. A.2 prints no numbers): constructed,
# see data/converter/README.md. K = ω_p/√T_p, C = 1/K²; the model closes C (a C¹ cubic in λ) from the
# last point (λ = 0.95) to C(1) = 0 (K → ∞ at the synchronous point).
J_t_kgm2: 0.06   # turbine + gearbox input, not printed (MODEL.md §6)
lambda:                    [0.00, 0.10, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.85, 0.87, 0.90, 0.95]
K_factor_rad_s_per_sqrtNm: [15.0, 15.0, 15.1, 15.2, 15.4, 15.7, 16.2, 17.2, 19.5, 21.5, 22.5, 25.5, 35.0]
torque_ratio:              [2.00, 1.90, 1.80, 1.69, 1.58, 1.46, 1.34, 1.22, 1.10, 1.03, 1.00, 1.00, 1.00]
