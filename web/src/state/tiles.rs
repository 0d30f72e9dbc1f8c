//! The map's optional background of XYZ ("slippy map") tiles, free of the DOM: the URL
//! template the user gives (`{z}`, `{x}`, `{y}` and an optional `{s}` subdomain), Web
//! Mercator tile indices and tile corners, the zoom whose tiles are drawn closest to their
//! native 256 pixels, the tiles that cover the visible part of the canvas (capped, so a far
//! zoom-out does not request thousands) with their screen rectangles through the local
//! frame and the [`View`], and the layer's settings as stored in `localStorage`.
//! Unit-tested natively; the images themselves live in [`images`].
//!
//! The layer is off by default and asks the network for nothing until it is turned on
//! with a valid URL and the document is georeferenced: the page works offline. It is a
//! view preference, kept apart from the edited document and its undo history.

use std::f64::consts::PI;

use serde_json::{json, Value};
use sward_core::geo::LocalFrame;
use sward_core::GeoOrigin;

use crate::state::view::{ScreenRect, View};

/// The side of a tile, in its own pixels.
#[cfg(test)]
pub const TILE_SIZE_PX: f64 = 256.0;
/// Metres per tile pixel at the equator at zoom 0 (the Earth's circumference over 256).
pub const EQUATOR_METRES_PER_PIXEL: f64 = 156_543.033_92;
/// The deepest zoom requested (most servers stop at 19).
pub const MAX_ZOOM: u8 = 19;
/// The most tiles one frame draws; beyond it the zoom is lowered until the cover fits.
pub const MAX_TILES: usize = 64;
/// The latitude where Web Mercator's square world ends, north and south.
pub const MAX_LATITUDE: f64 = 85.051_128_779_806_59;
/// The `localStorage` key of [`TileSettings`].
pub const TILES_KEY: &str = "sward-tiles/1";
/// A template to show as an example (not a default: the layer starts empty and off).
pub const EXAMPLE_URL: &str = "https://tile.openstreetmap.org/{z}/{x}/{y}.png";
/// The subdomains `{s}` takes, in turn.
const SUBDOMAINS: [&str; 3] = ["a", "b", "c"];

/// One tile of the Web Mercator pyramid: zoom, column and row (north at row 0).
/// The column is not wrapped, so that a view across the antimeridian keeps its tiles in
/// order; [`TileId::wrapped_x`] is the column a server knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TileId {
    pub z: u8,
    pub x: i64,
    pub y: i64,
}

// The corners and `tile_index` state the standard formulas the tests check the cover by.
impl TileId {
    /// The column within `0..2^z`.
    pub fn wrapped_x(self) -> i64 {
        self.x.rem_euclid(1_i64 << self.z)
    }

    /// The `[lon, lat]` of the tile's north-west corner.
    #[cfg(test)]
    pub fn north_west(self) -> [f64; 2] {
        tile_corner(self.z, self.x as f64, self.y as f64)
    }

    /// The `[lon, lat]` of the tile's south-east corner.
    #[cfg(test)]
    pub fn south_east(self) -> [f64; 2] {
        tile_corner(self.z, self.x as f64 + 1.0, self.y as f64 + 1.0)
    }
}

/// How many tiles span the world, east to west or north to south, at zoom `z`.
pub fn tiles_across(z: u8) -> f64 {
    2f64.powi(i32::from(z))
}

/// The fractional tile coordinates `(x, y)` of a longitude and latitude (in degrees) at
/// zoom `z`: the standard slippy-map formula. Latitudes are clamped to Web Mercator's
/// square; a longitude outside -180..180 gives a column outside `0..2^z`.
pub fn tile_coordinates(lon: f64, lat: f64, z: u8) -> (f64, f64) {
    let n = tiles_across(z);
    let lat = lat.clamp(-MAX_LATITUDE, MAX_LATITUDE).to_radians();
    let x = (lon + 180.0) / 360.0 * n;
    let y = (1.0 - lat.tan().asinh() / PI) / 2.0 * n;
    (x, y)
}

/// The tile that contains a longitude and latitude at zoom `z` (the longitude taken
/// modulo 360, the latitude clamped to the map).
#[cfg(test)]
pub fn tile_index(lon: f64, lat: f64, z: u8) -> TileId {
    let (x, y) = tile_coordinates(lon, lat, z);
    let last = (1_i64 << z) - 1;
    let tile = TileId {
        z,
        x: x.floor() as i64,
        y: (y.floor() as i64).clamp(0, last),
    };
    TileId {
        x: tile.wrapped_x(),
        ..tile
    }
}

/// The `[lon, lat]` of the tile grid's corner at fractional coordinates `(x, y)` and zoom
/// `z`: the inverse of [`tile_coordinates`] (a tile `(x, y)` has its north-west corner at
/// `(x, y)` and its south-east corner at `(x + 1, y + 1)`).
pub fn tile_corner(z: u8, x: f64, y: f64) -> [f64; 2] {
    let n = tiles_across(z);
    let lon = x / n * 360.0 - 180.0;
    let lat = (PI * (1.0 - 2.0 * y / n)).sinh().atan().to_degrees();
    [lon, lat]
}

/// The ground metres a tile pixel covers at latitude `lat` and zoom `z`.
pub fn metres_per_pixel(lat: f64, z: u8) -> f64 {
    EQUATOR_METRES_PER_PIXEL * lat.clamp(-MAX_LATITUDE, MAX_LATITUDE).to_radians().cos()
        / tiles_across(z)
}

/// The zoom whose tiles a view of `pixels_per_metre` at latitude `lat` draws closest to
/// their native size: a tile pixel is drawn `metres_per_pixel(lat, z) * pixels_per_metre`
/// screen pixels wide, which is nearest 1 (as a ratio, up or down) at the rounded
/// `log2(EQUATOR_METRES_PER_PIXEL * cos(lat) * pixels_per_metre)`. Clamped to
/// `0..=max_zoom` (and never beyond [`MAX_ZOOM`]); 0 for a scale that is not a positive
/// number.
pub fn choose_zoom(pixels_per_metre: f64, lat: f64, max_zoom: u8) -> u8 {
    let max_zoom = max_zoom.min(MAX_ZOOM);
    if !(pixels_per_metre.is_finite() && pixels_per_metre > 0.0 && lat.is_finite()) {
        return 0;
    }
    let ideal = (metres_per_pixel(lat, 0) * pixels_per_metre).log2().round();
    if ideal.is_nan() || ideal <= 0.0 {
        0
    } else if ideal >= f64::from(max_zoom) {
        max_zoom
    } else {
        // In 1..max_zoom, so the cast is exact.
        ideal as u8
    }
}

/// A tile and where it is drawn on the canvas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedTile {
    pub tile: TileId,
    pub rect: ScreenRect,
}

/// The tiles that cover part of the canvas, at one zoom, nearest the centre first.
#[derive(Debug, Clone, PartialEq)]
pub struct TileCover {
    pub zoom: u8,
    pub tiles: Vec<PlacedTile>,
}

/// Normalises a longitude difference into -180..180.
fn wrap_degrees(delta: f64) -> f64 {
    (delta + 180.0).rem_euclid(360.0) - 180.0
}

/// The tiles covering `area` of the canvas, where the local frame (metres east and north
/// of the depot at `origin`) is drawn through `view`: at the zoom [`choose_zoom`] picks for
/// the area's centre (at most `max_zoom`), lowered while more than `cap` tiles would be
/// needed; each with its screen rectangle, between the tile's edges as the local frame
/// places them (neighbours share their edges, so no seams show). Nearest the area's
/// centre first, so what the user looks at loads first. Empty for a view that is not
/// finite.
pub fn cover(
    origin: GeoOrigin,
    view: View,
    area: ScreenRect,
    max_zoom: u8,
    cap: usize,
) -> TileCover {
    let frame = LocalFrame::new(origin);
    let empty = TileCover {
        zoom: 0,
        tiles: Vec::new(),
    };
    // The longitudes and latitudes of a grid over the area (the local frame is turned a
    // little against the meridians, so its edges are sampled, not only its corners).
    const STEPS: u32 = 4;
    let (mut lon_min, mut lon_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut lat_min, mut lat_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..=STEPS {
        for j in 0..=STEPS {
            let left = area.left + area.width * f64::from(i) / f64::from(STEPS);
            let top = area.top + area.height * f64::from(j) / f64::from(STEPS);
            let [lon, lat] = frame.to_lon_lat(view.to_world(left, top));
            // Unwrapped around the depot, so the antimeridian does not span the world.
            let lon = origin.lon + wrap_degrees(lon - origin.lon);
            if !(lon.is_finite() && lat.is_finite()) {
                return empty;
            }
            lon_min = lon_min.min(lon);
            lon_max = lon_max.max(lon);
            lat_min = lat_min.min(lat);
            lat_max = lat_max.max(lat);
        }
    }
    let [_, centre_lat] =
        frame.to_lon_lat(view.to_world(area.left + area.width / 2.0, area.top + area.height / 2.0));
    let mut zoom = choose_zoom(view.pixels_per_metre, centre_lat, max_zoom);
    let (columns, rows) = loop {
        let last_row = (1_i64 << zoom) - 1;
        let (x0, y0) = tile_coordinates(lon_min, lat_max, zoom);
        let (x1, y1) = tile_coordinates(lon_max, lat_min, zoom);
        let first_column = x0.floor() as i64;
        let last_column = (x1.ceil() as i64 - 1).max(first_column);
        let first_row = (y0.floor() as i64).clamp(0, last_row);
        let last_row = (y1.ceil() as i64 - 1).clamp(first_row, last_row);
        let count = (last_column - first_column + 1).saturating_mul(last_row - first_row + 1);
        if usize::try_from(count).is_ok_and(|count| count <= cap) || zoom == 0 {
            break (first_column..=last_column, first_row..=last_row);
        }
        zoom -= 1;
    };
    let screen = |x: f64, y: f64| view.to_screen(frame.to_local(tile_corner(zoom, x, y)));
    let (centre_left, centre_top) = (area.left + area.width / 2.0, area.top + area.height / 2.0);
    let mut tiles: Vec<(f64, PlacedTile)> = Vec::new();
    for y in rows {
        for x in columns.clone() {
            let (fx, fy) = (x as f64, y as f64);
            let left = screen(fx, fy + 0.5).0;
            let right = screen(fx + 1.0, fy + 0.5).0;
            let top = screen(fx + 0.5, fy).1;
            let bottom = screen(fx + 0.5, fy + 1.0).1;
            let rect = ScreenRect {
                left,
                top,
                width: right - left,
                height: bottom - top,
            };
            let distance =
                (left + rect.width / 2.0 - centre_left).hypot(top + rect.height / 2.0 - centre_top);
            tiles.push((
                distance,
                PlacedTile {
                    tile: TileId { z: zoom, x, y },
                    rect,
                },
            ));
        }
    }
    tiles.sort_by(|a, b| a.0.total_cmp(&b.0));
    TileCover {
        zoom,
        tiles: tiles.into_iter().take(cap).map(|(_, tile)| tile).collect(),
    }
}

/// A piece of a [`UrlTemplate`].
#[derive(Debug, Clone, PartialEq)]
enum Part {
    Text(String),
    Zoom,
    Column,
    Row,
    Subdomain,
}

/// A validated tile URL template: `http(s)://` with `{z}`, `{x}` and `{y}`, and
/// optionally `{s}` (replaced by the subdomains a, b and c in turn).
#[derive(Debug, Clone, PartialEq)]
pub struct UrlTemplate {
    text: String,
    parts: Vec<Part>,
}

impl UrlTemplate {
    /// Reads a template, or says in one line what is wrong with it.
    pub fn parse(text: &str) -> Result<UrlTemplate, String> {
        let text = text.trim();
        if text.is_empty() {
            return Err(format!(
                "Enter a tile URL with {{z}}, {{x}} and {{y}}, such as {EXAMPLE_URL}"
            ));
        }
        let scheme_end = ["https://", "http://"]
            .iter()
            .find(|scheme| {
                text.get(..scheme.len())
                    .is_some_and(|start| start.eq_ignore_ascii_case(scheme))
            })
            .map(|scheme| scheme.len())
            .ok_or("The tile URL must start with https:// or http://")?;
        if text[scheme_end..].starts_with('/') || text.len() == scheme_end {
            return Err("The tile URL needs a server name after the ://".to_string());
        }
        if text.chars().any(char::is_whitespace) {
            return Err("The tile URL cannot contain spaces".to_string());
        }
        let mut parts = Vec::new();
        let mut rest = text;
        loop {
            let (before, after) = match rest.find('{') {
                Some(open) => (&rest[..open], Some(&rest[open + 1..])),
                None => (rest, None),
            };
            if before.contains('}') {
                return Err("The tile URL has a } without its {".to_string());
            }
            if !before.is_empty() {
                parts.push(Part::Text(before.to_string()));
            }
            let Some(after) = after else {
                break;
            };
            let close = after
                .find('}')
                .ok_or("The tile URL has a { without its }")?;
            parts.push(match &after[..close] {
                "z" => Part::Zoom,
                "x" => Part::Column,
                "y" => Part::Row,
                "s" => Part::Subdomain,
                other => {
                    return Err(format!(
                    "The tile URL has {{{other}}}: only {{z}}, {{x}}, {{y}} and {{s}} are replaced"
                ))
                }
            });
            rest = &after[close + 1..];
        }
        let missing: Vec<&str> = [
            (Part::Zoom, "{z}"),
            (Part::Column, "{x}"),
            (Part::Row, "{y}"),
        ]
        .into_iter()
        .filter(|(part, _)| !parts.contains(part))
        .map(|(_, name)| name)
        .collect();
        match missing.len() {
            0 => {}
            3 => return Err("The URL needs {z}, {x} and {y}".to_string()),
            _ => {
                return Err(format!(
                    "The URL needs {{z}}, {{x}} and {{y}}; it lacks {}",
                    missing.join(" and ")
                ))
            }
        }
        Ok(UrlTemplate {
            text: text.to_string(),
            parts,
        })
    }

    /// The template as given (trimmed).
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The URL of `tile` (its column wrapped into the world).
    pub fn url(&self, tile: TileId) -> String {
        let x = tile.wrapped_x();
        let subdomain = SUBDOMAINS[(x + tile.y).rem_euclid(SUBDOMAINS.len() as i64) as usize];
        let mut url = String::with_capacity(self.text.len() + 16);
        for part in &self.parts {
            match part {
                Part::Text(text) => url.push_str(text),
                Part::Zoom => url.push_str(&tile.z.to_string()),
                Part::Column => url.push_str(&x.to_string()),
                Part::Row => url.push_str(&tile.y.to_string()),
                Part::Subdomain => url.push_str(subdomain),
            }
        }
        url
    }
}

/// The background layer's settings, a view preference stored under [`TILES_KEY`] as
/// `{"on": false, "url": "", "attribution": ""}`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TileSettings {
    /// Whether the layer is shown (off by default).
    pub on: bool,
    /// The URL template, as typed.
    pub url: String,
    /// The tile provider's attribution, drawn in the map's corner.
    pub attribution: String,
}

impl TileSettings {
    /// The stored form: one line of JSON.
    pub fn to_json(&self) -> String {
        json!({
            "on": self.on,
            "url": self.url,
            "attribution": self.attribution,
        })
        .to_string()
    }

    /// The settings in a stored form; `None` for anything that is not a JSON object.
    /// A field that is missing or of the wrong type takes its default.
    pub fn from_json(text: &str) -> Option<TileSettings> {
        let Value::Object(map) = serde_json::from_str::<Value>(text).ok()? else {
            return None;
        };
        let text_of = |key: &str| {
            map.get(key)
                .and_then(Value::as_str)
                .map(str::to_string)
                .unwrap_or_default()
        };
        Some(TileSettings {
            on: map.get("on").and_then(Value::as_bool).unwrap_or(false),
            url: text_of("url"),
            attribution: text_of("attribution"),
        })
    }

    /// The settings to start with, from what storage gave: the defaults when nothing is
    /// stored, storage is off, or what is stored is damaged.
    pub fn from_stored(stored: Result<Option<String>, String>) -> TileSettings {
        stored
            .ok()
            .flatten()
            .and_then(|text| TileSettings::from_json(&text))
            .unwrap_or_default()
    }
}

/// What the background layer can do now.
#[derive(Debug, Clone, PartialEq)]
pub enum TileLayer {
    /// Turned off: nothing is requested.
    Off,
    /// Turned on but cannot show, and why (one line).
    Unavailable(String),
    /// Showing tiles of `template` around the depot at `origin`.
    Ready {
        template: UrlTemplate,
        origin: GeoOrigin,
    },
}

/// The layer that `settings` ask for over a document georeferenced at `origin`.
pub fn tile_layer(settings: &TileSettings, origin: Option<GeoOrigin>) -> TileLayer {
    if !settings.on {
        return TileLayer::Off;
    }
    let Some(origin) = origin.filter(|o| o.lon.is_finite() && o.lat.is_finite()) else {
        return TileLayer::Unavailable(
            "Enter the depot's longitude and latitude under Fleet to show a background".to_string(),
        );
    };
    if origin.lat.abs() > MAX_LATITUDE {
        return TileLayer::Unavailable(
            "Web Mercator tiles stop at 85° north and south of the equator".to_string(),
        );
    }
    match UrlTemplate::parse(&settings.url) {
        Ok(template) => TileLayer::Ready { template, origin },
        Err(why) => TileLayer::Unavailable(why),
    }
}

/// The note beside the controls: why the layer is off or cannot show, or how many tiles
/// of the current template failed to load (empty while all is well).
pub fn tile_note(layer: &TileLayer, failed: usize) -> String {
    match layer {
        TileLayer::Off => "Off: the map needs no network.".to_string(),
        TileLayer::Unavailable(why) => why.clone(),
        TileLayer::Ready { .. } => match failed {
            0 => String::new(),
            failed => format!(
                "{failed} tile{} failed to load (offline, a wrong URL, or a server that does not allow other sites); turning the background off and on retries",
                if failed == 1 { "" } else { "s" }
            ),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sward_core::Point;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn close(a: f64, b: f64, tolerance: f64) -> bool {
        (a - b).abs() <= tolerance
    }

    #[test]
    fn tile_indices_match_the_slippy_map_formula_at_known_places() {
        // (lon, lat, z) and the tile, from the standard formula (computed independently).
        let known = [
            (0.0, 0.0, 1, 1, 1),
            (13.405, 52.52, 10, 550, 335),        // Berlin
            (-0.1276, 51.5072, 12, 2046, 1362),   // London
            (151.2093, -33.8688, 11, 1884, 1228), // Sydney
            (-74.006, 40.7128, 15, 9647, 12320),  // New York
            (103.85, 36.05, 14, 12918, 6430),     // Lanzhou
            (-179.9, -10.0, 3, 0, 4),
        ];
        for (lon, lat, z, x, y) in known {
            assert_eq!(tile_index(lon, lat, z), TileId { z, x, y }, "{lon}, {lat}");
        }
        // The whole world is one tile at zoom 0, whatever the place.
        for (lon, lat) in [(-180.0, 85.0), (179.99, -85.0), (0.0, 89.9), (0.0, -90.0)] {
            assert_eq!(tile_index(lon, lat, 0), TileId { z: 0, x: 0, y: 0 });
        }
        // Longitudes wrap; latitudes beyond the map land on its first or last row.
        assert_eq!(tile_index(190.0, 0.0, 2).x, tile_index(-170.0, 0.0, 2).x);
        assert_eq!(tile_index(0.0, 89.0, 4).y, 0);
        assert_eq!(tile_index(0.0, -89.0, 4).y, 15);
    }

    #[test]
    fn tile_corners_invert_the_coordinates() {
        let [lon, lat] = TileId { z: 0, x: 0, y: 0 }.north_west();
        assert!(close(lon, -180.0, 1e-9) && close(lat, MAX_LATITUDE, 1e-9));
        let [lon, lat] = TileId { z: 0, x: 0, y: 0 }.south_east();
        assert!(close(lon, 180.0, 1e-9) && close(lat, -MAX_LATITUDE, 1e-9));
        let [lon, lat] = TileId { z: 1, x: 1, y: 1 }.north_west();
        assert!(close(lon, 0.0, 1e-12) && close(lat, 0.0, 1e-12));
        for (lon, lat, z) in [(13.405, 52.52, 10), (-70.5, -45.2, 17), (103.85, 36.05, 3)] {
            let tile = tile_index(lon, lat, z);
            let [west, north] = tile.north_west();
            let [east, south] = tile.south_east();
            assert!(west <= lon && lon < east, "{lon} in {west}..{east}");
            assert!(south < lat && lat <= north, "{lat} in {south}..{north}");
            let (x, y) = tile_coordinates(lon, lat, z);
            let [lon_back, lat_back] = tile_corner(z, x, y);
            assert!(close(lon_back, lon, 1e-9) && close(lat_back, lat, 1e-9));
        }
    }

    #[test]
    fn metres_per_pixel_halves_with_each_zoom_and_with_latitude_60() {
        assert!(close(
            metres_per_pixel(0.0, 0),
            EQUATOR_METRES_PER_PIXEL,
            1e-9
        ));
        assert!(close(
            metres_per_pixel(0.0, 1),
            EQUATOR_METRES_PER_PIXEL / 2.0,
            1e-9
        ));
        assert!(close(
            metres_per_pixel(60.0, 0),
            EQUATOR_METRES_PER_PIXEL / 2.0,
            1e-6
        ));
        assert!(close(metres_per_pixel(0.0, 19), 0.298_582_141_6, 1e-9));
    }

    #[test]
    fn the_zoom_draws_tiles_closest_to_their_native_size() {
        // Exactly native at zoom 15 on the equator.
        let native_15 = tiles_across(15) / EQUATOR_METRES_PER_PIXEL;
        assert_eq!(choose_zoom(native_15, 0.0, MAX_ZOOM), 15);
        // Up to √2 larger or smaller still rounds to 15; beyond, the next zoom is nearer.
        assert_eq!(choose_zoom(native_15 * 1.4, 0.0, MAX_ZOOM), 15);
        assert_eq!(choose_zoom(native_15 / 1.4, 0.0, MAX_ZOOM), 15);
        assert_eq!(choose_zoom(native_15 * 1.5, 0.0, MAX_ZOOM), 16);
        assert_eq!(choose_zoom(native_15 / 1.5, 0.0, MAX_ZOOM), 14);
        // At 60° a tile pixel covers half the ground, so the same scale takes one zoom less.
        assert_eq!(choose_zoom(native_15, 60.0, MAX_ZOOM), 14);
        // Whatever the scale and latitude, the drawn tile is within √2 of 256 pixels, or
        // the zoom is at a limit.
        for lat in [-70.0, -33.9, 0.0, 36.05, 52.5, 80.0] {
            let mut pixels_per_metre = crate::state::view::MIN_PIXELS_PER_METRE;
            while pixels_per_metre <= crate::state::view::MAX_PIXELS_PER_METRE {
                let z = choose_zoom(pixels_per_metre, lat, MAX_ZOOM);
                let drawn = TILE_SIZE_PX * metres_per_pixel(lat, z) * pixels_per_metre;
                let native = (TILE_SIZE_PX / 2f64.sqrt() - 1e-6
                    ..=TILE_SIZE_PX * 2f64.sqrt() + 1e-6)
                    .contains(&drawn);
                assert!(
                    native || z == 0 || z == MAX_ZOOM,
                    "{lat}° {pixels_per_metre}: z {z} draws {drawn}"
                );
                pixels_per_metre *= 1.3;
            }
        }
        // Clamped: to 0..=19 and to a lower maximum; bad scales give 0.
        assert_eq!(
            choose_zoom(crate::state::view::MAX_PIXELS_PER_METRE, 0.0, 30),
            19
        );
        assert_eq!(choose_zoom(native_15, 0.0, 12), 12);
        assert_eq!(choose_zoom(1e-9, 0.0, MAX_ZOOM), 0);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(choose_zoom(bad, 0.0, MAX_ZOOM), 0);
        }
        assert_eq!(choose_zoom(native_15, f64::NAN, MAX_ZOOM), 0);
    }

    const AREA: ScreenRect = ScreenRect {
        left: 0.0,
        top: 0.0,
        width: 720.0,
        height: 676.0,
    };

    const BERLIN: GeoOrigin = GeoOrigin {
        lon: 13.405,
        lat: 52.52,
    };

    /// The view with the depot at the area's centre at `pixels_per_metre`.
    fn centred_view(pixels_per_metre: f64) -> View {
        View {
            pixels_per_metre,
            origin_left: AREA.width / 2.0,
            origin_top: AREA.height / 2.0,
        }
    }

    fn covers(cover: &TileCover, left: f64, top: f64) -> bool {
        cover.tiles.iter().any(|placed| {
            let r = placed.rect;
            (r.left - 1e-6..=r.left + r.width + 1e-6).contains(&left)
                && (r.top - 1e-6..=r.top + r.height + 1e-6).contains(&top)
        })
    }

    #[test]
    fn the_cover_fills_the_area_with_native_size_tiles_without_seams() {
        for (origin, pixels_per_metre) in [
            (BERLIN, 0.7),
            (BERLIN, 1.5),
            (
                GeoOrigin {
                    lon: 103.85,
                    lat: 36.05,
                },
                0.05,
            ),
            (
                GeoOrigin {
                    lon: -70.5,
                    lat: -45.2,
                },
                2.5,
            ),
            (GeoOrigin { lon: 0.0, lat: 0.0 }, 1.0),
        ] {
            let view = centred_view(pixels_per_metre);
            let cover = cover(origin, view, AREA, MAX_ZOOM, MAX_TILES);
            assert!(!cover.tiles.is_empty() && cover.tiles.len() <= MAX_TILES);
            assert_eq!(
                cover.zoom,
                choose_zoom(pixels_per_metre, origin.lat, MAX_ZOOM)
            );
            // Every point of a grid over the area lies in some tile.
            for i in 0..=10 {
                for j in 0..=10 {
                    let (left, top) = (
                        AREA.width * f64::from(i) / 10.0,
                        AREA.height * f64::from(j) / 10.0,
                    );
                    assert!(
                        covers(&cover, left, top),
                        "{origin:?} {pixels_per_metre}: ({left}, {top})"
                    );
                }
            }
            for placed in &cover.tiles {
                let r = placed.rect;
                assert_eq!(placed.tile.z, cover.zoom);
                // Drawn near their native size, square on the ground.
                assert!((180.0..=363.0).contains(&r.width), "{r:?}");
                assert!((r.width - r.height).abs() < 0.01 * r.width, "{r:?}");
                // The right-hand neighbour starts where this tile ends.
                let east = TileId {
                    x: placed.tile.x + 1,
                    ..placed.tile
                };
                if let Some(next) = cover.tiles.iter().find(|t| t.tile == east) {
                    assert!(close(next.rect.left, r.left + r.width, 1e-6));
                }
                let south = TileId {
                    y: placed.tile.y + 1,
                    ..placed.tile
                };
                if let Some(next) = cover.tiles.iter().find(|t| t.tile == south) {
                    assert!(close(next.rect.top, r.top + r.height, 1e-6));
                }
            }
            // The depot's tile is drawn, and the first tile (nearest the centre, where the
            // depot is) holds the depot.
            let depot = tile_index(origin.lon, origin.lat, cover.zoom);
            assert!(cover.tiles.iter().any(|placed| placed.tile == depot));
            let first = cover.tiles[0];
            let (left, top) = view.to_screen(Point::ORIGIN);
            assert!(first.rect.left <= left && left <= first.rect.left + first.rect.width);
            assert!(first.rect.top <= top && top <= first.rect.top + first.rect.height);
        }
    }

    #[test]
    fn the_cover_corners_land_on_the_ground_they_show() {
        let view = centred_view(3.0);
        let frame = LocalFrame::new(BERLIN);
        let cover = cover(BERLIN, view, AREA, MAX_ZOOM, MAX_TILES);
        for placed in &cover.tiles {
            let [lon, lat] = placed.tile.north_west();
            let (left, top) = view.to_screen(frame.to_local([lon, lat]));
            // Within a pixel: the frame is barely turned against the meridians here.
            assert!(close(left, placed.rect.left, 1.0) && close(top, placed.rect.top, 1.0));
        }
    }

    #[test]
    fn the_cover_is_capped_by_lowering_the_zoom() {
        let view = centred_view(0.7);
        let full = cover(BERLIN, view, AREA, MAX_ZOOM, MAX_TILES);
        assert!(full.tiles.len() > 4);
        let capped = cover(BERLIN, view, AREA, MAX_ZOOM, 4);
        assert!(capped.tiles.len() <= 4 && !capped.tiles.is_empty());
        assert!(capped.zoom < full.zoom);
        for i in 0..=4 {
            for j in 0..=4 {
                let (left, top) = (
                    AREA.width * f64::from(i) / 4.0,
                    AREA.height * f64::from(j) / 4.0,
                );
                assert!(covers(&capped, left, top));
            }
        }
        // A cap of one still shows the one tile at zoom 0 or above; none gives nothing.
        assert_eq!(cover(BERLIN, view, AREA, MAX_ZOOM, 1).tiles.len(), 1);
        assert!(cover(BERLIN, view, AREA, MAX_ZOOM, 0).tiles.is_empty());
        // The farthest zoom-out the map allows asks for a handful, not thousands.
        let far = cover(
            BERLIN,
            centred_view(crate::state::view::MIN_PIXELS_PER_METRE),
            AREA,
            MAX_ZOOM,
            MAX_TILES,
        );
        assert!(
            !far.tiles.is_empty() && far.tiles.len() <= 30,
            "{}",
            far.tiles.len()
        );
        // The closest zoom-in stops at zoom 19 and draws the tiles larger.
        let near = cover(
            BERLIN,
            centred_view(crate::state::view::MAX_PIXELS_PER_METRE),
            AREA,
            MAX_ZOOM,
            MAX_TILES,
        );
        assert_eq!(near.zoom, MAX_ZOOM);
        assert!(near.tiles.len() <= 2 && near.tiles[0].rect.width > 4000.0);
    }

    #[test]
    fn a_view_across_the_antimeridian_keeps_its_columns_in_order() {
        let origin = GeoOrigin {
            lon: 179.999,
            lat: -16.5,
        };
        let cover = cover(origin, centred_view(0.05), AREA, MAX_ZOOM, MAX_TILES);
        let n = 1_i64 << cover.zoom;
        let columns: Vec<i64> = cover.tiles.iter().map(|t| t.tile.x).collect();
        let (min, max) = (columns.iter().min().copied(), columns.iter().max().copied());
        let (Some(min), Some(max)) = (min, max) else {
            panic!("no tiles");
        };
        assert!(max - min <= 4, "{columns:?}");
        assert!(
            columns.iter().any(|&x| x >= n),
            "the east side is past the last column"
        );
        let template = UrlTemplate::parse(EXAMPLE_URL).expect("parses");
        for placed in &cover.tiles {
            assert!((0..n).contains(&placed.tile.wrapped_x()));
            assert!(!template.url(placed.tile).contains('-'));
        }
    }

    #[test]
    fn templates_fill_in_zoom_column_row_and_subdomain() {
        let template = UrlTemplate::parse(EXAMPLE_URL).expect("parses");
        assert_eq!(
            template.url(TileId {
                z: 10,
                x: 550,
                y: 335
            }),
            "https://tile.openstreetmap.org/10/550/335.png"
        );
        assert_eq!(template.as_str(), EXAMPLE_URL);
        let template =
            UrlTemplate::parse(" HTTP://{s}.tiles.example/v1/{z}/{y}/{x}@2x.png?key=k&z={z} ")
                .expect("parses");
        assert_eq!(
            template.as_str(),
            "HTTP://{s}.tiles.example/v1/{z}/{y}/{x}@2x.png?key=k&z={z}"
        );
        assert_eq!(
            template.url(TileId { z: 3, x: 9, y: 2 }),
            "HTTP://a.tiles.example/v1/3/2/1@2x.png?key=k&z=3"
        );
        let subdomains: std::collections::HashSet<String> = (0..3)
            .map(|x| template.url(TileId { z: 3, x, y: 0 }))
            .map(|url| url[7..8].to_string())
            .collect();
        assert_eq!(subdomains.len(), 3);
    }

    #[test]
    fn bad_templates_are_refused_in_one_line() {
        let refusal = |text: &str| UrlTemplate::parse(text).expect_err(text);
        assert!(refusal("").contains("Enter a tile URL"));
        assert!(refusal("   ").contains("Enter a tile URL"));
        assert!(refusal("tile.openstreetmap.org/{z}/{x}/{y}.png").contains("https://"));
        assert!(refusal("ftp://tiles.example/{z}/{x}/{y}.png").contains("https://"));
        assert!(refusal("file:///tiles/{z}/{x}/{y}.png").contains("https://"));
        assert!(refusal("https:///{z}/{x}/{y}.png").contains("server"));
        assert!(refusal("https://").contains("server"));
        assert!(refusal("https://tiles.example/{z}/{x} /{y}.png").contains("spaces"));
        assert_eq!(
            refusal("https://tiles.example/{z}/{x}.png"),
            "The URL needs {z}, {x} and {y}; it lacks {y}"
        );
        assert_eq!(
            refusal("https://tiles.example/tile.png"),
            "The URL needs {z}, {x} and {y}"
        );
        assert!(refusal("https://tiles.example/{z}/{x}/{y}.png{r}").contains("{r}"));
        assert!(refusal("https://tiles.example/{z}/{x}/{y").contains("without its }"));
        assert!(refusal("https://tiles.example/z}/{z}/{x}/{y}").contains("without its {"));
        for text in ["", "ftp://x/{z}", "https://tiles.example/{z}/{x}.png"] {
            assert!(!refusal(text).contains('\n'));
        }
    }

    #[test]
    fn settings_round_trip_and_damage_falls_back_to_the_defaults() {
        let settings = TileSettings {
            on: true,
            url: EXAMPLE_URL.to_string(),
            attribution: "© OpenStreetMap contributors \"quoted\"".to_string(),
        };
        let text = settings.to_json();
        assert!(!text.contains('\n'));
        assert_eq!(TileSettings::from_json(&text), Some(settings.clone()));
        assert_eq!(TileSettings::from_stored(Ok(Some(text))), settings);
        // The defaults: off and empty.
        let defaults = TileSettings::default();
        assert!(!defaults.on && defaults.url.is_empty() && defaults.attribution.is_empty());
        for damaged in ["", "{", "null", "[1,2]", "\"text\"", "42"] {
            assert_eq!(TileSettings::from_json(damaged), None, "{damaged}");
            assert_eq!(
                TileSettings::from_stored(Ok(Some(damaged.to_string()))),
                defaults
            );
        }
        assert_eq!(TileSettings::from_stored(Ok(None)), defaults);
        assert_eq!(
            TileSettings::from_stored(Err("storage off".to_string())),
            defaults
        );
        // Wrong or missing fields take their defaults, unknown ones are ignored.
        assert_eq!(
            TileSettings::from_json(r#"{"on":"yes","url":7,"attribution":"A","later":1}"#),
            Some(TileSettings {
                attribution: "A".to_string(),
                ..TileSettings::default()
            })
        );
    }

    #[test]
    fn the_layer_is_off_by_default_and_says_why_it_cannot_show() {
        let mut settings = TileSettings::default();
        assert_eq!(tile_layer(&settings, Some(BERLIN)), TileLayer::Off);
        assert!(tile_note(&TileLayer::Off, 3).contains("no network"));
        settings.on = true;
        let no_origin = tile_layer(&settings, None);
        assert!(
            matches!(&no_origin, TileLayer::Unavailable(why) if why.contains("longitude and latitude"))
        );
        let no_url = tile_layer(&settings, Some(BERLIN));
        assert!(matches!(&no_url, TileLayer::Unavailable(why) if why.contains("Enter a tile URL")));
        settings.url = "https://tiles.example/{z}/{x}.png".to_string();
        assert_eq!(
            tile_note(&tile_layer(&settings, Some(BERLIN)), 0),
            "The URL needs {z}, {x} and {y}; it lacks {y}"
        );
        let polar = GeoOrigin {
            lon: 0.0,
            lat: 88.0,
        };
        settings.url = EXAMPLE_URL.to_string();
        assert!(matches!(
            tile_layer(&settings, Some(polar)),
            TileLayer::Unavailable(_)
        ));
        let ready = tile_layer(&settings, Some(BERLIN));
        assert!(matches!(&ready, TileLayer::Ready { origin, .. } if *origin == BERLIN));
        assert_eq!(tile_note(&ready, 0), "");
        assert!(tile_note(&ready, 1).starts_with("1 tile failed to load"));
        assert!(tile_note(&ready, 12).starts_with("12 tiles failed to load"));
    }
}
