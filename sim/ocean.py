"""The water and air the survey sensors sample: depth, surface temperature, salinity, air temperature
and pressure as smooth fields over position (thesis §5.3: the Algal Bloom depth/temperature map of
Fig. 5.17, the Front Detection temperature/salinity map of Fig. 5.22).

Oceans, chosen by a spec string (`--ocean`):
- `flat`: the thesis SITL's still tank, the plant's configured constants everywhere (20 m, 14 C).
- `shelf[:NAME=VALUE,...]`: a shelf sloping down offshore with seeded bumps and hollows on the floor,
  surface temperature with seeded cool and warm patches of a few tenths of a degree, salinity freshening
  towards the shore, air cooling slightly offshore and a weak synoptic pressure gradient.
- `front[:NAME=VALUE,...]`: the shelf plus a straight surface temperature front (tanh profile).
- a NetCDF file (`PATH.nc`): the user's own grid on latitude/longitude coordinates, read with xarray
  (a GEBCO or NOAA bathymetry extract, optionally with temperature and salinity); what the grid lacks
  comes from the flat ocean.

Presets are laid out in metres north/east of the plant's start position, so the same spec puts the
same water around any start. The wind stays with the sea state (`sim.environment`): it is what pushes
the boat, and the WSO100 reads that same wind. Nothing here reads a clock; features come from a seed.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sim.geodesy import LocalTangentPlane

PRESETS = ("flat", "shelf", "front")
GRID_SUFFIXES = (".nc", ".nc4", ".netcdf", ".grd")
SALINITY_PSU = 33.6             # surface salinity of northern Monterey Bay offshore
SHELF_FEATURES = 14             # seeded bumps and hollows on the floor, patches at the surface
FEATURE_SPREAD_M = 1500.0       # features are scattered this far around the start
PRESSURE_GRADIENT_PA_PER_M = 0.001   # 1 hPa per 100 km: a typical synoptic gradient


@dataclass(frozen=True)
class OceanSample:
    """What the sensors would read at one position; NaN where the ocean does not say (off a grid)."""

    depth_m: float
    water_temperature_c: float
    salinity_psu: float
    air_temperature_c: float
    air_pressure_pa: float


@dataclass(frozen=True)
class ShelfParameters:
    """The `shelf` and `front` presets' knobs; NaN defaults are taken from the plant configuration."""

    depth: float = math.nan          # m at the start (default: the plant's water depth)
    slope: float = 0.01              # depth gained per metre offshore (10 m per km)
    offshore: float = 200.0          # direction the floor deepens to, degrees from north (SSW, as off Soquel Point)
    relief: float = 2.0              # m, largest bump or hollow on the floor
    temperature: float = math.nan    # C, mean surface temperature (default: the plant's water temperature)
    patches: float = 0.3             # C, largest warm or cool surface patch
    salinity: float = SALINITY_PSU   # PSU offshore
    freshening: float = 0.3          # PSU lower per km shoreward
    seed: float = math.nan           # seed of the features (default: the plant's seed)
    # the front (preset `front` only): a straight line through (north, east), running along `heading`
    strength: float = 1.0            # C, warm side minus cool side (thesis §5.3.2: 0.5-1.0 C)
    north: float = -450.0            # m from the start, a point on the front ...
    east: float = 500.0              # ... (defaults: across the Algal Bloom patch, corner to corner)
    heading: float = 45.0            # degrees from north the front runs along; warm to its right
    width: float = 50.0              # m over which the front changes by 76 % (2 tanh(1/2))


_FRONT_ONLY = {"strength", "north", "east", "heading", "width"}
_PARAMETER_NAMES = {f.name for f in fields(ShelfParameters)}


@dataclass(frozen=True)
class OceanSpec:
    kind: str                         # "flat", "shelf", "front" or "grid"
    parameters: ShelfParameters = ShelfParameters()
    path: Path | None = None          # the grid file


def parse_ocean_spec(text: str) -> OceanSpec:
    """`flat`, `shelf[:NAME=VALUE,...]`, `front[:NAME=VALUE,...]` or a NetCDF path; ValueError says what is wrong."""
    text = text.strip()
    name, _, options = text.partition(":")
    if name not in PRESETS:
        if Path(text).suffix.lower() in GRID_SUFFIXES or Path(text).is_file():
            return OceanSpec("grid", path=Path(text))
        raise ValueError(f"unknown ocean {text!r}: choose {', '.join(PRESETS)} or a NetCDF grid file (.nc)")
    values: dict[str, float] = {}
    for item in filter(None, (part.strip() for part in options.split(","))):
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep:
            raise ValueError(f"ocean {name}: expected NAME=VALUE, got {item!r}")
        allowed = sorted(_PARAMETER_NAMES - (_FRONT_ONLY if name == "shelf" else set()))
        if name == "flat" or key not in allowed:
            raise ValueError(f"ocean {name} takes no parameter {key!r}"
                             + (f"; it takes {', '.join(allowed)}" if name != "flat" else ""))
        try:
            number = float(value)
        except ValueError:
            raise ValueError(f"ocean {name}: {key}={value!r} is not a number") from None
        if not math.isfinite(number):
            raise ValueError(f"ocean {name}: {key} must be a finite number, got {value!r}")
        values[key] = number
    parameters = replace(ShelfParameters(), **values)
    if parameters.width <= 0.0:
        raise ValueError(f"ocean {name}: width must be positive, got {parameters.width!r}")
    if parameters.slope < 0.0 or parameters.relief < 0.0 or parameters.patches < 0.0:
        raise ValueError(f"ocean {name}: slope, relief and patches must not be negative")
    return OceanSpec(name, parameters)


class FlatOcean:
    """The same constants everywhere. `exact`: the sensors read them without noise, as the thesis SITL did."""

    exact = True

    def __init__(self, depth_m: float, water_temperature_c: float, air_temperature_c: float,
                 air_pressure_pa: float, salinity_psu: float = SALINITY_PSU) -> None:
        self._sample = OceanSample(depth_m, water_temperature_c, salinity_psu, air_temperature_c, air_pressure_pa)

    def sample(self, lat_deg: float, lon_deg: float) -> OceanSample:
        return self._sample


@dataclass(frozen=True)
class _Feature:
    """A smooth Gaussian bump: amplitude at (north, east), falling off over `radius`."""

    north: float
    east: float
    radius: float
    amplitude: float

    def at(self, north: float, east: float) -> float:
        dn, de = north - self.north, east - self.east
        return self.amplitude * math.exp(-(dn * dn + de * de) / (2.0 * self.radius * self.radius))


def _features(rng: random.Random, amplitude: float, radius_m: tuple[float, float]) -> tuple[_Feature, ...]:
    return tuple(_Feature(rng.uniform(-FEATURE_SPREAD_M, FEATURE_SPREAD_M), rng.uniform(-FEATURE_SPREAD_M, FEATURE_SPREAD_M),
                          rng.uniform(*radius_m), rng.uniform(-amplitude, amplitude))
                 for _ in range(SHELF_FEATURES))


class ShelfOcean:
    """The `shelf` and `front` presets about the plant's start (see the module docstring)."""

    exact = False

    def __init__(self, spec: OceanSpec, origin: LocalTangentPlane, flat: FlatOcean) -> None:
        p = spec.parameters
        base = flat.sample(origin.lat0_deg, origin.lon0_deg)
        self.parameters = p
        self.front = spec.kind == "front"
        self._plane = origin
        self._depth0 = base.depth_m if math.isnan(p.depth) else p.depth
        self._temperature0 = base.water_temperature_c if math.isnan(p.temperature) else p.temperature
        self._air_temperature0 = base.air_temperature_c
        self._pressure0 = base.air_pressure_pa
        offshore = math.radians(p.offshore)
        self._offshore = (math.cos(offshore), math.sin(offshore))
        along = math.radians(p.heading)
        self._front_along = (math.cos(along), math.sin(along))
        rng = random.Random(f"ocean/{p.seed!r}")
        self._floor = _features(rng, p.relief, (80.0, 300.0))
        self._patches = _features(rng, p.patches, (60.0, 250.0))

    def offshore_m(self, north: float, east: float) -> float:
        return north * self._offshore[0] + east * self._offshore[1]

    def front_distance_m(self, north: float, east: float) -> float:
        """Signed distance from the front line, positive on its warm (right-hand) side."""
        dn, de = north - self.parameters.north, east - self.parameters.east
        along_n, along_e = self._front_along
        return de * along_n - dn * along_e

    def at(self, north: float, east: float) -> OceanSample:
        p = self.parameters
        offshore = self.offshore_m(north, east)
        depth = self._depth0 + p.slope * offshore + sum(f.at(north, east) for f in self._floor)
        temperature = self._temperature0 + sum(f.at(north, east) for f in self._patches)
        if self.front:
            temperature += 0.5 * p.strength * math.tanh(self.front_distance_m(north, east) / p.width)
        salinity = p.salinity + p.freshening * min(offshore, 0.0) / 1000.0
        air = self._air_temperature0 - 0.2 * offshore / 1000.0 + 0.2 * (temperature - self._temperature0)
        pressure = self._pressure0 + PRESSURE_GRADIENT_PA_PER_M * north
        return OceanSample(max(depth, 0.5), temperature, salinity, air, pressure)

    def sample(self, lat_deg: float, lon_deg: float) -> OceanSample:
        return self.at(*self._plane.to_north_east(lat_deg, lon_deg))


# CF standard names and the names grids use in practice (GEBCO: lat/lon/elevation; NOAA CRM: z or Band1).
_LATITUDE = ("lat", "latitude", "y", "nav_lat")
_LONGITUDE = ("lon", "longitude", "x", "nav_lon")
_DEPTH = (("sea_floor_depth_below_sea_surface", "sea_floor_depth_below_geoid", "depth", "bathymetry"), 1.0)
_ELEVATION = (("height_above_mean_sea_level", "height_above_reference_ellipsoid", "altitude", "elevation",
               "z", "Band1", "topo"), -1.0)
_TEMPERATURE = ("sea_surface_temperature", "sea_water_temperature", "sea_surface_skin_temperature",
                "temperature", "sst", "temp", "analysed_sst")
_SALINITY = ("sea_water_salinity", "sea_water_practical_salinity", "sea_surface_salinity", "salinity", "sss", "salt")


class OceanGridError(ValueError):
    """A NetCDF grid that cannot serve as an ocean; says what it lacks."""


def _find(ds, names) -> str | None:
    """The first data variable whose standard_name or name is one of `names`."""
    for wanted in names:
        for var in ds.data_vars:
            if ds[var].attrs.get("standard_name") == wanted:
                return str(var)
    for wanted in names:
        for var in ds.data_vars:
            if str(var).lower() == wanted.lower():
                return str(var)
    return None


def _coordinate(ds, names, path: Path, what: str) -> str:
    for name in ds.variables:
        if ds[name].attrs.get("standard_name") == what or str(name).lower() in names:
            if ds[name].ndim == 1:
                return str(name)
    raise OceanGridError(f"ocean grid {path} has no one-dimensional {what} coordinate "
                         f"(looked for standard_name {what!r} or a variable named {'/'.join(names)})")


class GridOcean:
    """A user's grid on latitude/longitude, bilinearly interpolated (scipy); NaN off the grid or on land."""

    exact = False

    def __init__(self, path: Path, flat: FlatOcean) -> None:
        import numpy as np
        import xarray as xr
        from scipy.interpolate import RegularGridInterpolator

        self.path = path
        try:
            ds = xr.open_dataset(path)
        except FileNotFoundError:
            raise OceanGridError(f"ocean grid {path} does not exist") from None
        except Exception as exc:  # xarray raises many kinds for a file no backend can read
            raise OceanGridError(f"ocean grid {path} is not a NetCDF file xarray can read ({type(exc).__name__})") from None
        with ds:
            lat = _coordinate(ds, _LATITUDE, path, "latitude")
            lon = _coordinate(ds, _LONGITUDE, path, "longitude")
            depth_var, sign = _find(ds, _DEPTH[0]), _DEPTH[1]
            if depth_var is None:
                depth_var, sign = _find(ds, _ELEVATION[0]), _ELEVATION[1]
            found = {"depth": (depth_var, sign), "temperature": (_find(ds, _TEMPERATURE), 1.0),
                     "salinity": (_find(ds, _SALINITY), 1.0)}
            if all(var is None for var, _ in found.values()):
                raise OceanGridError(f"ocean grid {path} has no depth, elevation, temperature or salinity variable "
                                     "(by CF standard_name or the usual names)")
            lats = np.asarray(ds[lat].values, dtype=float)
            lons = np.asarray(ds[lon].values, dtype=float)
            if lats.size < 2 or lons.size < 2:
                raise OceanGridError(f"ocean grid {path} needs at least two latitudes and two longitudes")
            self._fields = {}
            for key, (var, scale) in found.items():
                if var is None:
                    continue
                data = ds[var]
                if set(data.dims) != {lat, lon}:
                    raise OceanGridError(f"ocean grid {path}: variable {var} must lie on ({lat}, {lon}) alone, "
                                         f"it lies on {tuple(data.dims)}")
                values = np.asarray(data.transpose(lat, lon).values, dtype=float) * scale
                if key == "temperature" and data.attrs.get("units", "").strip().lower() in ("k", "kelvin"):
                    values = values - 273.15
                if key == "depth":
                    values = np.where(values > 0.0, values, np.nan)   # land or the waterline: no bottom to read
                order_lat, order_lon = np.argsort(lats), np.argsort(lons)
                self._fields[key] = RegularGridInterpolator(
                    (lats[order_lat], lons[order_lon]), values[np.ix_(order_lat, order_lon)],
                    bounds_error=False, fill_value=np.nan)
        self.variables = {key: var for key, (var, _) in found.items() if var is not None}
        self._flat = flat.sample(0.0, 0.0)

    def _value(self, key: str, lat_deg: float, lon_deg: float, fallback: float) -> float:
        field = self._fields.get(key)
        return fallback if field is None else float(field((lat_deg, lon_deg)))

    def sample(self, lat_deg: float, lon_deg: float) -> OceanSample:
        flat = self._flat
        return OceanSample(self._value("depth", lat_deg, lon_deg, flat.depth_m),
                           self._value("temperature", lat_deg, lon_deg, flat.water_temperature_c),
                           self._value("salinity", lat_deg, lon_deg, flat.salinity_psu),
                           flat.air_temperature_c, flat.air_pressure_pa)


def make_ocean(spec_text: str, origin: LocalTangentPlane, flat: FlatOcean, seed: int):
    """The ocean of a spec string about `origin` (the plant's start); ValueError names what is wrong."""
    spec = parse_ocean_spec(spec_text)
    if spec.kind == "flat":
        return flat
    if spec.kind == "grid":
        return GridOcean(spec.path, flat)
    if math.isnan(spec.parameters.seed):
        spec = replace(spec, parameters=replace(spec.parameters, seed=float(seed)))
    return ShelfOcean(spec, origin, flat)


def check_ocean_spec(text: str) -> str:
    """argparse `type=` for `--ocean`: the spec, refused in one sentence if it cannot be used (a grid is opened)."""
    import argparse

    try:
        spec = parse_ocean_spec(text)
        if spec.kind == "grid":
            GridOcean(spec.path, FlatOcean(20.0, 14.0, 16.0, 101_600.0))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text
