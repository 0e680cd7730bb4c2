"""Optional compiled evaluation: the hot CasADi functions generated as C, compiled once, kept on disk.

A regime's residual with its Jacobian (:class:`capstan_ocp.newton.Newton`) and its output function
(:meth:`capstan_ocp.assembler.Problem.evaluate`) are SX functions, which CasADi runs in its
virtual machine at a few nanoseconds an instruction. Generated as C and compiled, they run about
eight times faster (the residual and Jacobian of the default mesh's arc regime, 656 unknowns, 8.3
us against 66-86 us, release 0.13: bench/codegen_step.py). The sparse QR of each Newton step is
not interpreted code, and compiling it changes nothing (132-151 us against 139 us). So where
compiled evaluation is on, Newton's method factorises with the package's own sparse LU instead
(:mod:`capstan_ocp.sparse_lu`, :file:`sparse_lu.c`: refactorised on its last pivots, 40 + 10 us a
step against the QR's 141 us), and four kernels of a sweep step run as C
(:mod:`capstan_ocp.kernels`, :file:`kernels.c`: the grading, the self-contact margin, a
solution's path and the collocation polynomial's resampling sums, to the same doubles). Those two
C files are compiled into the same cache (:func:`c_library`), once, in about 0.2 s each. With
the LU and the first two kernels a warm sweep point (the median of a sweep's points'
``stats["wall_time"]``) took 0.49 ms against 0.82 ms, and a design map of 10^5 scenes on 2
processes 34.1 s against 53.3 s (release 0.17, bench/compiled_speed.py; the four ways of
evaluation and factorisation: bench/sparse_lu.py), the answers the same to 3e-15; with all four,
0.77 to 0.86 times 0.17's warm point in turns on one host (release 0.18,
``bench/warm_start.py --tree --compiled``; ``bench/compiled_speed.py``, noisier, nearer 0.9).

It pays on long runs only: a fresh process spends about 0.09 s more on its imports and first
solve (loading and hashing the libraries), and about 0.07 s more again on its first sweep, so that
a sweep in a fresh process gains only past about 600 points (``python bench/compiled_speed.py
--fresh``); a design map, or a session that solves on, gains throughout.

It is off by default. ``CAPSTAN_OCP_COMPILE=1`` in the environment turns it on, and any other
value (or none) leaves it off. It is read when a regime's functions are built, so set it before
the first solve; worker processes inherit it. Each function is then

1. serialised, and its SHA-256 (with CasADi's version and the compiler flags) names a shared
   library in the cache, ``$CAPSTAN_OCP_CACHE`` or ``~/.cache/capstan_ocp``, in a subdirectory
   for the CasADi version;
2. if that library is not there, generated as C (``casadi.CodeGenerator``) and compiled by
   ``$CC`` (default ``gcc``) with :data:`FLAGS` into a temporary file, renamed into place (two
   processes compiling the same function both write whole files); a :class:`CompileNotice` says
   so first, since it takes seconds to minutes;
3. loaded with ``casadi.external``, which takes the function's place.

**The one-time cost** is the compiler's, paid for each regime, mesh and route layout (each its own
functions; another d, mu or load reuses them): 4 to 8 s for a default-mesh residual and Jacobian
and 6 to 26 s for a one-pulley output function at ``-O1`` on this 2-core machine, about two
minutes for the functions of a sweep of Fig. 15 (the arc and the point regimes on both rungs'
meshes, and the transition problem's), and over four minutes for the output function of a
two-pulley route's arc regime alone (1.3 MB of C). A function's library is 0.1 to 1 MB. Later
processes load the libraries in milliseconds, with or without a compiler. Where a library is
missing and no compiler runs, or a compilation fails, the solve goes on with CasADi's own
evaluation and a :class:`CompileWarning` says why, once per process.
"""
from __future__ import annotations

import os
import sys
import warnings

import casadi as ca

# (hashlib, shutil, subprocess, tempfile and pathlib are imported where compiled evaluation is on:
# a solve without it imports none of them, 5 ms of a first solve.)

__all__ = ["ENV", "CACHE_ENV", "FLAGS", "CompileWarning", "CompileNotice", "enabled", "cache_dir", "compiled", "library", "c_library"]

#: The environment variable that turns compiled evaluation on (``"1"``).
ENV = "CAPSTAN_OCP_COMPILE"
#: The environment variable naming the cache directory (default ``~/.cache/capstan_ocp``).
CACHE_ENV = "CAPSTAN_OCP_CACHE"
#: The compiler's flags. ``-O1``: ``-O2`` runs the residual 20% faster (6.6 against 8.3 us) for
#: twice the compile time (14 against 8 s); the call around it costs more than the difference.
FLAGS = ("-shared", "-fPIC", "-O1")


class CompileWarning(UserWarning):
    """Compiled evaluation was asked for and is not available: CasADi's own evaluation is used."""


class CompileNotice(UserWarning):
    """A function is being compiled for the cache (once; seconds to minutes)."""


_warned: set = set()


def enabled() -> bool:
    """Whether ``CAPSTAN_OCP_COMPILE=1`` is set."""
    return os.environ.get(ENV) == "1"


def cache_dir():
    """Where the compiled libraries are kept (a :class:`pathlib.Path`): ``$CAPSTAN_OCP_CACHE``, else
    ``~/.cache/capstan_ocp``, in a subdirectory for this CasADi version."""
    from pathlib import Path

    root = os.environ.get(CACHE_ENV) or os.path.join(os.path.expanduser("~"), ".cache", "capstan_ocp")
    return Path(root) / f"casadi-{ca.__version__}"


def _warn(message: str, category: type) -> None:
    """``warnings.warn`` pointing at the first line outside the package: the user's call that led to
    the compilation, however deep in the package it was asked for."""
    package = os.path.dirname(os.path.abspath(__file__)) + os.sep
    frame, level = sys._getframe(1), 2  # (level 2: _warn's caller)
    while frame is not None and (frame.f_code.co_filename.startswith("<") or  # (code a dataclass generated)
                                 os.path.abspath(frame.f_code.co_filename).startswith(package)):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level)


def _warn_once(key: str, reason: str) -> None:
    if key not in _warned:
        _warned.add(key)
        _warn(f"{ENV}=1, but {reason}: what is not in the cache runs as without it (CasADi's "
              f"evaluation, its QR, the Python kernels)", CompileWarning)


#: The compilers that failed in this process: nothing more is generated for them (once is enough
#: to know, and each try would write its C and say so first).
_failed: set = set()


def compiled(fun: ca.Function) -> ca.Function:
    """``fun`` compiled (see the module's docstring), or ``fun`` itself when compiled evaluation is
    off, or not available (with a :class:`CompileWarning`).

    The compiled function has the same inputs, outputs and sparsity; its results agree with
    ``fun``'s to round-off (the C compiler may contract or reorder floating-point operations).
    """
    if not enabled():
        return fun

    def generate(folder: str, source: str) -> None:
        gen = ca.CodeGenerator(source, {"with_header": False})  # (a plain file name, written to its prefix)
        gen.add(fun)
        gen.generate(folder + os.sep)

    lib = library(fun.name(), fun.serialize(), generate, f"{fun.name()} ({fun.n_instructions()} instructions)")
    return fun if lib is None else ca.external(fun.name(), str(lib))


def library(name: str, text: str, generate, what: str, flags: tuple = FLAGS):
    """The cached shared library of a C source: its path (a :class:`pathlib.Path`), compiled first
    if it is not in the cache, or None (with a :class:`CompileWarning`) where no compiler runs or
    the compilation fails.

    ``text`` (the function's serialisation, or the C source itself), CasADi's version and
    :data:`FLAGS` name the library by their SHA-256; ``generate(folder, source)`` writes the C file
    named ``source`` into ``folder``; ``what`` names it in the :class:`CompileNotice`; ``flags`` are
    the compiler's (:data:`FLAGS` by default).
    """
    import hashlib
    import shutil
    import subprocess
    import tempfile

    key = hashlib.sha256("\n".join((ca.__version__, *flags, text)).encode()).hexdigest()[:24]
    folder = cache_dir()
    lib = folder / f"{name}_{key}.so"
    if lib.exists():
        return lib
    compiler = os.environ.get("CC") or "gcc"
    if compiler in _failed:
        return None
    if shutil.which(compiler) is None:
        _warn_once(compiler, f"no C compiler {compiler!r} found (CC, or gcc on the PATH)")
        return None
    _warn(f"capstan_ocp: compiling {what} into {folder}, once (seconds to minutes)", CompileNotice)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=folder) as tmp:
            source = f"{name}_{key}.c"
            generate(tmp, source)
            built = os.path.join(tmp, "lib.so")
            subprocess.run([compiler, *flags, os.path.join(tmp, source), "-o", built], check=True,
                           capture_output=True, text=True)
            os.replace(built, lib)  # (two processes compiling the same library both write whole files)
    except (OSError, subprocess.CalledProcessError) as exc:
        if isinstance(exc, subprocess.CalledProcessError):
            detail = (exc.stderr or "").strip().splitlines()[-1:] or [f"{compiler} exited with {exc.returncode}"]
            detail = detail[0]
        else:
            detail = str(exc)
        _failed.add(compiler)
        _warn_once(compiler, f"compiling {name} failed ({detail})")
        return None
    return lib


_c_libraries: dict = {}


def c_library(source: str, what: str, flags: tuple = FLAGS):
    """The package's C source file ``source`` (``"sparse_lu.c"``), compiled into the cache by
    :func:`library` if it is not there, and loaded (a :class:`ctypes.CDLL`); None where no compiler
    runs or the compilation fails (with a :class:`CompileWarning`). Loaded once a process."""
    if source not in _c_libraries:
        import ctypes
        from importlib import resources

        text = resources.files(__package__).joinpath(source).read_text()

        def generate(folder: str, name: str) -> None:
            with open(os.path.join(folder, name), "w") as f:
                f.write(text)

        path = library(source.removesuffix(".c"), text, generate, what, flags)
        _c_libraries[source] = None if path is None else ctypes.CDLL(str(path))
    return _c_libraries[source]
