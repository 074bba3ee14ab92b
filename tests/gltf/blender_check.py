# Imports a .glb / .gltf into headless Blender with its own glTF importer and writes what a
# Blender user gets, as JSON:
#   blender -b --factory-startup --python blender_check.py -- FILE OUT.json [T0,T1,...]
# armatures, bones (name, head, tail in world space), the action's frame range and keys per
# curve, the scene frame rate, and the evaluated (armature-deformed) mesh's world-space
# vertex positions at each glTF time T (seconds). Blender is z-up: a glTF point (x, y, z)
# is (x, -z, y) here. The importer keys glTF time t at scene frame t * scene_fps (frame 0
# is t = 0) and leaves the scene's frame rate as it is; times are evaluated there, with a
# subframe when t * fps is not an integer.
import json
import math
import sys

import numpy
if not hasattr(numpy, "bool"):  # Blender 3.4's importer uses numpy.bool (gone since numpy 1.24)
    numpy.bool = bool

import bpy

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) < 2:
    print("usage: blender -b --python blender_check.py -- FILE OUT.json [T0,T1,...]", file=sys.stderr)
    sys.exit(2)
path, out_path = argv[0], argv[1]
times = [float(t) for t in argv[2].split(",") if t] if len(argv) > 2 else []

report = {"file": path, "ok": False}
try:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    scene = bpy.context.scene
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    meshes = [o for o in scene.objects if o.type == "MESH"]
    report["armatures"] = len(armatures)
    report["meshes"] = len(meshes)
    report["scene_fps"] = scene.render.fps / scene.render.fps_base
    if armatures:
        arm = armatures[0]
        report["bones"] = [
            {"name": b.name,
             "parent": b.parent.name if b.parent else None,
             "head": list(arm.matrix_world @ b.head_local),
             "tail": list(arm.matrix_world @ b.tail_local)}
            for b in arm.data.bones]
        action = arm.animation_data.action if arm.animation_data else None
        if action:
            report["action"] = {
                "name": action.name,
                "frame_range": list(action.frame_range),
                "curves": len(action.fcurves),
                "keys_min": min(len(c.keyframe_points) for c in action.fcurves),
                "keys_max": max(len(c.keyframe_points) for c in action.fcurves)}
    report["positions"] = []
    if meshes:
        obj = meshes[0]
        fps = report["scene_fps"]
        for t in times:
            frame = t * fps
            whole = math.floor(frame)
            scene.frame_set(int(whole), subframe=frame - whole)
            depsgraph = bpy.context.evaluated_depsgraph_get()
            evaluated = obj.evaluated_get(depsgraph)
            mesh = evaluated.to_mesh()
            co = numpy.empty(3 * len(mesh.vertices), dtype=numpy.float64)
            mesh.vertices.foreach_get("co", co)
            co = co.reshape(-1, 3)
            m = numpy.array(evaluated.matrix_world)
            co = co @ m[:3, :3].T + m[:3, 3]
            report["positions"].append({"time": t, "frame": frame, "xyz": co.ravel().tolist()})
            evaluated.to_mesh_clear()
        report["vertices"] = len(obj.data.vertices)
    report["ok"] = True
except Exception as e:  # reported in the JSON, the caller decides
    report["error"] = "%s: %s" % (type(e).__name__, e)

with open(out_path, "w") as f:
    json.dump(report, f)
sys.exit(0 if report["ok"] else 1)
