# Micropipette aspiration of an S180 cell: critical pressure P_c at L_p = R_p (Fig. 4b).
# Physics: Table S1; swept ranges of Table S1 are given as the Table 1 point values.
# Units: canonical (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm) unless written as a unit string.
cell:
  R: 6.0              # µm, cell radius (Table S1)
  E_c: 15.0           # kPa, cortex Young's modulus (Table 1; Table S1 range [5, 35])
  nu_c: 0.3333333333333333   # Poisson's ratio of the cortex, 1/3 (Table S1)
  t_c: 0.3            # µm, cortex thickness (Table 1; Table S1 range [0.15, 0.65])
  eta_c: 0.5          # kPa·s, cortex viscosity (Table S1)
  gamma: 0.4          # nN/µm, active tension (Table 1; Table S1 range [0, 0.9])
  K: 25.0             # kPa, bulk modulus (Table S1)
medium:
  eta_l: "5 Pa*s"     # liquid viscosity 5.0 Pa·s = 0.005 kPa·s (Table S1)
mesh:
  vertices: 2562      # N_v (Table S1)
solver:
  dt: "0.75 ms"       # time step (Table S1)
  F_res: "1 pN"       # CG tolerance 1.0 pN (Table S1)
ma:
  R_p: 3.5            # µm, pipette inner radius (Table S1)
  R_r: 0.5            # µm, rounding radius of the tip torus (Table S1)
  k_p: 40.0           # kPa/µm, wall stiffness (Table S1 prints kPa·s/µm, text kPa/mm: typos, see docs/design.md)
  lambda_n_p: 5.0     # kPa·s/µm, normal cell-pipette friction (Table S1)
  lambda_t_p: 0.1     # kPa·s/µm, tangential cell-pipette friction (Table S1)
  rate: "25 Pa/s"     # dΔP/dt = 0.025 kPa/s (Table S1)
  P_max: 1.0          # kPa, give up above this (P_c of Table 1 cells is a few hundred Pa)
