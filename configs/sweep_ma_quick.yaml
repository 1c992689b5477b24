# Quick variant of sweep_ma_paper.yaml: 4 x 4 x 4 grid over the Table S1 ranges, 642 vertices.
#   cellshell sweep ma configs/sweep_ma_quick.yaml --out results/sweep_quick
#   cellshell isosurface results/sweep_quick --level "250 Pa" --samples 12
experiment: ma
base: ma_quick.yaml                # Table S1 physics, 642 vertices
set:
  solver.method: quasistatic       # P_c free of the ramp rate (-s solver.method=dynamic: the paper's ramp)
  solver.adaptive: true            # Δt from the error estimate (P_c within 0.5 % of Table S1's fixed Δt)
axes:
  cell.E_c:   {start: 5,    stop: 35,   num: 4}    # kPa
  cell.t_c:   {start: 0.15, stop: 0.65, num: 4}    # µm
  cell.gamma: {start: 0,    stop: 0.9,  num: 4}    # nN/µm
