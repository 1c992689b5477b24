# Quick variant of tweezers.yaml (642 vertices, one orientation, a fixed w_cb, two forces).
# Fig. 5, Table S4: optical tweezers. A Table 1 cell (R = 7 µm) spreads on a 10 × 10 µm adhesive
# patch (w_c = 0.8 nN/µm) of a non-adhesive rigid plane, its cortex's elastic stresses are relaxed,
# a rigid bead (R_b = 1.8 µm) adheres at its side with w_cb tuned to the contact radius
# a_c = 1.59 µm, and small forces pull the bead: E_app = 3F/(8·a_c·x_c) (Eq. 3), five mesh
# orientations. The paper: w_cb = 0.517 nN/µm, E_app ≈ 688 Pa at N_v = 10242 (experiment
# 600 ± 140 Pa); this file runs 2562 vertices (override mesh.vertices=10242 for the paper's mesh).
# Units: canonical (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm) unless written as a string with units.
cell:
  R: 7.0              # µm, cell radius (Table S4)
  E_c: 15.0           # kPa, cortex Young's modulus (Table S4)
  nu_c: 0.3333333333333333   # Poisson's ratio of the cortex, 1/3 (Table S4)
  t_c: 0.3            # µm, cortex thickness (Table S4)
  eta_c: 2.67         # kPa·s, cortex viscosity (Table S4)
  gamma: 0.4          # nN/µm, active tension (Table S4)
  K: 30.0             # kPa, bulk modulus (Table S4)
medium:
  eta_l: "1 Pa*s"     # liquid viscosity 1.0 Pa·s = 0.001 kPa·s (Table S4)
contact:
  h0: "50 nm"         # effective range of adhesion (Table S4)
  E_cc: 100.0         # kPa, normal contact stiffness (Table S4)
  nu_cc: 0.3333333333333333  # Poisson's ratio of the contact model (Table S4, nu_c)
mesh:
  vertices: 642       # coarse mesh for tests and smoke runs (Table S4: 10242)
solver:
  dt: "2 ms"          # first time step (Table S4: 2.0 ms)
  adaptive: true      # Δt from the error estimate (README, "Solvers")
  F_res: "0.05 pN"    # CG tolerance (Table S4: 5 pN, too loose for the warm start: cellshell/solver/pcg.py)
tweezers:
  L: 10.0             # µm, side of the square adhesive patch (Table S4: L_p)
  w_c: 0.8            # nN/µm, cell-substrate adhesion on the patch (Table S4 text)
  w_background: 0.0   # nN/µm, outside the patch
  lambda_n_s: 0.15    # kPa·s/µm, normal cell-substrate friction (Table S4)
  lambda_t_s: 0.15    # kPa·s/µm, tangential cell-substrate friction (Table S4)
  relax: true         # relax the cortex's elastic stresses after spreading
  k_anchor: 4000.0    # kPa/µm, in-plane anchoring of the substrate contact during the pulls (bonded adhesions)
  R_b: 1.8            # µm, bead radius (Table S4)
  lambda_n_b: 0.2     # kPa·s/µm, normal cell-bead friction (Table S4)
  lambda_t_b: 0.2     # kPa·s/µm, tangential cell-bead friction (Table S4)
  k_trap: 1.0         # nN/µm, optical trap across the pull (holds the bead sideways; 1 pN/nm)
  w_cb: 0.2           # nN/µm, near this contact law's calibrated value (2562: 0.196); the paper's 0.517 belongs to its sphere model and wraps the bead here
  calibrate: false    # use w_cb as given (calibrating costs a bead adhesion per trial)
  a_c: 1.59           # µm, target cell-bead contact radius (experiment)
  a_c_rtol: 0.02      # accepted relative deviation of the mean a_c
  forces: [0.1, 0.2]  # nN on the bead, held in turn, outward
  rotations: 1        # random mesh orientations (Fig. 5: 5)
  gap: "20 nm"        # initial distances to the substrate and to the bead, inside the adhesive range
  v_tol: 2.0e-4       # µm/s, equilibrium of a held force (x_c error ≈ v_tol × relaxation time)
  min_hold: 0.5       # s, hold each force at least this long
  hold_time: 60.0     # s, hold each force at most this long
