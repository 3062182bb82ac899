"""One simulated bedding scene: a bed, a capsulized person, a settled blanket.

``Scene.apply`` executes a pick-and-place on the blanket. By default it runs in a forked
child process that holds a bit-exact copy of the world, so a scene can be asked any number
of actions and each outcome is the one a freshly settled scene would give (pybullet's
saveState/restoreState do not restore soft bodies; a fork does). ``fork=False`` applies the
action to this world itself, so actions can follow one another on the same blanket;
``run_forked`` runs any such sequence in a child and leaves this world as it was.

What the planner sees of the blanket is ``Scene.surface``: fixed points on the mesh's
triangles (``robe.geometry.blanket``), the same points in every state of the cloth.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robe.files import write_text
from robe.geometry.bed import BED_THICKNESS, BED_X, BED_Y, BED_Z, check_action
from robe.geometry.blanket import SurfaceSamples, grasp_point, grid_faces, grid_surface
from robe.sim._pybullet import BulletClient, pb, quiet_stdout
from robe.sim.human import Capsule, Person
from robe.sim.placement import BlanketPlacement
from robe.sim.settings import SimSettings


class SimulationError(RuntimeError):
    """The simulation could not produce a result."""


class ClothExplodedError(SimulationError):
    """The cloth went numerically unstable (NaN, runaway speed, or flew off the world)."""


@dataclass(frozen=True)
class Outcome:
    """Result of one pick-and-place: the final mesh vertices and what happened.

    ``grasp_point`` is the 3D cloth point the gripper took (None when the grasp missed)."""

    cloth: np.ndarray
    grasp_valid: bool
    action: np.ndarray
    grasp_point: np.ndarray | None = None
    steps: int = 0
    settled: bool = True
    info: dict = field(default_factory=dict)


def _grid_obj(nx: int, ny: int, width: float, length: float) -> Path:
    """Write (once per process and size) a triangulated nx x ny grid in the xy plane."""
    path = Path(tempfile.gettempdir()) / f"robe-grid-{os.getpid()}-{nx}x{ny}-{width}x{length}.obj"
    if path.exists():
        return path
    xs = np.linspace(-width / 2, width / 2, nx)
    ys = np.linspace(-length / 2, length / 2, ny)
    gx, gy = np.meshgrid(xs, ys)  # row j = one y, vertices indexed j * nx + i
    lines = [f"v {x:.6f} {y:.6f} 0" for x, y in zip(gx.ravel(), gy.ravel(), strict=True)]
    lines += [
        f"vt {u:.6f} {v:.6f}"
        for u, v in zip(
            (gx.ravel() + width / 2) / width, (gy.ravel() + length / 2) / length, strict=True
        )
    ]
    lines.append("vn 0 0 1")
    for tri in grid_faces(nx, ny) + 1:  # obj indices are 1-based
        lines.append(" ".join(["f"] + [f"{k}/{k}/1" for k in tri]))
    write_text(path, "\n".join(lines) + "\n")  # atomic: no reader sees half a mesh
    return path


class Scene:
    """A settled bedding scene. Build with ``robe.sim.make_scene``."""

    def __init__(
        self,
        person: Person,
        placement: BlanketPlacement,
        settings: SimSettings,
        *,
        distribution: str = "custom",
        seed: int | None = None,
        cloth: np.ndarray | None = None,
    ) -> None:
        """Build the world and settle the dropped blanket; with ``cloth`` (the (N, 3) vertices
        of a settled scene, ``Scene.cloth``), put the blanket there at rest instead of
        settling it (``_restore``)."""
        self.person = person
        self.placement = placement
        self.settings = settings
        self.distribution = distribution
        self.seed = seed
        self._client: BulletClient | None = None
        self._samples = grid_surface(
            settings.cloth_nx,
            settings.cloth_ny,
            settings.cloth_width,
            settings.cloth_length,
            settings.surface_spacing,
        )
        t0 = time.perf_counter()
        self._build()
        if cloth is None:
            self.settle_steps, self.settled = self._settle(
                settings.settle_min_s, settings.settle_max_s
            )
        else:
            self._restore(cloth)
            self.settle_steps, self.settled = 0, True
        self._cloth = self._read_cloth()
        self.build_seconds = time.perf_counter() - t0

    # -- public view -------------------------------------------------------------------
    @property
    def cloth(self) -> np.ndarray:
        """The blanket's mesh: (N, 3) vertex positions in the bed frame, metres (settled, or
        after the in-place actions applied so far)."""
        return self._cloth.copy()

    @property
    def samples(self) -> SurfaceSamples:
        """The fixed surface points of this blanket's mesh."""
        return self._samples

    @property
    def surface(self) -> np.ndarray:
        """What a depth camera sees: (K, 3) fixed points on the blanket's surface."""
        return self._samples.points(self._cloth)

    @property
    def pose(self) -> np.ndarray:
        """28 floats: 2D positions of the 14 joints of ``robe.geometry.pose.JOINTS``."""
        return self.person.pose

    @property
    def body(self) -> np.ndarray:
        """9 radii: hand, forearm, upper arm, foot, shin, thigh, upper chest, waist, head."""
        return self.person.body

    @property
    def capsules(self) -> tuple[Capsule, ...]:
        return self.person.capsules

    def close(self) -> None:
        if self._client is not None:
            with contextlib.suppress(pb.error):
                self._client.disconnect()
            self._client = None

    def __enter__(self) -> Scene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()

    # -- the action ----------------------------------------------------------------------
    def grasp_point(self, grasp_xy) -> np.ndarray | None:
        """The 3D cloth point the gripper takes at ``grasp_xy`` (top layer, within 2.8 cm in
        2D of the surface), or None when there is no cloth there."""
        surface = self.surface
        k = grasp_point(surface, grasp_xy)
        return None if k < 0 else surface[k]

    def apply(self, action, *, fork: bool | None = None) -> Outcome:
        """Pick at (gx, gy), lift to 0.40 m above the mattress, move to (rx, ry), release.

        With ``fork`` (default where the OS has it) this world is left untouched and can be
        asked again; without, the action changes this world and the next one starts from
        its outcome. A grasp with no cloth under it moves nothing.
        """
        a = check_action(action)
        point = self.grasp_point(a[:2])
        if point is None:
            return Outcome(self.cloth, False, a, info={"reason": "no cloth under the grasp"})
        if fork is None:
            fork = hasattr(os, "fork")
        if not fork:
            return self._execute(a, point)

        def execute(scene: Scene) -> dict[str, np.ndarray]:
            out = scene._execute(a, point)
            return {
                "cloth": out.cloth,
                "steps": np.array(out.steps),
                "settled": np.array(out.settled),
                "below": np.array(out.info["below_mattress"]),
            }

        out = self.run_forked(execute)
        return Outcome(
            out["cloth"],
            True,
            a,
            point,
            int(out["steps"]),
            bool(out["settled"]),
            {"below_mattress": int(out["below"])},
        )

    def run_forked(self, fn) -> dict[str, np.ndarray]:
        """Run ``fn(scene)`` in a forked child on a bit-exact copy of this world; return the
        dict of numpy arrays it returns. This world is left as it was. A cloth explosion in
        the child is raised here as ``ClothExplodedError``, anything else as
        ``SimulationError``."""
        read_fd, write_fd = os.pipe()
        pid = os.fork()
        if pid == 0:  # child: run on the copied world, send the result, vanish
            os.close(read_fd)
            buf = io.BytesIO()
            try:
                np.savez(buf, **fn(self))
            except ClothExplodedError as err:
                np.savez(buf, _error=np.array(str(err)))
            except BaseException as err:
                np.savez(buf, _fatal=np.array(f"{type(err).__name__}: {err}"))
            with os.fdopen(write_fd, "wb") as w:
                w.write(buf.getvalue())
            os._exit(0)
        os.close(write_fd)
        with os.fdopen(read_fd, "rb") as r:
            payload = r.read()
        os.waitpid(pid, 0)
        if not payload:
            raise SimulationError("the simulation child process died without a result")
        with np.load(io.BytesIO(payload), allow_pickle=False) as data:
            if "_error" in data:
                raise ClothExplodedError(str(data["_error"]))
            if "_fatal" in data:
                raise SimulationError(str(data["_fatal"]))
            return {k: data[k] for k in data.files}

    def _execute(self, a: np.ndarray, start: np.ndarray) -> Outcome:
        """Grasp the cloth at the 3D point ``start`` and carry out action ``a`` in place."""
        s, c = self.settings, self._client
        dt = s.timestep
        cloth = self._read_cloth()
        near = np.argsort(np.linalg.norm(cloth - start, axis=1))[: s.anchor_count]
        gripper = c.createMultiBody(baseMass=0, basePosition=start.tolist())
        anchors = [c.createSoftBodyAnchor(self._cloth_id, int(k), gripper, -1) for k in near]

        top = BED_Z + s.lift_height
        lifted = np.array([start[0], start[1], top])
        release = np.array([a[2], a[3], top])
        path = [
            *_segment(start, lifted, s.lift_speed * dt),
            *_segment(lifted, release, s.move_speed * dt),
        ]
        path += [release] * round(s.hold_s / dt)
        steps = 0
        prev = cloth
        for k, point in enumerate(path):
            c.resetBasePositionAndOrientation(gripper, point.tolist(), [0, 0, 0, 1])
            c.stepSimulation()
            steps += 1
            if (k + 1) % s.settle_check == 0:
                now = self._read_cloth()
                self._check_stable(now, prev, s.settle_check * dt)
                prev = now
        for anchor in anchors:
            c.removeConstraint(anchor)
        settle_steps, settled = self._settle(s.release_settle_min_s, s.release_settle_max_s)
        final = self._read_cloth()
        self._cloth = final
        return Outcome(
            final.copy(),
            True,
            a,
            start,
            steps + settle_steps,
            settled,
            {"below_mattress": below_mattress(final)},
        )

    # -- building and settling -----------------------------------------------------------
    def _build(self) -> None:
        s = self.settings
        with quiet_stdout():
            c = BulletClient(connection_mode=pb.DIRECT)
        self._client = c
        c.resetSimulation(pb.RESET_USE_DEFORMABLE_WORLD)
        c.setGravity(0, 0, -9.81)
        c.setPhysicsEngineParameter(
            fixedTimeStep=s.timestep,
            numSubSteps=s.substeps,
            numSolverIterations=s.solver_iterations,
            deterministicOverlappingPairs=1,
        )
        # A thin box floor: a GEOM_PLANE does not stop cloth.
        floor = c.createCollisionShape(pb.GEOM_BOX, halfExtents=[3, 3, 0.05])
        c.createMultiBody(0, floor, basePosition=[0, 0, -0.05])
        half_t = BED_THICKNESS / 2
        mattress = c.createCollisionShape(pb.GEOM_BOX, halfExtents=[BED_X, BED_Y, half_t])
        c.createMultiBody(0, mattress, basePosition=[0, 0, BED_Z - half_t])
        frame = c.createCollisionShape(pb.GEOM_BOX, halfExtents=[BED_X, BED_Y, (BED_Z - 0.2) / 2])
        c.createMultiBody(0, frame, basePosition=[0, 0, (BED_Z - 0.2) / 2])
        for cap in self.person.capsules:
            _add_capsule(c, cap)

        p = self.placement
        top = max(max(cap.a[2], cap.b[2]) + cap.radius for cap in self.person.capsules)
        drop_z = s.drop_z if s.drop_z > 0 else top + s.drop_clearance
        mesh = _grid_obj(s.cloth_nx, s.cloth_ny, s.cloth_width, s.cloth_length)
        self._cloth_id = c.loadSoftBody(
            str(mesh),
            basePosition=[p.dx, s.center_y + p.dy, drop_z],
            baseOrientation=c.getQuaternionFromEuler([0, 0, p.yaw]),
            mass=s.cloth_mass,
            useMassSpring=1,
            useBendingSprings=int(s.bending_springs),
            springElasticStiffness=s.elastic_stiffness,
            springDampingStiffness=s.damping_stiffness,
            springBendingStiffness=s.bending_stiffness,
            useSelfCollision=int(s.self_collision),
            frictionCoeff=s.friction,
            collisionMargin=s.collision_margin,
            useFaceContact=1,
        )
        n = c.getMeshData(self._cloth_id, flags=pb.MESH_DATA_SIMULATION_MESH)[0]
        if n != s.vertices:
            raise SimulationError(f"pybullet loaded {n} cloth vertices, expected {s.vertices}")

    def _restore(self, cloth: np.ndarray) -> None:
        """Move the freshly loaded blanket's vertices to ``cloth``, at rest.

        pybullet restores no soft-body state (saveState/restoreState skip it); this sets the
        positions only, on a world that has not stepped, so every velocity is zero. The
        restored world is a function of ``cloth`` alone: the same array gives bit-identical
        outcomes in any process, so every method acting on it starts from the same state.
        It is not the world that produced ``cloth`` (that one was still moving slightly),
        and cloth dynamics amplify the difference: the outcome of one action differs from
        the original scene's, as a nearby scene's would.
        """
        cloth = np.asarray(cloth, dtype=np.float64)
        if cloth.shape != (self.settings.vertices, 3) or not np.all(np.isfinite(cloth)):
            raise SimulationError(
                f"a restored blanket needs {self.settings.vertices} finite (x, y, z) vertices, "
                f"got an array of shape {cloth.shape}"
            )
        self._client.resetMeshData(self._cloth_id, vertices=cloth.tolist())
        if not np.array_equal(self._read_cloth(), cloth):
            raise SimulationError("pybullet did not restore the blanket's vertices exactly")

    def _read_cloth(self) -> np.ndarray:
        _, verts = self._client.getMeshData(self._cloth_id, flags=pb.MESH_DATA_SIMULATION_MESH)
        return np.asarray(verts, dtype=np.float64)

    def _settle(self, min_s: float, max_s: float) -> tuple[int, bool]:
        """Step until the fastest vertex is below ``settle_speed``; return (steps, at rest)."""
        s, c = self.settings, self._client
        dt = s.timestep
        check = max(1, s.settle_check)
        min_steps = round(min_s / dt)
        max_steps = max(round(max_s / dt), min_steps)
        prev = self._read_cloth()
        steps = 0
        while steps < max_steps:
            n = min(check, max_steps - steps)
            for _ in range(n):
                c.stepSimulation()
            steps += n
            now = self._read_cloth()
            speed = self._check_stable(now, prev, n * dt)
            prev = now
            if steps >= min_steps and speed < s.settle_speed:
                return steps, True
        return steps, s.settle_speed <= 0.0

    def _check_stable(self, now: np.ndarray, prev: np.ndarray, elapsed: float) -> float:
        """Raise ``ClothExplodedError`` on NaN or runaway vertices; return the max speed."""
        if not np.all(np.isfinite(now)):
            raise ClothExplodedError("cloth vertex positions became NaN or infinite")
        speed = float(np.max(np.linalg.norm(now - prev, axis=1)) / elapsed)
        if speed > self.settings.explode_speed or np.abs(now).max() > 5.0:
            raise ClothExplodedError(
                f"cloth exploded: fastest vertex {speed:.1f} m/s, farthest "
                f"{np.abs(now).max():.2f} m from the bed centre"
            )
        return speed


def below_mattress(cloth: np.ndarray, tol: float = 0.005) -> int:
    """Vertices inside the mattress: within its footprint, more than ``tol`` below its top.

    A diagnostic: a long drag dropped from 0.40 m can push a few vertices a few cm into the
    mattress (soft bodies have no continuous collision detection in pybullet).
    """
    inside = (np.abs(cloth[:, 0]) < BED_X) & (np.abs(cloth[:, 1]) < BED_Y)
    return int(np.count_nonzero(inside & (cloth[:, 2] < BED_Z - tol)))


def _segment(a: np.ndarray, b: np.ndarray, step: float) -> list[np.ndarray]:
    """Points from a (exclusive) to b (inclusive) spaced at most ``step`` apart."""
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / max(step, 1e-9))))
    return [a + (b - a) * (k / n) for k in range(1, n + 1)]


def _add_capsule(c: BulletClient, cap: Capsule) -> int:
    axis = cap.b - cap.a
    length = float(np.linalg.norm(axis))
    if length < 1e-6:
        shape = c.createCollisionShape(pb.GEOM_SPHERE, radius=cap.radius)
        return c.createMultiBody(0, shape, basePosition=cap.a.tolist())
    # A pybullet capsule's axis is its local z: rotate z onto the segment.
    z = np.array([0.0, 0.0, 1.0])
    u = axis / length
    cross = np.cross(z, u)
    w = 1.0 + float(np.dot(z, u))
    quat = [1.0, 0.0, 0.0, 0.0] if w < 1e-9 else [*cross, w]
    quat = (np.asarray(quat) / np.linalg.norm(quat)).tolist()
    shape = c.createCollisionShape(pb.GEOM_CAPSULE, radius=cap.radius, height=length)
    return c.createMultiBody(
        0, shape, basePosition=((cap.a + cap.b) / 2).tolist(), baseOrientation=quat
    )
