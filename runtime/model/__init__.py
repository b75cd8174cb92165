"""The compiled model: generated C loaded through ctypes (compile cache in `compile`, loader in `compiled`)."""

from armguard.runtime.model.compile import CompileError, CompilerNotFound
from armguard.runtime.model.compiled import GENERATED_DIR, Model, StaleModelError, load_model

__all__ = ["load_model", "Model", "StaleModelError", "CompileError", "CompilerNotFound", "GENERATED_DIR"]
