"""Type stubs of the native module freefloat._core (kept in step with crates/freefloat-py)."""

__version__: str
