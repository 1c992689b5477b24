# DPA (configuration A, Table S3) at the points resampled on the P_c = 250 Pa isosurface (Fig. 4b
# colours), at the intermediate adhesion w = 0.5 nN/µm. Same as
#   cellshell dpa --from-surface results/sweep_paper/surface/samples.parquet --config configs/dpa.yaml -s contact.w=0.5 -s solver.method=quasistatic
# run as: cellshell sweep dpa configs/sweep_dpa_surface.yaml --out results/sweep_paper/surface/dpa
experiment: dpa
base: dpa.yaml
set:
  contact.w: 0.5                   # nN/µm
  solver.method: quasistatic       # F_s bracketed on held forces, free of the ramp rate (a Table 1
                                   # point at 2562 vertices: 152 s, F̄_s = 1.31; the 0.25 nN/s ramp
                                   # reads 2.12 in 38 s: -s solver.method=dynamic)
samples: ../results/sweep_paper/surface/samples.parquet   # from cellshell isosurface (relative to this file)
