"""Named slots of the per-pair integration vector ``res`` (length N_RES) that the region
integrators fill and the pair, plane and bead kernels read.

λ¹, λ² are the barycentric coordinates in the two projected triangles (for a wall only λ¹);
p is the contact pressure (> 0 repulsive), |p| the traction magnitude (repulsion and adhesion
not netted), "area" the contact region of the model (:mod:`.pairs`, :mod:`.local_law`) and k the
normal stiffness ∂p/∂δ of the local law (zero for the sphere model).
"""

P1 = 0        # [0:3]   ∫ p λ¹ dA        (nN)
P2 = 3        # [3:6]   ∫ p λ² dA
ABS1 = 6      # [6:9]   ∫ |p| λ¹ dA
ABS2 = 9      # [9:12]  ∫ |p| λ² dA
AREA1 = 12    # [12:15] ∫_area λ¹ dA     (µm²)
AREA2 = 15    # [15:18] ∫_area λ² dA
LOAD = 18     # ∫ p dA                   (nN)
AREA = 19     # |Q ∩ area|               (µm²)
STIFF = 20    # ∫ ∂p/∂δ dA               (nN/µm)
N_RES = 21
