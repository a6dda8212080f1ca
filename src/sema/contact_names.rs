//! The names of contacts: a plain `contact floor: ...`, or an element of a contact array,
//! `contact floor[i]: ...`, which a `for` loop declares once per iteration as `floor[0]`,
//! `floor[1]`, ... (docs/language.md, `contact` and `for`).
//!
//! A contact array is not declared on its own: its first element makes it, in the model's
//! outermost scope, so that it outlives the loop that fills it (`output f = floor[2].force`
//! after the loop). Its elements may come in any order and need not be contiguous; each index
//! is a whole constant, not negative, given once. Names are looked up through hash maps, so a
//! loop of many contacts is checked in linear time. This module checks names only: the
//! contact's properties are `Checker::contact`'s.

use std::collections::{BTreeMap, HashMap};

use super::Checker;
use super::eval::Scope;
use super::value::{Ref, Value};
use crate::diag::{Problem, Span, suggest};
use crate::syntax::ast;

/// Every contact name of every cargo, and the contact arrays.
#[derive(Debug, Default)]
pub(super) struct ContactNames {
    /// `(cargo, full name)` → the contact's index in its cargo: `floor`, `floor[2]`.
    contacts: HashMap<(usize, String), usize>,
    /// The contact arrays, indexed by [`Ref::ContactArray`]'s `array`.
    arrays: Vec<ContactArray>,
    /// `(cargo, array name)` → the array's index in `arrays`.
    array_ids: HashMap<(usize, String), usize>,
}

/// One contact array of a cargo.
#[derive(Debug)]
struct ContactArray {
    name: String,
    /// Element index → the contact's index in its cargo.
    elements: BTreeMap<i64, usize>,
}

/// The name a contact declaration makes, once its index is known.
pub(super) struct ContactName {
    /// `floor` or `floor[2]`.
    pub full: String,
    /// The element index, for an element of a contact array.
    index: Option<i64>,
}

impl ContactName {
    /// Whether it is a plain name, not an element of a contact array.
    pub fn is_plain(&self) -> bool {
        self.index.is_none()
    }
}

impl ContactNames {
    /// Forgets the names of cargos `c` and after, when they are dropped (a model checked on
    /// its own is a cargo only while it is checked), so that the next cargo at `c` starts
    /// with none. The arrays themselves stay, unreachable.
    pub fn forget_cargos_from(&mut self, c: usize) {
        self.contacts.retain(|(cargo, _), _| *cargo < c);
        self.array_ids.retain(|(cargo, _), _| *cargo < c);
    }

    /// The contact array `name` of cargo `c`, if it has one.
    pub fn array(&self, c: usize, name: &str) -> Option<Ref> {
        let array = *self.array_ids.get(&(c, name.to_string()))?;
        Some(Ref::ContactArray { cargo: c, array })
    }
}

impl Checker<'_> {
    /// The name `contact NAME: ...` or `contact NAME[index]: ...` declares in cargo `c`, or
    /// `None`, reported: a plain name in a `for` loop (each iteration would declare it
    /// again), an index that is not a whole constant or is negative, a name given twice.
    pub(super) fn contact_name(
        &mut self,
        c: usize,
        scope: &Scope,
        name: &ast::Ident,
        index: Option<&ast::Expr>,
        in_loop: bool,
    ) -> Option<ContactName> {
        let declared = match index {
            None if in_loop => {
                self.report(Problem::ContactInLoop { name: name.name.clone() }, name.span);
                return None;
            }
            None => ContactName { full: name.name.clone(), index: None },
            Some(index) => {
                let value = self.eval(scope, index);
                let i = self.const_integer(&value, index.span, "the index of a contact")?;
                if i < 0 {
                    let problem =
                        Problem::Negative { what: "the index of a contact".into(), value: i.to_string() };
                    self.report(problem, index.span);
                    return None;
                }
                // The array's name must be free, or be this cargo's contact array already (or
                // stand for it after an error, reported).
                let taken = match scope.get(&name.name) {
                    None | Some(Value::Error) => false,
                    Some(Value::Ref(Ref::ContactArray { cargo, .. })) => *cargo != c,
                    Some(_) => true,
                };
                if taken {
                    self.report(Problem::Duplicate { kind: "name", name: name.name.clone() }, name.span);
                    return None;
                }
                ContactName { full: format!("{}[{i}]", name.name), index: Some(i) }
            }
        };
        if self.contact_names.contacts.contains_key(&(c, declared.full.clone())) {
            self.report(Problem::Duplicate { kind: "contact", name: declared.full }, name.span);
            return None;
        }
        Some(declared)
    }

    /// Binds the contact `contact` of cargo `c`, declared as `declared`: a plain name in the
    /// current scope, an array element in its array (made, and bound in the model's outermost
    /// scope, by its first element).
    pub(super) fn bind_contact(
        &mut self,
        c: usize,
        scope: &mut Scope,
        name: &ast::Ident,
        declared: ContactName,
        contact: usize,
    ) {
        self.contact_names.contacts.insert((c, declared.full), contact);
        let Some(i) = declared.index else {
            if scope.bind(&name.name, Value::Ref(Ref::Contact { cargo: c, index: contact })) {
                self.current_scope_names.push(name.name.clone());
            } else {
                self.report(Problem::Duplicate { kind: "name", name: name.name.clone() }, name.span);
            }
            return;
        };
        let names = &mut self.contact_names;
        let array = match names.array_ids.get(&(c, name.name.clone())) {
            Some(&array) => array,
            None => {
                let array = names.arrays.len();
                names.arrays.push(ContactArray { name: name.name.clone(), elements: BTreeMap::new() });
                names.array_ids.insert((c, name.name.clone()), array);
                scope.bind_outermost(&name.name, Value::Ref(Ref::ContactArray { cargo: c, array }));
                // First, so that the end of a loop iteration does not take it out again.
                self.current_scope_names.insert(0, name.name.clone());
                array
            }
        };
        self.contact_names.arrays[array].elements.insert(i, contact);
    }

    /// A contact array where a contact is needed (`floor.force`): reported.
    pub(super) fn contact_array_unindexed(&mut self, array: usize, span: Span) -> Value {
        let name = self.contact_names.arrays[array].name.clone();
        let problem = Problem::WrongKind {
            name,
            expected: "a contact (index it with `[i]`)",
            found: "a contact array",
        };
        self.report(problem, span);
        Value::Error
    }

    /// Element `i` of a contact array (`floor[2]`), or `None`, reported: an index outside an
    /// array of elements `0..n` is E0310, a gap in an array with gaps an unknown name.
    pub(super) fn contact_array_element(
        &mut self,
        cargo: usize,
        array: usize,
        i: i64,
        span: Span,
    ) -> Option<Ref> {
        let ContactArray { name, elements } = &self.contact_names.arrays[array];
        if let Some(&index) = elements.get(&i) {
            return Some(Ref::Contact { cargo, index });
        }
        let len = elements.len();
        let contiguous = elements.keys().next_back().is_none_or(|&last| last + 1 == len as i64);
        let problem = if contiguous {
            Problem::IndexOutOfRange { name: name.clone(), index: i, len }
        } else {
            let declared: Vec<String> = elements.keys().map(|k| format!("{name}[{k}]")).collect();
            let element = format!("{name}[{i}]");
            let suggestion = suggest(&element, declared.iter().map(String::as_str));
            Problem::UnknownName { name: element, suggestion }
        };
        self.report(problem, span);
        None
    }
}
