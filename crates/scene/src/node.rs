//! A TOML document as a tree in which every value and every key keeps its byte span.
//!
//! `toml` 0.8 (through `toml_edit`) hands a span to any [`toml::Spanned`] it deserializes,
//! keys included. [`Node`] asks for a `Spanned` at every level, so that after one serde pass
//! the scene reader can point at the exact key or number that is wrong. Invariant: every
//! [`Spanned`] in the tree carries a byte range into the original text.

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::ops::Range;
use toml::Spanned;

type Span = Range<usize>;

/// A TOML key with its span.
pub type Key = Spanned<String>;

/// One TOML value; arrays and tables hold spanned children.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// A TOML integer.
    Integer(i64),
    /// A TOML float (possibly `nan` or `inf`; the reader rejects those).
    Float(f64),
    /// A TOML boolean.
    Boolean(bool),
    /// A TOML string.
    String(String),
    /// A TOML array.
    Array(Vec<Spanned<Node>>),
    /// A TOML table, keys in document order.
    Table(Vec<(Key, Spanned<Node>)>),
}

impl Node {
    /// The TOML type name, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Node::Integer(_) => "an integer",
            Node::Float(_) => "a float",
            Node::Boolean(_) => "a boolean",
            Node::String(_) => "a string",
            Node::Array(_) => "an array",
            Node::Table(_) => "a table",
        }
    }
}

impl<'de> de::Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

// The names `serde_spanned` uses to ask a deserializer for a span (`toml::Spanned` speaks
// the same protocol). A deserializer that has a span answers `deserialize_struct(NAME,
// FIELDS)` with a three-entry map (start, end, value); one that has none (the implicit
// table `a` created by a header `[a.b]`) answers with the value itself.
const SPANNED_NAME: &str = "$__serde_spanned_private_Spanned";
const START_FIELD: &str = "$__serde_spanned_private_start";
const END_FIELD: &str = "$__serde_spanned_private_end";
const VALUE_FIELD: &str = "$__serde_spanned_private_value";
const SPANNED_FIELDS: &[&str] = &[START_FIELD, END_FIELD, VALUE_FIELD];
// toml_edit hands a date or time to a visitor as a one-entry table with this key.
const DATETIME_FIELD: &str = "$__toml_private_datetime";

/// A map key that is either a spanned TOML key or one of the protocol's field names.
enum KeyOrField {
    Key(Key),
    Field(String),
}

impl<'de> de::Deserialize<'de> for KeyOrField {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = KeyOrField;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a key")
            }
            fn visit_str<E>(self, v: &str) -> Result<KeyOrField, E> {
                Ok(KeyOrField::Field(v.to_owned()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<KeyOrField, A::Error> {
                let key = <Key as de::Deserialize>::deserialize(
                    de::value::MapAccessDeserializer::new(map),
                )?;
                Ok(KeyOrField::Key(key))
            }
        }
        d.deserialize_struct(SPANNED_NAME, SPANNED_FIELDS, V)
    }
}

/// A value with its span when the deserializer has one.
struct MaybeSpanned(Option<Span>, Node);

impl<'de> de::Deserialize<'de> for MaybeSpanned {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = MaybeSpanned;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a TOML value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<MaybeSpanned, A::Error> {
                match map.next_key::<KeyOrField>()? {
                    None => Ok(MaybeSpanned(None, Node::Table(Vec::new()))),
                    Some(KeyOrField::Field(f)) if f == START_FIELD => {
                        let start: usize = map.next_value()?;
                        expect_field(&mut map, END_FIELD)?;
                        let end: usize = map.next_value()?;
                        expect_field(&mut map, VALUE_FIELD)?;
                        let node: Node = map.next_value()?;
                        Ok(MaybeSpanned(Some(start..end), node))
                    }
                    Some(first) => {
                        let entries = table_entries(first, map)?;
                        Ok(MaybeSpanned(None, Node::Table(entries)))
                    }
                }
            }
            // Values without a span that are not tables (not produced by toml 0.8, but
            // handled rather than rejected).
            fn visit_bool<E>(self, v: bool) -> Result<MaybeSpanned, E> {
                Ok(MaybeSpanned(None, Node::Boolean(v)))
            }
            fn visit_i64<E>(self, v: i64) -> Result<MaybeSpanned, E> {
                Ok(MaybeSpanned(None, Node::Integer(v)))
            }
            fn visit_f64<E>(self, v: f64) -> Result<MaybeSpanned, E> {
                Ok(MaybeSpanned(None, Node::Float(v)))
            }
            fn visit_str<E>(self, v: &str) -> Result<MaybeSpanned, E> {
                Ok(MaybeSpanned(None, Node::String(v.to_owned())))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<MaybeSpanned, A::Error> {
                NodeVisitor.visit_seq(seq).map(|n| MaybeSpanned(None, n))
            }
        }
        d.deserialize_struct(SPANNED_NAME, SPANNED_FIELDS, V)
    }
}

fn expect_field<'de, A: MapAccess<'de>>(map: &mut A, name: &str) -> Result<(), A::Error> {
    match map.next_key::<KeyOrField>()? {
        Some(KeyOrField::Field(f)) if f == name => Ok(()),
        _ => Err(de::Error::custom("malformed span")),
    }
}

/// Reads the rest of a table whose first key is `first`. A value without a span gets its
/// key's span.
fn table_entries<'de, A: MapAccess<'de>>(
    first: KeyOrField,
    mut map: A,
) -> Result<Vec<(Key, Spanned<Node>)>, A::Error> {
    let mut entries = Vec::new();
    let mut next = Some(first);
    while let Some(k) = next {
        let key = match k {
            KeyOrField::Key(key) => key,
            KeyOrField::Field(f) if f == DATETIME_FIELD => {
                return Err(de::Error::custom(
                    "dates and times are not allowed in a scene file",
                ))
            }
            KeyOrField::Field(f) => Spanned::new(0..0, f),
        };
        let MaybeSpanned(span, node) = map.next_value()?;
        let span = span.unwrap_or_else(|| key.span());
        entries.push((key, Spanned::new(span, node)));
        next = map.next_key::<KeyOrField>()?;
    }
    Ok(entries)
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a TOML value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Node, E> {
        Ok(Node::Boolean(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Node, E> {
        Ok(Node::Integer(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Node, E> {
        i64::try_from(v)
            .map(Node::Integer)
            .map_err(|_| E::custom("integer out of range"))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Float(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<Node, E> {
        Ok(Node::String(v.to_owned()))
    }
    fn visit_string<E>(self, v: String) -> Result<Node, E> {
        Ok(Node::String(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(MaybeSpanned(span, node)) = seq.next_element::<MaybeSpanned>()? {
            items.push(Spanned::new(span.unwrap_or(0..0), node));
        }
        Ok(Node::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        match map.next_key::<KeyOrField>()? {
            None => Ok(Node::Table(Vec::new())),
            Some(first) => table_entries(first, map).map(Node::Table),
        }
    }
}
