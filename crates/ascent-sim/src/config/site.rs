//! Launch-site files (`fixtures/sites/*.ron`): the [`SiteDto`] file format and its conversion
//! into [`SiteConfig`], which holds the validated `ascent_frames` launch site.

use serde::Deserialize;

use ascent_frames::Earth;
use ascent_frames::FrameError;
use ascent_frames::launch::LaunchSite;

use super::earth::{EarthDto, EarthOrigin, EarthSettings, earth_from_dto};
use super::error::ConfigError;
use super::source::Source;

/// Which latitude the file gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum LatitudeKind {
    /// Geodetic (map) latitude on WGS-84 — the default.
    #[default]
    Geodetic,
    /// Geocentric latitude (the report's KSC coordinates of §11.1 are used as geocentric,
    /// exo-test-state.md).
    Geocentric,
}

/// A launch-site file as written.
///
/// ```text
/// schema: 1
/// latitude_deg: -90 < x < 90 (exclusive: the plumbline frame is undefined at the poles)
/// longitude_deg: -360 to 360 (east positive)
/// altitude_m: -1000 to 10000 above the ellipsoid, default 0
/// earth: optional block of `config::earth` (default WGS-84)
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(rename = "LaunchSite", deny_unknown_fields)]
pub struct SiteDto {
    /// File format version, must be 1.
    pub schema: u32,
    /// Short name, e.g. `"KSC LC-39B"`.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    pub provenance: String,
    /// Latitude, degrees north.
    pub latitude_deg: f64,
    /// Whether `latitude_deg` is geodetic (default) or geocentric.
    #[serde(default)]
    pub latitude_kind: LatitudeKind,
    /// Longitude, degrees east.
    pub longitude_deg: f64,
    /// Height above the reference ellipsoid, m (default 0).
    #[serde(default)]
    pub altitude_m: f64,
    /// The body the site is on (default WGS-84).
    #[serde(default)]
    pub earth: Option<EarthDto>,
}

/// A validated launch site.
#[derive(Debug, Clone)]
pub struct SiteConfig {
    /// Short name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Provenance text.
    pub provenance: String,
    /// How the latitude was given.
    pub latitude_kind: LatitudeKind,
    /// The site on the site file's Earth, with both latitudes. A mission with its own `earth`
    /// block flies [`SiteConfig::on`] that body instead (`MissionConfig::site`).
    pub site: LaunchSite,
    /// The site file's Earth (WGS-84 when it has no block).
    pub earth: EarthSettings,
    /// The latitude as written, rad (geodetic or geocentric per `latitude_kind`).
    pub latitude_rad: f64,
    /// Fields the file left to their defaults, as `field = value`.
    pub defaults: Vec<String>,
}

/// Loads and validates a launch-site file.
pub fn load_site(src: &Source) -> Result<SiteConfig, ConfigError> {
    let dto: SiteDto = src.parse()?;
    site_from_dto(src, dto)
}

fn site_from_dto(src: &Source, dto: SiteDto) -> Result<SiteConfig, ConfigError> {
    let lat = src.strictly_within("latitude_deg", dto.latitude_deg, -90.0, 90.0, " deg")?;
    let lon = src.within("longitude_deg", dto.longitude_deg, -360.0, 360.0, " deg")?;
    let alt = src.within("altitude_m", dto.altitude_m, -1000.0, 10000.0, " m")?;
    let (lat_rad, lon_rad) = (lat.to_radians(), lon.to_radians());
    let mut defaults = Vec::new();
    let earth = match &dto.earth {
        Some(e) => earth_from_dto(src, "earth", e, EarthOrigin::Site, &mut defaults)?,
        None => EarthSettings::default(),
    };
    let site = place(dto.latitude_kind, &earth.earth, lat_rad, lon_rad, alt).map_err(|source| {
        ConfigError::Frame { site: src.site("latitude_deg"), field: "latitude_deg".into(), source }
    })?;
    if src.map.location_of("latitude_kind").is_none() {
        defaults.push("latitude_kind = Geodetic".into());
    }
    if src.map.location_of("altitude_m").is_none() {
        defaults.push("altitude_m = 0".into());
    }
    Ok(SiteConfig {
        name: dto.name,
        description: dto.description,
        provenance: dto.provenance,
        latitude_kind: dto.latitude_kind,
        site,
        earth,
        latitude_rad: lat_rad,
        defaults,
    })
}

fn place(
    kind: LatitudeKind,
    earth: &Earth,
    lat_rad: f64,
    lon_rad: f64,
    alt_m: f64,
) -> Result<LaunchSite, FrameError> {
    match kind {
        LatitudeKind::Geodetic => LaunchSite::from_geodetic_on(earth, lat_rad, lon_rad, alt_m),
        LatitudeKind::Geocentric => LaunchSite::from_geocentric_on(earth, lat_rad, lon_rad, alt_m),
    }
}

impl SiteConfig {
    /// The same site (latitude as written, longitude, height) on another body.
    ///
    /// # Errors
    /// [`FrameError`] when the latitude cannot be placed on that body's ellipsoid.
    pub fn on(&self, earth: &Earth) -> Result<LaunchSite, FrameError> {
        place(
            self.latitude_kind,
            earth,
            self.latitude_rad,
            self.site.longitude_rad(),
            self.site.altitude_m(),
        )
    }
}

impl std::fmt::Display for LatitudeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LatitudeKind::Geodetic => "geodetic",
            LatitudeKind::Geocentric => "geocentric",
        })
    }
}
