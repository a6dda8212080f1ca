//! The element kinds a model may declare, and their properties: one table that the checker
//! reads (which properties a kind takes, their dimensions, defaults and physical
//! constraints), that the tests hold against the grammar's keywords and the language
//! reference, and that a new element kind adds itself to (see CONTRIBUTING.md, "Adding an
//! element kind").

use super::model::DEFAULT_REST_SPEED;
use super::scenario::Rule;
use crate::units::Dim;

/// One property of an element kind.
#[derive(Debug, Clone, Copy)]
pub struct Property {
    /// Its name as written: `stiffness`.
    pub name: &'static str,
    /// What it takes.
    pub kind: PropertyKind,
}

/// What a property takes.
#[derive(Debug, Clone, Copy)]
pub enum PropertyKind {
    /// A number of a dimension, over parameters: its default (`None`: required) and the
    /// physical range every parameter vector must keep it in, with the words a violation
    /// names it by (`shelf mass`).
    Number {
        /// Its dimension.
        dim: Dim,
        /// Its default, `None` when it is required.
        default: Option<f64>,
        /// Its physical range.
        rule: Rule,
        /// The words a message names it by.
        words: &'static str,
    },
    /// A number across the normal of a 3-D cargo, of the dimension and range of the number
    /// `of`, whose value it takes by default (a spring's `lateral` stiffness).
    Lateral {
        /// The property it defaults to.
        of: &'static str,
    },
    /// A friction law: `coulomb(mu = ..., presliding = ..., breakaway = ..., damping = ...)`
    /// (docs/physics.md §8); none by default.
    Friction,
    /// One of a few words, the first the default.
    Choice {
        /// What a message calls it: `contact law`.
        what: &'static str,
        /// The words it takes.
        choices: &'static [&'static str],
    },
}

/// An element kind: its keyword and its properties, in the order the checker reads them.
#[derive(Debug, Clone, Copy)]
pub struct ElementKind {
    /// The keyword that declares it: `contact`.
    pub keyword: &'static str,
    /// Its properties.
    pub properties: &'static [Property],
}

impl ElementKind {
    /// The names of its properties.
    pub fn property_names(&self) -> Vec<&'static str> {
        self.properties.iter().map(|p| p.name).collect()
    }

    /// The property `name`.
    pub fn property(&self, name: &str) -> Option<&'static Property> {
        self.properties.iter().find(|p| p.name == name)
    }
}

const fn number(
    name: &'static str,
    dim: Dim,
    default: Option<f64>,
    rule: Rule,
    words: &'static str,
) -> Property {
    Property { name, kind: PropertyKind::Number { dim, default, rule, words } }
}

/// `particle NAME { mass = ... }` (docs/physics.md §2).
pub const PARTICLE: ElementKind = ElementKind {
    keyword: "particle",
    properties: &[number("mass", Dim::MASS, None, Rule::Positive, "mass")],
};

/// `spring A -- B { stiffness = ... }`. Zero is allowed: the paper's first identification
/// stage holds the spring at zero, and a fit must be able to return what a run accepts.
pub const SPRING: ElementKind = ElementKind {
    keyword: "spring",
    properties: &[
        number("stiffness", Dim::STIFFNESS, None, Rule::NonNegative, "stiffness"),
        Property { name: "lateral", kind: PropertyKind::Lateral { of: "stiffness" } },
    ],
};

/// `damper A -- B { damping = ... }`, zero allowed as for a spring.
pub const DAMPER: ElementKind = ElementKind {
    keyword: "damper",
    properties: &[
        number("damping", Dim::DAMPING, None, Rule::NonNegative, "damping"),
        Property { name: "lateral", kind: PropertyKind::Lateral { of: "damping" } },
    ],
};

/// `contact NAME: PARTICLE on shelf|walls|lid { ... }` (docs/physics.md §3, §8).
pub const CONTACT: ElementKind = ElementKind {
    keyword: "contact",
    properties: &[
        number("stiffness", Dim::STIFFNESS, None, Rule::Positive, "stiffness"),
        number("damping", Dim::DAMPING, Some(0.0), Rule::NonNegative, "damping"),
        Property {
            name: "law",
            kind: PropertyKind::Choice {
                what: "contact law",
                choices: &["compression_only", "clipped", "linear"],
            },
        },
        number("shelf_mass", Dim::MASS, Some(0.0), Rule::NonNegative, "shelf mass"),
        number("restitution", Dim::NONE, Some(0.0), Rule::UnitInterval, "restitution"),
        number("rest_speed", Dim::VELOCITY, Some(DEFAULT_REST_SPEED), Rule::NonNegative, "rest speed"),
        Property { name: "friction", kind: PropertyKind::Friction },
    ],
};

/// Every element kind a model body may declare.
pub const ELEMENT_KINDS: [ElementKind; 4] = [PARTICLE, SPRING, DAMPER, CONTACT];

#[cfg(test)]
mod tests {
    use super::*;

    /// The parser resumes after an error at exactly the registry's element keywords and the
    /// model body's own statements (`output`, `let`, `for`).
    #[test]
    fn the_parser_knows_every_element_keyword() {
        let statements = ["output", "let", "for"];
        let mut registered: Vec<&str> = ELEMENT_KINDS.iter().map(|k| k.keyword).chain(statements).collect();
        let mut parser: Vec<&str> = crate::syntax::ELEMENT_KEYWORDS.to_vec();
        registered.sort_unstable();
        parser.sort_unstable();
        assert_eq!(parser, registered);
    }

    /// Every kind's keyword is a keyword of the grammar, and every property is documented in
    /// the language reference.
    #[test]
    fn the_registry_matches_the_grammar_and_the_reference() {
        let grammar = include_str!("../../grammar/stow.pest");
        let reference = include_str!("../../docs/language.md");
        for kind in ELEMENT_KINDS {
            assert!(
                grammar.contains(&format!("\"{}\"", kind.keyword)),
                "`{}` is not in stow.pest",
                kind.keyword
            );
            for p in kind.properties {
                assert!(
                    reference.contains(&format!("`{}`", p.name)),
                    "the property `{}` of `{}` is not in docs/language.md",
                    p.name,
                    kind.keyword
                );
                if let PropertyKind::Choice { choices, .. } = p.kind {
                    for c in choices {
                        assert!(
                            reference.contains(c),
                            "the choice `{c}` of `{}` is not in docs/language.md",
                            p.name
                        );
                    }
                }
            }
        }
    }
}
