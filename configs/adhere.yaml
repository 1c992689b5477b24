# Two S180 cells adhering freely until their contact is steady (first phase of DPA).
# Physics: Table 1 (S180 estimates) + Table S3 (DPA simulations); swept ranges of Table S3 are
# given as the Table 1 point values. Units: canonical (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm)
# unless written as a string with units.
cell:
  R: 6.0              # µm, cell radius (Table 1, Table S3)
  E_c: 15.0           # kPa, cortex Young's modulus (Table 1; Table S3 range [5, 35])
  nu_c: 0.3333333333333333   # Poisson's ratio of the cortex, 1/3 (Table 1)
  t_c: 0.3            # µm, cortex thickness (Table 1; Table S3 range [0.15, 0.65])
  eta_c: 2.67         # kPa·s, cortex viscosity (Table S3)
  gamma: 0.4          # nN/µm, active tension (Table 1; Table S3 range [0, 0.9])
  K: 30.0             # kPa, bulk modulus (Table 1, Table S3)
medium:
  eta_l: "1 Pa*s"     # liquid viscosity 1.0 Pa·s = 0.001 kPa·s (Table S3)
contact:
  w: 0.5              # nN/µm, cell-cell adhesion energy (Table S3 range [0.05, 0.9])
  h0: "50 nm"         # effective range of adhesion (Table 1, Table S3)
  E_cc: 100.0         # kPa, normal contact stiffness (Table S3)
  nu_cc: 0.3333333333333333  # Poisson's ratio of the contact model (Table S3, nu_c)
  lambda_n: 0.05      # kPa·s/µm, normal cell-cell friction (Table S3)
  lambda_t: 0.05      # kPa·s/µm, tangential cell-cell friction (Table S3)
mesh:
  vertices: 2562      # N_v, 5-level icosphere (Table S3: [2562, 10242])
solver:
  dt: "1 ms"          # time step 1.0 ms (Table S3)
  F_res: "0.05 pN"    # CG tolerance (Table S3: 5 pN, too loose for the warm start: cellshell/solver/pcg.py)
adhere:
  gap: "20 nm"        # initial surface separation, inside the adhesive range h0 (supplement footnote 3)
  steady_rate: 1.0e-3 # 1/s, relative contact-area change per second counted as steady
  window: 5.0         # s, over this window (the local law's front grows without plateaus; the sphere model needs 20)
  min_time: 1.0       # s, simulate at least this long
  max_time: 120.0     # s, simulated-time cap
