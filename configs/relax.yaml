# Free relaxation of one randomly perturbed S180 cell back to its rest state (no contacts).
# Physics: Table 1 (cell) + Table S3 (viscosities). A free cell must come to rest with the
# rest state defined by the mechanics (docs/design.md). Units: canonical unless a unit string.
cell:
  R: 6.0              # µm, cell radius (Table 1)
  E_c: 15.0           # kPa, cortex Young's modulus (Table 1)
  nu_c: 0.3333333333333333   # Poisson's ratio of the cortex, 1/3 (Table 1)
  t_c: 0.3            # µm, cortex thickness (Table 1)
  eta_c: 2.67         # kPa·s, cortex viscosity (Table S3)
  gamma: "0.4 mN/m"   # active tension 0.4 nN/µm (Table 1)
  K: 30.0             # kPa, bulk modulus (Table 1)
medium:
  eta_l: "1 Pa*s"     # liquid viscosity (Table S3)
mesh:
  vertices: 2562      # N_v (Table S3)
solver:
  dt: "1 ms"          # time step (Table S3)
  F_res: "5 pN"       # CG tolerance (Table S3)
relax:
  perturbation: 0.05  # radial perturbation amplitude, fraction of R
  seed: 0             # seed of the perturbation
  v_tol: 0.02         # µm/s, at rest when the fastest node is slower than this (~ F_res/friction)
  max_time: 20.0      # s, simulated-time cap
