# Fig. S6: flatness r_max/R of an ideal vesicle spread on an adhesive plane against R^2 w/(2 k_b)
# (0.25, 0.5, 0.8, 1, 1.25, 2, 4; k_b = 0.1465 nN·µm, R = 6 µm). The paper: no flattened area below 1.
#   cellshell sweep spread configs/sweep_spread_vesicle.yaml --out results/spread_vesicle
experiment: spread
base: spread_vesicle.yaml
set:
  solver.adaptive: true            # Δt from the error estimate (README, "Solvers")
axes:
  spread.w: {values: [0.002035, 0.004069, 0.00651, 0.008138, 0.010173, 0.016276, 0.032552]}   # nN/µm
