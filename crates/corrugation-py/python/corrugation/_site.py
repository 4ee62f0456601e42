"""Pass-speed distributions and the site (the site file's sections as Python
values). Bad values raise ``TypeError`` or ``ValueError`` naming the key; the
library's notes (e.g. mixture weights normalised to sum to 1) are issued as
:class:`Note` warnings, as the CLI prints them."""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._results import Note, _Result, _readonly

PathLike = Union[str, Path]


def _number(key: str, v: Any) -> float:
    """``v`` as a float: TypeError unless a real number, ValueError unless finite
    (both naming ``key``)."""
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"invalid `{key}`: must be a number, got {type(v).__name__} {v!r}")
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"invalid `{key}`: must be finite, got {f}")
    return f


def _set_numbers(obj: Any, prefix: str = "") -> None:
    """Checks and converts every float field of the frozen dataclass ``obj``."""
    for f in dataclasses.fields(obj):
        object.__setattr__(obj, f.name, _number(prefix + f.name, getattr(obj, f.name)))


class _Speed(_Result):
    """A pass-speed distribution (the ``[speed]`` table of the site file)."""

    def to_dict(self) -> Dict[str, Any]:  # the site file's keys
        raise NotImplementedError

    def _json(self) -> str:
        return json.dumps(self.to_dict())

    @property
    def mean_speed_kmh(self) -> float:
        """Mean speed (km/h)."""
        return _core.speed_summary(self._json())[0]

    @property
    def sd_speed_kmh(self) -> float:
        """Standard deviation of the speed (km/h)."""
        return _core.speed_summary(self._json())[1]

    def pdf(self, speeds_kmh: Any) -> np.ndarray:
        """Probability density per km/h at ``speeds_kmh`` (a read-only array)."""
        return _readonly(_core.speed_pdf(self._json(), np.ascontiguousarray(speeds_kmh, dtype=float)))


@dataclass(frozen=True)
class Normal(_Speed):
    """Normal distribution of pass speeds, mean and sd in km/h."""

    mean_kmh: float
    sd_kmh: float

    def __post_init__(self) -> None:
        _set_numbers(self)

    def to_dict(self) -> Dict[str, Any]:
        return {"distribution": "normal", "mean_kmh": self.mean_kmh, "sd_kmh": self.sd_kmh}


@dataclass(frozen=True)
class Uniform(_Speed):
    """Uniform distribution of pass speeds on [min_kmh, max_kmh]."""

    min_kmh: float
    max_kmh: float

    def __post_init__(self) -> None:
        _set_numbers(self)

    def to_dict(self) -> Dict[str, Any]:
        return {"distribution": "uniform", "min_kmh": self.min_kmh, "max_kmh": self.max_kmh}


@dataclass(frozen=True)
class Constant(_Speed):
    """Every pass at ``speed_kmh``."""

    speed_kmh: float

    def __post_init__(self) -> None:
        _set_numbers(self)

    def to_dict(self) -> Dict[str, Any]:
        return {"distribution": "constant", "speed_kmh": self.speed_kmh}


@dataclass(frozen=True)
class Empirical(_Speed):
    """Kernel density estimate of a speed log CSV (``speed_kmh`` column)."""

    file: str

    def __post_init__(self) -> None:
        if not isinstance(self.file, (str, Path)):
            raise TypeError(f"invalid `file`: must be a path, got {type(self.file).__name__} {self.file!r}")

    def to_dict(self) -> Dict[str, Any]:
        return {"distribution": "empirical", "file": str(self.file)}


@dataclass(frozen=True)
class Mixture(_Speed):
    """Mixture of distributions: ``[(weight, distribution), ...]``."""

    components: Tuple[Tuple[float, _Speed], ...]

    def __init__(self, components: Sequence[Tuple[float, _Speed]]):
        checked = []
        for i, c in enumerate(components):
            if not (isinstance(c, (tuple, list)) and len(c) == 2):
                raise TypeError(f"invalid `components[{i}]`: must be a (weight, distribution) pair, got {c!r}")
            w, d = c
            if not isinstance(d, _Speed):
                raise TypeError(f"invalid `components[{i}]`: the distribution must be Normal, Uniform, "
                                f"Constant, Empirical or Mixture, got {type(d).__name__}")
            checked.append((_number(f"components[{i}].weight", w), d))
        object.__setattr__(self, "components", tuple(checked))

    def to_dict(self) -> Dict[str, Any]:
        comps = []
        for w, d in self.components:
            c = dict(d.to_dict())
            c["weight"] = w
            comps.append(c)
        return {"distribution": "mixture", "components": comps}


@dataclass(frozen=True)
class Mode:
    """One mode of the 2D model (Table 1): Kc (-), natural frequency (rad/s), damping ratio (-)."""

    kc: float
    natural_frequency_rad_s: float
    damping_ratio: float

    def __post_init__(self) -> None:
        _set_numbers(self)


class Site:
    """A validated site (the TOML site file): traffic, speed distribution, the 2D
    model (Table 1) and the 3D model's sections. Immutable."""

    __slots__ = ("_inner",)

    def __init__(self, inner: "_core.Site"):
        if not isinstance(inner, _core.Site):
            raise TypeError("Site(...) wraps a native site: use Site.from_toml, from_toml_str, "
                            "from_dict, new or case_study")
        self._inner = inner

    @staticmethod
    def _noted(inner: "_core.Site") -> "Site":
        """The site, its notes (the CLI's ``note:`` lines) issued as :class:`Note`."""
        for note in inner.notes:
            warnings.warn(note, Note, stacklevel=3)
        return Site(inner)

    @staticmethod
    def from_toml(path: PathLike) -> "Site":
        """Reads a site file (TOML). OSError if unreadable, ValueError if invalid."""
        return Site._noted(_core.Site.from_toml(_path_arg("path", path)))

    @staticmethod
    def from_toml_str(text: str, base_dir: Optional[PathLike] = None) -> "Site":
        """A site from TOML text; ``base_dir`` resolves relative file names."""
        if not isinstance(text, str):
            raise TypeError(f"invalid `text`: must be TOML text (str), got {type(text).__name__}")
        base = None if base_dir is None else _path_arg("base_dir", base_dir)
        return Site._noted(_core.Site.from_toml_str(text, base))

    @staticmethod
    def case_study() -> "Site":
        """The embedded case-study site (Table 1, Section 3 of the paper)."""
        return Site(_core.Site.case_study())

    @staticmethod
    def from_dict(d: Mapping[str, Any], base_dir: Optional[PathLike] = None) -> "Site":
        """A site from a dict with the site file's keys (``name``, ``traffic``,
        ``speed``, ``model``, 3D sections; None is an absent key). A wrong type or a
        value that is not finite raises ``ValueError`` naming the key
        (``speed.mean_kmh``, ``model.modes[0].kc``)."""
        if not isinstance(d, Mapping):
            raise TypeError(f"invalid site: must be a dict of the site file's keys, got {type(d).__name__}")
        base = None if base_dir is None else _path_arg("base_dir", base_dir)
        return Site._noted(_core.Site.from_json(json.dumps(_plain(d), allow_nan=False), base))

    @staticmethod
    def new(
        speed: _Speed,
        kb: float,
        modes: Sequence[Mode],
        wheelset_passes_per_year: Optional[float] = None,
        name: str = "",
    ) -> "Site":
        """A site from Python values: speed distribution, Kb and the modes of Table 1."""
        if not isinstance(speed, _Speed):
            raise TypeError(f"invalid `speed`: must be Normal, Uniform, Constant, Empirical or Mixture, "
                            f"got {type(speed).__name__}")
        for i, m in enumerate(modes):
            if not isinstance(m, Mode):
                raise TypeError(f"invalid `modes[{i}]`: must be a corrugation.Mode, got {type(m).__name__}")
        if not isinstance(name, str):
            raise TypeError(f"invalid `name`: must be a str, got {type(name).__name__}")
        d: Dict[str, Any] = {
            "name": name,
            "speed": speed.to_dict(),
            "model": {"kb": _number("kb", kb), "modes": [dataclasses.asdict(m) for m in modes]},
        }
        if wheelset_passes_per_year is not None:
            d["traffic"] = {"wheelset_passes_per_year": _number("wheelset_passes_per_year",
                                                                wheelset_passes_per_year)}
        return Site.from_dict(d)

    def to_dict(self) -> Dict[str, Any]:
        """The site file's sections as a dict."""
        return json.loads(self._inner.to_json())

    def to_toml(self) -> str:
        """The site file (TOML)."""
        return self._inner.to_toml()

    def with_speed(self, speed: _Speed) -> "Site":
        """The same site with another speed distribution."""
        if not isinstance(speed, _Speed):
            raise TypeError(f"invalid `speed`: must be Normal, Uniform, Constant, Empirical or Mixture, "
                            f"got {type(speed).__name__}")
        d = self.to_dict()
        d["speed"] = speed.to_dict()
        return Site.from_dict(d)

    @property
    def notes(self) -> Tuple[str, ...]:
        """What the library noted when reading the site (issued as :class:`Note`)."""
        return tuple(self._inner.notes)

    @property
    def name(self) -> str:
        return self._inner.name

    @property
    def source(self) -> str:
        return self._inner.source

    @property
    def wheelset_passes_per_year(self) -> Optional[float]:
        return self._inner.wheelset_passes_per_year

    @property
    def mean_speed_kmh(self) -> float:
        """Mean of the pass-speed distribution (km/h)."""
        return self._inner.mean_speed_kmh

    @property
    def sd_speed_kmh(self) -> float:
        """Standard deviation of the pass-speed distribution (km/h)."""
        return self._inner.sd_speed_kmh

    def __repr__(self) -> str:
        return f"Site(name={self.name!r}, source={self.source!r})"


def _plain(v: Any, key: str = "") -> Any:
    """``v`` as JSON values; a float that is not finite raises ValueError naming
    its key (JSON has no NaN)."""
    if isinstance(v, _Speed):
        return v.to_dict()
    if isinstance(v, Mode):
        return dataclasses.asdict(v)
    if isinstance(v, Mapping):
        return {k: _plain(x, f"{key}.{k}" if key else str(k)) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x, f"{key}[{i}]") for i, x in enumerate(v)]
    if isinstance(v, np.ndarray):
        return _plain(v.tolist(), key)
    if isinstance(v, (np.integer, np.floating)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        raise ValueError(f"invalid `{key}`: must be finite, got {v}")
    if isinstance(v, Path):
        return str(v)
    return v


def _path_arg(name: str, p: Any) -> str:
    """A path argument as text; TypeError naming ``name`` otherwise."""
    if not isinstance(p, (str, Path)):
        raise TypeError(f"invalid `{name}`: must be a path (str or pathlib.Path), got {type(p).__name__}")
    return str(p)


def _site(site: Any, name: str = "site") -> Any:
    """The native site of the argument ``name``; TypeError naming it otherwise."""
    if not isinstance(site, Site):
        raise TypeError(f"invalid `{name}`: must be a corrugation.Site, got {type(site).__name__}")
    return site._inner


def _inner(site: Any, name: str = "site") -> Any:
    """As :func:`_site`, None allowed."""
    return None if site is None else _site(site, name)


def _roughness(value: Union[None, str, float]) -> Optional[str]:
    """``initial_roughness`` as the core takes it: a spectrum's name, or a level in
    dB written out (the core parses both as ``--initial-roughness``)."""
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError("invalid `initial_roughness`: a spectrum's name (str) or a level "
                        f"in dB re 1 um (float), got {type(value).__name__}")
    return repr(float(value))
