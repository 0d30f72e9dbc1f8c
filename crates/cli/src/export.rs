//! `sward export`: a plan (or a campaign's sortie) as the files of one export format,
//! written to standard output, a file or a directory; nothing is written where the output
//! cannot take it all.

use std::path::Path;

use anyhow::{bail, Context, Result};
use sward_core::export::{ExportFile, ExportOptions, Flight, FormatInfo};
use sward_core::{campaign, GeoOrigin, Instance, Plan};

use crate::args::parse_origin;
use crate::io::{read_instance, read_text, write_text};

#[derive(clap::Args, Debug)]
pub struct Args {
    instance: String,
    plan: String,
    /// geojson or kml (one file), qgc or wpl (one mission file per flying UAV, into
    /// the directory -o names).
    #[arg(long, default_value = "geojson")]
    format: String,
    /// The depot's LON,LAT when the instance has no origin (or to override it).
    #[arg(long, value_parser = parse_origin, allow_hyphen_values = true)]
    origin: Option<GeoOrigin>,
    /// Flight altitude above the take-off point, metres [default: 10].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    altitude: Option<f64>,
    /// Added per UAV, so that crossing routes are apart in height (UAV k flies at
    /// ALTITUDE + k * STEP), metres [default: 2].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    altitude_step: Option<f64>,
    /// ArduPilot's seeder: its servo output (DO_SET_SERVO) [default: 9].
    #[arg(long, value_name = "N")]
    servo_channel: Option<u32>,
    /// The servo PWM that opens the seeder, microseconds [default: 1900].
    #[arg(long, value_name = "US")]
    pwm_open: Option<u32>,
    /// The servo PWM that closes it, microseconds [default: 1100].
    #[arg(long, value_name = "US")]
    pwm_closed: Option<u32>,
    /// PX4's seeder: the actuator, 1 to 6, that DO_SET_ACTUATOR sets to 1 (open) and -1
    /// (closed) [default: 1].
    #[arg(long, value_name = "N")]
    actuator: Option<u32>,
    /// UAV k takes off and lands k times this far east of the depot and the landing
    /// site, metres [default: 5].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    launch_spacing: Option<f64>,
    /// The autopilot the missions are for, which decides the seeder's command: px4
    /// (DO_SET_ACTUATOR) or ardupilot (DO_SET_SERVO) [default: px4].
    #[arg(long)]
    firmware: Option<String>,
    /// What the missions' altitudes are above: relative (the take-off point,
    /// MAV_FRAME_GLOBAL_RELATIVE_ALT) or terrain (the ground under the drone,
    /// MAV_FRAME_GLOBAL_TERRAIN_ALT: ArduPilot with terrain data or a rangefinder,
    /// docs/MISSIONS.md) [default: relative].
    #[arg(long, value_name = "FRAME")]
    altitude_frame: Option<String>,
    /// With a campaign file for PLAN: the sortie (from 1) to export, on the instance
    /// of what the sorties before it left.
    #[arg(long, value_name = "K")]
    sortie: Option<usize>,
    /// GeoJSON: only regions (polygons), region-points, routes or stops, one geometry
    /// type with field names of at most ten characters, as a Shapefile holds them
    /// (`ogr2ogr -f "ESRI Shapefile" regions.shp FILE`); without it one collection of
    /// everything (for a GeoPackage: `ogr2ogr -f GPKG plan.gpkg FILE`).
    #[arg(long)]
    layer: Option<String>,
    /// A file (or - for standard output) for the one-file formats; for the mission
    /// formats a directory, made if missing. An existing directory takes the file
    /// under its own name.
    #[arg(short, long, default_value = "-")]
    output: String,
}

pub fn run(args: Args) -> Result<()> {
    if args.instance == "-" && args.plan == "-" {
        bail!("only one of INSTANCE and PLAN can be read from standard input");
    }
    let format = sward_core::export::format(&args.format)?;
    if args.layer.is_some() && format.info() != &sward_core::export::geojson::INFO {
        bail!("--layer picks a layer of the GeoJSON export: use it with --format geojson");
    }
    let options = options(&args)?;
    let (instance, plan) = flown(&args)?;
    let flight = Flight::new(&instance, &plan, options)?;
    let files = format.export(&flight)?;
    write_files(format.info(), &flight, &files, &args.output)
}

/// The export options the flags ask for, the defaults elsewhere.
fn options(args: &Args) -> Result<ExportOptions> {
    let defaults = ExportOptions::default();
    Ok(ExportOptions {
        origin: args.origin,
        layer: args.layer.as_deref().map(str::parse).transpose()?,
        altitude_m: args.altitude.unwrap_or(defaults.altitude_m),
        altitude_step_m: args.altitude_step.unwrap_or(defaults.altitude_step_m),
        servo_channel: args.servo_channel.unwrap_or(defaults.servo_channel),
        pwm_open_us: args.pwm_open.unwrap_or(defaults.pwm_open_us),
        pwm_closed_us: args.pwm_closed.unwrap_or(defaults.pwm_closed_us),
        actuator: args.actuator.unwrap_or(defaults.actuator),
        launch_spacing_m: args.launch_spacing.unwrap_or(defaults.launch_spacing_m),
        firmware: match &args.firmware {
            Some(name) => name.parse()?,
            None => defaults.firmware,
        },
        altitude_frame: match &args.altitude_frame {
            Some(name) => name.parse()?,
            None => defaults.altitude_frame,
        },
    })
}

/// The instance and plan flown: the plan file's, or a campaign's `--sortie` on what the
/// sorties before it left.
fn flown(args: &Args) -> Result<(Instance, Plan)> {
    let instance = read_instance(&args.instance)?;
    let path = &args.plan;
    let plan_text = read_text(path)?;
    if campaign::is_campaign(&plan_text) {
        let campaign = campaign::Campaign::from_json(&plan_text)
            .with_context(|| format!("campaign {path}"))?;
        let n = campaign.sorties.len();
        let Some(k) = args.sortie else {
            bail!("{path} is a campaign of {n} sorties: pick one with --sortie K (1 to {n})");
        };
        let (left, sortie) = campaign::sortie(&instance, &campaign, k)?;
        Ok((left, sortie.clone()))
    } else {
        if args.sortie.is_some() {
            bail!("--sortie picks a sortie of a campaign, and {path} is a plan");
        }
        let plan = Plan::from_json(&plan_text).with_context(|| format!("plan {path}"))?;
        Ok((instance, plan))
    }
}

/// Writes `files` of `format` to `output`: standard output (`-`) or a file for a one-file
/// format, a directory (made if missing) for a per-UAV one, or into an existing
/// directory under their own names. Says on standard error what went where, and which
/// UAVs have no mission.
pub fn write_files(
    format: &FormatInfo,
    flight: &Flight<'_>,
    files: &[ExportFile],
    output: &str,
) -> Result<()> {
    let idle: Vec<String> = flight
        .routes
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_empty())
        .map(|(u, _)| u.to_string())
        .collect();
    if files.is_empty() {
        bail!(
            "no UAV flies in this plan (every route is empty): there is no {} file to write",
            format.name
        );
    }
    let into_directory = format.per_uav || Path::new(output).is_dir();
    if !into_directory {
        let [file] = files else {
            bail!(
                "{} wrote {} files: give a directory with -o DIR",
                format.name,
                files.len()
            );
        };
        return write_text(output, &file.text);
    }
    if output == "-" {
        bail!(
            "{} writes one file per flying UAV: give a directory with -o DIR",
            format.name
        );
    }
    let dir = Path::new(output);
    if dir.exists() && !dir.is_dir() {
        bail!(
            "{output} is a file, not a directory for the {} files",
            format.name
        );
    }
    std::fs::create_dir_all(dir).with_context(|| format!("making the directory {output}"))?;
    for file in files {
        let path = dir.join(&file.name);
        write_text(&path.to_string_lossy(), &file.text)?;
    }
    let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
    eprintln!(
        "sward: wrote {} {} file{} to {output}: {}",
        files.len(),
        format.name,
        if files.len() == 1 { "" } else { "s" },
        names.join(", ")
    );
    if format.per_uav {
        remove_stale_missions(dir, &names)?;
    }
    if format.per_uav && !idle.is_empty() {
        eprintln!("sward: no mission for UAV {} (no stops)", idle.join(", "));
    }
    Ok(())
}

/// Removes the files of `dir` that an earlier export of the same instance and format
/// left for UAVs that fly no more, so that the folder holds exactly this export's
/// missions of the instance; other files stay.
fn remove_stale_missions(dir: &Path, written: &[&str]) -> Result<()> {
    let listing = std::fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))?;
    let mut removed = Vec::new();
    for entry in listing {
        let entry = entry.with_context(|| format!("listing {}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if entry.path().is_file() && is_stale_mission(&name, written) {
            std::fs::remove_file(entry.path())
                .with_context(|| format!("removing the stale mission {name}"))?;
            removed.push(name);
        }
    }
    if !removed.is_empty() {
        removed.sort();
        eprintln!(
            "sward: removed {} mission file{} of an earlier export of this instance: {}",
            removed.len(),
            if removed.len() == 1 { "" } else { "s" },
            removed.join(", ")
        );
    }
    Ok(())
}

/// Whether `name` is a mission of the same instance and format as `written`
/// (`<stem>-uav<k>.<extension>`, as `per_uav_files` names them) for a UAV that is not
/// among them.
fn is_stale_mission(name: &str, written: &[&str]) -> bool {
    let Some(first) = written.first() else {
        return false;
    };
    let Some((stem, rest)) = first.rsplit_once("-uav") else {
        return false;
    };
    let Some((_, extension)) = rest.split_once('.') else {
        return false;
    };
    let Some(number) = name
        .strip_prefix(stem)
        .and_then(|n| n.strip_prefix("-uav"))
        .and_then(|n| n.strip_suffix(extension))
        .and_then(|n| n.strip_suffix('.'))
    else {
        return false;
    };
    !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit()) && !written.contains(&name)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Another UAV's mission of the same instance and format is stale; this export's own
    /// files, other formats, other instances and other files are not.
    #[test]
    fn only_missions_of_the_same_instance_and_format_are_stale() {
        let written = ["field-uav0.waypoints", "field-uav2.waypoints"];
        for stale in [
            "field-uav1.waypoints",
            "field-uav3.waypoints",
            "field-uav12.waypoints",
        ] {
            assert!(is_stale_mission(stale, &written), "{stale}");
        }
        for kept in [
            "field-uav0.waypoints",
            "field-uav1.plan",
            "field2-uav1.waypoints",
            "other-uav1.waypoints",
            "field-uav.waypoints",
            "field-uavx.waypoints",
            "notes.txt",
        ] {
            assert!(!is_stale_mission(kept, &written), "{kept}");
        }
        assert!(!is_stale_mission("field-uav1.waypoints", &[]));
    }
}
