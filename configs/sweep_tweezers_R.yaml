# Fig. 5b: the apparent Young's modulus E_app of the optical-tweezers set-up (Eq. 3) against the
# cell radius, each point calibrated to the bead contact radius a_c = 1.59 µm, five mesh
# orientations (E_app_sd the SD across them). The paper: E_app ≈ 688 Pa at R = 7 µm, 10242 vertices.
#   cellshell sweep tweezers configs/sweep_tweezers_R.yaml --out results/fig5b
#   cellshell plot tweezers results/fig5b
# Measured (2562 vertices, 5 orientations, 22 min on one core): E_app = 347, 294, 259, 201, 183 Pa
# (± 16, 15, 6, 7, 7) at R = 6 ... 10 µm, w_cb = 0.241 ... 0.129 nN/µm (docs/validation.md).
experiment: tweezers
base: tweezers.yaml                # Table S4, 2562 vertices
axes:
  cell.R: {values: [6, 7, 8, 9, 10]}   # µm (the patch stays 10 × 10 µm)
