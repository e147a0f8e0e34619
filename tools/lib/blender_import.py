# Run inside Blender (tools/check-blender): imports one exported file into an empty scene and
# prints one JSON line: the world-space bounds of its vertices (Blender is +Z up), its face count,
# how many edges have a single face once coincident vertices are merged (0: closed; the shell's
# split vertices at edge and corner contacts merge into edges of four faces, not one), and the
# base colours of its materials as Blender holds them (linear).
#   blender -b --factory-startup --python blender_import.py -- FILE FORMAT
import json
import os
import sys

import bmesh
import bpy

# Debian's Blender 3.4 glTF add-on still says np.bool, which numpy 1.24 (Debian 12's) no longer has.
import numpy
if not hasattr(numpy, "bool"):
    numpy.bool = bool

path, fmt = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
ext = os.path.splitext(path)[1].lower()  # the importer by the file, whatever the kind's flags
if ext == ".obj":
    bpy.ops.wm.obj_import(filepath=path)
elif ext == ".stl":
    bpy.ops.import_mesh.stl(filepath=path)
elif ext in (".glb", ".gltf"):
    bpy.ops.import_scene.gltf(filepath=path)
elif ext == ".fbx":
    bpy.ops.import_scene.fbx(filepath=path)
else:
    raise SystemExit("unknown format " + fmt)

lo = [float("inf")] * 3
hi = [float("-inf")] * 3
faces = 0
open_edges = 0
colours = set()
for obj in bpy.context.scene.objects:
    if obj.type != "MESH":
        continue
    mesh = obj.data
    for v in mesh.vertices:
        p = obj.matrix_world @ v.co
        for k in range(3):
            lo[k] = min(lo[k], p[k])
            hi[k] = max(hi[k], p[k])
    faces += len(mesh.polygons)
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bmesh.ops.remove_doubles(bm, verts=bm.verts, dist=1e-5)
    open_edges += sum(1 for e in bm.edges if len(e.link_faces) == 1)
    bm.free()
    for slot in obj.material_slots:
        m = slot.material
        if not m:
            continue
        colour = list(m.diffuse_color)
        if m.use_nodes:
            for node in m.node_tree.nodes:
                if node.type == "BSDF_PRINCIPLED":
                    colour = list(node.inputs["Base Color"].default_value)
                    colour[3] = node.inputs["Alpha"].default_value
        colours.add(tuple(round(c, 4) for c in colour))

print("BLENDER_RESULT " + json.dumps({"lo": lo, "hi": hi, "faces": faces, "openEdges": open_edges,
                                       "colours": sorted(colours)}))
