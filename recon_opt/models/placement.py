"""Where the grid lies on the globe (SPEC §10.1): its south-west corner, its heading, its CRS.

The grid's own frame is metres from its south-west corner, ``x`` along the rows (east when the
heading is 0) and ``y`` along the columns (north), as
:func:`~recon_opt.models.instance.cell_centre` gives them. A :class:`Placement` lays that frame
in a metric projection: the corner at ``(lat, lon)`` in WGS 84, the ``y`` axis turned
``heading_deg`` clockwise from the projection's grid north, in the CRS named (default: the UTM
zone of the corner, chosen when the placement is used).

Without a placement a mission sits at :data:`DEFAULT_ORIGIN`, in the English Channel south-east
of the Isle of Wight, heading 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from recon_opt.models.errors import ReconInputError

__all__ = ["DEFAULT_ORIGIN", "Placement"]

DEFAULT_ORIGIN = (50.62, -0.95)
"""The default south-west corner, ``(lat, lon)`` in degrees (WGS 84): the English Channel some
8 km south-east of the Isle of Wight."""


@dataclass(frozen=True, slots=True)
class Placement:
    """The grid's south-west corner on the globe, its heading and its projection.

    Parameters
    ----------
    lat, lon
        The corner in degrees, WGS 84: latitude in [−80, 84] (where UTM zones are defined),
        longitude in [−180, 180]; default :data:`DEFAULT_ORIGIN`.
    heading_deg
        The bearing of the grid's ``y`` axis (its columns' direction, north on a figure),
        clockwise from the projection's grid north, in [0, 360); default 0.
    crs
        A CRS for :class:`pyproj.CRS` to read (``"EPSG:32630"``, a PROJ string); it must be
        projected, in metres, meant for the corner and true to scale there within 0.5 %.
        Default None: the corner's standard UTM zone (the zones' exceptions at Norway and
        Svalbard are not applied).
    """

    lat: float = DEFAULT_ORIGIN[0]
    lon: float = DEFAULT_ORIGIN[1]
    heading_deg: float = 0.0
    crs: str | None = None

    def __post_init__(self) -> None:
        for name, value, low, high in (
            ("latitude", self.lat, -80.0, 84.0),
            ("longitude", self.lon, -180.0, 180.0),
        ):
            if not _finite(value) or not low <= value <= high:
                raise ReconInputError(
                    f"{name} must lie in [{low:g}, {high:g}] degrees, got {value!r}"
                )
        if not _finite(self.heading_deg) or not 0 <= self.heading_deg < 360:
            raise ReconInputError(
                f"heading must be a bearing in [0, 360) degrees, got {self.heading_deg!r}"
            )
        if self.crs is not None and (not isinstance(self.crs, str) or not self.crs.strip()):
            raise ReconInputError(f"crs must name a coordinate reference system, got {self.crs!r}")

    @property
    def utm_epsg(self) -> int:
        """The EPSG code of the corner's UTM zone (326zz north of the equator, 327zz south).

        Examples
        --------
        >>> Placement().utm_epsg
        32630
        >>> Placement(lat=-33.86, lon=151.21).utm_epsg
        32756
        """
        zone = min(int((self.lon + 180) // 6) + 1, 60)
        return (32600 if self.lat >= 0 else 32700) + zone


def _finite(value: object) -> bool:
    return (
        isinstance(value, int | float)
        and not isinstance(value, bool)
        and math.isfinite(float(value))
    )
