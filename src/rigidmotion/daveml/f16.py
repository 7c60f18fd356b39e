"""The NASA F-16 DAVE-ML package, wired together: aerodynamics, thrust and mass properties.

:class:`F16` loads ``F16_aero.dml``, ``F16_prop.dml`` and ``F16_inertia.dml`` and
turns a flight condition into loads at the centre of mass. It computes, it does not
fly: trim, the autopilot and the equations of motion belong to the engine.

Axes, units and conventions (those of the files, English units):

- Body axes: x forward, y right, z down. Forces in lbf, moments in ft·lbf,
  positive by the right-hand rule (roll right wing down, pitch nose up, yaw nose right).
- Inputs: true airspeed ``vt_ft_s`` (ft/s), angle of attack and sideslip (deg), body
  rates ``p, q, r`` (rad/s), elevator (deg, trailing edge down positive), aileron
  (deg, the file's sign "left roll"), rudder (deg, trailing edge left positive),
  power lever angle (percent, 0 idle, 50 military, 100 maximum afterburner), altitude
  MSL (ft), Mach number, dynamic pressure (lbf/ft^2), CG position (percent of the mean
  aerodynamic chord, aft positive; the study flies 25 %).
- The aero coefficients are about the moment reference centre (MRC, 35 % MAC). The
  loads move them to the CG: ``M_cg = M_mrc + r x F`` with ``r`` the MRC's position
  relative to the CG, ``r = -(DXCG, DYCG, DZCG)`` from the inertia model (``DXCG`` is
  positive when the CG is forward of the MRC). For a CG at 25 % this is Stevens &
  Lewis' ``Cm + 0.1 Cz`` and ``Cn - 0.1 (cbar/b) Cy``.
- Thrust acts along body x through the CG (the propulsion file gives zero engine
  moments, and says nothing about the thrust line).
- ``XIZX`` is the product of inertia ``Ixz = integral of x z dm`` (+982 slug ft^2,
  Stevens & Lewis' ``Jxz``); the inertia tensor holds ``-Ixz`` off the diagonal.

Examples
--------
The NESC package's files (beside the repository; ``tests/daveml`` checks these values):

>>> from pathlib import Path
>>> f16 = F16.load(Path("../shared/reference/nesc/models/F16_package/F16_S119_source"))  # doctest: +SKIP
>>> f16.mass_properties()["Ixz_slugft2"], round(f16.thrust_lbf(50.0, 0.0, 0.0), 6)  # doctest: +SKIP
(982.0, 12680.0)
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ..forcemodels.formulas import arm_moment
from .codegen import cached_module, scalar_function, use_jit
from .model import DaveModel, load_model

__all__ = ["F16", "PACKAGE_DIR", "F16Loads"]

PACKAGE_DIR = Path(__file__).resolve().parent / "data" / "F16"
"""The folder of the shipped F-16 DAVE-ML files (``F16_{aero,prop,inertia,control,gnc}.dml``)."""

Vector3 = tuple[float, float, float]
_AERO_INPUTS = ("vt", "alpha", "beta", "p", "q", "r", "el", "ail", "rdr")
_COEFFICIENTS = ("cx", "cy", "cz", "cl", "cm", "cn")
_PROP_INPUTS = ("PWR", "ALT", "RMACH")
_PROP_OUTPUTS = ("FEX", "FEY", "FEZ", "TEL", "TEM", "TEN")


@dataclass(frozen=True)
class F16Loads:
    """Forces and moments on the F-16 at one flight condition (body axes, lbf and ft·lbf).

    ``force_body_lbf`` and ``moment_cg_ftlbf`` are the totals (aero plus thrust) at
    the centre of mass; the parts and the coefficients are kept for inspection.
    """

    coefficients: dict[str, float]
    aero_force_lbf: Vector3
    aero_moment_mrc_ftlbf: Vector3
    aero_moment_cg_ftlbf: Vector3
    thrust_force_lbf: Vector3
    thrust_moment_ftlbf: Vector3
    force_body_lbf: Vector3
    moment_cg_ftlbf: Vector3


class F16:
    """The F-16 aero, propulsion and inertia DAVE-ML models, evaluated together.

    Parameters
    ----------
    aero, prop, inertia : DaveModel
        ``F16_aero.dml``, ``F16_prop.dml`` and ``F16_inertia.dml``.
    jit : bool, optional
        Evaluate the generated code compiled by numba (True), as Python (False) or, by
        default, compiled when numba is installed (:func:`~rigidmotion.daveml.codegen.use_jit`).
    """

    def __init__(self, aero: DaveModel, prop: DaveModel, inertia: DaveModel, *,
                 jit: bool | None = None) -> None:  # fmt: skip
        self.aero, self.prop, self.inertia = aero, prop, inertia
        constants = aero.evaluate(
            {
                "vt": 1.0,
                "alpha": 0.0,
                "beta": 0.0,
                "p": 0.0,
                "q": 0.0,
                "r": 0.0,
                "el": 0.0,
                "ail": 0.0,
                "rdr": 0.0,
            }
        )
        self.wing_area_ft2 = constants["sref"]
        self.span_ft = constants["bspan"]
        self.chord_ft = constants["cbar"]
        self._mass_properties: dict[float, dict[str, float]] = {}
        # the generated straight-line code of the two models (daveml.codegen): the same values
        # as evaluate(), several times faster (tests/daveml/test_codegen.py); compiled by numba
        # (cached on disk) when it is installed, unless jit=False: 6 us per aero evaluation
        # against 240 us, the same bits (tests/daveml/test_codegen.py)
        self.jit = use_jit(jit)
        if self.jit:
            module = cached_module([(aero, _AERO_INPUTS, _COEFFICIENTS), (prop, _PROP_INPUTS, _PROP_OUTPUTS)])
            self._aero, self._prop = module.f_0, module.f_1
        else:
            self._aero = scalar_function(aero, _AERO_INPUTS, _COEFFICIENTS)
            self._prop = scalar_function(prop, _PROP_INPUTS, _PROP_OUTPUTS)

    @classmethod
    def packaged(cls, *, jit: bool | None = None) -> F16:
        """The F-16 package shipped with rigidmotion (``daveml/data/F16``, see its README)."""
        return cls.load(PACKAGE_DIR, jit=jit)

    @classmethod
    def load(cls, directory: str | os.PathLike[str], *, jit: bool | None = None) -> F16:
        """Load the three models from the folder holding ``F16_{aero,prop,inertia}.dml``."""
        folder = Path(directory)
        return cls(*(load_model(folder / f"F16_{part}.dml") for part in ("aero", "prop", "inertia")), jit=jit)

    def aero_coefficients(
        self,
        *,
        vt_ft_s: float,
        alpha_deg: float,
        beta_deg: float,
        p_rad_s: float,
        q_rad_s: float,
        r_rad_s: float,
        elevator_deg: float,
        aileron_deg: float,
        rudder_deg: float,
    ) -> dict[str, float]:
        """``cx, cy, cz`` (body forces) and ``cl, cm, cn`` (moments about the MRC), non-dimensional."""
        values = self._aero(vt_ft_s, alpha_deg, beta_deg, p_rad_s, q_rad_s, r_rad_s, elevator_deg,
                            aileron_deg, rudder_deg)  # fmt: skip
        return dict(zip(_COEFFICIENTS, values, strict=True))

    def thrust_lbf(self, power_pct: float, altitude_ft: float, mach: float) -> float:
        """Net thrust along body x (lbf) at a power lever angle (0-100 %), altitude MSL and Mach."""
        return self._prop(power_pct, altitude_ft, mach)[0]

    def mass_properties(self, cg_pct_mac: float = 25.0) -> dict[str, float]:
        """Mass (slug), inertia (slug ft^2, ``Ixz`` the product) and CG offset from the MRC (ft).

        Computed once per CG position (the model is constant in time) and returned as a copy.
        """
        known = self._mass_properties.get(cg_pct_mac)
        if known is not None:
            return dict(known)
        v = self.inertia.evaluate({"CG_PCT_MAC": cg_pct_mac})
        self._mass_properties[cg_pct_mac] = {
            "mass_slug": v["XMASS"],
            "Ixx_slugft2": v["XIXX"],
            "Iyy_slugft2": v["XIYY"],
            "Izz_slugft2": v["XIZZ"],
            "Ixz_slugft2": v["XIZX"],
            "Ixy_slugft2": v["XIXY"],
            "Iyz_slugft2": v["XIYZ"],
            "cg_forward_of_mrc_ft": v["DXCG"],
            "cg_right_of_mrc_ft": v["DYCG"],
            "cg_below_mrc_ft": v["DZCG"],
        }
        return dict(self._mass_properties[cg_pct_mac])

    def inertia_tensor_slugft2(self, cg_pct_mac: float = 25.0) -> tuple[Vector3, Vector3, Vector3]:
        """The body-axis inertia tensor about the CG (products of inertia negated off the diagonal)."""
        m = self.mass_properties(cg_pct_mac)
        ixy, ixz, iyz = m["Ixy_slugft2"], m["Ixz_slugft2"], m["Iyz_slugft2"]
        return (
            (m["Ixx_slugft2"], -ixy, -ixz),
            (-ixy, m["Iyy_slugft2"], -iyz),
            (-ixz, -iyz, m["Izz_slugft2"]),
        )

    def loads(
        self,
        *,
        vt_ft_s: float,
        alpha_deg: float,
        beta_deg: float,
        p_rad_s: float,
        q_rad_s: float,
        r_rad_s: float,
        elevator_deg: float,
        aileron_deg: float,
        rudder_deg: float,
        power_pct: float,
        altitude_ft: float,
        mach: float,
        qbar_lbf_ft2: float,
        cg_pct_mac: float = 25.0,
    ) -> F16Loads:
        """Total body-axis force and moment about the CG (see the module docstring for the conventions)."""
        c = self.aero_coefficients(
            vt_ft_s=vt_ft_s, alpha_deg=alpha_deg, beta_deg=beta_deg, p_rad_s=p_rad_s, q_rad_s=q_rad_s,
            r_rad_s=r_rad_s, elevator_deg=elevator_deg, aileron_deg=aileron_deg, rudder_deg=rudder_deg,
        )  # fmt: skip
        qs = qbar_lbf_ft2 * self.wing_area_ft2
        force = (qs * c["cx"], qs * c["cy"], qs * c["cz"])
        moment_mrc = (qs * self.span_ft * c["cl"], qs * self.chord_ft * c["cm"], qs * self.span_ft * c["cn"])
        m = self.mass_properties(cg_pct_mac)
        mrc_from_cg = (-m["cg_forward_of_mrc_ft"], -m["cg_right_of_mrc_ft"], -m["cg_below_mrc_ft"])
        transfer = arm_moment(*mrc_from_cg, *force)  # the moment r x F of the force at the MRC
        p = self._prop(power_pct, altitude_ft, mach)
        thrust, thrust_moment = p[:3], p[3:]
        total_force = tuple(a + b for a, b in zip(force, thrust, strict=True))
        aero_moment_cg = tuple(a + b for a, b in zip(moment_mrc, transfer, strict=True))
        total_moment = tuple(a + t for a, t in zip(aero_moment_cg, thrust_moment, strict=True))
        return F16Loads(c, force, moment_mrc, aero_moment_cg, thrust, thrust_moment, total_force,  # type: ignore[arg-type]
                        total_moment)  # fmt: skip  # type: ignore[arg-type]
