# Fig. S9 / Table S5: contact area of a Table 1 doublet (E_c = 15 kPa, t_c = 0.3 µm) with
# gamma = 1.0 nN/µm against the cell-cell adhesion w_cc and the active tension gamma_cc inside
# the contact region, then the fit A_c/(4 pi R^2) ~ a0 + a1 gamma_cc/gamma + a2 w_cc/gamma
# (cellshell.fits.interfacial_fit; the paper: a1 = 0.0275 +- 0.001, a2 = 0.345 +- 0.005).
#   cellshell sweep adhere configs/sweep_adhere_gamma_cc.yaml --out results/adhere_gamma_cc
# The adhesion ends on a steady contact (in the spheres' pair frames it could still recede: at
# w = 0.5, gamma_cc = gamma, 53.1 um^2 steady, 44.1 at equilibrium); -s solver.method=quasistatic
# goes on to the equilibria, at a cost of up to solver.equilibrium_time more simulated time per
# point (docs/validation.md).
experiment: adhere
base: adhere.yaml                  # Table 1 + Table S3, 2562 vertices
set:
  solver.adaptive: true            # Δt from the error estimate (README, "Solvers")
  cell.gamma: 1.0                  # nN/µm (Fig. S9)
  adhere.window: 5.0               # s: the local law's front has no plateaus
axes:
  contact.w: {values: [0.1, 0.3, 0.5, 0.7, 0.9]}              # nN/µm, w_cc
  contact.gamma_cc: {values: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}  # nN/µm
