"""A URDF's model, derived on first use into the user cache beside its imported spec (for `load_model`).

The import itself (URDF -> spec TOML) is `armguard.derive.urdf.to_spec.cached_spec`, at the spec layer; deriving
needs the derive stage (SymPy, CasADi), so it lives here, at the model layer that `runtime/model/compiled.py`
calls from.
"""

from __future__ import annotations

from pathlib import Path

from armguard.derive.urdf.to_spec import URDFError, cached_spec


def ensure_derived(path, base: str | None = None, tip: str | None = None, snap: bool = False) -> Path:
    """cached_spec(path, ...), with its model derived beside it when missing or stale (one process at a time)."""
    import fcntl

    from armguard.derive.spec import generated_dir_for, load_spec

    spec_path = cached_spec(path, base=base, tip=tip, snap=snap)
    spec = load_spec(spec_path)
    gen = generated_dir_for(spec)

    def fresh() -> bool:
        from armguard.validate import load_manifest

        try:
            m = load_manifest(gen / "manifest.json", spec)      # the format this runtime reads, of this spec
            return (gen / "model.c").is_file() and m["hashes"]["spec_sha256"] == spec.sha256
        except (OSError, ValueError, KeyError, TypeError):      # InputError is a ValueError
            return False

    if fresh():
        return spec_path
    try:
        from armguard.derive.pipeline import derive_robot
    except ImportError:
        raise URDFError(path, "<file>", "deriving a URDF's model needs SymPy and CasADi: "
                                        "pip install 'armguard[derive]'") from None
    with open(spec_path.parent / ".derive.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not fresh():
            from armguard.console import LOG

            LOG.info(f"{Path(path).name}: deriving {spec.name} (n = {spec.n}) into {gen} ...")
            derive_robot(spec_path)
    return spec_path
