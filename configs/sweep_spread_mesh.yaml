# Fig. S8: R_c of a Table 1 cell spreading on a plane (w = 0.2 nN/µm) under mesh refinement
# (the paper: relative to the finest mesh, 40962 vertices; that point takes hours, its resting
# state alone minutes).
#   cellshell sweep spread configs/sweep_spread_mesh.yaml --out results/figS8
#   cellshell plot spread-mesh results/figS8
experiment: spread
base: spread.yaml
set:
  solver.adaptive: true            # Δt from the error estimate (README, "Solvers")
axes:
  mesh.vertices: {values: [642, 2562, 10242, 40962]}
