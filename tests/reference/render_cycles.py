"""Renders the reference scenes of tests/reference/scenes with Blender Cycles (CPU).

  nice -n 10 blender -b --factory-startup -t 1 -P render_cycles.py -- [--scenes DIR] [--out DIR]
      [--only NAME[,NAME...]] [--spp-scale F] [--seeds 1,2] [--depth N] [--emitter-sampling on]

--depth (default 64) and --emitter-sampling on (Cycles' own light sampling of emitting meshes,
off by default) are for experiments (README.md); the committed references use the defaults.

For each scene of scenes/manifest.txt it builds a Blender scene from the .gltf file itself (its
own small glTF reader: the same triangles, no importer), maps each material to the Cycles closure
that matches raystream's (README.md), renders every seed and writes refs/NAME.seedS.exr (half
float RGB) and refs/NAME.json (Blender version, every setting that matters, the times). Blender is
z-up and raystream y-up: points map (x, y, z) -> (x, -z, y), a rotation, so windings (the emitting
side) and the camera frame carry over unchanged.
"""
import base64
import json
import math
import os
import struct
import sys
import time

import bpy
from mathutils import Matrix, Vector

HERE = os.path.dirname(os.path.abspath(__file__))


def args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    opts = {"scenes": os.path.join(HERE, "scenes"), "out": os.path.join(HERE, "refs"), "only": None,
            "spp_scale": 1.0, "seeds": [1, 2], "depth": 64, "emitter_sampling": False}
    i = 0
    while i < len(argv):
        key, val = argv[i], argv[i + 1]
        if key == "--scenes":
            opts["scenes"] = val
        elif key == "--out":
            opts["out"] = val
        elif key == "--only":
            opts["only"] = val.split(",")
        elif key == "--spp-scale":
            opts["spp_scale"] = float(val)
        elif key == "--seeds":
            opts["seeds"] = [int(s) for s in val.split(",")]
        elif key == "--depth":
            opts["depth"] = int(val)
        elif key == "--emitter-sampling":
            opts["emitter_sampling"] = val == "on"
        else:
            sys.exit("render_cycles.py: unknown option " + key)
        i += 2
    return opts


def to_blender(p):
    return (p[0], -p[2], p[1])


# ---------------------------------------------------------------- glTF reading (what make_scenes.py writes)


def read_gltf(path):
    with open(path) as f:
        doc = json.load(f)
    blobs = []
    for b in doc["buffers"]:
        uri = b["uri"]
        if uri.startswith("data:"):
            blobs.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            with open(os.path.join(os.path.dirname(path), uri), "rb") as f:
                blobs.append(f.read())

    def accessor(i):
        a = doc["accessors"][i]
        v = doc["bufferViews"][a["bufferView"]]
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[a["type"]]
        fmt = {5126: "f", 5125: "I", 5123: "H"}[a["componentType"]]
        size = struct.calcsize(fmt)
        start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        stride = v.get("byteStride", size * width)
        data = blobs[v["buffer"]]
        return [struct.unpack_from("<%d%s" % (width, fmt), data, start + k * stride) for k in range(a["count"])]
    meshes = []
    for node in doc["scenes"][doc.get("scene", 0)]["nodes"]:
        n = doc["nodes"][node]
        if "matrix" in n and "mesh" in n and n["matrix"] != [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]:
            sys.exit(path + ": mesh nodes must be in world space")
        if "mesh" not in n:
            continue
        for prim in doc["meshes"][n["mesh"]]["primitives"]:
            attrs = prim["attributes"]
            if "NORMAL" in attrs:
                sys.exit(path + ": reference scenes are flat-shaded (no NORMAL)")
            pos = accessor(attrs["POSITION"])
            uv = accessor(attrs["TEXCOORD_0"]) if "TEXCOORD_0" in attrs else None
            idx = [i[0] for i in accessor(prim["indices"])]
            meshes.append((pos, uv, idx, prim["material"]))
    cam_node = next(doc["nodes"][i] for i in doc["scenes"][0]["nodes"] if "camera" in doc["nodes"][i])
    camera = doc["cameras"][cam_node["camera"]]["perspective"]
    return doc, meshes, Matrix([cam_node["matrix"][c::4] for c in range(4)]), camera


# ---------------------------------------------------------------- materials


def classify(m):
    """raystream's glTF rule (src/scene/io/gltf_materials.cpp) for the materials used here."""
    pbr = m.get("pbrMetallicRoughness", {})
    ext = m.get("extensions", {})
    base = pbr.get("baseColorFactor", [1, 1, 1, 1])[:3]
    rough = pbr.get("roughnessFactor", 1.0)
    if pbr.get("metallicFactor", 1.0) >= 0.5:
        if base != [1.0, 1.0, 1.0]:
            sys.exit(m["name"] + ": only F0 = 1 conductors have an exact Cycles match (Glossy BSDF)")
        return "conductor", base, rough
    if ext.get("KHR_materials_transmission", {}).get("transmissionFactor", 0.0) > 0.0:
        if base != [1.0, 1.0, 1.0]:
            sys.exit(m["name"] + ": tinted glass differs (Cycles tints reflection too)")
        return "dielectric", base, rough
    if rough < 1.0:
        sys.exit(m["name"] + ": plastic has no Cycles match (compared with a numerical integral instead)")
    return "diffuse", base, rough


def make_material(m, image, emitter_sampling=False):
    """Cycles nodes for glTF material m; image: the float texture for base colour textures."""
    kind, base, rough = classify(m)
    mat = bpy.data.materials.new(m["name"])
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    if kind == "conductor":
        bsdf = nt.nodes.new("ShaderNodeBsdfGlossy")
        bsdf.distribution = "SHARP" if rough < 0.03 else "GGX"  # single-scatter GGX, no Fresnel
        bsdf.inputs["Color"].default_value = (1, 1, 1, 1)
        bsdf.inputs["Roughness"].default_value = rough  # Cycles squares it: alpha = r^2 as raystream
    elif kind == "dielectric":
        bsdf = nt.nodes.new("ShaderNodeBsdfGlass")
        bsdf.distribution = "SHARP" if rough < 0.03 else "GGX"
        bsdf.inputs["Color"].default_value = (1, 1, 1, 1)
        bsdf.inputs["Roughness"].default_value = rough
        bsdf.inputs["IOR"].default_value = m["extensions"]["KHR_materials_ior"]["ior"]
    else:
        bsdf = nt.nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Roughness"].default_value = 0.0  # Lambert
        bsdf.inputs["Color"].default_value = tuple(base) + (1.0,)
        if "baseColorTexture" in m["pbrMetallicRoughness"]:
            tex = nt.nodes.new("ShaderNodeTexImage")
            tex.image = image
            tex.interpolation = "Linear"
            tex.extension = "REPEAT"
            uv = nt.nodes.new("ShaderNodeUVMap")
            nt.links.new(uv.outputs["UV"], tex.inputs["Vector"])
            mix = nt.nodes.new("ShaderNodeMixRGB")
            mix.blend_type = "MULTIPLY"
            mix.inputs["Fac"].default_value = 1.0
            mix.inputs["Color1"].default_value = tuple(base) + (1.0,)
            nt.links.new(tex.outputs["Color"], mix.inputs["Color2"])
            nt.links.new(mix.outputs["Color"], bsdf.inputs["Color"])
    shader = bsdf.outputs[0]
    emissive = m.get("emissiveFactor", [0, 0, 0])
    if max(emissive) > 0:
        strength = m.get("extensions", {}).get("KHR_materials_emissive_strength", {}).get("emissiveStrength", 1.0)
        em = nt.nodes.new("ShaderNodeEmission")
        em.inputs["Color"].default_value = tuple(emissive) + (1.0,)
        em.inputs["Strength"].default_value = strength
        if not m.get("doubleSided", False):
            # raystream: one-sided emitters emit on the side of the vertex winding only. Cycles
            # emits on both sides; strength * (1 - Backfacing) cuts the back.
            geo = nt.nodes.new("ShaderNodeNewGeometry")
            front = nt.nodes.new("ShaderNodeMath")
            front.operation = "SUBTRACT"
            front.inputs[0].default_value = 1.0
            nt.links.new(geo.outputs["Backfacing"], front.inputs[1])
            scaled = nt.nodes.new("ShaderNodeMath")
            scaled.operation = "MULTIPLY"
            scaled.inputs[1].default_value = strength
            nt.links.new(front.outputs[0], scaled.inputs[0])
            nt.links.new(scaled.outputs[0], em.inputs["Strength"])
        addn = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(shader, addn.inputs[0])
        nt.links.new(em.outputs[0], addn.inputs[1])
        shader = addn.outputs[0]
        # Cycles' own light sampling of mesh emitters is off: with it, Cycles 3.4 came out 1 %
        # dark against the exact polygon formula (issue 19); emitters are then found by BSDF
        # sampling alone, which is unbiased.
        mat.cycles.sample_as_light = emitter_sampling
    nt.links.new(shader, out.inputs["Surface"])
    return mat, kind


# ---------------------------------------------------------------- world


def make_world(lighting, scenes_dir):
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    nt = world.node_tree
    nt.nodes.clear()
    bg = nt.nodes.new("ShaderNodeBackground")
    out = nt.nodes.new("ShaderNodeOutputWorld")
    nt.links.new(bg.outputs[0], out.inputs["Surface"])
    kind, *rest = lighting.split(":")
    if kind == "none":
        bg.inputs["Color"].default_value = (0, 0, 0, 1)
        bg.inputs["Strength"].default_value = 0.0
        world.cycles.sampling_method = "NONE"
    elif kind == "sky":
        bg.inputs["Color"].default_value = (1, 1, 1, 1)
        bg.inputs["Strength"].default_value = float(rest[0])
    elif kind == "env":
        img = bpy.data.images.load(os.path.join(scenes_dir, rest[0]))
        img.colorspace_settings.name = "Linear"
        tex = nt.nodes.new("ShaderNodeTexEnvironment")
        tex.image = img
        tex.projection = "EQUIRECTANGULAR"
        tex.interpolation = "Closest"  # raystream looks up the nearest pixel
        # raystream: u = atan2(x, -z) / 2pi + 0.5 (y up); Cycles: u = -atan2(y, x) / 2pi + 0.5
        # (z up). With (x, y, z) -> (x, -z, y) the two differ by a quarter turn about +z.
        coord = nt.nodes.new("ShaderNodeTexCoord")
        mapping = nt.nodes.new("ShaderNodeMapping")
        mapping.vector_type = "VECTOR"
        mapping.inputs["Rotation"].default_value = (0.0, 0.0, -math.pi / 2)
        nt.links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
        nt.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
        nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
        bg.inputs["Strength"].default_value = float(rest[1])
    else:
        sys.exit("manifest: unknown lighting " + lighting)
    return world


# ---------------------------------------------------------------- scene and settings


def build_scene(name, width, height, lighting, scenes_dir, threads, depth, emitter_sampling):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    doc, meshes, cam_matrix, cam = read_gltf(os.path.join(scenes_dir, name + ".gltf"))
    image = None
    if "images" in doc:
        # the linear float copy of the PNG texels (make_scenes.py): Cycles then interpolates
        # linear values, as raystream does
        image = bpy.data.images.load(os.path.join(scenes_dir, "texture_linear.exr"))
        image.colorspace_settings.name = "Linear"
    materials = [make_material(m, image, emitter_sampling) for m in doc["materials"]]
    for k, (pos, uv, idx, mat) in enumerate(meshes):
        me = bpy.data.meshes.new("%s_%d" % (name, k))
        me.from_pydata([to_blender(p) for p in pos], [], [idx[i:i + 3] for i in range(0, len(idx), 3)])
        if uv is not None:
            layer = me.uv_layers.new(name="UVMap")
            for loop in me.loops:
                u, v = uv[loop.vertex_index]
                layer.data[loop.index].uv = (u, 1.0 - v)  # glTF v runs down the image, Blender's up
        me.materials.append(materials[mat][0])
        for poly in me.polygons:
            poly.use_smooth = False
        me.validate()
        if len(me.polygons) * 3 != len(idx):
            sys.exit("%s: Blender dropped triangles of mesh %d" % (name, k))
        ob = bpy.data.objects.new(me.name, me)
        ob.cycles.shadow_terminator_geometry_offset = 0.0
        ob.cycles.shadow_terminator_offset = 0.0
        scene.collection.objects.link(ob)

    camd = bpy.data.cameras.new("camera")
    camd.sensor_fit = "VERTICAL"
    camd.angle_y = cam["yfov"]
    camd.clip_start = 1e-4
    camd.clip_end = 1e5
    camo = bpy.data.objects.new("camera", camd)
    # the camera frame (right, up, back, eye) of the glTF node, rotated to z-up
    r = Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))
    camo.matrix_world = r @ cam_matrix
    scene.collection.objects.link(camo)
    scene.camera = camo
    scene.world = make_world(lighting, scenes_dir)

    rd = scene.render
    rd.engine = "CYCLES"
    rd.resolution_x, rd.resolution_y, rd.resolution_percentage = width, height, 100
    rd.pixel_aspect_x = rd.pixel_aspect_y = 1.0
    rd.film_transparent = False
    rd.use_compositing = False
    rd.use_sequencer = False
    rd.dither_intensity = 0.0
    rd.threads_mode = "FIXED"
    rd.threads = threads
    rd.use_stamp = False
    rd.metadata_input = "SCENE"
    for attr in dir(rd):
        if attr.startswith("use_stamp_"):
            setattr(rd, attr, False)
    rd.image_settings.file_format = "OPEN_EXR"
    rd.image_settings.color_mode = "RGB"
    rd.image_settings.color_depth = "16"  # half: its 2^-11 rounding is far below the noise, a third of the size
    rd.image_settings.exr_codec = "PIZ"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0

    c = scene.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = depth
    c.transparent_max_bounces = depth
    c.volume_bounces = 0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.light_sampling_threshold = 0.0
    c.min_light_bounces = 0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0  # one pixel: uniform positions over the pixel, as raystream
    c.use_animated_seed = False
    c.film_exposure = 1.0
    c.use_fast_gi = False
    return scene, [k for _, k in materials]


SETTINGS = ["use_adaptive_sampling", "use_denoising", "max_bounces", "diffuse_bounces", "glossy_bounces",
            "transmission_bounces", "transparent_max_bounces", "volume_bounces", "sample_clamp_direct",
            "sample_clamp_indirect", "blur_glossy", "caustics_reflective", "caustics_refractive",
            "light_sampling_threshold", "min_light_bounces", "pixel_filter_type", "filter_width",
            "sampling_pattern", "scrambling_distance", "film_exposure"]


def main():
    o = args()
    try:  # Blender's own -t N (threads), before the "--"
        threads = int(sys.argv[sys.argv.index("-t") + 1])
    except (ValueError, IndexError):
        threads = 1
    os.makedirs(o["out"], exist_ok=True)
    with open(os.path.join(o["scenes"], "manifest.txt")) as f:
        rows = [line.split() for line in f if line.strip() and not line.startswith("#")]
    for name, w, h, lighting, cycles_spp, _ in rows:
        if o["only"] and name not in o["only"]:
            continue
        spp = max(1, int(int(cycles_spp) * o["spp_scale"]))
        meta = {"scene": name + ".gltf", "blender": bpy.app.version_string, "engine": "CYCLES", "device": "CPU",
                "resolution": [int(w), int(h)], "lighting": lighting, "samples_per_seed": spp, "threads": threads,
                "seeds": o["seeds"], "view_transform": "Standard", "look": "None", "output": "OpenEXR half float RGB, PIZ",
                "emitters_sample_as_light": o["emitter_sampling"], "shadow_terminator_offsets": 0.0, "renders": []}
        for seed in o["seeds"]:
            scene, kinds = build_scene(name, int(w), int(h), lighting, o["scenes"], threads, o["depth"],
                                       o["emitter_sampling"])
            scene.cycles.samples = spp
            scene.cycles.seed = seed
            path = os.path.join(o["out"], "%s.seed%d.exr" % (name, seed))
            scene.render.filepath = path
            t0 = time.time()
            bpy.ops.render.render(write_still=True)
            dt = time.time() - t0
            meta["renders"].append({"seed": seed, "file": os.path.basename(path), "seconds": round(dt, 1)})
            meta["materials"] = kinds
            meta["cycles"] = {k: getattr(scene.cycles, k) for k in SETTINGS}
            print("render_cycles: %s seed %d, %d spp: %.1f s" % (name, seed, spp, dt), flush=True)
        with open(os.path.join(o["out"], name + ".json"), "w") as f:
            json.dump(meta, f, indent=1, sort_keys=True)
            f.write("\n")


main()
