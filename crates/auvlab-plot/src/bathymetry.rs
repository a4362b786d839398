//! Seafloors under the XY paths of Figs. 6 and 8: a user's grid (ESRI ASCII `.asc`, or an
//! `x,y,depth` CSV with x = longitude and y = latitude in degrees) or the built-in
//! SYNTHETIC seafloor, and the local flat-earth map from the vehicle's metres (x north,
//! y east, from an origin at a given longitude and latitude) to longitude and latitude.
//!
//! Depth is metres, positive down. A grid holding elevation (positive up, as GEBCO's) is
//! read with `elevation = true` and negated.

use crate::PlotError;
use std::path::{Path, PathBuf};

/// WGS 84 semi-major axis (m).
const WGS84_A: f64 = 6_378_137.0;
/// WGS 84 first eccentricity squared.
const WGS84_E2: f64 = 6.694_379_990_14e-3;

/// A longitude and latitude (degrees, WGS 84) where the vehicle's local origin sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Origin {
    /// Longitude (degrees east).
    pub lon: f64,
    /// Latitude (degrees north).
    pub lat: f64,
}

impl Origin {
    /// Parses `LON,LAT` (degrees), checking the ranges.
    pub fn parse(s: &str) -> Result<Origin, PlotError> {
        let bad = || {
            PlotError::Input(format!(
                "--origin {s:?}: expected LON,LAT in degrees (e.g. 50.0,29.5)"
            ))
        };
        let (a, b) = s.split_once(',').ok_or_else(bad)?;
        let lon: f64 = a.trim().parse().map_err(|_| bad())?;
        let lat: f64 = b.trim().parse().map_err(|_| bad())?;
        if !(lon.is_finite() && (-180.0..=360.0).contains(&lon)) {
            return Err(PlotError::Input(format!(
                "--origin: longitude {lon} is outside -180..360 degrees"
            )));
        }
        if !(lat.is_finite() && (-89.0..=89.0).contains(&lat)) {
            return Err(PlotError::Input(format!(
                "--origin: latitude {lat} is outside -89..89 degrees (the flat-earth map needs \
                 cos(lat) > 0)"
            )));
        }
        Ok(Origin { lon, lat })
    }

    /// The meridional and prime-vertical radii of curvature at the origin (m).
    fn radii(&self) -> (f64, f64) {
        let s = self.lat.to_radians().sin();
        let w = (1.0 - WGS84_E2 * s * s).sqrt();
        (WGS84_A * (1.0 - WGS84_E2) / (w * w * w), WGS84_A / w)
    }

    /// Longitude and latitude of the point `north`, `east` metres from the origin (the local
    /// flat-earth approximation, Fossen 2011 §2.3: Δlat = x/R_M, Δlon = y/(R_N cos lat)).
    pub fn to_lonlat(&self, north: f64, east: f64) -> (f64, f64) {
        let (rm, rn) = self.radii();
        let lat = self.lat + (north / rm).to_degrees();
        let lon = self.lon + (east / (rn * self.lat.to_radians().cos())).to_degrees();
        (lon, lat)
    }

    /// The inverse of [`Origin::to_lonlat`]: metres north and east of the origin.
    pub fn to_local(&self, lon: f64, lat: f64) -> (f64, f64) {
        let (rm, rn) = self.radii();
        (
            (lat - self.lat).to_radians() * rm,
            (lon - self.lon).to_radians() * rn * self.lat.to_radians().cos(),
        )
    }
}

/// A longitude–latitude box (degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    /// West edge.
    pub lon_min: f64,
    /// East edge.
    pub lon_max: f64,
    /// South edge.
    pub lat_min: f64,
    /// North edge.
    pub lat_max: f64,
}

impl Extent {
    /// Its centre.
    pub fn centre(&self) -> Origin {
        Origin {
            lon: 0.5 * (self.lon_min + self.lon_max),
            lat: 0.5 * (self.lat_min + self.lat_max),
        }
    }

    /// Whether (lon, lat) lies inside.
    pub fn contains(&self, lon: f64, lat: f64) -> bool {
        (self.lon_min..=self.lon_max).contains(&lon) && (self.lat_min..=self.lat_max).contains(&lat)
    }
}

/// A seafloor: depth (m, positive down) at a longitude and latitude.
#[derive(Debug, Clone, PartialEq)]
pub enum Seafloor {
    /// A user's grid.
    Grid(Grid),
    /// The built-in SYNTHETIC seafloor of 48–52° E, 29–31° N (not a survey).
    Synthetic,
}

impl Seafloor {
    /// Depth at (lon, lat), `None` outside the data or on a no-data node.
    pub fn depth(&self, lon: f64, lat: f64) -> Option<f64> {
        match self {
            Seafloor::Grid(g) => g.depth(lon, lat),
            Seafloor::Synthetic => synthetic_depth(lon, lat),
        }
    }

    /// The box the data cover.
    pub fn extent(&self) -> Extent {
        match self {
            Seafloor::Grid(g) => g.extent(),
            Seafloor::Synthetic => SYNTHETIC_EXTENT,
        }
    }

    /// What the figures say the seafloor is.
    pub fn label(&self) -> String {
        match self {
            Seafloor::Grid(g) => format!("bathymetry: {}", g.source.display()),
            Seafloor::Synthetic => {
                "SYNTHETIC seafloor (made up, not a survey): built-in, 48–52° E, 29–31° N".into()
            }
        }
    }

    /// Whether it is the built-in synthetic seafloor.
    pub fn is_synthetic(&self) -> bool {
        matches!(self, Seafloor::Synthetic)
    }

    /// Checks that every point (metres north, east of `origin`) has a depth: an error naming
    /// the first point that has none.
    pub fn check_covers(
        &self,
        origin: &Origin,
        points: &[(f64, f64)],
        what: &str,
    ) -> Result<(), PlotError> {
        let ext = self.extent();
        for &(n, e) in points {
            let (lon, lat) = origin.to_lonlat(n, e);
            if self.depth(lon, lat).is_none() {
                let file = match self {
                    Seafloor::Grid(g) => g.source.clone(),
                    Seafloor::Synthetic => PathBuf::from("synthetic"),
                };
                return Err(PlotError::Bathymetry {
                    file,
                    message: format!(
                        "does not cover the {what}: the point {n:.1} m north, {e:.1} m east of the \
                         origin ({lon:.6}° E, {lat:.6}° N) is outside the grid ({:.4}–{:.4}° E, \
                         {:.4}–{:.4}° N) or on a no-data cell; give --origin inside the grid, or \
                         --synthetic-seafloor to fall back to the synthetic seafloor",
                        ext.lon_min, ext.lon_max, ext.lat_min, ext.lat_max
                    ),
                });
            }
        }
        Ok(())
    }
}

/// The box of the synthetic seafloor: the paper's map of Figs. 6 and 8.
pub const SYNTHETIC_EXTENT: Extent = Extent {
    lon_min: 48.0,
    lon_max: 52.0,
    lat_min: 29.0,
    lat_max: 31.0,
};

/// The SYNTHETIC seafloor: a made-up shallow gulf (10–70 m) with a channel running
/// south-west to north-east, gentle relief, and sand waves of 9–16 m wavelength and up to
/// 0.5 m height so that a 10-m path shows structure. Defined only inside
/// [`SYNTHETIC_EXTENT`].
pub fn synthetic_depth(lon: f64, lat: f64) -> Option<f64> {
    if !SYNTHETIC_EXTENT.contains(lon, lat) {
        return None;
    }
    // Basin: shelf shoaling to the north-east, a channel along lat = 29.55 + 0.3 (lon - 50).
    let shelf = 18.0 + 12.0 * (30.0 - lat) + 4.0 * (50.0 - lon);
    let axis = lat - 29.55 - 0.3 * (lon - 50.0);
    let channel = 38.0 * (-(axis / 0.32).powi(2)).exp();
    let relief = 3.0 * (lon * 6.1).sin() * (lat * 4.3).cos();
    // Sand waves, in metres from a fixed point (so they do not move with the origin).
    let o = Origin {
        lon: 50.0,
        lat: 30.0,
    };
    let (n, e) = o.to_local(lon, lat);
    let tau = std::f64::consts::TAU;
    let waves = 0.35 * (tau * (0.8 * e + 0.6 * n) / 13.0).sin()
        + 0.15 * (tau * (0.3 * e - 0.95 * n) / 9.0 + 1.3).sin();
    Some((shelf + channel + relief + waves).clamp(6.0, 80.0))
}

/// A regular longitude–latitude grid of depths at node points.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Where it was read from.
    pub source: PathBuf,
    /// Columns (longitudes).
    pub ncols: usize,
    /// Rows (latitudes).
    pub nrows: usize,
    /// Longitude of column 0's nodes (degrees).
    pub lon0: f64,
    /// Latitude of row 0's nodes (the southernmost, degrees).
    pub lat0: f64,
    /// Node spacing in longitude (degrees).
    pub dlon: f64,
    /// Node spacing in latitude (degrees).
    pub dlat: f64,
    /// Depths, row-major from the south, `None` where there is no data.
    pub depth: Vec<Option<f64>>,
}

impl Grid {
    /// Reads a grid by its extension: `.asc` (ESRI ASCII grid) or `.csv` (`x,y,depth`).
    pub fn read(path: &Path, elevation: bool) -> Result<Grid, PlotError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "asc" => Grid::read_asc(path, elevation),
            "csv" | "xyz" => Grid::read_xyz(path, elevation),
            "nc" | "grd" | "nc4" => Err(PlotError::Bathymetry {
                file: path.into(),
                message: "netCDF is not read (docs/report.md says why); convert it to an ESRI \
                          ASCII grid first, e.g. `gdal_translate -of AAIGrid in.nc out.asc`"
                    .into(),
            }),
            _ => Err(PlotError::Bathymetry {
                file: path.into(),
                message: format!(
                    "unknown extension {ext:?}: expected .asc (ESRI ASCII grid) or .csv (x,y,depth)"
                ),
            }),
        }
    }

    fn err(path: &Path, m: impl Into<String>) -> PlotError {
        PlotError::Bathymetry {
            file: path.into(),
            message: m.into(),
        }
    }

    /// Reads an ESRI ASCII grid: `ncols`, `nrows`, `xllcorner`|`xllcenter`,
    /// `yllcorner`|`yllcenter`, `cellsize` (or `dx` and `dy`), optional `NODATA_value`, then
    /// `nrows` rows of `ncols` values, the first row the northernmost.
    pub fn read_asc(path: &Path, elevation: bool) -> Result<Grid, PlotError> {
        let text = std::fs::read_to_string(path).map_err(|e| Grid::err(path, e.to_string()))?;
        let mut header = std::collections::BTreeMap::new();
        let mut tokens = text.split_whitespace().peekable();
        while let Some(t) = tokens.peek() {
            if t.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                let key = t.to_ascii_lowercase();
                tokens.next();
                let v = tokens
                    .next()
                    .ok_or_else(|| Grid::err(path, format!("header `{key}` has no value")))?;
                let x: f64 = v.parse().map_err(|_| {
                    Grid::err(path, format!("header `{key}`: {v:?} is not a number"))
                })?;
                header.insert(key, x);
            } else {
                break;
            }
        }
        let get = |k: &str| header.get(k).copied();
        let need =
            |k: &str| get(k).ok_or_else(|| Grid::err(path, format!("header `{k}` is missing")));
        let ncols = need("ncols")?;
        let nrows = need("nrows")?;
        for (k, v) in [("ncols", ncols), ("nrows", nrows)] {
            if !(v >= 2.0 && v.fract() == 0.0 && v <= 1e6) {
                return Err(Grid::err(
                    path,
                    format!("header `{k}` = {v}: must be a whole number of at least 2"),
                ));
            }
        }
        let (ncols, nrows) = (ncols as usize, nrows as usize);
        let (dx, dy) = match (get("cellsize"), get("dx"), get("dy")) {
            (Some(c), _, _) => (c, c),
            (None, Some(x), Some(y)) => (x, y),
            _ => {
                return Err(Grid::err(
                    path,
                    "header `cellsize` (or `dx` and `dy`) is missing",
                ));
            }
        };
        if !(dx > 0.0 && dy > 0.0 && dx.is_finite() && dy.is_finite()) {
            return Err(Grid::err(path, "header `cellsize`: must be positive"));
        }
        let (x0, y0) = match (
            get("xllcorner"),
            get("xllcenter"),
            get("yllcorner"),
            get("yllcenter"),
        ) {
            (Some(x), None, Some(y), None) => (x + 0.5 * dx, y + 0.5 * dy),
            (None, Some(x), None, Some(y)) => (x, y),
            (Some(x), None, None, Some(y)) => (x + 0.5 * dx, y),
            (None, Some(x), Some(y), None) => (x, y + 0.5 * dy),
            _ => {
                return Err(Grid::err(
                    path,
                    "header needs one of `xllcorner`/`xllcenter` and one of `yllcorner`/`yllcenter`",
                ));
            }
        };
        let nodata = get("nodata_value");
        let mut values = Vec::with_capacity(ncols * nrows);
        for (i, t) in tokens.enumerate() {
            let v: f64 = t.parse().map_err(|_| {
                Grid::err(
                    path,
                    format!(
                        "value {} (row {}, column {}): {t:?} is not a number",
                        i + 1,
                        i / ncols + 1,
                        i % ncols + 1
                    ),
                )
            })?;
            values.push(v);
        }
        if values.len() != ncols * nrows {
            return Err(Grid::err(
                path,
                format!(
                    "holds {} values, but ncols × nrows = {ncols} × {nrows} = {}",
                    values.len(),
                    ncols * nrows
                ),
            ));
        }
        let mut depth = vec![None; ncols * nrows];
        for r in 0..nrows {
            // File row r is the (nrows - 1 - r)-th from the south.
            let south = nrows - 1 - r;
            for c in 0..ncols {
                let v = values[r * ncols + c];
                let ok = v.is_finite() && nodata.is_none_or(|nd| v != nd);
                depth[south * ncols + c] = ok.then_some(if elevation { -v } else { v });
            }
        }
        let g = Grid {
            source: path.into(),
            ncols,
            nrows,
            lon0: x0,
            lat0: y0,
            dlon: dx,
            dlat: dy,
            depth,
        };
        g.check_lonlat()?;
        Ok(g)
    }

    /// Reads an `x,y,depth` CSV (header `x,y,depth`, or `lon,lat,depth`; `elevation`
    /// instead of `depth` reads elevation): a complete regular grid in any row order.
    pub fn read_xyz(path: &Path, elevation: bool) -> Result<Grid, PlotError> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| Grid::err(path, e.to_string()))?;
        let h: Vec<String> = r
            .headers()
            .map_err(|e| Grid::err(path, format!("header: {e}")))?
            .iter()
            .map(|s| s.to_ascii_lowercase())
            .collect();
        let find = |names: &[&str]| h.iter().position(|x| names.contains(&x.as_str()));
        let cx = find(&["x", "lon", "longitude"])
            .ok_or_else(|| Grid::err(path, "has no column `x` (longitude, degrees)"))?;
        let cy = find(&["y", "lat", "latitude"])
            .ok_or_else(|| Grid::err(path, "has no column `y` (latitude, degrees)"))?;
        let (cz, is_elev) = match (find(&["depth", "z"]), find(&["elevation"])) {
            (Some(c), _) => (c, elevation),
            (None, Some(c)) => (c, true),
            _ => return Err(Grid::err(path, "has no column `depth` (m, positive down)")),
        };
        let mut pts: Vec<(f64, f64, Option<f64>)> = Vec::new();
        for (i, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| Grid::err(path, format!("row {}: {e}", i + 1)))?;
            let num = |c: usize, name: &str| -> Result<Option<f64>, PlotError> {
                let s = rec.get(c).unwrap_or("");
                if s.is_empty() || s.eq_ignore_ascii_case("nan") {
                    return Ok(None);
                }
                s.parse::<f64>().map(Some).map_err(|_| {
                    Grid::err(
                        path,
                        format!("row {}, column `{name}`: {s:?} is not a number", i + 1),
                    )
                })
            };
            let x = num(cx, "x")?
                .ok_or_else(|| Grid::err(path, format!("row {}, column `x` is empty", i + 1)))?;
            let y = num(cy, "y")?
                .ok_or_else(|| Grid::err(path, format!("row {}, column `y` is empty", i + 1)))?;
            let z = num(cz, "depth")?.map(|z| if is_elev { -z } else { z });
            pts.push((x, y, z));
        }
        let axis = |vals: Vec<f64>, name: &str| -> Result<(f64, f64, usize), PlotError> {
            let mut v = vals;
            v.sort_by(f64::total_cmp);
            v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (1.0 + b.abs()));
            if v.len() < 2 {
                return Err(Grid::err(
                    path,
                    format!("column `{name}` has fewer than two distinct values"),
                ));
            }
            let d = (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64;
            for (i, x) in v.iter().enumerate() {
                if (x - (v[0] + i as f64 * d)).abs() > 1e-6 * d.abs().max(1e-12) + 1e-9 {
                    return Err(Grid::err(
                        path,
                        format!(
                            "column `{name}`: the values are not evenly spaced ({x} breaks the step {d})"
                        ),
                    ));
                }
            }
            Ok((v[0], d, v.len()))
        };
        let (lon0, dlon, ncols) = axis(pts.iter().map(|p| p.0).collect(), "x")?;
        let (lat0, dlat, nrows) = axis(pts.iter().map(|p| p.1).collect(), "y")?;
        let mut depth = vec![None; ncols * nrows];
        let mut seen = vec![false; ncols * nrows];
        for (x, y, z) in &pts {
            let c = ((x - lon0) / dlon).round() as usize;
            let r = ((y - lat0) / dlat).round() as usize;
            let k = r * ncols + c;
            if seen[k] {
                return Err(Grid::err(
                    path,
                    format!("the node x = {x}, y = {y} is given twice"),
                ));
            }
            seen[k] = true;
            depth[k] = z.filter(|v| v.is_finite());
        }
        if let Some(k) = seen.iter().position(|s| !s) {
            return Err(Grid::err(
                path,
                format!(
                    "is not a complete grid: no row for x = {}, y = {} ({} rows for {ncols} × {nrows} nodes)",
                    lon0 + (k % ncols) as f64 * dlon,
                    lat0 + (k / ncols) as f64 * dlat,
                    pts.len()
                ),
            ));
        }
        let g = Grid {
            source: path.into(),
            ncols,
            nrows,
            lon0,
            lat0,
            dlon,
            dlat,
            depth,
        };
        g.check_lonlat()?;
        Ok(g)
    }

    fn check_lonlat(&self) -> Result<(), PlotError> {
        let e = self.extent();
        if !(e.lat_min >= -90.0 && e.lat_max <= 90.0 && e.lon_min >= -360.0 && e.lon_max <= 360.0) {
            return Err(Grid::err(
                &self.source,
                format!(
                    "the grid spans {:.3}–{:.3} (x) and {:.3}–{:.3} (y): expected longitude and \
                     latitude in degrees (a projected grid in metres is not supported)",
                    e.lon_min, e.lon_max, e.lat_min, e.lat_max
                ),
            ));
        }
        if self.depth.iter().all(Option::is_none) {
            return Err(Grid::err(
                &self.source,
                "holds no data (every node is no-data)",
            ));
        }
        Ok(())
    }

    /// The box spanned by the nodes.
    pub fn extent(&self) -> Extent {
        Extent {
            lon_min: self.lon0,
            lon_max: self.lon0 + self.dlon * (self.ncols - 1) as f64,
            lat_min: self.lat0,
            lat_max: self.lat0 + self.dlat * (self.nrows - 1) as f64,
        }
    }

    fn at(&self, c: usize, r: usize) -> Option<f64> {
        self.depth[r * self.ncols + c]
    }

    /// Bilinear interpolation between the four surrounding nodes (`None` outside the nodes'
    /// box or when one of them has no data).
    pub fn depth(&self, lon: f64, lat: f64) -> Option<f64> {
        let fx = (lon - self.lon0) / self.dlon;
        let fy = (lat - self.lat0) / self.dlat;
        let eps = 1e-9;
        if !(fx >= -eps
            && fy >= -eps
            && fx <= (self.ncols - 1) as f64 + eps
            && fy <= (self.nrows - 1) as f64 + eps)
        {
            return None;
        }
        let c = (fx.floor().max(0.0) as usize).min(self.ncols - 2);
        let r = (fy.floor().max(0.0) as usize).min(self.nrows - 2);
        let (tx, ty) = (
            (fx - c as f64).clamp(0.0, 1.0),
            (fy - r as f64).clamp(0.0, 1.0),
        );
        let (a, b, c2, d) = (
            self.at(c, r)?,
            self.at(c + 1, r)?,
            self.at(c, r + 1)?,
            self.at(c + 1, r + 1)?,
        );
        Some((a * (1.0 - tx) + b * tx) * (1.0 - ty) + (c2 * (1.0 - tx) + d * tx) * ty)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_earth_round_trips_and_scales() {
        let o = Origin {
            lon: 50.0,
            lat: 30.0,
        };
        let (lon, lat) = o.to_lonlat(1000.0, -500.0);
        let (n, e) = o.to_local(lon, lat);
        assert!((n - 1000.0).abs() < 1e-6 && (e + 500.0).abs() < 1e-6);
        // One degree of latitude near 30° N is about 110.85 km.
        let (_, lat1) = o.to_lonlat(110_852.0, 0.0);
        assert!((lat1 - 31.0).abs() < 2e-3, "{lat1}");
    }

    #[test]
    fn synthetic_is_finite_inside_and_absent_outside() {
        let d = synthetic_depth(50.0, 30.0).unwrap();
        assert!(d.is_finite() && d > 0.0);
        assert!(synthetic_depth(47.0, 30.0).is_none());
    }

    #[test]
    fn origin_parses_and_refuses() {
        assert_eq!(
            Origin::parse("50.5, 29.25").unwrap(),
            Origin {
                lon: 50.5,
                lat: 29.25
            }
        );
        assert!(
            Origin::parse("50.5")
                .unwrap_err()
                .to_string()
                .contains("LON,LAT")
        );
        assert!(
            Origin::parse("50,95")
                .unwrap_err()
                .to_string()
                .contains("latitude")
        );
    }
}
