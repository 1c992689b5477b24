"""Validated configuration: pydantic models in canonical units, YAML loading, ``--set`` overrides.

Canonical units: length µm, time s, force nN; pressure / moduli kPa, tension and adhesion energy
nN/µm, viscosity kPa·s, friction coefficients kPa·s/µm. Every float field also accepts a string
with units (``"250 Pa"``, ``"50 nm"``, ``"1 Pa*s"``), converted once here (:mod:`cellshell.units`).

Defaults are the S180 dual-pipette set-up: Table 1 and Table S3 of Smeets et al. (2019); the
micropipette section follows Table S1. ``Config()`` is valid.

Entry points: :func:`load_config` (YAML file + ``"key=value"`` overrides), :func:`config_from_dict`,
:func:`apply_overrides`, :func:`canonical_dict` (what a sweep point hashes), :func:`field_units`.
Every failure is a :class:`ConfigError` with a one-line message naming the dotted field, the
value given and what is expected. ``python -m cellshell.config --markdown`` prints the reference
table of docs/config.md.
"""

from __future__ import annotations

import copy
import difflib
import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, model_validator

from cellshell.mesh.icosphere import SUPPORTED_VERTICES
from cellshell.units import Quantity, UnitError, dimension_name, pretty_unit, to_canonical, unit_of

#: Icosphere vertex counts a config may ask for (the paper's "5-level" mesh has 2562).
MESH_VERTEX_COUNTS: tuple[int, ...] = tuple(SUPPORTED_VERTICES)


class ConfigError(Exception):
    """Invalid configuration. ``str(err)`` is one line: ``config error: <field>: <what is wrong>``.

    Attributes: ``field`` (dotted key or ``None``), ``value`` (as given), ``detail`` (the message
    without the ``config error:`` prefix).
    """

    def __init__(self, detail: str, field: str | None = None, value: Any = None):
        self.detail = detail
        self.field = field
        self.value = value
        super().__init__(f"config error: {detail}")


# --------------------------------------------------------------------------------------------
# field helpers

def _vertex_count(n: int) -> int:
    if n not in MESH_VERTEX_COUNTS:
        allowed = ", ".join(map(str, MESH_VERTEX_COUNTS))
        raise ValueError(f"got {n}; expected one of {allowed} (icosphere vertex counts)")
    return n


def _split_list(v: Any) -> Any:
    """``"0, 1, 2 nN"`` -> ``["0", "1", "2 nN"]`` (lists may be given as comma-separated strings)."""
    if isinstance(v, str):
        return [p.strip() for p in v.strip().strip("[]").split(",") if p.strip()]
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [v]
    return v


VertexCount = Annotated[int, AfterValidator(_vertex_count)]


def _f(default: Any, description: str) -> Any:
    return Field(default, description=description)


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


# --------------------------------------------------------------------------------------------
# sections

class CellParams(_Section):
    """Cortex shell and cytoplasm (Table 1, Table S3)."""

    R: Quantity("um", gt=0) = _f(6.0, "cell radius (Table 1)")
    E_c: Quantity("kPa", gt=0) = _f(15.0, "Young's modulus of the cortex (Table 1)")
    nu_c: Quantity("", ge=0, lt=0.5) = _f(1 / 3, "Poisson's ratio of the cortex (Table 1)")
    t_c: Quantity("um", gt=0) = _f(0.3, "cortex thickness (Table 1)")
    eta_c: Quantity("kPa*s", ge=0) = _f(2.67, "cortex viscosity (Table S3)")
    gamma: Quantity("nN/um", ge=0) = _f(0.4, "active cortical tension (Table 1)")
    K: Quantity("kPa", ge=0) = _f(30.0, "bulk modulus of the cell (Table 1)")


class MediumParams(_Section):
    """Surrounding liquid (Table S3)."""

    eta_l: Quantity("kPa*s", gt=0) = _f(0.001, "liquid viscosity (Table S3: 1 Pa·s)")


class ContactParams(_Section):
    """Cell-cell Maugis-Dugdale contact and contact friction (Table 1, Table S3)."""

    w: Quantity("nN/um", ge=0) = _f(0.5, "cell-cell adhesion energy (Table S3 range 0.05-0.9)")
    h0: Quantity("um", gt=0) = _f(0.05, "effective range of adhesion (Table 1: 50 nm)")
    E_cc: Quantity("kPa", gt=0) = _f(100.0, "normal contact stiffness (Table S3)")
    nu_cc: Quantity("", ge=0, lt=0.5) = _f(1 / 3, "Poisson's ratio of the contact model")
    lambda_n: Quantity("kPa*s/um", ge=0) = _f(0.05, "normal cell-cell friction (Table S3)")
    lambda_t: Quantity("kPa*s/um", ge=0) = _f(0.05, "tangential cell-cell friction (Table S3)")
    skin: Quantity("um", gt=0) = _f(0.1, "Verlet skin of contact detection (beyond h0)")
    R_max: Quantity("um", gt=0) | None = _f(
        None, "largest curvature-sphere radius of a cortex triangle (local model: of its repulsion only; null = the cell radius R)")
    quadrature: Literal["exact", "gauss7"] = _f(
        "exact", "sphere model's pair integration: exact edge integrals, or gauss7 (the paper's 7-point rule)")
    model: Literal["local", "sphere"] = _f(
        "local", "contact law: local (traction of the local gap, cellshell/contact/local_law.py) "
                 "or sphere (the paper's MD discs about the sphere contact point, S1-S6)")
    frame: Literal["axis", "spheres"] = _f(
        "axis", "local model: direction of each pair's gap, the line of the two cells' centroids (axis) or of "
                "the triangles' curvature-sphere centres (spheres, S5-S6)")
    cap_limit: Quantity("", ge=1) | None = _f(
        2.0, "local model: largest ratio of a rounded triangle's curvature to the least of the triangles within two "
             "vertex rings, 0 where their signs differ (keeps caps from bulging at a contact line; null = none)")
    h0_edge: Quantity("", ge=0) = _f(
        1.0, "local model: smallest adhesive range in mean rest edge lengths l, h = max(h0, h0_edge*l)")
    implicit: bool = Field(
        True, description="local model: contact stiffness in the friction matrix (linearly implicit, S27)")
    gamma_cc: Quantity("nN/um", ge=0) | None = _f(
        None, "active tension inside the cell-cell contact region (Fig. S9; null = cell.gamma)")


class MeshParams(_Section):
    """Icosphere triangulation."""

    vertices: VertexCount = _f(2562, "vertices per cell: 642, 2562, 10242 or 40962 (Table S3)")
    rotation_seed: int | None = _f(None, "seed of a random initial rotation (null = none)")
    tangential_stiffness: Quantity("nN/um", ge=0) = _f(
        0.0, "2D modulus of springs acting only along the surface: keep the triangles of a fluid "
             "cortex (E_c*t_c << gamma) even without changing its shape (cellshell/mechanics/tangential.py; 0 = off)")


class SolverParams(_Section):
    """Overdamped time integration and conjugate gradient (Table S3)."""

    dt: Quantity("s", gt=0) = _f(0.001, "time step (Table S3: 1 ms)")
    scheme: Literal["explicit", "implicit"] = _f(
        "implicit", "explicit: forward Euler (S29); implicit: the volume and pipette-wall stiffness in the solve "
                    "(stable at any dt)")
    adaptive: bool = _f(False, "adapt the time step to the local error estimate (dt is then the first step)")
    dx_tol: Quantity("um", gt=0) = _f(
        1e-4, "adaptive dt: tolerated local error of a step, the largest node displacement error (0.1 nm)")
    dt_min: Quantity("s", gt=0) = _f(1e-5, "adaptive dt: smallest step")
    dt_max: Quantity("s", gt=0) = _f(0.05, "adaptive dt: largest step")
    method: Literal["dynamic", "quasistatic"] = _f(
        "dynamic", "dynamic: the paper's load ramps in time; quasistatic: held loads, each relaxed to an "
                   "equilibrium, the critical load (P_c, F_s) bracketed")
    F_tol: Quantity("nN", gt=0) = _f(1e-4, "quasistatic: an equilibrium has every node force below this")
    load_rtol: Quantity("", gt=0, lt=1) = _f(0.01, "quasistatic: relative width of the final bracket of P_c or F_s")
    equilibrium_time: Quantity("s", gt=0) = _f(
        60.0, "quasistatic: simulated-time cap of one equilibrium search (a load survived that long counts as held)")
    F_res: Quantity("nN", gt=0) = _f(
        5e-5, "CG tolerance on the force residual (Table S3: 5 pN, too loose for the warm start: cellshell/solver/pcg.py)")
    max_cg_iter: int = Field(2000, gt=0, description="CG iteration cap per time step")
    v_max: Quantity("um/s", gt=0) = _f(1000.0, "node speed above which a run counts as diverged")
    wall_timeout: Quantity("s", gt=0) | None = _f(None, "wall-clock limit per run, set-up included (null = none)")
    max_time: Quantity("s", gt=0) = _f(600.0, "simulated-time cap for any protocol")


class OutputParams(_Section):
    """What a run writes besides its result tables."""

    vtk_every: Quantity("s", ge=0) = _f(0.0, "simulated time between VTK frames (0 = first and last)")


class RelaxConfig(_Section):
    """Free relaxation of a perturbed sphere (rest-state check)."""

    perturbation: Quantity("", ge=0) = _f(0.05, "random radial perturbation, fraction of R")
    seed: int = _f(0, "seed of the perturbation")
    v_tol: Quantity("um/s", gt=0) = _f(
        0.02, "stop when the largest node speed is below this (resolution ~ F_res/friction)")
    max_time: Quantity("s", gt=0) = _f(20.0, "simulated-time cap of the relaxation")


class MAConfig(_Section):
    """Micropipette aspiration (Table S1, Eqs. S30-S32)."""

    R_p: Quantity("um", gt=0) = _f(3.5, "pipette inner radius (Table S1)")
    R_r: Quantity("um", gt=0) = _f(0.5, "rounding (tube) radius of the pipette tip torus (Table S1)")
    k_p: Quantity("kPa/um", gt=0) = _f(40.0, "pipette wall stiffness, Eq. S31 (Table S1)")
    lambda_n_p: Quantity("kPa*s/um", ge=0) = _f(5.0, "normal cell-pipette friction (Table S1)")
    lambda_t_p: Quantity("kPa*s/um", ge=0) = _f(0.1, "tangential cell-pipette friction (Table S1)")
    rate: Quantity("kPa/s", gt=0) = _f(0.025, "aspiration pressure ramp dΔP/dt (Table S1: 25 Pa/s)")
    P_max: Quantity("kPa", gt=0) = _f(1.0, "largest aspiration pressure before giving up")
    slow_fraction: Quantity("", gt=0, le=1) = _f(0.8, "L_p/R_p past which the ramp slows down (quasi-static P_c)")
    slow_factor: Quantity("", gt=0, le=1) = _f(0.2, "ramp-rate factor once L_p > slow_fraction·R_p (1 = the paper's single ramp)")
    R_o: Quantity("um", gt=0) | None = _f(
        None, "outer radius of a flat tip face (null = the paper's thin tip, outer radius R_p + 2R_r)")
    gap: Quantity("um", ge=0) = _f(0.0, "initial distance between cell and pipette torus")
    record_every: Quantity("s", gt=0) = _f(0.1, "simulated time between recorded L_p(ΔP) rows")
    dP_step: Quantity("kPa", gt=0) = _f(0.05, "quasistatic: pressure increment before the bracket is bisected")
    L_p_from: Literal["mouth", "front"] = _f(
        "mouth", "origin of the aspirated length L_p: the torus' centre plane (mouth) or the pipette's front (mouth - R_r)")


class AdhereConfig(_Section):
    """Free adhesion of two cells to a steady contact (first DPA phase)."""

    gap: Quantity("um", ge=0) = _f(0.02, "initial surface separation (< contact.h0)")
    steady_rate: Quantity("1/s", gt=0) = _f(1e-3, "relative contact-area change per s counted as steady")
    window: Quantity("s", gt=0) = _f(
        5.0, "time window over which the contact-area change is measured (contact.model: sphere needs 20, "
             "longer than its front's plateaus)")
    min_time: Quantity("s", ge=0) = _f(1.0, "simulate at least this long")
    max_time: Quantity("s", gt=0) = _f(120.0, "simulated-time cap of the adhesion phase")


class DPAConfig(_Section):
    """Dual pipette aspiration: pull-off ramp (configuration A) or fixed forces (configuration B)."""

    mode: Literal["pulloff", "contact-radius"] = _f("pulloff", "pulloff (force ramp) or contact-radius")
    rate: Quantity("nN/s", gt=0) = _f(0.25, "pulling force ramp dF/dt (Table S2)")
    F_max: Quantity("nN", gt=0) = _f(50.0, "largest pulling force of the ramp")
    F_step: Quantity("", gt=0) = _f(
        0.5, "quasistatic: pulling-force increment before the bracket is bisected, in units of πR̂w")
    forces: Annotated[list[Quantity("nN")], BeforeValidator(_split_list)] = _f(
        [], "pulling forces of contact-radius mode (one run each)")
    hold_time: Quantity("s", gt=0) = _f(60.0, "pulling time per force in contact-radius mode")
    apex_bins: int = Field(25, gt=0, description="axial bins for the apical radius R_a")
    top_fraction: Quantity("", gt=0, le=1) = _f(0.05, "fraction of nodes at each apex that are pulled")
    detach_fraction: Quantity("", gt=0, lt=1) = _f(
        0.02, "contact counts as lost when A_c falls below this fraction of its value before pulling")
    slow_fraction: Quantity("", gt=0, le=1) = _f(
        0.9, "A_c/A_c0 below which the pull-off ramp slows down (quasi-static F_s)")
    slow_factor: Quantity("", gt=0, le=1) = _f(
        1.0, "ramp-rate factor once A_c < slow_fraction·A_c0 (1 = the paper's single ramp)")


class SpreadConfig(_Section):
    """Spreading of one cell on an adhesive rigid plane to a steady contact (Figs. S6-S8)."""

    w: Quantity("nN/um", ge=0) = _f(0.2, "cell-plane adhesion energy (Figs. S7, S8: 0.2)")
    gap: Quantity("um", ge=0) = _f(0.02, "initial distance between the cell and the plane (< contact.h0)")
    steady_rate: Quantity("1/s", gt=0) = _f(1e-3, "relative contact-area change per s counted as steady")
    window: Quantity("s", gt=0) = _f(5.0, "time window over which the contact-area change is measured")
    min_time: Quantity("s", ge=0) = _f(1.0, "simulate at least this long")
    max_time: Quantity("s", gt=0) = _f(120.0, "simulated-time cap of the spreading")


class CompressConfig(_Section):
    """Compression between two parallel rigid plates (Fig. S5): held forces on the top plate."""

    forces: Annotated[list[Quantity("nN")], BeforeValidator(_split_list)] = _f(
        [-1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0], "forces on the top plate, held in turn (positive compresses, negative pulls)")
    w: Quantity("nN/um", ge=0) = _f(0.3, "cell-plate adhesion energy, both plates (Fig. S5: 0.3)")
    rotations: int = Field(5, gt=0, description="random mesh orientations (seeds mesh.rotation_seed + k, or k)")
    gap: Quantity("um", ge=0) = _f(0.02, "initial distance between the cell and each plate (< contact.h0)")
    plate_drag: Quantity("nN*s/um", gt=0) = _f(1.0, "drag of the moving top plate")
    v_tol: Quantity("um/s", gt=0) = _f(0.01, "equilibrium: every node (and the plate) slower than this")
    min_hold: Quantity("s", ge=0) = _f(0.5, "hold each force at least this long")
    hold_time: Quantity("s", gt=0) = _f(30.0, "hold each force at most this long (then not_reached)")


class TweezersConfig(_Section):
    """Optical tweezers on a spread cell (Fig. 5, Table S4): spread on a patch, relax, adhere a bead, pull it."""

    L: Quantity("um", gt=0) = _f(10.0, "side of the square adhesive patch the cell spreads on (Table S4: 10)")
    w_c: Quantity("nN/um", ge=0) = _f(0.8, "cell-substrate adhesion energy on the patch (Table S4: 0.8)")
    w_background: Quantity("nN/um", ge=0) = _f(0.0, "cell-substrate adhesion energy outside the patch")
    lambda_n_s: Quantity("kPa*s/um", ge=0) = _f(0.15, "normal cell-substrate friction (Table S4)")
    lambda_t_s: Quantity("kPa*s/um", ge=0) = _f(0.15, "tangential cell-substrate friction (Table S4)")
    relax: bool = _f(True, "relax the cortex's elastic stresses after spreading (the spread shape becomes its rest shape)")
    k_anchor: Quantity("kPa/um", ge=0) = _f(
        4000.0, "in-plane anchoring stiffness of the substrate contact during the pulls, per contact area (0 = none: "
              "the cell slides)")
    R_b: Quantity("um", gt=0) = _f(1.8, "bead radius (Table S4: diameter 3.6)")
    lambda_n_b: Quantity("kPa*s/um", ge=0) = _f(0.2, "normal cell-bead friction (Table S4)")
    lambda_t_b: Quantity("kPa*s/um", ge=0) = _f(0.2, "tangential cell-bead friction (Table S4)")
    k_trap: Quantity("nN/um", ge=0) = _f(
        1.0, "stiffness of the optical trap across the pull during the pulls (0 = none: the bead may slide sideways)")
    w_cb: Quantity("nN/um", gt=0) = _f(
        0.517, "cell-bead adhesion energy: the first guess when calibrating, else the value used (paper: 0.517)")
    calibrate: bool = _f(True, "tune w_cb until the mean bead contact radius is a_c")
    a_c: Quantity("um", gt=0) = _f(1.59, "target cell-bead contact radius of the calibration (experiment: 1.59)")
    a_c_rtol: Quantity("", gt=0, lt=1) = _f(0.02, "calibration: accepted relative deviation of the mean a_c")
    calibrate_iter: int = Field(8, gt=0, description="calibration: largest number of w_cb trials")
    w_cb_max: Quantity("nN/um", gt=0) = _f(5.0, "calibration: largest w_cb tried")
    forces: Annotated[list[Quantity("nN")], BeforeValidator(_split_list)] = _f(
        [0.05, 0.1, 0.15, 0.2], "pulling forces on the bead, held in turn, outward from the cell")
    rotations: int = Field(5, gt=0, description="random mesh orientations (seeds mesh.rotation_seed + k, or k)")
    gap: Quantity("um", ge=0) = _f(0.02, "initial distance of the cell to the substrate and of the bead to the cell (< contact.h0)")
    steady_rate: Quantity("1/s", gt=0) = _f(1e-3, "adhesion phases: relative contact-area change per s counted as steady")
    window: Quantity("s", gt=0) = _f(5.0, "adhesion phases: time window over which the contact-area change is measured")
    min_time: Quantity("s", ge=0) = _f(1.0, "adhesion phases: simulate each at least this long")
    max_time: Quantity("s", gt=0) = _f(120.0, "adhesion phases: simulated-time cap of each")
    v_tol: Quantity("um/s", gt=0) = _f(2e-4, "held force: equilibrium once every node and the bead move slower than this")
    min_hold: Quantity("s", ge=0) = _f(0.5, "held force: hold each at least this long")
    hold_time: Quantity("s", gt=0) = _f(60.0, "held force: hold each at most this long (then not_reached)")


class Config(_Section):
    """Everything a run needs; each section defaults to the S180 DPA set-up."""

    cell: CellParams = Field(default_factory=CellParams)
    medium: MediumParams = Field(default_factory=MediumParams)
    contact: ContactParams = Field(default_factory=ContactParams)
    mesh: MeshParams = Field(default_factory=MeshParams)
    solver: SolverParams = Field(default_factory=SolverParams)
    output: OutputParams = Field(default_factory=OutputParams)
    relax: RelaxConfig = Field(default_factory=RelaxConfig)
    ma: MAConfig = Field(default_factory=MAConfig)
    adhere: AdhereConfig = Field(default_factory=AdhereConfig)
    dpa: DPAConfig = Field(default_factory=DPAConfig)
    spread: SpreadConfig = Field(default_factory=SpreadConfig)
    compress: CompressConfig = Field(default_factory=CompressConfig)
    tweezers: TweezersConfig = Field(default_factory=TweezersConfig)

    @model_validator(mode="after")
    def _cross_checks(self) -> Config:
        if not self.ma.R_p < self.cell.R:
            raise ValueError(f"ma.R_p = {self.ma.R_p:g} µm must be smaller than cell.R = {self.cell.R:g} µm"
                             " (the pipette must be narrower than the cell)")
        if self.ma.R_o is not None and not self.ma.R_o > self.ma.R_p + self.ma.R_r:
            raise ValueError(f"ma.R_o = {self.ma.R_o:g} µm must exceed ma.R_p + ma.R_r = "
                             f"{self.ma.R_p + self.ma.R_r:g} µm (the flat tip face lies outside the torus)")
        for section, who in (("adhere", "cells"), ("spread", "the cell"), ("compress", "the plates"),
                             ("tweezers", "the substrate and the bead")):
            gap = getattr(self, section).gap
            if not gap < self.contact.h0:
                raise ValueError(f"{section}.gap = {gap:g} µm must be smaller than contact.h0 = "
                                 f"{self.contact.h0:g} µm ({who} must start within the adhesive range)")
        if not self.contact.h0 < self.cell.R:
            raise ValueError(f"contact.h0 = {self.contact.h0:g} µm must be smaller than cell.R = "
                             f"{self.cell.R:g} µm (the adhesive range is a surface property)")
        if not self.compress.forces:
            raise ValueError("compress.forces is empty; give at least one force in nN on the top plate "
                             "(e.g. compress.forces=[0, 1, 2] or --forces 0,1,2)")
        tw, R = self.tweezers, self.cell.R
        if not tw.R_b < R:
            raise ValueError(f"tweezers.R_b = {tw.R_b:g} µm must be smaller than cell.R = {R:g} µm "
                             "(the bead is pressed against the side of the cell)")
        if not tw.a_c < tw.R_b:
            raise ValueError(f"tweezers.a_c = {tw.a_c:g} µm must be smaller than tweezers.R_b = {tw.R_b:g} µm "
                             "(no adhesion gives a contact radius as large as the bead)")
        if not tw.L ** 2 < 2.0 * math.pi * R ** 2:
            raise ValueError(f"tweezers.L = {tw.L:g} µm: a {tw.L:g} µm square patch is larger than the cell can "
                             f"cover (L² must be below 2πR² = {2 * math.pi * R**2:.1f} µm², R = cell.R)")
        if not tw.forces:
            raise ValueError("tweezers.forces is empty; give at least one pulling force in nN on the bead "
                             "(e.g. tweezers.forces=[0.1, 0.2])")
        s = self.solver
        if s.adaptive and not s.dt_min <= s.dt_max:
            raise ValueError(f"solver.dt_min = {s.dt_min * 1e3:g} ms must not exceed solver.dt_max = "
                             f"{s.dt_max * 1e3:g} ms (the range of the adaptive time step)")
        if self.dpa.mode == "contact-radius" and not self.dpa.forces:
            raise ValueError("dpa.forces is empty; contact-radius mode needs at least one pulling force "
                             "in nN (e.g. dpa.forces=[0, 1, 2] or --forces 0,1,2)")
        return self


SECTIONS: dict[str, type[_Section]] = {name: f.annotation for name, f in Config.model_fields.items()}


# --------------------------------------------------------------------------------------------
# field documentation

@dataclass(frozen=True)
class FieldDoc:
    key: str          # dotted, e.g. "cell.E_c"
    default: Any      # canonical value (or the value in the config passed to describe_fields)
    unit: str         # canonical unit ("" = dimensionless or not a quantity)
    description: str


def describe_fields(cfg: Config | None = None) -> list[FieldDoc]:
    """One :class:`FieldDoc` per config key, in definition order (values from ``cfg`` if given)."""
    values = (cfg or Config()).model_dump(mode="json")
    rows = []
    for section, model in SECTIONS.items():
        for name, info in model.model_fields.items():
            rows.append(FieldDoc(f"{section}.{name}", values[section][name],
                                 unit_of(info.annotation, info.metadata) or "", info.description or ""))
    return rows


def field_units() -> dict[str, str]:
    """Dotted key -> canonical unit string (pint-parseable, ``""`` for dimensionless/non-quantities)."""
    return {d.key: d.unit for d in describe_fields()}


def _fmt_value(v: Any) -> str:
    """A YAML scalar/flow list that reads back to the same value (``1e-05`` -> ``1.0e-05``)."""
    if isinstance(v, float):
        s = repr(v)
        if "e" in s and "." not in s:
            s = s.replace("e", ".0e")
        return s
    if isinstance(v, list):
        return "[" + ", ".join(_fmt_value(x) for x in v) + "]"
    return json.dumps(v)


def dump_yaml(cfg: Config, comments: bool = True) -> str:
    """The resolved config as YAML in canonical units, with ``# unit  meaning`` comments."""
    lines = ["# cellshell config, canonical units (µm, s, nN; kPa, nN/µm, kPa·s, kPa·s/µm)"] if comments else []
    by_section: dict[str, list[FieldDoc]] = {}
    for d in describe_fields(cfg):
        by_section.setdefault(d.key.split(".")[0], []).append(d)
    for section, docs in by_section.items():
        lines.append(f"{section}:")
        width = max(len(d.key.split('.', 1)[1]) + len(_fmt_value(d.default)) for d in docs) + 2
        for d in docs:
            name = d.key.split(".", 1)[1]
            item = f"{name}: {_fmt_value(d.default)}"
            if comments:
                unit = f"[{pretty_unit(d.unit)}] " if d.unit else ""
                item = f"{item:<{width + 2}}  # {unit}{d.description}"
            lines.append("  " + item)
    return "\n".join(lines) + "\n"


def markdown_table() -> str:
    """The config reference table of docs/config.md (key, default, unit, meaning)."""
    out = ["| key | default | unit | meaning |", "|---|---|---|---|"]
    for d in describe_fields():
        default = "null" if d.default is None else _fmt_value(d.default).strip('"')
        if isinstance(d.default, float):
            default = f"{d.default:.6g}"
        out.append(f"| `{d.key}` | {default} | {pretty_unit(d.unit) if d.unit else '–'} | {d.description} |")
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------
# errors

def _lookup(data: Any, loc: Sequence[Any]) -> Any:
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _fmt_raw(v: Any) -> str:
    return repr(v) if isinstance(v, str) else json.dumps(v) if v is None or isinstance(v, bool) else str(v)


_BOUND_OPS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}
_BOUND_KEYS = {"greater_than": "gt", "greater_than_equal": "ge", "less_than": "lt", "less_than_equal": "le"}


def _field_info(loc: Sequence[Any]) -> Any:
    if len(loc) >= 2 and loc[0] in SECTIONS:
        return SECTIONS[loc[0]].model_fields.get(str(loc[1]))
    return None


def _what(loc: Sequence[Any]) -> str:
    """``"a pressure in kPa"``, ``"an integer"`` or ``"a dimensionless number"`` for a field."""
    info = _field_info(loc)
    unit = unit_of(info.annotation, info.metadata) if info is not None else None
    if unit:
        name = dimension_name(unit)
        return f"{'an' if name[0] in 'aeiou' else 'a'} {name} in {pretty_unit(unit)}"
    if info is not None and info.annotation is int:
        return "an integer"
    return "a dimensionless number" if unit == "" else "a value"


def _unknown_key(loc: tuple) -> str:
    *parent, key = loc
    path = ".".join(map(str, loc))
    if not parent:
        choices, what = list(SECTIONS), "unknown section"
        listing = f"sections: {', '.join(choices)}"
    elif len(parent) == 1 and parent[0] in SECTIONS:
        choices, what = list(SECTIONS[parent[0]].model_fields), "unknown key"
        listing = f"{parent[0]} keys: {', '.join(choices)}"
    else:
        return f"{path}: unknown key"
    close = [c for c in choices if c.lower() == str(key).lower()][:1]  # case slips: e_c -> E_c
    close = close or difflib.get_close_matches(str(key), choices, n=1, cutoff=0.5)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"{path}: {what}{hint} ({listing})"


def error_from_validation(exc: ValidationError, data: Any = None, prefix: str = "") -> ConfigError:
    """Turn the first error of a pydantic ``ValidationError`` into a one-line :class:`ConfigError`.

    ``data`` is the raw input (to quote the value as the user wrote it); ``prefix`` is prepended
    to the dotted path (e.g. ``"base."`` for a config nested in a sweep file).
    """
    err = exc.errors(include_url=False)[0]
    loc = tuple(err.get("loc", ()))
    path = prefix + ".".join(map(str, loc))
    etype = err.get("type", "")
    raw = _lookup(data, loc) if data is not None else None
    if raw is None:
        raw = err.get("input")
    msg = str(err.get("msg", ""))
    if etype == "extra_forbidden":
        loc_p = tuple(prefix.rstrip(".").split(".")) + loc if prefix else loc
        detail = _unknown_key(loc) if not prefix else prefix + _unknown_key(loc)
        return ConfigError(detail, ".".join(map(str, loc_p)), raw)
    if etype == "value_error":
        msg = msg.removeprefix("Value error, ")
        if loc:
            return ConfigError(f"{path}: {msg}", path, raw)
        # cross-field checks start with the dotted key they blame, e.g. "ma.R_p = 7 µm must ..."
        key = msg.split(" ", 1)[0]
        value = _lookup(data, key.split(".")) if key in field_units() and data is not None else None
        return ConfigError(prefix + msg if key in field_units() else msg,
                           prefix + key if key in field_units() else None, value)
    if etype in ("int_parsing", "int_from_float", "int_type"):
        return ConfigError(f"{path}: got {_fmt_raw(raw)}; expected an integer", path, raw)
    if etype in _BOUND_OPS:
        bound = err.get("ctx", {}).get(_BOUND_KEYS[etype])
        info = _field_info(loc)
        unit = (unit_of(info.annotation, info.metadata) or "") if info is not None else ""
        what = _what(loc).split(" ", 1)[1]
        shown = _fmt_raw(raw)
        if isinstance(raw, str) and unit:
            try:
                shown += f" (= {to_canonical(raw, unit):g} {pretty_unit(unit)})"
            except UnitError:
                pass
        article = "an" if what[0] in "aeiou" else "a"
        return ConfigError(f"{path}: got {shown}; expected {article} {what} {_BOUND_OPS[etype]} {bound:g}",
                           path, raw)
    if etype in ("model_type", "model_attributes_type", "dict_type"):
        return ConfigError(f"{path or 'config'}: got {_fmt_raw(raw)}; expected a mapping of keys to values",
                           path or None, raw)
    if msg.startswith("Input should be "):
        msg = "expected " + msg.removeprefix("Input should be ")
    return ConfigError(f"{path}: got {_fmt_raw(raw)}; {msg[0].lower() + msg[1:] if msg else 'invalid'}",
                       path or None, raw)


# --------------------------------------------------------------------------------------------
# loading

def config_from_dict(d: Mapping[str, Any] | None) -> Config:
    """Validate a (possibly partial) nested dict into a :class:`Config` (ConfigError on failure)."""
    if d is None:
        d = {}
    if not isinstance(d, Mapping):
        raise ConfigError(f"config: got {_fmt_raw(d)}; expected a mapping of sections (cell, ma, ...)")
    try:
        return Config.model_validate(dict(d))
    except ValidationError as exc:
        raise error_from_validation(exc, d) from None
    except UnitError as exc:  # not expected (pydantic wraps it), kept for safety
        raise ConfigError(str(exc)) from None


def _parse_scalar(text: str) -> Any:
    try:
        return yaml.safe_load(text) if text.strip() else None
    except yaml.YAMLError:
        return text


def apply_overrides(d: Mapping[str, Any], overrides: Sequence[str] = ()) -> dict[str, Any]:
    """Return a deep copy of ``d`` with ``"dotted.key=value"`` overrides set.

    Values are read as YAML scalars (``0.4``, ``null``, ``[0, 1, 2]``, ``25 Pa/s`` stays a string
    for the unit parser); missing intermediate keys create nested dicts.
    """
    out: dict[str, Any] = copy.deepcopy(dict(d))
    for item in overrides:
        key, sep, value = str(item).partition("=")
        key = key.strip()
        parts = key.split(".")
        if not sep or not key or any(not p for p in parts):
            raise ConfigError(f"bad override {item!r}: expected KEY=VALUE with a dotted key, "
                              "e.g. cell.gamma=0.4 or ma.rate='25 Pa/s'", None, item)
        node = out
        for i, part in enumerate(parts[:-1]):
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise ConfigError(f"bad override {item!r}: {'.'.join(parts[:i + 1])} is a value, not a section",
                                  key, value)
            node = child
        node[parts[-1]] = _parse_scalar(value)
    return out


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping (ConfigError on a missing file, bad syntax or a non-mapping)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"config file {str(p)!r} not found", None, str(p)) from None
    except OSError as exc:
        raise ConfigError(f"cannot read config file {str(p)!r}: {exc.strerror or exc}", None, str(p)) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{p}:{where}: invalid YAML ({problem})", None, str(p)) from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{p}: got {type(data).__name__}; expected a mapping of sections (cell, ma, ...)",
                          None, str(p))
    return data


def load_config(path: str | Path | None = None, overrides: Sequence[str] = ()) -> Config:
    """Defaults, then the YAML file at ``path`` (any subset of sections/keys), then ``overrides``."""
    data = read_yaml(path) if path is not None else {}
    return config_from_dict(apply_overrides(data, overrides))


def override(cfg: Config, overrides: Sequence[str] | Mapping[str, Any]) -> Config:
    """A new validated Config: ``cfg`` with ``["key=value", ...]`` or ``{"cell.E_c": 20, ...}`` applied."""
    base = cfg.model_dump(mode="json")
    if isinstance(overrides, Mapping):
        for key, value in overrides.items():
            *parents, last = key.split(".")
            node = base
            for part in parents:
                node = node.setdefault(part, {})
            node[last] = value
        return config_from_dict(base)
    return config_from_dict(apply_overrides(base, overrides))


def _sorted(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _sorted(obj[k]) for k in sorted(obj)}
    if isinstance(obj, list):
        return [_sorted(x) for x in obj]
    return obj


def canonical_dict(cfg: Config) -> dict[str, Any]:
    """Plain JSON-able dict of canonical values, keys sorted at every level (hash this)."""
    return _sorted(cfg.model_dump(mode="json"))


TABLE_START = "<!-- config-table:start (python -m cellshell.config --markdown) -->"
TABLE_END = "<!-- config-table:end -->"


def update_docs(path: str | Path) -> bool:
    """Replace the config table between the markers of ``path`` (docs/config.md); True if the
    file changed."""
    p = Path(path)
    text = p.read_text(encoding="utf-8")
    try:
        head, rest = text.split(TABLE_START + "\n", 1)
        _, tail = rest.split(TABLE_END, 1)
    except ValueError:
        raise ConfigError(f"{p}: config-table markers not found") from None
    new = head + TABLE_START + "\n" + markdown_table() + TABLE_END + tail
    if new != text:
        p.write_text(new, encoding="utf-8")
    return new != text


def _main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args == ["--markdown"]:
        sys.stdout.write(markdown_table())
        return 0
    if args == ["--yaml"]:
        sys.stdout.write(dump_yaml(Config()))
        return 0
    if len(args) == 2 and args[0] == "--update-docs":
        print("updated" if update_docs(args[1]) else "up to date", args[1])
        return 0
    sys.stderr.write("usage: python -m cellshell.config --markdown | --yaml | --update-docs docs/config.md\n")
    return 2


__all__ = ["Config", "CellParams", "MediumParams", "ContactParams", "MeshParams", "SolverParams",
           "OutputParams", "RelaxConfig", "MAConfig", "AdhereConfig", "DPAConfig", "ConfigError",
           "MESH_VERTEX_COUNTS", "SECTIONS", "FieldDoc", "load_config", "config_from_dict",
           "apply_overrides", "override", "read_yaml", "canonical_dict", "field_units",
           "describe_fields", "dump_yaml", "markdown_table", "error_from_validation"]

if __name__ == "__main__":
    raise SystemExit(_main())
