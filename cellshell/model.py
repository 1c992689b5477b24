"""A cell: one triangulated cortex shell with its rest geometry and internal forces.

The cortex forces are Van Gelder springs (S7–S8), hinge bending (S9–S16), active tension
(S17) and volume / osmotic pressure (S18–S19); its dissipation is liquid drag (S20–S21) and
cortex viscosity (S22). All of them derive from one energy

    E(x) = Σ ½k_s(d − d*)² + Σ k_b(1 − cos(θ − θ*)) + γ·A − P°·V + ½K(V − V*)²/V*,

so the resting state is well defined as its minimum.

Resting state (docs/design.md, "Cortex and cytoplasm"). Rest lengths d*, rest angles θ* and V* come from
the ideal icosphere of radius R. On that mesh the spring and bending forces vanish, but the
discrete tension −γ·∂A/∂x does not exactly balance the pressure P°·∂V/∂x node by node (the
discrete mean curvature varies by ~1e-5 relative, and ∂A/∂x has small tangential parts), so a
uniform P° = 2γ/R would leave residual forces of order 1e-5·γ·h. We therefore define the
resting state as the minimiser x_rest of E (L-BFGS to a force residual below ``rest_tol``,
then checked): the springs hold a tiny prestress (largest relative strain 4e-4 at 642 vertices, 1e-4 at 2562) that balances the
discretisation residual, and a free cell started at x_rest is mechanically at rest.
x_rest depends only on (mesh, R, E_c, t_c, ν_c, γ, K); it is computed in the body frame,
cached, and then rotated and translated into place.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.optimize as so
import scipy.sparse.linalg as sla

from cellshell.mechanics.bending import bending_energy_forces, bending_rigidity, dihedral_angles
from cellshell.mechanics.pressure import osmotic_pressure, pressure_energy_forces, tension_energy_forces
from cellshell.mechanics.springs import spring_constants, spring_energy_forces
from cellshell.mechanics.viscosity import cortex_viscosity_blocks, liquid_drag_coefficient
from cellshell.mesh import Mesh, icosphere, random_rotation
from cellshell.mechanics.cortex import cortex_forces, hinge_corners
from cellshell.mechanics.tangential import add_tangential_springs
from cellshell.mesh.geometry import face_normals_areas, mixed_areas, volume, volume_gradient


@dataclass(frozen=True)
class CellMaterial:
    """Cortex and cytoplasm parameters in canonical units (Table 1 / S1–S3).

    R µm, E_c kPa, nu_c –, t_c µm, eta_c kPa·s, gamma nN/µm, K kPa, eta_l (medium) kPa·s.
    """

    R: float = 6.0
    E_c: float = 15.0
    nu_c: float = 1.0 / 3.0
    t_c: float = 0.3
    eta_c: float = 2.67
    gamma: float = 0.4
    K: float = 30.0
    eta_l: float = 0.001

    @classmethod
    def from_config(cls, cfg) -> "CellMaterial":
        c = cfg.cell
        return cls(R=c.R, E_c=c.E_c, nu_c=c.nu_c, t_c=c.t_c, eta_c=c.eta_c, gamma=c.gamma, K=c.K,
                   eta_l=cfg.medium.eta_l)


class Cell:
    """One cell whose nodes occupy x[offset : offset + n] of a global node array.

    Topology arrays (faces, edges, hinges) are stored in global node indices. Y_t (nN/µm): 2D
    modulus of the tangential mesh springs (:mod:`cellshell.mechanics.tangential`; 0 = none).
    """

    def __init__(self, ref: Mesh, material: CellMaterial, offset: int = 0, Y_t: float = 0.0):
        self.ref = ref                      # the ideal rest mesh (body frame, centred at 0)
        self.material = m = material
        self.offset = offset
        self.n = ref.n_vertices
        self.faces = ref.faces + offset
        self.edges = np.ascontiguousarray(ref.edges + offset)
        self.hinges = np.ascontiguousarray(ref.hinges + offset)
        if not np.array_equal(self.hinges[:, :2], self.edges):
            raise ValueError("the mesh's hinges must follow its edges (row e of hinges = edge e)")
        # the fused kernel's topology, unsigned: faces, hinges, the corners of c1 in each hinge's faces
        self._kernel_topology = tuple(np.ascontiguousarray(a, dtype=np.uint32) for a in (
            self.faces, self.hinges, hinge_corners(ref.faces, ref.hinges, ref.edge_faces)))
        x0 = ref.vertices
        self.Y_t = float(Y_t)
        self._set_rest_shape(x0)
        self.k_b = bending_rigidity(m.E_c, m.t_c, m.nu_c)
        self.V_star = volume(x0, ref.faces)
        self.A0 = face_normals_areas(x0, ref.faces)[1].sum()
        self.P0 = osmotic_pressure(m.gamma, self.A0, self.V_star)
        self.lambda_l = liquid_drag_coefficient(m.eta_l, m.R)
        self.visc_blocks = cortex_viscosity_blocks(len(self.edges), m.t_c, m.eta_c)
        self._freeze_viscosity()
        self._geom = (None, None, None)

    def _freeze_viscosity(self) -> None:
        """The viscosity's pairs and blocks as read-only arrays that own their memory: the PCG
        takes such arrays as constant and builds its row structure for them once
        (:meth:`cellshell.solver.friction.FrictionBuilder.add_pairs`)."""
        self._visc_pairs = np.array(self.edges, dtype=np.int64)
        self.visc_blocks = np.array(self.visc_blocks, dtype=np.float64)
        for a in (self._visc_pairs, self.visc_blocks):
            a.setflags(write=False)

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._freeze_viscosity()      # unpickled arrays come writable, over a bytes buffer

    def _set_rest_shape(self, x0: np.ndarray) -> None:
        """Rest lengths d* and stiffnesses k_s (S7–S8), rest angles θ* (S9) and the tangential
        springs' constants from the shape x0 (n,3), in this cell's local node order."""
        ref, m = self.ref, self.material
        self.d0, self.k_s = spring_constants(x0, ref.faces, ref.edges, ref.edge_faces, m.E_c, m.t_c)
        theta0 = dihedral_angles(x0, ref.hinges)   # rest angles θ* (S9)
        self.cos0, self.sin0 = np.cos(theta0), np.sin(theta0)
        # tangential regularisation springs (mesh.tangential_stiffness, 2D modulus Y_t nN/µm)
        self.k_t = (spring_constants(x0, ref.faces, ref.edges, ref.edge_faces, self.Y_t, 1.0)[1]
                    if self.Y_t > 0 else None)

    def relax_stresses(self, x: np.ndarray) -> None:
        """Make the cortex's elastic stresses vanish at x (global array; this cell's rows): its
        spring rest lengths and stiffnesses (S7–S8) and hinge rest angles (S9) become those of
        the present shape. The active tension γ (S17), the rest volume V* and the osmotic
        pressure P° (S18–S19) stay: the cytoplasm keeps its volume. Used by the tweezers
        set-up, where the cell has spread slowly enough for its cortex to remodel."""
        self._set_rest_shape(np.ascontiguousarray(x[self.nodes], dtype=float))

    @property
    def nodes(self) -> slice:
        return slice(self.offset, self.offset + self.n)

    # -- energy and forces ----------------------------------------------------------------
    def energy_forces(self, x: np.ndarray, F: np.ndarray) -> dict[str, float]:
        """Adds all internal forces into F (global (N,3)); returns each term's energy nN·µm."""
        m = self.material
        return {
            "springs": spring_energy_forces(x, self.edges, self.d0, self.k_s, F),
            "bending": bending_energy_forces(x, self.hinges, self.cos0, self.sin0, self.k_b, F),
            "tension": tension_energy_forces(x, self.faces, m.gamma, F),
            "pressure": pressure_energy_forces(x, self.faces, self.P0, m.K, self.V_star, F),
        }

    def add(self, x, F, fb, t) -> None:
        """Simulation term: internal forces, liquid drag and cortex viscosity (fused kernel), and
        for a linearly implicit step (fb.h > 0) the rank-one stiffness of the volume term.

        Leaves this step's mixed areas A_i and ∂V/∂x_i for :meth:`geometry`."""
        m = self.material
        N = len(x)
        A = np.zeros(N)
        gV = np.zeros((N, 3))
        xc = x if _flat(x) else np.ascontiguousarray(x, dtype=np.float64)
        Fc = F if _flat(F) else np.zeros((N, 3))      # the kernel reads x, F as flat arrays
        cortex_forces(xc, *self._kernel_topology, self.d0, self.k_s, self.cos0, self.sin0,
                      self.k_b, m.gamma, self.P0, m.K, self.V_star, self.lambda_l, self.offset,
                      self.offset + self.n, Fc, fb.diag, A, gV)
        if Fc is not F:
            F += Fc
        if self.k_t is not None:
            add_tangential_springs(x, self.faces, self.edges, self.d0, self.k_t, self.offset,
                                   self.offset + self.n, F)
        self._geom = (x, A, gV)
        fb.add_pairs(self._visc_pairs, self.visc_blocks)
        if fb.h > 0.0:
            # linearly implicit volume term: h·∇²(½K(V − V*)²/V*) ≈ h·K/V*·∇V∇Vᵀ (S18)
            fb.add_rank_one(gV, fb.h * m.K / self.V_star)

    def geometry(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mixed areas A (N,) µm² and ∂V/∂x (N,3) µm² at x (global arrays; this cell's rows set).

        Reuses what :meth:`add` computed for the same array in this step."""
        cx, A, gV = self._geom
        if cx is not x:
            A = mixed_areas(x, self.faces)
            gV = volume_gradient(x, self.faces)
            self._geom = (x, A, gV)
        return A, gV

    # -- geometry helpers -------------------------------------------------------------------
    def volume(self, x: np.ndarray) -> float:
        return volume(x, self.faces)

    def centroid(self, x: np.ndarray) -> np.ndarray:
        return x[self.nodes].mean(axis=0)

    # -- resting state ----------------------------------------------------------------------
    def rest_positions(self, rotation_seed=None, center=(0.0, 0.0, 0.0)) -> np.ndarray:
        """x_rest (n,3): the energy minimum, rotated (seed or matrix) and moved to ``center``."""
        xr = _rest_state(self.ref.n_vertices, self.material.R, self.material.E_c, self.material.t_c,
                         self.material.nu_c, self.material.gamma, self.material.K)
        if rotation_seed is not None:
            Rm = random_rotation(rotation_seed) if not hasattr(rotation_seed, "shape") else rotation_seed
            xr = xr @ np.asarray(Rm).T
        return xr + np.asarray(center, float)


def _flat(a: np.ndarray) -> bool:
    """Whether a is a C-contiguous float64 array (the fused kernel's x and F)."""
    return a.dtype == np.float64 and a.flags.c_contiguous


def total_energy(cell: Cell, x: np.ndarray) -> tuple[float, np.ndarray]:
    """E(x) and −F(x) for a lone cell (x of shape (n,3), offset 0)."""
    F = np.zeros_like(x)
    e = sum(cell.energy_forces(x, F).values())
    return e, -F


REST_TOL = 1e-10  # nN, largest residual force component accepted for the resting state


REST_REPORT_VERTICES = 10242   # meshes this fine announce their resting state (it takes minutes)


@lru_cache(maxsize=64)
def _rest_state(n_vertices, R, E_c, t_c, nu_c, gamma, K) -> np.ndarray:
    started = time.perf_counter()
    if n_vertices >= REST_REPORT_VERTICES:
        print(f"[rest] resting state of the {n_vertices}-vertex cell (L-BFGS, then Newton) ...",
              file=sys.stderr, flush=True)
    ref = icosphere(n_vertices, R)
    cell = Cell(ref, CellMaterial(R=R, E_c=E_c, nu_c=nu_c, t_c=t_c, gamma=gamma, K=K))
    x = ref.vertices.copy()
    shape = x.shape

    def fun(z):
        e, g = total_energy(cell, z.reshape(shape))
        return e, g.ravel()

    # L-BFGS gets close (residual ~1e-7 nN) ...
    res = so.minimize(fun, x.ravel(), jac=True, method="L-BFGS-B",
                      options=dict(maxiter=20000, maxcor=30, ftol=0.0, gtol=1e-8))
    x = res.x.reshape(shape)
    # ... then Newton steps with finite-difference Hessian-vector products (MINRES: the
    # Hessian is only semi-definite, with the six rigid-body modes in its null space).
    grad = lambda z: total_energy(cell, z.reshape(shape))[1].ravel()
    for _ in range(4):
        g = grad(x.ravel())
        if np.abs(g).max() < REST_TOL:
            break
        z0 = x.ravel().copy()

        def hv(v, z0=z0):
            nv = np.linalg.norm(v)
            if nv == 0.0:
                return np.zeros_like(v)
            h = 1e-6 / nv
            return (grad(z0 + h * v) - grad(z0 - h * v)) / (2.0 * h)

        H = sla.LinearOperator((x.size, x.size), matvec=hv)
        d, _ = sla.minres(H, -g, rtol=1e-6, maxiter=3000)
        x = (z0 + d).reshape(shape)
    x = x - x.mean(axis=0)
    x.setflags(write=False)
    if n_vertices >= REST_REPORT_VERTICES:
        print(f"[rest] done in {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)
    return x


def rest_residual(cell: Cell, x: np.ndarray) -> float:
    """Largest internal force component (nN) of a lone cell at x."""
    return float(np.abs(total_energy(cell, x)[1]).max())


def make_cell(cfg, offset: int = 0) -> Cell:
    """A cell from a :class:`cellshell.config.Config` (cell, medium, mesh sections)."""
    return Cell(icosphere(cfg.mesh.vertices, cfg.cell.R), CellMaterial.from_config(cfg), offset=offset,
                Y_t=cfg.mesh.tangential_stiffness)
