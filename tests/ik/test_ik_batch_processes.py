"""ik_batch with worker processes ends with results or an ArmkitError, however it is run."""

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import numpy as np
    from armkit import ArmkitError, Robot
    r = Robot.load("puma560")
    rng = np.random.default_rng(0)
    Ts = [r.fk(r.random_q(rng)) for _ in range(40)]
    try:
        res = r.ik_batch(Ts, workers=2)
    except ArmkitError as e:
        print("ARMKIT_ERROR", type(e).__name__)
    else:
        serial = r.ik_batch(Ts, workers=0)
        same = all((a.q == b.q).all() for a, b in zip(res, serial))
        print("RESULTS", sum(x.success for x in res), same)
    """
)


def test_script_read_on_standard_input_gets_its_results():
    # `python - < script.py`: __main__.__file__ is "<stdin>", which spawned workers cannot read
    out = subprocess.run(
        [sys.executable, "-"], input=SCRIPT, capture_output=True, text=True, timeout=90
    )
    assert "RESULTS 40 True" in out.stdout, out.stdout + out.stderr[-3000:]


def test_script_without_main_guard_raises_an_armkit_error(tmp_path):
    # spawned workers re-run a script that has no `if __name__ == "__main__"` guard, and die
    path = tmp_path / "noguard.py"
    path.write_text(SCRIPT)
    out = subprocess.run(
        [sys.executable, str(path)], capture_output=True, text=True, timeout=90, cwd=tmp_path
    )
    assert "ARMKIT_ERROR SolverError" in out.stdout, out.stdout + out.stderr[-3000:]
