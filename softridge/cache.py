"""On-disk cache of static solutions and their outputs, one entry per scene.

An entry is keyed by a hash of everything its numbers depend on: the parameters,
the model, the resolution (all of its fields, so custom resolutions are safe) and the
library version. It holds ``<key>.json`` (the outputs computed so far, e.g. h_r and
β for each n and sampling, plus a SHA-256 of themselves and of the solution file) and
``<key>.npz`` (the `RidgeSolution`). Files are written to a temporary name
(``<key>.json.XXXX.tmp``, ``<key>.npz.XXXX.tmp``: never read), synced and renamed,
the solution first and the outputs last, so a killed process leaves either the old
entry or the new one, never half of one: the outputs file is the commit, and a
solution whose checksum does not match its outputs file is not used (only re-solved
when a new output needs it; the outputs stay valid). An outputs file that fails its
checksum is removed and recomputed.

Processes that share a cache (a sweep's workers, figures run side by side, two notebooks)
compute a scene once: `SceneCache.claim` holds a lock on the scene's byte of the folder's
``.locks`` file while one of them computes it, and the others wait for its entry instead of
solving it again. The system releases the lock of a process that dies.

A directory that cannot be written raises `CacheWriteError` (an OSError naming the
directory): `SceneCache.check_writable` before a sweep computes anything, `store` when a
write fails (disk full); the temporary file is removed and the entry left as it was.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import io
import json
import os
import tempfile
from pathlib import Path

from .errors import CacheWriteError
from .resolution import Resolution
from .scene import Scene
from .solution import RidgeSolution

CACHE_FORMAT = 2  # 2: keyed by the material's description
LOCKS = ".locks"  # one byte-range lock per scene (at the key's offset): one file, not one per entry


def scene_key(scene: Scene, resolution: Resolution, version: str) -> str:
    """Hex digest naming a scene's entry (floats by repr: exact, not rounded)."""
    spec = {
        "format": CACHE_FORMAT,
        "version": version,
        "s": repr(float(scene.s)),
        "theta_s": repr(float(scene.theta_s)),
        "material": {k: (repr(v) if isinstance(v, float) else v) for k, v in scene.material.to_dict().items()},
        "resolution": dataclasses.asdict(resolution),
    }
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:32]


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _atomic_write(path: Path, data: bytes) -> None:
    """``data`` to ``path`` through a synced temporary file in the same folder, renamed."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _reason(err: OSError) -> str:
    return err.strerror or str(err) or type(err).__name__


@dataclasses.dataclass(frozen=True)
class SceneCache:
    """A cache directory (created on first write)."""

    root: Path

    def __post_init__(self):
        object.__setattr__(self, "root", Path(self.root))
        if self.root.exists() and not self.root.is_dir():
            raise ValueError(f"cache_dir must be a directory, got the file {str(self.root)!r}")

    def _paths(self, key: str) -> tuple[Path, Path]:
        return self.root / f"{key}.json", self.root / f"{key}.npz"

    def outputs(self, key: str) -> dict:
        """The outputs stored for a scene ({} when none, or when the entry is corrupt)."""
        meta, _ = self._paths(key)
        try:
            record = json.loads(meta.read_bytes())
            body = json.dumps(record["outputs"], sort_keys=True).encode()
            if record.get("format") != CACHE_FORMAT or record["sha256"] != _digest(body):
                raise ValueError("checksum mismatch")
            return dict(record["outputs"])
        except (FileNotFoundError, NotADirectoryError):
            return {}
        except OSError as err:
            raise CacheWriteError(f"cache_dir: cannot read the cache directory {str(self.root)!r}: "
                                  f"{_reason(err)}") from err
        except (ValueError, KeyError, TypeError, UnicodeDecodeError):
            self._discard(key)
            return {}

    def solution(self, key: str) -> RidgeSolution | None:
        """The stored solution, or None when absent or when it fails its checksum.

        A solution file that does not match its outputs file (a write killed between the
        two renames, a damaged file) is not used; the outputs stay valid, and the next
        `store` with a solution replaces the file.
        """
        meta, npz = self._paths(key)
        try:
            record = json.loads(meta.read_bytes())
            expected = record["solution_sha256"]
            data = npz.read_bytes()
        except (OSError, ValueError, KeyError, TypeError, UnicodeDecodeError):
            return None
        if expected is None or _digest(data) != expected:
            return None
        try:
            return RidgeSolution.load(io.BytesIO(data))
        except Exception:  # an npz that passes its hash but not the loader: a format change
            self._discard(key)
            return None

    def check_writable(self) -> None:
        """Create the directory and a file in it (then remove it).

        Raises
        ------
        CacheWriteError
            Naming the directory, when either fails (read-only, not creatable).
        """
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.root, prefix=".write-test.", suffix=".tmp")
            os.close(fd)
            os.unlink(tmp)
        except OSError as err:
            raise CacheWriteError(f"cache_dir: cannot write to the cache directory {str(self.root)!r}: "
                                  f"{_reason(err)}") from err

    @contextlib.contextmanager
    def claim(self, key: str):
        """Hold the scene ``key`` for this process while it computes it (blocks while another holds it).

        A POSIX record lock on one byte of ``<root>/.locks``, at an offset given by the key:
        released when the process ends, however it ends. Where no lock can be taken (no
        ``fcntl``, a folder that cannot be written) the scene is computed without one.
        Record locks belong to processes: threads of one process do not exclude each other
        (at worst a scene is computed twice, as without the lock).

        Parameters
        ----------
        key : str
            The scene's key (`scene_key`).
        """
        try:
            import fcntl
        except ImportError:  # not POSIX: no lock, at worst a scene computed twice
            yield
            return
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.root / LOCKS, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError:  # a read-only cache: nothing will be stored, so nothing to guard
            yield
            return
        offset = int(key[:12], 16)  # a collision only makes two scenes take turns
        try:
            fcntl.lockf(fd, fcntl.LOCK_EX, 1, offset)
            yield
        finally:
            os.close(fd)  # closing releases the lock

    def store(self, key: str, outputs: dict, solution: RidgeSolution | None = None) -> None:
        """Write a scene's outputs (merged over what is stored) and optionally its solution.

        Raises
        ------
        CacheWriteError
            Naming the directory, when a write fails (the entry is left as it was).
        """
        meta, npz = self._paths(key)
        merged = self.outputs(key) | outputs
        if "failure" not in outputs:
            merged.pop("failure", None)  # a successful retry replaces the failure
        sha = None
        try:
            sha = json.loads(meta.read_bytes()).get("solution_sha256")
        except (OSError, ValueError, AttributeError):
            pass
        data = None
        if solution is not None:
            buf = io.BytesIO()
            solution.save(buf)
            data = buf.getvalue()
            sha = _digest(data)
        body = json.dumps(merged, sort_keys=True)
        record = {"format": CACHE_FORMAT, "outputs": json.loads(body), "sha256": _digest(body.encode()),
                  "solution_sha256": sha}
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            if data is not None:
                _atomic_write(npz, data)  # the solution first: the outputs file commits the entry
            _atomic_write(meta, json.dumps(record).encode())
        except OSError as err:
            raise CacheWriteError(f"cache_dir: cannot write the entry {key} to {str(self.root)!r}: "
                                  f"{_reason(err)}") from err

    def _discard(self, key: str) -> None:
        for p in self._paths(key):
            try:
                p.unlink(missing_ok=True)
            except OSError:  # a read-only cache: the entry is ignored, not removed
                pass
