# Fig. 4b: micropipette aspiration on a full-factorial 15 x 15 x 15 grid of (E_c, t_c, gamma),
# ranges of Table S1 (Smeets et al. 2019). Linear axes: gamma = 0 is in the range, so a log axis
# is impossible for gamma, and linear is the paper's reading for all three.
#   cellshell sweep ma configs/sweep_ma_paper.yaml --out results/sweep_paper
#   cellshell isosurface results/sweep_paper --level "250 Pa" --samples 50
#   cellshell dpa --from-surface results/sweep_paper/surface/samples.parquet --config configs/dpa.yaml -s contact.w=0.5 -s solver.method=quasistatic
# 3375 points at 2562 vertices: use a cluster (--backend dask --scheduler ...) or --shard K/N.
experiment: ma
base: ma.yaml                      # Table S1 physics, 2562 vertices
set:
  solver.method: quasistatic       # P_c as the fold/bracket of held pressures, free of the ramp rate
  solver.adaptive: true            # Δt from the error estimate (P_c within 0.5 % of Table S1's fixed Δt)
# The paper's 25 Pa/s ramp instead: -s solver.method=dynamic (P_c 1-20 % higher, soft cells most;
# README, "Solvers"). A sampled shard (--shard 7/169) projects the grid to 1.6 h on 2 cores
# quasi-statically, 1.3 h dynamically (docs/validation.md).
axes:
  cell.E_c:   {start: 5,    stop: 35,   num: 15}   # kPa
  cell.t_c:   {start: 0.15, stop: 0.65, num: 15}   # µm
  cell.gamma: {start: 0,    stop: 0.9,  num: 15}   # nN/µm
