"""The grid laid on the globe: grid metres to projected metres and to WGS 84, by pyproj.

:class:`Globe` turns a point of the grid's frame (metres from its south-west corner, ``x`` along
the rows, ``y`` along the columns) into the projection's easting and northing (the corner's,
plus the frame turned by the heading) and into longitude and latitude. The rotation is a rigid
motion of the projected plane, so a leg's length in the projection is its length in the grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from recon_opt.models import ReconInputError
from recon_opt.models.placement import Placement

__all__ = ["Globe", "transformed"]


def transformed(geometry: Any, func: Any) -> Any:
    """``geometry`` (shapely) with ``func(xs, ys) -> (xs, ys)`` applied to its coordinates, as
    arrays (a pyproj transform, :meth:`Globe.grid_point`): :func:`shapely.transform` with the
    coordinates split into their columns."""
    import numpy as np
    import shapely

    return shapely.transform(geometry, lambda xy: np.column_stack(func(xy[:, 0], xy[:, 1])))


@dataclass(frozen=True)
class Globe:
    """A :class:`~recon_opt.models.placement.Placement` made usable: its CRS and transforms.

    Build it with :meth:`of`; ``crs`` is the projected CRS (a :class:`pyproj.CRS`), ``outline``
    the operating area's polygon (shapely, longitude and latitude) when one was given, None when
    the area is the grid's square.
    """

    placement: Placement
    crs: Any
    _to_wgs84: Any
    _corner: tuple[float, float]
    outline: Any = None

    @classmethod
    def of(cls, placement: Placement, outline: Any = None) -> Globe:
        """Resolve the placement's CRS (default its UTM zone) and the corner's position in it.

        Examples
        --------
        >>> g = Globe.of(Placement())
        >>> g.crs.to_epsg()
        32630
        >>> lon, lat = g.lonlat(0.0, 0.0)
        >>> round(lat, 6), round(lon, 6)
        (50.62, -0.95)
        """
        from recon_opt.formats.extras import require

        require("mission files")
        from pyproj import CRS, Transformer
        from pyproj.exceptions import CRSError

        name = placement.crs or f"EPSG:{placement.utm_epsg}"
        try:
            crs = CRS.from_user_input(name)
        except CRSError as exc:
            raise ReconInputError(f"crs {name!r} is not a coordinate reference system") from exc
        if not crs.is_projected or crs.axis_info[0].unit_name not in ("metre", "meter"):
            raise ReconInputError(f"crs {name!r} must be projected, in metres")
        _check_fits(crs, name, placement)
        to_crs = Transformer.from_crs("EPSG:4326", crs, always_xy=True)
        corner = to_crs.transform(placement.lon, placement.lat)
        if not all(math.isfinite(v) for v in corner):
            raise ReconInputError(
                f"crs {name!r} does not cover the corner {placement.lat}, {placement.lon}"
            )
        to_wgs84 = Transformer.from_crs(crs, "EPSG:4326", always_xy=True)
        return cls(placement, crs, to_wgs84, (float(corner[0]), float(corner[1])), outline)

    def projected(self, x: float, y: float) -> tuple[float, float]:
        """Easting and northing in :attr:`crs` of the grid point ``(x, y)``."""
        h = math.radians(self.placement.heading_deg)
        east = self._corner[0] + x * math.cos(h) + y * math.sin(h)
        north = self._corner[1] - x * math.sin(h) + y * math.cos(h)
        return east, north

    def grid_point(self, east: Any, north: Any) -> tuple[Any, Any]:
        """The grid point ``(x, y)`` of an easting and northing in :attr:`crs` (numbers or
        arrays): :meth:`projected` undone."""
        h = math.radians(self.placement.heading_deg)
        de, dn = east - self._corner[0], north - self._corner[1]
        return de * math.cos(h) - dn * math.sin(h), de * math.sin(h) + dn * math.cos(h)

    def transformer_to(self, crs: str) -> Any:
        """A :class:`pyproj.Transformer` from :attr:`crs` to ``crs`` (longitude, easting first)."""
        from pyproj import Transformer

        return Transformer.from_crs(self.crs, crs, always_xy=True)

    def lonlat(self, x: float, y: float) -> tuple[float, float]:
        """Longitude and latitude (degrees, WGS 84) of the grid point ``(x, y)``."""
        lon, lat = self._to_wgs84.transform(*self.projected(x, y))
        return float(lon), float(lat)


MAX_SCALE_ERROR = 0.005
"""The largest departure from 1 of the CRS's scale at the corner: beyond it, a leg's length in
the projection (which is the grid's) would differ from its length on the ground by more."""


def _check_fits(crs: Any, name: str, placement: Placement) -> None:
    """Refuse a CRS not defined at the corner (outside its area of use) or one whose scale there
    departs from 1 by more than :data:`MAX_SCALE_ERROR`."""
    from pyproj import Proj

    where = f"{placement.lat}, {placement.lon}"
    use = crs.area_of_use
    if use is not None:
        west, south, east, north = use.bounds
        inside_lon = (
            west <= placement.lon <= east if west <= east else not east < placement.lon < west
        )
        if not (south <= placement.lat <= north and inside_lon):
            raise ReconInputError(
                f"crs {name!r} is not meant for the corner {where} (its area: {use.name})"
            )
    factors = Proj(crs).get_factors(placement.lon, placement.lat)
    error = max(abs(factors.meridional_scale - 1), abs(factors.parallel_scale - 1))
    if not math.isfinite(error) or error > MAX_SCALE_ERROR:
        raise ReconInputError(
            f"crs {name!r} distorts distances at the corner {where} by {error:.1%}: "
            "choose a CRS made for the area (the default is its UTM zone)"
        )
