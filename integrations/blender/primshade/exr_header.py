"""OpenEXR header reading and attribute insertion in pure Python (no OpenEXR module in Blender).

Blender writes no camera into its multilayer EXR files; `add_attributes` inserts OpenEXR's
standard `worldToCamera` (and primshade's own attributes) into a single-part scanline file
Blender has written: the new attributes go before the header's end, and every entry of the
chunk offset table, which holds absolute file positions, moves by the inserted size.
File layout: OpenEXR's "OpenEXR File Layout" (magic, version, attributes name\\0 type\\0
size data ..., \\0, offset table of uint64, chunks).
"""

import os
import struct

MAGIC = 20000630
# Scanlines per chunk, by the compression attribute's value (OpenEXR's lines per block).
_LINES_PER_CHUNK = {0: 1, 1: 1, 2: 1, 3: 16, 4: 32, 5: 16, 6: 32, 7: 32, 8: 32, 9: 256}
_MAX_HEADER_ATTRIBUTES = 10000


class ExrError(Exception):
    """The file is not an OpenEXR file this module can read or patch."""


def _cstring(data, pos, what):
    end = data.find(b"\0", pos, pos + 256)
    if end < 0:
        raise ExrError("unterminated %s in the header" % what)
    return data[pos:end].decode("latin-1"), end + 1


def read_header(path):
    """Returns (attributes, header_end, version_flags): attributes maps a name to
    (type, raw bytes, offset of the name); header_end is the offset of the terminating 0."""
    with open(path, "rb") as f:
        data = f.read(1 << 20)  # Blender's headers are a few kB; attributes are bounded below
    if len(data) < 8 or struct.unpack_from("<i", data, 0)[0] != MAGIC:
        raise ExrError("%s: not an OpenEXR file" % path)
    version = struct.unpack_from("<I", data, 4)[0]
    pos = 8
    attributes = {}
    for _ in range(_MAX_HEADER_ATTRIBUTES):
        if pos >= len(data):
            raise ExrError("%s: header runs past its first MiB" % path)
        if data[pos] == 0:
            return attributes, pos, version
        start = pos
        name, pos = _cstring(data, pos, "attribute name")
        kind, pos = _cstring(data, pos, "attribute type")
        if pos + 4 > len(data):
            raise ExrError("%s: truncated header" % path)
        size = struct.unpack_from("<i", data, pos)[0]
        pos += 4
        if size < 0 or pos + size > len(data):
            raise ExrError("%s: attribute %s has a bad size" % (path, name))
        attributes[name] = (kind, data[pos:pos + size], start)
        pos += size
    raise ExrError("%s: too many header attributes" % path)


def channel_names(path):
    """The channel names of a single-part file, in file order."""
    attributes, _, _ = read_header(path)
    if "channels" not in attributes:
        raise ExrError("%s: no channel list" % path)
    raw = attributes["channels"][1]
    names, pos = [], 0
    while pos < len(raw) and raw[pos] != 0:
        name, pos = _cstring(raw, pos, "channel name")
        pos += 16  # pixel type, pLinear + reserved, xSampling, ySampling
        names.append(name)
    return names


def m44f(matrix):
    """A 4x4 row-major nested sequence as an m44f attribute value."""
    return ("m44f", struct.pack("<16f", *[float(matrix[r][c]) for r in range(4) for c in range(4)]))


def v2f(x, y):
    return ("v2f", struct.pack("<2f", float(x), float(y)))


def string(text):
    return ("string", text.encode("utf-8"))


def string_vector(texts):
    """A stringvector attribute value: each string as its int32 byte count and its bytes."""
    data = b""
    for text in texts:
        raw = text.encode("utf-8")
        data += struct.pack("<i", len(raw)) + raw
    return ("stringvector", data)


def add_attributes(path, new_attributes):
    """Inserts (or replaces) attributes {name: (type, bytes)} in the single-part scanline
    OpenEXR file at `path`, rewriting it through a temporary file renamed over it."""
    attributes, header_end, version = read_header(path)
    if version & 0x200 or version & 0x800 or version & 0x1000:
        raise ExrError("%s: only single-part scanline files can be patched" % path)
    if "dataWindow" not in attributes or "compression" not in attributes:
        raise ExrError("%s: header lacks dataWindow or compression" % path)
    _, ymin, _, ymax = struct.unpack_from("<iiii", attributes["dataWindow"][1], 0)
    compression = attributes["compression"][1][0]
    if compression not in _LINES_PER_CHUNK:
        raise ExrError("%s: unknown compression %d" % (path, compression))
    lines = _LINES_PER_CHUNK[compression]
    chunks = (ymax - ymin + lines) // lines
    with open(path, "rb") as f:
        data = f.read()
    table_start = header_end + 1
    if table_start + 8 * chunks > len(data):
        raise ExrError("%s: truncated offset table" % path)
    # Header without the replaced attributes, then the new ones.
    kept = bytearray(data[:8])
    pos = 8
    order = sorted(attributes.items(), key=lambda item: item[1][2])
    for name, (kind, raw, start) in order:
        if name in new_attributes:
            continue
        kept += data[start:start + len(name) + len(kind) + 2 + 4 + len(raw)]
    for name, (kind, raw) in new_attributes.items():
        kept += name.encode("latin-1") + b"\0" + kind.encode("latin-1") + b"\0"
        kept += struct.pack("<i", len(raw)) + raw
    kept += b"\0"
    delta = len(kept) - table_start
    offsets = struct.unpack_from("<%dQ" % chunks, data, table_start)
    kept += struct.pack("<%dQ" % chunks, *[o + delta for o in offsets])
    kept += data[table_start + 8 * chunks:]
    tmp = path + ".primshade-tmp"
    with open(tmp, "wb") as f:
        f.write(kept)
    os.replace(tmp, path)
