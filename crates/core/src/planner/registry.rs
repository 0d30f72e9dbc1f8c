//! The planner registry: every planner is a [`Planner`] (defined in `api`, below the
//! planners and this list), one value that says what it is ([`PlannerInfo`]) and plans;
//! a [`Registry`] lists them by name. The core registers its own ([`Registry::core`]);
//! `sward-policy` adds the learned ones. The command line, the benchmark, the page and its
//! worker list and run planners only through a registry, so adding a planner is one file
//! and one registration.

use super::api::{Planner, PlannerInfo};
use super::context::{PlanContext, PlanError, Solution};
use crate::problem::Problem;

/// The planners a program knows, in the order it lists them.
#[derive(Clone, Default)]
pub struct Registry {
    planners: Vec<&'static dyn Planner>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl Registry {
    /// The core's planners: `greedy`, `chapbilm`, `kc`, `kc+ls`, `sisr`, `best`.
    pub fn core() -> Self {
        Registry::default()
            .with(&super::greedy::Greedy)
            .with(&super::chapbilm::ChapbilmPlanner)
            .with(&super::kc::Kc)
            .with(&super::kc_ls::KcLs)
            .with(&super::sisr::Sisr)
            .with(&super::best::Best)
    }

    /// This registry and `planner` after it; a planner of a name already registered
    /// replaces the earlier one in its place.
    pub fn with(mut self, planner: &'static dyn Planner) -> Self {
        let name = planner.info().name;
        match self.planners.iter().position(|p| p.info().name == name) {
            Some(i) => self.planners[i] = planner,
            None => self.planners.push(planner),
        }
        self
    }

    /// The planners in order.
    pub fn iter(&self) -> impl Iterator<Item = &'static dyn Planner> + '_ {
        self.planners.iter().copied()
    }

    /// What each planner is, in order.
    pub fn infos(&self) -> impl Iterator<Item = &'static PlannerInfo> + '_ {
        self.planners.iter().map(|p| p.info())
    }

    /// The names in order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.infos().map(|i| i.name)
    }

    /// The names, comma-separated, for messages.
    pub fn names_line(&self) -> String {
        self.names().collect::<Vec<_>>().join(", ")
    }

    /// The planner called `name`, or the error naming the known ones.
    pub fn get(&self, name: &str) -> Result<&'static dyn Planner, PlanError> {
        self.iter()
            .find(|p| p.info().name == name)
            .ok_or_else(|| PlanError::UnknownPlanner {
                name: name.to_string(),
                known: self.names_line(),
            })
    }

    /// Runs the planner called `name`.
    pub fn solve(
        &self,
        name: &str,
        problem: &Problem,
        ctx: &PlanContext<'_>,
    ) -> Result<Solution, PlanError> {
        self.get(name)?.solve(problem, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_core_registers_its_six_planners_once_each() {
        let names: Vec<_> = Registry::core().names().collect();
        assert_eq!(names, ["greedy", "chapbilm", "kc", "kc+ls", "sisr", "best"]);
        assert!(Registry::core().infos().all(|i| !i.needs_model));
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let err = Registry::core().get("kcls").err().map(|e| e.to_string());
        assert_eq!(
            err.as_deref(),
            Some("unknown planner \"kcls\"; known: greedy, chapbilm, kc, kc+ls, sisr, best")
        );
    }

    #[test]
    fn registering_a_name_again_replaces_it_in_place() {
        let registry = Registry::core().with(&super::super::greedy::Greedy);
        assert_eq!(registry.names().count(), 6);
        assert_eq!(registry.names().next(), Some("greedy"));
    }
}
