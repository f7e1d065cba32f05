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

__all__ = ["Globe"]


@dataclass(frozen=True)
class Globe:
    """A :class:`~recon_opt.models.placement.Placement` made usable: its CRS and transforms.

    Build it with :meth:`of`; ``crs`` is the projected CRS (a :class:`pyproj.CRS`).
    """

    placement: Placement
    crs: Any
    _to_wgs84: Any
    _corner: tuple[float, float]

    @classmethod
    def of(cls, placement: Placement) -> Globe:
        """Resolve the placement's CRS (default its UTM zone) and the corner's position in it.

        Examples
        --------
        >>> g = Globe.of(Placement())
        >>> g.crs.to_epsg()
        32630
        >>> lon, lat = g.lonlat(0.0, 0.0)
        >>> round(lat, 6), round(lon, 6)
        (50.7, -1.1)
        """
        from pyproj import CRS, Transformer
        from pyproj.exceptions import CRSError

        name = placement.crs or f"EPSG:{placement.utm_epsg}"
        try:
            crs = CRS.from_user_input(name)
        except CRSError as exc:
            raise ReconInputError(f"crs {name!r} is not a coordinate reference system") from exc
        if not crs.is_projected or crs.axis_info[0].unit_name not in ("metre", "meter"):
            raise ReconInputError(f"crs {name!r} must be projected, in metres")
        to_crs = Transformer.from_crs("EPSG:4326", crs, always_xy=True)
        corner = to_crs.transform(placement.lon, placement.lat)
        if not all(math.isfinite(v) for v in corner):
            raise ReconInputError(
                f"crs {name!r} does not cover the corner {placement.lat}, {placement.lon}"
            )
        to_wgs84 = Transformer.from_crs(crs, "EPSG:4326", always_xy=True)
        return cls(placement, crs, to_wgs84, (float(corner[0]), float(corner[1])))

    def projected(self, x: float, y: float) -> tuple[float, float]:
        """Easting and northing in :attr:`crs` of the grid point ``(x, y)``."""
        h = math.radians(self.placement.heading_deg)
        east = self._corner[0] + x * math.cos(h) + y * math.sin(h)
        north = self._corner[1] - x * math.sin(h) + y * math.cos(h)
        return east, north

    def lonlat(self, x: float, y: float) -> tuple[float, float]:
        """Longitude and latitude (degrees, WGS 84) of the grid point ``(x, y)``."""
        lon, lat = self._to_wgs84.transform(*self.projected(x, y))
        return float(lon), float(lat)
