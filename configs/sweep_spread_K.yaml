# Fig. S7: a Table 1 cell spreading on a plane (w = 0.2 nN/µm) at bulk moduli K = 1 ... 100 kPa:
# the hydrostatic energy 1/2 K dV^2/V* against the adhesion energy w A_c (energy_ratio) and the
# volume change (volume_change).
#   cellshell sweep spread configs/sweep_spread_K.yaml --out results/figS7
#   cellshell plot spread-K results/figS7
experiment: spread
base: spread.yaml                  # Table 1 + Table S3, w = 0.2 nN/µm, 2562 vertices
set:
  solver.adaptive: true            # Δt from the error estimate (README, "Solvers")
axes:
  cell.K: {values: [1, 3, 10, 30, 100]}   # kPa
