use hh_swarm::run::{SwarmConfig, check_robot_count};
use hh_swarm::sim::controller::Pose;
use hh_swarm::sim::derive_seed;
use hh_swarm::sim::facade::{
    Facade, FacadeSpec, Layout, Placement, place_on_largest_with_room, place_robots,
};
use serde::{Deserialize, Serialize};

use super::{RunError, toml_shape};
use crate::CleaningParams;

/// The seed stream for the start placement (robots use 1..=N, the radio 0).
const PLACEMENT_STREAM: u64 = u64::MAX - 1;
/// Free space kept between robots placed at the start, edge to edge, metres.
const START_CLEARANCE_M: f64 = 0.1;

/// Everything one cleaning run is made of, as plain data: the facade (one of the paper's
/// layouts, generated from the seed, or a custom one), the robots, the swarm's and the dirt's
/// parameters. A TOML scenario file is this struct; every field is optional, and an unknown
/// key, a table written as an array or a number out of its range is an error naming it
/// ([`Scenario::from_toml_str`], [`Scenario::prepare`]).
///
/// ```toml
/// layout = "gaps"        # flat | obstacles | gaps | gaps-obstacles; or a [facade] table instead
/// robots = 10
/// seed = 1               # also the simulation's seed (swarm.sim.seed is set from it)
/// map_iterations = [5, 25, 50]
///
/// [swarm]
/// iterations = 50
/// interval_s = 40.0
/// learning = true
/// repository = ["sweeping", "bridging", "exploring", "circling", "flocking"]  # or a subset
/// agent.selector = { kind = "roulette" }
/// agent.learning = { theta = 0.29, gamma = 0.9 }
/// vote = { delta = 0.5 }
///
/// [cleaning]
/// swath_width_m = 0.149
/// removal_fraction = 0.149
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// A generated layout of the paper (Fig. 5). With neither this nor `facade`: `flat`.
    pub layout: Option<Layout>,
    /// A custom facade (surfaces, obstacles), instead of `layout`.
    pub facade: Option<FacadeSpec>,
    /// Number of robots (≥ 1; the paper does not give its count, ours defaults to 10).
    pub robots: usize,
    /// Seed of the run: facade generation, start placement, robots, radio.
    pub seed: u64,
    /// Where robots start (default: all on the largest surface with room for them, as in
    /// Sect. 5).
    pub placement: Option<Placement>,
    pub swarm: SwarmConfig,
    pub cleaning: CleaningParams,
    /// Iterations after which the cleaning map is kept (Fig. 5: 5, 25 and 50).
    pub map_iterations: Vec<u32>,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            layout: None,
            facade: None,
            robots: 10,
            seed: 0,
            placement: None,
            swarm: SwarmConfig::default(),
            cleaning: CleaningParams::default(),
            map_iterations: vec![5, 25, 50],
        }
    }
}

impl Scenario {
    /// The paper's setting on `layout` with `robots` robots and `seed`.
    pub fn paper(layout: Layout, robots: usize, seed: u64) -> Self {
        Self {
            layout: Some(layout),
            robots,
            seed,
            ..Self::default()
        }
    }

    /// Parses a TOML scenario; unknown keys, tables written as arrays and bad values are errors
    /// naming the key (and for an unknown key its table and the valid keys).
    pub fn from_toml_str(text: &str) -> Result<Self, RunError> {
        if let Ok(table) = text.parse::<toml::Table>() {
            toml_shape::check_tables(&table)?;
        }
        toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start).min(text.len());
            let before = &text[..offset];
            let line_start = before.rfind('\n').map_or(0, |i| i + 1);
            RunError::Toml {
                source_line: excerpt(text[line_start..].lines().next().unwrap_or("").trim()),
                line: before.matches('\n').count() + 1,
                column: before.chars().count() - before[..line_start].chars().count() + 1,
                table: enclosing_table(before),
                message: shorten_quoted(&e.message().replace('\n', " ")),
            }
        })
    }

    /// The layout's name for reports (`custom` for a custom facade).
    pub fn layout_name(&self) -> String {
        match (&self.facade, self.layout) {
            (Some(_), _) => "custom".to_owned(),
            (None, layout) => layout.unwrap_or(Layout::Flat).to_string(),
        }
    }

    /// Checks every field that can be checked without building the facade: the robot count
    /// (1 to [`hh_swarm::run::MAX_ROBOTS`]), the dirt's and the swarm's parameters.
    pub fn validate(&self) -> Result<(), RunError> {
        check_robot_count(self.robots)?;
        if self.layout.is_some() && self.facade.is_some() {
            return Err(RunError::FacadeChoice("both"));
        }
        self.cleaning.validate()?;
        self.swarm.validate()?;
        Ok(())
    }

    /// The facade: the custom one, validated, or the layout generated from the seed; every
    /// surface must be at least a robot across, and the dirt grid over it within bounds.
    pub fn build_facade(&self) -> Result<Facade, RunError> {
        self.validate()?;
        let facade = match &self.facade {
            Some(spec) => Facade::from_spec(spec.clone())?,
            None => self.layout.unwrap_or(Layout::Flat).generate(self.seed)?,
        };
        facade.check_fits(self.swarm.robot.radius_m)?;
        let bounds = facade.bounds();
        self.cleaning
            .check_grid(bounds.width_m(), bounds.height_m())?;
        Ok(facade)
    }

    /// The whole set-up of the run, checked: the facade ([`Self::build_facade`]) and the robots'
    /// start poses on it (by default all on the largest surface with room for them, as in
    /// Sect. 5). Everything a run can refuse is refused here, before anything runs.
    pub fn prepare(&self) -> Result<(Facade, Vec<Pose>), RunError> {
        let facade = self.build_facade()?;
        let (radius_m, seed) = (
            self.swarm.robot.radius_m,
            derive_seed(self.seed, PLACEMENT_STREAM),
        );
        let starts = match self.placement {
            Some(placement) => place_robots(
                &facade,
                self.robots,
                radius_m,
                START_CLEARANCE_M,
                placement,
                seed,
            )?,
            None => {
                place_on_largest_with_room(&facade, self.robots, radius_m, START_CLEARANCE_M, seed)?
            }
        };
        Ok((facade, starts))
    }

    /// The swarm configuration with the scenario's seed.
    pub fn swarm_config(&self) -> SwarmConfig {
        let mut config = self.swarm.clone();
        config.sim.seed = self.seed;
        config
    }
}

/// The longest excerpt of a scenario line an error quotes, in characters.
const EXCERPT_CHARS: usize = 60;

/// `line`, cut to [`EXCERPT_CHARS`] characters with `…`.
fn excerpt(line: &str) -> String {
    match line.char_indices().nth(EXCERPT_CHARS) {
        Some((cut, _)) => format!("{}…", &line[..cut]),
        None => line.to_owned(),
    }
}

/// `message` with every `quoted` part (an echo of the input) cut to [`EXCERPT_CHARS`].
fn shorten_quoted(message: &str) -> String {
    message
        .split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                excerpt(part)
            } else {
                part.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("`")
}

/// The table the text before an error is in: ` in [swarm.sim]` after the last table header,
/// empty at the top level.
fn enclosing_table(before: &str) -> String {
    before
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .and_then(|l| {
            let name = l.trim_start_matches('[');
            name.find(']')
                .map(|end| format!(" in [{}]", excerpt(name[..end].trim())))
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_file_sets_what_it_names_and_defaults_the_rest() {
        let s = Scenario::from_toml_str("layout = \"gaps\"\nrobots = 4\n[swarm]\niterations = 3\n")
            .unwrap();
        assert_eq!(
            (s.layout, s.robots, s.swarm.iterations),
            (Some(Layout::Gaps), 4, 3)
        );
        assert_eq!(s.swarm.interval_s, 40.0);
        assert_eq!(s.layout_name(), "gaps");
    }

    #[test]
    fn unknown_keys_and_bad_values_are_named() {
        let err = Scenario::from_toml_str("robts = 4")
            .unwrap_err()
            .to_string();
        assert!(err.contains("robts"), "{err}");
        let err = Scenario::from_toml_str("[swarm.sim.radio]\nloss_probabilty = 0.5\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("`loss_probabilty`")
                && err.contains("in [swarm.sim.radio]")
                && err.contains("`loss_probability`"),
            "{err}"
        );
        let long = format!("layout = \"{}\"", "x".repeat(20_000));
        let err = Scenario::from_toml_str(&long).unwrap_err().to_string();
        assert!(err.len() < 20_000, "{}", err.len());
        let err = Scenario::from_toml_str("layout = \"moon\"")
            .unwrap_err()
            .to_string();
        assert!(err.contains("moon"), "{err}");
        let s = Scenario {
            robots: 0,
            ..Scenario::default()
        };
        assert!(s.validate().unwrap_err().to_string().contains("robots"));
        let err = Scenario::from_toml_str(
            "[facade]\nwidth_m = 4.0\nheight_m = 4.0\nsurfaces = [{ x_min = 0.0, y_min = 0.0, x_max = 2.0, y_max = 4.0 }, { x_min = 2.5, y_min = 0.0, x_max = 3.0, y_max = 4.0 }]\n",
        )
        .unwrap()
        .build_facade()
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("surfaces[1]") && err.contains("narrower"),
            "{err}"
        );
        let err = Scenario::from_toml_str(
            "[facade]\nwidth_m = 4.0\nheight_m = 4.0\nsurfaces = []\nbarriers = { tops = true }\n",
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("tops"), "{err}");
        let mut s = Scenario::default();
        s.cleaning.removal_fraction = f64::NAN;
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("removal_fraction")
        );
    }
}
