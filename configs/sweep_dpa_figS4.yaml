# Fig. S4: cube of the contact radius R_c³ against the held pulling force F for active tensions
# γ = 0, 0.2, 0.4, 0.8 nN/µm (Table 1 S180 doublet, w = 0.6 nN/µm, configuration B as Fig. 6),
# with the combined JKR modulus that gives each γ's contact at F = 0 (Eq. 5) on the right axis.
#   cellshell sweep dpa configs/sweep_dpa_figS4.yaml --out results/dpa_figS4
#   cellshell plot dpa-S4 results/dpa_figS4       # R_c³ against F per γ, equivalent JKR Ê
# Each point writes one row (R_c0, n_forces) to DIR/parts/ and its table of forces to
# DIR/tables/<key>/contact_radius.parquet, which plot dpa-S4 reads. The paper used 10242
# vertices (-s mesh.vertices=10242); -s mesh.vertices=642 for a quick look.
experiment: dpa
base: dpa_fig6.yaml                # Table 1 + Table S3, w = 0.6, contact-radius mode, quasi-static, 2562
axes:
  cell.gamma: {values: [0.0, 0.2, 0.4, 0.8]}   # nN/µm
