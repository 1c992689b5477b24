# Fig. 3: normalised pull-off force F̄_s = F_s/(πR̂w) of Table S2 doublets against the
# dimensionless thickness κ = t_c·sqrt(E_c/(R̂w)) (R̂ = 5 µm, w = 0.25 nN/µm: κ = 4.90·t_c/µm).
#   cellshell sweep dpa configs/sweep_dpa_fig3.yaml --out results/dpa_fig3
#   cellshell plot ma results/dpa_fig3 --field F_s_norm --level 1.5     # F̄_s against t_c, JKR line
# Measured (2562 vertices, γ = 0, 0.5 nN/s; 13–15 min of wall time per thin-cortex point with two
# points sharing 2 cores):
#   t_c (µm)   κ      R_c0 (µm)   F̄_s    shell theory, Eq. 1
#   2.0        9.80   1.90        1.31   0.88
#   1.0        4.90   2.68        1.40   1.40
#   0.5        2.45   4.75        2.72   2.22
#   0.3        1.47   5.44        3.27   3.11
# Region 3 (F̄_s rising with shell theory as κ falls) from κ ≈ 5 down. Thinner cortices are in
# region 4: at t_c = 0.15 µm (κ = 0.73) the contact grows past R̂ = 5 µm and is still spreading
# at 90 s (R_c0 = 4.83 / 6.58 µm and F̄_s = 2.92 / 3.70 after 30 / 90 s of adhesion, set with
# adhere.min_time), so that point is left out here: it would run into adhere.max_time.
# Tension holds the front: with γ = 0.3 nN/µm the same doublet is steady at R_c0 = 2.75 µm and
# F̄_s = 1.76.
# The contact spreads through plateaus of up to 12 s (one mesh ring at a time), so the adhesion
# phase must be steady over adhere.window = 5 s (the default) before the pull starts.
# The paper's rate is 0.25 nN/s. In the shell regime F_s is ~5 % higher at twice the rate
# (cellshell/experiments/dpa.py); 0.5 nN/s halves the cost of the pull at that price.
experiment: dpa
base: dpa_fig3.yaml                # Table S2, 2562 vertices
set:
  dpa.rate: 0.5                    # nN/s
  adhere.min_time: 20.0            # s
axes:
  cell.t_c: {values: [0.3, 0.5, 1.0, 2.0]}   # µm
