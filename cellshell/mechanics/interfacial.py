"""Interfacial tension γ_cc: the active tension inside the cell–cell contact region (Fig. S9).

The cortex carries γ everywhere (S17); inside the contact region of a doublet it carries γ_cc
instead (``contact.gamma_cc``). Each face takes the extra tension (γ_cc − γ)·φ_f, φ_f the fraction
of its three nodes with a nonzero contact area A_c,i in this step (the contact term's, so the
contact term comes first in the term list), a fraction so that the tension changes one node at a
time as the front moves. φ_f is held within the step (not differentiated): the force is
−(γ_cc − γ)·φ_f·∂A_f/∂x.
"""

from __future__ import annotations

import numpy as np

from cellshell.mechanics.pressure import face_tension_forces


class InterfacialTension:
    """Simulation term: faces (F, 3) global node indices of the cells, ``contact`` any term with
    ``node_area`` (N,) µm² (:class:`cellshell.contact.term.CellCellContact`), γ and γ_cc nN/µm."""

    def __init__(self, faces, contact, gamma: float, gamma_cc: float):
        self.faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.contact = contact
        self.delta = float(gamma_cc) - float(gamma)

    def add(self, x, F, fb, t) -> None:
        a = self.contact.node_area
        if self.delta == 0.0 or len(a) != len(x):
            return
        phi = (a[self.faces] > 0.0).sum(axis=1) / 3.0
        sel = np.flatnonzero(phi > 0.0)
        if len(sel):
            face_tension_forces(x, self.faces[sel], self.delta * phi[sel], F)
