# Fig. 4a: normalised pull-off force of S180 doublets (Table 1 / Table S3) against adhesion w.
#   cellshell sweep dpa configs/sweep_dpa_w.yaml --out results/dpa_w
# Measured (2562 vertices, 0.25 nN/s, adhesion steady over 20 s; the paper: ≈ 2 falling to ≈ 1.5):
#   w (nN/µm)   0.1    0.3    0.5    0.7    0.9
#   F̄_s         2.47   1.92   1.61   1.60   1.48
#   R_c0 (µm)   1.64   2.06   2.06   2.47   2.48
# w = 0.3 … 0.9 at Table S3's Δt = 1 ms (29 min on 2 cores, with other runs on the machine).
# At 1 ms the w = 0.1 doublet falls into a period-2 oscillation at t = 4.8 s (recorded as
# diverged, cellshell/solver/integrate.py); at 0.5 ms it runs through (31 min for that point),
# hence solver.dt below. At w = 0.5 the two steps agree: F̄_s = 1.610 (0.5 ms), 1.614 (1 ms).
experiment: dpa
base: dpa.yaml                     # Table S3 + Table 1 cell, 2562 vertices
set:
  dpa.rate: 0.25                   # nN/s, dF/dt (Table S2)
  solver.dt: "0.5 ms"              # Table S3: 1 ms, unstable at w = 0.1 (see above)
  adhere.max_time: 60.0            # s (steady over adhere.window = 5 s)
  adhere.steady_rate: 0.01         # 1/s
axes:
  contact.w: {values: [0.1, 0.3, 0.5, 0.7, 0.9]}   # nN/µm
