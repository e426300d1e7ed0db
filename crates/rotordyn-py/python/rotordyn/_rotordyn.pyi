"""Type stubs of the extension module (the docstrings are in the module itself)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from ._result import Result

__version__: str

class ConfigError(ValueError): ...
class RotordynError(RuntimeError): ...

class System:
    def __init__(
        self,
        config: Optional[Union[str, os.PathLike]] = None,
        overrides: Optional[Mapping[str, Any]] = None,
    ) -> None: ...
    @property
    def omega1_rad_s(self) -> float: ...
    @property
    def reference_length_m(self) -> float: ...
    @property
    def source(self) -> str: ...
    def check(self) -> Dict[str, Any]: ...
    def modes(self) -> Dict[str, Any]: ...
    def sweep(
        self,
        omega_bars: Optional[Sequence[float]] = None,
        omega_from: Optional[float] = None,
        omega_to: Optional[float] = None,
        points: Optional[int] = None,
        direction: str = "both",
        start: str = "continue",
        threads: Optional[int] = None,
    ) -> Result: ...
    def frc(
        self,
        method: str = "hbm",
        sweep: str = "frequency",
        omega_from: Optional[float] = None,
        omega_to: Optional[float] = None,
        harmonics: int = 15,
        *,
        lock_ratio: Optional[str] = None,
        oversampling: int = 4,
        stability: bool = True,
        stability_method: str = "monodromy",
        stability_stride: int = 1,
        harmonic_tolerance: Optional[float] = None,
        max_harmonics: int = 31,
        max_points: int = 20000,
        max_branches: int = 8,
        allow_partial: bool = False,
        omega_bars: Optional[List[float]] = None,
        truncation: str = "box",
        spin_harmonics: int = 2,
        support_harmonics: int = 8,
        diamond_order: int = 8,
        time_checks: int = 4,
    ) -> Result: ...
    def orbit(
        self,
        omega_bar: float,
        approach_from: Optional[float] = None,
        approach_steps: int = 10,
        samples: int = 65536,
        plot_periods: int = 4,
    ) -> Result: ...
    def poincare(
        self,
        omega_bar: float,
        strobe: str = "support",
        points: int = 400,
        discard: int = 50,
    ) -> Result: ...
    def resonances(
        self,
        omega_bars: Optional[Sequence[float]] = None,
        omega_from: Optional[float] = None,
        omega_to: Optional[float] = None,
        points: Optional[int] = None,
        direction: str = "both",
        start: str = "continue",
        threads: Optional[int] = None,
    ) -> Dict[str, Any]: ...
