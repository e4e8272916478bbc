#!/usr/bin/env python3
"""Builds the radiometric reference scenes (glTF 2.0 + .bin, a PNG texture, an EXR environment)
into tests/reference/scenes/ and the manifest both renderers read (scenes/manifest.txt).

Plain Python 3, no third-party modules: the PNG and the EXR are written here. Every scene is
flat-shaded triangles (no normals in the files: both renderers shade with the geometric normal),
placed in world space (identity nodes), free of coplanar overlapping faces, with materials whose
raystream closure has an exact Cycles 3.4 counterpart (render_cycles.py maps them; README.md lists
the correspondences and their limits). Usage: python3 make_scenes.py [OUT_DIR]
"""
import json
import math
import os
import struct
import sys
import zlib

# ---------------------------------------------------------------- small vector helpers


def add(a, b): return (a[0] + b[0], a[1] + b[1], a[2] + b[2])
def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def mul(a, s): return (a[0] * s, a[1] * s, a[2] * s)
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def normalize(a): return mul(a, 1.0 / math.sqrt(dot(a, a)))


# ---------------------------------------------------------------- meshes


class Mesh:
    """Indexed triangles of one material; uvs optional (one per vertex)."""

    def __init__(self, material):
        self.material = material
        self.positions, self.uvs, self.indices = [], [], []

    def vertex(self, p, uv=None):
        self.positions.append(tuple(float(x) for x in p))
        if uv is not None:
            self.uvs.append((float(uv[0]), float(uv[1])))
        return len(self.positions) - 1

    def quad(self, p0, p1, p2, p3):
        """Counter-clockwise p0..p3 seen from the front (the normal is (p1-p0) x (p2-p0)).
        uv (0,0) at p0, (1,0) at p1, (1,1) at p2: glTF's v runs down the image."""
        i = [self.vertex(p, uv) for p, uv in zip((p0, p1, p2, p3), ((0, 0), (1, 0), (1, 1), (0, 1)))]
        self.indices += [i[0], i[1], i[2], i[0], i[2], i[3]]


def quad_mesh(material, p0, p1, p2, p3):
    m = Mesh(material)
    m.quad(p0, p1, p2, p3)
    return m


def rect(material, center, right, up):
    """Rectangle center +- right +- up, front side along right x up."""
    c, r, u = center, right, up
    return quad_mesh(material, sub(sub(c, r), u), sub(add(c, r), u), add(add(c, r), u), add(sub(c, r), u))


def box(material, center, size, angle_deg, bottom=False):
    """Box standing on y = center.y - size.y/2, turned about +y by angle_deg; outward faces.
    The bottom face is left out unless asked for (it would lie on the floor)."""
    a = math.radians(angle_deg)
    ex = (math.cos(a) * size[0] / 2, 0.0, -math.sin(a) * size[0] / 2)
    ez = (math.sin(a) * size[2] / 2, 0.0, math.cos(a) * size[2] / 2)
    ey = (0.0, size[1] / 2, 0.0)

    def corner(sx, sy, sz):
        return add(add(add(center, mul(ex, sx)), mul(ey, sy)), mul(ez, sz))
    m = Mesh(material)
    faces = [  # (three axes as signs) counter-clockwise seen from outside
        [(-1, 1, 1), (1, 1, 1), (1, 1, -1), (-1, 1, -1)],      # top (+y)
        [(-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)],      # +z
        [(1, -1, -1), (-1, -1, -1), (-1, 1, -1), (1, 1, -1)],  # -z
        [(1, -1, 1), (1, -1, -1), (1, 1, -1), (1, 1, 1)],      # +x
        [(-1, -1, -1), (-1, -1, 1), (-1, 1, 1), (-1, 1, -1)],  # -x
    ]
    if bottom:
        faces.append([(-1, -1, -1), (1, -1, -1), (1, -1, 1), (-1, -1, 1)])
    for f in faces:
        m.quad(*[corner(*s) for s in f])
    return m


def sphere(material, center, radius, segments=64, rings=32):
    """UV sphere: closed, outward winding, triangles at the poles; u = azimuth, v = polar angle
    (v = 0 at the top, as glTF's image rows). The seam duplicates vertices for the uvs."""
    m = Mesh(material)
    grid = []
    for j in range(rings + 1):
        theta = math.pi * j / rings
        # exact poles (sin(pi) is not 0) and a seam whose two columns are bit-identical, so the
        # mesh is closed: a ray leaving glass through a crack would skip its refraction
        st = 0.0 if j in (0, rings) else math.sin(theta)
        ct = 1.0 if j == 0 else -1.0 if j == rings else math.cos(theta)
        row = []
        for i in range(segments + 1):
            phi = 2.0 * math.pi * (i % segments) / segments
            d = (st * math.sin(phi), ct, st * math.cos(phi))
            row.append(m.vertex(add(center, mul(d, radius)), (i / segments, j / rings)))
        grid.append(row)
    for j in range(rings):
        for i in range(segments):
            a, b = grid[j][i], grid[j][i + 1]
            c, d = grid[j + 1][i], grid[j + 1][i + 1]
            # a-b on the upper ring, c-d below; counter-clockwise from outside: a, c, d and a, d, b.
            # At the top ring a and b are both the pole (a, d, b would have no area), at the
            # bottom ring c and d are.
            if j < rings - 1:
                m.indices += [a, c, d]
            if j > 0:
                m.indices += [a, d, b]
    return m


# ---------------------------------------------------------------- materials (glTF metallic-roughness)


def lambert(name, albedo, texture=None):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(albedo) + [1.0], "metallicFactor": 0.0,
                                                 "roughnessFactor": 1.0}}
    if texture is not None:
        m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
    return m


def conductor_f0_1(name, roughness):
    """GGX conductor with F0 = 1 (Schlick F = 1 at every angle): Cycles' Glossy BSDF (GGX)."""
    return {"name": name, "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 1.0,
                                                   "roughnessFactor": roughness}}


def glass(name, roughness, ior=1.5):
    return {"name": name,
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0,
                                     "roughnessFactor": roughness},
            "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0},
                           "KHR_materials_ior": {"ior": ior}}}


def emitter(name, albedo, color, strength, two_sided):
    """Lambert base plus emission color * strength; glTF doubleSided = two-sided emitter."""
    return {"name": name, "doubleSided": two_sided,
            "pbrMetallicRoughness": {"baseColorFactor": list(albedo) + [1.0], "metallicFactor": 0.0,
                                     "roughnessFactor": 1.0},
            "emissiveFactor": list(color),
            "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": strength}}}


# ---------------------------------------------------------------- writers


def look_at_matrix(eye, target, up):
    """glTF camera node matrix (column-major): the camera looks down its local -z, +y up."""
    f = normalize(sub(target, eye))
    r = normalize(cross(f, up))
    u = cross(r, f)
    back = mul(f, -1.0)
    return [r[0], r[1], r[2], 0.0, u[0], u[1], u[2], 0.0, back[0], back[1], back[2], 0.0, eye[0], eye[1], eye[2], 1.0]


def write_gltf(path, meshes, materials, camera, textures=(), bin_name=None):
    """One node and one primitive per mesh, then the camera node. textures: PNG file names
    (one texture per image, default sampler: linear filtering, repeat). Scenes of the same
    geometry may share bin_name (the buffer holds geometry only)."""
    bin_name = bin_name or os.path.splitext(os.path.basename(path))[0] + ".bin"
    blob = bytearray()
    views, accessors, gl_meshes, nodes = [], [], [], []

    def push(data, target, count, comp, kind, bounds=None):
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob.extend(data)
        acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": kind}
        if bounds:
            acc["min"], acc["max"] = bounds
        accessors.append(acc)
        return len(accessors) - 1

    names = [m["name"] for m in materials]
    for k, mesh in enumerate(meshes):
        pos = b"".join(struct.pack("<3f", *p) for p in mesh.positions)
        lo = [min(p[a] for p in mesh.positions) for a in range(3)]
        hi = [max(p[a] for p in mesh.positions) for a in range(3)]
        attrs = {"POSITION": push(pos, 34962, len(mesh.positions), 5126, "VEC3", (lo, hi))}
        if textures and mesh.uvs:
            attrs["TEXCOORD_0"] = push(b"".join(struct.pack("<2f", *t) for t in mesh.uvs), 34962, len(mesh.uvs),
                                       5126, "VEC2")
        short = len(mesh.positions) < 65536
        idx = push(struct.pack("<%d%s" % (len(mesh.indices), "H" if short else "I"), *mesh.indices), 34963,
                   len(mesh.indices), 5123 if short else 5125, "SCALAR")
        gl_meshes.append({"name": "%s_%d" % (mesh.material, k),
                          "primitives": [{"attributes": attrs, "indices": idx, "material": names.index(mesh.material)}]})
        nodes.append({"mesh": k})
    eye, target, up, vfov_deg, aspect = camera
    nodes.append({"camera": 0, "matrix": look_at_matrix(eye, target, up)})
    doc = {
        "asset": {"version": "2.0", "generator": "raystream tests/reference/make_scenes.py"},
        "extensionsUsed": sorted({e for m in materials for e in m.get("extensions", {})}),
        "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": gl_meshes,
        "materials": materials,
        "cameras": [{"type": "perspective", "perspective": {"yfov": math.radians(vfov_deg), "aspectRatio": aspect,
                                                              "znear": 1e-3}}],
        "buffers": [{"uri": bin_name, "byteLength": len(blob)}], "bufferViews": views, "accessors": accessors,
    }
    if not doc["extensionsUsed"]:
        del doc["extensionsUsed"]
    if textures:
        doc["images"] = [{"uri": t} for t in textures]
        doc["textures"] = [{"source": i} for i in range(len(textures))]
    with open(path, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    with open(os.path.join(os.path.dirname(path), bin_name), "wb") as f:
        f.write(blob)


def write_png(path, width, height, rgb8):
    """8-bit RGB PNG; rgb8 is row-major from the top row, 3 ints per pixel."""
    raw = bytearray()
    for y in range(height):
        raw.append(0)
        raw.extend(bytes(rgb8[3 * width * y:3 * width * (y + 1)]))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


def write_exr(path, width, height, rgb):
    """Uncompressed 32-bit float RGB scanline OpenEXR; rgb is row-major from the top row."""
    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data
    chans = b"".join(c + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
    box = struct.pack("<4i", 0, 0, width - 1, height - 1)
    header = (struct.pack("<ii", 20000630, 2) + attr("channels", "chlist", chans) +
              attr("compression", "compression", b"\0") + attr("dataWindow", "box2i", box) +
              attr("displayWindow", "box2i", box) + attr("lineOrder", "lineOrder", b"\0") +
              attr("pixelAspectRatio", "float", struct.pack("<f", 1.0)) +
              attr("screenWindowCenter", "v2f", struct.pack("<2f", 0.0, 0.0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0")
    line_bytes = 3 * 4 * width
    first = len(header) + 8 * height
    offsets = b"".join(struct.pack("<Q", first + y * (8 + line_bytes)) for y in range(height))
    lines = bytearray()
    for y in range(height):
        row = rgb[3 * width * y:3 * width * (y + 1)]
        lines += struct.pack("<ii", y, line_bytes)
        for c in (2, 1, 0):  # B, G, R: channels in alphabetical order
            lines += struct.pack("<%df" % width, *row[c::3])
    with open(path, "wb") as f:
        f.write(header + offsets + lines)


def srgb_to_linear(c):
    c /= 255.0
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


# ---------------------------------------------------------------- the scenes

# Camera of the open scenes: (eye, target, up, vfov in degrees); 320x240 images.
OPEN_CAMERA = ((0.0, 1.7, 5.2), (0.0, 0.55, 0.0), (0.0, 1.0, 0.0), 36.0)
GROUND = lambert("ground", (0.55, 0.5, 0.45))
RED = lambert("red", (0.7, 0.12, 0.08))


def ground_plane():
    return quad_mesh("ground", (-6, 0, 6), (6, 0, 6), (6, 0, -6), (-6, 0, -6))


def closure_scene(material, spheres):
    """A row of three spheres of one closure and a small red Lambert sphere in front of them, on
    a Lambert ground plane: the closure shows the plane, the red sphere and the sky."""
    meshes = [ground_plane()]
    for center, radius in spheres:
        meshes.append(sphere(material["name"], center, radius))
    meshes.append(sphere("red", (0.35, 0.28, 1.3), 0.28, 48, 24))
    return meshes, [GROUND, RED, material]


SPHERES = [((-1.45, 0.6, -0.2), 0.6), ((0.0, 0.75, -0.5), 0.75), ((1.45, 0.6, -0.2), 0.6)]


CLOSURE_SCENES = ("lambert", "ggx-r10", "ggx-r30", "glass-smooth", "glass-rough")


def scene_closures():
    out = {}
    out["lambert"] = (*closure_scene(lambert("white", (0.8, 0.8, 0.8)), SPHERES), OPEN_CAMERA)
    out["ggx-r10"] = (*closure_scene(conductor_f0_1("ggx_r10", 0.10), SPHERES), OPEN_CAMERA)
    out["ggx-r30"] = (*closure_scene(conductor_f0_1("ggx_r30", 0.30), SPHERES), OPEN_CAMERA)
    out["glass-smooth"] = (*closure_scene(glass("glass_smooth", 0.0), SPHERES), OPEN_CAMERA)
    out["glass-rough"] = (*closure_scene(glass("glass_r10", 0.10), SPHERES), OPEN_CAMERA)
    return out


def scene_cornell():
    """Cornell-style box [-1,1] x [0,2] x [-1,1], open at +z, with a one-sided 0.8 x 0.8 light
    filling a hole in the ceiling (no overlapping faces) and two white boxes."""
    white, red, green = (0.73, 0.73, 0.73), (0.63, 0.065, 0.05), (0.14, 0.45, 0.091)
    mats = [lambert("wall_white", white), lambert("wall_red", red), lambert("wall_green", green),
            lambert("box_white", white), emitter("light", (0.78, 0.78, 0.78), (1.0, 0.75, 0.45), 8.0, False)]
    h = 0.4  # half size of the light
    meshes = [
        quad_mesh("wall_white", (-1, 0, 1), (1, 0, 1), (1, 0, -1), (-1, 0, -1)),     # floor, up
        quad_mesh("wall_white", (-1, 0, -1), (1, 0, -1), (1, 2, -1), (-1, 2, -1)),   # back wall, +z
        quad_mesh("wall_red", (-1, 0, 1), (-1, 0, -1), (-1, 2, -1), (-1, 2, 1)),     # left wall, +x
        quad_mesh("wall_green", (1, 0, -1), (1, 0, 1), (1, 2, 1), (1, 2, -1)),       # right wall, -x
        # ceiling (facing down) around the hole of the light
        quad_mesh("wall_white", (-1, 2, -1), (1, 2, -1), (1, 2, -h), (-1, 2, -h)),
        quad_mesh("wall_white", (-1, 2, h), (1, 2, h), (1, 2, 1), (-1, 2, 1)),
        quad_mesh("wall_white", (-1, 2, -h), (-h, 2, -h), (-h, 2, h), (-1, 2, h)),
        quad_mesh("wall_white", (h, 2, -h), (1, 2, -h), (1, 2, h), (h, 2, h)),
        quad_mesh("light", (-h, 2, -h), (h, 2, -h), (h, 2, h), (-h, 2, h)),
        box("box_white", (-0.35, 0.6, -0.3), (0.6, 1.2, 0.6), 18.0),
        box("box_white", (0.4, 0.3, 0.35), (0.6, 0.6, 0.6), -17.0),
    ]
    camera = ((0.0, 1.0, 3.6), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0), 38.0)
    return meshes, mats, camera


def scene_textured():
    """A textured ground and a textured sphere (same image) under the white sky."""
    mats = [lambert("textured", (1.0, 1.0, 1.0), texture=0), lambert("textured_tint", (0.9, 0.8, 0.7), texture=0)]
    ground = Mesh("textured")
    # four repeats of the texture over the ground (uv 0..4): checks repeat wrapping too
    s = 3.0
    i = [ground.vertex(p, uv) for p, uv in
         zip(((-s, 0, s), (s, 0, s), (s, 0, -s), (-s, 0, -s)), ((0, 4), (4, 4), (4, 0), (0, 0)))]
    ground.indices += [i[0], i[1], i[2], i[0], i[2], i[3]]
    meshes = [ground, sphere("textured_tint", (0.2, 0.8, -0.3), 0.8)]
    return meshes, mats, OPEN_CAMERA


def texture_pixels(n=16):
    """n x n sRGB texels: a checker of two colours whose red rises left to right and blue top to
    bottom, so flips and channel swaps change the image."""
    px = []
    for y in range(n):
        for x in range(n):
            on = (x // 2 + y // 2) % 2
            r = 40 + 200 * x // (n - 1)
            g = 200 if on else 60
            b = 30 + 180 * y // (n - 1)
            px += [r, g, b] if on else [r // 3, g, b // 2]
    return px


def env_pixels(width=128, height=64):
    """Equirectangular radiance in raystream's convention (+y up, row 0 at the zenith, u =
    atan2(x, -z) / 2pi + 0.5): a blue-to-white sky, a brown ground, a warm sun disc (front
    right, 35 degrees up) and a green patch on the left horizon, so any rotation or flip shows."""
    sun = normalize((0.55, math.sin(math.radians(35)), 0.35))
    patch = normalize((-1.0, 0.05, -0.3))
    rgb = []
    for j in range(height):
        theta = math.pi * (j + 0.5) / height
        for i in range(width):
            phi = 2.0 * math.pi * ((i + 0.5) / width - 0.5)
            d = (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))
            if d[1] > 0:
                t = d[1]
                c = (0.9 - 0.6 * t, 1.0 - 0.4 * t, 1.2)
            else:
                c = (0.35, 0.25, 0.15)
            if dot(d, sun) > math.cos(math.radians(7)):
                c = (40.0, 30.0, 18.0)
            elif dot(d, patch) > math.cos(math.radians(15)):
                c = (0.1, 1.5, 0.2)
            rgb += c
    return rgb


def scene_envmap():
    mats = [GROUND, lambert("white", (0.8, 0.8, 0.8)), conductor_f0_1("ggx_r10", 0.10)]
    meshes = [ground_plane(), sphere("white", (-0.8, 0.7, -0.2), 0.7), sphere("ggx_r10", (0.9, 0.7, -0.4), 0.7)]
    return meshes, mats, OPEN_CAMERA


def scene_emitters():
    """A floor and a back wall lit only by two emitting panels: a one-sided one (left) turned so
    the camera sees its dark back and its light falls on the wall, and a two-sided one (right)."""
    mats = [lambert("wall", (0.7, 0.7, 0.7)),
            emitter("one_sided", (0.5, 0.5, 0.5), (1.0, 0.85, 0.6), 4.0, False),
            emitter("two_sided", (0.5, 0.5, 0.5), (0.6, 0.8, 1.0), 4.0, True)]
    meshes = [quad_mesh("wall", (-4, 0, 3), (4, 0, 3), (4, 0, -2), (-4, 0, -2)),
              quad_mesh("wall", (-4, 0, -2), (4, 0, -2), (4, 3, -2), (-4, 3, -2))]
    # panel normals: one-sided faces back-left (away from the camera), two-sided faces front-right
    for name, center, normal in (("one_sided", (-1.1, 0.95, 0.0), (-0.5, 0.0, -1.0)),
                                 ("two_sided", (1.1, 0.95, 0.0), (1.0, 0.0, 1.0))):
        n = normalize(normal)
        right = mul(normalize(cross((0.0, 1.0, 0.0), n)), 0.45)
        meshes.append(rect(name, center, right, (0.0, 0.55, 0.0)))
    camera = ((0.0, 1.6, 5.0), (0.0, 0.8, 0.0), (0.0, 1.0, 0.0), 45.0)
    return meshes, mats, camera


# Manifest columns: name, width, height, lighting (sky:SCALE = uniform sky, env:FILE:SCALE =
# equirectangular map, none = the scene's emitters only), Cycles spp per seed (2 seeds), raystream
# spp per seed in the CTest (8 seeds). 1000+ blocks of 8x8 pixels per image: with a few hundred,
# "at most 1 % beyond 3 sigma" is 3 blocks, which noise alone exceeds now and then. render_cycles.py and tests/reference/cycles_reference_test.cpp read it.
MANIFEST = [
    ("cornell", 256, 256, "none", 2048, 4),
    ("lambert", 320, 240, "sky:1", 1024, 2),
    ("ggx-r10", 320, 240, "sky:1", 1024, 2),
    ("ggx-r30", 320, 240, "sky:1", 1024, 2),
    ("glass-smooth", 320, 240, "sky:1", 2048, 4),
    ("glass-rough", 320, 240, "sky:1", 2048, 4),
    ("textured", 320, 240, "sky:1", 1024, 2),
    ("envmap", 320, 240, "env:envmap.exr:1", 1024, 4),
    ("emitters", 320, 240, "none", 2048, 4),
]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenes")
    os.makedirs(out, exist_ok=True)
    scenes = scene_closures()
    scenes["cornell"] = scene_cornell()
    scenes["textured"] = scene_textured()
    scenes["envmap"] = scene_envmap()
    scenes["emitters"] = scene_emitters()
    res = {name: (w, h) for name, w, h, *_ in MANIFEST}
    for name, (meshes, mats, cam) in scenes.items():
        w, h = res[name]
        textures = ("texture.png",) if name == "textured" else ()
        shared = "closures.bin" if name in CLOSURE_SCENES else None
        write_gltf(os.path.join(out, name + ".gltf"), meshes, mats, (*cam, w / h), textures, shared)
    n = 16
    px = texture_pixels(n)
    write_png(os.path.join(out, "texture.png"), n, n, px)
    # The same texels, linear, for Cycles: it interpolates 8-bit sRGB images before decoding
    # them (svm/image.h), raystream decodes first; a float image makes both interpolate linear values.
    write_exr(os.path.join(out, "texture_linear.exr"), n, n, [srgb_to_linear(c) for c in px])
    write_exr(os.path.join(out, "envmap.exr"), 128, 64, env_pixels(128, 64))
    with open(os.path.join(out, "manifest.txt"), "w") as f:
        f.write("# name width height lighting cycles_spp raystream_spp (written by make_scenes.py)\n")
        for row in MANIFEST:
            f.write(" ".join(str(x) for x in row) + "\n")
    print("wrote %d scenes to %s" % (len(scenes), out))


if __name__ == "__main__":
    main()
