"""The taxel sensor model as MJCF generated from code (thesis §6.2.2, Fig. 6.2b).

A fingertip pad carries a sheet of 12 × 6 taxels on a curved fixture (a cylinder of radius
`radius`, rows along the curve, columns along its axis). Each taxel is a small box body on a slide
joint along the pad's outward normal (mass m, spring k, damper c); under it, at a distance `gap`,
sits its rigid base. Pressing the taxel closes the gap and the touch sensor on the taxel's lower
face reads the normal force of the taxel–base contact.

Two MuJoCo details decide whether this works at all:
* the base is a geom of the pad body, the taxel's parent, and MuJoCo drops parent–child contacts
  by default, so the model sets `filterparent="disable"`; contype/conaffinity bits keep taxels
  from touching each other or their neighbours' bases;
* MuJoCo's contact stiffness is an acceleration (solref time constant), so the force a base
  contact produces scales with the taxel's mass: the base contact's time constant `tc` is one of
  the identified parameters next to m, k, c and gap.

Two scenes are built from the same taxel unit: `pad_xml` (the whole sheet, four mocap indenters)
and `cells_xml` (n independent taxels side by side, each under its own small mocap sphere), so one
`mujoco.rollout` call identifies many taxels × a CMA-ES population at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ROWS, COLS = 12, 6
N_TAXELS = ROWS * COLS
PARAMS = ("mass", "stiffness", "damping", "gap", "tc")  # per-taxel dynamics, in this order
READOUT = ("saturation",)  # per-taxel read-out, applied to the touch force after the simulation
UNITS = {"mass": "kg", "stiffness": "N/m", "damping": "N·s/m", "gap": "m", "tc": "s", "saturation": "N"}
INDENTERS = ("small_sphere", "large_sphere", "flat_head", "cross")
PARK = 0.05  # m above the pad: where unused indenters wait


@dataclass(frozen=True)
class Geometry:
    """Pad and taxel dimensions [m] and the simulation settings shared by every scene."""

    pitch_row: float = 2.5e-3  # arc length between rows
    pitch_col: float = 2.5e-3
    radius: float = 15e-3  # fixture curvature (rows lie on the arc)
    half: float = 0.9e-3  # taxel half width
    half_height: float = 0.4e-3
    timestep: float = 2.5e-4  # 4 kHz: MuJoCo needs a contact time constant >= 2 timesteps
    indenter_solref: tuple[float, float] = (5e-4, 1.0)  # indenter on taxel: stiff against the base

    def __post_init__(self):
        if self.half >= min(self.pitch_row, self.pitch_col) / 2:
            raise ValueError(f"taxel half width {self.half} m must be below half the pitch")


@dataclass(frozen=True)
class Dynamics:
    """Per-taxel parameters as (N_TAXELS,) arrays (or scalars, broadcast)."""

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gap: np.ndarray
    tc: np.ndarray

    @classmethod
    def from_matrix(cls, x: np.ndarray) -> "Dynamics":
        x = np.asarray(x, dtype=float)
        return cls(*(x[..., i] for i in range(len(PARAMS))))

    def matrix(self, n: int) -> np.ndarray:
        """(n, 5) in PARAMS order."""
        return np.stack([np.broadcast_to(np.asarray(getattr(self, p), float), (n,)) for p in PARAMS], axis=1)


NOMINAL = Dynamics(mass=np.float64(2e-3), stiffness=np.float64(150.0), damping=np.float64(0.5),
                   gap=np.float64(3e-4), tc=np.float64(3e-3))


def saturating(force: np.ndarray, saturation) -> np.ndarray:
    """Piezoresistive read-out up to its gain: F_s (1 - exp(-F / F_s)); linear (= F) for F << F_s.
    A taxel's resistance falls with force until the sheet's conduction paths are all closed."""
    fs = np.asarray(saturation, dtype=float)
    return fs * -np.expm1(-np.maximum(force, 0.0) / fs)


# ---- geometry of the sheet -------------------------------------------------------------------
def grid_uv(geo: Geometry = Geometry()) -> np.ndarray:
    """Nominal sheet coordinates (N_TAXELS, 2): u = arc length along the rows, v = along the axis,
    centred on the pad; taxel index = row * COLS + col."""
    r, c = np.meshgrid(np.arange(ROWS), np.arange(COLS), indexing="ij")
    u = (r - (ROWS - 1) / 2) * geo.pitch_row
    v = (c - (COLS - 1) / 2) * geo.pitch_col
    return np.stack([u.ravel(), v.ravel()], axis=1)


def surface_pose(uv: np.ndarray, geo: Geometry = Geometry()) -> tuple[np.ndarray, np.ndarray]:
    """Pad-frame positions (n, 3) of sheet points uv (n, 2) and their outward normals (n, 3).

    The fixture is a cylinder about the pad's y axis; its crown (u = 0) is at the origin, normal +z.
    """
    phi = np.asarray(uv)[:, 0] / geo.radius
    pos = np.stack([geo.radius * np.sin(phi), np.asarray(uv)[:, 1], geo.radius * (np.cos(phi) - 1)], axis=1)
    normal = np.stack([np.sin(phi), np.zeros_like(phi), np.cos(phi)], axis=1)
    return pos, normal


def surface_uv(pos: np.ndarray, geo: Geometry = Geometry()) -> np.ndarray:
    """Inverse of surface_pose: sheet coordinates of pad-frame points (projected on the cylinder)."""
    pos = np.asarray(pos, dtype=float)
    phi = np.arctan2(pos[:, 0], pos[:, 2] + geo.radius)
    return np.stack([phi * geo.radius, pos[:, 1]], axis=1)


def _quat_y(angle: np.ndarray) -> np.ndarray:
    """Quaternions (w, x, y, z) of rotations about y (a unit frame whose z is the normal)."""
    return np.stack([np.cos(angle / 2), 0 * angle, np.sin(angle / 2), 0 * angle], axis=1)


# ---- MJCF ------------------------------------------------------------------------------------
def _f(x) -> str:
    return " ".join(f"{float(v):.9g}" for v in np.atleast_1d(x))


def _unit(i: int, pos, quat, d: np.ndarray, geo: Geometry) -> tuple[str, str]:
    """MJCF of taxel i: (its base geom in the parent body, its taxel body) in a frame whose origin
    is the taxel's resting top face and whose z is the outward normal. d = (m, k, c, gap, tc)."""
    m, k, c, gap, tc = d
    h, hh = geo.half, geo.half_height
    base_z = -2 * hh - gap - hh
    frame = f'pos="{_f(pos)}" quat="{_f(quat)}"'
    base = (f'<frame {frame}><geom name="base{i}" class="base" pos="0 0 {base_z:.9g}" '
            f'size="{h:.9g} {h:.9g} {hh:.9g}" solref="{tc:.9g} 1"/></frame>')
    body = (f'<frame {frame}><body name="taxel{i}" pos="0 0 {-hh:.9g}">'
            f'<joint name="slide{i}" type="slide" axis="0 0 1" stiffness="{k:.9g}" damping="{c:.9g}"/>'
            f'<geom name="taxel{i}" class="taxel" size="{h:.9g} {h:.9g} {hh:.9g}" mass="{m:.9g}"/>'
            f'<site name="touch{i}" type="box" pos="0 0 {-hh:.9g}" size="{1.2 * h:.9g} {1.2 * h:.9g} {0.5 * hh:.9g}"/>'
            f'</body></frame>')
    return base, body


def _indenter(name: str, kind: str, pos) -> str:
    """A mocap indenter whose tip is at the body origin (pointing down -z)."""
    geoms = {
        "small_sphere": '<geom class="indenter" type="sphere" size="1e-3" pos="0 0 1e-3"/>',
        "large_sphere": '<geom class="indenter" type="sphere" size="4e-3" pos="0 0 4e-3"/>',
        "flat_head": '<geom class="indenter" type="cylinder" size="2.5e-3 3e-3" pos="0 0 3e-3"/>',
        "cross": ('<geom class="indenter" type="box" size="4.5e-3 0.6e-3 3e-3" pos="0 0 3e-3"/>'
                  '<geom class="indenter" type="box" size="0.6e-3 4.5e-3 3e-3" pos="0 0 3e-3"/>'),
    }
    if kind not in geoms:
        raise ValueError(f"unknown indenter {kind!r}; expected one of {', '.join(INDENTERS)}")
    return f'<body name="{name}" mocap="true" pos="{_f(pos)}">{geoms[kind]}</body>'


def _model(name: str, units: list[tuple[str, str]], indenters: list[str], geo: Geometry, mounted: bool = False,
           filterparent: bool = False) -> str:
    bases = "".join(b for b, _ in units)
    # On a hand the pad is a finger link that moves: then the base geoms belong to a moving parent
    # of the taxels, and only filterparent="disable" lets the taxels touch them. A pad welded to the
    # world is exempt from the parent filter either way.
    mount = '<joint name="mount" type="slide" axis="1 0 0"/><inertial pos="0 0 -0.005" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>' \
        if mounted else ""
    flag = "" if filterparent else '<flag filterparent="disable"/>'
    bodies = "".join(t for _, t in units)
    sensors = "".join(f'<touch name="taxel{i + 1}" site="touch{i}"/>' for i in range(len(units)))
    # contype/conaffinity: taxel (2/1) meets base (1/0) and indenter (1/2), never another taxel.
    return f"""<mujoco model="{name}">
  <option timestep="{geo.timestep:.9g}" gravity="0 0 0" integrator="implicitfast" cone="elliptic">{flag}</option>
  <default>
    <default class="taxel"><geom type="box" contype="2" conaffinity="1" friction="0.5 0.005 0.0001"/></default>
    <default class="base"><geom type="box" contype="1" conaffinity="0"/></default>
    <default class="indenter"><geom contype="1" conaffinity="2" solref="{_f(geo.indenter_solref)}" mass="0.01"/></default>
  </default>
  <worldbody>
    <body name="pad">{mount}{bases}{bodies}</body>
    {''.join(indenters)}
  </worldbody>
  <sensor>{sensors}</sensor>
</mujoco>"""


def pad_xml(dyn: Dynamics = NOMINAL, uv: np.ndarray | None = None, geo: Geometry = Geometry()) -> str:
    """The whole sheet at sheet coordinates uv (default: the nominal grid) with per-taxel dynamics
    and one mocap indenter of each kind (order INDENTERS), parked above the pad."""
    uv = grid_uv(geo) if uv is None else np.asarray(uv, dtype=float)
    pos, normal = surface_pose(uv, geo)
    quat = _quat_y(np.arctan2(normal[:, 0], normal[:, 2]))
    d = dyn.matrix(len(uv))
    units = [_unit(i, pos[i], quat[i], d[i], geo) for i in range(len(uv))]
    inds = [_indenter(f"indenter_{k}", k, [0, 0, PARK + 0.02 * j]) for j, k in enumerate(INDENTERS)]
    return _model("tactile_pad", units, inds, geo)


CELL_SPACING = 0.02  # m between independent cells: far enough that no indenter reaches a neighbour


def cell_origins(n: int) -> np.ndarray:
    return np.stack([np.arange(n) * CELL_SPACING, np.zeros(n), np.zeros(n)], axis=1)


def cells_xml(n: int, dyn: Dynamics = NOMINAL, geo: Geometry = Geometry(), mounted: bool = False,
              filterparent: bool = False) -> str:
    """n independent flat taxel cells, each under its own small-sphere mocap indenter (mounted:
    on a moving link like a finger's; filterparent: MuJoCo's default parent filter, for tests)."""
    org = cell_origins(n)
    quat = np.tile([1.0, 0, 0, 0], (n, 1))
    d = dyn.matrix(n)
    units = [_unit(i, org[i], quat[i], d[i], geo) for i in range(n)]
    inds = [_indenter(f"indenter{i}", "small_sphere", org[i] + [0, 0, PARK]) for i in range(n)]
    return _model("taxel_cells", units, inds, geo, mounted, filterparent)


# ---- per-model parameter writes (a CMA-ES population shares one structure) ---------------------
@dataclass
class Fields:
    """Indices of the MjModel fields that hold each taxel's dynamics."""

    body: np.ndarray
    dof: np.ndarray
    jnt: np.ndarray
    base_geom: np.ndarray
    taxel_geom: np.ndarray
    base_pos0: np.ndarray  # base geom positions at the scene's own gaps
    gap0: np.ndarray

    @classmethod
    def of(cls, model, n: int, gap0) -> "Fields":
        import mujoco

        def ids(kind, fmt):
            return np.array([mujoco.mj_name2id(model, kind, fmt.format(i)) for i in range(n)])

        jnt = ids(mujoco.mjtObj.mjOBJ_JOINT, "slide{}")
        base = ids(mujoco.mjtObj.mjOBJ_GEOM, "base{}")
        return cls(body=ids(mujoco.mjtObj.mjOBJ_BODY, "taxel{}"), dof=model.jnt_dofadr[jnt], jnt=jnt,
                   base_geom=base, taxel_geom=ids(mujoco.mjtObj.mjOBJ_GEOM, "taxel{}"),
                   base_pos0=model.geom_pos[base].copy(), gap0=np.broadcast_to(np.asarray(gap0, float), (n,)).copy())


def write_dynamics(model, f: Fields, d: np.ndarray) -> None:
    """Write per-taxel dynamics d (n, 5) into `model` in place (a copy per population member).

    The gap moves the base along the unit's normal; the base geoms sit in unit frames whose
    z is the normal, which MJCF compiled into the pad frame, so the shift is along that normal.
    """
    import mujoco

    m, k, c, gap, tc = (d[:, i] for i in range(len(PARAMS)))
    scale = m / model.body_mass[f.body]
    model.body_inertia[f.body] *= scale[:, None]
    model.body_mass[f.body] = m
    model.jnt_stiffness[f.jnt] = k
    model.dof_damping[f.dof] = c
    model.geom_solref[f.base_geom, 0] = tc
    # Base displacement along its normal: the geom's z axis in the pad frame (its quat).
    normal = np.array([_rot_z(model.geom_quat[g]) for g in f.base_geom])
    model.geom_pos[f.base_geom] = f.base_pos0 - normal * (gap - f.gap0)[:, None]
    mujoco.mj_setConst(model, mujoco.MjData(model))


def _rot_z(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
