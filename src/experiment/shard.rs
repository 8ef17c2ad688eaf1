//! Shards (LANGUAGE L4.4 `--shard I/N`): a deterministic 1/N of an experiment's units.
//!
//! Shard `I` of `N` takes the units whose position in the plan's unit order is `I − 1`
//! modulo `N`. The assignment depends on the plan alone (the scenario file and the command
//! line), so any machine computes the same split, and dealing units round-robin spreads
//! expensive points over all shards. Results never depend on the split: every unit is run
//! with its own seed, and merging sorts rows by unit.

use std::fmt;
use std::str::FromStr;

use super::plan::{Plan, Unit};

/// The most shards an experiment may be split into.
pub(crate) const MAX_SHARDS: u32 = 100_000;

/// `I/N`: shard `index` (from 1) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl Shard {
    /// The whole experiment as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// This shard's units, in plan order, made as they are asked for (issue 12: a list of
    /// every unit of `runs 4000000000` aborted).
    pub fn units(self, plan: &Plan) -> impl Iterator<Item = Unit> + '_ {
        plan.units()
            .skip((self.index - 1) as usize)
            .step_by(self.count as usize)
    }

    /// How many units this shard has.
    pub(crate) fn unit_count(self, plan: &Plan) -> u64 {
        let (total, skip) = (plan.unit_count(), (self.index - 1) as u64);
        if total <= skip {
            0
        } else {
            (total - skip).div_ceil(self.count as u64)
        }
    }

    /// Whether `unit` is one of this shard's.
    pub fn contains(self, plan: &Plan, unit: Unit) -> bool {
        plan.position(unit)
            .is_some_and(|k| k % self.count as u64 == (self.index - 1) as u64)
    }

    /// A file-name-safe name, `I-of-N`.
    pub fn file_stem(self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// Parses `I/N` with `1 ≤ I ≤ N ≤ MAX_SHARDS`.
    fn from_str(s: &str) -> Result<Shard, String> {
        let help = "write `--shard I/N` with 1 ≤ I ≤ N, e.g. `--shard 2/4` for the second of four";
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}` is not a shard: {help}"))?;
        let number = |t: &str| {
            t.trim()
                .parse::<u32>()
                .map_err(|_| format!("`{s}` is not a shard (`{t}` is not a whole number): {help}"))
        };
        let (index, count) = (number(i)?, number(n)?);
        if count == 0 {
            return Err(format!("`{s}`: there must be at least one shard: {help}"));
        }
        if count > MAX_SHARDS {
            return Err(format!("`{s}`: at most {MAX_SHARDS} shards"));
        }
        if index == 0 || index > count {
            return Err(format!(
                "`{s}`: shard {index} does not exist among {count}: {help}"
            ));
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostic::SourceFile;

    #[test]
    fn shard_syntax_is_checked() {
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
        for bad in ["0/0", "3/2", "0/3", "1", "a/b", "1/0", "-1/2", "1/100001"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert!("3/2"
            .parse::<Shard>()
            .unwrap_err()
            .contains("does not exist"));
    }

    #[test]
    fn shards_partition_the_units() {
        let checked = crate::lang::check_source(
            SourceFile::new(
                "t.hgs",
                r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }
                   experiment { runs 5 vary gatherers.coordination over [0, 0.5, 1] }"#,
            ),
            std::path::Path::new("."),
        );
        let plan = Plan::new(&checked.scenario.unwrap(), None).unwrap();
        let all: Vec<Unit> = plan.units().collect();
        for n in 1..=7 {
            let mut seen: Vec<Unit> = (1..=n)
                .flat_map(|i| Shard { index: i, count: n }.units(&plan))
                .collect();
            for i in 1..=n {
                let shard = Shard { index: i, count: n };
                assert_eq!(shard.units(&plan).count() as u64, shard.unit_count(&plan));
                for u in &all {
                    assert_eq!(
                        shard.contains(&plan, *u),
                        shard.units(&plan).any(|v| v == *u)
                    );
                }
            }
            seen.sort();
            assert_eq!(seen, all, "{n} shards cover every unit exactly once");
        }
        let first = Shard { index: 1, count: 4 }.units(&plan).count();
        assert_eq!(first, 4, "15 units over 4 shards: 4, 4, 4, 3");
        assert_eq!(Shard { index: 4, count: 4 }.unit_count(&plan), 3);
        assert_eq!(
            Shard {
                index: 7,
                count: 20
            }
            .unit_count(&plan),
            1
        );
        assert_eq!(
            Shard {
                index: 16,
                count: 20
            }
            .unit_count(&plan),
            0
        );
    }
}
