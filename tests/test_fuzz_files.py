"""Every file loader, fed truncated and corrupted files, answers with an ArmkitError or a load.

For each format (URDF, SRDF, floor-plan PNG, .npy and .mat grids, MoveIt YAML, scene JSON,
reachability map) a valid file is cut at random lengths and has random bytes flipped: 240
cases per format, seeded. Each case runs in a child process, one per format, under a 5 s
alarm; the child reports the raw (non-ArmkitError) exceptions, the hangs, and how far its
peak resident memory rose over the cases. A case passes if the loader raises an ArmkitError
subclass or returns (a damaged file can still be a valid one). Also here: the hostile files
found so far (a joint bomb, a decompression bomb, an alias bomb, deep nesting), each refused
fast and in bounded memory.
"""

import json
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from armkit import SE3, ArmkitError, ModelError, Robot, Scene

ROOT = Path(__file__).resolve().parents[1]
CASES = 240
MAX_RSS_GROWTH_MB = 500
MOVEIT_YAML = """\
world:
  collision_objects:
    - id: shelf
      pose: {position: {x: 1.0, y: 0.0, z: 0.0}, orientation: {x: 0, y: 0, z: 0.7071068, w: 0.7071068}}
      primitives:
        - {type: BOX, dimensions: [0.4, 0.2, 0.02]}
        - {type: CYLINDER, dimensions: [0.5, 0.05]}
      primitive_poses:
        - {position: {x: 0.1, y: 0.0, z: 0.3}}
        - {position: {x: 0.0, y: 0.0, z: 0.0}}
    - id: ball
      primitives: [{type: SPHERE, dimensions: [0.1]}]
      primitive_poses: [{position: {x: 0.2, y: 0.3, z: 0.4}}]
"""


def _valid_files(d: Path) -> dict:
    """One valid file per format (its bytes); the child's table names each format's loader."""
    from armkit.workspace import reachability_map

    files = {}
    files["urdf"] = (ROOT / "urdf" / "puma560.urdf").read_bytes()
    links = Robot.load("puma560").collision.pairs[:3]
    srdf = "<robot name='puma560'>" + "".join(
        f"<disable_collisions link1='{a}' link2='{b}' reason='Never'/>" for a, b in links
    )
    files["srdf"] = (srdf + "</robot>").encode()
    files["png"] = (ROOT / "armkit" / "navigation" / "data" / "rvc_house.png").read_bytes()
    occ = np.zeros((20, 30), dtype=bool)
    occ[5:9, 10:20] = True
    np.save(d / "grid.npy", occ)
    files["npy"] = (d / "grid.npy").read_bytes()
    from scipy.io import savemat

    savemat(d / "grid.mat", {"map": occ.astype(np.uint8)})
    files["mat"] = (d / "grid.mat").read_bytes()
    files["yaml"] = MOVEIT_YAML.encode()
    s = Scene()
    s.add_box("table", (1.0, 0.8, 0.05), SE3.Trans(0.5, 0, 0.2))
    s.add_cylinder("can", 0.04, 0.12, SE3.Trans(0.4, 0.1, 0.3))
    s.add_sphere("held", 0.02)
    s.attach("held", "tool", SE3.Trans(0, 0, 0.05), touch_links=("link6",))
    files["json"] = json.dumps(s.to_dict()).encode()
    reachability_map(
        Robot.load("planar2"), resolution=0.5, n_orientations=2, progress=False, path=d / "m.h5"
    )
    files["h5"] = (d / "m.h5").read_bytes()
    return files


WORKER = """
    import json, random, resource, signal, sys
    from pathlib import Path
    import numpy as np
    from armkit import ArmkitError, Robot, Scene
    from armkit.collision import CollisionModel
    from armkit.navigation import OccupancyGrid
    from armkit.workspace import ReachabilityMap
    PUMA = Robot.load("puma560")
    src, fmt, n, out_dir = sys.argv[1:5]
    data = Path(src).read_bytes()
    rng = random.Random(f"{fmt}-2026")
    load = {
        "urdf": lambda path: Robot.from_urdf(path).model.collision_geometry(),
        "srdf": lambda path: CollisionModel(PUMA.model, srdf=str(path)),
        "png": OccupancyGrid.from_file,
        "npy": OccupancyGrid.from_file,
        "mat": OccupancyGrid.from_file,
        "yaml": Scene.from_moveit_yaml,
        "json": Scene.from_json,
        "h5": ReachabilityMap.load,
    }[fmt]
    class Hang(Exception):
        pass
    def alarm(*_):
        raise Hang()
    signal.signal(signal.SIGALRM, alarm)
    work = Path(out_dir)
    load(Path(src))  # the valid file loads (and warms every import)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    raw, hangs = [], []
    for k in range(int(n)):
        if k % 2 == 0:  # a truncation
            cut = rng.randrange(0, len(data))
            case, what = data[:cut], f"cut at {cut}"
        else:  # 1-8 bytes flipped or replaced
            b = bytearray(data)
            for _ in range(rng.randint(1, 8)):
                i = rng.randrange(len(b))
                b[i] = rng.randrange(256) if rng.random() < 0.5 else b[i] ^ 0xFF
            case, what = bytes(b), "bytes changed"
        path = work / f"case{k}{Path(src).suffix}"  # a new file: none is truncated under a reader
        path.write_bytes(case)
        signal.setitimer(signal.ITIMER_REAL, 5.0)
        try:
            load(path)
        except ArmkitError:
            pass
        except Hang:
            hangs.append(what)
        except BaseException as e:
            raw.append(f"{what}: {type(e).__name__}: {str(e)[:200]}")
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    growth = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base) / 1024
    print(json.dumps({"raw": raw, "hangs": hangs, "growth_mb": growth}))
"""


@pytest.fixture(scope="module")
def valid_files(tmp_path_factory):
    return _valid_files(tmp_path_factory.mktemp("valid"))


@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["urdf", "srdf", "png", "npy", "mat", "yaml", "json", "h5"])
def test_damaged_files_give_armkit_errors(fmt, valid_files, tmp_path):
    data = valid_files[fmt]
    src = tmp_path / f"valid.{fmt}"
    src.write_bytes(data)
    work = tmp_path / "cases"
    work.mkdir()
    out = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(WORKER), str(src), fmt, str(CASES), str(work)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    report = json.loads(out.stdout.strip().splitlines()[-1])
    assert report["raw"] == [], "\n".join(report["raw"][:20])
    assert report["hangs"] == []
    assert report["growth_mb"] < MAX_RSS_GROWTH_MB


def _chain_urdf(n: int) -> str:
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        '<origin xyz="0 0 0.01"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for i in range(n)
    )
    return f'<robot name="chain">{links}{joints}</robot>'


def test_a_joint_bomb_is_refused_before_pinocchio_allocates():
    from armkit.models.urdf import MAX_JOINTS

    text = _chain_urdf(1000)
    assert len(text) < 250_000
    t0 = time.perf_counter()
    with pytest.raises(ModelError, match=f"1000 movable joints.*{MAX_JOINTS}"):
        Robot.from_urdf(text)
    assert time.perf_counter() - t0 < 1.0
    assert Robot.from_urdf(_chain_urdf(MAX_JOINTS)).nq == MAX_JOINTS


def _png_header(width: int, height: int, rows: bytes = b"") -> bytes:
    """A PNG whose IHDR declares width x height (8-bit grey) and whose IDAT holds ``rows``."""
    import struct
    import zlib

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(rows, 9)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def test_a_decompression_bomb_is_refused_from_its_header(tmp_path):
    from armkit.navigation import OccupancyGrid
    from armkit.navigation.grid import MAX_IMAGE_PIXELS

    path = tmp_path / "bomb.png"
    path.write_bytes(_png_header(40_000, 40_000, b"\x00" * 40_001 * 10))
    assert path.stat().st_size < 1000
    t0 = time.perf_counter()
    with pytest.raises(ArmkitError, match=f"{MAX_IMAGE_PIXELS:,}"):
        OccupancyGrid.from_file(path)
    assert time.perf_counter() - t0 < 1.0


def test_a_png_with_missing_rows_is_an_error_not_obstacles(tmp_path):
    from armkit.navigation import OccupancyGrid

    rows = b"".join(b"\x00" + b"\xff" * 20 for _ in range(5))  # 5 of 20 rows, all white
    path = tmp_path / "short.png"
    path.write_bytes(_png_header(20, 20, rows))
    with pytest.raises(ArmkitError, match=r"truncated|missing|incomplete"):
        OccupancyGrid.from_file(path)
    full = tmp_path / "full.png"
    full.write_bytes(_png_header(20, 20, rows * 4))
    assert not OccupancyGrid.from_file(full).occupied.any()


def test_a_yaml_alias_bomb_is_refused_fast():
    levels = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for k in range(1, 10):
        levels.append(f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 10) + "]")
    text = "\n".join(levels) + "\nworld: {collision_objects: [{id: *a9}]}\n"
    assert len(text) < 1000
    t0 = time.perf_counter()
    with pytest.raises(ArmkitError, match="alias"):
        Scene.from_moveit_yaml(text)
    assert time.perf_counter() - t0 < 1.0


def test_deep_yaml_and_json_nesting_is_refused_fast(tmp_path):
    t0 = time.perf_counter()
    with pytest.raises(ArmkitError, match="nest"):
        Scene.from_moveit_yaml("world: " + "[" * 5000 + "]" * 5000)
    path = tmp_path / "deep.json"
    path.write_text('{"objects": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(ArmkitError, match="nest"):
        Scene.from_json(path)
    assert time.perf_counter() - t0 < 1.0
