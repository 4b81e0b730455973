"""Instructions per env step of this tree and another checkout, counted by valgrind (callgrind).

    python -m bench.instructions /path/to/other/checkout [--sizes 1,64,1024]

Wall-clock figures on this shared machine drift by 10-30 % within minutes, so they cannot
show whether a change costs 5 %. Instruction counts can: callgrind counts them, and the
count hardly moves from run to run for the same code and inputs (the sea-state ``reset()``
count, over only 20 resets, by a few per cent between interpreters). Each measurement runs in
its own interpreter under ``valgrind --tool=callgrind --instr-atstart=no``; counting is
switched on (``callgrind_control``) only around the measured loop, after imports, numba's
cache load and a warm-up. Measured: the single env's step/reset loop with random actions
(2,000 steps), and the native vector env at each size (with one numba thread, so that
threads waiting for work add nothing). With ``--sea-state``: the sea-state world hovering
(``ShipLanding-SeaState-Attitude-v0``, 32 components): the single env's ``reset()`` (20 of them) and
its ``step()`` (3,000 steps, resets apart), and the native vector env over one episode (301 steps,
every env's autoreset inside). Needs valgrind (Debian package ``valgrind``).

    python -m bench.instructions /path/to/other/checkout --sea-state [--sizes 64]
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
_HANDSHAKE = """
import os, sys, time, numpy as np, gymnasium as gym, shiplanding_env
flag, size = sys.argv[1], int(sys.argv[2])
def wait(name):  # tell the counting process ``name`` and wait until it says go on
    open(flag + "." + name, "w").close()
    while not os.path.exists(flag + ".continue"):
        time.sleep(0.1)
    os.remove(flag + ".continue")
"""
_PROBE = _HANDSHAKE + """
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
wait("ready")
loop(steps)
wait("done")
print(steps * max(size, 1))
"""
_SEA_STATE_PROBE = _HANDSHAKE + """
ID = "ShipLanding-SeaState-Attitude-v0"
if size == 0:  # reset() calls
    env = gym.make(ID); env.reset(seed=0)
    def loop(k):
        for _ in range(k):
            env.reset()
    steps = 20
elif size == -1:  # hovering step() calls; a reset when an episode ends, with counting paused around it
    env = gym.make(ID); env.reset(seed=0)
    def loop(k):
        for _ in range(k):
            _, _, te, tr, _ = env.step(np.zeros(4))
            if te or tr:
                pause(); env.reset(); resume()
    steps = 3000
else:
    env = gym.make_vec(ID, num_envs=size, vectorization_mode="vector_entry_point"); env.reset(seed=0)
    hover = np.zeros((size, 4))
    def loop(k):
        for _ in range(k):
            env.step(hover)
    steps = 301
def pause():
    if counting: wait("pause")
def resume():
    if counting: wait("resume")
counting = False
loop(3)
wait("ready")
counting = True
loop(steps)
counting = False
wait("done")
print(steps * max(size, 1))
"""


def _wait_for(path: Path, process: subprocess.Popen) -> None:
    while not path.exists():
        if process.poll() is not None:
            raise RuntimeError(f"the probe exited early: {process.stdout.read()}")
        time.sleep(0.2)
    path.unlink()


def count(tree: Path, size: int, sea_state: bool = False) -> float:
    """Instructions per env step (size 0: the single env loop with resets; with ``sea_state``, size 0 counts per
    ``reset()`` and size -1 per ``step()``)."""
    with tempfile.TemporaryDirectory() as tmp:
        flag, out = Path(tmp) / "flag", Path(tmp) / "callgrind.out"
        env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_NUM_THREADS="1")
        probe = subprocess.Popen(
            ["valgrind", "--tool=callgrind", "--instr-atstart=no", f"--callgrind-out-file={out}",
             f"--log-file={Path(tmp) / 'valgrind.log'}",
             sys.executable, "-c", _SEA_STATE_PROBE if sea_state else _PROBE, str(flag), str(size)],
            cwd=tree, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        control = ["callgrind_control"]
        _wait_for(flag.with_suffix(".ready"), probe)
        subprocess.run(control + ["-i", "on", str(probe.pid)], check=True, capture_output=True)
        flag.with_suffix(".continue").touch()
        while True:  # the probe may pause counting (around a reset it does not measure) and resume it
            done, paused = flag.with_suffix(".done"), flag.with_suffix(".pause")
            while not (done.exists() or paused.exists()):
                if probe.poll() is not None:
                    raise RuntimeError(f"the probe exited early: {probe.stdout.read()}")
                time.sleep(0.05)
            if done.exists():
                done.unlink()
                break
            paused.unlink()
            subprocess.run(control + ["-i", "off", str(probe.pid)], check=True, capture_output=True)
            flag.with_suffix(".continue").touch()
            _wait_for(flag.with_suffix(".resume"), probe)
            subprocess.run(control + ["-i", "on", str(probe.pid)], check=True, capture_output=True)
            flag.with_suffix(".continue").touch()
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
    parser.add_argument("--sizes", default=None, help="vector env sizes (default: 1,64,1024; 64 with --sea-state)")
    parser.add_argument("--sea-state", action="store_true",
                        help="the sea-state world hovering: reset(), step() and the vector env over one episode")
    args = parser.parse_args(argv)
    args.sizes = args.sizes or ("64" if args.sea_state else "1,64,1024")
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
    singles = [(0, "single env reset()"), (-1, "single env step()")] if args.sea_state else \
        [(0, "single env step + resets")]
    for size, label in [*singles, *((n, f"native vector env, N = {n}") for n in sizes)]:
        mine, theirs = count(HERE, size, args.sea_state), count(args.other.resolve(), size, args.sea_state)
        print(f"{label:<30}{mine:>19,.0f}{theirs:>12,.0f}{mine / theirs:>14.3f}")


if __name__ == "__main__":
    main()
