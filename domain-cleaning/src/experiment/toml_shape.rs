//! Positional forms refused: serde lets a struct be written as an array of its fields in order
//! (`swarm = [1]`, a surface as `[0.0, 0.0, 4.0, 4.0]`), which silently fills the rest with
//! defaults. A scenario is checked against the shape of a full one first: wherever that shape
//! has a table, the scenario must have a table (and an array of tables holds tables).

use hh_swarm::sim::facade::{Barriers, FacadeSpec, Obstacle, Placement, Rect, Side, SurfaceEdge};
use toml::{Table, Value};

use super::Scenario;

/// Where a scenario writes a table as something else: the dotted key, and what it found.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("scenario: `{key}` must be a table (`[{key}]` or `{{ key = value, ... }}`), not {found}")]
pub struct NotATable {
    pub key: String,
    pub found: &'static str,
}

/// Checks that every table of `scenario`'s shape is a table in `value` too.
pub fn check_tables(value: &Table) -> Result<(), NotATable> {
    let shape = Value::try_from(full_scenario()).expect("a scenario serialises to TOML");
    match shape {
        Value::Table(shape) => walk_table(value, &shape, ""),
        _ => Ok(()),
    }
}

/// A scenario with every optional table present, so that its TOML form shows them all.
fn full_scenario() -> Scenario {
    let surface = Rect::new(0.0, 0.0, 1.0, 1.0);
    Scenario {
        facade: Some(FacadeSpec {
            width_m: 1.0,
            height_m: 1.0,
            surfaces: vec![surface],
            obstacles: vec![Obstacle::Disk {
                x: 0.5,
                y: 0.5,
                radius_m: 0.1,
            }],
            barrier_thickness_m: 0.2,
            barriers: Barriers {
                edges: vec![SurfaceEdge {
                    surface: 0,
                    edge: Side::Left,
                }],
                ..Barriers::default()
            },
        }),
        placement: Some(Placement::OnSurface(0)),
        ..Scenario::default()
    }
}

fn walk_table(value: &Table, shape: &Table, prefix: &str) -> Result<(), NotATable> {
    for (key, v) in value {
        if let Some(s) = shape.get(key) {
            let path = if prefix.is_empty() {
                key.clone()
            } else {
                format!("{prefix}.{key}")
            };
            walk(v, s, &path)?;
        }
    }
    Ok(())
}

fn walk(value: &Value, shape: &Value, path: &str) -> Result<(), NotATable> {
    match (value, shape) {
        (Value::Table(v), Value::Table(s)) => walk_table(v, s, path),
        (Value::Array(_), Value::Table(_)) => Err(NotATable {
            key: path.to_owned(),
            found: "an array",
        }),
        (Value::Array(items), Value::Array(s)) => match s.first() {
            Some(element @ Value::Table(_)) => items
                .iter()
                .enumerate()
                .try_for_each(|(i, item)| walk(item, element, &format!("{path}[{i}]"))),
            _ => Ok(()),
        },
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<(), NotATable> {
        check_tables(&text.parse::<Table>().unwrap())
    }

    #[test]
    fn a_table_written_as_an_array_is_named() {
        assert_eq!(check("swarm = [1]").unwrap_err().key, "swarm",);
        assert_eq!(
            check("[swarm]\nsim = [0.032]").unwrap_err().key,
            "swarm.sim"
        );
        let err = check(
            "[facade]\nwidth_m = 4.0\nheight_m = 4.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 4.0, y_max = 4.0 }, [0.0, 0.0, 4.0, 4.0]]",
        )
        .unwrap_err();
        assert_eq!(err.key, "facade.surfaces[1]");
        assert!(err.to_string().contains("not an array"), "{err}");
    }

    #[test]
    fn arrays_of_values_and_tuples_stay_arrays() {
        check(
            "map_iterations = [1]\n[swarm]\nrepository = [\"sweeping\"]\n[swarm.behaviours.exploring]\nheading_interval_s = [1.0, 2.0]",
        )
        .unwrap();
    }
}
