"""Rail vehicle models: mass, damping and stiffness matrices from the config's vehicle types.

A vehicle model is a :class:`VehicleMatrices`: linear matrices of a multibody vehicle
whose wheelsets touch the rails. Models are looked up by name in :data:`VEHICLE_MODELS`
(``simulation.model``): the planar 10-DOF model is :func:`planar_vehicle`, the 38-DOF
spatial vehicle of Yu & Mao (2017), Sec. 2.2 and Appendix A, is :func:`spatial_vehicle`.
Both write their spring and damper network generically as elongation vectors
(:func:`spring_matrix`); the spatial one builds every row from the rigid-body motion of
the two attachment points (:func:`point_displacement_matrix`).

Conventions, planar model: vertical displacements positive *downward*, measured from
the unloaded vehicle (springs unstretched); longitudinal coordinate ``s`` positive
*forward* from the car-body centre; a pitch angle ``phi`` moves a point at ``s`` down
by ``s * phi``.

Conventions, spatial model: right-handed frame, ``x`` forward (running direction),
``y`` to the left, ``z`` *up*; displacements measured from the unloaded vehicle. Roll
about ``x`` (positive lifts the left side), pitch about ``y`` (positive moves the front
down), yaw about ``z`` (positive turns the front to the left); under small rotations a
point at offset ``r`` from a body's centre moves by ``u + theta x r``.

References
----------
Yu Z., Mao J. (2017), Probability analysis of train-track-bridge interactions using a
random wheel/rail contact model, Eng. Struct. 144, 120-138: Sec. 2.2 (vehicle model),
Appendix A (vehicle matrices), Appendix B, Table 2 (symbols).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

#: Table-2 symbols the planar vehicle reads from a vehicle type.
PLANAR_KEYS: tuple[str, ...] = ("Mc", "Jcy", "Mt", "Jty", "mw", "k1z", "c1z", "k2z", "c2z",
                                "L", "Lc", "Lt", "Rw0")

#: Degrees of freedom of the planar vehicle, in matrix order.
PLANAR_DOFS: tuple[str, ...] = ("car_body_bounce", "car_body_pitch",
                                "front_bogie_bounce", "front_bogie_pitch",
                                "rear_bogie_bounce", "rear_bogie_pitch",
                                "wheelset_1", "wheelset_2", "wheelset_3", "wheelset_4")


@dataclass(frozen=True)
class VehicleMatrices:
    """Linear model of one vehicle.

    Attributes
    ----------
    mass, damping, stiffness : ndarray, shape (n, n)
        kg (kg m2 for rotations), N s/m, N/m.
    vertical : ndarray, shape (n,)
        The DOF components of a unit *downward* rigid displacement of every body: 1 on
        the planar model's vertical DOFs (``z`` down), -1 on the spatial model's ``z``
        DOFs (``z`` up), 0 elsewhere. The gravity load in the DOF directions is
        ``g * mass @ vertical`` (:meth:`gravity_load`).
    wheelset_dofs : ndarray of int, shape (4,) or (4, 5)
        Planar model, shape (4,): index of the vertical DOF of each wheelset, front to
        rear. Spatial model, shape (4, 5): indices of ``[x, y, z, roll, yaw]`` of each
        wheelset, front to rear (the vertical DOF is column 2).
    wheel_radius : float
        Nominal rolling radius ``Rw0``, m.
    dof_names : tuple of str
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    vertical: np.ndarray
    wheelset_dofs: np.ndarray
    wheel_radius: float
    dof_names: tuple[str, ...]

    def gravity_load(self, gravity: float) -> np.ndarray:
        """Gravity load vector in N in the DOF directions, for ``gravity`` in m s-2.

        Downward positive in the planar model, negative on the ``z`` (up) DOFs of the
        spatial model; moments are zero (every body's centre of gravity is its origin).
        """
        return gravity * (self.mass @ self.vertical)


def spring_matrix(elongation: np.ndarray, coefficient: np.ndarray) -> np.ndarray:
    """Stiffness (or damping) matrix of a network of linear springs (or dampers).

    Parameters
    ----------
    elongation : ndarray, shape (n_springs, n_dofs)
        Row ``i`` maps the DOFs to the compression of spring ``i``.
    coefficient : ndarray, shape (n_springs,)
        Spring stiffness (N/m) or damping (N s/m) of each spring.

    Returns
    -------
    ndarray, shape (n_dofs, n_dofs)
        ``B.T @ diag(k) @ B``, symmetric positive semi-definite.
    """
    b = np.asarray(elongation, dtype=float)
    k = np.asarray(coefficient, dtype=float)
    if b.ndim != 2 or k.shape != (b.shape[0],):
        raise ValueError("elongation must be (n_springs, n_dofs) and coefficient (n_springs,)")
    if np.any(k < 0):
        raise ValueError("coefficient must be >= 0")
    return b.T @ (k[:, None] * b)


def _check_planar_type(vtype: Mapping[str, Any]) -> None:
    missing = [key for key in PLANAR_KEYS if key not in vtype]
    if missing:
        raise ValueError(f"lacks the keys {missing}")
    for key in ("Mc", "Jcy", "Mt", "Jty", "mw", "L", "Rw0"):
        if not float(vtype[key]) > 0:
            raise ValueError(f"{key} must be > 0, got {vtype[key]}")
    for key in ("k1z", "k2z"):
        if not float(vtype[key]) > 0:
            raise ValueError(f"{key} must be > 0 (N/m), got {vtype[key]}")
    for key in ("c1z", "c2z", "Lc", "Lt"):
        if float(vtype[key]) < 0:
            raise ValueError(f"{key} must be >= 0, got {vtype[key]}")
    if 2.0 * (float(vtype["Lc"]) + float(vtype["Lt"])) > float(vtype["L"]):
        raise ValueError("needs 2 (Lc + Lt) <= L (axles inside the vehicle)")


def planar_vehicle(vtype: Mapping[str, Any]) -> VehicleMatrices:
    """Planar (vertical) 10-DOF vehicle: body and two bogies bounce and pitch, four wheelsets.

    Each bogie carries the body through two secondary springs (one per side, ``k2z``,
    ``c2z`` each, Table 2 "per side") at ``s = +-Lc``; each wheelset carries its bogie
    through two primary springs (``k1z``, ``c1z`` each) at ``s = +-Lt`` from the bogie
    centre. The planar model lumps both sides: ``2 k2z`` per bogie, ``2 k1z`` per wheelset.

    Parameters
    ----------
    vtype : mapping
        Table-2 symbols of Yu & Mao (2017): ``Mc`` (kg), ``Jcy`` (kg m2), ``Mt``, ``Jty``,
        ``mw``, ``k1z``, ``k2z`` (N/m per side), ``c1z``, ``c2z`` (N s/m per side),
        ``L``, ``Lc``, ``Lt``, ``Rw0`` (m).

    Returns
    -------
    VehicleMatrices
        DOFs in the order of :data:`PLANAR_DOFS`; wheelsets 1-4 front to rear at
        ``s = Lc + Lt, Lc - Lt, -Lc + Lt, -Lc - Lt``.
    """
    _check_planar_type(vtype)
    lc, lt = float(vtype["Lc"]), float(vtype["Lt"])
    n = len(PLANAR_DOFS)
    rows = []
    stiff, damp = [], []
    for bogie, s_bogie in enumerate((lc, -lc)):
        body_point = np.zeros(n)
        body_point[bogie * 2 + 2] = 1.0          # bogie bounce
        body_point[0], body_point[1] = -1.0, -s_bogie
        rows.append(body_point)
        stiff.append(2.0 * float(vtype["k2z"]))
        damp.append(2.0 * float(vtype["c2z"]))
        for axle, s_axle in enumerate((lt, -lt)):
            row = np.zeros(n)
            row[6 + 2 * bogie + axle] = 1.0      # wheelset
            row[bogie * 2 + 2], row[bogie * 2 + 3] = -1.0, -s_axle
            rows.append(row)
            stiff.append(2.0 * float(vtype["k1z"]))
            damp.append(2.0 * float(vtype["c1z"]))
    b = np.array(rows)
    mass = np.diag([vtype["Mc"], vtype["Jcy"], vtype["Mt"], vtype["Jty"], vtype["Mt"],
                    vtype["Jty"], vtype["mw"], vtype["mw"], vtype["mw"], vtype["mw"]]).astype(float)
    vertical = np.array([1, 0, 1, 0, 1, 0, 1, 1, 1, 1], dtype=float)
    return VehicleMatrices(mass=mass, damping=spring_matrix(b, np.array(damp)),
                           stiffness=spring_matrix(b, np.array(stiff)), vertical=vertical,
                           wheelset_dofs=np.arange(6, 10), wheel_radius=float(vtype["Rw0"]),
                           dof_names=PLANAR_DOFS)


#: Standard gravity, m s-2 (the schema's default ``simulation.gravity``).
STANDARD_GRAVITY = 9.81

#: Table-2 symbols the spatial vehicle reads from a vehicle type.
SPATIAL_KEYS: tuple[str, ...] = ("Mc", "Jcx", "Jcy", "Jcz", "Mt", "Jtx", "Jty", "Jtz",
                                 "mw", "Jwx", "Jwz",
                                 "k1x", "k1y", "k1z", "k2x", "k2y", "k2z",
                                 "c1x", "c1y", "c1z", "c2x", "c2y", "c2z",
                                 "L", "Lc", "Lt", "b1", "b2", "b3", "b4", "h1", "h2", "h3",
                                 "Rw0")

#: DOF components of a car body or bogie (6) and of a wheelset (5, no spin), in order.
BODY_COMPONENTS: tuple[str, ...] = ("x", "y", "z", "roll", "yaw", "pitch")
WHEELSET_COMPONENTS: tuple[str, ...] = ("x", "y", "z", "roll", "yaw")

#: Degrees of freedom of the spatial vehicle, in matrix order (38).
SPATIAL_DOFS: tuple[str, ...] = (
    tuple(f"{body}_{c}" for body in ("car_body", "front_bogie", "rear_bogie")
          for c in BODY_COMPONENTS)
    + tuple(f"wheelset_{k}_{c}" for k in range(1, 5) for c in WHEELSET_COMPONENTS))

#: First DOF of the car body, front and rear bogie, wheelsets 1-4 (spatial model).
SPATIAL_BODY_START: dict[str, int] = {"car_body": 0, "front_bogie": 6, "rear_bogie": 12,
                                      "wheelset_1": 18, "wheelset_2": 23,
                                      "wheelset_3": 28, "wheelset_4": 33}


def point_displacement_matrix(offset: ArrayLike, n_components: int = 6) -> np.ndarray:
    """Small-rotation displacement of a point fixed to a rigid body, as a matrix.

    The point at ``offset`` ``r`` from the body's centre moves by ``u + theta x r``,
    with ``theta = (roll, pitch, yaw)`` about ``(x, y, z)``.

    Parameters
    ----------
    offset : array_like, shape (3,)
        ``(rx, ry, rz)`` of the point from the body's centre, m (``x`` forward, ``y``
        left, ``z`` up).
    n_components : {6, 5}
        6: a car body or bogie, DOFs :data:`BODY_COMPONENTS` ``[x, y, z, roll, yaw,
        pitch]``; 5: a wheelset, DOFs :data:`WHEELSET_COMPONENTS` ``[x, y, z, roll,
        yaw]`` (no spin/pitch DOF).

    Returns
    -------
    ndarray, shape (3, n_components)
        Maps the body's DOFs (m, rad) to the point's ``(x, y, z)`` displacement, m.
    """
    rx, ry, rz = (float(c) for c in offset)
    if n_components not in (5, 6):
        raise ValueError(f"n_components must be 6 (body) or 5 (wheelset), got {n_components}")
    p = np.zeros((3, n_components))
    p[:, :3] = np.eye(3)
    p[:, 3] = (0.0, -rz, ry)          # e_x x r: roll
    p[:, 4] = (-ry, rx, 0.0)          # e_z x r: yaw
    if n_components == 6:
        p[:, 5] = (rz, 0.0, -rx)      # e_y x r: pitch
    return p


def _spring_row(n_dofs: int, body_a: str, r_a: tuple[float, float, float], body_b: str,
                r_b: tuple[float, float, float], direction: tuple[float, float, float]
                ) -> np.ndarray:
    """Elongation row ``d . [(uB + thB x rB) - (uA + thA x rA)]`` of one spring, m per DOF."""
    d = np.asarray(direction, dtype=float)
    row = np.zeros(n_dofs)
    for body, r, sign in ((body_a, r_a, -1.0), (body_b, r_b, 1.0)):
        nc = 5 if body.startswith("wheelset") else 6
        start = SPATIAL_BODY_START[body]
        row[start:start + nc] += sign * (d @ point_displacement_matrix(r, nc))
    return row


def _check_spatial_type(vtype: Mapping[str, Any]) -> None:
    missing = [key for key in SPATIAL_KEYS if key not in vtype]
    if missing:
        raise ValueError(f"lacks the keys {missing}")
    for key in ("Mc", "Mt", "mw"):
        if not float(vtype[key]) > 0:
            raise ValueError(f"{key} must be > 0 (kg), got {vtype[key]}")
    for key in ("Jcx", "Jcy", "Jcz", "Jtx", "Jty", "Jtz", "Jwx", "Jwz"):
        if not float(vtype[key]) > 0:
            raise ValueError(f"{key} must be > 0 (kg m2), got {vtype[key]}")
    for key in ("k1x", "k1y", "k1z", "k2x", "k2y", "k2z"):
        if not float(vtype[key]) > 0:
            raise ValueError(f"{key} must be > 0 (N/m), got {vtype[key]}")
    for key in ("c1x", "c1y", "c1z", "c2x", "c2y", "c2z"):
        if not float(vtype[key]) >= 0:
            raise ValueError(f"{key} must be >= 0 (N s/m), got {vtype[key]}")
    for key in ("L", "Rw0", "b1", "b2", "b3", "b4"):
        if not float(vtype[key]) > 0:
            raise ValueError(f"{key} must be > 0 (m), got {vtype[key]}")
    for key in ("Lc", "Lt"):
        if not float(vtype[key]) >= 0:
            raise ValueError(f"{key} must be >= 0 (m), got {vtype[key]}")
    for key in ("h1", "h2", "h3"):
        if not math.isfinite(float(vtype[key])):
            raise ValueError(f"{key} must be a finite height (m, any sign), "
                             f"got {vtype[key]}")
    if 2.0 * (float(vtype["Lc"]) + float(vtype["Lt"])) > float(vtype["L"]):
        raise ValueError("needs 2 (Lc + Lt) <= L (axles inside the vehicle)")


def wheelset_positions(vtype: Mapping[str, Any]) -> np.ndarray:
    """Longitudinal positions of the wheelsets from the car-body centre, m.

    Parameters
    ----------
    vtype : mapping
        Reads ``Lc`` and ``Lt`` (m, Table 2 of Yu & Mao 2017).

    Returns
    -------
    ndarray, shape (4,)
        Wheelsets 1-4 front to rear, forward positive: ``Lc + Lt, Lc - Lt, -Lc + Lt,
        -Lc - Lt`` (the order of both models' wheelset DOFs).
    """
    lc, lt = float(vtype["Lc"]), float(vtype["Lt"])
    return np.array([lc + lt, lc - lt, -lc + lt, -lc - lt])


#: One spring of the spatial vehicle: the bodies it joins, its attachment points on them
#: from their centres (m) and its direction.
Attachment = tuple[str, tuple[float, float, float], str, tuple[float, float, float],
                   tuple[float, float, float]]


def _spatial_springs(vtype: Mapping[str, Any]
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[Attachment]]:
    """Elongation rows, stiffnesses, dampings and attachments of the 36 springs of the
    spatial vehicle."""
    v = {key: float(vtype[key]) for key in SPATIAL_KEYS}
    n = len(SPATIAL_DOFS)
    ex, ey, ez = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    rows: list[np.ndarray] = []
    stiff: list[float] = []
    damp: list[float] = []
    attachments: list[Attachment] = []

    def add(body_a: str, r_a: tuple[float, float, float], body_b: str,
            r_b: tuple[float, float, float], d: tuple[float, float, float],
            k: float, c: float) -> None:
        rows.append(_spring_row(n, body_a, r_a, body_b, r_b, d))
        stiff.append(k)
        damp.append(c)
        attachments.append((body_a, r_a, body_b, r_b, d))

    for j, (bogie, x_bogie) in enumerate((("front_bogie", v["Lc"]), ("rear_bogie", -v["Lc"]))):
        for side in (1.0, -1.0):
            # secondary: h1 below the car-body CG, h2 above the bogie CG; one per side
            for b, d, k, c in ((v["b1"], ez, v["k2z"], v["c2z"]),
                               (v["b3"], ex, v["k2x"], v["c2x"]),
                               (v["b3"], ey, v["k2y"], v["c2y"])):
                add("car_body", (x_bogie, side * b, -v["h1"]),
                    bogie, (0.0, side * b, v["h2"]), d, k, c)
        for a, x_axle in enumerate((v["Lt"], -v["Lt"])):
            wheelset = f"wheelset_{2 * j + a + 1}"
            for side in (1.0, -1.0):
                # primary: h3 below the bogie CG, at the wheelset's centre height; one
                # per side and axle box
                for b, d, k, c in ((v["b2"], ez, v["k1z"], v["c1z"]),
                                   (v["b4"], ex, v["k1x"], v["c1x"]),
                                   (v["b4"], ey, v["k1y"], v["c1y"])):
                    add(bogie, (x_axle, side * b, -v["h3"]),
                        wheelset, (0.0, side * b, 0.0), d, k, c)
    return np.array(rows), np.array(stiff), np.array(damp), attachments


def _rotation_dofs(body: str) -> list[int | None]:
    """Matrix indices of a body's rotations about ``x, y, z`` (roll, pitch, yaw); None
    for a wheelset's pitch, which is no DOF."""
    start = SPATIAL_BODY_START[body]
    if body.startswith("wheelset"):
        return [start + 3, None, start + 4]
    return [start + 3, start + 5, start + 4]


def gravity_stiffness(attachments: list[Attachment], preloads: np.ndarray,
                      n_dofs: int) -> np.ndarray:
    """Gravitational (P-delta) stiffness of the spatial vehicle's bodies, N m/rad.

    Derivation. A spring of stiffness ``k`` along ``d`` joins point ``r_A`` of body A to
    ``r_B`` of body B (from their centres of gravity). To second order in the small
    rotations ``theta`` a point of a body moves by ``u + theta x r + theta x (theta x
    r) / 2``, so the spring's elongation ``e = e1 + e2`` has, beyond the linear
    :func:`_spring_row`, the part ``e2 = (theta_B^T H(r_B) theta_B - theta_A^T H(r_A)
    theta_A) / 2`` with ``H(r) = (d r^T + r d^T) / 2 - (d . r) I``. Its energy ``k (e1 +
    e2)^2 / 2`` about the static state, where the spring carries ``P = k e1_static``
    (its share of the weight above it), gains ``P e2``; gravity itself, acting at each
    centre of gravity, does no second-order work (the centres' translations are DOFs).
    Hence ``K_g = P (H(r_B) - H(r_A))`` on the two bodies' rotations, summed over the
    springs. For a vertical spring (``d = e_z``) ``H`` has ``-r_z`` on roll and pitch:
    a car body on secondary springs ``h1`` below its centre of gravity gets ``-M_c g
    h1`` in roll and pitch, a bogie ``-(M_c g / 2) h2`` from the body resting on it
    ``h2`` above and ``-(M_c / 2 + M_t) g h3`` from its primary springs ``h3`` below
    (positive where ``h3 < 0``): the sway modes' classical ``-m g h`` (e.g. Garg &
    Dukkipati 1984, Sec. 5.3; Iwnicki 2006, ch. 7). The ``r_x`` and ``r_y`` terms couple
    roll and pitch to yaw; they cancel between a symmetric vehicle's springs. The
    wheelsets' own gravitational terms come from the contact (the wheel/rail normal
    forces), not from here.

    Parameters
    ----------
    attachments : list
        The springs of :func:`_spatial_springs`.
    preloads : ndarray, shape (n_springs,)
        Each spring's static force ``P = k e1_static``, N (compression positive).
    n_dofs : int

    Returns
    -------
    ndarray, shape (n_dofs, n_dofs)
        Symmetric; zero where every preload is.
    """
    out = np.zeros((n_dofs, n_dofs))
    for (body_a, r_a, body_b, r_b, d), force in zip(attachments, preloads, strict=True):
        for body, r, sign in ((body_a, r_a, -1.0), (body_b, r_b, 1.0)):
            dv, rv = np.asarray(d, dtype=float), np.asarray(r, dtype=float)
            h = 0.5 * (np.outer(dv, rv) + np.outer(rv, dv)) - (dv @ rv) * np.eye(3)
            dofs = _rotation_dofs(body)
            for i, di in enumerate(dofs):
                for j, dj in enumerate(dofs):
                    if di is not None and dj is not None:
                        out[di, dj] += sign * force * h[i, j]
    return out


def _held_static(stiffness: np.ndarray, load: np.ndarray, held: np.ndarray) -> np.ndarray:
    """Static displacement (m, rad) under ``load`` (N) with the DOFs ``held`` fixed at 0."""
    z = np.zeros(load.shape[0])
    free = np.setdiff1d(np.arange(load.shape[0]), held)
    z[free] = np.linalg.solve(stiffness[np.ix_(free, free)], load[free])
    return z


def spatial_vehicle(vtype: Mapping[str, Any], gravity: float = STANDARD_GRAVITY
                    ) -> VehicleMatrices:
    """Spatial 38-DOF vehicle of Yu & Mao (2017), Sec. 2.2, Fig. 6, Appendix A.

    One car body and two bogies with 6 DOFs each, four wheelsets with 5 (no spin).
    Frame and signs: see the module docstring (``x`` forward, ``y`` left, ``z`` up;
    displacements from the unloaded vehicle). Suspension, every element *per side*
    (Table 2): each bogie carries the body through one secondary spring-damper per side
    and direction, at ``x = +-Lc`` from the body centre, ``h1`` below the car-body CG and
    ``h2`` above the bogie CG, vertical at ``y = +-b1``, longitudinal and lateral at
    ``+-b3``; each axle box carries the bogie through one primary spring-damper per
    direction, at ``x = +-Lt`` from the bogie centre and ``h3`` below the bogie CG (the
    wheelset's centre height; ``h3 < 0``: bogie CG below the axle), vertical at
    ``y = +-b2``, longitudinal and lateral at ``+-b4``. Each element is a linear spring
    between its two attachment points along ``x``, ``y`` or ``z``
    (:func:`point_displacement_matrix`, :func:`spring_matrix`); this reproduces the
    terms of Appendix A (e.g. the bogie's lateral-roll term ``2 (2 h3 k1y - h2 k2y)``).
    Damping is the same network with ``c`` in place of ``k`` (Appendix A). The stiffness
    adds the gravitational stiffness of the bodies whose centres of gravity lie above
    (or below) their suspensions (:func:`gravity_stiffness`: ``-m g h`` in roll and
    pitch), which Appendix A lacks.

    Parameters
    ----------
    vtype : mapping
        Table-2 symbols (:data:`SPATIAL_KEYS`): masses ``Mc``, ``Mt``, ``mw`` (kg);
        inertias ``Jcx, Jcy, Jcz, Jtx, Jty, Jtz, Jwx, Jwz`` (kg m2; ``x`` roll, ``y``
        pitch, ``z`` yaw); stiffnesses ``k1x .. k2z`` (N/m per side, > 0); dampings
        ``c1x .. c2z`` (N s/m per side, >= 0); ``L, Lc, Lt, b1 .. b4, Rw0`` (m);
        heights ``h1, h2, h3`` (m, any sign).
    gravity : float
        m s-2 (>= 0; 0: the spring network alone, Appendix A).

    Returns
    -------
    VehicleMatrices
        DOFs in the order of :data:`SPATIAL_DOFS`: car body ``[x, y, z, roll, yaw,
        pitch]`` 0-5, front bogie (``x = +Lc``) 6-11, rear bogie (``x = -Lc``) 12-17,
        wheelsets 1-4 front to rear (at :func:`wheelset_positions`) ``[x, y, z, roll,
        yaw]`` at ``18 + 5 k .. 22 + 5 k``. ``mass = diag(Mc, Mc, Mc, Jcx, Jcz, Jcy, Mt,
        ..., mw, mw, mw, Jwx, Jwz, ...)``; ``vertical`` is -1 on the ``z`` DOFs;
        ``wheelset_dofs`` has shape (4, 5).

    Raises
    ------
    ValueError
        A key is missing or out of its range (the message names both).
    """
    _check_spatial_type(vtype)
    if not gravity >= 0:
        raise ValueError(f"gravity must be >= 0 (m s-2), got {gravity}")
    b, stiff, damp, attachments = _spatial_springs(vtype)
    body = [vtype["Mc"]] * 3 + [vtype["Jcx"], vtype["Jcz"], vtype["Jcy"]]
    bogie = [vtype["Mt"]] * 3 + [vtype["Jtx"], vtype["Jtz"], vtype["Jty"]]
    wheelset = [vtype["mw"]] * 3 + [vtype["Jwx"], vtype["Jwz"]]
    mass = np.diag(np.array(body + bogie + bogie + wheelset * 4, dtype=float))
    vertical = np.array([-1.0 if name.endswith("_z") else 0.0 for name in SPATIAL_DOFS])
    wheelset_dofs = (SPATIAL_BODY_START["wheelset_1"]
                     + 5 * np.arange(4)[:, None] + np.arange(5)[None, :])
    stiffness = spring_matrix(b, stiff)
    if gravity > 0:
        z = _held_static(stiffness, gravity * (mass @ vertical), wheelset_dofs.ravel())
        stiffness = stiffness + gravity_stiffness(attachments, stiff * (b @ z), mass.shape[0])
    return VehicleMatrices(mass=mass, damping=spring_matrix(b, damp),
                           stiffness=stiffness, vertical=vertical,
                           wheelset_dofs=wheelset_dofs, wheel_radius=float(vtype["Rw0"]),
                           dof_names=SPATIAL_DOFS)

#: Vehicle model builders by ``simulation.model``.
VEHICLE_MODELS: dict[str, Callable[[Mapping[str, Any]], VehicleMatrices]] = {
    "planar": planar_vehicle,
    "spatial": spatial_vehicle,
}


def train_vehicles(config: Mapping[str, Any]) -> list[VehicleMatrices]:
    """Matrices of every vehicle of ``train.composition``, front to rear.

    Parameters
    ----------
    config : mapping
        The whole configuration; reads ``simulation.model``, ``simulation.gravity`` (the
        spatial vehicles' gravitational stiffness), ``train.composition`` and
        ``train.vehicle_types``.
    """
    model = config["simulation"]["model"]
    if model not in VEHICLE_MODELS:
        raise ValueError(f"simulation.model must be one of {sorted(VEHICLE_MODELS)}, got {model!r}")
    types = config["train"]["vehicle_types"]
    composition = config["train"]["composition"]
    if len(composition) == 0:
        raise ValueError("train.composition must name at least one vehicle type")
    unknown = sorted({name for name in composition if name not in types})
    if unknown:
        raise ValueError(f"train.composition names unknown vehicle types {unknown}")
    gravity = float(config["simulation"]["gravity"])
    built = {name: _vehicle(name, types[name], model, gravity)
             for name in sorted(set(composition))}
    return [built[name] for name in composition]


def _vehicle(name: str, vtype: Mapping[str, Any], model: str, gravity: float
             ) -> VehicleMatrices:
    """The vehicle type ``name`` built for ``model``; a ValueError names its config key."""
    try:
        if model == "spatial":
            return spatial_vehicle(vtype, gravity)
        return VEHICLE_MODELS[model](vtype)
    except ValueError as err:
        raise ValueError(f"train.vehicle_types.{name}: {err}") from None


def static_wheelset_loads(vehicle: VehicleMatrices, gravity: float) -> np.ndarray:
    """Static load of each wheelset on the track (N, positive pressing down).

    Solves the vehicle's equilibrium under gravity with *all* wheelset DOFs held fixed
    (planar: the vertical DOF; spatial: ``x, y, z, roll, yaw``) and returns the force
    each wheelset passes to its supports, projected on the downward direction
    (:attr:`VehicleMatrices.vertical`): the planar vertical reaction, the spatial ``z``
    reaction. The vehicle on its wheelsets is statically determinate in the vertical
    direction, so the result does not depend on the wheelsets' settlement.

    Parameters
    ----------
    vehicle : VehicleMatrices
        A planar (``wheelset_dofs`` shape (4,)) or spatial (shape (4, 5)) vehicle.
    gravity : float
        Gravitational acceleration, m s-2.

    Returns
    -------
    ndarray, shape (4,)
        Wheelsets front to rear.
    """
    w = np.asarray(vehicle.wheelset_dofs)
    held = w.reshape(-1)
    load = vehicle.gravity_load(gravity)
    k = vehicle.stiffness
    z = _held_static(k, load, held)
    free = np.setdiff1d(np.arange(load.shape[0]), held)
    # force of the vehicle on the held DOFs, in the DOF directions
    passed = (load[held] - k[np.ix_(held, free)] @ z[free]).reshape(w.shape)
    if w.ndim == 1:
        return passed * vehicle.vertical[w]
    return passed[:, 2] * vehicle.vertical[w[:, 2]]
