# Fig. 3: normalised pull-off force F̄_s = F_s/(πR̂w) of Table S2 doublets against the
# dimensionless thickness κ = t_c·sqrt(E_c/(R̂w)) (R̂ = 5 µm, w = 0.25 nN/µm: κ = 4.90·t_c/µm).
#   cellshell sweep dpa configs/sweep_dpa_fig3.yaml --out results/dpa_fig3
#   cellshell plot dpa-kappa results/dpa_fig3     # F̄_s against κ with the JKR, DMT and shell-theory lines
# Measured (local contact law, axis pair frame, limited caps, 2562 vertices, γ = 0, 0.25 nN/s,
# adaptive step; 137 s for the four points on one core):
#   t_c (µm)   κ      R_c0 (µm)   F̄_s    shell theory, Eq. 1
#   2.0        9.80   2.75        1.72   0.88
#   1.0        4.90   4.74        1.68   1.40
#   0.5        2.45   6.84        2.64   2.22
#   0.3        1.47   7.84        3.02   3.11
# The JKR–DMT plateau (1.5–2) at large κ, F̄_s rising with shell theory as κ falls below ≈ 5.
# Thinner cortices spread further: at t_c = 0.15 µm (κ = 0.73) the contact covers most of the
# cell (R_c0 ≈ 0.9 R at 642 vertices), so that point is left out here.
# In the shell regime F_s rises steeply with the rate (17 % from 0.5 to 1 nN/s at κ = 0.73,
# docs/validation.md): solver.method=quasistatic gives the rate-free values.
experiment: dpa
base: dpa_fig3.yaml                # Table S2, 2562 vertices
set:
  dpa.rate: 0.25                   # nN/s (Table S2)
  solver.adaptive: true            # Δt from the error estimate (README, "Solvers")
  adhere.min_time: 20.0            # s
axes:
  cell.t_c: {values: [0.3, 0.5, 1.0, 2.0]}   # µm
