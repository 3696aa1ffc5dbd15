"""Reading a session bundle (docs/formats.md) into the messages the C++ client uploads.

open_bundle() reads session.yaml, graph.g2o, labels.csv, vertex_times.csv and the layout of
keyframes/ into a SessionHeader; read_keyframe() reads one vertex's files into a Keyframe.
The messages are the ones client::ExomapClient::UploadBundle sends for the same folder (same
values, same vertex and edge order, PNG bytes as stored, the cloud as float32 x, y, z), so an
upload by either client stores the same content digest. Errors name the file (and the line).

What this reader checks is the structure (files there, keys and fields parse, ids known, no
symbolic links); the value rules of docs/formats.md, "Validation rules" (quaternion norms,
positive definite information, PNG sizes, label characters) are left to exomapd, which applies
them to every upload and answers INVALID_ARGUMENT naming the problem.
"""

import calendar
import math
import os
import re
import struct
from typing import Dict, List, Tuple

import yaml

from exomap.errors import ExomapError
from exomap.v1 import session_pb2, session_service_pb2

FORMAT = "exomap-bundle/1"
MAX_FILE_BYTES = 512 << 20


def _invalid(message: str) -> ExomapError:
    return ExomapError.local_error(message)


def _refuse_symlinks(bundle: str, rel: str) -> None:
    """A bundle holds its files itself: no link on the way from the bundle to rel."""
    parts = rel.split("/")
    for i in range(1, len(parts) + 1):
        sub = "/".join(parts[:i])
        path = os.path.join(bundle, sub)
        if os.path.islink(path):
            raise _invalid("%s: is a symbolic link (to %s); a bundle must hold its files itself"
                           % (sub, os.readlink(path)))


def _exists(bundle: str, rel: str) -> bool:
    return os.path.lexists(os.path.join(bundle, rel))


def _read(bundle: str, rel: str) -> bytes:
    _refuse_symlinks(bundle, rel)
    path = os.path.join(bundle, rel)
    if not os.path.lexists(path):
        raise _invalid("%s: missing" % rel)
    if not os.path.isfile(path):
        raise _invalid("%s: not a regular file" % rel)
    if os.path.getsize(path) > MAX_FILE_BYTES:
        raise ExomapError.local_error("%s: larger than %d bytes" % (rel, MAX_FILE_BYTES),
                                code_name="RESOURCE_EXHAUSTED")
    with open(path, "rb") as f:
        return f.read()


def _text(bundle: str, rel: str) -> str:
    data = _read(bundle, rel)
    if data.startswith(b"\xef\xbb\xbf") or data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise _invalid("%s: unknown label encoding (a byte-order mark; save as UTF-8 without "
                       "one)" % rel)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise _invalid("%s: unknown label encoding (not UTF-8: %s)" % (rel, error)) from None


# --- session.yaml ---------------------------------------------------------------------------

class _StrictLoader(yaml.BaseLoader):
    """Every scalar a string (as yaml-cpp reads them); a duplicate key is an error."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, "duplicate key '%s'" % key, key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_YAML_SPECIAL = {".inf": math.inf, "+.inf": math.inf, "-.inf": -math.inf, ".nan": math.nan,
                 ".Inf": math.inf, "-.Inf": -math.inf, ".NaN": math.nan, ".INF": math.inf,
                 "-.INF": -math.inf, ".NAN": math.nan}


def _number(value, name: str, integral: bool = False):
    kind = "an integer" if integral else "a number"
    if not isinstance(value, str):
        raise _invalid("session.yaml: '%s' must be %s" % (name, kind))
    try:
        if integral:
            return int(value.strip(), 10)
        return _YAML_SPECIAL[value] if value in _YAML_SPECIAL else float(value)
    except ValueError:
        raise _invalid("session.yaml: '%s' must be %s, found '%s'" % (name, kind, value)) from None


def _keys(mapping: dict, path: str, known: Tuple[str, ...], optional: Tuple[str, ...] = ()):
    for key in mapping:
        if key not in known + optional:
            raise _invalid("session.yaml: unknown key '%s%s'" % (path, key))
    for key in known:
        if key not in mapping:
            raise _invalid("session.yaml: missing key '%s%s'" % (path, key))


def _vector(mapping: dict, name: str, n: int) -> List[float]:
    values = mapping[name.rsplit(".", 1)[1]]
    if not isinstance(values, list) or len(values) != n:
        raise _invalid("session.yaml: '%s' must be a list of %d numbers" % (name, n))
    return [_number(v, name) for v in values]


_UTC = re.compile(r"(\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d)(?:\.(\d+))?Z")


def _unix_ms(text: str) -> int:
    match = _UTC.fullmatch(text) if isinstance(text, str) else None
    bad = _invalid("session.yaml: start_time '%s' is not ISO 8601 UTC like 2026-12-12T10:00:00Z"
                   % text)
    if not match:
        raise bad
    year, month, day, hour, minute, second = (int(g) for g in match.groups()[:6])
    if not (1 <= month <= 12 and 1 <= day <= calendar.monthrange(year, month)[1]
            and hour <= 23 and minute <= 59 and second <= 59):
        raise bad
    ms = int((match.group(7) or "0")[:3].ljust(3, "0"))
    days = calendar.timegm((year, month, day, 0, 0, 0)) // 86400
    return ((days * 24 + hour) * 60 + minute) * 60000 + second * 1000 + ms


def _pose(t: List[float], q_xyzw: List[float]) -> session_pb2.Pose:
    return session_pb2.Pose(tx=t[0], ty=t[1], tz=t[2], qx=q_xyzw[0], qy=q_xyzw[1],
                            qz=q_xyzw[2], qw=q_xyzw[3])


def read_camera(session_yaml: str) -> session_pb2.CameraCalibration:
    """The camera of a session.yaml file (a bundle's, or one written for a camera alone)."""
    header = session_service_pb2.SessionHeader()
    _parse_session_yaml(_text(os.path.dirname(os.path.abspath(session_yaml)),
                              os.path.basename(session_yaml)), header)
    return header.camera


def _parse_session_yaml(text: str, header: session_service_pb2.SessionHeader) -> None:
    try:
        root = yaml.load(text, Loader=_StrictLoader)
    except yaml.YAMLError as error:
        raise _invalid("session.yaml: %s" % str(error).replace("\n", " ")) from None
    if not isinstance(root, dict):
        raise _invalid("session.yaml: must be a YAML map of keys")
    if root.get("format") != FORMAT:
        raise _invalid("session.yaml: unknown format version '%s' (this reader understands '%s')"
                       % (root.get("format", ""), FORMAT))
    _keys(root, "", ("format", "id", "name", "device", "start_time", "camera"))
    for key in ("id", "name", "device", "start_time"):
        if not isinstance(root[key], str):
            raise _invalid("session.yaml: '%s' must be a string" % key)
    header.id, header.name, header.device = root["id"], root["name"], root["device"]
    header.started_at_ms = _unix_ms(root["start_time"])
    cam = root["camera"]
    if not isinstance(cam, dict):
        raise _invalid("session.yaml: 'camera' must be a map")
    _keys(cam, "camera.", ("width", "height", "fx", "fy", "cx", "cy", "depth_scale",
                           "T_base_camera"), optional=("stereo_baseline",))
    c = header.camera
    c.width = _number(cam["width"], "camera.width", integral=True)
    c.height = _number(cam["height"], "camera.height", integral=True)
    for key in ("fx", "fy", "cx", "cy", "depth_scale"):
        setattr(c, key, _number(cam[key], "camera." + key))
    if "stereo_baseline" in cam:
        c.stereo_baseline = _number(cam["stereo_baseline"], "camera.stereo_baseline")
    mount = cam["T_base_camera"]
    if not isinstance(mount, dict):
        raise _invalid("session.yaml: 'camera.T_base_camera' must be a map")
    _keys(mount, "camera.T_base_camera.", ("translation", "rotation_xyzw"))
    c.t_base_camera.CopyFrom(_pose(_vector(mount, "camera.T_base_camera.translation", 3),
                                   _vector(mount, "camera.T_base_camera.rotation_xyzw", 4)))


# --- graph.g2o, labels.csv, vertex_times.csv ------------------------------------------------

def _parse_g2o(text: str, header: session_service_pb2.SessionHeader) -> None:
    first_line: Dict[int, int] = {}
    for line_no, line in enumerate(text.split("\n"), start=1):
        tokens = line.replace("\t", " ").replace("\r", " ").split()
        if not tokens or tokens[0].startswith("#"):
            continue
        where = "graph.g2o:%d: " % line_no
        tag = tokens[0]
        if tag == "FIX":
            continue
        fields = {"VERTEX_SE3:QUAT": 9, "EDGE_SE3:QUAT": 31}.get(tag)
        if fields is None:
            raise _invalid(where + "unknown tag '%s' (expected VERTEX_SE3:QUAT, EDGE_SE3:QUAT "
                           "or FIX)" % tag)
        if len(tokens) != fields:
            raise _invalid(where + "%s needs %d values after the tag, found %d"
                           % (tag, fields - 1, len(tokens) - 1))
        ids_end = 2 if tag == "VERTEX_SE3:QUAT" else 3
        try:
            ids = [int(t, 10) for t in tokens[1:ids_end]]
        except ValueError:
            raise _invalid(where + "%s: a vertex id is not an integer" % tag) from None
        try:
            values = [float(t) for t in tokens[ids_end:]]
        except ValueError:
            raise _invalid(where + "%s: a field is not a number" % tag) from None
        pose = _pose(values[0:3], values[3:7])
        if tag == "VERTEX_SE3:QUAT":
            if ids[0] in first_line:
                raise _invalid(where + "vertex %d: duplicate vertex id (first on line %d)"
                               % (ids[0], first_line[ids[0]]))
            first_line[ids[0]] = line_no
            header.vertices.add(id=ids[0], t_m_b=pose)
        else:
            upper = iter(values[7:])
            info = [[0.0] * 6 for _ in range(6)]
            for r in range(6):
                for c in range(r, 6):
                    info[r][c] = info[c][r] = next(upper)
            kind = (session_pb2.EDGE_KIND_ODOMETRY if abs(ids[1] - ids[0]) == 1
                    else session_pb2.EDGE_KIND_LOOP)
            header.edges.add(**{"from": ids[0]}, to=ids[1], t_from_to=pose,
                             information=[v for row in info for v in row], kind=kind)
    if not header.vertices:
        raise _invalid("graph.g2o: no VERTEX_SE3:QUAT line; a session needs a vertex")
    for edge in header.edges:
        for end in (getattr(edge, "from"), edge.to):
            if end not in first_line:
                raise _invalid("graph.g2o: edge %d -> %d: unknown vertex %d"
                               % (getattr(edge, "from"), edge.to, end))


def _parse_csv(text: str, rel: str, columns: str, ids) -> Dict[int, str]:
    rows: Dict[int, str] = {}
    first: Dict[int, int] = {}
    lines = text.split("\n")
    if lines[0].rstrip("\r") != columns:
        raise _invalid("%s:1: the first line must be exactly '%s'" % (rel, columns))
    for line_no, line in enumerate(lines[1:], start=2):
        line = line.rstrip("\r")
        if not line.strip():
            continue
        fields = line.split(",")
        if len(fields) != 2:
            raise _invalid("%s:%d: expected 2 comma-separated fields, found %d"
                           % (rel, line_no, len(fields)))
        try:
            vertex = int(fields[0], 10)
        except ValueError:
            raise _invalid("%s:%d: vertex id '%s' is not an integer"
                           % (rel, line_no, fields[0])) from None
        if vertex not in ids:
            raise _invalid("%s:%d: vertex %d is not in graph.g2o" % (rel, line_no, vertex))
        if vertex in first:
            raise _invalid("%s:%d: duplicate row for vertex %d (first on line %d)"
                           % (rel, line_no, vertex, first[vertex]))
        first[vertex] = line_no
        rows[vertex] = fields[1]
    return rows


def open_bundle(bundle: str) -> session_service_pb2.SessionHeader:
    """The header of the bundle in folder `bundle`, after checking keyframes/ holds exactly
    one folder per vertex (hidden entries skipped). Raises ExomapError naming the file."""
    if not os.path.isdir(bundle):
        raise _invalid("%s: not a bundle directory" % bundle)
    header = session_service_pb2.SessionHeader()
    _parse_session_yaml(_text(bundle, "session.yaml"), header)
    _parse_g2o(_text(bundle, "graph.g2o"), header)
    ids = {v.id for v in header.vertices}
    labels = _parse_csv(_text(bundle, "labels.csv"), "labels.csv", "vertex_id,label", ids)
    times: Dict[int, str] = {}
    if _exists(bundle, "vertex_times.csv"):
        times = _parse_csv(_text(bundle, "vertex_times.csv"), "vertex_times.csv",
                           "vertex_id,timestamp", ids)
    for vertex in header.vertices:
        vertex.label = labels.get(vertex.id, "")
        if vertex.id in times:
            try:
                vertex.timestamp = float(times[vertex.id])
            except ValueError:
                raise _invalid("vertex_times.csv: vertex %d: timestamp '%s' is not a number"
                               % (vertex.id, times[vertex.id])) from None
    _refuse_symlinks(bundle, "keyframes")
    folder = os.path.join(bundle, "keyframes")
    if not os.path.isdir(folder):
        raise _invalid("keyframes/: missing")
    names = {str(i) for i in ids}
    for name in sorted(os.listdir(folder)):
        _refuse_symlinks(bundle, "keyframes/" + name)
        if not name.startswith(".") and name not in names:
            raise _invalid("keyframes/%s: not the folder of a vertex in graph.g2o" % name)
    return header


# --- keyframes ------------------------------------------------------------------------------

_PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
              "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I",
              "uint32": "I", "float": "f", "float32": "f", "double": "d", "float64": "d"}


def _ply_xyz(data: bytes, rel: str) -> bytes:
    """The x, y, z of a PLY's vertex element as float32 little-endian triples."""
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply") or end < 0:
        raise _invalid("%s: not a PLY file (or its header is truncated)" % rel)
    body = end + len(b"end_header\n")
    fmt = None
    elements: List[Tuple[str, int, list]] = []  # name, count, [(name, type, list count type)]
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            fmt = words[1] if len(words) > 1 else ""
        elif words[0] == "element" and len(words) == 3:
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements:
            if words[1] == "list" and len(words) == 5:
                elements[-1][2].append((words[4], _PLY_TYPES.get(words[3], "?"),
                                        _PLY_TYPES.get(words[2], "?")))
            elif len(words) == 3:
                elements[-1][2].append((words[2], _PLY_TYPES.get(words[1], "?"), None))
    if fmt not in ("ascii", "binary_little_endian"):
        raise _invalid("%s: unsupported format '%s' (supported: ascii, binary_little_endian)"
                       % (rel, fmt))
    if not any(name == "vertex" for name, _, _ in elements):
        raise _invalid("%s: no vertex element" % rel)
    out = bytearray()
    if fmt == "ascii":
        tokens = iter(data[body:].split())
    pos = body
    try:
        for name, count, props in elements:
            names = [p[0] for p in props]
            if name == "vertex" and not all(axis in names for axis in ("x", "y", "z")):
                raise _invalid("%s: the vertex element has no x, y and z properties" % rel)
            xyz = [names.index(a) for a in ("x", "y", "z")] if name == "vertex" else []
            simple = all(p[2] is None for p in props)
            if fmt != "ascii" and simple:  # fixed-size records: one struct for the element
                record = struct.Struct("<" + "".join(p[1] for p in props))
                chunk = data[pos:pos + record.size * count]
                if len(chunk) != record.size * count:
                    raise _invalid("%s: truncated data" % rel)
                pos += record.size * count
                if xyz and [p[1] for p in props] == ["f"] * 3 and xyz == [0, 1, 2]:
                    out += chunk  # already float32 x, y, z
                elif xyz:
                    out += b"".join(struct.pack("<3f", r[xyz[0]], r[xyz[1]], r[xyz[2]])
                                    for r in record.iter_unpack(chunk))
                continue
            for _ in range(count):
                values = []
                for _, kind, count_kind in props:
                    if count_kind is not None:
                        n = int(next(tokens)) if fmt == "ascii" else _unpack(data, pos, count_kind)
                        if fmt != "ascii":
                            pos += struct.calcsize(count_kind)
                        for _ in range(n):
                            if fmt == "ascii":
                                next(tokens)
                            else:
                                pos += struct.calcsize(kind)
                        values.append(0.0)
                    elif fmt == "ascii":
                        values.append(float(next(tokens)))
                    else:
                        values.append(_unpack(data, pos, kind))
                        pos += struct.calcsize(kind)
                if xyz:
                    out += struct.pack("<3f", values[xyz[0]], values[xyz[1]], values[xyz[2]])
    except (StopIteration, struct.error):
        raise _invalid("%s: truncated data" % rel) from None
    except (ValueError, OverflowError) as error:
        raise _invalid("%s: bad value: %s" % (rel, error)) from None
    return bytes(out)


def _unpack(data: bytes, pos: int, kind: str):
    return struct.unpack_from("<" + kind, data, pos)[0]


def read_keyframe(bundle: str, vertex_id: int) -> session_service_pb2.Keyframe:
    """keyframes/<vertex_id>/{color,depth,right}.png and cloud.ply as an upload's Keyframe."""
    folder = "keyframes/%d/" % vertex_id
    keyframe = session_service_pb2.Keyframe(vertex_id=vertex_id,
                                            color_png=_read(bundle, folder + "color.png"),
                                            depth_png=_read(bundle, folder + "depth.png"))
    if _exists(bundle, folder + "right.png"):
        keyframe.right_png = _read(bundle, folder + "right.png")
    keyframe.cloud_xyz = _ply_xyz(_read(bundle, folder + "cloud.ply"), folder + "cloud.ply")
    return keyframe
