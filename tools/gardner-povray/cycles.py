# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Render gardner-povray's scene with Blender's Cycles: the multiple-scattering
reference of docs/look.md, beside POV-Ray's single scattering.

Run by Blender's own Python (measure.py --reference cycles does):

    blender -b --factory-startup --python cycles.py -- SCENE.pov OUT.exr \\
        --res WxH [--samples N] [--bounces N] [--seed N] [--threads N]
        [--segments N]

The geometry, camera, sun and density are read from the .pov that
gardner-povray wrote, so both references see the same scene: each
`sphere { 0, 1 matrix <...> }` becomes a unit UV sphere under that matrix
(u -> c + L·u, L·Lᵀ = S), the spheres joined by one Boolean union (solver
EXACT) into one closed mesh, so overlaps hold the density once; a Volume
Scatter material of the .pov's σ and anisotropy 0 (homogeneous); a black
world; a sun lamp of no angular size along the .pov's parallel light; the
camera by the .pov's direction, right and up vectors (vertical field of view
2·atan(|up| / 2|direction|)), clip_end far beyond the scene.  Cycles on the
CPU, adaptive sampling and denoising off, a 0.01-pixel filter (one point per
sample, as POV-Ray and gardner), `--bounces` volume bounces.  OUT.exr holds
linear Rec.709 RGB as 32-bit float.
"""

import math
import re
import sys
import time

import bpy
from mathutils import Matrix, Vector


# Each integer option: its default and its least value.
OPTIONS = {"samples": (20000, 1), "bounces": (64, 0), "seed": (0, 0),
           "threads": (0, 0), "segments": (48, 3)}


def parse_args(argv):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    opts = {k: v[0] for k, v in OPTIONS.items()}
    res = None
    pos = []
    i = 0
    while i < len(args):
        a = args[i]
        if a.startswith("--") and (a[2:] in OPTIONS or a == "--res"):
            v = args[i + 1] if i + 1 < len(args) else ""
            if a == "--res":
                m = re.fullmatch(r"([1-9][0-9]*)x([1-9][0-9]*)", v)
                if not m:
                    sys.exit("cycles.py: --res: '%s'; expected WxH" % v)
                res = int(m.group(1)), int(m.group(2))
            else:
                least = OPTIONS[a[2:]][1]
                if not re.fullmatch(r"[0-9]+", v) or int(v) < least:
                    sys.exit("cycles.py: %s: '%s'; expected an integer >= %d"
                             % (a, v, least))
                opts[a[2:]] = int(v)
            i += 2
        else:
            pos.append(a)
            i += 1
    if len(pos) != 2 or res is None:
        sys.exit("cycles.py: expected SCENE.pov OUT.exr --res WxH "
                 "(gardner-povray's .pov and --res)")
    return pos[0], pos[1], res, opts


def vector(text, key):
    m = re.search(r"\n  %s <([^>]*)>" % key, text)
    if not m:
        sys.exit("cycles.py: not a scene gardner-povray wrote (no camera "
                 "%s)" % key)
    return Vector([float(x) for x in m.group(1).split(",")])


def read_pov(path):
    with open(path) as f:
        text = f.read()
    cam = {k: vector(text, k) for k in ("location", "direction", "right",
                                        "up")}
    cam["ortho"] = "orthographic" in text.split("light_source")[0]
    spheres = []
    for m in re.finditer(r"sphere \{ 0, 1 matrix <([^>]*)> \}", text):
        v = [float(x) for x in m.group(1).split(",")]
        # POV-Ray's row-vector matrix: element (i, j) is L[j][i].
        M = Matrix(((v[0], v[3], v[6], v[9]), (v[1], v[4], v[7], v[10]),
                    (v[2], v[5], v[8], v[11]), (0, 0, 0, 1)))
        spheres.append(M)
    light = re.search(r"light_source \{\n  <([^>]*)>\n  color rgb <([^>]*)>"
                      r"\n  parallel point_at <([^>]*)>", text)
    sigma = re.search(r"scattering \{ 1, rgb ([0-9.eE+-]+) \}", text)
    if not spheres or not light or not sigma:
        sys.exit("cycles.py: %s: not a scene gardner-povray wrote" % path)
    at, rgb, to = [Vector([float(x) for x in g.split(",")])
                   for g in light.groups()]
    return cam, spheres, (at - to).normalized(), rgb, float(sigma.group(1))


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)


def add_media(spheres, sigma, segments):
    """The spheres' union as one mesh with a homogeneous scattering medium."""
    parts = bpy.data.collections.new("parts")
    bpy.context.scene.collection.children.link(parts)
    objs = []
    for k, M in enumerate(spheres):
        bpy.ops.mesh.primitive_uv_sphere_add(
            segments=segments, ring_count=max(3, segments // 2), radius=1.0)
        o = bpy.context.active_object
        o.name = "ellipsoid%d" % k
        o.matrix_world = M
        bpy.ops.object.transform_apply(location=True, rotation=True,
                                       scale=True)
        for c in o.users_collection:
            c.objects.unlink(o)
        parts.objects.link(o)
        objs.append(o)
    base = objs[0]
    parts.objects.unlink(base)
    bpy.context.scene.collection.objects.link(base)
    if len(objs) > 1:
        mod = base.modifiers.new("union", "BOOLEAN")
        mod.operation = "UNION"
        mod.solver = "EXACT"
        mod.operand_type = "COLLECTION"
        mod.collection = parts
        bpy.context.view_layer.objects.active = base
        bpy.ops.object.modifier_apply(modifier=mod.name)
    for o in objs[1:]:
        bpy.data.objects.remove(o, do_unlink=True)
    bpy.data.collections.remove(parts)

    mat = bpy.data.materials.new("medium")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    vol = nodes.new("ShaderNodeVolumeScatter")
    vol.inputs["Color"].default_value = (1, 1, 1, 1)
    vol.inputs["Density"].default_value = sigma
    vol.inputs["Anisotropy"].default_value = 0.0
    mat.node_tree.links.new(vol.outputs["Volume"], out.inputs["Volume"])
    mat.cycles.homogeneous_volume = True
    base.data.materials.clear()
    base.data.materials.append(mat)
    return base


def add_sun(L, rgb):
    data = bpy.data.lights.new("sun", "SUN")
    peak = max(rgb)
    data.color = tuple(c / peak for c in rgb)
    data.energy = peak  # W/m², POV-Ray's parallel light of colour rgb
    data.angle = 0.0
    sun = bpy.data.objects.new("sun", data)
    # A sun lamp shines along its -Z: +Z towards the sun.
    sun.rotation_euler = L.to_track_quat("Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(sun)


def add_camera(cam, width, height, reach):
    data = bpy.data.cameras.new("camera")
    d, r, u = cam["direction"], cam["right"], cam["up"]
    data.sensor_fit = "VERTICAL"
    if cam["ortho"]:
        data.type = "ORTHO"
        data.ortho_scale = max(r.length, u.length)
    else:
        data.angle_y = 2 * math.atan(0.5 * u.length / d.length)
    data.clip_start = 0.01
    data.clip_end = reach  # the default 100 would render nothing
    obj = bpy.data.objects.new("camera", data)
    # Blender's camera looks along its -Z with +Y up and +X right.
    R = Matrix((r.normalized(), u.normalized(), -d.normalized())).transposed()
    obj.matrix_world = Matrix.Translation(cam["location"]) @ R.to_4x4()
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.scene.camera = obj


def setup_render(width, height, opts, out):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = opts["samples"]
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.seed = opts["seed"]
    scene.cycles.filter_width = 0.01
    scene.cycles.max_bounces = opts["bounces"]
    scene.cycles.volume_bounces = opts["bounces"]
    scene.cycles.transparent_max_bounces = opts["bounces"]
    scene.cycles.diffuse_bounces = scene.cycles.glossy_bounces = 0
    scene.cycles.transmission_bounces = 0
    scene.cycles.sample_clamp_direct = scene.cycles.sample_clamp_indirect = 0
    if opts["threads"] > 0:
        scene.render.threads_mode = "FIXED"
        scene.render.threads = opts["threads"]
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1
    scene.render.film_transparent = False
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = \
        (0, 0, 0, 1)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0
    scene.world = world
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    s = scene.render.image_settings
    s.file_format = "OPEN_EXR"
    s.color_mode = "RGB"
    s.color_depth = "32"
    s.exr_codec = "ZIP"
    scene.render.filepath = out
    scene.render.use_file_extension = False


def main():
    pov, out, (width, height), opts = parse_args(sys.argv)
    cam, spheres, L, rgb, sigma = read_pov(pov)
    ratio = cam["right"].length / cam["up"].length
    if abs(width / height - ratio) > 1e-3 * ratio:
        sys.exit("cycles.py: --res %dx%d: the .pov's camera has aspect %.4g"
                 % (width, height, ratio))
    clear_scene()
    t0 = time.monotonic()
    add_media(spheres, sigma, opts["segments"])
    print("cycles.py: the union of %d ellipsoids in %.1f s"
          % (len(spheres), time.monotonic() - t0))
    add_sun(L, rgb)
    span = max((M.translation - cam["location"]).length for M in spheres)
    add_camera(cam, width, height, 100 * span + 1e6)
    setup_render(width, height, opts, out)
    bpy.ops.render.render(write_still=True)


main()
