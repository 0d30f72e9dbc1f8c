//! The workbench's saved form (`sward-workbench/1`), its reader that refuses garbage and
//! other versions with one line, the startup and overwrite rules of autosave, and the thin
//! glue to the browser's `localStorage`.
//!
//! The saved form is versioned JSON:
//!
//! ```json
//! { "format": "sward-workbench/1", "saved_by": "sward-web 0.1.0",
//!   "planner": "kc+ls",
//!   "document": { "name": "...", "origin": { "lon": 103.85, "lat": 36.05 },
//!                 "landing": { "x": 520.0, "y": 260.0 },
//!                 "fleet": { "uavs": 4, "energy_j": 1.0e7, "payload_kg": 60.0 },
//!                 "physics": { every field of docs/MODEL.md },
//!                 "cell_rule": { "max_circles_per_cell": 35 },
//!                 "regions": [ { "id": "r1", "name": "north slope", "degradation": 0.55,
//!                                "polygon": [[x, y], ...] or "point": [x, y],
//!                                "circles": 20, "priority": 2.0 } ],
//!                 "airspace": { "no_fly": [ { "id": "z1", "polygon": [[x, y], ...] } ],
//!                               "boundary": [[x, y], ...] } } }
//! ```
//!
//! `origin`, `landing`, `airspace`, `planner`, and a region's `circles` and `priority` are
//! optional;
//! every other field is required (a save is written whole). Readers ignore fields they do
//! not know, so later versions may add some without a new `format`.
//!
//! **The overwrite rule.** When the saved copy cannot be restored (damaged, or written by a
//! newer Sward), the page opens the default scenario, says why in the status line, and does
//! not autosave until the user's first edit: opening the page must never destroy work that
//! a newer version, or a fix, could still read. [`SaveGate`] holds that rule.
//!
//! `remove` serves the browser tests alone (the page never deletes a saved copy), so it
//! exists only in test builds.

use serde_json::{json, Map, Value};
use sward_core::airspace::Airspace;
use sward_core::shape::CellRule;
use sward_core::{AirframeName, Fleet, GeoOrigin, Physics, Point, Rotorcraft};

use crate::state::document::{Document, DocumentRegion, Outline};
use sward_worker::browser::describe;

/// The `format` tag of the saved form.
pub const SAVE_FORMAT: &str = "sward-workbench/1";

/// The version number in [`SAVE_FORMAT`].
const SAVE_VERSION: u64 = 1;

/// The `localStorage` key the page saves under.
pub const AUTOSAVE_KEY: &str = "sward-workbench";

/// What a save holds besides the document.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    pub document: Document,
    /// The planner chosen when the work was saved.
    pub planner: Option<String>,
}

/// The saved form of `document` and the chosen `planner`, as one line of JSON.
pub fn save_string(document: &Document, planner: Option<&str>) -> String {
    let mut saved = json!({
        "format": SAVE_FORMAT,
        "saved_by": concat!("sward-web ", env!("CARGO_PKG_VERSION")),
        "document": document_value(document),
    });
    if let (Some(planner), Value::Object(map)) = (planner, &mut saved) {
        map.insert("planner".to_string(), Value::from(planner));
    }
    saved.to_string()
}

fn point_value(p: [f64; 2]) -> Value {
    json!([p[0], p[1]])
}

fn document_value(document: &Document) -> Value {
    let regions: Vec<Value> = document
        .regions
        .iter()
        .map(|region| {
            let mut map = Map::new();
            map.insert("id".to_string(), Value::from(region.id.as_str()));
            map.insert("name".to_string(), Value::from(region.name.as_str()));
            map.insert("degradation".to_string(), Value::from(region.degradation));
            match &region.outline {
                Outline::Polygon(vertices) => map.insert(
                    "polygon".to_string(),
                    Value::Array(vertices.iter().copied().map(point_value).collect()),
                ),
                Outline::Point(p) => map.insert("point".to_string(), point_value(*p)),
            };
            if let Some(circles) = region.circles {
                map.insert("circles".to_string(), Value::from(circles));
            }
            if let Some(priority) = region.priority {
                map.insert("priority".to_string(), Value::from(priority));
            }
            Value::Object(map)
        })
        .collect();
    let mut value = json!({
        "name": document.name,
        // The core's own serializations: every field of the instance format, and the
        // physical model's only when it is chosen.
        "fleet": serde_json::to_value(document.fleet).unwrap_or(Value::Null),
        "physics": serde_json::to_value(document.physics).unwrap_or(Value::Null),
        "cell_rule": { "max_circles_per_cell": document.cell_rule.max_circles_per_cell },
        "regions": regions,
    });
    if let Value::Object(map) = &mut value {
        if let Some(GeoOrigin { lon, lat }) = document.origin {
            map.insert("origin".to_string(), json!({ "lon": lon, "lat": lat }));
        }
        if let Some(Point { x, y }) = document.landing {
            map.insert("landing".to_string(), json!({ "x": x, "y": y }));
        }
        if !document.airspace.is_open() {
            map.insert(
                "airspace".to_string(),
                serde_json::to_value(&document.airspace).unwrap_or(Value::Null),
            );
        }
    }
    value
}

/// Reads a saved form back. Never panics: text that is not JSON, not a Sward save, from
/// another version, or damaged is an error of one line, naming the first bad field.
pub fn restore(text: &str) -> Result<Saved, String> {
    let value: Value = serde_json::from_str(text).map_err(|e| {
        let reason = e.to_string();
        format!(
            "not JSON ({})",
            reason.split_whitespace().collect::<Vec<_>>().join(" ")
        )
    })?;
    let top = value
        .as_object()
        .ok_or("not a Sward save (not a JSON object)")?;
    check_format(top.get("format"))?;
    let planner = match top.get("planner") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err("damaged: planner is not a string".to_string()),
    };
    let document =
        read_document(field(top, "document", "")?).map_err(|e| format!("damaged: {e}"))?;
    document.check().map_err(|e| format!("damaged: {e}"))?;
    Ok(Saved { document, planner })
}

fn check_format(format: Option<&Value>) -> Result<(), String> {
    let Some(tag) = format.and_then(Value::as_str) else {
        return Err("not a Sward save (no \"format\")".to_string());
    };
    if tag == SAVE_FORMAT {
        return Ok(());
    }
    let version = tag
        .strip_prefix("sward-workbench/")
        .and_then(|v| v.parse::<u64>().ok());
    Err(match version {
        Some(v) if v > SAVE_VERSION => {
            format!("saved by a newer Sward ({tag}); this page reads {SAVE_FORMAT}")
        }
        Some(_) => format!("saved by an older Sward ({tag}); this page reads {SAVE_FORMAT}"),
        None => format!("not a Sward save (format {tag:?})"),
    })
}

type Object = Map<String, Value>;

fn path_of(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn field<'v>(object: &'v Object, key: &str, path: &str) -> Result<&'v Value, String> {
    object
        .get(key)
        .ok_or_else(|| format!("{} is missing", path_of(path, key)))
}

fn as_object<'v>(value: &'v Value, path: &str) -> Result<&'v Object, String> {
    value
        .as_object()
        .ok_or_else(|| format!("{path} is not an object"))
}

fn number(object: &Object, key: &str, path: &str) -> Result<f64, String> {
    field(object, key, path)?
        .as_f64()
        .ok_or_else(|| format!("{} is not a number", path_of(path, key)))
}

fn whole<T: TryFrom<u64>>(object: &Object, key: &str, path: &str) -> Result<T, String> {
    field(object, key, path)?
        .as_u64()
        .and_then(|v| T::try_from(v).ok())
        .ok_or_else(|| format!("{} is not a whole number in range", path_of(path, key)))
}

fn text(object: &Object, key: &str, path: &str) -> Result<String, String> {
    field(object, key, path)?
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| format!("{} is not a string", path_of(path, key)))
}

/// An optional member: absent and `null` are `None`.
fn optional<'v>(object: &'v Object, key: &str) -> Option<&'v Value> {
    object.get(key).filter(|v| !v.is_null())
}

fn pair(value: &Value, path: &str) -> Result<[f64; 2], String> {
    match value.as_array().map(Vec::as_slice) {
        Some([x, y]) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(format!("{path} is not two numbers")),
        },
        _ => Err(format!("{path} is not an [x, y] pair")),
    }
}

fn read_physics(object: &Object, path: &str) -> Result<Physics, String> {
    Ok(Physics {
        tare_kg: number(object, "tare_kg", path)?,
        gravity: number(object, "gravity", path)?,
        air_density: number(object, "air_density", path)?,
        rotor_area_m2: number(object, "rotor_area_m2", path)?,
        rotors: whole(object, "rotors", path)?,
        seeding_j_per_kg: number(object, "seeding_j_per_kg", path)?,
        gamma: number(object, "gamma", path)?,
        photo_j_per_circle: number(object, "photo_j_per_circle", path)?,
        seed_kg_per_circle: number(object, "seed_kg_per_circle", path)?,
        speed_mps: number(object, "speed_mps", path)?,
        circle_radius_m: number(object, "circle_radius_m", path)?,
        seconds_per_circle: number(object, "seconds_per_circle", path)?,
        physical: match optional(object, "energy_model").and_then(Value::as_str) {
            None | Some(sward_core::ENERGY_MODEL_PAPER) => None,
            Some(sward_core::ENERGY_MODEL_PHYSICAL) => Some(Rotorcraft {
                figure_of_merit: number(object, "figure_of_merit", path)?,
                mass_exponent: number(object, "mass_exponent", path)?,
                drag_area_m2: number(object, "drag_area_m2", path)?,
                avionics_w: number(object, "avionics_w", path)?,
                vertical_speed_mps: number(object, "vertical_speed_mps", path)?,
                climb_m: number(object, "climb_m", path)?,
            }),
            Some(other) => return Err(format!("{path}.energy_model {other:?} is not a model")),
        },
    })
}

fn read_region(value: &Value, path: &str) -> Result<DocumentRegion, String> {
    let object = as_object(value, path)?;
    let outline = match (optional(object, "polygon"), optional(object, "point")) {
        (Some(polygon), None) => {
            let vertices = polygon
                .as_array()
                .ok_or_else(|| format!("{path}.polygon is not a list"))?;
            Outline::Polygon(
                vertices
                    .iter()
                    .enumerate()
                    .map(|(k, v)| pair(v, &format!("{path}.polygon[{k}]")))
                    .collect::<Result<_, _>>()?,
            )
        }
        (None, Some(point)) => Outline::Point(pair(point, &format!("{path}.point"))?),
        _ => return Err(format!("{path} needs exactly one of polygon and point")),
    };
    Ok(DocumentRegion {
        id: text(object, "id", path)?,
        name: text(object, "name", path)?,
        outline,
        degradation: number(object, "degradation", path)?,
        circles: match optional(object, "circles") {
            None => None,
            Some(_) => Some(whole(object, "circles", path)?),
        },
        priority: match optional(object, "priority") {
            None => None,
            Some(_) => Some(number(object, "priority", path)?),
        },
    })
}

fn read_document(value: &Value) -> Result<Document, String> {
    let object = as_object(value, "document")?;
    let path = "document";
    let fleet_object = as_object(field(object, "fleet", path)?, "document.fleet")?;
    let fleet = Fleet {
        uavs: whole(fleet_object, "uavs", "document.fleet")?,
        energy_j: number(fleet_object, "energy_j", "document.fleet")?,
        payload_kg: number(fleet_object, "payload_kg", "document.fleet")?,
        reserve: match optional(fleet_object, "reserve") {
            None => 0.0,
            Some(_) => number(fleet_object, "reserve", "document.fleet")?,
        },
        airframe: match optional(fleet_object, "airframe") {
            None => None,
            Some(_) => Some(
                AirframeName::new(&text(fleet_object, "airframe", "document.fleet")?)
                    .map_err(|e| format!("document.{e}"))?,
            ),
        },
    };
    let physics = read_physics(
        as_object(field(object, "physics", path)?, "document.physics")?,
        "document.physics",
    )?;
    let cell_rule = CellRule {
        max_circles_per_cell: whole(
            as_object(field(object, "cell_rule", path)?, "document.cell_rule")?,
            "max_circles_per_cell",
            "document.cell_rule",
        )?,
    };
    let origin = match optional(object, "origin") {
        None => None,
        Some(v) => {
            let o = as_object(v, "document.origin")?;
            Some(GeoOrigin {
                lon: number(o, "lon", "document.origin")?,
                lat: number(o, "lat", "document.origin")?,
            })
        }
    };
    let landing = match optional(object, "landing") {
        None => None,
        Some(v) => {
            let o = as_object(v, "document.landing")?;
            Some(Point::new(
                number(o, "x", "document.landing")?,
                number(o, "y", "document.landing")?,
            ))
        }
    };
    let regions = field(object, "regions", path)?
        .as_array()
        .ok_or("document.regions is not a list")?
        .iter()
        .enumerate()
        .map(|(k, v)| read_region(v, &format!("document.regions[{k}]")))
        .collect::<Result<Vec<_>, _>>()?;
    // The zones and the boundary are the core's own serialization, absent when there are
    // none (saves written before them have neither).
    let airspace = match object.get("airspace") {
        None | Some(Value::Null) => Airspace::default(),
        Some(value) => {
            serde_json::from_value(value.clone()).map_err(|e| format!("document.airspace: {e}"))?
        }
    };
    Ok(Document {
        name: text(object, "name", path)?,
        origin,
        landing,
        fleet,
        physics,
        cell_rule,
        regions,
        airspace,
    })
}

/// What the page opens with.
#[derive(Debug, Clone, PartialEq)]
pub enum Startup {
    /// The saved work, restored (boxed: a document is much larger than a reason).
    Restored(Box<Saved>),
    /// Nothing was saved: the default scenario.
    Fresh,
    /// A saved copy exists but cannot be read (or storage failed): the default scenario,
    /// the reason, and the saved copy left alone until the user edits.
    Unreadable(String),
}

impl Startup {
    /// Decides from what [`load`] returned.
    pub fn from_stored(stored: Result<Option<String>, String>) -> Startup {
        match stored {
            Ok(None) => Startup::Fresh,
            Ok(Some(text)) => match restore(&text) {
                Ok(saved) => Startup::Restored(Box::new(saved)),
                Err(reason) => Startup::Unreadable(reason),
            },
            Err(reason) => Startup::Unreadable(reason),
        }
    }

    /// The status line's sentence about it, given the default scenario's name.
    pub fn message(&self, default_name: &str) -> String {
        match self {
            Startup::Restored(saved) => format!(
                "Restored your work on {} from this browser.",
                saved.document.name
            ),
            Startup::Fresh => format!("Loaded {default_name}. Press Plan."),
            Startup::Unreadable(reason) => format!(
                "The work saved in this browser could not be restored ({reason}): showing {default_name}; the saved copy is kept until you edit."
            ),
        }
    }
}

/// Whether autosave may write: not while an unreadable saved copy is being kept (see the
/// module doc), until the first edit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaveGate {
    keeping_unreadable_copy: bool,
}

impl SaveGate {
    /// The gate after `startup`: closed only when a saved copy could not be read.
    pub fn after(startup: &Startup) -> SaveGate {
        SaveGate {
            keeping_unreadable_copy: matches!(startup, Startup::Unreadable(_)),
        }
    }

    /// The user changed the document: from now on autosave replaces the old copy.
    pub fn note_edit(&mut self) {
        self.keeping_unreadable_copy = false;
    }

    pub fn may_save(&self) -> bool {
        !self.keeping_unreadable_copy
    }
}

/// The page's `localStorage`, or why there is none (no window, private browsing,
/// storage disabled).
fn local_storage() -> Result<web_sys::Storage, String> {
    let window = web_sys::window().ok_or("no browser window to save in")?;
    window
        .local_storage()
        .map_err(|e| format!("local storage is not available: {}", describe(&e)))?
        .ok_or_else(|| "this browser offers no local storage".to_string())
}

/// Writes `text` under `key` (fails when the quota is exceeded or storage is off).
pub fn store(key: &str, text: &str) -> Result<(), String> {
    local_storage()?
        .set_item(key, text)
        .map_err(|e| format!("could not save in this browser: {}", describe(&e)))
}

/// What is stored under `key`, if anything.
pub fn load(key: &str) -> Result<Option<String>, String> {
    local_storage()?
        .get_item(key)
        .map_err(|e| format!("could not read this browser's storage: {}", describe(&e)))
}

/// Removes what is stored under `key` (the browser tests clean up with it).
#[cfg(all(test, target_arch = "wasm32"))]
pub fn remove(key: &str) -> Result<(), String> {
    local_storage()?
        .remove_item(key)
        .map_err(|e| format!("could not clear this browser's storage: {}", describe(&e)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::{small_document, DEMO};
    use sward_core::Instance;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A document with every optional field in use: a point region, overrides, a landing.
    fn rich_document() -> Document {
        let mut document = small_document();
        document.landing = Some(Point::new(-12.5, 7.25));
        document.cell_rule = CellRule {
            max_circles_per_cell: 9,
        };
        document.regions[0].name = "north \"slope\" ☘".to_string();
        document.regions[0].circles = Some(17);
        document.regions[0].priority = Some(1.0 / 3.0);
        let mut point = document.new_region(Outline::Point([0.1, 1e-7]));
        point.circles = Some(4);
        point.degradation = 0.95;
        document.regions.push(point);
        document.physics.gamma = 1.2345678901234567;
        let zone = document.new_zone(&[[300.0, 0.0], [330.0, 0.0], [330.0, 40.0]], 2.5);
        document.airspace.no_fly.push(zone);
        document.airspace.boundary = Some(vec![
            [-900.0, -900.0],
            [900.0, -900.0],
            [900.0, 900.0],
            [-900.0, 900.0],
        ]);
        document
    }

    /// A save restores to the identical document and planner, floats bit for bit.
    #[test]
    fn a_save_round_trips_exactly() {
        for document in [rich_document(), Document::default()] {
            let text = save_string(&document, Some("kc+ls"));
            let saved = restore(&text).expect("restores");
            assert_eq!(saved.document, document);
            assert_eq!(saved.planner.as_deref(), Some("kc+ls"));
        }
        let demo = Document::from_instance(&Instance::from_json(DEMO).expect("demo").instance);
        let saved = restore(&save_string(&demo, None)).expect("restores");
        assert_eq!((saved.document, saved.planner), (demo, None));
    }

    /// Garbage of every kind is one line of error, never a panic.
    #[test]
    fn garbage_is_refused_in_one_line() {
        let good = save_string(&rich_document(), None);
        let truncated = &good[..good.len() / 2];
        let cases = [
            "",
            "null",
            "[1,2]",
            "{}",
            "not json at all",
            truncated,
            r#"{"format":"sward-workbench/1"}"#,
            r#"{"format":"sward-workbench/1","document":{"name":"x"}}"#,
            r#"{"format":"sward-instance/1","regions":[]}"#,
            r#"{"format":17}"#,
        ];
        for case in cases {
            let error = restore(case).expect_err(case);
            assert!(
                !error.is_empty() && !error.contains('\n'),
                "{case}: {error}"
            );
        }
        // A valid save with one bad field names that field.
        let damaged = good.replace("\"degradation\":0.95", "\"degradation\":\"high\"");
        let error = restore(&damaged).expect_err("damaged");
        assert!(error.contains("regions[1].degradation"), "{error}");
        let out_of_range = good.replace("\"degradation\":0.95", "\"degradation\":4.0");
        assert!(restore(&out_of_range)
            .expect_err("range")
            .contains("damaged"));
        let twice = good.replace("\"id\":\"r2\"", "\"id\":\"r1\"");
        assert!(restore(&twice).expect_err("ids").contains("used twice"));
    }

    /// Another version of the format is refused, saying newer or older.
    #[test]
    fn other_versions_are_refused() {
        let good = save_string(&small_document(), None);
        let newer = good.replace(SAVE_FORMAT, "sward-workbench/2");
        let error = restore(&newer).expect_err("newer");
        assert!(error.contains("newer Sward"), "{error}");
        let older = good.replace(SAVE_FORMAT, "sward-workbench/0");
        assert!(restore(&older).expect_err("older").contains("older Sward"));
    }

    /// Fields a later version adds are ignored.
    #[test]
    fn unknown_fields_are_ignored() {
        let good = save_string(&small_document(), None);
        let extended = good.replacen('{', r#"{"view":{"zoom":3},"#, 1);
        assert_eq!(restore(&extended).map(|s| s.document), Ok(small_document()));
    }

    /// An unreadable copy keeps autosave off until the first edit; otherwise it is on.
    #[test]
    fn an_unreadable_copy_is_kept_until_the_first_edit() {
        let startup = Startup::from_stored(Ok(Some("{broken".to_string())));
        let Startup::Unreadable(reason) = &startup else {
            panic!("expected Unreadable, got {startup:?}");
        };
        assert!(reason.starts_with("not JSON"), "{reason}");
        let message = startup.message("the demo");
        assert!(message.contains("kept until you edit"), "{message}");
        let mut gate = SaveGate::after(&startup);
        assert!(!gate.may_save());
        gate.note_edit();
        assert!(gate.may_save());

        assert_eq!(Startup::from_stored(Ok(None)), Startup::Fresh);
        assert!(SaveGate::after(&Startup::Fresh).may_save());
        let text = save_string(&small_document(), None);
        let restored = Startup::from_stored(Ok(Some(text)));
        assert!(matches!(restored, Startup::Restored(_)));
        assert!(SaveGate::after(&restored).may_save());
        let failed = Startup::from_stored(Err("storage off".to_string()));
        assert!(!SaveGate::after(&failed).may_save());
    }
}

#[cfg(all(test, target_arch = "wasm32"))]
mod browser_tests {
    use super::*;
    use crate::state::document::tests::small_document;
    use wasm_bindgen_test::*;

    wasm_bindgen_test_configure!(run_in_browser);

    const KEY: &str = "sward-workbench-test";

    /// The real localStorage keeps a save across store and load, and the startup rules
    /// read it back as the same document.
    #[wasm_bindgen_test]
    fn local_storage_round_trips_a_save() {
        let document = small_document();
        let text = save_string(&document, Some("greedy"));
        store(KEY, &text).expect("stores");
        assert_eq!(load(KEY), Ok(Some(text)));
        match Startup::from_stored(load(KEY)) {
            Startup::Restored(saved) => {
                assert_eq!(saved.document, document);
                assert_eq!(saved.planner.as_deref(), Some("greedy"));
            }
            other => panic!("expected Restored, got {other:?}"),
        }
        remove(KEY).expect("removes");
        assert_eq!(load(KEY), Ok(None));
    }

    /// A damaged copy in localStorage is reported and left in place.
    #[wasm_bindgen_test]
    fn a_damaged_copy_stays_in_local_storage() {
        const DAMAGED_KEY: &str = "sward-workbench-test-damaged";
        let newer = r#"{"format":"sward-workbench/9"}"#;
        store(DAMAGED_KEY, newer).expect("stores");
        let startup = Startup::from_stored(load(DAMAGED_KEY));
        assert!(matches!(&startup, Startup::Unreadable(r) if r.contains("newer")));
        assert!(!SaveGate::after(&startup).may_save());
        assert_eq!(load(DAMAGED_KEY), Ok(Some(newer.to_string())));
        remove(DAMAGED_KEY).expect("removes");
    }
}
