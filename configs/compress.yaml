# Fig. S5: a cell compressed (F > 0) or pulled (F < 0) between two rigid parallel plates,
# adhesive to both (w = 0.3 nN/µm), each force held until equilibrium, five mesh orientations.
# Physics: Table S3 (its ranges given as the Table 1 point values) at N_v = 2562. Units:
# canonical (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm) unless written as a string with units.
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
  w: 0.5              # nN/µm, cell-cell adhesion energy (not used: the plates have compress.w)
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
compress:
  forces: [-1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0, 8.0]   # nN on the top plate, held in turn (positive compresses)
  w: 0.3              # nN/µm, cell-plate adhesion energy, both plates (Fig. S5)
  rotations: 5        # random mesh orientations (Fig. S5)
  gap: "20 nm"        # initial cell-plate distance, inside the adhesive range
  plate_drag: 1.0     # nN·s/µm, drag of the moving top plate
  v_tol: 0.002        # µm/s, equilibrium: deformation and plate speeds below this
  min_hold: 1.0       # s, hold each force at least this long
  hold_time: 60.0     # s, hold each force at most this long
