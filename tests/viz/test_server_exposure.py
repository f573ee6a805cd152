"""The viewer's server listens on loopback only, and no child outlives its parent (issue 24).

Listening sockets are read from /proc/net/tcp and tcp6 (Linux): no traffic leaves the
machine. The orphan tests start a Python process that starts the server (or worker
processes), kill it with SIGKILL, and wait for its children to go.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from armkit import InvalidInput
from armkit.viz import Viewer

pytestmark = pytest.mark.skipif(
    not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc/net/tcp"
)

LOOPBACK4 = "0100007F"  # 127.0.0.1 as /proc/net/tcp writes it
LOOPBACK6 = "00000000000000000000000001000000"  # ::1


def listening_addresses(pid):
    """The (address hex, port) of every TCP socket process ``pid`` listens on."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            cols = line.split()
            local, state, inode = cols[1], cols[3], cols[9]
            if state == "0A" and inode in inodes:  # 0A: LISTEN
                address, port = local.split(":")
                found.append((address, int(port, 16)))
    return found


def gone(pid, within=10.0):
    """True once process ``pid`` has ended (or is a zombie) within ``within`` seconds."""
    end = time.monotonic() + within
    while time.monotonic() < end:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def test_the_server_listens_on_loopback_only():
    with Viewer() as v:
        found = listening_addresses(v.server_process.pid)
        assert len(found) >= 2, found  # the web page and the ZeroMQ commands
        assert all(a in (LOOPBACK4, LOOPBACK6) for a, _ in found), found
        web_port = int(v.url.rsplit(":", 1)[1].split("/")[0])
        assert web_port in {p for _, p in found}


def test_another_host_is_an_explicit_choice():
    with Viewer(host="0.0.0.0") as v:
        found = listening_addresses(v.server_process.pid)
        assert any(a == "00000000" for a, _ in found), found
    with pytest.raises(InvalidInput, match="host"):
        Viewer(host="127.0.0.1 ; rm")
    with pytest.raises(InvalidInput, match="host"):
        Viewer(host=7000)
    with pytest.raises(InvalidInput, match="IPv6"):  # Meshcat writes host:port addresses
        Viewer(host="::1")


def _killed_parent_leaves(script, tmp_path, marker):
    """Run ``script`` in a child Python, wait for the pids it writes, kill -9 it."""
    pids = tmp_path / marker
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), *sys.path]))
    child = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(script), str(pids)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    end = time.monotonic() + 60
    while time.monotonic() < end and not (pids.exists() and pids.read_text().endswith("\n")):
        assert child.poll() is None, child.stderr.read().decode()
        time.sleep(0.05)
    found = [int(p) for p in pids.read_text().split()]
    assert found
    child.send_signal(signal.SIGKILL)
    child.wait()
    return found


def test_the_server_ends_with_a_killed_parent(tmp_path):
    script = """
        import sys
        from armkit.viz import Viewer
        v = Viewer()
        open(sys.argv[1], "w").write(f"{v.server_process.pid}\\n")
        import time; time.sleep(120)
    """
    (server,) = _killed_parent_leaves(script, tmp_path, "server.pid")
    assert gone(server), "the Meshcat server outlived the process that started it"


def test_worker_processes_end_with_a_killed_parent(tmp_path):
    (tmp_path / "slow_chunks.py").write_text(
        textwrap.dedent("""
            import os, time
            def slow(init, chunk):
                with open(init["path"], "a") as f:
                    f.write(f"{os.getpid()} ")
                time.sleep(120)
                return list(chunk)
        """)
    )
    script = """
        import sys, threading, time
        from pathlib import Path
        from armkit.workspace.backends import run_chunks
        from slow_chunks import slow
        path = Path(sys.argv[1] + ".part")
        def report():
            while len(path.read_text().split()) < 2 if path.exists() else True:
                time.sleep(0.05)
            Path(sys.argv[1]).write_text(path.read_text() + "\\n")
        threading.Thread(target=report, daemon=True).start()
        if __name__ == "__main__":
            run_chunks(slow, list(range(4)), {"path": str(path)}, backend="processes",
                       workers=2, size=1)
    """
    workers = _killed_parent_leaves(script, tmp_path, "workers.pid")
    assert len(workers) == 2
    assert all(gone(pid) for pid in workers), "worker processes outlived their parent"
