# Fig. S6: an ideal vesicle (E_c = 100 kPa, t_c = 250 nm, gamma = 0: no area or volume change)
# spreads on an adhesive plane; it flattens only above R^2 w/(2 k_b) = 1 (here at R^2 w/(2 k_b) = 2;
# the sweep configs/sweep_spread_vesicle.yaml goes from 0.25 to 4). k_b = E_c t_c^3/(12(1 - nu_c^2))
# = 0.1465 nN·µm (S10), so w = 1 * 2 k_b/R^2 = 0.00814 nN/µm. Units: canonical (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm)
# unless written as a string with units.
cell:
  R: 6.0              # µm, cell radius (Table 1, Table S3)
  E_c: 100.0          # kPa, cortex Young's modulus (Fig. S6: ideal vesicle)
  nu_c: 0.3333333333333333   # Poisson's ratio of the cortex, 1/3 (Table 1)
  t_c: 0.25           # µm, cortex thickness (Fig. S6)
  eta_c: 2.67         # kPa·s, cortex viscosity (Table S3)
  gamma: 0.0          # nN/µm, active tension (Fig. S6: none)
  K: 30.0             # kPa, bulk modulus (Table 1, Table S3)
medium:
  eta_l: "1 Pa*s"     # liquid viscosity 1.0 Pa·s = 0.001 kPa·s (Table S3)
contact:
  w: 0.5              # nN/µm, cell-cell adhesion energy (not used: the plane has spread.w)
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
spread:
  w: 0.016276         # nN/µm, cell-plane adhesion energy: R^2 w/(2 k_b) = 2
  gap: "20 nm"        # initial cell-plane distance, inside the adhesive range
  steady_rate: 1.0e-3 # 1/s, relative contact-area change per second counted as steady
  window: 5.0         # s, over this window
  min_time: 1.0       # s, simulate at least this long
  max_time: 120.0     # s, simulated-time cap
