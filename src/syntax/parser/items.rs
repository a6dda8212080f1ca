//! Building items, model elements and property blocks from their pest pairs.
//!
//! One method per grammar rule of the item level; values inside them are built by
//! `expr.rs`. A pair missing where the grammar guarantees one gives no item rather than a
//! panic.

use pest::iterators::Pair;

use super::{Cx, Rule};
use crate::diag::Span;
use crate::syntax::ast::*;

impl Cx<'_, '_> {
    pub(super) fn item(&mut self, pair: Pair<'_, Rule>) -> Option<Item> {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let kind = match rule {
            Rule::use_item => {
                let path = inner.next()?.into_inner().map(|p| self.ident(p)).collect();
                ItemKind::Use { path }
            }
            Rule::param_item => {
                let name = self.ident(inner.next()?);
                let value = self.value(inner.next()?);
                ItemKind::Param { name, value }
            }
            Rule::model_item => {
                let name = self.ident(inner.next()?);
                let mut params = Vec::new();
                let mut body = Vec::new();
                for p in inner {
                    match p.as_rule() {
                        Rule::param_list => params = self.params(p),
                        Rule::model_body => body = self.elements(p),
                        _ => {}
                    }
                }
                ItemKind::Model(Model { name, params, body })
            }
            Rule::material_item => {
                let name = self.ident(inner.next()?);
                let mut params = Vec::new();
                let mut body = Block::default();
                for p in inner {
                    match p.as_rule() {
                        Rule::param_list => params = self.params(p),
                        Rule::block => body = self.block(p),
                        _ => {}
                    }
                }
                ItemKind::Material(Material { name, params, body })
            }
            Rule::vehicle_item => {
                let name = self.ident(inner.next()?);
                let body = self.block(inner.next()?);
                ItemKind::Vehicle { name, body }
            }
            Rule::mount_item => {
                let name = self.ident(inner.next()?);
                let vehicle = self.ident(inner.next()?);
                let body = self.block(inner.next()?);
                ItemKind::Mount { name, vehicle, body }
            }
            Rule::cargo_item => {
                let name = self.ident(inner.next()?);
                let model_pair = inner.next()?;
                let (model, args) = match model_pair.as_rule() {
                    Rule::call => self.call_parts(model_pair),
                    _ => (self.ident(model_pair.into_inner().next()?), Vec::new()),
                };
                let mount = self.ident(inner.next()?);
                let body = match inner.next() {
                    Some(b) => self.block(b),
                    None => Block { span: Span { start: span.end, ..span }, ..Block::default() },
                };
                ItemKind::Cargo { name, model, args, mount, body }
            }
            Rule::output_item => {
                let name = self.ident(inner.next()?);
                let value = self.expr(inner.next()?);
                ItemKind::Output { name, value }
            }
            Rule::simulate_item => ItemKind::Simulate { body: self.block(inner.next()?) },
            Rule::fatigue_item => {
                let name = self.ident(inner.next()?);
                let body = self.block(inner.next()?);
                ItemKind::Fatigue { name, body }
            }
            _ => return None,
        };
        Some(Item { docs: self.docs(span), kind, span })
    }

    fn params(&mut self, pair: Pair<'_, Rule>) -> Vec<ParamDecl> {
        pair.into_inner()
            .filter_map(|decl| {
                let mut inner = decl.into_inner();
                let name = self.ident(inner.next()?);
                let default = inner.next().map(|v| self.value(v));
                Some(ParamDecl { name, default })
            })
            .collect()
    }

    fn elements(&mut self, pair: Pair<'_, Rule>) -> Vec<Element> {
        pair.into_inner().filter_map(|el| self.element(el)).collect()
    }

    fn element(&mut self, pair: Pair<'_, Rule>) -> Option<Element> {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let empty_block = Block { span, ..Block::default() };
        let kind = match rule {
            Rule::particle_el => {
                let name = self.ident(inner.next()?);
                let mut len = None;
                let mut body = empty_block;
                for p in inner {
                    match p.as_rule() {
                        Rule::array_len => len = Some(self.expr(p.into_inner().next()?)),
                        Rule::block => body = self.block(p),
                        _ => {}
                    }
                }
                ElementKind::Particle { name, len, body }
            }
            Rule::spring_el | Rule::damper_el => {
                let a = self.endpoint(inner.next()?)?;
                let b = self.endpoint(inner.next()?)?;
                let body = inner.next().map_or(empty_block, |p| self.block(p));
                if rule == Rule::spring_el {
                    ElementKind::Spring { a, b, body }
                } else {
                    ElementKind::Damper { a, b, body }
                }
            }
            Rule::contact_el => {
                let name = self.ident(inner.next()?);
                let mut next = inner.next()?;
                let mut index = None;
                if next.as_rule() == Rule::expr {
                    index = Some(self.expr(next));
                    next = inner.next()?;
                }
                let particle = self.endpoint(next)?;
                let surface = self.ident(inner.next()?);
                let body = inner.find(|p| p.as_rule() == Rule::block).map_or(empty_block, |p| self.block(p));
                ElementKind::Contact { name, index, particle, surface, body }
            }
            Rule::output_el => {
                let name = self.ident(inner.next()?);
                let value = self.expr(inner.next()?);
                ElementKind::Output { name, value }
            }
            Rule::let_el => {
                let name = self.ident(inner.next()?);
                let value = self.value(inner.next()?);
                ElementKind::Let { name, value }
            }
            Rule::for_el => {
                let var = self.ident(inner.next()?);
                let lo = self.expr(inner.next()?);
                let hi = self.expr(inner.next()?);
                let body = self.elements(inner.next()?);
                ElementKind::For { var, lo, hi, body }
            }
            _ => return None,
        };
        Some(Element { docs: self.docs(span), kind, span })
    }

    fn endpoint(&mut self, pair: Pair<'_, Rule>) -> Option<Endpoint> {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next()?);
        let index = inner.next().map(|p| self.expr(p));
        Some(Endpoint { name, index, span })
    }

    pub(super) fn block(&mut self, pair: Pair<'_, Rule>) -> Block {
        let span = self.span(&pair);
        let mut block = Block { span, ..Block::default() };
        for entry in pair.into_inner() {
            match entry.as_rule() {
                Rule::property => {
                    if let Some(p) = self.property(entry) {
                        block.properties.push(p);
                    }
                }
                Rule::case_entry => {
                    let mut inner = entry.into_inner();
                    if let (Some(name), Some(body)) = (inner.next(), inner.next()) {
                        let name = self.ident(name);
                        let body = self.block(body);
                        block.cases.push(Case { name, body });
                    }
                }
                _ => {}
            }
        }
        block
    }

    pub(super) fn property(&mut self, pair: Pair<'_, Rule>) -> Option<Property> {
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next()?);
        let value = self.value(inner.next()?);
        Some(Property { name, value })
    }
}
