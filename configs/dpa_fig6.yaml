# Dual pipette aspiration, configuration B (Fig. 6): contact radius of a Table 1 S180 doublet
# under held pulling forces. The doublet adheres, then each force in dpa.forces is held from the
# adhered state on the top 5 % of nodes at either apex, here quasi-statically (to an equilibrium,
# or until the contact is lost); one row per force (F, A_c, R_c, apex radius R_a, outcome) goes
# to <out>/contact_radius.parquet, R_c0 to summary.json.
#   cellshell run dpa -c configs/dpa_fig6.yaml --out results/dpa_fig6
#   cellshell plot dpa-contact results/dpa_fig6    # ψ = R_c/R, ψ' = R_c/R_a against F/(πR̂w)
# The paper used 10242 vertices: add -s mesh.vertices=10242.
# Physics: Table 1 (S180 estimates) + Table S3 (DPA simulations), as configs/dpa.yaml, with the
# Fig. 6 adhesion w = 0.6 nN/µm (κ ≈ 0.87). Units: canonical (µm, s, nN; kPa, nN/µm, kPa·s,
# kPa·s/µm) unless written as a string with units.
cell:
  R: 6.0              # µm, cell radius (Table 1, Table S3); R̂ = R/2 = 3 µm
  E_c: 15.0           # kPa, cortex Young's modulus (Table 1; Table S3 range [5, 35])
  nu_c: 0.3333333333333333   # Poisson's ratio of the cortex, 1/3 (Table 1)
  t_c: 0.3            # µm, cortex thickness (Table 1; Table S3 range [0.15, 0.65])
  eta_c: 2.67         # kPa·s, cortex viscosity (Table S3)
  gamma: 0.4          # nN/µm, active tension (Table 1; Table S3 range [0, 0.9])
  K: 30.0             # kPa, bulk modulus (Table 1, Table S3)
medium:
  eta_l: "1 Pa*s"     # liquid viscosity 1.0 Pa·s = 0.001 kPa·s (Table S3)
contact:
  w: 0.6              # nN/µm, cell-cell adhesion energy (Fig. 6)
  h0: "50 nm"         # effective range of adhesion (Table 1, Table S3)
  E_cc: 100.0         # kPa, normal contact stiffness (Table S3)
  nu_cc: 0.3333333333333333  # Poisson's ratio of the contact model (Table S3, nu_c)
  lambda_n: 0.05      # kPa·s/µm, normal cell-cell friction (Table S3)
  lambda_t: 0.05      # kPa·s/µm, tangential cell-cell friction (Table S3)
mesh:
  vertices: 2562      # N_v; the paper's Fig. 6 used 10242 (-s mesh.vertices=10242)
solver:
  dt: "1 ms"          # first time step (Table S3: 1 ms)
  F_res: "0.05 pN"    # CG tolerance (Table S3: 5 pN, too loose for the warm start: cellshell/solver/pcg.py)
  adaptive: true      # Δt from the error estimate (README, "Solvers")
  method: quasistatic # each force held to an equilibrium (F_max < solver.F_tol), not for dpa.hold_time
adhere:
  steady_rate: 0.01   # 1/s over adhere.window = 5 s, as configs/sweep_dpa_w.yaml (the F = 0 hold
                      # relaxes the rest to equilibrium)
dpa:
  mode: contact-radius  # configuration B: held forces
  # nN; πR̂w = 5.65 nN (BWdG pull-off), 1.5πR̂w = 8.48 nN (JKR), 2πR̂w = 11.3 nN (DMT):
  # F/(πR̂w) ≈ 0, 0.21, 0.42, 0.64, 0.85, 1.06, 1.27, 1.59: past the quasi-static pull-off of
  # these doublets (F̄_s ≈ 1.16–1.19 at w = 0.5–0.7, docs/validation.md) and past JKR's 1.5
  forces: [0, 1.2, 2.4, 3.6, 4.8, 6.0, 7.2, 9.0]
