"""Mesh file readers: OBJ, PLY and OFF parsed here, STL through trimesh, GLB through
trimesh's glTF loader (see :mod:`fflight.scene.mesh` for why).  Each returns
``(positions, normals or None, faces, colors or None)`` as the file has them."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import MeshError
from .normals import smooth_normals

__all__ = ["read_obj", "read_ply", "read_off", "read_stl", "read_glb", "mesh_error"]


def mesh_error(file, what: str, allowed: str, value=None) -> MeshError:
    return MeshError("", value, allowed, file=str(file), detail=f"{what}; allowed: {allowed}")


# ---------------------------------------------------------------------------------------- OBJ

def read_obj(text: str, file: str):
    """OBJ ``v`` (x y z [w] or x y z r g b [a]), ``vn``, ``vt``, ``f`` (v, v/vt, v/vt/vn, v//vn,
    negative = relative).  File vertex i stays vertex i (with the normal of its first use);
    each further (position, normal) pair of a position is appended, in order of first use.
    Polygons are fanned from their first corner.  Other statements are ignored."""
    v, v_line, vn, vn_line = [], [], [], []
    corners, k, f_line, f_nv, f_nn = [], [], [], [], []    # per face: corners, line, #v, #vn
    text = re.sub(r"\\\r?\n", " ", text)                         # line continuations
    for lineno, line in enumerate(text.splitlines(), 1):
        t = line.split("#", 1)[0].split() if "#" in line else line.split()
        if not t:
            continue
        if t[0] == "v":
            v.append(t[1:])
            v_line.append(lineno)
        elif t[0] == "vn":
            vn.append(t[1:])
            vn_line.append(lineno)
        elif t[0] == "f":
            if len(t) < 4:
                raise mesh_error(file, f"line {lineno}: a face with {len(t) - 1} corners",
                           "at least 3 corners", value=line.strip())
            corners += t[1:]
            k.append(len(t) - 1)
            f_line.append(lineno)
            f_nv.append(len(v))
            f_nn.append(len(vn))
    n = len(v)
    vals, width = _numbers(v, v_line, file, "v", (3, 4, 6, 7), "x y z [w] or x y z r g b [a]")
    pos = vals[:, :3]
    nrm_src = _numbers(vn, vn_line, file, "vn", (3,), "x y z")[0][:, :3]
    if not k:
        return pos, None, np.zeros((0, 3), np.int64), None
    k = np.array(k, dtype=np.int64)
    line_of = np.repeat(np.array(f_line, dtype=np.int64), k)
    tok = np.array(corners, dtype=str)
    v_str, _, rest = np.strings.partition(tok, "/") if hasattr(np, "strings") else _partition(tok)
    _, _, n_str = np.strings.partition(rest, "/") if hasattr(np, "strings") else _partition(rest)
    pi = _obj_indices(v_str, np.repeat(np.array(f_nv, np.int64), k), line_of, file, "vertex")
    has_n = n_str != ""
    ni = np.full(len(tok), -1, dtype=np.int64)
    ni[has_n] = _obj_indices(n_str[has_n], np.repeat(np.array(f_nn, np.int64), k)[has_n],
                             line_of[has_n], file, "normal")
    # file vertex i keeps the normal of its first use; other (i, normal) pairs are appended
    first_ni = np.full(n, -1, dtype=np.int64)
    used, first_at = np.unique(pi, return_index=True)
    first_ni[used] = ni[first_at]
    vert, extra = pi.copy(), ni != first_ni[pi]
    vert_pos, vert_nrm = np.arange(n), first_ni
    if extra.any():
        key = pi[extra] * (len(vn) + 1) + ni[extra] + 1
        ukey, first, inv = np.unique(key, return_index=True, return_inverse=True)
        order = np.argsort(first, kind="stable")                 # order of first use
        rank = np.empty(len(ukey), dtype=np.int64)
        rank[order] = np.arange(len(ukey))
        vert[extra] = n + rank[inv]
        vert_pos = np.concatenate([vert_pos, ukey[order] // (len(vn) + 1)])
        vert_nrm = np.concatenate([vert_nrm, ukey[order] % (len(vn) + 1) - 1])
    # fan (c0, c1, .., ck-1) -> (c0, ci, ci+1), i = 1 .. k-2
    ntri = k - 2
    face_of = np.repeat(np.arange(len(k)), ntri)
    start = (np.cumsum(k) - k)[face_of]
    i = np.arange(len(face_of)) - np.repeat(np.cumsum(ntri) - ntri, ntri) + 1
    f = vert[np.stack([start, start + i, start + i + 1], axis=1)].reshape(-1, 3)
    normals = None
    if len(vn):
        has = vert_nrm >= 0
        normals = np.empty((len(vert_pos), 3))
        normals[has] = nrm_src[vert_nrm[has]]
        if not has.all():                       # corners given without a normal
            normals[~has] = smooth_normals(pos[vert_pos], f)[~has]
    colors = None
    if (width >= 6).any():
        rgba = np.where((width >= 6)[:, None], vals[:, 3:7], 1.0)
        rgba[width == 6, 3] = 1.0
        if rgba.min() < 0 or rgba.max() > 1:
            raise mesh_error(file, "vertex colours outside [0, 1]", "colour components in [0, 1]",
                       value=float(rgba.max() if rgba.max() > 1 else rgba.min()))
        colors = rgba[vert_pos].astype(np.float32)
    return pos[vert_pos], normals, f, colors


def _partition(a):                                               # numpy < 2
    r = np.char.partition(a, "/")
    return r[..., 0], r[..., 1], r[..., 2]


def _numbers(rows, lines, file, what, counts, allowed):
    """Rows of number tokens as an (N, 7) float64 array (NaN-padded) and each row's width;
    a MeshError names the first bad line."""
    width = np.array([len(r) for r in rows], dtype=np.int64)
    out = np.full((len(rows), 7), np.nan)
    if rows and (width == width[0]).all() and width[0] in counts:
        try:
            out[:, :width[0]] = np.array(rows, dtype=str).astype(np.float64)
            return out, width
        except ValueError:
            pass
    for row, (r, lineno) in enumerate(zip(rows, lines)):
        if len(r) not in counts:
            raise mesh_error(file, f"line {lineno}: '{what}' has {len(r)} numbers", allowed,
                       value=" ".join(r))
        try:
            out[row, :len(r)] = [float(x) for x in r]
        except ValueError:
            raise mesh_error(file, f"line {lineno}: '{what}' has a value that is not a number",
                       "numbers", value=" ".join(r)) from None
    return out, width


def _plural(what: str, count: int) -> str:
    """'vertex' → 'vertices', 'normal' → 'normals' (1 stays singular)."""
    if count == 1:
        return what
    return what[:-2] + "ices" if what.endswith("ex") else what + "s"


def _obj_indices(tokens, count, line_of, file, what) -> np.ndarray:
    """1-based or negative (relative to ``count`` items so far) OBJ indices, 0-based."""
    try:
        i = tokens.astype(np.int64)
    except ValueError:
        bad = next((j for j, t in enumerate(tokens.tolist()) if not re.fullmatch(r"[+-]?\d+", t)), 0)
        token = str(tokens[bad])
        raise mesh_error(file, f"line {line_of[bad]}: {what} index {token!r} is not an integer",
                   "integers", value=token) from None
    j = np.where(i > 0, i - 1, count + i)
    wrong = (i == 0) | (j < 0) | (j >= count)
    if wrong.any():
        b = int(np.flatnonzero(wrong)[0])
        c = int(count[b])
        raise mesh_error(file, f"line {line_of[b]}: {what} index {i[b]} is out of range",
                   f"1..{c} or -{c}..-1 ({c} {_plural(what, c)} "
                   "defined so far)", value=int(i[b]))
    return j


# ---------------------------------------------------------------------------------------- PLY

_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


def read_ply(data: bytes, file: str):
    """PLY (ascii, binary_little_endian, binary_big_endian): vertex x y z [nx ny nz]
    [red green blue [alpha]] (integers scaled by their type's maximum, floats as given),
    face vertex_indices (or vertex_index) lists fanned from their first vertex."""
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise mesh_error(file, "not a PLY file (no 'ply' ... 'end_header' header)", "a valid .ply file")
    body_at = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii", "replace").splitlines()
    fmt, elements = None, []
    for line in header[1:]:
        t = line.split()
        if not t or t[0] in ("comment", "obj_info"):
            continue
        if t[0] == "format":
            fmt = t[1]
        elif t[0] == "element":
            elements.append((t[1], int(t[2]), []))
        elif t[0] == "property" and t[1] == "list":
            elements[-1][2].append((t[4], _PLY_TYPES[t[2]], _PLY_TYPES[t[3]]))
        elif t[0] == "property":
            elements[-1][2].append((t[2], None, _PLY_TYPES[t[1]]))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise mesh_error(file, f"PLY format {fmt!r}", "ascii, binary_little_endian, binary_big_endian")
    read = _ply_ascii if fmt == "ascii" else _ply_binary
    table = read(data[body_at:], elements, "<" if fmt == "binary_little_endian" else ">")
    vert = table.get("vertex", {})
    if not all(k in vert for k in "xyz"):
        raise mesh_error(file, "no vertex x, y, z properties", "a PLY vertex element with x, y, z")
    pos = np.stack([vert[k] for k in "xyz"], axis=1).astype(np.float64)
    normals = (np.stack([vert[k] for k in ("nx", "ny", "nz")], axis=1).astype(np.float64)
               if all(k in vert for k in ("nx", "ny", "nz")) else None)
    colors = None
    names = next((c for c in (("red", "green", "blue", "alpha"), ("r", "g", "b", "a"),
                              ("diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"))
                  if all(k in vert for k in c[:3])), None)
    if names:
        chans = [_unit(vert[k]) for k in names if k in vert]
        if len(chans) == 3:
            chans.append(np.ones(len(pos)))
        colors = np.stack(chans, axis=1)
        if colors.size and (colors.min() < 0 or colors.max() > 1):
            raise mesh_error(file, "vertex colours outside [0, 1]", "colour components in [0, 1]")
        colors = colors.astype(np.float32)
    face = table.get("face", {})
    lists = face.get("vertex_indices", face.get("vertex_index"))
    faces = _fan(lists) if lists is not None else np.zeros((0, 3), np.int64)
    return pos, normals, faces, colors


def _unit(a: np.ndarray) -> np.ndarray:
    """Integer colour channels scaled to [0, 1] by their type's maximum; floats as they are."""
    return a / np.iinfo(a.dtype).max if a.dtype.kind in "iu" else a.astype(np.float64)


def _fan(polys) -> np.ndarray:
    """Polygons, an (F, k) index array or a list of 1-D ones, fanned from their first vertex:
    (i0, i1, i2, ..., ik-1) -> (i0, i1, i2), (i0, i2, i3), ...; returns (T, 3) int64."""
    if isinstance(polys, np.ndarray):
        k = polys.shape[1]
        if k < 3:
            raise ValueError(f"faces with {k} vertices")
        first = np.repeat(polys[:, :1], k - 2, axis=1)
        return np.stack([first, polys[:, 1:-1], polys[:, 2:]], axis=2).reshape(-1, 3).astype(np.int64)
    rows = []
    for poly in polys:
        if len(poly) < 3:
            raise ValueError(f"a face with {len(poly)} vertices")
        rows.extend((poly[0], poly[i], poly[i + 1]) for i in range(1, len(poly) - 1))
    return np.array(rows, dtype=np.int64).reshape(-1, 3)


def _ply_ascii(body: bytes, elements, _order):
    lines = iter(l for l in body.decode("ascii", "replace").splitlines() if l.strip())
    table = {}
    for name, count, props in elements:
        rows = [next(lines).split() for _ in range(count)]
        table[name] = _ply_ascii_uniform(rows, props) or _ply_ascii_rows(rows, props)
    return table


def _ply_ascii_uniform(rows, props):
    """The columns of an element whose rows all have the same layout, or None."""
    if not rows or len({len(r) for r in rows}) != 1:
        return None
    arr = np.array(rows, dtype=np.float64)
    cols, at = {}, 0
    for pname, ctype, dtype in props:
        if ctype is None:
            cols[pname] = arr[:, at].astype(dtype)
            at += 1
        else:
            k = int(arr[0, at])
            if not (arr[:, at] == k).all():
                return None
            cols[pname] = arr[:, at + 1:at + 1 + k].astype(np.int64)
            at += 1 + k
    return cols


def _ply_ascii_rows(rows, props):
    cols = {p[0]: [] for p in props}
    for r in rows:
        at = 0
        for pname, ctype, dtype in props:
            if ctype is None:
                cols[pname].append(float(r[at]))
                at += 1
            else:
                k = int(r[at])
                cols[pname].append(np.array(r[at + 1:at + 1 + k], dtype=np.int64))
                at += 1 + k
    return {p: (np.array(cols[p], dtype=d) if c is None else cols[p]) for p, c, d in props}


def _ply_binary(body: bytes, elements, order):
    table, at = {}, 0
    for name, count, props in elements:
        if count == 0:
            table[name] = {p: ([] if c else np.zeros(0, d)) for p, c, d in props}
            continue
        if all(c is None for _, c, _ in props):
            dt = np.dtype([(p, order + d) for p, _, d in props])
            arr = np.frombuffer(body, dt, count, at)
            at += dt.itemsize * count
            table[name] = {p: arr[p].astype(d) for p, _, d in props}
            continue
        # lists: try "every list as long as the first", else walk row by row
        fields, probe = [], at
        for pname, ctype, dtype in props:
            if ctype is None:
                fields.append((pname, order + dtype)); probe += np.dtype(dtype).itemsize
            else:
                k = int(np.frombuffer(body, order + ctype, 1, probe)[0])
                fields += [(pname + "#n", order + ctype), (pname, order + dtype, (k,))]
                probe += np.dtype(ctype).itemsize + k * np.dtype(dtype).itemsize
        dt = np.dtype(fields)
        if count and at + dt.itemsize * count <= len(body):
            arr = np.frombuffer(body, dt, count, at)
            if all((arr[p + "#n"] == dt[p].shape[0]).all() for p, c, _ in props if c is not None):
                at += dt.itemsize * count
                table[name] = {p: (arr[p].astype(np.int64) if c else arr[p].astype(d))
                               for p, c, d in props}
                continue
        cols = {p: [] for p, _, _ in props}
        for _ in range(count):
            for pname, ctype, dtype in props:
                if ctype is None:
                    cols[pname].append(np.frombuffer(body, order + dtype, 1, at)[0])
                    at += np.dtype(dtype).itemsize
                else:
                    k = int(np.frombuffer(body, order + ctype, 1, at)[0])
                    at += np.dtype(ctype).itemsize
                    cols[pname].append(np.frombuffer(body, order + dtype, k, at).astype(np.int64))
                    at += k * np.dtype(dtype).itemsize
        table[name] = {p: (cols[p] if c else np.array(cols[p], dtype=d)) for p, c, d in props}
    return table


# ---------------------------------------------------------------------------------------- OFF

def read_off(text: str, file: str):
    """OFF / COFF / NOFF / CNOFF: vertex lines x y z [nx ny nz] [r g b [a]], face lines
    k i1 .. ik [colour] fanned from i1.  Colours written as integers above 1 are 0..255."""
    lines = [l.split("#", 1)[0].split() for l in text.splitlines()]
    lines = [t for t in lines if t]
    head = lines[0][0] if lines else ""
    m = re.fullmatch(r"(ST)?(C)?(N)?OFF", head)
    if not m:
        raise mesh_error(file, f"header {head!r}", "OFF, COFF, NOFF or CNOFF", value=head)
    has_c, has_n = bool(m.group(2)), bool(m.group(3))
    rest = lines[0][1:] if len(lines[0]) > 1 else None
    i = 1
    if rest is None:
        rest, i = lines[1], 2
    nv, nf = int(rest[0]), int(rest[1])
    vlines = lines[i:i + nv]
    if len(vlines) < nv:
        raise mesh_error(file, f"{len(vlines)} vertex lines for {nv} vertices", f"{nv} vertex lines")
    base = 6 if has_n else 3
    pos = np.array([[float(x) for x in t[:3]] for t in vlines], dtype=np.float64).reshape(-1, 3)
    normals = (np.array([[float(x) for x in t[3:6]] for t in vlines], np.float64).reshape(-1, 3)
               if has_n else None)
    colors = None
    if has_c:
        toks = [t[base:base + 4] for t in vlines]
        if any(len(c) < 3 for c in toks):
            raise mesh_error(file, "a COFF vertex line without r g b", "x y z [nx ny nz] r g b [a]")
        flat = [x for c in toks for x in c]
        vals = [[float(x) for x in c] + ([] if len(c) == 4 else [None]) for c in toks]
        ints = all(re.fullmatch(r"[+-]?\d+", x) for x in flat)
        scale = 255.0 if ints and max(float(x) for x in flat) > 1 else 1.0
        colors = np.array([[x / scale if x is not None else 1.0 for x in c] for c in vals])
        if colors.size and (colors.min() < 0 or colors.max() > 1):
            raise mesh_error(file, "vertex colours outside [0, 1] (or 0..255)", "colour components in [0, 1]")
        colors = colors.astype(np.float32)
    polys = []
    for t in lines[i + nv:i + nv + nf]:
        k = int(t[0])
        polys.append(np.array(t[1:1 + k], dtype=np.int64))
        if len(polys[-1]) != k:
            raise mesh_error(file, f"a face line {' '.join(t)!r} with fewer than {k} indices",
                       "k i1 .. ik")
    if len(polys) < nf:
        raise mesh_error(file, f"{len(polys)} face lines for {nf} faces", f"{nf} face lines")
    return pos, normals, _fan(polys) if polys else np.zeros((0, 3), np.int64), colors


# ---------------------------------------------------------------------------------- STL, GLB

def read_stl(data: bytes, path: Path):
    import trimesh
    count = int(np.frombuffer(data, "<u4", 1, 80)[0]) if len(data) >= 84 else -1
    if not data.lstrip().startswith(b"solid") and len(data) != 84 + 50 * count:
        raise ValueError("neither an ASCII STL ('solid ...') nor a binary one "
                         "(84 + 50 · triangles bytes)")
    m = trimesh.load(str(path), process=False, force="mesh")
    return np.asarray(m.vertices), None, np.asarray(m.faces), None


def read_glb(data: bytes, file: str):
    import io

    from trimesh.exchange.gltf import load_glb
    kw = load_glb(io.BytesIO(data))
    parent = {e["frame_to"]: (e["frame_from"], np.asarray(e.get("matrix", np.eye(4)), float))
              for e in kw["graph"]}

    def world(node):                                # product of the matrices from the root
        m = np.eye(4)
        while node in parent:
            node, t = parent[node]
            m = t @ m
        return m

    uses: dict[str, list] = {}
    for e in kw["graph"]:
        if e.get("geometry") is not None:
            uses.setdefault(e["geometry"], []).append(world(e["frame_to"]))
    P, N, F, C, have_n, have_c, n0 = [], [], [], [], False, False, 0
    for gname, g in kw["geometry"].items():
        if "faces" not in g:
            continue                                   # points or lines
        v = np.asarray(g["vertices"], dtype=np.float64).reshape(-1, 3)
        f = np.asarray(g["faces"], dtype=np.int64).reshape(-1, 3)
        if len(f) and (f.min() < 0 or f.max() >= len(v)):
            raise mesh_error(file, f"mesh {gname!r}: vertex index {int(f.max())} is out of range",
                       f"0..{len(v) - 1} ({len(v)} vertices)", value=int(f.max()))
        nrm, col = g.get("vertex_normals"), g.get("vertex_colors")
        if col is None and g.get("visual") is not None:
            col = getattr(g["visual"], "vertex_attributes", {}).get("color")
        have_n |= nrm is not None
        have_c |= col is not None
        if col is not None:
            col = _unit(np.asarray(col))
            if col.shape[1] == 3:
                col = np.hstack([col, np.ones((len(v), 1))])
        for m in uses.get(gname, [np.eye(4)]):
            a = m[:3, :3]
            p = v if np.array_equal(m, np.eye(4)) else v @ a.T + m[:3, 3]
            if nrm is None:
                n = smooth_normals(p, f)
            else:
                n = np.asarray(nrm, dtype=np.float64)
                if not np.array_equal(a, np.eye(3)):   # inverse transpose, keeping each length
                    t = n @ np.linalg.inv(a)
                    tl = np.linalg.norm(t, axis=1, keepdims=True)
                    n = np.divide(t * np.linalg.norm(n, axis=1, keepdims=True), tl,
                                  out=np.zeros_like(t), where=tl > 0)
            P.append(p)
            N.append(n)
            C.append(col if col is not None else np.ones((len(v), 4)))
            F.append(f + n0)
            n0 += len(v)
    if not P:
        return np.zeros((0, 3)), None, np.zeros((0, 3), np.int64), None
    return (np.concatenate(P), np.concatenate(N) if have_n else None, np.concatenate(F),
            np.concatenate(C).astype(np.float32) if have_c else None)
