"""Type stubs of the extension module (dea_toolkit._core)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Union

Result = Dict[str, Any]

class SceneError(ValueError):
    """A scene, or a key of it, is invalid, or lacks what a question needs."""

class AnalysisError(ValueError):
    """A question has no answer, or an argument is invalid."""

class Scene:
    """A scene: actuator, film, damping and drive. Frozen; ``with_values`` gives a new one."""

    @staticmethod
    def load(path: Union[str, "PathLike[str]"]) -> "Scene":
        """Reads a scene file (TOML)."""
    @staticmethod
    def from_toml(text: str) -> "Scene":
        """A scene from its TOML text."""
    def with_values(self, values: Dict[str, Union[float, Sequence[float]]]) -> "Scene":
        """A new scene with key paths set (``{"actuator.frame_radius": 0.04}``), validated."""
    def get(self, key: str) -> Optional[float]:
        """The value of a numeric key path, or None where it is unset."""
    def batch(
        self,
        designs: Sequence[Dict[str, Union[float, Sequence[float]]]],
        question: str,
        **arguments: Any,
    ) -> List[Union[Result, SceneError, AnalysisError]]:
        """One question (a method's name, with its keyword arguments) of each design (keys to
        set, as ``with_values`` takes them), in parallel without the GIL; a design without an
        answer has its error in its place."""
    def equilibrium(self, voltage: float) -> Result:
        """The static equilibrium at ``voltage`` (V)."""
    def static_curve(self, voltages: Sequence[float]) -> Result:
        """The static curve at ``voltages`` (V); each field also as an array."""
    def failure(self) -> Result:
        """The first failure on the static path: mode, voltage (V), displacement (m)."""
    def characterise(
        self,
        voltages: Sequence[float],
        amplitude: Optional[float] = None,
        frequency: Optional[float] = None,
        bias: float = 0.0,
        capacitance_noise: Optional[float] = None,
    ) -> Result:
        """The standard characterisation, as ``dea characterise``: ``static.points`` at
        `voltages` (V) and, with `amplitude` and `frequency`, the ``cycle``."""
    def creep(self, voltage: float, duration: float, sample_rate: float) -> Result:
        """A viscoelastic film's creep under a step to `voltage` (V), as ``dea creep``."""
    def modes(self, bias: float = 0.0) -> Result:
        """A viscoelastic film's modes at a DC bias (V), as ``dea modes``."""
    def natural_frequency(self, bias: float = 0.0) -> Result:
        """The small-signal natural frequency (Hz) at a DC bias (V)."""
    def response(
        self,
        amplitude: float,
        frequencies: Sequence[float],
        bias: float = 0.0,
        method: Optional[str] = None,
        harmonics: Optional[int] = None,
        tolerance: Optional[float] = None,
    ) -> Result:
        """Steady amplitudes (m) at ``frequencies`` (Hz) under Phi_dc + Phi_ac sin(2 pi f t) (V).

        ``method`` is "harmonic-balance" (the default, 8 harmonics) or "shooting"; with
        ``tolerance`` (relative, instead of both) every point meets it and carries its
        ``error_estimate`` and the method ``chosen``. A scene with ``[circuit]`` gives each
        point's orbit through the circuit with its ``cycle`` (harmonic balance of
        ``harmonics`` harmonics of f, D and the film's charge as Fourier series, or shooting;
        a tolerance is refused naming ``method``)."""
    def simulate(
        self,
        amplitude: float,
        frequency: float,
        duration: float,
        sample_rate: float,
        bias: float = 0.0,
        tolerance: Optional[float] = None,
    ) -> Result:
        """A transient from rest: time (s), displacement (m), velocity (m/s); to ``tolerance`` (m) in D if given.

        A scene with ``[circuit]`` also gives film_voltage (V), current (A) and charge (C) at
        each sample and ``circuit`` (the energy balance, the current's peak and rms, the
        current limit's switches); it takes no ``tolerance``."""
    def envelope(self, frequencies: Sequence[float], bias: float = 0.0) -> Result:
        """The safe operating envelope at ``frequencies`` (Hz): amplitude_limit (V), limit, stroke (m).

        Through a scene's ``[circuit]`` the amplitude is the source's, the limits met at the
        film's own voltage (``through_circuit`` in the result)."""
    def branch(
        self,
        start: float,
        stop: float,
        parameter: str = "frequency",
        amplitude: float = 0.0,
        bias: float = 0.0,
        frequency: Optional[float] = None,
        method: str = "harmonic-balance",
        harmonics: int = 8,
    ) -> Result:
        """A branch of periodic orbits traced by continuation (Hz, or V for amplitude and bias).

        Through a scene's ``[circuit]``, by ``method="shooting"`` only (harmonic balance is
        refused naming ``method``), each point with its ``cycle``."""
    def fit(
        self,
        data: Union[str, "PathLike[str]"],
        parameters: Sequence[str],
        amplitude: Optional[float] = None,
        bias: float = 0.0,
        frequency: Optional[float] = None,
    ) -> Result:
        """Scene keys fitted to a CSV of measurements, as ``dea fit``."""
    def optimise(
        self,
        objective: str,
        vary: Dict[str, Sequence[float]],
        voltage: Optional[float] = None,
        amplitude: Optional[float] = None,
        bias: float = 0.0,
        target: Optional[float] = None,
        margin: float = 1.0,
        starts: int = 8,
    ) -> Result:
        """The best design in a box of scene keys, as ``dea optimise``."""
    def run(self, out: Union[str, "PathLike[str]"], only: Optional[str] = None, keep_going: bool = False) -> Result:
        """Every study of the scene written to the directory ``out``, as ``dea run`` writes it."""
    def __reduce__(self) -> Any: ...
