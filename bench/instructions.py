"""Instructions per env step of this tree and another checkout, counted by valgrind (callgrind).

    python -m bench.instructions /path/to/other/checkout [--sizes 1,64,1024]

Wall-clock figures on this shared machine drift by 10-30 % within minutes, so they cannot
show whether a change costs 5 %. Instruction counts can: callgrind counts them, and the
count is the same from run to run for the same code and inputs. Each measurement runs in
its own interpreter under ``valgrind --tool=callgrind --instr-atstart=no``; counting is
switched on (``callgrind_control``) only around the measured loop, after imports, numba's
cache load and a warm-up. Measured: the single env's step/reset loop with random actions
(2,000 steps), and the native vector env at each size (with one numba thread, so that
threads waiting for work add nothing). Needs valgrind (Debian package ``valgrind``).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
_PROBE = """
import os, sys, time, numpy as np, gymnasium as gym, shiplanding_env
flag, size = sys.argv[1], int(sys.argv[2])
if size == 0:
    env = gym.make("ShipLanding-v0"); env.reset(seed=0); env.action_space.seed(0)
    acts = np.array([env.action_space.sample() for _ in range(4096)], dtype=np.float64)
    def loop(k):
        for i in range(k):
            _, _, te, tr, _ = env.step(acts[i & 4095])
            if te or tr:
                env.reset()
    steps = 2000
else:
    env = gym.make_vec("ShipLanding-v0", num_envs=size, vectorization_mode="vector_entry_point")
    env.reset(seed=0); env.action_space.seed(0)
    acts = np.stack([env.action_space.sample() for _ in range(16)]).astype(np.float64)
    def loop(k):
        for i in range(k):
            env.step(acts[i & 15])
    steps = max(20, 20000 // size)
loop(50)
def wait(name):
    open(flag + "." + name, "w").close()
    while not os.path.exists(flag + ".continue"):
        time.sleep(0.1)
    os.remove(flag + ".continue")
wait("ready")
loop(steps)
wait("done")
print(steps * max(size, 1))
"""


def _wait_for(path: Path, process: subprocess.Popen) -> None:
    while not path.exists():
        if process.poll() is not None:
            raise RuntimeError(f"the probe exited early: {process.stdout.read()}")
        time.sleep(0.2)
    path.unlink()


def count(tree: Path, size: int) -> float:
    """Instructions per env step (size 0: the single env loop with resets)."""
    with tempfile.TemporaryDirectory() as tmp:
        flag, out = Path(tmp) / "flag", Path(tmp) / "callgrind.out"
        env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_NUM_THREADS="1")
        probe = subprocess.Popen(
            ["valgrind", "--tool=callgrind", "--instr-atstart=no", f"--callgrind-out-file={out}",
             f"--log-file={Path(tmp) / 'valgrind.log'}",
             sys.executable, "-c", _PROBE, str(flag), str(size)],
            cwd=tree, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        control = ["callgrind_control"]
        _wait_for(flag.with_suffix(".ready"), probe)
        subprocess.run(control + ["-i", "on", str(probe.pid)], check=True, capture_output=True)
        flag.with_suffix(".continue").touch()
        _wait_for(flag.with_suffix(".done"), probe)
        subprocess.run(control + ["-i", "off", str(probe.pid)], check=True, capture_output=True)
        subprocess.run(control + ["-d", str(probe.pid)], check=True, capture_output=True)
        flag.with_suffix(".continue").touch()
        output, _ = probe.communicate(timeout=600)
        steps = int(output.strip().splitlines()[-1])
        dumps = sorted(Path(tmp).glob("callgrind.out.*"))
        totals = re.search(r"^totals:\s*(\d+)", dumps[-1].read_text(), re.M)
        return int(totals.group(1)) / steps


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("other", type=Path, help="the other checkout (e.g. a git worktree of an older commit)")
    parser.add_argument("--sizes", default="1,64,1024", help="vector env sizes (default: %(default)s)")
    args = parser.parse_args(argv)
    if shutil.which("valgrind") is None or shutil.which("callgrind_control") is None:
        parser.error("needs valgrind and callgrind_control on PATH (Debian: apt-get install valgrind)")
    if not (args.other / "shiplanding_env" / "__init__.py").is_file():
        parser.error(f"{args.other} is not a shiplanding checkout (no shiplanding_env/__init__.py)")
    try:
        sizes = [int(s) for s in args.sizes.split(",")]
    except ValueError:
        parser.error(f"--sizes must be comma-separated integers, got {args.sizes!r}")
    if any(s <= 0 for s in sizes):
        parser.error(f"--sizes must be positive, got {args.sizes!r}")
    print(f"{'figure':<30}{'this [instr/step]':>19}{'other':>12}{'this / other':>14}")
    for size in [0, *sizes]:
        mine, theirs = count(HERE, size), count(args.other.resolve(), size)
        label = "single env step + resets" if size == 0 else f"native vector env, N = {size}"
        print(f"{label:<30}{mine:>19,.0f}{theirs:>12,.0f}{mine / theirs:>14.3f}")


if __name__ == "__main__":
    main()
