# Fig. 4a: normalised pull-off force of S180 doublets (Table 1 / Table S3) against adhesion w.
#   cellshell sweep dpa configs/sweep_dpa_w.yaml --out results/dpa_w
#   cellshell plot dpa-w results/dpa_w            # F_s against w with the πR̂w, JKR and DMT lines
# Measured (local contact law, axis pair frame, limited caps, 2562 vertices, 0.25 nN/s, adhesion
# steady at 1 %/s over 5 s, adaptive step; the paper: ≈ 2 falling to ≈ 1.5); 200 s for the five
# points on one core:
#   w (nN/µm)   0.1    0.3    0.5    0.7    0.9
#   F̄_s         2.68   2.34   2.18   2.07   1.98
#   R_c0 (µm)   2.85   4.16   4.86   5.32   5.71
# At Table S3's fixed Δt = 1 ms the w = 0.1 doublet fell into a period-2 oscillation (sphere
# contact model, explicit volume term); with the implicit step and the adaptive Δt it runs through.
experiment: dpa
base: dpa.yaml                     # Table S3 + Table 1 cell, 2562 vertices
set:
  dpa.rate: 0.25                   # nN/s, dF/dt (Table S2)
  solver.adaptive: true            # Δt from the error estimate (README, "Solvers")
  adhere.max_time: 60.0            # s (steady over adhere.window = 5 s)
  adhere.steady_rate: 0.01         # 1/s
axes:
  contact.w: {values: [0.1, 0.3, 0.5, 0.7, 0.9]}   # nN/µm
