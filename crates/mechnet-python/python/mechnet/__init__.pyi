from typing import Any, Mapping, Optional, Sequence

import numpy as np

class CompileError(Exception):
    diagnostics: list[dict[str, Any]]

def compile(text: str, files: Optional[Mapping[str, str]] = ..., set: Optional[Mapping[str, Any]] = ...) -> Module: ...
def load(path: str, set: Optional[Mapping[str, Any]] = ...) -> Module: ...

class Admittance:
    num: np.ndarray
    den: np.ndarray
    symbolic: Optional[str]
    def __call__(self, s: Any) -> Any: ...

class Network:
    name: str
    admittance: Admittance
    positive_real: bool
    verdict: str

class Vehicle:
    name: str
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    poles: np.ndarray
    stability: str
    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...
    def frequency_response(self, input: str, output: str, hz: Sequence[float] | np.ndarray) -> np.ndarray: ...
    def to_control(self) -> Any: ...

class Module:
    @property
    def networks(self) -> list[str]: ...
    @property
    def vehicles(self) -> list[str]: ...
    def network(self, name: str) -> Network: ...
    def vehicle(self, name: str) -> Vehicle: ...
    def simulate(self, vehicle: str, road: str, until: float = ..., dt: float = ..., outputs: Optional[Sequence[str]] = ...) -> dict[str, Any]: ...
    def check(self) -> list[dict[str, Any]]: ...
