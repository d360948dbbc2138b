#!/usr/bin/env python3
"""Writes the generated seed corpora under fuzz/corpus/ (PFM, mesh). Run from anywhere;
the EXR seeds come from fuzz_make_exr_seeds (fuzz/make_exr_seeds.cpp) and the style seeds
are copies of styles/*.json and tests/data/styles/*.json. Keep every seed small (< 4 KiB):
libFuzzer mutates small inputs far better."""
import os, shutil, struct, glob

root = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(root)


def out(target, name, data):
    d = os.path.join(root, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# --- styles: the presets and the test styles
for src in sorted(glob.glob(os.path.join(repo, "styles", "*.json")) +
                  glob.glob(os.path.join(repo, "tests", "data", "styles", "*.json"))):
    out("style", os.path.basename(src), open(src, "rb").read())
out("style", "minimal.json", b'{"version": 1, "layers": []}\n')

# --- PFM: little and big endian, 1 and 3 channels, padded, odd whitespace
def pfm(sig, w, h, scale, values, sep=b"\n", tail=b""):
    ch = 3 if sig == b"PF" else 1
    assert len(values) == w * h * ch
    fmt = ("<" if scale < 0 else ">") + "f" * len(values)
    return sig + sep + b"%d %d" % (w, h) + sep + (b"%g" % scale) + b"\n" + struct.pack(fmt, *values) + tail

normal = []
for i in range(4 * 3):
    normal += [0.0, 0.0, 1.0] if i % 5 else [0.6, 0.0, 0.8]
out("pfm", "rgb_le_4x3.pfm", pfm(b"PF", 4, 3, -1.0, normal))
out("pfm", "rgb_be_2x2.pfm", pfm(b"PF", 2, 2, 1.0, [0.0, 0.0, 1.0] * 4))
out("pfm", "grey_le_3x2.pfm", pfm(b"Pf", 3, 2, -1.0, [0.5, 1.0, 0.0, 0.25, 1.0, 0.75]))
out("pfm", "grey_be_1x1_padded.pfm", pfm(b"Pf", 1, 1, 2.5, [1.0], sep=b" ", tail=b"\0\0\0\0pad"))
out("pfm", "nan_normal_1x2.pfm", pfm(b"PF", 1, 2, -1.0, [float("nan"), 0.0, 1.0, 0.0, 0.0, 1.0]))
out("pfm", "truncated.pfm", pfm(b"PF", 8, 8, -1.0, [0.0, 0.0, 1.0] * 64)[:40])
out("pfm", "huge_header.pfm", b"PF\n100000 100000\n-1\n")

# --- meshes: first byte = index in fuzz_mesh.cpp's kExtensions, then the file
EXT = [".obj", ".ply", ".stl", ".off", ".gltf", ".glb", ".fbx", ".dae", ".3ds", ".blend", ".ogex", ".x", "", ".OBJ"]

def mesh(name, ext, data):
    out("mesh", name, bytes([EXT.index(ext)]) + data)

mesh("tri.obj", ".obj", b"# one triangle\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n")
mesh("quad.obj", ".obj", b"o quad\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n")
mesh("tri_ascii.ply", ".ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
     b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
mesh("tri_binary.ply", ".ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
     b"property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
     + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2))
mesh("tri_ascii.stl", ".stl", b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
     b"endloop\nendfacet\nendsolid t\n")
mesh("tri_binary.stl", ".stl", b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12f", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\0\0")
mesh("tri.off", ".off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
mesh("huge.off", ".off", b"OFF\n3 353000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
import base64
gltf = (b'{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],'
        b'"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],'
        b'"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],'
        b'"bufferViews":[{"buffer":0,"byteLength":36}],'
        b'"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,' + base64.b64encode(positions) + b'"}]}')
mesh("tri.gltf", ".gltf", gltf)
json_chunk = gltf.replace(b',"uri":"data:application/octet-stream;base64,' + base64.b64encode(positions) + b'"', b"")
json_chunk += b" " * (-len(json_chunk) % 4)
glb = struct.pack("<I4s", len(json_chunk), b"JSON") + json_chunk + struct.pack("<I4s", len(positions), b"BIN\0") + positions
mesh("tri.glb", ".glb", struct.pack("<4sII", b"glTF", 2, 12 + len(glb)) + glb)
mesh("tri.fbx", ".fbx", b"; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
     b"Objects:  {\n\tGeometry: 1, \"Geometry::tri\", \"Mesh\" {\n\t\tVertices: *9 {\n\t\t\ta: 0,0,0,1,0,0,0,1,0\n\t\t}\n"
     b"\t\tPolygonVertexIndex: *3 {\n\t\t\ta: 0,1,-3\n\t\t}\n\t}\n\tModel: 2, \"Model::tri\", \"Mesh\" {\n\t}\n}\n"
     b"Connections:  {\n\tC: \"OO\",1,2\n\tC: \"OO\",2,0\n}\n")
mesh("tri.dae", ".dae", b'<?xml version="1.0"?>\n<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">\n'
     b'<library_geometries><geometry id="g"><mesh>\n<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>\n'
     b'<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/>'
     b'<param name="Z" type="float"/></accessor></technique_common></source>\n<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>\n'
     b'<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>\n</mesh></geometry></library_geometries>\n'
     b'<library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>\n'
     b'<scene><instance_visual_scene url="#s"/></scene>\n</COLLADA>\n')
# 3DS: main chunk > editor chunk > object "t" > triangle mesh: vertices, faces
def chunk(cid, body):
    return struct.pack("<HI", cid, 6 + len(body)) + body
verts = chunk(0x4110, struct.pack("<H", 3) + positions)
faces = chunk(0x4120, struct.pack("<H4H", 1, 0, 1, 2, 0))
obj = chunk(0x4000, b"t\0" + chunk(0x4100, verts + faces))
mesh("tri.3ds", ".3ds", chunk(0x4D4D, chunk(0x0002, struct.pack("<I", 3)) + chunk(0x3D3D, obj)))
mesh("header.blend", ".blend", b"BLENDER-v280" + b"REND" + struct.pack("<ii", 8, 0) + b"\0" * 16 + b"ENDB" + b"\0" * 20)
# not allowed: must be refused by extension before Assimp sees it (OpenGEX was sniffed in the probe)
mesh("metric.ogex", ".ogex", b'Metric {float {1}}\n')
mesh("noext", "", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
mesh("upper.OBJ", ".OBJ", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
