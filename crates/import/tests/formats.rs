//! Fields from other tools read into the same instance: the GeoJSON source, its KML, its
//! KMZ, its Shapefiles in UTM and in Web Mercator, a zip of one, and a Shapefile in
//! longitudes and latitudes without `.prj`; and the files refused, each in one line.
//! The files are `tests/data`'s (README.md there says how each was made).

use std::path::Path;

use sward_core::model::DEFAULT_FLEET;
use sward_core::{shape, GeoOrigin, Instance, Physics};
use sward_import::{import, FieldImport, ImportError, Mapping, Source};

fn data(name: &str) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The base the field is imported into: the depot's origin, the default fleet.
fn base() -> Instance {
    Instance {
        airspace: Default::default(),
        format: sward_core::model::INSTANCE_FORMAT.to_string(),
        name: "imported".into(),
        origin: Some(GeoOrigin {
            lon: 119.7,
            lat: 49.2,
        }),
        landing: None,
        fleet: DEFAULT_FLEET,
        physics: Physics::default(),
        regions: Vec::new(),
    }
}

fn mapping() -> Mapping {
    Mapping {
        degradation_field: Some("degr_level".into()),
        kind_field: None,
    }
}

/// Imports `name` with the companions of the same stem.
fn read(name: &str, companions: &[&str]) -> Result<FieldImport, ImportError> {
    let main = data(name);
    let others: Vec<(String, Vec<u8>)> = companions
        .iter()
        .map(|c| (c.to_string(), data(c)))
        .collect();
    let sources: Vec<Source<'_>> = others
        .iter()
        .map(|(n, b)| Source { name: n, bytes: b })
        .collect();
    import(Source { name, bytes: &main }, &sources, &base(), &mapping())
}

/// A region's id, degradation and area; a zone's id, name and margin.
type Regions = Vec<(String, f64, f64)>;
type Zones = Vec<(String, Option<String>, Option<f64>)>;

/// Each region's id, degradation and area, and the zones' ids, names and margins.
fn summary(instance: &Instance) -> (Regions, Zones) {
    let regions = instance
        .regions
        .iter()
        .map(|r| {
            let area = r.polygon.as_deref().map_or(0.0, shape::area_m2);
            (r.id.clone(), r.degradation, area)
        })
        .collect();
    let zones = instance
        .airspace
        .no_fly
        .iter()
        .map(|z| (z.id.clone(), z.name.clone(), z.margin_m))
        .collect();
    (regions, zones)
}

/// Every format gives the GeoJSON's regions (ids, degradations, areas within 0.1 %) and
/// its no-fly zone; the Shapefiles say the CRS they were reprojected from.
#[test]
fn every_format_gives_the_same_field() {
    let reference = read("field.geojson", &[])
        .expect("the GeoJSON imports")
        .imported
        .instance;
    let (want_regions, want_zones) = summary(&reference);
    assert_eq!(want_regions.len(), 3, "{want_regions:?}");
    assert_eq!(
        want_zones,
        [(
            "line".to_string(),
            Some("110 kV line".to_string()),
            Some(8.0)
        )]
    );
    let shp = |stem: &str| -> (String, Vec<String>) {
        (
            format!("{stem}.shp"),
            ["shx", "dbf", "prj"]
                .iter()
                .map(|e| format!("{stem}.{e}"))
                .collect(),
        )
    };
    let cases: Vec<(String, Vec<String>, Option<&str>)> = vec![
        ("field.kml".into(), vec![], None),
        ("field.kmz".into(), vec![], None),
        (shp("field-utm").0, shp("field-utm").1, Some("utm zone 50n")),
        (
            shp("field-mercator").0,
            shp("field-mercator").1,
            Some("mercator"),
        ),
        ("field-utm.zip".into(), vec![], Some("utm zone 50n")),
    ];
    for (name, companions, crs) in cases {
        let companions: Vec<&str> = companions
            .iter()
            .map(String::as_str)
            .filter(|c| {
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("tests/data")
                    .join(c)
                    .exists()
            })
            .collect();
        let FieldImport { imported, notes } =
            read(&name, &companions).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (regions, zones) = summary(&imported.instance);
        assert_eq!(regions.len(), want_regions.len(), "{name}: {regions:?}");
        for ((id, level, area), (want_id, want_level, want_area)) in
            regions.iter().zip(&want_regions)
        {
            assert_eq!((id, level), (want_id, want_level), "{name}");
            assert!(
                (area - want_area).abs() <= 1e-3 * want_area,
                "{name}: {id} has {area} m², the GeoJSON's {want_area} m²"
            );
        }
        assert_eq!(zones.len(), 1, "{name}: {zones:?}");
        assert_eq!(zones[0].0, "line", "{name}");
        assert_eq!(zones[0].2, Some(8.0), "{name}: the margin");
        if let Some(crs) = crs {
            assert!(
                notes.iter().any(|n| n.contains("reprojected from")
                    && n.to_lowercase().replace('_', " ").contains(crs)),
                "{name}: {notes:?}"
            );
        }
    }
}

/// A Shapefile without `.prj` whose coordinates are longitudes and latitudes is taken as
/// WGS84 and says so; one with projected coordinates is refused, saying what to give.
#[test]
fn a_shapefile_without_prj_is_taken_as_wgs84_only_when_geographic() {
    let geographic =
        read("geographic.shp", &["geographic.shx", "geographic.dbf"]).expect("imports");
    assert!(
        geographic
            .notes
            .iter()
            .any(|n| n.contains("taken as WGS84")),
        "{:?}",
        geographic.notes
    );
    assert_eq!(geographic.imported.instance.regions.len(), 3);
    let err = read("no-prj.shp", &["no-prj.shx", "no-prj.dbf"])
        .expect_err("refused")
        .to_string();
    assert!(
        err.contains("no .prj") && err.contains("give its .prj"),
        "{err}"
    );
    assert!(!err.contains('\n'));
}

/// A KMZ without its KML, a file of another kind, a broken KML and an unknown CRS are
/// refused in one line each.
#[test]
fn broken_field_files_are_refused_in_one_line() {
    let err = read("no-kml.kmz", &[]).expect_err("refused").to_string();
    assert!(err.contains("holds no .kml"), "{err}");
    let bad = |name: &str, bytes: &[u8], companions: &[Source<'_>]| {
        import(
            Source { name, bytes },
            companions,
            &base(),
            &Mapping::default(),
        )
        .expect_err("refused")
        .to_string()
    };
    let err = bad("field.gpx", b"<gpx/>", &[]);
    assert!(err.contains("not a field file Sward reads"), "{err}");
    let err = bad("broken.kml", b"<kml><Placemark><name>cut", &[]);
    assert!(err.starts_with("not KML: the document ends"), "{err}");
    let err = bad("broken.kml", b"<kml><Placemark></kml>", &[]);
    assert!(err.starts_with("not KML:") && !err.contains('\n'), "{err}");
    let shp = data("field-utm.shp");
    let dbf = data("field-utm.dbf");
    let prj = br#"PROJCS["Imaginary",GEOGCS["GCS_Mars",DATUM["D_Mars",SPHEROID["Mars",3396190,169.8]],PRIMEM["Reference_Meridian",0],UNIT["Degree",0.0174532925199433]],PROJECTION["Nonexistent_Projection"],UNIT["Meter",1]]"#;
    let err = bad(
        "field-utm.shp",
        &shp,
        &[
            Source {
                name: "field-utm.dbf",
                bytes: &dbf,
            },
            Source {
                name: "field-utm.prj",
                bytes: prj,
            },
        ],
    );
    assert!(
        err.contains("\"Imaginary\" is not one Sward can reproject"),
        "{err}"
    );
    assert!(!err.contains('\n'), "{err}");
}

/// Sward's own KML of a field across the antimeridian comes back as the same field: the
/// export cuts each crossing polygon into a `MultiGeometry` of two parts within
/// [-180, 180] (as its GeoJSON does), and the import joins them into one region again.
#[test]
fn sward_kml_across_the_antimeridian_comes_back_whole() {
    let geojson = read("field.geojson", &[])
        .expect("imports")
        .imported
        .instance;
    // The same field with its depot 100 m west of the antimeridian: `north` (x from 73 to
    // 218 m) crosses it.
    let mut field = geojson.clone();
    let metres_per_degree = 111_320.0 * 49.2f64.to_radians().cos();
    field.origin = Some(GeoOrigin {
        lon: 180.0 - 100.0 / metres_per_degree,
        lat: 49.2,
    });
    let plan = sward_core::Plan {
        format: "sward-plan/1".into(),
        instance: field.name.clone(),
        planner: "none".into(),
        routes: (0..field.fleet.uavs)
            .map(|u| sward_core::Route::new(u, vec![]))
            .collect(),
        metrics: None,
    };
    let flight = sward_core::export::Flight::new(&field, &plan, Default::default()).expect("fits");
    let files = sward_core::export::format("kml")
        .expect("kml")
        .export(&flight)
        .expect("exports");
    let kml = &files[0].text;
    assert!(kml.contains("<MultiGeometry><Polygon>"), "nothing was cut");
    assert!(kml.contains("<Schema name=\"region\""), "typed data");
    let back = import(
        Source {
            name: "field.kml",
            bytes: kml.as_bytes(),
        },
        &[],
        &Instance {
            origin: field.origin,
            ..base()
        },
        &Mapping::default(),
    )
    .expect("imports")
    .imported
    .instance;
    let (want, _) = summary(&field);
    let (got, zones) = summary(&back);
    assert_eq!(got.len(), want.len(), "{got:?}");
    for ((id, level, area), (want_id, want_level, want_area)) in got.iter().zip(&want) {
        assert_eq!((id, level), (want_id, want_level));
        assert!(
            (area - want_area).abs() <= 1e-3 * want_area,
            "{id}: {area} against {want_area}"
        );
    }
    assert_eq!(zones.len(), 1);
}
