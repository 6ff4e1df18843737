"""The same predictions on every machine: run `eval` in subprocesses under other numeric kernels and compare
the prediction files byte for byte.

numpy hands matrix products to OpenBLAS, which picks a kernel for the CPU it runs on; `OPENBLAS_CORETYPE`
forces another one (each sums in its own order, so the last bits of a product differ). A core type this CPU
cannot run (an AVX-512 kernel on an AVX2 machine) dies with an illegal instruction: `usable_core_types` tries
each in a subprocess and keeps those that ran, one per distinct kernel. numpy's own SIMD loops have their own
dispatch; `NPY_DISABLE_CPU_FEATURES` turns levels of it off. Decisions go through `symbolic_fiser.ranking`,
so none of this may change a prediction file.
"""
from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path
from typing import Iterable, Mapping, Sequence

#: OpenBLAS core types to try (x86-64, oldest first); those this CPU cannot run are skipped.
CORE_TYPES = ("Prescott", "Nehalem", "Sandybridge", "Haswell", "Zen", "SkylakeX", "Cooperlake",
              "SapphireRapids")

_PROBE = r"""
import ctypes, sys
import numpy as np
a = np.arange(4096, dtype=np.float64).reshape(64, 64) / 4096.0
(a @ a).sum()  # runs the kernel: an instruction the CPU lacks kills the process here
name = "?"
try:
    path = next(l.split()[-1] for l in open("/proc/self/maps") if "openblas" in l.lower())
    lib = ctypes.CDLL(path)
    for sym in ("scipy_openblas_get_corename64_", "openblas_get_corename64_", "scipy_openblas_get_corename",
                "openblas_get_corename"):
        f = getattr(lib, sym, None)
        if f is not None:
            f.restype = ctypes.c_char_p
            name = f().decode()
            break
except Exception:
    pass
print(name)
"""


def environment(core_type: str | None = None, numpy_disable: str | None = None) -> dict[str, str]:
    """This process's environment with OpenBLAS forced to `core_type` and numpy's dispatch levels
    `numpy_disable` turned off (None: left as they are)."""
    env = dict(os.environ)
    if core_type is not None:
        env["OPENBLAS_CORETYPE"] = core_type
    if numpy_disable is not None:
        env["NPY_DISABLE_CPU_FEATURES"] = numpy_disable
    return env


def blas_kernel(core_type: str | None = None, timeout: float = 60.0) -> str | None:
    """The OpenBLAS kernel a subprocess runs with `core_type` ("?" when the library does not say), or None
    when that core type cannot run on this CPU."""
    try:
        r = subprocess.run([sys.executable, "-c", _PROBE], env=environment(core_type), capture_output=True,
                           text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if r.returncode != 0:
        return None
    return r.stdout.strip().splitlines()[-1] if r.stdout.strip() else "?"


def usable_core_types(candidates: Iterable[str] = CORE_TYPES) -> dict[str, str]:
    """core type → kernel, for the candidates this CPU runs, one core type per distinct kernel (the first)."""
    out: dict[str, str] = {}
    seen: set[str] = set()
    for t in candidates:
        k = blas_kernel(t)
        if k is None or (k != "?" and k in seen):
            continue
        seen.add(k)
        out[t] = k
    return out


def eval_in_subprocess(paths: Sequence[str | Path], agent: str, out: str | Path, env: Mapping[str, str],
                       jobs: int = 1, cwd: str | Path | None = None) -> None:
    """`symbolic-fiser eval PATHS --agent AGENT --out OUT` in a fresh interpreter with environment `env`;
    RuntimeError with its stderr if it fails."""
    cmd = [sys.executable, "-m", "symbolic_fiser", "eval", *map(str, paths), "--agent", agent, "--out", str(out),
           "--jobs", str(jobs), "--no-progress"]
    r = subprocess.run(cmd, env=dict(env), capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        raise RuntimeError(f"eval under {env.get('OPENBLAS_CORETYPE')!r} failed:\n{r.stderr[-2000:]}")


def digest(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


_DRIVER = r"""
import sys
from symbolic_fiser.evaluation.loop import run_eval, write_predictions
out, agents, paths = sys.argv[1], sys.argv[2].split(","), sys.argv[3:]
for agent in agents:
    write_predictions(run_eval(paths, agent, progress=False), f"{out}/{agent}.jsonl", agent)
"""


def predictions_in_subprocess(paths: Sequence[str | Path], agents: Sequence[str], out_dir: str | Path,
                              env: Mapping[str, str], cwd: str | Path | None = None) -> dict[str, Path]:
    """The prediction file of each agent on `paths`, made in one fresh interpreter with environment `env`
    (cheaper than one `eval` process per agent); agent → file in `out_dir`."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([sys.executable, "-c", _DRIVER, str(out_dir), ",".join(agents), *map(str, paths)],
                       env=dict(env), capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        raise RuntimeError(f"predictions under {env.get('OPENBLAS_CORETYPE')!r} failed:\n{r.stderr[-2000:]}")
    return {a: out_dir / f"{a}.jsonl" for a in agents}
