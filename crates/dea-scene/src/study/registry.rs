//! The registry of study kinds: one line a kind (its type, its name in a scene, its module and
//! its outcome) makes the kind readable from a scene ([`StudyKind`](super::StudyKind)), its
//! results one variant of [`Outcome`](super::Outcome), and routes planning, running, tables,
//! charts and summaries to its `Kind` implementation. The list itself is in the module above.

/// Builds, from `Type "name" module Outcome;` lines: the modules, `StudyKind` (tagged by
/// `kind`), the planned `Work`, `Outcome` and their dispatch to each kind's `Kind`.
macro_rules! registry {
    ($($kind:ident $name:literal $module:ident $outcome:ident;)*) => {
        $(pub mod $module;)*
        $(pub use $module::$outcome;)*

        /// The kinds of study, each with its keys (see the module docs).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "kind")]
        pub enum StudyKind {
            $(
                #[doc = concat!("`", $name, "`.")]
                #[serde(rename = $name)]
                $kind($module::$kind),
            )*
        }

        impl StudyKind {
            /// The kind's name, as a scene writes it.
            #[must_use]
            pub fn name(&self) -> &'static str {
                match self {
                    $(Self::$kind(_) => $name,)*
                }
            }

            /// The kind's plan for `scene`.
            pub(crate) fn plan(&self, scene: &crate::scene::Scene) -> Result<Work, SceneError> {
                Ok(match self {
                    $(Self::$kind(k) => {
                        shaped::<$module::$kind>($name, scene)?;
                        Work::$kind(Kind::plan(k, scene)?)
                    })*
                })
            }
        }

        /// A study kind's plan.
        #[derive(Debug, Clone)]
        pub(crate) enum Work {
            $($kind(<$module::$kind as Kind>::Plan),)*
        }

        impl Work {
            pub(crate) fn size(&self) -> usize {
                match self {
                    $(Self::$kind(p) => <$module::$kind as Kind>::size(p),)*
                }
            }

            pub(crate) fn run(&self, tick: Tick<'_>) -> crate::answer::Answer<Outcome> {
                Ok(match self {
                    $(Self::$kind(p) => Outcome::$kind(<$module::$kind as Kind>::run(p, tick)?),)*
                })
            }
        }

        /// What a study found, by kind.
        #[derive(Debug, Clone)]
        pub enum Outcome {
            $(
                #[doc = concat!("`", $name, "`.")]
                $kind($module::$outcome),
            )*
        }

        impl Outcome {
            /// The kind's name, as a scene writes it.
            #[must_use]
            pub fn kind(&self) -> &'static str {
                match self {
                    $(Self::$kind(_) => $name,)*
                }
            }

            /// The CSV tables, the first named `name`.
            #[must_use]
            pub fn tables(&self, name: &str) -> Vec<crate::tables::Table> {
                match self {
                    $(Self::$kind(o) => <$module::$kind as Kind>::tables(o, name),)*
                }
            }

            /// The SVG charts, named after `name`; a chart that cannot be drawn is an error
            /// naming it.
            pub fn charts(
                &self,
                name: &str,
            ) -> Result<Vec<crate::charts::Chart>, crate::charts::ChartError> {
                let mut charts = crate::charts::Charts::new(name);
                match self {
                    $(Self::$kind(o) => <$module::$kind as Kind>::charts(o, &mut charts)?,)*
                }
                Ok(charts.into_charts())
            }

            /// The key numbers, for `summary.json`, with the kind's name as `kind`.
            #[must_use]
            pub fn summary(&self) -> serde_json::Value {
                let mut v = match self {
                    $(Self::$kind(o) => <$module::$kind as Kind>::summary(o),)*
                };
                v["kind"] = serde_json::json!(self.kind());
                v
            }
        }
    };
}

pub(super) use registry;

/// Refuses a scene whose film shape the kind `K` (`name`) does not answer for, naming
/// `actuator.shape`.
pub(super) fn shaped<K: super::Kind>(
    name: &str,
    scene: &crate::scene::Scene,
) -> Result<(), crate::SceneError> {
    let shape = scene.shape();
    if K::SHAPES.contains(&shape) {
        return Ok(());
    }
    let answered: Vec<String> = K::SHAPES
        .iter()
        .map(|s| format!("{:?}", s.name()))
        .collect();
    Err(crate::SceneError::invalid(
        "actuator.shape",
        format!("{:?}", shape.name()),
        format!(
            "{} for a {name} study ({})",
            answered.join(" or "),
            crate::scene::MEMBRANE_ANSWERS
        ),
    ))
}
