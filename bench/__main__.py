"""Every benchmark of the project in one run: ``python -m bench`` (about 8 minutes).

Prints one table (figure, value, in-run baseline, ratio) and writes ``bench/results.json``.
Each benchmark runs in its own interpreter. Run it on an otherwise idle machine; figures
are medians of repeated runs.
"""

from __future__ import annotations

import json
import platform
import subprocess
import sys
import time
from pathlib import Path

RESULTS = Path(__file__).with_name("results.json")


def isolated(module: str) -> dict:
    """``bench.<module>.run()`` in a fresh interpreter, so no benchmark's threads or caches
    (numba's OpenMP pool, torch's) slow down the next one."""
    code = f"import json; from bench import {module}; print(json.dumps({module}.run()))"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    started = time.strftime("%Y-%m-%d %H:%M")
    results = {"date": started, "machine": f"{platform.machine()}, {platform.python_version()}",
               **{name: isolated(name) for name in ("env_step", "vector_step", "sea_state_step", "nmpc_solve",
                                                    "ppo_train", "evaluate_speed")}}
    RESULTS.write_text(json.dumps(results, indent=2, default=str))
    e, v, n, p, ev = (results[k] for k in ("env_step", "vector_step", "nmpc_solve", "ppo_train", "evaluate_speed"))
    sea = results["sea_state_step"]
    rows = [
        ("single env step() (gym.make, random actions)", f"{e['env_step_per_s']:,.0f} steps/s",
         f"plain numpy {e['numpy_baseline_step_per_s']:,.0f} steps/s", e["speedup_vs_numpy"]),
        ("single env loop incl. resets", f"{e['env_loop_with_resets_per_s']:,.0f} steps/s", "", None),
    ]
    for size, r in v.items():
        rows.append((f"native vector env, N = {size}", f"{r['native_steps_per_s']:,.0f} steps/s",
                     f"SyncVectorEnv {r['sync_steps_per_s']:,.0f} steps/s", r["speedup"]))
    paper, paper_torques = sea["paper_vector_steps_per_s"], sea["paper_vector_torques_steps_per_s"]
    for m in ("16", "32", "64"):
        r = sea[m]
        rows.append((f"SeaState-Attitude single env step(), M = {m} (hovering)", f"{r['step_per_s']:,.0f} steps/s",
                     f"reset() {r['reset_per_s']:,.0f} /s", None))
        rows.append((f"SeaState-Attitude native vector env, N = 1024, M = {m} (one episode, resets included)",
                     f"{r['vector_steps_per_s']:,.0f} steps/s",
                     f"paper world, hovering (ShipLanding-Attitude-v0) {paper:,.0f} steps/s",
                     r["vector_steps_per_s"] / paper))
        rows.append((f"SeaState (torques) native vector env, N = 1024, M = {m}",
                     f"{r['vector_torques_steps_per_s']:,.0f} steps/s",
                     f"paper world, hovering (ShipLanding-v0) {paper_torques:,.0f} steps/s",
                     r["vector_torques_steps_per_s"] / paper_torques))
    rows.append(("SeaState step time per wave component (fit over M)", f"{sea['per_component_us']:.3f} us",
                 f"fixed {sea['fixed_us']:.2f} us", None))
    rti, ipopt = n["rti"], n["ipopt"]
    rows += [
        ("NMPC solve per sample, median (RTI + HPIPM)", f"{rti['total_median_ms']:.2f} ms",
         f"IPOPT {ipopt['total_median_ms']:.2f} ms", ipopt["total_median_ms"] / rti["total_median_ms"]),
        ("NMPC solve per sample, p95 / max", f"{rti['total_p95_ms']:.2f} / {rti['total_max_ms']:.2f} ms",
         f"IPOPT {ipopt['total_p95_ms']:.2f} / {ipopt['total_max_ms']:.2f} ms", None),
        ("PPO training (default config)", f"{p['steps_per_s']:,.0f} steps/s",
         f"DummyVecEnv {p['dummy_vec_env_steps_per_s']:,.0f} steps/s",
         p["steps_per_s"] / p["dummy_vec_env_steps_per_s"]),
        (f"PPO training with {p['default_threads']} torch threads", f"{p['default_threads_steps_per_s']:,.0f} steps/s",
         "1 thread", p["default_threads_steps_per_s"] / p["steps_per_s"]),
        (f"evaluation, {ev['episodes']} NMPC episodes (--jobs 2)", f"{ev['wall_s_jobs2']:.1f} s",
         f"--jobs 1 {ev['wall_s_jobs1']:.1f} s", ev["speedup"]),
    ]
    print(f"shiplanding benchmarks, {started}, {results['machine']}")
    print("| figure | value | in-run baseline | ratio |\n|---|---|---|---|")
    for name, value, baseline, ratio in rows:
        shown = "" if ratio is None else f"{ratio:.1f} x" if ratio >= 1 else f"{ratio:.2f} x"
        print(f"| {name} | {value} | {baseline} | {shown} |")
    print(f"written to {RESULTS}")


if __name__ == "__main__":
    main()
