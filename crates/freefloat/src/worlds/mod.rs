//! Seeded generators of 2D planning problems in five families of worlds (slaloms of walls, bug
//! traps, narrow passages, clutters of mixed obstacles, open fields), for tuning and
//! benchmarking the planners on many problems of a kind instead of on one file.
//!
//! Every world is 100 m × 100 m (world frame, bounds (0, 0)–(100, 100)); a generated problem
//! is a function of its family, its seed and its parameters only (ChaCha8 seeded by the seed),
//! so the same call gives the same obstacles, start and goal on every machine. Each problem is
//! checked before it is returned: start and goal valid, and the goal reachable (by
//! construction in slaloms, bug traps and narrow passages; by the exact shortest path, with
//! circles replaced by circumscribed polygons, i.e. conservatively, in clutters and open
//! fields). [`GeneratedWorld::to_toml`] writes the problem as an ordinary scenario file, so any
//! case is replayed with `freefloat plan FILE`.

mod bug_trap;
mod clutter;
mod narrow_passage;
mod params;
mod shapes;
mod slalom;
mod toml;

pub use params::{FamilyParams, ParamSpec};

use crate::error::{Error, Result};
use crate::geometry::{Bounds, Obstacle, World};
use crate::math::{Point2, Real};
use crate::planning::OptionValue;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Side of every generated world (m).
pub const WORLD_SIZE: Real = 100.0;

/// Goal tolerance (m) of generated problems: the scenario format's default.
pub const GOAL_TOLERANCE: Real = 0.5;

/// A family of generated worlds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Walls across the world, attached alternately to the bottom and the top edge.
    Slalom,
    /// A U-shaped trap with an inward-lipped mouth around the start, the goal behind its back.
    BugTrap,
    /// A thick wall across the world with narrow gaps through it.
    NarrowPassage,
    /// Many mixed obstacles (circles, rectangles, rotated rectangles, polygons) everywhere.
    Clutter,
    /// A few mixed obstacles, start and goal far apart.
    OpenField,
}

impl Family {
    /// Every family, in the order the benchmark reports them.
    pub const ALL: [Family; 5] = [
        Family::Slalom,
        Family::BugTrap,
        Family::NarrowPassage,
        Family::Clutter,
        Family::OpenField,
    ];

    /// The family's name as spelled in the API and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            Family::Slalom => "slalom",
            Family::BugTrap => "bug_trap",
            Family::NarrowPassage => "narrow_passage",
            Family::Clutter => "clutter",
            Family::OpenField => "open_field",
        }
    }

    /// The family called `name`; the error lists the known names.
    pub fn from_name(name: &str) -> Result<Self> {
        Family::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| {
                Error::invalid(
                    "family",
                    format!("{name:?}"),
                    format!("one of {}", family_names().join(", ")),
                )
            })
    }

    /// The family's parameters: key, default, range, and whether it is a count.
    pub fn params(self) -> &'static [ParamSpec] {
        match self {
            Family::Slalom => slalom::PARAMS,
            Family::BugTrap => bug_trap::PARAMS,
            Family::NarrowPassage => narrow_passage::PARAMS,
            Family::Clutter => clutter::CLUTTER_PARAMS,
            Family::OpenField => clutter::OPEN_FIELD_PARAMS,
        }
    }
}

/// The family names.
pub fn family_names() -> Vec<&'static str> {
    Family::ALL.iter().map(|f| f.name()).collect()
}

/// One generated planning problem (m, world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedWorld {
    /// The family.
    pub family: Family,
    /// The seed it was generated from.
    pub seed: u64,
    /// Every parameter's value (defaults filled in), in the family's order.
    pub params: FamilyParams,
    /// The bounds, (0, 0)–(100, 100).
    pub bounds: Bounds,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Start (m).
    pub start: Point2,
    /// Goal (m).
    pub goal: Point2,
    /// Goal tolerance (m).
    pub goal_tolerance: Real,
}

impl GeneratedWorld {
    /// `family_s<seed>`, the scenario's name.
    pub fn name(&self) -> String {
        format!("{}_s{}", self.family.name(), self.seed)
    }

    /// The world (bounds and obstacles).
    pub fn world(&self) -> Result<World> {
        World::new(self.bounds, self.obstacles.clone())
    }

    /// The problem as a scenario file (docs/scenario-format.md).
    pub fn to_toml(&self) -> String {
        toml::scenario_toml(self)
    }
}

/// What a family's generator returns before the common checks.
pub(crate) struct Layout {
    pub obstacles: Vec<Obstacle>,
    pub start: Point2,
    pub goal: Point2,
}

/// Generates the problem of `family` with `seed` and `params` (unknown keys and values out of
/// range are errors naming the key, the value and the range).
pub fn generate(
    family: Family,
    seed: u64,
    params: &[(String, OptionValue)],
) -> Result<GeneratedWorld> {
    let p = FamilyParams::parse(family, params)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let layout = match family {
        Family::Slalom => slalom::generate(&p, &mut rng)?,
        Family::BugTrap => bug_trap::generate(&p, &mut rng)?,
        Family::NarrowPassage => narrow_passage::generate(&p, &mut rng)?,
        Family::Clutter => clutter::generate_clutter(&p, &mut rng)?,
        Family::OpenField => clutter::generate_open_field(&p, &mut rng)?,
    };
    let bounds = Bounds::new(Point2::origin(), Point2::new(WORLD_SIZE, WORLD_SIZE))?;
    let out = GeneratedWorld {
        family,
        seed,
        params: p,
        bounds,
        obstacles: layout.obstacles,
        start: layout.start,
        goal: layout.goal,
        goal_tolerance: GOAL_TOLERANCE,
    };
    // The generators keep start and goal clear by construction; this is the guarantee.
    let world = out.world()?;
    for (name, q) in [("start", out.start), ("goal", out.goal)] {
        if let Some(reason) = crate::planning::StateValidityChecker::invalid_reason(&world, &q) {
            return Err(Error::PlannerBug {
                planner: format!("generate {} seed {seed}", family.name()),
                detail: format!("{name} {reason}"),
            });
        }
    }
    Ok(out)
}
