# Builds a .blend from a meniscus run's exports (out/<scene>/mesh/), headless:
#
#   blender -b -P blender/import_meniscus.py -- out/<scene> [--blend FILE] [--check]
#           [--render PNG --frame N --samples S]
#
# One object per liquid whose mesh is swapped per frame (a mesh datablock per frame, named
# <material>_NNNN, chosen by a frame-change handler saved in the .blend as a registered text
# block: allow its script to run, or pass -y to blender); each mesh carries the exported normals
# and a `velocity` point attribute (scene units per second) for Cycles' motion blur. Solids are
# static objects. Materials follow the scene: dielectrics as transmissive Principled BSDFs with
# the scene's IOR and a Volume Absorption from attenuation_color / attenuation_distance, diffuse
# surfaces from their albedo. The scene's camera, a sun along its light direction, the VDB
# level sets as a volume sequence (hidden in renders) when the run wrote them.
#
# Debian's Blender 3.4 PLY and glTF importers drop custom attributes, so the PLYs are read here.
# --check prints one line "MENISCUS_CHECK {json}" describing what was built, for tests.
import json
import math
import os
import sys

import bpy

try:
    import numpy as np
except ImportError:
    sys.exit("import_meniscus: Blender's Python has no numpy (Debian: apt-get install python3-numpy)")
from mathutils import Matrix, Vector

HANDLER_TEXT = "meniscus_frames.py"
HANDLER_CODE = '''# Shows each meniscus liquid's mesh of the current frame (see blender/import_meniscus.py).
import bpy

def meniscus_show_frame(scene, depsgraph=None):
    for ob in scene.objects:
        prefix = ob.get("meniscus_prefix")
        if prefix is None:
            continue
        # A frame without this surface (an interface that is not there yet) shows nothing.
        mesh = bpy.data.meshes.get("%s%04d" % (prefix, scene.frame_current)) or bpy.data.meshes.get("meniscus_empty")
        if mesh is not None and ob.data != mesh:
            ob.data = mesh

for h in [h for h in bpy.app.handlers.frame_change_pre if h.__name__ == "meniscus_show_frame"]:
    bpy.app.handlers.frame_change_pre.remove(h)
bpy.app.handlers.frame_change_pre.append(meniscus_show_frame)
'''

PLY_TYPES = {"char": "i1", "uchar": "u1", "short": "<i2", "ushort": "<u2", "int": "<i4", "uint": "<u4",
             "float": "<f4", "double": "<f8"}


def fail(message):
    print("import_meniscus: " + message, file=sys.stderr)
    sys.exit(1)


def read_ply(path):
    """Binary little-endian PLY of triangles as meniscus writes it: vertex properties by name."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        fail("%s: not a PLY file" % path)
    header = data[:end].decode("ascii").splitlines()
    if "format binary_little_endian 1.0" not in header:
        fail("%s: expected binary_little_endian PLY" % path)
    counts, props, element = {}, [], None
    for line in header:
        w = line.split()
        if w[0] == "element":
            element = w[1]
            counts[element] = int(w[2])
        elif w[0] == "property" and element == "vertex":
            props.append((w[2], PLY_TYPES[w[1]]))
        elif w[0] == "property" and element == "face" and w[1:4] != ["list", "uchar", "int"]:
            fail("%s: expected faces as 'list uchar int'" % path)
    body = end + len("end_header\n")
    vertices = np.frombuffer(data, dtype=np.dtype(props), count=counts["vertex"], offset=body)
    faces = np.frombuffer(data, dtype=np.dtype([("n", "u1"), ("i", "<i4", 3)]), count=counts["face"],
                          offset=body + vertices.nbytes)
    if counts["face"] and not np.all(faces["n"] == 3):
        fail("%s: expected triangles only" % path)

    def vec(names):
        if not all(n in vertices.dtype.names for n in names):
            return None
        return np.stack([vertices[n].astype(np.float32) for n in names], axis=1)

    comments = [line[len("comment "):] for line in header if line.startswith("comment ")]
    return (vec(("x", "y", "z")), faces["i"].astype(np.int32), vec(("nx", "ny", "nz")), vec(("vx", "vy", "vz")),
            comments)


def to_z_up(v, up_axis):
    """y-up (x, y, z) to Blender's z-up (x, -z, y), as the exporter's up_axis "z" does."""
    if v is None or up_axis == "z":
        return v
    return np.stack([v[:, 0], -v[:, 2], v[:, 1]], axis=1)


def build_mesh(name, path, up_axis, material):
    positions, triangles, normals, velocities, _ = read_ply(path)
    positions, normals, velocities = (to_z_up(a, up_axis) for a in (positions, normals, velocities))
    me = bpy.data.meshes.new(name)
    me.vertices.add(len(positions))
    me.vertices.foreach_set("co", positions.ravel())
    me.loops.add(3 * len(triangles))
    me.loops.foreach_set("vertex_index", triangles.ravel())
    me.polygons.add(len(triangles))
    me.polygons.foreach_set("loop_start", np.arange(0, 3 * len(triangles), 3, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(len(triangles), 3, dtype=np.int32))
    me.update()
    if normals is not None and len(triangles):
        me.polygons.foreach_set("use_smooth", np.ones(len(triangles), dtype=bool))
        me.use_auto_smooth = True
        me.normals_split_custom_set_from_vertices(normals.tolist())
    if velocities is not None:
        me.attributes.new("velocity", "FLOAT_VECTOR", "POINT").data.foreach_set("vector", velocities.ravel())
    me.materials.append(material)
    return me


def make_material(m):
    mat = bpy.data.materials.new(m["name"])
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes["Principled BSDF"]
    out = nodes["Material Output"]
    if m["surface"] == "diffuse":
        bsdf.inputs["Base Color"].default_value = (*m["albedo"], 1.0)
        bsdf.inputs["Roughness"].default_value = 1.0
    else:
        bsdf.inputs["Base Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        bsdf.inputs["Roughness"].default_value = 0.0
        bsdf.inputs["Transmission"].default_value = 1.0
        bsdf.inputs["IOR"].default_value = m["ior"]
        if m["attenuation_distance"] > 0:
            # Beer-Lambert: transmittance attenuation_color over attenuation_distance, so
            # sigma = -ln(color) / distance; Volume Absorption absorbs density * (1 - color).
            sigma = [-math.log(max(c, 1e-6)) / m["attenuation_distance"] for c in m["attenuation_color"]]
            density = max(max(sigma), 1e-9)
            absorb = nodes.new("ShaderNodeVolumeAbsorption")
            absorb.inputs["Color"].default_value = (*[1.0 - s / density for s in sigma], 1.0)
            absorb.inputs["Density"].default_value = density
            links.new(absorb.outputs["Volume"], out.inputs["Volume"])
    mat["meniscus_ior"] = m["ior"]
    mat.diffuse_color = (*m["color"], 1.0)  # the viewport's solid colour
    return mat


def volume_only(material):
    """The liquid as a medium only (interfaces mode): a Transparent surface, its absorption kept.
    Its coincident copies then only switch media; the interface surfaces refract."""
    mat = material.copy()
    mat.name = material.name + "_medium"
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    transparent = nodes.new("ShaderNodeBsdfTransparent")
    links.new(transparent.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
    return mat


def interface_material(name, ior_inside, ior_outside):
    """A surface between two media, normals out of the inside: Cycles' Glass BSDF takes the
    ratio inside / outside on its front and inverts it on its back."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.remove(nodes["Principled BSDF"])
    glass = nodes.new("ShaderNodeBsdfGlass")
    glass.inputs["Roughness"].default_value = 0.0
    glass.inputs["IOR"].default_value = ior_inside / ior_outside
    links.new(glass.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
    mat["meniscus_ior"] = ior_inside / ior_outside
    return mat


def add_sequence(scene, name, mesh_dir, stem, up_axis, material):
    """An object `name` showing <stem>_NNNN.ply of the current frame; returns its frames."""
    frames = frames_of(mesh_dir, stem)
    if not frames:
        return []
    meshes = [build_mesh("%s_%04d" % (stem, k), os.path.join(mesh_dir, "%s_%04d.ply" % (stem, k)), up_axis, material)
              for k in frames]
    for me in meshes:
        me.use_fake_user = True  # kept in the file while another frame's mesh is shown
    ob = bpy.data.objects.new(name, meshes[0])
    ob["meniscus_prefix"] = stem + "_"
    scene.collection.objects.link(ob)
    return frames


def look_at(position, target, up):
    f = (target - position).normalized()
    r = f.cross(up).normalized()
    u = r.cross(f)
    m = Matrix((r, u, -f)).transposed().to_4x4()
    m.translation = position
    return m


def frames_of(mesh_dir, name):
    frames = []
    for f in os.listdir(mesh_dir):
        stem, ext = os.path.splitext(f)
        if ext == ".ply" and stem.startswith(name + "_") and stem[len(name) + 1:].isdigit():
            frames.append(int(stem[len(name) + 1:]))
    return sorted(frames)


def main(argv):
    if not argv or argv[0].startswith("--"):
        fail("usage: blender -b -P import_meniscus.py -- OUT_DIR [--blend FILE] [--check] [--render PNG --frame N --samples S]")
    out_dir, args = argv[0], argv[1:]
    opt = {"--blend": None, "--render": None, "--frame": None, "--samples": "64"}
    check = False
    i = 0
    while i < len(args):
        if args[i] == "--check":
            check, i = True, i + 1
        elif args[i] in opt and i + 1 < len(args):
            opt[args[i]], i = args[i + 1], i + 2
        else:
            fail("unknown argument '%s'" % args[i])
    mesh_dir = os.path.join(out_dir, "mesh")
    manifest_path = os.path.join(mesh_dir, "scene.json")
    if not os.path.isfile(manifest_path):
        fail("%s: missing (run meniscus with mesh exports first)" % manifest_path)
    with open(manifest_path) as f:
        manifest = json.load(f)
    up_axis = manifest["up_axis"]

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.name = manifest["scene"]
    scene.render.fps = max(1, round(manifest["fps"]))
    scene.render.fps_base = scene.render.fps / manifest["fps"]
    width, height = manifest["camera"]["image_size"]
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.engine = "CYCLES"

    report = {"objects": [], "frames": [], "solids": [], "interfaces": []}
    interfaces = manifest.get("interface") == "interfaces" and os.path.isdir(os.path.join(mesh_dir, "interfaces"))
    empty = bpy.data.meshes.new("meniscus_empty")
    empty.use_fake_user = True
    first = last = None
    for m in manifest["materials"]:
        kind = m["kind"]
        if kind == "air":
            continue
        material = make_material(m)
        if kind == "solid":
            path = os.path.join(mesh_dir, m["name"] + ".ply")
            if os.path.isfile(path):
                ob = bpy.data.objects.new(m["name"], build_mesh(m["name"], path, up_axis, material))
                scene.collection.objects.link(ob)
                report["solids"].append(m["name"])
            continue
        if interfaces:
            material = volume_only(material)
        frames = add_sequence(scene, m["name"], mesh_dir, m["name"], up_axis, material)
        if not frames:
            continue
        first = frames[0] if first is None else min(first, frames[0])
        last = frames[-1] if last is None else max(last, frames[-1])
        report["objects"].append(m["name"])
    if interfaces:
        # Each surface between two media once, refracting by the ratio of their IORs.
        idir = os.path.join(mesh_dir, "interfaces")
        stems = sorted({f[:-len("_0000.ply")] for f in os.listdir(idir) if f.endswith(".ply")})
        for stem in stems:
            first_file = os.path.join(idir, "%s_%04d.ply" % (stem, frames_of(idir, stem)[0]))
            comments = dict(c.split(" ", 1) for c in read_ply(first_file)[4] if " " in c)
            ior_in = float(comments["inside"].split()[1])
            ior_out = float(comments["outside"].split()[1])
            add_sequence(scene, stem, idir, stem, up_axis, interface_material(stem, ior_in, ior_out))
            report["interfaces"].append(stem)
    if first is None:
        fail("%s: no liquid meshes (<material>_NNNN.ply) to import" % mesh_dir)
    scene.frame_start, scene.frame_end = first, last

    text = bpy.data.texts.new(HANDLER_TEXT)
    text.write(HANDLER_CODE)
    text.use_module = True  # runs when the .blend is opened with its scripts allowed
    exec(compile(HANDLER_CODE, HANDLER_TEXT, "exec"), {"__name__": HANDLER_TEXT})

    to_blender = (lambda v: Vector(v)) if up_axis == "z" else (lambda v: Vector((v[0], -v[2], v[1])))
    cam = manifest["camera"]
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle = math.radians(cam["fov_deg"])
    cam_ob = bpy.data.objects.new("camera", cam_data)
    cam_ob.matrix_world = look_at(to_blender(cam["position"]), to_blender(cam["look_at"]), to_blender(cam["up"]))
    scene.collection.objects.link(cam_ob)
    scene.camera = cam_ob

    env = manifest["environment"]
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.data.angle = math.radians(0.53)
    sun.rotation_euler = to_blender(env["light_direction"]).to_track_quat("Z", "Y").to_euler()
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (*env["sky_horizon"], 1.0)
    scene.world = world
    if "ground" in env:
        g = env["ground"]
        bpy.ops.mesh.primitive_plane_add(size=20.0)
        ground = bpy.context.active_object
        ground.name = "ground"
        centre = to_blender(cam["look_at"])
        ground.location = Vector((centre.x, centre.y, g["height"]))  # the up coordinate in either export
        mat = make_material({"name": "ground", "surface": "diffuse", "albedo": g["albedo"], "ior": 1.0,
                             "color": g["albedo"], "attenuation_distance": 0, "attenuation_color": [1, 1, 1]})
        ground.data.materials.append(mat)

    vdb = os.path.join(mesh_dir, "frame_%04d.vdb" % first)
    if os.path.isfile(vdb):
        volume = bpy.data.volumes.new("level_sets")
        volume.filepath = os.path.abspath(vdb)
        volume.is_sequence = True
        volume.frame_start = first
        volume.frame_duration = last - first + 1
        vol_ob = bpy.data.objects.new("level_sets", volume)
        if up_axis == "y":
            vol_ob.rotation_euler = (math.radians(90.0), 0.0, 0.0)  # y-up grids into z-up
        vol_ob.hide_render = True  # SDFs, for conversion or inspection; the meshes render
        scene.collection.objects.link(vol_ob)
        report["volume"] = os.path.basename(vdb)

    if check:
        for k in range(first, last + 1):
            scene.frame_set(k)
            frame = {"frame": k, "objects": {}}
            for name in report["objects"]:
                frame["objects"][name] = describe(scene.objects[name])
            report["frames"].append(frame)
        report["materials"] = {m.name: m.get("meniscus_ior") for m in bpy.data.materials}
        print("MENISCUS_CHECK " + json.dumps(report))

    scene.frame_set(first)
    blend = opt["--blend"] or os.path.join(out_dir, manifest["scene"] + ".blend")
    bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(blend))
    print("import_meniscus: wrote %s (%d liquids, frames %d-%d)" % (blend, len(report["objects"]), first, last))

    if opt["--render"]:
        scene.frame_set(int(opt["--frame"]) if opt["--frame"] else first)
        scene.cycles.samples = int(opt["--samples"])
        scene.cycles.device = "CPU"
        scene.cycles.use_denoising = False  # Debian's Blender is built without OpenImageDenoise
        scene.render.filepath = os.path.abspath(opt["--render"])
        bpy.ops.render.render(write_still=True)
        print("import_meniscus: rendered %s" % opt["--render"])


def describe(ob):
    """What a user gets for one object at the current frame: counts, closedness, attributes."""
    import bmesh
    bm = bmesh.new()
    bm.from_mesh(ob.data)
    d = {"mesh": ob.data.name, "faces": len(bm.faces),
         "boundary_edges": sum(1 for e in bm.edges if e.is_boundary),
         "nonmanifold_edges": sum(1 for e in bm.edges if not e.is_manifold),
         "volume": bm.calc_volume(signed=True),
         "velocity": "velocity" in ob.data.attributes and ob.data.attributes["velocity"].data_type == "FLOAT_VECTOR",
         "material_ior": ob.data.materials[0].get("meniscus_ior") if ob.data.materials else None}
    bm.free()
    return d


main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
