"""Compile a CasADi function to C once and reuse it (the NMPC's QP-data speed lever).

The generated source is hashed; the shared library lives in a cache folder
(``$SHIPLANDING_CACHE``, else ``~/.cache/shiplanding``) so each machine compiles a given
function once (about 3 s). Without a working C compiler the CasADi virtual machine
evaluates the same function instead (slower, same numbers).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path

import casadi as ca

COMPILE_FLAGS = ("-O2", "-shared", "-fPIC")


def cache_dir() -> Path:
    root = os.environ.get("SHIPLANDING_CACHE") or Path.home() / ".cache" / "shiplanding"
    return Path(root)


def compiled(function: ca.Function) -> ca.Function:
    """Return a compiled equivalent of ``function``, or ``function`` if compiling fails."""
    compiler = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    if compiler is None:
        warnings.warn("no C compiler found; the NMPC runs CasADi's interpreter (slower)", stacklevel=2)
        return function
    name = function.name()
    with tempfile.TemporaryDirectory() as tmp:
        generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        generator.add(function)
        generator.generate(tmp + os.sep)
        source = Path(tmp, f"{name}.c").read_bytes()
        digest = hashlib.sha256(source + " ".join(COMPILE_FLAGS).encode()).hexdigest()[:16]
        library = cache_dir() / f"{name}_{digest}.so"
        if not library.exists():
            library.parent.mkdir(parents=True, exist_ok=True)
            partial = library.with_suffix(f".{os.getpid()}.tmp")
            result = subprocess.run([compiler, *COMPILE_FLAGS, "-o", str(partial), str(Path(tmp, f"{name}.c")), "-lm"],
                                    capture_output=True, text=True)
            if result.returncode != 0:
                warnings.warn(f"compiling {name} failed ({result.stderr.strip()[:200]}); using CasADi's interpreter",
                              stacklevel=2)
                return function
            os.replace(partial, library)  # atomic: parallel workers never load a half-written file
    return ca.external(name, str(library))
