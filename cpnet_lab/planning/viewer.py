"""Interactive 3-D replay in the notebook: Pinocchio's MeshcatVisualizer with simple coal link geometry.

:func:`meshcat_replay_html` builds each arm's Pinocchio model with a sphere at every joint and a
cylinder along every link (coal shapes, no mesh files), records the replay as a meshcat animation
through a meshcat server started on 127.0.0.1 only, stops the server, and returns the scene as a
self-contained HTML page (meshcat's bundled three.js viewer, no network) in an iframe.  Rotate with
the mouse; the animation panel of the meshcat controls plays the replay.
"""

from __future__ import annotations

import contextlib
import html
import io
from typing import Sequence

import numpy as np

from cpnet_lab.errors import PlanningError
from cpnet_lab.planning.robot_replay import Replay

__all__ = ["LINK_RADIUS", "meshcat_replay_html"]

#: Radius of the link cylinders as a fraction of the arm's longest link (joint spheres are 1.6 times it).
LINK_RADIUS = 0.06
_COLOURS = ((0.95, 0.55, 0.15, 1.0), (0.25, 0.45, 0.85, 1.0))


def _geometry(model, colour):
    """A GeometryModel with a sphere at every joint and a cylinder to the next joint's origin (from the base too)."""
    import coal
    import pinocchio as pin

    lengths = [np.linalg.norm(model.jointPlacements[j].translation) for j in range(1, model.njoints)]
    radius = LINK_RADIUS * max(max(lengths), 1e-3)
    geometry = pin.GeometryModel()
    for j in range(0, model.njoints):
        if j > 0:
            sphere = pin.GeometryObject(f"joint{j}", j, pin.SE3.Identity(), coal.Sphere(1.6 * radius))
            sphere.meshColor = np.array(colour)
            geometry.addGeometryObject(sphere)
        children = [c for c in range(j + 1, model.njoints) if model.parents[c] == j]
        offsets = [model.jointPlacements[c].translation for c in children]
        offsets += [model.frames[f].placement.translation for f in range(model.nframes)
                    if model.frames[f].parentJoint == j and model.frames[f].type == pin.FrameType.OP_FRAME]
        for k, offset in enumerate(offsets):
            length = float(np.linalg.norm(offset))
            if length < 1e-6:
                continue
            axis = offset / length
            rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), axis).matrix()
            link = pin.GeometryObject(f"link{j}_{k}", j, pin.SE3(rotation, offset / 2), coal.Cylinder(radius, length))
            link.meshColor = np.array(colour) * np.array([0.8, 0.8, 0.8, 1.0])
            geometry.addGeometryObject(link)
    return geometry


def meshcat_replay_html(runs: Sequence[Replay], frames: int = 60, fps: int = 20, spacing: float = 1.5,
                        height: int = 480):
    """The replays side by side as an interactive meshcat scene with a recorded animation.

    Parameters
    ----------
    runs : sequence of Replay
        E.g. the KR210 and the human-arm replays; each is drawn at its own base, shifted by
        ``spacing`` m along y from the previous one.
    frames : int, optional
        Animation frames, sampled evenly over the reach.
    fps : int, optional
        Animation frame rate.
    spacing : float, optional
        Distance between the bases, m.
    height : int, optional
        Height of the iframe, pixels.

    Returns
    -------
    IPython.display.HTML
        ``<div class="cpnet-meshcat-replay"><iframe srcdoc=...>`` holding meshcat's static page.

    Raises
    ------
    PlanningError
        No replay, bad ``frames`` or ``fps``, or meshcat/Pinocchio failing to build the scene.
    """
    import meshcat
    import meshcat.animation
    import pinocchio as pin
    from IPython.display import HTML
    from pinocchio.visualize import MeshcatVisualizer

    from cpnet_lab.arm import build_model, forward_kinematics

    runs = list(runs)
    if not runs or not all(isinstance(r, Replay) for r in runs):
        raise PlanningError("meshcat_replay_html needs at least one Replay")
    for label, value in (("frames", frames), ("fps", fps)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < (2 if label == "frames" else 1):
            raise PlanningError(f"{label} must be an integer >= {2 if label == 'frames' else 1}, got {value!r}")
    with contextlib.redirect_stdout(io.StringIO()):     # meshcat prints the server's URL; the page needs none
        viewer = meshcat.Visualizer(zmq_url=None)        # starts meshcat-server on 127.0.0.1
    try:
        animation = meshcat.animation.Animation(default_framerate=int(fps))
        scenes, bases = [], []
        for i, (run, colour) in enumerate(zip(runs, _COLOURS * len(runs))):
            model = build_model(run.dh_table)
            geometry = _geometry(model, colour)
            visualizer = MeshcatVisualizer(model, geometry, geometry)
            visualizer.initViewer(viewer=viewer[f"arm{i}"])
            visualizer.loadViewerModel(rootNodeName=run.dh_table.name)
            lowest = float(forward_kinematics(run.dh_table, run.q[::max(1, len(run.t) // 20)]).joint_positions[..., 2].min())
            base = np.array([0.0, i * spacing, max(0.0, -lowest) + 0.05 * (lowest < 0)])   # above the grid
            viewer[f"arm{i}"].set_transform(pin.SE3(np.eye(3), base).homogeneous)
            bases.append(base)
            visualizer.display(run.q[0])
            scenes.append((run, model, geometry, visualizer))
        centre = np.mean(bases, axis=0) + np.array([0.5, 0.0, 0.8])
        viewer["/Cameras/default"].set_transform(pin.SE3(np.eye(3), centre).homogeneous)
        viewer["/Cameras/default/rotated/<object>"].set_property("position", [2.5, 1.2, 3.0])
        for k in range(int(frames)):
            with animation.at_frame(viewer, k) as frame:
                for i, (run, model, geometry, visualizer) in enumerate(scenes):
                    q = run.q[int(round(k * (len(run.t) - 1) / (int(frames) - 1)))]
                    data, geometry_data = model.createData(), pin.GeometryData(geometry)
                    pin.forwardKinematics(model, data, q)
                    pin.updateGeometryPlacements(model, data, geometry, geometry_data)
                    for g, obj in enumerate(geometry.geometryObjects):
                        node = visualizer.getViewerNodeName(obj, pin.GeometryType.VISUAL)
                        frame[f"arm{i}/" + node].set_transform(geometry_data.oMg[g].homogeneous)
        viewer.set_animation(animation, play=False)
        page = viewer.static_html()
    except Exception as exc:          # meshcat / Pinocchio internals: report, never a traceback from deep inside
        raise PlanningError(f"meshcat scene could not be built: {type(exc).__name__}: {exc}") from exc
    finally:
        process = viewer.window.server_proc
        if process is not None:
            process.terminate()
            process.wait(timeout=10)
    return HTML(f'<div class="cpnet-meshcat-replay"><iframe style="width:100%;height:{int(height)}px;border:0" '
                f'srcdoc="{html.escape(page, quote=True)}"></iframe></div>')
